//! The double-support wrench split and the torques with both feet on the ground.
//!
//! The split is checked against its contract on random sole placements (any reference
//! frame, either foot trailing, margins, friction coefficients) and random feasible totals:
//! the two wrenches sum to the total, each CoP is inside its polygon less the margin (checked
//! here on the rectangle of ROMEO's sole, not with the library's polygon code), Fz >= 0,
//! friction holds, a share of 0 or 1 puts everything on one foot, the split moves no faster
//! with the share than the projection bound of its least-squares cost allows, and it is at
//! least as close to its share as the split made for any other share (which is feasible for
//! the same total). Totals that no split can carry are typed errors with their numbers.
//!
//! The torques are checked against Newton-Euler on the whole robot: the root wrench with the
//! other foot loaded is the total minus that foot's share, and a closed-chain motion (both
//! soles still) gives the same torques rooted at either sole, each with the other foot's
//! wrench as the external one.

mod common;

use common::{Worst, abs_err, max_abs, rel_err, run_property};
use egait_gait::double_support::{
    DoubleSupport, FootRole, PolygonError, SplitError, SplitWrenches, SupportFoot, TwoFeetDynamics,
    WORKING_MARGIN, WrenchSplitter, cost, distance_to_share, wrench_from_reference, wrench_to_reference,
};
use egait_gait::problem::Contact;
use egait_gait::{GroundPose, Stance, Wrench};
use egait_rbd::{
    Data, Force, Model, Rooting, Se3, Vec3, forward_kinematics, forward_kinematics_drift, frame_acceleration,
    frame_jacobian, frame_pose, rnea,
};
use faer::Mat;
use faer::linalg::solvers::Solve;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------
// Sole placements and totals
// ---------------------------------------------------------------------------------------

/// ROMEO's sole rectangle (`Contact::default()`): x from -0.04 to 0.13 m, |y| <= 0.0337 m, the
/// same for the right sole (its mirror image). Written out here, so that the CoP check does
/// not go through the library's polygon code.
const SOLE_X: (f64, f64) = (-0.04, 0.13);
const SOLE_HALF_WIDTH: f64 = 0.0337;

/// How deep a point of a sole frame is inside the sole rectangle less `margin` (< 0: outside).
fn depth_in_sole(p: [f64; 2], margin: f64) -> f64 {
    let depths = [p[0] - SOLE_X.0, SOLE_X.1 - p[0], SOLE_HALF_WIDTH - p[1], SOLE_HALF_WIDTH + p[1]];
    depths.iter().fold(f64::INFINITY, |m, d| m.min(*d)) - margin
}

/// The corners of the sole rectangle less `margin`, in the sole frame.
fn inset_corners(margin: f64) -> [[f64; 2]; 4] {
    let (x0, x1, h) = (SOLE_X.0 + margin, SOLE_X.1 - margin, SOLE_HALF_WIDTH - margin);
    [[x0, -h], [x1, -h], [x1, h], [x0, h]]
}

/// A double support: which foot trails, the poses (the reference frame anywhere), the
/// margin and mu.
#[derive(Clone, Debug)]
struct Scene {
    trailing: Stance,
    trailing_pose: GroundPose,
    leading_pose: GroundPose,
    margin: f64,
    friction: f64,
}

impl Scene {
    fn feet(&self) -> DoubleSupport {
        let contact = Contact { zmp_margin: self.margin, friction: self.friction, ..Contact::default() };
        DoubleSupport::from_contact(&contact, self.trailing, self.trailing_pose, self.leading_pose)
    }
    fn pose(&self, foot: FootRole) -> GroundPose {
        match foot {
            FootRole::Trailing => self.trailing_pose,
            FootRole::Leading => self.leading_pose,
        }
    }
    /// The total wrench of the two feet's wrenches, in the reference frame.
    fn sum(&self, split: &SplitWrenches) -> [f64; 6] {
        let t = wrench_to_reference(&self.trailing_pose, &split.trailing).to_array();
        let l = wrench_to_reference(&self.leading_pose, &split.leading).to_array();
        std::array::from_fn(|k| t[k] + l[k])
    }
    /// Every corner of both soles' rectangles less the margin, in the reference frame.
    fn support_corners(&self) -> Vec<[f64; 2]> {
        let corners = inset_corners(self.margin);
        [self.trailing_pose, self.leading_pose]
            .iter()
            .flat_map(|pose| corners.map(|c| pose.to_world(c)))
            .collect()
    }
}

