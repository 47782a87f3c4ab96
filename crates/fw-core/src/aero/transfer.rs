//! The lattice transfer function G(z) with the wake's delay line
//! eliminated in closed form, so that `G(z)` of the full-order lattice
//! costs O((n_s + R) n_w + n_s³) per z (n_s strips, n_w wake elements)
//! after an O(M³) factorisation of the wing's own influence block, with no
//! model reduction. The fast sweep of the aeroelastic stage evaluates it
//! at every Newton step.
//!
//! In step units the lattice of Eq. (12) is `A Γ⁺ + B Γ = E u⁺` with the
//! inputs `u = (ν̇, Uν)` and the outputs (Eq. 18 per ρU) `y = F₊Γ⁺ + F₋Γ`,
//! so `y = H(z) u` with `H(z) = (zF₊ + F₋)(zA + B)⁻¹ z E`. Per strip s with
//! total bound circulation `T_s = Σ_wing Γ`, the wake rows of `zA + B`
//! (shedding, convection, Hall's last element with relaxation α) give the
//! wake elements as multiples of `T_s`, `Γ_wk = c_k(z) T_s`
//! ([`super::wake::wake_coefficients`]).
//!
//! The influence rows `K_ww Γ_wing + K_wk Γ_wake = E u` then become
//! `z (K_ww + U(z) S) Γ_wing = z E u`, `U(z)_{:,s} = Σ_k c_k K_wk[:, w_k(s)]`,
//! S the strip sums, and with `J = K_ww⁻¹ K_wk`, `X = K_ww⁻¹ E` (once per
//! geometry) Woodbury's identity leaves an n_s × n_s system per z:
//!
//! ```text
//!   C(z) = I + S V(z),  V(z) = Σ_k c_k J[:, w_k(s)],
//!   H(z) = zF₊X + F₋X − (zF₊V + F₋V) C⁻¹ S X   (F± on the wing),
//! ```
//!
//! where `S V`, `F±V` are sums of the precomputed columns of `S J`, `F± J`
//! weighted by `c_k`. The outputs need only `zF₊V + F₋V`: with the wake
//! rows `z c_1 = 1 − z`, `z c_k = c_{k−1}` (1 < k < N) and `z c_N = c_{N−1}
//! + α c_N`, per strip
//!
//! ```text
//!   (zF₊V + F₋V)_s = (1 − z) F₊J_1 + Σ_k c_k W_k,
//!   W_k = F₋J_k + F₊J_{k+1} (k < N),   W_N = F₋J_N + α F₊J_N,
//! ```
//!
//! so one pass over the wake columns `[S J; W]` (n_s + R rows) gives the
//! strip sums and the outputs, vectorised over the rows with the
//! instruction set found at run time ([`StripSums`]). The transfer
//! function is `G(z) = H(z) − D₀ − z D₁`
//! with the feed-through `D₀ = F_g B_in`, `D₁ = F₊ B_in` (`B_in = A⁻¹[E_v,
//! E_s]`, `F_g = F₊M_a + F₋`), which the aeroelastic stage folds into its
//! structural blocks.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, c64};

use crate::error::{Error, Result};
use crate::smallmat::{self, Split, caxpy_real_sum, caxpy_sum};

use super::operator::{AeroOperator, LatticeSystem, WakeLayout, modal_pair};
use super::wake::for_each_coefficient;

