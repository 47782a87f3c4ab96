//! The lattice as a discrete-time system in modal coordinates: the
//! operator of Eqs. (14) and (18) ([`AeroOperator`], with the wake's
//! delay-line layout [`WakeLayout`]) and its speed-independent products
//! ([`LatticeMap`]).
//!
//! With Δt = Δx/U the lattice equations do not depend on U in step units,
//! so everything O(n³) in the lattice size is done once per geometry
//! ([`LatticeMap::new`]): `M_a = −A⁻¹B`, `P_v = A⁻¹E_v`, `P_s = A⁻¹E_s` and
//! the force rows `F₊P_v`, `F₊P_s`, `F_g = F₊M_a + F₋`.
//!
//! - Eq. (14): `A Γ⁺ + B Γ = E x⁺`, `E x = E_v ν̇ + U E_s ν` (Eq. 13: normal
//!   velocity ż + U ∂z/∂x at the collocation points, rows of wake equations
//!   zero);
//! - Eq. (18): `Πᵀ Q = ρU (F₊ Γ⁺ + F₋ Γ)` (Eq. 15's pressure with Δt = Δx/U
//!   carries the factor ρU/Δx; F± hold the panel areas, 1/Δx and the mode
//!   shapes at the vortex points: `F₊ = W P2`, `F₋ = W P1`).

use std::ops::Range;
use std::sync::{Arc, OnceLock};

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::error::{Error, Result};

use super::lattice::Lattice;
use super::unsteady::DiscreteSystem;

/// One strip's wake in the state vector: its wing elements and the delay
/// line of its wake elements 1 … N (Eq. 12's shedding, convection and
/// last-element rows, see `aero::unsteady`).
#[derive(Debug, Clone, PartialEq)]
pub struct WakeStrip {
    /// State indices of the strip's wing elements.
    pub wing: Range<usize>,
    /// State index of wake element 1 (shed at the trailing edge).
    pub first_wake: usize,
    /// Wake elements N ≥ 1.
    pub n_wake: usize,
}

/// Where the wing and the wake's delay line sit in the state: the wing
/// elements are `0 .. n_wing`, the wakes follow, strip by strip.
///
/// Built only by [`AeroOperator::new`] from a [`Lattice`], together with
/// the rows of \[A\], \[B\] it describes (Eq. 12's shedding, convection and
/// last-element rows), so its users — the transfer function — rely on it
/// without re-reading those rows.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeLayout {
    /// Wing elements M (the rows of the influence equations).
    pub(crate) n_wing: usize,
    /// Every strip's wake.
    pub(crate) strips: Vec<WakeStrip>,
    /// α of the last wake element (Hall's truncated wake) [-].
    pub(crate) relaxation: f64,
}

impl WakeLayout {
    /// The layout of `lattice`'s state.
    pub(crate) fn of(lattice: &Lattice) -> WakeLayout {
        WakeLayout {
            n_wing: lattice.n_wing(),
            strips: lattice
                .strips
                .iter()
                .map(|st| WakeStrip {
                    wing: st.wing(),
                    first_wake: st.first_wake,
                    n_wake: st.n_wake,
                })
                .collect(),
            relaxation: lattice.wake_relaxation,
        }
    }

    /// Wing elements M.
    pub fn n_wing(&self) -> usize {
        self.n_wing
    }

    /// Every strip's wing elements and wake.
    pub fn strips(&self) -> &[WakeStrip] {
        &self.strips
    }

    /// α of the last wake element [-].
    pub fn relaxation(&self) -> f64 {
        self.relaxation
    }

