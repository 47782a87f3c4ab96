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
//! - **Bless only** (`FW_BLESS=1`; minutes, never in CI): the whole study —
//!   the calibrations (both structural formulations, and the protocol's
//!   alternative after a poor fit), the held-out comparison and the flutter
//!   sweeps — written to tests/data/duke_correlation/results.json and
//!   rendered into docs/correlation.md:
//!   ```text
//!   FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_correlation -- --include-ignored
//!   ```
//!   (`FW_BLESS=render` re-renders the document from the stored JSON only.)
//! - **Otherwise** (CI's validation tier, about a second): the stored
//!   fitted values are put back into each formulation's case and the model
//!   frequencies of all three configurations recomputed and checked against
//!   the stored tables (1e-9 relative, same pairing), and the document is
//!   re-rendered from the JSON and compared with the committed one. The
//!   fits and the flutter sweeps are not re-run; the document says so.

use std::fmt::Write;
use std::path::PathBuf;

use fw_core::calibrate::{CalibrationParams, FreeParameter, MeasuredData, calibrate, compare};
use fw_core::case::Case;
use fw_core::report::Critical;
use fw_core::report::calibration::{CalibrationReport, ConfigurationResiduals, ModeResidual};
use fw_tests::duke::{converged_case, critical_at, fmt_critical};
use serde::{Deserialize, Serialize};

/// The protocol's primary free set (docs/correlation.md).
const PRIMARY: &str = "B.span=0.0889:0.2667,C.span=0.0762:0.2286,B.le_sweep=0:58,\
                       C.le_sweep=0:38.7,materials.aluminium.youngs_modulus=68e9:73e9";
/// The protocol's one alternative, run only after a poor fit: effective
/// hinge stiffnesses instead of the sweeps.
const ALTERNATIVE: &str = "B.span=0.0889:0.2667,C.span=0.0762:0.2286,\
                           materials.aluminium.youngs_modulus=68e9:73e9,\
                           B.hinge.stiffness=0.05:4,C.hinge.stiffness=0.05:4";
const ALTERNATIVE_LABEL: &str = "alternative (effective hinge stiffness)";

/// Sec. IV.B of the paper, published: θ_C [deg], flutter speed band [m/s],
/// flutter frequency band [Hz].
const BANDS: [(f64, [f64; 2], [f64; 2]); 3] = [
    (0.0, [18.0, 19.2], [15.3, 15.75]),
    (30.0, [16.2, 18.0], [14.5, 15.1]),
    (60.0, [14.4, 16.5], [14.25, 14.75]),
];

/// Table 1 theory columns (published), for the paper's own theory error.
const THEORY: [(f64, [f64; 6]); 3] = [
    (0.0, [4.33, 16.10, 31.46, 42.86, 76.44, 99.73]),
    (30.0, [4.13, 15.83, 29.78, 43.96, 76.54, 100.82]),
    (60.0, [3.22, 14.50, 22.13, 48.60, 78.32, 107.09]),
];

/// A formulation's case as reconstructed (before calibration) and what it
/// predicts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Reconstruction {
    /// "paper" or "converged".
    formulation: String,
    /// The case against all three configurations.
    prediction: Vec<ConfigurationResiduals>,
    /// Critical flutter at θ_C = 0°, 30°, 60°.
    flutter: Vec<Option<Critical>>,
}

/// One calibration of the study and what its case predicts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Run {
    /// "paper" or "converged".
    formulation: String,
    /// "primary" or [`ALTERNATIVE_LABEL`].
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
}

/// The stored study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Study {
    reconstructions: Vec<Reconstruction>,
    runs: Vec<Run>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn formulation(name: &str) -> Case {
    match name {
        "paper" => Case::duke(),
        _ => converged_case(&Case::duke()),
    }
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
        .map(|(theta, _, _)| critical_at(case, *theta))
        .collect()
}

/// The protocol's poor-fit rule: RMS log residual above 0.05 or a paired
/// mode more than 10 % off.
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
        calibration: cal.report,
        prediction,
    }
}

fn study() -> Study {
    let mut s = Study {
        reconstructions: Vec::new(),
        runs: Vec::new(),
    };
    for form in ["paper", "converged"] {
        let case = formulation(form);
        s.reconstructions.push(Reconstruction {
            formulation: form.into(),
            prediction: compare(&case, &data(), &CalibrationParams::default()).unwrap(),
            flutter: flutter(&case),
        });
        let r = run(form, "primary", PRIMARY);
        let bad = poor(&r.calibration);
        s.runs.push(r);
        if bad {
            s.runs.push(run(form, ALTERNATIVE_LABEL, ALTERNATIVE));
        }
    }
    s
}

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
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

/// √(mean ln²(f / f̂)) over the modes of one configuration.
fn rms(modes: &[ModeResidual]) -> f64 {
    (modes.iter().map(|m| m.log_residual.powi(2)).sum::<f64>() / modes.len() as f64).sqrt()
}

