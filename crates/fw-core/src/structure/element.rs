//! The plate element: DKQ bending stiffness and a consistent cubic mass.
//!
//! # Why DKQ
//! The Discrete Kirchhoff Quadrilateral (Batoz & Tahar, "Evaluation of a new
//! quadrilateral thin plate bending element", IJNME 18, 1982) is a Kirchhoff
//! element: the transverse shear strain is set to zero at discrete points
//! instead of being modelled, so it cannot shear-lock however thin the plate
//! (the components here have h/c ≈ 1e-3). Its slope field is isoparametric,
//! so it is valid on arbitrary convex quadrilaterals (our swept, tapered
//! meshes are trapezoids), it passes the constant-curvature patch test, and
//! it has exactly the three rigid-body zero-energy modes (rank 9 of 12).
//!
//! # Stiffness (DKQ)
//! Bending energy `U = ½ ∫ κᵀ D_b κ dA`, with curvatures
//! `κ = (∂β_ζ/∂ζ, ∂β_η/∂η, ∂β_ζ/∂η + ∂β_η/∂ζ)` of a slope field
//! `β ≈ ∇w` interpolated by the 8-node serendipity functions; the four
//! mid-side slopes are eliminated by the discrete Kirchhoff conditions on
//! each side `i → j` (length `L`, unit tangent `t`, normal `n`):
//! `β_s` (mid) = `∂w/∂s` (mid) of the cubic Hermite `w(s)` along the side
//! = `3 (w_j − w_i) / (2L) − (∂w/∂s_i + ∂w/∂s_j) / 4`, and `β_n` linear along
//! the side. `D_b = D [[1, ν, 0], [ν, 1, 0], [0, 0, (1 − ν)/2]]`. 2 × 2 Gauss
//! quadrature, as in the original element.
//!
//! # Mass (ACM cubic, mapped)
//! DKQ defines no interior deflection, so the consistent mass
//! `M = ρh ∫ N_wᵀ N_w dA` uses the 12-term Adini–Clough–Melosh polynomial
//! (1, ξ₁, ξ₂, ξ₁², ξ₁ξ₂, ξ₂², ξ₁³, ξ₁²ξ₂, ξ₁ξ₂², ξ₂³, ξ₁³ξ₂, ξ₁ξ₂³) in the
//! natural coordinates, Hermite-interpolating nodal `w` and the *natural*
//! slopes `∂w/∂ξ₁, ∂w/∂ξ₂`; the latter are obtained from the nodal
//! physical slopes through the bilinear map's Jacobian at each node,
//! `(∂w/∂ξ₁, ∂w/∂ξ₂)ᵢ = Jᵢ (∂w/∂ζ, ∂w/∂η)ᵢ`. The space contains the bilinear
//! functions, so any linear field `w = a + bζ + cη` (a rigid-body motion) is
//! reproduced exactly on any quadrilateral. 4 × 4 Gauss quadrature (exact
//! for parallelograms). Rotary inertia `ρh³/12` is neglected (thin plate).
//! The same field, [`acm_shape`], evaluates mode shapes between nodes.
//!
//! Element dof order: `[w₁, θζ₁, θη₁, w₂, …, θη₄]` with `θζ = ∂w/∂ζ`,
//! `θη = ∂w/∂η` (slopes, see the module [`super`] docs).

// Index loops mirror the matrix algebra (Kₐᵦ, Jᵢⱼ) of the formulation.
#![allow(clippy::needless_range_loop)]

use super::mesh::bilinear_map;

/// Degrees of freedom per element.
pub const NDOF: usize = 12;

/// A 12 × 12 element matrix.
pub type ElementMatrix = [[f64; NDOF]; NDOF];

/// Corner coordinates (ζ, η) of a quadrilateral [m], counter-clockwise.
pub type Quad = [[f64; 2]; 4];

/// Natural coordinates of the corners.
const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// Gauss–Legendre points and weights on [−1, 1].
fn gauss(n: usize) -> &'static [(f64, f64)] {
    const G2: [(f64, f64); 2] = [
        (-0.577_350_269_189_625_8, 1.0),
        (0.577_350_269_189_625_8, 1.0),
    ];
    const G4: [(f64, f64); 4] = [
        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
    ];
    if n == 2 { &G2 } else { &G4 }
}

