//! The lockstep rollout: T steps × N environments of act → value → environment step → record,
//! encoded in one submission, with one weight upload before and one readback of the rollout
//! after. It runs the policy kernels (`backend::gpu::policy`) beside any [`LockstepEnv`].

use wgpu::util::DeviceExt;

use super::constants::MAX_LAYERS;
use super::lockstep::LockstepEnv;
use super::policy::{shader, PolicyParams};
use crate::backend::EndedEpisode;
use crate::policy::ActorCritic;

/// The policy kernels and the rollout buffers on the device.
pub struct GpuRollout {
    params: PolicyParams,
    n_steps: usize,
    len: usize,
    weights: wgpu::Buffer,
    rollout: wgpu::Buffer,
    counter: wgpu::Buffer,
    readback: wgpu::Buffer,
    bind: wgpu::BindGroup,
    act: wgpu::ComputePipeline,
    value: wgpu::ComputePipeline,
    record: wgpu::ComputePipeline,
    tick: wgpu::ComputePipeline,
    last_value: wgpu::ComputePipeline,
}

/// One rollout as read back: T steps × N environments, step-major (`x[t * N + env]`), in the
/// layout of the rollout storage buffer.
pub struct RolloutRead {
    data: Vec<f32>,
    params: PolicyParams,
    rows: usize,
}

impl RolloutRead {
    fn slice(&self, offset: u32, len: usize) -> &[f32] {
        &self.data[offset as usize..offset as usize + len]
    }

    /// Observations `(T·N, obs_dim)`.
    pub fn obs(&self) -> &[f32] {
        self.slice(self.params.r_obs, self.rows * self.params.obs_dim as usize)
    }

    /// Sampled actions, before clipping `(T·N, act_dim)`.
    pub fn actions(&self) -> &[f32] {
        self.slice(self.params.r_act, self.rows * self.params.act_dim as usize)
    }

    /// Log-probabilities of the sampled actions `(T·N,)`.
    pub fn log_probs(&self) -> &[f32] {
        self.slice(self.params.r_logp, self.rows)
    }

    /// Value estimates `(T·N,)`.
    pub fn values(&self) -> &[f32] {
        self.slice(self.params.r_value, self.rows)
    }

    /// Rewards, with `γ·V(final obs)` added on truncated steps `(T·N,)`.
    pub fn rewards(&self) -> &[f32] {
        self.slice(self.params.r_reward, self.rows)
    }

    /// 1 where the episode ended after this step `(T·N,)`.
    pub fn dones(&self) -> &[f32] {
        self.slice(self.params.r_done, self.rows)
    }

    /// The critic's values after the last step `(N,)`.
    pub fn last_values(&self) -> &[f32] {
        self.slice(self.params.r_last_value, self.params.n_envs as usize)
    }

    /// Every episode that ended, in step-major order.
    pub fn ends(&self) -> Vec<EndedEpisode> {
        let (p, col) = (&self.params, |offset| self.slice(offset, self.rows));
        let (dist, ret, len) = (col(p.r_end_dist), col(p.r_end_ret), col(p.r_end_len));
        let dones = self.dones();
        (0..self.rows)
            .filter(|&i| dones[i] != 0.0)
            .map(|i| EndedEpisode { distance: dist[i], ret: ret[i], length: len[i] as u32 })
            .collect()
    }
}

