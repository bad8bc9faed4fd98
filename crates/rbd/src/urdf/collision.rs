//! Collision geometry of a URDF link, kept for the tools that look at a robot's shape (e.g.
//! suggesting a sole frame under the lowest point of each foot); the dynamics never use it.

use super::document::{Document, Element};
use super::values::{self, Owner};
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

/// Reads the `<collision>` children of link element `link`, refusing non-finite numbers and
/// negative sizes or radii, which no shape has.
pub(crate) fn read_collisions(
    doc: &Document,
    link: &Element,
    owner: Owner<'_>,
) -> Result<Vec<Collision>, RbdError> {
    doc.children_named(link, "collision").map(|c| read_collision(doc, c, owner)).collect()
}

fn read_collision(doc: &Document, c: &Element, owner: Owner<'_>) -> Result<Collision, RbdError> {
    let origin = values::origin(doc, c, "collision origin", owner)?;
    let missing = || RbdError::MissingElement {
        element: "geometry",
        parent: owner.describe("collision"),
        line: c.line,
    };
    let g = values::single_child(doc, c, "geometry", owner)?.ok_or_else(missing)?;
    let mut shapes = g.children.iter().map(|&i| &doc.elements[i]);
    let shape = shapes.next().ok_or_else(|| RbdError::UnknownGeometry {
        link: owner.name.to_owned(),
        found: String::new(),
        line: g.line,
    })?;
    if let Some(extra) = shapes.next() {
        return Err(RbdError::RepeatedElement {
            element: owner.describe("geometry"),
            line: extra.line,
            first_line: shape.line,
        });
    }
    let radius = || values::required_number(shape, "radius", owner);
    let length = || values::required_number(shape, "length", owner);
    let geometry = match &*shape.name {
        "box" => {
            let size = values::vec3(shape, "size", owner)?;
            let size = size.ok_or(RbdError::MissingAttribute {
                element: owner.describe("box"),
                attribute: "size",
                line: shape.line,
            })?;
            Geometry::Box { size: Vec3(size) }
        }
        "cylinder" => Geometry::Cylinder { radius: radius()?, length: length()? },
        "capsule" => Geometry::Capsule { radius: radius()?, length: length()? },
        "sphere" => Geometry::Sphere { radius: radius()? },
        "mesh" => Geometry::Mesh {
            filename: values::required(shape, "filename", owner)?.to_owned(),
            scale: Vec3(values::vec3(shape, "scale", owner)?.unwrap_or([1.0; 3])),
        },
        other => {
            return Err(RbdError::UnknownGeometry {
                link: owner.name.to_owned(),
                found: other.to_owned(),
                line: shape.line,
            });
        }
    };
    let dimensions: Vec<f64> = match &geometry {
        Geometry::Box { size } => size.0.to_vec(),
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            vec![*radius, *length]
        }
        Geometry::Sphere { radius } => vec![*radius],
        Geometry::Mesh { scale, .. } => scale.0.to_vec(),
    };
    values::check_finite("collision geometry", owner, shape.line, &dimensions)?;
    // A negative mesh scale mirrors the mesh (some exporters write "-1 1 1"); a negative
    // size or radius means nothing.
    let is_mesh = matches!(geometry, Geometry::Mesh { .. });
    if let Some(&value) = dimensions.iter().find(|&&d| d < 0.0 && !is_mesh) {
        return Err(RbdError::NegativeDimension { link: owner.name.to_owned(), value, line: shape.line });
    }
    Ok(Collision { name: c.attribute("name").map(str::to_owned), origin, geometry })
}
