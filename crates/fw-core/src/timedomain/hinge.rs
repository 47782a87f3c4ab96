//! Hinge springs in the time march: the relative rotation at every
//! attachment point as a linear map of the system modal coordinates, and
//! the nonlinear part of the spring moment as a generalized force.
//!
//! The linear model (Eq. 5, the sweep's) carries each attachment's spring
//! at its reference stiffness K_j = `hinge.stiffness`: `V = ½ Σ K_j θ_j²`,
//! θ_j = g_j · q = g_j · Π ν = D_j ν (D = G Π, P × R, [rad per unit ν]; g_j
//! the pad-averaged rotation in the converged structure). A law M_j(θ)
//! ([`crate::case::HingeLaw`]) adds the generalized force
//!
//! ```text
//!   f(ν) = −Dᵀ m,   m_j = M_j(θ_j) − K_j θ_j,
//! ```
//!
//! so the march sees exactly M_j(θ_j) at every point, and with no law
//! (m ≡ 0) the linear system unchanged.

use faer::Mat;

use crate::aeroelastic::ModalForce;
use crate::case::HingeLaw;

/// The attachment points of every hinge, in system modal coordinates.
#[derive(Debug, Clone)]
pub struct HingeSet {
    /// D (P × R): θ = D ν [rad per unit ν].
    pub rotation: Mat<f64>,
    /// Reference stiffness K_j of each point [N m/rad].
    pub stiffness: Vec<f64>,
    /// The law of each point (none: linear).
    pub laws: Vec<Option<HingeLaw>>,
    /// A name per point, `B.hinge.points[2]`.
    pub names: Vec<String>,
}

impl HingeSet {
    /// Number of attachment points P.
    pub fn len(&self) -> usize {
        self.stiffness.len()
    }

    /// True with no attachment point (a single plate).
    pub fn is_empty(&self) -> bool {
        self.stiffness.is_empty()
    }

    /// True when some point has a nonlinear law.
    pub fn is_nonlinear(&self) -> bool {
        self.laws.iter().any(Option::is_some)
    }

    /// θ = D ν [rad] into `theta` (P).
    pub fn rotations(&self, nu: &[f64], theta: &mut [f64]) {
        for (j, t) in theta.iter_mut().enumerate() {
            *t = (0..nu.len()).map(|m| self.rotation[(j, m)] * nu[m]).sum();
        }
    }

    /// The spring moment M_j(θ_j) [N m] of point j.
    pub fn moment(&self, j: usize, theta: f64) -> f64 {
        match &self.laws[j] {
            Some(law) => law.moment(self.stiffness[j], theta),
            None => self.stiffness[j] * theta,
        }
    }
}

impl ModalForce for HingeSet {
    fn force(&self, nu: &[f64], f: &mut [f64]) {
        f.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.len() {
            let Some(law) = &self.laws[j] else { continue };
            let theta: f64 = (0..nu.len()).map(|m| self.rotation[(j, m)] * nu[m]).sum();
            let k = self.stiffness[j];
            let m = law.moment(k, theta) - k * theta;
            for (r, o) in f.iter_mut().enumerate() {
                *o -= self.rotation[(j, r)] * m;
            }
        }
    }

    /// `∂f/∂ν = −Dᵀ diag(M_j'(θ_j) − K_j) D`.
    fn jacobian(&self, nu: &[f64], jac: &mut Mat<f64>) {
        let R = nu.len();
        jac.fill(0.0);
        for j in 0..self.len() {
            let Some(law) = &self.laws[j] else { continue };
            let theta: f64 = (0..R).map(|m| self.rotation[(j, m)] * nu[m]).sum();
            let k = self.stiffness[j];
            let d = law.tangent(k, theta) - k;
            if d == 0.0 {
                continue;
            }
            for a in 0..R {
                for b in 0..R {
                    jac[(a, b)] -= self.rotation[(j, a)] * d * self.rotation[(j, b)];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(law: Option<HingeLaw>) -> HingeSet {
        HingeSet {
            rotation: Mat::from_fn(2, 3, |j, m| 0.1 * (j as f64 + 1.0) - 0.05 * m as f64),
            stiffness: vec![0.18, 0.18],
            laws: vec![law, None],
            names: vec!["B.hinge.points[0]".into(), "B.hinge.points[1]".into()],
        }
    }

    /// No law: no force. A law: the force is minus the gradient of the
    /// nonlinear part of the potential, its Jacobian the derivative of the
    /// force (central differences).
    #[test]
    fn force_is_the_gradient_of_the_nonlinear_potential() {
        let nu = [0.3, -0.2, 0.5];
        let mut f = [1.0; 3];
        set(None).force(&nu, &mut f);
        assert_eq!(f, [0.0; 3]);
        let law = HingeLaw::Cubic {
            k3: 30.0,
            preload: 0.01,
        };
        let s = set(Some(law));
        s.force(&nu, &mut f);
        // Nonlinear potential of point 0: ∫ (M(θ) − Kθ) dθ.
        let energy = |nu: &[f64]| {
            let mut th = [0.0; 2];
            s.rotations(nu, &mut th);
            let (k, p) = (0.18, 0.01);
            let phi = th[0] - p;
            0.5 * k * phi * phi + 30.0 * phi.powi(4) / 4.0 - 0.5 * k * th[0] * th[0]
        };
        let mut jac = Mat::<f64>::zeros(3, 3);
        s.jacobian(&nu, &mut jac);
        for m in 0..3 {
            let h = 1e-6;
            let (mut a, mut b) = (nu, nu);
            a[m] += h;
            b[m] -= h;
            let (mut fa, mut fb) = ([0.0; 3], [0.0; 3]);
            s.force(&a, &mut fa);
            s.force(&b, &mut fb);
            for i in 0..3 {
                let fd = (fa[i] - fb[i]) / (2.0 * h);
                assert!(
                    (fd - jac[(i, m)]).abs() < 1e-7,
                    "∂f{i}/∂ν{m}: {fd} vs {}",
                    jac[(i, m)]
                );
            }
        }
        for m in 0..3 {
            let h = 1e-6;
            let (mut a, mut b) = (nu, nu);
            a[m] += h;
            b[m] -= h;
            let fd = -(energy(&a) - energy(&b)) / (2.0 * h);
            assert!((fd - f[m]).abs() < 1e-8, "mode {m}: {fd} vs {}", f[m]);
        }
    }
}
