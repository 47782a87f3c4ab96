//! The eigen-sweep over airspeed: roots at every speed (parallel over
//! speeds), branch tracking, flutter and divergence points.
//!
//! Roots: the eigenvalues z of the one-step map S (Eq. 20), mapped to
//! continuous time `λ = ln(z)/Δt` [1/s]: damping `Re λ` [1/s], frequency
//! `Im λ / 2π` [Hz]. Only roots with `Im λ ≥ 0` are kept (conjugates carry
//! no information); `z = 0` (the pure convection of the wake) maps to
//! `λ = −∞` and is dropped.
//!
//! Branches: branch i starts at the lowest speed on the root nearest to the
//! i-th structural root `−ξΩ_i + iΩ_i√(1−ξ²)` (a global nearest-first
//! assignment, so no root is taken twice), and is continued speed by speed
//! on the root nearest to a secant prediction. Where the assignment is not
//! clear-cut (the best root is not at least [`TrackParams::ambiguity`]
//! times closer than the second best, or it is farther than
//! [`TrackParams::max_jump`] of the branch's scale) the step is halved, up
//! to [`TrackParams::max_bisections`] times — so crossings and coalescences
//! do not swap labels. Every other root (the lattice's lag roots) stays out
//! of the branches.
//!
//! Flutter: every sign change of a branch's damping between two speeds,
//! refined by the Illinois variant of regula falsi on the tracked branch
//! until the bracket is below [`TrackParams::speed_tolerance`]: onsets
//! (− → +) and offsets (+ → −), hump modes included. Divergence: the lowest
//! speed with a real root `z > 1` (zero frequency, positive damping),
//! refined by bisection. The critical point is the lowest onset or
//! divergence.

use faer::c64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Tracking and refinement knobs.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackParams {
    /// Required ratio (second-best distance)/(best distance) [-]. Default 3.
    pub ambiguity: f64,
    /// Largest accepted jump from the prediction, relative to |λ| of the
    /// branch (plus 1 rad/s) [-]. Default 0.1.
    pub max_jump: f64,
    /// Step halvings allowed between two grid speeds. Default 8.
    pub max_bisections: usize,
    /// Width of the final bracket of a refined flutter/divergence speed
    /// [m/s]. Default 0.005 (so the speed is within 0.01 m/s).
    pub speed_tolerance: f64,
}

impl Default for TrackParams {
    fn default() -> Self {
        TrackParams {
            ambiguity: 3.0,
            max_jump: 0.1,
            max_bisections: 8,
            speed_tolerance: 0.005,
        }
    }
}

/// All continuous-time roots at one speed with `Im λ ≥ 0`, and Δt.
#[derive(Debug, Clone)]
pub struct Roots {
    /// Airspeed [m/s].
    pub speed: f64,
    /// λ = ln(z)/Δt [1/s].
    pub lambda: Vec<c64>,
    /// Whether each root is real (z on the real axis).
    pub real: Vec<bool>,
}

/// The roots of one speed from its discrete eigenvalues z and step Δt.
pub fn continuous_roots(speed: f64, z: &[c64], dt: f64) -> Roots {
    let zmax = z.iter().map(|v| v.norm()).fold(0.0, f64::max).max(1.0);
    let mut lambda = Vec::new();
    let mut real = Vec::new();
    for v in z {
        let r = v.norm();
        if r <= 1e-12 * zmax || v.im < -1e-12 * r {
            continue;
        }
        let l = c64::new(r.ln() / dt, v.im.atan2(v.re) / dt);
        let is_real = v.im.abs() <= 1e-10 * r;
        lambda.push(if is_real {
            c64::new(l.re, if v.re < 0.0 { l.im } else { 0.0 })
        } else {
            l
        });
        real.push(is_real);
    }
    Roots {
        speed,
        lambda,
        real,
    }
}

/// One tracked branch on the sweep grid.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Branch {
    /// The structural (system) mode it starts from, 0-based.
    pub mode: usize,
    /// Re λ per speed [1/s].
    pub damping: Vec<f64>,
    /// Im λ / 2π per speed [Hz].
    pub frequency_hz: Vec<f64>,
}

/// A zero crossing of a branch's damping.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FlutterPoint {
    /// Refined speed [m/s].
    pub speed: f64,
    /// Frequency at that speed [Hz].
    pub frequency_hz: f64,
    /// Branch index.
    pub branch: usize,
    /// "onset" (− → +) or "offset" (+ → −).
    pub kind: String,
    /// Estimated |speed − full-order speed| [m/s] when found on a reduced
    /// model and checked against the full-order one (0 on the full model).
    pub error_estimate: f64,
}

