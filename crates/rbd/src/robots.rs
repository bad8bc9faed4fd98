//! Robot descriptions shipped with egait.

/// ROMEO (31 DoF, 40.53 kg), BSD-licensed, from example-robot-data (see
/// `assets/romeo/NOTICE.md`). Soles: `l_sole`, `r_sole`; pelvis link: `body`.
pub const ROMEO_URDF: &str = include_str!("../../../assets/romeo/romeo_small.urdf");
