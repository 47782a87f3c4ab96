//! The fast path's per-speed work: Eq. (20) on the reduced lattice,
//! condensed onto the 2R structural coordinates, and Newton's method on the
//! roots of the branches.
//!
//! Eliminating ξ_r from `z (ξ_r, x) = S (ξ_r, x)` (S of [`super::reduced`]):
//!
//! ```text
//!   T(z) x = 0,   T(z) = z I − X_x − K G(z) S_U,
//!   G(z) = C_r (zI − M_r)⁻¹ B_r = Σ_k (C_r V)_k (V⁻¹ B_r)_k / (z − p_k),
//! ```
//!
//! and `det(zI − S) = det(zI − M_r) · det T(z)`: away from the r
//! aerodynamic poles p_k the roots of the 2R × 2R matrix function T are
//! exactly the eigenvalues of S, and the aerodynamic transfer function G is
//! the same speed-independent object at every airspeed (in step units).
//! One evaluation costs O(r R²), so a branch root by Newton from the
//! previous speed's root costs O(r R² + R³) per iteration instead of the
//! O((r + 2R)³) dense eigenproblem.
//!
//! - Newton on the characteristic polynomial `det(zI − S) = 0` in λ [1/s]
//!   through T (Lancaster's trace form plus the pole terms):
//!   `δλ = −1 / (Δt z (tr(T(z)⁻¹ T'(z)) + Σ_k 1/(z − p_k)))`, quadratic
//!   for a simple root. The pole terms cancel the poles of det T, so a
//!   root among the lattice's lag poles is approached as a root of a
//!   polynomial rather than thrown off by a nearby pole.
//! - Divergence: `sign det(I − S) = (−1)^(number of real z > 1)` (complex
//!   pairs and real z < 1 contribute positive factors); the reduced lattice
//!   is stable, so `det(I − M_r) > 0` and a real root has crossed z = 1
//!   exactly when `det T(1) < 0`.
//! - The full-order root near a reduced one ([`Condensed::full_root`]):
//!   `T_full(z) = T(z) − K (G_full(z) − G(z)) S_U` with the exact lattice
//!   transfer function of [`super::hessenberg`]; the two-sided Rayleigh
//!   functional `uᴴ T_full(z(λ)) v = 0` with the reduced model's null
//!   vectors u, v is solved for λ by Newton with the reduced T' (one O(n²)
//!   Hessenberg solve per iteration). Its error is second order in the
//!   null-vector errors, so it reproduces the full-order eigenvalue to far
//!   below the reduction error without a full-order eigen-solve.

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

use crate::error::{Error, Result};

use super::hessenberg::HessenbergAero;
use super::reduced::{Coupling, ReducedAero};
use super::to_complex;

/// Newton iterations allowed for one root.
const MAX_ITERATIONS: usize = 30;
/// Relative step |δλ| / (|λ| + 1 s⁻¹) at which Newton has converged.
const TOLERANCE: f64 = 1e-11;

/// A converged branch root with its null vectors.
#[derive(Debug, Clone)]
pub struct BranchRoot {
    /// λ = ln(z)/Δt [1/s].
    pub lambda: c64,
    /// Right null vector v of T (structural state `(ν̇, ν)`, unit norm).
    pub right: Vec<c64>,
    /// Left null vector u of T (`uᴴ T = 0`, unit norm).
    pub left: Vec<c64>,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The condensed system at one speed: T(z) and T'(z).
pub struct Condensed<'a> {
    rom: &'a ReducedAero,
    /// The structural blocks at this speed.
    pub coupling: Coupling,
    Kc: Mat<c64>,
    Xc: Mat<c64>,
}

impl<'a> Condensed<'a> {
    /// Wrap the structural blocks of one speed.
    pub fn new(rom: &'a ReducedAero, coupling: Coupling) -> Self {
        Condensed {
            rom,
            Kc: to_complex(&coupling.K),
            Xc: to_complex(&coupling.Xx),
            coupling,
        }
    }

    /// `T(z)` and `dT/dz` (both 2R × 2R).
    pub fn t_and_derivative(&self, z: c64) -> (Mat<c64>, Mat<c64>) {
        let (T, Td, _) = self.t_parts(z);
        (T, Td)
    }

