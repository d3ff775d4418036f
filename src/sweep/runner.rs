//! Runs the runs of a sweep on this machine with a pool of workers. Each run trains in its own
//! directory under the sweep's runs directory; a finished run (one with `eval.json`) is skipped,
//! an interrupted one resumes from its newest checkpoint, and a run that fails or panics is
//! reported without stopping the others. Each run's line of the summary is written as the run
//! ends, so a sweep that is killed keeps the lines of the runs it finished.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use std::io::IsTerminal;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use serde::Serialize;

use super::spec::SweepRun;
use crate::error::Result;
use crate::run::is_finished;
use crate::train::finish::{draw_learning_curve, finish};
use crate::train::progress::Progress;
use crate::train::Trainer;

/// How the runs are run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Where run directories go.
    pub runs_dir: PathBuf,
    /// Runs trained at once.
    pub workers: usize,
    /// Overrides every new run's total steps (quick trials); resumed runs keep their own.
    pub steps: Option<u64>,
    /// Overrides every new run's worker threads.
    pub threads: Option<usize>,
    /// Cache directory for workspaces and collision models.
    pub cache_dir: Option<PathBuf>,
    /// Progress bars on the terminal.
    pub progress: bool,
}

/// How one run ended in this call.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "lowercase")]
pub enum RunStatus {
    /// It had finished before this call.
    Skipped,
    /// It trained to the end and was evaluated in this call.
    Finished {
        /// The iteration it resumed from, if it had checkpoints.
        resumed_from: Option<u64>,
        /// Wall time of this call's training (s).
        wall_s: f64,
        /// Wall time of the learning curve and the final evaluation (s).
        eval_s: f64,
        /// The process's peak resident set size while the run trained and was evaluated (MiB),
        /// where the platform reports it. With one worker the peak is reset as the run starts, so
        /// it is the run's own; with several it is the peak of the runs that trained beside it.
        peak_rss_mib: Option<f64>,
    },
    /// It failed; the error says why.
    Failed {
        /// The error or panic message.
        error: String,
    },
}

/// One run's line of the summary.
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    /// Run name.
    pub name: String,
    /// Its run directory.
    pub dir: PathBuf,
    /// How it ended.
    #[serde(flatten)]
    pub status: RunStatus,
}

fn run_one(run: &SweepRun, o: &RunOptions, bar: &ProgressBar) -> Result<RunStatus> {
    if o.workers == 1 {
        crate::memory::reset_peak_rss();
    }
    let dir = o.runs_dir.join(&run.config.name);
    let want = o.steps.unwrap_or_else(|| run.config.total_steps());
    if is_finished(&dir) {
        // A finished run of another length (a quick trial in the same directory) is not this
        // run's result.
        let stored = crate::config::TrainConfig::parse(
            &std::fs::read_to_string(dir.join("config.toml"))
                .map_err(|e| crate::Error::reading(dir.join("config.toml"), e))?,
            &dir.join("config.toml"),
        )?;
        if stored.total_steps() != want {
            return Err(crate::Error::InvalidValue {
                what: format!("run directory {}", dir.display()),
                value: format!("finished with {} steps", stored.total_steps()),
                valid: format!(
                    "{want} steps as this sweep asks: use another --runs-dir, or remove the directory to retrain"
                ),
            });
        }
        return Ok(RunStatus::Skipped);
    }
    let resumable = dir.join("checkpoints/latest").exists();
    let mut t = if resumable {
        Trainer::resume(&dir, o.cache_dir.as_ref())?
    } else {
        let mut cfg = run.config.clone();
        if o.steps.is_some() {
            cfg.total_steps = o.steps;
        }
        if let Some(t) = o.threads {
            cfg.threads = t;
        }
        cfg.validate(Path::new("the sweep's --steps/--threads"))?;
        Trainer::create(cfg, &o.runs_dir, o.cache_dir.as_ref())?
    };
    let resumed_from = resumable.then_some(t.policy.trained.iteration);
    // A terminal shows the worker's bar; a log (Slurm, nohup) gets one line per iteration.
    let progress = if !o.progress {
        Progress::Silent
    } else if std::io::stderr().is_terminal() {
        Progress::Bar(bar.clone())
    } else {
        Progress::Lines { prefix: format!("{}: ", run.config.name) }
    };
    let outcome = t.run_reporting(None, &progress)?;
    if let Some(signal) = outcome.stopped_by {
        return Err(crate::train::stop::stopped(&t, signal));
    }
    let start = std::time::Instant::now();
    draw_learning_curve(&t)?;
    bar.set_message(format!("{}: final evaluation", run.config.name));
    let e = finish(&t)?;
    for row in e.rows(t.policy.cfg.task == crate::env::Task::Pose, t.policy.cfg.agent) {
        multi_line(bar, &format!("{}: result {}", run.config.name, row.summary()));
    }
    Ok(RunStatus::Finished {
        resumed_from,
        wall_s: outcome.wall_s,
        eval_s: start.elapsed().as_secs_f64(),
        peak_rss_mib: crate::memory::peak_rss().map(|b| b as f64 / (1024.0 * 1024.0)),
    })
}

