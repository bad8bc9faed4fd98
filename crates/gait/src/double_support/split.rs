//! The split of a total ground wrench between the two feet of a double support.

use super::cost;
use super::error::{FootRole, SplitError};
use super::foot::{FootCone, SupportFoot, WORKING_FRICTION_FACTOR, WORKING_MARGIN};
use super::planar::{
    wrench_from_array, wrench_from_reference, wrench_to_reference, wrench_to_reference_matrix,
};
use super::qp::{SplitQp, Unsolved};
use crate::polygon::{self, HullTolerance};
use crate::problem::Contact;
use crate::result::{GroundPose, Stance, Wrench};
use clarabel::solver::SolverStatus;

/// The two feet of a double support and their contact: what a [`WrenchSplitter`] is built for.
#[derive(Clone, Debug, PartialEq)]
pub struct DoubleSupport {
    /// The foot about to lift.
    pub trailing: SupportFoot,
    /// The foot that has landed.
    pub leading: SupportFoot,
    /// Margin each foot's CoP keeps from its polygon's edges \[m\].
    pub margin: f64,
    /// Friction coefficient mu of both feet.
    pub friction: f64,
}

impl DoubleSupport {
    /// The double support of a gait's [`Contact`]: the `trailing` sole at `trailing_pose`,
    /// the other sole at `leading_pose` (poses in the reference frame).
    #[must_use]
    pub fn from_contact(
        contact: &Contact,
        trailing: Stance,
        trailing_pose: GroundPose,
        leading_pose: GroundPose,
    ) -> DoubleSupport {
        DoubleSupport {
            trailing: SupportFoot::from_contact(contact, trailing, trailing_pose),
            leading: SupportFoot::from_contact(contact, trailing.other(), leading_pose),
            margin: contact.zmp_margin,
            friction: contact.friction,
        }
    }
}

/// Each foot's ground wrench, at its own sole origin in its own sole axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SplitWrenches {
    /// The trailing foot's.
    pub trailing: Wrench,
    /// The leading foot's.
    pub leading: Wrench,
}

impl SplitWrenches {
    /// The wrench of one foot.
    #[must_use]
    pub fn of(&self, foot: FootRole) -> &Wrench {
        match foot {
            FootRole::Trailing => &self.trailing,
            FootRole::Leading => &self.leading,
        }
    }
}

/// Splits total ground wrenches between two feet standing still: built once for the feet
/// (polygons checked, the conic program set up), then [`WrenchSplitter::split`] per sample.
///
/// The split meets, for each foot: CoP in its polygon less the margin, Fz >= 0, `|(Fx, Fy)|
/// <= mu Fz`; the two wrenches sum to the total (to rounding: the leading foot's is the total
/// minus the trailing foot's); and among the splits that do, it is the one closest to the
/// share ([`super::cost`]).
pub struct WrenchSplitter {
    trailing_pose: GroundPose,
    leading_pose: GroundPose,
    trailing: FootCone,
    leading: FootCone,
    /// The convex hull of both polygons less the margin plus [`WORKING_MARGIN`], in the
    /// reference frame.
    hull: Vec<[f64; 2]>,
    margin: f64,
    friction: f64,
    qp: SplitQp,
}

impl std::fmt::Debug for WrenchSplitter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WrenchSplitter")
            .field("trailing_pose", &self.trailing_pose)
            .field("leading_pose", &self.leading_pose)
            .field("hull", &self.hull)
            .field("margin", &self.margin)
            .field("friction", &self.friction)
            .finish_non_exhaustive()
    }
}

/// `what` must be finite and at least `min`.
fn finite_at_least(
    what: &'static str,
    value: f64,
    min: f64,
    expected: &'static str,
) -> Result<(), SplitError> {
    if value.is_finite() && value >= min {
        Ok(())
    } else {
        Err(SplitError::InvalidInput { what, value, expected })
    }
}

fn finite_pose(what: &'static str, pose: &GroundPose) -> Result<(), SplitError> {
    for value in [pose.x, pose.y, pose.yaw] {
        finite_at_least(what, value, f64::NEG_INFINITY, "finite")?;
    }
    Ok(())
}

