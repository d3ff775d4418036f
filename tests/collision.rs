//! Self-collision: geometry from URDF elements and mesh files, the exact test on hand-placed
//! shapes, the sphere fit, the allowed-collision matrix and its overrides, the shipped models
//! against the upstream meshes, collision-free workspace sampling, the collision-aware env step,
//! and the errors for bad geometry.

use std::path::Path;
use std::sync::Arc;

use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::collision::agreement::compare;
use reachrl::collision::exact::{links_intersect, Shapes};
use reachrl::collision::fit::{fit_link, FitOptions};
use reachrl::collision::matrix::{compute, MatrixOptions, Reason};
use reachrl::collision::spheres::{collides, Sphere, SphereModel};
use reachrl::collision::{CollisionModel, RobotGeometry};
use reachrl::env::{Control, EnvParams, Task};
use reachrl::kinematics::link_frames;
use reachrl::math::Iso;
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};
use reachrl::Error;

#[path = "support/reference_robots.rs"]
mod reference_robots;

/// A 3-link arm about z, joints 0.3 m apart at height 0.1 m: base (box below the arm's plane),
/// link1 (an upright capsule 0.1 m out), link2 (a sphere 0.2 m out around a short cylinder),
/// link3 (a mesh named by `mesh`).
fn arm_urdf(mesh: &str, box_size: &str) -> String {
    format!(
        r#"<robot name="arm3">
  <link name="base"><collision><origin xyz="0 0 -0.05"/><geometry><box size="{box_size}"/></geometry></collision></link>
  <link name="link1"><collision><origin xyz="0.1 0 0"/><geometry><capsule radius="0.03" length="0.04"/></geometry></collision></link>
  <link name="link2">
    <collision><origin xyz="0.2 0 0"/><geometry><cylinder radius="0.02" length="0.06"/></geometry></collision>
    <collision><origin xyz="0.2 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="link3"><collision><geometry><mesh filename="{mesh}" scale="1 1 1"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
</robot>"#
    )
}

/// An ASCII STL of an axis-aligned box from (x0, -h, -h) to (x1, h, h).
fn box_stl(x0: f32, x1: f32, h: f32) -> String {
    let v =
        |i: usize| [if i & 1 == 0 { x0 } else { x1 }, if i & 2 == 0 { -h } else { h }, if i & 4 == 0 { -h } else { h }];
    let faces = [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],
    ];
    let mut s = String::from("solid box\n");
    for f in faces {
        s += "facet normal 0 0 0\nouter loop\n";
        for i in f {
            let p = v(i);
            s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid box\n"
}

fn write_arm(dir: &Path, mesh_name: &str, mesh_text: &str, box_size: &str) -> String {
    std::fs::write(dir.join(mesh_name), mesh_text).unwrap();
    let urdf = dir.join("arm3.urdf");
    std::fs::write(&urdf, arm_urdf(mesh_name, box_size)).unwrap();
    urdf.display().to_string()
}

#[test]
fn geometry_of_every_primitive_and_a_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write_arm(dir.path(), "tip.stl", &box_stl(0.0, 0.1, 0.02), "0.2 0.2 0.1");
    let robot = load_robot(&urdf).unwrap();
    let (g, outside) = RobotGeometry::from_robot(&robot).unwrap();
    assert!(outside.is_empty());
    let parts: Vec<(&str, usize)> = g.links.iter().map(|l| (l.name.as_str(), l.parts.len())).collect();
    assert_eq!(parts, [("base", 1), ("link1", 1), ("link2", 2), ("link3", 1)]);
    // The mesh hull spans x ∈ [0, 0.1] in link3's frame.
    let v = &g.links[3].parts[0].surface.0;
    let (lo, hi) = v.iter().fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.x), b.max(p.x)));
    assert!(lo.abs() < 1e-6 && (hi - 0.1).abs() < 1e-6, "{lo} {hi}");

    // Folding j2 by θ puts link2's sphere (r 0.05) at (0.3 + 0.2 cos θ, 0.2 sin θ), at
    // d = √(0.08 (1 + cos θ)) from link1's capsule axis (r 0.03): contact when d < 0.08 m.
    let c = &robot.chain;
    let mut frames = vec![Iso::IDENTITY; c.links.len()];
    let (l1, l2) = (&g.links[1], &g.links[2]);
    for (theta, touch) in [(0.0, false), (2.7, false), (2.8, true), (-2.8, true)] {
        link_frames(c, &[0.0, theta, 0.0], &mut frames);
        let d = (0.08 * (1.0 + theta.cos())).sqrt();
        assert_eq!(
            links_intersect(l1, l2, &frames, Shapes::Mesh),
            touch,
            "θ = {theta}: {:.1} mm apart",
            1000.0 * (d - 0.08)
        );
        assert!(!links_intersect(&g.links[0], l2, &frames, Shapes::Mesh), "the base box stays below the arm");
    }
}

