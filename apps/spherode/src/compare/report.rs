//! `summary.csv` and `report.md` for a comparison, one row per variant.

use super::machine::{build_profile, machine};
use super::sim_variant::SimResult;
use super::variants::Axis;
use super::{CompareArgs, Measured, VariantResult};
use spherode_core::atomic_file::write_bytes_atomic;
use std::fmt::Write as _;
use std::path::Path;

/// Writes both files from the rows finished so far (so Ctrl-C keeps them).
pub fn write(
    out: &Path,
    axes: &[Axis],
    rows: &[VariantResult],
    args: &CompareArgs,
) -> anyhow::Result<()> {
    let (header, lines) = csv_rows(rows);
    let mut csv = format!("variant,{header}\n");
    for (r, line) in rows.iter().zip(lines) {
        let _ = writeln!(csv, "\"{}\",{line}", r.label);
    }
    write_bytes_atomic(&out.join("summary.csv"), csv.as_bytes())?;

    let mut md = String::new();
    let _ = writeln!(md, "# spherode compare: {}\n", args.pipeline.display());
    let _ = writeln!(md, "- machine: {}", machine());
    let _ = writeln!(md, "- build profile: {}", build_profile());
    let _ = writeln!(md, "- threads: {}", rayon::current_num_threads());
    let _ = writeln!(md, "- repeats: {} (times are medians)", args.repeat);
    if matches!(rows[0].measured, Measured::Sim(_)) {
        match args.duration {
            Some(d) => {
                let _ = writeln!(md, "- simulated time per repeat: {d} s");
            }
            None => {
                let _ = writeln!(md, "- steps per repeat: {}", args.steps);
            }
        }
    }
    for a in axes {
        let _ = writeln!(md, "- varied `{}`: {}", a.key, a.values.join(", "));
    }
    let _ = writeln!(md, "\n{}", table(rows));
    let _ = writeln!(md, "{}", explanation(&rows[0].measured));
    let _ = writeln!(md, "\n![time per phase](phases.png)\n");
    if matches!(rows[0].measured, Measured::Sim(_)) {
        let _ = writeln!(md, "![metric against time](metric.png)\n");
    }
    if rows.iter().any(|r| r.image.is_some()) {
        let _ = writeln!(md, "![last frame of each variant](frames.png)");
    }
    write_bytes_atomic(&out.join("report.md"), md.as_bytes())?;
    Ok(())
}

/// The comparison as one JSON object: the pipeline, the axes, the output folder, and one
/// object per variant with the columns of `summary.csv` (numbers as numbers, empty cells as
/// null).
pub fn json(
    out: &Path,
    axes: &[Axis],
    rows: &[VariantResult],
    args: &CompareArgs,
) -> serde_json::Value {
    let (header, lines) = csv_rows(rows);
    let names: Vec<&str> = header.split(',').collect();
    let variants: Vec<serde_json::Value> = rows
        .iter()
        .zip(lines)
        .map(|(r, line)| {
            let mut obj = serde_json::Map::new();
            obj.insert("variant".into(), r.label.clone().into());
            for (name, cell) in names.iter().zip(line.split(',')) {
                let value = match cell.parse::<f64>() {
                    Ok(x) if x.is_finite() => serde_json::json!(x),
                    _ if cell.is_empty() => serde_json::Value::Null,
                    _ => serde_json::json!(cell),
                };
                obj.insert((*name).to_string(), value);
            }
            serde_json::Value::Object(obj)
        })
        .collect();
    serde_json::json!({
        "pipeline": args.pipeline,
        "out": out,
        "mode": match rows[0].measured {
            Measured::Sim(_) => "simulation",
            Measured::Sample(_) => "sampling",
            Measured::Render(_) => "rendering",
        },
        "varied": axes.iter().map(|a| serde_json::json!({"key": a.key, "values": a.values})).collect::<Vec<_>>(),
        "repeats": args.repeat,
        "build_profile": build_profile(),
        "threads": rayon::current_num_threads(),
        "variants": variants,
    })
}

fn explanation(m: &Measured) -> &'static str {
    match m {
        Measured::Sim(_) => {
            "Wall s / sim s is the work a user waits for: the steps' wall time per simulated \
             second (ms/step alone favours a solver whose steps are short). Accuracy columns \
             compare each variant's end state with the first variant's: the relative \
             kinetic-energy difference and the shift of the fluid's centre of mass, which mean \
             most when every variant ran to the same time (`--duration`). For a dam break, Z is \
             the surge front over the column width at dimensionless time T = t·√(2g/a), beside \
             Martin & Moyce (1952) at the same T."
        }
        Measured::Sample(_) => {
            "Distances to the mesh are over the mesh's bounding-box diagonal (for up to 2,000 \
             points); spacing is the nearest-neighbor distance between output points."
        }
        Measured::Render(_) => {
            "Differences are against the first variant's image: the mean absolute channel \
             difference, and the share of pixels off by more than 10 %."
        }
    }
}

fn ke_and_com(base: &SimResult, r: &SimResult) -> (f64, f64) {
    let ke = if base.kinetic_energy.abs() > 0.0 {
        (r.kinetic_energy - base.kinetic_energy) / base.kinetic_energy
    } else {
        r.kinetic_energy
    };
    let d: f64 = (0..3)
        .map(|k| (r.center_of_mass[k] - base.center_of_mass[k]).powi(2))
        .sum();
    (ke, d.sqrt())
}

