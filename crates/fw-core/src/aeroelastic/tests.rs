//! Unit tests of the aeroelastic stage on small synthetic operators.

use faer::{Mat, c64};

use super::condensed::{Condensed, coupling};
use super::dense::eigenvalues;
use super::tracking::continuous_roots;
use super::*;
use crate::aero::transfer::tests::delay_line_operator;
use crate::aero::{AeroOperator, LatticeMap, LatticeTransfer};

/// A small, well-conditioned synthetic lattice operator (n vortices, R modes).
fn synthetic(n: usize, R: usize, coupling: f64) -> AeroOperator {
    let h = |i: usize, j: usize, s: u64| {
        let x = ((i * 7919 + j * 104729) as u64 ^ s).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    AeroOperator {
        panel_length: 0.01,
        A: Mat::from_fn(n, n, |i, j| if i == j { 4.0 } else { 0.3 * h(i, j, 1) }),
        B: Mat::from_fn(n, n, |i, j| 0.4 * h(i, j, 2)),
        E_velocity: Mat::from_fn(n, R, |i, j| coupling * h(i, j, 3)),
        E_slope: Mat::from_fn(n, R, |i, j| coupling * h(i, j, 4)),
        F_next: Mat::from_fn(R, n, |i, j| coupling * h(i, j, 5)),
        F_prev: Mat::from_fn(R, n, |i, j| coupling * h(i, j, 6)),
        wake: None,
    }
}

fn structure() -> Structure {
    Structure {
        omega: vec![
            2.0 * std::f64::consts::PI * 5.0,
            2.0 * std::f64::consts::PI * 17.0,
        ],
        damping_ratio: 0.01,
    }
}

/// A small synthetic lattice map (12 vortices, 2 modes) and its structure
/// (the time march's unit tests).
pub(crate) fn small_lattice() -> (LatticeMap, Structure) {
    (
        LatticeMap::new(&synthetic(12, 2, 0.7)).unwrap(),
        structure(),
    )
}

/// The one-step map S has exactly the eigenvalues of the Eq. (20) pencil.
#[test]
fn transition_matches_pencil() {
    let op = synthetic(12, 2, 0.7);
    let pre = LatticeMap::new(&op).unwrap();
    let st = structure();
    for scheme in [Scheme::Exact, Scheme::Trapezoidal] {
        let S = transition(&pre, &st, 20.0, 1.2, scheme).unwrap();
        let mut zs = eigenvalues(&S, "S").unwrap();
        let p = pencil(&pre, &st, 20.0, 1.2, scheme).unwrap();
        // (z L + R) y = 0  ⇔  (−R) y = z L y
        let neg = -&p.rhs;
        let g = neg.generalized_eigen(&p.lhs).unwrap();
        let (a, b) = (g.S_a(), g.S_b());
        let mut zp: Vec<c64> = (0..a.dim()).map(|k| a[k] / b[k]).collect();
        let key =
            |v: &c64| (v.re * 1e6).round() as i64 * 1_000_000_000 + (v.im * 1e6).round() as i64;
        zs.sort_by_key(key);
        zp.sort_by_key(key);
        for (x, y) in zs.iter().zip(&zp) {
            assert!((x - y).norm() < 1e-8, "{x} vs {y}");
        }
    }
}

/// With no air (ρ = 0) the exact scheme reproduces the structural roots at
/// every speed, to solver precision.
#[test]
fn no_air_gives_exact_structural_roots() {
    let op = synthetic(10, 2, 0.5);
    let pre = LatticeMap::new(&op).unwrap();
    let st = structure();
    let src = FullOrder {
        lattice: &pre,
        structure: &st,
        density: 0.0,
        scheme: Scheme::Exact,
    };
    for u in [5.0, 17.0, 40.0] {
        let r = src.roots(u).unwrap();
        for s in structural_roots(&st) {
            let best = r
                .lambda
                .iter()
                .map(|l| (l - s).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-9 * s.norm(), "{u} m/s: {best}");
        }
    }
}

/// Tracking on a synthetic operator: the branches start at the structural
/// roots, the sweep is deterministic and every crossing is bracketed.
#[test]
fn sweep_tracks_and_refines() {
    let op = synthetic(16, 2, 3.0);
    let pre = LatticeMap::new(&op).unwrap();
    let st = structure();
    let speeds: Vec<f64> = (1..=40).map(|k| k as f64).collect();
    let res = sweep_full(
        &pre,
        &st,
        1.2,
        &speeds,
        Scheme::Exact,
        &TrackParams::default(),
        &|_| {},
    )
    .unwrap();
    assert_eq!(res.branches.len(), 2);
    for b in &res.branches {
        assert_eq!(b.damping.len(), speeds.len());
    }
    for f in &res.flutter {
        // Refined root's damping is zero to the bracket's resolution.
        let src = FullOrder {
            lattice: &pre,
            structure: &st,
            density: 1.2,
            scheme: Scheme::Exact,
        };
        let r = src.roots(f.speed).unwrap();
        let l = r
            .lambda
            .iter()
            .min_by(|a, b| {
                (a.im - 2.0 * std::f64::consts::PI * f.frequency_hz)
                    .abs()
                    .total_cmp(&(b.im - 2.0 * std::f64::consts::PI * f.frequency_hz).abs())
            })
            .unwrap();
        assert!(l.re.abs() < 0.05 * l.im.abs().max(1.0), "{f:?}: {l}");
    }
}

#[test]
fn unresolved_mode_is_an_input_error() {
    let st = Structure {
        omega: vec![2.0 * std::f64::consts::PI * 400.0],
        damping_ratio: 0.0,
    };
    let e = check_resolution(&st, 0.01, 5.0).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("flow.speeds[0]"));
}

