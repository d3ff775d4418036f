//! `reachrl bench`: kinematics and environment-step throughput on the CPU (and the GPU kernel
//! with `--backend`), PPO-update and whole-training throughput with `--ppo`.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use super::common::{maybe_json, WorkspaceArgs};
use crate::backend::gpu::{AdapterChoice, GpuContext};
use crate::backend::BackendKind;
use crate::bench::{
    collision_throughput, env_step_throughput, gpu_env_step_throughput, ik_throughput, kinematics_throughput,
    policy_forward_throughput, ppo_update_throughput, rollout_throughput, training_throughput, Throughput,
};
use crate::collision::CollisionModel;
use crate::env::Task;
use crate::error::{Error, Result};
use crate::figure::number::thousands;
use crate::policy::matmul::Precision;
use crate::report::table::Table;
use crate::robot::load_robot;

/// Arguments of `reachrl bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot to measure.
    #[arg(long, default_value = "panda")]
    robot: String,
    /// Environment counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,100,1000,10000")]
    envs: Vec<usize>,
    /// Thread counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
    /// Tasks, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "reach,pose")]
    tasks: Vec<Task>,
    /// Measure the environment step on the GPU too: `gpu` (hardware) or `gpu-software` (llvmpipe).
    #[arg(long, value_enum)]
    backend: Option<BackendKind>,
    /// Also measure rollout throughput with the policy (CPU, and the GPU lockstep rollout with
    /// --backend) for these environment counts, over this many steps.
    #[arg(long, value_delimiter = ',')]
    rollout_envs: Vec<usize>,
    /// Steps of the rollout measurement.
    #[arg(long, default_value_t = 20)]
    rollout_steps: usize,
    /// Also measure the PPO update (thesis sizes: 100 × 1000 samples, minibatch 2048, 10 epochs)
    /// and whole training (2 iterations of Panda reach, agent 3).
    #[arg(long)]
    ppo: bool,
    /// Precisions of the PPO and policy measurements, comma-separated (measured side by side,
    /// interleaved).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "fp32,bf16")]
    precision: Vec<Precision>,
    /// Times each PPO measurement is repeated (interleaved across the precisions).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Also measure the self-collision test alone and the collision-aware env step (workspace
    /// points filtered to collision-free ones for every row).
    #[arg(long)]
    collisions: bool,
    /// Every benchmark (env step with and without collisions, policy forward, PPO update, whole
    /// training, rollout on the CPU and on a GPU adapter if there is one, IK), with one summary
    /// table naming the machine and the adapter.
    #[arg(long)]
    all: bool,
    /// Seconds each cell runs for.
    #[arg(long, default_value_t = 1.0)]
    seconds: f64,
    #[command(flatten)]
    ws: WorkspaceArgs,
    /// Also write the figures as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(serde::Serialize)]
struct PpoBench {
    threads: usize,
    precision: Precision,
    kernel: &'static str,
    repeat: usize,
    update_samples_epochs_per_s: f64,
    /// The update's products' operations over its wall time.
    update_gflops: f64,
    /// The same products alone, on the same kernel and threads: the update's limit here.
    products_gflops: f64,
    training_env_steps_per_s: f64,
}

#[derive(serde::Serialize)]
struct BenchJson {
    steps: Vec<Throughput>,
    rollouts: Vec<(BackendKind, usize, f64)>,
    ppo: Vec<PpoBench>,
    /// (measure, setting, figure) rows of `--all`.
    extra: Vec<(String, String, String)>,
}

/// Each precision's median figures over the repeats, and their ratio to the first precision's.
fn speedups(ppo: &[PpoBench]) -> String {
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut seen: Vec<Precision> = Vec::new();
    ppo.iter().for_each(|p| {
        if !seen.contains(&p.precision) {
            seen.push(p.precision)
        }
    });
    let of = |pr: Precision, f: fn(&PpoBench) -> f64| median(ppo.iter().filter(|p| p.precision == pr).map(f).collect());
    let update = |p: &PpoBench| p.update_samples_epochs_per_s;
    let train = |p: &PpoBench| p.training_env_steps_per_s;
    let (u0, t0) = (of(seen[0], update), of(seen[0], train));
    let mut t = Table::new([
        "precision (kernel)",
        "PPO update, median",
        "ratio",
        "its products alone, median",
        "update / products, median",
        "whole training, median",
        "ratio",
    ]);
    for &pr in &seen {
        let (u, tr) = (of(pr, update), of(pr, train));
        let (g, limit) = (of(pr, |p| p.update_gflops), of(pr, |p| p.products_gflops));
        let share = of(pr, |p| p.update_gflops / p.products_gflops);
        t.row([
            format!("{} ({})", pr.name(), pr.kernel().name()),
            format!("{} samples×epochs/s ({g:.1} GFLOP/s)", thousands(u as u64)),
            format!("{:.2}×", u / u0),
            format!("{limit:.1} GFLOP/s"),
            format!("{:.0} %", 100.0 * share),
            format!("{} env-steps/s", thousands(tr as u64)),
            format!("{:.2}×", tr / t0),
        ]);
    }
    t.markdown()
}