/// A real matrix as a complex one.
#[cfg(test)]
pub(crate) fn to_complex(m: &Mat<f64>) -> Mat<c64> {
    Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// The full-order lattice transfer function with its wake eliminated
/// (speed independent in step units).
#[derive(Debug, Clone)]
pub struct LatticeTransfer {
    /// Δx [m].
    pub panel_length: f64,
    /// Wing elements M.
    n_wing: usize,
    /// Wake elements n_w.
    n_wake: usize,
    /// Per strip: its first column in `Z` and its wake length N_s.
    strips: Vec<(usize, usize)>,
    /// α of the last wake element.
    relaxation: f64,
    /// `[S J; W]` ((n_s + R) × n_w, column-major with `z_stride` entries
    /// per column, the padding zero), column e for wake element e (module
    /// doc).
    Z: Vec<f64>,
    /// Rows of Z, n_s + R.
    z_rows: usize,
    /// Entries per column of Z: `z_rows` rounded up to a multiple of
    /// [`LANE_PAD`].
    z_stride: usize,
    /// `F₊J_1` per strip (R × n_s): the first wake element's output.
    FJ1: Mat<f64>,
    /// `S X` (n_s × 2R), row-major: row s, the 2R inputs, at `s · 2R`.
    SX: Vec<f64>,
    /// `F₊X` (R × 2R).
    PXp: Mat<f64>,
    /// `F₋X` (R × 2R).
    PXm: Mat<f64>,
    /// D₀ = F_g B_in (R × 2R).
    pub D0: Mat<f64>,
    /// D₁ = F₊ B_in (R × 2R).
    pub D1: Mat<f64>,
}

/// Columns of [`LatticeTransfer`]'s Z are padded to a multiple of this
/// many entries, the f64 lanes of the widest instruction set the dispatch
/// uses (AVX2: pulp's `x86-v3` feature; `x86-v4` would need 8), so that
/// [`StripSums`] needs no tail.
const LANE_PAD: usize = 4;

/// `[a; b]` (same column count) as one column-major array with `stride`
/// entries per column (zero padding).
fn stack_columns(a: &Mat<f64>, b: &Mat<f64>, stride: usize) -> Vec<f64> {
    let mut out = vec![0.0; stride * a.ncols()];
    for e in 0..a.ncols() {
        let col = &mut out[e * stride..];
        for i in 0..a.nrows() {
            col[i] = a[(i, e)];
        }
        for i in 0..b.nrows() {
            col[a.nrows() + i] = b[(i, e)];
        }
    }
    out
}

/// The entries of `m` row by row.
fn row_major(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

/// `n` rounded up to a multiple of [`LANE_PAD`]: the entries per column
/// of Z (n = z_rows), and per row of the strip solves' n_s × R blocks
/// ([`TransferWork`], n = R), so that every elimination step over the R
/// outputs is whole SIMD vectors (no scalar tail).
fn padded(n: usize) -> usize {
    n.next_multiple_of(LANE_PAD)
}

/// The output rows W of the wake columns (module doc): from `F₊J`, `F₋J`
/// (R × n_w) and the strips' `(first column, N)`, `W_k = F₋J_k + F₊J_{k+1}`
/// (k < N), `W_N = F₋J_N + αF₊J_N`; and `F₊J_1` per strip (R × n_s).
fn output_rows(
    FJp: &Mat<f64>,
    FJm: &Mat<f64>,
    strips: &[(usize, usize)],
    alpha: f64,
) -> (Mat<f64>, Mat<f64>) {
    let mut W = FJm.clone();
    for &(col0, nk) in strips {
        for k in 0..nk {
            let (e, next) = (col0 + k, if k + 1 < nk { 1.0 } else { alpha });
            let from = if k + 1 < nk { e + 1 } else { e };
            for i in 0..W.nrows() {
                W[(i, e)] += next * FJp[(i, from)];
            }
        }
    }
    let FJ1 = Mat::<f64>::from_fn(FJp.nrows(), strips.len(), |i, s| FJp[(i, strips[s].0)]);
    (W, FJ1)
}

/// One strip's wake columns weighted by its coefficients:
/// `out[j · stride + r] = Σ_k coef[k][j] · cols[k · stride + r]` for
/// j = 0 … 3 (Re c_k, Im c_k, Re dc_k/dz, Im dc_k/dz), vectorised over the
/// rows r with the instruction set of the running CPU (pulp: AVX2 with FMA
/// where present, scalar otherwise). `stride` is a multiple of
/// [`LANE_PAD`].
struct StripSums<'a> {
    cols: &'a [f64],
    stride: usize,
    coef: &'a [[f64; 4]],
    out: &'a mut [f64],
}

impl pulp::WithSimd for StripSums<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let StripSums {
            cols,
            stride,
            coef,
            out,
        } = self;
        debug_assert_eq!(stride % (size_of::<S::f64s>() / size_of::<f64>()), 0);
        let (chunks, _) = S::as_simd_f64s(&cols[..coef.len() * stride]);
        let (outc, _) = S::as_mut_simd_f64s(&mut out[..4 * stride]);
        let per_col = outc.len() / 4;
        let zero = simd.splat_f64s(0.0);
        // Two row chunks at a time: eight independent FMA chains.
        let mut i = 0;
        while i + 1 < per_col {
            let (mut a, mut b) = ([zero; 4], [zero; 4]);
            for (row, c) in chunks.chunks_exact(per_col).zip(coef) {
                let (x, y) = (row[i], row[i + 1]);
                for j in 0..4 {
                    let cj = simd.splat_f64s(c[j]);
                    a[j] = simd.mul_add_e_f64s(cj, x, a[j]);
                    b[j] = simd.mul_add_e_f64s(cj, y, b[j]);
                }
            }
            for j in 0..4 {
                outc[j * per_col + i] = a[j];
                outc[j * per_col + i + 1] = b[j];
            }
            i += 2;
        }
        if i < per_col {
            let mut a = [zero; 4];
            for (row, c) in chunks.chunks_exact(per_col).zip(coef) {
                let x = row[i];
                for j in 0..4 {
                    a[j] = simd.mul_add_e_f64s(simd.splat_f64s(c[j]), x, a[j]);
                }
            }
            for j in 0..4 {
                outc[j * per_col + i] = a[j];
            }
        }
    }
}

