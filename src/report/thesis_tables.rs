//! The thesis's result tables (7.1 reach and 7.2 pose with collisions ignored, 7.3 and 7.4 with
//! collisions on) rebuilt from a sweep's run directories: for each robot, the Pseudo row
//! (Agent 5, evaluated here) and each trained agent with and without switching, every cell
//! beside the thesis's value. A run without `eval.json` shows as missing, never as a number.

use std::fmt::Write as _;

use serde::Serialize;

use crate::agent::Agent;
use crate::config::profile::Profile;
use crate::eval::Metrics;
use crate::thesis::ThesisRow;

/// The four tables: (id, task is pose, collisions on).
pub const TABLES: [(&str, bool, bool); 4] =
    [("7.1", false, false), ("7.2", true, false), ("7.3", false, true), ("7.4", true, true)];

/// Agent rows of a table: agent and switching.
pub fn agent_rows(collisions: bool) -> Vec<(Agent, bool)> {
    let mut rows = vec![(Agent::Pinv, false)];
    if !collisions {
        rows.extend([(Agent::PureRl, false), (Agent::PureRlCurriculum, false)]);
    }
    for a in [Agent::Hybrid, Agent::HybridCurriculum] {
        rows.extend([(a, false), (a, true)]);
    }
    rows
}

/// The agents beyond the thesis that a table may hold, each evaluated without learning.
pub const BEYOND: [Agent; 3] = [Agent::Nullspace, Agent::Damper, Agent::Planner];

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
    /// Mean final joint speed over the episodes without a collision (rad/s); no thesis value.
    MjvFree,
}

impl Column {
    /// The columns of a table; `mjv_free` adds [`Column::MjvFree`] to the collision tables.
    pub fn of(pose: bool, collisions: bool, mjv_free: bool) -> Vec<Column> {
        let mut c = match (pose, collisions) {
            (false, false) => vec![Column::Mae, Column::Sr1, Column::Sr5],
            (false, true) => vec![Column::Sr1, Column::Sr5],
            (true, _) => vec![Column::Sr10cm30, Column::Sr5cm10],
        };
        c.push(Column::Mjv);
        if collisions {
            c.push(Column::Collision);
            if mjv_free {
                c.push(Column::MjvFree);
            }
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
            Column::MjvFree => "MJV no coll. (rad/s)",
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
            Column::MjvFree => m.mjv_free,
        }
    }

    /// The thesis's value, as printed in the thesis.
    pub fn thesis(self, t: &ThesisRow) -> Option<f32> {
        match self {
            Column::Mae => t.mae_cm,
            Column::Sr1 => t.sr1,
            Column::Sr5 => t.sr5,
            Column::Sr10cm30 => t.sr_10cm30,
            Column::Sr5cm10 => t.sr_5cm10,
            Column::Mjv => Some(t.mjv),
            Column::Collision => t.collision_rate,
            Column::MjvFree => None,
        }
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
    /// Environment steps the run trained and the steps its sweep config asks for; None for the
    /// Pseudo row and for missing runs.
    pub steps: Option<TrainedSteps>,
    /// Under a profile other than `default`: the default profile's metrics of the same robot
    /// and agent, where there are some.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub default: Option<Metrics>,
    /// The metrics of the run's further seeds (`report --seeds-dir`); with some, a cell shows
    /// mean ± half the range over all the seeds.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub seeds: Vec<Metrics>,
}

/// How long a run trained against how long its config says it should.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct TrainedSteps {
    /// Environment steps trained (`eval.json`).
    pub trained: u64,
    /// `total_steps` of the run's config in the sweep.
    pub config: u64,
}

impl TrainedSteps {
    /// Whether the run stopped short of its config's length (e.g. a `--steps` trial).
    pub fn short(&self) -> bool {
        self.trained < self.config
    }
}

/// Put after the agent of a row whose run trained fewer steps than its config asks for.
pub const SHORT_MARK: &str = "†";

/// Steps as `18.0 M`, or in full below 100,000 (`1,600`).
fn steps_text(steps: u64) -> String {
    match steps {
        0..100_000 => crate::figure::number::thousands(steps),
        _ => format!("{:.1} M", steps as f64 / 1e6),
    }
}

