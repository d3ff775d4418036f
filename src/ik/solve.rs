//! The batched solve: each target iterated by the damped least-squares step from its start
//! configuration until within tolerance (no intermediate collision checks), on any
//! [`EnvBackend`], and the pick of the best of several starts.

use serde::Serialize;

use crate::backend::{EnvBackend, EnvState};
use crate::env::params::{Base, JointLimitParams};
use crate::env::{Control, EnvParams, Task};
use crate::kinematics::{forward, orientation_difference, rotation_angle, JointFrames};
use crate::math::{Quat, Real, Vec3};
use crate::robot::Chain;

/// IK settings.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct IkOptions {
    /// Position tolerance (m).
    pub tol_pos: Real,
    /// Orientation tolerance (rad), for pose targets.
    pub tol_rot: Real,
    /// Iterations at most.
    pub max_iters: u32,
    /// Damping k of the DLS step: larger is steadier near singularities, slower elsewhere.
    pub damping: Real,
    /// Step: `q += step · J⁺ e` (1 = a full damped Gauss–Newton step), limited per iteration by
    /// the joint velocity limits × 0.1 s.
    pub step: Real,
    /// Iterations between convergence checks (a readback on the GPU).
    pub check_every: u32,
    /// The step: plain DLS, or Agent 6's (DLS with joint-limit handling away from the target),
    /// which solves a few more targets at the default restarts (`docs/results.md`).
    pub base: Base,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tol_pos: 1e-3,
            tol_rot: 0.05,
            max_iters: 300,
            damping: 0.05,
            step: 1.0,
            check_every: 10,
            base: Base::Nullspace(JointLimitParams::default()),
        }
    }
}

/// One target: a position, and an orientation for pose IK.
#[derive(Clone, Copy, Debug)]
pub struct IkTarget {
    /// Position (m, base frame).
    pub pos: [Real; 3],
    /// Orientation (x, y, z, w), if the orientation is constrained.
    pub quat: Option<[Real; 4]>,
}

/// The result for one target.
#[derive(Clone, Debug, Serialize)]
pub struct IkSolution {
    /// Joint values found.
    pub q: Vec<Real>,
    /// Final position error (m).
    pub pos_err: Real,
    /// Final orientation error (rad); 0 for position-only targets.
    pub rot_err: Real,
    /// Within tolerance.
    pub success: bool,
    /// Iterations until within tolerance (or the maximum).
    pub iterations: u32,
}

/// The environment parameters that make one env step one IK iteration.
pub fn ik_params(pose: bool, opts: &IkOptions) -> EnvParams {
    let mut p = EnvParams::new(if pose { Task::Pose } else { Task::Reach }, Control::Pinv);
    p.dt = 0.1;
    p.gain = opts.step / p.dt;
    p.damping = opts.damping;
    p.episode_len = u32::MAX;
    p.base = opts.base;
    p
}

/// Errors of configuration `q` against `t`.
pub fn errors(chain: &Chain, q: &[Real], t: &IkTarget) -> (Real, Real) {
    let mut f = JointFrames::default();
    let ee = forward(chain, q, &mut f);
    let pos_err = (Vec3::from_array(t.pos) - ee.translation).length();
    let rot_err = match t.quat {
        Some(tq) => {
            rotation_angle(orientation_difference(Quat::from_mat3a(&ee.matrix3).normalize(), Quat::from_array(tq)))
        }
        None => 0.0,
    };
    (pos_err, rot_err)
}

/// Solves each of `targets` from its start configuration (`starts` `(n, dof)` row-major) on
/// `backend`, which must have one environment per target and be built with [`ik_params`].
pub fn solve(
    backend: &mut dyn EnvBackend,
    chain: &Chain,
    starts: &[Real],
    targets: &[IkTarget],
    opts: &IkOptions,
) -> Vec<IkSolution> {
    let n = targets.len();
    let dof = chain.dof();
    assert_eq!(backend.n_envs(), n, "one environment per target");
    let mut s = EnvState::zeros(n, dof);
    for e in 0..n {
        for k in 0..dof {
            s.q[k * n + e] = starts[e * dof + k];
        }
        let quat = targets[e].quat.unwrap_or([0.0, 0.0, 0.0, 1.0]);
        for k in 0..3 {
            s.target_pos[k * n + e] = targets[e].pos[k];
        }
        for k in 0..4 {
            s.target_quat[k * n + e] = quat[k];
        }
    }
    // The DLS velocity of the start is computed by the first step (the observation is unused).
    let dim = backend.layout().dim();
    backend.restore(s, vec![0.0; n * dim]);
    let mut solved: Vec<Option<IkSolution>> = vec![None; n];
    let mut it = 0;
    let mut last_q = vec![0.0; n * dof];
    while it < opts.max_iters && solved.iter().any(Option::is_none) {
        let steps = opts.check_every.min(opts.max_iters - it);
        backend.advance(steps);
        it += steps;
        let (state, _) = backend.snapshot();
        last_q.clone_from(&state.q);
        for e in 0..n {
            if solved[e].is_some() {
                continue;
            }
            let q: Vec<Real> = (0..dof).map(|k| state.q[k * n + e]).collect();
            let (pe, re) = errors(chain, &q, &targets[e]);
            if pe < opts.tol_pos && (targets[e].quat.is_none() || re < opts.tol_rot) {
                solved[e] = Some(IkSolution { q, pos_err: pe, rot_err: re, success: true, iterations: it });
            }
        }
    }
    (0..n)
        .map(|e| match solved[e].take() {
            Some(s) => s,
            None => {
                let q: Vec<Real> = (0..dof).map(|k| last_q[k * n + e]).collect();
                let (pos_err, rot_err) = errors(chain, &q, &targets[e]);
                IkSolution { q, pos_err, rot_err, success: false, iterations: it }
            }
        })
        .collect()
}

/// Keeps, for each of `n` targets solved from `restarts` starts each (target-major), the first
/// successful solution, else the one closest in position.
pub fn best_of(solutions: Vec<IkSolution>, restarts: usize) -> Vec<IkSolution> {
    let mut out = Vec::with_capacity(solutions.len() / restarts.max(1));
    let mut it = solutions.into_iter().peekable();
    while it.peek().is_some() {
        let group: Vec<IkSolution> = it.by_ref().take(restarts).collect();
        let pick = group.iter().position(|s| s.success).unwrap_or_else(|| {
            (0..group.len()).min_by(|&a, &b| group[a].pos_err.total_cmp(&group[b].pos_err)).unwrap_or(0)
        });
        out.push(group.into_iter().nth(pick).expect("non-empty group"));
    }
    out
}
