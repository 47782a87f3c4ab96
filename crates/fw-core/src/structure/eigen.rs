//! Lowest eigenpairs of the sparse symmetric-definite pencil `K φ = λ M φ`
//! (λ = ω² [rad²/s²]) by block shift-invert Lanczos.
//!
//! With a shift σ < 0, `A = K − σM` is positive definite even when K is
//! singular (free plate), and is factored once by faer's sparse Cholesky
//! (symbolic and numeric phases). The operator `Op = A⁻¹ M` is self-adjoint
//! in the M-inner product `⟨x, y⟩ = xᵀ M y`; its eigenvalues
//! `θ = 1/(λ − σ)` are largest for the smallest λ, where the Krylov space
//! converges first. The basis `Q` of the block Krylov space is kept
//! M-orthonormal by full re-orthogonalisation (classical Gram–Schmidt, twice)
//! and M-orthogonal to a given set of exact eigenvectors (the rigid-body
//! modes, "deflation"). Rayleigh–Ritz on `H = Qᵀ M Op Q` gives Ritz pairs;
//! a pair is converged when its true residual satisfies
//! `‖K φ − λ M φ‖₂ ≤ tol · ‖K φ‖₂`. When the basis reaches `max_vectors`
//! without convergence, it is thick-restarted from the best Ritz vectors.
//! A block size b > 1 finds eigenvalues of multiplicity up to b (symmetric
//! plates have double modes).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymbolicCholeskyRaw, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Mat, MatMut, MatRef, Side};

use crate::error::{Error, Result};

/// Knobs of the shift-invert Lanczos solver (a pair that stalls above
/// `tolerance` but at most [`STALL_ACCEPT`] is accepted, see [`stalled`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LanczosParams {
    /// Relative residual tolerance `‖Kφ − λMφ‖₂ / ‖Kφ‖₂` [-]. Default 1e-7:
    /// on the thin (h = 0.254 mm) 30 × 30 Duke plates the residual of the
    /// tenth elastic mode stalls near 1e-8, the rounding floor of the
    /// shift-invert solve (cond(K − σM) ≈ 1e9–1e11), so 1e-8 cannot be
    /// guaranteed; 1e-7 still gives eigenvalues to ≈ 1e-12 relative
    /// (tested against the dense reference in the unit tests).
    pub tolerance: f64,
    /// Largest Krylov basis before a restart; 0 selects
    /// `max(3 n_wanted, n_wanted + 6 b) + 20` (capped by the problem size).
    /// Default 0.
    pub max_vectors: usize,
    /// Block size b (≥ 1), the largest eigenvalue multiplicity found
    /// reliably. Default 3.
    pub block_size: usize,
    /// Thick restarts allowed before [`Error::NoConvergence`]. Default 25.
    pub max_restarts: usize,
    /// Shift σ [rad²/s²], must be negative; `None` picks
    /// `σ = −D / (ρh L⁴)` with L the larger of span and root chord, well
    /// below the first elastic eigenvalue of any plate. Default `None`.
    pub shift: Option<f64>,
    /// Seed of the random start block. Default 0x5EED.
    pub seed: u64,
}

impl Default for LanczosParams {
    fn default() -> Self {
        LanczosParams {
            tolerance: 1e-7,
            max_vectors: 0,
            block_size: 3,
            max_restarts: 25,
            shift: None,
            seed: 0x5EED,
        }
    }
}

/// Converged eigenpairs, ascending in λ.
#[derive(Debug, Clone)]
pub struct EigenSolution {
    /// Eigenvalues λ = ω² [rad²/s²].
    pub lambda: Vec<f64>,
    /// M-normalised eigenvectors (equation numbering).
    pub vectors: Vec<Vec<f64>>,
    /// Relative residuals ‖Kφ − λMφ‖₂ / ‖Kφ‖₂ [-].
    pub residuals: Vec<f64>,
    /// Krylov vectors generated in all (operator applications).
    pub operator_applications: usize,
    /// Thick restarts used.
    pub restarts: usize,
}

