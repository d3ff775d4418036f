//! What an exported actor needs beside its weights to be used outside this program: the
//! observation layout, what the action means and the units, as ONNX `metadata_props` (key,
//! value) entries.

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
    pub agent: u8,
    /// Environment steps trained.
    pub env_steps: u64,
    /// Velocity limit of each joint (rad/s, m/s for prismatic joints): the action's bounds.
    pub limits: &'a [f32],
    /// Whether observation normalisation is built into the graph.
    pub normalised: bool,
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
        ("units", "lengths m, angles rad, joint velocities rad/s (m/s for prismatic joints), quaternions (w, x, y, z), positions in the robot's base frame".to_owned()),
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
    m.into_iter().map(|(k, v)| (k.to_owned(), v)).collect()
}
