//! The reduced path (`Solver::Reduced`): a balanced reduced-order model of the lattice, built once
//! per geometry, so that each airspeed costs an eigenproblem of size r + 2R
//! instead of n_Γ + 2R.
//!
//! In step units (Δt = Δx/U) the lattice of Eq. (14) does not depend on the
//! airspeed. With the input `u = (ν̇, Uν)` (2R), `B_in = [P_v, P_s]` and the
//! shifted state `ξ = Γ − B_in u`, it is the standard discrete system
//!
//! ```text
//!   ξ⁺ = M_a ξ + (M_a B_in) u,
//!   y  = Πᵀ Q / (ρU) = F_g ξ + F_g B_in u + F₊ B_in u⁺,
//! ```
//!
//! (`F_g = F₊M_a + F₋`), exactly equivalent to Eqs. (14) and (18). Balanced
//! truncation (square-root method) of `(M_a, M_a B_in, F_g)` keeps the r
//! states with the largest Hankel singular values σ_i; the feed-through
//! terms stay exact. The H∞ error of the aerodynamic transfer function is
//! bounded by `2 Σ_{i>r} σ_i`, and r is chosen so that this bound is below
//! `tolerance · σ_1`. Gramians by the doubling (squared Smith) iteration,
//! the observability one as a low-rank factor, the powers of the lattice
//! map with the wake's delay-line rows kept sparse
//! ([`super::delay_line`]); once the squared powers are numerically
//! low-rank (the wake has convected), the rest of the doubling runs in
//! their range (q × q algebra). The square-root balancing factors the
//! controllability Gramian only inside the range of the observability
//! factor (see [`ReducedAero::new`]).
//!
//! Coupled with the structure (`x⁺ = Φx + ρU G y`, `u = S_U x`,
//! `S_U = diag(I, U I)`):
//!
//! ```text
//!   (I − ρU G D₁ S_U) x⁺ = (Φ + ρU G D₀ S_U) x + ρU G C_r ξ_r,
//!   ξ_r⁺ = M_r ξ_r + B_r S_U x,
//! ```
//!
//! with `D₀ = F_g B_in`, `D₁ = F₊ B_in`, `M_r = Wᵀ M_a V`, `B_r = Wᵀ M_a B_in`,
//! `C_r = F_g V`.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};

use crate::error::{Error, Result};

use super::delay_line::RowSparse;
use super::discretize::Scheme;
use super::state_space::{Precomputed, StructuralBlocks, Structure, modal_pair};
use super::to_complex;
use super::transfer::LatticeTransfer;

/// The reduced aerodynamic model (speed independent).
#[derive(Debug, Clone)]
pub struct ReducedAero {
    /// Δx [m].
    pub panel_length: f64,
    /// M_r (r × r).
    pub Mr: Mat<f64>,
    /// B_r (r × 2R).
    pub Br: Mat<f64>,
    /// C_r (R × r).
    pub Cr: Mat<f64>,
    /// D₀ = F_g B_in (R × 2R).
    pub D0: Mat<f64>,
    /// D₁ = F₊ B_in (R × 2R).
    pub D1: Mat<f64>,
    /// All Hankel singular values, descending.
    pub hankel: Vec<f64>,
    /// The H∞ error bound 2 Σ_{i>r} σ_i of the kept model, relative to σ₁.
    pub error_bound: f64,
    /// Pole–residue form `M_r = V diag(p) V⁻¹`: the poles p_k (r).
    pub poles: Vec<c64>,
    /// `C_r V` (R × r).
    pub Cp: Mat<c64>,
    /// `V⁻¹ B_r` (r × 2R).
    pub Bp: Mat<c64>,
    /// The residues `(C_r V)_{ik} (V⁻¹ B_r)_{kj}` stacked as
    /// `residues[(i + R j), k]` (2R² × r): `vec G(z) = residues · (1/(z − p_k))_k`.
    pub residues: Mat<c64>,
}

