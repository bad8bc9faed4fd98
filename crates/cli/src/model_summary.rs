//! `egait model`: what a URDF holds, as the dynamics sees it.

use crate::exit::CliError;
use egait_gait::setup::{PolygonSource, SetupNote, Sole, SoleSource, analyse};
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Data, JointKind, Model, Rooting, center_of_mass, frame_pose};
use std::fmt::Write;
use std::path::Path;

/// Loads the URDF (or the embedded ROMEO) and renders its summary.
pub fn run(urdf: Option<&Path>) -> Result<String, CliError> {
    let robot_err = |source| CliError::Robot { path: urdf.map(Path::to_owned), source };
    let (robot, origin) = match urdf {
        Some(path) => (UrdfRobot::from_file(path).map_err(robot_err)?, path.display().to_string()),
        None => (
            UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).map_err(robot_err)?,
            "embedded ROMEO (assets/romeo/romeo_small.urdf)".to_owned(),
        ),
    };
    let root = robot.links[robot.root_link].name.clone();
    let model = Model::new(&robot, &Rooting::fixed(&root)).map_err(robot_err)?;
    let mut text = render(&model, &origin);
    text.push_str(&walking_setup(&robot));
    Ok(text)
}

fn num(v: f64) -> String {
    format!("{v:.4}")
}

fn sole_line(sole: &Sole) -> String {
    let how = match sole.source {
        SoleSource::Named => "a link named *sole*",
        SoleSource::CollisionGeometry => "under the ankle, lowest point of the foot's collision shapes",
        SoleSource::Guess => {
            "A GUESS: the ankle origin projected down to the lowest of the foot's link origins, CoM and inertia box (no collision primitive)"
        }
    };
    let p = sole.pose.trans;
    let at = format!("at [{}, {}, {}] m in the root frame", num(p.x()), num(p.y()), num(p.z()));
    match sole.offset {
        None => format!("Frame(\"{}\")  ({how}; {at})", sole.link),
        Some(o) => format!(
            "Offset(link: \"{}\", xyz: ({}, {}, {}))  ({how}; {at})",
            sole.link,
            num(o.x()),
            num(o.y()),
            num(o.z())
        ),
    }
}

/// What a gait spec needs about the robot (`egait_gait::setup`), or why it could not be found.
fn walking_setup(robot: &UrdfRobot) -> String {
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "walking set-up (zero pose; `egait init URDF` writes a starter spec from it):");
    let s = match analyse(robot) {
        Ok(s) => s,
        Err(e) => {
            let _ = writeln!(w, "  not found: {e}");
            return out;
        }
    };
    let _ = writeln!(w, "  pelvis: {} (where the leg chains meet)", s.pelvis);
    let _ = writeln!(w, "  soles:");
    let _ = writeln!(w, "    left:  {}", sole_line(&s.soles.left));
    let _ = writeln!(w, "    right: {}", sole_line(&s.soles.right));
    let how = match s.polygon.source {
        PolygonSource::CollisionGeometry => "hull of the foot's lowest collision points",
        PolygonSource::InertiaBox => {
            "A GUESS: footprint of the foot's inertia box (collision meshes are not read)"
        }
        PolygonSource::Proportions => {
            "A GUESS: a foot of the robot's proportions (no collision primitive, placeholder inertia)"
        }
    };
    let v: Vec<String> =
        s.polygon.vertices.iter().map(|(x, y)| format!("({}, {})", num(*x), num(*y))).collect();
    let _ = writeln!(w, "  sole polygon (left sole frame, m; {how}): [{}]", v.join(", "));
    let _ = writeln!(
        w,
        "  CoM height with straight legs: {} m above the left sole (a gait's com_height must stay below it)",
        num(s.straight_leg_com_height)
    );
    let _ = writeln!(
        w,
        "  foot separation: {} m (the left sole's y in the right sole frame)",
        num(s.foot_separation)
    );
    let _ = writeln!(w, "  hip height above the sole: {} m", num(s.leg_length));
    let _ = writeln!(w, "  leg chains (pelvis -> sole):");
    for (side, leg, sole) in [("left", &s.legs.left, &s.soles.left), ("right", &s.legs.right, &s.soles.right)]
    {
        let _ = writeln!(w, "    {side:<5}  {} -> {} -> {}", s.pelvis, leg.joints.join(" -> "), sole.link);
    }
    let _ = writeln!(w, "  mirror E (left <-> right, sign: -1 where roll and yaw joints change sign):");
    let width = s.mirror_pairs.iter().map(|p| p.joint.len()).max().unwrap_or(0);
    for p in &s.mirror_pairs {
        let twin = if p.twin == p.joint { "(central)".to_owned() } else { p.twin.clone() };
        // Each pair once (from its left or first-listed joint), central joints alone.
        let first = s.mirror_pairs.iter().position(|q| q.joint == p.twin)
            >= s.mirror_pairs.iter().position(|q| q.joint == p.joint);
        if !first {
            continue;
        }
        let by = if p.by_geometry { "  (by geometry: give it in mirror_pairs)" } else { "" };
        let _ = writeln!(w, "    {:<width$} <-> {twin:<width$}  {:+}{by}", p.joint, p.sign as i32);
    }
    if !s.held_joints.is_empty() {
        let _ = writeln!(
            w,
            "  joints off the legs whose 0 is outside their limits (egait init holds them inside):"
        );
        for h in &s.held_joints {
            let _ =
                writeln!(w, "    {} [{}, {}] -> {}", h.name, num(h.limits.0), num(h.limits.1), num(h.target));
        }
    }
    for note in &s.notes {
        let text = match note {
            SetupNote::SidesDisagreeWithNames { left, right } => format!(
                "`{left}` is at +y of `{right}` in its sole axes, so it is taken as the left sole, though its name says right"
            ),
            SetupNote::SolesNotLevel { height } => {
                format!(
                    "the soles are not level at the zero pose: the right one is {} m above the left",
                    num(*height)
                )
            }
            SetupNote::LegJointCount { leg, joints } => {
                format!("the {leg} leg has {joints} joints; the gait's task coordinates need 6 per leg")
            }
            SetupNote::PolygonGrown => {
                "the collision footprint did not hold the sole origin: the polygon was grown around it"
                    .to_owned()
            }
        };
        let _ = writeln!(w, "  note: {text}");
    }
    out
}

