//! The aeroelastic state space of Eq. (20) at one airspeed, from the
//! lattice's speed-independent products ([`LatticeMap`], once per
//! geometry): per airspeed only rank-2R updates and 2R × 2R solves remain
//! ([`transition`]); [`pencil`] exports Eq. (20) itself.
//!
//! Unknowns: `y = (Γ, x)`, Γ the n vortex strengths of wing and wake
//! [m²/s], `x = (ν̇, ν)` the 2R structural states (the paper's θ).
//!
//! - Eq. (14): `A Γ⁺ + B Γ = E x⁺`, `E x = E_v ν̇ + U E_s ν` (Eq. 13: normal
//!   velocity ż + U ∂z/∂x at the collocation points, rows of wake equations
//!   zero);
//! - Eq. (18): `Πᵀ Q = ρU (F₊ Γ⁺ + F₋ Γ)` (Eq. 15's pressure with Δt = Δx/U
//!   carries the factor ρU/Δx; F± hold the panel areas, 1/Δx and the mode
//!   shapes at the vortex points);
//! - Eq. (19): `x⁺ = Φ x + G (Πᵀ Q)`, Φ and G from [`super::discretize`].
//!
//! Eq. (20) as a pencil: `(z L + R) y = 0` with
//! `L = [[A, −E], [−ρU G F₊, I]]`, `R = [[B, 0], [−ρU G F₋, −Φ]]`
//! ([`Pencil`]). Eliminating Γ⁺ gives the standard one-step map `y⁺ = S y`
//! used by the sweep: with `H = I − ρU G F₊ P` (2R × 2R),
//! `x⁺ = H⁻¹Φ x + H⁻¹ρU G (F₊M_a + F₋) Γ`, `Γ⁺ = M_a Γ + P x⁺`.

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::aero::LatticeMap;
use crate::aero::operator::check_finite;
use crate::error::{Error, Result};

use super::discretize::Scheme;
use super::structure::{StructuralBlocks, Structure};

/// The factors of one step of Eq. (19)–(20) at one airspeed, shared by the
/// dense transition matrix ([`transition`]) and the time march
/// ([`super::march`]): with `H = I − ρU G F₊ P` (2R × 2R),
///
/// ```text
///   x⁺ = H⁻¹Φ x + W Γ + H⁻¹G f,   W = H⁻¹ ρU G F_g,   Γ⁺ = M_a Γ + P x⁺,
/// ```
///
/// f an external generalized force on the modes held over the step (zero
/// in Eq. 20; the hinge nonlinearity in the march).
pub(crate) struct StepOperators {
    /// `P = [P_v, U P_s]` (n × 2R): the lattice response to x⁺.
    pub P: Mat<f64>,
    /// H⁻¹Φ (2R × 2R).
    pub HiPhi: Mat<f64>,
    /// W = H⁻¹ ρU G F_g (2R × n).
    pub W: Mat<f64>,
    /// H⁻¹G (2R × R): the step response to a unit generalized force held
    /// over the step [s, s²].
    pub HiG: Mat<f64>,
}

impl StepOperators {
    /// The step factors at airspeed `speed` [m/s] and air density
    /// `density` [kg/m³].
    pub fn new(
        map: &LatticeMap,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
    ) -> Result<StepOperators> {
        let n = map.n_gamma();
        let R = map.n_modes();
        if structure.omega.len() != R {
            return Err(Error::input(
                "modes.system_modes",
                format!(
                    "{} structural modes for an aero operator of {R}",
                    structure.omega.len()
                ),
            ));
        }
        let dt = map.dt(speed);
        let blocks = StructuralBlocks::new(structure, dt, density * speed, scheme);
        // P = [P_v, U P_s] (n × 2R); F₊P = [FP_v, U FP_s] (R × 2R).
        let P = Mat::<f64>::from_fn(n, 2 * R, |i, j| {
            if j < R {
                map.Pv[(i, j)]
            } else {
                speed * map.Ps[(i, j - R)]
            }
        });
        let FP = Mat::<f64>::from_fn(R, 2 * R, |i, j| {
            if j < R {
                map.FPv[(i, j)]
            } else {
                speed * map.FPs[(i, j - R)]
            }
        });
        // G (2R × R): row m (ν̇_m) = γ₀, row R + m (ν_m) = γ₁ of mode m.
        let G = |row: usize, col: usize| blocks.g(row, col);
        let Phi = &blocks.phi;
        // H = I − (ρU G) F₊P.
        let H = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| {
            let (m, _) = if i < R { (i, 0) } else { (i - R, 1) };
            f64::from(u8::from(i == j)) - G(i, m) * FP[(m, j)]
        });
        let lu = H.partial_piv_lu();
        let mut HiPhi = Phi.clone();
        lu.solve_in_place(HiPhi.as_mut());
        // W = H⁻¹ (ρU G) Fg  (2R × n)
        let mut W = Mat::<f64>::from_fn(2 * R, n, |i, j| {
            let m = if i < R { i } else { i - R };
            G(i, m) * map.Fg[(m, j)]
        });
        lu.solve_in_place(W.as_mut());
        let unit = StructuralBlocks::new(structure, dt, 1.0, scheme);
        let mut HiG = Mat::<f64>::from_fn(2 * R, R, |i, j| unit.g(i, j));
        lu.solve_in_place(HiG.as_mut());
        check_finite(&HiPhi, "the structural step (H singular?)")?;
        check_finite(&W, "the structural step (H singular?)")?;
        check_finite(&HiG, "the structural step (H singular?)")?;
        Ok(StepOperators { P, HiPhi, W, HiG })
    }
}

