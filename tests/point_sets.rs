//! The thesis author's fixed point sets (`data/thesis-code/<robot>/`): each reads in its
//! thesis-code robot variant and is refused, naming the joint and the likely cause, by the
//! default robot whose limits it leaves; the test episodes are the author's draws; Agent 5 runs
//! on them.

use std::path::PathBuf;

use reachrl::robot::load_robot;
use reachrl::workspace::point_set::{read_point_set, read_points};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn each_point_set_reads_in_its_variant_and_is_refused_outside_its_limits() {
    for (robot, rows) in [("panda", 3999), ("jaco7", 3999), ("jaco6", 7999), ("ur5", 36)] {
        let variant = load_robot(root().join("robots/thesis-code").join(robot).to_str().unwrap()).unwrap();
        let (ws, (starts, targets)) =
            read_point_set(&root().join("data/thesis-code").join(robot), &variant.chain).unwrap();
        assert_eq!((ws.region_indices(4).len(), starts.len(), targets.len()), (rows, 1000, 1000), "{robot}");
        // W2 ⊂ W3 ⊂ W4 but W1 ⊄ W2: each region is its own file's points.
        let sizes: Vec<usize> = (1..=4).map(|r| ws.region_indices(r).len()).collect();
        let want = if robot == "ur5" { [rows; 4] } else { [rows / 4, rows / 2, 3 * rows / 4, rows] };
        assert_eq!(sizes, want, "{robot}");
        let w4 = ws.region_indices(4);
        assert!(starts.iter().chain(&targets).all(|i| w4.contains(i)), "{robot}: test episodes come from W4");
        assert!(ws.pos.iter().all(|p| p.iter().all(|v| v.is_finite())));
        let default = load_robot(robot).unwrap();
        let e = read_points(&root().join("data/thesis-code").join(robot).join("W4.csv"), &default.chain)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("outside its limits") && e.contains("joint order and zero positions"), "{robot}: {e}");
    }
}

#[test]
fn the_test_episodes_are_the_authors_draws() {
    // The first draws of numpy's legacy generator under gym 0.21's seeding of 100 and 200
    // (restated in tools/thesis_test_episodes.py), as rows after the skipped first line.
    let read = |robot: &str| {
        std::fs::read_to_string(root().join("data/thesis-code").join(robot).join("test_episodes.csv")).unwrap()
    };
    let panda = read("panda");
    assert!(
        panda.starts_with("start,target\n2080,3952\n3973,3060\n3356,304\n1431,31\n1270,2846\n"),
        "{}",
        &panda[..80]
    );
    assert_eq!(read("jaco7").lines().take(4).collect::<Vec<_>>(), panda.lines().take(4).collect::<Vec<_>>());
    let ur5 = read("ur5");
    assert_eq!(
        ur5.lines().skip(1).filter(|l| l.split(',').next() == l.split(',').nth(1)).count(),
        32,
        "episodes with start = target"
    );
}

