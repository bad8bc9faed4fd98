//! Setting up a new robot: what a gait spec needs, read off a URDF at its zero pose (the
//! soles, the pelvis, the leg chains, the CoM height with straight legs, the foot separation,
//! the foot's support polygon, the mirror E and the joints whose zero is out of limits), and
//! a starter gait derived from it ([`starter::StarterGait`]).
//!
//! Nothing here assumes a robot's names: the feet are the lowest bodies of the zero pose
//! (unless links or frames named `*sole*` pair up left and right), left is the foot at +y of
//! the other in its sole axes, and the pelvis is where the two leg chains meet.
//!
//! ```
//! use egait_gait::setup::{SoleSource, analyse};
//! use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};
//!
//! let setup = analyse(&UrdfRobot::from_str(ROMEO_URDF)?)?;
//! assert_eq!(setup.soles.left.link, "l_sole");
//! assert_eq!(setup.soles.left.source, SoleSource::Named);
//! assert_eq!(setup.pelvis, "body");
//! // ROMEO's CoM is 0.704 m above its soles with straight legs.
//! assert!((setup.straight_leg_com_height - 0.704).abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod footprint;
pub mod starter;

use crate::polygon::{HullTolerance, centroid, convex_hull, edge_line_depth};
use crate::symmetry::{Mirror, SymmetryError, mirror_name};
use crate::tree_path;
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Data, Model, RbdError, Rooting, Se3, Vec3, center_of_mass, forward_kinematics, frame_pose};
use footprint::{CONTACT_TOLERANCE, inertia_box, shape_points};

/// Why a robot could not be analysed for walking.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// Loading or rooting the URDF failed.
    #[error(transparent)]
    Model(#[from] RbdError),
    /// No two feet: bodies low enough on both sides of the robot.
    #[error(
        "found no pair of feet: {reason}; give the soles in the spec (`soles: (left: Frame(\"...\"), right: ...)`)"
    )]
    NoFeet {
        /// What was missing.
        reason: String,
    },
    /// A foot has no link whose axes stand upright at the zero pose, so a sole cannot be
    /// written as a link plus an offset.
    #[error(
        "no link of the foot `{foot}` has its z axis up at the zero pose (z axis {z_axis:?} in the root frame): a sole given as link + offset takes that link's axes; add a sole frame (a fixed child link, z up, x forward) to the URDF"
    )]
    TiltedFoot {
        /// The foot body's link.
        foot: String,
        /// Its z axis in the root frame.
        z_axis: [f64; 3],
    },
    /// A sole's x axis does not point forward (DESIGN: soles have z up and x forward, so
    /// the other foot is beside it, along y): the sides and the step direction would be
    /// wrong.
    #[error(
        "the sole `{sole}` has its x axis {x_axis:?} (root frame) not forward: {reason}; the gait needs soles with z up and x forward (the feet side by side along their y): add a sole frame (a fixed child link of each foot, z up, x forward) to the URDF and name it in `soles`"
    )]
    SoleNotForward {
        /// The sole's link.
        sole: String,
        /// Its x axis in the root frame.
        x_axis: [f64; 3],
        /// What shows it.
        reason: String,
    },
    /// The CoM is not above the soles with straight legs: no CoM height can be chosen
    /// below it.
    #[error(
        "with straight legs (the zero pose) the CoM is {height:?} m above the soles, not a positive height: no walking height lies below it; the URDF's zero pose must stand the robot upright on its soles"
    )]
    ComNotAboveSoles {
        /// The straight-leg CoM height \[m\].
        height: f64,
    },
    /// The two legs do not meet at a body above both feet.
    #[error("the feet `{left}` and `{right}` hang from each other: no pelvis between them")]
    NoPelvis {
        /// Left foot.
        left: String,
        /// Right foot.
        right: String,
    },
    /// The mirror E could not be derived.
    #[error(transparent)]
    Symmetry(#[from] SymmetryError),
}

/// How a sole was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoleSource {
    /// A URDF link or frame whose name says `sole`, paired left and right by name.
    Named,
    /// Under the ankle, at the lowest point of the foot's collision shapes.
    CollisionGeometry,
    /// A guess: the foot has no collision primitive (only meshes, which egait does not
    /// read, or nothing), so the ankle link's origin is projected down to the bottom of the
    /// box with the foot's mass and inertia.
    Guess,
}

/// One sole, as a spec names it: a link (or frame), plus an offset in its axes when the link
/// itself is not on the ground.
#[derive(Clone, Debug, PartialEq)]
pub struct Sole {
    /// The link (or frame) the sole is on.
    pub link: String,
    /// The sole origin in the link's axes \[m\]; `None`: the link's origin is the sole.
    pub offset: Option<Vec3>,
    /// How it was found.
    pub source: SoleSource,
    /// Pose of the sole frame in the URDF root frame at the zero pose.
    pub pose: Se3,
}

/// The two of something, left and right.
#[derive(Clone, Debug, PartialEq)]
pub struct Sides<T> {
    /// Left.
    pub left: T,
    /// Right.
    pub right: T,
}

/// Where the support polygon came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolygonSource {
    /// The convex hull of the lowest points of the foot's collision shapes.
    CollisionGeometry,
    /// A guess: the footprint of the box with the foot's mass and inertia.
    InertiaBox,
    /// A guess: the foot's inertia is a placeholder (its box would be metres long), so a
    /// footprint of the robot's proportions (15% of its height long, 6% wide).
    Proportions,
}

/// The support polygon of the left sole, in its frame (x forward, y left) \[m\],
/// counter-clockwise, the sole origin strictly inside.
#[derive(Clone, Debug, PartialEq)]
pub struct SolePolygon {
    /// Vertices.
    pub vertices: Vec<(f64, f64)>,
    /// How it was found.
    pub source: PolygonSource,
}

