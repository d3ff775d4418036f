//! A small learning run that must pass a threshold: pure RL (agent 1) on the two-link planar
//! arm, `configs/planar2_reach_agent1.toml`.

use std::path::Path;

use reachrl::config::TrainConfig;
use reachrl::train::Trainer;

#[test]
fn pure_rl_learns_to_reach_with_the_planar_arm() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cfg = TrainConfig::load(&root.join("configs/planar2_reach_agent1.toml")).unwrap();
    let runs = tempfile::tempdir().unwrap();
    let cache = runs.path().join("cache");
    let mut t = Trainer::create(cfg, runs.path(), Some(&cache)).unwrap();
    let before = t.final_eval().unwrap().policy;
    let out = t.run(None, false).unwrap();
    assert!(out.finished);
    let after = t.final_eval().unwrap().policy;
    println!("before: {before:?}\nafter:  {after:?}");
    // Measured: MAE 52.7 → 6.9 cm, SR@5cm 0.01 → 0.52 (seed 0). The thresholds leave margin.
    assert!(after.mae_cm < 0.25 * before.mae_cm, "MAE {} cm → {} cm", before.mae_cm, after.mae_cm);
    assert!(after.sr_5cm >= 0.35, "SR@5cm {}", after.sr_5cm);
}
