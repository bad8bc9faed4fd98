//! Which kinematic passes have filled a [`Data`](crate::Data) for the current joint state, so
//! that an algorithm reading their results can check it runs after them.
//!
//! Some algorithms read what a pass left in `Data` instead of recomputing it (e.g.
//! [`frame_velocity`](crate::frame_velocity) reads the body twists of
//! [`forward_kinematics_velocity`](crate::forward_kinematics_velocity)). Calling one too early,
//! or after a pass for another `q`, silently returns numbers of another configuration; debug
//! builds catch it: every pass records what it computed for which `q` and `qd`, and every
//! reader asserts its pass ran. Release builds track nothing (the tracker is compiled out).
//!
//! The free-flyer root state `data.root` is the caller's and is not tracked.

/// A set of the results a pass leaves in `Data`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Passes(u8);

impl Passes {
    /// Body poses in the world, `data.o_m_i` ([`crate::forward_kinematics`]).
    pub const POSES: Passes = Passes(1);
    /// Body twists, `data.v` ([`crate::forward_kinematics_velocity`], or RNEA's forward pass).
    pub const TWISTS: Passes = Passes(2);
    /// Body accelerations, `data.a` ([`crate::forward_kinematics_acceleration`] or
    /// [`crate::forward_kinematics_drift`]).
    pub const ACCELERATIONS: Passes = Passes(4);

    pub const fn union(self, other: Passes) -> Passes {
        Passes(self.0 | other.0)
    }

    /// The pass that computes the first result of `self` missing from `done`, if any.
    #[cfg(debug_assertions)]
    fn first_missing(self, done: Passes) -> Option<&'static str> {
        let missing = self.0 & !done.0;
        [
            (Passes::POSES, "forward_kinematics"),
            (Passes::TWISTS, "forward_kinematics_velocity"),
            (Passes::ACCELERATIONS, "forward_kinematics_acceleration (or forward_kinematics_drift)"),
        ]
        .into_iter()
        .find(|(p, _)| missing & p.0 != 0)
        .map(|(_, name)| name)
    }
}

/// The joint state the results in `Data` are for, and which results are there (debug builds).
#[cfg(debug_assertions)]
#[derive(Clone, Debug)]
pub(crate) struct PassTracker {
    q: Vec<f64>,
    qd: Vec<f64>,
    done: Passes,
}

#[cfg(debug_assertions)]
impl PassTracker {
    pub fn new(nq: usize) -> PassTracker {
        PassTracker { q: vec![f64::NAN; nq], qd: vec![f64::NAN; nq], done: Passes::default() }
    }

    /// A pass starts at `q` (and `qd`, for passes that compute twists): results for another
    /// joint state are dropped. The same state is the same bits (a NaN is the same NaN).
    pub fn start(&mut self, q: &[f64], qd: Option<&[f64]>) {
        if !same_bits(&self.q, q) {
            self.q.copy_from_slice(q);
            self.done = Passes::default();
        }
        if let Some(qd) = qd {
            // Twists and accelerations depend on qd; the poses do not.
            self.start_rates(qd);
        }
    }

    /// A pass of rates `qd` starts at the current poses: twists and accelerations for other
    /// rates are dropped.
    pub fn start_rates(&mut self, qd: &[f64]) {
        if !same_bits(&self.qd, qd) {
            self.qd.copy_from_slice(qd);
            self.done = Passes(self.done.0 & Passes::POSES.0);
        }
    }

    pub fn finish(&mut self, computed: Passes) {
        self.done = self.done.union(computed);
    }

    /// Panics, naming the missing pass, unless every result in `needed` is there.
    pub fn require(&self, needed: Passes, reader: &str) {
        if let Some(pass) = needed.first_missing(self.done) {
            panic!("{reader} needs {pass} first (for the current q and qd)");
        }
    }
}

/// Bitwise equality. The slice comparison first: it runs the standard library's optimized
/// code even in a debug build, where this check runs at every pass; the element loop only
/// decides what `==` cannot (NaNs), and stops at the first difference.
#[cfg(debug_assertions)]
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a == b || (a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()))
}
