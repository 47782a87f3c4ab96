//! Coupling stage: natural modes of the folded chain by component mode
//! synthesis (the paper's Section II.A, Eqs. 3–10; Dowell & Tang, Ch. 10).
//!
//! # Frames and signs
//! Every component k has its own frame ζηξ (ζ = x streamwise aft, η spanwise
//! in its plane, ξ its normal), rotated about the streamwise x-axis by its
//! absolute fold angle θ_k (Eqs. 1–2, [`crate::geometry`]). The structure
//! stage gives the transverse deflection w_k along +ξ_k and the slopes
//! ∂w_k/∂ζ, ∂w_k/∂η. The right-hand rotation of plate k about +ζ_k is
//! +∂w_k/∂η_k; since every ζ_k is the global +x and every hinge line is
//! streamwise, this is also plate k's rotation about the hinge axis, in the
//! same sense for every component, whatever the fold angles.
//!
//! Components are placed as the rigid folded plates they are
//! ([`crate::geometry`]): C hangs at B's own outboard leading edge, not at the
//! paper's Eq. (2) x-offset `(l_A + l_B cos θ_B) tan β0`, which slides it
//! along the projected span (docs/duke.md; 2.4 cm apart for the duke case
//! at θ_B = 30°). The synthesis only needs the attachment points in each
//! component's own frame, which both placements share; the global node
//! positions of [`shapes`] follow the rigid-plate placement.
//!
//! # Equations implemented
//! Generalized coordinates (Eq. 3): the kept modes of every component —
//! `modes.component_modes` elastic modes, plus the three rigid-body modes
//! (heave, pitch, roll) of each free component — stacked as
//! `q = {a, b, c, …}` (block offsets [`SystemModes::offsets`]). With the
//! component modes mass-normalised (unit modal mass, the paper's convention):
//!
//! - Eq. (4): `T = ½ q̇ᵀ M_qq q̇`, `M_qq = I`;
//! - Eq. (5): `V = ½ qᵀ K_qq q`,
//!   `K_qq = diag(ω_i²) + Σ_hinges Σ_j K_j g_j g_jᵀ`, where
//!   `g_j · q = ∂w_k/∂η_k(P_j) − ∂w_{k−1}/∂η_{k−1}(P_j)` is the relative
//!   rotation about the hinge line at attachment point P_j [rad] (the paper's
//!   V_{A−B}, V_{B−C} terms) and K_j the torsional stiffness of that point
//!   [N m/rad];
//! - Eq. (7): one displacement constraint per attachment point,
//!   `c_j · q = 0`, in one of two forms ([`HingeConstraint`]):
//!   - [`HingeConstraint::Paper`] (default, Eq. 7 as printed):
//!     `w_{k−1}(P) cos θ_{k−1} − w_k(P) cos θ_k = 0` (θ_A = 0): the vertical
//!     (z) components of the two transverse displacements agree; the
//!     horizontal mismatch `w_{k−1} sin θ_{k−1} − w_k sin θ_k` along y is
//!     left free.
//!   - [`HingeConstraint::Projected`]:
//!     `w_{k−1}(P) cos(θ_k − θ_{k−1}) − w_k(P) = 0`: the outboard plate's
//!     normal displacement is the projection of the inboard plate's
//!     displacement vector `w_{k−1} n_{k−1}` on `n_k`, i.e. the in-plane
//!     part is taken up by (massless) in-plane motion of the outboard plate.
//!
//!   Neither is exact: the plates carry no in-plane degrees of freedom, so a
//!   displacement of the hinge line of a folded pair cannot be continuous as
//!   a 3-D vector (the two normals are not parallel). The two forms agree
//!   when θ_k = θ_{k−1}; at θ_{k−1} = 0 they give `w_k = w_{k−1} / cos θ_k`
//!   (Paper) against `w_k = w_{k−1} cos θ_k` (Projected). The paper's form
//!   degenerates as θ_k → 90° (the case validation excludes |θ| ≥ 90°).
//! - Eqs. (8)–(9): Lagrange multipliers λ enforce `C q = 0`. We eliminate
//!   them exactly: `q = Z p` with Z an orthonormal basis of the null space
//!   of C (full SVD of the row-normalised C, rank by a relative tolerance,
//!   [`null_space`], [`CouplingParams::rank_tolerance`]), so redundant or
//!   nearly dependent constraints (dense attachment points) only lower the
//!   rank, never fail or lock the system. Eq. (9) with Q = 0 becomes the symmetric
//!   eigenproblem `(Zᵀ K_qq Z) v = Ω² v` (`Zᵀ M_qq Z = I`), and the system
//!   modes are `Π = Z V`, mass-orthonormal (`Πᵀ M_qq Π = I`, μ_i = 1) and
//!   satisfying `C Π = 0`.
//! - Eq. (10): the truncated modal model `μ ν̈ + 2 Ω ξ μ ν̇ + Ω² μ ν = Πᵀ Q`
//!   with the R lowest system modes ([`SystemModes::truncated`]).
//!
//! A hinge without stiffness is a mechanism: a system mode at zero
//! frequency, reported as such ([`SystemModes::mechanism`]), not an error.
//! A near-rigid hinge (K_j up to 1e15 N m/rad and beyond) converges to the
//! rigid-hinge limit: the spring-on-a-truncated-basis modes it creates
//! (Ω² ≈ K_j |g_j|²) are split off and the rest of Eq. (9) is re-solved on
//! its own scale ([`split_eigen`]).
//! The rigid-body modes of a chain whose first component is free are
//! reported the same way.
//!
//! # The converged formulation (issue 13)
//! Selected in the case (`modes.synthesis`, `hinge.pad_width`,
//! `hinge.kinematics`; the embedded duke case keeps the paper's choices):
//! - the component bases are augmented by residual-flexibility attachment
//!   modes at every interface functional ([`crate::structure::attachment`],
//!   [`basis_options`]); the augmented bases are still mass-normalised with
//!   diagonal modal stiffness, so Eqs. (4)–(5) and everything above hold
//!   unchanged;
//! - attachments become pads, their translations tied at Gauss points and
//!   their springs on the pad-averaged rotation ([`interface`]);
//! - `"3d"` kinematics replaces Eq. (7) by full 3-D displacement continuity
//!   at each tie point, with the in-plane rigid modes of free components.
//!
//! The component modes are computed once per plate; [`synthesize`] only
//! samples them at the attachment points, so a change of fold angle or hinge
//! stiffness never recomputes a plate (the paper's point; with residual
//! flexibility a change of attachment points or pad width recomputes the
//! attachment modes of the two plates of that hinge; see
//! [`crate::pipeline::study_modes`]).
//!
//! System mode shapes in the global frame (for plotting and the aerodynamic
//! stage) are in [`shapes`].
//!
//! # Symbols
//! | symbol | meaning | unit |
//! |---|---|---|
//! | q | stacked component modal coordinates | √kg m (unit modal mass) |
//! | ω_i | component natural frequencies | rad/s |
//! | K_j | torsional stiffness at attachment point j | N m/rad |
//! | g_j | relative hinge rotation per unit q | 1/√kg |
//! | C | constraint matrix of Eq. (7), one row per attachment point | 1/√kg (m per √kg m) |
//! | Z | orthonormal null-space basis of C | - |
//! | Ω_i, Π_i | system natural frequencies and modes | rad/s, - |
//! | μ_i | system modal mass (= 1) | kg (per unit ν²) |
//! | ξ | modal damping ratio | - |
//! | R | system modes kept in Eq. (10) | - |

