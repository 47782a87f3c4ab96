//! Whole-pipeline runs behind the interfaces (`fw modes`, `fw study`,
//! `foldwing_rs.modes`): each takes a validated [`Case`] and calls the
//! stages in order. The CLI and the Python module only parse, convert and
//! call these.
//!
//! - [`component_modes`]: structure stage, every plate on its own;
//! - [`system_modes`]: coupling stage (Eqs. 3–9) from those component modes;
//! - [`modes_report`]: the `fw modes` document;
//! - [`study_modes`]: system frequencies against one parameter, reusing the
//!   component modes of every plate the parameter does not change;
//! - [`flutter`]: lattice in component-mode coordinates, the Eq. (20) model
//!   of a configuration, the sweep ([`sweep`]), the flutter study
//!   ([`study_flutter`]) and the exported pencil ([`state_space`]);
//! - [`pk`]: the p-k sweep on the same flutter model ([`sweep_pk`]);
//! - [`timedomain`]: the time model of a configuration, simulations and
//!   the LCO diagram (`fw simulate`, `fw lco`).

use std::path::Path;

use rayon::prelude::*;

pub mod flutter;
pub mod pk;
pub mod timedomain;
pub use flutter::{
    AeroBasis, FlutterModel, aero_basis, aero_report, flutter_model, state_space, study_flutter,
    sweep, sweep_model,
};
pub use pk::{sweep_pk, sweep_pk_model};

use crate::case::Case;
use crate::coupling::{
    CouplingParams, ModeShape3d, SystemModes, basis_options, mode_shape_3d, synthesize,
};
use crate::error::{Error, Result};
use crate::geometry::Geometry;
use crate::report::{
    ComponentModesReport, ConvergenceReport, ConvergenceRun, ExternalModesReport,
    HingeStructureReport, ModesReport, ModesStudyReport, StructureReport, SystemModesReport,
};
use crate::structure::external::import_notes;
use crate::structure::{
    BasisOptions, LanczosParams, ModeFile, PlateMesh, PlateModes, PlateSpec, component_basis,
    external_modes, plate_modes,
};

/// Prefix the key path of an input error with the component's path; the
/// plate stage's elastic mode count is the case key
/// `modes.component_modes`, named as such.
fn in_component(i: usize, e: Error) -> Error {
    match e {
        Error::Input { path, reason } if path == "n_elastic" => Error::input(
            "modes.component_modes",
            format!("components[{i}]: {reason} (refine components[{i}].mesh or ask fewer)"),
        ),
        Error::Input { path, reason } => Error::input(format!("components[{i}].{path}"), reason),
        other => other,
    }
}

/// The component bases of every component (the structure stage), in
/// parallel over components: `modes.component_modes` elastic modes each,
/// plus the three rigid-body modes of a free plate; with
/// `modes.synthesis = "residual_flexibility"` the residual-flexibility
/// attachment modes of its hinges, and with a `"3d"` hinge on a free plate
/// its in-plane rigid modes ([`crate::coupling::basis_options`]).
pub fn component_modes(case: &Case) -> Result<Vec<PlateModes>> {
    let n = case.modes.component_modes;
    let params = LanczosParams::default();
    let options = all_basis_options(case)?;
    (0..case.components.len())
        .into_par_iter()
        .map(|i| component_modes_of(case, i, n, &options[i], &params))
        .collect()
}

/// The notes of every external mode file of `case` (`components[i].modes_file`:
/// normalisation, rigid-body modes, truncation), as `(key path, note)`,
/// reading the files but building no spline: what an interface tells the
/// user before a run.
///
/// Errors: [`Error::Input`] at `components[i].modes_file` for a missing or
/// malformed file (as [`component_modes`] would).
pub fn external_mode_notes(case: &Case) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for (i, c) in case.components.iter().enumerate() {
        let Some(file) = &c.modes_file else {
            continue;
        };
        let data = ModeFile::read(Path::new(file)).map_err(|e| in_component(i, e))?;
        let notes = import_notes(
            &case.plate_spec(i),
            &data,
            &c.modes_frame.clone().unwrap_or_default(),
            case.modes.component_modes,
            file,
        )
        .map_err(|e| in_component(i, e))?;
        out.extend(
            notes
                .into_iter()
                .map(|n| (format!("components[{i}].modes_file"), n)),
        );
    }
    Ok(out)
}

