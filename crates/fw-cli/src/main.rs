//! `fw`: the foldwing command line. Parses arguments, loads the case, calls
//! fw-core and prints tables (stdout), JSON (`--json`, stdout only) or an
//! error (one line on stderr, exit code 2 for bad input, 1 for numerical
//! failure).
//!
//! Verbs: `fw case`, `fw modes [CASE] [--set …] [--json] [--shapes DIR]`,
//! `fw study [CASE] --vary PATH=START:STOP:STEP --quantity modes [--json]`.
//!
//! # Mode-shape files (`fw modes --shapes DIR`)
//! One CSV file per retained system mode (the lowest `modes.system_modes`),
//! `DIR/mode_01.csv`, `DIR/mode_02.csv`, …; DIR is created if missing. Each
//! file starts with three `#` comment lines (mode number, frequency [Hz],
//! zero-frequency flag, units), then the header
//! `component,node,zeta,eta,x,y,z,w,dw_dzeta,dw_deta,ux,uy,uz` and one row
//! per structural mesh node of every component: local (ζ, η) [m], global
//! position (x, y, z) [m], the normal deflection w and its local slopes, and
//! the global displacement vector w·n (unit modal mass: m/√kg and 1/√kg).
//! See `fw_core::coupling::ModeShape3d::to_csv`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::{Case, DUKE_TOML, parse_override, speed_grid};
use fw_core::coupling::{SystemModes, mode_shape_3d};
use fw_core::geometry::Geometry;
use fw_core::structure::PlateModes;
use fw_core::{Error, pipeline, report};

mod sweep_cmd;

#[derive(Parser)]
#[command(
    name = "fw",
    version,
    about = "Aeroelastic stability of folding wings (Tang & Dowell 2008)",
    long_about = "Aeroelastic stability of folding wings by component mode synthesis and an \
                  unsteady vortex lattice (Tang & Dowell, J. Aircraft 2008). With no CASE, \
                  every verb runs the embedded `duke` reference case."
)]
struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print an embedded case as TOML (edit a copy).
    Case {
        /// Name of the embedded case.
        #[arg(default_value = "duke")]
        name: String,
    },
    /// Natural modes of each component and of the coupled system.
    Modes {
        #[command(flatten)]
        input: CaseArgs,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
        /// Write one CSV file per retained system mode into DIR
        /// (mode_01.csv, …): header
        /// component,node,zeta,eta,x,y,z,w,dw_dzeta,dw_deta,ux,uy,uz — per
        /// mesh node, local (zeta, eta) and global (x, y, z) position [m],
        /// normal deflection w and its slopes, global displacement
        /// R(theta) (u_zeta, u_eta, w) (= w·n without the in-plane motion of
        /// 3-D hinges; unit modal mass, m/sqrt(kg)); three leading '#' lines
        /// give the mode number and frequency.
        #[arg(long, value_name = "DIR")]
        shapes: Option<PathBuf>,
        /// Also compute the system frequencies with 10/20/40 elastic modes
        /// per component on the case mesh and on a mesh twice as fine, in
        /// the case's formulation (JSON: "convergence").
        #[arg(long)]
        convergence: bool,
    },
    /// Eigen-sweep over airspeed: damping and frequency of every branch,
    /// flutter (onset/offset, hump modes) and divergence (Eqs. 19-20).
    Sweep {
        #[command(flatten)]
        input: CaseArgs,
        /// Speeds START:STOP:STEP [m/s] (stop inclusive); default the
        /// case's flow.speeds.
        #[arg(long, value_name = "START:STOP:STEP")]
        speeds: Option<String>,
        #[command(flatten)]
        solve: SolveArgs,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
        /// Also write the branches as CSV: speed_m_s, damping_1_s_b1,
        /// frequency_hz_b1, … (damping Re λ [1/s], frequency [Hz]).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
    },
    /// Steady rigid-wing lift (CLα, spanwise load) and the generalized
    /// aerodynamic forces of the system modes (Eqs. 11-18).
    Aero {
        #[command(flatten)]
        input: CaseArgs,
        /// Angle of attack of the steady solution [deg].
        #[arg(long, default_value_t = 1.0)]
        alpha: f64,
        /// Reduced frequency k = ω c_ref / (2U) of a GAF matrix; repeat
        /// for several.
        #[arg(long = "reduced-frequency", value_name = "K")]
        reduced_frequency: Vec<f64>,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
    },
    /// One quantity against one parameter, in parallel over its values
    /// (the paper's Figs. 7-9, 12, 13, 15).
    Study {
        #[command(flatten)]
        input: CaseArgs,
        /// The parameter and its values: PATH=START:STOP:STEP (stop
        /// inclusive), PATH as for --set, e.g. C.fold_angle=0:80:10.
        #[arg(long, value_name = "PATH=START:STOP:STEP")]
        vary: String,
        /// What to compute per value: `flutter` (critical flutter speed
        /// and frequency, divergence) or `modes` (system natural
        /// frequencies).
        #[arg(long, value_enum, default_value_t = Quantity::Flutter)]
        quantity: Quantity,
        #[command(flatten)]
        solve: SolveArgs,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
    },
}

