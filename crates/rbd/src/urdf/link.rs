//! A `<link>` element: its inertia, checked for physical sense with a tolerance for exporter
//! rounding noise, and its collision shapes.

use super::document::{Document, Element};
use super::values::{self, Owner};
use super::{ModelWarning, UrdfLink, collision};
use crate::error::RbdError;
use crate::spatial::{Inertia, Mat3};

/// The relative size of rounding noise tolerated in a rotational inertia: an eigenvalue may
/// be as negative as `-INERTIA_TOLERANCE * inertia_scale` (and the triangle inequality
/// missed by as much) without the link being refused or warned about.
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// The scale against which inertia noise is judged \[kg m^2\]: the larger of the trace of the
/// rotational inertia and the mass times one square metre. The second term is a floor for
/// links whose inertia is all noise (iCub's exporter writes a 1.3 kg point mass as
/// `ixz="2.40741e-35"`, others as `ixx="-5.42101e-20"`): with it, the tolerance
/// `1e-9 * m * (1 m)^2` is the inertia of that mass spread over 0.03 mm, physically nil.
#[must_use]
pub fn inertia_scale(mass: f64, rotational: &Mat3) -> f64 {
    /// (1 m)^2: the reference arm of the mass term.
    const ONE_SQUARE_METRE: f64 = 1.0;
    rotational.trace().max(mass * ONE_SQUARE_METRE)
}

/// Reads a link: its inertial (a massless, inertia-free link when absent) and collision
/// shapes; refuses a negative mass, non-finite numbers (given or overflowing once computed with) and
/// an inertia with a clearly negative eigenvalue; warns when the triangle inequality is clearly broken.
pub(crate) fn read_link(
    doc: &Document,
    e: &Element,
    name: &str,
    warnings: &mut Vec<ModelWarning>,
) -> Result<UrdfLink, RbdError> {
    let owner = Owner { kind: "link", name };
    let collisions = collision::read_collisions(doc, e, owner)?;
    let Some(inertial) = values::single_child(doc, e, "inertial", owner)? else {
        return Ok(UrdfLink { name: name.to_owned(), inertia: Inertia::ZERO, collisions });
    };
    let origin = values::origin(doc, inertial, "inertial origin", owner)?;
    let missing = |element| RbdError::MissingElement {
        element,
        parent: owner.describe("inertial"),
        line: inertial.line,
    };
    let mass_element = values::single_child(doc, inertial, "mass", owner)?.ok_or_else(|| missing("mass"))?;
    let mass = values::required_number(mass_element, "value", owner)?;
    values::check_finite("mass", owner, mass_element.line, &[mass])?;
    if mass < 0.0 {
        return Err(RbdError::NegativeMass { link: name.to_owned(), mass, line: mass_element.line });
    }
    let i = values::single_child(doc, inertial, "inertia", owner)?.ok_or_else(|| missing("inertia"))?;
    let mut entries = [0.0; 6];
    for (slot, attribute) in entries.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
        *slot = values::required_number(i, attribute, owner)?;
    }
    values::check_finite("inertia", owner, i.line, &entries)?;
    let [ixx, ixy, ixz, iyy, iyz, izz] = entries;
    let at_com_local = Mat3::symmetric(ixx, ixy, ixz, iyy, iyz, izz);
    let eig = at_com_local.symmetric_eigenvalues();
    // Large finite entries can overflow in the eigenvalue formula: a NaN eigenvalue passes
    // every comparison below, so it is refused here.
    let overflow = |quantity, values: &[f64], line| {
        values.iter().find(|v| !v.is_finite()).map(|&value| RbdError::InertiaOverflow {
            link: name.to_owned(),
            quantity,
            value,
            line,
        })
    };
    if let Some(e) = overflow("principal moments", &eig, i.line) {
        return Err(e);
    }
    // An infinite scale (the trace overflowing) would make the tolerance infinite and let
    // any negative eigenvalue through.
    let scale = inertia_scale(mass, &at_com_local);
    if let Some(e) = overflow("inertia trace", &[scale], i.line) {
        return Err(e);
    }
    let tolerance = INERTIA_TOLERANCE * scale;
    if eig[0] < -tolerance {
        return Err(RbdError::InertiaNotPositiveDefinite {
            link: name.to_owned(),
            eigenvalues: eig,
            line: i.line,
        });
    }
    if eig[0] + eig[1] < eig[2] - tolerance {
        warnings.push(ModelWarning::ImpossibleInertia { link: name.to_owned(), principal_moments: eig });
    }
    let rot_at_com = Mat3::congruence(&origin.rot, &at_com_local);
    let inertia = Inertia::from_com(mass, origin.trans, rot_at_com);
    // The products `m c`, `m |c|^2` can overflow for a finite mass and origin.
    let (first, rot) = (inertia.first_moment.0, inertia.rot_at_origin.0);
    let moved: [f64; 12] =
        std::array::from_fn(|k| if k < 3 { first[k] } else { rot[(k - 3) / 3][(k - 3) % 3] });
    if let Some(e) = overflow("inertia about the link frame", &moved, inertial.line) {
        return Err(e);
    }
    Ok(UrdfLink { name: name.to_owned(), inertia, collisions })
}
