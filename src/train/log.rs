//! The per-iteration metrics log, `metrics.csv` in the run directory, under fixed column names,
//! and the same numbers as TensorBoard scalars ([`super::tensorboard`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::ppo::LossStats;

/// One row of `metrics.csv`.
#[derive(Clone, Debug, Default, Serialize)]
pub struct IterationLog {
    /// Iteration (1-based).
    pub iteration: u64,
    /// Environment steps so far.
    pub env_steps: u64,
    /// Environment steps per second over this iteration, update included.
    pub sps: f64,
    /// Curriculum region the rollout used.
    pub region: usize,
    /// Episodes that ended during the rollout.
    pub episodes: usize,
    /// Their mean return.
    pub episode_return: f64,
    /// Their mean length.
    pub episode_length: f64,
    /// Share of them that ended within 1 cm.
    pub success_1cm: f64,
    /// Share that ended within 5 cm.
    pub success_5cm: f64,
    /// Mean final distance (cm).
    pub final_distance_cm: f64,
    /// Update statistics.
    #[serde(flatten)]
    pub loss: LossStats,
    /// Seconds spent on the rollout.
    pub rollout_s: f64,
    /// Seconds spent on the update.
    pub update_s: f64,
    /// Share that ended before the time limit, i.e. in a self-collision (0 with collisions
    /// ignored; a collision on the very last step counts as a time-limit end).
    pub collision_rate: f64,
}

/// A number written with a fixed count of decimals (`NaN` where no episode gave one).
struct Fixed<const DECIMALS: usize>(f64);

impl<const DECIMALS: usize> serde::Serialize for Fixed<DECIMALS> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{:.*}", DECIMALS, self.0))
    }
}

/// The columns of `metrics.csv`, in order, as written: the header is these field names.
#[derive(Serialize)]
struct CsvRow {
    iteration: u64,
    env_steps: u64,
    sps: Fixed<1>,
    region: usize,
    episodes: usize,
    episode_return: Fixed<4>,
    episode_length: Fixed<1>,
    success_1cm: Fixed<4>,
    success_5cm: Fixed<4>,
    final_distance_cm: Fixed<3>,
    policy_loss: Fixed<6>,
    value_loss: Fixed<6>,
    entropy: Fixed<4>,
    approx_kl: Fixed<6>,
    clip_fraction: Fixed<4>,
    explained_variance: Fixed<4>,
    grad_norm: Fixed<4>,
    samples: u64,
    rollout_s: Fixed<3>,
    update_s: Fixed<3>,
    collision_rate: Fixed<4>,
}

impl From<&IterationLog> for CsvRow {
    fn from(r: &IterationLog) -> Self {
        let l = &r.loss;
        CsvRow {
            iteration: r.iteration,
            env_steps: r.env_steps,
            sps: Fixed(r.sps),
            region: r.region,
            episodes: r.episodes,
            episode_return: Fixed(r.episode_return),
            episode_length: Fixed(r.episode_length),
            success_1cm: Fixed(r.success_1cm),
            success_5cm: Fixed(r.success_5cm),
            final_distance_cm: Fixed(r.final_distance_cm),
            policy_loss: Fixed(l.policy_loss),
            value_loss: Fixed(l.value_loss),
            entropy: Fixed(l.entropy),
            approx_kl: Fixed(l.approx_kl),
            clip_fraction: Fixed(l.clip_fraction),
            explained_variance: Fixed(l.explained_variance),
            grad_norm: Fixed(l.grad_norm),
            samples: l.samples,
            rollout_s: Fixed(r.rollout_s),
            update_s: Fixed(r.update_s),
            collision_rate: Fixed(r.collision_rate),
        }
    }
}

/// The header line's fields, from [`CsvRow`]'s field names.
fn header() -> csv::StringRecord {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(CsvRow::from(&IterationLog::default())).expect("a row of numbers serialises");
    let text = w.into_inner().expect("writing to memory does not fail");
    let mut r = csv::Reader::from_reader(text.as_slice());
    r.headers().expect("the header just written reads back").clone()
}

