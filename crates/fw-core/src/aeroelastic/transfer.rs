//! The fast path's per-speed work: Eq. (20) condensed onto the 2R
//! structural coordinates, and Newton's method on the roots of the
//! branches. The lattice enters only through its transfer function G(z)
//! ([`LatticeTransfer`]): exact, with the wake eliminated
//! ([`super::wake_elimination`], the default), or reduced
//! ([`super::reduced`]).
//!
//! Eliminating the lattice state ξ from `z (ξ, x) = S (ξ, x)`:
//!
//! ```text
//!   T(z) x = 0,   T(z) = z I − X_x − K G(z) S_U,
//!   G(z) = F_g (zI − M_a)⁻¹ M_a B_in          (exact),
//!        = Σ_k (C_r V)_k (V⁻¹ B_r)_k / (z − p_k)  (reduced, r poles p_k),
//! ```
//!
//! and `det(zI − S) = det(zI − M) · det T(z)` (M the lattice's one-step
//! map): away from the lattice's own roots, the roots of the 2R × 2R matrix
//! function T are exactly the eigenvalues of S, and G is the same
//! speed-independent object at every airspeed (in step units). A branch
//! root by Newton from the previous speed's root then costs a few
//! evaluations of G instead of the O((n + 2R)³) dense eigenproblem.
//!
//! - Newton through T (Lancaster's trace form):
//!   `δλ = −1 / (Δt z (tr(T(z)⁻¹ T'(z)) + Σ_k 1/(z − p_k)))`, quadratic
//!   for a simple root, with the pole terms for the reduced lattice only:
//!   there they cancel the poles of det T (Newton on the characteristic
//!   polynomial), so a root among the r lag poles is not thrown off by a
//!   nearby pole; for the exact lattice the n ≈ 10³ roots of that
//!   polynomial would bias the step (see [`super::wake_elimination`]).
//! - Divergence: `sign det(I − S) = (−1)^(number of real z > 1)` (complex
//!   pairs and real z < 1 contribute positive factors); the lattice is
//!   stable, so `det(I − M) > 0` and a real root has crossed z = 1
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

use super::discretize::Scheme;
use super::hessenberg::HessenbergAero;
use super::reduced::{Coupling, ReducedAero, coupling};
use super::state_space::Structure;
use super::to_complex;

/// Newton iterations allowed for one root.
const MAX_ITERATIONS: usize = 30;
/// Relative step |δλ| / (|λ| + 1 s⁻¹) at which Newton has converged.
const TOLERANCE: f64 = 1e-11;
/// Quadrature points on the circle of [`Condensed::roots_in_disc`].
pub const DISC_POINTS: usize = 32;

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

/// A lattice transfer function `G(z)` (R × 2R from the inputs `(ν̇, Uν)` to
/// the generalized forces per ρU, feed-through removed, in step units):
/// the reduced pole–residue form ([`ReducedAero`]) or the exact one with
/// the wake eliminated ([`super::wake_elimination::ExactAero`]).
pub trait LatticeTransfer: Sync {
    /// `G(z)`, `dG/dz` and, where Newton should run on the characteristic
    /// polynomial rather than on det T, the pole sum `Σ_k 1/(z − p_k)` of
    /// the lattice's own one-step map (see [`Condensed::newton_deflated`]).
    fn transfer(&self, z: c64) -> (Mat<c64>, Mat<c64>, Option<c64>);

    /// The feed-through `D₀ = F_g B_in`, `D₁ = F₊ B_in` (R × 2R) and the
    /// element size Δx [m].
    fn feedthrough(&self) -> (&Mat<f64>, &Mat<f64>, f64);

    /// The structural blocks of the coupled map at `speed` [m/s] and
    /// `density` [kg/m³] ([`super::reduced::coupling`]).
    fn coupling(
        &self,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
    ) -> Result<Coupling> {
        let (D0, D1, dx) = self.feedthrough();
        coupling(D0, D1, dx, structure, speed, density, scheme)
    }
}

