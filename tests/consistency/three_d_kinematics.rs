//! Consistency (not validation): 3-D hinge kinematics.
//!
//! A folded chain A–B–C with θ_B = θ_C = 40° (no kink at B–C) and a B–C
//! hinge made continuous — ten contiguous 0.01 m pads over the whole
//! 0.1 m chord, each 10³ N m/rad — must approach the two-component chain
//! A–(BC) with B and C merged into one plate of span l_B + l_C at the same
//! fold angle (same mesh density). Reference: that merged chain computed
//! by the same synthesis (regression at this mesh, not a published value).
//! With `kinematics = "3d"` the first six frequencies agree within 1 %.
//! Named `consistency_*` for the lead's consistency folder.

use fw_core::case::Case;
use fw_core::pipeline;

fn plate(name: &str, span: f64, ny: usize, fold: f64, hinge: &str) -> String {
    format!(
        r#"
[[components]]
name = "{name}"
material = "al"
thickness = 1e-3
root_chord = 0.1
tip_chord = 0.1
span = {span}
mesh = [10, {ny}]
fold_angle = {fold}
{hinge}
"#
    )
}

fn case(merged: bool) -> Case {
    let head = r#"
[modes]
component_modes = 10
[materials.al]
youngs_modulus = 69e9
poisson_ratio = 0.33
density = 2700.0
[[components]]
name = "A"
material = "al"
thickness = 3e-3
root_chord = 0.1
tip_chord = 0.1
span = 0.05
mesh = [10, 5]
"#;
    let ab = "hinge = { stiffness = 0.5, points = [0.01, 0.05, 0.09], pad_width = 0.01, kinematics = \"3d\" }";
    let pts: Vec<String> = (0..10)
        .map(|i| format!("{}", 0.005 + 0.01 * i as f64))
        .collect();
    let bc = format!(
        "hinge = {{ stiffness = 1e3, points = [{}], pad_width = 0.01, kinematics = \"3d\" }}",
        pts.join(", ")
    );
    let text = if merged {
        format!("{head}{}", plate("BC", 0.2, 20, 40.0, ab))
    } else {
        format!(
            "{head}{}{}",
            plate("B", 0.1, 10, 40.0, ab),
            plate("C", 0.1, 10, 40.0, &bc)
        )
    };
    Case::from_toml_str(&text).unwrap()
}

fn frequencies(c: &Case) -> Vec<f64> {
    let comps = pipeline::component_modes(c).unwrap();
    pipeline::system_modes(c, &comps).unwrap().frequencies_hz()
}

#[test]
fn unkinked_stiff_hinge_approaches_the_merged_plate() {
    let chain = frequencies(&case(false));
    let merged = frequencies(&case(true));
    let e: Vec<f64> = (0..6).map(|i| (chain[i] - merged[i]) / merged[i]).collect();
    println!(
        "chain  {:.3?}\nmerged {:.3?}\nerror  {e:.3?}",
        &chain[..6],
        &merged[..6]
    );
    assert!(e.iter().all(|x| x.abs() < 1e-2), "{e:?}");
}