    /// \[A\] and \[B\] of Eq. (12) (n × n) with the influence rows
    /// `influence` (K, M × n, Eq. 11) on the wing and this layout's wake
    /// rows: shedding `Γ_w1⁺ + T_s⁺ − T_s = 0`, convection `Γ_wk⁺ −
    /// Γ_w(k−1) = 0` and Hall's last element `Γ_wN⁺ − Γ_w(N−1) − αΓ_wN = 0`
    /// ([`super::unsteady`]).
    pub(crate) fn matrices(&self, influence: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let (m, n) = (self.n_wing, influence.ncols());
        let mut a = Mat::<f64>::zeros(n, n);
        let mut b = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for i in 0..m {
                a[(i, j)] = influence[(i, j)];
            }
        }
        for st in &self.strips {
            let w1 = st.first_wake;
            a[(w1, w1)] = 1.0;
            for j in st.wing.clone() {
                a[(w1, j)] = 1.0;
                b[(w1, j)] = -1.0;
            }
            for k in 1..st.n_wake {
                a[(w1 + k, w1 + k)] = 1.0;
                b[(w1 + k, w1 + k - 1)] = -1.0;
            }
            let last = w1 + st.n_wake - 1;
            b[(last, last)] -= self.relaxation;
        }
        (a, b)
    }
}

/// The lattice of Eqs. (12)–(14) and (18) in modal coordinates without its
/// n × n matrices: the influence rows K of \[A\] and the wake's delay line
/// ([`WakeLayout`]) define \[A\] and \[B\]. What the transfer function
/// is built from ([`super::LatticeTransfer::new`]), and all that the dense
/// map needs to assemble them ([`LatticeSystem::operator`]).
#[derive(Debug, Clone)]
pub struct LatticeSystem {
    /// Streamwise element size Δx [m]; Δt = Δx/U.
    pub panel_length: f64,
    /// K (M × n) of Eq. (11), the wing rows of \[A\] [1/m].
    pub influence: Mat<f64>,
    /// Downwash per unit modal velocity (n × R, zero wake rows), as
    /// [`AeroOperator::E_velocity`].
    pub E_velocity: Mat<f64>,
    /// Downwash per unit ν and unit airspeed (n × R), as
    /// [`AeroOperator::E_slope`].
    pub E_slope: Mat<f64>,
    /// F₊ of Eq. (18) (R × n).
    pub F_next: Mat<f64>,
    /// F₋ of Eq. (18) (R × n).
    pub F_prev: Mat<f64>,
    /// The wake's delay line (the rows of \[A\], \[B\] below the wing).
    pub layout: WakeLayout,
}

impl LatticeSystem {
    /// The compact form of an operator that carries its wake layout (its
    /// wing rows of \[A\] as K; the wake rows are the layout's).
    ///
    /// Errors: [`Error::Input`] for an operator without a layout.
    pub fn from_operator(op: &AeroOperator) -> Result<LatticeSystem> {
        let layout = op.wake.clone().ok_or_else(|| {
            Error::input(
                "aero operator",
                "no wake layout (an operator not built from a lattice has no delay line to eliminate)",
            )
        })?;
        Ok(LatticeSystem {
            panel_length: op.panel_length,
            influence: op.A.subrows(0, layout.n_wing.min(op.A.nrows())).to_owned(),
            E_velocity: op.E_velocity.clone(),
            E_slope: op.E_slope.clone(),
            F_next: op.F_next.clone(),
            F_prev: op.F_prev.clone(),
            layout,
        })
    }

    /// The dense operator: \[A\], \[B\] assembled
    /// ([`WakeLayout::matrices`]).
    pub fn operator(&self) -> AeroOperator {
        let (A, B) = self.layout.matrices(&self.influence);
        AeroOperator {
            panel_length: self.panel_length,
            A,
            B,
            E_velocity: self.E_velocity.clone(),
            E_slope: self.E_slope.clone(),
            F_next: self.F_next.clone(),
            F_prev: self.F_prev.clone(),
            wake: Some(self.layout.clone()),
        }
    }

    /// Number of circulation unknowns n.
    pub fn n_gamma(&self) -> usize {
        self.influence.ncols()
    }

    /// Number of modes R.
    pub fn n_modes(&self) -> usize {
        self.E_velocity.ncols()
    }
}

