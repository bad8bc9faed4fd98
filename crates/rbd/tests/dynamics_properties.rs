//! Property tests of the dynamics: RNEA against CRBA, the root wrench against the momentum
//! balance, power balance, and free-flyer against fixed roots. Each runs on ROMEO (random
//! root among soles, base, pelvis, hands) and on random URDF trees with random roots.
//!
//! Tolerances. Every algorithm here is a few hundred floating-point operations per body
//! with O(1) condition, so exact identities hold to ~1e-15 relative per operation, i.e.
//! 1e-13..1e-12 relative on 30 bodies; we ask 1e-9 relative (`rel_err`, with a floor of one
//! unit), a thousand times the round-off and far below any modelling error (a wrong sign,
//! axis or frame gives O(1) errors). Finite-difference checks have their own, stated below.

mod common;

use common::*;
use egait_rbd::{
    Data, Force, Model, Motion, RootJoint, Rooting, Se3, Vec3, bias_forces, center_of_mass, crba,
    forward_kinematics_acceleration, forward_kinematics_velocity, kinetic_energy, momentum_matrix,
    momentum_rate, potential_energy, rnea, spatial_momentum,
};
use faer::Side;
use proptest::test_runner::TestCaseError;

/// Round-off tolerance of exact identities (see the module comment).
const EXACT: f64 = 1e-9;

/// `[root_wrench; tau]` for a free-flyer, `tau` for a fixed root.
fn generalized_forces(model: &Model, data: &Data) -> Vec<f64> {
    let mut out = Vec::with_capacity(model.nv());
    if model.root_dofs() == 6 {
        out.extend_from_slice(&data.root_wrench.to_array());
    }
    out.extend_from_slice(&data.tau);
    out
}

/// Property 1: inverse dynamics is affine in the acceleration with the CRBA matrix as slope,
/// tau(q, qd, qdd) = M(q) qdd + tau(q, qd, 0), and M is symmetric positive definite. Also
/// 1/2 v^T M v equals the kinetic energy summed body by body from forward kinematics (an
/// independent path to M), and bias_forces equals rnea at zero acceleration. For a
/// free-flyer the full nv-vector [root wrench; tau] is compared, with the root twist and its
/// derivative as the first six velocity coordinates.
fn rnea_vs_crba(spec: CaseSpec, worst: &Worst, free_flyer: bool) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let (model, mut data) = case.model_and_data(free_flyer)?;
    let ctx = &case.label;
    let zero_root = Motion::ZERO;
    rnea(&model, &mut data, &case.q, &case.qd, &case.qdd);
    let full = generalized_forces(&model, &data);
    data.root.acceleration = Motion::ZERO;
    let zeros = vec![0.0; model.nq()];
    rnea(&model, &mut data, &case.q, &case.qd, &zeros);
    let bias = generalized_forces(&model, &data);
    bias_forces(&model, &mut data, &case.q, &case.qd);
    worst.check(
        "bias_forces = rnea(q, qd, 0)",
        rel_err(&generalized_forces(&model, &data), &bias),
        EXACT,
        ctx,
    )?;

    let m = crba(&model, &mut data, &case.q).clone();
    let root_acc = if free_flyer { case.root_state.acceleration } else { zero_root };
    let vdot = velocity_vector(&model, &root_acc, &case.qdd);
    let m_vdot: Vec<f64> = mat_vec(&m, &vdot).iter().zip(&bias).map(|(a, b)| a + b).collect();
    worst.check("tau(q,qd,qdd) = M qdd + tau(q,qd,0)", rel_err(&full, &m_vdot), EXACT, ctx)?;

    let nv = model.nv();
    if nv == 0 {
        return Ok(()); // only fixed joints and a fixed root: nothing moves
    }
    let mut asym = 0.0_f64;
    let mut scale = 0.0_f64;
    for i in 0..nv {
        for j in 0..nv {
            asym = asym.max((m[(i, j)] - m[(j, i)]).abs());
            scale = scale.max(m[(i, j)].abs());
        }
    }
    worst.check("M symmetric (|M - M^T| / max|M|)", asym / scale, 1e-14, ctx)?;
    if m.llt(Side::Lower).is_err() {
        return Err(TestCaseError::fail(format!("M is not positive definite (Cholesky fails) ({ctx})")));
    }
    let eig = m.self_adjoint_eigenvalues(Side::Lower).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    // Smallest eigenvalue relative to the largest: positive definite with a margin well above
    // the eigen-solver's ~1e-16 relative error (the random inertias are at least 0.002 kg m^2
    // and 0.2 kg, so M is not near-singular).
    worst.check_min("lambda_min(M) / lambda_max(M)", eig[0] / eig[nv - 1], 1e-12, ctx)?;

    let root_vel = if free_flyer { case.root_state.velocity } else { zero_root };
    let v = velocity_vector(&model, &root_vel, &case.qd);
    forward_kinematics_velocity(&model, &mut data, &case.q, &case.qd);
    let ke = kinetic_energy(&model, &data);
    let quad: f64 = 0.5 * v.iter().zip(mat_vec(&m, &v)).map(|(a, b)| a * b).sum::<f64>();
    worst.check("v^T M v / 2 = kinetic energy", (ke - quad).abs() / ke.abs().max(1.0), EXACT, ctx)
}

