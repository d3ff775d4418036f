//! Batched IK: reachable targets are solved to tolerance, and the reported errors are the FK
//! errors of the returned configurations.

use std::sync::Arc;

use reachrl::backend::CpuBackend;
use reachrl::ik::{errors, ik_params, solve, IkOptions, IkTarget};
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

#[test]
fn reachable_targets_are_solved_to_tolerance() {
    let r = load_robot("panda").unwrap();
    let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
    spec.samples = 20_000;
    let ws = Arc::new(Workspace::sample(&r.chain, &spec, None));
    let n = 200;
    let targets: Vec<IkTarget> =
        (0..n).map(|i| IkTarget { pos: ws.pos[i * 37], quat: Some(ws.quat[i * 37]) }).collect();
    // Start every problem from the middle of the joint ranges (as `reachrl ik` does first).
    let mid: Vec<f32> =
        (0..r.chain.dof()).map(|k| 0.5 * (r.chain.sample_range(k).0 + r.chain.sample_range(k).1)).collect();
    let starts: Vec<f32> = (0..n).flat_map(|_| mid.clone()).collect();
    let opts = IkOptions::default();
    let mut env = CpuBackend::new(r.chain.clone(), ik_params(true, &opts), ws.clone(), n, 0, 2);
    let sol = solve(&mut env, &r.chain, &starts, &targets, &opts);
    let solved = sol.iter().filter(|s| s.success).count();
    // Measured: 86% of 10,000 such targets from this single start (`reachrl ik --restarts 1`).
    assert!(solved >= 150, "only {solved}/{n} solved from one start each");
    for (s, t) in sol.iter().zip(&targets) {
        let (pe, re) = errors(&r.chain, &s.q, t);
        assert!((pe - s.pos_err).abs() < 1e-6 && (re - s.rot_err).abs() < 1e-6);
        if s.success {
            assert!(pe < opts.tol_pos && re < opts.tol_rot, "{pe} m, {re} rad");
            for (k, j) in r.chain.joints.iter().enumerate() {
                assert!(
                    !j.is_limited() || (s.q[k] >= j.lower && s.q[k] <= j.upper),
                    "joint {} outside its limits",
                    j.name
                );
            }
        }
    }
}
