//! Aeroelastic stage: the discrete-time state space of Eqs. (19)–(20), its
//! eigenvalues over a sweep of airspeeds, flutter and divergence.
//!
//! Input is plain data from the stages before: the truncated structural
//! model of Eq. (10) ([`Structure`]: system frequencies Ω_i, damping ratio
//! ξ, unit modal masses) and the lattice operator in the same modal
//! coordinates ([`AeroOperator`]: Eqs. 13, 14, 18, independent of U).
//!
//! - [`discretize`]: the structural step over Δt = Δx/U (exact exponential
//!   or trapezoidal);
//! - [`state_space`]: Eq. (20) as a pencil and as a one-step map, built once
//!   per geometry and rescaled per speed;
//! - [`sweep`]: all roots per speed (dense, parallel over speeds), branch
//!   tracking, flutter onset/offset and divergence, refined to 0.01 m/s —
//!   the full-order reference path;
//! - [`wake_elimination`]: the per-geometry product of the fast path, the
//!   full-order lattice transfer function with the wake's delay line
//!   eliminated in closed form (exact, O(M³) once per geometry);
//! - [`transfer`], [`continuation`]: the fast path per speed — Eq. (20)
//!   condensed onto the 2R structural coordinates and Newton continuation
//!   of the branch roots (contour-integral root searches where the
//!   continuation must choose among nearby roots), with the same
//!   refinement as the dense sweep;
//! - [`reduced`], [`hessenberg`], [`delay_line`]: the earlier fast path,
//!   kept as `Solver::Reduced` for comparison and for operators without a
//!   delay-line wake (balanced reduced lattice in pole–residue form, its
//!   points checked on the full lattice in Hessenberg form).

use faer::{Mat, c64};

use crate::error::{Error, Result};

use transfer::LatticeTransfer;

pub mod continuation;
pub mod delay_line;
pub mod discretize;
pub mod hessenberg;
pub mod reduced;
pub mod state_space;
pub mod sweep;
pub mod transfer;
pub mod wake_elimination;

pub use discretize::Scheme;
pub use state_space::{AeroOperator, Pencil, Precomputed, Structure, WakeLayout, WakeStrip};
pub use sweep::{Branch, Critical, Divergence, FlutterPoint, Roots, SweepResult, TrackParams};

/// Which eigen-solver a sweep uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// Newton continuation of the branch roots on the full-order lattice
    /// with its wake eliminated ([`sweep_exact`]).
    #[default]
    Fast,
    /// The dense full-order eigenproblem at every speed ([`sweep_full`]).
    Full,
    /// Newton continuation on the balanced reduced lattice, flutter and
    /// divergence checked on the full model ([`sweep_reduced`]; the earlier
    /// fast path, kept for comparison and for operators without a
    /// delay-line wake).
    Reduced,
}

/// A real matrix as a complex one.
pub(crate) fn to_complex(m: &Mat<f64>) -> Mat<c64> {
    Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// Default relative H∞ error bound of the reduced lattice (see [`reduced`]).
pub const ROM_TOLERANCE: f64 = 1e-4;

/// What the reduced path needs per geometry: the balanced reduced lattice
/// and the full-order lattice in Hessenberg form that checks it.
#[derive(Debug, Clone)]
pub struct BalancedAero {
    /// The reduced lattice (per-speed work).
    pub reduced: reduced::ReducedAero,
    /// The full lattice in Hessenberg form (checks of the results).
    pub full: hessenberg::HessenbergAero,
}

impl BalancedAero {
    /// Reduce the lattice of `pre` (balanced truncation to `tolerance`,
    /// Hessenberg form); once per geometry.
    pub fn new(pre: &Precomputed, tolerance: f64) -> Result<Self> {
        let (reduced, full) = rayon::join(
            || reduced::ReducedAero::new(pre, tolerance, pre.n_gamma()),
            || hessenberg::HessenbergAero::new(pre),
        );
        Ok(BalancedAero {
            reduced: reduced?,
            full: full?,
        })
    }

    /// Both in new modal coordinates `q = T ν` (no refactoring).
    pub fn project(&self, T: &Mat<f64>) -> Result<Self> {
        Ok(BalancedAero {
            reduced: self.reduced.project(T)?,
            full: self.full.project(T)?,
        })
    }

    /// Order r of the reduced lattice.
    pub fn order(&self) -> usize {
        self.reduced.order()
    }
}

/// Eigenvalues of the dense one-step map S at each speed (the full-order
/// solve of the paper: one dense nonsymmetric eigenproblem of size
/// n_Γ + 2R per speed, faer, sequential inside — parallelism is over speeds).
pub struct FullOrder<'a> {
    /// The per-geometry products.
    pub pre: &'a Precomputed,
    /// The structural model.
    pub structure: &'a Structure,
    /// Air density ρ [kg/m³].
    pub density: f64,
    /// Structural time discretisation.
    pub scheme: Scheme,
}