/// A divergence (real root crossing into instability).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Divergence {
    /// Refined speed [m/s].
    pub speed: f64,
    /// Estimated |speed − full-order speed| [m/s] (0 on the full model).
    pub error_estimate: f64,
}

/// The lowest instability.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Critical {
    /// Speed [m/s].
    pub speed: f64,
    /// Frequency [Hz] (0 for divergence).
    pub frequency_hz: f64,
    /// "flutter" or "divergence".
    pub kind: String,
}

/// Result of a sweep (the JSON of `fw sweep`, design.md §3).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepResult {
    /// The speed grid [m/s].
    pub speeds: Vec<f64>,
    /// One branch per structural mode.
    pub branches: Vec<Branch>,
    /// Every damping zero crossing, by speed.
    pub flutter: Vec<FlutterPoint>,
    /// The divergence speed, if any within the range.
    pub divergence: Option<Divergence>,
    /// The lowest instability, if any.
    pub critical: Option<Critical>,
    /// Extra speeds evaluated for tracking and refinement.
    pub evaluations: usize,
    /// "full", "fast" (Newton continuation on the full-order lattice with its
    /// wake eliminated) or "reduced" (on the balanced reduced lattice,
    /// points checked on the full model).
    pub solver: String,
    /// Order of the aerodynamic model (number of lattice states, or of the
    /// reduced model).
    pub aero_order: usize,
    /// Full-order eigen-solves used to check (and if needed correct) the
    /// fast path's flutter and divergence points.
    pub full_checks: usize,
}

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

