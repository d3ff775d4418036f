//! `reachrl report`: rebuilds the thesis's Tables 7.1–7.4 (markdown, CSV, JSON) and learning
//! curves (Fig. 7.1–7.4, PNG and SVG) from a sweep's run directories, with Agent 5 evaluated
//! on the same test episodes, plus the workspace figures.

use std::path::PathBuf;

use crate::backend::BackendKind;
use crate::config::profile::Profile;
use crate::env::Task;
use crate::error::Result;
use crate::eval::pinv::PinvSetup;
use crate::io::cache_dir::cache_dir;
use crate::sweep::report::{write_report, ReportOptions};
use crate::sweep::Sweep;

/// Arguments of `reachrl report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep file whose runs the tables show.
    #[arg(long, default_value = "configs/sweep.toml")]
    sweep: PathBuf,
    /// The sweep's run directories (default: runs/<sweep name>).
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// Output directory (default: <runs dir>/report).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Where Agent 5's environments run.
    #[arg(long, value_enum, default_value = "cpu")]
    backend: BackendKind,
    /// Worker threads (CPU backend).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Cache directory for workspaces and collision models.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// Shipped best learned agents (`results/best`: `<robot>-<task>[-coll]/` each, as `sweep
    /// ship` writes them): an extra row under each robot's rows where one exists.
    #[arg(long)]
    best_dir: Option<PathBuf>,
    /// Read the sweep under this profile (`thesis-code`: every run as `sweep run --profile
    /// thesis-code` trained it, Agent 5 under the profile's settings); each cell then shows
    /// default / profile / thesis, the default's values from --default-runs-dir.
    #[arg(long, value_enum, default_value = "default")]
    profile: Profile,
    /// With --profile thesis-code: the default profile's run directories for the cells' first
    /// values (default: results/sweep, the shipped sweep).
    #[arg(long)]
    default_runs_dir: Option<PathBuf>,
}

/// Builds and writes the report, and prints the tables.
pub fn run(a: Args) -> Result<()> {
    if let Some(d) = a.best_dir.as_ref().filter(|d| !d.is_dir()) {
        return Err(crate::error::Error::InvalidValue {
            what: "--best-dir".into(),
            value: d.display().to_string(),
            valid: "a directory of shipped runs named <robot>-<task>[-coll] (e.g. results/best)".into(),
        });
    }
    let profiled = a.profile != Profile::Default;
    let sweep = Sweep::load_as(&a.sweep, profiled.then_some(a.profile))?;
    let runs_dir = a.runs_dir.unwrap_or_else(|| match profiled {
        true => PathBuf::from("runs").join(format!("{}-{}", sweep.name, a.profile.name())),
        false => PathBuf::from("runs").join(&sweep.name),
    });
    let defaults = match profiled {
        true => Some((Sweep::load(&a.sweep)?, a.default_runs_dir.unwrap_or_else(|| PathBuf::from("results/sweep")))),
        false => None,
    };
    let out = a.out.unwrap_or_else(|| runs_dir.join("report"));
    let o = ReportOptions {
        runs_dir,
        out,
        cache: cache_dir(a.cache_dir.as_ref()),
        pinv: PinvSetup {
            task: Task::Reach,
            collisions: false,
            env: crate::env::EnvParams::new(Task::Reach, crate::env::Control::Pinv),
            episodes: 1000,
            backend: a.backend,
            threads: a.threads,
            record: None,
            survey_escapes: false,
            point_set: None,
            stopped_at_contact: false,
            points_per_region: 0,
            validation: false,
        },
        best_dir: a.best_dir,
        profile: a.profile,
        defaults,
    };
    let (tables, files) = write_report(&sweep, &o)?;
    for t in &tables {
        println!("{}", t.markdown());
    }
    println!("wrote {} and {} more files in {}", files.markdown.display(), files.others.len(), o.out.display());
    Ok(())
}