/// What `fw study` computes.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Quantity {
    /// Critical flutter speed and frequency (needs the flutter sweep).
    Flutter,
    /// System natural frequencies.
    Modes,
}

/// Solver options of `fw sweep` and `fw study`.
#[derive(Args)]
struct SolveArgs {
    /// `fast`: Newton continuation of the branch roots on the full-order
    /// lattice with its wake eliminated (exact, no model reduction);
    /// `full`: the dense full-order eigenproblem at every speed (the
    /// reference).
    #[arg(long, value_enum, default_value_t = SolverArg::Fast)]
    solver: SolverArg,
    /// Structural time step: `exact` (exponential, exact structural roots
    /// at every Δt) or `trapezoidal` (paper-style, frequency-warping).
    #[arg(long, value_enum, default_value_t = SchemeArg::Exact)]
    scheme: SchemeArg,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SolverArg {
    Fast,
    Full,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SchemeArg {
    Exact,
    Trapezoidal,
}

impl SolveArgs {
    fn solver(&self) -> Solver {
        match self.solver {
            SolverArg::Fast => Solver::Fast,
            SolverArg::Full => Solver::Full,
        }
    }
    fn scheme(&self) -> Scheme {
        match self.scheme {
            SchemeArg::Exact => Scheme::Exact,
            SchemeArg::Trapezoidal => Scheme::Trapezoidal,
        }
    }
}

#[derive(Args)]
struct CaseArgs {
    /// Case file (TOML); the embedded duke case when omitted.
    case: Option<PathBuf>,
    /// Override a key: PATH=VALUE, a component by name (`B.fold_angle=70`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
}

impl CaseArgs {
    fn load(&self) -> Result<Case, Error> {
        let overrides = self
            .set
            .iter()
            .map(|s| parse_override(s))
            .collect::<Result<Vec<_>, _>>()?;
        let text = match &self.case {
            None => DUKE_TOML.to_string(),
            Some(p) => std::fs::read_to_string(p).map_err(|e| {
                Error::input(
                    p.display().to_string(),
                    format!("cannot read the case file: {e}"),
                )
            })?,
        };
        Case::from_toml_str_with(&text, &overrides)
    }
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} {bar:40} {pos}/{len} speeds ({elapsed})")
    {
        bar.set_style(style);
    }
    bar.set_message(what.to_string());
    bar
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads: must be at least 1");
            return ExitCode::from(2);
        }
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input() { 2 } else { 1 })
        }
    }
}

/// Print `value` as JSON with the case's structural formulation added as
/// a `"structure"` object (provenance of sweep and flutter-study results).
fn print_json_with_structure<T: serde::Serialize>(value: &T, case: &Case) -> Result<(), Error> {
    let err = |e: serde_json::Error| Error::Numerical {
        what: format!("JSON output: {e}"),
    };
    let mut v = serde_json::to_value(value).map_err(err)?;
    if let Some(obj) = v.as_object_mut() {
        obj.insert(
            "structure".into(),
            serde_json::to_value(pipeline::structure_report(case)).map_err(err)?,
        );
    }
    print_json(&v)
}

fn print_json<T: serde::Serialize>(value: &T) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::Numerical {
        what: format!("JSON output: {e}"),
    })?;
    println!("{text}");
    Ok(())
}

