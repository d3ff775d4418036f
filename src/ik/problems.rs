//! The problems a batched IK solve runs: reachable targets drawn from a workspace, and each
//! target repeated once per start configuration.

use super::IkTarget;
use crate::math::Real;
use crate::rng::{index, pcg4d, Stream};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// Seed of the random targets' draw from the workspace (fixed, so `--random N` is reproducible).
const TARGET_SEED: u32 = 7;
/// Seed of the workspace configurations that restarts begin from.
const RESTART_SEED: u32 = 11;

/// `n` reachable targets: end-effector poses of workspace points drawn with a fixed seed, with
/// the orientation constrained when `pose`.
pub fn random_targets(ws: &Workspace, n: u32, pose: bool) -> Vec<IkTarget> {
    (0..n)
        .map(|i| {
            let j = index(pcg4d(TARGET_SEED, i, 0, Stream::TestEpisodes as u32)[0], ws.len() as u32) as usize;
            IkTarget { pos: ws.pos[j], quat: pose.then_some(ws.quat[j]) }
        })
        .collect()
}

/// One solve's problems, target-major: `restarts` rows per target.
#[derive(Clone, Debug)]
pub struct IkProblems {
    /// Start configurations `(n, dof)` row-major.
    pub starts: Vec<Real>,
    /// The target of each row.
    pub targets: Vec<IkTarget>,
}

/// Each of `targets` from `restarts` starts: the middle of the joint ranges first, then
/// workspace configurations drawn with a fixed seed (the order [`best_of`](super::best_of)
/// reads them in).
pub fn with_restarts(chain: &Chain, ws: &Workspace, targets: &[IkTarget], restarts: usize) -> IkProblems {
    let dof = chain.dof();
    let mut starts = Vec::with_capacity(targets.len() * restarts * dof);
    let mut expanded = Vec::with_capacity(targets.len() * restarts);
    for (i, t) in targets.iter().enumerate() {
        for r in 0..restarts {
            if r == 0 {
                starts.extend((0..dof).map(|k| {
                    let (lo, hi) = chain.sample_range(k);
                    0.5 * (lo + hi)
                }));
            } else {
                let j = index(pcg4d(RESTART_SEED, i as u32, r as u32, Stream::TestEpisodes as u32)[0], ws.len() as u32)
                    as usize;
                starts.extend_from_slice(ws.joints(j));
            }
            expanded.push(*t);
        }
    }
    IkProblems { starts, targets: expanded }
}
