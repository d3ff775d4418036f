//! Agent 6 — DLS with joint-limit handling — against Agent 5 on validation episodes (its GPU
//! twin is checked in `tests/gpu_parity.rs`).

use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, EnvParams, Task};
use reachrl::eval::pinv::{evaluate_pinv, PinvSetup};
use reachrl::robot::load_robot;
use reachrl::workspace::WorkspaceSpec;

fn setup(base: Base) -> PinvSetup {
    PinvSetup::validation(EnvParams { base, ..EnvParams::new(Task::Reach, Control::Pinv) }, false, 300)
}

/// Agent 5's failures end with a joint at a limit (docs/results.md); holding joints back from
/// their limits and pulling them toward mid-range in the null space wins many of them back.
#[test]
fn agent_6_reaches_more_targets_than_agent_5_on_the_panda() {
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let spec = WorkspaceSpec::for_robot(&robot.config, 40_000, 0);
    let run = |base| evaluate_pinv(&robot, &spec, cache.path(), &setup(base)).unwrap().metrics;
    let (a5, a6) = (run(Base::Dls), run(Base::Nullspace(JointLimitParams::default())));
    eprintln!("SR@1cm: agent 5 {:.3}, agent 6 {:.3}; MAE {:.2} / {:.2} cm", a5.sr_1cm, a6.sr_1cm, a5.mae_cm, a6.mae_cm);
    assert!(a6.sr_1cm > a5.sr_1cm + 0.05, "agent 6 {} vs agent 5 {}", a6.sr_1cm, a5.sr_1cm);
    assert!(a6.mae_cm < a5.mae_cm);
    // With every term off it is Agent 5.
    let off = run(Base::Nullspace(JointLimitParams { gain: 0.0, weighting: 0.0, handover: 0.0 }));
    assert!((off.sr_1cm - a5.sr_1cm).abs() < 1e-6 && (off.mae_cm - a5.mae_cm).abs() < 1e-3);
}
