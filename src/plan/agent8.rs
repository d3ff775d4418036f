//! Agent 8's plans: for each episode, a collision-free joint goal from batched IK with restarts
//! (the solution nearest the start), a free joint path to it ([`super::path`]), and the tracker
//! that follows the path at a fraction of the joint speed limits and hands over to the base
//! controller at the goal.

use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;

use super::path::{joint_delta, Checker, Config, PathOptions};
use crate::backend::{make_backend, BackendKind, BackendSpec};
use crate::collision::spheres::min_distance;
use crate::collision::SphereModel;
use crate::error::Result;
use crate::ik::solve::{ik_params, solve, IkOptions, IkTarget};
use crate::math::{Real, MAX_DOF};
use crate::rng::{index, pcg4d, Stream};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// The relative slack on "the waypoint is one step away", so rounding does not leave a sliver
/// of a step.
const ARRIVAL_SLACK: Real = 1e-3;

/// Agent 8's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerParams {
    /// IK starts per episode: the episode's start, then workspace configurations.
    pub restarts: usize,
    /// The share of each joint's speed limit the tracker moves at.
    pub speed: Real,
    /// Path checking and RRT settings.
    pub path: PathOptions,
    /// Sphere distance (m) a goal keeps from self-contact where a solution that far exists, so
    /// that Agent 7's damper, which takes over at the goal, does not push the arm off it.
    pub clearance: Real,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            restarts: 8,
            speed: 0.8,
            path: PathOptions::default(),
            clearance: crate::env::DamperParams::AGENT7.safety,
        }
    }
}

/// Why an episode has no plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanFailure {
    /// No IK start reached the target (within the IK tolerance).
    NoGoal,
    /// Every IK solution collides.
    NoFreeGoal,
    /// RRT-Connect gave up.
    NoPath,
}

/// One episode's plan: the waypoints from the start to the goal, or why there is none.
pub type Plan = std::result::Result<Vec<Config>, PlanFailure>;

/// The plans of a batch of episodes and what they cost.
pub struct Plans {
    /// Per episode.
    pub plans: Vec<Plan>,
    /// Wall time of the IK solve (s), all episodes.
    pub ik_seconds: f64,
    /// Wall time of each episode's path search (s).
    pub path_seconds: Vec<f64>,
}

impl Plans {
    /// Episodes without a plan, by reason: no goal, no free goal, no path.
    pub fn failures(&self) -> [usize; 3] {
        let count = |f| self.plans.iter().filter(|p| p.as_ref().err() == Some(&f)).count();
        [count(PlanFailure::NoGoal), count(PlanFailure::NoFreeGoal), count(PlanFailure::NoPath)]
    }
}

/// Plans every episode `starts[i] → targets[i]` (workspace point indices, `episodes`) of `ws`,
/// with paths checked on `model` (`None`: collisions ignored, every path straight); the IK runs
/// on `threads` CPU threads.
pub fn plan(
    chain: &Chain,
    ws: &Arc<Workspace>,
    model: Option<&SphereModel>,
    pose: bool,
    episodes: (&[u32], &[u32]),
    p: &PlannerParams,
    threads: usize,
) -> Result<Plans> {
    let (starts, targets) = episodes;
    let start_q: Vec<Real> = starts.iter().flat_map(|&s| ws.joints(s as usize).iter().copied()).collect();
    let goals: Vec<IkTarget> = targets
        .iter()
        .map(|&t| IkTarget { pos: ws.pos[t as usize], quat: pose.then_some(ws.quat[t as usize]) })
        .collect();
    let keys: Vec<u32> = (0..goals.len() as u32).collect();
    plan_from(chain, ws, model, Requests { starts: &start_q, targets: &goals, keys: &keys }, p, threads)
}

/// The episodes [`plan_from`] plans: from each joint vector of `starts` (`n × dof`, row-major)
/// to `targets[i]` (a position, and an orientation where the task has one), with `keys[i]`
/// keying episode i's random draws (IK restarts, RRT samples), so a plan depends on its own
/// episode only.
#[derive(Clone, Copy)]
pub struct Requests<'a> {
    /// Start joint vectors, `n × dof`.
    pub starts: &'a [Real],
    /// Targets, `n`.
    pub targets: &'a [IkTarget],
    /// Random keys, `n`.
    pub keys: &'a [u32],
}

