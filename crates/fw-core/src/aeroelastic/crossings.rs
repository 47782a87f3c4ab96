//! Flutter and divergence points on the tracked branches, shared by both
//! sweeps, and the assembled result.
//!
//! Flutter: every sign change of a branch's damping between two speeds,
//! refined by the Illinois variant of regula falsi on the tracked branch
//! until the bracket is below [`TrackParams::speed_tolerance`]: onsets
//! (− → +) and offsets (+ → −), hump modes included. Divergence: the lowest
//! speed at which a real root has crossed z = 1 (λ = 0, zero frequency)
//! into instability — an odd number of real roots beyond z = 1, where the
//! static aeroelastic stiffness turns singular — refined by bisection. An
//! unstable flutter branch whose pair meets on the real axis stays a
//! flutter branch. The critical point is the lowest onset or
//! divergence — unless the system is already unstable at the first speed
//! (a tracked branch with Re λ > 0 there, or divergent there): then the
//! critical point is [`InstabilityKind::UnstableBelowRange`] at the first
//! speed with those branches, and no later crossing is presented as
//! critical (a sweep cannot see what lies below its grid).

use faer::c64;

use crate::error::{Error, Result};
use crate::report::{
    Branch, Critical, CrossingKind, Divergence, FlutterPoint, InstabilityKind, SweepResult,
};

use super::Solver;
use super::condensed::STATIC_ROOT_TOLERANCE;
use super::tracking::{Roots, TrackParams};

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

/// Whether an odd number of the roots are real with λ > 0 (z > 1): a real
/// root has crossed z = 1 (λ = 0), where the static aeroelastic stiffness
/// is singular — `det(I − S) < 0`, the dense form of the fast path's
/// `det T(1) < 0`. A complex pair meeting on the real axis beyond z = 1 (an
/// unstable flutter branch turning real) adds two real roots and is not a
/// divergence; a pair counts the same whether its near-real members are
/// classified real or complex. A real root at z = 1 itself, |λ| Δt within
/// [`STATIC_ROOT_TOLERANCE`] (a static mode without stiffness, whose
/// computed λ has either sign), is on the divergence boundary and counts
/// as divergent, the fast path's rule ([`super::condensed`]).
pub(super) fn divergent(r: &Roots) -> bool {
    let real = r
        .lambda
        .iter()
        .zip(&r.real)
        .filter(|(l, re)| **re && l.im == 0.0)
        .map(|(l, _)| l);
    let beyond = real.clone().filter(|l| l.re > 0.0).count();
    let at_one = real
        .clone()
        .any(|l| (l.re * r.dt).abs() <= STATIC_ROOT_TOLERANCE);
    beyond % 2 == 1 || at_one
}

/// The branches (0-based) at z = 1 at the first speed, to
/// [`STATIC_ROOT_TOLERANCE`]: `first` the branch roots there [1/s], `dt`
/// the lattice step [s] (|z − 1| ≈ |λ| Δt).
pub(super) fn static_branches(first: &[c64], dt: f64) -> Vec<usize> {
    (0..first.len())
        .filter(|&b| first[b].im == 0.0 && (first[b].re * dt).abs() <= STATIC_ROOT_TOLERANCE)
        .collect()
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
                    kind: if la.re < 0.0 {
                        CrossingKind::Onset
                    } else {
                        CrossingKind::Offset
                    },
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
            below_range: true,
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
        below_range: false,
    }))
}

