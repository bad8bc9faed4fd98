//! The IK inside the right-hand side starts from the previous solution moved along the
//! motion to second order: on states 1 ms apart along Case I's step (as the benchmark
//! sweeps them, both ways), one Newton iteration reaches the tolerance (a linear warm start
//! takes three).

mod common;

use common::*;
use egait_essential::ode::Options;
use egait_essential::{External, StepEnd, ZmpPath, essential_rhs, integrate_step};

#[test]
fn one_newton_iteration_per_state_along_the_step() {
    let model = case1_model(ZmpPath::fixed(0.0, 0.0));
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let external = External::time();
    let options = Options::with_tolerances(1e-10, 1e-11);
    let step = integrate_step(
        &model,
        &mut data,
        &external,
        0.0,
        exchange(PAPER_CASE1_END),
        StepEnd::Time(T),
        &options,
    )
    .expect("the Case I step integrates");
    let forward: Vec<(f64, [f64; 4])> =
        (0..=500).map(|k| k as f64 * 1e-3).map(|t| (t, step.solution.state_at(t).unwrap())).collect();
    // The integration left the solution at t = T: the jump back to t = 0 takes a few.
    essential_rhs(&model, &mut data, &external, 0.0, &forward[0].1).unwrap();
    let mut most = 0;
    for (t, s) in forward.iter().chain(forward.iter().rev()) {
        essential_rhs(&model, &mut data, &external, *t, s).unwrap();
        assert!(data.ik_residual <= model.ik.tolerance, "t = {t}: residual {:e}", data.ik_residual);
        most = most.max(data.ik_iterations);
    }
    assert_eq!(most, 1, "the most Newton iterations at one state");
}
