//! [`GpuBackend`]: N environments on a GPU, the batched environment step in a WGSL compute
//! kernel over the same struct-of-arrays layout as the CPU reference. `step` uploads the
//! actions, dispatches one invocation per environment and reads the outputs back; `run_steps`
//! advances many steps with no round trip in between. It lends its buffers to a lockstep
//! rollout through [`LockstepEnv`].

use std::sync::Arc;

use wgpu::util::DeviceExt;

use super::bindings::{bind_group, read_buffer};
use super::collision;
use super::constants;
use super::env_step::{self, chain_table, point_table, Params, Pipelines};
use super::lockstep::{LockstepEnv, StateBuffers};
use super::GpuContext;
use crate::backend::layout::{Column, ColumnMut, EnvState, StepOutputs};
use crate::backend::EnvBackend;
use crate::collision::SphereModel;
use crate::env::{EnvParams, ObsLayout};
use crate::math::Real;
use crate::robot::Chain;
use crate::workspace::Workspace;

/// N environments on a GPU.
pub struct GpuBackend {
    ctx: Arc<GpuContext>,
    params: Params,
    layout: ObsLayout,
    n: usize,
    dof: usize,
    fs_len: usize,
    us_len: usize,
    bgl: wgpu::BindGroupLayout,
    pipelines: Pipelines,
    uniform: wgpu::Buffer,
    chain: wgpu::Buffer,
    points: wgpu::Buffer,
    reset_points: wgpu::Buffer,
    actions: wgpu::Buffer,
    fs: wgpu::Buffer,
    us: wgpu::Buffer,
    start_target: wgpu::Buffer,
    read_fs: wgpu::Buffer,
    read_us: wgpu::Buffer,
    bind: wgpu::BindGroup,
    out: StepOutputs,
    state: EnvState,
}

fn storage(device: &wgpu::Device, label: &str, bytes: &[u8], extra: wgpu::BufferUsages) -> wgpu::Buffer {
    // Storage bindings must not be empty.
    let data: &[u8] = if bytes.is_empty() { &[0; 4] } else { bytes };
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: data,
        usage: wgpu::BufferUsages::STORAGE | extra,
    })
}