impl Row {
    /// This program's value in column `col`: the run's, or with further seeds their mean and
    /// half their range; None without a run or where the column does not apply.
    pub fn value(&self, col: Column) -> Option<(f64, Option<f64>)> {
        let m = self.metrics.as_ref()?;
        let values: Vec<f64> = std::iter::once(m).chain(&self.seeds).filter_map(|m| col.ours(m)).collect();
        if values.len() < 2 {
            return col.ours(m).map(|v| (v, None));
        }
        let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        Some((values.iter().sum::<f64>() / values.len() as f64, Some(0.5 * (hi - lo))))
    }

    /// The agent label, marked with [`SHORT_MARK`] when the run is short.
    pub fn agent_label(&self) -> String {
        match self.steps {
            Some(s) if s.short() => format!("{} {SHORT_MARK}", self.agent),
            _ => self.agent.clone(),
        }
    }
}

/// The agent label of the best learned agent's rows (`report --best-dir`).
pub const BEST: &str = "best";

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
    /// The profile the rows ran under.
    pub profile: Profile,
}

fn cell(v: Option<f64>, col: Column) -> String {
    let digits = if col == Column::Mae { 2 } else { 3 };
    v.map_or("–".to_owned(), |x| format!("{x:.digits$}"))
}

/// A row's own value in column `col`: the run's, or with further seeds their mean ± half the
/// range (`missing` without a run).
fn ours_cell(r: &Row, col: Column) -> String {
    if r.metrics.is_none() {
        return "missing".to_owned();
    }
    match r.value(col) {
        Some((mean, Some(half))) => {
            format!("{}±{}", cell(Some(mean), col), cell(Some(half), col).trim_start_matches('0'))
        }
        v => cell(v.map(|(mean, _)| mean), col),
    }
}

impl ResultTable {
    /// The table's caption.
    pub fn caption(&self) -> String {
        format!(
            "Table {}: {} targets, self-collisions {} — {}",
            self.id,
            if self.pose { "full-pose" } else { "position" },
            if self.collisions { "on" } else { "ignored" },
            if self.compared() { "default / thesis-code / thesis" } else { "reachrl / thesis" }
        )
    }

    /// Whether the cells compare the default profile with this one.
    fn compared(&self) -> bool {
        self.profile != Profile::Default
    }

    /// The metric columns.
    pub fn columns(&self) -> Vec<Column> {
        Column::of(self.pose, self.collisions, self.compared())
    }

