//! Convex support polygons: their checks, the edges as half-planes, the inset by a margin,
//! the signed distance of a point, the projection onto them, and the convex hull of points.
//!
//! Vertices are counter-clockwise; every function here takes a polygon that
//! [`check_convex`] accepted (or the output of [`inset`] / [`convex_hull`]).

/// Why a sole polygon cannot be a support polygon.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a support polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// How many vertices it has.
        count: usize,
    },
    /// A vertex is NaN or infinite.
    #[error("vertex {index} = {vertex:?} is not finite")]
    NonFinite {
        /// The vertex's index.
        index: usize,
        /// Its coordinates.
        vertex: [f64; 2],
    },
    /// The polygon turns right (or not at all) at a vertex, or winds more than once: it is not
    /// a strictly convex counter-clockwise polygon.
    #[error("the polygon is not strictly convex and counter-clockwise at vertex {index} = {vertex:?}")]
    NotConvexCounterClockwise {
        /// The first offending vertex.
        index: usize,
        /// Its coordinates.
        vertex: [f64; 2],
    },
    /// The margin leaves no area inside the polygon.
    #[error(
        "a margin of {margin} m leaves no support inside the polygon (it is narrower than twice the margin)"
    )]
    MarginTooLarge {
        /// The margin \[m\].
        margin: f64,
    },
}

/// `(b - a) x (c - a)`: positive when `a, b, c` turn left.
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Accepts a strictly convex, counter-clockwise, simple polygon (every turn to the left,
/// winding once).
pub fn check_convex(vertices: &[[f64; 2]]) -> Result<(), PolygonError> {
    let n = vertices.len();
    if n < 3 {
        return Err(PolygonError::TooFewVertices { count: n });
    }
    if let Some(index) = vertices.iter().position(|v| !(v[0].is_finite() && v[1].is_finite())) {
        return Err(PolygonError::NonFinite { index, vertex: vertices[index] });
    }
    let mut turning = 0.0;
    for i in 0..n {
        let (prev, here, next) = (vertices[(i + n - 1) % n], vertices[i], vertices[(i + 1) % n]);
        let turn = cross(prev, here, next);
        if turn <= 0.0 {
            return Err(PolygonError::NotConvexCounterClockwise { index: i, vertex: here });
        }
        let (e0, e1) = ([here[0] - prev[0], here[1] - prev[1]], [next[0] - here[0], next[1] - here[1]]);
        turning += turn.atan2(e0[0] * e1[0] + e0[1] * e1[1]);
    }
    // Left turns only, but a star (a pentagram) winds twice: the exterior angles of a simple
    // convex polygon add up to exactly one turn.
    if (turning - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(PolygonError::NotConvexCounterClockwise { index: 0, vertex: vertices[0] });
    }
    Ok(())
}

/// An edge's line as the half-plane `normal . p <= offset` (unit outward normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// Unit outward normal.
    pub normal: [f64; 2],
    /// `normal . p` on the edge.
    pub offset: f64,
}

impl HalfPlane {
    /// How far `p` is inside (positive) or outside (negative) the edge's line.
    pub fn depth(&self, p: [f64; 2]) -> f64 {
        self.offset - (self.normal[0] * p[0] + self.normal[1] * p[1])
    }
}

