//! Sweeps: the 48-run thesis sweep expands to the thesis's 48 runs; a sweep killed mid-way and run again
//! finishes every run with none lost or repeated from zero; a failing run does not stop the
//! others; and, where Slurm is up, a sweep goes through `sbatch` and comes back complete.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use reachrl::sweep::Sweep;

const EXE: &str = env!("CARGO_BIN_EXE_reachrl");

#[test]
fn thesis_sweep_has_the_48_runs() {
    let sweep = Sweep::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/sweep.toml")).unwrap();
    assert_eq!(sweep.runs.len(), 48);
    let names: Vec<&str> = sweep.runs.iter().map(|r| r.config.name.as_str()).collect();
    assert_eq!(names[0], "panda-reach-a1");
    assert_eq!(names[31], "ur5-pose-a4");
    assert_eq!(names[32], "panda-reach-a3-coll");
    assert_eq!(names[47], "ur5-pose-a4-coll");
    assert_eq!(sweep.runs.iter().filter(|r| r.config.collisions).count(), 16);
    let hybrid = sweep.runs.iter().filter(|r| r.config.agent.hybrid()).count();
    assert_eq!(hybrid, 32);
    assert!(sweep
        .runs
        .iter()
        .all(|r| r.config.total_steps() == if r.config.agent.hybrid() { 18_000_000 } else { 33_000_000 }));
    assert_eq!(sweep.select(Some("*-coll")).len(), 16);
    assert_eq!(sweep.select(Some("jaco6-pose-*")).len(), 6);
    // Without `*` a pattern is one whole name: the collision-aware run of the same agent is
    // another run.
    let exact: Vec<&str> = sweep.select(Some("panda-reach-a3")).iter().map(|r| r.config.name.as_str()).collect();
    assert_eq!(exact, ["panda-reach-a3"]);
    assert!(sweep.select(Some("panda-reach")).is_empty());
}

/// The collision hybrids on Agent 7's base: agent 3 with collisions on for every arm and task,
/// each on Agent 6's base with Agent 7's damper, as its `[base]` table sets them.
#[test]
fn agent7_base_sweep_trains_agent3_on_the_damper() {
    let sweep = Sweep::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/sweep_agent7_base.toml")).unwrap();
    let names: Vec<&str> = sweep.runs.iter().map(|r| r.config.name.as_str()).collect();
    assert_eq!(names.len(), 8);
    assert_eq!((names[0], names[7]), ("panda-reach-a3-coll", "ur5-pose-a3-coll"));
    for r in &sweep.runs {
        let env = r.config.env_params();
        assert!(r.config.collisions && r.config.agent == reachrl::agent::Agent::Hybrid, "{}", r.config.name);
        assert!(matches!(env.base, reachrl::env::params::Base::Nullspace(_)), "{}: {:?}", r.config.name, env.base);
        assert_eq!(env.damper, reachrl::env::DamperParams::AGENT7, "{}", r.config.name);
        assert_eq!(r.config.total_steps(), 18_000_000);
    }
}

#[test]
fn agent8_base_sweep_trains_agent3_on_the_planner() {
    let sweep = Sweep::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/sweep_agent8_base.toml")).unwrap();
    assert_eq!(sweep.runs.len(), 8);
    for r in &sweep.runs {
        let env = r.config.env_params();
        assert!(r.config.collisions && r.config.agent == reachrl::agent::Agent::Hybrid, "{}", r.config.name);
        assert_eq!(r.config.env.base, reachrl::agent::Agent::Planner, "{}", r.config.name);
        assert!(matches!(env.base, reachrl::env::params::Base::Nullspace(_)), "{}: {:?}", r.config.name, env.base);
        assert_eq!(env.damper, reachrl::env::DamperParams::AGENT7, "{}", r.config.name);
        assert_eq!(r.config.total_steps(), 18_000_000);
    }
}

