//! Collision geometry of a URDF link, kept for the tools that look at a robot's shape (e.g.
//! suggesting a sole frame under the lowest point of each foot); the dynamics never use it.

use crate::error::RbdError;
use crate::spatial::{Se3, Vec3};

/// One `<collision>` element of a link: a shape placed in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// The element's `name` attribute, if any.
    pub name: Option<String>,
    /// Pose of the shape's frame in the link frame (the element's `<origin>`).
    pub origin: Se3,
    /// The shape, centred on (and aligned with) `origin`.
    pub geometry: Geometry,
}

/// A collision shape, in its own frame, as URDF defines them \[m\].
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// An axis-aligned box centred on the origin, with full side lengths `size`.
    Box {
        /// Side lengths along x, y, z.
        size: Vec3,
    },
    /// A cylinder along z, centred on the origin.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A capsule along z (a cylinder of `length` capped by two hemispheres), centred on the
    /// origin.
    Capsule {
        /// Radius of the cylinder and of the caps.
        radius: f64,
        /// Length of the cylindrical part along z.
        length: f64,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file (not read by egait), scaled along x, y, z.
    Mesh {
        /// The file name as written (often a `package://` URI).
        filename: String,
        /// Scale factors along x, y, z (1, 1, 1 when the URDF gives none).
        scale: Vec3,
    },
}

/// Converts urdf-rs's collision elements of link `link`, refusing non-finite numbers and
/// negative sizes or radii, which no shape has.
pub(crate) fn read_collisions(
    link: &str,
    elements: &[urdf_rs::Collision],
) -> Result<Vec<Collision>, RbdError> {
    elements.iter().map(|c| read_collision(link, c)).collect()
}

fn read_collision(link: &str, c: &urdf_rs::Collision) -> Result<Collision, RbdError> {
    let numbers: Vec<f64> = c.origin.xyz.0.iter().chain(&c.origin.rpy.0).copied().collect();
    super::check_finite("collision origin", link, &numbers)?;
    let geometry = match &c.geometry {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: Vec3(size.0) },
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Geometry::Cylinder { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Geometry::Capsule { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            filename: filename.clone(),
            scale: scale.map_or(Vec3::new(1.0, 1.0, 1.0), |s| Vec3(s.0)),
        },
    };
    let dimensions: Vec<f64> = match &geometry {
        Geometry::Box { size } => size.0.to_vec(),
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            vec![*radius, *length]
        }
        Geometry::Sphere { radius } => vec![*radius],
        Geometry::Mesh { scale, .. } => scale.0.to_vec(),
    };
    super::check_finite("collision geometry", link, &dimensions)?;
    // A negative mesh scale mirrors the mesh (some exporters write "-1 1 1"); a negative
    // size or radius means nothing.
    let is_mesh = matches!(geometry, Geometry::Mesh { .. });
    if let Some(&value) = dimensions.iter().find(|&&d| d < 0.0 && !is_mesh) {
        return Err(RbdError::NegativeDimension { link: link.to_owned(), value });
    }
    Ok(Collision { name: c.name.clone(), origin: super::pose_to_se3(&c.origin), geometry })
}
