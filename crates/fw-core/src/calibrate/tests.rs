//! Unit tests of the calibration: parsing, the synthetic round trip (three
//! inputs recovered to 1e-4 from a 20 % offset start), the non-identifiable
//! pair E, ρ flagged, bad input naming the key, the calibrated TOML.

use super::*;
use crate::report::calibration::CalibrationWarning;

/// The duke case on 10 × 10 plate meshes (cheap; a consistency test of the
/// fit, not of the structure).
fn coarse_duke() -> Case {
    Case::from_toml_str(&coarse_duke_toml()).unwrap()
}

fn coarse_duke_toml() -> String {
    crate::case::DUKE_TOML.replace("mesh = [30, 30]", "mesh = [10, 10]")
}

fn data_from(case: &Case, configs: &[(&str, f64)], n: usize) -> MeasuredData {
    let mut text = String::from("title = \"synthetic\"\nsource = \"the model itself\"\n");
    for (name, theta) in configs {
        let c = case
            .with_overrides(&[("C.fold_angle".into(), format!("{theta}"))])
            .unwrap();
        let m = pipeline::component_modes(&c).unwrap();
        let f = elastic_frequencies(&c, &m).unwrap();
        let list: Vec<String> = f[..n].iter().map(|x| format!("{x:?}")).collect();
        text.push_str(&format!(
            "[[configurations]]\nname = \"{name}\"\nset = {{ \"C.fold_angle\" = {theta:?} }}\nfrequencies_hz = [{}]\n",
            list.join(", ")
        ));
    }
    MeasuredData::from_toml_str(&text).unwrap()
}

#[test]
fn free_parameters_parse_and_reject_bad_forms() {
    let f = FreeParameter::parse_list("B.span=0.1:0.3,C.span=0.05:0.2:0.1").unwrap();
    assert_eq!(f.len(), 2);
    assert_eq!((f[0].lower, f[0].upper, f[0].start), (0.1, 0.3, None));
    assert_eq!(f[1].start, Some(0.1));
    let e = FreeParameter::parse("B.span=0.1").unwrap_err();
    assert!(e.is_input() && e.to_string().starts_with("B.span:"), "{e}");
    assert!(
        FreeParameter::parse("B.span=a:1")
            .unwrap_err()
            .to_string()
            .contains("\"a\"")
    );
}

#[test]
fn value_at_reads_real_keys_and_names_the_bad_ones() {
    let c = Case::duke();
    assert_eq!(value_at(&c, "B.span").unwrap(), 0.1778);
    assert_eq!(value_at(&c, "materials.aluminium.density").unwrap(), 2700.0);
    assert_eq!(value_at(&c, "C.hinge.stiffness").unwrap(), 0.18);
    for (path, why) in [
        ("B.spam", "no such key"),
        ("B.mesh[0]", "integer"),
        ("B.material", "not a numeric"),
        ("materials.steel.density", "no such key"),
    ] {
        let e = value_at(&c, path).unwrap_err();
        assert!(
            e.is_input() && e.to_string().starts_with(path) && e.to_string().contains(why),
            "{e}"
        );
    }
}

#[test]
fn bad_bounds_and_starts_are_input_errors_naming_the_key() {
    let c = coarse_duke();
    let data = data_from(&c, &[("a", 0.0)], 3);
    let p = CalibrationParams::default();
    for (free, why) in [
        ("B.span=0.3:0.1", "must be below"),
        ("B.span=0.2:0.3", "outside the open bounds"),
        ("B.span=0.1:0.3:0.35", "outside the open bounds"),
        ("B.span=-0.1:0.3", "lower bound"),
        ("B.fold_anglex=0:1", "no such key"),
    ] {
        let f = FreeParameter::parse_list(free).unwrap();
        let e = calibrate(&c, &data, &f, &p).unwrap_err();
        assert!(e.is_input() && e.to_string().contains(why), "{free}: {e}");
        assert!(e.to_string().starts_with(&f[0].path), "{e}");
    }
}