/// Whether the layout tiles the lattice's state (each strip's wing in the
/// wing, its wake contiguous after the wing, strip by strip); the reason if
/// not. The rows themselves are the lattice's own ([`WakeLayout`]).
fn check_layout(n: usize, w: &WakeLayout) -> std::result::Result<(), String> {
    let m = w.n_wing;
    let mut next = m;
    for (s, st) in w.strips.iter().enumerate() {
        if st.n_wake == 0 || st.first_wake != next || st.wing.end > m || st.wing.is_empty() {
            return Err(format!("strip {s}: wake not contiguous after the wing"));
        }
        next += st.n_wake;
    }
    if next != n {
        return Err(format!("{next} wing + wake entries for {n} states"));
    }
    Ok(())
}

/// Solves with the lattice's \[A\] through its wake rows, O(M²) per
/// column after one O(M³) factorisation: `A y = r` is
///
/// ```text
///   A_red y_wing = r_wing − K_wk r_wake,   A_red = K_ww − Σ_s K_{:,w1(s)} 1_sᵀ,
///   y_w1(s) = r_w1(s) − T_s(y_wing),       y_wk = r_wk  (k ≥ 2),
/// ```
///
/// from the shedding row `Γ_w1 + T_s = r_w1` and the unit convection
/// rows of \[A\] (Eq. 12).
struct WakeSolve<'a> {
    sys: &'a LatticeSystem,
    lu: PartialPivLu<f64>,
}

impl<'a> WakeSolve<'a> {
    fn new(sys: &'a LatticeSystem) -> Self {
        let w = &sys.layout;
        let m = w.n_wing;
        let K = &sys.influence;
        let mut Ared = K.subcols(0, m).to_owned();
        for st in &w.strips {
            for j in st.wing.clone() {
                for i in 0..m {
                    Ared[(i, j)] -= K[(i, st.first_wake)];
                }
            }
        }
        WakeSolve {
            sys,
            lu: Ared.partial_piv_lu(),
        }
    }

    /// `A⁻¹ r` (r: n × c).
    fn solve(&self, r: &Mat<f64>) -> Mat<f64> {
        let w = &self.sys.layout;
        let (m, n) = (w.n_wing, r.nrows());
        let K = &self.sys.influence;
        let mut wing = r.subrows(0, m) - K.subcols(m, n - m) * r.subrows(m, n - m);
        self.lu.solve_in_place(wing.as_mut());
        let mut y = r.clone();
        y.subrows_mut(0, m).copy_from(&wing);
        for st in &w.strips {
            for c in 0..r.ncols() {
                let t: f64 = st.wing.clone().map(|i| wing[(i, c)]).sum();
                y[(st.first_wake, c)] -= t;
            }
        }
        y
    }

    /// `B y` (y: n × c) from the wake rows of \[B\] (Eq. 12: wing rows
    /// zero; `−T_s` on the shedding row, `−Γ_w(k−1)` on convection rows,
    /// `−αΓ_wN` on the last).
    fn b_times(&self, y: &Mat<f64>) -> Mat<f64> {
        let w = &self.sys.layout;
        let mut out = Mat::<f64>::zeros(y.nrows(), y.ncols());
        for st in &w.strips {
            let (w1, N) = (st.first_wake, st.n_wake);
            for c in 0..y.ncols() {
                let t: f64 = st.wing.clone().map(|i| y[(i, c)]).sum();
                out[(w1, c)] = -t;
                for k in 1..N {
                    out[(w1 + k, c)] = -y[(w1 + k - 1, c)];
                }
                out[(w1 + N - 1, c)] -= w.relaxation * y[(w1 + N - 1, c)];
            }
        }
        out
    }
}

