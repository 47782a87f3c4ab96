//! Geometry stage: where each component sits in the global frame.
//!
//! Frames:
//! - global xyz: x streamwise (aft, the free-stream direction), y spanwise
//!   outboard, z up; the root chord of the first component lies on y = 0
//!   with its leading edge at the origin.
//! - component ζηξ: ζ streamwise aft (parallel to x, the hinge lines are
//!   streamwise), η spanwise in the component's own plane, ξ its normal; the
//!   origin is the leading edge of the component's inboard edge.
//!
//! Eqs. (1)–(2): component k is rotated about the streamwise axis by its
//! fold angle θ_k, a dihedral measured from the fuselage plane (absolute, not
//! relative to the previous component):
//!
//! ```text
//! {x y z}ᵀ = o_k + R_x(θ_k) {ζ η ξ}ᵀ,
//! R_x(θ) = [[1, 0, 0], [0, cos θ, −sin θ], [0, sin θ, cos θ]]
//! ```
//!
//! The origin o_k is the leading edge of the hinge line, i.e. the outboard
//! leading-edge corner of component k−1:
//! o_k = o_{k−1} + R_x(θ_{k−1}) {l_{k−1} tan Λ_{k−1}, l_{k−1}, 0}ᵀ.
//!
//! **Note on the paper's Eq. (2).** The paper places C at
//! x = (l_A + l_B cos θ_B) tan β0, i.e. it slides C's leading edge along a
//! sweep measured in the projected (global) span. A rigid plate B folded about
//! a streamwise hinge keeps its own ζ coordinates, so its outboard leading
//! edge — where C hangs — is at x = l_A tan β0 + l_B tan β0, independent of
//! θ_B. We model the rigid folded plate (this module); the two agree at
//! θ_B = 0 and differ by l_B (1 − cos θ_B) tan β0 (2.4 cm for the duke case at
//! θ_B = 30°) otherwise.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::case::Case;
use crate::coupling::HingeKinematics;

/// A point or vector in 3-D [m] (nalgebra; `[x, y, z]` arrays convert with
/// `Vec3::from` / `.into()`).
pub type Vec3 = Vector3<f64>;

/// Rotation about the streamwise x-axis by θ [rad], Eqs. (1)–(2):
/// `R_x(θ) = [[1, 0, 0], [0, cos θ, −sin θ], [0, sin θ, cos θ]]`, its
/// entries written out (exactly orthogonal to rounding, no Rodrigues sum).
pub fn rotation_x(theta: f64) -> Rotation3<f64> {
    let (s, c) = theta.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// The placed planform of one component.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentGeometry {
    /// Name from the case.
    pub name: String,
    /// Position in the chain (0 = the root component).
    pub index: usize,
    /// Chord of the inboard edge [m].
    pub root_chord: f64,
    /// Chord of the outboard edge [m].
    pub tip_chord: f64,
    /// Span in the component's own plane, l [m].
    pub span: f64,
    /// Leading-edge sweep Λ [rad].
    pub le_sweep: f64,
    /// Fold (dihedral) angle θ from the fuselage plane [rad].
    pub fold_angle: f64,
    /// Global position of the component origin (inboard leading edge) [m].
    pub origin: Vec3,
    /// Rotation component frame → global frame, R_x(θ).
    pub rotation: Rotation3<f64>,
}

impl ComponentGeometry {
    /// Leading-edge ζ at spanwise station η [m].
    pub fn leading_edge(&self, eta: f64) -> f64 {
        eta * self.le_sweep.tan()
    }

    /// Chord at spanwise station η (linear taper) [m].
    pub fn chord(&self, eta: f64) -> f64 {
        self.root_chord + (self.tip_chord - self.root_chord) * eta / self.span
    }

    /// Trailing-edge ζ at spanwise station η [m].
    pub fn trailing_edge(&self, eta: f64) -> f64 {
        self.leading_edge(eta) + self.chord(eta)
    }

    /// Planform area in the component's own plane [m^2].
    pub fn area(&self) -> f64 {
        0.5 * (self.root_chord + self.tip_chord) * self.span
    }

