//! Criterion benches of the hot loop on the CPU: FK + Jacobian + DLS for one configuration, and
//! the whole batched env step (no policy) for Panda at 10,000 environments.
//!
//! `cargo bench --bench env_step`; `reachrl bench` prints the full table.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::env::{measure, Control, EnvParams, Task};
use reachrl::math::{Quat, Vec3};
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn kinematics(c: &mut Criterion) {
    let robot = load_robot("panda").unwrap();
    let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
    spec.samples = 5_000;
    let ws = Workspace::sample(&robot.chain, &spec, None);
    let mut g = c.benchmark_group("fk+jacobian+dls");
    g.throughput(Throughput::Elements(1));
    for task in [Task::Reach, Task::Pose] {
        let p = EnvParams::new(task, Control::Hybrid);
        let target = (Vec3::from_array(ws.pos[1]), Quat::from_array(ws.quat[1]));
        g.bench_function(format!("panda/{task:?}"), |b| {
            b.iter(|| measure(&robot.chain, &p, std::hint::black_box(ws.joints(0)), target.0, target.1))
        });
    }
    g.finish();
}

fn env_step(c: &mut Criterion) {
    let robot = load_robot("panda").unwrap();
    let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
    spec.samples = 50_000;
    let ws = Arc::new(Workspace::sample(&robot.chain, &spec, None));
    let n = 10_000;
    let mut g = c.benchmark_group("env step");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    for task in [Task::Reach, Task::Pose] {
        for threads in [1, 2] {
            let mut env =
                CpuBackend::new(robot.chain.clone(), EnvParams::new(task, Control::Hybrid), ws.clone(), n, 0, threads);
            env.reset();
            let actions = vec![0.0; n * robot.chain.dof()];
            g.bench_function(format!("panda/{task:?}/{n} envs/{threads} threads"), |b| b.iter(|| env.step(&actions)));
        }
    }
    g.finish();
}

criterion_group!(benches, kinematics, env_step);
criterion_main!(benches);
