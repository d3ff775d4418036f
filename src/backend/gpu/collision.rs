//! Rust twin of `shaders/collision.wgsl` and `shaders/spheres.wgsl`: the collision table the
//! sphere test reads (shared with the env step), the batch test of many configurations and
//! their per-pair distances.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::constants::{CHUNK_FLOATS, GROUP_FLOATS, LINK_FLOATS, MAX_LINKS, PAIR_FLOATS, SPHERE_FLOATS};
use super::device::GpuContext;
use super::env_step::chain_table;
use crate::collision::distance::PAIR_DISTANCE_FLOATS;
use crate::collision::SphereModel;
use crate::robot::Chain;

/// The kernel source: the prelude, then the shared WGSL it uses, then the kernel.
pub fn shader() -> String {
    super::prelude::kernel_source(&[
        include_str!("../../../shaders/frames.wgsl"),
        include_str!("../../../shaders/spheres.wgsl"),
        include_str!("../../../shaders/collision.wgsl"),
    ])
}

/// Offsets (in floats) of the collision table's parts within the kernels' `chain` buffer, and
/// the counts: the WGSL `SphereTable` (checked against the shader by `super::mirror`).
///
/// Its fields are the shader's, under the same names.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct SphereTable {
    pub links: u32,
    pub spheres: u32,
    pub chunks: u32,
    pub groups: u32,
    pub pairs: u32,
    pub n_links: u32,
    pub n_pairs: u32,
}

/// Loop iterations Mesa's llvmpipe runs in one invocation before it ends every loop of that
/// invocation, without an error.
pub const SOFTWARE_LOOP_LIMIT: usize = 65_535;

/// A warning for a software adapter, when the environment step's sphere scans with `model` (two
/// in a step that resets an episode) could pass [`SOFTWARE_LOOP_LIMIT`] if no bound culled
/// anything; `None` when they cannot.
pub fn loop_limit_warning(model: &SphereModel) -> Option<String> {
    let worst = 2 * model.scan_iterations_bound();
    (worst > SOFTWARE_LOOP_LIMIT).then(|| {
        format!(
            "software GPU adapter: a step's sphere scans with this robot's model may take up to {worst} loop iterations if no bound culls any, and llvmpipe ends a kernel's loops after {SOFTWARE_LOOP_LIMIT} without an error; the bounds cull most of them, but an environment deep in contact could be computed wrong. --backend cpu has no such limit"
        )
    })
}

/// The chain table followed by the collision table of `model` (see `shaders/spheres.wgsl`).
pub fn chain_with_spheres(chain: &Chain, model: &SphereModel) -> (Vec<f32>, SphereTable) {
    let mut t = chain_table(chain);
    let links = t.len() as u32;
    for l in &chain.links {
        let m = l.offset.matrix3;
        let mut row = [0.0; LINK_FLOATS];
        row[0] = l.after_joint.map_or(-1.0, |j| j as f32);
        for (k, col) in [m.x_axis, m.y_axis, m.z_axis, l.offset.translation].iter().enumerate() {
            row[1 + 3 * k..4 + 3 * k].copy_from_slice(&col.to_array());
        }
        t.extend(row);
    }
    let spheres = t.len() as u32;
    for s in &model.spheres {
        let row: [f32; SPHERE_FLOATS] = [s.center[0], s.center[1], s.center[2], s.radius];
        t.extend(row);
    }
    // A group's spheres are its chunks' in order.
    let chunks = t.len() as u32;
    for (g, [k0, k1]) in model.groups.iter().zip(&model.group_chunks) {
        let mut first = g.first;
        for c in &model.chunks[*k0 as usize..*k1 as usize] {
            let b = c.bound;
            let row: [f32; CHUNK_FLOATS] =
                [first as f32, c.count as f32, 0.0, 0.0, b.center[0], b.center[1], b.center[2], b.radius];
            t.extend(row);
            first += c.count;
        }
    }
    let groups = t.len() as u32;
    for (g, [k0, k1]) in model.groups.iter().zip(&model.group_chunks) {
        let b = g.bound;
        let row: [f32; GROUP_FLOATS] =
            [g.link as f32, *k0 as f32, (k1 - k0) as f32, 0.0, b.center[0], b.center[1], b.center[2], b.radius];
        t.extend(row);
    }
    let pairs = t.len() as u32;
    for p in &model.pairs {
        let row: [f32; PAIR_FLOATS] = p.map(|g| g as f32);
        t.extend(row);
    }
    let table = SphereTable {
        links,
        spheres,
        chunks,
        groups,
        pairs,
        n_links: chain.links.len() as u32,
        n_pairs: model.pairs.len() as u32,
    };
    (t, table)
}

