//! `reachrl sweep`: list the runs of a sweep file, run them here with a worker pool (skipping
//! finished runs, resuming interrupted ones), or write a Slurm job-array script for them.

use std::path::{Path, PathBuf};

use super::common::rounding_note;
use crate::error::{Error, Result};
use crate::io::lock::DirLock;
use crate::report::table::Table;
use crate::sweep::runner::{run_sweep, write_summary, RunOptions, RunReport, RunStatus};
use crate::sweep::slurm::{script, Shard, SlurmOptions};
use crate::sweep::{Sweep, SweepRun};

/// Arguments of `reachrl sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Print the runs of a sweep with their names.
    List(Select),
    /// Train the runs here, `--workers` at a time; finished runs are skipped, interrupted ones resume.
    Run(RunArgs),
    /// Write an sbatch job-array script: one array task per run.
    Slurm(SlurmArgs),
    /// Copy the finished runs as shippable results: config, eval.json, metrics.csv, learning
    /// curve and the trained policy (no optimiser state), e.g. into results/sweep.
    Ship(ShipArgs),
}

#[derive(Debug, clap::Args)]
struct ShipArgs {
    #[command(flatten)]
    select: Select,
    /// Where the run directories are (default: runs/<sweep name>).
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// Where the shipped runs go, one folder per run (default: results/sweep, or
    /// results/<profile> under --profile, e.g. results/thesis-code).
    #[arg(long)]
    to: Option<PathBuf>,
    /// Ship these finished run directories instead of the sweep's (any training run, e.g. a
    /// seed of a measurement), each into `--to/<directory name>`.
    #[arg(long, num_args = 1..)]
    run: Vec<PathBuf>,
}

/// Which runs.
#[derive(Debug, Clone, clap::Args)]
struct Select {
    /// The sweep file.
    #[arg(long, default_value = "configs/sweep.toml")]
    sweep: PathBuf,
    /// Only runs whose name matches: `*` matches any text, every other character itself, and the
    /// pattern must cover the whole name (`panda-reach-a3` is that one run, `panda-*` every
    /// Panda run, `*-coll` every collision-aware run).
    #[arg(long)]
    only: Option<String>,
    /// Run every run under this profile (`thesis-code`: the thesis author's settings for every
    /// key a run's config leaves out; see `reachrl train --help`); default: the file's own.
    #[arg(long, value_enum)]
    profile: Option<crate::config::profile::Profile>,
}

impl Select {
    fn load(&self) -> Result<(Sweep, Vec<SweepRun>)> {
        self.load_with(&[])
    }

    /// The runs with `set` applied to every run's config.
    fn load_with(&self, set: &[crate::config::overrides::Assignment]) -> Result<(Sweep, Vec<SweepRun>)> {
        let sweep = Sweep::load_with(&self.sweep, self.profile, set)?;
        let runs: Vec<SweepRun> = sweep.select(self.only.as_deref()).into_iter().cloned().collect();
        if runs.is_empty() {
            return Err(Error::InvalidValue {
                what: "--only".into(),
                value: self.only.clone().unwrap_or_default(),
                valid: format!(
                    "a run name or a `*` pattern matching some of the {} runs (see `reachrl sweep list`){}",
                    sweep.runs.len(),
                    match &self.only {
                        Some(p) if !p.contains('*') => format!("; without `*` the whole name must match: try '*{p}*'"),
                        _ => String::new(),
                    }
                ),
            });
        }
        Ok((sweep, runs))
    }

    /// `runs/<sweep name>`, or `runs/<sweep name>-thesis-code` under that profile.
    fn runs_dir(&self, given: &Option<PathBuf>, sweep: &Sweep) -> PathBuf {
        let name = match self.profile {
            Some(p) if p != crate::config::profile::Profile::Default => format!("{}-{}", sweep.name, p.name()),
            _ => sweep.name.clone(),
        };
        given.clone().unwrap_or_else(|| PathBuf::from("runs").join(name))
    }
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    #[command(flatten)]
    select: Select,
    /// Where run directories go (default: runs/<sweep name>).
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// Runs trained at once (each with its config's threads).
    #[arg(long, default_value_t = 1)]
    workers: usize,
    /// Override every new run's total environment steps (quick trials).
    #[arg(long)]
    steps: Option<u64>,
    /// Override every new run's worker threads.
    #[arg(long)]
    threads: Option<usize>,
    /// Change a key of every new run's config by its dotted path (repeatable), after the sweep
    /// file's `[base]`, e.g. `--set env.reward.velocity=0`; a run already in the runs directory
    /// continues with its own config. Use a separate --runs-dir for such variants.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<crate::config::overrides::Assignment>,
    /// Run only shard i of n (`i/n`): the runs at positions i, i+n, …; defaults to
    /// $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT when both are set.
    #[arg(long)]
    shard: Option<String>,
    /// Cache directory for workspaces and collision models.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// No progress bars (one line per run).
    #[arg(long)]
    quiet: bool,
}

