//! Property 5: Jacobians, velocities, accelerations and drifts agree with central finite
//! differences of forward kinematics, for fixed and free-flyer roots, on ROMEO and on random
//! trees, for a random frame (any URDF link, massless frames included).
//!
//! Trajectories: q(t) = q0 + qd0 t (+ qdd0 t^2 / 2 for the acceleration checks) and, for a
//! free-flyer, the root pose pose0 * exp(xi t (+ a t^2 / 2)) written with an independent
//! SE(3) exponential (tests/common), whose body twist at t = 0 is xi and whose twist
//! derivative is a. Orientation rates come from the rotation log of R(t + h) R(t - h)^T.
//!
//! Tolerances. Central differences with h = 1e-5: truncation h^2 / 6 |x'''|. On these
//! ranges (up to 31 joints at 2 rad/s, so frame angular rates up to ~10-20 rad/s and levers
//! ~1 m) |x'''| <= ~1e4, i.e. <= ~2e-7 absolute; round-off eps |x| / h ~ 1e-16 * 10 / 1e-5
//! = 1e-10. Errors are relative to max(1, |value|) (`rel_err`); we ask 1e-6. Identities
//! without differencing (frame_velocity = J v) are round-off only: 1e-9 (see
//! dynamics_properties.rs).

mod common;

use common::*;
use egait_rbd::{
    Data, Model, Motion, RootState, Vec3, center_of_mass, com_acceleration, com_drift, com_jacobian,
    com_velocity, forward_kinematics, forward_kinematics_acceleration, forward_kinematics_drift,
    forward_kinematics_velocity, frame_acceleration, frame_pose, frame_velocity,
};
use faer::Mat;
use proptest::test_runner::TestCaseError;

const EXACT: f64 = 1e-9;
const FD: f64 = 1e-6;
const H: f64 = 1e-5;

struct Setup {
    case: Case,
    model: Model,
    data: Data,
    fid: usize,
    /// The free-flyer root motion (unused for a fixed root).
    root: RootState,
    free: bool,
}

impl Setup {
    fn new(spec: &CaseSpec, free: bool) -> Result<Setup, TestCaseError> {
        let case = Case::build(spec)?;
        let model = case.model(&case.root, free)?;
        let data = Data::new(&model);
        let fid = model.frame_id(&case.frame).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let root = case.root_state;
        Ok(Setup { case, model, data, fid, root, free })
    }

    /// Sets the state at time t along q(t) = q0 + qd0 t + acc qdd0 t^2 / 2, with the root
    /// twist derivative scaled by `acc` too (0: constant root twist, 1: the case's); returns
    /// (q(t), qd(t)).
    fn at(&mut self, t: f64, acc: f64) -> (Vec<f64>, Vec<f64>) {
        let qdd: Vec<f64> = self.case.qdd.iter().map(|a| a * acc).collect();
        if self.free {
            let state = RootState { acceleration: self.root.acceleration * acc, ..self.root };
            set_root_at(&mut self.data, &state, t);
        }
        let q = along(&self.case.q, &self.case.qd, &qdd, t);
        let qd = along(&self.case.qd, &qdd, &vec![0.0; qdd.len()], t);
        (q, qd)
    }

    fn v(&self, qd: &[f64]) -> Vec<f64> {
        velocity_vector(&self.model, &self.data.root.velocity, qd)
    }
}

fn world_rate(p: &egait_rbd::Se3, m: &egait_rbd::Se3, h: f64) -> [f64; 6] {
    let w = rot_log(&(p.rot * m.rot.transpose())) * (0.5 / h);
    let v = (p.trans - m.trans) * (0.5 / h);
    [w[0], w[1], w[2], v[0], v[1], v[2]]
}

