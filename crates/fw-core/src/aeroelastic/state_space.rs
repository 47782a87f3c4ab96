//! The aeroelastic state space of Eq. (20), built once per geometry and
//! rescaled per airspeed.
//!
//! With Δt = Δx/U the lattice equations (Eq. 14) do not depend on U in
//! step units, so everything O(n³) in the lattice size is done once
//! ([`Precomputed::new`]): `M_a = −A⁻¹B`, `P_v = A⁻¹E_v`, `P_s = A⁻¹E_s` and
//! the force rows. Per airspeed only rank-2R updates and 2R × 2R solves
//! remain ([`Precomputed::transition`]).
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

use std::ops::Range;

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::error::{Error, Result};

use super::discretize::{ModeStep, Scheme, mode_step};

/// One strip's wake in the state vector: its wing elements and the delay
/// line of its wake elements 1 … N (Eq. 12's shedding, convection and
/// last-element rows, see `aero::unsteady`).
#[derive(Debug, Clone, PartialEq)]
pub struct WakeStrip {
    /// State indices of the strip's wing elements.
    pub wing: Range<usize>,
    /// State index of wake element 1 (shed at the trailing edge).
    pub first_wake: usize,
    /// Wake elements N ≥ 1.
    pub n_wake: usize,
}

/// Where the wing and the wake's delay line sit in the state: the wing
/// elements are `0 .. n_wing`, the wakes follow, strip by strip.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeLayout {
    /// Wing elements M (the rows of the influence equations).
    pub n_wing: usize,
    /// Every strip's wake.
    pub strips: Vec<WakeStrip>,
    /// α of the last wake element (Hall's truncated wake) [-].
    pub relaxation: f64,
}

/// What the aeroelastic stage needs from the lattice, in the system modal
/// coordinates ν of the R kept modes; independent of airspeed.
#[derive(Debug, Clone)]
pub struct AeroOperator {
    /// Streamwise element size Δx [m]; Δt = Δx/U.
    pub panel_length: f64,
    /// [A] of Eq. (14), n × n [1/m] (collocation rows: normal velocity per
    /// unit circulation; wake rows: shedding and convection, dimensionless).
    pub A: Mat<f64>,
    /// [B] of Eq. (14), n × n, same units.
    pub B: Mat<f64>,
    /// Downwash per unit modal velocity ν̇ (ż part of Eq. 13), n × R [m/s per unit ν̇].
    pub E_velocity: Mat<f64>,
    /// Downwash per unit ν and unit airspeed (the ∂z/∂x part of Eq. 13), n × R.
    pub E_slope: Mat<f64>,
    /// F₊ of Eq. (18), R × n [1/m²·… ]: Πᵀ Q = ρU (F₊ Γ⁺ + F₋ Γ).
    pub F_next: Mat<f64>,
    /// F₋ of Eq. (18), R × n.
    pub F_prev: Mat<f64>,
    /// The wake's delay-line layout behind \[A\] and \[B\], if the
    /// operator comes from a lattice (the exact fast path needs it).
    pub wake: Option<WakeLayout>,
}

/// The structural half of Eq. (19) for all R modes over one step, in the
/// state `x = (ν̇, ν)` (2R): `x⁺ = Φ x + ρU G f`.
pub(super) struct StructuralBlocks {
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

/// `diag(T, T)` (2N × 2R): a modal basis acting on `(ν̇, Uν)` pairs.
pub(super) fn modal_pair(T: &Mat<f64>) -> Mat<f64> {
    let (N, R) = (T.nrows(), T.ncols());
    Mat::<f64>::from_fn(2 * N, 2 * R, |i, j| {
        let (bi, ii) = if i < N { (0, i) } else { (1, i - N) };
        let (bj, jj) = if j < R { (0, j) } else { (1, j - R) };
        if bi == bj { T[(ii, jj)] } else { 0.0 }
    })
}

/// The structural modal model of Eq. (10) (unit modal masses).
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// System natural frequencies Ω_i [rad/s], ascending.
    pub omega: Vec<f64>,
    /// Modal damping ratio ξ [-].
    pub damping_ratio: f64,
}

