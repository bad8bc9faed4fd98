//! The seed of the walk's Newton iterations: the same walk on the 3D LIP (eqs. 19-20, the
//! pendulum at each phase's CoM height), by the same multiple shooting. The LIP is linear in
//! its state and in the ZMP, so its residual is affine in the unknowns and one least-norm
//! step solves it; its node states and corrections seed the essential model's.

use super::min_norm::{LeastNormStep, Objective};
use super::phases::{PhaseZmp, WalkPhaseDef, corrections_of, zmp_paths};
use super::shooting::WalkLayout;

/// Integration step of the LIP seed \[s\] (RK4 on a smooth ZMP path: far below the seed's
/// own error against the complete model).
const SEED_STEP: f64 = 2e-3;

/// The LIP walk's multiple shooting on the essential walk's [`WalkLayout`]: the same
/// unknowns (node states in each phase's frame, the ZMP corrections) and residuals, with the
/// LIP for the dynamics and a change of frame for the exchange.
struct LipShooting<'p> {
    phases: &'p [WalkPhaseDef],
    layout: &'p WalkLayout,
    rest: [[f64; 2]; 2],
    gravity: f64,
}

impl LipShooting<'_> {
    /// The state at the start of phase p: the rest state (p = 0) or `e_{p-1}` seen from
    /// phase p's frame.
    fn start(&self, u: &[f64], p: usize) -> [f64; 4] {
        let (world_p, world_v) = if p == 0 {
            (self.rest[0], [0.0; 2])
        } else {
            let e = state(u, self.layout.end(p - 1));
            let f = &self.phases[p - 1].frame;
            (f.to_world([e[0], e[1]]), f.rotate([e[2], e[3]]))
        };
        let f = &self.phases[p].frame;
        let (x, v) = (f.to_local(world_p), f.unrotate(world_v));
        [x[0], x[1], v[0], v[1]]
    }

    /// Integrates segment j of phase p from `s` with the ZMP `zmp` (its frame).
    fn segment(&self, p: usize, j: usize, zmp: &PhaseZmp, mut s: [f64; 4]) -> [f64; 4] {
        let phase = &self.phases[p];
        let duration = phase.planned.duration;
        let path = zmp.path(duration).expect("a positive duration");
        let w2 = self.gravity / phase.com_height;
        let rhs = |t: f64, s: &[f64; 4]| {
            let z = path.at(&[0.0, 0.0, t]);
            [s[2], s[3], w2 * (s[0] - z[0]), w2 * (s[1] - z[1])]
        };
        let k = self.layout.segments(p);
        let (t0, t1) = (duration * j as f64 / k as f64, duration * (j + 1) as f64 / k as f64);
        let n = ((t1 - t0) / SEED_STEP).ceil().max(1.0) as usize;
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            s = rk4(&rhs, t0 + i as f64 * h, &s, h);
        }
        s
    }

    /// The residual blocks of phase p (as the essential walk's).
    fn phase_residual(&self, u: &[f64], p: usize, zmp: &PhaseZmp) -> Vec<[f64; 4]> {
        let k = self.layout.segments(p);
        (0..k)
            .map(|j| {
                let start = if j == 0 { self.start(u, p) } else { state(u, self.layout.node(p, j)) };
                let end = self.segment(p, j, zmp, start);
                let target = if j + 1 < k {
                    state(u, self.layout.node(p, j + 1))
                } else if p + 1 < self.phases.len() {
                    state(u, self.layout.end(p))
                } else {
                    let r = self.phases[p].frame.to_local(self.rest[1]);
                    [r[0], r[1], 0.0, 0.0]
                };
                std::array::from_fn(|i| end[i] - target[i])
            })
            .collect()
    }

    fn residual(&self, u: &[f64]) -> Vec<f64> {
        let zmp = zmp_paths(self.phases, self.layout.corrections(u), self.rest);
        (0..self.phases.len()).flat_map(|p| self.phase_residual(u, p, &zmp[p])).flatten().collect()
    }

    /// The Jacobian's entries: the residual is affine in the unknowns, so differences of any
    /// step are exact to rounding; each column re-evaluates the phases it moves.
    fn jacobian(&self, u: &[f64], r: &[f64]) -> Vec<(usize, usize, f64)> {
        let n_phases = self.phases.len();
        let zmp = zmp_paths(self.phases, self.layout.corrections(u), self.rest);
        let mut entries = Vec::new();
        let mut perturbed = u.to_vec();
        for (p, phase_zmp) in zmp.iter().enumerate() {
            let mut cols: Vec<usize> = (1..self.layout.segments(p))
                .flat_map(|j| {
                    let node = self.layout.node(p, j);
                    node..node + 4
                })
                .collect();
            if p + 1 < n_phases {
                cols.extend(self.layout.end(p)..self.layout.end(p) + 4);
            }
            if p > 0 {
                cols.extend(self.layout.end(p - 1)..self.layout.end(p - 1) + 4);
            }
            cols.extend(corrections_of(self.phases, p).map(|c| self.layout.n_states() + c));
            cols.sort_unstable();
            cols.dedup();
            let row0 = self.layout.row(p, 0);
            for col in cols {
                perturbed[col] += 1e-3;
                let z = if col >= self.layout.n_states() {
                    zmp_paths(self.phases, self.layout.corrections(&perturbed), self.rest)[p]
                } else {
                    *phase_zmp
                };
                let blocks = self.phase_residual(&perturbed, p, &z);
                perturbed[col] = u[col];
                for (i, v) in blocks.iter().flatten().enumerate() {
                    let d = (v - r[row0 + i]) / 1e-3;
                    if d != 0.0 {
                        entries.push((row0 + i, col, d));
                    }
                }
            }
        }
        entries
    }
}

fn state(u: &[f64], i: usize) -> [f64; 4] {
    [u[i], u[i + 1], u[i + 2], u[i + 3]]
}

fn rk4(f: &impl Fn(f64, &[f64; 4]) -> [f64; 4], t: f64, s: &[f64; 4], h: f64) -> [f64; 4] {
    let add = |a: &[f64; 4], b: &[f64; 4], c: f64| std::array::from_fn(|i| a[i] + c * b[i]);
    let k1 = f(t, s);
    let k2 = f(t + 0.5 * h, &add(s, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(s, &k2, 0.5 * h));
    let k4 = f(t + h, &add(s, &k3, h));
    std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The seed: the LIP walk on the same unknowns that ends at rest above the end rest point and
/// minimizes the same objective as the Newton steps (the corrections, and the CoM at each
/// landing away from the midpoint between the feet). The LIP walk's residual is affine, so
/// one least-norm step from zero solves it; a second removes the rounding.
pub(crate) fn lip_seed(
    phases: &[WalkPhaseDef],
    layout: &WalkLayout,
    rest: [[f64; 2]; 2],
    gravity: f64,
    objective: &Objective,
) -> Vec<f64> {
    let lip = LipShooting { phases, layout, rest, gravity };
    let mut u = vec![0.0; layout.n_unknowns()];
    for _ in 0..2 {
        let r = lip.residual(&u);
        let Some(step) =
            LeastNormStep::new(&lip.jacobian(&u, &r), r.len(), objective).and_then(|f| f.step(&r, &u))
        else {
            break;
        };
        for (x, d) in u.iter_mut().zip(step) {
            *x += d;
        }
    }
    u
}
