//! The essential model refuses inconsistent set-ups with errors that say what does not fit,
//! as data (counts) and as a message.

mod common;

use common::*;
use egait_essential::ode::{OdeError, Options};
use egait_essential::{EssentialError, EssentialModel, External, StepEnd, ZmpPath, integrate_step};

#[test]
fn a_desired_motion_short_of_a_variable_is_refused_with_both_counts() {
    let task = romeo_right_stance();
    let mut desired = case1_desired(&task);
    desired.variables.pop();
    let needed = task.n() - 2;
    let err = EssentialModel::new(task, desired, ZmpPath::fixed(0.0, 0.0)).expect_err("refused");
    assert_eq!(err, EssentialError::ControlledVariableCount { given: needed - 1, needed });
    assert!(
        err.to_string().contains(&format!("{} controlled variables but the task needs {needed}", needed - 1))
    );
}

#[test]
fn too_many_external_variables_are_refused_with_the_limit() {
    let task = romeo_right_stance();
    let mut desired = case1_desired(&task);
    desired.n_external = 7;
    let err = EssentialModel::new(task, desired, ZmpPath::fixed(0.0, 0.0)).expect_err("refused");
    assert_eq!(err, EssentialError::TooManyExternalVariables { given: 7, max: 6 });
    assert!(err.to_string().contains("7 external variables; at most 6"), "{err}");
}

#[test]
fn a_step_without_the_external_profile_its_motion_uses_is_refused() {
    // Case I is written in time: one external variable, none given.
    let model = case1_model(ZmpPath::fixed(0.0, 0.0));
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let start = [-0.15, 0.075, 0.66, -0.19];
    let err = integrate_step(
        &model,
        &mut data,
        &External::none(),
        0.0,
        start,
        StepEnd::Time(T),
        &Options::default(),
    )
    .expect_err("refused");
    match err {
        OdeError::Rhs { source, .. } => {
            assert_eq!(source, EssentialError::ExternalProfileCount { given: 0, used: 1 });
            assert!(source.to_string().contains("0 external variables given, the desired motion uses 1"));
        }
        other => panic!("expected the set-up error, got {other:?}"),
    }
}
