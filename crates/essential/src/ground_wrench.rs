//! The ground wrench as an affine function of the state accelerations (eqs. 26-28 and the
//! appendix): `[F0; M0] = A_theta thetaddot + d_theta`.
//!
//! Two independent ways to get it, which a test proves equal:
//! - [`by_parts_newton_euler`]: the paper's appendix, Newton-Euler called with the
//!   acceleration "by parts" (eqs. A.1-A.3), skipping the columns whose `phiddot` is zero;
//! - [`by_parts_momentum`]: only rows 1-6 are needed, and they are the rate of the total
//!   momentum minus gravity (eqs. 10-11), so the acceleration-linear part of column `i` is
//!   the momentum of the robot moving with joint velocity `J_theta(:, i)`, `A_h J_theta(:, i)`
//!   with `A_h` the momentum matrix: one drift pass, one composite-inertia pass for `A_h`,
//!   no backward force recursion.

use egait_rbd::{Data, Force, Model, Vec3, forward_kinematics_drift, momentum_matrix, momentum_rate, rnea};
use faer::Mat;

/// Rows 1-6 of eq. (27): the ground wrench on the stance foot, in Sigma0 about its origin,
/// as `sum_i columns[i] * thetaddot[i] + constant`.
#[derive(Clone, Debug, PartialEq)]
pub struct AffineWrench {
    /// `A_theta(1:6, i)` for each component of theta (zero where skipped).
    pub columns: Vec<Force>,
    /// `d_theta(1:6)`.
    pub constant: Force,
}

impl AffineWrench {
    /// A zero affine wrench for `n_theta` state components.
    pub fn new(n_theta: usize) -> AffineWrench {
        AffineWrench { columns: vec![Force::ZERO; n_theta], constant: Force::ZERO }
    }

    /// The wrench for the given `thetaddot` (eq. 27).
    pub fn evaluate(&self, theta_ddot: &[f64]) -> Force {
        self.columns.iter().zip(theta_ddot).fold(self.constant, |w, (c, &a)| w + *c * a)
    }
}

/// Inputs shared by both constructions: the joint motion of eqs. (48)-(51).
pub struct JointMotion<'a> {
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities `qd = J_theta thetadot` (eq. 48).
    pub qd: &'a [f64],
    /// Columns of `J_theta = J_xi^-1 J_d` (eq. 50), one joint vector per theta component;
    /// `None` for a column that is not needed (its `thetaddot` is known to be zero).
    pub j_theta: &'a [Option<&'a [f64]>],
    /// `Jdot_theta thetadot` (eq. 51).
    pub j_theta_dot_theta_dot: &'a [f64],
}

/// The appendix's construction: `NE_i = NE(q, qd, J_theta(:, i) + Jdot_theta thetadot)`
/// (eq. A.2), `NE_{m+3} = NE(q, qd, Jdot_theta thetadot)` (eq. A.3),
/// `A_theta(:, i) = NE_i - NE_{m+3}`, `d_theta = NE_{m+3}`. Skipped columns cost nothing.
/// `scratch` holds one joint vector.
pub fn by_parts_newton_euler(
    model: &Model,
    data: &mut Data,
    motion: &JointMotion<'_>,
    scratch: &mut [f64],
    out: &mut AffineWrench,
) {
    rnea(model, data, motion.q, motion.qd, motion.j_theta_dot_theta_dot);
    let base = data.root_wrench;
    out.constant = base;
    for (column, j) in out.columns.iter_mut().zip(motion.j_theta) {
        *column = match j {
            Some(j) => {
                for ((s, a), b) in scratch.iter_mut().zip(*j).zip(motion.j_theta_dot_theta_dot) {
                    *s = a + b;
                }
                rnea(model, data, motion.q, motion.qd, scratch);
                data.root_wrench - base
            }
            None => Force::ZERO,
        };
    }
}

/// The momentum construction: ground wrench = rate of total momentum minus gravity
/// (eqs. 10-11), about the Sigma0 origin. The model must be rooted (fixed, identity
/// placement) at the stance sole so that world = Sigma0.
pub fn by_parts_momentum(model: &Model, data: &mut Data, motion: &JointMotion<'_>, out: &mut AffineWrench) {
    forward_kinematics_drift(model, data, motion.q, motion.qd);
    by_parts_momentum_at_drift(model, data, motion, out);
}

