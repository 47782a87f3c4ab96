//! The wake's delay line in the frequency domain: one strip's wake
//! elements as multiples of the strip's bound circulation.
//!
//! The wake rows of Eq. (12) for a strip with wake elements 1 … N
//! (shedding at the trailing edge, convection, Hall's last element with
//! relaxation α; see [`super::unsteady`]) give, for motion ∝ zᵗ, every
//! wake element as `Γ̂_wk = c_k(z) T̂_s` with T̂_s the strip's total bound
//! circulation:
//!
//! ```text
//!   c_1 = −(z − 1)/z,   c_k = c_{k−1}/z   (1 < k < N),   c_N = c_{N−1}/(z − α),
//!   N = 1:  c_1 = −(z − 1)/(z − α).
//! ```
//!
//! This is the one implementation of that recurrence: the GAFs
//! ([`super::gaf`]) use c_k, the lattice transfer function
//! ([`super::transfer`]) c_k and dc_k/dz.

use faer::c64;

/// `(c_k(z), dc_k/dz)` for k = 1 … N of a strip with `n_wake` = N ≥ 1 wake
/// elements and last-element relaxation `alpha` = α (module doc).
pub fn wake_coefficients(z: c64, n_wake: usize, alpha: f64) -> Vec<(c64, c64)> {
    let mut out = Vec::with_capacity(n_wake);
    for_each_coefficient(z, n_wake, alpha, |_, c, cd| out.push((c, cd)));
    out
}

/// `f(k − 1, c_k(z), dc_k/dz)` for k = 1 … N in order (module doc), without
/// collecting them.
pub fn for_each_coefficient(z: c64, n_wake: usize, alpha: f64, mut f: impl FnMut(usize, c64, c64)) {
    let one = c64::new(1.0, 0.0);
    let alpha = c64::new(alpha, 0.0);
    let (wz, wa) = (one / z, one / (z - alpha));
    if n_wake == 0 {
        return;
    }
    let (mut c, mut cd) = if n_wake == 1 {
        (-(z - one) * wa, -(one - alpha) * wa * wa)
    } else {
        (-(z - one) * wz, -wz * wz)
    };
    f(0, c, cd);
    for k in 1..n_wake {
        let w = if k + 1 == n_wake { wa } else { wz };
        cd = cd * w - c * w * w;
        c *= w;
        f(k, c, cd);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients satisfy the wake rows of Eq. (12) for Γ ∝ zᵗ:
    /// shedding `z c_1 + z − 1 = 0` (per unit T_s), convection
    /// `z c_k − c_{k−1} = 0` and the last element `z c_N − c_{N−1} − α c_N
    /// = 0`; the derivatives match central differences.
    #[test]
    fn coefficients_solve_the_wake_rows() {
        let alpha = 0.9;
        for n in [1usize, 2, 5] {
            for z in [c64::new(0.95, 0.2), c64::new(-0.3, 0.8), c64::new(1.0, 0.0)] {
                let c = wake_coefficients(z, n, alpha);
                assert_eq!(c.len(), n);
                let one = c64::new(1.0, 0.0);
                for k in 0..n {
                    // The "input" of element k: the previous element's
                    // strength, for element 1 the bound-circulation change
                    // −(T_s⁺ − T_s) = (1 − z) per unit T_s.
                    let input = if k == 0 { one - z } else { c[k - 1].0 };
                    let last = if k + 1 == n { alpha } else { 0.0 };
                    let r = z * c[k].0 - input - c[k].0 * last;
                    assert!(r.norm() < 1e-14, "n = {n}, k = {k}, z = {z}: {r}");
                }
                let h = 1e-6;
                let (p, m) = (
                    wake_coefficients(z + h, n, alpha),
                    wake_coefficients(z - h, n, alpha),
                );
                for k in 0..n {
                    let fd = (p[k].0 - m[k].0) / (2.0 * h);
                    assert!((fd - c[k].1).norm() < 1e-7 * (1.0 + fd.norm()), "dc_{k}/dz");
                }
            }
        }
    }
}
