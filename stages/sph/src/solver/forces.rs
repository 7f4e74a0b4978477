//! Accelerations of fluid particles: pressure (Müller eq. 10 or the momentum-conserving
//! form), viscosity (eq. 14), Monaghan artificial viscosity, colour-field surface tension
//! (eqs. 15–19, whose gradient is also the surface normal renderers use: without tension it
//! is left to `normals`, once per frame), boundary pressure
//! and friction (Akinci et al. 2012), gravity. And the equal-and-opposite force on static
//! particles (`traction`), which erosion wears solids with. Sediment grains move by
//! `grains` instead.

use super::config::Config;
use super::density::Aux;
use super::fluid_quads::fluid_quads;
use super::mirror::for_each_image;
use crate::kernels::SphKernel;
use glam::{Vec3A, Vec4};
use rayon::prelude::*;
use spherode_core::pipeline::PressureForm;
use spherode_core::{Neighborhoods, Particles, Phase};

/// Acceleration of fluid particle i from static particle b at offset `d` = x_i − x_b:
/// −ψ_b (P_ib/ρ_i²) ∇W_ib, Akinci et al. 2012's boundary pressure (the gradient of the
/// wall's share of the density; ψ_b is calibrated, [`crate::setup::WallModel`], so a flat
/// wall pushes as the fluid it replaces), plus wall friction in the form of eq. 14 with the
/// wall's volume ψ_b/ρ0 and zero wall velocity. P_ib is the wall pressure at b's depth
/// ([`wall_pressure`]): Akinci's wall pushes with p_i alone, as if the fluid it stands in
/// for were at i's depth, and the first layer above a floor then has to carry one more
/// layer of weight (+5.6 % of ρ0 g H at 20 layers under WCSPH, +8.8 % under DFSPH).
/// Without `pressure` (an implicit solver's non-pressure forces, whose solve supplies the
/// p_i part) the friction and P_ib − p_i. The same function gives the reaction on b, so
/// the two cancel exactly.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_accel<P: SphKernel, V: SphKernel>(
    kp: &P,
    kv: &V,
    cfg: &Config,
    d: Vec3A,
    r: f32,
    psi_b: f32,
    wall: bool,
    p_i: f32,
    rho_i: f32,
    v_i: Vec3A,
    pressure: bool,
) -> Vec3A {
    // Friction acts through the wall's own Akinci volume: the calibrated weight is a
    // pressure correction, not more wall.
    let volume_b = if wall { psi_b / cfg.wall_weight } else { psi_b };
    let friction = v_i * (-cfg.wall_mu * volume_b / (cfg.rho0 * rho_i) * kv.lap(r));
    let total = wall_pressure(cfg, d, p_i);
    let push = if pressure { total } else { total - p_i };
    kp.grad(d, r) * (-psi_b * push / (rho_i * rho_i)) + friction
}

/// The pressure of the fluid a static particle stands in for: Adami et al. 2012's wall
/// pressure, p_i + ρ0 g·(x_b − x_i), the fluid's own extended hydrostatically to the wall
/// particle's depth, higher below i and lower above it; never below zero (a side wall
/// above the surface must not pull the fluid up it). `d` = x_i − x_b, `p_i` the fluid
/// particle's pressure (for an implicit solver's non-pressure forces, last step's).
///
/// A side wall that pushed with p_i wherever it lies above i pressed the fluid beside it
/// down with the pressure of i's depth: the fluid there needed a steeper pressure to stand
/// (the 20-layer tank settled 0.5 s: worst layer 3.34 → 1.95 % of ρ0 g H), and a damped
/// settle never came to rest (after 4 s of it, 1.4 mm/s rms against 0.14 mm/s now: the wall
/// kept driving a slow circulation).
#[inline(always)]
pub(crate) fn wall_pressure(cfg: &Config, d: Vec3A, p_i: f32) -> f32 {
    (p_i - cfg.rho0 * cfg.gravity.dot(d)).max(0.0)
}