/// y = A x for a symmetric sparse matrix stored in full (both triangles,
/// as K and M are): `y_j = Σ_i A_ij x_i`, one gather over column j each
/// (no scattered writes), summed in storage order from −0.0 (as
/// `Iterator::sum`). Two columns are summed side by side (two independent
/// chains of additions, the same terms in the same order per column).
pub fn spmv(A: SparseColMatRef<'_, usize, f64>, x: &[f64], y: &mut [f64]) {
    let sym = A.symbolic();
    let col = |j: usize| (sym.row_idx_of_col_raw(j), A.val_of_col(j));
    let n = A.ncols().min(y.len());
    let mut pairs = y[..n].chunks_exact_mut(2);
    for (jp, yp) in pairs.by_ref().enumerate() {
        let ((r0, v0), (r1, v1)) = (col(2 * jp), col(2 * jp + 1));
        let len = r0.len().min(r1.len());
        let (mut s0, mut s1) = (-0.0, -0.0);
        for (((&i0, &a0), &i1), &a1) in r0[..len]
            .iter()
            .zip(&v0[..len])
            .zip(&r1[..len])
            .zip(&v1[..len])
        {
            s0 += a0 * x[i0];
            s1 += a1 * x[i1];
        }
        let rest = |s: f64, r: &[usize], v: &[f64]| {
            r[len..]
                .iter()
                .zip(&v[len..])
                .fold(s, |s, (&i, &a)| s + a * x[i])
        };
        yp[0] = rest(s0, r0, v0);
        yp[1] = rest(s1, r1, v1);
    }
    let done = n - pairs.into_remainder().len();
    for (j, yj) in y.iter_mut().enumerate().take(n).skip(done) {
        let (r, v) = col(j);
        *yj = r.iter().zip(v).map(|(&i, &a)| a * x[i]).sum();
    }
}

/// The pencil (K, M): symmetric sparse matrices of one size stored in full,
/// with whether they have one sparsity pattern (column pointers and row
/// indices, no per-column counts), as the assembled plate matrices do.
#[derive(Clone, Copy)]
pub(super) struct Pencil<'a> {
    K: SparseColMatRef<'a, usize, f64>,
    M: SparseColMatRef<'a, usize, f64>,
    pub(super) shared: bool,
}

impl<'a> Pencil<'a> {
    pub(super) fn new(
        K: SparseColMatRef<'a, usize, f64>,
        M: SparseColMatRef<'a, usize, f64>,
    ) -> Self {
        let (k, m) = (K.symbolic(), M.symbolic());
        let shared = k.nrows() == m.nrows()
            && k.ncols() == m.ncols()
            && k.col_nnz().is_none()
            && m.col_nnz().is_none()
            && k.col_ptr() == m.col_ptr()
            && k.row_idx() == m.row_idx();
        Pencil { K, M, shared }
    }

    /// `Kx = K x` and `Mx = M x`: in one pass over the shared pattern, else
    /// by two [`spmv`]; each sum is accumulated as in [`spmv`] (same terms,
    /// same order), so both ways give the same bits.
    pub(super) fn apply(&self, x: &[f64], Kx: &mut [f64], Mx: &mut [f64]) {
        let (K, M) = (self.K, self.M);
        if !self.shared {
            spmv(K, x, Kx);
            spmv(M, x, Mx);
            return;
        }
        let sym = K.symbolic();
        for (j, (kj, mj)) in Kx.iter_mut().zip(Mx.iter_mut()).enumerate().take(K.ncols()) {
            let (mut sk, mut sm) = (-0.0, -0.0);
            for ((&i, &k), &m) in sym
                .row_idx_of_col_raw(j)
                .iter()
                .zip(K.val_of_col(j))
                .zip(M.val_of_col(j))
            {
                sk += k * x[i];
                sm += m * x[i];
            }
            *kj = sk;
            *mj = sm;
        }
    }

    /// [`relative_residual`] of (λ, v).
    fn residual(&self, lam: f64, v: &[f64], Kx: &mut [f64], Mx: &mut [f64]) -> f64 {
        self.apply(v, Kx, Mx);
        let r: f64 = Kx
            .iter()
            .zip(Mx.iter())
            .map(|(a, b)| (a - lam * b).powi(2))
            .sum::<f64>()
            .sqrt();
        r / norm(Kx).max(lam.abs() * norm(Mx)).max(f64::MIN_POSITIVE)
    }
}

