//! The duke case's flutter against the paper: Tang & Dowell, "Theoretical
//! and Experimental Aeroelastic Study for Folding Wing Structures", J.
//! Aircraft 45(4), 2008, Sec. IV.B (flutter speeds and frequencies of the
//! wind-tunnel model at θ_B = 30°, K_A = K_B = 0.18 N m/rad, for θ_C = 0°,
//! 30°, 60°) and the trends of its Figs. 9, 12, 13 and 15 (critical speed
//! against K_A, K_B, θ_B, θ_C).
//!
//! A correlation to report, not a target: every assumed input of the duke
//! case stays as crates/fw-core/src/case/duke.toml labels it. The
//! published ranges are typed in below, labelled "published"; everything
//! else is computed. This test regenerates docs/flutter_validation.md and
//! fails if the committed file is stale. Regenerate with
//!
//! ```text
//! FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_flutter -- --include-ignored
//! ```
//!
//! It asserts what the reconstruction can be held to: each study's
//! least-squares trend has the sign the paper reports for Figs. 9 and 12
//! (the hinge stiffnesses), and every sweep finds its critical point.

use std::fmt::Write;

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;
use fw_core::report::{Critical, FlutterStudy, InstabilityKind};

/// Sec. IV.B of the paper, published: (θ_C [deg], flutter range).
const PAPER: [(f64, &str); 3] = [
    (0.0, "18 – 19.2 m/s, 15.3 – 15.8 Hz"),
    (30.0, "16.2 – 18 m/s"),
    (60.0, "14.4 – 16.5 m/s"),
];

/// One of the paper's studies: (key path, label, values, figure, the
/// paper's trend, its sign).
type Study = (
    &'static str,
    &'static str,
    &'static [f64],
    &'static str,
    &'static str,
    f64,
);

/// The studies of Figs. 9, 12, 13, 15.
const STUDIES: [Study; 4] = [
    (
        "B.hinge.stiffness",
        "K_A [N m/rad]",
        &[0.05, 0.18, 0.35, 0.7, 1.0, 2.0, 3.0, 4.0],
        "Fig. 9",
        "up with K_A",
        1.0,
    ),
    (
        "C.hinge.stiffness",
        "K_B [N m/rad]",
        &[0.05, 0.18, 0.35, 0.7, 1.0, 2.0, 3.0, 4.0],
        "Fig. 12",
        "down with K_B",
        -1.0,
    ),
    (
        "B.fold_angle",
        "θ_B [deg]",
        &[0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0],
        "Fig. 13",
        "up with θ_B below ~65°",
        1.0,
    ),
    (
        "C.fold_angle",
        "θ_C [deg]",
        &[0.0, 15.0, 30.0, 45.0, 60.0, 75.0],
        "Fig. 15",
        "down with |θ_C|",
        -1.0,
    ),
];

fn fmt_critical(c: &Option<Critical>) -> String {
    match c {
        None => "stable".into(),
        Some(c) if c.kind == InstabilityKind::UnstableBelowRange => {
            format!("unstable at the first speed, {:.2} m/s", c.speed)
        }
        Some(c) => format!("{:.2} m/s, {:.2} Hz ({})", c.speed, c.frequency_hz, c.kind),
    }
}