fn run(command: Command) -> Result<(), Error> {
    match command {
        Command::Case { name } => {
            if name != "duke" {
                return Err(Error::input(
                    "case",
                    format!("unknown embedded case {name:?} (known: duke)"),
                ));
            }
            print!("{DUKE_TOML}");
            Ok(())
        }
        Command::Modes {
            input,
            json,
            shapes,
            convergence,
        } => {
            let case = input.load()?;
            let (comps, sys, mut rep) = pipeline::modes(&case)?;
            if convergence {
                rep.convergence =
                    Some(pipeline::convergence_report(&case, &[10, 20, 40], &[1, 2])?);
            }
            if let Some(dir) = &shapes {
                let sys = match &sys {
                    Some(s) => s.clone(),
                    None => pipeline::system_modes(&case, &comps)?,
                };
                let n = write_shapes(dir, &case, &comps, &sys)?;
                eprintln!("wrote {n} mode-shape files to {}", dir.display());
            }
            if json {
                return print_json(&rep);
            }
            println!("{}", case.title);
            println!("Component natural frequencies [Hz] (rigid-body modes first):");
            let headers: Vec<String> = rep
                .components
                .iter()
                .map(|c| format!("{} ({})", c.name, format!("{:?}", c.support).to_lowercase()))
                .collect();
            let columns: Vec<Vec<f64>> = rep
                .components
                .iter()
                .map(|c| c.frequencies_hz.clone())
                .collect();
            print!("{}", report::frequency_table(&headers, &columns));
            for c in &rep.components {
                let n_rigid = c.rigid.iter().filter(|&&r| r).count();
                if n_rigid > 0 {
                    println!(
                        "{}: {} rigid-body modes (first {} rows), {} dofs",
                        c.name, n_rigid, n_rigid, c.dofs
                    );
                } else {
                    println!("{}: {} dofs", c.name, c.dofs);
                }
            }
            if let Some(s) = &rep.system {
                println!();
                println!("Structure: {}", structure_line(&rep.structure));
                println!(
                    "System natural frequencies [Hz] (component mode synthesis, Eqs. 3-9; \
                     {} hinge constraints; first {} retained):",
                    s.constraint_rank, s.retained
                );
                print!(
                    "{}",
                    report::frequency_table(
                        &["system".to_string()],
                        std::slice::from_ref(&s.frequencies_hz)
                    )
                );
                let n_mech = s.mechanism.iter().filter(|&&m| m).count();
                if n_mech > 0 {
                    println!(
                        "{n_mech} zero-frequency mode(s): a hinge without stiffness (mechanism) \
                         or rigid-body motion"
                    );
                }
            }
            if let Some(c) = &rep.convergence {
                println!();
                println!(
                    "Convergence of the system frequencies [Hz] ({}); N = elastic modes per \
                     component, mesh = factor on every component mesh; the last column is the yardstick:",
                    structure_line(&rep.structure)
                );
                let headers: Vec<String> = c
                    .runs
                    .iter()
                    .map(|r| format!("N={} mesh x{}", r.component_modes, r.mesh_factor))
                    .collect();
                let columns: Vec<Vec<f64>> =
                    c.runs.iter().map(|r| r.frequencies_hz.clone()).collect();
                print!("{}", report::frequency_table(&headers, &columns));
                println!("Largest relative change against the finest run:");
                for (h, r) in headers.iter().zip(&c.runs) {
                    let worst = r
                        .relative_to_finest
                        .iter()
                        .fold(0.0f64, |a, x| a.max(x.abs()));
                    println!("  {h:>16}: {worst:.2e}");
                }
            }
            Ok(())
        }
        Command::Sweep {
            input,
            speeds,
            solve,
            json,
            csv,
        } => {
            let case = input.load()?;
            let speeds = match speeds {
                Some(s) => sweep_cmd::parse_range("--speeds", &s)?,
                None => case.speeds(),
            };
            let bar = progress_bar(speeds.len() as u64, "sweep");
            let res = pipeline::sweep(&case, &speeds, solve.solver(), solve.scheme(), &|n| {
                bar.inc(n as u64)
            })?;
            bar.finish_and_clear();
            if let Some(path) = csv {
                sweep_cmd::write_csv(&path, &res)?;
            }
            if json {
                return print_json_with_structure(&res, &case);
            }
            println!("{}", case.title);
            println!(
                "Eigen-sweep ({} solver, aerodynamic order {}): damping g = Re λ [1/s], frequency f [Hz] per branch",
                res.solver, res.aero_order
            );
            print!("{}", sweep_cmd::table(&res));
            Ok(())
        }
        Command::Aero {
            input,
            alpha,
            reduced_frequency,
            json,
        } => {
            let case = input.load()?;
            let rep = pipeline::aero_report(&case, alpha.to_radians(), &reduced_frequency)?;
            if json {
                return print_json(&rep);
            }
            println!("{}", case.title);
            println!(
                "Steady rigid wing: CLα = {:.4} /rad on S_ref = {:.5} m², CL = {:.4} at α = {alpha}°",
                rep.cl_alpha, rep.reference_area, rep.cl
            );
            println!(
                "{:>9} {:>6} {:>9} {:>9} {:>9} {:>9}",
                "component", "strip", "y [m]", "z [m]", "c [m]", "cl"
            );
            for s in &rep.strips {
                println!(
                    "{:>9} {:>6} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
                    case.components[s.component].name,
                    s.strip + 1,
                    s.y,
                    s.z,
                    s.chord,
                    s.cl
                );
            }
            for g in &rep.gaf {
                println!(
                    "\nGAF at k = {} (c_ref = {:.4} m): Q/(q∞) per unit modal coordinate, real + i·imag",
                    g.k, rep.reference_chord
                );
                for (r, (re, im)) in g.re.iter().zip(&g.im).enumerate() {
                    let row: Vec<String> = re
                        .iter()
                        .zip(im)
                        .map(|(a, b)| format!("{a:+.3e}{b:+.3e}i"))
                        .collect();
                    println!("  {:>2}: {}", r + 1, row.join("  "));
                }
            }
            Ok(())
        }
        Command::Study {
            input,
            vary,
            quantity,
            solve,
            json,
        } => {
            let (path, values) = parse_vary(&vary)?;
            let case = input.load()?;
            if quantity == Quantity::Flutter {
                let rep =
                    pipeline::study_flutter(&case, &path, &values, solve.solver(), solve.scheme())?;
                if json {
                    return print_json_with_structure(&rep, &case);
                }
                println!("{}", case.title);
                println!(
                    "Critical flutter/divergence against {path} (speeds {:?} m/s):",
                    case.flow.speeds
                );
                println!(
                    "{:>12}  {:>10}  {:>10}  {:>10}  {:>12}",
                    path, "U_c [m/s]", "f_c [Hz]", "kind", "U_div [m/s]"
                );
                for (k, v) in rep.values.iter().enumerate() {
                    let (u, f, kind) = match &rep.critical[k] {
                        Some(c) => (
                            format!("{:.2}", c.speed),
                            format!("{:.2}", c.frequency_hz),
                            c.kind.clone(),
                        ),
                        None => ("-".into(), "-".into(), "stable".into()),
                    };
                    let d = rep.divergence[k]
                        .as_ref()
                        .map_or("-".to_string(), |d| format!("{:.2}", d.speed));
                    println!("{v:>12.4}  {u:>10}  {f:>10}  {kind:>10}  {d:>12}");
                }
                return Ok(());
            }
            let rep = pipeline::study_modes(&case, &path, &values)?;
            if json {
                return print_json(&rep);
            }
            println!("{}", case.title);
            println!("System natural frequencies [Hz] against {path}:");
            let shown = case
                .modes
                .system_modes
                .min(rep.frequencies_hz.iter().map(Vec::len).min().unwrap_or(0));
            print!("{:>12}", path);
            for m in 1..=shown {
                print!("  {:>9}", format!("mode {m}"));
            }
            println!();
            for (v, f) in rep.values.iter().zip(&rep.frequencies_hz) {
                print!("{v:>12.4}");
                for x in &f[..shown] {
                    print!("  {x:>9.3}");
                }
                println!();
            }
            Ok(())
        }
    }
}