/// A leg: the joints from the pelvis down to the sole, in that order.
#[derive(Clone, Debug, PartialEq)]
pub struct LegChain {
    /// Joint names, hip first.
    pub joints: Vec<String>,
    /// The links each joint moves (its child on the way down).
    pub links: Vec<String>,
}

/// A left/right pair of the mirror E (or a central joint, mirrored onto itself).
#[derive(Clone, Debug, PartialEq)]
pub struct MirrorPair {
    /// The joint.
    pub joint: String,
    /// Its twin (itself for a central joint).
    pub twin: String,
    /// +1: the twin takes the joint's value; -1: its opposite (roll and yaw joints).
    pub sign: f64,
    /// True when the pair came from the joints' positions and axes at the zero pose (no
    /// name told): a spec needs it in `mirror_pairs`.
    pub by_geometry: bool,
}

/// A joint whose zero is outside its URDF position limits, and the target that holds it
/// inside (mirror-consistent: its twin gets the mirrored value).
#[derive(Clone, Debug, PartialEq)]
pub struct HeldJoint {
    /// The joint.
    pub name: String,
    /// Its lower and upper limits \[rad or m\].
    pub limits: (f64, f64),
    /// The held value \[rad or m\].
    pub target: f64,
    /// True when no value is mirror-consistent (a central joint whose sign changes, or twin
    /// limits that are not mirror images of each other): the mirrored step takes the
    /// mirrored value, which leaves the limits.
    pub alternates: bool,
}

/// Something a user should know about the analysis.
#[derive(Clone, Debug, PartialEq)]
pub enum SetupNote {
    /// The sole names say the opposite side of what the geometry says (the sole at +y of
    /// the other, in its axes, is taken as the left one).
    SidesDisagreeWithNames {
        /// The sole taken as left.
        left: String,
        /// The sole taken as right.
        right: String,
    },
    /// The soles are not level at the zero pose \[m\]: the right sole's height in the left
    /// sole frame.
    SolesNotLevel {
        /// The height difference \[m\].
        height: f64,
    },
    /// A leg does not have six joints (the task coordinates need 6 per leg).
    LegJointCount {
        /// Which leg (`left` or `right`).
        leg: &'static str,
        /// Its joint count.
        joints: usize,
    },
    /// The support polygon from the collision shapes did not contain the sole origin, so it
    /// was grown to a small square around it.
    PolygonGrown,
}

/// What a gait spec needs about a robot, found at its zero pose.
#[derive(Clone, Debug)]
pub struct RobotAnalysis {
    /// The URDF's root link.
    pub root_link: String,
    /// The pelvis: the link where the legs meet (the heaviest link of that body).
    pub pelvis: String,
    /// The soles.
    pub soles: Sides<Sole>,
    /// The left sole's support polygon (the right one is its mirror image).
    pub polygon: SolePolygon,
    /// The legs.
    pub legs: Sides<LegChain>,
    /// CoM height above the left sole at the zero pose (straight legs) \[m\].
    pub straight_leg_com_height: f64,
    /// Lateral distance between the soles at the zero pose (the left sole's y in the right
    /// sole frame) \[m\].
    pub foot_separation: f64,
    /// Height of the hip (the first leg joint) above the left sole at the zero pose \[m\].
    pub leg_length: f64,
    /// Mass \[kg\].
    pub mass: f64,
    /// The mirror E, with the pairs found by geometry.
    pub mirror: Mirror,
    /// Every joint's twin and sign, in URDF joint order.
    pub mirror_pairs: Vec<MirrorPair>,
    /// Joints off the legs whose zero is outside their limits, with a target inside.
    pub held_joints: Vec<HeldJoint>,
    /// Remarks.
    pub notes: Vec<SetupNote>,
}

impl RobotAnalysis {
    /// The set-up it proposes, for [`crate::robot::WalkingRobot::new`]: its pelvis and soles,
    /// standard gravity, the mirror pairs found by geometry.
    #[must_use]
    pub fn robot_setup(&self) -> crate::robot::RobotSetup {
        let sole = |s: &Sole| match s.offset {
            None => crate::robot::SoleFrame::Frame(s.link.clone()),
            Some(v) => crate::robot::SoleFrame::Offset { link: s.link.clone(), xyz: [v.x(), v.y(), v.z()] },
        };
        crate::robot::RobotSetup {
            mirror_pairs: self.geometric_pairs(),
            ..crate::robot::RobotSetup::new(&self.pelvis, sole(&self.soles.left), sole(&self.soles.right))
        }
    }

    /// The pairs the names did not give, for the spec's `mirror_pairs` (each once, left
    /// joint first when the names or the side tell).
    pub fn geometric_pairs(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for p in self.mirror_pairs.iter().filter(|p| p.by_geometry && p.joint != p.twin) {
            let pair = (p.joint.clone(), p.twin.clone());
            if !out.iter().any(|(a, b): &(String, String)| *a == pair.1 && *b == pair.0) {
                out.push(pair);
            }
        }
        out
    }
}

/// The z axis of a rotation is up within this (cosine of about 2.6 degrees).
const UPRIGHT: f64 = 0.999;

/// The robot at its zero pose, rooted (fixed) at the URDF root link.
struct ZeroPose<'a> {
    robot: &'a UrdfRobot,
    model: Model,
    data: Data,
    /// Vertical extent of the link origins \[m\]: the robot's size.
    height: f64,
}