/// Double supports as walking makes them: the leading sole anywhere in the reference frame,
/// the trailing one up to 0.45 m behind and 0.1 ahead, 0.1 to 0.25 m to its side, turned by up
/// to 0.35 rad.
fn scene() -> impl Strategy<Value = Scene> {
    (
        any::<bool>(),
        (-0.5..0.5, -0.5..0.5, -PI..PI),
        (-0.45..0.1, 0.1..0.25, -0.35..0.35),
        0.0..0.01,
        0.3..1.0,
    )
        .prop_map(|(right_trails, (x, y, yaw), (dx, dy, dyaw), margin, friction)| {
            let trailing = if right_trails { Stance::Right } else { Stance::Left };
            // The trailing foot is on its own side of the leading one.
            let side = if right_trails { -1.0 } else { 1.0 };
            let leading_pose = GroundPose { x, y, yaw };
            let trailing_pose = leading_pose.compose(&GroundPose { x: dx, y: side * dy, yaw: dyaw });
            Scene { trailing, trailing_pose, leading_pose, margin, friction }
        })
}

/// A total: normal force, ZMP, tangential force as a fraction of mu Fz, its direction, Mz.
fn total_wrench(fz: f64, zmp: [f64; 2], tangential: f64, direction: f64, mz: f64) -> Wrench {
    let (s, c) = direction.sin_cos();
    Wrench { force: [tangential * c, tangential * s, fz], moment: [zmp[1] * fz, -zmp[0] * fz, mz] }
}

/// A point strictly inside the convex hull of `corners`: a random convex combination, pulled
/// 2% towards their mean.
fn inside(corners: &[[f64; 2]], weights: &[f64]) -> [f64; 2] {
    let n = corners.len() as f64;
    let mean = corners.iter().fold([0.0; 2], |m, c| [m[0] + c[0] / n, m[1] + c[1] / n]);
    let sum: f64 = weights.iter().take(corners.len()).sum();
    let mix = corners
        .iter()
        .zip(weights)
        .fold([0.0; 2], |m, (c, w)| [m[0] + c[0] * w / sum, m[1] + c[1] * w / sum]);
    [mean[0] + 0.98 * (mix[0] - mean[0]), mean[1] + 0.98 * (mix[1] - mean[1])]
}

/// A scene and a feasible total in it, with its ZMP anywhere in the support hull less the
/// margin.
fn feasible_total() -> impl Strategy<Value = (Scene, Wrench)> {
    (scene(), 50.0..900.0, prop::collection::vec(0.01..1.0, 8), 0.0..0.95, -PI..PI, -10.0..10.0).prop_map(
        |(scene, fz, weights, ratio, direction, mz)| {
            let zmp = inside(&scene.support_corners(), &weights);
            let total = total_wrench(fz, zmp, ratio * scene.friction * fz, direction, mz);
            (scene, total)
        },
    )
}

fn splitter(scene: &Scene) -> Result<WrenchSplitter, TestCaseError> {
    WrenchSplitter::new(&scene.feet()).map_err(|e| TestCaseError::fail(format!("{e}")))
}

fn split(s: &mut WrenchSplitter, total: &Wrench, share: f64) -> Result<SplitWrenches, TestCaseError> {
    s.split(total, share).map_err(|e| TestCaseError::fail(format!("share {share}: {e}")))
}

/// Checks one foot's wrench against its constraints (CoP on the rectangle written here).
fn check_foot(
    worst: &Worst,
    w: &Wrench,
    scene: &Scene,
    total: &Wrench,
    context: &str,
) -> Result<(), TestCaseError> {
    let fz = w.normal();
    worst.check_min("each foot: Fz [N]", fz, -1e-9, context)?;
    if fz > 0.0 {
        let cop = [-w.moment[1] / fz, w.moment[0] / fz];
        worst.check_min(
            "each foot: CoP depth inside its polygon less the margin [m]",
            depth_in_sole(cop, scene.margin),
            -1e-9,
            context,
        )?;
    } else {
        worst.check(
            "each foot: a foot without Fz carries nothing",
            max_abs(&w.to_array()) / total.normal(),
            1e-8,
            context,
        )?;
    }
    worst.check(
        "each foot: |F_tan| - mu Fz [N]",
        (w.tangential() - scene.friction * fz).max(0.0),
        1e-9,
        context,
    )
}

