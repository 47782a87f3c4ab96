//! Indicial lift of a very high aspect-ratio wing after a step in angle of
//! attack, against the Wagner function.
//!
//! Source (published): H. Wagner, ZAMM 5 (1925); the approximation of
//! R.T. Jones, NACA Report 681 (1940),
//!
//!     Φ(s) = 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s},   s = 2Ut/c,
//!
//! which Jones states agrees with Wagner's exact function to within about
//! 1 % of the steady value (it is also exact at s = 0: Φ = 0.5). Lift per
//! unit span after a step α at t = 0: l(s) = 2π q c α Φ(s), plus an impulse
//! at s = 0 (the added mass of the sudden change).
//!
//! Model: a rectangular wing of span 1000 c (three unfolded components of
//! graded strip width, mirrored in y = 0), Δx = c/20, wake of 12 c with
//! α_wake = 1, step in the rigid-body wash at t = 0. We compare the lift of
//! the mid-span strip normalised by the lattice's own steady mid-span lift
//! (which itself is checked against 2π), so Φ is tested free of the ~0.1 %
//! residual 3-D effect. Tolerance 0.015 on Φ over 2 ≤ s ≤ 20: the 1 % of
//! Jones' approximation plus 0.5 % for the discrete lattice. Near s = 0 the
//! lattice converges slowly with Δx (Φ − Φ_Jones at s ≈ 0.8–1: +0.031, +0.018,
//! +0.013 for c/Δx = 10, 20, 40; part of it is Eq. (15) taking the whole
//! potential jump Σ_{i≤j} Γ_i over element j, an O(Δx) excess of the
//! added-mass-like term), so s < 2 is reported, not asserted. For s > 4 the
//! difference, ±0.005, is the same at every Δx: it is the error of Jones'
//! approximation itself.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec};
use fw_core::geometry::{ComponentGeometry, Geometry, rotation_x};

/// A rectangular wing of chord 1 and half span Σ spans, mirrored; strips get
/// wider outboard.
pub fn high_aspect_ratio_wing(m: usize, wake_chords: f64, alpha_wake: f64) -> AeroModel {
    let parts = [(1.0, 4), (9.0, 6), (490.0, 10)];
    let mut comps = Vec::new();
    let mut y = 0.0;
    for (i, (span, _)) in parts.iter().enumerate() {
        comps.push(ComponentGeometry {
            name: format!("W{i}"),
            index: i,
            root_chord: 1.0,
            tip_chord: 1.0,
            span: *span,
            le_sweep: 0.0,
            fold_angle: 0.0,
            origin: [0.0, y, 0.0].into(),
            rotation: rotation_x(0.0),
        });
        y += span;
    }
    let nw = (wake_chords * m as f64).round() as usize;
    let spec = LatticeSpec {
        panel_length: 1.0 / m as f64,
        wake_relaxation: alpha_wake,
        mirror: true,
        strips: parts.iter().map(|p| p.1).collect(),
        wake_panels: vec![nw; parts.len()],
    };
    let g = Geometry {
        components: comps,
        hinges: vec![],
    };
    AeroModel::new(
        &g,
        &spec,
        AeroReference {
            area: None,
            chord: Some(1.0),
        },
    )
    .unwrap()
}

fn jones(s: f64) -> f64 {
    1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp()
}

#[test]
fn step_in_angle_of_attack_follows_wagner() {
    let m = 20;
    let model = high_aspect_ratio_wing(m, 12.0, 1.0);
    let mid = &model.lattice.strips[0];
    let (b, c) = (mid.width, mid.chord);
    // Steady mid-span section lift slope of the lattice.
    let st = model.steady(1.0).unwrap();
    let cl_steady = st.strips[0].cl;
    println!(
        "steady mid-span c_lα = {cl_steady:.4} (2π = {:.4})",
        2.0 * std::f64::consts::PI
    );
    assert!((cl_steady / (2.0 * std::f64::consts::PI) - 1.0).abs() < 0.005);

    let wash: Vec<f64> = model.lattice.wing.iter().map(|e| -e.normal[2]).collect();
    let mut mar = model.marcher().unwrap();
    let dx = model.lattice.dx;
    let mut worst: f64 = 0.0;
    for n in 1..=200 {
        let f = mar.step(&wash).unwrap();
        // Shed vortex at (k − ¾)Δx behind the TE at level k: the step is at
        // level ¾, the force of step n at level n − ½.
        let s = 2.0 * (n as f64 - 1.25) * dx / c;
        let cl = 2.0 * f[mid.wing()].iter().sum::<f64>() / (b * c);
        let phi = cl / cl_steady;
        if n % 20 == 0 || n == 12 {
            println!("s = {s:6.2}: Φ lattice {phi:.4}, Jones {:.4}", jones(s));
        }
        if s >= 2.0 {
            worst = worst.max((phi - jones(s)).abs());
            assert!(
                (phi - jones(s)).abs() < 0.015,
                "s = {s}: {phi} vs {}",
                jones(s)
            );
        }
    }
    println!("max |Φ − Φ_Jones| over 2 ≤ s ≤ 20: {worst:.4}");
}
