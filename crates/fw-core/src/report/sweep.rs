//! Sweep and study results: the roots of every branch on the speed grid,
//! flutter crossings, divergence and the critical point (the JSON of
//! `fw sweep` and `fw study`, docs/json.md).

use serde::{Deserialize, Serialize};

use crate::aeroelastic::{Method, Solver};

use super::StructureReport;

/// Direction of a damping zero crossing of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CrossingKind {
    /// Re λ from negative to positive with increasing speed (flutter onset).
    Onset,
    /// Re λ from positive to negative (the end of a hump mode).
    Offset,
}

crate::keyword::keyword_enum!(CrossingKind, "kind", { Onset => "onset", Offset => "offset" });

/// The kind of the lowest instability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InstabilityKind {
    /// A complex pair crossing into the right half plane.
    Flutter,
    /// A real root crossing into the right half plane (static divergence).
    Divergence,
    /// Already unstable at the first speed of the sweep: the instability
    /// lies at or below it, and no crossing above it is the critical one.
    UnstableBelowRange,
}

crate::keyword::keyword_enum!(InstabilityKind, "kind", {
    Flutter => "flutter",
    Divergence => "divergence",
    UnstableBelowRange => "unstable_below_range",
});

/// One tracked branch on the sweep grid.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Branch {
    /// The structural (system) mode it starts from, 0-based.
    pub mode: usize,
    /// Re λ per speed [1/s].
    pub damping: Vec<f64>,
    /// Im λ / 2π per speed [Hz].
    pub frequency_hz: Vec<f64>,
    /// p-k only: Nastran's damping g = 2 Re p / Im p per speed [-]
    /// (`None` for a real root).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub g: Option<Vec<Option<f64>>>,
    /// p-k only: the converged reduced frequency k = ω c_ref / (2U) per
    /// speed [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduced_frequency: Option<Vec<f64>>,
}

/// The settings of a p-k sweep, echoed in its result.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PkReport {
    /// The listed reduced frequencies (MKAERO1) the GAFs are computed at;
    /// the steady k = 0 is an extra node.
    pub reduced_frequencies: Vec<f64>,
    /// c_ref of k = ω c_ref / (2U) [m] (the reference semichord is half).
    pub reference_chord: f64,
    /// Relative convergence tolerance of the k iteration [-].
    pub tolerance: f64,
    /// Interpolation of Q in k between the nodes (`"linear"`).
    pub interpolation: String,
}

/// A zero crossing of a branch's damping.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FlutterPoint {
    /// Refined speed [m/s].
    pub speed: f64,
    /// Frequency at that speed [Hz].
    pub frequency_hz: f64,
    /// Branch index.
    pub branch: usize,
    /// Onset (− → +) or offset (+ → −).
    pub kind: CrossingKind,
    /// Estimated distance [m/s] of `speed` from the crossing of the
    /// tracked root, |Re λ / (∂ Re λ/∂U)| at `speed` (fast path; 0 on the
    /// full path, whose bracket is below the speed tolerance).
    pub error_estimate: f64,
}

/// A divergence (real root crossing into instability).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Divergence {
    /// Refined speed [m/s] (bisection to the speed tolerance), or the first
    /// speed of the sweep when already divergent there (`below_range`).
    pub speed: f64,
    /// Estimated distance [m/s] of `speed` from the divergence speed: 0
    /// once bisected (the bracket is below the speed tolerance); unknown
    /// (and not reported) when `below_range`.
    pub error_estimate: f64,
    /// Divergent already at the first speed: the divergence speed is at or
    /// below `speed`, not at it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub below_range: bool,
}

/// The lowest instability.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Critical {
    /// Speed [m/s].
    pub speed: f64,
    /// Frequency [Hz] (0 for divergence).
    pub frequency_hz: f64,
    /// Flutter, divergence, or unstable below the sweep range.
    pub kind: InstabilityKind,
    /// The branches (0-based) unstable at the first speed
    /// (`UnstableBelowRange` only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub branches: Vec<usize>,
    /// When the critical point belongs to roots that no branch follows:
    /// how many roots of the coupled map lie outside the unit circle there
    /// (the fast path's argument-principle count, the dense path's roots);
    /// 0, and omitted, otherwise.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub untracked: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Result of a sweep (the JSON of `fw sweep`, docs/json.md).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepResult {
    /// The speed grid [m/s].
    pub speeds: Vec<f64>,
    /// One branch per structural mode.
    pub branches: Vec<Branch>,
    /// Every damping zero crossing, by speed.
    pub flutter: Vec<FlutterPoint>,
    /// The divergence speed, if any within the range.
    pub divergence: Option<Divergence>,
    /// The lowest instability, if any.
    pub critical: Option<Critical>,
    /// Extra speeds evaluated for tracking and refinement.
    pub evaluations: usize,
    /// The solver that produced it (`fast` for the p-k method, whose GAFs
    /// come from the fast path's transfer function).
    pub solver: Solver,
    /// The flutter method (omitted for the default eigen-sweep).
    #[serde(default, skip_serializing_if = "Method::is_eigen")]
    pub method: Method,
    /// The p-k settings (p-k sweeps only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pk: Option<PkReport>,
    /// Order of the aerodynamic model: the lattice states (wing + wake
    /// elements), all of them on both paths.
    pub aero_order: usize,
    /// The structural formulation of the case swept (set by the pipeline
    /// runs of a case; absent for a sweep of a bare model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structure: Option<StructureReport>,
}

/// Critical flutter (and divergence) against one parameter: the JSON of
/// `fw study` (docs/json.md).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FlutterStudy {
    /// The varied key path (`B.hinge.stiffness`, `C.fold_angle`, …).
    pub parameter: String,
    /// Its values (case units: N m/rad, deg, …).
    pub values: Vec<f64>,
    /// The lowest instability per value (None: stable over the speeds).
    pub critical: Vec<Option<Critical>>,
    /// The divergence per value.
    pub divergence: Vec<Option<Divergence>>,
    /// Every flutter crossing per value (onsets and offsets, hump modes).
    pub flutter: Vec<Vec<FlutterPoint>>,
    /// The structural formulation of the base case.
    pub structure: StructureReport,
}
