//! The nonlinear hinge law of a case file (`components[k].hinge.nonlinearity`),
//! used only by the time march ([`crate::timedomain`]); the eigen-sweep and
//! the modes see the linear hinge of stiffness K (`hinge.stiffness`).
//!
//! Each attachment point's spring moment M [N m] against its relative
//! rotation θ [rad] (outboard − inboard about the hinge line), with
//! φ = θ − θ_p measured from the preload angle θ_p (`preload_deg`, default 0:
//! the law's origin, i.e. the centre of a freeplay zone, sits at θ = θ_p):
//!
//! | `kind` | keys | M(θ) |
//! |---|---|---|
//! | `"freeplay"` | `gap_deg` = δ ≥ 0 (total width) | 0 for \|φ\| ≤ δ/2, K (φ ∓ δ/2) beyond |
//! | `"cubic"` | `k3` [N m/rad³] (finite; < 0 softening) | K φ + k3 φ³ |
//! | `"bilinear"` | `breakpoint_deg` = β ≥ 0, `inner_stiffness` = K₁ ≥ 0 [N m/rad] | K₁ φ for \|φ\| ≤ β, ±K₁β + K (φ ∓ β) beyond |
//!
//! Freeplay is the bilinear law with K₁ = 0 and β = δ/2. Angles are in
//! degrees in the file and radians inside ([`HingeNonlinearity::law`]).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A nonlinear hinge law as written in the case file (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum HingeNonlinearity {
    /// A dead zone of total width `gap_deg` around the preload angle.
    Freeplay {
        /// Total freeplay width δ [deg].
        gap_deg: f64,
        /// Preload angle θ_p [deg]: the centre of the freeplay zone.
        #[serde(default)]
        preload_deg: f64,
    },
    /// A cubic spring M = K φ + k3 φ³.
    Cubic {
        /// Cubic coefficient k3 [N m/rad³].
        k3: f64,
        /// Preload angle θ_p [deg]: the spring's neutral angle.
        #[serde(default)]
        preload_deg: f64,
    },
    /// Stiffness K₁ within ±β of the preload angle, K beyond.
    Bilinear {
        /// Breakpoint β [deg].
        breakpoint_deg: f64,
        /// Inner stiffness K₁ [N m/rad].
        inner_stiffness: f64,
        /// Preload angle θ_p [deg]: the centre of the inner zone.
        #[serde(default)]
        preload_deg: f64,
    },
}

/// A hinge law in radians: what the time march evaluates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HingeLaw {
    /// Bilinear (freeplay when `inner_stiffness` = 0): inner stiffness K₁
    /// [N m/rad] within ±`breakpoint` [rad] of `preload` [rad], K beyond.
    Bilinear {
        /// β [rad].
        breakpoint: f64,
        /// K₁ [N m/rad].
        inner_stiffness: f64,
        /// θ_p [rad].
        preload: f64,
    },
    /// M = K φ + k3 φ³, φ = θ − `preload` [rad].
    Cubic {
        /// k3 [N m/rad³].
        k3: f64,
        /// θ_p [rad].
        preload: f64,
    },
}

impl HingeNonlinearity {
    /// The law in radians.
    pub fn law(&self) -> HingeLaw {
        match *self {
            HingeNonlinearity::Freeplay {
                gap_deg,
                preload_deg,
            } => HingeLaw::Bilinear {
                breakpoint: 0.5 * gap_deg.to_radians(),
                inner_stiffness: 0.0,
                preload: preload_deg.to_radians(),
            },
            HingeNonlinearity::Cubic { k3, preload_deg } => HingeLaw::Cubic {
                k3,
                preload: preload_deg.to_radians(),
            },
            HingeNonlinearity::Bilinear {
                breakpoint_deg,
                inner_stiffness,
                preload_deg,
            } => HingeLaw::Bilinear {
                breakpoint: breakpoint_deg.to_radians(),
                inner_stiffness,
                preload: preload_deg.to_radians(),
            },
        }
    }

    /// Check the values; `path` is the key of the table
    /// (`components[1].hinge.nonlinearity`).
    pub fn validate(&self, path: &str) -> Result<()> {
        let key = |k: &str| format!("{path}.{k}");
        let non_negative = |k: &str, v: f64, unit: &str| -> Result<()> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::input(
                    key(k),
                    format!("must be non-negative and finite, got {v} {unit}"),
                ))
            }
        };
        let preload = match *self {
            HingeNonlinearity::Freeplay {
                gap_deg,
                preload_deg,
            } => {
                non_negative("gap_deg", gap_deg, "deg")?;
                if gap_deg >= 90.0 {
                    return Err(Error::input(
                        key("gap_deg"),
                        format!(
                            "a gap of {gap_deg} deg is beyond the small-rotation hinge model (< 90)"
                        ),
                    ));
                }
                preload_deg
            }
            HingeNonlinearity::Cubic { k3, preload_deg } => {
                if !k3.is_finite() {
                    return Err(Error::input(key("k3"), format!("must be finite, got {k3}")));
                }
                preload_deg
            }
            HingeNonlinearity::Bilinear {
                breakpoint_deg,
                inner_stiffness,
                preload_deg,
            } => {
                non_negative("breakpoint_deg", breakpoint_deg, "deg")?;
                non_negative("inner_stiffness", inner_stiffness, "N m/rad")?;
                preload_deg
            }
        };
        if !(preload_deg_ok(preload)) {
            return Err(Error::input(
                key("preload_deg"),
                format!("must lie strictly between -90 and 90 degrees, got {preload}"),
            ));
        }
        Ok(())
    }
}

fn preload_deg_ok(v: f64) -> bool {
    v.is_finite() && v.abs() < 90.0
}