#[test]
fn rnea_is_affine_in_qdd_with_the_crba_matrix_romeo() {
    run_property("P1 RNEA = M qdd + b, M SPD, ROMEO fixed", 48, romeo_case(), |s, w| {
        rnea_vs_crba(s, w, false)
    });
    run_property("P1 RNEA = M qdd + b, M SPD, ROMEO free-flyer", 48, romeo_case(), |s, w| {
        rnea_vs_crba(s, w, true)
    });
}

#[test]
fn rnea_is_affine_in_qdd_with_the_crba_matrix_random_trees() {
    run_property("P1 RNEA = M qdd + b, M SPD, random fixed", 64, random_case(), |s, w| {
        rnea_vs_crba(s, w, false)
    });
    run_property("P1 RNEA = M qdd + b, M SPD, random free-flyer", 64, random_case(), |s, w| {
        rnea_vs_crba(s, w, true)
    });
}

/// Property 1b: the momentum matrix maps the velocity to the total spatial momentum,
/// `A_h v = h` with `h` summed body by body from the twists of forward kinematics (an
/// independent path), the free-flyer root twist first; its composite pass leaves the CoM.
fn momentum_matrix_maps_velocities(
    spec: CaseSpec,
    worst: &Worst,
    free_flyer: bool,
) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let (model, mut data) = case.model_and_data(free_flyer)?;
    let ctx = &case.label;
    let root_vel = if free_flyer { case.root_state.velocity } else { Motion::ZERO };
    forward_kinematics_velocity(&model, &mut data, &case.q, &case.qd);
    let h = spatial_momentum(&model, &data);
    let a_h_v = mat_vec(momentum_matrix(&model, &mut data), &velocity_vector(&model, &root_vel, &case.qd));
    worst.check("A_h v = spatial momentum", rel_err(&a_h_v, &h.to_array()), EXACT, ctx)?;
    let com = data.com;
    let expected = center_of_mass(&model, &mut data, &case.q);
    worst.check("momentum_matrix's CoM = center_of_mass", rel_err(&v3(com), &v3(expected)), EXACT, ctx)
}

#[test]
fn the_momentum_matrix_gives_the_momentum() {
    run_property("P1b A_h v = h, ROMEO fixed", 32, romeo_case(), |s, w| {
        momentum_matrix_maps_velocities(s, w, false)
    });
    run_property("P1b A_h v = h, ROMEO free-flyer", 32, romeo_case(), |s, w| {
        momentum_matrix_maps_velocities(s, w, true)
    });
    run_property("P1b A_h v = h, random free-flyer", 48, random_case(), |s, w| {
        momentum_matrix_maps_velocities(s, w, true)
    });
}

/// The total spatial momentum (world axes, about the world origin) at time t along the
/// smooth trajectory q(t) = q0 + qd0 t + qdd0 t^2 / 2 (and the root motion of
/// [`set_root_at`] for a free-flyer).
fn momentum_at(model: &Model, data: &mut Data, case: &Case, t: f64) -> Force {
    if model.root_dofs() == 6 {
        set_root_at(data, &case.root_state, t);
    }
    let q = along(&case.q, &case.qd, &case.qdd, t);
    let qd = along(&case.qd, &case.qdd, &vec![0.0; case.q.len()], t);
    forward_kinematics_velocity(model, data, &q, &qd);
    spatial_momentum(model, data)
}

