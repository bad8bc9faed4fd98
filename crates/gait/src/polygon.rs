//! Convex polygons on `[f64; 2]` points, one function per concept, for every part of the
//! crate that needs them (the sole polygon's checks, the footprint from collision shapes, the
//! spec's ZMP reach, the feasibility margins, the double-support split): their checks, the
//! edges as half-planes, the inset by a margin, the area and centroid, the distances of a
//! point, the projection onto them, and the convex hull of points.
//!
//! Vertices are counter-clockwise; every function here takes a convex polygon (one that
//! [`check_convex`] or `problem::polygon_defect` accepted, or the output of [`inset`] /
//! [`convex_hull`]).
//!
//! Three distances of a point live here because callers rely on each one's numbers:
//! [`edge_line_depth`] (the smallest distance to an edge's *line*, positive inside),
//! [`depth_or_gap`] (that inside, minus the farthest violated edge's *segment* distance
//! outside) and [`signed_distance`] (the true Euclidean distance to the polygon, positive
//! outside). They agree inside a convex polygon up to rounding and differ outside.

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
pub fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The index of the first vertex with a NaN or infinite coordinate.
pub fn first_non_finite(vertices: &[[f64; 2]]) -> Option<usize> {
    vertices.iter().position(|v| !(v[0].is_finite() && v[1].is_finite()))
}

/// How much the boundary turns left at vertex `i` (the cross product of the edges into and
/// out of it): positive for a strictly convex counter-clockwise corner, zero for three
/// vertices in line.
pub fn turn_at(vertices: &[[f64; 2]], i: usize) -> f64 {
    let n = vertices.len();
    cross(vertices[(i + n - 1) % n], vertices[i], vertices[(i + 1) % n])
}

/// Accepts a strictly convex, counter-clockwise, simple polygon (every turn to the left,
/// winding once).
pub fn check_convex(vertices: &[[f64; 2]]) -> Result<(), PolygonError> {
    let n = vertices.len();
    if n < 3 {
        return Err(PolygonError::TooFewVertices { count: n });
    }
    if let Some(index) = first_non_finite(vertices) {
        return Err(PolygonError::NonFinite { index, vertex: vertices[index] });
    }
    let mut turning = 0.0;
    for i in 0..n {
        let (prev, here, next) = (vertices[(i + n - 1) % n], vertices[i], vertices[(i + 1) % n]);
        let turn = turn_at(vertices, i);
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

/// How close two hull input points may be and still count as one, and how little a turn may
/// be and still count as a corner: zero for exact input (the double-support corners),
/// [`HullTolerance::FOOTPRINT`] for the points sampled on collision shapes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullTolerance {
    /// Points nearer than this in both coordinates are one point \[m\] (equal points always are).
    pub same_point: f64,
    /// Turns (see [`cross`]) at or below this are not corners \[m^2\].
    pub collinear: f64,
}

impl HullTolerance {
    /// Only equal points are one, only left turns are corners.
    pub const EXACT: Self = Self { same_point: 0.0, collinear: 0.0 };
    /// For points sampled on a foot's collision shapes: a nanometre, and the turn of two
    /// micrometre edges.
    pub const FOOTPRINT: Self = Self { same_point: 1e-9, collinear: 1e-12 };
}

/// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's
/// monotone chain); fewer than 3 vertices when the points are collinear.
pub fn convex_hull(points: &[[f64; 2]], tolerance: HullTolerance) -> Vec<[f64; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let near = tolerance.same_point;
    sorted.dedup_by(|a, b| a == b || ((a[0] - b[0]).abs() < near && (a[1] - b[1]).abs() < near));
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * sorted.len());
    for pass in [false, true] {
        let start = hull.len();
        let chain: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass { Box::new(sorted.iter().rev()) } else { Box::new(sorted.iter()) };
        for &p in chain {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= tolerance.collinear
            {
                hull.pop();
            }
            hull.push(p);
        }
        // The chain's last point starts the next one.
        hull.pop();
    }
    hull
}

/// The signed distance from `p` to the line of edge `k` (vertex `k` to `k + 1`), positive on
/// its left (inside a counter-clockwise polygon) \[m\].
fn edge_line_distance(vertices: &[[f64; 2]], k: usize, p: [f64; 2]) -> f64 {
    let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / ex.hypot(ey)
}

