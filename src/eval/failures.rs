//! Why test episodes fail: how many end beyond the SR@5cm radius with joints held at a position
//! limit (per joint), and how soon the others first came within it — the figures that tell a
//! joint-limit trap from a slow approach — and, when the targets' joint vectors are at hand, what
//! escaping the traps takes ([`EscapeSurvey`]). `reachrl eval --failures` prints them.

use std::fmt;

use serde::Serialize;

use super::escapes::EscapeSurvey;
use super::runner::{EpisodeFinals, ARRIVAL_RADIUS};
use crate::env::EnvParams;
use crate::math::Real;
use crate::robot::Chain;
use crate::workspace::Workspace;

/// A joint counts as held at a limit within this distance of it (rad or m).
pub const AT_LIMIT_TOLERANCE: Real = 1e-3;

/// Lower edges (m) of the final-distance bins failures are counted in; the last bin is open.
pub const DISTANCE_BINS: [Real; 5] = [ARRIVAL_RADIUS, 0.1, 0.2, 0.4, 0.8];

/// Failure figures of one evaluation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailureBreakdown {
    /// Episodes evaluated.
    pub episodes: usize,
    /// Episodes that ended beyond [`ARRIVAL_RADIUS`].
    pub failures: usize,
    /// Of those, the ones that ended with at least one joint at a position limit.
    pub at_limit: usize,
    /// Per joint (name, failures that ended with it at a limit), in chain order.
    pub per_joint: Vec<(String, usize)>,
    /// Failures per final-distance bin of [`DISTANCE_BINS`].
    pub by_distance: [usize; DISTANCE_BINS.len()],
    /// Episodes that came within [`ARRIVAL_RADIUS`] at some step (and may have left again).
    pub arrived: usize,
    /// Mean first step within the radius over those (`None` if none arrived).
    pub mean_arrival_step: Option<f64>,
    /// What escaping the failures takes, when surveyed ([`FailureBreakdown::explain`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub escapes: Option<EscapeSurvey>,
}

/// The [`DISTANCE_BINS`] bin of a failure's final distance `d` (≥ [`ARRIVAL_RADIUS`]); a
/// non-finite distance counts as beyond the last edge instead of indexing before the first.
fn distance_bin(d: Real) -> usize {
    DISTANCE_BINS.iter().rposition(|&edge| edge <= d).unwrap_or(DISTANCE_BINS.len() - 1)
}

/// Whether joint `j` of `chain` sits within [`AT_LIMIT_TOLERANCE`] of one of its limits at `q`.
fn at_limit(chain: &Chain, j: usize, q: Real) -> bool {
    let joint = &chain.joints[j];
    joint.is_limited() && (q <= joint.lower + AT_LIMIT_TOLERANCE || q >= joint.upper - AT_LIMIT_TOLERANCE)
}

impl FailureBreakdown {
    /// The breakdown of `finals`, evaluated on `chain`.
    pub fn of(chain: &Chain, finals: &EpisodeFinals) -> Self {
        let dof = chain.dof();
        let mut per_joint = vec![0usize; dof];
        let (mut failures, mut held) = (0, 0);
        let mut by_distance = [0; DISTANCE_BINS.len()];
        for (e, &d) in finals.distance.iter().enumerate() {
            if d < ARRIVAL_RADIUS {
                continue;
            }
            failures += 1;
            by_distance[distance_bin(d)] += 1;
            let q = &finals.joints[e * dof..(e + 1) * dof];
            let mut any = false;
            for (j, count) in per_joint.iter_mut().enumerate() {
                if at_limit(chain, j, q[j]) {
                    *count += 1;
                    any = true;
                }
            }
            held += any as usize;
        }
        let steps: Vec<f64> = finals.arrival.iter().flatten().map(|&s| s as f64).collect();
        FailureBreakdown {
            episodes: finals.distance.len(),
            failures,
            at_limit: held,
            per_joint: chain.joints.iter().map(|j| j.name.clone()).zip(per_joint).collect(),
            by_distance,
            arrived: steps.len(),
            mean_arrival_step: (!steps.is_empty()).then(|| steps.iter().sum::<f64>() / steps.len() as f64),
            escapes: None,
        }
    }

