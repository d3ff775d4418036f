//! What a sweep's training cost: each run's rollout and update wall seconds summed over its
//! `metrics.csv` (every iteration, across resumes; curriculum checks and final evaluations not
//! included), and the total, as the line `reachrl report` writes under its tables.

use std::path::Path;

use super::spec::Sweep;
use crate::error::Result;
use crate::train::log::MetricsTable;

/// One run's training seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct RunCompute {
    /// Run name.
    pub name: String,
    /// Rollout plus update seconds over its iterations.
    pub seconds: f64,
}

/// The rollout and update seconds of the finished run in `dir`, or `None` where it has not
/// finished (no final evaluation, as the tables read it) or logged no `metrics.csv`. A
/// `metrics.csv` without the two columns, or with a row whose two values are missing or not
/// numbers, is an error naming it.
pub fn run_compute(name: &str, dir: &Path) -> Result<Option<RunCompute>> {
    let path = dir.join("metrics.csv");
    if !dir.join(crate::run::EVAL_FILE).is_file() || !path.is_file() {
        return Ok(None);
    }
    let table = MetricsTable::read(&path)?;
    let bad = |message: String| crate::error::Error::BadData { path: path.clone(), message };
    let column =
        |c: &str| table.column(c).ok_or_else(|| bad(format!("no `{c}` column (columns: {})", table.header.join(", "))));
    let (rollout, update) = (column("rollout_s")?, column("update_s")?);
    let mut seconds = 0.0;
    for (i, row) in table.rows.iter().enumerate() {
        match (row.get(rollout), row.get(update)) {
            (Some(r), Some(u)) if r.is_finite() && u.is_finite() => seconds += r + u,
            _ => return Err(bad(format!("data row {}: `rollout_s` and `update_s` must be numbers of seconds", i + 1))),
        }
    }
    Ok(Some(RunCompute { name: name.to_owned(), seconds }))
}

/// Every finished run of `sweep` in `runs_dir` with a readable log, in the sweep's order; a
/// finished run whose log is missing or unreadable is left out with a warning naming it.
pub fn sweep_compute(sweep: &Sweep, runs_dir: &Path) -> Vec<RunCompute> {
    let mut found = Vec::new();
    for run in &sweep.runs {
        let (name, dir) = (&run.config.name, runs_dir.join(&run.config.name));
        match run_compute(name, &dir) {
            Ok(Some(c)) => found.push(c),
            Ok(None) if dir.join(crate::run::EVAL_FILE).is_file() => {
                eprintln!("warning: {name} has no metrics.csv; it is left out of the training compute")
            }
            Ok(None) => {}
            Err(e) => eprintln!("warning: {e}; {name} is left out of the training compute"),
        }
    }
    found
}

/// The markdown line: runs, total hours, the longest run.
pub fn compute_line(runs: &[RunCompute], of: usize) -> String {
    let total: f64 = runs.iter().map(|r| r.seconds).sum();
    let longest = runs.iter().max_by(|a, b| a.seconds.total_cmp(&b.seconds));
    let longest = longest.map_or(String::new(), |r| format!("; longest {} ({:.0} min)", r.name, r.seconds / 60.0));
    format!(
        "Training compute: {} of {of} runs finished and logged, {:.1} h of rollouts and updates in all (the wall \
         seconds each run's `metrics.csv` logs per iteration, on the host that trained it and beside \
         whatever shared its cores; curriculum checks and final evaluations not included){longest}.\n",
        runs.len(),
        total / 3600.0
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_rollout_and_update_seconds_of_every_iteration() {
        let dir = tempfile::tempdir().unwrap();
        let run = dir.path().join("r");
        std::fs::create_dir_all(&run).unwrap();
        std::fs::write(run.join("metrics.csv"), "iteration,rollout_s,sps,update_s\n1,10.5,1,100\n2,9.5,1,80\n")
            .unwrap();
        assert_eq!(run_compute("r", &run).unwrap(), None, "not finished: no eval.json");
        std::fs::write(run.join("eval.json"), "{}").unwrap();
        let other = dir.path().join("no-log");
        std::fs::create_dir_all(&other).unwrap();
        std::fs::write(other.join("eval.json"), "{}").unwrap();
        assert_eq!(run_compute("no-log", &other).unwrap(), None, "finished without a log");
        let c = run_compute("r", &run).unwrap().unwrap();
        assert_eq!(c.seconds, 200.0);
        assert_eq!(run_compute("none", &dir.path().join("none")).unwrap(), None);
        let line = compute_line(&[c, RunCompute { name: "s".into(), seconds: 3400.0 }], 5);
        assert!(line.starts_with("Training compute: 2 of 5 runs finished and logged, 1.0 h"), "{line}");
        assert!(line.contains("longest s (57 min)"), "{line}");
        std::fs::write(run.join("metrics.csv"), "iteration,sps\n1,3\n").unwrap();
        let e = run_compute("r", &run).unwrap_err().to_string();
        assert!(e.contains("metrics.csv") && e.contains("rollout_s"), "{e}");
        std::fs::write(run.join("metrics.csv"), "iteration,rollout_s,update_s\n1,1,2\n2,x,3\n3,1\n").unwrap();
        let e = run_compute("r", &run).unwrap_err().to_string();
        assert!(e.contains("metrics.csv") && e.contains("data row 2"), "{e}");
    }
}
