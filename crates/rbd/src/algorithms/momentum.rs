//! Spatial momentum, its rate, and the robot's energies.

use crate::algorithms::com::body_first_moment;
use crate::data::Data;
use crate::model::{Model, RootJoint};
use crate::passes::Passes;
use crate::spatial::{Force, Motion, Vec3};
use faer::Mat;

/// Total spatial momentum `[angular about the world origin; linear]`, world axes. Needs
/// [`crate::forward_kinematics_velocity`] first. Use [`Force::moment_about`] for another point.
#[must_use]
pub fn spatial_momentum(model: &Model, data: &Data) -> Force {
    data.require_passes(Passes::POSES.union(Passes::TWISTS), "spatial_momentum");
    let mut h = Force::ZERO;
    for i in 0..model.n_bodies() {
        h += data.o_m_i[i].act_force(&model.inertia[i].mul_motion(&data.v[i]));
    }
    h
}

/// The momentum matrix `A_h(q)` (6 x nv, rows `[angular about the world origin; linear]`,
/// world axes): the total spatial momentum is `A_h v` for every joint velocity `v`
/// (Orin and Goswami's centroidal momentum matrix, taken about the world origin rather than
/// the CoM). Needs [`crate::forward_kinematics`] first.
///
/// The column of joint `i` is the momentum of the subtree it carries when it alone moves
/// at unit rate: the subtree's composite inertia times the joint's motion subspace, both in
/// the world frame. Summing each body's world inertia into its parent's, children first,
/// gives every subtree's mass and first moment on the way: they are left in
/// `data.subtree_mass`, `data.subtree_first_moment` and `data.com` exactly as
/// [`crate::subtree_moments`] leaves them.
///
/// Several momenta at one configuration (`A_h` times each column of a Jacobian, say) then
/// cost one composite pass and a 6 x nv product each, not a twist pass each.
pub fn momentum_matrix<'d>(model: &Model, data: &'d mut Data) -> &'d Mat<f64> {
    data.require_passes(Passes::POSES, "momentum_matrix");
    let nb = model.n_bodies();
    for i in 0..nb {
        data.world_composite[i] = model.inertia[i].transformed(&data.o_m_i[i]);
    }
    for i in (1..nb).rev() {
        let child = data.world_composite[i];
        data.world_composite[model.parent[i]] += child;
    }
    for (i, composite) in data.world_composite.iter().enumerate() {
        data.subtree_mass[i] = composite.mass;
        data.subtree_first_moment[i] = composite.first_moment;
    }
    data.com = data.subtree_first_moment[0] * (1.0 / data.subtree_mass[0]);
    let a_h = &mut data.momentum_matrix;
    for i in 1..nb {
        let s = model.joint[i].motion_subspace_in(&data.o_m_i[i]);
        let column = data.world_composite[i].mul_motion(&s);
        write_column(a_h, model.v_index(model.q_index[i]), &column);
    }
    if matches!(model.root, RootJoint::FreeFlyer) {
        // The root twist's coordinates are the root frame's: unit angular rates about its
        // axes through its origin, then unit linear rates along them.
        let root = data.o_m_i[0];
        for k in 0..3 {
            let e = root.rot.column(k);
            let spin = data.world_composite[0].mul_motion(&Motion::new(e, root.trans.cross(e)));
            let slide = data.world_composite[0].mul_motion(&Motion::new(Vec3::ZERO, e));
            write_column(a_h, k, &spin);
            write_column(a_h, k + 3, &slide);
        }
    }
    &data.momentum_matrix
}

fn write_column(a_h: &mut Mat<f64>, col: usize, momentum: &Force) {
    for (r, value) in momentum.to_array().into_iter().enumerate() {
        a_h[(r, col)] = value;
    }
}

/// Rate of the total spatial momentum in the inertial frame, world axes, about the world
/// origin: the sum of `I a + v x* I v` over bodies. Needs
/// [`crate::forward_kinematics_acceleration`] first. By Newton-Euler for the whole robot it
/// equals the external wrench plus gravity (the centroidal model, eqs. 10-11).
#[must_use]
pub fn momentum_rate(model: &Model, data: &Data) -> Force {
    data.require_passes(Passes::POSES.union(Passes::TWISTS).union(Passes::ACCELERATIONS), "momentum_rate");
    let mut hdot = Force::ZERO;
    for i in 0..model.n_bodies() {
        let (inertia, v) = (&model.inertia[i], &data.v[i]);
        let fi = inertia.mul_motion(&data.a[i]) + v.cross_force(&inertia.mul_motion(v));
        hdot += data.o_m_i[i].act_force(&fi);
    }
    hdot
}

/// Kinetic energy. Needs [`crate::forward_kinematics_velocity`] first.
#[must_use]
pub fn kinetic_energy(model: &Model, data: &Data) -> f64 {
    data.require_passes(Passes::TWISTS, "kinetic_energy");
    (0..model.n_bodies()).map(|i| model.inertia[i].kinetic_energy(&data.v[i])).sum()
}

/// Potential energy `-m g . c` relative to the world origin. Needs
/// [`crate::forward_kinematics`] first.
#[must_use]
pub fn potential_energy(model: &Model, data: &Data) -> f64 {
    data.require_passes(Passes::POSES, "potential_energy");
    let mut first_moment = Vec3::ZERO;
    for i in 0..model.n_bodies() {
        first_moment += body_first_moment(model, data, i);
    }
    -model.gravity.dot(first_moment)
}
