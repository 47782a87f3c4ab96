//! Square cantilever plate (C-F-F-F), ν = 0.3: frequency parameters
//! λ² = ω a² √(ρh/D) of the first six modes.
//!
//! Source (published): A. W. Leissa, "The free vibration of rectangular
//! plates", J. Sound Vib. 31(3), 257–293 (1973), square C-F-F-F plate,
//! 36-term Ritz solution with beam functions; the same values are the
//! reference of code_aster validation test SDLS01 (V2.03.001, attributed to
//! M. V. Barton, J. Appl. Mech. 18, 129–134, 1951):
//! 3.492, 8.525, 21.43, 27.33, 31.11, 54.44.
//! Neither source states an accuracy (code_aster: "semi-analytical
//! solution"); the band used here is 1 %. A Ritz solution is an upper bound
//! of the exact Kirchhoff value; the independent Ritz solution of
//! `fw_tests::ritz_frequencies` (polynomial basis, degree 20) lies
//! 0.22–0.69 % below Leissa's 36-term values, i.e. these published values are
//! that much too high, and the DKQ finite elements converge to the
//! independent solution.
//!
//! Plate: a = 1 m, h = 0.01 m, E = 210 GPa, ρ = 7800 kg/m³ (any thin plate:
//! λ² is non-dimensional), clamped along η = 0, frame ζ streamwise, η
//! spanwise.

use fw_core::structure::{PlateSpec, Support};
use fw_tests::*;

/// Published λ² (Leissa 1973; code_aster SDLS01).
const PUBLISHED: [f64; 6] = [3.492, 8.525, 21.43, 27.33, 31.11, 54.44];
/// No accuracy stated by the source; 1 % relative.
const TOLERANCE: f64 = 0.01;

fn plate() -> PlateSpec {
    PlateSpec {
        root_chord: 1.0,
        tip_chord: 1.0,
        span: 1.0,
        le_sweep: 0.0,
        thickness: 0.01,
        youngs_modulus: 210e9,
        poisson_ratio: 0.3,
        density: 7800.0,
        mesh: [30, 30],
        support: Support::Clamped,
    }
}

fn lambda2(spec: &PlateSpec, omegas: &[f64]) -> Vec<f64> {
    omegas
        .iter()
        .map(|&w| frequency_parameter(spec, w, 1.0))
        .collect()
}

/// At the default 30 × 30 mesh every λ² is within 1 % of Leissa's value
/// (errors −0.2 … −0.7 %), or — where the published value lies more than
/// 1 % above the independent Ritz upper bound — within 0.25 % of that bound.
#[test]
fn leissa_square_cantilever_published_values_at_30x30() {
    let spec = plate();
    let fe = lambda2(&spec, &fe_elastic_omegas(&spec, 30, 6));
    let ritz = lambda2(&spec, &ritz_elastic_omegas(&spec, RITZ_DEGREE, 6));
    let verdicts = compare_with_published("Leissa CFFF λ²", &PUBLISHED, TOLERANCE, &fe, &ritz);
    assert!(!verdicts.contains(&Verdict::Fail), "{verdicts:?}");
    // Leissa's 36-term Ritz values are upper bounds: none lies below the
    // converged independent solution.
    for (p, r) in PUBLISHED.iter().zip(&ritz) {
        assert!(
            *p >= r * (1.0 - 1e-4),
            "published {p} below the Ritz bound {r}"
        );
    }
}

/// At 30 × 30 the finite-element λ² are within 0.25 % of the independent
/// Ritz solution (observed 0.006 … 0.13 %).
#[test]
fn leissa_square_cantilever_matches_independent_ritz_at_30x30() {
    let spec = plate();
    let fe = lambda2(&spec, &fe_elastic_omegas(&spec, 30, 6));
    let ritz = lambda2(&spec, &ritz_elastic_omegas(&spec, RITZ_DEGREE, 6));
    for (k, (f, r)) in fe.iter().zip(&ritz).enumerate() {
        let e = (f - r) / r;
        println!(
            "mode {}: FE {f:.5}, Ritz {r:.5}, {:+.3} %",
            k + 1,
            100.0 * e
        );
        assert!(e.abs() <= RITZ_TOLERANCE, "mode {}: {e:e}", k + 1);
    }
}

/// Mesh refinement 8 → 16 → 32 elements per side: the error against the
/// independent Ritz solution decreases monotonically for every mode, with
/// observed order (16 → 32) 1.62, 1.77, 2.20, 1.97, 1.86, 1.95 for modes
/// 1–6 (mode 1 is limited by the clamped–free corner singularity); asserted
/// ≥ 1.5.
#[test]
fn leissa_square_cantilever_converges_with_mesh_refinement() {
    let spec = plate();
    let reference = ritz_elastic_omegas(&spec, RITZ_DEGREE, 6);
    let c = convergence_study("Leissa CFFF", &spec, &[8, 16, 32], &reference);
    assert_monotone_convergence(&c, 1, 1.5);
}