impl GpuBackend {
    /// `n_envs` environments of `chain` under `params`, resetting from all points of `ws`;
    /// collision-aware tasks test self-collisions with `collision`, and the damper reads it.
    pub fn new(
        ctx: Arc<GpuContext>,
        chain: &Chain,
        params: EnvParams,
        ws: &Workspace,
        collision: Option<&SphereModel>,
        n_envs: usize,
        seed: u32,
    ) -> Self {
        assert!(!params.needs_spheres() || collision.is_some(), "collisions and the damper need a collision model");
        let d = &ctx.device;
        let (mut p, fs_len, us_len) = Params::new(chain, &params, n_envs, seed, ws.len());
        let table = match collision {
            Some(m) => {
                let (table, st) = collision::chain_with_spheres(chain, m);
                (p.n_links, p.n_pairs) = (st.n_links, st.n_pairs);
                (p.c_links, p.c_spheres, p.c_chunks, p.c_groups, p.c_pairs) =
                    (st.links, st.spheres, st.chunks, st.groups, st.pairs);
                table
            }
            None => chain_table(chain),
        };
        let layout = ObsLayout::new(chain.dof(), &params);
        let bgl = env_step::bind_group_layout(d);
        let pipelines = Pipelines::new(d, &bgl);
        let uniform = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&p),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let copy = wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let chain_buf = storage(d, "chain", bytemuck::cast_slice(&table), wgpu::BufferUsages::empty());
        let points = storage(d, "points", bytemuck::cast_slice(&point_table(ws)), wgpu::BufferUsages::empty());
        let all: Vec<u32> = (0..ws.len() as u32).collect();
        let reset_points = storage(d, "reset_points", bytemuck::cast_slice(&all), wgpu::BufferUsages::COPY_DST);
        let actions = storage(d, "actions", &vec![0u8; 4 * n_envs * chain.dof()], copy);
        let fs = storage(d, "fs", &vec![0u8; 4 * fs_len], copy);
        let us = storage(d, "us", &vec![0u8; 4 * us_len], copy);
        let start_target = storage(d, "start_target", &vec![0u8; 8 * n_envs], copy);
        let readback = |label, len: usize| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (4 * len.max(1)) as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let read_fs = readback("read_fs", fs_len);
        let read_us = readback("read_us", us_len);
        let bind = bind_group(
            d,
            "env_step",
            &bgl,
            &[&uniform, &chain_buf, &points, &reset_points, &actions, &fs, &us, &start_target],
        );
        GpuBackend {
            params: p,
            layout,
            n: n_envs,
            dof: chain.dof(),
            fs_len,
            us_len,
            bgl,
            pipelines,
            uniform,
            chain: chain_buf,
            points,
            reset_points,
            actions,
            fs,
            us,
            start_target,
            read_fs,
            read_us,
            bind,
            out: StepOutputs::zeros(n_envs, layout.dim()),
            state: EnvState::zeros(n_envs, chain.dof()),
            ctx,
        }
    }

    fn rebind(&mut self) {
        self.bind = bind_group(
            &self.ctx.device,
            "env_step",
            &self.bgl,
            &[
                &self.uniform,
                &self.chain,
                &self.points,
                &self.reset_points,
                &self.actions,
                &self.fs,
                &self.us,
                &self.start_target,
            ],
        );
    }

    /// Device memory per environment (bytes): the state, output and action buffers; the
    /// workspace tables are shared by all environments and not counted.
    pub fn bytes_per_env(&self) -> usize {
        4 * (self.fs_len + self.us_len + self.n * self.dof + 2 * self.n) / self.n.max(1)
    }

    /// Records one environment step into an open compute pass (for the lockstep rollout).
    fn encode_step(&self, pass: &mut wgpu::ComputePass<'_>) {
        pass.set_pipeline(&self.pipelines.step);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.dispatch_workgroups((self.n as u32).div_ceil(constants::WORKGROUP), 1, 1);
    }

    /// Dispatches `pipeline` `times` times in one submission.
    fn dispatch(&self, pipeline: &wgpu::ComputePipeline, times: u32) {
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("env") });
        {
            let mut pass =
                enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("env"), timestamp_writes: None });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.bind, &[]);
            for _ in 0..times {
                pass.dispatch_workgroups((self.n as u32).div_ceil(constants::WORKGROUP), 1, 1);
            }
        }
        self.ctx.queue.submit([enc.finish()]);
    }

    /// Advances `steps` control steps with zero actions and no readback in between (the
    /// environment-kernel throughput); waits for completion.
    pub fn run_steps(&mut self, steps: u32) {
        self.dispatch(&self.pipelines.step, steps);
        let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
    }

    /// Copies the device state into the host mirrors (`outputs`, `state`).
    pub fn read_back(&mut self) {
        let mut enc =
            self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        enc.copy_buffer_to_buffer(&self.fs, 0, &self.read_fs, 0, Some((4 * self.fs_len) as u64));
        enc.copy_buffer_to_buffer(&self.us, 0, &self.read_us, 0, Some((4 * self.us_len) as u64));
        self.ctx.queue.submit([enc.finish()]);
        let f: Vec<f32> = read_buffer(&self.ctx, &self.read_fs);
        let u: Vec<u32> = read_buffer(&self.ctx, &self.read_us);
        let (p, n, dof, dim) = (&self.params, self.n, self.dof, self.layout.dim());
        let fsl = |o: u32, len: usize| f[o as usize..o as usize + len].to_vec();
        let usl = |o: u32, len: usize| u[o as usize..o as usize + len].to_vec();
        let fields = EnvState::FIELDS.iter().zip(p.state_offsets()).zip(self.state.columns_mut());
        for ((field, o), column) in fields {
            match column {
                ColumnMut::F32(v) => *v = fsl(o, field.len(dof, n)),
                ColumnMut::U32(v) => *v = usl(o, field.len(dof, n)),
            }
        }
        let o = &mut self.out;
        o.obs = fsl(p.o_obs, dim * n);
        o.reward = fsl(p.o_reward, n);
        o.terminated = u[p.u_term as usize..p.u_term as usize + n].iter().map(|&v| v as u8).collect();
        o.truncated = u[p.u_trunc as usize..p.u_trunc as usize + n].iter().map(|&v| v as u8).collect();
        o.ends.distance = fsl(p.o_end_distance, n);
        o.ends.joint_speed = fsl(p.o_end_speed, n);
        o.ends.angle = fsl(p.o_end_angle, n);
        o.ends.ret = fsl(p.o_end_return, n);
        o.ends.length = usl(p.u_end_len, n);
        o.ends.obs = fsl(p.o_end_obs, dim * n);
    }

    /// The current state (host mirror, as of the last readback).
    pub fn state(&self) -> &EnvState {
        &self.state
    }
}

