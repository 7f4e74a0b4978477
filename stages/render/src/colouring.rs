//! Particles as splats: which ones are drawn, their colours, orientations and sizes.

use crate::camera::camera_for;
use crate::colormap::viridis;
use glam::Vec3;
use spherode_core::pipeline::{ColorBy, RenderSettings};
use spherode_core::{Aabb, Frame, Phase, SplatCloud};

/// A fluid particle counts as surface when its colour-field normal is at least this fraction
/// of the frame's largest one. Relative, so it holds whatever scaling the solver gives the
/// colour field (Müller's 1/m or Akinci's h-scaled, dimensionless form): interior particles
/// have near-zero normals, surface ones are within a factor of a few of the maximum.
pub const SURFACE_THRESHOLD: f32 = 0.3;

/// Splats for a frame, seen from the camera [`camera_for`] gives for the particles' bounds
/// (splats without a meaningful normal face that camera's eye).
pub fn splats_from_frame(frame: &Frame, settings: &RenderSettings) -> SplatCloud {
    let bounds = Aabb::from_points(
        frame
            .particles
            .position
            .iter()
            .map(|p| Vec3::from(*p))
            .collect::<Vec<_>>()
            .iter(),
    );
    let eye = camera_for(settings, &bounds).eye;
    splats_from_frame_facing(frame, settings, eye)
}

