//! `Model::to_urdf`: the rooted tree written as a URDF of its own is the same robot.
//!
//! Each robot is rooted at a sole (joints reversed up the stance leg), written out, read back
//! and rooted at the same frame. Against the original model, the copy must have the same
//! joints in the same order (names, kinds, limits), the same inertia matrix (CRBA), the same
//! torques and ground wrench (RNEA) at a random state, and every link of the original URDF
//! at the same world pose. The written digits round-trip exactly, so what is left is the
//! rotations' trip through roll-pitch-yaw angles: 1e-12 relative is about 1e4 ulps, far
//! below any modelling error (a wrong axis sign, placement or inertia frame is O(1)).

use egait_rbd::{Data, Model, Rooting, UrdfRobot, crba, forward_kinematics, frame_pose, rnea};
use egait_test_support::files::test_robot;
use egait_test_support::{max_abs, rel_err, romeo};

const RELATIVE: f64 = 1e-12;

/// A deterministic, random-looking state of `n` joints.
fn state(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let wave = |scale: f64, phase: f64| (0..n).map(|j| scale * (1.37 * j as f64 + phase).sin()).collect();
    (wave(0.9, 0.3), wave(2.0, 1.1), wave(5.0, 2.3))
}

fn assert_same_robot(label: &str, original: &Model, root: &str) {
    let text = original.to_urdf();
    let copy =
        Model::from_urdf_str(&text, &Rooting::fixed(root)).unwrap_or_else(|e| panic!("{label}: {e}\n{text}"));
    assert_eq!(copy.nq(), original.nq(), "{label}");
    for (a, b) in original.joints().iter().zip(copy.joints()) {
        assert_eq!(
            (&a.name, a.kind, a.continuous, a.limits),
            (&b.name, b.kind, b.continuous, b.limits),
            "{label}"
        );
    }
    let (q, qd, qdd) = state(original.nq());
    let (mut da, mut db) = (Data::new(original), Data::new(&copy));
    let (ma, mb) = (crba(original, &mut da, &q).clone(), crba(&copy, &mut db, &q).clone());
    let entries = |m: &faer::Mat<f64>| {
        (0..m.ncols()).flat_map(|c| (0..m.nrows()).map(move |r| (r, c))).collect::<Vec<_>>()
    };
    let (va, vb): (Vec<f64>, Vec<f64>) =
        entries(&ma).into_iter().map(|(r, c)| (ma[(r, c)], mb[(r, c)])).unzip();
    assert!(rel_err(&vb, &va) < RELATIVE, "{label}: inertia matrix {:e}", rel_err(&vb, &va));
    let tau_a = rnea(original, &mut da, &q, &qd, &qdd).to_vec();
    let tau_b = rnea(&copy, &mut db, &q, &qd, &qdd).to_vec();
    assert!(rel_err(&tau_b, &tau_a) < RELATIVE, "{label}: torques {:e}", rel_err(&tau_b, &tau_a));
    let (wa, wb) = (da.root_wrench.to_array(), db.root_wrench.to_array());
    assert!(rel_err(&wb, &wa) < RELATIVE, "{label}: ground wrench {:e}", rel_err(&wb, &wa));
    forward_kinematics(original, &mut da, &q);
    forward_kinematics(&copy, &mut db, &q);
    for frame in original.frames() {
        let id = copy.frame_id(&frame.name).unwrap_or_else(|_| panic!("{label}: frame {} lost", frame.name));
        let (a, b) =
            (frame_pose(original, &da, original.frame_id(&frame.name).unwrap()), frame_pose(&copy, &db, id));
        let err = (a.rot - b.rot).max_abs().max((a.trans - b.trans).max_abs());
        assert!(err < RELATIVE, "{label}: frame {} off by {err:e}", frame.name);
    }
    assert!(max_abs(&va) > 1e-3, "{label}: a non-trivial inertia matrix");
}

#[test]
fn romeo_rooted_at_its_sole_is_written_as_the_same_robot() {
    let model = Model::new(romeo(), &Rooting::fixed("l_sole")).expect("ROMEO");
    // Up the left leg the bodies are placed at the reversed joints, away from their links'
    // frames: those links come back as frames on renamed bodies.
    assert!(model.to_urdf().contains("_body_"), "a renamed body");
    assert_same_robot("ROMEO at l_sole", &model, "l_sole");
    let at_root = Model::new(romeo(), &Rooting::fixed("base_link")).expect("ROMEO");
    assert_same_robot("ROMEO at base_link", &at_root, "base_link");
}

#[test]
fn other_humanoids_are_written_as_the_same_robots() {
    // Talos has continuous joints and merged fixed links; G1 and iCub other joint frames.
    for (path, sole) in [
        ("talos/talos_reduced.urdf", "left_sole_link"),
        ("g1/g1_29dof_rev_1_0.urdf", "left_ankle_roll_link"),
        ("icub/icub_reduced.urdf", "r_sole"),
    ] {
        let robot = UrdfRobot::from_file(test_robot(path)).expect(path);
        let model = Model::new(&robot, &Rooting::fixed(sole)).expect(path);
        assert_same_robot(path, &model, sole);
    }
}

#[test]
fn names_with_xml_characters_are_escaped() {
    // `<`, `"` and a tab (which an attribute value would read back as a space, unescaped).
    let text = egait_test_support::massless_legs_urdf().replace("\"pelvis\"", "\"pel&lt;vis&quot;&#9;x\"");
    let name = "pel<vis\"\tx";
    let model = Model::from_urdf_str(&text, &Rooting::fixed(name)).expect("the renamed link");
    let written = model.to_urdf();
    assert!(written.contains("pel&lt;vis&quot;&#9;x"), "{written}");
    let copy = Model::from_urdf_str(&written, &Rooting::fixed(name)).expect("read back");
    assert_eq!(copy.body_names()[0], name);
}

/// A fixed link turned by `rpy` (0.3, 0.5, 0.1) before a joint whose origin turns it on to a
/// frame 1e-9 rad from pitch pi/2 (gimbal lock): the merged joint frame is a product, whose
/// rounding noise sits in the small entries that roll-pitch-yaw angles read near the lock.
const NEAR_GIMBAL_LOCK: &str = r#"<robot name="lock">
  <link name="A"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="B"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="C"/>
  <link name="E"><inertial><origin xyz="0.3 0.1 0.05"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="A"/><child link="B"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f1" type="fixed"><parent link="B"/><child link="C"/><origin rpy="0.3 0.5 0.1"/></joint>
  <joint name="j2" type="revolute"><parent link="C"/><child link="E"/><origin xyz="0.2 0 0" rpy="-1.2730095150004161 0.99431657491074699 -0.4958654819316265"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

#[test]
fn rotations_near_gimbal_lock_are_written_exactly() {
    for root in ["A", "E", "C"] {
        let model = Model::from_urdf_str(NEAR_GIMBAL_LOCK, &Rooting::fixed(root)).expect("the lock URDF");
        assert_same_robot(&format!("near gimbal lock, rooted at {root}"), &model, root);
    }
}

#[test]
fn a_rooting_offset_is_written_as_the_root_link() {
    // The offset frame becomes the root body's link; the URDF's own root link a frame on it.
    let offset = egait_rbd::Se3::new(
        egait_rbd::spatial::rotation::from_rpy(0.0, 0.0, 0.3),
        egait_rbd::Vec3::new(0.05, -0.02, 0.0),
    );
    let model = Model::new(romeo(), &Rooting::fixed("l_sole").with_offset("stance", offset)).expect("ROMEO");
    assert_same_robot("ROMEO at an offset of l_sole", &model, "stance");
}
