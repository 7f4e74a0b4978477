//! `extern "C"` shims for the output stages (ABI 2).

use crate::shims::{create_with, destroy, guarded, slice, slice_mut};
use crate::shims_step::particles_ref;
use crate::tables::*;
use crate::tables_output::*;
use crate::traits_output::*;
use std::ffi::{c_char, c_void, CStr};
use std::path::Path;

// ---------------------------------------------------------------- exporters

unsafe extern "C" fn exporter_create<E: PluginExporter>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<E>(params, err, err_len, out, E::new) }
}

unsafe extern "C" fn exporter_write<E: PluginExporter>(
    handle: *mut c_void,
    frame: *const FrameC,
    dir: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; the frame's arrays and the path are
    // valid for the call.
    unsafe {
        let e = &mut *handle.cast::<E>();
        let f = &*frame;
        let frame = FrameRef {
            index: f.index,
            time: f.time,
            steps: f.steps,
            spacing: f.spacing,
            particles: particles_ref(&f.particles),
        };
        guarded(err, err_len, || {
            if dir.is_null() {
                return Err("write called without a folder".into());
            }
            let dir = CStr::from_ptr(dir)
                .to_str()
                .map_err(|_| "the output folder is not UTF-8")?;
            e.write(&frame, Path::new(dir))?;
            Ok(STATUS_OK)
        })
    }
}

/// The C table for exporter type `E`.
pub const fn exporter_vtable<E: PluginExporter>() -> ExporterVTable {
    ExporterVTable {
        struct_size: size_of::<ExporterVTable>() as u32,
        name: E::NAME.as_ptr(),
        summary: E::SUMMARY.as_ptr(),
        create: exporter_create::<E>,
        destroy: destroy::<E>,
        write: exporter_write::<E>,
    }
}

// ---------------------------------------------------------------- renderers

/// A renderer plus its image buffer, kept between frames.
struct RendererState<R> {
    renderer: R,
    rgba: Vec<u8>,
}

impl<R: PluginRenderer> RendererState<R> {
    fn new(params: &str) -> Result<Self, String> {
        Ok(RendererState {
            renderer: R::new(params)?,
            rgba: Vec::new(),
        })
    }
}

unsafe extern "C" fn renderer_create<R: PluginRenderer>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<RendererState<R>>(params, err, err_len, out, RendererState::new) }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn renderer_render<R: PluginRenderer>(
    handle: *mut c_void,
    splats: *const SplatsView,
    camera: *const CameraC,
    lighting: *const LightingC,
    rgba_out: *mut u8,
    capacity: usize,
    written: *mut usize,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; the views are valid for the call and
    // `rgba_out` holds `capacity` bytes.
    unsafe {
        let st = &mut *handle.cast::<RendererState<R>>();
        let s = &*splats;
        let splats = SplatsRef {
            position: slice(s.position, s.n),
            normal: slice(s.normal, s.n),
            color: slice(s.color, s.n),
            radius: slice(s.radius, s.n),
        };
        let (camera, lighting) = (&*camera, &*lighting);
        guarded(err, err_len, || {
            st.rgba.clear();
            st.renderer
                .render(&splats, camera, lighting, &mut st.rgba)?;
            *written = st.rgba.len();
            let k = st.rgba.len().min(capacity);
            slice_mut(rgba_out, k).copy_from_slice(&st.rgba[..k]);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for renderer type `R`.
pub const fn renderer_vtable<R: PluginRenderer>() -> RendererVTable {
    RendererVTable {
        struct_size: size_of::<RendererVTable>() as u32,
        name: R::NAME.as_ptr(),
        summary: R::SUMMARY.as_ptr(),
        create: renderer_create::<R>,
        destroy: destroy::<RendererState<R>>,
        render: renderer_render::<R>,
    }
}

// ---------------------------------------------------------------- surface reconstructors

/// A reconstructor plus the last mesh it built, kept for the host's retry with larger
/// buffers (and so a frame allocates nothing once sizes settle).
struct SurfaceState<S> {
    surface: S,
    mesh: SurfaceMesh,
    /// The kept mesh has not been copied out yet (the last call said "too small").
    pending: bool,
}

impl<S: PluginSurface> SurfaceState<S> {
    fn new(params: &str) -> Result<Self, String> {
        Ok(SurfaceState {
            surface: S::new(params)?,
            mesh: SurfaceMesh::default(),
            pending: false,
        })
    }
}

unsafe extern "C" fn surface_create<S: PluginSurface>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<SurfaceState<S>>(params, err, err_len, out, SurfaceState::new) }
}

unsafe extern "C" fn surface_reconstruct<S: PluginSurface>(
    handle: *mut c_void,
    positions: *const [f32; 3],
    n: usize,
    spacing: f32,
    out: *mut MeshOutC,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; `positions` holds n points and the
    // output arrays their capacities.
    unsafe {
        let st = &mut *handle.cast::<SurfaceState<S>>();
        let positions = slice(positions, n);
        let out = &mut *out;
        guarded(err, err_len, || {
            if !st.pending {
                st.mesh.clear();
                st.surface.reconstruct(positions, spacing, &mut st.mesh)?;
            }
            let m = &st.mesh;
            out.n_vertices = m.positions.len();
            out.n_normals = m.normals.len();
            out.n_triangles = m.triangles.len();
            let vertices = m.positions.len().max(m.normals.len());
            if vertices > out.vertex_capacity || m.triangles.len() > out.triangle_capacity {
                st.pending = true;
                return Ok(STATUS_BUFFER_TOO_SMALL);
            }
            st.pending = false;
            slice_mut(out.positions, m.positions.len()).copy_from_slice(&m.positions);
            slice_mut(out.normals, m.normals.len()).copy_from_slice(&m.normals);
            slice_mut(out.triangles, m.triangles.len()).copy_from_slice(&m.triangles);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for surface-reconstructor type `S`.
pub const fn surface_vtable<S: PluginSurface>() -> SurfaceVTable {
    SurfaceVTable {
        struct_size: size_of::<SurfaceVTable>() as u32,
        name: S::NAME.as_ptr(),
        summary: S::SUMMARY.as_ptr(),
        create: surface_create::<S>,
        destroy: destroy::<SurfaceState<S>>,
        reconstruct: surface_reconstruct::<S>,
    }
}
