//! The evaluation table: this program's rows beside the thesis's (Tables 7.1–7.4).

use crate::eval::Metrics;
use crate::report::table::Table;
use crate::thesis::ThesisRow;

/// One measured row and the thesis row it compares with.
pub struct EvalRow {
    /// Robot.
    pub robot: String,
    /// Agent label ("pinv", "3", "3/Sw").
    pub agent: String,
    /// Measured figures.
    pub metrics: Metrics,
    /// The thesis's figures for the same robot, task and agent.
    pub thesis: Option<ThesisRow>,
}

impl EvalRow {
    /// One line for a log: agent, then every measured figure by name (pose and collision
    /// figures where there are any).
    pub fn summary(&self) -> String {
        let m = &self.metrics;
        let mut s = format!(
            "agent {}: MAE {:.2} cm  RMSE {:.2} cm  SR@1cm {:.3}  SR@5cm {:.3}  MJV {:.3} rad/s",
            self.agent, m.mae_cm, m.rmse_cm, m.sr_1cm, m.sr_5cm, m.mjv
        );
        for (name, v) in [("SR 10cm30", m.sr_10cm30), ("SR 5cm10", m.sr_5cm10), ("collision rate", m.collision_rate)] {
            if let Some(v) = v {
                s.push_str(&format!("  {name} {v:.3}"));
            }
        }
        s
    }
}

fn f(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".to_owned(), |x| format!("{x:.digits$}"))
}

fn g(v: Option<f32>, digits: usize) -> String {
    f(v.map(f64::from), digits)
}

/// The markdown table of `rows` for the reach (`pose` false) or pose task.
pub fn eval_table(rows: &[EvalRow], pose: bool) -> String {
    let mut t = if pose {
        Table::new([
            "robot",
            "agent",
            "source",
            "SR 10cm30",
            "SR 5cm10",
            "MAE (cm)",
            "SR@1cm",
            "SR@5cm",
            "MJV (rad/s)",
            "collision rate",
        ])
    } else {
        Table::new([
            "robot",
            "agent",
            "source",
            "MAE (cm)",
            "RMSE (cm)",
            "SR@1cm",
            "SR@5cm",
            "MJV (rad/s)",
            "collision rate",
        ])
    };
    for r in rows {
        let m = &r.metrics;
        let mut cells = vec![r.robot.clone(), r.agent.clone(), "reachrl".into()];
        if pose {
            cells.extend([
                f(m.sr_10cm30, 3),
                f(m.sr_5cm10, 3),
                f(Some(m.mae_cm), 2),
                f(Some(m.sr_1cm), 3),
                f(Some(m.sr_5cm), 3),
            ]);
        } else {
            cells.extend([f(Some(m.mae_cm), 2), f(Some(m.rmse_cm), 2), f(Some(m.sr_1cm), 3), f(Some(m.sr_5cm), 3)]);
        }
        cells.extend([f(Some(m.mjv), 3), f(m.collision_rate, 3)]);
        t.row(cells);
        if let Some(th) = &r.thesis {
            let mut cells = vec![String::new(), String::new(), "thesis".into()];
            if pose {
                cells.extend([g(th.sr_10cm30, 3), g(th.sr_5cm10, 3), "–".into(), "–".into(), "–".into()]);
            } else {
                cells.extend([g(th.mae_cm, 2), "–".into(), g(th.sr1, 3), g(th.sr5, 3)]);
            }
            cells.extend([format!("{:.3}", th.mjv), g(th.collision_rate, 3)]);
            t.row(cells);
        }
    }
    t.markdown()
}