/// The stacked residues of a pole–residue form (see [`ReducedAero::residues`]).
fn residues(Cp: &Mat<c64>, Bp: &Mat<c64>) -> Mat<c64> {
    let (R, r, m) = (Cp.nrows(), Cp.ncols(), Bp.ncols());
    Mat::<c64>::from_fn(R * m, r, |row, k| {
        let (i, j) = (row % R, row / R);
        Cp[(i, k)] * Bp[(k, j)]
    })
}

/// The per-speed structural blocks of the reduced coupled map (see the
/// module doc): `x⁺ = X_x x + K C_r ξ_r`, with `X_x = H⁻¹(Φ + ρU G D₀ S_U)`,
/// `K = H⁻¹ ρU G` and `H = I − ρU G D₁ S_U`.
#[derive(Debug, Clone)]
pub struct Coupling {
    /// Airspeed U [m/s].
    pub speed: f64,
    /// Lattice step Δt = Δx/U [s].
    pub dt: f64,
    /// X_x (2R × 2R).
    pub Xx: Mat<f64>,
    /// K (2R × R).
    pub K: Mat<f64>,
    /// The diagonal of S_U = diag(I, U I) (2R).
    pub su: Vec<f64>,
}

/// The structural blocks `X_x`, `K` of the coupled map condensed onto the
/// structure (see the module doc) for a lattice with feed-through `D₀`,
/// `D₁` (R × 2R) and element size `panel_length` [m], at `speed` [m/s] and
/// `density` [kg/m³]: `H = I − ρU G D₁ S_U`, `X_x = H⁻¹(Φ + ρU G D₀ S_U)`,
/// `K = H⁻¹ ρU G`.
pub fn coupling(
    D0: &Mat<f64>,
    D1: &Mat<f64>,
    panel_length: f64,
    structure: &Structure,
    speed: f64,
    density: f64,
    scheme: Scheme,
) -> Result<Coupling> {
    let R = D0.nrows();
    if structure.omega.len() != R {
        return Err(Error::input(
            "modes.system_modes",
            "structure and aero model sizes differ",
        ));
    }
    let dt = panel_length / speed;
    let blocks = StructuralBlocks::new(structure, dt, density * speed, scheme);
    let su: Vec<f64> = (0..2 * R)
        .map(|j| if j < R { 1.0 } else { speed })
        .collect();
    let H = Mat::<f64>::from_fn(2 * R, 2 * R, |i, j| {
        let (m, g) = blocks.gq[i];
        f64::from(u8::from(i == j)) - g * D1[(m, j)] * su[j]
    });
    let Rhs = Mat::<f64>::from_fn(2 * R, 3 * R, |i, j| {
        let (m, g) = blocks.gq[i];
        if j < 2 * R {
            blocks.phi[(i, j)] + g * D0[(m, j)] * su[j]
        } else {
            blocks.g(i, j - 2 * R)
        }
    });
    let lu = H.partial_piv_lu();
    let mut X = Rhs;
    lu.solve_in_place(X.as_mut());
    for j in 0..X.ncols() {
        for i in 0..X.nrows() {
            if !X[(i, j)].is_finite() {
                return Err(Error::Numerical {
                    what: format!("non-finite structural step at {speed} m/s (H singular?)"),
                });
            }
        }
    }
    Ok(Coupling {
        speed,
        dt,
        Xx: X.subcols(0, 2 * R).to_owned(),
        K: X.subcols(2 * R, R).to_owned(),
        su,
    })
}