/// What the pair loop reads of a particle, packed into one 64-byte record per particle just
/// before the loop: one load (and one index test) brings a neighbour, where seven arrays
/// cost seven base pointers, seven index tests and as many cache lines, and left the loop
/// about 140 instructions a pair.
///
/// Position, velocity and the four numbers a fluid pair reads are each one 16-byte vector,
/// so four records transpose into lanes (`fluid_quads`).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(crate) struct Neighbour {
    /// Position (w = 0).
    pub(super) x: Vec4,
    /// Velocity (w = 0).
    pub(super) v: Vec4,
    /// m/ρ, (m/ρ)² p ([`Aux`]), m, ρ.
    pub(super) s: Vec4,
    p: f32,
    /// The Akinci weight of a static particle.
    psi: f32,
    /// 1 for fluid, 0 for anything else: tested first, as a plain compare (a test of the
    /// phase itself compiled to a jump table per pair), and a lane mask four at a time.
    pub(super) fluid: f32,
    phase: Phase,
}

impl Neighbour {
    #[inline(always)]
    fn x3(&self) -> Vec3A {
        Vec3A::from_vec4(self.x)
    }
    #[inline(always)]
    fn v3(&self) -> Vec3A {
        Vec3A::from_vec4(self.v)
    }
    #[inline(always)]
    fn vol(&self) -> f32 {
        self.s.x
    }
    #[inline(always)]
    fn vol2p(&self) -> f32 {
        self.s.y
    }
    #[inline(always)]
    fn mass(&self) -> f32 {
        self.s.z
    }
    #[inline(always)]
    fn rho(&self) -> f32 {
        self.s.w
    }
}

impl Default for Neighbour {
    fn default() -> Self {
        Neighbour {
            x: Vec4::ZERO,
            v: Vec4::ZERO,
            s: Vec4::ZERO,
            p: 0.0,
            psi: 0.0,
            fluid: 1.0,
            phase: Phase::Fluid,
        }
    }
}

/// Fills `out` with every particle's [`Neighbour`] record as the particles are now.
fn pack(p: &Particles, aux: &[Aux], out: &mut Vec<Neighbour>) {
    out.resize(p.len(), Neighbour::default());
    out.par_iter_mut()
        .with_min_len(1024)
        .enumerate()
        .for_each(|(i, q)| {
            let a = aux.get(i).copied().unwrap_or_default();
            *q = Neighbour {
                x: p.position[i].extend(0.0),
                v: p.velocity[i].extend(0.0),
                s: Vec4::new(a.vol, a.vol2p, p.mass[i], p.density[i]),
                p: p.pressure[i],
                psi: p.psi[i],
                fluid: if p.phase[i] == Phase::Fluid { 1.0 } else { 0.0 },
                phase: p.phase[i],
            }
        });
}

/// What the fluid-pair terms read besides the neighbours, shared by the pairs of one pass
/// (one at a time here, four at a time in `fluid_quads`).
pub(super) struct FluidPairs<'a, P, V, S> {
    pub(super) kp: &'a P,
    pub(super) kv: &'a V,
    ks: &'a S,
    /// Artificial viscosity's 0.01 ℓ² (ℓ = h/2: it keeps the term finite as r → 0), and its
    /// constant 2 α c ℓ (2 for the mean density ρ̄_ij).
    pub(super) eps2: f32,
    pub(super) av: f32,
    /// Whether pressure pushes (false: an implicit solver's non-pressure forces, whose
    /// pressures are all zero, so no pair evaluates the pressure kernel's gradient for them).
    pub(super) pressure: bool,
    /// The pressure force in the momentum-conserving form (else Müller's symmetric one).
    momentum: bool,
    /// Artificial viscosity and surface tension act (α > 0, σ > 0): the pair loop tests
    /// these copies, not the configuration behind a pointer.
    pub(super) viscous: bool,
    tension: bool,
}

/// The particle whose pairs are being summed.
pub(super) struct Own {
    pub(super) v: Vec3A,
    pub(super) rho: f32,
    p: f32,
    /// (m/ρ)² p of the particle.
    pub(super) vol2p: f32,
    pub(super) inv_m: f32,
}

/// The fluid-pair sums of one particle: the pressure and artificial-viscosity terms, which
/// both lie along the pressure kernel's gradient and so share one sum, viscosity, colour
/// gradient and Laplacian. Few sums keep the pair loop in registers (with four vector sums
/// and the kernels' constants it spilled them to the stack every pair).
#[derive(Default)]
struct PairSums {
    a_g: Vec3A,
    a_v: Vec3A,
    n: Vec3A,
    lap_c: f32,
}

