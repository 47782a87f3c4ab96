//! The structural half of the aeroelastic model: the truncated modal
//! model of Eq. (10) ([`Structure`]), its step over Δt of Eq. (19)
//! ([`StructuralBlocks`], from [`super::discretize`]), the structural roots
//! the branches start from, and the resolution check Ω Δt < π.

use faer::{Mat, c64};

use crate::error::{Error, Result};

use super::discretize::{ModeStep, Scheme, mode_step};

/// The structural modal model of Eq. (10) (unit modal masses).
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// System natural frequencies Ω_i [rad/s], ascending.
    pub omega: Vec<f64>,
    /// Modal damping ratio ξ [-].
    pub damping_ratio: f64,
}

/// The structural half of Eq. (19) for all R modes over one step, in the
/// state `x = (ν̇, ν)` (2R): `x⁺ = Φ x + ρU G f`.
pub(crate) struct StructuralBlocks {
    /// Φ (2R × 2R): mode m's 2 × 2 block on rows/columns (m, R + m).
    pub phi: Mat<f64>,
    /// ρU G (2R × R) by rows: row i has the single entry `(column m, value)`.
    pub gq: Vec<(usize, f64)>,
}

impl StructuralBlocks {
    /// Φ and ρU G of `structure` over the step `dt` [s], `q = ρU` [kg/m²s].
    pub fn new(structure: &Structure, dt: f64, q: f64, scheme: Scheme) -> Self {
        let R = structure.omega.len();
        let steps: Vec<ModeStep> = structure
            .omega
            .iter()
            .map(|&w| mode_step(w, structure.damping_ratio, dt, scheme))
            .collect();
        let split = |i: usize| if i < R { (i, 0) } else { (i - R, 1) };
        let phi = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| {
            let ((mi, ki), (mj, kj)) = (split(i), split(j));
            if mi == mj { steps[mi].phi[ki][kj] } else { 0.0 }
        });
        let gq = (0..2 * R)
            .map(|i| {
                let (m, k) = split(i);
                (m, q * steps[m].gamma[k])
            })
            .collect();
        StructuralBlocks { phi, gq }
    }

    /// The entry (row, col) of ρU G.
    pub fn g(&self, row: usize, col: usize) -> f64 {
        let (m, v) = self.gq[row];
        if m == col { v } else { 0.0 }
    }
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
