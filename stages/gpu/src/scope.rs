//! Running GPU work so that its failures become errors instead of panics.

use crate::GpuContext;
use spherode_core::{Error, Result};

/// Blocks on a wgpu future (everything here is headless and synchronous).
pub fn block_on<F: std::future::Future>(f: F) -> F::Output {
    pollster::block_on(f)
}

/// Runs `work` inside out-of-memory and validation error scopes and turns whatever they
/// caught into [`Error::Gpu`] prefixed with `what`, so a too-large buffer or a bad pipeline is
/// reported rather than sent to wgpu's panicking default handler.
pub fn checked<T>(
    ctx: &GpuContext,
    what: &str,
    work: impl FnOnce(&wgpu::Device) -> T,
) -> Result<T> {
    ctx.health()?;
    let oom = ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let out = work(&ctx.device);
    let v = block_on(validation.pop());
    let o = block_on(oom.pop());
    if let Some(e) = o {
        return Err(Error::Gpu(format!("{what}: out of GPU memory: {e}")));
    }
    if let Some(e) = v {
        return Err(Error::Gpu(format!("{what}: {e}")));
    }
    ctx.health()?;
    Ok(out)
}

/// Waits for all submitted work; a lost device or a timeout becomes [`Error::Gpu`].
pub fn wait_idle(ctx: &GpuContext) -> Result<()> {
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| Error::Gpu(format!("waiting for the GPU failed: {e}")))?;
    ctx.health()
}
