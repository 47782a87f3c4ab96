//! Generalized aerodynamic forces from the frequency response of the
//! discrete-time lattice.
//!
//! For harmonic motion ν = ν̂ e^{iωt} the discrete lattice responds with
//! Γᵗ = Γ̂ zᵗ, z = e^{iωΔt}. At reduced frequency k = ω c_ref/(2U) the phase
//! per step is ωΔt = 2 k Δx / c_ref, independent of U. Eq. (14) becomes
//! (zA + B) Γ̂ = z E ν̂; its wake rows are solved per strip in closed form,
//! `Γ̂_wk = c_k(z) T̂_s` ([`super::wake::wake_coefficients`]), T̂_s the
//! strip's total bound circulation, leaving the M × M complex system
//!
//! ```text
//!   [K_wing + Σ_s u_s(z) 1ᵀ_s] Γ̂/U = i κ w_r(P) + ∂w_r/∂ζ(P),   κ = 2k/c_ref,
//! ```
//!
//! u_s = Σ_k K_{·,wk(s)} c_k(z). The forces of Eq. (15) act at the half step,
//! so they are referred to the motion at the same instant:
//!
//! ```text
//!   F̂ / q∞ = 2 z^{−½} (z P2 + P1) Γ̂/U,   G_rs(k) = Σ_j w_r(vortex j) F̂_j^{(s)} / q∞,
//! ```
//!
//! the GAF matrix: generalized force of mode r per q∞ and per unit amplitude
//! of mode s [m^3 for shapes in m per unit ν]. At k → 0 and α < 1 it tends to
//! the steady solution; k = 0 is solved as steady. With α = 1 the truncated
//! wake makes z = 1 singular, so k = 0 is then rejected.

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::AeroModel;
use super::unsteady::ModalSamples;
use super::wake::wake_coefficients;

/// The GAF matrix at one reduced frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GafMatrix {
    /// Reduced frequency k = ω c_ref/(2U) [-].
    pub k: f64,
    /// Re G_rs: generalized force of mode r per q∞ per unit ν_s [m^3 for
    /// shapes in m per unit ν].
    pub re: Vec<Vec<f64>>,
    /// Im G_rs (same unit; positive = force leads the motion).
    pub im: Vec<Vec<f64>>,
}

/// The full frequency response at one reduced frequency.
#[derive(Debug, Clone)]
pub struct FrequencyResponse {
    /// Reduced frequency k [-].
    pub k: f64,
    /// z = e^{iωΔt}.
    pub z: c64,
    /// Γ̂/U of the wing elements per unit ν̂_s, `gamma[s][j]` [m].
    pub gamma: Vec<Vec<c64>>,
    /// F̂_j/q∞ per unit ν̂_s at the motion's instant, `forces[s][j]` [m^2].
    pub forces: Vec<Vec<c64>>,
    /// G_rs [m^3].
    pub gaf: Vec<Vec<c64>>,
}

impl AeroModel {
    /// Frequency response of the lattice to the sampled modes at reduced
    /// frequency `k` ≥ 0.
    pub fn frequency_response(&self, samples: &ModalSamples, k: f64) -> Result<FrequencyResponse> {
        let lat = &self.lattice;
        let m = lat.n_wing();
        samples.check(m)?;
        if !(k.is_finite() && k >= 0.0) {
            return Err(Error::input(
                "reduced_frequency",
                format!("must be finite and non-negative, got {k}"),
            ));
        }
        let alpha = lat.wake_relaxation;
        if k == 0.0 && alpha >= 1.0 {
            return Err(Error::input(
                "reduced_frequency",
                "k = 0 is singular for a truncated wake with wake_relaxation = 1",
            ));
        }
        let r = samples.n_modes();
        let kappa = 2.0 * k / self.reference_chord;
        let phase = kappa * lat.dx;
        let z = c64::new(phase.cos(), phase.sin());
        let one = c64::new(1.0, 0.0);
        let kk = &self.influence;
        // Reduced matrix K_wing + Σ_s u_s 1ᵀ_s.
        let mut mat = Mat::<c64>::from_fn(m, m, |i, j| c64::new(kk[(i, j)], 0.0));
        if k > 0.0 {
            for st in &lat.strips {
                let coef: Vec<c64> = wake_coefficients(z, st.n_wake, alpha)
                    .into_iter()
                    .map(|(c, _)| c)
                    .collect();
                let u: Vec<c64> = (0..m)
                    .map(|i| {
                        st.wake()
                            .zip(&coef)
                            .map(|(j, c)| *c * kk[(i, j)])
                            .fold(c64::new(0.0, 0.0), |a, b| a + b)
                    })
                    .collect();
                for j in st.wing() {
                    for i in 0..m {
                        mat[(i, j)] += u[i];
                    }
                }
            }
        }
        let rhs = Mat::<c64>::from_fn(m, r, |i, s| {
            c64::new(
                samples.dw_dzeta_colloc[s][i],
                kappa * samples.w_colloc[s][i],
            )
        });
        let x = mat.partial_piv_lu().solve(&rhs);
        let mut gamma = vec![vec![c64::new(0.0, 0.0); m]; r];
        for (s, g) in gamma.iter_mut().enumerate() {
            for (i, gi) in g.iter_mut().enumerate() {
                *gi = x[(i, s)];
                if !(gi.re.is_finite() && gi.im.is_finite()) {
                    return Err(Error::Singular {
                        what: format!("lattice frequency response at k = {k}"),
                    });
                }
            }
        }
        // F/q∞ = 2 z^{-1/2} (z P2 + P1) Γ̂ over the wing entries.
        let zh = c64::new((0.5 * phase).cos(), -(0.5 * phase).sin());
        let forces: Vec<Vec<c64>> = gamma
            .iter()
            .map(|g| {
                let mut f = vec![c64::new(0.0, 0.0); m];
                for st in &lat.strips {
                    let mut run = c64::new(0.0, 0.0);
                    for j in st.wing() {
                        let e = &lat.wing[j];
                        run += g[j] * (z - one);
                        let fj = (z + one) * (0.5 * e.width) * g[j] + run * (e.area / lat.dx);
                        f[j] = fj * zh * 2.0;
                    }
                }
                f
            })
            .collect();
        let gaf: Vec<Vec<c64>> = (0..r)
            .map(|rr| {
                (0..r)
                    .map(|s| {
                        samples.w_vortex[rr]
                            .iter()
                            .zip(&forces[s])
                            .map(|(w, f)| *f * *w)
                            .fold(c64::new(0.0, 0.0), |a, b| a + b)
                    })
                    .collect()
            })
            .collect();
        Ok(FrequencyResponse {
            k,
            z,
            gamma,
            forces,
            gaf,
        })
    }

    /// GAF matrices of the sampled modes at the reduced frequencies `ks`.
    pub fn gaf(&self, samples: &ModalSamples, ks: &[f64]) -> Result<Vec<GafMatrix>> {
        ks.iter()
            .map(|&k| {
                let fr = self.frequency_response(samples, k)?;
                Ok(GafMatrix {
                    k,
                    re: fr
                        .gaf
                        .iter()
                        .map(|row| row.iter().map(|c| c.re).collect())
                        .collect(),
                    im: fr
                        .gaf
                        .iter()
                        .map(|row| row.iter().map(|c| c.im).collect())
                        .collect(),
                })
            })
            .collect()
    }
}
