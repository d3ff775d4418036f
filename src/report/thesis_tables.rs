//! The thesis's result tables (7.1 reach and 7.2 pose with collisions ignored, 7.3 and 7.4 with
//! collisions on) rebuilt from a sweep's run directories: for each robot, the Pseudo row
//! (Agent 5, evaluated here) and each trained agent with and without switching, every cell
//! beside the thesis's value. A run without `eval.json` shows as missing, never as a number.

use std::fmt::Write as _;

use serde::Serialize;

use crate::eval::Metrics;
use crate::thesis::ThesisRow;

/// The four tables: (id, task is pose, collisions on).
pub const TABLES: [(&str, bool, bool); 4] =
    [("7.1", false, false), ("7.2", true, false), ("7.3", false, true), ("7.4", true, true)];

/// Agent rows of a table: label, agent number (5 = Pseudo), switching.
pub fn agent_rows(collisions: bool) -> Vec<(&'static str, u8, bool)> {
    let mut rows = vec![("Pseudo", 5, false)];
    if !collisions {
        rows.extend([("1", 1, false), ("2", 2, false)]);
    }
    rows.extend([("3", 3, false), ("3/Sw", 3, true), ("4", 4, false), ("4/Sw", 4, true)]);
    rows
}

/// A table's metric columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Column {
    /// Mean final distance (cm).
    Mae,
    /// SR@1cm.
    Sr1,
    /// SR@5cm.
    Sr5,
    /// SR 10 cm / 30°.
    Sr10cm30,
    /// SR 5 cm / 10°.
    Sr5cm10,
    /// Mean final joint speed (rad/s).
    Mjv,
    /// Self-collision rate.
    Collision,
}

impl Column {
    /// The columns of a table.
    pub fn of(pose: bool, collisions: bool) -> Vec<Column> {
        let mut c = match (pose, collisions) {
            (false, false) => vec![Column::Mae, Column::Sr1, Column::Sr5],
            (false, true) => vec![Column::Sr1, Column::Sr5],
            (true, _) => vec![Column::Sr10cm30, Column::Sr5cm10],
        };
        c.push(Column::Mjv);
        if collisions {
            c.push(Column::Collision);
        }
        c
    }

    /// Column title.
    pub fn title(self) -> &'static str {
        match self {
            Column::Mae => "MAE (cm)",
            Column::Sr1 => "SR@1cm",
            Column::Sr5 => "SR@5cm",
            Column::Sr10cm30 => "SR 10cm30",
            Column::Sr5cm10 => "SR 5cm10",
            Column::Mjv => "MJV (rad/s)",
            Column::Collision => "collision rate",
        }
    }

    /// This program's value.
    pub fn ours(self, m: &Metrics) -> Option<f64> {
        match self {
            Column::Mae => Some(m.mae_cm),
            Column::Sr1 => Some(m.sr_1cm),
            Column::Sr5 => Some(m.sr_5cm),
            Column::Sr10cm30 => m.sr_10cm30,
            Column::Sr5cm10 => m.sr_5cm10,
            Column::Mjv => Some(m.mjv),
            Column::Collision => m.collision_rate,
        }
    }

    /// The thesis's value.
    pub fn thesis(self, t: &ThesisRow) -> Option<f64> {
        let v = match self {
            Column::Mae => t.mae_cm,
            Column::Sr1 => t.sr1,
            Column::Sr5 => t.sr5,
            Column::Sr10cm30 => t.sr_10cm30,
            Column::Sr5cm10 => t.sr_5cm10,
            Column::Mjv => Some(t.mjv),
            Column::Collision => t.collision_rate,
        };
        v.map(f64::from)
    }
}

/// One row: a robot and agent, this program's metrics (None: missing) and the thesis's row.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Robot label.
    pub robot: String,
    /// "Pseudo", "1", …, "4/Sw".
    pub agent: String,
    /// The run's (or Agent 5's) metrics; None when the run is missing.
    pub metrics: Option<Metrics>,
    /// Where the metrics came from, or why they are missing.
    pub source: String,
    /// The thesis's row, for its robots.
    pub thesis: Option<ThesisRow>,
}

/// A rebuilt table.
#[derive(Clone, Debug, Serialize)]
pub struct ResultTable {
    /// "7.1" … "7.4".
    pub id: String,
    /// Task is pose.
    pub pose: bool,
    /// Collisions on.
    pub collisions: bool,
    /// The rows, robot by robot.
    pub rows: Vec<Row>,
}

fn cell(v: Option<f64>, col: Column) -> String {
    let digits = if col == Column::Mae { 2 } else { 3 };
    v.map_or("–".to_owned(), |x| format!("{x:.digits$}"))
}

impl ResultTable {
    /// The table's caption.
    pub fn caption(&self) -> String {
        format!(
            "Table {}: {} targets, self-collisions {} — reachrl / thesis",
            self.id,
            if self.pose { "full-pose" } else { "position" },
            if self.collisions { "on" } else { "ignored" }
        )
    }

    /// Markdown: each cell `reachrl / thesis`, `missing` where the run is missing.
    pub fn markdown(&self) -> String {
        let cols = Column::of(self.pose, self.collisions);
        let mut t = crate::report::table::Table::new(
            ["robot", "agent"].into_iter().map(String::from).chain(cols.iter().map(|c| c.title().to_owned())),
        );
        let mut last = String::new();
        for r in &self.rows {
            let robot = if r.robot == last { String::new() } else { r.robot.clone() };
            last = r.robot.clone();
            let cells = cols.iter().map(|&c| {
                let ours = match &r.metrics {
                    Some(m) => cell(c.ours(m), c),
                    None => "missing".to_owned(),
                };
                format!("{ours} / {}", cell(r.thesis.as_ref().and_then(|t| c.thesis(t)), c))
            });
            t.row([robot, r.agent.clone()].into_iter().chain(cells));
        }
        let mut s = format!("{}\n\n{}", self.caption(), t.markdown());
        let missing: Vec<String> =
            self.rows.iter().filter(|r| r.metrics.is_none()).map(|r| format!("{} {}", r.robot, r.agent)).collect();
        if !missing.is_empty() {
            let _ = writeln!(s, "\nmissing ({}): {}", missing.len(), missing.join(", "));
        }
        s
    }

    /// CSV, one line per cell: table, robot, agent, metric, reachrl (`missing` where the run is
    /// missing, empty where the metric does not apply), thesis, source.
    pub fn csv(&self) -> String {
        let mut s = String::from("table,robot,agent,metric,reachrl,thesis,source\n");
        for r in &self.rows {
            for c in Column::of(self.pose, self.collisions) {
                let ours = match &r.metrics {
                    Some(m) => c.ours(m).map(|v| v.to_string()).unwrap_or_default(),
                    None => "missing".to_owned(),
                };
                let th = r.thesis.as_ref().and_then(|t| c.thesis(t)).map(|v| v.to_string()).unwrap_or_default();
                let _ = writeln!(
                    s,
                    "{},{},{},{},{ours},{th},{}",
                    self.id,
                    r.robot,
                    r.agent,
                    c.title(),
                    r.source.replace(',', ";")
                );
            }
        }
        s
    }
}
