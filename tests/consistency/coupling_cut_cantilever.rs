//! Consistency of the component mode synthesis (issue 3, test a): a
//! cantilever plate cut in two along a line parallel to the root and
//! rejoined at zero fold angle by attachment points at every mesh node of
//! the cut, with very stiff torsional springs, converges to the uncut plate
//! computed directly by the structure stage.
//!
//! Source of the method: Tang & Dowell 2008, Eqs. (3)–(9) (free-interface
//! component modes, springs on the relative slope ∂w/∂η, displacement
//! constraints of Eq. 7 by Lagrange multipliers). The reference is the same
//! finite-element plate uncut (regression at this mesh, not a published
//! value): aluminium 100 mm × 200 mm × 1 mm, clamped root, mesh 4 × 8; the
//! halves are 4 × 4 each, so their nodes coincide with the uncut mesh; 5
//! attachment points at the cut nodes, K = 10⁴ N m/rad each (saturated:
//! 10³ and 10⁵ give the same errors to two digits).
//!
//! Relative error of the first six system frequencies against the uncut
//! plate, against N = elastic modes kept per component (the free half has 3
//! rigid-body modes on top; the clamped half has 60 dofs, so N = 60 is its
//! complete basis), measured with this file:
//!
//! | N | f₁ | f₂ | f₃ | f₄ | f₅ | f₆ |
//! |---|---|---|---|---|---|---|
//! | 10 | 3.9e-2 | 3.0e-2 | 1.7e-1 | 7.1e-2 | 1.0e-1 | 4.0e-2 |
//! | 20 | 2.3e-2 | 1.1e-2 | 1.1e-1 | 3.3e-2 | 6.0e-3 | 1.8e-2 |
//! | 30 | 1.8e-2 | 5.8e-3 | 8.5e-2 | 2.3e-2 | 3.6e-3 | 1.1e-2 |
//! | 40 | 1.3e-2 | 3.2e-3 | 6.2e-2 | 1.5e-2 | 1.6e-3 | 7.1e-3 |
//! | 50 | 9.4e-3 | 1.9e-3 | 4.3e-2 | 1.1e-2 | 1.1e-3 | 4.0e-3 |
//! | 60 | 2.6e-3 | 9.7e-4 | 1.3e-2 | 1.6e-3 | 3.7e-4 | 2.0e-3 |
//!
//! (uncut: 21.03, 88.95, 131.5, 289.6, 370.9, 555.0 Hz.) The convergence is
//! slow and from above, as expected of free-interface component modes
//! without residual flexibility (Craig & Chang 1977): the interface moment
//! and shear are represented only through the modes' tails, and the
//! torsion-dominated f₃ converges slowest. At the paper's N = 10 a cut
//! costs 4–17 %; so the duke results carry a truncation error of the same
//! kind (docs/validation.md quantifies it).
//!
//! Asserted: (1) the Rayleigh–Ritz property — every frequency is
//! non-increasing as N grows (the bases are nested, the constraints fixed);
//! (2) the errors at N = 60 are below 0.5 % for f₁, f₂, f₄, f₅, f₆ and below
//! 2 % for f₃, and each error at N = 60 is at most half of that at N = 20;
//! (3) all errors are positive (the rejoined plate is a constrained Ritz
//! model of the same plate), i.e. the comparison is not passing by a
//! cancellation.

use fw_core::case::Case;
use fw_core::pipeline;

const MATERIAL: &str = r#"
[materials.al]
youngs_modulus = 69e9
poisson_ratio = 0.33
density = 2700.0
"#;

fn uncut() -> Case {
    Case::from_toml_str(&format!(
        r#"
[modes]
component_modes = 8
{MATERIAL}
[[components]]
name = "P"
material = "al"
thickness = 1e-3
root_chord = 0.1
tip_chord = 0.1
span = 0.2
mesh = [4, 8]
"#
    ))
    .unwrap()
}

/// The paper's formulation (free-interface modes, points, Eq. 7), pinned by
/// the case keys: new cases default to the converged formulation
/// (tests/consistency/split_plate.rs covers that one).
fn cut(n: usize) -> Case {
    Case::from_toml_str(&format!(
        r#"
[modes]
component_modes = {n}
synthesis = "free_interface"
{MATERIAL}
[[components]]
name = "inner"
material = "al"
thickness = 1e-3
root_chord = 0.1
tip_chord = 0.1
span = 0.1
mesh = [4, 4]
[[components]]
name = "outer"
material = "al"
thickness = 1e-3
root_chord = 0.1
tip_chord = 0.1
span = 0.1
mesh = [4, 4]
fold_angle = 0.0
hinge = {{ stiffness = 1e4, points = [0.0, 0.025, 0.05, 0.075, 0.1], pad_width = 0.0, kinematics = "vertical" }}
"#
    ))
    .unwrap()
}

#[test]
fn cut_and_rejoined_cantilever_converges_to_the_uncut_plate() {
    let reference = pipeline::component_modes(&uncut()).unwrap()[0].frequencies_hz();
    let ns = [10, 20, 30, 40, 50, 60];
    let mut errors: Vec<Vec<f64>> = Vec::new();
    let mut previous: Option<Vec<f64>> = None;
    for &n in &ns {
        let case = cut(n);
        let comps = pipeline::component_modes(&case).unwrap();
        let sys = pipeline::system_modes(&case, &comps).unwrap();
        assert_eq!(sys.n_mechanisms(), 0);
        let f = sys.frequencies_hz();
        if let Some(p) = &previous {
            for i in 0..6 {
                assert!(
                    f[i] <= p[i] * (1.0 + 1e-10),
                    "Ritz property violated at N = {n}, mode {}: {} > {}",
                    i + 1,
                    f[i],
                    p[i]
                );
            }
        }
        let e: Vec<f64> = (0..6)
            .map(|i| (f[i] - reference[i]) / reference[i])
            .collect();
        println!(
            "N = {n:2}: {}",
            e.iter()
                .map(|x| format!("{x:.1e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        assert!(e.iter().all(|&x| x > 0.0), "N = {n}: {e:?}");
        errors.push(e);
        previous = Some(f);
    }
    let last = errors.last().unwrap();
    let at20 = &errors[1];
    for i in 0..6 {
        let tol = if i == 2 { 2e-2 } else { 5e-3 };
        assert!(last[i] < tol, "mode {}: error {} at N = 60", i + 1, last[i]);
        assert!(
            last[i] <= 0.5 * at20[i],
            "mode {}: {} at N = 60 vs {} at N = 20",
            i + 1,
            last[i],
            at20[i]
        );
    }
}
