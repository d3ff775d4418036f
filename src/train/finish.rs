//! What a run does once its steps are done, and what marks it done: the learning-curve figure
//! from `metrics.csv` and the final evaluation, written as `eval.json` (its presence is what
//! marks a run finished for `reachrl sweep`).

use std::path::{Path, PathBuf};

use super::runner::{FinalEval, Trainer};
use crate::error::{Error, Result};
use crate::report::curve::{plot_panels, Panel};

/// The final evaluation's file in a run directory.
pub const EVAL_FILE: &str = "eval.json";

/// Whether the run in `run_dir` has finished (its final evaluation is written).
pub fn is_finished(run_dir: &Path) -> bool {
    run_dir.join(EVAL_FILE).is_file()
}

/// One parsed row of `metrics.csv`: env steps, episode return, SR@5cm, final distance (cm).
pub type CurvePoint = [f64; 4];

/// Reads the curve columns of a run's `metrics.csv` (NaN where a value is missing).
pub fn curve_points(path: &Path) -> Result<Vec<CurvePoint>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::reading(path, e))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let cols = [col("env_steps"), col("episode_return"), col("success_5cm"), col("final_distance_cm")];
    Ok(lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
            let get = |c: Option<usize>| c.and_then(|i| v.get(i).copied()).unwrap_or(f64::NAN);
            [get(cols[0]), get(cols[1]), get(cols[2]), get(cols[3])]
        })
        .collect())
}

/// Draws `learning_curve.{png,svg}` in the run directory; returns the PNG's path.
pub fn draw_learning_curve(t: &Trainer) -> Result<PathBuf> {
    let pts = curve_points(t.metrics_path())?;
    let series =
        |k: usize| vec![(format!("agent {}", u8::from(t.cfg.agent)), pts.iter().map(|p| (p[0] / 1e6, p[k])).collect())];
    let panels = [
        Panel { title: "episode return".into(), ylabel: "return".into(), series: series(1) },
        Panel { title: "episodes ending within 5 cm".into(), ylabel: "share".into(), series: series(2) },
        Panel { title: "final distance".into(), ylabel: "cm".into(), series: series(3) },
    ];
    let (png, svg) = (t.run_dir.join("learning_curve.png"), t.run_dir.join("learning_curve.svg"));
    let title = format!("{} ({})", t.cfg.name, t.robot.chain.name);
    plot_panels(&title, "environment steps (millions)", &panels, &png, &svg)?;
    Ok(png)
}

/// The training-metrics topic of `metrics.mcap`.
pub const TOPIC_METRICS: &str = "/train/metrics";

/// The log time (ns) of each of `rows` iterations: the training time up to the end of the
/// iteration, the sum of its and the earlier iterations' `rollout_s` and `update_s` (time spent
/// on evaluations and checkpoints, and between the calls of a resumed run, is not counted). A
/// log without those columns gets one second per iteration; times always increase.
fn training_clock(header: &[&str], rows: &[Vec<f64>]) -> Vec<u64> {
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (rollout, update) = (col("rollout_s"), col("update_s"));
    let mut elapsed = 0.0;
    let mut last = 0;
    rows.iter()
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
    let csv = run_dir.join("metrics.csv");
    let text = std::fs::read_to_string(&csv).map_err(|e| Error::reading(&csv, e))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let lines: Vec<&str> = lines.collect();
    let values: Vec<Vec<f64>> =
        lines.iter().map(|l| l.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect()).collect();
    let clock = training_clock(&header, &values);
    let props: Vec<String> = header.iter().map(|h| format!(r#""{h}":{{"type":"number"}}"#)).collect();
    let schema = format!(r#"{{"title":"reachrl.TrainMetrics","type":"object","properties":{{{}}}}}"#, props.join(","));
    let mut f = crate::io::mcap_json::McapJson::create(&run_dir.join("metrics.mcap"))?;
    let ch = f.channel(TOPIC_METRICS, "reachrl.TrainMetrics", &schema)?;
    for (line, log_time) in lines.iter().zip(clock) {
        let row: serde_json::Map<String, serde_json::Value> = header
            .iter()
            .zip(line.split(','))
            .map(|(h, v)| {
                (
                    h.to_string(),
                    v.parse::<f64>()
                        .ok()
                        .and_then(serde_json::Number::from_f64)
                        .map_or(serde_json::Value::Null, serde_json::Value::Number),
                )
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
