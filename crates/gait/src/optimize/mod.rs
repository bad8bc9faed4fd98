//! Gaits the robot can execute: the free numbers of a gait's step (the [`Place`]s: CoM
//! height and bump, pelvis pitch and roll, the desired ZMP, the swing height, the step's
//! length and duration, the upper body's targets; a walk's double support) chosen within
//! bounds to minimize an [`Objective`] (the worst torque against its effort limit, the RMS
//! torque, the energy per metre, or the speed, maximized) under [`Constraints`] (the URDF's
//! joint position and effort limits, overridable per joint, the ZMP's margin in the sole,
//! friction, the swing foot's clearance): [`optimize`], of a periodic gait or a walk
//! ([`Subject`]). [`sweep`] maps a grid of one or two places instead, in parallel.
//!
//! The optimizer is COBYLA (the `cobyla` crate, a port of NLopt's): derivative-free,
//! with inequality constraints treated one by one and bounds, which is what this problem
//! is: a handful of variables, each evaluation a periodic search and a sampled gait (about
//! 0.1 s on ROMEO), the objective and the constraints maxima over time that have no useful
//! derivatives where they switch joint or instant. Each evaluation's search starts from
//! the previous evaluation's orbit (or walk); the best trial is kept, feasible first, and
//! COBYLA restarts from it while a round improves it ([`OptimizerOptions::restarts`]).
//!
//! ```no_run
//! use egait_gait::optimize::{Constraints, Objective, Optimization, OptimizerOptions, Place, Variable, optimize};
//! use egait_gait::problem::{GaitProblem, paper};
//! use egait_gait::robot::{RobotSetup, WalkingRobot};
//! use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};
//!
//! let robot = WalkingRobot::new(&UrdfRobot::from_str(ROMEO_URDF)?, &RobotSetup::romeo())?;
//! let problem = GaitProblem::builder(robot).step(paper::case1_step()).build()?;
//! let variables = vec![
//!     Variable::new(Place::ComHeight, 0.60, 0.68),
//!     Variable::new(Place::PelvisPitch, -0.1, 0.2),
//! ];
//! let optimization = Optimization::new(
//!     problem, variables, Objective::MaxTorqueRatio, Constraints::default(), OptimizerOptions::default(),
//! )?;
//! let optimized = optimize(&optimization)?;
//! println!("worst torque ratio {:.3}", optimized.report.objective_value);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod constraint;
mod error;
mod evaluate;
mod limits;
mod measure;
mod place;
mod solve;
mod sweep;

pub use constraint::ConstraintMargin;
pub use error::OptimizeError;
pub use evaluate::Subject;
pub use limits::{JointLimitOverride, JointLimitTable};
pub use measure::Measures;
pub use place::{Place, PlaceError};
pub use solve::{
    EvaluationRecord, OptimizationReport, Optimized, VariableValue, optimize, optimize_observed,
};
pub use sweep::{MAX_SWEEP_POINTS, Sweep, SweepAxis, SweepPoint, SweepReport, sweep, sweep_observed};

/// A decision variable: a place of the step and its bounds; it starts at the problem's
/// own value, which must lie within them.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Where it is in the step.
    pub place: Place,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

impl Variable {
    /// `place` within `[min, max]`.
    #[must_use]
    pub fn new(place: Place, min: f64, max: f64) -> Variable {
        Variable { place, min, max }
    }
}

/// What the optimization minimizes (or, for the speed, maximizes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum Objective {
    /// The largest max |tau| / effort limit over the joints.
    #[default]
    MaxTorqueRatio,
    /// The RMS of the joint torques over time \[N m\].
    RmsTorque,
    /// The joints' mechanical work (positive and negative) per metre \[J/m\].
    Energy,
    /// The mean forward speed \[m/s\], maximized.
    Speed,
}

impl Objective {
    /// Its name in the spec and the summary.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Objective::MaxTorqueRatio => "MaxTorqueRatio",
            Objective::RmsTorque => "RmsTorque",
            Objective::Energy => "Energy",
            Objective::Speed => "Speed",
        }
    }
    /// Whether it is maximized.
    #[must_use]
    pub fn maximized(self) -> bool {
        self == Objective::Speed
    }
    /// Its value on `measures`, in its own sense (the speed as a speed).
    #[must_use]
    pub fn value(self, measures: &Measures) -> f64 {
        match self {
            Objective::MaxTorqueRatio => measures.effort_ratio.iter().flatten().copied().fold(0.0, f64::max),
            Objective::RmsTorque => measures.rms_torque,
            Objective::Energy => measures.energy_per_metre,
            Objective::Speed => measures.speed,
        }
    }
    /// The value COBYLA minimizes: the value, negated when maximized.
    fn minimized(self, value: f64) -> f64 {
        if self.maximized() { -value } else { value }
    }
}

