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

/// Table 7.3 (reach, collisions on): (SR1, SR5, MJV, collision rate) for Pseudo, 3, 3/Sw, 4, 4/Sw.
const REACH_COLLISIONS: [(&str, [[f32; 4]; 5]); 4] = [
    (
        "panda",
        [
            [0.771, 0.824, 0.004, 0.105],
            [0.66, 0.898, 0.072, 0.07],
            [0.87, 0.899, 0.004, 0.07],
            [0.701, 0.9, 0.069, 0.07],
            [0.87, 0.9, 0.005, 0.07],
        ],
    ),
    (
        "jaco7",
        [
            [0.674, 0.691, 0.0006, 0.309],
            [0.46, 0.621, 0.04, 0.393],
            [0.74, 0.75, 0.0001, 0.25],
            [0.464, 0.75, 0.041, 0.25],
            [0.74, 0.75, 0.0001, 0.25],
        ],
    ),
    (
        "jaco6",
        [
            [0.818, 0.859, 0.005, 0.02],
            [0.807, 0.908, 0.047, 0.018],
            [0.848, 0.91, 0.007, 0.016],
            [0.78, 0.91, 0.042, 0.013],
            [0.853, 0.91, 0.005, 0.012],
        ],
    ),
    (
        "ur5",
        [
            [0.646, 0.693, 0.003, 0.077],
            [0.356, 0.768, 0.047, 0.039],
            [0.68, 0.77, 0.011, 0.039],
            [0.377, 0.77, 0.056, 0.04],
            [0.68, 0.77, 0.013, 0.039],
        ],
    ),
];

/// Table 7.4 (pose, collisions on): (10cm30, 5cm10, MJV, collision rate), agents as Table 7.3.
const POSE_COLLISIONS: [(&str, [[f32; 4]; 5]); 4] = [
    (
        "panda",
        [
            [0.391, 0.326, 0.189, 0.216],
            [0.46, 0.333, 0.213, 0.14],
            [0.459, 0.353, 0.2, 0.14],
            [0.446, 0.321, 0.18, 0.156],
            [0.439, 0.344, 0.18, 0.16],
        ],
    ),
    (
        "jaco7",
        [
            [0.523, 0.515, 0.009, 0.454],
            [0.352, 0.348, 0.012, 0.642],
            [0.538, 0.529, 0.004, 0.452],
            [0.54, 0.535, 0.024, 0.439],
            [0.54, 0.535, 0.009, 0.442],
        ],
    ),
    (
        "jaco6",
        [
            [0.399, 0.369, 0.61, 0.015],
            [0.44, 0.382, 0.545, 0.015],
            [0.44, 0.392, 0.56, 0.014],
            [0.391, 0.346, 0.58, 0.013],
            [0.39, 0.352, 0.592, 0.013],
        ],
    ),
    (
        "ur5",
        [
            [0.387, 0.327, 0.142, 0.142],
            [0.399, 0.272, 0.149, 0.093],
            [0.396, 0.298, 0.156, 0.093],
            [0.41, 0.278, 0.136, 0.085],
            [0.41, 0.31, 0.137, 0.085],
        ],
    ),
];

/// The thesis's collisions-on row (Tables 7.3, 7.4) for `robot`, task, agent (3, 4, or 5 for
/// Pseudo) and switching.
pub fn thesis_row_collisions(robot: &str, pose: bool, agent: u8, switching: bool) -> Option<ThesisRow> {
    let col = match (agent, switching) {
        (5, _) => 0,
        (3, false) => 1,
        (3, true) => 2,
        (4, false) => 3,
        (4, true) => 4,
        _ => return None,
    };
    let table = if pose { &POSE_COLLISIONS } else { &REACH_COLLISIONS };
    let r = table.iter().find(|(n, _)| *n == robot)?.1[col];
    Some(if pose {
        ThesisRow {
            sr_10cm30: Some(r[0]),
            sr_5cm10: Some(r[1]),
            mjv: r[2],
            collision_rate: Some(r[3]),
            ..Default::default()
        }
    } else {
        ThesisRow { sr1: Some(r[0]), sr5: Some(r[1]), mjv: r[2], collision_rate: Some(r[3]), ..Default::default() }
    })
}

