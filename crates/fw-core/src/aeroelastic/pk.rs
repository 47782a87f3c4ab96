//! The p-k flutter method (Hassig, "An Approximate True Damping Solution
//! of the Flutter Equation by Determinant Iteration", J. Aircraft 8(11),
//! 1971, 885–889) in the form of MSC Nastran's SOL 145 `FLUTTER … PK`
//! (MSC Nastran Aeroelastic Analysis User's Guide, "Flutter Solution
//! Techniques: the PK-method"), on the generalized aerodynamic forces of
//! the discrete-time lattice.
//!
//! In the R system modes ν (unit modal masses, Eq. 10) the flutter
//! equation at airspeed U [m/s], density ρ [kg/m³] is Nastran's
//!
//! ```text
//!   [ I p² + (B − ρ U c̄ Q^I(k) / (4k)) p + (K − ½ρU² Q^R(k)) ] ν̂ = 0,
//!   p = ω (γ ± i),   k = ω c̄ / (2U),   g = 2γ = 2 Re p / Im p,
//! ```
//!
//! K = diag(Ω_i²) [1/s²], B = diag(2ξΩ_i) [1/s] (the modal damping ratio ξ
//! as viscous damping: Nastran's TABDMP1 g = 2ξ enters its PK equation as
//! B = g Ω M), c̄ = `reference.chord` [m] (Nastran's AERO REFC; the
//! reference semichord is b = c̄/2), Q = Q^R + i Q^I [m³ per unit ν] the
//! GAF matrix per q∞ = ½ρU² of harmonic motion at k. The matrices are
//! real, so the roots come in conjugate pairs; each branch keeps the one
//! with Im p ≥ 0. Frequency f = Im p / 2π [Hz], damping g (dimensionless;
//! `null` for a real root).
//!
//! Q(k) is the lattice's own frequency response ([`GafTable::new`], from
//! the transfer function `G(z)` at `z = e^{iωΔt}`, `ωΔt = 2kΔx/c̄`,
//! independent of U): `Q = 2 z^{−½} (H_s + i(2k/c̄) H_v)`, `H = G + D₀ +
//! zD₁` split into its velocity (ν̇) and slope (Uν) columns, the force of
//! the half step referred to the motion at the same instant — the matrix
//! of `fw aero --reduced-frequency` (`aero::gaf`). It is computed once per
//! model at the listed reduced frequencies (Nastran's MKAERO1 list) and
//! interpolated linearly in k between them, Nastran's default IMETH = L;
//! the steady solution is the node k = 0 (so real roots and low-frequency
//! branches need no extrapolation). A branch whose converged k lies beyond
//! the largest listed k is an input error naming
//! `pk.reduced_frequencies`; the method never extrapolates.
//!
//! Per speed and branch, k is iterated (Hassig's determinant iteration):
//! `k ← Im p(k) c̄/(2U)` with the root p(k) of the branch, by the secant
//! rule on `Im p(k) c̄/(2U) − k` from the branch's previous k, until
//! `|Δk| ≤ tolerance · max(k, k₁)` (k₁ the smallest listed k; Nastran's
//! FLUTTER EPS, there 1e-3). The branch's root among the 2R roots of the
//! flutter matrix is chosen by MAC: the modal part ν̂ of every root with
//! Im p ≥ 0 against the ν̂ of every branch at the previous speed, assigned
//! greedily highest MAC first, one-to-one. A speed step is accepted when
//! every branch converged, kept MAC ≥ [`MIN_MAC`] with its previous shape
//! and no two branches share a root; otherwise it is halved (up to
//! [`TrackParams::max_bisections`] times). The branches start at the first
//! speed from the structural modes (unit vectors, k = Ω_i c̄/(2U)) through
//! the air density raised in eight steps.
//!
//! At g = 0 the p-k root is a harmonic solution of the flutter equation
//! with the GAF at exactly its k, so the flutter crossings (refined along
//! the branch, Illinois, to [`SPEED_TOLERANCE`]) are exact up to the
//! interpolation of Q in k; away from g = 0 the p-k damping is Hassig's
//! approximation (the aerodynamics of harmonic, not decaying, motion).
//! Divergence: the static stiffness `K − ½ρU² Q^R(0)` singular, tested as
//! `det < 0` (an odd number of real roots p > 0 of the flutter equation at
//! k = 0) with the steady solution itself, not interpolated, and bisected.
//!
//! The structural equations are those of continuous time; the eigen-sweep
//! ([`super::sweep_fast`]) steps them exactly but holds the load over a
//! lattice step Δt, so the two differ at O((ωΔt)²) besides the
//! interpolation (docs/pk.md).