/// Soles: frames whose name says so (`*sole*`), the convention of most humanoid URDFs.
fn sole_frames(model: &Model) -> Vec<usize> {
    (0..model.frames().len()).filter(|&f| model.frames()[f].name.to_lowercase().contains("sole")).collect()
}

fn render(model: &Model, origin: &str) -> String {
    let mut data = Data::new(model);
    let q = vec![0.0; model.nq()];
    let com = center_of_mass(model, &mut data, &q);
    let root = &model.frames()[model.root_frame()].name;
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "robot: {}", model.name());
    let _ = writeln!(w, "source: {origin}");
    let _ = writeln!(w, "dof: {}", model.nq());
    let _ = writeln!(w, "mass: {:.3} kg", model.total_mass());
    let _ = writeln!(w, "root link: {root}");
    let _ =
        writeln!(w, "com at the zero pose, in {root}: [{:.4}, {:.4}, {:.4}] m", com.x(), com.y(), com.z());
    let _ =
        writeln!(w, "bodies: {} (fixed links merged), frames: {}", model.n_bodies(), model.frames().len());
    let soles = sole_frames(model);
    if soles.is_empty() {
        let _ = writeln!(w, "soles: none named *sole*; give sole frames as link + offset in the gait spec");
    } else {
        let _ = writeln!(w, "soles (position in {root} at the zero pose):");
        for f in soles {
            let p = frame_pose(model, &data, f).trans;
            let body = &model.body_names()[model.frames()[f].body];
            let _ = writeln!(
                w,
                "  {:<10} on {:<12} [{:.4}, {:.4}, {:.4}] m",
                model.frames()[f].name,
                body,
                p.x(),
                p.y(),
                p.z()
            );
        }
    }
    let _ = writeln!(w, "joints ({}), in URDF order (the order of every joint vector):", model.nq());
    let _ = writeln!(
        w,
        "  {:>3}  {:<16} {:<10} {:>9} {:>9} {:>8} {:>8}  parent -> child",
        "#", "name", "type", "lower", "upper", "effort", "velocity"
    );
    for (k, j) in model.joints().iter().enumerate() {
        let kind = match (j.kind, j.continuous) {
            (JointKind::Revolute, true) => "continuous",
            (JointKind::Revolute, false) => "revolute",
            (JointKind::Prismatic, _) => "prismatic",
        };
        let (lo, hi, effort, vel) = match j.limits {
            Some(l) => (
                format!("{:.4}", l.lower),
                format!("{:.4}", l.upper),
                format!("{:.3}", l.effort),
                format!("{:.3}", l.velocity),
            ),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        let _ = writeln!(
            w,
            "  {k:>3}  {:<16} {kind:<10} {lo:>9} {hi:>9} {effort:>8} {vel:>8}  {} -> {}",
            j.name, j.parent_link, j.child_link
        );
    }
    if !model.warnings().is_empty() {
        let _ = writeln!(w, "warnings ({}):", model.warnings().len());
        for warning in model.warnings() {
            let _ = writeln!(w, "  {warning}");
        }
    }
    out
}
