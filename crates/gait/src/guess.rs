//! Getting the inverse kinematics started: a bent-knee posture, and continuation in xi from
//! wherever a guess is to a target that Newton's method cannot reach in one go.

use egait_kinematics::{
    IkError, IkOptions, TaskData, TaskModel, inverse_kinematics, task_coordinates, wrap_angle,
};
use egait_rbd::{Data, forward_kinematics};

/// A generic bent-knee posture: on each leg, the joints whose axis is the pitch axis at the
/// zero pose are bent in a zig-zag (hip back, knee forward, ankle back) so the sole stays
/// level and no leg is at full stretch (where J_xi is singular). The middle pitch joint bends
/// the way its limits allow; every other joint starts at `others`.
pub fn bent_knee_guess(task: &TaskModel, others: &[f64]) -> Vec<f64> {
    let model = task.model();
    let mut q = others.to_vec();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nq()]);
    let pelvis_body = model.frames()[task.pelvis()].body;
    let (stance_leg, swing_leg): (Vec<usize>, Vec<usize>) =
        task.leg_joints().iter().partition(|&&j| model.in_subtree(model.joints()[j].body, pelvis_body));
    for leg in [stance_leg, swing_leg] {
        let pitch: Vec<(usize, f64)> = leg
            .iter()
            .filter_map(|&j| {
                let b = model.joints()[j].body;
                let axis_y = (data.o_m_i[b].rot * model.joint_models()[b].axis).y();
                (axis_y.abs() > 0.9).then_some((j, axis_y.signum()))
            })
            .collect();
        if pitch.len() < 2 {
            continue;
        }
        let (knee, knee_sign) = pitch[pitch.len() / 2];
        let bend = match model.joints()[knee].limits {
            Some(l) if l.upper < 0.5 => -0.6,
            _ => 0.6,
        };
        // Angles about a common world axis: hip + knee + ankle = 0 keeps the sole level.
        let world_bend = bend * knee_sign;
        for &(j, s) in &pitch {
            let share = if j == knee { world_bend } else { -world_bend / (pitch.len() - 1) as f64 };
            q[j] = share * s;
        }
    }
    q
}

/// Solves `xi(q) = xi_d` starting from `q`; when Newton's method fails from there, walks the
/// target from `xi(q)` to `xi_d` in sub-steps (10, then 40), each solved from the last.
pub fn solve_with_continuation(
    task: &TaskModel,
    data: &mut TaskData,
    xi_d: &[f64],
    q: &mut [f64],
    options: &IkOptions,
) -> Result<(), IkError> {
    let start = q.to_vec();
    let first = match inverse_kinematics(task, data, xi_d, q, options) {
        Ok(_) => return Ok(()),
        Err(e) => e,
    };
    for substeps in [10, 40] {
        q.copy_from_slice(&start);
        let xi0 = task_coordinates(task, data, q).to_vec();
        let mut ok = true;
        for k in 1..=substeps {
            let a = k as f64 / substeps as f64;
            // Angles move to the nearest equivalent of their target, never the long way round.
            let target: Vec<f64> = (xi0.iter().zip(xi_d).enumerate())
                .map(|(i, (s, e))| {
                    let delta = if task.coordinate(i).is_angle() { wrap_angle(e - s) } else { e - s };
                    s + a * delta
                })
                .collect();
            if inverse_kinematics(task, data, &target, q, options).is_err() {
                ok = false;
                break;
            }
        }
        if ok {
            return Ok(());
        }
    }
    q.copy_from_slice(&start);
    Err(first)
}
