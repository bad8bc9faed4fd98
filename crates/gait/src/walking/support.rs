//! The double supports' ZMP inside the support hull: the transfer path of a double support is
//! the straight line between its ends plus its correction times the bump
//! `16 s^2 (1 - s)^2` (s the phase's fraction), so each point of it is affine in the
//! correction, and keeping a point inside the hull of both soles is a linear constraint. The
//! solver holds a violated point on the edge it crossed (an active set: equality rows added
//! to the residual), then solves again.

use super::phases::{CORRECTION_DIM, PhaseZmp, WalkPhaseDef, in_frame, slot};
use crate::polygon::{self, HalfPlane, HullTolerance};
use crate::result::GroundPose;
use crate::sampling::stance_polygon;

/// How far inside the hull's edge (less the margin) a held point is put \[m\]: the wrench
/// split needs the total ZMP inside by more than its own working margin (1e-8 m), and the
/// path between the checked points bulges by less than this.
const HOLD_INSIDE: f64 = 1e-5;

/// The fractions of a double support at which its path is checked.
const CHECKED: usize = 19;

/// A point of a double support's path held on one edge of the support hull:
/// `normal . beta c = rhs`, `c` the phase's correction (unknowns `first`, `first + 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HeldPoint {
    /// Index of the correction's first unknown.
    pub(crate) first: usize,
    /// `beta(s) normal`: the row's coefficients on `(cx, cy)`.
    pub(crate) coefficients: [f64; 2],
    /// Its right-hand side.
    pub(crate) rhs: f64,
}

impl HeldPoint {
    /// The constraint's residual at `unknowns`.
    pub(crate) fn residual(&self, unknowns: &[f64]) -> f64 {
        self.coefficients[0] * unknowns[self.first] + self.coefficients[1] * unknowns[self.first + 1]
            - self.rhs
    }
}

/// The bump of a transfer path at fraction `s`.
fn bump(s: f64) -> f64 {
    16.0 * s * s * (1.0 - s) * (1.0 - s)
}

/// The support hull of a double support, in its frame, as half-planes less `margin`.
fn hull_planes(phase: &WalkPhaseDef, sole_polygon: &[[f64; 2]], margin: f64) -> Vec<HalfPlane> {
    let stance = phase.planned.stance;
    let other = stance.other();
    let other_world = phase.planned.soles[slot(other)];
    let local = in_frame(&phase.frame, [other_world.x, other_world.y]);
    let other_pose = GroundPose { x: local[0], y: local[1], yaw: other_world.yaw - phase.frame.yaw };
    let mut corners = stance_polygon(sole_polygon, stance);
    corners.extend(stance_polygon(sole_polygon, other).iter().map(|&v| other_pose.to_world(v)));
    let hull = polygon::convex_hull(&corners, HullTolerance::EXACT);
    polygon::half_planes(&hull).into_iter().map(|h| HalfPlane { offset: h.offset - margin, ..h }).collect()
}

