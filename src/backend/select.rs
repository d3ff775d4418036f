//! `--backend cpu|gpu|gpu-software|auto`: which implementation of [`EnvBackend`] runs.

use std::sync::{Arc, OnceLock};

use super::gpu::collision::loop_limit_warning;
use super::gpu::{AdapterChoice, GpuBackend, GpuContext};
use super::{CpuBackend, EnvBackend};
use crate::collision::SphereModel;
use crate::env::EnvParams;
use crate::error::{Error, Result};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// The backend a command runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BackendKind {
    /// The CPU reference, threaded over environments.
    Cpu,
    /// A hardware GPU (Vulkan, Metal or DX12); an error if there is none.
    Gpu,
    /// A software GPU adapter such as Mesa's llvmpipe: the WGSL kernels on the CPU.
    GpuSoftware,
    /// A hardware GPU if one exists, else the CPU.
    Auto,
}

impl BackendKind {
    /// The name as the command line and configs spell it (`gpu-software`).
    pub fn name(self) -> &'static str {
        match self {
            BackendKind::Cpu => "cpu",
            BackendKind::Gpu => "gpu",
            BackendKind::GpuSoftware => "gpu-software",
            BackendKind::Auto => "auto",
        }
    }
}

/// Devices are opened once per process and shared.
fn context(choice: AdapterChoice) -> Result<Arc<GpuContext>> {
    static HARDWARE: OnceLock<std::result::Result<Arc<GpuContext>, String>> = OnceLock::new();
    static SOFTWARE: OnceLock<std::result::Result<Arc<GpuContext>, String>> = OnceLock::new();
    let cell = if choice == AdapterChoice::Software { &SOFTWARE } else { &HARDWARE };
    cell.get_or_init(|| GpuContext::new(choice).map(Arc::new).map_err(|e| e.to_string()))
        .clone()
        .map_err(|message| Error::Gpu { message: message.trim_start_matches("GPU: ").to_owned() })
}

/// The environments [`make_backend`] builds and where they run.
#[derive(Clone)]
pub struct BackendSpec<'a> {
    /// Where the environments run.
    pub kind: BackendKind,
    /// The robot.
    pub chain: &'a Chain,
    /// The task's parameters.
    pub params: EnvParams,
    /// The points starts and targets are drawn from.
    pub workspace: Arc<Workspace>,
    /// The robot's sphere model; required for collision-aware tasks and the damper.
    pub collision: Option<Arc<SphereModel>>,
    /// Environments.
    pub n_envs: usize,
    /// Seed of the environments' random draws.
    pub seed: u32,
    /// Worker threads of the CPU backend (capped to the processors there are).
    pub threads: usize,
}

/// Builds the environments of `spec`; returns them with a description of the device.
pub fn make_backend(spec: BackendSpec<'_>) -> Result<(Box<dyn EnvBackend>, String)> {
    let BackendSpec { kind, chain, params, workspace: ws, collision, n_envs: n, seed, threads } = spec;
    let threads = super::threads::capped(threads);
    if params.needs_spheres() && collision.is_none() {
        let what = if params.collisions {
            "collisions"
        } else if params.damper.on() {
            "the damper"
        } else {
            "env.proximity"
        };
        return Err(Error::InvalidValue {
            what: what.into(),
            value: "on".into(),
            valid: "a robot with a collision model".into(),
        });
    }
    let gpu = |choice| -> Result<(Box<dyn EnvBackend>, String)> {
        let ctx = context(choice)?;
        if let Some(warning) = collision.as_deref().filter(|_| ctx.software).and_then(loop_limit_warning) {
            eprintln!("warning: {warning}");
        }
        let name = format!("gpu: {}", ctx.adapter);
        Ok((Box::new(GpuBackend::new(ctx, chain, params, &ws, collision.as_deref(), n, seed)), name))
    };
    let cpu = || -> (Box<dyn EnvBackend>, String) {
        (
            Box::new(match &collision {
                Some(m) => {
                    CpuBackend::new(chain.clone(), params, ws.clone(), n, seed, threads).with_collisions(m.clone())
                }
                None => CpuBackend::new(chain.clone(), params, ws.clone(), n, seed, threads),
            }),
            format!("cpu: {threads} threads"),
        )
    };
    match kind {
        BackendKind::Cpu => Ok(cpu()),
        BackendKind::Gpu => gpu(AdapterChoice::Hardware),
        BackendKind::GpuSoftware => gpu(AdapterChoice::Software),
        BackendKind::Auto => gpu(AdapterChoice::Hardware).or_else(|_| Ok(cpu())),
    }
}
