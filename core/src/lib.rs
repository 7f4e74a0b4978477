//! spherode-core: the vocabulary every spherode crate shares.
//!
//! Data ([`Particles`], [`Mesh`], [`PointCloud`], [`Neighborhoods`]), the stage traits that
//! every algorithm implements, the [`Registry`] that maps stage names to factories, the RON
//! [`pipeline`] schema, and the plugin host. Nothing heavy lives here (no wgpu), so every
//! other crate can depend on it.

pub mod aabb;
pub mod atomic_file;
pub mod camera;
pub mod error;
pub mod frame;
pub mod image;
pub mod mesh;
pub mod neighborhoods;
pub mod particles;
pub mod pipeline;
pub mod plugin_host;
pub mod point_cloud;
pub mod registry;
pub mod stages;
mod string_enum;
pub mod world;

pub use aabb::Aabb;
pub use camera::Camera;
pub use error::{Error, Location, Result};
pub use frame::{Frame, SplatCloud};
pub use glam::{Vec3, Vec3A};
pub use image::Image;
pub use mesh::Mesh;
pub use neighborhoods::Neighborhoods;
pub use particles::{Particles, Phase};
pub use pipeline::Pipeline;
pub use point_cloud::PointCloud;
pub use registry::{Origin, Registry};
pub use stages::*;
pub use world::World;
