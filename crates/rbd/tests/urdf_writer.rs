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
    assert!(max_abs(&va) > 1.0, "{label}: a non-trivial inertia matrix");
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
    let text = egait_test_support::massless_legs_urdf().replace("\"pelvis\"", "\"pel&lt;vis&quot;\"");
    let model = Model::from_urdf_str(&text, &Rooting::fixed("pel<vis\"")).expect("the renamed link");
    let written = model.to_urdf();
    assert!(written.contains("pel&lt;vis&quot;"), "{written}");
    Model::from_urdf_str(&written, &Rooting::fixed("pel<vis\"")).expect("read back");
}