/// Property 2: Newton-Euler for the whole robot. The wrench the world applies to the root
/// (RNEA's root wrench, moved to world axes about the world origin) equals the rate of the
/// total momentum minus gravity's wrench [c x m g; m g]; and the momentum rate itself equals
/// a central finite difference of the spatial momentum along a smooth trajectory, which does
/// not use any acceleration code.
fn root_wrench_is_momentum_rate(
    spec: CaseSpec,
    worst: &Worst,
    free_flyer: bool,
) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let (model, mut data) = case.model_and_data(free_flyer)?;
    let ctx = &case.label;
    rnea(&model, &mut data, &case.q, &case.qd, &case.qdd);
    let root_pose = if free_flyer { case.root_state.pose } else { Se3::IDENTITY };
    let w_world = root_pose.act_force(&data.root_wrench);
    forward_kinematics_acceleration(&model, &mut data, &case.q, &case.qd, &case.qdd);
    let hdot = momentum_rate(&model, &data);
    let c = center_of_mass(&model, &mut data, &case.q);
    let mg = model.gravity() * model.total_mass();
    let expected = hdot - Force::new(c.cross(mg), mg);
    worst.check(
        "root wrench (world) = hdot - gravity wrench",
        rel_err(&w_world.to_array(), &expected.to_array()),
        EXACT,
        ctx,
    )?;

    // Central difference, h = 1e-4 s: truncation h^2/6 |h'''| where the momentum's third
    // derivative is O(m |v| w^2) ~ 1e3 on these ranges (40 kg, rates 2 rad/s, lever 1 m), so
    // ~2e-6; round-off eps |h| / h ~ 1e-16 * 1e2 / 1e-4 = 1e-10. Relative to max(1, |hdot|)
    // (hdot is ~1e2) we expect ~1e-7 and ask 1e-5.
    let h = 1e-4;
    let hp = momentum_at(&model, &mut data, &case, h);
    let hm = momentum_at(&model, &mut data, &case, -h);
    let fd = (hp - hm) * (0.5 / h);
    worst.check(
        "momentum rate = FD of momentum (h = 1e-4)",
        rel_err(&hdot.to_array(), &fd.to_array()),
        1e-5,
        ctx,
    )
}

#[test]
fn root_wrench_is_the_momentum_balance_romeo() {
    run_property("P2 root wrench = hdot - m g, ROMEO fixed", 48, romeo_case(), |s, w| {
        root_wrench_is_momentum_rate(s, w, false)
    });
    run_property("P2 root wrench = hdot - m g, ROMEO free-flyer", 32, romeo_case(), |s, w| {
        root_wrench_is_momentum_rate(s, w, true)
    });
}

#[test]
fn root_wrench_is_the_momentum_balance_random_trees() {
    run_property("P2 root wrench = hdot - m g, random fixed", 64, random_case(), |s, w| {
        root_wrench_is_momentum_rate(s, w, false)
    });
    run_property("P2 root wrench = hdot - m g, random free-flyer", 32, random_case(), |s, w| {
        root_wrench_is_momentum_rate(s, w, true)
    });
}

fn energy_at(model: &Model, data: &mut Data, case: &Case, t: f64) -> f64 {
    let q = along(&case.q, &case.qd, &case.qdd, t);
    let qd = along(&case.qd, &case.qdd, &vec![0.0; case.q.len()], t);
    forward_kinematics_velocity(model, data, &q, &qd);
    kinetic_energy(model, data) + potential_energy(model, data)
}

/// Property 3: power balance for a fixed root: the power the joints deliver, qd . tau,
/// equals d/dt (kinetic + potential energy) along q(t) = q0 + qd0 t + qdd0 t^2 / 2. The
/// derivative is a central difference of energies from forward kinematics only, so this
/// checks RNEA (torques, gravity sign and the Coriolis terms, which do no work) against
/// the kinematics and the inertias.
fn power_balance(spec: CaseSpec, worst: &Worst) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let model = case.model(&case.root, false)?;
    let mut data = Data::new(&model);
    let tau = rnea(&model, &mut data, &case.q, &case.qd, &case.qdd).to_vec();
    let power: f64 = case.qd.iter().zip(&tau).map(|(a, b)| a * b).sum();
    // h = 1e-4 s. Central difference error h^2/6 |E'''|: E''' ~ sum |tau| (|qdd| + |qd|^2 ...)
    // rates, ~1e3..1e4 W/s^2 for ROMEO, so ~2e-5 W at worst; round-off eps |E| / h with
    // |E| ~ 3e2 J gives 3e-10 W. Relative to max(1, sum |qd_i tau_i|) (the power's scale,
    // ~1e2..1e3 W) we expect <= 1e-7 and ask 1e-5.
    let h = 1e-4;
    let fd = (energy_at(&model, &mut data, &case, h) - energy_at(&model, &mut data, &case, -h)) / (2.0 * h);
    let scale = case.qd.iter().zip(&tau).map(|(a, b)| (a * b).abs()).sum::<f64>().max(1.0);
    worst.check("qd . tau = d/dt (T + V) (h = 1e-4)", (power - fd).abs() / scale, 1e-5, &case.label)
}

#[test]
fn joint_power_is_the_energy_rate() {
    run_property("P3 power balance, ROMEO fixed", 48, romeo_case(), power_balance);
    run_property("P3 power balance, random fixed", 64, random_case(), power_balance);
}