impl LatticeTransfer {
    /// Eliminate the wake of an operator that carries its delay-line
    /// layout ([`LatticeSystem::from_operator`], then [`LatticeTransfer::new`]).
    pub fn from_operator(op: &AeroOperator) -> Result<Self> {
        Self::new(&LatticeSystem::from_operator(op)?)
    }

    /// Eliminate the wake of the lattice `sys`: one LU of the wing block
    /// K_ww (M × M) and the products of the module doc; the feed-through
    /// from `B_in = A⁻¹[E_v, E_s]` and `M_a B_in = −A⁻¹ B B_in` through the
    /// wake rows ([`WakeSolve`], one more M × M factorisation), never the
    /// n × n `A⁻¹B`.
    ///
    /// Errors: [`Error::Input`] if the layout does not tile the lattice's
    /// state; [`Error::Singular`] for a singular K_ww or A.
    pub fn new(sys: &LatticeSystem) -> Result<Self> {
        let w = &sys.layout;
        let n = sys.n_gamma();
        check_layout(n, w).map_err(|why| Error::input("aero operator", why))?;
        let m = w.n_wing;
        let nw = n - m;
        let ns = w.strips.len();
        let R = sys.n_modes();
        let Kww = sys.influence.subcols(0, m).to_owned();
        let lu = Kww.partial_piv_lu();
        let mut J = sys.influence.subcols(m, nw).to_owned();
        lu.solve_in_place(J.as_mut());
        // [E_v, E_s] (n × 2R): the inputs u = (ν̇, Uν).
        let Ein = Mat::<f64>::from_fn(n, 2 * R, |i, j| {
            if j < R {
                sys.E_velocity[(i, j)]
            } else {
                sys.E_slope[(i, j - R)]
            }
        });
        let E = Ein.subrows(0, m).to_owned();
        let mut X = E.clone();
        lu.solve_in_place(X.as_mut());
        let finite =
            |M: &Mat<f64>| (0..M.ncols()).all(|j| (0..M.nrows()).all(|i| M[(i, j)].is_finite()));
        let resid = &Kww * &X - &E;
        if !(finite(&J) && finite(&X))
            || resid.norm_l2() > 1e-8 * (Kww.norm_l2() * X.norm_l2()).max(f64::MIN_POSITIVE)
        {
            return Err(Error::Singular {
                what: "wing influence block K_ww of Eq. (12)".into(),
            });
        }
        let a = WakeSolve::new(sys);
        let Bin = a.solve(&Ein);
        let MaBin = -a.solve(&a.b_times(&Bin));
        if !(finite(&Bin) && finite(&MaBin)) {
            return Err(Error::Singular {
                what: "lattice matrix A of Eq. (14)".into(),
            });
        }
        let strip_sum = |M: &Mat<f64>| {
            Mat::<f64>::from_fn(ns, M.ncols(), |s, j| {
                w.strips[s].wing.clone().map(|i| M[(i, j)]).sum()
            })
        };
        let SJ = strip_sum(&J);
        let SX = strip_sum(&X);
        let Fp = sys.F_next.subcols(0, m);
        let Fm = sys.F_prev.subcols(0, m);
        let strips: Vec<(usize, usize)> = w
            .strips
            .iter()
            .map(|st| (st.first_wake - m, st.n_wake))
            .collect();
        let (W, FJ1) = output_rows(&(Fp * &J), &(Fm * &J), &strips, w.relaxation);
        let z_stride = padded(ns + R);
        Ok(LatticeTransfer {
            panel_length: sys.panel_length,
            n_wing: m,
            n_wake: nw,
            strips,
            relaxation: w.relaxation,
            Z: stack_columns(&SJ, &W, z_stride),
            z_rows: ns + R,
            z_stride,
            FJ1,
            SX: row_major(&SX),
            PXp: Fp * &X,
            PXm: Fm * &X,
            D0: &sys.F_next * &MaBin + &sys.F_prev * &Bin,
            D1: &sys.F_next * &Bin,
        })
    }

