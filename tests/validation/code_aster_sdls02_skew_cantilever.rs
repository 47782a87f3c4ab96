//! code_aster SDLS02: thin rhombic (skew) plate clamped along one side,
//! skew angle 30°, ν = 0.3: frequency parameters λ² of the first two modes,
//! f = λ² / (2π a²) · √(D/(ρh)).
//!
//! Source (published): code_aster validation manual V2.03.002 "SDLS02 —
//! Thin rhombus plate embedded at the edge", reference from the VPCS guide
//! sheet SDLS02/89 after M. V. Barton, "Vibration of rectangular and skew
//! cantilever plates", J. Appl. Mech. 18, 129–134 (1951):
//! λ₁² = 3.961, λ₂² = 10.19 for α = 30°, stated uncertainty < 2 % (the
//! manual adds that Barton's expansion was "limited and insufficient").
//! Geometry of SDLS02: A (0, 0), B (a, 0), C (a(1 + sin α), a cos α),
//! D (a sin α, a cos α), side AB clamped; a = 1 m, t = 0.01 m,
//! E = 210 GPa, ρ = 7800 kg/m³. In the component frame this is root chord =
//! tip chord = a, span = a cos α, leading-edge sweep Λ = α (side AD has
//! length a): exactly a `PlateSpec`.
//!
//! Finding: λ₁² meets the 2 % band (−0.85 % at 30 × 30). λ₂² does not and
//! cannot: the independent Ritz solution of `fw_tests::ritz_frequencies`
//! (an upper bound of the exact value) gives λ₂² ≤ 9.410, 7.7 % below
//! Barton's 10.19, so Barton's second value is in error by more than its
//! stated 2 %; the test checks λ₂² against the Ritz bound instead.

use fw_core::structure::{PlateSpec, Support};
use fw_tests::*;

/// Published λ² (code_aster SDLS02 / Barton 1951).
const PUBLISHED: [f64; 2] = [3.961, 10.19];
/// Stated uncertainty of the reference: < 2 %.
const TOLERANCE: f64 = 0.02;

fn plate() -> PlateSpec {
    let alpha = 30f64.to_radians();
    PlateSpec {
        root_chord: 1.0,
        tip_chord: 1.0,
        span: alpha.cos(),
        le_sweep: alpha,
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

/// The `PlateSpec` is the SDLS02 rhombus: corners A, B, C, D as in the
/// manual, all four sides of length a.
#[test]
fn code_aster_sdls02_geometry_is_the_rhombus() {
    let spec = plate();
    let mesh = fw_core::structure::PlateMesh::new(&spec).unwrap();
    let n = spec.mesh[0];
    let corner = |i, j| mesh.nodes[mesh.node_index(i, j)];
    let a = 1.0;
    let s = 30f64.to_radians().sin();
    let c = 30f64.to_radians().cos();
    let expect = [[0.0, 0.0], [a, 0.0], [a * (1.0 + s), a * c], [a * s, a * c]];
    let got = [corner(0, 0), corner(n, 0), corner(n, n), corner(0, n)];
    for (g, e) in got.iter().zip(&expect) {
        assert!(
            (g[0] - e[0]).abs() < 1e-12 && (g[1] - e[1]).abs() < 1e-12,
            "{g:?} vs {e:?}"
        );
    }
    for k in 0..4 {
        let (p, q) = (got[k], got[(k + 1) % 4]);
        assert!(
            ((p[0] - q[0]).hypot(p[1] - q[1]) - a).abs() < 1e-12,
            "side {k}"
        );
    }
}

/// At 30 × 30, λ₁² is within the stated 2 % of Barton's value; λ₂², whose
/// published value lies more than 2 % above the independent Ritz upper
/// bound, is within 0.25 % of that bound.
#[test]
fn code_aster_sdls02_published_values_at_30x30() {
    let spec = plate();
    let fe = lambda2(&spec, &fe_elastic_omegas(&spec, 30, 2));
    let ritz = lambda2(&spec, &ritz_elastic_omegas(&spec, RITZ_DEGREE, 2));
    let verdicts = compare_with_published("SDLS02 λ²", &PUBLISHED, TOLERANCE, &fe, &ritz);
    assert_eq!(verdicts[0], Verdict::Published);
    assert!(!verdicts.contains(&Verdict::Fail), "{verdicts:?}");
}

/// At 30 × 30 the first four λ² are within 0.25 % of the independent Ritz
/// solution and below it (the Ritz value is an upper bound; the FE
/// sequence rises towards it).
#[test]
fn code_aster_sdls02_matches_independent_ritz_at_30x30() {
    let spec = plate();
    let fe = lambda2(&spec, &fe_elastic_omegas(&spec, 30, 4));
    let ritz = lambda2(&spec, &ritz_elastic_omegas(&spec, RITZ_DEGREE, 4));
    for (k, (f, r)) in fe.iter().zip(&ritz).enumerate() {
        let e = (f - r) / r;
        println!(
            "mode {}: FE {f:.5}, Ritz {r:.5}, {:+.3} %",
            k + 1,
            100.0 * e
        );
        assert!(e.abs() <= RITZ_TOLERANCE, "mode {}: {e:e}", k + 1);
        assert!(f < r, "mode {}", k + 1);
    }
}

/// Mesh refinement 8 → 16 → 32: each λ² rises monotonically towards the
/// Ritz upper bound (so its error against the bound decreases
/// monotonically). The Ritz bound itself converges only algebraically here
/// (obtuse clamped–free corner), so the order is measured without a
/// reference, by Richardson from the three meshes: 2.32, 1.79, 1.95, 1.94
/// for modes 1–4; asserted ≥ 1.5.
#[test]
fn code_aster_sdls02_converges_with_mesh_refinement() {
    let spec = plate();
    let reference = ritz_elastic_omegas(&spec, RITZ_DEGREE, 4);
    let c = convergence_study("SDLS02", &spec, &[8, 16, 32], &reference);
    for (mode, &bound) in reference.iter().enumerate() {
        for m in 1..c.meshes.len() {
            assert!(
                c.values[m][mode] > c.values[m - 1][mode],
                "mode {}",
                mode + 1
            );
            assert!(
                c.errors[m][mode] < c.errors[m - 1][mode],
                "mode {}",
                mode + 1
            );
        }
        assert!(c.values[2][mode] < bound);
        let p = c.richardson_rates[mode];
        assert!(p >= 1.5, "mode {}: Richardson order {p}", mode + 1);
    }
}
