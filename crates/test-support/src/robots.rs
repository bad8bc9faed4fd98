//! ROMEO fixtures: the embedded URDF parsed once, a variant with its pelvis axes turned by
//! pi, and its task model rooted at a sole.

use egait_kinematics::TaskModel;
use egait_rbd::spatial::rotation::from_rpy;
use egait_rbd::{Model, Rooting, Se3, UrdfRobot, Vec3, robots::ROMEO_URDF};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// ROMEO, parsed once.
pub fn romeo() -> &'static UrdfRobot {
    static ROBOT: OnceLock<UrdfRobot> = OnceLock::new();
    ROBOT.get_or_init(|| UrdfRobot::from_str(ROMEO_URDF).expect("ROMEO parses"))
}

/// ROMEO with its pelvis link `body` re-expressed in axes turned by 180 degrees about z,
/// the robot itself unchanged: at the zero pose the pelvis's x points backward, as iCub's
/// `root_link` does.
pub fn romeo_with_backward_pelvis() -> UrdfRobot {
    let mut urdf = romeo().clone();
    let body = urdf.link_index("body").expect("ROMEO has a `body` link");
    // New axes B' = B Rz(pi): a pose in B is Rz(pi)^T * (the pose) in B'.
    let turn = Se3 { rot: from_rpy(0.0, 0.0, PI), trans: Vec3::ZERO };
    let new_from_old = turn.inverse();
    for joint in urdf.joints.iter_mut() {
        if joint.parent == body {
            joint.origin = new_from_old * joint.origin;
        }
        if joint.child == body {
            joint.origin = joint.origin * turn;
        }
    }
    urdf.links[body].inertia = urdf.links[body].inertia.transformed(&new_from_old);
    urdf
}

/// ROMEO rooted at the sole `stance`, its task (pelvis `body`) swinging the sole `swing`.
pub fn romeo_task(stance: &str, swing: &str) -> TaskModel {
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed(stance)).expect("ROMEO loads");
    TaskModel::new(&model, "body", swing).expect("ROMEO's legs make xi square")
}

/// A biped whose whole mass is in the pelvis (a rigid body with rotational inertia), with
/// massless 6-DoF legs ending in sole frames `l_sole` / `r_sole` 5 cm under the ankles: the
/// robot on which the essential model is exactly the 3D LIP (pelvis level, CoM height
/// constant).
pub fn massless_legs_urdf() -> String {
    let mut s = String::from(
        r#"<robot name="pelvis_mass"><link name="pelvis"><inertial><origin xyz="0.01 0 0.05"/><mass value="30"/>
           <inertia ixx="0.6" ixy="0.01" ixz="0" iyy="0.5" iyz="0" izz="0.4"/></inertial></link>"#,
    );
    for (side, y) in [("l", 0.09), ("r", -0.09)] {
        let joints = [
            ("hip_yaw", "0 0 1", format!("0 {y} 0")),
            ("hip_roll", "1 0 0", "0 0 0".to_owned()),
            ("hip_pitch", "0 1 0", "0 0 0".to_owned()),
            ("knee", "0 1 0", "0 0 -0.3".to_owned()),
            ("ankle_pitch", "0 1 0", "0 0 -0.3".to_owned()),
            ("ankle_roll", "1 0 0", "0 0 0".to_owned()),
        ];
        let mut parent = "pelvis".to_owned();
        for (name, axis, xyz) in joints {
            let child = format!("{side}_{name}_link");
            s += &format!(
                r#"<link name="{child}"/><joint name="{side}_{name}" type="revolute"><parent link="{parent}"/>
                   <child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>
                   <limit lower="-3" upper="3" effort="100" velocity="10"/></joint>"#
            );
            parent = child;
        }
        s += &format!(
            r#"<link name="{side}_sole"/><joint name="{side}_sole_joint" type="fixed"><parent link="{parent}"/>
               <child link="{side}_sole"/><origin xyz="0 0 -0.05"/></joint>"#
        );
    }
    s + "</robot>"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turned_pelvis_keeps_the_robot_and_turns_the_axes() {
        let (plain, turned) = (romeo(), romeo_with_backward_pelvis());
        let body = plain.link_index("body").unwrap();
        assert_eq!(plain.joints.len(), turned.joints.len());
        let mass = |r: &UrdfRobot| r.links.iter().map(|l| l.inertia.mass).sum::<f64>();
        assert!((mass(plain) - mass(&turned)).abs() < 1e-12);
        let child_joint = turned.joints.iter().find(|j| j.parent == body).unwrap();
        let before = plain.joints.iter().find(|j| j.name == child_joint.name).unwrap();
        // A child's origin x flips sign with the pelvis axes (its z is unchanged).
        assert!((child_joint.origin.trans.0[0] + before.origin.trans.0[0]).abs() < 1e-12);
        assert!((child_joint.origin.trans.0[2] - before.origin.trans.0[2]).abs() < 1e-12);
    }
}