impl LockstepEnv for GpuBackend {
    fn buffers(&self) -> StateBuffers<'_> {
        StateBuffers {
            ctx: &self.ctx,
            params: &self.params,
            n_envs: self.n,
            fs: &self.fs,
            us: &self.us,
            actions: &self.actions,
        }
    }

    fn encode_step(&self, pass: &mut wgpu::ComputePass<'_>) {
        GpuBackend::encode_step(self, pass);
    }

    fn read_back(&mut self) {
        GpuBackend::read_back(self);
    }
}

impl EnvBackend for GpuBackend {
    fn n_envs(&self) -> usize {
        self.n
    }

    fn layout(&self) -> ObsLayout {
        self.layout
    }

    fn set_reset_points(&mut self, indices: &[u32]) {
        assert!(!indices.is_empty(), "reset point set must not be empty");
        self.reset_points =
            storage(&self.ctx.device, "reset_points", bytemuck::cast_slice(indices), wgpu::BufferUsages::COPY_DST);
        self.params.n_reset = indices.len() as u32;
        self.ctx.queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.params));
        self.rebind();
    }

    fn reset(&mut self) {
        self.dispatch(&self.pipelines.reset, 1);
        self.read_back();
    }

    fn reset_to(&mut self, starts: &[u32], targets: &[u32]) {
        assert_eq!(starts.len(), self.n);
        assert_eq!(targets.len(), self.n);
        let st: Vec<u32> = starts.iter().chain(targets).copied().collect();
        self.ctx.queue.write_buffer(&self.start_target, 0, bytemuck::cast_slice(&st));
        self.dispatch(&self.pipelines.reset_to, 1);
        self.read_back();
    }

    fn step(&mut self, actions: &[Real]) {
        if !actions.is_empty() {
            assert_eq!(actions.len(), self.n * self.dof, "actions must be (n_envs, dof)");
            self.ctx.queue.write_buffer(&self.actions, 0, bytemuck::cast_slice(actions));
        }
        self.dispatch(&self.pipelines.step, 1);
        self.read_back();
    }

    fn outputs(&self) -> &StepOutputs {
        &self.out
    }

    fn advance(&mut self, steps: u32) {
        self.run_steps(steps);
        self.read_back();
    }

    fn lockstep(&mut self) -> Option<&mut dyn LockstepEnv> {
        Some(self)
    }

    fn snapshot(&self) -> (EnvState, Vec<Real>) {
        (self.state.clone(), self.out.obs.clone())
    }

    fn restore(&mut self, state: EnvState, obs: Vec<Real>) {
        let p = &self.params;
        let mut f = vec![0.0f32; self.fs_len];
        let mut u = vec![0u32; self.us_len];
        for (o, column) in p.state_offsets().into_iter().zip(state.columns()) {
            let o = o as usize;
            match column {
                Column::F32(v) => f[o..o + v.len()].copy_from_slice(v),
                Column::U32(v) => u[o..o + v.len()].copy_from_slice(v),
            }
        }
        f[p.o_obs as usize..p.o_obs as usize + obs.len()].copy_from_slice(&obs);
        self.ctx.queue.write_buffer(&self.fs, 0, bytemuck::cast_slice(&f));
        self.ctx.queue.write_buffer(&self.us, 0, bytemuck::cast_slice(&u));
        self.read_back();
    }
}
