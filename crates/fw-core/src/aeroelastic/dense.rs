//! The full-order (dense) sweep, `Solver::Full`: all roots of the one-step
//! map S of Eq. (20) at every speed, one dense nonsymmetric eigenproblem
//! of size n_Γ + 2R per speed (in parallel over speeds), then branch
//! tracking ([`super::tracking`]) and refinement ([`super::crossings`]).
//! The fast path uses the same model ([`FullOrder`]) where its local
//! searches cannot decide.

use faer::{Mat, c64};
use rayon::prelude::*;

use crate::aero::LatticeMap;
use crate::error::{Error, Result};
use crate::report::SweepResult;

use super::crossings::{
    check_speeds, divergence_point, divergent, finish, flutter_points, least_unstable_frequency,
    lowest_critical, outside_count, static_branches, untracked_instability,
};
use super::discretize::Scheme;
use super::state_space::transition;
use super::structure::{Structure, structural_roots};
use super::tracking::{Roots, TrackParams, assign, clear_cut, continuous_roots};
use super::{Solver, check_sweep};

/// A root-finder at one speed: all roots there (the caller's eigen-solve).
pub trait RootSource: Sync {
    /// The roots at `speed` [m/s] with the air density scaled by `air` ∈ [0, 1]
    /// (0: no air, the structural roots; 1: the case's density).
    fn roots_with_air(&self, speed: f64, air: f64) -> Result<Roots>;

    /// The roots at `speed` [m/s] and the case's density.
    fn roots(&self, speed: f64) -> Result<Roots> {
        self.roots_with_air(speed, 1.0)
    }
}

/// Eigenvalues of the dense one-step map S at each speed (the full-order
/// solve of the paper: one dense nonsymmetric eigenproblem of size
/// n_Γ + 2R per speed, faer, sequential inside — parallelism is over speeds).
pub struct FullOrder<'a> {
    /// The lattice's speed-independent products.
    pub lattice: &'a LatticeMap,
    /// The structural model.
    pub structure: &'a Structure,
    /// Air density ρ [kg/m³].
    pub density: f64,
    /// Structural time discretisation.
    pub scheme: Scheme,
}

/// Dense eigenvalues of a real square matrix.
pub fn eigenvalues(S: &Mat<f64>, what: &str) -> Result<Vec<c64>> {
    S.eigenvalues().map_err(|e| Error::Numerical {
        what: format!("dense eigenvalues of {what}: {e:?}"),
    })
}

impl RootSource for FullOrder<'_> {
    fn roots_with_air(&self, speed: f64, air: f64) -> Result<Roots> {
        let S = transition(
            self.lattice,
            self.structure,
            speed,
            air * self.density,
            self.scheme,
        )?;
        roots_of(&S, speed, self.lattice.dt(speed), "the Eq. (20) map")
    }
}

/// Continuous-time roots of a one-step map S at `speed` with step `dt`;
/// a non-finite eigenvalue is an error.
pub(super) fn roots_of(S: &Mat<f64>, speed: f64, dt: f64, what: &str) -> Result<Roots> {
    let z = eigenvalues(S, &format!("{what} at {speed} m/s"))?;
    if z.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(Error::Numerical {
            what: format!("non-finite eigenvalue of {what} at {speed} m/s"),
        });
    }
    Ok(continuous_roots(speed, &z, dt))
}

/// Track every branch from the state `prev` (λ at speed u0, and the step
/// before it for the secant) to speed u1; returns λ of each branch at u1.
#[allow(clippy::too_many_arguments)]
fn step(
    src: &dyn Fn(f64) -> Result<Roots>,
    u0: f64,
    lam0: &[c64],
    slope: &[c64],
    u1: f64,
    roots1: Option<Roots>,
    p: &TrackParams,
    depth: usize,
    evals: &mut usize,
) -> Result<(Vec<c64>, Vec<c64>)> {
    let roots = match roots1 {
        Some(r) => r,
        None => {
            *evals += 1;
            src(u1)?
        }
    };
    let h = u1 - u0;
    let pred: Vec<c64> = lam0.iter().zip(slope).map(|(l, s)| l + s * h).collect();
    let scale: Vec<f64> = lam0.iter().map(|l| l.norm() + 1.0).collect();
    let pick = assign(&pred, &roots)?;
    if depth >= p.max_bisections || clear_cut(&pred, &scale, &roots, &pick, p) {
        let lam1: Vec<c64> = pick.iter().map(|&k| roots.lambda[k]).collect();
        let s1 = lam1.iter().zip(lam0).map(|(a, b)| (a - b) / h).collect();
        return Ok((lam1, s1));
    }
    let um = 0.5 * (u0 + u1);
    let (lm, sm) = step(src, u0, lam0, slope, um, None, p, depth + 1, evals)?;
    step(src, um, &lm, &sm, u1, Some(roots), p, depth + 1, evals)
}