/// Dense eigenvalues of a real square matrix.
pub fn eigenvalues(S: &Mat<f64>, what: &str) -> Result<Vec<c64>> {
    S.eigenvalues().map_err(|e| Error::NoConvergence {
        what: format!("dense eigenvalues of {what}: {e:?}"),
        iterations: 0,
    })
}

impl sweep::RootSource for FullOrder<'_> {
    fn roots_with_air(&self, speed: f64, air: f64) -> Result<Roots> {
        let S = self
            .pre
            .transition(self.structure, speed, air * self.density, self.scheme)?;
        roots_of(&S, speed, self.pre.dt(speed), "the Eq. (20) map")
    }
}

/// Continuous-time roots of a one-step map S at `speed` with step `dt`;
/// a non-finite eigenvalue is an error.
fn roots_of(S: &Mat<f64>, speed: f64, dt: f64, what: &str) -> Result<Roots> {
    let z = eigenvalues(S, &format!("{what} at {speed} m/s"))?;
    if z.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(Error::Numerical {
            what: format!("non-finite eigenvalue of {what} at {speed} m/s"),
        });
    }
    Ok(sweep::continuous_roots(speed, &z, dt))
}

/// Input checks shared by both sweeps.
fn check_sweep(
    structure: &Structure,
    panel_length: f64,
    density: f64,
    speeds: &[f64],
) -> Result<()> {
    if !(density.is_finite() && density >= 0.0) {
        return Err(Error::input(
            "flow.density",
            "must be non-negative and finite",
        ));
    }
    if let Some(&u0) = speeds.first() {
        check_resolution(structure, panel_length, u0)?;
    }
    Ok(())
}

/// The structural roots `−ξΩ + iΩ√(1−ξ²)` (ξ < 1) the branches start from.
pub fn structural_roots(structure: &Structure) -> Vec<c64> {
    let xi = structure.damping_ratio;
    structure
        .omega
        .iter()
        .map(|&w| {
            if xi < 1.0 {
                c64::new(-xi * w, w * (1.0 - xi * xi).sqrt())
            } else {
                c64::new(-xi * w + w * (xi * xi - 1.0).sqrt(), 0.0)
            }
        })
        .collect()
}

/// Check that every structural frequency is resolved by the lattice step at
/// the lowest speed: Ω_i Δt < π (the discrete roots would alias otherwise).
pub fn check_resolution(structure: &Structure, panel_length: f64, lowest_speed: f64) -> Result<()> {
    let dt = panel_length / lowest_speed;
    if let Some((i, w)) = structure
        .omega
        .iter()
        .enumerate()
        .find(|(_, w)| **w * dt >= 0.9 * std::f64::consts::PI)
    {
        return Err(Error::input(
            "flow.speeds[0]",
            format!(
                "system mode {} ({:.1} Hz) is not resolved by the lattice step Δt = Δx/U = {:.2e} s at {lowest_speed} m/s (needs f < {:.1} Hz): raise the lowest speed, refine lattice.panel_length or keep fewer modes.system_modes",
                i + 1,
                w / (2.0 * std::f64::consts::PI),
                dt,
                0.45 / dt
            ),
        ));
    }
    Ok(())
}

