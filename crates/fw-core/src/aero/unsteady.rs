//! The discrete-time lattice: Eqs. (12)–(15) and (18).
//!
//! State {Γ} (n = M + wake entries, see [`super::lattice`]); time step
//! Δt = Δx/U. Per strip s with wing elements 1 … n_s, wake elements
//! 1 … N, T_s = Σ_wing Γ (the strip's total bound circulation):
//!
//! ```text
//! wing rows i:   Σ_j K_ij Γ_jᵗ⁺¹                      = w_iᵗ⁺¹    (Eqs. 11–12)
//! Kelvin/Kutta:  Γ_w1ᵗ⁺¹ + T_sᵗ⁺¹ − T_sᵗ               = 0         (shed at the TE)
//! convection:    Γ_wkᵗ⁺¹ − Γ_w(k−1)ᵗ                   = 0,  k = 2 … N−1
//! last (Hall):   Γ_wNᵗ⁺¹ − Γ_w(N−1)ᵗ − α Γ_wNᵗ         = 0
//! ```
//!
//! i.e. \[A\]{Γ}ᵗ⁺¹ + \[B\]{Γ}ᵗ = \[T\]{w}ᵗ⁺¹ (Eq. 12) with the wing rows of \[B\]
//! zero. The paper's transfer matrix \[T\] (global ↔ component lattice) is the
//! identity here: every element is generated in its component's own frame
//! and K already projects on that frame's normal, so w_i is directly the
//! normal velocity in the receiving component's frame ξ. (With N = 1 the only wake element is both first and last:
//! Γ_w1ᵗ⁺¹ + T_sᵗ⁺¹ − T_sᵗ − α Γ_w1ᵗ = 0.) The surface normal velocity at the
//! collocation points (Eq. 13), for modes w_r(ζ, η) sampled by the caller in
//! each component frame,
//!
//! ```text
//!   w_i = Σ_r [ w_r(P_i) ν̇_r + U ∂w_r/∂ζ(P_i) ν_r ] = [E_dot, U E_slope] {ν̇; ν},
//! ```
//!
//! gives \[E\] of Eq. (14) on θ = {ν̇, ν}. The normal force on wing element j
//! at the half step t + ½ (Eq. 15 times the element area, Δt = Δx/U):
//!
//! ```text
//!   F_j = ρ U [ b_j (Γ_jᵗ⁺¹ + Γ_jᵗ)/2 + (A_j/Δx) Σ_{i ≤ j} (Γ_iᵗ⁺¹ − Γ_iᵗ) ]
//!       = ρ U (P2 Γᵗ⁺¹ + P1 Γᵗ)_j,
//! ```
//!
//! the sum over the elements of j's strip from the leading edge to j, b_j and
//! A_j its width and area. The generalized forces (Eqs. 16–18) weight F_j by
//! the mode shapes at the vortex points: \[Π\]ᵀ{Q} = \[B2\]Γᵗ⁺¹ + \[B1\]Γᵗ with
//! \[B2\] = ρ U W P2, \[B1\] = ρ U W P1, W_rj = w_r(vortex point j).

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::AeroModel;
use super::lattice::{Lattice, SamplePoints};
use super::operator::{LatticeSystem, WakeLayout};

/// Mode shapes sampled at the lattice points, for the system modes (or any
/// set of R modes), in each element's component frame. Index `[r][j]`, mode r,
/// wing element j (state order, as [`Lattice::sample_points`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModalSamples {
    /// Normal deflection w_r at the collocation points [m per unit ν_r].
    pub w_colloc: Vec<Vec<f64>>,
    /// Slope ∂w_r/∂ζ at the collocation points [1 per unit ν_r].
    pub dw_dzeta_colloc: Vec<Vec<f64>>,
    /// Normal deflection w_r at the vortex points [m per unit ν_r].
    pub w_vortex: Vec<Vec<f64>>,
}

impl ModalSamples {
    /// Number of modes R.
    pub fn n_modes(&self) -> usize {
        self.w_colloc.len()
    }