/// For each double support whose path leaves the hull (less `margin`) at a checked point,
/// the worst such point held on the edge it crosses most.
pub(crate) fn violated_points(
    phases: &[WalkPhaseDef],
    zmp: &[PhaseZmp],
    unknowns: &[f64],
    first_correction: usize,
    sole_polygon: &[[f64; 2]],
    margin: f64,
) -> Vec<HeldPoint> {
    let mut held = Vec::new();
    for (phase, path) in phases.iter().zip(zmp) {
        let (Some(k), PhaseZmp::Transfer { from, to, .. }) = (phase.double_index, path) else { continue };
        let first = first_correction + CORRECTION_DIM * k;
        let c = [unknowns[first], unknowns[first + 1]];
        let planes = hull_planes(phase, sole_polygon, margin);
        let mut worst: Option<(f64, HeldPoint)> = None;
        for i in 1..=CHECKED {
            let s = i as f64 / (CHECKED + 1) as f64;
            let h = s * s * (3.0 - 2.0 * s);
            let beta = bump(s);
            let straight = [from[0] + (to[0] - from[0]) * h, from[1] + (to[1] - from[1]) * h];
            let point = [straight[0] + beta * c[0], straight[1] + beta * c[1]];
            for plane in &planes {
                let depth = plane.depth(point);
                if depth < 0.0 && worst.is_none_or(|(d, _)| depth < d) {
                    let n = plane.normal;
                    let rhs = plane.offset - HOLD_INSIDE - (n[0] * straight[0] + n[1] * straight[1]);
                    let row = HeldPoint { first, coefficients: [beta * n[0], beta * n[1]], rhs };
                    worst = Some((depth, row));
                }
            }
        }
        held.extend(worst.map(|(_, row)| row));
    }
    held
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Contact, PlannedPhase};
    use crate::result::{PhaseSupport, Stance};

    /// A double support rooted at the left sole, the right sole 0.3 m behind and 0.15 m to
    /// the right; its ZMP goes from the right ankle to the left one, its correction `c`.
    fn transfer(c: [f64; 2]) -> (WalkPhaseDef, PhaseZmp, Vec<f64>) {
        let left = GroundPose::default();
        let right = GroundPose { x: -0.3, y: -0.15, yaw: 0.0 };
        let planned = PlannedPhase {
            support: PhaseSupport::Double,
            footstep: Some(0),
            duration: 0.2,
            stance: Stance::Left,
            soles: [left, right],
        };
        let phase = WalkPhaseDef {
            planned,
            frame: left,
            step: None,
            double_index: Some(0),
            segments: 1,
            com_height: 0.65,
        };
        let (from, to) = ([-0.3, -0.15], [0.0, 0.0]);
        let mid = [0.5 * (from[0] + to[0]) + c[0], 0.5 * (from[1] + to[1]) + c[1]];
        (phase, PhaseZmp::Transfer { from, mid, to }, c.to_vec())
    }

    #[test]
    fn a_path_inside_the_hull_holds_nothing() {
        let (phase, zmp, u) = transfer([0.0, 0.0]);
        let polygon = Contact::default().sole_polygon;
        assert!(violated_points(&[phase], &[zmp], &u, 0, &polygon, 0.0).is_empty());
    }

    #[test]
    fn a_path_out_of_the_hull_is_held_on_the_edge_it_crosses() {
        // Pushed 0.1 m to the left at mid-phase, the path leaves the hull through its left
        // edge. The held row, met by a correction, puts that point HOLD_INSIDE inside the
        // edge (checked against the hull's own half-planes), and the same row is what the
        // unknowns' residual reads.
        let polygon = Contact::default().sole_polygon;
        let (phase, zmp, u) = transfer([0.0, 0.1]);
        let held = violated_points(std::slice::from_ref(&phase), &[zmp], &u, 0, &polygon, 0.0);
        assert_eq!(held.len(), 1);
        let row = held[0];
        assert!(row.residual(&u) > 0.0, "the pushed path breaks the row: {row:?}");
        // The least-norm correction meeting the row, and its path: inside to rounding.
        let k = row.coefficients;
        let scale = row.rhs / (k[0] * k[0] + k[1] * k[1]);
        let c = [k[0] * scale, k[1] * scale];
        assert!(row.residual(&c).abs() < 1e-15);
        let (phase, zmp, u) = transfer(c);
        assert!(violated_points(std::slice::from_ref(&phase), &[zmp], &u, 0, &polygon, 0.0).is_empty());
        let planes = hull_planes(&phase, &polygon, 0.0);
        let PhaseZmp::Transfer { from, to, .. } = zmp else { unreachable!() };
        let worst = (1..100)
            .map(|i| {
                let s = f64::from(i) / 100.0;
                let h = s * s * (3.0 - 2.0 * s);
                let p = [
                    from[0] + (to[0] - from[0]) * h + bump(s) * c[0],
                    from[1] + (to[1] - from[1]) * h + bump(s) * c[1],
                ];
                planes.iter().map(|pl| pl.depth(p)).fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(worst > 0.0, "the held path is inside the hull everywhere: worst depth {worst}");
    }
}
