//! `reachrl eval`: an agent on the fixed test episodes, beside the thesis's rows.

use std::path::PathBuf;
use std::sync::Arc;

use serde::Serialize;

use super::common::{maybe_json, robots, WorkspaceArgs};
use crate::backend::CpuBackend;
use crate::env::{Control, EnvParams, Task};
use crate::error::{Error, Result};
use crate::eval::episodes::N_TEST_EPISODES;
use crate::eval::{evaluate, test_episodes, Metrics};
use crate::report::table::Table;
use crate::thesis::pseudo_row;

/// Agents `eval` can run without a checkpoint.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Agent {
    /// Agent 5: the raw damped-least-squares pseudo-inverse.
    Pinv,
}

/// Arguments of `reachrl eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A robot (shipped name, directory, robot.toml or URDF), or `all` for the shipped four.
    #[arg(long)]
    robot: String,
    /// Reach (position) or pose (position + orientation) targets.
    #[arg(long, value_enum, default_value = "reach")]
    task: Task,
    /// The agent to evaluate.
    #[arg(long, value_enum, default_value = "pinv")]
    agent: Agent,
    /// Evaluate the first N of the 1000 test episodes.
    #[arg(long, default_value_t = N_TEST_EPISODES)]
    episodes: usize,
    /// DLS damping k.
    #[arg(long, default_value_t = 0.05)]
    damping: f32,
    /// Task-space gain K (1/s).
    #[arg(long, default_value_t = 1.0)]
    gain: f32,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    threads: usize,
    #[command(flatten)]
    ws: WorkspaceArgs,
    /// Also write the figures as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(Serialize)]
struct EvalJson {
    robot: String,
    task: Task,
    agent: &'static str,
    params: EnvParams,
    metrics: Metrics,
    thesis_pseudo: Option<crate::thesis::PseudoRow>,
}

fn check(a: &Args) -> Result<()> {
    let bad = |what: &str, value: String, valid: &str| {
        Err(Error::InvalidValue { what: what.into(), value, valid: valid.into() })
    };
    if a.episodes == 0 || a.episodes > N_TEST_EPISODES {
        return bad("--episodes", a.episodes.to_string(), "1 to 1000");
    }
    if !(a.damping.is_finite() && a.damping > 0.0) {
        return bad("--damping", a.damping.to_string(), "a finite number > 0");
    }
    if !(a.gain.is_finite() && a.gain > 0.0) {
        return bad("--gain", a.gain.to_string(), "a finite number > 0");
    }
    if a.threads == 0 {
        return bad("--threads", "0".into(), "1 or more");
    }
    Ok(())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".to_owned(), |x| format!("{x:.digits$}"))
}

/// Runs the evaluation and prints the table.
pub fn run(a: Args) -> Result<()> {
    check(&a)?;
    let pose = a.task == Task::Pose;
    let mut t = if pose {
        Table::new([
            "robot",
            "agent",
            "SR 10cm30",
            "SR 5cm10",
            "MAE (cm)",
            "RMSE (cm)",
            "SR@1cm",
            "SR@5cm",
            "MJV (rad/s)",
        ])
    } else {
        Table::new(["robot", "agent", "MAE (cm)", "RMSE (cm)", "SR@1cm", "SR@5cm", "MJV (rad/s)"])
    };
    let mut out = Vec::new();
    for robot in robots(&a.robot)? {
        let (ws, _, _) = a.ws.load(&robot)?;
        let ws = Arc::new(ws);
        let mut params = EnvParams::new(a.task, Control::Pinv);
        params.damping = a.damping;
        params.gain = a.gain;
        let (starts, targets) = test_episodes(&ws, a.episodes);
        let mut env = CpuBackend::new(robot.chain.clone(), params, ws, a.episodes, 0, a.threads);
        let f = evaluate(&mut env, &starts, &targets, params.episode_len, |_, _| {});
        let m = Metrics::from_finals(&f.distance, &f.speed, &f.angle, &f.collided, pose, params.collisions);
        let name = robot.chain.name.clone();
        let base = [
            format!("{:.2}", m.mae_cm),
            format!("{:.2}", m.rmse_cm),
            format!("{:.3}", m.sr_1cm),
            format!("{:.3}", m.sr_5cm),
            format!("{:.3}", m.mjv),
        ];
        let th = pseudo_row(&name, pose);
        if pose {
            let mut row = vec![name.clone(), "pinv (reachrl)".into(), opt(m.sr_10cm30, 3), opt(m.sr_5cm10, 3)];
            row.extend(base);
            t.row(row);
            if let Some(th) = th {
                t.row([
                    String::new(),
                    "Pseudo (thesis)".into(),
                    format!("{:.3}", th.sr_10cm30.unwrap_or(f32::NAN)),
                    format!("{:.3}", th.sr_5cm10.unwrap_or(f32::NAN)),
                    "–".into(),
                    "–".into(),
                    "–".into(),
                    "–".into(),
                    format!("{:.3}", th.mjv),
                ]);
            }
        } else {
            let mut row = vec![name.clone(), "pinv (reachrl)".into()];
            row.extend(base);
            t.row(row);
            if let Some(th) = th {
                let f = |v: Option<f32>, d: usize| v.map_or("–".into(), |x| format!("{x:.d$}"));
                t.row([
                    String::new(),
                    "Pseudo (thesis)".into(),
                    f(th.mae_cm, 2),
                    "–".into(),
                    f(th.sr1, 3),
                    f(th.sr5, 3),
                    format!("{:.3}", th.mjv),
                ]);
            }
        }
        out.push(EvalJson { robot: name, task: a.task, agent: "pinv", params, metrics: m, thesis_pseudo: th });
    }
    println!("{} test episodes, task {:?}, damping {}, gain {} 1/s", a.episodes, a.task, a.damping, a.gain);
    print!("{}", t.markdown());
    maybe_json(a.json.as_deref(), &out)
}
