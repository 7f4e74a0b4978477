//! A plugin kernel seen as a core [`Kernel`].

use super::call::{call, plugin_error, Handle};
use crate::error::Result;
use crate::stages::Kernel;
use glam::Vec3A;
use spherode_plugin_abi::KernelVTable;
use std::borrow::Cow;
use std::sync::OnceLock;

/// Distances per h probed at creation (and h values), so a kernel that fails or returns
/// non-finite values is refused there rather than in the middle of a run.
const PROBE_POINTS: usize = 65;
const PROBE_H: [f32; 2] = [1.0, 0.025];

/// A kernel living in a plugin.
///
/// [`Kernel::w`] and friends cannot return errors, so creation probes the kernel over its
/// whole support and refuses it if any call fails, panics or gives a non-finite value; the
/// solver then samples it once into a table (`TabulatedKernel` in spherode-sph), so hot
/// loops never call into the plugin. Should a later call fail anyway, the value is NaN (which
/// the solver's blow-up check reports) and the message is kept in [`Self::last_error`].
pub struct ForeignKernel {
    handle: Handle,
    vt: &'static KernelVTable,
    support: f32,
    wgsl: Option<String>,
    error: OnceLock<String>,
}

impl ForeignKernel {
    /// Creates the stage `name` from `vt` with `params`, and probes it.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static KernelVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        // SAFETY: live handle from this vtable.
        let support = unsafe { (vt.support)(handle.ptr) };
        if !(support.is_finite() && support > 0.0) {
            return Err(plugin_error(
                path,
                format!("{name}: support must be positive, got {support}"),
            ));
        }
        // SAFETY: null or a C string living as long as the handle; copied at once.
        let wgsl = unsafe {
            let p = (vt.wgsl)(handle.ptr);
            if p.is_null() {
                None
            } else {
                Some(super::call::c_str(path, p, &format!("{name} wgsl"))?)
            }
        };
        let k = ForeignKernel {
            handle,
            vt,
            support,
            wgsl,
            error: OnceLock::new(),
        };
        k.probe()?;
        Ok(k)
    }

    fn probe(&self) -> Result<()> {
        let mut r = [0f32; PROBE_POINTS];
        let mut v = [[0f32; 3]; PROBE_POINTS];
        let mut out = [0f32; PROBE_POINTS];
        let mut gout = [[0f32; 3]; PROBE_POINTS];
        for h in PROBE_H {
            for (i, (ri, vi)) in r.iter_mut().zip(&mut v).enumerate() {
                *ri = self.support * h * 1.05 * i as f32 / (PROBE_POINTS - 1) as f32;
                let d = *ri / 3f32.sqrt();
                *vi = if i % 2 == 0 {
                    [*ri, 0.0, 0.0]
                } else {
                    [d, -d, d]
                };
            }
            self.try_w_batch(&r, h, &mut out)?;
            self.finite("w", h, &r, out.iter().copied())?;
            self.try_laplacian_batch(&r, h, &mut out)?;
            self.finite("laplacian_w", h, &r, out.iter().copied())?;
            self.try_grad_batch(&v, h, &mut gout)?;
            self.finite("grad_w", h, &r, gout.iter().map(|g| g[0] + g[1] + g[2]))?;
        }
        Ok(())
    }

    fn finite(&self, what: &str, h: f32, r: &[f32], vals: impl Iterator<Item = f32>) -> Result<()> {
        for (ri, x) in r.iter().zip(vals) {
            if !x.is_finite() {
                return Err(plugin_error(
                    &self.handle.path,
                    format!(
                        "{}: {what}(r = {ri}, h = {h}) is not finite ({x})",
                        self.handle.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// W(r[i], h) into `out[i]` in one call across the boundary.
    pub fn try_w_batch(&self, r: &[f32], h: f32, out: &mut [f32]) -> Result<()> {
        self.same_len(r.len(), out.len())?;
        let f = self.vt.w_batch;
        // SAFETY: live handle; both slices hold r.len() elements.
        self.call("w_batch", |e, n| unsafe {
            f(
                self.handle.ptr,
                r.as_ptr(),
                r.len(),
                h,
                out.as_mut_ptr(),
                e,
                n,
            )
        })
    }

    /// ∇W(r[i], h) into `out[i]` in one call.
    pub fn try_grad_batch(&self, r: &[[f32; 3]], h: f32, out: &mut [[f32; 3]]) -> Result<()> {
        self.same_len(r.len(), out.len())?;
        let f = self.vt.grad_batch;
        // SAFETY: as in try_w_batch.
        self.call("grad_batch", |e, n| unsafe {
            f(
                self.handle.ptr,
                r.as_ptr(),
                r.len(),
                h,
                out.as_mut_ptr(),
                e,
                n,
            )
        })
    }

    /// ∇²W(r[i], h) into `out[i]` in one call.
    pub fn try_laplacian_batch(&self, r: &[f32], h: f32, out: &mut [f32]) -> Result<()> {
        self.same_len(r.len(), out.len())?;
        let f = self.vt.laplacian_batch;
        // SAFETY: as in try_w_batch.
        self.call("laplacian_batch", |e, n| unsafe {
            f(
                self.handle.ptr,
                r.as_ptr(),
                r.len(),
                h,
                out.as_mut_ptr(),
                e,
                n,
            )
        })
    }

    /// The first error a single-value call met after creation, if any.
    pub fn last_error(&self) -> Option<&str> {
        self.error.get().map(String::as_str)
    }

    fn same_len(&self, a: usize, b: usize) -> Result<()> {
        if a == b {
            Ok(())
        } else {
            Err(plugin_error(
                &self.handle.path,
                format!("{}: {a} inputs but room for {b} outputs", self.handle.name),
            ))
        }
    }

    fn call(&self, what: &str, f: impl FnOnce(*mut std::ffi::c_char, usize) -> i32) -> Result<()> {
        call(&self.handle.path, &self.handle.name, what, f).map(|_| ())
    }

    /// Keeps the first run-time error and reports it once on stderr.
    fn failed(&self, e: crate::Error) -> f32 {
        if self.error.set(e.to_string()).is_ok() {
            eprintln!("spherode: {e} (value replaced by NaN)");
        }
        f32::NAN
    }
}

impl Kernel for ForeignKernel {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn support(&self) -> f32 {
        self.support
    }

    fn w(&self, r: f32, h: f32) -> f32 {
        let mut out = [0.0];
        match self.try_w_batch(&[r], h, &mut out) {
            Ok(()) => out[0],
            Err(e) => self.failed(e),
        }
    }

    fn grad_w(&self, r: Vec3A, h: f32) -> Vec3A {
        let mut out = [[0.0; 3]];
        match self.try_grad_batch(&[r.to_array()], h, &mut out) {
            Ok(()) => Vec3A::from_array(out[0]),
            Err(e) => Vec3A::splat(self.failed(e)),
        }
    }

    fn laplacian_w(&self, r: f32, h: f32) -> f32 {
        let mut out = [0.0];
        match self.try_laplacian_batch(&[r], h, &mut out) {
            Ok(()) => out[0],
            Err(e) => self.failed(e),
        }
    }

    fn wgsl(&self) -> Option<Cow<'static, str>> {
        self.wgsl.clone().map(Cow::Owned)
    }
}
