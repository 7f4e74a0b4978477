//! Example plugin `csv`: a particle exporter, `csv.particles`, writing
//! `<out>/csv/frame_NNNNN.csv` with a header line `id,phase,x,y,z,vx,vy,vz,density,pressure,mass`
//! and one row per particle (walls left out unless `walls: true`). Each file is written to a
//! temporary name and renamed, so a killed run leaves no torn file.

use serde::Deserialize;
use spherode_plugin_abi::{declare_plugin, FrameRef, PluginExporter, PHASE_BOUNDARY};
use std::ffi::CStr;
use std::fmt::Write as _;
use std::path::Path;

/// Parameters of `csv.particles`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Write wall particles too.
    pub walls: bool,
}

/// The CSV exporter; keeps its text buffer between frames.
pub struct Csv {
    params: Params,
    text: String,
}

impl PluginExporter for Csv {
    const NAME: &'static CStr = c"particles";
    const SUMMARY: &'static CStr =
        c"CSV per frame in csv/: id, phase, position, velocity, density, pressure, mass (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        let params: Params =
            ron::from_str(params).map_err(|e| format!("csv.particles: bad params: {e}"))?;
        Ok(Csv {
            params,
            text: String::new(),
        })
    }

    fn write(&mut self, frame: &FrameRef<'_>, dir: &Path) -> Result<(), String> {
        let p = &frame.particles;
        let t = &mut self.text;
        t.clear();
        t.push_str("id,phase,x,y,z,vx,vy,vz,density,pressure,mass\n");
        for i in 0..p.len() {
            if p.phase[i] == PHASE_BOUNDARY && !self.params.walls {
                continue;
            }
            let (x, v) = (p.position[i], p.velocity[i]);
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{},{},{}",
                p.id[i],
                p.phase[i],
                x[0],
                x[1],
                x[2],
                v[0],
                v[1],
                v[2],
                p.density[i],
                p.pressure[i],
                p.mass[i]
            );
        }
        let folder = dir.join("csv");
        std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
        let path = folder.join(format!("frame_{:05}.csv", frame.index));
        let tmp = folder.join(format!(".frame_{:05}.csv.tmp", frame.index));
        std::fs::write(&tmp, t.as_bytes()).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, &path).map_err(|e| format!("{}: {e}", path.display()))
    }
}

declare_plugin! {
    name: "csv",
    exporters: [Csv],
}
