//! One foot's contact constraints on its wrench (at its sole origin, in its sole axes): the
//! centre of pressure in the polygon less the margin, Fz >= 0, and the friction cone; as the
//! rows the conic solver takes, as an exact check, and as the exact repair of a nearly
//! feasible wrench.

use super::error::{FootRole, SplitError};
use super::planar::zmp_of;
use crate::polygon::{self, HalfPlane};
use crate::problem::Contact;
use crate::result::{GroundPose, Stance, Wrench};
use crate::sampling::stance_polygon;

/// The margin the solver keeps beyond the caller's \[m\]: the solver meets its constraints to
/// a residual of about 1e-10 of the load, so it works on polygons this much smaller, and the
/// exactly repaired split then meets the caller's margin to rounding. A total ZMP must be
/// inside the support hull by this much more than the margin.
pub const WORKING_MARGIN: f64 = 1e-8;

/// The friction coefficient the solver works with, as a fraction of the caller's (for the
/// same reason as [`WORKING_MARGIN`]).
pub const WORKING_FRICTION_FACTOR: f64 = 1.0 - 1e-8;

/// The rounding allowed on the exact checks: \[m\] on the centre of pressure, relative to Fz
/// on friction.
const ROUNDING: f64 = 1e-12;

/// A foot on the ground: where its sole stands and its support polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct SupportFoot {
    /// The sole's pose in the reference frame (flat on z = 0).
    pub pose: GroundPose,
    /// The support polygon in the sole's own frame (x forward), counter-clockwise \[m\].
    pub polygon: Vec<[f64; 2]>,
}

impl SupportFoot {
    /// The `stance` sole of a gait's [`Contact`] at `pose` (the right sole's polygon is the
    /// mirror image of the left one, as [`crate::sampling::stance_polygon`] makes it).
    #[must_use]
    pub fn from_contact(contact: &Contact, stance: Stance, pose: GroundPose) -> SupportFoot {
        SupportFoot { pose, polygon: stance_polygon(&contact.sole_polygon, stance) }
    }
}

/// A foot's constraints, ready for the solver and for exact checks.
#[derive(Clone, Debug)]
pub(crate) struct FootCone {
    /// The polygon less the caller's margin (what the exact check holds the CoP to).
    pub(crate) inset: Vec<[f64; 2]>,
    /// The polygon's edges moved inward by the margin plus [`WORKING_MARGIN`] (the solver's).
    working_edges: Vec<HalfPlane>,
    /// The caller's friction coefficient.
    friction: f64,
}

