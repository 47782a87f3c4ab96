//! Structured quadrilateral mesh of the swept trapezoidal planform.
//!
//! Node `(i, j)`, `i = 0..=n_c` chordwise, `j = 0..=n_s` spanwise, sits at
//!
//! ```text
//!   η_j = span · j / n_s,
//!   ζ_ij = η_j tan Λ + c(η_j) · i / n_c,   c(η) = c_root + (c_tip − c_root) η / span,
//! ```
//!
//! in the component frame [m]. Node index `j (n_c + 1) + i`; element
//! `(i, j)` has index `j n_c + i` and corners `(i, j), (i+1, j), (i+1, j+1),
//! (i, j+1)`, counter-clockwise about +ξ (positive Jacobian).

use crate::error::{Error, Result};

use super::PlateSpec;

/// Relative tolerance for points on the planform boundary (fraction of the
/// local chord or of the span).
pub const BOUNDARY_TOL: f64 = 1e-9;

/// The mesh: node coordinates and element connectivity.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateMesh {
    /// Elements chordwise, n_c.
    pub n_chord: usize,
    /// Elements spanwise, n_s.
    pub n_span: usize,
    /// Node coordinates (ζ, η) [m].
    pub nodes: Vec<[f64; 2]>,
    /// Element corner nodes, counter-clockwise.
    pub elements: Vec<[usize; 4]>,
    /// Root chord [m].
    pub root_chord: f64,
    /// Tip chord [m].
    pub tip_chord: f64,
    /// Span [m].
    pub span: f64,
    /// tan Λ of the leading edge [-].
    pub tan_sweep: f64,
}

impl PlateMesh {
    /// Mesh of a plate; the spec must be valid (see [`PlateSpec::validate`]).
    pub fn new(spec: &PlateSpec) -> Result<Self> {
        spec.validate()?;
        let [nc, ns] = spec.mesh;
        let mut mesh = PlateMesh {
            n_chord: nc,
            n_span: ns,
            nodes: Vec::with_capacity((nc + 1) * (ns + 1)),
            elements: Vec::with_capacity(nc * ns),
            root_chord: spec.root_chord,
            tip_chord: spec.tip_chord,
            span: spec.span,
            tan_sweep: spec.le_sweep.tan(),
        };
        for j in 0..=ns {
            let eta = spec.span * j as f64 / ns as f64;
            let le = mesh.leading_edge(eta);
            let c = mesh.chord(eta);
            for i in 0..=nc {
                mesh.nodes.push([le + c * i as f64 / nc as f64, eta]);
            }
        }
        for j in 0..ns {
            for i in 0..nc {
                let n0 = mesh.node_index(i, j);
                let n3 = mesh.node_index(i, j + 1);
                mesh.elements.push([n0, n0 + 1, n3 + 1, n3]);
            }
        }
        Ok(mesh)
    }

