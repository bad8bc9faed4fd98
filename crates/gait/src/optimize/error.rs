//! Why an optimization or a sweep cannot be posed or run, and the checks that say so.

use super::evaluate::Subject;
use super::limits::JointLimitTable;
use super::place::{Place, PlaceError};
use super::{Constraints, OptimizerOptions, Variable};
use crate::run::GaitError;

/// Why an optimization or a sweep cannot be posed or run.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// A variable's place does not exist in the problem's steps.
    #[error("variable {place}: {source}")]
    Place {
        /// The place.
        place: String,
        /// Why.
        source: PlaceError,
    },
    /// A variable's bounds are not finite, not ordered, or do not hold its start.
    #[error(
        "variable {place}: bounds [{min}, {max}] must be finite with min < max and hold the start value {start}"
    )]
    Bounds {
        /// The place.
        place: String,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// The problem's value.
        start: f64,
    },
    /// A place is named twice.
    #[error("variable {0} is named twice")]
    Duplicate(String),
    /// No variable.
    #[error("an optimization needs at least one variable")]
    NoVariable,
    /// A limit override names a joint the robot does not have.
    #[error("limit override for unknown joint {0:?}")]
    UnknownJoint(String),
    /// A number of the options or constraints is out of its domain.
    #[error("{field} = {value} is out of its domain: {rule}")]
    Number {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is accepted.
        rule: &'static str,
    },
    /// The gait at the start cannot be generated: there is nothing to improve on.
    #[error("the gait at the start values does not solve: {0}")]
    Start(Box<GaitError>),
    /// The problem cannot be posed at these values (a step the problem's checks refuse).
    #[error("the problem at {values:?} cannot be posed: {reason}")]
    Trial {
        /// The variables' values.
        values: Vec<f64>,
        /// Why.
        reason: String,
    },
    /// The optimized gait, generated again with the problem's sampling, failed.
    #[error("the optimized gait failed when generated for output: {0}")]
    Final(Box<GaitError>),
}

/// Every variable's place exists in every step, once, within finite ordered bounds that hold
/// its start value.
pub(super) fn check_variables(subject: &Subject, variables: &[Variable]) -> Result<(), OptimizeError> {
    if variables.is_empty() {
        return Err(OptimizeError::NoVariable);
    }
    for (i, v) in variables.iter().enumerate() {
        if variables[..i].iter().any(|w| w.place == v.place) {
            return Err(OptimizeError::Duplicate(v.place.to_string()));
        }
        let start = start_value(subject, &v.place)?;
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max && (v.min..=v.max).contains(&start)) {
            return Err(OptimizeError::Bounds { place: v.place.to_string(), min: v.min, max: v.max, start });
        }
    }
    Ok(())
}

/// The place's value in the subject's first step (every step must have it).
pub(super) fn start_value(subject: &Subject, place: &Place) -> Result<f64, OptimizeError> {
    subject.read(place).map_err(|source| OptimizeError::Place { place: place.to_string(), source })
}

/// COBYLA's options in their domains.
pub(super) fn check_options(options: &OptimizerOptions) -> Result<(), OptimizeError> {
    let number = |field, value: f64, rule| Err(OptimizeError::Number { field, value, rule });
    if !(1..=10_000).contains(&options.max_evaluations) {
        return number("max_evaluations", options.max_evaluations as f64, "an integer in [1, 10000]");
    }
    if !(options.initial_step > 0.0 && options.initial_step <= 1.0) {
        return number("initial_step", options.initial_step, "in (0, 1]");
    }
    if !(options.tolerance > 0.0 && options.tolerance < options.initial_step) {
        return number("tolerance", options.tolerance, "in (0, initial_step)");
    }
    if options.restarts > 100 {
        return number("restarts", options.restarts as f64, "an integer in [0, 100]");
    }
    Ok(())
}

/// The constraints' numbers and limit overrides make sense.
pub(super) fn check_constraints(c: &Constraints, limits: &JointLimitTable) -> Result<(), OptimizeError> {
    let number = |field, value: f64, rule| Err(OptimizeError::Number { field, value, rule });
    if let Some(m) = c.zmp_margin
        && !(m.is_finite() && (-0.5..=0.5).contains(&m))
    {
        return number("zmp_margin", m, "a depth inside the sole in [-0.5, 0.5] m");
    }
    if let Some(h) = c.swing_clearance
        && !(h.is_finite() && (0.0..=1.0).contains(&h))
    {
        return number("swing_clearance", h, "a height in [0, 1] m");
    }
    for o in &c.joints {
        for (field, v) in [("joints.lower", o.lower), ("joints.upper", o.upper)] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return number(field, v, "a finite position");
            }
        }
        if let Some(e) = o.effort
            && !(e.is_finite() && e > 0.0)
        {
            return number("joints.effort", e, "a positive effort");
        }
    }
    // Only an overridden range can be inverted by the user (a URDF may lock a joint with
    // lower = upper: its margin is then 0, met).
    for o in &c.joints {
        if let Some(j) = limits.names.iter().position(|n| *n == o.joint)
            && let Some((lo, hi)) = limits.position[j]
            && lo >= hi
        {
            return number("joints.lower", lo, "below the joint's upper limit");
        }
    }
    Ok(())
}
