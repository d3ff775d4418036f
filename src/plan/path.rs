//! Joint-space paths checked on the sphere model: the straight segment between two
//! configurations (continuous joints the short way round), RRT-Connect (Kuffner & LaValle 2000)
//! where the segment is blocked, and shortcutting of the path it finds.

use crate::collision::spheres::collides;
use crate::collision::SphereModel;
use crate::math::{wrap_angle, Real, MAX_DOF};
use crate::rng::{pcg4d, unit_f32};
use crate::robot::{Chain, JointKind};

/// A joint configuration (first `dof` entries).
pub type Config = [Real; MAX_DOF];

/// The planner's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathOptions {
    /// Largest joint step (rad) between two checked configurations of a segment.
    pub resolution: Real,
    /// Largest joint step (rad) of one RRT extension.
    pub extend: Real,
    /// RRT samples before giving up.
    pub max_samples: u32,
    /// Shortcut attempts on a found path.
    pub shortcuts: u32,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions { resolution: 0.02, extend: 0.3, max_samples: 4000, shortcuts: 100 }
    }
}

/// `b − a` joint by joint, continuous joints wrapped to the short way round.
pub fn joint_delta(chain: &Chain, a: &[Real], b: &[Real]) -> Config {
    let mut d = [0.0; MAX_DOF];
    for (k, j) in chain.joints.iter().enumerate() {
        d[k] = if j.kind == JointKind::Continuous { wrap_angle(b[k] - a[k]) } else { b[k] - a[k] };
    }
    d
}

/// The largest entry of `d` in magnitude (first `dof`).
fn max_norm(d: &[Real]) -> Real {
    d.iter().fold(0.0, |m: Real, x| m.max(x.abs()))
}

/// `a + t·(b − a)` ([`joint_delta`]).
fn lerp(chain: &Chain, a: &Config, b: &Config, t: Real) -> Config {
    let d = joint_delta(chain, a, b);
    let mut q = *a;
    for k in 0..chain.dof() {
        q[k] += t * d[k];
    }
    q
}

/// Collision checks of the sphere model along joint-space segments.
pub struct Checker<'a> {
    /// The robot.
    pub chain: &'a Chain,
    /// Its sphere model; `None`: every configuration is free.
    pub model: Option<&'a SphereModel>,
    /// Segment resolution and RRT settings.
    pub opts: PathOptions,
}

impl Checker<'_> {
    /// Whether configuration `q` is free.
    pub fn free(&self, q: &[Real]) -> bool {
        self.model.is_none_or(|m| !collides(self.chain, m, &q[..self.chain.dof()]))
    }

    /// Whether the segment `a → b` is free at the resolution (`a` itself is not checked).
    pub fn segment_free(&self, a: &Config, b: &Config) -> bool {
        if self.model.is_none() {
            return true;
        }
        let n = (max_norm(&joint_delta(self.chain, a, b)[..self.chain.dof()]) / self.opts.resolution).ceil() as u32;
        (1..=n.max(1)).all(|i| self.free(&lerp(self.chain, a, b, i as Real / n.max(1) as Real)))
    }

    /// A free path `start → goal` (both ends included): the straight segment when free, else
    /// RRT-Connect, shortcut; `None` when RRT gives up. `seed` keys the random samples.
    pub fn path(&self, start: &Config, goal: &Config, seed: u32) -> Option<Vec<Config>> {
        if self.segment_free(start, goal) {
            return Some(vec![*start, *goal]);
        }
        let mut path = self.rrt_connect(start, goal, seed)?;
        self.shortcut(&mut path, seed);
        Some(path)
    }

    /// A uniform sample of the joints' sampling ranges.
    fn sample(&self, seed: u32, i: u32) -> Config {
        let mut q = [0.0; MAX_DOF];
        for k in 0..self.chain.dof() {
            let (lo, hi) = self.chain.sample_range(k);
            q[k] = lo + (hi - lo) * unit_f32(pcg4d(seed, i, k as u32, 0x5a)[0]);
        }
        q
    }

    /// Grows `tree` toward `to` by at most one extension; returns the new node's index when the
    /// step was free.
    fn extend(&self, tree: &mut Tree, to: &Config) -> Option<usize> {
        let near = tree.nearest(self.chain, to);
        let from = tree.nodes[near];
        let d = max_norm(&joint_delta(self.chain, &from, to)[..self.chain.dof()]);
        let next = if d <= self.opts.extend { *to } else { lerp(self.chain, &from, to, self.opts.extend / d) };
        if !self.segment_free(&from, &next) {
            return None;
        }
        tree.nodes.push(next);
        tree.parent.push(near);
        Some(tree.nodes.len() - 1)
    }

    /// RRT-Connect: two trees, one grown toward each sample, the other extended toward the new
    /// node until it connects or is blocked; the trees swap every sample.
    fn rrt_connect(&self, start: &Config, goal: &Config, seed: u32) -> Option<Vec<Config>> {
        let (mut a, mut b) = (Tree::new(*start), Tree::new(*goal));
        let mut a_is_start = true;
        for i in 0..self.opts.max_samples {
            let s = self.sample(seed, i);
            if let Some(new) = self.extend(&mut a, &s) {
                let target = a.nodes[new];
                // Extend b toward it until it arrives or is blocked.
                while let Some(k) = self.extend(&mut b, &target) {
                    if max_norm(&joint_delta(self.chain, &b.nodes[k], &target)[..self.chain.dof()]) == 0.0 {
                        let (ts, is, tg, ig) = if a_is_start { (&a, new, &b, k) } else { (&b, k, &a, new) };
                        let mut path = ts.branch(is);
                        path.reverse();
                        path.extend(tg.branch(ig).into_iter().skip(1));
                        return Some(path);
                    }
                }
            }
            std::mem::swap(&mut a, &mut b);
            a_is_start = !a_is_start;
        }
        None
    }

    /// Replaces random stretches of `path` by straight segments where those are free.
    fn shortcut(&self, path: &mut Vec<Config>, seed: u32) {
        for i in 0..self.opts.shortcuts {
            if path.len() < 3 {
                return;
            }
            let w = pcg4d(seed, i, 0x5c, 0);
            let (x, y) = (w[0] as usize % path.len(), w[1] as usize % path.len());
            let (lo, hi) = (x.min(y), x.max(y));
            if hi - lo >= 2 && self.segment_free(&path[lo], &path[hi]) {
                path.drain(lo + 1..hi);
            }
        }
    }
}

