//! What a [`GaitProblem`] must satisfy before the algorithms see it: every number in its
//! domain, the sole polygon convex around the sole origin, the options consistent, every
//! joint name the robot's. The RON spec runs its own, positioned, version of these checks
//! first (`spec::validate`), with the polygon rules shared from here.

use super::builder::GaitProblem;
use super::cost::{max_samples, sample_count};
use super::options::{Contact, Phase, ReducedModel, SolverOptions, SymmetryMethod};
use super::step::{JointTarget, Step, SwingShape};
use crate::polygon;
use crate::robot::WalkingRobot;

/// Most output steps a problem may ask for (each is sampled and kept in memory).
pub const MAX_OUTPUT_STEPS: usize = 10_000;
/// Most shooting segments per step.
pub const MAX_SEGMENTS: usize = 1000;

/// Why a [`GaitProblem`] was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// A number outside its domain.
    #[error("`{field}` = {value}: {rule}")]
    Number {
        /// The field, e.g. `steps[0].duration`.
        field: String,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A count outside its range.
    #[error("`{field}` = {value}: must be from {min} to {max}")]
    Count {
        /// The field.
        field: &'static str,
        /// Its value.
        value: usize,
        /// Smallest accepted.
        min: usize,
        /// Largest accepted.
        max: usize,
    },
    /// The sole polygon is not a convex polygon around the sole origin.
    #[error("`contact.sole_polygon`: {0}")]
    Polygon(PolygonDefect),
    /// Options that cannot go together.
    #[error("{0}")]
    Inconsistent(Inconsistency),
    /// An upper-body target names a joint the robot does not have.
    #[error("`steps[{step}].upper_body`: `{name}` is not a joint of the robot; joints: {}", .available.join(", "))]
    UnknownJoint {
        /// The step.
        step: usize,
        /// The name.
        name: String,
        /// The robot's joints.
        available: Vec<String>,
    },
    /// Sampling the gait would hold more samples than a run may.
    #[error(
        "{samples} samples ({steps} output steps at {period} s) exceed the {max} a run of this robot may hold (its memory cap); lower `sampling.steps` or raise `sampling.period`"
    )]
    TooManySamples {
        /// Samples asked for.
        samples: usize,
        /// Output steps.
        steps: usize,
        /// Sample period \[s\].
        period: f64,
        /// The cap for this robot.
        max: usize,
    },
    /// A step gives the same joint two targets.
    #[error("`steps[{step}].upper_body`: `{name}` is given twice")]
    DuplicateJoint {
        /// The step.
        step: usize,
        /// The joint.
        name: String,
    },
    /// An upper-body target names a leg joint (the legs follow from the task coordinates).
    #[error(
        "`steps[{step}].upper_body`: `{name}` is a leg joint; its motion follows from the feet, the CoM and the pelvis"
    )]
    LegJoint {
        /// The step.
        step: usize,
        /// The name.
        name: String,
    },
}

/// Options that cannot go together.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Inconsistency {
    /// A footstep followed by a double support lands with a velocity or an impact: both
    /// soles must be flat and still in a double support.
    #[error(
        "footstep {step} is followed by a double support, where both soles stand still: it must land without an impact (`ImpactModel::KeepVelocities`) and with zero landing velocity"
    )]
    LandingIntoDoubleSupport {
        /// The footstep.
        step: usize,
    },
    /// The 3D LIP generates the CoM against time.
    #[error("the 3D LIP generates the CoM against time: use `Phase::Time` with `ReducedModel::Lip`")]
    LipWithComPhase,
    /// Two different steps cannot be the mirror image of each other.
    #[error(
        "two different steps cannot be the mirror image of each other: use `TwoStep` or `MirrorThenTwoStep`"
    )]
    MirrorWithTwoSteps,
    /// A cycloid is a law of time.
    #[error("step {step}: a cycloid is a law of time; with `Phase::Com` use `SwingShape::Polynomial`")]
    CycloidWithComPhase {
        /// The step.
        step: usize,
    },
}

/// Why a sole polygon is refused (the vertices in the sole frame, x forward, y left).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PolygonDefect {
    /// Fewer than 3 vertices.
    #[error("{0} vertices do not make a polygon")]
    TooFewVertices(usize),
    /// A vertex is not a finite number.
    #[error("vertex {0} is not a finite point")]
    NotFinite(usize),
    /// Clockwise, or no area.
    #[error("the vertices run clockwise (or enclose no area); list them counter-clockwise")]
    Clockwise,
    /// A right turn or three vertices in line at this vertex.
    #[error("the polygon is not strictly convex at vertex {0} (a right turn, or three vertices in line)")]
    NotConvexAt(usize),
    /// The edge from vertex `.0` to the next leaves the origin out.
    #[error(
        "the origin (the sole frame's origin) is not inside the polygon: the edge from vertex {0} to the next leaves it out"
    )]
    OriginOutside(usize),
    /// The vertices wind more than once around the origin.
    #[error("the vertices wind more than once around the origin")]
    WindsMoreThanOnce,
}

