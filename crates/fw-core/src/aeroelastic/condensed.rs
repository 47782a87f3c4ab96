//! The fast path's per-speed system: Eq. (20) condensed onto the 2R
//! structural coordinates, and the root finders on it. The lattice enters
//! only through its transfer function G(z) ([`LatticeTransfer`], the wake
//! eliminated in closed form).
//!
//! Eliminating the lattice state ξ from `z (ξ, x) = S (ξ, x)`:
//!
//! ```text
//!   T(z) x = 0,   T(z) = z I − X_x − K G(z) S_U,
//!   G(z) = F_g (zI − M_a)⁻¹ M_a B_in,
//! ```
//!
//! with the structural blocks of [`coupling`]: `(I − ρU G D₁ S_U) x⁺ =
//! (Φ + ρU G D₀ S_U) x + ρU G y_lag`, `S_U = diag(I, U I)`, D₀, D₁ the
//! lattice's feed-through. `det(zI − S) = det(zI − M_a) · det T(z)`: away
//! from the lattice's own roots, the roots of the 2R × 2R matrix function T
//! are exactly the eigenvalues of S, and G is the same speed-independent
//! object at every airspeed (in step units). A branch root by Newton from
//! the previous speed's root then costs a few evaluations of G instead of
//! the O((n + 2R)³) dense eigenproblem.
//!
//! Root finders:
//! - [`Condensed::newton`]: Newton through T (Lancaster's trace form)
//!   `δλ = −1 / (Δt z tr(T(z)⁻¹ T'(z)))`, quadratic for a simple root; on
//!   det T alone, since the characteristic polynomial of the full lattice
//!   has all n ≈ 10³ lattice roots, and outside their ring (|z| near 1,
//!   where the branches are) they add ≈ nΔt to its log-derivative;
//!   converged at a step below [`TOLERANCE`] relative, or one evaluation
//!   earlier once the steps shrink quadratically and the error they leave
//!   is below [`FAST_TOLERANCE`] (so the answer is the same to rounding);
//! - [`Condensed::newton_deflated`]: the same on `det T / Π (λ − λ_j)`, a
//!   root other than known ones; [`Condensed::neighbour`] uses it;
//! - [`Condensed::contour_roots`]: every root in a disc, by Beyn's
//!   contour integral;
//! - [`Condensed::divergent`]: `sign det(I − S) = (−1)^(number of real
//!   z > 1)` (complex pairs and real z < 1 contribute positive factors);
//!   the lattice is stable (every eigenvalue of M_a inside the unit
//!   circle: real ones give `1 − z > 0`, pairs `|1 − z|² > 0`), so
//!   `det(I − M_a) > 0` and a real root has crossed z = 1 exactly when
//!   `det T(1) < 0`. M_a is the whole lattice's map, wake included: the
//!   transfer function eliminates the wake in closed form and its
//!   feed-through `D₀ = F₊ M_a B_in + F₋ B_in`, `D₁ = F₊ B_in` (`M_a B_in =
//!   −A⁻¹B B_in`, solved through the wake rows) is the dense map's to
//!   rounding, so T(1) is. The sign test decides only where det T(1) is
//!   not rounding: a static mode without stiffness (a free hinge whose
//!   fold makes no downwash, structural Ω = 0 and no aerodynamic
//!   stiffness) has the root z = 1 at every speed, and the computed det
//!   T(1) has either sign there (|z − 1| ≈ 1e-14, moved by any change of
//!   summation order). A root within [`STATIC_ROOT_TOLERANCE`] of z = 1 —
//!   Newton's step from z = 1, `1/|tr(T(1)⁻¹T'(1))|`, since `d ln det
//!   T/dz = tr(T⁻¹T') = Σ 1/(z − z_j) + (regular)` is dominated by the
//!   nearest root there — is on the divergence boundary and counts as
//!   divergent: the static stiffness is singular.

use std::ops::{Deref, DerefMut};
use std::sync::{Mutex, PoisonError};

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

use crate::error::{Error, Result};

use crate::aero::LatticeTransfer;
use crate::aero::transfer::TransferWork;
use crate::smallmat::{self, Split, raxpy_sum};