/// Speeds of a sweep: at least two, at most [`crate::case::MAX_GRID_VALUES`],
/// positive, increasing.
pub(super) fn check_speeds(speeds: &[f64]) -> Result<()> {
    if speeds.len() > crate::case::MAX_GRID_VALUES {
        return Err(Error::input(
            "flow.speeds",
            format!(
                "{} speeds; at most {}",
                speeds.len(),
                crate::case::MAX_GRID_VALUES
            ),
        ));
    }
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

/// The lowest instability: unstable below the range if a tracked branch is
/// unstable at the first speed or the system is divergent there, else the
/// lowest onset or divergence. The branches of an instability below the
/// range are those with Re λ > 0 at the first speed and, when divergent
/// there, those of `static_roots` (real roots at z = 1 to the rounding,
/// [`super::condensed::STATIC_ROOT_TOLERANCE`]).
fn critical_point(
    speeds: &[f64],
    history: &[Vec<c64>],
    flutter: &[FlutterPoint],
    divergence: Option<&Divergence>,
    static_roots: &[usize],
) -> Option<Critical> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let first = history.first().map(Vec::as_slice).unwrap_or_default();
    let below = divergence.is_some_and(|d| d.below_range);
    let unstable: Vec<usize> = (0..first.len())
        .filter(|&b| first[b].re > 0.0 || (below && static_roots.contains(&b)))
        .collect();
    if !unstable.is_empty() || below {
        return Some(Critical {
            speed: speeds[0],
            frequency_hz: unstable.first().map_or(0.0, |&b| first[b].im / two_pi),
            kind: InstabilityKind::UnstableBelowRange,
            branches: unstable,
            untracked: 0,
        });
    }
    let onset = flutter.iter().find(|f| f.kind == CrossingKind::Onset);
    let flutter_critical = onset.map(|f| Critical {
        speed: f.speed,
        frequency_hz: f.frequency_hz,
        kind: InstabilityKind::Flutter,
        branches: Vec::new(),
        untracked: 0,
    });
    let divergence_critical = divergence.map(|d| Critical {
        speed: d.speed,
        frequency_hz: 0.0,
        kind: InstabilityKind::Divergence,
        branches: Vec::new(),
        untracked: 0,
    });
    match (flutter_critical, divergence_critical) {
        (Some(f), Some(d)) => Some(if d.speed < f.speed { d } else { f }),
        (f, d) => f.or(d),
    }
}

/// The lowest instability of roots that no branch follows, where it lies
/// below every tracked one: the guard that keeps an untracked root from
/// making a later crossing look critical.
///
/// Let k* be the last grid speed up to which every tracked branch is
/// stable (Re λ < 0) and the system not divergent. `outside(u, k)` counts
/// the roots of the whole coupled map outside the unit circle at speed `u`
/// (k: the grid index whose branch roots may smooth the count). Nonzero at
/// the first speed: unstable below the range, with no branch. Nonzero at
/// k*: the onset is bracketed on the grid by bisection on the count, then
/// to `tolerance` [m/s] in speed, and reported at the bracket's stable end
/// (never above the crossing), with the frequency `frequency(u)` of the
/// least unstable root there. The count is taken as monotone between the
/// first speed and k*: an untracked root unstable only between two counted
/// speeds is not seen (docs/sweep.md).
pub(super) fn untracked_instability(
    speeds: &[f64],
    history: &[Vec<c64>],
    first_divergent: Option<usize>,
    tolerance: f64,
    outside: &mut dyn FnMut(f64, usize) -> Result<usize>,
    frequency: &mut dyn FnMut(f64) -> Result<f64>,
) -> Result<Option<Critical>> {
    let stable_at =
        |k: usize| history[k].iter().all(|l| l.re < 0.0) && first_divergent.is_none_or(|d| d > k);
    if !stable_at(0) {
        return Ok(None);
    }
    let last = (0..speeds.len())
        .take_while(|&k| stable_at(k))
        .last()
        .unwrap_or(0);
    let first_count = outside(speeds[0], 0)?;
    if first_count > 0 {
        return Ok(Some(Critical {
            speed: speeds[0],
            frequency_hz: frequency(speeds[0])?,
            kind: InstabilityKind::UnstableBelowRange,
            branches: Vec::new(),
            untracked: first_count,
        }));
    }
    if last == 0 || outside(speeds[last], last)? == 0 {
        return Ok(None);
    }
    let (mut lo, mut hi) = (0, last);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if outside(speeds[mid], mid)? > 0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let (mut a, mut b) = (speeds[lo], speeds[hi]);
    let mut count = outside(b, hi)?;
    while b - a > tolerance {
        let m = 0.5 * (a + b);
        let c = outside(m, lo)?;
        if c > 0 {
            (b, count) = (m, c);
        } else {
            a = m;
        }
    }
    Ok(Some(Critical {
        speed: a,
        frequency_hz: frequency(b)?,
        kind: InstabilityKind::Flutter,
        branches: Vec::new(),
        untracked: count,
    }))
}

