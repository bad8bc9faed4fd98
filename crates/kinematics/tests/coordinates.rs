//! xi on ROMEO against values worked out by hand from the URDF, and the layout of xi.

mod common;

use common::romeo;
use egait_kinematics::{
    COM_Y, Coordinate, FIRST_JOINT, IkOptions, N_TASK, PELVIS_PITCH, PELVIS_ROLL, PELVIS_YAW, SWING_PITCH,
    SWING_ROLL, SWING_X, SWING_Y, SWING_YAW, SWING_Z, TaskData, TaskModel, inverse_kinematics,
    task_coordinates, task_drift, task_jacobian, task_jacobian_matrix,
};
use egait_rbd::{Model, Rooting, Se3, Vec3, robots::ROMEO_URDF};

#[test]
fn xi_is_laid_out_as_documented() {
    // 12 leg coordinates then the 19 other joints in URDF order, with the names used in
    // error messages; the legs are exactly the 12 LHip..LAnkle and RHip..RAnkle joints.
    let task = romeo("l_sole", "r_sole");
    let model = task.model();
    assert_eq!(task.n(), 31);
    let names: Vec<&str> = (0..task.n()).map(|i| task.coordinate_name(i)).collect();
    assert_eq!(
        &names[..N_TASK],
        &[
            "com_x",
            "com_y",
            "com_z",
            "swing_x",
            "swing_y",
            "swing_z",
            "swing_roll",
            "swing_pitch",
            "swing_yaw",
            "pelvis_roll",
            "pelvis_pitch",
            "pelvis_yaw"
        ]
    );
    assert!(
        names.contains(&"q_TrunkYaw") && names.contains(&"q_NeckYaw") && names.contains(&"q_RWristPitch")
    );
    let legs: Vec<&str> = task.leg_joints().iter().map(|&j| model.joints()[j].name.as_str()).collect();
    // Stance leg first, from the sole up: ankle roll, ankle pitch, ..., hip yaw.
    assert_eq!(&legs[..6], &["LAnkleRoll", "LAnklePitch", "LKneePitch", "LHipPitch", "LHipRoll", "LHipYaw"]);
    assert_eq!(&legs[6..], &["RHipYaw", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"]);
    let others: Vec<usize> = task.other_joints().to_vec();
    assert_eq!(others.len(), 19);
    assert!(others.windows(2).all(|w| w[0] < w[1]), "remaining joints in URDF order");
    for (k, &j) in others.iter().enumerate() {
        assert_eq!(task.coordinate(FIRST_JOINT + k), Coordinate::Joint(j));
        assert_eq!(task.coordinate_name(FIRST_JOINT + k), format!("q_{}", model.joints()[j].name));
    }
    assert_eq!(task.coordinate(SWING_YAW), Coordinate::SwingYaw);
}

#[test]
fn zero_pose_matches_the_urdf_geometry() {
    // Standing straight: the hips are at y = +-0.096 and the legs hang straight, so the
    // right sole is at (0, -0.192, 0) in the left sole frame, level; the pelvis is level;
    // ROMEO's masses are mirror-symmetric, so the CoM is midway between the feet in y.
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let xi = task_coordinates(&task, &mut data, &vec![0.0; task.n()]).to_vec();
    let expect = [(SWING_X, 0.0), (SWING_Y, -0.192), (SWING_Z, 0.0)];
    for (i, v) in expect {
        assert!((xi[i] - v).abs() < 1e-12, "{} = {}, expected {v}", task.coordinate_name(i), xi[i]);
    }
    for i in [SWING_ROLL, SWING_PITCH, SWING_YAW, PELVIS_ROLL, PELVIS_PITCH, PELVIS_YAW] {
        assert!(xi[i].abs() < 1e-12, "{} = {}", task.coordinate_name(i), xi[i]);
    }
    assert!((xi[COM_Y] + 0.096).abs() < 1e-6, "com_y = {}", xi[COM_Y]);
    assert!(xi[FIRST_JOINT..].iter().all(|&v| v == 0.0));
}

#[test]
fn stance_hip_yaw_turns_the_pelvis_and_swing_foot_the_other_way() {
    // Rooted at the left sole, LHipYaw = 0.3 turns the pelvis by -0.3 about the left hip's
    // vertical axis (x = y = 0 in l_sole): the right sole, 0.192 m to the right of that
    // axis, goes to (-0.192 sin 0.3, -0.192 cos 0.3, 0) with yaw -0.3.
    let task = romeo("l_sole", "r_sole");
    let model = task.model();
    let mut data = TaskData::new(&task);
    let mut q = vec![0.0; task.n()];
    q[model.joint_index("LHipYaw").unwrap()] = 0.3;
    let xi = task_coordinates(&task, &mut data, &q).to_vec();
    let (s, c) = 0.3_f64.sin_cos();
    let expect = [
        (SWING_X, -0.192 * s),
        (SWING_Y, -0.192 * c),
        (SWING_Z, 0.0),
        (SWING_YAW, -0.3),
        (PELVIS_YAW, -0.3),
        (SWING_ROLL, 0.0),
        (PELVIS_PITCH, 0.0),
    ];
    for (i, v) in expect {
        assert!((xi[i] - v).abs() < 1e-12, "{} = {}, expected {v}", task.coordinate_name(i), xi[i]);
    }
}

#[test]
fn swing_ankle_roll_rolls_only_the_swing_sole() {
    // RAnkleRoll = 0.2 (axis x) rolls the right sole by 0.2 about its own ankle, 0.0684 m
    // above the sole: the sole origin swings to y = -0.192 + 0.0684 sin 0.2,
    // z = 0.0684 (1 - cos 0.2); nothing else moves.
    let task = romeo("l_sole", "r_sole");
    let model = task.model();
    let mut data = TaskData::new(&task);
    let mut q = vec![0.0; task.n()];
    q[model.joint_index("RAnkleRoll").unwrap()] = 0.2;
    let xi = task_coordinates(&task, &mut data, &q).to_vec();
    let (s, c) = 0.2_f64.sin_cos();
    let expect = [
        (SWING_X, 0.0),
        (SWING_Y, -0.192 + 0.0684 * s),
        (SWING_Z, 0.0684 * (1.0 - c)),
        (SWING_ROLL, 0.2),
        (SWING_PITCH, 0.0),
        (PELVIS_ROLL, 0.0),
    ];
    for (i, v) in expect {
        assert!((xi[i] - v).abs() < 1e-12, "{} = {}, expected {v}", task.coordinate_name(i), xi[i]);
    }
}

#[test]
fn a_sole_offset_moves_the_swing_coordinates_by_the_offset() {
    // With the swing sole given as r_ankle plus the URDF's own sole offset (0, 0, -0.0684),
    // xi must equal the one built on the r_sole frame, in any posture.
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let on_frame = TaskModel::new(&model, "body", "r_sole").unwrap();
    let offset = Se3::from_translation(Vec3::new(0.0, 0.0, -0.0684));
    let with_offset = TaskModel::with_swing_sole_offset(&model, "body", "r_ankle", offset).unwrap();
    let mut d1 = TaskData::new(&on_frame);
    let mut d2 = TaskData::new(&with_offset);
    let mut state = 1u64;
    let u: Vec<f64> = (0..31).map(|_| common::lcg(&mut state)).collect();
    let q = common::walking_posture(&model, [0.5, 0.7], &u);
    let a = task_coordinates(&on_frame, &mut d1, &q).to_vec();
    let b = task_coordinates(&with_offset, &mut d2, &q).to_vec();
    let e = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(e < 1e-14, "xi differ by {e}");
}

#[test]
fn angle_targets_are_taken_modulo_two_pi() {
    // xi_d with the swing yaw 2 pi higher and the pelvis roll 2 pi lower is the same target:
    // the solve must return q* (a solver comparing raw angles would try to turn the foot
    // a full turn and fail).
    let task = romeo("l_sole", "r_sole");
    let mut data = TaskData::new(&task);
    let mut state = 3u64;
    let u: Vec<f64> = (0..task.n()).map(|_| common::lcg(&mut state)).collect();
    let q_star = common::walking_posture(task.model(), [0.5, 0.6], &u);
    let mut xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
    xi_d[SWING_YAW] += 2.0 * std::f64::consts::PI;
    xi_d[PELVIS_ROLL] -= 2.0 * std::f64::consts::PI;
    let mut q: Vec<f64> = q_star.iter().map(|q| q + 0.05).collect();
    let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default()).unwrap();
    assert!(report.residual <= 1e-12);
    let e = q.iter().zip(&q_star).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(e < 1e-9, "|q - q*| = {e}");
}

/// The 6+6 biped of `common::biped_urdf` with a pelvis frame turned by yaw 0.5 (10 cm in
/// front of the pelvis link) and a swing sole frame rolled by 0.2 and pitched by 0.1 (1 cm
/// below r_sole).
fn turned_biped() -> TaskModel {
    let six = ["0 0 1", "1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"];
    let urdf = common::biped_urdf(&six, &six).replace(
        "</robot>",
        r#"<link name="pelvis_turned"/><joint name="pt" type="fixed"><parent link="pelvis"/><child link="pelvis_turned"/><origin xyz="0.1 0 0" rpy="0 0 0.5"/></joint><link name="r_sole_rolled"/><joint name="sr" type="fixed"><parent link="r_sole"/><child link="r_sole_rolled"/><origin xyz="0 0 -0.01" rpy="0.2 0.1 0"/></joint></robot>"#,
    );
    let model = Model::from_urdf_str(&urdf, &Rooting::fixed("l_sole")).unwrap();
    TaskModel::new(&model, "pelvis_turned", "r_sole_rolled").unwrap()
}

#[test]
fn frame_placements_enter_the_coordinates() {
    // At the zero pose of the turned biped: the swing sole rolled by 0.2 (its frame's own
    // rotation), 1 cm below r_sole, which is 0.2 m to the right; the pelvis orientation is
    // measured from the zero pose (DESIGN.md, Conventions), so its frame's yaw of 0.5 reads
    // 0, and turning the stance hip yaw by 0.3 turns it by 0.3.
    let task = turned_biped();
    let mut data = TaskData::new(&task);
    let mut q = vec![0.0; task.n()];
    let xi = task_coordinates(&task, &mut data, &q).to_vec();
    let expect = [
        (PELVIS_YAW, 0.0),
        (PELVIS_ROLL, 0.0),
        (PELVIS_PITCH, 0.0),
        (SWING_ROLL, 0.2),
        (SWING_Y, -0.2),
        (SWING_Z, -0.01),
    ];
    for (i, v) in expect {
        assert!((xi[i] - v).abs() < 1e-12, "{} = {}, expected {v}", task.coordinate_name(i), xi[i]);
    }
    let hip_yaw = task.model().joint_index("l_joint0").unwrap();
    q[hip_yaw] = 0.3;
    let xi = task_coordinates(&task, &mut data, &q).to_vec();
    // The stance hip yaw turns the pelvis by -0.3 about z (the joint moves the foot relative
    // to the pelvis; rooted at the foot, the pelvis turns the other way).
    assert!((xi[PELVIS_YAW].abs() - 0.3).abs() < 1e-12, "pelvis yaw {}", xi[PELVIS_YAW]);
}

/// ROMEO with its pelvis axes turned by pi (`egait_test_support::romeo_with_backward_pelvis`:
/// like iCub's `root_link`, x points backward), rooted at `stance`, swinging `swing`.
fn romeo_with_backward_pelvis_axes(stance: &str, swing: &str) -> TaskModel {
    let urdf = egait_test_support::romeo_with_backward_pelvis();
    let model = Model::new(&urdf, &Rooting::fixed(stance)).unwrap();
    TaskModel::new(&model, "body", swing).unwrap()
}

#[test]
fn a_pelvis_with_x_backward_is_measured_from_its_zero_pose() {
    // The same configuration gives the same xi on ROMEO and on ROMEO with its pelvis axes
    // turned by pi (pelvis yaw 0, not pi, at the zero pose), for both stances; and J_xi
    // and its drift on the turned model still match central differences.
    for (stance, swing) in [("l_sole", "r_sole"), ("r_sole", "l_sole")] {
        let (plain, turned) = (romeo(stance, swing), romeo_with_backward_pelvis_axes(stance, swing));
        let (mut dp, mut dt) = (TaskData::new(&plain), TaskData::new(&turned));
        let n = plain.n();
        let mut state = 5u64;
        for k in 0..4 {
            let q: Vec<f64> =
                (0..n).map(|_| if k == 0 { 0.0 } else { 0.4 * common::lcg(&mut state) }).collect();
            let a = task_coordinates(&plain, &mut dp, &q).to_vec();
            let b = task_coordinates(&turned, &mut dt, &q).to_vec();
            for i in 0..n {
                assert!((a[i] - b[i]).abs() < 1e-12, "{}: {} vs {}", plain.coordinate_name(i), a[i], b[i]);
            }
            if k == 0 {
                assert!(b[PELVIS_YAW].abs() < 1e-12, "pelvis yaw at the zero pose {}", b[PELVIS_YAW]);
            }
        }
        let h = 1e-6;
        let q: Vec<f64> = (0..n).map(|_| 0.5 * common::lcg(&mut state)).collect();
        let qd: Vec<f64> = (0..n).map(|_| common::lcg(&mut state)).collect();
        task_jacobian(&turned, &mut dt, &q).unwrap();
        let j = task_jacobian_matrix(&turned, &mut dt).unwrap().to_owned();
        for c in 0..n {
            let mut qp = q.clone();
            qp[c] += h;
            let xp = task_coordinates(&turned, &mut dt, &qp).to_vec();
            qp[c] -= 2.0 * h;
            let xm = task_coordinates(&turned, &mut dt, &qp).to_vec();
            for r in PELVIS_ROLL..=PELVIS_YAW {
                let fd = wrap_angle_if(r, xp[r] - xm[r]) / (2.0 * h);
                assert!((fd - j[(r, c)]).abs() < 1e-8, "J[{r}][{c}] = {} vs {fd}", j[(r, c)]);
            }
        }
        let drift = task_drift(&turned, &mut dt, &q, &qd).to_vec();
        let jqd = |data: &mut TaskData, t: f64| -> Vec<f64> {
            let qt: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * v).collect();
            task_jacobian(&turned, data, &qt).unwrap();
            let j = task_jacobian_matrix(&turned, data).unwrap();
            (0..n).map(|r| (0..n).map(|c| j[(r, c)] * qd[c]).sum()).collect()
        };
        let (jp, jm) = (jqd(&mut dt, h), jqd(&mut dt, -h));
        for r in PELVIS_ROLL..=PELVIS_YAW {
            let fd = (jp[r] - jm[r]) / (2.0 * h);
            assert!((fd - drift[r]).abs() < 1e-7, "drift[{r}] = {} vs {fd}", drift[r]);
        }
    }
}

