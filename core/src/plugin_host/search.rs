//! A plugin neighbor search seen as a core [`NeighborSearch`].

use super::call::{call, plugin_error, Done, Handle};
use crate::error::{Error, Result};
use crate::neighborhoods::Neighborhoods;
use crate::stages::NeighborSearch;
use glam::Vec3A;
use spherode_plugin_abi::NeighborSearchVTable;

/// A neighbor search living in a plugin, filling caller-owned CSR buffers.
///
/// Positions are copied into a packed `[f32; 3]` scratch array (the plugin cannot see
/// `Vec3A`'s padding), kept between calls like `out`'s buffers, so a step allocates nothing
/// once sizes settle. Every result is checked (offsets monotone, indices in range, ascending,
/// self included) before the solver sees it, so a faulty plugin cannot make it index out of
/// bounds.
pub struct ForeignNeighborSearch {
    handle: Handle,
    vt: &'static NeighborSearchVTable,
    packed: Vec<[f32; 3]>,
    error: Option<Error>,
}

impl ForeignNeighborSearch {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static NeighborSearchVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignNeighborSearch {
            handle,
            vt,
            packed: Vec::new(),
            error: None,
        })
    }

    /// Like [`NeighborSearch::find`], but says what went wrong.
    pub fn try_find(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        out: &mut Neighborhoods,
    ) -> Result<()> {
        let n = positions.len();
        self.packed.clear();
        self.packed.extend(positions.iter().map(|p| p.to_array()));
        out.offsets.clear();
        out.offsets.resize(n + 1, 0);
        let mut capacity = out.indices.capacity().max(out.indices.len()).max(n * 16);
        for _attempt in 0..3 {
            out.indices.resize(capacity, 0);
            let mut needed = 0usize;
            let f = self.vt.find;
            let (h, packed) = (self.handle.ptr, &self.packed);
            let (offsets, indices) = (out.offsets.as_mut_ptr(), out.indices.as_mut_ptr());
            // SAFETY: live handle used through &mut self; `packed` holds n points, `offsets`
            // n + 1 slots and `indices` `capacity` slots.
            let done = call(
                &self.handle.path,
                &self.handle.name,
                "find",
                |e, l| unsafe {
                    f(
                        h,
                        packed.as_ptr(),
                        n,
                        radius,
                        offsets,
                        indices,
                        capacity,
                        &mut needed,
                        e,
                        l,
                    )
                },
            )?;
            match done {
                Done::Ok if needed <= capacity => {
                    out.indices.truncate(needed);
                    return self.check(out, n);
                }
                Done::Ok => {
                    return Err(self.bad(format!(
                        "find wrote {needed} pairs into room for {capacity}"
                    )))
                }
                Done::TooSmall => capacity = needed + needed / 8 + 1,
            }
        }
        Err(self.bad("find asked for a larger buffer three times".into()))
    }

    /// Takes the error the last failed [`NeighborSearch::find`] kept, if any.
    pub fn take_error(&mut self) -> Option<Error> {
        self.error.take()
    }

    fn bad(&self, message: String) -> Error {
        plugin_error(
            &self.handle.path,
            format!("{}: {message}", self.handle.name),
        )
    }

    fn check(&self, out: &Neighborhoods, n: usize) -> Result<()> {
        if out.offsets[0] != 0 || out.offsets[n] as usize != out.indices.len() {
            return Err(self.bad("find returned offsets that do not span the indices".into()));
        }
        for i in 0..n {
            let (a, b) = (out.offsets[i], out.offsets[i + 1]);
            if a > b {
                return Err(self.bad(format!("find returned decreasing offsets at point {i}")));
            }
            let list = out.of(i);
            if list.iter().any(|&j| j as usize >= n) || list.windows(2).any(|w| w[0] >= w[1]) {
                return Err(self.bad(format!(
                    "find returned out-of-range or unsorted neighbors for point {i}"
                )));
            }
            if list.binary_search(&(i as u32)).is_err() {
                return Err(self.bad(format!("find left point {i} out of its own neighborhood")));
            }
        }
        Ok(())
    }
}

impl NeighborSearch for ForeignNeighborSearch {
    fn name(&self) -> &str {
        &self.handle.name
    }

    /// On failure (the trait cannot return one) each point gets only itself as neighbor, a
    /// valid but empty answer, the message goes to stderr once, and [`Self::take_error`]
    /// returns it.
    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods) {
        if let Err(e) = self.try_find(positions, radius, out) {
            let n = positions.len();
            out.offsets.clear();
            out.offsets.extend(0..=n as u32);
            out.indices.clear();
            out.indices.extend(0..n as u32);
            if self.error.is_none() {
                eprintln!("spherode: {e} (each particle left with only itself)");
            }
            self.error = Some(e);
        }
    }
}
