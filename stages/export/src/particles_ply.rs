//! Particle snapshots as PLY: `x y z vx vy vz density pressure eroded_depth` floats, `phase`
//! uchar and `id` uint, one file per output frame, readable by ParaView, Blender and Python
//! alike. The id stays with a particle while the solver reorders them, so frames can be
//! matched up; `eroded_depth` is a solid particle's depth below its solid's surface as sampled
//! (where erosion has exposed it, how deep the bed has worn), and may be absent in older files.

use crate::ply_common::{has_property, header, read_ply, write_ply};
use glam::Vec3A;
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult, ScalarType};
use spherode_core::{Error, Location, Particles, Phase, Result};
use std::path::Path;

#[derive(Debug, Clone, Copy, Default)]
struct ParticleRecord {
    f: [f32; 9],
    phase: u8,
    id: u32,
}

const FLOATS: [&str; 9] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "density",
    "pressure",
    "eroded_depth",
];

/// The floats a file must have (`eroded_depth` came later).
const REQUIRED: usize = 8;

impl PropertyAccess for ParticleRecord {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        match (name, property) {
            ("phase", Property::UChar(v)) => self.phase = v,
            ("id", Property::UInt(v)) => self.id = v,
            ("phase" | "id", _) => return PropertyAccessResult::UnsupportedType,
            (name, property) => {
                let k = FLOATS.iter().position(|&f| f == name);
                match (k, property.to_f32_lossy()) {
                    (Some(k), Some(v)) => self.f[k] = v,
                    (Some(_), None) => return PropertyAccessResult::UnsupportedType,
                    (None, _) => return PropertyAccessResult::Ignored,
                }
            }
        }
        PropertyAccessResult::Set
    }

    fn get_float(&self, name: &str) -> Option<f32> {
        FLOATS.iter().position(|&f| f == name).map(|k| self.f[k])
    }

    fn get_uchar(&self, name: &str) -> Option<u8> {
        (name == "phase").then_some(self.phase)
    }

    fn get_uint(&self, name: &str) -> Option<u32> {
        (name == "id").then_some(self.id)
    }
}

/// Writes the particles to `path` (binary little-endian unless `ascii`), atomically; wall
/// particles are left out when `skip_boundary`.
pub fn write_particles_ply(
    path: &Path,
    particles: &Particles,
    ascii: bool,
    skip_boundary: bool,
) -> Result<()> {
    let keep: Vec<usize> = (0..particles.len())
        .filter(|&i| !(skip_boundary && particles.phase[i] == Phase::Boundary))
        .collect();
    let mut props: Vec<(&str, ScalarType)> =
        FLOATS.iter().map(|&n| (n, ScalarType::Float)).collect();
    props.push(("phase", ScalarType::UChar));
    props.push(("id", ScalarType::UInt));
    let h = header(
        ascii,
        "vertex",
        keep.len(),
        &props,
        "spherode particles: phase 0 fluid, 1 solid, 2 sediment, 3 boundary; id stable across frames",
    );
    let items = keep.into_iter().map(|i| {
        let (p, v) = (particles.position[i], particles.velocity[i]);
        ParticleRecord {
            f: [
                p.x,
                p.y,
                p.z,
                v.x,
                v.y,
                v.z,
                particles.density[i],
                particles.pressure[i],
                particles.depth.get(i).copied().unwrap_or(0.0),
            ],
            phase: particles.phase[i].code(),
            id: particles.id[i],
        }
    });
    write_ply(path, &h, "vertex", items)
}

/// Reads a particle snapshot written by [`write_particles_ply`] (masses and the other
/// solver-internal fields are zero; files from before ids get ids in file order). Errors name
/// the file.
pub fn read_particles_ply(path: &Path) -> Result<Particles> {
    let (h, items) = read_ply::<ParticleRecord>(path, "vertex")?;
    for name in FLOATS[..REQUIRED].iter().chain(&["phase"]) {
        if !has_property(&h, "vertex", name) {
            return Err(Error::parse(
                Location::file(path),
                format!("not a spherode particle file: no '{name}' property"),
            ));
        }
    }
    let has_id = has_property(&h, "vertex", "id");
    let mut out = Particles::default();
    for (i, r) in items.iter().enumerate() {
        let phase = Phase::from_code(r.phase).ok_or_else(|| {
            Error::parse(
                Location::file(path),
                format!("particle {i} has unknown phase code {}", r.phase),
            )
        })?;
        let [x, y, z, vx, vy, vz, density, pressure, depth] = r.f;
        out.push(Vec3A::new(x, y, z), Vec3A::new(vx, vy, vz), 0.0, phase);
        let last = out.len() - 1;
        out.density[last] = density;
        out.pressure[last] = pressure;
        out.depth[last] = depth;
        if has_id {
            out.id[last] = r.id;
        }
    }
    Ok(out)
}