/// The first defect of `polygon` as a support polygon: at least 3 finite vertices,
/// counter-clockwise, strictly convex, the origin strictly inside, winding once.
pub fn polygon_defect(polygon: &[[f64; 2]]) -> Option<PolygonDefect> {
    let n = polygon.len();
    if n < 3 {
        return Some(PolygonDefect::TooFewVertices(n));
    }
    if let Some(k) = polygon::first_non_finite(polygon) {
        return Some(PolygonDefect::NotFinite(k));
    }
    let vertex = |k: usize| polygon[k % n];
    let area = polygon::area(polygon);
    if area.is_nan() || area <= 0.0 {
        return Some(PolygonDefect::Clockwise);
    }
    // Vertex 1 first, then on round to vertex 0: the order the defect has always been reported in.
    for k in 0..n {
        let turn = polygon::turn_at(polygon, (k + 1) % n);
        if turn.is_nan() || turn <= 0.0 {
            return Some(PolygonDefect::NotConvexAt((k + 1) % n));
        }
    }
    // Every edge leaves the origin on its left and the vertices wind once around it.
    let mut winding = 0.0;
    for k in 0..n {
        let (a, b) = (vertex(k), vertex(k + 1));
        let c = a[0] * b[1] - a[1] * b[0];
        if c <= 0.0 {
            return Some(PolygonDefect::OriginOutside(k));
        }
        winding += c.atan2(a[0] * b[0] + a[1] * b[1]);
    }
    if (winding - std::f64::consts::TAU).abs() > 1e-6 {
        return Some(PolygonDefect::WindsMoreThanOnce);
    }
    None
}

#[derive(Clone, Copy)]
pub(super) enum Domain {
    Finite,
    NonNegative,
    Positive,
    NonPositive,
}

pub(super) fn number(field: impl FnOnce() -> String, value: f64, domain: Domain) -> Result<(), ProblemError> {
    let (ok, rule) = match domain {
        Domain::Finite => (value.is_finite(), "must be a finite number"),
        Domain::NonNegative => (value.is_finite() && value >= 0.0, "must be a finite number >= 0"),
        Domain::Positive => (value.is_finite() && value > 0.0, "must be a finite number > 0"),
        Domain::NonPositive => (value.is_finite() && value <= 0.0, "must be a finite number <= 0"),
    };
    if ok { Ok(()) } else { Err(ProblemError::Number { field: field(), value, rule }) }
}

pub(super) fn check_step(i: usize, step: &Step) -> Result<(), ProblemError> {
    use Domain::*;
    let f = |name: &'static str| move || format!("steps[{i}].{name}");
    number(f("length"), step.length, NonNegative)?;
    number(f("width"), step.width, NonNegative)?;
    number(f("duration"), step.duration, Positive)?;
    number(f("com_height"), step.com_height, Positive)?;
    number(f("com_bump"), step.com_bump, Finite)?;
    if step.com_height + step.com_bump <= 0.0 {
        return Err(ProblemError::Number {
            field: f("com_bump")(),
            value: step.com_bump,
            rule: "puts the CoM at mid-step below the ground",
        });
    }
    number(f("swing.height"), step.swing.height, NonNegative)?;
    number(f("swing.landing_velocity"), step.swing.landing_velocity, NonPositive)?;
    number(f("foot_yaw"), step.foot_yaw, Finite)?;
    for (k, p) in step.zmp.key_points().iter().enumerate() {
        number(|| format!("steps[{i}].zmp point {k} x"), p[0], Finite)?;
        number(|| format!("steps[{i}].zmp point {k} y"), p[1], Finite)?;
    }
    number(f("pelvis.roll"), step.pelvis.roll, Finite)?;
    number(f("pelvis.pitch"), step.pelvis.pitch, Finite)?;
    number(f("pelvis.yaw"), step.pelvis.yaw, Finite)?;
    for (name, target) in &step.upper_body {
        let values = match *target {
            JointTarget::Constant(v) => [v, v],
            JointTarget::Ramp(a, b) => [a, b],
        };
        for v in values {
            number(|| format!("steps[{i}].upper_body `{name}`"), v, Finite)?;
        }
    }
    Ok(())
}

