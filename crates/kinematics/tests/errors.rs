//! Every error says what is wrong: bad task set-ups, singular Jacobians, unreachable targets,
//! joint limits, non-finite inputs.

mod common;

use common::{biped_urdf, lcg, romeo, walking_posture};
use egait_kinematics::{
    COM_Z, IkFailure, IkOptions, JointLimitPolicy, KinematicsError, SWING_X, TaskData, TaskModel,
    TaskModelError, inverse_kinematics, joint_velocities, task_coordinates, task_jacobian,
    task_jacobian_matrix,
};
use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};

const SIX: [&str; 6] = ["0 0 1", "1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"];
const FIVE: [&str; 5] = ["1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"];

#[test]
fn five_dof_legs_are_rejected_naming_the_chain() {
    // Two 5-DoF legs: 10 joints on the chain l_sole -> pelvis -> r_sole for 12 coordinates.
    let model = Model::from_urdf_str(&biped_urdf(&FIVE, &FIVE), &Rooting::fixed("l_sole")).unwrap();
    let err = TaskModel::new(&model, "pelvis", "r_sole").unwrap_err();
    match &err {
        TaskModelError::LegsNotSquare { joints, to_pelvis, to_swing, needed, .. } => {
            assert_eq!((joints.len(), *to_pelvis, *to_swing, *needed), (10, 5, 5, 12));
        }
        other => panic!("expected LegsNotSquare, got {other:?}"),
    }
    let msg = err.to_string();
    for part in [
        "`l_sole` -> `pelvis` -> `r_sole`",
        "has 10 joints",
        "5 from the stance sole",
        "exactly 12",
        "l_joint4",
    ] {
        assert!(msg.contains(part), "message lacks {part:?}: {msg}");
    }
    // One 6-DoF and one 5-DoF leg: 11, and the counts say which leg is short.
    let model = Model::from_urdf_str(&biped_urdf(&SIX, &FIVE), &Rooting::fixed("l_sole")).unwrap();
    match TaskModel::new(&model, "pelvis", "r_sole").unwrap_err() {
        TaskModelError::LegsNotSquare { joints, to_pelvis, to_swing, .. } => {
            assert_eq!((joints.len(), to_pelvis, to_swing), (11, 6, 5));
        }
        other => panic!("expected LegsNotSquare, got {other:?}"),
    }
    // Two 6-DoF legs make xi square (the same generator, so the error above is the legs').
    let model = Model::from_urdf_str(&biped_urdf(&SIX, &SIX), &Rooting::fixed("l_sole")).unwrap();
    let task = TaskModel::new(&model, "pelvis", "r_sole").unwrap();
    assert_eq!(task.n(), 12);
}

#[test]
fn unknown_frames_free_flyers_and_off_chain_pelvises_are_rejected() {
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    match TaskModel::new(&model, "pelvis", "r_sole").unwrap_err() {
        TaskModelError::UnknownFrame { role, name, available } => {
            assert_eq!((role, name.as_str()), ("pelvis", "pelvis"));
            assert!(available.iter().any(|f| f == "body"));
        }
        other => panic!("expected UnknownFrame, got {other:?}"),
    }
    let err = TaskModel::new(&model, "body", "r_foot").unwrap_err();
    assert!(err.to_string().contains("`r_foot` for the swing sole"), "{err}");
    // The torso hangs off the pelvis above TrunkYaw: not between the soles.
    let err = TaskModel::new(&model, "torso", "r_sole").unwrap_err();
    assert!(matches!(err, TaskModelError::PelvisOffChain { .. }), "{err:?}");
    // The swing sole on the stance foot.
    let err = TaskModel::new(&model, "body", "LFsrFL_frame").unwrap_err();
    assert!(matches!(err, TaskModelError::PelvisOffChain { .. }), "{err:?}");
    let free = Model::from_urdf_str(ROMEO_URDF, &Rooting::free_flyer("l_sole")).unwrap();
    let err = TaskModel::new(&free, "body", "r_sole").unwrap_err();
    assert!(matches!(err, TaskModelError::FreeFlyerRoot { .. }), "{err:?}");
    assert!(err.to_string().contains("Rooting::fixed"), "{err}");
}

