//! The lattice map `M_a = −A⁻¹B` with its delay-line rows kept sparse.
//!
//! In Eq. (14) every wake row except the first of each strip is a pure
//! convection, `Γ_w,j⁺ = Γ_w,j−1`: that row of `M_a` is a unit row (one
//! non-zero). On the duke lattice 664 of the 951 rows are such copies, and
//! a power `M_a^k` keeps as copies the wake rows further than k elements
//! from the trailing edge (the rest of the wake has seen the wing). A
//! product `M_a^k X` then costs the dense rows only, and a squaring
//! `(M_a^k)²` costs `|D|² n` instead of `n³` (|D| dense rows).
//!
//! The representation is exact: a row is a copy only if all its other
//! entries are exactly zero, and a copy row multiplies by copying (and
//! scaling) a row, so the products equal the dense ones up to the order
//! of summation.

use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, Mat, MatRef, Par};

/// One row of a [`RowSparse`] matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Row {
    /// Row `index` of the dense block.
    Dense(usize),
    /// `scale · e_column`ᵀ.
    Copy { column: usize, scale: f64 },
}

/// A square matrix whose rows are either dense or a scaled unit row.
#[derive(Debug, Clone)]
pub struct RowSparse {
    rows: Vec<Row>,
    /// Global indices of the dense rows, in the order of `dense`.
    dense_rows: Vec<usize>,
    /// The dense rows (|D| × n).
    dense: Mat<f64>,
}

impl RowSparse {
    /// Split `A` (square) into its unit rows (exactly one non-zero entry)
    /// and its dense rows.
    pub fn from_dense(A: &Mat<f64>) -> Self {
        let n = A.nrows();
        let mut rows = Vec::with_capacity(n);
        let mut dense_rows = Vec::new();
        for i in 0..n {
            let mut nonzero = (0..n).filter(|&j| A[(i, j)] != 0.0);
            match (nonzero.next(), nonzero.next()) {
                (Some(column), None) => rows.push(Row::Copy {
                    column,
                    scale: A[(i, column)],
                }),
                _ => {
                    rows.push(Row::Dense(dense_rows.len()));
                    dense_rows.push(i);
                }
            }
        }
        let dense = Mat::from_fn(dense_rows.len(), n, |a, j| A[(dense_rows[a], j)]);
        RowSparse {
            rows,
            dense_rows,
            dense,
        }
    }

    /// n.
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// Fraction of dense rows |D|/n.
    pub fn density(&self) -> f64 {
        self.dense_rows.len() as f64 / self.dim().max(1) as f64
    }

    /// The whole matrix.
    pub fn to_dense(&self) -> Mat<f64> {
        let n = self.dim();
        let mut A = Mat::<f64>::zeros(n, n);
        for (i, row) in self.rows.iter().enumerate() {
            match *row {
                Row::Dense(a) => {
                    for j in 0..n {
                        A[(i, j)] = self.dense[(a, j)];
                    }
                }
                Row::Copy { column, scale } => A[(i, column)] = scale,
            }
        }
        A
    }

    /// `self · X` (n × m).
    pub fn mul(&self, X: MatRef<'_, f64>) -> Mat<f64> {
        let (n, m) = (self.dim(), X.ncols());
        let DX = &self.dense * X;
        Mat::from_fn(n, m, |i, j| match self.rows[i] {
            Row::Dense(a) => DX[(a, j)],
            Row::Copy { column, scale } => scale * X[(column, j)],
        })
    }

    /// `selfᵀ · X` (n × m).
    pub fn transpose_mul(&self, X: MatRef<'_, f64>) -> Mat<f64> {
        let XD = Mat::from_fn(self.dense_rows.len(), X.ncols(), |a, j| {
            X[(self.dense_rows[a], j)]
        });
        let mut Y = self.dense.transpose() * &XD;
        for (i, row) in self.rows.iter().enumerate() {
            if let Row::Copy { column, scale } = *row {
                for j in 0..X.ncols() {
                    Y[(column, j)] += scale * X[(i, j)];
                }
            }
        }
        Y
    }

