//! The CSV formats of batched IK: targets in (`x,y,z` or `x,y,z,qw,qx,qy,qz`), one solution
//! row per target out.

use std::path::Path;

use super::{IkSolution, IkTarget};
use crate::error::{Error, Result};
use crate::robot::Chain;

/// The targets of a CSV file with header `x,y,z` (position IK) or `x,y,z,qw,qx,qy,qz` (pose
/// IK), metres; a quaternion must have unit length (to 1e-3) and is normalised.
pub fn read_targets(path: &Path) -> Result<Vec<IkTarget>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::reading(path, e))?;
    let bad = |line: usize, message: String| Error::Config {
        path: path.to_owned(),
        message: format!("line {line}: {message}"),
    };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) =
        lines.next().ok_or_else(|| bad(1, "empty file; expected a header `x,y,z` or `x,y,z,qw,qx,qy,qz`".into()))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let pose = match cols.as_slice() {
        ["x", "y", "z"] => false,
        ["x", "y", "z", "qw", "qx", "qy", "qz"] => true,
        _ => return Err(bad(1, format!("header `{header}`; expected `x,y,z` or `x,y,z,qw,qx,qy,qz`"))),
    };
    lines
        .map(|(i, l)| {
            let v: Vec<f32> = l
                .split(',')
                .map(|c| c.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| bad(i + 1, format!("`{l}`: every value must be a finite number")))?;
            if v.len() != cols.len() {
                return Err(bad(i + 1, format!("{} values; the header has {}", v.len(), cols.len())));
            }
            let quat = pose.then(|| {
                let q = glam::Quat::from_xyzw(v[4], v[5], v[6], v[3]);
                q.normalize().to_array()
            });
            if pose && (glam::Vec4::new(v[3], v[4], v[5], v[6]).length() - 1.0).abs() > 1e-3 {
                return Err(bad(i + 1, "the quaternion (qw, qx, qy, qz) must have unit length".into()));
            }
            Ok(IkTarget { pos: [v[0], v[1], v[2]], quat })
        })
        .collect()
}

/// The solutions as CSV, one row per target: row, success, position error (m), orientation
/// error (rad; empty for position targets, whose orientation is free), iterations, the target
/// (position in m, base frame; quaternion w, x, y, z, empty for position targets) and the joint
/// values found, named by the chain's joints.
pub fn solutions_csv(chain: &Chain, targets: &[IkTarget], solutions: &[IkSolution]) -> String {
    let joints: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    let mut csv = format!(
        "row,success,pos_err_m,rot_err_rad,iterations,target_x,target_y,target_z,target_qw,target_qx,target_qy,target_qz,{}\n",
        joints.join(",")
    );
    for (i, (s, t)) in solutions.iter().zip(targets).enumerate() {
        let q: Vec<String> = s.q.iter().map(|v| format!("{v:.6}")).collect();
        let [x, y, z] = t.pos;
        let (rot_err, quat) = match t.quat {
            Some([qx, qy, qz, qw]) => (format!("{:.6}", s.rot_err), format!("{qw:.6},{qx:.6},{qy:.6},{qz:.6}")),
            None => (String::new(), ",,,".to_owned()),
        };
        csv.push_str(&format!(
            "{i},{},{:.6},{rot_err},{},{x:.6},{y:.6},{z:.6},{quat},{}\n",
            s.success as u8,
            s.pos_err,
            s.iterations,
            q.join(",")
        ));
    }
    csv
}
