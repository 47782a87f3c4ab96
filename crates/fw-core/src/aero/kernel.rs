//! Biot–Savart kernel and the influence matrix K of Eq. (11).
//!
//! A straight vortex filament from A to B of unit strength induces at P
//! (Katz & Plotkin, *Low-Speed Aerodynamics*, Eq. 10.115)
//!
//! ```text
//!   v = (1/4π) (r₁ × r₂)/|r₁ × r₂|² · r₀·(r₁/|r₁| − r₂/|r₂|),
//!   r₀ = B − A,  r₁ = P − A,  r₂ = P − B,
//! ```
//!
//! and a semi-infinite one from A along the unit vector e
//!
//! ```text
//!   v = (1/4π) (e × r)/(|r|² − (e·r)²) · (1 + e·r/|r|),   r = P − A.
//! ```
//!
//! A horseshoe element (the paper's "kernel function of the horseshoe
//! vortex") is the bound segment A → B plus two trailing legs parallel to the
//! free stream e = +x: ∞ → A and B → ∞. Its strength is positive when the
//! bound vortex points from the inboard to the outboard end (lift along the
//! element normal for a free stream along +x).
//!
//! **Points on or near a filament.** The velocity of a straight filament is
//! singular on its line. A point whose distance from the line of a filament is
//! below [`CUTOFF`] times the filament's length (finite segment) or times its
//! distance from the filament's start (semi-infinite leg) receives no velocity
//! from that filament. On the segment itself this is the principal value (the
//! self-induced velocity of a straight filament vanishes by symmetry); on the
//! line's extension beyond the filament the exact velocity is zero anyway. No
//! finite vortex core is used: in this lattice a collocation point never lies
//! closer than half an element width to any filament (the legs of a strip run
//! along its edges, the collocation points along its centre line, and a folded
//! component's points are at least b/2 from the hinge line), so the cut-off
//! only guards degenerate input and never smooths a physical velocity.
//!
//! **Normal projection.** K_ij = v_j(P_i) · n_i, the velocity of unit
//! element j at collocation point i projected on the normal of the receiving
//! element's own (folded) plane, so that components at different fold angles
//! see each other correctly.
//!
//! **Mirror.** With `mirror`, every element j has an image j′ in y = 0: its
//! end points reflected (x, y, z) → (x, −y, z) and its strength reversed
//! (vorticity is a pseudovector), so the image of a lifting right wing is a
//! lifting left wing. K_ij then holds the sum of j and j′.

use rayon::prelude::*;

use crate::geometry::Vec3;

use super::lattice::Lattice;

/// Relative distance below which a point is taken to lie on a filament's line.
pub const CUTOFF: f64 = 1e-8;

const INV_4PI: f64 = 0.25 / std::f64::consts::PI;

/// Velocity at `p` of a unit filament from `a` to `b` [1/m per unit Γ].
#[inline]
pub fn segment(p: Vec3, a: Vec3, b: Vec3) -> Vec3 {
    let r0 = b - a;
    let r1 = p - a;
    let r2 = p - b;
    let c = r1.cross(&r2);
    let c2 = c.dot(&c);
    let l2 = r0.dot(&r0);
    // |r1 × r2| = |r0| · distance from the line.
    if c2 <= CUTOFF * CUTOFF * l2 * l2 {
        return Vec3::zeros();
    }
    let n1 = r1.dot(&r1).sqrt();
    let n2 = r2.dot(&r2).sqrt();
    let f = INV_4PI * (r0.dot(&r1) / n1 - r0.dot(&r2) / n2) / c2;
    c * f
}

/// Velocity at `p` of a unit semi-infinite filament starting at `a` and
/// running to infinity along the unit vector `e` [1/m per unit Γ].
#[inline]
pub fn semi_infinite(p: Vec3, a: Vec3, e: Vec3) -> Vec3 {
    let r = p - a;
    let r2 = r.dot(&r);
    let er = e.dot(&r);
    let d2 = r2 - er * er;
    if d2 <= CUTOFF * CUTOFF * r2 {
        return Vec3::zeros();
    }
    let c = e.cross(&r);
    let f = INV_4PI * (1.0 + er / r2.sqrt()) / d2;
    c * f
}

/// Velocity at `p` of a unit horseshoe: ∞ → `a` → `b` → ∞, legs along +x.
#[inline]
pub fn horseshoe(p: Vec3, a: Vec3, b: Vec3) -> Vec3 {
    let e = Vec3::x();
    let s = segment(p, a, b);
    let la = semi_infinite(p, a, e);
    let lb = semi_infinite(p, b, e);
    s + lb - la
}

/// Velocity at `p` of a unit horseshoe and, if `mirror`, its image in y = 0
/// (reflected end points, opposite strength) [1/m per unit Γ].
#[inline]
pub fn horseshoe_mirrored(p: Vec3, a: Vec3, b: Vec3, mirror: bool) -> Vec3 {
    let v = horseshoe(p, a, b);
    if !mirror {
        return v;
    }
    let ai = Vec3::new(a[0], -a[1], a[2]);
    let bi = Vec3::new(b[0], -b[1], b[2]);
    v - horseshoe(p, ai, bi)
}

/// Parallelism of a low-level kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Parallelism {
    /// One thread.
    Sequential,
    /// rayon's global pool.
    #[default]
    Rayon,
}

/// Fill `out` (column-major, M × n: `out[j·M + i]`) with the influence
/// coefficients K_ij [1/m] of Eq. (11): the normal velocity at collocation
/// point i of the unit horseshoe (plus image) of state element j, wing or
/// wake. Geometry only: built once, independent of airspeed.
///
/// # Panics
/// If `out.len() != M · n`.
pub fn assemble_influence(lattice: &Lattice, out: &mut [f64], par: Parallelism) {
    let m = lattice.n_wing();
    let n = lattice.n_state();
    assert_eq!(out.len(), m * n, "influence buffer must be M × n");
    if m == 0 {
        return;
    }
    let mirror = lattice.mirror;
    let pts: Vec<(Vec3, Vec3)> = lattice
        .wing
        .iter()
        .map(|e| (e.collocation, e.normal))
        .collect();
    // Columns in blocks of COLS per task: enough work per task to amortise
    // the scheduling on a loaded machine.
    const COLS: usize = 32;
    let block = |(bi, cols): (usize, &mut [f64])| {
        for (jj, col) in cols.chunks_mut(m).enumerate() {
            let [a, b] = lattice.vortex(bi * COLS + jj);
            for (c, (p, nrm)) in col.iter_mut().zip(&pts) {
                *c = horseshoe_mirrored(*p, a, b, mirror).dot(nrm);
            }
        }
    };
    match par {
        Parallelism::Sequential => out.chunks_mut(m * COLS).enumerate().for_each(block),
        Parallelism::Rayon => out.par_chunks_mut(m * COLS).enumerate().for_each(block),
    }
}

/// The influence matrix K (M × n) [1/m], see [`assemble_influence`].
pub fn influence_matrix(lattice: &Lattice, par: Parallelism) -> faer::Mat<f64> {
    let m = lattice.n_wing();
    let n = lattice.n_state();
    let mut buf = vec![0.0; m * n];
    assemble_influence(lattice, &mut buf, par);
    faer::Mat::from_fn(m, n, |i, j| buf[j * m + i])
}
