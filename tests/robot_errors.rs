//! Bad robot input gets an error that names the file, element and value — never a panic.

use std::path::{Path, PathBuf};

use reachrl::robot::joint_values::parse_joint_values;
use reachrl::robot::load_robot;

const JOINT: &str = r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>{extra}</joint>"#;

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    JOINT
        .replace("{name}", name)
        .replace("{kind}", kind)
        .replace("{parent}", parent)
        .replace("{child}", child)
        .replace("{extra}", extra)
}

/// Writes a robot directory with `urdf` and a config for base → tip; returns the config path.
fn robot_dir(dir: &Path, urdf: &str, base: &str, ee: &str) -> PathBuf {
    std::fs::write(dir.join("arm.urdf"), urdf).unwrap();
    let cfg = dir.join("robot.toml");
    std::fs::write(&cfg, format!("name = \"arm\"\nurdf = \"arm.urdf\"\nbase_link = \"{base}\"\nee_link = \"{ee}\"\nworkspace_z = [-0.1, 0.9]\n")).unwrap();
    cfg
}

fn two_link(j1: &str, j2: &str, link_extra: &str) -> String {
    format!(
        r#"<robot name="arm"><link name="base"/><link name="l1">{link_extra}</link><link name="tip"/>{j1}{j2}</robot>"#
    )
}

fn load_err(urdf: &str, base: &str, ee: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let cfg = robot_dir(dir.path(), urdf, base, ee);
    load_robot(cfg.to_str().unwrap()).map(|_| ()).unwrap_err().to_string()
}

fn good() -> String {
    two_link(&joint("j1", "revolute", "base", "l1", ""), &joint("j2", "revolute", "l1", "tip", ""), "")
}

#[test]
fn a_good_two_link_arm_loads() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = robot_dir(dir.path(), &good(), "base", "tip");
    let r = load_robot(cfg.to_str().unwrap()).unwrap();
    assert_eq!(r.chain.dof(), 2);
}

#[test]
fn malformed_xml_names_the_file() {
    let e = load_err("<robot name=\"arm\"><link name=\"base\">", "base", "tip");
    assert!(e.contains("arm.urdf") && e.contains("not a valid URDF"), "{e}");
}

#[test]
fn unknown_links_are_named_with_the_valid_ones() {
    let e = load_err(&good(), "base", "gripper");
    assert!(e.contains("end-effector link 'gripper'") && e.contains("base, l1, tip"), "{e}");
    let e = load_err(&good(), "floor", "tip");
    assert!(e.contains("base link 'floor'"), "{e}");
}

#[test]
fn a_chain_without_movable_joints_is_rejected() {
    let urdf = two_link(&joint("j1", "fixed", "base", "l1", ""), &joint("j2", "fixed", "l1", "tip", ""), "");
    let e = load_err(&urdf, "base", "tip");
    assert!(e.contains("no movable joint") && e.contains("'base' to 'tip'"), "{e}");
}

#[test]
fn ee_not_below_base_is_rejected() {
    let e = load_err(&good(), "tip", "base");
    assert!(e.contains("not below base link 'tip'"), "{e}");
}