    /// `self²`: a copy of a copy stays a copy; the dense rows are
    /// `D_D · D + Σ_copies` (cost |D|² n).
    pub fn square(&self) -> RowSparse {
        let n = self.dim();
        let nd = self.dense_rows.len();
        // Dense rows of the square: row d of A times A = Σ_j A[d, j] A[j, :].
        let DD = Mat::from_fn(nd, nd, |a, b| self.dense[(a, self.dense_rows[b])]);
        let mut S = Mat::<f64>::zeros(nd, n);
        matmul(
            S.as_mut(),
            Accum::Replace,
            DD.as_ref(),
            self.dense.as_ref(),
            1.0,
            Par::Seq,
        );
        for (j, row) in self.rows.iter().enumerate() {
            if let Row::Copy { column, scale } = *row {
                for a in 0..nd {
                    S[(a, column)] += scale * self.dense[(a, j)];
                }
            }
        }
        // Rows: (A²)[i, :] = s_i A[c_i, :] for a copy row i, so a copy of a
        // copy stays a copy and a copy of a dense row is that row of A
        // (scaled); a dense row is the row of S.
        let mut rows = Vec::with_capacity(n);
        let mut dense_rows = Vec::new();
        let mut sources: Vec<(bool, usize, f64)> = Vec::new();
        for (i, row) in self.rows.iter().enumerate() {
            match *row {
                Row::Dense(a) => {
                    rows.push(Row::Dense(dense_rows.len()));
                    dense_rows.push(i);
                    sources.push((true, a, 1.0));
                }
                Row::Copy { column, scale } => match self.rows[column] {
                    Row::Copy {
                        column: c2,
                        scale: s2,
                    } => rows.push(Row::Copy {
                        column: c2,
                        scale: scale * s2,
                    }),
                    Row::Dense(a) => {
                        rows.push(Row::Dense(dense_rows.len()));
                        dense_rows.push(i);
                        sources.push((false, a, scale));
                    }
                },
            }
        }
        let dense = Mat::from_fn(dense_rows.len(), n, |b, j| {
            let (squared, a, s) = sources[b];
            s * if squared {
                S[(a, j)]
            } else {
                self.dense[(a, j)]
            }
        });
        RowSparse {
            rows,
            dense_rows,
            dense,
        }
    }

    /// The symmetric `self · P · selfᵀ` of a symmetric P (n × n): the
    /// dense–dense block from its lower half (|D|² n), the copy rows and
    /// columns by copying from `Y = self · P`.
    pub fn congruence(&self, P: &Mat<f64>) -> Mat<f64> {
        let n = self.dim();
        let nd = self.dense_rows.len();
        let Y = self.mul(P.as_ref());
        let YD = Mat::from_fn(nd, n, |a, j| Y[(self.dense_rows[a], j)]);
        let mut DD = Mat::<f64>::zeros(nd, nd);
        triangular::matmul(
            DD.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            self.dense.as_ref(),
            BlockStructure::Rectangular,
            YD.transpose(),
            BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
        let mut out = Mat::<f64>::zeros(n, n);
        for a in 0..nd {
            for b in 0..=a {
                let (i, j) = (self.dense_rows[a], self.dense_rows[b]);
                out[(i, j)] = DD[(a, b)];
                out[(j, i)] = DD[(a, b)];
            }
        }
        // Copy row i: (A P Aᵀ)[i, :] = s_i (A P)[:, c_i]ᵀ = s_i Y[:, c_i]ᵀ.
        for (i, row) in self.rows.iter().enumerate() {
            if let Row::Copy { column, scale } = *row {
                for j in 0..n {
                    let v = scale * Y[(j, column)];
                    out[(i, j)] = v;
                    out[(j, i)] = v;
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A delay-line-like test matrix: dense rows, unit copies (some scaled,
    /// chains of copies) and one two-entry row (kept dense).
    fn sample(n: usize) -> Mat<f64> {
        let h = |i: usize, j: usize| (((i * 31 + j * 17) % 23) as f64 - 11.0) / 40.0;
        Mat::from_fn(n, n, |i, j| match i % 4 {
            0 => h(i, j),
            1 | 2 => {
                if j == i - 1 {
                    if i % 4 == 2 { 0.5 } else { 1.0 }
                } else {
                    0.0
                }
            }
            _ => {
                if j == i - 1 || j == i {
                    0.3
                } else {
                    0.0
                }
            }
        })
    }

    fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
        (a - b).norm_l2() / b.norm_l2()
    }

    #[test]
    fn products_equal_the_dense_ones() {
        let n = 37;
        let A = sample(n);
        let S = RowSparse::from_dense(&A);
        assert!(S.density() < 0.6, "density {}", S.density());
        assert_eq!(S.to_dense(), A);
        let X = Mat::from_fn(n, 5, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0);
        assert!(rel(&S.mul(X.as_ref()), &(&A * &X)) < 1e-14);
        assert!(rel(&S.transpose_mul(X.as_ref()), &(A.transpose() * &X)) < 1e-14);
        let mut Ak = A.clone();
        let mut Sk = S.clone();
        for _ in 0..4 {
            Ak = &Ak * &Ak;
            Sk = Sk.square();
            assert!(rel(&Sk.to_dense(), &Ak) < 1e-13);
        }
        // Squaring turns copies of dense rows dense, never the reverse.
        assert!(Sk.density() > S.density());
        let B = Mat::from_fn(n, 3, |i, j| ((i + 2 * j) % 5) as f64 - 2.0);
        let P = &B * B.transpose();
        let want = &A * &P * A.transpose();
        let got = S.congruence(&P);
        assert!(rel(&got, &want) < 1e-14);
        assert_eq!(got, got.transpose().to_owned());
    }
}
