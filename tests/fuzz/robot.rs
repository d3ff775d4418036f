//! The URDF loader and `robot.toml`: mutated files of the shipped robots, loaded as a robot
//! directory; a robot that loads is also sampled (a few workspace points), so values the loader
//! accepts are exercised by forward kinematics too.

use std::path::{Path, PathBuf};

use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

use super::{fuzz, Target};

const ROBOTS: [&str; 5] = ["panda", "jaco7", "jaco6", "ur5", "planar2"];

fn shipped(robot: &str, file: &str) -> Vec<u8> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots").join(robot);
    std::fs::read(dir.join(file)).unwrap_or_default()
}

/// Loads the robot directory `dir` and, when that works, samples a few workspace points.
fn load_and_sample(dir: &Path) {
    if let Ok(robot) = load_robot(dir.to_str().unwrap()) {
        let spec = WorkspaceSpec::for_robot(&robot.config, 64, 0);
        let _ = Workspace::sample(&robot.chain, &spec, None);
    }
}

/// The shipped robot a URDF's `<robot name="…">` names, else planar2.
fn robot_of(urdf: &[u8]) -> &'static str {
    let text = String::from_utf8_lossy(urdf);
    ROBOTS.into_iter().find(|r| text.contains(&format!("<robot name=\"{r}\""))).unwrap_or("planar2")
}

#[test]
fn urdf_loader_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_owned();
    fuzz(Target {
        name: "urdf",
        seeds: ROBOTS.iter().map(|r| shipped(r, &format!("{r}.urdf"))).collect(),
        run: Box::new(move |input| {
            let robot = robot_of(input);
            let toml = String::from_utf8(shipped(robot, "robot.toml")).unwrap();
            let toml = toml.replace(&format!("urdf = \"{robot}.urdf\""), "urdf = \"fuzz.urdf\"");
            std::fs::write(d.join("robot.toml"), toml).unwrap();
            std::fs::write(d.join("collision.toml"), shipped(robot, "collision.toml")).unwrap();
            std::fs::write(d.join("fuzz.urdf"), input).unwrap();
            load_and_sample(&d);
        }),
    });
}

#[test]
fn robot_toml_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_owned();
    for r in ROBOTS {
        std::fs::write(d.join(format!("{r}.urdf")), shipped(r, &format!("{r}.urdf"))).unwrap();
    }
    std::fs::write(d.join("collision.toml"), shipped("panda", "collision.toml")).unwrap();
    fuzz(Target {
        name: "robot_toml",
        seeds: ROBOTS.iter().map(|r| shipped(r, "robot.toml")).collect(),
        run: Box::new(move |input| {
            std::fs::write(d.join("robot.toml"), input).unwrap();
            load_and_sample(&d);
        }),
    });
}
