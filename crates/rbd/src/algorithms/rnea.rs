//! Recursive Newton-Euler inverse dynamics (the paper's eqs. 6-9).

use crate::algorithms::kinematics::root_velocity;
use crate::data::Data;
use crate::model::{Model, RootJoint};
use crate::passes::Passes;
use crate::spatial::{Force, Motion};

/// Inverse dynamics: joint torques `data.tau` (returned) and the root wrench
/// `data.root_wrench` for joint positions, rates and accelerations.
///
/// Rooted at the stance sole with a fixed root, `data.root_wrench` is the ground wrench
/// (F0, M0) of eq. (7) in Sigma0, and `tau` the joint torques: `[F0, M0, tau] = NE(q, qd, qdd)`.
/// For a free-flyer root, `data.root.acceleration` is the root's acceleration and the root
/// wrench is the wrench the root joint must transmit (zero for a free-floating motion).
pub fn rnea<'d>(model: &Model, data: &'d mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> &'d [f64] {
    rnea_impl(model, data, q, qd, qdd, None);
    &data.tau
}

/// [`rnea`] with external wrenches `f_ext[body]` acting on each body (body frame, about the
/// body origin). They enter with a minus sign: the joints need to supply less.
pub fn rnea_with_external_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f_ext: &[Force],
) -> &'d [f64] {
    assert_eq!(f_ext.len(), model.n_bodies(), "f_ext needs one wrench per body");
    rnea_impl(model, data, q, qd, qdd, Some(f_ext));
    &data.tau
}

/// Coriolis, centrifugal and gravity forces `b(q, qd)` = `rnea(q, qd, 0)` (root acceleration
/// zero for a free-flyer); the root part is in `data.root_wrench`.
pub fn bias_forces<'d>(model: &Model, data: &'d mut Data, q: &[f64], qd: &[f64]) -> &'d [f64] {
    let zeros = std::mem::take(&mut data.zeros);
    let saved = data.root.acceleration;
    data.root.acceleration = Motion::ZERO;
    rnea_impl(model, data, q, qd, &zeros, None);
    data.root.acceleration = saved;
    data.zeros = zeros;
    &data.tau
}

fn rnea_impl(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], f_ext: Option<&[Force]>) {
    let n = model.nq();
    assert!(q.len() == n && qd.len() == n && qdd.len() == n, "q, qd, qdd need {n} entries each");
    data.start_pass(q, Some(qd));
    let root_pose = data.root_pose(model);
    // Gravity as a fictitious upward acceleration of the root (Featherstone), in root axes.
    let g_root = root_pose.rot.transpose_mul(model.gravity);
    let a_root = match model.root {
        RootJoint::Fixed { .. } => Motion::ZERO,
        RootJoint::FreeFlyer => data.root.acceleration,
    };
    data.li_m_i[0] = root_pose;
    data.v[0] = root_velocity(model, data);
    data.a_gf[0] = a_root - Motion::new(crate::spatial::Vec3::ZERO, g_root);
    let i0 = &model.inertia[0];
    data.f[0] = i0.mul_motion(&data.a_gf[0]) + data.v[0].cross_force(&i0.mul_motion(&data.v[0]));
    // Forward pass: velocities, accelerations and the net force each body needs (eq. 6-9).
    for i in 1..model.n_bodies() {
        let (p, k, jm) = (model.parent[i], model.q_index[i], &model.joint[i]);
        let x = jm.placement(&model.x_tree[i], q[k]);
        data.li_m_i[i] = x;
        let vj = jm.twist(qd[k]);
        let v = x.act_inv_motion(&data.v[p]) + vj;
        let a = x.act_inv_motion(&data.a_gf[p]) + jm.twist(qdd[k]) + v.cross_motion(&vj);
        let inertia = &model.inertia[i];
        data.f[i] = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
        data.v[i] = v;
        data.a_gf[i] = a;
    }
    if let Some(f_ext) = f_ext {
        for (f, fe) in data.f.iter_mut().zip(f_ext) {
            *f -= *fe;
        }
    }
    // Backward pass: joint torques, forces passed to the parent.
    for i in (1..model.n_bodies()).rev() {
        let fi = data.f[i];
        data.tau[model.q_index[i]] = model.joint[i].project(&fi);
        let to_parent = data.li_m_i[i].act_force(&fi);
        data.f[model.parent[i]] += to_parent;
    }
    data.root_wrench = data.f[0];
    // The forward pass computed the body twists as forward_kinematics_velocity does.
    data.finish_pass(Passes::TWISTS);
}
