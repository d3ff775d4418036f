//! `reachrl train`: train an agent from a config, or resume a run.

use std::path::PathBuf;

use super::common::maybe_json;
use crate::config::TrainConfig;
use crate::env::Task;
use crate::error::{Error, Result};
use crate::report::curve::{plot_panels, Panel};
use crate::report::eval_table::eval_table;
use crate::train::Trainer;

/// Arguments of `reachrl train`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The training config (TOML), e.g. configs/panda_reach_agent3.toml.
    #[arg(long, required_unless_present = "resume", conflicts_with = "resume")]
    config: Option<PathBuf>,
    /// Continue the run in this directory from its newest checkpoint.
    #[arg(long)]
    resume: Option<PathBuf>,
    /// Where run directories are created.
    #[arg(long, default_value = "runs")]
    runs_dir: PathBuf,
    /// Override the config's total environment steps (quick trials).
    #[arg(long, conflicts_with = "resume")]
    steps: Option<u64>,
    /// Override the run name (the run directory's name).
    #[arg(long, conflicts_with = "resume")]
    name: Option<String>,
    /// Where the environments run (overrides the config's `backend`); a resumed run keeps its own.
    #[arg(long, value_enum, conflicts_with = "resume")]
    backend: Option<crate::backend::BackendKind>,
    /// Collision-aware task (overrides the config's `collisions`): self-collisions are
    /// penalised and end episodes, and starts and targets are collision-free.
    #[arg(long, conflicts_with = "resume")]
    collisions: bool,
    /// Stop after this many iterations in this call (checkpointed; continue with --resume).
    #[arg(long)]
    iterations: Option<u32>,
    /// Cache directory for workspaces.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Also write the final evaluation as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// Reads `metrics.csv` columns (env_steps, episode_return, success_5cm, final_distance_cm).
fn curve_points(path: &std::path::Path) -> Result<Vec<[f64; 4]>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::reading(path, e))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let cols = [col("env_steps"), col("episode_return"), col("success_5cm"), col("final_distance_cm")];
    Ok(lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
            let get = |c: Option<usize>| c.and_then(|i| v.get(i).copied()).unwrap_or(f64::NAN);
            [get(cols[0]), get(cols[1]), get(cols[2]), get(cols[3])]
        })
        .collect())
}

/// Trains, then evaluates and draws the learning curve.
pub fn run(a: Args) -> Result<()> {
    let mut t = match (&a.config, &a.resume) {
        (_, Some(dir)) => Trainer::resume(dir, a.cache_dir.as_ref())?,
        (Some(path), None) => {
            let mut cfg = TrainConfig::load(path)?;
            if let Some(s) = a.steps {
                if s == 0 {
                    return Err(Error::InvalidValue {
                        what: "--steps".into(),
                        value: "0".into(),
                        valid: "1 or more".into(),
                    });
                }
                cfg.total_steps = Some(s);
            }
            if let Some(n) = &a.name {
                cfg.name = n.clone();
            }
            if let Some(b) = a.backend {
                cfg.backend = b;
            }
            cfg.collisions |= a.collisions;
            Trainer::create(cfg, &a.runs_dir, a.cache_dir.as_ref())?
        }
        (None, None) => unreachable!("clap requires --config or --resume"),
    };
    eprintln!(
        "training {} ({}, {:?}, agent {}): {} steps in {} iterations of {} envs × {} steps, {} threads → {}",
        t.cfg.name,
        t.robot.chain.name,
        t.cfg.task,
        u8::from(t.cfg.agent),
        t.cfg.total_steps(),
        t.total_iterations(),
        t.cfg.ppo.n_envs,
        t.cfg.ppo.n_steps,
        t.cfg.threads,
        t.run_dir.display()
    );
    let outcome = t.run(a.iterations, !a.quiet)?;
    eprintln!("{} iterations in {:.1} s ({} steps so far)", outcome.iterations_run, outcome.wall_s, t.state.env_steps);
    let pts = curve_points(t.metrics_path())?;
    let series =
        |k: usize| vec![(format!("agent {}", u8::from(t.cfg.agent)), pts.iter().map(|p| (p[0] / 1e6, p[k])).collect())];
    let panels = [
        Panel { title: "episode return".into(), ylabel: "return".into(), series: series(1) },
        Panel { title: "episodes ending within 5 cm".into(), ylabel: "share".into(), series: series(2) },
        Panel { title: "final distance".into(), ylabel: "cm".into(), series: series(3) },
    ];
    let (png, svg) = (t.run_dir.join("learning_curve.png"), t.run_dir.join("learning_curve.svg"));
    plot_panels(
        &format!("{} ({})", t.cfg.name, t.robot.chain.name),
        "environment steps (millions)",
        &panels,
        &png,
        &svg,
    )?;
    eprintln!("drew {}", png.display());
    if !outcome.finished {
        eprintln!("stopped before the end; continue with: reachrl train --resume {}", t.run_dir.display());
        return Ok(());
    }
    let e = t.final_eval()?;
    let pose = t.cfg.task == Task::Pose;
    let agent = u8::from(t.cfg.agent);
    let rows = e.rows(pose, agent);
    println!("final evaluation on {} test episodes:", t.cfg.eval.episodes);
    print!("{}", eval_table(&rows, pose));
    crate::io::json::write_json(&t.run_dir.join("eval.json"), &e)?;
    maybe_json(a.json.as_deref(), &e)
}
