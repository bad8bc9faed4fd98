//! Errors of model construction.

use std::path::PathBuf;

/// What can go wrong while reading a URDF or building a rooted model from it.
#[derive(Debug, thiserror::Error)]
pub enum RbdError {
    /// The URDF file could not be read.
    #[error("cannot read URDF file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The text is not a well-formed URDF document.
    #[error("URDF is not valid XML or misses a required element: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// A joint has a type egait does not model.
    #[error(
        "joint `{joint}` (line {line}) has type `{kind}`; accepted: revolute, continuous, prismatic, fixed"
    )]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// Its type attribute.
        kind: String,
        /// Line of the joint element (1-based, 0 when unknown).
        line: usize,
    },
    /// Two links or two joints share a name.
    #[error("two {what}s are named `{name}`; names must be unique")]
    DuplicateName {
        /// "link" or "joint".
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a link the URDF does not define.
    #[error("joint `{joint}` refers to {role} link `{link}`, which the URDF does not define")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// More than one link has no parent joint.
    #[error("the URDF has several root links (links without a parent joint): {}; a robot is one tree", .roots.join(", "))]
    MultipleRoots {
        /// The parentless links.
        roots: Vec<String>,
    },
    /// The joints do not form a tree.
    #[error("the URDF's joints form a cycle through link `{link}`; closed kinematic loops are not supported")]
    Cycle {
        /// A link on the cycle (or with two parent joints).
        link: String,
    },
    /// A moving joint's axis has zero length.
    #[error("joint `{joint}` has axis {axis:?} of zero length; give a non-zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A link has negative mass.
    #[error("link `{link}` has mass {mass} kg; a mass must be zero or positive")]
    NegativeMass {
        /// The link.
        link: String,
        /// The mass as written.
        mass: f64,
    },
    /// A collision shape of a link has a negative size or radius.
    #[error(
        "link `{link}` has a collision shape with dimension {value} m; sizes and radii must be zero or positive"
    )]
    NegativeDimension {
        /// The link.
        link: String,
        /// The negative dimension as written.
        value: f64,
    },
    /// A link's rotational inertia is not positive definite.
    #[error(
        "link `{link}` has an inertia matrix that is not positive definite (eigenvalues {eigenvalues:?}); a body with mass needs a positive-definite inertia"
    )]
    InertiaNotPositiveDefinite {
        /// The link.
        link: String,
        /// The eigenvalues of the inertia about the CoM.
        eigenvalues: [f64; 3],
    },
    /// A number in the URDF is NaN or infinite.
    #[error("{what} of `{name}` is not finite ({value})")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The link or joint.
        name: String,
        /// The value.
        value: f64,
    },
    /// The requested root (or another frame) does not exist.
    #[error("no link or frame named `{name}`; available: {}", .available.join(", "))]
    UnknownFrame {
        /// The requested name.
        name: String,
        /// The valid names.
        available: Vec<String>,
    },
    /// A joint name is not in the model.
    #[error("no joint named `{name}`; the model's joints: {}", .available.join(", "))]
    UnknownJoint {
        /// The requested name.
        name: String,
        /// The valid names.
        available: Vec<String>,
    },
    /// The URDF has no moving joint and no link.
    #[error("the URDF defines no link")]
    Empty,
}
