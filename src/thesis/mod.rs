//! Reference numbers from the thesis (Tables 6.3 and 7.1–7.4), printed beside this program's
//! figures. They live as data files with named columns beside this module (`results.csv`,
//! `workspaces.csv`), compiled in and read once. Robot keys are the shipped robot names.

use std::sync::OnceLock;

use serde::{Deserialize, Deserializer};

use crate::agent::Agent;

/// Tables 7.1–7.4, one row per table, robot, agent and switching.
const RESULTS_CSV: &str = include_str!("results.csv");

/// Table 6.3, one row per robot.
const WORKSPACES_CSV: &str = include_str!("workspaces.csv");

/// Table 6.3: main-workspace ranges (m) and volume (m³).
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct WorkspaceRow {
    /// X range.
    pub x: [f32; 2],
    /// Y range.
    pub y: [f32; 2],
    /// Z range.
    pub z: [f32; 2],
    /// Volume.
    pub volume: f32,
}

/// A row of thesis Tables 7.1 (reach) and 7.2 (pose), collisions ignored, or 7.3 and 7.4,
/// collisions on.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct ThesisRow {
    /// Mean absolute error (cm); reach only.
    pub mae_cm: Option<f32>,
    /// SR@1cm; reach only.
    pub sr1: Option<f32>,
    /// SR@5cm; reach only.
    pub sr5: Option<f32>,
    /// Mean joint velocity norm at the end (rad/s).
    pub mjv: f32,
    /// SR 10 cm / 30°; pose only.
    pub sr_10cm30: Option<f32>,
    /// SR 5 cm / 10°; pose only.
    pub sr_5cm10: Option<f32>,
    /// Self-collision rate; collisions-on tables only.
    pub collision_rate: Option<f32>,
}

/// One line of `results.csv`: which row of which table, then its numbers.
#[derive(Debug, Deserialize)]
struct ResultLine {
    table: String,
    robot: String,
    agent: Agent,
    #[serde(deserialize_with = "yes_no")]
    switching: bool,
    mae_cm: Option<f32>,
    sr1: Option<f32>,
    sr5: Option<f32>,
    sr_10cm30: Option<f32>,
    sr_5cm10: Option<f32>,
    mjv: f32,
    collision_rate: Option<f32>,
}

impl ResultLine {
    fn row(&self) -> ThesisRow {
        ThesisRow {
            mae_cm: self.mae_cm,
            sr1: self.sr1,
            sr5: self.sr5,
            mjv: self.mjv,
            sr_10cm30: self.sr_10cm30,
            sr_5cm10: self.sr_5cm10,
            collision_rate: self.collision_rate,
        }
    }
}

/// One line of `workspaces.csv`.
#[derive(Debug, Deserialize)]
struct WorkspaceLine {
    robot: String,
    x_min: f32,
    x_max: f32,
    y_min: f32,
    y_max: f32,
    z_min: f32,
    z_max: f32,
    volume_m3: f32,
}

/// `yes` / `no` as a bool.
fn yes_no<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    match String::deserialize(d)?.as_str() {
        "yes" => Ok(true),
        "no" => Ok(false),
        other => Err(serde::de::Error::custom(format!("switching `{other}`; expected yes or no"))),
    }
}

/// Every line of a compiled-in data file (`#` lines are comments). The files are part of the
/// program, so a line that does not parse is a defect of the build, caught by this module's tests.
fn read_lines<T: serde::de::DeserializeOwned>(name: &str, text: &str) -> Vec<T> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes())
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("the compiled-in thesis data file {name} does not parse: {e}"))
}

fn results() -> &'static [ResultLine] {
    static LINES: OnceLock<Vec<ResultLine>> = OnceLock::new();
    LINES.get_or_init(|| read_lines("results.csv", RESULTS_CSV))
}

fn workspaces() -> &'static [WorkspaceLine] {
    static LINES: OnceLock<Vec<WorkspaceLine>> = OnceLock::new();
    LINES.get_or_init(|| read_lines("workspaces.csv", WORKSPACES_CSV))
}

/// Table 6.3 row for a shipped robot.
pub fn workspace_row(robot: &str) -> Option<WorkspaceRow> {
    let w = workspaces().iter().find(|w| w.robot == robot)?;
    Some(WorkspaceRow { x: [w.x_min, w.x_max], y: [w.y_min, w.y_max], z: [w.z_min, w.z_max], volume: w.volume_m3 })
}

/// The id of the thesis table for a task, collisions off or on.
fn table_id(pose: bool, collisions: bool) -> &'static str {
    match (pose, collisions) {
        (false, false) => "7.1",
        (true, false) => "7.2",
        (false, true) => "7.3",
        (true, true) => "7.4",
    }
}