/// The constraints a gait must satisfy; each is met when its margin is >= 0.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(deny_unknown_fields, default))]
pub struct Constraints {
    /// Every joint within its position limits.
    pub joint_limits: bool,
    /// Every joint's max |tau| within its effort limit.
    pub effort_limits: bool,
    /// The ZMP at least this deep inside the sole polygon \[m\] (None: not constrained).
    pub zmp_margin: Option<f64>,
    /// The ground force inside the friction cone and pushing (F_z > 0).
    pub friction: bool,
    /// The swing sole at least this high over the step's interior \[m\] (None: not
    /// constrained).
    pub swing_clearance: Option<f64>,
    /// Limits that replace the URDF's, per joint.
    pub joints: Vec<JointLimitOverride>,
}

impl Default for Constraints {
    /// Every URDF limit, the ZMP 2 cm inside the sole, friction, no clearance.
    fn default() -> Self {
        Constraints {
            joint_limits: true,
            effort_limits: true,
            zmp_margin: Some(0.02),
            friction: true,
            swing_clearance: None,
            joints: Vec::new(),
        }
    }
}

/// How COBYLA runs.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(deny_unknown_fields, default))]
pub struct OptimizerOptions {
    /// At most this many evaluations (periodic searches or walks) in all rounds \[1, 10000\].
    pub max_evaluations: usize,
    /// The first trial steps, as a fraction of each variable's range (COBYLA's rhobeg)
    /// (0, 1\].
    pub initial_step: f64,
    /// Stops when the trial steps are this fraction of each range (rhoend) (0, initial_step).
    pub tolerance: f64,
    /// COBYLA started again from the best trial, with its first steps, at most this many
    /// times, while each round improves on the best and evaluations remain \[0, 100\].
    pub restarts: usize,
}

impl Default for OptimizerOptions {
    /// 150 evaluations in all, first steps a fifth of each range, stop at a thousandth,
    /// up to 3 restarts.
    fn default() -> Self {
        OptimizerOptions { max_evaluations: 150, initial_step: 0.2, tolerance: 1e-3, restarts: 3 }
    }
}

/// A periodic gait or a walk whose places are to be optimized: checked by
/// [`Optimization::new`].
#[derive(Clone, Debug)]
pub struct Optimization {
    subject: Subject,
    variables: Vec<Variable>,
    objective: Objective,
    constraints: Constraints,
    options: OptimizerOptions,
    limits: JointLimitTable,
}

impl Optimization {
    /// The optimization of the `variables` of `subject` (a [`crate::problem::GaitProblem`]
    /// or a [`crate::problem::WalkProblem`]) for `objective` under `constraints`: every
    /// variable's place exists in every step, is named once, has finite bounds min < max
    /// that hold its start value; every overridden joint is the robot's; the options are in
    /// their domains.
    pub fn new(
        subject: impl Into<Subject>,
        variables: Vec<Variable>,
        objective: Objective,
        constraints: Constraints,
        options: OptimizerOptions,
    ) -> Result<Optimization, OptimizeError> {
        let subject = subject.into();
        error::check_variables(&subject, &variables)?;
        error::check_options(&options)?;
        let limits = JointLimitTable::new(subject.robot(), &constraints.joints)
            .map_err(OptimizeError::UnknownJoint)?;
        error::check_constraints(&constraints, &limits)?;
        Ok(Optimization { subject, variables, objective, constraints, options, limits })
    }

    /// The gait at the start.
    pub fn subject(&self) -> &Subject {
        &self.subject
    }
    /// The variables.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }
    /// The objective.
    pub fn objective(&self) -> Objective {
        self.objective
    }
    /// The constraints.
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }
    /// The optimizer's options.
    pub fn options(&self) -> OptimizerOptions {
        self.options
    }
    /// The joint limits the constraints hold (the URDF's with the overrides).
    pub fn limits(&self) -> &JointLimitTable {
        &self.limits
    }
}