#[test]
fn the_jacobian_of_another_robot_matches_finite_differences() {
    // Nothing ROMEO-specific: on the turned biped (rotated frames, other geometry), J_xi
    // against central differences of xi (step 1e-6, tolerance 1e-8) and the drift against
    // central differences of J_xi qd (tolerance 1e-7), at 10 random configurations.
    let task = turned_biped();
    let n = task.n();
    let mut data = TaskData::new(&task);
    let mut state = 9u64;
    let h = 1e-6;
    for _ in 0..10 {
        let q: Vec<f64> = (0..n).map(|_| 0.6 * common::lcg(&mut state)).collect();
        let qd: Vec<f64> = (0..n).map(|_| common::lcg(&mut state)).collect();
        task_jacobian(&task, &mut data, &q).unwrap();
        let j = task_jacobian_matrix(&task, &mut data).unwrap().to_owned();
        for c in 0..n {
            let mut qp = q.clone();
            qp[c] += h;
            let xp = task_coordinates(&task, &mut data, &qp).to_vec();
            qp[c] -= 2.0 * h;
            let xm = task_coordinates(&task, &mut data, &qp).to_vec();
            for r in 0..n {
                let fd = wrap_angle_if(r, xp[r] - xm[r]) / (2.0 * h);
                assert!((fd - j[(r, c)]).abs() < 1e-8, "J[{r}][{c}] = {} vs {fd}", j[(r, c)]);
            }
        }
        let drift = task_drift(&task, &mut data, &q, &qd).to_vec();
        let jqd = |data: &mut TaskData, t: f64| -> Vec<f64> {
            let qt: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * v).collect();
            task_jacobian(&task, data, &qt).unwrap();
            let j = task_jacobian_matrix(&task, data).unwrap();
            (0..n).map(|r| (0..n).map(|c| j[(r, c)] * qd[c]).sum()).collect()
        };
        let (jp, jm) = (jqd(&mut data, h), jqd(&mut data, -h));
        for r in 0..n {
            let fd = (jp[r] - jm[r]) / (2.0 * h);
            assert!((fd - drift[r]).abs() < 1e-7, "drift[{r}] = {} vs {fd}", drift[r]);
        }
    }
}

fn wrap_angle_if(row: usize, d: f64) -> f64 {
    if (SWING_ROLL..N_TASK).contains(&row) { egait_kinematics::wrap_angle(d) } else { d }
}