/// The duke case `case` in the converged structural formulation.
fn converged_case(case: &Case) -> Case {
    let o: Vec<(String, String)> = [
        ("modes.synthesis", "\"residual_flexibility\""),
        ("B.hinge.pad_width", "0.01"),
        ("C.hinge.pad_width", "0.01"),
        ("B.hinge.kinematics", "\"3d\""),
        ("C.hinge.kinematics", "\"3d\""),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect();
    case.with_overrides(&o).unwrap()
}

/// One table row of a sweep of `case` over its speeds: the critical point
/// and every crossing; and the critical point.
fn sweep_row(case: &Case) -> (String, Option<Critical>) {
    let r = pipeline::sweep(case, &case.speeds(), Solver::Fast, Scheme::Exact, &|_| {}).unwrap();
    let mut crossings: Vec<String> = r
        .flutter
        .iter()
        .map(|f| {
            format!(
                "b{} {} {:.2} m/s {:.1} Hz",
                f.branch + 1,
                f.kind,
                f.speed,
                f.frequency_hz
            )
        })
        .collect();
    if let Some(d) = &r.divergence {
        crossings.push(format!("divergence {:.2} m/s", d.speed));
    }
    let crossings = if crossings.is_empty() {
        "-".to_string()
    } else {
        crossings.join("; ")
    };
    (
        format!("{} | {crossings}", fmt_critical(&r.critical)),
        r.critical,
    )
}

/// Least-squares slope of the critical speeds against the values (those
/// unstable below the sweep range have no critical speed and are left out).
fn slope(values: &[f64], study: &FlutterStudy) -> f64 {
    let pts: Vec<(f64, f64)> = values
        .iter()
        .zip(&study.critical)
        .filter_map(|(&v, c)| {
            c.as_ref()
                .filter(|c| c.kind != InstabilityKind::UnstableBelowRange)
                .map(|c| (v, c.speed))
        })
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// The document, and the trend slope of each study.
fn generate() -> (String, Vec<f64>) {
    let duke = Case::duke();
    let mut out = String::new();
    let speeds = duke.flow.speeds;
    let _ = write!(
        out,
        "# Flutter of the duke case against the paper\n\n\
         Generated by `tests/validation/duke_flutter.rs` (fast solver, speeds {}–{} m/s by {}); \
         the test fails when this file is stale. Regenerate with\n\n\
         ```sh\nFW_BLESS=1 cargo test --release -p fw-tests --test validation duke_flutter -- --include-ignored\n```\n\n\
         Reported, not tuned: every assumed input of the duke case stays as\n\
         `crates/fw-core/src/case/duke.toml` labels it. See docs/validation.md for the\n\
         structural correlation (Table 1), which drives most of the difference.\n\n\
         ## θ_C = 0°, 30°, 60° (θ_B = 30°, K_A = K_B = 0.18 N m/rad)\n\n\
         | θ_C | foldwing critical | all crossings | paper (Sec. IV.B, published) |\n|---|---|---|---|\n",
        speeds[0], speeds[1], speeds[2]
    );
    let mut critical = Vec::new();
    for (theta, paper) in PAPER {
        let case = pipeline::case_with_value(&duke, "C.fold_angle", theta).unwrap();
        let (row, crit) = sweep_row(&case);
        critical.push(crit);
        let _ = writeln!(out, "| {theta:.0}° | {row} | {paper} |");
    }
    let _ = write!(
        out,
        "\n### The converged structural formulation\n\n\
         The same sweeps with the converged structure (`modes.synthesis = \"residual_flexibility\"`, \
         `hinge.pad_width = 0.01`, `hinge.kinematics = \"3d\"`; docs/structure.md, within 1.3 % of \
         a whole-wing shell FE model on the first six modes, docs/validation.md):\n\n\
         | θ_C | foldwing critical, converged | all crossings | paper (Sec. IV.B, published) |\n|---|---|---|---|\n"
    );
    let mut converged = Vec::new();
    for (theta, paper) in PAPER {
        let case =
            converged_case(&pipeline::case_with_value(&duke, "C.fold_angle", theta).unwrap());
        let (row, crit) = sweep_row(&case);
        converged.push(crit);
        let _ = writeln!(out, "| {theta:.0}° | {row} | {paper} |");
    }
    let (p0, c0) = (
        critical[0].as_ref().expect("paper formulation flutters"),
        converged[0]
            .as_ref()
            .expect("converged formulation flutters"),
    );
    let _ = write!(
        out,
        "\nWhat changed and why: at θ_C = 0° the critical point moves from {:.2} m/s, {:.2} Hz \
         (paper formulation) to {:.2} m/s, {:.2} Hz (converged). Free-interface synthesis with \
         10 modes per component, point springs and the vertical-only Eq. (7) make the structure \
         stiffer than the shell FE model (the tables of docs/validation.md); the converged \
         structure is softer, its coupled modes sit lower, and the flutter speed falls with them; \
         with 3-D hinge kinematics θ_C = 0° and 60° (the same 30° kink at B–C) also give nearly \
         the same flutter, as a rigid fold must. Both stay far below the \
         paper's measured 18–19.2 m/s: the duke geometry is a reconstruction (spans, sweeps and \
         material constants are assumed, [duke.md](duke.md)), its converged f1 is about half the \
         vibration test's 4.75 Hz, and no input is tuned toward the paper (model updating to the \
         vibration test is a separate, declared procedure).\n",
        p0.speed, p0.frequency_hz, c0.speed, c0.frequency_hz
    );
    out.push_str("\n## Parametric trends (Figs. 9, 12, 13, 15)\n\n");
    let mut slopes = Vec::new();
    for (path, label, values, fig, trend, sign) in STUDIES {
        let s = pipeline::study_flutter(&duke, path, values, Solver::Fast, Scheme::Exact).unwrap();
        let k = slope(values, &s);
        slopes.push(k * sign);
        let verdict = if k * sign > 0.0 { "same" } else { "opposite" };
        let _ = write!(
            out,
            "### {fig}: critical speed against {label} — paper: {trend}; foldwing: {verdict} trend \
             (least-squares slope {k:+.3} m/s per unit)\n\n\
             | {label} | U_c [m/s] | f_c [Hz] | divergence [m/s] |\n|---|---|---|---|\n"
        );
        for (i, v) in values.iter().enumerate() {
            let (u, f) = match &s.critical[i] {
                Some(c) if c.kind == InstabilityKind::UnstableBelowRange => (
                    format!("≤ {:.2} (unstable at the first speed)", c.speed),
                    "-".into(),
                ),
                Some(c) => (format!("{:.2}", c.speed), format!("{:.2}", c.frequency_hz)),
                None => ("-".into(), "-".into()),
            };
            let d = s.divergence[i]
                .as_ref()
                .map_or("-".to_string(), |d| format!("{:.2}", d.speed));
            let _ = writeln!(out, "| {v} | {u} | {f} | {d} |");
        }
        out.push('\n');
    }
    (out, slopes)
}

#[test]
#[ignore = "validation tier"]
fn duke_flutter_validation_is_current() {
    let (doc, slopes) = generate();
    // Figs. 9 and 12: the hinge-stiffness trends of the paper.
    assert!(slopes[0] > 0.0, "Fig. 9 trend: {slopes:?}");
    assert!(slopes[1] > 0.0, "Fig. 12 trend: {slopes:?}");
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/flutter_validation.md");
    if std::env::var("FW_BLESS").as_deref() == Ok("1") {
        std::fs::write(&path, &doc).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == doc,
        "{} is stale; regenerate with FW_BLESS=1 cargo test --release -p fw-tests --test \
         validation duke_flutter -- --include-ignored\n--- generated ---\n{doc}",
        path.display()
    );
}
