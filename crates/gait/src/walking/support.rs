//! The double supports' ZMP inside the support hull: the transfer path of a double support is
//! the straight line between its ends plus its correction times the bump
//! `16 s^2 (1 - s)^2` (s the phase's fraction), so each point of it is affine in the
//! correction, and keeping it inside an edge of the hull of both soles is a linear bound on
//! the correction. The solver holds a path that left the hull on the bound of the edge it
//! crossed (an active set: one equality row per double support and edge, added to the
//! residual), then solves again.

use super::phases::{CORRECTION_DIM, PhaseZmp, WalkPhaseDef};
use crate::double_support::WORKING_MARGIN;
use crate::polygon::{self, HalfPlane, HullTolerance};
use crate::sampling::stance_polygon;

/// How far inside the hull's edge (less the margin) a held path stays \[m\]: the wrench
/// split needs the total ZMP inside by more than its own working margin (1e-8 m).
const HOLD_INSIDE: f64 = 1e-7;

/// A double support's path held inside one edge of the support hull at its tightest point:
/// `coefficients . c = rhs`, `c` the phase's correction (unknowns `first`, `first + 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HeldPoint {
    /// Index of the correction's first unknown.
    pub(crate) first: usize,
    /// The edge's outward normal: the row's coefficients on `(cx, cy)`.
    pub(crate) coefficients: [f64; 2],
    /// Its right-hand side: the largest `n . c` that keeps every checked point of the path
    /// inside the edge.
    pub(crate) rhs: f64,
}

impl HeldPoint {
    /// The constraint's residual at `unknowns`.
    pub(crate) fn residual(&self, unknowns: &[f64]) -> f64 {
        self.coefficients[0] * unknowns[self.first] + self.coefficients[1] * unknowns[self.first + 1]
            - self.rhs
    }
    /// Whether `other` holds the same path on the same edge.
    pub(crate) fn same_edge(&self, other: &HeldPoint) -> bool {
        self.first == other.first && self.coefficients == other.coefficients
    }
}

/// The bump of a transfer path at fraction `s`.
fn bump(s: f64) -> f64 {
    16.0 * s * s * (1.0 - s) * (1.0 - s)
}

/// The support hull of a double support in its frame, as the wrench split builds it: the
/// convex hull of both sole polygons, each less `margin` and the split's working margin; as
/// half-planes.
fn hull_planes(phase: &WalkPhaseDef, sole_polygon: &[[f64; 2]], margin: f64) -> Vec<HalfPlane> {
    let stance = phase.planned.stance;
    let other = stance.other();
    let other_pose = phase.other_sole();
    let inset = |foot| polygon::inset(&stance_polygon(sole_polygon, foot), margin + WORKING_MARGIN);
    let mut corners = inset(stance);
    corners.extend(inset(other).iter().map(|&v| other_pose.to_world(v)));
    polygon::half_planes(&polygon::convex_hull(&corners, HullTolerance::EXACT))
}

/// For each double support whose path leaves the hull (less `margin`) at a sampled instant
/// (every `period`), the edge it crosses most, held at its tightest bound over the samples:
/// `n . c <= min_s (offset - n . straight(s)) / beta(s)` (only the samples where the bump
/// can move the path count; a straight part outside the hull is the single supports'
/// ZMP's doing and no correction can mend it).
pub(crate) fn violated_points(
    phases: &[WalkPhaseDef],
    zmp: &[PhaseZmp],
    unknowns: &[f64],
    first_correction: usize,
    sole_polygon: &[[f64; 2]],
    margin: f64,
    period: f64,
) -> Vec<HeldPoint> {
    let mut held = Vec::new();
    for (phase, path) in phases.iter().zip(zmp) {
        let (Some(k), PhaseZmp::Transfer { from, to, .. }) = (phase.double_index, path) else { continue };
        let first = first_correction + CORRECTION_DIM * k;
        let c = [unknowns[first], unknowns[first + 1]];
        let planes = hull_planes(phase, sole_polygon, margin);
        let n_samples = (phase.planned.duration / period).round().max(2.0) as usize;
        let straight_at = |s: f64| {
            let h = s * s * (3.0 - 2.0 * s);
            [from[0] + (to[0] - from[0]) * h, from[1] + (to[1] - from[1]) * h]
        };
        // The edge crossed most.
        let mut worst: Option<(f64, &HalfPlane)> = None;
        for i in 1..n_samples {
            let s = i as f64 / n_samples as f64;
            let (line, beta) = (straight_at(s), bump(s));
            let point = [line[0] + beta * c[0], line[1] + beta * c[1]];
            for plane in &planes {
                // Inside by less than half the hold: left it (a held path sits at the hold).
                let depth = plane.depth(point) - 0.5 * HOLD_INSIDE;
                if depth < 0.0 && worst.is_none_or(|(d, _)| depth < d) {
                    worst = Some((depth, plane));
                }
            }
        }
        let Some((_, plane)) = worst else { continue };
        let n = plane.normal;
        let rhs = (1..n_samples)
            .filter_map(|i| {
                let s = i as f64 / n_samples as f64;
                let (line, beta) = (straight_at(s), bump(s));
                let room = plane.offset - HOLD_INSIDE - (n[0] * line[0] + n[1] * line[1]);
                (beta > 1e-3 && room > 0.0).then(|| room / beta)
            })
            .fold(f64::INFINITY, f64::min);
        if rhs.is_finite() {
            held.push(HeldPoint { first, coefficients: n, rhs });
        }
    }
    held
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Contact, PlannedPhase};
    use crate::result::{GroundPose, PhaseSupport, Stance};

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
        assert!(violated_points(&[phase], &[zmp], &u, 0, &polygon, 0.0, 1e-3).is_empty());
    }

    #[test]
    fn a_path_out_of_the_hull_is_held_on_the_edge_it_crosses() {
        // Pushed 0.1 m to the left at mid-phase, the path leaves the hull through its left
        // edge. The held row, met by the least-norm correction, keeps the whole path inside
        // the hull (checked at 99 instants against the hull's own half-planes).
        let polygon = Contact::default().sole_polygon;
        let (phase, zmp, u) = transfer([0.0, 0.1]);
        let held = violated_points(std::slice::from_ref(&phase), &[zmp], &u, 0, &polygon, 0.0, 1e-3);
        assert_eq!(held.len(), 1);
        let row = held[0];
        assert!(row.residual(&u) > 0.0, "the pushed path breaks the row: {row:?}");
        // The least-norm correction meeting the row, and its path: inside to rounding.
        let k = row.coefficients;
        let scale = row.rhs / (k[0] * k[0] + k[1] * k[1]);
        let c = [k[0] * scale, k[1] * scale];
        assert!(row.residual(&c).abs() < 1e-15);
        let (phase, zmp, u) = transfer(c);
        assert!(violated_points(std::slice::from_ref(&phase), &[zmp], &u, 0, &polygon, 0.0, 1e-3).is_empty());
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
