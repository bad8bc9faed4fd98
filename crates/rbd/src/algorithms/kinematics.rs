//! Forward kinematics: pose, twist and spatial acceleration of every body.

use crate::data::Data;
use crate::model::{Model, RootJoint};
use crate::passes::Passes;
use crate::spatial::Motion;

fn check_len(model: &Model, what: &str, v: &[f64]) {
    assert_eq!(v.len(), model.nq(), "{what} has {} entries; the model has {} joints", v.len(), model.nq());
}

/// Poses of every body in its parent (`data.li_m_i`) and in the world (`data.o_m_i`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    check_len(model, "q", q);
    data.start_pass(q, None);
    data.o_m_i[0] = data.root_pose(model);
    data.li_m_i[0] = data.o_m_i[0];
    for i in 1..model.n_bodies() {
        let (frame, o_m_parent) = (model.joint_frame[i], &data.o_m_i[model.parent[i]]);
        let (li_m_i, o_m_i) = model.joint[i].poses(&model.x_tree[i], frame, q[model.q_index[i]], o_m_parent);
        data.li_m_i[i] = li_m_i;
        data.o_m_i[i] = o_m_i;
    }
    data.finish_pass(Passes::POSES);
}

/// Poses and body twists (`data.v`, body frames).
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    check_len(model, "qd", qd);
    forward_kinematics(model, data, q);
    body_twists(model, data, qd);
}

/// The body twists (`data.v`, body frames) for joint rates `qd` at the poses already in
/// `data`: the part of [`forward_kinematics_velocity`] after the poses. Needs
/// [`forward_kinematics`] first. Several rate vectors at one configuration (the columns of a
/// Jacobian taken as rates, say) then pay for the poses once.
pub fn body_twists(model: &Model, data: &mut Data, qd: &[f64]) {
    check_len(model, "qd", qd);
    data.require_passes(Passes::POSES, "body_twists");
    data.start_rate_pass(qd);
    data.v[0] = root_velocity(model, data);
    for i in 1..model.n_bodies() {
        let vj = model.joint[i].twist(qd[model.q_index[i]]);
        data.v[i] = data.li_m_i[i].act_inv_motion(&data.v[model.parent[i]]) + vj;
    }
    data.finish_pass(Passes::TWISTS);
}

/// Poses, twists and spatial accelerations (`data.a`, body frames, without gravity).
pub fn forward_kinematics_acceleration(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    check_len(model, "qdd", qdd);
    check_len(model, "qd", qd);
    let a_root = match model.root {
        RootJoint::Fixed { .. } => Motion::ZERO,
        RootJoint::FreeFlyer => data.root.acceleration,
    };
    forward_kinematics(model, data, q);
    rates_pass(model, data, qd, qdd, a_root);
}

/// Forward kinematics with zero joint and root accelerations: `data.a` then holds the
/// velocity-product terms only, from which every Jacobian drift `Jdot qd` is read.
pub fn forward_kinematics_drift(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    check_len(model, "qd", qd);
    forward_kinematics(model, data, q);
    body_drift(model, data, qd);
}

/// The twists and drift accelerations of [`forward_kinematics_drift`] at the poses already in
/// `data` (zero joint and root accelerations). Needs [`forward_kinematics`] first: a caller
/// that has just evaluated the poses at `q` (an inverse-kinematics solve, say) does not pay
/// for them again.
pub fn body_drift(model: &Model, data: &mut Data, qd: &[f64]) {
    check_len(model, "qd", qd);
    data.require_passes(Passes::POSES, "body_drift");
    let zeros = std::mem::take(&mut data.zeros);
    rates_pass(model, data, qd, &zeros, Motion::ZERO);
    data.zeros = zeros;
}

/// Twists and accelerations at the poses in `data`, in one sweep: each body's twist is
/// used by its acceleration while it is at hand, rather than stored and read back by a
/// second pass.
fn rates_pass(model: &Model, data: &mut Data, qd: &[f64], qdd: &[f64], a_root: Motion) {
    data.start_rate_pass(qd);
    data.v[0] = root_velocity(model, data);
    data.a[0] = a_root;
    for i in 1..model.n_bodies() {
        let (k, parent, x) = (model.q_index[i], model.parent[i], &data.li_m_i[i]);
        let jm = &model.joint[i];
        let vj = jm.twist(qd[k]);
        let v = x.act_inv_motion(&data.v[parent]) + vj;
        data.a[i] = x.act_inv_motion(&data.a[parent]) + jm.twist(qdd[k]) + v.cross_motion(&vj);
        data.v[i] = v;
    }
    data.finish_pass(Passes::TWISTS.union(Passes::ACCELERATIONS));
}

pub(crate) fn root_velocity(model: &Model, data: &Data) -> Motion {
    match model.root {
        RootJoint::Fixed { .. } => Motion::ZERO,
        RootJoint::FreeFlyer => data.root.velocity,
    }
}
