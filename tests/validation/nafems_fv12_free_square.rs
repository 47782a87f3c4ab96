//! NAFEMS FV12, free thin square plate: three rigid-body modes, then the
//! natural frequencies [Hz] of modes 4–9, with a repeated pair (7, 8).
//!
//! Source (published): NAFEMS R0015, "Selected benchmarks for natural
//! frequency analysis" (1987), test FV12 (also NAFEMS "The Standard NAFEMS
//! Benchmarks" TNSB Rev. 3, 1990): 10 m × 10 m, t = 0.05 m, E = 200 GPa,
//! ν = 0.3, ρ = 8000 kg/m³, free; after the 3 rigid modes 1.622, 2.360,
//! 2.922, 4.233, 4.233, 7.416 Hz (as quoted in the Altair OptiStruct
//! verification problem OS-V: 0420 and the CATIA V5 test "free thin square
//! plate"). No accuracy is stated; the band used here is 1 %.
//!
//! Modes 4–6 agree with the independent Ritz solution of
//! `fw_tests::ritz_frequencies` to 0.03 %. The published 4.233 Hz (pair)
//! and 7.416 Hz lie 1.02 % and 0.82 % *above* the Ritz upper bound
//! (4.1902 and 7.3560 Hz), so no correct Kirchhoff solver can reach the
//! published pair within 1 %; for those the test checks the Ritz bound.

use fw_core::structure::{LanczosParams, PlateSpec, Support, plate_modes};
use fw_tests::*;

/// Published frequencies [Hz] of modes 4–9 (NAFEMS R0015 FV12).
const PUBLISHED: [f64; 6] = [1.622, 2.360, 2.922, 4.233, 4.233, 7.416];
/// No accuracy stated by the source; 1 % relative.
const TOLERANCE: f64 = 0.01;

fn plate() -> PlateSpec {
    PlateSpec {
        root_chord: 10.0,
        tip_chord: 10.0,
        span: 10.0,
        le_sweep: 0.0,
        thickness: 0.05,
        youngs_modulus: 200e9,
        poisson_ratio: 0.3,
        density: 8000.0,
        mesh: [30, 30],
        support: Support::Free,
    }
}

fn hz(omegas: &[f64]) -> Vec<f64> {
    omegas
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect()
}

/// At 30 × 30: exactly three rigid modes (labelled, ω = 0), then six
/// elastic ones each within 1 % of NAFEMS or — where the published value
/// lies more than 1 % above the independent Ritz upper bound (the pair
/// 7/8) — within 0.25 % of that bound; modes 4–6 must be within 1 % of the
/// published values themselves (observed −0.02 … +0.02 %).
#[test]
fn nafems_fv12_published_values_at_30x30() {
    let spec = plate();
    let modes = plate_modes(&spec, 6, &LanczosParams::default()).unwrap();
    assert_eq!(modes.rigid.iter().filter(|r| **r).count(), 3);
    assert!(modes.rigid[..3].iter().all(|r| *r));
    assert!(modes.omega[..3].iter().all(|w| *w == 0.0));
    let fe = hz(&modes.omega[3..]);
    let ritz = hz(&ritz_elastic_omegas(&spec, RITZ_DEGREE, 6));
    let verdicts = compare_with_published("NAFEMS FV12 [Hz]", &PUBLISHED, TOLERANCE, &fe, &ritz);
    assert!(!verdicts.contains(&Verdict::Fail), "{verdicts:?}");
    assert!(verdicts[..3].iter().all(|v| *v == Verdict::Published));
}

/// The repeated pair (modes 7, 8) comes out as two modes with equal
/// frequency (to 1e-8 relative) at 30 × 30, and mode 9 is distinct.
#[test]
fn nafems_fv12_repeated_pair_found() {
    let spec = plate();
    let modes = plate_modes(&spec, 6, &LanczosParams::default()).unwrap();
    let w = &modes.omega;
    assert!(
        ((w[6] - w[7]) / w[6]).abs() < 1e-8,
        "pair {} {}",
        w[6],
        w[7]
    );
    assert!((w[8] - w[7]) / w[7] > 0.5);
    assert!((w[6] - w[5]) / w[6] > 0.1);
}

/// At 30 × 30 the finite-element frequencies are within 0.25 % of the
/// independent Ritz solution (observed ≤ 0.03 %).
#[test]
fn nafems_fv12_matches_independent_ritz_at_30x30() {
    let spec = plate();
    assert_matches_ritz(&spec, 30, 6, 4);
}

/// Mesh refinement 8 → 16 → 32: the error against the independent Ritz
/// solution decreases monotonically for every elastic mode; observed order
/// (16 → 32) 1.96, 1.99, 1.99, 2.01, 2.01, 1.99 for modes 4–9, asserted
/// ≥ 1.5.
#[test]
fn nafems_fv12_converges_with_mesh_refinement() {
    let spec = plate();
    let reference = ritz_elastic_omegas(&spec, RITZ_DEGREE, 6);
    let c = convergence_study("NAFEMS FV12", &spec, &[8, 16, 32], &reference);
    assert_monotone_convergence(&c, 4, 1.5);
}
