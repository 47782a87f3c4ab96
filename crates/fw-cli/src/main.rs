//! `fw`: the foldwing command line. Parses arguments and dispatches to one
//! module per verb; each loads the case, calls `fw_core::pipeline` and
//! prints tables (stdout), JSON (`--json`, stdout only) or an error (one
//! line on stderr, exit code 2 for bad input, 1 for numerical failure).
//!
//! Verbs: [`case`] (`fw case`), [`modes`] (`fw modes`), [`sweep`]
//! (`fw sweep`), [`aero`] (`fw aero`), [`study`] (`fw study`), [`batch`]
//! (`fw batch`, many cases in parallel, JSON lines), [`simulate`]
//! (`fw simulate`), [`lco`] (`fw lco`), [`calibrate`] (`fw calibrate`); shared
//! arguments and output helpers in [`common`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use fw_core::Error;

mod aero;
mod batch;
mod calibrate;
mod case;
mod common;
mod lco;
mod modes;
mod simulate;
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
    /// One verb over many case files (globs), in parallel over the cases:
    /// one JSON line per case; exit code 0 all ok, 1 some numerical
    /// failure, 2 some bad input (2 before 1).
    Batch(batch::BatchCmd),
    /// Time simulation at one airspeed with the case's hinge laws
    /// (freeplay, cubic, bilinear): sensor and hinge time series (Eq. 19).
    Simulate(simulate::SimulateCmd),
    /// Limit-cycle amplitude and frequency against airspeed, in parallel
    /// over speeds (the paper's Figs. 19-21).
    Lco(lco::LcoCmd),
    /// Fit free case inputs to measured natural frequencies (model
    /// updating), then write the calibrated case.
    Calibrate(calibrate::CalibrateCmd),
}

/// `--threads` beyond this many per core only adds overhead.
const MAX_THREADS_PER_CORE: usize = 4;

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        if n == 0 || n > MAX_THREADS_PER_CORE * cores {
            eprintln!(
                "error: --threads: must lie in 1..={} ({MAX_THREADS_PER_CORE} per core on this machine's {cores}), got {n}",
                MAX_THREADS_PER_CORE * cores
            );
            return ExitCode::from(2);
        }
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let command = match cli.command {
        Command::Batch(c) => return c.main(),
        other => other,
    };
    match run(command) {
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
        Command::Batch(_) => unreachable!("dispatched in main"),
        Command::Simulate(c) => c.run(),
        Command::Lco(c) => c.run(),
        Command::Calibrate(c) => c.run(),
    }
}