/// Plans each of `episodes`: the first IK start is the episode's own, the other restarts are
/// configurations of `ws`.
pub fn plan_from(
    chain: &Chain,
    ws: &Arc<Workspace>,
    model: Option<&SphereModel>,
    episodes: Requests,
    p: &PlannerParams,
    threads: usize,
) -> Result<Plans> {
    let Requests { starts, targets, keys } = episodes;
    let (dof, r) = (chain.dof(), p.restarts.max(1));
    assert_eq!(starts.len(), targets.len() * dof, "one start joint vector per target");
    assert_eq!(keys.len(), targets.len(), "one key per target");
    let opts = IkOptions::default();
    let mut ik_starts = Vec::with_capacity(targets.len() * r * dof);
    let mut ik_targets = Vec::with_capacity(targets.len() * r);
    for (i, target) in targets.iter().enumerate() {
        for k in 0..r {
            if k == 0 {
                ik_starts.extend_from_slice(&starts[i * dof..(i + 1) * dof]);
            } else {
                let from = index(pcg4d(keys[i], k as u32, 0xa8, Stream::TestEpisodes as u32)[0], ws.len() as u32);
                ik_starts.extend_from_slice(ws.joints(from as usize));
            }
            ik_targets.push(*target);
        }
    }
    let t0 = Instant::now();
    let (mut env, _) = make_backend(BackendSpec {
        kind: BackendKind::Cpu,
        chain,
        params: ik_params(targets.iter().any(|t| t.quat.is_some()), &opts),
        workspace: ws.clone(),
        collision: None,
        n_envs: ik_targets.len(),
        seed: 0,
        threads,
    })?;
    let solutions = solve(env.as_mut(), chain, &ik_starts, &ik_targets, &opts);
    let ik_seconds = t0.elapsed().as_secs_f64();
    let checker = Checker { chain, model, opts: p.path };
    let (plans, path_seconds): (Vec<Plan>, Vec<f64>) = (0..targets.len())
        .into_par_iter()
        .map(|i| {
            let t0 = Instant::now();
            let mut start = [0.0; MAX_DOF];
            start[..dof].copy_from_slice(&starts[i * dof..(i + 1) * dof]);
            let group = &solutions[i * r..(i + 1) * r];
            let solved = || group.iter().filter(|s| s.success).map(|s| &s.q[..]);
            let clear = solved().filter(|q| model.is_none_or(|m| min_distance(chain, m, q) >= p.clearance));
            let plan = goal(chain, &checker, &start, clear)
                .or_else(|_| goal(chain, &checker, &start, solved()))
                .and_then(|g| checker.path(&start, &g, keys[i]).ok_or(PlanFailure::NoPath));
            (plan, t0.elapsed().as_secs_f64())
        })
        .unzip();
    Ok(Plans { plans, ik_seconds, path_seconds })
}

/// The free solution of `solutions` nearest `start` in travel time: the largest joint
/// difference over that joint's speed limit.
fn goal<'a>(
    chain: &Chain,
    checker: &Checker,
    start: &Config,
    solutions: impl Iterator<Item = &'a [Real]>,
) -> std::result::Result<Config, PlanFailure> {
    let mut any = false;
    let mut best: Option<(Real, Config)> = None;
    for q in solutions {
        any = true;
        if !checker.free(q) {
            continue;
        }
        let d = joint_delta(chain, start, q)
            .iter()
            .zip(&chain.joints)
            .fold(0.0, |m: Real, (x, j)| m.max(x.abs() / j.velocity));
        if best.is_none_or(|(b, _)| d < b) {
            let mut c = [0.0; MAX_DOF];
            c[..chain.dof()].copy_from_slice(q);
            best = Some((d, c));
        }
    }
    match best {
        Some((_, c)) => Ok(c),
        None if any => Err(PlanFailure::NoFreeGoal),
        None => Err(PlanFailure::NoGoal),
    }
}