/// How deep `p` is inside the convex polygon: the smallest signed distance to an edge's line,
/// positive inside, negative outside \[m\]. Outside it is minus the distance to the farthest
/// violated line, not the Euclidean distance (see [`signed_distance`]): the spec's reach check
/// and the footprint compare it with margins, for which the lines are what matters. Infinite
/// for no vertices.
///
/// Computed from the edge vectors, not from [`HalfPlane::depth`] (the same quantity through a
/// stored normal and offset, rounded differently), so that the numbers it gave its callers
/// before it moved here stay the same.
pub fn edge_line_depth(vertices: &[[f64; 2]], p: [f64; 2]) -> f64 {
    (0..vertices.len()).map(|k| edge_line_distance(vertices, k, p)).fold(f64::INFINITY, f64::min)
}

/// The ZMP margin of the feasibility report: [`edge_line_depth`] when `p` is inside (or on)
/// the convex polygon, else minus the largest distance from `p` to the *segment* of an edge
/// whose line it is outside \[m\]. Past a corner that is the Euclidean distance to the corner;
/// outside one edge's middle it is the distance to that edge. Unlike [`signed_distance`] the
/// sign is positive inside and the inside value is the line distance.
pub fn depth_or_gap(vertices: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let n = vertices.len();
    let depth = edge_line_depth(vertices, p);
    if depth >= 0.0 {
        return depth;
    }
    let gap = (0..n)
        .filter(|&k| edge_line_distance(vertices, k, p) < 0.0)
        .map(|k| closest_on_segment(vertices[k], vertices[(k + 1) % n], p).0)
        .fold(0.0, f64::max);
    -gap
}

