//! Natural modes of one component and their evaluation anywhere on it.
//!
//! [`plate_modes`] solves `K φ = ω² M φ` for the lowest modes, normalised to
//! unit modal mass `φᵀ M φ = 1` (the paper's convention for the component
//! modes entering Eqs. 3–10). A free plate first gets its three rigid-body
//! modes analytically — heave `w = 1`, pitch `w = ζ` (`θζ = 1`), roll `w = η`
//! (`θη = 1`), M-orthonormalised by Gram–Schmidt in that order (so the pitch
//! and roll modes are about the mass centre) — labelled rigid with ω = 0; the
//! elastic modes are computed M-orthogonal to them. Each elastic mode's sign
//! is fixed so that its largest |w| nodal value is positive.
//!
//! Shapes between nodes use the element's cubic ACM deflection field (the
//! same one that defines the consistent mass, see [`super::element`]).
//!
//! A component can instead take its modes from a file
//! ([`super::external`]); [`PlateModes::source`] says which
//! ([`ModeSource`]), and evaluation dispatches on it: the plate FE and
//! files on foldwing's own mesh use the exact element field above, other
//! external modes their surface splines.

use std::sync::Arc;

use crate::error::{Error, Result};

use super::assembly::{DofMap, assemble};
use super::attachment::{
    Field, LinearFunctional, ModeKind, inplane_rigid_modes, residual_attachment_modes,
};
use super::eigen::{LanczosParams, lowest_eigenpairs, relative_residual, spmv};
use super::element::{NDOF, acm_shape};
use super::external::ExternalSource;
use super::mesh::PlateMesh;
use super::{PlateSpec, Support};

/// A mode shape and its slopes at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeValue {
    /// Deflection w [m per √kg of modal mass, i.e. for unit modal mass].
    pub w: f64,
    /// Slope ∂w/∂ζ [1/√kg].
    pub dw_dzeta: f64,
    /// Slope ∂w/∂η [1/√kg].
    pub dw_deta: f64,
}

/// All modes evaluated at a set of points: `w[mode][point]` etc.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeField {
    /// Deflection per mode and point [m/√kg].
    pub w: Vec<Vec<f64>>,
    /// ∂w/∂ζ per mode and point [1/√kg].
    pub dw_dzeta: Vec<Vec<f64>>,
    /// ∂w/∂η per mode and point [1/√kg].
    pub dw_deta: Vec<Vec<f64>>,
}

/// Where a component's modes come from, and so how they are evaluated
/// between the mesh nodes.
#[derive(Debug, Clone)]
pub enum ModeSource {
    /// foldwing's plate FE ([`component_basis`]): the element's cubic field.
    PlateFe,
    /// A mode file ([`super::external::external_modes`]): its surface
    /// splines, or the element field when the file is on foldwing's mesh.
    External(Arc<ExternalSource>),
}

/// Natural modes of one plate component, ascending in frequency.
#[derive(Debug, Clone)]
pub struct PlateModes {
    /// The plate.
    pub spec: PlateSpec,
    /// Its mesh.
    pub mesh: PlateMesh,
    /// Nodal dof ↔ equation map of the assembled matrices.
    pub dofs: DofMap,
    /// Natural circular frequencies ω [rad/s]; 0 for rigid modes.
    pub omega: Vec<f64>,
    /// True for the analytic rigid-body modes of a free plate (bending and,
    /// when present, in-plane).
    pub rigid: Vec<bool>,
    /// What each basis vector is: rigid, in-plane rigid, elastic natural
    /// mode or residual-flexibility attachment mode
    /// ([`super::attachment`]). Order: rigid, in-plane rigid, elastic,
    /// attachment.
    pub kind: Vec<ModeKind>,
    /// In-plane rigid motion of each mode, `(a, b, ψ)` of
    /// `u_ζ = a − ψ η`, `u_η = b + ψ ζ` [m/√kg, m/√kg, rad/√kg]; zero for
    /// every bending mode (the plates are in-plane rigid).
    pub inplane: Vec<[f64; 3]>,
    /// Mode shapes as full nodal vectors, `shapes[mode][3·node + k]`
    /// (k = 0: w, 1: ∂w/∂ζ, 2: ∂w/∂η; zeros at clamped dofs), unit modal mass.
    pub shapes: Vec<Vec<f64>>,
    /// Relative residuals ‖Kφ − ω²Mφ‖₂ / ‖Kφ‖₂ (0 for rigid modes) [-];
    /// attachment modes are Ritz vectors, not eigenvectors of the plate, and
    /// their residual is not small. 0 for external modes (not known).
    pub residuals: Vec<f64>,
    /// The plate FE, or a mode file (how [`PlateModes::evaluate`] and
    /// friends evaluate between nodes). For external modes `shapes` holds
    /// the modes at the mesh nodes (exact for `plate_mesh` files, the
    /// spline's values otherwise) and `dofs` counts the file's grid dofs.
    pub source: ModeSource,
}

