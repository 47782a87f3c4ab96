//! Convergence of the duke lattice with element size Δx, wake length and
//! wake relaxation factor α (regression at these meshes, not published
//! values; the paper gives none).
//!
//! Quantities: the steady CLα, and the GAF matrix G(k) of three rigid
//! test modes of the whole folded wing (plunge, pitch about the root
//! quarter chord, and a roll-like spanwise ramp, each as a normal
//! displacement of its component plane) at the duke case's flutter reduced
//! frequencies k = ω c_ref/(2U) ≈ 0.05–0.3 (c_ref = 30.48 cm). The error of a
//! wake of length L is ‖G_L − G_ref‖_F / ‖G_ref‖_F against a 48 c_ref wake (α = 0.99).
//!
//! Findings (printed by the tests; asserted where stated):
//! - Δx → Δx/2 (strips doubled too) changes CLα by < 3 % (asserted).
//! - Wake length: the wing is short (0.4 m semi-span), so beyond a couple of
//!   spans the wake's influence decays like a dipole's and the GAF converge
//!   fast: error 2.9 % / 0.63 % / 0.07 % at L = 1 / 2 / 4 c_ref (worst k).
//!   **1 % accuracy over k = 0.05–0.3 needs L ≥ 2 c_ref = 0.61 m = 60 Δx**
//!   behind every strip (asserted: 2 c_ref within 1 % at every k, 1 c_ref
//!   not). The paper's own counts 60/48/30 (2, 1.6, 1 c_ref behind A, B, C)
//!   give 1.3 % at k = 0.2–0.3 (asserted < 2 %, regression at this mesh).
//! - Relaxation (Hall): it matters. Without it (α = 1) the truncated wake's
//!   starting-vortex row makes the error 5.7 % at 1 c_ref and 1.8 % at
//!   2 c_ref; α = 0.9–0.99 cuts it to 0.5–1.6 % and 0.3–0.8 % (α = 0.95 best
//!   here). Asserted: every α in [0.9, 0.99] beats α = 1 at both lengths and
//!   is within 1 % at 2 c_ref.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec, ModalSamples};
use fw_core::case::Case;
use fw_core::geometry::Geometry;

const KS: [f64; 4] = [0.05, 0.1, 0.2, 0.3];

fn model(case: &Case, dx_scale: usize, wake: &dyn Fn(usize) -> usize, alpha: f64) -> AeroModel {
    let g = Geometry::from_case(case);
    let mut spec = LatticeSpec::from_case(case).unwrap();
    spec.panel_length /= dx_scale as f64;
    spec.strips.iter_mut().for_each(|s| *s *= dx_scale);
    spec.wake_panels = (0..spec.wake_panels.len()).map(wake).collect();
    spec.wake_relaxation = alpha;
    AeroModel::new(&g, &spec, AeroReference::default()).unwrap()
}

/// Plunge, pitch about x = c_ref/4 and a spanwise ramp, as normal
/// displacements of each component plane.
fn test_modes(m: &AeroModel) -> ModalSamples {
    let lat = &m.lattice;
    let mut s = ModalSamples::default();
    let xp = 0.25 * m.reference_chord;
    for r in 0..3 {
        let mode = |p: fw_core::geometry::Vec3, nz: f64| -> (f64, f64) {
            match r {
                0 => (nz, 0.0),
                1 => (-(p[0] - xp) * nz, -nz),
                _ => (p[1] / 0.4 * nz, 0.0),
            }
        };
        let (w, d): (Vec<f64>, Vec<f64>) = lat
            .wing
            .iter()
            .map(|e| mode(e.collocation, e.normal[2]))
            .unzip();
        s.w_colloc.push(w);
        s.dw_dzeta_colloc.push(d);
        s.w_vortex.push(
            lat.wing
                .iter()
                .map(|e| mode(e.vortex_point, e.normal[2]).0)
                .collect(),
        );
    }
    s
}

