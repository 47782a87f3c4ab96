//! Sensor and disturbance specifications as the interfaces spell them.
//!
//! Sensors: `COMPONENT.PLACE` with PLACE one of `tip_te`, `tip_le`,
//! `tip_mid` (trailing edge, leading edge, mid-chord of the outboard
//! edge), `root_te`, `root_le`; or `COMPONENT@ZETA,ETA`, a point (ζ, η)
//! [m] of the component's own frame (ζ aft from the inboard leading edge,
//! η outboard along its span). The paper's laser vibrometer watched the
//! inboard wing's tip trailing edge, `B.tip_te` on the duke case.
//!
//! Disturbances: `impulse:SENSOR=I` (an impulse I [N s] normal to the plate
//! at a sensor point), `nu:K=V` (initial displacement of system mode K,
//! 1-based [√kg m]), `nudot:K=V` (initial modal velocity [√kg m/s]).

use crate::error::{Error, Result};

/// Where on a component a sensor sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Location {
    /// Outboard-edge trailing-edge corner.
    TipTrailingEdge,
    /// Outboard-edge leading-edge corner.
    TipLeadingEdge,
    /// Outboard edge, mid-chord.
    TipMidChord,
    /// Inboard-edge trailing-edge corner.
    RootTrailingEdge,
    /// Inboard-edge leading-edge corner.
    RootLeadingEdge,
    /// A point (ζ, η) of the component frame [m].
    Point([f64; 2]),
}

/// A sensor: a component by name and a place on it.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// The spelling it was given in (its output name).
    pub name: String,
    /// Component name.
    pub component: String,
    /// Place on the component.
    pub location: Location,
}

impl SensorSpec {
    /// Parse `COMPONENT.PLACE` or `COMPONENT@ZETA,ETA`; errors name `key`.
    pub fn parse(key: &str, text: &str) -> Result<SensorSpec> {
        let text = text.trim();
        let bad = |why: String| Error::input(key, format!("{text:?}: {why}"));
        if let Some((comp, at)) = text.split_once('@') {
            let v: Vec<&str> = at.split(',').collect();
            if v.len() != 2 {
                return Err(bad("expected COMPONENT@ZETA,ETA".into()));
            }
            let mut p = [0.0; 2];
            for (k, s) in v.iter().enumerate() {
                p[k] = s
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(format!("{s:?} is not a finite number")))?;
            }
            return Ok(SensorSpec {
                name: text.to_string(),
                component: comp.trim().to_string(),
                location: Location::Point(p),
            });
        }
        let Some((comp, place)) = text.rsplit_once('.') else {
            return Err(bad(
                "expected COMPONENT.PLACE (tip_te, tip_le, tip_mid, root_te, root_le) or COMPONENT@ZETA,ETA"
                    .into(),
            ));
        };
        let location = match place {
            "tip_te" => Location::TipTrailingEdge,
            "tip_le" => Location::TipLeadingEdge,
            "tip_mid" => Location::TipMidChord,
            "root_te" => Location::RootTrailingEdge,
            "root_le" => Location::RootLeadingEdge,
            other => {
                return Err(bad(format!(
                    "unknown place {other:?} (expected one of: tip_te, tip_le, tip_mid, root_te, root_le)"
                )));
            }
        };
        Ok(SensorSpec {
            name: text.to_string(),
            component: comp.to_string(),
            location,
        })
    }
}

/// A disturbance before its sensor is resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum DisturbanceSpec {
    /// An impulse [N s] at a sensor point.
    Impulse {
        /// The point.
        sensor: SensorSpec,
        /// I [N s].
        impulse: f64,
    },
    /// Initial ν of a system mode (0-based inside).
    ModalDisplacement {
        /// Mode (0-based).
        mode: usize,
        /// ν [√kg m].
        value: f64,
    },
    /// Initial ν̇ of a system mode (0-based inside).
    ModalVelocity {
        /// Mode (0-based).
        mode: usize,
        /// ν̇ [√kg m/s].
        value: f64,
    },
}

impl DisturbanceSpec {
    /// Parse `impulse:SENSOR=I`, `nu:K=V` or `nudot:K=V`; errors name `key`.
    pub fn parse(key: &str, text: &str) -> Result<DisturbanceSpec> {
        let bad = |why: &str| Error::input(key, format!("{text:?}: {why}"));
        let (kind, rest) = text
            .split_once(':')
            .ok_or_else(|| bad("expected impulse:SENSOR=I, nu:K=V or nudot:K=V"))?;
        let (target, value) = rest
            .rsplit_once('=')
            .ok_or_else(|| bad("expected TARGET=VALUE after the kind"))?;
        let value: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad("the value is not a finite number"))?;
        let mode = || -> Result<usize> {
            target
                .trim()
                .parse::<usize>()
                .ok()
                .filter(|&k| k >= 1)
                .map(|k| k - 1)
                .ok_or_else(|| bad("the system mode must be an integer ≥ 1"))
        };
        match kind.trim() {
            "impulse" => Ok(DisturbanceSpec::Impulse {
                sensor: SensorSpec::parse(key, target)?,
                impulse: value,
            }),
            "nu" => Ok(DisturbanceSpec::ModalDisplacement {
                mode: mode()?,
                value,
            }),
            "nudot" => Ok(DisturbanceSpec::ModalVelocity {
                mode: mode()?,
                value,
            }),
            other => Err(bad(&format!(
                "unknown disturbance {other:?} (expected one of: impulse, nu, nudot)"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensors_and_disturbances_parse() {
        let s = SensorSpec::parse("--sensor", "B.tip_te").unwrap();
        assert_eq!(s.component, "B");
        assert_eq!(s.location, Location::TipTrailingEdge);
        let p = SensorSpec::parse("--sensor", "C@0.05, 0.1").unwrap();
        assert_eq!(p.location, Location::Point([0.05, 0.1]));
        let d = DisturbanceSpec::parse("--disturb", "impulse:B.tip_te=1e-3").unwrap();
        assert!(matches!(d, DisturbanceSpec::Impulse { impulse, .. } if impulse == 1e-3));
        let d = DisturbanceSpec::parse("--disturb", "nudot:2=0.5").unwrap();
        assert_eq!(
            d,
            DisturbanceSpec::ModalVelocity {
                mode: 1,
                value: 0.5
            }
        );
    }

    #[test]
    fn bad_specs_name_the_key() {
        for t in ["B.tip", "B", "C@1", "C@a,b"] {
            let e = SensorSpec::parse("--sensor", t).unwrap_err();
            assert!(
                e.is_input() && e.to_string().starts_with("--sensor:"),
                "{e}"
            );
        }
        for t in [
            "kick:B.tip_te=1",
            "nu:0=1",
            "nu:1=nan",
            "impulse:B.tip_te",
            "nu",
        ] {
            let e = DisturbanceSpec::parse("--disturb", t).unwrap_err();
            assert!(
                e.is_input() && e.to_string().starts_with("--disturb:"),
                "{e}"
            );
        }
    }
}
