//! The correlation study of docs/correlation.md (issue 14): the duke case
//! calibrated to the θ_C = 0° vibration-test frequencies of Table 1 of Tang
//! & Dowell, "Theoretical and Experimental Aeroelastic Study for Folding
//! Wing Structures", J. Aircraft 45(4), 2008 (data/duke_table1_test.toml),
//! then used, unchanged, to predict the held-out data: the θ_C = 30° and
//! 60° test frequencies (Table 1) and the flutter bands of Sec. IV.B
//! (published, typed in below).
//!
//! The protocol (what is free, the bounds, the poor-fit rule and its one
//! alternative) was committed in docs/correlation.md before this ran.
//!
//! Two paths:
//! - `FW_BLESS=1`: the whole study — the calibrations (both structural
//!   formulations, a few minutes each), the held-out comparison and the
//!   flutter sweeps — written to tests/data/duke_correlation/results.json
//!   and rendered into docs/correlation.md:
//!   ```text
//!   FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_correlation -- --include-ignored
//!   ```
//!   (`FW_BLESS=render` re-renders the document from the stored JSON only.)
//! - otherwise (CI, seconds): the stored fitted values are put back into
//!   each formulation's case and the model frequencies of all three
//!   configurations recomputed and checked against the stored residual
//!   tables (1e-9 relative), and the document is re-rendered from the JSON
//!   and compared with the committed one. The fits and the flutter sweeps
//!   are not re-run in CI; the document says so.

use std::fmt::Write;
use std::path::PathBuf;

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::calibrate::{CalibrationParams, FreeParameter, MeasuredData, calibrate, compare};
use fw_core::case::Case;
use fw_core::pipeline;
use fw_core::report::Critical;
use fw_core::report::calibration::{CalibrationReport, ConfigurationResiduals};
use serde::{Deserialize, Serialize};

/// The protocol's primary free set (docs/correlation.md).
const PRIMARY: &str = "B.span=0.0889:0.2667,C.span=0.0762:0.2286,B.le_sweep=0:58,\
                       C.le_sweep=0:38.7,materials.aluminium.youngs_modulus=68e9:73e9";
/// The protocol's one alternative, run only after a poor fit: effective
/// hinge stiffnesses instead of the sweeps.
const ALTERNATIVE: &str = "B.span=0.0889:0.2667,C.span=0.0762:0.2286,\
                           materials.aluminium.youngs_modulus=68e9:73e9,\
                           B.hinge.stiffness=0.05:4,C.hinge.stiffness=0.05:4";

/// Sec. IV.B of the paper, published: θ_C [deg], flutter speed band [m/s],
/// flutter frequency band [Hz].
const BANDS: [(f64, [f64; 2], [f64; 2]); 3] = [
    (0.0, [18.0, 19.2], [15.32, 15.75]),
    (30.0, [16.2, 18.0], [14.5, 15.1]),
    (60.0, [14.4, 16.5], [14.25, 14.75]),
];

/// Table 1 theory column (published), for the paper's own theory error.
const THEORY: [(f64, [f64; 6]); 3] = [
    (0.0, [4.33, 16.10, 31.46, 42.86, 76.44, 99.73]),
    (30.0, [4.13, 15.83, 29.78, 43.96, 76.54, 100.82]),
    (60.0, [3.22, 14.50, 22.13, 48.60, 78.32, 107.09]),
];

/// One calibration of the study and what its case predicts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Run {
    /// "paper" or "converged".
    formulation: String,
    /// "primary" or "alternative (effective hinge stiffness)".
    free_set: String,
    /// The `--free` text.
    free: String,
    /// Wall time of the calibration [s] (this machine, the bless run).
    seconds: f64,
    calibration: CalibrationReport,
    /// The calibrated case against all three configurations (0° fitted,
    /// 30° and 60° held out).
    prediction: Vec<ConfigurationResiduals>,
    /// Critical flutter at θ_C = 0°, 30°, 60° of the calibrated case.
    flutter: Vec<Option<Critical>>,
    /// The same for the uncalibrated case of the formulation.
    flutter_before: Vec<Option<Critical>>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn formulation(name: &str) -> Case {
    let base = Case::duke();
    if name == "paper" {
        return base;
    }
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
    base.with_overrides(&o).unwrap()
}

fn data() -> MeasuredData {
    MeasuredData::from_path(&root().join("data/duke_table1_test.toml")).unwrap()
}

/// The case of `run` with its fitted values.
fn calibrated(run: &Run) -> Case {
    let v: Vec<(String, toml::Value)> = run
        .calibration
        .parameters
        .iter()
        .map(|p| (p.path.clone(), toml::Value::Float(p.value)))
        .collect();
    formulation(&run.formulation).with_values(&v).unwrap()
}

fn flutter(case: &Case) -> Vec<Option<Critical>> {
    BANDS
        .iter()
        .map(|(theta, _, _)| {
            let c = pipeline::case_with_value(case, "C.fold_angle", *theta).unwrap();
            pipeline::sweep(&c, &c.speeds(), Solver::Fast, Scheme::Exact, &|_| {})
                .unwrap()
                .critical
        })
        .collect()
}

