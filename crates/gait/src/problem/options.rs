//! The choices of a gait problem besides its steps: the reduced model, the phase variable,
//! the exchange, how periodicity is imposed, the solver, the contact and what to enforce.

/// Which reduced model generates the CoM motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum ReducedModel {
    /// The essential model (exact ZMP on the complete model).
    #[default]
    Essential,
    /// The 3D LIP (the CoM from eqs. 19-20), replayed on the complete model.
    Lip,
}

impl ReducedModel {
    /// `"essential"` or `"lip"` (the names `summary.json` uses).
    pub fn name(self) -> &'static str {
        match self {
            ReducedModel::Essential => "essential",
            ReducedModel::Lip => "lip",
        }
    }
}

/// The abscissa of the desired trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum Phase {
    /// Time: theta = (x, y, t), eq. (36); each step lasts its duration.
    #[default]
    Time,
    /// The CoM x (virtual constraints): theta = (x, y), eq. (35); the periodic search fixes
    /// the step duration to the step's duration.
    Com,
}

impl Phase {
    /// `"time"` or `"com"` (the names `summary.json` uses).
    pub fn name(self) -> &'static str {
        match self {
            Phase::Time => "time",
            Phase::Com => "com",
        }
    }
}

/// What happens when the swing foot lands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ImpactModel {
    /// The exchange keeps the velocities: the swing foot must land with zero velocity
    /// (cycloidal steps).
    #[default]
    KeepVelocities,
    /// The rigid impact map of a flat foot (eq. 4).
    Rigid,
}

/// How a periodic orbit is defined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum SymmetryMethod {
    /// One step and its mirror image (approximate when the URDF is not exactly symmetric).
    Mirror,
    /// The mirror search, then a two-step search on the real left and right models from it:
    /// the exact periodic gait.
    #[default]
    MirrorThenTwoStep,
    /// Two steps on the real left and right models (required for two different steps).
    TwoStep,
}

/// How the orbit was found (what [`crate::PeriodicReport::method`] reports).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchMethod {
    /// One step and its mirror image.
    Mirror,
    /// Two steps on the real left and right models.
    TwoStep,
    /// The mirror search, refined by the two-step search.
    MirrorThenTwoStep,
    /// The 3D LIP's closed form (no search).
    LipClosedForm,
}

impl SearchMethod {
    /// `"mirror"`, `"two-step"`, `"mirror + two-step"` or `"lip closed form"` (the names
    /// `summary.json` uses).
    pub fn name(self) -> &'static str {
        match self {
            SearchMethod::Mirror => "mirror",
            SearchMethod::TwoStep => "two-step",
            SearchMethod::MirrorThenTwoStep => "mirror + two-step",
            SearchMethod::LipClosedForm => "lip closed form",
        }
    }
}

/// Settings of the periodic search and the integration.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(deny_unknown_fields, default))]
pub struct SolverOptions {
    /// Relative tolerance of the ODE integrator.
    pub rtol: f64,
    /// Absolute tolerance of the ODE integrator.
    pub atol: f64,
    /// Periodicity residual to reach (max norm).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Shooting segments per step.
    pub segments: usize,
    /// How periodicity is imposed.
    pub symmetry: SymmetryMethod,
    /// Wall-clock budget of the periodic search, continuation included \[s\]: a search
    /// that has not converged by then fails, saying so.
    pub time_budget: f64,
}

impl Default for SolverOptions {
    /// Tolerances 1e-11 / 1e-12 (integrator), residual 1e-10, 30 iterations, 4 segments per
    /// step, the mirror search refined by the two-step one, a 10 s budget.
    fn default() -> Self {
        SolverOptions {
            rtol: 1e-11,
            atol: 1e-12,
            tolerance: 1e-10,
            max_iterations: 30,
            segments: 4,
            symmetry: SymmetryMethod::default(),
            time_budget: 10.0,
        }
    }
}

impl SolverOptions {
    /// The defaults of a walk ([`super::WalkProblem`]): integrator tolerances 1e-9 / 1e-10 and
    /// a residual of 1e-8 (m, m/s: continuity at every node, rest at the end); the rest as
    /// [`SolverOptions::default`] (`segments`: per single support; `symmetry` unused). The
    /// ZMP's exactness does not depend on them: the essential model puts it on the desired
    /// point at every evaluation.
    #[must_use]
    pub fn walk() -> SolverOptions {
        SolverOptions { rtol: 1e-9, atol: 1e-10, tolerance: 1e-8, ..SolverOptions::default() }
    }
}

/// The contact between a sole and the ground.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// The support polygon of a sole in the LEFT sole frame (x forward, y left) \[m\],
    /// counter-clockwise; the right sole uses its mirror image.
    pub sole_polygon: Vec<[f64; 2]>,
    /// Margin the ZMP must keep from the polygon's edges \[m\].
    pub zmp_margin: f64,
    /// Friction coefficient between sole and ground.
    pub friction: f64,
}

impl Default for Contact {
    /// ROMEO's sole (from its force-sensor frames: x from -0.04 to 0.13 m, y +-0.0337 m
    /// around the sole origin), no margin, the paper's mu = 0.7.
    fn default() -> Self {
        Contact {
            sole_polygon: vec![[-0.04, -0.0337], [0.13, -0.0337], [0.13, 0.0337], [-0.04, 0.0337]],
            zmp_margin: 0.0,
            friction: 0.7,
        }
    }
}

/// How the gait is sampled for output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// Sample period \[s\].
    pub period: f64,
    /// Number of steps.
    pub steps: usize,
}

impl Default for Sampling {
    /// 1 ms, four steps.
    fn default() -> Self {
        Sampling { period: 1e-3, steps: 4 }
    }
}

/// Feasibility violations that make the run fail (all are reported anyway).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(deny_unknown_fields, default))]
pub struct Enforce {
    /// ZMP outside the sole polygon (with its margin).
    pub zmp_outside: bool,
    /// Fz <= 0 or |F_tan| > mu Fz, or an unphysical impulse.
    pub contact: bool,
    /// Joint outside its URDF position limits.
    pub joint_limits: bool,
    /// Torque above its URDF effort limit.
    pub torque_limits: bool,
}

macro_rules! display_by_name {
    ($($t:ty),*) => {$(
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    )*};
}
display_by_name!(ReducedModel, Phase, SearchMethod);
