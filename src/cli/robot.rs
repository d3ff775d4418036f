//! `reachrl robot`: the chain as the program sees it — what to run first on a new URDF.

use std::path::PathBuf;

use serde::Serialize;

use super::common::maybe_json;
use crate::error::Result;
use crate::report::table::Table;
use crate::robot::{load_robot, JointKind};

/// Arguments of `reachrl robot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A shipped robot (panda, jaco7, jaco6, ur5), a robot directory, a robot.toml or a URDF.
    #[arg(long)]
    robot: String,
    /// Also write the chain as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(Serialize)]
struct ChainJson<'a> {
    robot: &'a str,
    urdf: String,
    base_link: &'a str,
    ee_link: &'a str,
    dof: usize,
    joints: &'a [crate::robot::Joint],
    links: Vec<&'a str>,
    held_joints: &'a [(String, f64)],
    collision_meshes: Vec<(String, String)>,
    workspace_z: Option<[f64; 2]>,
}

/// Prints the chain.
pub fn run(a: Args) -> Result<()> {
    let r = load_robot(&a.robot)?;
    let c = &r.chain;
    println!("robot {}  ({})", c.name, r.urdf_path.display());
    println!("chain {} -> {}: {} movable joints", c.base_link, c.ee_link, c.dof());
    let mut t = Table::new(["#", "joint", "type", "lower", "upper", "velocity limit", "units"]);
    for (i, j) in c.joints.iter().enumerate() {
        let lim = |v: f32| if j.is_limited() { format!("{v:.4}") } else { "none".to_owned() };
        let units = match j.kind {
            JointKind::Prismatic => "m, m/s",
            _ => "rad, rad/s",
        };
        t.row([
            (i + 1).to_string(),
            j.name.clone(),
            format!("{:?}", j.kind).to_lowercase(),
            lim(j.lower),
            lim(j.upper),
            format!("{:.4}", j.velocity),
            units.to_owned(),
        ]);
    }
    print!("{}", t.markdown());
    println!(
        "links on or fixed to the chain: {}",
        c.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", ")
    );
    if r.held_joints.is_empty() {
        println!("joints off the chain: none");
    } else {
        let held: Vec<String> = r.held_joints.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        println!("joints off the chain, held at: {}", held.join(", "));
    }
    println!("collision elements: {} ({} meshes)", r.collision.len(), r.collision_meshes().count());
    match r.config.workspace_z {
        Some([lo, hi]) => println!("workspace z range: [{lo}, {hi}] m"),
        None => println!(
            "workspace z range: none (no height filter beyond the sampled workspace; set workspace_z in robot.toml)"
        ),
    }
    maybe_json(
        a.json.as_deref(),
        &ChainJson {
            robot: &c.name,
            urdf: r.urdf_path.display().to_string(),
            base_link: &c.base_link,
            ee_link: &c.ee_link,
            dof: c.dof(),
            joints: &c.joints,
            links: c.links.iter().map(|l| l.name.as_str()).collect(),
            held_joints: &r.held_joints,
            collision_meshes: r.collision_meshes().map(|(l, p)| (l.to_owned(), p.display().to_string())).collect(),
            workspace_z: r.config.workspace_z,
        },
    )
}