use faer::{Mat, Side};

use crate::error::{Error, Result};
use crate::geometry::Geometry;
use crate::structure::{BasisOptions, LinearFunctional, PlateMesh, PlateModes};

pub mod interface;
pub mod shapes;

pub use interface::{
    HingeKinematics, Pad, Synthesis, component_functionals, hinge_breakpoints, hinge_pads,
    pad_functionals,
};

pub use shapes::{ComponentShape, ModeShape3d, mode_shape_3d, sample_system_modes};

/// Form of the hinge displacement constraint (Eq. 7); see the module doc.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum HingeConstraint {
    /// Eq. (7) as printed: `w_{k−1} cos θ_{k−1} = w_k cos θ_k` (vertical
    /// components agree). Default.
    #[default]
    Paper,
    /// `w_k = w_{k−1} cos(θ_k − θ_{k−1})`: the normal component of the
    /// inboard displacement vector on the outboard plate (kinematically
    /// consistent when the outboard plate's in-plane motion is free and
    /// massless). A model variant for sensitivity studies.
    Projected,
}

/// Solver knobs of the synthesis (tuning apart from physics).
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingParams {
    /// Singular values of the row-normalised constraint matrix below
    /// `rank_tolerance · σ_max` count as zero (dependent constraints) [-].
    /// Default 1e-3.
    ///
    /// Why not a round-off level such as 1e-10: the constraints act on a
    /// truncated modal basis. As attachment points become dense, the rows
    /// sample ever finer detail of the kept mode shapes along the hinge
    /// line, and the singular values decay smoothly without a gap (duke,
    /// 10 modes per component: 1 … 1e-2 … 1e-6 … 1e-9); counting all of
    /// them as independent constrains every combination the two bases
    /// cannot match exactly and locks the system (with 20 points per hinge
    /// only 2 system modes survive). A cut at 1e-3 enforces the constraints
    /// in the subspace the kept modes resolve (a truncated-SVD elimination),
    /// which converges as points are added (tests/consistency/coupling_attachment_density.rs).
    /// The duke case's 5 + 3 points have all singular values above 1e-2, so
    /// there Eq. (7) is enforced exactly either way.
    pub rank_tolerance: f64,
    /// A system mode with `Ω² ≤ mechanism_tolerance · λ_max` (λ_max the
    /// largest eigenvalue of the reduced stiffness `Zᵀ K_qq Z`) is a
    /// zero-frequency mode (mechanism or rigid-body motion), reported with
    /// Ω = 0 [-]. The eigen-solver's rounding of Ω² is ≈ ε λ_max, so the
    /// default 1e-11 (≈ 5·10⁴ ε) separates rounding from any physical mode
    /// more than 3·10⁻⁶ times the highest system frequency. Default 1e-11.
    pub mechanism_tolerance: f64,
    /// Form of the Eq. (7) constraint for [`HingeKinematics::Vertical`]
    /// hinges. Default [`HingeConstraint::Paper`].
    pub constraint: HingeConstraint,
    /// Gauss tie points per pad of non-zero width (1..=4; see
    /// [`interface`]): where the translations are tied over the pad.
    /// Default 3.
    pub pad_tie_points: usize,
}