/// √(mean ln²(theory / test)) of the paper's Table 1 at configuration k.
fn paper_rms(k: usize, modes: &[ModeResidual]) -> f64 {
    let t = &THEORY[k].1;
    (modes
        .iter()
        .enumerate()
        .map(|(i, m)| (t[i] / m.measured_hz).ln().powi(2))
        .sum::<f64>()
        / modes.len() as f64)
        .sqrt()
}

fn speed_vs_band(c: &Option<Critical>, k: usize) -> (String, String) {
    match c {
        Some(c) if c.frequency_hz > 0.0 => (
            off_band(c.speed, BANDS[k].1),
            off_band(c.frequency_hz, BANDS[k].2),
        ),
        _ => ("-".into(), "-".into()),
    }
}

fn render_summary(w: &mut String, s: &Study) {
    let _ = write!(
        w,
        "\n### Summary\n\nRMS log residuals of the six modes (θ_C = 0° fitted, 30° and 60° held \
         out) and flutter against the measured bands (signed distance from the nearer end of \
         the band, \"inside\" within it). Table 1's own theory has RMS {:.3} / {:.3} / {:.3} at \
         θ_C = 0° / 30° / 60°, and the paper states 10–15 % for flutter speed and frequency.\n\n\
         | case | poor fit? | RMS 0° | RMS 30° | RMS 60° | flutter speed 0° / 30° / 60° | flutter \
         frequency 0° / 30° / 60° |\n|---|---|---|---|---|---|---|\n",
        paper_rms(0, &s.runs[0].prediction[0].modes),
        paper_rms(1, &s.runs[0].prediction[1].modes),
        paper_rms(2, &s.runs[0].prediction[2].modes)
    );
    let row = |w: &mut String,
               name: String,
               fit: String,
               p: &[ConfigurationResiduals],
               f: &[Option<Critical>]| {
        let (sp, fr): (Vec<String>, Vec<String>) = (0..3).map(|k| speed_vs_band(&f[k], k)).unzip();
        let _ = writeln!(
            w,
            "| {name} | {fit} | {:.3} | {:.3} | {:.3} | {} | {} |",
            rms(&p[0].modes),
            rms(&p[1].modes),
            rms(&p[2].modes),
            sp.join(" / "),
            fr.join(" / ")
        );
    };
    for r in &s.reconstructions {
        row(
            w,
            format!("{} formulation, reconstruction", r.formulation),
            "(not fitted)".into(),
            &r.prediction,
            &r.flutter,
        );
    }
    for r in &s.runs {
        row(
            w,
            format!(
                "{} formulation, calibrated, {} free set",
                r.formulation, r.free_set
            ),
            if poor(&r.calibration) { "poor" } else { "no" }.into(),
            &r.prediction,
            &r.flutter,
        );
    }
}

fn render_run(w: &mut String, r: &Run, before: &Reconstruction) {
    let c = &r.calibration;
    let _ = write!(
        w,
        "\n### {} formulation, {} free set\n\nFree: `{}`. {} model evaluations, {:.0} s on this \
         machine (bless run). RMS log residual {:.4} at θ_C = 0°, rank {}/{} (singular values \
         of ∂ ln f / ∂ ln p: {}); {}.\n\n| parameter | reconstruction | calibrated | std. error \
         | bounds |\n|---|---|---|---|---|\n",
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
            .map(|s| format!("± {s:.4}"))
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
            .map(|x| format!("`{}`", serde_json::to_string(x).unwrap()))
            .collect();
        let _ = writeln!(w, "Warnings: {}.", list.join("; "));
    }
    let starts: Vec<String> = c
        .starts
        .iter()
        .map(|s| {
            format!(
                "cost {:.3e} ({}, {}, {} evaluations)",
                s.cost,
                if s.converged {
                    "converged"
                } else {
                    "not converged"
                },
                s.termination,
                s.evaluations
            )
        })
        .collect();
    let _ = writeln!(
        w,
        "\nStarts (reconstruction first, then Halton points): {}.",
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
        "\nFrequencies (θ_C = 0° fitted; 30°, 60° held out), each model paired one-to-one by \
         nearest log frequency; the paper's theory error is its Table 1 theory against test, \
         mode by mode:\n\n\
         | θ_C | test [Hz] | reconstruction [Hz] (mode) | error | calibrated [Hz] (mode) | error | \
         paper theory [Hz] | error |\n|---|---|---|---|---|---|---|---|"
    );
    for (k, (conf, b)) in r.prediction.iter().zip(&before.prediction).enumerate() {
        let theta = THEORY[k].0;
        for (i, (m, o)) in conf.modes.iter().zip(&b.modes).enumerate() {
            let _ = writeln!(
                w,
                "| {theta:.0}°{} | {:.2} | {:.2} (#{}) | {} | {:.2} (#{}) | {} | {:.2} | {} |",
                if k == 0 { " (fit)" } else { "" },
                m.measured_hz,
                o.model_hz,
                o.model_mode,
                pct(o.relative_error),
                m.model_hz,
                m.model_mode,
                pct(m.relative_error),
                THEORY[k].1[i],
                pct(THEORY[k].1[i] / m.measured_hz - 1.0)
            );
        }
    }
    let rms3 = |p: &[ConfigurationResiduals]| {
        format!(
            "{:.4} / {:.4} / {:.4}",
            rms(&p[0].modes),
            rms(&p[1].modes),
            rms(&p[2].modes)
        )
    };
    let _ = writeln!(
        w,
        "\nRMS log residual at θ_C = 0° / 30° / 60°: calibrated {}, reconstruction {}, paper \
         theory {:.4} / {:.4} / {:.4}.",
        rms3(&r.prediction),
        rms3(&before.prediction),
        paper_rms(0, &r.prediction[0].modes),
        paper_rms(1, &r.prediction[1].modes),
        paper_rms(2, &r.prediction[2].modes)
    );
    let _ = writeln!(
        w,
        "\nFlutter (fast solver, 5–40 m/s by 0.25), against the measured bands (published, \
         Sec. IV.B); the paper's own theory is within 10–15 % of them (Sec. IV.B, Fig. 15):\n\n\
         | θ_C | reconstruction | calibrated | measured speed [m/s] | speed vs band | measured \
         frequency [Hz] | frequency vs band |\n|---|---|---|---|---|---|---|"
    );
    for (k, (theta, sb, fb)) in BANDS.iter().enumerate() {
        let (vs, vf) = speed_vs_band(&r.flutter[k], k);
        let _ = writeln!(
            w,
            "| {theta:.0}° | {} | {} | {} – {} | {vs} | {} – {} | {vf} |",
            fmt_critical(&before.flutter[k]),
            fmt_critical(&r.flutter[k]),
            sb[0],
            sb[1],
            fb[0],
            fb[1]
        );
    }
}

