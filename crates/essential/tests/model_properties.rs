//! Properties of the essential model at random reachable states of a ROMEO step.

mod common;

use common::*;
use egait_essential::trajectory::{Polynomial, Profile};
use egait_essential::{Abscissa, ControlledVariable, EssentialModel, WrenchMethod, ZmpPath};
use egait_rbd::{Data, rnea, zmp};
use proptest::prelude::*;

/// A reachable Case I state: the CoM near where a Case I step puts it at time t (x goes from
/// -0.15 to 0.15 in T = 0.5 s), within 1.5 cm; further off, the swing leg (its foot following
/// its own time law) straightens and the state is out of reach.
fn reachable_state() -> impl Strategy<Value = ([f64; 3], [f64; 2])> {
    (-0.015..0.015f64, 0.06..0.09f64, 0.02..0.48f64, 0.5..0.8f64, -0.25..0.25f64)
        .prop_map(|(dx, y, t, xd, yd)| ([-0.15 + 0.6 * t + dx, y, t], [xd, yd]))
}

/// The distance between the ZMP of the complete model (RNEA on the q, qd, qdd the
/// essential model produced) and the desired ZMP.
fn zmp_error(model: &EssentialModel, data: &egait_essential::EssentialData) -> f64 {
    let mut rbd = Data::new(model.model());
    rnea(model.model(), &mut rbd, &data.q, &data.qd, &data.qdd);
    let p = zmp(&rbd.root_wrench).unwrap();
    (p[0] - data.zmp_desired[0]).hypot(p[1] - data.zmp_desired[1])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    /// The two constructions of the ground wrench (appendix NE by parts, momentum rate)
    /// give the same A_theta and d_theta, so the same accelerations; with the external
    /// variable accelerating (a warped clock: phidot and phiddot random, phiddot != 0), so
    /// that its column of A_theta enters too.
    #[test]
    fn momentum_form_equals_newton_euler_by_parts(
        (theta, vel) in reachable_state(),
        phid in 0.5..1.5f64,
        phidd in prop_oneof![-3.0..-0.1f64, 0.1..3.0f64],
    ) {
        let mut model = case1_model(ZmpPath::fixed(0.0, 0.0));
        let theta_dot = [vel[0], vel[1], phid];
        let mut data = data_near(&model, &theta);
        let by_momentum = model.accelerations(&mut data, &theta, &theta_dot, &[phidd]).unwrap();
        let w_momentum = data.wrench.clone();
        model.method = WrenchMethod::NewtonEulerByParts;
        let by_ne = model.accelerations(&mut data, &theta, &theta_dot, &[phidd]).unwrap();
        prop_assert_eq!(w_momentum.columns.len(), 3, "x, y and phi columns");
        let phi_column = w_momentum.columns[2].to_array();
        prop_assert!(phi_column.iter().any(|v| v.abs() > 1e-3), "the phi column enters: {:?}", phi_column);
        for c in 0..3 {
            let (a, b) = (w_momentum.columns[c].to_array(), data.wrench.columns[c].to_array());
            for k in 0..6 { prop_assert!((a[k] - b[k]).abs() < 1e-9 * (1.0 + a[k].abs()), "column {c} row {k}: {} vs {}", a[k], b[k]); }
        }
        let (a, b) = (w_momentum.constant.to_array(), data.wrench.constant.to_array());
        for k in 0..6 { prop_assert!((a[k] - b[k]).abs() < 1e-9 * (1.0 + a[k].abs()), "d row {k}: {} vs {}", a[k], b[k]); }
        prop_assert!((by_momentum[0] - by_ne[0]).abs() < 1e-10 && (by_momentum[1] - by_ne[1]).abs() < 1e-10);
    }

    /// At any reachable state the accelerations of eq. (33) put the complete model's ZMP
    /// (an independent RNEA) on the desired point, fixed or moving.
    #[test]
    fn zmp_condition_holds_at_random_states((theta, vel) in reachable_state(), moving in any::<bool>()) {
        let path = if moving { case3_zmp_path() } else { ZmpPath::fixed(0.02, -0.01) };
        let model = case1_model(path);
        let mut data = data_near(&model, &theta);
        model.accelerations(&mut data, &theta, &[vel[0], vel[1], 1.0], &[0.0]).unwrap();
        let e = zmp_error(&model, &data);
        prop_assert!(e < 1e-10, "ZMP error {e:e}");
    }

    /// A general external variable with phiddot != 0 (a warped clock phi(t) with the
    /// Case I profiles written in phi): the A_phi phiddot term of eq. (33) is needed for the
    /// ZMP to land on the desired point.
    #[test]
    fn accelerating_external_variable_enters_through_a_phi((theta, vel) in reachable_state(), phid in 0.5..1.5f64, phidd in -3.0..3.0f64) {
        let model = case1_model(ZmpPath::fixed(0.0, 0.0));
        let mut data = data_near(&model, &theta);
        let theta_dot = [vel[0], vel[1], phid];
        model.accelerations(&mut data, &theta, &theta_dot, &[phidd]).unwrap();
        let e = zmp_error(&model, &data);
        prop_assert!(e < 1e-10, "ZMP error {e:e}");
        // Dropping phiddot changes the answer: the term is really used.
        let with = data.theta_ddot[0];
        model.accelerations(&mut data, &theta, &theta_dot, &[0.0]).unwrap();
        prop_assert!(phidd.abs() < 0.1 || (with - data.theta_ddot[0]).abs() > 1e-6);
    }
}

