//! Frames that are not URDF links: `Model::add_frame` and a rooting at an offset from a link.
//!
//! Both must behave exactly like a massless URDF link welded at that offset: the added
//! frame's pose is its parent's pose times its placement, and a tree rooted at an offset
//! has the dynamics of the tree rooted at such a link.

mod common;

use common::*;
use egait_rbd::spatial::rotation::from_rpy;
use egait_rbd::{
    Data, Model, Motion, RbdError, RootState, Rooting, Se3, Vec3, center_of_mass, forward_kinematics,
    frame_pose, rnea, robots::ROMEO_URDF,
};

/// Round-off of the few extra products the two constructions may differ by.
const EXACT: f64 = 1e-12;

/// A pose with rotation and translation, so that a mix-up of the offset with its inverse shows.
fn offset() -> (Se3, &'static str) {
    let (xyz, rpy) = ([0.013, -0.021, -0.065], [0.1, -0.2, 0.3]);
    let pose = Se3::new(from_rpy(rpy[0], rpy[1], rpy[2]), Vec3::new(xyz[0], xyz[1], xyz[2]));
    let origin = "<origin xyz=\"0.013 -0.021 -0.065\" rpy=\"0.1 -0.2 0.3\"/>";
    (pose, origin)
}

/// ROMEO with a massless link `test_sole` welded to `link` at [`offset`].
fn romeo_with_link(link: &str) -> String {
    let (_, origin) = offset();
    let extra = format!(
        "<link name=\"test_sole\"/>\n<joint name=\"test_sole_joint\" type=\"fixed\">\n<parent link=\"{link}\"/>\n\
         <child link=\"test_sole\"/>\n{origin}\n</joint>\n</robot>"
    );
    let end = ROMEO_URDF.rfind("</robot>").expect("ROMEO ends with </robot>");
    format!("{}{extra}", &ROMEO_URDF[..end])
}

/// A joint configuration away from every symmetry (same for every model: q is in URDF order).
fn joint_state(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = (0..n).map(|i| 0.3 * (1.7 * i as f64 + 0.4).sin()).collect();
    let qd = (0..n).map(|i| 0.8 * (0.9 * i as f64 + 1.1).cos()).collect();
    let qdd = (0..n).map(|i| 1.5 * (2.3 * i as f64 - 0.2).sin()).collect();
    (q, qd, qdd)
}

fn se3_err(a: &Se3, b: &Se3) -> f64 {
    (a.rot - b.rot).max_abs().max((a.trans - b.trans).max_abs())
}

#[test]
fn an_added_frame_is_its_parent_frame_times_its_placement() {
    let (placement, _) = offset();
    let mut model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let n_frames = model.frames().len();
    for parent_name in ["r_ankle", "l_sole", "LElbowYawLink", "gaze"] {
        let parent = model.frame_id(parent_name).unwrap();
        let name = format!("{parent_name}_added");
        let id = model.add_frame(&name, parent, placement).unwrap();
        assert_eq!(model.frame_id(&name).unwrap(), id);
        assert_eq!(model.frames()[id].body, model.frames()[parent].body, "{name} is on its parent's body");
    }
    assert_eq!(model.frames().len(), n_frames + 4);
    let mut data = Data::new(&model);
    let (q, _, _) = joint_state(model.nq());
    forward_kinematics(&model, &mut data, &q);
    for parent_name in ["r_ankle", "l_sole", "LElbowYawLink", "gaze"] {
        let parent = frame_pose(&model, &data, model.frame_id(parent_name).unwrap());
        let added = frame_pose(&model, &data, model.frame_id(&format!("{parent_name}_added")).unwrap());
        let err = se3_err(&added, &(parent * placement));
        assert!(err < EXACT, "{parent_name}_added: {err:e}");
    }
}

#[test]
fn an_added_frame_keeps_its_name_unique() {
    let mut model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let parent = model.frame_id("l_ankle").unwrap();
    let n_frames = model.frames().len();
    let e = model.add_frame("r_sole", parent, Se3::IDENTITY).unwrap_err();
    assert!(matches!(&e, RbdError::DuplicateFrame { name } if name == "r_sole"), "{e:?}");
    assert!(e.to_string().contains("already has a frame named `r_sole`"), "{e}");
    model.add_frame("new_frame", parent, Se3::IDENTITY).unwrap();
    let e = model.add_frame("new_frame", parent, Se3::IDENTITY).unwrap_err();
    assert!(matches!(&e, RbdError::DuplicateFrame { name } if name == "new_frame"), "{e:?}");
    assert_eq!(model.frames().len(), n_frames + 1, "a refused frame is not added");
}