/// The critical point of a sweep with the guard's: the untracked one where
/// it is lower (or below the range).
pub(super) fn lowest_critical(
    tracked: Option<Critical>,
    untracked: Option<Critical>,
) -> Option<Critical> {
    match (tracked, untracked) {
        (Some(t), Some(u)) if t.speed <= u.speed => Some(t),
        (t, None) => t,
        (_, u) => u,
    }
}

/// The number of roots of `roots` (all roots at one speed, Im ≥ 0) outside
/// the unit circle (Re λ > 0), a complex one with its conjugate.
pub(super) fn outside_count(roots: &Roots) -> usize {
    roots
        .lambda
        .iter()
        .zip(&roots.real)
        .filter(|(l, _)| l.re > 0.0)
        .map(|(_, &real)| if real { 1 } else { 2 })
        .sum()
}

/// The frequency [Hz] of the least unstable root (smallest Re λ > 0) of
/// `roots` (all roots at one speed, Im ≥ 0); 0 if none is unstable.
pub(super) fn least_unstable_frequency(roots: &Roots) -> f64 {
    roots
        .lambda
        .iter()
        .filter(|l| l.re > 0.0)
        .min_by(|a, b| a.re.total_cmp(&b.re))
        .map_or(0.0, |l| l.im / (2.0 * std::f64::consts::PI))
}

