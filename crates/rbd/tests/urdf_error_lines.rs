//! Every URDF error names what a user needs to fix it: the line in the file and the element,
//! link or joint (and the value when there is one). One case per `RbdError` variant; the
//! exhaustive `match` in `line_of` stops a new variant from being added without a case.

use egait_rbd::{Model, RbdError, Rooting, UrdfRobot};

/// A valid two-link arm, one element per line so that each case's line is unambiguous.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="t">
<link name="base">
  <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
</link>
<link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="shoulder" type="revolute">
  <parent link="base"/><child link="arm"/>
  <axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="10" velocity="1"/>
</joint>
</robot>
"#;

/// The line an error reports, for the variants that have one.
fn line_of(e: &RbdError) -> Option<usize> {
    use RbdError::*;
    match e {
        Xml { line, .. }
        | NestingTooDeep { line, .. }
        | TooManyAttributes { line, .. }
        | XacroLeftover { line, .. }
        | NotARobot { line, .. }
        | MissingElement { line, .. }
        | MissingAttribute { line, .. }
        | BadNumber { line, .. }
        | RepeatedElement { line, .. }
        | UnknownJointType { line, .. }
        | UnknownGeometry { line, .. }
        | DuplicateName { line, .. }
        | UnknownLink { line, .. }
        | Cycle { line, .. }
        | ZeroAxis { line, .. }
        | AxisTooLong { line, .. }
        | InvertedLimits { line, .. }
        | NegativeLimit { line, .. }
        | NegativeMass { line, .. }
        | NegativeDimension { line, .. }
        | InertiaNotPositiveDefinite { line, .. }
        | InertiaOverflow { line, .. }
        | NonFinite { line, .. } => Some(*line),
        MultipleRoots { lines, .. } => lines.first().copied(),
        // Not about a place in the file: a file that cannot be read, a name asked for by
        // the caller (or a name given twice), a property of the whole robot.
        File(_)
        | UnknownFrame { .. }
        | DuplicateFrame { .. }
        | UnknownJoint { .. }
        | ZeroTotalMass { .. }
        | TotalMassNotFinite { .. }
        | Empty => None,
    }
}

/// `ARM` with `from` replaced by `to` (which must occur).
fn arm_with(from: &str, to: &str) -> String {
    assert!(ARM.contains(from), "{from}");
    ARM.replacen(from, to, 1)
}

/// Loads `text` (rooted at `base`), expects an error of the named variant reported at
/// `line`, whose message contains every one of `names`.
fn check(case: &str, text: &str, variant: &str, line: Option<usize>, names: &[&str]) {
    let result = UrdfRobot::from_str(text).and_then(|r| Model::new(&r, &Rooting::fixed("base")));
    let e = match result {
        Ok(_) => panic!("{case}: accepted"),
        Err(e) => e,
    };
    let debug = format!("{e:?}");
    assert!(debug.starts_with(variant), "{case}: expected {variant}, got {debug}");
    assert_eq!(line_of(&e), line, "{case}: {e}");
    let msg = e.to_string();
    if let Some(line) = line {
        assert!(msg.contains(&format!("line {line}")), "{case}: no line in `{msg}`");
    }
    for name in names {
        assert!(msg.contains(name), "{case}: `{name}` missing from `{msg}`");
    }
}

/// Name, URDF text, expected variant, expected line, texts the message must contain.
type Case<'a> = (&'a str, String, &'a str, Option<usize>, Vec<&'a str>);

