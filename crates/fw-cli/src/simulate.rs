//! `fw simulate`: one time simulation at one airspeed (the coupled lattice
//! and structure marched in time with the case's hinge laws), streamed to
//! CSV, or held in memory for `--json` and the summary. Parses and prints
//! only; the work is `fw_core::pipeline::timedomain`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use fw_core::Error;
use fw_core::aeroelastic::Scheme;
use fw_core::pipeline::timedomain::{self, TailSink, TimeModel};
use fw_core::report::SimulationReport;
use fw_core::timedomain::{
    DisturbanceSpec, History, LcoParams, Sample, SensorSpec, Sink, Tee, check_stored, steady,
};

use crate::common::{CaseArgs, print_json_with, step_bar};

/// Arguments shared by `fw simulate` and `fw lco`.
#[derive(Args)]
pub struct MarchArgs {
    /// Simulated duration per run [s].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub duration: f64,
    /// Initial disturbance (repeatable): `impulse:SENSOR=I` (impulse [N s]
    /// normal to the plate at a sensor point), `nu:K=V` / `nudot:K=V`
    /// (initial displacement / velocity of system mode K). Default: an
    /// impulse of 1e-4 N s at the first sensor.
    #[arg(long, value_name = "SPEC")]
    pub disturb: Vec<String>,
    /// Sensor (repeatable): `COMPONENT.tip_te|tip_le|tip_mid|root_te|root_le`
    /// or `COMPONENT@ZETA,ETA` [m, component frame]. Default: the tip
    /// trailing edge of every component but the first (B.tip_te, C.tip_te).
    #[arg(long, value_name = "SPEC")]
    pub sensor: Vec<String>,
    /// Structural time step: `exact` (exponential) or `trapezoidal`.
    #[arg(long, default_value = "exact", value_name = "exact|trapezoidal")]
    pub scheme: Scheme,
}

impl MarchArgs {
    /// The parsed sensors and disturbances.
    pub fn specs(&self) -> Result<(Vec<SensorSpec>, Vec<DisturbanceSpec>), Error> {
        let sensors = self
            .sensor
            .iter()
            .map(|s| SensorSpec::parse("--sensor", s))
            .collect::<Result<Vec<_>, _>>()?;
        let disturb = self
            .disturb
            .iter()
            .map(|s| DisturbanceSpec::parse("--disturb", s))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((sensors, disturb))
    }

    /// Check the duration before any model is built.
    pub fn check_duration(&self) -> Result<(), Error> {
        fw_core::timedomain::check_duration(self.duration)
    }
}

/// `fw simulate [CASE] --speed U --duration T [--disturb …] [--sensor …]
/// [--every K] [--csv FILE] [--json]`.
#[derive(Args)]
pub struct SimulateCmd {
    #[command(flatten)]
    input: CaseArgs,
    /// Airspeed U [m/s].
    #[arg(long, value_name = "M_PER_S", allow_negative_numbers = true)]
    speed: f64,
    #[command(flatten)]
    march: MarchArgs,
    /// Record every K-th lattice step (default 1: every step).
    #[arg(
        long,
        default_value_t = 1,
        value_name = "K",
        allow_negative_numbers = true
    )]
    every: usize,
    /// Stream the time series to FILE as CSV (memory flat in the
    /// duration): time_s, then per sensor w_<name>_m, v_<name>_m_s, per
    /// hinge attachment theta_<name>_deg, moment_<name>_N_m.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Print one JSON document on stdout with the whole time series (held
    /// in memory: at most 10⁶ samples).
    #[arg(long)]
    json: bool,
}

/// A sink writing CSV rows.
struct CsvSink<W: Write> {
    out: W,
    path: String,
}

impl<W: Write> CsvSink<W> {
    fn header(&mut self, model: &TimeModel) -> Result<(), Error> {
        let mut h = vec!["time_s".to_string()];
        for s in &model.sensors {
            h.push(format!("w_{}_m", s.name));
            h.push(format!("v_{}_m_s", s.name));
        }
        for n in &model.hinges.names {
            h.push(format!("theta_{n}_deg"));
            h.push(format!("moment_{n}_N_m"));
        }
        writeln!(self.out, "{}", h.join(",")).map_err(|e| self.io(e))
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::input(self.path.clone(), format!("cannot write: {e}"))
    }
}

