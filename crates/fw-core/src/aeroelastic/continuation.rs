//! The fast sweep, `Solver::Fast`: every branch continued speed by speed
//! by Newton's method on the condensed system ([`super::condensed`]: the
//! full-order lattice through its transfer function, the wake eliminated,
//! so every root is a root of the full-order map to the Newton tolerance)
//! instead of all roots at every speed ([`super::dense`]).
//!
//! Same branches, flutter/divergence refinement and output as the dense
//! sweep. A continuation step predicts each branch root by the secant,
//! converges it by Newton (started from the quadratic through the last
//! three points where the branch is complex, lightly damped and smooth,
//! [`Trend::starts`]) and is accepted only if
//!
//! 1. Newton converged for every branch,
//! 2. `|λ₁ − prediction| ≤ max_jump · (|λ₀| + 1)` ([`TrackParams::max_jump`]),
//! 3. the mode is continuous: MAC of the structural null vectors
//!    `≥ MIN_MAC`,
//! 4. no other branch's new root is within [`TrackParams::ambiguity`] times
//!    that distance of the prediction (two branches never share a root).
//!
//! Otherwise the step is halved (up to [`TrackParams::max_bisections`]);
//! at the deepest level the roots nearest the predictions are assigned
//! nearest-first, the dense sweep's rule ([`FastOrder::assign_near`]: local
//! contour searches, [`assign_local`], the dense solve where they cannot
//! decide, or at once for a heavily damped branch whose Newton failed,
//! which lies among the lattice's real lag roots that a contour can miss).
//!
//! Divergent at a speed: `det T(1) < 0`, an odd number of real roots beyond
//! z = 1 of the whole coupled system, tracked or not (a real root has
//! crossed z = 1; an unstable pair turning real adds two), or a root at
//! z = 1 to rounding ([`Condensed::divergent`]); a branch at z = 1 at the
//! first speed is then one of the critical point's branches. Roots that no
//! branch follows are counted by the argument principle
//! ([`Condensed::roots_outside_unit_circle`]) at the first speed and at the
//! last speed up to which every branch is stable; an untracked instability
//! found there is bisected and is the critical point where it is lower
//! (`crossings::untracked_instability`). Every flutter
//! point carries the estimate `|Re λ / (∂ Re λ/∂U)|` of its distance from
//! the crossing; where that
//! exceeds [`TrackParams::speed_tolerance`] the point is corrected along
//! the branch until it does not.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use rayon::prelude::*;

use faer::c64;

use crate::error::{Error, Result};

use crate::aero::{DenseLattice, LatticeTransfer};
use crate::report::SweepResult;

use super::Solver;
use super::condensed::{self, BranchRoot, Condensed, WorkPool, mac};
use super::crossings::{
    check_speeds, divergence_point, finish, flutter_points, least_unstable_frequency,
    lowest_critical, outside_count, static_branches, untracked_instability,
};
use super::dense::{FullOrder, RootSource, roots_of};
use super::discretize::Scheme;
use super::structure::{StructuralBlocks, Structure};
use super::tracking::{Roots, TrackParams, assign};

/// Newton from a set of guesses at a continuation parameter (speed or air
/// fraction; `None` where it failed).
type SolveAt<'a> = dyn Fn(f64, &[c64]) -> Result<Vec<Option<BranchRoot>>> + Sync + 'a;
/// The nearest-first assignment at a continuation parameter (see
/// [`FastOrder::assign_near`]).
type Assign<'a> = dyn Fn(f64, &[c64], &[f64], bool) -> Result<(Roots, Vec<usize>)> + Sync + 'a;
/// A search for another root near a found one (see [`FastOrder::neighbour`]).
type Partner<'a> = dyn Fn(f64, c64, c64, f64) -> Result<Option<c64>> + Sync + 'a;
/// Where Newton from a guess leads at a continuation point, to a given
/// accuracy [1/s] (see [`Condensed::root_within`]).
type Home<'a> = dyn Fn(f64, c64, f64) -> Result<Option<c64>> + Sync + 'a;

/// Distance [relative to |λ| + 1 s⁻¹] within which a heavily damped root's
/// back-step must land on its old root (test 5 of [`accept`]).
const HOME_TOLERANCE: f64 = 1e-6;
/// The back-step's Newton stops once its distance left is estimated at
/// most this fraction of the home tolerance: its conclusion is then that
/// of a run to full accuracy, unless the root lies within that fraction of
/// the tolerance's boundary.
const HOME_ACCURACY: f64 = 1e-3;

/// Smallest MAC between a branch's null vectors at two consecutive
/// continuation points for the step to count as continuous.
pub const MIN_MAC: f64 = 0.8;