/// Synthetic round trip (a consistency test): three inputs of the coarse
/// duke case perturbed, its own frequencies at θ_C = 0° and 30° taken as
/// "measured", the inputs recovered to 1e-4 relative from a start 20 %
/// off each.
#[test]
fn synthetic_round_trip_recovers_three_inputs() {
    let base = coarse_duke();
    let truth = [
        ("B.span", 0.16),
        ("C.span", 0.165),
        ("materials.aluminium.youngs_modulus", 72.0e9),
    ];
    let values: Vec<(String, toml::Value)> = truth
        .iter()
        .map(|(k, v)| (k.to_string(), toml::Value::Float(*v)))
        .collect();
    let true_case = base.with_values(&values).unwrap();
    let data = data_from(&true_case, &[("0", 0.0), ("30", 30.0)], 5);
    let free: Vec<FreeParameter> = truth
        .iter()
        .map(|(k, v)| FreeParameter {
            path: k.to_string(),
            lower: 0.6 * v,
            upper: 1.5 * v,
            start: Some(1.2 * v),
        })
        .collect();
    let params = CalibrationParams {
        global_samples: 0,
        ..CalibrationParams::default()
    };
    let cal = calibrate(&base, &data, &free, &params).unwrap();
    for ((k, v), p) in truth.iter().zip(&cal.report.parameters) {
        let e = p.value / v - 1.0;
        assert!(
            e.abs() < 1e-4,
            "{k}: fitted {} vs true {v} ({e:+.2e})",
            p.value
        );
    }
    assert_eq!(cal.report.rank, 3);
    assert!(
        cal.report.rms_log_residual < 1e-6,
        "{}",
        cal.report.rms_log_residual
    );
    assert!(cal.report.warnings.is_empty(), "{:?}", cal.report.warnings);
    // The calibrated TOML keeps the duke labels and parses back to the case.
    let text = calibrated_toml(&coarse_duke_toml(), &cal.case, &cal.report, "synthetic").unwrap();
    assert_eq!(Case::from_toml_str(&text).unwrap(), cal.case);
    let span = text
        .lines()
        .find(|l| l.trim_start().starts_with("span = ") && l.contains("was 0.1778"))
        .unwrap();
    assert!(
        span.contains("[calibrated]") && span.contains("was 0.1778"),
        "{span}"
    );
    assert!(text.contains("[paper] Sec. III: 2.38 mm"));
}

/// A single aluminium cantilever: every frequency scales as √(E/ρ), so E
/// and ρ free together are one parameter: flagged rank 1 of 2, no standard
/// errors.
#[test]
fn e_and_rho_together_are_flagged_non_identifiable() {
    let case = Case::from_toml_str(
        "[materials.al]\nyoungs_modulus = 69.0e9\npoisson_ratio = 0.33\ndensity = 2700.0\n\
         [[components]]\nname = \"P\"\nmaterial = \"al\"\nthickness = 1.0e-3\nroot_chord = 0.1\n\
         tip_chord = 0.1\nspan = 0.2\nmesh = [8, 8]\n",
    )
    .unwrap();
    let m = pipeline::component_modes(&case).unwrap();
    let f = elastic_frequencies(&case, &m).unwrap();
    let text = format!(
        "[[configurations]]\nname = \"plate\"\nfrequencies_hz = [{}, {}, {}, {}]\n",
        f[0] * 1.01,
        f[1] * 1.01,
        f[2] * 1.01,
        f[3] * 1.01
    );
    let data = MeasuredData::from_toml_str(&text).unwrap();
    let free = FreeParameter::parse_list(
        "materials.al.youngs_modulus=60e9:80e9,materials.al.density=2400:3000",
    )
    .unwrap();
    let params = CalibrationParams {
        global_samples: 0,
        ..CalibrationParams::default()
    };
    let cal = calibrate(&case, &data, &free, &params).unwrap();
    let r = &cal.report;
    assert_eq!(r.rank, 1, "singular values {:?}", r.singular_values);
    assert!(r.correlation.is_none());
    assert!(r.parameters.iter().all(|p| p.standard_error.is_none()));
    let w = r
        .warnings
        .iter()
        .find_map(|w| match w {
            CalibrationWarning::RankDeficient {
                rank, direction, ..
            } => Some((*rank, direction.clone())),
            _ => None,
        })
        .expect("rank-deficiency warning");
    assert_eq!(w.0, 1);
    // The undetermined direction is E and ρ changing together (equal
    // relative changes leave E/ρ fixed).
    assert!(
        (w.1[0].abs() - w.1[1].abs()).abs() < 1e-3 && w.1[0] * w.1[1] > 0.0,
        "{:?}",
        w.1
    );
    // The fit still matches E/ρ: every mode to 1e-6.
    assert!(r.rms_log_residual < 1e-6, "{}", r.rms_log_residual);
}

