//! `egait model` end to end: the embedded ROMEO summary and the error path for a bad URDF.

use std::process::Command;

fn egait() -> Command {
    Command::new(env!("CARGO_BIN_EXE_egait"))
}

#[test]
fn model_summary_of_the_embedded_romeo_works_from_any_directory() {
    // Run from a directory with no assets: the robot must be embedded in the binary.
    let dir = std::env::temp_dir();
    let out = egait().arg("model").current_dir(&dir).output().expect("egait runs");
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    // The figures DESIGN.md and the ROMEO notice give: 31 DoF, 40.529 kg, two soles.
    assert!(text.contains("dof: 31"), "{text}");
    assert!(text.contains("mass: 40.529 kg"), "{text}");
    assert!(text.contains("l_sole") && text.contains("r_sole"), "{text}");
    // Joint limits straight from the URDF (LKneePitch: 0 .. 2.00713 rad, 38.17 N m).
    let knee = text.lines().find(|l| l.contains("LKneePitch ")).expect("knee row");
    assert!(knee.contains("0.0000") && knee.contains("2.0071") && knee.contains("38.170"), "{knee}");
    // The two upstream inertia typos are reported, not hidden.
    assert!(text.contains("RShoulderYawLink") && text.contains("RElbowYawLink"), "{text}");
}

#[test]
fn a_bad_urdf_is_exit_code_2_with_the_reason() {
    let dir = egait_test_support::files::scratch_dir("egait-cli-model", "bad-urdf");
    let path = dir.join("zero_axis.urdf");
    std::fs::write(
        &path,
        r#"<robot name="r"><link name="a"/><link name="b"/>
           <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    let out = egait().arg("model").arg(&path).output().expect("egait runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("joint `j`") && err.contains("zero length") && err.contains("zero_axis.urdf"),
        "{err}"
    );

    let missing = dir.join("missing.urdf");
    let out = egait().arg("model").arg(&missing).output().expect("egait runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.urdf"));
    std::fs::remove_dir_all(&dir).ok();
}
