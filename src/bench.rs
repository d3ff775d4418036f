//! Throughput measurements printed by `reachrl bench` (criterion benches in `benches/` time the
//! same code paths).

use std::sync::Arc;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::backend::{CpuBackend, EnvBackend};
use crate::env::{measure, Control, EnvParams, Task};
use crate::math::{Quat, Vec3};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// One measured cell.
#[derive(Clone, Debug, Serialize)]
pub struct Throughput {
    /// What was measured ("fk+jacobian+dls" or "env step").
    pub what: String,
    /// Task.
    pub task: Task,
    /// Environments.
    pub n_envs: usize,
    /// Worker threads.
    pub threads: usize,
    /// Environment-steps per second.
    pub steps_per_s: f64,
    /// Nanoseconds per environment-step (wall time × threads / steps: CPU cost per step).
    pub ns_per_step_per_thread: f64,
}

fn finish(what: &str, task: Task, n_envs: usize, threads: usize, steps: u64, elapsed: Duration) -> Throughput {
    let s = elapsed.as_secs_f64();
    Throughput {
        what: what.to_owned(),
        task,
        n_envs,
        threads,
        steps_per_s: steps as f64 / s,
        ns_per_step_per_thread: s * 1e9 * threads as f64 / steps as f64,
    }
}

/// Repeats `f` (which performs `per_call` env-steps) for at least `min_time`, after one warm-up.
fn time_loop(min_time: Duration, per_call: u64, mut f: impl FnMut()) -> (u64, Duration) {
    f();
    let start = Instant::now();
    let mut steps = 0;
    while start.elapsed() < min_time {
        f();
        steps += per_call;
    }
    (steps, start.elapsed())
}

/// FK + Jacobian + DLS alone, for `n_envs` configurations from the workspace.
pub fn kinematics_throughput(
    chain: &Chain,
    ws: &Workspace,
    task: Task,
    n_envs: usize,
    threads: usize,
    min_time: Duration,
) -> Throughput {
    let params = EnvParams::new(task, Control::Hybrid);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let pick = |e: usize| e * 7919 % ws.len();
    let (steps, elapsed) = time_loop(min_time, n_envs as u64, || {
        pool.install(|| {
            (0..n_envs).into_par_iter().with_min_len(64).for_each(|e| {
                let i = pick(e);
                let t = pick(e + 1);
                let m =
                    measure(chain, &params, ws.joints(i), Vec3::from_array(ws.pos[t]), Quat::from_array(ws.quat[t]));
                std::hint::black_box(m.qd_pinv);
            })
        })
    });
    finish("fk+jacobian+dls", task, n_envs, threads, steps, elapsed)
}

/// The whole batched env step (hybrid control, zero corrective action: no policy).
pub fn env_step_throughput(
    chain: &Chain,
    ws: &Arc<Workspace>,
    task: Task,
    n_envs: usize,
    threads: usize,
    min_time: Duration,
) -> Throughput {
    let params = EnvParams::new(task, Control::Hybrid);
    let mut env = CpuBackend::new(chain.clone(), params, ws.clone(), n_envs, 0, threads);
    env.reset();
    let actions = vec![0.0; n_envs * chain.dof()];
    let (steps, elapsed) = time_loop(min_time, n_envs as u64, || env.step(&actions));
    finish("env step", task, n_envs, threads, steps, elapsed)
}