/// Assemble a sweep result: branches from the per-speed history of the
/// branch roots, flutter points sorted by speed, the critical point
/// (`static_roots`: the branches at z = 1 at the first speed, see
/// [`critical_point`]).
pub(super) fn finish(
    speeds: &[f64],
    history: &[Vec<c64>],
    mut flutter: Vec<FlutterPoint>,
    divergence: Option<Divergence>,
    static_roots: &[usize],
    evaluations: usize,
    solver: Solver,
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
            g: None,
            reduced_frequency: None,
        })
        .collect();
    flutter.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    let critical = critical_point(speeds, history, &flutter, divergence.as_ref(), static_roots);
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
        solver,
        method: super::Method::Eigen,
        pk: None,
        aero_order: 0,
        structure: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn onset(speed: f64) -> FlutterPoint {
        FlutterPoint {
            speed,
            frequency_hz: 3.0,
            branch: 0,
            kind: CrossingKind::Onset,
            error_estimate: 0.0,
        }
    }

    /// A branch unstable at the first speed makes the critical point
    /// "unstable below the range" even with a later onset; without one the
    /// lowest onset or divergence is critical.
    #[test]
    fn critical_point_sees_the_first_speed() {
        let speeds = [5.0, 6.0];
        let stable = vec![vec![c64::new(-1.0, 10.0), c64::new(-2.0, 30.0)]; 2];
        let mut unstable = stable.clone();
        unstable[0][1] = c64::new(0.5, 30.0);
        let later = [onset(5.5)];
        let c = critical_point(&speeds, &unstable, &later, None, &[]).unwrap();
        assert_eq!(c.kind, InstabilityKind::UnstableBelowRange);
        assert_eq!((c.speed, c.branches.clone()), (5.0, vec![1]));
        let c = critical_point(&speeds, &stable, &later, None, &[]).unwrap();
        assert_eq!((c.kind, c.speed), (InstabilityKind::Flutter, 5.5));
        let d = Divergence {
            speed: 5.2,
            error_estimate: 0.0,
            below_range: false,
        };
        let c = critical_point(&speeds, &stable, &later, Some(&d), &[]).unwrap();
        assert_eq!((c.kind, c.speed), (InstabilityKind::Divergence, 5.2));
        let d0 = Divergence {
            speed: 5.0,
            below_range: true,
            ..d
        };
        let c = critical_point(&speeds, &stable, &[], Some(&d0), &[]).unwrap();
        assert_eq!(c.kind, InstabilityKind::UnstableBelowRange);
        assert!(c.branches.is_empty());
        assert!(critical_point(&speeds, &stable, &[], None, &[]).is_none());
    }

    /// The guard for untracked roots, on a synthetic count: an untracked
    /// pair unstable from 6.3 m/s is bisected to the tolerance and reported
    /// at the stable end of its bracket, below a later tracked onset; one
    /// unstable at the first speed makes the sweep unstable below the
    /// range; with a tracked branch already unstable first, or no count
    /// up to the last stable grid speed, the guard stays silent.
    #[test]
    fn untracked_instability_is_bisected_below_the_tracked_one() {
        let speeds: Vec<f64> = (0..11).map(|k| 5.0 + k as f64).collect();
        let stable = vec![vec![c64::new(-1.0, 10.0)]; speeds.len()];
        let calls = std::cell::Cell::new(0);
        let onset = 6.3;
        let mut outside = |u: f64, _: usize| {
            calls.set(calls.get() + 1);
            Ok(if u > onset { 2 } else { 0 })
        };
        let c = untracked_instability(&speeds, &stable, None, 0.01, &mut outside, &mut |_| Ok(4.0))
            .unwrap()
            .unwrap();
        assert_eq!(c.kind, InstabilityKind::Flutter);
        assert!(c.speed <= onset && onset - c.speed <= 0.01, "{c:?}");
        assert_eq!((c.frequency_hz, c.untracked), (4.0, 2));
        assert!(calls.get() < 15, "{} counts", calls.get());
        let tracked = Critical {
            speed: 9.0,
            frequency_hz: 3.0,
            kind: InstabilityKind::Flutter,
            branches: Vec::new(),
            untracked: 0,
        };
        let low = lowest_critical(Some(tracked.clone()), Some(c.clone())).unwrap();
        assert_eq!(low, c);
        let first =
            untracked_instability(&speeds, &stable, None, 0.01, &mut |_, _| Ok(1), &mut |_| {
                Ok(0.0)
            })
            .unwrap()
            .unwrap();
        assert_eq!(
            (first.kind, first.speed, first.untracked),
            (InstabilityKind::UnstableBelowRange, 5.0, 1)
        );
        // A tracked branch unstable from 6 m/s: the count at 5 m/s (the last
        // stable grid speed) is zero, so the guard is silent.
        let mut later = stable.clone();
        for h in &mut later[1..] {
            h[0].re = 0.5;
        }
        let none =
            untracked_instability(&speeds, &later, None, 0.01, &mut outside, &mut |_| Ok(4.0))
                .unwrap();
        assert!(none.is_none());
        assert_eq!(lowest_critical(Some(tracked.clone()), None), Some(tracked));
        // Divergent at the first speed: silent too.
        let none = untracked_instability(
            &speeds,
            &stable,
            Some(0),
            0.01,
            &mut |_, _| Ok(1),
            &mut |_| Ok(0.0),
        )
        .unwrap();
        assert!(none.is_none());
    }

    /// The dense path's divergence test: an odd number of real roots with
    /// λ > 0, or a real root at z = 1 to the static-root tolerance of
    /// either sign (the fast path's rule); a complex root near λ = 0 or a
    /// real one farther from it does not count.
    #[test]
    fn divergent_counts_a_root_at_z_one() {
        let dt = 2e-3;
        let at = |l: &[c64]| Roots {
            speed: 5.0,
            dt,
            lambda: l.to_vec(),
            real: l.iter().map(|l| l.im == 0.0).collect(),
        };
        let stable = c64::new(-3.0, 60.0);
        assert!(!divergent(&at(&[stable, c64::new(-1e-6, 0.0)])));
        assert!(divergent(&at(&[stable, c64::new(1e-6, 0.0)])));
        assert!(divergent(&at(&[stable, c64::new(-1e-9, 0.0)])));
        assert!(!divergent(&at(&[
            stable,
            c64::new(1e-6, 0.0),
            c64::new(2e-6, 0.0)
        ])));
        assert!(!divergent(&at(&[c64::new(-1e-9, 1e-3)])));
        assert_eq!(static_branches(&[stable, c64::new(1e-9, 0.0)], dt), vec![1]);
    }
}