/// The full-order sweep: every speed of `speeds` [m/s], branches from the
/// structural modes, flutter and divergence.
pub fn sweep_full(
    pre: &Precomputed,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_sweep(structure, pre.panel_length, density, speeds)?;
    let src = FullOrder {
        pre,
        structure,
        density,
        scheme,
    };
    // One dense eigen-solve per speed; keep faer sequential inside.
    faer::set_global_parallelism(faer::Par::Seq);
    let mut r = sweep::sweep(&src, speeds, &structural_roots(structure), params, progress)?;
    r.aero_order = pre.n_gamma();
    Ok(r)
}

/// Eigenvalues of the reduced one-step map (the reduced path, see [`reduced`]).
pub struct ReducedOrder<'a> {
    /// The reduced aerodynamics.
    pub rom: &'a reduced::ReducedAero,
    /// The full-order lattice in Hessenberg form (checks of the reduced path).
    pub full: &'a hessenberg::HessenbergAero,
    /// The structural model.
    pub structure: &'a Structure,
    /// Air density ρ [kg/m³].
    pub density: f64,
    /// Structural time discretisation.
    pub scheme: Scheme,
}

impl sweep::RootSource for ReducedOrder<'_> {
    fn roots_with_air(&self, speed: f64, air: f64) -> Result<Roots> {
        let S = self
            .rom
            .transition(self.structure, speed, air * self.density, self.scheme)?;
        roots_of(
            &S,
            speed,
            self.rom.panel_length / speed,
            "the reduced Eq. (20) map",
        )
    }
}

impl ReducedOrder<'_> {
    fn condensed(&self, speed: f64, air: f64) -> Result<transfer::Condensed<'_>> {
        let c = self
            .rom
            .coupling(self.structure, speed, air * self.density, self.scheme)?;
        Ok(transfer::Condensed::new(self.rom, c))
    }
}

impl continuation::BranchSolver for ReducedOrder<'_> {
    fn solve(
        &self,
        speed: f64,
        air: f64,
        guesses: &[c64],
    ) -> Result<Vec<Option<transfer::BranchRoot>>> {
        self.condensed(speed, air)?.newton_all(guesses)
    }

    fn divergent(&self, speed: f64) -> Result<bool> {
        self.condensed(speed, 1.0)?.divergent()
    }

    fn dense(&self) -> &dyn sweep::RootSource {
        self
    }

    fn partner(
        &self,
        speed: f64,
        air: f64,
        guess: c64,
        found: c64,
        radius: f64,
    ) -> Result<Option<c64>> {
        self.condensed(speed, air)?.partner(guess, found, radius)
    }

    fn full_root(&self, speed: f64, root: &transfer::BranchRoot) -> Result<c64> {
        self.condensed(speed, 1.0)?.full_root(self.full, root)
    }
}

/// Branch roots by Newton on the full-order lattice with its wake
/// eliminated ([`wake_elimination`]): the default fast path, exact (no
/// model reduction), the dense full-order solve as its fallback.
pub struct ExactOrder<'a> {
    /// The lattice with its wake eliminated.
    pub aero: &'a wake_elimination::ExactAero,
    /// The same model densely (start-up, deepest bisection, checks).
    pub full: FullOrder<'a>,
}

impl ExactOrder<'_> {
    fn condensed(
        &self,
        speed: f64,
        air: f64,
    ) -> Result<transfer::Condensed<'_, wake_elimination::ExactAero>> {
        let f = &self.full;
        let c = self
            .aero
            .coupling(f.structure, speed, air * f.density, f.scheme)?;
        Ok(transfer::Condensed::new(self.aero, c))
    }
}