impl<'a> ZeroPose<'a> {
    fn new(robot: &'a UrdfRobot) -> Result<ZeroPose<'a>, RbdError> {
        let model = Model::new(robot, &Rooting::fixed(&robot.links[robot.root_link].name))?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &vec![0.0; model.nq()]);
        let z = (0..model.frames().len()).map(|f| frame_pose(&model, &data, f).trans.z());
        let (lo, hi) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| (lo.min(z), hi.max(z)));
        Ok(ZeroPose { robot, model, data, height: (hi - lo).max(1e-3) })
    }

    /// Pose of URDF link `link` (its frame) in the root frame.
    fn link_pose(&self, link: usize) -> Se3 {
        frame_pose(&self.model, &self.data, link)
    }

    /// The URDF links welded into `body`.
    fn links_of(&self, body: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.model.frames().len()).filter(move |&f| self.model.frames()[f].body == body)
    }

    /// The lowest-point candidates of `body`'s collision primitives (root frame), or `None`
    /// when it has none (meshes only, or no geometry).
    fn shape_points(&self, body: usize) -> Option<Vec<Vec3>> {
        let mut points = Vec::new();
        for l in self.links_of(body) {
            let pose = self.link_pose(l);
            for c in &self.robot.links[l].collisions {
                points.extend(shape_points(&pose, c).unwrap_or_default());
            }
        }
        (!points.is_empty()).then_some(points)
    }

    /// The lowest point of `body` \[m, root frame\]: its collision primitives, else the
    /// lowest of its link origins and its CoM (what finds the feet: a body's inertia can be
    /// a placeholder, e.g. unit inertias on every link of a toy model).
    fn lowest_z(&self, body: usize) -> f64 {
        if let Some(p) = self.shape_points(body) {
            return p.iter().map(|p| p.z()).fold(f64::INFINITY, f64::min);
        }
        self.origins_and_com_z(body)
    }

    fn origins_and_com_z(&self, body: usize) -> f64 {
        let body_pose = self.data.o_m_i[body];
        let mut z = self.links_of(body).map(|l| self.link_pose(l).trans.z()).fold(f64::INFINITY, f64::min);
        if self.model.inertias()[body].mass > 0.0 {
            z = z.min(body_pose.act_point(self.model.inertias()[body].com()).z());
        }
        z
    }

    /// The box with `body`'s mass and inertia in the axes of `body_m_frame`, when it is
    /// plausible: every side under 30% of the robot's height (placeholder inertias give
    /// boxes of metres).
    fn plausible_inertia_box(&self, body: usize, body_m_frame: &Se3) -> Option<(Vec3, Vec3)> {
        inertia_box(&self.model.inertias()[body], body_m_frame)
            .filter(|(_, sides)| sides.max_abs() < 0.3 * self.height)
    }

    /// A guess of the lowest point of a foot without collision primitives: the lowest of its
    /// link origins, its CoM and the bottom of its (plausible) inertia box, in the root frame.
    fn guessed_bottom_z(&self, body: usize) -> f64 {
        let mut z = self.origins_and_com_z(body);
        let body_m_root = self.data.o_m_i[body].inverse();
        if let Some((c, sides)) = self.plausible_inertia_box(body, &body_m_root) {
            z = z.min(c.z() - 0.5 * sides.z());
        }
        z
    }

    /// True when `a` is `b` or one of its ancestors.
    fn is_ancestor(&self, a: usize, b: usize) -> bool {
        self.model.in_subtree(a, b)
    }
}

/// Which side a name says, from the spellings `symmetry` pairs (`l_`, `L`, `left`, `_l`, ...):
/// the side whose swap gives the other side's spelling.
fn named_side(name: &str, others: &[&str]) -> Option<bool> {
    let twin = mirror_name(name, others.iter().copied())?;
    let lower = name.to_lowercase();
    let twin_lower = twin.to_lowercase();
    // The first byte where the two names differ is the side letter (or word).
    let k = lower.bytes().zip(twin_lower.bytes()).position(|(a, b)| a != b)?;
    match (lower.as_bytes()[k], twin_lower.as_bytes()[k]) {
        (b'l', b'r') => Some(true),
        (b'r', b'l') => Some(false),
        _ => None,
    }
}

/// Sole frames named `*sole*` that pair up by name, z up: the lowest such pair.
fn named_soles(zp: &ZeroPose) -> Option<(usize, usize)> {
    let names: Vec<&str> = zp.robot.links.iter().map(|l| l.name.as_str()).collect();
    let mut best: Option<(usize, usize, f64)> = None;
    for (a, name) in names.iter().enumerate() {
        if !name.to_lowercase().contains("sole") {
            continue;
        }
        let Some(twin) = mirror_name(name, names.iter().copied()) else { continue };
        let Some(b) = names.iter().position(|n| *n == twin) else { continue };
        let (pa, pb) = (zp.link_pose(a), zp.link_pose(b));
        let upright = pa.rot.column(2).z() > UPRIGHT && pb.rot.column(2).z() > UPRIGHT;
        let apart = zp.model.frames()[a].body != zp.model.frames()[b].body;
        let z = pa.trans.z().max(pb.trans.z());
        if upright && apart && best.is_none_or(|(_, _, bz)| z < bz - 1e-9) {
            best = Some((a, b, z));
        }
    }
    best.map(|(a, b, _)| (a, b))
}

/// The two feet as bodies: the lowest body, and the lowest body on the other side of the
/// sagittal plane (y of the root frame) that is not on the first one's branch.
fn lowest_feet(zp: &ZeroPose) -> Result<(usize, usize), SetupError> {
    let nb = zp.model.n_bodies();
    let low: Vec<f64> = (0..nb).map(|b| zp.lowest_z(b)).collect();
    let y = |b: usize| zp.data.o_m_i[b].trans.y();
    let order = |cands: &mut Vec<usize>| cands.sort_by(|&a, &b| low[a].total_cmp(&low[b]));
    let mut all: Vec<usize> = (1..nb).collect();
    order(&mut all);
    let first =
        *all.first().ok_or_else(|| SetupError::NoFeet { reason: "the robot has no moving joint".into() })?;
    if y(first).abs() < 1e-6 {
        return Err(SetupError::NoFeet {
            reason: format!(
                "the lowest body `{}` is on the sagittal plane (y = 0)",
                zp.model.body_names()[first]
            ),
        });
    }
    let second = all
        .iter()
        .copied()
        .find(|&b| y(b) * y(first) < 0.0 && !zp.is_ancestor(b, first) && !zp.is_ancestor(first, b))
        .ok_or_else(|| SetupError::NoFeet {
            reason: format!(
                "no body on the other side of the lowest one, `{}`",
                zp.model.body_names()[first]
            ),
        })?;
    Ok((first, second))
}

