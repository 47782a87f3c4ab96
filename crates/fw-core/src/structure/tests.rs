//! Unit tests of the structure stage (validation against published cases
//! lives in tests/validation/ and tests/consistency/).
//!
//! Element identities (symmetry, rank, rigid-body null space, the
//! constant-curvature patch test, exact mass of linear fields), plate-level
//! identities (rigid modes of a free plate, M-orthonormality, residuals),
//! mode evaluation (nodal values, slopes against finite differences), input
//! errors, and the sparse eigensolver against the dense reference. Frame:
//! ζ streamwise, η spanwise, ξ normal; SI units.

// Index loops mirror the matrix algebra of the identities being checked.
#![allow(clippy::needless_range_loop)]

use faer::{Mat, Side};

use super::eigen::{
    Pencil, Rng, ShiftInvert, abs_norm_bound, dense_eigenvalues, dot, mass_norm_bound,
    ritz_vectors, shifted_lower, spmv,
};
use super::element::{NDOF, Quad, acm_mass, acm_shape, dkq_stiffness};
use super::mesh::bilinear_map;
use super::*;
use crate::error::Error;

fn steel_square(support: Support, n: usize) -> PlateSpec {
    PlateSpec {
        root_chord: 1.0,
        tip_chord: 1.0,
        span: 1.0,
        le_sweep: 0.0,
        thickness: 0.01,
        youngs_modulus: 200e9,
        poisson_ratio: 0.3,
        density: 8000.0,
        mesh: [n, n],
        support,
    }
}

/// A swept, tapered plate: trapezoidal elements with no symmetry.
fn swept_tapered(support: Support, n: usize) -> PlateSpec {
    PlateSpec {
        tip_chord: 0.5,
        span: 1.3,
        le_sweep: 30f64.to_radians(),
        ..steel_square(support, n)
    }
}

/// A strongly distorted convex quadrilateral (counter-clockwise) [m].
const DISTORTED: Quad = [[0.0, 0.0], [2.0, 0.3], [2.4, 1.9], [-0.2, 1.5]];

/// Polygon moments ∫ (1, ζ, η, ζ², ζη, η²) dA by Green's theorem [m², m³, m⁴]
/// (independent of the element's quadrature).
fn polygon_moments(p: &[[f64; 2]]) -> [f64; 6] {
    let mut m = [0.0; 6];
    for i in 0..p.len() {
        let [x0, y0] = p[i];
        let [x1, y1] = p[(i + 1) % p.len()];
        let c = x0 * y1 - x1 * y0;
        m[0] += c / 2.0;
        m[1] += (x0 + x1) * c / 6.0;
        m[2] += (y0 + y1) * c / 6.0;
        m[3] += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12.0;
        m[4] += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c / 24.0;
        m[5] += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12.0;
    }
    m
}

/// Element dofs `[w, ∂w/∂ζ, ∂w/∂η]` per corner of a field given as a closure
/// returning (w, w_ζ, w_η) at a point.
fn element_dofs(xy: &Quad, f: impl Fn(f64, f64) -> [f64; 3]) -> [f64; NDOF] {
    let mut d = [0.0; NDOF];
    for (k, p) in xy.iter().enumerate() {
        d[3 * k..3 * k + 3].copy_from_slice(&f(p[0], p[1]));
    }
    d
}

fn quad_form(A: &[[f64; NDOF]; NDOF], x: &[f64; NDOF], y: &[f64; NDOF]) -> f64 {
    (0..NDOF)
        .map(|a| (0..NDOF).map(|b| x[a] * A[a][b] * y[b]).sum::<f64>())
        .sum()
}

fn max_abs(A: &[[f64; NDOF]; NDOF]) -> f64 {
    A.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
}

/// Rigid-body fields w = 1, ζ, η as element dof vectors.
fn rigid_dofs(xy: &Quad) -> [[f64; NDOF]; 3] {
    [
        element_dofs(xy, |_, _| [1.0, 0.0, 0.0]),
        element_dofs(xy, |z, _| [z, 1.0, 0.0]),
        element_dofs(xy, |_, e| [e, 0.0, 1.0]),
    ]
}

