//! `reachrl export --checkpoint DIR --onnx FILE`: the trained actor as ONNX, observation
//! normalisation built in.

use std::path::PathBuf;

use crate::error::Result;
use crate::train::Trainer;

/// Arguments of `reachrl export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory (its newest checkpoint is exported).
    #[arg(long)]
    checkpoint: PathBuf,
    /// The ONNX file to write.
    #[arg(long)]
    onnx: PathBuf,
    /// Cache directory for workspaces.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
}

/// Writes the file.
pub fn run(a: Args) -> Result<()> {
    let t = Trainer::open(&a.checkpoint, a.cache_dir.as_ref())?;
    let bytes = t.actor_onnx();
    crate::io::write_atomic(&a.onnx, &bytes)?;
    println!(
        "wrote {} ({} bytes): observation [batch, {}] → action_mean, action [batch, {}]{}",
        a.onnx.display(),
        bytes.len(),
        t.ac.obs_dim,
        t.ac.act_dim,
        if t.cfg.ppo.normalize_observations { " (observation normalisation built in)" } else { "" }
    );
    println!("metadata (ONNX metadata_props):");
    for (key, value) in t.actor_metadata() {
        match key.as_str() {
            // The layout reads best one part a line.
            "observation_layout" => {
                println!("  {key}:");
                for part in value.split("; ") {
                    println!("    {part}");
                }
            }
            _ => println!("  {key}: {value}"),
        }
    }
    Ok(())
}
