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
//!
//! **Evaluation.** [`assemble_influence`] evaluates a column (one element,
//! every collocation point) four points at a time where the CPU has AVX2
//! (pulp's run-time dispatch; one at a time otherwise), with exactly the
//! operations of [`segment`], [`semi_infinite`] and [`horseshoe_mirrored`]
//! in their order (no fused multiply-adds; square roots and quotients are
//! correctly rounded in either form), so each coefficient is bit for bit
//! the scalar one.

use pulp::Simd;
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
    let targets = Targets::of(lattice);
    let arch = pulp::Arch::new();
    // Columns in blocks of COLS per task: enough work per task to amortise
    // the scheduling on a loaded machine.
    const COLS: usize = 32;
    let block = |(bi, cols): (usize, &mut [f64])| {
        arch.dispatch(Columns {
            lattice,
            targets: &targets,
            first: bi * COLS,
            out: cols,
        })
    };
    match par {
        Parallelism::Sequential => out.chunks_mut(m * COLS).enumerate().for_each(block),
        Parallelism::Rayon => out.par_chunks_mut(m * COLS).enumerate().for_each(block),
    }
}

/// The collocation points and normals of a lattice's wing elements, one
/// coordinate per vector [m, -].
struct Targets {
    point: [Vec<f64>; 3],
    normal: [Vec<f64>; 3],
}

impl Targets {
    fn of(lattice: &Lattice) -> Targets {
        let coordinate = |f: &dyn Fn(&super::lattice::WingElement) -> f64| -> Vec<f64> {
            lattice.wing.iter().map(f).collect()
        };
        Targets {
            point: [0, 1, 2].map(|k| coordinate(&|e| e.collocation[k])),
            normal: [0, 1, 2].map(|k| coordinate(&|e| e.normal[k])),
        }
    }
}

/// Columns `first ..` of the influence matrix into `out` (column-major,
/// M rows each), see [`assemble_influence`].
struct Columns<'a> {
    lattice: &'a Lattice,
    targets: &'a Targets,
    first: usize,
    out: &'a mut [f64],
}

impl pulp::WithSimd for Columns<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Columns {
            lattice,
            targets,
            first,
            out,
        } = self;
        let m = lattice.n_wing();
        let mirror = lattice.mirror;
        let [px, py, pz] = &targets.point;
        let [nx, ny, nz] = &targets.normal;
        let (pxh, _) = S::as_simd_f64s(px);
        let (pyh, _) = S::as_simd_f64s(py);
        let (pzh, _) = S::as_simd_f64s(pz);
        let (nxh, _) = S::as_simd_f64s(nx);
        let (nyh, _) = S::as_simd_f64s(ny);
        let (nzh, _) = S::as_simd_f64s(nz);
        for (jj, col) in out.chunks_mut(m).enumerate() {
            let [a, b] = lattice.vortex(first + jj);
            let (head, tail) = S::as_mut_simd_f64s(col);
            for (k, c) in head.iter_mut().enumerate() {
                let p = [pxh[k], pyh[k], pzh[k]];
                let mut v = horseshoe_lanes(simd, p, a, b);
                if mirror {
                    let (ai, bi) = (Vec3::new(a[0], -a[1], a[2]), Vec3::new(b[0], -b[1], b[2]));
                    let w = horseshoe_lanes(simd, p, ai, bi);
                    v = [
                        simd.sub_f64s(v[0], w[0]),
                        simd.sub_f64s(v[1], w[1]),
                        simd.sub_f64s(v[2], w[2]),
                    ];
                }
                *c = dot_lanes(simd, v, [nxh[k], nyh[k], nzh[k]]);
            }
            let done = m - tail.len();
            for (i, c) in tail.iter_mut().enumerate() {
                let i = done + i;
                let p = Vec3::new(px[i], py[i], pz[i]);
                *c = horseshoe_mirrored(p, a, b, mirror).dot(&Vec3::new(nx[i], ny[i], nz[i]));
            }
        }
    }
}

/// `u · v` of lane vectors, summed as nalgebra's `dot`: `(x + y) + z`.
#[inline(always)]
fn dot_lanes<S: Simd>(simd: S, u: [S::f64s; 3], v: [S::f64s; 3]) -> S::f64s {
    let (x, y, z) = (
        simd.mul_f64s(u[0], v[0]),
        simd.mul_f64s(u[1], v[1]),
        simd.mul_f64s(u[2], v[2]),
    );
    simd.add_f64s(simd.add_f64s(x, y), z)
}

/// `u × v` of lane vectors, as nalgebra's `cross`.
#[inline(always)]
fn cross_lanes<S: Simd>(simd: S, u: [S::f64s; 3], v: [S::f64s; 3]) -> [S::f64s; 3] {
    [
        simd.sub_f64s(simd.mul_f64s(u[1], v[2]), simd.mul_f64s(u[2], v[1])),
        simd.sub_f64s(simd.mul_f64s(u[2], v[0]), simd.mul_f64s(u[0], v[2])),
        simd.sub_f64s(simd.mul_f64s(u[0], v[1]), simd.mul_f64s(u[1], v[0])),
    ]
}

