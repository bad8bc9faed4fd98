//! Reading URDF values out of elements: numbers, vectors, poses and single children, each
//! failure naming the element, its owner (link or joint), the attribute, the value and the
//! line.

use super::document::{Document, Element};
use crate::error::RbdError;
use crate::spatial::{Se3, Vec3, rotation};

/// What an element belongs to, for messages: `link `foot``, `joint `knee``.
#[derive(Clone, Copy)]
pub(crate) struct Owner<'a> {
    /// "link" or "joint".
    pub kind: &'static str,
    /// Its name.
    pub name: &'a str,
}

impl Owner<'_> {
    /// `<tag> of link `name``, the element's description in messages.
    pub fn describe(&self, tag: &str) -> String {
        format!("<{tag}> of {} `{}`", self.kind, self.name)
    }
}

/// The value of attribute `attribute`, which must be present.
pub(crate) fn required<'e>(
    e: &'e Element,
    attribute: &'static str,
    owner: Owner<'_>,
) -> Result<&'e str, RbdError> {
    e.attribute(attribute).ok_or_else(|| RbdError::MissingAttribute {
        element: owner.describe(&e.name),
        attribute,
        line: e.line,
    })
}

/// Parses one number as Rust (and C's `strtod`) do, `NaN` and `inf` included: their
/// rejection is the caller's, which knows what the number means.
fn parse_number(
    e: &Element,
    attribute: &'static str,
    value: &str,
    owner: Owner<'_>,
) -> Result<f64, RbdError> {
    value.trim().parse::<f64>().map_err(|_| RbdError::BadNumber {
        element: owner.describe(&e.name),
        attribute,
        value: value.to_owned(),
        line: e.line,
        expected: "a number",
    })
}

/// The number in attribute `attribute`, if present.
pub(crate) fn number(
    e: &Element,
    attribute: &'static str,
    owner: Owner<'_>,
) -> Result<Option<f64>, RbdError> {
    e.attribute(attribute).map(|v| parse_number(e, attribute, v, owner)).transpose()
}

/// The number in attribute `attribute`, which must be present.
pub(crate) fn required_number(
    e: &Element,
    attribute: &'static str,
    owner: Owner<'_>,
) -> Result<f64, RbdError> {
    parse_number(e, attribute, required(e, attribute, owner)?, owner)
}

/// The three numbers of attribute `attribute` (`xyz="0 0 1"`), if present. Exactly three
/// numbers separated by white space are accepted, so a typo is not silently dropped.
pub(crate) fn vec3(
    e: &Element,
    attribute: &'static str,
    owner: Owner<'_>,
) -> Result<Option<[f64; 3]>, RbdError> {
    let Some(value) = e.attribute(attribute) else { return Ok(None) };
    let bad = || RbdError::BadNumber {
        element: owner.describe(&e.name),
        attribute,
        value: value.to_owned(),
        line: e.line,
        expected: "three numbers separated by spaces",
    };
    let mut out = [0.0; 3];
    let mut tokens = value.split_whitespace();
    for slot in &mut out {
        *slot = tokens.next().ok_or_else(bad)?.parse::<f64>().map_err(|_| bad())?;
    }
    if tokens.next().is_some() {
        return Err(bad());
    }
    Ok(Some(out))
}

/// The only child of `parent` named `tag`, if any; a second one is an error (URDF allows
/// one, and silently taking either would hide a mistake).
pub(crate) fn single_child<'d, 't>(
    doc: &'d Document<'t>,
    parent: &'d Element<'t>,
    tag: &'static str,
    owner: Owner<'_>,
) -> Result<Option<&'d Element<'t>>, RbdError> {
    let mut found = doc.children_named(parent, tag);
    let first = found.next();
    if let (Some(first), Some(second)) = (first, found.next()) {
        return Err(RbdError::RepeatedElement {
            element: owner.describe(tag),
            line: second.line,
            first_line: first.line,
        });
    }
    Ok(first)
}

/// Refuses a NaN or an infinity in `values`, naming what they are, their owner and line.
pub(crate) fn check_finite(
    what: &'static str,
    owner: Owner<'_>,
    line: usize,
    values: &[f64],
) -> Result<(), RbdError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(RbdError::NonFinite { what, name: owner.name.to_owned(), value, line }),
        None => Ok(()),
    }
}

/// The pose of the `<origin>` child of `parent` (identity when absent), checked finite;
/// `what` names it in messages ("joint origin", "inertial origin", ...).
pub(crate) fn origin(
    doc: &Document,
    parent: &Element,
    what: &'static str,
    owner: Owner<'_>,
) -> Result<Se3, RbdError> {
    let Some(o) = single_child(doc, parent, "origin", owner)? else { return Ok(Se3::IDENTITY) };
    let xyz = vec3(o, "xyz", owner)?.unwrap_or([0.0; 3]);
    let rpy = vec3(o, "rpy", owner)?.unwrap_or([0.0; 3]);
    check_finite(what, owner, o.line, &[xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]])?;
    Ok(Se3::new(rotation::from_rpy(rpy[0], rpy[1], rpy[2]), Vec3(xyz)))
}