/// What the aeroelastic stage needs from the lattice, in the system modal
/// coordinates ν of the R kept modes; independent of airspeed.
#[derive(Debug, Clone)]
pub struct AeroOperator {
    /// Streamwise element size Δx [m]; Δt = Δx/U.
    pub panel_length: f64,
    /// [A] of Eq. (14), n × n [1/m] (collocation rows: normal velocity per
    /// unit circulation; wake rows: shedding and convection, dimensionless).
    pub A: Mat<f64>,
    /// [B] of Eq. (14), n × n, same units.
    pub B: Mat<f64>,
    /// Downwash per unit modal velocity ν̇ (ż part of Eq. 13), n × R [m/s per unit ν̇].
    pub E_velocity: Mat<f64>,
    /// Downwash per unit ν and unit airspeed (the ∂z/∂x part of Eq. 13), n × R.
    pub E_slope: Mat<f64>,
    /// F₊ of Eq. (18), R × n [1/m²·… ]: Πᵀ Q = ρU (F₊ Γ⁺ + F₋ Γ).
    pub F_next: Mat<f64>,
    /// F₋ of Eq. (18), R × n.
    pub F_prev: Mat<f64>,
    /// The wake's delay-line layout behind \[A\] and \[B\], if the
    /// operator comes from a lattice ([`AeroOperator::new`]; the transfer
    /// function needs it). Changing \[A\] or \[B\] of such an operator
    /// changes the system the dense path solves but not the layout the
    /// transfer function assumes.
    pub wake: Option<WakeLayout>,
}

impl AeroOperator {
    /// The operator of Eqs. (14), (18) from the discrete lattice `d` of the
    /// sampled modes: `F₊ = W P2`, `F₋ = W P1` (Eq. 18), with the delay-line
    /// layout of `lattice`'s wakes.
    pub fn new(d: &DiscreteSystem, lattice: &Lattice) -> AeroOperator {
        AeroOperator {
            panel_length: d.dx,
            A: d.a.clone(),
            B: d.b.clone(),
            E_velocity: d.e_dot.clone(),
            E_slope: d.e_slope.clone(),
            F_next: &d.w_vortex * &d.p2,
            F_prev: &d.w_vortex * &d.p1,
            wake: Some(WakeLayout::of(lattice)),
        }
    }
}

/// `diag(T, T)` (2N × 2R): a modal basis acting on `(ν̇, Uν)` pairs.
pub(crate) fn modal_pair(T: &Mat<f64>) -> Mat<f64> {
    let (N, R) = (T.nrows(), T.ncols());
    Mat::<f64>::from_fn(2 * N, 2 * R, |i, j| {
        let (bi, ii) = if i < N { (0, i) } else { (1, i - N) };
        let (bj, jj) = if j < R { (0, j) } else { (1, j - R) };
        if bi == bj { T[(ii, jj)] } else { 0.0 }
    })
}

/// The lattice's own one-step map and its input and output products, all
/// speed independent in step units: what the dense Eq. (20) map and the
/// transfer function ([`super::transfer`]) are built from.
#[derive(Debug, Clone)]
pub struct LatticeMap {
    /// Δx [m].
    pub panel_length: f64,
    /// M_a = −A⁻¹B (n × n).
    pub Ma: Mat<f64>,
    /// A⁻¹E_v (n × R).
    pub Pv: Mat<f64>,
    /// A⁻¹E_s (n × R).
    pub Ps: Mat<f64>,
    /// F₊ P_v (R × R).
    pub FPv: Mat<f64>,
    /// F₊ P_s (R × R).
    pub FPs: Mat<f64>,
    /// F₊ M_a + F₋ (R × n).
    pub Fg: Mat<f64>,
    /// The operator itself (the Eq. 20 pencil, the transfer function).
    pub operator: AeroOperator,
}

/// An error naming `what` if `m` has a non-finite entry.
pub(crate) fn check_finite(m: &Mat<f64>, what: &str) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(Error::Numerical {
                    what: format!("non-finite entry in {what}"),
                });
            }
        }
    }
    Ok(())
}

impl LatticeMap {
    /// Factor A once (LU with partial pivoting) and form the products.
    ///
    /// Errors: [`Error::Singular`] if A is singular (a badly posed lattice),
    /// [`Error::Input`] for inconsistent shapes.
    pub fn new(op: &AeroOperator) -> Result<Self> {
        Self::from_operator(op.clone())
    }