/// A base with one box (`size` at `xyz`) and, 0.6 m out along x at height 0.1 m, a link whose
/// mesh is `mesh` (in the link frame).
fn box_and_mesh_urdf(dir: &Path, xyz: &str, size: &str, mesh: &str) -> reachrl::robot::Robot {
    std::fs::write(dir.join("part.stl"), mesh).unwrap();
    let urdf = dir.join("pair.urdf");
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="pair">
  <link name="base"><collision><origin xyz="{xyz}"/><geometry><box size="{size}"/></geometry></collision></link>
  <link name="link1"><collision><geometry><mesh filename="part.stl"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><origin xyz="0.6 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
</robot>"#
        ),
    )
    .unwrap();
    load_robot(urdf.to_str().unwrap()).unwrap()
}

/// Two boxes in one STL: x ∈ [0, 0.05] and x ∈ [0.15, 0.2], |y|, |z| ≤ 0.02 — a concave link
/// whose convex hull fills the gap between them.
fn two_boxes_stl() -> String {
    let body = |s: String| {
        s.lines().filter(|l| !l.starts_with("solid") && !l.starts_with("endsolid")).collect::<Vec<_>>().join("\n")
    };
    format!("solid two\n{}\n{}\nendsolid two\n", body(box_stl(0.0, 0.05, 0.02)), body(box_stl(0.15, 0.2, 0.02)))
}

#[test]
fn the_mesh_test_sees_concavities_and_containment_that_hulls_get_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let touch = |xyz: &str, size: &str| {
        let robot = box_and_mesh_urdf(dir.path(), xyz, size, &two_boxes_stl());
        let (g, _) = RobotGeometry::from_robot(&robot).unwrap();
        assert!(g.links[1].parts[0].solid, "two closed boxes make a closed surface");
        let mut frames = vec![Iso::IDENTITY; robot.chain.links.len()];
        link_frames(&robot.chain, &[0.0], &mut frames);
        (
            links_intersect(&g.links[0], &g.links[1], &frames, Shapes::Mesh),
            links_intersect(&g.links[0], &g.links[1], &frames, Shapes::Hull),
        )
    };
    // A 4 cm cube in the gap (x ∈ [0.68, 0.72] against the boxes' 0.65 and 0.75): only the
    // hull touches it.
    assert_eq!(touch("0.7 0 0.1", "0.04 0.04 0.04"), (false, true));
    // A 3 cm cube wholly inside the first box: no surfaces cross, but it is inside the mesh.
    assert_eq!(touch("0.625 0 0.1", "0.03 0.03 0.03"), (true, true));
    // Crossing the first box's face at x = 0.65.
    assert_eq!(touch("0.66 0 0.1", "0.04 0.01 0.01"), (true, true));
    // Beyond the hull.
    assert_eq!(touch("0.9 0 0.1", "0.04 0.04 0.04"), (false, false));
}