#[test]
fn every_error_names_its_line_and_element() {
    let inertia = r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>"#;
    let cases: Vec<Case> = vec![
        ("unclosed", arm_with("</joint>", ""), "Xml", Some(12), vec!["</robot>"]),
        (
            "deep",
            arm_with("<axis", &format!("{}<axis", "<x>".repeat(70))),
            "NestingTooDeep",
            Some(9),
            vec!["64"],
        ),
        (
            "xacro",
            arm_with(r#"upper="1""#, r#"upper="${pi/2}""#),
            "XacroLeftover",
            Some(10),
            vec!["${pi/2}", "run xacro first"],
        ),
        ("root", ARM.replace("robot", "model"), "NotARobot", Some(2), vec!["<model>", "<robot>"]),
        (
            "no limit",
            arm_with(r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#, ""),
            "MissingElement",
            Some(7),
            vec!["<limit>", "`shoulder`"],
        ),
        (
            "no mass",
            arm_with(r#"<mass value="1"/>"#, ""),
            "MissingElement",
            Some(4),
            vec!["<mass>", "<inertial> of link `base`"],
        ),
        (
            "no effort",
            arm_with(r#" effort="10""#, ""),
            "MissingAttribute",
            Some(10),
            vec!["`effort`", "<limit> of joint `shoulder`"],
        ),
        (
            "bad float",
            arm_with(r#"ixz="0""#, r#"ixz="0.0.1""#),
            "BadNumber",
            Some(4),
            vec!["<inertia> of link `base`", "`ixz`", "\"0.0.1\"", "a number"],
        ),
        (
            "short axis",
            arm_with(r#"xyz="0 0 1""#, r#"xyz="0 1""#),
            "BadNumber",
            Some(9),
            vec!["<axis> of joint `shoulder`", "\"0 1\"", "three numbers"],
        ),
        (
            "two axes",
            arm_with("<axis", "<axis xyz=\"1 0 0\"/>\n  <axis"),
            "RepeatedElement",
            Some(10),
            vec!["<axis> of joint `shoulder`", "line 9"],
        ),
        (
            "type",
            arm_with("revolute", "floating"),
            "UnknownJointType",
            Some(7),
            vec!["`shoulder`", "`floating`"],
        ),
        (
            "geometry",
            arm_with("</link>", "<collision><geometry><cone/></geometry></collision></link>"),
            "UnknownGeometry",
            Some(5),
            vec!["`base`", "<cone>"],
        ),
        (
            "duplicate",
            arm_with("name=\"arm\"", "name=\"base\""),
            "DuplicateName",
            Some(6),
            vec!["`base`", "line 3"],
        ),
        (
            "unknown link",
            arm_with("<child link=\"arm\"/>", "<child link=\"hand\"/>"),
            "UnknownLink",
            Some(8),
            vec!["`shoulder`", "`hand`"],
        ),
        (
            "roots",
            arm_with("</robot>", "<link name=\"loose\"/>\n</robot>"),
            "MultipleRoots",
            Some(3),
            vec!["`base` (line 3)", "`loose` (line 12)"],
        ),
        (
            "cycle",
            arm_with(
                "</robot>",
                "<joint name=\"back\" type=\"fixed\"><parent link=\"arm\"/><child link=\"base\"/></joint>\n</robot>",
            ),
            "Cycle",
            Some(12),
            vec!["`back`"],
        ),
        ("zero axis", arm_with(r#"xyz="0 0 1""#, r#"xyz="0 0 0""#), "ZeroAxis", Some(9), vec!["`shoulder`"]),
        (
            "huge axis",
            arm_with(r#"xyz="0 0 1""#, r#"xyz="1e200 1e200 0""#),
            "AxisTooLong",
            Some(9),
            vec!["`shoulder`", "overflows"],
        ),
        (
            "inverted",
            arm_with(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#),
            "InvertedLimits",
            Some(10),
            vec!["`shoulder`", "1", "-1"],
        ),
        (
            "effort",
            arm_with(r#"effort="10""#, r#"effort="-10""#),
            "NegativeLimit",
            Some(10),
            vec!["`shoulder`", "effort", "-10"],
        ),
        (
            "velocity",
            arm_with(r#"velocity="1""#, r#"velocity="-1""#),
            "NegativeLimit",
            Some(10),
            vec!["`shoulder`", "velocity"],
        ),
        (
            "mass",
            arm_with(r#"<mass value="1"/>"#, r#"<mass value="-2"/>"#),
            "NegativeMass",
            Some(4),
            vec!["`base`", "-2"],
        ),
        (
            "radius",
            arm_with(
                "</link>",
                "<collision><geometry>\n<sphere radius=\"-1\"/></geometry></collision></link>",
            ),
            "NegativeDimension",
            Some(6),
            vec!["`base`", "-1"],
        ),
        (
            "inertia",
            arm_with(r#"ixy="0""#, r#"ixy="0.02""#),
            "InertiaNotPositiveDefinite",
            Some(4),
            vec!["`base`"],
        ),
        (
            "nan limit",
            arm_with(r#"upper="1""#, r#"upper="NaN""#),
            "NonFinite",
            Some(10),
            vec!["upper limit", "`shoulder`", "NaN"],
        ),
        (
            "inf limit",
            arm_with(r#"lower="-1""#, r#"lower="-inf""#),
            "NonFinite",
            Some(10),
            vec!["lower limit", "-inf"],
        ),
        (
            "nan origin",
            arm_with("<parent", "<origin xyz=\"0 nan 0\"/>\n  <parent"),
            "NonFinite",
            Some(8),
            vec!["joint origin", "`shoulder`"],
        ),
        (
            "massless",
            ARM.replace(r#"<mass value="1"/>"#, r#"<mass value="0"/>"#)
                .replace(inertia, r#"<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#),
            "ZeroTotalMass",
            None,
            vec!["`t`", "0 kg"],
        ),
        (
            "many attributes",
            arm_with(
                r#"<axis xyz="0 0 1"/>"#,
                &format!("<axis{}/>", (0..300).map(|i| format!(" a{i}=\"0\"")).collect::<String>()),
            ),
            "TooManyAttributes",
            Some(9),
            vec!["<axis>", "256"],
        ),
        (
            "repeated attribute",
            arm_with(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 1" xyz="1 0 0"/>"#),
            "Xml",
            Some(9),
            vec!["<axis>", "`xyz`", "twice"],
        ),
        (
            // Finite entries whose largest principal moment (2e308) exceeds f64.
            "eigenvalue overflow",
            arm_with(inertia, r#"<inertia ixx="1e308" ixy="1e308" ixz="0" iyy="1e308" iyz="0" izz="0"/>"#),
            "InertiaOverflow",
            Some(4),
            vec!["`base`", "principal moments: inf"],
        ),
        (
            // Diagonal entries whose squares overflow once made the eigenvalue formula skip
            // the (larger) off-diagonal entry: this clearly indefinite matrix passed.
            "large indefinite inertia",
            arm_with(
                inertia,
                r#"<inertia ixx="1e154" ixy="1e160" ixz="0" iyy="1e154" iyz="0" izz="1e154"/>"#,
            ),
            "InertiaNotPositiveDefinite",
            Some(4),
            vec!["`base`", "e160"],
        ),
        (
            // A trace that overflows makes the noise tolerance infinite: the negative
            // moment izz = -1 would pass the positive-definiteness check.
            "trace overflow",
            arm_with(inertia, r#"<inertia ixx="1e308" ixy="0" ixz="0" iyy="1e308" iyz="0" izz="-1"/>"#),
            "InertiaOverflow",
            Some(4),
            vec!["`base`", "inertia trace: inf"],
        ),
        (
            // A finite mass and origin whose parallel-axis term m |c|^2 overflows.
            "moved inertia overflow",
            arm_with("<inertial><mass", r#"<inertial><origin xyz="0 1e200 0"/><mass"#),
            "InertiaOverflow",
            Some(4),
            vec!["`base`", "inertia about the link frame"],
        ),
        (
            "infinite total mass",
            ARM.replace(r#"<mass value="1"/>"#, r#"<mass value="1e308"/>"#),
            "TotalMassNotFinite",
            None,
            vec!["`t`", "inf kg"],
        ),
        ("empty", "<robot name=\"t\"></robot>".into(), "Empty", None, vec!["no link"]),
    ];
    for (case, text, variant, line, names) in &cases {
        check(case, text, variant, *line, names);
    }
    // The names the caller asks for, and the file itself.
    let model = Model::from_urdf_str(ARM, &Rooting::fixed("base")).unwrap();
    let e = model.frame_id("hand").unwrap_err();
    assert!(
        matches!(e, RbdError::UnknownFrame { .. })
            && e.to_string().contains("`hand`")
            && e.to_string().contains("arm"),
        "{e}"
    );
    let e = model.joint_index("elbow").unwrap_err();
    assert!(matches!(e, RbdError::UnknownJoint { .. }) && e.to_string().contains("shoulder"), "{e}");
    let e = UrdfRobot::from_file("/dev/zero").unwrap_err();
    assert!(
        matches!(e, RbdError::File(_))
            && e.to_string().contains("/dev/zero")
            && e.to_string().contains("device"),
        "{e}"
    );
}

/// The file path is named for every way a file cannot be read: missing, a folder, a FIFO.
#[cfg(unix)]
#[test]
fn unreadable_files_name_the_path_and_why() {
    let dir = egait_test_support::files::scratch_dir("egait-rbd-urdf-file", "unreadable");
    let fifo = dir.join("robot.urdf");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().map(|s| s.success()).unwrap_or(false);
    if made {
        // Opening a FIFO for reading would block forever; the metadata check refuses it first.
        let e = UrdfRobot::from_file(&fifo).unwrap_err();
        assert!(e.to_string().contains("FIFO") && e.to_string().contains("robot.urdf"), "{e}");
    }
    let e = UrdfRobot::from_file(&dir).unwrap_err();
    assert!(e.to_string().contains("folder"), "{e}");
    let e = UrdfRobot::from_file(dir.join("missing.urdf")).unwrap_err();
    assert!(e.to_string().contains("missing.urdf"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