/// `sweep run --set` reaches every run's config after the file's `[base]`; keys the sweep sets
/// per run and misspelt keys are refused, naming the key.
#[test]
fn set_overrides_every_run_but_not_the_per_run_keys() {
    use reachrl::config::overrides::Assignment;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/sweep.toml");
    let sweep = Sweep::load_with(&path, None, &[Assignment::new("env.reward.velocity", 0.0)]).unwrap();
    assert_eq!(sweep.runs.len(), 48);
    assert!(sweep.runs.iter().all(|r| r.config.env.reward.velocity == 0.0));
    let e = Sweep::load_with(&path, None, &[Assignment::new("agent", 2)]).err().unwrap().to_string();
    assert!(e.contains("--set agent") && e.contains("--only"), "{e}");
    let e = Sweep::load_with(&path, None, &[Assignment::new("env.reward.velocty", 0.0)]).err().unwrap().to_string();
    assert!(e.contains("velocty"), "{e}");
}

/// A 4-run sweep of short planar-arm trainings (a checkpoint every iteration).
fn tiny_sweep(dir: &Path, robots: &[&str], iterations: u32) -> PathBuf {
    let planar = format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"));
    let robots: Vec<String> =
        robots.iter().map(|r| format!("\"{}\"", if *r == "planar2" { planar.as_str() } else { r })).collect();
    let text = format!(
        r#"robots = [{}]
tasks = ["reach", "pose"]
[[groups]]
agents = [1, 3]
[base]
threads = 1
total_steps = {}
[base.env]
episode_len = 50
[base.ppo]
n_envs = 16
n_steps = 50
batch_size = 200
epochs = 2
[base.workspace]
samples = 5000
[base.checkpoint]
every = 1
keep = 2
[base.eval]
episodes = 50
"#,
        robots.join(", "),
        16 * 50 * iterations
    );
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn summary(runs: &Path) -> Vec<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(runs.join("sweep_summary.json")).unwrap()).unwrap()
}