impl GpuRollout {
    /// Kernels and buffers for `n_steps`-step rollouts of `env` with networks shaped like `ac`.
    pub fn new(env: &dyn LockstepEnv, ac: &ActorCritic, n_steps: usize, gamma: f32, seed: u32, limits: &[f32]) -> Self {
        let env = env.buffers();
        let d = &env.ctx.device;
        let (n, od, ad) = (env.n_envs, ac.obs_dim, ac.act_dim);
        let rows = n_steps * n;
        let mut next = 0usize;
        let mut take = |len: usize| {
            let o = next;
            next += len;
            o as u32
        };
        let mut widths = [0u32; MAX_LAYERS + 1];
        for (w, s) in widths.iter_mut().zip(&ac.actor.sizes) {
            *w = *s as u32;
        }
        let ep = env.params;
        let params = PolicyParams {
            n_envs: n as u32,
            obs_dim: od as u32,
            act_dim: ad as u32,
            n_layers: ac.actor.layers() as u32,
            seed,
            critic_off: ac.critic_range().start as u32,
            log_std_off: ac.log_std_range().start as u32,
            o_obs: ep.o_obs,
            o_end_obs: ep.o_end_obs,
            o_reward: ep.o_reward,
            u_term: ep.u_term,
            u_trunc: ep.u_trunc,
            o_end_distance: ep.o_end_distance,
            o_end_return: ep.o_end_return,
            u_end_len: ep.u_end_len,
            r_obs: take(rows * od),
            r_act: take(rows * ad),
            r_logp: take(rows),
            r_value: take(rows),
            r_reward: take(rows),
            r_done: take(rows),
            r_end_dist: take(rows),
            r_end_ret: take(rows),
            r_end_len: take(rows),
            r_last_value: take(n),
            gamma,
            widths,
            ..Default::default()
        };
        let len = next;
        let uniform = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("policy params"),
            contents: bytemuck::bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let storage = |label, size: usize, usage| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (4 * size.max(1)) as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        let s = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let weights = storage("weights", ac.params.len(), s);
        let rollout = storage("rollout", len, s);
        let counter = storage("counter", 2, s);
        let readback = storage("rollout readback", len, wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        let limits = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("limits"),
            contents: bytemuck::cast_slice(limits),
            usage: wgpu::BufferUsages::STORAGE,
        });
        use super::Binding::{Read, ReadWrite, Uniform};
        let bgl =
            super::bind_group_layout(d, "policy", &[Uniform, Read, Read, Read, ReadWrite, Read, ReadWrite, ReadWrite]);
        let bind = super::bind_group(
            d,
            "policy",
            &bgl,
            &[&uniform, &weights, env.fs, env.us, env.actions, &limits, &rollout, &counter],
        );
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("policy"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let [act, value, record, tick, last_value] = super::compute_pipelines(
            d,
            "policy.wgsl",
            &shader(),
            Some(&pl),
            ["act", "value", "record", "tick", "last_value"],
        );
        GpuRollout {
            params,
            n_steps,
            len,
            weights,
            rollout,
            counter,
            readback,
            bind,
            act,
            value,
            record,
            tick,
            last_value,
        }
    }

    /// Runs one rollout with weights `params` starting at noise clock `clock`, refreshes the
    /// environment's host mirror and returns what the rollout recorded.
    pub fn collect(&mut self, env: &mut dyn LockstepEnv, params: &[f32], clock: u32) -> RolloutRead {
        let (ctx, n) = (env.buffers().ctx.clone(), env.buffers().n_envs);
        ctx.queue.write_buffer(&self.weights, 0, bytemuck::cast_slice(params));
        ctx.queue.write_buffer(&self.counter, 0, bytemuck::cast_slice(&[0u32, clock]));
        let groups = (n as u32).div_ceil(super::constants::WORKGROUP);
        let mut enc = ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("rollout") });
        {
            let mut pass =
                enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("rollout"), timestamp_writes: None });
            for _ in 0..self.n_steps {
                pass.set_pipeline(&self.act);
                pass.set_bind_group(0, &self.bind, &[]);
                pass.dispatch_workgroups(groups, 1, 1);
                pass.set_pipeline(&self.value);
                pass.dispatch_workgroups(groups, 1, 1);
                env.encode_step(&mut pass);
                pass.set_pipeline(&self.record);
                pass.set_bind_group(0, &self.bind, &[]);
                pass.dispatch_workgroups(groups, 1, 1);
                pass.set_pipeline(&self.tick);
                pass.dispatch_workgroups(1, 1, 1);
            }
            pass.set_pipeline(&self.last_value);
            pass.set_bind_group(0, &self.bind, &[]);
            pass.dispatch_workgroups(groups, 1, 1);
        }
        enc.copy_buffer_to_buffer(&self.rollout, 0, &self.readback, 0, Some((4 * self.len) as u64));
        ctx.queue.submit([enc.finish()]);
        let data: Vec<f32> = super::read_buffer(&ctx, &self.readback);
        env.read_back();
        RolloutRead { data, params: self.params, rows: self.n_steps * n }
    }
}
