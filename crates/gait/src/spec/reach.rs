//! What can be known impossible before any solve: a desired ZMP outside the sole polygon
//! (the essential model puts the ZMP exactly there, so the foot would tip), a CoM height the
//! legs cannot reach even straight, and a step longer than the legs can span. A desired ZMP
//! inside the polygon but closer to its edge than `zmp_margin` is refused only with
//! `fail_on.zmp_outside` (the run would fail on it); otherwise it is a warning, since the
//! margin is then a report threshold.

use super::error::SpecError;
use super::structure::RobotFacts;
use super::types::{GaitSpec, ZmpSpec};
use super::validate::{Check, CheckedStep, checked_steps, num};
use crate::polygon::edge_line_depth;
use crate::problem::SwingShape;
use egait_essential::trajectory::Polynomial;

/// Points along a ZMP path at which it is checked (the path is a cubic and a quartic: smooth
/// and slow, so 201 points find its farthest excursion to about 1e-5 of its span).
const PATH_POINTS: usize = 201;

/// The desired ZMP of a step as written (right stance) at `PATH_POINTS` points, with the
/// fraction of the step at each.
fn zmp_points(zmp: &ZmpSpec) -> Vec<(f64, (f64, f64))> {
    match *zmp {
        ZmpSpec::Fixed(x, y) => vec![(0.0, (x, y))],
        ZmpSpec::Path { x, y } => {
            let px = Polynomial::cubic_hermite(0.0, x.0, 0.0, 1.0, x.1, 0.0);
            let py = Polynomial::quartic_through_midpoint(0.0, y.0, 0.0, 0.5, y.1, 1.0, y.2, 0.0);
            let (Ok(px), Ok(py)) = (px, py) else { return vec![(0.0, (x.0, y.0)), (1.0, (x.1, y.2))] };
            (0..PATH_POINTS)
                .map(|k| {
                    let s = k as f64 / (PATH_POINTS - 1) as f64;
                    (s, (px.eval(s).value, py.eval(s).value))
                })
                .collect()
        }
    }
}

