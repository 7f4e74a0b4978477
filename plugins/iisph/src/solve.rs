//! The IISPH pressure solve (Ihmsen et al. 2014, "Implicit Incompressible SPH"), written on
//! the host's per-pair m_j ∇W_ij (ψ_b ∇W_ib for wall particles b, Akinci 2012).
//!
//! With v* = v + dt a_np, the advected density is ρ*_i = ρ_i + dt Σ_j (v*_i − v*_j)·M_ij.
//! The pressure acceleration a^p_i = −Σ_j (p_i/ρ_i² + p_j/ρ_j²) M_ij − Σ_b (p_i/ρ_i²) M_ib
//! changes density by (A p)_i = dt² Σ_j (a^p_i − a^p_j)·M_ij; the solve asks A p = ρ0 − ρ*
//! with p ≥ 0, by relaxed Jacobi p ← max(0, p + ω (ρ0 − ρ* − (A p)_i) / a_ii) on the
//! diagonal a_ii = Σ_j (d_ii − d_ji)·M_ij, d_ii = −dt²/ρ_i² Σ_j M_ij,
//! d_ji = dt² m_i/(m_j ρ_i²) M_ij, until the mean compression is below the tolerance.

use spherode_plugin_abi::{phase_is_dynamic, PressureInput, PressureStats};

/// The solver's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relaxation ω of the Jacobi update.
    pub omega: f32,
    /// Stop when the mean relative compression is below this.
    pub max_density_error: f32,
    /// Iterations taken at least.
    pub min_iterations: u32,
    /// Iterations taken at most.
    pub max_iterations: u32,
    /// Share of the last step's pressure the solve starts from.
    pub warm_start: f32,
}