/// Counts the measured cells and says on stderr what each one measured as it ends: a bench
/// runs for many seconds, and a log should show it working.
struct Ticker {
    /// Cells measured so far.
    done: usize,
    /// Cells in all.
    total: usize,
}

impl Ticker {
    /// Reports `r` and hands it on.
    fn tick(&mut self, r: Throughput) -> Throughput {
        self.done += 1;
        eprintln!("[{}/{}] {}: {} env-steps/s", self.done, self.total, setting(&r), thousands(r.steps_per_s as u64));
        r
    }
}

/// What a cell measured: `env step, reach, 1,000 envs, 2 threads`.
fn setting(r: &Throughput) -> String {
    let on = match (r.what.contains("gpu"), r.threads) {
        (true, _) => "gpu".to_owned(),
        (false, 1) => "1 thread".to_owned(),
        (false, n) => format!("{n} threads"),
    };
    format!("{}, {}, {} envs, {on}", r.what, format!("{:?}", r.task).to_lowercase(), thousands(r.n_envs as u64))
}

/// Two lines under the table: the best env step and the best kinematics-only figure, and why
/// both are above what training reports.
fn summary_lines(results: &[Throughput]) -> String {
    let best = |what: &str| {
        results
            .iter()
            .filter(|r| r.what == what)
            .max_by(|a, b| a.steps_per_s.total_cmp(&b.steps_per_s))
            .map(|r| format!("{} env-steps/s ({})", thousands(r.steps_per_s as u64), setting(r)))
    };
    let parts: Vec<String> = [("best env step", "env step"), ("kinematics alone", "fk+jacobian+dls")]
        .into_iter()
        .filter_map(|(label, what)| best(what).map(|b| format!("{label} {b}")))
        .collect();
    format!(
        "summary: {}\nnote: fk+jacobian+dls rows time the kinematics alone; env step rows add the observation, reward, integration and resets; training's SPS (the `train` log, `--ppo` here) also pays for the policy forward pass, action sampling and the PPO update, so it is lower still",
        parts.join("; ")
    )
}

/// `--all`: everything on, the GPU kind picked from what exists.
fn expand_all(mut a: Args) -> Args {
    a.envs = vec![10_000];
    a.threads = vec![1, 2];
    a.tasks = vec![Task::Reach, Task::Pose];
    a.collisions = true;
    a.ppo = true;
    a.rollout_envs = vec![100, 1000];
    if a.backend.is_none() {
        a.backend = if GpuContext::new(AdapterChoice::Hardware).is_ok() {
            Some(BackendKind::Gpu)
        } else if GpuContext::new(AdapterChoice::Software).is_ok() {
            Some(BackendKind::GpuSoftware)
        } else {
            None
        };
    }
    a
}

