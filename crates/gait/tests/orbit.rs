//! Periodic orbits of the essential model on ROMEO (section 5): they repeat when integrated
//! again outside the search, a turning gait comes back rotated by its turning angle, and the
//! generated gaits have the figures the paper and DESIGN.md give.
//!
//! Re-evaluating an orbit outside the search. The search solves for its unknowns, per cycle
//! step [end state e_k, K - 1 interior node states], by multiple shooting. Two independent checks
//! that the cycle closes:
//! - segment-wise: take each step's integrated end (the last segment's end state), rebuild
//!   the joint state there (IK, eq. 47-48), run the exchange (eqs. 3-4) into the next stance
//!   ourselves, and compare with the next step's start state; the last step closes onto the
//!   first. Differences are the search residual (<= 1e-10) through the exchange, an O(1) map:
//!   we ask 1e-10 [m, m/s];
//! - single shooting: from the first step's start, plan each step from the state our own
//!   exchange left (`plan_step`), integrate it in one piece from t = 0 to its end, exchange,
//!   and so on around the cycle. We integrate 100 times more tightly than the spec (rtol
//!   1e-13), so that the difference measures the orbit's own error, not ours: the search's
//!   integration at rtol 1e-11 (~1e-11 per segment) grown by the strongly unstable step map
//!   (eigenvalues about +-6 per step, DESIGN.md): ~1e-10 (measured up to 8e-11 on the CoM
//!   state). We ask 1e-9 [m, m/s, rad] for CoM states and joint positions, and 1e-8 [rad/s]
//!   for joint velocities, which come out of J_xi^-1 (and the impact map) and are measured
//!   up to 9e-10. (At the spec's own rtol the re-integration alone is off by ~3e-9.)

mod common;

use common::*;
use egait_essential::ode::Options;
use egait_essential::{EssentialModel, StepEnd, essential_rhs, integrate_step};
use egait_gait::Stance::{Left, Right};
use egait_gait::exchange::{PostExchange, exchange};
use egait_gait::plan::plan_step;
use egait_gait::problem::{GaitProblem, ImpactModel, Phase, SearchMethod};
use egait_gait::search::{Orbit, find_orbit};
use egait_gait::{GaitResult, GroundPose, mirror_state};
use egait_rbd::Se3;
use egait_rbd::spatial::rotation::to_rpy;

/// What the segment-wise check allows (module comment).
const SEGMENT_WISE: f64 = 1e-10;
/// What the single-shooting check allows for CoM states and joint positions (module comment).
const SINGLE_SHOT: f64 = 1e-9;
/// ... and for joint velocities.
const SINGLE_SHOT_RATES: f64 = 1e-8;
/// The re-integration is this much tighter than the spec's integrator tolerances.
const TIGHTER: f64 = 1e-2;

/// A solved gait: problem (with its robot) and orbit.
struct Solved {
    problem: GaitProblem,
    orbit: Orbit,
}

impl Solved {
    fn impact(&self) -> bool {
        self.problem.impact() == ImpactModel::Rigid
    }
}

fn solve(text: &str) -> Solved {
    let problem = problem(text);
    let started = std::time::Instant::now();
    let orbit = find_orbit(&problem).unwrap_or_else(|e| panic!("no orbit: {e}"));
    println!(
        "orbit: {} in {:.3} s, {} iterations, residual {:.2e}, history {:?}",
        orbit.method,
        started.elapsed().as_secs_f64(),
        orbit.iterations,
        orbit.solved.residual,
        orbit.history
    );
    let tolerance = problem.solver().tolerance;
    assert!(orbit.solved.residual <= tolerance, "residual {:e}", orbit.solved.residual);
    assert!(tolerance <= 1e-10);
    Solved { problem, orbit }
}

fn generate(text: &str) -> GaitResult {
    let problem = problem(text);
    let started = std::time::Instant::now();
    let result = egait_gait::run::generate(&problem).unwrap_or_else(|e| panic!("generate: {e}"));
    println!("generate: {:.3} s, {} samples", started.elapsed().as_secs_f64(), result.samples.len());
    result
}

/// The end state e_k of cycle step k in the unknowns.
fn end_of(s: &Solved, k: usize) -> [f64; 4] {
    let o = 4 * s.problem.solver().segments * k;
    s.orbit.solved.unknowns[o..o + 4].try_into().unwrap()
}

