//! Pipeline of the time march: case → component modes → system modes
//! (with the hinge rows g_j) → lattice → [`TimeModel`] → simulations
//! (`fw simulate`, `fw lco`). Only plain data flows between the stages.

use rayon::prelude::*;

use crate::aero::LatticeMap;
use crate::aeroelastic::{Scheme, Solver, Structure, check_resolution};
use crate::case::Case;
use crate::coupling::sample_system_modes;
use crate::error::{Error, Result};
use crate::geometry::Geometry;
use crate::report::{LcoPoint, LcoReport, SimulationReport};
use crate::timedomain::lco::{LcoParams, steady, tail_start};
use crate::timedomain::simulate::rotation_map;
use crate::timedomain::{
    Disturbance, DisturbanceSpec, DivergenceLimits, HingeSet, History, Location, Response, Sample,
    Sensor, SensorSpec, Simulation, Sink, Tee, check_stored, steps_for,
};

/// The impulse of the default disturbance [N s], applied normal to the
/// plate at the first sensor: 10⁻⁴ N s. An assumption of the interface
/// (the paper states no disturbance); `--disturb` sets any other.
pub const DEFAULT_IMPULSE: f64 = 1e-4;

/// Everything a time simulation of one configuration needs, at any speed.
pub struct TimeModel {
    /// The truncated structural model (Eq. 10).
    pub structure: Structure,
    /// The lattice's one-step map in the R system modes.
    pub lattice: LatticeMap,
    /// The hinge attachment points and their laws.
    pub hinges: HingeSet,
    /// The sensors.
    pub sensors: Vec<Sensor>,
    /// Air density ρ [kg/m³].
    pub density: f64,
}

/// The default sensors: the tip trailing edge of every component but the
/// first (of the only one for a single plate): `B.tip_te`, `C.tip_te` on
/// the duke case.
pub fn default_sensors(case: &Case) -> Vec<SensorSpec> {
    let skip = usize::from(case.components.len() > 1);
    case.components
        .iter()
        .skip(skip)
        .map(|c| SensorSpec {
            name: format!("{}.tip_te", c.name),
            component: c.name.clone(),
            location: Location::TipTrailingEdge,
        })
        .collect()
}

