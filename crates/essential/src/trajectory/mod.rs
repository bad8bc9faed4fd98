//! Scalar desired-trajectory primitives of one abscissa `s`.
//!
//! The abscissa is time `t` for time-based gaits (the paper's Cases I and
//! III) or the CoM position `x` for virtual constraints (Case II). Every
//! primitive returns its value together with its exact first and second
//! derivatives with respect to `s`, because the essential model needs the
//! desired velocities and accelerations of the controlled variables, and
//! numerical differentiation would inject noise into the dynamics.
//!
//! Outside the interval a primitive was designed for, `eval` evaluates the
//! same formula as is (polynomials are extrapolated, the cycloids keep their
//! analytic expression). The integrator may overshoot the end of a step by a
//! fraction of a step, and a smooth continuation is what it needs there.

pub mod constant;
pub mod cycloid;
pub mod polynomial;

pub use constant::Constant;
pub use cycloid::{CycloidAdvance, CycloidLift};
pub use polynomial::{Condition, MAX_CONDITIONS, PIVOT_TOLERANCE, Polynomial};

/// Value and exact first and second derivatives of a trajectory at one
/// abscissa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The trajectory value `f(s)`.
    pub value: f64,
    /// The first derivative `df/ds`.
    pub d1: f64,
    /// The second derivative `d²f/ds²`.
    pub d2: f64,
}

/// Why a trajectory primitive could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// A polynomial needs at least one condition.
    #[error("a polynomial needs at least one boundary condition")]
    NoConditions,
    /// More conditions than the fixed-size solver supports.
    #[error("{count} boundary conditions given, at most {max} are supported")]
    TooManyConditions {
        /// Number of conditions given.
        count: usize,
        /// The supported maximum ([`MAX_CONDITIONS`]).
        max: usize,
    },
    /// A condition's abscissa or value is NaN or infinite.
    #[error("condition {index} is not finite (at = {at}, value = {value})")]
    NonFiniteCondition {
        /// Position of the condition in the input slice.
        index: usize,
        /// Its abscissa.
        at: f64,
        /// Its value.
        value: f64,
    },
    /// Only values, first and second derivatives can be prescribed.
    #[error("condition {index} prescribes derivative order {derivative}, at most 2 is supported")]
    DerivativeOrderTooHigh {
        /// Position of the condition in the input slice.
        index: usize,
        /// The requested derivative order.
        derivative: u8,
    },
    /// The same derivative is prescribed twice at the same abscissa with the
    /// same value: the system is singular although not contradictory.
    #[error("derivative {derivative} at s = {at} is prescribed twice (value {value})")]
    DuplicateCondition {
        /// The abscissa.
        at: f64,
        /// The derivative order.
        derivative: u8,
        /// The (repeated) value.
        value: f64,
    },
    /// The same derivative is prescribed twice at the same abscissa with
    /// different values: no function satisfies both.
    #[error(
        "derivative {derivative} at s = {at} is prescribed twice with different values {first} and {second}"
    )]
    ContradictoryConditions {
        /// The abscissa.
        at: f64,
        /// The derivative order.
        derivative: u8,
        /// The first value given.
        first: f64,
        /// The second value given.
        second: f64,
    },
    /// The conditions do not determine a unique polynomial of degree
    /// `count - 1` (e.g. slopes only, or `p(-1)`, `p(1)`, `p'(0)` for a
    /// quadratic), or determine it so poorly that the coefficients would be
    /// dominated by rounding.
    #[error(
        "the boundary conditions are singular: relative pivot {pivot:e} in column {column} is below {tolerance:e}"
    )]
    SingularConditions {
        /// Elimination column (coefficient degree) where it was detected.
        column: usize,
        /// The relative pivot magnitude found there.
        pivot: f64,
        /// The threshold it was compared with.
        tolerance: f64,
    },
    /// The solved coefficients overflowed (abscissae or values too large).
    #[error("coefficient of degree {degree} is not finite ({value})")]
    NonFiniteCoefficient {
        /// Degree of the offending coefficient (in the scaled abscissa).
        degree: usize,
        /// Its value.
        value: f64,
    },
    /// A primitive's parameter is NaN or infinite.
    #[error("parameter `{name}` is not finite ({value})")]
    NonFiniteParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A duration must be strictly positive.
    #[error("duration must be positive and finite, got {duration}")]
    NonPositiveDuration {
        /// The offending duration.
        duration: f64,
    },
}

/// Any scalar desired trajectory, so that a table of controlled variables can
/// hold heterogeneous primitives without boxing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// A fixed value (e.g. a constant CoM height or a fixed joint).
    Constant(Constant),
    /// A polynomial from boundary conditions (Section 6.2-6.3).
    Polynomial(Polynomial),
    /// The horizontal cycloid of the swing foot (Section 6.1.1).
    CycloidAdvance(CycloidAdvance),
    /// The vertical cycloid of the swing foot (Section 6.1.1).
    CycloidLift(CycloidLift),
}

impl Profile {
    /// Value and exact first and second derivatives at `s`.
    ///
    /// Outside the primitive's design interval the formula is evaluated as
    /// is (see the module documentation).
    pub fn eval(&self, s: f64) -> Sample {
        match self {
            Profile::Constant(c) => c.eval(s),
            Profile::Polynomial(p) => p.eval(s),
            Profile::CycloidAdvance(c) => c.eval(s),
            Profile::CycloidLift(c) => c.eval(s),
        }
    }
}

impl From<Constant> for Profile {
    fn from(c: Constant) -> Self {
        Profile::Constant(c)
    }
}

impl From<Polynomial> for Profile {
    fn from(p: Polynomial) -> Self {
        Profile::Polynomial(p)
    }
}

impl From<CycloidAdvance> for Profile {
    fn from(c: CycloidAdvance) -> Self {
        Profile::CycloidAdvance(c)
    }
}

impl From<CycloidLift> for Profile {
    fn from(c: CycloidLift) -> Self {
        Profile::CycloidLift(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The enum must dispatch to the variant it holds: each variant is
    /// checked against a value known in closed form.
    #[test]
    fn profile_dispatches_to_each_variant() {
        let c: Profile = Constant(1.5).into();
        assert_eq!(c.eval(3.0), Sample { value: 1.5, d1: 0.0, d2: 0.0 });

        // p(s) = s^2 from p(0) = 0, p'(0) = 0, p(1) = 1: p(2) = 4, p' = 4, p'' = 2.
        let p: Profile = Polynomial::from_conditions(&[
            Condition::value(0.0, 0.0),
            Condition::slope(0.0, 0.0),
            Condition::value(1.0, 1.0),
        ])
        .unwrap()
        .into();
        let s = p.eval(2.0);
        assert!((s.value - 4.0).abs() < 1e-13);
        assert!((s.d1 - 4.0).abs() < 1e-13);
        assert!((s.d2 - 2.0).abs() < 1e-13);

        // The advance is at its midpoint start + length/2 at T/2.
        let a: Profile = CycloidAdvance::new(-0.3, 0.6, 0.5).unwrap().into();
        assert!(a.eval(0.25).value.abs() < 1e-15);

        // The lift peaks at its height at T/2.
        let l: Profile = CycloidLift::new(0.05, 0.5).unwrap().into();
        assert!((l.eval(0.25).value - 0.05).abs() < 1e-15);
    }
}