pub(super) fn check_names(i: usize, step: &Step, robot: &WalkingRobot) -> Result<(), ProblemError> {
    let task = &robot.left.task;
    let model = task.model();
    for (k, (name, _)) in step.upper_body.iter().enumerate() {
        if step.upper_body[..k].iter().any(|(n, _)| n == name) {
            return Err(ProblemError::DuplicateJoint { step: i, name: name.clone() });
        }
        let Ok(j) = model.joint_index(name) else {
            return Err(ProblemError::UnknownJoint {
                step: i,
                name: name.clone(),
                available: model.joint_names().map(str::to_owned).collect(),
            });
        };
        if task.leg_joints().contains(&j) {
            return Err(ProblemError::LegJoint { step: i, name: name.clone() });
        }
    }
    Ok(())
}

fn check_options(problem: &GaitProblem) -> Result<(), ProblemError> {
    if problem.model == ReducedModel::Lip && problem.phase != Phase::Time {
        return Err(ProblemError::Inconsistent(Inconsistency::LipWithComPhase));
    }
    if problem.steps.len() == 2 && problem.solver.symmetry == SymmetryMethod::Mirror {
        return Err(ProblemError::Inconsistent(Inconsistency::MirrorWithTwoSteps));
    }
    for (step, s) in problem.steps.iter().enumerate() {
        if problem.phase == Phase::Com && s.swing.shape == SwingShape::Cycloid {
            return Err(ProblemError::Inconsistent(Inconsistency::CycloidWithComPhase { step }));
        }
    }
    Ok(())
}

/// Every check of the module, in the order a user would fix them.
pub(super) fn check_problem(problem: &GaitProblem) -> Result<(), ProblemError> {
    use Domain::*;
    let n = problem.steps.len();
    if !(1..=2).contains(&n) {
        return Err(ProblemError::Count { field: "steps", value: n, min: 1, max: 2 });
    }
    for (i, step) in problem.steps.iter().enumerate() {
        check_step(i, step)?;
        check_names(i, step, &problem.robot)?;
    }
    check_contact(&problem.contact)?;
    let s = &problem.sampling;
    number(|| "sampling.period".into(), s.period, Positive)?;
    let shortest = problem.steps.iter().map(|s| s.duration).fold(f64::INFINITY, f64::min);
    if s.period > shortest {
        return Err(ProblemError::Number {
            field: "sampling.period".into(),
            value: s.period,
            rule: "must not be longer than the shortest step",
        });
    }
    if s.steps == 0 || s.steps > MAX_OUTPUT_STEPS {
        return Err(ProblemError::Count {
            field: "sampling.steps",
            value: s.steps,
            min: 1,
            max: MAX_OUTPUT_STEPS,
        });
    }
    let model = problem.robot.left.task.model();
    let durations: Vec<f64> = problem.steps.iter().map(|s| s.duration).collect();
    let samples = sample_count(&durations, s.period, s.steps);
    let max = max_samples(model.nq(), model.n_bodies());
    if samples > max {
        return Err(ProblemError::TooManySamples { samples, steps: s.steps, period: s.period, max });
    }
    check_solver(&problem.solver)?;
    check_options(problem)
}

/// The contact's checks (shared by periodic gaits and walks): a convex sole polygon around
/// the sole origin, a margin >= 0, mu > 0.
pub(super) fn check_contact(c: &Contact) -> Result<(), ProblemError> {
    use Domain::*;
    if let Some(defect) = polygon_defect(&c.sole_polygon) {
        return Err(ProblemError::Polygon(defect));
    }
    number(|| "contact.zmp_margin".into(), c.zmp_margin, NonNegative)?;
    number(|| "contact.friction".into(), c.friction, Positive)
}

/// The solver options' checks (shared by periodic gaits and walks).
pub(super) fn check_solver(o: &SolverOptions) -> Result<(), ProblemError> {
    use Domain::*;
    number(|| "solver.rtol".into(), o.rtol, Positive)?;
    number(|| "solver.atol".into(), o.atol, Positive)?;
    number(|| "solver.tolerance".into(), o.tolerance, Positive)?;
    number(|| "solver.time_budget".into(), o.time_budget, Positive)?;
    if o.max_iterations == 0 {
        return Err(ProblemError::Count {
            field: "solver.max_iterations",
            value: 0,
            min: 1,
            max: usize::MAX,
        });
    }
    if o.segments == 0 || o.segments > MAX_SEGMENTS {
        return Err(ProblemError::Count {
            field: "solver.segments",
            value: o.segments,
            min: 1,
            max: MAX_SEGMENTS,
        });
    }
    Ok(())
}
