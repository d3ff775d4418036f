//! `reachrl ik`: batched inverse kinematics from a CSV of targets (or random reachable ones).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::common::{check_json, maybe_json, WorkspaceArgs};
use crate::backend::{make_backend, BackendKind};
use crate::error::{Error, Result};
use crate::ik::{best_of, ik_params, solutions_csv, solve, IkOptions, IkTarget};
use crate::rng::{index, pcg4d, Stream};
use crate::robot::load_robot;

/// Arguments of `reachrl ik`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A shipped robot, a robot directory, a robot.toml or a URDF.
    #[arg(long)]
    robot: String,
    /// Targets: CSV with header `x,y,z` (position IK) or `x,y,z,qw,qx,qy,qz` (pose IK), metres.
    #[arg(long, required_unless_present = "random", conflicts_with = "random")]
    targets: Option<PathBuf>,
    /// Instead of a file: this many random reachable targets from the robot's workspace.
    #[arg(long)]
    random: Option<usize>,
    /// With --random: constrain the orientation too.
    #[arg(long)]
    pose: bool,
    /// Position tolerance (m).
    #[arg(long, default_value_t = 1e-3)]
    tol_pos: f32,
    /// Orientation tolerance (rad).
    #[arg(long, default_value_t = 0.05)]
    tol_rot: f32,
    /// Iterations at most.
    #[arg(long, default_value_t = 300)]
    max_iters: u32,
    /// Start configurations per target: the middle of the joint ranges, then random workspace
    /// configurations; the first that converges is kept.
    #[arg(long, default_value_t = 4)]
    restarts: usize,
    /// DLS damping.
    #[arg(long, default_value_t = 0.05)]
    damping: f32,
    /// Where the solver runs.
    #[arg(long, value_enum, default_value = "cpu")]
    backend: BackendKind,
    /// Worker threads (CPU backend).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    #[command(flatten)]
    ws: WorkspaceArgs,
    /// Output CSV: one row per target with success, errors, iterations, the target (position,
    /// quaternion w,x,y,z) and the joint values found.
    #[arg(long, default_value = "ik_solutions.csv")]
    out: PathBuf,
    /// Also write the summary as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(Serialize)]
struct Summary {
    robot: String,
    device: String,
    targets: usize,
    solved: usize,
    success_rate: f64,
    seconds: f64,
    problems_per_s: f64,
    options: IkOptions,
}

fn parse_targets(path: &Path) -> Result<Vec<IkTarget>> {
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

/// Refuses `targets` × `restarts` problems of a `dof`-joint chain that would not fit in memory:
/// per problem a start, a target, an environment and a solution row.
fn check_problems(targets: usize, restarts: usize, dof: usize) -> Result<()> {
    let problems = targets as f64 * restarts as f64;
    let bytes = problems * (4.0 * (24.0 * dof as f64 + 64.0));
    crate::memory::check(
        || format!("{targets} IK targets × {restarts} starts"),
        bytes,
        "lower --random or --restarts, or split the targets file",
    )
}

/// Solves and writes the solutions.
pub fn run(a: Args) -> Result<()> {
    check_json(a.json.as_deref())?;
    if a.restarts == 0 {
        return Err(Error::InvalidValue { what: "--restarts".into(), value: "0".into(), valid: "1 or more".into() });
    }
    let robot = load_robot(&a.robot)?;
    let chain = &robot.chain;
    let (ws, _, _) = a.ws.load(&robot, None)?;
    let ws = Arc::new(ws);
    if let Some(n) = a.random {
        if u32::try_from(n).is_err() {
            return Err(Error::InvalidValue {
                what: "--random".into(),
                value: n.to_string(),
                valid: format!("1 to {}", u32::MAX),
            });
        }
        check_problems(n, a.restarts, chain.dof())?;
    }
    let targets = match (&a.targets, a.random) {
        (Some(p), _) => parse_targets(p)?,
        (None, Some(n)) if n > 0 => (0..n as u32)
            .map(|i| {
                let j = index(pcg4d(7, i, 0, Stream::TestEpisodes as u32)[0], ws.len() as u32) as usize;
                IkTarget { pos: ws.pos[j], quat: a.pose.then_some(ws.quat[j]) }
            })
            .collect(),
        _ => {
            return Err(Error::InvalidValue {
                what: "--random".into(),
                value: "0".into(),
                valid: "1 or more targets".into(),
            })
        }
    };
    if targets.is_empty() {
        return Err(Error::InvalidValue {
            what: "--targets".into(),
            value: "no rows".into(),
            valid: "at least one target row".into(),
        });
    }
    let pose = targets.iter().any(|t| t.quat.is_some());
    let opts = IkOptions {
        tol_pos: a.tol_pos,
        tol_rot: a.tol_rot,
        max_iters: a.max_iters,
        damping: a.damping,
        ..Default::default()
    };
    check_problems(targets.len(), a.restarts, chain.dof())?;
    let dof = chain.dof();
    let mut starts = Vec::with_capacity(targets.len() * a.restarts * dof);
    let mut expanded = Vec::with_capacity(targets.len() * a.restarts);
    for (i, t) in targets.iter().enumerate() {
        for r in 0..a.restarts {
            if r == 0 {
                starts.extend((0..dof).map(|k| {
                    let (lo, hi) = chain.sample_range(k);
                    0.5 * (lo + hi)
                }));
            } else {
                let j = index(pcg4d(11, i as u32, r as u32, Stream::TestEpisodes as u32)[0], ws.len() as u32) as usize;
                starts.extend_from_slice(ws.joints(j));
            }
            expanded.push(*t);
        }
    }
    let (mut env, device) =
        make_backend(a.backend, chain, ik_params(pose, &opts), ws, None, expanded.len(), 0, a.threads)?;
    eprintln!("{}: {} targets × {} starts on {device}", chain.name, targets.len(), a.restarts);
    let t0 = Instant::now();
    let sol = best_of(solve(env.as_mut(), chain, &starts, &expanded, &opts), a.restarts);
    let secs = t0.elapsed().as_secs_f64();
    let csv = solutions_csv(chain, &targets, &sol);
    crate::io::write_atomic(&a.out, csv.as_bytes())?;
    let solved = sol.iter().filter(|s| s.success).count();
    let summary = Summary {
        robot: chain.name.clone(),
        device,
        targets: targets.len(),
        solved,
        success_rate: solved as f64 / targets.len() as f64,
        seconds: secs,
        problems_per_s: targets.len() as f64 / secs,
        options: opts,
    };
    println!(
        "{} of {} targets within {} mm{} ({:.1}%) in {:.2} s: {:.0} problems/s; solutions in {}",
        solved,
        targets.len(),
        a.tol_pos * 1000.0,
        if pose { format!(" / {} rad", a.tol_rot) } else { String::new() },
        100.0 * summary.success_rate,
        secs,
        summary.problems_per_s,
        a.out.display()
    );
    println!("(no self-collision model is loaded: final configurations are not collision-checked)");
    maybe_json(a.json.as_deref(), &summary)
}
