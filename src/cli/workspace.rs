//! `reachrl workspace`: sample (or read from the cache) each robot's workspace, print its
//! regions, ranges and volume beside thesis Table 6.3, and draw the regions.

use std::path::PathBuf;

use super::common::{check_json, maybe_json, robots, WorkspaceArgs};
use crate::error::Result;
use crate::report::table::Table;
use crate::thesis::workspace_row;
use crate::workspace::cache::CacheStatus;
use crate::workspace::plot::plot_regions;
use crate::workspace::WorkspaceSummary;

/// Arguments of `reachrl workspace`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A robot (shipped name, directory, robot.toml or URDF), or `all` for the shipped four.
    #[arg(long, default_value = "all")]
    robot: String,
    #[command(flatten)]
    ws: WorkspaceArgs,
    /// Directory for the region figures (`<robot>_regions.png` and `.svg`).
    #[arg(long, default_value = "figures")]
    out: PathBuf,
    /// Also write the figures as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

fn range(r: [f32; 2]) -> String {
    format!("[{:.2}, {:.2}]", r[0], r[1])
}

/// Samples, prints and draws.
pub fn run(a: Args) -> Result<()> {
    check_json(a.json.as_deref())?;
    let mut summaries = Vec::new();
    let mut t = Table::new([
        "robot",
        "source",
        "points r1/r2/r3/r4",
        "x (m)",
        "y (m)",
        "z (m)",
        "volume (m³) voxel / half-cyl.",
    ]);
    for robot in robots(&a.robot)? {
        let (ws, status, path) = a.ws.load(&robot, None)?;
        let s = WorkspaceSummary::of(&robot.chain.name, &ws);
        let from = match status {
            CacheStatus::Hit => "cache",
            CacheStatus::Written => "sampled",
        };
        eprintln!("{}: {} of {} samples kept ({from}: {})", s.robot, s.kept, s.rejected.drawn, path.display());
        let pr = s.points_per_region;
        t.row([
            s.robot.clone(),
            "reachrl".to_owned(),
            format!("{}/{}/{}/{}", pr[0], pr[1], pr[2], pr[3]),
            range(s.x_range),
            range(s.y_range),
            range(s.z_range),
            format!("{:.2} / {:.2}", s.volume_voxels_m3, s.volume_half_cylinder_m3),
        ]);
        if let Some(th) = workspace_row(&s.robot) {
            t.row([
                String::new(),
                "thesis Table 6.3".to_owned(),
                String::new(),
                range(th.x),
                range(th.y),
                range(th.z),
                format!("{:.2}", th.volume),
            ]);
        }
        let png = a.out.join(format!("{}_regions.png", s.robot));
        let svg = a.out.join(format!("{}_regions.svg", s.robot));
        plot_regions(&s.robot, &ws, &png, &svg)?;
        eprintln!("drew {} and {}", png.display(), svg.display());
        summaries.push(s);
    }
    print!("{}", t.markdown());
    let rej: Vec<String> = summaries
        .iter()
        .map(|s| {
            format!(
                "{}: height {} / base sphere {} / behind {}",
                s.robot, s.rejected.height, s.rejected.base_sphere, s.rejected.behind
            )
        })
        .collect();
    println!("rejected samples: {}", rej.join("; "));
    maybe_json(a.json.as_deref(), &summaries)
}
