//! Consistency (not validation): the hinged split plate.
//!
//! A square aluminium cantilever (a = 0.2 m, h = 1 mm, clamped root) cut at
//! mid-length into two halves a × a/2 (mesh 20 × 10 each), rejoined by 21
//! attachment points (or pads) at s_i = a (i + ½)/21 along the cut, each
//! with torsional stiffness K_j = K* D / 21, i.e. a hinge of distributed
//! stiffness k = K* D / a (K* = k a / D = 1, 10, 100).
//!
//! Reference: the monolithic finite-element model of the same hinged plate
//! (`fw_tests::monolithic`: both halves in one pencil, translations tied
//! and springs on the (pad-averaged) rotations directly in the assembled
//! stiffness, solved by Lanczos without modal truncation) — regression at
//! this mesh, not a published value. Compared: the component mode
//! synthesis with 10/20/40 elastic modes per component, in the paper's
//! free-interface formulation and in the residual-flexibility one.
//!
//! Asserted: the residual-flexibility synthesis is within 1 % of the
//! monolithic model in the first six modes at 10 modes per component, for
//! every K* and for points and pads; it is never worse than free-interface
//! at the same N; free-interface at 10 modes is measurably off (> 1 % in
//! some mode), so the comparison can fail. Tests named `consistency_*` go
//! to the consistency folder once the lead creates it.

use fw_core::case::Case;
use fw_core::pipeline;
use fw_tests::monolithic::monolithic_frequencies;

const A: f64 = 0.2;
const H: f64 = 1e-3;

fn flexural_rigidity() -> f64 {
    69e9 * H.powi(3) / (12.0 * (1.0 - 0.33f64 * 0.33))
}

fn split(kstar: f64, modes: usize, synthesis: &str, pad: f64, kinematics: &str) -> Case {
    let kj = kstar * flexural_rigidity() / 21.0;
    let points: Vec<String> = (0..21)
        .map(|i| format!("{}", A * (i as f64 + 0.5) / 21.0))
        .collect();
    Case::from_toml_str(&format!(
        r#"
[modes]
component_modes = {modes}
synthesis = "{synthesis}"
[materials.al]
youngs_modulus = 69e9
poisson_ratio = 0.33
density = 2700.0
[[components]]
name = "inner"
material = "al"
thickness = {H}
root_chord = {A}
tip_chord = {A}
span = {half}
mesh = [20, 10]
[[components]]
name = "outer"
material = "al"
thickness = {H}
root_chord = {A}
tip_chord = {A}
span = {half}
mesh = [20, 10]
hinge = {{ stiffness = {kj}, points = [{pts}], pad_width = {pad}, kinematics = "{kinematics}" }}
"#,
        half = A / 2.0,
        pts = points.join(", "),
    ))
    .unwrap()
}

fn synthesis_frequencies(case: &Case) -> Vec<f64> {
    let comps = pipeline::component_modes(case).unwrap();
    pipeline::system_modes(case, &comps)
        .unwrap()
        .frequencies_hz()
}

fn errors(f: &[f64], r: &[f64]) -> Vec<f64> {
    (0..6).map(|i| (f[i] - r[i]) / r[i]).collect()
}

fn fmt(e: &[f64]) -> String {
    e.iter()
        .map(|x| format!("{x:+.1e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn run(pad: f64, kinematics: &str) {
    let mut fi_worst_at_10 = 0.0f64;
    for kstar in [1.0, 10.0, 100.0] {
        let probe = split(kstar, 10, "free_interface", pad, kinematics);
        // The penalty error is O(1/α): Richardson-extrapolate penalties 1e3
        // and 1e4 (1e5 and beyond drive cond(K − σM) past the Lanczos
        // residual floor); their difference (≤ 1e-4, asserted) bounds it.
        let f3 = monolithic_frequencies(&probe, 6, 1e3);
        let f4 = monolithic_frequencies(&probe, 6, 1e4);
        for i in 0..6 {
            assert!(
                ((f3[i] - f4[i]) / f4[i]).abs() < 1e-4,
                "penalty not converged: {f3:?} vs {f4:?}"
            );
        }
        let check: Vec<f64> = (0..6).map(|i| f4[i] + (f4[i] - f3[i]) / 9.0).collect();
        let reference = &check;
        println!("K* = {kstar}: monolithic {reference:.3?}");
        for n in [10, 20, 40] {
            let fi = errors(
                &synthesis_frequencies(&split(kstar, n, "free_interface", pad, kinematics)),
                &check,
            );
            let rf = errors(
                &synthesis_frequencies(&split(kstar, n, "residual_flexibility", pad, kinematics)),
                &check,
            );
            println!("  N = {n:2} free_interface       {}", fmt(&fi));
            println!("  N = {n:2} residual_flexibility {}", fmt(&rf));
            let wf = fi.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let wr = rf.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if n == 10 {
                fi_worst_at_10 = fi_worst_at_10.max(wf);
                assert!(
                    wr < 1e-2,
                    "K* = {kstar}, N = 10: residual flexibility {rf:?}"
                );
            }
            assert!(
                wr <= wf * (1.0 + 1e-6) + 1e-6,
                "K* = {kstar}, N = {n}: {rf:?} vs {fi:?}"
            );
        }
    }
    assert!(
        fi_worst_at_10 > 1e-2,
        "free-interface unexpectedly converged: {fi_worst_at_10}"
    );
}

#[test]
fn split_plate_points_vertical() {
    run(0.0, "vertical");
}

#[test]
fn split_plate_pads_vertical() {
    run(0.5 * A / 21.0, "vertical");
}

#[test]
fn split_plate_points_3d() {
    run(0.0, "3d");
}