/// The lower triangle (i ≥ j) of `K + s M` for sparse K, M of one size,
/// assembled column by column: `K_ij + s M_ij` where both have an entry,
/// `K_ij` or `s M_ij` where one has (the sum of two terms does not depend
/// on their order).
pub(super) fn shifted_lower(
    K: SparseColMatRef<'_, usize, f64>,
    M: SparseColMatRef<'_, usize, f64>,
    s: f64,
) -> SparseColMat<usize, f64> {
    let n = K.ncols();
    let cap = K.compute_nnz() / 2 + n;
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(cap);
    let mut val = Vec::with_capacity(cap);
    let mut column: Vec<(usize, f64)> = Vec::new();
    col_ptr.push(0);
    for j in 0..n {
        column.clear();
        for (mat, scale) in [(K, 1.0), (M, s)] {
            let rows = mat.symbolic().row_idx_of_col_raw(j);
            for (&i, &v) in rows.iter().zip(mat.val_of_col(j)) {
                if i >= j {
                    column.push((i, scale * v));
                }
            }
        }
        column.sort_unstable_by_key(|e| e.0);
        for &(i, v) in &column {
            if row_idx.len() > col_ptr[j] && row_idx.last() == Some(&i) {
                if let Some(last) = val.last_mut() {
                    *last += v;
                }
            } else {
                row_idx.push(i);
                val.push(v);
            }
        }
        col_ptr.push(row_idx.len());
    }
    SparseColMat::new(
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
        val,
    )
}

/// `max(‖M‖₁, ‖M‖∞)` (largest column and row sums of |M_ij|), which bounds
/// `|x|ᵀ |M| |x| ≤ ‖ |M| ‖₂ ‖x‖₂² ≤ max(‖M‖₁, ‖M‖∞) ‖x‖₂²`.
pub(super) fn abs_norm_bound(M: SparseColMatRef<'_, usize, f64>) -> f64 {
    let sym = M.symbolic();
    let mut rows = vec![0.0f64; M.nrows()];
    let mut worst = 0.0f64;
    for j in 0..M.ncols() {
        let mut col = 0.0;
        for (&i, &v) in sym.row_idx_of_col_raw(j).iter().zip(M.val_of_col(j)) {
            col += v.abs();
            rows[i] += v.abs();
        }
        worst = worst.max(col);
    }
    rows.into_iter().fold(worst, f64::max)
}

/// An upper bound of the computed M-norm `√max(xᵀ (M x), 0)` of x, by
/// [`spmv`] and [`dot`] (any summation order), from `r` =
/// [`abs_norm_bound`] of M: `√(2 r xᵀx)`. The computed `xᵀ(Mx)` is at most
/// `(1 + γ)·|x|ᵀ|M||x|`, γ ≈ (n + nnz per column)·ε ≪ 1, and the factor 2
/// covers that and the rounding of `r` and `xᵀx`. NaN (no bound) when
/// `xᵀx` is not a normal number well above the underflow range, where the
/// rounding bound does not hold.
pub(super) fn mass_norm_bound(r: f64, x: &[f64]) -> f64 {
    let xx = dot(x, x);
    if xx.is_finite() && xx > 1e-250 {
        (2.0 * r * xx).sqrt()
    } else {
        f64::NAN
    }
}

/// `aᵀb` with four vector accumulators, vectorised with the instruction set
/// of the running CPU (pulp: AVX2 with FMA where present, scalar
/// otherwise); deterministic for a given CPU.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    struct Dot<'a>(&'a [f64], &'a [f64]);
    impl pulp::WithSimd for Dot<'_> {
        type Output = f64;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, simd: S) -> f64 {
            let n = self.0.len().min(self.1.len());
            let (a, at) = S::as_simd_f64s(&self.0[..n]);
            let (b, bt) = S::as_simd_f64s(&self.1[..n]);
            let mut acc = [simd.splat_f64s(0.0); 4];
            let mut i = 0;
            while i + 4 <= a.len() {
                for j in 0..4 {
                    acc[j] = simd.mul_add_e_f64s(a[i + j], b[i + j], acc[j]);
                }
                i += 4;
            }
            for (x, y) in a[i..].iter().zip(&b[i..]) {
                acc[0] = simd.mul_add_e_f64s(*x, *y, acc[0]);
            }
            let s = simd.add_f64s(simd.add_f64s(acc[0], acc[1]), simd.add_f64s(acc[2], acc[3]));
            simd.reduce_sum_f64s(s) + at.iter().zip(bt).map(|(x, y)| x * y).sum::<f64>()
        }
    }
    pulp::Arch::new().dispatch(Dot(a, b))
}

