//! Defect 9: the smaller ones. Empty fields in joint lists, extra elements in fixed-size TOML
//! arrays, `--iterations 0`, Slurm options that break the script, a corrupt `eval.json` in a
//! report, an unwritable `--json` and stale temporary files.

use std::path::Path;

use reachrl::robot::joint_values::parse_joint_values;
use reachrl::robot::{load_robot, RobotConfig};
use reachrl::train::Trainer;

use super::common::{cache, reachrl, tiny_sweep, trained, within, Tiny, LIMIT, PLANAR2};

#[test]
fn an_empty_joint_value_is_not_skipped() {
    let chain = load_robot(PLANAR2).unwrap().chain;
    for q in ["0,,0.1", "0,0.1,", ",0,0.1"] {
        assert!(parse_joint_values(&chain, "--q", q).is_err(), "{q:?} accepted");
    }
    parse_joint_values(&chain, "--q", " 0 , 0.1 ").unwrap();
}

#[test]
fn extra_elements_in_fixed_size_arrays_are_refused() {
    let base = std::fs::read_to_string(Path::new(PLANAR2).join("robot.toml")).unwrap();
    let cases = [
        ("workspace_z = [0.0, 0.2]", "workspace_z = [0.0, 0.2, 0.4]"),
        (
            "workspace_z = [0.0, 0.2]",
            "workspace_z = [0.0, 0.2]\n[collision]\nallow = [[\"base\", \"link1\", \"link2\"]]",
        ),
    ];
    for (from, to) in cases {
        let text = base.replace(from, to);
        let e = RobotConfig::from_toml(&text, Path::new("robot.toml")).err().map(|e| e.to_string());
        assert!(e.as_ref().is_some_and(|e| e.contains("exactly 2 values")), "{to}: {e:?}");
    }
}

#[test]
fn zero_iterations_are_refused_rather_than_advising_a_failing_resume() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["train", "--quiet", "--iterations", "0", "--config"]).arg(&cfg).arg("--runs-dir").arg(dir.path());
    let ran = within(c, LIMIT);
    assert!(!ran.success() && ran.stderr.contains("--iterations"), "{}", ran.stderr);
    assert!(!ran.stderr.contains("continue with"), "{}", ran.stderr);
}

#[test]
fn slurm_options_that_break_the_script_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    for bad in
        [&["--cpus", "0"][..], &["--max-parallel", "0"], &["--partition", "gpu\n#SBATCH --uid=0"], &["--mem", "4G; rm"]]
    {
        let out = dir.path().join("x.sbatch");
        let mut c = reachrl(&dir.path().join("cache"));
        c.args(["sweep", "slurm", "--sweep"]).arg(&sweep).arg("--out").arg(&out).args(bad);
        c.arg("--runs-dir").arg(dir.path().join("runs"));
        let ran = within(c, LIMIT);
        assert!(!ran.success() && ran.stderr.contains(bad[0]), "{bad:?}: {}", ran.stderr);
        assert!(!out.exists(), "{bad:?}: a script was written");
    }
}

#[test]
fn a_corrupt_eval_json_is_reported_not_silently_missing() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let runs = dir.path().join("runs");
    let run = runs.join("planar2-reach-a3");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(run.join("eval.json"), "{ not json").unwrap();
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["report", "--sweep"]).arg(&sweep).arg("--runs-dir").arg(&runs);
    let ran = within(c, LIMIT);
    assert!(ran.success(), "{}", ran.stderr);
    assert!(ran.stderr.contains("warning") && ran.stderr.contains("eval.json is unreadable"), "{}", ran.stderr);
}

#[test]
fn an_unwritable_json_path_fails_before_training() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let file = dir.path().join("a_file");
    std::fs::write(&file, "").unwrap();
    let runs = dir.path().join("runs");
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["train", "--quiet", "--config"])
        .arg(&cfg)
        .arg("--runs-dir")
        .arg(&runs)
        .arg("--json")
        .arg(file.join("x.json"));
    let ran = within(c, LIMIT);
    assert!(!ran.success() && ran.stderr.contains("a_file"), "{}", ran.stderr);
    assert!(!runs.join("tiny/checkpoints").exists(), "it trained before failing");
}

#[test]
fn stale_temporary_files_are_removed_when_a_run_is_taken_up() {
    let dir = tempfile::tempdir().unwrap();
    let run = trained(Tiny::new(), dir.path(), 1);
    let stale = [
        run.join("checkpoints/.latest.tmp-999999-0"),
        run.join(".learning_curve.tmp-999999-3.png"),
        run.join(".metrics.csv.tmp-999999-1"),
    ];
    for p in &stale {
        std::fs::write(p, "half").unwrap();
    }
    std::fs::create_dir_all(run.join("checkpoints/.tmp-it-000002")).unwrap();
    let _t = Trainer::resume(&run, Some(&cache(dir.path()))).unwrap();
    for p in stale.iter().chain([&run.join("checkpoints/.tmp-it-000002")]) {
        assert!(!p.exists(), "{} left behind", p.display());
    }
}
