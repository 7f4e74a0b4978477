//! Point clouds as PLY: `x y z nx ny nz` floats, plus `red green blue` uchars when the cloud
//! has colours — the layout MeshLab, CloudCompare and Open3D read without options.

use crate::ply_common::{has_property, header, read_ply, write_ply};
use glam::Vec3;
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult, ScalarType};
use spherode_core::{Error, Location, PointCloud, Result};
use std::path::Path;

#[derive(Debug, Clone, Copy, Default)]
struct CloudVertex {
    p: [f32; 3],
    n: [f32; 3],
    c: [u8; 3],
}

impl PropertyAccess for CloudVertex {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.p[0],
            "y" => &mut self.p[1],
            "z" => &mut self.p[2],
            "nx" => &mut self.n[0],
            "ny" => &mut self.n[1],
            "nz" => &mut self.n[2],
            "red" | "green" | "blue" | "diffuse_red" | "diffuse_green" | "diffuse_blue" => {
                let k = match name.trim_start_matches("diffuse_") {
                    "red" => 0,
                    "green" => 1,
                    _ => 2,
                };
                return match property.to_u8_color_lossy() {
                    Some(v) => {
                        self.c[k] = v;
                        PropertyAccessResult::Set
                    }
                    None => PropertyAccessResult::UnsupportedType,
                };
            }
            _ => return PropertyAccessResult::Ignored,
        };
        match property.to_f32_lossy() {
            Some(v) => {
                *slot = v;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::UnsupportedType,
        }
    }

    fn get_float(&self, name: &str) -> Option<f32> {
        match name {
            "x" => Some(self.p[0]),
            "y" => Some(self.p[1]),
            "z" => Some(self.p[2]),
            "nx" => Some(self.n[0]),
            "ny" => Some(self.n[1]),
            "nz" => Some(self.n[2]),
            _ => None,
        }
    }

    fn get_uchar(&self, name: &str) -> Option<u8> {
        match name {
            "red" => Some(self.c[0]),
            "green" => Some(self.c[1]),
            "blue" => Some(self.c[2]),
            _ => None,
        }
    }
}

/// Writes `cloud` to `path` as PLY (binary little-endian unless `ascii`), through a temporary
/// file that is renamed into place, so a reader never sees half a file.
pub fn write_cloud_ply(path: &Path, cloud: &PointCloud, ascii: bool) -> Result<()> {
    let n = cloud.len();
    if cloud.normals.len() != n {
        return Err(Error::Input(format!(
            "{}: cloud has {n} points but {} normals",
            path.display(),
            cloud.normals.len()
        )));
    }
    if let Some(c) = cloud.colors.as_ref().filter(|c| c.len() != n) {
        return Err(Error::Input(format!(
            "{}: cloud has {n} points but {} colours",
            path.display(),
            c.len()
        )));
    }
    let mut props: Vec<(&str, ScalarType)> = ["x", "y", "z", "nx", "ny", "nz"]
        .map(|n| (n, ScalarType::Float))
        .into();
    if cloud.colors.is_some() {
        props.extend(["red", "green", "blue"].map(|n| (n, ScalarType::UChar)));
    }
    let h = header(ascii, "vertex", n, &props, "written by spherode");
    let items = (0..n).map(|i| CloudVertex {
        p: cloud.positions[i].to_array(),
        n: cloud.normals[i].to_array(),
        c: cloud.colors.as_ref().map_or([0; 3], |c| c[i]),
    });
    write_ply(path, &h, "vertex", items)
}

/// Reads a point cloud from a PLY file (any encoding; float or double coordinates). Normals
/// are zero and colours absent when the file lacks them. Errors name the file.
pub fn read_cloud_ply(path: &Path) -> Result<PointCloud> {
    let (h, items) = read_ply::<CloudVertex>(path, "vertex")?;
    for axis in ["x", "y", "z"] {
        if !has_property(&h, "vertex", axis) {
            return Err(Error::parse(
                Location::file(path),
                format!("PLY vertex element has no '{axis}' property"),
            ));
        }
    }
    let has_colors = has_property(&h, "vertex", "red") || has_property(&h, "vertex", "diffuse_red");
    Ok(PointCloud {
        positions: items.iter().map(|v| Vec3::from(v.p)).collect(),
        normals: items.iter().map(|v| Vec3::from(v.n)).collect(),
        colors: has_colors.then(|| items.iter().map(|v| v.c).collect()),
    })
}
