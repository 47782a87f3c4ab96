//! Case files: the TOML schema of one configuration plus its analysis
//! settings, validation with key paths, `--set PATH=VALUE` overrides and the
//! embedded `duke` reference case.
//!
//! Units are SI in the file except angles, which are degrees at this
//! interface (`le_sweep`, `fold_angle`); the Rust fields carry a `_deg`
//! suffix and every consumer reads them through the `*_rad()` accessors.
//!
//! Parsing goes TOML text → [`toml::Table`] → overrides applied on the table
//! → serde (with the path of any failing key) → [`Case::validate`]. Every
//! failure is an [`Error::Input`] naming the key path and the reason.
//!
//! Defaults of omitted sections and keys (docs/case.md documents every key):
//!
//! | key | default |
//! |---|---|
//! | `title` | `""` |
//! | `flow.density` | 1.225 kg/m³ |
//! | `flow.speeds` | `[5.0, 40.0, 0.25]` m/s |
//! | `lattice.panel_length` | first component's root chord / 30 [m] |
//! | `lattice.wake_relaxation` | 0.99 |
//! | `lattice.mirror` | `true` |
//! | `modes.component_modes` | 10 |
//! | `modes.system_modes` | 10 |
//! | `modes.damping_ratio` | 0.0 |
//! | `modes.synthesis` | `"residual_flexibility"` (the converged basis; the paper: `"free_interface"`) |
//! | `components[i].hinge.pad_width` | 0.01 m (an assumed hinge-leaf size; the paper: 0, points) |
//! | `components[i].hinge.kinematics` | `"3d"` (full continuity; the paper's Eq. 7: `"vertical"`) |
//! | `components[i].hinge.nonlinearity` | none: the linear spring ([`HingeNonlinearity`], time march only) |
//! | `components[i].le_sweep` | 0° |
//! | `components[i].mesh` | `[30, 30]` |
//! | `components[i].support` | `clamped` for the first component; later ones are always `free` |
//! | `components[i].fold_angle` | 0° |
//! | `components[i].strips`, `wake_panels` | none: required by the vortex lattice only |

pub mod ranges;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::coupling::{HingeKinematics, Synthesis};
use crate::error::{Error, Result};
use crate::structure::{ModesFrame, ModesInterpolation, PlateSpec, Support};

mod nonlinearity;
pub use nonlinearity::{HingeLaw, HingeNonlinearity};

/// The embedded reference case (docs/duke.md), every value labelled
/// `[paper]` or `[assumed]` with its reason.
pub const DUKE_TOML: &str = include_str!("duke.toml");

/// One configuration plus its analysis settings (docs/case.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// Free stream.
    #[serde(default)]
    pub flow: Flow,
    /// Vortex-lattice settings.
    #[serde(default)]
    pub lattice: LatticeSettings,
    /// Modal truncation and damping.
    #[serde(default)]
    pub modes: ModeSettings,
    /// Reference quantities for coefficients (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
    /// p-k flutter settings (optional; `fw sweep --method pk`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pk: Option<PkSettings>,
    /// Materials by name.
    pub materials: BTreeMap<String, Material>,
    /// The chain of components, root first.
    pub components: Vec<Component>,
}

/// Free-stream settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flow {
    /// Air density ρ∞ [kg/m^3].
    #[serde(default = "default_density")]
    pub density: f64,
    /// Sweep of airspeeds `[start, stop, step]` [m/s].
    #[serde(default = "default_speeds")]
    pub speeds: [f64; 3],
}

fn default_density() -> f64 {
    1.225
}
fn default_speeds() -> [f64; 3] {
    [5.0, 40.0, 0.25]
}

impl Default for Flow {
    fn default() -> Self {
        Flow {
            density: default_density(),
            speeds: default_speeds(),
        }
    }
}

/// Vortex-lattice settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSettings {
    /// Δx, streamwise element size on wing and wake [m]; default: the first
    /// component's root chord / 30 (the paper's km1 = 30).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub panel_length: Option<f64>,
    /// Relaxation factor α of the last wake element (Hall) [-].
    #[serde(default = "default_wake_relaxation")]
    pub wake_relaxation: f64,
    /// Add the image of the lattice in the plane y = 0 (wall of a semi-span
    /// wind-tunnel model).
    #[serde(default = "default_true")]
    pub mirror: bool,
}

fn default_wake_relaxation() -> f64 {
    0.99
}
fn default_true() -> bool {
    true
}