/// Joint positions and velocities of the complete model at CoM state `state`, time `t` of
/// an essential model (the IK and eq. 48, as every evaluation of the model does).
fn joint_state(
    model: &EssentialModel,
    external: &egait_essential::External,
    t: f64,
    state: [f64; 4],
    warm: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let mut data = model.data(warm);
    essential_rhs(model, &mut data, external, t, &state).expect("the end of a step is reachable");
    (data.q.clone(), data.qd.clone())
}

/// Segment-wise check: max difference between our exchange of each step's integrated end
/// and the next step's start (CoM state, joint positions, joint velocities).
fn segment_wise(s: &Solved) -> [f64; 3] {
    let steps = &s.orbit.solved.steps;
    let n = steps.len();
    assert_eq!(n, 2, "a two-step cycle ({})", s.orbit.method);
    let mut worst = [0.0_f64; 3];
    for k in 0..n {
        let step = &steps[k];
        let last = step.segments.last().expect("segments");
        assert!(last.reached_end);
        let (t, end) = (last.t_end(), last.end_state());
        // The integrated end is the unknown e_k to the residual.
        let e = end_of(s, k);
        let end_mismatch = match s.problem.phase() {
            Phase::Time => abs_err(&end, &e),
            Phase::Com => abs_err(&end[1..], &e[1..]).max((t - s.orbit.defs[k].duration).abs()),
        };
        assert!(end_mismatch <= s.orbit.solved.residual * 1.000001 + 1e-16, "step {k}: {end_mismatch:e}");
        // EvaluatedStep::state_at gives the same end.
        assert!(abs_err(&step.state_at(t), &end) <= 1e-15);
        let (q, qd) =
            joint_state(&step.model, &step.plan.external, t, end, step.segment_warm_starts.last().unwrap());
        let next = (k + 1) % n;
        let (this, other) = (
            s.problem.robot().stance(s.orbit.defs[k].stance),
            s.problem.robot().stance(s.orbit.defs[next].stance),
        );
        let ex = exchange(this, other, &q, &qd, s.impact()).expect("exchange");
        let start = &steps[next].exchange.post;
        let d = [
            abs_err(&ex.post.state, &steps[next].plan.start),
            abs_err(&ex.post.q, &start.q),
            abs_err(&ex.post.qd, &start.qd),
        ];
        for (w, d) in worst.iter_mut().zip(d) {
            *w = w.max(d);
        }
    }
    worst
}

/// A cycle integrated again in single shooting, from the first step's start.
struct Shot {
    /// The start of each step and, last, the start after the cycle.
    starts: Vec<PostExchange>,
    /// Per step: max difference of the end with e_k (and the duration with T for
    /// virtual constraints).
    end_mismatch: Vec<f64>,
    /// Pose of each landing sole in the stance frame of its step.
    landings: Vec<Se3>,
}

fn single_shot(s: &Solved) -> Shot {
    let ode = Options::with_tolerances(s.problem.solver().rtol * TIGHTER, s.problem.solver().atol * TIGHTER);
    let defs = &s.orbit.defs;
    let n = defs.len();
    let mut post = s.orbit.solved.steps[0].exchange.post.clone();
    let mut shot = Shot { starts: vec![post.clone()], end_mismatch: Vec::new(), landings: Vec::new() };
    for k in 0..n {
        let (this, next) =
            (s.problem.robot().stance(defs[k].stance), s.problem.robot().stance(defs[(k + 1) % n].stance));
        let e = end_of(s, k);
        let plan = plan_step(&defs[k], &this.task, &post, e).expect("trajectories");
        let model =
            EssentialModel::new(this.task.clone(), plan.desired.clone(), plan.zmp.clone()).expect("model");
        let mut data = model.data(&post.q);
        let sol = integrate_step(&model, &mut data, &plan.external, 0.0, plan.start, plan.end, &ode)
            .unwrap_or_else(|e| panic!("step {k}: {e}"));
        assert!(sol.reached_end, "step {k} did not reach its end");
        let (t, end) = (sol.t_end(), sol.end_state());
        shot.end_mismatch.push(match plan.end {
            StepEnd::Time(_) => abs_err(&end, &e),
            StepEnd::ComX { .. } => abs_err(&end[1..], &e[1..]).max((t - defs[k].duration).abs()),
        });
        let (q, qd) = joint_state(&model, &plan.external, t, end, &data.q);
        let ex = exchange(this, next, &q, &qd, s.impact()).expect("exchange");
        shot.landings.push(ex.landing_pose);
        post = ex.post;
        shot.starts.push(post.clone());
    }
    shot
}

