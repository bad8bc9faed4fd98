//! Where each foot stands and where it pushes, for the plots and the animation of a walk:
//! the soles of a sample in the world, each foot's centre of pressure (CoP) from its own
//! wrench, the distinct footprints of a walk's phases with their polygons, and its
//! double-support intervals.

use egait_gait::{GaitResult, GroundPose, PhaseSupport, Sample, Stance, WalkReport, Wrench};

/// The heading of a unit quaternion `[w, x, y, z]` (its rotation about z, exact for a flat
/// sole).
pub fn yaw_of(q: [f64; 4]) -> f64 {
    let [w, x, y, z] = q;
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// The ground pose of `foot`'s sole at sample `s`: the stance sole, or the other one
/// (`swing_sole`, which in double support stands on the ground).
pub fn sole_of(s: &Sample, foot: Stance) -> GroundPose {
    if foot == s.stance {
        s.sole
    } else {
        let p = s.swing_sole.position;
        GroundPose { x: p[0], y: p[1], yaw: yaw_of(s.swing_sole.quaternion) }
    }
}

/// `foot`'s ground wrench at sample `s` (at its sole origin, in its sole axes).
pub fn wrench_of(s: &Sample, foot: Stance) -> &Wrench {
    match foot {
        Stance::Left => &s.foot_wrenches.left,
        Stance::Right => &s.foot_wrenches.right,
    }
}

/// The smallest normal force for which a foot's CoP is drawn, as a fraction of the
/// sample's total normal force: below it the CoP (a moment over a vanishing force) is
/// meaningless, as at the lift-off of a foot whose load has passed to the other.
const COP_MIN_LOAD_FRACTION: f64 = 1e-3;

/// `foot`'s CoP at sample `s` in the world, `None` when the foot carries (almost) no load
/// or its wrench is not finite. In its sole frame the CoP is `(-my/fz, mx/fz)`, the ZMP
/// formula of one foot (DESIGN.md, "Conventions").
pub fn cop_world(s: &Sample, foot: Stance) -> Option<[f64; 2]> {
    let w = wrench_of(s, foot);
    let fz = w.normal();
    let total = s.wrench.normal().abs().max(fz.abs());
    let loaded = fz.is_finite() && fz > COP_MIN_LOAD_FRACTION * total;
    if !loaded {
        return None;
    }
    let local = [-w.moment[1] / fz, w.moment[0] / fz];
    let p = sole_of(s, foot).to_world(local);
    p.iter().all(|v| v.is_finite()).then_some(p)
}

/// The feet on the ground during a phase.
pub fn phase_feet(support: PhaseSupport) -> &'static [Stance] {
    match support {
        PhaseSupport::Double => &[Stance::Left, Stance::Right],
        PhaseSupport::Single(Stance::Left) => &[Stance::Left],
        PhaseSupport::Single(Stance::Right) => &[Stance::Right],
    }
}

/// The `"stance"` name of a phase in `summary.json`: `"left"`, `"right"` or `"both"`.
pub fn phase_stance_name(support: PhaseSupport) -> &'static str {
    match support {
        PhaseSupport::Double => "both",
        PhaseSupport::Single(s) => s.name(),
    }
}

/// The `"kind"` of a phase in `summary.json`: `"double"` or `"single"`.
pub fn phase_kind_name(support: PhaseSupport) -> &'static str {
    match support {
        PhaseSupport::Double => "double",
        PhaseSupport::Single(_) => "single",
    }
}

/// The double-support intervals `(t0, t1)` of a walk, in order (none for a periodic gait).
pub fn double_supports(result: &GaitResult) -> Vec<(f64, f64)> {
    result.walk.as_ref().map_or_else(Vec::new, |w| {
        w.phases.iter().filter(|p| p.support == PhaseSupport::Double).map(|p| (p.t0, p.t1)).collect()
    })
}

/// One place a foot stood during a walk: the foot, its sole, its polygon in the world and
/// the time it was on the ground (from the start of the first phase it stands in to the
/// end of the last).
#[derive(Clone, Debug, PartialEq)]
pub struct WalkFootprint {
    /// Which foot.
    pub foot: Stance,
    /// Its sole in the world.
    pub sole: GroundPose,
    /// Its support polygon in the world (counter-clockwise).
    pub polygon: Vec<[f64; 2]>,
    /// On the ground from \[s\].
    pub t_on: f64,
    /// Until \[s\].
    pub t_off: f64,
    /// Index of the first phase it stands in.
    pub first_phase: usize,
}

/// Whether two sole poses are the same place (1 mm, 1 mrad: a foot that stays still).
fn same_place(a: &GroundPose, b: &GroundPose) -> bool {
    (a.x - b.x).abs() < 1e-3 && (a.y - b.y).abs() < 1e-3 && (a.yaw - b.yaw).abs() < 1e-3
}

/// Each foot's support polygon in its own sole frame, taken from the result's footprints
/// (their polygons brought back into the sole frame); a foot with no footprint gets the
/// other's mirrored in the sagittal plane (y -> -y, order reversed to stay
/// counter-clockwise). Empty when the result has no footprint at all.
pub fn local_polygons(result: &GaitResult) -> [Vec<[f64; 2]>; 2] {
    let local = |foot: Stance| -> Option<Vec<[f64; 2]>> {
        let f = result.footprints.iter().find(|f| f.stance == foot && !f.polygon.is_empty())?;
        let (s, c) = f.sole.yaw.sin_cos();
        Some(
            f.polygon
                .iter()
                .map(|p| {
                    let (dx, dy) = (p[0] - f.sole.x, p[1] - f.sole.y);
                    [c * dx + s * dy, -s * dx + c * dy]
                })
                .collect(),
        )
    };
    let mirror = |p: &[[f64; 2]]| -> Vec<[f64; 2]> { p.iter().rev().map(|q| [q[0], -q[1]]).collect() };
    match (local(Stance::Left), local(Stance::Right)) {
        (Some(l), Some(r)) => [l, r],
        (Some(l), None) => {
            let r = mirror(&l);
            [l, r]
        }
        (None, Some(r)) => [mirror(&r), r],
        (None, None) => [Vec::new(), Vec::new()],
    }
}

/// Every place a foot stood during the walk, in the order they are first stood on: both
/// footprints of every phase (a foot in the air is where it lifted from until it lands),
/// each once.
pub fn walk_footprints(result: &GaitResult, walk: &WalkReport) -> Vec<WalkFootprint> {
    let polygons = local_polygons(result);
    let mut out: Vec<WalkFootprint> = Vec::new();
    for (i, phase) in walk.phases.iter().enumerate() {
        for &foot in phase_feet(phase.support) {
            let sole = match foot {
                Stance::Left => phase.left_sole,
                Stance::Right => phase.right_sole,
            };
            let known = out.iter_mut().rev().find(|f| f.foot == foot);
            match known {
                Some(f) if same_place(&f.sole, &sole) => f.t_off = f.t_off.max(phase.t1),
                _ => {
                    let local = &polygons[if foot == Stance::Left { 0 } else { 1 }];
                    out.push(WalkFootprint {
                        foot,
                        sole,
                        polygon: local.iter().map(|&p| sole.to_world(p)).collect(),
                        t_on: phase.t0,
                        t_off: phase.t1,
                        first_phase: i,
                    });
                }
            }
        }
    }
    out
}
