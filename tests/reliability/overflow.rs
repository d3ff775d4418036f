//! Defect 5: step and sample counts never wrap: 2³² iterations are 2³² iterations, not 0, and a
//! rollout size beyond 2⁶⁴ is refused instead of wrapping to 0 or overflowing an allocation.

use std::path::Path;

use reachrl::config::TrainConfig;

use super::common::{reachrl, within, Tiny, LIMIT};

#[test]
fn steps_of_two_to_the_32_iterations_do_not_become_zero() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().write(dir.path());
    let mut c = reachrl(&dir.path().join("cache"));
    // 1717986918400 = 2³² rollouts of 8 × 50 steps.
    c.args(["train", "--quiet", "--steps", "1717986918400", "--iterations", "1", "--config"])
        .arg(&cfg)
        .arg("--runs-dir")
        .arg(dir.path().join("runs"));
    let ran = within(c, LIMIT);
    assert!(ran.success(), "{}", ran.stderr);
    assert!(ran.stderr.contains("4294967296 iterations"), "{}", ran.stderr);
    assert!(ran.stderr.contains("1 iterations in") && ran.stderr.contains("continue with"), "{}", ran.stderr);
    assert!(!ran.stdout.contains("final evaluation"), "an untrained run reported as finished:\n{}", ran.stdout);
}

#[test]
fn a_rollout_size_that_wraps_is_refused() {
    for (envs, steps) in [("4294967296", "4294967296"), ("9223372036854775807", "3")] {
        let text = Tiny::new().set("n_envs", envs).set("n_steps", steps).text().to_owned();
        let e = TrainConfig::parse(&text, Path::new("tiny.toml")).err().map(|e| e.to_string());
        assert!(e.as_ref().is_some_and(|e| e.contains("ppo.n_envs × ppo.n_steps")), "{envs} × {steps}: {e:?}");
    }
}

#[test]
fn a_rollout_of_two_to_the_63_samples_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Tiny::new().set("n_envs", "4294967296").set("n_steps", "2147483648").write(dir.path());
    let mut c = reachrl(&dir.path().join("cache"));
    c.args(["train", "--quiet", "--config"]).arg(&cfg).arg("--runs-dir").arg(dir.path().join("runs"));
    let ran = within(c, LIMIT);
    assert!(ran.status.is_some_and(|s| s.code() == Some(1)), "not a clean error exit: {}", ran.stderr);
    assert!(ran.stderr.contains("needs about"), "{}", ran.stderr);
}