impl LatticeTransfer for ReducedAero {
    /// With the pole sum: the r ≈ 230 kept poles bias the polynomial's
    /// log-derivative only by ≈ rΔt, and near a pole the polynomial form
    /// keeps Newton on the coupled root there (the θ_C = 85° branch).
    fn transfer(&self, z: c64) -> (Mat<c64>, Mat<c64>, Option<c64>) {
        let r = self.poles.len();
        let R = self.Cp.nrows();
        // vec G = P w and vec G' = P (−w²) in one product, with the
        // residues P[(i + R j), k] = (C_r V)_{ik} (V⁻¹B_r)_{kj}.
        let W = Mat::<c64>::from_fn(r, 2, |k, c| {
            let w = c64::new(1.0, 0.0) / (z - self.poles[k]);
            if c == 0 { w } else { -w * w }
        });
        let g = &self.residues * &W;
        let pole_sum: c64 = (0..r).map(|k| W[(k, 0)]).sum();
        let G = Mat::<c64>::from_fn(R, 2 * R, |i, j| g[(i + R * j, 0)]);
        let Gd = Mat::<c64>::from_fn(R, 2 * R, |i, j| g[(i + R * j, 1)]);
        (G, Gd, Some(pole_sum))
    }

    fn feedthrough(&self) -> (&Mat<f64>, &Mat<f64>, f64) {
        (&self.D0, &self.D1, self.panel_length)
    }
}

/// The condensed system at one speed: T(z) and T'(z).
pub struct Condensed<'a, L: ?Sized = ReducedAero> {
    lattice: &'a L,
    /// The structural blocks at this speed.
    pub coupling: Coupling,
    Kc: Mat<c64>,
    Xc: Mat<c64>,
}

