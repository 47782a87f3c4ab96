//! The time march of Eq. (19): the coupled lattice and structure advanced
//! step by step, Δt = Δx/U, with the same operator, wake and structural
//! step as the eigen-sweep, plus an external generalized force on the
//! modes (the hinge nonlinearity of [`crate::timedomain`]).
//!
//! One step from `y = (Γ, x)`, `x = (ν̇, ν)` (the factors of
//! [`StepOperators`], shared with the dense transition matrix S):
//!
//! ```text
//!   x⁺ = H⁻¹Φ x + W Γ + H⁻¹G f̄,     Γ⁺ = M_a Γ + P x⁺,
//!   f̄ = ½ (f(ν) + f(ν⁺)),
//! ```
//!
//! f̄ is the generalized force held over the step at its mid-step
//! (trapezoidal) value, as Eq. (15) holds the aerodynamic load; x⁺ is
//! found by Newton's method on the 2R structural unknowns from the
//! predictor f̄ = f(ν) (a stiff hardening spring makes plain fixed-point
//! iteration diverge).
//! With f ≡ 0 one step is exactly `y⁺ = S y` (S of [`super::transition`],
//! the same factors, to rounding), so the free response decays or grows at
//! the sweep's roots `z = e^{λΔt}`.
//!
//! M_a Γ goes through the wake's delay line ([`FreeStep`], O(M n_wake)
//! per step) when the operator comes from a lattice, densely otherwise.
//! Memory is that of the operators (O(n²), built once per speed) and one
//! state; nothing grows with the number of steps.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, Par};

use crate::aero::LatticeMap;
use crate::aero::free_step::FreeStep;
use crate::error::{Error, Result};

use super::discretize::Scheme;
use super::state_space::StepOperators;
use super::structure::Structure;

/// A generalized force on the R system modes as a function of the modal
/// displacement ν (unit modal masses: `f = (Πᵀ Q)_i` [N m per unit ν,
/// i.e. 1/s² · unit ν]).
pub trait ModalForce: Sync {
    /// Write f(ν) into `f` (both of length R).
    fn force(&self, nu: &[f64], f: &mut [f64]);
    /// Write the Jacobian ∂f_i/∂ν_j at ν into `jac` (R × R).
    fn jacobian(&self, nu: &[f64], jac: &mut Mat<f64>);
}

/// Solver knobs of the march (tuning apart from physics).
#[derive(Debug, Clone, PartialEq)]
pub struct MarchParams {
    /// Newton iterations of the mid-step force at most per step.
    /// Default 50.
    pub max_corrections: usize,
    /// The iteration stops when the residual of x⁺ is at most this times
    /// `max(|x⁺|∞, |x|∞)` [-]. Default 1e-13.
    pub correction_tolerance: f64,
}

impl Default for MarchParams {
    fn default() -> Self {
        MarchParams {
            max_corrections: 50,
            correction_tolerance: 1e-13,
        }
    }
}

/// The marching state and the step factors at one airspeed.
pub struct March<'a> {
    map: &'a LatticeMap,
    ops: StepOperators,
    /// M_a Γ through the wake's delay line, when the operator has one.
    free: Option<FreeStep>,
    force: Option<&'a dyn ModalForce>,
    params: MarchParams,
    dt: f64,
    step: usize,
    /// Γ (n × 1) [m²/s].
    gamma: Mat<f64>,
    /// x = (ν̇, ν) (2R × 1).
    x: Mat<f64>,
    /// f(ν) at the current state (R).
    f_now: Vec<f64>,
    gamma_next: Mat<f64>,
    x_lin: Mat<f64>,
    x_next: Mat<f64>,
    f_bar: Mat<f64>,
    f_next: Vec<f64>,
}

