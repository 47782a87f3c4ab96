//! Consistency (not validation): the converged structural formulation on
//! the duke wing.
//!
//! (1) All-flat wing (θ_B = θ_C = 0): the component mode synthesis against
//! the monolithic finite-element model of the same hinged wing
//! (`fw_tests::monolithic`, no modal truncation; regression at this mesh),
//! for the paper's formulation (free-interface modes, points) and the
//! converged one (residual-flexibility attachment modes, 0.01 m pads, 3-D
//! kinematics). (2) Mesh convergence of the converged formulation with
//! pads: the first six system modes move ≤ 1 % from 30 × 30 to 60 × 60
//! (nominal θ_B = 30°, θ_C = 0°). Named `consistency_*` for the lead's
//! consistency folder.

use fw_core::case::Case;
use fw_core::pipeline;
use fw_tests::monolithic::monolithic_frequencies;

fn ov(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

/// The duke case in the converged formulation, with extra overrides.
fn converged(extra: &[(&str, &str)]) -> Case {
    let mut o = ov(&[
        ("modes.synthesis", "residual_flexibility"),
        ("B.hinge.pad_width", "0.01"),
        ("C.hinge.pad_width", "0.01"),
        ("B.hinge.kinematics", "3d"),
        ("C.hinge.kinematics", "3d"),
    ]);
    o.extend(ov(extra));
    Case::duke().with_overrides(&o).unwrap()
}

fn system(case: &Case) -> Vec<f64> {
    let comps = pipeline::component_modes(case).unwrap();
    pipeline::system_modes(case, &comps)
        .unwrap()
        .frequencies_hz()
}

fn rel(f: &[f64], r: &[f64]) -> Vec<f64> {
    (0..6).map(|i| (f[i] - r[i]) / r[i]).collect()
}

fn fmt(e: &[f64]) -> String {
    e.iter()
        .map(|x| format!("{x:+.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn reference(case: &Case) -> Vec<f64> {
    // Penalties 1e2 and 1e3, Richardson-extrapolated (O(1/α) error).
    let f3 = monolithic_frequencies(case, 6, 1e2);
    let f4 = monolithic_frequencies(case, 6, 1e3);
    for i in 0..6 {
        assert!(((f3[i] - f4[i]) / f4[i]).abs() < 1e-4, "{f3:?} vs {f4:?}");
    }
    (0..6).map(|i| f4[i] + (f4[i] - f3[i]) / 9.0).collect()
}

#[test]
fn all_flat_duke_against_the_monolithic_model() {
    let flat = [("B.fold_angle", "0"), ("C.fold_angle", "0")];
    let paper = Case::duke().with_overrides(&ov(&flat)).unwrap();
    let conv = converged(&flat);
    let r_paper = reference(&paper);
    let r_conv = reference(&conv);
    let e_paper = rel(&system(&paper), &r_paper);
    println!("monolithic, points: {r_paper:.4?}");
    println!("monolithic, pads:   {r_conv:.4?}");
    println!("paper formulation vs points model: {}", fmt(&e_paper));
    for n in [10, 20, 40] {
        let nn = n.to_string();
        let c = converged(&[flat[0], flat[1], ("modes.component_modes", nn.as_str())]);
        let e = rel(&system(&c), &r_conv);
        println!("converged, N = {n}: {}", fmt(&e));
        if n == 10 {
            assert!(e.iter().all(|x| x.abs() < 1e-2), "N = 10: {e:?}");
        }
    }
    assert!(e_paper.iter().any(|x| x.abs() > 1e-2), "{e_paper:?}");
}

#[test]
fn converged_duke_mesh_convergence_with_pads() {
    let f30 = system(&converged(&[]));
    let f60 = system(&converged(&[
        ("A.mesh", "[60, 60]"),
        ("B.mesh", "[60, 60]"),
        ("C.mesh", "[60, 60]"),
    ]));
    let e = rel(&f30, &f60);
    println!(
        "30x30: {:.4?}\n60x60: {:.4?}\nchange: {}",
        &f30[..6],
        &f60[..6],
        fmt(&e)
    );
    assert!(e.iter().all(|x| x.abs() <= 1e-2), "{e:?}");
}