/// Both checks on a solved orbit; returns the single-shot cycle.
fn check_repeats(name: &str, s: &Solved) -> Shot {
    let [state, q, qd] = segment_wise(s);
    println!(
        "[{name}] segment-wise: next start from our exchange: state {state:.2e}, q {q:.2e}, qd {qd:.2e}"
    );
    assert!(state <= SEGMENT_WISE && q <= SEGMENT_WISE && qd <= SEGMENT_WISE, "{state:e} {q:e} {qd:e}");
    let shot = single_shot(s);
    let first = &s.orbit.solved.steps[0];
    let back = shot.starts.last().unwrap();
    let closing = [
        abs_err(&back.state, &first.plan.start),
        abs_err(&back.q, &first.exchange.post.q),
        abs_err(&back.qd, &first.exchange.post.qd),
    ];
    let ends = shot.end_mismatch.iter().fold(0.0_f64, |m, v| m.max(*v));
    let [state, q, qd] = closing;
    println!(
        "[{name}] single shooting: ends vs e_k {ends:.2e}; \
         back at the start: state {state:.2e}, q {q:.2e}, qd {qd:.2e}"
    );
    assert!(ends <= SINGLE_SHOT, "{ends:e}");
    assert!(closing[0] <= SINGLE_SHOT && closing[1] <= SINGLE_SHOT, "{closing:?}");
    assert!(closing[2] <= SINGLE_SHOT_RATES, "{closing:?}");
    shot
}

/// Case I: the orbit repeats when re-integrated outside the search.
#[test]
fn case1_orbit_repeats() {
    let s = solve(CASE1);
    assert_eq!(s.orbit.method, SearchMethod::MirrorThenTwoStep);
    check_repeats("Case I", &s);
}

/// Case II (virtual constraints, impact): the orbit repeats, each step lasting T.
#[test]
fn case2_orbit_repeats() {
    let s = solve(CASE2);
    check_repeats("Case II", &s);
    for step in &s.orbit.solved.steps {
        assert!((step.duration - 0.5).abs() <= 1e-10, "duration {}", step.duration);
    }
}

