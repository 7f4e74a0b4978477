//! The two empirical curves sediment transport rests on.

/// Settling speed w_s (m/s) of a natural grain of diameter `d` (m) and density `rho_s` in a
/// fluid of density `rho` and kinematic viscosity `nu` (m²/s) under gravity `g` (m/s²):
/// Ferguson & Church (2004), w_s = R g d² / (C1 ν + √(0.75 C2 R g d³)), R = ρs/ρ − 1, with
/// C1 = 18, C2 = 1 for natural grains measured by sieve diameter. Stokes' law for fine
/// grains, a constant drag coefficient for coarse ones, and within a few per cent of
/// measured speeds between. Zero for a grain no heavier than the fluid.
pub fn ferguson_church(d: f32, rho_s: f32, rho: f32, nu: f32, g: f32) -> f32 {
    const C1: f64 = 18.0;
    const C2: f64 = 1.0;
    let r = (rho_s as f64 / rho as f64 - 1.0).max(0.0);
    let (d, nu, g) = (d as f64, nu as f64, g as f64);
    let w = r * g * d * d / (C1 * nu + (0.75 * C2 * r * g * d * d * d).sqrt());
    w as f32
}

/// The critical Shields number θc of a grain of diameter `d` (m), from the dimensionless
/// diameter D* = d ((s − 1) g / ν²)^(1/3): Soulsby & Whitehouse (1997),
/// θc = 0.30 / (1 + 1.2 D*) + 0.055 (1 − exp(−0.020 D*)).
pub fn soulsby_whitehouse_critical_shields(d: f32, rho_s: f32, rho: f32, nu: f32, g: f32) -> f32 {
    let s1 = (rho_s as f64 / rho as f64 - 1.0).max(0.0);
    let nu = nu as f64;
    let d_star = d as f64 * (s1 * g as f64 / (nu * nu)).cbrt();
    (0.30 / (1.0 + 1.2 * d_star) + 0.055 * (1.0 - (-0.020 * d_star).exp())) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    const WATER: (f32, f32, f32) = (1000.0, 1.0e-6, 9.81);

    #[test]
    fn sand_settles_at_the_speeds_of_the_tables() {
        let (rho, nu, g) = WATER;
        // Ferguson & Church's own Fig. 2: 0.2 mm sand ≈ 2.3 cm/s, 1 mm ≈ 0.13 m/s; silt by
        // Stokes (d²(s−1)g/18ν): 30 µm → 0.81 mm/s.
        let fine = ferguson_church(0.2e-3, 2650.0, rho, nu, g);
        assert!((fine - 0.0233).abs() < 0.001, "{fine}");
        let coarse = ferguson_church(1.0e-3, 2650.0, rho, nu, g);
        assert!((coarse - 0.131).abs() < 0.01, "{coarse}");
        let silt = ferguson_church(30e-6, 2650.0, rho, nu, g);
        let stokes = 30e-6f32.powi(2) * 1.65 * g / (18.0 * nu);
        // Ferguson–Church already adds 3 % of form drag at 30 µm.
        assert!((silt / stokes - 1.0).abs() < 0.05, "{silt} vs {stokes}");
        assert_eq!(ferguson_church(1e-3, 900.0, rho, nu, g), 0.0);
    }

    #[test]
    fn critical_shields_follows_the_curve() {
        let (rho, nu, g) = WATER;
        let fine = soulsby_whitehouse_critical_shields(0.2e-3, 2650.0, rho, nu, g);
        assert!((fine - 0.0477).abs() < 0.001, "{fine}");
        let coarse = soulsby_whitehouse_critical_shields(1e-3, 2650.0, rho, nu, g);
        assert!((coarse - 0.0315).abs() < 0.001, "{coarse}");
        // Coarse gravel tends to the 0.055 asymptote.
        let gravel = soulsby_whitehouse_critical_shields(0.05, 2650.0, rho, nu, g);
        assert!((gravel - 0.055).abs() < 0.002, "{gravel}");
    }
}
