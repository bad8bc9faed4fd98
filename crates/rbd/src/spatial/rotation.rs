//! Rotation matrices from and to roll-pitch-yaw, axis-angle and quaternions.
//!
//! Roll, pitch, yaw follow URDF and DESIGN.md: `R = Rz(yaw) Ry(pitch) Rx(roll)`, rotations
//! about the fixed frame's x, then y, then z.

use super::{Mat3, Vec3};

/// Rotation by `angle` about the unit `axis` (Rodrigues' formula).
#[inline]
#[must_use]
pub fn axis_angle(axis: Vec3, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    axis_angle_sin_cos(axis, s, c)
}

/// Rotation about the unit `axis` given the sine and cosine of the angle.
#[inline]
#[must_use]
pub fn axis_angle_sin_cos(axis: Vec3, s: f64, c: f64) -> Mat3 {
    let [x, y, z] = axis.0;
    let t = 1.0 - c;
    Mat3([
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ])
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`.
#[must_use]
pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Mat3([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])
}

/// Roll, pitch, yaw of a rotation matrix, the inverse of [`from_rpy`] for pitch in
/// (-pi/2, pi/2). At pitch = +-pi/2 (gimbal lock) roll is set to zero.
#[must_use]
pub fn to_rpy(r: &Mat3) -> Vec3 {
    let m = &r.0;
    let pitch = (-m[2][0]).atan2((m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt());
    if (m[0][0].abs() + m[1][0].abs()) < 1e-14 {
        let yaw = (-m[0][1]).atan2(m[1][1]);
        return Vec3::new(0.0, pitch, yaw);
    }
    Vec3::new(m[2][1].atan2(m[2][2]), pitch, m[1][0].atan2(m[0][0]))
}

/// The map `E(rpy)` with `omega = E(rpy) d/dt[roll, pitch, yaw]`, for `R = Rz Ry Rx` and the
/// angular velocity expressed in the fixed frame.
#[must_use]
pub fn rpy_rate_to_angular_velocity(rpy: Vec3) -> Mat3 {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    // omega = Rz Ry e_x roll_dot + Rz e_y pitch_dot + e_z yaw_dot
    Mat3([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])
}

/// Unit quaternion `[w, x, y, z]` of a rotation matrix (Shepperd's method), with `w >= 0`.
#[must_use]
pub fn to_quaternion(r: &Mat3) -> [f64; 4] {
    let m = &r.0;
    let tr = r.trace();
    let q = if tr > 0.0 {
        let s = (tr + 1.0).sqrt() * 2.0;
        [0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        [(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s]
    } else if m[1][1] > m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s]
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s]
    };
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let sign = if q[0] < 0.0 { -1.0 } else { 1.0 };
    [sign * q[0] / n, sign * q[1] / n, sign * q[2] / n, sign * q[3] / n]
}

/// Rotation matrix of a unit quaternion `[w, x, y, z]` (normalised first).
#[must_use]
pub fn from_quaternion(q: [f64; 4]) -> Mat3 {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let [w, x, y, z] = [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
    Mat3([
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ])
}

/// The rotation vector (axis times angle) of `r`, the matrix logarithm; used to measure
/// orientation errors.
#[must_use]
pub fn log(r: &Mat3) -> Vec3 {
    let m = &r.0;
    let cos = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = cos.acos();
    let v = Vec3::new(m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]);
    if angle < 1e-8 {
        return v * 0.5;
    }
    if std::f64::consts::PI - angle < 1e-6 {
        // Near pi the antisymmetric part vanishes: read the axis from the symmetric part.
        let q = to_quaternion(r);
        let axis = Vec3::new(q[1], q[2], q[3]);
        let n = axis.norm();
        return axis * (angle / n);
    }
    v * (angle / (2.0 * angle.sin()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trip_and_composition_order() {
        // R = Rz(yaw) Ry(pitch) Rx(roll), checked against the product of elementary rotations.
        let (r, p, y) = (0.3, -0.7, 2.1);
        let expected = axis_angle(Vec3::Z, y) * axis_angle(Vec3::Y, p) * axis_angle(Vec3::X, r);
        let m = from_rpy(r, p, y);
        assert!((m - expected).max_abs() < 1e-15);
        let back = to_rpy(&m);
        assert!((back - Vec3::new(r, p, y)).max_abs() < 1e-14);
    }

    #[test]
    fn quaternion_round_trip() {
        for &(ax, an) in &[(Vec3::X, 0.4), (Vec3::new(0.6, 0.0, 0.8), 3.1), (Vec3::Z, -2.9)] {
            let m = axis_angle(ax, an);
            let back = from_quaternion(to_quaternion(&m));
            assert!((m - back).max_abs() < 1e-14);
            let w = log(&m);
            assert!(
                (w - ax * an.rem_euclid(2.0 * std::f64::consts::PI)).max_abs() < 1e-9
                    || (w + ax * (2.0 * std::f64::consts::PI - an.rem_euclid(2.0 * std::f64::consts::PI)))
                        .max_abs()
                        < 1e-9
            );
        }
    }

    #[test]
    fn rpy_rate_map_matches_finite_differences() {
        // omega^ = Rdot R^T; compare with E(rpy) rpy_dot.
        let rpy = Vec3::new(0.2, 0.5, -1.0);
        let rate = Vec3::new(0.7, -0.3, 1.1);
        let h = 1e-6;
        let rp = from_rpy(rpy[0] + h * rate[0], rpy[1] + h * rate[1], rpy[2] + h * rate[2]);
        let rm = from_rpy(rpy[0] - h * rate[0], rpy[1] - h * rate[1], rpy[2] - h * rate[2]);
        let rdot = (rp - rm).scale(1.0 / (2.0 * h));
        let w = rdot * from_rpy(rpy[0], rpy[1], rpy[2]).transpose();
        let omega = Vec3::new(w.0[2][1], w.0[0][2], w.0[1][0]);
        let e = rpy_rate_to_angular_velocity(rpy) * rate;
        assert!((omega - e).max_abs() < 1e-8);
    }
}