impl Default for CouplingParams {
    fn default() -> Self {
        CouplingParams {
            rank_tolerance: 1e-3,
            mechanism_tolerance: 1e-11,
            constraint: HingeConstraint::Paper,
            pad_tie_points: 3,
        }
    }
}

/// Offsets of each component's block in the stacked coordinates q.
fn block_offsets(components: &[PlateModes]) -> Vec<usize> {
    let mut off = Vec::with_capacity(components.len() + 1);
    let mut n = 0;
    for c in components {
        off.push(n);
        n += c.n_modes();
    }
    off.push(n);
    off
}

/// The coupled structural model: modal matrices, constraints, system modes.
#[derive(Debug, Clone)]
pub struct SystemModes {
    /// Offset of each component's block in q; `offsets[k]..offsets[k + 1]`
    /// are component k's modes, the last entry is N_ABC.
    pub offsets: Vec<usize>,
    /// K_qq of Eq. (5) (N_ABC × N_ABC), symmetric [1/s²] (unit modal mass).
    pub K_qq: Mat<f64>,
    /// Constraint matrix C of Eq. (7), one row per attachment point, hinges
    /// in chain order (N_points × N_ABC).
    pub C: Mat<f64>,
    /// Rank of C (independent constraints).
    pub constraint_rank: usize,
    /// Ω_i, all N_ABC − rank system natural frequencies, ascending [rad/s];
    /// exactly 0 for zero-frequency modes.
    pub omega: Vec<f64>,
    /// Whether each system mode is a zero-frequency mode: a mechanism (a
    /// hinge without stiffness) or a rigid-body motion of a free chain.
    pub mechanism: Vec<bool>,
    /// Π (N_ABC × n_system): system mode r is column r, mass-orthonormal
    /// (`Πᵀ Π = I`), `C Π = 0`; sign: the largest |entry| positive.
    pub Pi: Mat<f64>,
    /// The rows g_j of Eq. (5), one per attachment point in chain order
    /// (N_points × N_ABC): `g_j · q` is the relative (pad-averaged)
    /// rotation about the hinge line at attachment j, outboard − inboard
    /// [rad per unit q], the angle its spring K_j acts on.
    pub hinge_rotation: Mat<f64>,
    /// For each row of [`SystemModes::hinge_rotation`]: the index k of the
    /// component whose `hinge` it belongs to and the attachment point j
    /// (`components[k].hinge.points[j]`).
    pub hinge_points: Vec<(usize, usize)>,
}

impl SystemModes {
    /// Ω_i / 2π [Hz].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Number of system modes (N_ABC − rank C).
    pub fn n_modes(&self) -> usize {
        self.omega.len()
    }

