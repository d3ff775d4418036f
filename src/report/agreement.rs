//! How near a report's tables come to the thesis: of the cells the thesis prints a success rate
//! for (SR@5cm; SR 5cm10 for pose targets), how many of this program's values lie within
//! [`TOLERANCE`] of it, both read as the tables print them (three decimals, a seeded cell by its
//! mean), and which lie outside. Under a profile the default profile's values, the cells' first
//! figure, are counted beside the profile's own.

use super::thesis_tables::{Column, ResultTable, Row};
use crate::config::profile::Profile;
use crate::eval::Metrics;

/// The largest difference from the thesis's success rate that counts as agreeing with it.
pub const TOLERANCE: f64 = 0.05;

/// A cell whose value lies outside [`TOLERANCE`] of the thesis's.
#[derive(Clone, Debug, PartialEq)]
pub struct Outside {
    /// "7.1" … "7.4".
    pub table: String,
    /// Robot label.
    pub robot: String,
    /// Agent label ("Pseudo", "1", …, "4/Sw").
    pub agent: String,
    /// This program's value, as printed.
    pub ours: f64,
    /// The thesis's value.
    pub thesis: f64,
}

/// The count over one set of values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agreement {
    /// Cells within [`TOLERANCE`] of the thesis.
    pub within: usize,
    /// Cells with a value and a thesis value.
    pub compared: usize,
    /// Cells with a thesis value and no run.
    pub missing: usize,
    /// The compared cells outside [`TOLERANCE`], in table order.
    pub outside: Vec<Outside>,
}

/// The success-rate column the agreement is read from.
pub fn success_column(pose: bool) -> Column {
    if pose {
        Column::Sr5cm10
    } else {
        Column::Sr5
    }
}