/// `p − a` for lane points `p` and one point `a`.
#[inline(always)]
fn from_lanes<S: Simd>(simd: S, p: [S::f64s; 3], a: Vec3) -> [S::f64s; 3] {
    let a = splat_lanes(simd, a);
    [
        simd.sub_f64s(p[0], a[0]),
        simd.sub_f64s(p[1], a[1]),
        simd.sub_f64s(p[2], a[2]),
    ]
}

/// A point `v` in every lane.
#[inline(always)]
fn splat_lanes<S: Simd>(simd: S, v: Vec3) -> [S::f64s; 3] {
    [
        simd.splat_f64s(v[0]),
        simd.splat_f64s(v[1]),
        simd.splat_f64s(v[2]),
    ]
}

/// A filament's velocity `c (1/4π) numerator / denominator`, zero in the
/// lanes of `on_line` (the scalar kernels' `c * f`, `f = INV_4PI * … / …`).
#[inline(always)]
fn induced<S: Simd>(
    simd: S,
    c: [S::f64s; 3],
    numerator: S::f64s,
    denominator: S::f64s,
    on_line: S::m64s,
) -> [S::f64s; 3] {
    let f = simd.div_f64s(
        simd.mul_f64s(simd.splat_f64s(INV_4PI), numerator),
        denominator,
    );
    let nothing = simd.splat_f64s(0.0);
    [
        simd.select_f64s(on_line, nothing, simd.mul_f64s(c[0], f)),
        simd.select_f64s(on_line, nothing, simd.mul_f64s(c[1], f)),
        simd.select_f64s(on_line, nothing, simd.mul_f64s(c[2], f)),
    ]
}

/// [`segment`] at lane points `p`.
#[inline(always)]
fn segment_lanes<S: Simd>(simd: S, p: [S::f64s; 3], a: Vec3, b: Vec3) -> [S::f64s; 3] {
    let r0v = b - a;
    let r0 = splat_lanes(simd, r0v);
    let r1 = from_lanes(simd, p, a);
    let r2 = from_lanes(simd, p, b);
    let c = cross_lanes(simd, r1, r2);
    let c2 = dot_lanes(simd, c, c);
    let l2 = r0v.dot(&r0v);
    let on_line = simd.less_than_or_equal_f64s(c2, simd.splat_f64s(CUTOFF * CUTOFF * l2 * l2));
    let n1 = simd.sqrt_f64s(dot_lanes(simd, r1, r1));
    let n2 = simd.sqrt_f64s(dot_lanes(simd, r2, r2));
    let t1 = simd.div_f64s(dot_lanes(simd, r0, r1), n1);
    let t2 = simd.div_f64s(dot_lanes(simd, r0, r2), n2);
    induced(simd, c, simd.sub_f64s(t1, t2), c2, on_line)
}

/// [`semi_infinite`] at lane points `p`, along `e` = +x.
#[inline(always)]
fn semi_infinite_lanes<S: Simd>(simd: S, p: [S::f64s; 3], a: Vec3) -> [S::f64s; 3] {
    let e = splat_lanes(simd, Vec3::x());
    let r = from_lanes(simd, p, a);
    let r2 = dot_lanes(simd, r, r);
    let er = dot_lanes(simd, e, r);
    let d2 = simd.sub_f64s(r2, simd.mul_f64s(er, er));
    let on_line =
        simd.less_than_or_equal_f64s(d2, simd.mul_f64s(simd.splat_f64s(CUTOFF * CUTOFF), r2));
    let c = cross_lanes(simd, e, r);
    let ratio = simd.div_f64s(er, simd.sqrt_f64s(r2));
    induced(
        simd,
        c,
        simd.add_f64s(simd.splat_f64s(1.0), ratio),
        d2,
        on_line,
    )
}

/// [`horseshoe`] at lane points `p`: `(s + l_b) − l_a`.
#[inline(always)]
fn horseshoe_lanes<S: Simd>(simd: S, p: [S::f64s; 3], a: Vec3, b: Vec3) -> [S::f64s; 3] {
    let s = segment_lanes(simd, p, a, b);
    let la = semi_infinite_lanes(simd, p, a);
    let lb = semi_infinite_lanes(simd, p, b);
    [
        simd.sub_f64s(simd.add_f64s(s[0], lb[0]), la[0]),
        simd.sub_f64s(simd.add_f64s(s[1], lb[1]), la[1]),
        simd.sub_f64s(simd.add_f64s(s[2], lb[2]), la[2]),
    ]
}

/// The influence matrix K (M × n) [1/m], see [`assemble_influence`].
pub fn influence_matrix(lattice: &Lattice, par: Parallelism) -> faer::Mat<f64> {
    let m = lattice.n_wing();
    let n = lattice.n_state();
    let mut buf = vec![0.0; m * n];
    assemble_influence(lattice, &mut buf, par);
    faer::Mat::from_fn(m, n, |i, j| buf[j * m + i])
}
