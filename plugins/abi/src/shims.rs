//! Generic `extern "C"` shims between the C tables and the safe traits.
//!
//! Every shim runs the author's code under `catch_unwind`, so a panic never unwinds into the
//! host (which would be undefined behaviour); it becomes [`STATUS_PANIC`] with the panic
//! message in the caller's error buffer. Plugins must therefore not be built with
//! `panic = "abort"`.

use crate::tables::*;
use crate::traits::*;
use std::any::Any;
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Copies `msg` into the caller's buffer, truncated at a UTF-8 boundary, NUL-terminated.
///
/// # Safety
/// `buf` must be null or valid for `len` bytes of writes.
pub unsafe fn write_error(buf: *mut c_char, len: usize, msg: &str) {
    if buf.is_null() || len == 0 {
        return;
    }
    let mut n = msg.len().min(len - 1);
    while !msg.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: n < len, the caller promised len writable bytes.
    unsafe {
        ptr::copy_nonoverlapping(msg.as_ptr(), buf.cast::<u8>(), n);
        *buf.add(n) = 0;
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panicked: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panicked: {s}")
    } else {
        "panicked (no message)".to_string()
    }
}

/// Runs `f`, mapping `Ok` to [`STATUS_OK`], `Err(msg)` to [`STATUS_ERROR`] and a panic to
/// [`STATUS_PANIC`], with the message in `err`.
///
/// # Safety
/// `err` must be null or valid for `err_len` bytes of writes.
pub unsafe fn guarded(
    err: *mut c_char,
    err_len: usize,
    f: impl FnOnce() -> Result<i32, String>,
) -> i32 {
    let (status, msg) = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(status)) => return status,
        Ok(Err(msg)) => (STATUS_ERROR, msg),
        Err(payload) => (STATUS_PANIC, panic_message(&*payload)),
    };
    // SAFETY: forwarded from the caller.
    unsafe { write_error(err, err_len, &msg) };
    status
}

/// A slice from a C pointer and length; empty for n = 0 whatever the pointer.
///
/// # Safety
/// For n > 0, `p` must be valid for `n` reads of `T` for `'a`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        // SAFETY: forwarded from the caller.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// A mutable slice from a C pointer and length.
///
/// # Safety
/// For n > 0, `p` must be valid for `n` writes of `T` for `'a`, not aliased.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 {
        &mut []
    } else {
        // SAFETY: forwarded from the caller.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

/// Shared `create`: parses the params text and boxes `make`'s result as the handle.
pub(crate) unsafe fn create_with<T>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
    make: fn(&str) -> Result<T, String>,
) -> i32 {
    // SAFETY: the host passes a valid NUL-terminated string, error buffer and out pointer.
    unsafe {
        guarded(err, err_len, || {
            if params.is_null() || out.is_null() {
                return Err("create called with a null pointer".into());
            }
            let text = CStr::from_ptr(params)
                .to_str()
                .map_err(|_| "params are not UTF-8")?;
            let value = make(text)?;
            *out = Box::into_raw(Box::new(value)).cast::<c_void>();
            Ok(STATUS_OK)
        })
    }
}

pub(crate) unsafe extern "C" fn destroy<T>(handle: *mut c_void) {
    if !handle.is_null() {
        // SAFETY: the handle came from `create_with::<T>` and is destroyed once. A panic in
        // T's Drop must not unwind into the host.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(unsafe { Box::from_raw(handle.cast::<T>()) })
        }));
    }
}

// ---------------------------------------------------------------- kernels

unsafe extern "C" fn kernel_create<K: PluginKernel>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<K>(params, err, err_len, out, K::new) }
}

unsafe extern "C" fn kernel_support<K: PluginKernel>(handle: *const c_void) -> f32 {
    // SAFETY: the handle is a live `K`.
    let k = unsafe { &*handle.cast::<K>() };
    catch_unwind(AssertUnwindSafe(|| k.support())).unwrap_or(f32::NAN)
}

