//! Aerodynamic stage: the unsteady, incompressible vortex lattice of the
//! paper's Sec. II.B–C (Eqs. 11–18) on the folded, non-planar wing.
//!
//! Data flow: this stage takes plain data — the [`Geometry`], the
//! [`LatticeSpec`] and, for the modal maps, mode shapes at the points
//! [`Lattice::sample_points`] asks for ([`ModalSamples`], sampled from the
//! structure stage's component modes by [`sample_modes`] or given by the
//! caller). It never calls the structure or coupling stages.
//!
//! Pipeline inside the stage, one submodule each:
//! 1. [`lattice`] — strips, wing and wake elements, counts, sample points;
//! 2. [`kernel`] — Biot–Savart kernel and the influence matrix K (Eq. 11),
//!    assembled in parallel with rayon;
//! 3. [`steady`] — the steady rigid-wing solution (CL, CLα, strip loads);
//! 4. [`unsteady`] — the discrete-time lattice: \[A\], \[B\] (Eq. 12), the
//!    downwash map \[E\] (Eqs. 13–14), the pressure of Eq. (15) and the
//!    generalized forces \[B1\], \[B2\] (Eq. 18); a time marcher;
//! 5. [`modal`] — component mode shapes sampled at the lattice points;
//! 6. [`operator`] — the lattice in modal coordinates as the aeroelastic
//!    stage needs it: [A], [B], [E], F± of Eqs. (14) and (18), the wake's
//!    delay-line layout, and the speed-independent one-step map
//!    `M_a = −A⁻¹B` with its input and output products;
//! 7. [`wake`] — the wake's delay line in the frequency domain (one
//!    recurrence, used by the next two);
//! 8. [`gaf`] — generalized aerodynamic forces at reduced frequencies from the
//!    frequency response of the discrete-time lattice;
//! 9. [`transfer`] — the lattice transfer function G(z) with the wake
//!    eliminated in closed form (the fast sweep's per-speed aerodynamics).
//!
//! # Use
//!
//! ```
//! use fw_core::aero::{AeroModel, ModalSamples};
//! use fw_core::case::Case;
//!
//! let model = AeroModel::from_case(&Case::duke())?; // built once per geometry
//! assert_eq!(model.lattice.n_state(), 951);
//! let steady = model.steady(1f64.to_radians())?; // CLα [1/rad], strip loads
//! assert!(steady.cl_alpha > 3.0 && steady.cl_alpha < 4.0);
//! // Modes are sampled by the caller at the lattice's points (component
//! // frames); here one shape: each component translating along its normal.
//! let points = model.lattice.sample_points();
//! let samples = ModalSamples::from_fn(&points, 1, |_mode, _component, _p| (1.0, 0.0));
//! let gaf = model.gaf(&samples, &[0.1, 0.2])?; // Q/(q∞ ν) per k
//! assert_eq!(gaf[0].re.len(), 1);
//! # Ok::<(), fw_core::Error>(())
//! ```
//!
//! # Frames and units
//! Global xyz: x streamwise aft (the free stream is U x̂), y spanwise
//! outboard, z up. Component frame ζηξ: ζ ∥ x, η spanwise in the component's
//! plane, ξ its normal (see [`crate::geometry`]). SI units throughout.
//!
//! # Symbols
//! | symbol | meaning | unit |
//! |---|---|---|
//! | Δx | streamwise element size, wing and wake | m |
//! | Δt = Δx/U | time step: the wake convects one element per step | s |
//! | M | wing elements = collocation points (255 for duke) | - |
//! | n | state length, wing + wake elements (951 for duke) | - |
//! | Γ_j | strength of horseshoe element j (the paper's point vortex) | m²/s |
//! | K_ij | normal velocity at collocation i of unit element j, Eq. (11) | 1/m |
//! | w_i | normal velocity of the surface at collocation i, ẇ + U ∂w/∂ζ | m/s |
//! | α | relaxation factor of the last wake element (Hall) | - |
//! | ν_r, R | system modal coordinates, their number | per mode |
//! | k = ω c_ref/(2U) | reduced frequency | - |
//! | q∞ = ½ρU² | dynamic pressure | Pa |
//!
//! # Non-dimensionalisation ("build once, sweep many")
//! Everything that depends on geometry only is built once: K, \[A\], \[B\],
//! E_dot, E_slope, and the pressure maps P1, P2. With Δt = Δx/U the step
//! index is airspeed-free, and an airspeed enters only as a scale:
//! \[E\](U) = [E_dot, U E_slope] on θ = {ν̇, ν}, \[B_i\](U) = ρ U W P_i. The
//! steady solution and the GAF at a given k, divided by q∞, do not depend on
//! U at all.
//!
//! # Vortex rings and the paper's bound/trailing lattice
//! The paper places point (bound) vortices Γ_j at the quarter chord of every
//! element, each the spanwise part of a horseshoe whose trailing legs run
//! along the strip edges to infinity downstream. Take one strip and number
//! its elements, wing then wake, j = 1 … J along the stream. Define the ring
//! strengths G_j = Γ_1 + … + Γ_j (the running sum, the potential jump just
//! aft of vortex j — the Σᵢ^j of Eq. 15). A vortex ring j running between the
//! quarter-chord lines j and j+1 with strength G_j is, segment by segment, the
//! horseshoe at line j of strength G_j minus the horseshoe at line j+1 of
//! strength G_j (their legs cancel beyond line j+1). Summing over j,
//!
//! ```text
//!   Σ_j ring_j(G_j) = Σ_j horseshoe_j(G_j − G_{j−1}) − horseshoe_{J+1}(G_J)
//!                   = Σ_j horseshoe_j(Γ_j)           − horseshoe_{J+1}(G_J),
//! ```
//!
//! so J rings are exactly the paper's J horseshoes plus one closing horseshoe
//! of strength −G_J = −ΣΓ_j behind the last element. Kelvin's theorem (the
//! first wake row of \[A\], \[B\]) keeps ΣΓ_j = 0 for a wing started from rest
//! with α = 1, and then the closing horseshoe vanishes: the ring lattice and
//! the bound/trailing lattice are the same vortex system, with the paper's
//! point vortices Γ_j = G_j − G_{j−1} as the chordwise differences of the ring
//! strengths. With α < 1 (Hall) the last horseshoe leaks its share of the
//! starting vortex each step (ΣΓ decays by (1 − α)Γ_J per step), which is how
//! the truncated wake approaches the infinite one in the steady limit. This
//! module uses the horseshoe form, whose state is the paper's {Γ}.
//!
//! # Reflection plane
//! With `mirror` (default in the case, as for a semi-span wind-tunnel model on
//! a wall) the image of the whole lattice in y = 0 is added to every
//! influence coefficient; the state, forces and coefficients are those of the
//! modelled half.

