//! `reachrl export --checkpoint DIR --onnx FILE`: the trained actor as ONNX, observation
//! normalisation built in.

use std::path::PathBuf;

use crate::error::Result;
use crate::run::TrainedPolicy;

/// Arguments of `reachrl export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory (its newest checkpoint is exported).
    #[arg(long)]
    checkpoint: PathBuf,
    /// The checkpoint of this iteration instead of the newest.
    #[arg(long)]
    iteration: Option<u64>,
    /// The ONNX file to write.
    #[arg(long)]
    onnx: PathBuf,
    /// Ignored: exporting reads the run's weights only, no workspace (accepted so that command
    /// lines naming a cache directory keep working).
    #[arg(long = "cache-dir", value_name = "CACHE_DIR")]
    _cache_dir: Option<PathBuf>,
}

/// Writes the file.
pub fn run(a: Args) -> Result<()> {
    let t = TrainedPolicy::load_at(&a.checkpoint, a.iteration)?;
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
            "contract_json" => {
                println!("  {key}: {} bytes of JSON, every entry above machine-readable (docs/python.md)", value.len())
            }
            _ => println!("  {key}: {value}"),
        }
    }
    Ok(())
}