/// Relative residual `|K v − λ M v| / max(|K v|, |λ| |M v|)` of an
/// approximate eigenpair (λ, v) of the pencil (K, M); `Kx`, `Mx` are
/// workspace of the pencil's size.
pub(crate) fn relative_residual(
    K: SparseColMatRef<'_, usize, f64>,
    M: SparseColMatRef<'_, usize, f64>,
    lam: f64,
    v: &[f64],
    Kx: &mut [f64],
    Mx: &mut [f64],
) -> f64 {
    Pencil::new(K, M).residual(lam, v, Kx, Mx)
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// `y ← y + α x` element by element (a product, then a sum: no fused
/// multiply-add, so the vectorised lanes round as the scalar form does),
/// vectorised like [`dot`].
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    struct Axpy<'a>(f64, &'a [f64], &'a mut [f64]);
    impl pulp::WithSimd for Axpy<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, simd: S) {
            let Axpy(alpha, x, y) = self;
            let n = x.len().min(y.len());
            let (xs, xt) = S::as_simd_f64s(&x[..n]);
            let (ys, yt) = S::as_mut_simd_f64s(&mut y[..n]);
            let a = simd.splat_f64s(alpha);
            for (v, x) in ys.iter_mut().zip(xs) {
                *v = simd.add_f64s(*v, simd.mul_f64s(a, *x));
            }
            yt.iter_mut().zip(xt).for_each(|(v, x)| *v += alpha * x);
        }
    }
    pulp::Arch::new().dispatch(Axpy(alpha, x, y))
}

/// Ritz vectors `y_k = Σ_i U[i,k] q_i` of the basis `q_i` for the columns
/// `ks` of U, each accumulated in basis order (`y_k ← y_k + U[i,k] q_i`,
/// i = 0, 1, …, from zero), in row blocks so that a block of every `q_i`
/// is read once for all k.
pub(super) fn ritz_vectors(basis: &[Vec<f64>], U: MatRef<'_, f64>, ks: &[usize]) -> Vec<Vec<f64>> {
    const ROWS: usize = 256;
    let n = basis.first().map_or(0, Vec::len);
    let mut Y = vec![vec![0.0; n]; ks.len()];
    for start in (0..n).step_by(ROWS) {
        let rows = start..(start + ROWS).min(n);
        for (i, q) in basis.iter().enumerate() {
            for (y, &k) in Y.iter_mut().zip(ks) {
                axpy(U[(i, k)], &q[rows.clone()], &mut y[rows.clone()]);
            }
        }
    }
    Y
}

/// xorshift64* uniform in (−1, 1): a reproducible random start block.
pub(super) struct Rng(pub(super) u64);
impl Rng {
    pub(super) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The factored shift-invert operator and its pencil.
pub(super) struct ShiftInvert {
    /// Sparse Cholesky factor `L Lᵀ` of `A = K − σM` (fill-reducing ordering):
    /// symbolic part and values.
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// M-orthonormal vectors to project out, with M times each.
    deflate: Vec<(Vec<f64>, Vec<f64>)>,
}

impl ShiftInvert {
    /// Factor the lower triangle `A` of `K − σM` (faer's sparse Cholesky
    /// with its default ordering and parameters).
    pub(super) fn factor(A: SparseColMatRef<'_, usize, f64>) -> std::result::Result<Self, String> {
        let symbolic = factorize_symbolic_cholesky(
            A.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map_err(|e| format!("{e:?}"))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let par = faer::get_global_parallelism();
        let mut scratch = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| format!("{e:?}"))?;
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut values,
                A,
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .map_err(|e| format!("{e:?}"))?;
        Ok(ShiftInvert {
            symbolic,
            values,
            deflate: Vec::new(),
        })
    }

    /// Remove the deflated directions: x ← x − Σ r (rᵀ M x).
    fn project(&self, x: &mut [f64]) {
        for _ in 0..2 {
            for (r, Mr) in &self.deflate {
                let c = dot(Mr, x);
                axpy(-c, r, x);
            }
        }
    }