/// DKQ stiffness of a distorted quad: symmetric, positive semi-definite of
/// rank 9, its three zero-energy modes are exactly the rigid motions
/// w = 1, ζ, η (K r = 0 to rounding), and every other mode has energy.
#[test]
fn dkq_stiffness_symmetric_rank_9_rigid_null_space() {
    let (D, nu) = (1.7e3, 0.3);
    let K = dkq_stiffness(&DISTORTED, D, nu);
    let kmax = max_abs(&K);
    for a in 0..NDOF {
        for b in 0..NDOF {
            assert!(
                (K[a][b] - K[b][a]).abs() <= 1e-14 * kmax,
                "K not symmetric at ({a}, {b})"
            );
        }
    }
    // Rigid motions have zero force K r (hence zero energy).
    for (k, r) in rigid_dofs(&DISTORTED).iter().enumerate() {
        for a in 0..NDOF {
            let f: f64 = (0..NDOF).map(|b| K[a][b] * r[b]).sum();
            assert!(
                f.abs() <= 1e-12 * kmax,
                "rigid mode {k}: (K r)[{a}] = {f:e}"
            );
        }
    }
    // The spectrum: exactly three zero eigenvalues (numerically), nine positive.
    let Km = Mat::<f64>::from_fn(NDOF, NDOF, |i, j| K[i][j]);
    let ev = Km.self_adjoint_eigenvalues(Side::Lower).unwrap();
    let top = ev[NDOF - 1];
    let zeros = ev.iter().filter(|l| l.abs() <= 1e-12 * top).count();
    assert_eq!(zeros, 3, "eigenvalues of K: {ev:?}");
    assert!(
        ev[3] > 1e-6 * top,
        "smallest non-zero eigenvalue {:e} (largest {top:e}): spurious mode",
        ev[3]
    );
    assert!(ev[0] >= -1e-12 * top, "K not semi-definite: {ev:?}");
}

/// Constant-curvature patch test on a distorted 2 × 2 patch of [0, 2]²
/// (interior and mid-side nodes moved): for every quadratic field
/// w = a ζ²/2 + b η²/2 + c ζη + (linear), set exactly at the nodes,
/// (i) the bending energy ½ dᵀ K d of each element and of the patch equals
/// the exact ½ κᵀ D_b κ · area with κ = (a, b, 2c), and (ii) the assembled
/// patch is in equilibrium at the interior node (K d = 0 there, no load).
#[test]
fn dkq_constant_curvature_patch_test() {
    let (D, nu) = (2.5, 0.3);
    let nodes = [
        [0.0, 0.0],
        [1.1, 0.0],
        [2.0, 0.0],
        [0.0, 0.9],
        [1.2, 1.1],
        [2.0, 1.05],
        [0.0, 2.0],
        [0.9, 2.0],
        [2.0, 2.0],
    ];
    let elements = [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]];
    let Db = [
        [D, nu * D, 0.0],
        [nu * D, D, 0.0],
        [0.0, 0.0, 0.5 * (1.0 - nu) * D],
    ];
    let fields: [[f64; 3]; 4] = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.7, -1.3, 0.45],
    ];
    for (fi, &[a, b, c]) in fields.iter().enumerate() {
        // Add an arbitrary rigid part: it must not change anything.
        let field = |z: f64, e: f64| {
            [
                0.5 * a * z * z + 0.5 * b * e * e + c * z * e + 0.3 - 0.2 * z + 0.1 * e,
                a * z + c * e - 0.2,
                b * e + c * z + 0.1,
            ]
        };
        let kappa = [a, b, 2.0 * c];
        let density: f64 = (0..3)
            .map(|r| (0..3).map(|s| kappa[r] * Db[r][s] * kappa[s]).sum::<f64>())
            .sum::<f64>()
            * 0.5;
        let mut total = 0.0;
        let mut force = [0.0; 27];
        for conn in &elements {
            let xy: Quad = conn.map(|n| nodes[n]);
            let K = dkq_stiffness(&xy, D, nu);
            let d = element_dofs(&xy, field);
            let energy = 0.5 * quad_form(&K, &d, &d);
            let exact = density * polygon_moments(&xy)[0];
            assert!(
                (energy - exact).abs() <= 1e-12 * exact,
                "field {fi}: element energy {energy} vs exact {exact}"
            );
            total += energy;
            for p in 0..NDOF {
                let f: f64 = (0..NDOF).map(|q| K[p][q] * d[q]).sum();
                force[3 * conn[p / 3] + p % 3] += f;
            }
        }
        let exact_total = density * 4.0;
        assert!(
            (total - exact_total).abs() <= 1e-12 * exact_total,
            "field {fi}: patch energy {total} vs {exact_total}"
        );
        let scale = force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        for k in 0..3 {
            assert!(
                force[3 * 4 + k].abs() <= 1e-12 * scale,
                "field {fi}: interior node out of equilibrium, (K d)[{k}] = {:e}",
                force[3 * 4 + k]
            );
        }
    }
}