/// Speed-independent products of the lattice operator.
#[derive(Debug, Clone)]
pub struct Precomputed {
    /// Δx [m].
    pub panel_length: f64,
    /// M_a = −A⁻¹B (n × n).
    pub Ma: Mat<f64>,
    /// A⁻¹E_v (n × R).
    pub Pv: Mat<f64>,
    /// A⁻¹E_s (n × R).
    pub Ps: Mat<f64>,
    /// F₊ P_v (R × R).
    pub FPv: Mat<f64>,
    /// F₊ P_s (R × R).
    pub FPs: Mat<f64>,
    /// F₊ M_a + F₋ (R × n).
    pub Fg: Mat<f64>,
    /// The operator itself (for the Eq. 20 pencil).
    pub operator: AeroOperator,
}

fn check_finite(m: &Mat<f64>, what: &str) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(Error::Numerical {
                    what: format!("non-finite entry in {what}"),
                });
            }
        }
    }
    Ok(())
}

impl Precomputed {
    /// Factor A once (LU with partial pivoting) and form the products.
    ///
    /// Errors: [`Error::Singular`] if A is singular (a badly posed lattice),
    /// [`Error::Input`] for inconsistent shapes.
    pub fn new(op: &AeroOperator) -> Result<Self> {
        let n = op.A.nrows();
        let R = op.E_velocity.ncols();
        let shapes_ok = op.A.ncols() == n
            && op.B.nrows() == n
            && op.B.ncols() == n
            && op.E_velocity.nrows() == n
            && op.E_slope.nrows() == n
            && op.E_slope.ncols() == R
            && op.F_next.nrows() == R
            && op.F_prev.nrows() == R
            && op.F_next.ncols() == n
            && op.F_prev.ncols() == n;
        if !shapes_ok {
            return Err(Error::input("aero operator", "inconsistent matrix shapes"));
        }
        if !(op.panel_length.is_finite() && op.panel_length > 0.0) {
            return Err(Error::input("lattice.panel_length", "must be positive"));
        }
        let lu = op.A.partial_piv_lu();
        let solve = |b: &Mat<f64>| {
            let mut x = b.clone();
            lu.solve_in_place(x.as_mut());
            x
        };
        let Ma = -solve(&op.B);
        let Pv = solve(&op.E_velocity);
        let Ps = solve(&op.E_slope);
        check_finite(&Ma, "A⁻¹B (is the lattice matrix A singular?)").map_err(|_| {
            Error::Singular {
                what: "lattice matrix A of Eq. (14)".into(),
            }
        })?;
        // Residual check: a singular A gives garbage rather than inf with LU.
        let resid = &op.A * &Pv - &op.E_velocity;
        let scale = op.E_velocity.norm_l2().max(f64::MIN_POSITIVE);
        if resid.norm_l2() > 1e-6 * scale.max(op.A.norm_l2() * Pv.norm_l2() * 1e-9) {
            return Err(Error::Singular {
                what: "lattice matrix A of Eq. (14) (solve residual too large)".into(),
            });
        }
        let FPv = &op.F_next * &Pv;
        let FPs = &op.F_next * &Ps;
        let Fg = &op.F_next * &Ma + &op.F_prev;
        for (m, w) in [(&Pv, "A⁻¹E"), (&Ps, "A⁻¹E"), (&Fg, "F₊M_a + F₋")] {
            check_finite(m, w)?;
        }
        Ok(Precomputed {
            panel_length: op.panel_length,
            Ma,
            Pv,
            Ps,
            FPv,
            FPs,
            Fg,
            operator: op.clone(),
        })
    }

