//! The checkpoint reader: a small checkpoint of the planar arm (observation statistics
//! included), one of its four files mutated at a time. An input is one byte naming the file
//! (`latest`, `trainer.json`, `model.safetensors`, `env.safetensors`), then that file's bytes.

use std::path::{Path, PathBuf};

use reachrl::config::TrainConfig;
use reachrl::run::checkpoint::{load, load_params, Expected};
use reachrl::train::Trainer;

use super::{fuzz, Target};

const FILES: [&str; 4] =
    ["latest", "it-000001/trainer.json", "it-000001/model.safetensors", "it-000001/env.safetensors"];

const CONFIG: &str = r#"
name = "fuzz"
robot = "planar2"
task = "reach"
agent = 3
total_steps = 400
threads = 1
[ppo]
n_envs = 8
n_steps = 50
batch_size = 100
epochs = 1
hidden = [16, 16]
normalize_observations = true
[workspace]
samples = 2000
[checkpoint]
keep = 1
[eval]
episodes = 8
"#;

#[test]
fn checkpoint_reader_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let text = CONFIG.replace("\"planar2\"", &format!("\"{}/robots/planar2\"", env!("CARGO_MANIFEST_DIR")));
    let cfg = TrainConfig::parse(&text, Path::new("fuzz.toml")).unwrap();
    let mut t = Trainer::create(cfg, dir.path(), Some(&dir.path().join("cache"))).unwrap();
    t.run(None, false).unwrap();
    let expected = Expected::of(&t.policy);
    assert_eq!((expected.n_envs, expected.dof, expected.normalized), (8, 2, true), "the fuzzed run's sizes");
    drop(t);
    let root: PathBuf = dir.path().join("fuzz/checkpoints");
    let original: Vec<Vec<u8>> = FILES.iter().map(|f| std::fs::read(root.join(f)).unwrap()).collect();
    let restore = move |root: &Path| {
        for (f, bytes) in FILES.iter().zip(&original) {
            std::fs::write(root.join(f), bytes).unwrap();
        }
    };
    restore(&root);
    let seeds = FILES
        .iter()
        .enumerate()
        .map(|(k, f)| [&[k as u8][..], &std::fs::read(root.join(f)).unwrap()].concat())
        .collect();
    let run_dir = dir.path().join("fuzz");
    fuzz(Target {
        name: "checkpoint",
        seeds,
        run: Box::new(move |input| {
            let Some((&which, bytes)) = input.split_first() else { return };
            restore(&root);
            std::fs::write(root.join(FILES[which as usize % FILES.len()]), bytes).unwrap();
            let _ = load(&run_dir, &expected);
            let _ = load_params(&run_dir, None, &expected);
        }),
    });
}