/// Nearest-first assignment of targets to roots (each root used once).
pub fn assign(targets: &[c64], roots: &Roots) -> Result<Vec<usize>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (t, target) in targets.iter().enumerate() {
        for (k, l) in roots.lambda.iter().enumerate() {
            let d = (l - target).norm() / (target.norm() + 1.0);
            pairs.push((d, t, k));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = vec![usize::MAX; targets.len()];
    let mut used = vec![false; roots.lambda.len()];
    for (_, t, k) in pairs {
        if out[t] == usize::MAX && !used[k] {
            out[t] = k;
            used[k] = true;
        }
    }
    if out.contains(&usize::MAX) {
        return Err(Error::Numerical {
            what: format!("fewer roots than branches at {} m/s", roots.speed),
        });
    }
    Ok(out)
}

/// Whether the assignment to `predictions` is clear-cut at `roots`.
pub(super) fn clear_cut(
    pred: &[c64],
    scale: &[f64],
    roots: &Roots,
    pick: &[usize],
    p: &TrackParams,
) -> bool {
    for (b, (&t, &k)) in pred.iter().zip(pick).enumerate() {
        let d1 = (roots.lambda[k] - t).norm();
        if d1 > p.max_jump * scale[b] {
            return false;
        }
        let d2 = roots
            .lambda
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, l)| (l - t).norm())
            .fold(f64::INFINITY, f64::min);
        if d2 < p.ambiguity * d1 {
            return false;
        }
    }
    true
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
pub(super) fn nearest(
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

/// Refine a damping zero crossing of one branch in [ua, ub] (Illinois);
/// `root_at(u, guess)` is the branch's root at speed u nearest to guess.
pub(super) fn refine_flutter(
    root_at: &mut dyn FnMut(f64, c64) -> Result<c64>,
    (ua, la): (f64, c64),
    (ub, lb): (f64, c64),
    p: &TrackParams,
) -> Result<(f64, c64)> {
    let (mut a, mut b) = ((ua, la), (ub, lb));
    let (mut fa, mut fb) = (la.re, lb.re);
    let mut side = 0i32;
    for _ in 0..100 {
        if (b.0 - a.0).abs() <= p.speed_tolerance {
            break;
        }
        let mut u = (a.0 * fb - b.0 * fa) / (fb - fa);
        // keep strictly inside, and bisect if false position stalls
        let w = b.0 - a.0;
        if !(u > a.0 + 0.05 * w && u < b.0 - 0.05 * w) {
            u = 0.5 * (a.0 + b.0);
        }
        let t = (u - a.0) / w;
        let guess = a.1 + (b.1 - a.1) * t;
        let l = root_at(u, guess)?;
        let f = l.re;
        if f.signum() == fa.signum() {
            a = (u, l);
            fa = f;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = (u, l);
            fb = f;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    // The crossing by linear interpolation inside the final bracket.
    let (da, db) = (a.1.re, b.1.re);
    let t = if (db - da).abs() > 0.0 {
        (-da / (db - da)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    Ok((a.0 + t * (b.0 - a.0), a.1 + (b.1 - a.1) * t))
}

/// Largest real positive λ among the real roots at `speed`, if any.
fn divergent(r: &Roots) -> bool {
    r.lambda
        .iter()
        .zip(&r.real)
        .any(|(l, &re)| re && l.im == 0.0 && l.re > 0.0)
}

/// Check a flutter point (u, λ) found on a reduced model against the full
/// model `full`: one full-order solve at u gives the damping g there; with
/// the reduced branch's slope dg/dU the speed error is estimated as
/// |g / (dg/dU)|. Within the tolerance the point is kept (vouched for);
/// otherwise it is refined again on the full model in a bracket around it.
/// Returns (speed, λ, error estimate, full-order solves).
pub(super) fn verify_flutter(
    full: &dyn RootSource,
    u: f64,
    l: c64,
    slope: f64,
    p: &TrackParams,
) -> Result<(f64, c64, f64, usize)> {
    let mut n = 0;
    let lf = nearest(full, u, l, &mut n)?;
    let est = if slope.abs() > 0.0 {
        (lf.re / slope).abs()
    } else {
        f64::INFINITY
    };
    if est <= p.speed_tolerance && (lf - l).norm() <= 0.05 * l.norm() {
        return Ok((u, lf, est, n));
    }
    // Fall back: bracket the full-order crossing and refine on it.
    let mut w = (2.0 * est).clamp(0.05, 0.25 * u);
    for _ in 0..8 {
        let (ua, ub) = ((u - w).max(1e-3), u + w);
        let la = nearest(full, ua, lf, &mut n)?;
        let lb = nearest(full, ub, lf, &mut n)?;
        if (la.re < 0.0) != (lb.re < 0.0) {
            let (v, lv) = refine_flutter(
                &mut |u, g| nearest(full, u, g, &mut n),
                (ua, la),
                (ub, lb),
                p,
            )?;
            return Ok((v, lv, 0.0, n));
        }
        w *= 2.0;
    }
    Err(Error::NoConvergence {
        what: format!(
            "the full-order model does not confirm the fast path's flutter point near {u:.2} m/s"
        ),
        iterations: n,
    })
}

/// Check a divergence speed of a reduced model on the full model (the
/// crossing must lie within ± the tolerance), else bisect on the full model.
pub(super) fn verify_divergence(
    full: &dyn RootSource,
    u: f64,
    p: &TrackParams,
) -> Result<(f64, f64, usize)> {
    let t = p.speed_tolerance;
    let below = divergent(&full.roots((u - t).max(1e-3))?);
    let above = divergent(&full.roots(u + t)?);
    if !below && above {
        return Ok((u, t, 2));
    }
    let mut n = 2;
    let (mut a, mut b) = (0.5 * u, 2.0 * u);
    if divergent(&full.roots(a)?) || !divergent(&full.roots(b)?) {
        return Err(Error::NoConvergence {
            what: format!(
                "the full-order model does not confirm the fast path's divergence near {u:.2} m/s"
            ),
            iterations: n + 2,
        });
    }
    n += 2;
    while b - a > t {
        let m = 0.5 * (a + b);
        n += 1;
        if divergent(&full.roots(m)?) {
            b = m;
        } else {
            a = m;
        }
    }
    Ok((0.5 * (a + b), 0.0, n))
}

/// Sweep the speeds with all roots at every grid speed (dense eigen-solves
/// in parallel over speeds), then tracking and refinement. `structural`
/// holds the structural roots the branches start from (Im ≥ 0), one per
/// system mode, in mode order.
pub fn sweep(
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
        nearest(src, u, g, &mut evals)
    })?;
    let first = roots.iter().position(divergent);
    let divergence = divergence_point(speeds, first, params, &mut |u| {
        evals += 1;
        Ok(divergent(&src.roots(u)?))
    })?;
    finish(speeds, &history, flutter, divergence, evals, "full", 0)
}

/// Every sign change of a branch's damping between two grid speeds, refined
/// (Illinois) with `root_at(branch, u, guess)`.
pub(super) fn flutter_points(
    speeds: &[f64],
    history: &[Vec<c64>],
    params: &TrackParams,
    root_at: &mut dyn FnMut(usize, f64, c64) -> Result<c64>,
) -> Result<Vec<FlutterPoint>> {
    let nb = history.first().map_or(0, Vec::len);
    let mut flutter = Vec::new();
    #[allow(clippy::needless_range_loop)] // b indexes every row of history
    for b in 0..nb {
        for k in 1..speeds.len() {
            let (la, lb) = (history[k - 1][b], history[k][b]);
            if (la.re < 0.0) != (lb.re < 0.0) && la.im > 0.0 && lb.im > 0.0 {
                let (u, l) = refine_flutter(
                    &mut |u, g| root_at(b, u, g),
                    (speeds[k - 1], la),
                    (speeds[k], lb),
                    params,
                )?;
                flutter.push(FlutterPoint {
                    speed: u,
                    frequency_hz: l.im / (2.0 * std::f64::consts::PI),
                    branch: b,
                    kind: if la.re < 0.0 { "onset" } else { "offset" }.into(),
                    error_estimate: 0.0,
                });
            }
        }
    }
    Ok(flutter)
}

/// The divergence speed from the first grid index `first` with a diverged
/// real root, bisected with `is_divergent` to the speed tolerance.
pub(super) fn divergence_point(
    speeds: &[f64],
    first: Option<usize>,
    params: &TrackParams,
    is_divergent: &mut dyn FnMut(f64) -> Result<bool>,
) -> Result<Option<Divergence>> {
    let Some(k) = first else { return Ok(None) };
    if k == 0 {
        return Ok(Some(Divergence {
            speed: speeds[0],
            error_estimate: 0.0,
        }));
    }
    let (mut a, mut b) = (speeds[k - 1], speeds[k]);
    while b - a > params.speed_tolerance {
        let m = 0.5 * (a + b);
        if is_divergent(m)? {
            b = m;
        } else {
            a = m;
        }
    }
    Ok(Some(Divergence {
        speed: 0.5 * (a + b),
        error_estimate: 0.0,
    }))
}

/// Speeds of a sweep: at least two, positive, increasing.
pub(super) fn check_speeds(speeds: &[f64]) -> Result<()> {
    if speeds.len() < 2 {
        return Err(Error::input(
            "flow.speeds",
            "the sweep needs at least two speeds",
        ));
    }
    if speeds.iter().any(|u| !u.is_finite())
        || speeds.windows(2).any(|w| w[1] <= w[0])
        || speeds[0] <= 0.0
    {
        return Err(Error::input(
            "flow.speeds",
            "speeds must be positive and increasing",
        ));
    }
    Ok(())
}

/// Assemble a sweep result: branches from the per-speed history of the
/// branch roots, flutter points sorted by speed, the critical point.
pub(super) fn finish(
    speeds: &[f64],
    history: &[Vec<c64>],
    mut flutter: Vec<FlutterPoint>,
    divergence: Option<Divergence>,
    evaluations: usize,
    solver: &str,
    full_checks: usize,
) -> Result<SweepResult> {
    let nb = history.first().map_or(0, Vec::len);
    let branches: Vec<Branch> = (0..nb)
        .map(|b| Branch {
            mode: b,
            damping: history.iter().map(|h| h[b].re).collect(),
            frequency_hz: history
                .iter()
                .map(|h| h[b].im / (2.0 * std::f64::consts::PI))
                .collect(),
        })
        .collect();
    flutter.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    let first_onset = flutter.iter().find(|f| f.kind == "onset");
    let critical = match (first_onset, &divergence) {
        (Some(f), Some(d)) if d.speed < f.speed => Some(Critical {
            speed: d.speed,
            frequency_hz: 0.0,
            kind: "divergence".into(),
        }),
        (Some(f), _) => Some(Critical {
            speed: f.speed,
            frequency_hz: f.frequency_hz,
            kind: "flutter".into(),
        }),
        (None, Some(d)) => Some(Critical {
            speed: d.speed,
            frequency_hz: 0.0,
            kind: "divergence".into(),
        }),
        (None, None) => None,
    };
    if branches.iter().any(|b| {
        b.damping
            .iter()
            .chain(&b.frequency_hz)
            .any(|v| !v.is_finite())
    }) {
        return Err(Error::Numerical {
            what: "non-finite root on a tracked branch".into(),
        });
    }
    Ok(SweepResult {
        speeds: speeds.to_vec(),
        branches,
        flutter,
        divergence,
        critical,
        evaluations,
        solver: solver.into(),
        aero_order: 0,
        full_checks,
    })
}
