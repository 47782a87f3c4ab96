//! The hinge interface: which functionals of the two plates' displacement
//! fields a hinge ties or loads with a spring, for the two kinematics and
//! for point or pad attachments. One description serves the component basis
//! (residual-flexibility attachment loads, [`component_functionals`]) and
//! the synthesis (constraint rows and spring vectors, [`super::synthesize`]).
//!
//! # Pads
//! Attachment j at distance s_j [m] from the hinge leading edge becomes the
//! pad `[s_j − b/2, s_j + b/2]` along the (streamwise) hinge line, b the
//! pad width `hinge.pad_width` [m] (an assumption about the size of the
//! hinge leaves; the paper gives points only). Over the pad:
//! - the translations are tied at `n_t` Gauss–Legendre points of the pad
//!   ([`CouplingParams::pad_tie_points`](super::CouplingParams::pad_tie_points));
//! - the spring K_j [N m/rad] acts on the pad-averaged relative rotation
//!   about the hinge axis, `φ̄ = (1/b) ∫_pad (∂w_k/∂η_k − ∂w_{k−1}/∂η_{k−1}) ds`,
//!   by composite Gauss quadrature (3 points on every piece between the
//!   element boundaries of either mesh along the hinge, so exact for the
//!   piecewise polynomial slope field).
//!
//! b = 0 is a point (the paper): one tie point and the point rotation.
//!
//! # Kinematics
//! - [`HingeKinematics::Vertical`]: Eq. (7), one scalar constraint per tie
//!   point on the transverse deflections (see [`super::HingeConstraint`]).
//! - [`HingeKinematics::ThreeD`]: the 3-D displacement vectors agree at
//!   each tie point, `R(θ_{k−1}) u_{k−1} = R(θ_k) u_k` with
//!   `u = (u_ζ, u_η, w)` (3 rows); the in-plane part comes from the in-plane
//!   rigid modes of the free components. For b = 0 the relative rotations
//!   about the two non-hinge axes (global y and z) are tied explicitly at
//!   the point, the rotation vector of a plate in its frame being
//!   `(∂w/∂η, −∂w/∂ζ, ψ)`; for b > 0 they follow from the tied
//!   translations along the pad. The spring acts on the rotation about the
//!   hinge axis x in both.

use serde::{Deserialize, Serialize};

use crate::geometry::HingeGeometry;
use crate::structure::{Field, FunctionalTerm, LinearFunctional, PlateMesh};

/// How the hinge ties the two plates (case key `hinge.kinematics`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HingeKinematics {
    /// Eq. (7) of the paper: only the vertical (z) displacement components
    /// are continuous at an attachment; frequencies of a folded chain then
    /// depend on the absolute fold angles through cos θ.
    Vertical,
    /// Full 3-D displacement continuity at each attachment (over the pad),
    /// with the in-plane rigid modes of free components: frequencies depend
    /// only on the kink angles θ_k − θ_{k−1}. Default for new cases.
    #[default]
    #[serde(rename = "3d")]
    ThreeD,
}

crate::keyword::keyword_enum!(HingeKinematics, "hinge.kinematics", {
    Vertical => "vertical",
    ThreeD => "3d",
});

/// Which component basis the synthesis uses (case key `modes.synthesis`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Synthesis {
    /// Free-interface natural modes only (the paper, Eqs. 3–10).
    FreeInterface,
    /// Free-interface modes augmented by residual-flexibility attachment
    /// modes at every interface functional (MacNeal / Rubin / Craig–Chang).
    /// Default for new cases.
    #[default]
    ResidualFlexibility,
}

crate::keyword::keyword_enum!(Synthesis, "modes.synthesis", {
    FreeInterface => "free_interface",
    ResidualFlexibility => "residual_flexibility",
});

/// One attachment of a hinge, discretised: hinge-line coordinates s [m].
#[derive(Debug, Clone, PartialEq)]
pub struct Pad {
    /// Centre s_j [m].
    pub center: f64,
    /// Width b [m] (0: a point).
    pub width: f64,
    /// Tie points [m].
    pub ties: Vec<f64>,
    /// Rotation quadrature `(s [m], weight [-])`, weights summing to 1.
    pub rotation: Vec<(f64, f64)>,
}

/// Gauss–Legendre points and weights on [−1, 1] for n = 1..=4.
fn gauss(n: usize) -> Vec<(f64, f64)> {
    match n {
        1 => vec![(0.0, 2.0)],
        2 => {
            let a = 1.0 / 3f64.sqrt();
            vec![(-a, 1.0), (a, 1.0)]
        }
        3 => {
            let a = (0.6f64).sqrt();
            vec![(-a, 5.0 / 9.0), (0.0, 8.0 / 9.0), (a, 5.0 / 9.0)]
        }
        _ => vec![
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
        ],
    }
}