use faer::linalg::solvers::Eigen;
use faer::{Mat, c64};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aero::LatticeTransfer;
use crate::error::{Error, Result};
use crate::report::{PkReport, SweepResult};

use super::condensed::mac;
use super::crossings::{check_speeds, divergence_point, finish, flutter_points};
use super::{Solver, Structure, TrackParams};

/// Which flutter method a sweep uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The roots of the discrete-time state space (Eq. 20), exact at every
    /// speed ([`super::sweep_fast`], [`super::sweep_full`]).
    #[default]
    Eigen,
    /// The p-k method on the lattice GAFs ([`sweep_pk`]).
    Pk,
}

crate::keyword::keyword_enum!(Method, "method", { Eigen => "eigen", Pk => "pk" });

impl Method {
    /// Whether this is the default eigen-sweep (its JSON omits `method`).
    pub fn is_eigen(&self) -> bool {
        *self == Method::Eigen
    }
}

/// Smallest MAC between a branch's modal vectors at two consecutive speeds
/// (or air fractions) for the step to count as continuous.
pub const MIN_MAC: f64 = 0.8;

/// k iterations allowed per branch and speed.
pub const MAX_ITERATIONS: usize = 60;

/// Width of the final bracket of a refined flutter crossing [m/s].
pub const SPEED_TOLERANCE: f64 = 1e-6;

/// Air-density steps at the first speed.
const AIR_STEPS: usize = 8;

/// The settings of a p-k sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct PkParams {
    /// The listed reduced frequencies k (MKAERO1), positive, increasing [-].
    pub reduced_frequencies: Vec<f64>,
    /// Relative convergence tolerance of the k iteration (FLUTTER EPS) [-].
    pub tolerance: f64,
    /// Reference chord c̄ of k = ω c̄ / (2U) [m].
    pub reference_chord: f64,
}

/// The GAF matrices Q(k) = Q^R + i Q^I of the R modes at the nodes of the
/// k list (and the steady node k = 0), interpolated linearly in k.
#[derive(Debug, Clone)]
pub struct GafTable {
    /// The nodes [-]: 0 (when the steady solution exists) and the list.
    ks: Vec<f64>,
    /// Q^R at each node (R × R) [m³].
    re: Vec<Mat<f64>>,
    /// Q^I at each node (R × R) [m³].
    im: Vec<Mat<f64>>,
    /// The steady Q(0), for divergence (`None`: singular at z = 1).
    steady: Option<Mat<f64>>,
}

/// `Q(k)` of the lattice transfer function `aero` (module doc): real and
/// imaginary parts (R × R each), or `None` if not finite.
pub fn gaf_matrix(aero: &LatticeTransfer, reference_chord: f64, k: f64) -> Option<Mat<c64>> {
    let R = aero.D0.nrows();
    let kappa = 2.0 * k / reference_chord;
    let phase = kappa * aero.panel_length;
    let z = c64::new(phase.cos(), phase.sin());
    let zh = c64::new((0.5 * phase).cos(), -(0.5 * phase).sin());
    let (G, _) = aero.transfer(z);
    let q = Mat::<c64>::from_fn(R, R, |r, s| {
        let h = |j: usize| G[(r, j)] + aero.D0[(r, j)] + z * aero.D1[(r, j)];
        zh * (h(R + s) + c64::new(0.0, kappa) * h(s)) * 2.0
    });
    let finite =
        (0..R).all(|j| (0..R).all(|i| q[(i, j)].re.is_finite() && q[(i, j)].im.is_finite()));
    finite.then_some(q)
}

/// The largest k the lattice resolves: ωΔt = 2kΔx/c̄ < 0.9π (the
/// eigen-sweep's resolution limit, [`super::check_resolution`]).
pub fn resolved_k(aero: &LatticeTransfer, reference_chord: f64) -> f64 {
    0.45 * std::f64::consts::PI * reference_chord / aero.panel_length
}

/// The accepted k tolerances (`pk.tolerance`): from near rounding to
/// Nastran's loose default and ten times that [-].
pub const TOLERANCE_RANGE: (f64, f64) = (1e-12, 1e-2);

