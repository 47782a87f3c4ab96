//! The duke wing against an independent whole-wing shell finite-element
//! model: CalculiX 2.20, S8R shells, the same pad hinge model (0.01 m pads
//! around every attachment point, the three translations tied over each
//! pad, the torsional spring K = 0.18 N m/rad on the pad-averaged rotation
//! about the hinge axis), θ_B = 30° with θ_C = 0°, 30°, 60°, and all flat.
//!
//! Reference: tests/data/shell_fe_duke (decks, generator, provenance);
//! `reference.json` holds the mesh-converged frequencies (Richardson
//! extrapolation from 10, 5 and 2.5 mm meshes, ±0.15 % on modes 1–2,
//! ±0.1 % above, checked on a 1.67 mm mesh). Not a published table: an
//! independent FE code on the reconstructed geometry, with its
//! verification (Leissa's square cantilever, a continuous plate against the
//! same plate hinged along a line, an analytic spring test) in that
//! folder's README.
//!
//! foldwing: the duke case with the converged formulation
//! (`modes.synthesis = "residual_flexibility"`, `hinge.pad_width = 0.01`,
//! `hinge.kinematics = "3d"`, 10 elastic modes per component, the duke
//! meshes), held to 2 % on the first six modes (issue 13). The paper's
//! formulation (the duke case as embedded) is reported beside it in
//! docs/validation.md, not asserted.

use fw_core::case::Case;
use fw_core::pipeline;

/// The four configurations of the reference: (θ_B, θ_C) [deg] and the key
/// of `reference.json`.
pub const CONFIGS: [(f64, f64, &str); 4] = [
    (30.0, 0.0, "thetaB=30,thetaC=0"),
    (30.0, 30.0, "thetaB=30,thetaC=30"),
    (30.0, 60.0, "thetaB=30,thetaC=60"),
    (0.0, 0.0, "thetaB=0,thetaC=0"),
];

/// Modes compared.
pub const MODES: usize = 6;

/// The converged shell-FE frequencies [Hz] of configuration `key`.
pub fn shell_fe(key: &str) -> Vec<f64> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/shell_fe_duke/reference.json");
    let text = std::fs::read_to_string(&path).expect("tests/data/shell_fe_duke/reference.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("reference.json parses");
    v["duke"]["configs"][key]["converged_hz"]
        .as_array()
        .unwrap_or_else(|| panic!("{key}: converged_hz in reference.json"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The duke case at (θ_B, θ_C) [deg], in the paper's formulation
/// (`converged = false`, the embedded case) or the converged one.
pub fn duke(theta_b: f64, theta_c: f64, converged: bool) -> Case {
    let mut o: Vec<(String, String)> = vec![
        ("B.fold_angle".into(), format!("{theta_b}")),
        ("C.fold_angle".into(), format!("{theta_c}")),
    ];
    if converged {
        for (k, v) in [
            ("modes.synthesis", "\"residual_flexibility\""),
            ("B.hinge.pad_width", "0.01"),
            ("C.hinge.pad_width", "0.01"),
            ("B.hinge.kinematics", "\"3d\""),
            ("C.hinge.kinematics", "\"3d\""),
        ] {
            o.push((k.into(), v.into()));
        }
    }
    Case::duke().with_overrides(&o).unwrap()
}

/// The system frequencies [Hz] of a case.
pub fn frequencies(case: &Case) -> Vec<f64> {
    let comps = pipeline::component_modes(case).unwrap();
    pipeline::system_modes(case, &comps)
        .unwrap()
        .frequencies_hz()
}

#[test]
fn converged_duke_matches_the_shell_fe_model() {
    for (tb, tc, key) in CONFIGS {
        let reference = shell_fe(key);
        let f = frequencies(&duke(tb, tc, true));
        for i in 0..MODES {
            let e = f[i] / reference[i] - 1.0;
            eprintln!(
                "θ_B = {tb}°, θ_C = {tc}°, mode {}: foldwing {:.3} Hz, shell FE {:.3} Hz ({:+.2} %)",
                i + 1,
                f[i],
                reference[i],
                100.0 * e
            );
            assert!(
                e.abs() <= 0.02,
                "{key} mode {}: {} vs {}",
                i + 1,
                f[i],
                reference[i]
            );
        }
    }
}
