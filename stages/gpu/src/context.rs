//! Headless adapter, device and queue, created once and cached.

use spherode_core::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// What a missing adapter tells the user to do about it.
const NO_ADAPTER_HINT: &str =
    "no GPU adapter found; install a Vulkan driver (for a software one: apt-get install mesa-vulkan-drivers)";

/// The shared device: adapter, device and queue plus what is known about them.
///
/// Errors that wgpu reports outside an error scope land in `uncaptured` instead of the
/// default handler (which panics), and a lost device sets `lost`, so later calls fail cleanly.
pub struct GpuContext {
    /// The instance the adapter came from.
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The logical device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name as the driver reports it (lavapipe says "llvmpipe (LLVM ...)").
    pub adapter_name: String,
    /// Backend name (Vulkan, Gl, ...).
    pub backend: String,
    /// True for CPU (software) adapters such as lavapipe.
    pub is_software: bool,
    lost: Arc<AtomicBool>,
    uncaptured: Arc<Mutex<Option<String>>>,
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext")
            .field("adapter_name", &self.adapter_name)
            .field("backend", &self.backend)
            .field("is_software", &self.is_software)
            .finish()
    }
}

impl GpuContext {
    /// True when the device times passes with timestamp queries (the SPH solver then reports
    /// each step's phases apart).
    pub fn has_timestamps(&self) -> bool {
        self.device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// One line for logs and `--version`-style reports: "llvmpipe (Vulkan, software)".
    pub fn describe(&self) -> String {
        let kind = if self.is_software {
            "software"
        } else {
            "hardware"
        };
        format!("{} ({}, {kind})", self.adapter_name, self.backend)
    }

    /// Fails if the device was lost or an error escaped every error scope since the last call.
    pub fn health(&self) -> Result<()> {
        if self.lost.load(Ordering::Acquire) {
            return Err(Error::Gpu(format!(
                "device '{}' was lost",
                self.adapter_name
            )));
        }
        if let Some(msg) = self.uncaptured.lock().map(|mut m| m.take()).unwrap_or(None) {
            return Err(Error::Gpu(msg));
        }
        Ok(())
    }
}

static CONTEXT: OnceLock<std::result::Result<GpuContext, String>> = OnceLock::new();

/// The process-wide GPU context, created on first use. Any adapter is accepted, software
/// (fallback) ones included; without one the error names `mesa-vulkan-drivers`.
pub fn context() -> Result<&'static GpuContext> {
    let ctx = CONTEXT.get_or_init(|| create().map_err(|e| e.to_string()));
    match ctx {
        Ok(c) => {
            c.health()?;
            Ok(c)
        }
        Err(msg) => Err(Error::Gpu(msg.clone())),
    }
}

fn create() -> Result<GpuContext> {
    let enabled = wgpu::Instance::enabled_backend_features();
    if enabled.is_empty() {
        return Err(Error::Gpu(format!(
            "wgpu was built without any backend; {NO_ADAPTER_HINT}"
        )));
    }
    let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    let (instance, adapter) = instance_and_adapter(desc)?;
    let info = adapter.get_info();
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("spherode"),
        // Timestamp queries time the SPH passes apart where the adapter has them.
        required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
        required_limits: adapter.limits(),
        ..Default::default()
    }))
    .map_err(|e| {
        Error::Gpu(format!(
            "requesting a device from '{}' failed: {e}",
            info.name
        ))
    })?;

    let lost = Arc::new(AtomicBool::new(false));
    let lost_flag = lost.clone();
    device.set_device_lost_callback(move |_reason, _msg| {
        lost_flag.store(true, Ordering::Release);
    });
    let uncaptured = Arc::new(Mutex::new(None));
    let sink = uncaptured.clone();
    device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
        if let Ok(mut slot) = sink.lock() {
            slot.get_or_insert_with(|| e.to_string());
        }
    }));
    Ok(GpuContext {
        instance,
        adapter,
        device,
        queue,
        adapter_name: info.name.clone(),
        backend: format!("{:?}", info.backend),
        is_software: info.device_type == wgpu::DeviceType::Cpu,
        lost,
        uncaptured,
    })
}