/// The thesis's row for `robot`, task and agent (1–5; Agent 5, Pseudo, has no switching
/// variant) from Tables 7.3/7.4 when `collisions`, else from Tables 7.1/7.2. `None` where the
/// thesis has no such row (agents 1 and 2 with collisions, agents 6–8).
pub fn thesis_row_for(robot: &str, pose: bool, collisions: bool, agent: Agent, switching: bool) -> Option<ThesisRow> {
    let table = table_id(pose, collisions);
    let switching = switching && agent != Agent::Pinv;
    results()
        .iter()
        .find(|l| l.table == table && l.robot == robot && l.agent == agent && l.switching == switching)
        .map(ResultLine::row)
}

/// The thesis's collisions-on row (Tables 7.3, 7.4) for `robot`, task, agent (3, 4 or 5) and
/// switching.
pub fn thesis_row_collisions(robot: &str, pose: bool, agent: Agent, switching: bool) -> Option<ThesisRow> {
    thesis_row_for(robot, pose, true, agent, switching)
}

/// The thesis's row for `robot`, `pose` task, `agent` (1–5) and switching.
pub fn thesis_row(robot: &str, pose: bool, agent: Agent, switching: bool) -> Option<ThesisRow> {
    thesis_row_for(robot, pose, false, agent, switching)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROBOTS: [&str; 4] = ["panda", "jaco7", "jaco6", "ur5"];

    #[test]
    fn every_table_has_every_robots_rows_and_only_its_own_columns() {
        for pose in [false, true] {
            for collisions in [false, true] {
                let agents: &[(u8, bool)] = if collisions {
                    &[(5, false), (3, false), (3, true), (4, false), (4, true)]
                } else {
                    &[(5, false), (1, false), (2, false), (3, false), (3, true), (4, false), (4, true)]
                };
                for robot in ROBOTS {
                    for &(agent, sw) in agents {
                        let r = thesis_row_for(robot, pose, collisions, Agent::try_from(agent).unwrap(), sw)
                            .unwrap_or_else(|| panic!("{robot} pose={pose} coll={collisions} agent {agent} sw={sw}"));
                        assert_eq!(r.sr1.is_some(), !pose);
                        assert_eq!(r.sr5.is_some(), !pose);
                        assert_eq!(r.mae_cm.is_some(), !pose && !collisions);
                        assert_eq!(r.sr_10cm30.is_some(), pose);
                        assert_eq!(r.sr_5cm10.is_some(), pose);
                        assert_eq!(r.collision_rate.is_some(), collisions);
                    }
                }
            }
        }
        assert_eq!(results().len(), 4 * (7 + 7 + 5 + 5), "one line per table, robot and agent");
    }

    #[test]
    fn rows_read_as_the_thesis_prints_them() {
        let pseudo = thesis_row("panda", false, Agent::Pinv, false).unwrap();
        assert_eq!((pseudo.mae_cm, pseudo.sr1, pseudo.sr5, pseudo.mjv), (Some(3.2), Some(0.845), Some(0.906), 0.006));
        // The Pseudo row reads the same with switching asked for.
        assert_eq!(thesis_row("panda", false, Agent::Pinv, true).unwrap().sr1, Some(0.845));
        let ur5_pose = thesis_row("ur5", true, Agent::HybridCurriculum, true).unwrap();
        assert_eq!((ur5_pose.sr_10cm30, ur5_pose.sr_5cm10, ur5_pose.mjv), (Some(0.544), Some(0.46), 0.187));
        let jaco7_coll = thesis_row_collisions("jaco7", false, Agent::Hybrid, true).unwrap();
        assert_eq!((jaco7_coll.sr1, jaco7_coll.collision_rate), (Some(0.74), Some(0.25)));
        let jaco6_pose_coll = thesis_row_collisions("jaco6", true, Agent::Pinv, false).unwrap();
        assert_eq!((jaco6_pose_coll.sr_5cm10, jaco6_pose_coll.mjv), (Some(0.369), 0.61));
        assert!(thesis_row_collisions("panda", false, Agent::PureRl, false).is_none(), "no agent 1 with collisions");
        assert!(thesis_row("planar2", false, Agent::Pinv, false).is_none());
    }

    #[test]
    fn table_6_3_has_the_four_robots() {
        let ur5 = workspace_row("ur5").unwrap();
        assert_eq!((ur5.x, ur5.y, ur5.z, ur5.volume), ([0.0, 0.93], [-0.93, 0.93], [-0.1, 0.9], 1.29));
        assert_eq!(workspace_row("jaco6").unwrap().z, [-0.5, 0.5]);
        assert!(ROBOTS.iter().all(|r| workspace_row(r).is_some()));
        assert!(workspace_row("planar2").is_none());
    }
}
