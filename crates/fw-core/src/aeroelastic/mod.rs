//! Aeroelastic stage: the discrete-time state space of Eqs. (19)–(20), its
//! roots over a sweep of airspeeds, flutter and divergence.
//!
//! Input is plain data from the stages before: the truncated structural
//! model of Eq. (10) ([`Structure`]: system frequencies Ω_i, damping ratio
//! ξ, unit modal masses) and the lattice in the same modal coordinates
//! (from [`crate::aero`]: its one-step map [`LatticeMap`] and its transfer
//! function [`LatticeTransfer`], both independent of U in step units).
//!
//! - [`discretize`]: the structural step over Δt = Δx/U (exact exponential
//!   or trapezoidal);
//! - [`structure`]: the structural model, its step blocks and roots;
//! - [`state_space`]: Eq. (20) at one speed, as a pencil and as a one-step
//!   map;
//! - [`march`]: Eq. (19) stepped in time with an external generalized
//!   force (the hinge nonlinearity), the same factors as the one-step map;
//! - [`tracking`]: roots in continuous time, nearest-first branch
//!   assignment;
//! - [`crossings`]: flutter onsets/offsets and divergence on the tracked
//!   branches, refined to the speed tolerance, and the assembled result;
//! - [`dense`]: the full-order sweep ([`Solver::Full`]) — all roots at
//!   every speed, in parallel over speeds;
//! - [`condensed`]: Eq. (20) condensed onto the 2R structural coordinates
//!   through the lattice transfer function, and its root finders;
//! - [`continuation`]: the fast sweep ([`Solver::Fast`]) — Newton
//!   continuation of the branch roots on the condensed system;
//! - [`pk`]: the p-k method ([`Method::Pk`], Nastran's SOL 145 PK) on the
//!   lattice GAFs.

use crate::aero::{DenseLattice, LatticeTransfer};
use crate::case::ranges;
use crate::error::{Error, Result};
use crate::report::SweepResult;

pub mod condensed;
pub mod continuation;
pub mod crossings;
pub mod dense;
pub mod discretize;
pub mod march;
pub mod pk;
pub mod state_space;
pub mod structure;
pub mod tracking;

pub use continuation::FastOrder;
pub use dense::{FullOrder, RootSource};
pub use discretize::Scheme;
pub use march::{March, MarchParams, ModalForce};
pub use pk::{Method, PkParams, sweep_pk};
pub use state_space::{Pencil, pencil, transition};
pub use structure::{Structure, check_resolution, structural_roots};
pub use tracking::{Roots, TrackParams};

/// Which eigen-solver a sweep uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// Newton continuation of the branch roots on the full-order lattice
    /// through its transfer function ([`sweep_fast`]).
    #[default]
    Fast,
    /// The dense full-order eigenproblem at every speed ([`sweep_full`]).
    Full,
}

crate::keyword::keyword_enum!(Solver, "solver", { Fast => "fast", Full => "full" });

/// Input checks shared by both sweeps and the state space: the density
/// (0, no air, up to [`ranges::DENSITY`]), every speed within
/// [`ranges::SPEED`], and the resolution of the structural frequencies by
/// the lattice step at the lowest speed ([`check_resolution`]).
/// `key` names the speeds in errors (`flow.speeds` for a sweep, `speed`
/// for one state space).
pub(crate) fn check_sweep(
    key: &str,
    structure: &Structure,
    panel_length: f64,
    density: f64,
    speeds: &[f64],
) -> Result<()> {
    if !(density.is_finite() && (0.0..=ranges::DENSITY.hi).contains(&density)) {
        return Err(Error::input(
            "flow.density",
            format!(
                "must lie in [0, {}] kg/m^3, got {density}",
                ranges::DENSITY.hi
            ),
        ));
    }
    for &u in speeds {
        ranges::SPEED.check(key, u)?;
    }
    if let Some(&u0) = speeds.iter().min_by(|a, b| a.total_cmp(b)) {
        check_resolution(structure, panel_length, u0)?;
    }
    Ok(())
}

pub use dense::sweep_full;

/// The fast sweep: branches continued by Newton on the full-order lattice
/// through its transfer function `aero` ([`continuation`]), so every root
/// is the full-order one to the Newton tolerance; the dense full-order
/// solve (`dense`, built then) only where the continuation's local searches
/// cannot decide.
#[allow(clippy::too_many_arguments)]
pub fn sweep_fast(
    dense: &DenseLattice,
    aero: &LatticeTransfer,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_sweep("flow.speeds", structure, aero.panel_length, density, speeds)?;
    let solver = FastOrder::new(aero, dense, structure, density, scheme);
    let mut r = continuation::sweep_continued(
        &solver,
        speeds,
        &structural_roots(structure),
        params,
        progress,
    )?;
    r.aero_order = aero.order();
    Ok(r)
}

#[cfg(test)]
mod tests;