/// Corrections allowed along the branch for a flutter point whose distance
/// estimate exceeds the speed tolerance.
const CORRECTION_STEPS: usize = 8;

/// Branch roots by Newton on the full-order lattice through its transfer
/// function (the fast path's per-speed work), the dense full-order solve
/// of the same model as its fallback.
pub struct FastOrder<'a> {
    /// The lattice transfer function (wake eliminated).
    pub aero: &'a LatticeTransfer,
    /// The same lattice densely (deepest bisection level), built on first
    /// use.
    pub dense: &'a DenseLattice,
    /// The structural model.
    pub structure: &'a Structure,
    /// Air density ρ [kg/m³].
    pub density: f64,
    /// Structural time discretisation.
    pub scheme: Scheme,
    /// Newton scratch spaces shared by the condensed systems of every speed.
    pool: WorkPool,
}

impl<'a> FastOrder<'a> {
    /// The fast path's solver for a lattice (`aero`, `dense` its dense
    /// form), a structure, air density ρ [kg/m³] and a structural time
    /// discretisation.
    pub fn new(
        aero: &'a LatticeTransfer,
        dense: &'a DenseLattice,
        structure: &'a Structure,
        density: f64,
        scheme: Scheme,
    ) -> Self {
        FastOrder {
            aero,
            dense,
            structure,
            density,
            scheme,
            pool: WorkPool::default(),
        }
    }
}

impl FastOrder<'_> {
    /// The dense full-order model (its one-step map built now if not yet).
    pub fn full(&self) -> Result<FullOrder<'_>> {
        Ok(FullOrder {
            lattice: self.dense.get()?,
            structure: self.structure,
            density: self.density,
            scheme: self.scheme,
        })
    }

    /// The condensed system at `speed` [m/s] with the density scaled by
    /// `air` ∈ [0, 1].
    pub fn condensed(&self, speed: f64, air: f64) -> Result<Condensed<'_>> {
        let c = condensed::coupling(
            self.aero,
            self.structure,
            speed,
            air * self.density,
            self.scheme,
        )?;
        Ok(Condensed::with_pool(self.aero, c, &self.pool))
    }

    /// The roots nearest each guess [1/s] at `speed` [m/s] with the air
    /// density scaled by `air` ∈ [0, 1], by Newton; `None` where it failed.
    pub fn newton_roots(
        &self,
        speed: f64,
        air: f64,
        guesses: &[c64],
    ) -> Result<Vec<Option<BranchRoot>>> {
        self.condensed(speed, air)?.newton_all(guesses)
    }

    /// Whether an odd number of real roots lies beyond z = 1 at `speed`.
    pub fn divergent(&self, speed: f64) -> Result<bool> {
        self.condensed(speed, 1.0)?.divergent()
    }

    /// With no air the coupled map is block triangular: its roots are the
    /// lattice's and the structure's, and the branches start from the
    /// latter (Φ of the structural step, 2R × 2R).
    pub fn no_air(&self, speed: f64) -> Result<Roots> {
        let dt = self.aero.panel_length / speed;
        let blocks = StructuralBlocks::new(self.structure, dt, 0.0, self.scheme);
        roots_of(&blocks.phi, speed, dt, "the structural step")
    }

    /// Another root than `found` (and its conjugate) by deflated Newton
    /// from `guess`, if one converges without leaving the disc of `radius`
    /// [1/s] around the guess.
    pub fn neighbour(
        &self,
        speed: f64,
        air: f64,
        guess: c64,
        found: c64,
        radius: f64,
    ) -> Result<Option<c64>> {
        self.condensed(speed, air)?.neighbour(guess, found, radius)
    }

    /// The roots at `speed` with the density scaled by `air`, assigned
    /// nearest-first to the predictions `pred` (the dense sweep's rule):
    /// the roots the choice was made from and the pick per prediction.
    /// `within[b]` bounds the distance of some root from `pred[b]`. Local
    /// contour searches ([`Condensed::contour_roots`], [`assign_local`]);
    /// the dense full-order solve where they cannot settle the choice, or
    /// where a contour passes so near a lattice pole that its integral is
    /// not finite, or at once unless `local` (a contour misses roots
    /// coupled to the structure only weakly, [`Condensed::contour_roots`]).
    pub fn assign_near(
        &self,
        speed: f64,
        air: f64,
        pred: &[c64],
        within: &[f64],
        local: bool,
    ) -> Result<(Roots, Vec<usize>)> {
        if local {
            let t = self.condensed(speed, air)?;
            let disc = |c: c64, r: f64| t.contour_roots(c, r);
            match assign_local(speed, self.aero.panel_length / speed, pred, within, &disc) {
                Ok(Some(done)) => return Ok(done),
                Ok(None) | Err(Error::Numerical { .. }) => {}
                Err(other) => return Err(other),
            }
        }
        assign_dense(&self.full()?, speed, air, pred)
    }
}

