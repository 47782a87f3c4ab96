//! The lattice: strips, wing elements, wake elements and their counts.
//!
//! Each component is cut into `strips` spanwise strips of equal width
//! b = l / strips, bounded by the streamwise lines η = η₀ and η = η₁ of the
//! component frame. Strip s gets
//!
//! ```text
//!   n_s = round(c(η₀) / Δx)        (its inboard-edge chord over Δx, at least 1)
//! ```
//!
//! chordwise wing elements (docs/duke.md: this reproduces the paper's
//! 84 / 126 / 45 on the duke case) and `wake_panels` wake elements of
//! streamwise length Δx behind its trailing edge, in the component's own
//! plane. A wing element follows the true (swept, tapered) planform: its
//! corners divide the chords at η₀ and η₁ into n_s equal parts, so its
//! streamwise length is c(η)/n_s — exactly Δx on the inboard edge of the strip
//! when the chord fits the lattice, and within the strip's taper elsewhere.
//!
//! In element r (r = 0 … n_s − 1, leading edge first) the bound vortex lies on
//! the quarter-chord line ζ = LE(η) + (r + ¼) c(η)/n_s, the collocation point
//! at three-quarter chord ζ = LE(η̄) + (r + ¾) c(η̄)/n_s of the mid-strip
//! station η̄. Wake element k (k = 1 … N) has its vortex at
//! ζ = TE(η) + (k − ¾) Δx, so every vortex of a strip, wing and wake, is one
//! element length behind the previous one and the wake convects one element per
//! step Δt = Δx / U.
//!
//! State ordering (the paper's {Γ}, 951 entries for duke): all wing elements
//! first — component by component, strip by strip inboard to outboard, leading
//! edge to trailing edge — then all wake elements, strip by strip in the same
//! order, k = 1 … N.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::case::Case;
use crate::error::{Error, Result};
use crate::geometry::{Geometry, Vec3};

/// Lattice parameters of one case (physical inputs, not solver knobs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LatticeSpec {
    /// Δx, streamwise element size on wing and wake [m].
    pub panel_length: f64,
    /// α, relaxation factor of the last wake element (Hall) [-], in [0, 1].
    pub wake_relaxation: f64,
    /// Add the image of the whole lattice in the plane y = 0.
    pub mirror: bool,
    /// Spanwise strips per component.
    pub strips: Vec<usize>,
    /// Wake elements behind each strip, per component.
    pub wake_panels: Vec<usize>,
}

impl LatticeSpec {
    /// The lattice parameters of a validated case; `strips` and
    /// `wake_panels` are required here (the structure stage does not need
    /// them), and a missing one is an [`Error::Input`] naming its key.
    pub fn from_case(case: &Case) -> Result<LatticeSpec> {
        let mut strips = Vec::with_capacity(case.components.len());
        let mut wake_panels = Vec::with_capacity(case.components.len());
        for (i, c) in case.components.iter().enumerate() {
            let s = c.strips.ok_or_else(|| {
                Error::input(
                    format!("components[{i}].strips"),
                    "missing: required by the vortex lattice",
                )
            })?;
            let w = c.wake_panels.ok_or_else(|| {
                Error::input(
                    format!("components[{i}].wake_panels"),
                    "missing: required by the vortex lattice",
                )
            })?;
            strips.push(s);
            wake_panels.push(w);
        }
        Ok(LatticeSpec {
            panel_length: case.panel_length(),
            wake_relaxation: case.lattice.wake_relaxation,
            mirror: case.lattice.mirror,
            strips,
            wake_panels,
        })
    }
}

/// One spanwise strip of a component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Strip {
    /// Component index.
    pub component: usize,
    /// Strip index within the component (0 = inboard).
    pub index: usize,
    /// Inboard and outboard edges η₀, η₁ in the component frame [m].
    pub eta: [f64; 2],
    /// Width b = η₁ − η₀ [m].
    pub width: f64,
    /// Chord at the mid-strip station η̄ [m].
    pub chord: f64,
    /// Chordwise wing elements n_s.
    pub n_wing: usize,
    /// Wake elements N_s.
    pub n_wake: usize,
    /// State index of the first (leading-edge) wing element.
    pub first_wing: usize,
    /// State index of the first wake element (k = 1).
    pub first_wake: usize,
}