/// Prints `line` above the bars on a terminal, or on stderr (a log) where there are none.
fn multi_line(bar: &ProgressBar, line: &str) {
    if bar.is_hidden() {
        eprintln!("{line}");
    } else {
        bar.println(line);
    }
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default()
}

/// Runs `runs` with `o.workers` workers, handing each run's report to `on_report` as the run
/// ends; returns one report per run, in `runs` order.
pub fn run_sweep(runs: &[&SweepRun], o: &RunOptions, on_report: &(dyn Fn(&RunReport) + Sync)) -> Vec<RunReport> {
    let multi = if o.progress {
        MultiProgress::new()
    } else {
        MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden())
    };
    let overall = multi.add(ProgressBar::new(runs.len() as u64));
    overall.set_style(
        ProgressStyle::with_template("runs {pos}/{len} {bar:20} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let next = AtomicUsize::new(0);
    let reports: Mutex<Vec<Option<RunReport>>> = Mutex::new(vec![None; runs.len()]);
    std::thread::scope(|s| {
        for _ in 0..o.workers.max(1).min(runs.len().max(1)) {
            s.spawn(|| {
                let bar = multi.add(ProgressBar::new(1));
                bar.set_style(
                    ProgressStyle::with_template("  {prefix:28} {bar:30} {msg}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                // A signal's stop ends the runs in progress at a checkpoint and starts no more.
                while crate::train::stop::requested().is_none() {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(run) = runs.get(i) else { break };
                    bar.set_prefix(run.config.name.clone());
                    bar.set_position(0);
                    bar.set_message("");
                    let status = match catch_unwind(AssertUnwindSafe(|| run_one(run, o, &bar))) {
                        Ok(Ok(s)) => s,
                        Ok(Err(e)) => RunStatus::Failed { error: e.to_string() },
                        Err(p) => RunStatus::Failed { error: format!("panicked: {}", panic_message(p)) },
                    };
                    let line = match &status {
                        RunStatus::Skipped => format!("{}: finished before, skipped", run.config.name),
                        RunStatus::Finished { resumed_from: Some(k), wall_s, .. } => {
                            format!("{}: finished (resumed at iteration {k}) in {wall_s:.0} s", run.config.name)
                        }
                        RunStatus::Finished { wall_s, .. } => format!("{}: finished in {wall_s:.0} s", run.config.name),
                        RunStatus::Failed { error } => format!("{}: FAILED: {error}", run.config.name),
                    };
                    if multi.is_hidden() {
                        eprintln!("{line}");
                    } else {
                        let _ = multi.println(&line);
                    }
                    overall.inc(1);
                    let dir = o.runs_dir.join(&run.config.name);
                    let report = RunReport { name: run.config.name.clone(), dir, status };
                    on_report(&report);
                    reports.lock().expect("no worker panics while holding the lock")[i] = Some(report);
                }
                bar.finish_and_clear();
            });
        }
    });
    overall.finish_and_clear();
    let reports = reports.into_inner().expect("workers have ended");
    // Only a signal's stop leaves runs unstarted.
    let unstarted = |run: &&SweepRun| RunReport {
        name: run.config.name.clone(),
        dir: o.runs_dir.join(&run.config.name),
        status: RunStatus::Failed { error: "not started: the sweep was stopped by a signal".into() },
    };
    reports.into_iter().zip(runs).map(|(r, run)| r.unwrap_or_else(|| unstarted(run))).collect()
}

/// Merges `reports` into the summary at `path`, e.g. `<runs dir>/sweep_summary.json` (runs not
/// in `reports`, from earlier calls or other `--only` selections, keep their lines, and so does a
/// run skipped now: its line from the call that trained it stays).
pub fn write_summary(path: &Path, reports: &[RunReport]) -> Result<()> {
    let mut merged: Vec<serde_json::Value> = match std::fs::read_to_string(path) {
        Err(_) => Vec::new(),
        Ok(t) => serde_json::from_str(&t).unwrap_or_else(|e| {
            eprintln!("warning: {} is unreadable ({e}); starting it afresh", path.display());
            Vec::new()
        }),
    };
    for r in reports {
        let v = serde_json::to_value(r).expect("a run report serialises to JSON");
        match merged.iter_mut().find(|m| m["name"] == r.name.as_str()) {
            Some(_) if r.status == RunStatus::Skipped => {}
            Some(m) => *m = v,
            None => merged.push(v),
        }
    }
    crate::io::json::write_json(path, &merged)
}
