//! The fast path against the dense full-order path: on the duke case and a
//! hump-mode configuration (θ_C = 30°, docs/flutter_validation.md) at the
//! duke lattice, and at large fold angles (θ_B = 70°, the paper's Fig. 14
//! configuration, θ_B = 85° and θ_C = 85°, Figs. 13 and 15's last angles)
//! on the duke lattice at twice its element size ([`COARSE`]: a quarter
//! of the lattice states, the same continuation, local-search and
//! divergence paths at a tenth of the dense reference's cost), the
//! critical flutter and divergence speeds equal the dense full-order
//! sweep's to 0.01 m/s, every flutter point's error estimate covers its
//! actual difference, and the branch roots agree to 1e-8
//! (|λ_fast − λ_full| / |λ_full| at every grid speed): the fast path
//! (Newton continuation on the full-order lattice through its transfer
//! function) has no model error, only Newton and eigen-solver rounding
//! (≈ 1e-12 seen).
//!
//! Validation tier (`#[ignore = "validation tier"]`): the dense reference
//! sweeps take minutes.
//!
//! The reference is foldwing's own dense full-order sweep (the paper's
//! per-speed eigenproblem of Eq. 20), not a published value.

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline::{self, FlutterModel};
use fw_core::report::{CrossingKind, InstabilityKind, SweepResult};

/// The duke lattice at twice its element size (Δx = 2.032 cm, the wakes
/// as long in metres): 4 × fewer lattice states than the duke case.
const COARSE: [(&str, &str); 4] = [
    ("lattice.panel_length", "0.02032"),
    ("A.wake_panels", "30"),
    ("B.wake_panels", "24"),
    ("C.wake_panels", "15"),
];

/// `overrides` on top of [`COARSE`].
fn coarse<'a>(overrides: &[(&'a str, &'a str)]) -> Vec<(&'a str, &'a str)> {
    COARSE.iter().chain(overrides).copied().collect()
}

fn both(solver: Solver, overrides: &[(&str, &str)], speeds: &[f64]) -> (SweepResult, SweepResult) {
    let (mut model, rho) = model(solver, overrides);
    sweep_both(&mut model, rho, speeds)
}

/// The flutter model of the duke case with `overrides`, and the air density.
fn model(solver: Solver, overrides: &[(&str, &str)]) -> (FlutterModel, f64) {
    let ov: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let case = Case::duke().with_overrides(&ov).unwrap();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let basis = pipeline::aero_basis(&case, &comps, solver).unwrap();
    let model = pipeline::flutter_model(&case, &system, &basis).unwrap();
    (model, case.flow.density)
}

/// The fast sweep of `model` and the full-order sweep of the same model.
fn sweep_both(model: &mut FlutterModel, rho: f64, speeds: &[f64]) -> (SweepResult, SweepResult) {
    let fast = pipeline::sweep_model(model, rho, speeds, Scheme::Exact, &|_| {}).unwrap();
    let transfer = model.transfer.take();
    let full = pipeline::sweep_model(model, rho, speeds, Scheme::Exact, &|_| {}).unwrap();
    model.transfer = transfer;
    (fast, full)
}

fn assert_agree(name: &str, fast: &SweepResult, full: &SweepResult, branch_tol: f64) {
    assert_points_agree(name, fast, full);
    assert_branches_agree(name, fast, full, branch_tol);
}

/// Flutter points, divergence and critical speed.
fn assert_points_agree(name: &str, fast: &SweepResult, full: &SweepResult) {
    assert_eq!(fast.solver, Solver::Fast);
    assert_eq!(full.solver, Solver::Full);
    assert_eq!(
        fast.flutter.len(),
        full.flutter.len(),
        "{name}: flutter points {:?} vs {:?}",
        fast.flutter,
        full.flutter
    );
    for (a, b) in fast.flutter.iter().zip(&full.flutter) {
        let d = (a.speed - b.speed).abs();
        eprintln!(
            "{name}: branch {} {} fast {:.4} full {:.4} m/s (|Δ| {d:.1e}, estimate {:.1e}), {:.3} vs {:.3} Hz",
            a.branch, a.kind, a.speed, b.speed, a.error_estimate, a.frequency_hz, b.frequency_hz
        );
        assert_eq!((a.branch, &a.kind), (b.branch, &b.kind), "{name}");
        assert!(d <= 0.01, "{name}: {a:?} vs {b:?}");
        // The estimate measures the distance to the full-order zero; the
        // full sweep's own point is within its 0.005 m/s bracket of it.
        assert!(
            d <= a.error_estimate + 0.005,
            "{name}: estimate {a:?} vs {b:?}"
        );
    }
    match (&fast.divergence, &full.divergence) {
        (None, None) => {}
        (Some(a), Some(b)) => assert!((a.speed - b.speed).abs() <= 0.01, "{name}: {a:?} {b:?}"),
        other => panic!("{name}: divergence {other:?}"),
    }
    match (&fast.critical, &full.critical) {
        (None, None) => {}
        (Some(a), Some(b)) => {
            assert_eq!(a.kind, b.kind);
            assert!((a.speed - b.speed).abs() <= 0.01, "{name}: {a:?} {b:?}");
        }
        other => panic!("{name}: critical {other:?}"),
    }
}

