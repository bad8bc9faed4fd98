//! Debug builds check that an algorithm reading a pass's results in `Data` runs after that
//! pass, for the same joint state; calling it out of order panics naming the pass to run.
//! (Release builds check nothing: these tests only exist in debug builds, except the one
//! that runs in the right order, which must pass in both. The results are dropped: the
//! order, not the numbers, is under test.)

use egait_rbd::{
    Data, Model, Rooting, body_drift, body_twists, center_of_mass, com_acceleration, com_velocity, crba,
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_drift,
    forward_kinematics_velocity, frame_acceleration, frame_pose, frame_velocity, kinetic_energy,
    momentum_rate, potential_energy, rnea, robots::ROMEO_URDF, spatial_momentum, subtree_moments,
};

fn romeo() -> (Model, Data, usize) {
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let data = Data::new(&model);
    let sole = model.frame_id("r_sole").unwrap();
    (model, data, sole)
}

fn state(n: usize, phase: f64) -> Vec<f64> {
    (0..n).map(|i| 0.2 * (i as f64 + phase).sin()).collect()
}

#[test]
fn passes_in_order_are_accepted() {
    let (model, mut data, sole) = romeo();
    let n = model.nq();
    let (q, qd, qdd) = (state(n, 0.0), state(n, 1.0), state(n, 2.0));
    forward_kinematics(&model, &mut data, &q);
    let _ = frame_pose(&model, &data, sole);
    let _ = potential_energy(&model, &data);
    subtree_moments(&model, &mut data);
    forward_kinematics_velocity(&model, &mut data, &q, &qd);
    let _ = frame_velocity(&model, &data, sole);
    let _ = com_velocity(&model, &data);
    let _ = spatial_momentum(&model, &data);
    forward_kinematics_acceleration(&model, &mut data, &q, &qd, &qdd);
    let _ = frame_acceleration(&model, &data, sole);
    let _ = com_acceleration(&model, &data);
    let _ = momentum_rate(&model, &data);
    // RNEA at the same q and qd recomputes the same twists: every result above still holds.
    rnea(&model, &mut data, &q, &qd, &qdd);
    let _ = frame_acceleration(&model, &data, sole);
    // So does the mass matrix at the same q.
    crba(&model, &mut data, &q);
    let _ = frame_pose(&model, &data, sole);
    // RNEA at a new q leaves twists for it (not poses).
    rnea(&model, &mut data, &qd, &qdd, &q);
    let _ = kinetic_energy(&model, &data);
    // Drift terms are accelerations (for zero joint accelerations).
    forward_kinematics_drift(&model, &mut data, &q, &qd);
    let _ = frame_acceleration(&model, &data, sole);
    center_of_mass(&model, &mut data, &qdd);
    let _ = frame_pose(&model, &data, sole);
    // Twists and drifts at the poses already there, for other rates.
    body_twists(&model, &mut data, &q);
    let _ = spatial_momentum(&model, &data);
    body_drift(&model, &mut data, &qd);
    let _ = momentum_rate(&model, &data);
}

#[cfg(debug_assertions)]
mod out_of_order {
    use super::*;

    #[test]
    #[should_panic(expected = "frame_pose needs forward_kinematics first")]
    fn a_pose_before_forward_kinematics() {
        let (model, data, sole) = romeo();
        let _ = frame_pose(&model, &data, sole);
    }

    #[test]
    #[should_panic(expected = "frame_pose needs forward_kinematics first")]
    fn a_pose_after_a_pass_at_another_q() {
        let (model, mut data, sole) = romeo();
        let n = model.nq();
        forward_kinematics(&model, &mut data, &state(n, 0.0));
        // The mass matrix at another q: the poses in data are not for it.
        crba(&model, &mut data, &state(n, 1.0));
        let _ = frame_pose(&model, &data, sole);
    }

    #[test]
    #[should_panic(expected = "frame_velocity needs forward_kinematics_velocity first")]
    fn a_velocity_after_positions_only() {
        let (model, mut data, sole) = romeo();
        forward_kinematics(&model, &mut data, &state(model.nq(), 0.0));
        let _ = frame_velocity(&model, &data, sole);
    }

    #[test]
    #[should_panic(expected = "com_velocity needs forward_kinematics first")]
    fn a_com_velocity_after_rnea_at_a_new_q() {
        let (model, mut data, _) = romeo();
        let n = model.nq();
        forward_kinematics_velocity(&model, &mut data, &state(n, 0.0), &state(n, 1.0));
        // RNEA computes twists but not world poses.
        rnea(&model, &mut data, &state(n, 3.0), &state(n, 1.0), &state(n, 2.0));
        let _ = com_velocity(&model, &data);
    }

    #[test]
    #[should_panic(
        expected = "momentum_rate needs forward_kinematics_acceleration (or forward_kinematics_drift) first"
    )]
    fn a_momentum_rate_after_velocities_only() {
        let (model, mut data, _) = romeo();
        let n = model.nq();
        forward_kinematics_velocity(&model, &mut data, &state(n, 0.0), &state(n, 1.0));
        let _ = momentum_rate(&model, &data);
    }

    #[test]
    #[should_panic(
        expected = "frame_acceleration needs forward_kinematics_acceleration (or forward_kinematics_drift) first"
    )]
    fn an_acceleration_after_the_rates_changed() {
        let (model, mut data, sole) = romeo();
        let n = model.nq();
        let q = state(n, 0.0);
        forward_kinematics_acceleration(&model, &mut data, &q, &state(n, 1.0), &state(n, 2.0));
        // New rates: the accelerations in data are for the old ones.
        forward_kinematics_velocity(&model, &mut data, &q, &state(n, 4.0));
        let _ = frame_acceleration(&model, &data, sole);
    }

    #[test]
    #[should_panic(expected = "body_twists needs forward_kinematics first")]
    fn twists_before_any_pose() {
        let (model, mut data, _) = romeo();
        body_twists(&model, &mut data, &state(model.nq(), 1.0));
    }

    #[test]
    #[should_panic(
        expected = "momentum_rate needs forward_kinematics_acceleration (or forward_kinematics_drift) first"
    )]
    fn a_momentum_rate_after_twists_for_other_rates() {
        let (model, mut data, _) = romeo();
        let n = model.nq();
        forward_kinematics(&model, &mut data, &state(n, 0.0));
        body_drift(&model, &mut data, &state(n, 1.0));
        // Twists for new rates at the same poses: the drift accelerations are for the old ones.
        body_twists(&model, &mut data, &state(n, 2.0));
        let _ = momentum_rate(&model, &data);
    }

    #[test]
    #[should_panic(expected = "kinetic_energy needs forward_kinematics_velocity first")]
    fn an_energy_before_any_twist() {
        let (model, mut data, _) = romeo();
        forward_kinematics(&model, &mut data, &state(model.nq(), 0.0));
        let _ = kinetic_energy(&model, &data);
    }
}