    /// Sample `n_modes` shapes given as a function
    /// `f(mode, component, [ζ, η]) -> (w, ∂w/∂ζ)` at the lattice points.
    pub fn from_fn(
        points: &SamplePoints,
        n_modes: usize,
        f: impl Fn(usize, usize, [f64; 2]) -> (f64, f64),
    ) -> ModalSamples {
        let mut s = ModalSamples::default();
        for r in 0..n_modes {
            let (w, d): (Vec<f64>, Vec<f64>) = points
                .collocation
                .iter()
                .zip(&points.component)
                .map(|(p, &c)| f(r, c, *p))
                .unzip();
            let wv = points
                .vortex
                .iter()
                .zip(&points.component)
                .map(|(p, &c)| f(r, c, *p).0)
                .collect();
            s.w_colloc.push(w);
            s.dw_dzeta_colloc.push(d);
            s.w_vortex.push(wv);
        }
        s
    }

    /// Check the shapes against a lattice of `m` wing elements.
    pub fn check(&self, m: usize) -> Result<()> {
        let r = self.n_modes();
        if self.dw_dzeta_colloc.len() != r || self.w_vortex.len() != r {
            return Err(Error::input(
                "modal_samples",
                "w_colloc, dw_dzeta_colloc and w_vortex must hold the same number of modes",
            ));
        }
        for (name, set) in [
            ("w_colloc", &self.w_colloc),
            ("dw_dzeta_colloc", &self.dw_dzeta_colloc),
            ("w_vortex", &self.w_vortex),
        ] {
            for (k, v) in set.iter().enumerate() {
                if v.len() != m {
                    return Err(Error::input(
                        format!("modal_samples.{name}[{k}]"),
                        format!("{} values for {m} lattice points", v.len()),
                    ));
                }
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(Error::input(
                        format!("modal_samples.{name}[{k}]"),
                        "non-finite value",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The matrices of Eqs. (12)–(14) and (18), airspeed-free; see the module
/// header for the equations.
#[derive(Debug, Clone)]
pub struct DiscreteSystem {
    /// \[A\] (n × n): K on the wing rows [1/m], wake rows [-].
    pub a: Mat<f64>,
    /// \[B\] (n × n): zero wing rows, wake rows [-].
    pub b: Mat<f64>,
    /// E_dot (n × R): normal velocity per unit ν̇_r, w_r(P_i) [m per unit ν];
    /// zero wake rows.
    pub e_dot: Mat<f64>,
    /// E_slope (n × R): normal velocity per unit U ν_r, ∂w_r/∂ζ(P_i) [-];
    /// zero wake rows.
    pub e_slope: Mat<f64>,
    /// P2 (M × n): F/(ρU) per unit Γᵗ⁺¹ [m].
    pub p2: Mat<f64>,
    /// P1 (M × n): F/(ρU) per unit Γᵗ [m].
    pub p1: Mat<f64>,
    /// W (R × M): w_r at the vortex points [m per unit ν].
    pub w_vortex: Mat<f64>,
    /// Δx [m].
    pub dx: f64,
}

impl DiscreteSystem {
    /// Time step Δt = Δx/U [s] at airspeed `speed` [m/s].
    pub fn dt(&self, speed: f64) -> f64 {
        self.dx / speed
    }

    /// \[E\] (n × 2R) of Eq. (14) on θ = {ν̇, ν} at airspeed `speed` [m/s].
    pub fn e(&self, speed: f64) -> Mat<f64> {
        let r = self.e_dot.ncols();
        Mat::from_fn(self.e_dot.nrows(), 2 * r, |i, j| {
            if j < r {
                self.e_dot[(i, j)]
            } else {
                speed * self.e_slope[(i, j - r)]
            }
        })
    }

    /// (\[B2\], \[B1\]) (R × n each) of Eq. (18) at density `density` [kg/m^3]
    /// and airspeed `speed` [m/s]: \[Π\]ᵀQ = B2 Γᵗ⁺¹ + B1 Γᵗ [N m per unit ν].
    pub fn b2_b1(&self, density: f64, speed: f64) -> (Mat<f64>, Mat<f64>) {
        let s = density * speed;
        let b2 = &self.w_vortex * &self.p2 * faer::Scale(s);
        let b1 = &self.w_vortex * &self.p1 * faer::Scale(s);
        (b2, b1)
    }
}

/// The pressure maps P2, P1 (M × n) of Eq. (15), see the module header [m].
pub fn pressure_maps(lattice: &Lattice) -> (Mat<f64>, Mat<f64>) {
    let m = lattice.n_wing();
    let n = lattice.n_state();
    let mut p2 = Mat::<f64>::zeros(m, n);
    let mut p1 = Mat::<f64>::zeros(m, n);
    for st in &lattice.strips {
        for j in st.wing() {
            let e = &lattice.wing[j];
            let c = e.area / lattice.dx;
            for i in st.first_wing..=j {
                p2[(j, i)] += c;
                p1[(j, i)] -= c;
            }
            p2[(j, j)] += 0.5 * e.width;
            p1[(j, j)] += 0.5 * e.width;
        }
    }
    (p2, p1)
}

/// F/(ρU²) of each wing element at t + ½ from Γ̂ = Γ/U at t+1 and t [m^2]
/// (Eq. 15 times the element area, Δt = Δx/U).
pub fn element_forces(lattice: &Lattice, next: &[f64], prev: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; lattice.n_wing()];
    for st in &lattice.strips {
        let mut run = 0.0;
        for j in st.wing() {
            run += next[j] - prev[j];
            let e = &lattice.wing[j];
            f[j] = 0.5 * e.width * (next[j] + prev[j]) + e.area / lattice.dx * run;
        }
    }
    f
}

impl AeroModel {
    /// Assemble \[A\], \[B\], \[E\], P1, P2 and W for the sampled modes.
    pub fn discrete_system(&self, samples: &ModalSamples) -> Result<DiscreteSystem> {
        let lat = &self.lattice;
        let (e_dot, e_slope, w_vortex) = self.modal_inputs(samples)?;
        let (a, b) = WakeLayout::of(lat).matrices(&self.influence);
        let (p2, p1) = pressure_maps(lat);
        Ok(DiscreteSystem {
            a,
            b,
            e_dot,
            e_slope,
            p2,
            p1,
            w_vortex,
            dx: lat.dx,
        })
    }

    /// The lattice in the sampled modes without its n × n matrices
    /// ([`LatticeSystem`]): K, \[E\] and F± = W P2, W P1 of Eq. (18), the
    /// wake layout.
    pub fn lattice_system(&self, samples: &ModalSamples) -> Result<LatticeSystem> {
        let lat = &self.lattice;
        let (e_dot, e_slope, w_vortex) = self.modal_inputs(samples)?;
        let (p2, p1) = pressure_maps(lat);
        Ok(LatticeSystem {
            panel_length: lat.dx,
            influence: self.influence.clone(),
            E_velocity: e_dot,
            E_slope: e_slope,
            F_next: &w_vortex * &p2,
            F_prev: &w_vortex * &p1,
            layout: WakeLayout::of(lat),
        })
    }

    /// E_dot, E_slope (n × R, zero wake rows) and W (R × M) of the sampled
    /// modes (Eqs. 13, 18).
    fn modal_inputs(&self, samples: &ModalSamples) -> Result<(Mat<f64>, Mat<f64>, Mat<f64>)> {
        let lat = &self.lattice;
        let m = lat.n_wing();
        let n = lat.n_state();
        samples.check(m)?;
        let r = samples.n_modes();
        let e_dot = Mat::from_fn(
            n,
            r,
            |i, k| {
                if i < m { samples.w_colloc[k][i] } else { 0.0 }
            },
        );
        let e_slope = Mat::from_fn(n, r, |i, k| {
            if i < m {
                samples.dw_dzeta_colloc[k][i]
            } else {
                0.0
            }
        });
        let w_vortex = Mat::from_fn(r, m, |k, j| samples.w_vortex[k][j]);
        Ok((e_dot, e_slope, w_vortex))
    }

    /// A time marcher started from rest (all Γ = 0).
    pub fn marcher(&self) -> Result<TimeMarcher<'_>> {
        TimeMarcher::new(self)
    }
}

/// Marches Eq. (12) in time, airspeed-free: the state is Γ̂ = Γ/U [m], the
/// input the normal wash ŵ = w/U [-] at the collocation points, one call of
/// [`TimeMarcher::step`] per Δt = Δx/U.
///
/// The wake rows are explicit except for Kelvin's, which is folded into the
/// wing rows: Γ_w1ᵗ⁺¹ = −T_sᵗ⁺¹ + c_s with c_s known at step t, so the
/// implicit part is the M × M matrix K_wing − K_{·,w1(s)} 1ᵀ_s, factored
/// once.
pub struct TimeMarcher<'a> {
    model: &'a AeroModel,
    lu: PartialPivLu<f64>,
    /// Γ̂ at the current step [m] (length n).
    pub gamma: Vec<f64>,
    /// Steps taken.
    pub step: usize,
}

impl<'a> TimeMarcher<'a> {
    /// Start from rest.
    pub fn new(model: &'a AeroModel) -> Result<TimeMarcher<'a>> {
        let lat = &model.lattice;
        let m = lat.n_wing();
        let k = &model.influence;
        let mut strip_of = vec![0; m];
        for (si, st) in lat.strips.iter().enumerate() {
            for j in st.wing() {
                strip_of[j] = si;
            }
        }
        let mat = Mat::from_fn(m, m, |i, j| {
            k[(i, j)] - k[(i, lat.strips[strip_of[j]].first_wake)]
        });
        let lu = mat.partial_piv_lu();
        Ok(TimeMarcher {
            model,
            lu,
            gamma: vec![0.0; lat.n_state()],
            step: 0,
        })
    }

    /// Advance one step with the normal wash `wash` (ŵ = w/U at t+1 on the
    /// collocation points); returns F/(ρU²) of each wing element at t + ½
    /// [m^2].
    pub fn step(&mut self, wash: &[f64]) -> Result<Vec<f64>> {
        let lat = &self.model.lattice;
        let k = &self.model.influence;
        let m = lat.n_wing();
        if wash.len() != m {
            return Err(Error::input(
                "wash",
                format!("{} values for {m} collocation points", wash.len()),
            ));
        }
        let alpha = lat.wake_relaxation;
        let prev = self.gamma.clone();
        let mut next = vec![0.0; lat.n_state()];
        // Explicit wake rows k ≥ 2 and the known part c_s of Kelvin's row.
        let mut c = vec![0.0; lat.strips.len()];
        for (si, st) in lat.strips.iter().enumerate() {
            let t: f64 = prev[st.wing()].iter().sum();
            let w1 = st.first_wake;
            let nw = st.n_wake;
            c[si] = t + if nw == 1 { alpha * prev[w1] } else { 0.0 };
            for kk in 1..nw {
                next[w1 + kk] = prev[w1 + kk - 1];
            }
            if nw > 1 {
                next[w1 + nw - 1] += alpha * prev[w1 + nw - 1];
            }
        }
        let mut rhs = Mat::from_fn(m, 1, |i, _| wash[i]);
        for st in &lat.strips {
            for j in st.wake().skip(1) {
                let g = next[j];
                if g != 0.0 {
                    for i in 0..m {
                        rhs[(i, 0)] -= k[(i, j)] * g;
                    }
                }
            }
        }
        for (si, st) in lat.strips.iter().enumerate() {
            let cs = c[si];
            if cs != 0.0 {
                for i in 0..m {
                    rhs[(i, 0)] -= k[(i, st.first_wake)] * cs;
                }
            }
        }
        let x = self.lu.solve(&rhs);
        for i in 0..m {
            next[i] = x[(i, 0)];
        }
        for (si, st) in lat.strips.iter().enumerate() {
            let t: f64 = next[st.wing()].iter().sum();
            next[st.first_wake] = -t + c[si];
        }
        if next.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                what: "time-marching lattice produced a non-finite circulation".into(),
            });
        }
        let f = element_forces(lat, &next, &prev);
        self.gamma = next;
        self.step += 1;
        Ok(f)
    }

    /// Σ Γ̂ over wing and wake of each strip [m] (Kelvin: constant for α = 1).
    pub fn total_circulation(&self) -> Vec<f64> {
        self.model
            .lattice
            .strips
            .iter()
            .map(|st| {
                self.gamma[st.wing()].iter().sum::<f64>()
                    + self.gamma[st.wake()].iter().sum::<f64>()
            })
            .collect()
    }
}
