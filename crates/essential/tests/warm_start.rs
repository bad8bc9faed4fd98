//! The IK inside the right-hand side starts from the previous solution moved along the
//! motion to second order: on states 1 ms apart along Case I's step (as the benchmark
//! sweeps them, both ways), one Newton iteration reaches the tolerance (a linear warm start
//! takes three).

mod common;

use common::*;
use egait_essential::{External, ZmpPath, essential_rhs};

#[test]
fn one_newton_iteration_per_state_along_the_step() {
    let model = case1_model(ZmpPath::fixed(0.0, 0.0));
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let external = External::time();
    let forward = case1_step_states(&model, &mut data, 500);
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
