//! What a run does once its steps are done, and what marks it done: the learning-curve figure
//! from `metrics.csv` and the final evaluation, written as `eval.json` (its presence is what
//! marks a run finished for `reachrl sweep`).

use std::path::{Path, PathBuf};

use super::log::MetricsTable;
use super::runner::Trainer;
use crate::env::Task;
use crate::error::Result;
use crate::eval::FinalEval;
use crate::figure::curve::{plot_panels, Panel, Reference, SeriesLabelPosition};
use crate::run::EVAL_FILE;
use crate::thesis::thesis_row_for;

/// One parsed row of `metrics.csv`, the columns the learning curves draw (NaN where a value is
/// missing, as when no episode ended in the iteration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// Environment steps so far.
    pub env_steps: f64,
    /// Mean return of the episodes that ended.
    pub episode_return: f64,
    /// Share of them that ended within 1 cm.
    pub success_1cm: f64,
    /// Share that ended within 5 cm.
    pub success_5cm: f64,
    /// Their mean final distance (cm).
    pub final_distance_cm: f64,
}

/// Reads the curve columns of a run's `metrics.csv`.
pub fn curve_points(path: &Path) -> Result<Vec<CurvePoint>> {
    let table = MetricsTable::read(path)?;
    let cols =
        ["env_steps", "episode_return", "success_1cm", "success_5cm", "final_distance_cm"].map(|c| table.column(c));
    Ok(table
        .rows
        .iter()
        .map(|v| {
            let get = |c: Option<usize>| c.and_then(|i| v.get(i).copied()).unwrap_or(f64::NAN);
            CurvePoint {
                env_steps: get(cols[0]),
                episode_return: get(cols[1]),
                success_1cm: get(cols[2]),
                success_5cm: get(cols[3]),
                final_distance_cm: get(cols[4]),
            }
        })
        .collect())
}

/// Draws `learning_curve.{png,svg}` in the run directory; returns the PNG's path. Three panels:
/// episode return, the shares of training episodes ending within 1 and 5 cm, and their final
/// distance, with the thesis's final figures for this robot and agent dashed where it has them
/// (its test-episode evaluation of the trained policy, a level to compare the end of the curve
/// with).
pub fn draw_learning_curve(t: &Trainer) -> Result<PathBuf> {
    let pts = curve_points(t.metrics_path())?;
    let curve = |f: fn(&CurvePoint) -> f64| pts.iter().map(|p| (p.env_steps / 1e6, f(p))).collect::<Vec<_>>();
    let (cfg, robot) = (&t.policy.cfg, &t.policy.robot);
    let agent = cfg.agent;
    let pose = cfg.task == Task::Pose;
    let thesis = thesis_row_for(&robot.chain.name, pose, cfg.collisions, agent, false);
    let reference = |label: &str, v: Option<f32>, series: usize| {
        v.map(|y| Reference { label: format!("thesis {label} (agent {agent})"), y: f64::from(y), series })
    };
    let ret = Panel::new("episode return", "return", vec![(format!("agent {agent}"), curve(|p| p.episode_return))]);
    let mut success = Panel::new(
        "training episodes ending within 1 / 5 cm",
        "share of episodes",
        vec![("SR@1cm".into(), curve(|p| p.success_1cm)), ("SR@5cm".into(), curve(|p| p.success_5cm))],
    );
    success.y_bounds = (Some(0.0), Some(1.0));
    success.references.extend(reference("SR@1cm", thesis.and_then(|r| r.sr1), 0));
    success.references.extend(reference("SR@5cm", thesis.and_then(|r| r.sr5), 1));
    let mut distance =
        Panel::new("final distance", "cm", vec![(format!("agent {agent}"), curve(|p| p.final_distance_cm))]);
    distance.y_bounds = (Some(0.0), None);
    distance.legend = SeriesLabelPosition::UpperRight;
    distance.references.extend(reference("MAE", thesis.and_then(|r| r.mae_cm), 0));
    let (png, svg) = (t.run_dir.join("learning_curve.png"), t.run_dir.join("learning_curve.svg"));
    let title = format!("{} ({})", cfg.name, robot.chain.name);
    plot_panels(&title, "environment steps (millions)", &[ret, success, distance], &png, &svg)?;
    Ok(png)
}

/// The training-metrics topic of `metrics.mcap`.
pub const TOPIC_METRICS: &str = "/train/metrics";

/// The log time (ns) of each of `rows` iterations: the training time up to the end of the
/// iteration, the sum of its and the earlier iterations' `rollout_s` and `update_s` (time spent
/// on evaluations and checkpoints, and between the calls of a resumed run, is not counted). A
/// log without those columns gets one second per iteration; times always increase.
fn training_clock(table: &MetricsTable) -> Vec<u64> {
    let (rollout, update) = (table.column("rollout_s"), table.column("update_s"));
    let mut elapsed = 0.0;
    let mut last = 0;
    table
        .rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let t = match (rollout, update) {
                (Some(r), Some(u)) => {
                    let secs = |c: usize| row.get(c).copied().filter(|v| v.is_finite() && *v >= 0.0).unwrap_or(0.0);
                    elapsed += secs(r) + secs(u);
                    (elapsed * 1e9) as u64
                }
                _ => (i as u64 + 1) * 1_000_000_000,
            };
            last = t.max(last + 1);
            last
        })
        .collect()
}

/// Writes `metrics.mcap` beside `metrics.csv`: one message per iteration on [`TOPIC_METRICS`],
/// every CSV column a number, logged at the training time the iteration ended (seconds since
/// the run began training, rollouts and updates only).
pub fn write_metrics_mcap(run_dir: &Path) -> Result<PathBuf> {
    let table = MetricsTable::read(&run_dir.join("metrics.csv"))?;
    let clock = training_clock(&table);
    let props: Vec<String> = table.header.iter().map(|h| format!(r#""{h}":{{"type":"number"}}"#)).collect();
    let schema = format!(r#"{{"title":"reachrl.TrainMetrics","type":"object","properties":{{{}}}}}"#, props.join(","));
    let mut f = crate::io::mcap_json::McapJson::create(&run_dir.join("metrics.mcap"))?;
    let ch = f.channel(TOPIC_METRICS, "reachrl.TrainMetrics", &schema)?;
    for (values, log_time) in table.rows.iter().zip(clock) {
        let row: serde_json::Map<String, serde_json::Value> = table
            .header
            .iter()
            .zip(values)
            .map(|(h, v)| {
                let number = serde_json::Number::from_f64(*v);
                (h.clone(), number.map_or(serde_json::Value::Null, serde_json::Value::Number))
            })
            .collect();
        f.write(ch, log_time, &row)?;
    }
    f.finish()
}

/// Evaluates the finished run, writes `eval.json` and `metrics.mcap`.
pub fn finish(t: &Trainer) -> Result<FinalEval> {
    let e = t.final_eval()?;
    write_metrics_mcap(&t.run_dir)?;
    crate::io::json::write_json(&t.run_dir.join(EVAL_FILE), &e)?;
    Ok(e)
}