use super::discretize::Scheme;
use super::structure::{StructuralBlocks, Structure};

/// Newton iterations allowed for one root.
pub(crate) const MAX_ITERATIONS: usize = 30;
/// Relative step |δλ| / (|λ| + 1 s⁻¹) at which Newton has converged.
const TOLERANCE: f64 = 1e-11;
/// Newton has also converged, one evaluation early, when its steps
/// shrink at least this fast, `|δ_k| ≤ FAST_RATIO |δ_{k−1}|` …
const FAST_RATIO: f64 = 1e-2;
/// … and the error left after step k, `|δ_k|³ / |δ_{k−1}|²` (quadratic
/// convergence, `e_{k+1} = C e_k²` with `C ≈ |δ_k| / |δ_{k−1}|²`), is
/// below this relative size, a thousandth of [`TOLERANCE`] (the step the
/// skipped evaluation would take).
const FAST_TOLERANCE: f64 = 1e-14;
/// Quadrature points on the circle of [`Condensed::roots_in_disc`].
pub const DISC_POINTS: usize = 32;

/// What a Newton run is to deliver.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Want {
    /// The root to full accuracy ([`TOLERANCE`], [`FAST_TOLERANCE`]) and
    /// its right null vector.
    Vector,
    /// The root to full accuracy only.
    Root,
    /// The root only, the run stopped as soon as the distance left to it
    /// is estimated at most this [1/s] (quadratic convergence), or at full
    /// accuracy if that comes first.
    Within(f64),
}

/// A converged branch root with its null vectors.
#[derive(Debug, Clone)]
pub struct BranchRoot {
    /// λ = ln(z)/Δt [1/s].
    pub lambda: c64,
    /// Right null vector v of T (structural state `(ν̇, ν)`, unit norm).
    pub right: Vec<c64>,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The per-speed structural blocks of the coupled map condensed onto the
/// structure (see the module doc): `x⁺ = X_x x + K y_lag`, with
/// `X_x = H⁻¹(Φ + ρU G D₀ S_U)`, `K = H⁻¹ ρU G` and `H = I − ρU G D₁ S_U`.
#[derive(Debug, Clone)]
pub struct Coupling {
    /// Airspeed U [m/s].
    pub speed: f64,
    /// Lattice step Δt = Δx/U [s].
    pub dt: f64,
    /// X_x (2R × 2R).
    pub Xx: Mat<f64>,
    /// K (2R × R).
    pub K: Mat<f64>,
    /// The diagonal of S_U = diag(I, U I) (2R).
    pub su: Vec<f64>,
}

/// The structural blocks `X_x`, `K` of the coupled map condensed onto the
/// structure (see the module doc) for the lattice `lattice` (its
/// feed-through `D₀`, `D₁`, R × 2R, and element size Δx), at `speed` [m/s]
/// and `density` [kg/m³]: `H = I − ρU G D₁ S_U`, `X_x = H⁻¹(Φ + ρU G D₀ S_U)`,
/// `K = H⁻¹ ρU G`.
pub fn coupling(
    lattice: &LatticeTransfer,
    structure: &Structure,
    speed: f64,
    density: f64,
    scheme: Scheme,
) -> Result<Coupling> {
    let (D0, D1, panel_length) = (&lattice.D0, &lattice.D1, lattice.panel_length);
    let R = D0.nrows();
    if structure.omega.len() != R {
        return Err(Error::input(
            "modes.system_modes",
            "structure and aero model sizes differ",
        ));
    }
    let dt = panel_length / speed;
    let blocks = StructuralBlocks::new(structure, dt, density * speed, scheme);
    let su: Vec<f64> = (0..2 * R)
        .map(|j| if j < R { 1.0 } else { speed })
        .collect();
    let H = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| {
        let (m, g) = blocks.gq[i];
        f64::from(u8::from(i == j)) - g * D1[(m, j)] * su[j]
    });
    let Rhs = Mat::<f64>::from_fn(2 * R, 3 * R, |i, j| {
        let (m, g) = blocks.gq[i];
        if j < 2 * R {
            blocks.phi[(i, j)] + g * D0[(m, j)] * su[j]
        } else {
            blocks.g(i, j - 2 * R)
        }
    });
    let lu = H.partial_piv_lu();
    let mut X = Rhs;
    lu.solve_in_place(X.as_mut());
    for j in 0..X.ncols() {
        for i in 0..X.nrows() {
            if !X[(i, j)].is_finite() {
                return Err(Error::Numerical {
                    what: format!("non-finite structural step at {speed} m/s (H singular?)"),
                });
            }
        }
    }
    Ok(Coupling {
        speed,
        dt,
        Xx: X.subcols(0, 2 * R).to_owned(),
        K: X.subcols(2 * R, R).to_owned(),
        su,
    })
}