#[test]
fn killed_sweep_resumes_without_losing_or_repeating_runs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2"], 40);
    let runs = dir.path().join("runs");
    let cache = dir.path().join("cache");
    let cmd = || {
        let mut c = Command::new(EXE);
        c.args(["sweep", "run", "--quiet", "--sweep"])
            .arg(&sweep)
            .arg("--runs-dir")
            .arg(&runs)
            .arg("--cache-dir")
            .arg(&cache);
        c
    };
    let names = ["planar2-reach-a1", "planar2-reach-a3", "planar2-pose-a1", "planar2-pose-a3"];
    // Kill the sweep once the first run is done and the second has checkpoints but no result.
    let mut child = cmd().stderr(std::process::Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    loop {
        let first_done = runs.join(names[0]).join("eval.json").is_file();
        let second = runs.join(names[1]);
        if first_done && second.join("checkpoints/latest").is_file() && !second.join("eval.json").is_file() {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before it could be interrupted");
        assert!(start.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // The killed sweep has already written the finished run's line, with its peak memory where
    // the platform reports it.
    let killed = summary(&runs);
    assert_eq!(killed.len(), 1, "{killed:?}");
    assert_eq!((killed[0]["name"].as_str(), killed[0]["status"].as_str()), (Some(names[0]), Some("finished")));
    if cfg!(target_os = "linux") {
        let peak = killed[0]["peak_rss_mib"].as_f64().unwrap();
        assert!(peak > 1.0 && peak < 4096.0, "peak RSS {peak} MiB");
    }
    let first_result = std::fs::read(runs.join(names[0]).join("eval.json")).unwrap();
    let first_mtime = std::fs::metadata(runs.join(names[0]).join("eval.json")).unwrap().modified().unwrap();

    let out = cmd().output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s = summary(&runs);
    let status = |n: &str| s.iter().find(|r| r["name"] == n).unwrap().clone();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.lines().any(|l| l.contains(names[0]) && l.contains("| skipped")),
        "a finished run is not run again: {stdout}"
    );
    assert_eq!(status(names[0]), killed[0], "the line of the call that trained it stays");
    let resumed = status(names[1]);
    assert_eq!(resumed["status"], "finished");
    assert!(resumed["resumed_from"].as_u64().unwrap() >= 1, "resumed from its checkpoint: {resumed}");
    for n in &names[2..] {
        assert_eq!(status(n)["status"], "finished");
    }
    for n in names {
        assert!(runs.join(n).join("eval.json").is_file(), "{n} has its result");
        // One metrics row per iteration, 1..=40, none repeated.
        let csv = std::fs::read_to_string(runs.join(n).join("metrics.csv")).unwrap();
        let iters: Vec<u32> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
        assert_eq!(iters, (1..=40).collect::<Vec<_>>(), "{n}");
    }
    assert_eq!(std::fs::read(runs.join(names[0]).join("eval.json")).unwrap(), first_result);
    assert_eq!(std::fs::metadata(runs.join(names[0]).join("eval.json")).unwrap().modified().unwrap(), first_mtime);
}

#[test]
fn a_failing_run_does_not_stop_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2", "no_such_robot"], 2);
    let runs = dir.path().join("runs");
    let out = Command::new(EXE)
        .args(["sweep", "run", "--quiet", "--only", "*-reach-*", "--sweep"])
        .arg(&sweep)
        .arg("--runs-dir")
        .arg(&runs)
        .arg("--cache-dir")
        .arg(dir.path().join("cache"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("2 of 4 runs failed") && err.contains("no_such_robot-reach-a1"), "{err}");
    let s = summary(&runs);
    assert_eq!(s.len(), 4);
    for r in &s {
        let name = r["name"].as_str().unwrap();
        if name.starts_with("planar2") {
            assert_eq!(r["status"], "finished", "{r}");
        } else {
            assert_eq!(r["status"], "failed");
            let e = r["error"].as_str().unwrap();
            assert!(e.contains("unknown robot") && e.contains("no_such_robot"), "{r}");
        }
    }
}

/// With Slurm up (`sbatch` on the PATH and a responding controller), the tiny sweep goes through
/// a job array; `REACHRL_REQUIRE_SLURM=1` (set by `.ci/run`) turns a missing Slurm into a failure.
#[test]
fn sweep_runs_as_a_slurm_job_array() {
    let up = Command::new("sinfo").arg("-h").output().map(|o| o.status.success()).unwrap_or(false);
    if !up {
        assert!(std::env::var("REACHRL_REQUIRE_SLURM").is_err(), "Slurm is required here but `sinfo` fails");
        reachrl::host::ran_on(false, "Slurm job-array sweep (no controller answers `sinfo`)");
        return;
    }
    let dir = tempfile::tempdir_in(std::env::var("REACHRL_SLURM_TMP").unwrap_or_else(|_| "/tmp".into())).unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2"], 3);
    let runs = dir.path().join("runs");
    let script = dir.path().join("tiny.sbatch");
    let out = Command::new(EXE)
        .args(["sweep", "slurm", "--cpus", "1", "--mem", "1G", "--time", "00:10:00", "--exe", EXE, "--sweep"])
        .arg(&sweep)
        .arg("--runs-dir")
        .arg(&runs)
        .arg("--out")
        .arg(&script)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&script).unwrap();
    assert!(text.contains("#SBATCH --array=0-3\n"), "{text}");
    let out = Command::new("sbatch").arg("--wait").arg(&script).output().unwrap();
    let logs: String = std::fs::read_dir(&runs)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().starts_with("slurm-"))
                .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
                .collect()
        })
        .unwrap_or_default();
    assert!(
        out.status.success(),
        "sbatch: {}{}\n{logs}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    for n in ["planar2-reach-a1", "planar2-reach-a3", "planar2-pose-a1", "planar2-pose-a3"] {
        assert!(runs.join(n).join("eval.json").is_file(), "{n}: no result\n{logs}");
    }
    let shards = std::fs::read_dir(&runs)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with("sweep_summary.shard"))
        .count();
    assert_eq!(shards, 4, "one array task per run");
}

