//! The relabeling E of eq. (3): the left/right mirror of a humanoid, derived from its URDF.
//!
//! Joints pair by name (`LHipYaw`/`RHipYaw`, `l_hip_pitch`/`r_hip_pitch`,
//! `leg_left_1_joint`/`leg_right_1_joint`, `left_knee_joint`/`right_knee_joint`, ...); a joint
//! without a twin is central and mirrors onto itself. The sign comes from the axes: the
//! mirror through the sagittal plane (y -> -y) turns a rotation about `a` into a rotation
//! about `-M a` (M = diag(1, -1, 1)), so roll (x) and yaw (z) joints change sign and pitch
//! joints keep it; computed from the joint axes at the zero pose, not from the names.

use egait_rbd::{Data, Model, Rooting, Vec3, forward_kinematics, urdf::UrdfRobot};
use std::collections::HashMap;

/// Why a mirror could not be derived.
#[derive(Debug, thiserror::Error)]
pub enum SymmetryError {
    /// A joint's mirrored axis is not (plus or minus) its twin's axis.
    #[error(
        "joint `{joint}` mirrors onto `{twin}`, but its mirrored axis {mirrored:?} is not +-{twin_axis:?} (zero pose, URDF root frame); give the pair in the spec's mirror overrides"
    )]
    AxisMismatch {
        /// The joint.
        joint: String,
        /// Its twin.
        twin: String,
        /// The mirrored axis of the joint.
        mirrored: [f64; 3],
        /// The twin's axis.
        twin_axis: [f64; 3],
    },
    /// A name in the overrides is not a joint.
    #[error("mirror override names `{name}`, which is not a joint; joints: {}", .available.join(", "))]
    UnknownJoint {
        /// The name.
        name: String,
        /// The valid names.
        available: Vec<String>,
    },
    /// Building the model failed.
    #[error(transparent)]
    Model(#[from] egait_rbd::RbdError),
}

/// The mirror E: `(Eq)[twin[j]] = sign[j] * q[j]`, an involution on joint vectors.
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    /// The twin of each joint (itself for central joints), `q` indices.
    pub twin: Vec<usize>,
    /// +1 or -1 for each joint.
    pub sign: Vec<f64>,
}

/// The candidate names of a joint's mirror twin (several side spellings).
fn mirrored_names(name: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (a, b) in [("left", "right"), ("Left", "Right"), ("LEFT", "RIGHT")] {
        if name.contains(a) {
            out.push(name.replace(a, b));
        }
        if name.contains(b) {
            out.push(name.replace(b, a));
        }
    }
    let bytes = name.as_bytes();
    // Leading side letter: `LHipYaw`, `L_hip`, `l_hip`.
    if bytes.len() > 1 {
        let (first, second) = (bytes[0], bytes[1]);
        let swap = match first {
            b'L' => Some('R'),
            b'R' => Some('L'),
            b'l' => Some('r'),
            b'r' => Some('l'),
            _ => None,
        };
        if let Some(s) = swap
            && (second == b'_' || second.is_ascii_uppercase())
        {
            out.push(format!("{s}{}", &name[1..]));
        }
    }
    for (a, b) in [("_l_", "_r_"), ("_L_", "_R_")] {
        if name.contains(a) {
            out.push(name.replace(a, b));
        }
        if name.contains(b) {
            out.push(name.replace(b, a));
        }
    }
    for (a, b) in [("_l", "_r"), ("_L", "_R")] {
        if let Some(stem) = name.strip_suffix(a) {
            out.push(format!("{stem}{b}"));
        }
        if let Some(stem) = name.strip_suffix(b) {
            out.push(format!("{stem}{a}"));
        }
    }
    out
}

/// The name of a frame's (or link's) mirror twin among `names`, if any.
pub fn mirror_name<'a>(name: &str, names: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let set: Vec<&str> = names.into_iter().collect();
    mirrored_names(name).into_iter().find(|c| c != name && set.contains(&c.as_str()))
}