/// Measures and prints the table.
pub fn run(a: Args) -> Result<()> {
    let a = if a.all { expand_all(a) } else { a };
    if a.envs.contains(&0) || a.threads.contains(&0) || a.repeat == 0 || a.precision.is_empty() {
        return Err(Error::InvalidValue {
            what: "--envs/--threads/--repeat/--precision".into(),
            value: "0 or none".into(),
            valid: "counts of 1 or more, at least one precision".into(),
        });
    }
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        return Err(Error::InvalidValue {
            what: "--seconds".into(),
            value: a.seconds.to_string(),
            valid: "a number > 0".into(),
        });
    }
    let robot = load_robot(&a.robot)?;
    let collision = CollisionModel::spheres_if(a.collisions, &robot, &a.ws.cache())?;
    let (ws, _, _) = a.ws.load(&robot, collision.as_deref())?;
    let ws = Arc::new(ws);
    let min_time = Duration::from_secs_f64(a.seconds);
    let mut results: Vec<Throughput> = Vec::new();
    let c = &robot.chain;
    let per_setting = 2 + if collision.is_some() { 1 } else { 0 };
    let collision_cells = if collision.is_some() { a.envs.len() * a.threads.len() } else { 0 };
    let gpu_cells = if a.backend.is_some() { a.tasks.len() * a.envs.len() } else { 0 };
    let mut ticker = Ticker {
        done: 0,
        total: a.tasks.len() * a.envs.len() * a.threads.len() * per_setting + collision_cells + gpu_cells,
    };
    eprintln!("measuring {} cells of at least {} s each", ticker.total, a.seconds);
    for &task in &a.tasks {
        for &n in &a.envs {
            for &th in &a.threads {
                results.push(ticker.tick(kinematics_throughput(c, &ws, task, n, th, min_time)));
                results.push(ticker.tick(env_step_throughput(c, &ws, task, n, th, min_time, None)));
                if let Some(m) = &collision {
                    results.push(ticker.tick(env_step_throughput(c, &ws, task, n, th, min_time, Some(m.clone()))));
                    if task == a.tasks[0] {
                        results.push(ticker.tick(collision_throughput(c, m, &ws, n, th, min_time)));
                    }
                }
            }
        }
    }
    let mut adapter = "none".to_owned();
    if let Some(kind) = a.backend {
        let choice = match kind {
            BackendKind::Gpu | BackendKind::Auto => AdapterChoice::Hardware,
            BackendKind::GpuSoftware => AdapterChoice::Software,
            BackendKind::Cpu => {
                return Err(Error::InvalidValue {
                    what: "--backend".into(),
                    value: "cpu".into(),
                    valid: "gpu or gpu-software (the CPU rows are always measured)".into(),
                })
            }
        };
        let ctx = Arc::new(GpuContext::new(choice)?);
        println!("GPU adapter: {}", ctx.adapter);
        adapter = ctx.adapter.clone();
        for &task in &a.tasks {
            for &n in &a.envs {
                results.push(ticker.tick(gpu_env_step_throughput(ctx.clone(), &robot.chain, &ws, task, n, min_time)));
            }
        }
    }
    let cpu_kernel = crate::backend::cpu::Kernel::detect();
    println!(
        "robot {} ({} joints), {} logical CPUs, CPU env step on {} ({} environments per instruction)",
        robot.chain.name,
        robot.chain.dof(),
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        cpu_kernel.name(),
        cpu_kernel.lanes()
    );
    let mut t = Table::new(["measure", "task", "envs", "threads", "env-steps/s", "ns/step·thread"]);
    for r in &results {
        let gpu = r.what.contains("gpu");
        t.row([
            r.what.clone(),
            format!("{:?}", r.task).to_lowercase(),
            thousands(r.n_envs as u64),
            if gpu { "gpu".to_owned() } else { r.threads.to_string() },
            thousands(r.steps_per_s as u64),
            if gpu { "–".to_owned() } else { thousands(r.ns_per_step_per_thread as u64) },
        ]);
    }
    print!("{}", t.markdown());
    println!("{}", summary_lines(&results));
    let mut rollouts = Vec::new();
    if !a.rollout_envs.is_empty() {
        let threads = *a.threads.iter().max().unwrap_or(&2);
        let mut kinds = vec![BackendKind::Cpu];
        kinds.extend(a.backend.filter(|k| *k != BackendKind::Cpu));
        let mut r = Table::new(["rollout with policy", "envs", "steps", "env-steps/s"]);
        for kind in kinds {
            for &n in &a.rollout_envs {
                eprintln!("measuring the rollout with the policy ({}, {n} envs)", kind.name());
                let sps = rollout_throughput(kind, n, a.rollout_steps, threads, a.ws.cache_dir.as_ref())?;
                let name =
                    serde_json::to_value(kind).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default();
                r.row([name, thousands(n as u64), a.rollout_steps.to_string(), thousands(sps as u64)]);
                rollouts.push((kind, n, sps));
            }
        }
        print!("{}", r.markdown());
    }
    let mut ppo = Vec::new();
    if a.ppo {
        let threads = *a.threads.iter().max().unwrap_or(&2);
        let cpu = crate::backend::cpu::Kernel::detect();
        println!(
            "processor: {} ({}); env step on {} lanes ({} environments); networks' elementwise passes on {}; products: {}",
            crate::host::cpu_model(),
            crate::host::Features::here().describe(),
            cpu.name(),
            cpu.lanes(),
            crate::policy::activation::instructions(),
            a.precision.iter().map(|p| format!("{} as {} on {}", p.name(), p.kernel().name(), p.kernel().instructions())).collect::<Vec<_>>().join(", "),
        );
        let mut p = Table::new(["measure", "precision (kernel)", "run", "threads", "figure", "time"]);
        for run in 1..=a.repeat {
            for &precision in &a.precision {
                let kernel = precision.kernel().name();
                eprintln!(
                    "measuring the PPO update and whole training ({}, run {run} of {})",
                    precision.name(),
                    a.repeat
                );
                let update = ppo_update_throughput(100, 1000, 10, 2048, threads, precision);
                let (train_sps, train_t) = training_throughput(2, threads, precision, a.ws.cache_dir.as_ref())?;
                let setting = format!("{} ({kernel})", precision.name());
                p.row([
                    "PPO update (100×1000 samples, minibatch 2048, 10 epochs)".to_owned(),
                    setting.clone(),
                    run.to_string(),
                    threads.to_string(),
                    format!(
                        "{} samples×epochs/s, {:.1} GFLOP/s",
                        thousands(update.samples_per_s as u64),
                        update.gflops
                    ),
                    format!("{:.2} s", update.wall_s),
                ]);
                p.row([
                    format!(
                        "its products alone ({} kFLOP per sample×epoch, same shapes, kernel and threads)",
                        update.flops_per_sample / 1000
                    ),
                    setting.clone(),
                    run.to_string(),
                    threads.to_string(),
                    format!(
                        "{:.1} GFLOP/s: the update reaches {:.0} %",
                        update.products_gflops,
                        100.0 * update.fraction_of_limit()
                    ),
                    String::new(),
                ]);
                p.row([
                    "whole training (Panda reach, agent 3, 2 iterations)".to_owned(),
                    setting,
                    run.to_string(),
                    threads.to_string(),
                    format!("{} env-steps/s", thousands(train_sps as u64)),
                    format!("{:.2} s", train_t.as_secs_f64()),
                ]);
                ppo.push(PpoBench {
                    threads,
                    precision,
                    kernel,
                    repeat: run,
                    update_samples_epochs_per_s: update.samples_per_s,
                    update_gflops: update.gflops,
                    products_gflops: update.products_gflops,
                    training_env_steps_per_s: train_sps,
                });
            }
        }
        print!("{}", p.markdown());
        print!("{}", speedups(&ppo));
    }
    let mut extra = Vec::new();
    if a.all {
        let threads = *a.threads.iter().max().unwrap_or(&2);
        for batch in [100, 1000] {
            for &precision in &a.precision {
                let ops = policy_forward_throughput(batch, precision, min_time);
                extra.push((
                    format!("policy forward (actor, batch {batch})"),
                    format!("Panda reach sizes, {}", precision.kernel().name()),
                    format!("{} observations/s", thousands(ops as u64)),
                ));
            }
        }
        let mut kinds = vec![BackendKind::Cpu];
        kinds.extend(a.backend.filter(|k| *k != BackendKind::Cpu));
        for kind in kinds {
            let (rate, solved) = ik_throughput(kind, &robot.chain, &ws, 1000, threads)?;
            extra.push((
                format!("IK (1000 {} poses, 1 start)", robot.chain.name),
                kind.name().to_owned(),
                format!("{} targets/s, {:.1}% solved", thousands(rate as u64), 100.0 * solved),
            ));
        }
        println!(
            "\nsummary — machine: {} ({} logical CPUs); GPU adapter: {adapter}",
            crate::host::cpu_model(),
            std::thread::available_parallelism().map_or(0, |n| n.get())
        );
        let mut s = Table::new(["measure", "setting", "figure"]);
        for r in &results {
            let setting = if r.what.contains("gpu") {
                format!("{:?}, {} envs, gpu", r.task, r.n_envs)
            } else {
                format!("{:?}, {} envs, {} threads", r.task, r.n_envs, r.threads)
            };
            s.row([r.what.clone(), setting.to_lowercase(), format!("{} env-steps/s", thousands(r.steps_per_s as u64))]);
        }
        for (kind, n, sps) in &rollouts {
            s.row([
                format!("rollout with policy ({})", kind.name()),
                format!("{n} envs × {} steps", a.rollout_steps),
                format!("{} env-steps/s", thousands(*sps as u64)),
            ]);
        }
        for p in &ppo {
            s.row([
                "PPO update".to_owned(),
                format!("thesis sizes, {} threads, {}, run {}", p.threads, p.kernel, p.repeat),
                format!("{} samples×epochs/s", thousands(p.update_samples_epochs_per_s as u64)),
            ]);
            s.row([
                "whole training".to_owned(),
                format!("Panda reach agent 3, {} threads, {}, run {}", p.threads, p.kernel, p.repeat),
                format!("{} env-steps/s", thousands(p.training_env_steps_per_s as u64)),
            ]);
        }
        for (m, setting, fig) in &extra {
            s.row([m.clone(), setting.clone(), fig.clone()]);
        }
        print!("{}", s.markdown());
    }
    maybe_json(a.json.as_deref(), &BenchJson { steps: results, rollouts, ppo, extra })
}
