//! The shape of a foot: the lowest points of its collision shapes (whose convex hull, by
//! `crate::polygon::convex_hull`, is the support polygon), and a box-shaped guess from the
//! foot's inertia when the URDF gives only meshes (which egait does not read).

use egait_rbd::urdf::{Collision, Geometry};
use egait_rbd::{Inertia, Mat3, Se3, Vec3};

/// Points closer than this to the lowest point of a foot touch the ground with it \[m\]:
/// a flat sole modelled by several shapes is rarely level to the micrometre.
pub const CONTACT_TOLERANCE: f64 = 2e-3;

/// Rim points sampled on each circle of a cylinder or capsule.
const RIM_SAMPLES: usize = 32;

/// The points of a shape that can be its lowest one, in the frame `frame_m_shape` maps
/// into: a box's corners, the bottom of a sphere, points on the rims of a cylinder, the
/// bottoms of a capsule's end spheres along their rims. `None` for a mesh.
pub fn shape_points(frame_m_link: &Se3, collision: &Collision) -> Option<Vec<Vec3>> {
    let m = *frame_m_link * collision.origin;
    let mut local = Vec::new();
    match &collision.geometry {
        Geometry::Box { size } => {
            for sx in [-0.5, 0.5] {
                for sy in [-0.5, 0.5] {
                    for sz in [-0.5, 0.5] {
                        local.push(Vec3::new(sx * size.x(), sy * size.y(), sz * size.z()));
                    }
                }
            }
        }
        Geometry::Sphere { radius } => {
            // The lowest point of a sphere is straight below its centre, whatever its frame.
            let c = m.act_point(Vec3::ZERO);
            return Some(vec![c - Vec3::new(0.0, 0.0, *radius)]);
        }
        Geometry::Cylinder { radius, length } => {
            local.extend(rim(*radius, 0.5 * length));
            local.extend(rim(*radius, -0.5 * length));
        }
        Geometry::Capsule { radius, length } => {
            // The lowest point of a capsule is the bottom of one of its end spheres (or of
            // the segment between them): each end centre moved down by the radius.
            let ends = [Vec3::new(0.0, 0.0, 0.5 * length), Vec3::new(0.0, 0.0, -0.5 * length)];
            return Some(ends.iter().map(|&e| m.act_point(e) - Vec3::new(0.0, 0.0, *radius)).collect());
        }
        Geometry::Mesh { .. } => return None,
    }
    Some(local.into_iter().map(|p| m.act_point(p)).collect())
}

fn rim(radius: f64, z: f64) -> impl Iterator<Item = Vec3> {
    (0..RIM_SAMPLES).map(move |k| {
        let a = 2.0 * std::f64::consts::PI * k as f64 / RIM_SAMPLES as f64;
        Vec3::new(radius * a.cos(), radius * a.sin(), z)
    })
}

/// The box with the same mass and rotational inertia as `inertia`, in the axes of `frame`:
/// its centre and full side lengths. A uniform box of sides (a, b, c) has
/// I_xx = m (b^2 + c^2) / 12, ..., so a^2 = 6 (I_yy + I_zz - I_xx) / m, ... (the diagonal of
/// the inertia in `frame`'s axes, an approximation when those are not its principal axes).
/// `None` for a massless body.
pub fn inertia_box(inertia: &Inertia, body_m_frame: &Se3) -> Option<(Vec3, Vec3)> {
    if inertia.mass <= 0.0 {
        return None;
    }
    let frame_m_body = body_m_frame.inverse();
    let centre = frame_m_body.act_point(inertia.com());
    let i: Mat3 = Mat3::congruence(&frame_m_body.rot, &inertia.rot_at_com());
    let d = [i.0[0][0], i.0[1][1], i.0[2][2]];
    let side = |k: usize| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (6.0 * (d[a] + d[b] - d[k]) / inertia.mass).max(0.0).sqrt()
    };
    Some((centre, Vec3::new(side(0), side(1), side(2))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lowest_points_of_each_primitive_are_where_geometry_puts_them() {
        // Proves each primitive's candidate points include its true lowest point, in the
        // frame the link sits in (here the link is 1 m up, the shapes 0.1 m below it).
        let up = Se3::from_translation(Vec3::new(0.0, 0.0, 1.0));
        let at = |geometry| Collision {
            name: None,
            origin: Se3::from_translation(Vec3::new(0.2, 0.0, -0.1)),
            geometry,
        };
        let low = |g| shape_points(&up, &at(g)).unwrap().iter().map(|p| p.z()).fold(f64::INFINITY, f64::min);
        assert!((low(Geometry::Box { size: Vec3::new(0.2, 0.1, 0.04) }) - 0.88).abs() < 1e-12);
        assert!((low(Geometry::Sphere { radius: 0.01 }) - 0.89).abs() < 1e-12);
        assert!((low(Geometry::Cylinder { radius: 0.03, length: 0.02 }) - 0.89).abs() < 1e-12);
        assert!((low(Geometry::Capsule { radius: 0.03, length: 0.02 }) - 0.86).abs() < 1e-12);
        let mesh = Geometry::Mesh { filename: "foot.stl".into(), scale: Vec3::new(1.0, 1.0, 1.0) };
        assert!(shape_points(&up, &at(mesh)).is_none());
    }

    #[test]
    fn the_inertia_box_of_a_uniform_box_gives_back_its_sides() {
        // Proves the inverse of the box inertia formula: a 2 kg box of 0.2 x 0.1 x 0.05 m.
        let (m, a, b, c) = (2.0, 0.2, 0.1, 0.05);
        let i = Mat3::symmetric(
            m * (b * b + c * c) / 12.0,
            0.0,
            0.0,
            m * (a * a + c * c) / 12.0,
            0.0,
            m * (a * a + b * b) / 12.0,
        );
        let inertia = Inertia::from_com(m, Vec3::new(0.01, 0.0, -0.03), i);
        let (centre, sides) = inertia_box(&inertia, &Se3::IDENTITY).unwrap();
        assert!(
            (sides.x() - a).abs() < 1e-12 && (sides.y() - b).abs() < 1e-12 && (sides.z() - c).abs() < 1e-12
        );
        assert!((centre.x() - 0.01).abs() < 1e-12 && (centre.z() + 0.03).abs() < 1e-12);
        assert!(inertia_box(&Inertia::ZERO, &Se3::IDENTITY).is_none());
    }
}
