//! Tapered, swept cantilever plate: the planform and material of the Duke
//! folding wing's component B (Tang & Dowell 2008; root chord 24.384 cm,
//! tip chord 10.16 cm, span 17.78 cm, leading-edge sweep 38.66°, aluminium
//! 0.254 mm, see docs/duke.md), clamped at its root: the first six
//! natural frequencies.
//!
//! Reference: NOT a published table. No trustworthy published table of
//! tapered-and-swept cantilever plate frequencies with a tip chord > 0
//! could be retrieved for this validation: the trapezoidal-plate
//! literature found (Srinivasan & Babu, integral equations; Laura et al.,
//! Ritz; Civalek & Gürses, discrete singular convolution; El-Sayad & Ghazy
//! 2012, Mindlin pb-2 Ritz) is cited second-hand, without its tables.
//! The reference is therefore the independent Ritz solution of
//! `fw_tests::ritz_frequencies` (polynomial basis on the mapped trapezoid,
//! degree 20: a conforming upper bound, changes < 2e-5 relative from
//! degree 16 to 20). It shares no code with the finite elements.

use fw_core::case::Case;
use fw_core::structure::{PlateSpec, Support};
use fw_tests::*;

fn plate() -> PlateSpec {
    PlateSpec {
        support: Support::Clamped,
        ..Case::duke().plate_spec(1)
    }
}

/// At the default 30 × 30 mesh the six frequencies are within 0.25 % of the
/// independent Ritz upper bound (observed −0.017 … −0.175 %).
#[test]
fn duke_b_planform_cantilever_matches_independent_ritz_at_30x30() {
    let spec = plate();
    assert_eq!(spec.mesh, [30, 30]);
    assert_matches_ritz(&spec, 30, 6, 1);
}

/// Mesh refinement 8 → 16 → 32: the error against the Ritz reference
/// decreases monotonically for every mode; observed order (16 → 32) 1.96,
/// 1.92, 1.83, 1.95, 1.95, 1.95 for modes 1–6, asserted ≥ 1.5.
#[test]
fn duke_b_planform_cantilever_converges_with_mesh_refinement() {
    let spec = plate();
    let reference = ritz_elastic_omegas(&spec, RITZ_DEGREE, 6);
    let c = convergence_study("Duke B planform, clamped", &spec, &[8, 16, 32], &reference);
    assert_monotone_convergence(&c, 1, 1.5);
}
