//! The smaller faults of the second reliability pass: `collision fit`, `ik` and `fk` values
//! that used to pass unchecked, an unknown `REACHRL_CPU_KERNEL`, mimic joints with nothing to
//! follow, open and absurdly large meshes, absurd model files, a mesh path naming a device, a
//! best-agent `eval.json` of another robot or task, and resuming a shipped policy.

use std::path::Path;

use super::common::{cache, planar_variant, reachrl, tiny_sweep, trained, within, Tiny, LIMIT, PLANAR2};

/// Runs the binary with `args`; its exit code and standard error.
fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut c = reachrl(&cache(dir));
    c.args(args);
    let ran = within(c, LIMIT);
    (ran.status.and_then(|s| s.code()), ran.stderr)
}

#[test]
fn collision_fit_refuses_values_that_give_unusable_models() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("model.toml");
    for (flag, value) in [
        ("--margin", "nan"),
        ("--margin", "-0.01"),
        ("--tolerance", "nan"),
        ("--tolerance", "-5"),
        ("--max-spheres", "0"),
        ("--matrix-samples", "0"),
        ("--voxel", "0"),
    ] {
        // `--flag=value`, so clap takes a negative value as the value.
        let arg = format!("{flag}={value}");
        let (code, err) =
            run(dir.path(), &["collision", "fit", "--robot", PLANAR2, "--out", out.to_str().unwrap(), &arg]);
        assert_eq!(code, Some(1), "{flag} {value}: {err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
        assert!(!out.exists());
    }
}