#[test]
fn mimic_joint_on_the_chain_is_rejected() {
    let urdf = two_link(
        &joint("j1", "revolute", "base", "l1", ""),
        &joint("j2", "revolute", "l1", "tip", r#"<mimic joint="j1"/>"#),
        "",
    );
    let e = load_err(&urdf, "base", "tip");
    assert!(e.contains("joint 'j2'") && e.contains("mimics 'j1'"), "{e}");
}

#[test]
fn missing_mesh_names_link_and_file() {
    let mesh = r#"<collision><geometry><mesh filename="meshes/forearm.stl"/></geometry></collision>"#;
    let urdf = two_link(&joint("j1", "revolute", "base", "l1", ""), &joint("j2", "revolute", "l1", "tip", ""), mesh);
    let e = load_err(&urdf, "base", "tip");
    assert!(e.contains("link 'l1'") && e.contains("meshes/forearm.stl") && e.contains("does not exist"), "{e}");
}

#[test]
fn unusable_limits_are_rejected() {
    let bad = joint("j2", "revolute", "l1", "tip", "").replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
    let e = load_err(&two_link(&joint("j1", "revolute", "base", "l1", ""), &bad, ""), "base", "tip");
    assert!(e.contains("joint 'j2'") && e.contains("lower 1"), "{e}");
    let bad = joint("j1", "revolute", "base", "l1", "").replace(r#"velocity="1""#, r#"velocity="0""#);
    let e = load_err(&two_link(&bad, &joint("j2", "revolute", "l1", "tip", ""), ""), "base", "tip");
    assert!(e.contains("joint 'j1'") && e.contains("velocity limit 0"), "{e}");
}

#[test]
fn config_keys_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.urdf"), good()).unwrap();
    let cfg = dir.path().join("robot.toml");
    std::fs::write(
        &cfg,
        "name = \"arm\"\nurdf = \"arm.urdf\"\nbase_link = \"base\"\nee_link = \"tip\"\nworkspace_z = [0.9, -0.1]\n",
    )
    .unwrap();
    let e = load_robot(cfg.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("robot.toml") && e.contains("workspace_z"), "{e}");
    std::fs::write(&cfg, "name = \"arm\"\nurdf = \"arm.urdf\"\nbase_link = \"base\"\nee_link = \"tip\"\nworkspace_z = [-0.1, 0.9]\nee_lnk = 1\n").unwrap();
    let e = load_robot(cfg.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("ee_lnk"), "{e}");
    std::fs::write(&cfg, "name = \"arm\"\nurdf = \"arm.urdf\"\nbase_link = \"base\"\nee_link = \"tip\"\nworkspace_z = [-0.1, 0.9]\n[fixed_joints]\nfinger = 0.0\n").unwrap();
    let e = load_robot(cfg.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("fixed_joints.finger"), "{e}");
}

#[test]
fn joint_values_are_checked_by_name() {
    let chain = load_robot("panda").unwrap().chain;
    let e = parse_joint_values(&chain, "--q", "0,0").unwrap_err().to_string();
    assert!(e.contains("2 values") && e.contains("7 joints") && e.contains("fer_joint1"), "{e}");
    let e = parse_joint_values(&chain, "--q", "0,0,0,-1,0,1,nan").unwrap_err().to_string();
    assert!(e.contains("fer_joint7") && e.contains("'nan'"), "{e}");
    let e = parse_joint_values(&chain, "--q", "0,0,0,0.5,0,1,0").unwrap_err().to_string();
    assert!(e.contains("fer_joint4") && e.contains("0.5") && e.contains("-3.0718"), "{e}");
    assert!(parse_joint_values(&chain, "--q", "0,0,0,-1,0,1,0").is_ok());
}

#[test]
fn unknown_robot_lists_the_shipped_ones() {
    let e = load_robot("kuka").unwrap_err().to_string();
    assert!(e.contains("kuka") && e.contains("panda, jaco7, jaco6, ur5"), "{e}");
}

#[test]
fn the_binary_reports_errors_without_panicking() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .args(["fk", "--robot", "panda", "--q", "1,2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("error: --q has 2 values") && !stderr.contains("panicked"), "{stderr}");
}

#[test]
fn joints_that_do_not_form_a_tree_are_refused_not_followed_forever() {
    // j2 is its own parent: the walk up from the tip went round it until memory ran out.
    let e = load_err(
        &two_link(&joint("j1", "revolute", "base", "l1", ""), &joint("j2", "revolute", "tip", "tip", ""), ""),
        "base",
        "tip",
    );
    assert!(e.contains("form a cycle") && e.contains("tree"), "{e}");
    // The base hangs below l1, which hangs below the base: the walk down never ended.
    let e = load_err(
        &two_link(&joint("j1", "revolute", "base", "l1", ""), &joint("j2", "fixed", "l1", "base", ""), ""),
        "base",
        "l1",
    );
    assert!(e.contains("reached twice") && e.contains("'base'"), "{e}");
    let e = load_err(
        &two_link(&joint("j1", "revolute", "base", "tip", ""), &joint("j2", "revolute", "l1", "tip", ""), ""),
        "base",
        "tip",
    );
    assert!(e.contains("link 'tip' is the child of two joints, 'j1' and 'j2'"), "{e}");
}
