//! Small dense complex kernels of the fast path's per-speed algebra (the
//! n_s × n_s strip solve of [`crate::aero::transfer`], the 2R × 2R system
//! T(z) of [`crate::aeroelastic::condensed`]): LU with partial pivoting,
//! its solves and `y ← y − a x` on split-complex row-major storage
//! ([`Split`]) that the caller owns, so that a Newton run evaluates T(z)
//! without allocating. A block of right-hand sides is stored with each
//! row's entries contiguous: every elimination step and every product
//! term is one vector operation over the block's columns (the 2R inputs
//! of T(z) and G(z), the R outputs of the strip solves).
//!
//! The vector kernels are generic over the instruction set (pulp, faer's
//! SIMD layer: the caller dispatches once per evaluation, AVX2 with FMA
//! where the CPU has it, scalar otherwise; deterministic for a given
//! CPU). Real and imaginary parts in separate arrays make `y ← y − a x`
//! four fused multiply-adds per lane.

use faer::c64;
use pulp::Simd;

/// A complex matrix, row-major, real and imaginary parts apart: entry
/// (i, j) of a matrix of w columns at `i w + j`.
#[derive(Debug, Clone)]
pub(crate) struct Split {
    /// Real parts.
    pub(crate) re: Vec<f64>,
    /// Imaginary parts.
    pub(crate) im: Vec<f64>,
}

impl Split {
    /// `len` zeros.
    pub(crate) fn zeros(len: usize) -> Self {
        Split {
            re: vec![0.0; len],
            im: vec![0.0; len],
        }
    }

    /// Entry `k`.
    pub(crate) fn get(&self, k: usize) -> c64 {
        c64::new(self.re[k], self.im[k])
    }

    /// Set entry `k`.
    pub(crate) fn set(&mut self, k: usize, v: c64) {
        self.re[k] = v.re;
        self.im[k] = v.im;
    }
}

/// `y ← y − a x` (complex a, x, y of one length).
#[inline(always)]
pub(crate) fn caxpy<S: Simd>(
    simd: S,
    yr: &mut [f64],
    yi: &mut [f64],
    xr: &[f64],
    xi: &[f64],
    a: c64,
) {
    let n = yr.len();
    let (yrh, yrt) = S::as_mut_simd_f64s(yr);
    let (yih, yit) = S::as_mut_simd_f64s(&mut yi[..n]);
    let (xrh, xrt) = S::as_simd_f64s(&xr[..n]);
    let (xih, xit) = S::as_simd_f64s(&xi[..n]);
    let (nar, nai, ai) = (
        simd.splat_f64s(-a.re),
        simd.splat_f64s(-a.im),
        simd.splat_f64s(a.im),
    );
    for (((yr, yi), &xr), &xi) in yrh.iter_mut().zip(yih.iter_mut()).zip(xrh).zip(xih) {
        *yr = simd.mul_add_e_f64s(ai, xi, simd.mul_add_e_f64s(nar, xr, *yr));
        *yi = simd.mul_add_e_f64s(nai, xr, simd.mul_add_e_f64s(nar, xi, *yi));
    }
    for (((yr, yi), &xr), &xi) in yrt.iter_mut().zip(yit.iter_mut()).zip(xrt).zip(xit) {
        *yr -= a.re * xr - a.im * xi;
        *yi -= a.re * xi + a.im * xr;
    }
}

/// `y ← y − a x` (real a, complex x and y of one length).
#[inline(always)]
pub(crate) fn raxpy<S: Simd>(
    simd: S,
    yr: &mut [f64],
    yi: &mut [f64],
    xr: &[f64],
    xi: &[f64],
    a: f64,
) {
    let n = yr.len();
    let (yrh, yrt) = S::as_mut_simd_f64s(yr);
    let (yih, yit) = S::as_mut_simd_f64s(&mut yi[..n]);
    let (xrh, xrt) = S::as_simd_f64s(&xr[..n]);
    let (xih, xit) = S::as_simd_f64s(&xi[..n]);
    let na = simd.splat_f64s(-a);
    for (((yr, yi), &xr), &xi) in yrh.iter_mut().zip(yih.iter_mut()).zip(xrh).zip(xih) {
        *yr = simd.mul_add_e_f64s(na, xr, *yr);
        *yi = simd.mul_add_e_f64s(na, xi, *yi);
    }
    for (((yr, yi), &xr), &xi) in yrt.iter_mut().zip(yit.iter_mut()).zip(xrt).zip(xit) {
        *yr -= a * xr;
        *yi -= a * xi;
    }
}