impl PlateModes {
    /// Number of modes.
    pub fn n_modes(&self) -> usize {
        self.omega.len()
    }

    /// Natural frequencies f = ω / 2π [Hz].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// The same plate FE basis for the homogeneous plate `spec`, which
    /// differs from `self.spec` at most in Young's modulus and density,
    /// without a new eigensolution; `None` for external modes or a `spec`
    /// that differs in anything else.
    ///
    /// Exact scaling: K = E K̂, M = ρ M̂ (K̂, M̂ of the geometry, thickness
    /// and ν alone), so with a = E′/E, b = ρ′/ρ every eigenpair of
    /// K φ = ω² M φ maps to ω′ = ω √(a / b), φ′ = φ / √b (unit modal mass
    /// again). The residual-flexibility attachment vectors are Ritz vectors
    /// of the same span (ψ = G_res f scales by 1/a, the span is unchanged),
    /// so their Ritz frequencies and mass-normalised shapes map the same
    /// way, as do the mass-normalised in-plane rigid modes (ω = 0). The
    /// relative residuals are unchanged. Equal to a new solve up to the
    /// eigensolver tolerance (its shift depends on E/ρ, [`super::eigen`]).
    pub fn rescaled_material(&self, spec: &PlateSpec) -> Option<PlateModes> {
        if !matches!(self.source, ModeSource::PlateFe) {
            return None;
        }
        let same_geometry = PlateSpec {
            youngs_modulus: self.spec.youngs_modulus,
            density: self.spec.density,
            ..spec.clone()
        };
        if same_geometry != self.spec {
            return None;
        }
        let a = spec.youngs_modulus / self.spec.youngs_modulus;
        let b = spec.density / self.spec.density;
        if !(a.is_finite() && a > 0.0 && b.is_finite() && b > 0.0) {
            return None;
        }
        let (w, s) = ((a / b).sqrt(), 1.0 / b.sqrt());
        let mut m = self.clone();
        m.spec = spec.clone();
        m.omega.iter_mut().for_each(|x| *x *= w);
        m.shapes
            .iter_mut()
            .flat_map(|v| v.iter_mut())
            .for_each(|x| *x *= s);
        m.inplane
            .iter_mut()
            .flat_map(|v| v.iter_mut())
            .for_each(|x| *x *= s);
        Some(m)
    }

    /// The surface splines of external modes evaluated at a point, or
    /// `None` when the modes are evaluated by the element field.
    fn spline_at(&self, zeta: f64, eta: f64) -> Option<Vec<[f64; 3]>> {
        match &self.source {
            ModeSource::PlateFe => None,
            ModeSource::External(s) => s.spline_values(zeta, eta),
        }
    }

    /// The external source, when the modes come from a file.
    pub fn external(&self) -> Option<&ExternalSource> {
        match &self.source {
            ModeSource::PlateFe => None,
            ModeSource::External(s) => Some(s),
        }
    }

    fn check_mode(&self, mode: usize) -> Result<()> {
        if mode < self.n_modes() {
            Ok(())
        } else {
            Err(Error::input(
                "mode",
                format!("mode {mode} asked, {} computed", self.n_modes()),
            ))
        }
    }

    /// Element and shape functions (N, ∂N/∂ζ, ∂N/∂η) at a point.
    fn shape_at(&self, zeta: f64, eta: f64) -> Result<(usize, [[f64; NDOF]; 3])> {
        let (e, nat) = self.mesh.locate(zeta, eta)?;
        let xy = self.mesh.element_coords(e);
        let (n, gx, gy) = acm_shape(&xy, nat[0], nat[1]);
        Ok((e, [n, gx, gy]))
    }

