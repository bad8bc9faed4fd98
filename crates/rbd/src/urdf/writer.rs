//! Writing a rooted [`Model`] back out as a URDF of its own, rooted where the model is.
//!
//! Another library then loads the very tree egait built: the same bodies in the same order,
//! fixed links merged, joints traversed backwards turned around (their axes negated, so that
//! every joint value keeps its meaning), each inertia in its body's frame. Pinocchio roots a
//! model at the URDF's root link only, and egait's gaits root the robot at its stance sole:
//! this is how both are timed and compared on one tree (`crates/rbd/benches/pinocchio`).

use crate::joint::JointKind;
use crate::model::Model;
use crate::spatial::{Mat3, Se3};
use std::collections::HashSet;
use std::fmt::Write;

impl Model {
    /// The model's tree as URDF text, rooted at the model's root body: one link per body,
    /// one joint per moving body (named as the URDF's, with its kind and limits), and every
    /// other frame of the model (merged fixed links, a rooting's offset) as a massless link
    /// on a fixed joint, so that every link name of the original URDF names the same frame.
    ///
    /// Reading it back and rooting it at the model's root frame gives the same dynamics: the
    /// same joint vector in the same order, the same inertia matrix and torques (to the
    /// rounding of the written digits, `{:e}`'s shortest round trip, and of the rotations
    /// going through roll-pitch-yaw angles: about 1e-15 relative). A body whose name's link
    /// frame is not its body frame (bodies entered through a reversed joint are placed at
    /// that joint) is written as `<name>_body_<index>`, and the link itself as a frame on it.
    ///
    /// Not written: the root joint (a free-flyer model comes back as whatever rooting it is
    /// read with), a gravity set with [`Model::set_gravity`], and collision shapes.
    #[must_use]
    pub fn to_urdf(&self) -> String {
        let body_links = self.body_link_names();
        let mut out = format!("<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n", xml_escaped(self.name()));
        for (name, inertia) in body_links.iter().zip(self.inertias()) {
            let (c, i) = (inertia.com(), inertia.rot_at_com().0);
            let _ = writeln!(
                out,
                "  <link name=\"{}\">\n    <inertial>\n      <origin xyz=\"{:e} {:e} {:e}\"/>\n      \
                 <mass value=\"{:e}\"/>\n      <inertia ixx=\"{:e}\" ixy=\"{:e}\" ixz=\"{:e}\" \
                 iyy=\"{:e}\" iyz=\"{:e}\" izz=\"{:e}\"/>\n    </inertial>\n  </link>",
                xml_escaped(name),
                c[0],
                c[1],
                c[2],
                inertia.mass,
                i[0][0],
                i[0][1],
                i[0][2],
                i[1][1],
                i[1][2],
                i[2][2]
            );
        }
        let joint_names: HashSet<&str> = self.joints().iter().map(|j| j.name.as_str()).collect();
        for joint in self.joints() {
            let body = joint.body;
            let model = self.joint_models()[body];
            let kind = match (model.kind, joint.continuous) {
                (JointKind::Prismatic, _) => "prismatic",
                (JointKind::Revolute, true) => "continuous",
                (JointKind::Revolute, false) => "revolute",
            };
            let _ = write!(
                out,
                "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    \
                 {}\n    <axis xyz=\"{:e} {:e} {:e}\"/>\n",
                xml_escaped(&joint.name),
                xml_escaped(&body_links[self.parents()[body]]),
                xml_escaped(&body_links[body]),
                origin(&self.joint_placements()[body]),
                model.axis[0],
                model.axis[1],
                model.axis[2]
            );
            if let Some(l) = &joint.limits {
                let _ = writeln!(
                    out,
                    "    <limit lower=\"{:e}\" upper=\"{:e}\" effort=\"{:e}\" velocity=\"{:e}\"/>",
                    l.lower, l.upper, l.effort, l.velocity
                );
            }
            out.push_str("  </joint>\n");
        }
        let written: HashSet<&str> = body_links.iter().map(String::as_str).collect();
        let mut fixed_names = HashSet::new();
        for frame in self.frames().iter().filter(|f| !written.contains(f.name.as_str())) {
            let mut name = format!("{}_fixed", frame.name);
            while joint_names.contains(name.as_str()) || fixed_names.contains(&name) {
                name.push('_');
            }
            let _ = writeln!(
                out,
                "  <link name=\"{}\"/>\n  <joint name=\"{}\" type=\"fixed\">\n    <parent link=\"{}\"/>\n    \
                 <child link=\"{}\"/>\n    {}\n  </joint>",
                xml_escaped(&frame.name),
                xml_escaped(&name),
                xml_escaped(&body_links[frame.body]),
                xml_escaped(&frame.name),
                origin(&frame.placement)
            );
            fixed_names.insert(name);
        }
        out.push_str("</robot>\n");
        out
    }

    /// Each body's link name in the written URDF: the body's name when the model's frame of
    /// that name is the body frame itself, otherwise `<name>_body_<index>` (kept apart from
    /// every frame name).
    fn body_link_names(&self) -> Vec<String> {
        let frame_names: HashSet<&str> = self.frames().iter().map(|f| f.name.as_str()).collect();
        self.body_names()
            .iter()
            .enumerate()
            .map(|(body, name)| {
                let own = self.frame_id(name).ok().map(|id| &self.frames()[id]);
                if own.is_some_and(|f| f.body == body && f.placement == Se3::IDENTITY) {
                    return name.clone();
                }
                let mut unique = format!("{name}_body_{body}");
                while frame_names.contains(unique.as_str()) {
                    unique.push('_');
                }
                unique
            })
            .collect()
    }
}

/// `<origin xyz=".." rpy=".."/>` of a placement.
fn origin(x: &Se3) -> String {
    let (t, [roll, pitch, yaw]) = (x.trans, rpy_reproducing(&x.rot));
    format!("<origin xyz=\"{:e} {:e} {:e}\" rpy=\"{roll:e} {pitch:e} {yaw:e}\"/>", t[0], t[1], t[2])
}

/// URDF's roll, pitch, yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`) of `r`, yaw taken from the
/// large entries once roll is known: `sin(yaw) = sin(roll) R_02 - cos(roll) R_01` and
/// `cos(yaw) = cos(roll) R_11 - sin(roll) R_12` hold at every pitch. Near gimbal lock,
/// [`crate::spatial::rotation::to_rpy`] reads roll and yaw from entries of size cos(pitch), whose rounding
/// noise turns both (a merged joint frame 1e-9 rad from the lock came back 2e-8 off); here
/// yaw makes up for whatever roll the noise gives, and the angles give `r` to rounding.
fn rpy_reproducing(r: &Mat3) -> [f64; 3] {
    let m = &r.0;
    let roll = m[2][1].atan2(m[2][2]);
    let pitch = (-m[2][0]).atan2(m[0][0].hypot(m[1][0]));
    let (s, c) = roll.sin_cos();
    let yaw = (s * m[0][2] - c * m[0][1]).atan2(c * m[1][1] - s * m[1][2]);
    [roll, pitch, yaw]
}

/// `text` with XML's five special characters escaped, for an attribute value.
fn xml_escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Attribute values normalize raw white space to spaces: keep these as written.
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            _ => out.push(ch),
        }
    }
    out
}