// ---------------------------------------------------------------------------------------
// The split's contract
// ---------------------------------------------------------------------------------------

#[test]
fn random_feasible_totals_split_into_feasible_wrenches_closest_to_their_share() {
    run_property(
        "split: feasible totals",
        256,
        (feasible_total(), 1e-9..1.0, 0.0..1.0),
        |((scene, total), share, other_share): ((Scene, Wrench), f64, f64), worst| {
            let mut splitter = splitter(&scene)?;
            let context = format!("{scene:?} total {total:?} share {share}");
            let got = split(&mut splitter, &total, share)?;
            worst.check(
                "sum of the feet = the total (relative)",
                rel_err(&scene.sum(&got), &total.to_array()),
                1e-9,
                &context,
            )?;
            check_foot(worst, &got.trailing, &scene, &total, &context)?;
            check_foot(worst, &got.leading, &scene, &total, &context)?;
            let fz = total.normal();
            worst.record(
                "|trailing Fz / total Fz - share| (report)",
                (got.trailing.normal() / fz - share).abs(),
            );
            // The split for another share is a feasible split of the same total: it cannot
            // be closer to this share than this share's own split.
            let other = split(&mut splitter, &total, other_share.max(1e-9))?;
            let at = |foot| wrench_from_reference(&scene.pose(foot), &total);
            let (at_trailing, at_leading) = (at(FootRole::Trailing), at(FootRole::Leading));
            let own = distance_to_share(&got, &at_trailing, &at_leading, share);
            let rival = distance_to_share(&other, &at_trailing, &at_leading, share);
            worst.check(
                "least squares: own distance - another share's split's [N]",
                (own - rival).max(0.0),
                1e-7 * fz,
                &context,
            )
        },
    );
}

/// Shares of exactly 0 and 1 with the total ZMP inside the foot that is to carry everything.
#[test]
fn shares_zero_and_one_put_the_whole_load_on_one_foot() {
    run_property(
        "split: lone foot",
        128,
        (
            scene(),
            50.0..900.0,
            prop::collection::vec(0.01..1.0, 4),
            0.0..0.95,
            -PI..PI,
            -10.0..10.0,
            any::<bool>(),
        ),
        |(scene, fz, weights, ratio, direction, mz, lift_off), worst| {
            let (share, alone, idle) = if lift_off {
                (0.0, FootRole::Leading, FootRole::Trailing)
            } else {
                (1.0, FootRole::Trailing, FootRole::Leading)
            };
            let pose = scene.pose(alone);
            let zmp = pose.to_world(inside(&inset_corners(scene.margin), &weights));
            let total = total_wrench(fz, zmp, ratio * scene.friction * fz, direction, mz);
            let context = format!("{scene:?} total {total:?} share {share}");
            let got = split(&mut splitter(&scene)?, &total, share)?;
            worst.check(
                "the idle foot's wrench / total Fz (exactly 0)",
                max_abs(&got.of(idle).to_array()) / fz,
                0.0,
                &context,
            )?;
            let expected = wrench_from_reference(&pose, &total).to_array();
            worst.check(
                "the lone foot carries the total (relative)",
                rel_err(&got.of(alone).to_array(), &expected),
                1e-12,
                &context,
            )?;
            check_foot(worst, got.of(alone), &scene, &total, &context)
        },
    );
}