    /// The same lattice in new modal coordinates ν, `q = T ν` (T: N × R):
    /// inputs through `diag(T, T)`, outputs through Tᵀ; nothing refactored.
    pub fn project(&self, T: &Mat<f64>) -> Result<LatticeTransfer> {
        let N = self.D0.nrows();
        if T.nrows() != N {
            return Err(Error::input(
                "modes",
                format!("a basis of {} rows for a lattice of {N} modes", T.nrows()),
            ));
        }
        let ns = self.strips.len();
        let R = T.ncols();
        let TT = modal_pair(T);
        let Tt = T.transpose();
        let sx = Mat::<f64>::from_fn(ns, 2 * N, |i, j| self.SX[i * 2 * N + j]);
        let (rows, stride) = (self.z_rows, self.z_stride);
        let part = |r0: usize, nr: usize| {
            Mat::<f64>::from_fn(nr, self.n_wake, |i, e| self.Z[e * stride + r0 + i])
        };
        debug_assert_eq!(rows, ns + N);
        let z_stride = padded(ns + R);
        let Z = stack_columns(&part(0, ns), &(Tt * part(ns, N)), z_stride);
        Ok(LatticeTransfer {
            panel_length: self.panel_length,
            n_wing: self.n_wing,
            n_wake: self.n_wake,
            strips: self.strips.clone(),
            relaxation: self.relaxation,
            Z,
            z_rows: ns + R,
            z_stride,
            FJ1: Tt * &self.FJ1,
            SX: row_major(&(sx * &TT)),
            PXp: Tt * &self.PXp * &TT,
            PXm: Tt * &self.PXm * &TT,
            D0: Tt * &self.D0 * &TT,
            D1: Tt * &self.D1 * &TT,
        })
    }

    /// Order of the lattice it represents exactly (wing + wake elements).
    pub fn order(&self) -> usize {
        self.n_wing + self.n_wake
    }

    /// Scratch space of [`LatticeTransfer::transfer_simd`] for this
    /// lattice.
    pub(crate) fn work(&self) -> TransferWork {
        let ns = self.strips.len();
        let R = self.D0.nrows();
        let longest = self.strips.iter().map(|s| s.1).max().unwrap_or(0);
        TransferWork {
            coef: Vec::with_capacity(longest),
            out: vec![0.0; 4 * self.z_stride],
            V: Split::zeros(self.z_rows * ns),
            Vd: Split::zeros(self.z_rows * ns),
            Ct: Split::zeros(ns * ns),
            perm: vec![0; ns],
            At: Split::zeros(ns * padded(R)),
            Bt: Split::zeros(ns * padded(R)),
        }
    }

    /// Whether the scratch space `w` was made by [`LatticeTransfer::work`]
    /// of a lattice of this one's sizes.
    pub(crate) fn fits(&self, w: &TransferWork) -> bool {
        let ns = self.strips.len();
        w.perm.len() == ns
            && w.out.len() == 4 * self.z_stride
            && w.V.re.len() == self.z_rows * ns
            && w.At.re.len() == ns * padded(self.D0.nrows())
    }