/// A two-step turning gait comes back to its start rotated by the turn of one cycle: the
/// stance soles of steps 0, 2, 4 differ by one constant rigid motion C, whose rotation is
/// the sum of the two landing yaws, and the CoM state at the start of step 2, in its own
/// stance frame, is that of step 0.
///
/// The sign of the turn: S1 stands on the right foot and lands the left sole at yaw -0.1745
/// in its frame; S2 is written for a right stance with +0.1745 and runs mirrored on the left
/// foot, landing the right sole at -0.1745 in the left stance frame. One cycle turns by
/// -0.349 rad (clockwise seen from above: a right turn).
#[test]
fn turning_gait_returns_rotated_by_its_turning_angle() {
    let s = solve(TURN);
    assert_eq!(s.orbit.method, SearchMethod::TwoStep);
    let turn = -0.1745 + -0.1745;
    // The orbit re-integrated: back at the start after one cycle, in the new stance frame
    // (the CoM state at the start of step 2 is that of step 0, to 1e-9).
    let shot = check_repeats("turning", &s);
    // The rigid motion of one cycle from our exchanges: pose of step 2's sole in step 0's.
    let c: Se3 = shot.landings[0] * shot.landings[1];
    let rpy = to_rpy(&c.rot);
    println!("[turning] one cycle: x {:.6} y {:.6} yaw {:.6}", c.trans.x(), c.trans.y(), rpy.z());
    // The landing yaw is an IK target: met to the IK's accuracy (~1e-12).
    assert!((rpy.z() - turn).abs() <= 1e-10, "turn {}", rpy.z());
    assert!(rpy.x().abs() <= 1e-10 && rpy.y().abs() <= 1e-10 && c.trans.z().abs() <= 1e-10, "flat landing");

    // The generated walk places steps 0, 2, 4 by the same motion.
    let r = generate(TURN);
    assert_eq!(r.footprints.len(), 5);
    let soles: Vec<_> = r.footprints.iter().map(|f| f.sole).collect();
    let stances: Vec<_> = r.footprints.iter().map(|f| f.stance).collect();
    assert_eq!(stances, [Right, Left, Right, Left, Right]);
    assert_eq!(
        (soles[0].x, soles[0].y, soles[0].yaw),
        (0.0, 0.0, 0.0),
        "the world is the first stance frame"
    );
    let planar = |p: &GroundPose| [p.x, p.y, p.yaw];
    let step = planar(&soles[2]);
    let shot_step = [c.trans.x(), c.trans.y(), rpy.z()];
    let d_shot = abs_err(&step, &shot_step);
    // Same orbit (the generated one solved again): the landing poses agree to the residual.
    assert!(d_shot <= 1e-9, "generated {step:?} vs re-integrated {shot_step:?}");
    let twice = planar(&soles[2].compose(&soles[2]));
    let d_twice = abs_err(&planar(&soles[4]), &twice);
    println!("[turning] sole 2 vs re-integrated C: {d_shot:.1e}; sole 4 vs C C: {d_twice:.1e}");
    assert!(d_twice <= 1e-12, "{:?} vs {twice:?}", soles[4]);
    assert!((soles[4].yaw - 2.0 * turn).abs() <= 1e-9);
    // The odd steps too: sole 3 = C applied to sole 1.
    let d_odd = abs_err(&planar(&soles[3]), &planar(&soles[2].compose(&soles[1])));
    assert!(d_odd <= 1e-12, "{d_odd:e}");

    // Every sample of steps 2 and 4 is the matching sample of step 0, placed by C (resp.
    // C C): the CoM in its own stance frame is the same.
    let local = |i: usize| -> Vec<[f64; 3]> {
        let sole = soles[i];
        r.samples
            .iter()
            .filter(|x| x.step == i)
            .map(|x| {
                let (sn, cs) = (-sole.yaw).sin_cos();
                let (dx, dy) = (x.com[0] - sole.x, x.com[1] - sole.y);
                [cs * dx - sn * dy, sn * dx + cs * dy, x.com[2]]
            })
            .collect()
    };
    let (c0, c2, c4) = (local(0), local(2), local(4));
    assert_eq!(c0.len(), c2.len());
    let worst = c0.iter().zip(&c2).chain(c0.iter().zip(&c4)).fold(0.0_f64, |m, (a, b)| m.max(abs_err(a, b)));
    println!("[turning] CoM in the stance frame, steps 2 and 4 vs 0: {worst:.1e} m");
    assert!(worst <= 1e-12, "{worst:e}");
    assert!(r.feasibility.zmp_max_error <= 1e-9, "{:e}", r.feasibility.zmp_max_error);
}

/// Max |tau| of the joints whose name contains `part`.
fn torque_max(r: &GaitResult, part: &str) -> f64 {
    r.feasibility.torque_max_abs.iter().filter(|(n, _)| n.contains(part)).fold(0.0, |m, (_, t)| m.max(*t))
}

/// Componentwise relative difference with the paper's numbers.
fn relative_to(got: [f64; 4], paper: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| (got[i] - paper[i]).abs() / paper[i].abs())
}