    /// The same lattice in new modal coordinates ν with `q = T ν` (T: N × R, e.g. the system modes Π in the coordinates of the
    /// component modes): inputs map through T, generalized forces through
    /// Tᵀ. Costs O(n N R); `M_a` is reused, nothing is refactored.
    pub fn project(&self, T: &Mat<f64>) -> Result<Precomputed> {
        if T.nrows() != self.n_modes() {
            return Err(Error::input(
                "modes",
                format!(
                    "a basis of {} rows for an operator of {} modes",
                    T.nrows(),
                    self.n_modes()
                ),
            ));
        }
        let Tt = T.transpose();
        let op = &self.operator;
        Ok(Precomputed {
            panel_length: self.panel_length,
            Ma: self.Ma.clone(),
            Pv: &self.Pv * T,
            Ps: &self.Ps * T,
            FPv: Tt * &self.FPv * T,
            FPs: Tt * &self.FPs * T,
            Fg: Tt * &self.Fg,
            operator: AeroOperator {
                panel_length: op.panel_length,
                A: op.A.clone(),
                B: op.B.clone(),
                E_velocity: &op.E_velocity * T,
                E_slope: &op.E_slope * T,
                F_next: Tt * &op.F_next,
                F_prev: Tt * &op.F_prev,
                wake: op.wake.clone(),
            },
        })
    }

    /// Number of circulation unknowns n.
    pub fn n_gamma(&self) -> usize {
        self.Ma.nrows()
    }

    /// Number of structural modes R.
    pub fn n_modes(&self) -> usize {
        self.Pv.ncols()
    }

    /// Step Δt = Δx/U [s].
    pub fn dt(&self, speed: f64) -> f64 {
        self.panel_length / speed
    }

    /// `B_in = [P_v, P_s]` (n × 2R): the lattice response to `(ν̇, Uν)`.
    pub fn input_map(&self) -> Mat<f64> {
        let (n, R) = (self.n_gamma(), self.n_modes());
        Mat::<f64>::from_fn(n, 2 * R, |i, j| {
            if j < R {
                self.Pv[(i, j)]
            } else {
                self.Ps[(i, j - R)]
            }
        })
    }

    /// The one-step transition matrix S (n + 2R square) with `y⁺ = S y`,
    /// `y = (Γ, ν̇, ν)`, at airspeed `speed` [m/s] and air density
    /// `density` [kg/m³].
    pub fn transition(
        &self,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
    ) -> Result<Mat<f64>> {
        let n = self.n_gamma();
        let R = self.n_modes();
        if structure.omega.len() != R {
            return Err(Error::input(
                "modes.system_modes",
                format!(
                    "{} structural modes for an aero operator of {R}",
                    structure.omega.len()
                ),
            ));
        }
        let blocks = StructuralBlocks::new(structure, self.dt(speed), density * speed, scheme);
        // P = [P_v, U P_s] (n × 2R); F₊P = [FP_v, U FP_s] (R × 2R).
        let P = Mat::<f64>::from_fn(n, 2 * R, |i, j| {
            if j < R {
                self.Pv[(i, j)]
            } else {
                speed * self.Ps[(i, j - R)]
            }
        });
        let FP = Mat::<f64>::from_fn(R, 2 * R, |i, j| {
            if j < R {
                self.FPv[(i, j)]
            } else {
                speed * self.FPs[(i, j - R)]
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
            G(i, m) * self.Fg[(m, j)]
        });
        lu.solve_in_place(W.as_mut());
        check_finite(&HiPhi, "the structural step (H singular?)")?;
        check_finite(&W, "the structural step (H singular?)")?;
        let mut S = Mat::<f64>::zeros(n + 2 * R, n + 2 * R);
        // Γ⁺ = (M_a + P W) Γ + P H⁻¹Φ x
        let PW = &P * &W;
        let PHP = &P * &HiPhi;
        for j in 0..n {
            for i in 0..n {
                S[(i, j)] = self.Ma[(i, j)] + PW[(i, j)];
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
    pub fn pencil(
        &self,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
    ) -> Result<Pencil> {
        let op = &self.operator;
        let n = self.n_gamma();
        let R = self.n_modes();
        if structure.omega.len() != R {
            return Err(Error::input(
                "modes.system_modes",
                "structure and aero operator sizes differ",
            ));
        }
        let blocks = StructuralBlocks::new(structure, self.dt(speed), density * speed, scheme);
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
            dt: self.dt(speed),
        })
    }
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