impl Strip {
    /// State indices of the strip's wing elements.
    pub fn wing(&self) -> Range<usize> {
        self.first_wing..self.first_wing + self.n_wing
    }
    /// State indices of the strip's wake elements.
    pub fn wake(&self) -> Range<usize> {
        self.first_wake..self.first_wake + self.n_wake
    }
}

/// One wing element: bound vortex at its quarter chord, collocation point at
/// its three-quarter chord. Points are global [m] unless named `local_*`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WingElement {
    /// Component index.
    pub component: usize,
    /// Index into [`Lattice::strips`].
    pub strip: usize,
    /// Chordwise row r (0 = leading edge).
    pub row: usize,
    /// Corners: inboard front, inboard aft, outboard aft, outboard front [m].
    pub corners: [Vec3; 4],
    /// Bound-vortex end points, inboard then outboard [m].
    pub vortex: [Vec3; 2],
    /// Midpoint of the bound vortex (where the element's force acts) [m].
    pub vortex_point: Vec3,
    /// Collocation point [m].
    pub collocation: Vec3,
    /// Unit normal ξ of the component plane (global).
    pub normal: Vec3,
    /// Collocation point (ζ, η) in the component frame [m].
    pub local_collocation: [f64; 2],
    /// Vortex point (ζ, η) in the component frame [m].
    pub local_vortex: [f64; 2],
    /// Planform area [m^2].
    pub area: f64,
    /// Spanwise width b [m].
    pub width: f64,
    /// Mean streamwise length area / b [m].
    pub length: f64,
}

/// One wake element: a spanwise vortex at its quarter point with trailing
/// legs, in the plane of its component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WakeElement {
    /// Component index.
    pub component: usize,
    /// Index into [`Lattice::strips`].
    pub strip: usize,
    /// k = 1 … N (1 = next to the trailing edge).
    pub k: usize,
    /// Vortex end points, inboard then outboard [m].
    pub vortex: [Vec3; 2],
    /// Corners: inboard front, inboard aft, outboard aft, outboard front [m].
    pub corners: [Vec3; 4],
}

/// The complete lattice of a configuration (one half if mirrored).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lattice {
    /// Δx [m].
    pub dx: f64,
    /// α of the last wake element [-].
    pub wake_relaxation: f64,
    /// Image in y = 0 included.
    pub mirror: bool,
    /// All strips, in state order.
    pub strips: Vec<Strip>,
    /// Wing elements; state index = position.
    pub wing: Vec<WingElement>,
    /// Wake elements; state index = `wing.len()` + position.
    pub wake: Vec<WakeElement>,
    /// Range of wing elements of each component.
    pub component_wing: Vec<Range<usize>>,
    /// Range of wake elements (state indices) of each component.
    pub component_wake: Vec<Range<usize>>,
}

/// Points, per wing element, where the aero stage needs the mode shapes, in
/// the frame of each element's component (ζ, η) [m]; see
/// [`super::ModalSamples`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SamplePoints {
    /// Component of each wing element.
    pub component: Vec<usize>,
    /// Collocation points (three-quarter chord): w and ∂w/∂ζ here build \[E\].
    pub collocation: Vec<[f64; 2]>,
    /// Vortex points (quarter-chord midpoints): w here builds \[B1\], \[B2\].
    pub vortex: Vec<[f64; 2]>,
    /// Range of elements of each component.
    pub ranges: Vec<Range<usize>>,
}

/// The most memory a lattice may need, refused before it is allocated
/// [B] (8 GiB).
pub const MAX_LATTICE_BYTES: f64 = 8.0 * 1024.0 * 1024.0 * 1024.0;

/// Dense n × n matrices of doubles alive at once at the peak of a flutter
/// sweep (n = wing + wake elements): A and B of the discrete system, the
/// lattice map's products, the per-thread one-step maps and their eigen
/// workspaces.
pub const DENSE_COPIES: f64 = 6.0;