    /// Number of zero-frequency modes (mechanisms, rigid-body motions).
    pub fn n_mechanisms(&self) -> usize {
        self.mechanism.iter().filter(|&&m| m).count()
    }

    /// Number of components in the chain.
    pub fn n_components(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The coefficients of component `k`'s modes in system mode `r` (the
    /// rows `offsets[k]..offsets[k + 1]` of column r of Π).
    pub fn component_block(&self, k: usize, r: usize) -> Vec<f64> {
        (self.offsets[k]..self.offsets[k + 1])
            .map(|i| self.Pi[(i, r)])
            .collect()
    }

    /// Eq. (10) with the R lowest system modes and modal damping ratio ξ.
    ///
    /// Errors: [`Error::Input`] at `modes.system_modes` when R is 0 or more
    /// than the system modes available.
    pub fn truncated(&self, R: usize, damping_ratio: f64) -> Result<ModalModel> {
        if R == 0 || R > self.n_modes() {
            return Err(Error::input(
                "modes.system_modes",
                format!(
                    "must lie in 1..={} (the system modes available from the kept component modes), got {R}",
                    self.n_modes()
                ),
            ));
        }
        let omega = self.omega[..R].to_vec();
        Ok(ModalModel {
            mass: vec![1.0; R],
            damping: omega.iter().map(|w| 2.0 * w * damping_ratio).collect(),
            stiffness: omega.iter().map(|w| w * w).collect(),
            omega,
            Pi: self.Pi.subcols(0, R).to_owned(),
        })
    }
}

/// The truncated structural model of Eq. (10), diagonal in ν.
#[derive(Debug, Clone)]
pub struct ModalModel {
    /// Ω_i [rad/s].
    pub omega: Vec<f64>,
    /// μ_i (= 1) [kg per unit ν²].
    pub mass: Vec<f64>,
    /// 2 Ω_i ξ μ_i [1/s].
    pub damping: Vec<f64>,
    /// Ω_i² μ_i [1/s²].
    pub stiffness: Vec<f64>,
    /// The kept columns of Π (N_ABC × R).
    pub Pi: Mat<f64>,
}

/// Component mode synthesis of the chain (Eqs. 3–9).
///
/// `components[k]` are the modes of component k in its frame ζηξ (from the
/// structure stage, unit modal mass); `geometry` places the hinges and gives
/// the fold angles [rad]. Changing a hinge stiffness, an attachment point or
/// a fold angle only re-runs this function, never the plates.
///
/// A single component (no hinge) gives its own modes back (Π = I).
///
/// Errors: [`Error::Input`] when the number of mode sets does not match the
/// geometry (`"components"`) or an attachment point is off its plate
/// (`components[k].hinge.points[j]`); [`Error::Numerical`] if the SVD or the
/// symmetric eigen-solve fails.
pub fn synthesize(
    geometry: &Geometry,
    components: &[PlateModes],
    params: &CouplingParams,
) -> Result<SystemModes> {
    if components.len() != geometry.components.len() {
        return Err(Error::input(
            "components",
            format!(
                "{} component mode sets for {} components",
                components.len(),
                geometry.components.len()
            ),
        ));
    }
    let offsets = block_offsets(components);
    let n = offsets[components.len()];
    // Eqs. (4)-(5): unit modal mass, diagonal modal stiffness ω².
    let modal_stiffness: Vec<f64> = components
        .iter()
        .flat_map(|c| c.omega.iter().map(|w| w * w))
        .collect();
    let mut springs: Vec<Spring> = Vec::new();
    let pads = interface_pads(geometry, components, params);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut g_rows: Vec<Vec<f64>> = Vec::new();
    let mut hinge_points = Vec::new();
    for (h, hp) in geometry.hinges.iter().zip(&pads) {
        let (ki, ko) = (h.inboard, h.outboard);
        let (th_i, th_o) = (
            geometry.components[ki].fold_angle,
            geometry.components[ko].fold_angle,
        );
        // Coefficients of w_{k-1} and w_k in a vertical constraint row.
        let (c_in, c_out) = match params.constraint {
            HingeConstraint::Paper => (th_i.cos(), th_o.cos()),
            HingeConstraint::Projected => ((th_o - th_i).cos(), 1.0),
        };
        let (ci, co) = (&components[ki], &components[ko]);
        let (oi, oo) = (offsets[ki], offsets[ko]);
        for (j, pad) in hp.iter().enumerate() {
            let at_i = |f: &LinearFunctional| values(ci, f, ko, j);
            let at_o = |f: &LinearFunctional| values(co, f, ko, j);
            let fi = pad_functionals(h, interface::Side::Inboard, pad);
            let fo = pad_functionals(h, interface::Side::Outboard, pad);
            // g: relative (pad-averaged) rotation about the hinge line,
            // outboard − inboard (Eq. 5).
            let gi = at_i(&fi.rotation)?;
            let go = at_o(&fo.rotation)?;
            let mut g_row = vec![0.0; n];
            for (x, v) in g_row[oi..oi + gi.len()].iter_mut().zip(&gi) {
                *x = -v;
            }
            g_row[oo..oo + go.len()].copy_from_slice(&go);
            g_rows.push(g_row);
            hinge_points.push((ko, j));
            if h.stiffness != 0.0 {
                let mut index = Vec::with_capacity(gi.len() + go.len());
                let mut g = Vec::with_capacity(gi.len() + go.len());
                index.extend((0..gi.len()).map(|i| oi + i));
                g.extend(gi.iter().map(|v| -v));
                index.extend((0..go.len()).map(|i| oo + i));
                g.extend(go.iter().copied());
                springs.push(Spring {
                    stiffness: h.stiffness,
                    index,
                    g,
                });
            }
            // A constraint row `inboard · q_in − outboard · q_out = 0`.
            let mut push = |a: &[f64], b: &[f64]| {
                let mut r = vec![0.0; n];
                r[oi..oi + a.len()].copy_from_slice(a);
                for (x, v) in r[oo..oo + b.len()].iter_mut().zip(b) {
                    *x = -v;
                }
                rows.push(r);
            };
            let comb = |a: f64, x: &[f64], b: f64, y: &[f64]| -> Vec<f64> {
                x.iter().zip(y).map(|(p, q)| a * p + b * q).collect()
            };
            for (ti, to) in fi.ties.iter().zip(&fo.ties) {
                let (wi, wo) = (at_i(&ti[0])?, at_o(&to[0])?);
                match h.kinematics {
                    HingeKinematics::Vertical => {
                        // Eq. (7): c_in w_{k-1}(P_j) − c_out w_k(P_j) = 0.
                        let a: Vec<f64> = wi.iter().map(|v| c_in * v).collect();
                        let b: Vec<f64> = wo.iter().map(|v| c_out * v).collect();
                        push(&a, &b);
                    }
                    HingeKinematics::ThreeD => {
                        // Global displacement R_x(θ) (u_ζ, u_η, w), each component.
                        let (zi, ei) = (at_i(&ti[1])?, at_i(&ti[2])?);
                        let (zo, eo) = (at_o(&to[1])?, at_o(&to[2])?);
                        let (si, cs_i) = th_i.sin_cos();
                        let (so, cs_o) = th_o.sin_cos();
                        push(&zi, &zo);
                        push(&comb(cs_i, &ei, -si, &wi), &comb(cs_o, &eo, -so, &wo));
                        push(&comb(si, &ei, cs_i, &wi), &comb(so, &eo, cs_o, &wo));
                    }
                }
            }
            if let (Some(ri), Some(ro)) = (&fi.point_rotation, &fo.point_rotation) {
                // Rotation vector (∂w/∂η, −∂w/∂ζ, ψ) in the plate frame; tie
                // its global y and z components at the point.
                let (di, pi) = (at_i(&ri[0])?, at_i(&ri[1])?);
                let (d_o, po) = (at_o(&ro[0])?, at_o(&ro[1])?);
                let (si, cs_i) = th_i.sin_cos();
                let (so, cs_o) = th_o.sin_cos();
                push(&comb(-cs_i, &di, -si, &pi), &comb(-cs_o, &d_o, -so, &po));
                push(&comb(-si, &di, cs_i, &pi), &comb(-so, &d_o, cs_o, &po));
            }
        }
    }
    let K = stiffness_matrix(&modal_stiffness, &springs);
    let C = Mat::<f64>::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let (Z, rank) = null_space(&C, params.rank_tolerance)?;
    if Z.ncols() == 0 {
        return Err(Error::Singular {
            what: "the hinge constraints (Eq. 7) leave no degree of freedom".into(),
        });
    }
    // λ_ref: the largest component eigenvalue ω², the scale of K_qq without
    // springs (Zᵀ diag(ω²) Z ≤ λ_ref since Z is orthonormal).
    let lambda_ref = modal_stiffness.iter().fold(0.0f64, |a, &x| a.max(x));
    let pairs = split_eigen(&Z, &K, &modal_stiffness, &springs, lambda_ref, params)?;
    let m = pairs.len();
    let mut omega = Vec::with_capacity(m);
    let mut mechanism = Vec::with_capacity(m);
    let mut Pi = Mat::<f64>::zeros(n, m);
    for (col, pair) in pairs.into_iter().enumerate() {
        omega.push(if pair.mechanism {
            0.0
        } else {
            pair.lambda.sqrt()
        });
        mechanism.push(pair.mechanism);
        let mut v = pair.vector;
        // Deterministic sign: the largest |entry| (first within 1e-9) positive.
        let vmax = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if let Some(x) = v.iter().find(|x| x.abs() >= (1.0 - 1e-9) * vmax)
            && *x < 0.0
        {
            v.iter_mut().for_each(|x| *x = -*x);
        }
        for (i, x) in v.into_iter().enumerate() {
            Pi[(i, col)] = x;
        }
    }
    Ok(SystemModes {
        offsets,
        K_qq: K,
        C,
        constraint_rank: rank,
        omega,
        mechanism,
        Pi,
        hinge_rotation: Mat::from_fn(g_rows.len(), n, |i, j| g_rows[i][j]),
        hinge_points,
    })
}

/// One torsional spring of Eq. (5): `K_j g_j g_jᵀ` with `g_j · q` the
/// relative hinge rotation at attachment point j [rad], `g_j` given on the
/// coordinates `index` (the two components of the hinge).
struct Spring {
    /// K_j [N m/rad].
    stiffness: f64,
    /// Positions in q of the entries of `g`.
    index: Vec<usize>,
    /// The non-zero entries of g_j [1/√kg].
    g: Vec<f64>,
}

impl Spring {
    /// `g_jᵀ X` for the columns of X (N_ABC × m) [rad per unit coordinate].
    fn rotations(&self, X: &Mat<f64>) -> Vec<f64> {
        (0..X.ncols())
            .map(|c| {
                self.index
                    .iter()
                    .zip(&self.g)
                    .map(|(&i, g)| g * X[(i, c)])
                    .sum()
            })
            .collect()
    }
}

/// K_qq of Eq. (5): `diag(ω²) + Σ_j K_j g_j g_jᵀ` [1/s²].
fn stiffness_matrix(modal_stiffness: &[f64], springs: &[Spring]) -> Mat<f64> {
    let n = modal_stiffness.len();
    let mut K = Mat::<f64>::from_fn(n, n, |i, j| if i == j { modal_stiffness[i] } else { 0.0 });
    for s in springs {
        for (a, &ia) in s.index.iter().enumerate() {
            for (b, &ib) in s.index.iter().enumerate() {
                K[(ia, ib)] += s.stiffness * (s.g[a] * s.g[b]);
            }
        }
    }
    K
}

/// `Xᵀ K_qq X` formed term by term, `Xᵀ diag(ω²) X + Σ_j K_j (g_jᵀX)ᵀ(g_jᵀX)`,
/// so that a stiff spring contributes its (small) energy on X without the
/// cancellation of forming K_qq first.
fn projected_stiffness(X: &Mat<f64>, modal_stiffness: &[f64], springs: &[Spring]) -> Mat<f64> {
    let m = X.ncols();
    let mut H = Mat::<f64>::from_fn(m, m, |a, b| {
        (0..X.nrows())
            .map(|i| X[(i, a)] * modal_stiffness[i] * X[(i, b)])
            .sum()
    });
    for s in springs {
        let r = s.rotations(X);
        for a in 0..m {
            for b in 0..m {
                H[(a, b)] += s.stiffness * r[a] * r[b];
            }
        }
    }
    symmetrize(&H)
}

/// An eigenpair of Eq. (9) in q: Ω² [1/s²], Π column, zero-frequency flag.
struct EigenPair {
    lambda: f64,
    vector: Vec<f64>,
    mechanism: bool,
}

/// Eigenvalues above `STIFF_SPLIT · λ_ref` (λ_ref the largest component ω²)
/// can only come from hinge springs: frequencies 100× the highest kept
/// component frequency, the spring-on-a-truncated-basis modes of a
/// near-rigid hinge.
const STIFF_SPLIT: f64 = 1e4;

/// Eq. (9) on the null space Z, `(Zᵀ K_qq Z) v = Ω² v`, ascending, accurate
/// in relative terms for every hinge stiffness from 0 to rigid.
///
/// A dense symmetric eigen-solve is accurate to ≈ ε λ_max in absolute
/// terms. A near-rigid hinge (K_j → ∞) puts λ_max at K_j |g_j|², so the low
/// modes would lose all their digits (K = 1e10 N m/rad on duke: λ_max ≈
/// 4·10¹⁶ s⁻², absolute error ≈ 10 s⁻² against Ω₁² ≈ 540 s⁻²) and the
/// mechanism test, relative to λ_max, would call them zero. So when the
/// spectrum has a stiff part (above `STIFF_SPLIT · λ_ref`), its computed
/// eigenvectors are kept and the soft part is re-solved by Rayleigh–Ritz on
/// the computed soft subspace X, with `Xᵀ K_qq X` formed term by term
/// ([`projected_stiffness`]). The subspace is accurate to ≈ ε λ_max / gap
/// ≈ ε, so the soft eigenvalues are accurate to ≈ ε times their own scale
/// and converge to the rigid-hinge limit as K_j → ∞.
///
/// Zero-frequency modes (mechanisms, rigid-body motion): `Ω² ≤
/// mechanism_tolerance · λ_max` of the matrix they were solved from (the
/// soft problem when there is a stiff part).
fn split_eigen(
    Z: &Mat<f64>,
    K: &Mat<f64>,
    modal_stiffness: &[f64],
    springs: &[Spring],
    lambda_ref: f64,
    params: &CouplingParams,
) -> Result<Vec<EigenPair>> {
    let (values, vectors) = symmetric_eigen(&symmetrize(&(Z.transpose() * K * Z)))?;
    let X = Z * &vectors;
    let m = values.len();
    let n_soft = values
        .iter()
        .filter(|&&l| l <= STIFF_SPLIT * lambda_ref)
        .count();
    let pairs_of = |values: &[f64], X: &Mat<f64>, offset: usize| -> Vec<EigenPair> {
        let lam_max = values.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        values
            .iter()
            .enumerate()
            .map(|(c, &lambda)| EigenPair {
                lambda,
                vector: (0..X.nrows()).map(|i| X[(i, offset + c)]).collect(),
                // Round-off can push a mechanism's Ω² slightly negative.
                mechanism: lambda <= params.mechanism_tolerance * lam_max,
            })
            .collect()
    };
    if n_soft == m || n_soft == 0 {
        return Ok(pairs_of(&values, &X, 0));
    }
    let Xs = X.subcols(0, n_soft).to_owned();
    let (soft_values, soft_vectors) =
        symmetric_eigen(&projected_stiffness(&Xs, modal_stiffness, springs))?;
    let mut pairs = pairs_of(&soft_values, &(&Xs * &soft_vectors), 0);
    pairs.extend(
        pairs_of(&values, &X, 0)
            .into_iter()
            .skip(n_soft)
            .map(|p| EigenPair {
                mechanism: false,
                ..p
            }),
    );
    Ok(pairs)
}

/// Eigenvalues (ascending) and eigenvectors (columns, in that order) of a
/// symmetric matrix.
///
/// Errors: [`Error::Numerical`] if the solver fails or an eigenvalue is not
/// finite.
fn symmetric_eigen(A: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let evd = A
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numerical {
            what: format!("system eigenproblem (Eq. 9): {e:?}"),
        })?;
    let s = evd.S().column_vector();
    let U = evd.U();
    let mut order: Vec<usize> = (0..A.nrows()).collect();
    order.sort_by(|&a, &b| s[a].total_cmp(&s[b]));
    let values: Vec<f64> = order.iter().map(|&j| s[j]).collect();
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical {
            what: "non-finite system eigenvalue (Eq. 9)".into(),
        });
    }
    let vectors = Mat::from_fn(A.nrows(), A.ncols(), |i, c| U[(i, order[c])]);
    Ok((values, vectors))
}