/// The split is the projection of the proportional target on a fixed feasible set, in the
/// cost's metric: it moves at most as far as the target, `|ds|` times the total at each sole
/// in that metric (plus the solver's working tolerance). Close to lift-off too.
#[test]
fn the_split_is_continuous_in_the_share() {
    // sqrt(sum_k WEIGHTS[k] w_k^2), written out from the cost's weights.
    let norm = |w: &[f64; 6]| w.iter().zip(cost::WEIGHTS).map(|(x, k)| k * x * x).sum::<f64>().sqrt();
    run_property(
        "split: continuity in the share",
        192,
        (feasible_total(), 0.0..1.0, -0.01..0.01),
        |((scene, total), share, change): ((Scene, Wrench), f64, f64), worst| {
            let (s1, s2) = (share.clamp(1e-4, 1.0 - 1e-4), (share + change).clamp(1e-4, 1.0 - 1e-4));
            let context = format!("{scene:?} total {total:?} shares {s1} {s2}");
            let mut splitter = splitter(&scene)?;
            let (a, b) = (split(&mut splitter, &total, s1)?, split(&mut splitter, &total, s2)?);
            let moved = |foot| {
                let (x, y) = (a.of(foot).to_array(), b.of(foot).to_array());
                norm(&std::array::from_fn(|k| x[k] - y[k]))
            };
            let moved = moved(FootRole::Trailing).hypot(moved(FootRole::Leading));
            let at = |foot| wrench_from_reference(&scene.pose(foot), &total).to_array();
            let bound = (s2 - s1).abs() * norm(&at(FootRole::Trailing)).hypot(norm(&at(FootRole::Leading)));
            worst.record("split's move / bound (report)", moved / bound.max(1e-300));
            worst.check(
                "split's move - its bound, / total Fz",
                (moved - bound).max(0.0) / total.normal(),
                1e-7,
                &context,
            )
        },
    );
    // Towards lift-off with the ZMP in the leading sole, the trailing foot's load follows the
    // share down to the interior-point solver's accuracy at the friction cone's apex (a few
    // 1e-6 of the total: its tolerance is 1e-11 of the squared load, see `double_support`'s
    // docs), and is exactly zero at 0.
    let scene = Scene {
        trailing: Stance::Right,
        trailing_pose: GroundPose { x: -0.3, y: -0.15, yaw: 0.1 },
        leading_pose: GroundPose::default(),
        margin: 0.005,
        friction: 0.7,
    };
    let mut splitter = WrenchSplitter::new(&scene.feet()).unwrap();
    let total = total_wrench(400.0, [0.03, 0.01], 50.0, 0.3, 2.0);
    let fz = total.normal();
    let at_lift_off = splitter.split(&total, 0.0).unwrap();
    assert_eq!(at_lift_off.trailing, Wrench::default());
    for share in [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8] {
        let near = splitter.split(&total, share).unwrap();
        let gap = abs_err(&near.leading.to_array(), &at_lift_off.leading.to_array());
        assert!(gap <= 40.0 * share * fz + 5e-6 * fz, "share {share}: the leading foot's wrench moved {gap}");
        let off_share = (near.trailing.normal() - share * fz).abs();
        assert!(off_share <= 1e-4 * share * fz + 5e-6 * fz, "share {share}: {near:?}");
    }
}

// ---------------------------------------------------------------------------------------
// Totals that no split can carry
// ---------------------------------------------------------------------------------------

/// Feet side by side: the leading sole at the origin, the trailing one 0.2 m to its right. The
/// hull less the margin is the rectangle x in [-0.04 + m, 0.13 - m], y in [-0.2337 + m,
/// 0.0337 - m]; the whole scene is then turned and moved by `frame`, which moves no distance.
fn side_by_side(margin: f64, frame: GroundPose) -> Scene {
    Scene {
        trailing: Stance::Right,
        trailing_pose: frame.compose(&GroundPose { x: 0.0, y: -0.2, yaw: 0.0 }),
        leading_pose: frame,
        margin,
        friction: 0.7,
    }
}