/// Splats for a frame whose unoriented splats face `eye`.
///
/// - Boundary particles are skipped unless `show_boundary`.
/// - With `surface_only`, fluid particles whose colour-field normal is below
///   [`SURFACE_THRESHOLD`] of the maximum are skipped.
/// - Fluid and sediment splats lie along their colour-field normal where it is strong enough
///   to mark a surface, and face the eye otherwise (interior particles seen through gaps).
///   Solid and boundary splats use their normal when they have one.
/// - Fluid and sediment are coloured by phase or through viridis by speed, pressure or
///   density (range from `color_range`, else the drawn particles' range, speed from 0);
///   solids and walls keep their phase colours.
/// - Radius: `spacing · radius_scale`.
pub fn splats_from_frame_facing(frame: &Frame, settings: &RenderSettings, eye: Vec3) -> SplatCloud {
    let p = frame.particles;
    let n = p.len();
    let max_normal = (0..n)
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .map(|i| p.normal[i].length())
        .fold(0.0f32, f32::max);
    let cut = SURFACE_THRESHOLD * max_normal;
    let strong = |i: usize| max_normal > 0.0 && p.normal[i].length() >= cut;
    let keep = |i: usize| match p.phase[i] {
        Phase::Boundary => settings.show_boundary,
        Phase::Fluid => !settings.surface_only || strong(i),
        Phase::Solid | Phase::Sediment => true,
    };
    let drawn: Vec<usize> = (0..n)
        .filter(|&i| keep(i) && p.position[i].is_finite())
        .collect();

    let field = |i: usize| -> Option<f32> {
        match settings.color_by {
            ColorBy::Phase => None,
            ColorBy::Speed => Some(p.velocity[i].length()),
            ColorBy::Pressure => Some(p.pressure[i]),
            ColorBy::Density => Some(p.density[i]),
            ColorBy::ErodedDepth => Some(p.eroded_depth(i, frame.spacing)),
        }
    };
    let colored = |i: usize| match settings.color_by {
        ColorBy::ErodedDepth => p.phase[i] == Phase::Solid,
        _ => p.phase[i].is_dynamic(),
    };
    let (lo, hi) = match settings.color_range {
        Some([a, b]) => (a, b),
        None => {
            let values = drawn
                .iter()
                .filter(|&&i| colored(i))
                .filter_map(|&i| field(i));
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for v in values.filter(|v| v.is_finite()) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
            if matches!(settings.color_by, ColorBy::Speed | ColorBy::ErodedDepth) {
                lo = 0.0;
            }
            (lo, hi)
        }
    };
    let span = if hi > lo { hi - lo } else { 1.0 };

    let c = &settings.colors;
    let radius = (frame.spacing * settings.radius_scale).max(f32::MIN_POSITIVE);
    let mut out = SplatCloud::default();
    for &i in &drawn {
        let pos = Vec3::from(p.position[i]);
        let facing = (eye - pos).normalize_or(Vec3::Z);
        let own = Vec3::from(p.normal[i]);
        let normal = match p.phase[i] {
            Phase::Fluid | Phase::Sediment if strong(i) => own.normalize_or(facing),
            Phase::Fluid | Phase::Sediment => facing,
            Phase::Solid | Phase::Boundary => own.normalize_or(facing),
        };
        let color = match (colored(i), field(i)) {
            (true, Some(v)) => viridis((v - lo) / span),
            _ => match p.phase[i] {
                Phase::Fluid => c.fluid,
                Phase::Solid => c.solid,
                Phase::Sediment => c.sediment,
                Phase::Boundary => c.boundary,
            },
        };
        out.positions.push(pos);
        out.normals.push(normal);
        out.colors.push(color);
        out.radii.push(radius);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::{Particles, Vec3A};

    fn particles() -> Particles {
        let mut p = Particles::default();
        p.push(Vec3A::ZERO, Vec3A::ZERO, 1.0, Phase::Fluid); // interior
        p.push(Vec3A::X, Vec3A::new(2.0, 0.0, 0.0), 1.0, Phase::Fluid); // surface
        p.normal[1] = Vec3A::new(0.0, 5.0, 0.0);
        p.push(Vec3A::Y, Vec3A::ZERO, 1.0, Phase::Solid);
        p.push(Vec3A::Z, Vec3A::ZERO, 1.0, Phase::Boundary);
        p
    }

    fn frame(p: &Particles) -> Frame<'_> {
        Frame {
            index: 0,
            time: 0.0,
            steps: 0,
            particles: p,
            spacing: 0.1,
        }
    }

    #[test]
    fn phases_boundary_and_surface_selection() {
        let p = particles();
        let s = RenderSettings::default();
        let eye = Vec3::new(0.0, 0.0, 10.0);
        let all = splats_from_frame_facing(&frame(&p), &s, eye);
        assert_eq!(all.len(), 3, "boundary hidden by default");
        assert_eq!(all.colors[0], s.colors.fluid);
        assert_eq!(all.colors[2], s.colors.solid);
        assert!((all.radii[0] - 0.1 * s.radius_scale).abs() < 1e-7);
        assert!(
            (all.normals[0] - Vec3::Z).length() < 1e-6,
            "interior faces the eye"
        );
        assert_eq!(
            all.normals[1],
            Vec3::Y,
            "surface follows its colour-field normal"
        );
        let surf = RenderSettings {
            surface_only: true,
            show_boundary: true,
            ..Default::default()
        };
        let only = splats_from_frame_facing(&frame(&p), &surf, eye);
        assert_eq!(only.positions, vec![Vec3::X, Vec3::Y, Vec3::Z]);
        assert_eq!(only.colors[2], s.colors.boundary);
    }

    #[test]
    fn speed_goes_through_the_colormap_from_zero() {
        let p = particles();
        let s = RenderSettings {
            color_by: ColorBy::Speed,
            ..Default::default()
        };
        let out = splats_from_frame(&frame(&p), &s);
        assert_eq!(out.colors[0], viridis(0.0));
        assert_eq!(out.colors[1], viridis(1.0));
        assert_eq!(out.colors[2], s.colors.solid);
        let fixed = RenderSettings {
            color_range: Some([0.0, 4.0]),
            ..s
        };
        assert_eq!(
            splats_from_frame(&frame(&p), &fixed).colors[1],
            viridis(0.5)
        );
    }

    #[test]
    fn eroded_depth_colours_solids_only_from_zero() {
        let mut p = particles();
        p.push(Vec3A::new(0.0, 2.0, 0.0), Vec3A::ZERO, 1.0, Phase::Solid);
        p.push(Vec3A::new(0.0, 3.0, 0.0), Vec3A::ZERO, 1.0, Phase::Solid);
        // Particle 2: untouched surface; 4: exposed 0.05 m deep and worn through half its
        // cell (0.1 m); 5: deep inside, whole (it only shows between splats).
        p.sediment[2] = 1.0;
        p.depth[4] = 0.05;
        p.sediment[4] = 0.5;
        p.depth[5] = 0.2;
        p.sediment[5] = 1.0;
        let s = RenderSettings {
            color_by: ColorBy::ErodedDepth,
            ..Default::default()
        };
        let out = splats_from_frame_facing(&frame(&p), &s, Vec3::new(0.0, 0.0, 10.0));
        assert_eq!(out.colors[0], s.colors.fluid, "fluid keeps its colour");
        assert_eq!(
            out.colors[2],
            viridis(0.0),
            "an unworn surface is the low end"
        );
        assert_eq!(
            out.colors[3],
            viridis(1.0),
            "the deepest wear is the high end"
        );
    }
}
