//! Defect 4: checkpoints are pruned by iteration number, not by name as text (at iteration
//! 1,000,000 `it-1000000` sorts before `it-999999`), and an unreadable `latest` falls back to the
//! newest intact checkpoint with a warning.

use std::path::Path;

use reachrl::train::Trainer;

use super::common::{cache, trained, Tiny};

/// Renames the run's only checkpoint to iteration `at` (its counters too) and copies it to
/// `at - 1`, as if the run had got that far.
fn fast_forward(run: &Path, at: u64) {
    let root = run.join("checkpoints");
    let only = std::fs::read_to_string(root.join("latest")).unwrap();
    for (k, name) in [(at - 1, format!("it-{:06}", at - 1)), (at, format!("it-{at:06}"))] {
        let dir = root.join(&name);
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["model.safetensors", "env.safetensors"] {
            std::fs::copy(root.join(only.trim()).join(f), dir.join(f)).unwrap();
        }
        let json = std::fs::read_to_string(root.join(only.trim()).join("trainer.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
        v["state"]["iteration"] = k.into();
        std::fs::write(dir.join("trainer.json"), v.to_string()).unwrap();
    }
    std::fs::remove_dir_all(root.join(only.trim())).unwrap();
    std::fs::write(root.join("latest"), format!("it-{at:06}\n")).unwrap();
}

#[test]
fn the_checkpoint_of_iteration_one_million_survives_pruning() {
    let dir = tempfile::tempdir().unwrap();
    let cache = cache(dir.path());
    let run = trained(Tiny::new().set("total_steps", "800000000"), dir.path(), 1);
    fast_forward(&run, 999_999);
    let mut t = Trainer::resume(&run, Some(&cache)).unwrap();
    t.run(Some(1), false).unwrap();
    drop(t);
    let latest = std::fs::read_to_string(run.join("checkpoints/latest")).unwrap();
    assert_eq!(latest.trim(), "it-1000000");
    assert!(run.join("checkpoints/it-1000000/trainer.json").is_file(), "the newest checkpoint was pruned");
    assert!(!run.join("checkpoints/it-999998").exists(), "the oldest goes");
    let t = Trainer::resume(&run, Some(&cache)).unwrap();
    assert_eq!(t.policy.trained.iteration, 1_000_000);
}

#[test]
fn an_unreadable_latest_falls_back_to_the_newest_intact_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let cache = cache(dir.path());
    let run = trained(Tiny::new(), dir.path(), 2);
    for damage in ["it-000007\n", "\u{0}garbage"] {
        std::fs::write(run.join("checkpoints/latest"), damage).unwrap();
        let t = Trainer::resume(&run, Some(&cache)).unwrap_or_else(|e| panic!("latest = {damage:?}: {e}"));
        assert_eq!(t.policy.trained.iteration, 2);
    }
    std::fs::remove_dir_all(run.join("checkpoints/it-000002")).unwrap();
    std::fs::write(run.join("checkpoints/latest"), "it-000002\n").unwrap();
    let t = Trainer::resume(&run, Some(&cache)).unwrap();
    assert_eq!(t.policy.trained.iteration, 1, "the newest that is left");
}
