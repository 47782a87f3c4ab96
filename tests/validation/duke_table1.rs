//! The duke case against Table 1 of Tang & Dowell, "Theoretical and
//! Experimental Aeroelastic Study for Folding Wing Structures", J. Aircraft
//! 45(4), 2008: natural frequencies of the folded system for θ_C = 0°, 30°,
//! 60° with θ_B = 30°, K_A = K_B = 0.18 kg m²/s² (= N m/rad).
//!
//! The published numbers (theory and vibration test columns) are typed in
//! below from the paper's Table 1, labelled "published". Everything else is
//! computed from the embedded duke case (crates/fw-core/src/case/duke.toml,
//! every input labelled quoted or assumed) — no input is adjusted to move a
//! number (docs/duke.md).
//!
//! This test regenerates docs/validation.md (comparison tables, the model
//! variant with the projected hinge constraint, component-mode truncation,
//! and the finite-difference sensitivities d ln f / d ln p of the first four
//! system frequencies to the assumed spans, sweeps and material constants)
//! and fails if the committed file is stale. Regenerate with
//!
//! ```text
//! FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_table1 -- --include-ignored
//! ```
//!
//! (any target dir works). It also asserts the one qualitative trend both
//! columns of Table 1 agree on: the first frequency falls as θ_C goes from
//! 0° to 60°.

use std::fmt::Write;

use fw_core::case::Case;
use fw_core::coupling::{CouplingParams, HingeConstraint, SystemModes};
use fw_core::pipeline;
use fw_core::structure::PlateModes;

/// Table 1 of the paper [Hz], published: (θ_C [deg], theory, test).
const TABLE1: [(f64, [f64; 6], [f64; 6]); 3] = [
    (
        0.0,
        [4.33, 16.10, 31.46, 42.86, 76.44, 99.73],
        [4.75, 16.0, 32.5, 43.75, 75.2, 89.5],
    ),
    (
        30.0,
        [4.13, 15.83, 29.78, 43.96, 76.54, 100.82],
        [4.25, 17.25, 31.5, 46.25, 73.25, 91.25],
    ),
    (
        60.0,
        [3.22, 14.50, 22.13, 48.60, 78.32, 107.09],
        [4.0, 15.25, 23.5, 47.5, 75.25, 87.5],
    ),
];

/// Assumed inputs (docs/duke.md) and the two quoted hinge stiffnesses, for
/// the sensitivity table: (key path, label).
const PARAMETERS: [(&str, &str); 15] = [
    ("A.span", "l_A, span of A [assumed]"),
    ("B.span", "l_B, span of B [assumed]"),
    ("C.span", "l_C, span of C [assumed]"),
    ("A.le_sweep", "β0 of A [assumed]"),
    ("B.le_sweep", "β0 of B [assumed]"),
    ("C.le_sweep", "LE sweep of C [assumed]"),
    ("materials.lucite.youngs_modulus", "E Lucite [assumed]"),
    ("materials.lucite.density", "ρ Lucite [assumed]"),
    (
        "materials.aluminium.youngs_modulus",
        "E aluminium [assumed]",
    ),
    ("materials.aluminium.density", "ρ aluminium [assumed]"),
    ("A.thickness", "h_A [paper]"),
    ("B.thickness", "h_B [paper]"),
    ("C.thickness", "h_C [paper]"),
    ("B.hinge.stiffness", "K_A [paper]"),
    ("C.hinge.stiffness", "K_B [paper]"),
];

/// Relative step of the central differences.
const STEP: f64 = 0.01;