/// A functional on every mode of one component; an off-plate point is an
/// input error naming `components[hinge_owner].hinge.points[j]`.
fn values(
    modes: &PlateModes,
    f: &LinearFunctional,
    hinge_owner: usize,
    j: usize,
) -> Result<Vec<f64>> {
    modes.functional_values(f).map_err(|e| match e {
        Error::Input { reason, .. } => Error::input(
            format!("components[{hinge_owner}].hinge.points[{j}]"),
            format!("attachment point off the plate: {reason}"),
        ),
        other => other,
    })
}

/// The pads of every hinge of `geometry` (in hinge order), discretised on
/// the meshes of the component bases ([`interface::hinge_pads`]).
pub fn interface_pads(
    geometry: &Geometry,
    components: &[PlateModes],
    params: &CouplingParams,
) -> Vec<Vec<Pad>> {
    let meshes: Vec<&PlateMesh> = components.iter().map(|c| &c.mesh).collect();
    interface_pads_on(geometry, &meshes, params)
}

/// [`interface_pads`] from the component meshes alone (before any basis exists).
pub fn interface_pads_on(
    geometry: &Geometry,
    meshes: &[&PlateMesh],
    params: &CouplingParams,
) -> Vec<Vec<Pad>> {
    geometry
        .hinges
        .iter()
        .map(|h| {
            let bp = hinge_breakpoints(meshes[h.inboard], meshes[h.outboard]);
            hinge_pads(h, &bp, params.pad_tie_points)
        })
        .collect()
}

