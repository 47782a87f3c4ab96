//! The full-order lattice transfer function in Hessenberg form: the reduced
//! path's exact check of its own flutter and divergence points.
//!
//! With `M_a = Q H Qᵀ` (orthogonal Q, upper Hessenberg H, computed once per
//! geometry), the full-order aerodynamic transfer function of
//! [`super::reduced`] is
//!
//! ```text
//!   G(z) = F_g (zI − M_a)⁻¹ M_a B_in = (F_g Q) (zI − H)⁻¹ (Qᵀ M_a B_in),
//! ```
//!
//! and one product `G(z) x` costs one Hessenberg solve, O(n²), instead of
//! the O(n³) of a dense eigenproblem or a dense factorisation of zI − M_a.

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::hessenberg;
use faer::linalg::householder;
use faer::{Conj, Mat, Par, c64};

use crate::error::{Error, Result};

use super::state_space::{Precomputed, modal_pair};

/// The full-order lattice `(M_a, M_a B_in, F_g)` in Hessenberg coordinates.
#[derive(Debug, Clone)]
pub struct HessenbergAero {
    /// H = Qᵀ M_a Q (n × n, upper Hessenberg), shared between projections.
    pub H: Arc<Mat<f64>>,
    /// Qᵀ M_a B_in (n × 2R), `B_in = [P_v, P_s]`.
    pub Bh: Mat<f64>,
    /// F_g Q (R × n).
    pub Ch: Mat<f64>,
}

/// `M = Q H Qᵀ`: (H, Q) by faer's blocked Householder reduction.
pub fn hessenberg_form(M: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    let n = M.nrows();
    if n < 2 {
        return (M.clone(), Mat::identity(n, n));
    }
    let par = Par::Seq;
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
    let mut H = M.clone();
    let mut hh = Mat::<f64>::zeros(bs, n - 1);
    let req = StackReq::any_of(&[
        hessenberg::hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default()),
        householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
            n - 1,
            bs,
            n - 1,
        ),
    ]);
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    hessenberg::hessenberg_in_place(H.as_mut(), hh.as_mut(), par, stack, Default::default());
    let mut Q = Mat::<f64>::identity(n, n);
    householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        H.as_ref().submatrix(1, 0, n - 1, n - 1),
        hh.as_ref(),
        Conj::No,
        Q.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
        par,
        stack,
    );
    for j in 0..n {
        for i in j + 2..n {
            H[(i, j)] = 0.0;
        }
    }
    (H, Q)
}

/// Solve `(zI − H) y = b` for upper Hessenberg H by Gaussian elimination
/// with partial pivoting between adjacent rows, O(n²).
pub fn hessenberg_solve(H: &Mat<f64>, z: c64, b: &[c64]) -> Result<Vec<c64>> {
    let n = H.nrows();
    // Row-major copy of zI − H (upper Hessenberg: row i from column i − 1).
    let mut a: Vec<c64> = vec![c64::new(0.0, 0.0); n * n];
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            let d = if i == j { z } else { c64::new(0.0, 0.0) };
            a[i * n + j] = d - H[(i, j)];
        }
    }
    let mut y = b.to_vec();
    for k in 0..n.saturating_sub(1) {
        if a[(k + 1) * n + k].norm() > a[k * n + k].norm() {
            for j in k..n {
                a.swap(k * n + j, (k + 1) * n + j);
            }
            y.swap(k, k + 1);
        }
        let piv = a[k * n + k];
        if piv.norm() == 0.0 {
            continue;
        }
        let l = a[(k + 1) * n + k] / piv;
        if l.norm() != 0.0 {
            let (top, bottom) = a.split_at_mut((k + 1) * n);
            let rk = &top[k * n..k * n + n];
            let rk1 = &mut bottom[..n];
            for j in k..n {
                rk1[j] -= l * rk[j];
            }
            let yk = y[k];
            y[k + 1] -= l * yk;
        }
    }
    for i in (0..n).rev() {
        let row = &a[i * n..i * n + n];
        let mut s = y[i];
        for j in i + 1..n {
            s -= row[j] * y[j];
        }
        if row[i].norm() == 0.0 {
            return Err(Error::Singular {
                what: format!("zI − M_a at z = {z} (an aerodynamic pole)"),
            });
        }
        y[i] = s / row[i];
    }
    if y.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(Error::Numerical {
            what: format!("non-finite Hessenberg solve at z = {z}"),
        });
    }
    Ok(y)
}

