//! Evaluation episodes as MCAP, for Foxglove: joint states, every link frame as
//! `foxglove.FrameTransforms`, the target as `foxglove.PoseInFrame`, and the errors and reward of
//! each step, from step 0 (the start, before the first command) on. Episodes follow one another
//! in log time (100 steps apart). The file carries the robot's URDF as the attachment
//! `robot_description.urdf` (its link names are the frame ids) and a metadata record `reachrl`
//! (run, robot, task, controller, period, quaternion order: every quaternion is (x, y, z, w)).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::runner::first_episodes;
use crate::backend::EnvBackend;
use crate::env::EnvParams;
use crate::error::Result;
use crate::io::mcap_json::{McapJson, Time};
use crate::kinematics::{link_frames, rotation_angle};
use crate::math::{Iso, Quat, Real};
use crate::robot::Robot;

/// Topic names.
pub const TOPIC_JOINTS: &str = "/joint_states";
/// Link frames.
pub const TOPIC_TF: &str = "/tf";
/// The target pose.
pub const TOPIC_TARGET: &str = "/target_pose";
/// Errors, reward and episode bookkeeping.
pub const TOPIC_STATUS: &str = "/episode_status";

const VEC3: &str =
    r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}}"#;
const QUAT: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}"#;
const TIME: &str = r#"{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}}"#;

fn frame_transforms_schema() -> String {
    format!(
        r#"{{"title":"foxglove.FrameTransforms","type":"object","properties":{{"transforms":{{"type":"array","items":{{"type":"object","properties":{{"timestamp":{TIME},"parent_frame_id":{{"type":"string"}},"child_frame_id":{{"type":"string"}},"translation":{VEC3},"rotation":{QUAT}}}}}}}}}}}"#
    )
}

fn pose_in_frame_schema() -> String {
    format!(
        r#"{{"title":"foxglove.PoseInFrame","type":"object","properties":{{"timestamp":{TIME},"frame_id":{{"type":"string"}},"pose":{{"type":"object","properties":{{"position":{VEC3},"orientation":{QUAT}}}}}}}}}"#
    )
}

fn joint_state_schema() -> String {
    format!(
        r#"{{"title":"reachrl.JointState","type":"object","properties":{{"timestamp":{TIME},"name":{{"type":"array","items":{{"type":"string"}}}},"position":{{"type":"array","items":{{"type":"number"}}}},"velocity":{{"type":"array","items":{{"type":"number"}}}}}}}}"#
    )
}

fn status_schema() -> String {
    format!(
        r#"{{"title":"reachrl.EpisodeStatus","type":"object","properties":{{"timestamp":{TIME},"episode":{{"type":"integer"}},"step":{{"type":"integer"}},"distance_m":{{"type":"number"}},"angle_rad":{{"type":"number"}},"reward":{{"type":"number"}},"done":{{"type":"boolean"}},"collided":{{"type":"boolean"}}}}}}"#
    )
}

#[derive(Serialize)]
struct V3 {
    x: Real,
    y: Real,
    z: Real,
}

#[derive(Serialize)]
struct Q4 {
    x: Real,
    y: Real,
    z: Real,
    w: Real,
}

#[derive(Serialize)]
struct Transform<'a> {
    timestamp: Time,
    parent_frame_id: &'a str,
    child_frame_id: &'a str,
    translation: V3,
    rotation: Q4,
}

#[derive(Serialize)]
struct FrameTransforms<'a> {
    transforms: Vec<Transform<'a>>,
}

#[derive(Serialize)]
struct Pose {
    position: V3,
    orientation: Q4,
}

#[derive(Serialize)]
struct PoseInFrame<'a> {
    timestamp: Time,
    frame_id: &'a str,
    pose: Pose,
}

#[derive(Serialize)]
struct JointState<'a> {
    timestamp: Time,
    name: &'a [String],
    position: &'a [Real],
    velocity: &'a [Real],
}

#[derive(Serialize)]
struct Status {
    timestamp: Time,
    episode: usize,
    step: u32,
    distance_m: Real,
    #[serde(skip_serializing_if = "Option::is_none")]
    angle_rad: Option<Real>,
    reward: Real,
    done: bool,
    collided: bool,
}

/// One recorded step of one episode.
struct Frame {
    q: Vec<Real>,
    qd: Vec<Real>,
    distance: Real,
    angle: Option<Real>,
    reward: Real,
    done: bool,
    collided: bool,
}

/// Messages written per topic.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RecordCounts {
    /// Episodes recorded.
    pub episodes: usize,
    /// Steps recorded (joint states, link frames and status each have one message per step).
    pub steps: usize,
}