    /// `A⁻¹` applied in place to the columns of the column-major `n × k`
    /// matrix `x`.
    fn solve(&self, x: &mut [f64]) {
        let n = self.symbolic.nrows();
        let k = x.len() / n.max(1);
        let par = faer::get_global_parallelism();
        let mut scratch = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(k, par));
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, k),
            par,
            MemStack::new(&mut scratch),
        );
    }

    /// Whether faer chose its simplicial (column by column) factor.
    pub(super) fn is_simplicial(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Simplicial(_))
    }

    /// `w = Op q = (K − σM)⁻¹ M q`, projected, for each given `M q`.
    ///
    /// The simplicial factor solves several right-hand sides in one pass
    /// over L with the operations of the one-column solve, column by
    /// column (faer's sparse triangular solves), so the columns are those
    /// of separate solves; the supernodal one runs dense kernels whose
    /// rounding may depend on the column count and solves them one by one.
    pub(super) fn apply(&self, Mq: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let n = self.symbolic.nrows();
        let mut W: Vec<Vec<f64>> = Vec::with_capacity(Mq.len());
        if self.is_simplicial() {
            let mut x: Vec<f64> = Mq.iter().flatten().copied().collect();
            self.solve(&mut x);
            W.extend(x.chunks_exact(n).map(<[f64]>::to_vec));
        } else {
            for mq in Mq {
                let mut w = mq.clone();
                self.solve(&mut w);
                W.push(w);
            }
        }
        W.iter_mut().for_each(|w| self.project(w));
        W
    }
}

/// Lowest `n_wanted` eigenpairs of `K φ = λ M φ` M-orthogonal to the
/// (M-orthonormal) vectors `deflate`, with shift `sigma < 0`.
///
/// K and M must be symmetric, stored in full (both triangles); the lower
/// triangle of `K − σM` is factored. Errors: [`Error::Singular`] if the
/// factorisation fails (K − σM not positive definite),
/// Residuals at or below this are accepted once they stop improving
/// ([`stalled`]) [-].
pub(crate) const STALL_ACCEPT: f64 = 1e-5;

/// Whether the worst wanted residual has stalled at an attainable level:
/// at most [`STALL_ACCEPT`] and not halved over the last three restarts.
///
/// The residual of a Ritz pair cannot fall below the accuracy of the
/// shift-invert solve, ≈ ε cond(K − σM), which grows with the mesh like
/// the ratio of the highest to the lowest plate eigenvalue (≈ h⁻⁴): on the
/// duke plates at 30 × 30 the tenth mode stalls near 1e-8, at 90 × 90 near
/// 2e-7, above the default tolerance. Such a pair is converged: its
/// eigenvalue error is second order in the residual (≈ 1e-13 relative). A
/// residual that still improves, or one above [`STALL_ACCEPT`], is not.
fn stalled(history: &mut Vec<f64>, worst: f64) -> bool {
    history.push(worst);
    let n = history.len();
    if worst.is_nan() || worst > STALL_ACCEPT || n < 4 {
        return false;
    }
    history[n - 4] < 2.0 * worst
}

