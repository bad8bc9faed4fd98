//! The pelvis orientation is measured from the robot's zero pose (DESIGN.md, Conventions):
//! a URDF whose pelvis link has x backward (iCub's `root_link`) walks exactly as one whose
//! pelvis is aligned with its soles; and angle targets near pi survive the mirror.

mod common;

use common::{CASE1, romeo, spec};
use egait_gait::run::generate;
use egait_test_support::romeo_with_backward_pelvis;

#[test]
fn a_pelvis_with_x_backward_walks_like_romeo() {
    // Case I on ROMEO and on ROMEO with its pelvis axes turned by pi: the same x-* (the
    // README's [0.146931, 0.075318, 0.663283, 0.188024]) and the same joint trajectories,
    // hip yaws included (before, the turned robot's gait spun its pelvis by 180 degrees:
    // hip yaws at +-3.2 rad). Only the written base orientation differs, by the half turn.
    let spec = spec(CASE1);
    let plain = generate(&spec.to_problem(romeo()).unwrap()).unwrap();
    let turned = generate(&spec.to_problem(&romeo_with_backward_pelvis()).unwrap()).unwrap();
    let readme = [0.146931, 0.075318, 0.663283, 0.188024];
    for (got, want) in plain.periodic.as_ref().unwrap().end_state.to_array().iter().zip(readme) {
        assert!((got - want).abs() < 1e-6, "x-* {:?}", plain.periodic.as_ref().unwrap().end_state);
    }
    for (a, b) in plain
        .periodic
        .as_ref()
        .unwrap()
        .end_state
        .to_array()
        .iter()
        .zip(&turned.periodic.as_ref().unwrap().end_state.to_array())
    {
        assert!(
            (a - b).abs() < 1e-9,
            "x-*: {:?} vs {:?}",
            plain.periodic.as_ref().unwrap().end_state,
            turned.periodic.as_ref().unwrap().end_state
        );
    }
    assert_eq!(plain.samples.len(), turned.samples.len());
    let names = &plain.joint_names;
    let mut worst = 0.0_f64;
    for (a, b) in plain.samples.iter().zip(&turned.samples) {
        for (qa, qb) in a.q.iter().zip(&b.q) {
            worst = worst.max((qa - qb).abs());
        }
    }
    assert!(worst < 1e-7, "joint trajectories differ by {worst} rad");
    for hip in ["LHipYaw", "RHipYaw"] {
        let j = names.iter().position(|n| n == hip).unwrap();
        let max = turned.samples.iter().map(|s| s.q[j].abs()).fold(0.0, f64::max);
        assert!(max < 0.5, "{hip} reaches {max} rad");
    }
}