impl<'a> March<'a> {
    /// The march of `map` and `structure` at airspeed `speed` [m/s] and air
    /// density `density` [kg/m³] from rest (Γ = 0, x = 0), with the
    /// external force `force` (none: the linear system of Eq. 20).
    ///
    /// Errors: [`Error::Input`] for a speed that is not positive and
    /// finite (`"speed"`) or mismatched sizes; numerical errors of the step
    /// factors.
    pub fn new(
        map: &'a LatticeMap,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
        force: Option<&'a dyn ModalForce>,
        params: MarchParams,
    ) -> Result<March<'a>> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::input(
                "speed",
                format!("must be positive and finite, got {speed}"),
            ));
        }
        let ops = StepOperators::new(map, structure, speed, density, scheme)?;
        let (n, R) = (map.n_gamma(), map.n_modes());
        Ok(March {
            map,
            ops,
            free: FreeStep::new(&map.operator)?,
            force,
            params,
            dt: map.dt(speed),
            step: 0,
            gamma: Mat::zeros(n, 1),
            x: Mat::zeros(2 * R, 1),
            f_now: vec![0.0; R],
            gamma_next: Mat::zeros(n, 1),
            x_lin: Mat::zeros(2 * R, 1),
            x_next: Mat::zeros(2 * R, 1),
            f_bar: Mat::zeros(R, 1),
            f_next: vec![0.0; R],
        })
    }

    /// Number of modes R.
    pub fn n_modes(&self) -> usize {
        self.x.nrows() / 2
    }

    /// Number of circulation unknowns n.
    pub fn n_gamma(&self) -> usize {
        self.gamma.nrows()
    }

    /// Δt = Δx/U [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps taken since the start.
    pub fn steps(&self) -> usize {
        self.step
    }

    /// Simulated time t = steps · Δt [s].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// Set the state: circulations Γ (n) [m²/s], modal velocities ν̇ and
    /// displacements ν (R each); the step count restarts at 0.
    ///
    /// Errors: [`Error::Input`] for wrong lengths or non-finite values.
    pub fn set_state(&mut self, gamma: &[f64], nudot: &[f64], nu: &[f64]) -> Result<()> {
        let (n, R) = (self.n_gamma(), self.n_modes());
        if gamma.len() != n || nudot.len() != R || nu.len() != R {
            return Err(Error::input(
                "state",
                format!("expected {n} circulations and {R} + {R} modal values"),
            ));
        }
        if gamma.iter().chain(nudot).chain(nu).any(|v| !v.is_finite()) {
            return Err(Error::input("state", "non-finite initial value"));
        }
        for (i, v) in gamma.iter().enumerate() {
            self.gamma[(i, 0)] = *v;
        }
        for m in 0..R {
            self.x[(m, 0)] = nudot[m];
            self.x[(R + m, 0)] = nu[m];
        }
        self.step = 0;
        self.refresh_force();
        Ok(())
    }

    fn refresh_force(&mut self) {
        let R = self.n_modes();
        if let Some(f) = self.force {
            let nu: Vec<f64> = (0..R).map(|m| self.x[(R + m, 0)]).collect();
            f.force(&nu, &mut self.f_now);
        }
    }

    /// Circulations Γ [m²/s].
    pub fn gamma(&self) -> Vec<f64> {
        (0..self.n_gamma()).map(|i| self.gamma[(i, 0)]).collect()
    }

    /// Modal velocity ν̇_m.
    pub fn nudot(&self, m: usize) -> f64 {
        self.x[(m, 0)]
    }

    /// Modal displacement ν_m.
    pub fn nu(&self, m: usize) -> f64 {
        self.x[(self.n_modes() + m, 0)]
    }

    /// The structural state x = (ν̇, ν) as a slice (2R).
    pub fn structural_state(&self) -> &[f64] {
        self.x.col_as_slice(0)
    }

    /// The external force f(ν) at the current state (R).
    pub fn current_force(&self) -> &[f64] {
        &self.f_now
    }

    /// Advance one step (module doc).
    ///
    /// Errors: [`Error::Diverged`] for a non-finite state,
    /// [`Error::NoConvergence`] if the mid-step force iteration does not
    /// settle within [`MarchParams::max_corrections`].
    pub fn step(&mut self) -> Result<()> {
        // Γ_free = M_a Γ (through the wake's delay line when known).
        match self.free.as_mut() {
            Some(f) => f.apply(&self.gamma, &mut self.gamma_next),
            None => matmul(
                self.gamma_next.as_mut(),
                Accum::Replace,
                self.map.Ma.as_ref(),
                self.gamma.as_ref(),
                1.0,
                Par::Seq,
            ),
        }
        let ops = &self.ops;
        // x_lin = H⁻¹Φ x + W Γ.
        matmul(
            self.x_lin.as_mut(),
            Accum::Replace,
            ops.HiPhi.as_ref(),
            self.x.as_ref(),
            1.0,
            Par::Seq,
        );
        matmul(
            self.x_lin.as_mut(),
            Accum::Add,
            ops.W.as_ref(),
            self.gamma.as_ref(),
            1.0,
            Par::Seq,
        );
        self.x_next.copy_from(&self.x_lin);
        if let Some(force) = self.force {
            self.correct(force)?;
        }
        // Γ⁺ = Γ_free + P x⁺.
        matmul(
            self.gamma_next.as_mut(),
            Accum::Add,
            self.ops.P.as_ref(),
            self.x_next.as_ref(),
            1.0,
            Par::Seq,
        );
        std::mem::swap(&mut self.gamma, &mut self.gamma_next);
        std::mem::swap(&mut self.x, &mut self.x_next);
        self.step += 1;
        if !self.x.col_as_slice(0).iter().all(|v| v.is_finite())
            || !self.gamma.col_as_slice(0).iter().all(|v| v.is_finite())
        {
            return Err(Error::Diverged {
                time: self.time(),
                what: "non-finite state".into(),
            });
        }
        if self.force.is_some() {
            self.f_now.copy_from_slice(&self.f_next);
        }
        Ok(())
    }

    /// The mid-step force: solve `r(x⁺) = x⁺ − x_lin − ½ H⁻¹G (f(ν) +
    /// f(ν⁺)) = 0` by Newton's method from the predictor f̄ = f(ν), with
    /// the Jacobian `I − ½ H⁻¹G ∂f/∂ν⁺` (2R × 2R).
    fn correct(&mut self, force: &dyn ModalForce) -> Result<()> {
        let R = self.n_modes();
        let scale = |x: &Mat<f64>| x.col_as_slice(0).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let x_scale = scale(&self.x);
        // Predictor: x⁺ = x_lin + H⁻¹G f(ν).
        for m in 0..R {
            self.f_bar[(m, 0)] = self.f_now[m];
        }
        matmul(
            self.x_next.as_mut(),
            Accum::Add,
            self.ops.HiG.as_ref(),
            self.f_bar.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut nu_next = vec![0.0; R];
        let mut jac = Mat::<f64>::zeros(R, R);
        for _ in 0..self.params.max_corrections {
            for (m, v) in nu_next.iter_mut().enumerate() {
                *v = self.x_next[(R + m, 0)];
            }
            force.force(&nu_next, &mut self.f_next);
            for m in 0..R {
                self.f_bar[(m, 0)] = 0.5 * (self.f_now[m] + self.f_next[m]);
            }
            // r = x⁺ − x_lin − H⁻¹G f̄.
            let mut r = &self.x_next - &self.x_lin;
            matmul(
                r.as_mut(),
                Accum::Add,
                self.ops.HiG.as_ref(),
                self.f_bar.as_ref(),
                -1.0,
                Par::Seq,
            );
            let tol = self.params.correction_tolerance * scale(&self.x_next).max(x_scale);
            let res = scale(&r);
            if !res.is_finite() {
                break;
            }
            if res <= tol {
                return Ok(());
            }
            force.jacobian(&nu_next, &mut jac);
            let HiGJ = &self.ops.HiG * &jac;
            let J = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| {
                let d = f64::from(u8::from(i == j));
                if j >= R {
                    d - 0.5 * HiGJ[(i, j - R)]
                } else {
                    d
                }
            });
            let delta = J.partial_piv_lu().solve(&r);
            self.x_next = &self.x_next - &delta;
        }
        Err(Error::NoConvergence {
            what: format!(
                "mid-step hinge-force Newton iteration of the time march at t = {:.6} s",
                self.time() + self.dt
            ),
            iterations: self.params.max_corrections,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aeroelastic::tests::small_lattice;
    use crate::aeroelastic::transition;

    /// With no external force one step is `y⁺ = S y` of the dense
    /// transition matrix, to rounding.
    #[test]
    fn one_step_is_the_transition_matrix() {
        let (map, structure) = small_lattice();
        let (speed, rho) = (7.0, 1.2);
        let S = transition(&map, &structure, speed, rho, Scheme::Exact).unwrap();
        let mut march = March::new(
            &map,
            &structure,
            speed,
            rho,
            Scheme::Exact,
            None,
            MarchParams::default(),
        )
        .unwrap();
        let (n, R) = (march.n_gamma(), march.n_modes());
        let gamma: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 1e-3).collect();
        let nudot: Vec<f64> = (0..R).map(|m| 0.1 * (m as f64 + 1.0)).collect();
        let nu: Vec<f64> = (0..R).map(|m| -0.01 * (m as f64 + 0.5)).collect();
        march.set_state(&gamma, &nudot, &nu).unwrap();
        let y: Vec<f64> = gamma.iter().chain(&nudot).chain(&nu).copied().collect();
        march.step().unwrap();
        let next: Vec<f64> = march
            .gamma()
            .into_iter()
            .chain(march.structural_state().iter().copied())
            .collect();
        let scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..n + 2 * R {
            let sy: f64 = (0..n + 2 * R).map(|j| S[(i, j)] * y[j]).sum();
            assert!(
                (sy - next[i]).abs() <= 1e-12 * scale * (1.0 + S.norm_l2()),
                "row {i}: S y = {sy}, march {}",
                next[i]
            );
        }
        assert_eq!(march.steps(), 1);
        assert!((march.time() - map.dt(speed)).abs() < 1e-18);
    }

    /// A linear force `f = −k ν` held at its mid-step value reproduces the
    /// structure with Ω² + k to at least second order in Δt (the corrector iterates
    /// to the implicit trapezoidal average).
    struct Spring(f64);
    impl ModalForce for Spring {
        fn force(&self, nu: &[f64], f: &mut [f64]) {
            for (o, v) in f.iter_mut().zip(nu) {
                *o = -self.0 * v;
            }
        }
        fn jacobian(&self, _: &[f64], jac: &mut Mat<f64>) {
            for i in 0..jac.nrows() {
                for j in 0..jac.ncols() {
                    jac[(i, j)] = if i == j { -self.0 } else { 0.0 };
                }
            }
        }
    }

    #[test]
    fn mid_step_force_converges_and_is_second_order() {
        // No air (density 0): each mode is an oscillator; a spring force
        // k = 3 Ω² moves its frequency to 2 Ω.
        let (map, damped) = small_lattice();
        let structure = Structure {
            damping_ratio: 0.0,
            ..damped
        };
        let w0 = structure.omega[0];
        let spring = Spring(3.0 * w0 * w0);
        let period = std::f64::consts::TAU / (2.0 * w0);
        let mut errors = Vec::new();
        for speed in [20.0, 40.0] {
            let mut march = March::new(
                &map,
                &structure,
                speed,
                0.0,
                Scheme::Exact,
                Some(&spring),
                MarchParams::default(),
            )
            .unwrap();
            let R = march.n_modes();
            let mut nu = vec![0.0; R];
            nu[0] = 1e-3;
            march
                .set_state(&vec![0.0; march.n_gamma()], &vec![0.0; R], &nu)
                .unwrap();
            let steps = (period / march.dt()).round() as usize;
            for _ in 0..steps {
                march.step().unwrap();
            }
            let t = march.time();
            let exact = 1e-3 * (2.0 * w0 * t).cos();
            errors.push((march.nu(0) - exact).abs());
        }
        assert!(errors[0] < 1e-5, "error {:e}", errors[0]);
        let ratio = errors[0] / errors[1];
        assert!(
            ratio > 3.5,
            "halving Δt: error ratio {ratio} (at least second order)"
        );
    }

    #[test]
    fn bad_speed_is_an_input_error() {
        let (map, structure) = small_lattice();
        for u in [0.0, -1.0, f64::NAN] {
            let e = March::new(
                &map,
                &structure,
                u,
                1.2,
                Scheme::Exact,
                None,
                MarchParams::default(),
            )
            .err()
            .unwrap();
            assert!(e.is_input(), "{e}");
        }
    }
}