/// The condensed system at one speed: T(z) and T'(z).
pub struct Condensed<'a> {
    lattice: &'a LatticeTransfer,
    /// Where its Newton runs take their scratch spaces from.
    pool: Pool<'a>,
    /// The structural blocks at this speed.
    pub coupling: Coupling,
    /// Rows of T, 2R.
    n: usize,
    /// K (2R × R, row-major).
    k: Vec<f64>,
    /// X_x (2R × 2R, row-major).
    x: Vec<f64>,
}

/// Newton scratch spaces kept for reuse by the condensed systems of one
/// lattice at many speeds (a sweep's): a run takes one and gives it back
/// when it ends. Every evaluation overwrites a scratch space whole, so
/// which one a run gets does not change its result.
#[derive(Default)]
pub struct WorkPool {
    spare: Mutex<Vec<NewtonWork>>,
}

impl WorkPool {
    /// The spare scratch spaces (a panic elsewhere cannot leave them
    /// inconsistent: each is pushed and popped whole).
    fn spare(&self) -> std::sync::MutexGuard<'_, Vec<NewtonWork>> {
        self.spare.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Scratch spaces kept now.
    pub fn spare_count(&self) -> usize {
        self.spare().len()
    }
}

/// A condensed system's own pool, or one shared by a sweep.
enum Pool<'a> {
    Own(WorkPool),
    Shared(&'a WorkPool),
}

impl Pool<'_> {
    fn get(&self) -> &WorkPool {
        match self {
            Pool::Own(p) => p,
            Pool::Shared(p) => p,
        }
    }
}

/// A scratch space taken from a [`WorkPool`], given back on drop.
struct Pooled<'p> {
    work: Option<NewtonWork>,
    pool: &'p WorkPool,
}

impl Deref for Pooled<'_> {
    type Target = NewtonWork;
    fn deref(&self) -> &NewtonWork {
        self.work.as_ref().expect("taken until drop")
    }
}

impl DerefMut for Pooled<'_> {
    fn deref_mut(&mut self) -> &mut NewtonWork {
        self.work.as_mut().expect("taken until drop")
    }
}

impl Drop for Pooled<'_> {
    fn drop(&mut self) {
        if let Some(w) = self.work.take() {
            self.pool.spare().push(w);
        }
    }
}

/// Scratch space of Newton runs (one per run, or per rayon task of
/// [`Condensed::newton_all`], taken from a [`WorkPool`]; each evaluation
/// overwrites it whole): the
/// transfer function's, G and G′ (R × 2R), T and T′ (2R × 2R, T then its
/// LU factors with the pivots `perm`), split complex, row-major.
struct NewtonWork {
    transfer: TransferWork,
    G: Split,
    Gd: Split,
    T: Split,
    Td: Split,
    perm: Vec<usize>,
}

/// One evaluation of [`Condensed::log_derivative`] in the instruction set
/// found at run time (pulp dispatch).
struct LogDerivative<'c, 'a, 'w> {
    sys: &'c Condensed<'a>,
    lam: c64,
    w: &'w mut NewtonWork,
}

impl pulp::WithSimd for LogDerivative<'_, '_, '_> {
    type Output = c64;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> c64 {
        let LogDerivative { sys, lam, w } = self;
        let dt = sys.coupling.dt;
        let z = (lam * dt).exp();
        sys.t_into(simd, z, w);
        smallmat::lu_in_place(simd, &mut w.T, sys.n, &mut w.perm);
        smallmat::lu_solve(simd, &w.T, sys.n, &w.perm, &mut w.Td);
        let tr: c64 = (0..sys.n).map(|i| w.Td.get(i * sys.n + i)).sum();
        tr * z * dt
    }
}

