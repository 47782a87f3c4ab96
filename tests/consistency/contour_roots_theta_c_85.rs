//! The fast path's local root search (Beyn's contour integral on the
//! condensed Eq. 20, `Condensed::contour_roots`) against the dense
//! full-order eigenvalues of the same map, where the fast sweep needs it:
//! the duke case at θ_C = 85° (Fig. 15's last angle), 5 m/s, with the air
//! density at 0.171875 of the case's — a point of the start-up homotopy at
//! which the first branch is a real root among the wake's real lag roots
//! and the continuation falls back to the nearest-first choice.
//!
//! - For discs around every structural root and around the first branch's
//!   region (λ ≈ −27.5 s⁻¹), each reaching past a few roots, every root
//!   found is a dense root (to 1e-7 relative) and the roots that carry
//!   the structure are there: the nearest dense root to each center.
//!   Not every dense root in a disc is found — the wake's last elements
//!   give clusters of real lag roots that are coupled to the structure
//!   only at the 1e-10 level (Hall's α = 0.99, one per strip), whose
//!   contour residues vanish in rounding.
//! - The nearest-first choice the continuation makes from these searches
//!   (`FastOrder::assign_near`) is the dense one, for predictions at the
//!   structural roots and at the first branch's region.
//!
//! The reference is foldwing's own dense full-order solve (Eq. 20).

use faer::c64;
use fw_core::aeroelastic::condensed::{Condensed, coupling};
use fw_core::aeroelastic::tracking::assign;
use fw_core::aeroelastic::{FastOrder, FullOrder, RootSource, Scheme, Solver, structural_roots};
use fw_core::case::Case;
use fw_core::pipeline;

#[test]
fn contour_roots_match_dense_eigenvalues() {
    let case = pipeline::case_with_value(&Case::duke(), "C.fold_angle", 85.0).unwrap();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let basis = pipeline::aero_basis(&case, &comps, Solver::Fast).unwrap();
    let model = pipeline::flutter_model(&case, &system, &basis).unwrap();
    let (speed, air, rho) = (5.0, 0.171875, case.flow.density);
    let full = FullOrder {
        lattice: model.lattice.get().unwrap(),
        structure: &model.structure,
        density: rho,
        scheme: Scheme::Exact,
    };
    let dense = full.roots_with_air(speed, air).unwrap().lambda;
    let exact = model.transfer.as_ref().unwrap();
    let c = coupling(exact, &model.structure, speed, rho * air, Scheme::Exact).unwrap();
    let t = Condensed::new(exact, c);
    let mut centers = structural_roots(&model.structure);
    centers.push(c64::new(-27.5, 0.0));
    let close = |a: c64, b: c64| (a - b).norm() <= 1e-7 * (b.norm() + 1.0);
    for &c in &centers {
        // A disc reaching 1.5 times as far as the fourth-nearest root.
        let mut d: Vec<(f64, c64)> = dense.iter().map(|l| ((l - c).norm(), *l)).collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        let radius = 1.5 * d[3].0;
        let found = t
            .contour_roots(c, radius)
            .unwrap()
            .expect("a few roots, not too many to separate");
        assert!(
            found.iter().any(|f| close(*f, d[0].1)),
            "disc {c} r {radius}: nearest dense root {} not found in {found:?}",
            d[0].1
        );
        for f in &found {
            assert!(
                dense.iter().any(|l| close(*f, *l)),
                "disc {c} r {radius}: {f} is not a dense root"
            );
        }
    }
    // The continuation's choice: predictions, the distance to the root
    // Newton finds from each (as at the deepest bisection level).
    let solver = FastOrder::new(exact, &model.lattice, &model.structure, rho, Scheme::Exact);
    let newton = solver.newton_roots(speed, air, &centers).unwrap();
    let within: Vec<f64> = newton
        .iter()
        .zip(&centers)
        .map(|(r, c)| (r.as_ref().expect("Newton from the prediction").lambda - c).norm())
        .collect();
    let (roots, pick) = solver
        .assign_near(speed, air, &centers, &within, true)
        .unwrap();
    let dense_roots = full.roots_with_air(speed, air).unwrap();
    let dense_pick = assign(&centers, &dense_roots).unwrap();
    for b in 0..centers.len() {
        let (a, e) = (roots.lambda[pick[b]], dense_roots.lambda[dense_pick[b]]);
        assert!(
            close(a, e),
            "prediction {}: local {a}, dense {e}",
            centers[b]
        );
    }
}
