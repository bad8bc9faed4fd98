//! Property 4: re-rooting invariance. One physical motion described from two roots gives the
//! same joint torques, the same external wrench and the same kinematics.
//!
//! Model A is fixed at link `a` (world = frame a). Its RNEA gives tau_A and the ground wrench
//! W (the world's wrench on a, frame a, about its origin). Model B is a free-flyer rooted at
//! link `b`, whose root state is link b's motion in A (pose, body twist, body-frame twist
//! derivative, converted from A's world-aligned frame velocity and classical acceleration),
//! with W applied as an external wrench on the body carrying frame a. B's RNEA must give
//! tau_A and a zero root wrench (nothing else holds the robot). Re-rooting reverses joints
//! (their axis and placement are inverted) and regroups fixed links, so this checks the
//! tree construction and every algorithm's handling of reversed joints against the URDF's
//! own direction.
//!
//! Tolerances: identities up to round-off, 1e-9 relative (see dynamics_properties.rs).

mod common;

use common::*;
use egait_rbd::{
    Data, Force, Model, Motion, RootState, Rooting, Se3, center_of_mass, forward_kinematics,
    forward_kinematics_acceleration, frame_acceleration, frame_pose, frame_velocity, rnea,
    rnea_with_external_forces,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

const EXACT: f64 = 1e-9;

fn se3_err(a: &Se3, b: &Se3) -> f64 {
    (a.rot - b.rot).max_abs().max((a.trans - b.trans).max_abs())
}

fn fail(e: egait_rbd::RbdError) -> TestCaseError {
    TestCaseError::fail(e.to_string())
}

/// The re-rooting check between fixed root `a` and free-flyer root `b`.
fn same_motion_two_roots(case: &Case, a: &str, b: &str, worst: &Worst) -> Result<(), TestCaseError> {
    let ctx = format!("{} / fixed at {a}, free-flyer at {b}", case.label);
    let (q, qd, qdd) = (&case.q, &case.qd, &case.qdd);
    let ma = case.model(a, false)?;
    let mut da = Data::new(&ma);
    let tau_a = rnea(&ma, &mut da, q, qd, qdd).to_vec();
    let w = da.root_wrench;

    // Link b's motion in A, converted to B's root state: body twist v_b = R^T [w; v] and its
    // body-frame derivative [R^T alpha; R^T a_classical - w_b x v_b].
    forward_kinematics_acceleration(&ma, &mut da, q, qd, qdd);
    let fb = ma.frame_id(b).map_err(fail)?;
    let pose = frame_pose(&ma, &da, fb);
    let vel = frame_velocity(&ma, &da, fb);
    let acc = frame_acceleration(&ma, &da, fb);
    let r = pose.rot;
    let (wb, vb) = (r.transpose_mul(vel.angular), r.transpose_mul(vel.linear));
    let root = RootState {
        pose,
        velocity: Motion::new(wb, vb),
        acceleration: Motion::new(r.transpose_mul(acc.angular), r.transpose_mul(acc.linear) - wb.cross(vb)),
    };

    let mb = case.model(b, true)?;
    let mut db = Data::new(&mb);
    db.root = root;
    let fa_in_b = &mb.frames()[mb.frame_id(a).map_err(fail)?];
    let mut f_ext = vec![Force::ZERO; mb.n_bodies()];
    f_ext[fa_in_b.body] = fa_in_b.placement.act_force(&w);
    let tau_b = rnea_with_external_forces(&mb, &mut db, q, qd, qdd, &f_ext).to_vec();
    worst.check("tau (free-flyer at b, W on a) = tau (fixed at a)", rel_err(&tau_b, &tau_a), EXACT, &ctx)?;
    let scale = max_abs(&w.to_array()).max(1.0);
    worst.check(
        "root wrench of B = 0 (relative to |W|)",
        max_abs(&db.root_wrench.to_array()) / scale,
        EXACT,
        &ctx,
    )?;

    // Without W the free-flyer root must carry it instead: B's root wrench is W moved to b
    // (the total external wrench is fixed by the motion). The torques then differ on the
    // joints between a and b, which now carry the load the other way.
    let zero_ext = vec![Force::ZERO; mb.n_bodies()];
    rnea_with_external_forces(&mb, &mut db, q, qd, qdd, &zero_ext);
    let expected = pose.inverse().act_force(&w);
    worst.check(
        "no W: root wrench of B = W moved to b",
        rel_err(&db.root_wrench.to_array(), &expected.to_array()),
        EXACT,
        &ctx,
    )?;

    // The same kinematics from both roots: every frame's pose, velocity, acceleration.
    forward_kinematics_acceleration(&mb, &mut db, q, qd, qdd);
    let (mut pe, mut ve, mut ae) = (0.0_f64, 0.0_f64, 0.0_f64);
    for fid in 0..ma.frames().len() {
        let fid_b = mb.frame_id(&ma.frames()[fid].name).map_err(fail)?;
        pe = pe.max(se3_err(&frame_pose(&ma, &da, fid), &frame_pose(&mb, &db, fid_b)));
        ve = ve.max(rel_err(&m6(&frame_velocity(&ma, &da, fid)), &m6(&frame_velocity(&mb, &db, fid_b))));
        ae = ae
            .max(rel_err(&m6(&frame_acceleration(&ma, &da, fid)), &m6(&frame_acceleration(&mb, &db, fid_b))));
    }
    worst.check("all frame poses agree", pe, EXACT, &ctx)?;
    worst.check("all frame velocities agree", ve, EXACT, &ctx)?;
    worst.check("all frame accelerations agree", ae, EXACT, &ctx)
}

/// Two fixed roots a and b: for the same q, every frame's pose relative to frame b agrees
/// (T_A(x) = T_A(b) T_B(x)), and so do the total mass and the CoM (c_A = T_A(b) c_B).
fn fixed_roots_agree(case: &Case, a: &str, b: &str, worst: &Worst) -> Result<(), TestCaseError> {
    let ctx = format!("{} / fixed at {a} vs fixed at {b}", case.label);
    let (ma, mb) = (case.model(a, false)?, case.model(b, false)?);
    let (mut da, mut db) = (Data::new(&ma), Data::new(&mb));
    forward_kinematics(&ma, &mut da, &case.q);
    forward_kinematics(&mb, &mut db, &case.q);
    let a_b = frame_pose(&ma, &da, ma.frame_id(b).map_err(fail)?);
    let mut pe = 0.0_f64;
    for fid in 0..ma.frames().len() {
        let fid_b = mb.frame_id(&ma.frames()[fid].name).map_err(fail)?;
        pe = pe.max(se3_err(&frame_pose(&ma, &da, fid), &(a_b * frame_pose(&mb, &db, fid_b))));
    }
    worst.check("frame poses: T_A(x) = T_A(b) T_B(x)", pe, EXACT, &ctx)?;
    let dm = (ma.total_mass() - mb.total_mass()).abs() / ma.total_mass();
    worst.check("total mass agrees", dm, 1e-14, &ctx)?;
    let (ca, cb) = (center_of_mass(&ma, &mut da, &case.q), center_of_mass(&mb, &mut db, &case.q));
    worst.check("CoM: c_A = T_A(b) c_B", rel_err(&v3(ca), &v3(a_b.act_point(cb))), EXACT, &ctx)
}

fn reroot(spec: CaseSpec, worst: &Worst, first: Option<&str>) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let a = first.map_or(case.root.clone(), str::to_owned);
    let b = case.other.clone();
    same_motion_two_roots(&case, &a, &b, worst)?;
    same_motion_two_roots(&case, &a, &case.root.clone(), worst)?;
    fixed_roots_agree(&case, &a, &b, worst)
}