/// `y ← y − a x` (complex a and y, real x of one length).
#[inline(always)]
pub(crate) fn caxpy_real<S: Simd>(simd: S, yr: &mut [f64], yi: &mut [f64], x: &[f64], a: c64) {
    let n = yr.len();
    let (yrh, yrt) = S::as_mut_simd_f64s(yr);
    let (yih, yit) = S::as_mut_simd_f64s(&mut yi[..n]);
    let (xh, xt) = S::as_simd_f64s(&x[..n]);
    let (nar, nai) = (simd.splat_f64s(-a.re), simd.splat_f64s(-a.im));
    for ((yr, yi), &x) in yrh.iter_mut().zip(yih.iter_mut()).zip(xh) {
        *yr = simd.mul_add_e_f64s(nar, x, *yr);
        *yi = simd.mul_add_e_f64s(nai, x, *yi);
    }
    for ((yr, yi), &x) in yrt.iter_mut().zip(yit.iter_mut()).zip(xt) {
        *yr -= a.re * x;
        *yi -= a.im * x;
    }
}

/// The operands of a sum of row updates `y ← y − Σ_k a_k x_k` (k in
/// order): the rows x_k of `V` vectors each, `x[k V .. (k + 1) V]`, and
/// their coefficients `a(k)`, k < `terms`.
pub(crate) struct Rows<'x, S: Simd, A> {
    pub terms: usize,
    pub a: A,
    pub xr: &'x [S::f64s],
    pub xi: &'x [S::f64s],
}

impl<'x, S: Simd, A> Rows<'x, S, A> {
    /// Real rows `x` (for [`caxpy_real_sum`]).
    pub(crate) fn real(terms: usize, a: A, x: &'x [S::f64s]) -> Self {
        Rows {
            terms,
            a,
            xr: x,
            xi: x,
        }
    }
}

/// The first `V` vectors of a row (`yr`, `yi`) into registers.
#[inline(always)]
fn hold<S: Simd, const V: usize>(
    simd: S,
    yr: &[S::f64s],
    yi: &[S::f64s],
) -> ([S::f64s; V], [S::f64s; V]) {
    let zero = simd.splat_f64s(0.0);
    let (mut hr, mut hi) = ([zero; V], [zero; V]);
    hr.copy_from_slice(&yr[..V]);
    hi.copy_from_slice(&yi[..V]);
    (hr, hi)
}

/// A row held by [`hold`] back into `yr`, `yi`.
#[inline(always)]
fn release<T: Copy, const V: usize>(yr: &mut [T], yi: &mut [T], hr: &[T; V], hi: &[T; V]) {
    yr[..V].copy_from_slice(hr);
    yi[..V].copy_from_slice(hi);
}

/// `y ← y − Σ_k a_k x_k` (complex a, x, y; k in order) for a row `y` of
/// `V` whole vectors, held in registers, each term by [`caxpy`]'s fused
/// operations: the bits of one [`caxpy`] per term.
#[inline(always)]
pub(crate) fn caxpy_sum<S: Simd, const V: usize, A: Fn(usize) -> c64>(
    simd: S,
    yr: &mut [S::f64s],
    yi: &mut [S::f64s],
    rows: &Rows<'_, S, A>,
) {
    let (mut hr, mut hi) = hold::<S, V>(simd, yr, yi);
    for k in 0..rows.terms {
        let x = k * V..(k + 1) * V;
        caxpy_held(
            simd,
            &mut hr,
            &mut hi,
            &rows.xr[x.clone()],
            &rows.xi[x],
            (rows.a)(k),
        );
    }
    release(yr, yi, &hr, &hi);
}

/// `y ← y − Σ_k a_k x_k` (complex a and y, real x: `rows.xi` unused; k in
/// order) for a row of `V` whole vectors in registers, each term by
/// [`caxpy_real`]'s fused operations.
#[inline(always)]
pub(crate) fn caxpy_real_sum<S: Simd, const V: usize, A: Fn(usize) -> c64>(
    simd: S,
    yr: &mut [S::f64s],
    yi: &mut [S::f64s],
    rows: &Rows<'_, S, A>,
) {
    let (mut hr, mut hi) = hold::<S, V>(simd, yr, yi);
    for k in 0..rows.terms {
        let a = (rows.a)(k);
        let (nar, nai) = (simd.splat_f64s(-a.re), simd.splat_f64s(-a.im));
        for v in 0..V {
            let x = rows.xr[k * V + v];
            hr[v] = simd.mul_add_e_f64s(nar, x, hr[v]);
            hi[v] = simd.mul_add_e_f64s(nai, x, hi[v]);
        }
    }
    release(yr, yi, &hr, &hi);
}

