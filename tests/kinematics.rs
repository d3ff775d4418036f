//! Kinematics against external references and against finite differences of itself.

use reachrl::kinematics::{forward, jacobian, rotation_error, JointFrames};
use reachrl::math::{Quat, Real};
use reachrl::rng::{unit_f32, KeyedRng};
use reachrl::robot::{load_robot, shipped, Chain};

#[path = "support/reference_robots.rs"]
mod reference_robots;

#[derive(serde::Deserialize)]
struct Reference {
    joint_names: Vec<String>,
    configurations: Vec<Config>,
}

#[derive(serde::Deserialize)]
struct Config {
    name: String,
    q: Vec<f64>,
    position: [f64; 3],
    quaternion_wxyz: [f64; 4],
}

fn reference(robot: &str) -> Reference {
    let path = format!("{}/tests/data/fk_reference/{robot}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn ee_pose(chain: &Chain, q: &[Real]) -> (glam::Vec3A, Quat) {
    let mut f = JointFrames::default();
    let ee = forward(chain, q, &mut f);
    (ee.translation, Quat::from_mat3a(&ee.matrix3).normalize())
}

/// Largest position (m) and rotation (rad) error of `chain` against the reference file.
fn reference_errors(chain: &Chain, r: &Reference) -> (f64, f64) {
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, r.joint_names.iter().map(String::as_str).collect::<Vec<_>>(), "joint order of {}", chain.name);
    let (mut dp, mut dr) = (0.0f64, 0.0f64);
    for c in &r.configurations {
        let q: Vec<Real> = c.q.iter().map(|&v| v as Real).collect();
        let (p, quat) = ee_pose(chain, &q);
        let want_p = glam::DVec3::from_array(c.position);
        let e = (glam::DVec3::new(p.x as f64, p.y as f64, p.z as f64) - want_p).length();
        let [w, x, y, z] = c.quaternion_wxyz;
        let want_q = glam::DQuat::from_xyzw(x, y, z, w).normalize();
        let got_q = glam::DQuat::from_xyzw(quat.x as f64, quat.y as f64, quat.z as f64, quat.w as f64);
        // atan2 form: acos(|dot|) loses all precision near 1 when the inputs are f32.
        let rel = got_q.inverse() * want_q;
        let angle = 2.0 * glam::DVec3::new(rel.x, rel.y, rel.z).length().atan2(rel.w.abs());
        assert!(e.is_finite() && angle.is_finite(), "{}: {}", chain.name, c.name);
        dp = dp.max(e);
        dr = dr.max(angle);
    }
    (dp, dr)
}

#[test]
fn shipped_robots_match_reference_fk() {
    for r in shipped::SHIPPED.iter() {
        let robot = load_robot(r.name).unwrap();
        let (dp, dr) = reference_errors(&robot.chain, &reference(r.name));
        println!("{}: max position error {dp:.2e} m, max rotation error {dr:.2e} rad", r.name);
        assert!(dp < 1e-5, "{}: position error {dp} m", r.name);
        assert!(dr < 1e-4, "{}: rotation error {dr} rad", r.name);
    }
}

/// The upstream descriptions, meshes and all, load as any user URDF would and give the same FK.
#[test]
fn upstream_urdfs_load_with_meshes_and_match_reference() {
    let cases = [
        ("panda", "panda/panda_hand.urdf", "base", "fer_hand_tcp"),
        ("jaco7", "jaco7/jaco7.urdf", "world", "j2s7s300_end_effector"),
        ("jaco6", "jaco6/jaco6.urdf", "world", "j2n6s300_end_effector"),
        ("ur5", "ur5/ur5.urdf", "base_link", "tool0"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (name, urdf, base, ee) in cases {
        let Some(urdf) = reference_robots::file(urdf, &format!("{name}: upstream URDF against the FK reference"))
        else {
            continue;
        };
        let cfg = dir.path().join(format!("{name}.toml"));
        let text = format!(
            "name = \"{name}\"\nurdf = \"{}\"\nbase_link = \"{base}\"\nee_link = \"{ee}\"\nworkspace_z = [-0.1, 0.9]\n",
            urdf.display()
        );
        std::fs::write(&cfg, text).unwrap();
        let robot = load_robot(cfg.to_str().unwrap()).unwrap();
        assert!(robot.collision_meshes().count() > 0, "{name}: meshes resolved");
        assert!(robot.collision_meshes().all(|(_, p)| p.is_file()));
        let (dp, dr) = reference_errors(&robot.chain, &reference(name));
        assert!(dp < 1e-5 && dr < 1e-4, "{name}: {dp} m, {dr} rad");
    }
}

fn random_q(chain: &Chain, rng: &KeyedRng, i: u32) -> Vec<Real> {
    (0..chain.dof())
        .map(|k| {
            let (lo, hi) = chain.sample_range(k);
            // Stay a little inside the limits so ±h stays valid.
            let u = unit_f32(rng.words(i, k as u32, 1)[0]);
            lo + 0.05 + (hi - lo - 0.1) * u
        })
        .collect()
}

#[test]
fn jacobian_equals_central_differences() {
    let rng = KeyedRng { seed: 11 };
    let h: Real = 1e-3;
    for r in shipped::SHIPPED.iter() {
        let chain = load_robot(r.name).unwrap().chain;
        for i in 0..20 {
            let q = random_q(&chain, &rng, i);
            let mut frames = JointFrames::default();
            let ee = forward(&chain, &q, &mut frames);
            let jac = jacobian(&chain, &frames, ee.translation);
            for k in 0..chain.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                let (pp, rp) = ee_pose(&chain, &qp);
                let (pm, rm) = ee_pose(&chain, &qm);
                let lin = (pp - pm) / (2.0 * h);
                let ang = rotation_error(rm, rp) / (2.0 * h);
                assert!(
                    (lin - jac.lin[k]).length() < 2e-3,
                    "{} q#{i} joint {k}: linear {lin:?} vs {:?}",
                    r.name,
                    jac.lin[k]
                );
                assert!(
                    (ang - jac.ang[k]).length() < 2e-3,
                    "{} q#{i} joint {k}: angular {ang:?} vs {:?}",
                    r.name,
                    jac.ang[k]
                );
            }
        }
    }
}