#[test]
fn romeo_on_its_left_sole_rerooted_anywhere() {
    // A = l_sole (the stance sole of the paper), B = any link (other) and one of the
    // usual roots (r_sole, base_link, body, a hand ...).
    run_property("P4 re-rooting, ROMEO fixed at l_sole", 48, romeo_case(), |s, w| {
        reroot(s, w, Some("l_sole"))
    });
}

#[test]
fn romeo_rerooted_between_any_two_roots() {
    run_property("P4 re-rooting, ROMEO any roots", 32, romeo_case(), |s, w| reroot(s, w, None));
}

#[test]
fn random_trees_rerooted_between_any_two_links() {
    run_property("P4 re-rooting, random trees", 64, random_case(), |s, w| reroot(s, w, None));
}

/// ROMEO's two soles: the relative pose of the soles and the CoM relative to them do not
/// depend on which sole the model stands on.
#[test]
fn romeo_soles_agree_on_their_relative_pose() {
    let strategy = prop::collection::vec(-1.0..1.0_f64, 31);
    run_property("P4 ROMEO l_sole vs r_sole rooting", 32, strategy, |q, worst| {
        let left =
            Model::from_urdf_str(egait_rbd::robots::ROMEO_URDF, &Rooting::fixed("l_sole")).map_err(fail)?;
        let right =
            Model::from_urdf_str(egait_rbd::robots::ROMEO_URDF, &Rooting::fixed("r_sole")).map_err(fail)?;
        let (mut dl, mut dr) = (Data::new(&left), Data::new(&right));
        forward_kinematics(&left, &mut dl, &q);
        forward_kinematics(&right, &mut dr, &q);
        let l_r = frame_pose(&left, &dl, left.frame_id("r_sole").map_err(fail)?);
        let r_l = frame_pose(&right, &dr, right.frame_id("l_sole").map_err(fail)?);
        worst.check("T_l(r_sole) T_r(l_sole) = I", se3_err(&(l_r * r_l), &Se3::IDENTITY), EXACT, "ROMEO")?;
        let l_l = frame_pose(&left, &dl, left.frame_id("l_sole").map_err(fail)?);
        worst.check("l_sole is the world when rooted there", se3_err(&l_l, &Se3::IDENTITY), 0.0, "ROMEO")?;
        let (cl, cr) = (center_of_mass(&left, &mut dl, &q), center_of_mass(&right, &mut dr, &q));
        worst.check(
            "CoM: c_l = T_l(r_sole) c_r",
            rel_err(&v3(cl), &v3(l_r.act_point(cr))),
            EXACT,
            "ROMEO",
        )?;
        worst.check("same total mass", (left.total_mass() - right.total_mass()).abs(), 1e-12, "ROMEO")
    });
}

