//! The one error type of fw-core.
//!
//! Bad input is [`Error::Input`], carrying the key path of the offending
//! value (`components[1].hinge.points[2]`) and the reason; numerical failure
//! (no convergence, a singular system) has variants of its own so callers can
//! tell "fix your case" from "the solver gave up". An error never prints when
//! it is built.

/// Result with the fw-core [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in fw-core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input: unknown or missing key, wrong type, non-physical value.
    #[error("{path}: {reason}")]
    Input {
        /// Key path of the offending value, e.g. `components[1].thickness`.
        path: String,
        /// Why it is rejected.
        reason: String,
    },
    /// An iterative solver stopped before meeting its tolerance.
    #[error("{what} did not converge after {iterations} iterations")]
    NoConvergence {
        /// Which solver, e.g. "shift-invert Lanczos (component B)".
        what: String,
        /// Iterations (or Krylov vectors) spent.
        iterations: usize,
    },
    /// A matrix that must be non-singular (or definite) is not.
    #[error("singular system: {what}")]
    Singular {
        /// Which matrix, and where it failed.
        what: String,
    },
    /// The time march blew up: a non-finite state, or a response beyond the
    /// small-motion model's range, at simulated time `time`.
    #[error("the time march diverged at t = {time:.6} s: {what}")]
    Diverged {
        /// Simulated time of the first offending step [s].
        time: f64,
        /// What exceeded which limit.
        what: String,
    },
    /// A calibration (`fw calibrate`) whose every start failed to converge:
    /// carries the best point found, never reported as a result.
    #[error("calibration did not converge ({reason}); best point found: {} (cost {cost:.6e})", best.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", "))]
    CalibrationNoConvergence {
        /// Why the best start stopped.
        reason: String,
        /// The best point found: (key path, value).
        best: Vec<(String, f64)>,
        /// Its cost, ½ Σ ln²(f / f̂).
        cost: f64,
    },
    /// Any other numerical failure (non-finite result, eigen-solver failure).
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed.
        what: String,
    },
}

impl Error {
    /// Build an [`Error::Input`].
    pub fn input(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// True for bad-input errors (exit code 2 / `ValueError` at the interfaces).
    pub fn is_input(&self) -> bool {
        matches!(self, Error::Input { .. })
    }
}
