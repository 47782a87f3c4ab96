//! `pipeline::study_modes` on the embedded duke case (Tang & Dowell 2008,
//! Figs. 7–8 vary K_A, K_B, θ_B, θ_C): each value's system frequencies equal
//! a direct run of the overridden case; a fold-angle or hinge study never
//! recomputes a plate (the component-mode method's point, Sec. I), a
//! thickness study recomputes exactly the plate it changes. Regression
//! identities, no published values.

use fw_core::case::Case;
use fw_core::pipeline;

#[test]
fn fold_angle_study_matches_direct_runs_without_recomputing_plates() {
    let base = Case::duke();
    let values = [0.0, 30.0, 60.0];
    let rep = pipeline::study_modes(&base, "C.fold_angle", &values).unwrap();
    assert_eq!(rep.parameter, "C.fold_angle");
    assert_eq!(rep.values, values);
    assert!(rep.recomputed_components.iter().all(|r| r.is_empty()));
    let comps = pipeline::component_modes(&base).unwrap();
    for (v, f) in values.iter().zip(&rep.frequencies_hz) {
        let case = base
            .with_overrides(&[("C.fold_angle".into(), v.to_string())])
            .unwrap();
        let direct = pipeline::system_modes(&case, &comps)
            .unwrap()
            .frequencies_hz();
        assert_eq!(f, &direct);
    }
    // θ_C changes the system (Fig. 8b): the first mode drops from 0° to 60°.
    assert!(rep.frequencies_hz[2][0] < rep.frequencies_hz[0][0]);
    let json = serde_json::to_value(&rep).unwrap();
    assert_eq!(json["values"].as_array().unwrap().len(), 3);
    assert!(json["frequencies_hz"][1][0].as_f64().unwrap() > 0.0);
}

#[test]
fn hinge_and_thickness_studies_recompute_only_what_they_change() {
    let base = Case::duke();
    let k = pipeline::study_modes(&base, "B.hinge.stiffness", &[0.05, 0.18, 4.0]).unwrap();
    assert!(k.recomputed_components.iter().all(|r| r.is_empty()));
    // Stiffer inboard hinge: higher first frequency (Fig. 7a).
    assert!(k.frequencies_hz[2][0] > k.frequencies_hz[0][0]);
    let t = pipeline::study_modes(&base, "C.thickness", &[2.54e-4, 3.0e-4]).unwrap();
    assert_eq!(t.recomputed_components[0], Vec::<String>::new());
    assert_eq!(t.recomputed_components[1], vec!["C".to_string()]);
    let m = pipeline::study_modes(&base, "materials.aluminium.density", &[2800.0]).unwrap();
    assert_eq!(
        m.recomputed_components[0],
        vec!["B".to_string(), "C".to_string()]
    );
    // An integer key takes integral values.
    let n = pipeline::study_modes(&base, "modes.component_modes", &[8.0]).unwrap();
    assert_eq!(n.recomputed_components[0].len(), 3);
    // Bad input names the key path and fails before any plate is computed.
    let e = pipeline::study_modes(&base, "B.fold_angle", &[30.0, 95.0]).unwrap_err();
    assert!(e.is_input(), "{e}");
    assert!(pipeline::study_modes(&base, "B.fold_angle", &[]).is_err());
}
