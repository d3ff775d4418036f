//! Training runs: interrupted-and-resumed equals uninterrupted bit for bit; damaged or
//! mismatched checkpoints are refused with a clear error.

use std::path::Path;

use reachrl::config::TrainConfig;
use reachrl::policy::matmul::Precision;
use reachrl::train::Trainer;

const CONFIG: &str = r#"
name = "resume"
robot = "panda"
task = "pose"
agent = 4
total_steps = 1600
seed = 3
threads = 2

[env]
episode_len = 30

[ppo]
n_envs = 8
n_steps = 50
batch_size = 100
epochs = 2
normalize_observations = true

[curriculum]
eval_every = 400
eval_episodes = 16
max_mae_cm = 1000.0
max_mjv = 1000.0

[workspace]
samples = 5000

[checkpoint]
every = 1
keep = 2

[eval]
episodes = 16
"#;

fn config() -> TrainConfig {
    TrainConfig::parse(CONFIG, Path::new("resume.toml")).unwrap()
}

/// In each precision; the run directory records the precision and the resumed run keeps it.
#[test]
fn resumed_run_ends_with_the_same_weights() {
    for precision in [Precision::Fp32, Precision::Bf16] {
        resumed_run_ends_with_the_same_weights_in(precision);
    }
}

fn resumed_run_ends_with_the_same_weights_in(precision: Precision) {
    reachrl::host::ran_on(true, &format!("resume test in {} on {}", precision.name(), precision.kernel().name()));
    let config = || TrainConfig { precision: Some(precision), ..config() };
    let cache = tempfile::tempdir().unwrap();
    let cache_dir = cache.path().to_path_buf();
    let straight = tempfile::tempdir().unwrap();
    let mut a = Trainer::create(config(), straight.path(), Some(&cache_dir)).unwrap();
    let out = a.run(None, false).unwrap();
    assert!(out.finished && out.iterations_run == 4);
    // The permissive thresholds make the curriculum advance at each check (every 400 steps).
    assert_eq!(a.curriculum.region, 4, "{:?}", a.curriculum.history);

    let split = tempfile::tempdir().unwrap();
    let mut b = Trainer::create(config(), split.path(), Some(&cache_dir)).unwrap();
    assert_eq!(b.run(Some(2), false).unwrap().iterations_run, 2);
    drop(b);
    let mut b = Trainer::resume(&split.path().join("resume"), Some(&cache_dir)).unwrap();
    assert_eq!(b.policy.trained.iteration, 2);
    assert_eq!((b.policy.cfg.precision, b.policy.ac.kernel), (Some(precision), precision.kernel()));
    let out = b.run(None, false).unwrap();
    assert!(out.finished && out.iterations_run == 2);

    assert!(a.policy.ac.params == b.policy.ac.params, "{precision:?}: weights differ after resume");
    assert_eq!(a.state(), b.state());
    let rows = |d: &Path| std::fs::read_to_string(d.join("resume/metrics.csv")).unwrap().lines().count();
    assert_eq!(rows(straight.path()), 5);
    assert_eq!(rows(split.path()), 5, "resume keeps one row per iteration");
}

#[test]
fn damaged_or_foreign_checkpoints_are_refused() {
    let cache = tempfile::tempdir().unwrap();
    let cache_dir = cache.path().to_path_buf();
    let runs = tempfile::tempdir().unwrap();
    let mut t = Trainer::create(config(), runs.path(), Some(&cache_dir)).unwrap();
    t.run(Some(1), false).unwrap();
    let run = runs.path().join("resume");
    // A second fresh run with the same name must not overwrite it.
    let e = Trainer::create(config(), runs.path(), Some(&cache_dir)).err().expect("refused").to_string();
    assert!(e.contains("--resume"), "{e}");
    // Another configuration's run directory.
    let cfg_path = run.join("config.toml");
    let original = std::fs::read_to_string(&cfg_path).unwrap();
    std::fs::write(&cfg_path, original.replace("n_envs = 8", "n_envs = 9")).unwrap();
    let e = Trainer::resume(&run, Some(&cache_dir)).err().expect("refused").to_string();
    assert!(e.contains("trainer.json") && e.contains("environments = 8") && e.contains("9"), "{e}");
    std::fs::write(&cfg_path, original).unwrap();
    // A damaged weights file.
    let latest = std::fs::read_to_string(run.join("checkpoints/latest")).unwrap();
    let model = run.join("checkpoints").join(latest.trim()).join("model.safetensors");
    std::fs::write(&model, b"\x08\0\0\0\0\0\0\0{garbage").unwrap();
    let e = Trainer::resume(&run, Some(&cache_dir)).err().expect("refused").to_string();
    assert!(e.contains("model.safetensors"), "{e}");
}

