//! Inputs of the sizes issue 9 names: loading is iterative (no stack overflow however deep the
//! robot or the XML) and near-linear (a 100,000-link chain in seconds, not minutes).

use egait_rbd::urdf::MAX_XML_DEPTH;
use egait_rbd::{Model, RbdError, Rooting, UrdfRobot};
use std::fmt::Write;
use std::time::Instant;

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

/// A serial chain of `joints` joints of type `kind`, link `l{i}` 0.01 m above `l{i-1}`.
fn chain(joints: usize, kind: &str) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n");
    let motion = if kind == "fixed" {
        ""
    } else {
        r#"<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/>"#
    };
    for i in 0..=joints {
        writeln!(s, r#"<link name="l{i}">{INERTIAL}</link>"#).unwrap();
        if i > 0 {
            writeln!(
                s,
                r#"<joint name="j{i}" type="{kind}"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.01"/>{motion}</joint>"#,
                i - 1
            )
            .unwrap();
        }
    }
    s + "</robot>\n"
}

/// A 7,000-joint revolute chain (a stack overflow in the recursive tree builder before)
/// loads and roots at its base and at its far end; rooted at the tip, the whole chain is
/// traversed backwards and the base hangs 70 m below.
#[test]
fn a_7000_joint_chain_roots_at_both_ends() {
    let robot = UrdfRobot::from_str(&chain(7000, "revolute")).unwrap();
    let at_base = Model::new(&robot, &Rooting::fixed("l0")).unwrap();
    assert_eq!((at_base.nq(), at_base.n_bodies()), (7000, 7001));
    assert!(at_base.joints().iter().all(|j| !j.reversed));
    assert_eq!(at_base.joints()[6999].body, 7000);

    let at_tip = Model::new(&robot, &Rooting::fixed("l7000")).unwrap();
    assert_eq!(at_tip.nq(), 7000);
    // Depth-first order along the chain: body b's parent is b - 1, moved by joint 7001 - b.
    assert!((1..7001).all(|b| at_tip.parents()[b] == b - 1));
    assert!(at_tip.joints().iter().enumerate().all(|(i, j)| j.reversed && j.body == 7000 - i));
    // At the zero pose every placement is a pure translation: add them up.
    let base = at_tip.frame_id("l0").unwrap();
    let z: f64 = at_tip.joint_placements().iter().map(|x| x.trans.z()).sum::<f64>()
        + at_tip.frames()[base].placement.trans.z();
    assert!((z + 70.0).abs() < 1e-9, "base at z = {z}");
    assert_eq!(at_tip.subtree_ends()[0], 7001);
}

/// 12,300 levels of nesting (a stack overflow inside urdf-rs before) are refused, before
/// any interpretation, with the depth reached, the limit and the line.
#[test]
fn absurd_nesting_is_refused_with_depth_limit_and_line() {
    let levels = 12_300;
    let mut text = String::from("<robot name=\"deep\">\n");
    for _ in 0..levels {
        text.push_str("<a>\n");
    }
    for _ in 0..levels {
        text.push_str("</a>\n");
    }
    text.push_str("</robot>\n");
    match UrdfRobot::from_str(&text) {
        Err(e @ RbdError::NestingTooDeep { .. }) => {
            let RbdError::NestingTooDeep { depth, limit, line } = e else { unreachable!() };
            // <robot> is level 1 on line 1; level k + 1 is the k-th <a>, on line k + 1.
            assert_eq!((depth, limit, line), (MAX_XML_DEPTH + 1, MAX_XML_DEPTH, MAX_XML_DEPTH + 1));
            let msg = e.to_string();
            assert!(msg.contains(&format!("line {line}")) && msg.contains("64"), "{msg}");
        }
        other => panic!("expected NestingTooDeep, got {other:?}"),
    }
    // The limit itself is accepted (inside an extension element urdf readers skip).
    let mut ok = String::from(
        "<robot name=\"deep\"><link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link><gazebo>",
    );
    ok.push_str(&"<a>".repeat(MAX_XML_DEPTH - 2));
    ok.push_str(&"</a>".repeat(MAX_XML_DEPTH - 2));
    ok.push_str("</gazebo></robot>");
    UrdfRobot::from_str(&ok).unwrap();
}

/// A 100,000-link fixed chain (85 s before, an O(n^2) reachability loop) loads and roots in
/// seconds: one body carrying 100,000 frames. The bound is generous for a loaded CI machine;
/// the figure measured on an idle one is in the issue's closing note.
#[test]
fn a_100k_link_fixed_chain_loads_in_linear_time() {
    let text = chain(99_999, "fixed");
    let start = Instant::now();
    let robot = UrdfRobot::from_str(&text).unwrap();
    let model = Model::new(&robot, &Rooting::fixed("l0")).unwrap();
    let elapsed = start.elapsed();
    assert_eq!((model.frames().len(), model.nq(), model.n_bodies()), (100_000, 0, 1));
    assert!((model.total_mass() - 1e5).abs() < 1e-6);
    let tip = &model.frames()[model.frame_id("l99999").unwrap()];
    assert!((tip.placement.trans.z() - 999.99).abs() < 1e-6, "{:?}", tip.placement);
    if !cfg!(debug_assertions) {
        assert!(elapsed.as_secs_f64() < 20.0, "100k-link chain took {elapsed:?}");
    }
    // Rooted at the far end too.
    let at_tip = Model::new(&robot, &Rooting::fixed("l99999")).unwrap();
    assert_eq!(at_tip.frames()[at_tip.frame_id("l99999").unwrap()].placement, egait_rbd::Se3::IDENTITY);
    // Written back out (`Model::to_urdf`: every frame a link on a fixed joint, names kept
    // apart through hash sets) and read again in linear time too.
    let start = Instant::now();
    let copy = Model::from_urdf_str(&model.to_urdf(), &Rooting::fixed("l0")).unwrap();
    let elapsed = start.elapsed();
    assert_eq!((copy.frames().len(), copy.n_bodies()), (100_000, 1));
    let tip_again = &copy.frames()[copy.frame_id("l99999").unwrap()];
    assert!((tip_again.placement.trans - tip.placement.trans).max_abs() < 1e-9);
    if !cfg!(debug_assertions) {
        assert!(elapsed.as_secs_f64() < 20.0, "writing and reading it back took {elapsed:?}");
    }
}
