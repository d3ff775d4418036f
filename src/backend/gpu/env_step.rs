//! Rust twin of `shaders/env_step.wgsl`: the `Params` uniform mirror and the codes of its
//! enumerations, the packing of the chain and workspace tables, the state-buffer layout, and the
//! bind-group layout and pipelines.

use bytemuck::{Pod, Zeroable};

use super::constants::{
    ACTUATOR_KINEMATIC, ACTUATOR_SERVO, BASE_DLS, BASE_NULLSPACE, CONTROL_HYBRID, CONTROL_PINV, CONTROL_PURE,
    JOINT_CONTINUOUS, JOINT_FLOATS, JOINT_KIND, JOINT_LOWER, JOINT_PRISMATIC, JOINT_REVOLUTE, JOINT_UPPER,
    JOINT_VELOCITY, ORIENTATION_ROTATION_VECTOR, ORIENTATION_RPY, TASK_POSE, TASK_REACH,
};
use crate::backend::layout::{with_state_fields, EnvState, Word};
use crate::env::params::{Base, JointLimitParams, OrientationError};
use crate::env::{Actuator, Control, EnvParams, ObsLayout, ServoModel, Task};
use crate::math::MAX_DOF;
use crate::robot::{Chain, JointKind};
use crate::workspace::Workspace;

/// The kernel source: the prelude, then the shared WGSL it uses, then the kernel.
pub fn shader() -> String {
    super::prelude::kernel_source(&[
        include_str!("../../../shaders/rng.wgsl"),
        include_str!("../../../shaders/frames.wgsl"),
        include_str!("../../../shaders/spheres.wgsl"),
        include_str!("../../../shaders/env_step.wgsl"),
    ])
}

/// The chain table's code of a joint kind.
pub fn joint_code(kind: JointKind) -> u32 {
    match kind {
        JointKind::Revolute => JOINT_REVOLUTE,
        JointKind::Continuous => JOINT_CONTINUOUS,
        JointKind::Prismatic => JOINT_PRISMATIC,
    }
}

/// Mirror of the WGSL `Params` uniform: 64 four-byte fields, 256 bytes, no implicit padding
/// (checked against the shader by `super::mirror`).
///
/// Its fields are the shader's, under the same names.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct Params {
    pub n_envs: u32,
    pub dof: u32,
    pub obs_dim: u32,
    pub task: u32,
    pub control: u32,
    pub episode_len: u32,
    pub seed: u32,
    pub n_reset: u32,
    pub collisions: u32,
    pub with_pinv: u32,
    pub with_orientation: u32,
    pub point_stride: u32,
    pub dt: f32,
    pub damping: f32,
    pub gain: f32,
    pub success_radius: f32,
    pub w_pos: f32,
    pub w_vel: f32,
    pub w_ori: f32,
    pub w_coll: f32,
    pub o_q: u32,
    pub o_qd: u32,
    pub o_qd_pinv: u32,
    pub o_tpos: u32,
    pub o_tquat: u32,
    pub o_ep_return: u32,
    pub o_reward: u32,
    pub o_end_distance: u32,
    pub o_end_speed: u32,
    pub o_end_angle: u32,
    pub o_end_return: u32,
    pub o_obs: u32,
    pub o_end_obs: u32,
    pub u_t: u32,
    pub u_clock: u32,
    pub u_term: u32,
    pub u_trunc: u32,
    pub u_end_len: u32,
    pub n_links: u32,
    pub n_pairs: u32,
    pub c_links: u32,
    pub c_spheres: u32,
    pub c_groups: u32,
    pub c_pairs: u32,
    pub base: u32,
    pub ns_gain: f32,
    pub ns_weighting: f32,
    pub ns_handover: f32,
    pub action_bound: f32,
    pub far_error_distance: f32,
    pub far_error_divisor: f32,
    pub actuator: u32,
    pub servo_displacement: f32,
    pub servo_displacement_carry: f32,
    pub servo_readback: f32,
    pub servo_readback_carry: f32,
    pub with_positions: u32,
    pub orientation_error: u32,
    pub damper_influence: f32,
    pub damper_safety: f32,
    pub damper_slope: f32,
    pub c_chunks: u32,
    pub prox_on: u32,
    pub prox_observe: u32,
    pub prox_gradient: u32,
    pub prox_penalty: f32,
    pub prox_range: f32,
    pub _pad1: u32,
}