/// The component basis options of component `k` for `synthesis`: the
/// residual-flexibility attachment loads of every hinge it sits on
/// ([`interface::component_functionals`]) and, when a hinge on it is 3-D,
/// its in-plane rigid modes.
pub fn basis_options(
    geometry: &Geometry,
    meshes: &[&PlateMesh],
    k: usize,
    synthesis: Synthesis,
    params: &CouplingParams,
) -> BasisOptions {
    let inplane_rigid = geometry
        .hinges
        .iter()
        .any(|h| (h.inboard == k || h.outboard == k) && h.kinematics == HingeKinematics::ThreeD);
    let attachments = match synthesis {
        Synthesis::FreeInterface => Vec::new(),
        Synthesis::ResidualFlexibility => {
            let pads = interface_pads_on(geometry, meshes, params);
            component_functionals(&geometry.hinges, &pads, k)
        }
    };
    BasisOptions {
        inplane_rigid,
        attachments,
    }
}

/// ½ (A + Aᵀ).
fn symmetrize(A: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(A.nrows(), A.ncols(), |i, j| 0.5 * (A[(i, j)] + A[(j, i)]))
}

/// Orthonormal basis Z of the null space of C (n × (n − rank)) and the rank
/// of C.
///
/// Each row of C is first scaled to unit norm (zero rows are left alone and
/// count for nothing), so the rank decision is independent of the modal
/// normalisation; then the full SVD `C = U S Vᵀ` gives the rank as the
/// number of singular values above `tol · σ_max`, and Z as the trailing
/// `n − rank` right singular vectors. Redundant or nearly dependent rows
/// therefore only lower the rank. With no rows, Z = I.
///
/// Errors: [`Error::Numerical`] if the SVD fails.
pub fn null_space(C: &Mat<f64>, tol: f64) -> Result<(Mat<f64>, usize)> {
    let (m, n) = (C.nrows(), C.ncols());
    if m == 0 {
        return Ok((Mat::identity(n, n), 0));
    }
    let svd = row_normalised(C).svd().map_err(|e| Error::Numerical {
        what: format!("SVD of the hinge constraint matrix (Eq. 7): {e:?}"),
    })?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0f64, f64::max);
    let rank = if smax == 0.0 {
        0
    } else {
        (0..s.nrows()).filter(|&i| s[i] > tol * smax).count()
    };
    let V = svd.V();
    Ok((V.subcols(rank, n - rank).to_owned(), rank))
}

