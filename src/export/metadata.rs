//! What an exported actor needs beside its weights to be used outside this program: the
//! observation layout, what the action means and the units, as ONNX `metadata_props` (key,
//! value) entries for people, and all of it once more as one machine-readable JSON entry,
//! `contract_json` ([`contract`]), from which a controller can be rebuilt without this program
//! (`python/tests/test_contract.py` does).

use crate::agent::Agent;
use crate::env::params::{Base, OrientationError};
use crate::env::{Control, EnvParams, ObsLayout, Task};
use crate::robot::Chain;

/// The facts of the run an actor came from.
pub struct ActorFacts<'a> {
    /// The run's name.
    pub run: &'a str,
    /// The chain the actor drives.
    pub chain: &'a Chain,
    /// The environment the actor was trained in.
    pub params: &'a EnvParams,
    /// Agent 1–4.
    pub agent: Agent,
    /// Environment steps trained.
    pub env_steps: u64,
    /// Velocity limit of each joint (rad/s, m/s for prismatic joints): the action's bounds.
    pub limits: &'a [f32],
    /// Whether observation normalisation is built into the graph.
    pub normalised: bool,
    /// The radius (m) inside which the switching variant sends no residual (hybrid agents).
    pub switching_radius: Option<f32>,
    /// The operand precision the networks were trained in.
    pub precision: crate::policy::matmul::Precision,
    /// Agent 8's settings where the actor corrects its planned paths (`[env] base = "planner"`).
    pub planner: Option<crate::plan::agent8::PlannerParams>,
}

/// What the contract says of a base of planned paths.
const PLANNED_BASE: &str = "each episode starts on Agent 8's plan (docs/agent8.md): an IK goal nearest the start, restarts from workspace configurations, and a joint path to it free on the sphere model where collisions count; while the arm follows it, qd_pinv in the observation and in the command is the path velocity toward the next waypoint at speed times each joint's limit (the slowest joint setting the pace, within action_bound), and after the last waypoint the base controller below; the program's planner is needed beside the actor";

