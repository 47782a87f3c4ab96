//! Pipeline of the flutter sweep: case → component modes → system modes →
//! lattice → Eq. (20) → sweep. Only plain data flows between the stages.

use std::sync::Arc;

use crate::aero::{AeroModel, DenseLattice, LatticeTransfer, sample_modes};
use crate::aeroelastic::{self, Pencil, Scheme, Solver, Structure, TrackParams};
use crate::case::Case;
use crate::coupling::SystemModes;
use crate::error::{Error, Result};
use crate::report::{FlutterStudy, SweepResult};
use crate::structure::PlateModes;

/// The aerodynamics of one geometry in the coordinates q of the component
/// modes (all N of them): built once per fold-angle set and lattice, reused
/// for every hinge stiffness, damping ratio or number of system modes.
pub struct AeroBasis {
    /// Offsets of each component's block in q.
    pub offsets: Vec<usize>,
    /// The lattice's one-step map in q, built on first use (the dense
    /// path, or the fast path's deepest fallback).
    pub lattice: Arc<DenseLattice>,
    /// The lattice transfer function in q (`Solver::Fast`), if built.
    pub transfer: Option<LatticeTransfer>,
}

/// Build the lattice of `case` in component-mode coordinates (its
/// influence rows, inputs and forces, [`crate::aero::LatticeSystem`]); with `solver ==
/// Fast` also its transfer function with the wake eliminated. The dense
/// one-step map (`A⁻¹B`, O(n³)) is left to first use.
pub fn aero_basis(
    case: &Case,
    component_modes: &[PlateModes],
    solver: Solver,
) -> Result<AeroBasis> {
    let mut offsets = vec![0];
    for m in component_modes {
        offsets.push(offsets.last().unwrap() + m.n_modes());
    }
    let n = *offsets.last().unwrap();
    let aero = AeroModel::from_case(case)?;
    aero.lattice.check_dense_memory()?;
    let identity = faer::Mat::<f64>::identity(n, n);
    let samples = sample_modes(&aero.lattice, component_modes, &offsets, &identity)?;
    let system = aero.lattice_system(&samples)?;
    let transfer = match solver {
        Solver::Fast => Some(LatticeTransfer::new(&system)?),
        Solver::Full => None,
    };
    Ok(AeroBasis {
        offsets,
        lattice: Arc::new(DenseLattice::new(system)),
        transfer,
    })
}

/// The inputs a stability analysis (sweep, study, p-k) cannot take although
/// the case file and the time march can, checked before any model is built:
/// - a free chain (`components[0].support = "free"`): its rigid-body modes
///   need flight dynamics the flutter model does not have;
/// - `lattice.wake_relaxation` α = 1: the last wake element is then an
///   undamped integrator (Kelvin's theorem holds exactly, which the time
///   march may want), so the lattice has a root at z = 1, the steady
///   aerodynamics G(1) is singular and the divergence test sign det T(1)
///   (aeroelastic::condensed) has nothing to evaluate.
pub fn check_stability_case(case: &Case) -> Result<()> {
    if case.support(0) == crate::structure::Support::Free {
        return Err(Error::input(
            "components[0].support",
            "a free chain's rigid-body modes (0 Hz) need flight dynamics (trim, gravity, inertia coupling) that the flutter model does not have: clamp the root (`fw modes` takes a free chain)",
        ));
    }
    if case.lattice.wake_relaxation >= 1.0 {
        return Err(Error::input(
            "lattice.wake_relaxation",
            format!(
                "must be below 1 for a stability analysis, got {}: at α = 1 the last wake element never decays, the steady lattice (z = 1) is singular and divergence cannot be tested (α = 1 is for the time march: fw simulate, fw lco)",
                case.lattice.wake_relaxation
            ),
        ));
    }
    Ok(())
}

/// Everything a sweep needs for one configuration.
pub struct FlutterModel {
    /// The truncated structural model (Eq. 10).
    pub structure: Structure,
    /// The lattice's one-step map in the R system modes, built on first
    /// use.
    pub lattice: DenseLattice,
    /// The lattice transfer function in the R system modes, if built.
    pub transfer: Option<LatticeTransfer>,
}

/// The flutter model of a configuration from its system modes and the
/// aerodynamic basis of its geometry (cheap: projections only).
pub fn flutter_model(case: &Case, system: &SystemModes, basis: &AeroBasis) -> Result<FlutterModel> {
    check_stability_case(case)?;
    let R = case.modes.system_modes;
    let modal = system.truncated(R, case.modes.damping_ratio)?;
    if system.offsets != basis.offsets {
        return Err(Error::input(
            "modes",
            "system modes and aerodynamic basis use different component modes",
        ));
    }
    let lattice = DenseLattice::projected(basis.lattice.clone(), &modal.Pi)?;
    let transfer = basis
        .transfer
        .as_ref()
        .map(|x| x.project(&modal.Pi))
        .transpose()?;
    Ok(FlutterModel {
        structure: Structure {
            omega: modal.omega,
            damping_ratio: case.modes.damping_ratio,
        },
        lattice,
        transfer,
    })
}

/// The sweep of a case over `speeds` [m/s] with the chosen solver.
pub fn sweep(
    case: &Case,
    speeds: &[f64],
    solver: Solver,
    scheme: Scheme,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_stability_case(case)?;
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = aero_basis(case, &comps, solver)?;
    let model = flutter_model(case, &system, &basis)?;
    let mut r = sweep_model(&model, case.flow.density, speeds, scheme, progress)?;
    r.structure = Some(super::structure_report(case));
    Ok(r)
}