#[test]
fn no_convergence_is_an_error_with_the_best_point() {
    let base = coarse_duke();
    let data = data_from(&base, &[("0", 0.0)], 4);
    let free = FreeParameter::parse_list("B.span=0.1:0.3:0.25,C.span=0.1:0.3:0.25").unwrap();
    let params = CalibrationParams {
        global_samples: 0,
        patience: 1,
        ..CalibrationParams::default()
    };
    let e = calibrate(&base, &data, &free, &params).unwrap_err();
    match &e {
        Error::CalibrationNoConvergence { best, cost, .. } => {
            assert_eq!(best.len(), 2);
            assert!(cost.is_finite());
        }
        other => panic!("expected no convergence, got {other}"),
    }
    assert!(e.to_string().contains("best point found: B.span = "), "{e}");
}

#[test]
fn measured_file_errors_name_the_key() {
    for (text, key) in [
        (
            "[[configurations]]\nname = \"a\"\nfrequencies_hz = [1.0, -2.0]\n",
            "configurations[0].frequencies_hz[1]",
        ),
        (
            "[[configurations]]\nname = \"a\"\n",
            "configurations[0].frequencies_hz",
        ),
        (
            "[[configurations]]\nname = \"a\"\nfrequencies_hz = [1.0]\nmodel_modes = [1, 2]\n",
            "configurations[0].model_modes",
        ),
        (
            "[[configurations]]\nname = \"a\"\nfrequencies_hz = [1.0]\nfoo = 1\n",
            "configurations[0].foo",
        ),
        ("configurations = []\n", "configurations"),
        ("[[configurations]\n", "line 1"),
    ] {
        let e = MeasuredData::from_toml_str(text).unwrap_err();
        assert!(
            e.is_input() && e.to_string().starts_with(key),
            "{text:?}: {e}"
        );
    }
}

#[test]
fn halton_points_are_the_radical_inverse() {
    assert_eq!(halton(1, 2), 0.5);
    assert_eq!(halton(3, 2), 0.75);
    assert!((halton(5, 3) - 7.0 / 9.0).abs() < 1e-15);
}

/// Measured shapes at named points pair by MAC where frequencies mislead
/// (a consistency test): the coarse duke case's own modes 1–5 at θ_C = 0°
/// sampled at eight points of A, B and C, with the frequencies of modes 3
/// and 4 exchanged (a synthetic mode-order swap). By frequency the two are
/// paired crosswise; with the shapes every measured mode finds its own
/// model mode, with MAC 1.
#[test]
fn measured_shapes_pair_by_mac_through_a_mode_order_swap() {
    let case = coarse_duke();
    let points: [(&str, &str, [f64; 2]); 8] = [
        ("a_tip_le", "A", [0.0, 1.0]),
        ("b_mid_le", "B", [0.1, 0.5]),
        ("b_mid_te", "B", [0.9, 0.5]),
        ("b_tip_le", "B", [0.0, 1.0]),
        ("b_tip_te", "B", [1.0, 1.0]),
        ("c_mid", "C", [0.5, 0.5]),
        ("c_tip_le", "C", [0.0, 1.0]),
        ("c_tip_te", "C", [1.0, 1.0]),
    ];
    let index: Vec<(usize, [f64; 2])> = points
        .iter()
        .map(|(_, c, x)| (case.component_index(c).unwrap(), *x))
        .collect();
    let m = pipeline::component_modes(&case).unwrap();
    let own = elastic_modes(&case, &m, Some(&index)).unwrap();
    let w = own.shapes.unwrap();
    let mut f = own.freqs[..5].to_vec();
    f.swap(2, 3);
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let shapes: Vec<String> = (0..5)
        .map(|r| {
            let cells: Vec<String> = points
                .iter()
                .zip(&w[r])
                .map(|((n, _, _), v)| format!("{n} = {:?}", -3.0 * v))
                .collect();
            format!("{{ {} }}", cells.join(", "))
        })
        .collect();
    let mut text = format!(
        "[[configurations]]\nname = \"0\"\nset = {{ \"C.fold_angle\" = 0.0 }}\nfrequencies_hz = [{}]\n",
        list(&f)
    );
    let by_frequency = MeasuredData::from_toml_str(&text).unwrap();
    text.push_str(&format!("shapes = [{}]\n", shapes.join(", ")));
    for (n, c, x) in &points {
        text.push_str(&format!(
            "[[points]]\nname = \"{n}\"\ncomponent = \"{c}\"\nposition = [{:?}, {:?}]\n",
            x[0], x[1]
        ));
    }
    let by_mac = MeasuredData::from_toml_str(&text).unwrap();
    let p = CalibrationParams::default();
    let modes = |d: &MeasuredData| -> Vec<usize> {
        compare(&case, d, &p).unwrap()[0]
            .modes
            .iter()
            .map(|r| r.model_mode)
            .collect()
    };
    assert_eq!(modes(&by_frequency), vec![1, 2, 4, 3, 5]);
    assert_eq!(modes(&by_mac), vec![1, 2, 3, 4, 5]);
    for r in &compare(&case, &by_mac, &p).unwrap()[0].modes {
        let mac = r.mac.unwrap();
        assert!((mac - 1.0).abs() < 1e-9, "MAC {mac}");
    }
    assert!(
        compare(&case, &by_frequency, &p).unwrap()[0]
            .modes
            .iter()
            .all(|r| r.mac.is_none())
    );
}