/// The contract as JSON: robot (links, joints and limits), task, observation layout, action
/// and command rules, base controller and actuator parameters, switching, episode start and
/// quaternion orders, every number as the program uses it.
pub fn contract(f: &ActorFacts) -> serde_json::Value {
    use serde_json::json;
    let p = f.params;
    let layout = ObsLayout::new(f.chain.dof(), p);
    let joints: Vec<_> = f
        .chain
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "type": format!("{:?}", j.kind).to_lowercase(),
                "lower": if j.is_limited() { Some(j.lower) } else { None },
                "upper": if j.is_limited() { Some(j.upper) } else { None },
                "velocity_limit": j.velocity,
            })
        })
        .collect();
    let slices: Vec<_> = layout
        .slices()
        .iter()
        .map(|s| json!({"name": s.name, "start": s.start, "len": s.len, "meaning": s.meaning}))
        .collect();
    let base = match p.base {
        Base::Dls => json!({"kind": "dls"}),
        Base::Nullspace(l) => json!({
            "kind": "nullspace",
            "joint_limits": {
                "gain": l.gain, "weighting": l.weighting, "handover_m": l.handover,
                "rule": "per limited joint: s = clamp((q - mid) / half_range, -1, 1); z = -gain s; w = 1 + weighting 2|s| / max(1 - s^2, 1e-3) where the plain DLS velocity has the sign of s (toward the nearer limit), else 1; qd_pinv = W^-1 J^T (J W^-1 J^T + k^2 I)^-1 (v - J z) + z; plain DLS where |dx| < handover_m; continuous joints: w = 1, z = 0",
            },
        }),
    };
    let damper = p.damper.on().then(|| {
        json!({
            "influence_m": p.damper.influence, "safety_m": p.damper.safety, "gain_per_s": p.damper.gain,
            "sweeps": crate::env::damper::SWEEPS, "max_pairs": crate::env::damper::MAX_CONSTRAINED,
            "needs": "the robot's sphere model (docs/agent7.md)",
        })
    });
    let proximity = (layout.nearest > 0 || layout.with_distance_gradient).then(|| {
        json!({
            "range_m": p.proximity.range,
            "distances": "per tested link pair of the robot's sphere model: the signed distance of its closest sphere pair (docs/collision.md)",
            "d_near": "the smallest distances, ascending, each min(d, range_m) / range_m; 1 where the model has fewer pairs",
            "grad_d": "n . (J_b(w_b) - J_a(w_a)) of the smallest pair (unit normal n between the sphere centres, witness points w) while d < range_m, else 0; ties go to the first pair in the model's order",
        })
    });
    let actuator = match p.actuator {
        crate::env::Actuator::Kinematic => json!({
            "kind": "kinematic",
            "rule": "per joint: v = clamp(qd_cmd, -velocity_limit, velocity_limit); limited joints q' = clamp(q + v dt, lower, upper) and qd' = (q' - q) / dt; continuous joints q' = wrap(q + v dt) to [-pi, pi) and qd' = v",
        }),
        crate::env::Actuator::Servo(s) => json!({
            "kind": "servo",
            "displacement": s.displacement, "displacement_carry": s.displacement_carry,
            "readback": s.readback, "readback_carry": s.readback_carry,
            "rule": "per joint, v the clamped command and r the velocity read back last step: rate = displacement v + displacement_carry r, reading = readback v + readback_carry r; at a position limit the joint stops there and reads back the rate achieved",
        }),
    };
    let control = match p.control {
        Control::Hybrid => "hybrid",
        Control::Pure => "pure",
        Control::Pinv => "pinv",
    };
    let command = match p.control {
        Control::Hybrid => "qd_cmd = bound(qd_pinv + bound(action)), bound(x) = clamp(x, -action_bound, action_bound) where action_bound is set, else x",
        _ => "qd_cmd = bound(action), bound(x) = clamp(x, -action_bound, action_bound) where action_bound is set, else x",
    };
    json!({
        "format": "reachrl-actor/1",
        "run": f.run,
        "agent": f.agent,
        "env_steps": f.env_steps,
        "precision": f.precision,
        "robot": {"name": f.chain.name, "base_link": f.chain.base_link, "ee_link": f.chain.ee_link, "joints": joints},
        "task": match p.task { Task::Reach => "reach", Task::Pose => "pose" },
        "control": control,
        "dt_s": p.dt,
        "episode_len": p.episode_len,
        "success_radius_m": p.success_radius,
        "episode_start": {"qd": 0.0},
        "observation": {
            "dim": layout.dim(),
            "slices": slices,
            "normalisation": if f.normalised { "built into the graph: feed raw observations" } else { "none" },
            "q_continuous": "wrapped to [-pi, pi)",
            "dq": "q_ee * conj(q_target), sign chosen so that w >= 0, written (w, x, y, z)",
            "S": "1 if |dx| < success_radius_m else 0",
            "proximity": proximity,
        },
        "action": {
            "limits": f.limits,
            "clip": "the graph's output `action` is `action_mean` clipped to ±limits",
            "switching_radius_m": f.switching_radius,
            "switching": "evaluation's /Sw rows and the shipped best agents send action = 0 where |dx| < switching_radius_m",
        },
        "command": {"action_bound": (p.action_bound > 0.0).then_some(p.action_bound), "rule": command},
        "base_controller": {
            "base": base,
            "damping": p.damping,
            "gain_per_s": p.gain,
            "task_velocity": match p.task {
                Task::Reach => "v = gain dx, divided by far_error_divisor where far_error_distance > 0 and |dx| > far_error_distance",
                Task::Pose => "v = gain [dx; e_rot], e_rot per orientation_error",
            },
            "far_error_distance_m": p.far_error_distance,
            "far_error_divisor": p.far_error_divisor,
            "orientation_error": match p.orientation_error {
                OrientationError::RotationVector => "rotation vector of q_target * conj(q_ee) (w >= 0): axis times angle",
                OrientationError::Rpy => "roll, pitch, yaw of q_target * conj(q_ee) (KDL GetRPY, R = Rz Ry Rx)",
            },
            "dls": "qd_pinv = J^T (J J^T + damping^2 I)^-1 v, J the 3 x n position (reach) or 6 x n (pose: linear rows, then angular) end-effector Jacobian in the base frame",
            "damper": damper,
            "planned_paths": f.planner.map(|p| json!({
                "restarts": p.restarts, "speed": p.speed, "clearance_m": p.clearance, "rule": PLANNED_BASE,
            })),
        },
        "actuator": actuator,
        "quaternions": {"observation_dq": "wxyz", "targets_and_poses": "xyzw"},
        "units": "lengths m, angles rad, joint velocities rad/s (m/s for prismatic joints), positions in the base link's frame",
    })
}

