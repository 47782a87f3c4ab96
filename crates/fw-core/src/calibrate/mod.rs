//! Model updating: fit free inputs of a case to measured natural
//! frequencies (a ground-vibration test), then use the calibrated case like
//! any other (`fw calibrate`, docs/calibration.md).
//!
//! Symbols: p ∈ ℝⁿ the free parameters (case key paths, in the unit of the
//! key, bounds l ≤ p ≤ u); f̂_ci the measured frequency i of configuration c
//! [Hz]; f_ck(p) the k-th system natural frequency of the case at p with the
//! configuration's overrides [Hz], through the structure and coupling
//! stages ([`crate::pipeline::component_modes`],
//! [`crate::pipeline::system_modes`]), exactly what `fw modes` prints.
//!
//! - **Residuals:** r_ci(p) = ln f_c,σ_c(i)(p) − ln f̂_ci (relative errors,
//!   every mode equally weighted whatever its frequency); the objective is
//!   ½ Σ r².
//! - **Pairing:** σ_c assigns every measured mode a distinct model mode
//!   among the lowest `m_c + spare_modes` by minimum Σ (ln f − ln f̂)²
//!   ([`assign::pair`], Hungarian method), with the file's hints fixed. The
//!   pairing is held fixed during a Levenberg–Marquardt run and recomputed
//!   at its end; the run is repeated from there until the pairing no
//!   longer changes (at most `pairing_rounds`). So a mode-order swap moves a
//!   partner, never a residual discontinuously within a run.
//! - **Bounds:** p_j = l_j + (u_j − l_j) (1 + sin q_j) / 2, the optimiser
//!   works on unbounded q (MINUIT's smooth transform: every iterate lies in
//!   the bounds; a parameter the data push beyond a bound ends on it and is
//!   flagged). Unlike a logistic transform it does not flatten
//!   asymptotically, so an iterate that reaches a bound can leave it again
//!   (a logistic start 20 % off stalled at a bound in the synthetic round
//!   trip; this one recovers the truth). On the bound itself ∂p/∂q = 0 and
//!   LM would creep onto it linearly, so between runs a parameter within
//!   10⁻³ of the width of a bound where the cost grows inward is held on
//!   the bound (an active set), and released when the cost falls inward
//!   (`hold_on_bounds`).
//! - **Optimiser:** `levenberg-marquardt` (MINPACK's trust-region LM on
//!   nalgebra). Jacobian by forward differences in q, its columns in
//!   parallel (rayon), and the configurations' syntheses of each
//!   evaluation in parallel. The component bases come from a cache owned
//!   by the run ([`crate::pipeline::ComponentModesCache`]), so a
//!   perturbation recomputes only the plates it changes, and a change of
//!   Young's modulus or density alone rescales the cached basis exactly
//!   instead of solving the plate again. Every start is first fitted with
//!   secant Jacobians (Broyden's update after each accepted step, finite
//!   differences again after n updates; one evaluation per iteration
//!   instead of n + 1) to a screening tolerance; the best end point is
//!   then polished with finite-difference Jacobians to `ftol`, `xtol`, and
//!   that polish decides convergence. argmin 0.11 was the
//!   alternative: it has Gauss–Newton (with a line search) but no damped /
//!   trust-region LM and no bounds, and a rank-deficient JᵀJ (the very
//!   case the warnings are for) stalls Gauss–Newton.
//! - **Multi-start:** the local fit starts at the case's values (or given
//!   starts), and from the best `extra_starts` of `global_samples` points of
//!   the Halton sequence (bases 2, 3, 5, …) mapped into the bounds; the
//!   lowest converged cost is reported (after the polish), every start
//!   listed. Deterministic up to the order in which parallel evaluations
//!   fill the cache (a rescaled basis equals a solved one to ≈ 1e-12).
//! - **Statistics** at the optimum p*: J = ∂r/∂p by central differences;
//!   the scaled Jacobian J_s = J·diag(s), s_j = |p_j| (the bound width where
//!   p_j = 0), i.e. ∂ ln f / ∂ ln p; its SVD J_s = U Σ Vᵀ gives the rank
//!   (σ_i > `rank_tolerance`·σ_1, default 10⁻³: a direction the data
//!   determine a thousand times less well than the best one counts as not
//!   determined), the covariance s² (JᵀJ)⁻¹ = s² diag(s) V Σ⁻² Vᵀ diag(s)
//!   with s² = Σ r² / (m − n), the standard errors and the correlation
//!   matrix. Both are withheld (null) when the rank is deficient or m ≤ n.
//! - **Failure:** when no start converges, [`Error::CalibrationNoConvergence`]
//!   carries the best point; never a silent result.

use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use rayon::prelude::*;

use crate::case::Case;
use crate::error::{Error, Result};
use crate::pipeline;
use crate::report::calibration::{
    BoundSide, CalibrationReport, CalibrationWarning, ConfigurationResiduals, FittedParameter,
    ModeResidual, StartReport,
};
use crate::structure::PlateModes;

pub mod assign;
mod measured;
mod output;

pub use measured::{MeasuredConfiguration, MeasuredData};
pub use output::calibrated_toml;

/// Model modes at or below this frequency are rigid-body modes and never
/// paired [Hz].
const RIGID_HZ: f64 = 1e-3;

/// One free parameter: a real-valued case key path and its bounds (in the
/// key's unit: metres, degrees, pascals, …).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// Case key path, as `--set` takes it (`B.span`, `materials.aluminium.density`).
    pub path: String,
    /// Lower bound l.
    pub lower: f64,
    /// Upper bound u > l.
    pub upper: f64,
    /// Start value, strictly inside the bounds; the case's value when `None`.
    pub start: Option<f64>,
}

