//! How a training run reports its progress: a bar on a terminal, one plain line per iteration
//! where stderr is not one (nohup, tee, a pipe, a Slurm log — the way SB3 and rsl_rl log), or
//! nothing.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

use super::log::IterationLog;
use crate::figure::number::thousands;

/// Where progress goes.
pub enum Progress {
    /// A bar (a terminal, or a sweep's bar in a multi-bar display).
    Bar(ProgressBar),
    /// One line per iteration on stderr, each starting with `prefix`.
    Lines {
        /// Put before every line (the run's name in a sweep; empty for `train`).
        prefix: String,
    },
    /// Nothing.
    Silent,
}

/// What every progress line needs besides the iteration's row.
pub struct RunShape {
    /// Iterations of the whole run.
    pub total_iterations: u64,
    /// Environment steps of the whole run.
    pub total_steps: u64,
    /// Whether a curriculum is on (only then is the region shown).
    pub curriculum: bool,
}

impl Progress {
    /// A bar on a terminal, else one line per iteration; [`Progress::Silent`] without `progress`.
    pub fn for_stderr(progress: bool) -> Self {
        if !progress {
            Progress::Silent
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(1);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            Progress::Bar(bar)
        } else {
            Progress::Lines { prefix: String::new() }
        }
    }

    /// Reports the start of a call at `iteration` and `env_steps` of the run: a bar shows where
    /// the run stands until the first iteration of this call ends (no estimate before then).
    pub fn start(&self, shape: &RunShape, iteration: u64, env_steps: u64) {
        if let Progress::Bar(bar) = self {
            bar.set_length(shape.total_steps);
            bar.set_position(env_steps);
            bar.set_message(start_message(shape, iteration, env_steps));
        }
    }

    /// Reports one finished iteration; `started` is when this call began and `done` how many
    /// iterations it has run (for the elapsed time and the estimate of what is left).
    pub fn iteration(&self, shape: &RunShape, row: &IterationLog, started: Instant, done: u64) {
        let elapsed = started.elapsed();
        let left = shape.total_iterations.saturating_sub(row.iteration);
        let eta = elapsed.mul_f64(left as f64 / done.max(1) as f64);
        let fields = fields(shape, row, elapsed, eta);
        match self {
            Progress::Bar(bar) => {
                bar.set_position(row.env_steps);
                bar.set_message(fields);
            }
            Progress::Lines { prefix } => eprintln!("{prefix}{fields}"),
            Progress::Silent => {}
        }
    }

    /// Clears a bar of its own; a sweep's shared bar is left to the sweep.
    pub fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// `h:mm:ss`.
pub fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// What a bar says before the first iteration of a call has ended.
fn start_message(shape: &RunShape, iteration: u64, env_steps: u64) -> String {
    format!("it {iteration}/{}  steps {}  (first iteration running)", shape.total_iterations, thousands(env_steps))
}

/// `v` with `digits` decimals, or `–` where no episode ended in the iteration (NaN).
fn figure(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".to_owned()
    }
}

/// The fields of one progress line.
fn fields(shape: &RunShape, row: &IterationLog, elapsed: Duration, eta: Duration) -> String {
    let mut s = format!(
        "it {}/{}  steps {}  {} sps  return {}  SR@1cm {}  SR@5cm {}",
        row.iteration,
        shape.total_iterations,
        thousands(row.env_steps),
        thousands(row.sps.max(0.0) as u64),
        figure(row.episode_return, 1),
        figure(row.success_1cm, 2),
        figure(row.success_5cm, 2),
    );
    if shape.curriculum {
        s.push_str(&format!("  region {}", row.region));
    }
    s.push_str(&format!("  elapsed {}  eta {}", clock(elapsed), clock(eta)));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_names_every_field() {
        let row = IterationLog {
            iteration: 12,
            env_steps: 1_200_000,
            sps: 41_230.4,
            region: 2,
            episode_return: -512.34,
            success_1cm: 0.812,
            success_5cm: 0.9,
            ..Default::default()
        };
        let shape = RunShape { total_iterations: 180, total_steps: 18_000_000, curriculum: true };
        let line = fields(&shape, &row, Duration::from_secs(29), Duration::from_secs(415));
        assert_eq!(
            line,
            "it 12/180  steps 1,200,000  41,230 sps  return -512.3  SR@1cm 0.81  SR@5cm 0.90  region 2  elapsed 0:00:29  eta 0:06:55"
        );
        let plain = fields(&RunShape { curriculum: false, ..shape }, &row, Duration::ZERO, Duration::ZERO);
        assert!(!plain.contains("region"), "{plain}");
        let none_ended =
            IterationLog { episode_return: f64::NAN, success_1cm: f64::NAN, success_5cm: f64::NAN, ..row.clone() };
        let line = fields(&shape, &none_ended, Duration::ZERO, Duration::ZERO);
        assert!(line.contains("  return –  SR@1cm –  SR@5cm –  "), "no episode ended, no figure: {line}");
        // Before any iteration has ended there is nothing to estimate from.
        assert_eq!(start_message(&shape, 0, 0), "it 0/180  steps 0  (first iteration running)");
        assert_eq!(
            (thousands(0), thousands(999), thousands(1000), clock(Duration::from_secs(3725))),
            ("0".into(), "999".into(), "1,000".into(), "1:02:05".into())
        );
    }
}
