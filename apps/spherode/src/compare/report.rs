//! `summary.csv` and `report.md` for a comparison.

use super::measure::VariantResult;
use super::variants::Axis;
use super::CompareArgs;
use spherode_core::atomic_file::write_bytes_atomic;
use std::fmt::Write as _;
use std::path::Path;

/// Header of `summary.csv`.
const CSV_HEADER: &str = "variant,particles,steps,ms_neighbors,ms_density,ms_forces,ms_integrate,ms_erosion,ms_total,particle_steps_per_s,sim_time,density_error,kinetic_energy,ke_rel_diff_vs_first,com_shift_vs_first_m,dam_break_T,dam_break_Z,reference_Z";

/// Writes both files from the rows finished so far.
pub fn write(
    out: &Path,
    axes: &[Axis],
    baseline: &VariantResult,
    rows: &[VariantResult],
    args: &CompareArgs,
) -> anyhow::Result<()> {
    let mut csv = String::from(CSV_HEADER);
    csv.push('\n');
    for r in rows {
        let (ke, com) = versus(baseline, r);
        let (t, z, zr) = match r.dam_break {
            Some(d) => (
                format!("{:.4}", d.t),
                format!("{:.4}", d.z),
                d.reference_z.map(|z| format!("{z:.4}")).unwrap_or_default(),
            ),
            None => Default::default(),
        };
        let _ = writeln!(
            csv,
            "\"{}\",{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.0},{:.6},{:.5},{:.6e},{:.4e},{:.4e},{},{},{}",
            r.label, r.particles, r.steps, r.ms.neighbors, r.ms.density, r.ms.forces,
            r.ms.integrate, r.ms.erosion, r.ms.total(), r.particle_steps_per_s, r.sim_time,
            r.density_error, r.kinetic_energy, ke, com, t, z, zr
        );
    }
    write_bytes_atomic(&out.join("summary.csv"), csv.as_bytes())?;

    let mut md = String::new();
    let _ = writeln!(md, "# spherode compare: {}\n", args.pipeline.display());
    let _ = writeln!(md, "- machine: {}", machine());
    let _ = writeln!(md, "- build profile: {}", build_profile());
    let _ = writeln!(md, "- threads: {}", rayon::current_num_threads());
    let _ = writeln!(md, "- steps per repeat: {}, repeats: {} (times are medians)", args.steps, args.repeat);
    for a in axes {
        let _ = writeln!(md, "- varied `{}`: {}", a.key, a.values.join(", "));
    }
    let _ = writeln!(md, "\n{}", table(baseline, rows));
    let _ = writeln!(
        md,
        "\nAccuracy columns compare each variant's end state with the first variant's: relative \
         kinetic-energy difference and the shift of the fluid's centre of mass. For a dam break, \
         Z is the surge front over the column width at dimensionless time T, beside Martin & Moyce \
         (1952) at the same T."
    );
    write_bytes_atomic(&out.join("report.md"), md.as_bytes())?;
    Ok(())
}

/// The comparison as a Markdown table.
pub fn table(baseline: &VariantResult, rows: &[VariantResult]) -> String {
    let mut s = String::from(
        "| variant | ms/step | neighbors | density | forces | integrate | erosion | M particle-steps/s | density err | ΔKE vs first | Δcom vs first (m) | dam break Z (ref) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let (ke, com) = versus(baseline, r);
        let db = match r.dam_break {
            Some(d) => match d.reference_z {
                Some(z) => format!("{:.3} ({z:.3}) at T={:.2}", d.z, d.t),
                None => format!("{:.3} at T={:.2}", d.z, d.t),
            },
            None => "-".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} | {:+.2e} | {:.2e} | {} |",
            r.label, r.ms.total(), r.ms.neighbors, r.ms.density, r.ms.forces, r.ms.integrate,
            r.ms.erosion, r.particle_steps_per_s / 1e6, r.density_error, ke, com, db
        );
    }
    s
}

fn versus(base: &VariantResult, r: &VariantResult) -> (f64, f64) {
    let ke = if base.kinetic_energy.abs() > 0.0 {
        (r.kinetic_energy - base.kinetic_energy) / base.kinetic_energy
    } else {
        r.kinetic_energy
    };
    let d: f32 = (0..3).map(|k| (r.center_of_mass[k] - base.center_of_mass[k]).powi(2)).sum();
    (ke, d.sqrt() as f64)
}

/// CPU model and core count, from /proc/cpuinfo where it exists.
pub fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!("{model}, {cores} cores, {}", std::env::consts::OS)
}

/// `release` or `debug`, as the binary was built.
pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "debug (numbers are not representative; use --release)"
    } else {
        "release"
    }
}
