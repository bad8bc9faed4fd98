//! Contact feasibility over a gait: the ZMP inside the sole polygon, unilateral contact and
//! friction, the swing sole above the ground, joint and torque limits.

use crate::polygon::depth_or_gap;
use crate::result::{Feasibility, FeetFeasibility, ImpactCheck, Stance, Wrench};
use egait_rbd::position_limit_excess;

/// Accumulates the feasibility figures sample by sample.
#[derive(Clone, Debug)]
pub struct FeasibilityAccumulator {
    figures: Feasibility,
    torque_max: Vec<f64>,
    joint_excursion: Vec<f64>,
    names: Vec<String>,
    effort: Vec<Option<f64>>,
    limits: Vec<Option<(f64, f64)>>,
    margin: f64,
}

impl FeasibilityAccumulator {
    /// For joints `names` with their effort and position limits.
    pub fn new(
        names: Vec<String>,
        effort: Vec<Option<f64>>,
        limits: Vec<Option<(f64, f64)>>,
        friction: f64,
        margin: f64,
    ) -> Self {
        let n = names.len();
        FeasibilityAccumulator {
            figures: Feasibility {
                zmp_max_error: 0.0,
                zmp_min_margin: f64::INFINITY,
                fz_min: f64::INFINITY,
                friction_ratio_max: 0.0,
                friction,
                swing_min_height: f64::INFINITY,
                torque_max_abs: Vec::new(),
                torque_over_limit: Vec::new(),
                joint_limit_excursions: Vec::new(),
                feet: FeetFeasibility::default(),
                impacts: Vec::new(),
            },
            torque_max: vec![0.0; n],
            joint_excursion: vec![0.0; n],
            names,
            effort,
            limits,
            margin,
        }
    }

    /// One sample: ZMP of the complete model and desired, the stance polygon (Sigma0), the
    /// ground wrench `[fx, fy, fz, ..]`, joint positions and torques, and the swing height
    /// when it counts (None near lift-off and touch-down).
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        zmp: [f64; 2],
        zmp_desired: [f64; 2],
        polygon: &[[f64; 2]],
        wrench: &[f64; 6],
        q: &[f64],
        tau: &[f64],
        swing_height: Option<f64>,
    ) {
        let f = &mut self.figures;
        f.zmp_max_error = f.zmp_max_error.max((zmp[0] - zmp_desired[0]).hypot(zmp[1] - zmp_desired[1]));
        f.zmp_min_margin = f.zmp_min_margin.min(depth_or_gap(polygon, zmp) - self.margin);
        f.fz_min = f.fz_min.min(wrench[2]);
        let ratio = if wrench[2] > 0.0 { wrench[0].hypot(wrench[1]) / wrench[2] } else { f64::INFINITY };
        f.friction_ratio_max = f.friction_ratio_max.max(ratio);
        if let Some(h) = swing_height {
            f.swing_min_height = f.swing_min_height.min(h);
        }
        for (j, (&t, &v)) in tau.iter().zip(q).enumerate() {
            self.torque_max[j] = self.torque_max[j].max(t.abs());
            if let Some((lo, hi)) = self.limits[j] {
                let excess = position_limit_excess(v, lo, hi);
                if excess.abs() > self.joint_excursion[j].abs() {
                    self.joint_excursion[j] = excess;
                }
            }
        }
    }

    /// One foot on the ground at one sample: its wrench (at its sole origin, in its axes) and
    /// its polygon in its own sole frame. A foot that carries no load counts for Fz only.
    pub fn add_foot(&mut self, foot: Stance, polygon: &[[f64; 2]], wrench: &Wrench) {
        let f = self.figures.feet.of_mut(foot);
        f.samples += 1;
        let fz = wrench.normal();
        f.fz_min = f.fz_min.min(fz);
        if fz > 0.0 {
            let cop = [-wrench.moment[1] / fz, wrench.moment[0] / fz];
            f.cop_min_margin = f.cop_min_margin.min(depth_or_gap(polygon, cop) - self.margin);
            f.friction_ratio_max = f.friction_ratio_max.max(wrench.tangential() / fz);
        }
    }

    /// One impact's checks.
    pub fn add_impact(&mut self, check: ImpactCheck) {
        self.figures.impacts.push(check);
    }

    /// The figures.
    pub fn finish(mut self) -> Feasibility {
        let f = &mut self.figures;
        for (j, name) in self.names.iter().enumerate() {
            f.torque_max_abs.push((name.clone(), self.torque_max[j]));
            if let Some(limit) = self.effort[j]
                && limit > 0.0
                && self.torque_max[j] > limit
            {
                f.torque_over_limit.push((name.clone(), self.torque_max[j], limit));
            }
            if self.joint_excursion[j] != 0.0 {
                f.joint_limit_excursions.push((name.clone(), self.joint_excursion[j]));
            }
        }
        self.figures
    }
}