/// 8-node serendipity functions and their natural derivatives; nodes 0–3 are
/// the corners, 4–7 the mid-sides of sides 0–1, 1–2, 2–3, 3–0.
fn serendipity8(xi: f64, et: f64) -> ([f64; 8], [f64; 8], [f64; 8]) {
    let mut n = [0.0; 8];
    let mut dx = [0.0; 8];
    let mut de = [0.0; 8];
    for (k, c) in CORNERS.iter().enumerate() {
        let (a, b) = (c[0], c[1]);
        let (p, q) = (1.0 + a * xi, 1.0 + b * et);
        let s = a * xi + b * et - 1.0;
        n[k] = 0.25 * p * q * s;
        dx[k] = 0.25 * a * q * (s + p);
        de[k] = 0.25 * b * p * (s + q);
    }
    // mid-sides at (0,−1), (1,0), (0,1), (−1,0)
    n[4] = 0.5 * (1.0 - xi * xi) * (1.0 - et);
    dx[4] = -xi * (1.0 - et);
    de[4] = -0.5 * (1.0 - xi * xi);
    n[5] = 0.5 * (1.0 + xi) * (1.0 - et * et);
    dx[5] = 0.5 * (1.0 - et * et);
    de[5] = -et * (1.0 + xi);
    n[6] = 0.5 * (1.0 - xi * xi) * (1.0 + et);
    dx[6] = -xi * (1.0 + et);
    de[6] = 0.5 * (1.0 - xi * xi);
    n[7] = 0.5 * (1.0 - xi) * (1.0 - et * et);
    dx[7] = -0.5 * (1.0 - et * et);
    de[7] = -et * (1.0 - xi);
    (n, dx, de)
}

/// Flexural constitutive matrix D_b [N m] for κ = (w,ζζ, w,ηη, 2 w,ζη).
fn bending_d(D: f64, nu: f64) -> [[f64; 3]; 3] {
    [
        [D, nu * D, 0.0],
        [nu * D, D, 0.0],
        [0.0, 0.0, 0.5 * (1.0 - nu) * D],
    ]
}

/// The DKQ slope-interpolation matrix: `H[k][c]` maps the 12 element dofs
/// to slope component `c` (0: β_ζ, 1: β_η) at serendipity node `k`.
fn dkq_slope_map(xy: &Quad) -> [[[f64; NDOF]; 2]; 8] {
    let mut H = [[[0.0; NDOF]; 2]; 8];
    for i in 0..4 {
        H[i][0][3 * i + 1] = 1.0;
        H[i][1][3 * i + 2] = 1.0;
    }
    for k in 0..4 {
        let (i, j) = (k, (k + 1) % 4);
        let d = [xy[j][0] - xy[i][0], xy[j][1] - xy[i][1]];
        let L = d[0].hypot(d[1]);
        let t = [d[0] / L, d[1] / L];
        let n = [t[1], -t[0]];
        // β_mid = t · 3(w_j − w_i)/(2L) + A (β_i + β_j),  A = −¼ t tᵀ + ½ n nᵀ
        for c in 0..2 {
            H[4 + k][c][3 * j] += 1.5 * t[c] / L;
            H[4 + k][c][3 * i] -= 1.5 * t[c] / L;
            for e in 0..2 {
                let A = -0.25 * t[c] * t[e] + 0.5 * n[c] * n[e];
                H[4 + k][c][3 * i + 1 + e] += A;
                H[4 + k][c][3 * j + 1 + e] += A;
            }
        }
    }
    H
}

/// Curvature–dof matrix `B` (3 × 12) of the DKQ at a natural point, and the
/// Jacobian determinant there: `κ = B d`.
pub fn dkq_curvature(xy: &Quad, xi: f64, et: f64) -> ([[f64; NDOF]; 3], f64) {
    let H = dkq_slope_map(xy);
    let (_, J, det) = bilinear_map(xy, xi, et);
    let (_, nx, ne) = serendipity8(xi, et);
    let mut B = [[0.0; NDOF]; 3];
    for k in 0..8 {
        // [N,ξ; N,η] = J [N,ζ; N,η_phys]  ⇒  physical = J⁻¹ natural
        let gx = (J[1][1] * nx[k] - J[0][1] * ne[k]) / det;
        let gy = (-J[1][0] * nx[k] + J[0][0] * ne[k]) / det;
        for a in 0..NDOF {
            B[0][a] += gx * H[k][0][a];
            B[1][a] += gy * H[k][1][a];
            B[2][a] += gy * H[k][0][a] + gx * H[k][1][a];
        }
    }
    (B, det)
}

/// DKQ stiffness matrix [N/m, N, N m by dof type] of a quadrilateral with
/// flexural rigidity `D` [N m] and Poisson ratio `nu` [-].
pub fn dkq_stiffness(xy: &Quad, D: f64, nu: f64) -> ElementMatrix {
    let Db = bending_d(D, nu);
    let mut K = [[0.0; NDOF]; NDOF];
    for &(xi, wx) in gauss(2) {
        for &(et, we) in gauss(2) {
            let (B, det) = dkq_curvature(xy, xi, et);
            let w = wx * we * det;
            // DB = Db B
            let mut DB = [[0.0; NDOF]; 3];
            for r in 0..3 {
                for a in 0..NDOF {
                    // (t₀ + t₁) + t₂: the sum in index order.
                    DB[r][a] = Db[r][0] * B[0][a] + Db[r][1] * B[1][a] + Db[r][2] * B[2][a];
                }
            }
            for a in 0..NDOF {
                for b in a..NDOF {
                    let v = B[0][a] * DB[0][b] + B[1][a] * DB[1][b] + B[2][a] * DB[2][b];
                    K[a][b] += w * v;
                }
            }
        }
    }
    for a in 0..NDOF {
        for b in 0..a {
            K[a][b] = K[b][a];
        }
    }
    K
}

