//! What an objective and the constraints look at, measured on a sampled gait: each joint's
//! peak torque against its effort limit and its closest approach to its position limits,
//! the RMS torque, the mechanical energy per metre, the speed, and the contact figures.

use super::limits::JointLimitTable;
use crate::result::GaitResult;

/// A gait's figures against a [`JointLimitTable`].
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// Per joint (URDF order): max |tau| / effort limit (None without a limit).
    pub effort_ratio: Vec<Option<f64>>,
    /// Per joint: the smallest distance to the position limits over the samples \[rad\]
    /// (< 0: beyond one; None without limits).
    pub position_margin: Vec<Option<f64>>,
    /// Root mean square of every joint's torque over time \[N m\].
    pub rms_torque: f64,
    /// Mechanical work of the joints, positive and negative, per metre walked:
    /// integral of sum |tau_j qdot_j| dt over the distance \[J/m\].
    pub energy_per_metre: f64,
    /// Mean forward speed \[m/s\].
    pub speed: f64,
    /// The ZMP's smallest depth inside the sole polygon \[m\] (< 0: outside).
    pub zmp_depth: f64,
    /// Max |F_tan| / F_z.
    pub friction_ratio: f64,
    /// Min normal force \[N\].
    pub fz_min: f64,
    /// Min swing-sole height over the steps' interiors \[m\].
    pub swing_min_height: f64,
}

impl Measures {
    /// The figures of `gait` (its samples and feasibility), walking `distance` metres,
    /// against `limits`; `zmp_margin` is the margin the run's feasibility subtracted.
    #[must_use]
    pub fn of(gait: &GaitResult, limits: &JointLimitTable, distance: f64, zmp_margin: f64) -> Measures {
        let n = limits.names.len();
        let mut peak = vec![0.0_f64; n];
        let mut closest = vec![f64::INFINITY; n];
        let (mut square_integral, mut work, mut time) = (0.0, 0.0, 0.0);
        for (k, s) in gait.samples.iter().enumerate() {
            for j in 0..n {
                peak[j] = peak[j].max(s.tau[j].abs());
                if let Some((lo, hi)) = limits.position[j] {
                    closest[j] = closest[j].min((s.q[j] - lo).min(hi - s.q[j]));
                }
            }
            // Trapezoids between consecutive samples of one phase (a phase's boundary is
            // sampled twice, at the same time: no interval).
            let Some(prev) = k.checked_sub(1).map(|p| &gait.samples[p]) else { continue };
            let dt = s.t - prev.t;
            if prev.step != s.step || dt <= 0.0 {
                continue;
            }
            time += dt;
            let (mut squares, mut power) = (0.0, 0.0);
            for j in 0..n {
                squares += 0.5 * (s.tau[j] * s.tau[j] + prev.tau[j] * prev.tau[j]);
                power += 0.5 * ((s.tau[j] * s.dq[j]).abs() + (prev.tau[j] * prev.dq[j]).abs());
            }
            square_integral += squares * dt;
            work += power * dt;
        }
        let f = &gait.feasibility;
        Measures {
            effort_ratio: (0..n).map(|j| limits.effort[j].map(|e| peak[j] / e)).collect(),
            position_margin: (0..n).map(|j| limits.position[j].map(|_| closest[j])).collect(),
            rms_torque: if time > 0.0 { (square_integral / (time * n as f64)).sqrt() } else { 0.0 },
            energy_per_metre: if distance > 0.0 { work / distance } else { f64::INFINITY },
            speed: if time > 0.0 { distance / time } else { 0.0 },
            zmp_depth: f.zmp_min_margin + zmp_margin,
            friction_ratio: f.friction_ratio_max,
            fz_min: f.fz_min,
            swing_min_height: f.swing_min_height,
        }
    }

    /// The largest effort ratio and its joint.
    #[must_use]
    pub fn worst_effort(&self, names: &[String]) -> Option<(String, f64)> {
        worst(names, &self.effort_ratio, |r| r)
    }

    /// The joint closest to (or furthest beyond) a position limit and its margin.
    #[must_use]
    pub fn worst_position(&self, names: &[String]) -> Option<(String, f64)> {
        worst(names, &self.position_margin, |m| -m)
    }
}

/// The joint whose value ranks highest by `rank`, with its value.
fn worst(names: &[String], values: &[Option<f64>], rank: impl Fn(f64) -> f64) -> Option<(String, f64)> {
    values
        .iter()
        .enumerate()
        .filter_map(|(j, v)| v.map(|v| (j, v)))
        .max_by(|a, b| rank(a.1).total_cmp(&rank(b.1)))
        .map(|(j, v)| (names[j].clone(), v))
}