/// The condensed 2R × 2R system of the fast path on a lattice-shaped
/// operator (delay-line wakes): Newton from a perturbed eigenvalue of the
/// dense full-order map S converges to that eigenvalue (the Schur
/// complement through the lattice transfer function is exact,
/// [`condensed`]), its right vector is a null vector of T, and the parity
/// of the real roots beyond z = 1 equals the sign test det T(1) < 0.
#[test]
fn condensed_roots_match_dense_map() {
    let map = LatticeMap::new(&delay_line_operator()).unwrap();
    let aero = LatticeTransfer::from_operator(&delay_line_operator()).unwrap();
    let st = structure();
    let (speed, rho) = (20.0, 1.2);
    let dt = map.dt(speed);
    let S = transition(&map, &st, speed, rho, Scheme::Exact).unwrap();
    let dense = continuous_roots(speed, &eigenvalues(&S, "S").unwrap(), dt);
    let t = Condensed::new(
        &aero,
        coupling(&aero, &st, speed, rho, Scheme::Exact).unwrap(),
    );
    let mut checked = 0;
    for l in structural_roots(&st) {
        // the dense root nearest the structural one
        let target = *dense
            .lambda
            .iter()
            .min_by(|a, b| (*a - l).norm().total_cmp(&(*b - l).norm()))
            .unwrap();
        let guess = target * c64::new(1.0 + 1e-3, 1e-3);
        let r = t.newton(guess).unwrap().expect("Newton converges");
        assert!(
            (r.lambda - target).norm() < 1e-8 * target.norm(),
            "{} vs {target}",
            r.lambda
        );
        // v is a null vector of T: |T v| ≪ |T|
        let z = (r.lambda * dt).exp();
        let (T, _) = t.t_and_derivative(z);
        let v = Mat::<c64>::from_fn(r.right.len(), 1, |i, _| r.right[i]);
        assert!((&T * &v).norm_l2() < 1e-8 * T.norm_l2());
        checked += 1;
    }
    assert_eq!(checked, 2);
    // Divergence parity against the dense roots, for several densities
    // (both outcomes must occur for the test to mean anything).
    let mut seen = [false, false];
    for rho in [0.0, 1.2, 40.0, 400.0, 4e3, 4e4, 4e5, 4e6, 4e7] {
        let S = transition(&map, &st, speed, rho, Scheme::Exact).unwrap();
        let z = eigenvalues(&S, "S").unwrap();
        let beyond = z
            .iter()
            .filter(|v| v.im.abs() <= 1e-10 * v.norm() && v.re > 1.0)
            .count();
        let c = coupling(&aero, &st, speed, rho, Scheme::Exact).unwrap();
        let d = Condensed::new(&aero, c).divergent().unwrap();
        assert_eq!(
            d,
            beyond % 2 == 1,
            "ρ = {rho}: {beyond} real roots beyond 1"
        );
        seen[usize::from(d)] = true;
    }
    assert!(seen[0] && seen[1], "{seen:?}");
}