/// A sole on foot body `body`: from its collision primitives, or a guess from its inertia.
fn sole_on_foot(zp: &ZeroPose, body: usize) -> Result<Sole, SetupError> {
    // The link whose axes carry the offset: the body's own link if upright, else any
    // upright link welded to it.
    let name_link = zp.model.frames().iter().position(|f| f.name == zp.model.body_names()[body]).unwrap_or(0);
    let link = std::iter::once(name_link)
        .chain(zp.links_of(body))
        .find(|&l| zp.link_pose(l).rot.column(2).z() > UPRIGHT)
        .ok_or_else(|| SetupError::TiltedFoot {
            foot: zp.model.body_names()[body].clone(),
            z_axis: zp.link_pose(name_link).rot.column(2).0,
        })?;
    let link_pose = zp.link_pose(link);
    // The ankle: the origin of the joint that moves the foot (the body frame).
    let ankle = zp.data.o_m_i[body].trans;
    let (point, source) = match zp.shape_points(body) {
        Some(points) => {
            let z = points.iter().map(|p| p.z()).fold(f64::INFINITY, f64::min);
            let touching: Vec<[f64; 2]> =
                points.iter().filter(|p| p.z() < z + CONTACT_TOLERANCE).map(|p| [p.x(), p.y()]).collect();
            let hull = convex_hull(&touching, HullTolerance::FOOTPRINT);
            // Under the ankle when that is well inside the footprint, else its centre.
            let margin = 0.1 * hull_inradius_bound(&hull);
            let under = if hull.len() >= 3 && edge_line_depth(&hull, [ankle.x(), ankle.y()]) > margin {
                [ankle.x(), ankle.y()]
            } else if hull.len() >= 3 {
                centroid(&hull)
            } else {
                [ankle.x(), ankle.y()]
            };
            (Vec3::new(under[0], under[1], z), SoleSource::CollisionGeometry)
        }
        None => (Vec3::new(ankle.x(), ankle.y(), zp.guessed_bottom_z(body)), SoleSource::Guess),
    };
    let offset = link_pose.act_inv_point(point);
    Ok(Sole {
        link: zp.robot.links[link].name.clone(),
        offset: Some(offset),
        source,
        pose: Se3::new(link_pose.rot, point),
    })
}

/// The x axes of soles in a pair within this of each other (cosine of about 10 degrees).
const SAME_HEADING: f64 = 0.985;

/// Refuses soles whose x axis is not forward: the two x axes must agree, and each sole
/// must see the other beside it (more along its y than along its x), as feet stand side by
/// side at the zero pose. A sole yawed by 90 degrees fails the second test; one foot
/// turned against the other fails the first.
fn soles_face_forward(a: &Sole, b: &Sole) -> Result<(), SetupError> {
    let (xa, xb) = (a.pose.rot.column(0), b.pose.rot.column(0));
    if xa.dot(xb) < SAME_HEADING {
        return Err(SetupError::SoleNotForward {
            sole: b.link.clone(),
            x_axis: xb.0,
            reason: format!(
                "it is {:.0} degrees from the x axis of the other sole `{}`, {:?}",
                xa.dot(xb).clamp(-1.0, 1.0).acos().to_degrees(),
                a.link,
                xa.0
            ),
        });
    }
    for (this, other) in [(a, b), (b, a)] {
        let d = this.pose.act_inv_point(other.pose.trans);
        if d.y().abs() <= d.x().abs() {
            return Err(SetupError::SoleNotForward {
                sole: this.link.clone(),
                x_axis: this.pose.rot.column(0).0,
                reason: format!(
                    "the other sole `{}` is at ({:.4}, {:.4}) m in its axes, ahead or behind rather than beside it",
                    other.link,
                    d.x(),
                    d.y()
                ),
            });
        }
    }
    Ok(())
}

/// Marks the URDF links on the tree path between the links named `a` and `b` (both
/// included), by link index; all false when either is not a link.
fn urdf_path_between(robot: &UrdfRobot, a: &str, b: &str) -> Vec<bool> {
    let mut on_path = vec![false; robot.links.len()];
    if let (Some(a), Some(b)) = (robot.link_index(a), robot.link_index(b)) {
        let (links, _joints) = tree_path::path(robot, &tree_path::parent_joints(robot), a, b);
        for l in links {
            on_path[l] = true;
        }
    }
    on_path
}

/// Half the smaller side of the hull's bounding box: a bound on its inradius, to scale a
/// margin by.
fn hull_inradius_bound(hull: &[[f64; 2]]) -> f64 {
    if hull.is_empty() {
        return 0.0;
    }
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in hull {
        lo = (lo.0.min(p[0]), lo.1.min(p[1]));
        hi = (hi.0.max(p[0]), hi.1.max(p[1]));
    }
    0.5 * (hi.0 - lo.0).min(hi.1 - lo.1)
}

