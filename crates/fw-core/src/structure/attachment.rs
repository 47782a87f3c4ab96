//! Residual-flexibility attachment modes and in-plane rigid-body modes: the
//! converged component basis of the coupling stage.
//!
//! # Interface functionals
//! A hinge acts on a component only through a few linear functionals of its
//! displacement field, [`LinearFunctional`]: the deflection w at a tie
//! point, a slope at a point, the pad-averaged rotation
//! `(1/b) ∫_pad ∂w/∂η dζ` (a Gauss rule, i.e. a weighted sum of point
//! slopes), or an in-plane rigid displacement. The structure stage knows
//! nothing of hinges: it turns each bending functional `ℓ` into its nodal
//! load vector `f` (the Riesz representer, `ℓ(u) = fᵀ u` through the
//! element's cubic ACM field, [`super::element::acm_shape`]).
//!
//! # Residual flexibility (MacNeal 1971; Rubin 1975; Craig & Chang 1977)
//! For each interface load f the attachment mode is the *residual*
//! static response
//!
//! ```text
//!   ψ = G_res f,   G_res = G_el − Σ_kept φ_i φ_iᵀ / ω_i²,
//! ```
//!
//! with G_el the elastic flexibility. Clamped component: `G_el = K⁻¹`.
//! Free-free component (inertia relief): the load is first made
//! self-equilibrated, `p = (I − M Φ_r Φ_rᵀ) f` (Φ_r the M-orthonormal
//! rigid-body modes), `K x = p` is solved with the w of three non-collinear
//! nodes held at zero (a statically determinate support: the reactions
//! vanish because p is in equilibrium), and the rigid part is removed,
//! `G_el f = (I − Φ_r Φ_rᵀ M) x`. Then ψ is M- and K-orthogonal to every kept
//! mode (φ_iᵀ K ψ = φ_iᵀ p − φ_iᵀ f = 0), so appending the ψ leaves the kept
//! modes exact.
//!
//! # Re-orthonormalisation
//! The ψ are not modes. A Rayleigh–Ritz step in their span, `K_ψ y = λ M_ψ y`
//! (`K_ψ = Ψᵀ K Ψ`, `M_ψ = Ψᵀ M Ψ`, nearly dependent directions of `M_ψ`
//! below 1e-10 of its largest eigenvalue dropped), gives mass-normalised
//! vectors `Ψ y` with Ritz frequencies `ω = √λ`, K- and M-orthogonal to each
//! other and to the kept modes. Downstream the augmented basis therefore
//! looks like any set of mass-normalised component modes: unit modal mass
//! and diagonal modal stiffness ω² (Eqs. 4–5 unchanged). By min–max their
//! Ritz frequencies lie above the highest kept elastic frequency.
//!
//! # In-plane rigid-body modes
//! The plates are in-plane rigid (a Kirchhoff plate in bending has no
//! membrane dofs; the membrane frequencies of the duke plates are orders
//! above the bending ones). A free component used with 3-D hinge kinematics
//! gets the three in-plane rigid motions — translation along ζ, along η and
//! rotation ψ about the normal ξ through the centroid — with exact in-plane
//! mass `ρh ∫ (u_ζ² + u_η²) dA`, M-orthonormalised, ω = 0. Their field is
//! `u_ζ = a − ψ η`, `u_η = b + ψ ζ` [m/√kg] with the per-mode coefficients
//! `(a, b, ψ)` of [`super::PlateModes::inplane`]; they carry no w.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, MatMut, Side};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::assembly::PlateSystem;
use super::eigen::spmv;
use super::element::{NDOF, acm_shape};
use super::mesh::{PlateMesh, bilinear_map};

/// Which field a functional term reads at its point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Field {
    /// Deflection w along +ξ [m].
    W,
    /// Slope ∂w/∂ζ [-] (minus the right-hand rotation about +η).
    DwDzeta,
    /// Slope ∂w/∂η [-] (the right-hand rotation about +ζ, the hinge axis).
    DwDeta,
    /// In-plane rigid displacement along ζ, `a − ψ η` [m].
    UZeta,
    /// In-plane rigid displacement along η, `b + ψ ζ` [m].
    UEta,
    /// In-plane rigid rotation about +ξ, ψ [rad].
    Psi,
}