    fn combine(&self, mode: usize, e: usize, N: &[[f64; NDOF]; 3]) -> ModeValue {
        let conn = self.mesh.elements[e];
        let phi = &self.shapes[mode];
        let mut v = [0.0; 3];
        for a in 0..NDOF {
            let d = phi[3 * conn[a / 3] + a % 3];
            for c in 0..3 {
                v[c] += N[c][a] * d;
            }
        }
        ModeValue {
            w: v[0],
            dw_dzeta: v[1],
            dw_deta: v[2],
        }
    }

    /// Mode `mode` at the point (ζ, η) [m] of the component plane.
    ///
    /// Errors: [`Error::Input`] for an unknown mode (`"mode"`) or a point
    /// outside the planform (`"point"`; points within a relative 1e-9 of the
    /// boundary are accepted).
    pub fn evaluate(&self, mode: usize, zeta: f64, eta: f64) -> Result<ModeValue> {
        self.check_mode(mode)?;
        let (e, N) = self.shape_at(zeta, eta)?;
        if let Some(v) = self.spline_at(zeta, eta) {
            return Ok(value_of(v[mode]));
        }
        Ok(self.combine(mode, e, &N))
    }

    /// The in-plane rigid displacement `[u_ζ, u_η, ψ]` of mode `mode` at
    /// (ζ, η) [m/√kg, m/√kg, rad/√kg] (zero for bending modes).
    pub fn inplane_at(&self, mode: usize, zeta: f64, eta: f64) -> [f64; 3] {
        let [a, b, psi] = self.inplane[mode];
        [a - psi * eta, b + psi * zeta, psi]
    }

    /// The value of a linear functional on every mode, `ℓ(φ_i)` (one entry
    /// per mode).
    ///
    /// Errors: [`Error::Input`] (`"point"`) for a term off the planform.
    pub fn functional_values(&self, f: &LinearFunctional) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_modes()];
        for t in &f.terms {
            let [z, e] = t.point;
            if t.field.is_bending() {
                let (el, N) = self.shape_at(z, e)?;
                let spline = self.spline_at(z, e);
                for (m, o) in out.iter_mut().enumerate() {
                    let v = match &spline {
                        Some(s) => value_of(s[m]),
                        None => self.combine(m, el, &N),
                    };
                    *o += t.weight
                        * match t.field {
                            Field::W => v.w,
                            Field::DwDzeta => v.dw_dzeta,
                            _ => v.dw_deta,
                        };
                }
            } else {
                for (m, o) in out.iter_mut().enumerate() {
                    let u = self.inplane_at(m, z, e);
                    *o += t.weight
                        * match t.field {
                            Field::UZeta => u[0],
                            Field::UEta => u[1],
                            _ => u[2],
                        };
                }
            }
        }
        Ok(out)
    }

    /// Every mode at every point `(ζ, η)` [m]; each point is located once.
    pub fn evaluate_many(&self, points: &[[f64; 2]]) -> Result<ModeField> {
        let nm = self.n_modes();
        let mut out = ModeField {
            w: vec![Vec::with_capacity(points.len()); nm],
            dw_dzeta: vec![Vec::with_capacity(points.len()); nm],
            dw_deta: vec![Vec::with_capacity(points.len()); nm],
        };
        for (k, p) in points.iter().enumerate() {
            let (e, N) = self.shape_at(p[0], p[1]).map_err(|err| match err {
                Error::Input { reason, .. } => Error::input(format!("points[{k}]"), reason),
                other => other,
            })?;
            let spline = self.spline_at(p[0], p[1]);
            for m in 0..nm {
                let v = match &spline {
                    Some(s) => value_of(s[m]),
                    None => self.combine(m, e, &N),
                };
                out.w[m].push(v.w);
                out.dw_dzeta[m].push(v.dw_dzeta);
                out.dw_deta[m].push(v.dw_deta);
            }
        }
        Ok(out)
    }
}

