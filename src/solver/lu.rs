//! LU decomposition with partial pivoting of a small dense matrix, on plain arrays.
//!
//! nalgebra's LU is general (permutation sequences, dynamic-size code paths); for the small
//! iteration matrix of every Rosenbrock step it cost more than the model itself (measured with
//! `perf`: 38 % of the baseline run in the stepper). This version is a few fixed-size loops
//! the compiler unrolls; docs/solver.md has the numbers.

// Row and column indices as in the textbook algorithm read better than iterator chains here.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

/// Factors `P A = L U` of an `N x N` matrix.
#[derive(Clone, Copy, Debug)]
pub struct SmallLu<const N: usize> {
    lu: [[f64; N]; N],
    /// Reciprocals of the pivots: multiplications instead of dependent divisions in `solve`.
    inv_diag: [f64; N],
    perm: [usize; N],
}

impl<const N: usize> SmallLu<N> {
    /// Factors `a`; `None` if a pivot is zero or not finite (singular matrix).
    pub fn new(a: &SMatrix<f64, N, N>) -> Option<Self> {
        let mut lu = [[0.0; N]; N];
        for (i, row) in lu.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[(i, j)];
            }
        }
        let mut inv_diag = [0.0; N];
        let mut perm = [0usize; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let mut pivot = k;
            for i in k + 1..N {
                if lu[i][k].abs() > lu[pivot][k].abs() {
                    pivot = i;
                }
            }
            if lu[pivot][k] == 0.0 || !lu[pivot][k].is_finite() {
                return None;
            }
            if pivot != k {
                lu.swap(pivot, k);
                perm.swap(pivot, k);
            }
            let inv = 1.0 / lu[k][k];
            inv_diag[k] = inv;
            for i in k + 1..N {
                let l = lu[i][k] * inv;
                lu[i][k] = l;
                for j in k + 1..N {
                    lu[i][j] -= l * lu[k][j];
                }
            }
        }
        Some(SmallLu { lu, inv_diag, perm })
    }

    /// Solves `A x = b`.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = [0.0; N];
        for i in 0..N {
            let mut s = b[self.perm[i]];
            for (j, xj) in x.iter().enumerate().take(i) {
                s -= self.lu[i][j] * xj;
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s * self.inv_diag[i];
        }
        SVector::<f64, N>::from(x)
    }
}

#[cfg(test)]
mod tests {
    use super::SmallLu;
    use nalgebra::{SMatrix, SVector};

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0);
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let lu = SmallLu::new(&a).unwrap();
        let got = lu.solve(&(a * x));
        assert!((got - x).norm() < 1e-14, "{}", got);
    }

    #[test]
    fn singular_matrix_is_refused() {
        let a = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0);
        assert!(SmallLu::new(&a).is_none());
    }
}