/// The metadata entries, in a fixed order.
pub fn actor_metadata(f: &ActorFacts) -> Vec<(String, String)> {
    let layout = ObsLayout::new(f.chain.dof(), f.params);
    let joints: Vec<&str> = f.chain.joints.iter().map(|j| j.name.as_str()).collect();
    let observation = layout
        .slices()
        .iter()
        .map(|s| format!("{}[{}:{}] {}", s.name, s.start, s.start + s.len, s.meaning))
        .collect::<Vec<_>>()
        .join("; ");
    let action = match f.params.control {
        Control::Hybrid => "joint velocities (rad/s) to add to the base controller's velocity (observation slice qd_pinv; see base_controller); command qd = qd_pinv + action, clamped to the joint velocity limits, and integrate over dt",
        _ => "joint velocities (rad/s) to command directly, clamped to the joint velocity limits, integrated over dt",
    };
    let task = match f.params.task {
        Task::Reach => "reach (target position)",
        Task::Pose => "pose (target position and orientation)",
    };
    let numbers = |v: &[f32]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    let mut m = vec![
        ("run", f.run.to_owned()),
        ("robot", f.chain.name.clone()),
        ("task", task.to_owned()),
        ("agent", f.agent.to_string()),
        ("env_steps", f.env_steps.to_string()),
        ("joints", joints.join(",")),
        ("observation_dim", layout.dim().to_string()),
        ("observation_layout", observation),
        (
            "observation_normalisation",
            match f.normalised {
                true => "built in: feed raw observations".to_owned(),
                false => "none".to_owned(),
            },
        ),
        ("action", action.to_owned()),
        ("action_limits_rad_per_s", numbers(f.limits)),
        ("outputs", "action_mean: the actor's mean; action: action_mean clipped to the action limits".to_owned()),
        ("dt_s", f.params.dt.to_string()),
        ("success_radius_m", f.params.success_radius.to_string()),
        ("units", "lengths m, angles rad, joint velocities rad/s (m/s for prismatic joints), positions in the robot's base frame; the observation's dq is (w, x, y, z), every other quaternion (targets, poses, MCAP, the Python package) (x, y, z, w)".to_owned()),
    ];
    let p = f.params;
    if p.action_bound > 0.0 {
        let what = if p.control == Control::Hybrid { "the action, then qd_pinv + action," } else { "the action" };
        m.push((
            "command_bound",
            format!("{what} clipped to ±{} rad/s before the joint velocity limits", p.action_bound),
        ));
    }
    if let Some(s) = p.actuator.servo() {
        m.push((
            "actuator",
            format!(
                "position servo (first-order model): per joint, with v the command and r the velocity read back after the previous step (0 at reset), (q' - q)/dt = {} v + {} r, and the velocity read back (observation slice qd, reward) r' = {} v + {} r; at a position limit the joint stops there and reads back the rate it achieved",
                s.displacement, s.displacement_carry, s.readback, s.readback_carry
            ),
        ));
    }
    if f.params.control == Control::Hybrid {
        let rows = match (f.params.task, f.params.orientation_error) {
            (Task::Pose, OrientationError::RotationVector) => " and rotation-vector error (6 rows)",
            (Task::Pose, OrientationError::Rpy) => {
                " and roll-pitch-yaw of the orientation error q_target q_ee^-1 (KDL GetRPY; 6 rows)"
            }
            (Task::Reach, _) if f.params.far_error_distance > 0.0 => {
                " (3 rows), divided by far_error_divisor beyond far_error_distance"
            }
            (Task::Reach, _) => " (3 rows)",
        };
        if f.params.task == Task::Reach && f.params.far_error_distance > 0.0 {
            m.push((
                "base_controller_far_error",
                format!("far_error_distance = {} m, far_error_divisor = {}", p.far_error_distance, p.far_error_divisor),
            ));
        }
        let (k, gain) = (f.params.damping, f.params.gain);
        m.push((
            "base_controller",
            match f.params.base {
                Base::Dls => format!(
                    "damped least squares: qd_pinv = J^T (J J^T + k^2 I)^-1 K e, k = {k} (damping), K = {gain} 1/s (gain), e = position error{rows}"
                ),
                Base::Nullspace(l) => format!(
                    "damped least squares with joint-limit handling (Agent 6): qd_pinv = W^-1 J^T (J W^-1 J^T + k^2 I)^-1 (K e - J z) + z, k = {k}, K = {gain} 1/s, e = position error{rows}; weights W from weighted least norm (weighting {}), z = -{} rad/s times each joint's normalised offset from mid-range; plain DLS within {} m of the target",
                    l.weighting, l.gain, l.handover
                ),
            },
        ));
        let d = f.params.damper;
        if d.on() {
            m.push((
                "base_controller_damper",
                format!(
                    "self-collision velocity damper (Agent 7) after the solve: every tested link pair of the sphere model nearer than {} m is held to d' >= -{} m/s (d - {} m) / ({} m - {} m) by the least-norm change of qd_pinv, cycling {} times over at most {} pairs (docs/agent7.md)",
                    d.influence,
                    d.gain,
                    d.safety,
                    d.influence,
                    d.safety,
                    crate::env::damper::SWEEPS,
                    crate::env::damper::MAX_CONSTRAINED
                ),
            ));
        }
    }
    if let Some(p) = f.planner {
        m.push((
            "base_controller_planned_paths",
            format!("{PLANNED_BASE} restarts = {}, speed = {}", p.restarts, p.speed),
        ));
    }
    m.push(("contract_json", contract(f).to_string()));
    m.into_iter().map(|(k, v)| (k.to_owned(), v)).collect()
}
