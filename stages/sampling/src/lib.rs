//! spherode-sampling: triangle meshes in, point clouds out.
//!
//! [`load_mesh`] reads OBJ (through tobj), STL (binary or ASCII, through stl_io) and PLY
//! (through ply-rs-bw) meshes, telling them apart by content and extension, with errors that
//! name the file (and line, where the format has lines). Five
//! samplers register under kind `sampler`: `seed_linear` (the original design's linear walk,
//! kept for comparison), `cdf`, `alias` (the default), `poisson_disk` (Yuksel's sample
//! elimination) and `volume` (a lattice inside a closed mesh, with a fast winding-number
//! inside test). [`place_solid`] turns a pipeline's solid into world-space particles.
//! Every sampler is parallel and gives the same points for a seed on any number of threads.

pub mod bvh;
pub mod grid;
mod mesh_format;
mod mesh_load;
mod obj_load;
mod obj_scan;
pub mod pickers;
mod place;
mod ply_load;
pub mod poisson;
mod rng;
mod samplers;
pub mod shapes;
mod stl_load;
pub mod surface;
pub mod volume;
pub mod weld;

pub use mesh_format::{MeshFormat, SUPPORTED_MESH_FORMATS};
pub use mesh_load::{drop_degenerate, load_mesh, parse_mesh};
pub use obj_load::{load_obj, parse_obj};
pub use place::{place_solid, transform_mesh};
pub use ply_load::parse_ply_mesh;
pub use samplers::{
    PickMethod, PoissonDiskSampler, PoissonParams, SurfaceSampler, VolumeSampler,
    VolumeSamplerParams,
};
pub use stl_load::parse_stl;

use spherode_core::registry::{parse_params, SamplerKind};
use spherode_core::Registry;

/// The sampler used when none is named.
pub const DEFAULT_SAMPLER: &str = "alias";

/// Parameters of the surface samplers: none, but unknown keys are still an error.
#[derive(Debug, Clone, Copy, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers the five built-in samplers under kind `sampler`.
pub fn register_builtin(reg: &mut Registry) {
    let surface: [(PickMethod, &str); 3] = [
        (
            PickMethod::SeedLinear,
            "the original linear walk over areas, O(T) per sample (for comparison)",
        ),
        (
            PickMethod::Cdf,
            "uniform surface samples; cumulative areas + binary search",
        ),
        (
            PickMethod::Alias,
            "uniform surface samples; Walker/Vose alias table, O(1) (default)",
        ),
    ];
    for (method, summary) in surface {
        reg.builtin::<SamplerKind>(method.name(), summary, move |params| {
            parse_params::<NoParams>("sampler", method.name(), params)?;
            Ok(Box::new(SurfaceSampler { method }))
        });
    }
    reg.builtin::<SamplerKind>(
        "poisson_disk",
        "blue-noise surface samples of an exact count (Yuksel 2015 sample elimination)",
        |params| {
            let params = parse_params::<PoissonParams>("sampler", "poisson_disk", params)?;
            Ok(Box::new(PoissonDiskSampler { params }))
        },
    );
    reg.builtin::<SamplerKind>(
        "volume",
        "lattice points filling a closed mesh (fast generalized winding number)",
        |params| {
            let params = parse_params::<VolumeSamplerParams>("sampler", "volume", params)?;
            Ok(Box::new(VolumeSampler { params }))
        },
    );
}