impl Field {
    /// True for the bending fields (w and its slopes), which have nodal loads.
    pub fn is_bending(self) -> bool {
        matches!(self, Field::W | Field::DwDzeta | Field::DwDeta)
    }
}

/// One term `weight · field(point)` of a [`LinearFunctional`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunctionalTerm {
    /// Point (ζ, η) in the component frame [m].
    pub point: [f64; 2],
    /// The field read there.
    pub field: Field,
    /// Weight [-] (e.g. a Gauss weight over the pad width).
    pub weight: f64,
}

/// A linear functional of a component's displacement field: `Σ wₜ fieldₜ(pₜ)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinearFunctional {
    /// Its terms.
    pub terms: Vec<FunctionalTerm>,
}

impl LinearFunctional {
    /// A single point value `field(point)`.
    pub fn point(point: [f64; 2], field: Field) -> Self {
        LinearFunctional {
            terms: vec![FunctionalTerm {
                point,
                field,
                weight: 1.0,
            }],
        }
    }

    /// True when some term reads a bending field (then it has a nodal load).
    pub fn has_bending(&self) -> bool {
        self.terms.iter().any(|t| t.field.is_bending())
    }

    /// The nodal load vector f (full nodal numbering, `3·node + k`) with
    /// `ℓ(u) = fᵀ u` for every bending field u of the mesh; in-plane terms
    /// contribute nothing.
    ///
    /// Errors: [`Error::Input`] (`"point"`) for a point off the planform.
    pub fn nodal_vector(&self, mesh: &PlateMesh) -> Result<Vec<f64>> {
        let mut f = vec![0.0; 3 * mesh.n_nodes()];
        for t in self.terms.iter().filter(|t| t.field.is_bending()) {
            let (e, nat) = mesh.locate(t.point[0], t.point[1])?;
            let xy = mesh.element_coords(e);
            let (n, gx, gy) = acm_shape(&xy, nat[0], nat[1]);
            let row = match t.field {
                Field::W => n,
                Field::DwDzeta => gx,
                _ => gy,
            };
            let conn = mesh.elements[e];
            for a in 0..NDOF {
                f[3 * conn[a / 3] + a % 3] += t.weight * row[a];
            }
        }
        Ok(f)
    }
}

/// The kind of a component basis vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// Rigid-body bending motion of a free plate (heave, pitch, roll), ω = 0.
    Rigid,
    /// In-plane rigid motion of a free plate (ζ, η translation, rotation about ξ), ω = 0.
    InPlaneRigid,
    /// A natural (free-interface) elastic mode.
    Elastic,
    /// A re-orthonormalised residual-flexibility attachment mode (Ritz frequency).
    Attachment,
}

/// Area integrals of the planform: `[A, ∫ζ, ∫η, ∫ζ², ∫η²]` [m², m³, m³, m⁴, m⁴]
/// (2 × 2 Gauss per element: exact for these integrands on bilinear quads).
pub fn area_moments(mesh: &PlateMesh) -> [f64; 5] {
    const G: f64 = 0.577_350_269_189_625_8;
    let mut s = [0.0; 5];
    for e in 0..mesh.elements.len() {
        let xy = mesh.element_coords(e);
        for xi in [-G, G] {
            for et in [-G, G] {
                let (p, _, det) = bilinear_map(&xy, xi, et);
                s[0] += det;
                s[1] += det * p[0];
                s[2] += det * p[1];
                s[3] += det * p[0] * p[0];
                s[4] += det * p[1] * p[1];
            }
        }
    }
    s
}

/// The three M-orthonormal in-plane rigid modes of a plate of areal density
/// `rho_h` [kg/m²] as coefficients `(a, b, ψ)` of `u_ζ = a − ψη`,
/// `u_η = b + ψζ`: ζ-translation, η-translation, rotation about the centroid.
pub fn inplane_rigid_modes(mesh: &PlateMesh, rho_h: f64) -> [[f64; 3]; 3] {
    let [A, Sz, Se, Izz, Iee] = area_moments(mesh);
    let (zc, ec) = (Sz / A, Se / A);
    let m = rho_h * A;
    // Polar moment about the centroid.
    let J = rho_h * ((Izz - A * zc * zc) + (Iee - A * ec * ec));
    let t = 1.0 / m.sqrt();
    let r = 1.0 / J.sqrt();
    [[t, 0.0, 0.0], [0.0, t, 0.0], [r * ec, -r * zc, r]]
}

