//! Which side of the robot a joint or body is on, read from its name, for colouring plots
//! and the stick figure. Only a drawing aid: nothing computed depends on it.
//!
//! The spellings DESIGN.md lists are recognised: `LHipYaw` / `RHipYaw`, `l_hip_pitch`,
//! `leg_left_1_joint`, `left_knee_joint`, and `..._l` / `..._r` suffixes.

/// A side of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// On the robot's left (+y).
    Left,
    /// On the robot's right (-y).
    Right,
    /// On the sagittal plane (or unknown).
    Centre,
}

/// The side a name is on, and the name with its side marker removed (the key shared by a
/// left/right pair, e.g. `HipYaw` for `LHipYaw` and `RHipYaw`).
pub fn split_side(name: &str) -> (Side, String) {
    for (word, side) in [
        ("left", Side::Left),
        ("Left", Side::Left),
        ("LEFT", Side::Left),
        ("right", Side::Right),
        ("Right", Side::Right),
        ("RIGHT", Side::Right),
    ] {
        if name.contains(word) {
            return (side, name.replacen(word, "", 1));
        }
    }
    let b = name.as_bytes();
    if b.len() > 1 && (b[1] == b'_' || b[1].is_ascii_uppercase()) {
        let side = match b[0] {
            b'L' | b'l' => Some(Side::Left),
            b'R' | b'r' => Some(Side::Right),
            _ => None,
        };
        if let Some(side) = side {
            return (side, name[1..].trim_start_matches('_').to_owned());
        }
    }
    for (infix, side) in
        [("_l_", Side::Left), ("_L_", Side::Left), ("_r_", Side::Right), ("_R_", Side::Right)]
    {
        if name.contains(infix) {
            return (side, name.replacen(infix, "_", 1));
        }
    }
    for (suffix, side) in [("_l", Side::Left), ("_L", Side::Left), ("_r", Side::Right), ("_R", Side::Right)] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return (side, stem.to_owned());
        }
    }
    (Side::Centre, name.to_owned())
}

/// True for the joints of a leg, by name (hip, knee, ankle, leg, thigh, shin, foot).
pub fn is_leg_joint(name: &str) -> bool {
    let n = name.to_lowercase();
    ["hip", "knee", "ankle", "leg", "thigh", "shin", "tibia", "femur", "foot"].iter().any(|w| n.contains(w))
}
