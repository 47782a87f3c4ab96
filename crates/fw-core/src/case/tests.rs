use super::*;

fn ov(p: &str, v: &str) -> (String, String) {
    (p.to_string(), v.to_string())
}

fn err_path(r: Result<Case>) -> (String, String) {
    match r {
        Err(Error::Input { path, reason }) => (path, reason),
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn duke_parses_with_paper_values() {
    let c = Case::duke();
    assert_eq!(c.components.len(), 3);
    assert_eq!(c.components[1].name, "B");
    assert_eq!(c.components[1].hinge.as_ref().unwrap().points.len(), 5);
    assert_eq!(c.components[2].hinge.as_ref().unwrap().points.len(), 3);
    assert!((c.panel_length() - 0.01016).abs() < 1e-12);
    assert_eq!(c.support(0), Support::Clamped);
    assert_eq!(c.support(2), Support::Free);
    assert!((c.components[1].fold_angle_rad() - 30f64.to_radians()).abs() < 1e-15);
    assert_eq!(c.speeds().len(), 141);
}

#[test]
fn round_trip_through_toml() {
    let c = Case::duke();
    let again = Case::from_toml_str(&c.to_toml()).unwrap();
    assert_eq!(c, again);
}

#[test]
fn override_by_component_name() {
    let c = Case::duke()
        .with_overrides(&[ov("B.fold_angle", "70"), ov("C.hinge.stiffness", "0.35")])
        .unwrap();
    assert_eq!(c.components[1].fold_angle_deg, 70.0);
    assert_eq!(c.components[2].hinge.as_ref().unwrap().stiffness, 0.35);
    let c = Case::duke()
        .with_overrides(&[
            ov("flow.density", "1.2"),
            ov("components[2].hinge.points[1]", "0.05"),
        ])
        .unwrap();
    assert_eq!(c.flow.density, 1.2);
    assert_eq!(c.components[2].hinge.as_ref().unwrap().points[1], 0.05);
}

#[test]
fn unknown_key_names_its_path() {
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("B.thicknes", "1e-3")]));
    assert_eq!(p, "components[1].thicknes");
    assert!(r.contains("unknown key"), "{r}");
    let (p, _) = err_path(Case::duke().with_overrides(&[ov("flow.sped", "1")]));
    assert_eq!(p, "flow.sped");
}

#[test]
fn unknown_component_name_is_an_error() {
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("D.fold_angle", "1")]));
    assert_eq!(p, "D.fold_angle");
    assert!(r.contains("component"), "{r}");
}

#[test]
fn missing_key_names_its_path() {
    let text = DUKE_TOML.replace(
        "thickness = 2.54e-4     # [m] [paper] Sec. III: 0.254 mm\nroot_chord = 0.24384",
        "root_chord = 0.24384",
    );
    let (p, r) = err_path(Case::from_toml_str(&text));
    assert_eq!(p, "components[1].thickness");
    assert!(r.contains("missing"), "{r}");
}

#[test]
fn wrong_type_names_its_path() {
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("A.thickness", "\"thick\"")]));
    assert_eq!(p, "components[0].thickness");
    assert!(r.contains("invalid type"), "{r}");
}

#[test]
fn non_physical_values_are_rejected() {
    let cases = [
        ("A.thickness", "-1e-3", "components[0].thickness"),
        ("B.thickness", "0", "components[1].thickness"),
        ("B.span", "0", "components[1].span"),
        ("A.root_chord", "-0.3", "components[0].root_chord"),
        (
            "materials.aluminium.poisson_ratio",
            "0.5",
            "materials.aluminium.poisson_ratio",
        ),
        (
            "materials.lucite.poisson_ratio",
            "-1",
            "materials.lucite.poisson_ratio",
        ),
        ("C.mesh", "[0, 30]", "components[2].mesh[0]"),
        ("B.hinge.points[4]", "0.3", "components[1].hinge.points[4]"),
        (
            "C.hinge.points[0]",
            "-0.01",
            "components[2].hinge.points[0]",
        ),
        ("B.fold_angle", "90", "components[1].fold_angle"),
        ("B.root_chord", "0.2", "components[1].root_chord"),
        ("B.hinge.stiffness", "-1", "components[1].hinge.stiffness"),
        ("modes.damping_ratio", "1.5", "modes.damping_ratio"),
        ("flow.density", "0", "flow.density"),
        ("B.material", "\"steel\"", "components[1].material"),
        ("A.fold_angle", "10", "components[0].fold_angle"),
        ("B.support", "clamped", "components[1].support"),
    ];
    for (path, value, expect) in cases {
        let (p, r) = err_path(Case::duke().with_overrides(&[ov(path, value)]));
        assert_eq!(p, expect, "override {path}={value}: {r}");
    }
}

#[test]
fn sections_may_be_omitted() {
    let text = r#"
        [materials.steel]
        youngs_modulus = 200e9
        poisson_ratio = 0.3
        density = 8000.0
        [[components]]
        name = "plate"
        material = "steel"
        thickness = 0.05
        root_chord = 10.0
        tip_chord = 10.0
        span = 10.0
    "#;
    let c = Case::from_toml_str(text).unwrap();
    assert_eq!(c.modes.component_modes, 10);
    assert_eq!(c.components[0].mesh, [30, 30]);
    assert_eq!(c.support(0), Support::Clamped);
    assert!((c.panel_length() - 10.0 / 30.0).abs() < 1e-12);
}

