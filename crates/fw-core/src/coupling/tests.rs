//! Unit tests of the coupling stage: identities of the synthesis (the
//! end-to-end consistency and validation tests live in tests/consistency/ and tests/validation/).

use super::*;
use crate::case::Case;
use crate::pipeline;

/// A two- or three-component chain with small meshes (fast), in the
/// paper's formulation (free-interface modes, points, Eq. 7), which these
/// identities test; the case keys pin it since new cases default to the
/// converged formulation.
fn chain(
    support: &str,
    h_a: f64,
    h_b: f64,
    theta_b: f64,
    k_a: f64,
    third: Option<(f64, f64)>,
) -> Case {
    let mut s = format!(
        r#"
[modes]
component_modes = 8
synthesis = "free_interface"
[materials.al]
youngs_modulus = 69e9
poisson_ratio = 0.33
density = 2700.0
[[components]]
name = "A"
material = "al"
thickness = {h_a}
root_chord = 0.1
tip_chord = 0.1
span = 0.05
mesh = [6, 4]
support = "{support}"
[[components]]
name = "B"
material = "al"
thickness = {h_b}
root_chord = 0.1
tip_chord = 0.1
span = 0.1
mesh = [6, 6]
fold_angle = {theta_b}
hinge = {{ stiffness = {k_a}, points = [0.01, 0.05, 0.09], pad_width = 0.0, kinematics = "vertical" }}
"#
    );
    if let Some((theta_c, k_b)) = third {
        s.push_str(&format!(
            r#"
[[components]]
name = "C"
material = "al"
thickness = {h_b}
root_chord = 0.1
tip_chord = 0.06
span = 0.08
le_sweep = 15.0
mesh = [6, 6]
fold_angle = {theta_c}
hinge = {{ stiffness = {k_b}, points = [0.0, 0.03, 0.06, 0.1], pad_width = 0.0, kinematics = "vertical" }}
"#
        ));
    }
    Case::from_toml_str(&s).unwrap()
}

fn synth(case: &Case, constraint: HingeConstraint) -> (Vec<PlateModes>, SystemModes) {
    let modes = pipeline::component_modes(case).unwrap();
    let p = CouplingParams {
        constraint,
        ..CouplingParams::default()
    };
    let sys = synthesize(&Geometry::from_case(case), &modes, &p).unwrap();
    (modes, sys)
}

