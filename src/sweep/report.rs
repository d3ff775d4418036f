//! `reachrl report`: the thesis's Tables 7.1–7.4 and learning-curve figures 7.1–7.4 rebuilt from
//! a sweep's run directories, with Agent 5 evaluated here and the workspace figures drawn.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::spec::{robot_label, Sweep};
use crate::agent::Agent;
use crate::backend::BackendKind;
use crate::config::profile::Profile;
use crate::config::TrainConfig;
use crate::env::params::JointLimitParams;
use crate::env::{DamperParams, EnvParams, Task};
use crate::error::{Error, Result};
use crate::eval::pinv::{evaluate_agent, evaluate_pinv, PinvSetup};
use crate::eval::FinalEval;
use crate::eval::Metrics;
use crate::figure::curve::{plot_panels, Panel};
use crate::plan::agent8::PlannerParams;
use crate::report::thesis_tables::{agent_rows, ResultTable, Row, TrainedSteps, BEST, BEYOND, TABLES};
use crate::robot::load_robot;
use crate::run::EVAL_FILE;
use crate::thesis::thesis_row_for;
use crate::train::finish::curve_points;
use crate::workspace::cache::load_or_sample;
use crate::workspace::plot::plot_regions;
use crate::workspace::WorkspaceSpec;

/// What the report is built from and where it goes.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// The sweep's run directories.
    pub runs_dir: PathBuf,
    /// Output directory.
    pub out: PathBuf,
    /// Cache directory.
    pub cache: PathBuf,
    /// Agent 5 setup (backend, threads; task, collisions, episodes and the environment's numbers
    /// are set per table from the runs).
    pub pinv: PinvSetup,
    /// Shipped best learned agents, `<robot>-<task>[-coll]/` each (`results/best`), shown as an
    /// extra row where one exists.
    pub best_dir: Option<PathBuf>,
    /// Further seeds of the runs, `<run>-s<k>/` each: a row's cells show mean ± half the range.
    pub seeds_dir: Option<PathBuf>,
    /// The profile the sweep's runs are read under (the tables' captions and Agent 5's settings
    /// come from the runs' configs).
    pub profile: Profile,
    /// Under a profile: the default profile's sweep and run directories, whose values each cell
    /// shows first.
    pub defaults: Option<(Sweep, PathBuf)>,
}

/// The files written.
#[derive(Clone, Debug, Default)]
pub struct ReportFiles {
    /// Markdown with all tables.
    pub markdown: PathBuf,
    /// Every other file (CSV tables, figures).
    pub others: Vec<PathBuf>,
}

/// (robot label, pose, agent, collisions) → the run's config.
fn run_configs(sweep: &Sweep) -> BTreeMap<(String, bool, Agent, bool), &TrainConfig> {
    sweep
        .runs
        .iter()
        .map(|r| {
            let c = &r.config;
            ((robot_label(&c.robot), c.task == Task::Pose, c.agent, c.collisions), c)
        })
        .collect()
}

/// The directories in `runs_dir` the report does not read, each with the reason: every one
/// whose name is not a run of the sweep (the report's own output folder aside).
pub fn ignored_dirs(sweep: &Sweep, runs_dir: &Path, out: &Path) -> Vec<(String, String)> {
    let Ok(entries) = std::fs::read_dir(runs_dir) else { return Vec::new() };
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().ok() == Some(a));
    let mut ignored: Vec<(String, String)> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir() && !e.file_name().to_string_lossy().starts_with('.') && !same(&e.path(), out))
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            if sweep.runs.iter().any(|r| r.config.name == name) {
                return None;
            }
            let why = if e.path().join("config.toml").is_file() {
                format!("a training run, but not one of the {} runs of sweep '{}'", sweep.runs.len(), sweep.name)
            } else {
                "not a run directory (no config.toml)".to_owned()
            };
            Some((name, why))
        })
        .collect();
    ignored.sort();
    ignored
}

/// The run's final evaluation, or why there is none. A run without one is simply missing; one
/// whose file exists but cannot be read also shows as missing, and that is worth a warning.
fn read_eval(dir: &Path) -> std::result::Result<FinalEval, String> {
    let path = dir.join(EVAL_FILE);
    let parsed = match std::fs::read_to_string(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(format!("no {EVAL_FILE}")),
        Err(e) => Err(e.to_string()),
        Ok(text) => serde_json::from_str(&text).map_err(|e| e.to_string()),
    };
    parsed.map_err(|e| {
        let why = format!("{} is unreadable: {e}", path.display());
        eprintln!("warning: {why}; the run shows as missing");
        why
    })
}