/// `--vary PATH=START:STOP:STEP` → the path and the values (stop inclusive).
/// One line naming the structural formulation.
fn structure_line(s: &report::StructureReport) -> String {
    let hinges: Vec<String> = s
        .hinges
        .iter()
        .map(|h| {
            format!(
                "{}: {} kinematics, {}",
                h.component,
                h.kinematics.as_str(),
                if h.pad_width > 0.0 {
                    format!("{} m pads", h.pad_width)
                } else {
                    "point attachments".to_string()
                }
            )
        })
        .collect();
    format!("{} synthesis; {}", s.synthesis.as_str(), hinges.join("; "))
}

fn parse_vary(arg: &str) -> Result<(String, Vec<f64>), Error> {
    let bad = |why: &str| Error::input("--vary", format!("{arg:?}: {why}"));
    let (path, range) = arg
        .split_once('=')
        .ok_or_else(|| bad("expected PATH=START:STOP:STEP"))?;
    let path = path.trim();
    if path.is_empty() {
        return Err(bad("empty PATH"));
    }
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(bad("expected START:STOP:STEP"));
    }
    let mut nums = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        nums[k] = p
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(&format!("{p:?} is not a number")))?;
    }
    let [start, stop, step] = nums;
    if step <= 0.0 {
        return Err(bad("STEP must be positive"));
    }
    if stop < start {
        return Err(bad("STOP is below START"));
    }
    let n = ((stop - start) / step + 1e-9).floor() + 1.0;
    if n > 10_000.0 {
        return Err(bad("more than 10000 values"));
    }
    Ok((path.to_string(), speed_grid(start, stop, step)))
}

/// Write the retained system modes as CSV files (format: module doc).
fn write_shapes(
    dir: &Path,
    case: &Case,
    comps: &[PlateModes],
    sys: &SystemModes,
) -> Result<usize, Error> {
    let io = |e: std::io::Error| {
        Error::input(
            dir.display().to_string(),
            format!("cannot write mode shapes: {e}"),
        )
    };
    std::fs::create_dir_all(dir).map_err(io)?;
    let geometry = Geometry::from_case(case);
    let n = case.modes.system_modes.min(sys.n_modes());
    for r in 0..n {
        let shape = mode_shape_3d(&geometry, comps, sys, r)?;
        std::fs::write(dir.join(format!("mode_{:02}.csv", r + 1)), shape.to_csv()).map_err(io)?;
    }
    Ok(n)
}