#[derive(Debug, clap::Args)]
struct SlurmArgs {
    #[command(flatten)]
    select: Select,
    /// Where run directories go (default: runs/<sweep name>); made absolute in the script.
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// The script to write.
    #[arg(long, default_value = "sweep.sbatch")]
    out: PathBuf,
    /// CPUs per array task (also the threads of each run).
    #[arg(long, default_value_t = 2)]
    cpus: u32,
    /// Memory per array task.
    #[arg(long, default_value = "4G")]
    mem: String,
    /// Time limit per array task (a killed task resumes from its checkpoint when resubmitted).
    #[arg(long, default_value = "12:00:00")]
    time: String,
    /// Slurm partition.
    #[arg(long)]
    partition: Option<String>,
    /// At most this many array tasks at once.
    #[arg(long)]
    max_parallel: Option<u32>,
    /// Override every run's total environment steps (quick trials).
    #[arg(long)]
    steps: Option<u64>,
    /// One more `#SBATCH` line, e.g. `--account=myproject`, `--qos=normal` or
    /// `--constraint=avx512` (repeat for more).
    #[arg(long, value_name = "OPTION", allow_hyphen_values = true)]
    sbatch_extra: Vec<String>,
    /// A shell line each task runs before training, e.g. `module load gcc` (repeat for more).
    #[arg(long, value_name = "LINE")]
    setup: Vec<String>,
    /// Cache directory for workspaces and collision models, shared by the tasks (default: each
    /// task's $REACHRL_CACHE_DIR, $XDG_CACHE_HOME/reachrl or ~/.cache/reachrl); made absolute.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// The reachrl the tasks run (default: `reachrl` on PATH when there is one, else this
    /// executable).
    #[arg(long)]
    exe: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    match a.command {
        Command::List(s) => list(&s),
        Command::Run(r) => run_runs(r),
        Command::Slurm(s) => slurm(s),
        Command::Ship(s) => ship(s),
    }
}

fn list(s: &Select) -> Result<()> {
    let (sweep, runs) = s.load()?;
    let mut t = Table::new(["#", "run", "robot", "task", "agent", "collisions", "steps"]);
    for r in &runs {
        let c = &r.config;
        t.row([
            r.index.to_string(),
            c.name.clone(),
            c.robot.clone(),
            format!("{:?}", c.task).to_lowercase(),
            c.agent.to_string(),
            if c.collisions { "on" } else { "off" }.to_owned(),
            crate::figure::number::thousands(c.total_steps()),
        ]);
    }
    print!("{}", t.markdown());
    let steps: u64 = runs.iter().map(|r| r.config.total_steps()).sum();
    println!(
        "{} of {} runs in {}; {:.0} M environment steps in all",
        runs.len(),
        sweep.runs.len(),
        sweep.path.display(),
        steps as f64 / 1e6
    );
    Ok(())
}