    /// Markdown: each cell `reachrl / thesis` (under a profile `default / profile / thesis`),
    /// `missing` where the run is missing.
    pub fn markdown(&self) -> String {
        let cols = self.columns();
        let mut t = crate::report::table::Table::new(
            ["robot", "agent"].into_iter().map(String::from).chain(cols.iter().map(|c| c.title().to_owned())),
        );
        let mut last = String::new();
        for r in &self.rows {
            let robot = if r.robot == last { String::new() } else { r.robot.clone() };
            last = r.robot.clone();
            let cells = cols.iter().map(|&c| {
                let ours = ours_cell(r, c);
                let thesis = cell(r.thesis.as_ref().and_then(|t| c.thesis(t)).map(f64::from), c);
                match self.compared() {
                    true => format!("{} / {ours} / {thesis}", cell(r.default.as_ref().and_then(|m| c.ours(m)), c)),
                    false => format!("{ours} / {thesis}"),
                }
            });
            t.row([robot, r.agent_label()].into_iter().chain(cells));
        }
        let mut s = format!("{}\n\n{}", self.caption(), t.markdown());
        // A legend line for each agent beyond the thesis, the first after a blank line.
        let beyond = BEYOND.into_iter().filter(|a| self.rows.iter().any(|r| r.agent == a.label()));
        for (i, a) in beyond.enumerate() {
            let (gap, note) = if i == 0 { ("\n", ", beyond the thesis (no thesis value)") } else { ("", "") };
            let _ = writeln!(s, "{gap}{}: Agent {}, {}{note}", a.label(), a.number(), a.description());
        }
        if self.compared() && self.collisions {
            let _ = writeln!(
                s,
                "\nMJV no coll.: MJV over the episodes that did not collide (the MJV column reads a collided episode as the profile does)"
            );
        }
        if self.rows.iter().any(|r| r.agent == BEST) {
            let _ = writeln!(
                s,
                "{BEST}: the best learned agent shipped for the robot and task (`--best-dir`), with switching"
            );
        }
        let seeded: Vec<String> = self
            .rows
            .iter()
            .filter(|r| !r.seeds.is_empty() && r.metrics.is_some())
            .map(|r| format!("{} {} ({})", r.robot, r.agent, r.seeds.len() + 1))
            .collect();
        if !seeded.is_empty() {
            let _ = writeln!(
                s,
                "\n±: mean ± half the range over the run's seeds (the run and `--seeds-dir`'s <run>-s<k>): {}",
                seeded.join(", ")
            );
        }
        let missing: Vec<String> =
            self.rows.iter().filter(|r| r.metrics.is_none()).map(|r| format!("{} {}", r.robot, r.agent)).collect();
        if !missing.is_empty() {
            let _ = writeln!(s, "\nmissing ({}): {}", missing.len(), missing.join(", "));
        }
        let short: Vec<String> = self
            .rows
            .iter()
            .filter_map(|r| {
                let st = r.steps.filter(TrainedSteps::short)?;
                Some(format!("{} {} ({} of {} steps)", r.robot, r.agent, steps_text(st.trained), steps_text(st.config)))
            })
            .collect();
        if !short.is_empty() {
            let _ = writeln!(
                s,
                "\n{SHORT_MARK} trained fewer steps than the sweep config asks for ({}): {}",
                short.len(),
                short.join(", ")
            );
        }
        s
    }

    /// CSV, one line per cell: table, robot, agent, metric, reachrl (`missing` where the run is
    /// missing, empty where the metric does not apply), thesis (as the thesis prints it),
    /// trained and configured environment steps (empty for the Pseudo row and missing runs),
    /// `short` (`yes` where the run trained fewer steps than its config asks for), source, and
    /// under a profile the default profile's value.
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in &self.rows {
            let (trained_steps, config_steps, short) = match r.steps {
                Some(st) => (Some(st.trained), Some(st.config), if st.short() { "yes" } else { "no" }),
                None => (None, None, ""),
            };
            for c in self.columns() {
                let reachrl = match &r.metrics {
                    Some(m) => c.ours(m).map(|v| v.to_string()).unwrap_or_default(),
                    None => "missing".to_owned(),
                };
                let cell = CsvCell {
                    table: &self.id,
                    robot: &r.robot,
                    agent: &r.agent,
                    metric: c.title(),
                    reachrl,
                    // f32's shortest round-trip form: the thesis's 3.2, not its f64 widening.
                    thesis: r.thesis.as_ref().and_then(|t| c.thesis(t)).map(|v| v.to_string()),
                    trained_steps,
                    config_steps,
                    short,
                    source: &r.source,
                    default: r.default.as_ref().and_then(|m| c.ours(m)).map(|v| v.to_string()),
                };
                w.serialize(cell).expect("writing to memory does not fail");
            }
        }
        String::from_utf8(w.into_inner().expect("writing to memory does not fail")).expect("the cells are UTF-8")
    }
}

