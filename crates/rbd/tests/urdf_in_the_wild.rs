//! URDFs as they are found in the wild (example-robot-data 6.0.0, shipped under
//! tests/robots/ with their notices) load as shipped: visual-only quirks are not read, and
//! exporter rounding noise in inertias is tolerated relative to the link's scale.

use egait_rbd::urdf::{INERTIA_TOLERANCE, inertia_scale};
use egait_rbd::{Mat3, Model, RbdError, Rooting, UrdfRobot};

fn robot_path(file: &str) -> String {
    format!("{}/../../tests/robots/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// Talos, G1 and iCub load from their files and root at their root link and at a foot,
/// with the joint counts and masses of their URDFs and no warning.
#[test]
fn talos_g1_and_icub_load_as_shipped() {
    for (file, foot, nq, mass) in [
        ("talos/talos_reduced.urdf", "left_sole_link", 32, 90.272),
        ("g1/g1_29dof_rev_1_0.urdf", "left_ankle_roll_link", 29, 33.341),
        ("icub/icub_reduced.urdf", "l_sole", 29, 28.347),
    ] {
        let robot = UrdfRobot::from_file(robot_path(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(robot.warnings.is_empty(), "{file}: {:?}", robot.warnings);
        for root in [robot.links[robot.root_link].name.as_str(), foot] {
            let model =
                Model::new(&robot, &Rooting::fixed(root)).unwrap_or_else(|e| panic!("{file} at {root}: {e}"));
            assert_eq!(model.nq(), nq, "{file}");
            assert!((model.total_mass() - mass).abs() < 1e-3, "{file}: {} kg", model.total_mass());
        }
    }
}

/// iCub's `head` (line 46) is a 1.33687 kg point mass written as `ixz="2.40741e-35"`, and
/// `r_hip_2` (line 609) has `ixx="-5.42101e-20"`: both load, with their mass and an
/// inertia about the CoM that is nil (to the round-off of storing it about the link origin).
#[test]
fn icub_noise_inertias_load_as_written() {
    let robot = UrdfRobot::from_file(robot_path("icub/icub_reduced.urdf")).unwrap();
    let head = &robot.links[robot.link_index("head").unwrap()];
    assert!((head.inertia.mass - 1.33687).abs() < 1e-12);
    let hip = &robot.links[robot.link_index("r_hip_2").unwrap()];
    assert!((hip.inertia.mass - 0.526).abs() < 1e-12);
    for link in [head, hip] {
        let nil = link.inertia.rot_at_com().max_abs();
        assert!(nil < 1e-15, "{}: {nil}", link.name);
    }
    // The text has the quirks that used to stop the load.
    let text = std::fs::read_to_string(robot_path("icub/icub_reduced.urdf")).unwrap();
    assert!(text.contains("<texture />") && text.contains(r#"ixz="2.40741e-35""#));
}

fn one_link(mass: f64, inertia: [f64; 6]) -> String {
    let [xx, xy, xz, yy, yz, zz] = inertia;
    format!(
        r#"<robot name="t"><link name="l"><inertial><mass value="{mass}"/><inertia ixx="{xx:e}" ixy="{xy:e}" ixz="{xz:e}" iyy="{yy:e}" iyz="{yz:e}" izz="{zz:e}"/></inertial></link></robot>"#
    )
}

/// The tolerance is relative: a negative eigenvalue just inside `1e-9` of the link's scale
/// is noise, one just outside is an error, for a heavy link and for a light one.
#[test]
fn the_inertia_tolerance_is_relative_to_the_link() {
    for (mass, i) in [(50.0, 2.0), (0.01, 1e-6)] {
        let scale = inertia_scale(mass, &Mat3::symmetric(i, 0.0, 0.0, i, 0.0, i));
        let limit = INERTIA_TOLERANCE * scale;
        // Eigenvalues of [[a, b], [b, a]] are a +- b: a = 0.5 i, b = 0.5 i + d gives -d.
        let with_negative = |d: f64| one_link(mass, [0.5 * i, 0.5 * i + d, 0.0, 0.5 * i, 0.0, i]);
        UrdfRobot::from_str(&with_negative(0.5 * limit)).unwrap_or_else(|e| panic!("m = {mass}: {e}"));
        match UrdfRobot::from_str(&with_negative(2.0 * limit)) {
            Err(RbdError::InertiaNotPositiveDefinite { eigenvalues, .. }) => {
                assert!(eigenvalues[0] < -limit, "{eigenvalues:?}")
            }
            other => panic!("m = {mass}: expected InertiaNotPositiveDefinite, got {other:?}"),
        }
    }
    // A point mass written as pure noise (iCub's exporter) loads, with no warning.
    for noise in [[0.0, 0.0, 2.4e-35, 0.0, 0.0, 0.0], [-5.4e-20, 0.0, 0.0, -5.4e-20, 0.0, 0.0]] {
        let robot = UrdfRobot::from_str(&one_link(1.3, noise)).unwrap();
        assert!(robot.warnings.is_empty(), "{:?}", robot.warnings);
    }
}

/// Visual-only and material elements are not read: a bare `<texture/>`, a material without
/// a colour, a visual mesh without a file name, unknown extension elements.
#[test]
fn visual_and_material_quirks_do_not_stop_a_dynamics_load() {
    let text = r#"<robot name="t">
  <material name="orphan"><texture/></material>
  <link name="l">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh/></geometry><material name="m"><texture/><color/></material></visual>
    <visual><geometry><teapot size="lots"/></geometry></visual>
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <gazebo reference="l"><mu1>0.9</mu1></gazebo>
</robot>"#;
    let robot = UrdfRobot::from_str(text).unwrap();
    assert_eq!(robot.links[0].collisions.len(), 1);
}