/// The condensed systems ([`FastOrder::condensed`]) of the last
/// [`Recent::KEEP`] continuation points, each built once: a step solves at
/// its new point, checks back at its old one and looks for partners and
/// divergence at the new one (the structural blocks cost a 2R × 2R
/// factorisation and a matrix exponential each).
struct Recent<'s, 'a> {
    solver: &'s FastOrder<'a>,
    kept: Mutex<Vec<Kept<'s>>>,
}

/// A kept condensed system and its key (the bits of speed and air fraction).
type Kept<'s> = ((u64, u64), Arc<Condensed<'s>>);

impl<'s, 'a> Recent<'s, 'a> {
    /// Continuation points kept.
    const KEEP: usize = 4;

    fn new(solver: &'s FastOrder<'a>) -> Self {
        Recent {
            solver,
            kept: Mutex::new(Vec::with_capacity(Self::KEEP)),
        }
    }

    /// The kept systems (a panic elsewhere cannot leave them inconsistent:
    /// each entry is pushed whole).
    fn kept(&self) -> MutexGuard<'_, Vec<Kept<'s>>> {
        self.kept.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The condensed system at `speed` [m/s], density scaled by `air`.
    fn at(&self, speed: f64, air: f64) -> Result<Arc<Condensed<'s>>> {
        let key = (speed.to_bits(), air.to_bits());
        if let Some((_, c)) = self.kept().iter().find(|(k, _)| *k == key) {
            return Ok(Arc::clone(c));
        }
        let c = Arc::new(self.solver.condensed(speed, air)?);
        let mut kept = self.kept();
        if kept.len() == Self::KEEP {
            kept.remove(0);
        }
        kept.push((key, Arc::clone(&c)));
        Ok(c)
    }
}

/// The branch roots and their null vectors at one continuation point.
#[derive(Clone)]
struct State {
    lam: Vec<c64>,
    vec: Vec<Vec<c64>>,
}

/// Whether a root is heavily damped (|Im λ| < |Re λ|), where a complex
/// pair can meet on the real axis and split into two nearby real roots.
fn near_real(l: c64) -> bool {
    l.im.abs() < l.re.abs()
}

/// The accepted new state if the step passes the four tests of the module
/// doc. A heavily damped root, which moves among the lattice's real lag
/// roots, must in addition (5) lead back to its old root by Newton at the
/// old point (`back`; in a speed step, `along_speed`, a real root that
/// stayed real starts from the reversed prediction, since the lag roots
/// around it move with U), and the fourth test also looks for its nearest
/// other root by deflated Newton (`partner(b, found)`), so that a split on
/// the real axis is resolved as the dense sweep resolves it.
#[allow(clippy::too_many_arguments)]
fn accept(
    pred: &[c64],
    scale: &[f64],
    old: &State,
    sol: &[Option<BranchRoot>],
    p: &TrackParams,
    partner: &(dyn Fn(usize, c64, f64) -> Result<Option<c64>> + Sync),
    back: &(dyn Fn(c64, f64) -> Result<Option<c64>> + Sync),
    along_speed: bool,
) -> Result<Option<State>> {
    let mut lam = Vec::with_capacity(pred.len());
    let mut vec = Vec::with_capacity(pred.len());
    for (b, s) in sol.iter().enumerate() {
        let Some(r) = s.as_ref() else { return Ok(None) };
        if (r.lambda - pred[b]).norm() > p.max_jump * scale[b] {
            return Ok(None);
        }
        if mac(&old.vec[b], &r.right) < MIN_MAC {
            return Ok(None);
        }
        lam.push(r.lambda);
        vec.push(r.right.clone());
    }
    let mut damped = Vec::new();
    for b in 0..lam.len() {
        let d1 = (lam[b] - pred[b]).norm();
        for (o, l) in lam.iter().enumerate() {
            if o != b {
                let d2 = (l - pred[b]).norm();
                if d2 < p.ambiguity * d1 || (l - lam[b]).norm() <= 1e-9 * scale[b] {
                    return Ok(None);
                }
            }
        }
        if near_real(lam[b]) || near_real(old.lam[b]) {
            damped.push(b);
        }
    }
    // Tests (5) and the partner search of the heavily damped roots, in
    // parallel over the branches; the first failure in branch order
    // decides, as in a loop.
    let home_and_alone = |b: usize| -> Result<bool> {
        let d1 = (lam[b] - pred[b]).norm();
        // Back from the new root: from itself, or — for a real root that
        // stayed real in a speed step — by the same predictor reversed,
        // `λ₁ − (prediction − λ₀)`: the lattice's real lag roots all move
        // with U (λ = ln z / Δt, Δt = Δx/U), so a real branch among them
        // passes its neighbours' old positions within one step.
        let real = along_speed && lam[b].im == 0.0 && old.lam[b].im == 0.0;
        let guess = if real {
            lam[b] - (pred[b] - old.lam[b])
        } else {
            lam[b]
        };
        let tolerance = HOME_TOLERANCE * scale[b];
        let home = back(guess, HOME_ACCURACY * tolerance)?;
        if !home.is_some_and(|h| (h - old.lam[b]).norm() <= tolerance) {
            return Ok(false);
        }
        if let Some(l2) = partner(b, lam[b], 2.0 * p.ambiguity * d1 + 1e-9 * scale[b])?
            .filter(|l2| (l2 - lam[b]).norm() > 1e-8 * scale[b])
        {
            let d2 = (l2 - pred[b]).norm().min((l2.conj() - pred[b]).norm());
            if d2 < p.ambiguity * d1 {
                return Ok(false);
            }
        }
        Ok(true)
    };
    let checks: Vec<Result<bool>> = damped.par_iter().map(|&b| home_and_alone(b)).collect();
    for c in checks {
        if !c? {
            return Ok(None);
        }
    }
    Ok(Some(State { lam, vec }))
}