    /// `T(z)`, `dT/dz` and the pole sum `Σ_k 1/(z − p_k)`.
    fn t_parts(&self, z: c64) -> (Mat<c64>, Mat<c64>, c64) {
        let rom = self.rom;
        let r = rom.poles.len();
        let R = rom.Cp.nrows();
        // vec G = P w and vec G' = P (−w²) in one product, with the
        // residues P[(i + R j), k] = (C_r V)_{ik} (V⁻¹B_r)_{kj}.
        let W = Mat::<c64>::from_fn(r, 2, |k, c| {
            let w = c64::new(1.0, 0.0) / (z - rom.poles[k]);
            if c == 0 { w } else { -w * w }
        });
        let g = &rom.residues * &W;
        let pole_sum: c64 = (0..r).map(|k| W[(k, 0)]).sum();
        let su = &self.coupling.su;
        let G = Mat::<c64>::from_fn(R, 2 * R, |i, j| g[(i + R * j, 0)] * su[j]);
        let Gd = Mat::<c64>::from_fn(R, 2 * R, |i, j| g[(i + R * j, 1)] * su[j]);
        let KG = &self.Kc * &G;
        let KGd = &self.Kc * &Gd;
        let n = 2 * R;
        let (zero, one) = (c64::new(0.0, 0.0), c64::new(1.0, 0.0));
        let T = Mat::<c64>::from_fn(n, n, |i, j| {
            let d = if i == j { z } else { zero };
            d - self.Xc[(i, j)] - KG[(i, j)]
        });
        let Td = Mat::<c64>::from_fn(n, n, |i, j| {
            let d = if i == j { one } else { zero };
            d - KGd[(i, j)]
        });
        (T, Td, pole_sum)
    }

    /// Newton from `guess` [1/s]; `None` if it does not converge (the
    /// caller then shortens its continuation step).
    pub fn newton(&self, guess: c64) -> Result<Option<BranchRoot>> {
        self.newton_deflated(guess, &[], 10.0 * (guess.norm() + 1.0))
    }

    /// Newton on `det(zI − S) / Π_j (λ − λ_j)` (see [`Self::log_derivative`]):
    /// a root other than the known roots `deflate` (each with its conjugate
    /// when complex), from `guess`, given up once an iterate is farther than
    /// `radius` [1/s] from it.
    pub fn newton_deflated(
        &self,
        guess: c64,
        deflate: &[c64],
        radius: f64,
    ) -> Result<Option<BranchRoot>> {
        let dt = self.coupling.dt;
        let mut lam = guess;
        let one = c64::new(1.0, 0.0);
        for it in 1..=MAX_ITERATIONS {
            let (mut dlog, lu) = self.log_derivative(lam);
            for &l in deflate {
                dlog -= one / (lam - l);
                if l.im != 0.0 {
                    dlog -= one / (lam - l.conj());
                }
            }
            let d = one / dlog;
            if !(d.re.is_finite() && d.im.is_finite()) {
                // T exactly singular: λ is a root to working precision.
                return self.finish(lam, it).map(Some);
            }
            lam -= d;
            if (lam - guess).norm() > radius {
                return Ok(None);
            }
            if d.norm() <= TOLERANCE * (lam.norm() + 1.0) {
                // Conjugates carry no information: keep Im λ ≥ 0, and a
                // root with z on the positive real axis (to 1e-10) real.
                let conj = lam.im < 0.0;
                if conj {
                    lam = lam.conj();
                }
                let phase = lam.im * dt;
                if phase.sin().abs() <= 1e-10 && phase.cos() > 0.0 {
                    lam.im = 0.0;
                }
                // The last factorisation is within the Newton tolerance of
                // the root: one inverse-iteration step there gives the null
                // vectors (conjugated with the root).
                if let Some((v, u)) = null_vectors(&lu, self.Xc.nrows()) {
                    let c = |x: Vec<c64>| {
                        if conj {
                            x.iter().map(|a| a.conj()).collect()
                        } else {
                            x
                        }
                    };
                    return Ok(Some(BranchRoot {
                        lambda: lam,
                        right: c(v),
                        left: c(u),
                        iterations: it,
                    }));
                }
                return self.finish(lam, it).map(Some);
            }
        }
        Ok(None)
    }

    /// `d/dλ ln det(z I − S)` at `z = e^{λΔt}` (S the reduced coupled map),
    /// `= Δt z (tr(T(z)⁻¹ T'(z)) + Σ_k 1/(z − p_k))`, with the LU factors of
    /// T(z). The pole terms make it the log-derivative of the characteristic
    /// polynomial of S (`det(zI − M_r) det T(z)`), which has no poles: near
    /// an aerodynamic pole Newton then sees the coupled roots there instead
    /// of being thrown off by the pole.
    fn log_derivative(&self, lam: c64) -> (c64, faer::linalg::solvers::PartialPivLu<c64>) {
        let dt = self.coupling.dt;
        let z = (lam * dt).exp();
        let (T, Td, poles) = self.t_parts(z);
        let lu = T.partial_piv_lu();
        let Y = lu.solve(&Td);
        let tr: c64 = (0..Y.nrows()).map(|i| Y[(i, i)]).sum();
        ((tr + poles) * z * dt, lu)
    }

