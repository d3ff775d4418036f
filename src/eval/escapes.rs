//! What it takes to escape the configurations failed episodes end in.
//!
//! Every target is the stored end-effector pose of a workspace point, so its joint vector is a
//! known solution. From each failed episode's final joints the survey moves along the straight
//! joint-space line toward that solution, in steps of [`FRACTION_STEP`] of the way, and from each
//! such configuration lets the DLS term alone run a whole episode. The first fraction from which
//! the DLS term ends within [`ARRIVAL_RADIUS`] is the escape (at the latest the whole way, where the
//! error is zero): its length is counted in control steps with the slowest joint at its velocity
//! limit, and the largest distance to the target on the way tells whether the escape first moves
//! away from it. Self-collisions are not checked on the way, and success is the position radius
//! alone, for pose targets too. Nothing here is available to a controller (the solution is the
//! target's secret); it measures the traps, not a method.

use std::fmt;

use rayon::prelude::*;
use serde::Serialize;

use super::runner::{EpisodeFinals, ARRIVAL_RADIUS};
use crate::env::integrate::integrate;
use crate::env::measure::measure;
use crate::env::{Control, EnvParams};
use crate::math::{wrap_angle, Quat, Real, Vec3};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// Resolution of the line search, as a fraction of the way to the solution.
pub const FRACTION_STEP: Real = 0.05;

/// An escape "first moves away" when the distance on the way exceeds the starting one by this (m).
pub const AWAY_MARGIN: Real = 0.01;

/// Figures of the escape survey over one evaluation's failures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EscapeSurvey {
    /// Failed episodes surveyed (final distance ≥ [`ARRIVAL_RADIUS`]).
    pub failures: usize,
    /// Median fraction of the way to the solution the escapes need.
    pub median_fraction: Option<Real>,
    /// Escape length in control steps at full joint speed: minimum, median, maximum.
    pub steps: Option<[u32; 3]>,
    /// Escapes whose distance to the target first grows by more than [`AWAY_MARGIN`].
    pub moving_away: usize,
    /// Median of that growth over all escapes (m).
    pub median_growth: Option<Real>,
}

/// One failure's escape: the fraction of the way, its length in steps and how much farther from
/// the target it goes (m).
#[derive(Clone, Copy, Debug)]
struct Escape {
    fraction: Real,
    steps: u32,
    growth: Real,
}

/// The joint vector `t` of the way from `from` to `to` (continuous joints the short way round).
fn along(chain: &Chain, from: &[Real], to: &[Real], t: Real) -> Vec<Real> {
    chain
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let q = from[i] + t * difference(j.is_limited(), to[i], from[i]);
            if j.is_limited() {
                q
            } else {
                wrap_angle(q)
            }
        })
        .collect()
}

/// The end-effector's distance to `target` at `q`.
fn distance(chain: &Chain, p: &EnvParams, q: &[Real], target: (Vec3, Quat)) -> Real {
    measure(chain, p, q, target.0, target.1).dx.length()
}

/// Final distance of a DLS-only episode of `p.episode_len` steps from `q`.
fn dls_final_distance(chain: &Chain, p: &EnvParams, mut q: Vec<Real>, target: (Vec3, Quat)) -> Real {
    let dof = q.len();
    let mut qd = vec![0.0; dof];
    for _ in 0..p.episode_len {
        let m = measure(chain, p, &q, target.0, target.1);
        integrate(chain, p.dt, &p.actuator, &mut q, &m.qd_pinv[..dof], &mut qd);
    }
    distance(chain, p, &q, target)
}

/// The escape from `stuck` toward the solution `solution`.
fn escape(chain: &Chain, p: &EnvParams, stuck: &[Real], solution: &[Real], target: (Vec3, Quat)) -> Escape {
    let seconds = chain
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| difference(j.is_limited(), solution[i], stuck[i]).abs() / j.velocity)
        .fold(0.0, Real::max);
    let start = distance(chain, p, stuck, target);
    let fractions = (1.0 / FRACTION_STEP).round() as u32;
    let t = (1..=fractions)
        .map(|k| k as Real / fractions as Real)
        .find(|&t| dls_final_distance(chain, p, along(chain, stuck, solution, t), target) < ARRIVAL_RADIUS)
        .unwrap_or(1.0);
    let samples = 50;
    let farthest = (0..=samples)
        .map(|s| distance(chain, p, &along(chain, stuck, solution, t * s as Real / samples as Real), target));
    Escape { fraction: t, steps: (t * seconds / p.dt).ceil() as u32, growth: farthest.fold(start, Real::max) - start }
}

/// `a − b`, wrapped for a continuous joint.
fn difference(limited: bool, a: Real, b: Real) -> Real {
    if limited {
        a - b
    } else {
        wrap_angle(a - b)
    }
}

