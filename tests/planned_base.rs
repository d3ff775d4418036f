//! Agent 8 as a learned agent's base (`[env] base = "planner"`): with zero actions the planned
//! environments run `eval --agent planner`'s episodes exactly; the observation shows the path
//! velocity the environment commands; a run on the base resumes bit for bit, trackers and all.

use std::path::Path;

use reachrl::config::TrainConfig;
use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, DamperParams, EnvParams, Task};
use reachrl::eval::pinv::{evaluate_planner, PinvSetup};
use reachrl::eval::{evaluate, Metrics};
use reachrl::plan::agent8::PlannerParams;
use reachrl::robot::{load_robot, Robot};
use reachrl::run::World;
use reachrl::train::Trainer;
use reachrl::workspace::WorkspaceSpec;

const SAMPLES: u32 = 20_000;

/// The Panda on Agent 8's base with collisions on; `extra` holds further sections.
fn config(extra: &str) -> TrainConfig {
    let text = format!(
        r#"
name = "planned"
robot = "panda"
task = "reach"
agent = 3
collisions = true
seed = 2
threads = 2
total_steps = 1600

[env]
base = "planner"
damper = {{ influence = 0.03, safety = 0.01, gain = 1.0 }}

[workspace]
samples = {SAMPLES}
{extra}"#
    );
    TrainConfig::parse(&text, Path::new("planned.toml")).unwrap()
}

/// The config without extra sections, its robot, a workspace cache and the run's world.
fn panda_world() -> (TrainConfig, Robot, tempfile::TempDir, World) {
    let cfg = config("");
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let world = World::load(&cfg, &robot, Some(&cache.path().to_path_buf())).unwrap();
    (cfg, robot, cache, world)
}

#[test]
fn zero_actions_on_the_planned_base_run_agent_8s_episodes() {
    let (cfg, robot, cache, world) = panda_world();
    let episodes = 100;
    let (starts, targets) = world.test_episodes(episodes);
    let params = cfg.env_params();
    let (mut env, device) = world.environments(&cfg, &robot.chain, params, episodes).unwrap();
    assert!(device.contains("planned by Agent 8"), "{device}");
    let dof = robot.chain.dof();
    let zero = |_: &[f32], a: &mut Vec<f32>| {
        a.clear();
        a.resize(episodes * dof, 0.0);
    };
    let f = evaluate(env.as_mut(), &starts, &targets, params.episode_len, zero);
    let planned = Metrics::from_finals(&f.distance, &f.speed, &f.angle, &f.collided, false, true);

    let spec = WorkspaceSpec::for_robot(&robot.config, SAMPLES, cfg.workspace.seed);
    let base = Base::Nullspace(JointLimitParams::default());
    let a7 = EnvParams { base, damper: DamperParams::AGENT7, ..EnvParams::new(Task::Reach, Control::Pinv) };
    let setup = PinvSetup { validation: false, ..PinvSetup::validation(a7, true, episodes) };
    let (a8, plans) = evaluate_planner(&robot, &spec, cache.path(), &setup, &PlannerParams::default()).unwrap();
    eprintln!("planned base, zero actions: {planned:?}\nagent 8: {:?} ({} by RRT-Connect)", a8.metrics, plans.rrt);
    assert_eq!(planned, a8.metrics, "the same episodes end the same way");
    assert!(planned.sr_1cm >= 0.97, "{planned:?}");
}

#[test]
fn the_observation_shows_the_path_velocity_the_environment_commands() {
    let (cfg, robot, _cache, world) = panda_world();
    let n = 16;
    let params = cfg.env_params();
    let (mut env, _) = world.environments(&cfg, &robot.chain, params, n).unwrap();
    // The same environments without plans: the base controller's velocities.
    let unplanned = TrainConfig { env: Default::default(), ..cfg.clone() };
    let (mut plain, _) = world.environments(&unplanned, &robot.chain, params, n).unwrap();
    env.reset();
    plain.reset();
    let layout = env.layout();
    let (dim, dof) = (layout.dim(), layout.dof);
    let pinv = layout.slices().into_iter().find(|s| s.name == "qd_pinv").unwrap().start;
    let (a, b) = (&env.outputs().obs, &plain.outputs().obs);
    let base_entries = |e: usize| (0..dim).filter(move |&i| i < pinv || i >= pinv + dof).map(move |i| e * dim + i);
    assert!((0..n).all(|e| base_entries(e).all(|i| a[i] == b[i])), "the same episodes start");
    let differs = (0..n).filter(|&e| (0..dof).any(|k| (a[e * dim + pinv + k] - b[e * dim + pinv + k]).abs() > 1e-4));
    assert!(differs.count() > n / 2, "the planned base shows the base controller's velocity");
    let action = 0.05;
    let mut moved_on_paths = 0;
    for _ in 0..40 {
        let (before, _) = env.snapshot();
        let shown = env.outputs().obs.clone();
        env.step(&vec![action; n * dof]);
        let (after, _) = env.snapshot();
        let o = env.outputs();
        for e in (0..n).filter(|&e| o.terminated[e] == 0 && o.truncated[e] == 0) {
            // The kinematic actuator moves each joint by the command times dt: what the
            // observation showed as the base velocity, plus the action.
            for k in 0..dof {
                let moved = (after.q[k * n + e] - before.q[k * n + e]) / params.dt;
                let commanded = shown[e * dim + pinv + k] + action;
                let limit = robot.chain.joints[k].velocity;
                if commanded.abs() < limit {
                    assert!(
                        (moved - commanded).abs() < 2e-3,
                        "env {e} joint {k}: moved {moved}, commanded {commanded}"
                    );
                }
            }
            moved_on_paths += 1;
        }
    }
    assert!(moved_on_paths > 0);
}

#[test]
fn a_run_on_the_planned_base_resumes_bit_for_bit() {
    let extra = r#"
[ppo]
n_envs = 8
n_steps = 50
batch_size = 100
epochs = 2
[checkpoint]
every = 1
keep = 2
[curriculum]
eval_every = 400
eval_episodes = 8
[eval]
episodes = 8
"#;
    // Short episodes, so checkpoints fall in the middle of episodes that follow their paths.
    let config = || {
        let mut c = config(extra);
        c.env.episode_len = 30;
        c
    };
    let cache = tempfile::tempdir().unwrap();
    let cache_dir = cache.path().to_path_buf();
    let straight = tempfile::tempdir().unwrap();
    let mut a = Trainer::create(config(), straight.path(), Some(&cache_dir)).unwrap();
    assert!(a.run(None, false).unwrap().finished);
    let split = tempfile::tempdir().unwrap();
    let mut b = Trainer::create(config(), split.path(), Some(&cache_dir)).unwrap();
    assert_eq!(b.run(Some(2), false).unwrap().iterations_run, 2);
    drop(b);
    let mut b = Trainer::resume(&split.path().join("planned"), Some(&cache_dir)).unwrap();
    assert!(b.run(None, false).unwrap().finished);
    assert!(a.policy.ac.params == b.policy.ac.params, "weights differ after resume");
    assert_eq!(a.state(), b.state());
}