fn scaled(w: &Wrench, factor: f64) -> Wrench {
    wrench_from_array(w.to_array().map(|x| x * factor))
}

fn difference(a: &Wrench, b: &Wrench) -> Wrench {
    let (a, b) = (a.to_array(), b.to_array());
    wrench_from_array(std::array::from_fn(|k| a[k] - b[k]))
}

impl WrenchSplitter {
    /// Checks the feet (convex counter-clockwise polygons that the margin leaves room in, a
    /// margin >= 0, mu > 0, finite poses) and sets the conic program up.
    pub fn new(feet: &DoubleSupport) -> Result<WrenchSplitter, SplitError> {
        finite_at_least("margin", feet.margin, 0.0, "a finite number >= 0 [m]")?;
        if !(feet.friction.is_finite() && feet.friction > 0.0) {
            return Err(SplitError::InvalidInput {
                what: "friction",
                value: feet.friction,
                expected: "a finite number > 0",
            });
        }
        finite_pose("trailing sole pose", &feet.trailing.pose)?;
        finite_pose("leading sole pose", &feet.leading.pose)?;
        let cone = |foot: &SupportFoot, role| FootCone::new(&foot.polygon, feet.margin, feet.friction, role);
        let trailing = cone(&feet.trailing, FootRole::Trailing)?;
        let leading = cone(&feet.leading, FootRole::Leading)?;
        let mut corners = Vec::new();
        for foot in [&feet.trailing, &feet.leading] {
            let working = polygon::inset(&foot.polygon, feet.margin + WORKING_MARGIN);
            corners.extend(working.iter().map(|&p| foot.pose.to_world(p)));
        }
        let g = wrench_to_reference_matrix(&feet.leading.pose.relative(&feet.trailing.pose));
        Ok(WrenchSplitter {
            trailing_pose: feet.trailing.pose,
            leading_pose: feet.leading.pose,
            qp: SplitQp::new(&trailing, &leading, &g)?,
            trailing,
            leading,
            hull: polygon::convex_hull(&corners, HullTolerance::EXACT),
            margin: feet.margin,
            friction: feet.friction,
        })
    }

    /// The convex hull of both support polygons less the margin (and [`WORKING_MARGIN`]), in
    /// the reference frame, counter-clockwise: where the total ZMP must be.
    #[must_use]
    pub fn support_hull(&self) -> &[[f64; 2]] {
        &self.hull
    }

    /// Splits `total` (the ground wrench on the robot about the reference frame's origin, in
    /// its axes) between the feet, the trailing foot's share of the vertical load being
    /// `share` (1 at the start of the double support, 0 at lift-off).
    ///
    /// A share of exactly 0 (or 1) puts the whole total on the leading (trailing) foot and
    /// exactly zero on the other, or fails with [`SplitError::LoneFootOutside`]. Otherwise the
    /// split is the least-squares one of [`super::cost`]: the proportional split itself when
    /// it is feasible (both CoPs at the total ZMP), else the solution of the conic program,
    /// made exact (the lighter foot's wrench projected onto its constraints, the heavier one
    /// taking the rest) and checked.
    pub fn split(&mut self, total: &Wrench, share: f64) -> Result<SplitWrenches, SplitError> {
        if !(0.0..=1.0).contains(&share) {
            return Err(SplitError::InvalidInput {
                what: "share",
                value: share,
                expected: "a number in [0, 1]",
            });
        }
        for value in total.to_array() {
            finite_at_least("total wrench component", value, f64::NEG_INFINITY, "finite")?;
        }
        let fz = total.normal();
        if fz <= 0.0 {
            return Err(SplitError::NoNormalForce { fz });
        }
        let zmp = [-total.moment[1] / fz, total.moment[0] / fz];
        let outside = polygon::signed_distance(&self.hull, zmp);
        if outside > 0.0 {
            return Err(SplitError::ZmpOutsideSupport {
                zmp,
                outside_by: outside,
                margin: self.margin + WORKING_MARGIN,
            });
        }
        let friction = self.friction * WORKING_FRICTION_FACTOR;
        if total.tangential() > friction * fz {
            return Err(SplitError::FrictionExceeded { tangential: total.tangential(), fz, friction });
        }
        let at_trailing = wrench_from_reference(&self.trailing_pose, total);
        let at_leading = wrench_from_reference(&self.leading_pose, total);
        let target = SplitWrenches {
            trailing: scaled(&at_trailing, share),
            leading: scaled(&at_leading, 1.0 - share),
        };
        if self.trailing.check(&target.trailing).is_ok() && self.leading.check(&target.leading).is_ok() {
            // The proportional split is feasible: it is the least-squares split (cost 0).
            return Ok(target);
        }
        if share == 0.0 || share == 1.0 {
            let (foot, cone, alone) = if share == 0.0 {
                (FootRole::Leading, &self.leading, &at_leading)
            } else {
                (FootRole::Trailing, &self.trailing, &at_trailing)
            };
            let cop = [-alone.moment[1] / fz, alone.moment[0] / fz];
            let outside_by = polygon::signed_distance(&cone.inset, cop);
            return Err(SplitError::LoneFootOutside { foot, share, zmp, outside_by });
        }
        let (scaled_target, c) =
            (scaled(&target.trailing, 1.0 / fz).to_array(), scaled(&at_leading, 1.0 / fz).to_array());
        let trailing = match self.qp.solve(&scaled_target, &c) {
            Ok(v) => scaled(&wrench_from_array(v), fz),
            Err(Unsolved::Stopped(status, iterations)) => {
                return Err(self.solver_error(status, iterations, -outside, total.tangential() / fz));
            }
            Err(Unsolved::Update(message)) => return Err(SplitError::Setup(message)),
        };
        self.exact(total, trailing)
    }