/// Follows one plan: each step moves toward the next waypoint along the straight segment, at
/// `speed` × the joint speed limits (the joint that needs longest sets the pace), and hands
/// over to the base controller once the last waypoint is reached. The default has no plan: the
/// base controller from the start.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    waypoints: Vec<Config>,
    next: usize,
}

impl Tracker {
    /// A tracker for `plan` (none: the base controller from the start).
    pub fn new(plan: &Plan) -> Self {
        match plan {
            Ok(w) => Tracker { waypoints: w.clone(), next: 1 },
            Err(_) => Tracker::default(),
        }
    }

    /// Whether the base controller has taken over.
    pub fn handed_over(&self) -> bool {
        self.next >= self.waypoints.len()
    }

    /// The waypoint it moves toward (the number of waypoints once handed over).
    pub fn next(&self) -> usize {
        self.next
    }

    /// The plan's waypoints, the start included (0 without a plan).
    pub fn len(&self) -> usize {
        self.waypoints.len()
    }

    /// Whether the plan has no waypoints.
    pub fn is_empty(&self) -> bool {
        self.waypoints.is_empty()
    }

    /// Moves on to waypoint `next` of the same plan, as a tracker that had followed it there;
    /// false (and unchanged) if the plan has fewer waypoints.
    pub fn resume_at(&mut self, next: usize) -> bool {
        let fits = next <= self.waypoints.len();
        if fits {
            self.next = next;
        }
        fits
    }

    /// The joint velocity for this step at `q` (`dt` s), or `None` once handed over: each
    /// joint at most `speed` × its limit, and at most `bound` (rad/s; 0: no bound).
    pub fn velocity(&mut self, chain: &Chain, q: &[Real], dt: Real, speed: Real, bound: Real) -> Option<Config> {
        if self.handed_over() {
            return None;
        }
        let dof = chain.dof();
        let d = joint_delta(chain, q, &self.waypoints[self.next]);
        let limit = |k: usize| {
            let v = speed * chain.joints[k].velocity;
            if bound > 0.0 {
                v.min(bound)
            } else {
                v
            }
        };
        // Time to the waypoint at the allowed speed.
        let t = (0..dof).map(|k| d[k].abs() / limit(k)).fold(0.0, Real::max);
        let mut v = [0.0; MAX_DOF];
        // Within rounding of one step: arrive.
        let scale = if t <= dt * (1.0 + ARRIVAL_SLACK) {
            self.next += 1;
            1.0 / dt
        } else {
            1.0 / t
        };
        for k in 0..dof {
            v[k] = d[k] * scale;
        }
        Some(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load_robot;

    /// The tracker reaches each waypoint along its segment at the allowed speed, the slowest
    /// joint setting the pace, and hands over after the last.
    #[test]
    fn the_tracker_follows_its_waypoints_then_hands_over() {
        let c = load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap().chain;
        let (mut a, mut b) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        (b[0], b[1]) = (0.1, -0.05);
        let mut t = Tracker::new(&Ok(vec![a, b]));
        let (dt, speed) = (0.01, 0.5);
        let mut steps = 0;
        while let Some(v) = t.velocity(&c, &a, dt, speed, 0.0) {
            // Joint 1 needs longest: it moves at half its 2 rad/s limit, joint 2 in proportion.
            assert!(v[0] <= 1.0 + 1e-5 && (v[1] / v[0] + 0.5).abs() < 1e-5, "{v:?}");
            a[0] += v[0] * dt;
            a[1] += v[1] * dt;
            steps += 1;
        }
        assert_eq!(steps, 10, "0.1 rad at 1 rad/s in 0.01 s steps");
        assert!((a[0] - 0.1).abs() < 1e-6 && (a[1] + 0.05).abs() < 1e-6);
        assert!(t.handed_over() && Tracker::new(&Err(PlanFailure::NoPath)).handed_over());
        // A bound below the share of the limit sets the pace instead.
        let mut t = Tracker::new(&Ok(vec![[0.0; MAX_DOF], b]));
        let v = t.velocity(&c, &[0.0; MAX_DOF], dt, speed, 0.25).unwrap();
        assert!((v[0] - 0.25).abs() < 1e-6, "{v:?}");
    }
}