    /// [`LatticeMap::new`], keeping `op` itself.
    pub fn from_operator(op: AeroOperator) -> Result<Self> {
        let n = op.A.nrows();
        let R = op.E_velocity.ncols();
        let shapes_ok = op.A.ncols() == n
            && op.B.nrows() == n
            && op.B.ncols() == n
            && op.E_velocity.nrows() == n
            && op.E_slope.nrows() == n
            && op.E_slope.ncols() == R
            && op.F_next.nrows() == R
            && op.F_prev.nrows() == R
            && op.F_next.ncols() == n
            && op.F_prev.ncols() == n;
        if !shapes_ok {
            return Err(Error::input("aero operator", "inconsistent matrix shapes"));
        }
        if !(op.panel_length.is_finite() && op.panel_length > 0.0) {
            return Err(Error::input("lattice.panel_length", "must be positive"));
        }
        let lu = op.A.partial_piv_lu();
        let solve = |b: &Mat<f64>| {
            let mut x = b.clone();
            lu.solve_in_place(x.as_mut());
            x
        };
        let Ma = -solve(&op.B);
        let Pv = solve(&op.E_velocity);
        let Ps = solve(&op.E_slope);
        check_finite(&Ma, "A⁻¹B (is the lattice matrix A singular?)").map_err(|_| {
            Error::Singular {
                what: "lattice matrix A of Eq. (14)".into(),
            }
        })?;
        // Residual check: a singular A gives garbage rather than inf with LU.
        let resid = &op.A * &Pv - &op.E_velocity;
        let scale = op.E_velocity.norm_l2().max(f64::MIN_POSITIVE);
        if resid.norm_l2() > 1e-6 * scale.max(op.A.norm_l2() * Pv.norm_l2() * 1e-9) {
            return Err(Error::Singular {
                what: "lattice matrix A of Eq. (14) (solve residual too large)".into(),
            });
        }
        let FPv = &op.F_next * &Pv;
        let FPs = &op.F_next * &Ps;
        let Fg = &op.F_next * &Ma + &op.F_prev;
        for (m, w) in [(&Pv, "A⁻¹E"), (&Ps, "A⁻¹E"), (&Fg, "F₊M_a + F₋")] {
            check_finite(m, w)?;
        }
        Ok(LatticeMap {
            panel_length: op.panel_length,
            Ma,
            Pv,
            Ps,
            FPv,
            FPs,
            Fg,
            operator: op,
        })
    }

    /// The same lattice in new modal coordinates ν with `q = T ν` (T: N × R, e.g. the system modes Π in the coordinates of the
    /// component modes): inputs map through T, generalized forces through
    /// Tᵀ. Costs O(n N R); `M_a` is reused, nothing is refactored.
    pub fn project(&self, T: &Mat<f64>) -> Result<LatticeMap> {
        if T.nrows() != self.n_modes() {
            return Err(Error::input(
                "modes",
                format!(
                    "a basis of {} rows for an operator of {} modes",
                    T.nrows(),
                    self.n_modes()
                ),
            ));
        }
        let Tt = T.transpose();
        let op = &self.operator;
        Ok(LatticeMap {
            panel_length: self.panel_length,
            Ma: self.Ma.clone(),
            Pv: &self.Pv * T,
            Ps: &self.Ps * T,
            FPv: Tt * &self.FPv * T,
            FPs: Tt * &self.FPs * T,
            Fg: Tt * &self.Fg,
            operator: AeroOperator {
                panel_length: op.panel_length,
                A: op.A.clone(),
                B: op.B.clone(),
                E_velocity: &op.E_velocity * T,
                E_slope: &op.E_slope * T,
                F_next: Tt * &op.F_next,
                F_prev: Tt * &op.F_prev,
                wake: op.wake.clone(),
            },
        })
    }

    /// Number of circulation unknowns n.
    pub fn n_gamma(&self) -> usize {
        self.Ma.nrows()
    }

