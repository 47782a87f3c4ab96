//! System mode shapes: the columns of Π expanded back onto the components.
//!
//! System mode r is, on component k,
//!
//! ```text
//!   w_k^(r)(ζ, η) = Σ_i Π[offsets[k] + i, r] φ_{k,i}(ζ, η)
//! ```
//!
//! (Eq. 3 with q = Π_r), a transverse deflection along the component normal
//! ξ_k; its global displacement vector is `w_k n_k` with
//! `n_k = R_x(θ_k) (0, 0, 1)ᵀ = (0, −sin θ_k, cos θ_k)` (Eqs. 1–2). With 3-D
//! hinge kinematics the in-plane rigid modes add an in-plane displacement
//! (u_ζ, u_η), and the global vector is `R_x(θ_k) (u_ζ, u_η, w)`.
//! The lattice needs only the normal displacement w (and its slope): a
//! flat component's in-plane rigid motion moves its panels within their own
//! plane, adding no normal displacement, so [`sample_system_modes`] keeps
//! w. Units:
//! per unit system modal coordinate ν_r with unit modal mass, so w is in
//! m/√kg and the slopes in 1/√kg.
//!
//! - [`mode_shape_3d`]: every mesh node of every component (plotting,
//!   `fw modes --shapes`), with [`ModeShape3d::to_csv`].
//! - [`sample_system_modes`]: the system modes at arbitrary points (ζ, η)
//!   of one component (the aerodynamic stage's collocation and vortex
//!   points, Eqs. 13 and 16–17): w, ∂w/∂ζ (= ∂w/∂x, the streamwise slope of
//!   the downwash) and ∂w/∂η.

use std::fmt::Write;

use crate::error::{Error, Result};
use crate::geometry::{Geometry, Vec3};
use crate::structure::{ModeField, PlateModes};

use super::SystemModes;

/// One component's part of a system mode, at its mesh nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentShape {
    /// Component name.
    pub name: String,
    /// Node coordinates (ζ, η) in the component frame [m].
    pub nodes_local: Vec<[f64; 2]>,
    /// Node coordinates in the global frame xyz [m].
    pub nodes_global: Vec<Vec3>,
    /// Element corner nodes (counter-clockwise about ξ), as in the mesh.
    pub elements: Vec<[usize; 4]>,
    /// Unit normal n_k of the component plane, global frame [-].
    pub normal: Vec3,
    /// Transverse deflection w along n_k at each node [m/√kg].
    pub w: Vec<f64>,
    /// Slope ∂w/∂ζ at each node [1/√kg].
    pub dw_dzeta: Vec<f64>,
    /// Slope ∂w/∂η at each node [1/√kg].
    pub dw_deta: Vec<f64>,
    /// In-plane displacement u_ζ at each node [m/√kg] (non-zero only with
    /// the in-plane rigid modes of 3-D hinge kinematics).
    pub u_zeta: Vec<f64>,
    /// In-plane displacement u_η at each node [m/√kg].
    pub u_eta: Vec<f64>,
    /// Displacement vector `R_x(θ_k) (u_ζ, u_η, w)` at each node, global
    /// frame [m/√kg] (`w n_k` when there is no in-plane motion).
    pub displacement: Vec<Vec3>,
}

/// System mode r expanded on every component, in the global frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape3d {
    /// Index r of the system mode (0-based).
    pub mode: usize,
    /// Ω_r / 2π [Hz] (0 for a zero-frequency mode).
    pub frequency_hz: f64,
    /// Whether this is a zero-frequency mode (mechanism or rigid body).
    pub mechanism: bool,
    /// One entry per component, root first.
    pub components: Vec<ComponentShape>,
}

/// Shape of system mode `r` at every mesh node of every component.
///
/// Errors: [`Error::Input`] (`"mode"`) when r is not a system mode, or
/// (`"components"`) when the inputs do not belong together.
pub fn mode_shape_3d(
    geometry: &Geometry,
    components: &[PlateModes],
    system: &SystemModes,
    r: usize,
) -> Result<ModeShape3d> {
    check_inputs(geometry.components.len(), components, system)?;
    if r >= system.n_modes() {
        return Err(Error::input(
            "mode",
            format!("system mode {r} asked, {} available", system.n_modes()),
        ));
    }
    let mut out = Vec::with_capacity(components.len());
    for (k, (g, c)) in geometry.components.iter().zip(components).enumerate() {
        let coef = system.component_block(k, r);
        let n_nodes = c.mesh.nodes.len();
        let mut field = [vec![0.0; n_nodes], vec![0.0; n_nodes], vec![0.0; n_nodes]];
        for (a, phi) in coef.iter().zip(&c.shapes) {
            for node in 0..n_nodes {
                for (d, f) in field.iter_mut().enumerate() {
                    f[node] += a * phi[3 * node + d];
                }
            }
        }
        let [w, dw_dzeta, dw_deta] = field;
        let mut u_zeta = vec![0.0; n_nodes];
        let mut u_eta = vec![0.0; n_nodes];
        for (i, a) in coef.iter().enumerate() {
            if c.inplane[i] == [0.0; 3] {
                continue;
            }
            for (node, p) in c.mesh.nodes.iter().enumerate() {
                let u = c.inplane_at(i, p[0], p[1]);
                u_zeta[node] += a * u[0];
                u_eta[node] += a * u[1];
            }
        }
        let nrm = g.normal();
        out.push(ComponentShape {
            name: g.name.clone(),
            nodes_local: c.mesh.nodes.clone(),
            nodes_global: c
                .mesh
                .nodes
                .iter()
                .map(|p| g.to_global([p[0], p[1], 0.0]))
                .collect(),
            elements: c.mesh.elements.clone(),
            normal: nrm,
            displacement: (0..n_nodes)
                .map(|i| {
                    if u_zeta[i] == 0.0 && u_eta[i] == 0.0 {
                        nrm * w[i]
                    } else {
                        g.direction_to_global([u_zeta[i], u_eta[i], w[i]])
                    }
                })
                .collect(),
            u_zeta,
            u_eta,
            w,
            dw_dzeta,
            dw_deta,
        });
    }
    Ok(ModeShape3d {
        mode: r,
        frequency_hz: system.omega[r] / (2.0 * std::f64::consts::PI),
        mechanism: system.mechanism[r],
        components: out,
    })
}