/// Equations held at zero for the inertia-relief solve of a free plate: the
/// w of three non-collinear corner nodes (inboard LE, inboard TE, outboard LE).
fn pinned_equations(sys: &PlateSystem) -> Vec<usize> {
    let m = &sys.mesh;
    [
        m.node_index(0, 0),
        m.node_index(m.n_chord, 0),
        m.node_index(0, m.n_span),
    ]
    .iter()
    .filter_map(|&node| sys.dofs.equation[3 * node])
    .collect()
}

/// Sparse Cholesky of K with the `pinned` equations replaced by identity rows.
fn factor_stiffness(sys: &PlateSystem, pinned: &[usize]) -> Result<Llt<usize, f64>> {
    let n = sys.dofs.n_equations;
    let mut is_pinned = vec![false; n];
    pinned.iter().for_each(|&p| is_pinned[p] = true);
    let K = sys.K.as_ref();
    let sym = K.symbolic();
    let mut trip = Vec::with_capacity(K.compute_nnz() / 2 + n);
    for j in 0..n {
        if is_pinned[j] {
            trip.push(Triplet::new(j, j, 1.0));
            continue;
        }
        for (&i, &v) in sym.row_idx_of_col_raw(j).iter().zip(K.val_of_col(j)) {
            if i >= j && !is_pinned[i] {
                trip.push(Triplet::new(i, j, v));
            }
        }
    }
    let A = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip).map_err(|e| {
        Error::Numerical {
            what: format!("building the stiffness for the attachment modes: {e:?}"),
        }
    })?;
    let singular = |e: String| Error::Singular {
        what: format!("Cholesky of the (supported) plate stiffness for the attachment modes: {e}"),
    };
    let symbolic =
        SymbolicLlt::try_new(A.symbolic(), Side::Lower).map_err(|e| singular(format!("{e:?}")))?;
    Llt::try_new_with_symbolic(symbolic, A.as_ref(), Side::Lower)
        .map_err(|e| singular(format!("{e:?}")))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(v, a)| *v += alpha * a);
}

