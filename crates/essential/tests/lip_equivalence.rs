//! The essential model reduces to the 3D LIP exactly when the LIP's assumptions hold, and
//! differs from it on ROMEO (the paper's Fig. 8).

mod common;

use common::*;
use egait_essential::lip::{LipParameters, lip_closed_form, lip_periodic_step, lip_rhs};
use egait_essential::trajectory::{Constant, CycloidAdvance, CycloidLift, Profile};
use egait_essential::{Abscissa, ControlledVariable, DesiredMotion, EssentialModel, ZmpPath};
use egait_kinematics::TaskModel;
use egait_rbd::{Data, Model, Rooting, rnea, zmp};
use egait_test_support::massless_legs_urdf;
use proptest::prelude::*;

fn of_time(profile: Profile) -> ControlledVariable {
    ControlledVariable { profile, abscissa: Abscissa::External(0) }
}

/// Pelvis level and fixed in yaw, CoM at constant height, swing foot on the cycloids.
fn pelvis_mass_model(z0: f64) -> EssentialModel {
    let model = Model::from_urdf_str(&massless_legs_urdf(), &Rooting::fixed("r_sole")).unwrap();
    let task = TaskModel::new(&model, "pelvis", "l_sole").unwrap();
    let mut variables = vec![of_time(Profile::Constant(Constant(z0)))];
    variables.push(of_time(Profile::CycloidAdvance(CycloidAdvance::swing_foot(0.2, T).unwrap())));
    variables.push(of_time(Profile::Constant(Constant(0.18))));
    variables.push(of_time(Profile::CycloidLift(CycloidLift::new(0.04, T).unwrap())));
    variables.extend((0..6).map(|_| of_time(Profile::Constant(Constant(0.0)))));
    let desired = DesiredMotion { variables, n_external: 1 };
    EssentialModel::new(task, desired, ZmpPath::fixed(0.01, 0.005)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    /// With the mass in one rigid body whose orientation is held and at constant height, the
    /// LIP's assumptions (zddot = 0, Ldot = 0) hold exactly: eq. (33) must equal eqs. (19-20).
    #[test]
    fn pelvis_mass_biped_is_exactly_the_lip(t in 0.05..0.45f64, dx in -0.02..0.02f64, y in 0.07..0.11f64, xd in 0.3..0.8f64, yd in -0.3..0.3f64) {
        let z0 = 0.62;
        let model = pelvis_mass_model(z0);
        let mut q = vec![0.0; 12];
        for (j, v) in [(2usize, -0.4), (3, 0.8), (4, -0.4), (8, -0.4), (9, 0.8), (10, -0.4)] { q[j] = v; }
        let mut data = model.data(&q);
        // Continuation from the start of the step to the sampled state (IK warm start).
        let x = -0.1 + 0.4 * t + dx;
        for k in 0..=10 {
            let a = k as f64 / 10.0;
            model.accelerations(&mut data, &[-0.1 + a * (x + 0.1), 0.09 + a * (y - 0.09), a * t], &[xd, yd, 1.0], &[0.0]).unwrap();
        }
        let acc = model.accelerations(&mut data, &[x, y, t], &[xd, yd, 1.0], &[0.0]).unwrap();
        let lip = LipParameters::new(z0, 9.81).unwrap();
        let expected = lip_rhs(&[x, y, xd, yd], [0.01, 0.005], &lip);
        prop_assert!((acc[0] - expected[2]).abs() < 1e-9 && (acc[1] - expected[3]).abs() < 1e-9,
            "essential {acc:?} vs LIP {:?}", &expected[2..]);
    }
}

#[test]
fn the_lip_gait_replayed_on_romeo_moves_the_zmp_away_from_the_desired_point() {
    // Fig. 8: the CoM of the LIP's periodic gait, with ROMEO's swing foot and posture, puts
    // the complete model's ZMP elsewhere than the LIP's point (the stance-sole origin).
    let model = case1_model(ZmpPath::fixed(0.0, 0.0));
    let lip = LipParameters::new(Z0, 9.81).unwrap();
    let periodic = lip_periodic_step(&lip, S, D, T).unwrap();
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let mut rbd = Data::new(model.model());
    let (mut worst, mut sum, n) = (0.0_f64, 0.0, 50);
    let mut worst_at = [0.0; 3];
    for k in 0..=n {
        let t = T * k as f64 / n as f64;
        let s = lip_closed_form(&lip, &periodic.start, [0.0, 0.0], t);
        let theta = [s.state[0], s.state[1], t];
        // The LIP's accelerations, imposed: q, qd, qdd of the complete model along the LIP CoM.
        model.accelerations(&mut data, &theta, &[s.state[2], s.state[3], 1.0], &[0.0]).unwrap();
        let joint_motion = egait_essential::ground_wrench::JointMotion {
            q: &data.q,
            qd: &data.qd,
            j_theta: &[],
            j_theta_dot_theta_dot: &data.j_theta_dot_theta_dot,
        };
        let mut qdd = joint_motion.j_theta_dot_theta_dot.to_vec();
        for (c, a) in s.acceleration.iter().enumerate() {
            for (v, j) in qdd.iter_mut().zip(&data.j_theta[c]) {
                *v += j * a;
            }
        }
        rnea(model.model(), &mut rbd, &data.q, &data.qd, &qdd);
        let p = zmp(&rbd.root_wrench).unwrap();
        let d = p[0].hypot(p[1]);
        sum += d;
        if d > worst {
            worst = d;
            worst_at = [t, p[0], p[1]];
        }
    }
    let mean = sum / (n + 1) as f64;
    eprintln!(
        "LIP gait on ROMEO: ZMP off the desired point by {:.1} mm on average, {:.1} mm at worst (t = {:.3} s, ZMP = ({:.4}, {:.4}) m)",
        mean * 1e3,
        worst * 1e3,
        worst_at[0],
        worst_at[1],
        worst_at[2]
    );
    // The paper's Fig. 8 shows centimetres; the essential model keeps it below 1e-9 m.
    assert!(worst > 0.01, "the LIP gait is not exact on the complete model");
}