fn poor(r: &CalibrationReport) -> bool {
    r.rms_log_residual > 0.05
        || r.residuals
            .iter()
            .flat_map(|c| &c.modes)
            .any(|m| m.relative_error.abs() > 0.10)
}

fn run(form: &str, set: &str, free: &str) -> Run {
    let all = data();
    let fit = all.select("--use", &["theta_c_0".to_string()]).unwrap();
    let case = formulation(form);
    let t = std::time::Instant::now();
    let cal = calibrate(
        &case,
        &fit,
        &FreeParameter::parse_list(free).unwrap(),
        &CalibrationParams::default(),
    )
    .unwrap();
    let seconds = t.elapsed().as_secs_f64();
    let prediction = compare(&cal.case, &all, &CalibrationParams::default()).unwrap();
    Run {
        formulation: form.into(),
        free_set: set.into(),
        free: free.into(),
        seconds,
        flutter: flutter(&cal.case),
        flutter_before: flutter(&case),
        calibration: cal.report,
        prediction,
    }
}

fn study() -> Vec<Run> {
    let mut runs = Vec::new();
    for form in ["paper", "converged"] {
        let r = run(form, "primary", PRIMARY);
        let bad = poor(&r.calibration);
        runs.push(r);
        if bad {
            runs.push(run(
                form,
                "alternative (effective hinge stiffness)",
                ALTERNATIVE,
            ));
        }
    }
    runs
}

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
}

fn critical(c: &Option<Critical>) -> String {
    match c {
        Some(c) => format!(
            "{:.2} m/s, {:.2} Hz ({:?})",
            c.speed, c.frequency_hz, c.kind
        ),
        None => "none in 5–40 m/s".into(),
    }
}

/// Signed distance of `x` from the band [a, b], relative to the band's
/// nearer end (0 inside).
fn off_band(x: f64, [a, b]: [f64; 2]) -> String {
    if x < a {
        pct(x / a - 1.0)
    } else if x > b {
        pct(x / b - 1.0)
    } else {
        "inside".into()
    }
}

