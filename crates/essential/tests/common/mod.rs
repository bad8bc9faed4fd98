//! ROMEO set-ups shared by the essential-model tests: the paper's Case I desired motion
//! (section 6.1) and a Case III-like moving ZMP path (section 6.3.2).
#![allow(dead_code)]

use egait_essential::ode::Options;
use egait_essential::trajectory::{Constant, CycloidAdvance, CycloidLift, Polynomial, Profile};
use egait_essential::{
    Abscissa, ControlledVariable, DesiredMotion, EssentialData, EssentialModel, External, StepEnd, ZmpPath,
    integrate_step,
};
use egait_kinematics::*;

/// The paper's Case I parameters (Table 1).
pub const S: f64 = 0.3;
pub const D: f64 = 0.15;
pub const T: f64 = 0.5;
pub const Z0: f64 = 0.65;
pub const HZ: f64 = 0.05;

/// The paper's Case I periodic state before the exchange (section 6.1.3), right stance,
/// swing (left) foot at +D.
pub const PAPER_CASE1_END: [f64; 4] = [0.147532, 0.075440, 0.663698, 0.189616];

/// The state just after a no-impact exchange of `end` for a straight step (S, D).
pub fn exchange(end: [f64; 4]) -> [f64; 4] {
    [end[0] - S, D - end[1], end[2], -end[3]]
}

/// Case I upper body (Table 2): joint name and constant value.
pub const CASE1_UPPER_BODY: [(&str, f64); 6] = [
    ("RShoulderPitch", 1.7),
    ("RShoulderYaw", 0.2),
    ("RElbowYaw", 0.05),
    ("LShoulderPitch", 1.7),
    ("LShoulderYaw", -0.2),
    ("LElbowYaw", -0.05),
];

/// ROMEO rooted at its right sole, swing left: the paper's stance.
pub fn romeo_right_stance() -> TaskModel {
    egait_test_support::romeo_task("r_sole", "l_sole")
}

/// A bent-knee warm start near the walking posture.
pub fn romeo_walking_guess(task: &TaskModel) -> Vec<f64> {
    let model = task.model();
    let mut q = vec![0.0; model.nq()];
    for (name, value) in [
        ("LHipPitch", -0.4),
        ("LKneePitch", 0.8),
        ("LAnklePitch", -0.4),
        ("RHipPitch", -0.4),
        ("RKneePitch", 0.8),
        ("RAnklePitch", -0.4),
    ]
    .into_iter()
    .chain(CASE1_UPPER_BODY)
    {
        q[model.joint_index(name).unwrap()] = value;
    }
    q
}

fn constant(v: f64) -> ControlledVariable {
    ControlledVariable { profile: Profile::Constant(Constant(v)), abscissa: Abscissa::External(0) }
}

fn of_time(profile: Profile) -> ControlledVariable {
    ControlledVariable { profile, abscissa: Abscissa::External(0) }
}

/// Case I (section 6.1.1-6.1.2): theta = (x, y, t); constant CoM height, cycloidal swing
/// foot from (-S, D) to (S, D), swing sole and pelvis level, upper body of Table 2.
pub fn case1_desired(task: &TaskModel) -> DesiredMotion {
    let model = task.model();
    let mut variables = Vec::with_capacity(task.n() - 2);
    for i in 2..task.n() {
        let var = match i {
            COM_Z => constant(Z0),
            SWING_X => of_time(Profile::CycloidAdvance(CycloidAdvance::swing_foot(S, T).unwrap())),
            SWING_Y => constant(D),
            SWING_Z => of_time(Profile::CycloidLift(CycloidLift::new(HZ, T).unwrap())),
            SWING_ROLL..=PELVIS_YAW => constant(0.0),
            _ => {
                let name = &task.coordinate_name(i)[2..];
                let value = CASE1_UPPER_BODY.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, v)| *v);
                assert!(model.joint_index(name).is_ok(), "{name} is a joint");
                constant(value)
            }
        };
        variables.push(var);
    }
    DesiredMotion { variables, n_external: 1 }
}

/// The Case III ZMP path of section 6.3.2: p_x a cubic from -0.02 to -0.10, p_y a quartic
/// 0.01 -> 0 (at T/2) -> 0.01, zero slopes at both ends, functions of time.
pub fn case3_zmp_path() -> ZmpPath {
    let px = Polynomial::cubic_hermite(0.0, -0.02, 0.0, T, -0.10, 0.0).unwrap();
    let py = Polynomial::quartic_through_midpoint(0.0, 0.01, 0.0, T / 2.0, 0.0, T, 0.01, 0.0).unwrap();
    ZmpPath { x: of_time(Profile::Polynomial(px)), y: of_time(Profile::Polynomial(py)) }
}

/// The Case I essential model on ROMEO with the given ZMP path.
pub fn case1_model(zmp: ZmpPath) -> EssentialModel {
    let task = romeo_right_stance();
    let desired = case1_desired(&task);
    EssentialModel::new(task, desired, zmp).expect("consistent set-up")
}

/// Buffers for `model` whose IK warm start has been carried, by continuation, from the start
/// of the Case I step (where the walking guess converges) to `theta`: Newton's method needs a
/// start within its convergence radius, as it has along a real trajectory.
pub fn data_near(model: &EssentialModel, theta: &[f64]) -> egait_essential::EssentialData {
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let from = [-0.15, 0.075, 0.0];
    let n_theta = model.n_theta();
    let steps = 10;
    for k in 0..=steps {
        let a = k as f64 / steps as f64;
        let mut th = vec![0.0; n_theta];
        for (i, t) in th.iter_mut().enumerate() {
            let f = from.get(i).copied().unwrap_or(0.0);
            *t = f + a * (theta[i] - f);
        }
        let mut theta_dot = vec![0.0; n_theta];
        theta_dot[2..].fill(1.0);
        model
            .accelerations(&mut data, &th, &theta_dot, &vec![0.0; n_theta - 2])
            .expect("reachable along the way");
    }
    data
}

/// The integrator tolerances of the step the right-hand-side checks and benchmarks sample.
pub fn step_options() -> Options {
    Options::with_tolerances(1e-10, 1e-11)
}

/// `count + 1` states (with their times) evenly spaced over Case I's step on `model`,
/// integrated with [`step_options`] from the paper's periodic state and the time phase; the
/// integration leaves `data` (its IK warm start) at the step's end.
pub fn case1_step_states(
    model: &EssentialModel,
    data: &mut EssentialData,
    count: usize,
) -> Vec<(f64, [f64; 4])> {
    let step = integrate_step(
        model,
        data,
        &External::time(),
        0.0,
        exchange(PAPER_CASE1_END),
        StepEnd::Time(T),
        &step_options(),
    )
    .expect("the Case I step integrates");
    (0..=count)
        .map(|k| k as f64 * T / count as f64)
        .map(|t| (t, step.solution.state_at(t).expect("within the step")))
        .collect()
}
