//! Unit tests of the aero stage: counts, kernel identities, conservation.

use faer::linalg::solvers::Solve;

use super::kernel::{Parallelism, horseshoe, segment, semi_infinite};
use super::*;
use crate::case::Case;
use crate::geometry::Vec3;
use crate::geometry::{ComponentGeometry, Geometry, rotation_x};

/// A single flat trapezoid (root chord `c0`, tip `c1`, span `l`, LE sweep
/// `sweep` [rad], fold `theta` [rad]) with its inboard LE at `origin`.
fn plate(c0: f64, c1: f64, l: f64, sweep: f64, theta: f64, origin: [f64; 3]) -> ComponentGeometry {
    ComponentGeometry {
        name: "W".into(),
        index: 0,
        root_chord: c0,
        tip_chord: c1,
        span: l,
        le_sweep: sweep,
        fold_angle: theta,
        origin: origin.into(),
        rotation: rotation_x(theta),
    }
}

fn spec(dx: f64, alpha: f64, mirror: bool, strips: usize, wake: usize) -> LatticeSpec {
    LatticeSpec {
        panel_length: dx,
        wake_relaxation: alpha,
        mirror,
        strips: vec![strips],
        wake_panels: vec![wake],
    }
}

fn one(c: ComponentGeometry) -> Geometry {
    Geometry {
        components: vec![c],
        hinges: vec![],
    }
}

#[test]
fn duke_element_counts_match_the_paper() {
    // Paper Sec. III: 84 / 126 / 45 wing elements, 180 / 336 / 180 wake, 951.
    let lat = Lattice::from_case(&Case::duke()).unwrap();
    let wing: Vec<usize> = (0..3).map(|c| lat.wing_count(c)).collect();
    let wake: Vec<usize> = (0..3).map(|c| lat.wake_count(c)).collect();
    assert_eq!(wing, [84, 126, 45]);
    assert_eq!(wake, [180, 336, 180]);
    assert_eq!(lat.n_state(), 951);
    let counts: Vec<usize> = lat.strips.iter().map(|s| s.n_wing).collect();
    assert_eq!(
        counts,
        [30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 9, 8, 7, 6, 5]
    );
    // Paper's kmm: wing + wake rows per strip = 90 (A), 72 (B), 40 (C).
    for s in &lat.strips {
        let kmm = [90, 72, 40][s.component];
        if s.index == 0 {
            assert_eq!(s.n_wing + s.n_wake, kmm);
        }
    }
    // The wing elements tile the planform exactly.
    let g = Geometry::from_case(&Case::duke());
    assert!((lat.area() - g.total_area()).abs() < 1e-12);
}

#[test]
fn square_ring_centre_velocity_is_closed_form() {
    // Unit ring of side a: |v| = 2√2 Γ / (π a) at the centre, along the
    // right-hand normal of the circulation.
    let a = 0.37;
    let p = [[0.0, 0.0, 0.0], [a, 0.0, 0.0], [a, a, 0.0], [0.0, a, 0.0]].map(Vec3::from);
    let c = Vec3::new(0.5 * a, 0.5 * a, 0.0);
    let mut v = Vec3::zeros();
    for k in 0..4 {
        v += segment(c, p[k], p[(k + 1) % 4]);
    }
    let exact = 2.0 * 2f64.sqrt() / (std::f64::consts::PI * a);
    assert!((v[2] - exact).abs() < 1e-13 * exact, "{} vs {exact}", v[2]);
    assert!(v[0].abs() < 1e-14 && v[1].abs() < 1e-14);
}