/// The folder name of the best agent of a robot, task and collision setting in the best dir.
/// The final evaluations of `name`'s further seeds in `dir` (`<name>-s<k>/`, by k); an
/// unreadable one is an error naming it.
fn seed_evals(dir: Option<&Path>, name: &str) -> Result<Vec<FinalEval>> {
    let Some(dir) = dir else { return Ok(Vec::new()) };
    let prefix = format!("{name}-s");
    let mut found: Vec<(u32, PathBuf)> = std::fs::read_dir(dir)
        .map_err(|e| Error::reading(dir, e))?
        .flatten()
        .filter_map(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            Some((n.strip_prefix(&prefix)?.parse().ok()?, e.path()))
        })
        .collect();
    found.sort();
    found
        .into_iter()
        .map(|(_, d)| read_eval(&d).map_err(|message| Error::BadData { path: d.join(EVAL_FILE), message }))
        .collect()
}

/// The name of the best agent of a robot, task and collision setting under `results/best/`,
/// e.g. `panda-pose-coll`.
pub fn best_name(robot: &str, pose: bool, collisions: bool) -> String {
    format!("{robot}-{}{}", if pose { "pose" } else { "reach" }, if collisions { "-coll" } else { "" })
}

/// Builds the tables of the sweep; robots and which tables come from the sweep's runs.
pub fn build_tables(sweep: &Sweep, o: &ReportOptions) -> Result<Vec<ResultTable>> {
    let names = run_configs(sweep);
    // Each robot with the first of its runs' configs: Agent 5 uses that run's workspace, test
    // episodes and environment numbers, so it meets the trained agents on the same episodes.
    let mut robots: Vec<(String, &crate::config::TrainConfig)> = Vec::new();
    for r in &sweep.runs {
        let label = robot_label(&r.config.robot);
        if !robots.iter().any(|(l, _)| *l == label) {
            robots.push((label, &r.config));
        }
    }
    let mut tables = Vec::new();
    for (id, pose, collisions) in TABLES {
        if !names.keys().any(|k| k.1 == pose && k.3 == collisions) {
            continue;
        }
        let mut rows = Vec::new();
        for (label, first) in &robots {
            // The settings of the robot's runs of this task where it has some (a profile's
            // task-specific settings), else of its first run.
            let cfg = names.iter().find(|(k, _)| k.0 == *label && k.1 == pose).map_or(*first, |(_, c)| *c);
            let thesis = |agent: Agent, sw: bool| thesis_row_for(label, pose, collisions, agent, sw);
            // Agent 5, evaluated now on the same test episodes.
            let robot = load_robot(&cfg.robot)?;
            let spec = WorkspaceSpec::for_robot(&robot.config, cfg.workspace.samples, cfg.workspace.seed);
            let task = if pose { Task::Pose } else { Task::Reach };
            // Agents 5–8 run on the run's environment numbers, each with its own controller.
            let limits = JointLimitParams::default();
            let env_of =
                |a: Agent, env: EnvParams| a.env(EnvParams { collisions, ..env }, limits, DamperParams::AGENT7);
            let setup = PinvSetup {
                task,
                collisions,
                episodes: cfg.eval.episodes,
                env: env_of(Agent::Pinv, cfg.env_params()),
                record: None,
                point_set: cfg.workspace.point_set().map(PathBuf::from),
                stopped_at_contact: cfg.eval.stopped_at_contact,
                points_per_region: cfg.workspace.points_per_region,
                ..o.pinv.clone()
            };
            eprintln!("table {id}, {label}: Agent 5 on {} test episodes", setup.episodes);
            let pinv = evaluate_pinv(&robot, &spec, &o.cache, &setup)?;
            let beyond = PinvSetup { backend: BackendKind::Cpu, ..setup.clone() };
            rows.push(Row {
                robot: label.clone(),
                agent: Agent::Pinv.label(),
                metrics: Some(pinv.metrics),
                source: format!("evaluated now ({})", pinv.device),
                thesis: thesis(Agent::Pinv, false),
                steps: None,
                default: None,
                seeds: Vec::new(),
            });
            for (agent, sw) in agent_rows(collisions).into_iter().skip(1) {
                let Some(run) = names.get(&(label.clone(), pose, agent, collisions)) else {
                    rows.push(Row {
                        robot: label.clone(),
                        agent: agent.row_label(sw),
                        metrics: None,
                        source: "not in the sweep".into(),
                        thesis: thesis(agent, sw),
                        steps: None,
                        default: None,
                        seeds: Vec::new(),
                    });
                    continue;
                };
                let name = &run.name;
                let e = read_eval(&o.runs_dir.join(name));
                let metrics: Option<Metrics> =
                    e.as_ref().ok().and_then(|e| if sw { e.switching } else { Some(e.policy) });
                let source = match &e {
                    Ok(e) => format!("{name} ({:.1} M steps)", e.env_steps as f64 / 1e6),
                    Err(why) => format!("{name}: {why}"),
                };
                let seeds = seed_evals(o.seeds_dir.as_deref(), name)?
                    .into_iter()
                    .filter_map(|e| if sw { e.switching } else { Some(e.policy) })
                    .collect();
                rows.push(Row {
                    robot: label.clone(),
                    agent: agent.row_label(sw),
                    metrics,
                    source,
                    thesis: thesis(agent, sw),
                    steps: e.ok().map(|e| TrainedSteps { trained: e.env_steps, config: run.total_steps() }),
                    default: None,
                    seeds,
                });
            }
            // Beyond the thesis, on the same test episodes.
            let evaluated = |agent: Agent, m: Metrics, source: String| Row {
                robot: label.clone(),
                agent: agent.label(),
                metrics: Some(m),
                source,
                thesis: None,
                steps: None,
                default: None,
                seeds: Vec::new(),
            };
            // Agent 7 where collisions count (it serves nowhere else), Agents 6 and 8 in every
            // table; Agent 7's and 8's controllers run on the CPU backend.
            for agent in BEYOND.into_iter().filter(|&a| collisions || a != Agent::Damper) {
                let on = if agent == Agent::Nullspace { &setup } else { &beyond };
                eprintln!("table {id}, {label}: Agent {agent} on {} test episodes", on.episodes);
                let s = PinvSetup { env: env_of(agent, on.env), ..on.clone() };
                let (r, plans) = evaluate_agent(agent, &robot, &spec, &o.cache, &s, &PlannerParams::default())?;
                let source = match plans {
                    Some(p) => format!(
                        "evaluated now ({}; {:.2} ms planning per episode, {} of {} without a plan)",
                        r.device,
                        1e3 * p.mean_seconds,
                        p.failures.iter().sum::<usize>(),
                        p.episodes
                    ),
                    None => format!("evaluated now ({})", r.device),
                };
                rows.push(evaluated(agent, r.metrics, source));
            }
            if let Some(best) = &o.best_dir {
                let dir = best.join(best_name(label, pose, collisions));
                if let Ok(e) = read_eval(&dir) {
                    let m = e.switching.unwrap_or(e.policy);
                    let wrong = if e.robot != *label {
                        Some(format!("it evaluates robot '{}', not '{label}'", e.robot))
                    } else {
                        m.implausible(pose, collisions)
                    };
                    if let Some(why) = wrong {
                        return Err(Error::BadData {
                            path: dir.join(EVAL_FILE),
                            message: format!("cannot be the best agent {} ({why})", best_name(label, pose, collisions)),
                        });
                    }
                    rows.push(Row {
                        robot: label.clone(),
                        agent: BEST.into(),
                        metrics: Some(e.switching.unwrap_or(e.policy)),
                        source: format!("{} ({:.1} M steps, {})", e.run, e.env_steps as f64 / 1e6, dir.display()),
                        thesis: None,
                        steps: None,
                        default: None,
                        seeds: Vec::new(),
                    });
                }
            }
        }
        tables.push(ResultTable { id: id.into(), pose, collisions, rows, profile: o.profile });
    }
    Ok(tables)
}