impl Default for LatticeSettings {
    fn default() -> Self {
        LatticeSettings {
            panel_length: None,
            wake_relaxation: default_wake_relaxation(),
            mirror: true,
        }
    }
}

/// Modal truncation and damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSettings {
    /// Elastic modes kept per component (rigid-body modes of free components come on top).
    #[serde(default = "default_modes")]
    pub component_modes: usize,
    /// R, system modes kept in the aeroelastic model.
    #[serde(default = "default_modes")]
    pub system_modes: usize,
    /// ξ, modal damping ratio of each system mode [-].
    #[serde(default)]
    pub damping_ratio: f64,
    /// Component basis of the synthesis: `free_interface` (the paper's
    /// natural modes only) or `residual_flexibility` (augmented by
    /// attachment modes at the hinges; default, the converged choice).
    #[serde(default)]
    pub synthesis: Synthesis,
}

fn default_modes() -> usize {
    10
}

impl Default for ModeSettings {
    fn default() -> Self {
        ModeSettings {
            component_modes: 10,
            system_modes: 10,
            damping_ratio: 0.0,
            synthesis: Synthesis::default(),
        }
    }
}

/// Reference quantities for aerodynamic coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// Reference area [m^2]; default the total planform area of all components.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// Reference chord c_ref [m] of the reduced frequency k = ω c_ref / (2U);
    /// default the first component's root chord.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chord: Option<f64>,
}

/// Settings of the p-k method (`fw sweep --method pk`, docs/pk.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PkSettings {
    /// The reduced frequencies k = ω c_ref / (2U) the GAFs are computed at
    /// (Nastran's MKAERO1 list): positive, strictly increasing [-];
    /// default a list derived from the modes and speeds
    /// (`pipeline::pk_reduced_frequencies`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduced_frequencies: Option<Vec<f64>>,
    /// Relative convergence tolerance of the k iteration (Nastran's
    /// FLUTTER EPS) [-]; default 1e-8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// An isotropic material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Poisson ratio ν [-], in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Mass density ρ [kg/m^3].
    pub density: f64,
}

/// One flat-plate component of the chain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Component {
    /// Name, used by overrides (`B.fold_angle=70`).
    pub name: String,
    /// Key into `materials`.
    pub material: String,
    /// Plate thickness h [m].
    pub thickness: f64,
    /// Chord of the inboard edge [m].
    pub root_chord: f64,
    /// Chord of the outboard edge [m].
    pub tip_chord: f64,
    /// Span in the component's own plane [m].
    pub span: f64,
    /// Leading-edge sweep in its own plane [deg] (interface unit).
    #[serde(rename = "le_sweep", default)]
    pub le_sweep_deg: f64,
    /// Structural elements `[chordwise, spanwise]`.
    #[serde(default = "default_mesh")]
    pub mesh: [usize; 2],
    /// Vortex-lattice strips across the span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strips: Option<usize>,
    /// Wake elements behind each strip.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wake_panels: Option<usize>,
    /// Inboard-edge condition of the first component (`clamped` | `free`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<Support>,
    /// Dihedral from the fuselage plane, θ [deg] (interface unit).
    #[serde(rename = "fold_angle", default)]
    pub fold_angle_deg: f64,
    /// Hinge to the previous component (required for every component but the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hinge: Option<Hinge>,
    /// Mode file (NPZ, docs/external_modes.md) whose modes replace the
    /// built-in plate FE of this component; a relative path is taken from
    /// the case file's directory ([`Case::load`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes_file: Option<String>,
    /// The component frame in the mode file's coordinates; default: the
    /// file is in the component frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes_frame: Option<ModesFrame>,
    /// `spline` (default) or `plate_mesh` evaluation of the file's modes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes_interpolation: Option<ModesInterpolation>,
}

fn default_mesh() -> [usize; 2] {
    [30, 30]
}

/// A hinge line: torsional springs at discrete attachment points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hinge {
    /// Torsional stiffness K at each attachment point [N m/rad].
    pub stiffness: f64,
    /// Attachment points, distance from the hinge leading edge along the
    /// streamwise hinge line [m].
    pub points: Vec<f64>,
    /// Width b of each attachment pad along the hinge line [m]: attachment
    /// j ties the plates over `[s_j − b/2, s_j + b/2]` and its spring acts
    /// on the pad-averaged rotation. 0 is the paper's point attachment.
    /// Default 0.01 m: an assumption about the hinge-leaf size (the paper
    /// gives points only); it removes the mesh dependence of a point
    /// moment on a Kirchhoff plate.
    #[serde(default = "default_pad_width")]
    pub pad_width: f64,
    /// `vertical` (Eq. 7 of the paper) or `3d` (full displacement
    /// continuity; default).
    #[serde(default)]
    pub kinematics: HingeKinematics,
    /// Nonlinear spring law of every attachment point of this hinge, for
    /// the time march only (`fw simulate`, `fw lco`); none: the linear
    /// spring K. See [`HingeNonlinearity`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlinearity: Option<HingeNonlinearity>,
}