#[test]
fn semi_infinite_leg_is_the_limit_of_a_long_segment() {
    let a = Vec3::new(0.1, -0.2, 0.05);
    let p = Vec3::new(0.7, 0.3, -0.4);
    let e = Vec3::x();
    let far = Vec3::new(a[0] + 1e7, a[1], a[2]);
    let v1 = semi_infinite(p, a, e);
    let v2 = segment(p, a, far);
    for d in 0..3 {
        assert!((v1[d] - v2[d]).abs() < 1e-9, "{v1:?} vs {v2:?}");
    }
    // An infinite line (two legs) gives Γ/(2π d).
    let back = semi_infinite(p, a, -Vec3::x());
    let d = ((p[1] - a[1]).powi(2) + (p[2] - a[2]).powi(2)).sqrt();
    let vline: f64 = (0..3)
        .map(|k| (v1[k] - back[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((vline - 1.0 / (2.0 * std::f64::consts::PI * d)).abs() < 1e-12);
}

#[test]
fn points_on_a_filament_get_its_principal_value() {
    let a = Vec3::zeros();
    let b = Vec3::new(0.0, 1.0, 0.0);
    // On the segment, on its extension, at its ends: zero, finite.
    for p in [Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.0, 2.0, 0.0), a, b] {
        let v = segment(p, a, b);
        assert!(v.iter().all(|x| *x == 0.0), "{v:?}");
    }
    let v = horseshoe(Vec3::new(0.0, 0.5, 0.0), a, b);
    assert!(v.iter().all(|x| x.is_finite()));
}

#[test]
fn parallel_and_sequential_assembly_agree() {
    let lat = Lattice::from_case(&Case::duke()).unwrap();
    let k1 = kernel::influence_matrix(&lat, Parallelism::Sequential);
    let k2 = kernel::influence_matrix(&lat, Parallelism::Rayon);
    assert_eq!(k1, k2);
}

/// The vectorised assembly gives every coefficient bit for bit as the
/// scalar kernel, on the duke lattice (folded components, mirror image)
/// and with points on filaments (the cut-off's zero), a consistency test.
#[test]
fn vector_assembly_is_the_scalar_kernel_bit_for_bit() {
    let check = |lat: &Lattice| {
        let (m, n) = (lat.n_wing(), lat.n_state());
        let mut buf = vec![0.0; m * n];
        kernel::assemble_influence(lat, &mut buf, Parallelism::Sequential);
        for j in 0..n {
            let [a, b] = lat.vortex(j);
            for (i, e) in lat.wing.iter().enumerate() {
                let k = kernel::horseshoe_mirrored(e.collocation, a, b, lat.mirror).dot(&e.normal);
                assert_eq!(buf[j * m + i].to_bits(), k.to_bits(), "K[{i}, {j}]");
            }
        }
    };
    let mut lat = Lattice::from_case(&Case::duke()).unwrap();
    check(&lat);
    // Collocation points moved onto bound segments and trailing legs.
    for i in 0..lat.n_wing().min(7) {
        let [a, b] = lat.vortex(i + 3);
        lat.wing[i].collocation = if i % 2 == 0 {
            0.5 * (a + b)
        } else {
            a + Vec3::x()
        };
    }
    check(&lat);
}

#[test]
fn kelvin_total_circulation_is_conserved() {
    // Duke lattice, α = 1: ΣΓ over wing + wake of each strip stays zero under
    // an arbitrary unsteady wash (started from rest).
    let case = Case::duke()
        .with_overrides(&[("lattice.wake_relaxation".into(), "1.0".into())])
        .unwrap();
    let model = AeroModel::from_case(&case).unwrap();
    let mut mar = model.marcher().unwrap();
    let m = model.lattice.n_wing();
    let mut peak = 0.0f64;
    for t in 0..150 {
        let s = (0.3 * t as f64).sin();
        let wash: Vec<f64> = (0..m)
            .map(|i| 0.02 * s + 0.01 * (i as f64 * 0.1).cos())
            .collect();
        mar.step(&wash).unwrap();
        for (si, tot) in mar.total_circulation().iter().enumerate() {
            let st = &model.lattice.strips[si];
            let scale: f64 = mar.gamma[st.wing()].iter().map(|g| g.abs()).sum();
            peak = peak.max(scale);
            assert!(tot.abs() <= 1e-12 * scale.max(1e-12), "strip {si}: {tot}");
        }
    }
    assert!(peak > 1e-4, "the wing carried circulation");

    // α < 1: each step loses exactly (1 − α) Γ_N of the last element.
    let alpha = 0.9;
    let g = Geometry::from_case(&Case::duke());
    let mut sp = LatticeSpec::from_case(&Case::duke()).unwrap();
    sp.wake_relaxation = alpha;
    let model = AeroModel::new(&g, &sp, AeroReference::default()).unwrap();
    let mut mar = model.marcher().unwrap();
    let wash = vec![-0.05; model.lattice.n_wing()];
    for _ in 0..100 {
        let before = mar.total_circulation();
        let last: Vec<f64> = model
            .lattice
            .strips
            .iter()
            .map(|s| mar.gamma[s.first_wake + s.n_wake - 1])
            .collect();
        mar.step(&wash).unwrap();
        let after = mar.total_circulation();
        for s in 0..before.len() {
            let expect = before[s] - (1.0 - alpha) * last[s];
            assert!(
                (after[s] - expect).abs() < 1e-12,
                "{} vs {expect}",
                after[s]
            );
        }
    }
}

#[test]
fn time_marching_steady_state_equals_the_steady_solve() {
    // Rectangular wing, AR 4 (mirrored half), α = 0.5 so the truncated wake
    // relaxes quickly.
    let g = one(plate(1.0, 1.0, 2.0, 0.0, 0.0, [0.0; 3]));
    let model =
        AeroModel::new(&g, &spec(0.25, 0.5, true, 8, 12), AeroReference::default()).unwrap();
    let st = model.steady(1.0).unwrap();
    // Fixed point of the discrete system: (A + B) Γ = E ν with a unit pitch
    // mode (∂w/∂ζ = −1, U = 1).
    let pts = model.lattice.sample_points();
    let samples = ModalSamples::from_fn(&pts, 1, |_, _, p| (-(p[0] - 0.25), -1.0));
    let ds = model.discrete_system(&samples).unwrap();
    let n = model.lattice.n_state();
    let apb = &ds.a + &ds.b;
    let rhs = ds.e(1.0).get(.., 1..2).to_owned();
    let x = apb.partial_piv_lu().solve(&rhs);
    let m = model.lattice.n_wing();
    for j in 0..m {
        assert!((x[(j, 0)] - st.gamma[j]).abs() < 1e-10, "element {j}");
    }
    for j in m..n {
        assert!(
            x[(j, 0)].abs() < 1e-10,
            "wake element {j} holds {}",
            x[(j, 0)]
        );
    }
    // Marching under the constant wash converges to it.
    let mut mar = model.marcher().unwrap();
    let wash: Vec<f64> = model.lattice.wing.iter().map(|e| -e.normal[2]).collect();
    let mut f = Vec::new();
    for _ in 0..400 {
        f = mar.step(&wash).unwrap();
    }
    for j in 0..m {
        assert!((mar.gamma[j] - st.gamma[j]).abs() < 1e-9 * st.gamma[j].abs().max(1e-3));
    }
    let lift: f64 = f.iter().sum::<f64>() * 2.0 / model.reference_area;
    assert!((lift - st.cl_alpha).abs() < 1e-9);
    // The low-frequency limit of the GAF is the steady solution too.
    let fr = model.frequency_response(&samples, 1e-7).unwrap();
    let lift_gaf: f64 = fr.forces[0].iter().map(|c| c.re).sum::<f64>() / model.reference_area;
    assert!((lift_gaf - st.cl_alpha).abs() < 1e-5 * st.cl_alpha);
}

#[test]
fn mirror_image_equals_the_full_symmetric_wing() {
    // Half wing with its image vs the explicit full span without image.
    let half = one(plate(1.0, 0.6, 3.0, 0.3, 0.0, [0.0; 3]));
    let mh = AeroModel::new(
        &half,
        &spec(0.1, 0.99, true, 10, 20),
        AeroReference::default(),
    )
    .unwrap();
    // The full wing as two components folded to ±0 so each keeps its taper.
    let right = plate(1.0, 0.6, 3.0, 0.3, 0.0, [0.0; 3]);
    let mut left = plate(1.0, 0.6, 3.0, 0.3, std::f64::consts::PI, [0.0; 3]);
    left.index = 1;
    // Rotating by π about x flips y and z: undo z with the image normal.
    let full = Geometry {
        components: vec![right, left],
        hinges: vec![],
    };
    let sp = LatticeSpec {
        panel_length: 0.1,
        wake_relaxation: 0.99,
        mirror: false,
        strips: vec![10, 10],
        wake_panels: vec![20, 20],
    };
    let mf = AeroModel::new(&full, &sp, AeroReference::default()).unwrap();
    // The π-rotated component is upside down: its normal is −z, so the same
    // free stream gives the opposite wash and circulation, the same lift.
    let sh = mh.steady(1.0).unwrap();
    let sf = mf.steady(1.0).unwrap();
    assert!(
        (sh.cl_alpha - sf.cl_alpha).abs() < 1e-12 * sh.cl_alpha,
        "{} vs {}",
        sh.cl_alpha,
        sf.cl_alpha
    );
    for (a, b) in sh.strips.iter().zip(&sf.strips[..10]) {
        assert!((a.cl - b.cl).abs() < 1e-12);
    }
    for (a, b) in sf.strips[..10].iter().zip(&sf.strips[10..]) {
        assert!((a.cl - b.cl).abs() < 1e-12, "left/right loads differ");
        assert!((a.y + b.y).abs() < 1e-14);
    }
}

#[test]
fn folded_components_see_each_other_through_their_normals() {
    // A wing folded to θ and its image: the lift slope falls with the fold
    // and the influence on each component's own normal stays finite and
    // consistent (K_ii < 0, a lifting element induces downwash on itself).
    let case = Case::duke();
    let model = AeroModel::from_case(&case).unwrap();
    for i in 0..model.lattice.n_wing() {
        assert!(model.influence[(i, i)] < 0.0);
    }
    let base = model.steady(1.0).unwrap().cl_alpha;
    let folded = AeroModel::from_case(
        &case
            .with_overrides(&[("B.fold_angle".into(), "70".into())])
            .unwrap(),
    )
    .unwrap()
    .steady(1.0)
    .unwrap()
    .cl_alpha;
    assert!(folded < base, "{folded} vs {base}");
}

#[test]
fn marcher_satisfies_the_assembled_eq12_and_eq15() {
    // The explicit/implicit split of the marcher solves exactly
    // [A]Γᵗ⁺¹ + [B]Γᵗ = [w; 0], and its forces are P2 Γᵗ⁺¹ + P1 Γᵗ.
    let g = one(plate(1.0, 0.7, 2.0, 0.2, 0.3, [0.0, 0.1, 0.0]));
    let model =
        AeroModel::new(&g, &spec(0.125, 0.9, true, 6, 5), AeroReference::default()).unwrap();
    let pts = model.lattice.sample_points();
    let samples = ModalSamples::from_fn(&pts, 1, |_, _, p| (p[1], 0.0));
    let ds = model.discrete_system(&samples).unwrap();
    let m = model.lattice.n_wing();
    let n = model.lattice.n_state();
    let mut mar = model.marcher().unwrap();
    for t in 0..12 {
        let wash: Vec<f64> = (0..m).map(|i| ((t * 7 + i) as f64).sin()).collect();
        let prev = mar.gamma.clone();
        let f = mar.step(&wash).unwrap();
        let next = &mar.gamma;
        for i in 0..n {
            let mut r = -wash.get(i).copied().unwrap_or(0.0);
            for j in 0..n {
                r += ds.a[(i, j)] * next[j] + ds.b[(i, j)] * prev[j];
            }
            assert!(r.abs() < 1e-10, "row {i} at step {t}: residual {r}");
        }
        for (j, fj) in f.iter().enumerate() {
            let p: f64 = (0..n)
                .map(|k| ds.p2[(j, k)] * next[k] + ds.p1[(j, k)] * prev[k])
                .sum();
            assert!((p - fj).abs() < 1e-12 * (1.0 + fj.abs()));
        }
    }
}

#[test]
fn frequency_response_is_the_periodic_state_of_the_marcher() {
    // Harmonic pitch ν = cos(ωt): after the start transient has left the
    // (short, relaxed) wake the marched forces equal Re[F̂ z^{n−½}] / 2.
    let g = one(plate(1.0, 1.0, 1.5, 0.0, 0.0, [0.0; 3]));
    let model = AeroModel::new(&g, &spec(0.25, 0.5, true, 6, 8), AeroReference::default()).unwrap();
    let pts = model.lattice.sample_points();
    let samples = ModalSamples::from_fn(&pts, 1, |_, _, p| (-(p[0] - 0.25), -1.0));
    let k = 0.4;
    let fr = model.frequency_response(&samples, k).unwrap();
    let kappa = 2.0 * k / model.reference_chord;
    let phase = kappa * model.lattice.dx;
    let mut mar = model.marcher().unwrap();
    let m = model.lattice.n_wing();
    for n in 1..=300 {
        let (s, c) = (phase * n as f64).sin_cos();
        // ŵ = Re[(iκ w + ∂w/∂ζ) e^{iωt}] at t_n.
        let wash: Vec<f64> = (0..m)
            .map(|i| samples.dw_dzeta_colloc[0][i] * c - kappa * samples.w_colloc[0][i] * s)
            .collect();
        let f = mar.step(&wash).unwrap();
        if n > 250 {
            let th = phase * (n as f64 - 0.5);
            for (j, (fj, z)) in f.iter().zip(&fr.forces[0]).enumerate() {
                let expect = 0.5 * (z.re * th.cos() - z.im * th.sin());
                assert!(
                    (fj - expect).abs() < 1e-9,
                    "step {n} element {j}: {fj} vs {expect}"
                );
            }
        }
    }
}

#[test]
fn bad_lattice_input_names_the_key() {
    let text = crate::case::DUKE_TOML.replace("strips = 7 ", "");
    let case = Case::from_toml_str(&text).unwrap();
    match LatticeSpec::from_case(&case) {
        Err(crate::Error::Input { path, .. }) => assert_eq!(path, "components[1].strips"),
        other => panic!("expected an input error, got {other:?}"),
    }
    let model = AeroModel::from_case(&Case::duke()).unwrap();
    let pts = model.lattice.sample_points();
    let s = ModalSamples::from_fn(&pts, 1, |_, _, _| (1.0, 0.0));
    assert!(model.frequency_response(&s, -0.1).unwrap_err().is_input());
    let short = ModalSamples {
        w_colloc: vec![vec![0.0; 3]],
        dw_dzeta_colloc: vec![vec![0.0; 3]],
        w_vortex: vec![vec![0.0; 3]],
    };
    assert!(model.gaf(&short, &[0.1]).unwrap_err().is_input());
}