/// [`Error::NoConvergence`] after `max_restarts` restarts,
/// [`Error::Input`] (`"n_modes"`) if more modes are asked than exist.
pub fn lowest_eigenpairs(
    K: SparseColMatRef<'_, usize, f64>,
    M: SparseColMatRef<'_, usize, f64>,
    deflate: &[Vec<f64>],
    n_wanted: usize,
    sigma: f64,
    params: &LanczosParams,
) -> Result<EigenSolution> {
    let n = K.nrows();
    let n_avail = n.saturating_sub(deflate.len());
    if n_wanted > n_avail {
        return Err(Error::input(
            "n_modes",
            format!("{n_wanted} modes asked, the model has {n_avail}"),
        ));
    }
    if !(sigma.is_finite() && sigma < 0.0) {
        return Err(Error::input(
            "shift",
            format!("the shift must be negative and finite, got {sigma}"),
        ));
    }
    if !(params.tolerance.is_finite() && params.tolerance > 0.0) {
        return Err(Error::input("tolerance", "must be positive"));
    }
    let empty = EigenSolution {
        lambda: vec![],
        vectors: vec![],
        residuals: vec![],
        operator_applications: 0,
        restarts: 0,
    };
    if n_wanted == 0 {
        return Ok(empty);
    }
    let b = params.block_size.clamp(1, n_avail);
    let max_vectors = if params.max_vectors == 0 {
        (3 * n_wanted).max(n_wanted + 6 * b) + 20
    } else {
        params.max_vectors.max(n_wanted + 2 * b)
    }
    .min(n_avail);

    let pencil = Pencil::new(K, M);
    // A = K − σ M, lower triangle, factored.
    let A = shifted_lower(K, M, -sigma);
    let singular = |e: String| Error::Singular {
        what: format!("Cholesky of K − σM (σ = {sigma:e}): {e}"),
    };
    let mut op = ShiftInvert::factor(A.as_ref()).map_err(singular)?;

    let m_bound = abs_norm_bound(M);
    let mut deflation = Vec::with_capacity(deflate.len());
    for r in deflate {
        let mut Mr = vec![0.0; n];
        spmv(M, r, &mut Mr);
        deflation.push((r.clone(), Mr));
    }
    op.deflate = deflation;

    let mut rng = Rng(params.seed ^ 0x9E37_79B9_7F4A_7C15 | 1);
    let mut Q: Vec<Vec<f64>> = Vec::with_capacity(max_vectors);
    let mut MQ: Vec<Vec<f64>> = Vec::with_capacity(max_vectors);
    let mut W: Vec<Vec<f64>> = Vec::with_capacity(max_vectors);
    let mut P: Vec<Vec<f64>> = (0..b)
        .map(|_| (0..n).map(|_| rng.next()).collect())
        .collect();
    let mut applications = 0usize;
    let mut restarts = 0usize;
    let mut Mx = vec![0.0; n];
    let mut Kx = vec![0.0; n];
    // Rayleigh–Ritz matrix H = Qᵀ M Op Q, cached (row-major, stride
    // `max_vectors`) and extended by the new columns only; columns
    // `h_done..` are stale (reset by a restart).
    let mut Hc = vec![0.0; max_vectors * max_vectors];
    let mut h_done = 0usize;
    // Worst wanted residual at each restart (stall detection).
    let mut worst_history: Vec<f64> = Vec::new();
    // Index (in `order`) of the first unconverged wanted Ritz pair of the
    // last Rayleigh–Ritz step that had one.
    let mut suspect = 0usize;

    loop {
        // --- expand the basis with the candidate block P ---
        let mut added = 0;
        for mut p in P.drain(..) {
            if Q.len() >= max_vectors {
                break;
            }
            for attempt in 0..3 {
                op.project(&mut p);
                // ‖p‖_M before the orthogonalisation, n0, enters only the
                // dependence test below, which a bound n0 ≤ n0_bound decides
                // unless n1 ≤ 1e-8 n0_bound; then n0 itself is formed.
                let p0 = p.clone();
                let n0_bound = mass_norm_bound(m_bound, &p0);
                for _ in 0..2 {
                    for (q, Mq) in Q.iter().zip(&MQ) {
                        let c = dot(Mq, &p);
                        axpy(-c, q, &mut p);
                    }
                }
                op.project(&mut p);
                spmv(M, &p, &mut Mx);
                let n1 = dot(&p, &Mx).max(0.0).sqrt();
                let independent = n1 > 1e-8 * n0_bound || {
                    spmv(M, &p0, &mut Kx);
                    let n0 = dot(&p0, &Kx).max(0.0).sqrt();
                    n1 > 1e-8 * n0
                };
                if independent && n1 > 0.0 && n1.is_finite() {
                    p.iter_mut().for_each(|v| *v /= n1);
                    Mx.iter_mut().for_each(|v| *v /= n1);
                    applications += 1;
                    Q.push(p);
                    MQ.push(Mx.clone());
                    added += 1;
                    break;
                }
                // (Nearly) dependent: an invariant subspace; try a random vector.
                if attempt == 2 {
                    break;
                }
                p = (0..n).map(|_| rng.next()).collect();
            }
        }

        // Op applied to the new block at once (the orthogonalisation above
        // uses Q and MQ only).
        W.extend(op.apply(&MQ[MQ.len() - added..]));

        // --- Rayleigh–Ritz on span(Q) ---
        let m = Q.len();
        if m == 0 {
            return Err(Error::Numerical {
                what: "shift-invert Lanczos: empty Krylov basis".into(),
            });
        }
        // Until the basis holds a block beyond the wanted modes, the Ritz
        // pairs can neither terminate the iteration nor steer a restart:
        // skip Rayleigh–Ritz and keep expanding.
        let exhausted = m >= n_avail || added == 0;
        if m < n_wanted + b && !exhausted && m + b <= max_vectors {
            P = W[m - added..].to_vec();
            continue;
        }
        for j in h_done..m {
            for i in 0..=j {
                let v = 0.5 * (dot(&MQ[i], &W[j]) + dot(&MQ[j], &W[i]));
                Hc[i * max_vectors + j] = v;
                Hc[j * max_vectors + i] = v;
            }
        }
        h_done = m;
        let H = Mat::<f64>::from_fn(m, m, |i, j| Hc[i * max_vectors + j]);
        let evd = H
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| Error::Numerical {
                what: format!("Rayleigh–Ritz eigen-solve: {e:?}"),
            })?;
        let S = evd.S().column_vector();
        let U = evd.U();
        // θ ascending → take from the top (largest θ = smallest λ).
        let order: Vec<usize> = (0..m).rev().filter(|&k| S[k] > 0.0).collect();
        let n_ritz = order.len().min(n_wanted);
        let mut lambda = Vec::with_capacity(n_ritz);
        let mut vectors = Vec::with_capacity(n_ritz);
        let mut residuals = Vec::with_capacity(n_ritz);
        let mut all_converged = n_ritz == n_wanted;
        let converged = |rel: f64| !(rel.is_nan() || rel > params.tolerance);
        // A step that neither restarts (basis full) nor meets an exhausted
        // basis can only stop the iteration, and only if every wanted pair
        // has converged (here m ≥ n_wanted + b: the early expansion above
        // did not apply): the pairs are formed one by one, starting from
        // the last step's first unconverged one (`suspect`, the likeliest
        // to be unconverged still), up to the first unconverged one, which
        // decides that the Krylov step continues and leaves the rest
        // unused. Otherwise all wanted pairs are needed. A pair does not
        // depend on when it is formed.
        if exhausted || m + b > max_vectors {
            vectors = ritz_vectors(&Q, U, &order[..n_ritz]);
            for (idx, (&k, y)) in order.iter().zip(&vectors).enumerate() {
                let rel = pencil.residual(sigma + 1.0 / S[k], y, &mut Kx, &mut Mx);
                if all_converged && !converged(rel) {
                    suspect = idx;
                }
                all_converged &= converged(rel);
                lambda.push(sigma + 1.0 / S[k]);
                residuals.push(rel);
            }
        } else if all_converged {
            let mut pairs: Vec<Option<(f64, Vec<f64>, f64)>> = vec![None; n_ritz];
            for idx in (0..n_ritz).map(|t| (suspect + t) % n_ritz) {
                let (k, lam) = (order[idx], sigma + 1.0 / S[order[idx]]);
                let y = ritz_vectors(&Q, U, &[k]).swap_remove(0);
                let rel = pencil.residual(lam, &y, &mut Kx, &mut Mx);
                pairs[idx] = Some((lam, y, rel));
                if !converged(rel) {
                    all_converged = false;
                    suspect = idx;
                    break;
                }
            }
            if all_converged {
                for (lam, y, rel) in pairs.into_iter().flatten() {
                    lambda.push(lam);
                    vectors.push(y);
                    residuals.push(rel);
                }
            }
        }
        // Converged, with at least one block beyond the wanted modes so that a
        // missing (multiple) eigenvalue has had its chance to appear.
        if (all_converged && (m >= n_wanted + b || exhausted)) || (exhausted && m >= n_wanted) {
            if !all_converged {
                return Err(Error::NoConvergence {
                    what: format!(
                        "shift-invert Lanczos (basis exhausted at {m} vectors, worst residual {:e})",
                        residuals.iter().cloned().fold(0.0, f64::max)
                    ),
                    iterations: applications,
                });
            }
            if lambda.iter().any(|l| !l.is_finite()) {
                return Err(Error::Numerical {
                    what: "non-finite eigenvalue".into(),
                });
            }
            return Ok(EigenSolution {
                lambda,
                vectors,
                residuals,
                operator_applications: applications,
                restarts,
            });
        }

        if m + b > max_vectors || added == 0 {
            // --- stalled at the attainable accuracy: accept ---
            let worst = residuals.iter().cloned().fold(0.0, f64::max);
            if n_ritz == n_wanted && stalled(&mut worst_history, worst) {
                return Ok(EigenSolution {
                    lambda,
                    vectors,
                    residuals,
                    operator_applications: applications,
                    restarts,
                });
            }
            // --- thick restart from the best Ritz vectors ---
            if restarts >= params.max_restarts {
                return Err(Error::NoConvergence {
                    what: format!(
                        "shift-invert Lanczos ({} vectors, {restarts} restarts, worst residual {:e})",
                        max_vectors,
                        residuals.iter().cloned().fold(0.0, f64::max)
                    ),
                    iterations: applications,
                });
            }
            restarts += 1;
            let keep = (n_wanted + b)
                .min(order.len())
                .min(max_vectors.saturating_sub(b))
                .max(1);
            let kept: Vec<usize> = order.iter().take(keep).cloned().collect();
            // The first kept Ritz vectors are the wanted ones just formed.
            let mut newQ = vectors;
            newQ.truncate(keep);
            newQ.extend(ritz_vectors(&Q, U, &kept[newQ.len()..]));
            let newMQ = ritz_vectors(&MQ, U, &kept);
            let newW = ritz_vectors(&W, U, &kept);
            // Next block: the Krylov continuation, Op applied to the newest
            // block, M-orthogonalised against the whole old basis (which
            // contains the kept Ritz vectors). This is the block residual
            // direction shared by all Ritz pairs (thick restart). Using
            // `Op y` of individual Ritz vectors instead fails: for a nearly
            // converged y it lies in span(Q) to ~ its residual, is rejected
            // as dependent and replaced by noise, and the iteration stalls.
            P = W[m - added..].to_vec();
            for p in &mut P {
                for _ in 0..2 {
                    for (q, Mq) in Q.iter().zip(&MQ) {
                        let c = dot(Mq, p);
                        axpy(-c, q, p);
                    }
                }
            }
            while P.len() < b {
                P.push((0..n).map(|_| rng.next()).collect());
            }
            Q = newQ;
            MQ = newMQ;
            W = newW;
            h_done = 0;
        } else {
            // --- block Krylov step: Op applied to the newest block ---
            P = W[m - added..].to_vec();
        }
    }
}

