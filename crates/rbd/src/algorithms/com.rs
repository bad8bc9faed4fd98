//! Centre of mass, its Jacobian and its drift.

use crate::algorithms::frames::point_acceleration;
use crate::algorithms::kinematics::{forward_kinematics, forward_kinematics_drift};
use crate::data::Data;
use crate::joint::JointKind;
use crate::model::{Model, RootJoint};
use crate::passes::Passes;
use crate::spatial::Vec3;
use faer::Mat;

/// Centre of mass in the world (also `data.com`), with the subtree masses and first moments.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Vec3 {
    forward_kinematics(model, data, q);
    subtree_moments(model, data)
}

/// The first moment of mass `m c` of body `i` about the world origin, world axes, given its
/// pose in `data.o_m_i`: the CoM and the potential energy both sum it.
#[inline]
pub(crate) fn body_first_moment(model: &Model, data: &Data, i: usize) -> Vec3 {
    let inertia = &model.inertia[i];
    data.o_m_i[i].rot * inertia.first_moment + data.o_m_i[i].trans * inertia.mass
}

/// The CoM given the body poses already in `data.o_m_i`.
pub fn subtree_moments(model: &Model, data: &mut Data) -> Vec3 {
    data.require_passes(Passes::POSES, "subtree_moments");
    let nb = model.n_bodies();
    for i in 0..nb {
        data.subtree_mass[i] = model.inertia[i].mass;
        data.subtree_first_moment[i] = body_first_moment(model, data, i);
    }
    for i in (1..nb).rev() {
        let p = model.parent[i];
        data.subtree_mass[p] += data.subtree_mass[i];
        let h = data.subtree_first_moment[i];
        data.subtree_first_moment[p] += h;
    }
    data.com = data.subtree_first_moment[0] * (1.0 / data.subtree_mass[0]);
    data.com
}

/// CoM and its 3 x nv Jacobian (world axes), in `data.com` and `data.com_jacobian`.
pub fn com_jacobian<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    let c = center_of_mass(model, data, q);
    let total = data.subtree_mass[0];
    let jac = &mut data.com_jacobian;
    for i in 1..model.n_bodies() {
        let col = model.v_index(model.q_index[i]);
        let pose = &data.o_m_i[i];
        let w = pose.rot * model.joint[i].axis;
        let (m, h) = (data.subtree_mass[i], data.subtree_first_moment[i]);
        let column = match model.joint[i].kind {
            JointKind::Revolute => w.cross(h - pose.trans * m) * (1.0 / total),
            JointKind::Prismatic => w * (m / total),
        };
        for r in 0..3 {
            jac[(r, col)] = column[r];
        }
    }
    if matches!(model.root, RootJoint::FreeFlyer) {
        let root = data.o_m_i[0];
        for k in 0..3 {
            let e = root.rot.column(k);
            let ang = e.cross(c - root.trans);
            for r in 0..3 {
                jac[(r, k)] = ang[r];
                jac[(r, k + 3)] = e[r];
            }
        }
    }
    &data.com_jacobian
}

/// CoM velocity in the world. Needs [`crate::forward_kinematics_velocity`] first.
#[must_use]
pub fn com_velocity(model: &Model, data: &Data) -> Vec3 {
    data.require_passes(Passes::POSES.union(Passes::TWISTS), "com_velocity");
    let mut sum = Vec3::ZERO;
    for i in 0..model.n_bodies() {
        let inertia = &model.inertia[i];
        let (v, rot) = (&data.v[i], &data.o_m_i[i].rot);
        // m v_c = m v_o + omega x h, rotated to world.
        sum += *rot * (v.linear * inertia.mass + v.angular.cross(inertia.first_moment));
    }
    sum * (1.0 / model.total_mass())
}

/// The CoM drift `Jdot_com qd` (world axes): the CoM acceleration for zero joint (and root)
/// accelerations. Runs [`forward_kinematics_drift`], so `data.a` then holds drift terms.
pub fn com_drift(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Vec3 {
    forward_kinematics_drift(model, data, q, qd);
    com_acceleration(model, data)
}

/// CoM acceleration in the world from the accelerations already in `data.a`.
#[must_use]
pub fn com_acceleration(model: &Model, data: &Data) -> Vec3 {
    data.require_passes(Passes::POSES.union(Passes::TWISTS).union(Passes::ACCELERATIONS), "com_acceleration");
    let mut sum = Vec3::ZERO;
    for i in 0..model.n_bodies() {
        let inertia = &model.inertia[i];
        if inertia.mass == 0.0 {
            continue;
        }
        sum += point_acceleration(data, i, inertia.com()).linear * inertia.mass;
    }
    sum * (1.0 / model.total_mass())
}