/// The ACM field in natural coordinates: functions for (w, ∂w/∂ξ₁, ∂w/∂ξ₂)
/// at each corner, and their ξ₁- and ξ₂-derivatives.
fn acm_natural(xi: f64, et: f64) -> ([f64; NDOF], [f64; NDOF], [f64; NDOF]) {
    let mut n = [0.0; NDOF];
    let mut dx = [0.0; NDOF];
    let mut de = [0.0; NDOF];
    for (i, c) in CORNERS.iter().enumerate() {
        let (a, b) = (c[0], c[1]);
        let (x0, y0) = (a * xi, b * et);
        let (p, q) = (1.0 + x0, 1.0 + y0);
        let s = 2.0 + x0 + y0 - xi * xi - et * et;
        n[3 * i] = 0.125 * p * q * s;
        dx[3 * i] = 0.125 * (a * q * s + p * q * (a - 2.0 * xi));
        de[3 * i] = 0.125 * (b * p * s + p * q * (b - 2.0 * et));
        // natural ξ₁-slope: ⅛ a (1+x0)² (x0−1) (1+y0)
        n[3 * i + 1] = 0.125 * a * p * p * (x0 - 1.0) * q;
        dx[3 * i + 1] = 0.125 * p * (3.0 * x0 - 1.0) * q;
        de[3 * i + 1] = 0.125 * a * b * p * p * (x0 - 1.0);
        // natural ξ₂-slope: ⅛ b (1+x0) (1+y0)² (y0−1)
        n[3 * i + 2] = 0.125 * b * p * q * q * (y0 - 1.0);
        dx[3 * i + 2] = 0.125 * a * b * q * q * (y0 - 1.0);
        de[3 * i + 2] = 0.125 * p * q * (3.0 * y0 - 1.0);
    }
    (n, dx, de)
}

/// Deflection field of the element: `w = Σ N_a d_a` and its physical
/// derivatives, for element dofs `d` in the physical-slope convention.
///
/// Returns `(N, ∂N/∂ζ, ∂N/∂η)` at the natural point (ξ₁, ξ₂); units: N [-]
/// on w dofs, [m] on slope dofs.
pub fn acm_shape(xy: &Quad, xi: f64, et: f64) -> ([f64; NDOF], [f64; NDOF], [f64; NDOF]) {
    let (nn, nx, ne) = acm_natural(xi, et);
    // Natural slope dofs from physical ones, with the Jacobian at each node:
    // (w,ξ₁, w,ξ₂)ᵢ = Jᵢ (w,ζ, w,η)ᵢ, i.e. w,ξ₁ = J00 θζ + J01 θη, w,ξ₂ = J10 θζ + J11 θη.
    let mut n = [0.0; NDOF];
    let mut gx = [0.0; NDOF];
    let mut ge = [0.0; NDOF];
    let mut dxi = [0.0; NDOF];
    let mut deta = [0.0; NDOF];
    for (i, c) in CORNERS.iter().enumerate() {
        let (_, Ji, _) = bilinear_map(xy, c[0], c[1]);
        let w = 3 * i;
        n[w] = nn[w];
        dxi[w] = nx[w];
        deta[w] = ne[w];
        for phys in 0..2 {
            let a = w + 1 + phys;
            n[a] = Ji[0][phys] * nn[w + 1] + Ji[1][phys] * nn[w + 2];
            dxi[a] = Ji[0][phys] * nx[w + 1] + Ji[1][phys] * nx[w + 2];
            deta[a] = Ji[0][phys] * ne[w + 1] + Ji[1][phys] * ne[w + 2];
        }
    }
    let (_, J, det) = bilinear_map(xy, xi, et);
    for a in 0..NDOF {
        gx[a] = (J[1][1] * dxi[a] - J[0][1] * deta[a]) / det;
        ge[a] = (-J[1][0] * dxi[a] + J[0][0] * deta[a]) / det;
    }
    (n, gx, ge)
}

/// Consistent mass matrix [kg, kg m, kg m² by dof type] of the ACM field for
/// mass per unit area `rho_h` [kg/m²].
pub fn acm_mass(xy: &Quad, rho_h: f64) -> ElementMatrix {
    let mut M = [[0.0; NDOF]; NDOF];
    for &(xi, wx) in gauss(4) {
        for &(et, we) in gauss(4) {
            let (n, _, _) = acm_shape(xy, xi, et);
            let (_, _, det) = bilinear_map(xy, xi, et);
            let w = rho_h * wx * we * det;
            for a in 0..NDOF {
                for b in a..NDOF {
                    M[a][b] += w * n[a] * n[b];
                }
            }
        }
    }
    for a in 0..NDOF {
        for b in 0..a {
            M[a][b] = M[b][a];
        }
    }
    M
}