fn mat(rows: &[&[f64]]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn max_abs(a: &Mat<f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

fn orthonormality_error(z: &Mat<f64>) -> f64 {
    let g = z.transpose() * z;
    max_abs(&(g - Mat::<f64>::identity(z.ncols(), z.ncols())))
}

/// Duplicated, scaled and combined rows and a zero row only lower the rank;
/// the basis is orthonormal and annihilated by C.
#[test]
fn null_space_with_redundant_constraints() {
    let r0 = [1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 3.0];
    let r1 = [0.0, 1.0, 1.0, 0.0, -2.0, 1.0, 0.0];
    let r2 = [4.0, 0.0, 0.0, 1.0, 0.0, -1.0, 1.0];
    let sum: Vec<f64> = (0..7).map(|j| r0[j] + r1[j]).collect();
    let twice: Vec<f64> = r2.iter().map(|x| 1e6 * x).collect();
    let c = mat(&[&r0, &r1, &r2, &sum, &twice, &[0.0; 7], &r0]);
    let (z, rank) = null_space(&c, 1e-10).unwrap();
    assert_eq!(rank, 3);
    assert_eq!(z.ncols(), 4);
    assert!(max_abs(&(&c * &z)) < 1e-9, "C Z = {}", max_abs(&(&c * &z)));
    assert!(orthonormality_error(&z) < 1e-13);
}

/// A row equal to another up to 1e-14 is dependent; one that differs by
/// 1e-6 is not.
#[test]
fn null_space_near_dependent_rows() {
    let r0 = [1.0, 2.0, 3.0, 4.0];
    let near = [1.0, 2.0, 3.0 + 1e-14, 4.0];
    let apart = [1.0, 2.0, 3.0 + 1e-6, 4.0];
    assert_eq!(null_space(&mat(&[&r0, &near]), 1e-10).unwrap().1, 1);
    assert_eq!(null_space(&mat(&[&r0, &apart]), 1e-10).unwrap().1, 2);
    let (z, rank) = null_space(&Mat::<f64>::zeros(0, 5), 1e-10).unwrap();
    assert_eq!((rank, z.ncols()), (0, 5));
    let (z, rank) = null_space(&Mat::<f64>::zeros(3, 5), 1e-10).unwrap();
    assert_eq!((rank, z.ncols()), (0, 5));
    assert!(orthonormality_error(&z) < 1e-14);
}

/// A stiff clamped A and a stiff B on a soft hinge: the first system mode is
/// B rocking rigidly about the hinge line, Ω² = N_P K / I_B with
/// I_B = ρ h c l³ / 3 the moment of inertia of B about its root edge, for any
/// fold angle and either constraint form. Checks the hinge-spring energy
/// (Eq. 5: scale, per-point stiffness, sign of the slopes in both frames).
#[test]
fn rigid_flap_on_hinge_springs_matches_analytic_frequency() {
    let k: f64 = 0.1;
    let (rho, h, c, l): (f64, f64, f64, f64) = (2700.0, 2e-3, 0.1, 0.1);
    let expect = (3.0 * k / (rho * h * c * l.powi(3) / 3.0)).sqrt();
    for theta in [0.0, 40.0, -65.0] {
        for form in [HingeConstraint::Paper, HingeConstraint::Projected] {
            let case = chain("clamped", 0.01, h, theta, k, None);
            let (_, sys) = synth(&case, form);
            let rel = (sys.omega[0] - expect).abs() / expect;
            assert!(
                rel < 2e-3,
                "θ_B = {theta}°, {form:?}: Ω₁ = {} vs {expect} rad/s ({rel:e})",
                sys.omega[0]
            );
            assert_eq!(sys.n_mechanisms(), 0);
        }
    }
}

/// A chain free at the root (no clamp) moves rigidly at zero energy:
/// exactly three zero-frequency modes (heave, pitch, roll of the folded
/// assembly), flagged, and a clear gap to the first elastic mode.
#[test]
fn free_chain_has_three_zero_frequency_modes() {
    for form in [HingeConstraint::Paper, HingeConstraint::Projected] {
        let case = chain("free", 2e-3, 1e-3, 35.0, 0.3, Some((-20.0, 0.2)));
        let (_, sys) = synth(&case, form);
        assert_eq!(sys.n_mechanisms(), 3, "{form:?}: {:?}", sys.omega);
        assert!(sys.mechanism[..3].iter().all(|&m| m));
        assert_eq!(&sys.omega[..3], &[0.0; 3]);
        assert!(sys.omega[3] > 1.0, "{form:?}: Ω₄ = {}", sys.omega[3]);
    }
}

/// Zero hinge stiffness: one mechanism (B and C rocking about the A–B
/// hinge), not an error.
#[test]
fn zero_stiffness_is_a_mechanism() {
    let case = chain("clamped", 2e-3, 1e-3, 30.0, 0.0, Some((10.0, 0.2)));
    let (_, sys) = synth(&case, HingeConstraint::Paper);
    assert_eq!(sys.n_mechanisms(), 1, "{:?}", &sys.omega[..4]);
    assert!(sys.mechanism[0] && sys.omega[0] == 0.0);
    assert!(sys.omega[1] > 1.0);
}

/// A near-rigid hinge converges to the rigid limit (issue 16: K = 1e10 used
/// to give eight spurious 0 Hz "mechanisms"). The reference is built
/// independently of the split eigen-solve: the rigid hinge is the constraint
/// `g_jᵀ q = 0` on every spring direction (the range of K_qq(K=1) − K_qq(0)),
/// added to Eq. (7), and `Zᵀ diag(ω²) Z` on the enlarged null space.
#[test]
fn near_rigid_hinges_converge_to_the_rigid_limit() {
    let base = |k_a: f64, k_b: f64| chain("clamped", 2e-3, 1e-3, 30.0, k_a, Some((-20.0, k_b)));
    let (_, free) = synth(&base(0.0, 0.0), HingeConstraint::Paper);
    let (_, unit) = synth(&base(1.0, 1.0), HingeConstraint::Paper);
    let n = free.K_qq.nrows();
    let springs = Mat::<f64>::from_fn(n, n, |i, j| unit.K_qq[(i, j)] - free.K_qq[(i, j)]);
    let evd = springs.self_adjoint_eigen(Side::Lower).unwrap();
    let s = evd.S().column_vector();
    let smax = (0..n).map(|i| s[i].abs()).fold(0.0, f64::max);
    let directions: Vec<usize> = (0..n).filter(|&i| s[i].abs() > 1e-12 * smax).collect();
    let rows = free.C.nrows() + directions.len();
    let C = Mat::<f64>::from_fn(rows, n, |r, j| {
        if r < free.C.nrows() {
            free.C[(r, j)]
        } else {
            evd.U()[(j, directions[r - free.C.nrows()])]
        }
    });
    let (Z, _) = null_space(&C, 1e-3).unwrap();
    let rigid = (Z.transpose() * &free.K_qq * &Z)
        .self_adjoint_eigen(Side::Lower)
        .unwrap();
    let mut limit: Vec<f64> = (0..Z.ncols())
        .map(|i| rigid.S().column_vector()[i].sqrt())
        .collect();
    limit.sort_by(f64::total_cmp);
    let mut previous = [0.0; 6];
    for k in [1e2, 1e4, 1e6, 1e8, 1e10, 1e12, 1e14] {
        let (_, sys) = synth(&base(k, k), HingeConstraint::Paper);
        assert_eq!(sys.n_mechanisms(), 0, "K = {k:e}: {:?}", &sys.omega[..6]);
        for r in 0..6 {
            // Rayleigh: a stiffer spring never lowers a frequency.
            assert!(
                sys.omega[r] >= previous[r] * (1.0 - 1e-12),
                "K = {k:e}, mode {r}: {} after {}",
                sys.omega[r],
                previous[r]
            );
            previous[r] = sys.omega[r];
            if k >= 1e10 {
                let rel = (sys.omega[r] - limit[r]).abs() / limit[r];
                assert!(
                    rel < 1e-6,
                    "K = {k:e}, mode {r}: {} vs rigid {} ({rel:e})",
                    sys.omega[r],
                    limit[r]
                );
            }
        }
    }
}

/// C Π = 0, Πᵀ Π = I, K_qq symmetric, and Πᵀ K Π = diag(Ω²).
#[test]
fn system_modes_satisfy_constraints_and_are_orthonormal() {
    let case = chain("clamped", 2e-3, 1e-3, 30.0, 0.18, Some((45.0, 0.18)));
    for form in [HingeConstraint::Paper, HingeConstraint::Projected] {
        let (_, sys) = synth(&case, form);
        let K = &sys.K_qq;
        assert!(max_abs(&(K - K.transpose())) == 0.0);
        let cp = &sys.C * &sys.Pi;
        let scale = max_abs(&sys.C);
        assert!(max_abs(&cp) < 1e-12 * scale, "C Π = {}", max_abs(&cp));
        assert!(orthonormality_error(&sys.Pi) < 1e-12);
        let d = sys.Pi.transpose() * K * &sys.Pi;
        let kmax = max_abs(K);
        for i in 0..d.nrows() {
            for j in 0..d.ncols() {
                let e = if i == j { sys.omega[i].powi(2) } else { 0.0 };
                assert!((d[(i, j)] - e).abs() < 1e-10 * kmax);
            }
        }
        assert_eq!(sys.constraint_rank, 7);
        assert_eq!(sys.n_modes(), sys.offsets[3] - 7);
    }
}

/// With every fold angle zero the two constraint forms coincide.
#[test]
fn constraint_forms_agree_on_a_flat_chain() {
    let case = chain("clamped", 2e-3, 1e-3, 0.0, 0.18, Some((0.0, 0.18)));
    let (_, a) = synth(&case, HingeConstraint::Paper);
    let (_, b) = synth(&case, HingeConstraint::Projected);
    for (x, y) in a.omega.iter().zip(&b.omega) {
        assert!((x - y).abs() <= 1e-9 * y.max(1.0));
    }
}

/// A single component: the system modes are its own modes.
#[test]
fn single_component_gives_its_own_modes() {
    let case = Case::from_toml_str(
        r#"
[materials.al]
youngs_modulus = 69e9
poisson_ratio = 0.33
density = 2700.0
[[components]]
name = "A"
material = "al"
thickness = 1e-3
root_chord = 0.1
tip_chord = 0.1
span = 0.2
mesh = [4, 8]
"#,
    )
    .unwrap();
    let (modes, sys) = synth(&case, HingeConstraint::Paper);
    assert_eq!(sys.n_modes(), modes[0].n_modes());
    for (x, y) in sys.omega.iter().zip(&modes[0].omega) {
        assert!((x - y).abs() <= 1e-10 * y);
    }
}

/// Mismatched inputs are input errors, not panics.
#[test]
fn mismatched_inputs_are_input_errors() {
    let case = chain("clamped", 2e-3, 1e-3, 30.0, 0.18, None);
    let (modes, sys) = synth(&case, HingeConstraint::Paper);
    let g = Geometry::from_case(&case);
    let e = synthesize(&g, &modes[..1], &CouplingParams::default()).unwrap_err();
    assert!(e.is_input());
    let e = mode_shape_3d(&g, &modes, &sys, sys.n_modes()).unwrap_err();
    assert!(e.is_input());
    let e = sample_system_modes(&modes[0], &sys, 1, &[[0.01, 0.01]], 1).unwrap_err();
    assert!(e.is_input());
    let e = sample_system_modes(&modes[1], &sys, 1, &[[0.5, 0.01]], 1).unwrap_err();
    assert!(e.is_input());
}

/// Sampling at the mesh nodes reproduces the nodal shapes, and the global
/// displacement is w along the component normal.
#[test]
fn sampled_modes_match_nodal_shapes() {
    let case = chain("clamped", 2e-3, 1e-3, 30.0, 0.18, Some((-30.0, 0.18)));
    let (modes, sys) = synth(&case, HingeConstraint::Paper);
    let g = Geometry::from_case(&case);
    for r in [0, 3] {
        let shape = mode_shape_3d(&g, &modes, &sys, r).unwrap();
        for (k, c) in shape.components.iter().enumerate() {
            let f = sample_system_modes(&modes[k], &sys, k, &c.nodes_local, r + 1).unwrap();
            let scale = c.w.iter().fold(1e-30f64, |a, x| a.max(x.abs()));
            for i in 0..c.w.len() {
                assert!((f.w[r][i] - c.w[i]).abs() < 1e-9 * scale);
                let n = g.components[k].normal();
                for (u, nd) in c.displacement[i].iter().zip(n.iter()) {
                    assert!((u - c.w[i] * nd).abs() < 1e-15);
                }
            }
            let sscale = c.dw_deta.iter().fold(1e-30f64, |a, x| a.max(x.abs()));
            for i in 0..c.w.len() {
                assert!((f.dw_deta[r][i] - c.dw_deta[i]).abs() < 1e-8 * sscale);
            }
        }
        let csv = shape.to_csv();
        let rows = csv.lines().filter(|l| !l.starts_with('#')).count();
        let nodes: usize = shape.components.iter().map(|c| c.w.len()).sum();
        assert_eq!(rows, nodes + 1);
    }
}

/// Paper constraint at the A–B hinge: z_A = w_B cos θ_B at every attachment
/// point, in every system mode.
#[test]
fn paper_constraint_matches_vertical_displacements() {
    let case = chain("clamped", 2e-3, 1e-3, 50.0, 0.18, None);
    let (modes, sys) = synth(&case, HingeConstraint::Paper);
    let g = Geometry::from_case(&case);
    let h = &g.hinges[0];
    let pin: Vec<[f64; 2]> = h.points.iter().map(|p| p.on_inboard).collect();
    let pout: Vec<[f64; 2]> = h.points.iter().map(|p| p.on_outboard).collect();
    let n = sys.n_modes();
    let fa = sample_system_modes(&modes[0], &sys, 0, &pin, n).unwrap();
    let fb = sample_system_modes(&modes[1], &sys, 1, &pout, n).unwrap();
    let c = 50f64.to_radians().cos();
    for r in 0..n {
        for j in 0..pin.len() {
            let s = fa.w[r][j].abs().max(fb.w[r][j].abs()).max(1e-3);
            assert!((fa.w[r][j] - c * fb.w[r][j]).abs() < 1e-9 * s);
        }
    }
}

/// The chain of [`chain`] switched to a formulation by overrides.
fn reformulated(case: &Case, kin: &str, synthesis: &str, pad_b: f64) -> Case {
    let mut o = vec![
        ("modes.synthesis".to_string(), synthesis.to_string()),
        ("B.hinge.kinematics".to_string(), kin.to_string()),
        ("B.hinge.pad_width".to_string(), pad_b.to_string()),
    ];
    if case.components.len() > 2 {
        o.push(("C.hinge.kinematics".to_string(), kin.to_string()));
    }
    case.with_overrides(&o).unwrap()
}

/// The whole chain rotated rigidly about the streamwise axis by δ [rad]
/// (the clamped root with it): the same structure.
fn rotated(g: &Geometry, delta: f64) -> Geometry {
    let mut g = g.clone();
    let r = crate::geometry::rotation_x(delta);
    for c in &mut g.components {
        c.fold_angle += delta;
        c.rotation = crate::geometry::rotation_x(c.fold_angle);
        c.origin = r * c.origin;
    }
    g
}

/// 3-D kinematics: a rigid rotation of the whole chain leaves every system
/// frequency unchanged (they depend on the kink angles θ_k − θ_{k−1}
/// only), for point attachments (explicit rotation ties) and pads; the
/// paper's vertical Eq. (7) does not have this property (cos θ_k enters),
/// which keeps the test able to fail.
#[test]
fn three_d_frequencies_depend_only_on_kink_angles() {
    let base = chain("clamped", 2e-3, 1e-3, 30.0, 0.18, Some((70.0, 0.18)));
    for (kin, pad) in [("3d", 0.0), ("3d", 0.01), ("vertical", 0.0)] {
        let case = reformulated(&base, kin, "residual_flexibility", pad);
        let modes = pipeline::component_modes(&case).unwrap();
        let g = Geometry::from_case(&case);
        let p = CouplingParams::default();
        let f0 = synthesize(&g, &modes, &p).unwrap().frequencies_hz();
        let f1 = synthesize(&rotated(&g, 0.4), &modes, &p)
            .unwrap()
            .frequencies_hz();
        let worst = (0..8)
            .map(|i| ((f1[i] - f0[i]) / f0[i]).abs())
            .fold(0.0f64, f64::max);
        if kin == "3d" {
            assert!(worst < 1e-9, "{kin}, pad {pad}: {f0:?} vs {f1:?}");
        } else {
            assert!(worst > 1e-3, "vertical unexpectedly invariant: {worst}");
        }
    }
}

/// 3-D kinematics: in-plane rigid modes of the free plates are in the
/// basis, unit modal mass, and every system mode has continuous 3-D
/// displacement at each tie point (C Π = 0 row by row checked through the
/// global displacement of both sides).
#[test]
fn three_d_basis_has_inplane_rigid_modes_and_ties_hold() {
    let base = chain("clamped", 2e-3, 1e-3, 30.0, 0.18, None);
    let case = reformulated(&base, "3d", "residual_flexibility", 0.01);
    let modes = pipeline::component_modes(&case).unwrap();
    use crate::structure::ModeKind;
    assert_eq!(
        modes[1]
            .kind
            .iter()
            .filter(|k| **k == ModeKind::InPlaneRigid)
            .count(),
        3
    );
    assert!(modes[0].kind.iter().all(|k| *k != ModeKind::InPlaneRigid));
    assert!(modes[1].kind.contains(&ModeKind::Attachment));
    let sys = synthesize(
        &Geometry::from_case(&case),
        &modes,
        &CouplingParams::default(),
    )
    .unwrap();
    let cp = &sys.C * &sys.Pi;
    assert!(max_abs(&cp) < 1e-8 * max_abs(&sys.C), "{}", max_abs(&cp));
}
