//! A policy knows what it was trained on: opened under a config.toml whose robot or environment
//! settings changed since training, it is refused with what changed (not evaluated quietly on
//! another arm or episode length). A run's robot path is stored absolute, so `eval` and
//! `--resume` work from any directory.

use std::path::Path;

use reachrl::run::TrainedPolicy;

use super::common::{cache, planar_variant, reachrl, trained, within, Tiny, LIMIT};

fn edit(run: &Path, from: &str, to: &str) {
    let path = run.join("config.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(from), "{text}");
    std::fs::write(&path, text.replace(from, to)).unwrap();
}

#[test]
fn a_policy_opened_under_changed_settings_is_refused_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let run = trained(Tiny::new(), dir.path(), 1);
    TrainedPolicy::load(&run).expect("the unchanged run opens");
    edit(&run, "episode_len = 30", "episode_len = 40");
    let e = TrainedPolicy::load(&run).err().expect("refused").to_string();
    assert!(e.contains("trainer.json") && e.contains("env.episode_len: 30 → 40"), "{e}");
    edit(&run, "episode_len = 40", "episode_len = 30");
    // Another arm with the same joints: the planar arm with a longer first link.
    let other = planar_variant(dir.path(), "", None, "");
    let urdf = other.join("planar2.urdf");
    std::fs::write(&urdf, std::fs::read_to_string(&urdf).unwrap().replace(r#"xyz="0.4 0 0""#, r#"xyz="0.5 0 0""#))
        .unwrap();
    let text = std::fs::read_to_string(run.join("config.toml")).unwrap();
    let robot_line = text.lines().find(|l| l.starts_with("robot = ")).unwrap().to_owned();
    edit(&run, &robot_line, &format!("robot = {:?}", other.display().to_string()));
    let e = TrainedPolicy::load(&run).err().expect("refused").to_string();
    assert!(e.contains("chain (joints, limits or origins) changed"), "{e}");
    // Resuming is refused the same way.
    let e = reachrl::train::Trainer::resume(&run, Some(&cache(dir.path()))).err().expect("refused").to_string();
    assert!(e.contains("chain (joints, limits or origins) changed"), "{e}");
}

#[test]
fn a_run_started_with_a_relative_robot_path_evaluates_from_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    let robot = planar_variant(dir.path(), "", None, "");
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let rel = format!("{:?}", Path::new("..").join(robot.file_name().unwrap()).display().to_string());
    let cfg = Tiny::new().set("robot", &rel).write(&work);
    let mut train = reachrl(&cache(dir.path()));
    train.current_dir(&work).args(["train", "--config", cfg.to_str().unwrap(), "--quiet"]);
    let ran = within(train, LIMIT);
    assert!(ran.success(), "{}", ran.stderr);
    let run = work.join("runs/tiny");
    let stored = std::fs::read_to_string(run.join("config.toml")).unwrap();
    assert!(stored.contains(&format!("robot = {:?}", robot.canonicalize().unwrap().display().to_string())), "{stored}");
    let mut eval = reachrl(&cache(dir.path()));
    eval.current_dir(dir.path()).args(["eval", "--checkpoint", run.to_str().unwrap(), "--episodes", "8"]);
    let ran = within(eval, LIMIT);
    assert!(ran.success(), "{}", ran.stderr);
}
