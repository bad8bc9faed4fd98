//! Frame placements, velocities, accelerations and Jacobians (world-aligned, at the frame
//! origin: Pinocchio's LOCAL_WORLD_ALIGNED).

use crate::data::Data;
use crate::joint::JointKind;
use crate::model::{FrameId, Model, RootJoint};
use crate::passes::Passes;
use crate::spatial::{Motion, Se3, Vec3};
use faer::MatMut;

/// Pose of a frame in the world. Needs [`crate::forward_kinematics`] first.
#[must_use]
pub fn frame_pose(model: &Model, data: &Data, frame: FrameId) -> Se3 {
    data.require_passes(Passes::POSES, "frame_pose");
    let f = &model.frames[frame];
    data.o_m_i[f.body] * f.placement
}

/// Velocity of a frame: `[angular; linear velocity of its origin]`, in world axes. Needs
/// [`crate::forward_kinematics_velocity`] first.
#[must_use]
pub fn frame_velocity(model: &Model, data: &Data, frame: FrameId) -> Motion {
    data.require_passes(Passes::POSES.union(Passes::TWISTS), "frame_velocity");
    let f = &model.frames[frame];
    let (v, rot) = (&data.v[f.body], &data.o_m_i[f.body].rot);
    let p = f.placement.trans;
    Motion::new(*rot * v.angular, *rot * (v.linear + v.angular.cross(p)))
}

/// Classical acceleration of a frame: `[angular acceleration; acceleration of its origin]`,
/// in world axes. Needs [`crate::forward_kinematics_acceleration`] first; after
/// [`crate::forward_kinematics_drift`] it is the drift `Jdot qd` of [`frame_jacobian`].
#[must_use]
pub fn frame_acceleration(model: &Model, data: &Data, frame: FrameId) -> Motion {
    data.require_passes(
        Passes::POSES.union(Passes::TWISTS).union(Passes::ACCELERATIONS),
        "frame_acceleration",
    );
    let f = &model.frames[frame];
    let p = f.placement.trans;
    point_acceleration(data, f.body, p)
}

/// Classical acceleration of body point `p` (body coordinates), world axes. Inlined, so that
/// a caller summing the linear part only (the CoM acceleration) does not rotate the angular one.
#[inline]
pub(crate) fn point_acceleration(data: &Data, body: usize, p: Vec3) -> Motion {
    let (v, a, rot) = (&data.v[body], &data.a[body], &data.o_m_i[body].rot);
    let v_p = v.linear + v.angular.cross(p);
    let a_p = a.linear + a.angular.cross(p) + v.angular.cross(v_p);
    Motion::new(*rot * a.angular, *rot * a_p)
}

/// Writes the 6 x nv Jacobian of a frame into `out`: rows `[angular; linear]`, world axes,
/// linear part for the frame origin, so `frame_velocity = J v`. Needs
/// [`crate::forward_kinematics`] first. Columns of joints not supporting the frame are zeroed.
pub fn frame_jacobian(model: &Model, data: &Data, frame: FrameId, mut out: MatMut<'_, f64>) {
    assert!(out.nrows() == 6 && out.ncols() == model.nv(), "the frame Jacobian is 6 x {}", model.nv());
    data.require_passes(Passes::POSES, "frame_jacobian");
    out.fill(0.0);
    let p = frame_pose(model, data, frame).trans;
    let mut b = model.frames[frame].body;
    while b != 0 {
        let col = model.v_index(model.q_index[b]);
        let pose = &data.o_m_i[b];
        let w = pose.rot * model.joint[b].axis;
        let (ang, lin) = match model.joint[b].kind {
            JointKind::Revolute => (w, w.cross(p - pose.trans)),
            JointKind::Prismatic => (Vec3::ZERO, w),
        };
        for r in 0..3 {
            out[(r, col)] = ang[r];
            out[(r + 3, col)] = lin[r];
        }
        b = model.parent[b];
    }
    if matches!(model.root, RootJoint::FreeFlyer) {
        let root = &data.o_m_i[0];
        for k in 0..3 {
            let e = root.rot.column(k);
            let lin = e.cross(p - root.trans);
            for r in 0..3 {
                out[(r, k)] = e[r];
                out[(r + 3, k)] = lin[r];
                out[(r + 3, k + 3)] = e[r];
            }
        }
    }
}
