//! GPU device set-up, split from kernel execution so tests can inject a device: pick an adapter
//! (a hardware GPU for `auto`, Mesa's software rasteriser only when asked for), open the device.

use crate::error::{Error, Result};

/// Which adapters are acceptable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdapterChoice {
    /// A hardware GPU (discrete, integrated or virtual); fail if there is none.
    Hardware,
    /// A software adapter (e.g. llvmpipe) — for tests and machines without a GPU.
    Software,
    /// Hardware if present, else software.
    Any,
}

/// An opened device and its queue, with the adapter's description.
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name, type and backend, for logs.
    pub adapter: String,
    /// Whether the adapter is a software rasteriser on the CPU (e.g. llvmpipe).
    pub software: bool,
}

fn is_hardware(t: wgpu::DeviceType) -> bool {
    matches!(t, wgpu::DeviceType::DiscreteGpu | wgpu::DeviceType::IntegratedGpu | wgpu::DeviceType::VirtualGpu)
}

impl GpuContext {
    /// Opens a device of the given choice, preferring the Vulkan, Metal and DX12 backends.
    pub fn new(choice: AdapterChoice) -> Result<Self> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = wgpu::Backends::PRIMARY;
        let instance = wgpu::Instance::new(desc);
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::PRIMARY));
        let describe = |a: &wgpu::Adapter| {
            let i = a.get_info();
            format!("{} ({:?}, {:?})", i.name, i.device_type, i.backend)
        };
        let found: Vec<String> = adapters.iter().map(describe).collect();
        let hardware = adapters.iter().position(|a| is_hardware(a.get_info().device_type));
        let software = adapters.iter().position(|a| a.get_info().device_type == wgpu::DeviceType::Cpu);
        let pick = match choice {
            AdapterChoice::Hardware => hardware,
            AdapterChoice::Software => software,
            AdapterChoice::Any => hardware.or(software),
        };
        let Some(i) = pick else {
            return Err(Error::Gpu {
                message: format!(
                    "no {} adapter found (adapters: {}); on Linux without a GPU, install Mesa's software Vulkan driver (apt-get install mesa-vulkan-drivers libvulkan1) and use --backend gpu-software",
                    match choice {
                        AdapterChoice::Hardware => "hardware GPU",
                        AdapterChoice::Software => "software",
                        AdapterChoice::Any => "GPU or software",
                    },
                    if found.is_empty() { "none".to_owned() } else { found.join(", ") }
                ),
            });
        };
        let adapter = adapters.into_iter().nth(i).expect("index from the same list");
        let name = describe(&adapter);
        let software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("reachrl"),
            required_limits: wgpu::Limits::default(),
            ..Default::default()
        }))
        .map_err(|e| Error::Gpu { message: format!("opening {name}: {e}") })?;
        Ok(GpuContext { device, queue, adapter: name, software })
    }
}