    /// Global coordinates of the component point (ζ, η, ξ) [m]:
    /// `o_k + R_x(θ_k) {ζ η ξ}ᵀ` (Eq. 1).
    pub fn to_global(&self, local: impl Into<Vec3>) -> Vec3 {
        self.origin + self.rotation * local.into()
    }

    /// Component coordinates (ζ, η, ξ) of a global point [m]:
    /// `R_x(θ_k)ᵀ (x − o_k)`.
    pub fn to_local(&self, global: impl Into<Vec3>) -> Vec3 {
        self.rotation.inverse() * (global.into() - self.origin)
    }

    /// Global direction of a component-frame vector.
    pub fn direction_to_global(&self, local: impl Into<Vec3>) -> Vec3 {
        self.rotation * local.into()
    }

    /// Unit normal ξ of the component plane in the global frame.
    pub fn normal(&self) -> Vec3 {
        self.rotation * Vec3::z()
    }

    /// The four planform corners in the component frame (ζ, η), in order
    /// inboard LE, inboard TE, outboard TE, outboard LE [m].
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let l = self.span;
        [
            [0.0, 0.0],
            [self.root_chord, 0.0],
            [self.trailing_edge(l), l],
            [self.leading_edge(l), l],
        ]
    }

    /// Global position of the outboard leading-edge corner: the origin of
    /// the next component's hinge line [m].
    pub fn outboard_leading_edge(&self) -> Vec3 {
        self.to_global([self.leading_edge(self.span), self.span, 0.0])
    }
}

/// One attachment point of a hinge, in both components' frames.
#[derive(Debug, Clone, PartialEq)]
pub struct AttachmentPoint {
    /// Distance from the hinge leading edge along the hinge line [m].
    pub distance: f64,
    /// Global position [m].
    pub global: Vec3,
    /// (ζ, η) on the inboard component, on its outboard edge η = l [m].
    pub on_inboard: [f64; 2],
    /// (ζ, η) on the outboard component, on its inboard edge η = 0 [m].
    pub on_outboard: [f64; 2],
}

/// A streamwise hinge line between components `inboard` and `outboard`.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeGeometry {
    /// Index of the inboard component (k − 1).
    pub inboard: usize,
    /// Index of the outboard component (k).
    pub outboard: usize,
    /// Torsional stiffness at each attachment point [N m/rad].
    pub stiffness: f64,
    /// Attachment points P_j (A–B) or S_j (B–C).
    pub points: Vec<AttachmentPoint>,
    /// Unit direction of the hinge axis in the global frame (streamwise, +x).
    pub axis: Vec3,
    /// Attachment pad width b along the hinge line [m]; 0 for points.
    pub pad_width: f64,
    /// Displacement continuity at the attachments.
    pub kinematics: HingeKinematics,
    /// ζ of the hinge leading edge on the inboard plate (its outboard
    /// leading edge, l tan Λ) [m]: hinge coordinate s sits at
    /// (ζ, η) = (inboard_le + s, inboard_span) there and at (s, 0) on the
    /// outboard plate.
    pub inboard_le: f64,
    /// Span l of the inboard plate: η of the hinge on it [m].
    pub inboard_span: f64,
}

/// The whole placed configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Components, root first.
    pub components: Vec<ComponentGeometry>,
    /// Hinges; `hinges[k-1]` joins components k−1 and k.
    pub hinges: Vec<HingeGeometry>,
}

impl Geometry {
    /// Place every component of a validated case (Eqs. 1–2, rigid folded plates).
    pub fn from_case(case: &Case) -> Geometry {
        let mut components: Vec<ComponentGeometry> = Vec::with_capacity(case.components.len());
        let mut hinges = Vec::new();
        for (i, c) in case.components.iter().enumerate() {
            let origin = match components.last() {
                None => Vec3::zeros(),
                Some(prev) => prev.outboard_leading_edge(),
            };
            let g = ComponentGeometry {
                name: c.name.clone(),
                index: i,
                root_chord: c.root_chord,
                tip_chord: c.tip_chord,
                span: c.span,
                le_sweep: c.le_sweep_rad(),
                fold_angle: if i == 0 { 0.0 } else { c.fold_angle_rad() },
                origin,
                rotation: rotation_x(if i == 0 { 0.0 } else { c.fold_angle_rad() }),
            };
            if let (Some(prev), Some(h)) = (components.last(), &c.hinge) {
                let le_prev = prev.leading_edge(prev.span);
                let points = h
                    .points
                    .iter()
                    .map(|&d| AttachmentPoint {
                        distance: d,
                        global: g.to_global([d, 0.0, 0.0]),
                        on_inboard: [le_prev + d, prev.span],
                        on_outboard: [d, 0.0],
                    })
                    .collect();
                hinges.push(HingeGeometry {
                    inboard: i - 1,
                    outboard: i,
                    stiffness: h.stiffness,
                    points,
                    axis: Vec3::x(),
                    pad_width: h.pad_width,
                    kinematics: h.kinematics,
                    inboard_le: le_prev,
                    inboard_span: prev.span,
                });
            }
            components.push(g);
        }
        Geometry { components, hinges }
    }

