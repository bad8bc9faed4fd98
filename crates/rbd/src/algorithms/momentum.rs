//! Spatial momentum, its rate, and the robot's energies.

use crate::algorithms::com::body_first_moment;
use crate::data::Data;
use crate::model::Model;
use crate::passes::Passes;
use crate::spatial::{Force, Vec3};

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
