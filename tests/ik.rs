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

/// `reachrl ik --random` writes the targets beside the solutions: the position (and, for pose
/// targets, the quaternion) each row was solved for, with the orientation columns and error left
/// empty where the orientation is free; a solved row's joints reach its target.
#[test]
fn random_targets_are_written_beside_their_solutions() {
    let dir = tempfile::tempdir().unwrap();
    let r = load_robot("panda").unwrap();
    for pose in [false, true] {
        let out = dir.path().join(format!("pose{pose}.csv"));
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"));
        c.args(["ik", "--robot", "panda", "--random", "20", "--samples", "5000", "--cache-dir"])
            .arg(dir.path().join("cache"))
            .arg("--out")
            .arg(&out);
        if pose {
            c.arg("--pose");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let joints: Vec<&str> = r.chain.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            header[..12],
            [
                "row",
                "success",
                "pos_err_m",
                "rot_err_rad",
                "iterations",
                "target_x",
                "target_y",
                "target_z",
                "target_qw",
                "target_qx",
                "target_qy",
                "target_qz"
            ]
        );
        assert_eq!(header[12..], joints[..]);
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 20);
        let mut solved = 0;
        for row in &rows {
            assert_eq!(row.len(), header.len(), "{row:?}");
            let num = |i: usize| row[i].parse::<f32>().unwrap();
            let quat: Vec<&str> = row[8..12].to_vec();
            if pose {
                let q: Vec<f32> = quat.iter().map(|v| v.parse().unwrap()).collect();
                assert!((q.iter().map(|v| v * v).sum::<f32>() - 1.0).abs() < 1e-4, "unit quaternion: {row:?}");
                assert!(num(3) >= 0.0);
            } else {
                assert_eq!((row[3], quat), ("", vec!["", "", "", ""]), "orientation free: {row:?}");
            }
            let target = [num(5), num(6), num(7)];
            let q: Vec<f32> = (12..row.len()).map(num).collect();
            let tq = pose.then(|| glam::Quat::from_xyzw(num(9), num(10), num(11), num(8)).to_array());
            let (pe, _) = errors(&r.chain, &q, &IkTarget { pos: target, quat: tq });
            assert!((pe - num(2)).abs() < 3e-5, "the error is measured against the written target: {row:?}");
            if row[1] == "1" {
                solved += 1;
                assert!(pe < 1e-3, "{row:?}");
            }
        }
        assert!(solved >= 15, "{solved}/20 solved");
    }
}