    /// `G(z) = H(z) − D₀ − z D₁` and `dG/dz` into `G`, `Gd` (R × 2R each,
    /// row-major, from the inputs `(ν̇, Uν)` to the generalized forces
    /// per ρU, in step units; module doc), with the scratch `w` of
    /// [`LatticeTransfer::work`], in the instruction set `simd`: per strip
    /// the wake sums `[S V; zF₊V + F₋V]` and their z-derivative, then
    /// with `A = zF₊V + F₋V` and `Ã = A C⁻¹` (a solve with Cᵀ),
    /// `H = zF₊X + F₋X − Ã S X` and `H′ = F₊X − (A′ − Ã S V′) C⁻¹ S X`.
    #[inline(always)]
    pub(crate) fn transfer_simd<S: pulp::Simd>(
        &self,
        simd: S,
        z: c64,
        w: &mut TransferWork,
        G: &mut Split,
        Gd: &mut Split,
    ) {
        let ns = self.strips.len();
        let R = self.D0.nrows();
        let (rows, stride) = (self.z_rows, self.z_stride);
        let one = c64::new(1.0, 0.0);
        // The coefficients depend on the strip only through its wake length
        // N: consecutive strips of one length (a component's) share them.
        let mut coef_length = None;
        for (s, &(col0, nk)) in self.strips.iter().enumerate() {
            if coef_length != Some(nk) {
                w.coef.clear();
                let coef = &mut w.coef;
                for_each_coefficient(z, nk, self.relaxation, |_, c, cd| {
                    coef.push([c.re, c.im, cd.re, cd.im]);
                });
                coef_length = Some(nk);
            }
            pulp::WithSimd::with_simd(
                StripSums {
                    cols: &self.Z[col0 * stride..(col0 + nk) * stride],
                    stride,
                    coef: &w.coef,
                    out: &mut w.out,
                },
                simd,
            );
            let (out, c) = (&w.out, s * rows..(s + 1) * rows);
            w.V.re[c.clone()].copy_from_slice(&out[..rows]);
            w.V.im[c.clone()].copy_from_slice(&out[stride..stride + rows]);
            w.Vd.re[c.clone()].copy_from_slice(&out[2 * stride..2 * stride + rows]);
            w.Vd.im[c].copy_from_slice(&out[3 * stride..3 * stride + rows]);
        }
        // With A = zF₊V + F₋V (R × n_s; entry (i, s) of strip s: (1 − z)
        // F₊J_1 + Σ c_k W_k, module doc) and Ã = A C⁻¹:
        //   H − zF₊X − F₋X = −A C⁻¹ S X = −Ã S X,
        //   its z-derivative −(A′ − Ã S V′) C⁻¹ S X
        // (C⁻¹′ = −C⁻¹ S V′ C⁻¹). Both products with C⁻¹ are solves with
        // Cᵀ = I + (S V)ᵀ from the right: n_s × R blocks, row-major, one
        // vector operation over the R outputs per elimination step.
        let m = 2 * R;
        let Rw = padded(R);
        let omz = one - z;
        for i in 0..ns {
            let row = i * ns..(i + 1) * ns;
            w.Ct.re[row.clone()].copy_from_slice(&w.V.re[i * rows..i * rows + ns]);
            w.Ct.im[row].copy_from_slice(&w.V.im[i * rows..i * rows + ns]);
            w.Ct.re[i * ns + i] += 1.0;
            for r in 0..R {
                let (f, v) = (self.FJ1[(r, i)], i * rows + ns + r);
                w.At.set(i * Rw + r, omz * f + w.V.get(v));
                w.Bt.set(i * Rw + r, w.Vd.get(v) - f);
            }
        }
        smallmat::lu_in_place(simd, &mut w.Ct, ns, &mut w.perm);
        smallmat::lu_solve(simd, &w.Ct, ns, &w.perm, &mut w.At);
        // B′ᵀ = A′ᵀ − (S V′)ᵀ Ãᵀ: row s less Σ_k (S V′)_{k s} Ãᵀ_k. Rows of
        // whole vectors are summed in registers (the same fused operations
        // in the same order as the caxpy per term below).
        let vectors = |width: usize| {
            if width.is_multiple_of(S::F64_LANES) {
                width / S::F64_LANES
            } else {
                0
            }
        };
        for s in 0..ns {
            let b = s * Rw..(s + 1) * Rw;
            let (br, bi) = (&mut w.Bt.re[b.clone()], &mut w.Bt.im[b]);
            let vd = &w.Vd;
            let terms = smallmat::Rows::<S, _> {
                terms: ns,
                a: |k: usize| vd.get(s * rows + k),
                xr: S::as_simd_f64s(&w.At.re).0,
                xi: S::as_simd_f64s(&w.At.im).0,
            };
            let (brv, biv) = (S::as_mut_simd_f64s(br).0, S::as_mut_simd_f64s(bi).0);
            if smallmat::with_vectors!(vectors(Rw), caxpy_sum::<S>(simd, brv, biv, &terms)) {
                continue;
            }
            for k in 0..ns {
                let a = k * Rw..(k + 1) * Rw;
                let svd = w.Vd.get(s * rows + k);
                smallmat::caxpy(simd, br, bi, &w.At.re[a.clone()], &w.At.im[a], svd);
            }
        }
        smallmat::lu_solve(simd, &w.Ct, ns, &w.perm, &mut w.Bt);
        // G = H − D₀ − z D₁ and G′ (R × 2R, row-major).
        for i in 0..R {
            let r = i * m..(i + 1) * m;
            let (gr, gi) = (&mut G.re[r.clone()], &mut G.im[r.clone()]);
            let (gdr, gdi) = (&mut Gd.re[r.clone()], &mut Gd.im[r]);
            for j in 0..m {
                let (pp, pm) = (self.PXp[(i, j)], self.PXm[(i, j)]);
                let (d0, d1) = (self.D0[(i, j)], self.D1[(i, j)]);
                let g = z * (pp - d1) + (pm - d0);
                gr[j] = g.re;
                gi[j] = g.im;
                gdr[j] = pp - d1;
                gdi[j] = 0.0;
            }
            let sx = S::as_simd_f64s(&self.SX).0;
            let (at, bt) = (&w.At, &w.Bt);
            let g = smallmat::Rows::<S, _>::real(ns, |s: usize| at.get(s * Rw + i), sx);
            let (grv, giv) = (S::as_mut_simd_f64s(gr).0, S::as_mut_simd_f64s(gi).0);
            if smallmat::with_vectors!(vectors(m), caxpy_real_sum::<S>(simd, grv, giv, &g)) {
                let gd = smallmat::Rows::<S, _>::real(ns, |s: usize| bt.get(s * Rw + i), sx);
                let (gdrv, gdiv) = (S::as_mut_simd_f64s(gdr).0, S::as_mut_simd_f64s(gdi).0);
                smallmat::with_vectors!(vectors(m), caxpy_real_sum::<S>(simd, gdrv, gdiv, &gd));
                continue;
            }
            for s in 0..ns {
                let sx = &self.SX[s * m..(s + 1) * m];
                smallmat::caxpy_real(simd, gr, gi, sx, w.At.get(s * Rw + i));
                smallmat::caxpy_real(simd, gdr, gdi, sx, w.Bt.get(s * Rw + i));
            }
        }
    }