    /// Null vectors and the error bound at a converged root.
    fn finish(&self, lambda: c64, iterations: usize) -> Result<BranchRoot> {
        let dt = self.coupling.dt;
        let n = self.Xc.nrows();
        let mut lam = lambda;
        for attempt in 0..3 {
            let z = (lam * dt).exp();
            let (T, _) = self.t_and_derivative(z);
            let lu = T.partial_piv_lu();
            if let Some((v, u)) = null_vectors(&lu, n) {
                return Ok(BranchRoot {
                    lambda,
                    right: v,
                    left: u,
                    iterations,
                });
            }
            // Exactly singular factorisation: step off the root slightly.
            lam = lambda * (1.0 + 1e-12 * f64::from(attempt + 1)) + c64::new(1e-12, 0.0);
        }
        Err(Error::Numerical {
            what: format!(
                "no null vector of the condensed Eq. (20) at λ = {lambda} 1/s, {} m/s",
                self.coupling.speed
            ),
        })
    }

    /// The full-order root nearest the reduced root `root` (see the module
    /// doc), given the full lattice `full` in the same modal coordinates.
    pub fn full_root(&self, full: &HessenbergAero, root: &BranchRoot) -> Result<c64> {
        let dt = self.coupling.dt;
        let su = &self.coupling.su;
        let (u, v) = (&root.left, &root.right);
        let n = v.len();
        let K = &self.coupling.K;
        let x: Vec<c64> = v.iter().zip(su).map(|(a, s)| a * s).collect();
        let xm = Mat::<c64>::from_fn(n, 1, |i, _| x[i]);
        let vm = Mat::<c64>::from_fn(n, 1, |i, _| v[i]);
        let uh = |m: &Mat<c64>| -> c64 { (0..n).map(|i| u[i].conj() * m[(i, 0)]).sum() };
        let mut lam = root.lambda;
        for _ in 0..8 {
            let z = (lam * dt).exp();
            let (T, Td) = self.t_and_derivative(z);
            let rom = self.rom;
            let w: Vec<c64> = rom
                .poles
                .iter()
                .map(|p| c64::new(1.0, 0.0) / (z - p))
                .collect();
            let bx = &rom.Bp * &xm;
            let bxw = Mat::<c64>::from_fn(bx.nrows(), 1, |k, _| bx[(k, 0)] * w[k]);
            let gr = &rom.Cp * &bxw;
            let gf = full.apply(z, &x)?;
            // f = uᴴ T_full v = uᴴ (T v − K (G_full − G) x)
            let tv = &T * &vm;
            let diff = Mat::<c64>::from_fn(K.ncols(), 1, |m, _| gf[m] - gr[(m, 0)]);
            let kd = Mat::<c64>::from_fn(n, 1, |i, _| {
                (0..K.ncols()).map(|m| diff[(m, 0)] * K[(i, m)]).sum()
            });
            let f = uh(&tv) - uh(&kd);
            let fd = uh(&(&Td * &vm)) * z * dt;
            let d = f / fd;
            if !(d.re.is_finite() && d.im.is_finite()) {
                return Err(Error::Numerical {
                    what: format!(
                        "full-order correction of the root {} 1/s at {} m/s",
                        root.lambda, self.coupling.speed
                    ),
                });
            }
            lam -= d;
            if d.norm() <= 1e-12 * (lam.norm() + 1.0) {
                break;
            }
        }
        if root.lambda.im == 0.0 {
            lam.im = 0.0;
        }
        Ok(lam)
    }

    /// Whether an odd number of real roots lies beyond z = 1 (a diverged
    /// static mode): `det T(1) < 0` (see the module doc).
    pub fn divergent(&self) -> Result<bool> {
        let (T, _) = self.t_and_derivative(c64::new(1.0, 0.0));
        let Tr = Mat::<f64>::from_fn(T.nrows(), T.ncols(), |i, j| T[(i, j)].re);
        let d = Tr.determinant();
        if !d.is_finite() {
            return Err(Error::Numerical {
                what: format!(
                    "non-finite det T(1) at {} m/s (a lattice pole at z = 1?)",
                    self.coupling.speed
                ),
            });
        }
        Ok(d < 0.0)
    }
}

/// Right and left null vectors (unit norm) of a nearly singular T from its
/// factorisation: one inverse-iteration step from a fixed generic vector
/// (deterministic); `None` if the factorisation is exactly singular.
fn null_vectors(
    lu: &faer::linalg::solvers::PartialPivLu<c64>,
    n: usize,
) -> Option<(Vec<c64>, Vec<c64>)> {
    let b = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(1.0, 0.3 * i as f64 / n as f64));
    let mut v = b.clone();
    lu.solve_in_place(v.as_mut());
    let mut u = b;
    lu.solve_adjoint_in_place(u.as_mut());
    let (nv, nu) = (v.norm_l2(), u.norm_l2());
    if nv.is_finite() && nu.is_finite() && nv > 0.0 && nu > 0.0 {
        Some((
            (0..n).map(|i| v[(i, 0)] / nv).collect(),
            (0..n).map(|i| u[(i, 0)] / nu).collect(),
        ))
    } else {
        None
    }
}

/// MAC of two complex vectors: `|aᴴb|² / (|a|² |b|²)` ∈ [0, 1].
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let ab: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let na: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let nb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    if na > 0.0 && nb > 0.0 {
        ab.norm_sqr() / (na * nb)
    } else {
        0.0
    }
}
