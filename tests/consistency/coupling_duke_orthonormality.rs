//! Identities of the synthesis on the embedded duke case (issue 3, test c):
//! K_qq of Eq. (5) is symmetric, the system modes Π of Eq. (9) are
//! mass-orthonormal (Πᵀ M_qq Π = Πᵀ Π = I to 1e-10, M_qq = I for unit modal
//! mass component modes, Eq. 4), diagonalise K_qq (Πᵀ K Π = diag Ω²), and
//! satisfy the hinge constraints of Eq. (7) (C Π = 0), for the three fold
//! angles of the paper's Table 1 and both constraint forms. Exact
//! identities: tolerances scale with rounding.

#![allow(non_snake_case)]

use fw_core::case::Case;
use fw_core::coupling::{CouplingParams, HingeConstraint};
use fw_core::pipeline;

#[test]
fn duke_system_modes_are_symmetric_and_orthonormal() {
    let base = Case::duke();
    let comps = pipeline::component_modes(&base).unwrap();
    for theta_c in ["0", "30", "60"] {
        let case = base
            .with_overrides(&[("C.fold_angle".into(), theta_c.into())])
            .unwrap();
        for form in [HingeConstraint::Paper, HingeConstraint::Projected] {
            let p = CouplingParams {
                constraint: form,
                ..CouplingParams::default()
            };
            let s = pipeline::system_modes_with(&case, &comps, &p).unwrap();
            let (n, m) = (s.Pi.nrows(), s.Pi.ncols());
            assert_eq!(n, 10 + 13 + 13);
            assert_eq!(s.constraint_rank, 8);
            assert_eq!(m, n - 8);
            let K = &s.K_qq;
            let mut kmax = 0.0f64;
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(K[(i, j)], K[(j, i)], "K_qq not symmetric at ({i}, {j})");
                    kmax = kmax.max(K[(i, j)].abs());
                }
            }
            let mut cmax = 0.0f64;
            for i in 0..s.C.nrows() {
                for j in 0..n {
                    cmax = cmax.max(s.C[(i, j)].abs());
                }
            }
            for a in 0..m {
                for b in 0..m {
                    let (mut g, mut k) = (0.0, 0.0);
                    for i in 0..n {
                        g += s.Pi[(i, a)] * s.Pi[(i, b)];
                        for j in 0..n {
                            k += s.Pi[(i, a)] * K[(i, j)] * s.Pi[(j, b)];
                        }
                    }
                    let e = if a == b { 1.0 } else { 0.0 };
                    assert!(
                        (g - e).abs() < 1e-10,
                        "θ_C = {theta_c}, {form:?}: (ΠᵀΠ)[{a},{b}] = {g}"
                    );
                    let ek = if a == b { s.omega[a].powi(2) } else { 0.0 };
                    assert!(
                        (k - ek).abs() < 1e-10 * kmax,
                        "(ΠᵀKΠ)[{a},{b}] = {k} vs {ek}"
                    );
                }
                for r in 0..s.C.nrows() {
                    let c: f64 = (0..n).map(|i| s.C[(r, i)] * s.Pi[(i, a)]).sum();
                    assert!(c.abs() < 1e-12 * cmax, "(CΠ)[{r},{a}] = {c}");
                }
            }
            assert!(s.omega.windows(2).all(|w| w[0] <= w[1]));
        }
    }
}