#[test]
fn a_zmp_outside_the_support_hull_is_refused_with_its_distance() {
    run_property(
        "split: ZMP outside the hull",
        128,
        ((-0.5..0.5, -0.5..0.5, -PI..PI), 0.0..0.01, 1e-6..0.2, 0.001..0.999, 0.0..1.0),
        |((x, y, yaw), margin, distance, along, share): ((f64, f64, f64), f64, f64, f64, f64), worst| {
            let frame = GroundPose { x, y, yaw };
            let scene = side_by_side(margin, frame);
            // Beyond the front edge (x = 0.13 - m), somewhere along it.
            let local = [0.13 - margin + distance, -0.2337 + margin + along * (0.2674 - 2.0 * margin)];
            let total = total_wrench(400.0, frame.to_world(local), 10.0, 0.0, 0.0);
            match splitter(&scene)?.split(&total, share) {
                Err(SplitError::ZmpOutsideSupport { zmp, outside_by, .. }) => {
                    worst.check("reported ZMP [m]", abs_err(&zmp, &frame.to_world(local)), 1e-12, "")?;
                    // The hull is taken less the solver's working margin too.
                    worst.check(
                        "reported distance [m]",
                        (outside_by - distance - WORKING_MARGIN).abs(),
                        1e-12,
                        "",
                    )
                }
                other => Err(TestCaseError::fail(format!("expected ZmpOutsideSupport, got {other:?}"))),
            }
        },
    );
}

#[test]
fn totals_without_a_split_are_typed_errors_with_their_numbers() {
    let scene = side_by_side(0.005, GroundPose { x: 0.2, y: -0.1, yaw: 0.4 });
    let mut splitter = WrenchSplitter::new(&scene.feet()).unwrap();
    let zmp = scene.leading_pose.to_world([0.02, -0.1]);
    // Pulling on the ground.
    let pulling = total_wrench(-50.0, zmp, 0.0, 0.0, 0.0);
    assert!(matches!(splitter.split(&pulling, 0.5), Err(SplitError::NoNormalForce { fz }) if fz == -50.0));
    // More tangential force than mu Fz.
    let sliding = total_wrench(400.0, zmp, 0.71 * 400.0, 1.0, 0.0);
    match splitter.split(&sliding, 0.5) {
        Err(SplitError::FrictionExceeded { tangential, fz, friction }) => {
            assert!((tangential - 284.0).abs() < 1e-9 && fz == 400.0 && (friction - 0.7).abs() < 1e-7);
        }
        other => panic!("expected FrictionExceeded, got {other:?}"),
    }
    // Lift-off with the ZMP between the feet, 0.0663 m from the leading sole's rectangle
    // less the margin (y = -0.0287 there).
    let between = total_wrench(400.0, zmp, 0.0, 0.0, 0.0);
    assert!(splitter.split(&between, 0.5).is_ok());
    match splitter.split(&between, 0.0) {
        Err(SplitError::LoneFootOutside { foot: FootRole::Leading, share, outside_by, .. }) => {
            assert!(share == 0.0 && (outside_by - (0.1 - 0.0287)).abs() < 1e-12, "{outside_by}");
        }
        other => panic!("expected LoneFootOutside, got {other:?}"),
    }
    // Over the trailing sole, a share of 1 works and 0 does not.
    let over_trailing = total_wrench(400.0, scene.trailing_pose.to_world([0.05, 0.0]), 0.0, 0.0, 0.0);
    assert!(splitter.split(&over_trailing, 1.0).is_ok());
    assert!(matches!(splitter.split(&over_trailing, 0.0), Err(SplitError::LoneFootOutside { .. })));
    // Inputs out of range.
    for share in [-0.1, 1.5, f64::NAN] {
        assert!(matches!(
            splitter.split(&between, share),
            Err(SplitError::InvalidInput { what: "share", .. })
        ));
    }
    let nan = Wrench { force: [0.0, f64::NAN, 400.0], moment: [0.0; 3] };
    assert!(matches!(splitter.split(&nan, 0.5), Err(SplitError::InvalidInput { .. })));
    // Feet that cannot support anything.
    let mut feet = scene.feet();
    feet.leading.polygon.reverse();
    assert!(matches!(
        WrenchSplitter::new(&feet),
        Err(SplitError::InvalidPolygon {
            foot: FootRole::Leading,
            reason: PolygonError::NotConvexCounterClockwise { .. }
        })
    ));
    let wide_margin = DoubleSupport { margin: 0.034, ..scene.feet() };
    assert!(matches!(
        WrenchSplitter::new(&wide_margin),
        Err(SplitError::InvalidPolygon { reason: PolygonError::MarginTooLarge { .. }, .. })
    ));
    let no_friction = DoubleSupport { friction: 0.0, ..scene.feet() };
    assert!(matches!(
        WrenchSplitter::new(&no_friction),
        Err(SplitError::InvalidInput { what: "friction", .. })
    ));
    // The messages carry the numbers.
    let message = splitter.split(&between, 0.0).unwrap_err().to_string();
    assert!(message.contains("leading") && message.contains("7.130e-2"), "{message}");
}