/// Default `pk.tolerance`: tight enough that the k iteration adds nothing
/// visible to a flutter speed (Nastran's own default EPS is 1e-3).
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Check `pk.tolerance` against [`TOLERANCE_RANGE`].
pub fn check_tolerance(tol: f64) -> Result<()> {
    let (lo, hi) = TOLERANCE_RANGE;
    if tol.is_finite() && (lo..=hi).contains(&tol) {
        return Ok(());
    }
    Err(Error::input(
        "pk.tolerance",
        format!(
            "must lie in [{lo:e}, {hi:e}] (relative change of k between iterations), got {tol}"
        ),
    ))
}

/// Check a k list: non-empty, finite, positive, strictly increasing and
/// resolved by the lattice (`k_max` from [`resolved_k`]).
pub fn check_reduced_frequencies(ks: &[f64], k_max: f64) -> Result<()> {
    let key = "pk.reduced_frequencies";
    if ks.is_empty() {
        return Err(Error::input(
            key,
            "the list of reduced frequencies is empty",
        ));
    }
    if let Some((i, k)) = ks
        .iter()
        .enumerate()
        .find(|(_, k)| !(k.is_finite() && **k > 0.0))
    {
        return Err(Error::input(
            format!("{key}[{i}]"),
            format!(
                "must be positive and finite (Nastran MKAERO1: K > 0), got {k}; the steady k = 0 is always included"
            ),
        ));
    }
    if let Some(i) = ks.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::input(
            format!("{key}[{}]", i + 1),
            format!(
                "the list must be strictly increasing, got {} after {}",
                ks[i + 1],
                ks[i]
            ),
        ));
    }
    if let Some(&k) = ks.last().filter(|k| **k > k_max) {
        return Err(Error::input(
            key,
            format!(
                "k = {k} is not resolved by the lattice (ωΔt = 2kΔx/c_ref ≥ 0.9π): at most {k_max:.4}; refine lattice.panel_length"
            ),
        ));
    }
    Ok(())
}

impl GafTable {
    /// Q at the steady node (when the lattice has one, `wake_relaxation` <
    /// 1) and at every listed k, in parallel over k (rayon).
    pub fn new(aero: &LatticeTransfer, reference_chord: f64, ks: &[f64]) -> Result<GafTable> {
        check_reduced_frequencies(ks, resolved_k(aero, reference_chord))?;
        let steady = gaf_matrix(aero, reference_chord, 0.0);
        let listed: Vec<Mat<c64>> = ks
            .par_iter()
            .map(|&k| {
                gaf_matrix(aero, reference_chord, k).ok_or_else(|| Error::Numerical {
                    what: format!("non-finite lattice GAF at k = {k}"),
                })
            })
            .collect::<Result<_>>()?;
        let mut nodes: Vec<(f64, Mat<c64>)> = Vec::with_capacity(ks.len() + 1);
        if let Some(q) = &steady {
            nodes.push((0.0, q.clone()));
        }
        nodes.extend(ks.iter().copied().zip(listed));
        let part = |q: &Mat<c64>, f: fn(&c64) -> f64| {
            Mat::<f64>::from_fn(q.nrows(), q.ncols(), |i, j| f(&q[(i, j)]))
        };
        Ok(GafTable {
            ks: nodes.iter().map(|n| n.0).collect(),
            re: nodes.iter().map(|n| part(&n.1, |c| c.re)).collect(),
            im: nodes.iter().map(|n| part(&n.1, |c| c.im)).collect(),
            steady: steady.map(|q| part(&q, |c| c.re)),
        })
    }

    /// The interpolation range [k_lo, k_hi] (k_lo = 0 with the steady node).
    pub fn range(&self) -> (f64, f64) {
        (self.ks[0], self.ks[self.ks.len() - 1])
    }

    /// Q^R(k) and Q^I(k)/k by linear interpolation between the nodes
    /// around k (inside [`GafTable::range`]); Q^I/k at k = 0 is the slope
    /// of the first segment (Q^I(0) = 0).
    fn at(&self, k: f64) -> (Mat<f64>, Mat<f64>) {
        let n = self.ks.len();
        if n == 1 {
            let inv = 1.0 / self.ks[0];
            return (self.re[0].clone(), &self.im[0] * faer::Scale(inv));
        }
        let j = match self.ks.iter().position(|&x| x > k) {
            Some(0) => 0,
            Some(j) => j - 1,
            None => n - 2,
        };
        let (k0, k1) = (self.ks[j], self.ks[j + 1]);
        let t = (k - k0) / (k1 - k0);
        let lerp = |a: &Mat<f64>, b: &Mat<f64>| {
            Mat::<f64>::from_fn(a.nrows(), a.ncols(), |r, s| {
                a[(r, s)] + t * (b[(r, s)] - a[(r, s)])
            })
        };
        let re = lerp(&self.re[j], &self.re[j + 1]);
        let im_over_k = if k > 0.0 {
            let im = lerp(&self.im[j], &self.im[j + 1]);
            &im * faer::Scale(1.0 / k)
        } else {
            Mat::<f64>::from_fn(re.nrows(), re.ncols(), |r, s| {
                (self.im[1][(r, s)] - self.im[0][(r, s)]) / (k1 - k0)
            })
        };
        (re, im_over_k)
    }
}