/// Sets each row's default-profile metrics from the same table, robot and agent of `defaults`.
fn merge_defaults(tables: &mut [ResultTable], defaults: &[ResultTable]) {
    for t in tables {
        let Some(d) = defaults.iter().find(|d| d.id == t.id) else { continue };
        for r in &mut t.rows {
            r.default = d.rows.iter().find(|x| x.robot == r.robot && x.agent == r.agent).and_then(|x| x.metrics);
        }
    }
}

/// Learning curves: per table, one panel per robot, one curve (episode return) per agent.
fn draw_curves(sweep: &Sweep, o: &ReportOptions, files: &mut ReportFiles) -> Result<()> {
    let names = run_configs(sweep);
    for (id, pose, collisions) in TABLES {
        let mut panels = Vec::new();
        // Robots in the sweep's order (the thesis's: P7, J7, J6, U6).
        let mut robots: Vec<String> = Vec::new();
        for r in
            sweep.runs.iter().filter(|r| (r.config.task == Task::Pose) == pose && r.config.collisions == collisions)
        {
            let label = robot_label(&r.config.robot);
            if !robots.contains(&label) {
                robots.push(label);
            }
        }
        if robots.is_empty() {
            continue;
        }
        for robot in &robots {
            let mut series = Vec::new();
            let mut missing = Vec::new();
            for agent in Agent::TRAINED {
                let Some(run) = names.get(&(robot.clone(), pose, agent, collisions)) else { continue };
                match curve_points(&o.runs_dir.join(&run.name).join("metrics.csv")) {
                    Ok(p) if !p.is_empty() => series.push((
                        format!("agent {agent}"),
                        p.iter().map(|p| (p.env_steps / 1e6, p.episode_return)).collect(),
                    )),
                    _ => missing.push(agent.to_string()),
                }
            }
            let title = match missing.is_empty() {
                true => robot.clone(),
                false => format!("{robot} (missing: agent {})", missing.join(", ")),
            };
            panels.push(Panel::new(title, "episode return", series));
        }
        let stem = o.out.join(format!("fig_{}", id.replace('.', "_")));
        let (png, svg) = (stem.with_extension("png"), stem.with_extension("svg"));
        let title = format!(
            "Fig. {id}: learning curves, {} targets, self-collisions {}",
            if pose { "full-pose" } else { "position" },
            if collisions { "on" } else { "ignored" }
        );
        plot_panels(&title, "environment steps (millions)", &panels, &png, &svg)?;
        files.others.extend([png, svg]);
    }
    Ok(())
}