/// How the branch roots moved over the last continuation steps: the
/// secant slopes `(λ₀ − λ₋₁)/h₋₁` [1/s per unit of the parameter] and,
/// where a branch moved smoothly, the second divided differences
/// `(slope − slope₋₁)/(h₋₁ + h₋₂)` [1/s per unit²].
#[derive(Clone, Debug)]
struct Trend {
    /// Whether Newton may start from the quadratic prediction (along the
    /// speed; the density homotopy keeps the secant: at ρ = 1e3 kg/m³ a
    /// quadratic start there led a heavily damped branch to another root).
    quadratic: bool,
    /// Secant slope per branch (zero before the first step).
    slope: Vec<c64>,
    /// Second divided difference per branch, where the branch was complex
    /// and lightly damped at the three points it comes from.
    curve: Vec<Option<c64>>,
    /// The last step's length `h₋₁` (zero before the first step: the
    /// slopes are then no secants).
    span: f64,
    /// Whether the branch was complex and lightly damped at both ends of
    /// the last step.
    smooth: Vec<bool>,
}

impl Trend {
    /// No step taken yet: the prediction is the last root itself.
    fn at_rest(branches: usize, quadratic: bool) -> Self {
        Trend {
            quadratic,
            slope: vec![c64::new(0.0, 0.0); branches],
            curve: vec![None; branches],
            span: 0.0,
            smooth: vec![false; branches],
        }
    }

    /// The trend after the step `old → new` of length `h`.
    fn after(&self, old: &[c64], new: &[c64], h: f64) -> Self {
        let slope: Vec<c64> = new.iter().zip(old).map(|(a, b)| (a - b) / h).collect();
        let smooth: Vec<bool> = new
            .iter()
            .zip(old)
            .map(|(&a, &b)| smooth_root(a) && smooth_root(b))
            .collect();
        let curve = (0..slope.len())
            .map(|b| {
                (self.span > 0.0 && self.smooth[b] && smooth[b])
                    .then(|| (slope[b] - self.slope[b]) / (h + self.span))
            })
            .collect();
        Trend {
            quadratic: self.quadratic,
            slope,
            curve,
            span: h,
            smooth,
        }
    }

    /// The secant predictions `λ₀ + slope·h` at a step of length `h` from
    /// the roots `lam`.
    fn secant(&self, lam: &[c64], h: f64) -> Vec<c64> {
        lam.iter()
            .zip(&self.slope)
            .map(|(l, s)| l + s * h)
            .collect()
    }

    /// Newton's starting points for that step: the quadratic through the
    /// last three points, `λ₀ + slope·h + curve·h(h + h₋₁)` (Newton's
    /// divided-difference form), where its curvature term is at most
    /// [`QUADRATIC_TRUST`] of the secant's increment; the secant
    /// prediction `pred` elsewhere (near a meeting on the real axis the
    /// roots move as a square root of the parameter, and the quadratic
    /// overshoots) and everywhere unless [`Trend::quadratic`].
    fn starts(&self, pred: &[c64], h: f64) -> Vec<c64> {
        if !self.quadratic {
            return pred.to_vec();
        }
        pred.iter()
            .enumerate()
            .map(|(b, &l)| match self.curve[b] {
                Some(c) => {
                    let q = c * (h * (h + self.span));
                    if q.norm() <= QUADRATIC_TRUST * (self.slope[b] * h).norm() {
                        l + q
                    } else {
                        l
                    }
                }
                None => l,
            })
            .collect()
    }
}