/// ACM consistent mass on a distorted quad: symmetric, heave gives the total
/// mass ρh·area, every linear field w = a + bζ + cη is reproduced exactly by
/// the interpolation (value and slopes at interior points), and
/// rᵀ M s = ρh ∫ r s dA for the linear fields r, s ∈ {1, ζ, η} (areas and
/// moments from Green's theorem, independent of the element quadrature).
#[test]
fn acm_mass_total_and_linear_fields_exact() {
    let rho_h = 3.7;
    let M = acm_mass(&DISTORTED, rho_h);
    let mmax = max_abs(&M);
    for a in 0..NDOF {
        for b in 0..NDOF {
            assert!((M[a][b] - M[b][a]).abs() <= 1e-14 * mmax);
        }
    }
    let mom = polygon_moments(&DISTORTED);
    let r = rigid_dofs(&DISTORTED);
    let heave = quad_form(&M, &r[0], &r[0]);
    assert!(
        (heave - rho_h * mom[0]).abs() <= 1e-13 * heave,
        "heave mass {heave} vs ρh·area {}",
        rho_h * mom[0]
    );
    // ∫ r_i r_j dA for r = (1, ζ, η).
    let exact = [
        [mom[0], mom[1], mom[2]],
        [mom[1], mom[3], mom[4]],
        [mom[2], mom[4], mom[5]],
    ];
    for i in 0..3 {
        for j in 0..3 {
            let m = quad_form(&M, &r[i], &r[j]);
            let e = rho_h * exact[i][j];
            assert!(
                (m - e).abs() <= 1e-12 * rho_h * mom[3],
                "rigid ({i}, {j}): {m} vs {e}"
            );
        }
    }
    // Pointwise reproduction of a general linear field.
    let (a, b, c) = (0.4, -1.1, 2.3);
    let d = element_dofs(&DISTORTED, |z, e| [a + b * z + c * e, b, c]);
    for &(xi, et) in &[(-0.7, 0.2), (0.31, -0.93), (0.9, 0.85), (0.0, 0.0)] {
        let (p, _, _) = bilinear_map(&DISTORTED, xi, et);
        let (n, gz, ge) = acm_shape(&DISTORTED, xi, et);
        let dot = |v: &[f64; NDOF]| v.iter().zip(&d).map(|(x, y)| x * y).sum::<f64>();
        let w_exact = a + b * p[0] + c * p[1];
        assert!(
            (dot(&n) - w_exact).abs() <= 1e-13 * 3.0,
            "w at ({xi}, {et})"
        );
        assert!((dot(&gz) - b).abs() <= 1e-12, "∂w/∂ζ at ({xi}, {et})");
        assert!((dot(&ge) - c).abs() <= 1e-12, "∂w/∂η at ({xi}, {et})");
    }
}

/// ΦᵀMΦ − I over all modes (max abs entry), with M the assembled mass.
fn orthonormality_defect(spec: &PlateSpec, modes: &PlateModes) -> f64 {
    let sys = assemble(spec).unwrap();
    let x: Vec<Vec<f64>> = modes.shapes.iter().map(|s| sys.dofs.restrict(s)).collect();
    let mut Mx = vec![0.0; sys.dofs.n_equations];
    let mut worst = 0.0f64;
    for (i, xi) in x.iter().enumerate() {
        spmv(sys.M.as_ref(), xi, &mut Mx);
        for (j, xj) in x.iter().enumerate() {
            let g: f64 = Mx.iter().zip(xj).map(|(a, b)| a * b).sum();
            let target = if i == j { 1.0 } else { 0.0 };
            worst = worst.max((g - target).abs());
        }
    }
    worst
}

