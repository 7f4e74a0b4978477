//! `spherode render CLOUD.ply`: draw any PLY point cloud to a PNG.

use crate::out::outln;
use crate::output_path;
use glam::Vec3;
use spherode_core::pipeline::{CameraSpec, RenderSettings, StageSpec};
use spherode_core::Registry;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `spherode render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The point cloud (PLY with x y z, optionally nx ny nz and red green blue). Without
    /// normals they are estimated by PCA over nearest neighbours.
    pub cloud: PathBuf,
    /// Renderer: splat, hq_splat, sphere_impostor or cpu_splat (the fallback without a GPU).
    #[arg(long, default_value = "splat")]
    pub renderer: String,
    /// Image width in pixels.
    #[arg(long, default_value_t = 960)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 540)]
    pub height: u32,
    /// Eye position x,y,z; without it the camera frames the cloud.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point looked at x,y,z (default: the cloud's centre).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long, default_value_t = 40.0)]
    pub fov: f32,
    /// Splat radius in metres (default: from the points' spacing).
    #[arg(long)]
    pub radius: Option<f32>,
    /// Output PNG (default: the cloud's name with .png).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Parses `x,y,z`.
fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not x,y,z"));
    }
    let mut v = [0.0f32; 3];
    for (o, p) in v.iter_mut().zip(&parts) {
        *o = p
            .parse()
            .map_err(|_| format!("'{p}' in '{s}' is not a number"))?;
        if !o.is_finite() {
            return Err(format!("'{p}' in '{s}' is not finite"));
        }
    }
    Ok(Vec3::from_array(v))
}

/// Reads the cloud, makes splats, renders with the chosen renderer (falling back to
/// `cpu_splat` without a GPU, with a warning) and writes the PNG.
pub fn run(args: &RenderArgs, registry: &Registry, quiet: bool) -> anyhow::Result<()> {
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| args.cloud.with_extension("png"));
    output_path::check(&out, &args.cloud)?;
    let cloud = spherode_export::read_cloud_ply(&args.cloud)?;
    if cloud.is_empty() {
        anyhow::bail!("{}: the cloud has no points", args.cloud.display());
    }
    let estimated = !cloud.has_normals();
    let splats = spherode_render::splats_from_cloud(&cloud, args.radius);
    let bounds = cloud.bounds();
    let camera = args.eye.map(|eye| {
        let target = args.target.unwrap_or_else(|| bounds.center());
        let dir = (target - eye).normalize_or_zero();
        let up = if dir.cross(Vec3::Y).length_squared() < 1e-6 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        CameraSpec {
            eye,
            target,
            up,
            fov: args.fov,
        }
    });
    if args.target.is_some() && args.eye.is_none() {
        anyhow::bail!("--target needs --eye");
    }
    let settings = RenderSettings {
        renderer: StageSpec::named(&args.renderer),
        width: args.width,
        height: args.height,
        camera,
        fov: args.fov,
        ..Default::default()
    };
    let camera = spherode_render::camera_for(&settings, &bounds);
    let (mut renderer, warning) =
        spherode_render::renderer_with_fallback(registry, &settings.renderer)?;
    if let Some(w) = warning {
        eprintln!("{w}");
    }
    let start = Instant::now();
    let image = renderer.render(&splats, &camera, &settings.lighting)?;
    let took = start.elapsed();
    spherode_render::write_png(&out, &image)?;
    if !quiet {
        outln!(
            "{}: {} splats{} with {} at {}x{} in {:.1} ms",
            out.display(),
            splats.len(),
            if estimated { " (PCA normals)" } else { "" },
            renderer.name(),
            image.width,
            image.height,
            took.as_secs_f64() * 1e3
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_parse_and_bad_ones_explain() {
        assert_eq!(parse_vec3("1,-2.5, 3").unwrap(), Vec3::new(1.0, -2.5, 3.0));
        assert!(parse_vec3("1,2").unwrap_err().contains("x,y,z"));
        assert!(parse_vec3("1,a,2").unwrap_err().contains("'a'"));
    }
}