/// Residual-flexibility attachment modes, re-orthonormalised (module doc).
///
/// `rigid`: the M-orthonormal rigid-body modes (equation numbering; empty
/// for a clamped plate); `kept`: the kept elastic eigenpairs `(λ = ω², φ)`,
/// M-normalised; `loads`: the interface load vectors (equation numbering).
/// Returns `(λ, vector)` pairs, ascending in λ, unit modal mass; dependent
/// loads (e.g. two tie points closer than the mesh resolves) yield fewer
/// vectors than loads.
///
/// Errors: [`Error::Singular`] if the supported stiffness cannot be
/// factored; [`Error::Numerical`] if the reduced eigenproblem fails.
pub fn residual_attachment_modes(
    sys: &PlateSystem,
    rigid: &[Vec<f64>],
    kept: &[(f64, &[f64])],
    loads: &[Vec<f64>],
) -> Result<Vec<(f64, Vec<f64>)>> {
    let n = sys.dofs.n_equations;
    if loads.is_empty() || n == 0 {
        return Ok(Vec::new());
    }
    let pinned = if rigid.is_empty() {
        Vec::new()
    } else {
        pinned_equations(sys)
    };
    let llt = factor_stiffness(sys, &pinned)?;
    let M = sys.M.as_ref();
    let K = sys.K.as_ref();
    let Mr: Vec<Vec<f64>> = rigid
        .iter()
        .map(|r| {
            let mut y = vec![0.0; n];
            spmv(M, r, &mut y);
            y
        })
        .collect();
    let Mk: Vec<Vec<f64>> = kept
        .iter()
        .map(|(_, phi)| {
            let mut y = vec![0.0; n];
            spmv(M, phi, &mut y);
            y
        })
        .collect();
    let mut Mx = vec![0.0; n];
    let mut psi: Vec<Vec<f64>> = Vec::with_capacity(loads.len());
    for f in loads {
        // Inertia relief: p = f − M Φ_r Φ_rᵀ f.
        let mut p = f.clone();
        for (r, mr) in rigid.iter().zip(&Mr) {
            axpy(-dot(r, f), mr, &mut p);
        }
        pinned.iter().for_each(|&i| p[i] = 0.0);
        let mut x = p;
        llt.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        // Remove the rigid part: x ← x − Φ_r Φ_rᵀ M x.
        for (r, mr) in rigid.iter().zip(&Mr) {
            axpy(-dot(mr, &x), r, &mut x);
        }
        // Residual flexibility: subtract the kept modes' static part.
        for (lam, phi) in kept {
            axpy(-dot(phi, f) / lam, phi, &mut x);
        }
        // Clean-up: M-orthogonal to rigid and kept modes (round-off only).
        for _ in 0..2 {
            for (r, mr) in rigid.iter().zip(&Mr) {
                axpy(-dot(mr, &x), r, &mut x);
            }
            for ((_, phi), mk) in kept.iter().zip(&Mk) {
                axpy(-dot(mk, &x), phi, &mut x);
            }
        }
        spmv(M, &x, &mut Mx);
        let m = dot(&Mx, &x);
        if m.is_finite() && m > 0.0 {
            let s = m.sqrt();
            x.iter_mut().for_each(|v| *v /= s);
            psi.push(x);
        }
    }
    let k = psi.len();
    if k == 0 {
        return Ok(Vec::new());
    }
    let MP: Vec<Vec<f64>> = psi
        .iter()
        .map(|v| {
            let mut y = vec![0.0; n];
            spmv(M, v, &mut y);
            y
        })
        .collect();
    let KP: Vec<Vec<f64>> = psi
        .iter()
        .map(|v| {
            let mut y = vec![0.0; n];
            spmv(K, v, &mut y);
            y
        })
        .collect();
    // Symmetrised Gram matrices ½ (ψᵢᵀ A ψⱼ + ψⱼᵀ A ψᵢ), each product ψᵢᵀ(Aψⱼ)
    // formed once.
    let gram = |AP: &[Vec<f64>]| {
        let G = Mat::<f64>::from_fn(k, k, |i, j| dot(&psi[i], &AP[j]));
        Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (G[(i, j)] + G[(j, i)]))
    };
    let Mpsi = gram(&MP);
    let Kpsi = gram(&KP);
    let num = |e: String| Error::Numerical {
        what: format!("attachment-mode re-orthonormalisation: {e}"),
    };
    let em = Mpsi
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| num(format!("{e:?}")))?;
    let s = em.S().column_vector();
    let smax = (0..k).map(|i| s[i]).fold(0.0f64, f64::max);
    let keep: Vec<usize> = (0..k).filter(|&i| s[i] > 1e-10 * smax).collect();
    let r = keep.len();
    // T = V_keep S_keep^{-1/2}: an M-orthonormal basis of span Ψ.
    let T = Mat::<f64>::from_fn(k, r, |i, c| em.U()[(i, keep[c])] / s[keep[c]].sqrt());
    let Kt = T.transpose() * &Kpsi * &T;
    let Kt = Mat::<f64>::from_fn(r, r, |i, j| 0.5 * (Kt[(i, j)] + Kt[(j, i)]));
    let ek = Kt
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| num(format!("{e:?}")))?;
    let lam = ek.S().column_vector();
    let C = &T * ek.U();
    let mut order: Vec<usize> = (0..r).collect();
    order.sort_by(|&a, &b| lam[a].total_cmp(&lam[b]));
    let mut out = Vec::with_capacity(r);
    for &c in &order {
        let l = lam[c];
        if !(l.is_finite() && l > 0.0) {
            return Err(num(format!("non-positive Ritz eigenvalue {l:e}")));
        }
        let mut v = vec![0.0; n];
        for (i, p) in psi.iter().enumerate() {
            axpy(C[(i, c)], p, &mut v);
        }
        out.push((l, v));
    }
    Ok(out)
}