fn run_runs(a: RunArgs) -> Result<()> {
    let (sweep, runs) = a.select.load_with(&a.set)?;
    let shard = match &a.shard {
        Some(text) => Some(Shard::parse(text)?),
        None => Shard::from_slurm_env()?,
    };
    let mine: Vec<&SweepRun> =
        runs.iter().enumerate().filter(|(i, _)| shard.is_none_or(|s| s.takes(*i))).map(|(_, r)| r).collect();
    let runs_dir = a.select.runs_dir(&a.runs_dir, &sweep);
    if a.workers == 0 || a.threads == Some(0) || a.steps == Some(0) {
        return Err(Error::InvalidValue {
            what: "--workers/--threads/--steps".into(),
            value: "0".into(),
            valid: "1 or more".into(),
        });
    }
    if let Some(steps) = a.steps {
        // One note per distinct iteration size among the runs (the sweep's runs usually share one).
        let mut notes: Vec<String> = mine
            .iter()
            .filter_map(|r| rounding_note(&crate::config::TrainConfig { total_steps: Some(steps), ..r.config.clone() }))
            .collect();
        notes.dedup();
        notes.iter().for_each(|n| eprintln!("{n}"));
    }
    // Shards of one sweep run side by side (Slurm array tasks), each on its own runs.
    let lock_name = match shard {
        Some(s) => format!("sweep.shard{}of{}.lock", s.index, s.count),
        None => "sweep.lock".to_owned(),
    };
    let _lock = DirLock::acquire(&runs_dir, &lock_name, "sweep")?;
    eprintln!(
        "sweep {}: {} runs{} → {}, {} at a time",
        sweep.name,
        mine.len(),
        shard.map(|s| format!(" (shard {}/{})", s.index, s.count)).unwrap_or_default(),
        runs_dir.display(),
        a.workers
    );
    let o = RunOptions {
        runs_dir: runs_dir.clone(),
        workers: a.workers,
        steps: a.steps,
        threads: a.threads,
        cache_dir: a.cache_dir.clone(),
        progress: !a.quiet,
    };
    let summary = match shard {
        Some(s) => runs_dir.join(format!("sweep_summary.shard{}of{}.json", s.index, s.count)),
        None => runs_dir.join("sweep_summary.json"),
    };
    // Each run's line is written as it ends; workers take turns with the file.
    let summary_turn = std::sync::Mutex::new(());
    let record = |r: &RunReport| {
        let _turn = summary_turn.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = write_summary(&summary, std::slice::from_ref(r)) {
            eprintln!("warning: {}'s line of {} was not written: {e}", r.name, summary.display());
        }
    };
    crate::train::stop::install();
    let reports = run_sweep(&mine, &o, &record);
    let mut t = Table::new(["run", "status", "detail"]);
    for r in &reports {
        let (status, detail) = match &r.status {
            RunStatus::Skipped => ("skipped", "finished before".to_owned()),
            RunStatus::Finished { resumed_from, wall_s, eval_s, peak_rss_mib } => {
                let resumed = resumed_from.map(|k| format!("resumed at iteration {k}; ")).unwrap_or_default();
                let peak = peak_rss_mib.map(|m| format!(", peak RSS {m:.0} MiB")).unwrap_or_default();
                ("finished", format!("{resumed}{wall_s:.0} s training, {eval_s:.0} s evaluation{peak}"))
            }
            RunStatus::Failed { error } => ("FAILED", error.clone()),
        };
        t.row([r.name.clone(), status.to_owned(), detail]);
    }
    print!("{}", t.markdown());
    if let Some(signal) = crate::train::stop::requested() {
        return Err(Error::Stopped {
            message: format!(
                "sweep stopped by {signal}: the runs in progress checkpointed; run the same `reachrl sweep run` again to continue"
            ),
        });
    }
    let failed: Vec<&str> =
        reports.iter().filter(|r| matches!(r.status, RunStatus::Failed { .. })).map(|r| r.name.as_str()).collect();
    if failed.is_empty() {
        println!("all {} runs finished; summary: {}", reports.len(), summary.display());
        Ok(())
    } else {
        Err(Error::SweepFailed { failed: failed.len(), total: reports.len(), names: failed.join(", "), summary })
    }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).map_err(|e| Error::reading(p, e))
}

/// The first `reachrl` in `$PATH`, if any.
fn installed_exe() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join("reachrl")).find(|p| p.is_file()).and_then(|p| absolute(&p).ok())
}