#[test]
fn spheres_fitted_to_a_concave_mesh_stay_out_of_its_gap() {
    let dir = tempfile::tempdir().unwrap();
    let robot = box_and_mesh_urdf(dir.path(), "0 0 -0.05", "0.1 0.1 0.1", &two_boxes_stl());
    let (g, _) = RobotGeometry::from_robot(&robot).unwrap();
    let opts = FitOptions::default();
    let (spheres, quality) = fit_link(&g.links[1], &opts);
    assert!(quality.covered > 0.7, "{quality:?}");
    // Both boxes are covered, and no sphere reaches into the gap x ∈ [0.05, 0.15] by more than
    // the margin.
    assert!(spheres.iter().any(|s| s[0] < 0.05) && spheres.iter().any(|s| s[0] > 0.15));
    for s in &spheres {
        let into_gap = (s[0] + s[3] - 0.05).min(0.15 - (s[0] - s[3]));
        assert!(
            s[0] < 0.05 && s[0] + s[3] <= 0.05 + opts.margin + 1e-4
                || s[0] > 0.15 && s[0] - s[3] >= 0.15 - opts.margin - 1e-4,
            "sphere {s:?} reaches {into_gap} m into the gap"
        );
    }
}

#[test]
fn fitted_spheres_cover_the_link_and_stay_within_the_margin() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write_arm(dir.path(), "tip.stl", &box_stl(0.0, 0.1, 0.02), "0.2 0.2 0.1");
    let robot = load_robot(&urdf).unwrap();
    let (g, _) = RobotGeometry::from_robot(&robot).unwrap();
    let opts = FitOptions::default();
    for link in &g.links {
        let (spheres, quality) = fit_link(link, &opts);
        assert!(!spheres.is_empty() && spheres.len() <= opts.max_spheres);
        // Box corners are the hardest to reach with inner spheres (the base box: 73%).
        assert!(quality.covered > 0.7, "{}: {quality:?}", link.name);
        // Every sphere centre lies inside a part and reaches at most `margin` past the parts:
        // each sphere is within the margin-dilated geometry (checked at its farthest points).
        for s in &spheres {
            let c = glam::Vec3::new(s[0], s[1], s[2]);
            for dir in [glam::Vec3::X, -glam::Vec3::X, glam::Vec3::Y, -glam::Vec3::Y, glam::Vec3::Z, -glam::Vec3::Z] {
                let p = c + dir * s[3];
                let outside = link
                    .parts
                    .iter()
                    .map(|part| {
                        // (parry's solid distance to a triangle mesh is the surface distance.)
                        if part.shape.contains_point(&part.pose, p) {
                            0.0
                        } else {
                            part.shape.distance_to_point(&part.pose, p, false)
                        }
                    })
                    .fold(f32::MAX, f32::min);
                assert!(outside <= opts.margin + 1e-4, "{}: sphere {s:?} reaches {outside} m out", link.name);
            }
        }
    }
}

#[test]
fn matrix_finds_adjacent_never_and_sometimes_pairs() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write_arm(dir.path(), "tip.stl", &box_stl(0.0, 0.1, 0.02), "0.2 0.2 0.1");
    let robot = load_robot(&urdf).unwrap();
    let (g, _) = RobotGeometry::from_robot(&robot).unwrap();
    let allowed = compute(&robot.chain, &g, &MatrixOptions { samples: 4000, ..Default::default() }, &|_| ());
    let reason = |a: &str, b: &str| allowed.iter().find(|p| p.links == [a.to_owned(), b.to_owned()]).map(|p| p.reason);
    assert_eq!(reason("base", "link1"), Some(Reason::Adjacent));
    assert_eq!(reason("link1", "link2"), Some(Reason::Adjacent));
    assert_eq!(reason("link2", "link3"), Some(Reason::Adjacent));
    // link1–link3 can fold onto each other (sometimes), so it stays tested; the base box sits
    // below the plane every link moves in at z = 0.1 ± 0.04 m: never touches link2 or link3.
    assert_eq!(reason("link1", "link3"), None, "{allowed:?}");
    assert_eq!(reason("base", "link2"), Some(Reason::Never));
    assert_eq!(reason("base", "link3"), Some(Reason::Never));
}

