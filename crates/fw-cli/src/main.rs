//! `fw`: the foldwing command line. Parses arguments and dispatches to one
//! module per verb; each loads the case, calls `fw_core::pipeline` and
//! prints tables (stdout), JSON (`--json`, stdout only) or an error (one
//! line on stderr, exit code 2 for bad input, 1 for numerical failure).
//!
//! Verbs: [`case`] (`fw case`), [`modes`] (`fw modes`), [`sweep`]
//! (`fw sweep`), [`aero`] (`fw aero`), [`study`] (`fw study`), [`calibrate`]
//! (`fw calibrate`); shared
//! arguments and output helpers in [`common`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use fw_core::Error;

mod aero;
mod calibrate;
mod case;
mod common;
mod modes;
mod study;
mod sweep;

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
    Case(case::CaseCmd),
    /// Natural modes of each component and of the coupled system.
    Modes(modes::ModesCmd),
    /// Eigen-sweep over airspeed: damping and frequency of every branch,
    /// flutter (onset/offset, hump modes) and divergence (Eqs. 19-20).
    Sweep(sweep::SweepCmd),
    /// Steady rigid-wing lift (CLα, spanwise load) and the generalized
    /// aerodynamic forces of the system modes (Eqs. 11-18).
    Aero(aero::AeroCmd),
    /// One quantity against one parameter, in parallel over its values
    /// (the paper's Figs. 7-9, 12, 13, 15).
    Study(study::StudyCmd),
    /// Fit free case inputs to measured natural frequencies (model
    /// updating), then write the calibrated case.
    Calibrate(calibrate::CalibrateCmd),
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

fn run(command: Command) -> Result<(), Error> {
    match command {
        Command::Case(c) => c.run(),
        Command::Modes(c) => c.run(),
        Command::Sweep(c) => c.run(),
        Command::Aero(c) => c.run(),
        Command::Study(c) => c.run(),
        Command::Calibrate(c) => c.run(),
    }
}
