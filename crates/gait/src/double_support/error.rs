//! Why a total ground wrench cannot be split between the two feet.

use crate::polygon::PolygonError;

/// The two feet of a double support.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FootRole {
    /// The foot that was the stance foot and is about to lift (share 1 at the start of the
    /// double support, 0 at lift-off).
    Trailing,
    /// The foot that has landed and takes the load over.
    Leading,
}

impl FootRole {
    /// `"trailing"` or `"leading"`.
    pub fn name(self) -> &'static str {
        match self {
            FootRole::Trailing => "trailing",
            FootRole::Leading => "leading",
        }
    }
}

impl std::fmt::Display for FootRole {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why no split exists, or why one could not be computed. Every variant carries the numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplitError {
    /// A number of the input is out of its range (NaN, infinite, negative ...).
    #[error("{what} = {value}: must be {expected}")]
    InvalidInput {
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A foot's support polygon is unusable.
    #[error("the {foot} foot's support polygon: {reason}")]
    InvalidPolygon {
        /// Which foot.
        foot: FootRole,
        /// What is wrong with it.
        reason: PolygonError,
    },
    /// The total normal force does not press the feet on the ground.
    #[error("total normal force Fz = {fz} N is not positive: the feet cannot pull on the ground")]
    NoNormalForce {
        /// The total normal force \[N\].
        fz: f64,
    },
    /// The total ZMP is outside the convex hull of the two support polygons less the margin.
    #[error(
        "total ZMP ({:.6}, {:.6}) m is {outside_by:.3e} m outside the convex hull of the two support polygons less the margin of {margin} m",
        zmp[0], zmp[1]
    )]
    ZmpOutsideSupport {
        /// The total ZMP in the reference frame \[m\].
        zmp: [f64; 2],
        /// Its distance to the hull \[m\].
        outside_by: f64,
        /// The margin the hull was taken with (the caller's plus the solver's working margin)
        /// \[m\].
        margin: f64,
    },
    /// The total tangential force exceeds what friction under both feet can hold together.
    #[error(
        "total tangential force {tangential:.6} N exceeds mu Fz = {friction} x {fz:.6} N: friction cannot hold it under both feet"
    )]
    FrictionExceeded {
        /// `|(Fx, Fy)|` of the total \[N\].
        tangential: f64,
        /// The total normal force \[N\].
        fz: f64,
        /// The friction coefficient the split was asked with (less the solver's working
        /// factor).
        friction: f64,
    },
    /// A share of 0 or 1 asks one foot to carry everything, but the total ZMP is outside its
    /// polygon less the margin.
    #[error(
        "share {share} puts the whole load on the {foot} foot, but the total ZMP ({:.6}, {:.6}) m is {outside_by:.3e} m outside its support polygon less the margin",
        zmp[0], zmp[1]
    )]
    LoneFootOutside {
        /// The foot that would carry everything.
        foot: FootRole,
        /// The share asked.
        share: f64,
        /// The total ZMP in the reference frame \[m\].
        zmp: [f64; 2],
        /// Its distance to that foot's polygon less the margin \[m\].
        outside_by: f64,
    },
    /// The conic solver certified the split problem infeasible although the total passed the
    /// checks above (which are sufficient in exact arithmetic): a total at the edge of what
    /// the feet can carry.
    #[error(
        "the conic solver reports no split ({status}) for a total ZMP {inside_by:.3e} m inside the support hull and a friction ratio of {friction_ratio:.6}: a total at the edge of the support"
    )]
    SolverInfeasible {
        /// clarabel's status.
        status: String,
        /// How far the total ZMP is inside the hull less the margin \[m\].
        inside_by: f64,
        /// `|F_tan| / Fz` of the total.
        friction_ratio: f64,
    },
    /// The conic solver stopped without a solution (iteration limit, numerical error, lack
    /// of progress).
    #[error(
        "the conic solver stopped without a split: {status} after {iterations} iterations (numerical trouble)"
    )]
    SolverFailed {
        /// clarabel's status.
        status: String,
        /// Its iterations.
        iterations: u32,
    },
    /// The solver's answer, made exact, still breaks a constraint beyond rounding.
    #[error(
        "the split's {foot} foot breaks its {constraint} constraint by {violation:.3e} (solver inaccuracy)"
    )]
    Inaccurate {
        /// The foot.
        foot: FootRole,
        /// Which constraint: `"centre of pressure"`, `"friction"` or `"normal force"`.
        constraint: &'static str,
        /// By how much (m for the centre of pressure, N otherwise).
        violation: f64,
    },
    /// clarabel refused the problem's set-up (a bug: the problem is built here).
    #[error("the conic solver refused the split problem: {0}")]
    Setup(String),
}
