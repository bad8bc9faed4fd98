//! Rigid-body spatial inertias.

use super::{Force, Mat3, Motion, Se3, Vec3};
use std::ops::{Add, AddAssign};

/// The spatial inertia of a rigid body (or of a composite of rigid bodies) expressed in a
/// frame, stored by its ten parameters about that frame's origin: mass `m`, first moment
/// `h = m c` (c: centre of mass) and rotational inertia `I_o` about the origin.
///
/// Stored about the origin (not the CoM) so that composite inertias add linearly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// First moment of mass `m c` \[kg m\].
    pub first_moment: Vec3,
    /// Rotational inertia about the frame origin \[kg m^2\].
    pub rot_at_origin: Mat3,
}

impl Inertia {
    /// The zero inertia (a massless body).
    pub const ZERO: Inertia = Inertia { mass: 0.0, first_moment: Vec3::ZERO, rot_at_origin: Mat3::ZERO };

    /// From mass, centre of mass and rotational inertia about the centre of mass (parallel
    /// axis theorem: `I_o = I_c + m [c]x^T [c]x`).
    #[must_use]
    pub fn from_com(mass: f64, com: Vec3, rot_at_com: Mat3) -> Inertia {
        let parallel = (Mat3::scalar(com.dot(com)) - Mat3::outer(com, com)).scale(mass);
        Inertia { mass, first_moment: com * mass, rot_at_origin: rot_at_com + parallel }
    }
    /// Centre of mass in this frame (the origin for a massless body).
    #[must_use]
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 { self.first_moment * (1.0 / self.mass) } else { Vec3::ZERO }
    }
    /// Rotational inertia about the centre of mass.
    #[must_use]
    pub fn rot_at_com(&self) -> Mat3 {
        let c = self.com();
        self.rot_at_origin - (Mat3::scalar(c.dot(c)) - Mat3::outer(c, c)).scale(self.mass)
    }
    /// The momentum `I v` of the body moving with twist `v` (same frame).
    #[inline]
    #[must_use]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let h = self.first_moment;
        Force {
            angular: self.rot_at_origin * v.angular + h.cross(v.linear),
            linear: v.linear * self.mass - h.cross(v.angular),
        }
    }
    /// This inertia, given in frame B, expressed in frame A where `a_m_b` is B's pose in A.
    ///
    /// With `R, t` the rotation and translation of `a_m_b`: `m` is unchanged, `h_A = R h + m t`,
    /// and summing `m (|Rp + t|^2 1 - (Rp + t)(Rp + t)^T)` over the mass points gives, with
    /// `u = R h + (m/2) t`,
    /// `I_A = R I_B R^T + 2 (u . t) 1 - (u t^T + t u^T)`.
    /// Every term is symmetric, so only the six distinct entries are computed (CRBA's
    /// composite inertias go through here once per body); `I_B` is read from its upper
    /// triangle, as the symmetric tensor it is.
    #[inline]
    #[must_use]
    pub fn transformed(&self, a_m_b: &Se3) -> Inertia {
        let r = &a_m_b.rot;
        self.moved(*r * self.first_moment, Mat3::congruence_symmetric(r, &self.rot_at_origin), a_m_b.trans)
    }

    /// [`Inertia::transformed`] for a pose whose rotation turns about the coordinate axis
    /// `axis` (0, 1, 2 for x, y, z) by the angle of sine `s` and cosine `c`, as a joint frame
    /// aligned with its parent does: `R I R^T` then only mixes the rows and columns of the
    /// plane turned, and `R h` two components, about half the products of the general case
    /// (CRBA's composite inertias go through here for most joints). The same inertia to
    /// rounding.
    #[inline]
    #[must_use]
    pub(crate) fn transformed_about_axis<const AXIS: usize>(&self, s: f64, c: f64, t: Vec3) -> Inertia {
        // The plane turned: a towards b (x: y -> z, y: z -> x, z: x -> y), R_ab = -s, R_ba = s.
        // The axis is a constant, so that every index below is one.
        let (a, b, e) = ((AXIS + 1) % 3, (AXIS + 2) % 3, AXIS);
        let upper = |i: usize, j: usize| self.rot_at_origin.0[i.min(j)][i.max(j)];
        let (saa, sbb, sab) = (upper(a, a), upper(b, b), upper(a, b));
        let (sae, sbe) = (upper(a, e), upper(b, e));
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let mut rot = [[0.0; 3]; 3];
        rot[a][a] = cc * saa - 2.0 * cs * sab + ss * sbb;
        rot[b][b] = ss * saa + 2.0 * cs * sab + cc * sbb;
        rot[e][e] = upper(e, e);
        let ab = cs * (saa - sbb) + (cc - ss) * sab;
        let (ae, be) = (c * sae - s * sbe, s * sae + c * sbe);
        (rot[a][b], rot[b][a]) = (ab, ab);
        (rot[a][e], rot[e][a]) = (ae, ae);
        (rot[b][e], rot[e][b]) = (be, be);
        let h = self.first_moment;
        let mut rh = h;
        rh.0[a] = c * h[a] - s * h[b];
        rh.0[b] = s * h[a] + c * h[b];
        self.moved(rh, Mat3(rot), t)
    }

    /// The parallel-axis part of [`Inertia::transformed`]: from the rotated first moment `rh`
    /// and rotational inertia `rot`, the inertia moved by `t`.
    #[inline]
    fn moved(&self, rh: Vec3, rot: Mat3, t: Vec3) -> Inertia {
        let m = self.mass;
        let u = rh + t * (0.5 * m);
        // On the diagonal, 2 (u . t) - 2 u_i t_i: twice the two other products u_j t_j.
        let ut = [u[0] * t[0], u[1] * t[1], u[2] * t[2]];
        let off = |i: usize, j: usize| rot.0[i][j] - (u[i] * t[j] + t[i] * u[j]);
        let rot_at_origin = Mat3::symmetric(
            rot.0[0][0] + 2.0 * (ut[1] + ut[2]),
            off(0, 1),
            off(0, 2),
            rot.0[1][1] + 2.0 * (ut[0] + ut[2]),
            off(1, 2),
            rot.0[2][2] + 2.0 * (ut[0] + ut[1]),
        );
        Inertia { mass: m, first_moment: rh + t * m, rot_at_origin }
    }
    /// The 6x6 matrix acting on `[angular; linear]` twists, row-major.
    #[must_use]
    pub fn to_matrix(&self) -> [[f64; 6]; 6] {
        let mut out = [[0.0; 6]; 6];
        let hx = Mat3::skew(self.first_moment);
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] = self.rot_at_origin.0[i][j];
                out[i][j + 3] = hx.0[i][j];
                out[i + 3][j] = -hx.0[i][j];
            }
            out[i + 3][i + 3] = self.mass;
        }
        out
    }
    /// Kinetic energy `v . I v / 2` of the body moving with twist `v`.
    #[must_use]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

