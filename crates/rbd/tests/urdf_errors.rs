//! URDF loading: every malformed input gives the right `RbdError` variant with a message
//! that names the culprit, and ROMEO loads with the facts the rest of egait relies on.

use egait_rbd::{Model, ModelWarning, RbdError, Rooting, UrdfRobot, robots::ROMEO_URDF};

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{INERTIAL}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>"#
    )
}

fn robot(body: &[String]) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"t\">\n{}\n</robot>\n", body.join("\n"))
}

/// A valid two-link arm, the base the error cases perturb.
fn arm() -> Vec<String> {
    vec![link("base"), link("arm"), joint("shoulder", "revolute", "base", "arm")]
}

fn parse_err(text: &str) -> RbdError {
    match UrdfRobot::from_str(text) {
        Ok(_) => panic!("accepted an invalid URDF:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn the_base_arm_is_valid() {
    let model = Model::from_urdf_str(&robot(&arm()), &Rooting::fixed("base")).unwrap();
    assert_eq!(model.nq(), 1);
    assert!((model.total_mass() - 2.0).abs() < 1e-15);
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let path = "/nonexistent/dir/robot.urdf";
    match Model::from_urdf_file(path, &Rooting::fixed("base")) {
        Err(e @ RbdError::File(_)) => {
            let msg = e.to_string();
            assert!(msg.contains(path), "{msg}");
        }
        other => panic!("expected File, got {other:?}"),
    }
}

#[test]
fn bad_xml_is_an_xml_error() {
    for text in ["<robot name=\"t\"><link name=\"a\">", "not xml at all"] {
        match parse_err(text) {
            RbdError::Xml { message, line: 1 } => assert!(!message.is_empty()),
            other => panic!("expected Xml for {text:?}, got {other:?}"),
        }
    }
    // Well-formed XML that misses a required attribute names the element and the attribute.
    match parse_err("<robot name=\"t\"><link/></robot>") {
        e @ RbdError::MissingAttribute { attribute: "name", line: 1, .. } => {
            assert!(e.to_string().contains("<link>"), "{e}")
        }
        other => panic!("expected MissingAttribute, got {other:?}"),
    }
}

#[test]
fn several_roots_are_listed() {
    let mut body = arm();
    body.push(link("loose"));
    match parse_err(&robot(&body)) {
        e @ RbdError::MultipleRoots { .. } => {
            let msg = e.to_string();
            assert!(msg.contains("base") && msg.contains("loose"), "{msg}");
            let RbdError::MultipleRoots { roots, .. } = e else { unreachable!() };
            assert_eq!(roots, ["base", "loose"]);
        }
        other => panic!("expected MultipleRoots, got {other:?}"),
    }
}

#[test]
fn cycles_are_rejected() {
    // A closed loop a -> b -> c -> a (no root at all).
    let body = vec![
        link("a"),
        link("b"),
        link("c"),
        joint("ab", "revolute", "a", "b"),
        joint("bc", "revolute", "b", "c"),
        joint("ca", "revolute", "c", "a"),
    ];
    assert!(matches!(parse_err(&robot(&body)), RbdError::Cycle { .. }));
    // A loop closed by a second parent joint of one link (the root still exists).
    let body = vec![
        link("base"),
        link("l"),
        link("r"),
        link("tip"),
        joint("bl", "revolute", "base", "l"),
        joint("br", "revolute", "base", "r"),
        joint("lt", "revolute", "l", "tip"),
        joint("rt", "revolute", "r", "tip"),
    ];
    match parse_err(&robot(&body)) {
        e @ RbdError::Cycle { .. } => assert!(e.to_string().contains("`tip`"), "{e}"),
        other => panic!("expected Cycle, got {other:?}"),
    }
    // A loop of two links hanging off nothing, beside a valid root.
    let mut body = arm();
    body.extend([link("x"), link("y"), joint("xy", "revolute", "x", "y"), joint("yx", "revolute", "y", "x")]);
    assert!(matches!(parse_err(&robot(&body)), RbdError::Cycle { .. }));
}

#[test]
fn unknown_joint_types_name_the_joint_type_and_line() {
    for kind in ["weird", "floating", "planar"] {
        let text = robot(&[link("base"), link("arm"), joint("shoulder", kind, "base", "arm")]);
        match parse_err(&text) {
            e @ RbdError::UnknownJointType { .. } => {
                let msg = e.to_string();
                assert!(msg.contains("shoulder") && msg.contains(kind), "{msg}");
                assert!(msg.contains("revolute") && msg.contains("fixed"), "lists the accepted types: {msg}");
                let RbdError::UnknownJointType { line, .. } = e else { unreachable!() };
                assert_eq!(line, 5, "the joint is on line 5 of {text}");
            }
            other => panic!("expected UnknownJointType for {kind}, got {other:?}"),
        }
    }
}

#[test]
fn a_zero_axis_is_rejected() {
    let text = robot(&arm()).replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#);
    match parse_err(&text) {
        e @ RbdError::ZeroAxis { .. } => assert!(e.to_string().contains("shoulder"), "{e}"),
        other => panic!("expected ZeroAxis, got {other:?}"),
    }
}

#[test]
fn a_negative_mass_is_rejected() {
    let text = robot(&arm()).replacen(r#"<mass value="1"/>"#, r#"<mass value="-2.5"/>"#, 1);
    match parse_err(&text) {
        e @ RbdError::NegativeMass { .. } => {
            let msg = e.to_string();
            assert!(msg.contains("base") && msg.contains("-2.5"), "{msg}");
        }
        other => panic!("expected NegativeMass, got {other:?}"),
    }
}

#[test]
fn a_non_positive_definite_inertia_is_rejected() {
    // Eigenvalues of [[0.01, 0.02, 0], [0.02, 0.01, 0], [0, 0, 0.01]]: -0.01, 0.01, 0.03.
    let text = robot(&arm()).replacen(r#"ixy="0""#, r#"ixy="0.02""#, 2);
    match parse_err(&text) {
        e @ RbdError::InertiaNotPositiveDefinite { .. } => {
            assert!(e.to_string().contains("base"), "{e}");
            let RbdError::InertiaNotPositiveDefinite { eigenvalues, .. } = e else { unreachable!() };
            assert!((eigenvalues[0] + 0.01).abs() < 1e-12, "{eigenvalues:?}");
        }
        other => panic!("expected InertiaNotPositiveDefinite, got {other:?}"),
    }
    // Zero principal moments are the positive semi-definite limit (a point mass, a thin rod):
    // accepted; (0, 0, 0.01) breaks the triangle inequality, which is a warning, not an error.
    let flat =
        robot(&arm()).replacen(r#"ixx="0.01""#, r#"ixx="0""#, 1).replacen(r#"iyy="0.01""#, r#"iyy="0""#, 1);
    let loaded = UrdfRobot::from_str(&flat).unwrap();
    assert!(matches!(&loaded.warnings[..], [ModelWarning::ImpossibleInertia { link, .. }] if link == "base"));
}

#[test]
fn an_unknown_root_lists_the_valid_frames() {
    match Model::from_urdf_str(&robot(&arm()), &Rooting::fixed("hand")) {
        Err(e @ RbdError::UnknownFrame { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("hand") && msg.contains("base") && msg.contains("arm"), "{msg}");
        }
        other => panic!("expected UnknownFrame, got {other:?}"),
    }
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let msg = model.frame_id("l_foot").unwrap_err().to_string();
    assert!(msg.contains("l_sole") && msg.contains("r_sole") && msg.contains("base_link"), "{msg}");
    let msg = model.joint_index("LKnee").unwrap_err().to_string();
    assert!(msg.contains("LKneePitch"), "{msg}");
}

#[test]
fn other_malformed_inputs() {
    let mut body = arm();
    body.push(link("arm"));
    assert!(matches!(parse_err(&robot(&body)), RbdError::DuplicateName { what: "link", .. }));
    let mut body = arm();
    body.extend([link("hand"), joint("shoulder", "revolute", "arm", "hand")]);
    assert!(matches!(parse_err(&robot(&body)), RbdError::DuplicateName { what: "joint", .. }));
    let body = vec![link("base"), joint("j", "revolute", "base", "ghost")];
    match parse_err(&robot(&body)) {
        e @ RbdError::UnknownLink { .. } => assert!(e.to_string().contains("ghost"), "{e}"),
        other => panic!("expected UnknownLink, got {other:?}"),
    }
    let text = robot(&arm()).replacen(r#"<mass value="1"/>"#, r#"<mass value="NaN"/>"#, 1);
    assert!(matches!(parse_err(&text), RbdError::NonFinite { what: "mass", .. }));
}

/// A ROS `<transmission>` names its joint in a `<joint name="...">` child without a type
/// attribute: common in real robot descriptions, valid URDF, and not a joint definition.
#[test]
fn transmissions_are_not_joints() {
    let mut body = arm();
    body.push(
        r#"<transmission name="shoulder_trans"><type>transmission_interface/SimpleTransmission</type>
  <joint name="shoulder"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
  <actuator name="shoulder_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
</transmission>"#
            .to_owned(),
    );
    let model = Model::from_urdf_str(&robot(&body), &Rooting::fixed("base")).unwrap();
    assert_eq!(model.nq(), 1);
    // A joint definition without a type is still an error: the type is required.
    let text = robot(&arm()).replace(r#" type="revolute""#, "");
    assert!(
        matches!(parse_err(&text), RbdError::MissingAttribute { attribute: "type", .. }),
        "{:?}",
        UrdfRobot::from_str(&text).err()
    );
}

/// A commented-out joint is not a joint, whatever its type; a real one after the comment is
/// still checked.
#[test]
fn commented_out_joints_are_ignored() {
    let mut body = arm();
    body.push(r#"<!-- <joint name="old" type="floating"> removed </joint> -->"#.to_owned());
    let model = Model::from_urdf_str(&robot(&body), &Rooting::fixed("base")).unwrap();
    assert_eq!(model.nq(), 1);
    body.extend([link("hand"), joint("wrist", "weird", "arm", "hand")]);
    match parse_err(&robot(&body)) {
        RbdError::UnknownJointType { joint, kind, .. } => {
            assert_eq!((joint.as_str(), kind.as_str()), ("wrist", "weird"))
        }
        other => panic!("expected UnknownJointType, got {other:?}"),
    }
}

#[test]
fn romeo_facts() {
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    assert_eq!(model.nq(), 31);
    assert_eq!(model.nv(), 31);
    assert!((model.total_mass() - 40.529).abs() < 1e-3, "mass {}", model.total_mass());
    let soles: Vec<&str> =
        model.frames().iter().map(|f| f.name.as_str()).filter(|n| n.ends_with("_sole")).collect();
    assert_eq!(soles, ["l_sole", "r_sole"]);
    let free = Model::from_urdf_str(ROMEO_URDF, &Rooting::free_flyer("base_link")).unwrap();
    assert_eq!((free.nq(), free.nv()), (31, 37));
    // Joint order is URDF order whatever the root.
    let names: Vec<&str> = model.joint_names().collect();
    assert_eq!(names, free.joint_names().collect::<Vec<_>>());
    assert_eq!(model.joint_index("LKneePitch").unwrap(), free.joint_index("LKneePitch").unwrap());

    let mut warned: Vec<&str> = model
        .warnings()
        .iter()
        .map(|w| match w {
            ModelWarning::ImpossibleInertia { link, .. } => link.as_str(),
        })
        .collect();
    warned.sort_unstable();
    assert_eq!(warned, ["RElbowYawLink", "RShoulderYawLink"]);
    for w in model.warnings() {
        let ModelWarning::ImpossibleInertia { principal_moments: [a, b, c], .. } = w;
        assert!(a + b < *c && *a > 0.0, "{w}");
        assert!(w.to_string().contains("triangle inequality"), "{w}");
    }
}
