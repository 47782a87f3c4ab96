//! The lattice's free step `Γ_f = M_a Γ` (M_a = −A⁻¹B, Eq. 14 with no
//! structural input) through the wake's delay line, for the time march:
//! O(M · n_wake) per step instead of the dense O(n²).
//!
//! With the rows of Eq. (12) ([`super::unsteady`]), per strip s with wake
//! elements 1 … N and T_s the sum of its wing circulations:
//!
//! ```text
//!   Γ_f,wk = Γ_w(k−1)                 (1 < k < N),
//!   Γ_f,wN = Γ_w(N−1) + α Γ_wN         (N > 1),
//!   Γ_f,w1 = b_s − T_s(Γ_f),  b_s = T_s(Γ) (+ α Γ_w1 when N = 1),
//! ```
//!
//! and the wing rows `K_ww Γ_f,wing + K_wk Γ_f,wake = 0` with Γ_f,w1
//! substituted: `A_red Γ_f,wing = −K_wk z`, `A_red = K_ww − Σ_s K_{:,w1_s}
//! 1_sᵀ`, z the wake part of Γ_f with b_s at each w1_s. `C = A_red⁻¹ K_wk`
//! (M × n_wake) is formed once per geometry. The same equations as M_a Γ,
//! to rounding (tests/consistency/timedomain_linear_exactness.rs checks
//! the march against the sweep's roots).

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, Par};

use super::operator::{AeroOperator, WakeLayout, check_finite};
use crate::error::Result;

/// The factored free step of one lattice (module doc).
#[derive(Debug, Clone)]
pub struct FreeStep {
    layout: WakeLayout,
    /// C = A_red⁻¹ K_wk (M × n_wake).
    C: Mat<f64>,
    z: Mat<f64>,
    wing: Mat<f64>,
}

impl FreeStep {
    /// The free step of `op` if it comes from a lattice (its wake layout
    /// known) and its wing rows of \[B\] are zero, as Eq. (12) has them;
    /// `None` otherwise (the caller uses the dense M_a).
    pub fn new(op: &AeroOperator) -> Result<Option<FreeStep>> {
        let Some(layout) = op.wake.clone() else {
            return Ok(None);
        };
        let n = op.A.nrows();
        let M = layout.n_wing();
        let nw = n - M;
        if (0..M).any(|i| (0..n).any(|j| op.B[(i, j)] != 0.0)) {
            return Ok(None);
        }
        let mut Ared = Mat::<f64>::from_fn(M, M, |i, j| op.A[(i, j)]);
        for st in layout.strips() {
            for j in st.wing.clone() {
                for i in 0..M {
                    Ared[(i, j)] -= op.A[(i, st.first_wake)];
                }
            }
        }
        let mut C = Mat::<f64>::from_fn(M, nw, |i, j| op.A[(i, M + j)]);
        Ared.partial_piv_lu().solve_in_place(C.as_mut());
        check_finite(&C, "the lattice's free step (A_red singular?)")?;
        Ok(Some(FreeStep {
            layout,
            C,
            z: Mat::zeros(nw, 1),
            wing: Mat::zeros(M, 1),
        }))
    }

    /// `out = M_a gamma` (both n × 1).
    pub fn apply(&mut self, gamma: &Mat<f64>, out: &mut Mat<f64>) {
        let M = self.layout.n_wing();
        let alpha = self.layout.relaxation();
        let strip_sum = |g: &Mat<f64>, r: std::ops::Range<usize>| r.map(|i| g[(i, 0)]).sum::<f64>();
        for st in self.layout.strips() {
            let (w1, N) = (st.first_wake, st.n_wake);
            let mut b = strip_sum(gamma, st.wing.clone());
            if N == 1 {
                b += alpha * gamma[(w1, 0)];
            }
            self.z[(w1 - M, 0)] = b;
            for k in 1..N {
                let mut v = gamma[(w1 + k - 1, 0)];
                if k + 1 == N {
                    v += alpha * gamma[(w1 + k, 0)];
                }
                self.z[(w1 + k - M, 0)] = v;
            }
        }
        matmul(
            self.wing.as_mut(),
            Accum::Replace,
            self.C.as_ref(),
            self.z.as_ref(),
            -1.0,
            Par::Seq,
        );
        for i in 0..M {
            out[(i, 0)] = self.wing[(i, 0)];
        }
        for j in 0..self.z.nrows() {
            out[(M + j, 0)] = self.z[(j, 0)];
        }
        for st in self.layout.strips() {
            let t = strip_sum(&self.wing, st.wing.clone());
            out[(st.first_wake, 0)] -= t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::LatticeMap;
    use crate::aero::transfer::tests::delay_line_operator;

    /// The free step equals the dense `M_a Γ` on a delay-line operator with
    /// a multi-element wake and a single-element (N = 1) wake.
    #[test]
    fn free_step_is_the_dense_lattice_map() {
        let op = delay_line_operator();
        let map = LatticeMap::new(&op).unwrap();
        let mut fs = FreeStep::new(&op).unwrap().expect("a lattice operator");
        let n = op.A.nrows();
        for seed in 0..3 {
            let g = Mat::<f64>::from_fn(n, 1, |i, _| ((i * 13 + seed * 7) as f64).sin());
            let dense = &map.Ma * &g;
            let mut out = Mat::<f64>::zeros(n, 1);
            fs.apply(&g, &mut out);
            for i in 0..n {
                assert!((out[(i, 0)] - dense[(i, 0)]).abs() < 1e-13, "row {i}");
            }
        }
        // Without a layout there is no free step.
        let none = AeroOperator { wake: None, ..op };
        assert!(FreeStep::new(&none).unwrap().is_none());
    }
}