/// One root of the flutter matrix: p [1/s] and its modal part ν̂ (unit norm).
#[derive(Debug, Clone)]
struct Root {
    p: c64,
    shape: Vec<c64>,
}

/// One branch at one speed: its root, shape and converged k.
#[derive(Debug, Clone)]
struct BranchState {
    p: c64,
    shape: Vec<c64>,
    k: f64,
}

/// Why a branch solve failed (the step is halved on a soft failure).
enum Failure {
    /// A hard error (bad input, numerical failure): reported as is.
    Hard(Error),
    /// The k iteration did not converge.
    NoConvergence(usize),
}

/// The p-k problem at one speed (and air fraction).
struct Flight<'a> {
    table: &'a GafTable,
    structure: &'a Structure,
    speed: f64,
    /// ρ [kg/m³] (times the air fraction).
    density: f64,
    chord: f64,
    tolerance: f64,
}

impl Flight<'_> {
    /// The roots (Im p ≥ 0) of the flutter matrix with Q at `k` (module doc):
    /// the state matrix `[[−B_eff, −K_eff], [I, 0]]` on `(p ν̂, ν̂)`.
    fn roots(&self, k: f64) -> Result<Vec<Root>> {
        let R = self.structure.omega.len();
        let (qr, qi_k) = self.table.at(k);
        let (u, rho) = (self.speed, self.density);
        let q = 0.5 * rho * u * u;
        let c4 = 0.25 * rho * u * self.chord;
        let xi = self.structure.damping_ratio;
        let w = &self.structure.omega;
        let A = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| match (i < R, j < R) {
            (true, true) => {
                let b = if i == j { 2.0 * xi * w[i] } else { 0.0 };
                -(b - c4 * qi_k[(i, j)])
            }
            (true, false) => {
                let s = j - R;
                let kk = if i == s { w[i] * w[i] } else { 0.0 };
                -(kk - q * qr[(i, s)])
            }
            (false, true) => f64::from(u8::from(i - R == j)),
            (false, false) => 0.0,
        });
        let evd = Eigen::new_from_real(A.as_ref()).map_err(|e| Error::Numerical {
            what: format!("eigenvalues of the p-k flutter matrix at {u} m/s: {e:?}"),
        })?;
        let (S, U) = (evd.S(), evd.U());
        let mut out = Vec::with_capacity(R + 1);
        for j in 0..2 * R {
            let p = S[j];
            if !(p.re.is_finite() && p.im.is_finite()) {
                return Err(Error::Numerical {
                    what: format!("non-finite p-k root at {u} m/s, k = {k}"),
                });
            }
            if p.im < 0.0 {
                continue;
            }
            let shape: Vec<c64> = (0..R).map(|i| U[(R + i, j)]).collect();
            let n = shape.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
            let shape = if n > 0.0 {
                shape.iter().map(|x| x / n).collect()
            } else {
                shape
            };
            out.push(Root { p, shape });
        }
        Ok(out)
    }

    /// The root of branch `b` among `roots`: MAC against the previous
    /// shapes of all branches, assigned one-to-one highest first.
    fn pick(roots: &[Root], previous: &[Vec<c64>], b: usize) -> Option<usize> {
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (o, v) in previous.iter().enumerate() {
            for (r, root) in roots.iter().enumerate() {
                pairs.push((mac(v, &root.shape), o, r));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut taken_b = vec![false; previous.len()];
        let mut taken_r = vec![false; roots.len()];
        for (_, o, r) in pairs {
            if !taken_b[o] && !taken_r[r] {
                if o == b {
                    return Some(r);
                }
                taken_b[o] = true;
                taken_r[r] = true;
            }
        }
        None
    }

    /// Branch `b` converged in k from `k0`, tracked from the shapes
    /// `previous` (all branches); counts the flutter-matrix solves in
    /// `evals`.
    fn branch(
        &self,
        b: usize,
        k0: f64,
        previous: &[Vec<c64>],
        evals: &mut usize,
    ) -> std::result::Result<BranchState, Failure> {
        let (lo, hi) = self.table.range();
        let k_ref = self
            .table
            .ks
            .iter()
            .copied()
            .find(|&k| k > 0.0)
            .unwrap_or(hi);
        let scale = self.chord / (2.0 * self.speed);
        let outside = |k: f64| {
            Failure::Hard(Error::input(
                "pk.reduced_frequencies",
                format!(
                    "branch {} at {} m/s converges to k = {k:.5}, outside the interpolated range [{lo}, {hi}] (no extrapolation): extend the list",
                    b + 1,
                    self.speed
                ),
            ))
        };
        let solve = |k: f64, evals: &mut usize| -> std::result::Result<(Root, f64), Failure> {
            *evals += 1;
            let roots = self.roots(k).map_err(Failure::Hard)?;
            let r = Self::pick(&roots, previous, b).ok_or(Failure::NoConvergence(0))?;
            let root = roots[r].clone();
            let g = root.p.im * scale;
            Ok((root, g - k))
        };
        let mut k = k0.clamp(lo, hi);
        let (mut root, mut f) = solve(k, evals)?;
        let mut prev: Option<(f64, f64)> = None;
        for it in 1..=MAX_ITERATIONS {
            let target = k + f;
            if f.abs() <= self.tolerance * target.abs().max(k_ref) {
                if target > hi * (1.0 + 1e-12) || target < lo - 1e-12 * k_ref {
                    return Err(outside(target));
                }
                return Ok(BranchState {
                    p: root.p,
                    shape: root.shape,
                    k,
                });
            }
            // Secant on f(k) = Im p(k) c̄/(2U) − k; the fixed point where the
            // secant is not usable.
            let mut next = match prev {
                Some((k1, f1)) if (f - f1).abs() > 0.0 => k - f * (k - k1) / (f - f1),
                _ => target,
            };
            if !next.is_finite() {
                next = target;
            }
            if next > hi || next < lo {
                // The result lies outside the list only if the iteration
                // still points out from the end of the range.
                let edge = if next > hi { hi } else { lo };
                if k == edge {
                    return Err(outside(target));
                }
                next = edge;
            }
            prev = Some((k, f));
            k = next;
            (root, f) = solve(k, evals)?;
            if it == MAX_ITERATIONS {
                break;
            }
        }
        Err(Failure::NoConvergence(MAX_ITERATIONS))
    }
}

/// All branches at one speed/air fraction from the previous states (in
/// parallel over branches, rayon; the result does not depend on the
/// thread count), or `None` if the step must be shortened; `Err` for a
/// hard failure.
fn step_all(
    flight: &Flight<'_>,
    old: &[BranchState],
    k_scale: f64,
    evals: &mut usize,
) -> Result<Option<Vec<BranchState>>> {
    let previous: Vec<Vec<c64>> = old.iter().map(|s| s.shape.clone()).collect();
    let results: Vec<(std::result::Result<BranchState, Failure>, usize)> = (0..old.len())
        .into_par_iter()
        .map(|b| {
            let mut n = 0;
            let r = flight.branch(b, old[b].k * k_scale, &previous, &mut n);
            (r, n)
        })
        .collect();
    let mut new = Vec::with_capacity(old.len());
    for (r, n) in results {
        *evals += n;
        match r {
            Ok(s) => new.push(s),
            Err(Failure::Hard(e)) => return Err(e),
            Err(Failure::NoConvergence(_)) => return Ok(None),
        }
    }
    for (b, s) in new.iter().enumerate() {
        if mac(&old[b].shape, &s.shape) < MIN_MAC {
            return Ok(None);
        }
        let scale = s.p.norm() + 1.0;
        for o in &new[..b] {
            if (o.p - s.p).norm() <= 1e-9 * scale && mac(&o.shape, &s.shape) > 0.999 {
                return Ok(None);
            }
        }
    }
    Ok(Some(new))
}

/// The p-k sweep engine: the GAF table and the structural model.
pub struct PkSolver<'a> {
    /// Q at the listed k.
    pub table: &'a GafTable,
    /// The structural modal model.
    pub structure: &'a Structure,
    /// ρ [kg/m³].
    pub density: f64,
    /// c̄ [m].
    pub chord: f64,
    /// Relative k tolerance.
    pub tolerance: f64,
    /// Step halvings allowed between two speeds.
    pub max_bisections: usize,
}