impl<P: SphKernel, V: SphKernel, S: SphKernel> FluidPairs<'_, P, V, S> {
    /// Adds fluid neighbour `q` (or its image) at offset d = x_i − x_j moving at vj. Inlined
    /// into both pair loops so the sums stay in registers: as a closure called from two
    /// loops it compiled to a call per pair with the sums in memory.
    #[inline(always)]
    fn add(&self, own: &Own, sums: &mut PairSums, d: Vec3A, r: f32, vj: Vec3A, q: &Neighbour) {
        let dv = vj - own.v;
        if self.pressure || self.viscous {
            // The coefficient of −∇W_ij: pressure, then Monaghan's Π_ij m_j.
            let mut k = 0.0;
            if self.pressure {
                k += if self.momentum {
                    (own.vol2p + q.vol2p()) * own.inv_m
                } else {
                    q.vol() * (own.p + q.p) / (2.0 * own.rho)
                };
            }
            if self.viscous {
                // Only approaching pairs (v_ij·x_ij < 0) are damped. Taken as min(·, 0)
                // rather than a branch: the sign is a coin toss per pair, and the
                // mispredicted branch cost more than the whole term. m_j Π_ij =
                // −α c ℓ m_j v_ij·x_ij / ((r² + 0.01 ℓ²) ρ̄_ij), with one division.
                let vr = (-dv.dot(d)).min(0.0);
                k -= self.av * q.mass() * vr / ((r * r + self.eps2) * (own.rho + q.rho()));
            }
            sums.a_g -= self.kp.grad(d, r) * k;
        }
        let vol_j = q.vol();
        sums.a_v += dv * (vol_j * self.kv.lap(r));
        // Without surface tension the colour field is only the renderers' normal, which
        // `normals::normals_pass` computes once per frame instead.
        if self.tension {
            sums.n += self.ks.grad(d, r) * vol_j;
            sums.lap_c += self.ks.lap(r) * vol_j;
        }
    }
}

/// Fills `acceleration` (and, with surface tension, `normal`) of dynamic particles, and
/// marks in `touches` those with a static neighbor (whose reactions [`traction_pass`] then
/// collects). `packed` is scratch for the particles' [`Neighbour`] records.
#[allow(clippy::too_many_arguments)]
pub(crate) fn forces_pass<P: SphKernel, V: SphKernel, S: SphKernel>(
    kp: &P,
    kv: &V,
    ks: &S,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    aux: &[Aux],
    touches: &mut [bool],
    packed: &mut Vec<Neighbour>,
    pressure: bool,
) {
    pack(p, aux, packed);
    let packed = &packed[..];
    let pairs = FluidPairs {
        kp,
        kv,
        ks,
        eps2: 0.01 * (0.5 * cfg.h) * (0.5 * cfg.h),
        av: cfg.alpha * cfg.c * cfg.h,
        pressure,
        momentum: cfg.form == PressureForm::Momentum,
        viscous: cfg.alpha > 0.0,
        tension: cfg.sigma > 0.0,
    };
    // Müller's symmetric pressure and the colour field stay on the one-pair path.
    let quads = pairs.momentum && !pairs.tension;
    (&mut p.acceleration, &mut p.normal, touches)
        .into_par_iter()
        .with_min_len(128)
        .enumerate()
        .for_each(|(i, (acc, nrm, touch))| {
            let me = &packed[i];
            if me.phase != Phase::Fluid {
                // Static particles do not move; grains get theirs from `grains::grain_pass`.
                *acc = Vec3A::ZERO;
                *touch = false;
                return;
            }
            let xi = me.x3();
            // (m_i/ρ_i)² p_i: the momentum pressure force m_j(p_i/ρ_i² + p_j/ρ_j²) written
            // with volumes, so the pair loop reads one precomputed number per neighbour.
            let own = Own {
                v: me.v3(),
                rho: me.rho(),
                p: me.p,
                vol2p: me.vol2p(),
                inv_m: 1.0 / me.mass(),
            };
            let mut sums = PairSums::default();
            let mut a_w = Vec3A::ZERO;
            let mut wall = false;
            // A static neighbour: walls push with their pressure and drag (grains are left to
            // `grains`).
            let mut other = |q: &Neighbour| {
                if q.phase.is_static() {
                    wall = true;
                    let d = xi - q.x3();
                    let wall_j = q.phase == Phase::Boundary;
                    a_w += wall_accel(
                        kp,
                        kv,
                        cfg,
                        d,
                        d.length(),
                        q.psi,
                        wall_j,
                        own.p,
                        own.rho,
                        own.v,
                        pressure,
                    );
                }
            };
            let list = nb.of(i);
            // Four fluid pairs at a time where the pair terms allow it; the rest one by one.
            let done = if quads {
                let (a_g, a_v, done) = fluid_quads(&pairs, &own, xi, list, packed, &mut other);
                sums.a_g = a_g;
                sums.a_v = a_v;
                done
            } else {
                0
            };
            for &j in &list[done..] {
                let Some(q) = packed.get(j as usize) else {
                    continue;
                };
                if q.fluid == 0.0 {
                    other(q);
                    continue;
                }
                let d = xi - q.x3();
                pairs.add(&own, &mut sums, d, d.length(), q.v3(), q);
            }
            // Clamp faces as mirrors: the images of the fluid neighbours push and drag as
            // the neighbours do.
            if let Some(near) = cfg.mirrors.and_then(|m| m.near(xi)) {
                for &j in nb.of(i) {
                    let q = &packed[j as usize];
                    if q.phase == Phase::Fluid {
                        for_each_image(&near, q.x3(), q.v3(), |xm, vm| {
                            let d = xi - xm;
                            let r = d.length();
                            if r > 0.0 && r < cfg.h {
                                pairs.add(&own, &mut sums, d, r, vm, q);
                            }
                        });
                    }
                }
            }
            let mut a = sums.a_g + sums.a_v * (cfg.mu / own.rho) + a_w + cfg.gravity;
            let nl = sums.n.length();
            if cfg.sigma > 0.0 && nl > cfg.threshold {
                a -= sums.n * (cfg.sigma * sums.lap_c / (nl * own.rho));
            }
            *acc = a;
            if pairs.tension {
                *nrm = sums.n;
            }
            *touch = wall;
        });
}

