//! The dam-break measurement: the surge front in Martin & Moyce's (1952) dimensionless
//! units, and their measured front to hold it against.
//!
//! The reference data is the repository's `data/martin_moyce_1952.csv`, compiled in, so the
//! comparison works from any folder and in a fresh clone.

use spherode_core::{Pipeline, World};
use std::sync::OnceLock;

/// The repository's copy of the measurements (see `data/README.md`).
const MARTIN_MOYCE_CSV: &str = include_str!("../../data/martin_moyce_1952.csv");

/// The series spherode's `pipelines/dam_break.ron` reproduces: a = 2.25 in.
const SERIES: &str = "a_2.25in";

/// The Martin & Moyce (1952) surge front of the a = 2.25 in column as (T, Z) with
/// T = t·√(2g/a) and Z = x/a, in increasing T; parsed once.
pub fn martin_moyce() -> &'static [(f64, f64)] {
    static DATA: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    DATA.get_or_init(|| parse_series(MARTIN_MOYCE_CSV, SERIES))
}

/// The (T, Z) rows of `series` in the CSV's `series,T,Z` layout; comments, the header and
/// other series are skipped.
fn parse_series(csv: &str, series: &str) -> Vec<(f64, f64)> {
    csv.lines()
        .filter_map(|l| {
            let mut f = l.split(',').map(str::trim);
            if f.next()? != series {
                return None;
            }
            let t = f.next()?.parse().ok()?;
            let z = f.next()?.parse().ok()?;
            Some((t, z))
        })
        .collect()
}

/// Martin & Moyce's Z at `t`, linearly interpolated; `None` outside the measured range,
/// where an extrapolated reference would claim more than the data says.
pub fn reference_z(t: f64) -> Option<f64> {
    martin_moyce()
        .windows(2)
        .find(|w| w[0].0 <= t && t <= w[1].0)
        .map(|w| {
            let s = (t - w[0].0) / (w[1].0 - w[0].0);
            w[0].1 + s * (w[1].1 - w[0].1)
        })
}

/// A dam-break column: the scene's one fluid block standing against the back wall, which
/// fixes the width a and the time scale √(2g/a) the front is measured in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamColumn {
    /// The back wall (m).
    pub x0: f64,
    /// The column's initial width a (m).
    pub a: f64,
    /// √(2g/a) (1/s): T = t · time_scale.
    pub time_scale: f64,
    /// The support radius h (m): the front's spray test looks this far
    /// ([`spherode_sph::validation::front_position`]).
    pub h: f32,
}

impl DamColumn {
    /// The column of a dam-break scene; `None` for any other scene (several fluid blocks,
    /// a block away from the wall, solids in the way, no gravity), where Z means nothing.
    pub fn of(p: &Pipeline) -> Option<DamColumn> {
        let [block] = p.scene.fluid.as_slice() else {
            return None;
        };
        let x0 = p.scene.domain.min.x as f64;
        let g = p.sph.gravity.length() as f64;
        let a = block.max.x as f64 - x0;
        let against_wall = (block.min.x as f64 - x0).abs() <= p.scene.spacing as f64;
        (against_wall && a > 0.0 && g > 0.0 && p.scene.solids.is_empty()).then(|| DamColumn {
            x0,
            a,
            time_scale: (2.0 * g / a).sqrt(),
            h: p.sph.support_ratio * p.scene.spacing,
        })
    }

    /// (T, Z) of `world` now: its dimensionless time and surge front.
    pub fn point(&self, world: &World) -> (f64, f64) {
        let front = spherode_sph::validation::front_position(world, self.h) as f64;
        (world.time * self.time_scale, (front - self.x0) / self.a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_repository_data_parses() {
        let d = martin_moyce();
        assert!(d.len() >= 10, "{} rows", d.len());
        assert_eq!(d[0], (0.832, 1.217));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "T increases");
    }

    #[test]
    fn reference_interpolates_inside_the_data_only() {
        let d = martin_moyce();
        let mid = 0.5 * (d[0].0 + d[1].0);
        let z = reference_z(mid).unwrap();
        assert!((z - 0.5 * (d[0].1 + d[1].1)).abs() < 1e-12);
        assert_eq!(reference_z(0.0), None);
        assert_eq!(reference_z(1e6), None);
    }
}