fn default_pad_width() -> f64 {
    0.01
}

impl Component {
    /// Leading-edge sweep Λ [rad].
    pub fn le_sweep_rad(&self) -> f64 {
        self.le_sweep_deg.to_radians()
    }
    /// Fold (dihedral) angle θ [rad].
    pub fn fold_angle_rad(&self) -> f64 {
        self.fold_angle_deg.to_radians()
    }
}

impl Case {
    /// The embedded `duke` reference case.
    pub fn duke() -> Case {
        Case::from_toml_str(DUKE_TOML).expect("the embedded duke case is valid")
    }

    /// Parse and validate a case from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Case> {
        Case::from_toml_str_with(text, &[])
    }

    /// Parse a case from TOML text, apply `PATH=VALUE` overrides, validate.
    pub fn from_toml_str_with(text: &str, overrides: &[(String, String)]) -> Result<Case> {
        let mut table = parse_table(text, "case")?;
        for (path, value) in overrides {
            apply_override(&mut table, path, value)?;
        }
        Case::from_table(table)
    }

    /// Read a case file from disk.
    pub fn from_path(path: &std::path::Path) -> Result<Case> {
        Case::load(Some(path), &[])
    }

    /// The case an interface runs: the file at `path` (the embedded duke
    /// case when `None`) with `PATH=VALUE` overrides as `--set` gives them
    /// ([`parse_override`]), validated. An unreadable file is an input
    /// error naming the path.
    pub fn load(path: Option<&std::path::Path>, overrides: &[String]) -> Result<Case> {
        let overrides = overrides
            .iter()
            .map(|s| parse_override(s))
            .collect::<Result<Vec<_>>>()?;
        let text = match path {
            None => DUKE_TOML.to_string(),
            Some(p) => std::fs::read_to_string(p).map_err(|e| {
                Error::input(
                    p.display().to_string(),
                    format!("cannot read the case file: {e}"),
                )
            })?,
        };
        let mut case = Case::from_toml_str_with(&text, &overrides)?;
        if let Some(dir) = path.and_then(|p| p.parent()) {
            case.resolve_files(dir);
        }
        Ok(case)
    }

    /// Every relative `components[i].modes_file` taken from `dir`.
    pub fn resolve_files(&mut self, dir: &std::path::Path) {
        for c in &mut self.components {
            if let Some(f) = &c.modes_file {
                let p = std::path::Path::new(f);
                if p.is_relative() {
                    c.modes_file = Some(dir.join(p).to_string_lossy().into_owned());
                }
            }
        }
    }

    /// A copy with `PATH=VALUE` overrides applied (values in TOML syntax;
    /// a bare word is taken as a string), validated.
    pub fn with_overrides(&self, overrides: &[(String, String)]) -> Result<Case> {
        let mut table = self.to_table();
        for (path, value) in overrides {
            apply_override(&mut table, path, value)?;
        }
        Case::from_table(table)
    }

    /// A copy with typed overrides (`toml::Value`s), validated.
    pub fn with_values(&self, overrides: &[(String, toml::Value)]) -> Result<Case> {
        let mut table = self.to_table();
        for (path, value) in overrides {
            set_path(&mut table, path, value.clone())?;
        }
        Case::from_table(table)
    }

    /// The case as TOML text (comments of the source are not kept).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a case always serialises")
    }

    fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("a case always serialises to a table")
    }

    fn from_table(table: toml::Table) -> Result<Case> {
        // Before the typed parse, which would name a missing key of a hinge
        // table that must not exist at all (`--set A.hinge.stiffness=…`).
        let first_hinge = table
            .get("components")
            .and_then(|c| c.as_array())
            .and_then(|a| a.first())
            .and_then(|c| c.as_table())
            .is_some_and(|c| c.contains_key("hinge"));
        if first_hinge {
            return Err(first_component_hinge("components[0]"));
        }
        let value = toml::Value::Table(table);
        let case: Case = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            serde_error(&path, &inner, "case")
        })?;
        case.validate()?;
        Ok(case)
    }

    /// Check every physical constraint, naming the key path of the first
    /// violation.
    pub fn validate(&self) -> Result<()> {
        let positive = |path: &str, v: f64| -> Result<()> {
            if !v.is_finite() || v <= 0.0 {
                Err(Error::input(
                    path,
                    format!("must be positive and finite, got {v}"),
                ))
            } else {
                Ok(())
            }
        };
        ranges::DENSITY.check("flow.density", self.flow.density)?;
        let [start, stop, step] = self.flow.speeds;
        ranges::SPEED.check("flow.speeds[0]", start)?;
        positive("flow.speeds[2]", step)?;
        if !stop.is_finite() || stop < start {
            return Err(Error::input(
                "flow.speeds[1]",
                format!("stop speed {stop} is below the start speed {start}"),
            ));
        }
        ranges::SPEED.check("flow.speeds[1]", stop)?;
        grid("flow.speeds", start, stop, step)?;
        if let Some(dx) = self.lattice.panel_length {
            positive("lattice.panel_length", dx)?;
        }
        let a = self.lattice.wake_relaxation;
        if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
            return Err(Error::input(
                "lattice.wake_relaxation",
                format!("must lie in [0, 1], got {a}"),
            ));
        }
        if !(1..=MAX_COMPONENT_MODES).contains(&self.modes.component_modes) {
            return Err(Error::input(
                "modes.component_modes",
                format!(
                    "must lie in 1..={MAX_COMPONENT_MODES} (more plate modes than that add nothing to a model of tens of system modes and cost minutes), got {}",
                    self.modes.component_modes
                ),
            ));
        }
        if self.modes.system_modes == 0 {
            return Err(Error::input("modes.system_modes", "must be at least 1"));
        }
        ranges::DAMPING_RATIO.check("modes.damping_ratio", self.modes.damping_ratio)?;
        if let Some(r) = &self.reference {
            if let Some(s) = r.area {
                positive("reference.area", s)?;
            }
            if let Some(c) = r.chord {
                positive("reference.chord", c)?;
            }
        }
        if let Some(pk) = &self.pk {
            if let Some(ks) = &pk.reduced_frequencies {
                crate::aeroelastic::pk::check_reduced_frequencies(ks, f64::INFINITY)?;
            }
            if let Some(t) = pk.tolerance {
                crate::aeroelastic::pk::check_tolerance(t)?;
            }
        }
        for (name, m) in &self.materials {
            let p = format!("materials.{name}");
            ranges::YOUNGS_MODULUS.check(&format!("{p}.youngs_modulus"), m.youngs_modulus)?;
            ranges::MATERIAL_DENSITY.check(&format!("{p}.density"), m.density)?;
            let nu = m.poisson_ratio;
            if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
                return Err(Error::input(
                    format!("{p}.poisson_ratio"),
                    format!("must lie in (-1, 0.5), got {nu}"),
                ));
            }
        }
        if self.components.is_empty() {
            return Err(Error::input(
                "components",
                "at least one component is required",
            ));
        }
        for (i, c) in self.components.iter().enumerate() {
            self.validate_component(i, c, &positive)?;
        }
        Ok(())
    }

    fn validate_component(
        &self,
        i: usize,
        c: &Component,
        positive: &dyn Fn(&str, f64) -> Result<()>,
    ) -> Result<()> {
        let p = format!("components[{i}]");
        if c.name.trim().is_empty() {
            return Err(Error::input(format!("{p}.name"), "must not be empty"));
        }
        if c.name.contains(['.', '[', ']', '=']) {
            return Err(Error::input(
                format!("{p}.name"),
                "must not contain '.', '[', ']' or '=' (names address overrides)",
            ));
        }
        if let Some(j) = self.components[..i].iter().position(|o| o.name == c.name) {
            return Err(Error::input(
                format!("{p}.name"),
                format!("duplicate name {:?} (also components[{j}])", c.name),
            ));
        }
        if !self.materials.contains_key(&c.material) {
            let known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
            return Err(Error::input(
                format!("{p}.material"),
                format!(
                    "unknown material {:?} (known: {})",
                    c.material,
                    known.join(", ")
                ),
            ));
        }
        positive(&format!("{p}.thickness"), c.thickness)?;
        positive(&format!("{p}.root_chord"), c.root_chord)?;
        positive(&format!("{p}.tip_chord"), c.tip_chord)?;
        positive(&format!("{p}.span"), c.span)?;
        let size = c.root_chord.min(c.tip_chord).min(c.span);
        if ranges::THICKNESS_RATIO
            .check("", c.thickness / size)
            .is_err()
        {
            return Err(Error::input(
                format!("{p}.thickness"),
                format!(
                    "{} m is {} of the plate's smallest size {size} m; must lie in [{}, {}] of it ({})",
                    ranges::number(c.thickness),
                    ranges::number(c.thickness / size),
                    ranges::number(ranges::THICKNESS_RATIO.lo),
                    ranges::number(ranges::THICKNESS_RATIO.hi),
                    ranges::THICKNESS_RATIO.reason
                ),
            ));
        }
        if !(c.le_sweep_deg.is_finite() && c.le_sweep_deg.abs() < 80.0) {
            return Err(Error::input(
                format!("{p}.le_sweep"),
                format!("must lie in (-80, 80) degrees, got {}", c.le_sweep_deg),
            ));
        }
        for (k, &n) in c.mesh.iter().enumerate() {
            if n == 0 {
                return Err(Error::input(
                    format!("{p}.mesh[{k}]"),
                    "a mesh needs at least one element in each direction",
                ));
            }
            if n > 400 {
                return Err(Error::input(
                    format!("{p}.mesh[{k}]"),
                    format!("{n} elements is beyond the supported 400 per direction"),
                ));
            }
        }
        let elements = c.mesh[0] * c.mesh[1];
        if elements > MAX_PLATE_ELEMENTS {
            return Err(Error::input(
                format!("{p}.mesh"),
                format!(
                    "{} x {} = {elements} elements is beyond {MAX_PLATE_ELEMENTS} per plate \
                     (a 200 x 200 plate has 121 k equations and takes tens of seconds per \
                     eigen-solve; `fw modes --convergence` shows where the modes settle)",
                    c.mesh[0], c.mesh[1]
                ),
            ));
        }
        if c.strips == Some(0) {
            return Err(Error::input(format!("{p}.strips"), "must be at least 1"));
        }
        self.validate_modes_file(i, c)?;
        if !c.fold_angle_deg.is_finite() || c.fold_angle_deg.abs() >= 90.0 {
            return Err(Error::input(
                format!("{p}.fold_angle"),
                format!(
                    "must lie strictly between -90 and 90 degrees (the constraint Eq. (7) degenerates at 90), got {}",
                    c.fold_angle_deg
                ),
            ));
        }
        if i == 0 {
            if c.hinge.is_some() {
                return Err(first_component_hinge(&p));
            }
            if c.fold_angle_deg != 0.0 {
                return Err(Error::input(
                    format!("{p}.fold_angle"),
                    "the first component defines the fuselage plane: its fold angle must be 0",
                ));
            }
            return Ok(());
        }
        let prev = &self.components[i - 1];
        ranges::check_fold(
            &format!("{p}.fold_angle"),
            prev.fold_angle_deg,
            c.fold_angle_deg,
        )?;
        if c.support == Some(Support::Clamped) {
            return Err(Error::input(
                format!("{p}.support"),
                "only the first component can be clamped; later ones hang on their hinge",
            ));
        }
        let hinge_chord = prev.tip_chord;
        let tol = 1e-6 * hinge_chord.max(1e-3);
        if (c.root_chord - hinge_chord).abs() > tol {
            return Err(Error::input(
                format!("{p}.root_chord"),
                format!(
                    "must equal the tip chord {hinge_chord} of {:?}, the hinge line they share, got {}",
                    prev.name, c.root_chord
                ),
            ));
        }
        let Some(h) = &c.hinge else {
            return Err(Error::input(
                format!("{p}.hinge"),
                format!(
                    "missing: component {:?} needs a hinge to {:?}",
                    c.name, prev.name
                ),
            ));
        };
        ranges::HINGE_STIFFNESS.check(&format!("{p}.hinge.stiffness"), h.stiffness)?;
        if h.points.is_empty() {
            return Err(Error::input(
                format!("{p}.hinge.points"),
                "at least one attachment point is required",
            ));
        }
        for (k, &d) in h.points.iter().enumerate() {
            if !(d.is_finite() && (0.0..=hinge_chord + tol).contains(&d)) {
                return Err(Error::input(
                    format!("{p}.hinge.points[{k}]"),
                    format!("{d} m is off the hinge chord [0, {hinge_chord}] m"),
                ));
            }
            if h.points[..k].iter().any(|&o| (o - d).abs() <= tol) {
                return Err(Error::input(
                    format!("{p}.hinge.points[{k}]"),
                    format!("{d} m repeats an earlier attachment point"),
                ));
            }
        }
        validate_pads(&format!("{p}.hinge.pad_width"), h, hinge_chord, tol)?;
        match &h.nonlinearity {
            Some(n) => n.validate(&format!("{p}.hinge.nonlinearity")),
            None => Ok(()),
        }
    }

    /// The keys of external component modes: a non-empty `modes_file`, an
    /// orthonormal right-handed `modes_frame`, no frame or interpolation
    /// without a file, and the formulation external modes support
    /// (`modes.synthesis = "free_interface"` and `"vertical"` hinges when
    /// the component has a hinge: the residual-flexibility and in-plane
    /// modes need the component's own FE matrices).
    fn validate_modes_file(&self, i: usize, c: &Component) -> Result<()> {
        let p = format!("components[{i}]");
        let Some(file) = &c.modes_file else {
            if c.modes_frame.is_some() {
                return Err(Error::input(
                    format!("{p}.modes_frame"),
                    "given without components[i].modes_file",
                ));
            }
            if c.modes_interpolation.is_some() {
                return Err(Error::input(
                    format!("{p}.modes_interpolation"),
                    "given without components[i].modes_file",
                ));
            }
            return Ok(());
        };
        if file.trim().is_empty() {
            return Err(Error::input(format!("{p}.modes_file"), "must not be empty"));
        }
        if let Some(f) = &c.modes_frame {
            f.validate(&format!("{p}.modes_frame"))?;
        }
        let hinged = c.hinge.is_some()
            || self
                .components
                .get(i + 1)
                .is_some_and(|o| o.hinge.is_some());
        if hinged && self.modes.synthesis != Synthesis::FreeInterface {
            return Err(Error::input(
                "modes.synthesis",
                format!(
                    "{p}.modes_file needs \"free_interface\" (residual-flexibility attachment \
                     modes need the component's own stiffness matrix), got \"{}\"",
                    self.modes.synthesis
                ),
            ));
        }
        for (k, o) in self.components.iter().enumerate() {
            let touches = k == i || k == i + 1;
            if let Some(h) = o.hinge.as_ref().filter(|_| touches)
                && h.kinematics != HingeKinematics::Vertical
            {
                return Err(Error::input(
                    format!("components[{k}].hinge.kinematics"),
                    format!(
                        "{p}.modes_file needs \"vertical\" kinematics on its hinges (\"3d\" \
                         needs the in-plane rigid modes of foldwing's plate), got \"{}\"",
                        h.kinematics
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Δx [m]: `lattice.panel_length` or its default.
    pub fn panel_length(&self) -> f64 {
        self.lattice
            .panel_length
            .unwrap_or(self.components[0].root_chord / 30.0)
    }

    /// Index of the component called `name`.
    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// Support condition of component `i` (the first defaults to clamped,
    /// the rest are free).
    pub fn support(&self, i: usize) -> Support {
        if i == 0 {
            self.components[0].support.unwrap_or(Support::Clamped)
        } else {
            Support::Free
        }
    }

    /// The plate of component `i` as the structure stage needs it.
    pub fn plate_spec(&self, i: usize) -> PlateSpec {
        let c = &self.components[i];
        let m = &self.materials[&c.material];
        PlateSpec {
            root_chord: c.root_chord,
            tip_chord: c.tip_chord,
            span: c.span,
            le_sweep: c.le_sweep_rad(),
            thickness: c.thickness,
            youngs_modulus: m.youngs_modulus,
            poisson_ratio: m.poisson_ratio,
            density: m.density,
            mesh: c.mesh,
            support: self.support(i),
        }
    }

    /// The sweep speeds start, start + step, …, ≤ stop [m/s] (a validated
    /// case holds a valid grid, [`grid`]).
    pub fn speeds(&self) -> Vec<f64> {
        let [a, b, h] = self.flow.speeds;
        grid("flow.speeds", a, b, h).unwrap_or_default()
    }
}

/// Pads of width b around every attachment point must be non-negative, lie
/// on the hinge chord `[0, chord]` [m] and not overlap (`path` names the
/// `pad_width` key).
fn validate_pads(path: &str, h: &Hinge, chord: f64, tol: f64) -> Result<()> {
    let b = h.pad_width;
    if !(b.is_finite() && b >= 0.0) {
        return Err(Error::input(
            path,
            format!("must be non-negative and finite, got {b} m"),
        ));
    }
    if b == 0.0 {
        return Ok(());
    }
    for &d in &h.points {
        if d - 0.5 * b < -tol || d + 0.5 * b > chord + tol {
            return Err(Error::input(
                path,
                format!(
                    "pad of {b} m around point {d} m extends beyond the hinge chord [0, {chord}] m"
                ),
            ));
        }
    }
    let mut sorted = h.points.clone();
    sorted.sort_by(f64::total_cmp);
    for w in sorted.windows(2) {
        if w[1] - w[0] < b - tol {
            return Err(Error::input(
                path,
                format!(
                    "pads of {b} m around points {} m and {} m overlap (spacing {} m)",
                    w[0],
                    w[1],
                    w[1] - w[0]
                ),
            ));
        }
    }
    Ok(())
}

/// Most values a grid ([`grid`]) may hold: speeds of a sweep, values of a
/// study.
pub const MAX_GRID_VALUES: usize = 100_000;

/// Most elastic modes per component (`modes.component_modes`): 100 take
/// about 10 s per plate on the default mesh.
pub const MAX_COMPONENT_MODES: usize = 100;

/// `start, start + step, …` up to `stop` inclusive (to a rounding
/// tolerance): the one grid of the interfaces (`flow.speeds`, `--speeds`,
/// `--vary`). Errors name `key`: non-finite values, `step ≤ 0`,
/// `stop < start`, or more than [`MAX_GRID_VALUES`] values.
pub fn grid(key: &str, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    if !(start.is_finite() && stop.is_finite() && step.is_finite()) {
        return Err(Error::input(key, "START, STOP and STEP must be finite"));
    }
    if step <= 0.0 {
        return Err(Error::input(
            key,
            format!("STEP must be positive, got {step}"),
        ));
    }
    if stop < start {
        return Err(Error::input(
            key,
            format!("STOP {stop} is below START {start}"),
        ));
    }
    let count = ((stop - start) / step + 1e-9).floor() + 1.0;
    if count.is_nan() || count > MAX_GRID_VALUES as f64 {
        return Err(Error::input(
            key,
            format!(
                "{count:.3e} values ({}:{}:{}); at most {MAX_GRID_VALUES}",
                ranges::number(start),
                ranges::number(stop),
                ranges::number(step)
            ),
        ));
    }
    let n = count as usize;
    Ok((0..n).map(|k| start + k as f64 * step).collect())
}

/// `START:STOP:STEP` (as given to `--speeds` or `--vary`) → [`grid`], the
/// errors naming `key`.
pub fn parse_grid(key: &str, text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(Error::input(
            key,
            format!("expected START:STOP:STEP, got {text:?}"),
        ));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .trim()
            .parse::<f64>()
            .map_err(|_| Error::input(key, format!("{p:?} is not a number")))?;
    }
    grid(key, v[0], v[1], v[2])
}

/// Parse TOML text into a table; a syntax error names the line (or
/// `root`, the document's name, when the parser gives no position).
pub(crate) fn parse_table(text: &str, root: &str) -> Result<toml::Table> {
    text.parse::<toml::Table>().map_err(|e| {
        let msg = e.message().to_string();
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
        match line {
            Some(l) => Error::input(format!("line {l}"), format!("TOML syntax: {msg}")),
            None => Error::input(root, format!("TOML syntax: {msg}")),
        }
    })
}

/// Turn a serde message at `path` into an input error naming the key
/// (`root`, the document's name, when the error is at its top level).
pub(crate) fn serde_error(path: &str, msg: &str, root: &str) -> Error {
    // toml appends "\nin `table`\n" context lines: keep one line.
    let msg = msg.split("\nin `").next().unwrap_or(msg).trim();
    let msg = &msg.split_whitespace().collect::<Vec<_>>().join(" ");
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
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        let key = rest.split('`').next().unwrap_or(rest);
        let expected = rest
            .split_once(", expected ")
            .map(|(_, e)| format!(" (expected {e})"))
            .unwrap_or_default();
        let full = if path.ends_with(key) {
            path.to_string()
        } else {
            join(key)
        };
        return Error::input(full, format!("unknown key{expected}"));
    }
    let p = if path.is_empty() || path == "." {
        root
    } else {
        path
    };
    Error::input(p, msg.to_string())
}

/// One `PATH=VALUE` override (as given to `--set`): the value is read as a
/// TOML value (`70`, `0.35`, `true`, `[1, 2]`, `"x"`); a bare word that is
/// not valid TOML is taken as a string (`support=free`).
pub fn parse_override(arg: &str) -> Result<(String, String)> {
    let Some((path, value)) = arg.split_once('=') else {
        return Err(Error::input(
            "--set",
            format!("{arg:?} is not of the form PATH=VALUE"),
        ));
    };
    let path = path.trim();
    if path.is_empty() {
        return Err(Error::input("--set", format!("{arg:?} has an empty path")));
    }
    Ok((path.to_string(), value.trim().to_string()))
}

/// Read an override value as TOML, falling back to a plain string.
pub fn parse_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

fn apply_override(table: &mut toml::Table, path: &str, value: &str) -> Result<()> {
    set_path(table, path, parse_value(value))
}

/// A path segment: a key, optionally indexed (`points[2]`).
fn split_segment(seg: &str, full: &str) -> Result<(String, Option<usize>)> {
    match seg.split_once('[') {
        None => Ok((seg.to_string(), None)),
        Some((key, rest)) => {
            let idx = rest
                .strip_suffix(']')
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or_else(|| Error::input(full, format!("bad index in path segment {seg:?}")))?;
            Ok((key.to_string(), Some(idx)))
        }
    }
}

/// Set `value` at a dotted key path; the first segment may name a component
/// (`B.fold_angle` ≡ `components[1].fold_angle`). Missing tables on the way
/// are created (an unknown key then fails validation with its path).
pub fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<()> {
    let mut segs: Vec<String> = path.split('.').map(str::to_string).collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(Error::input(path, "empty segment in key path"));
    }
    // A component addressed by name.
    let first = &segs[0];
    if !table.contains_key(first.as_str()) && !first.contains('[') {
        let names: Vec<String> = table
            .get("components")
            .and_then(|c| c.as_array())
            .map(|a| {
                a.iter()
                    .map(|c| {
                        c.get("name")
                            .and_then(|n| n.as_str())
                            .unwrap_or("")
                            .to_string()
                    })
                    .collect()
            })
            .unwrap_or_default();
        if let Some(i) = names.iter().position(|n| n == first) {
            segs[0] = format!("components[{i}]");
        } else if segs.len() > 1 && !is_section(first) {
            return Err(Error::input(
                path,
                format!(
                    "{first:?} is neither a section nor a component name (components: {})",
                    names.join(", ")
                ),
            ));
        }
    }
    let parsed = segs
        .iter()
        .map(|s| split_segment(s, path))
        .collect::<Result<Vec<_>>>()?;
    set_in_table(table, &parsed, value, path)
}

/// Recursive step of [`set_path`] on a table.
fn set_in_table(
    table: &mut toml::Table,
    segs: &[(String, Option<usize>)],
    value: toml::Value,
    path: &str,
) -> Result<()> {
    let (key, idx) = &segs[0];
    let rest = &segs[1..];
    if rest.is_empty() && idx.is_none() {
        table.insert(key.clone(), value);
        return Ok(());
    }
    let entry = table
        .entry(key.clone())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let node = match idx {
        None => entry,
        Some(i) => {
            let Some(arr) = entry.as_array_mut() else {
                return Err(Error::input(path, format!("{key:?} is not an array")));
            };
            let len = arr.len();
            let Some(elem) = arr.get_mut(*i) else {
                return Err(Error::input(
                    path,
                    format!("index {i} is out of range ({key} has {len} entries)"),
                ));
            };
            if rest.is_empty() {
                *elem = value;
                return Ok(());
            }
            elem
        }
    };
    match node.as_table_mut() {
        Some(t) => set_in_table(t, rest, value, path),
        None => Err(Error::input(
            path,
            format!("{key:?} is a value, not a table: cannot set a key inside it"),
        )),
    }
}

/// Most DKQ elements of one plate (`mesh[0] × mesh[1]`): 200 × 200, about
/// 121 k equations. The plate eigen-solve grows faster than linearly with
/// it (sparse Cholesky fill-in): 200 × 200 takes tens of seconds on two
/// cores, 400 × 400 more than five minutes; the first six duke modes move
/// ≤ 1 % from 30 × 30 to 60 × 60 (docs/structure.md).
pub const MAX_PLATE_ELEMENTS: usize = 40_000;

/// The error for a hinge on the first component (`p` its key path).
fn first_component_hinge(p: &str) -> Error {
    Error::input(
        format!("{p}.hinge"),
        "the first component has no hinge (its inboard edge is the root)",
    )
}

fn is_section(key: &str) -> bool {
    matches!(
        key,
        "flow" | "lattice" | "modes" | "reference" | "pk" | "materials" | "components" | "title"
    )
}

#[cfg(test)]
mod tests;
