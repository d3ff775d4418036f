//! Criterion benches of the hot loop on the CPU: FK + Jacobian + DLS for one configuration (the
//! scalar reference) and for 10,000 at once on every kernel this processor has, and the whole
//! batched env step (no policy) for Panda on every kernel, for one environment (the fixed cost of
//! a call) and for 10,000.
//!
//! `cargo bench --bench env_step`; `reachrl bench` prints the full table.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use reachrl::backend::cpu::{measure_batch, Kernel};
use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::env::{measure, Control, EnvParams, Task};
use reachrl::math::{Quat, Vec3};
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn kinematics(c: &mut Criterion) {
    let robot = load_robot("panda").unwrap();
    let chain = &robot.chain;
    let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
    spec.samples = 5_000;
    let ws = Workspace::sample(chain, &spec, None);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let (dof, n) = (chain.dof(), 10_000);
    let soa = |rows: usize, f: &dyn Fn(usize, usize) -> f32| (0..rows * n).map(|i| f(i / n, i % n)).collect::<Vec<_>>();
    let q = soa(dof, &|k, e| ws.joints(e % ws.len())[k]);
    let tp = soa(3, &|k, e| ws.pos[(e + 1) % ws.len()][k]);
    let tq = soa(4, &|k, e| ws.quat[(e + 1) % ws.len()][k]);
    let mut qd = vec![0.0; dof * n];
    let mut g = c.benchmark_group("fk+jacobian+dls");
    for task in [Task::Reach, Task::Pose] {
        let p = EnvParams::new(task, Control::Hybrid);
        let target = (Vec3::from_array(ws.pos[1]), Quat::from_array(ws.quat[1]));
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("panda/{task:?}/one configuration"), |b| {
            b.iter(|| measure(chain, &p, std::hint::black_box(ws.joints(0)), target.0, target.1))
        });
        g.throughput(Throughput::Elements(n as u64));
        for kernel in Kernel::all_available() {
            g.bench_function(format!("panda/{task:?}/{n} configurations/{}", kernel.name()), |b| {
                b.iter(|| measure_batch(kernel, &pool, chain, &p, &q, &tp, &tq, &mut qd))
            });
        }
    }
    g.finish();
}

fn env_step(c: &mut Criterion) {
    let robot = load_robot("panda").unwrap();
    let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
    spec.samples = 50_000;
    let ws = Arc::new(Workspace::sample(&robot.chain, &spec, None));
    let mut g = c.benchmark_group("env step");
    g.sample_size(20);
    for task in [Task::Reach, Task::Pose] {
        for kernel in Kernel::all_available() {
            for (n, threads) in [(1, 1), (10_000, 1), (10_000, 2)] {
                let p = EnvParams::new(task, Control::Hybrid);
                let mut env = CpuBackend::new(robot.chain.clone(), p, ws.clone(), n, 0, threads).with_kernel(kernel);
                env.reset();
                let actions = vec![0.0; n * robot.chain.dof()];
                g.throughput(Throughput::Elements(n as u64));
                let name = format!("panda/{task:?}/{n} envs/{threads} threads/{}", kernel.name());
                g.bench_function(name, |b| b.iter(|| env.step(&actions)));
            }
        }
    }
    g.finish();
}

criterion_group!(benches, kinematics, env_step);
criterion_main!(benches);
