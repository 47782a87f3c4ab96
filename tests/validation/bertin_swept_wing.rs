//! Swept wing of aspect ratio 5, 45° sweep, taper 1.
//!
//! Source (published): J.J. Bertin & M.L. Smith, *Aerodynamics for
//! Engineers*, Example "horseshoe vortex lattice" (Sec. 7.4 in the 2nd–4th
//! editions): four horseshoe vortices per half span, bound at the quarter
//! chord, control points at three-quarter chord, trailing legs parallel to
//! the free stream; result CL = 0.0601 per degree, CLα = 3.443 per radian.
//! The textbook compares it with the measurements of Weber & Brebner
//! (ARC R&M 2882, 1958) on this planform. Our lattice with one chordwise
//! element (Δx = c) and four strips is the same discrete model, so it must
//! reproduce the printed result to its precision: 0.0601 ± 0.00005 per
//! degree, i.e. 3.4435 ± 0.003 per radian.
//!
//! The converged lattice (lifting-surface limit) is compared with the DATCOM
//! swept-wing formula (Sec. 4.1.3.2, Method 1, M = 0, κ = 1):
//! CLα = 2πA / (2 + √(A²(1 + tan²Λ_c/2) + 4)) = 3.361 for Λ_c/2 = 45°, with
//! the 8 % accuracy argued in rectangular_wing_lift_slope.rs (the formula
//! assumes an elliptic loading). The coarse 1 × 4 lattice is known to run
//! high: the converged value must lie below it.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec};
use fw_core::geometry::{ComponentGeometry, Geometry, rotation_x};

fn swept(m: usize, strips: usize) -> AeroModel {
    let c = 1.0;
    let semi = 2.5 * c; // AR = b²/S = 2·semi / c = 5
    let g = Geometry {
        components: vec![ComponentGeometry {
            name: "wing".into(),
            index: 0,
            root_chord: c,
            tip_chord: c,
            span: semi,
            le_sweep: 45f64.to_radians(),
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
    AeroModel::new(&g, &spec, AeroReference::default()).unwrap()
}

#[test]
fn bertin_four_horseshoe_example_is_reproduced() {
    let cla = swept(1, 4).steady(1.0).unwrap().cl_alpha;
    println!("Bertin 1 x 4 lattice: CLα = {cla:.5} /rad (textbook 3.443)");
    assert!((cla - 3.4435).abs() < 3e-3, "{cla}");
}

#[test]
fn converged_lattice_agrees_with_datcom() {
    let coarse = swept(1, 4).steady(1.0).unwrap().cl_alpha;
    let a: f64 = 5.0;
    let datcom = 2.0 * std::f64::consts::PI * a
        / (2.0 + (a * a * (1.0 + 45f64.to_radians().tan().powi(2)) + 4.0).sqrt());
    let mut last = 0.0;
    for (m, s) in [(4, 20), (8, 40), (8, 80)] {
        let cla = swept(m, s).steady(1.0).unwrap().cl_alpha;
        println!(
            "{m} x {s}: CLα = {cla:.4} /rad ({:+.2} % vs DATCOM {datcom:.4}, {:+.2} % vs the 1 x 4 lattice)",
            100.0 * (cla / datcom - 1.0),
            100.0 * (cla / coarse - 1.0)
        );
        last = cla;
    }
    assert!(
        ((last - datcom) / datcom).abs() < 0.08,
        "{last} vs {datcom}"
    );
    assert!(last < coarse);
}