/// Dense M × n blocks (M wing elements) of the influence and load stage,
/// which every lattice builds (the steady and frequency-domain solutions
/// need no more).
pub const INFLUENCE_COPIES: f64 = 4.0;

/// Estimated memory of the lattice stage alone [B]: [`INFLUENCE_COPIES`]
/// M × n doubles.
pub fn influence_bytes(n_wing: f64, n_state: f64) -> f64 {
    INFLUENCE_COPIES * 8.0 * n_wing * n_state
}

/// Estimated peak memory of a flutter sweep's discrete system [B]:
/// [`DENSE_COPIES`] n × n doubles.
pub fn dense_bytes(n_state: f64) -> f64 {
    DENSE_COPIES * 8.0 * n_state * n_state
}

/// Per component: wing and wake element counts and the keys they come
/// from (a component's `strips` when its strips are narrower than the
/// elements are long, else `lattice.panel_length` and its `wake_panels`).
type Contribution = (f64, f64, String, String);

/// The key that contributes most to a lattice's size.
fn largest_key(parts: &[Contribution]) -> String {
    let mut largest = (0.0, String::from("lattice.panel_length"));
    for (wing, wake, wing_key, wake_key) in parts {
        for (count, key) in [(*wing, wing_key), (*wake, wake_key)] {
            if count > largest.0 {
                largest = (count, key.clone());
            }
        }
    }
    largest.1
}

/// `Ok` if `bytes` is within [`MAX_LATTICE_BYTES`], else an input error at
/// the largest contributor of `parts`, with the estimate and the limit.
fn within_limit(bytes: f64, n_state: f64, parts: &[Contribution], what: &str) -> Result<()> {
    if bytes <= MAX_LATTICE_BYTES {
        return Ok(());
    }
    Err(Error::input(
        largest_key(parts),
        format!(
            "the lattice would have about {n_state:.3e} elements and {what} an estimated {:.3e} GiB against the limit of {:.0} GiB: coarsen it",
            bytes / 1024f64.powi(3),
            MAX_LATTICE_BYTES / 1024f64.powi(3)
        ),
    ))
}

fn strip_keys(ci: usize, strips_finer: bool) -> (String, String) {
    if strips_finer {
        let k = format!("components[{ci}].strips");
        (k.clone(), k)
    } else {
        (
            String::from("lattice.panel_length"),
            format!("components[{ci}].wake_panels"),
        )
    }
}

/// Refuse a lattice whose influence stage would exceed
/// [`MAX_LATTICE_BYTES`], from the element counts alone (no allocation).
fn check_size(geometry: &Geometry, spec: &LatticeSpec) -> Result<()> {
    let dx = spec.panel_length;
    let mut parts = Vec::with_capacity(geometry.components.len());
    for (ci, comp) in geometry.components.iter().enumerate() {
        let ns = spec.strips[ci] as f64;
        // Wing elements: about the mean chord over Δx per strip (≥ 1).
        let mean_chord = 0.5 * (comp.chord(0.0) + comp.chord(comp.span));
        let wing = ns * (mean_chord / dx).max(1.0);
        let wake = ns * spec.wake_panels[ci] as f64;
        let (wing_key, wake_key) = strip_keys(ci, comp.span / ns.max(1.0) < dx);
        parts.push((wing, wake, wing_key, wake_key));
    }
    let n_wing: f64 = parts.iter().map(|p| p.0).sum();
    let n_state: f64 = parts.iter().map(|p| p.0 + p.1).sum();
    within_limit(
        influence_bytes(n_wing, n_state),
        n_state,
        &parts,
        "its influence stage",
    )
}

fn lerp(a: Vec3, b: Vec3, t: f64) -> Vec3 {
    a + (b - a) * t
}