/// The half-planes of the edges, edge `k` from vertex `k` to vertex `k + 1`.
pub fn half_planes(vertices: &[[f64; 2]]) -> Vec<HalfPlane> {
    let n = vertices.len();
    (0..n)
        .map(|k| {
            let (a, b) = (vertices[k], vertices[(k + 1) % n]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let length = ex.hypot(ey);
            let normal = [ey / length, -ex / length];
            HalfPlane { normal, offset: normal[0] * a[0] + normal[1] * a[1] }
        })
        .collect()
}

/// The points of the polygon at least `margin` from every edge's line: the polygon clipped by
/// each edge moved inward by `margin` (for a convex polygon, the points at least `margin`
/// inside its boundary). Empty when the margin swallows it.
pub fn inset(vertices: &[[f64; 2]], margin: f64) -> Vec<[f64; 2]> {
    let mut clipped = vertices.to_vec();
    for plane in half_planes(vertices) {
        let moved = HalfPlane { offset: plane.offset - margin, ..plane };
        clipped = clip(&clipped, &moved);
        if clipped.is_empty() {
            break;
        }
    }
    clipped
}

/// Sutherland-Hodgman: the part of a convex polygon inside one half-plane.
fn clip(vertices: &[[f64; 2]], plane: &HalfPlane) -> Vec<[f64; 2]> {
    let n = vertices.len();
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        let (da, db) = (plane.depth(a), plane.depth(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

/// Signed area (positive counter-clockwise) \[m^2\].
pub fn area(vertices: &[[f64; 2]]) -> f64 {
    let n = vertices.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
}

/// Distance from `p` to the segment `a b`, and the closest point.
fn closest_on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> (f64, [f64; 2]) {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let length2 = ex * ex + ey * ey;
    let t = if length2 > 0.0 {
        (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = [a[0] + t * ex, a[1] + t * ey];
    ((p[0] - c[0]).hypot(p[1] - c[1]), c)
}

/// The point of the polygon's boundary closest to `p`, and its distance.
fn closest_on_boundary(vertices: &[[f64; 2]], p: [f64; 2]) -> (f64, [f64; 2]) {
    let n = vertices.len();
    (0..n)
        .map(|k| closest_on_segment(vertices[k], vertices[(k + 1) % n], p))
        .fold((f64::INFINITY, p), |best, c| if c.0 < best.0 { c } else { best })
}

/// True when `p` is inside the convex polygon or on its boundary.
fn contains(vertices: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = vertices.len();
    (0..n).all(|k| cross(vertices[k], vertices[(k + 1) % n], p) >= 0.0)
}

/// Distance from `p` to the convex polygon, positive outside, negative inside (minus the
/// distance to the boundary) \[m\]. Infinite for an empty polygon.
pub fn signed_distance(vertices: &[[f64; 2]], p: [f64; 2]) -> f64 {
    if vertices.is_empty() {
        return f64::INFINITY;
    }
    let (distance, _) = closest_on_boundary(vertices, p);
    if contains(vertices, p) { -distance } else { distance }
}

/// The point of the convex polygon closest to `p` (`p` itself when inside).
pub fn project(vertices: &[[f64; 2]], p: [f64; 2]) -> [f64; 2] {
    if contains(vertices, p) { p } else { closest_on_boundary(vertices, p).1 }
}

/// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's
/// monotone chain).
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * sorted.len());
    for pass in [false, true] {
        let start = hull.len();
        let chain: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass { Box::new(sorted.iter().rev()) } else { Box::new(sorted.iter()) };
        for &p in chain {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        // The chain's last point starts the next one.
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    #[test]
    fn convexity_is_checked() {
        assert!(check_convex(&SQUARE).is_ok());
        let clockwise: Vec<_> = SQUARE.iter().rev().copied().collect();
        assert!(matches!(check_convex(&clockwise), Err(PolygonError::NotConvexCounterClockwise { .. })));
        let dented = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.2], [1.0, 1.0], [0.0, 1.0]];
        assert!(matches!(
            check_convex(&dented),
            Err(PolygonError::NotConvexCounterClockwise { index: 2, .. })
        ));
        assert!(matches!(check_convex(&SQUARE[..2]), Err(PolygonError::TooFewVertices { count: 2 })));
        let star: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = f64::from(2 * k) * std::f64::consts::TAU / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert!(check_convex(&star).is_err(), "a pentagram turns left everywhere but winds twice");
    }

    #[test]
    fn the_inset_keeps_the_points_a_margin_inside() {
        let inner = inset(&SQUARE, 0.1);
        assert!((area(&inner) - 0.64).abs() < 1e-12);
        assert!((signed_distance(&inner, [0.5, 0.5]) + 0.4).abs() < 1e-12);
        assert!(inset(&SQUARE, 0.6).is_empty());
    }

    #[test]
    fn distances_and_projections() {
        assert!((signed_distance(&SQUARE, [2.0, 0.5]) - 1.0).abs() < 1e-15);
        assert!((signed_distance(&SQUARE, [2.0, 2.0]) - 2f64.sqrt()).abs() < 1e-15);
        assert!((signed_distance(&SQUARE, [0.25, 0.5]) + 0.25).abs() < 1e-15);
        assert_eq!(project(&SQUARE, [2.0, 0.5]), [1.0, 0.5]);
        assert_eq!(project(&SQUARE, [0.3, 0.4]), [0.3, 0.4]);
        assert_eq!(project(&SQUARE, [-1.0, -1.0]), [0.0, 0.0]);
    }

    #[test]
    fn the_hull_is_counter_clockwise_without_inner_points() {
        let points = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]];
        let hull = convex_hull(&points);
        assert_eq!(hull.len(), 4);
        assert!(check_convex(&hull).is_ok());
        assert!((area(&hull) - 4.0).abs() < 1e-15);
    }
}