impl FreeParameter {
    /// `KEY=LO:HI` or `KEY=LO:HI:START` (as `--free` takes it).
    pub fn parse(text: &str) -> Result<FreeParameter> {
        let Some((key, range)) = text.split_once('=') else {
            return Err(Error::input(
                "--free",
                format!("{text:?} is not of the form KEY=LO:HI"),
            ));
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(Error::input("--free", format!("{text:?} has an empty key")));
        }
        let parts: Vec<&str> = range.split(':').collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(Error::input(
                key,
                format!("expected LO:HI or LO:HI:START, got {range:?}"),
            ));
        }
        let mut v = Vec::with_capacity(3);
        for p in &parts {
            let x: f64 = p
                .trim()
                .parse()
                .map_err(|_| Error::input(key, format!("{p:?} is not a number")))?;
            if !x.is_finite() {
                return Err(Error::input(key, format!("{p:?} is not finite")));
            }
            v.push(x);
        }
        Ok(FreeParameter {
            path: key.to_string(),
            lower: v[0],
            upper: v[1],
            start: v.get(2).copied(),
        })
    }

    /// A comma-separated list of [`FreeParameter::parse`] items.
    pub fn parse_list(text: &str) -> Result<Vec<FreeParameter>> {
        text.split(',')
            .filter(|s| !s.trim().is_empty())
            .map(FreeParameter::parse)
            .collect()
    }

    /// p = l + (u − l) (1 + sin q) / 2 (MINUIT's bound transform).
    fn bounded(&self, q: f64) -> f64 {
        self.lower + 0.5 * (self.upper - self.lower) * (1.0 + q.sin())
    }

    /// q = asin(2t − 1), t = (p − l) / (u − l) ∈ (0, 1).
    fn unbounded(&self, p: f64) -> f64 {
        let t = (p - self.lower) / (self.upper - self.lower);
        (2.0 * t - 1.0).clamp(-1.0, 1.0).asin()
    }
}

/// Solver settings of a calibration (defaults in parentheses).
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationParams {
    /// Model modes beyond the measured count offered to the pairing (4).
    pub spare_modes: usize,
    /// Halton points evaluated to choose extra starts (8).
    pub global_samples: usize,
    /// Extra local fits from the best Halton points (2).
    pub extra_starts: usize,
    /// Levenberg–Marquardt budget: at most `patience`·(n + 1) residual
    /// evaluations per run (30).
    pub patience: usize,
    /// Re-pairing rounds per start (4).
    pub pairing_rounds: usize,
    /// Relative singular-value threshold of the rank (10⁻³).
    pub rank_tolerance: f64,
    /// Forward-difference step in the unbounded q [rad] (10⁻⁵).
    pub difference_step: f64,
    /// Relative cost reduction and relative step tolerances of LM (10⁻⁶,
    /// 10⁻⁶: far below the scatter of any vibration test; a parameter
    /// that ends on a bound converges only linearly through the bound
    /// transform, and tighter tolerances spend hundreds of evaluations
    /// creeping onto it).
    pub ftol: f64,
    /// See `ftol`.
    pub xtol: f64,
    /// Secant Jacobians (true): every start's fit takes Broyden updates
    /// between finite-difference Jacobians (one evaluation per iteration
    /// instead of n + 1), and the best end point is then polished by a fit
    /// with finite-difference Jacobians only, whose convergence decides.
    /// False: finite differences throughout.
    pub secant: bool,
    /// ftol and xtol of the secant fits (10⁻⁴): they only rank the starts'
    /// minima (whose costs differ by factors on the duke data) and hand
    /// the best to the polish, which converges to `ftol`, `xtol`.
    pub screen_tolerance: f64,
}

impl Default for CalibrationParams {
    fn default() -> Self {
        CalibrationParams {
            spare_modes: 4,
            global_samples: 8,
            extra_starts: 2,
            patience: 30,
            pairing_rounds: 4,
            rank_tolerance: 1e-3,
            difference_step: 1e-5,
            ftol: 1e-6,
            xtol: 1e-6,
            secant: true,
            screen_tolerance: 1e-4,
        }
    }
}

/// A calibration: the report and the calibrated case (the input case with
/// the fitted values set).
#[derive(Debug, Clone)]
pub struct Calibration {
    /// Fitted values, residual table, statistics, warnings.
    pub report: CalibrationReport,
    /// The case at the fitted values.
    pub case: Case,
}

/// The real value of `case` at key path `path` (a component by name, as
/// `--set`). Not a real-valued key (integer, text, absent): an input error
/// naming the path.
pub fn value_at(case: &Case, path: &str) -> Result<f64> {
    let table = toml::Table::try_from(case).map_err(|e| Error::Numerical {
        what: format!("case serialisation: {e}"),
    })?;
    let mut segs: Vec<String> = path.split('.').map(str::to_string).collect();
    if let Some(i) = case.component_index(&segs[0]) {
        segs[0] = format!("components[{i}]");
    }
    let missing = || {
        Error::input(
            path,
            "no such key in the case (a fitted key must be set in it)",
        )
    };
    let mut node = toml::Value::Table(table);
    for seg in &segs {
        let (key, index) = match seg.split_once('[') {
            None => (seg.as_str(), None),
            Some((k, rest)) => {
                let i = rest
                    .strip_suffix(']')
                    .and_then(|s| s.parse::<usize>().ok())
                    .ok_or_else(|| Error::input(path, format!("bad index in {seg:?}")))?;
                (k, Some(i))
            }
        };
        node = node.get(key).cloned().ok_or_else(missing)?;
        if let Some(i) = index {
            node = node.get(i).cloned().ok_or_else(missing)?;
        }
    }
    match node {
        toml::Value::Float(x) => Ok(x),
        toml::Value::Integer(_) => Err(Error::input(
            path,
            "an integer key cannot be fitted (only real-valued case keys)",
        )),
        other => Err(Error::input(
            path,
            format!("not a numeric case key (it holds a {})", other.type_str()),
        )),
    }
}