/// The time model of `case` with `sensors` (the [`default_sensors`] when
/// empty).
///
/// Errors: [`Error::Input`] at `--sensor` for an unknown component or a
/// point off its plate; as the modes and lattice stages.
pub fn time_model(case: &Case, sensors: &[SensorSpec]) -> Result<TimeModel> {
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = super::aero_basis(case, &comps, Solver::Full)?;
    let model = super::flutter_model(case, &system, &basis)?;
    let R = case.modes.system_modes;
    let modal = system.truncated(R, case.modes.damping_ratio)?;
    let D = rotation_map(&system.hinge_rotation, &modal.Pi);
    let mut stiffness = Vec::new();
    let mut laws = Vec::new();
    let mut names = Vec::new();
    for &(k, j) in &system.hinge_points {
        let c = &case.components[k];
        let h = c.hinge.as_ref().ok_or_else(|| {
            Error::input(format!("components[{k}].hinge"), "missing for a hinge row")
        })?;
        stiffness.push(h.stiffness);
        laws.push(h.nonlinearity.as_ref().map(|n| n.law()));
        names.push(format!("{}.hinge.points[{j}]", c.name));
    }
    let specs = if sensors.is_empty() {
        default_sensors(case)
    } else {
        sensors.to_vec()
    };
    let geometry = Geometry::from_case(case);
    let sensors = specs
        .iter()
        .map(|s| {
            let k = case.component_index(&s.component).ok_or_else(|| {
                let known: Vec<&str> = case.components.iter().map(|c| c.name.as_str()).collect();
                Error::input(
                    "--sensor",
                    format!(
                        "{:?}: unknown component {:?} (components: {})",
                        s.name,
                        s.component,
                        known.join(", ")
                    ),
                )
            })?;
            let g = &geometry.components[k];
            let l = g.span;
            let p = match s.location {
                Location::TipTrailingEdge => [g.trailing_edge(l), l],
                Location::TipLeadingEdge => [g.leading_edge(l), l],
                Location::TipMidChord => [0.5 * (g.leading_edge(l) + g.trailing_edge(l)), l],
                Location::RootTrailingEdge => [g.root_chord, 0.0],
                Location::RootLeadingEdge => [0.0, 0.0],
                Location::Point(p) => p,
            };
            let field =
                sample_system_modes(&comps[k], &system, k, &[p], R).map_err(|e| match e {
                    Error::Input { reason, .. } => {
                        Error::input("--sensor", format!("{:?}: {reason}", s.name))
                    }
                    other => other,
                })?;
            Ok(Sensor {
                name: s.name.clone(),
                shape: field.w.iter().map(|w| w[0]).collect(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(TimeModel {
        structure: model.structure,
        lattice: model.lattice.into_map()?,
        hinges: HingeSet {
            rotation: D,
            stiffness,
            laws,
            names,
        },
        sensors,
        density: case.flow.density,
    })
}

/// Check a speed of a time simulation: positive, finite, and resolving
/// every structural frequency by the lattice step (as the sweep's first
/// speed); errors name `key`.
pub fn check_speed(model: &TimeModel, key: &str, speed: f64) -> Result<()> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(Error::input(
            key,
            format!("must be positive and finite, got {speed} m/s"),
        ));
    }
    check_resolution(&model.structure, model.lattice.panel_length, speed).map_err(|e| match e {
        Error::Input { reason, .. } => Error::input(key, reason),
        other => other,
    })
}

/// The disturbances of `specs` resolved against the model's sensors (a
/// sensor point named by an impulse must be one of them); the default
/// ([`DEFAULT_IMPULSE`] at the first sensor) when empty.
pub fn disturbances(model: &TimeModel, specs: &[DisturbanceSpec]) -> Result<Vec<Disturbance>> {
    if specs.is_empty() {
        if model.sensors.is_empty() {
            return Err(Error::input(
                "--disturb",
                "no sensor to apply the default impulse at",
            ));
        }
        return Ok(vec![Disturbance::Impulse {
            sensor: 0,
            impulse: DEFAULT_IMPULSE,
        }]);
    }
    specs
        .iter()
        .map(|s| match s {
            DisturbanceSpec::Impulse { sensor, impulse } => {
                let i = model
                    .sensors
                    .iter()
                    .position(|x| x.name == sensor.name)
                    .ok_or_else(|| {
                        Error::input(
                            "--disturb",
                            format!(
                                "impulse at {:?}, which is not a sensor (add --sensor {})",
                                sensor.name, sensor.name
                            ),
                        )
                    })?;
                Ok(Disturbance::Impulse {
                    sensor: i,
                    impulse: *impulse,
                })
            }
            DisturbanceSpec::ModalDisplacement { mode, value } => {
                Ok(Disturbance::ModalDisplacement {
                    mode: *mode,
                    value: *value,
                })
            }
            DisturbanceSpec::ModalVelocity { mode, value } => Ok(Disturbance::ModalVelocity {
                mode: *mode,
                value: *value,
            }),
        })
        .collect()
}

/// A simulation of `model` at `speed` [m/s] from `disturbances`
/// ([`disturbances`]), ready to run; also returns its step count for
/// `duration` [s].
///
/// Errors: [`Error::Input`] at `--speed` (not positive, or the step does
/// not resolve the structure) and `--duration` ([`steps_for`]).
pub fn simulation<'a>(
    model: &'a TimeModel,
    speed: f64,
    duration: f64,
    disturbances: &[Disturbance],
    scheme: Scheme,
) -> Result<(Simulation<'a>, usize)> {
    check_speed(model, "--speed", speed)?;
    let steps = steps_for(duration, model.lattice.dt(speed))?;
    let sim = Simulation::new(
        &model.lattice,
        &model.structure,
        speed,
        model.density,
        scheme,
        &model.hinges,
        &model.sensors,
        disturbances,
        DivergenceLimits::default(),
    )?;
    Ok((sim, steps))
}

/// One run of `model` at `speed` [m/s] for `duration` [s] from
/// `disturbances`, every `every`-th step held in memory (at most
/// [`crate::timedomain::MAX_STORED_SAMPLES`] samples), with the settling
/// test of `params` on the first sensor's velocity: `fw simulate --json`
/// and Python's `simulate`.
///
/// Errors: [`Error::Input`] at `--every` (0), `--speed`, `--duration` (as
/// [`simulation`], or too many samples to hold); [`Error::Diverged`] with
/// the time of a blow-up.
#[allow(clippy::too_many_arguments)]
pub fn simulate_in_memory(
    case: &Case,
    model: &TimeModel,
    speed: f64,
    duration: f64,
    disturbances: &[Disturbance],
    scheme: Scheme,
    every: usize,
    params: &LcoParams,
) -> Result<SimulationReport> {
    if every == 0 {
        return Err(Error::input("--every", "must be at least 1"));
    }
    let (mut sim, steps) = simulation(model, speed, duration, disturbances, scheme)?;
    check_stored(steps, every)?;
    let mut tail = TailSink::for_run(steps, every, params);
    let mut history = History::default();
    sim.run(steps, every, &mut Tee(&mut tail, &mut history), &|_| {})?;
    let st = steady(&tail.velocity, sim.dt() * every as f64, params);
    let sensors: Vec<String> = model.sensors.iter().map(|s| s.name.clone()).collect();
    Ok(SimulationReport::from_history(
        &case.title,
        speed,
        sim.dt(),
        steps,
        every,
        &sensors,
        &model.hinges.names,
        &history,
        st,
    ))
}

/// Keeps the analysed tail of one run (the samples from step `start` on):
/// the first sensor's velocity and deflection, and the largest hinge
/// rotation. Memory: the tail of one channel pair.
#[derive(Debug, Clone, Default)]
pub struct TailSink {
    /// First step kept.
    pub start: usize,
    /// The first sensor's velocity ẇ [m/s] per kept sample.
    pub velocity: Vec<f64>,
    /// The first sensor's deflection w [m] per kept sample.
    pub displacement: Vec<f64>,
    /// Largest |θ| over every attachment and kept sample [rad].
    pub hinge_peak: f64,
}

impl TailSink {
    /// A sink keeping the tail of a run of `steps` steps recorded every
    /// `every` steps ([`tail_start`] of `params`).
    pub fn for_run(steps: usize, every: usize, params: &LcoParams) -> TailSink {
        let samples = steps / every.max(1) + 1;
        TailSink {
            start: tail_start(samples, params) * every.max(1),
            ..TailSink::default()
        }
    }
}

impl Sink for TailSink {
    fn record(&mut self, s: &Sample) -> Result<()> {
        if s.step < self.start {
            return Ok(());
        }
        self.velocity
            .push(s.velocity.first().copied().unwrap_or(0.0));
        self.displacement
            .push(s.displacement.first().copied().unwrap_or(0.0));
        let th = s.hinge_rotation.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        self.hinge_peak = self.hinge_peak.max(th);
        Ok(())
    }
}

/// The steady response at each of `speeds` [m/s] (in parallel over the
/// speeds), each a run of `duration` [s] from `disturbance_specs`
/// (default: [`disturbances`]), monitored at the first sensor: the
/// paper's Fig. 21 as numbers. A run that blows up is a point with
/// response `diverged` and the time it happened.
///
/// Errors: [`Error::Input`] for an empty speed list (`--speeds`), a speed
/// out of range (`--speeds`), a tail fraction outside (0, 1]
/// (`--tail-fraction`), a bad duration, sensor or disturbance.
#[allow(clippy::too_many_arguments)]
pub fn lco(
    case: &Case,
    model: &TimeModel,
    speeds: &[f64],
    duration: f64,
    disturbance_specs: &[DisturbanceSpec],
    disturbance_text: &[String],
    scheme: Scheme,
    params: &LcoParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<LcoReport> {
    if speeds.is_empty() {
        return Err(Error::input("--speeds", "no speeds"));
    }
    let f = params.tail_fraction;
    if !(f.is_finite() && f > 0.0 && f <= 1.0) {
        return Err(Error::input(
            "--tail-fraction",
            format!("must lie in (0, 1], got {f}"),
        ));
    }
    if model.sensors.is_empty() {
        return Err(Error::input("--sensor", "at least one sensor is needed"));
    }
    for &u in speeds {
        check_speed(model, "--speeds", u)?;
        steps_for(duration, model.lattice.dt(u))?;
    }
    let dist = disturbances(model, disturbance_specs)?;
    let points = speeds
        .par_iter()
        .map(|&u| {
            let p = lco_point(model, u, duration, &dist, scheme, params);
            progress(1);
            p
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(LcoReport {
        title: case.title.clone(),
        sensor: model.sensors[0].name.clone(),
        duration,
        tail_fraction: params.tail_fraction,
        disturbances: disturbance_text.to_vec(),
        lco_onset: LcoReport::onset(&points),
        points,
    })
}

/// One speed of [`lco`].
pub fn lco_point(
    model: &TimeModel,
    speed: f64,
    duration: f64,
    disturbances: &[Disturbance],
    scheme: Scheme,
    params: &LcoParams,
) -> Result<LcoPoint> {
    let (mut sim, steps) = simulation(model, speed, duration, disturbances, scheme)?;
    let dt = sim.dt();
    let mut sink = TailSink::for_run(steps, 1, params);
    let run = sim.run(steps, 1, &mut sink, &|_| {});
    let (diverged_at, diverged_reason) = match run {
        Ok(()) => (None, None),
        Err(crate::Error::Diverged { time, what }) => (Some(time), Some(what)),
        Err(e) => return Err(e),
    };
    let mut velocity = steady(&sink.velocity, dt, params);
    let d = steady(&sink.displacement, dt, params);
    if diverged_at.is_some() {
        velocity.response = Response::Diverged;
    }
    Ok(LcoPoint {
        speed,
        response: velocity.response,
        velocity,
        displacement_peak: d.peak,
        hinge_rotation_peak_deg: sink.hinge_peak.to_degrees(),
        diverged_at,
        diverged_reason,
        steps: sim.march().steps(),
    })
}