/// Case I as generated: the ZMP of the complete model sits on the desired point at every
/// sample, the constant CoM height makes Fz = m g, and the figures DESIGN.md gives for it
/// (knee torque about 65 N m, ankle pitch at about -0.75 rad, x-* of the paper within 1%).
#[test]
fn case1_generated_gait_matches_the_known_figures() {
    let r = generate(CASE1);
    let f = &r.feasibility;
    // The essential model's ZMP is exact on the complete model (RNEA on q, qd, qdd): only
    // round-off separates them (DESIGN.md: ~1e-16 m).
    let zmp_err = r.samples.iter().fold(0.0_f64, |m, s| m.max(abs_err(&s.zmp, &s.zmp_desired)));
    println!("[Case I] zmp_max_error {:.2e} m over {} samples", f.zmp_max_error, r.samples.len());
    assert!(f.zmp_max_error < 1e-9 && zmp_err < 1e-9, "{:e} {zmp_err:e}", f.zmp_max_error);
    assert_eq!(r.samples.len(), 4 * 501, "4 steps of 0.5 s at 1 ms, both ends included");
    // Constant CoM height z0 on flat ground: Fz = m (g + zddot) = m g. zddot is zero up to
    // the IK's accuracy (~1e-12 m) differentiated through J_xi: we ask 1e-6 N (2.5e-9 of m g).
    let mg = r.mass * 9.81;
    let fz = r.samples.iter().fold(0.0_f64, |m, s| m.max((s.wrench.normal() - mg).abs()));
    let dz = r.samples.iter().fold(0.0_f64, |m, s| m.max((s.com[2] - 0.65).abs()));
    println!(
        "[Case I] fz_min {:.9} N, m g {mg:.9} N, max |Fz - m g| {fz:.1e} N, max |z - z0| {dz:.1e} m",
        f.fz_min
    );
    assert!((f.fz_min - mg).abs() <= 1e-6 && fz <= 1e-6, "{fz:e}");
    assert!(dz <= 1e-10, "{dz:e}");
    // Knee torque about 65 N m (DESIGN.md), over ROMEO's 38.17 N m effort limit: reported.
    let knee = torque_max(&r, "KneePitch");
    println!("[Case I] max |knee torque| {knee:.2} N m");
    assert!((knee - 65.0).abs() <= 3.0, "{knee}");
    assert!(
        f.torque_over_limit.iter().any(|(n, t, l)| n == "LKneePitch" && *t > *l && (*l - 38.17).abs() < 1e-9)
    );
    // The ankles pitch to about -0.75 rad, about -0.22 rad past the URDF limit -0.524.
    for side in ["L", "R"] {
        let name = format!("{side}AnklePitch");
        let j = r.joint_names.iter().position(|n| *n == name).unwrap();
        let lowest = r.samples.iter().fold(f64::INFINITY, |m, s| m.min(s.q[j]));
        let excursion = f.joint_limit_excursions.iter().find(|(n, _)| *n == name).map(|(_, e)| *e);
        println!("[Case I] {name}: lowest {lowest:.4} rad, excursion {excursion:?}");
        let excursion = excursion.expect("the ankle passes its limit");
        assert!((lowest + 0.75).abs() <= 0.02, "{lowest}");
        assert!((excursion + 0.22).abs() <= 0.02, "{excursion}");
        assert!((lowest - excursion - (-0.524)).abs() <= 1e-3, "excursion = lowest - limit");
    }
    // x-* against the paper's published Case I numbers (section 6.1). The URDF is not the
    // authors' exact model, so small differences are expected: DESIGN.md says an independent
    // implementation lands within 0.9%.
    let paper = [0.147532, 0.075440, 0.663698, 0.189616];
    let p = r.periodic.as_ref().unwrap();
    let rel = relative_to(p.end_state.to_array(), paper);
    println!("[Case I] x-* {:?} ({}), relative to the paper {rel:.3?}", p.end_state, p.method);
    assert!(rel.iter().all(|e| *e <= 0.01), "{rel:?}");
    assert!(p.converged && p.residual <= 1e-10 && p.method == SearchMethod::MirrorThenTwoStep);
}

/// Case II as generated: every impact is physical (the ground pushes, within the friction
/// cone, and the old stance foot leaves the ground), the ZMP is exact, and x-* is the
/// paper's within 2.5%.
#[test]
fn case2_generated_gait_has_physical_impacts() {
    let r = generate(CASE2);
    let f = &r.feasibility;
    assert!(f.zmp_max_error < 1e-9, "{:e}", f.zmp_max_error);
    assert!(f.fz_min > 0.0, "the stance foot stays pressed: {}", f.fz_min);
    assert_eq!(f.impacts.len(), 4, "one impact per output step");
    for (i, imp) in f.impacts.iter().enumerate() {
        println!("[Case II] impact {i}: {imp:?}");
        assert!(imp.normal_impulse > 0.0, "impact {i}: {imp:?}");
        assert!(imp.friction_ratio < f.friction, "impact {i}: {imp:?}");
        assert!(imp.takeoff_velocity >= 0.0, "impact {i}: {imp:?}");
    }
    // x-* against the paper's published Case II numbers (section 6.2); DESIGN.md: an
    // independent implementation on this URDF lands within 2% (the URDF is not the
    // authors' exact model).
    let paper = [0.151838, 0.075902, 0.679682, 0.190554];
    let p = r.periodic.as_ref().unwrap();
    let rel = relative_to(p.end_state.to_array(), paper);
    println!("[Case II] x-* {:?} ({}), relative to the paper {rel:.3?}", p.end_state, p.method);
    assert!(rel.iter().all(|e| *e <= 0.025), "{rel:?}");
}