/// Dense reference: all eigenvalues λ of `K φ = λ M φ`, ascending, by
/// Cholesky `M = L Lᵀ`, `C = L⁻¹ K L⁻ᵀ` and a dense symmetric eigen-solve.
///
/// O(n³) time and O(n²) memory: for verification in tests and benchmarks
/// only, never on a production mesh.
pub fn dense_eigenvalues(
    K: SparseColMatRef<'_, usize, f64>,
    M: SparseColMatRef<'_, usize, f64>,
) -> Result<Vec<f64>> {
    let n = K.nrows();
    let dense = |A: SparseColMatRef<'_, usize, f64>| {
        let mut D = Mat::<f64>::zeros(n, n);
        let sym = A.symbolic();
        for j in 0..n {
            for (&i, &v) in sym.row_idx_of_col_raw(j).iter().zip(A.val_of_col(j)) {
                D[(i, j)] += v;
            }
        }
        D
    };
    let Kd = dense(K);
    let Md = dense(M);
    let llt = Md.llt(Side::Lower).map_err(|e| Error::Singular {
        what: format!("dense Cholesky of M: {e:?}"),
    })?;
    let L = llt.L();
    let mut X = Kd;
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(L, X.as_mut(), faer::Par::Seq);
    let mut C = X.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(L, C.as_mut(), faer::Par::Seq);
    let C = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (C[(i, j)] + C[(j, i)]));
    C.self_adjoint_eigenvalues(Side::Lower)
        .map_err(|e| Error::Numerical {
            what: format!("dense symmetric eigen-solve: {e:?}"),
        })
}

#[cfg(test)]
mod stall_tests {
    use super::*;

    /// A residual that stops improving at an attainable level is accepted;
    /// one that still halves every restart, or one above the acceptance
    /// level, is not.
    #[test]
    fn stall_detection() {
        let mut h = Vec::new();
        assert!(![3e-7, 2.5e-7, 2.2e-7].iter().any(|&w| stalled(&mut h, w)));
        assert!(stalled(&mut h, 2.0e-7));
        let mut h = Vec::new();
        assert!(
            ![8e-6, 4e-6, 2e-6, 1e-6, 4e-7]
                .iter()
                .any(|&w| stalled(&mut h, w))
        );
        let mut h = Vec::new();
        assert!(
            ![3e-4, 3e-4, 3e-4, 3e-4, f64::NAN]
                .iter()
                .any(|&w| stalled(&mut h, w))
        );
    }
}
