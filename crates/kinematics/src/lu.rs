//! LU factorisation with partial pivoting of the 12 x 12 leg block of `J_xi`, on fixed-size
//! arrays (no allocation, no dispatch), and its solves with the matrix and its transpose.

use crate::coordinates::N_TASK;

const N: usize = N_TASK;

/// A 12 x 12 matrix, row-major.
pub(crate) type Mat12 = [[f64; N]; N];

/// `P A = L U`, with `L` unit lower triangular (its strict lower part in `l`) and `U` upper
/// triangular (`u`, zero below the diagonal); row `i` of `P A` is row `perm[i]` of `A`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lu12 {
    l: Mat12,
    u: Mat12,
    /// `1 / U_kk` (0 for a zero pivot, so that a singular matrix does not spread NaNs
    /// through the elimination).
    inv_diag: [f64; N],
    perm: [usize; N],
    /// Smallest |pivot| over the largest |entry| of `A` (0 for a singular or non-finite `A`).
    pub relative_pivot: f64,
}

impl Default for Lu12 {
    fn default() -> Self {
        Lu12 {
            l: [[0.0; N]; N],
            u: [[0.0; N]; N],
            inv_diag: [0.0; N],
            perm: std::array::from_fn(|i| i),
            relative_pivot: 0.0,
        }
    }
}

/// Largest |entry| (a NaN entry makes the relative pivot non-finite anyway). Twelve
/// independent accumulators, one per column, so that the loop is not one long dependency
/// chain (that alone cost as much as the elimination).
fn max_abs(a: &Mat12) -> f64 {
    let mut m = [0.0_f64; N];
    for row in a {
        for (m, e) in m.iter_mut().zip(row) {
            let v = e.abs();
            *m = if v > *m { v } else { *m };
        }
    }
    m.iter().fold(0.0, |a, &b| if b > a { b } else { a })
}