fn jacobians_match_finite_differences(
    spec: CaseSpec,
    worst: &Worst,
    free: bool,
) -> Result<(), TestCaseError> {
    let mut s = Setup::new(&spec, free)?;
    let ctx = format!("{}, frame {}", s.case.label, s.case.frame);
    let (model, fid) = (s.model.clone(), s.fid);

    // Frame Jacobian: J v = frame_velocity (exactly) = d/dt frame pose (FD).
    let (q, qd) = s.at(0.0, 0.0);
    forward_kinematics(&model, &mut s.data, &q);
    let j = jacobian(&model, &s.data, fid);
    let v = s.v(&qd);
    let jv = mat_vec(&j, &v);
    forward_kinematics_velocity(&model, &mut s.data, &q, &qd);
    let vel = m6(&frame_velocity(&model, &s.data, fid));
    worst.check("frame_velocity = J v", rel_err(&vel, &jv), EXACT, &ctx)?;
    let (qp, _) = s.at(H, 0.0);
    let pp = pose_at(&model, &mut s.data, fid, &qp);
    let (qm, _) = s.at(-H, 0.0);
    let pm = pose_at(&model, &mut s.data, fid, &qm);
    worst.check("J v = FD of frame pose", rel_err(&jv, &world_rate(&pp, &pm, H)), FD, &ctx)?;

    // CoM Jacobian: J_com v = com_velocity (exactly) = d/dt CoM (FD).
    s.at(0.0, 0.0);
    let jc = com_jacobian(&model, &mut s.data, &q).clone();
    let jcv = mat_vec(&jc, &v);
    forward_kinematics_velocity(&model, &mut s.data, &q, &qd);
    worst.check("com_velocity = J_com v", rel_err(&v3(com_velocity(&model, &s.data)), &jcv), EXACT, &ctx)?;
    s.at(H, 0.0);
    let cp = center_of_mass(&model, &mut s.data, &qp);
    s.at(-H, 0.0);
    let cm = center_of_mass(&model, &mut s.data, &qm);
    worst.check("J_com v = FD of CoM", rel_err(&jcv, &v3((cp - cm) * (0.5 / H))), FD, &ctx)?;

    // Drifts: frame_acceleration after forward_kinematics_drift, and com_drift, equal
    // d/dt (J(q(t)) v) with v held constant (qd0 and the root twist xi: zero accelerations).
    let jv_at = |s: &mut Setup, t: f64| -> (Vec<f64>, Vec<f64>) {
        let (q, _) = s.at(t, 0.0);
        forward_kinematics(&model, &mut s.data, &q);
        let jf = jacobian(&model, &s.data, fid);
        let jc: Mat<f64> = com_jacobian(&model, &mut s.data, &q).clone();
        (mat_vec(&jf, &v), mat_vec(&jc, &v))
    };
    let (jfp, jcp) = jv_at(&mut s, H);
    let (jfm, jcm) = jv_at(&mut s, -H);
    let fd_frame: Vec<f64> = jfp.iter().zip(&jfm).map(|(a, b)| (a - b) * (0.5 / H)).collect();
    let fd_com: Vec<f64> = jcp.iter().zip(&jcm).map(|(a, b)| (a - b) * (0.5 / H)).collect();
    s.at(0.0, 0.0);
    forward_kinematics_drift(&model, &mut s.data, &q, &qd);
    let drift = m6(&frame_acceleration(&model, &s.data, fid));
    worst.check("frame drift = FD of J(q(t)) v", rel_err(&drift, &fd_frame), FD, &ctx)?;
    let cdrift = com_drift(&model, &mut s.data, &q, &qd);
    worst.check("CoM drift = FD of J_com(q(t)) v", rel_err(&v3(cdrift), &fd_com), FD, &ctx)?;

    // Accelerations: frame_acceleration and com_acceleration after
    // forward_kinematics_acceleration equal d/dt of frame_velocity and com_velocity along
    // q(t) = q0 + qd0 t + qdd0 t^2 / 2 (root twist xi + a t), and J vdot + drift.
    let vel_at = |s: &mut Setup, t: f64| -> (Vec<f64>, Vec<f64>) {
        let (q, qd) = s.at(t, 1.0);
        forward_kinematics_velocity(&model, &mut s.data, &q, &qd);
        (m6(&frame_velocity(&model, &s.data, fid)).to_vec(), v3(com_velocity(&model, &s.data)).to_vec())
    };
    let (vfp, vcp) = vel_at(&mut s, H);
    let (vfm, vcm) = vel_at(&mut s, -H);
    s.at(0.0, 1.0);
    forward_kinematics_acceleration(&model, &mut s.data, &q, &qd, &s.case.qdd.clone());
    let acc = m6(&frame_acceleration(&model, &s.data, fid));
    let cacc = v3(com_acceleration(&model, &s.data));
    let fd: Vec<f64> = vfp.iter().zip(&vfm).map(|(a, b)| (a - b) * (0.5 / H)).collect();
    worst.check("frame acceleration = FD of frame velocity", rel_err(&acc, &fd), FD, &ctx)?;
    let fd: Vec<f64> = vcp.iter().zip(&vcm).map(|(a, b)| (a - b) * (0.5 / H)).collect();
    worst.check("CoM acceleration = FD of CoM velocity", rel_err(&cacc, &fd), FD, &ctx)?;
    let root_acc = if free { s.root.acceleration } else { Motion::ZERO };
    let vdot = velocity_vector(&model, &root_acc, &s.case.qdd);
    let j_vdot_plus_drift: Vec<f64> = mat_vec(&j, &vdot).iter().zip(&drift).map(|(a, b)| a + b).collect();
    worst.check("frame acceleration = J vdot + drift", rel_err(&acc, &j_vdot_plus_drift), EXACT, &ctx)?;
    let jc_vdot_plus_drift: Vec<f64> =
        mat_vec(&jc, &vdot).iter().zip(&v3(cdrift)).map(|(a, b)| a + b).collect();
    worst.check("CoM acceleration = J_com vdot + drift", rel_err(&cacc, &jc_vdot_plus_drift), EXACT, &ctx)?;

    // The root frame sits where the rooting says, moving with the root twist.
    let root_fid = model.root_frame();
    let root_pose = frame_pose(&model, &s.data, root_fid);
    let expected = if free { s.root.pose } else { egait_rbd::Se3::IDENTITY };
    let pose_err = (root_pose.rot - expected.rot).max_abs().max((root_pose.trans - expected.trans).max_abs());
    worst.check("root frame pose = root pose", pose_err, EXACT, &ctx)?;
    let root_vel = frame_velocity(&model, &s.data, root_fid);
    let expected = if free {
        let r = s.root.pose.rot;
        Motion::new(r * s.root.velocity.angular, r * s.root.velocity.linear)
    } else {
        Motion::ZERO
    };
    worst.check(
        "root frame velocity = root twist (world axes)",
        rel_err(&m6(&root_vel), &m6(&expected)),
        EXACT,
        &ctx,
    )
}