/// One configuration as the model evaluates it.
struct Config {
    name: String,
    overrides: Vec<(String, toml::Value)>,
    measured: Vec<f64>,
    hints: Vec<Option<usize>>,
    /// Measured shapes: per measured mode, (index into the model's points,
    /// value) pairs; `None` pairs by frequency.
    shapes: Option<Vec<Vec<(usize, f64)>>>,
}

/// The model at one configuration: the elastic natural frequencies [Hz],
/// ascending, and, for a configuration with measured shapes, the normal
/// deflection of each of those modes at every measurement point,
/// `shapes[mode][point]` [m/√kg].
struct ConfigModes {
    freqs: Vec<f64>,
    shapes: Option<Vec<Vec<f64>>>,
}

/// The frequencies of every configuration as a function of the free
/// parameters.
struct Model<'a> {
    base: Case,
    /// Component bases computed so far in this run (plates the free
    /// parameters do not change, such as the fuselage A, are computed once;
    /// a Jacobian column recomputes only the plates its parameter changes).
    cache: pipeline::ComponentModesCache,
    free: &'a [FreeParameter],
    configs: Vec<Config>,
    /// Measurement points: component index and [chord, span] fractions.
    points: Vec<(usize, [f64; 2])>,
    spare: usize,
    evaluations: AtomicUsize,
}

/// Bases kept by a calibration's cache: every plate of a few parameter
/// points (a Jacobian perturbs one or two plates at a time).
const CACHE_CAPACITY: usize = 48;

/// The elastic natural frequencies of a case from its component modes
/// (system modes for a chain) [Hz], ascending.
#[cfg(test)]
fn elastic_frequencies(case: &Case, modes: &[PlateModes]) -> Result<Vec<f64>> {
    Ok(elastic_modes(case, modes, None)?.freqs)
}

/// (ζ, η) [m] of the point at chord fraction `x` and span fraction `s` of
/// the plate of `modes` (η = s · span, ζ = ζ_LE(η) + x · c(η)).
fn point_on(modes: &PlateModes, [x, s]: [f64; 2]) -> [f64; 2] {
    let eta = s * modes.spec.span;
    [
        modes.mesh.leading_edge(eta) + x * modes.mesh.chord(eta),
        eta,
    ]
}

/// [`ConfigModes`] of a case from its component modes; the shapes at
/// `points` (component index, fractions) when given.
fn elastic_modes(
    case: &Case,
    modes: &[PlateModes],
    points: Option<&[(usize, [f64; 2])]>,
) -> Result<ConfigModes> {
    let (all, shapes) = if case.components.len() > 1 {
        let sys = pipeline::system_modes(case, modes)?;
        let shapes = match points {
            None => None,
            Some(pts) => {
                let mut w = vec![vec![0.0; pts.len()]; sys.n_modes()];
                for (k, m) in modes.iter().enumerate() {
                    let idx: Vec<usize> = (0..pts.len()).filter(|&i| pts[i].0 == k).collect();
                    if idx.is_empty() {
                        continue;
                    }
                    let at: Vec<[f64; 2]> = idx.iter().map(|&i| point_on(m, pts[i].1)).collect();
                    let field =
                        crate::coupling::sample_system_modes(m, &sys, k, &at, sys.n_modes())?;
                    for (r, row) in field.w.iter().enumerate() {
                        for (c, &i) in idx.iter().enumerate() {
                            w[r][i] = row[c];
                        }
                    }
                }
                Some(w)
            }
        };
        (sys.frequencies_hz(), shapes)
    } else {
        let shapes = match points {
            None => None,
            Some(pts) => Some(
                (0..modes[0].n_modes())
                    .map(|r| {
                        pts.iter()
                            .map(|&(_, f)| {
                                let [z, e] = point_on(&modes[0], f);
                                modes[0].evaluate(r, z, e).map(|v| v.w)
                            })
                            .collect::<Result<Vec<f64>>>()
                    })
                    .collect::<Result<Vec<_>>>()?,
            ),
        };
        (modes[0].frequencies_hz(), shapes)
    };
    let keep: Vec<usize> = (0..all.len()).filter(|&r| all[r] > RIGID_HZ).collect();
    Ok(ConfigModes {
        freqs: keep.iter().map(|&r| all[r]).collect(),
        shapes: shapes.map(|w| keep.iter().map(|&r| w[r].clone()).collect()),
    })
}

