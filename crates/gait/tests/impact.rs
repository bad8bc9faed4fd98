//! The rigid impact of a flat foot landing (eq. 4) and the support exchange built on it.
//!
//! `impact_map` solves the impact on the robot with a free-flyer root at the LANDING sole.
//! These tests check its answer on a different representation of the same robot, a
//! free-flyer rooted at the OLD stance sole (another tree, mass matrix, Jacobian and
//! forward kinematics), and with independent algorithms (body-by-body momentum and kinetic
//! energy rather than the CRBA it uses):
//! - the impulse applied at the landing sole gives, through M_old dv = J_land^T L, the same
//!   joint velocities and a landing sole at rest;
//! - the momentum jump is the impulse: linear momentum by the linear impulse, the angular
//!   momentum about the landing point by the impulse's moment about that point;
//! - a plastic impact dissipates: the kinetic energy drops by exactly 1/2 dv^T M dv >= 0;
//! - `exchange` reports the same velocities, and its impact checks and CoM state in the new
//!   stance frame agree with the old-rooted robot.
//!
//! Tolerances. The pre-impact states below have landing-sole speeds up to ~2 m/s and joint
//! rates up to 1 rad/s. The mass matrix of ROMEO spans ~40 kg down to wrist inertias of ~1e-5
//! kg m^2 (condition ~1e7), so solved velocities carry ~1e-16 * 1e7 relative round-off in
//! their ill-conditioned (wrist) directions; we ask 1e-9 relative (floor one unit) for
//! velocities and impulses, and 1e-10 relative for energies. The landing sole's twist after
//! impact, measured on the old-rooted free-flyer, is the impulse's round-off (~1e-15 N s)
//! seen through the foot's inverse operational inertia (a ~1 kg foot with ~1e-3 kg m^2
//! inertias): ~1e-12 per m/s of landing speed (measured: 7e-12 at most over 3000 random
//! states); we ask 5e-11 times max(1, landing speed). A wrong frame, sign or block gives
//! O(1) errors.

mod common;

use common::*;
use egait_gait::exchange::{exchange, impact_map};
use egait_rbd::{
    Data, Force, Motion, Se3, Vec3, com_velocity, crba, forward_kinematics, forward_kinematics_velocity,
    frame_jacobian, frame_pose, frame_velocity, kinetic_energy, spatial_momentum,
};
use faer::Mat;
use faer::linalg::solvers::Solve;
use proptest::prelude::*;

/// Velocities and impulses (relative, floor one unit).
const VELOCITY: f64 = 1e-9;
/// Twist of the landing sole after impact [rad/s, m/s], per m/s of landing speed.
const AT_REST: f64 = 5e-11;
/// Energies (relative).
const ENERGY: f64 = 1e-10;

fn v3(v: Vec3) -> [f64; 3] {
    v.0
}

/// A pre-impact state of ROMEO standing on its right sole, the left one about to land: a
/// bent-knee walking posture perturbed by up to 0.3 rad on every joint, and joint rates up
/// to 1 rad/s (the landing sole then moves at up to ~2 m/s, in any direction).
fn pre_impact() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (prop::collection::vec(-0.3..0.3, 31), prop::collection::vec(-1.0..1.0, 31))
}