/// A free swept, tapered plate: exactly the three analytic rigid modes
/// first, labelled rigid with ω = 0, of zero energy in the assembled K
/// (‖K r‖ ≤ 1e-10 ‖K‖‖r‖); ten elastic modes after them with positive,
/// ascending ω and residuals within the solver tolerance; all 13 modes
/// mass-orthonormal, ΦᵀMΦ = I to 1e-10.
#[test]
fn free_plate_rigid_modes_and_mass_orthonormality() {
    let spec = swept_tapered(Support::Free, 10);
    let params = LanczosParams::default();
    let modes = plate_modes(&spec, 10, &params).unwrap();
    assert_eq!(modes.n_modes(), 13);
    assert_eq!(modes.rigid, [[true; 3].as_slice(), &[false; 10]].concat());
    assert!(modes.omega[..3].iter().all(|&w| w == 0.0));
    assert!(modes.omega[3] > 0.0);
    assert!(modes.omega.windows(2).all(|w| w[0] <= w[1]));
    for k in 3..13 {
        assert!(modes.residuals[k] <= params.tolerance, "mode {k}");
    }
    let sys = assemble(&spec).unwrap();
    let n = sys.dofs.n_equations;
    let kmax = sys.K.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut Kr = vec![0.0; n];
    for k in 0..3 {
        let r = sys.dofs.restrict(&modes.shapes[k]);
        spmv(sys.K.as_ref(), &r, &mut Kr);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(
            norm(&Kr) <= 1e-10 * kmax * norm(&r),
            "rigid mode {k}: ‖K r‖ = {:e}",
            norm(&Kr)
        );
    }
    let defect = orthonormality_defect(&spec, &modes);
    assert!(defect <= 1e-10, "ΦᵀMΦ − I = {defect:e}");
}

/// A clamped plate has no rigid modes: every mode is elastic with ω clearly
/// positive, and the modes are mass-orthonormal to 1e-10.
#[test]
fn clamped_plate_has_no_rigid_modes() {
    let spec = swept_tapered(Support::Clamped, 10);
    let modes = plate_modes(&spec, 8, &LanczosParams::default()).unwrap();
    assert_eq!(modes.n_modes(), 8);
    assert!(modes.rigid.iter().all(|r| !r));
    // ω₁ is of the order of √(D/ρh)/L² (≈ 3.5 of it for a cantilever).
    let scale = (spec.flexural_rigidity() / spec.areal_density()).sqrt() / spec.span.powi(2);
    assert!(modes.omega[0] > 0.5 * scale, "ω₁ = {}", modes.omega[0]);
    // Clamped dofs are zero in every shape.
    for s in &modes.shapes {
        for (g, e) in modes.dofs.equation.iter().enumerate() {
            if e.is_none() {
                assert_eq!(s[g], 0.0);
            }
        }
    }
    let defect = orthonormality_defect(&spec, &modes);
    assert!(defect <= 1e-10, "ΦᵀMΦ − I = {defect:e}");
}

/// `evaluate` at every node returns the nodal values of w, ∂w/∂ζ, ∂w/∂η
/// (to rounding) for every mode, on a swept, tapered free plate; and
/// `evaluate_many` agrees with `evaluate`.
#[test]
fn evaluate_at_nodes_equals_nodal_values() {
    let spec = swept_tapered(Support::Free, 6);
    let modes = plate_modes(&spec, 4, &LanczosParams::default()).unwrap();
    for m in 0..modes.n_modes() {
        let s = &modes.shapes[m];
        let smax = s.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for (k, p) in modes.mesh.nodes.iter().enumerate() {
            let v = modes.evaluate(m, p[0], p[1]).unwrap();
            for (c, got) in [v.w, v.dw_dzeta, v.dw_deta].into_iter().enumerate() {
                assert!(
                    (got - s[3 * k + c]).abs() <= 1e-10 * smax,
                    "mode {m} node {k} dof {c}: {got} vs {}",
                    s[3 * k + c]
                );
            }
        }
    }
    let points: Vec<[f64; 2]> = modes.mesh.nodes.iter().step_by(5).cloned().collect();
    let field = modes.evaluate_many(&points).unwrap();
    for m in 0..modes.n_modes() {
        for (k, p) in points.iter().enumerate() {
            let v = modes.evaluate(m, p[0], p[1]).unwrap();
            assert_eq!(field.w[m][k], v.w);
            assert_eq!(field.dw_dzeta[m][k], v.dw_dzeta);
            assert_eq!(field.dw_deta[m][k], v.dw_deta);
        }
    }
}

