//! spherode-gpu: the one wgpu device that compute and rendering share.
//!
//! Creating a wgpu device is slow (hundreds of milliseconds on lavapipe) and every renderer
//! and the compute solver want the same one, so [`context`] creates it once per process and
//! hands out a `'static` reference. Errors never panic: a missing adapter, a validation error,
//! an out-of-memory or a lost device all come back as [`spherode_core::Error::Gpu`].

mod context;
mod readback;
mod scope;
pub mod sph;

pub use context::{context, GpuContext};
pub use readback::{padded_bytes_per_row, read_texture_rgba8};
pub use scope::{block_on, checked, wait_idle};