unsafe extern "C" fn kernel_w_batch<K: PluginKernel>(
    handle: *const c_void,
    r: *const f32,
    n: usize,
    h: f32,
    out: *mut f32,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle; `r` and `out` hold n elements each (the host's contract).
    unsafe {
        let k = &*handle.cast::<K>();
        let (r, out) = (slice(r, n), slice_mut(out, n));
        guarded(err, err_len, || {
            for (o, &ri) in out.iter_mut().zip(r) {
                *o = k.w(ri, h);
            }
            Ok(STATUS_OK)
        })
    }
}

unsafe extern "C" fn kernel_grad_batch<K: PluginKernel>(
    handle: *const c_void,
    r: *const [f32; 3],
    n: usize,
    h: f32,
    out: *mut [f32; 3],
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: as in `kernel_w_batch`.
    unsafe {
        let k = &*handle.cast::<K>();
        let (r, out) = (slice(r, n), slice_mut(out, n));
        guarded(err, err_len, || {
            for (o, &ri) in out.iter_mut().zip(r) {
                *o = k.grad_w(ri, h);
            }
            Ok(STATUS_OK)
        })
    }
}

unsafe extern "C" fn kernel_laplacian_batch<K: PluginKernel>(
    handle: *const c_void,
    r: *const f32,
    n: usize,
    h: f32,
    out: *mut f32,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: as in `kernel_w_batch`.
    unsafe {
        let k = &*handle.cast::<K>();
        let (r, out) = (slice(r, n), slice_mut(out, n));
        guarded(err, err_len, || {
            for (o, &ri) in out.iter_mut().zip(r) {
                *o = k.laplacian_w(ri, h);
            }
            Ok(STATUS_OK)
        })
    }
}

unsafe extern "C" fn kernel_wgsl<K: PluginKernel>(handle: *const c_void) -> *const c_char {
    // SAFETY: the handle is a live `K`.
    let k = unsafe { &*handle.cast::<K>() };
    match catch_unwind(AssertUnwindSafe(|| k.wgsl())) {
        Ok(Some(s)) => s.as_ptr(),
        _ => ptr::null(),
    }
}

/// The C table for kernel type `K`, as `declare_plugin!` puts in the plugin's static data.
pub const fn kernel_vtable<K: PluginKernel>() -> KernelVTable {
    KernelVTable {
        struct_size: size_of::<KernelVTable>() as u32,
        name: K::NAME.as_ptr(),
        summary: K::SUMMARY.as_ptr(),
        create: kernel_create::<K>,
        destroy: destroy::<K>,
        support: kernel_support::<K>,
        w_batch: kernel_w_batch::<K>,
        grad_batch: kernel_grad_batch::<K>,
        laplacian_batch: kernel_laplacian_batch::<K>,
        wgsl: kernel_wgsl::<K>,
    }
}

// ---------------------------------------------------------------- neighbor searches

unsafe extern "C" fn search_create<S: PluginNeighborSearch>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<SearchState<S>>(params, err, err_len, out, SearchState::<S>::new) }
}

/// A search plus the buffers it fills, kept between calls so a step allocates nothing.
struct SearchState<S> {
    search: S,
    offsets: Vec<u32>,
    indices: Vec<u32>,
}