/// Largest ratio of the quadratic term to the secant's increment at which
/// Newton starts from the quadratic prediction ([`Trend::starts`]).
const QUADRATIC_TRUST: f64 = 0.25;

/// Whether a root is complex and lightly damped (`|Im λ| ≥ |Re λ|`, not
/// [`near_real`]): a branch there moves smoothly with the parameter. A
/// heavily damped or real root moves among the lattice's real lag roots,
/// where a quadratic start reached other roots (θ_B = 89.99°).
fn smooth_root(l: c64) -> bool {
    l.im != 0.0 && !near_real(l)
}

/// One continuation step of every branch from `t0` to `t1` (speed, or air
/// fraction during the start-up homotopy); returns the new state and the
/// new trend. The acceptance tests measure from the secant prediction;
/// Newton starts from [`Trend::starts`].
#[allow(clippy::too_many_arguments)]
fn step(
    solve: &SolveAt<'_>,
    dense: &Assign<'_>,
    partner: &Partner<'_>,
    home: &Home<'_>,
    t0: f64,
    old: &State,
    trend: &Trend,
    t1: f64,
    p: &TrackParams,
    along_speed: bool,
    depth: usize,
    evals: &mut usize,
) -> Result<(State, Trend)> {
    let h = t1 - t0;
    let pred = trend.secant(&old.lam, h);
    let scale: Vec<f64> = old.lam.iter().map(|l| l.norm() + 1.0).collect();
    *evals += 1;
    let sol = solve(t1, &trend.starts(&pred, h))?;
    let near = |b: usize, found: c64, radius: f64| partner(t1, pred[b], found, radius);
    let back = |g: c64, accuracy: f64| home(t0, g, accuracy);
    let new = match accept(&pred, &scale, old, &sol, p, &near, &back, along_speed)? {
        Some(s) => s,
        None if depth < p.max_bisections => {
            let tm = 0.5 * (t0 + t1);
            let (sm, slm) = step(
                solve,
                dense,
                partner,
                home,
                t0,
                old,
                trend,
                tm,
                p,
                along_speed,
                depth + 1,
                evals,
            )?;
            return step(
                solve,
                dense,
                partner,
                home,
                tm,
                &sm,
                &slm,
                t1,
                p,
                along_speed,
                depth + 1,
                evals,
            );
        }
        None => {
            // Deepest level: the dense sweep's nearest-first assignment on
            // all roots, then Newton from them for the null vectors.
            let within: Vec<f64> = sol
                .iter()
                .zip(&pred)
                .zip(&scale)
                .map(|((r, l), s)| r.as_ref().map_or(p.max_jump * s, |r| (r.lambda - l).norm()))
                .collect();
            // A heavily damped branch whose Newton failed lies among the
            // lattice's real lag roots, which the local contours may miss
            // (weakly coupled): the dense solve assigns it.
            let local = !sol
                .iter()
                .zip(&pred)
                .any(|(r, l)| r.is_none() && near_real(*l));
            let (roots, pick) = dense(t1, &pred, &within, local)?;
            with_vectors(solve, t1, &roots, &pick, old)?
        }
    };
    let next = trend.after(&old.lam, &new.lam, h);
    Ok((new, next))
}

/// The state of the dense assignment `pick` of `roots`, with null vectors
/// by Newton from those roots (the old ones where Newton fails).
fn with_vectors(
    solve: &SolveAt<'_>,
    t1: f64,
    roots: &Roots,
    pick: &[usize],
    old: &State,
) -> Result<State> {
    let lam: Vec<c64> = pick.iter().map(|&k| roots.lambda[k]).collect();
    let again = solve(t1, &lam)?;
    let vec = again
        .iter()
        .zip(&old.vec)
        .map(|(r, v)| r.as_ref().map_or_else(|| v.clone(), |r| r.right.clone()))
        .collect();
    Ok(State { lam, vec })
}

/// The root of one branch at `speed` nearest `guess` by Newton, falling
/// back to the nearest root of [`FastOrder::assign_near`] if Newton fails.
fn root_near(
    solver: &FastOrder<'_>,
    speed: f64,
    guess: c64,
    evals: &mut usize,
) -> Result<BranchRoot> {
    *evals += 1;
    if let Some(r) = solver.newton_roots(speed, 1.0, &[guess])?.pop().flatten() {
        return Ok(r);
    }
    *evals += 1;
    let (roots, pick) = solver.assign_near(speed, 1.0, &[guess], &[guess.norm() + 1.0], true)?;
    let l = roots.lambda[pick[0]];
    solver
        .newton_roots(speed, 1.0, &[l])?
        .pop()
        .flatten()
        .ok_or_else(|| Error::NoConvergence {
            what: format!("Newton on a branch root at {speed} m/s, even from the dense root"),
            iterations: condensed::MAX_ITERATIONS,
        })
}