#[test]
fn update_does_not_depend_on_thread_count() {
    use reachrl::bench::UpdateBench;
    use reachrl::policy::matmul::Precision;
    for precision in [Precision::Fp32, Precision::Bf16] {
        let mut one = UpdateBench::new(4, 300, 2, 256, 1, precision);
        let mut two = UpdateBench::new(4, 300, 2, 256, 2, precision);
        let (a, b) = (one.run(), two.run());
        assert!(one.params() == two.params(), "{precision:?}: weights differ between 1 and 2 threads");
        assert_eq!(a, b);
    }
}

#[test]
fn checkpoint_failure_breakdown_agrees_with_its_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let mut t = Trainer::create(config(), dir.path(), Some(&cache)).unwrap();
    t.run(None, false).unwrap();
    let json = dir.path().join("eval.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .args(["eval", "--episodes", "16", "--switching", "--failures", "--checkpoint"])
        .arg(dir.path().join("resume"))
        .arg("--cache-dir")
        .arg(&cache)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    for (label, metrics) in [("4", "policy"), ("4/Sw", "switching")] {
        let b = &v["failures"][label];
        let sr5 = v[metrics]["sr_5cm"].as_f64().unwrap();
        assert_eq!(b["episodes"], 16, "{v}");
        assert_eq!(b["failures"].as_f64().unwrap(), (16.0 * (1.0 - sr5)).round(), "{label}: {v}");
        assert!(b["at_limit"].as_u64().unwrap() <= b["failures"].as_u64().unwrap());
        assert_eq!(b["per_joint"].as_array().unwrap().len(), 7, "one entry per Panda joint");
    }
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("agent 4/Sw: ") && text.contains("episodes end beyond 5 cm"), "{text}");
}

/// Where stderr is not a terminal (a pipe here, as under nohup or Slurm), `train` prints one
/// plain line per iteration.
/// `reachrl train` on a tiny planar config (800 steps, 2 iterations) in `dir`, with `extra`
/// arguments.
fn train_tiny(dir: &Path, extra: &[&str]) -> std::process::Output {
    let cfg = dir.join("tiny.toml");
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/planar2");
    std::fs::write(
        &cfg,
        format!(
            "robot = \"{}\"\ntask = \"reach\"\nagent = 1\ntotal_steps = 800\n[ppo]\nn_envs = 8\nn_steps = 50\nbatch_size = 100\nhidden = [16, 16]\n[workspace]\nsamples = 2000\n[eval]\nepisodes = 8\n",
            robot.display()
        ),
    )
    .unwrap();
    std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .args(["train", "--config"])
        .arg(&cfg)
        .arg("--runs-dir")
        .arg(dir.join("runs"))
        .arg("--cache-dir")
        .arg(dir.join("cache"))
        .args(extra)
        .output()
        .unwrap()
}

/// `--set` changes a key by its dotted path, checked like the file's own: the run's stored
/// config has it, and a misspelt key is refused with the key named.
#[test]
fn set_overrides_reach_the_run_and_misspelt_keys_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = train_tiny(dir.path(), &["--set", "ppo.n_steps=25", "--set", "env.reward.velocity=0.5"]);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    assert_eq!(log.lines().filter(|l| l.starts_with("it ")).count(), 4, "800 steps of 8 × 25: {log}");
    let stored = std::fs::read_to_string(dir.path().join("runs/tiny/config.toml")).unwrap();
    let stored: toml::Table = toml::from_str(&stored).unwrap();
    assert_eq!(stored["ppo"]["n_steps"].as_integer(), Some(25));
    assert_eq!(stored["env"]["reward"]["velocity"].as_float(), Some(0.5));
    let out = train_tiny(dir.path(), &["--name", "typo", "--set", "env.reward.velocty=0"]);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && log.contains("velocty") && log.contains("tiny.toml"), "{log}");
}

#[test]
fn piped_training_logs_one_line_per_iteration() {
    let dir = tempfile::tempdir().unwrap();
    let out = train_tiny(dir.path(), &[]);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    let lines: Vec<&str> = log.lines().filter(|l| l.starts_with("it ")).collect();
    assert_eq!(lines.len(), 2, "{log}");
    for (i, l) in lines.iter().enumerate() {
        assert!(l.starts_with(&format!("it {}/2  steps {}  ", i + 1, 400 * (i + 1))), "{l}");
        for field in [" sps  return ", "  SR@1cm ", "  SR@5cm ", "  elapsed 0:00:", "  eta 0:00:"] {
            assert!(l.contains(field), "{field} missing: {l}");
        }
        assert!(!l.contains("region"), "no curriculum, no region: {l}");
    }
}