impl Lattice {
    /// Build the lattice of a placed configuration.
    pub fn new(geometry: &Geometry, spec: &LatticeSpec) -> Result<Lattice> {
        let nc = geometry.components.len();
        if spec.strips.len() != nc || spec.wake_panels.len() != nc {
            return Err(Error::input(
                "lattice",
                format!(
                    "{nc} components but {} strip counts and {} wake counts",
                    spec.strips.len(),
                    spec.wake_panels.len()
                ),
            ));
        }
        let dx = spec.panel_length;
        if !(dx.is_finite() && dx > 0.0) {
            return Err(Error::input(
                "lattice.panel_length",
                format!("must be positive and finite, got {dx}"),
            ));
        }
        let alpha = spec.wake_relaxation;
        if !(alpha.is_finite() && (0.0..=1.0).contains(&alpha)) {
            return Err(Error::input(
                "lattice.wake_relaxation",
                format!("must lie in [0, 1], got {alpha}"),
            ));
        }
        check_size(geometry, spec)?;
        // Counts first: state indices of the wake follow all wing elements.
        let mut strips = Vec::new();
        let mut n_wing = 0;
        for (ci, comp) in geometry.components.iter().enumerate() {
            let ns = spec.strips[ci];
            if ns == 0 {
                return Err(Error::input(
                    format!("components[{ci}].strips"),
                    "must be at least 1",
                ));
            }
            let b = comp.span / ns as f64;
            for s in 0..ns {
                let eta0 = s as f64 * b;
                let c_in = comp.chord(eta0);
                let count = (c_in / dx).round();
                if count < 1.0 {
                    return Err(Error::input(
                        format!("components[{ci}].root_chord"),
                        format!(
                            "strip {s} has inboard chord {c_in} m, below half the element size Δx = {dx} m: the chord does not fit the lattice"
                        ),
                    ));
                }
                let count = count as usize;
                strips.push(Strip {
                    component: ci,
                    index: s,
                    eta: [eta0, eta0 + b],
                    width: b,
                    chord: comp.chord(eta0 + 0.5 * b),
                    n_wing: count,
                    n_wake: spec.wake_panels[ci],
                    first_wing: n_wing,
                    first_wake: 0,
                });
                n_wing += count;
            }
        }
        let mut next = n_wing;
        for st in &mut strips {
            st.first_wake = next;
            next += st.n_wake;
        }
        for (ci, w) in spec.wake_panels.iter().enumerate() {
            if *w == 0 {
                return Err(Error::input(
                    format!("components[{ci}].wake_panels"),
                    "must be at least 1 (the Kutta shedding needs a wake element)",
                ));
            }
        }

        let mut wing = Vec::with_capacity(n_wing);
        let mut wake = Vec::with_capacity(next - n_wing);
        let mut component_wing = vec![0..0; nc];
        let mut component_wake = vec![0..0; nc];
        for (si, st) in strips.iter().enumerate() {
            let comp = &geometry.components[st.component];
            let [e0, e1] = st.eta;
            let n = st.n_wing as f64;
            let at = |eta: f64, f: f64| -> [f64; 2] {
                [comp.leading_edge(eta) + f * comp.chord(eta), eta]
            };
            let g = |p: [f64; 2]| comp.to_global([p[0], p[1], 0.0]);
            let normal = comp.normal();
            let em = 0.5 * (e0 + e1);
            for r in 0..st.n_wing {
                let rf = r as f64;
                let f0 = rf / n;
                let f1 = (rf + 1.0) / n;
                let fq = (rf + 0.25) / n;
                let f3 = (rf + 0.75) / n;
                let corners = [g(at(e0, f0)), g(at(e0, f1)), g(at(e1, f1)), g(at(e1, f0))];
                let va = g(at(e0, fq));
                let vb = g(at(e1, fq));
                let lc = at(em, f3);
                let lv = at(em, fq);
                let area = st.width * 0.5 * (comp.chord(e0) + comp.chord(e1)) / n;
                wing.push(WingElement {
                    component: st.component,
                    strip: si,
                    row: r,
                    corners,
                    vortex: [va, vb],
                    vortex_point: lerp(va, vb, 0.5),
                    collocation: g(lc),
                    normal,
                    local_collocation: lc,
                    local_vortex: lv,
                    area,
                    width: st.width,
                    length: area / st.width,
                });
            }
            let te = |eta: f64, d: f64| -> [f64; 2] { [comp.trailing_edge(eta) + d, eta] };
            for k in 1..=st.n_wake {
                let kf = k as f64;
                wake.push(WakeElement {
                    component: st.component,
                    strip: si,
                    k,
                    vortex: [g(te(e0, (kf - 0.75) * dx)), g(te(e1, (kf - 0.75) * dx))],
                    corners: [
                        g(te(e0, (kf - 1.0) * dx)),
                        g(te(e0, kf * dx)),
                        g(te(e1, kf * dx)),
                        g(te(e1, (kf - 1.0) * dx)),
                    ],
                });
            }
        }
        for ci in 0..nc {
            let mine: Vec<&Strip> = strips.iter().filter(|s| s.component == ci).collect();
            let (first, last) = (mine[0], mine[mine.len() - 1]);
            component_wing[ci] = first.first_wing..last.first_wing + last.n_wing;
            component_wake[ci] = first.first_wake..last.first_wake + last.n_wake;
        }
        Ok(Lattice {
            dx,
            wake_relaxation: alpha,
            mirror: spec.mirror,
            strips,
            wing,
            wake,
            component_wing,
            component_wake,
        })
    }

