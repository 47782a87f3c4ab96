//! The measured-data file (TOML, docs/calibration.md): configurations,
//! each with its case overrides, its measured natural frequencies [Hz] and
//! optional pairing hints.
//!
//! ```toml
//! title = "Duke folding wing, vibration test"
//! source = "Tang & Dowell 2008, Table 1, test columns"
//! [[configurations]]
//! name = "theta_c_0"
//! set = { "C.fold_angle" = 0.0 }          # overrides, key paths as --set
//! frequencies_hz = [4.75, 16.0, 32.5]     # measured, > 0
//! model_modes = [1, 2, 0]                 # optional: 1-based model mode per measured mode, 0 = pair freely
//! ```
//!
//! Every failure is an [`Error::Input`] naming the key path
//! (`configurations[1].frequencies_hz[2]`) and the reason.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A set of measured configurations (one vibration test campaign).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredData {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// Where the data come from (cited in the calibrated case's labels).
    #[serde(default)]
    pub source: String,
    /// The configurations, at least one.
    pub configurations: Vec<MeasuredConfiguration>,
}

/// One tested configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredConfiguration {
    /// Unique name, used to select configurations (`--use`).
    pub name: String,
    /// Case overrides of this configuration, key paths as `--set`
    /// (`"C.fold_angle" = 30.0`), applied on top of the case.
    #[serde(default)]
    pub set: toml::Table,
    /// Measured natural frequencies [Hz].
    pub frequencies_hz: Vec<f64>,
    /// Pairing hints: for each measured mode the 1-based index of the model
    /// mode (ascending frequency) it is, or 0 to let the assignment choose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_modes: Option<Vec<usize>>,
}

impl MeasuredData {
    /// Parse and validate measured data from TOML text.
    pub fn from_toml_str(text: &str) -> Result<MeasuredData> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
            let msg = e.message().to_string();
            match line {
                Some(l) => Error::input(format!("line {l}"), format!("TOML syntax: {msg}")),
                None => Error::input("measured", format!("TOML syntax: {msg}")),
            }
        })?;
        let data: MeasuredData = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| {
                let path = e.path().to_string();
                let msg = e.into_inner().to_string();
                let msg = msg
                    .split("\nin `")
                    .next()
                    .unwrap_or(&msg)
                    .trim()
                    .to_string();
                let msg = msg.split_whitespace().collect::<Vec<_>>().join(" ");
                let join = |key: &str| {
                    if path.is_empty() || path == "." {
                        key.to_string()
                    } else {
                        format!("{path}.{key}")
                    }
                };
                if let Some(rest) = msg.strip_prefix("missing field `") {
                    let key = rest.split('`').next().unwrap_or(rest);
                    return Error::input(join(key), "missing (required key)");
                }
                let path = if path.is_empty() || path == "." {
                    "measured".to_string()
                } else {
                    path
                };
                Error::input(path, msg)
            })?;
        data.validate()?;
        Ok(data)
    }

    /// Read a measured-data file; an unreadable file is an input error
    /// naming the path.
    pub fn from_path(path: &std::path::Path) -> Result<MeasuredData> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::input(
                path.display().to_string(),
                format!("cannot read the measured-data file: {e}"),
            )
        })?;
        MeasuredData::from_toml_str(&text)
    }

    /// Check names, frequencies and hints, naming the first bad key.
    pub fn validate(&self) -> Result<()> {
        if self.configurations.is_empty() {
            return Err(Error::input(
                "configurations",
                "at least one configuration is required",
            ));
        }
        for (c, conf) in self.configurations.iter().enumerate() {
            let p = format!("configurations[{c}]");
            if conf.name.trim().is_empty() {
                return Err(Error::input(format!("{p}.name"), "must not be empty"));
            }
            if let Some(j) = self.configurations[..c]
                .iter()
                .position(|o| o.name == conf.name)
            {
                return Err(Error::input(
                    format!("{p}.name"),
                    format!("duplicate name {:?} (also configurations[{j}])", conf.name),
                ));
            }
            if conf.frequencies_hz.is_empty() {
                return Err(Error::input(
                    format!("{p}.frequencies_hz"),
                    "at least one measured frequency is required",
                ));
            }
            for (i, &f) in conf.frequencies_hz.iter().enumerate() {
                if !(f.is_finite() && f > 0.0) {
                    return Err(Error::input(
                        format!("{p}.frequencies_hz[{i}]"),
                        format!("must be positive and finite [Hz], got {f}"),
                    ));
                }
            }
            if let Some(h) = &conf.model_modes {
                if h.len() != conf.frequencies_hz.len() {
                    return Err(Error::input(
                        format!("{p}.model_modes"),
                        format!(
                            "{} hints for {} measured frequencies (one per mode, 0 = free)",
                            h.len(),
                            conf.frequencies_hz.len()
                        ),
                    ));
                }
                for (i, &k) in h.iter().enumerate() {
                    if k != 0 && h[..i].contains(&k) {
                        return Err(Error::input(
                            format!("{p}.model_modes[{i}]"),
                            format!(
                                "model mode {k} is already paired with an earlier measured mode"
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The configurations named in `names` (all when empty), in file order;
    /// an unknown name is an input error naming `key`.
    pub fn select(&self, key: &str, names: &[String]) -> Result<MeasuredData> {
        if names.is_empty() {
            return Ok(self.clone());
        }
        for n in names {
            if !self.configurations.iter().any(|c| &c.name == n) {
                let known: Vec<&str> = self
                    .configurations
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect();
                return Err(Error::input(
                    key,
                    format!("no configuration {n:?} (known: {})", known.join(", ")),
                ));
            }
        }
        Ok(MeasuredData {
            configurations: self
                .configurations
                .iter()
                .filter(|c| names.contains(&c.name))
                .cloned()
                .collect(),
            ..self.clone()
        })
    }

    /// Number of measured frequencies over all configurations.
    pub fn n_measured(&self) -> usize {
        self.configurations
            .iter()
            .map(|c| c.frequencies_hz.len())
            .sum()
    }
}

impl MeasuredConfiguration {
    /// The overrides as typed key/value pairs.
    pub fn overrides(&self) -> Vec<(String, toml::Value)> {
        self.set
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    }
}