impl<'a> Model<'a> {
    fn new(
        base: Case,
        free: &'a [FreeParameter],
        data: &MeasuredData,
        spare: usize,
    ) -> Result<Self> {
        let mut points = Vec::with_capacity(data.points.len());
        for (k, pt) in data.points.iter().enumerate() {
            let Some(i) = base.component_index(&pt.component) else {
                return Err(Error::input(
                    format!("points[{k}].component"),
                    format!("no component {:?} in the case", pt.component),
                ));
            };
            points.push((i, pt.position));
        }
        let mut configs = Vec::with_capacity(data.configurations.len());
        for (k, c) in data.configurations.iter().enumerate() {
            let overrides = c.overrides();
            for (key, value) in &overrides {
                base.with_values(&[(key.clone(), value.clone())])
                    .map_err(|e| match e {
                        Error::Input { path, reason } => Error::input(
                            format!("configurations[{k}].set.{key}"),
                            format!("{path}: {reason}"),
                        ),
                        other => other,
                    })?;
            }
            let hints = c
                .model_modes
                .as_ref()
                .map(|h| h.iter().map(|&m| m.checked_sub(1)).collect())
                .unwrap_or_else(|| vec![None; c.frequencies_hz.len()]);
            let shapes = c.shapes.as_ref().map(|list| {
                list.iter()
                    .map(|shape| {
                        shape
                            .iter()
                            .filter_map(|(name, &v)| {
                                data.points
                                    .iter()
                                    .position(|p| &p.name == name)
                                    .map(|i| (i, v))
                            })
                            .collect()
                    })
                    .collect()
            });
            configs.push(Config {
                name: c.name.clone(),
                overrides,
                measured: c.frequencies_hz.clone(),
                hints,
                shapes,
            });
        }
        Ok(Model {
            base,
            cache: pipeline::ComponentModesCache::new(CACHE_CAPACITY),
            free,
            configs,
            points,
            spare,
            evaluations: AtomicUsize::new(0),
        })
    }

    fn case_at(&self, p: &[f64]) -> Result<Case> {
        let values: Vec<(String, toml::Value)> = self
            .free
            .iter()
            .zip(p)
            .map(|(f, &v)| (f.path.clone(), toml::Value::Float(v)))
            .collect();
        self.base.with_values(&values)
    }

