//! Defect 1: one writer per run directory and per sweep directory. A second process gets an
//! error naming the holder's PID; a lock left by a process that has ended is taken over.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use super::common::{cache, reachrl, tiny_sweep, trained, within, Tiny, LIMIT};

/// Locks `path` the way a running reachrl does (the operating system's file lock, the PID
/// inside), as long as the returned file lives.
fn hold(path: &Path) -> File {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let f = File::create(path).unwrap();
    f.try_lock().unwrap();
    (&f).write_all(format!("{}\n", std::process::id()).as_bytes()).unwrap();
    f
}

fn refused_naming_me(ran: &super::common::Ran) {
    let me = format!("locked by process {}", std::process::id());
    assert!(!ran.success() && ran.stderr.contains(&me), "{}", ran.stderr);
}

#[test]
fn a_second_train_of_one_run_is_refused_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let runs = dir.path().join("runs");
    let _held = hold(&runs.join("same/reachrl.lock"));
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["train", "--quiet", "--name", "same", "--config"]).arg(&cfg).arg("--runs-dir").arg(&runs);
    refused_naming_me(&within(c, LIMIT));
    assert!(!runs.join("same/config.toml").exists(), "nothing written into the held run");
}

#[test]
fn a_second_resume_of_one_run_is_refused_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let run = trained(Tiny::new(), dir.path(), 1);
    let _held = hold(&run.join("reachrl.lock"));
    let mut c = reachrl(&cache(dir.path()));
    c.args(["train", "--quiet", "--resume"]).arg(&run);
    refused_naming_me(&within(c, LIMIT));
    let rows = std::fs::read_to_string(run.join("metrics.csv")).unwrap().lines().count();
    assert_eq!(rows, 2, "the held run's log is untouched");
}

#[test]
fn a_second_sweep_on_one_runs_dir_is_refused_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let runs = dir.path().join("runs");
    let _held = hold(&runs.join("sweep.lock"));
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["sweep", "run", "--quiet", "--sweep"]).arg(&sweep).arg("--runs-dir").arg(&runs);
    refused_naming_me(&within(c, LIMIT));
}

#[test]
fn two_trainings_started_together_never_both_write_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let runs = dir.path().join("runs");
    let start = || {
        let mut c = reachrl(&dir.path().join("cache"));
        c.args(["train", "--quiet", "--name", "same", "--config"]).arg(&cfg).arg("--runs-dir").arg(&runs);
        std::thread::spawn(move || within(c, LIMIT))
    };
    let (a, b) = (start(), start());
    let (a, b) = (a.join().unwrap(), b.join().unwrap());
    assert!(!(a.success() && b.success()), "both wrote the run:\n{}\n{}", a.stderr, b.stderr);
    let loser = if a.success() { &b } else { &a };
    assert!(loser.stderr.contains("locked by process") || loser.stderr.contains("--resume"), "{}", loser.stderr);
    let log = std::fs::read_to_string(runs.join("same/metrics.csv")).unwrap();
    let iterations: Vec<&str> = log.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(iterations, ["1", "2"], "one row per iteration, from one writer:\n{log}");
}

#[test]
fn a_lock_left_by_an_ended_process_is_taken_over() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let runs = dir.path().join("runs");
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let pid = gone.id();
    gone.wait().unwrap();
    std::fs::create_dir_all(runs.join("tiny")).unwrap();
    std::fs::write(runs.join("tiny/reachrl.lock"), format!("{pid}\n")).unwrap();
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["train", "--quiet", "--config"]).arg(&cfg).arg("--runs-dir").arg(&runs);
    let ran = within(c, LIMIT);
    assert!(ran.success(), "{}", ran.stderr);
    assert!(!runs.join("tiny/reachrl.lock").exists(), "released at the end");
}