/// The number of roots of the whole coupled map outside the unit circle at
/// `speed` [m/s]: the argument principle on det T
/// ([`Condensed::roots_outside_unit_circle`], the branch roots `lam` as
/// its smoothing points), or the dense full-order solve where that count
/// cannot be settled.
fn outside_unit_circle(solver: &FastOrder<'_>, speed: f64, lam: &[c64]) -> Result<usize> {
    match solver
        .condensed(speed, 1.0)?
        .roots_outside_unit_circle(lam)?
    {
        Some(c) => Ok(c),
        None => Ok(outside_count(&solver.full()?.roots(speed)?)),
    }
}

/// All roots of `src` at `speed` (density scaled by `air`) assigned
/// nearest-first to `pred`: the dense sweep's rule itself.
pub(super) fn assign_dense(
    src: &dyn RootSource,
    speed: f64,
    air: f64,
    pred: &[c64],
) -> Result<(Roots, Vec<usize>)> {
    let roots = src.roots_with_air(speed, air)?;
    let pick = assign(pred, &roots)?;
    Ok((roots, pick))
}

/// The dense sweep's nearest-first assignment of the predictions `pred`
/// from local root searches: `disc(c, ρ)` gives every root with
/// `|λ − c| ≤ ρ` (`None` if too many to separate). Each prediction's disc
/// starts at `within[b]` (a distance at which some root is known) and
/// doubles while its branch finds no free root in it; the greedy choice on
/// the pairs inside the discs is then the one on all roots, since every
/// branch's pick is nearer than anything outside its disc. `None` if the
/// discs cannot be settled (the caller solves densely). `dt` [s] is the
/// lattice step at `speed` (carried by the roots).
pub(super) fn assign_local(
    speed: f64,
    dt: f64,
    pred: &[c64],
    within: &[f64],
    disc: &dyn Fn(c64, f64) -> Result<Option<Vec<c64>>>,
) -> Result<Option<(Roots, Vec<usize>)>> {
    let nb = pred.len();
    let scale: Vec<f64> = pred.iter().map(|p| p.norm() + 1.0).collect();
    let mut radius: Vec<f64> = within
        .iter()
        .zip(&scale)
        .map(|(w, s)| w * (1.0 + 1e-6) + 1e-9 * s)
        .collect();
    let mut found: Vec<c64> = Vec::new();
    let mut stale = vec![true; nb];
    for _ in 0..24 {
        for b in 0..nb {
            if !stale[b] {
                continue;
            }
            match disc(pred[b], radius[b])? {
                Some(roots) => {
                    for l in roots {
                        let tiny = 1e-9 * (l.norm() + 1.0);
                        if !found.iter().any(|f| (f - l).norm() <= tiny) {
                            found.push(l);
                        }
                    }
                    stale[b] = false;
                }
                None => {
                    // Too many roots to separate: a smaller disc, unless it
                    // would no longer reach the known root.
                    if radius[b] * 0.5 < within[b] {
                        return Ok(None);
                    }
                    radius[b] *= 0.5;
                }
            }
        }
        if stale.iter().any(|&s| s) {
            continue;
        }
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for b in 0..nb {
            for (k, l) in found.iter().enumerate() {
                let d = (l - pred[b]).norm();
                if d <= radius[b] {
                    pairs.push((d / scale[b], b, k));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut pick = vec![usize::MAX; nb];
        let mut used = vec![false; found.len()];
        for (_, b, k) in pairs {
            if pick[b] == usize::MAX && !used[k] {
                pick[b] = k;
                used[k] = true;
            }
        }
        if !pick.contains(&usize::MAX) {
            let real = found.iter().map(|l| l.im == 0.0).collect();
            return Ok(Some((
                Roots {
                    speed,
                    dt,
                    lambda: found,
                    real,
                },
                pick,
            )));
        }
        for b in 0..nb {
            if pick[b] == usize::MAX {
                radius[b] *= 2.0;
                stale[b] = true;
            }
        }
    }
    Ok(None)
}

/// The fast sweep over `speeds` [m/s]: branches from `structural` (one
/// structural root per system mode, Im ≥ 0) continued by `solver`.
pub fn sweep_continued(
    solver: &FastOrder<'_>,
    speeds: &[f64],
    structural: &[c64],
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_speeds(speeds)?;
    let mut evals = 0usize;
    let u0 = speeds[0];
    // Start: the structural roots with no air (assigned nearest-first as
    // in the dense sweep), then a homotopy in density.
    let no_air = solver.no_air(u0)?;
    evals += 1;
    let pick0 = assign(structural, &no_air)?;
    let lam0: Vec<c64> = pick0.iter().map(|&k| no_air.lambda[k]).collect();
    let start = solver.newton_roots(u0, 0.0, &lam0)?;
    let vec0 = start
        .into_iter()
        .enumerate()
        .map(|(b, r)| {
            r.map(|r| r.right).ok_or_else(|| Error::NoConvergence {
                what: format!("Newton on structural root {} with no air", b + 1),
                iterations: condensed::MAX_ITERATIONS,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let mut state = State {
        lam: lam0,
        vec: vec0,
    };
    let nb = structural.len();
    let recent = Recent::new(solver);
    let by_air = |a: f64, g: &[c64]| recent.at(u0, a)?.newton_all(g);
    let dense_air = |a: f64, g: &[c64], w: &[f64], l: bool| solver.assign_near(u0, a, g, w, l);
    let partner_air = |a: f64, g: c64, f: c64, rad: f64| recent.at(u0, a)?.neighbour(g, f, rad);
    let home_air = |a: f64, g: c64, acc: f64| recent.at(u0, a)?.root_within(g, acc);
    let mut trend = Trend::at_rest(nb, false);
    let n_air = 8;
    for j in 1..=n_air {
        let (a0, a1) = ((j - 1) as f64 / n_air as f64, j as f64 / n_air as f64);
        let (s1, sl) = step(
            &by_air,
            &dense_air,
            &partner_air,
            &home_air,
            a0,
            &state,
            &trend,
            a1,
            params,
            false,
            0,
            &mut evals,
        )?;
        state = s1;
        trend = sl;
    }
    let by_speed = |u: f64, g: &[c64]| recent.at(u, 1.0)?.newton_all(g);
    let dense_speed = |u: f64, g: &[c64], w: &[f64], l: bool| solver.assign_near(u, 1.0, g, w, l);
    let partner_speed = |u: f64, g: c64, f: c64, rad: f64| recent.at(u, 1.0)?.neighbour(g, f, rad);
    let home_speed = |u: f64, g: c64, acc: f64| recent.at(u, 1.0)?.root_within(g, acc);
    let mut trend = Trend::at_rest(nb, true);
    let mut history = vec![state.lam.clone()];
    // Divergent: det T(1) < 0, an odd number of real roots beyond z = 1 —
    // a real root has crossed z = 1 (λ = 0), the static stiffness is
    // singular there. A complex pair that meets on the real axis beyond
    // z = 1 (an unstable flutter branch turning real) adds two and is not
    // a divergence.
    let mut first_divergent = recent.at(u0, 1.0)?.divergent()?.then_some(0);
    progress(1);
    for k in 1..speeds.len() {
        // The divergence test at the new speed beside the step (both on its
        // condensed system, built first).
        let here = recent.at(speeds[k], 1.0)?;
        let (stepped, divergent) = rayon::join(
            || {
                step(
                    &by_speed,
                    &dense_speed,
                    &partner_speed,
                    &home_speed,
                    speeds[k - 1],
                    &state,
                    &trend,
                    speeds[k],
                    params,
                    true,
                    0,
                    &mut evals,
                )
            },
            || {
                if first_divergent.is_none() {
                    here.divergent()
                } else {
                    Ok(false)
                }
            },
        );
        let (s1, sl) = stepped?;
        state = s1;
        trend = sl;
        history.push(state.lam.clone());
        if divergent? {
            first_divergent = Some(k);
        }
        progress(1);
    }
    let untracked = untracked_instability(
        speeds,
        &history,
        first_divergent,
        params.speed_tolerance,
        &mut |u, k| outside_unit_circle(solver, u, &history[k]),
        &mut |u| Ok(least_unstable_frequency(&solver.full()?.roots(u)?)),
    )?;
    let mut flutter = flutter_points(speeds, &history, params, &mut |_, u, g| {
        root_near(solver, u, g, &mut evals).map(|r| r.lambda)
    })?;
    let divergence = divergence_point(speeds, first_divergent, params, &mut |u| {
        evals += 1;
        solver.divergent(u)
    })?;
    // The distance of each refined point from the crossing of its root,
    // |Re λ / (∂ Re λ/∂U)|; a point farther than the speed tolerance is
    // moved along the branch by that estimate until it is not.
    let h = 0.01;
    for f in &mut flutter {
        let mut u = f.speed;
        let guess = c64::new(0.0, 2.0 * std::f64::consts::PI * f.frequency_hz);
        let mut r = root_near(solver, u, guess, &mut evals)?;
        let rp = root_near(solver, u + h, r.lambda, &mut evals)?;
        let rm = root_near(solver, u - h, r.lambda, &mut evals)?;
        let dg = (rp.lambda.re - rm.lambda.re) / (2.0 * h);
        let estimate = |r: &BranchRoot| {
            if dg.abs() > 0.0 {
                (r.lambda.re / dg).abs()
            } else {
                f64::INFINITY
            }
        };
        let mut est = estimate(&r);
        let mut steps = 0;
        while est.is_nan() || est > params.speed_tolerance {
            if steps == CORRECTION_STEPS || !dg.is_finite() || dg == 0.0 {
                return Err(Error::NoConvergence {
                    what: format!(
                        "the flutter point near {u:.3} m/s (distance estimate {est:.2e} m/s)"
                    ),
                    iterations: steps,
                });
            }
            u -= r.lambda.re / dg;
            r = root_near(solver, u, r.lambda, &mut evals)?;
            est = estimate(&r);
            steps += 1;
        }
        f.speed = u;
        f.frequency_hz = r.lambda.im / (2.0 * std::f64::consts::PI);
        f.error_estimate = est;
    }
    // The branches at z = 1 at the first speed (a static mode without
    // stiffness).
    let static_roots = static_branches(&history[0], solver.aero.panel_length / u0);
    let mut r = finish(
        speeds,
        &history,
        flutter,
        divergence,
        &static_roots,
        evals,
        Solver::Fast,
    )?;
    r.critical = lowest_critical(r.critical, untracked);
    Ok(r)
}

#[cfg(test)]
mod trend_tests {
    use super::*;

    /// The roots `λ(t) = a + b t + c t²` of three branches at `t`.
    fn path(t: f64) -> Vec<c64> {
        let q = |a: c64, b: c64, c: c64| a + b * t + c * (t * t);
        vec![
            q(
                c64::new(-1.0, 60.0),
                c64::new(-0.3, 0.8),
                c64::new(0.02, -0.05),
            ),
            // Heavily damped: secant only.
            q(
                c64::new(-30.0, 20.0),
                c64::new(-1.0, 0.2),
                c64::new(0.01, 0.0),
            ),
            // Real: secant only.
            q(
                c64::new(-25.0, 0.0),
                c64::new(-1.0, 0.0),
                c64::new(0.01, 0.0),
            ),
        ]
    }

    /// The trend after the steps through `ts`.
    fn walk(ts: &[f64], quadratic: bool) -> Trend {
        let mut trend = Trend::at_rest(3, quadratic);
        for w in ts.windows(2) {
            trend = trend.after(&path(w[0]), &path(w[1]), w[1] - w[0]);
        }
        trend
    }

    #[test]
    fn quadratic_start_is_exact_on_a_parabola_where_the_branch_is_smooth() {
        // Unequal steps (a bisected step followed by a whole one).
        let ts = [5.0, 5.125, 5.25, 5.5];
        let trend = walk(&ts, true);
        let h = 0.25;
        let pred = trend.secant(&path(5.5), h);
        let starts = trend.starts(&pred, h);
        let exact = path(5.75);
        assert!((starts[0] - exact[0]).norm() < 1e-12 * exact[0].norm());
        assert!((pred[0] - exact[0]).norm() > 1e-4);
        // The heavily damped and the real branch start from the secant.
        assert_eq!(starts[1], pred[1]);
        assert_eq!(starts[2], pred[2]);
    }

    #[test]
    fn no_quadratic_before_two_steps_nor_in_the_homotopy() {
        let one = walk(&[5.0, 5.25], true);
        let pred = one.secant(&path(5.25), 0.25);
        assert_eq!(one.starts(&pred, 0.25), pred);
        let homotopy = walk(&[5.0, 5.25, 5.5], false);
        let pred = homotopy.secant(&path(5.5), 0.25);
        assert_eq!(homotopy.starts(&pred, 0.25), pred);
    }

    #[test]
    fn large_curvature_falls_back_to_the_secant() {
        // A pair meeting on the real axis at t = 1, λ = −0.1 + 10i·sqrt(1 − t),
        // and a step that passes the meeting.
        let meet = |t: f64| vec![c64::new(-0.1, 10.0 * (1.0 - t).sqrt())];
        let mut trend = Trend::at_rest(1, true);
        let ts = [0.96, 0.98, 0.99];
        for w in ts.windows(2) {
            trend = trend.after(&meet(w[0]), &meet(w[1]), w[1] - w[0]);
        }
        let h = 0.02;
        let pred = trend.secant(&meet(0.99), h);
        let q = trend.curve[0].unwrap() * (h * (h + trend.span));
        assert!(q.norm() > QUADRATIC_TRUST * (trend.slope[0] * h).norm());
        assert_eq!(trend.starts(&pred, h), pred);
    }
}