    /// The model of every configuration c at p: f_ck(p) [Hz] and, where
    /// measured shapes are given, the model shapes at the points. The
    /// component bases come from the run's cache (configurations one after
    /// the other, so one computes a plate and the others find it); the
    /// syntheses run in parallel.
    fn frequencies(&self, p: &[f64]) -> Result<Vec<ConfigModes>> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let case = self.case_at(p)?;
        let mut per_config = Vec::with_capacity(self.configs.len());
        for c in &self.configs {
            let cc = case.with_values(&c.overrides)?;
            let modes = self.cache.component_modes(&cc)?;
            per_config.push((c, cc, modes));
        }
        per_config
            .par_iter()
            .map(|(c, cc, m)| {
                let pts = c.shapes.as_ref().map(|_| self.points.as_slice());
                elastic_modes(cc, m, pts)
            })
            .collect()
    }

    /// σ_c for every configuration (0-based model indices): by MAC where
    /// the configuration has measured shapes (cost 1 − MAC over the points
    /// each measured mode names), else by log frequency.
    fn pairing(&self, model: &[ConfigModes]) -> Result<Vec<Vec<usize>>> {
        self.configs
            .iter()
            .zip(model)
            .enumerate()
            .map(|(k, (c, cm))| {
                let f = &cm.freqs;
                let n = c.measured.len();
                if f.len() < n {
                    return Err(Error::input(
                        format!("configurations[{k}].frequencies_hz"),
                        format!(
                            "{n} measured modes but the model has {} elastic modes (raise modes.component_modes)",
                            f.len()
                        ),
                    ));
                }
                let mut m = (n + self.spare).min(f.len());
                for (i, h) in c.hints.iter().enumerate() {
                    if let Some(j) = *h {
                        if j >= f.len() {
                            return Err(Error::input(
                                format!("configurations[{k}].model_modes[{i}]"),
                                format!("model mode {} does not exist ({} elastic modes)", j + 1, f.len()),
                            ));
                        }
                        m = m.max(j + 1);
                    }
                }
                Ok(match (&c.shapes, &cm.shapes) {
                    (Some(measured), Some(model)) => assign::pair_by(n, m, &c.hints, |i, j| {
                        1.0 - mode_mac(&measured[i], &model[j])
                    }),
                    _ => assign::pair(&c.measured, &f[..m], &c.hints),
                })
            })
            .collect()
    }

    /// r_ci = ln(f_c,σ(i) / f̂_ci), configurations in order.
    fn residuals(&self, model: &[ConfigModes], pairing: &[Vec<usize>]) -> Vec<f64> {
        self.configs
            .iter()
            .zip(model.iter().zip(pairing))
            .flat_map(|(c, (cm, s))| {
                c.measured
                    .iter()
                    .zip(s)
                    .map(|(m, &j)| (cm.freqs[j] / m).ln())
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    fn p_of(&self, q: &[f64]) -> Vec<f64> {
        self.free
            .iter()
            .zip(q)
            .map(|(f, &x)| f.bounded(x))
            .collect()
    }

    /// The residual table of the model `model` with pairing `pairing`.
    fn table(&self, model: &[ConfigModes], pairing: &[Vec<usize>]) -> Vec<ConfigurationResiduals> {
        self.configs
            .iter()
            .zip(model.iter().zip(pairing))
            .map(|(c, (cm, s))| ConfigurationResiduals {
                name: c.name.clone(),
                set: c
                    .overrides
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect(),
                modes: c
                    .measured
                    .iter()
                    .zip(s)
                    .zip(&c.hints)
                    .enumerate()
                    .map(|(i, ((&m, &j), h))| ModeResidual {
                        measured_hz: m,
                        model_hz: cm.freqs[j],
                        model_mode: j + 1,
                        hinted: h.is_some(),
                        log_residual: (cm.freqs[j] / m).ln(),
                        relative_error: cm.freqs[j] / m - 1.0,
                        mac: match (&c.shapes, &cm.shapes) {
                            (Some(ms), Some(w)) => Some(mode_mac(&ms[i], &w[j])),
                            _ => None,
                        },
                    })
                    .collect(),
            })
            .collect()
    }
}

/// MAC of a measured shape (point index, value pairs) with a model shape
/// sampled at every point.
fn mode_mac(measured: &[(usize, f64)], model: &[f64]) -> f64 {
    let a: Vec<f64> = measured.iter().map(|&(_, v)| v).collect();
    let b: Vec<f64> = measured.iter().map(|&(i, _)| model[i]).collect();
    assign::mac(&a, &b)
}

/// The least-squares problem of one Levenberg–Marquardt run: residuals at
/// fixed pairing as a function of q.
struct Problem<'m, 'a> {
    model: &'m Model<'a>,
    pairing: Vec<Vec<usize>>,
    /// Every parameter's q; the entries not in `active` stay as they are
    /// (parameters held on a bound).
    full: Vec<f64>,
    /// The indices of the fitted parameters (the entries of `q`).
    active: Vec<usize>,
    q: DVector<f64>,
    r: Option<DVector<f64>>,
    step: f64,
    /// Secant (Broyden) updates between finite-difference Jacobians.
    secant: bool,
    /// The last Jacobian, where it was taken (q, r) and the secant updates
    /// since the last finite-difference one.
    last: RefCell<Option<LastJacobian>>,
    error: RefCell<Option<Error>>,
}

/// A Jacobian J at (q, r) and the secant updates it has had since its
/// finite-difference evaluation.
struct LastJacobian {
    q: DVector<f64>,
    r: DVector<f64>,
    j: DMatrix<f64>,
    updates: usize,
}

/// The residuals at q with a fixed pairing.
fn residuals_at(model: &Model, pairing: &[Vec<usize>], q: &[f64]) -> Result<DVector<f64>> {
    let f = model.frequencies(&model.p_of(q))?;
    Ok(DVector::from_vec(model.residuals(&f, pairing)))
}

impl Problem<'_, '_> {
    /// The whole q with the active entries from `qa`.
    fn expand(&self, qa: &[f64]) -> Vec<f64> {
        expand(&self.full, &self.active, qa)
    }
}

/// `full` with the entries `active` replaced by `qa`.
fn expand(full: &[f64], active: &[usize], qa: &[f64]) -> Vec<f64> {
    let mut q = full.to_vec();
    for (&j, &x) in active.iter().zip(qa) {
        q[j] = x;
    }
    q
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, q: &DVector<f64>) {
        self.q.copy_from(q);
        match residuals_at(self.model, &self.pairing, &self.expand(q.as_slice())) {
            Ok(r) => self.r = Some(r),
            Err(e) => {
                self.r = None;
                *self.error.borrow_mut() = Some(e);
            }
        }
    }

    fn params(&self) -> DVector<f64> {
        self.q.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.r.clone()
    }

    /// Forward differences in q, or, in a secant run, Broyden's rank-one
    /// update of the last Jacobian J₀ at (q₀, r₀):
    /// J = J₀ + (Δr − J₀ Δq) Δqᵀ / (Δqᵀ Δq), Δq = q − q₀, Δr = r − r₀
    /// (Broyden 1965, "good" update), for at most n updates in a row, then
    /// differences again.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.r.as_ref()?;
        let n = self.q.len();
        if self.secant {
            let mut last = self.last.borrow_mut();
            if let Some(l) = last.as_mut().filter(|l| l.updates < n) {
                let dq = &self.q - &l.q;
                let dd = dq.dot(&dq);
                if dd > 0.0 {
                    let dr = r0 - &l.r;
                    let u = (dr - &l.j * &dq) / dd;
                    l.j += u * dq.transpose();
                    l.q.copy_from(&self.q);
                    l.r.copy_from(r0);
                    l.updates += 1;
                    return Some(l.j.clone());
                }
            }
        }
        let h = self.step;
        let (model, pairing, q0) = (self.model, &self.pairing, &self.q);
        let (full, active) = (&self.full, &self.active);
        let cols: Result<Vec<DVector<f64>>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut q = q0.clone();
                q[j] += h;
                Ok((residuals_at(model, pairing, &expand(full, active, q.as_slice()))? - r0) / h)
            })
            .collect();
        match cols {
            Ok(c) => {
                let j = DMatrix::from_columns(&c);
                if self.secant {
                    *self.last.borrow_mut() = Some(LastJacobian {
                        q: self.q.clone(),
                        r: r0.clone(),
                        j: j.clone(),
                        updates: 0,
                    });
                }
                Some(j)
            }
            Err(e) => {
                *self.error.borrow_mut() = Some(e);
                None
            }
        }
    }
}

/// The outcome of one local fit.
struct LocalFit {
    q: Vec<f64>,
    cost: f64,
    converged: bool,
    termination: String,
    evaluations: usize,
}