/// `y ← y − Σ_k a_k x_k` (real a: the real part of `a(k)`; complex x and
/// y; k in order) for a row of `V` whole vectors in registers, each term by
/// [`raxpy`]'s fused operations.
#[inline(always)]
pub(crate) fn raxpy_sum<S: Simd, const V: usize, A: Fn(usize) -> c64>(
    simd: S,
    yr: &mut [S::f64s],
    yi: &mut [S::f64s],
    rows: &Rows<'_, S, A>,
) {
    let (mut hr, mut hi) = hold::<S, V>(simd, yr, yi);
    for k in 0..rows.terms {
        let na = simd.splat_f64s(-(rows.a)(k).re);
        for v in 0..V {
            let x = k * V + v;
            hr[v] = simd.mul_add_e_f64s(na, rows.xr[x], hr[v]);
            hi[v] = simd.mul_add_e_f64s(na, rows.xi[x], hi[v]);
        }
    }
    release(yr, yi, &hr, &hi);
}

/// Runs `$f::<S, V>(args)` with `V = $vectors` as a constant for 1 … 8,
/// and evaluates to whether it did.
macro_rules! with_vectors {
    ($vectors:expr, $f:ident :: <$S:ty> ($($arg:expr),* $(,)?)) => {
        match $vectors {
            1 => { $f::<$S, 1, _>($($arg),*); true }
            2 => { $f::<$S, 2, _>($($arg),*); true }
            3 => { $f::<$S, 3, _>($($arg),*); true }
            4 => { $f::<$S, 4, _>($($arg),*); true }
            5 => { $f::<$S, 5, _>($($arg),*); true }
            6 => { $f::<$S, 6, _>($($arg),*); true }
            7 => { $f::<$S, 7, _>($($arg),*); true }
            8 => { $f::<$S, 8, _>($($arg),*); true }
            _ => false,
        }
    };
}
pub(crate) use with_vectors;

/// `y ← a y` (complex a and y).
#[inline(always)]
fn cscale<S: Simd>(simd: S, yr: &mut [f64], yi: &mut [f64], a: c64) {
    let n = yr.len();
    let (yrh, yrt) = S::as_mut_simd_f64s(yr);
    let (yih, yit) = S::as_mut_simd_f64s(&mut yi[..n]);
    let (ar, ai, nai) = (
        simd.splat_f64s(a.re),
        simd.splat_f64s(a.im),
        simd.splat_f64s(-a.im),
    );
    for (yr, yi) in yrh.iter_mut().zip(yih.iter_mut()) {
        let (r, i) = (*yr, *yi);
        *yr = simd.mul_add_e_f64s(nai, i, simd.mul_f64s(ar, r));
        *yi = simd.mul_add_e_f64s(ai, r, simd.mul_f64s(ar, i));
    }
    for (yr, yi) in yrt.iter_mut().zip(yit.iter_mut()) {
        let y = a * c64::new(*yr, *yi);
        *yr = y.re;
        *yi = y.im;
    }
}

/// Rows `i` and `k < i` of a row-major split matrix with `w` columns:
/// row i mutable, row k shared, from column `from` on.
#[inline(always)]
fn two_rows(m: &mut Split, w: usize, k: usize, i: usize, from: usize) -> RowPair<'_> {
    let (hr, tr) = m.re.split_at_mut(i * w);
    let (hi, ti) = m.im.split_at_mut(i * w);
    RowPair {
        yr: &mut tr[from..w],
        yi: &mut ti[from..w],
        xr: &hr[k * w + from..(k + 1) * w],
        xi: &hi[k * w + from..(k + 1) * w],
    }
}

/// A target row and a source row (see [`two_rows`]).
struct RowPair<'a> {
    yr: &'a mut [f64],
    yi: &'a mut [f64],
    xr: &'a [f64],
    xi: &'a [f64],
}