#[test]
fn impact_map_on_an_independent_rooting() {
    let robot = case1_robot();
    let (old, new) = (&robot.right, &robot.left);
    let fixed = old.task.model(); // fixed at r_sole: the pre-impact dynamics
    let ff_old = &old.landing; // free-flyer rooted at r_sole: the independent representation
    let ff_new = &new.landing; // free-flyer rooted at l_sole: what impact_map uses
    let land_fixed = old.task.swing_sole();
    let land_ff = ff_old.frame_id(&robot.sole_names[0]).unwrap();
    let posture = old.bent_knee_posture(&vec![0.0; 31]);
    let nv = ff_old.nv();
    run_property("impact map", 64, pre_impact(), |(dq, qd), worst| {
        let q: Vec<f64> = posture.iter().zip(&dq).map(|(a, b)| a + b).collect();
        // The landing sole's pose and twist before impact, from the fixed model (as
        // `exchange` computes them): world = old Sigma0.
        let mut d = Data::new(fixed);
        forward_kinematics_velocity(fixed, &mut d, &q, &qd);
        let pose: Se3 = frame_pose(fixed, &d, land_fixed);
        let v_world = frame_velocity(fixed, &d, land_fixed);
        let r = pose.rot;
        let twist = Motion::new(r.transpose_mul(v_world.angular), r.transpose_mul(v_world.linear));
        let imp = impact_map(ff_new, &q, &qd, twist).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let landing_speed = v_world.linear.norm();
        worst.record("landing sole speed before impact [m/s]", landing_speed);

        // --- Momentum and energy on the landing-rooted free-flyer, body by body.
        let mut dn = Data::new(ff_new);
        dn.root.velocity = twist;
        forward_kinematics_velocity(ff_new, &mut dn, &q, &qd);
        let (h_minus, ke_minus_new) = (spatial_momentum(ff_new, &dn), kinetic_energy(ff_new, &dn));
        dn.root.velocity = Motion::ZERO;
        forward_kinematics_velocity(ff_new, &mut dn, &q, &imp.qd_plus);
        let (h_plus, ke_plus_new) = (spatial_momentum(ff_new, &dn), kinetic_energy(ff_new, &dn));
        // World = landing sole frame, moments about its origin: the jump is the impulse.
        let dh = (h_plus - h_minus).to_array();
        worst.check(
            "momentum jump = impulse (landing sole frame)",
            rel_err(&dh, &imp.impulse),
            VELOCITY,
            "",
        )?;

        // --- The same impulse applied to the old-rooted free-flyer.
        let mut dold = Data::new(ff_old);
        let m = crba(ff_old, &mut dold, &q).clone();
        forward_kinematics(ff_old, &mut dold, &q);
        let pose_ff = frame_pose(ff_old, &dold, land_ff);
        worst.check(
            "landing pose: fixed vs free-flyer rooting",
            rel_err(&v3(pose_ff.trans), &v3(pose.trans)),
            VELOCITY,
            "",
        )?;
        let mut jac = Mat::<f64>::zeros(6, nv);
        frame_jacobian(ff_old, &dold, land_ff, jac.as_mut());
        // The impulse in world (old Sigma0) axes, moment about the landing sole origin, as
        // `frame_jacobian` expects.
        let l_ang = r * Vec3::new(imp.impulse[0], imp.impulse[1], imp.impulse[2]);
        let l_lin = r * Vec3::new(imp.impulse[3], imp.impulse[4], imp.impulse[5]);
        let l = [l_ang[0], l_ang[1], l_ang[2], l_lin[0], l_lin[1], l_lin[2]];
        let g = Mat::<f64>::from_fn(nv, 1, |i, _| (0..6).map(|k| jac[(k, i)] * l[k]).sum());
        let llt = m.llt(faer::Side::Lower).map_err(|_| TestCaseError::fail("M not positive definite"))?;
        // One step of iterative refinement, so that this reference is accurate to round-off
        // in every direction, however ill-conditioned M is.
        let mut dv = llt.solve(&g);
        let res = Mat::<f64>::from_fn(nv, 1, |i, _| {
            g[(i, 0)] - (0..nv).map(|j| m[(i, j)] * dv[(j, 0)]).sum::<f64>()
        });
        dv += llt.solve(&res);
        // v- = (old sole at rest, qd); v+ = v- + dv.
        let v_minus: Vec<f64> = [0.0; 6].iter().chain(&qd).copied().collect();
        let v_plus: Vec<f64> = (0..nv).map(|i| v_minus[i] + dv[(i, 0)]).collect();
        worst.check(
            "qd+: old-rooted M dv = J^T L vs impact_map",
            rel_err(&v_plus[6..], &imp.qd_plus),
            VELOCITY,
            "",
        )?;
        // The landing sole is at rest afterwards.
        dold.root.velocity = Motion::new(
            Vec3::new(v_plus[0], v_plus[1], v_plus[2]),
            Vec3::new(v_plus[3], v_plus[4], v_plus[5]),
        );
        forward_kinematics_velocity(ff_old, &mut dold, &q, &v_plus[6..]);
        let after = frame_velocity(ff_old, &dold, land_ff);
        let rest = v3(after.angular).into_iter().chain(v3(after.linear)).fold(0.0_f64, |s, x| s.max(x.abs()));
        worst.check(
            "landing sole twist after impact / max(1, speed before)",
            rest / landing_speed.max(1.0),
            AT_REST,
            "",
        )?;
        let h_plus_old = spatial_momentum(ff_old, &dold);
        let ke_plus = kinetic_energy(ff_old, &dold);
        // Momentum about the landing point, old axes: linear jump = linear impulse, angular
        // momentum about the landing point jumps by the impulse's moment about it.
        dold.root.velocity = Motion::ZERO;
        forward_kinematics_velocity(ff_old, &mut dold, &q, &qd);
        let h_minus_old = spatial_momentum(ff_old, &dold);
        let ke_minus = kinetic_energy(ff_old, &dold);
        let p = pose.trans;
        let jump: Force = h_plus_old.moment_about(p) - h_minus_old.moment_about(p);
        worst.check(
            "linear momentum jump = linear impulse",
            rel_err(&v3(jump.linear), &v3(l_lin)),
            VELOCITY,
            "",
        )?;
        worst.check(
            "angular momentum jump about landing point = impulse moment",
            rel_err(&v3(jump.angular), &v3(l_ang)),
            VELOCITY,
            "",
        )?;
        // Energy: the same in both rootings, and it drops by 1/2 dv^T M dv.
        worst.check(
            "kinetic energy before: both rootings",
            (ke_minus - ke_minus_new).abs() / ke_minus,
            ENERGY,
            "",
        )?;
        worst.check(
            "kinetic energy after: both rootings",
            (ke_plus - ke_plus_new).abs() / ke_minus,
            ENERGY,
            "",
        )?;
        let loss: f64 = 0.5
            * (0..nv).map(|i| dv[(i, 0)] * (0..nv).map(|j| m[(i, j)] * dv[(j, 0)]).sum::<f64>()).sum::<f64>();
        worst.check(
            "energy loss = 1/2 dv^T M dv",
            (ke_minus - ke_plus - loss).abs() / ke_minus,
            ENERGY,
            "",
        )?;
        prop_assert!(ke_plus <= ke_minus, "energy grew: {ke_minus} -> {ke_plus}");
        worst.record("fraction of kinetic energy lost", loss / ke_minus);

        // --- exchange(): the same velocities; its checks and its state in the new frame.
        let ex = exchange(old, new, &q, &qd, true).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&ex.post.qd, &imp.qd_plus);
        prop_assert_eq!(&ex.post.q, &q);
        worst.check(
            "exchange: landing speed",
            (ex.landing_speed - landing_speed).abs(),
            1e-15 * landing_speed.max(1.0),
            "",
        )?;
        let check = ex.impact.as_ref().expect("impact checks");
        worst.check(
            "exchange: normal impulse = L_z (sole frame)",
            (check.normal_impulse - imp.impulse[5]).abs(),
            1e-15,
            "",
        )?;
        if imp.impulse[5] > 0.0 {
            let ratio = imp.impulse[3].hypot(imp.impulse[4]) / imp.impulse[5];
            worst.check(
                "exchange: friction ratio",
                (check.friction_ratio - ratio).abs() / ratio.max(1.0),
                1e-14,
                "",
            )?;
        }
        // Take-off: the old sole's velocity along the new sole's normal, from the old-rooted
        // free-flyer (root linear velocity in old axes).
        let takeoff = r.column(2).dot(Vec3::new(v_plus[3], v_plus[4], v_plus[5]));
        worst.check(
            "exchange: take-off velocity",
            (check.takeoff_velocity - takeoff).abs(),
            VELOCITY * landing_speed.max(1.0),
            "",
        )?;
        // The CoM state in the new Sigma0, from the old-rooted robot's CoM.
        dold.root.velocity = Motion::new(
            Vec3::new(v_plus[0], v_plus[1], v_plus[2]),
            Vec3::new(v_plus[3], v_plus[4], v_plus[5]),
        );
        forward_kinematics_velocity(ff_old, &mut dold, &q, &v_plus[6..]);
        let com = egait_rbd::subtree_moments(ff_old, &mut dold);
        let c_new = r.transpose_mul(com - p);
        let v_new = r.transpose_mul(com_velocity(ff_old, &dold));
        let state = [c_new.x(), c_new.y(), v_new.x(), v_new.y()];
        worst.check(
            "exchange: CoM (x, y, xdot, ydot) in the new frame",
            rel_err(&ex.post.state, &state),
            VELOCITY,
            "",
        )?;
        worst.check(
            "exchange: CoM height in the new frame",
            (ex.post.com_z[0] - c_new.z()).abs(),
            1e-12,
            "",
        )?;
        Ok(())
    });
}