/// What a cluster user adds to the script: account and constraint lines, setup lines, a shared
/// cache; a node-local runs directory is warned about; the built-in sweep works without a file.
#[test]
fn slurm_script_takes_site_lines_and_warns_about_node_local_runs() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("s.sbatch");
    let runs = Path::new("/tmp").join(format!("reachrl-slurm-test-{}", std::process::id()));
    let out = Command::new(EXE)
        .current_dir(dir.path())
        .args(["sweep", "slurm", "--only", "panda-reach-a3", "--profile", "thesis-code", "--exe", EXE])
        .args(["--sbatch-extra", "--account=proj", "--sbatch-extra", "--qos=normal", "--setup", "module load gcc"])
        .arg("--cache-dir")
        .arg(dir.path().join("cache"))
        .arg("--runs-dir")
        .arg(&runs)
        .arg("--out")
        .arg(&script)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("warning: the runs directory /tmp/") && err.contains("--runs-dir"), "{err}");
    let text = std::fs::read_to_string(&script).unwrap();
    std::fs::remove_dir_all(&runs).unwrap();
    assert!(text.contains("#SBATCH --array=0-0\n"), "one run: {text}");
    assert!(text.contains("#SBATCH --account=proj\n#SBATCH --qos=normal\n"), "{text}");
    assert!(text.contains("\nmodule load gcc\nexec "), "{text}");
    assert!(text.contains(" '--profile' 'thesis-code'"), "the tasks train under the profile: {text}");
    let cache = format!("'--cache-dir' '{}'", dir.path().join("cache").display());
    assert!(
        text.contains(&cache)
            && text.contains(&format!("exec '{EXE}' sweep run --sweep '{}/sweep.toml'", runs.display())),
        "{text}"
    );
}

#[test]
fn report_rebuilds_the_tables_and_marks_missing_runs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2"], 2);
    let runs = dir.path().join("runs");
    let cache = dir.path().join("cache");
    let run = |args: &[&str]| {
        let out = Command::new(EXE)
            .args(args)
            .arg("--sweep")
            .arg(&sweep)
            .arg("--runs-dir")
            .arg(&runs)
            .arg("--cache-dir")
            .arg(&cache)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    run(&["sweep", "run", "--quiet", "--only", "*-reach-a3"]);
    // A one-iteration trial of a two-iteration run: shown, and marked as short.
    run(&["sweep", "run", "--quiet", "--only", "planar2-pose-a1", "--steps", "800"]);
    // Directories that are not runs of this sweep are listed with the reason.
    std::fs::create_dir_all(runs.join("old-trial")).unwrap();
    std::fs::write(runs.join("old-trial/config.toml"), "").unwrap();
    std::fs::create_dir_all(runs.join("notes")).unwrap();
    let log = run(&["report"]);
    assert!(log.contains("old-trial: a training run, but not one of the 4 runs of sweep 'tiny'"), "{log}");
    assert!(log.contains("notes: not a run directory (no config.toml)"), "{log}");
    assert!(!log.contains("  report:"), "the report's own folder is not a stray run: {log}");
    let out = runs.join("report");
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    // Table 7.1 with the Pseudo row evaluated, agent 3 (and 3/Sw) from its run, agent 1 missing.
    let row = |agent: &str| {
        md.lines()
            .find(|l| l.split('|').nth(2).map(str::trim) == Some(agent))
            .unwrap_or_else(|| panic!("{agent}: {md}"))
            .to_owned()
    };
    assert!(!row("Pseudo").contains("missing"));
    assert!(!row("3").contains("missing") && !row("3/Sw").contains("missing"), "{md}");
    assert!(row("1").contains("missing"), "{md}");
    assert!(!row("1 †").contains("missing"), "the short pose run is shown: {md}");
    assert!(
        md.contains("† trained fewer steps than the sweep config asks for (1): planar2 1 (800 of 1,600 steps)"),
        "{md}"
    );
    assert!(md.contains("- `old-trial`: a training run") && md.contains("- `notes`: not a run directory"), "{md}");
    let csv = std::fs::read_to_string(out.join("table_7_1.csv")).unwrap();
    assert!(csv.lines().any(|l| l.starts_with("7.1,planar2,1,MAE (cm),missing,")), "{csv}");
    let pose_csv = std::fs::read_to_string(out.join("table_7_2.csv")).unwrap();
    let short = pose_csv.lines().find(|l| l.starts_with("7.2,planar2,1,SR 10cm30,")).unwrap();
    assert!(short.contains(",800,1600,yes,"), "{short}");
    let a3 = csv.lines().find(|l| l.starts_with("7.1,planar2,3,SR@5cm,")).unwrap();
    let v: f64 = a3.split(',').nth(4).unwrap().parse().unwrap();
    assert!((0.0..=1.0).contains(&v));
    for f in ["fig_7_1.png", "fig_7_1.svg", "fig_7_2.png", "planar2_regions.png", "table_7_2.csv", "tables.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    assert!(!out.join("fig_7_3.png").exists(), "no collision-aware runs in this sweep");
}

#[test]
fn a_finished_run_of_another_length_is_not_taken_as_the_result() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2"], 2);
    let runs = dir.path().join("runs");
    let run = |steps: Option<&str>| {
        let mut c = Command::new(EXE);
        c.args(["sweep", "run", "--quiet", "--only", "planar2-reach-a1", "--sweep"])
            .arg(&sweep)
            .arg("--runs-dir")
            .arg(&runs);
        c.arg("--cache-dir").arg(dir.path().join("cache"));
        if let Some(s) = steps {
            c.args(["--steps", s]);
        }
        c.output().unwrap()
    };
    assert!(run(Some("800")).status.success(), "a one-iteration trial");
    let out = run(None);
    assert_eq!(out.status.code(), Some(1));
    let s = summary(&runs);
    let e = s[0]["error"].as_str().unwrap();
    assert!(e.contains("finished with 800 steps") && e.contains("1600 steps"), "{e}");
}

