//! NAFEMS FV16, cantilevered thin square plate: natural frequencies [Hz] of
//! the first six modes.
//!
//! Source (published): NAFEMS R0015, "Selected benchmarks for natural
//! frequency analysis" (Abbassian, Dawswell & Knowles, 1987), test FV16:
//! 10 m × 10 m, t = 0.05 m, E = 200 GPa, ν = 0.3, ρ = 8000 kg/m³, clamped
//! along one edge; reference 0.421, 1.029, 2.582, 3.306, 3.753, 6.555 Hz (as
//! quoted e.g. in the Altair OptiStruct verification problem OS-V: 0430).
//! No accuracy is stated; the band used here is 1 %. The origin of the
//! values is not given in the quoted material (they are close to, but not
//! equal to, Leissa's 1973 λ²). The independent Ritz solution of
//! `fw_tests::ritz_frequencies` — an upper bound of the exact Kirchhoff
//! value — lies 0.47–0.95 % below them, so they overestimate the Kirchhoff
//! frequencies by that much; the DKQ finite elements converge to the Ritz
//! solution.
//!
//! Frame: clamped edge η = 0, ζ along it.

use fw_core::structure::{PlateSpec, Support};
use fw_tests::*;

/// Published frequencies [Hz] (NAFEMS R0015 FV16).
const PUBLISHED: [f64; 6] = [0.421, 1.029, 2.582, 3.306, 3.753, 6.555];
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
        support: Support::Clamped,
    }
}

fn hz(omegas: &[f64]) -> Vec<f64> {
    omegas
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect()
}

/// At the default 30 × 30 mesh every frequency is within 1 % of NAFEMS
/// (errors −0.49 … −0.97 %), or — where the published value lies more than
/// 1 % above the independent Ritz upper bound — within 0.25 % of that bound.
#[test]
fn nafems_fv16_published_values_at_30x30() {
    let spec = plate();
    let fe = hz(&fe_elastic_omegas(&spec, 30, 6));
    let ritz = hz(&ritz_elastic_omegas(&spec, RITZ_DEGREE, 6));
    let verdicts = compare_with_published("NAFEMS FV16 [Hz]", &PUBLISHED, TOLERANCE, &fe, &ritz);
    assert!(!verdicts.contains(&Verdict::Fail), "{verdicts:?}");
}

/// At 30 × 30 the finite-element frequencies are within 0.25 % of the
/// independent Ritz solution.
#[test]
fn nafems_fv16_matches_independent_ritz_at_30x30() {
    let spec = plate();
    assert_matches_ritz(&spec, 30, 6, 1);
}

/// Mesh refinement 8 → 16 → 32: the error against the independent Ritz
/// solution decreases monotonically for every mode; observed order
/// (16 → 32) 1.62, 1.77, 2.20, 1.97, 1.86, 1.95, asserted ≥ 1.5.
#[test]
fn nafems_fv16_converges_with_mesh_refinement() {
    let spec = plate();
    let reference = ritz_elastic_omegas(&spec, RITZ_DEGREE, 6);
    let c = convergence_study("NAFEMS FV16", &spec, &[8, 16, 32], &reference);
    assert_monotone_convergence(&c, 1, 1.5);
}