impl<'a, L: LatticeTransfer + ?Sized> Condensed<'a, L> {
    /// Wrap the structural blocks of one speed.
    pub fn new(lattice: &'a L, coupling: Coupling) -> Self {
        Condensed {
            lattice,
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

    /// `T(z)`, `dT/dz` and the lattice's pole sum if it has one.
    fn t_parts(&self, z: c64) -> (Mat<c64>, Mat<c64>, Option<c64>) {
        let (mut G, mut Gd, pole_sum) = self.lattice.transfer(z);
        let su = &self.coupling.su;
        for j in 0..G.ncols() {
            for i in 0..G.nrows() {
                G[(i, j)] *= su[j];
                Gd[(i, j)] *= su[j];
            }
        }
        let KG = &self.Kc * &G;
        let KGd = &self.Kc * &Gd;
        let n = self.Xc.nrows();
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

    /// Every root λ [1/s] (Im λ ≥ 0) of the coupled map in the disc
    /// `|λ − center| ≤ radius`, by Beyn's contour-integral method on T:
    /// with `A_p = (1/2πi) ∮ μ^p T(λ)⁻¹ dλ` (μ = (λ − center)/radius, the
    /// trapezoidal rule on [`DISC_POINTS`] points of the circle), the
    /// eigenvalues μ inside are those of `U_kᴴ A₁ W_k Σ_k⁻¹` from the rank-k
    /// SVD `A₀ = U Σ Wᴴ`; each is then polished by Newton. T⁻¹ is analytic
    /// at the lattice's own poles (rank-one residues of T), so only coupled
    /// roots are found — those a dense solve of the same map gives there,
    /// except roots coupled to the structure only at the rounding level
    /// (the wake's last-element clusters), whose moments fall below the
    /// rank tolerance. `None` if the disc holds as many roots as T has
    /// rows (too many to separate with A₀, A₁).
    pub fn roots_in_disc(&self, center: c64, radius: f64) -> Result<Option<Vec<c64>>> {
        let n = self.Xc.nrows();
        let dt = self.coupling.dt;
        let m = DISC_POINTS;
        let mut A0 = Mat::<c64>::zeros(n, n);
        let mut A1 = Mat::<c64>::zeros(n, n);
        let mut scale = 0.0f64;
        for j in 0..m {
            let th = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / m as f64;
            let e = c64::new(th.cos(), th.sin());
            let lam = center + e * radius;
            let (T, _, _) = self.t_parts((lam * dt).exp());
            let X = T.partial_piv_lu().solve(Mat::<c64>::identity(n, n));
            let w = e * (radius / m as f64);
            for c in 0..n {
                for r in 0..n {
                    let x = X[(r, c)];
                    A0[(r, c)] += w * x;
                    A1[(r, c)] += w * e * x;
                }
            }
            scale = scale.max(X.norm_l2());
        }
        if !(scale.is_finite() && A0.norm_l2().is_finite()) {
            return Err(Error::Numerical {
                what: format!(
                    "contour integral of the condensed Eq. (20) around {center} 1/s at {} m/s",
                    self.coupling.speed
                ),
            });
        }
        let svd = A0.thin_svd().map_err(|e| Error::Numerical {
            what: format!("SVD of the contour moments: {e:?}"),
        })?;
        let sv = svd.S().column_vector();
        let tol = 1e-10 * radius * scale;
        let k = (0..n).filter(|&i| sv[i].re > tol).count();
        if k == n {
            return Ok(None);
        }
        let mut found: Vec<c64> = Vec::new();
        if k == 0 {
            return Ok(Some(found));
        }
        let Uk = svd.U().subcols(0, k);
        let Wk = svd.V().subcols(0, k);
        let mut Bm = Uk.adjoint() * &A1 * Wk;
        for c in 0..k {
            let inv = c64::new(1.0 / sv[c].re, 0.0);
            for r in 0..k {
                Bm[(r, c)] *= inv;
            }
        }
        let mu = Bm.eigenvalues().map_err(|e| Error::NoConvergence {
            what: format!("eigenvalues of the contour pencil: {e:?}"),
            iterations: 0,
        })?;
        for u in mu {
            let guess = center + u * radius;
            let Some(r) = self.newton_deflated(guess, &[], 2.0 * radius)? else {
                continue;
            };
            let l = r.lambda;
            let tiny = 1e-9 * (l.norm() + 1.0);
            if (l - center).norm() <= radius + tiny && !found.iter().any(|f| (f - l).norm() <= tiny)
            {
                found.push(l);
            }
        }
        Ok(Some(found))
    }

    /// Newton from `guess` [1/s]; `None` if it does not converge (the
    /// caller then shortens its continuation step).
    pub fn newton(&self, guess: c64) -> Result<Option<BranchRoot>> {
        self.newton_deflated(guess, &[], 10.0 * (guess.norm() + 1.0))
    }

    /// Newton from each guess, in parallel over the guesses (rayon).
    pub fn newton_all(&self, guesses: &[c64]) -> Result<Vec<Option<BranchRoot>>> {
        use rayon::prelude::*;
        guesses.par_iter().map(|&g| self.newton(g)).collect()
    }

    /// A root other than `found` (and its conjugate) by deflated Newton
    /// from `guess`, within `radius` [1/s] of it.
    pub fn partner(&self, guess: c64, found: c64, radius: f64) -> Result<Option<c64>> {
        Ok(self
            .newton_deflated(guess, &[found], radius)?
            .map(|r| r.lambda))
    }

    /// Newton on `det T / Π_j (λ − λ_j)` (or `det(zI − S) / Π_j (λ − λ_j)`,
    /// see [`Self::log_derivative`]):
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

    /// `d/dλ ln det T(z)` at `z = e^{λΔt}`, `Δt z tr(T(z)⁻¹ T'(z))`, plus
    /// `Δt z Σ_k 1/(z − p_k)` where the lattice supplies its pole sum (then
    /// it is `d/dλ ln det(zI − S)`, the characteristic polynomial of the
    /// coupled map, which has no poles: near an aerodynamic pole Newton sees
    /// the coupled roots there instead of being thrown off by the pole);
    /// with the LU factors of T(z).
    fn log_derivative(&self, lam: c64) -> (c64, faer::linalg::solvers::PartialPivLu<c64>) {
        let dt = self.coupling.dt;
        let z = (lam * dt).exp();
        let (T, Td, poles) = self.t_parts(z);
        let lu = T.partial_piv_lu();
        let Y = lu.solve(&Td);
        let tr: c64 = (0..Y.nrows()).map(|i| Y[(i, i)]).sum();
        ((tr + poles.unwrap_or_default()) * z * dt, lu)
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

impl Condensed<'_, ReducedAero> {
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
            let rom = self.lattice;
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
