//! An example third-party plugin of another kind than a kernel: a neighbor search.
//!
//! `cell_list.grid` bins points into a uniform grid of cells of side `cell_factor · radius`
//! (counting sort, so no allocation once buffers have grown), then scans the cells that can
//! hold a neighbor. It exercises the ABI's CSR protocol (caller-owned offsets and indices,
//! "needed" count when they are too small) and RON params parsed with serde.

mod grid;

use serde::Deserialize;
use spherode_plugin_abi::{declare_plugin, PluginNeighborSearch};
use std::ffi::CStr;

/// Settings of `cell_list.grid`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Cell side in units of the search radius; ≥ 1 so neighbors lie in adjacent cells.
    pub cell_factor: f32,
}

impl Default for Params {
    fn default() -> Self {
        Params { cell_factor: 1.0 }
    }
}

/// A uniform cell list. Keeps its cell arrays between calls.
#[derive(Debug, Default)]
pub struct CellList {
    params: Params,
    grid: grid::Grid,
}

impl CellList {
    /// Parses `params_ron` (`()` or `(cell_factor: 1.5)`) and checks it.
    pub fn from_params(params_ron: &str) -> Result<Self, String> {
        let params: Params = ron::from_str(params_ron)
            .map_err(|e| format!("cell_list.grid: bad params `{params_ron}`: {e}"))?;
        if !(params.cell_factor.is_finite() && params.cell_factor >= 1.0) {
            return Err(format!(
                "cell_list.grid: cell_factor must be at least 1 (cells narrower than the radius miss neighbors), got {}",
                params.cell_factor
            ));
        }
        Ok(CellList {
            params,
            grid: grid::Grid::default(),
        })
    }
}

impl PluginNeighborSearch for CellList {
    const NAME: &'static CStr = c"grid";
    const SUMMARY: &'static CStr = c"uniform cell-list neighbor search (plugin example)";

    fn new(params_ron: &str) -> Result<Self, String> {
        CellList::from_params(params_ron)
    }

    fn find(
        &mut self,
        positions: &[[f32; 3]],
        radius: f32,
        offsets: &mut Vec<u32>,
        indices: &mut Vec<u32>,
    ) -> Result<(), String> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(format!("radius must be positive, got {radius}"));
        }
        if let Some(i) = positions
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))
        {
            return Err(format!(
                "point {i} has a non-finite coordinate {:?}",
                positions[i]
            ));
        }
        self.grid.build(positions, radius * self.params.cell_factor);
        self.grid.neighbors(positions, radius, offsets, indices);
        Ok(())
    }
}

declare_plugin! {
    name: "cell_list",
    neighbor_searches: [CellList],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(p: &[[f32; 3]], r: f32) -> Vec<Vec<u32>> {
        let d2 = |a: [f32; 3], b: [f32; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f32>();
        (0..p.len())
            .map(|i| {
                (0..p.len() as u32)
                    .filter(|&j| d2(p[i], p[j as usize]) < r * r)
                    .collect()
            })
            .collect()
    }

    fn points(n: usize) -> Vec<[f32; 3]> {
        // A deterministic scatter (Weyl sequence) in a 1 × 0.5 × 0.3 box.
        (0..n)
            .map(|i| {
                let f = |a: f64| ((i as f64 * a).fract()) as f32;
                [
                    f(0.754_877_666),
                    0.5 * f(0.569_840_29),
                    0.3 * f(0.362_994_7),
                ]
            })
            .collect()
    }

    #[test]
    fn matches_brute_force() {
        let p = points(700);
        for factor in ["()", "(cell_factor: 1.7)"] {
            let mut s = CellList::new(factor).unwrap();
            let (mut off, mut idx) = (Vec::new(), Vec::new());
            s.find(&p, 0.06, &mut off, &mut idx).unwrap();
            let want = brute(&p, 0.06);
            assert_eq!(off.len(), p.len() + 1);
            for (i, w) in want.iter().enumerate() {
                assert_eq!(
                    &idx[off[i] as usize..off[i + 1] as usize],
                    w.as_slice(),
                    "point {i}"
                );
            }
        }
    }

    #[test]
    fn refuses_bad_params_with_a_reason() {
        let e = CellList::new("(cell_factor: 0.5)").unwrap_err();
        assert!(e.contains("at least 1"), "{e}");
        let e = CellList::new("(cel_factor: 2.0)").unwrap_err();
        assert!(e.contains("bad params"), "{e}");
    }

    #[test]
    fn empty_input_gives_one_offset() {
        let mut s = CellList::new("()").unwrap();
        let (mut off, mut idx) = (Vec::new(), Vec::new());
        s.find(&[], 0.1, &mut off, &mut idx).unwrap();
        assert_eq!((off, idx), (vec![0], vec![]));
    }
}