/// Eigen-decomposition `M_r = V diag(p) V⁻¹` of the reduced lattice, with
/// `C_r V` and `V⁻¹ B_r`; an ill-conditioned V (a nearly defective M_r) is
/// an error rather than a silently inaccurate transfer function.
fn pole_residue(
    Mr: &Mat<f64>,
    Br: &Mat<f64>,
    Cr: &Mat<f64>,
) -> Result<(Vec<c64>, Mat<c64>, Mat<c64>)> {
    let r = Mr.nrows();
    let evd = Mr.eigen().map_err(|e| Error::NoConvergence {
        what: format!("eigen-decomposition of the reduced lattice: {e:?}"),
        iterations: 0,
    })?;
    let V = evd.U().to_owned();
    let s = evd.S().column_vector();
    let poles: Vec<c64> = (0..r).map(|k| s[k]).collect();
    let lu = V.partial_piv_lu();
    let Brc = to_complex(Br);
    let mut Bp = Brc.clone();
    lu.solve_in_place(Bp.as_mut());
    let Cp = to_complex(Cr) * &V;
    // Accuracy of the decomposition: V diag(p) V⁻¹ B_r must give back M_r B_r.
    let MB = to_complex(Mr) * &Brc;
    let VPB = &V * &Mat::<c64>::from_fn(r, Bp.ncols(), |i, j| Bp[(i, j)] * poles[i]);
    let err = (&MB - &VPB).norm_l2();
    let scale = MB.norm_l2().max(f64::MIN_POSITIVE);
    if err.is_nan() || err > 1e-8 * scale {
        return Err(Error::Numerical {
            what: format!(
                "the reduced lattice is too close to defective for its pole–residue form (relative residual {:.1e})",
                err / scale
            ),
        });
    }
    Ok((poles, Cp, Bp))
}

/// Column compression of a factor: L̃ with `L̃ L̃ᵀ = K Kᵀ` up to the
/// directions whose squared singular value is below 1e-14 of the largest
/// (the resolution of the old dense Gramian factor), from the eigen-
/// decomposition of the small Gram matrix `KᵀK`.
fn compress(K: &Mat<f64>) -> Result<Mat<f64>> {
    let (_, U) = dominant_eigenvectors(&gram(K), "Gramian factor compression")?;
    Ok(K * U)
}

/// `Kᵀ K` (symmetric; one triangle multiplied out).
fn gram(K: &Mat<f64>) -> Mat<f64> {
    use faer::linalg::matmul::triangular::{BlockStructure, matmul};
    let m = K.ncols();
    let mut G = Mat::<f64>::zeros(m, m);
    matmul(
        G.as_mut(),
        BlockStructure::TriangularLower,
        faer::Accum::Replace,
        K.transpose(),
        BlockStructure::Rectangular,
        K.as_ref(),
        BlockStructure::Rectangular,
        1.0,
        faer::Par::Seq,
    );
    for j in 0..m {
        for i in 0..j {
            G[(i, j)] = G[(j, i)];
        }
    }
    G
}

/// Eigenpairs of the symmetrised `X` with eigenvalue above 1e-14 of the
/// largest (the rest is rounding of a PSD matrix).
fn dominant_eigenvectors(X: &Mat<f64>, what: &str) -> Result<(Vec<f64>, Mat<f64>)> {
    let n = X.nrows();
    let sym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (X[(i, j)] + X[(j, i)]));
    let evd = sym
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numerical {
            what: format!("{what}: {e:?}"),
        })?;
    let s = evd.S().column_vector();
    let smax = (0..n).map(|k| s[k]).fold(0.0, f64::max);
    let keep: Vec<usize> = (0..n).filter(|&k| s[k] > 1e-14 * smax).collect();
    let U = Mat::<f64>::from_fn(n, keep.len(), |i, j| evd.U()[(i, keep[j])]);
    Ok((keep.iter().map(|&k| s[k]).collect(), U))
}

/// Iteration of the doubling from which its tail is tried in a low-rank
/// basis: A_7 = M^128 (the duke lattice's M^128 has rank ≈ 150 at 1e-15,
/// `lattice_power_rank_probe`).
const TAIL_FROM: usize = 7;

