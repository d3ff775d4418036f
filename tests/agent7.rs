//! Agent 7 — Agent 6 with the self-collision velocity damper — against Agents 5 and 6 on
//! collision-aware validation episodes (its GPU twin is checked in `tests/gpu_parity.rs`).

use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, DamperParams, EnvParams, Task};
use reachrl::eval::pinv::{evaluate_pinv, PinvSetup};
use reachrl::robot::load_robot;
use reachrl::workspace::WorkspaceSpec;

mod common;

fn setup(base: Base, damper: DamperParams, collisions: bool) -> PinvSetup {
    PinvSetup::validation(EnvParams { base, damper, ..EnvParams::new(Task::Reach, Control::Pinv) }, collisions, 300)
}

/// On the Panda a fifth of Agent 5's collision-aware episodes end in a self-collision
/// (docs/results.md); holding the nearest link pairs apart by their distance gradients avoids
/// nearly all of them, and the episodes they would have ended go on to the target.
#[test]
fn agent_7_avoids_the_collisions_of_agents_5_and_6_on_the_panda() {
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let spec = WorkspaceSpec::for_robot(&robot.config, 40_000, 0);
    let run = |base, damper, collisions| {
        evaluate_pinv(&robot, &spec, cache.path(), &setup(base, damper, collisions)).unwrap().metrics
    };
    let limits = Base::Nullspace(JointLimitParams::default());
    let a5 = run(Base::Dls, DamperParams::OFF, true);
    let a6 = run(limits, DamperParams::OFF, true);
    let a7 = run(limits, DamperParams::AGENT7, true);
    let rate = |m: &reachrl::eval::Metrics| m.collision_rate.unwrap();
    eprintln!(
        "collision rate: agent 5 {:.3}, agent 6 {:.3}, agent 7 {:.3}; SR@5cm {:.3} / {:.3} / {:.3}",
        rate(&a5),
        rate(&a6),
        rate(&a7),
        a5.sr_5cm,
        a6.sr_5cm,
        a7.sr_5cm
    );
    assert!(rate(&a5) > 0.1, "agent 5 collides in {}", rate(&a5));
    assert!(rate(&a7) < 0.25 * rate(&a5) && rate(&a7) < 0.25 * rate(&a6), "agent 7 collides in {}", rate(&a7));
    assert!(a7.sr_5cm > a6.sr_5cm + 0.03, "agent 7 SR@5cm {} vs agent 6 {}", a7.sr_5cm, a6.sr_5cm);
    // The damper reads the sphere model with collisions off too; switched off it is Agent 6.
    let free6 = run(limits, DamperParams::OFF, false);
    let off = run(limits, DamperParams { influence: 0.0, ..DamperParams::AGENT7 }, false);
    assert!((off.sr_1cm - free6.sr_1cm).abs() < 1e-6 && (off.mae_cm - free6.mae_cm).abs() < 1e-4);
    let free7 = run(limits, DamperParams::AGENT7, false);
    assert!(free7.sr_5cm > free6.sr_5cm - 0.02, "collisions off: agent 7 {} vs agent 6 {}", free7.sr_5cm, free6.sr_5cm);
}

/// The damper reads the sphere model: every backend refuses it without one, naming what would
/// be valid (the WGSL twin of the damper is checked in `tests/gpu_parity.rs`).
#[test]
fn the_damper_needs_a_sphere_model_on_every_backend() {
    use reachrl::backend::BackendKind;
    let params = EnvParams { damper: DamperParams::AGENT7, ..EnvParams::new(Task::Reach, Control::Pinv) };
    for kind in [BackendKind::Cpu, BackendKind::GpuSoftware, BackendKind::Auto] {
        let err = common::planar_backend(kind, params, false).unwrap_err();
        assert!(err.contains("damper") && err.contains("collision model"), "{kind:?}: {err}");
    }
    assert!(common::planar_backend(BackendKind::Cpu, params, true).unwrap().starts_with("cpu"));
}
