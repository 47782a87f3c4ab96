//! Discrete-time structural modal equations (the structural half of Eq. 19).
//!
//! Each system mode obeys Eq. (10) with unit modal mass,
//! `ν̈ + 2ξΩ ν̇ + Ω² ν = f(t)`, `f = (Πᵀ Q)_i` [1/s² · √kg m]. With the
//! state `x = (ν̇, ν)` (the paper's θ) and `ẋ = A_c x + b f`,
//! `A_c = [[−2ξΩ, −Ω²], [1, 0]]`, `b = (1, 0)`, two schemes over one
//! lattice step Δt = Δx/U:
//!
//! - [`Scheme::Exact`] (default): `x⁺ = e^{A_cΔt} x + (∫₀^Δt e^{A_c s} ds) b f`
//!   with f held constant over the step at the mid-step value that Eq. (15)
//!   defines (time-averaged circulation, circulation difference over Δt).
//!   The homogeneous part is exact, so with no air the discrete roots are
//!   `z = e^{λΔt}` with λ the exact structural roots at every Δt.
//! - [`Scheme::Trapezoidal`]: `(I − ΔtA_c/2) x⁺ = (I + ΔtA_c/2) x + Δt b f`,
//!   the paper-style implicit scheme (the paper does not state its own). It
//!   warps frequencies: an undamped mode of Ω appears at
//!   `Ω̃ = (2/Δt) atan(ΩΔt/2)`.

use serde::{Deserialize, Serialize};

/// Time discretisation of the structural equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Exponential integrator with a step-constant load (exact homogeneous part).
    #[default]
    Exact,
    /// Trapezoidal rule (Tustin), frequency-warping.
    Trapezoidal,
}

crate::keyword::keyword_enum!(Scheme, "scheme", {
    Exact => "exact",
    Trapezoidal => "trapezoidal",
});

/// One mode's discrete step `x⁺ = Φ x + γ f`, state (ν̇, ν).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeStep {
    /// Transition matrix Φ (2 × 2) [-, s, 1/s² …].
    pub phi: [[f64; 2]; 2],
    /// Load vector γ (2) [s, s²].
    pub gamma: [f64; 2],
}

/// `exp(M)` of a small square matrix by scaling and squaring of a Taylor
/// series (norm scaled below 1/2, 24 terms: rounding-limited accuracy).
fn expm<const N: usize>(m: [[f64; N]; N]) -> [[f64; N]; N] {
    let norm = m
        .iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 {
        scale *= 0.5;
        s += 1;
    }
    let a: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * scale));
    let mul = |x: &[[f64; N]; N], y: &[[f64; N]; N]| -> [[f64; N]; N] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| x[i][k] * y[k][j]).sum()))
    };
    let mut result: [[f64; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    let mut term = result;
    for k in 1..=24 {
        term = mul(&term, &a);
        let inv = 1.0 / k as f64;
        for row in term.iter_mut() {
            for v in row.iter_mut() {
                *v *= inv;
            }
        }
        for i in 0..N {
            for j in 0..N {
                result[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        result = mul(&result, &result);
    }
    result
}

/// The discrete step of one mode with circular frequency `omega` [rad/s],
/// damping ratio `xi` [-] and step `dt` [s].
pub fn mode_step(omega: f64, xi: f64, dt: f64, scheme: Scheme) -> ModeStep {
    let (c, k) = (2.0 * xi * omega, omega * omega);
    match scheme {
        Scheme::Exact => {
            // exp of the augmented [[A_c, b], [0, 0]] Δt gives Φ and γ at once.
            let aug = [[-c * dt, -k * dt, dt], [dt, 0.0, 0.0], [0.0, 0.0, 0.0]];
            let e = expm(aug);
            ModeStep {
                phi: [[e[0][0], e[0][1]], [e[1][0], e[1][1]]],
                gamma: [e[0][2], e[1][2]],
            }
        }
        Scheme::Trapezoidal => {
            let h = 0.5 * dt;
            // L = I − h A_c, R = I + h A_c.
            let l = [[1.0 + h * c, h * k], [-h, 1.0]];
            let r = [[1.0 - h * c, -h * k], [h, 1.0]];
            let det = l[0][0] * l[1][1] - l[0][1] * l[1][0];
            let li = [
                [l[1][1] / det, -l[0][1] / det],
                [-l[1][0] / det, l[0][0] / det],
            ];
            let phi = std::array::from_fn(|i| {
                std::array::from_fn(|j| li[i][0] * r[0][j] + li[i][1] * r[1][j])
            });
            ModeStep {
                phi,
                gamma: [li[0][0] * dt, li[1][0] * dt],
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eig2(p: [[f64; 2]; 2]) -> (f64, f64) {
        // complex pair of a 2x2: (|z|, arg z) of the upper root
        let tr = p[0][0] + p[1][1];
        let det = p[0][0] * p[1][1] - p[0][1] * p[1][0];
        let disc = tr * tr / 4.0 - det;
        assert!(disc < 0.0);
        let (re, im) = (tr / 2.0, (-disc).sqrt());
        (re.hypot(im), im.atan2(re))
    }

    #[test]
    fn exact_scheme_has_exact_roots() {
        let (omega, xi, dt) = (2.0 * std::f64::consts::PI * 40.0, 0.02, 1.3e-3);
        let s = mode_step(omega, xi, dt, Scheme::Exact);
        let (r, arg) = eig2(s.phi);
        let wd = omega * (1.0 - xi * xi).sqrt();
        assert!((r.ln() / dt + xi * omega).abs() < 1e-9 * omega);
        assert!((arg / dt - wd).abs() < 1e-9 * omega);
    }

    #[test]
    fn exact_scheme_load_is_the_step_response() {
        // Constant unit load from rest: ν(Δt) = (1 − e^{−ξΩt}(cos ω_d t + ξΩ/ω_d sin ω_d t)) / Ω².
        let (omega, xi, dt) = (50.0, 0.1, 0.02);
        let s = mode_step(omega, xi, dt, Scheme::Exact);
        let wd = omega * (1.0 - xi * xi).sqrt();
        let nu = (1.0
            - (-xi * omega * dt).exp() * ((wd * dt).cos() + xi * omega / wd * (wd * dt).sin()))
            / (omega * omega);
        assert!((s.gamma[1] - nu).abs() < 1e-12 * nu.abs().max(1e-12));
        let nudot = (-xi * omega * dt).exp() * (wd * dt).sin() / wd;
        assert!((s.gamma[0] - nudot).abs() < 1e-12);
    }

    #[test]
    fn trapezoidal_warps_the_frequency() {
        let (omega, dt) = (2.0 * std::f64::consts::PI * 100.0, 2e-3);
        let s = mode_step(omega, 0.0, dt, Scheme::Trapezoidal);
        let (r, arg) = eig2(s.phi);
        assert!((r - 1.0).abs() < 1e-12, "undamped stays on the unit circle");
        let warped = 2.0 / dt * (omega * dt / 2.0).atan();
        assert!((arg / dt - warped).abs() < 1e-9 * omega);
        assert!(warped < 0.9 * omega, "the warp is large at this step");
    }

    #[test]
    fn rigid_mode_is_a_double_integrator() {
        let s = mode_step(0.0, 0.0, 0.01, Scheme::Exact);
        assert_eq!(s.phi, [[1.0, 0.0], [0.01, 1.0]]);
        assert!((s.gamma[0] - 0.01).abs() < 1e-15 && (s.gamma[1] - 5e-5).abs() < 1e-15);
    }
}