/// Reach rows: (MAE, SR1, SR5, MJV) for agents Pseudo, 1, 2, 3, 3/Sw, 4, 4/Sw.
const REACH: [(&str, [[f32; 4]; 7]); 4] = [
    (
        "panda",
        [
            [3.2, 0.845, 0.906, 0.006],
            [52.0, 0.0, 0.073, 0.077],
            [3.1, 0.816, 0.965, 0.056],
            [1.4, 0.858, 0.97, 0.091],
            [0.9, 0.938, 0.97, 0.004],
            [1.5, 0.778, 0.97, 0.065],
            [0.8, 0.947, 0.97, 0.001],
        ],
    ),
    (
        "jaco7",
        [
            [0.5, 0.941, 0.973, 0.002],
            [62.7, 0.0, 0.001, 0.043],
            [23.2, 0.067, 0.569, 0.123],
            [0.6, 0.877, 1.0, 0.047],
            [0.06, 0.98, 1.0, 0.0],
            [0.7, 0.867, 1.0, 0.052],
            [0.06, 0.98, 1.0, 0.0],
        ],
    ),
    (
        "jaco6",
        [
            [3.8, 0.823, 0.866, 0.006],
            [50.3, 0.001, 0.031, 0.034],
            [6.8, 0.677, 0.902, 0.118],
            [2.8, 0.748, 0.917, 0.055],
            [2.3, 0.85, 0.921, 0.007],
            [3.3, 0.72, 0.907, 0.044],
            [2.8, 0.85, 0.912, 0.007],
        ],
    ),
    (
        "ur5",
        [
            [5.1, 0.77, 0.824, 0.004],
            [23.3, 0.086, 0.538, 0.11],
            [21.1, 0.081, 0.543, 0.097],
            [5.1, 0.415, 0.848, 0.053],
            [4.1, 0.782, 0.85, 0.012],
            [5.0, 0.449, 0.85, 0.057],
            [4.1, 0.791, 0.85, 0.011],
        ],
    ),
];

/// Pose rows: (SR 10cm30, SR 5cm10, MJV) in the same agent order.
const POSE: [(&str, [[f32; 3]; 7]); 4] = [
    (
        "panda",
        [
            [0.595, 0.502, 0.148],
            [0.0, 0.0, 0.052],
            [0.014, 0.001, 0.065],
            [0.644, 0.54, 0.185],
            [0.635, 0.54, 0.152],
            [0.616, 0.514, 0.153],
            [0.598, 0.508, 0.14],
        ],
    ),
    (
        "jaco7",
        [
            [0.896, 0.865, 0.055],
            [0.0, 0.0, 0.037],
            [0.01, 0.0, 0.121],
            [0.94, 0.93, 0.053],
            [0.94, 0.929, 0.041],
            [0.94, 0.93, 0.052],
            [0.94, 0.925, 0.036],
        ],
    ),
    (
        "jaco6",
        [
            [0.402, 0.371, 0.612],
            [0.0, 0.0, 0.029],
            [0.021, 0.002, 0.070],
            [0.443, 0.374, 0.561],
            [0.439, 0.38, 0.573],
            [0.381, 0.336, 0.6],
            [0.389, 0.343, 0.618],
        ],
    ),
    (
        "ur5",
        [
            [0.535, 0.473, 0.193],
            [0.002, 0.001, 0.099],
            [0.002, 0.0, 0.115],
            [0.55, 0.425, 0.183],
            [0.55, 0.452, 0.170],
            [0.549, 0.434, 0.187],
            [0.544, 0.46, 0.187],
        ],
    ),
];

/// The thesis's row for `robot`, task and agent from Tables 7.3/7.4 when `collisions`, else from
/// Tables 7.1/7.2.
pub fn thesis_row_for(robot: &str, pose: bool, collisions: bool, agent: u8, switching: bool) -> Option<ThesisRow> {
    if collisions {
        thesis_row_collisions(robot, pose, agent, switching)
    } else {
        thesis_row(robot, pose, agent, switching)
    }
}

/// The thesis's row for `robot`, `pose` task, `agent` (1–4, or 5 for Pseudo) and switching.
pub fn thesis_row(robot: &str, pose: bool, agent: u8, switching: bool) -> Option<ThesisRow> {
    let col = match (agent, switching) {
        (5, _) => 0,
        (1, false) => 1,
        (2, false) => 2,
        (3, false) => 3,
        (3, true) => 4,
        (4, false) => 5,
        (4, true) => 6,
        _ => return None,
    };
    if pose {
        let r = POSE.iter().find(|(n, _)| *n == robot)?.1[col];
        Some(ThesisRow { sr_10cm30: Some(r[0]), sr_5cm10: Some(r[1]), mjv: r[2], ..Default::default() })
    } else {
        let r = REACH.iter().find(|(n, _)| *n == robot)?.1[col];
        Some(ThesisRow { mae_cm: Some(r[0]), sr1: Some(r[1]), sr5: Some(r[2]), mjv: r[3], ..Default::default() })
    }
}
