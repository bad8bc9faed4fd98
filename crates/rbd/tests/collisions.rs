//! Collision geometry is kept per link, in the link frame, as the URDF writes it.

use egait_rbd::UrdfRobot;
use egait_rbd::urdf::Geometry;
use egait_rbd::{Mat3, RbdError, Vec3};

const G1: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/robots/g1/g1_29dof_rev_1_0.urdf");

/// The G1's ankle roll links carry four 5 mm contact spheres at the sole corners (lines
/// 204-227 of the file, the same on the right foot): all four are read, in file order, with
/// their origins in the link frame; a mesh collision keeps its file name and unit scale.
#[test]
fn g1_ankle_roll_links_have_their_four_contact_spheres() {
    let robot = UrdfRobot::from_file(G1).unwrap();
    let corners = [[-0.05, 0.025, -0.03], [-0.05, -0.025, -0.03], [0.12, 0.03, -0.03], [0.12, -0.03, -0.03]];
    for side in ["left", "right"] {
        let link = &robot.links[robot.link_index(&format!("{side}_ankle_roll_link")).unwrap()];
        assert_eq!(link.collisions.len(), 4, "{side}: {:?}", link.collisions);
        for (c, corner) in link.collisions.iter().zip(corners) {
            assert_eq!(c.geometry, Geometry::Sphere { radius: 0.005 }, "{side}: {c:?}");
            assert_eq!(c.origin.rot, Mat3::IDENTITY, "{side}: {c:?}");
            assert_eq!(c.origin.trans, Vec3(corner), "{side}: {c:?}");
        }
    }
    let pelvis = &robot.links[robot.link_index("pelvis_contour_link").unwrap()];
    let filename = "package://example-robot-data/robots/g1_description/meshes/pelvis_contour_link.STL";
    assert_eq!(
        pelvis.collisions.iter().map(|c| &c.geometry).collect::<Vec<_>>(),
        [&Geometry::Mesh { filename: filename.into(), scale: Vec3::new(1.0, 1.0, 1.0) }]
    );
}

fn one_link(collision: &str) -> String {
    format!(
        r#"<robot name="t"><link name="foot"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>{collision}</link></robot>"#
    )
}

/// Every URDF shape is converted with its dimensions, its origin (xyz and rpy) and a mesh's
/// scale (unit when absent).
#[test]
fn every_shape_kind_is_read() {
    let text = one_link(
        r#"<collision name="sole"><origin xyz="0.1 0.2 -0.3" rpy="0 0 1.5707963267948966"/><geometry><box size="0.2 0.1 0.02"/></geometry></collision>
           <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
           <collision><geometry><capsule radius="0.04" length="0.2"/></geometry></collision>
           <collision><geometry><sphere radius="0.01"/></geometry></collision>
           <collision><geometry><mesh filename="package://x/foot.stl" scale="-1 1 0.001"/></geometry></collision>
           <collision><geometry><mesh filename="foot.dae"/></geometry></collision>"#,
    );
    let robot = UrdfRobot::from_str(&text).unwrap();
    let c = &robot.links[0].collisions;
    assert_eq!(c.len(), 6);
    assert_eq!(c[0].name.as_deref(), Some("sole"));
    assert_eq!(c[0].geometry, Geometry::Box { size: Vec3::new(0.2, 0.1, 0.02) });
    assert_eq!(c[0].origin.trans, Vec3::new(0.1, 0.2, -0.3));
    // Yaw of 90 degrees: the shape's x axis is the link's y axis.
    let x_axis = c[0].origin.rot.column(0);
    assert!((x_axis - Vec3::Y).norm() < 1e-15, "{x_axis:?}");
    assert_eq!(c[1].geometry, Geometry::Cylinder { radius: 0.05, length: 0.3 });
    assert_eq!(c[2].geometry, Geometry::Capsule { radius: 0.04, length: 0.2 });
    assert_eq!(c[3].geometry, Geometry::Sphere { radius: 0.01 });
    assert_eq!(
        c[4].geometry,
        Geometry::Mesh { filename: "package://x/foot.stl".into(), scale: Vec3::new(-1.0, 1.0, 0.001) }
    );
    assert_eq!(
        c[5].geometry,
        Geometry::Mesh { filename: "foot.dae".into(), scale: Vec3::new(1.0, 1.0, 1.0) }
    );
    assert!(c[1].name.is_none());
}

/// A negative radius or a NaN in a collision element is refused, naming the link.
#[test]
fn impossible_shapes_are_refused() {
    let err = UrdfRobot::from_str(&one_link(
        r#"<collision><geometry><sphere radius="-0.01"/></geometry></collision>"#,
    ))
    .unwrap_err();
    assert!(matches!(err, RbdError::NegativeDimension { value: -0.01, .. }), "{err:?}");
    assert!(err.to_string().contains("`foot`"), "{err}");
    let err = UrdfRobot::from_str(&one_link(
        r#"<collision><origin xyz="0 NaN 0"/><geometry><sphere radius="0.01"/></geometry></collision>"#,
    ))
    .unwrap_err();
    assert!(matches!(err, RbdError::NonFinite { what: "collision origin", .. }), "{err:?}");
}
