//! A hump mode (flutter onset followed by an offset on the same branch, the
//! paper's Fig. 10 phenomenon) on the duke case, and the refinement landing
//! on a zero of the tracked damping.
//!
//! The paper finds its hump at K_A = 0.35 N m/rad, θ_C = 0° (onset 22 m/s,
//! offset 31.7 m/s). With our reconstructed duke case (whose system
//! frequencies are 14–34 % below the paper's Table 1, docs/validation.md)
//! there is none there; the θ_C = 30° configuration has one on branch 6
//! (onset ≈ 33.7 m/s, offset ≈ 37.2 m/s, docs/flutter_validation.md), which
//! this test uses. Reported, not tuned.

use fw_core::aeroelastic::{FullOrder, RootSource, Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;
use fw_core::report::CrossingKind;

#[test]
fn duke_theta_c_30_hump_mode_onset_and_offset() {
    let case = Case::duke()
        .with_overrides(&[("C.fold_angle".into(), "30.0".into())])
        .unwrap();
    let speeds: Vec<f64> = (0..=20).map(|k| 30.0 + 0.5 * k as f64).collect();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let basis = pipeline::aero_basis(&case, &comps, Solver::Fast).unwrap();
    let model = pipeline::flutter_model(&case, &system, &basis).unwrap();
    let res =
        pipeline::sweep_model(&model, case.flow.density, &speeds, Scheme::Exact, &|_| {}).unwrap();
    // A branch with an onset and a later offset.
    let hump = (0..res.branches.len()).find_map(|b| {
        let on = res
            .flutter
            .iter()
            .find(|f| f.branch == b && f.kind == CrossingKind::Onset)?;
        let off = res
            .flutter
            .iter()
            .find(|f| f.branch == b && f.kind == CrossingKind::Offset && f.speed > on.speed)?;
        Some((b, on.clone(), off.clone()))
    });
    let (b, on, off) = hump.expect("a hump mode between 30 and 40 m/s");
    eprintln!(
        "hump on branch {}: onset {:.3} m/s {:.2} Hz, offset {:.3} m/s {:.2} Hz",
        b + 1,
        on.speed,
        on.frequency_hz,
        off.speed,
        off.frequency_hz
    );
    // Unstable in between, stable outside, on the tracked branch.
    let g = &res.branches[b].damping;
    for (u, gk) in speeds.iter().zip(g) {
        if *u < on.speed - 0.01 || *u > off.speed + 0.01 {
            assert!(*gk < 0.0, "stable at {u} m/s: {gk}");
        } else if *u > on.speed + 0.01 && *u < off.speed - 0.01 {
            assert!(*gk > 0.0, "unstable at {u} m/s: {gk}");
        }
    }
    // Each refined point is a zero of the full-order damping to the 0.01 m/s
    // resolution: the full-order root of that frequency changes sign across it.
    let full = FullOrder {
        lattice: model.lattice.get().unwrap(),
        structure: &model.structure,
        density: case.flow.density,
        scheme: Scheme::Exact,
    };
    for p in [&on, &off] {
        let w = 2.0 * std::f64::consts::PI * p.frequency_hz;
        let near = |u: f64| {
            let r = full.roots(u).unwrap();
            r.lambda
                .iter()
                .min_by(|a, b| (a.im - w).abs().total_cmp(&(b.im - w).abs()))
                .unwrap()
                .re
        };
        let (below, above) = (near(p.speed - 0.01), near(p.speed + 0.01));
        assert!(below * above < 0.0, "{p:?}: damping {below} .. {above}");
    }
}