fn value_of(case: &Case, path: &str) -> f64 {
    let comp = |name: &str| &case.components[case.component_index(name).unwrap()];
    let mat = |name: &str| &case.materials[name];
    match path {
        "A.span" | "B.span" | "C.span" => comp(&path[..1]).span,
        "A.le_sweep" | "B.le_sweep" | "C.le_sweep" => comp(&path[..1]).le_sweep_deg,
        "A.thickness" | "B.thickness" | "C.thickness" => comp(&path[..1]).thickness,
        "B.hinge.stiffness" | "C.hinge.stiffness" => {
            comp(&path[..1]).hinge.as_ref().unwrap().stiffness
        }
        "materials.lucite.youngs_modulus" => mat("lucite").youngs_modulus,
        "materials.lucite.density" => mat("lucite").density,
        "materials.aluminium.youngs_modulus" => mat("aluminium").youngs_modulus,
        "materials.aluminium.density" => mat("aluminium").density,
        other => panic!("no getter for {other}"),
    }
}

fn at_theta_c(case: &Case, theta: f64) -> Case {
    pipeline::case_with_value(case, "C.fold_angle", theta).unwrap()
}

fn system(case: &Case, comps: &[PlateModes], form: HingeConstraint) -> SystemModes {
    let p = CouplingParams {
        constraint: form,
        ..CouplingParams::default()
    };
    pipeline::system_modes_with(case, comps, &p).unwrap()
}

/// Modal-mass shares of A, B, C in system mode r, e.g. "0/15/85".
fn shares(s: &SystemModes, r: usize) -> String {
    let v: Vec<String> = (0..s.n_components())
        .map(|k| {
            let m: f64 = s.component_block(k, r).iter().map(|x| x * x).sum();
            format!("{:.0}", 100.0 * m)
        })
        .collect();
    v.join("/")
}

fn pct(a: f64, b: f64) -> String {
    format!("{:+.0} %", 100.0 * (a / b - 1.0))
}

