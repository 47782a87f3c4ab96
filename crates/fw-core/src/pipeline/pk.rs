//! Pipeline of the p-k sweep (`fw sweep --method pk`): the flutter model
//! of the eigen-sweep (its lattice transfer function in the system modes),
//! the case's p-k settings, [`crate::aeroelastic::sweep_pk`].

use crate::aeroelastic::pk::{DEFAULT_TOLERANCE, resolved_k};
use crate::aeroelastic::{self, PkParams, Solver};
use crate::case::Case;
use crate::error::{Error, Result};
use crate::report::SweepResult;

use super::flutter::{FlutterModel, aero_basis, flutter_model};

/// Nodes per decade of the default k list.
pub const DEFAULT_PER_DECADE: usize = 32;

/// Decades the default k list spans below its top.
pub const DEFAULT_DECADES: usize = 3;

/// The reference chord c_ref of k = ω c_ref / (2U) [m]: `reference.chord`,
/// default the first component's root chord (as the lattice's).
pub fn reference_chord(case: &Case) -> f64 {
    case.reference
        .as_ref()
        .and_then(|r| r.chord)
        .unwrap_or(case.components[0].root_chord)
}

/// The default k list when `pk.reduced_frequencies` is absent: geometric,
/// [`DEFAULT_PER_DECADE`] nodes per decade over [`DEFAULT_DECADES`]
/// decades up to `k_top = 1.5 Ω_R c_ref / (2 U_min)` (the highest retained
/// mode at the lowest speed, with a margin for aerodynamic stiffening),
/// capped at the lattice's resolution `k_max`; the steady node k = 0 is
/// added by the table itself.
pub fn pk_reduced_frequencies(omega_max: f64, chord: f64, u_min: f64, k_max: f64) -> Vec<f64> {
    let top = (1.5 * omega_max * chord / (2.0 * u_min)).min(k_max);
    let n = DEFAULT_PER_DECADE * DEFAULT_DECADES;
    (0..=n)
        .map(|i| top * 10f64.powf(-(DEFAULT_DECADES as f64) * (n - i) as f64 / n as f64))
        .collect()
}

/// The p-k settings of `case` for the model `model` over `speeds` [m/s].
pub fn pk_params(case: &Case, model: &FlutterModel, speeds: &[f64]) -> Result<PkParams> {
    let chord = reference_chord(case);
    let aero = transfer(model)?;
    let settings = case.pk.clone().unwrap_or_default();
    let ks = match settings.reduced_frequencies {
        Some(ks) => ks,
        None => {
            let w = model.structure.omega.iter().copied().fold(0.0, f64::max);
            let u_min = speeds.iter().copied().fold(f64::INFINITY, f64::min);
            if !(w > 0.0 && u_min.is_finite() && u_min > 0.0) {
                return Err(Error::input(
                    "pk.reduced_frequencies",
                    "no default list without a positive structural frequency and speed: give the list",
                ));
            }
            pk_reduced_frequencies(w, chord, u_min, resolved_k(aero, chord))
        }
    };
    Ok(PkParams {
        reduced_frequencies: ks,
        tolerance: settings.tolerance.unwrap_or(DEFAULT_TOLERANCE),
        reference_chord: chord,
    })
}

fn transfer(model: &FlutterModel) -> Result<&crate::aero::LatticeTransfer> {
    model.transfer.as_ref().ok_or_else(|| Error::Numerical {
        what: "the p-k sweep needs the lattice transfer function (an aerodynamic basis built for the fast solver)".into(),
    })
}

/// The p-k sweep of a built flutter model (with its transfer function).
pub fn sweep_pk_model(
    case: &Case,
    model: &FlutterModel,
    speeds: &[f64],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let params = pk_params(case, model, speeds)?;
    aeroelastic::sweep_pk(
        transfer(model)?,
        &model.structure,
        case.flow.density,
        speeds,
        &params,
        progress,
    )
}

/// The p-k sweep of a case over `speeds` [m/s] (`fw sweep --method pk`,
/// `foldwing_rs.sweep(..., method="pk")`).
pub fn sweep_pk(
    case: &Case,
    speeds: &[f64],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    super::flutter::check_stability_case(case)?;
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = aero_basis(case, &comps, Solver::Fast)?;
    let model = flutter_model(case, &system, &basis)?;
    let mut r = sweep_pk_model(case, &model, speeds, progress)?;
    r.structure = Some(super::structure_report(case));
    Ok(r)
}