    /// `G(z) = H(z) − D₀ − z D₁` and `dG/dz` (R × 2R each, from the inputs
    /// `(ν̇, Uν)` to the generalized forces per ρU, in step units; module
    /// doc; [`LatticeTransfer::transfer_simd`] into new matrices).
    pub fn transfer(&self, z: c64) -> (Mat<c64>, Mat<c64>) {
        struct Eval<'a>(&'a LatticeTransfer, c64);
        impl pulp::WithSimd for Eval<'_> {
            type Output = (Split, Split);
            #[inline(always)]
            fn with_simd<S: pulp::Simd>(self, simd: S) -> (Split, Split) {
                let (t, z) = (self.0, self.1);
                let R = t.D0.nrows();
                let (mut g, mut gd) = (Split::zeros(2 * R * R), Split::zeros(2 * R * R));
                t.transfer_simd(simd, z, &mut t.work(), &mut g, &mut gd);
                (g, gd)
            }
        }
        let R = self.D0.nrows();
        let (g, gd) = pulp::Arch::new().dispatch(Eval(self, z));
        (
            Mat::from_fn(R, 2 * R, |i, j| g.get(i * 2 * R + j)),
            Mat::from_fn(R, 2 * R, |i, j| gd.get(i * 2 * R + j)),
        )
    }
}

/// Scratch space of [`LatticeTransfer::transfer_simd`] (the wake sums, the
/// strip system and its solutions, split complex), made once
/// per Newton workspace by [`LatticeTransfer::work`].
pub(crate) struct TransferWork {
    coef: Vec<[f64; 4]>,
    out: Vec<f64>,
    /// `[S V; zF₊V + F₋V]` ((n_s + R) × n_s), strip s's column at
    /// `s (n_s + R)`.
    V: Split,
    /// Its z-derivative.
    Vd: Split,
    /// `Cᵀ = I + (S V)ᵀ` (n_s × n_s, row-major), then its LU factors.
    Ct: Split,
    perm: Vec<usize>,
    /// `Aᵀ`, then `Ãᵀ = C⁻ᵀ Aᵀ` (n_s × R, row-major with
    /// [`padded`]`(R)` entries per row, the padding zero throughout: the
    /// solves and the update act column by column), `A = zF₊V + F₋V`.
    At: Split,
    /// `B′ᵀ = A′ᵀ − (S V′)ᵀ Ãᵀ`, then `C⁻ᵀ B′ᵀ` (n_s × R, stored as `At`).
    Bt: Split,
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::aero::operator::{LatticeMap, WakeStrip};

