//! Rust twin of `shaders/policy.wgsl`: its source, its uniform mirror and the network shapes it
//! runs. The lockstep rollout that drives it is `backend::gpu::rollout`.

use bytemuck::{Pod, Zeroable};

use super::constants::{MAX_LAYERS, MAX_WIDTH};

/// The kernel source: the prelude, then the shared WGSL it uses, then the kernel.
pub fn shader() -> String {
    super::prelude::kernel_source(&[
        include_str!("../../../shaders/rng.wgsl"),
        include_str!("../../../shaders/policy.wgsl"),
    ])
}

/// Refuses networks the kernel cannot hold: wider layers or more of them would be read past
/// the end of its fixed arrays, which wgpu clamps silently into wrong actions.
pub fn check_shape(obs_dim: usize, act_dim: usize, hidden: &[usize]) -> crate::Result<()> {
    let widest = hidden.iter().copied().chain([obs_dim, act_dim]).max().unwrap_or(0);
    if widest > MAX_WIDTH || hidden.len() + 1 > MAX_LAYERS {
        return Err(crate::Error::InvalidValue {
            what: "ppo.hidden".into(),
            value: format!("{hidden:?} (observation {obs_dim}, action {act_dim})"),
            valid: format!(
                "for the GPU rollout, at most {} hidden layers of at most {MAX_WIDTH} units; wider or deeper networks need backend = \"cpu\" or normalize_observations = true",
                MAX_LAYERS - 1
            ),
        });
    }
    Ok(())
}

/// Mirror of the WGSL `PolicyParams` uniform: 28 four-byte fields, then 16 layer widths
/// (offset 112, 16-byte aligned); 176 bytes (checked against the shader by `super::mirror`).
///
/// Its fields are the shader's, under the same names.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct PolicyParams {
    pub n_envs: u32,
    pub obs_dim: u32,
    pub act_dim: u32,
    pub n_layers: u32,
    pub seed: u32,
    pub critic_off: u32,
    pub log_std_off: u32,
    pub o_obs: u32,
    pub o_end_obs: u32,
    pub o_reward: u32,
    pub u_term: u32,
    pub u_trunc: u32,
    pub o_end_distance: u32,
    pub o_end_return: u32,
    pub u_end_len: u32,
    pub r_obs: u32,
    pub r_act: u32,
    pub r_logp: u32,
    pub r_value: u32,
    pub r_reward: u32,
    pub r_done: u32,
    pub r_end_dist: u32,
    pub r_end_ret: u32,
    pub r_end_len: u32,
    pub r_last_value: u32,
    pub gamma: f32,
    pub pad0: u32,
    pub pad1: u32,
    pub widths: [u32; MAX_LAYERS + 1],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_limits() {
        check_shape(25, 7, &[256; 14]).unwrap();
        assert!(check_shape(25, 7, &[257]).is_err());
        assert!(check_shape(25, 7, &[16; 15]).is_err());
    }

    #[test]
    fn shader_validates() {
        super::super::mirror::validate(&shader());
    }
}