/// The support foot of the builder is the contact's polygon, mirrored for the right sole.
#[test]
fn the_right_sole_is_the_mirror_of_the_left() {
    let contact = Contact {
        sole_polygon: vec![[-0.1, -0.02], [0.2, -0.05], [0.2, 0.06], [-0.1, 0.03]],
        ..Contact::default()
    };
    let right = SupportFoot::from_contact(&contact, Stance::Right, GroundPose::default());
    assert_eq!(right.polygon, vec![[-0.1, -0.03], [0.2, -0.06], [0.2, 0.05], [-0.1, 0.02]]);
}

// ---------------------------------------------------------------------------------------
// Torques with both feet on the ground
// ---------------------------------------------------------------------------------------

/// ROMEO rooted (fixed) at `sole`.
fn romeo_at(sole: &str) -> Model {
    Model::new(common::romeo(), &Rooting::fixed(sole)).expect("ROMEO roots at its soles")
}

fn to_force(w: &Wrench) -> Force {
    Force::new(Vec3(w.moment), Vec3(w.force))
}

fn from_force(f: &Force) -> Wrench {
    Wrench { force: f.linear.0, moment: f.angular.0 }
}

/// Random joint positions, rates, accelerations and a wrench on the right foot.
fn motion_and_wrench() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, [f64; 6])> {
    let n = 31;
    (
        prop::collection::vec(-0.6..0.6_f64, n),
        prop::collection::vec(-1.5..1.5, n),
        prop::collection::vec(-5.0..5.0, n),
        (prop::array::uniform3(-50.0..50.0_f64), prop::array::uniform3(-15.0..15.0_f64)),
    )
        .prop_map(|(q, qd, qdd, (f, m))| {
            (q, qd, qdd, [f[0], f[1], 100.0 + f[2].abs() * 4.0, m[0], m[1], m[2]])
        })
}

/// Newton-Euler on the whole robot: for any motion of the model rooted at the left sole, the
/// root wrench with the right foot carrying `w_right` is the total the motion needs minus
/// `w_right` (moved to the left sole), whatever `w_right` is.
#[test]
fn the_root_wrench_is_the_total_minus_the_other_foots_share() {
    let model = romeo_at("l_sole");
    let right = model.frame_id("r_sole").unwrap();
    run_property("torques: root wrench", 64, motion_and_wrench(), |(q, qd, qdd, w), worst| {
        let w_right = Wrench { force: [w[0], w[1], w[2]], moment: [w[3], w[4], w[5]] };
        let mut data = Data::new(&model);
        rnea(&model, &mut data, &q, &qd, &qdd);
        let total = data.root_wrench;
        forward_kinematics(&model, &mut data, &q);
        let right_in_left: Se3 = frame_pose(&model, &data, right);
        let expected = total - right_in_left.act_force(&to_force(&w_right));
        let mut dynamics = TwoFeetDynamics::new(&model, "r_sole").unwrap();
        dynamics.torques(&model, &mut data, &q, &qd, &qdd, &w_right);
        worst.check(
            "root wrench = total - other foot's (relative)",
            rel_err(&data.root_wrench.to_array(), &expected.to_array()),
            1e-12,
            "",
        )
    });
}

/// The 6 x n Jacobian of `frame` and the drift of its acceleration (`J qdd + drift` is its
/// classical acceleration), world axes.
fn jacobian_and_drift(model: &Model, frame: usize, q: &[f64], qd: &[f64]) -> (Mat<f64>, [f64; 6]) {
    let mut data = Data::new(model);
    let mut j = Mat::<f64>::zeros(6, model.nv());
    forward_kinematics(model, &mut data, q);
    frame_jacobian(model, &data, frame, j.as_mut());
    forward_kinematics_drift(model, &mut data, q, qd);
    let drift = frame_acceleration(model, &data, frame);
    let (a, l) = (drift.angular.0, drift.linear.0);
    (j, [a[0], a[1], a[2], l[0], l[1], l[2]])
}