impl Lu12 {
    /// Factors `a` (Gaussian elimination with partial pivoting; full-length row updates on
    /// the zeroed `U`, which the compiler vectorises).
    pub fn factor(&mut self, a: &Mat12) {
        let (l, u) = (&mut self.l, &mut self.u);
        // Every strict-lower entry of `l` that the solves read is rewritten below.
        *u = *a;
        self.perm = std::array::from_fn(|i| i);
        let max_entry = max_abs(a);
        let mut min_pivot = f64::INFINITY;
        for k in 0..N {
            let (mut p, mut best) = (k, u[k][k].abs());
            for (i, row) in u.iter().enumerate().skip(k + 1) {
                let v = row[k].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if p != k {
                u.swap(p, k);
                l.swap(p, k);
                self.perm.swap(p, k);
            }
            let pivot = u[k][k];
            min_pivot = min_pivot.min(pivot.abs());
            let inv = if pivot != 0.0 { 1.0 / pivot } else { 0.0 };
            self.inv_diag[k] = inv;
            let row_k = u[k];
            for i in k + 1..N {
                let f = u[i][k] * inv;
                l[i][k] = f;
                for (e, r) in u[i].iter_mut().zip(&row_k) {
                    *e -= f * r;
                }
            }
        }
        // Below the diagonal the full-length updates leave rounding residues that no later
        // step reads (every later update only reads the entries right of its column); zeroing
        // them here rather than one by one inside the elimination keeps a scalar store off
        // the vector rows the next step reads (a store-forwarding stall per row).
        for (i, row) in u.iter_mut().enumerate() {
            row[..i].fill(0.0);
        }
        let ratio = min_pivot / max_entry;
        self.relative_pivot = if ratio.is_finite() { ratio } else { 0.0 };
    }

    /// Solves `A x = b` in place.
    pub fn solve(&self, b: &mut [f64; N]) {
        let (l, u) = (&self.l, &self.u);
        let mut y: [f64; N] = std::array::from_fn(|i| b[self.perm[i]]);
        // L y = P b, column-oriented: once y_i is known, remove it from the rows below.
        for i in 0..N - 1 {
            let yi = y[i];
            for (e, row) in y[i + 1..].iter_mut().zip(&l[i + 1..]) {
                *e -= row[i] * yi;
            }
        }
        // U x = y, row-oriented dot products (U is zero below the diagonal).
        for i in (0..N).rev() {
            let s: f64 = u[i][i + 1..].iter().zip(&y[i + 1..]).map(|(u, y)| u * y).sum();
            y[i] = (y[i] - s) * self.inv_diag[i];
        }
        *b = y;
    }

    /// Solves `A^T x = b` in place (`A^T = U^T L^T P`).
    pub fn solve_transpose(&self, b: &mut [f64; N]) {
        let (l, u) = (&self.l, &self.u);
        let mut w = *b;
        // U^T w = b, column-oriented: once w_i is known, remove it from the entries below.
        for i in 0..N {
            let wi = w[i] * self.inv_diag[i];
            w[i] = wi;
            for (e, u) in w[i + 1..].iter_mut().zip(&u[i][i + 1..]) {
                *e -= u * wi;
            }
        }
        // L^T v = w from the bottom.
        for i in (1..N).rev() {
            let vi = w[i];
            for (e, l) in w[..i].iter_mut().zip(&l[i][..i]) {
                *e -= l * vi;
            }
        }
        for i in 0..N {
            b[self.perm[i]] = w[i];
        }
    }

    /// The same factorisation with every pivot below `floor` (relative to the largest entry
    /// of the factors) raised to it: solves with it stay finite, so that inverse iteration can
    /// find the near-null direction of a singular matrix. Diagnostics only.
    pub fn regularised(&self, floor: f64) -> Lu12 {
        let mut r = *self;
        let scale = max_abs(&self.u).max(f64::MIN_POSITIVE);
        for k in 0..N {
            let d = r.u[k][k];
            if d.is_nan() || d.abs() < floor * scale {
                r.u[k][k] = if d < 0.0 { -floor * scale } else { floor * scale };
            }
            r.inv_diag[k] = 1.0 / r.u[k][k];
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(seed: u64) -> Mat12 {
        // A deterministic, well-conditioned, non-symmetric matrix with mixed magnitudes.
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut a = [[0.0; N]; N];
        for (i, row) in a.iter_mut().enumerate() {
            for e in row.iter_mut() {
                *e = next();
            }
            row[i] += 2.0;
        }
        a
    }

    fn mul(a: &Mat12, x: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| (0..N).map(|j| a[i][j] * x[j]).sum())
    }

    #[test]
    fn solves_match_the_matrix_and_its_transpose() {
        // A x = b and A^T x = b are checked by multiplying back with A (not with the factors).
        for seed in 0..5 {
            let a = sample(seed);
            let mut lu = Lu12::default();
            lu.factor(&a);
            assert!(lu.relative_pivot > 1e-3);
            let b: [f64; N] = std::array::from_fn(|i| (i as f64 * 0.37).sin());
            let mut x = b;
            lu.solve(&mut x);
            let back = mul(&a, &x);
            let at: Mat12 = std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]));
            let mut y = b;
            lu.solve_transpose(&mut y);
            let back_t = mul(&at, &y);
            for i in 0..N {
                assert!((back[i] - b[i]).abs() < 1e-13, "A x - b = {}", back[i] - b[i]);
                assert!((back_t[i] - b[i]).abs() < 1e-13, "A^T y - b = {}", back_t[i] - b[i]);
            }
        }
    }

    #[test]
    fn a_rank_deficient_matrix_has_a_tiny_relative_pivot() {
        // Row 7 = row 2 + row 5: exactly singular, the factorisation must say so.
        let mut a = sample(9);
        a[7] = std::array::from_fn(|j| a[2][j] + a[5][j]);
        let mut lu = Lu12::default();
        lu.factor(&a);
        assert!(lu.relative_pivot < 1e-14, "relative pivot {}", lu.relative_pivot);
    }
}