/// The basis options of every component of `case` (the attachment loads
/// depend on the hinges and on both meshes along each hinge).
pub fn all_basis_options(case: &Case) -> Result<Vec<BasisOptions>> {
    let geometry = Geometry::from_case(case);
    let meshes = (0..case.components.len())
        .map(|i| PlateMesh::new(&case.plate_spec(i)).map_err(|e| in_component(i, e)))
        .collect::<Result<Vec<_>>>()?;
    let refs: Vec<&PlateMesh> = meshes.iter().collect();
    let params = CouplingParams::default();
    Ok((0..case.components.len())
        .map(|k| basis_options(&geometry, &refs, k, case.modes.synthesis, &params))
        .collect())
}

fn component_modes_of(
    case: &Case,
    i: usize,
    n: usize,
    options: &BasisOptions,
    params: &LanczosParams,
) -> Result<PlateModes> {
    let c = &case.components[i];
    if let Some(file) = &c.modes_file {
        // The case validation admits only the free-interface vertical
        // formulation here, whose basis options are the defaults.
        let data = ModeFile::read(Path::new(file)).map_err(|e| in_component(i, e))?;
        return external_modes(
            &case.plate_spec(i),
            &data,
            &c.modes_frame.clone().unwrap_or_default(),
            c.modes_interpolation.unwrap_or_default(),
            n,
            file,
        )
        .map_err(|e| in_component(i, e));
    }
    if options == &BasisOptions::default() {
        plate_modes(&case.plate_spec(i), n, params).map_err(|e| in_component(i, e))
    } else {
        component_basis(&case.plate_spec(i), n, options, params).map_err(|e| in_component(i, e))
    }
}

/// Natural modes of the coupled chain (coupling stage, Eqs. 3–9) from the
/// component modes of the same case, with the default [`CouplingParams`]
/// (the paper's Eq. 7). Never recomputes a plate.
///
/// Errors: as [`synthesize`].
pub fn system_modes(case: &Case, component_modes: &[PlateModes]) -> Result<SystemModes> {
    system_modes_with(case, component_modes, &CouplingParams::default())
}

/// [`system_modes`] with explicit coupling parameters (e.g. the
/// [`crate::coupling::HingeConstraint::Projected`] variant).
pub fn system_modes_with(
    case: &Case,
    component_modes: &[PlateModes],
    params: &CouplingParams,
) -> Result<SystemModes> {
    synthesize(&Geometry::from_case(case), component_modes, params)
}

/// The `fw modes` report from computed component modes; for a case of more
/// than one component the system modes are synthesised here (default
/// [`CouplingParams`]) and fill `system`.
///
/// A failure of the synthesis (numerical, of the SVD or eigen-solver) is
/// an error, never a report silently without its system section.
pub fn modes_report(case: &Case, modes: &[PlateModes]) -> Result<ModesReport> {
    let sys = system_modes(case, modes)?;
    Ok(modes_report_from(case, modes, Some(&sys)))
}

/// The `fw modes` report from computed component modes and system modes
/// (a single plate is a chain of one component: its system modes are its
/// own modes, truncated and reported like any other).
pub fn modes_report_from(
    case: &Case,
    modes: &[PlateModes],
    system: Option<&SystemModes>,
) -> ModesReport {
    let components = case
        .components
        .iter()
        .zip(modes)
        .enumerate()
        .map(|(i, (c, m))| ComponentModesReport {
            name: c.name.clone(),
            support: case.support(i),
            frequencies_hz: m.frequencies_hz(),
            rigid: m.rigid.clone(),
            kind: m.kind.clone(),
            dofs: m.dofs.n_equations,
            external: m.external().map(ExternalModesReport::from),
        })
        .collect();
    ModesReport {
        title: case.title.clone(),
        components,
        system: system.map(|s| system_report(case, s)),
        structure: structure_report(case),
        convergence: None,
    }
}

/// The structural formulation of a case (the `"structure"` JSON object).
pub fn structure_report(case: &Case) -> StructureReport {
    let hinges: Vec<HingeStructureReport> = case
        .components
        .iter()
        .filter_map(|c| {
            c.hinge.as_ref().map(|h| HingeStructureReport {
                component: c.name.clone(),
                kinematics: h.kinematics,
                pad_width: h.pad_width,
            })
        })
        .collect();
    let uniform = |f: &dyn Fn(&HingeStructureReport) -> bool| hinges.iter().all(f);
    let kinematics = hinges
        .first()
        .map(|h| h.kinematics)
        .filter(|k| uniform(&|h| h.kinematics == *k));
    let pad_width = hinges
        .first()
        .map(|h| h.pad_width)
        .filter(|b| uniform(&|h| h.pad_width == *b));
    StructureReport {
        synthesis: case.modes.synthesis,
        kinematics,
        pad_width,
        hinges,
    }
}