/// Mirror of the WGSL `CollisionParams` uniform (48 bytes): the configuration count and
/// dof, then the collision table's `SphereTable` fields (checked against the shader by
/// `super::mirror`).
///
/// Its fields are the shader's, under the same names.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct CollisionParams {
    pub n: u32,
    pub dof: u32,
    pub links: u32,
    pub spheres: u32,
    pub chunks: u32,
    pub groups: u32,
    pub pairs: u32,
    pub n_links: u32,
    pub n_pairs: u32,
    pub _pad0: u32,
    pub _pad1: u32,
    pub _pad2: u32,
}

impl CollisionParams {
    /// `n` configurations of `dof` joints against the collision table at `t`.
    pub fn new(n: usize, dof: usize, t: SphereTable) -> Self {
        let SphereTable { links, spheres, chunks, groups, pairs, n_links, n_pairs } = t;
        let (n, dof) = (n as u32, dof as u32);
        CollisionParams { n, dof, links, spheres, chunks, groups, pairs, n_links, n_pairs, ..Default::default() }
    }
}

/// Smallest signed sphere-pair distance of each configuration of `qs` `(n, dof)` (negative:
/// collision), computed on the GPU.
pub fn min_distances(ctx: &Arc<GpuContext>, chain: &Chain, model: &SphereModel, qs: &[f32]) -> Vec<f32> {
    run(ctx, chain, model, qs, "check", [1, 1])
}

/// Every tested pair's distance and witness points for each configuration of `qs` `(n, dof)`,
/// laid out as [`crate::collision::distance::batch_pair_distances`], computed on the GPU.
pub fn pair_distances(ctx: &Arc<GpuContext>, chain: &Chain, model: &SphereModel, qs: &[f32]) -> Vec<f32> {
    run(ctx, chain, model, qs, "distances", [model.pairs.len(), PAIR_DISTANCE_FLOATS])
}

/// Runs the kernel's entry point `entry`: one invocation for each of `items` items of every
/// configuration, each writing `floats`.
fn run(
    ctx: &Arc<GpuContext>,
    chain: &Chain,
    model: &SphereModel,
    qs: &[f32],
    entry: &str,
    shape: [usize; 2],
) -> Vec<f32> {
    let [items, floats] = shape;
    let per = items * floats;
    assert!(chain.links.len() <= MAX_LINKS, "the collision kernel holds {MAX_LINKS} link frames");
    let d = &ctx.device;
    let n = qs.len() / chain.dof();
    let (table, offsets) = chain_with_spheres(chain, model);
    let params = CollisionParams::new(n, chain.dof(), offsets);
    let init = |label, bytes: &[u8], usage| {
        let data: &[u8] = if bytes.is_empty() { &[0; 4] } else { bytes };
        d.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: data, usage })
    };
    let ro = wgpu::BufferUsages::STORAGE;
    let buffers = [
        init("collision params", bytemuck::bytes_of(&params), wgpu::BufferUsages::UNIFORM),
        init("chain and spheres", bytemuck::cast_slice(&table), ro),
        init("qs", bytemuck::cast_slice(qs), ro),
        init("distances", &vec![0u8; 4 * n * per], ro | wgpu::BufferUsages::COPY_SRC),
    ];
    let [pipeline] = super::compute_pipelines(d, "collision.wgsl", &shader(), None, [entry]);
    let layout = pipeline.get_bind_group_layout(0);
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
        .collect();
    let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("collision"),
        layout: &layout,
        entries: &entries,
    });
    let readback = d.create_buffer(&wgpu::BufferDescriptor {
        label: Some("distances readback"),
        size: (4 * (n * per).max(1)) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("collision") });
    {
        let mut pass =
            enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("collision"), timestamp_writes: None });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(((n * items) as u32).div_ceil(super::constants::WORKGROUP), 1, 1);
    }
    enc.copy_buffer_to_buffer(&buffers[3], 0, &readback, 0, Some((4 * n * per) as u64));
    ctx.queue.submit([enc.finish()]);
    super::read_buffer(ctx, &readback)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates() {
        super::super::mirror::validate(&shader());
    }

    fn shipped(arm: &str) -> SphereModel {
        let robot = crate::robot::load_robot(arm).unwrap();
        crate::collision::CollisionModel::for_robot(&robot, std::path::Path::new("/nonexistent")).unwrap().spheres
    }

    /// The UR5's 662 spheres in 87 chunks could pass llvmpipe's loop limit unculled (135,768
    /// iterations per scan); the Panda's 321 in 42 chunks cannot in two scans (20,184 each).
    #[test]
    fn software_adapters_are_warned_of_models_that_could_pass_the_loop_limit() {
        let (ur5, panda) = (shipped("ur5"), shipped("panda"));
        assert!(2 * ur5.scan_iterations_bound() > SOFTWARE_LOOP_LIMIT);
        assert!(2 * panda.scan_iterations_bound() <= SOFTWARE_LOOP_LIMIT);
        assert!(loop_limit_warning(&ur5).is_some_and(|w| w.contains("--backend cpu")));
        assert_eq!(loop_limit_warning(&panda), None);
    }
}