/// Runs one episode per environment of `backend` from `starts`/`targets` with actions from
/// `act`, for at most `params.episode_len` steps spaced `params.dt` apart in log time, and
/// writes them to `path` with `robot`'s URDF and the entries `run` (what was recorded: run,
/// controller) in the metadata record.
#[allow(clippy::too_many_arguments)]
pub fn record_episodes(
    backend: &mut dyn EnvBackend,
    robot: &Robot,
    starts: &[u32],
    targets: &[u32],
    params: &EnvParams,
    path: &Path,
    run: BTreeMap<String, String>,
    act: impl FnMut(&[Real], &mut Vec<Real>),
) -> Result<(PathBuf, RecordCounts)> {
    let chain = &robot.chain;
    let n = backend.n_envs();
    let layout = backend.layout();
    let (dof, dim) = (chain.dof(), layout.dim());
    backend.reset_to(starts, targets);
    let (state, _) = backend.snapshot();
    let angle_of = |obs: &[Real]| {
        // dq = (w, x, y, z) closes the observation.
        let d = &obs[dim - 4..];
        rotation_angle(Quat::from_xyzw(d[1], d[2], d[3], d[0]))
    };
    // Step 0: the start, before the first command.
    let start_obs = backend.outputs().obs.clone();
    let target = |e: usize| {
        let p = |k: usize| state.target_pos[k * n + e];
        let q = |k: usize| state.target_quat[k * n + e];
        ([p(0), p(1), p(2)], [q(0), q(1), q(2), q(3)])
    };
    let targets_at_start: Vec<_> = (0..n).map(target).collect();
    let mut episodes: Vec<Vec<Frame>> = start_obs
        .chunks_exact(dim)
        .map(|obs| {
            vec![Frame {
                q: obs[..dof].to_vec(),
                qd: obs[dof..2 * dof].to_vec(),
                distance: layout.distance(obs),
                angle: layout.with_orientation.then(|| angle_of(obs)),
                reward: 0.0,
                done: false,
                collided: false,
            }]
        })
        .collect();
    first_episodes(backend, params.episode_len, act, |s| {
        let (e, o, obs) = (s.env, s.outputs, s.obs);
        episodes[e].push(Frame {
            q: obs[..dof].to_vec(),
            qd: obs[dof..2 * dof].to_vec(),
            distance: if s.ended { o.ends.distance[e] } else { layout.distance(obs) },
            angle: layout.with_orientation.then(|| if s.ended { o.ends.angle[e] } else { angle_of(obs) }),
            reward: o.reward[e],
            done: s.ended,
            collided: o.terminated[e] != 0,
        });
    });
    let mut f = McapJson::create(path)?;
    f.attach("robot_description.urdf", "application/xml", robot.urdf_text.as_bytes())?;
    let mut entries = run;
    entries.extend(
        [
            ("robot", chain.name.clone()),
            ("base_link", chain.base_link.clone()),
            ("ee_link", chain.ee_link.clone()),
            ("joints", chain.joint_names()),
            ("task", format!("{:?}", params.task).to_lowercase()),
            ("dt_s", params.dt.to_string()),
            ("episodes", n.to_string()),
            ("quaternion_order", "xyzw".to_owned()),
            ("step_0", "the start configuration, before the first command".to_owned()),
        ]
        .map(|(k, v)| (k.to_owned(), v)),
    );
    f.metadata("reachrl", entries)?;
    let ch_joints = f.channel(TOPIC_JOINTS, "reachrl.JointState", &joint_state_schema())?;
    let ch_tf = f.channel(TOPIC_TF, "foxglove.FrameTransforms", &frame_transforms_schema())?;
    let ch_target = f.channel(TOPIC_TARGET, "foxglove.PoseInFrame", &pose_in_frame_schema())?;
    let ch_status = f.channel(TOPIC_STATUS, "reachrl.EpisodeStatus", &status_schema())?;
    let names: Vec<String> = chain.joints.iter().map(|j| j.name.clone()).collect();
    let step_ns = (params.dt as f64 * 1e9) as u64;
    let mut t0 = 0u64;
    let mut counts = RecordCounts { episodes: n, steps: 0 };
    let mut frames = vec![Iso::IDENTITY; chain.links.len()];
    for (e, ep) in episodes.iter().enumerate() {
        let (tp, tq) = targets_at_start[e];
        let target = PoseInFrame {
            timestamp: Time::from_nanos(t0),
            frame_id: &chain.base_link,
            pose: Pose {
                position: V3 { x: tp[0], y: tp[1], z: tp[2] },
                orientation: Q4 { x: tq[0], y: tq[1], z: tq[2], w: tq[3] },
            },
        };
        f.write(ch_target, t0, &target)?;
        for (k, fr) in ep.iter().enumerate() {
            let t = t0 + k as u64 * step_ns;
            let ts = Time::from_nanos(t);
            f.write(ch_joints, t, &JointState { timestamp: ts, name: &names, position: &fr.q, velocity: &fr.qd })?;
            link_frames(chain, &fr.q, &mut frames);
            let transforms = chain
                .links
                .iter()
                .zip(&frames)
                .filter(|(l, _)| l.name != chain.base_link)
                .map(|(l, iso)| {
                    let r = Quat::from_mat3a(&iso.matrix3).normalize();
                    Transform {
                        timestamp: ts,
                        parent_frame_id: &chain.base_link,
                        child_frame_id: &l.name,
                        translation: V3 { x: iso.translation.x, y: iso.translation.y, z: iso.translation.z },
                        rotation: Q4 { x: r.x, y: r.y, z: r.z, w: r.w },
                    }
                })
                .collect();
            f.write(ch_tf, t, &FrameTransforms { transforms })?;
            let status = Status {
                timestamp: ts,
                episode: e,
                step: k as u32,
                distance_m: fr.distance,
                angle_rad: fr.angle,
                reward: fr.reward,
                done: fr.done,
                collided: fr.collided,
            };
            f.write(ch_status, t, &status)?;
            counts.steps += 1;
        }
        t0 += (ep.len() as u64 + 100) * step_ns;
    }
    Ok((f.finish()?, counts))
}
