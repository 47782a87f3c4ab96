//! The physical ranges of the case's numeric keys: what a case may hold
//! before any stage runs. A value outside its range is an input error
//! naming the key, the range and the reason (exit 2 from the CLI,
//! `ValueError` in Python), never a silently meaningless answer such as
//! every mode at 0 Hz for E = 1e-300 Pa.
//!
//! The ranges are wide: they bound what the method's physics and numerics
//! mean, not what a particular aircraft is. docs/case.md lists them (a
//! table generated from [`RANGES`] and checked by a test).
//!
//! Checks that need more than one key (a hinge's interior angle, a sweep's
//! lowest speed against the highest retained mode) sit with the code that
//! has both: [`check_fold`] here, the sweep's Nyquist check in
//! [`crate::aeroelastic`].

use crate::error::{Error, Result};

/// A closed range `[lo, hi]` of one key, with its unit and its reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The key, with `*` for a material or component name.
    pub key: &'static str,
    /// Lowest valid value, inclusive [unit].
    pub lo: f64,
    /// Highest valid value, inclusive [unit].
    pub hi: f64,
    /// The unit, as written in the case file.
    pub unit: &'static str,
    /// Why these bounds.
    pub reason: &'static str,
}

impl Range {
    /// `Ok` if `v` is finite and in `[lo, hi]`; else an input error at
    /// `path` (the key as the user addressed it).
    pub fn check(&self, path: &str, v: f64) -> Result<()> {
        if v.is_finite() && v >= self.lo && v <= self.hi {
            return Ok(());
        }
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        Err(Error::input(
            path,
            format!(
                "must lie in [{}, {}]{unit}, got {} ({})",
                number(self.lo),
                number(self.hi),
                number(v),
                self.reason
            ),
        ))
    }
}

/// A number as a user reads it: plain between 1e-3 and 1e6, else in
/// exponent form (`1e-300`, not 300 zeros).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Air density ρ.
pub const DENSITY: Range = Range {
    key: "flow.density",
    lo: 1e-4,
    hi: 2000.0,
    unit: "kg/m^3",
    reason: "from 80 km altitude to a water tunnel",
};

/// Flow speed U (every speed of a sweep or a state space).
pub const SPEED: Range = Range {
    key: "flow.speeds",
    lo: 1e-2,
    hi: 300.0,
    unit: "m/s",
    reason: "the lattice is incompressible; 300 m/s is Mach 0.9 at sea level",
};

/// Young's modulus E.
pub const YOUNGS_MODULUS: Range = Range {
    key: "materials.*.youngs_modulus",
    lo: 1e5,
    hi: 1e13,
    unit: "Pa",
    reason: "soft elastomers to beyond diamond",
};

/// Material density.
pub const MATERIAL_DENSITY: Range = Range {
    key: "materials.*.density",
    lo: 1.0,
    hi: 1e5,
    unit: "kg/m^3",
    reason: "aerogels to beyond osmium",
};

/// Plate thickness h, relative to the plate's smallest in-plane size.
pub const THICKNESS_RATIO: Range = Range {
    key: "*.thickness / min(chord, span)",
    lo: 1e-6,
    hi: 0.2,
    unit: "",
    reason: "Kirchhoff plate theory: thin plates",
};

/// Hinge torsional stiffness K per attachment point.
pub const HINGE_STIFFNESS: Range = Range {
    key: "*.hinge.stiffness",
    lo: 0.0,
    hi: 1e15,
    unit: "N m/rad",
    reason: "0 is a free hinge (a mechanism); 1e15 is rigid for any plate",
};

/// Modal damping ratio ξ of every system mode.
pub const DAMPING_RATIO: Range = Range {
    key: "modes.damping_ratio",
    lo: 0.0,
    hi: 0.2,
    unit: "",
    reason: "structural damping of wings is 0.5-5 %; 20 % is beyond any built-up structure",
};

/// Largest interior angle between adjacent folded plates is 180° minus
/// this: `|θ_k − θ_{k−1}|` at most this [deg].
pub const KINK: Range = Range {
    key: "*.fold_angle - previous fold_angle",
    lo: -150.0,
    hi: 150.0,
    unit: "deg",
    reason: "adjacent plates folded closer than 30 degrees face each other within a chord; the lattice's panels then interact singularly",
};

/// Angle of attack α of the steady rigid-wing solution (`fw aero`).
pub const ALPHA: Range = Range {
    key: "alpha",
    lo: -30.0,
    hi: 30.0,
    unit: "deg",
    reason: "the lattice is linear, a small-angle theory; far beyond stall it means nothing",
};

/// Every range checked on a case, in the order of docs/case.md.
pub const RANGES: [Range; 9] = [
    DENSITY,
    SPEED,
    YOUNGS_MODULUS,
    MATERIAL_DENSITY,
    THICKNESS_RATIO,
    HINGE_STIFFNESS,
    DAMPING_RATIO,
    KINK,
    ALPHA,
];

/// The fold between component `k − 1` (fold angle `previous` [deg]) and
/// component k (`fold` [deg]): the plates must not fold onto each other
/// ([`KINK`]). `path` names component k's `fold_angle`.
pub fn check_fold(path: &str, previous: f64, fold: f64) -> Result<()> {
    let kink = fold - previous;
    if kink.abs() <= KINK.hi {
        return Ok(());
    }
    Err(Error::input(
        path,
        format!(
            "{} degrees folds the plate within {:.1} degrees of the previous one (at {previous} degrees): at most {} degrees apart ({})",
            number(fold),
            180.0 - kink.abs(),
            KINK.hi,
            KINK.reason
        ),
    ))
}

/// The markdown table of [`RANGES`] (docs/case.md carries it).
pub fn markdown_table() -> String {
    let mut s = String::from("| key | lowest | highest | unit | why |\n|---|---|---|---|---|\n");
    for r in RANGES {
        s.push_str(&format!(
            "| `{}` | {:e} | {:e} | {} | {} |\n",
            r.key,
            r.lo,
            r.hi,
            if r.unit.is_empty() { "-" } else { r.unit },
            r.reason
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_inclusive_and_non_finite_values_fail() {
        assert!(DAMPING_RATIO.check("modes.damping_ratio", 0.2).is_ok());
        assert!(DAMPING_RATIO.check("modes.damping_ratio", 0.0).is_ok());
        for v in [0.2000001, -1e-9, f64::NAN, f64::INFINITY] {
            let e = DAMPING_RATIO.check("modes.damping_ratio", v).unwrap_err();
            assert!(e.to_string().contains("modes.damping_ratio"), "{e}");
        }
    }

    #[test]
    fn folds_onto_the_previous_plate_are_rejected() {
        assert!(check_fold("C.fold_angle", 85.0, -60.0).is_ok());
        let e = check_fold("C.fold_angle", 85.0, -85.0).unwrap_err();
        assert!(e.to_string().contains("within 10.0 degrees"), "{e}");
    }
}