/// The instance and adapter to use: Vulkan without Wayland presentation first where that
/// matters (see [`vulkan_without_wayland`]), then every other backend `desc` allows.
fn instance_and_adapter(
    mut desc: wgpu::InstanceDescriptor,
) -> Result<(wgpu::Instance, wgpu::Adapter)> {
    if let Some(vulkan) = vulkan_without_wayland(&desc) {
        if let Ok(adapter) = request_adapter(&vulkan) {
            return Ok((vulkan, adapter));
        }
        // Vulkan was tried; asking it again would only repeat the failure (and the probe).
        desc.backends.remove(wgpu::Backends::VULKAN);
    }
    // Instance::new panics only when no backend is compiled in, which `create` checks.
    let instance = wgpu::Instance::new(desc);
    let adapter = request_adapter(&instance)?;
    Ok((instance, adapter))
}

/// A Vulkan-only instance without the `VK_KHR_wayland_surface` extension, when Vulkan is
/// allowed and no Wayland compositor runs; `None` otherwise (or when Vulkan cannot start).
///
/// Mesa's implicit device-select layer takes that extension as a promise to present on
/// Wayland and connects to the compositor while listing devices; on a headless machine
/// libwayland then prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment."
/// to stderr, twice per run, for nothing. Nothing here presents to Wayland (renders go to
/// textures and the viewer's window is X11), so the extension is simply not asked for.
#[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
fn vulkan_without_wayland(desc: &wgpu::InstanceDescriptor) -> Option<wgpu::Instance> {
    use wgpu::hal::vulkan;
    const WAYLAND_SURFACE: &std::ffi::CStr = c"VK_KHR_wayland_surface";
    let wayland_session = std::env::var_os("WAYLAND_DISPLAY").is_some()
        || std::env::var_os("WAYLAND_SOCKET").is_some();
    if wayland_session || !desc.backends.contains(wgpu::Backends::VULKAN) {
        return None;
    }
    let hal_desc = wgpu::hal::InstanceDescriptor {
        name: "spherode",
        flags: desc.flags,
        memory_budget_thresholds: desc.memory_budget_thresholds,
        backend_options: desc.backend_options.clone(),
        telemetry: None,
        display: None,
    };
    let drop_wayland: Box<vulkan::CreateInstanceCallback> = Box::new(|args| {
        args.extensions.retain(|&e| e != WAYLAND_SURFACE);
    });
    // SAFETY: `init_with_callback` asks that the callback turn off nothing the instance
    // relies on. The Wayland surface extension is used only by `create_surface_from_wayland`,
    // which checks the enabled list and fails cleanly without it; no Wayland surface is ever
    // made from this instance. `from_hal` takes a valid instance it then owns.
    let hal =
        unsafe { vulkan::Instance::init_with_callback(&hal_desc, Some(drop_wayland)) }.ok()?;
    Some(unsafe { wgpu::Instance::from_hal::<wgpu::hal::api::Vulkan>(hal) })
}

/// Elsewhere there is no Wayland and no Mesa layer to avoid: the ordinary instance serves.
#[cfg(not(all(unix, not(target_vendor = "apple"), not(target_os = "android"))))]
fn vulkan_without_wayland(_desc: &wgpu::InstanceDescriptor) -> Option<wgpu::Instance> {
    None
}

fn request_adapter(instance: &wgpu::Instance) -> Result<wgpu::Adapter> {
    // Prefer a real GPU, then accept a fallback (software) adapter.
    let preferred = wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    };
    if let Ok(a) = pollster::block_on(instance.request_adapter(&preferred)) {
        return Ok(a);
    }
    let fallback = wgpu::RequestAdapterOptions {
        force_fallback_adapter: true,
        ..Default::default()
    };
    pollster::block_on(instance.request_adapter(&fallback))
        .map_err(|e| Error::Gpu(format!("{NO_ADAPTER_HINT} ({e})")))
}
