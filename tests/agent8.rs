//! Agent 8 — planned joint paths to a collision-free IK goal, then DLS — on the Panda's
//! collision-aware test episodes, beside Agent 7.

use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, DamperParams, EnvParams, Task};
use reachrl::eval::pinv::{evaluate_pinv, evaluate_planner, PinvSetup};
use reachrl::plan::agent8::PlannerParams;
use reachrl::robot::load_robot;
use reachrl::workspace::WorkspaceSpec;

#[test]
fn agent_8_plans_round_self_collisions_on_the_panda() {
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let spec = WorkspaceSpec::for_robot(&robot.config, 40_000, 0);
    let base = Base::Nullspace(JointLimitParams::default());
    let env = EnvParams { base, damper: DamperParams::AGENT7, ..EnvParams::new(Task::Reach, Control::Pinv) };
    let setup = PinvSetup { validation: false, ..PinvSetup::validation(env, true, 200) };
    let (a8, plans) = evaluate_planner(&robot, &spec, cache.path(), &setup, &PlannerParams::default()).unwrap();
    let a7 = evaluate_pinv(&robot, &spec, cache.path(), &setup).unwrap().metrics;
    let m = a8.metrics;
    eprintln!(
        "agent 8: SR@1cm {:.3}, collision rate {:.3}, {} by RRT-Connect, no plan {:?}, {:.2} ms per episode; agent 7: SR@1cm {:.3}",
        m.sr_1cm,
        m.collision_rate.unwrap(),
        plans.rrt,
        plans.failures,
        1e3 * plans.mean_seconds,
        a7.sr_1cm
    );
    assert_eq!(plans.episodes, 200);
    assert!(m.sr_1cm >= 0.97 && m.sr_1cm > a7.sr_1cm, "agent 8 SR@1cm {} vs agent 7 {}", m.sr_1cm, a7.sr_1cm);
    assert!(m.collision_rate.unwrap() <= 0.01, "collision rate {}", m.collision_rate.unwrap());
    assert!(plans.failures.iter().sum::<usize>() <= 4, "{:?}", plans.failures);
}