#[test]
fn measured_shape_errors_name_the_key() {
    let head = "[[configurations]]\nname = \"a\"\nfrequencies_hz = [1.0, 2.0]\n";
    let point = "[[points]]\nname = \"p\"\ncomponent = \"C\"\nposition = [0.5, 1.0]\n";
    for (text, key) in [
        (
            format!("{head}shapes = [{{ p = 1.0 }}]\n{point}"),
            "configurations[0].shapes",
        ),
        (
            format!("{head}shapes = [{{ p = 1.0 }}, {{ q = 1.0 }}]\n{point}"),
            "configurations[0].shapes[1].q",
        ),
        (
            format!("{head}shapes = [{{ p = 1.0 }}, {{ p = 0.0 }}]\n{point}"),
            "configurations[0].shapes[1]",
        ),
        (
            format!("{head}{}", point.replace("1.0]", "1.5]")),
            "points[0].position[1]",
        ),
        (format!("{head}{point}{point}"), "points[1].name"),
        (format!("{head}{point}height = 2\n"), "points[0].height"),
    ] {
        let e = MeasuredData::from_toml_str(&text).unwrap_err();
        assert!(
            e.is_input() && e.to_string().starts_with(key),
            "{text:?}: {e}"
        );
    }
    // A point on a component the case does not have.
    let data = MeasuredData::from_toml_str(&format!(
        "{head}shapes = [{{ p = 1.0 }}, {{ p = 2.0 }}]\n{}",
        point.replace("\"C\"", "\"D\"")
    ))
    .unwrap();
    let e = compare(&coarse_duke(), &data, &CalibrationParams::default()).unwrap_err();
    assert!(e.to_string().starts_with("points[0].component"), "{e}");
}

/// The cache's exact E, ρ rescaling (the calibration's shortcut) against a
/// new solve, on the coarse duke case in the converged formulation
/// (attachment and in-plane modes in B and C): frequencies to 1e-9,
/// mass-normalised shapes to 1e-6 of their largest entry (up to sign).
#[test]
fn a_rescaled_basis_equals_a_new_solve() {
    let over = |c: &Case, kv: &[(&str, &str)]| {
        let o: Vec<(String, String)> = kv
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        c.with_overrides(&o).unwrap()
    };
    let base = over(
        &coarse_duke(),
        &[
            ("modes.synthesis", "\"residual_flexibility\""),
            ("B.hinge.pad_width", "0.01"),
            ("C.hinge.pad_width", "0.01"),
            ("B.hinge.kinematics", "\"3d\""),
            ("C.hinge.kinematics", "\"3d\""),
        ],
    );
    let varied = over(
        &base,
        &[
            ("materials.aluminium.youngs_modulus", "72.5e9"),
            ("materials.aluminium.density", "2620.0"),
        ],
    );
    let cache = pipeline::ComponentModesCache::new(8);
    cache.component_modes(&base).unwrap();
    let rescaled = cache.component_modes(&varied).unwrap();
    assert_eq!(cache.counts(), (1, 2, 3), "A found, B and C rescaled");
    let solved = pipeline::component_modes(&varied).unwrap();
    for (a, b) in rescaled.iter().zip(&solved) {
        assert_eq!(a.spec, b.spec);
        for (wa, wb) in a.omega.iter().zip(&b.omega) {
            assert!((wa - wb).abs() <= 1e-9 * wb.abs().max(1e-9), "{wa} vs {wb}");
        }
        for (k, (sa, sb)) in a.shapes.iter().zip(&b.shapes).enumerate() {
            let dot: f64 = sa.iter().zip(sb).map(|(x, y)| x * y).sum();
            let big = sb.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let d = sa
                .iter()
                .zip(sb)
                .fold(0.0f64, |m, (x, y)| m.max((x * dot.signum() - y).abs()));
            assert!(
                d <= 1e-6 * big,
                "{} mode {k}: {d:e} of {big:e}",
                a.spec.span
            );
        }
    }
}
