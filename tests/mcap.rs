//! MCAP output read back with the mcap crate: evaluation episodes (schemas, channels, one
//! message per step and topic from step 0, link frames for every link, the robot description
//! and the run's metadata) and training metrics.

use std::collections::BTreeMap;
use std::sync::Arc;

use reachrl::backend::CpuBackend;
use reachrl::env::{Control, EnvParams, Task};
use reachrl::eval::recording::record_episodes;
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

/// topic → (schema name, message encoding, messages).
type Channels = BTreeMap<String, (String, String, usize)>;

/// The channels and every (topic, decoded message) of an MCAP file.
fn read(path: &std::path::Path) -> (Channels, Vec<(String, serde_json::Value)>) {
    let bytes = std::fs::read(path).unwrap();
    let mut channels = BTreeMap::new();
    let mut messages = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        let _: serde_json::Value = serde_json::from_slice(&schema.data).expect("schemas are JSON");
        let e = channels.entry(m.channel.topic.clone()).or_insert((
            schema.name.clone(),
            m.channel.message_encoding.clone(),
            0,
        ));
        e.2 += 1;
        messages.push((m.channel.topic.clone(), serde_json::from_slice(&m.data).unwrap()));
    }
    (channels, messages)
}

/// The joint vector of workspace point `i` of the test's workspace.
fn env_start(robot: &reachrl::robot::Robot, i: usize) -> Vec<f64> {
    let mut spec = WorkspaceSpec::new([0.0, 0.2]);
    spec.samples = 5000;
    Workspace::sample(&robot.chain, &spec, None).joints(i).iter().map(|&x| x as f64).collect()
}

#[test]
fn evaluation_episodes_read_back() {
    let robot = load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut spec = WorkspaceSpec::new([0.0, 0.2]);
    spec.samples = 5000;
    let ws = Arc::new(Workspace::sample(&robot.chain, &spec, None));
    let mut p = EnvParams::new(Task::Pose, Control::Pinv);
    p.episode_len = 40;
    let mut env = CpuBackend::new(robot.chain.clone(), p, ws, 3, 0, 1);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("episodes.mcap");
    let run = [("controller".to_owned(), "Agent 5 (DLS)".to_owned())].into();
    let (written, counts) =
        record_episodes(&mut env, &robot, &[0, 1, 2], &[3, 4, 5], &p, &path, run, |_, _| {}).unwrap();
    assert_eq!(written, path);
    // Steps 0 (the start) to 40 of each episode.
    assert_eq!((counts.episodes, counts.steps), (3, 123));
    let (channels, messages) = read(&path);
    let ch = |t: &str| channels[t].clone();
    assert_eq!(ch("/joint_states"), ("reachrl.JointState".into(), "json".into(), 123));
    assert_eq!(ch("/tf"), ("foxglove.FrameTransforms".into(), "json".into(), 123));
    assert_eq!(ch("/target_pose"), ("foxglove.PoseInFrame".into(), "json".into(), 3));
    assert_eq!(ch("/episode_status"), ("reachrl.EpisodeStatus".into(), "json".into(), 123));
    let status = &messages.iter().find(|(t, _)| t == "/episode_status").unwrap().1;
    assert_eq!((status["step"].as_u64(), status["reward"].as_f64()), (Some(0), Some(0.0)));
    let js0 = &messages.iter().find(|(t, _)| t == "/joint_states").unwrap().1;
    let start: Vec<f64> = js0["position"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let want: Vec<f64> = env_start(&robot, 0);
    for (a, b) in start.iter().zip(&want) {
        assert!((a - b).abs() < 1e-6, "step 0 is the start configuration: {start:?} vs {want:?}");
    }
    // The robot description and the run's metadata.
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let urdf = summary.attachment_indexes.iter().find(|a| a.name == "robot_description.urdf").expect("URDF");
    let a = mcap::read::attachment(&bytes, urdf).unwrap();
    assert_eq!(a.data.as_ref(), robot.urdf_text.as_bytes());
    let meta = summary.metadata_indexes.iter().find(|m| m.name == "reachrl").expect("metadata");
    let m = mcap::read::metadata(&bytes, meta).unwrap();
    assert_eq!(m.metadata["quaternion_order"], "xyzw");
    assert_eq!(m.metadata["controller"], "Agent 5 (DLS)");
    assert_eq!(m.metadata["robot"], robot.chain.name);
    // Every link but the base has a transform from the base frame; the last step of each
    // episode is marked done (the time limit: no collision).
    let tf = &messages.iter().find(|(t, _)| t == "/tf").unwrap().1;
    let children: Vec<&str> =
        tf["transforms"].as_array().unwrap().iter().map(|t| t["child_frame_id"].as_str().unwrap()).collect();
    assert_eq!(children, ["link1", "link2", "tool"]);
    assert!(tf["transforms"].as_array().unwrap().iter().all(|t| t["parent_frame_id"] == "base"));
    let done: Vec<u64> = messages
        .iter()
        .filter(|(t, m)| t == "/episode_status" && m["done"] == true)
        .map(|(_, m)| m["step"].as_u64().unwrap())
        .collect();
    assert_eq!(done, [40, 40, 40]);
    let js = &messages.iter().find(|(t, _)| t == "/joint_states").unwrap().1;
    assert_eq!(js["name"], serde_json::json!(["shoulder", "elbow"]));
}

#[test]
fn training_metrics_read_back() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("metrics.csv"),
        "iteration,env_steps,episode_return\n1,100,-3.5\n2,200,-2.25\n3,300,nan\n",
    )
    .unwrap();
    let path = reachrl::train::finish::write_metrics_mcap(dir.path()).unwrap();
    let (channels, messages) = read(&path);
    assert_eq!(channels["/train/metrics"], ("reachrl.TrainMetrics".into(), "json".into(), 3));
    assert_eq!(messages[1].1["episode_return"], -2.25);
    assert_eq!(messages[2].1["env_steps"], 300.0);
    assert!(messages[2].1["episode_return"].is_null(), "a NaN is written as null");
}

/// Each iteration is logged at the training time it ended (rollout and update seconds summed),
/// so a Foxglove plot's time axis is the run's own clock.
#[test]
fn training_metrics_are_logged_at_training_time() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("metrics.csv"),
        "iteration,env_steps,rollout_s,update_s\n1,100,1.5,0.5\n2,200,2.0,1.0\n3,300,0.25,0.25\n",
    )
    .unwrap();
    let path = reachrl::train::finish::write_metrics_mcap(dir.path()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let times: Vec<u64> = mcap::MessageStream::new(&bytes).unwrap().map(|m| m.unwrap().log_time).collect();
    assert_eq!(times, [2_000_000_000, 5_000_000_000, 5_500_000_000]);
}
