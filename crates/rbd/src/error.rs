//! Errors of model construction.
//!
//! Every error about the URDF's content names the element (and the link or joint it belongs
//! to) and its line in the file, so a user can go straight to it; the file's path is the
//! caller's to add (egait's CLI prints it before the message).

use crate::text_file::TextFileError;

/// What can go wrong while reading a URDF or building a rooted model from it.
#[derive(Debug, thiserror::Error)]
pub enum RbdError {
    /// The URDF file could not be read (missing, not a regular file, too large, not text).
    #[error("cannot read the URDF: {0}")]
    File(#[from] TextFileError),
    /// The text is not well-formed XML.
    #[error("line {line}: the URDF is not well-formed XML: {message}")]
    Xml {
        /// Line of the fault (1-based).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Elements nest deeper than any robot description does.
    #[error(
        "line {line}: elements nest {depth} levels deep, more than the {limit} accepted; this is not a robot description"
    )]
    NestingTooDeep {
        /// The depth reached.
        depth: usize,
        /// The limit ([`MAX_XML_DEPTH`](crate::urdf::MAX_XML_DEPTH)).
        limit: usize,
        /// Line of the first element too deep.
        line: usize,
    },
    /// An element carries more attributes than any URDF element has (see
    /// [`MAX_ATTRIBUTES`](crate::urdf::MAX_ATTRIBUTES)).
    #[error(
        "line {line}: element <{element}> has more than {limit} attributes; URDF elements have a handful, this is not a robot description"
    )]
    TooManyAttributes {
        /// The element's tag name.
        element: String,
        /// The limit.
        limit: usize,
        /// Line of the element's start tag.
        line: usize,
    },
    /// A xacro expression or element is left in the file.
    #[error(
        "line {line}: `{text}` is xacro, not URDF; run xacro first (e.g. `xacro robot.urdf.xacro > robot.urdf`)"
    )]
    XacroLeftover {
        /// Line of the leftover.
        line: usize,
        /// The expression or element found.
        text: String,
    },
    /// The root element is not `<robot>`.
    #[error("line {line}: the root element is <{found}>; a URDF's root element is <robot>")]
    NotARobot {
        /// The root element's name.
        found: String,
        /// Its line.
        line: usize,
    },
    /// A required child element is missing.
    #[error("line {line}: {parent} has no <{element}>, which is required")]
    MissingElement {
        /// The missing element's name.
        element: &'static str,
        /// The element that lacks it, with its link or joint.
        parent: String,
        /// Line of that element.
        line: usize,
    },
    /// A required attribute is missing.
    #[error("line {line}: {element} has no `{attribute}` attribute, which is required")]
    MissingAttribute {
        /// The element, with its link or joint.
        element: String,
        /// The missing attribute.
        attribute: &'static str,
        /// Line of the element.
        line: usize,
    },
    /// An attribute that must hold numbers does not.
    #[error("line {line}: {element}: attribute `{attribute}` is \"{value}\"; expected {expected}")]
    BadNumber {
        /// The element, with its link or joint.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value as written.
        value: String,
        /// Line of the element.
        line: usize,
        /// What is accepted.
        expected: &'static str,
    },
    /// An element that may appear once appears twice.
    #[error("line {line}: {element} appears a second time (first on line {first_line}); give one")]
    RepeatedElement {
        /// The element, with its link or joint.
        element: String,
        /// Line of the second occurrence.
        line: usize,
        /// Line of the first.
        first_line: usize,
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
        /// Line of the joint element (1-based).
        line: usize,
    },
    /// A `<geometry>` holds no shape egait knows.
    #[error("link `{link}` (line {line}): collision geometry {}; accepted: box, cylinder, capsule, sphere, mesh", if .found.is_empty() { "is empty".to_owned() } else { format!("<{}>", .found) })]
    UnknownGeometry {
        /// The link.
        link: String,
        /// The shape element found ("" when none).
        found: String,
        /// Line of the geometry or shape element.
        line: usize,
    },
    /// Two links or two joints share a name.
    #[error(
        "line {line}: a second {what} is named `{name}` (the first is on line {first_line}); names must be unique"
    )]
    DuplicateName {
        /// "link" or "joint".
        what: &'static str,
        /// The name.
        name: String,
        /// Line of the second one.
        line: usize,
        /// Line of the first one.
        first_line: usize,
    },
    /// A joint names a link the URDF does not define.
    #[error("joint `{joint}` (line {line}) refers to {role} link `{link}`, which the URDF does not define")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
        /// Line of the `<parent>` or `<child>` element.
        line: usize,
    },
    /// More than one link has no parent joint.
    #[error("the URDF has several root links (links without a parent joint): {}; a robot is one tree", .roots.iter().zip(.lines).map(|(r, l)| format!("`{r}` (line {l})")).collect::<Vec<_>>().join(", "))]
    MultipleRoots {
        /// The parentless links.
        roots: Vec<String>,
        /// Their lines.
        lines: Vec<usize>,
    },
    /// The joints do not form a tree.
    #[error(
        "joint `{joint}` (line {line}) closes a cycle through link `{link}` (or gives it a second parent); closed kinematic loops are not supported"
    )]
    Cycle {
        /// A link on the cycle (or with two parent joints).
        link: String,
        /// The joint making that link's parent a cycle (or its second parent).
        joint: String,
        /// Line of that joint.
        line: usize,
    },
    /// A moving joint's axis has zero length.
    #[error("joint `{joint}` (line {line}) has axis {axis:?} of zero length; give a non-zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
        /// Line of the `<axis>` element.
        line: usize,
    },
    /// A moving joint's axis is too long to normalise (its length overflows).
    #[error("joint `{joint}` (line {line}) has axis {axis:?}, whose length overflows; give a unit axis")]
    AxisTooLong {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
        /// Line of the `<axis>` element.
        line: usize,
    },
    /// A joint's lower position limit is above its upper one.
    #[error(
        "joint `{joint}` (line {line}) has lower limit {lower} above upper limit {upper}; give lower <= upper"
    )]
    InvertedLimits {
        /// The joint.
        joint: String,
        /// Lower limit as written.
        lower: f64,
        /// Upper limit as written.
        upper: f64,
        /// Line of the `<limit>` element.
        line: usize,
    },
    /// A joint's effort or velocity limit is negative.
    #[error("joint `{joint}` (line {line}) has {what} limit {value}; it must be zero or positive")]
    NegativeLimit {
        /// The joint.
        joint: String,
        /// "effort" or "velocity".
        what: &'static str,
        /// The value as written.
        value: f64,
        /// Line of the `<limit>` element.
        line: usize,
    },
    /// A link has negative mass.
    #[error("link `{link}` (line {line}) has mass {mass} kg; a mass must be zero or positive")]
    NegativeMass {
        /// The link.
        link: String,
        /// The mass as written.
        mass: f64,
        /// Line of the `<mass>` element.
        line: usize,
    },
    /// A collision shape of a link has a negative size or radius.
    #[error(
        "link `{link}` (line {line}) has a collision shape with dimension {value} m; sizes and radii must be zero or positive"
    )]
    NegativeDimension {
        /// The link.
        link: String,
        /// The negative dimension as written.
        value: f64,
        /// Line of the shape element.
        line: usize,
    },
    /// A link's rotational inertia has a clearly negative eigenvalue.
    #[error(
        "link `{link}` (line {line}) has an inertia matrix that is not positive semi-definite (eigenvalues {eigenvalues:?}, beyond rounding noise); a body needs non-negative principal moments"
    )]
    InertiaNotPositiveDefinite {
        /// The link.
        link: String,
        /// The eigenvalues of the inertia about the CoM.
        eigenvalues: [f64; 3],
        /// Line of the `<inertia>` element.
        line: usize,
    },
    /// A link's inertia, though written with finite numbers, overflows double precision
    /// once computed with (its principal moments, its trace, or its inertia moved to the link
    /// frame).
    #[error(
        "link `{link}` (line {line}): the inertial numbers overflow double precision ({quantity}: {value}); give the mass in kg, the inertia in kg m^2 and the origin in m"
    )]
    InertiaOverflow {
        /// The link.
        link: String,
        /// What overflowed (`"principal moments"`, `"inertia trace"`, `"inertia about the link
        /// frame"`).
        quantity: &'static str,
        /// The first non-finite value found.
        value: f64,
        /// Line of the `<inertia>` element (of `<inertial>` for the moved inertia).
        line: usize,
    },
    /// A number in the URDF is NaN or infinite.
    #[error("{what} of `{name}` (line {line}) is not finite ({value}); give a finite number")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The link or joint.
        name: String,
        /// The value.
        value: f64,
        /// Line of the element holding it.
        line: usize,
    },
    /// The requested root (or another frame) does not exist.
    #[error("no link or frame named `{name}`; available: {}", .available.join(", "))]
    UnknownFrame {
        /// The requested name.
        name: String,
        /// The valid names.
        available: Vec<String>,
    },
    /// A frame to add (or a rooting's offset frame) has the name of a frame the model has.
    #[error("the model already has a frame named `{name}`; give the new frame another name")]
    DuplicateFrame {
        /// The name.
        name: String,
    },
    /// A joint name is not in the model.
    #[error("no joint named `{name}`; the model's joints: {}", .available.join(", "))]
    UnknownJoint {
        /// The requested name.
        name: String,
        /// The valid names.
        available: Vec<String>,
    },
    /// The robot weighs nothing: its CoM, ZMP and dynamics are undefined.
    #[error(
        "robot `{robot}` has a total mass of {mass} kg; its CoM is undefined: give its links their masses in <inertial>"
    )]
    ZeroTotalMass {
        /// The robot name.
        robot: String,
        /// The total mass found.
        mass: f64,
    },
    /// The links' masses, each finite, add up to more than double precision holds.
    #[error(
        "robot `{robot}` has a total mass of {mass} kg (the link masses overflow double precision); give the masses in kg"
    )]
    TotalMassNotFinite {
        /// The robot name.
        robot: String,
        /// The total mass found.
        mass: f64,
    },
    /// The URDF has no link.
    #[error("the URDF defines no link")]
    Empty,
}