/// How a wrench breaks a foot's constraint: which one, and by how much.
pub(crate) type Violation = (&'static str, f64);

impl FootCone {
    /// Checks the polygon and the margin.
    pub(crate) fn new(
        polygon: &[[f64; 2]],
        margin: f64,
        friction: f64,
        foot: FootRole,
    ) -> Result<Self, SplitError> {
        let invalid = |reason| SplitError::InvalidPolygon { foot, reason };
        polygon::check_convex(polygon).map_err(invalid)?;
        let working_margin = margin + WORKING_MARGIN;
        let working = polygon::inset(polygon, working_margin);
        if working.len() < 3 || polygon::area(&working) <= 0.0 {
            return Err(invalid(polygon::PolygonError::MarginTooLarge { margin }));
        }
        let working_edges = polygon::half_planes(polygon)
            .into_iter()
            .map(|edge| HalfPlane { offset: edge.offset - working_margin, ..edge })
            .collect();
        Ok(FootCone { inset: polygon::inset(polygon, margin), working_edges, friction })
    }

    /// The linear functionals `g(w) >= 0` of the solver's nonnegative rows on
    /// `[fx, fy, fz, mx, my, mz]`: Fz >= 0, then one per edge, `depth(CoP) Fz >= 0`, i.e.
    /// `offset Fz + n_x My - n_y Mx >= 0` with the CoP `(-My/Fz, Mx/Fz)`.
    pub(crate) fn nonnegative_rows(&self) -> Vec<[f64; 6]> {
        let mut rows = vec![[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]];
        rows.extend(self.working_edges.iter().map(|e| [0.0, 0.0, e.offset, -e.normal[1], e.normal[0], 0.0]));
        rows
    }

    /// The three functionals whose values form the friction cone's second-order cone:
    /// `(mu Fz, Fx, Fy)`, `|(Fx, Fy)| <= mu Fz`.
    pub(crate) fn friction_cone_rows(&self) -> [[f64; 6]; 3] {
        let mu = self.friction * WORKING_FRICTION_FACTOR;
        [[0.0, 0.0, mu, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]]
    }

    /// The exact check of the caller's constraints (to rounding): a wrench with Fz = 0 must
    /// be zero altogether (a foot that does not press transmits nothing).
    pub(crate) fn check(&self, w: &Wrench) -> Result<(), Violation> {
        let fz = w.normal();
        if fz < 0.0 || fz.is_nan() {
            return Err(("normal force", -fz));
        }
        if fz == 0.0 {
            let largest = w.to_array().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            return if largest == 0.0 { Ok(()) } else { Err(("zero normal force, nonzero wrench", largest)) };
        }
        let cop = zmp_of(w).ok_or(("normal force", fz))?;
        let outside = polygon::signed_distance(&self.inset, cop);
        if outside > ROUNDING {
            return Err(("centre of pressure", outside));
        }
        let excess = w.tangential() - self.friction * fz;
        if excess > ROUNDING * fz {
            return Err(("friction", excess));
        }
        Ok(())
    }

    /// The nearest feasible wrench to a nearly feasible one, by parts: zero when it does not
    /// press the ground; otherwise its CoP projected into the polygon less the margin and its
    /// tangential force scaled into the friction cone (Fz and Mz kept).
    pub(crate) fn repair(&self, w: &Wrench) -> Wrench {
        let fz = w.normal();
        let Some(cop) = zmp_of(w) else { return Wrench::default() };
        let [x, y] = polygon::project(&self.inset, cop);
        let tangential = w.tangential();
        let scale = if tangential > self.friction * fz { self.friction * fz / tangential } else { 1.0 };
        Wrench { force: [w.force[0] * scale, w.force[1] * scale, fz], moment: [y * fz, -x * fz, w.moment[2]] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn romeo_left() -> FootCone {
        FootCone::new(&Contact::default().sole_polygon, 0.01, 0.7, FootRole::Leading).unwrap()
    }

    #[test]
    fn the_rows_are_the_constraints() {
        let cone = romeo_left();
        // CoP (0.05, 0.01), Fz = 100: inside the polygon less 0.01 m, every row positive.
        let w = [1.0, 2.0, 100.0, 1.0, -5.0, 0.3];
        for row in cone.nonnegative_rows() {
            assert!(row.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() > 0.0);
        }
        // CoP at x = 0.125 is within 0.01 m of the front edge (0.13): that edge's row is negative.
        let ahead = [0.0, 0.0, 100.0, 0.0, -12.5, 0.0];
        assert!(
            cone.nonnegative_rows()
                .iter()
                .any(|row| row.iter().zip(ahead).map(|(a, b)| a * b).sum::<f64>() < 0.0)
        );
        let wrench = |a: [f64; 6]| Wrench { force: [a[0], a[1], a[2]], moment: [a[3], a[4], a[5]] };
        assert!(cone.check(&wrench(w)).is_ok());
        assert_eq!(cone.check(&wrench(ahead)).unwrap_err().0, "centre of pressure");
        assert_eq!(cone.check(&wrench([80.0, 0.0, 100.0, 0.0, 0.0, 0.0])).unwrap_err().0, "friction");
        assert!(cone.check(&Wrench::default()).is_ok());
        assert!(cone.check(&wrench([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])).is_err());
    }

    #[test]
    fn the_repair_lands_inside() {
        let cone = romeo_left();
        let bad = Wrench { force: [90.0, 0.0, 100.0], moment: [0.0, -12.5, 0.2] };
        let fixed = cone.repair(&bad);
        assert!(cone.check(&fixed).is_ok(), "{fixed:?}");
        assert_eq!(fixed.normal(), 100.0);
        assert_eq!(cone.repair(&Wrench { force: [1.0, 0.0, -1e-12], moment: [0.0; 3] }), Wrench::default());
    }

    #[test]
    fn a_margin_wider_than_the_sole_is_refused() {
        let refused = FootCone::new(&Contact::default().sole_polygon, 0.04, 0.7, FootRole::Trailing);
        assert!(matches!(refused, Err(SplitError::InvalidPolygon { foot: FootRole::Trailing, .. })));
    }
}
