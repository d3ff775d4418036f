//! Reference numbers from the thesis (Tables 6.3 and 7.1–7.4), printed beside this program's
//! figures. Robot keys are the shipped robot names.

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

/// Table 6.3 row for a shipped robot.
pub fn workspace_row(robot: &str) -> Option<WorkspaceRow> {
    let row = |r: f32, z: [f32; 2], volume| WorkspaceRow { x: [0.0, r], y: [-r, r], z, volume };
    Some(match robot {
        "panda" => row(0.93, [-0.1, 0.9], 1.29),
        "jaco7" => row(1.0, [-0.1, 0.9], 1.5),
        "jaco6" => row(0.9, [-0.5, 0.5], 1.1),
        "ur5" => row(0.93, [-0.1, 0.9], 1.29),
        _ => return None,
    })
}

/// The thesis's Pseudo (raw pseudo-inverse) row for a robot and task, collisions ignored.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct PseudoRow {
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
}

/// Table 7.1 (reach) and 7.2 (pose) Pseudo rows.
pub fn pseudo_row(robot: &str, pose: bool) -> Option<PseudoRow> {
    let reach =
        |mae, sr1, sr5, mjv| PseudoRow { mae_cm: Some(mae), sr1: Some(sr1), sr5: Some(sr5), mjv, ..Default::default() };
    let pose_row = |a, b, mjv| PseudoRow { sr_10cm30: Some(a), sr_5cm10: Some(b), mjv, ..Default::default() };
    Some(match (robot, pose) {
        ("panda", false) => reach(3.2, 0.845, 0.906, 0.006),
        ("jaco7", false) => reach(0.5, 0.941, 0.973, 0.002),
        ("jaco6", false) => reach(3.8, 0.823, 0.866, 0.006),
        ("ur5", false) => reach(5.1, 0.77, 0.824, 0.004),
        ("panda", true) => pose_row(0.595, 0.502, 0.148),
        ("jaco7", true) => pose_row(0.896, 0.865, 0.055),
        ("jaco6", true) => pose_row(0.402, 0.371, 0.612),
        ("ur5", true) => pose_row(0.535, 0.473, 0.193),
        _ => return None,
    })
}