/// Between nodes the slopes returned by `evaluate` are the derivatives of
/// its w: central differences of w along ζ and η (step 1e-6 of the chord)
/// match `dw_dzeta`, `dw_deta` to 1e-6 of the largest slope, at points
/// inside elements of a swept, tapered cantilever.
#[test]
fn evaluate_slopes_match_finite_differences() {
    let spec = swept_tapered(Support::Clamped, 7);
    let modes = plate_modes(&spec, 5, &LanczosParams::default()).unwrap();
    let mesh = &modes.mesh;
    let h = 1e-6 * spec.root_chord;
    for m in 0..modes.n_modes() {
        let smax = modes.shapes[m]
            .iter()
            .skip(1)
            .step_by(3)
            .chain(modes.shapes[m].iter().skip(2).step_by(3))
            .fold(0.0f64, |a, v| a.max(v.abs()));
        for &(u, t) in &[(0.13, 0.21), (0.52, 0.47), (0.87, 0.66), (0.31, 0.93)] {
            let eta = t * spec.span;
            let zeta = mesh.leading_edge(eta) + u * mesh.chord(eta);
            let v = modes.evaluate(m, zeta, eta).unwrap();
            let w = |z: f64, e: f64| modes.evaluate(m, z, e).unwrap().w;
            let dz = (w(zeta + h, eta) - w(zeta - h, eta)) / (2.0 * h);
            let de = (w(zeta, eta + h) - w(zeta, eta - h)) / (2.0 * h);
            assert!(
                (dz - v.dw_dzeta).abs() <= 1e-6 * smax,
                "mode {m} at ({zeta}, {eta}): FD {dz} vs {}",
                v.dw_dzeta
            );
            assert!(
                (de - v.dw_deta).abs() <= 1e-6 * smax,
                "mode {m} at ({zeta}, {eta}): FD {de} vs {}",
                v.dw_deta
            );
        }
    }
}

fn input_path(e: Error) -> String {
    match e {
        Error::Input { path, .. } => path,
        other => panic!("expected Error::Input, got {other:?}"),
    }
}

/// Points off the planform (behind the trailing edge, ahead of the swept
/// leading edge, inboard of the root, outboard of the tip, non-finite) are
/// `Error::Input` with path `"point"` (`"points[k]"` from `evaluate_many`);
/// an unknown mode is `Error::Input` at `"mode"`.
#[test]
fn points_off_planform_are_input_errors() {
    let spec = swept_tapered(Support::Free, 4);
    let modes = plate_modes(&spec, 2, &LanczosParams::default()).unwrap();
    let le_mid = modes.mesh.leading_edge(0.5 * spec.span);
    let c_mid = modes.mesh.chord(0.5 * spec.span);
    let outside = [
        (le_mid + 1.01 * c_mid, 0.5 * spec.span),
        (le_mid - 0.01 * c_mid, 0.5 * spec.span),
        (0.5, -1e-3),
        (0.9, 1.001 * spec.span),
        (f64::NAN, 0.5),
        (0.5, f64::INFINITY),
    ];
    for (z, e) in outside {
        let err = modes.evaluate(0, z, e).unwrap_err();
        assert_eq!(input_path(err), "point", "({z}, {e})");
    }
    let inside = [le_mid + 0.5 * c_mid, 0.5 * spec.span];
    let err = modes
        .evaluate_many(&[inside, [le_mid + 2.0 * c_mid, 0.5 * spec.span]])
        .unwrap_err();
    assert_eq!(input_path(err), "points[1]");
    let err = modes
        .evaluate(modes.n_modes(), inside[0], inside[1])
        .unwrap_err();
    assert_eq!(input_path(err), "mode");
    // Points on the boundary are accepted.
    assert!(modes.evaluate(0, le_mid, 0.5 * spec.span).is_ok());
    assert!(modes.evaluate(0, 0.0, 0.0).is_ok());
}