/// `sweep ship` keeps what a reader needs: the report rebuilds the same tables from the shipped
/// folder, the shipped policy evaluates to its eval.json without retraining, and it is not
/// mistaken for a resumable run.
#[test]
fn shipped_runs_rebuild_the_tables_and_evaluate_without_retraining() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path(), &["planar2"], 2);
    let (runs, shipped, cache) = (dir.path().join("runs"), dir.path().join("shipped"), dir.path().join("cache"));
    let run = |args: &[&str], runs_dir: &Path| {
        let mut c = Command::new(EXE);
        c.args(args).arg("--sweep").arg(&sweep).arg("--runs-dir").arg(runs_dir);
        if !args.starts_with(&["sweep", "ship"]) {
            c.arg("--cache-dir").arg(&cache);
        }
        let out = c.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    run(&["sweep", "run", "--quiet", "--only", "*-reach-a3"], &runs);
    let said = run(&["sweep", "ship", "--to", shipped.to_str().unwrap()], &runs);
    assert!(said.contains("1 of 4 runs shipped"), "{said}");
    let name = "planar2-reach-a3";
    let files: Vec<String> = walk(&shipped.join(name));
    assert_eq!(
        files,
        [
            "checkpoints/it-000002/model.safetensors",
            "checkpoints/it-000002/trainer.json",
            "checkpoints/latest",
            "config.toml",
            "eval.json",
            "learning_curve.png",
            "metrics.csv"
        ],
        "nothing bulky, nothing missing"
    );
    run(&["report"], &runs);
    run(&["report"], &shipped);
    // The same tables; only the heading names the folder.
    let tables = |d: &Path| {
        std::fs::read_to_string(d.join("report/tables.md")).unwrap().lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(tables(&runs), tables(&shipped));

    let json = dir.path().join("again.json");
    let out = Command::new(EXE)
        .args(["eval", "--switching", "--episodes", "50", "--checkpoint"])
        .arg(shipped.join(name))
        .arg("--cache-dir")
        .arg(&cache)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let read = |p: &Path| serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(p).unwrap()).unwrap();
    let (again, stored) = (read(&json), read(&shipped.join(name).join("eval.json")));
    assert_eq!(again["policy"], stored["policy"]);
    assert_eq!(again["switching"], stored["switching"]);

    let out = Command::new(EXE)
        .args(["train", "--resume"])
        .arg(shipped.join(name))
        .arg("--cache-dir")
        .arg(&cache)
        .output()
        .unwrap();
    assert!(!out.status.success(), "a shipped policy has no optimiser state to resume from");
}

/// Files under `root`, relative, sorted.
fn walk(root: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    out.sort();
    out
}