fn check_inputs(n_geom: usize, components: &[PlateModes], system: &SystemModes) -> Result<()> {
    let ok = n_geom == components.len()
        && system.n_components() == components.len()
        && components
            .iter()
            .enumerate()
            .all(|(k, c)| system.offsets[k + 1] - system.offsets[k] == c.n_modes());
    if ok {
        Ok(())
    } else {
        Err(Error::input(
            "components",
            "component modes, geometry and system modes do not belong together",
        ))
    }
}

impl ModeShape3d {
    /// The mode as CSV text (the format of `fw modes --shapes DIR`).
    ///
    /// Three `#` comment lines (mode number 1-based, frequency [Hz],
    /// zero-frequency flag, normalisation), a header, then one row per mesh
    /// node of every component:
    ///
    /// ```text
    /// component,node,zeta,eta,x,y,z,w,dw_dzeta,dw_deta,ux,uy,uz
    /// ```
    ///
    /// `zeta, eta` [m] local, `x, y, z` [m] global node position, `w`
    /// [m/√kg] the deflection along the component normal, `dw_dzeta`,
    /// `dw_deta` [1/√kg] its local slopes, `ux, uy, uz` [m/√kg] the global
    /// displacement vector `R_x(θ) (u_ζ, u_η, w)` (= w·n without the
    /// in-plane motion of 3-D kinematics; unit modal mass). Numbers in `{:e}` form
    /// with 12 significant digits.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# foldwing system mode {} of the coupled chain (Tang & Dowell 2008, Eq. 9)",
            self.mode + 1
        );
        let _ = writeln!(
            s,
            "# frequency_hz = {:.6}, zero_frequency = {}",
            self.frequency_hz, self.mechanism
        );
        let _ = writeln!(
            s,
            "# unit modal mass: w, ux, uy, uz in m/sqrt(kg); slopes in 1/sqrt(kg); coordinates in m"
        );
        s.push_str("component,node,zeta,eta,x,y,z,w,dw_dzeta,dw_deta,ux,uy,uz\n");
        for c in &self.components {
            for i in 0..c.w.len() {
                let (l, g, u) = (c.nodes_local[i], c.nodes_global[i], c.displacement[i]);
                let _ = writeln!(
                    s,
                    "{},{},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e}",
                    c.name,
                    i,
                    l[0],
                    l[1],
                    g[0],
                    g[1],
                    g[2],
                    c.w[i],
                    c.dw_dzeta[i],
                    c.dw_deta[i],
                    u[0],
                    u[1],
                    u[2]
                );
            }
        }
        s
    }
}

/// The first `n_modes` system modes at the points `(ζ, η)` [m] of component
/// `k` (in its own frame): `w[r][p]` [m/√kg], `dw_dzeta[r][p]`,
/// `dw_deta[r][p]` [1/√kg], each point located once.
///
/// This is the combined modal shape the aerodynamic stage needs at its
/// collocation points (downwash `ẇ + U ∂w/∂ζ`, Eq. 13, with ζ = x) and
/// vortex points (generalized forces, Eqs. 16–18), already projected on
/// the system modes (`Φ Π`).
///
/// Errors: [`Error::Input`] for a point off the planform (`points[i]`), a
/// component index out of range (`"component"`), more modes than available
/// (`"n_modes"`), or mismatched inputs.
pub fn sample_system_modes(
    modes: &PlateModes,
    system: &SystemModes,
    k: usize,
    points: &[[f64; 2]],
    n_modes: usize,
) -> Result<ModeField> {
    if k >= system.n_components() {
        return Err(Error::input(
            "component",
            format!(
                "component {k} asked, the chain has {}",
                system.n_components()
            ),
        ));
    }
    if system.offsets[k + 1] - system.offsets[k] != modes.n_modes() {
        return Err(Error::input(
            "component",
            format!("the modes given are not component {k}'s of this system"),
        ));
    }
    if n_modes > system.n_modes() {
        return Err(Error::input(
            "n_modes",
            format!(
                "{n_modes} system modes asked, {} available",
                system.n_modes()
            ),
        ));
    }
    let f = modes.evaluate_many(points)?;
    let np = points.len();
    let mut out = ModeField {
        w: vec![vec![0.0; np]; n_modes],
        dw_dzeta: vec![vec![0.0; np]; n_modes],
        dw_deta: vec![vec![0.0; np]; n_modes],
    };
    let off = system.offsets[k];
    for r in 0..n_modes {
        for i in 0..modes.n_modes() {
            let a = system.Pi[(off + i, r)];
            if a == 0.0 {
                continue;
            }
            for p in 0..np {
                out.w[r][p] += a * f.w[i][p];
                out.dw_dzeta[r][p] += a * f.dw_dzeta[i][p];
                out.dw_deta[r][p] += a * f.dw_deta[i][p];
            }
        }
    }
    Ok(out)
}