/// Element boundaries along the hinge line (s [m], from the hinge leading
/// edge) of the inboard plate's outboard edge and the outboard plate's
/// inboard edge, merged and sorted.
pub fn hinge_breakpoints(inboard: &PlateMesh, outboard: &PlateMesh) -> Vec<f64> {
    let mut s: Vec<f64> = (0..=inboard.n_chord)
        .map(|i| inboard.tip_chord * i as f64 / inboard.n_chord as f64)
        .chain(
            (0..=outboard.n_chord)
                .map(|i| outboard.root_chord * i as f64 / outboard.n_chord as f64),
        )
        .collect();
    s.sort_by(f64::total_cmp);
    s
}

/// The pads of a hinge (module doc): `n_ties` Gauss tie points each and a
/// composite 3-point Gauss rule for the averaged rotation split at
/// `breakpoints`.
pub fn hinge_pads(h: &HingeGeometry, breakpoints: &[f64], n_ties: usize) -> Vec<Pad> {
    let b = h.pad_width;
    h.points
        .iter()
        .map(|p| {
            let c = p.distance;
            if b <= 0.0 {
                return Pad {
                    center: c,
                    width: 0.0,
                    ties: vec![c],
                    rotation: vec![(c, 1.0)],
                };
            }
            let (lo, hi) = (c - 0.5 * b, c + 0.5 * b);
            let ties = gauss(n_ties.clamp(1, 4))
                .iter()
                .map(|(x, _)| c + 0.5 * b * x)
                .collect();
            let tol = 1e-12 * b;
            let mut cuts = vec![lo];
            cuts.extend(
                breakpoints
                    .iter()
                    .copied()
                    .filter(|&s| s > lo + tol && s < hi - tol),
            );
            cuts.push(hi);
            let mut rotation = Vec::new();
            for w in cuts.windows(2) {
                let (a, z) = (w[0], w[1]);
                for (x, wt) in gauss(3) {
                    rotation.push((0.5 * (a + z) + 0.5 * (z - a) * x, 0.5 * (z - a) * wt / b));
                }
            }
            Pad {
                center: c,
                width: b,
                ties,
                rotation,
            }
        })
        .collect()
}

/// Which side of a hinge a component is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The hinge is on this component's outboard edge (η = l).
    Inboard,
    /// The hinge is on this component's inboard edge (η = 0).
    Outboard,
}

/// Point (ζ, η) of hinge coordinate s on one side's plate [m].
pub fn side_point(h: &HingeGeometry, side: Side, s: f64) -> [f64; 2] {
    match side {
        Side::Inboard => [h.inboard_le + s, h.inboard_span],
        Side::Outboard => [s, 0.0],
    }
}

/// The functionals of one pad on one side, in the order the synthesis uses:
/// per tie point `W` (then, for 3-D, `UZeta`, `UEta`), then for 3-D point
/// attachments `DwDzeta` and `Psi` at the point, then the averaged rotation
/// `∂w/∂η`.
pub struct PadFunctionals {
    /// Per tie point: w, u_ζ, u_η.
    pub ties: Vec<[LinearFunctional; 3]>,
    /// For a 3-D point attachment: ∂w/∂ζ and ψ at the point.
    pub point_rotation: Option<[LinearFunctional; 2]>,
    /// Pad-averaged ∂w/∂η.
    pub rotation: LinearFunctional,
}

/// The functionals of `pad` on `side` of hinge `h`.
pub fn pad_functionals(h: &HingeGeometry, side: Side, pad: &Pad) -> PadFunctionals {
    let pt = |s| side_point(h, side, s);
    let ties = pad
        .ties
        .iter()
        .map(|&s| {
            [
                LinearFunctional::point(pt(s), Field::W),
                LinearFunctional::point(pt(s), Field::UZeta),
                LinearFunctional::point(pt(s), Field::UEta),
            ]
        })
        .collect();
    let point_rotation = (h.kinematics == HingeKinematics::ThreeD && pad.width <= 0.0).then(|| {
        [
            LinearFunctional::point(pt(pad.center), Field::DwDzeta),
            LinearFunctional::point(pt(pad.center), Field::Psi),
        ]
    });
    let rotation = LinearFunctional {
        terms: pad
            .rotation
            .iter()
            .map(|&(s, weight)| FunctionalTerm {
                point: pt(s),
                field: Field::DwDeta,
                weight,
            })
            .collect(),
    };
    PadFunctionals {
        ties,
        point_rotation,
        rotation,
    }
}

/// The interface loads of one component for its residual-flexibility
/// attachment modes: over every hinge it sits on, every bending functional
/// the hinge ties or springs (w at each tie point, the averaged rotation,
/// and ∂w/∂ζ for 3-D point attachments). `pads[h]` are the pads of hinge h.
pub fn component_functionals(
    hinges: &[HingeGeometry],
    pads: &[Vec<Pad>],
    k: usize,
) -> Vec<LinearFunctional> {
    let mut out = Vec::new();
    for (h, hp) in hinges.iter().zip(pads) {
        let side = if h.inboard == k {
            Side::Inboard
        } else if h.outboard == k {
            Side::Outboard
        } else {
            continue;
        };
        for pad in hp {
            let f = pad_functionals(h, side, pad);
            for [w, _, _] in f.ties {
                out.push(w);
            }
            if let Some([dz, _]) = f.point_rotation {
                out.push(dz);
            }
            out.push(f.rotation);
        }
    }
    out
}
