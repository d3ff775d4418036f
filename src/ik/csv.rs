//! The CSV formats of batched IK: targets in (`x,y,z` or `x,y,z,qw,qx,qy,qz`), one solution
//! row per target out.

use std::path::Path;

use super::{IkSolution, IkTarget};
use crate::error::{Error, Result};
use crate::robot::Chain;

/// The columns of a position-IK targets file.
const POSITION_COLUMNS: [&str; 3] = ["x", "y", "z"];

/// The columns of a pose-IK targets file.
const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// The targets of a CSV file with header `x,y,z` (position IK) or `x,y,z,qw,qx,qy,qz` (pose
/// IK), metres; a quaternion must have unit length (to 1e-3) and is normalised.
pub fn read_targets(path: &Path) -> Result<Vec<IkTarget>> {
    let bad = |line: u64, message: String| Error::Config {
        path: path.to_owned(),
        message: format!("line {line}: {message}"),
    };
    let mut reader =
        csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| Error::csv("reading", path, e))?;
    let expected = "expected a header `x,y,z` or `x,y,z,qw,qx,qy,qz`";
    let header = reader.headers().map_err(|e| Error::csv("reading", path, e))?.clone();
    let cols: Vec<&str> = header.iter().collect();
    let pose = if cols.is_empty() {
        return Err(bad(1, format!("empty file; {expected}")));
    } else if cols == POSITION_COLUMNS {
        false
    } else if cols == POSE_COLUMNS {
        true
    } else {
        return Err(bad(1, format!("header `{}`; {expected}", cols.join(","))));
    };
    let mut targets = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| Error::csv("reading", path, e))?;
        let line = record.position().map_or(0, csv::Position::line);
        let v: Vec<f32> = record
            .iter()
            .map(|c| c.parse::<f32>().ok().filter(|v| v.is_finite()))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| {
                let row: Vec<&str> = record.iter().collect();
                bad(line, format!("`{}`: every value must be a finite number", row.join(",")))
            })?;
        if v.len() != cols.len() {
            return Err(bad(line, format!("{} values; the header has {}", v.len(), cols.len())));
        }
        let quat = pose.then(|| glam::Quat::from_xyzw(v[4], v[5], v[6], v[3]).normalize().to_array());
        if pose && (glam::Vec4::new(v[3], v[4], v[5], v[6]).length() - 1.0).abs() > 1e-3 {
            return Err(bad(line, "the quaternion (qw, qx, qy, qz) must have unit length".into()));
        }
        targets.push(IkTarget { pos: [v[0], v[1], v[2]], quat });
    }
    Ok(targets)
}

/// The leading columns of a solutions file; the joint values follow, one column per joint.
const SOLUTION_COLUMNS: [&str; 12] = [
    "row",
    "success",
    "pos_err_m",
    "rot_err_rad",
    "iterations",
    "target_x",
    "target_y",
    "target_z",
    "target_qw",
    "target_qx",
    "target_qy",
    "target_qz",
];

/// One solution's leading cells, in [`SOLUTION_COLUMNS`] order.
fn solution_cells(row: usize, s: &IkSolution, t: &IkTarget) -> [String; SOLUTION_COLUMNS.len()] {
    let f = |v: f32| format!("{v:.6}");
    let [x, y, z] = t.pos;
    let (rot_err, [qw, qx, qy, qz]) = match t.quat {
        Some([qx, qy, qz, qw]) => (f(s.rot_err), [qw, qx, qy, qz].map(f)),
        None => (String::new(), Default::default()),
    };
    [
        row.to_string(),
        u8::from(s.success).to_string(),
        f(s.pos_err),
        rot_err,
        s.iterations.to_string(),
        f(x),
        f(y),
        f(z),
        qw,
        qx,
        qy,
        qz,
    ]
}

/// The solutions as CSV, one row per target: row, success, position error (m), orientation
/// error (rad; empty for position targets, whose orientation is free), iterations, the target
/// (position in m, base frame; quaternion w, x, y, z, empty for position targets) and the joint
/// values found, named by the chain's joints.
pub fn solutions_csv(chain: &Chain, targets: &[IkTarget], solutions: &[IkSolution]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let joints = chain.joints.iter().map(|j| j.name.clone());
    let header: Vec<String> = SOLUTION_COLUMNS.iter().map(|c| c.to_string()).chain(joints).collect();
    let mut rows = vec![header];
    for (i, (s, t)) in solutions.iter().zip(targets).enumerate() {
        rows.push(solution_cells(i, s, t).into_iter().chain(s.q.iter().map(|v| format!("{v:.6}"))).collect());
    }
    for r in rows {
        w.write_record(&r).expect("writing to memory does not fail");
    }
    String::from_utf8(w.into_inner().expect("writing to memory does not fail")).expect("the cells are UTF-8")
}