impl Params {
    /// The uniform for `n` environments of `chain` under `env`, with offsets into the packed
    /// float (`fs`) and integer (`us`) state buffers; returns it with the two buffers' lengths.
    pub fn new(chain: &Chain, env: &EnvParams, n: usize, seed: u32, n_reset: usize) -> (Self, usize, usize) {
        let dof = chain.dof();
        let layout = ObsLayout::new(dof, env);
        let dim = layout.dim();
        let mut next = 0usize;
        let mut take = |len: usize| {
            let o = next;
            next += len;
            o as u32
        };
        let w = &env.reward;
        let limits = match env.base {
            Base::Nullspace(l) => l,
            Base::Dls => JointLimitParams { gain: 0.0, weighting: 0.0, handover: 0.0 },
        };
        let servo = env.actuator.servo().copied().unwrap_or(ServoModel {
            displacement: 0.0,
            displacement_carry: 0.0,
            readback: 0.0,
            readback_carry: 0.0,
        });
        let p = Params {
            n_envs: n as u32,
            dof: dof as u32,
            obs_dim: dim as u32,
            task: match env.task {
                Task::Reach => TASK_REACH,
                Task::Pose => TASK_POSE,
            },
            control: match env.control {
                Control::Pure => CONTROL_PURE,
                Control::Hybrid => CONTROL_HYBRID,
                Control::Pinv => CONTROL_PINV,
            },
            episode_len: env.episode_len,
            seed,
            n_reset: n_reset as u32,
            collisions: env.collisions as u32,
            with_pinv: layout.with_pinv as u32,
            with_orientation: layout.with_orientation as u32,
            point_stride: (dof + 7) as u32,
            dt: env.dt,
            damping: env.damping,
            gain: env.gain,
            success_radius: env.success_radius,
            w_pos: w.position,
            w_vel: w.velocity,
            w_ori: w.orientation,
            w_coll: w.collision,
            base: match env.base {
                Base::Dls => BASE_DLS,
                Base::Nullspace(_) => BASE_NULLSPACE,
            },
            ns_gain: limits.gain,
            ns_weighting: limits.weighting,
            ns_handover: limits.handover,
            action_bound: env.action_bound,
            far_error_distance: env.far_error_distance,
            far_error_divisor: env.far_error_divisor,
            actuator: match env.actuator {
                Actuator::Kinematic => ACTUATOR_KINEMATIC,
                Actuator::Servo(_) => ACTUATOR_SERVO,
            },
            servo_displacement: servo.displacement,
            servo_displacement_carry: servo.displacement_carry,
            servo_readback: servo.readback,
            servo_readback_carry: servo.readback_carry,
            with_positions: layout.with_positions as u32,
            orientation_error: match env.orientation_error {
                OrientationError::RotationVector => ORIENTATION_ROTATION_VECTOR,
                OrientationError::Rpy => ORIENTATION_RPY,
            },
            damper_influence: env.damper.influence,
            damper_safety: env.damper.safety,
            damper_slope: if env.damper.on() { env.damper.slope() } else { 0.0 },
            prox_on: env.proximity.on() as u32,
            prox_observe: env.proximity.observe,
            prox_gradient: env.proximity.gradient as u32,
            prox_penalty: env.proximity.penalty,
            prox_range: env.proximity.range,
            ..Default::default()
        };
        // The state first, each field in its buffer in the table's order, then the outputs.
        let mut p = p;
        let mut next_u = 0usize;
        for (f, o) in EnvState::FIELDS.iter().zip(p.state_offsets_mut()) {
            let len = f.len(dof, n);
            *o = match f.word {
                Word::F32 => take(len),
                Word::U32 => {
                    next_u += len;
                    (next_u - len) as u32
                }
            };
        }
        p.o_reward = take(n);
        p.o_end_distance = take(n);
        p.o_end_speed = take(n);
        p.o_end_angle = take(n);
        p.o_end_return = take(n);
        p.o_obs = take(dim * n);
        p.o_end_obs = take(dim * n);
        let fs_len = next;
        let u = next_u as u32;
        (p.u_term, p.u_trunc, p.u_end_len) = (u, u + n as u32, u + 2 * n as u32);
        (p, fs_len, next_u + 3 * n)
    }
}