/// Virtual constraints (theta = q_f, eq. 35): the controlled variables as functions of the
/// CoM x; a step ends when x reaches its end value, and the ZMP stays on the desired point.
#[test]
fn com_based_step_ends_at_x_end_with_the_zmp_in_place() {
    use egait_essential::ode::Options;
    use egait_essential::{External, StepEnd, integrate_step};
    let task = romeo_right_stance();
    let mut desired = case1_desired(&task);
    let (x0, x1) = (-0.15, 0.15);
    // Rewrite the swing foot as cubic/quintic functions of x (section 6.2.2, no impact).
    let swing_x = Polynomial::cubic_hermite(x0, -S, 0.0, x1, S, 0.0).unwrap();
    let swing_z = Polynomial::quintic_through_midpoint(x0, 0.0, 0.0, 0.0, HZ, 0.0, x1, 0.0, 0.0).unwrap();
    desired.variables[egait_kinematics::SWING_X - 2] =
        ControlledVariable { profile: Profile::Polynomial(swing_x), abscissa: Abscissa::ComX };
    desired.variables[egait_kinematics::SWING_Z - 2] =
        ControlledVariable { profile: Profile::Polynomial(swing_z), abscissa: Abscissa::ComX };
    desired.n_external = 0;
    for v in &mut desired.variables {
        if v.abscissa == Abscissa::External(0) {
            v.abscissa = Abscissa::ComX; // constants: the abscissa does not matter
        }
    }
    let model = EssentialModel::new(task, desired, ZmpPath::fixed(0.0, 0.0)).unwrap();
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let start = [x0, 0.075, 0.66, -0.19];
    let step = integrate_step(
        &model,
        &mut data,
        &External::none(),
        0.0,
        start,
        StepEnd::ComX { x_end: x1, t_max: 2.0 },
        &Options::with_tolerances(1e-11, 1e-12),
    )
    .unwrap();
    assert!(step.reached_end, "the CoM reached x_end");
    assert!((step.end_state()[0] - x1).abs() < 1e-10, "the event is located: {:?}", step.end_state());
    let external = External::none();
    for k in 0..=20 {
        // k / 20 first: at k = 20 the product is t_end exactly, not one ulp past the span.
        let t = step.t_end() * (k as f64 / 20.0);
        let s = step.solution.state_at(t).unwrap();
        egait_essential::essential_rhs(&model, &mut data, &external, t, &s).unwrap();
        let e = zmp_error(&model, &data);
        assert!(e < 1e-10, "t = {t}: ZMP error {e:e}");
    }
    eprintln!("CoM-based step: duration {:.4} s, end {:?}", step.t_end(), step.end_state());
}