#[test]
fn agent_5_runs_on_a_point_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .env("REACHRL_CACHE_DIR", dir.path())
        .args(["eval", "--robot", root().join("robots/thesis-code/ur5").to_str().unwrap(), "--agent", "pinv"])
        .arg("--point-set")
        .arg(root().join("data/thesis-code"))
        .args(["--episodes", "200", "--json"])
        .arg(dir.path().join("e.json"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json = std::fs::read_to_string(dir.path().join("e.json")).unwrap();
    assert!(json.contains("\"episodes\": 200") || json.contains("\"episodes\":200"), "{json}");
}

/// `eval --profile thesis-code` is the runtime choice of all of the above; on the UR5's reach
/// row it lands within ±0.03 of the thesis's Agent 5 (measured .774 / .825 against .770 / .824).
#[test]
fn the_thesis_code_profile_reproduces_the_ur5_agent_5_reach_row() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("e.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .current_dir(root())
        .env("REACHRL_CACHE_DIR", dir.path())
        .args(["eval", "--robot", "ur5", "--task", "reach", "--agent", "pinv", "--profile", "thesis-code", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let m = &v[0]["metrics"];
    assert_eq!(v[0]["params"]["action_bound"], 1.0, "the profile's Agent 5: {v}");
    let (sr1, sr5) = (m["sr_1cm"].as_f64().unwrap(), m["sr_5cm"].as_f64().unwrap());
    assert!((sr1 - 0.770).abs() <= 0.03 && (sr5 - 0.824).abs() <= 0.03, "SR@1cm {sr1}, SR@5cm {sr5}");
}

/// A run can train from a point set: `[workspace] point_set` names the folder (relative to the
/// config), the curriculum resets from region 1's file, the final evaluation runs the folder's
/// test episodes.
#[test]
fn a_run_trains_from_a_point_set() {
    use reachrl::config::TrainConfig;
    use reachrl::train::Trainer;
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("points");
    std::fs::create_dir_all(&set).unwrap();
    // The planar arm: region r holds r × 4 vectors of its own (the first line is skipped).
    for r in 1..=4 {
        let rows: String =
            (0..4 * r).map(|k| format!("{},{}\n", -1.0 + 0.1 * k as f64, 0.2 + 0.05 * r as f64)).collect();
        std::fs::write(set.join(format!("W{r}.csv")), format!("skipped,line\n{rows}")).unwrap();
    }
    std::fs::write(set.join("test_episodes.csv"), "start,target\n0,15\n3,7\n12,1\n").unwrap();
    let text = format!(
        "name = \"ps\"\nrobot = {:?}\ntask = \"reach\"\nagent = 3\ntotal_steps = 800\nthreads = 1\n[ppo]\nn_envs = 8\nn_steps = 50\nbatch_size = 100\nepochs = 1\nhidden = [16, 16]\n[workspace]\npoint_set = \"points\"\n[eval]\nepisodes = 8\n",
        root().join("robots/planar2").display().to_string()
    );
    let cfg_path = dir.path().join("ps.toml");
    std::fs::write(&cfg_path, text).unwrap();
    let cfg = TrainConfig::load(&cfg_path).unwrap();
    assert_eq!(cfg.workspace.point_set.as_deref(), Some(set.to_str().unwrap()), "relative to the config");
    let mut t = Trainer::create(cfg, &dir.path().join("runs"), Some(&dir.path().join("cache"))).unwrap();
    assert!(t.run(None, false).unwrap().finished);
    let e = reachrl::train::finish::finish(&t).unwrap();
    assert_eq!(e.policy.episodes, 3, "the folder's three test episodes");
}

/// `profile = "thesis-code"` in a training config fills in the author's settings for every key
/// the file leaves out (the variant, its point sets, the servo, positions in the observation,
/// γ 0.99), a key the file sets wins, and the run resumes under the same settings.
#[test]
fn a_thesis_code_config_trains_and_resumes_under_the_profile() {
    use reachrl::config::TrainConfig;
    use reachrl::env::Actuator;
    use reachrl::train::Trainer;
    let dir = tempfile::tempdir().unwrap();
    let text = "profile = \"thesis-code\"\nname = \"tc\"\nrobot = \"panda\"\ntask = \"reach\"\nagent = 2\ntotal_steps = 320\nthreads = 1\n[env]\naction_bound = 0.5\n[ppo]\nn_envs = 8\nn_steps = 20\nbatch_size = 80\nepochs = 1\nhidden = [16, 16]\n[eval]\nepisodes = 8\n";
    let cfg_path = dir.path().join("tc.toml");
    std::fs::write(&cfg_path, text).unwrap();
    let cfg = TrainConfig::load(&cfg_path).unwrap();
    assert!(cfg.robot.ends_with("robots/thesis-code/panda"), "{}", cfg.robot);
    assert!(cfg.workspace.point_set().unwrap().ends_with("data/thesis-code/panda"));
    assert_eq!(
        (cfg.env.action_bound, cfg.ppo.gamma, cfg.env.observe_positions),
        (0.5, 0.99, true),
        "the file's bound wins"
    );
    assert!(matches!(cfg.env.actuator, Actuator::Servo(_)) && cfg.eval.stopped_at_contact);
    let runs = dir.path().join("runs");
    let mut t = Trainer::create(cfg, &runs, Some(&dir.path().join("cache"))).unwrap();
    assert_eq!(t.policy.layout.dim(), 2 * 7 + 4 + 6, "q, qd, dx, S and the two positions");
    assert!(!t.run(Some(1), false).unwrap().finished);
    let stored = std::fs::read_to_string(runs.join("tc/config.toml")).unwrap();
    assert!(stored.contains("profile = \"thesis-code\"") && stored.contains("kind = \"servo\""), "{stored}");
    assert!(
        stored.contains("robot = \"panda\"") && !stored.contains("point_set"),
        "the profile's paths are not stored: {stored}"
    );
    let mut resumed = Trainer::resume(&runs.join("tc"), Some(&dir.path().join("cache"))).unwrap();
    assert_eq!(resumed.policy.params.actuator, t.policy.params.actuator);
    assert!(resumed.run(None, false).unwrap().finished);
}