/// In Case I nothing asymmetric rotates (pelvis, trunk and arms hold fixed angles, so only
/// the legs move, and ROMEO's legs are exactly mirror-symmetric): the one-step mirror orbit
/// is the exact two-step orbit on the real left and right models, to the solver tolerance.
#[test]
fn case1_mirror_orbit_is_the_two_step_orbit() {
    let mirror = solve(&CASE1.replace("steps: [", "solver: (symmetry: Mirror),\n    steps: ["));
    assert_eq!(mirror.orbit.method, SearchMethod::Mirror);
    assert_eq!(mirror.orbit.solved.steps.len(), 1);
    let two = solve(&CASE1.replace("steps: [", "solver: (symmetry: TwoStep),\n    steps: ["));
    assert_eq!(two.orbit.method, SearchMethod::TwoStep);
    let d0 = abs_err(
        &mirror.orbit.solved.unknowns,
        &two.orbit.solved.unknowns[..mirror.orbit.solved.unknowns.len()],
    );
    // The second step's unknowns are the mirror images of the first's.
    let mirrored: Vec<f64> =
        mirror.orbit.solved.unknowns.chunks(4).flat_map(|b| mirror_state([b[0], b[1], b[2], b[3]])).collect();
    let d1 = abs_err(&mirrored, &two.orbit.solved.unknowns[mirrored.len()..]);
    println!("[Case I] mirror vs two-step unknowns: step 0 {d0:.1e}, step 1 vs mirror image {d1:.1e}");
    // Two solutions of the same equations, each to a residual below 1e-10; the step map
    // amplifies differences by ~6, so two such solutions agree to ~1e-9 at worst (measured:
    // 8e-16, the two searches take the same Newton steps).
    assert!(d0 <= 1e-9 && d1 <= 1e-9, "{d0:e} {d1:e}");
}

/// Case II starting on the LEFT foot is the same two-step cycle as starting on the right,
/// one step later: on the real, slightly asymmetric ROMEO the two-step search finds the
/// exact periodic gait, whichever foot it starts on. The comparison discriminates: in Case
/// II the impacts set the arms moving, where ROMEO's inertias are asymmetric (DESIGN.md), so
/// the cycle's two steps differ from each other's mirror images by far more than 1e-9.
#[test]
fn case2_left_first_is_the_same_cycle_one_step_later() {
    let right = solve(CASE2);
    let left = solve(&CASE2.replace("steps: [", "first_stance: left,\n    steps: ["));
    let (a, b) = (&right.orbit.solved.unknowns, &left.orbit.solved.unknowns);
    let h = a.len() / 2;
    assert_eq!(b.len(), a.len());
    let shifted = abs_err(&a[h..], &b[..h]).max(abs_err(&a[..h], &b[h..]));
    let mirrored: Vec<f64> = a[..h].chunks(4).flat_map(|c| mirror_state([c[0], c[1], c[2], c[3]])).collect();
    let asymmetry = abs_err(&mirrored, &a[h..]);
    println!(
        "[Case II] left-first vs right-first one step later: {shifted:.1e}; \
         step 1 vs mirror of step 0: {asymmetry:.1e}"
    );
    // Two solutions of the same 32 equations, each to a residual below 1e-10 (module
    // comment on the step map's amplification): 1e-9.
    assert!(shifted <= 1e-9, "{shifted:e}");
    assert!(asymmetry > 1e-7, "the asymmetry should show: {asymmetry:e}");
}

/// The search integrates segments and Jacobian columns in parallel, each from its own
/// inputs: on one thread it takes the same steps to the same numbers, bit for bit, with the
/// same count of right-hand-side evaluations.
#[test]
fn case1_orbit_does_not_depend_on_the_threads() {
    let problem = problem(CASE1);
    let parallel = find_orbit(&problem).expect("Case I has an orbit");
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a pool of one thread");
    let serial = one_thread.install(|| find_orbit(&problem)).expect("Case I has an orbit");
    assert_eq!(parallel.solved.unknowns, serial.solved.unknowns);
    assert_eq!(parallel.history, serial.history);
    assert_eq!(parallel.rhs_evaluations, serial.rhs_evaluations);
    assert!(parallel.rhs_evaluations > 0);
    println!("[Case I] {} RHS evaluations, {} iterations", parallel.rhs_evaluations, parallel.iterations);
}
