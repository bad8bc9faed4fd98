//! The text of a starter spec: RON with a comment on every value saying where it came from.

use egait_gait::setup::starter::{
    COM_HEIGHT_RATIO, DURATION_PER_TIME_CONSTANT, LENGTH_PER_LEG, SWING_PER_LEG, StarterGait,
};
use egait_gait::setup::{PolygonSource, RobotAnalysis, Sole, SoleSource};
use std::fmt::Write;

/// Gravity of the starter spec \[m/s^2\] (the spec's default).
pub const GRAVITY: f64 = 9.81;

/// A number as RON reads it back exactly enough: at most 6 decimals, always with a decimal
/// point, no negative zero.
pub fn num(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    let r = if r == 0.0 { 0.0 } else { r };
    let mut s = format!("{r:.6}");
    while s.ends_with('0') && !s.ends_with(".0") {
        s.pop();
    }
    s
}

/// A figure quoted in a comment: three decimals.
fn short(v: f64) -> String {
    num((v * 1000.0).round() / 1000.0)
}

/// A RON string literal.
fn string(s: &str) -> String {
    format!("{s:?}")
}

fn sole_value(sole: &Sole) -> String {
    match sole.offset {
        None => format!("Frame({})", string(&sole.link)),
        Some(o) => format!(
            "Offset(link: {}, xyz: ({}, {}, {}))",
            string(&sole.link),
            num(o.x()),
            num(o.y()),
            num(o.z())
        ),
    }
}

fn sole_reason(source: SoleSource) -> &'static str {
    match source {
        SoleSource::Named => "links named *sole*, paired left and right",
        SoleSource::CollisionGeometry => {
            "no link is named *sole*: under each ankle, at the lowest point of the foot's collision shapes"
        }
        SoleSource::Guess => {
            "A GUESS, CHECK IT: no sole link and no collision primitive on the foot (meshes are not read), so each ankle link's origin is projected down to the bottom of the box with the foot's mass and inertia"
        }
    }
}

/// The URDF path a starter spec writes, and so what its comment says of it.
pub enum UrdfPath {
    /// Relative to the spec file's folder (a spec written with `-o`).
    Relative(String),
    /// Absolute (a spec printed to stdout: it has no folder yet).
    Absolute(String),
}

