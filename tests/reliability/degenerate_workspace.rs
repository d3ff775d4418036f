//! Defect 3: a workspace no point satisfies is the same clear error for every command (never a
//! panic or an endless plot), and non-finite or absurd origins and limits are refused at load,
//! naming the joint.

use std::path::{Path, PathBuf};

use reachrl::robot::load_robot;

use super::common::{reachrl, within, PLANAR2};

/// A copy of planar2 in `dir`, its URDF and robot.toml edited by `(from, to)` replacements.
fn planar2_variant(dir: &Path, urdf_edits: &[(&str, &str)], toml_edits: &[(&str, &str)]) -> PathBuf {
    let edit = |file: &str, edits: &[(&str, &str)]| {
        let mut text = std::fs::read_to_string(Path::new(PLANAR2).join(file)).unwrap();
        for (from, to) in edits {
            assert!(text.contains(from), "{file} has no {from}");
            text = text.replace(from, to);
        }
        std::fs::write(dir.join(file), text).unwrap();
    };
    edit("planar2.urdf", urdf_edits);
    edit("robot.toml", toml_edits);
    dir.to_owned()
}

const HIGH: (&str, &str) = ("workspace_z = [0.0, 0.2]", "workspace_z = [5, 6]");

#[test]
fn every_command_says_the_workspace_is_empty() {
    let dir = tempfile::tempdir().unwrap();
    let robot = planar2_variant(dir.path(), &[], &[HIGH]);
    let cache = dir.path().join("cache");
    let figures = dir.path().join("figures");
    let commands: [Vec<&str>; 3] = [
        vec!["eval", "--episodes", "4"],
        vec!["workspace", "--out", figures.to_str().unwrap()],
        vec!["ik", "--random", "4", "--out", "/dev/null"],
    ];
    for args in commands {
        let mut c = reachrl(&cache);
        c.args(&args).arg("--robot").arg(&robot).args(["--samples", "2000"]);
        let ran = within(c, std::time::Duration::from_secs(30));
        assert!(ran.status.is_some(), "{args:?} hangs");
        assert!(!ran.success() && ran.stderr.contains("workspace region 4 holds 0 points"), "{args:?}: {}", ran.stderr);
        assert!(!ran.stderr.contains("panicked"), "{args:?}: {}", ran.stderr);
    }
}

#[test]
fn non_finite_or_absurd_origins_and_limits_are_refused_naming_the_joint() {
    let origin = r#"<origin xyz="0.4 0 0" rpy="0 0 0"/>"#;
    let cases = [
        (origin, r#"<origin xyz="NaN 0 0" rpy="0 0 0"/>"#),
        (origin, r#"<origin xyz="inf 0 0" rpy="0 0 0"/>"#),
        (origin, r#"<origin xyz="1e38 0 0" rpy="0 0 0"/>"#),
        (origin, r#"<origin xyz="0.4 0 0" rpy="0 NaN 0"/>"#),
        (r#"<limit lower="-2.6" upper="2.6""#, r#"<limit lower="-1e30" upper="1e30""#),
    ];
    for (from, to) in cases {
        let dir = tempfile::tempdir().unwrap();
        let mut edits = vec![(from, to)];
        if to.contains("1e30") {
            edits.push((r#"<joint name="elbow" type="revolute">"#, r#"<joint name="elbow" type="prismatic">"#));
        }
        let robot = planar2_variant(dir.path(), &edits, &[]);
        let e = load_robot(robot.to_str().unwrap()).err().map(|e| e.to_string());
        assert!(e.as_ref().is_some_and(|e| e.contains("joint 'elbow'")), "{to}: {e:?}");
    }
}