/// The left sole's support polygon, in its frame.
fn sole_polygon(zp: &ZeroPose, sole: &Sole, body: usize, notes: &mut Vec<SetupNote>) -> SolePolygon {
    let to_sole = sole.pose.inverse();
    if let Some(points) = zp.shape_points(body) {
        let local: Vec<Vec3> = points.iter().map(|&p| to_sole.act_point(p)).collect();
        let z = local.iter().map(|p| p.z()).fold(f64::INFINITY, f64::min);
        let touching: Vec<[f64; 2]> =
            local.iter().filter(|p| p.z() < z + CONTACT_TOLERANCE).map(|p| [p.x(), p.y()]).collect();
        let mut hull = convex_hull(&touching, HullTolerance::FOOTPRINT);
        if hull.len() >= 3 {
            let size = hull_inradius_bound(&hull);
            if edge_line_depth(&hull, [0.0, 0.0]) <= 0.05 * size {
                let r = 0.25 * size.max(0.01);
                hull.extend([[-r, -r], [r, -r], [r, r], [-r, r]]);
                hull = convex_hull(&hull, HullTolerance::FOOTPRINT);
                notes.push(SetupNote::PolygonGrown);
            }
            let vertices = hull.iter().map(|&[x, y]| (x, y)).collect();
            return SolePolygon { vertices, source: PolygonSource::CollisionGeometry };
        }
    }
    // The footprint of the foot's inertia box, made to hold the sole origin well inside; for
    // a placeholder inertia, a foot of the robot's proportions (length 15% of its height,
    // width 6%, a third of it behind the ankle).
    let body_m_sole = zp.data.o_m_i[body].inverse() * sole.pose;
    let proportional =
        (Vec3::new(0.025 * zp.height, 0.0, 0.0), Vec3::new(0.15 * zp.height, 0.06 * zp.height, 0.0));
    let (source, (c, sides)) = match zp.plausible_inertia_box(body, &body_m_sole) {
        Some(b) => (PolygonSource::InertiaBox, b),
        None => (PolygonSource::Proportions, proportional),
    };
    let (hx, hy) = (0.5 * sides.x().max(0.02), 0.5 * sides.y().max(0.02));
    let x0 = (c.x() - hx).min(-0.25 * hx);
    let x1 = (c.x() + hx).max(0.25 * hx);
    let y0 = (c.y() - hy).min(-0.25 * hy);
    let y1 = (c.y() + hy).max(0.25 * hy);
    SolePolygon { vertices: vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)], source }
}

/// The deepest body that is an ancestor of both `a` and `b`.
fn common_ancestor(model: &Model, a: usize, b: usize) -> usize {
    let mut c = a;
    while !model.in_subtree(c, b) {
        c = model.parents()[c];
    }
    c
}

/// The leg from `pelvis` (excluded) down to `foot`.
fn leg_chain(model: &Model, pelvis: usize, foot: usize) -> LegChain {
    let mut bodies = Vec::new();
    let mut b = foot;
    while b != pelvis && b != usize::MAX {
        bodies.push(b);
        b = model.parents()[b];
    }
    bodies.reverse();
    LegChain {
        joints: bodies.iter().map(|&b| model.joints()[model.body_q_indices()[b]].name.clone()).collect(),
        links: bodies.iter().map(|&b| model.body_names()[b].clone()).collect(),
    }
}

/// Joint pairs the names do not tell, found by geometry: a joint's mirror image through the
/// root frame's y = 0 plane lands on another joint's position (within 1 mm and 1%), with a
/// parallel axis.
fn geometric_pairs(zp: &ZeroPose) -> Vec<(String, String)> {
    let m = &zp.model;
    let names: Vec<&str> = m.joint_names().collect();
    let lonely: Vec<usize> =
        (0..names.len()).filter(|&j| mirror_name(names[j], names.iter().copied()).is_none()).collect();
    let place = |j: usize| {
        let b = m.joints()[j].body;
        (zp.data.o_m_i[b].trans, zp.data.o_m_i[b].rot * m.joint_models()[b].axis)
    };
    let mut pairs = Vec::new();
    let mut taken = vec![false; names.len()];
    for &j in &lonely {
        let (p, a) = place(j);
        if taken[j] || p.y().abs() < 1e-3 {
            continue;
        }
        let mirrored = Vec3::new(p.x(), -p.y(), p.z());
        let best = lonely
            .iter()
            .copied()
            .filter(|&k| k != j && !taken[k])
            .map(|k| (k, (place(k).0 - mirrored).norm()))
            .filter(|&(k, d)| {
                d < 1e-3 + 0.01 * p.norm()
                    && (Vec3::new(a.x(), -a.y(), a.z()).dot(place(k).1).abs() - 1.0).abs() < 1e-3
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, _)) = best {
            taken[j] = true;
            taken[k] = true;
            // Left first: the joint at +y of the root frame.
            if p.y() > 0.0 {
                pairs.push((names[j].to_owned(), names[k].to_owned()))
            } else {
                pairs.push((names[k].to_owned(), names[j].to_owned()))
            }
        }
    }
    pairs
}

/// The held value of joint `j`: inside its limits and, mirrored, inside its twin's, nearest
/// to zero, a margin inside (5% of the range, at most 0.05).
fn held_value(lo: f64, hi: f64, twin_lo: f64, twin_hi: f64, sign: f64) -> Option<f64> {
    let (tl, th) = if sign > 0.0 { (twin_lo, twin_hi) } else { (-twin_hi, -twin_lo) };
    let (a, b) = (lo.max(tl), hi.min(th));
    if a > b {
        return None;
    }
    let margin = (0.05 * (b - a)).min(0.05);
    let v = 0.0f64.clamp(a + margin, b - margin);
    // Three decimals, rounded towards the inside.
    let r = if v > 0.0 { (v * 1000.0).ceil() / 1000.0 } else { (v * 1000.0).floor() / 1000.0 };
    Some(if r >= a && r <= b { r } else { v })
}

