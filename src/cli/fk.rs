//! `reachrl fk`: end-effector pose and Jacobian at one configuration.

use std::path::PathBuf;

use serde::Serialize;

use super::common::maybe_json;
use crate::error::Result;
use crate::kinematics::{forward, jacobian, JointFrames};
use crate::math::Quat;
use crate::report::table::Table;
use crate::robot::joint_values::parse_joint_values;
use crate::robot::load_robot;

/// Arguments of `reachrl fk`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A shipped robot, a robot directory, a robot.toml or a URDF.
    #[arg(long)]
    robot: String,
    /// Joint values in chain order, comma-separated (rad or m), e.g. `--q 0,-0.5,0,-2,0,1.6,0.8`.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Also write the figures as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(Serialize)]
struct FkJson {
    robot: String,
    q: Vec<f32>,
    position: [f32; 3],
    quaternion_wxyz: [f32; 4],
    /// Row-major 6×n: linear rows first, world-aligned.
    jacobian: Vec<Vec<f32>>,
}

/// Prints the pose and Jacobian.
pub fn run(a: Args) -> Result<()> {
    let r = load_robot(&a.robot)?;
    let c = &r.chain;
    let q = parse_joint_values(c, "--q", &a.q)?;
    let mut frames = JointFrames::default();
    let ee = forward(c, &q, &mut frames);
    let quat = Quat::from_mat3a(&ee.matrix3).normalize();
    let jac = jacobian(c, &frames, ee.translation);
    let p = ee.translation;
    println!("end-effector {} in {}:", c.ee_link, c.base_link);
    println!("  position (m)         {:>10.6} {:>10.6} {:>10.6}", p.x, p.y, p.z);
    println!("  quaternion (w,x,y,z) {:>10.6} {:>10.6} {:>10.6} {:>10.6}", quat.w, quat.x, quat.y, quat.z);
    println!(
        "Jacobian (6×{}, world-aligned): end-effector velocity per unit joint velocity; rows vx vy vz in m/s, wx wy wz in rad/s, per rad/s of a revolute joint (m/s of a prismatic one)",
        c.dof()
    );
    let rows: Vec<Vec<f32>> = (0..6).map(|r| (0..c.dof()).map(|k| jac.get(r, k)).collect()).collect();
    let mut t = Table::new(std::iter::once(String::new()).chain(c.joints.iter().map(|j| j.name.clone())));
    for (name, row) in ["vx", "vy", "vz", "wx", "wy", "wz"].iter().zip(&rows) {
        t.row(std::iter::once(name.to_string()).chain(row.iter().map(|v| format!("{v:>9.5}"))));
    }
    print!("{}", t.markdown());
    maybe_json(
        a.json.as_deref(),
        &FkJson {
            robot: c.name.clone(),
            q,
            position: p.to_array(),
            quaternion_wxyz: [quat.w, quat.x, quat.y, quat.z],
            jacobian: rows,
        },
    )
}
