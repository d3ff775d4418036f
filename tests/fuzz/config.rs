//! Training configs: mutated shipped configs through parsing and validation, and the derived
//! sizes every accepted config yields (iterations, memory estimate, the stored TOML).

use std::path::{Path, PathBuf};

use reachrl::config::TrainConfig;

use super::{fuzz, Target};

#[test]
fn training_config_never_panics() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && !p.ends_with("sweep.toml"))
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    seeds.sort();
    fuzz(Target {
        name: "train_config",
        seeds,
        run: Box::new(|input| {
            let Ok(text) = std::str::from_utf8(input) else { return };
            if let Ok(cfg) = TrainConfig::parse(text, Path::new("fuzz.toml")) {
                let _ = (cfg.total_iterations(), cfg.memory_bytes(25, 7), cfg.env_params());
                TrainConfig::parse(&cfg.to_toml(), Path::new("stored.toml")).expect("a stored config parses again");
            }
        }),
    });
}