/// Joints off the legs whose zero is outside their limits, each with a mirror-consistent
/// target inside (twins listed together).
fn held_joints(model: &Model, mirror: &Mirror, legs: &Sides<LegChain>) -> Vec<HeldJoint> {
    let on_leg = |name: &str| legs.left.joints.iter().chain(&legs.right.joints).any(|j| j == name);
    let limits = |j: usize| model.joints()[j].limits.map(|l| (l.lower, l.upper));
    let mut out: Vec<HeldJoint> = Vec::new();
    for j in 0..model.nq() {
        let name = &model.joints()[j].name;
        let t = mirror.twin[j];
        let s = mirror.sign[j];
        let (Some((lo, hi)), false) = (limits(j), on_leg(name)) else { continue };
        let twin_out = limits(t).is_some_and(|(a, b)| !(a..=b).contains(&0.0));
        if ((lo..=hi).contains(&0.0) && !twin_out) || out.iter().any(|h| h.name == *name) {
            continue;
        }
        let (tlo, thi) = limits(t).unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        let own = |lo: f64, hi: f64| held_value(lo, hi, lo, hi, 1.0).unwrap_or(0.5 * (lo + hi));
        match held_value(lo, hi, tlo, thi, s) {
            Some(v) if !(t == j && s < 0.0) => {
                out.push(HeldJoint { name: name.clone(), limits: (lo, hi), target: v, alternates: false });
                if t != j {
                    let twin = model.joints()[t].name.clone();
                    out.push(HeldJoint { name: twin, limits: (tlo, thi), target: s * v, alternates: false });
                }
            }
            // No value is its own mirror image (a central roll or yaw joint), or the twin's
            // limits are not the mirror image of the joint's: each is held inside its own
            // limits, and the mirrored step takes the mirrored values.
            _ => {
                out.push(HeldJoint {
                    name: name.clone(),
                    limits: (lo, hi),
                    target: own(lo, hi),
                    alternates: true,
                });
                if t != j {
                    let twin = model.joints()[t].name.clone();
                    out.push(HeldJoint {
                        name: twin,
                        limits: (tlo, thi),
                        target: own(tlo, thi),
                        alternates: true,
                    });
                }
            }
        }
    }
    out
}