/// A `metrics.csv` read back: its header and every row's values (NaN where a cell is not a
/// number).
pub struct MetricsTable {
    /// Column names.
    pub header: Vec<String>,
    /// One entry per row, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl MetricsTable {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let bad = |e| Error::csv("reading", path, e);
        let mut r = csv::ReaderBuilder::new().flexible(true).from_path(path).map_err(bad)?;
        let header = r.headers().map_err(bad)?.iter().map(str::to_owned).collect();
        let rows = r
            .records()
            .map(|rec| Ok(rec.map_err(bad)?.iter().map(|v| v.parse().unwrap_or(f64::NAN)).collect()))
            .collect::<Result<_>>()?;
        Ok(MetricsTable { header, rows })
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// A row as `(column, value)` pairs, with the numbers `metrics.csv` writes.
fn scalars(row: &IterationLog) -> Vec<(String, f64)> {
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
    w.serialize(CsvRow::from(row)).expect("a row of numbers serialises");
    let line = String::from_utf8(w.into_inner().expect("writing to memory does not fail")).expect("CSV of numbers");
    header()
        .iter()
        .zip(line.trim_end().split(','))
        .map(|(h, v)| (h.to_owned(), v.parse().unwrap_or(f64::NAN)))
        .collect()
}

/// Appends rows to `metrics.csv` and the run's TensorBoard event file.
pub struct MetricsLog {
    path: PathBuf,
    events: Option<super::tensorboard::EventFile>,
}

impl MetricsLog {
    /// Opens the log of `run_dir`, keeping only rows up to `iteration` (those a resumed run has
    /// already accounted for); a fresh run passes 0.
    pub fn open(run_dir: &Path, iteration: u64) -> Result<Self> {
        let path = run_dir.join("metrics.csv");
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&header()).map_err(|e| Error::csv("writing", &path, e))?;
        if path.is_file() {
            let failed = |e| Error::csv("reading", &path, e);
            let mut r = csv::ReaderBuilder::new().flexible(true).from_path(&path).map_err(failed)?;
            for rec in r.records() {
                let rec = rec.map_err(failed)?;
                if rec.get(0).and_then(|v| v.parse::<u64>().ok()).is_some_and(|i| i <= iteration) {
                    w.write_record(&rec).map_err(|e| Error::csv("writing", &path, e))?;
                }
            }
        }
        let body = w.into_inner().map_err(|e| Error::writing(&path, e.into_error()))?;
        crate::io::write_atomic(&path, &body)?;
        let kept = MetricsTable::read(&path)?;
        let rows: Vec<Vec<(String, f64)>> =
            kept.rows.iter().map(|r| kept.header.iter().cloned().zip(r.iter().copied()).collect()).collect();
        let events = super::tensorboard::EventFile::create(run_dir, &rows)?;
        Ok(MetricsLog { path, events: Some(events) })
    }

    /// The log of `run_dir` without touching the file (for a run being inspected, not trained).
    pub fn open_readonly(run_dir: &Path) -> Self {
        MetricsLog { path: run_dir.join("metrics.csv"), events: None }
    }

    /// Appends one row.
    pub fn append(&self, row: &IterationLog) -> Result<()> {
        let f = std::fs::OpenOptions::new().append(true).open(&self.path).map_err(|e| Error::writing(&self.path, e))?;
        let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(f);
        w.serialize(CsvRow::from(row)).map_err(|e| Error::csv("writing", &self.path, e))?;
        w.flush().map_err(|e| Error::writing(&self.path, e))?;
        match &self.events {
            Some(events) => events.append(&scalars(row)),
            None => Ok(()),
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(iteration: u64) -> IterationLog {
        IterationLog {
            iteration,
            env_steps: iteration * 100,
            sps: 1234.56,
            episode_return: f64::NAN,
            success_5cm: 0.123456,
            loss: LossStats { approx_kl: 0.0012345678, samples: 7, ..Default::default() },
            ..Default::default()
        }
    }

    #[test]
    fn the_header_names_every_column_in_order() {
        assert_eq!(
            header().iter().collect::<Vec<_>>().join(","),
            "iteration,env_steps,sps,region,episodes,episode_return,episode_length,success_1cm,success_5cm,\
             final_distance_cm,policy_loss,value_loss,entropy,approx_kl,clip_fraction,explained_variance,grad_norm,\
             samples,rollout_s,update_s,collision_rate"
        );
    }

    #[test]
    fn rows_append_with_fixed_decimals_and_a_resume_keeps_only_accounted_rows() {
        let dir = tempfile::tempdir().unwrap();
        let log = MetricsLog::open(dir.path(), 0).unwrap();
        for i in 1..=3 {
            log.append(&row(i)).unwrap();
        }
        let text = std::fs::read_to_string(log.path()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[1], "1,100,1234.6,0,0,NaN,0.0,0.0000,0.1235,0.000,0.000000,0.000000,0.0000,0.001235,0.0000,0.0000,0.0000,7,0.000,0.000,0.0000");
        // A run resumed from its iteration-2 checkpoint drops the row it will redo.
        MetricsLog::open(dir.path(), 2).unwrap();
        let table = MetricsTable::read(&dir.path().join("metrics.csv")).unwrap();
        assert_eq!(table.rows.len(), 2);
        let (steps, ret) = (table.column("env_steps").unwrap(), table.column("episode_return").unwrap());
        assert_eq!(table.rows[1][steps], 200.0);
        assert!(table.rows[1][ret].is_nan(), "NaN is written and read back as NaN");
    }

    #[test]
    fn a_missing_log_is_an_error_naming_the_file() {
        let path = Path::new("/nonexistent/metrics.csv");
        let e = MetricsTable::read(path).err().unwrap().to_string();
        assert!(e.contains("/nonexistent/metrics.csv"), "{e}");
    }
}