impl<S: PluginNeighborSearch> SearchState<S> {
    fn new(params: &str) -> Result<Self, String> {
        Ok(SearchState {
            search: S::new(params)?,
            offsets: Vec::new(),
            indices: Vec::new(),
        })
    }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn search_find<S: PluginNeighborSearch>(
    handle: *mut c_void,
    positions: *const [f32; 3],
    n: usize,
    radius: f32,
    offsets_out: *mut u32,
    indices_out: *mut u32,
    indices_capacity: usize,
    needed: *mut usize,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time (`&mut self` on the host side);
    // `positions` holds n points, `offsets_out` n + 1 slots, `indices_out` the capacity.
    unsafe {
        let st = &mut *handle.cast::<SearchState<S>>();
        let positions = slice(positions, n);
        guarded(err, err_len, || {
            st.offsets.clear();
            st.indices.clear();
            st.search
                .find(positions, radius, &mut st.offsets, &mut st.indices)?;
            if st.offsets.len() != n + 1 {
                return Err(format!(
                    "find produced {} offsets for {n} points (want n + 1)",
                    st.offsets.len()
                ));
            }
            let total = st.indices.len();
            *needed = total;
            if total > indices_capacity {
                return Ok(STATUS_BUFFER_TOO_SMALL);
            }
            slice_mut(offsets_out, n + 1).copy_from_slice(&st.offsets);
            slice_mut(indices_out, total).copy_from_slice(&st.indices);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for neighbor-search type `S`.
pub const fn neighbor_search_vtable<S: PluginNeighborSearch>() -> NeighborSearchVTable {
    NeighborSearchVTable {
        struct_size: size_of::<NeighborSearchVTable>() as u32,
        name: S::NAME.as_ptr(),
        summary: S::SUMMARY.as_ptr(),
        create: search_create::<S>,
        destroy: destroy::<SearchState<S>>,
        find: search_find::<S>,
    }
}

// ---------------------------------------------------------------- samplers

unsafe extern "C" fn sampler_create<S: PluginSampler>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<S>(params, err, err_len, out, S::new) }
}

unsafe extern "C" fn sampler_sample<S: PluginSampler>(
    handle: *const c_void,
    mesh: *const MeshView,
    request: *const SampleRequestC,
    output: *mut SampleOutputC,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle; the views describe valid host arrays for the call's duration.
    unsafe {
        let s = &*handle.cast::<S>();
        let (mesh, request, output) = (&*mesh, &*request, &mut *output);
        let mesh = MeshRef {
            positions: slice(mesh.positions, mesh.n_positions),
            triangles: slice(mesh.triangles, mesh.n_triangles),
            normals: (!mesh.normals.is_null()).then(|| slice(mesh.normals, mesh.n_positions)),
        };
        let spec = SampleSpec {
            count: request.count,
            spacing: (request.spacing > 0.0).then_some(request.spacing),
            seed: request.seed,
            vertex_normals: request.vertex_normals != 0,
        };
        guarded(err, err_len, || {
            let res = s.sample(&mesh, &spec)?;
            if res.normals.len() != res.positions.len() {
                return Err(format!(
                    "sample produced {} positions but {} normals",
                    res.positions.len(),
                    res.normals.len()
                ));
            }
            let n = res.positions.len();
            output.written = n;
            output.triangles_used = res.triangles_used;
            output.min_distance = res.min_distance.unwrap_or(f32::NAN);
            if n > output.capacity {
                return Ok(STATUS_BUFFER_TOO_SMALL);
            }
            slice_mut(output.positions, n).copy_from_slice(&res.positions);
            slice_mut(output.normals, n).copy_from_slice(&res.normals);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for sampler type `S`.
pub const fn sampler_vtable<S: PluginSampler>() -> SamplerVTable {
    SamplerVTable {
        struct_size: size_of::<SamplerVTable>() as u32,
        name: S::NAME.as_ptr(),
        summary: S::SUMMARY.as_ptr(),
        create: sampler_create::<S>,
        destroy: destroy::<S>,
        sample: sampler_sample::<S>,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_text_is_truncated_at_a_char_boundary_and_terminated() {
        let mut buf = [1 as c_char; 5];
        // "aéb": 'é' is two bytes at 1..3; room for 4 bytes of text.
        unsafe { write_error(buf.as_mut_ptr(), buf.len(), "aébcdef") };
        let s = unsafe { CStr::from_ptr(buf.as_ptr()) };
        assert_eq!(s.to_str().unwrap(), "aéb");
        let mut tiny = [1 as c_char; 2];
        unsafe { write_error(tiny.as_mut_ptr(), 2, "é") };
        assert_eq!(tiny[0], 0);
    }

    #[test]
    fn guarded_maps_results_and_panics_to_statuses() {
        let mut buf = [0 as c_char; 64];
        let (p, n) = (buf.as_mut_ptr(), buf.len());
        assert_eq!(unsafe { guarded(p, n, || Ok(STATUS_OK)) }, STATUS_OK);
        assert_eq!(unsafe { guarded(p, n, || Err("no".into())) }, STATUS_ERROR);
        assert_eq!(unsafe { CStr::from_ptr(p) }.to_str().unwrap(), "no");
        let status = unsafe { guarded(p, n, || panic!("boom {}", 7)) };
        assert_eq!(status, STATUS_PANIC);
        assert_eq!(
            unsafe { CStr::from_ptr(p) }.to_str().unwrap(),
            "panicked: boom 7"
        );
    }
}