/// `v - J^T (J J^T)^-1 (J v + offset)`: the nearest `v` with `J v + offset = 0`.
fn onto_constraint(j: &Mat<f64>, v: &[f64], offset: &[f64; 6]) -> Vec<f64> {
    let n = v.len();
    let jjt = Mat::<f64>::from_fn(6, 6, |a, b| (0..n).map(|k| j[(a, k)] * j[(b, k)]).sum());
    let lu = jjt.partial_piv_lu();
    let mut out = v.to_vec();
    // Two rounds: the second takes up what the first one's rounding left.
    for _ in 0..2 {
        let r = Mat::<f64>::from_fn(6, 1, |a, _| (0..n).map(|k| j[(a, k)] * out[k]).sum::<f64>() + offset[a]);
        let lambda = lu.solve(&r);
        for (k, x) in out.iter_mut().enumerate() {
            *x -= (0..6).map(|a| j[(a, k)] * lambda[(a, 0)]).sum::<f64>();
        }
    }
    out
}

/// With both soles still (a closed-chain motion: the right sole's velocity and acceleration
/// zero on the model rooted at the left one), rooting at the left sole with the right foot's
/// wrench as external and rooting at the right sole with the left foot's wrench as external
/// describe the same motion under the same forces: the torques agree. (For a motion in which
/// the soles move relative to each other the two rootings hold different feet still, and
/// the torques differ.) The right-rooted model takes gravity in its root axes: the right
/// sole need not be flat at a random q.
#[test]
fn the_torques_do_not_depend_on_which_sole_is_the_root() {
    let left = romeo_at("l_sole");
    let right_base = romeo_at("r_sole");
    let r_in_left = left.frame_id("r_sole").unwrap();
    run_property("torques: either root", 64, motion_and_wrench(), |(q, qd0, qdd0, w), worst| {
        let (j, _) = jacobian_and_drift(&left, r_in_left, &q, &qd0);
        let qd = onto_constraint(&j, &qd0, &[0.0; 6]);
        let (_, drift) = jacobian_and_drift(&left, r_in_left, &q, &qd);
        let qdd = onto_constraint(&j, &qdd0, &drift);
        let w_right = Wrench { force: [w[0], w[1], w[2]], moment: [w[3], w[4], w[5]] };

        let mut data = Data::new(&left);
        rnea(&left, &mut data, &q, &qd, &qdd);
        let total_at_left = data.root_wrench;
        forward_kinematics(&left, &mut data, &q);
        let right_pose = frame_pose(&left, &data, r_in_left);
        let w_left = from_force(&(total_at_left - right_pose.act_force(&to_force(&w_right))));
        let tau_left_root = TwoFeetDynamics::new(&left, "r_sole")
            .unwrap()
            .torques(&left, &mut data, &q, &qd, &qdd, &w_right)
            .to_vec();

        let right = right_base.clone().with_gravity(right_pose.rot.transpose_mul(left.gravity()));
        let mut data = Data::new(&right);
        let tau_right_root = TwoFeetDynamics::new(&right, "l_sole")
            .unwrap()
            .torques(&right, &mut data, &q, &qd, &qdd, &w_left)
            .to_vec();
        let root_share = from_force(&data.root_wrench);
        // The right-rooted root wrench is the right foot's share.
        worst.check(
            "right root: its root wrench = the right foot's (relative)",
            rel_err(&root_share.to_array(), &w_right.to_array()),
            1e-9,
            "",
        )?;
        worst.check(
            "torques rooted left = rooted right (relative)",
            rel_err(&tau_left_root, &tau_right_root),
            1e-9,
            "",
        )?;
        // Without the other foot's wrench the rootings disagree: the check above can fail.
        let alone = rnea(&right, &mut data, &q, &qd, &qdd).to_vec();
        worst.record("torque change the other foot makes (report)", abs_err(&alone, &tau_right_root));
        Ok(())
    });
}