/// The argument-principle count of roots outside the unit circle equals
/// the dense full-order map's count, over densities from none to far
/// beyond flutter (both zero and nonzero counts must occur), with and
/// without smoothing points, and whatever points inside are given.
#[test]
fn winding_count_matches_dense_map() {
    let map = LatticeMap::new(&delay_line_operator()).unwrap();
    let aero = LatticeTransfer::from_operator(&delay_line_operator()).unwrap();
    let st = structure();
    let speed = 20.0;
    let dt = map.dt(speed);
    let mut counts = Vec::new();
    for rho in [0.5, 1.2, 40.0, 400.0, 4e3, 4e4, 4e5] {
        let S = transition(&map, &st, speed, rho, Scheme::Exact).unwrap();
        let z = eigenvalues(&S, "S").unwrap();
        let outside = z.iter().filter(|v| v.norm() > 1.0).count();
        let t = Condensed::new(
            &aero,
            coupling(&aero, &st, speed, rho, Scheme::Exact).unwrap(),
        );
        let stable: Vec<c64> = continuous_roots(speed, &z, dt)
            .lambda
            .into_iter()
            .filter(|l| l.im >= 0.0 && l.re < 0.0)
            .take(4)
            .collect();
        for near in [&[][..], &stable[..], &[c64::new(-3.0, 40.0)][..]] {
            let n = t.roots_outside_unit_circle(near).unwrap();
            assert_eq!(n, Some(outside), "ρ = {rho}, near {near:?}");
        }
        counts.push(outside);
    }
    assert!(
        counts.contains(&0) && counts.iter().any(|&c| c > 0),
        "{counts:?}"
    );
}

/// Condensed systems at several speeds that share one scratch pool give
/// the roots and null vectors bit for bit of systems with scratch spaces
/// of their own, in either order of use; the pool keeps the spaces the
/// runs gave back (a consistency test of the reuse).
#[test]
fn shared_scratch_pool_changes_no_bit() {
    let aero = LatticeTransfer::from_operator(&delay_line_operator()).unwrap();
    let st = structure();
    let guesses: Vec<c64> = structural_roots(&st)
        .iter()
        .map(|l| l * c64::new(1.0 + 1e-3, 1e-3))
        .collect();
    let pool = super::condensed::WorkPool::default();
    let run = |speed: f64, shared: bool| {
        let c = coupling(&aero, &st, speed, 1.2, Scheme::Exact).unwrap();
        let t = if shared {
            Condensed::with_pool(&aero, c, &pool)
        } else {
            Condensed::new(&aero, c)
        };
        let roots = t.newton_all(&guesses).unwrap();
        let partner = t.neighbour(guesses[0], roots[0].as_ref().unwrap().lambda, 50.0);
        (
            roots
                .into_iter()
                .map(|r| {
                    let r = r.expect("Newton converges");
                    (r.lambda, r.right, r.iterations)
                })
                .collect::<Vec<_>>(),
            partner.unwrap(),
            t.divergent().unwrap(),
        )
    };
    let speeds = [12.0, 20.0, 31.0];
    let own: Vec<_> = speeds.iter().map(|&u| run(u, false)).collect();
    let shared: Vec<_> = speeds.iter().map(|&u| run(u, true)).collect();
    let reversed: Vec<_> = speeds.iter().rev().map(|&u| run(u, true)).collect();
    for (k, o) in own.iter().enumerate() {
        assert_eq!(*o, shared[k]);
        assert_eq!(*o, reversed[speeds.len() - 1 - k]);
    }
    assert!(pool.spare_count() >= 1);
}

/// A run stopped at an accuracy (the back-step of a heavily damped root)
/// ends within that accuracy of the root a full run finds, from guesses
/// near and far (a consistency test of the early stop).
#[test]
fn root_within_ends_near_the_full_root() {
    let aero = LatticeTransfer::from_operator(&delay_line_operator()).unwrap();
    let st = structure();
    let t = Condensed::new(
        &aero,
        coupling(&aero, &st, 20.0, 1.2, Scheme::Exact).unwrap(),
    );
    let mut checked = 0;
    for l in structural_roots(&st) {
        for off in [1e-6, 1e-4, 1e-2] {
            let guess = l * c64::new(1.0 + off, off);
            let Some(full) = t.newton(guess).unwrap() else {
                continue;
            };
            let accuracy = 1e-9 * (full.lambda.norm() + 1.0);
            let early = t.root_within(guess, accuracy).unwrap().expect("converges");
            assert!(
                (early - full.lambda).norm() <= accuracy,
                "{early} against {} (accuracy {accuracy:e})",
                full.lambda
            );
            checked += 1;
        }
    }
    assert!(checked >= 4, "only {checked} runs converged");
}
