//! How big a scene or a sampled cloud will be, worked out before anything is built, so a
//! spacing typed one digit too small gets a warning with the count and the memory instead of
//! an hour of swapping.

use glam::Vec3;
use spherode_core::pipeline::BoundaryKind;
use spherode_core::{Mesh, Pipeline, Result, SampleRequest};

/// More points than this earns a warning.
pub const WARN_POINTS: u64 = 10_000_000;
/// More bytes than this (2 GB) earns a warning.
pub const WARN_BYTES: u64 = 2_000_000_000;

/// Memory per simulated particle: the particle arrays (about 105 B), the neighbour lists (a
/// lattice particle has about 33 neighbours within two spacings, at 4 B each), the Verlet
/// skin's candidate lists (a third more at `sph.neighbor_skin` 0.1) and anchors, and the
/// solver's per-particle scratch (sort keys, permutation buffers). Peak resident memory over
/// particles of `spherode bench sph --particles 262144` (307,972 with walls) is 1,062 B with
/// the skin and 737 B without (740 B at 1.18M before the skin).
pub const BYTES_PER_PARTICLE: u64 = 1100;
/// Memory per sampled point: position and normal, three f32 each, as kept in memory and
/// written to PLY.
pub const BYTES_PER_POINT: u64 = 24;

/// An estimate of what something will hold.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeEstimate {
    /// What is counted: "particles" or "points".
    pub unit: &'static str,
    /// How many.
    pub count: u64,
    /// About how many bytes of memory they take.
    pub bytes: u64,
}

impl SizeEstimate {
    /// True past either limit.
    pub fn is_large(&self) -> bool {
        self.count > WARN_POINTS || self.bytes > WARN_BYTES
    }

    /// The warning for `what` (e.g. "scene.spacing = 0.001"), when the estimate is past a
    /// limit: the count, the memory, and `hint` (what to change).
    pub fn warning(&self, what: &str, hint: &str) -> Option<String> {
        self.is_large().then(|| {
            format!(
                "{what} makes about {} {}, about {} of memory; expect a long wait and a large file, or {hint}",
                thousands(self.count),
                self.unit,
                bytes(self.bytes)
            )
        })
    }
}

/// The most memory (and, optionally, particles or points) a request may take: past it, the
/// request is refused before anything is allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Bytes of memory the estimate may reach.
    pub max_bytes: u64,
    /// Particles or points the estimate may reach (none: only the memory limit counts).
    pub max_count: Option<u64>,
}

/// Used when `/proc/meminfo` cannot be read: 8 GB.
pub const FALLBACK_MAX_BYTES: u64 = 8_000_000_000;

/// Half of the machine's memory (`MemTotal` in `/proc/meminfo`), or [`FALLBACK_MAX_BYTES`]
/// where that file is missing or unreadable.
pub fn default_max_bytes() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| mem_total_bytes(&t))
        .map(|b| b / 2)
        .unwrap_or(FALLBACK_MAX_BYTES)
}