impl Check<'_> {
    /// Every pre-solve impossibility, step by step.
    /// A walk's template step and overrides are checked here too, but for their span: the
    /// footstep plan gives a walk's step geometry (`walk_reach`).
    pub(super) fn reach(&mut self, spec: &GaitSpec, facts: &RobotFacts) -> Result<(), SpecError> {
        for checked in &checked_steps(spec) {
            self.zmp_in_sole(spec, checked)?;
            self.com_height(facts, checked)?;
            if !spec.is_walk() {
                self.step_span(facts, checked)?;
            }
        }
        Ok(())
    }

    fn zmp_in_sole(&mut self, spec: &GaitSpec, checked: &CheckedStep<'_>) -> Result<(), SpecError> {
        let step = &*checked.step;
        // A step is written standing on the right foot, whose polygon is the left one mirrored.
        let right: Vec<(f64, f64)> = spec.sole_polygon.iter().rev().map(|&(x, y)| (x, -y)).collect();
        let right_points: Vec<[f64; 2]> = right.iter().map(|&(x, y)| [x, y]).collect();
        let margin = spec.zmp_margin;
        let worst = zmp_points(&step.zmp)
            .into_iter()
            .map(|(s, p)| (s, p, edge_line_depth(&right_points, [p.0, p.1])))
            .min_by(|a, b| a.2.total_cmp(&b.2));
        let Some((s, (x, y), d)) = worst else { return Ok(()) };
        if d >= margin {
            return Ok(());
        }
        let polygon: Vec<String> = right.iter().map(|(x, y)| format!("({}, {})", num(*x), num(*y))).collect();
        let (xs, ys): (Vec<f64>, Vec<f64>) = right.iter().copied().unzip();
        let span = |v: &[f64]| {
            (
                v.iter().copied().fold(f64::INFINITY, f64::min) + margin,
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - margin,
            )
        };
        let ((x0, x1), (y0, y1)) = (span(&xs), span(&ys));
        let (field, value, at) = match &step.zmp {
            ZmpSpec::Fixed(..) => {
                (checked.path("zmp"), format!("Fixed({}, {})", num(x), num(y)), String::new())
            }
            ZmpSpec::Path { x: px, y: py } => (
                checked.path("zmp"),
                format!(
                    "Path(x: ({}, {}), y: ({}, {}, {}))",
                    num(px.0),
                    num(px.1),
                    num(py.0),
                    num(py.1),
                    num(py.2)
                ),
                format!(" at {:.0}% of the step", 100.0 * s),
            ),
        };
        let how = if d >= 0.0 {
            format!("only {d:.4} m inside the stance sole's polygon, closer to its edge than zmp_margin")
        } else {
            format!("{:.4} m outside the stance sole's polygon", -d)
        };
        let where_ = format!(
            "the desired ZMP{at} is at ({:.4}, {:.4}) m, {how} (the right sole's, the left one mirrored: [{}], zmp_margin {} m)",
            x,
            y,
            polygon.join(", "),
            num(margin)
        );
        // Inside the polygon the foot does not tip: the margin is a report threshold unless
        // the run is told to fail on it.
        if d >= 0.0 && !spec.fail_on.zmp_outside {
            if !checked.owns(&["zmp"]) {
                return Ok(());
            }
            self.warn(
                &field,
                format!(
                    "{where_}; the foot stays on the sole, so the run goes on and its feasibility report flags the margin (`fail_on: (zmp_outside: true)` refuses this)"
                ),
            );
            return Ok(());
        }
        let why = if d >= 0.0 {
            "`fail_on.zmp_outside` is set, so the run would fail on it"
        } else {
            "the essential model puts the ZMP exactly there, so the foot would tip"
        };
        Err(self.error(
            &field,
            value,
            format!("{where_}; {why}"),
            if x0 <= x1 && y0 <= y1 {
                format!(
                    "a ZMP inside that polygon at least zmp_margin from its edges (within x in [{:.4}, {:.4}], y in [{:.4}, {:.4}] m for a rectangle), or a larger `sole_polygon`",
                    x0, x1, y0, y1
                )
            } else {
                format!("a zmp_margin smaller than half the polygon's width ({} m is more)", num(margin))
            },
        ))
    }

    fn com_height(&self, facts: &RobotFacts, checked: &CheckedStep<'_>) -> Result<(), SpecError> {
        let step = &*checked.step;
        let limit = facts.straight_leg_com_height;
        let bump = if step.swing == SwingShape::Polynomial { step.com_bump.max(0.0) } else { 0.0 };
        let why = "the CoM height with straight legs (the CoM above the stance sole at the zero pose): the legs cannot reach it";
        if step.com_height >= limit {
            return Err(self.error(
                &checked.path("com_height"),
                num(step.com_height),
                format!("com_height {} m is at or above {limit:.3} m, {why}", num(step.com_height)),
                format!("a com_height below {limit:.3} m (a few cm below leaves the knees bent)"),
            ));
        }
        if step.com_height + bump >= limit {
            return Err(self.error(
                &checked.path("com_bump"),
                num(step.com_bump),
                format!(
                    "com_height + com_bump = {:.3} m at mid-step is at or above {limit:.3} m, {why}",
                    step.com_height + bump
                ),
                format!(
                    "a com_bump below {:.3} m with com_height {}",
                    limit - step.com_height,
                    num(step.com_height)
                ),
            ));
        }
        Ok(())
    }

    fn step_span(&self, facts: &RobotFacts, checked: &CheckedStep<'_>) -> Result<(), SpecError> {
        let step = &*checked.step;
        let span = step.length.hypot(step.width);
        let reach = facts.sole_reach;
        if !(reach.is_finite() && span > reach) {
            return Ok(());
        }
        let field = if step.length >= step.width { "length" } else { "width" };
        let value = if field == "length" { step.length } else { step.width };
        Err(self.error(
            &checked.path(field),
            num(value),
            format!(
                "the swing sole would land {span:.3} m from the stance sole (length {}, width {}); the legs span at most {reach:.3} m from sole to sole, straight",
                num(step.length),
                num(step.width)
            ),
            format!("length and width with sqrt(length^2 + width^2) < {reach:.3} m"),
        ))
    }
}