/// traction_b = −Σ_i m_i a_{i←b} over the dynamic particles i touching static b. Serial, in
/// particle order, over the few particles that touch a wall: deterministic, and walls need no
/// neighbor lists of their own.
pub(crate) fn traction_pass<P: SphKernel, V: SphKernel>(
    kp: &P,
    kv: &V,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    touches: &[bool],
    pressure: bool,
) {
    for (i, t) in p.traction.iter_mut().enumerate() {
        if !p.phase[i].is_dynamic() {
            *t = Vec3A::ZERO;
        }
    }
    for (i, _) in touches.iter().enumerate().filter(|(_, &t)| t) {
        let (xi, vi, ri, pi, mi) = (
            p.position[i],
            p.velocity[i],
            p.density[i],
            p.pressure[i],
            p.mass[i],
        );
        for &b in nb.of(i) {
            let b = b as usize;
            if p.phase[b].is_dynamic() {
                continue;
            }
            let d = xi - p.position[b];
            let a = wall_accel(
                kp,
                kv,
                cfg,
                d,
                d.length(),
                p.psi[b],
                p.phase[b] == Phase::Boundary,
                pi,
                ri,
                vi,
                pressure,
            );
            p.traction[b] -= a * mi;
        }
    }
}

/// XSPH (Monaghan 1989): the velocity correction ε Σ_j (m_j / ρ̄_ij)(v_j − v_i) W_ij of each
/// particle, into `out`; the solver moves positions by it and leaves velocities alone. Only pairs of one phase are
/// smoothed: XSPH keeps a continuum's particles moving together, but the slip of sediment
/// grains through water is physical (resisted by viscosity, not erased); applied across
/// phases, ε = 0.5 would halve a sinking grain's velocity relative to the water every step.
pub(crate) fn xsph_pass<D: SphKernel>(
    k: &D,
    nb: &Neighborhoods,
    p: &Particles,
    eps: f32,
    out: &mut Vec<Vec3A>,
) {
    out.resize(p.len(), Vec3A::ZERO);
    let (pos, vel, mass, phase, rho) = (&p.position, &p.velocity, &p.mass, &p.phase, &p.density);
    out.par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, o)| {
            *o = Vec3A::ZERO;
            if phase[i] != Phase::Fluid {
                return;
            }
            let (xi, vi, ri) = (pos[i], vel[i], rho[i]);
            for &j in nb.of(i) {
                let j = j as usize;
                if j == i || phase[j] != phase[i] {
                    continue;
                }
                let r2 = (xi - pos[j]).length_squared();
                *o += (vel[j] - vi) * (mass[j] / (0.5 * (ri + rho[j])) * k.w(r2.sqrt(), r2));
            }
            *o *= eps;
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{FixedKernel, Poly6};
    use spherode_core::Phase;

    /// The four-at-a-time fluid pairs (`fluid_quads`) sum what the one-pair path sums, walls
    /// among them handed to the wall law, and the particle's own entry contributing nothing:
    /// on a jittered cluster of fluid above a wall layer, every term to round-off.
    #[test]
    fn four_pairs_at_a_time_sum_what_one_at_a_time_does() {
        use rand::{Rng, SeedableRng};
        let cfg = super::super::test_support::default_config(0.3);
        let (h, s) = (cfg.h, 0.5 * cfg.h);
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let mut p = Particles::default();
        for ix in 0..5 {
            for iy in 0..5 {
                for iz in 0..5 {
                    let base = Vec3A::new(ix as f32, iy as f32 + 1.0, iz as f32) * s;
                    let jitter = Vec3A::new(rng.random(), rng.random(), rng.random()) - 0.5;
                    let v = Vec3A::new(rng.random(), rng.random(), rng.random()) - 0.5;
                    p.push(base + jitter * (0.3 * s), v, 1e-3, Phase::Fluid);
                }
            }
        }
        for ix in 0..5 {
            for iz in 0..5 {
                p.push(
                    Vec3A::new(ix as f32, 0.0, iz as f32) * s,
                    Vec3A::ZERO,
                    1e-3,
                    Phase::Boundary,
                );
            }
        }
        let n = p.len();
        let aux: Vec<Aux> = (0..n)
            .map(|i| {
                let rho: f32 = 1000.0 + rng.random_range(-20.0..20.0);
                let pressure: f32 = rng.random_range(0.0..500.0);
                p.density[i] = rho;
                p.pressure[i] = pressure;
                p.psi[i] = if p.phase[i] == Phase::Boundary {
                    0.8e-3
                } else {
                    0.0
                };
                let vol = 1e-3 / rho;
                if p.phase[i] == Phase::Fluid {
                    Aux {
                        vol,
                        vol2p: vol * vol * pressure,
                    }
                } else {
                    Aux::default()
                }
            })
            .collect();
        let mut packed = Vec::new();
        pack(&p, &aux, &mut packed);
        let (kp, kv) = (
            crate::kernels::Spiky::new(h),
            crate::kernels::ViscosityKernel::new(h),
        );
        let ks = crate::kernels::Poly6::new(h);
        let pairs = FluidPairs {
            kp: &kp,
            kv: &kv,
            ks: &ks,
            eps2: 0.01 * (0.5 * h) * (0.5 * h),
            av: cfg.alpha * cfg.c * h,
            pressure: true,
            momentum: true,
            viscous: true,
            tension: false,
        };
        let mut checked = 0;
        for i in (0..n).filter(|&i| p.phase[i] == Phase::Fluid) {
            let xi = p.position[i];
            let list: Vec<u32> = (0..n as u32)
                .filter(|&j| (p.position[j as usize] - xi).length() < h)
                .collect();
            let me = &packed[i];
            let own = Own {
                v: me.v3(),
                rho: me.rho(),
                p: me.p,
                vol2p: me.vol2p(),
                inv_m: 1.0 / me.mass(),
            };
            let (mut walls_one, mut walls_four) = (0, 0);
            let mut one = PairSums::default();
            for &j in &list {
                let q = &packed[j as usize];
                if q.fluid == 0.0 {
                    walls_one += 1;
                    continue;
                }
                let d = xi - q.x3();
                pairs.add(&own, &mut one, d, d.length(), q.v3(), q);
            }
            let (mut a_g, mut a_v, done) =
                fluid_quads(&pairs, &own, xi, &list, &packed, |_| walls_four += 1);
            let mut rest = PairSums::default();
            for &j in &list[done..] {
                let q = &packed[j as usize];
                if q.fluid == 0.0 {
                    walls_four += 1;
                    continue;
                }
                let d = xi - q.x3();
                pairs.add(&own, &mut rest, d, d.length(), q.v3(), q);
            }
            a_g += rest.a_g;
            a_v += rest.a_v;
            assert_eq!(walls_one, walls_four, "particle {i}");
            let close = |a: Vec3A, b: Vec3A| (a - b).length() <= 1e-5 * b.length().max(1e-6);
            assert!(close(a_g, one.a_g), "particle {i}: {a_g} vs {}", one.a_g);
            assert!(close(a_v, one.a_v), "particle {i}: {a_v} vs {}", one.a_v);
            checked += usize::from(done >= 8 && one.a_g.length() > 0.0);
        }
        assert!(checked > 50, "{checked} particles had two groups of four");
    }

    /// A fluid particle beside a side wall, with a wall particle as far above it as another
    /// lies below: the pair presses it off the wall as fluid of a hydrostatic pressure
    /// would, with p_i on the mean (the depth parts cancel sideways), and holds it up by the
    /// difference. At the surface (p_i = 0) the wall above pulls nothing.
    #[test]
    fn a_side_wall_pushes_as_hydrostatic_water_would() {
        let cfg = super::super::test_support::default_config(0.0);
        let (h, rho) = (cfg.h, cfg.rho0);
        let k = crate::kernels::CubicSpline::new(h);
        let push = |d: Vec3A, p_i: f32| {
            wall_accel(
                &k,
                &k,
                &cfg,
                d,
                d.length(),
                1.0,
                true,
                p_i,
                rho,
                Vec3A::ZERO,
                true,
            )
        };
        let (above, below) = (
            Vec3A::new(0.3 * h, -0.3 * h, 0.0),
            Vec3A::new(0.3 * h, 0.3 * h, 0.0),
        );
        let p_i = 500.0;
        let pair = push(above, p_i) + push(below, p_i);
        let level = push(Vec3A::new(0.3 * h, 0.0, 0.0), p_i);
        let plain = 2.0 * k.grad(above, above.length()).x * (-p_i / (rho * rho));
        assert!(
            (pair.x - plain).abs() < 1e-4 * plain.abs(),
            "{} vs {plain}",
            pair.x
        );
        assert!(level.x > 0.0 && pair.y > 0.0, "{pair:?}");
        // Its lift is the pressure difference across the pair, ρ0 g (0.6 h), on ∇W's y part.
        let lift = 2.0 * rho * cfg.gravity.length() * 0.3 * h * (-k.grad(below, below.length()).y)
            / (rho * rho);
        assert!((pair.y - lift).abs() < 1e-3 * lift, "{} vs {lift}", pair.y);
        assert_eq!(push(above, 0.0), Vec3A::ZERO);
    }

    /// Two water particles and a grain sinking between them: XSPH evens out the water's
    /// velocities but leaves the grain's slip alone.
    #[test]
    fn xsph_smooths_within_a_phase_only() {
        let mut p = Particles::default();
        let s = 0.02;
        p.push(Vec3A::ZERO, Vec3A::X, 8e-3, Phase::Fluid);
        p.push(Vec3A::new(s, 0.0, 0.0), Vec3A::ZERO, 8e-3, Phase::Fluid);
        p.push(Vec3A::new(0.0, s, 0.0), -Vec3A::Y, 12.8e-3, Phase::Sediment);
        p.density = vec![1000.0, 1000.0, 1600.0];
        let mut nb = Neighborhoods::default();
        nb.reset(3);
        for _ in 0..3 {
            nb.indices.extend([0u32, 1, 2]);
        }
        nb.offsets = vec![0, 3, 6, 9];
        let mut buf = Vec::new();
        xsph_pass(&Poly6::new(2.0 * s), &nb, &p, 0.5, &mut buf);
        assert!(buf[0].x < 0.0 && buf[1].x > 0.0);
        assert!(
            (buf[0].x + buf[1].x).abs() < 1e-6,
            "the pair's mean is kept"
        );
        assert_eq!(buf[2], Vec3A::ZERO);
    }
}