/// Non-physical specs are `Error::Input` naming the field, from
/// `validate`, `assemble` and `plate_modes` alike.
#[test]
fn bad_specs_are_input_errors_naming_the_field() {
    let good = steel_square(Support::Clamped, 4);
    let cases = [
        (
            PlateSpec {
                thickness: 0.0,
                ..good.clone()
            },
            "thickness",
        ),
        (
            PlateSpec {
                poisson_ratio: 0.5,
                ..good.clone()
            },
            "poisson_ratio",
        ),
        (
            PlateSpec {
                mesh: [0, 5],
                ..good.clone()
            },
            "mesh[0]",
        ),
        (
            PlateSpec {
                tip_chord: -0.1,
                ..good.clone()
            },
            "tip_chord",
        ),
        (
            PlateSpec {
                le_sweep: std::f64::consts::FRAC_PI_2,
                ..good.clone()
            },
            "le_sweep",
        ),
    ];
    for (spec, field) in cases {
        assert_eq!(input_path(spec.validate().unwrap_err()), field);
        assert_eq!(input_path(assemble(&spec).unwrap_err()), field);
        let err = plate_modes(&spec, 3, &LanczosParams::default()).unwrap_err();
        assert_eq!(input_path(err), field);
    }
    assert!(good.validate().is_ok());
    // Asking for more modes than the model has names n_elastic.
    let tiny = steel_square(Support::Clamped, 1);
    let err = plate_modes(&tiny, 100, &LanczosParams::default()).unwrap_err();
    assert_eq!(input_path(err), "n_elastic");
}

/// The sparse shift-invert Lanczos reproduces the dense generalized
/// eigen-solve of the same matrices (swept, tapered, free plate: the rigid
/// modes are deflated, the elastic ones must match to 1e-9 relative).
#[test]
fn lanczos_matches_dense_reference() {
    let mut spec = steel_square(Support::Free, 8);
    spec.tip_chord = 0.5;
    spec.le_sweep = 30f64.to_radians();
    let sys = assemble(&spec).unwrap();
    let dense = dense_eigenvalues(sys.K.as_ref(), sys.M.as_ref()).unwrap();
    let modes = plate_modes(&spec, 10, &LanczosParams::default()).unwrap();
    assert_eq!(modes.n_modes(), 13);
    assert_eq!(modes.rigid.iter().filter(|r| **r).count(), 3);
    // Dense: three numerically zero eigenvalues, then the elastic ones.
    let scale = dense[12];
    for k in 0..3 {
        assert!(
            dense[k].abs() < 1e-8 * scale,
            "dense rigid {k}: {}",
            dense[k]
        );
    }
    for k in 3..13 {
        let lam = modes.omega[k].powi(2);
        assert!(
            ((lam - dense[k]) / dense[k]).abs() < 1e-9,
            "mode {k}: lanczos {lam}, dense {}",
            dense[k]
        );
    }
}

/// Lanczos equals dense on a clamped swept, tapered plate too (no deflation).
#[test]
fn lanczos_matches_dense_reference_clamped() {
    let spec = swept_tapered(Support::Clamped, 8);
    let sys = assemble(&spec).unwrap();
    let dense = dense_eigenvalues(sys.K.as_ref(), sys.M.as_ref()).unwrap();
    let modes = plate_modes(&spec, 10, &LanczosParams::default()).unwrap();
    for k in 0..10 {
        let lam = modes.omega[k].powi(2);
        assert!(
            ((lam - dense[k]) / dense[k]).abs() < 1e-9,
            "mode {k}: lanczos {lam}, dense {}",
            dense[k]
        );
    }
}