#[test]
fn jacobians_and_drifts_match_finite_differences_romeo() {
    run_property("P5 Jacobians/drifts vs FD, ROMEO fixed", 48, romeo_case(), |s, w| {
        jacobians_match_finite_differences(s, w, false)
    });
    run_property("P5 Jacobians/drifts vs FD, ROMEO free-flyer", 48, romeo_case(), |s, w| {
        jacobians_match_finite_differences(s, w, true)
    });
}

#[test]
fn jacobians_and_drifts_match_finite_differences_random_trees() {
    run_property("P5 Jacobians/drifts vs FD, random fixed", 64, random_case(), |s, w| {
        jacobians_match_finite_differences(s, w, false)
    });
    run_property("P5 Jacobians/drifts vs FD, random free-flyer", 64, random_case(), |s, w| {
        jacobians_match_finite_differences(s, w, true)
    });
}

/// The test helpers themselves: the SE(3) exponential's derivative at 0 is the body twist
/// (checked by a central difference of the matrix entries, not through the library), and the
/// rotation log inverts Rodrigues' formula. Without this a wrong helper could hide a wrong
/// library, or fail it for nothing.
#[test]
fn test_helpers_are_right() {
    let xi = Motion::new(Vec3::new(0.3, -0.7, 1.1), Vec3::new(-0.2, 0.5, 0.9));
    let h = 1e-6;
    let (p, m) = (se3_exp(&(xi * h)), se3_exp(&(xi * -h)));
    // d/dt exp(xi t) at 0 = [w]x, v.
    let drot = (p.rot - m.rot).scale(0.5 / h);
    assert!((drot - egait_rbd::Mat3::skew(xi.angular)).max_abs() < 1e-9);
    assert!(((p.trans - m.trans) * (0.5 / h) - xi.linear).max_abs() < 1e-9);
    // exp(xi) exp(xi) = exp(2 xi) for a constant twist (a one-parameter subgroup).
    let (e1, e2) = (se3_exp(&xi), se3_exp(&(xi * 2.0)));
    let e11 = e1 * e1;
    assert!((e11.rot - e2.rot).max_abs() < 1e-14 && (e11.trans - e2.trans).max_abs() < 1e-14);
    let w = Vec3::new(0.4, -1.2, 2.0);
    let r = se3_exp(&Motion::new(w, Vec3::ZERO)).rot;
    assert!((rot_log(&r) - w).max_abs() < 1e-14);
}
