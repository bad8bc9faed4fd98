//! 3x3 matrices: rotations and rotational inertias.

use super::Vec3;
use std::ops::{Add, Mul, Sub};

/// A 3x3 matrix of `f64`, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3(pub [[f64; 3]; 3]);

impl Default for Mat3 {
    fn default() -> Self {
        Mat3::IDENTITY
    }
}

impl Mat3 {
    /// The identity matrix.
    pub const IDENTITY: Mat3 = Mat3([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    /// The zero matrix.
    pub const ZERO: Mat3 = Mat3([[0.0; 3]; 3]);

    /// The matrix with the given columns.
    #[must_use]
    pub fn from_columns(c0: Vec3, c1: Vec3, c2: Vec3) -> Mat3 {
        Mat3([[c0[0], c1[0], c2[0]], [c0[1], c1[1], c2[1]], [c0[2], c1[2], c2[2]]])
    }
    /// A symmetric matrix from its six distinct entries.
    #[must_use]
    pub fn symmetric(xx: f64, xy: f64, xz: f64, yy: f64, yz: f64, zz: f64) -> Mat3 {
        Mat3([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    }
    /// `s * I`.
    #[must_use]
    pub fn scalar(s: f64) -> Mat3 {
        Mat3([[s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]])
    }
    /// The cross-product matrix `[v]x`, so that `[v]x w = v x w`.
    #[must_use]
    pub fn skew(v: Vec3) -> Mat3 {
        Mat3([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    }
    /// Outer product `a b^T`.
    #[must_use]
    pub fn outer(a: Vec3, b: Vec3) -> Mat3 {
        let mut m = [[0.0; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = a[i] * b[j];
            }
        }
        Mat3(m)
    }
    /// Column `j`.
    #[inline]
    #[must_use]
    pub fn column(&self, j: usize) -> Vec3 {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }
    /// Row `i`.
    #[inline]
    #[must_use]
    pub fn row(&self, i: usize) -> Vec3 {
        Vec3(self.0[i])
    }
    /// Transpose.
    #[inline]
    #[must_use]
    pub fn transpose(&self) -> Mat3 {
        let m = &self.0;
        Mat3([[m[0][0], m[1][0], m[2][0]], [m[0][1], m[1][1], m[2][1]], [m[0][2], m[1][2], m[2][2]]])
    }
    /// `self^T v`, without forming the transpose.
    #[inline]
    #[must_use]
    pub fn transpose_mul(&self, v: Vec3) -> Vec3 {
        let m = &self.0;
        Vec3([
            m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
        ])
    }
    /// `self^T o`.
    #[inline]
    #[must_use]
    pub fn transpose_mul_mat(&self, o: &Mat3) -> Mat3 {
        let mut r = [[0.0; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = self.0[0][i] * o.0[0][j] + self.0[1][i] * o.0[1][j] + self.0[2][i] * o.0[2][j];
            }
        }
        Mat3(r)
    }
    /// Trace.
    #[must_use]
    pub fn trace(&self) -> f64 {
        self.0[0][0] + self.0[1][1] + self.0[2][2]
    }
    /// Determinant.
    #[must_use]
    pub fn determinant(&self) -> f64 {
        let m = &self.0;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }
    /// Largest absolute entry.
    #[must_use]
    pub fn max_abs(&self) -> f64 {
        self.0.iter().flatten().fold(0.0_f64, |a, e| a.max(e.abs()))
    }
    /// `self * s`.
    #[must_use]
    pub fn scale(&self, s: f64) -> Mat3 {
        let mut r = self.0;
        r.iter_mut().flatten().for_each(|e| *e *= s);
        Mat3(r)
    }
    /// `R S R^T`: a tensor expressed in a rotated frame.
    #[inline]
    #[must_use]
    pub fn congruence(r: &Mat3, s: &Mat3) -> Mat3 {
        *r * *s * r.transpose()
    }
    /// `R S R^T` for a symmetric `S` (an inertia tensor, read from its upper triangle) and a
    /// rotation `R`.
    ///
    /// Split `S = s_zz 1 + K E^T + E K^T`, with `E = [e_x e_y]` and
    /// `K = [[(s_xx - s_zz)/2, s_xy], [0, (s_yy - s_zz)/2], [s_xz, s_yz]]` (3x2). As
    /// `R R^T = 1`, `R S R^T = s_zz 1 + Y C^T + C Y^T` with `C = R E` (the first two columns
    /// of `R`) and `Y = R K`: 35 products instead of the 54 of `R S R^T` multiplied out, and
    /// a result that is exactly symmetric (Pinocchio's `Symmetric3::rotate` is the same idea).
    #[inline]
    pub(crate) fn congruence_symmetric(r: &Mat3, s: &Mat3) -> Mat3 {
        let (r, s) = (&r.0, &s.0);
        let zz = s[2][2];
        let k = [[0.5 * (s[0][0] - zz), s[0][1]], [0.0, 0.5 * (s[1][1] - zz)], [s[0][2], s[1][2]]];
        let y: [[f64; 2]; 3] = std::array::from_fn(|i| {
            [r[i][0] * k[0][0] + r[i][2] * k[2][0], r[i][0] * k[0][1] + r[i][1] * k[1][1] + r[i][2] * k[2][1]]
        });
        let e = |i: usize, j: usize| {
            y[i][0] * r[j][0] + y[i][1] * r[j][1] + r[i][0] * y[j][0] + r[i][1] * y[j][1]
        };
        Mat3::symmetric(e(0, 0) + zz, e(0, 1), e(0, 2), e(1, 1) + zz, e(1, 2), e(2, 2) + zz)
    }
    /// Eigenvalues of a symmetric matrix, ascending (closed form, trigonometric method).
    ///
    /// The matrix is first divided by a power of two near its largest entry (exact, so results
    /// are unchanged where nothing overflows): the formula squares entries, and unscaled,
    /// entries above ~1e154 overflowed the squares, which skipped the off-diagonal terms or
    /// gave NaN eigenvalues. Eigenvalues too large for `f64` come out infinite, never NaN.
    #[must_use]
    pub fn symmetric_eigenvalues(&self) -> [f64; 3] {
        let largest = self.0.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest == 0.0 || !largest.is_finite() {
            return self.symmetric_eigenvalues_unscaled();
        }
        let scale = 2f64.powi(largest.log2().floor() as i32);
        let unit = Mat3(self.0.map(|row| row.map(|v| v / scale)));
        unit.symmetric_eigenvalues_unscaled().map(|e| e * scale)
    }

    fn symmetric_eigenvalues_unscaled(&self) -> [f64; 3] {
        let a = &self.0;
        let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let q = self.trace() / 3.0;
        if p1 <= f64::EPSILON * (a[0][0].abs() + a[1][1].abs() + a[2][2].abs()).powi(2) {
            let mut e = [a[0][0], a[1][1], a[2][2]];
            e.sort_by(f64::total_cmp);
            return e;
        }
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = (*self - Mat3::scalar(q)).scale(1.0 / p);
        let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        let e_max = q + 2.0 * p * phi.cos();
        let e_min = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        let e_mid = 3.0 * q - e_max - e_min;
        [e_min, e_mid, e_max]
    }
}

impl Mul<Vec3> for Mat3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, v: Vec3) -> Vec3 {
        let m = &self.0;
        Vec3([
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ])
    }
}

impl Mul for Mat3 {
    type Output = Mat3;
    #[inline]
    fn mul(self, o: Mat3) -> Mat3 {
        let mut r = [[0.0; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        Mat3(r)
    }
}

impl Add for Mat3 {
    type Output = Mat3;
    #[inline]
    fn add(self, o: Mat3) -> Mat3 {
        let mut r = self.0;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e += o.0[i][j];
            }
        }
        Mat3(r)
    }
}

impl Sub for Mat3 {
    type Output = Mat3;
    #[inline]
    fn sub(self, o: Mat3) -> Mat3 {
        let mut r = self.0;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e -= o.0[i][j];
            }
        }
        Mat3(r)
    }
}