/// A [`ModeValue`] from `[w, ∂w/∂ζ, ∂w/∂η]`.
fn value_of(v: [f64; 3]) -> ModeValue {
    ModeValue {
        w: v[0],
        dw_dzeta: v[1],
        dw_deta: v[2],
    }
}

/// The three rigid-body modes of a free plate as full nodal vectors, not
/// normalised: heave (w = 1), pitch (w = ζ), roll (w = η).
pub fn rigid_body_fields(mesh: &PlateMesh) -> [Vec<f64>; 3] {
    let n = 3 * mesh.n_nodes();
    let mut heave = vec![0.0; n];
    let mut pitch = vec![0.0; n];
    let mut roll = vec![0.0; n];
    for (k, p) in mesh.nodes.iter().enumerate() {
        heave[3 * k] = 1.0;
        pitch[3 * k] = p[0];
        pitch[3 * k + 1] = 1.0;
        roll[3 * k] = p[1];
        roll[3 * k + 2] = 1.0;
    }
    [heave, pitch, roll]
}

/// Default shift σ = −D / (ρh L⁴), L = max(span, root chord) [rad²/s²].
pub fn default_shift(spec: &PlateSpec) -> f64 {
    let L = spec.span.max(spec.root_chord).max(spec.tip_chord);
    -spec.flexural_rigidity() / (spec.areal_density() * L.powi(4))
}

/// Natural modes of a plate: for a [`Support::Free`] plate the 3 rigid-body
/// modes then `n_elastic` elastic modes, for [`Support::Clamped`] `n_elastic`
/// elastic modes; ascending in frequency, unit modal mass.
///
/// Errors: [`Error::Input`] for an invalid spec (path = field name) or too
/// many modes (`"n_elastic"`); [`Error::Singular`], [`Error::NoConvergence`]
/// from the eigensolver.
pub fn plate_modes(
    spec: &PlateSpec,
    n_elastic: usize,
    params: &LanczosParams,
) -> Result<PlateModes> {
    component_basis(spec, n_elastic, &BasisOptions::default(), params)
}

/// What a component basis holds beyond the natural modes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BasisOptions {
    /// Add the three in-plane rigid modes of a free plate (3-D hinge
    /// kinematics); ignored for a clamped plate.
    pub inplane_rigid: bool,
    /// Interface functionals whose residual-flexibility attachment modes
    /// augment the basis ([`super::attachment`]); empty: free-interface
    /// modes only (the paper). Functionals without bending terms are skipped.
    pub attachments: Vec<LinearFunctional>,
}