    /// clarabel's status as the error it means.
    fn solver_error(
        &self,
        status: SolverStatus,
        iterations: u32,
        inside_by: f64,
        friction_ratio: f64,
    ) -> SplitError {
        match status {
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                SplitError::SolverInfeasible { status: format!("{status:?}"), inside_by, friction_ratio }
            }
            // The cost is strictly convex: dual infeasibility (an unbounded program) can only
            // be numerical, like the other stops.
            _ => SplitError::SolverFailed { status: format!("{status:?}"), iterations },
        }
    }

    /// The solver's trailing wrench made exact: the lighter foot's wrench repaired onto its
    /// constraints (a change of the order of the solver's residual), the heavier foot taking
    /// the rest of the total; then both checked exactly.
    fn exact(&self, total: &Wrench, trailing: Wrench) -> Result<SplitWrenches, SplitError> {
        let rest_at = |pose: &GroundPose, other_pose: &GroundPose, other: &Wrench| {
            wrench_from_reference(pose, &difference(total, &wrench_to_reference(other_pose, other)))
        };
        let leading = rest_at(&self.leading_pose, &self.trailing_pose, &trailing);
        let split = if trailing.normal() <= leading.normal() {
            let trailing = self.trailing.repair(&trailing);
            SplitWrenches { trailing, leading: rest_at(&self.leading_pose, &self.trailing_pose, &trailing) }
        } else {
            let leading = self.leading.repair(&leading);
            SplitWrenches { trailing: rest_at(&self.trailing_pose, &self.leading_pose, &leading), leading }
        };
        for (foot, cone) in [(FootRole::Trailing, &self.trailing), (FootRole::Leading, &self.leading)] {
            cone.check(split.of(foot)).map_err(|(constraint, violation)| SplitError::Inaccurate {
                foot,
                constraint,
                violation,
            })?;
        }
        Ok(split)
    }
}

/// The least-squares distance of a split to the proportional one, in the cost's norm (both
/// feet): 0 when the split is the proportional one. For reports and tests.
#[must_use]
pub fn distance_to_share(
    split: &SplitWrenches,
    total_at_trailing: &Wrench,
    total_at_leading: &Wrench,
    share: f64,
) -> f64 {
    let off_trailing = difference(&split.trailing, &scaled(total_at_trailing, share));
    let off_leading = difference(&split.leading, &scaled(total_at_leading, 1.0 - share));
    cost::weighted_norm(&off_trailing).hypot(cost::weighted_norm(&off_leading))
}