#[test]
fn syntax_error_names_the_line() {
    let (p, r) = err_path(Case::from_toml_str("title = \"x\"\n[flow\n"));
    assert_eq!(p, "line 2");
    assert!(r.contains("TOML"), "{r}");
}

#[test]
fn bad_override_syntax() {
    assert!(parse_override("B.fold_angle").is_err());
    assert!(parse_override("=3").is_err());
    assert_eq!(
        parse_override("B.fold_angle = 70").unwrap(),
        ov("B.fold_angle", "70")
    );
    let (p, _) = err_path(Case::duke().with_overrides(&[ov("B.hinge.points[9]", "0.1")]));
    assert_eq!(p, "B.hinge.points[9]");
    let (p, _) = err_path(Case::duke().with_overrides(&[ov("B.hinge.stiffness.x", "0.1")]));
    assert_eq!(p, "B.hinge.stiffness.x");
}

#[test]
fn grid_is_inclusive_and_bounded() {
    let s = grid("flow.speeds", 5.0, 40.0, 0.25).unwrap();
    assert_eq!(s.len(), 141);
    assert_eq!(*s.last().unwrap(), 40.0);
    assert_eq!(grid("k", 1.0, 1.0, 0.5).unwrap(), vec![1.0]);
    for (a, b, h, why) in [
        (5.0, 40.0, 1e-9, "at most"),
        (5.0, 40.0, 0.0, "positive"),
        (5.0, 4.0, 1.0, "below"),
        (f64::NAN, 4.0, 1.0, "finite"),
    ] {
        let e = grid("--speeds", a, b, h).unwrap_err();
        assert!(
            e.is_input() && e.to_string().starts_with("--speeds: "),
            "{e}"
        );
        assert!(e.to_string().contains(why), "{e}");
    }
    assert_eq!(parse_grid("--vary", "0:80:10").unwrap().len(), 9);
    assert!(
        parse_grid("--vary", "0:80")
            .unwrap_err()
            .to_string()
            .contains("START:STOP:STEP")
    );
    assert!(
        parse_grid("--vary", "0:x:1")
            .unwrap_err()
            .to_string()
            .contains("\"x\"")
    );
}

/// A case file's speed grid has the same bound as `--speeds` (one grid).
#[test]
fn case_speed_grid_is_bounded() {
    let e = Case::duke()
        .with_overrides(&[("flow.speeds".into(), "[5.0, 40.0, 1e-9]".into())])
        .unwrap_err();
    assert!(
        e.to_string().starts_with("flow.speeds: ") && e.to_string().contains("at most"),
        "{e}"
    );
}

#[test]
fn structure_keys_default_to_the_converged_formulation_and_duke_pins_the_paper() {
    use crate::coupling::{HingeKinematics, Synthesis};
    let d = Case::duke();
    assert_eq!(d.modes.synthesis, Synthesis::FreeInterface);
    for c in &d.components[1..] {
        let h = c.hinge.as_ref().unwrap();
        assert_eq!(h.pad_width, 0.0);
        assert_eq!(h.kinematics, HingeKinematics::Vertical);
    }
    // Strip the three keys: the schema defaults are the converged choices.
    let text = DUKE_TOML
        .replace("synthesis = \"free_interface\"", "")
        .replace(", pad_width = 0.0, kinematics = \"vertical\"", "");
    let c = Case::from_toml_str(&text).unwrap();
    assert_eq!(c.modes.synthesis, Synthesis::ResidualFlexibility);
    let h = c.components[1].hinge.as_ref().unwrap();
    assert_eq!(h.pad_width, 0.01);
    assert_eq!(h.kinematics, HingeKinematics::ThreeD);
    let again = Case::from_toml_str(&c.to_toml()).unwrap();
    assert_eq!(c, again);
}

#[test]
fn bad_structure_keys_name_their_path() {
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("B.hinge.pad_width", "0.02")]));
    assert_eq!(p, "components[1].hinge.pad_width");
    assert!(
        r.contains(
            "pad of 0.02 m around point 0.0081 m extends beyond the hinge chord [0, 0.24384] m"
        ),
        "{r}"
    );
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("C.hinge.pad_width", "0.05")]));
    assert_eq!(p, "components[2].hinge.pad_width");
    assert!(r.contains("overlap") || r.contains("beyond"), "{r}");
    // Overlap without leaving the chord: points 0.05 and 0.058 with 0.01 m pads.
    let (p, r) = err_path(Case::duke().with_overrides(&[
        ov("C.hinge.points", "[0.02, 0.05, 0.058]"),
        ov("C.hinge.pad_width", "0.01"),
    ]));
    assert_eq!(p, "components[2].hinge.pad_width");
    assert!(r.contains("overlap"), "{r}");
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("B.hinge.pad_width", "-0.001")]));
    assert_eq!(p, "components[1].hinge.pad_width");
    assert!(r.contains("non-negative"), "{r}");
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("B.hinge.kinematics", "planar")]));
    assert_eq!(p, "components[1].hinge.kinematics");
    assert!(r.contains("vertical") && r.contains("3d"), "{r}");
    let (p, r) = err_path(Case::duke().with_overrides(&[ov("modes.synthesis", "craig_bampton")]));
    assert_eq!(p, "modes.synthesis");
    assert!(r.contains("residual_flexibility"), "{r}");
}