/// `MemTotal:  24683540 kB` → bytes.
fn mem_total_bytes(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

impl Limits {
    /// The limits for this machine, with `max_bytes` and `max_count` overriding the defaults
    /// (half the machine's memory, no count limit) where given.
    pub fn new(max_bytes: Option<u64>, max_count: Option<u64>) -> Self {
        Limits {
            max_bytes: max_bytes.unwrap_or_else(default_max_bytes),
            max_count,
        }
    }

    /// Refuses `estimate` past a limit, with `what` (e.g. "scene.spacing = 0.00001") and
    /// `hint` (what to change) in the message.
    pub fn check(&self, estimate: &SizeEstimate, what: &str, hint: &str) -> Result<()> {
        let over_count = self.max_count.is_some_and(|m| estimate.count > m);
        if estimate.bytes <= self.max_bytes && !over_count {
            return Ok(());
        }
        let limit = match self.max_count {
            Some(m) if over_count => format!(
                "the limit of {} {} (--max-particles)",
                thousands(m),
                estimate.unit
            ),
            _ => format!(
                "the limit of {} (--max-memory {}; half this machine's memory by default)",
                bytes(self.max_bytes),
                self.max_bytes
            ),
        };
        // A count that saturated (a domain of 1e30 m) is past any number worth printing.
        let size = if estimate.count == u64::MAX {
            format!("more {} than can be counted", estimate.unit)
        } else {
            format!(
                "about {} {}, about {} of memory",
                thousands(estimate.count),
                estimate.unit,
                bytes(estimate.bytes)
            )
        };
        Err(spherode_core::Error::Invalid(format!(
            "{what} would make {size}, past {limit}; refused before allocating anything: {hint}, or raise the limit"
        )))
    }
}

/// `1,234 particles, about 1 MB of memory`.
pub fn describe(estimate: &SizeEstimate) -> String {
    format!(
        "{} {}, about {} of memory",
        thousands(estimate.count),
        estimate.unit,
        bytes(estimate.bytes)
    )
}

/// The printed form of a byte count: `1.8 GB`, `640 MB`.
pub fn format_bytes(b: u64) -> String {
    bytes(b)
}

/// The hint for a lattice too fine.
pub const SPACING_HINT: &str =
    "use a coarser spacing (twice the spacing gives an eighth of the points)";
/// The hint for a count too high.
pub const COUNT_HINT: &str = "ask for fewer points";

/// The particles `p`'s scene will have: its fluid lattices, its wall layers, and its solids
/// filled at the scene spacing (their meshes are read to get their volume).
pub fn scene_estimate(p: &Pipeline) -> Result<SizeEstimate> {
    let s = p.scene.spacing;
    let lattice = |min: Vec3, max: Vec3| ((max - min) / s + 1e-3).floor().max(Vec3::ONE);
    let mut count = 0.0f64;
    for b in &p.scene.fluid {
        let n = lattice(b.min, b.max);
        count += n.x as f64 * n.y as f64 * n.z as f64;
    }
    if p.sph.boundary.kind == BoundaryKind::Particles {
        let n = lattice(p.scene.domain.min, p.scene.domain.max);
        let l = p.sph.boundary.layers as f64;
        let [x, y, z] = [n.x as f64, n.y as f64, n.z as f64];
        // The shell as a sum of slabs, not a difference of boxes, so a huge domain does not
        // cancel to zero.
        let mut walls =
            2.0 * l * (y + 2.0 * l) * (z + 2.0 * l) + x * 2.0 * l * (z + 2.0 * l) + x * y * 2.0 * l;
        if p.sph.boundary.open_top {
            walls -= (x + 2.0 * l) * l * (z + 2.0 * l);
        }
        count += walls;
    }
    for solid in &p.scene.solids {
        let mesh = spherode_sampling::load_mesh(&solid.mesh)?;
        let volume = mesh.signed_volume().abs() * (solid.scale as f64).powi(3);
        count += volume / (s as f64).powi(3);
    }
    let count = count.max(0.0) as u64;
    Ok(SizeEstimate {
        unit: "particles",
        count,
        bytes: count.saturating_mul(BYTES_PER_PARTICLE),
    })
}

/// The points sampler `sampler` will make of `mesh` for `request`: the count for surface
/// samplers, the mesh's volume over the spacing cubed for `volume`.
pub fn cloud_estimate(mesh: &Mesh, sampler: &str, request: &SampleRequest) -> SizeEstimate {
    // `volume` fills the mesh at the spacing; every other sampler makes `count` points.
    let count = match (sampler, request.spacing) {
        // A spacing of 0 or below is refused by the sampler itself; as a count it is endless.
        ("volume", Some(d)) if d > 0.0 => (mesh.signed_volume().abs() / (d as f64).powi(3)) as u64,
        ("volume", Some(_)) => u64::MAX,
        _ => request.count as u64,
    };
    SizeEstimate {
        unit: "points",
        count,
        bytes: count.saturating_mul(BYTES_PER_POINT),
    }
}

/// The estimate for a benchmark or scene of `count` particles.
pub fn particles_estimate(count: u64) -> SizeEstimate {
    SizeEstimate {
        unit: "particles",
        count,
        bytes: count.saturating_mul(BYTES_PER_PARTICLE),
    }
}

/// `12,345,678`.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// `1.8 GB`, `640 MB`.
fn bytes(b: u64) -> String {
    let b = b as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// The warning for sampler `name` making `estimate` for `request`, if it is large: the
/// spacing is blamed for `volume`, the count for the others.
pub fn sample_warning(
    name: &str,
    request: &SampleRequest,
    estimate: &SizeEstimate,
) -> Option<String> {
    match (name, request.spacing) {
        ("volume", Some(d)) => estimate.warning(
            &format!("sampling with volume at spacing {d}"),
            SPACING_HINT,
        ),
        _ => estimate.warning(
            &format!("sampling {} points with {name}", request.count),
            COUNT_HINT,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::FluidBlock;

    #[test]
    fn numbers_read_well() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(12_345_678), "12,345,678");
        assert_eq!(bytes(1_800_000_000), "1.8 GB");
        assert_eq!(bytes(640_000_000), "640 MB");
        assert_eq!(bytes(64_000), "64 kB");
    }

    #[test]
    fn meminfo_is_read_and_limits_refuse() {
        let t = "MemTotal:       24683540 kB\nMemFree: 1 kB\n";
        assert_eq!(mem_total_bytes(t), Some(24_683_540 * 1024));
        assert_eq!(mem_total_bytes("nothing"), None);
        assert!(default_max_bytes() > 0);
        let l = Limits::new(Some(1_000_000), None);
        let fits = 1_000_000 / BYTES_PER_PARTICLE;
        assert!(l.check(&particles_estimate(fits), "x", "y").is_ok());
        let e = l
            .check(&particles_estimate(fits + 1), "x", "y")
            .unwrap_err();
        assert!(e.to_string().contains("--max-memory"), "{e}");
        let l = Limits::new(None, Some(10));
        let e = l.check(&particles_estimate(11), "x", "y").unwrap_err();
        assert!(e.to_string().contains("--max-particles"), "{e}");
    }

    #[test]
    fn a_fine_scene_warns_and_a_coarse_one_does_not() {
        let mut p = Pipeline::default();
        p.scene.fluid = vec![FluidBlock {
            min: Vec3::ZERO,
            max: Vec3::splat(0.5),
            ..FluidBlock::default()
        }];
        p.scene.spacing = 0.02;
        let coarse = scene_estimate(&p).unwrap();
        // 25³ fluid plus the walls of a 50³ box, two layers, open top.
        let walls = 54u64.pow(3) - 50u64.pow(3) - 54 * 2 * 54;
        assert_eq!(coarse.count, 25u64.pow(3) + walls);
        assert!(coarse.warning("x", SPACING_HINT).is_none());
        p.scene.spacing = 0.002;
        let fine = scene_estimate(&p).unwrap();
        assert!(fine.count > 15_000_000, "{fine:?}");
        let w = fine.warning("scene.spacing = 0.002", SPACING_HINT).unwrap();
        assert!(w.contains("particles") && w.contains("GB"), "{w}");
    }

    #[test]
    fn volume_sampling_counts_the_mesh_volume() {
        // A unit cube as 12 triangles, wound outward.
        let v = [
            [0., 0., 0.],
            [1., 0., 0.],
            [1., 1., 0.],
            [0., 1., 0.],
            [0., 0., 1.],
            [1., 0., 1.],
            [1., 1., 1.],
            [0., 1., 1.],
        ];
        let mesh = Mesh {
            positions: v.iter().map(|&p| Vec3::from_array(p)).collect(),
            triangles: vec![
                [0, 2, 1],
                [0, 3, 2],
                [4, 5, 6],
                [4, 6, 7],
                [0, 1, 5],
                [0, 5, 4],
                [2, 3, 7],
                [2, 7, 6],
                [1, 2, 6],
                [1, 6, 5],
                [0, 4, 7],
                [0, 7, 3],
            ],
            ..Mesh::default()
        };
        assert!((mesh.signed_volume() - 1.0).abs() < 1e-9);
        let request = SampleRequest {
            count: 5,
            spacing: Some(0.004),
            seed: 1,
            normals: spherode_core::NormalSource::Face,
        };
        let e = cloud_estimate(&mesh, "volume", &request);
        // 1 / 0.004³, give or take the rounding of 0.004 to f32.
        assert!(e.count.abs_diff(15_625_000) < 10, "{e:?}");
        assert!(e.warning("--spacing 0.004", SPACING_HINT).is_some());
        assert_eq!(cloud_estimate(&mesh, "alias", &request).count, 5);
    }

    #[test]
    fn the_readme_volume_example_is_sized_right() {
        let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/bunny.obj");
        let mesh = spherode_sampling::load_mesh(std::path::Path::new(bunny)).unwrap();
        let request = |d: f32| SampleRequest {
            count: 100_000,
            spacing: Some(d),
            seed: 1,
            normals: spherode_core::NormalSource::Face,
        };
        // The spacing the README once showed: tens of millions of points.
        let fine = cloud_estimate(&mesh, "volume", &request(0.002));
        let w = sample_warning("volume", &request(0.002), &fine).expect("0.002 warns");
        assert!(w.contains("spacing 0.002") && w.contains("coarser"), "{w}");
        // The README's spacing now: well under a million.
        let readme = cloud_estimate(&mesh, "volume", &request(0.01));
        assert!(readme.count < 1_000_000, "{readme:?}");
        assert!(sample_warning("volume", &request(0.01), &readme).is_none());
        println!(
            "bunny volume fill: {} points at 0.002, {} at 0.01",
            fine.count, readme.count
        );
    }
}
