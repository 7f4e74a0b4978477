//! spherode-export: files other tools read.
//!
//! Point clouds as PLY ([`write_cloud_ply`], [`read_cloud_ply`]); per-frame particle
//! snapshots as PLY and VTK PolyData, registered as exporters `ply` and `vtk` (the latter
//! also keeps a ParaView `.pvd` collection with every frame's time). Snapshots carry each
//! particle's stable `id`. Every file is written to a temporary name and renamed, so an
//! interrupted run leaves no torn file.

mod cloud_ply;
mod exporters;
mod particles_ply;
mod ply_common;
mod pvd;
mod vtk;

pub use cloud_ply::{read_cloud_ply, write_cloud_ply};
pub use exporters::{register_builtin, PlyExporter, SnapshotParams, VtkExporter};
pub use particles_ply::{read_particles_ply, write_particles_ply};
pub use pvd::{read_pvd, PvdEntry, PvdSeries};
pub use vtk::{read_particles_vtp, write_particles_vtp};
