//! Hand-derived dynamics of small robots. The property tests check the algorithms against
//! each other and against finite differences, which cannot see a consistent misreading of
//! the URDF (an inertial frame's rotation ignored, a parallel-axis term dropped, a wrong
//! joint origin): the robot would merely be another robot. These closed forms can.

use egait_rbd::{Data, Model, Rooting, Vec3, center_of_mass, crba, rnea};

fn model(urdf: &str, root: &str) -> Model {
    Model::from_urdf_str(urdf, &Rooting::fixed(root)).unwrap()
}

/// A compound pendulum about y whose inertia is given in an inertial frame rotated by
/// roll = pi/2 about x, with its CoM at (l, 0, 0), under a vertical slider along z.
///
/// Roll pi/2 maps the inertial frame's (y, z) axes to the link's (z, -y), so the principal
/// moment `izz = c` is the link's moment about y: M_pendulum = c + m l^2 (parallel axis).
/// The CoM of the pendulum is at R_y(q) (l, 0, 0) = (l cos q, 0, -l sin q) above the slider,
/// so V = m g (s - l sin q) and the gravity torque is -m g l cos q.
#[test]
fn slider_pendulum_matches_its_lagrangian() {
    let (ms, m, l, a, b, c) = (2.0, 1.5, 0.4, 0.01, 0.02, 0.03);
    let urdf = format!(
        r#"<robot name="sp">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="carriage"><inertial><mass value="{ms}"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="pendulum"><inertial><origin xyz="{l} 0 0" rpy="1.5707963267948966 0 0"/><mass value="{m}"/>
    <inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{c}"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="100" velocity="1"/></joint>
  <joint name="swing" type="continuous"><parent link="carriage"/><child link="pendulum"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/></joint>
</robot>"#
    );
    let model = model(&urdf, "base");
    let mut data = Data::new(&model);
    let g = 9.81;
    for &(q1, q2, qd1, qd2, qdd1, qdd2) in &[
        (0.0_f64, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.2, 0.7, -0.5, 1.3, 2.0, -1.0),
        (-0.3, -2.1, 0.8, -0.4, -3.0, 0.5),
    ] {
        let q = [q1, q2];
        // Lagrangian of (s, theta): CoM of the pendulum z = s + 0.6 - l sin(theta), x = l cos(theta).
        // T = 1/2 (ms + m) sd^2 - m l cos(th) sd thd + 1/2 (c + m l^2) thd^2.
        let (s2, c2) = q2.sin_cos();
        let m11 = ms + m;
        let m12 = -m * l * c2;
        let m22 = c + m * l * l;
        let tau1 = m11 * qdd1 + m12 * qdd2 + m * l * s2 * qd2 * qd2 + (ms + m) * g;
        let tau2 = m12 * qdd1 + m22 * qdd2 - m * g * l * c2;
        let tau = rnea(&model, &mut data, &q, &[qd1, qd2], &[qdd1, qdd2]).to_vec();
        assert!((tau[0] - tau1).abs() < 1e-12 && (tau[1] - tau2).abs() < 1e-12, "{tau:?} vs {tau1}, {tau2}");
        let mm = crba(&model, &mut data, &q);
        for (i, j, e) in [(0, 0, m11), (0, 1, m12), (1, 0, m12), (1, 1, m22)] {
            assert!((mm[(i, j)] - e).abs() < 1e-14, "M[{i},{j}] = {} vs {e}", mm[(i, j)]);
        }
        // At rest the ground carries everything: base, carriage and pendulum.
        let zeros = [0.0; 2];
        rnea(&model, &mut data, &q, &zeros, &zeros);
        let total = 1.0 + ms + m;
        assert!((data.root_wrench.linear - Vec3::new(0.0, 0.0, total * g)).max_abs() < 1e-12);
        let com = center_of_mass(&model, &mut data, &q);
        let expected = Vec3::new(m * l * c2, 0.0, ms * (0.5 + q1) + m * (0.6 + q1 - l * s2)) * (1.0 / total);
        assert!((com - expected).max_abs() < 1e-14, "{com:?} vs {expected:?}");
    }
}

/// The textbook two-link planar arm (Spong, Robot Modeling and Control, 7.4.2) with joint
/// axes z, gravity along -y, links along x, CoMs at lc1, lc2 and moments I1, I2 about them.
/// The inertial frames are yawed, which changes nothing about z (a check that the rotation
/// is applied as a congruence, not as something else).
#[test]
fn two_link_arm_matches_the_textbook() {
    let (m1, m2, l1, lc1, lc2, i1, i2) = (1.2, 0.8, 0.5, 0.22, 0.17, 0.03, 0.02);
    let urdf = format!(
        r#"<robot name="arm">
  <link name="world"/>
  <link name="l1"><inertial><origin xyz="{lc1} 0 0" rpy="0 0 0.7"/><mass value="{m1}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="{i1}"/></inertial></link>
  <link name="l2"><inertial><origin xyz="{lc2} 0 0" rpy="0 0 -1.1"/><mass value="{m2}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="{i2}"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="world"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
</robot>"#
    );
    let mut model = model(&urdf, "world");
    let g = 9.81;
    model.set_gravity(Vec3::new(0.0, -g, 0.0));
    let mut data = Data::new(&model);
    for &(q1, q2, qd1, qd2, qdd1, qdd2) in
        &[(0.3_f64, -0.8, 1.1, -0.6, 0.4, 2.2), (-1.7, 2.4, -0.9, 1.5, -1.3, 0.1)]
    {
        let (q1, q2): (f64, f64) = (q1, q2);
        let c2 = q2.cos();
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * q2.sin();
        let g1 = (m1 * lc1 + m2 * l1) * g * q1.cos() + m2 * lc2 * g * (q1 + q2).cos();
        let g2 = m2 * lc2 * g * (q1 + q2).cos();
        let tau1 = m11 * qdd1 + m12 * qdd2 + h * qd2 * qd2 + 2.0 * h * qd1 * qd2 + g1;
        let tau2 = m12 * qdd1 + m22 * qdd2 - h * qd1 * qd1 + g2;
        let tau = rnea(&model, &mut data, &[q1, q2], &[qd1, qd2], &[qdd1, qdd2]).to_vec();
        assert!((tau[0] - tau1).abs() < 1e-12 && (tau[1] - tau2).abs() < 1e-12, "{tau:?} vs {tau1}, {tau2}");
        let mm = crba(&model, &mut data, &[q1, q2]);
        for (i, j, e) in [(0, 0, m11), (0, 1, m12), (1, 1, m22)] {
            assert!((mm[(i, j)] - e).abs() < 1e-14, "M[{i},{j}] = {} vs {e}", mm[(i, j)]);
        }
    }
}