fn generate() -> (String, Vec<Vec<f64>>) {
    let base = Case::duke();
    let comps = pipeline::component_modes(&base).unwrap();
    let mut md = String::new();
    let w = &mut md;
    let _ = writeln!(
        w,
        "# Validation: system natural frequencies of the duke case"
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Generated by `tests/validation/duke_table1.rs` — do not edit by hand. Rerun (and \
         regenerate after a change) with\n\n```sh\nFW_BLESS=1 cargo test --release -p fw-tests \
         --test validation duke_table1 -- --include-ignored\n```\n\nWithout `FW_BLESS=1` the test fails when this file is stale. \
         The flutter correlation (θ_C = 0°, 30°, 60° against the paper's Sec. IV.B, and the \
         trends of Figs. 9, 12, 13, 15) is in [flutter_validation.md](flutter_validation.md), \
         generated by `tests/validation/duke_flutter.rs`; the independent checks of the \
         aeroelastic chain are `tests/validation/typical_section_flutter.rs` (2-D Theodorsen) and \
         `tests/validation/osu_thin_plate_flutter.rs` (a published Nastran prediction)."
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Reference: Tang & Dowell, J. Aircraft 45(4), 2008, **Table 1** (\"Natural frequencies \
         vs the outboard folding angles, θ_C, for θ_B = 30 deg and K_A = K_B = 0.18 kg m²/s²\"), \
         theory (their ANSYS plates + component modes) and vibration test columns, published. \
         foldwing: the embedded `duke` case (`fw case`), 30 × 30 DKQ plates, 10 elastic modes per \
         component plus the 3 rigid-body modes of B and C (the paper's Sec. III.A), hinge \
         constraint Eq. (7) as printed, default `CouplingParams`. The spans, sweeps and material \
         constants are assumptions ([duke.md](duke.md), labelled in duke.toml); none was adjusted to \
         move a number."
    );
    let _ = writeln!(w);
    let mut first_modes = Vec::new();
    let mut systems = Vec::new();
    for (theta, theory, test) in TABLE1 {
        let case = at_theta_c(&base, theta);
        let s = system(&case, &comps, HingeConstraint::Paper);
        let f = s.frequencies_hz();
        first_modes.push(f[..4].to_vec());
        let _ = writeln!(
            w,
            "## θ_C = {theta:.0}° (θ_B = 30°, K_A = K_B = 0.18 N m/rad)"
        );
        let _ = writeln!(w);
        let _ = writeln!(
            w,
            "| mode | paper theory [Hz] | paper test [Hz] | foldwing [Hz] | vs theory | vs test | \
             foldwing mass share A/B/C [%] |"
        );
        let _ = writeln!(w, "|---|---|---|---|---|---|---|");
        for i in 0..8 {
            let (th, te) = if i < 6 {
                (format!("{:.2}", theory[i]), format!("{:.2}", test[i]))
            } else {
                ("".into(), "".into())
            };
            let (vt, ve) = if i < 6 {
                (pct(f[i], theory[i]), pct(f[i], test[i]))
            } else {
                ("".into(), "".into())
            };
            let _ = writeln!(
                w,
                "| {} | {th} | {te} | {:.2} | {vt} | {ve} | {} |",
                i + 1,
                f[i],
                shares(&s, i)
            );
        }
        let _ = writeln!(w);
        let nearest: Vec<String> = theory
            .iter()
            .map(|&t| {
                let (j, fj) = f
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
                    .unwrap();
                format!("{t:.2} → {fj:.2} (#{}, {})", j + 1, pct(*fj, t))
            })
            .collect();
        let _ = writeln!(
            w,
            "Nearest foldwing mode to each paper theory value: {}.",
            nearest.join("; ")
        );
        let _ = writeln!(w);
        systems.push(s);
    }

    let _ = writeln!(w, "## Model variant: projected hinge constraint");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Same inputs, Eq. (7) replaced by `w_k = w_(k−1) cos(θ_k − θ_(k−1))` \
         (`HingeConstraint::Projected`, the normal component of the inboard displacement \
         vector; see the coupling module doc). A model-form check, not a tuning: it shows how \
         much of the θ_C dependence comes from the constraint's form. First six modes [Hz]:"
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "| θ_C | Eq. (7) as printed | projected |");
    let _ = writeln!(w, "|---|---|---|");
    for (i, (theta, _, _)) in TABLE1.iter().enumerate() {
        let case = at_theta_c(&base, *theta);
        let p = system(&case, &comps, HingeConstraint::Projected).frequencies_hz();
        let a = systems[i].frequencies_hz();
        let fmt = |v: &[f64]| {
            v[..6]
                .iter()
                .map(|x| format!("{x:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(w, "| {theta:.0}° | {} | {} |", fmt(&a), fmt(&p));
    }
    let _ = writeln!(w);

    let _ = writeln!(w, "## Component-mode truncation (θ_C = 0°)");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "The paper keeps 10 elastic modes per component. Free-interface component modes converge \
         slowly and from above (tests/consistency/coupling_cut_cantilever.rs: 4–17 % at 10 modes for a \
         cut plate). First six system modes [Hz] against the elastic modes kept per component:"
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "| modes per component | f1 | f2 | f3 | f4 | f5 | f6 |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    for n in [10usize, 20, 30] {
        let case = pipeline::case_with_value(&base, "modes.component_modes", n as f64).unwrap();
        let c = pipeline::component_modes(&case).unwrap();
        let f = system(&case, &c, HingeConstraint::Paper).frequencies_hz();
        let row: Vec<String> = f[..6].iter().map(|x| format!("{x:.2}")).collect();
        let _ = writeln!(w, "| {n} | {} |", row.join(" | "));
    }
    let _ = writeln!(w);

    let _ = writeln!(w, "## Sensitivities d ln f / d ln p");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Central differences with p → p (1 ± {STEP}), each perturbation recomputing only the \
         plates it changes; the i-th frequency in ascending order (a value far from the others \
         can signal two modes swapping order). Angles are perturbed in degrees."
    );
    for (t, (theta, _, _)) in TABLE1.iter().enumerate() {
        let _ = writeln!(w);
        let _ = writeln!(w, "### θ_C = {theta:.0}°");
        let _ = writeln!(w);
        let _ = writeln!(w, "| parameter | value | f1 | f2 | f3 | f4 |");
        let _ = writeln!(w, "|---|---|---|---|---|---|");
        for (path, label) in PARAMETERS {
            let p0 = value_of(&base, path);
            let mut f = Vec::new();
            for s in [1.0 + STEP, 1.0 - STEP] {
                let varied = pipeline::case_with_value(&base, path, p0 * s).unwrap();
                let (c, _) = pipeline::component_modes_reusing(&base, &comps, &varied).unwrap();
                let case = at_theta_c(&varied, *theta);
                f.push(system(&case, &c, HingeConstraint::Paper).frequencies_hz());
            }
            let d: Vec<String> = (0..4)
                .map(|i| {
                    let s = (f[0][i] / f[1][i]).ln() / ((1.0 + STEP) / (1.0 - STEP)).ln();
                    format!("{s:+.3}")
                })
                .collect();
            let _ = writeln!(w, "| {label} (`{path}`) | {p0} | {} |", d.join(" | "));
        }
        let _ = t;
    }
    let _ = writeln!(w);
    md.push_str(DISCUSSION);
    md.push_str(&shell_fe_section());
    (md, first_modes)
}

/// The structural formulations against the whole-wing shell FE model
/// (tests/validation/shell_fe_duke.rs, tests/data/shell_fe_duke), with
/// Table 1 beside them.
fn shell_fe_section() -> String {
    use crate::shell_fe_duke::{CONFIGS, MODES, duke, frequencies, shell_fe};
    let mut w = String::new();
    let _ = write!(
        w,
        "\n## Against a whole-wing shell FE model: the converged formulation\n\n\
         Shell FE: CalculiX 2.20, S8R, the same pad hinge model (0.01 m pads, translations tied \
         over each pad, K = 0.18 N m/rad on the pad-averaged rotation about the hinge axis), \
         mesh-converged (tests/data/shell_fe_duke, with its verification). Converged: the duke \
         case with `modes.synthesis = \"residual_flexibility\"`, `hinge.pad_width = 0.01`, \
         `hinge.kinematics = \"3d\"` (10 elastic modes per component, the duke meshes; held to \
         2 % on the first six modes by tests/validation/shell_fe_duke.rs). Paper formulation: \
         the duke case as embedded (free-interface modes, point springs, Eq. 7). Table 1: the \
         paper's theory and vibration test (published), for θ_B = 30°.\n\n"
    );
    for (tb, tc, key) in CONFIGS {
        let reference = shell_fe(key);
        let conv = frequencies(&duke(tb, tc, true));
        let paper = frequencies(&duke(tb, tc, false));
        let table1 = TABLE1.iter().find(|r| tb == 30.0 && r.0 == tc);
        let _ = write!(
            w,
            "### θ_B = {tb:.0}°, θ_C = {tc:.0}°\n\n\
             | mode | shell FE [Hz] | converged [Hz] | vs shell FE | paper formulation [Hz] | vs shell FE | Table 1 theory [Hz] | Table 1 test [Hz] |\n\
             |---|---|---|---|---|---|---|---|\n"
        );
        for i in 0..MODES {
            let (th, te) = table1.map_or(("-".to_string(), "-".to_string()), |r| {
                (format!("{:.2}", r.1[i]), format!("{:.2}", r.2[i]))
            });
            let _ = writeln!(
                w,
                "| {} | {:.3} | {:.3} | {:+.2} % | {:.3} | {:+.1} % | {th} | {te} |",
                i + 1,
                reference[i],
                conv[i],
                100.0 * (conv[i] / reference[i] - 1.0),
                paper[i],
                100.0 * (paper[i] / reference[i] - 1.0)
            );
        }
        w.push('\n');
    }
    w
}

/// Hand-written reading of the generated numbers above (kept in the
/// generator so the file is reproducible; revisit when re-blessing).
const DISCUSSION: &str = "## Reading the comparison\n\n\
(Written against the numbers above; re-read it when re-blessing.)\n\n\
- **Overall.** foldwing's first two frequencies are 14–34 % below the paper's theory and \
18–47 % below the test, at all three θ_C. Above them foldwing has more modes than the paper: \
10 below 110 Hz against the paper's 6. By nearest frequency, foldwing's modes 4, 5, 7 and 10 \
match the paper's theory modes 3–6 within ±9 % at θ_C = 0°, and modes 3, 6, 8, 9 have no \
counterpart in Table 1 (the test, one accelerometer near the root, saw none either). The \
comparison by order therefore overstates the disagreement from mode 3 on; neither view is a \
good correlation, and it is reported as it is.\n\
- **What the first modes are.** From the sensitivities, twice d ln f / d ln (stiffness \
parameter) is the share of strain energy: for f1 at θ_C = 0°, ≈ 69 % is bending of the \
aluminium plates (E_al: +0.34), ≈ 26 % the A–B hinge springs (K_A: +0.13), ≈ 3 % the B–C \
springs and ≈ 2 % the Lucite fuselage. So mode 1 is B bending with C as a nearly rigid tip \
mass (C carries 85 % of the modal mass) rather than a pure rocking on the springs; the paper \
describes it as dominated by C.\n\
- **Which assumptions matter.** f1 and f2 are most sensitive to the assumed spans l_B \
(−0.83 to −1.26) and l_C (−0.77 to −0.90), then B's quoted thickness (+0.9 for f1) and the \
aluminium constants (ρ: −0.50 exactly, the whole moving mass is aluminium; E: +0.34). The \
handbook E and ρ are uncertain by a few per cent at most, i.e. ≲ 2 % in frequency, and the \
thicknesses and stiffnesses are quoted; the spans and sweeps are reconstructions from the \
lattice counts ([duke.md](duke.md)), uncertain by far more. Closing a −28 % gap in f1 through the \
spans alone would need l_B and l_C some 15 % shorter together — we do not do so: those are \
assumptions, and tuning them to Table 1 would hide the question. The fuselage (l_A, β0, \
Lucite) hardly matters (|d ln f / d ln p| ≤ 0.11).\n\
- **The constraint form.** The paper's Eq. (7) makes the frequencies depend on the absolute \
angle θ_C through cos θ_B / cos θ_C; with the projected constraint, which depends only on the \
relative angle θ_C − θ_B, θ_C = 0° and 60° give identical frequencies. With Eq. (7) f1 falls \
by 32 % from θ_C = 0° to 60° (paper theory 26 %, test 16 %). Neither model carries the \
in-plane motion or gravity that break the symmetry in the real structure.\n\
- **Truncation.** With 20 and 30 elastic modes per component the frequencies fall further \
(f1 −6 %, f2 −7 % at 30 modes): free-interface component modes converge from above, so the \
paper's 10 modes overestimate the frequencies of its own model too; this does not explain the \
gap, it widens it.\n";

#[test]
#[ignore = "validation tier"]
fn duke_table1_validation_is_current() {
    let (md, first) = generate();
    // Both columns of Table 1 (published) have f1 falling from θ_C = 0° to 60°.
    assert!(
        first[2][0] < first[0][0],
        "f1 at 60° = {} not below f1 at 0° = {}",
        first[2][0],
        first[0][0]
    );
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/validation.md");
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    if std::env::var("FW_BLESS").as_deref() == Ok("1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &md).unwrap();
        println!("wrote {}", path.display());
    } else {
        assert!(
            current == md,
            "{} is stale; regenerate with FW_BLESS=1 cargo test --release -p fw-tests --test validation duke_table1 -- --include-ignored\n\
             ---- generated ----\n{md}",
            path.display()
        );
    }
}