fn slurm(a: SlurmArgs) -> Result<()> {
    let (sweep, runs) = a.select.load()?;
    let o = SlurmOptions {
        cpus: a.cpus,
        mem: a.mem,
        time: a.time,
        partition: a.partition,
        max_parallel: a.max_parallel,
        sbatch_extra: a.sbatch_extra,
        setup: a.setup,
    };
    o.validate()?;
    let runs_dir = absolute(&a.select.runs_dir(&a.runs_dir, &sweep))?;
    if let Some(root) = crate::sweep::slurm::node_local(&runs_dir) {
        eprintln!(
            "warning: the runs directory {} is under {root}, which is local to each node on most clusters: array tasks on different nodes would not share runs, and results stay on the nodes; give --runs-dir on a shared filesystem",
            runs_dir.display()
        );
    }
    std::fs::create_dir_all(&runs_dir).map_err(|e| Error::writing(&runs_dir, e))?;
    let (exe, which) = match (a.exe, installed_exe()) {
        (Some(e), _) => (absolute(&e)?, "--exe"),
        (None, Some(e)) => (e, "the reachrl on PATH"),
        (None, None) => {
            (std::env::current_exe().map_err(|e| Error::reading("the running executable", e))?, "this executable")
        }
    };
    // The built-in sweep has no file for the tasks to read: write it beside the runs.
    let sweep_file = match sweep.is_embedded() {
        true => {
            let text = crate::config::shipped::find(crate::config::shipped::ConfigKind::Sweep, &a.select.sweep)
                .map_or("", |c| c.text);
            let file = runs_dir.join(a.select.sweep.file_name().unwrap_or("sweep.toml".as_ref()));
            crate::io::write_atomic(&file, text.as_bytes())?;
            eprintln!("wrote {} (the built-in {})", file.display(), a.select.sweep.display());
            file
        }
        false => absolute(&a.select.sweep)?,
    };
    let mut extra = Vec::new();
    if let Some(p) = &a.select.only {
        extra.extend(["--only".to_owned(), p.clone()]);
    }
    if let Some(p) = a.select.profile {
        extra.extend(["--profile".to_owned(), p.name().to_owned()]);
    }
    if let Some(s) = a.steps {
        extra.extend(["--steps".to_owned(), s.to_string()]);
    }
    if let Some(c) = &a.cache_dir {
        extra.extend(["--cache-dir".to_owned(), absolute(c)?.display().to_string()]);
    }
    extra.push("--quiet".to_owned());
    let text = script(&exe, &sweep_file, &runs_dir, runs.len(), &extra, &o)?;
    crate::io::write_atomic(&a.out, text.as_bytes())?;
    println!(
        "wrote {} ({} array task{} running {}, {which}); submit with: sbatch {}",
        a.out.display(),
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        exe.display(),
        a.out.display()
    );
    Ok(())
}

/// Ships every selected run that has finished; says which ones have not.
fn ship(a: ShipArgs) -> Result<()> {
    let to_dir = a.to.clone().unwrap_or_else(|| match a.select.profile {
        Some(p) if p != crate::config::profile::Profile::Default => PathBuf::from("results").join(p.name()),
        _ => PathBuf::from("results/sweep"),
    });
    for dir in &a.run {
        let name = dir.file_name().ok_or_else(|| Error::InvalidValue {
            what: "--run".into(),
            value: dir.display().to_string(),
            valid: "a run directory".into(),
        })?;
        if !crate::run::is_finished(dir) {
            return Err(Error::InvalidValue {
                what: "--run".into(),
                value: dir.display().to_string(),
                valid: "a finished run (one with eval.json)".into(),
            });
        }
        let to = to_dir.join(name);
        crate::sweep::ship::ship_run(dir, &to)?;
        println!("{}: shipped to {}", dir.display(), to.display());
    }
    if !a.run.is_empty() {
        return Ok(());
    }
    let (sweep, runs) = a.select.load()?;
    let runs_dir = a.select.runs_dir(&a.runs_dir, &sweep);
    let (mut shipped, mut waiting) = (0, Vec::new());
    for run in &runs {
        let dir = runs_dir.join(&run.config.name);
        if !crate::run::is_finished(&dir) {
            waiting.push(run.config.name.as_str());
            continue;
        }
        let to = to_dir.join(&run.config.name);
        crate::sweep::ship::ship_run(&dir, &to)?;
        println!("{}: shipped to {}", run.config.name, to.display());
        shipped += 1;
    }
    println!("{shipped} of {} runs shipped to {}", runs.len(), to_dir.display());
    if !waiting.is_empty() {
        println!("not finished in {}: {}", runs_dir.display(), waiting.join(", "));
    }
    Ok(())
}
