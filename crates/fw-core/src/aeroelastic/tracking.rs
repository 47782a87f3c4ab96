//! Branch tracking, shared by both sweeps: the roots of one speed in
//! continuous time and the nearest-first assignment of branches to roots.
//!
//! Roots: the eigenvalues z of the one-step map S (Eq. 20), mapped to
//! continuous time `λ = ln(z)/Δt` [1/s]: damping `Re λ` [1/s], frequency
//! `Im λ / 2π` [Hz]. Only roots with `Im λ ≥ 0` are kept (conjugates carry
//! no information); `z = 0` (the pure convection of the wake) maps to
//! `λ = −∞` and is dropped.
//!
//! Branches: branch i starts at the lowest speed on the root nearest to the
//! i-th structural root `−ξΩ_i + iΩ_i√(1−ξ²)` (a global nearest-first
//! assignment, [`assign`], so no root is taken twice), and is continued
//! speed by speed on the root nearest to a secant prediction. Where the
//! assignment is not clear-cut ([`clear_cut`]: the best root is not at
//! least [`TrackParams::ambiguity`] times closer than the second best, or
//! it is farther than [`TrackParams::max_jump`] of the branch's scale) the
//! step is halved, up to [`TrackParams::max_bisections`] times — so
//! crossings and coalescences do not swap labels. Every other root (the
//! lattice's lag roots) stays out of the branches.

use faer::c64;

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
    /// Lattice step Δt = Δx/U [s] of the map the roots come from.
    pub dt: f64,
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
        dt,
        lambda,
        real,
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