/// The rest of the doubling of [`gramians`] from `A_k` (P_k, the factor L_k)
/// in a fixed basis of range(A_k): `A_k ≈ Q_b E` (a deterministic
/// randomized range finder, accepted only if `‖A_k − Q_b E‖ ≤ 1e-11 ‖A_k‖`,
/// above the ≈ 1e-12 rounding floor of the squared powers themselves);
/// every later `A_j = Q_b E_j` stays in that range, so with
/// `E_j = G_j E`, `P_j = P_k + Q_b W_j Q_bᵀ`, `Q_j = L Lᵀ + Eᵀ Y_j E` the
/// remaining squarings and updates are q × q algebra:
///
/// ```text
///   W ← W + G Z Gᵀ + (G E Q_b) W (G E Q_b)ᵀ,   Z = E P_k Eᵀ,
///   Y ← Y + Gᵀ (Q_bᵀ L Lᵀ Q_b + (E Q_b)ᵀ Y (E Q_b)) G,   G ← (G E Q_b) G.
/// ```
/// `None` where range(A_k) is not numerically low-rank.
fn low_rank_tail(A: &Mat<f64>, P: &Mat<f64>, L: &Mat<f64>) -> Result<Option<(Mat<f64>, Mat<f64>)>> {
    let n = A.nrows();
    let p = 256usize;
    if 2 * p >= n {
        return Ok(None);
    }
    let h = |i: usize, j: usize| {
        let x = ((i * 7919 + j * 104_729) as u64 ^ 0x5851_F42D).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let Omega = Mat::<f64>::from_fn(n, p, h);
    let Yr = A * &Omega;
    let svd = Yr.thin_svd().map_err(|e| Error::Numerical {
        what: format!("range of the lattice power: {e:?}"),
    })?;
    let sv = svd.S().column_vector();
    let smax = sv[0];
    let keep: Vec<usize> = (0..p).filter(|&k| sv[k] > 1e-15 * smax).collect();
    if keep.len() + 16 > p {
        return Ok(None);
    }
    let Qb = Mat::<f64>::from_fn(n, keep.len(), |i, j| svd.U()[(i, keep[j])]);
    let E = Qb.transpose() * A;
    let resid = (A - &Qb * &E).norm_l2();
    if resid > 1e-11 * A.norm_l2() {
        return Ok(None);
    }
    let q = Qb.ncols();
    let EQ = &E * &Qb;
    let Z = &E * P * E.transpose();
    let QL = Qb.transpose() * L;
    let QLQL = &QL * QL.transpose();
    let e2 = E.squared_norm_l2();
    let (pn, ln) = (P.norm_l2(), L.squared_norm_l2());
    let mut G = Mat::<f64>::identity(q, q);
    let mut GEQ = EQ.clone();
    let mut W = Mat::<f64>::zeros(q, q);
    let mut Y = Mat::<f64>::zeros(q, q);
    let (mut p_done, mut q_done) = (false, false);
    for _ in 0..60 {
        if !p_done {
            let inc = &G * &Z * G.transpose() + &GEQ * &W * GEQ.transpose();
            let ni = inc.norm_l2();
            if !ni.is_finite() {
                return Ok(None);
            }
            W += &inc;
            p_done = ni <= 1e-15 * (pn + W.norm_l2());
        }
        if !q_done {
            let inc = G.transpose() * (&QLQL + EQ.transpose() * &Y * &EQ) * &G;
            let ni = inc.norm_l2();
            if !ni.is_finite() {
                return Ok(None);
            }
            Y += &inc;
            q_done = ni * e2 <= 1e-15 * ln;
        }
        if p_done && q_done {
            let tail = &Qb * &W * Qb.transpose();
            let Pf =
                Mat::<f64>::from_fn(n, n, |i, j| P[(i, j)] + 0.5 * (tail[(i, j)] + tail[(j, i)]));
            let (s, U) = dominant_eigenvectors(&Y, "Gramian tail factor")?;
            let F = Mat::<f64>::from_fn(q, s.len(), |i, j| U[(i, j)] * s[j].sqrt());
            let ET = E.transpose() * F;
            let K = Mat::<f64>::from_fn(n, L.ncols() + ET.ncols(), |i, j| {
                if j < L.ncols() {
                    L[(i, j)]
                } else {
                    ET[(i, j - L.ncols())]
                }
            });
            return Ok(Some((Pf, compress(&K)?)));
        }
        G = &GEQ * &G;
        GEQ = &G * &EQ;
    }
    Ok(None)
}

/// Both Gramians of `(A, B, C)` by doubling with shared squarings
/// `A_{k+1} = A_k²`:
///
/// - controllability `P = A P Aᵀ + B Bᵀ`, dense: `P_{k+1} = P_k + A_k P_k A_kᵀ`
///   (only the lower half of the symmetric update is multiplied out);
/// - observability `Q = Aᵀ Q A + Cᵀ C` as a low-rank factor `Q = L Lᵀ`:
///   `L_{k+1} = compress([L_k, A_kᵀ L_k])`.
///
/// The powers `A_k` are kept as [`RowSparse`] (the wake's delay-line rows
/// stay copies for the first iterations, so the squarings and updates cost
/// only the rows the wing has reached). The three products of an iteration
/// run in parallel (rayon), each sequential inside, so the result does not
/// depend on the thread count.
fn gramians(A: &Mat<f64>, B: &Mat<f64>, C: &Mat<f64>) -> Result<(Mat<f64>, Mat<f64>)> {
    let n = A.nrows();
    let mut Ak = RowSparse::from_dense(A);
    let mut P = B * B.transpose();
    let mut L = compress(&C.transpose().to_owned())?;
    let (mut p_done, mut q_done) = (false, false);
    for it in 0..60 {
        if it == TAIL_FROM
            && !(p_done && q_done)
            && let Some(done) = low_rank_tail(&Ak.to_dense(), &P, &L)?
        {
            return Ok(done);
        }
        let square = || Ak.square();
        let p_step = || (!p_done).then(|| Ak.congruence(&P));
        let q_step = || (!q_done).then(|| Ak.transpose_mul(L.as_ref()));
        let (A2, (inc, W)) = rayon::join(square, || rayon::join(p_step, q_step));
        if let Some(inc) = inc {
            let (ni, nx) = (inc.norm_l2(), P.norm_l2());
            if !(ni.is_finite() && nx.is_finite()) {
                return Err(Error::Numerical {
                    what: "controllability Gramian diverged (is the lattice unstable?)".into(),
                });
            }
            P += &inc;
            p_done = ni <= 1e-15 * nx;
        }
        if let Some(W) = W {
            let (nw, nl) = (W.squared_norm_l2(), L.squared_norm_l2());
            if !(nw.is_finite() && nl.is_finite()) {
                return Err(Error::Numerical {
                    what: "observability Gramian diverged (is the lattice unstable?)".into(),
                });
            }
            let K = Mat::<f64>::from_fn(n, L.ncols() + W.ncols(), |i, j| {
                if j < L.ncols() {
                    L[(i, j)]
                } else {
                    W[(i, j - L.ncols())]
                }
            });
            L = compress(&K)?;
            q_done = nw <= 1e-15 * nl;
        }
        if p_done && q_done {
            return Ok((P, L));
        }
        Ak = A2;
    }
    Err(Error::NoConvergence {
        what: "Gramians of the lattice (doubling)".into(),
        iterations: 60,
    })
}

/// A square-root factor L with X ≈ L Lᵀ of a symmetric PSD matrix (negative
/// rounding eigenvalues dropped).
fn psd_factor(X: &Mat<f64>) -> Result<Mat<f64>> {
    let (s, U) = dominant_eigenvectors(X, "Gramian eigen-decomposition")?;
    Ok(Mat::from_fn(U.nrows(), U.ncols(), |i, j| {
        U[(i, j)] * s[j].sqrt()
    }))
}

impl ReducedAero {
    /// Balanced truncation of the lattice in `pre` (dense work sequential in
    /// faer, deterministic for any number of threads), keeping the smallest r
    /// with `2 Σ_{i>r} σ_i ≤ tolerance · σ₁` (at most `max_order`).
    pub fn new(pre: &Precomputed, tolerance: f64, max_order: usize) -> Result<Self> {
        let n = pre.n_gamma();
        let Bin = pre.input_map();
        let MB = &pre.Ma * &Bin;
        let (P, Lo) = gramians(&pre.Ma, &MB, &pre.Fg)?;
        // Square-root method with the controllability factor taken inside
        // range(L_o): with L_o = Q_o R_o and Q_oᵀ P Q_o = L_q L_qᵀ, the
        // product R_oᵀ L_q has the singular values and left vectors of
        // L_oᵀ L_c for any factor P = L_c L_cᵀ, at the accuracy of an
        // eigen-factor of P (ε‖P‖), without factoring the n × n P.
        let qr = Lo.qr();
        let Qo = qr.compute_thin_Q();
        let Ro = qr.thin_R().to_owned();
        let PQo = &P * &Qo;
        let Lq = psd_factor(&(Qo.transpose() * &PQo))?;
        let M = Ro.transpose() * &Lq;
        let svd = M.thin_svd().map_err(|e| Error::Numerical {
            what: format!("balanced truncation SVD: {e:?}"),
        })?;
        let s = svd.S().column_vector();
        let k = s.nrows();
        let hankel: Vec<f64> = (0..k).map(|i| s[i]).collect();
        let s1 = hankel.first().copied().unwrap_or(0.0);
        if s1.is_nan() || s1 <= 0.0 {
            return Err(Error::Numerical {
                what: "the lattice has no controllable and observable state".into(),
            });
        }
        let mut r = k;
        let mut tail = 0.0;
        for i in (0..k).rev() {
            if 2.0 * (tail + hankel[i]) > tolerance * s1 || k - i > k.saturating_sub(1) {
                break;
            }
            tail += hankel[i];
            r = i;
        }
        let r = r.max(1).min(max_order.max(1)).min(k);
        let tail: f64 = hankel[r..].iter().sum();
        // T_l = L_o U Σ^{-1/2}; T_r = L_c V Σ^{-1/2} = P L_o U Σ^{-3/2}
        // (V = L_cᵀ L_o U Σ⁻¹), so that T_lᵀ T_r = I.
        let Ur = svd.U().subcols(0, r);
        let Tl0 = &Lo * Ur;
        let Tr0 = &PQo * (&Ro * Ur);
        let Tl = Mat::<f64>::from_fn(n, r, |i, j| Tl0[(i, j)] / hankel[j].sqrt());
        let Tr = Mat::<f64>::from_fn(n, r, |i, j| Tr0[(i, j)] / hankel[j].powf(1.5));
        let Mr = Tl.transpose() * &pre.Ma * &Tr;
        let Br = Tl.transpose() * &MB;
        let Cr = &pre.Fg * &Tr;
        let D0 = &pre.Fg * &Bin;
        let D1 = &pre.operator.F_next * &Bin;
        let (poles, Cp, Bp) = pole_residue(&Mr, &Br, &Cr)?;
        let residues = residues(&Cp, &Bp);
        Ok(ReducedAero {
            panel_length: pre.panel_length,
            Mr,
            Br,
            Cr,
            D0,
            D1,
            hankel,
            error_bound: 2.0 * tail / s1,
            poles,
            Cp,
            Bp,
            residues,
        })
    }

    /// The same reduced lattice in new modal coordinates ν, `q = T ν`
    /// (T: N × R): B_r, D₀, D₁ act on `(ν̇, Uν)` through `diag(T, T)`, the
    /// outputs through Tᵀ. The reduction itself (built for the N input
    /// modes) is unchanged, so a hinge-stiffness or damping change never
    /// rebuilds it.
    pub fn project(&self, T: &Mat<f64>) -> Result<ReducedAero> {
        let N = self.D0.nrows();
        if T.nrows() != N {
            return Err(Error::input(
                "modes",
                format!(
                    "a basis of {} rows for a reduced model of {N} modes",
                    T.nrows()
                ),
            ));
        }
        let TT = modal_pair(T);
        let Tt = T.transpose();
        let Cp = to_complex(&Tt.to_owned()) * &self.Cp;
        let Bp = &self.Bp * to_complex(&TT);
        Ok(ReducedAero {
            panel_length: self.panel_length,
            Mr: self.Mr.clone(),
            Br: &self.Br * &TT,
            Cr: Tt * &self.Cr,
            D0: Tt * &self.D0 * &TT,
            D1: Tt * &self.D1 * &TT,
            hankel: self.hankel.clone(),
            error_bound: self.error_bound,
            poles: self.poles.clone(),
            Cp: Cp.clone(),
            Bp: Bp.clone(),
            residues: residues(&Cp, &Bp),
        })
    }

    /// Order r of the kept model.
    pub fn order(&self) -> usize {
        self.Mr.nrows()
    }

    /// The one-step map (r + 2R square) of the reduced coupled system,
    /// state `(ξ_r, ν̇, ν)`, at `speed` [m/s] and `density` [kg/m³]:
    /// `S = [[M_r, B_r S_U], [K C_r, X_x]]`.
    pub fn transition(
        &self,
        structure: &Structure,
        speed: f64,
        density: f64,
        scheme: Scheme,
    ) -> Result<Mat<f64>> {
        let r = self.order();
        let R = self.D0.nrows();
        let c = self.coupling(structure, speed, density, scheme)?;
        let KC = &c.K * &self.Cr;
        let N = r + 2 * R;
        let S = Mat::<f64>::from_fn(N, N, |i, j| match (i < r, j < r) {
            (true, true) => self.Mr[(i, j)],
            (true, false) => self.Br[(i, j - r)] * c.su[j - r],
            (false, true) => KC[(i - r, j)],
            (false, false) => c.Xx[(i - r, j - r)],
        });
        for j in 0..N {
            for i in 0..N {
                if !S[(i, j)].is_finite() {
                    return Err(Error::Numerical {
                        what: format!("non-finite reduced transition at {speed} m/s"),
                    });
                }
            }
        }
        Ok(S)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Probe (not run by default): the doubling with its low-rank tail
    /// against the all-dense doubling on the duke lattice.
    #[test]
    #[ignore]
    fn duke_low_rank_tail_matches_dense_doubling_probe() {
        let case = crate::case::Case::duke();
        let comps = crate::pipeline::component_modes(&case).unwrap();
        let basis =
            crate::pipeline::aero_basis(&case, &comps, crate::aeroelastic::Solver::Full).unwrap();
        let pre = &basis.pre;
        let MB = &pre.Ma * &pre.input_map();
        let t = std::time::Instant::now();
        let (P, L) = gramians(&pre.Ma, &MB, &pre.Fg).unwrap();
        eprintln!("with tail {:?}", t.elapsed());
        let t = std::time::Instant::now();
        let (P0, L0) = dense_gramians_for_test(&pre.Ma, &MB, &pre.Fg);
        eprintln!("dense {:?}", t.elapsed());
        let (Q, Q0) = (&L * L.transpose(), &L0 * L0.transpose());
        eprintln!(
            "P rel diff {:.2e}, Q rel diff {:.2e}",
            (&P - &P0).norm_l2() / P0.norm_l2(),
            (&Q - &Q0).norm_l2() / Q0.norm_l2()
        );
    }

    /// The plain Stein doubling for both Gramians (reference).
    fn dense_gramians_for_test(A: &Mat<f64>, B: &Mat<f64>, C: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let stein = |A: &Mat<f64>, B: &Mat<f64>| {
            let mut Ak = A.clone();
            let mut X = B * B.transpose();
            for _ in 0..60 {
                let inc = &Ak * &X * Ak.transpose();
                let (ni, nx) = (inc.norm_l2(), X.norm_l2());
                X += &inc;
                if ni <= 1e-15 * nx {
                    break;
                }
                Ak = &Ak * &Ak;
            }
            X
        };
        let P = stein(A, B);
        let Q = stein(&A.transpose().to_owned(), &C.transpose().to_owned());
        (P, psd_factor(&Q).unwrap())
    }
}
