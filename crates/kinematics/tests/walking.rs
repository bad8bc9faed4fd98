//! IK along a walking step, as the essential model uses it: every 1 ms sample warm-started
//! from the previous solution.

mod common;

use common::{DT, romeo, walking_step};
use egait_kinematics::{TaskData, joint_velocities, task_jacobian};

#[test]
fn warm_ik_along_a_walking_step_needs_at_most_three_iterations() {
    // 601 samples of a brisk step (CoM 0.3 m/s, swing foot up to 1 m/s): after the cold
    // first sample, each solve converges to 1e-12 in 1 to 3 Newton iterations.
    for (stance, swing) in [("l_sole", "r_sole"), ("r_sole", "l_sole")] {
        let task = romeo(stance, swing);
        let step = walking_step(&task);
        let mut histogram = [0usize; 8];
        for &it in &step.iterations[1..] {
            histogram[it.min(7)] += 1;
        }
        eprintln!("{stance} stance: iterations per warm solve {histogram:?} (index = iterations)");
        let worst = step.iterations[1..].iter().max().unwrap();
        assert!(*worst <= 3 && histogram[0] == 0, "{histogram:?}");
    }
}

#[test]
fn joint_velocities_follow_the_ik_solutions() {
    // Along the step, eq. (48) with xi_dot from central differences of the desired samples
    // equals the central difference of the IK solutions q_k (to O(dt^2), 1e-4 rad/s).
    let task = romeo("l_sole", "r_sole");
    let step = walking_step(&task);
    let mut data = TaskData::new(&task);
    let n = task.n();
    let (mut qd, mut worst) = (vec![0.0; n], 0.0_f64);
    for k in (1..step.q.len() - 1).step_by(20) {
        let xi_dot: Vec<f64> =
            (0..n).map(|i| (step.xi_d[k + 1][i] - step.xi_d[k - 1][i]) / (2.0 * DT)).collect();
        task_jacobian(&task, &mut data, &step.q[k]).unwrap();
        joint_velocities(&task, &mut data, &xi_dot, &mut qd).unwrap();
        for (i, qd) in qd.iter().enumerate() {
            let fd = (step.q[k + 1][i] - step.q[k - 1][i]) / (2.0 * DT);
            worst = worst.max((fd - qd).abs());
        }
    }
    eprintln!("walking step: worst |qd(eq. 48) - dq/dt of the IK solutions| = {worst:e} rad/s");
    assert!(worst < 1e-4, "{worst}");
}