    /// The breakdown of `finals`, with the escape survey of its failures when `survey` gives the
    /// DLS parameters, the workspace and the episodes' target points.
    pub fn explain(chain: &Chain, finals: &EpisodeFinals, survey: Option<(&EnvParams, &Workspace, &[u32])>) -> Self {
        let escapes = survey.map(|(params, ws, targets)| EscapeSurvey::of(chain, params, ws, targets, finals));
        FailureBreakdown { escapes, ..Self::of(chain, finals) }
    }
}

impl fmt::Display for FailureBreakdown {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let cm = 100.0 * ARRIVAL_RADIUS;
        writeln!(
            f,
            "{} of {} episodes end beyond {cm} cm; {} of them with a joint at a position limit",
            self.failures, self.episodes, self.at_limit
        )?;
        let joints: Vec<String> =
            self.per_joint.iter().filter(|(_, c)| *c > 0).map(|(name, c)| format!("{name} {c}")).collect();
        if !joints.is_empty() {
            writeln!(f, "  at a limit, per joint: {}", joints.join(", "))?;
        }
        if self.failures > 0 {
            let cm = |m: Real| 100.0 * m;
            let mut bins: Vec<String> = DISTANCE_BINS
                .windows(2)
                .zip(&self.by_distance)
                .map(|(w, n)| format!("{}–{} cm {n}", cm(w[0]), cm(w[1])))
                .collect();
            let last = DISTANCE_BINS.len() - 1;
            bins.push(format!("beyond {} cm {}", cm(DISTANCE_BINS[last]), self.by_distance[last]));
            writeln!(f, "  ending at: {}", bins.join(", "))?;
        }
        match self.mean_arrival_step {
            Some(s) => writeln!(f, "  {} episodes came within {cm} cm, on average after {s:.1} steps", self.arrived),
            None => writeln!(f, "  no episode came within {cm} cm"),
        }?;
        match &self.escapes {
            Some(s) => write!(f, "{s}"),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load::load_robot;

    #[test]
    fn hand_computed_breakdown() {
        // planar2: two revolute joints; three episodes: a success that arrived at step 10, a
        // failure with joint 0 at its upper limit (within the tolerance), a failure off the limits
        // that arrived at step 30 and left again.
        let chain = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap().chain;
        let (j0, j1) = (&chain.joints[0], &chain.joints[1]);
        let finals = EpisodeFinals {
            distance: vec![0.01, 0.2, 0.07],
            speed: vec![0.0; 3],
            angle: vec![0.0; 3],
            collided: vec![false; 3],
            joints: vec![0.0, 0.0, j0.upper - 0.5 * AT_LIMIT_TOLERANCE, 0.0, 0.0, 0.5 * (j1.lower + j1.upper)],
            arrival: vec![Some(10), None, Some(30)],
        };
        let b = FailureBreakdown::of(&chain, &finals);
        assert_eq!(b.episodes, 3);
        assert_eq!((b.failures, b.at_limit), (2, 1));
        assert_eq!(b.per_joint, vec![(j0.name.clone(), 1), (j1.name.clone(), 0)]);
        assert_eq!(b.by_distance, [1, 0, 1, 0, 0]);
        assert_eq!((b.arrived, b.mean_arrival_step), (2, Some(20.0)));
        let text = b.to_string();
        assert!(text.contains("2 of 3 episodes end beyond 5 cm; 1 of them"), "{text}");
        assert!(text.contains("ending at: 5–10 cm 1, 10–20 cm 0, 20–40 cm 1, 40–80 cm 0, beyond 80 cm 0"), "{text}");
        assert!(text.contains(&format!("{} 1", j0.name)) && !text.contains(&format!("{} 0", j1.name)), "{text}");
    }

    #[test]
    fn non_finite_distances_count_as_far_failures() {
        let chain = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap().chain;
        let finals = EpisodeFinals {
            distance: vec![Real::NAN, Real::INFINITY, 0.15],
            speed: vec![0.0; 3],
            angle: vec![0.0; 3],
            collided: vec![false; 3],
            joints: vec![0.0; 6],
            arrival: vec![None; 3],
        };
        let b = FailureBreakdown::of(&chain, &finals);
        assert_eq!((b.failures, b.by_distance), (3, [0, 1, 0, 0, 2]));
    }
}
