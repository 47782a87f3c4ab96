//! The structural limit of the aeroelastic state space (Eqs. 19–20) on the
//! duke case: with the air removed (ρ = 0) the roots of the exact
//! structural step equal the system natural frequencies of the coupling
//! stage (Eq. 10) to solver precision at every airspeed (every Δt = Δx/U),
//! while the paper-style trapezoidal step warps them to
//! Ω̃ = (2/Δt) atan(ΩΔt/2) — the low-speed error the exact scheme removes.

use fw_core::aeroelastic::{FullOrder, RootSource, Scheme, Solver, structural_roots};
use fw_core::case::Case;
use fw_core::pipeline;

#[test]
fn duke_no_air_roots_are_the_system_modes() {
    let case = Case::duke();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let basis = pipeline::aero_basis(&case, &comps, Solver::Full).unwrap();
    let model = pipeline::flutter_model(&case, &system, &basis).unwrap();
    let expected = structural_roots(&model.structure);
    for (speed, scheme) in [
        (5.0, Scheme::Exact),
        (30.0, Scheme::Exact),
        (5.0, Scheme::Trapezoidal),
    ] {
        let src = FullOrder {
            lattice: model.lattice.get().unwrap(),
            structure: &model.structure,
            density: 0.0,
            scheme,
        };
        let roots = src.roots(speed).unwrap();
        let dt = model.lattice.get().unwrap().dt(speed);
        let mut worst_warp: f64 = 0.0;
        for (i, s) in expected.iter().enumerate() {
            let target = match scheme {
                Scheme::Exact => *s,
                Scheme::Trapezoidal => {
                    let mut t = *s;
                    t.re = 0.0;
                    t.im = 2.0 / dt * (s.im * dt / 2.0).atan();
                    t
                }
            };
            let best = roots
                .lambda
                .iter()
                .map(|l| (l - target).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                best < 1e-7 * s.norm(),
                "{scheme:?} at {speed} m/s, mode {}: {best:e}",
                i + 1
            );
            worst_warp = worst_warp.max(1.0 - target.im / s.im);
        }
        if scheme == Scheme::Trapezoidal {
            // The warp is not negligible at the lowest speed of the duke grid.
            eprintln!(
                "trapezoidal warp at {speed} m/s: up to {:.2} %",
                100.0 * worst_warp
            );
            assert!(worst_warp > 1e-3);
        }
    }
}