/// Double eigenvalues: the square free plate (NAFEMS FV12) has repeated
/// pairs — modes 7/8 and 9/10 counting the three rigid modes, by the
/// plate's symmetry. The dense reference shows each pair equal to 1e-10;
/// block Lanczos must return both members of each pair (and not skip to
/// the next eigenvalue), every one equal to dense to 1e-9, with two
/// M-orthonormal vectors per pair.
#[test]
fn lanczos_finds_both_members_of_a_double_eigenvalue() {
    let spec = steel_square(Support::Free, 8);
    let sys = assemble(&spec).unwrap();
    let dense = dense_eigenvalues(sys.K.as_ref(), sys.M.as_ref()).unwrap();
    for (a, b) in [(6, 7), (8, 9)] {
        assert!(
            ((dense[a] - dense[b]) / dense[a]).abs() < 1e-10,
            "dense pair ({a}, {b}): {} {}",
            dense[a],
            dense[b]
        );
        assert!(
            (dense[b + 1] - dense[b]) / dense[b] > 1e-3,
            "the pair is not isolated"
        );
    }
    assert!((dense[6] - dense[5]) / dense[6] > 1e-3);
    let modes = plate_modes(&spec, 8, &LanczosParams::default()).unwrap();
    assert_eq!(modes.n_modes(), 11);
    for k in 3..11 {
        let lam = modes.omega[k].powi(2);
        assert!(
            ((lam - dense[k]) / dense[k]).abs() < 1e-9,
            "mode {k}: lanczos {lam}, dense {}",
            dense[k]
        );
    }
    let defect = orthonormality_defect(&spec, &modes);
    assert!(defect <= 1e-10, "ΦᵀMΦ − I = {defect:e}");
}

/// Thick restarts: with the smallest allowed basis (n_wanted + 2b = 16
/// vectors for 10 modes) the solver must restart, converge within the
/// default restart budget, and reproduce the dense eigenvalues of a clamped
/// swept, tapered plate to 1e-9 with residuals within tolerance. (Before the
/// restart fix in eigen.rs this stalled at a residual of 7e-7 even after
/// 2000 restarts.)
#[test]
fn lanczos_with_thick_restarts_matches_dense() {
    let spec = swept_tapered(Support::Clamped, 8);
    let sys = assemble(&spec).unwrap();
    let dense = dense_eigenvalues(sys.K.as_ref(), sys.M.as_ref()).unwrap();
    let params = LanczosParams {
        max_vectors: 1,
        ..LanczosParams::default()
    };
    let sol = super::eigen::lowest_eigenpairs(
        sys.K.as_ref(),
        sys.M.as_ref(),
        &[],
        10,
        super::modes::default_shift(&spec),
        &params,
    )
    .unwrap();
    assert!(sol.restarts > 0, "no restart happened");
    for (k, (lam, res)) in sol.lambda.iter().zip(&sol.residuals).enumerate() {
        assert!(
            ((lam - dense[k]) / dense[k]).abs() < 1e-9,
            "mode {k}: {lam} vs {}",
            dense[k]
        );
        assert!(*res <= params.tolerance);
    }
}

/// Issue 16 §3: `ComponentModes.evaluate` rejected component A of duke at
/// (0.252280530194736, 0.003076765158129175) m, an interior point, and
/// accepted it 1e-12 m away. Every point of a grid over each duke
/// component's planform — element edges and corners included, and points
/// 1e-12 m either side of them — is located, inside its element.
#[test]
fn every_interior_point_of_the_duke_plates_is_located() {
    let case = crate::case::Case::duke();
    let a = PlateMesh::new(&case.plate_spec(0)).unwrap();
    a.locate(0.252280530194736, 0.003076765158129175).unwrap();
    for i in 0..case.components.len() {
        let mesh = PlateMesh::new(&case.plate_spec(i)).unwrap();
        let (nc, ns) = (mesh.n_chord as f64, mesh.n_span as f64);
        for j in 0..=2 * mesh.n_span {
            for k in 0..=2 * mesh.n_chord {
                for d in [-1e-12, 0.0, 1e-12] {
                    let t = (j as f64 / (2.0 * ns) + d).clamp(0.0, 1.0);
                    let u = (k as f64 / (2.0 * nc) + d).clamp(0.0, 1.0);
                    let eta = t * mesh.span;
                    let zeta = mesh.leading_edge(eta) + u * mesh.chord(eta);
                    let (e, nat) = mesh
                        .locate(zeta, eta)
                        .unwrap_or_else(|err| panic!("component {i} at ({zeta}, {eta}): {err}"));
                    assert!(e < mesh.elements.len());
                    let (x, _, _) = bilinear_map(&mesh.element_coords(e), nat[0], nat[1]);
                    assert!(
                        (x[0] - zeta).abs() < 1e-9 && (x[1] - eta).abs() < 1e-9,
                        "component {i}: ({zeta}, {eta}) mapped to {x:?}"
                    );
                }
            }
        }
    }
}

