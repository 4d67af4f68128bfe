//! Headless GPU access: a device and queue without any window or surface, for the `render`
//! command and the tests.

use std::fmt;

/// What [`headless_device`] gives: the device, its queue and which adapter they run on.
pub struct HeadlessGpu {
    /// The instance the adapter came from.
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Name, backend and type of the adapter (llvmpipe on machines without a GPU).
    pub adapter_info: wgpu::AdapterInfo,
}

/// Why no headless device could be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GpuError {
    /// wgpu found no adapter at all (no driver installed).
    NoAdapter {
        /// wgpu's own message.
        detail: String,
    },
    /// An adapter exists but refused to create a device.
    Device {
        /// The adapter's name.
        adapter: String,
        /// wgpu's own message.
        detail: String,
    },
}

/// What a user without a GPU driver must install.
pub const NO_ADAPTER_HINT: &str =
    "no GPU adapter found: install Mesa's software Vulkan driver (apt-get install libvulkan1 mesa-vulkan-drivers)";

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter { detail } => write!(f, "{NO_ADAPTER_HINT} ({detail})"),
            GpuError::Device { adapter, detail } => {
                write!(
                    f,
                    "GPU adapter {adapter} could not create a device: {detail}"
                )
            }
        }
    }
}

impl std::error::Error for GpuError {}

/// Creates a device and queue without a surface. The instance is configured from the
/// environment (`WGPU_BACKEND=vulkan|gl`, `WGPU_ADAPTER_NAME`, …), so a user can pick a
/// backend. Blocks until the device exists.
///
/// # Errors
/// [`GpuError::NoAdapter`] when no adapter exists (its message says which packages to
/// install), [`GpuError::Device`] when the adapter refuses to create a device.
pub fn headless_device() -> Result<HeadlessGpu, GpuError> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
        // No surface: any adapter that can render offscreen will do.
        ..wgpu::RequestAdapterOptions::default()
    }))
    .map_err(|e| GpuError::NoAdapter {
        detail: e.to_string(),
    })?;
    let adapter_info = adapter.get_info();
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("dwa-studio headless"),
        // Whatever the adapter offers, so that large maps fit in one texture where possible.
        required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
        ..wgpu::DeviceDescriptor::default()
    }))
    .map_err(|e| GpuError::Device {
        adapter: adapter_info.name.clone(),
        detail: e.to_string(),
    })?;
    Ok(HeadlessGpu {
        instance,
        adapter,
        device,
        queue,
        adapter_info,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_adapter_message_names_the_packages() {
        let e = GpuError::NoAdapter {
            detail: "No suitable graphics adapter found".into(),
        };
        let text = e.to_string();
        assert!(text.starts_with("no GPU adapter found"));
        assert!(text.contains("apt-get install libvulkan1 mesa-vulkan-drivers"));
    }
}