fn gafs(m: &AeroModel) -> Vec<Vec<(f64, f64)>> {
    let s = test_modes(m);
    m.gaf(&s, &KS)
        .unwrap()
        .iter()
        .map(|g| {
            g.re.iter()
                .flatten()
                .zip(g.im.iter().flatten())
                .map(|(a, b)| (*a, *b))
                .collect()
        })
        .collect()
}

fn rel_err(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    let num: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x.0 - y.0).powi(2) + (x.1 - y.1).powi(2))
        .sum();
    let den: f64 = b.iter().map(|y| y.0 * y.0 + y.1 * y.1).sum();
    (num / den).sqrt()
}

#[test]
fn steady_lift_slope_converges_with_dx() {
    let case = Case::duke();
    let c1 = model(&case, 1, &|c| [60, 48, 30][c], 0.99)
        .steady(1.0)
        .unwrap()
        .cl_alpha;
    let c2 = model(&case, 2, &|c| [120, 96, 60][c], 0.99)
        .steady(1.0)
        .unwrap()
        .cl_alpha;
    println!(
        "duke CLα: Δx = 1.016 cm: {c1:.4}; Δx/2: {c2:.4} ({:+.2} %)",
        100.0 * (c1 / c2 - 1.0)
    );
    assert!(((c1 - c2) / c2).abs() < 0.03);
}

#[test]
fn wake_length_and_relaxation_for_one_percent_gaf() {
    let case = Case::duke();
    let per_cref = 30; // c_ref / Δx
    let reference = gafs(&model(&case, 1, &|_| 48 * per_cref, 0.99));
    println!("wake length [c_ref]  error at k = {KS:?}");
    let paper = gafs(&model(&case, 1, &|c| [60, 48, 30][c], 0.99));
    let e: Vec<f64> = (0..KS.len())
        .map(|i| rel_err(&paper[i], &reference[i]))
        .collect();
    println!("paper 60/48/30      {e:.4?}");
    assert!(e.iter().all(|e| *e < 0.02), "paper wake: {e:?}");
    let mut errors = Vec::new();
    for l in [1usize, 2, 4, 8, 16, 24] {
        let g = gafs(&model(&case, 1, &|_| l * per_cref, 0.99));
        let e: Vec<f64> = (0..KS.len())
            .map(|i| rel_err(&g[i], &reference[i]))
            .collect();
        println!("{l:3}                 {e:.4?}");
        errors.push((l, e));
    }
    let at = |l: usize| errors.iter().find(|x| x.0 == l).unwrap().1.clone();
    assert!(at(2).iter().all(|e| *e < 0.01), "2 c_ref: {:?}", at(2));
    assert!(at(1).iter().any(|e| *e > 0.01), "1 c_ref: {:?}", at(1));
    assert!(
        at(4).iter().zip(&at(2)).all(|(a, b)| a < b),
        "error falls with L"
    );

    println!("relaxation α at 1 c_ref and 2 c_ref wakes:");
    let run = |alpha: f64| -> (Vec<f64>, Vec<f64>) {
        let short = gafs(&model(&case, 1, &|_| per_cref, alpha));
        let long = gafs(&model(&case, 1, &|_| 2 * per_cref, alpha));
        (
            (0..KS.len())
                .map(|i| rel_err(&short[i], &reference[i]))
                .collect(),
            (0..KS.len())
                .map(|i| rel_err(&long[i], &reference[i]))
                .collect(),
        )
    };
    let (s1, l1) = run(1.0);
    println!("α =    1: 1 c_ref {s1:.4?}   2 c_ref {l1:.4?}");
    for alpha in [0.9, 0.95, 0.99] {
        let (es, el) = run(alpha);
        println!("α = {alpha:4}: 1 c_ref {es:.4?}   2 c_ref {el:.4?}");
        assert!(el.iter().all(|e| *e < 0.01), "α = {alpha}, 2 c_ref: {el:?}");
        assert!(
            es.iter().zip(&s1).all(|(a, b)| a < b),
            "α = {alpha} vs 1 at 1 c_ref"
        );
        assert!(
            el.iter().zip(&l1).all(|(a, b)| a < b),
            "α = {alpha} vs 1 at 2 c_ref"
        );
    }
}