    /// Index of node `(i, j)`.
    pub fn node_index(&self, i: usize, j: usize) -> usize {
        j * (self.n_chord + 1) + i
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Corner coordinates of element `e` [m].
    pub fn element_coords(&self, e: usize) -> [[f64; 2]; 4] {
        self.elements[e].map(|n| self.nodes[n])
    }

    /// Local chord c(η) [m].
    pub fn chord(&self, eta: f64) -> f64 {
        self.root_chord + (self.tip_chord - self.root_chord) * eta / self.span
    }

    /// Leading edge ζ_LE(η) = η tan Λ [m].
    pub fn leading_edge(&self, eta: f64) -> f64 {
        eta * self.tan_sweep
    }

    /// Planform area [m^2].
    pub fn area(&self) -> f64 {
        0.5 * (self.root_chord + self.tip_chord) * self.span
    }

    /// Element containing (ζ, η) and the natural coordinates (ξ₁, ξ₂) ∈ [−1, 1]²
    /// of the point in it, by Newton inversion of the bilinear map.
    ///
    /// Points outside the planform by more than [`BOUNDARY_TOL`] (relative)
    /// are [`Error::Input`] with path `"point"`.
    pub fn locate(&self, zeta: f64, eta: f64) -> Result<(usize, [f64; 2])> {
        let outside = || {
            Error::input(
                "point",
                format!("(ζ, η) = ({zeta}, {eta}) m lies outside the planform"),
            )
        };
        if !(zeta.is_finite() && eta.is_finite()) {
            return Err(outside());
        }
        let t = eta / self.span;
        if !(-BOUNDARY_TOL..=1.0 + BOUNDARY_TOL).contains(&t) {
            return Err(outside());
        }
        let t = t.clamp(0.0, 1.0);
        let eta_c = t * self.span;
        let u = (zeta - self.leading_edge(eta_c)) / self.chord(eta_c);
        if !(-BOUNDARY_TOL..=1.0 + BOUNDARY_TOL).contains(&u) {
            return Err(outside());
        }
        let u = u.clamp(0.0, 1.0);
        let i = ((u * self.n_chord as f64).floor() as usize).min(self.n_chord - 1);
        let j = ((t * self.n_span as f64).floor() as usize).min(self.n_span - 1);
        let e = j * self.n_chord + i;
        // The point, snapped onto the planform, in physical coordinates.
        let p = [self.leading_edge(eta_c) + u * self.chord(eta_c), eta_c];
        // Initial guess: exact for this structured mesh (the iso-i lines are
        // straight and the iso-j lines are η = const).
        let guess = [
            2.0 * (u * self.n_chord as f64 - i as f64) - 1.0,
            2.0 * (t * self.n_span as f64 - j as f64) - 1.0,
        ];
        let xy = self.element_coords(e);
        let nat = invert_bilinear(&xy, p, guess).ok_or_else(outside)?;
        Ok((e, nat.map(|v| v.clamp(-1.0, 1.0))))
    }
}

/// Bilinear map of a quadrilateral: x(ξ₁, ξ₂) = Σ Nᵢ xᵢ, and its Jacobian
/// `J = [[∂x/∂ξ₁, ∂y/∂ξ₁], [∂x/∂ξ₂, ∂y/∂ξ₂]]` with determinant.
pub fn bilinear_map(xy: &[[f64; 2]; 4], xi: f64, et: f64) -> ([f64; 2], [[f64; 2]; 2], f64) {
    const S: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let mut x = [0.0; 2];
    let mut J = [[0.0; 2]; 2];
    for (k, s) in S.iter().enumerate() {
        let n = 0.25 * (1.0 + s[0] * xi) * (1.0 + s[1] * et);
        let dn = [
            0.25 * s[0] * (1.0 + s[1] * et),
            0.25 * s[1] * (1.0 + s[0] * xi),
        ];
        for c in 0..2 {
            x[c] += n * xy[k][c];
            J[0][c] += dn[0] * xy[k][c];
            J[1][c] += dn[1] * xy[k][c];
        }
    }
    let det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    (x, J, det)
}

/// Newton inversion of the bilinear map; `None` if it fails to converge or
/// lands outside the element by more than a small tolerance.
pub fn invert_bilinear(xy: &[[f64; 2]; 4], p: [f64; 2], guess: [f64; 2]) -> Option<[f64; 2]> {
    let mut nat = guess;
    let scale = (xy[2][0] - xy[0][0])
        .abs()
        .max((xy[2][1] - xy[0][1]).abs())
        .max((xy[1][0] - xy[3][0]).abs())
        .max((xy[1][1] - xy[3][1]).abs());
    let tol = 1.0 + 1e-6;
    let inside = |nat: [f64; 2]| (nat[0].abs() <= tol && nat[1].abs() <= tol).then_some(nat);
    // Rounding floor of the residual: coordinates far from the origin
    // relative to the element size (fine meshes) cannot reach 1e-14 · scale.
    let floor = 8.0 * f64::EPSILON * (p[0].abs().max(p[1].abs()) + scale);
    let mut last = f64::INFINITY;
    for _ in 0..50 {
        let (x, J, det) = bilinear_map(xy, nat[0], nat[1]);
        if det.abs() <= f64::MIN_POSITIVE {
            return None;
        }
        let r = [p[0] - x[0], p[1] - x[1]];
        last = r[0].hypot(r[1]);
        // [dx, dy] = Jᵀ [dξ₁, dξ₂]  ⇒  [dξ₁, dξ₂] = J⁻ᵀ r
        let d0 = (J[1][1] * r[0] - J[1][0] * r[1]) / det;
        let d1 = (-J[0][1] * r[0] + J[0][0] * r[1]) / det;
        nat[0] += d0;
        nat[1] += d1;
        if r[0].hypot(r[1]) <= 1e-14 * scale || d0.abs().max(d1.abs()) < 1e-14 {
            return inside(nat);
        }
    }
    // Stalled at the rounding floor: converged as far as arithmetic allows.
    if last <= floor {
        return inside(nat);
    }
    None
}
