//! The force loop's fluid pairs four at a time: four neighbour records transposed into
//! lanes, and every term of [`super::forces`]' pair sum (the momentum pressure force, Monaghan's
//! artificial viscosity, Müller's viscosity) evaluated once for the four, one square root and
//! two divisions for all of them. One pair at a time the loop waited on a square root and two
//! divisions a pair.

use super::forces::{FluidPairs, Neighbour, Own};
use crate::kernels::{sqrt4, SphKernel};
use glam::{Mat4, Vec3A, Vec4};

/// Sums particle i's fluid pairs over the whole groups of four at the start of `list`:
/// returns Σ −k_ij ∇W_ij (pressure and artificial viscosity), Σ V_j (v_j − v_i) ∇²W_ij, and how
/// many entries were taken (a multiple of four); the caller takes the rest one by one. Each
/// non-fluid neighbour among them goes to `other` instead (walls push by their own law).
/// The lanes of non-fluid neighbours are zeroed by a multiply with the records' fluid flag,
/// so a group of four needs no branch unless it holds one.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn fluid_quads<P: SphKernel, V: SphKernel, S: SphKernel>(
    t: &FluidPairs<'_, P, V, S>,
    own: &Own,
    xi: Vec3A,
    list: &[u32],
    packed: &[Neighbour],
    mut other: impl FnMut(&Neighbour),
) -> (Vec3A, Vec3A, usize) {
    let whole = list.len() / 4 * 4;
    let (px, py, pz) = (Vec4::splat(xi.x), Vec4::splat(xi.y), Vec4::splat(xi.z));
    let (ux, uy, uz) = (
        Vec4::splat(own.v.x),
        Vec4::splat(own.v.y),
        Vec4::splat(own.v.z),
    );
    let (vol2p_i, inv_m, rho_i) = (
        Vec4::splat(own.vol2p),
        Vec4::splat(own.inv_m),
        Vec4::splat(own.rho),
    );
    let (av, eps2) = (Vec4::splat(t.av), Vec4::splat(t.eps2));
    let (mut gx, mut gy, mut gz) = (Vec4::ZERO, Vec4::ZERO, Vec4::ZERO);
    let (mut lx, mut ly, mut lz) = (Vec4::ZERO, Vec4::ZERO, Vec4::ZERO);
    for group in list[..whole].chunks_exact(4) {
        let q = [
            &packed[group[0] as usize],
            &packed[group[1] as usize],
            &packed[group[2] as usize],
            &packed[group[3] as usize],
        ];
        let x = Mat4::from_cols(q[0].x, q[1].x, q[2].x, q[3].x).transpose();
        let v = Mat4::from_cols(q[0].v, q[1].v, q[2].v, q[3].v).transpose();
        // vol, vol2p, mass, ρ of the four.
        let s = Mat4::from_cols(q[0].s, q[1].s, q[2].s, q[3].s).transpose();
        let fluid = Vec4::new(q[0].fluid, q[1].fluid, q[2].fluid, q[3].fluid);
        let (dx, dy, dz) = (px - x.x_axis, py - x.y_axis, pz - x.z_axis);
        let r2 = dx * dx + dy * dy + dz * dz;
        let r = sqrt4(r2);
        // v_j − v_i.
        let (wx, wy, wz) = (v.x_axis - ux, v.y_axis - uy, v.z_axis - uz);
        // An implicit solver's non-pressure forces without artificial viscosity have no
        // gradient term at all.
        if t.pressure || t.viscous {
            let mut k = Vec4::ZERO;
            if t.pressure {
                k = (vol2p_i + s.y_axis) * inv_m;
            }
            if t.viscous {
                // As the one-pair path: only approaching pairs, m_j Π_ij.
                let vr = (-(wx * dx + wy * dy + wz * dz)).min(Vec4::ZERO);
                k -= av * s.z_axis * vr / ((r2 + eps2) * (rho_i + s.w_axis));
            }
            let c = t.kp.grad_over_r4(r) * k * fluid;
            gx -= dx * c;
            gy -= dy * c;
            gz -= dz * c;
        }
        let l = t.kv.lap4(r) * s.x_axis * fluid;
        lx += wx * l;
        ly += wy * l;
        lz += wz * l;
        if fluid.cmpeq(Vec4::ONE).bitmask() != 0b1111 {
            for n in q {
                if n.fluid == 0.0 {
                    other(n);
                }
            }
        }
    }
    let sum =
        |a: Vec4, b: Vec4, c: Vec4| Vec3A::new(a.element_sum(), b.element_sum(), c.element_sum());
    (sum(gx, gy, gz), sum(lx, ly, lz), whole)
}