/// One line of [`ResultTable::csv`]; the header is these field names.
#[derive(serde::Serialize)]
struct CsvCell<'a> {
    table: &'a str,
    robot: &'a str,
    agent: &'a str,
    metric: &'a str,
    reachrl: String,
    thesis: Option<String>,
    trained_steps: Option<u64>,
    config_steps: Option<u64>,
    short: &'static str,
    source: &'a str,
    /// Under a profile: the default profile's value.
    default: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thesis::thesis_row;

    fn table() -> ResultTable {
        let m = Metrics::from_finals(&[0.004, 0.03], &[0.0, 0.0], &[0.0, 0.0], &[false, false], false, false);
        let row = |agent: &str, steps| Row {
            robot: "panda".into(),
            agent: agent.into(),
            metrics: Some(m),
            source: "test".into(),
            thesis: thesis_row("panda", false, Agent::Pinv, false),
            steps,
            default: None,
            seeds: Vec::new(),
        };
        ResultTable {
            id: "7.1".into(),
            pose: false,
            collisions: false,
            rows: vec![
                row("Pseudo", None),
                row("3", Some(TrainedSteps { trained: 200_000, config: 18_000_000 })),
                row("4", Some(TrainedSteps { trained: 18_000_000, config: 18_000_000 })),
            ],
            profile: Profile::Default,
        }
    }

    /// Under a profile each cell is default / profile / thesis, `–` where the default has none.
    #[test]
    fn profile_cells_hold_the_default_the_profile_and_the_thesis() {
        let mut t = table();
        t.profile = Profile::ThesisCode;
        let other = Metrics::from_finals(&[0.02, 0.03], &[0.0, 0.0], &[0.0, 0.0], &[false, false], false, false);
        t.rows[0].default = Some(other);
        let md = t.markdown();
        assert!(md.contains("default / thesis-code / thesis"), "{md}");
        let pseudo = md.lines().find(|l| l.contains("Pseudo")).unwrap();
        assert!(pseudo.contains("2.50 / 1.70 / 3.20"), "MAE: {pseudo}");
        let three = md.lines().find(|l| l.split('|').nth(2).map(str::trim) == Some("3 †")).unwrap();
        assert!(three.contains("– / 1.70 / "), "no default run: {three}");
        let csv = t.csv();
        let line = csv.lines().find(|l| l.starts_with("7.1,panda,Pseudo,MAE (cm),")).unwrap();
        let default: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
        assert!((default - 2.5).abs() < 1e-6, "{line}");
    }

    #[test]
    fn csv_has_the_thesis_values_as_printed_and_the_lengths() {
        let csv = table().csv();
        let pseudo_mae = csv.lines().find(|l| l.starts_with("7.1,panda,Pseudo,MAE (cm),")).unwrap();
        assert_eq!(pseudo_mae.split(',').nth(5), Some("3.2"), "{pseudo_mae}");
        let short = csv.lines().find(|l| l.starts_with("7.1,panda,3,SR@1cm,")).unwrap();
        assert!(short.ends_with(",200000,18000000,yes,test,"), "no default value: {short}");
        let full = csv.lines().find(|l| l.starts_with("7.1,panda,4,SR@1cm,")).unwrap();
        assert!(full.ends_with(",18000000,18000000,no,test,"), "{full}");
    }

    /// A run with further seeds shows their mean ± half the range, and the footnote says so.
    #[test]
    fn seeded_cells_show_the_mean_and_half_the_range() {
        let mut t = table();
        // The run ends at 0.4 and 3 cm (MAE 1.70), its seed at 0.4 and 5 cm (2.70).
        let seed = Metrics::from_finals(&[0.004, 0.05], &[0.0, 0.0], &[0.0, 0.0], &[false, false], false, false);
        t.rows[2].seeds = vec![seed];
        let md = t.markdown();
        let four = md.lines().find(|l| l.split('|').nth(2).map(str::trim) == Some("4")).unwrap();
        assert!(four.contains("2.20±.50 / "), "MAE mean of 1.70 and 2.70: {four}");
        assert!(four.contains("0.500±.000 / "), "SR@1cm 0.5 both: {four}");
        assert!(md.contains("±: mean ± half the range over the run's seeds") && md.contains("panda 4 (2)"), "{md}");
        let three = md.lines().find(|l| l.split('|').nth(2).map(str::trim) == Some("3 †")).unwrap();
        assert!(!three.contains('±'), "{three}");
    }

    #[test]
    fn markdown_marks_short_runs() {
        let md = table().markdown();
        let agents: Vec<&str> = md.lines().filter_map(|l| l.split('|').nth(2)).map(str::trim).collect();
        assert!(agents.contains(&"3 †") && agents.contains(&"4") && !agents.contains(&"4 †"), "{md}");
        assert!(
            md.contains("† trained fewer steps than the sweep config asks for (1): panda 3 (0.2 M of 18.0 M steps)"),
            "{md}"
        );
    }
}