#![allow(non_snake_case)]

use faer::Mat;
use faer::linalg::solvers::PartialPivLu;
use serde::{Deserialize, Serialize};

use crate::case::Case;
use crate::error::{Error, Result};
use crate::geometry::Geometry;

pub mod free_step;
pub mod gaf;
pub mod kernel;
pub mod lattice;
pub mod modal;
pub mod operator;
pub mod steady;
pub mod transfer;
pub mod unsteady;
pub mod wake;

#[cfg(test)]
mod tests;

pub use gaf::{FrequencyResponse, GafMatrix};
pub use kernel::{Parallelism, influence_matrix};
pub use lattice::{Lattice, LatticeSpec, SamplePoints, Strip, WakeElement, WingElement};
pub use modal::sample_modes;
pub use operator::{AeroOperator, DenseLattice, LatticeMap, LatticeSystem, WakeLayout, WakeStrip};
pub use steady::{SteadySolution, StripLoad};
pub use transfer::LatticeTransfer;
pub use unsteady::{DiscreteSystem, ModalSamples, TimeMarcher};

pub use crate::report::AeroReport;

/// Reference quantities of the coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AeroReference {
    /// S_ref [m^2]; default the total planform area of all components (one
    /// half of the configuration when mirrored).
    pub area: Option<f64>,
    /// c_ref [m] of k = ω c_ref/(2U); default the first component's root chord.
    pub chord: Option<f64>,
}

/// The aerodynamic model of one geometry: the lattice and its influence
/// matrix, built once and reused for every airspeed, angle and frequency.
#[derive(Debug)]
pub struct AeroModel {
    /// The lattice.
    pub lattice: Lattice,
    /// K (M × n) of Eq. (11) [1/m]: normal velocity at each collocation point
    /// per unit strength of each wing or wake element (image included).
    pub influence: Mat<f64>,
    /// S_ref [m^2].
    pub reference_area: f64,
    /// c_ref [m].
    pub reference_chord: f64,
    /// LU of the wing block of K (steady solves).
    k_wing_lu: PartialPivLu<f64>,
}

impl AeroModel {
    /// Build the lattice and its influence matrix (rayon-parallel).
    pub fn new(
        geometry: &Geometry,
        spec: &LatticeSpec,
        reference: AeroReference,
    ) -> Result<AeroModel> {
        let lattice = Lattice::new(geometry, spec)?;
        let area = reference.area.unwrap_or_else(|| geometry.total_area());
        let chord = reference
            .chord
            .unwrap_or_else(|| geometry.components[0].root_chord);
        for (key, v) in [("reference.area", area), ("reference.chord", chord)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    key,
                    format!("must be positive and finite, got {v}"),
                ));
            }
        }
        let influence = influence_matrix(&lattice, Parallelism::Rayon);
        let m = lattice.n_wing();
        let k_wing_lu = influence.get(.., ..m).partial_piv_lu();
        Ok(AeroModel {
            lattice,
            influence,
            reference_area: area,
            reference_chord: chord,
            k_wing_lu,
        })
    }

    /// The model of a validated case (`lattice.*`, `components[i].strips`,
    /// `wake_panels`, `reference.*`).
    pub fn from_case(case: &Case) -> Result<AeroModel> {
        let reference = AeroReference {
            area: case.reference.as_ref().and_then(|r| r.area),
            chord: case.reference.as_ref().and_then(|r| r.chord),
        };
        AeroModel::new(
            &Geometry::from_case(case),
            &LatticeSpec::from_case(case)?,
            reference,
        )
    }

    /// The `fw aero` report: steady solution at `alpha` [rad] and, when
    /// `samples` is given, the GAF matrices at the reduced frequencies `ks`.
    pub fn report(
        &self,
        alpha: f64,
        samples: Option<&ModalSamples>,
        ks: &[f64],
    ) -> Result<AeroReport> {
        let st = self.steady(alpha)?;
        let gaf = match samples {
            Some(s) => self.gaf(s, ks)?,
            None => Vec::new(),
        };
        Ok(AeroReport {
            alpha,
            cl_alpha: st.cl_alpha,
            cl: st.cl,
            reference_area: st.reference_area,
            reference_chord: self.reference_chord,
            strips: st.strips,
            gaf,
        })
    }
}
