//! A whole integrated ROMEO step of the essential model, checked against the complete model
//! by paths that do not share the essential model's wrench computation.

mod common;

use common::*;
use egait_essential::ode::Options;
use egait_essential::{External, StepEnd, ZmpPath, integrate_step};
use egait_rbd::{Data, rnea, zmp};

/// Integrates one Case I step from the state after the exchange of the paper's periodic
/// state; returns the model, the solution and the warm start it ended with.
fn integrated_step(
    zmp_path: ZmpPath,
    rtol: f64,
) -> (egait_essential::EssentialModel, egait_essential::StepSolution) {
    let model = case1_model(zmp_path);
    let q0 = romeo_walking_guess(model.task());
    let mut data = model.data(&q0);
    let options = Options::with_tolerances(rtol, rtol * 0.1);
    let start = exchange(PAPER_CASE1_END);
    let step = integrate_step(&model, &mut data, &External::time(), 0.0, start, StepEnd::Time(T), &options)
        .expect("the Case I step integrates");
    (model, step)
}

/// The ZMP of the complete model, by RNEA on (q, qd, qdd), at `n` samples of the step;
/// returns the largest distance to the desired ZMP.
fn max_zmp_error_by_rnea(
    model: &egait_essential::EssentialModel,
    step: &egait_essential::StepSolution,
    n: usize,
) -> f64 {
    let q0 = romeo_walking_guess(model.task());
    let mut data = model.data(&q0);
    let mut rbd = Data::new(model.model());
    let external = External::time();
    let mut worst: f64 = 0.0;
    for k in 0..=n {
        let t = T * k as f64 / n as f64;
        let s = step.solution.state_at(t).unwrap();
        egait_essential::essential_rhs(model, &mut data, &external, t, &s).unwrap();
        // Independent of the momentum-form wrench: full Newton-Euler on the complete model.
        rnea(model.model(), &mut rbd, &data.q, &data.qd, &data.qdd);
        let p = zmp(&rbd.root_wrench).unwrap();
        let e = ((p[0] - data.zmp_desired[0]).powi(2) + (p[1] - data.zmp_desired[1]).powi(2)).sqrt();
        worst = worst.max(e);
    }
    worst
}

#[test]
fn fixed_zmp_step_puts_the_complete_model_zmp_on_the_desired_point() {
    let (model, step) = integrated_step(ZmpPath::fixed(0.0, 0.0), 1e-11);
    let err = max_zmp_error_by_rnea(&model, &step, 100);
    eprintln!(
        "Case I step, fixed ZMP: max |ZMP(RNEA) - ZMP_d| = {err:.3e} m; end state {:?}",
        step.end_state()
    );
    assert!(err < 1e-9, "ZMP error {err:e}");
}

#[test]
fn moving_zmp_step_tracks_the_path_on_the_complete_model() {
    let (model, step) = integrated_step(case3_zmp_path(), 1e-11);
    let err = max_zmp_error_by_rnea(&model, &step, 100);
    eprintln!("moving ZMP: max |ZMP(RNEA) - ZMP_d| = {err:.3e} m");
    assert!(err < 1e-9, "ZMP error {err:e}");
}

#[test]
fn finite_differences_of_the_joint_path_reproduce_the_desired_zmp() {
    // Independent of the kinematic maps (eqs. 48-51) too: only q(t) = IK(xi_d(theta(t))) is
    // taken from the step; qd and qdd come from fifth-order central differences of q(t), and
    // RNEA on them must put the ZMP at the desired point up to the truncation error O(h^4)
    // and the integrator's error on theta(t) divided by h^2 (rtol 1e-13, h = 1e-3: about 1e-8 m).
    let (model, step) = integrated_step(ZmpPath::fixed(0.0, 0.0), 1e-13);
    let q0 = romeo_walking_guess(model.task());
    let mut data = model.data(&q0);
    let mut rbd = Data::new(model.model());
    let external = External::time();
    let h = 1e-3;
    let n = model.model().nq();
    let mut q_at = |t: f64| {
        let s = step.solution.state_at(t).unwrap();
        egait_essential::essential_rhs(&model, &mut data, &external, t, &s).unwrap();
        data.q.clone()
    };
    let mut worst: f64 = 0.0;
    for k in 1..10 {
        let t = T * k as f64 / 10.0;
        let qs: Vec<Vec<f64>> = (-2..=2).map(|j| q_at(t + j as f64 * h)).collect();
        let qd: Vec<f64> =
            (0..n).map(|i| (-qs[4][i] + 8.0 * qs[3][i] - 8.0 * qs[1][i] + qs[0][i]) / (12.0 * h)).collect();
        let qdd: Vec<f64> = (0..n)
            .map(|i| {
                (-qs[4][i] + 16.0 * qs[3][i] - 30.0 * qs[2][i] + 16.0 * qs[1][i] - qs[0][i]) / (12.0 * h * h)
            })
            .collect();
        rnea(model.model(), &mut rbd, &qs[2], &qd, &qdd);
        let p = zmp(&rbd.root_wrench).unwrap();
        worst = worst.max(p[0].hypot(p[1]));
    }
    eprintln!("ZMP from finite differences of q(t): max distance to (0, 0) = {worst:.3e} m");
    assert!(worst < 2e-8, "ZMP error {worst:e}");
}