impl Mirror {
    /// Derives E from the URDF: twins by name (plus `overrides`, pairs of joint names),
    /// signs from the axes at the zero pose.
    pub fn from_urdf(robot: &UrdfRobot, overrides: &[(String, String)]) -> Result<Mirror, SymmetryError> {
        let root = robot.links[robot.root_link].name.clone();
        let model = Model::new(robot, &Rooting::fixed(&root))?;
        let names: Vec<&str> = model.joint_names().collect();
        let index: HashMap<&str, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
        let n = names.len();
        let mut twin: Vec<usize> = (0..n).collect();
        for (j, name) in names.iter().enumerate() {
            if let Some(t) = mirrored_names(name).iter().find_map(|c| index.get(c.as_str()).copied())
                && t != j
            {
                twin[j] = t;
            }
        }
        for (a, b) in overrides {
            let find = |name: &str| {
                index.get(name).copied().ok_or_else(|| SymmetryError::UnknownJoint {
                    name: name.to_owned(),
                    available: names.iter().map(|s| s.to_string()).collect(),
                })
            };
            let (ia, ib) = (find(a)?, find(b)?);
            twin[ia] = ib;
            twin[ib] = ia;
        }
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &vec![0.0; n]);
        let axis = |j: usize| {
            let b = model.joints()[j].body;
            data.o_m_i[b].rot * model.joint_models()[b].axis
        };
        let mut sign = vec![1.0; n];
        for j in 0..n {
            let a = axis(j);
            let mirrored = match model.joints()[j].kind {
                // A rotation axis is a pseudo-vector: it mirrors to -M a.
                egait_rbd::JointKind::Revolute => Vec3::new(-a.x(), a.y(), -a.z()),
                // A translation axis is a vector: it mirrors to M a.
                egait_rbd::JointKind::Prismatic => Vec3::new(a.x(), -a.y(), a.z()),
            };
            let t = axis(twin[j]);
            let d = mirrored.dot(t);
            if (d.abs() - 1.0).abs() > 1e-6 {
                return Err(SymmetryError::AxisMismatch {
                    joint: names[j].to_owned(),
                    twin: names[twin[j]].to_owned(),
                    mirrored: mirrored.0,
                    twin_axis: t.0,
                });
            }
            sign[j] = d.signum();
        }
        Ok(Mirror { twin, sign })
    }

    /// `E q`.
    pub fn apply(&self, q: &[f64], out: &mut [f64]) {
        for (j, &v) in q.iter().enumerate() {
            out[self.twin[j]] = self.sign[j] * v;
        }
    }

    /// `E q` as a new vector.
    #[must_use]
    pub fn mirrored(&self, q: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        self.apply(q, &mut out);
        out
    }
}

/// The mirror of a CoM state `(x, y, xdot, ydot)` through the sagittal plane of Sigma0.
#[must_use]
pub fn mirror_state(s: [f64; 4]) -> [f64; 4] {
    [s[0], -s[1], s[2], -s[3]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_spellings_of_real_urdfs_pair_up() {
        let pairs = [
            ("LHipYaw", "RHipYaw"),
            ("l_hip_pitch", "r_hip_pitch"),
            ("leg_left_1_joint", "leg_right_1_joint"),
            ("left_knee_joint", "right_knee_joint"),
            ("hip_l", "hip_r"),
            ("arm_L_elbow", "arm_R_elbow"),
        ];
        for (a, b) in pairs {
            assert!(mirrored_names(a).contains(&b.to_owned()), "{a} -> {b}");
            assert!(mirrored_names(b).contains(&a.to_owned()), "{b} -> {a}");
        }
        // Central joints have no twin among real names.
        assert_eq!(mirror_name("TrunkYaw", ["TrunkYaw", "LHipYaw"]), None);
        assert_eq!(mirror_name("l_sole", ["l_sole", "r_sole"]), Some("r_sole".to_owned()));
    }
}