/// System frequencies of `case`'s formulation against the elastic modes
/// kept per component (`mode_counts`, e.g. 10/20/40) and a mesh
/// refinement factor (`mesh_factors`, e.g. 1, 2: every component mesh
/// multiplied in both directions) — every pair, the finest (last of
/// each) as the yardstick of `relative_to_finest`. What `fw modes
/// --convergence` prints.
///
/// Errors: as [`modes`]; [`Error::Input`] for a refined mesh beyond the
/// case limits (its key path).
pub fn convergence_report(
    case: &Case,
    mode_counts: &[usize],
    mesh_factors: &[usize],
) -> Result<ConvergenceReport> {
    let mut runs = Vec::new();
    for &f in mesh_factors {
        let mut over = Vec::new();
        for c in &case.components {
            over.push((
                format!("{}.mesh", c.name),
                toml::Value::Array(vec![
                    toml::Value::Integer((c.mesh[0] * f) as i64),
                    toml::Value::Integer((c.mesh[1] * f) as i64),
                ]),
            ));
        }
        for &n in mode_counts {
            let mut o = over.clone();
            o.push((
                "modes.component_modes".into(),
                toml::Value::Integer(n as i64),
            ));
            let c = case.with_values(&o)?;
            let comps = component_modes(&c)?;
            let freqs = if c.components.len() > 1 {
                system_modes(&c, &comps)?.frequencies_hz()
            } else {
                comps[0].frequencies_hz()
            };
            let r = case.modes.system_modes.min(freqs.len());
            runs.push(ConvergenceRun {
                component_modes: n,
                mesh_factor: f,
                frequencies_hz: freqs[..r].to_vec(),
                relative_to_finest: Vec::new(),
            });
        }
    }
    if let Some(finest) = runs.last().map(|r| r.frequencies_hz.clone()) {
        for r in &mut runs {
            r.relative_to_finest = r
                .frequencies_hz
                .iter()
                .zip(&finest)
                .map(|(a, b)| if *b > 0.0 { (a - b) / b } else { 0.0 })
                .collect();
        }
    }
    Ok(ConvergenceReport { runs })
}

/// The system part of the `fw modes` document.
pub fn system_report(case: &Case, s: &SystemModes) -> SystemModesReport {
    SystemModesReport {
        frequencies_hz: s.frequencies_hz(),
        mechanism: s.mechanism.clone(),
        retained: case.modes.system_modes.min(s.n_modes()),
        constraint_rank: s.constraint_rank,
    }
}

/// Component modes and (for a chain) system modes and the report, in one
/// call: what `fw modes` and `foldwing_rs.modes` run.
pub fn modes(case: &Case) -> Result<(Vec<PlateModes>, Option<SystemModes>, ModesReport)> {
    let comps = component_modes(case)?;
    let sys = Some(system_modes(case, &comps)?);
    let rep = modes_report_from(case, &comps, sys.as_ref());
    Ok((comps, sys, rep))
}

/// System mode `r` (0-based) of `case` in 3-D, per component, from its
/// component modes `comps` and system modes `system` (the shape export of
/// `fw modes --shapes` and `foldwing_rs.modes(...).system.shape(r)`).
///
/// Errors: as [`crate::coupling::mode_shape_3d`] (a mode out of range is
/// an input error).
pub fn mode_shape(
    case: &Case,
    comps: &[PlateModes],
    system: &SystemModes,
    r: usize,
) -> Result<ModeShape3d> {
    mode_shape_3d(&Geometry::from_case(case), comps, system, r)
}

/// The case with `path` set to `value` (a float, or an integer where the
/// key is an integer), validated.
pub fn case_with_value(case: &Case, path: &str, value: f64) -> Result<Case> {
    match case.with_values(&[(path.to_string(), toml::Value::Float(value))]) {
        Ok(c) => Ok(c),
        Err(e) if value.fract() == 0.0 && value.abs() < 9.0e15 => case
            .with_values(&[(path.to_string(), toml::Value::Integer(value as i64))])
            .map_err(|_| e),
        Err(e) => Err(e),
    }
}