    /// A small lattice-shaped operator: strips of 3 and 2 wing elements with
    /// wakes of 4 and 1 elements (the N = 1 special case), random influence
    /// rows, α = 0.9, inputs and forces on the wing only.
    pub(crate) fn delay_line_operator() -> AeroOperator {
        let h = |i: usize, j: usize, s: u64| {
            let x = ((i * 7919 + j * 104_729) as u64 ^ s).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let strips = vec![
            WakeStrip {
                wing: 0..3,
                first_wake: 5,
                n_wake: 4,
            },
            WakeStrip {
                wing: 3..5,
                first_wake: 9,
                n_wake: 1,
            },
        ];
        let (m, n, R, alpha) = (5, 10, 2, 0.9);
        let mut A = Mat::<f64>::zeros(n, n);
        let mut B = Mat::<f64>::zeros(n, n);
        for i in 0..m {
            for j in 0..n {
                A[(i, j)] = if i == j { 3.0 } else { h(i, j, 1) };
            }
        }
        for st in &strips {
            let w1 = st.first_wake;
            A[(w1, w1)] = 1.0;
            for j in st.wing.clone() {
                A[(w1, j)] = 1.0;
                B[(w1, j)] = -1.0;
            }
            for k in 1..st.n_wake {
                A[(w1 + k, w1 + k)] = 1.0;
                B[(w1 + k, w1 + k - 1)] = -1.0;
            }
            B[(w1 + st.n_wake - 1, w1 + st.n_wake - 1)] -= alpha;
        }
        let wing = |s: u64| Mat::from_fn(n, R, move |i, j| if i < m { h(i, j, s) } else { 0.0 });
        let force = |s: u64| Mat::from_fn(R, n, move |i, j| if j < m { h(i, j, s) } else { 0.0 });
        AeroOperator {
            panel_length: 0.01,
            A,
            B,
            E_velocity: wing(3),
            E_slope: wing(4),
            F_next: force(5),
            F_prev: force(6),
            wake: Some(WakeLayout {
                n_wing: m,
                strips,
                relaxation: alpha,
            }),
        }
    }

    /// `G(z) = F_g (zI − M_a)⁻¹ M_a B_in` densely.
    fn dense_transfer(pre: &LatticeMap, z: c64) -> Mat<c64> {
        let n = pre.n_gamma();
        let zM = Mat::<c64>::from_fn(n, n, |i, j| {
            let d = if i == j { z } else { c64::new(0.0, 0.0) };
            d - pre.Ma[(i, j)]
        });
        let lu = zM.partial_piv_lu();
        let MB = to_complex(&(&pre.Ma * pre.input_map()));
        to_complex(&pre.Fg) * lu.solve(&MB)
    }

    /// The eliminated transfer function and its derivative equal the dense
    /// full-order ones (and survive a modal projection).
    #[test]
    fn eliminated_wake_matches_dense_lattice() {
        let pre = LatticeMap::new(&delay_line_operator()).unwrap();
        let T = Mat::<f64>::from_fn(2, 2, |i, j| [[0.8, 0.3], [-0.2, 1.1]][i][j]);
        let exact = LatticeTransfer::from_operator(&delay_line_operator()).unwrap();
        for (x, p) in [
            (exact.clone(), pre.clone()),
            (exact.project(&T).unwrap(), pre.project(&T).unwrap()),
        ] {
            for z in [
                c64::new(0.95, 0.2),
                c64::new(-0.3, 0.8),
                c64::new(1.0, 0.0),
                c64::new(0.4, -0.1),
            ] {
                let (G, Gd) = x.transfer(z);
                let Gf = dense_transfer(&p, z);
                let h = 1e-6;
                let Gp = dense_transfer(&p, z + h);
                let Gm = dense_transfer(&p, z - h);
                let scale = Gf.norm_l2();
                assert!((&G - &Gf).norm_l2() < 1e-12 * scale, "G at {z}");
                let fd = Mat::<c64>::from_fn(G.nrows(), G.ncols(), |i, j| {
                    (Gp[(i, j)] - Gm[(i, j)]) / (2.0 * h)
                });
                assert!((&Gd - &fd).norm_l2() < 1e-7 * fd.norm_l2(), "G' at {z}");
            }
        }
    }

    /// A layout that does not tile the state, or none, is refused.
    #[test]
    fn wrong_layout_is_an_input_error() {
        let mut op = delay_line_operator();
        if let Some(w) = op.wake.as_mut() {
            w.strips[1].n_wake += 1;
        }
        let err = LatticeTransfer::from_operator(&op).unwrap_err();
        assert!(err.to_string().contains("states"), "{err}");
        op.wake = None;
        assert!(LatticeTransfer::from_operator(&op).is_err());
    }
}