fn cost_of(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// Levenberg–Marquardt from `q0`, re-pairing between runs; Jacobians by
/// secant updates between finite differences when `secant`, else by
/// finite differences only.
fn local_fit(
    model: &Model,
    q0: &[f64],
    params: &CalibrationParams,
    secant: bool,
) -> Result<LocalFit> {
    let before = model.evaluations.load(Ordering::Relaxed);
    let mut q = q0.to_vec();
    let n = q.len();
    let mut held = vec![false; n];
    let mut pairing = model.pairing(&model.frequencies(&model.p_of(&q))?)?;
    // A secant fit only screens a start: its end is polished (or dropped).
    let (ftol, xtol) = if secant {
        (params.screen_tolerance, params.screen_tolerance)
    } else {
        (params.ftol, params.xtol)
    };
    let lm = LevenbergMarquardt::new()
        .with_ftol(ftol)
        .with_xtol(xtol)
        .with_gtol(0.0)
        .with_patience(params.patience.max(1));
    let mut termination = String::from("not run");
    let mut converged = false;
    let mut cost = f64::INFINITY;
    let rounds = params.pairing_rounds.max(1) + n;
    for round in 0..rounds {
        let active: Vec<usize> = (0..n).filter(|&j| !held[j]).collect();
        let successful = if active.is_empty() {
            termination = "every parameter on a bound".into();
            true
        } else {
            let qa: Vec<f64> = active.iter().map(|&j| q[j]).collect();
            let mut problem = Problem {
                model,
                pairing: pairing.clone(),
                full: q.clone(),
                active,
                q: DVector::from_vec(qa.clone()),
                r: None,
                step: params.difference_step,
                secant,
                last: RefCell::new(None),
                error: RefCell::new(None),
            };
            problem.set_params(&DVector::from_vec(qa));
            let (p, report) = lm.minimize(problem);
            if let Some(e) = p.error.borrow_mut().take() {
                if e.is_input() {
                    return Err(e);
                }
                termination = format!("model evaluation failed: {e}");
                converged = false;
                break;
            }
            q = p.expand(p.q.as_slice());
            termination = format!("{:?}", report.termination);
            report.termination.was_successful()
        };
        let f = model.frequencies(&model.p_of(&q))?;
        let next = model.pairing(&f)?;
        let r = model.residuals(&f, &next);
        cost = cost_of(&r);
        let bounds_moved = hold_on_bounds(model, &mut q, &mut held, &next, &r)?;
        if next == pairing && !bounds_moved {
            converged = successful;
            break;
        }
        pairing = next;
        if round + 1 == rounds {
            termination =
                format!("{termination}; the mode pairing or the bound set did not settle");
        }
    }
    Ok(LocalFit {
        q,
        cost,
        converged,
        termination,
        evaluations: model.evaluations.load(Ordering::Relaxed) - before,
    })
}

/// Bounds at the end of a Levenberg–Marquardt run (an active set): a free
/// parameter within 10⁻³ of the bound width of a bound, where the cost
/// grows inward (one-sided difference of ½ Σ r² over 10⁻⁴ of the width,
/// at the pairing `pairing`), is held exactly on that bound (q = ±π/2) for
/// the next run; a held parameter whose cost falls inward is released
/// 10⁻³ of the width inside. The transform alone would make such a
/// parameter converge only linearly (∂p/∂q = 0 on the bound) and the other
/// parameters with it. `r` are the residuals at `q`. True when the held
/// set changed.
fn hold_on_bounds(
    model: &Model,
    q: &mut [f64],
    held: &mut [bool],
    pairing: &[Vec<usize>],
    r: &[f64],
) -> Result<bool> {
    let p = model.p_of(q);
    let c0 = cost_of(r);
    let mut moved = false;
    for (j, fp) in model.free.iter().enumerate() {
        let w = fp.upper - fp.lower;
        let t = (p[j] - fp.lower) / w;
        let side = if t < 1e-3 {
            1.0
        } else if t > 1.0 - 1e-3 {
            -1.0
        } else {
            continue;
        };
        let bound = if side > 0.0 { fp.lower } else { fp.upper };
        let mut pi = p.clone();
        pi[j] = bound + side * 1e-4 * w;
        let inward = cost_of(&model.residuals(&model.frequencies(&pi)?, pairing));
        let on = if held[j] {
            c0
        } else {
            let mut pb = p.clone();
            pb[j] = bound;
            cost_of(&model.residuals(&model.frequencies(&pb)?, pairing))
        };
        let grows_inward = inward >= on;
        if grows_inward && !held[j] {
            held[j] = true;
            q[j] = fp.unbounded(bound);
            moved = true;
        } else if !grows_inward && held[j] {
            held[j] = false;
            q[j] = fp.unbounded(bound + side * 1e-3 * w);
            moved = true;
        }
    }
    Ok(moved)
}

/// The radical inverse of `index` in base `base`: the Halton coordinate.
fn halton(mut index: usize, base: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while index > 0 {
        f /= base as f64;
        r += f * (index % base) as f64;
        index /= base;
    }
    r
}

/// The first primes (Halton bases), enough for any sensible free set.
const PRIMES: [usize; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

/// Check the free parameters against the case; the start of each.
fn checked_starts(case: &Case, free: &[FreeParameter]) -> Result<Vec<f64>> {
    if free.is_empty() {
        return Err(Error::input("--free", "no free parameters"));
    }
    if free.len() > PRIMES.len() {
        return Err(Error::input(
            "--free",
            format!("{} free parameters; at most {}", free.len(), PRIMES.len()),
        ));
    }
    let mut starts = Vec::with_capacity(free.len());
    for (j, f) in free.iter().enumerate() {
        if free[..j].iter().any(|o| o.path == f.path) {
            return Err(Error::input(&f.path, "given twice in --free"));
        }
        let value = value_at(case, &f.path)?;
        if !(f.lower.is_finite() && f.upper.is_finite()) || f.lower >= f.upper {
            return Err(Error::input(
                &f.path,
                format!("bounds LO = {} must be below HI = {}", f.lower, f.upper),
            ));
        }
        for (which, b) in [("lower", f.lower), ("upper", f.upper)] {
            case.with_values(&[(f.path.clone(), toml::Value::Float(b))])
                .map_err(|e| {
                    Error::input(
                        &f.path,
                        format!("the {which} bound {b} is not a valid case value: {e}"),
                    )
                })?;
        }
        let s = f.start.unwrap_or(value);
        if !(s > f.lower && s < f.upper) {
            return Err(Error::input(
                &f.path,
                format!(
                    "start {s} lies outside the open bounds ({}, {}); give bounds around it or a start KEY=LO:HI:START",
                    f.lower, f.upper
                ),
            ));
        }
        starts.push(s);
    }
    Ok(starts)
}

/// Fit the free parameters of `case` to the measured frequencies of
/// `data` (every configuration in it): see the module doc for the method.
///
/// Errors: [`Error::Input`] naming the key for bad free parameters (not a
/// real-valued case key, LO ≥ HI, a start outside the bounds) or bad
/// configuration overrides; [`Error::CalibrationNoConvergence`] with the
/// best point when no start converges; numerical errors of the stages.
pub fn calibrate(
    case: &Case,
    data: &MeasuredData,
    free: &[FreeParameter],
    params: &CalibrationParams,
) -> Result<Calibration> {
    data.validate()?;
    let starts = checked_starts(case, free)?;
    let initial: Vec<f64> = free
        .iter()
        .map(|f| value_at(case, &f.path))
        .collect::<Result<_>>()?;
    let start_values: Vec<(String, toml::Value)> = free
        .iter()
        .zip(&starts)
        .map(|(f, &v)| (f.path.clone(), toml::Value::Float(v)))
        .collect();
    let base = case.with_values(&start_values)?;
    let model = Model::new(base, free, data, params.spare_modes)?;

    // Global step: Halton points, each with its own pairing, ranked by cost.
    let q_start: Vec<f64> = free
        .iter()
        .zip(&starts)
        .map(|(f, &s)| f.unbounded(s))
        .collect();
    let samples: Vec<(f64, Vec<f64>)> = (1..=params.global_samples)
        .into_par_iter()
        .filter_map(|s| {
            let p: Vec<f64> = free
                .iter()
                .enumerate()
                .map(|(j, f)| f.lower + (f.upper - f.lower) * halton(s, PRIMES[j]))
                .collect();
            let fr = model.frequencies(&p).ok()?;
            let pairing = model.pairing(&fr).ok()?;
            let q: Vec<f64> = free.iter().zip(&p).map(|(f, &x)| f.unbounded(x)).collect();
            Some((cost_of(&model.residuals(&fr, &pairing)), q))
        })
        .collect();
    let mut ranked = samples;
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut q_starts = vec![q_start];
    q_starts.extend(ranked.into_iter().take(params.extra_starts).map(|s| s.1));

    let mut fits = Vec::with_capacity(q_starts.len());
    for q0 in &q_starts {
        fits.push((q0.clone(), local_fit(&model, q0, params, params.secant)?));
    }
    // Polish: the lowest-cost end point (converged ends first) again with
    // finite-difference Jacobians; its convergence is the start's.
    if params.secant {
        let k = (0..fits.len())
            .min_by(|&a, &b| {
                let (fa, fb) = (&fits[a].1, &fits[b].1);
                fb.converged
                    .cmp(&fa.converged)
                    .then(fa.cost.total_cmp(&fb.cost))
            })
            .expect("at least one start");
        let f = &fits[k].1;
        let polished = local_fit(&model, &f.q, params, false)?;
        fits[k].1 = LocalFit {
            termination: format!(
                "{}; polished with finite differences: {}",
                f.termination, polished.termination
            ),
            evaluations: f.evaluations + polished.evaluations,
            ..polished
        };
    }
    let start_reports: Vec<StartReport> = fits
        .iter()
        .map(|(q0, f)| StartReport {
            start: model.p_of(q0),
            end: model.p_of(&f.q),
            cost: f.cost,
            converged: f.converged,
            termination: f.termination.clone(),
            evaluations: f.evaluations,
        })
        .collect();
    let best = fits
        .iter()
        .filter(|(_, f)| f.converged)
        .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost));
    let Some((_, best)) = best else {
        let (_, b) = fits
            .iter()
            .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
            .expect("at least one start");
        return Err(Error::CalibrationNoConvergence {
            reason: b.termination.clone(),
            best: free
                .iter()
                .zip(model.p_of(&b.q))
                .map(|(f, v)| (f.path.clone(), v))
                .collect(),
            cost: b.cost,
        });
    };
    let p = model.p_of(&best.q);
    let other_minima = fits
        .iter()
        .filter(|(_, f)| f.converged && f.cost > best.cost * (1.0 + 1e-6) + 1e-14)
        .count();
    let report = finish(
        &model,
        free,
        &initial,
        &p,
        best.cost,
        start_reports,
        other_minima,
        params,
    )?;
    let calibrated = model.case_at(&p)?;
    Ok(Calibration {
        report: CalibrationReport {
            title: data.title.clone(),
            source: data.source.clone(),
            ..report
        },
        case: calibrated,
    })
}