/// The random-tree generator really produces what the properties claim to cover: chains of
/// fixed joints, prismatic and continuous joints, joints traversed backwards (including
/// prismatic ones), general (non-coordinate) axes, massless frames, roots inside a welded
/// cluster of links, and URDF joint order differing from the tree's order.
#[test]
fn the_random_trees_cover_the_interesting_cases() {
    use egait_rbd::JointKind;
    use egait_rbd::urdf::JointType;
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut counts = std::collections::BTreeMap::<&str, usize>::new();
    let n = 200;
    for _ in 0..n {
        let spec = random_case().new_tree(&mut runner).unwrap().current();
        let case = Case::build(&spec).unwrap();
        let model = case.model(&case.root, false).unwrap();
        let robot = &case.robot;
        let mut seen = |what| *counts.entry(what).or_default() += 1;
        let fixed_into =
            |link: usize| robot.joints.iter().any(|j| j.child == link && j.kind == JointType::Fixed);
        if robot.joints.iter().any(|j| j.kind == JointType::Fixed && fixed_into(j.parent)) {
            seen("chain of fixed joints");
        }
        if robot.joints.iter().any(|j| j.kind == JointType::Continuous) {
            seen("continuous joint");
        }
        if model.joints().iter().any(|j| j.reversed) {
            seen("reversed joint");
        }
        if model.joints().iter().any(|j| j.reversed && j.kind == JointKind::Prismatic) {
            seen("reversed prismatic joint");
        }
        if model.joints().iter().any(|j| j.urdf_axis.0.iter().filter(|c| c.abs() > 1e-3).count() > 1) {
            seen("non-coordinate axis");
        }
        if robot.links.iter().any(|l| l.inertia.mass == 0.0) {
            seen("massless link");
        }
        if fixed_into(model.root_frame())
            || robot.joints.iter().any(|j| j.parent == model.root_frame() && j.kind == JointType::Fixed)
        {
            seen("root in a welded cluster");
        }
        let tree_order: Vec<usize> = (1..model.n_bodies()).map(|b| model.body_q_indices()[b]).collect();
        if tree_order.windows(2).any(|w| w[0] > w[1]) {
            seen("tree order != URDF order");
        }
    }
    println!("random trees, {n} samples: {counts:?}");
    for what in [
        "chain of fixed joints",
        "continuous joint",
        "reversed joint",
        "reversed prismatic joint",
        "non-coordinate axis",
        "massless link",
        "root in a welded cluster",
        "tree order != URDF order",
    ] {
        let c = counts.get(what).copied().unwrap_or(0);
        assert!(c >= n / 20, "only {c} of {n} random trees have a {what}");
    }
}