/// `P A = L U` in place for the n × n matrix `a`, **row-major** (L unit
/// lower, U upper, both in `a`; row k swapped with row `perm[k]` at step
/// k), partial pivoting on |re| + |im| (as faer's). A zero pivot is
/// divided by as it stands (the factors turn non-finite, which the callers
/// test for: an exactly singular matrix).
#[inline(always)]
pub(crate) fn lu_in_place<S: Simd>(simd: S, a: &mut Split, n: usize, perm: &mut [usize]) {
    let one = c64::new(1.0, 0.0);
    for (k, pk) in perm.iter_mut().enumerate().take(n) {
        let mut p = k;
        let mut best = a.re[k * n + k].abs() + a.im[k * n + k].abs();
        for i in k + 1..n {
            let v = a.re[i * n + k].abs() + a.im[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        *pk = p;
        if p != k {
            for j in 0..n {
                a.re.swap(k * n + j, p * n + j);
                a.im.swap(k * n + j, p * n + j);
            }
        }
        let inv = one / a.get(k * n + k);
        for i in k + 1..n {
            let l = a.get(i * n + k) * inv;
            a.set(i * n + k, l);
            let r = two_rows(a, n, k, i, k + 1);
            caxpy(simd, r.yr, r.yi, r.xr, r.xi, l);
        }
    }
}

/// `A⁻¹ B` in place for the n × r block `b` (**row-major**, the r
/// right-hand sides of a row contiguous, so that each elimination step is
/// one vector operation over them), from the factors of [`lu_in_place`].
///
/// Rows of 1 … 8 whole vectors (the condensed T's 2R columns, the strip
/// solves' padded R) take [`lu_solve_in_registers`], the same operations
/// in the same order, each row held in registers while it is updated.
#[inline(always)]
pub(crate) fn lu_solve<S: Simd>(simd: S, lu: &Split, n: usize, perm: &[usize], b: &mut Split) {
    let r = b.re.len() / n.max(1);
    for (k, &p) in perm.iter().enumerate() {
        if p != k {
            for c in 0..r {
                b.re.swap(k * r + c, p * r + c);
                b.im.swap(k * r + c, p * r + c);
            }
        }
    }
    if r.is_multiple_of(S::F64_LANES) && r * n == b.re.len() {
        match r / S::F64_LANES {
            1 => return lu_solve_in_registers::<S, 1>(simd, lu, n, b),
            2 => return lu_solve_in_registers::<S, 2>(simd, lu, n, b),
            3 => return lu_solve_in_registers::<S, 3>(simd, lu, n, b),
            4 => return lu_solve_in_registers::<S, 4>(simd, lu, n, b),
            5 => return lu_solve_in_registers::<S, 5>(simd, lu, n, b),
            6 => return lu_solve_in_registers::<S, 6>(simd, lu, n, b),
            7 => return lu_solve_in_registers::<S, 7>(simd, lu, n, b),
            8 => return lu_solve_in_registers::<S, 8>(simd, lu, n, b),
            _ => {}
        }
    }
    lu_solve_by_updates(simd, lu, n, b);
}

/// [`lu_solve`]'s two substitutions (after the row swaps), right-looking:
/// each step one [`caxpy`] of a finished row into every row it updates.
#[inline(always)]
fn lu_solve_by_updates<S: Simd>(simd: S, lu: &Split, n: usize, b: &mut Split) {
    let r = b.re.len() / n.max(1);
    for k in 0..n {
        for i in k + 1..n {
            let l = lu.get(i * n + k);
            let rows = two_rows(b, r, k, i, 0);
            caxpy(simd, rows.yr, rows.yi, rows.xr, rows.xi, l);
        }
    }
    let one = c64::new(1.0, 0.0);
    for k in (0..n).rev() {
        let inv = one / lu.get(k * n + k);
        cscale(
            simd,
            &mut b.re[k * r..(k + 1) * r],
            &mut b.im[k * r..(k + 1) * r],
            inv,
        );
        for i in 0..k {
            let u = lu.get(i * n + k);
            // Row i < k from row k: split after row k.
            let (hr, tr) = b.re.split_at_mut(k * r);
            let (hi, ti) = b.im.split_at_mut(k * r);
            caxpy(
                simd,
                &mut hr[i * r..(i + 1) * r],
                &mut hi[i * r..(i + 1) * r],
                &tr[..r],
                &ti[..r],
                u,
            );
        }
    }
}

/// [`lu_solve`]'s two substitutions (after the row swaps) for rows of `V`
/// whole vectors, row by row: row i takes the updates of the rows before
/// it (forward; after it, from the last, and then its scaling: backward)
/// in the order [`lu_solve`] gives them, by the same fused operations of
/// [`caxpy`] and [`cscale`], in registers, so the results are the same
/// bits with one load and one store per row instead of one per update.
#[inline(always)]
fn lu_solve_in_registers<S: Simd, const V: usize>(simd: S, lu: &Split, n: usize, b: &mut Split) {
    let (br, _) = S::as_mut_simd_f64s(&mut b.re);
    let (bi, _) = S::as_mut_simd_f64s(&mut b.im);
    let one = c64::new(1.0, 0.0);
    for i in 1..n {
        let row = i * V..(i + 1) * V;
        let (mut yr, mut yi) = hold::<S, V>(simd, &br[row.clone()], &bi[row.clone()]);
        for k in 0..i {
            let x = k * V..(k + 1) * V;
            caxpy_held(
                simd,
                &mut yr,
                &mut yi,
                &br[x.clone()],
                &bi[x],
                lu.get(i * n + k),
            );
        }
        release(&mut br[row.clone()], &mut bi[row], &yr, &yi);
    }
    for i in (0..n).rev() {
        let row = i * V..(i + 1) * V;
        let (mut yr, mut yi) = hold::<S, V>(simd, &br[row.clone()], &bi[row.clone()]);
        for k in (i + 1..n).rev() {
            let x = k * V..(k + 1) * V;
            caxpy_held(
                simd,
                &mut yr,
                &mut yi,
                &br[x.clone()],
                &bi[x],
                lu.get(i * n + k),
            );
        }
        let inv = one / lu.get(i * n + i);
        let (ar, ai, nai) = (
            simd.splat_f64s(inv.re),
            simd.splat_f64s(inv.im),
            simd.splat_f64s(-inv.im),
        );
        for v in 0..V {
            let (r, m) = (yr[v], yi[v]);
            yr[v] = simd.mul_add_e_f64s(nai, m, simd.mul_f64s(ar, r));
            yi[v] = simd.mul_add_e_f64s(ai, r, simd.mul_f64s(ar, m));
        }
        release(&mut br[row.clone()], &mut bi[row], &yr, &yi);
    }
}

/// `y ← y − a x` for a row `y` of `V` vectors held in registers, by
/// [`caxpy`]'s fused operations.
#[inline(always)]
fn caxpy_held<S: Simd, const V: usize>(
    simd: S,
    yr: &mut [S::f64s; V],
    yi: &mut [S::f64s; V],
    xr: &[S::f64s],
    xi: &[S::f64s],
    a: c64,
) {
    let (nar, nai, ai) = (
        simd.splat_f64s(-a.re),
        simd.splat_f64s(-a.im),
        simd.splat_f64s(a.im),
    );
    for v in 0..V {
        yr[v] = simd.mul_add_e_f64s(ai, xi[v], simd.mul_add_e_f64s(nar, xr[v], yr[v]));
        yi[v] = simd.mul_add_e_f64s(nai, xr[v], simd.mul_add_e_f64s(nar, xi[v], yi[v]));
    }
}

/// `A⁻¹ b` for one vector b of n, from the factors of [`lu_in_place`]:
/// [`lu_solve`]'s steps on one column, written out in scalar arithmetic
/// with the same operations in the same order as its scalar path (so the
/// same bits), without its per-row set-up (once per converged root).
pub(crate) fn solve_one(lu: &Split, n: usize, perm: &[usize], b: &[c64]) -> Vec<c64> {
    let (mut yr, mut yi): (Vec<f64>, Vec<f64>) = b.iter().map(|x| (x.re, x.im)).unzip();
    for (k, &p) in perm.iter().enumerate() {
        if p != k {
            yr.swap(k, p);
            yi.swap(k, p);
        }
    }
    // y_i ← y_i − a y_k as `caxpy` forms it: re: a.im·x.im + (−a.re·x.re + y.re),
    // im: −a.im·x.re + (−a.re·x.im + y.im).
    let axpy = |yr: &mut f64, yi: &mut f64, xr: f64, xi: f64, a: c64| {
        *yr = a.im * xi + (-a.re * xr + *yr);
        *yi = -a.im * xr + (-a.re * xi + *yi);
    };
    for k in 0..n {
        let (xr, xi) = (yr[k], yi[k]);
        for i in k + 1..n {
            let (r, m) = (&mut yr[i], &mut yi[i]);
            axpy(r, m, xr, xi, lu.get(i * n + k));
        }
    }
    let one = c64::new(1.0, 0.0);
    for k in (0..n).rev() {
        // y_k ← y_k / u_kk as `cscale` forms it.
        let inv = one / lu.get(k * n + k);
        let (r, m) = (yr[k], yi[k]);
        yr[k] = -inv.im * m + inv.re * r;
        yi[k] = inv.im * r + inv.re * m;
        let (xr, xi) = (yr[k], yi[k]);
        for i in 0..k {
            let (r, m) = (&mut yr[i], &mut yi[i]);
            axpy(r, m, xr, xi, lu.get(i * n + k));
        }
    }
    yr.into_iter()
        .zip(yi)
        .map(|(r, m)| c64::new(r, m))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// Both substitution orders of [`lu_solve`] give the same bits, for
    /// rows of 1 … 8 whole vectors (a consistency test of the register form).
    #[test]
    fn register_rows_are_the_updates_bit_for_bit() {
        struct Both(usize);
        impl pulp::WithSimd for Both {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                let n = 9;
                let h = |i: usize, j: usize| {
                    let x = ((i * 7919 + j * 104_729) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
                    ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
                };
                let mut a = Split::zeros(n * n);
                for k in 0..n * n {
                    a.set(k, c64::new(h(k, 1), h(2, k)));
                }
                let mut perm = vec![0; n];
                lu_in_place(simd, &mut a, n, &mut perm);
                let r = self.0 * S::F64_LANES;
                let mut b = Split::zeros(n * r);
                for k in 0..n * r {
                    b.set(k, c64::new(h(k, 3), h(4, k)));
                }
                let mut c = Split {
                    re: b.re.clone(),
                    im: b.im.clone(),
                };
                lu_solve(simd, &a, n, &perm, &mut b);
                // The same row swaps, then the right-looking updates.
                for (k, &p) in perm.iter().enumerate() {
                    for col in 0..r {
                        c.re.swap(k * r + col, p * r + col);
                        c.im.swap(k * r + col, p * r + col);
                    }
                }
                lu_solve_by_updates(simd, &a, n, &mut c);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&b.re), bits(&c.re), "{} vectors", self.0);
                assert_eq!(bits(&b.im), bits(&c.im), "{} vectors", self.0);
            }
        }
        for vectors in 1..=8 {
            pulp::Arch::new().dispatch(Both(vectors));
            pulp::WithSimd::with_simd(Both(vectors), pulp::Scalar);
        }
    }

    fn check<S: Simd>(simd: S) {
        let n = 7;
        let h = |i: usize, j: usize| {
            let x = ((i * 7919 + j * 104_729) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let A = Mat::<c64>::from_fn(n, n, |i, j| {
            if i + j == 0 {
                c64::new(0.0, 0.0)
            } else {
                c64::new(h(i, j), h(j + 11, i))
            }
        });
        let B = Mat::<c64>::from_fn(n, n, |i, j| c64::new(h(i + 3, j), -h(i, j + 5)));
        let split = |M: &Mat<c64>| {
            let mut s = Split::zeros(n * n);
            for k in 0..n * n {
                s.set(k, M[(k / n, k % n)]);
            }
            s
        };
        let mut a = split(&A);
        let mut perm = vec![0; n];
        lu_in_place(simd, &mut a, n, &mut perm);
        let lu = A.partial_piv_lu();
        let X = lu.solve(&B);
        let mut b = split(&B);
        lu_solve(simd, &a, n, &perm, &mut b);
        let scale = X.norm_l2();
        for k in 0..n * n {
            assert!((b.get(k) - X[(k / n, k % n)]).norm() < 1e-13 * scale);
        }
        let b0: Vec<c64> = (0..n).map(|i| B[(i, 0)]).collect();
        let v = solve_one(&a, n, &perm, &b0);
        let mut col = Split::zeros(n);
        for (i, x) in b0.iter().enumerate() {
            col.set(i, *x);
        }
        lu_solve(pulp::Scalar, &a, n, &perm, &mut col);
        for i in 0..n {
            assert!((v[i] - X[(i, 0)]).norm() < 1e-13 * scale);
            // The same bits as the scalar block solve on one column.
            assert_eq!(v[i], col.get(i));
        }
    }

    /// LU and the solves agree with faer's dense
    /// LU on a random complex matrix (a zero leading entry, so that the
    /// pivoting matters), scalar and with the running CPU's SIMD.
    #[test]
    fn small_lu_matches_faer() {
        struct Run;
        impl pulp::WithSimd for Run {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                check(simd)
            }
        }
        check(pulp::Scalar);
        pulp::Arch::new().dispatch(Run);
    }
}
