//! PNG plots of a comparison: time per phase as bars, a metric against time, and a strip of
//! each variant's last frame. Text uses the DejaVu Sans font shipped in `assets/fonts/`.

use super::{Measured, VariantResult};
use plotters::prelude::*;
use spherode_core::Image;
use spherode_run::dam_break::martin_moyce;
use std::path::Path;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
const PALETTE: [RGBColor; 6] = [
    RGBColor(68, 119, 170),
    RGBColor(238, 102, 119),
    RGBColor(34, 136, 51),
    RGBColor(204, 187, 68),
    RGBColor(102, 204, 238),
    RGBColor(170, 51, 119),
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in, so registering it cannot fail at run time.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

type Plot<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// A variant's label, its (x, y) points and what they measure.
type Series<'a> = (&'a str, &'a Vec<(f64, f64)>, &'a str);

/// Writes `phases.png`, `metric.png` (simulations) and `frames.png` (when frames exist).
pub fn write(out: &Path, rows: &[VariantResult]) -> anyhow::Result<()> {
    register_font();
    let save = |name: &str, rgb: Vec<u8>, w: u32, h: u32| -> anyhow::Result<()> {
        spherode_render::write_png(&out.join(name), &rgb_to_image(&rgb, w, h))?;
        Ok(())
    };
    let (w, h) = (960u32, 540u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    phases(&mut buf, w, h, rows).map_err(|e| anyhow::anyhow!("plotting phases.png: {e}"))?;
    save("phases.png", buf, w, h)?;
    if matches!(rows[0].measured, Measured::Sim(_)) {
        let mut buf = vec![255u8; (w * h * 3) as usize];
        metric(&mut buf, w, h, rows).map_err(|e| anyhow::anyhow!("plotting metric.png: {e}"))?;
        save("metric.png", buf, w, h)?;
    }
    if let Some((rgb, sw, sh)) = strip(rows) {
        save("frames.png", rgb, sw, sh)?;
    }
    Ok(())
}

fn rgb_to_image(rgb: &[u8], w: u32, h: u32) -> Image {
    let mut rgba = Vec::with_capacity(rgb.len() / 3 * 4);
    for px in rgb.chunks_exact(3) {
        rgba.extend_from_slice(&[px[0], px[1], px[2], 255]);
    }
    Image {
        width: w,
        height: h,
        rgba,
    }
}

/// Per variant, the segments of its bar: (name, ms).
fn segments(r: &VariantResult) -> Vec<(&'static str, f64)> {
    match &r.measured {
        Measured::Sim(s) => vec![
            ("neighbors", s.ms.neighbors),
            ("density", s.ms.density),
            ("forces", s.ms.forces),
            ("pressure", s.ms.pressure),
            ("integrate", s.ms.integrate),
            ("erosion", s.ms.erosion),
        ],
        Measured::Sample(s) => vec![("sampling", 1e3 * s.seconds)],
        Measured::Render(s) => vec![("rendering", s.ms)],
    }
}

fn phases(buf: &mut [u8], w: u32, h: u32, rows: &[VariantResult]) -> Plot<()> {
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let top = rows
        .iter()
        .map(|r| segments(r).iter().map(|s| s.1).sum::<f64>())
        .fold(0.0, f64::max)
        .max(1e-6)
        * 1.15;
    let n = rows.len();
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "time per phase (median ms per step or run)",
            ("sans-serif", 22),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5f64..n as f64 - 0.5, 0f64..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                labels.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("ms")
        .draw()?;
    let names: Vec<&str> = segments(&rows[0]).iter().map(|s| s.0).collect();
    for (k, name) in names.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let bars: Vec<Rectangle<(f64, f64)>> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let seg = segments(r);
                let below: f64 = seg[..k].iter().map(|s| s.1).sum();
                let x = i as f64;
                Rectangle::new(
                    [(x - 0.3, below), (x + 0.3, below + seg[k].1)],
                    color.filled(),
                )
            })
            .collect();
        chart
            .draw_series(bars)?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()?;
    root.present()?;
    Ok(())
}

fn metric(buf: &mut [u8], w: u32, h: u32, rows: &[VariantResult]) -> Plot<()> {
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let series: Vec<Series> = rows
        .iter()
        .filter_map(|r| match &r.measured {
            Measured::Sim(s) => Some((r.label.as_str(), &s.series, s.series_name)),
            _ => None,
        })
        .collect();
    let dam = series[0].2.starts_with("surge");
    let simulated = series.iter().flat_map(|s| s.1.iter());
    let x1 = simulated.clone().map(|p| p.0).fold(1e-9, f64::max) * if dam { 1.1 } else { 1.0 };
    // The reference only over the simulated range.
    let reference: Vec<(f64, f64)> = if dam {
        martin_moyce()
            .iter()
            .copied()
            .filter(|p| p.0 <= x1)
            .collect()
    } else {
        Vec::new()
    };
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(_, y) in simulated.chain(reference.iter()) {
        if y.is_finite() {
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !(y0.is_finite() && y1 > y0) {
        y0 = 0.0;
        y1 = 1.0;
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(series[0].2, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..x1, y0..y1 + 0.05 * (y1 - y0))?;
    chart
        .configure_mesh()
        .x_desc(if dam { "T" } else { "t (s)" })
        .draw()?;
    for (k, (label, s, _)) in series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(s.iter().copied(), color.stroke_width(2)))?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
            });
    }
    if dam {
        chart
            .draw_series(reference.iter().map(|&p| Circle::new(p, 4, BLACK.filled())))?
            .label("Martin & Moyce 1952")
            .legend(|(x, y)| Circle::new((x + 8, y), 4, BLACK.filled()));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()?;
    root.present()?;
    Ok(())
}

/// The variants' last frames side by side at a common height, labelled.
fn strip(rows: &[VariantResult]) -> Option<(Vec<u8>, u32, u32)> {
    let images: Vec<(&str, &Image)> = rows
        .iter()
        .filter_map(|r| r.image.as_ref().map(|i| (r.label.as_str(), i)))
        .collect();
    if images.is_empty() {
        return None;
    }
    let th = 240u32;
    let widths: Vec<u32> = images
        .iter()
        .map(|(_, i)| (i.width * th / i.height.max(1)).max(1))
        .collect();
    let total: u32 = widths.iter().sum::<u32>() + 4 * (images.len() as u32 - 1);
    let label_h = 28u32;
    let h = th + label_h;
    let mut rgb = vec![255u8; (total * h * 3) as usize];
    let mut x0 = 0u32;
    for ((_, img), &tw) in images.iter().zip(&widths) {
        for y in 0..th {
            for x in 0..tw {
                let sx = x * img.width / tw;
                let sy = y * img.height / th;
                let p = img.pixel(sx.min(img.width - 1), sy.min(img.height - 1));
                let o = (((y + label_h) * total + x0 + x) * 3) as usize;
                rgb[o..o + 3].copy_from_slice(&p[..3]);
            }
        }
        x0 += tw + 4;
    }
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (total, h)).into_drawing_area();
        let mut x = 0i32;
        for ((label, _), &tw) in images.iter().zip(&widths) {
            let _ = root.draw_text(
                label,
                &("sans-serif", 18).into_font().color(&BLACK),
                (x + 6, 5),
            );
            x += tw as i32 + 4;
        }
        let _ = root.present();
    }
    Some((rgb, total, h))
}