/// A finished run trains on with `--resume DIR --steps N` (its config records the new total),
/// a total at or below what it has trained is refused, `--iteration` picks a kept checkpoint,
/// and `--init-from` starts a new run from its networks.
#[test]
fn finished_runs_extend_and_seed_new_runs() {
    let dir = tempfile::tempdir().unwrap();
    assert!(train_tiny(dir.path(), &[]).status.success());
    let run = dir.path().join("runs/tiny");
    let bin = || std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"));
    let resume = |steps: &str| {
        bin()
            .args(["train", "--resume"])
            .arg(&run)
            .args(["--steps", steps, "--cache-dir"])
            .arg(dir.path().join("cache"))
            .output()
            .unwrap()
    };
    let out = resume("1200");
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    assert!(log.lines().any(|l| l.starts_with("it 3/3  steps 1,200")), "{log}");
    let stored: toml::Table = toml::from_str(&std::fs::read_to_string(run.join("config.toml")).unwrap()).unwrap();
    assert_eq!(stored["total_steps"].as_integer(), Some(1200));
    // The resumed run's TensorBoard events are one file again, replayed from metrics.csv.
    let events = std::fs::read_dir(run.join("tensorboard")).unwrap().count();
    assert_eq!(events, 1);
    let out = resume("1200");
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && log.contains("more than the 1200 steps"), "{log}");

    // Iterations 2 and 3 have checkpoints; 1 has none.
    let at = |it: u64| reachrl::run::TrainedPolicy::load_at(&run, Some(it));
    assert_eq!(at(2).unwrap().trained.env_steps, 800);
    let e = at(1).err().expect("no checkpoint of iteration 1").to_string();
    assert!(e.contains("--iteration") && e.contains("2, 3"), "{e}");

    let mut cfg = reachrl::run::policy::read_config(&run).unwrap();
    cfg.name = "seeded".into();
    let mut t = Trainer::create(cfg, &dir.path().join("runs"), Some(&dir.path().join("cache"))).unwrap();
    t.init_from(&run).unwrap();
    assert_eq!(t.policy.ac.params, at(3).unwrap().ac.params);
    assert_eq!(t.policy.trained.env_steps, 0);
    let mut other = reachrl::run::policy::read_config(&run).unwrap();
    other.name = "wider".into();
    other.ppo.hidden = vec![32, 16];
    let mut w = Trainer::create(other, &dir.path().join("runs"), Some(&dir.path().join("cache"))).unwrap();
    let e = w.init_from(&run).expect_err("other sizes are refused").to_string();
    assert!(e.contains("hidden sizes [32, 16]"), "{e}");
}

/// `eval --checkpoint --set` evaluates under a changed environment setting with the trained
/// networks, refuses a key that changes what the networks read, and needs a checkpoint.
#[test]
fn eval_set_changes_the_environment_but_not_the_policy() {
    let dir = tempfile::tempdir().unwrap();
    assert!(train_tiny(dir.path(), &[]).status.success());
    let run = dir.path().join("runs/tiny");
    let t = reachrl::run::TrainedPolicy::load(&run).unwrap();
    let set = |key: &str, value: toml::Value| vec![reachrl::config::overrides::Assignment::new(key, value)];
    let changed =
        reachrl::run::TrainedPolicy::load(&run).unwrap().with_overrides(&set("env.episode_len", 7.into())).unwrap();
    assert_eq!(changed.params.episode_len, 7);
    assert_eq!(changed.cfg.env.episode_len, 7);
    assert_eq!(changed.ac.params, t.ac.params, "the networks stay the trained ones");
    let refused = reachrl::run::TrainedPolicy::load(&run)
        .unwrap()
        .with_overrides(&set("env.observe_positions", true.into()))
        .err()
        .expect("a wider observation is refused")
        .to_string();
    assert!(refused.contains("env.observe_positions") && refused.contains("observation layout"), "{refused}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .args(["eval", "--episodes", "8", "--checkpoint"])
        .arg(&run)
        .args(["--set", "env.episode_len=7", "--cache-dir"])
        .arg(dir.path().join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Without a checkpoint the flags of a trained run's evaluation are errors, not ignored.
    for flags in [&["--set", "env.episode_len=7"][..], &["--iteration", "3"], &["--switching"], &["--baseline"]] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
            .args(["eval", "--robot", "panda", "--episodes", "5"])
            .args(flags)
            .output()
            .unwrap();
        let log = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && log.contains(flags[0]) && log.contains("--checkpoint"), "{flags:?}: {log}");
    }
}