impl Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rot_at_origin: self.rot_at_origin + o.rot_at_origin,
        }
    }
}

impl AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::rotation::from_rpy;

    fn sample() -> Inertia {
        Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.2, 0.05),
            Mat3::symmetric(0.03, 0.001, -0.002, 0.02, 0.0005, 0.025),
        )
    }

    #[test]
    fn transformed_inertia_gives_the_same_momentum_and_energy() {
        // Momentum is a force: I_A (X v) must equal X* (I_B v) for any twist v; this checks
        // the expanded parallel-axis formula against the definition.
        let ib = sample();
        let a_m_b = Se3::new(from_rpy(0.3, -0.4, 1.2), Vec3::new(0.5, 0.1, -0.3));
        let ia = ib.transformed(&a_m_b);
        let v_b = Motion::new(Vec3::new(0.3, -1.0, 0.7), Vec3::new(0.2, 0.4, -0.6));
        let v_a = a_m_b.act_motion(&v_b);
        let lhs = ia.mul_motion(&v_a);
        let rhs = a_m_b.act_force(&ib.mul_motion(&v_b));
        assert!((lhs.angular - rhs.angular).max_abs() < 1e-14);
        assert!((lhs.linear - rhs.linear).max_abs() < 1e-14);
        assert!((ia.kinetic_energy(&v_a) - ib.kinetic_energy(&v_b)).abs() < 1e-14);
        assert!((ia.com() - a_m_b.act_point(ib.com())).max_abs() < 1e-15);
        let rot_com = Mat3::congruence(&a_m_b.rot, &ib.rot_at_com());
        assert!((ia.rot_at_com() - rot_com).max_abs() < 1e-15);
    }

    #[test]
    fn an_axis_rotation_moves_an_inertia_as_its_matrix_does() {
        // The written-out plane rotation against the general congruence: the same inertia
        // to rounding (entries up to ~1, so 1e-15 is a few ulps).
        let ib = sample();
        let t = Vec3::new(0.5, 0.1, -0.3);
        let (s, c) = 0.83_f64.sin_cos();
        for (axis, unit) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
            for sign in [1.0, -1.0] {
                let r = crate::spatial::rotation::axis_angle_sin_cos(unit * sign, s, c);
                let general = ib.transformed(&Se3::new(r, t));
                let fast = match axis {
                    0 => ib.transformed_about_axis::<0>(s * sign, c, t),
                    1 => ib.transformed_about_axis::<1>(s * sign, c, t),
                    _ => ib.transformed_about_axis::<2>(s * sign, c, t),
                };
                assert_eq!(fast.mass, general.mass);
                let (dh, di) = (
                    (fast.first_moment - general.first_moment).max_abs(),
                    (fast.rot_at_origin - general.rot_at_origin).max_abs(),
                );
                assert!(dh < 1e-15 && di < 1e-15, "axis {axis}: {dh:e} {di:e}");
            }
        }
    }
}