/// `v` as a table prints it (three decimals).
fn printed(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// Counts every cell of `tables` with a thesis value; `value` reads a row's value in a column,
/// None where the row has no run.
pub fn count(tables: &[ResultTable], value: impl Fn(&Row, Column) -> Option<f64>) -> Agreement {
    let mut a = Agreement::default();
    for t in tables {
        let col = success_column(t.pose);
        for r in &t.rows {
            let Some(thesis) = r.thesis.as_ref().and_then(|x| col.thesis(x)) else { continue };
            let Some(ours) = value(r, col) else {
                a.missing += 1;
                continue;
            };
            let (ours, thesis) = (printed(ours), printed(f64::from(thesis)));
            a.compared += 1;
            // The small slack keeps a difference of exactly 0.050 as printed inside.
            if (ours - thesis).abs() <= TOLERANCE + 1e-9 {
                a.within += 1;
            } else {
                a.outside.push(Outside {
                    table: t.id.clone(),
                    robot: r.robot.clone(),
                    agent: r.agent.clone(),
                    ours,
                    thesis,
                });
            }
        }
    }
    a
}

fn share(a: &Agreement) -> String {
    let percent = if a.compared == 0 { 0.0 } else { 100.0 * a.within as f64 / a.compared as f64 };
    let missing = if a.missing > 0 { format!(", {} missing", a.missing) } else { String::new() };
    format!("{} of {} cells with a run ({percent:.0} %){missing}", a.within, a.compared)
}

fn outside_list(a: &Agreement) -> String {
    a.outside
        .iter()
        .map(|o| format!("{} {} {} ({:.3}, thesis {:.3})", o.table, o.robot, o.agent, o.ours, o.thesis))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The markdown lines under a report's tables: the share within [`TOLERANCE`] of the thesis
/// (under a profile, with the default profile's where its values were merged), then the cells
/// outside it.
pub fn agreement_lines(tables: &[ResultTable]) -> String {
    let ours = count(tables, |r, c| r.value(c).map(|(mean, _)| mean));
    let profile = tables.first().map_or(Profile::Default, |t| t.profile);
    let mut s = format!(
        "Within {TOLERANCE} of the thesis (SR@5cm; SR 5cm10 for pose targets; both as printed, a seeded cell by its mean): "
    );
    let default_of = |r: &Row, c: Column| r.default.as_ref().and_then(|m: &Metrics| c.ours(m));
    let merged = tables.iter().flat_map(|t| &t.rows).any(|r| r.default.is_some());
    if profile == Profile::Default {
        s += &format!("{}.\n", share(&ours));
    } else if merged {
        s += &format!("{} {}; default {}.\n", profile.name(), share(&ours), share(&count(tables, default_of)));
    } else {
        s += &format!("{} {}.\n", profile.name(), share(&ours));
    }
    if !ours.outside.is_empty() {
        let under = if profile == Profile::Default { String::new() } else { format!(" under {}", profile.name()) };
        s += &format!("\nOutside it{under} ({}): {}.\n", ours.outside.len(), outside_list(&ours));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::thesis_tables::Row;
    use crate::thesis::ThesisRow;

    fn metrics(sr_5cm: f64) -> Metrics {
        Metrics {
            episodes: 1000,
            mae_cm: 1.0,
            rmse_cm: 2.0,
            sr_1cm: 0.5,
            sr_5cm,
            mjv: 0.05,
            sr_10cm30: None,
            sr_5cm10: None,
            collision_rate: None,
            mjv_free: None,
        }
    }

    fn row(agent: &str, ours: Option<f64>, thesis: Option<f32>) -> Row {
        Row {
            robot: "panda".into(),
            agent: agent.into(),
            metrics: ours.map(metrics),
            source: "test".into(),
            thesis: thesis.map(|sr5| ThesisRow {
                mae_cm: Some(1.0),
                sr1: Some(0.5),
                sr5: Some(sr5),
                mjv: 0.05,
                sr_10cm30: None,
                sr_5cm10: None,
                collision_rate: None,
            }),
            steps: None,
            default: None,
            seeds: Vec::new(),
        }
    }

    fn table(rows: Vec<Row>, profile: Profile) -> ResultTable {
        ResultTable { id: "7.1".into(), pose: false, collisions: false, rows, profile }
    }

    /// A difference of 0.050 as printed is inside, 0.051 outside; a cell without a run is
    /// missing, and a row without a thesis value is not counted.
    #[test]
    fn cells_are_compared_as_printed_and_missing_ones_counted_apart() {
        let t = table(
            vec![
                row("Pseudo", Some(0.8504), Some(0.900)),
                row("1", Some(0.8494), Some(0.900)),
                row("2", None, Some(0.965)),
                row("3", Some(0.97), Some(0.970)),
                row("6", Some(0.5), None),
            ],
            Profile::Default,
        );
        let a = count(std::slice::from_ref(&t), |r, c| r.value(c).map(|(m, _)| m));
        assert_eq!((a.within, a.compared, a.missing), (2, 3, 1), "{a:?}");
        assert_eq!(
            a.outside,
            vec![Outside { table: "7.1".into(), robot: "panda".into(), agent: "1".into(), ours: 0.849, thesis: 0.9 }]
        );
        let lines = agreement_lines(&[t]);
        assert!(lines.contains("2 of 3 cells with a run (67 %), 1 missing."), "{lines}");
        assert!(lines.contains("Outside it (1): 7.1 panda 1 (0.849, thesis 0.900)."), "{lines}");
    }

    /// A seeded cell counts by its mean; under a profile the default's values are counted
    /// beside the profile's.
    #[test]
    fn seeds_count_by_their_mean_and_the_default_is_counted_under_a_profile() {
        let mut seeded = row("3", Some(0.90), Some(0.970));
        seeded.seeds = vec![metrics(1.0)];
        seeded.default = Some(metrics(0.80));
        let mut pseudo = row("Pseudo", Some(0.80), Some(0.820));
        pseudo.default = Some(metrics(0.82));
        let t = table(vec![pseudo, seeded], Profile::ThesisCode);
        let lines = agreement_lines(&[t]);
        assert!(
            lines.contains("thesis-code 2 of 2 cells with a run (100 %); default 1 of 2 cells with a run (50 %)."),
            "mean of 0.90 and 1.00 is 0.95, within 0.05 of 0.97: {lines}"
        );
        assert!(!lines.contains("Outside it"), "{lines}");
    }
}