/// Property 6: a free-flyer root held still reproduces the fixed root. With the identity
/// pose and zero twist and acceleration, the free-flyer RNEA gives the fixed-root torques
/// and root wrench. With a random pose (still at rest), it gives the torques and root
/// wrench (root frame) of a fixed root whose gravity is the world gravity in root axes, and
/// of a fixed root placed at that pose (`RootJoint::Fixed { placement }`).
fn still_free_flyer(spec: CaseSpec, worst: &Worst) -> Result<(), TestCaseError> {
    let case = Case::build(&spec)?;
    let ctx = &case.label;
    let fixed = case.model(&case.root, false)?;
    let free = case.model(&case.root, true)?;
    let mut df = Data::new(&fixed);
    let mut dff = Data::new(&free);
    let tau_fixed = rnea(&fixed, &mut df, &case.q, &case.qd, &case.qdd).to_vec();
    let w_fixed = df.root_wrench;
    let tau_free = rnea(&free, &mut dff, &case.q, &case.qd, &case.qdd).to_vec();
    worst.check("identity pose: tau free = tau fixed", rel_err(&tau_free, &tau_fixed), EXACT, ctx)?;
    worst.check(
        "identity pose: root wrench free = fixed",
        rel_err(&dff.root_wrench.to_array(), &w_fixed.to_array()),
        EXACT,
        ctx,
    )?;

    let pose = case.root_state.pose;
    dff.root.pose = pose;
    let tau_free = rnea(&free, &mut dff, &case.q, &case.qd, &case.qdd).to_vec();
    let w_free = dff.root_wrench;
    let rotated = fixed.clone().with_gravity(pose.rot.transpose_mul(fixed.gravity()));
    let mut dr = Data::new(&rotated);
    let tau_rot = rnea(&rotated, &mut dr, &case.q, &case.qd, &case.qdd).to_vec();
    worst.check(
        "posed: tau free = tau fixed with rotated gravity",
        rel_err(&tau_free, &tau_rot),
        EXACT,
        ctx,
    )?;
    worst.check(
        "posed: root wrench free = fixed with rotated gravity",
        rel_err(&w_free.to_array(), &dr.root_wrench.to_array()),
        EXACT,
        ctx,
    )?;
    let placed = Model::new(
        &case.robot,
        &Rooting { frame: case.root.clone(), offset: None, joint: RootJoint::Fixed { placement: pose } },
    )
    .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let mut dp = Data::new(&placed);
    let tau_placed = rnea(&placed, &mut dp, &case.q, &case.qd, &case.qdd).to_vec();
    worst.check(
        "posed: tau free = tau fixed at that placement",
        rel_err(&tau_free, &tau_placed),
        EXACT,
        ctx,
    )?;
    worst.check(
        "posed: root wrench free = fixed at that placement",
        rel_err(&w_free.to_array(), &dp.root_wrench.to_array()),
        EXACT,
        ctx,
    )?;
    // The gravity-only part must really depend on the pose (guards against a test that would
    // pass because gravity is ignored): standing still, the root wrench balances the weight.
    let zeros = vec![0.0; fixed.nq()];
    rnea(&free, &mut dff, &case.q, &zeros, &zeros);
    let weight = pose.act_force(&dff.root_wrench).linear;
    let expected = -fixed.gravity() * fixed.total_mass();
    worst.check("posed, at rest: world root force = -m g", rel_err(&v3(weight), &v3(expected)), EXACT, ctx)
}

#[test]
fn a_still_free_flyer_is_a_fixed_root() {
    run_property("P6 still free-flyer = fixed root, ROMEO", 32, romeo_case(), still_free_flyer);
    run_property("P6 still free-flyer = fixed root, random", 48, random_case(), still_free_flyer);
}

/// A deterministic spot check independent of the random generators: ROMEO standing still on
/// its left sole carries its weight, and its ground wrench has the moment of the weight
/// about the sole: M0 = c x (-m g), so the ZMP is under the CoM.
#[test]
fn romeo_standing_still_carries_its_weight() {
    let model = Model::from_urdf_str(egait_rbd::robots::ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
    let mut data = Data::new(&model);
    let q = vec![0.1; model.nq()];
    let zeros = vec![0.0; model.nq()];
    rnea(&model, &mut data, &q, &zeros, &zeros);
    let w = data.root_wrench;
    let c = center_of_mass(&model, &mut data, &q);
    let m = model.total_mass();
    assert!((m - 40.529).abs() < 1e-3, "mass {m}");
    let weight = Vec3::new(0.0, 0.0, 9.81 * m);
    assert!((w.linear - weight).max_abs() < 1e-9, "{:?}", w.linear);
    let moment = c.cross(Vec3::new(0.0, 0.0, 9.81 * m));
    assert!((w.angular - moment).max_abs() < 1e-9, "{:?} vs {:?}", w.angular, moment);
    let p = egait_rbd::zmp(&w).unwrap();
    assert!((p[0] - c.x()).abs() < 1e-12 && (p[1] - c.y()).abs() < 1e-12);
}