impl<'a> Condensed<'a> {
    /// The condensed system of `lattice` at one speed, from its structural
    /// blocks there ([`coupling`]), with scratch spaces of its own.
    pub fn new(lattice: &'a LatticeTransfer, coupling: Coupling) -> Self {
        Self::build(lattice, coupling, Pool::Own(WorkPool::default()))
    }

    /// [`Condensed::new`] taking its scratch spaces from `pool` (shared by
    /// the condensed systems of `lattice` at other speeds).
    pub fn with_pool(lattice: &'a LatticeTransfer, coupling: Coupling, pool: &'a WorkPool) -> Self {
        Self::build(lattice, coupling, Pool::Shared(pool))
    }

    fn build(lattice: &'a LatticeTransfer, coupling: Coupling, pool: Pool<'a>) -> Self {
        let row_major = |m: &Mat<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
                .collect()
        };
        Condensed {
            lattice,
            pool,
            n: coupling.Xx.nrows(),
            k: row_major(&coupling.K),
            x: row_major(&coupling.Xx),
            coupling,
        }
    }

    /// A scratch space from the pool (a new one if none there fits).
    fn work(&self) -> Pooled<'_> {
        let pool = self.pool.get();
        let spare = pool.spare().pop();
        let work = match spare {
            Some(w) if w.perm.len() == self.n && self.lattice.fits(&w.transfer) => w,
            _ => self.new_work(),
        };
        Pooled {
            work: Some(work),
            pool,
        }
    }

    fn new_work(&self) -> NewtonWork {
        let (n, R) = (self.n, self.n / 2);
        NewtonWork {
            transfer: self.lattice.work(),
            G: Split::zeros(R * n),
            Gd: Split::zeros(R * n),
            T: Split::zeros(n * n),
            Td: Split::zeros(n * n),
            perm: vec![0; n],
        }
    }

    /// `T(z) = zI − X_x − K G(z) S_U` and `T'(z) = I − K G'(z) S_U` into
    /// `w.T`, `w.Td` (row-major; K real: row i of K G S_U is Σ_m K_im
    /// times row m of G S_U).
    #[inline(always)]
    fn t_into<S: pulp::Simd>(&self, simd: S, z: c64, w: &mut NewtonWork) {
        let (n, R) = (self.n, self.n / 2);
        self.lattice
            .transfer_simd(simd, z, &mut w.transfer, &mut w.G, &mut w.Gd);
        // G S_U, G' S_U: column j of each scaled by s_j (a complex number
        // times a real one, part by part).
        let su = &self.coupling.su;
        for part in [&mut w.G.re, &mut w.G.im, &mut w.Gd.re, &mut w.Gd.im] {
            for row in part[..R * n].chunks_exact_mut(n) {
                for (g, &s) in row.iter_mut().zip(su) {
                    *g *= s;
                }
            }
        }
        // Rows of whole vectors are summed in registers (the same fused
        // operations in the same order as the raxpy per term below).
        let vectors = if n.is_multiple_of(S::F64_LANES) {
            n / S::F64_LANES
        } else {
            0
        };
        for i in 0..n {
            let r = i * n..(i + 1) * n;
            let (tr, ti) = (&mut w.T.re[r.clone()], &mut w.T.im[r.clone()]);
            let (tdr, tdi) = (&mut w.Td.re[r.clone()], &mut w.Td.im[r.clone()]);
            for (t, &x) in tr.iter_mut().zip(&self.x[r]) {
                *t = -x;
            }
            ti.fill(0.0);
            tdr.fill(0.0);
            tdi.fill(0.0);
            tr[i] += z.re;
            ti[i] += z.im;
            tdr[i] += 1.0;
            let k = &self.k[i * R..(i + 1) * R];
            let a = |m: usize| c64::new(k[m], 0.0);
            let rows = |xr, xi| smallmat::Rows::<S, _> {
                terms: R,
                a,
                xr,
                xi,
            };
            let t = rows(S::as_simd_f64s(&w.G.re).0, S::as_simd_f64s(&w.G.im).0);
            let (trv, tiv) = (S::as_mut_simd_f64s(tr).0, S::as_mut_simd_f64s(ti).0);
            if smallmat::with_vectors!(vectors, raxpy_sum::<S>(simd, trv, tiv, &t)) {
                let td = rows(S::as_simd_f64s(&w.Gd.re).0, S::as_simd_f64s(&w.Gd.im).0);
                let (tdrv, tdiv) = (S::as_mut_simd_f64s(tdr).0, S::as_mut_simd_f64s(tdi).0);
                smallmat::with_vectors!(vectors, raxpy_sum::<S>(simd, tdrv, tdiv, &td));
                continue;
            }
            for m in 0..R {
                let k = self.k[i * R + m];
                let g = m * n..(m + 1) * n;
                let (gr, gi) = (&w.G.re[g.clone()], &w.G.im[g.clone()]);
                smallmat::raxpy(simd, tr, ti, gr, gi, k);
                smallmat::raxpy(simd, tdr, tdi, &w.Gd.re[g.clone()], &w.Gd.im[g], k);
            }
        }
    }

    /// `T(z)` and `dT/dz` (both 2R × 2R).
    pub fn t_and_derivative(&self, z: c64) -> (Mat<c64>, Mat<c64>) {
        struct Eval<'c, 'a, 'w>(&'c Condensed<'a>, c64, &'w mut NewtonWork);
        impl pulp::WithSimd for Eval<'_, '_, '_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: pulp::Simd>(self, simd: S) {
                self.0.t_into(simd, self.1, self.2)
            }
        }
        let mut w = self.work();
        pulp::Arch::new().dispatch(Eval(self, z, &mut w));
        let n = self.n;
        (
            Mat::from_fn(n, n, |i, j| w.T.get(i * n + j)),
            Mat::from_fn(n, n, |i, j| w.Td.get(i * n + j)),
        )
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
    pub fn contour_roots(&self, center: c64, radius: f64) -> Result<Option<Vec<c64>>> {
        let n = self.n;
        let dt = self.coupling.dt;
        let m = DISC_POINTS;
        let mut A0 = Mat::<c64>::zeros(n, n);
        let mut A1 = Mat::<c64>::zeros(n, n);
        let mut scale = 0.0f64;
        for j in 0..m {
            let th = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / m as f64;
            let e = c64::new(th.cos(), th.sin());
            let lam = center + e * radius;
            let (T, _) = self.t_and_derivative((lam * dt).exp());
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
        let mu = Bm.eigenvalues().map_err(|e| Error::Numerical {
            what: format!("eigenvalues of the contour pencil: {e:?}"),
        })?;
        for u in mu {
            let guess = center + u * radius;
            let Some(l) = self.root_deflated(guess, &[], 2.0 * radius)? else {
                continue;
            };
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
        self.newton_deflated(guess, &[], newton_radius(guess))
    }

    /// Newton from each guess, in parallel over the guesses (rayon; one
    /// scratch space per task, every evaluation overwrites it whole).
    pub fn newton_all(&self, guesses: &[c64]) -> Result<Vec<Option<BranchRoot>>> {
        use rayon::prelude::*;
        guesses
            .par_iter()
            .map_init(
                || self.work(),
                |w, &g| self.newton_in(g, &[], newton_radius(g), Want::Vector, w),
            )
            .collect()
    }

    /// The root that Newton from `guess` converges to, found once the
    /// distance left to it is estimated at most `accuracy` [1/s] (or to full
    /// accuracy, if that comes first); `None` if Newton fails. For a test of
    /// where Newton leads, whose threshold is far above `accuracy`.
    pub fn root_within(&self, guess: c64, accuracy: f64) -> Result<Option<c64>> {
        Ok(self
            .newton_in(
                guess,
                &[],
                newton_radius(guess),
                Want::Within(accuracy),
                &mut self.work(),
            )?
            .map(|r| r.lambda))
    }

    /// A root other than `found` (and its conjugate) by deflated Newton
    /// from `guess`, within `radius` [1/s] of it.
    pub fn neighbour(&self, guess: c64, found: c64, radius: f64) -> Result<Option<c64>> {
        self.root_deflated(guess, &[found], radius)
    }

    /// The root of [`Condensed::newton_deflated`] without its null vector.
    fn root_deflated(&self, guess: c64, deflate: &[c64], radius: f64) -> Result<Option<c64>> {
        Ok(self
            .newton_in(guess, deflate, radius, Want::Root, &mut self.work())?
            .map(|r| r.lambda))
    }

    /// Newton on `det T / Π_j (λ − λ_j)`: a root other than the known roots `deflate` (each with its conjugate
    /// when complex), from `guess`, given up once an iterate is farther than
    /// `radius` [1/s] from it.
    pub fn newton_deflated(
        &self,
        guess: c64,
        deflate: &[c64],
        radius: f64,
    ) -> Result<Option<BranchRoot>> {
        self.newton_in(guess, deflate, radius, Want::Vector, &mut self.work())
    }

    /// [`Condensed::newton_deflated`] in the scratch space `w`, to the
    /// accuracy and with the null vector `want` asks for (`right` is empty
    /// unless [`Want::Vector`]).
    fn newton_in(
        &self,
        guess: c64,
        deflate: &[c64],
        radius: f64,
        want: Want,
        w: &mut NewtonWork,
    ) -> Result<Option<BranchRoot>> {
        let vectors = want == Want::Vector;
        let enough = match want {
            Want::Within(accuracy) => accuracy,
            Want::Vector | Want::Root => 0.0,
        };
        let dt = self.coupling.dt;
        let mut lam = guess;
        let one = c64::new(1.0, 0.0);
        let mut last_step = f64::INFINITY;
        for it in 1..=MAX_ITERATIONS {
            let mut dlog = self.log_derivative(lam, w);
            for &l in deflate {
                dlog -= one / (lam - l);
                if l.im != 0.0 {
                    dlog -= one / (lam - l.conj());
                }
            }
            let d = one / dlog;
            if !(d.re.is_finite() && d.im.is_finite()) {
                // T exactly singular: λ is a root to working precision.
                if !vectors {
                    return Ok(Some(BranchRoot {
                        lambda: lam,
                        right: Vec::new(),
                        iterations: it,
                    }));
                }
                return self.finish(lam, it, w).map(Some);
            }
            lam -= d;
            if (lam - guess).norm() > radius {
                return Ok(None);
            }
            let (step, scale) = (d.norm(), lam.norm() + 1.0);
            // Quadratic convergence, e_{k+1} ≈ |δ_k|³ / |δ_{k−1}|² left.
            let left = step * (step / last_step).powi(2);
            let fast = last_step.is_finite() && step <= FAST_RATIO * last_step;
            let quadratic = fast && (left <= FAST_TOLERANCE * scale || left <= enough);
            last_step = step;
            if step <= TOLERANCE * scale || quadratic {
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
                // The last factorisation is one Newton step from the root:
                // one inverse-iteration step there gives the null vectors
                // (conjugated with the root).
                if !vectors {
                    return Ok(Some(BranchRoot {
                        lambda: lam,
                        right: Vec::new(),
                        iterations: it,
                    }));
                }
                if let Some(v) = null_vector(&w.T, &w.perm, self.n) {
                    let right = if conj {
                        v.iter().map(|a| a.conj()).collect()
                    } else {
                        v
                    };
                    return Ok(Some(BranchRoot {
                        lambda: lam,
                        right,
                        iterations: it,
                    }));
                }
                return self.finish(lam, it, w).map(Some);
            }
        }
        Ok(None)
    }

    /// `d/dλ ln det T(z)` at `z = e^{λΔt}`, `Δt z tr(T(z)⁻¹ T'(z))`,
    /// leaving the LU factors of T(z) in `w`.
    fn log_derivative(&self, lam: c64, w: &mut NewtonWork) -> c64 {
        pulp::Arch::new().dispatch(LogDerivative { sys: self, lam, w })
    }

    /// The right null vector at a converged root, from a new factorisation
    /// there.
    fn finish(&self, lambda: c64, iterations: usize, w: &mut NewtonWork) -> Result<BranchRoot> {
        let n = self.n;
        let mut lam = lambda;
        for attempt in 0..3 {
            // The LU of T(z) (the log-derivative's trace is not needed).
            self.log_derivative(lam, w);
            if let Some(right) = null_vector(&w.T, &w.perm, n) {
                return Ok(BranchRoot {
                    lambda,
                    right,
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

    /// Whether the static aeroelastic stiffness has turned singular: an
    /// odd number of real roots beyond z = 1 (`det T(1) < 0`, see the module
    /// doc), or a root at z = 1 itself to [`STATIC_ROOT_TOLERANCE`] (a
    /// static mode without stiffness, such as a free hinge whose fold makes
    /// no downwash), where the sign of det T(1) is rounding. The distance of
    /// the nearest root from z = 1 is Newton's step there,
    /// `|δz| = 1 / |tr(T(1)⁻¹ T'(1))|` (`d ln det T/dz = tr(T⁻¹T')`, the
    /// pole of the nearest root dominating within |δz| ≪ 1).
    pub fn divergent(&self) -> Result<bool> {
        // T(1) (λ = 0) factored in the workspace, with tr(T(1)⁻¹ T'(1)).
        let mut w = self.work();
        let tr = self.log_derivative(c64::new(0.0, 0.0), &mut w) / self.coupling.dt;
        // T(1) is real: the sign of det T(1) is that of U's diagonal times
        // the pivots' parity; a zero pivot (det T(1) = 0) leaves the later
        // factors non-finite.
        let n = self.n;
        let (mut negative, mut zero, mut finite) = (false, false, true);
        for (k, &p) in w.perm.iter().enumerate() {
            let u = w.T.re[k * n + k];
            if u == 0.0 {
                zero = true;
                break;
            }
            finite &= u.is_finite();
            negative ^= (u < 0.0) ^ (p != k);
        }
        let positive = !(zero || negative);
        if !finite {
            return Err(Error::Numerical {
                what: format!(
                    "non-finite det T(1) at {} m/s (a lattice pole at z = 1?)",
                    self.coupling.speed
                ),
            });
        }
        if !positive {
            return Ok(true);
        }
        // A root within STATIC_ROOT_TOLERANCE of z = 1: Newton's step
        // 1 / tr(T(1)⁻¹ T'(1)) (non-finite for an exactly singular T(1)).
        let step = 1.0 / tr.norm();
        Ok(!step.is_finite() || step <= STATIC_ROOT_TOLERANCE)
    }

    /// The number of roots of the coupled map (Eq. 20, lattice and
    /// structure together, tracked or not) outside the unit circle, by the
    /// argument principle on the exterior of |z| = 1; `None` where the count
    /// cannot be settled (a root on the circle to rounding, or the phase
    /// not resolved within [`WINDING_MAX_EVALUATIONS`]).
    ///
    /// `det T(z)` is analytic for |z| ≥ 1 (the lattice's poles, the
    /// eigenvalues of M_a, lie inside: it is stable) and grows as `z^n`
    /// (n = 2R rows; G is strictly proper). With the smoothing factors
    /// `g(z) = det T(z) / (z^{n−m} Π_k (z − z_k))` over m points z_k inside
    /// the circle (`near`, branch roots λ [1/s] mapped by z = e^{λΔt}, with
    /// their conjugates; those not strictly inside are left out) and n − m
    /// at z = 0, g is analytic outside the circle, tends to 1 at infinity
    /// and has the same zeros there, so the exterior argument principle
    /// gives `N_out = −W`, W the winding number of g along the circle
    /// counterclockwise. The points z_k need not be roots: any point inside
    /// leaves the count unchanged, and the branch roots take the rapid
    /// phase turns of the lightly damped modes near the circle out of g. T(z̄) is the conjugate of T(z) (real coefficients), so W is
    /// the phase change along the upper half circle θ ∈ [0, π] divided by π,
    /// followed in steps of at most [`WINDING_MAX_STEP`] that change g by at
    /// most [`WINDING_MAX_CHANGE`] relative (a phase increment below 0.26
    /// rad, so none of ±2π is lost).
    pub fn roots_outside_unit_circle(&self, near: &[c64]) -> Result<Option<usize>> {
        let n = self.n;
        let dt = self.coupling.dt;
        let mut points: Vec<c64> = Vec::new();
        for l in near {
            let z = (l * dt).exp();
            if z.norm() < 1.0 - 1e-9 {
                points.push(z);
                if l.im != 0.0 {
                    points.push(z.conj());
                }
            }
        }
        // z^{m − n} on the circle: the remaining n − m factors at z = 0.
        let power = points.len() as f64 - n as f64;
        let g = |theta: f64| -> c64 {
            let z = c64::new(theta.cos(), theta.sin());
            let (T, _) = self.t_and_derivative(z);
            let turn = c64::new((power * theta).cos(), (power * theta).sin());
            points
                .iter()
                .fold(T.determinant() * turn, |d, p| d / (z - p))
        };
        let pi = std::f64::consts::PI;
        let mut theta = 0.0;
        let mut g0 = g(theta);
        let mut step = WINDING_MAX_STEP;
        let mut phase = 0.0;
        let mut evaluations = 1;
        while theta < pi {
            if !(g0.is_finite() && g0.norm() > 0.0) || evaluations >= WINDING_MAX_EVALUATIONS {
                return Ok(None);
            }
            let t1 = (theta + step).min(pi);
            let g1 = g(t1);
            evaluations += 1;
            let ratio = g1 / g0;
            if !ratio.is_finite() {
                return Ok(None);
            }
            if (ratio - c64::new(1.0, 0.0)).norm() > WINDING_MAX_CHANGE {
                step *= 0.5;
                if step < 1e-13 {
                    return Ok(None);
                }
                continue;
            }
            phase += ratio.im.atan2(ratio.re);
            theta = t1;
            g0 = g1;
            step = (step * 2.0).min(WINDING_MAX_STEP);
        }
        let winding = phase / pi;
        let w = winding.round();
        if (winding - w).abs() > 0.1 {
            return Ok(None);
        }
        Ok((w <= 0.0).then_some(-w as usize))
    }
}

/// How far [1/s] an undeflated Newton run may move from its guess before
/// it counts as failed: ten times `|guess| + 1`.
fn newton_radius(guess: c64) -> f64 {
    10.0 * (guess.norm() + 1.0)
}

/// Largest angular step [rad] of [`Condensed::roots_outside_unit_circle`]
/// along the half circle (at least 64 evaluations of T).
pub const WINDING_MAX_STEP: f64 = std::f64::consts::PI / 64.0;
/// Largest relative change `|g₁/g₀ − 1|` of the smoothed determinant over
/// one accepted step of [`Condensed::roots_outside_unit_circle`].
pub const WINDING_MAX_CHANGE: f64 = 0.25;
/// Evaluations of T allowed for one count by
/// [`Condensed::roots_outside_unit_circle`].
pub const WINDING_MAX_EVALUATIONS: usize = 4000;

/// Relative distance `|z − 1|` within which a real root counts as at
/// z = 1 (λ = 0), on the divergence boundary: a thousand times the
/// rounding of det T near z = 1 in the free-hinge case (a mechanism with
/// no aerodynamic stiffness, whose exact root z = 1 comes out at
/// |z − 1| ≈ 1e-14 of either sign), and far below any speed resolution
/// (λ = (z − 1)/Δt).
pub const STATIC_ROOT_TOLERANCE: f64 = 1e-11;

/// The right null vector (unit norm) of a nearly singular T from its LU
/// factors `lu`, `perm` ([`smallmat::lu_in_place`]): one inverse-iteration
/// step from a fixed generic vector (deterministic); `None` if the
/// factorisation is exactly singular.
fn null_vector(lu: &Split, perm: &[usize], n: usize) -> Option<Vec<c64>> {
    let b: Vec<c64> = (0..n)
        .map(|i| c64::new(1.0, 0.3 * i as f64 / n as f64))
        .collect();
    let v = smallmat::solve_one(lu, n, perm, &b);
    let norm = v.iter().map(|a| a.norm_sqr()).sum::<f64>().sqrt();
    (norm.is_finite() && norm > 0.0).then(|| v.iter().map(|a| a / norm).collect())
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