#[test]
fn straight_knees_make_the_jacobian_singular() {
    // At the zero pose both knees are at full stretch: J_xi is rank-deficient, the maps
    // refuse, and the near-null motion names the knees.
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let err = task_jacobian(&task, &mut data, &vec![0.0; task.n()]).unwrap_err();
    match &err {
        KinematicsError::SingularJacobian { relative_pivot, near_null } => {
            assert!(*relative_pivot < 1e-13);
            assert!(near_null.joints().iter().any(|j| j.name.contains("KneePitch")), "{near_null}");
            for j in near_null.joints() {
                assert_eq!(task.joint_name(j.joint), j.name);
                assert!(j.weight.abs() >= 0.1 && j.weight.abs() <= 1.0, "{near_null}");
            }
            assert!(err.to_string().contains("KneePitch"), "the message names the knee: {err}");
        }
        other => panic!("expected SingularJacobian, got {other:?}"),
    }
    let mut qd = vec![0.0; task.n()];
    let err = joint_velocities(&task, &mut data, &vec![0.0; task.n()], &mut qd).unwrap_err();
    assert!(matches!(err, KinematicsError::SingularJacobian { .. }), "{err:?}");
    // The matrix itself is still available for inspection.
    assert!(task_jacobian_matrix(&task, &mut data).is_ok());
    // Nothing evaluated yet: the maps say so.
    let mut fresh = TaskData::new(&task);
    let err = joint_velocities(&task, &mut fresh, &vec![0.0; task.n()], &mut qd).unwrap_err();
    assert_eq!(err, KinematicsError::NotFactored);
}

#[test]
fn a_target_in_the_left_null_space_of_a_singular_start_fails_as_singular() {
    // Start at the straight-knee pose and ask for xi(0) + 1e-3 w with w a left null vector
    // of J_xi there: neither the Newton step (singular) nor the damped step (A^T w = 0)
    // can move, so the solve fails and says J_xi is singular at a knee.
    let task = romeo("l_sole", "r_sole");
    let n = task.n();
    let mut data = TaskData::new(&task);
    let zero = vec![0.0; n];
    let _ = task_jacobian(&task, &mut data, &zero);
    let j = task_jacobian_matrix(&task, &mut data).unwrap().to_owned();
    let svd = j.svd().unwrap();
    let w = svd.U().col(n - 1).to_owned();
    assert!(svd.S()[n - 1] < 1e-12, "J_xi at the zero pose is singular");
    let mut xi_d = task_coordinates(&task, &mut data, &zero).to_vec();
    for i in 0..n {
        xi_d[i] += 1e-3 * w[i];
    }
    let mut q = zero.clone();
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap_err();
    match &err.reason {
        IkFailure::SingularJacobian { near_null, .. } => {
            assert!(near_null.joints().iter().any(|j| j.name.contains("KneePitch")), "{near_null}")
        }
        other => panic!("expected a singular-Jacobian failure, got {other:?}"),
    }
    assert_eq!(err.iterations, 0);
    assert!(err.residual.abs() > 1e-4 && err.coordinate_name == task.coordinate_name(err.coordinate));
    assert!(err.to_string().contains("singular") && err.to_string().contains("knee"), "{err}");
}