/// The lock file of a report's output folder.
pub const REPORT_LOCK: &str = ".reachrl-report.lock";

/// Writes the tables (markdown and CSV), the curves and the workspace figures.
pub fn write_report(sweep: &Sweep, o: &ReportOptions) -> Result<(Vec<ResultTable>, ReportFiles)> {
    if !o.runs_dir.is_dir() {
        eprintln!(
            "note: {} is not a directory: every trained run shows as missing (give the sweep's runs with --runs-dir)",
            o.runs_dir.display()
        );
    }
    std::fs::create_dir_all(&o.out).map_err(|e| Error::writing(&o.out, e))?;
    // One report writes a folder at a time, so its files all come from one call; the
    // temporaries a killed one left go first.
    let _lock = crate::io::lock::DirLock::acquire(&o.out, REPORT_LOCK, "report")?;
    crate::io::atomic::remove_stale_temps(&o.out);
    let mut tables = build_tables(sweep, o)?;
    if let Some((default_sweep, default_runs)) = &o.defaults {
        eprintln!("the default profile's values: {}", default_runs.display());
        let d = ReportOptions {
            runs_dir: default_runs.clone(),
            profile: Profile::Default,
            defaults: None,
            best_dir: None,
            ..o.clone()
        };
        merge_defaults(&mut tables, &build_tables(default_sweep, &d)?);
    }
    let mut files = ReportFiles { markdown: o.out.join("tables.md"), others: Vec::new() };
    let cells = match o.profile {
        Profile::Default => "reachrl / thesis".to_owned(),
        p => format!(
            "default / {} / thesis (the default's runs: {})",
            p.name(),
            o.defaults.as_ref().map_or("none".into(), |d| d.1.display().to_string())
        ),
    };
    let mut md = format!("# Results of sweep '{}' ({})\n\nEach cell: {cells}.\n\n", sweep.name, o.runs_dir.display());
    for t in &tables {
        md += &t.markdown();
        md += "\n";
        let csv = o.out.join(format!("table_{}.csv", t.id.replace('.', "_")));
        crate::io::write_atomic(&csv, t.csv().as_bytes())?;
        files.others.push(csv);
    }
    md += &crate::report::agreement::agreement_lines(&tables);
    md += "\n";
    md += &super::compute::compute_line(&super::compute::sweep_compute(sweep, &o.runs_dir), sweep.runs.len());
    md += "\n";
    let ignored = ignored_dirs(sweep, &o.runs_dir, &o.out);
    if !ignored.is_empty() {
        md += &format!("Directories in {} not read ({}):\n\n", o.runs_dir.display(), ignored.len());
        eprintln!("not read in {} ({}):", o.runs_dir.display(), ignored.len());
        for (name, why) in &ignored {
            md += &format!("- `{name}`: {why}\n");
            eprintln!("  {name}: {why}");
        }
    }
    crate::io::write_atomic(&files.markdown, md.as_bytes())?;
    crate::io::json::write_json(&o.out.join("tables.json"), &tables)?;
    eprintln!("drawing the learning curves");
    draw_curves(sweep, o, &mut files)?;
    let mut drawn = Vec::new();
    for r in &sweep.runs {
        let label = robot_label(&r.config.robot);
        if drawn.contains(&label) {
            continue;
        }
        drawn.push(label.clone());
        eprintln!("drawing the workspace regions of {label}");
        let robot = load_robot(&r.config.robot)?;
        let spec = WorkspaceSpec::for_robot(&robot.config, r.config.workspace.samples, r.config.workspace.seed);
        let (ws, _, _) = load_or_sample(&robot.chain, &spec, None, &o.cache)?;
        let stem = o.out.join(format!("{label}_regions"));
        let (png, svg) = (stem.with_extension("png"), stem.with_extension("svg"));
        plot_regions(&label, &ws, &png, &svg)?;
        files.others.extend([png, svg]);
    }
    Ok((tables, files))
}
