//! `reachrl train`: train an agent from a config, or resume a run.

use std::path::PathBuf;

use super::common::{check_json, maybe_json, rounding_note};
use crate::config::TrainConfig;
use crate::env::Task;
use crate::error::{Error, Result};
use crate::report::eval_table::eval_table;
use crate::train::finish::{draw_learning_curve, finish};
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
    /// Override the config's total environment steps (quick trials); with --resume, the run's
    /// new total: a finished run trains on to it.
    #[arg(long)]
    steps: Option<u64>,
    /// Override the run name (the run directory's name).
    #[arg(long, conflicts_with = "resume")]
    name: Option<String>,
    /// Override the config's seed (network initialisation, exploration noise, resets and
    /// minibatches; the workspace and the test episodes keep their own seeds).
    #[arg(long, conflicts_with = "resume")]
    seed: Option<u32>,
    /// Where the environments run (overrides the config's `backend`); a resumed run keeps its own.
    #[arg(long, value_enum, conflicts_with = "resume")]
    backend: Option<crate::backend::BackendKind>,
    /// Operand precision of the networks' matrix products (overrides the config's
    /// `precision`; default: bf16 where the processor has bf16 matrix units, else fp32). A
    /// resumed run keeps its own.
    #[arg(long, value_enum, conflicts_with = "resume")]
    precision: Option<crate::policy::matmul::Precision>,
    /// Collision-aware task (overrides the config's `collisions`): self-collisions are
    /// penalised and end episodes, and starts and targets are collision-free.
    #[arg(long, conflicts_with = "resume")]
    collisions: bool,
    /// Stop after this many iterations in this call (checkpointed; continue with --resume).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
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
    /// Train under this profile (overrides the config's `profile`). `thesis-code` fills in
    /// every key the config leaves out with the thesis author's setting: the arm's variant in
    /// robots/thesis-code/, its point sets (data/thesis-code/), actions and commands bounded at
    /// ±1 rad/s, the base controller's error divided by 3 beyond 0.5 m with damping 0.001 (pose:
    /// on the RPY orientation error), the fitted position-servo actuator, end-effector and target positions in the observation,
    /// γ 0.99, curriculum checks every 3 M steps (Panda) or 2 M (other arms), collided episodes
    /// read as stopped. Set a key in the config to switch that setting back alone.
    #[arg(long, value_enum, conflicts_with = "resume")]
    profile: Option<crate::config::profile::Profile>,
    /// Start the new run's networks from the trained policy in this run directory (same
    /// observation layout and network sizes), with a fresh optimiser.
    #[arg(long, conflicts_with = "resume")]
    init_from: Option<PathBuf>,
    /// Set one config key by its dotted path, checked like the file's own keys; repeatable:
    /// `--set env.reward.velocity=0 --set ppo.hidden=[64,64]`.
    #[arg(long = "set", value_name = "KEY=VALUE", conflicts_with = "resume")]
    set: Vec<crate::config::overrides::Assignment>,
}

/// Trains, then evaluates and draws the learning curve.
pub fn run(a: Args) -> Result<()> {
    check_json(a.json.as_deref())?;
    let mut t = match (&a.config, &a.resume) {
        (_, Some(dir)) => match a.steps {
            Some(steps) => Trainer::extend(dir, a.cache_dir.as_ref(), steps)?,
            None => Trainer::resume(dir, a.cache_dir.as_ref())?,
        },
        (Some(path), None) => {
            let mut cfg = TrainConfig::load_with(path, a.profile, &a.set)?;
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
                crate::io::names::check_file_name("--name", n)?;
                cfg.name = n.clone();
            }
            if let Some(s) = a.seed {
                cfg.seed = s;
            }
            if let Some(b) = a.backend {
                cfg.backend = b;
            }
            if let Some(p) = a.precision {
                cfg.precision = Some(p);
            }
            cfg.collisions |= a.collisions;
            // The overrides are checked like the file's own values.
            cfg.validate(path)?;
            let mut t = Trainer::create(cfg, &a.runs_dir, a.cache_dir.as_ref())?;
            if let Some(dir) = &a.init_from {
                t.init_from(dir)?;
                eprintln!("networks initialised from {}", dir.display());
            }
            t
        }
        (None, None) => unreachable!("clap requires --config or --resume"),
    };
    let (cfg, robot) = (&t.policy.cfg, &t.policy.robot);
    eprintln!(
        "training {} ({}, {:?}, agent {}): {} steps in {} iterations of {} envs × {} steps, {} threads, {} → {}",
        cfg.name,
        robot.chain.name,
        cfg.task,
        cfg.agent,
        crate::figure::number::thousands(cfg.total_steps()),
        t.total_iterations(),
        cfg.ppo.n_envs,
        cfg.ppo.n_steps,
        cfg.threads,
        t.policy.ac.kernel.name(),
        t.run_dir.display()
    );
    if let Some(note) = rounding_note(cfg) {
        eprintln!("{note}");
    }
    crate::train::stop::install();
    let outcome = t.run(a.iterations, !a.quiet)?;
    eprintln!(
        "{} iterations in {:.1} s ({} steps so far)",
        outcome.iterations_run,
        outcome.wall_s,
        crate::figure::number::thousands(t.policy.trained.env_steps)
    );
    let png = draw_learning_curve(&t)?;
    eprintln!("drew {}", png.display());
    if let Some(signal) = outcome.stopped_by {
        return Err(crate::train::stop::stopped(&t, signal));
    }
    if !outcome.finished {
        eprintln!("stopped before the end; continue with: reachrl train --resume {}", t.run_dir.display());
        return Ok(());
    }
    let e = finish(&t)?;
    let cfg = &t.policy.cfg;
    let pose = cfg.task == Task::Pose;
    let rows = e.rows(pose, cfg.agent);
    println!("final evaluation on {} test episodes:", cfg.eval.episodes);
    print!("{}", eval_table(&rows, pose));
    maybe_json(a.json.as_deref(), &e)
}