/// Component bases already computed, for runs that evaluate many nearby
/// cases (a calibration: the Jacobian columns, the configurations, the
/// restarts). An entry is keyed on everything [`component_modes`] computes
/// a basis from: the plate ([`Case::plate_spec`]: chords, span, sweep,
/// thickness, material, mesh, support), the number of elastic modes and
/// the basis options (attachment loads, in-plane modes); the Lanczos
/// parameters are the defaults. A hit is the basis a recomputation would
/// give (the solve is deterministic). A plate that differs from a cached
/// one only in Young's modulus or density is not solved again: the cached
/// basis is rescaled exactly ([`PlateModes::rescaled_material`]), equal to
/// a new solve to the eigensolver's tolerance (≈ 1e-12 relative in
/// frequency). So results do not depend on what is cached beyond that.
/// Owned by its caller (no process-global state); least recently used
/// entries are dropped beyond `capacity`.
#[derive(Debug)]
pub struct ComponentModesCache {
    capacity: usize,
    entries: std::sync::Mutex<Vec<CacheEntry>>,
    hits: std::sync::atomic::AtomicUsize,
    rescaled: std::sync::atomic::AtomicUsize,
    misses: std::sync::atomic::AtomicUsize,
}

/// One cached basis and its key.
#[derive(Debug)]
struct CacheEntry {
    spec: PlateSpec,
    n: usize,
    options: BasisOptions,
    modes: std::sync::Arc<PlateModes>,
}

impl ComponentModesCache {
    /// An empty cache holding at most `capacity` bases (at least one).
    pub fn new(capacity: usize) -> Self {
        ComponentModesCache {
            capacity: capacity.max(1),
            entries: std::sync::Mutex::new(Vec::new()),
            hits: 0.into(),
            rescaled: 0.into(),
            misses: 0.into(),
        }
    }

    /// (bases found, bases rescaled from a cached one, bases computed) so far.
    pub fn counts(&self) -> (usize, usize, usize) {
        use std::sync::atomic::Ordering::Relaxed;
        (
            self.hits.load(Relaxed),
            self.rescaled.load(Relaxed),
            self.misses.load(Relaxed),
        )
    }

    fn lookup(&self, spec: &PlateSpec, n: usize, options: &BasisOptions) -> Option<PlateModes> {
        let mut e = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        let i = e
            .iter()
            .position(|x| x.n == n && &x.spec == spec && &x.options == options)?;
        let entry = e.remove(i);
        let modes = (*entry.modes).clone();
        e.push(entry);
        Some(modes)
    }

    /// A cached basis of the same plate up to Young's modulus and density,
    /// rescaled exactly to `spec` ([`PlateModes::rescaled_material`]); the
    /// most recently used such entry.
    fn rescaled(&self, spec: &PlateSpec, n: usize, options: &BasisOptions) -> Option<PlateModes> {
        let e = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        e.iter()
            .rev()
            .filter(|x| x.n == n && &x.options == options)
            .find_map(|x| x.modes.rescaled_material(spec))
    }

    fn insert(&self, spec: PlateSpec, n: usize, options: BasisOptions, modes: &PlateModes) {
        let mut e = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        if e.iter()
            .any(|x| x.n == n && x.spec == spec && x.options == options)
        {
            return;
        }
        if e.len() >= self.capacity {
            e.remove(0);
        }
        e.push(CacheEntry {
            spec,
            n,
            options,
            modes: std::sync::Arc::new(modes.clone()),
        });
    }

    /// [`component_modes`] of `case`, each basis taken from the cache when
    /// its key is there, else computed (in parallel over the missing
    /// components) and stored.
    ///
    /// Errors: as [`component_modes`].
    pub fn component_modes(&self, case: &Case) -> Result<Vec<PlateModes>> {
        use std::sync::atomic::Ordering::Relaxed;
        let n = case.modes.component_modes;
        let params = LanczosParams::default();
        let options = all_basis_options(case)?;
        (0..case.components.len())
            .into_par_iter()
            .map(|i| {
                let spec = case.plate_spec(i);
                if let Some(m) = self.lookup(&spec, n, &options[i]) {
                    self.hits.fetch_add(1, Relaxed);
                    return Ok(m);
                }
                if case.components[i].modes_file.is_none()
                    && let Some(m) = self.rescaled(&spec, n, &options[i])
                {
                    self.rescaled.fetch_add(1, Relaxed);
                    self.insert(spec, n, options[i].clone(), &m);
                    return Ok(m);
                }
                self.misses.fetch_add(1, Relaxed);
                let m = component_modes_of(case, i, n, &options[i], &params)?;
                self.insert(spec, n, options[i].clone(), &m);
                Ok(m)
            })
            .collect()
    }
}