/// Per-particle scratch, kept between steps.
#[derive(Debug, Default)]
pub struct Scratch {
    v_star: Vec<[f32; 3]>,
    rho_adv: Vec<f32>,
    diag: Vec<f32>,
    disp: Vec<[f32; 3]>,
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// dt² a^p for the pressures `p` into `out` (zero for static particles).
fn displacements(inp: &PressureInput<'_>, p: &[f32], out: &mut [[f32; 3]]) {
    let dt2 = inp.dt * inp.dt;
    for (i, o) in out.iter_mut().enumerate() {
        *o = [0.0; 3];
        if !phase_is_dynamic(inp.phase[i]) {
            continue;
        }
        let pi = p[i] / (inp.density[i] * inp.density[i]);
        let mut a = [0.0f32; 3];
        for k in inp.neighbors.range(i) {
            let j = inp.neighbors.indices[k] as usize;
            if j == i {
                continue;
            }
            let m = inp.pair_mass_grad[k];
            let c = if phase_is_dynamic(inp.phase[j]) {
                pi + p[j] / (inp.density[j] * inp.density[j])
            } else {
                pi
            };
            for d in 0..3 {
                a[d] -= c * m[d];
            }
        }
        *o = a.map(|x| x * dt2);
    }
}

/// (A p)_i = Σ_j (D_i − D_j)·M_ij for displacements D.
fn density_change(inp: &PressureInput<'_>, disp: &[[f32; 3]], i: usize) -> f32 {
    let mut s = 0.0;
    for k in inp.neighbors.range(i) {
        let j = inp.neighbors.indices[k] as usize;
        if j == i {
            continue;
        }
        let dj = if phase_is_dynamic(inp.phase[j]) {
            disp[j]
        } else {
            [0.0; 3]
        };
        let d = [disp[i][0] - dj[0], disp[i][1] - dj[1], disp[i][2] - dj[2]];
        s += dot(d, inp.pair_mass_grad[k]);
    }
    s
}

/// Solves for the pressures, writing them and their accelerations (one per particle).
// `i` indexes a dozen parallel arrays (and the lists), which no single iterator covers.
#[allow(clippy::needless_range_loop)]
pub fn solve(
    inp: &PressureInput<'_>,
    set: &Settings,
    s: &mut Scratch,
    acceleration: &mut Vec<[f32; 3]>,
    pressure: &mut Vec<f32>,
) -> Result<PressureStats, String> {
    let n = inp.position.len();
    let dt = inp.dt;
    let dt2 = dt * dt;
    s.v_star.clear();
    s.v_star.extend((0..n).map(|i| {
        if phase_is_dynamic(inp.phase[i]) {
            let (v, a) = (inp.velocity[i], inp.nonpressure_acceleration[i]);
            [v[0] + dt * a[0], v[1] + dt * a[1], v[2] + dt * a[2]]
        } else {
            [0.0; 3]
        }
    }));
    s.rho_adv.clear();
    s.rho_adv.resize(n, 0.0);
    s.diag.clear();
    s.diag.resize(n, 0.0);
    pressure.clear();
    pressure.resize(n, 0.0);
    for i in 0..n {
        if !phase_is_dynamic(inp.phase[i]) {
            continue;
        }
        let rho = inp.density[i];
        if rho.is_nan() || rho <= 0.0 {
            return Err(format!("particle {i} has density {rho}"));
        }
        let (mut sum_m, mut div) = ([0.0f32; 3], 0.0f32);
        for k in inp.neighbors.range(i) {
            let j = inp.neighbors.indices[k] as usize;
            if j == i {
                continue;
            }
            let m = inp.pair_mass_grad[k];
            let vj = s.v_star[j];
            let dv = [
                s.v_star[i][0] - vj[0],
                s.v_star[i][1] - vj[1],
                s.v_star[i][2] - vj[2],
            ];
            div += dot(dv, m);
            for d in 0..3 {
                sum_m[d] += m[d];
            }
        }
        s.rho_adv[i] = rho + dt * div;
        let inv2 = 1.0 / (rho * rho);
        let d_ii = sum_m.map(|x| -dt2 * inv2 * x);
        let mut a_ii = 0.0;
        for k in inp.neighbors.range(i) {
            let j = inp.neighbors.indices[k] as usize;
            if j == i {
                continue;
            }
            let m = inp.pair_mass_grad[k];
            let d_ji = if phase_is_dynamic(inp.phase[j]) {
                let f = dt2 * inp.mass[i] / inp.mass[j] * inv2;
                m.map(|x| f * x)
            } else {
                [0.0; 3]
            };
            a_ii += dot([d_ii[0] - d_ji[0], d_ii[1] - d_ji[1], d_ii[2] - d_ji[2]], m);
        }
        s.diag[i] = a_ii;
        pressure[i] = (set.warm_start * inp.last_pressure[i]).max(0.0);
    }
    s.disp.clear();
    s.disp.resize(n, [0.0; 3]);
    let mut iterations = 0;
    let mut error = f32::INFINITY;
    while iterations < set.max_iterations {
        displacements(inp, pressure, &mut s.disp);
        let (mut total, mut count) = (0.0f64, 0usize);
        for i in 0..n {
            if !phase_is_dynamic(inp.phase[i]) {
                continue;
            }
            let rest = inp.rest_density[i];
            let ap = density_change(inp, &s.disp, i);
            let predicted = s.rho_adv[i] + ap;
            total += ((predicted - rest) / rest).max(0.0) as f64;
            count += 1;
            let a_ii = s.diag[i];
            pressure[i] = if a_ii.abs() > f32::MIN_POSITIVE {
                (pressure[i] + set.omega * (rest - predicted) / a_ii).max(0.0)
            } else {
                0.0
            };
        }
        iterations += 1;
        error = (total / count.max(1) as f64) as f32;
        if iterations >= set.min_iterations && error < set.max_density_error {
            break;
        }
    }
    displacements(inp, pressure, &mut s.disp);
    acceleration.clear();
    acceleration.extend(s.disp.iter().map(|d| d.map(|x| x / dt2)));
    Ok(PressureStats {
        iterations,
        residual: error,
    })
}