impl PkSolver<'_> {
    fn flight(&self, speed: f64, air: f64) -> Flight<'_> {
        Flight {
            table: self.table,
            structure: self.structure,
            speed,
            density: self.density * air,
            chord: self.chord,
            tolerance: self.tolerance,
        }
    }

    /// The branches at (`u1`, `a1`) from those at (`u0`, `a0`), halving the
    /// step where it is not accepted.
    fn advance(
        &self,
        (u0, a0): (f64, f64),
        old: &[BranchState],
        (u1, a1): (f64, f64),
        depth: usize,
        evals: &mut usize,
    ) -> Result<Vec<BranchState>> {
        let flight = self.flight(u1, a1);
        if let Some(new) = step_all(&flight, old, u0 / u1, evals)? {
            return Ok(new);
        }
        if depth >= self.max_bisections {
            return Err(self.diagnose(&flight, old, u0 / u1));
        }
        let mid = (0.5 * (u0 + u1), 0.5 * (a0 + a1));
        let m = self.advance((u0, a0), old, mid, depth + 1, evals)?;
        self.advance(mid, &m, (u1, a1), depth + 1, evals)
    }

    /// The error of a step that stayed unacceptable at the deepest level,
    /// naming the speed and the first failing branch.
    fn diagnose(&self, flight: &Flight<'_>, old: &[BranchState], k_scale: f64) -> Error {
        let previous: Vec<Vec<c64>> = old.iter().map(|s| s.shape.clone()).collect();
        for (b, st) in old.iter().enumerate() {
            let mut n = 0;
            match flight.branch(b, st.k * k_scale, &previous, &mut n) {
                Err(Failure::Hard(e)) => return e,
                Err(Failure::NoConvergence(it)) => {
                    return Error::NoConvergence {
                        what: format!(
                            "the p-k iteration in k of branch {} at {} m/s",
                            b + 1,
                            flight.speed
                        ),
                        iterations: it,
                    };
                }
                Ok(s) if mac(&st.shape, &s.shape) < MIN_MAC => {
                    return Error::NoConvergence {
                        what: format!(
                            "p-k tracking of branch {} at {} m/s (MAC {:.3} with its shape at the previous speed, below {MIN_MAC})",
                            b + 1,
                            flight.speed,
                            mac(&st.shape, &s.shape)
                        ),
                        iterations: self.max_bisections,
                    };
                }
                Ok(_) => {}
            }
        }
        Error::NoConvergence {
            what: format!(
                "p-k tracking at {} m/s (two branches on one root)",
                flight.speed
            ),
            iterations: self.max_bisections,
        }
    }

    /// The branches at the first speed `u0`: from the structural modes with
    /// no air, the density raised in [`AIR_STEPS`] steps.
    fn start(&self, u0: f64, evals: &mut usize) -> Result<Vec<BranchState>> {
        let R = self.structure.omega.len();
        let scale = self.chord / (2.0 * u0);
        let mut state: Vec<BranchState> = (0..R)
            .map(|b| BranchState {
                p: c64::new(0.0, self.structure.omega[b]),
                shape: (0..R)
                    .map(|i| c64::new(f64::from(u8::from(i == b)), 0.0))
                    .collect(),
                k: self.structure.omega[b] * scale,
            })
            .collect();
        for j in 1..=AIR_STEPS {
            let (a0, a1) = (
                (j - 1) as f64 / AIR_STEPS as f64,
                j as f64 / AIR_STEPS as f64,
            );
            state = self.advance((u0, a0), &state, (u0, a1), 0, evals)?;
        }
        Ok(state)
    }
}

