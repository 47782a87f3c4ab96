//! `fw lco`: the steady response against airspeed (LCO amplitude and
//! frequency, the paper's Fig. 21 as numbers), in parallel over speeds.
//! Parses and prints only; the work is `fw_core::pipeline::timedomain`.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use fw_core::Error;
use fw_core::case::parse_grid;
use fw_core::pipeline::timedomain;
use fw_core::report::LcoReport;
use fw_core::timedomain::LcoParams;

use crate::common::{CaseArgs, print_json_with, progress_bar};
use crate::simulate::MarchArgs;

/// `fw lco [CASE] --speeds START:STOP:STEP --duration T [--disturb …]
/// [--sensor …] [--json] [--csv FILE]`.
#[derive(Args)]
pub struct LcoCmd {
    #[command(flatten)]
    input: CaseArgs,
    /// Speeds START:STOP:STEP [m/s] (stop inclusive).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    speeds: String,
    #[command(flatten)]
    march: MarchArgs,
    /// Fraction of each run analysed, at its end (after the transient).
    #[arg(
        long,
        default_value_t = 0.5,
        value_name = "FRACTION",
        allow_negative_numbers = true
    )]
    tail_fraction: f64,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the points as CSV: speed_m_s, response, velocity_peak_m_s,
    /// velocity_rms_m_s, frequency_hz, displacement_peak_m,
    /// hinge_rotation_peak_deg, diverged_at_s.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

impl LcoCmd {
    pub fn run(self) -> Result<(), Error> {
        let speeds = parse_grid("--speeds", &self.speeds)?;
        self.march.check_duration()?;
        let (sensors, disturb) = self.march.specs()?;
        let case = self.input.load()?;
        let model = timedomain::time_model(&case, &sensors)?;
        let params = LcoParams {
            tail_fraction: self.tail_fraction,
            ..LcoParams::default()
        };
        let bar = progress_bar(speeds.len() as u64, "lco");
        let rep = timedomain::lco(
            &case,
            &model,
            &speeds,
            self.march.duration,
            &disturb,
            &self.march.disturb,
            self.march.scheme,
            &params,
            &|n| bar.inc(n as u64),
        )?;
        bar.finish_and_clear();
        if let Some(p) = &self.csv {
            write_csv(p, &rep)?;
        }
        let provenance = self.input.provenance(&case);
        if self.json {
            return print_json_with(&provenance, &rep);
        }
        println!("{}", provenance.heading());
        print!("{}", table(&rep));
        Ok(())
    }
}

/// One row per speed, then the onset.
fn table(r: &LcoReport) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Steady response at {} over the last {:.0} % of {} s per speed (velocity ẇ; settling test: 4 windows within 5 %)",
        r.sensor,
        100.0 * r.tail_fraction,
        r.duration
    );
    let _ = writeln!(
        out,
        "{:>8} {:>10} {:>12} {:>12} {:>9} {:>12} {:>10} {:>12}",
        "U [m/s]",
        "response",
        "peak [m/s]",
        "RMS [m/s]",
        "f [Hz]",
        "w peak [m]",
        "θ [deg]",
        "diverged [s]"
    );
    for p in &r.points {
        let _ = writeln!(
            out,
            "{:>8.2} {:>10} {:>12.4e} {:>12.4e} {:>9.3} {:>12.4e} {:>10.3} {:>12}",
            p.speed,
            p.response.as_str(),
            p.velocity.peak,
            p.velocity.rms,
            p.velocity.frequency_hz,
            p.displacement_peak,
            p.hinge_rotation_peak_deg,
            p.diverged_at.map_or("-".to_string(), |t| format!("{t:.4}"))
        );
    }
    match r.lco_onset {
        Some(u) => {
            let _ = writeln!(
                out,
                "LCO onset: U = {u:.2} m/s (lowest speed with a settled LCO)"
            );
        }
        None => out.push_str("LCO onset: none at these speeds\n"),
    }
    out
}

fn write_csv(path: &Path, r: &LcoReport) -> Result<(), Error> {
    let io =
        |e: std::io::Error| Error::input(path.display().to_string(), format!("cannot write: {e}"));
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    writeln!(
        f,
        "speed_m_s,response,velocity_peak_m_s,velocity_rms_m_s,frequency_hz,displacement_peak_m,hinge_rotation_peak_deg,diverged_at_s"
    )
    .map_err(io)?;
    for p in &r.points {
        writeln!(
            f,
            "{},{},{},{},{},{},{},{}",
            p.speed,
            p.response.as_str(),
            p.velocity.peak,
            p.velocity.rms,
            p.velocity.frequency_hz,
            p.displacement_peak,
            p.hinge_rotation_peak_deg,
            p.diverged_at.map_or(String::new(), |t| t.to_string())
        )
        .map_err(io)?;
    }
    f.flush().map_err(io)
}