impl continuation::BranchSolver for ExactOrder<'_> {
    fn solve(
        &self,
        speed: f64,
        air: f64,
        guesses: &[c64],
    ) -> Result<Vec<Option<transfer::BranchRoot>>> {
        self.condensed(speed, air)?.newton_all(guesses)
    }

    fn divergent(&self, speed: f64) -> Result<bool> {
        self.condensed(speed, 1.0)?.divergent()
    }

    fn dense(&self) -> &dyn sweep::RootSource {
        &self.full
    }

    /// With no air the coupled map is block triangular: its roots are the
    /// lattice's and the structure's, and the branches start from the
    /// latter (Φ of the structural step, 2R × 2R).
    fn no_air(&self, speed: f64) -> Result<Roots> {
        let f = &self.full;
        let dt = self.aero.panel_length / speed;
        let blocks = state_space::StructuralBlocks::new(f.structure, dt, 0.0, f.scheme);
        roots_of(&blocks.phi, speed, dt, "the structural step")
    }

    fn partner(
        &self,
        speed: f64,
        air: f64,
        guess: c64,
        found: c64,
        radius: f64,
    ) -> Result<Option<c64>> {
        self.condensed(speed, air)?.partner(guess, found, radius)
    }

    /// Local contour searches around the predictions
    /// ([`transfer::Condensed::roots_in_disc`]) instead of the dense
    /// full-order solve, which stays the fallback.
    fn assign_near(
        &self,
        speed: f64,
        air: f64,
        pred: &[c64],
        within: &[f64],
    ) -> Result<(Roots, Vec<usize>)> {
        let t = self.condensed(speed, air)?;
        let disc = |c: c64, r: f64| t.roots_in_disc(c, r);
        if let Some(done) = continuation::assign_local(speed, pred, within, &disc)? {
            return Ok(done);
        }
        continuation::assign_dense(&self.full, speed, air, pred)
    }

    /// The roots are the full-order ones already.
    fn full_root(&self, _speed: f64, root: &transfer::BranchRoot) -> Result<c64> {
        Ok(root.lambda)
    }

    fn full_root_is_exact(&self) -> bool {
        true
    }
}

/// The exact fast sweep: branches continued by Newton on the full-order
/// lattice with its wake eliminated ([`wake_elimination`]), so every root
/// is the full-order one to the Newton tolerance; the dense full-order
/// solve (`pre`) only where the continuation's local searches cannot
/// decide.
#[allow(clippy::too_many_arguments)]
pub fn sweep_exact(
    pre: &Precomputed,
    aero: &wake_elimination::ExactAero,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let full = FullOrder {
        pre,
        structure,
        density,
        scheme,
    };
    let fast = ExactOrder { aero, full };
    let mut r = continued(&fast, &fast.full, speeds, params, progress)?;
    r.aero_order = aero.order();
    Ok(r)
}

/// The continuation sweep of `solver` against the full-order model `full`
/// (input checks shared with the dense sweep).
fn continued(
    solver: &dyn continuation::BranchSolver,
    full: &FullOrder<'_>,
    speeds: &[f64],
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    check_sweep(full.structure, full.pre.panel_length, full.density, speeds)?;
    faer::set_global_parallelism(faer::Par::Seq);
    continuation::sweep_continued(
        solver,
        full,
        speeds,
        &structural_roots(full.structure),
        params,
        progress,
    )
}

/// The reduced sweep (`Solver::Reduced`): branches continued by Newton on
/// the balanced reduced lattice condensed onto the structure
/// ([`continuation`], [`transfer`]); every flutter and divergence point
/// carries an error estimate against the full-order root near it and is
/// checked (and if needed corrected) on the full-order model `pre` where
/// that estimate exceeds the speed tolerance.
#[allow(clippy::too_many_arguments)]
pub fn sweep_reduced(
    pre: &Precomputed,
    fast_aero: &BalancedAero,
    structure: &Structure,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    params: &TrackParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let rom = &fast_aero.reduced;
    let fast = ReducedOrder {
        rom,
        full: &fast_aero.full,
        structure,
        density,
        scheme,
    };
    let full = FullOrder {
        pre,
        structure,
        density,
        scheme,
    };
    let mut r = continued(&fast, &full, speeds, params, progress)?;
    r.aero_order = rom.order();
    r.solver = "reduced".into();
    Ok(r)
}

#[cfg(test)]
mod tests;
