//! The `#[repr(C)]` mirrors against the WGSL structs as naga lays them out: every member of the
//! kernel's struct, in order, with its offset, size and scalar kind, and the struct's size must
//! be those of the Rust struct of the same name. No adapter is needed.

use naga::{Handle, Module, ScalarKind, Type, TypeInner};

use super::collision::{self, CollisionParams, SphereTable};
use super::env_step::{self, Params};
use super::policy::{self, PolicyParams};

/// Parses and validates a WGSL source.
pub(crate) fn validate(source: &str) -> Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("WGSL does not parse: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("WGSL does not validate: {}", e.emit_to_string(source)));
    module
}

/// One member: name, offset, size (bytes) and the kind of its scalars.
type Member = (String, u32, u32, ScalarKind);

/// The scalar kind of a mirror field's type.
trait Scalar {
    const KIND: ScalarKind;
}

impl Scalar for u32 {
    const KIND: ScalarKind = ScalarKind::Uint;
}

impl Scalar for f32 {
    const KIND: ScalarKind = ScalarKind::Float;
}

impl<T: Scalar, const N: usize> Scalar for [T; N] {
    const KIND: ScalarKind = T::KIND;
}

fn member<T: Scalar>(name: &str, offset: usize, _: &T) -> Member {
    (name.to_owned(), offset as u32, std::mem::size_of::<T>() as u32, T::KIND)
}

/// Asserts that the Rust struct `$ty`, whose fields are listed, mirrors the WGSL struct of the
/// same name in `$source`.
macro_rules! assert_mirror {
    ($source:expr, $ty:ident { $($field:ident),* $(,)? }) => {{
        let v = <$ty as bytemuck::Zeroable>::zeroed();
        let rust = [$(member(stringify!($field), std::mem::offset_of!($ty, $field), &v.$field)),*];
        assert_layout(&$source, stringify!($ty), std::mem::size_of::<$ty>(), &rust);
    }};
}

fn scalar_kind(module: &Module, ty: Handle<Type>) -> ScalarKind {
    match module.types[ty].inner {
        TypeInner::Scalar(s) | TypeInner::Vector { scalar: s, .. } | TypeInner::Matrix { scalar: s, .. } => s.kind,
        TypeInner::Array { base, .. } => scalar_kind(module, base),
        ref t => panic!("a mirrored member of type {t:?}"),
    }
}

fn assert_layout(source: &str, name: &str, size: usize, rust: &[Member]) {
    let module = validate(source);
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("the shader declares no struct {name}"));
    let TypeInner::Struct { ref members, span } = ty.inner else { panic!("{name} is not a struct") };
    let wgsl: Vec<Member> = members
        .iter()
        .map(|m| {
            let size = module.types[m.ty].inner.size(module.to_ctx());
            (m.name.clone().unwrap_or_default(), m.offset, size, scalar_kind(&module, m.ty))
        })
        .collect();
    // Pod structs have no padding: fields left out of the list leave bytes uncounted.
    let listed: u32 = rust.iter().map(|m| m.2).sum();
    assert_eq!(listed as usize, size, "{name}: the listed Rust fields cover {listed} of {size} bytes");
    assert_eq!(rust, &wgsl[..], "{name}: Rust fields (left) against WGSL members (right)");
    assert_eq!(size, span as usize, "{name}: Rust size against WGSL size");
}

#[test]
fn env_step_params() {
    assert_mirror!(
        env_step::shader(),
        Params {
            n_envs,
            dof,
            obs_dim,
            task,
            control,
            episode_len,
            seed,
            n_reset,
            collisions,
            with_pinv,
            with_orientation,
            point_stride,
            dt,
            damping,
            gain,
            success_radius,
            w_pos,
            w_vel,
            w_ori,
            w_coll,
            o_q,
            o_qd,
            o_qd_pinv,
            o_tpos,
            o_tquat,
            o_ep_return,
            o_reward,
            o_end_distance,
            o_end_speed,
            o_end_angle,
            o_end_return,
            o_obs,
            o_end_obs,
            u_t,
            u_clock,
            u_term,
            u_trunc,
            u_end_len,
            n_links,
            n_pairs,
            c_links,
            c_spheres,
            c_groups,
            c_pairs,
            base,
            ns_gain,
            ns_weighting,
            ns_handover,
            action_bound,
            far_error_distance,
            far_error_divisor,
            actuator,
            servo_displacement,
            servo_displacement_carry,
            servo_readback,
            servo_readback_carry,
            with_positions,
            orientation_error,
            damper_influence,
            damper_safety,
            damper_slope,
            c_chunks,
            prox_on,
            prox_observe,
            prox_gradient,
            prox_penalty,
            prox_range,
            _pad1,
        }
    );
}

#[test]
fn policy_params() {
    assert_mirror!(
        policy::shader(),
        PolicyParams {
            n_envs,
            obs_dim,
            act_dim,
            n_layers,
            seed,
            critic_off,
            log_std_off,
            o_obs,
            o_end_obs,
            o_reward,
            u_term,
            u_trunc,
            o_end_distance,
            o_end_return,
            u_end_len,
            r_obs,
            r_act,
            r_logp,
            r_value,
            r_reward,
            r_done,
            r_end_dist,
            r_end_ret,
            r_end_len,
            r_last_value,
            gamma,
            pad0,
            pad1,
            widths,
        }
    );
}

#[test]
fn collision_params_and_sphere_table() {
    assert_mirror!(
        collision::shader(),
        CollisionParams { n, dof, links, spheres, chunks, groups, pairs, n_links, n_pairs, _pad0, _pad1, _pad2 }
    );
    assert_mirror!(collision::shader(), SphereTable { links, spheres, chunks, groups, pairs, n_links, n_pairs });
    assert_mirror!(env_step::shader(), SphereTable { links, spheres, chunks, groups, pairs, n_links, n_pairs });
}