/// The p-k sweep over `speeds` [m/s]: branches, flutter crossings (exact at
/// g = 0 up to the interpolation in k), divergence and the critical point,
/// in the eigen-sweep's result with the p-k fields (`g`, `reduced_frequency`
/// per branch, the k list).
///
/// Errors: [`Error::Input`] for bad speeds, density or k list, or a branch
/// whose k leaves the list (`pk.reduced_frequencies`);
/// [`Error::NoConvergence`] naming the speed and branch where the k
/// iteration or the tracking fails.
pub fn sweep_pk(
    aero: &LatticeTransfer,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    params: &PkParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    super::check_sweep("flow.speeds", structure, aero.panel_length, density, speeds)?;
    check_speeds(speeds)?;
    check_tolerance(params.tolerance)?;
    let chord = params.reference_chord;
    if !(chord.is_finite() && chord > 0.0) {
        return Err(Error::input(
            "reference.chord",
            format!("must be positive and finite, got {chord}"),
        ));
    }
    let table = GafTable::new(aero, chord, &params.reduced_frequencies)?;
    let track = TrackParams::default();
    let solver = PkSolver {
        table: &table,
        structure,
        density,
        chord,
        tolerance: params.tolerance,
        max_bisections: track.max_bisections,
    };
    let mut evals = 0usize;
    let mut states = vec![solver.start(speeds[0], &mut evals)?];
    progress(1);
    for j in 1..speeds.len() {
        let next = solver.advance(
            (speeds[j - 1], 1.0),
            &states[j - 1],
            (speeds[j], 1.0),
            0,
            &mut evals,
        )?;
        states.push(next);
        progress(1);
    }
    let history: Vec<Vec<c64>> = states
        .iter()
        .map(|s| s.iter().map(|b| b.p).collect())
        .collect();
    // Flutter: the branch root at an intermediate speed from the state of
    // the grid speed below it.
    let refine = TrackParams {
        speed_tolerance: SPEED_TOLERANCE,
        ..track.clone()
    };
    let mut root_at = |b: usize, u: f64, _guess: c64| -> Result<c64> {
        let j = speeds.partition_point(|&s| s <= u).clamp(1, speeds.len()) - 1;
        // Branch b alone from the grid state (its MAC pick against every
        // branch's shape there); all branches, with step halving, where
        // that single solve is not accepted.
        let old = &states[j];
        let previous: Vec<Vec<c64>> = old.iter().map(|s| s.shape.clone()).collect();
        let flight = solver.flight(u, 1.0);
        if let Ok(s) = flight.branch(b, old[b].k * speeds[j] / u, &previous, &mut evals)
            && mac(&old[b].shape, &s.shape) >= MIN_MAC
        {
            return Ok(s.p);
        }
        let s = solver.advance((speeds[j], 1.0), old, (u, 1.0), 0, &mut evals)?;
        Ok(s[b].p)
    };
    let mut flutter = flutter_points(speeds, &history, &refine, &mut root_at)?;
    for f in &mut flutter {
        // |Re p / (∂ Re p/∂U)| at the refined speed.
        let h = 1e-3;
        let at = |u: f64, root_at: &mut dyn FnMut(usize, f64, c64) -> Result<c64>| {
            root_at(f.branch, u, c64::new(0.0, 0.0))
        };
        let (r, rp, rm) = (
            at(f.speed, &mut root_at)?,
            at(f.speed + h, &mut root_at)?,
            at(f.speed - h, &mut root_at)?,
        );
        let slope = (rp.re - rm.re) / (2.0 * h);
        f.error_estimate = if slope != 0.0 {
            (r.re / slope).abs()
        } else {
            0.0
        };
        f.frequency_hz = r.im / (2.0 * std::f64::consts::PI);
    }
    let steady = table.steady.clone().ok_or_else(|| Error::Numerical {
        what: "the steady lattice GAF (k = 0) is singular: no divergence test (lattice.wake_relaxation = 1?)".into(),
    })?;
    let divergent = |u: f64| -> Result<bool> {
        let R = structure.omega.len();
        let q = 0.5 * density * u * u;
        let Ks = Mat::<f64>::from_fn(R, R, |i, j| {
            let k = if i == j {
                structure.omega[i].powi(2)
            } else {
                0.0
            };
            k - q * steady[(i, j)]
        });
        let d = Ks.determinant();
        if !d.is_finite() {
            return Err(Error::Numerical {
                what: format!("non-finite static aeroelastic stiffness at {u} m/s"),
            });
        }
        Ok(d < 0.0)
    };
    let mut first = None;
    for (j, &u) in speeds.iter().enumerate() {
        if divergent(u)? {
            first = Some(j);
            break;
        }
    }
    let divergence = divergence_point(speeds, first, &track, &mut |u| divergent(u))?;
    let mut r = finish(
        speeds,
        &history,
        flutter,
        divergence,
        &[],
        evals,
        Solver::Fast,
    )?;
    for (b, br) in r.branches.iter_mut().enumerate() {
        br.g = Some(
            states
                .iter()
                .map(|s| {
                    let p = s[b].p;
                    (p.im > 0.0).then(|| 2.0 * p.re / p.im)
                })
                .collect(),
        );
        br.reduced_frequency = Some(states.iter().map(|s| s[b].k).collect());
    }
    r.method = Method::Pk;
    r.aero_order = aero.order();
    r.pk = Some(PkReport {
        reduced_frequencies: params.reduced_frequencies.clone(),
        reference_chord: chord,
        tolerance: params.tolerance,
        interpolation: "linear".into(),
    });
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bad k lists are input errors naming `pk.reduced_frequencies`.
    #[test]
    fn bad_k_lists_are_rejected() {
        for (ks, what) in [
            (vec![], "empty"),
            (vec![0.1, 0.1], "increasing"),
            (vec![0.2, 0.1], "increasing"),
            (vec![0.0, 0.1], "positive"),
            (vec![-0.1], "positive"),
            (vec![f64::NAN], "positive"),
            (vec![0.1, 50.0], "resolved"),
        ] {
            let e = check_reduced_frequencies(&ks, 10.0).unwrap_err();
            assert!(e.is_input(), "{e}");
            let s = e.to_string();
            assert!(
                s.contains("pk.reduced_frequencies") && s.contains(what),
                "{ks:?}: {s}"
            );
        }
        assert!(check_reduced_frequencies(&[0.01, 0.5, 2.0], 10.0).is_ok());
    }

    /// Linear interpolation reproduces the nodes and is linear between
    /// them; Q^I/k at k = 0 is the first segment's slope.
    #[test]
    fn table_interpolates_linearly() {
        let m = |v: f64| Mat::<f64>::from_fn(1, 1, |_, _| v);
        let t = GafTable {
            ks: vec![0.0, 0.5, 1.0],
            re: vec![m(1.0), m(2.0), m(4.0)],
            im: vec![m(0.0), m(1.0), m(1.5)],
            steady: Some(m(1.0)),
        };
        let (re, imk) = t.at(0.75);
        assert!((re[(0, 0)] - 3.0).abs() < 1e-15);
        assert!((imk[(0, 0)] - 1.25 / 0.75).abs() < 1e-15);
        let (re, imk) = t.at(0.0);
        assert!((re[(0, 0)] - 1.0).abs() < 1e-15 && (imk[(0, 0)] - 2.0).abs() < 1e-15);
        let (_, imk) = t.at(0.25);
        assert!(
            (imk[(0, 0)] - 2.0).abs() < 1e-15,
            "linear through 0 on the first segment"
        );
    }

    /// One mode with a GAF of stiffness and damping form, Q = a + i b k
    /// (k-linear, so interpolation is exact): p-k gives the exact roots of
    /// p² + (2ξΩ − ρUc̄b/4) p + (Ω² − qa) = 0, g = 2 Re p / Im p.
    #[test]
    fn one_mode_matches_the_quadratic() {
        let (a, bq, chord, rho) = (-0.002, -0.004, 0.3, 1.2);
        let ks = [0.0, 0.5, 1.0, 2.0];
        let t = GafTable {
            ks: ks.to_vec(),
            re: ks.iter().map(|_| Mat::from_fn(1, 1, |_, _| a)).collect(),
            im: ks
                .iter()
                .map(|&k| Mat::from_fn(1, 1, |_, _| bq * k))
                .collect(),
            steady: None,
        };
        let st = Structure {
            omega: vec![40.0],
            damping_ratio: 0.01,
        };
        let u = 20.0;
        let f = Flight {
            table: &t,
            structure: &st,
            speed: u,
            density: rho,
            chord,
            tolerance: 1e-12,
        };
        let one = vec![vec![c64::new(1.0, 0.0)]];
        let mut n = 0;
        let s = f
            .branch(0, 40.0 * chord / (2.0 * u), &one, &mut n)
            .unwrap_or_else(|_| panic!("p-k on one mode"));
        let c1 = 2.0 * 0.01 * 40.0 - rho * u * chord * bq / 4.0;
        let c0 = 1600.0 - 0.5 * rho * u * u * a;
        let exact = c64::new(-0.5 * c1, (c0 - 0.25 * c1 * c1).sqrt());
        assert!(
            (s.p - exact).norm() < 1e-10 * exact.norm(),
            "{} vs {exact}",
            s.p
        );
        assert!((s.k - exact.im * chord / (2.0 * u)).abs() < 1e-10);
    }
}