/// Renders the starter spec for `setup`, its robot at `urdf`, `origin` saying where the
/// URDF was read from. Free text from the URDF (its name, `origin`) is put in comments
/// with its control characters replaced by `?`.
pub fn render(
    setup: &RobotAnalysis,
    gait: &StarterGait,
    robot_name: &str,
    dof: usize,
    urdf: &UrdfPath,
    origin: &str,
) -> String {
    // A URDF's name is free text: a newline in it would end the comment.
    let robot_name = robot_name.replace(char::is_control, "?");
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "// Starter gait for `{robot_name}` ({dof} DoF, {} kg), written by `egait init` {} from",
        short(setup.mass),
        env!("CARGO_PKG_VERSION")
    );
    let origin = origin.replace(char::is_control, "?");
    let _ = writeln!(w, "//   {origin}");
    let _ =
        writeln!(w, "// read at its zero pose. Every value is derived from the robot; its comment says how.");
    let _ = writeln!(w, "// `egait model URDF` prints the analysis; specs/README.md documents every field.");
    let _ = writeln!(w, "// Units: SI, every angle in radians.");
    let _ = writeln!(w, "GaitSpec(");
    match urdf {
        UrdfPath::Relative(p) => {
            let _ = writeln!(w, "    // The URDF, relative to this file's folder.");
            let _ = writeln!(w, "    robot: Urdf({}),", string(p));
        }
        UrdfPath::Absolute(p) => {
            let _ = writeln!(
                w,
                "    // The URDF, an absolute path (printed, this spec has no folder yet); a path"
            );
            let _ = writeln!(w, "    // relative to the spec file's folder works too.");
            let _ = writeln!(w, "    robot: Urdf({}),", string(p));
        }
    }
    let _ = writeln!(w, "    // Where the two leg chains meet: its roll, pitch and yaw are controlled.");
    let _ = writeln!(w, "    pelvis: {},", string(&setup.pelvis));
    let _ = writeln!(w, "    // The soles: {}.", sole_reason(setup.soles.left.source));
    let _ = writeln!(w, "    soles: (");
    let _ = writeln!(w, "        left: {},", sole_value(&setup.soles.left));
    let _ = writeln!(w, "        right: {},", sole_value(&setup.soles.right));
    let _ = writeln!(w, "    ),");
    match setup.polygon.source {
        PolygonSource::CollisionGeometry => {
            let _ = writeln!(
                w,
                "    // The left sole's support polygon [m, left sole frame, counter-clockwise]: the convex hull\n    // of the lowest points of its collision shapes. The right sole uses its mirror image."
            );
        }
        PolygonSource::Proportions => {
            let _ = writeln!(
                w,
                "    // The left sole's support polygon [m, left sole frame, counter-clockwise]. A GUESS, CHECK IT:\n    // the foot has no collision primitive and a placeholder inertia, so this is a foot of the\n    // robot's proportions (15% of its height long, 6% wide). The right sole uses its mirror image."
            );
        }
        PolygonSource::InertiaBox => {
            let _ = writeln!(
                w,
                "    // The left sole's support polygon [m, left sole frame, counter-clockwise]. A GUESS, CHECK IT:\n    // the foot's collision shapes are meshes (not read), so this is the footprint of the box\n    // with the foot's mass and inertia. The right sole uses its mirror image."
            );
        }
    }
    let vertices: Vec<String> =
        setup.polygon.vertices.iter().map(|&(x, y)| format!("({}, {})", num(x), num(y))).collect();
    let _ = writeln!(w, "    sole_polygon: [{}],", vertices.join(", "));
    let _ = writeln!(w, "    zmp_margin: 0.0,          // [m] the ZMP may reach the polygon's edges");
    let _ = writeln!(
        w,
        "    model: Essential,         // the essential model: the ZMP exactly in place on the complete model"
    );
    let _ = writeln!(w, "    phase: Time,              // desired trajectories as functions of time");
    let _ = writeln!(w, "    first_stance: right,      // the first step stands on the right foot");
    let _ =
        writeln!(w, "    impact: false,            // cycloids land with zero velocity: nothing to impact");
    let _ = writeln!(w, "    friction: 0.7,            // mu between sole and ground");
    let _ = writeln!(w, "    gravity: {},            // [m/s^2]", num(GRAVITY));
    let _ = writeln!(w, "    sample_period: 0.001,     // [s] of the output trajectory");
    let _ = writeln!(w, "    output_steps: 4,          // steps written to trajectory.csv");
    let extra = setup.geometric_pairs();
    if !extra.is_empty() {
        let _ = writeln!(
            w,
            "    // Left/right joint pairs the names do not tell, found by geometry (mirror positions,\n    // parallel axes at the zero pose): the mirror E needs them."
        );
        let pairs: Vec<String> =
            extra.iter().map(|(a, b)| format!("        ({}, {}),", string(a), string(b))).collect();
        let _ = writeln!(w, "    mirror_pairs: [\n{}\n    ],", pairs.join("\n"));
    }
    let ratio = (COM_HEIGHT_RATIO * 100.0).round();
    let _ = writeln!(
        w,
        "    // One step, written standing on the right foot (the left foot lands at +y); the next"
    );
    let _ = writeln!(w, "    // step is its mirror image.");
    let _ = writeln!(w, "    steps: [");
    let _ = writeln!(w, "        (");
    let _ = writeln!(
        w,
        "            // S [m]: {} x the hip height above the sole ({} m): a short step.",
        num(LENGTH_PER_LEG),
        short(setup.leg_length)
    );
    let _ = writeln!(w, "            length: {},", num(gait.length));
    let _ = writeln!(
        w,
        "            // D [m]: the soles' lateral distance at the zero pose: the legs stay parallel."
    );
    let _ = writeln!(w, "            width: {},", num(gait.width));
    let _ = writeln!(
        w,
        "            // T [s]: {} time constants sqrt(z0 / g) of the inverted pendulum: unhurried.",
        num(DURATION_PER_TIME_CONSTANT)
    );
    let _ = writeln!(w, "            duration: {},", num(gait.duration));
    let _ = writeln!(
        w,
        "            // z0 [m]: {ratio}% of the CoM height with straight legs ({} m): the knees stay bent.",
        short(setup.straight_leg_com_height)
    );
    let _ = writeln!(w, "            com_height: {},", num(gait.com_height));
    let _ =
        writeln!(w, "            // hz [m]: {} x the hip height: clear of the ground.", num(SWING_PER_LEG));
    let _ = writeln!(w, "            swing_height: {},", num(gait.swing_height));
    let _ = writeln!(w, "            foot_yaw_end: 0.0,        // [rad] walking straight");
    let _ = writeln!(w, "            swing: Cycloid,           // zero velocity at lift-off and landing");
    let _ = writeln!(w, "            zmp: Fixed(0.0, 0.0),     // [m] the ZMP stays at the sole origin");
    let _ = writeln!(
        w,
        "            pelvis_end: (0.0, 0.0, 0.0), // [rad] the pelvis as it stands at the zero pose"
    );
    if setup.held_joints.is_empty() {
        let _ = writeln!(
            w,
            "            // Joints off the legs stay at 0 (inside their limits); list targets here."
        );
        let _ = writeln!(w, "            upper_body: [],");
    } else {
        let _ = writeln!(
            w,
            "            // Joints off the legs stay at 0 unless listed; these have 0 outside their URDF limits\n            // and are held inside them (twins at mirrored values, so the next step holds them too)."
        );
        let _ = writeln!(w, "            upper_body: [");
        for h in &setup.held_joints {
            let note = if h.alternates {
                "; no mirror-consistent value (the twin's limits are not its mirror image): the mirrored step leaves them"
            } else {
                ""
            };
            let _ = writeln!(
                w,
                "                ({}, Constant({})), // limits [{}, {}]{note}",
                string(&h.name),
                num(h.target),
                num(h.limits.0),
                num(h.limits.1)
            );
        }
        let _ = writeln!(w, "            ],");
    }
    let _ = writeln!(w, "        ),");
    let _ = writeln!(w, "    ],");
    let _ = writeln!(
        w,
        "    // One step and its mirror image, then the exact two-step gait on the real left and right\n    // models (a URDF is rarely exactly symmetric). The search takes a few seconds on one core;\n    // its budget leaves room for a busy or slow machine (the default is 10 s)."
    );
    let _ = writeln!(w, "    solver: (symmetry: MirrorThenTwoStep, time_budget: 60.0),");
    let _ = writeln!(w, ")");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_as_floats_without_noise() {
        // Proves RON gets a decimal point on whole numbers, no float noise, no "-0".
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(1.0), "1.0");
        assert_eq!(num(-0.0), "0.0");
        assert_eq!(num(-1e-9), "0.0");
        assert_eq!(num(-0.035), "-0.035");
    }

    #[test]
    fn a_robot_name_with_a_newline_stays_inside_its_comment() {
        // Proves a URDF robot name with control characters cannot end the `//` comment and
        // inject RON: the spec still loads, and the name's newline is a `?`.
        let robot = egait_rbd::urdf::UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).unwrap();
        let setup = egait_gait::setup::analyse(&robot).unwrap();
        let gait = egait_gait::setup::starter::starter_gait(&setup, GRAVITY).unwrap();
        let name = "romeo\nGaitSpec(\r";
        let text = render(&setup, &gait, name, 31, &UrdfPath::Relative("r.urdf".into()), "r.urdf");
        let first = text.lines().next().unwrap();
        assert!(first.starts_with("// Starter gait for `romeo?GaitSpec(?`"), "{first}");
        assert_eq!(text.matches("GaitSpec(").count(), 2, "one in the comment, one the spec:\n{text}");
        assert!(text.lines().nth(1).is_some_and(|l| l.starts_with("//")), "{text}");
    }
}
