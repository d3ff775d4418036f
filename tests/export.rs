//! The exported ONNX actor, run by an independent ONNX runtime (tract), gives the program's own
//! deterministic actions — observation normalisation included.

use std::path::Path;
use std::process::Command;

use reachrl::config::TrainConfig;
use reachrl::rng::KeyedRng;
use reachrl::run::TrainedPolicy;
use reachrl::train::Trainer;
use tract_onnx::prelude::*;

const CONFIG: &str = r#"
name = "export"
robot = "ROBOT"
task = "pose"
agent = 3
total_steps = 1600
threads = 1
# The ONNX graph is the fp32 actor; a bf16 forward pass (the default where AMX tiles are)
# differs from it by ~1e-4.
precision = "fp32"
[env]
episode_len = 50
[ppo]
n_envs = 16
n_steps = 50
batch_size = 200
epochs = 2
normalize_observations = true
[workspace]
samples = 5000
[eval]
episodes = 20
"#;

#[test]
fn onnx_actor_matches_the_programs_forward_pass() {
    let dir = tempfile::tempdir().unwrap();
    let robot = format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"));
    let cfg = TrainConfig::parse(&CONFIG.replace("ROBOT", &robot), Path::new("export.toml")).unwrap();
    let cache = dir.path().join("cache");
    let mut t = Trainer::create(cfg, dir.path(), Some(&cache)).unwrap();
    t.run(None, false).unwrap();
    let run = dir.path().join("export");
    let onnx = dir.path().join("actor.onnx");
    let out = Command::new(env!("CARGO_BIN_EXE_reachrl"))
        .args(["export", "--checkpoint"])
        .arg(&run)
        .arg("--onnx")
        .arg(&onnx)
        .arg("--cache-dir")
        .arg(&cache)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("observation normalisation built in"));
    assert!(said.contains("  observation_layout:\n    q[0:2] joint positions"), "{said}");
    assert!(!String::from_utf8_lossy(&out.stderr).contains("evaluating"), "nothing is evaluated");

    let t = TrainedPolicy::load(&run).unwrap();
    let (n, dim, dof) = (64usize, t.ac.obs_dim, t.ac.act_dim);
    // Observations around the running mean, wide enough that some normalised entries clip and
    // some actions hit the velocity limits.
    let rng = KeyedRng { seed: 5 };
    let obs: Vec<f32> = (0..n * dim).map(|i| 3.0 * rng.normals(i as u32, 0, 0)[0]).collect();
    let want = t.actions(&obs);

    let model = tract_onnx::onnx().model_for_path(&onnx).unwrap();
    let meta = |key: &str| -> String {
        let t = model.properties.get(&format!("onnx.metadata_props.{key}")).unwrap_or_else(|| panic!("no {key}"));
        t.to_plain_array_view::<String>().unwrap().iter().next().unwrap().clone()
    };
    // planar2, pose, hybrid: q (2), qd (2), dx (3), S (1), qd_pinv (2), dq (4).
    let layout = meta("observation_layout");
    let parts: Vec<&str> = layout.split("; ").map(|p| p.split(' ').next().unwrap()).collect();
    assert_eq!(parts, ["q[0:2]", "qd[2:4]", "dx[4:7]", "S[7:8]", "qd_pinv[8:10]", "dq[10:14]"], "{layout}");
    assert_eq!(meta("observation_dim"), dim.to_string());
    assert!(meta("action").contains("add to the base controller's velocity") && meta("action").contains("rad/s"));
    assert!(meta("units").contains("lengths m, angles rad"));
    let joints: Vec<String> = t.robot.chain.joints.iter().map(|j| j.name.clone()).collect();
    assert_eq!(meta("joints"), joints.join(","));
    let limits: Vec<f32> = meta("action_limits_rad_per_s").split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(limits, t.robot.chain.joints.iter().map(|j| j.velocity).collect::<Vec<_>>());
    assert!(meta("observation_normalisation").starts_with("built in"));
    assert!(meta("base_controller").contains("damped least squares"));
    // The same facts once more, machine-readable.
    let contract: serde_json::Value = serde_json::from_str(&meta("contract_json")).unwrap();
    assert_eq!(contract["observation"]["dim"], dim);
    assert_eq!(contract["robot"]["ee_link"], t.robot.chain.ee_link.as_str());
    assert_eq!(contract["robot"]["joints"][1]["lower"].as_f64().map(|x| x as f32), Some(t.robot.chain.joints[1].lower));
    assert_eq!(contract["observation"]["slices"][4]["name"], "qd_pinv");
    assert_eq!(contract["control"], "hybrid");
    assert_eq!(contract["action"]["switching_radius_m"].as_f64().map(|x| x as f32), Some(t.cfg.eval.switching_radius));
    assert_eq!(contract["quaternions"]["observation_dq"], "wxyz");
    let model = model
        .with_input_fact(0, f32::fact([n, dim]).into())
        .unwrap()
        .into_optimized()
        .unwrap()
        .into_runnable()
        .unwrap();
    let input: Tensor = tract_ndarray::Array2::from_shape_vec((n, dim), obs).unwrap().into();
    let outputs = model.run(tvec!(input.into())).unwrap();
    assert_eq!(outputs.len(), 2);
    let action = outputs[1].to_plain_array_view::<f32>().unwrap();
    assert_eq!(action.shape(), [n, dof]);
    let got: Vec<f32> = action.iter().copied().collect();
    let worst = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    eprintln!("max |Δaction| {worst:.1e} over {n} observations");
    assert!(worst < 1e-5, "ONNX and program differ by {worst}");
    let limit = t.robot.chain.joints.iter().map(|j| j.velocity).fold(f32::MAX, f32::min);
    assert!(got.iter().all(|a| a.abs() <= limit + 1e-6));
    let mean = outputs[0].to_plain_array_view::<f32>().unwrap();
    assert_eq!(mean.shape(), [n, dof]);
}