#[test]
fn ik_and_fk_values_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, value) in [("--tol-pos", "nan"), ("--tol-pos", "-1"), ("--damping", "nan"), ("--threads", "0")] {
        let out = dir.path().join("ik.csv");
        let arg = format!("{flag}={value}");
        let (code, err) =
            run(dir.path(), &["ik", "--robot", PLANAR2, "--random", "4", "--out", out.to_str().unwrap(), &arg]);
        assert_eq!(code, Some(1), "{flag} {value}: {err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
    // A continuous joint at 1e39 rad overflowed to an infinite angle and a NaN pose.
    let robot = planar_variant(dir.path(), "", None, "");
    let urdf = robot.join("planar2.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(
        &urdf,
        text.replace(r#"<joint name="shoulder" type="revolute">"#, r#"<joint name="shoulder" type="continuous">"#),
    )
    .unwrap();
    let (code, err) = run(dir.path(), &["fk", "--robot", robot.to_str().unwrap(), "--q", "1e39,0"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("'shoulder'") && err.contains("outside its limits"), "{err}");
}

#[test]
fn an_unknown_cpu_kernel_is_an_error_naming_the_variable() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["avx1024", "nonsense"] {
        let mut c = reachrl(&cache(dir.path()));
        c.env("REACHRL_CPU_KERNEL", name).args(["robot", "--robot", PLANAR2]);
        let ran = within(c, LIMIT);
        assert_eq!(ran.status.and_then(|s| s.code()), Some(1), "{}", ran.stderr);
        assert!(
            ran.stderr.contains("REACHRL_CPU_KERNEL")
                && ran.stderr.contains("scalar")
                && !ran.stderr.contains("panicked")
        );
    }
}

#[test]
fn a_mimic_joint_with_nothing_held_to_follow_is_refused() {
    let mimic = |leader: &str| {
        format!(
            r#"<link name="finger"/>
  <joint name="finger_joint" type="revolute">
    <parent link="link2"/><child link="finger"/><origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="{leader}"/>
  </joint>"#
        )
    };
    for (leader, why) in [("ghost", "not a movable joint"), ("elbow", "a joint of the base→end-effector chain")] {
        let dir = tempfile::tempdir().unwrap();
        let robot = planar_variant(dir.path(), &mimic(leader), None, "");
        let Err(e) = reachrl::robot::load_robot(robot.to_str().unwrap()) else { panic!("{leader}: accepted") };
        let e = e.to_string();
        assert!(
            e.contains("'finger_joint' mimics") && e.contains(why) && e.contains("fixed_joints.finger_joint"),
            "{e}"
        );
        // With a held value it loads.
        let dir = tempfile::tempdir().unwrap();
        let robot = planar_variant(dir.path(), &mimic(leader), None, "[fixed_joints]\nfinger_joint = 0.5");
        reachrl::robot::load_robot(robot.to_str().unwrap()).unwrap();
    }
}

/// An ASCII STL of the box `lo..hi` without its top face (open) or with it.
fn box_stl(lo: [f32; 3], hi: [f32; 3], open: bool) -> String {
    let c = |i: usize| {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    let mut faces = vec![
        [0, 2, 3],
        [0, 3, 1],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    if !open {
        faces.extend([[4, 5, 7], [4, 7, 6]]);
    }
    let mut s = String::from("solid box\n");
    for f in faces {
        s += "facet normal 0 0 0\nouter loop\n";
        for v in f {
            let p = c(v);
            s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid box\n"
}

#[test]
fn an_open_mesh_is_filled_by_its_hull_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let robot = planar_variant(dir.path(), "", Some(r#"<geometry><mesh filename="open.stl"/></geometry>"#), "");
    std::fs::write(robot.join("open.stl"), box_stl([0.0, -0.02, -0.02], [0.3, 0.02, 0.02], true)).unwrap();
    let out = dir.path().join("model.toml");
    let (code, err) = run(
        dir.path(),
        &[
            "collision",
            "fit",
            "--robot",
            robot.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--matrix-samples",
            "200",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("open.stl") && err.contains("is not closed"), "{err}");
    let model =
        reachrl::collision::model_file::ModelFile::parse(&std::fs::read_to_string(&out).unwrap(), &out).unwrap();
    let link2 = model.links.iter().find(|l| l.link == "link2").expect("link2 has spheres");
    // The part (in link2's frame, the cylinder's pose) spans 30 cm: its spheres sit inside it.
    assert!(!link2.spheres.is_empty());
    for s in &link2.spheres {
        assert!(s[3] <= 0.03 && s.iter().all(|v| v.is_finite()), "sphere {s:?} is not inside the 4 cm thick part");
    }
}

#[test]
fn absurd_meshes_and_models_are_refused_with_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    // A 10 cm cube scaled by 5000: 500 m, the size of a mesh in millimetres left unscaled.
    let geometry = r#"<geometry><mesh filename="cube.dae" scale="5000 5000 5000"/></geometry>"#;
    let robot = planar_variant(dir.path(), "", Some(geometry), "");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/collada/seed-cube.dae"),
        robot.join("cube.dae"),
    )
    .unwrap();
    let robot = reachrl::robot::load_robot(robot.to_str().unwrap()).unwrap();
    let e = reachrl::collision::geometry::RobotGeometry::from_robot(&robot).err().expect("refused").to_string();
    assert!(e.contains("cube.dae") && e.contains("scale=\"0.001 0.001 0.001\""), "{e}");
    // The Panda's shipped model with one radius made absurd.
    let shipped =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/panda/collision.toml")).unwrap();
    let parse = |t: &str| reachrl::collision::model_file::ModelFile::parse(t, Path::new("m.toml"));
    parse(&shipped).expect("the shipped model reads");
    let absurd = shipped.replacen("0.07400357]", "1e38]", 1);
    assert_ne!(absurd, shipped);
    let Err(e) = parse(&absurd) else { panic!("a radius of 1e38 m accepted") };
    let e = e.to_string();
    assert!(e.contains("within ±100 m"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_mesh_path_naming_a_device_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let robot = planar_variant(dir.path(), "", Some(r#"<geometry><mesh filename="/dev/zero"/></geometry>"#), "");
    let Err(e) = reachrl::robot::load_robot(robot.to_str().unwrap()) else { panic!("/dev/zero accepted") };
    let e = e.to_string();
    assert!(e.contains("/dev/zero") && e.contains("is not a regular file") && !e.contains("does not exist"), "{e}");
}

#[test]
fn a_best_agent_of_another_robot_or_task_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let best = dir.path().join("best/planar2-reach");
    std::fs::create_dir_all(&best).unwrap();
    let metrics = |sr1: f64| {
        format!(
            r#"{{"episodes": 8, "mae_cm": 1.0, "rmse_cm": 1.0, "sr_1cm": {sr1}, "sr_5cm": 0.5, "mjv": 0.1, "sr_10cm30": null, "sr_5cm10": null, "collision_rate": null}}"#
        )
    };
    for (robot, sr1, why) in [("ur5", 0.5, "it evaluates robot 'ur5'"), ("planar2", 7.0, "sr_1cm = 7")] {
        let eval = format!(
            r#"{{"robot": "{robot}", "run": "x", "env_steps": 1, "policy": {}, "switching": null}}"#,
            metrics(sr1)
        );
        std::fs::write(best.join("eval.json"), eval).unwrap();
        let (code, err) = run(
            dir.path(),
            &[
                "report",
                "--sweep",
                sweep.to_str().unwrap(),
                "--runs-dir",
                dir.path().join("runs").to_str().unwrap(),
                "--best-dir",
                dir.path().join("best").to_str().unwrap(),
            ],
        );
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains("eval.json") && err.contains(why), "{err}");
    }
}

#[test]
fn resuming_a_shipped_policy_says_it_is_not_resumable() {
    let dir = tempfile::tempdir().unwrap();
    let run = trained(Tiny::new(), dir.path(), 1);
    let shipped = dir.path().join("shipped");
    std::fs::create_dir_all(&shipped).unwrap();
    std::fs::copy(run.join("config.toml"), shipped.join("config.toml")).unwrap();
    reachrl::run::checkpoint::ship_policy(&run, &shipped).unwrap();
    let e = reachrl::train::Trainer::resume(&shipped, Some(&cache(dir.path()))).err().expect("refused").to_string();
    assert!(e.contains("shipped policy") && !e.contains("env.safetensors"), "{e}");
}
