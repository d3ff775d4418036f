//! Defect 6: names that become paths (run names, robot names in cache files) are one plain
//! path component; anything that would write outside its directory is refused.

use std::path::Path;

use reachrl::train::Trainer;

use super::common::{reachrl, within, Tiny, LIMIT, PLANAR2};

#[test]
fn run_names_that_leave_the_runs_dir_are_refused() {
    for name in ["../../x", "<abs>", ".", "", ".."] {
        let dir = tempfile::tempdir().unwrap();
        let absolute = dir.path().join("abs").display().to_string();
        let name = if name == "<abs>" { absolute.as_str() } else { name };
        let runs = dir.path().join("a/runs");
        let cfg = Tiny::new().write(dir.path());
        let mut c = reachrl(&dir.path().join("cache"));
        c.args(["train", "--quiet", "--name", name, "--config"]).arg(&cfg).arg("--runs-dir").arg(&runs);
        let ran = within(c, LIMIT);
        assert!(!ran.success() && ran.stderr.contains("a plain file name"), "--name {name:?}: {}", ran.stderr);
        let mut config = Tiny::new().config();
        config.name = name.to_owned();
        assert!(Trainer::create(config, &runs, Some(&dir.path().join("cache"))).is_err(), "{name:?} created");
        assert!(!dir.path().join("x").exists() && !dir.path().join("abs").exists(), "{name:?} escaped");
    }
}

#[test]
fn a_robot_name_that_leaves_the_cache_dir_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["planar2.urdf", "robot.toml"] {
        std::fs::copy(Path::new(PLANAR2).join(f), dir.path().join(f)).unwrap();
    }
    let toml = dir.path().join("robot.toml");
    let text = std::fs::read_to_string(&toml).unwrap().replace("name = \"planar2\"", "name = \"../../x\"");
    std::fs::write(&toml, text).unwrap();
    let e = reachrl::robot::load_robot(dir.path().to_str().unwrap()).err().map(|e| e.to_string());
    assert!(e.as_ref().is_some_and(|e| e.contains("key 'name'")), "{e:?}");
    let cache = dir.path().join("deep/cache");
    let mut c = reachrl(&cache);
    c.args(["workspace", "--samples", "2000", "--robot"]).arg(dir.path()).arg("--out").arg(dir.path().join("f"));
    let ran = within(c, LIMIT);
    assert!(!ran.success(), "{}", ran.stderr);
    // cache/workspace/../../x-KEY.safetensors would land in deep/.
    let escaped = std::fs::read_dir(dir.path().join("deep"))
        .map(|d| d.flatten().any(|e| e.file_name().to_string_lossy().starts_with("x-")))
        .unwrap_or(false);
    assert!(!escaped, "a cache file was written outside the cache dir");
}
