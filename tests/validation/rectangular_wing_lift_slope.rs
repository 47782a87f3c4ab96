//! Steady lift slope of flat rectangular wings over aspect ratios 0.25 … 20
//! against lifting-surface theory.
//!
//! Sources (published):
//! - Slender-wing theory, R.T. Jones, NACA Report 835 (1946): CLα → πA/2 as
//!   A → 0, the exact low-aspect-ratio limit of lifting-surface theory (the
//!   correction is of relative order A for a rectangular wing; we assert 2 %
//!   at A ≤ 0.5).
//! - Helmbold's equation as adopted by the USAF Stability and Control DATCOM,
//!   Sec. 4.1.3.2, Method 1, at M = 0, section slope 2π:
//!   CLα = 2πA / (2 + √(A² + 4)). It is exact in both limits (πA/2 and 2π)
//!   and interpolates lifting-surface results in between, but it carries the
//!   induced term of an *elliptic* loading: lifting-line theory puts a
//!   rectangular wing lower by Glauert's factor (1 + τ) on that term,
//!   τ ≈ 0.1–0.25, i.e. Helmbold overestimates a rectangular wing by up to
//!   about 7 % near A = 4–8. The source's accuracy for rectangular planforms
//!   is therefore asserted as 8 %, and Helmbold as an upper bound for A ≥ 2.
//!   (We could not retrieve DATCOM's own error table offline; the measured
//!   errors are printed.)
//!
//! Lattice: chord 1, Δx = c/4 and strips of width c/24 (A > 1), or 24
//! chordwise by 48 spanwise elements (A ≤ 1), mirrored half wing; spanwise convergence of uniform strips is slow
//! (A = 4: CLα = 3.767, 3.652, 3.629 with 8, 32, 64 strips; A = 2: 2.514
//! here, 2.482 with 128 strips and Δx = c/32), so these lattices are within
//! about 1.5 % of their limit, always above it.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec};
use fw_core::geometry::{ComponentGeometry, Geometry, rotation_x};
use std::f64::consts::PI;

fn rectangular_cl_alpha(aspect: f64) -> f64 {
    let c = 1.0;
    let semi = 0.5 * aspect * c;
    // Low aspect ratios need square-ish elements: 24 × 48 below A = 1.
    let (m, strips) = if aspect <= 1.0 {
        (24, 48)
    } else {
        (4, (semi * 24.0).ceil() as usize)
    };
    let g = Geometry {
        components: vec![ComponentGeometry {
            name: "wing".into(),
            index: 0,
            root_chord: c,
            tip_chord: c,
            span: semi,
            le_sweep: 0.0,
            fold_angle: 0.0,
            origin: [0.0; 3].into(),
            rotation: rotation_x(0.0),
        }],
        hinges: vec![],
    };
    let spec = LatticeSpec {
        panel_length: c / m as f64,
        wake_relaxation: 0.99,
        mirror: true,
        strips: vec![strips],
        wake_panels: vec![1],
    };
    AeroModel::new(&g, &spec, AeroReference::default())
        .unwrap()
        .steady(1.0)
        .unwrap()
        .cl_alpha
}

fn helmbold(a: f64) -> f64 {
    2.0 * PI * a / (2.0 + (a * a + 4.0).sqrt())
}

#[test]
fn rectangular_wing_lift_slopes_follow_lifting_surface_theory() {
    println!("   A    CLα lattice  Helmbold/DATCOM   error");
    for a in [1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 20.0] {
        let cla = rectangular_cl_alpha(a);
        let h = helmbold(a);
        let err = (cla - h) / h;
        println!("{a:5.1}  {cla:10.4}  {h:12.4}  {:+7.2} %", 100.0 * err);
        assert!(err.abs() < 0.08, "A = {a}: {cla} vs Helmbold {h}");
        if a >= 2.0 {
            assert!(
                cla < h,
                "A = {a}: a rectangular wing lifts less than an elliptic one"
            );
        }
    }
}

#[test]
fn low_aspect_ratio_wing_approaches_slender_wing_theory() {
    for a in [0.25, 0.5] {
        let cla = rectangular_cl_alpha(a);
        let slender = PI * a / 2.0;
        println!(
            "A = {a}: lattice {cla:.4}, slender-wing {slender:.4} ({:+.2} %)",
            100.0 * (cla / slender - 1.0)
        );
        assert!(((cla - slender) / slender).abs() < 0.02, "A = {a}: {cla}");
    }
}