/// [`by_parts_momentum`] on a workspace that already holds the poses at `motion.q`, the
/// twists at `motion.qd` and the drift accelerations there
/// ([`egait_rbd::forward_kinematics_drift`], or what `egait_kinematics::joint_accelerations`
/// leaves in the task's workspace): no pose pass.
///
/// The momentum rate is affine in the joint accelerations, `hdot = A_h(q) qdd + hdot(q, qd, 0)`,
/// with `A_h` the momentum matrix (`h = A_h qd`): the drift part is read from the drift
/// accelerations, and every acceleration-linear part (each needed column of `J_theta`, and
/// `Jdot_theta thetadot`) is one product with `A_h`, built once at these poses.
pub fn by_parts_momentum_at_drift(
    model: &Model,
    data: &mut Data,
    motion: &JointMotion<'_>,
    out: &mut AffineWrench,
) {
    let hdot_drift = momentum_rate(model, data);
    let a_h = momentum_matrix(model, data);
    for (column, j) in out.columns.iter_mut().zip(motion.j_theta) {
        *column = match j {
            Some(j) => momentum_at_rates(a_h, j),
            None => Force::ZERO,
        };
    }
    let hdot = hdot_drift + momentum_at_rates(a_h, motion.j_theta_dot_theta_dot);
    // The momentum matrix's composite pass has left the CoM too.
    out.constant = hdot - gravity_wrench(model, data.com);
}

/// `A_h v`: the spatial momentum `[angular; linear]` of the robot moving with joint velocity `v`.
fn momentum_at_rates(a_h: &Mat<f64>, v: &[f64]) -> Force {
    let mut h = [0.0; 6];
    for (c, &rate) in v.iter().enumerate() {
        for (r, h) in h.iter_mut().enumerate() {
            *h += a_h[(r, c)] * rate;
        }
    }
    Force::new(Vec3::new(h[0], h[1], h[2]), Vec3::new(h[3], h[4], h[5]))
}

/// The wrench of gravity on the whole robot about the world origin: `[c x m g; m g]`.
pub fn gravity_wrench(model: &Model, com: Vec3) -> Force {
    let weight = model.gravity() * model.total_mass();
    Force::new(com.cross(weight), weight)
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_rbd::{Rooting, robots::ROMEO_URDF};

    fn wave(n: usize, phase: f64, scale: f64) -> Vec<f64> {
        (0..n).map(|i| scale * (0.7 * i as f64 + phase).sin()).collect()
    }

    /// The self-contained momentum form (its own drift pass on a fresh workspace) gives the
    /// appendix's Newton-Euler wrench, column by column and constant.
    #[test]
    fn the_momentum_form_from_scratch_equals_newton_euler_by_parts() {
        let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
        let n = model.nq();
        let (q, qd, jdd) = (wave(n, 0.0, 0.4), wave(n, 1.0, 1.5), wave(n, 2.0, 3.0));
        let (jx, jy) = (wave(n, 3.0, 1.0), wave(n, 4.0, 1.0));
        let columns: [Option<&[f64]>; 3] = [Some(&jx), Some(&jy), None];
        let motion = JointMotion { q: &q, qd: &qd, j_theta: &columns, j_theta_dot_theta_dot: &jdd };
        let (mut momentum, mut newton_euler) = (AffineWrench::new(3), AffineWrench::new(3));
        by_parts_momentum(&model, &mut Data::new(&model), &motion, &mut momentum);
        let mut scratch = vec![0.0; n];
        by_parts_newton_euler(&model, &mut Data::new(&model), &motion, &mut scratch, &mut newton_euler);
        let pairs = momentum.columns.iter().zip(&newton_euler.columns);
        for (a, b) in pairs.chain([(&momentum.constant, &newton_euler.constant)]) {
            let (a, b) = (a.to_array(), b.to_array());
            let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12 * scale, "momentum {a:?} vs Newton-Euler {b:?}");
            }
        }
    }
}