impl EscapeSurvey {
    /// Surveys the failures of `finals`, whose episodes aimed at workspace points `targets` of
    /// `ws`, with the DLS term of `params` (its control is taken as Agent 5's).
    pub fn of(chain: &Chain, params: &EnvParams, ws: &Workspace, targets: &[u32], finals: &EpisodeFinals) -> Self {
        let p = EnvParams { control: Control::Pinv, ..*params };
        let dof = chain.dof();
        let failed: Vec<usize> = (0..finals.distance.len()).filter(|&e| finals.distance[e] >= ARRIVAL_RADIUS).collect();
        let escapes: Vec<Escape> = failed
            .par_iter()
            .map(|&e| {
                let t = targets[e] as usize;
                let target = (Vec3::from_array(ws.pos[t]), Quat::from_array(ws.quat[t]));
                escape(chain, &p, &finals.joints[e * dof..(e + 1) * dof], ws.joints(t), target)
            })
            .collect();
        let mut steps: Vec<u32> = escapes.iter().map(|x| x.steps).collect();
        steps.sort_unstable();
        let median = |mut v: Vec<Real>| {
            v.sort_unstable_by(Real::total_cmp);
            v.get(v.len() / 2).copied()
        };
        let growth: Vec<Real> = escapes.iter().map(|x| x.growth).collect();
        EscapeSurvey {
            failures: failed.len(),
            median_fraction: median(escapes.iter().map(|x| x.fraction).collect()),
            steps: (!steps.is_empty()).then(|| [steps[0], steps[steps.len() / 2], steps[steps.len() - 1]]),
            moving_away: growth.iter().filter(|&&g| g > AWAY_MARGIN).count(),
            median_growth: median(growth),
        }
    }
}

impl fmt::Display for EscapeSurvey {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let (Some([min, median, max]), Some(t), Some(g)) = (self.steps, self.median_fraction, self.median_growth)
        else {
            return Ok(());
        };
        writeln!(
            f,
            "  escapes toward the target's own joint vector: {median} steps at full joint speed (median; \
             {min}–{max}), {:.0}% of the way (median); {} of {} first move more than {} cm away (median {:.1} cm)",
            100.0 * t,
            self.moving_away,
            self.failures,
            100.0 * AWAY_MARGIN,
            100.0 * g
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Task;
    use crate::kinematics::{forward, JointFrames};
    use crate::robot::load::load_robot;

    /// One revolute joint about z (limits ±3.1 rad, 2 rad/s) carrying a 0.5 m link.
    const ONE_JOINT: &str = r#"<robot name="one">
      <link name="base"/><link name="arm"/><link name="tip"/>
      <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" velocity="2.0" effort="1"/></joint>
      <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/>
        <origin xyz="0.5 0 0"/></joint>
    </robot>"#;

    #[test]
    fn hand_computed_escape_on_a_one_joint_arm() {
        // Stuck at the upper limit 3.1 with the target at −1.4 rad: the short way round (0.08π
        // past the limit) is blocked, so the DLS term (the tangential error) pushes into the limit.
        // Along the line toward −1.4 it turns the right way once the target is less than π behind:
        // 3.1 − 4.5·t < π − 1.4, t > 0.3019, so the escape is 0.35 of the way, 0.35·4.5 rad at
        // 2 rad/s = 78.75 → 79 steps. The distance grows from the chord 2·0.5·sin(4.5/2) to nearly
        // 1 m at the antipode.
        let dir = tempfile::tempdir().unwrap();
        let urdf = dir.path().join("one.urdf");
        std::fs::write(&urdf, ONE_JOINT).unwrap();
        let chain = load_robot(urdf.to_str().unwrap()).unwrap().chain;
        let (stuck, solution) = ([3.1], [-1.4]);
        let ee = forward(&chain, &solution, &mut JointFrames::default());
        let ws = Workspace {
            dof: 1,
            q: vec![solution[0], 0.0],
            pos: vec![ee.translation.to_array(), [0.5, 0.0, 0.0]],
            quat: vec![Quat::from_mat3a(&ee.matrix3).normalize().to_array(); 2],
            region: vec![4, 4],
            rejected: Default::default(),
            region_sets: None,
        };
        // Episode 0 failed stuck at the limit; episode 1 succeeded and is not surveyed.
        let finals = EpisodeFinals {
            distance: vec![0.778, 0.001],
            speed: vec![0.0; 2],
            angle: vec![0.0; 2],
            collided: vec![false; 2],
            joints: vec![stuck[0], 0.0],
            arrival: vec![None, Some(1)],
        };
        let p = EnvParams::new(Task::Reach, Control::Hybrid);
        let s = EscapeSurvey::of(&chain, &p, &ws, &[0, 1], &finals);
        assert_eq!(s.failures, 1);
        assert_eq!(s.median_fraction, Some(0.35));
        assert_eq!(s.steps, Some([79; 3]));
        assert_eq!(s.moving_away, 1);
        let want = 1.0 - (2.25 as Real).sin();
        assert!((s.median_growth.unwrap() - want).abs() < 1e-4, "{s:?}, want growth {want}");
        let text = s.to_string();
        assert!(text.contains("79 steps at full joint speed") && text.contains("35% of the way"), "{text}");
    }
}