/// Component modes of `varied`, reusing `base_modes[i]` (those of `base`)
/// for every component whose plate, mode count and basis options
/// (attachment loads, in-plane modes) `varied` leaves unchanged; also
/// returns the indices of the recomputed components.
pub fn component_modes_reusing(
    base: &Case,
    base_modes: &[PlateModes],
    varied: &Case,
) -> Result<(Vec<PlateModes>, Vec<usize>)> {
    let n = varied.modes.component_modes;
    let params = LanczosParams::default();
    let base_options = all_basis_options(base)?;
    let options = all_basis_options(varied)?;
    let same_count = base.components.len() == varied.components.len()
        && base_modes.len() == base.components.len();
    let mut recomputed = Vec::new();
    let mut out = Vec::with_capacity(varied.components.len());
    for (i, modes) in base_modes.iter().enumerate().take(varied.components.len()) {
        let (b, v) = (&base.components[i], &varied.components[i]);
        let reuse = same_count
            && base.modes.component_modes == n
            && base.plate_spec(i) == varied.plate_spec(i)
            && base_options[i] == options[i]
            && (&b.modes_file, &b.modes_frame, b.modes_interpolation)
                == (&v.modes_file, &v.modes_frame, v.modes_interpolation);
        if reuse {
            out.push(modes.clone());
        } else {
            out.push(component_modes_of(varied, i, n, &options[i], &params)?);
            recomputed.push(i);
        }
    }
    // Components beyond the base chain (a study cannot add any, but be total).
    let start = base_modes.len().min(varied.components.len());
    for (i, opt) in options.iter().enumerate().skip(start) {
        out.push(component_modes_of(varied, i, n, opt, &params)?);
        recomputed.push(i);
    }
    Ok((out, recomputed))
}

/// System natural frequencies against one parameter (`fw study --quantity
/// modes`; the paper's Figs. 7–8 vary K_A, K_B, θ_B, θ_C).
///
/// For each value (in parallel over the values with rayon) the case is
/// overridden at `path` (`B.hinge.stiffness`, `C.fold_angle` [deg], …, as
/// `--set`), and the system modes are synthesised. The component plates are
/// computed once for `case`; a plate is recomputed for a value only when the
/// override changes that plate's definition ([`Case::plate_spec`]: chords,
/// span, sweep, thickness, material, mesh, support) or the number of
/// component modes. Fold angles, hinge stiffnesses and attachment points
/// therefore cost one synthesis each (the paper's point for component
/// modes).
///
/// Errors: [`Error::Input`] for an empty value list or a value the case
/// rejects (its key path); numerical errors of either stage.
pub fn study_modes(case: &Case, path: &str, values: &[f64]) -> Result<ModesStudyReport> {
    if values.is_empty() {
        return Err(Error::input("--vary", "no parameter values"));
    }
    // Validate every value first (cheap), so bad input never waits on plates.
    let cases: Vec<Case> = values
        .iter()
        .map(|&v| case_with_value(case, path, v))
        .collect::<Result<_>>()?;
    let base_modes = component_modes(case)?;
    let results: Vec<(SystemModes, Vec<usize>)> = cases
        .par_iter()
        .map(|c| {
            let (modes, recomputed) = component_modes_reusing(case, &base_modes, c)?;
            Ok((system_modes(c, &modes)?, recomputed))
        })
        .collect::<Result<_>>()?;
    let mut rep = ModesStudyReport {
        parameter: path.to_string(),
        values: values.to_vec(),
        frequencies_hz: Vec::with_capacity(values.len()),
        mechanism: Vec::with_capacity(values.len()),
        recomputed_components: Vec::with_capacity(values.len()),
        structure: structure_report(case),
    };
    for (c, (s, recomputed)) in cases.iter().zip(results) {
        rep.frequencies_hz.push(s.frequencies_hz());
        rep.mechanism.push(s.mechanism.clone());
        rep.recomputed_components.push(
            recomputed
                .iter()
                .map(|&i| c.components[i].name.clone())
                .collect(),
        );
    }
    Ok(rep)
}