#[test]
fn a_rooting_offset_named_as_a_link_is_refused() {
    let rooting = Rooting::fixed("l_ankle").with_offset("r_sole", Se3::IDENTITY);
    let e = Model::from_urdf_str(ROMEO_URDF, &rooting).unwrap_err();
    assert!(matches!(&e, RbdError::DuplicateFrame { name } if name == "r_sole"), "{e:?}");
}

/// Fixed root: rooting at an offset from `link` gives the torques, ground wrench, CoM and
/// frame poses of rooting at a real link welded there.
#[test]
fn a_fixed_rooting_at_an_offset_is_a_rooting_at_a_welded_link() {
    let (placement, _) = offset();
    // A foot link (with moving joints on both sides once rooted) and a leaf link.
    for link in ["l_ankle", "LAnklePitchLink", "LWristYawLink"] {
        let welded = Model::from_urdf_str(&romeo_with_link(link), &Rooting::fixed("test_sole")).unwrap();
        let rooting = Rooting::fixed(link).with_offset("test_sole", placement);
        let offset = Model::from_urdf_str(ROMEO_URDF, &rooting).unwrap();
        assert_same_dynamics(&welded, &offset, RootState::default(), link);
    }
}

/// Free-flyer root: the same with a moving root (its twist and acceleration in the root
/// frame, which both models share).
#[test]
fn a_free_flyer_rooting_at_an_offset_is_a_rooting_at_a_welded_link() {
    let (placement, _) = offset();
    let root = RootState {
        pose: Se3::new(from_rpy(0.2, 0.1, -0.4), Vec3::new(0.3, -0.1, 0.05)),
        velocity: Motion::new(Vec3::new(0.3, -0.5, 0.2), Vec3::new(0.1, 0.4, -0.3)),
        acceleration: Motion::new(Vec3::new(-1.0, 0.7, 0.4), Vec3::new(0.6, -0.2, 1.1)),
    };
    for link in ["l_ankle", "LAnklePitchLink"] {
        let welded = Model::from_urdf_str(&romeo_with_link(link), &Rooting::free_flyer("test_sole")).unwrap();
        let rooting = Rooting::free_flyer(link).with_offset("test_sole", placement);
        let offset = Model::from_urdf_str(ROMEO_URDF, &rooting).unwrap();
        assert_same_dynamics(&welded, &offset, root, link);
    }
}

fn assert_same_dynamics(welded: &Model, offset: &Model, root: RootState, link: &str) {
    assert_eq!(
        offset.frames()[offset.root_frame()].name,
        "test_sole",
        "{link}: the offset frame is the root"
    );
    assert_eq!(offset.body_names()[0], "test_sole", "{link}: the offset frame names the root body");
    assert_eq!(welded.joint_names().collect::<Vec<_>>(), offset.joint_names().collect::<Vec<_>>());
    assert_eq!(welded.n_bodies(), offset.n_bodies());
    let (q, qd, qdd) = joint_state(welded.nq());
    let (mut dw, mut d_o) = (Data::new(welded), Data::new(offset));
    dw.root = root;
    d_o.root = root;
    let tau_w = rnea(welded, &mut dw, &q, &qd, &qdd).to_vec();
    let tau_o = rnea(offset, &mut d_o, &q, &qd, &qdd).to_vec();
    let err = rel_err(&tau_o, &tau_w);
    assert!(err < EXACT, "{link}: torques differ by {err:e}");
    let err = rel_err(&d_o.root_wrench.to_array(), &dw.root_wrench.to_array());
    assert!(err < EXACT, "{link}: root wrenches differ by {err:e}");
    let (cw, co) = (center_of_mass(welded, &mut dw, &q), center_of_mass(offset, &mut d_o, &q));
    let err = abs_err(&v3(co), &v3(cw));
    assert!(err < EXACT, "{link}: CoMs differ by {err:e}");
    forward_kinematics(welded, &mut dw, &q);
    forward_kinematics(offset, &mut d_o, &q);
    for (fid, frame) in welded.frames().iter().enumerate() {
        let f_o = offset.frame_id(&frame.name).unwrap();
        let err = se3_err(&frame_pose(offset, &d_o, f_o), &frame_pose(welded, &dw, fid));
        assert!(err < EXACT, "{link}: frame {} differs by {err:e}", frame.name);
    }
}