/// Analyses `robot` at its zero pose for walking (see the module docs).
pub fn analyse(robot: &UrdfRobot) -> Result<RobotAnalysis, SetupError> {
    let zp = ZeroPose::new(robot)?;
    let m = &zp.model;
    let mut notes = Vec::new();
    let body_of = |frame: usize| m.frames()[frame].body;

    // The soles, and the foot bodies they stand on.
    let (mut a, mut b, a_body, b_body) = match named_soles(&zp) {
        Some((fa, fb)) => {
            let named = |f: usize| Sole {
                link: robot.links[f].name.clone(),
                offset: None,
                source: SoleSource::Named,
                pose: zp.link_pose(f),
            };
            (named(fa), named(fb), body_of(fa), body_of(fb))
        }
        None => {
            let (fa, fb) = lowest_feet(&zp)?;
            (sole_on_foot(&zp, fa)?, sole_on_foot(&zp, fb)?, fa, fb)
        }
    };
    soles_face_forward(&a, &b)?;
    // Left is the sole at +y of the other, in that other's axes (what the gait needs).
    let (mut left_body, mut right_body) = (a_body, b_body);
    if b.pose.act_inv_point(a.pose.trans).y() < 0.0 {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut left_body, &mut right_body);
    }
    let (left, right) = (a, b);
    let link_names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    if named_side(&left.link, &link_names) == Some(false) {
        notes.push(SetupNote::SidesDisagreeWithNames { left: left.link.clone(), right: right.link.clone() });
    }

    // Where the legs meet.
    let pelvis_body = common_ancestor(m, left_body, right_body);
    if pelvis_body == left_body || pelvis_body == right_body {
        return Err(SetupError::NoPelvis { left: left.link.clone(), right: right.link.clone() });
    }
    // Of the links welded into that body, the one on the URDF path between the soles
    // (what a reader expects and what `spec::validate` names), else the heaviest.
    let on_path = urdf_path_between(robot, &left.link, &right.link);
    let heaviest = |links: &mut dyn Iterator<Item = usize>| {
        links.max_by(|&x, &y| robot.links[x].inertia.mass.total_cmp(&robot.links[y].inertia.mass))
    };
    let pelvis =
        heaviest(&mut zp.links_of(pelvis_body).filter(|&l| on_path.get(l).copied().unwrap_or(false)))
            .or_else(|| heaviest(&mut zp.links_of(pelvis_body)))
            .map_or_else(|| m.body_names()[pelvis_body].clone(), |l| robot.links[l].name.clone());
    let legs =
        Sides { left: leg_chain(m, pelvis_body, left_body), right: leg_chain(m, pelvis_body, right_body) };
    for (leg, chain) in [("left", &legs.left), ("right", &legs.right)] {
        if chain.joints.len() != 6 {
            notes.push(SetupNote::LegJointCount { leg, joints: chain.joints.len() });
        }
    }

    // Heights and distances at the zero pose, in the sole frames.
    let mut data = Data::new(m);
    let com = center_of_mass(m, &mut data, &vec![0.0; m.nq()]);
    let straight_leg_com_height = left.pose.act_inv_point(com).z();
    let in_right = right.pose.act_inv_point(left.pose.trans);
    let level = left.pose.act_inv_point(right.pose.trans).z();
    if level.abs() > 1e-3 {
        notes.push(SetupNote::SolesNotLevel { height: level });
    }
    let hip = m
        .joints()
        .iter()
        .find(|j| Some(&j.name) == legs.left.joints.first())
        .map(|j| zp.data.o_m_i[j.body].trans);
    let leg_length = hip.map_or(straight_leg_com_height, |h| left.pose.act_inv_point(h).z());

    let polygon = sole_polygon(&zp, &left, left_body, &mut notes);

    // The mirror E: names, then geometry for the joints the names leave alone.
    let extra = geometric_pairs(&zp);
    let mirror = Mirror::from_urdf(robot, &extra)?;
    let names: Vec<&str> = m.joint_names().collect();
    let by_geometry = |j: &str| extra.iter().any(|(x, y)| x == j || y == j);
    let mirror_pairs = (0..names.len())
        .map(|j| MirrorPair {
            joint: names[j].to_owned(),
            twin: names[mirror.twin[j]].to_owned(),
            sign: mirror.sign[j],
            by_geometry: by_geometry(names[j]),
        })
        .collect();
    let held_joints = held_joints(m, &mirror, &legs);

    Ok(RobotAnalysis {
        root_link: robot.links[robot.root_link].name.clone(),
        pelvis,
        soles: Sides { left, right },
        polygon,
        legs,
        straight_leg_com_height,
        foot_separation: in_right.y(),
        leg_length,
        mass: m.total_mass(),
        mirror,
        mirror_pairs,
        held_joints,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_rbd::robots::ROMEO_URDF;
    use std::path::PathBuf;

    fn robot(path: &str) -> UrdfRobot {
        let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/robots").join(path);
        UrdfRobot::from_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    #[test]
    fn romeo_soles_pelvis_and_legs_come_from_its_named_frames() {
        // Proves the named-sole path on the embedded ROMEO: l_sole/r_sole, the pelvis
        // `body` where the legs meet, six joints per leg hip first, and the figures the
        // project measured (CoM 0.704 m above the soles with straight legs).
        let s = analyse(&UrdfRobot::from_str(ROMEO_URDF).unwrap()).unwrap();
        assert_eq!((s.soles.left.link.as_str(), s.soles.right.link.as_str()), ("l_sole", "r_sole"));
        assert_eq!(s.pelvis, "body");
        assert_eq!(
            s.legs.left.joints,
            ["LHipYaw", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"]
        );
        assert_eq!(s.legs.right.joints.len(), 6);
        assert!((s.straight_leg_com_height - 0.704).abs() < 1e-3, "{}", s.straight_leg_com_height);
        assert!(s.foot_separation > 0.05 && s.foot_separation < 0.3, "{}", s.foot_separation);
        assert!(s.notes.is_empty(), "{:?}", s.notes);
        // Roll and yaw joints change sign in the mirror, pitch joints keep it.
        let pair = |j: &str| s.mirror_pairs.iter().find(|p| p.joint == j).unwrap().clone();
        assert_eq!((pair("LHipRoll").twin.as_str(), pair("LHipRoll").sign), ("RHipRoll", -1.0));
        assert_eq!(pair("LKneePitch").sign, 1.0);
        assert!(s.geometric_pairs().is_empty(), "ROMEO's names pair every joint");
    }

    /// ROMEO with `edit` applied to its URDF text (which must contain `from`).
    fn romeo_with(from: &str, to: &str) -> UrdfRobot {
        assert!(ROMEO_URDF.contains(from), "{from:?} not in ROMEO");
        UrdfRobot::from_str(&ROMEO_URDF.replacen(from, to, 1)).unwrap()
    }

    #[test]
    fn the_pelvis_is_the_link_of_its_body_on_the_path_between_the_soles() {
        // Proves the pick prefers the link on the URDF path between the soles over a
        // heavier link welded to the same body: ROMEO's root `base_link` (fixed above
        // `body`) made 50 kg, and a 50 kg `battery` fixed below `body`, leave `body`.
        let heavy = r#"<link name="base_link"><inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;
        let s = analyse(&romeo_with(r#"<link name="base_link"/>"#, heavy)).unwrap();
        assert_eq!(s.pelvis, "body");
        let battery = r#"<link name="battery"><inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="battery_joint" type="fixed"><parent link="body"/><child link="battery"/><origin xyz="0 0 -0.1"/></joint>
  <link name="base_link"/>"#;
        let s = analyse(&romeo_with(r#"<link name="base_link"/>"#, battery)).unwrap();
        assert_eq!(s.pelvis, "body");
    }

    #[test]
    fn soles_whose_x_is_not_forward_are_refused() {
        // Proves a sole frame yawed by 90 degrees (x sideways: the other foot is ahead of
        // it, not beside it) and a single sole turned backward (the two x axes disagree)
        // are each a SetupError naming the sole and asking for a frame with x forward,
        // instead of a spec that fails its load-back or has its sides swapped.
        let yawed = |text: &str, joint: &str, yaw: &str| {
            let at = text.find(&format!("<joint name=\"{joint}\"")).unwrap();
            let rpy = at + text[at..].find("rpy=\"0 0 0\"").unwrap();
            format!("{}rpy=\"0 0 {yaw}\"{}", &text[..rpy], &text[rpy + 11..])
        };
        let both = yawed(&yawed(ROMEO_URDF, "l_sole_joint", "1.5708"), "r_sole_joint", "1.5708");
        let e = analyse(&UrdfRobot::from_str(&both).unwrap()).unwrap_err();
        let m = e.to_string();
        assert!(matches!(e, SetupError::SoleNotForward { .. }), "{m}");
        assert!(m.contains("ahead or behind rather than beside it") && m.contains("x forward"), "{m}");
        let one = yawed(ROMEO_URDF, "r_sole_joint", "3.14159");
        let e = analyse(&UrdfRobot::from_str(&one).unwrap()).unwrap_err();
        let m = e.to_string();
        assert!(matches!(e, SetupError::SoleNotForward { .. }), "{m}");
        assert!(m.contains("180 degrees from the x axis of the other sole"), "{m}");
    }

    #[test]
    fn g1_soles_come_from_the_contact_spheres_under_the_ankle() {
        // Proves the collision path: G1 has no sole frame; its ankle roll links carry four
        // 5 mm spheres whose centres are 0.03 m below the link origin, so the sole is that
        // link plus (0, 0, -0.035), and the polygon is the hull of the sphere bottoms.
        let s = analyse(&robot("g1/g1_29dof_rev_1_0.urdf")).unwrap();
        assert_eq!(s.soles.left.link, "left_ankle_roll_link");
        assert_eq!(s.soles.right.link, "right_ankle_roll_link");
        assert_eq!(s.soles.left.source, SoleSource::CollisionGeometry);
        let o = s.soles.left.offset.unwrap();
        assert!(o.x().abs() < 1e-12 && o.y().abs() < 1e-12 && (o.z() + 0.035).abs() < 1e-12, "{o:?}");
        assert_eq!(s.polygon.source, PolygonSource::CollisionGeometry);
        let mut v = s.polygon.vertices.clone();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let expected = [(-0.05, -0.025), (-0.05, 0.025), (0.12, -0.03), (0.12, 0.03)];
        for (got, want) in v.iter().zip(expected) {
            assert!((got.0 - want.0).abs() < 1e-9 && (got.1 - want.1).abs() < 1e-9, "{v:?}");
        }
        assert_eq!(s.pelvis, "pelvis");
        assert_eq!(s.legs.left.joints[0], "left_hip_pitch_joint");
        assert_eq!(s.legs.left.joints.len(), 6);
        assert!(s.straight_leg_com_height > 0.5 && s.straight_leg_com_height < 0.8);
    }

    #[test]
    fn talos_uses_its_sole_links_and_guesses_the_polygon_from_the_foot_inertia() {
        // Proves a named sole with a mesh-only foot: the sole is the URDF's, the polygon a
        // box guess that holds the sole origin; the CoM is 0.928 m above the soles.
        let s = analyse(&robot("talos/talos_reduced.urdf")).unwrap();
        assert_eq!(s.soles.left.link, "left_sole_link");
        assert_eq!(s.soles.left.offset, None);
        assert_eq!(s.pelvis, "base_link");
        assert_eq!(s.polygon.source, PolygonSource::InertiaBox);
        let vertices: Vec<[f64; 2]> = s.polygon.vertices.iter().map(|&(x, y)| [x, y]).collect();
        assert!(edge_line_depth(&vertices, [0.0, 0.0]) > 0.01);
        assert!((s.straight_leg_com_height - 0.928).abs() < 2e-3, "{}", s.straight_leg_com_height);
        assert!((s.foot_separation - 0.17).abs() < 1e-9, "{}", s.foot_separation);
        assert_eq!(s.legs.right.joints[5], "leg_right_6_joint");
    }

    #[test]
    fn icub_sides_come_from_the_sole_axes_though_its_root_x_points_backward() {
        // Proves left is read in the sole axes, not the root's: iCub's root link has x
        // backward, so `l_sole` is at -y of the root frame, yet +y of `r_sole` in its axes;
        // and the elbows, whose range [0.096, 1.85] excludes 0, are held inside it.
        let s = analyse(&robot("icub/icub_reduced.urdf")).unwrap();
        assert_eq!((s.soles.left.link.as_str(), s.soles.right.link.as_str()), ("l_sole", "r_sole"));
        assert!(s.soles.left.pose.trans.y() < 0.0, "root x backward");
        assert!(s.foot_separation > 0.1, "{}", s.foot_separation);
        assert!(s.notes.is_empty(), "{:?}", s.notes);
        let elbows: Vec<_> = s.held_joints.iter().map(|h| (h.name.as_str(), h.target)).collect();
        assert_eq!(elbows, [("l_elbow", 0.146), ("r_elbow", 0.146)]);
    }

    #[test]
    fn joints_whose_twin_limits_are_not_mirror_images_are_each_held_inside_their_own() {
        // Proves the fallback: simple_humanoid's shoulder roll joints both have limits
        // [0.0087, 2.87] though the mirror changes their sign, so no pair of values is its own
        // mirror image; each is held inside its own limits, and flagged.
        let s = analyse(&robot("simple_humanoid/simple_humanoid.urdf")).unwrap();
        for name in ["RARM_SHOULDER_R", "LARM_SHOULDER_R"] {
            let h = s.held_joints.iter().find(|h| h.name == name).unwrap_or_else(|| panic!("{name}"));
            assert!(h.target > h.limits.0 && h.target < h.limits.1 && h.alternates, "{h:?}");
        }
    }

    #[test]
    fn a_robot_with_side_names_erased_pairs_its_joints_by_geometry() {
        // Proves the mirror needs no names: ROMEO with every `L`/`R` joint prefix renamed
        // to `A`/`B` gets its pairs (and signs) from positions and axes, the same as by name.
        let renamed = ROMEO_URDF.replace("\"L", "\"A").replace("\"R", "\"B");
        let s = analyse(&UrdfRobot::from_str(&renamed).unwrap()).unwrap();
        let by_name = analyse(&UrdfRobot::from_str(ROMEO_URDF).unwrap()).unwrap();
        assert_eq!(s.mirror.sign, by_name.mirror.sign);
        assert_eq!(s.mirror.twin, by_name.mirror.twin);
        assert!(s.geometric_pairs().iter().any(|(a, b)| a == "AHipRoll" && b == "BHipRoll"));
        assert_eq!(s.legs.left.joints[0], "AHipYaw");
    }

    #[test]
    fn held_values_sit_inside_both_limits_and_mirror_onto_each_other() {
        // Proves the held value is inside the joint's limits and, mirrored, inside its
        // twin's: iCub-like elbows [0.096, 1.85] with sign +1 hold 0.097 or more.
        let v = held_value(0.096, 1.85, 0.096, 1.85, 1.0).unwrap();
        assert!(v > 0.096 && v < 0.2, "{v}");
        // A roll pair with mirrored limits: the twin takes -v, inside its limits.
        let w = held_value(0.2, 1.0, -1.0, -0.2, -1.0).unwrap();
        assert!(w >= 0.2 && -w <= -0.2);
        // Disjoint limits: no mirror-consistent value.
        assert_eq!(held_value(0.2, 1.0, 0.2, 1.0, -1.0), None);
    }
}
