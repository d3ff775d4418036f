//! How a training run reports its progress: a bar on a terminal, one plain line per iteration
//! where stderr is not one (nohup, tee, a pipe, a Slurm log — the way SB3 and rsl_rl log), or
//! nothing.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

use super::log::IterationLog;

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
                ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            Progress::Bar(bar)
        } else {
            Progress::Lines { prefix: String::new() }
        }
    }

    /// Reports the start of a call at `env_steps` of the run.
    pub fn start(&self, shape: &RunShape, env_steps: u64) {
        if let Progress::Bar(bar) = self {
            bar.set_length(shape.total_steps);
            bar.set_position(env_steps);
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

/// `1234567` as `1,234,567`.
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The fields of one progress line.
fn fields(shape: &RunShape, row: &IterationLog, elapsed: Duration, eta: Duration) -> String {
    let mut s = format!(
        "it {}/{}  steps {}  {} sps  return {:.1}  SR@1cm {:.2}  SR@5cm {:.2}",
        row.iteration,
        shape.total_iterations,
        thousands(row.env_steps),
        thousands(row.sps.max(0.0) as u64),
        row.episode_return,
        row.success_1cm,
        row.success_5cm,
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
        assert_eq!(
            (thousands(0), thousands(999), thousands(1000), clock(Duration::from_secs(3725))),
            ("0".into(), "999".into(), "1,000".into(), "1:02:05".into())
        );
    }
}