/// Declares the offsets of the state's fields in `Params` from the state's table.
macro_rules! declare_state_offsets {
    ($($(#[$doc:meta])* $name:ident: $word:ident [$rows:expr] $gpu:ident),* $(,)?) => {
        impl Params {
            /// Each state field's offset in its buffer, in the order of [`EnvState::FIELDS`].
            pub fn state_offsets(&self) -> Vec<u32> {
                vec![$(self.$gpu),*]
            }

            fn state_offsets_mut(&mut self) -> Vec<&mut u32> {
                vec![$(&mut self.$gpu),*]
            }
        }
    };
}

with_state_fields!(declare_state_offsets);

/// The chain table: per joint origin (rotation columns, translation), kind, limits, velocity;
/// then the end-effector offset at `MAX_DOF * JOINT_FLOATS`.
pub fn chain_table(chain: &Chain) -> Vec<f32> {
    let mut t = vec![0.0; MAX_DOF * JOINT_FLOATS + 12];
    let put = |dst: &mut [f32], iso: &crate::math::Iso| {
        let m = iso.matrix3;
        for (k, col) in [m.x_axis, m.y_axis, m.z_axis, iso.translation].iter().enumerate() {
            dst[3 * k..3 * k + 3].copy_from_slice(&col.to_array());
        }
    };
    for (i, (o, j)) in chain.origins.iter().zip(&chain.joints).enumerate() {
        let row = &mut t[i * JOINT_FLOATS..(i + 1) * JOINT_FLOATS];
        put(row, o);
        row[JOINT_KIND] = joint_code(j.kind) as f32;
        row[JOINT_LOWER] = j.lower;
        row[JOINT_UPPER] = j.upper;
        row[JOINT_VELOCITY] = j.velocity;
    }
    put(&mut t[MAX_DOF * JOINT_FLOATS..], &chain.ee_offset);
    t
}

/// The workspace table: per point q (dof), position (3), quaternion x, y, z, w (4).
pub fn point_table(ws: &Workspace) -> Vec<f32> {
    let mut t = Vec::with_capacity(ws.len() * (ws.dof + 7));
    for i in 0..ws.len() {
        t.extend_from_slice(ws.joints(i));
        t.extend_from_slice(&ws.pos[i]);
        t.extend_from_slice(&ws.quat[i]);
    }
    t
}

/// The bind-group layout: uniform Params, then the storage buffers in binding order.
pub fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    use super::Binding::{Read, ReadWrite, Uniform};
    super::bind_group_layout(device, "env_step", &[Uniform, Read, Read, Read, Read, ReadWrite, ReadWrite, Read])
}

/// The three entry points: `step`, `reset` and `reset_to`.
pub struct Pipelines {
    /// One control step.
    pub step: wgpu::ComputePipeline,
    /// Random restart from the reset points.
    pub reset: wgpu::ComputePipeline,
    /// Restart at explicit (start, target) points.
    pub reset_to: wgpu::ComputePipeline,
}

impl Pipelines {
    /// Compiles the kernel for `layout`.
    pub fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> Self {
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("env_step"),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        });
        let [step, reset, reset_to] =
            super::compute_pipelines(device, "env_step.wgsl", &shader(), Some(&pl), ["step", "reset", "reset_to"]);
        Pipelines { step, reset, reset_to }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates() {
        super::super::mirror::validate(&shader());
    }

    #[test]
    fn every_state_field_and_output_has_its_own_words_in_the_buffers() {
        let chain = crate::robot::load_robot("panda").unwrap().chain;
        let env = EnvParams::new(Task::Pose, Control::Hybrid);
        let (n, dof, dim) = (6, chain.dof(), ObsLayout::new(chain.dof(), &env).dim());
        let (p, fs_len, us_len) = Params::new(&chain, &env, n, 0, 1);
        let mut fs = vec![0u32; fs_len];
        let mut us = vec![0u32; us_len];
        let claim = |buf: &mut Vec<u32>, what: &str, o: u32, len: usize| {
            for w in &mut buf[o as usize..o as usize + len] {
                assert_eq!(*w, 0, "{what} overlaps another range");
                *w = 1;
            }
        };
        for (f, o) in EnvState::FIELDS.iter().zip(p.state_offsets()) {
            let buf = if f.word == Word::F32 { &mut fs } else { &mut us };
            claim(buf, f.name, o, f.len(dof, n));
        }
        for (what, o, len) in [
            ("reward", p.o_reward, n),
            ("end_distance", p.o_end_distance, n),
            ("end_speed", p.o_end_speed, n),
            ("end_angle", p.o_end_angle, n),
            ("end_return", p.o_end_return, n),
            ("obs", p.o_obs, dim * n),
            ("end_obs", p.o_end_obs, dim * n),
        ] {
            claim(&mut fs, what, o, len);
        }
        for (what, o) in [("term", p.u_term), ("trunc", p.u_trunc), ("end_len", p.u_end_len)] {
            claim(&mut us, what, o, n);
        }
        assert!(fs.iter().chain(&us).all(|&w| w == 1), "every word of both buffers is someone's");
        assert_eq!((p.o_q, p.u_t, p.u_clock), (0, 0, n as u32), "the state comes first, in the table's order");
    }
}
