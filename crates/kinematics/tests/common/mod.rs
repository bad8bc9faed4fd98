//! Shared test fixtures: ROMEO rooted at either sole and random walking postures.
#![allow(dead_code)]

use egait_rbd::Model;

/// ROMEO rooted at `stance`, with the task swinging `swing` (the workspace's fixture).
#[allow(unused_imports)]
pub use egait_test_support::romeo_task as romeo;

/// A walking posture of ROMEO from `knees` in [0.3, 0.8] (left, right) and `u`, one number
/// in [-1, 1] per joint: knees bent, hips and ankles pitched to keep the trunk near upright,
/// small hip and ankle rolls and yaws, and the upper body anywhere in the middle half of its
/// joint ranges.
pub fn walking_posture(model: &Model, knees: [f64; 2], u: &[f64]) -> Vec<f64> {
    assert_eq!(u.len(), model.nq());
    let mut q = vec![0.0; model.nq()];
    for (j, joint) in model.joints().iter().enumerate() {
        let name = joint.name.as_str();
        let side = if name.starts_with('L') { 0 } else { 1 };
        let knee = knees[side];
        q[j] = match &name[1..] {
            "KneePitch" => knee,
            "HipPitch" => -0.5 * knee + 0.25 * u[j],
            "AnklePitch" => -0.5 * knee + 0.15 * u[j],
            "HipRoll" | "AnkleRoll" | "HipYaw" => 0.1 * u[j],
            _ => {
                let l = joint.limits.expect("ROMEO's joints have limits");
                let (mid, half) = (0.5 * (l.lower + l.upper), 0.5 * (l.upper - l.lower));
                mid + 0.5 * half * u[j]
            }
        };
    }
    q
}

/// A deterministic pseudo-random number in [-1, 1] (for benches and allocation tests).
pub fn lcg(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// One step of a walking motion on the task `task` (ROMEO swinging its other foot),
/// sampled every 1 ms, with the sequential warm-started IK solutions.
pub struct WalkingStep {
    /// The desired task coordinates at each sample.
    pub xi_d: Vec<Vec<f64>>,
    /// The IK solution at each sample.
    pub q: Vec<Vec<f64>>,
    /// Newton iterations each sample took (warm-started from the previous one).
    pub iterations: Vec<usize>,
}

/// Step duration [s] and sampling period [s] of [`walking_step`].
pub const STEP_TIME: f64 = 0.6;
/// Sampling period [s].
pub const DT: f64 = 1e-3;

/// A walking step: from a bent-knee posture, the CoM moves forward 0.18 m at 0.3 m/s and
/// sways 2 cm sideways, the swing sole travels 0.3 m forward on a cycloid (peak 1 m/s)
/// lifted 4 cm, turning 0.1 rad, the pelvis and upper body hold still. Sampled every
/// [`DT`], each sample solved by IK warm-started from the previous one.
pub fn walking_step(task: &egait_kinematics::TaskModel) -> WalkingStep {
    use egait_kinematics::*;
    use std::f64::consts::PI;
    let mut data = TaskData::new(task);
    let q0 = walking_posture(task.model(), [0.7, 0.7], &vec![0.0; task.n()]);
    let xi0 = task_coordinates(task, &mut data, &q0).to_vec();
    let samples = (STEP_TIME / DT).round() as usize + 1;
    let xi_at = |t: f64| {
        let s = t / STEP_TIME;
        let cycloid = s - (2.0 * PI * s).sin() / (2.0 * PI);
        let mut xi = xi0.clone();
        xi[COM_X] = xi0[COM_X] - 0.09 + 0.18 * s;
        xi[COM_Y] = xi0[COM_Y] + 0.01 * (PI * s).sin();
        xi[SWING_X] = xi0[SWING_X] - 0.15 + 0.3 * cycloid;
        xi[SWING_Z] = xi0[SWING_Z] + 0.02 * (1.0 - (2.0 * PI * s).cos());
        xi[SWING_YAW] = xi0[SWING_YAW] - 0.05 + 0.1 * cycloid;
        xi
    };
    let mut q = q0;
    let (mut xi_d, mut qs, mut iterations) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..samples {
        let target = xi_at(k as f64 * DT);
        let report = inverse_kinematics(task, &mut data, &target, &mut q, &IkOptions::default())
            .unwrap_or_else(|e| panic!("sample {k} of the walking step: {e}"));
        xi_d.push(target);
        qs.push(q.clone());
        iterations.push(report.iterations);
    }
    WalkingStep { xi_d, q: qs, iterations }
}

/// A harder motion for the warm IK: every joint of ROMEO oscillating about a walking
/// posture by up to 0.3 rad with period 1 s (peak rates ~1.9 rad/s on all 31 joints at
/// once), sampled every [`DT`]; `q` holds the exact joint values, `xi_d = xi(q)`.
pub fn joint_oscillation(task: &egait_kinematics::TaskModel) -> WalkingStep {
    use egait_kinematics::*;
    let mut data = TaskData::new(task);
    let mut state = 17u64;
    let u: Vec<f64> = (0..task.n()).map(|_| 0.5 * lcg(&mut state)).collect();
    let q0 = walking_posture(task.model(), [0.6, 0.6], &u);
    let amplitude: Vec<f64> = (0..task.n()).map(|_| 0.3 * lcg(&mut state)).collect();
    let phase: Vec<f64> = (0..task.n()).map(|_| std::f64::consts::PI * lcg(&mut state)).collect();
    let (mut xi_d, mut q) = (Vec::new(), Vec::new());
    for k in 0..1000 {
        let t = k as f64 * DT;
        let qk: Vec<f64> = (0..task.n())
            .map(|j| q0[j] + amplitude[j] * (2.0 * std::f64::consts::PI * t + phase[j]).sin())
            .collect();
        xi_d.push(task_coordinates(task, &mut data, &qk).to_vec());
        q.push(qk);
    }
    WalkingStep { xi_d, q, iterations: Vec::new() }
}

/// A small biped URDF: a pelvis and two legs whose joints have the given axes (hip first),
/// each leg ending in an ankle link with a `<side>_sole` frame 5 cm below it.
pub fn biped_urdf(left_axes: &[&str], right_axes: &[&str]) -> String {
    let inertial = r#"<inertial><mass value="1.0"/><origin xyz="0 0 -0.05"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    let mut s = format!(r#"<?xml version="1.0"?><robot name="biped"><link name="pelvis">{inertial}</link>"#);
    for (side, y, axes) in [("l", 0.1, left_axes), ("r", -0.1, right_axes)] {
        let mut parent = "pelvis".to_owned();
        for (k, axis) in axes.iter().enumerate() {
            let child = format!("{side}_link{k}");
            let origin = if k == 0 { format!("0 {y} -0.1") } else { "0 0 -0.1".to_owned() };
            s += &format!(
                r#"<link name="{child}">{inertial}</link><joint name="{side}_joint{k}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="{origin}" rpy="0 0 0"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>"#
            );
            parent = child;
        }
        s += &format!(
            r#"<link name="{side}_sole"/><joint name="{side}_sole_joint" type="fixed"><parent link="{parent}"/><child link="{side}_sole"/><origin xyz="0 0 -0.05" rpy="0 0 0"/></joint>"#
        );
    }
    s + "</robot>"
}