/// Joint rates near `qd` that leave the landing sole (`land`, on the fixed-rooted `model`) at
/// rest at `q`: `qd - J^T (J J^T)^-1 J qd`, with `J` its 6 x n Jacobian (one step of
/// iterative refinement on the 6 x 6 solve).
fn landing_at_rest(model: &egait_rbd::Model, land: egait_rbd::FrameId, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let n = qd.len();
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q);
    let mut j = Mat::<f64>::zeros(6, n);
    frame_jacobian(model, &d, land, j.as_mut());
    let jjt = Mat::<f64>::from_fn(6, 6, |a, b| (0..n).map(|k| j[(a, k)] * j[(b, k)]).sum());
    let lu = jjt.partial_piv_lu();
    let project = |v: &[f64]| -> Vec<f64> {
        let jv = Mat::<f64>::from_fn(6, 1, |a, _| (0..n).map(|k| j[(a, k)] * v[k]).sum());
        let lambda = lu.solve(&jv);
        (0..n).map(|k| v[k] - (0..6).map(|a| j[(a, k)] * lambda[(a, 0)]).sum::<f64>()).collect()
    };
    let once = project(qd);
    project(&once)
}

/// Without impact the exchange keeps the joint velocities (eq. 4 with Delta = E; the joints
/// keep their URDF labels across the two rootings, so E is the identity on `q` and `qd`) and
/// only re-expresses the state in the new stance frame. When the swing sole lands at rest,
/// the impact-free landing of the paper's section 2, that is the same motion of the same
/// robot (section 6.3.1: "without impact, the velocities of the CoM before and after the
/// transition are the same", in the new frame): the old stance sole, now the swing sole, is
/// at rest in the new frame too, and the CoM position and velocity the exchange reports are
/// the old frame's seen from the landing sole, computed on the old rooting.
#[test]
fn exchange_without_impact_is_the_same_motion_seen_from_the_landing_sole() {
    let robot = case1_robot();
    let (old, new) = (&robot.right, &robot.left);
    let fixed = old.task.model();
    let land = old.task.swing_sole();
    let posture = old.bent_knee_posture(&vec![0.0; 31]);
    run_property("exchange without impact", 32, pre_impact(), |(dq, qd), worst| {
        let q: Vec<f64> = posture.iter().zip(&dq).map(|(a, b)| a + b).collect();
        let qd = landing_at_rest(fixed, land, &q, &qd);
        let mut d = Data::new(fixed);
        forward_kinematics_velocity(fixed, &mut d, &q, &qd);
        let landing = frame_velocity(fixed, &d, land);
        worst.check("landing sole twist before the exchange", max_abs(&landing.to_array()), AT_REST, "")?;
        worst.record("joint rates kept, max |qd| [rad/s]", max_abs(&qd));

        let ex = exchange(old, new, &q, &qd, false).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(ex.impact.is_none());
        prop_assert_eq!(&ex.post.q, &q);
        prop_assert_eq!(&ex.post.qd, &qd);

        // The old stance sole is at rest in the new frame: the two soles keep their relative
        // pose whichever one the robot is rooted at.
        let new_model = new.task.model();
        let mut dn = Data::new(new_model);
        forward_kinematics_velocity(new_model, &mut dn, &q, &qd);
        let lifting = frame_velocity(new_model, &dn, new.task.swing_sole());
        worst.check("old stance sole twist after the exchange", max_abs(&lifting.to_array()), AT_REST, "")?;

        // The CoM in the new Sigma0, from the old-rooted robot.
        let pose: Se3 = frame_pose(fixed, &d, land);
        let v_old = com_velocity(fixed, &d);
        let c_old = egait_rbd::subtree_moments(fixed, &mut d);
        let c_new = pose.rot.transpose_mul(c_old - pose.trans);
        let v_new = pose.rot.transpose_mul(v_old);
        let state = [c_new.x(), c_new.y(), v_new.x(), v_new.y()];
        worst.check(
            "CoM (x, y, xdot, ydot): new frame vs old seen from the landing sole",
            rel_err(&ex.post.state, &state),
            VELOCITY,
            "",
        )?;
        worst.check(
            "CoM (z, zdot): new frame vs old seen from the landing sole",
            rel_err(&ex.post.com_z, &[c_new.z(), v_new.z()]),
            VELOCITY,
            "",
        )?;
        Ok(())
    });
}