fn csv_rows(rows: &[VariantResult]) -> (&'static str, Vec<String>) {
    match &rows[0].measured {
        Measured::Sim(base) => (
            "particles,steps,ms_neighbors,ms_density,ms_forces,ms_pressure,ms_integrate,ms_erosion,ms_total,particle_steps_per_s,sim_time,density_error,kinetic_energy,ke_rel_diff_vs_first,com_shift_vs_first_m,dam_break_T,dam_break_Z,reference_Z,pressure_iterations,divergence_iterations,compression_mean,compression_max,wall_s_per_sim_s",
            rows.iter()
                .filter_map(|r| match &r.measured {
                    Measured::Sim(s) => {
                        let (ke, com) = ke_and_com(base, s);
                        let (t, z, zr) = match s.dam_break {
                            Some(d) => (
                                format!("{:.4}", d.t),
                                format!("{:.4}", d.z),
                                d.reference_z.map(|z| format!("{z:.4}")).unwrap_or_default(),
                            ),
                            None => Default::default(),
                        };
                        Some(format!(
                            "{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.0},{:.6},{:.5},{:.6e},{:.4e},{:.4e},{t},{z},{zr},{:.2},{:.2},{:.6},{:.6},{:.4}",
                            s.particles, s.steps, s.ms.neighbors, s.ms.density, s.ms.forces,
                            s.ms.pressure, s.ms.integrate, s.ms.erosion, s.ms_total,
                            s.particles as f64 / (s.ms_total * 1e-3).max(1e-12),
                            s.sim_time, s.density_error, s.kinetic_energy, ke, com,
                            s.iterations.0, s.iterations.1, s.compression.0, s.compression.1,
                            s.wall_per_sim
                        ))
                    }
                    _ => None,
                })
                .collect(),
        ),
        Measured::Sample(_) => (
            "points,seconds,points_per_s,mean_distance_rel,max_distance_rel,min_spacing,mean_spacing",
            rows.iter()
                .filter_map(|r| match &r.measured {
                    Measured::Sample(s) => Some(format!(
                        "{},{:.5},{:.0},{:.3e},{:.3e},{:.4e},{:.4e}",
                        s.points, s.seconds, s.points_per_s, s.mean_distance, s.max_distance,
                        s.min_spacing, s.mean_spacing
                    )),
                    _ => None,
                })
                .collect(),
        ),
        Measured::Render(_) => (
            "splats,ms,splats_per_s,mean_difference,differing_pixels",
            rows.iter()
                .filter_map(|r| match &r.measured {
                    Measured::Render(s) => Some(format!(
                        "{},{:.3},{:.0},{:.5},{:.5}",
                        s.splats, s.ms, s.splats_per_s, s.mean_difference, s.differing_pixels
                    )),
                    _ => None,
                })
                .collect(),
        ),
    }
}

/// The comparison as a Markdown table.
pub fn table(rows: &[VariantResult]) -> String {
    let mut s = String::new();
    match &rows[0].measured {
        Measured::Sim(base) => {
            s.push_str("| variant | wall s / sim s | steps | ms/step | neighbors | density | forces | pressure | integrate | erosion | M particle-steps/s | density err | compression mean / max | iterations ρ / div | ΔKE vs first | Δcom vs first (m) | dam break Z (Martin–Moyce) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
            for r in rows {
                let Measured::Sim(m) = &r.measured else {
                    continue;
                };
                let (ke, com) = ke_and_com(base, m);
                let db = match m.dam_break {
                    Some(d) => match d.reference_z {
                        Some(z) => format!("{:.3} ({z:.3}) at T={:.2}", d.z, d.t),
                        None => format!("{:.3} at T={:.2}", d.z, d.t),
                    },
                    None => "-".into(),
                };
                let _ = writeln!(
                    s,
                    "| {} | {:.2} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} | {:.3} % / {:.2} % | {:.1} / {:.1} | {:+.2e} | {:.2e} | {} |",
                    r.label, m.wall_per_sim, m.steps, m.ms_total, m.ms.neighbors, m.ms.density, m.ms.forces, m.ms.pressure, m.ms.integrate,
                    m.ms.erosion, m.particles as f64 / (m.ms_total * 1e-3).max(1e-12) / 1e6,
                    m.density_error, 100.0 * m.compression.0, 100.0 * m.compression.1,
                    m.iterations.0, m.iterations.1, ke, com, db
                );
            }
        }
        Measured::Sample(_) => {
            s.push_str("| variant | points | seconds | M points/s | mean dist / diag | max dist / diag | min spacing | mean spacing |\n|---|---|---|---|---|---|---|---|\n");
            for r in rows {
                let Measured::Sample(m) = &r.measured else {
                    continue;
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.4} | {:.2} | {:.2e} | {:.2e} | {:.3e} | {:.3e} |",
                    r.label,
                    m.points,
                    m.seconds,
                    m.points_per_s / 1e6,
                    m.mean_distance,
                    m.max_distance,
                    m.min_spacing,
                    m.mean_spacing
                );
            }
        }
        Measured::Render(_) => {
            s.push_str("| variant | splats | ms/image | M splats/s | mean diff vs first | pixels off > 10 % |\n|---|---|---|---|---|---|\n");
            for r in rows {
                let Measured::Render(m) = &r.measured else {
                    continue;
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.2} | {:.2} | {:.4} | {:.2} % |",
                    r.label,
                    m.splats,
                    m.ms,
                    m.splats_per_s / 1e6,
                    m.mean_difference,
                    100.0 * m.differing_pixels
                );
            }
        }
    }
    s
}