impl HessenbergAero {
    /// Reduce the full-order lattice of `pre` (O(n³), once per geometry).
    pub fn new(pre: &Precomputed) -> Result<Self> {
        let Bin = pre.input_map();
        let (H, Q) = hessenberg_form(&pre.Ma);
        let Bh = Q.transpose() * (&pre.Ma * &Bin);
        let Ch = &pre.Fg * &Q;
        for m in [&H, &Bh, &Ch] {
            if (0..m.ncols()).any(|j| (0..m.nrows()).any(|i| !m[(i, j)].is_finite())) {
                return Err(Error::Numerical {
                    what: "non-finite Hessenberg reduction of the lattice".into(),
                });
            }
        }
        Ok(HessenbergAero {
            H: Arc::new(H),
            Bh,
            Ch,
        })
    }

    /// The same lattice in new modal coordinates `q = T ν` (see
    /// [`super::reduced::ReducedAero::project`]); H is shared.
    pub fn project(&self, T: &Mat<f64>) -> Result<Self> {
        let N = self.Ch.nrows();
        if T.nrows() != N {
            return Err(Error::input(
                "modes",
                format!("a basis of {} rows for a lattice of {N} modes", T.nrows()),
            ));
        }
        let TT = modal_pair(T);
        Ok(HessenbergAero {
            H: Arc::clone(&self.H),
            Bh: &self.Bh * &TT,
            Ch: T.transpose() * &self.Ch,
        })
    }

    /// `G(z) x` (R) for an input x (2R) of `(ν̇, Uν)` amplitudes.
    pub fn apply(&self, z: c64, x: &[c64]) -> Result<Vec<c64>> {
        let n = self.H.nrows();
        let b: Vec<c64> = (0..n)
            .map(|i| (0..x.len()).map(|j| x[j] * self.Bh[(i, j)]).sum())
            .collect();
        let y = hessenberg_solve(&self.H, z, &b)?;
        Ok((0..self.Ch.nrows())
            .map(|m| (0..n).map(|i| y[i] * self.Ch[(m, i)]).sum())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Q H Qᵀ reproduces M, Q is orthogonal, H is Hessenberg; the solve
    /// matches a dense complex LU.
    #[test]
    fn hessenberg_form_and_solve() {
        let n = 40;
        let M = Mat::<f64>::from_fn(n, n, |i, j| ((i * 7 + j * 13) % 17) as f64 / 17.0 - 0.4);
        let (H, Q) = hessenberg_form(&M);
        let back = &Q * &H * Q.transpose();
        assert!((&back - &M).norm_l2() < 1e-12 * M.norm_l2());
        let qtq = Q.transpose() * &Q - Mat::<f64>::identity(n, n);
        assert!(qtq.norm_l2() < 1e-12);
        for j in 0..n {
            for i in j + 2..n {
                assert_eq!(H[(i, j)], 0.0);
            }
        }
        let z = c64::new(0.3, 0.8);
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64 * 0.1)).collect();
        let y = hessenberg_solve(&H, z, &b).unwrap();
        // residual (zI − H) y − b
        let res: f64 = (0..n)
            .map(|i| {
                let s: c64 = (0..n).map(|j| -H[(i, j)] * y[j]).sum::<c64>() + z * y[i] - b[i];
                s.norm_sqr()
            })
            .sum::<f64>()
            .sqrt();
        assert!(res < 1e-12 * b.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt());
    }
}