    /// Number of structural modes R.
    pub fn n_modes(&self) -> usize {
        self.Pv.ncols()
    }

    /// Step Δt = Δx/U [s].
    pub fn dt(&self, speed: f64) -> f64 {
        self.panel_length / speed
    }

    /// `B_in = [P_v, P_s]` (n × 2R): the lattice response to `(ν̇, Uν)`.
    pub fn input_map(&self) -> Mat<f64> {
        let (n, R) = (self.n_gamma(), self.n_modes());
        Mat::<f64>::from_fn(n, 2 * R, |i, j| {
            if j < R {
                self.Pv[(i, j)]
            } else {
                self.Ps[(i, j - R)]
            }
        })
    }
}

/// Where a [`DenseLattice`] comes from.
#[derive(Debug, Clone)]
enum DenseSource {
    /// Assembled from the compact lattice ([`LatticeSystem::operator`]).
    System(Box<LatticeSystem>),
    /// Another dense lattice in coordinates q, projected by T (q = T ν).
    Projected(Arc<DenseLattice>, Mat<f64>),
    /// Given already built.
    Built(usize),
}

/// The dense one-step map of a lattice ([`LatticeMap`]: `M_a = −A⁻¹B`,
/// O(n³) work and n × n memory), built on first use and kept. The fast
/// sweep needs it only where its local root searches cannot decide; the
/// full-order sweep, the state space and the time march always.
#[derive(Debug, Clone)]
pub struct DenseLattice {
    source: DenseSource,
    map: OnceLock<Result<LatticeMap>>,
}

impl DenseLattice {
    /// The dense map of `system`, built when first asked for.
    pub fn new(system: LatticeSystem) -> DenseLattice {
        DenseLattice {
            source: DenseSource::System(Box::new(system)),
            map: OnceLock::new(),
        }
    }

    /// A map already built.
    pub fn from_map(map: LatticeMap) -> DenseLattice {
        DenseLattice {
            source: DenseSource::Built(map.n_modes()),
            map: OnceLock::from(Ok(map)),
        }
    }

    /// The map of `parent` in the coordinates ν with `q = T ν`
    /// ([`LatticeMap::project`] of the parent's map when first asked for;
    /// the parent's is built once for all its projections).
    ///
    /// Errors: [`Error::Input`] if T's rows are not the parent's modes.
    pub fn projected(parent: Arc<DenseLattice>, T: &Mat<f64>) -> Result<DenseLattice> {
        if T.nrows() != parent.n_modes() {
            return Err(Error::input(
                "modes",
                format!(
                    "a basis of {} rows for an operator of {} modes",
                    T.nrows(),
                    parent.n_modes()
                ),
            ));
        }
        Ok(DenseLattice {
            source: DenseSource::Projected(parent, T.clone()),
            map: OnceLock::new(),
        })
    }

    /// Number of modes of the map.
    pub fn n_modes(&self) -> usize {
        match &self.source {
            DenseSource::System(s) => s.n_modes(),
            DenseSource::Projected(_, T) => T.ncols(),
            DenseSource::Built(r) => *r,
        }
    }

    /// The map, built now if not yet (its error, if building fails, is
    /// kept and returned again).
    pub fn get(&self) -> Result<&LatticeMap> {
        self.map
            .get_or_init(|| match &self.source {
                DenseSource::System(s) => LatticeMap::from_operator(s.operator()),
                DenseSource::Projected(parent, T) => parent.get()?.project(T),
                DenseSource::Built(_) => Err(Error::Numerical {
                    what: "a built dense lattice without its map".into(),
                }),
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Whether the map has been built.
    pub fn is_built(&self) -> bool {
        self.map.get().is_some()
    }

    /// The map itself, built now if not yet.
    pub fn into_map(self) -> Result<LatticeMap> {
        self.get()?;
        match self.map.into_inner() {
            Some(m) => m,
            None => Err(Error::Numerical {
                what: "dense lattice map missing after it was built".into(),
            }),
        }
    }
}