    /// Total planform area of all components, each in its own plane [m^2].
    pub fn total_area(&self) -> f64 {
        self.components.iter().map(ComponentGeometry::area).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: impl Into<Vec3>, tol: f64) -> bool {
        (a - b.into()).amax() <= tol
    }

    #[test]
    fn duke_components_chain_at_their_hinges() {
        let g = Geometry::from_case(&Case::duke());
        let [a, b, c] = [&g.components[0], &g.components[1], &g.components[2]];
        // A's outboard LE: x = l_A tan β0 = 0.0762 * 0.8, y = l_A (Eq. 1).
        let t = 38.66f64.to_radians().tan();
        assert!(close(b.origin, [0.0762 * t, 0.0762, 0.0], 1e-12));
        // The trailing edges are unswept: every TE at x = 0.3048 (docs/duke.md).
        for comp in [a, b, c] {
            let te = comp.to_global([comp.trailing_edge(comp.span), comp.span, 0.0]);
            assert!(
                (te[0] - 0.3048).abs() < 2e-4,
                "{} TE at x = {}",
                comp.name,
                te[0]
            );
        }
        // C hangs at B's outboard LE, lifted by l_B sin θ_B.
        let s30 = 30f64.to_radians();
        assert!((c.origin[1] - (0.0762 + 0.1778 * s30.cos())).abs() < 1e-12);
        assert!((c.origin[2] - 0.1778 * s30.sin()).abs() < 1e-12);
        assert!((c.origin[0] - (0.0762 + 0.1778) * t).abs() < 1e-12);
        assert_eq!(g.hinges.len(), 2);
        assert_eq!(g.hinges[0].points.len(), 5);
    }

    #[test]
    fn attachment_points_coincide_in_both_frames() {
        let g = Geometry::from_case(
            &Case::duke()
                .with_overrides(&[
                    ("B.fold_angle".into(), "50".into()),
                    ("C.fold_angle".into(), "-20".into()),
                ])
                .unwrap(),
        );
        for h in &g.hinges {
            let (pi, po) = (&g.components[h.inboard], &g.components[h.outboard]);
            for p in &h.points {
                let a = pi.to_global([p.on_inboard[0], p.on_inboard[1], 0.0]);
                let b = po.to_global([p.on_outboard[0], p.on_outboard[1], 0.0]);
                assert!(close(a, b, 1e-12));
                assert!(close(a, p.global, 1e-12));
            }
        }
    }

    #[test]
    fn local_global_round_trip_and_normal() {
        let g = Geometry::from_case(&Case::duke());
        let b = &g.components[1];
        let p = Vec3::new(0.05, 0.07, 0.01);
        let back = b.to_local(b.to_global(p));
        assert!(close(back, p, 1e-14));
        let n = b.normal();
        assert!(close(
            n,
            [0.0, -(30f64.to_radians().sin()), 30f64.to_radians().cos()],
            1e-14
        ));
    }

    #[test]
    fn duke_planform_area() {
        let g = Geometry::from_case(&Case::duke());
        let expect = 0.5 * (0.3048 + 0.24384) * 0.0762
            + 0.5 * (0.24384 + 0.1016) * 0.1778
            + 0.5 * (0.1016 + 0.04064) * 0.1524;
        assert!((g.total_area() - expect).abs() < 1e-14);
    }
}