#[test]
fn bad_geometry_names_the_link_and_file() {
    let cases: [(&str, &str, &str, &str); 4] = [
        ("tip.stl", "this is not a mesh", "0.2 0.2 0.1", "cannot be read"),
        ("tip.stl", "solid empty\nendsolid empty\n", "0.2 0.2 0.1", "no vertices"),
        ("tip.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "0.2 0.2 0.1", "flat or degenerate"),
        ("tip.stl", &box_stl(0.0, 0.1, 0.02), "0.2 0 0.1", "box size"),
    ];
    for (name, text, box_size, want) in cases {
        let dir = tempfile::tempdir().unwrap();
        let urdf = write_arm(dir.path(), name, text, box_size);
        let robot = load_robot(&urdf).unwrap();
        let err = match RobotGeometry::from_robot(&robot) {
            Err(e) => e,
            Ok(_) => panic!("{name} / box {box_size}: accepted"),
        };
        let msg = err.to_string();
        assert!(matches!(err, Error::BadGeometry { .. }), "{msg}");
        assert!(msg.contains(want), "{msg}");
        let link = if box_size.contains(" 0 ") { "base" } else { "link3" };
        assert!(msg.contains(&format!("link '{link}'")), "{msg}");
        if link == "link3" {
            assert!(msg.contains(name), "{msg}");
        }
    }
    // A missing mesh is refused when the robot loads.
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("arm3.urdf");
    std::fs::write(&urdf, arm_urdf("gone.stl", "0.2 0.2 0.1")).unwrap();
    let msg = load_robot(urdf.to_str().unwrap()).unwrap_err().to_string();
    assert!(msg.contains("link 'link3'") && msg.contains("gone.stl") && msg.contains("does not exist"), "{msg}");
}

#[test]
fn model_fitted_on_the_fly_is_cached_and_config_overrides_apply() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write_arm(dir.path(), "tip.stl", &box_stl(0.0, 0.1, 0.02), "0.2 0.2 0.1");
    let cache = dir.path().join("cache");
    let robot = load_robot(&urdf).unwrap();
    let m = CollisionModel::for_robot(&robot, &cache).unwrap();
    assert!(m.path.starts_with(&cache) && m.path.is_file());
    assert_eq!(m.tested_pairs(&robot), [["link1".to_owned(), "link3".to_owned()]]);
    let again = CollisionModel::for_robot(&robot, &cache).unwrap();
    assert_eq!(again.file, m.file, "read back from the cache");

    // A robot.toml can allow the pair away, force-test a matrix-allowed one, and must name real links.
    let cfg = |extra: &str| {
        let p = dir.path().join("robot.toml");
        let text = format!("name = \"arm3\"\nurdf = \"arm3.urdf\"\nbase_link = \"base\"\nee_link = \"link3\"\nworkspace_z = [-0.5, 0.5]\n\n[collision]\n{extra}\n");
        std::fs::write(&p, text).unwrap();
        load_robot(p.to_str().unwrap()).unwrap()
    };
    let r = cfg(r#"allow = [["link3", "link1"]]"#);
    assert!(CollisionModel::for_robot(&r, &cache).unwrap().tested_pairs(&r).is_empty());
    let r = cfg(r#"check = [["base", "link2"]]"#);
    assert_eq!(CollisionModel::for_robot(&r, &cache).unwrap().tested_pairs(&r).len(), 2);
    let r = cfg(r#"allow = [["link1", "elbow"]]"#);
    let msg = CollisionModel::for_robot(&r, &cache).unwrap_err().to_string();
    assert!(msg.contains("robot.toml") && msg.contains("'elbow'") && msg.contains("link2"), "{msg}");
}

#[test]
fn shipped_models_load_and_match_the_upstream_meshes() {
    for name in ["panda", "jaco7", "jaco6", "ur5"] {
        let robot = load_robot(name).unwrap();
        let model = CollisionModel::for_robot(&robot, Path::new("/nonexistent")).unwrap();
        assert!(model.spheres.groups.len() >= 7 && !model.spheres.pairs.is_empty(), "{name}");
        let upstream = match name {
            "panda" => "panda/panda_hand.urdf".to_owned(),
            _ => format!("{name}/{name}.urdf"),
        };
        let Some(upstream) =
            reference_robots::file(&upstream, &format!("{name}: sphere model against the upstream meshes"))
        else {
            continue;
        };
        let mut exact = robot.clone();
        exact.collision = reachrl::robot::read_collision_elements(&upstream).unwrap();
        let (g, _) = RobotGeometry::from_robot(&exact).unwrap();
        let c = compare(&robot, &g, &model, 5000, 11, &|_| ()).unwrap().total;
        let (missed, false_alarms) = (c.missed_rate(), c.false_alarm_rate());
        eprintln!("{name}: {} exact collisions, missed {missed:.3}, false alarms {false_alarms:.3}", c.exact_colliding);
        assert!(c.exact_colliding > 0);
        // Targets on 100,000 configurations: missed ≤ 1 %, false alarms ≤ 3 % (measured in
        // docs/collision.md); 5000 configurations get some room for their sampling spread.
        let (max_missed, max_false) = (0.02, 0.04);
        assert!(missed <= max_missed && false_alarms <= max_false, "{name}: {missed} {false_alarms}");
    }
}

/// planar2 with a sphere (r 0.05) 0.3 m along link1 and one 0.15 m along link2: the distance
/// |(0.1 + 0.15 cos θ, 0.15 sin θ)| drops below 0.1 m when the elbow folds past θ ≈ 2.42 rad
/// (its limit is 2.6).
fn planar_model() -> (reachrl::robot::Robot, Arc<SphereModel>) {
    let robot = load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let idx = |n: &str| robot.chain.links.iter().position(|l| l.name == n).unwrap() as u32;
    let ball = |x: f32| vec![Sphere { center: [x, 0.0, 0.0], radius: 0.05 }];
    let model =
        SphereModel::new(vec![(idx("link1"), ball(0.3)), (idx("link2"), ball(0.15))], &[[idx("link1"), idx("link2")]]);
    (robot, Arc::new(model))
}

#[test]
fn collision_free_workspace_rejects_colliding_draws() {
    let (robot, model) = planar_model();
    let mut spec = WorkspaceSpec::new([0.0, 0.2]);
    spec.samples = 20_000;
    spec.min_radius = 0.0;
    let free = Workspace::sample(&robot.chain, &spec, Some(&model));
    let all = Workspace::sample(&robot.chain, &spec, None);
    assert!(free.rejected.collision > 0 && all.rejected.collision == 0);
    assert_eq!(
        free.len() as u64 + free.rejected.collision,
        all.len() as u64 + all.rejected.height + all.rejected.base_sphere + all.rejected.behind
            - (free.rejected.height + free.rejected.base_sphere + free.rejected.behind)
    );
    assert!((0..free.len()).all(|i| !collides(&robot.chain, &model, free.joints(i))));
}

#[test]
fn collision_ends_the_episode_with_the_penalty() {
    let (robot, model) = planar_model();
    let mut spec = WorkspaceSpec::new([0.0, 0.2]);
    spec.samples = 5000;
    spec.min_radius = 0.0;
    let ws = Arc::new(Workspace::sample(&robot.chain, &spec, Some(&model)));
    // Start from the free point with the elbow folded furthest, and fold it further at full speed.
    let start = (0..ws.len()).max_by(|&a, &b| ws.joints(a)[1].abs().total_cmp(&ws.joints(b)[1].abs())).unwrap();
    let sign = ws.joints(start)[1].signum();
    let mut p = EnvParams::new(Task::Reach, Control::Pure);
    p.collisions = true;
    let mut env = CpuBackend::new(robot.chain.clone(), p, ws.clone(), 1, 0, 1).with_collisions(model.clone());
    env.reset_to(&[start as u32], &[0]);
    let mut ended = None;
    for t in 1..=200 {
        env.step(&[0.0, sign * 2.0]);
        let o = env.outputs();
        if o.terminated[0] != 0 {
            ended = Some((t, o.reward[0], o.ends.length[0]));
            break;
        }
        assert_eq!(o.truncated[0], 0);
    }
    let (t, reward, length) = ended.expect("folding the elbow must end in a self-collision");
    assert_eq!(length, t);
    // r = exp(−100 d²) − 0.1·|qd|/(1 + d) − 10 ≤ 1 − 10.
    assert!(reward < -8.9, "reward {reward}");
    // Without the collision switch the same motion runs on (the elbow stops at its limit).
    let mut p2 = p;
    p2.collisions = false;
    let mut env = CpuBackend::new(robot.chain.clone(), p2, ws, 1, 0, 1).with_collisions(model);
    env.reset_to(&[start as u32], &[0]);
    for _ in 0..200 {
        env.step(&[0.0, sign * 2.0]);
        assert_eq!(env.outputs().terminated[0], 0);
    }
}

/// The clearance each environment carries lets a step skip the tests of pairs that cannot touch
/// yet; it must never change a result. A backend restored from a snapshot before every step
/// forgets its clearances and tests every pair, so the two must agree step for step: the same
/// terminations, configurations and (with the damper, which reads the near pairs) velocities.
#[test]
fn the_carried_clearance_skips_tests_without_changing_a_result() {
    use reachrl::env::damper::DamperParams;
    use reachrl::rng::KeyedRng;
    for (robot, damper) in [("panda", false), ("ur5", false), ("jaco7", true), ("jaco6", true), ("panda", true)] {
        let r = load_robot(robot).unwrap();
        let model = Arc::new(CollisionModel::for_robot(&r, Path::new("/nonexistent")).unwrap().spheres);
        let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
        spec.samples = 5_000;
        let ws = Arc::new(Workspace::sample(&r.chain, &spec, Some(&model)));
        let mut p = EnvParams::new(Task::Reach, Control::Hybrid);
        p.collisions = true;
        if damper {
            p.damper = DamperParams::AGENT7;
        }
        let n = 48;
        let new = || CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 5, 2).with_collisions(model.clone());
        let (mut carried, mut tested) = (new(), new());
        carried.reset();
        let rng = KeyedRng { seed: 11 };
        let (dof, mut terminations) = (r.chain.dof(), 0);
        for t in 0..300 {
            let (state, obs) = carried.snapshot();
            tested.restore(state, obs);
            // A random direction per environment held for 40 steps, slow and fast: arms drift
            // toward themselves, so the clearances shrink and the skipped tests matter.
            let scale = if t % 80 < 40 { 0.3 } else { 1.5 };
            let a: Vec<f32> = (0..n * dof).map(|i| scale * rng.normals(i as u32, t / 40, 0)[0]).collect();
            carried.step(&a);
            tested.step(&a);
            let what = format!("{robot} (damper {damper}), step {t}");
            assert_eq!(carried.outputs().terminated, tested.outputs().terminated, "{what}: terminations");
            assert_eq!(carried.state().q, tested.state().q, "{what}: configurations");
            assert_eq!(carried.state().qd_pinv, tested.state().qd_pinv, "{what}: base velocities");
            terminations += carried.outputs().terminated.iter().filter(|&&x| x != 0).count();
        }
        eprintln!("{robot} (damper {damper}): {terminations} collision terminations in 300 steps of {n} envs");
        assert!(damper || terminations > 5, "{robot}: the motion should end episodes in collisions");
    }
}