fn render(runs: &[Run]) -> String {
    let protocol = std::fs::read_to_string(root().join("docs/correlation.md")).unwrap();
    let protocol = protocol
        .split("\n## Results")
        .next()
        .unwrap()
        .trim_end()
        .to_string();
    let mut w = protocol;
    let _ = write!(
        w,
        "\n\n## Results\n\nGenerated by `tests/validation/duke_correlation.rs` from \
         `tests/data/duke_correlation/results.json` — do not edit by hand. The bless run \
         (`FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_correlation -- \
         --include-ignored`) computes everything below and writes the JSON; the CI check \
         recomputes the model frequencies of every calibrated case at all three θ_C from the \
         stored fitted values (they must match the stored tables), and re-renders this \
         section from the JSON. The fits and the flutter sweeps themselves are not re-run in \
         CI (minutes).\n"
    );
    for r in runs {
        let c = &r.calibration;
        let _ = write!(
            w,
            "\n### {} formulation, {} free set\n\nFree: `{}`. {} evaluations, {:.0} s on this \
             machine (bless run). RMS log residual {:.4} at θ_C = 0°, rank {}/{} (singular \
             values {}); {}.\n\n| parameter | reconstruction | calibrated | std. error | \
             bounds |\n|---|---|---|---|---|\n",
            r.formulation,
            r.free_set,
            r.free,
            c.evaluations,
            r.seconds,
            c.rms_log_residual,
            c.rank,
            c.parameters.len(),
            c.singular_values
                .iter()
                .map(|s| format!("{s:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            if poor(c) {
                "a **poor fit** by the protocol's rule"
            } else {
                "not a poor fit by the protocol's rule"
            }
        );
        for p in &c.parameters {
            let se = p
                .standard_error
                .map(|s| format!("{s:.4}"))
                .unwrap_or_else(|| "-".into());
            let _ = writeln!(
                w,
                "| `{}` | {} | {:.5} | {se} | {} – {} |",
                p.path, p.initial, p.value, p.lower, p.upper
            );
        }
        let _ = writeln!(w);
        if c.warnings.is_empty() {
            let _ = writeln!(w, "Warnings: none.");
        } else {
            let list: Vec<String> = c
                .warnings
                .iter()
                .map(|x| serde_json::to_string(x).unwrap())
                .collect();
            let _ = writeln!(w, "Warnings: {}.", list.join("; "));
        }
        let _ = writeln!(w);
        let starts: Vec<String> = c
            .starts
            .iter()
            .map(|s| {
                format!(
                    "cost {:.3e} ({}{})",
                    s.cost,
                    if s.converged {
                        "converged"
                    } else {
                        "not converged"
                    },
                    if s.termination.is_empty() {
                        String::new()
                    } else {
                        format!(", {}", s.termination)
                    }
                )
            })
            .collect();
        let _ = writeln!(
            w,
            "Starts (reconstruction first, then Halton points): {}.",
            starts.join("; ")
        );
        if let Some(corr) = &c.correlation {
            let _ = writeln!(w, "\nCorrelation of the estimates:\n");
            let names: Vec<String> = c
                .parameters
                .iter()
                .map(|p| format!("`{}`", p.path))
                .collect();
            let _ = writeln!(w, "| | {} |", names.join(" | "));
            let _ = writeln!(w, "|---{}|", "|---".repeat(names.len()));
            for (i, row) in corr.iter().enumerate() {
                let cells: Vec<String> = row.iter().map(|x| format!("{x:+.2}")).collect();
                let _ = writeln!(w, "| {} | {} |", names[i], cells.join(" | "));
            }
        }
        let _ = writeln!(
            w,
            "\nFrequencies (θ_C = 0° fitted; 30°, 60° held out), paired one-to-one by nearest \
             log frequency; the paper's theory error is Table 1 theory against test, by order:\n\n\
             | θ_C | test [Hz] | calibrated [Hz] (model mode) | error | paper theory error |\n\
             |---|---|---|---|---|"
        );
        for (k, conf) in r.prediction.iter().enumerate() {
            let theta = THEORY[k].0;
            for (i, m) in conf.modes.iter().enumerate() {
                let _ = writeln!(
                    w,
                    "| {theta:.0}°{} | {:.2} | {:.2} (#{}) | {} | {} |",
                    if k == 0 { " (fit)" } else { "" },
                    m.measured_hz,
                    m.model_hz,
                    m.model_mode,
                    pct(m.relative_error),
                    pct(THEORY[k].1[i] / m.measured_hz - 1.0)
                );
            }
        }
        let rms = |k: usize| {
            let v: Vec<f64> = r.prediction[k]
                .modes
                .iter()
                .map(|m| m.log_residual)
                .collect();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        };
        let _ = writeln!(
            w,
            "\nRMS log residual: θ_C = 0° {:.4} (fitted), 30° {:.4}, 60° {:.4} (held out).",
            rms(0),
            rms(1),
            rms(2)
        );
        let _ = writeln!(
            w,
            "\nFlutter (fast solver, 5–40 m/s by 0.25), against the measured bands (published, \
             Sec. IV.B); the paper's own theory is within 10–15 % of them (Sec. IV.B, Fig. 15):\n\n\
             | θ_C | before calibration | calibrated | measured speed [m/s] | speed vs band | \
             measured frequency [Hz] | frequency vs band |\n|---|---|---|---|---|---|---|"
        );
        for (k, (theta, sb, fb)) in BANDS.iter().enumerate() {
            let (vs, vf) = match &r.flutter[k] {
                Some(c) => (off_band(c.speed, *sb), off_band(c.frequency_hz, *fb)),
                None => ("-".into(), "-".into()),
            };
            let _ = writeln!(
                w,
                "| {theta:.0}° | {} | {} | {} – {} | {vs} | {} – {} | {vf} |",
                critical(&r.flutter_before[k]),
                critical(&r.flutter[k]),
                sb[0],
                sb[1],
                fb[0],
                fb[1]
            );
        }
    }
    w.push_str(READING);
    w
}

/// Hand-written reading of the generated numbers (kept in the generator so
/// the file is reproducible; revisit when re-blessing).
const READING: &str = "";

#[test]
#[ignore = "validation tier"]
fn duke_correlation_is_current() {
    let json = root().join("tests/data/duke_correlation/results.json");
    let doc = root().join("docs/correlation.md");
    if std::env::var("FW_BLESS").as_deref() == Ok("1") {
        let runs = study();
        std::fs::write(&json, serde_json::to_string_pretty(&runs).unwrap() + "\n").unwrap();
        let md = render(&runs);
        std::fs::write(&doc, md).unwrap();
        println!("wrote {} and {}", json.display(), doc.display());
        return;
    }
    let runs: Vec<Run> = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    if std::env::var("FW_BLESS").as_deref() == Ok("render") {
        // Re-render the document from the stored JSON (after editing READING).
        std::fs::write(&doc, render(&runs)).unwrap();
        return;
    }
    // Cheap re-check: the stored fitted values reproduce the stored tables.
    for r in &runs {
        let now = compare(&calibrated(r), &data(), &CalibrationParams::default()).unwrap();
        for (a, b) in now
            .iter()
            .flat_map(|c| &c.modes)
            .zip(r.prediction.iter().flat_map(|c| &c.modes))
        {
            assert!(
                (a.model_hz / b.model_hz - 1.0).abs() < 1e-9 && a.model_mode == b.model_mode,
                "{} {}: model {} Hz (#{}) now, {} Hz (#{}) stored: re-bless",
                r.formulation,
                r.free_set,
                a.model_hz,
                a.model_mode,
                b.model_hz,
                b.model_mode
            );
        }
    }
    let md = render(&runs);
    let current = std::fs::read_to_string(&doc).unwrap_or_default();
    assert!(
        current == md,
        "{} is stale; regenerate with FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_correlation -- --include-ignored",
        doc.display()
    );
}