impl HingeLaw {
    /// The spring moment M(θ) [N m] at relative rotation `theta` [rad] for
    /// the reference stiffness `stiffness` = K [N m/rad] (module doc).
    pub fn moment(&self, stiffness: f64, theta: f64) -> f64 {
        match *self {
            HingeLaw::Bilinear {
                breakpoint,
                inner_stiffness,
                preload,
            } => {
                let phi = theta - preload;
                if phi.abs() <= breakpoint {
                    inner_stiffness * phi
                } else {
                    let s = phi.signum();
                    s * inner_stiffness * breakpoint + stiffness * (phi - s * breakpoint)
                }
            }
            HingeLaw::Cubic { k3, preload } => {
                let phi = theta - preload;
                stiffness * phi + k3 * phi * phi * phi
            }
        }
    }
}

impl HingeLaw {
    /// The tangent stiffness dM/dθ [N m/rad] at `theta` [rad] (the inner
    /// value at a bilinear breakpoint).
    pub fn tangent(&self, stiffness: f64, theta: f64) -> f64 {
        match *self {
            HingeLaw::Bilinear {
                breakpoint,
                inner_stiffness,
                preload,
            } => {
                if (theta - preload).abs() <= breakpoint {
                    inner_stiffness
                } else {
                    stiffness
                }
            }
            HingeLaw::Cubic { k3, preload } => {
                let phi = theta - preload;
                stiffness + 3.0 * k3 * phi * phi
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn freeplay_is_bilinear_with_no_inner_stiffness() {
        let f = HingeNonlinearity::Freeplay {
            gap_deg: 1.0,
            preload_deg: 0.0,
        }
        .law();
        let half = 0.5f64.to_radians();
        assert_eq!(f.moment(2.0, 0.9 * half), 0.0);
        assert_eq!(f.moment(2.0, -0.9 * half), 0.0);
        let t = 3.0 * half;
        assert!((f.moment(2.0, t) - 2.0 * (t - half)).abs() < 1e-15);
        assert!((f.moment(2.0, -t) + 2.0 * (t - half)).abs() < 1e-15);
    }

    #[test]
    fn laws_are_continuous_and_odd_about_the_preload() {
        let laws = [
            HingeNonlinearity::Bilinear {
                breakpoint_deg: 2.0,
                inner_stiffness: 0.05,
                preload_deg: 0.7,
            },
            HingeNonlinearity::Cubic {
                k3: 40.0,
                preload_deg: -0.3,
            },
        ];
        for n in laws {
            let law = n.law();
            let p = match law {
                HingeLaw::Bilinear { preload, .. } | HingeLaw::Cubic { preload, .. } => preload,
            };
            let k = 0.18;
            let b = 2.0f64.to_radians();
            for d in [0.01, b, 1.5 * b] {
                let (a, c) = (law.moment(k, p + d), law.moment(k, p - d));
                assert!((a + c).abs() < 1e-14, "{n:?} odd at {d}");
                let (l, r) = (law.moment(k, p + d - 1e-9), law.moment(k, p + d + 1e-9));
                assert!((l - r).abs() < 1e-8, "{n:?} continuous at {d}");
            }
        }
    }

    #[test]
    fn validation_names_the_key() {
        let e = HingeNonlinearity::Freeplay {
            gap_deg: -0.5,
            preload_deg: 0.0,
        }
        .validate("components[1].hinge.nonlinearity")
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("components[1].hinge.nonlinearity.gap_deg:"),
            "{e}"
        );
        let e = HingeNonlinearity::Cubic {
            k3: f64::NAN,
            preload_deg: 0.0,
        }
        .validate("p")
        .unwrap_err();
        assert!(e.to_string().starts_with("p.k3:"), "{e}");
        let e = HingeNonlinearity::Bilinear {
            breakpoint_deg: 1.0,
            inner_stiffness: 0.0,
            preload_deg: 95.0,
        }
        .validate("p")
        .unwrap_err();
        assert!(e.to_string().starts_with("p.preload_deg:"), "{e}");
    }
}

#[cfg(test)]
mod case_tests {
    use super::HingeNonlinearity;
    use crate::case::Case;

    fn with(value: &str) -> crate::Result<Case> {
        Case::duke().with_overrides(&[("B.hinge.nonlinearity".into(), value.into())])
    }

    #[test]
    fn a_law_round_trips_through_the_case_file() {
        let c = with("{kind=\"bilinear\",breakpoint_deg=1.0,inner_stiffness=0.05,preload_deg=0.2}")
            .unwrap();
        let h = c.components[1].hinge.as_ref().unwrap();
        assert!(matches!(
            h.nonlinearity,
            Some(HingeNonlinearity::Bilinear { preload_deg, .. }) if preload_deg == 0.2
        ));
        assert_eq!(Case::from_toml_str(&c.to_toml()).unwrap(), c);
        assert!(
            Case::duke().components[1]
                .hinge
                .as_ref()
                .unwrap()
                .nonlinearity
                .is_none()
        );
    }

    #[test]
    fn bad_laws_name_their_key() {
        for (v, key) in [
            (
                "{kind=\"cubic\",k3=1.0,gap_deg=2.0}",
                "components[1].hinge.nonlinearity",
            ),
            ("{kind=\"spring\"}", "components[1].hinge.nonlinearity"),
            ("{kind=\"freeplay\"}", "components[1].hinge.nonlinearity"),
            (
                "{kind=\"bilinear\",breakpoint_deg=1.0,inner_stiffness=-1.0}",
                "components[1].hinge.nonlinearity.inner_stiffness",
            ),
        ] {
            let e = with(v).unwrap_err();
            assert!(e.is_input() && e.to_string().starts_with(key), "{v}: {e}");
        }
    }
}