/// C with each non-zero row scaled to unit Euclidean norm.
fn row_normalised(C: &Mat<f64>) -> Mat<f64> {
    let (m, n) = (C.nrows(), C.ncols());
    let mut Cn = C.clone();
    for i in 0..m {
        let norm = (0..n).map(|j| C[(i, j)] * C[(i, j)]).sum::<f64>().sqrt();
        if norm > 0.0 {
            for j in 0..n {
                Cn[(i, j)] /= norm;
            }
        }
    }
    Cn
}

/// Singular values of the row-normalised constraint matrix, descending
/// (a diagnostic of how nearly dependent the attachment-point constraints
/// are; [`null_space`] counts those above `tol · σ_max`).
///
/// Errors: [`Error::Numerical`] if the SVD fails.
pub fn constraint_singular_values(C: &Mat<f64>) -> Result<Vec<f64>> {
    if C.nrows() == 0 {
        return Ok(Vec::new());
    }
    let svd = row_normalised(C).thin_svd().map_err(|e| Error::Numerical {
        what: format!("SVD of the hinge constraint matrix (Eq. 7): {e:?}"),
    })?;
    let s = svd.S().column_vector();
    Ok((0..s.nrows()).map(|i| s[i]).collect())
}

#[cfg(test)]
mod tests;
