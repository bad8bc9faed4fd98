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
        let x = model.joint[i].placement(&model.x_tree[i], q[model.q_index[i]]);
        data.li_m_i[i] = x;
        data.o_m_i[i] = data.o_m_i[model.parent[i]] * x;
    }
    data.finish_pass(Passes::POSES);
}

/// Poses and body twists (`data.v`, body frames).
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    check_len(model, "qd", qd);
    forward_kinematics(model, data, q);
    data.start_pass(q, Some(qd));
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
    let a_root = match model.root {
        RootJoint::Fixed { .. } => Motion::ZERO,
        RootJoint::FreeFlyer => data.root.acceleration,
    };
    acceleration_pass(model, data, q, qd, qdd, a_root);
}

/// Forward kinematics with zero joint and root accelerations: `data.a` then holds the
/// velocity-product terms only, from which every Jacobian drift `Jdot qd` is read.
pub fn forward_kinematics_drift(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    let zeros = std::mem::take(&mut data.zeros);
    acceleration_pass(model, data, q, qd, &zeros, Motion::ZERO);
    data.zeros = zeros;
}

fn acceleration_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], a_root: Motion) {
    forward_kinematics_velocity(model, data, q, qd);
    data.a[0] = a_root;
    for i in 1..model.n_bodies() {
        let k = model.q_index[i];
        let jm = &model.joint[i];
        let vj = jm.twist(qd[k]);
        data.a[i] = data.li_m_i[i].act_inv_motion(&data.a[model.parent[i]])
            + jm.twist(qdd[k])
            + data.v[i].cross_motion(&vj);
    }
    data.finish_pass(Passes::ACCELERATIONS);
}

pub(crate) fn root_velocity(model: &Model, data: &Data) -> Motion {
    match model.root {
        RootJoint::Fixed { .. } => Motion::ZERO,
        RootJoint::FreeFlyer => data.root.velocity,
    }
}