/// The root of a branch at `speed` nearest to `guess`.
pub(super) fn nearest_root(
    src: &dyn RootSource,
    speed: f64,
    guess: c64,
    evals: &mut usize,
) -> Result<c64> {
    *evals += 1;
    let r = src.roots(speed)?;
    r.lambda
        .iter()
        .copied()
        .min_by(|a, b| (a - guess).norm().total_cmp(&(b - guess).norm()))
        .ok_or_else(|| Error::Numerical {
            what: format!("no roots at {speed} m/s"),
        })
}

/// Sweep the speeds with all roots of `src` at every grid speed (dense
/// eigen-solves in parallel over speeds), then tracking and refinement.
/// `structural` holds the structural roots the branches start from
/// (Im ≥ 0), one per system mode, in mode order.
pub fn sweep_roots(
    src: &dyn RootSource,
    speeds: &[f64],
    structural: &[c64],
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_speeds(speeds)?;
    let roots: Vec<Roots> = speeds
        .par_iter()
        .map(|&u| {
            let r = src.roots(u);
            progress(1);
            r
        })
        .collect::<Result<_>>()?;
    let nb = structural.len();
    let mut evals = 0usize;
    // Start: at the lowest speed, a homotopy in air density from 0 (the
    // structural roots exactly) to the case's density, so that branch i is
    // unambiguously the continuation of structural mode i.
    let u0 = speeds[0];
    let no_air = src.roots_with_air(u0, 0.0)?;
    evals += 1;
    let pick0 = assign(structural, &no_air)?;
    let mut lam: Vec<c64> = pick0.iter().map(|&k| no_air.lambda[k]).collect();
    let mut slope = vec![c64::new(0.0, 0.0); nb];
    let by_air = |a: f64| src.roots_with_air(u0, a);
    let n_air = 8;
    for j in 1..=n_air {
        let (a0, a1) = ((j - 1) as f64 / n_air as f64, j as f64 / n_air as f64);
        let known = if j == n_air {
            Some(roots[0].clone())
        } else {
            None
        };
        let (l1, s1) = step(&by_air, a0, &lam, &slope, a1, known, params, 0, &mut evals)?;
        lam = l1;
        slope = s1;
    }
    let mut slope = vec![c64::new(0.0, 0.0); nb];
    let mut history: Vec<Vec<c64>> = vec![lam.clone()];
    let by_speed = |u: f64| src.roots(u);
    for k in 1..speeds.len() {
        let (l1, s1) = step(
            &by_speed,
            speeds[k - 1],
            &lam,
            &slope,
            speeds[k],
            Some(roots[k].clone()),
            params,
            0,
            &mut evals,
        )?;
        lam = l1;
        slope = s1;
        history.push(lam.clone());
    }
    let flutter = flutter_points(speeds, &history, params, &mut |_, u, g| {
        nearest_root(src, u, g, &mut evals)
    })?;
    let first = roots.iter().position(divergent);
    let divergence = divergence_point(speeds, first, params, &mut |u| {
        evals += 1;
        Ok(divergent(&src.roots(u)?))
    })?;
    // Roots no branch follows: all roots at every grid speed are at hand,
    // a speed between them is solved (`crossings::untracked_instability`).
    let untracked = untracked_instability(
        speeds,
        &history,
        first,
        params.speed_tolerance,
        &mut |u, k| {
            if u == speeds[k] {
                Ok(outside_count(&roots[k]))
            } else {
                evals += 1;
                Ok(outside_count(&src.roots(u)?))
            }
        },
        &mut |u| Ok(least_unstable_frequency(&src.roots(u)?)),
    )?;
    let static_roots = static_branches(&history[0], roots[0].dt);
    let mut r = finish(
        speeds,
        &history,
        flutter,
        divergence,
        &static_roots,
        evals,
        Solver::Full,
    )?;
    r.critical = lowest_critical(r.critical, untracked);
    Ok(r)
}

/// The full-order sweep: every speed of `speeds` [m/s], branches from the
/// structural modes, flutter and divergence.
pub fn sweep_full(
    lattice: &LatticeMap,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_sweep(
        "flow.speeds",
        structure,
        lattice.panel_length,
        density,
        speeds,
    )?;
    let src = FullOrder {
        lattice,
        structure,
        density,
        scheme,
    };
    let mut r = sweep_roots(&src, speeds, &structural_roots(structure), params, progress)?;
    r.aero_order = lattice.n_gamma();
    Ok(r)
}