/// The centroid (area centre) of a counter-clockwise polygon; the mean of the vertices when it
/// encloses no area.
pub fn centroid(vertices: &[[f64; 2]]) -> [f64; 2] {
    let n = vertices.len();
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (vertices[i], vertices[(i + 1) % n]);
        let c = p[0] * q[1] - q[0] * p[1];
        a += c;
        cx += (p[0] + q[0]) * c;
        cy += (p[1] + q[1]) * c;
    }
    if a.abs() < 1e-15 {
        let s = vertices.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        return [s[0] / n as f64, s[1] / n as f64];
    }
    [cx / (3.0 * a), cy / (3.0 * a)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_1_SQRT_2;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// 3 m by 1 m, centred at (0.5, 0).
    const RECTANGLE: [[f64; 2]; 4] = [[-1.0, -0.5], [2.0, -0.5], [2.0, 0.5], [-1.0, 0.5]];
    /// A house: the 2 m by 1 m rectangle on the ground with a roof to (1, 2); area 2 + 1.
    const PENTAGON: [[f64; 2]; 5] = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 2.0], [0.0, 1.0]];

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-15
    }

    #[test]
    fn convexity_is_checked() {
        assert!(check_convex(&SQUARE).is_ok());
        assert!(check_convex(&RECTANGLE).is_ok());
        assert!(check_convex(&PENTAGON).is_ok());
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
    fn turns_and_non_finite_vertices() {
        // At the pentagon's (2, 1): in along (0, 1), out along (-1, 1): 0 * 1 - 1 * (-1) = 1.
        assert_eq!(turn_at(&PENTAGON, 2), 1.0);
        // At (0, 0): in along (0, -1), out along (2, 0): 0 * 0 - (-1) * 2 = 2.
        assert_eq!(turn_at(&PENTAGON, 0), 2.0);
        assert_eq!(turn_at(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], 1), 0.0);
        assert_eq!(first_non_finite(&PENTAGON), None);
        assert_eq!(first_non_finite(&[[0.0, 0.0], [1.0, f64::NAN], [f64::INFINITY, 0.0]]), Some(1));
    }

    #[test]
    fn areas_and_centroids() {
        assert!(close(area(&RECTANGLE), 3.0));
        assert!(close(area(&PENTAGON), 3.0));
        let clockwise: Vec<_> = PENTAGON.iter().rev().copied().collect();
        assert!(close(area(&clockwise), -3.0));
        let [x, y] = centroid(&RECTANGLE);
        assert!(close(x, 0.5) && close(y, 0.0));
        // The rectangle's centre (1, 1/2) weighs 2, the roof's (1, 4/3) weighs 1: y = 7/9.
        let [x, y] = centroid(&PENTAGON);
        assert!(close(x, 1.0) && (y - 7.0 / 9.0).abs() < 1e-15, "{y}");
        // No area: the mean of the vertices.
        assert_eq!(centroid(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), [1.0, 0.0]);
    }

    #[test]
    fn the_half_planes_are_the_edges_with_outward_normals() {
        let planes = half_planes(&PENTAGON);
        assert_eq!(planes[0], HalfPlane { normal: [0.0, -1.0], offset: 0.0 });
        assert_eq!(planes[1], HalfPlane { normal: [1.0, 0.0], offset: 2.0 });
        // The roof from (2, 1) to (1, 2): x + y <= 3.
        assert!(close(planes[2].normal[0], FRAC_1_SQRT_2) && close(planes[2].normal[1], FRAC_1_SQRT_2));
        assert!((planes[2].offset - 3.0 * FRAC_1_SQRT_2).abs() < 1e-15);
        assert!((planes[2].depth([1.0, 1.0]) - FRAC_1_SQRT_2).abs() < 1e-15);
        assert!((planes[2].depth([2.0, 2.0]) + FRAC_1_SQRT_2).abs() < 1e-15);
    }

    #[test]
    fn the_inset_keeps_the_points_a_margin_inside() {
        let inner = inset(&SQUARE, 0.1);
        assert!((area(&inner) - 0.64).abs() < 1e-12);
        assert!((signed_distance(&inner, [0.5, 0.5]) + 0.4).abs() < 1e-12);
        assert!(inset(&SQUARE, 0.6).is_empty());
        // 2.8 m by 0.8 m.
        assert!((area(&inset(&RECTANGLE, 0.1)) - 2.24).abs() < 1e-12);
        // The house less 0.1: the walls at 0.1 and 1.9, the floor at 0.1, the roof lowered by
        // 0.1 along its normal (its lines x + y = 3 - 0.1 sqrt 2 and y - x = 1 - 0.1 sqrt 2):
        // walls 1.8 wide from 0.1 to 1.1 - 0.1 sqrt 2, under a roof 1.8 wide and 0.9 high.
        let house = inset(&PENTAGON, 0.1);
        assert!(check_convex(&house).is_ok());
        let h = 0.1 * 2f64.sqrt();
        let walls = 1.8 * (1.0 - h);
        let roof = 0.25 * 1.8 * 1.8;
        assert!((area(&house) - (walls + roof)).abs() < 1e-12, "{}", area(&house));
    }

    #[test]
    fn edge_line_depth_is_the_distance_to_the_nearest_edge_line() {
        assert!(close(edge_line_depth(&RECTANGLE, [0.0, 0.0]), 0.5));
        assert!(close(edge_line_depth(&RECTANGLE, [0.0, 0.75]), -0.25));
        // Past the corner (2, 0.5) by (1, 1): one metre outside both lines, not sqrt 2.
        assert!(close(edge_line_depth(&RECTANGLE, [3.0, 1.5]), -1.0));
        // The pentagon's (1, 1) is 1 from the walls and the floor, 1/sqrt 2 from the roof.
        assert!(close(edge_line_depth(&PENTAGON, [1.0, 1.0]), FRAC_1_SQRT_2));
        // Above the apex (1, 2) by 1: 1/sqrt 2 outside both roof lines.
        assert!(close(edge_line_depth(&PENTAGON, [1.0, 3.0]), -FRAC_1_SQRT_2));
        assert_eq!(edge_line_depth(&[], [0.0, 0.0]), f64::INFINITY);
    }

    #[test]
    fn depth_or_gap_is_the_line_depth_inside_and_the_segment_gap_outside() {
        assert!(close(depth_or_gap(&RECTANGLE, [0.0, 0.0]), 0.5));
        assert!(close(depth_or_gap(&RECTANGLE, [0.0, 0.75]), -0.25));
        // Outside past a corner: the Euclidean distance to the corner.
        assert!(close(depth_or_gap(&RECTANGLE, [3.0, 1.5]), -2f64.sqrt()));
        assert!(close(depth_or_gap(&PENTAGON, [1.0, 1.0]), FRAC_1_SQRT_2));
        // Past the corner (2, 0) by (1, -1), and above the apex by 1.
        assert!(close(depth_or_gap(&PENTAGON, [3.0, -1.0]), -2f64.sqrt()));
        assert!(close(depth_or_gap(&PENTAGON, [1.0, 3.0]), -1.0));
    }

    #[test]
    fn distances_and_projections() {
        assert!((signed_distance(&SQUARE, [2.0, 0.5]) - 1.0).abs() < 1e-15);
        assert!((signed_distance(&SQUARE, [2.0, 2.0]) - 2f64.sqrt()).abs() < 1e-15);
        assert!((signed_distance(&SQUARE, [0.25, 0.5]) + 0.25).abs() < 1e-15);
        assert!(close(signed_distance(&RECTANGLE, [0.0, 0.0]), -0.5));
        assert!(close(signed_distance(&RECTANGLE, [3.0, 1.5]), 2f64.sqrt()));
        assert!(close(signed_distance(&PENTAGON, [1.0, 1.0]), -FRAC_1_SQRT_2));
        assert!(close(signed_distance(&PENTAGON, [3.0, -1.0]), 2f64.sqrt()));
        assert!(close(signed_distance(&PENTAGON, [1.0, 3.0]), 1.0));
        assert_eq!(signed_distance(&[], [0.0, 0.0]), f64::INFINITY);
        assert_eq!(project(&SQUARE, [2.0, 0.5]), [1.0, 0.5]);
        assert_eq!(project(&SQUARE, [0.3, 0.4]), [0.3, 0.4]);
        assert_eq!(project(&SQUARE, [-1.0, -1.0]), [0.0, 0.0]);
        assert_eq!(project(&RECTANGLE, [3.0, 1.5]), [2.0, 0.5]);
        assert_eq!(project(&PENTAGON, [1.0, 3.0]), [1.0, 2.0]);
        // Onto the roof from (2, 2): its foot (1.5, 1.5).
        let [x, y] = project(&PENTAGON, [2.0, 2.0]);
        assert!(close(x, 1.5) && close(y, 1.5));
    }

    #[test]
    fn the_hull_is_counter_clockwise_without_inner_points() {
        let points = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]];
        let hull = convex_hull(&points, HullTolerance::EXACT);
        assert_eq!(hull.len(), 4);
        assert!(check_convex(&hull).is_ok());
        assert!((area(&hull) - 4.0).abs() < 1e-15);
    }

    #[test]
    fn the_hull_of_a_shuffled_pentagon_with_inner_and_edge_points_is_the_pentagon() {
        let points = [
            [1.0, 2.0],
            [0.5, 0.5],
            [2.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [1.5, 1.5],
            [2.0, 1.0],
            [0.0, 0.0],
            [2.0, 1.0],
        ];
        assert_eq!(convex_hull(&points, HullTolerance::EXACT), PENTAGON.to_vec());
        // Footprint tolerance: a point a picometre off a vertex is that vertex.
        let mut near = points.to_vec();
        near.push([2.0 + 1e-12, 1.0]);
        assert_eq!(convex_hull(&near, HullTolerance::FOOTPRINT), PENTAGON.to_vec());
        // Exactly, it is a point of its own, a picometre right of (2, 1), which it replaces.
        let exact = convex_hull(&near, HullTolerance::EXACT);
        assert_eq!(exact.len(), 5);
        assert!(exact.contains(&[2.0 + 1e-12, 1.0]) && !exact.contains(&[2.0, 1.0]));
        // Collinear points give no polygon.
        assert_eq!(convex_hull(&[[0.0, 0.0], [1.0, 1.0], [1.0, 1.0]], HullTolerance::EXACT).len(), 2);
    }

    #[test]
    fn the_footprint_hull_of_a_square_drops_inner_and_collinear_points() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.0], [1.0, 1.0], [0.0, 1.0], [0.4, 0.6], [0.0, 0.5]];
        let h = convex_hull(&pts, HullTolerance::FOOTPRINT);
        assert_eq!(h, SQUARE.to_vec());
        assert!((edge_line_depth(&h, [0.5, 0.25]) - 0.25).abs() < 1e-12);
        assert!((edge_line_depth(&h, [2.0, 0.5]) + 1.0).abs() < 1e-12);
        let c = centroid(&h);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12);
    }
}