/// A tree of configurations, each with its parent's index (the root is its own).
struct Tree {
    nodes: Vec<Config>,
    parent: Vec<usize>,
}

impl Tree {
    fn new(root: Config) -> Self {
        Tree { nodes: vec![root], parent: vec![0] }
    }

    /// The node nearest `q` in the max-norm of the joint differences.
    fn nearest(&self, chain: &Chain, q: &Config) -> usize {
        let dist = |n: &Config| max_norm(&joint_delta(chain, n, q)[..chain.dof()]);
        (0..self.nodes.len()).min_by(|&i, &j| dist(&self.nodes[i]).total_cmp(&dist(&self.nodes[j]))).unwrap_or(0)
    }

    /// The configurations from node `i` back to the root.
    fn branch(&self, mut i: usize) -> Vec<Config> {
        let mut out = vec![self.nodes[i]];
        while self.parent[i] != i {
            i = self.parent[i];
            out.push(self.nodes[i]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Sphere;
    use crate::robot::load_robot;

    /// planar2 with a post on the base at (0.7, 0, 0.1): the stretched arm sweeping its shoulder
    /// from +0.3 to −0.3 rad runs the tool through it; a path that bends the elbow goes round.
    #[test]
    fn rrt_connect_goes_round_a_blocked_segment() {
        let r = load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let c = &r.chain;
        let idx = |name: &str| c.links.iter().position(|l| l.name == name).unwrap() as u32;
        let (base, tool) = (idx("base"), idx("tool"));
        let post = vec![Sphere { center: [0.7, 0.0, 0.1], radius: 0.05 }];
        let tip = vec![Sphere { center: [0.0, 0.0, 0.0], radius: 0.03 }];
        let model = SphereModel::new(vec![(base, post), (tool, tip)], &[[base, tool]]);
        let checker = Checker { chain: c, model: Some(&model), opts: PathOptions::default() };
        let (mut start, mut goal) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        (start[0], goal[0]) = (0.3, -0.3);
        assert!(checker.free(&start) && checker.free(&goal));
        assert!(!checker.segment_free(&start, &goal), "the straight sweep hits the post");
        let path = checker.path(&start, &goal, 1).expect("a path round the post");
        assert!(path.len() > 2);
        assert_eq!((path[0], *path.last().unwrap()), (start, goal));
        for w in path.windows(2) {
            assert!(checker.segment_free(&w[0], &w[1]));
        }
        // Without the model every segment is free and the path is straight.
        let free = Checker { model: None, ..checker };
        assert_eq!(free.path(&start, &goal, 1).unwrap(), vec![start, goal]);
    }

    #[test]
    fn continuous_joints_go_the_short_way_round() {
        let r = load_robot("jaco6").unwrap();
        let (mut a, mut b) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        (a[0], b[0], a[1], b[1]) = (3.0, -3.0, 1.0, 2.0);
        let d = joint_delta(&r.chain, &a, &b);
        assert!((d[0] - (2.0 * crate::math::PI - 6.0)).abs() < 1e-5, "continuous: {}", d[0]);
        assert!((d[1] - 1.0).abs() < 1e-6, "revolute: {}", d[1]);
    }
}
