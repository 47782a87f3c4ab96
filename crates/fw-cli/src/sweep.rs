//! `fw sweep`: the eigen-sweep (or, with `--method pk`, the p-k sweep)
//! table, flutter/divergence summary, JSON and CSV output. Parses and
//! prints only; the work is `fw_core::pipeline`.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use fw_core::aeroelastic::Method;
use fw_core::case::{Case, parse_grid};
use fw_core::report::{InstabilityKind, Provenance, SweepResult};
use fw_core::{Error, pipeline};

use crate::common::{CaseArgs, SolveArgs, print_json_with, progress_bar};

/// `fw sweep [CASE] [--speeds START:STOP:STEP] [--set …] [--json] [--csv FILE]`.
#[derive(Args)]
pub struct SweepCmd {
    #[command(flatten)]
    input: CaseArgs,
    /// Speeds START:STOP:STEP [m/s] (stop inclusive); default the
    /// case's flow.speeds.
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    speeds: Option<String>,
    #[command(flatten)]
    solve: SolveArgs,
    /// Flutter method: `eigen` (the roots of the discrete-time state space,
    /// exact at every speed) or `pk` (Nastran's p-k method on the lattice
    /// GAFs, settings in the case's [pk] section; `--solver` does not apply).
    #[arg(long, default_value = "eigen", value_name = "eigen|pk")]
    method: Method,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the branches as CSV: speed_m_s, damping_1_s_b1,
    /// frequency_hz_b1, … (damping Re λ [1/s], frequency [Hz]; with
    /// `--method pk` also g_b1, k_b1, …).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

impl SweepCmd {
    pub fn run(self) -> Result<(), Error> {
        let case = self.input.load()?;
        let provenance = self.input.provenance(&case);
        let bar = progress_bar(speed_count(&case, self.speeds.as_deref())?, "sweep");
        let res = compute_with(
            &case,
            self.speeds.as_deref(),
            &self.solve,
            self.method,
            &|n| bar.inc(n as u64),
        )?;
        bar.finish_and_clear();
        if let Some(path) = &self.csv {
            write_csv(path, &provenance, &res)?;
        }
        if self.json {
            return print_json_with(&provenance, &res);
        }
        println!("{}", provenance.heading());
        if res.method == Method::Pk {
            println!(
                "p-k sweep (aerodynamic order {}, {} reduced frequencies, linear in k): damping g = 2 Re p / Im p [-], frequency f [Hz] per branch",
                res.aero_order,
                res.pk.as_ref().map_or(0, |p| p.reduced_frequencies.len())
            );
        } else {
            println!(
                "Eigen-sweep ({} solver, aerodynamic order {}): damping g = Re λ [1/s], frequency f [Hz] per branch",
                res.solver, res.aero_order
            );
        }
        print!("{}", table(&res));
        Ok(())
    }
}

/// The speed grid of `fw sweep --speeds START:STOP:STEP` [m/s], or the
/// case's `flow.speeds` without it.
fn speeds_of(case: &Case, speeds: Option<&str>) -> Result<Vec<f64>, Error> {
    match speeds {
        Some(s) => parse_grid("--speeds", s),
        None => Ok(case.speeds()),
    }
}

/// How many speeds the sweep visits (for the progress bar).
fn speed_count(case: &Case, speeds: Option<&str>) -> Result<u64, Error> {
    Ok(speeds_of(case, speeds)?.len() as u64)
}

/// The sweep of `fw sweep` (and of `fw batch --verb sweep`): `case` over
/// `speeds` (START:STOP:STEP [m/s], default its `flow.speeds`) with the
/// chosen solver; `progress` gets the number of speeds done.
pub fn compute(
    case: &Case,
    speeds: Option<&str>,
    solve: &SolveArgs,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult, Error> {
    compute_with(case, speeds, solve, Method::Eigen, progress)
}

/// [`compute`] with the flutter method: the eigen-sweep or the p-k sweep.
pub fn compute_with(
    case: &Case,
    speeds: Option<&str>,
    solve: &SolveArgs,
    method: Method,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult, Error> {
    let speeds = speeds_of(case, speeds)?;
    match method {
        Method::Eigen => pipeline::sweep(case, &speeds, solve.solver, solve.scheme, progress),
        Method::Pk => pipeline::sweep_pk(case, &speeds, progress),
    }
}

/// The human-readable sweep: one row per speed, damping [1/s] and frequency
/// [Hz] per branch, then the flutter and divergence summary.
fn table(r: &SweepResult) -> String {
    let mut out = String::new();
    use std::fmt::Write as _;
    let pk = r.method == Method::Pk;
    let _ = write!(out, "{:>8}", "U [m/s]");
    for (i, _) in r.branches.iter().enumerate() {
        let head = if pk {
            format!("g{0} [-] f{0} [Hz]", i + 1)
        } else {
            format!("g{0} [1/s] f{0} [Hz]", i + 1)
        };
        let _ = write!(out, " {head:>16}");
    }
    out.push('\n');
    for (k, u) in r.speeds.iter().enumerate() {
        let _ = write!(out, "{u:>8.2}");
        for b in &r.branches {
            match b.g.as_ref().filter(|_| pk) {
                Some(g) => match g[k] {
                    Some(g) => {
                        let _ = write!(out, " {g:>8.4} {:>7.2}", b.frequency_hz[k]);
                    }
                    None => {
                        let _ = write!(out, " {:>8} {:>7.2}", "real", b.frequency_hz[k]);
                    }
                },
                None => {
                    let _ = write!(out, " {:>8.2} {:>7.2}", b.damping[k], b.frequency_hz[k]);
                }
            }
        }
        out.push('\n');
    }
    out.push('\n');
    if r.flutter.is_empty() {
        out.push_str("flutter: none in the speed range\n");
    }
    for f in &r.flutter {
        let _ = writeln!(
            out,
            "flutter {:<6} branch {:>2}: U = {:.2} m/s, f = {:.2} Hz",
            f.kind.as_str(),
            f.branch + 1,
            f.speed,
            f.frequency_hz
        );
    }
    match &r.divergence {
        Some(d) if d.below_range => {
            let _ = writeln!(
                out,
                "divergence: already divergent at the first speed, U ≤ {:.2} m/s",
                d.speed
            );
        }
        Some(d) => {
            let _ = writeln!(out, "divergence: U = {:.2} m/s", d.speed);
        }
        None => out.push_str("divergence: none in the speed range\n"),
    }
    match &r.critical {
        Some(c) if c.kind == InstabilityKind::UnstableBelowRange => {
            let which: Vec<String> = c.branches.iter().map(|b| (b + 1).to_string()).collect();
            let what = if c.untracked > 0 {
                format!(
                    "{} root(s) that no branch follows outside the unit circle, f = {:.2} Hz,",
                    c.untracked, c.frequency_hz
                )
            } else if which.is_empty() {
                "divergent".to_string()
            } else {
                format!("branch {} unstable", which.join(", "))
            };
            let _ = writeln!(
                out,
                "critical: unstable below the sweep range ({what} at its first speed, \
                 U = {:.2} m/s): lower the first speed to find the instability",
                c.speed
            );
        }
        Some(c) => {
            let _ = writeln!(
                out,
                "critical: {} at U = {:.2} m/s, f = {:.2} Hz{}",
                c.kind,
                c.speed,
                c.frequency_hz,
                if c.untracked > 0 {
                    format!(
                        " (a root that no branch follows: {} outside the unit circle above it)",
                        c.untracked
                    )
                } else {
                    String::new()
                }
            );
        }
        None => out.push_str("critical: stable over the speed range\n"),
    }
    out
}

/// Write the sweep as CSV: the provenance as `#` comment lines, then
/// `speed_m_s, damping_1_s_b1, frequency_hz_b1, …`.
fn write_csv(path: &Path, provenance: &Provenance, r: &SweepResult) -> Result<(), Error> {
    let io =
        |e: std::io::Error| Error::input(path.display().to_string(), format!("cannot write: {e}"));
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    write!(f, "{}", provenance.csv_comments()).map_err(io)?;
    let mut header = vec!["speed_m_s".to_string()];
    let pk = r.method == Method::Pk;
    for i in 1..=r.branches.len() {
        header.push(format!("damping_1_s_b{i}"));
        header.push(format!("frequency_hz_b{i}"));
        if pk {
            header.push(format!("g_b{i}"));
            header.push(format!("k_b{i}"));
        }
    }
    writeln!(f, "{}", header.join(",")).map_err(io)?;
    for (k, u) in r.speeds.iter().enumerate() {
        let mut row = vec![format!("{u}")];
        for b in &r.branches {
            row.push(format!("{}", b.damping[k]));
            row.push(format!("{}", b.frequency_hz[k]));
            if pk {
                // An empty g field: a real root (no g).
                let g = b.g.as_ref().and_then(|g| g[k]);
                row.push(g.map_or(String::new(), |g| format!("{g}")));
                let kk = b.reduced_frequency.as_ref().map_or(0.0, |v| v[k]);
                row.push(format!("{kk}"));
            }
        }
        writeln!(f, "{}", row.join(",")).map_err(io)?;
    }
    f.flush().map_err(io)
}