impl<W: Write> Sink for CsvSink<W> {
    fn record(&mut self, s: &Sample) -> Result<(), Error> {
        let mut row = String::with_capacity(256);
        use std::fmt::Write as _;
        let _ = write!(row, "{}", s.time);
        for (w, v) in s.displacement.iter().zip(s.velocity) {
            let _ = write!(row, ",{w},{v}");
        }
        for (t, m) in s.hinge_rotation.iter().zip(s.hinge_moment) {
            let _ = write!(row, ",{},{m}", t.to_degrees());
        }
        writeln!(self.out, "{row}").map_err(|e| self.io(e))
    }
}

/// Discards samples.
struct Discard;

impl Sink for Discard {
    fn record(&mut self, _: &Sample) -> Result<(), Error> {
        Ok(())
    }
}

impl SimulateCmd {
    pub fn run(self) -> Result<(), Error> {
        if self.every == 0 {
            return Err(Error::input("--every", "must be at least 1"));
        }
        self.march.check_duration()?;
        let (sensors, disturb) = self.march.specs()?;
        let case = self.input.load()?;
        let model = timedomain::time_model(&case, &sensors)?;
        let dist = timedomain::disturbances(&model, &disturb)?;
        let (mut sim, steps) = timedomain::simulation(
            &model,
            self.speed,
            self.march.duration,
            &dist,
            self.march.scheme,
        )?;
        if self.json {
            check_stored(steps, self.every)?;
        }
        let params = LcoParams::default();
        let mut tail = TailSink::for_run(steps, self.every, &params);
        let mut history = History::default();
        let mut csv = match &self.csv {
            Some(p) => {
                let file = std::fs::File::create(p).map_err(|e| {
                    Error::input(p.display().to_string(), format!("cannot write: {e}"))
                })?;
                let mut c = CsvSink {
                    out: std::io::BufWriter::new(file),
                    path: p.display().to_string(),
                };
                c.header(&model)?;
                Some(c)
            }
            None => None,
        };
        let mut discard = Discard;
        let bar = step_bar(steps as u64, "simulate");
        {
            let keep: &mut dyn Sink = if self.json {
                &mut history
            } else {
                &mut discard
            };
            let mut both = Tee(&mut tail, keep);
            let mut all: Box<dyn Sink + '_> = match csv.as_mut() {
                Some(c) => Box::new(Tee(&mut both, c)),
                None => Box::new(both),
            };
            let result = sim.run(steps, self.every, all.as_mut(), &|k| bar.inc(k as u64));
            bar.finish_and_clear();
            drop(all);
            if let Some(c) = csv.as_mut() {
                c.out.flush().map_err(|e| c.io(e))?;
            }
            result?;
        }
        let dt = sim.dt() * self.every as f64;
        let st = steady(&tail.velocity, dt, &params);
        if self.json {
            let sensors: Vec<String> = model.sensors.iter().map(|s| s.name.clone()).collect();
            let json = SimulationReport::from_history(
                &case.title,
                self.speed,
                sim.dt(),
                steps,
                self.every,
                &sensors,
                &model.hinges.names,
                &history,
                st,
            );
            return print_json_with(&self.input.provenance(&case), &json);
        }
        println!("{}", self.input.provenance(&case).heading());
        println!(
            "Time march at U = {} m/s: {steps} lattice steps of Δt = {:.4e} s ({} s){}",
            self.speed,
            sim.dt(),
            steps as f64 * sim.dt(),
            if model.hinges.is_nonlinear() {
                ", nonlinear hinges"
            } else {
                ", linear hinges"
            }
        );
        if let Some(p) = &self.csv {
            println!("time series: {}", p.display());
        }
        println!(
            "{} velocity over the last half: {} — peak {:.4e} m/s, RMS {:.4e} m/s, dominant frequency {:.3} Hz",
            model.sensors.first().map_or("-", |s| s.name.as_str()),
            st.response,
            st.peak,
            st.rms,
            st.frequency_hz
        );
        println!(
            "{} deflection peak over the last half: {:.4e} m; largest hinge rotation {:.3} deg",
            model.sensors.first().map_or("-", |s| s.name.as_str()),
            steady(&tail.displacement, dt, &params).peak,
            tail.hinge_peak.to_degrees()
        );
        Ok(())
    }
}