/// The eigensolver's fused and blocked kernels give the bits of the plain
/// loops they stand for (the solver's results do not depend on them): the
/// two-column `spmv` and the one-pass K, M product against per-column
/// iterator sums (full and lower-triangle patterns, an odd size), the Ritz
/// vectors of a block against axpys in basis order, a multi-column
/// shift-invert solve against one-column solves; and the M-norm bound holds,
/// also for a vector on the slope dofs only.
#[test]
fn eigen_kernels_match_plain_loops_bit_for_bit() {
    let sys = assemble(&swept_tapered(Support::Free, 4)).unwrap();
    let (K, M) = (sys.K.as_ref(), sys.M.as_ref());
    let n = K.nrows();
    let pencil = Pencil::new(K, M);
    assert!(n % 2 == 1 && pencil.shared);
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    let mut random = |len: usize| -> Vec<f64> { (0..len).map(|_| rng.next()).collect() };
    let plain = |A: faer::sparse::SparseColMatRef<'_, usize, f64>, x: &[f64]| -> Vec<f64> {
        (0..A.ncols())
            .map(|j| {
                let rows = A.symbolic().row_idx_of_col_raw(j);
                rows.iter()
                    .zip(A.val_of_col(j))
                    .map(|(&i, &a)| a * x[i])
                    .sum()
            })
            .collect()
    };
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let x = random(n);
    let lower = shifted_lower(K, M, 1e3);
    for A in [K, M, lower.as_ref()] {
        let mut y = vec![0.0; n];
        spmv(A, &x, &mut y);
        assert_eq!(bits(&y), bits(&plain(A, &x)));
    }
    let (mut Kx, mut Mx) = (vec![0.0; n], vec![0.0; n]);
    pencil.apply(&x, &mut Kx, &mut Mx);
    assert_eq!(bits(&Kx), bits(&plain(K, &x)));
    assert_eq!(bits(&Mx), bits(&plain(M, &x)));

    // Ritz vectors over several row blocks.
    let basis: Vec<Vec<f64>> = (0..7).map(|_| random(600)).collect();
    let U = Mat::<f64>::from_fn(7, 7, |i, j| ((i * 7 + j) as f64 * 0.37).sin());
    let ks = [6, 2, 5];
    for (y, &k) in ritz_vectors(&basis, U.as_ref(), &ks).iter().zip(&ks) {
        let mut r = vec![0.0; 600];
        for (i, q) in basis.iter().enumerate() {
            r.iter_mut().zip(q).for_each(|(v, a)| *v += U[(i, k)] * a);
        }
        assert_eq!(bits(y), bits(&r));
    }

    // Five right-hand sides: faer's four-column and one-column branches.
    let op = ShiftInvert::factor(lower.as_ref()).unwrap();
    assert!(op.is_simplicial());
    let rhs: Vec<Vec<f64>> = (0..5).map(|_| random(n)).collect();
    for (w, b) in op.apply(&rhs).iter().zip(&rhs) {
        assert_eq!(bits(w), bits(&op.apply(std::slice::from_ref(b))[0]));
    }

    let r = abs_norm_bound(M);
    let slopes: Vec<f64> = (0..n)
        .map(|i| if i % 3 == 0 { 0.0 } else { x[i] })
        .collect();
    for v in [x, slopes] {
        spmv(M, &v, &mut Mx);
        let norm = dot(&v, &Mx).max(0.0).sqrt();
        let bound = mass_norm_bound(r, &v);
        assert!(
            norm > 0.0 && norm <= bound && bound < 1e3 * norm,
            "{norm} {bound}"
        );
    }
}