/// The component basis of a plate: [`plate_modes`] (rigid-body modes, then
/// `n_elastic` elastic modes), then the in-plane rigid modes and the
/// re-orthonormalised residual-flexibility attachment modes asked for in
/// `options`, all with unit modal mass and mutually K- and M-orthogonal.
/// With default options it is exactly [`plate_modes`].
///
/// Errors: as [`plate_modes`]; [`Error::Input`] (`"attachments[i]"`) for an
/// interface point off the planform.
pub fn component_basis(
    spec: &PlateSpec,
    n_elastic: usize,
    options: &BasisOptions,
    params: &LanczosParams,
) -> Result<PlateModes> {
    let sys = assemble(spec)?;
    let n = sys.dofs.n_equations;
    let mut Mx = vec![0.0; n];

    // Rigid-body modes, M-orthonormalised (modified Gram–Schmidt, twice).
    let mut rigid_eq: Vec<Vec<f64>> = Vec::new();
    if spec.support == Support::Free {
        for field in rigid_body_fields(&sys.mesh) {
            let mut r = sys.dofs.restrict(&field);
            for _ in 0..2 {
                for q in &rigid_eq {
                    spmv(sys.M.as_ref(), q, &mut Mx);
                    let c: f64 = Mx.iter().zip(&r).map(|(a, b)| a * b).sum();
                    r.iter_mut().zip(q).for_each(|(v, qv)| *v -= c * qv);
                }
            }
            spmv(sys.M.as_ref(), &r, &mut Mx);
            let m: f64 = Mx.iter().zip(&r).map(|(a, b)| a * b).sum();
            if !(m.is_finite() && m > 0.0) {
                return Err(Error::Singular {
                    what: "mass matrix on the rigid-body modes".into(),
                });
            }
            let s = m.sqrt();
            r.iter_mut().for_each(|v| *v /= s);
            rigid_eq.push(r);
        }
    }

    let sigma = params.shift.unwrap_or_else(|| default_shift(spec));
    let sol = lowest_eigenpairs(
        sys.K.as_ref(),
        sys.M.as_ref(),
        &rigid_eq,
        n_elastic,
        sigma,
        params,
    )
    .map_err(|e| match e {
        Error::Input { path, reason } if path == "n_modes" => Error::input("n_elastic", reason),
        other => other,
    })?;

    let mut omega = Vec::new();
    let mut rigid = Vec::new();
    let mut kind = Vec::new();
    let mut shapes = Vec::new();
    let mut residuals = Vec::new();
    for r in &rigid_eq {
        omega.push(0.0);
        rigid.push(true);
        kind.push(ModeKind::Rigid);
        shapes.push(sys.dofs.expand(r));
        residuals.push(0.0);
    }
    let mut inplane = vec![[0.0; 3]; rigid_eq.len()];
    if options.inplane_rigid && spec.support == Support::Free {
        for c in inplane_rigid_modes(&sys.mesh, spec.areal_density()) {
            omega.push(0.0);
            rigid.push(true);
            kind.push(ModeKind::InPlaneRigid);
            shapes.push(vec![0.0; sys.dofs.n_dofs()]);
            residuals.push(0.0);
            inplane.push(c);
        }
    }
    for ((lam, v), res) in sol.lambda.iter().zip(&sol.vectors).zip(&sol.residuals) {
        if !(lam.is_finite() && *lam > 0.0) {
            return Err(Error::Numerical {
                what: format!("non-positive elastic eigenvalue ω² = {lam:e}"),
            });
        }
        omega.push(lam.sqrt());
        rigid.push(false);
        kind.push(ModeKind::Elastic);
        shapes.push(signed_full(&sys.dofs, v));
        residuals.push(*res);
        inplane.push([0.0; 3]);
    }

    let mut loads = Vec::new();
    for (i, f) in options.attachments.iter().enumerate() {
        if !f.has_bending() {
            continue;
        }
        let full = f.nodal_vector(&sys.mesh).map_err(|e| match e {
            Error::Input { reason, .. } => Error::input(format!("attachments[{i}]"), reason),
            other => other,
        })?;
        loads.push(sys.dofs.restrict(&full));
    }
    if !loads.is_empty() {
        let kept: Vec<(f64, &[f64])> = sol
            .lambda
            .iter()
            .zip(&sol.vectors)
            .map(|(l, v)| (*l, v.as_slice()))
            .collect();
        let att = residual_attachment_modes(&sys, &rigid_eq, &kept, &loads)?;
        let mut Kx = vec![0.0; sys.dofs.n_equations];
        let mut Mx = vec![0.0; sys.dofs.n_equations];
        for (lam, v) in att {
            let r = relative_residual(sys.K.as_ref(), sys.M.as_ref(), lam, &v, &mut Kx, &mut Mx);
            omega.push(lam.sqrt());
            rigid.push(false);
            kind.push(ModeKind::Attachment);
            shapes.push(signed_full(&sys.dofs, &v));
            residuals.push(r);
            inplane.push([0.0; 3]);
        }
    }
    Ok(PlateModes {
        spec: spec.clone(),
        mesh: sys.mesh,
        dofs: sys.dofs,
        omega,
        rigid,
        kind,
        inplane,
        shapes,
        residuals,
        source: ModeSource::PlateFe,
    })
}

/// Full nodal vector of an equation vector, its sign fixed so that the
/// largest |w| (first within a relative 1e-6) is positive.
fn signed_full(dofs: &DofMap, v: &[f64]) -> Vec<f64> {
    let mut full = dofs.expand(v);
    let wmax = full.iter().step_by(3).fold(0.0f64, |a, w| a.max(w.abs()));
    if let Some(w) = full
        .iter()
        .step_by(3)
        .find(|w| w.abs() >= (1.0 - 1e-6) * wmax)
        && *w < 0.0
    {
        full.iter_mut().for_each(|x| *x = -*x);
    }
    full
}