#[test]
fn an_unreachable_com_height_fails_naming_com_z_and_the_knee() {
    // The CoM 10 cm above a bent-knee posture is out of reach: the stance knee straightens
    // and the solve stops there, naming com_z with its residual and the knee.
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let mut state = 5u64;
    let u: Vec<f64> = (0..task.n()).map(|_| lcg(&mut state)).collect();
    let q_star = walking_posture(task.model(), [0.6, 0.5], &u);
    let mut xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
    xi_d[COM_Z] += 0.1;
    let mut q = q_star.clone();
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap_err();
    assert_eq!(err.coordinate, COM_Z, "{err}");
    assert!(err.residual > 0.05 && err.residual < 0.1, "{err}");
    assert!(err.iterations > 0);
    match &err.reason {
        IkFailure::Unreachable { condition, near_null } => {
            assert!(*condition > 1e4, "{err}");
            assert!(near_null.joints().first().is_some_and(|j| j.name == "LKneePitch"), "{err}");
            assert!(near_null.joints()[0].weight > 0.0, "the largest is positive: {err}");
        }
        IkFailure::MaxIterations { .. } | IkFailure::SingularJacobian { .. } => {}
        other => panic!("unexpected failure {other:?}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("com_z") && msg.contains("iteration"), "{msg}");
    // q holds the last iterate: the stance knee is (nearly) straight.
    let knee = q[task.model().joint_index("LKneePitch").unwrap()];
    assert!(knee.abs() < 0.05, "knee {knee}");
    // The maps refuse after a failure.
    let mut qd = vec![0.0; task.n()];
    assert!(joint_velocities(&task, &mut data, &vec![0.0; task.n()], &mut qd).is_err());
}

#[test]
fn too_few_iterations_is_reported_as_such() {
    // A swing foot 1 m ahead cannot be reached; with 5 iterations the solve says so.
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let u = vec![0.0; task.n()];
    let q_star = walking_posture(task.model(), [0.6, 0.6], &u);
    let mut xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
    xi_d[SWING_X] += 1.0;
    let mut q = q_star.clone();
    let options = IkOptions { max_iterations: 5, ..IkOptions::default() };
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &options).unwrap_err();
    assert!(matches!(err.reason, IkFailure::MaxIterations { max_iterations: 5, .. }), "{err}");
    assert_eq!((err.iterations, err.coordinate), (5, SWING_X), "{err}");
}

#[test]
fn joint_limit_excursions_are_reported_or_refused() {
    // A posture with the stance ankle pitched to -0.7 rad (URDF limit -0.523599): by default
    // the solution is returned with the excursion listed; with JointLimitPolicy::Error the
    // solve fails naming LAnklePitch and the excess.
    let task = romeo("l_sole", "r_sole");
    let model = task.model();
    let ankle = model.joint_index("LAnklePitch").unwrap();
    let mut data = TaskData::new(&task);
    let mut q_star = walking_posture(model, [0.8, 0.5], &vec![0.0; task.n()]);
    q_star[ankle] = -0.7;
    let xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
    let start: Vec<f64> = q_star.iter().map(|q| q + 0.01).collect();
    let mut q = start.clone();
    let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap();
    assert_eq!(report.limit_violations, 1);
    let v = report.worst_limit_violation.unwrap();
    assert_eq!(v.joint, ankle);
    let lower = model.joints()[ankle].limits.unwrap().lower;
    assert!((v.excess - (-0.7 - lower)).abs() < 1e-9, "{v:?}");
    assert_eq!(data.limit_violations(), &[v]);
    let strict = IkOptions { joint_limits: JointLimitPolicy::Error, ..IkOptions::default() };
    let mut q = start;
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &strict).unwrap_err();
    match &err.reason {
        IkFailure::JointLimit { joint, excess, .. } => {
            assert_eq!(joint, "LAnklePitch");
            assert!((excess + 0.176401).abs() < 1e-6);
        }
        other => panic!("expected JointLimit, got {other:?}"),
    }
    assert!(err.to_string().contains("LAnklePitch"), "{err}");
}

#[test]
fn non_finite_inputs_are_errors() {
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let q0 = walking_posture(task.model(), [0.5, 0.5], &vec![0.0; task.n()]);
    let mut xi_d = task_coordinates(&task, &mut data, &q0).to_vec();
    xi_d[7] = f64::NAN;
    let mut q = q0.clone();
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap_err();
    assert_eq!(err.reason, IkFailure::NonFinite { what: "xi_d" });
    assert_eq!(err.coordinate_name, "swing_pitch");
    xi_d[7] = 0.0;
    q[3] = f64::INFINITY;
    let err = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap_err();
    assert!(matches!(err.reason, IkFailure::NonFinite { .. }));
}