/// The sweep of a built flutter model: the fast path when it holds the
/// lattice transfer function, the full-order path otherwise.
pub fn sweep_model(
    model: &FlutterModel,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let params = TrackParams::default();
    let (lattice, st) = (&model.lattice, &model.structure);
    match &model.transfer {
        Some(x) => {
            aeroelastic::sweep_fast(lattice, x, st, density, speeds, scheme, &params, progress)
        }
        None => aeroelastic::sweep_full(
            lattice.get()?,
            st,
            density,
            speeds,
            scheme,
            &params,
            progress,
        ),
    }
}

/// What the lattice depends on: the plates (through the component modes),
/// fold angles, lattice settings and reference quantities. Two cases with
/// the same key share one [`AeroBasis`].
fn aero_key(case: &Case) -> String {
    let comps: Vec<String> = (0..case.components.len())
        .map(|i| {
            let c = &case.components[i];
            format!(
                "{:?}|{:?}|{:?}|{:?}",
                case.plate_spec(i),
                c.fold_angle_deg,
                c.strips,
                c.wake_panels
            )
        })
        .collect();
    format!(
        "{comps:?}|{:?}|{:?}|{}",
        case.lattice, case.reference, case.modes.component_modes
    )
}

/// The flutter study of `case` over `values` of `path`, each swept over the
/// case's speed grid (the paper's Figs. 9, 12, 13, 15). Parallel over the
/// values; the plates are recomputed only where a value changes them, the
/// lattice (and its transfer function) only where a value changes the geometry —
/// a hinge-stiffness or damping study builds the aerodynamics once.
pub fn study_flutter(
    case: &Case,
    path: &str,
    values: &[f64],
    solver: Solver,
    scheme: Scheme,
) -> Result<FlutterStudy> {
    use rayon::prelude::*;
    if values.is_empty() {
        return Err(Error::input("--vary", "no parameter values"));
    }
    let cases: Vec<Case> = values
        .iter()
        .map(|&v| super::case_with_value(case, path, v))
        .collect::<Result<_>>()?;
    for c in &cases {
        check_stability_case(c)?;
    }
    let base_modes = super::component_modes(case)?;
    // One aerodynamic basis per distinct geometry.
    let mut keys: Vec<String> = Vec::new();
    let mut group = Vec::with_capacity(cases.len());
    for c in &cases {
        let k = aero_key(c);
        let g = keys.iter().position(|x| *x == k).unwrap_or_else(|| {
            keys.push(k);
            keys.len() - 1
        });
        group.push(g);
    }
    let firsts: Vec<usize> = (0..keys.len())
        .map(|g| group.iter().position(|&x| x == g).unwrap())
        .collect();
    let bases: Vec<(Vec<PlateModes>, AeroBasis)> = firsts
        .par_iter()
        .map(|&i| {
            let (modes, _) = super::component_modes_reusing(case, &base_modes, &cases[i])?;
            let basis = aero_basis(&cases[i], &modes, solver)?;
            Ok((modes, basis))
        })
        .collect::<Result<_>>()?;
    let results: Vec<SweepResult> = cases
        .par_iter()
        .zip(&group)
        .map(|(c, &g)| {
            let (modes, basis) = &bases[g];
            let system = super::system_modes(c, modes)?;
            let model = flutter_model(c, &system, basis)?;
            sweep_model(&model, c.flow.density, &c.speeds(), scheme, &|_| {})
        })
        .collect::<Result<_>>()?;
    Ok(FlutterStudy {
        parameter: path.to_string(),
        values: values.to_vec(),
        critical: results.iter().map(|r| r.critical.clone()).collect(),
        divergence: results.iter().map(|r| r.divergence.clone()).collect(),
        flutter: results.into_iter().map(|r| r.flutter).collect(),
        structure: super::structure_report(case),
    })
}

/// The `fw aero` report of a case: the steady rigid-wing solution at
/// `alpha` [rad] and, for the R system modes, the generalized aerodynamic
/// forces at the reduced frequencies `ks` (k = ω c_ref / 2U).
///
/// Errors: [`Error::Input`] at `alpha` outside
/// [`crate::case::ranges::ALPHA`] (in degrees), at `reduced_frequency`
/// for a negative or non-finite k.
pub fn aero_report(case: &Case, alpha: f64, ks: &[f64]) -> Result<crate::aero::AeroReport> {
    crate::case::ranges::ALPHA.check("alpha", alpha.to_degrees())?;
    if let Some(k) = ks.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
        return Err(Error::input(
            "reduced_frequency",
            format!("must be non-negative and finite, got {k}"),
        ));
    }
    let aero = AeroModel::from_case(case)?;
    if ks.is_empty() {
        return aero.report(alpha, None, ks);
    }
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let R = case.modes.system_modes.min(system.n_modes());
    let modal = system.truncated(R, case.modes.damping_ratio)?;
    let samples = sample_modes(&aero.lattice, &comps, &system.offsets, &modal.Pi)?;
    aero.report(alpha, Some(&samples), ks)
}

/// The Eq. (20) pencil of a case at one airspeed `speed` [m/s].
pub fn state_space(case: &Case, speed: f64, scheme: Scheme) -> Result<Pencil> {
    crate::case::ranges::SPEED.check("speed", speed)?;
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = aero_basis(case, &comps, Solver::Full)?;
    let model = flutter_model(case, &system, &basis)?;
    aeroelastic::pencil(
        model.lattice.get()?,
        &model.structure,
        speed,
        case.flow.density,
        scheme,
    )
}
