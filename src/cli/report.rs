//! `reachrl report`: rebuilds the thesis's Tables 7.1–7.4 (markdown, CSV, JSON) and learning
//! curves (Fig. 7.1–7.4, PNG and SVG) from a sweep's run directories, with Agent 5 evaluated
//! on the same test episodes, plus the workspace figures.

use std::path::{Path, PathBuf};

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
    /// The sweep's run directories (default: runs/<sweep name>, or runs/<sweep name>-<profile>;
    /// where that holds none of the sweep's runs, the shipped results: results/sweep with
    /// results/best, or results/thesis-code).
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// Output directory (default: <runs dir>/report; runs/report[-<profile>] for the shipped
    /// results).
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
    /// Further seeds of the sweep's runs: `<run>-s<k>/` directories (as `sweep ship --run`
    /// writes them, e.g. results/thesis-code-seeds); a run with some shows mean ± half the range
    /// over all its seeds.
    #[arg(long)]
    seeds_dir: Option<PathBuf>,
}

/// The best agents shipped beside the sweep's results.
const SHIPPED_BEST: &str = "results/best";

/// The run directories a report reads by default, and whether they are the shipped results:
/// the sweep's own (`runs/<sweep>[-<profile>]`) where they hold any of its runs, else the
/// results shipped for the profile where they exist (the case on a fresh checkout).
/// Paths are under `root` (the working directory: empty).
fn default_runs_dir(sweep: &Sweep, profile: Profile, root: &Path) -> (PathBuf, bool) {
    let (own, shipped) = match profile {
        Profile::Default => (root.join("runs").join(&sweep.name), root.join("results/sweep")),
        p => (root.join("runs").join(format!("{}-{}", sweep.name, p.name())), root.join("results/thesis-code")),
    };
    let has_runs = |d: &PathBuf| sweep.runs.iter().any(|r| d.join(&r.config.name).join("config.toml").is_file());
    if has_runs(&own) || !has_runs(&shipped) {
        return (own, false);
    }
    eprintln!(
        "note: {} holds none of the sweep's runs: reading the shipped results in {} (give --runs-dir for other runs)",
        own.display(),
        shipped.display()
    );
    (shipped, true)
}

/// Builds and writes the report, and prints the tables.
pub fn run(a: Args) -> Result<()> {
    if let Some(d) = a.seeds_dir.as_ref().filter(|d| !d.is_dir()) {
        return Err(crate::error::Error::InvalidValue {
            what: "--seeds-dir".into(),
            value: d.display().to_string(),
            valid: "a directory of finished runs named <run>-s<k> (e.g. results/thesis-code-seeds)".into(),
        });
    }
    if let Some(d) = a.best_dir.as_ref().filter(|d| !d.is_dir()) {
        return Err(crate::error::Error::InvalidValue {
            what: "--best-dir".into(),
            value: d.display().to_string(),
            valid: "a directory of shipped runs named <robot>-<task>[-coll] (e.g. results/best)".into(),
        });
    }
    let profiled = a.profile != Profile::Default;
    let sweep = Sweep::load_as(&a.sweep, profiled.then_some(a.profile))?;
    let (runs_dir, shipped) = match a.runs_dir {
        Some(d) => (d, false),
        None => default_runs_dir(&sweep, a.profile, Path::new("")),
    };
    let best_dir = match (&a.best_dir, shipped && !profiled) {
        (None, true) => Some(PathBuf::from(SHIPPED_BEST)).filter(|d| d.is_dir()),
        _ => a.best_dir,
    };
    let defaults = match profiled {
        true => Some((Sweep::load(&a.sweep)?, a.default_runs_dir.unwrap_or_else(|| PathBuf::from("results/sweep")))),
        false => None,
    };
    let out = a.out.unwrap_or_else(|| match (shipped, profiled) {
        (false, _) => runs_dir.join("report"),
        (true, false) => PathBuf::from("runs/report"),
        (true, true) => PathBuf::from("runs").join(format!("report-{}", a.profile.name())),
    });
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
        best_dir,
        seeds_dir: a.seeds_dir,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::TrainConfig;
    use crate::sweep::spec::SweepRun;

    #[test]
    fn a_checkout_without_runs_reads_the_shipped_results() {
        let root = tempfile::tempdir().unwrap();
        let config = TrainConfig::parse(
            "name = \"panda-reach-a3\"\nrobot = \"panda\"\ntask = \"reach\"\nagent = 3\n",
            Path::new("a.toml"),
        )
        .unwrap();
        let sweep =
            Sweep { name: "sweep".into(), path: "sweep.toml".into(), runs: vec![SweepRun { index: 0, config }] };
        let run_in = |d: &str| {
            std::fs::create_dir_all(root.path().join(d).join("panda-reach-a3")).unwrap();
            std::fs::write(root.path().join(d).join("panda-reach-a3/config.toml"), "").unwrap();
        };
        let own = root.path().join("runs/sweep");
        assert_eq!(default_runs_dir(&sweep, Profile::Default, root.path()), (own.clone(), false), "nothing shipped");
        run_in("results/sweep");
        let shipped = root.path().join("results/sweep");
        assert_eq!(default_runs_dir(&sweep, Profile::Default, root.path()), (shipped, true));
        std::fs::create_dir_all(&own).unwrap();
        assert!(default_runs_dir(&sweep, Profile::Default, root.path()).1, "an empty runs folder has no runs");
        run_in("runs/sweep");
        assert_eq!(default_runs_dir(&sweep, Profile::Default, root.path()), (own, false), "the user's own runs first");
        let profiled = root.path().join("runs/sweep-thesis-code");
        assert_eq!(default_runs_dir(&sweep, Profile::ThesisCode, root.path()), (profiled, false), "none shipped yet");
    }
}