fn render(s: &Study) -> String {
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
         CI.\n"
    );
    render_summary(&mut w, s);
    for r in &s.runs {
        let before = s
            .reconstructions
            .iter()
            .find(|b| b.formulation == r.formulation)
            .unwrap();
        render_run(&mut w, r, before);
    }
    w.push_str(READING);
    w
}

/// Hand-written reading of the generated numbers (kept in the generator so
/// the document is reproducible; revisit when re-blessing).
const READING: &str = "
### Reading

- **The fit itself.** Updating the paper formulation to the θ_C = 0° test
  brings its six frequencies from an RMS log residual of 0.19 to 0.027,
  better than the paper's own theory (0.061); it transfers to the
  held-out θ_C = 30° (0.055 against the paper's 0.066) but not to 60°
  (0.118 against 0.127; the first two modes there come out 14 % and 17 %
  low). It does so with two parameters on their bounds (C's sweep at its
  straight-trailing-edge limit, E at the bottom of the handbook range) and
  a B 38 % shorter than the 7-strip reconstruction: the fit buys the
  frequencies with the geometry, and the standard errors of B's sweep
  (± 25°) and of E (± 54 GPa) are of the order of, or beyond, their
  ranges. The converged formulation cannot be fitted within the
  protocol's bounds (RMS 0.125; mode 1 is 21 % low and mode 3 20 % high: a
  poor fit). The protocol's alternative with effective hinge stiffnesses
  is still poor (0.095), with both stiffnesses on their bounds and B's
  undetermined (rank 4 of 5, the null direction almost purely
  `B.hinge.stiffness`).
- **Flutter.** No calibrated case reaches a measured band. At θ_C = 0°
  updating moves the paper formulation from 11.35 to 12.25 m/s and the
  converged one from 9.04 to 12.49 m/s, still 32 % and 31 % below the
  band's lower end, with flutter frequencies 16 % and 24 % low; the
  alternative is 38 % low. The closest held-out point is the converged
  formulation at θ_C = 60° (14 % below the band). The paper states 10–15 %
  for its own theory. Matching six natural frequencies at one fold angle
  does not fix what sets the flutter speed of this reconstruction; these
  numbers do not say what does (the hinge model, the aerodynamic
  reconstruction, or the geometry the fit traded for frequency).
";

/// Bless-only study, else the cheap check (see the module doc).
#[test]
#[ignore = "validation tier"]
fn duke_correlation_is_current() {
    let json = root().join("tests/data/duke_correlation/results.json");
    let doc = root().join("docs/correlation.md");
    if std::env::var("FW_BLESS").as_deref() == Ok("1") {
        let s = study();
        std::fs::create_dir_all(json.parent().unwrap()).unwrap();
        std::fs::write(&json, serde_json::to_string_pretty(&s).unwrap() + "\n").unwrap();
        std::fs::write(&doc, render(&s)).unwrap();
        println!("wrote {} and {}", json.display(), doc.display());
        return;
    }
    let s: Study = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    if std::env::var("FW_BLESS").as_deref() == Ok("render") {
        std::fs::write(&doc, render(&s)).unwrap();
        return;
    }
    // Cheap re-check: the stored fitted values reproduce the stored tables.
    for r in &s.runs {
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
    let md = render(&s);
    let current = std::fs::read_to_string(&doc).unwrap_or_default();
    assert!(
        current == md,
        "{} is stale; regenerate with FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_correlation -- --include-ignored",
        doc.display()
    );
}