    /// The lattice of a validated case.
    pub fn from_case(case: &Case) -> Result<Lattice> {
        Lattice::new(&Geometry::from_case(case), &LatticeSpec::from_case(case)?)
    }

    /// Refuse a flutter sweep's dense discrete system (Eqs. 11–14 as n × n
    /// matrices) beyond [`MAX_LATTICE_BYTES`] before it is allocated,
    /// naming the key that contributes most.
    pub fn check_dense_memory(&self) -> Result<()> {
        let nc = self.component_wing.len();
        let parts: Vec<Contribution> = (0..nc)
            .map(|ci| {
                let strips: Vec<&Strip> =
                    self.strips.iter().filter(|s| s.component == ci).collect();
                let wing = strips.iter().map(|s| s.n_wing as f64).sum();
                let wake = strips.iter().map(|s| s.n_wake as f64).sum();
                let finer = strips.first().is_some_and(|s| s.width < self.dx);
                let (wk, ak) = strip_keys(ci, finer);
                (wing, wake, wk, ak)
            })
            .collect();
        let n = self.n_state() as f64;
        within_limit(dense_bytes(n), n, &parts, "its flutter sweep")
    }

    /// M, the number of wing elements (= collocation points).
    pub fn n_wing(&self) -> usize {
        self.wing.len()
    }

    /// Number of wake elements.
    pub fn n_wake(&self) -> usize {
        self.wake.len()
    }

    /// n = M + wake, the length of the state {Γ}.
    pub fn n_state(&self) -> usize {
        self.wing.len() + self.wake.len()
    }

    /// Wing elements of component `c`.
    pub fn wing_count(&self, c: usize) -> usize {
        self.component_wing[c].len()
    }

    /// Wake elements of component `c`.
    pub fn wake_count(&self, c: usize) -> usize {
        self.component_wake[c].len()
    }

    /// Bound-vortex end points of state element `j` (wing or wake) [m].
    pub fn vortex(&self, j: usize) -> [Vec3; 2] {
        if j < self.wing.len() {
            self.wing[j].vortex
        } else {
            self.wake[j - self.wing.len()].vortex
        }
    }

    /// Total planform area of the wing elements (one half if mirrored) [m^2].
    pub fn area(&self) -> f64 {
        self.wing.iter().map(|e| e.area).sum()
    }

    /// Where the mode shapes must be sampled (component frames).
    pub fn sample_points(&self) -> SamplePoints {
        SamplePoints {
            component: self.wing.iter().map(|e| e.component).collect(),
            collocation: self.wing.iter().map(|e| e.local_collocation).collect(),
            vortex: self.wing.iter().map(|e| e.local_vortex).collect(),
            ranges: self.component_wing.clone(),
        }
    }
}