/// Statistics and the report at the optimum `p`.
#[allow(clippy::too_many_arguments)]
fn finish(
    model: &Model,
    free: &[FreeParameter],
    initial: &[f64],
    p: &[f64],
    cost: f64,
    starts: Vec<StartReport>,
    other_minima: usize,
    params: &CalibrationParams,
) -> Result<CalibrationReport> {
    let f = model.frequencies(p)?;
    let pairing = model.pairing(&f)?;
    let r = model.residuals(&f, &pairing);
    let (m, n) = (r.len(), p.len());
    // Central differences in p (one-sided inward at a bound), scaled columns.
    let scale: Vec<f64> = free
        .iter()
        .zip(p)
        .map(|(fp, &x)| {
            if x != 0.0 {
                x.abs()
            } else {
                fp.upper - fp.lower
            }
        })
        .collect();
    let cols: Vec<DVector<f64>> = (0..n)
        .into_par_iter()
        .map(|j| {
            let h = 1e-4 * scale[j];
            let at = |x: f64| -> Result<DVector<f64>> {
                let mut q = p.to_vec();
                q[j] = x;
                let fr = model.frequencies(&q)?;
                Ok(DVector::from_vec(model.residuals(&fr, &pairing)))
            };
            let (lo, hi) = ((p[j] - h).max(free[j].lower), (p[j] + h).min(free[j].upper));
            Ok((at(hi)? - at(lo)?) / (hi - lo) * scale[j])
        })
        .collect::<Result<_>>()?;
    let js = DMatrix::from_columns(&cols);
    let svd = js.clone().svd(false, true);
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let sv: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
    let smax = sv.first().copied().unwrap_or(0.0);
    let rank = sv
        .iter()
        .filter(|&&s| s > params.rank_tolerance * smax && s > 0.0)
        .count();
    let v_t = svd.v_t.as_ref().expect("V requested");
    let mut warnings = Vec::new();
    for (j, fp) in free.iter().enumerate() {
        let tol = 1e-3 * (fp.upper - fp.lower);
        let side = if p[j] - fp.lower < tol {
            Some(BoundSide::Lower)
        } else if fp.upper - p[j] < tol {
            Some(BoundSide::Upper)
        } else {
            None
        };
        if let Some(bound) = side {
            warnings.push(CalibrationWarning::AtBound {
                parameter: fp.path.clone(),
                bound,
                value: p[j],
            });
        }
    }
    let full_rank = rank == n && n <= m;
    if !full_rank {
        let last = order.get(n.saturating_sub(1)).copied();
        let direction = match last {
            Some(i) if n <= m => v_t.row(i).iter().copied().collect(),
            _ => vec![0.0; n],
        };
        warnings.push(CalibrationWarning::RankDeficient {
            rank,
            parameters: n,
            direction,
        });
    }
    if m <= n {
        warnings.push(CalibrationWarning::NoDegreesOfFreedom {
            measured: m,
            parameters: n,
        });
    }
    if other_minima > 0 {
        warnings.push(CalibrationWarning::OtherMinima {
            starts: other_minima,
        });
    }
    // (J_sᵀ J_s)⁻¹ = V Σ⁻² Vᵀ, full rank only.
    let (standard_errors, correlation) = if full_rank {
        let mut cs = DMatrix::<f64>::zeros(n, n);
        for (k, &s) in svd.singular_values.iter().enumerate() {
            let v = v_t.row(k).transpose();
            cs += (&v * v.transpose()) / (s * s);
        }
        let corr: Vec<Vec<f64>> = (0..n)
            .map(|a| {
                (0..n)
                    .map(|b| cs[(a, b)] / (cs[(a, a)] * cs[(b, b)]).sqrt())
                    .collect()
            })
            .collect();
        let errors: Vec<Option<f64>> = if m > n {
            let s2 = r.iter().map(|x| x * x).sum::<f64>() / (m - n) as f64;
            (0..n)
                .map(|j| Some((s2 * cs[(j, j)]).sqrt() * scale[j]))
                .collect()
        } else {
            vec![None; n]
        };
        (errors, Some(corr))
    } else {
        (vec![None; n], None)
    };
    let parameters = free
        .iter()
        .enumerate()
        .map(|(j, fp)| FittedParameter {
            path: fp.path.clone(),
            value: p[j],
            initial: initial[j],
            lower: fp.lower,
            upper: fp.upper,
            standard_error: standard_errors[j],
        })
        .collect();
    let case = model.case_at(p)?;
    Ok(CalibrationReport {
        title: String::new(),
        source: String::new(),
        configurations: model.configs.iter().map(|c| c.name.clone()).collect(),
        parameters,
        residuals: model.table(&f, &pairing),
        cost,
        rms_log_residual: (2.0 * cost_of(&r) / m as f64).sqrt(),
        degrees_of_freedom: m.saturating_sub(n),
        singular_values: sv,
        rank,
        rank_tolerance: params.rank_tolerance,
        correlation,
        starts,
        evaluations: model.evaluations.load(Ordering::Relaxed),
        warnings,
        structure: pipeline::structure_report(&case),
    })
}

/// Measured against model for `case` as it is (no fitting): the residual
/// table of every configuration of `data`, paired as in a calibration.
/// What a calibrated case predicts for held-out configurations.
pub fn compare(
    case: &Case,
    data: &MeasuredData,
    params: &CalibrationParams,
) -> Result<Vec<ConfigurationResiduals>> {
    data.validate()?;
    let model = Model::new(case.clone(), &[], data, params.spare_modes)?;
    let f = model.frequencies(&[])?;
    let pairing = model.pairing(&f)?;
    Ok(model.table(&f, &pairing))
}

#[cfg(test)]
mod tests;
