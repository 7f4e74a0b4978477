//! A plugin equation of state seen as a core [`EquationOfState`].

use super::call::{call, plugin_error, Handle};
use crate::error::Result;
use crate::stages::EquationOfState;
use spherode_plugin_abi::EosVTable;
use std::sync::OnceLock;

/// Entries of the pressure table, over densities 0 ..= [`TABLE_SPAN`] · ρ0.
const TABLE_LEN: usize = 16384;
/// The table covers densities up to this multiple of the rest density; beyond, the last
/// segment is extended linearly.
const TABLE_SPAN: f32 = 3.0;

/// An equation of state living in a plugin.
///
/// [`EquationOfState::prepare`] samples the law once into a table of [`TABLE_LEN`] pressures
/// over 0 ..= 3 ρ0 with one batch call, checks every entry and the speed of sound are finite
/// (c positive), and from then on [`EquationOfState::pressure`] interpolates the table, so the
/// density pass never calls into the plugin (as the GPU backend samples every law anyway).
/// Between entries 0.18 kg/m³ apart for water, the interpolation error of Tait γ = 7 at
/// c = 30 m/s is under 0.2 Pa. A call for another rest density goes to the plugin directly.
pub struct ForeignEos {
    handle: Handle,
    vt: &'static EosVTable,
    table: OnceLock<Table>,
    error: OnceLock<String>,
}

/// The sampled law for one rest density.
struct Table {
    rest: f32,
    step: f32,
    pressure: Vec<f32>,
    speed_of_sound: f32,
}

impl ForeignEos {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static EosVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignEos {
            handle,
            vt,
            table: OnceLock::new(),
            error: OnceLock::new(),
        })
    }

    /// Pressures for `density[i]` into `out[i]` in one call across the boundary, checked to
    /// be finite.
    pub fn try_pressure_batch(&self, density: &[f32], rest: f32, out: &mut [f32]) -> Result<()> {
        if density.len() != out.len() {
            return Err(self.bad(format!(
                "{} densities but room for {} pressures",
                density.len(),
                out.len()
            )));
        }
        let f = self.vt.pressure_batch;
        // SAFETY: live handle; both slices hold density.len() elements.
        call(
            &self.handle.path,
            &self.handle.name,
            "pressure_batch",
            |e, l| unsafe {
                f(
                    self.handle.ptr,
                    density.as_ptr(),
                    density.len(),
                    rest,
                    out.as_mut_ptr(),
                    e,
                    l,
                )
            },
        )?;
        if let Some(i) = out.iter().position(|p| !p.is_finite()) {
            return Err(self.bad(format!(
                "pressure({} kg/m³, rest {rest}) is not finite ({})",
                density[i], out[i]
            )));
        }
        Ok(())
    }

    /// The speed of sound at `rest`, checked to be finite and positive.
    pub fn try_speed_of_sound(&self, rest: f32) -> Result<f32> {
        let mut c = f32::NAN;
        let f = self.vt.speed_of_sound;
        // SAFETY: live handle; `c` is writable.
        call(
            &self.handle.path,
            &self.handle.name,
            "speed_of_sound",
            |e, l| unsafe { f(self.handle.ptr, rest, &mut c, e, l) },
        )?;
        if !(c.is_finite() && c > 0.0) {
            return Err(self.bad(format!(
                "speed_of_sound must be finite and positive, got {c}"
            )));
        }
        Ok(c)
    }

    fn bad(&self, message: String) -> crate::Error {
        plugin_error(
            &self.handle.path,
            format!("{} (eos): {message}", self.handle.name),
        )
    }

    /// Keeps the first run-time error, reports it once, and stands NaN in for the value
    /// (which the blow-up guard then stops the run on).
    fn failed(&self, e: crate::Error) -> f32 {
        if self.error.set(e.to_string()).is_ok() {
            eprintln!("spherode: {e} (value replaced by NaN)");
        }
        f32::NAN
    }

    /// The first error a call outside the table met, if any.
    pub fn last_error(&self) -> Option<&str> {
        self.error.get().map(String::as_str)
    }
}

impl EquationOfState for ForeignEos {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn prepare(&mut self, rest: f32) -> Result<()> {
        if !(rest.is_finite() && rest > 0.0) {
            return Err(self.bad(format!("rest density must be positive, got {rest}")));
        }
        let step = TABLE_SPAN * rest / (TABLE_LEN - 1) as f32;
        let density: Vec<f32> = (0..TABLE_LEN).map(|k| k as f32 * step).collect();
        let mut pressure = vec![0.0; TABLE_LEN];
        self.try_pressure_batch(&density, rest, &mut pressure)?;
        let speed_of_sound = self.try_speed_of_sound(rest)?;
        self.table = OnceLock::from(Table {
            rest,
            step,
            pressure,
            speed_of_sound,
        });
        Ok(())
    }

    #[inline]
    fn pressure(&self, density: f32, rest: f32) -> f32 {
        match self.table.get() {
            Some(t) if t.rest == rest => {
                let x = (density / t.step).max(0.0);
                let k = (x as usize).min(TABLE_LEN - 2);
                let f = x - k as f32;
                t.pressure[k] + f * (t.pressure[k + 1] - t.pressure[k])
            }
            _ => {
                let mut out = [0.0];
                match self.try_pressure_batch(&[density], rest, &mut out) {
                    Ok(()) => out[0],
                    Err(e) => self.failed(e),
                }
            }
        }
    }

    fn speed_of_sound(&self, rest: f32) -> f32 {
        match self.table.get() {
            Some(t) if t.rest == rest => t.speed_of_sound,
            _ => self
                .try_speed_of_sound(rest)
                .unwrap_or_else(|e| self.failed(e)),
        }
    }
}
