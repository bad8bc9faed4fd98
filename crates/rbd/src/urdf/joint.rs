//! A `<joint>` element: kind, placement, axis and limits, checked so that every joint that
//! reaches the dynamics has a unit axis and usable limits.

use super::document::{Document, Element};
use super::values::{self, Owner};
use super::{JointLimits, JointType, UrdfJoint};
use crate::error::RbdError;
use crate::spatial::Vec3;
use std::collections::HashMap;

/// Reads joint element `e` named `name`; `links` maps link names to their indices.
pub(crate) fn read_joint(
    doc: &Document,
    e: &Element,
    name: &str,
    links: &HashMap<&str, usize>,
) -> Result<UrdfJoint, RbdError> {
    let owner = Owner { kind: "joint", name };
    let kind = match values::required(e, "type", owner)? {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        other => {
            return Err(RbdError::UnknownJointType {
                joint: name.to_owned(),
                kind: other.to_owned(),
                line: e.line,
            });
        }
    };
    let link_of =
        |role: &'static str| -> Result<usize, RbdError> {
            let element = values::single_child(doc, e, role, owner)?.ok_or_else(|| {
                RbdError::MissingElement { element: role, parent: format!("joint `{name}`"), line: e.line }
            })?;
            let link = values::required(element, "link", owner)?;
            links.get(link).copied().ok_or_else(|| RbdError::UnknownLink {
                joint: name.to_owned(),
                role,
                link: link.to_owned(),
                line: element.line,
            })
        };
    let parent = link_of("parent")?;
    let child = link_of("child")?;
    let origin = values::origin(doc, e, "joint origin", owner)?;
    let axis = if kind == JointType::Fixed { Vec3::ZERO } else { read_axis(doc, e, owner)? };
    let limits = match kind {
        JointType::Revolute | JointType::Prismatic => Some(read_limits(doc, e, owner)?),
        JointType::Continuous | JointType::Fixed => None,
    };
    Ok(UrdfJoint { name: name.to_owned(), kind, parent, child, origin, axis, limits })
}

/// The unit axis (URDF's default: x), refusing a zero axis and one whose length overflows.
fn read_axis(doc: &Document, e: &Element, owner: Owner<'_>) -> Result<Vec3, RbdError> {
    let Some(axis) = values::single_child(doc, e, "axis", owner)? else { return Ok(Vec3::X) };
    let xyz = values::vec3(axis, "xyz", owner)?.ok_or_else(|| RbdError::MissingAttribute {
        element: owner.describe("axis"),
        attribute: "xyz",
        line: axis.line,
    })?;
    values::check_finite("joint axis", owner, axis.line, &xyz)?;
    let a = Vec3(xyz);
    let n = a.norm();
    if !n.is_finite() {
        return Err(RbdError::AxisTooLong { joint: owner.name.to_owned(), axis: xyz, line: axis.line });
    }
    if n < 1e-12 {
        return Err(RbdError::ZeroAxis { joint: owner.name.to_owned(), axis: xyz, line: axis.line });
    }
    Ok(a * (1.0 / n))
}

/// The `<limit>` a revolute or prismatic joint must have (as in ROS's urdfdom): `lower` and
/// `upper` default to 0, `effort` and `velocity` are required. All must be finite, the
/// range not inverted, effort and velocity not negative.
fn read_limits(doc: &Document, e: &Element, owner: Owner<'_>) -> Result<JointLimits, RbdError> {
    let l = values::single_child(doc, e, "limit", owner)?.ok_or_else(|| RbdError::MissingElement {
        element: "limit",
        parent: format!(
            "{} joint `{}` (revolute and prismatic joints need one)",
            e.attribute("type").unwrap_or(""),
            owner.name
        ),
        line: e.line,
    })?;
    let lower = values::number(l, "lower", owner)?.unwrap_or(0.0);
    let upper = values::number(l, "upper", owner)?.unwrap_or(0.0);
    let effort = values::required_number(l, "effort", owner)?;
    let velocity = values::required_number(l, "velocity", owner)?;
    values::check_finite("lower limit", owner, l.line, &[lower])?;
    values::check_finite("upper limit", owner, l.line, &[upper])?;
    values::check_finite("effort limit", owner, l.line, &[effort])?;
    values::check_finite("velocity limit", owner, l.line, &[velocity])?;
    if lower > upper {
        return Err(RbdError::InvertedLimits { joint: owner.name.to_owned(), lower, upper, line: l.line });
    }
    for (what, value) in [("effort", effort), ("velocity", velocity)] {
        if value < 0.0 {
            return Err(RbdError::NegativeLimit { joint: owner.name.to_owned(), what, value, line: l.line });
        }
    }
    Ok(JointLimits { lower, upper, effort, velocity })
}