/// The one-step transition matrix S (n + 2R square) with `y⁺ = S y`,
/// `y = (Γ, ν̇, ν)`, at airspeed `speed` [m/s] and air density
/// `density` [kg/m³].
pub fn transition(
    map: &LatticeMap,
    structure: &Structure,
    speed: f64,
    density: f64,
    scheme: Scheme,
) -> Result<Mat<f64>> {
    let n = map.n_gamma();
    let R = map.n_modes();
    let StepOperators { P, HiPhi, W, .. } =
        StepOperators::new(map, structure, speed, density, scheme)?;
    let mut S = Mat::<f64>::zeros(n + 2 * R, n + 2 * R);
    // Γ⁺ = (M_a + P W) Γ + P H⁻¹Φ x
    let PW = &P * &W;
    let PHP = &P * &HiPhi;
    for j in 0..n {
        for i in 0..n {
            S[(i, j)] = map.Ma[(i, j)] + PW[(i, j)];
        }
    }
    for j in 0..2 * R {
        for i in 0..n {
            S[(i, n + j)] = PHP[(i, j)];
        }
    }
    for j in 0..n {
        for i in 0..2 * R {
            S[(n + i, j)] = W[(i, j)];
        }
    }
    for j in 0..2 * R {
        for i in 0..2 * R {
            S[(n + i, n + j)] = HiPhi[(i, j)];
        }
    }
    Ok(S)
}

/// The Eq. (20) pencil at one airspeed.
///
/// Errors: [`Error::Input`] at `speed` for a speed outside
/// [`crate::case::ranges::SPEED`] or one whose lattice step does not
/// resolve the structural frequencies, at `flow.density` for a density out
/// of range.
pub fn pencil(
    map: &LatticeMap,
    structure: &Structure,
    speed: f64,
    density: f64,
    scheme: Scheme,
) -> Result<Pencil> {
    let op = &map.operator;
    let n = map.n_gamma();
    let R = map.n_modes();
    if structure.omega.len() != R {
        return Err(Error::input(
            "modes.system_modes",
            "structure and aero operator sizes differ",
        ));
    }
    super::check_sweep("speed", structure, map.panel_length, density, &[speed])?;
    let blocks = StructuralBlocks::new(structure, map.dt(speed), density * speed, scheme);
    let N = n + 2 * R;
    let mut lhs = Mat::<f64>::zeros(N, N);
    let mut rhs = Mat::<f64>::zeros(N, N);
    for j in 0..n {
        for i in 0..n {
            lhs[(i, j)] = op.A[(i, j)];
            rhs[(i, j)] = op.B[(i, j)];
        }
    }
    for m in 0..R {
        for i in 0..n {
            lhs[(i, n + m)] = -op.E_velocity[(i, m)];
            lhs[(i, n + R + m)] = -speed * op.E_slope[(i, m)];
        }
        for k in 0..2 {
            let row = n + k * R + m;
            let g = blocks.gq[k * R + m].1;
            for j in 0..n {
                lhs[(row, j)] = -g * op.F_next[(m, j)];
                rhs[(row, j)] = -g * op.F_prev[(m, j)];
            }
            lhs[(row, row)] = 1.0;
            for kk in 0..2 {
                rhs[(row, n + kk * R + m)] = -blocks.phi[(k * R + m, kk * R + m)];
            }
        }
    }
    Ok(Pencil {
        lhs,
        rhs,
        dt: map.dt(speed),
    })
}

/// Eq. (20): eigenvalues z solve `(z·lhs + rhs) y = 0`, `y = (Γ, ν̇, ν)`.
#[derive(Debug, Clone)]
pub struct Pencil {
    /// The matrix multiplying y at t + 1.
    pub lhs: Mat<f64>,
    /// The matrix multiplying y at t.
    pub rhs: Mat<f64>,
    /// The lattice step Δt = Δx/U [s].
    pub dt: f64,
}