/// Every branch root at every grid speed, relative.
fn assert_branches_agree(name: &str, fast: &SweepResult, full: &SweepResult, branch_tol: f64) {
    let mut worst = (0.0f64, 0, 0.0);
    for (bf, bb) in fast.branches.iter().zip(&full.branches) {
        for k in 0..fast.speeds.len() {
            let w = 2.0 * std::f64::consts::PI;
            let (gf, ff) = (bf.damping[k], w * bf.frequency_hz[k]);
            let (gb, fb) = (bb.damping[k], w * bb.frequency_hz[k]);
            let rel = ((gf - gb).powi(2) + (ff - fb).powi(2)).sqrt() / (gb * gb + fb * fb).sqrt();
            if rel > worst.0 {
                worst = (rel, bf.mode, fast.speeds[k]);
            }
        }
    }
    eprintln!(
        "{name}: worst branch root difference {:.2e} (branch {}, {} m/s)",
        worst.0, worst.1, worst.2
    );
    assert!(worst.0 <= branch_tol, "{name}: {worst:?}");
}

#[test]
#[ignore = "validation tier"]
fn fast_matches_full_duke() {
    let speeds: Vec<f64> = (0..=35).map(|k| 5.0 + k as f64).collect();
    let (fast, full) = both(Solver::Fast, &[], &speeds);
    assert!(fast.critical.is_some());
    assert_agree("duke", &fast, &full, 1e-8);
}

#[test]
#[ignore = "validation tier"]
fn fast_matches_full_hump_theta_c_30() {
    let speeds: Vec<f64> = (0..=20).map(|k| 30.0 + 0.5 * k as f64).collect();
    let (fast, full) = both(Solver::Fast, &[("C.fold_angle", "30.0")], &speeds);
    assert!(
        fast.flutter.iter().any(|f| f.kind == CrossingKind::Offset),
        "{:?}",
        fast.flutter
    );
    assert_agree("theta_C = 30", &fast, &full, 1e-8);
}

#[test]
#[ignore = "validation tier"]
fn fast_matches_full_large_fold_theta_b_70() {
    let speeds: Vec<f64> = (0..=35).map(|k| 5.0 + k as f64).collect();
    let (fast, full) = both(Solver::Fast, &coarse(&[("B.fold_angle", "70.0")]), &speeds);
    assert_agree("theta_B = 70", &fast, &full, 1e-8);
}

/// Fig. 13's last angle.
#[test]
#[ignore = "validation tier"]
fn fast_matches_full_large_fold_theta_b_85() {
    let speeds: Vec<f64> = (0..=35).map(|k| 5.0 + k as f64).collect();
    let (fast, full) = both(Solver::Fast, &coarse(&[("B.fold_angle", "85.0")]), &speeds);
    assert_agree("theta_B = 85", &fast, &full, 1e-8);
}

/// Fig. 15's last angle: unstable from the first speed on (an unstable
/// branch, and two real roots beyond z = 1 — an even number, so no root
/// has crossed z = 1 and neither path calls it a divergence). The flutter
/// points, the divergence and the critical point are compared; the branch
/// roots are not: the first branch is a heavily damped real root among the
/// wake's real lag roots, whose labelling on a 1 m/s grid can differ
/// between the paths (docs/sweep.md, "A caveat on heavily damped
/// branches"; the roots themselves are the same).
#[test]
#[ignore = "validation tier"]
fn fast_matches_full_unstable_theta_c_85() {
    let speeds: Vec<f64> = (0..=35).map(|k| 5.0 + k as f64).collect();
    let (fast, full) = both(Solver::Fast, &coarse(&[("C.fold_angle", "85.0")]), &speeds);
    for r in [&fast, &full] {
        let c = r.critical.as_ref().expect("critical");
        assert_eq!(c.kind, InstabilityKind::UnstableBelowRange, "{c:?}");
        assert!(r.divergence.is_none(), "{:?}", r.divergence);
    }
    assert_eq!(fast.critical, full.critical);
    assert_points_agree("theta_C = 85", &fast, &full);
}
