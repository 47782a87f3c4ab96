//! Coupling stage: system modes of the duke case from precomputed
//! component modes (Tang & Dowell 2008, Eqs. 3–9).
//!
//! The component plates (A, B, C of the embedded `duke` case, 30 × 30, 10
//! elastic modes each + 3 rigid-body modes of B and C) are computed once
//! outside the timed loop; each iteration changes a fold angle or a hinge
//! stiffness and re-runs only the synthesis: placing the geometry
//! (Eqs. 1–2), sampling the modes at the 8 attachment points, K_qq and C,
//! the SVD null space of Eq. (7) and the symmetric eigen-solve of Eq. (9)
//! (36 coordinates, 28 system modes). That is the paper's point: changing a
//! hinge or a fold angle must not recompute the plates. Goal: < 5 ms per
//! configuration.
//!
//! Run: `cargo bench -p fw-benches --bench system_modes`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fw_core::case::Case;
use fw_core::coupling::{CouplingParams, mode_shape_3d, synthesize};
use fw_core::geometry::Geometry;
use fw_core::pipeline;

fn bench_system_modes(c: &mut Criterion) {
    let base = Case::duke();
    let comps = pipeline::component_modes(&base).unwrap();
    let fold: Vec<Case> = [0.0, 30.0, 60.0]
        .iter()
        .map(|&t| pipeline::case_with_value(&base, "C.fold_angle", t).unwrap())
        .collect();
    let hinge: Vec<Case> = [0.05, 0.18, 4.0]
        .iter()
        .map(|&k| pipeline::case_with_value(&base, "B.hinge.stiffness", k).unwrap())
        .collect();
    let params = CouplingParams::default();
    let mut group = c.benchmark_group("system_modes_duke");
    let mut i = 0;
    group.bench_function("fold_angle_change", |b| {
        b.iter(|| {
            i = (i + 1) % 3;
            let s = synthesize(&Geometry::from_case(&fold[i]), black_box(&comps), &params).unwrap();
            assert_eq!(s.n_modes(), 28);
            s
        })
    });
    group.bench_function("hinge_stiffness_change", |b| {
        b.iter(|| {
            i = (i + 1) % 3;
            let s = pipeline::system_modes(&hinge[i], black_box(&comps)).unwrap();
            assert_eq!(s.n_modes(), 28);
            s
        })
    });
    let sys = pipeline::system_modes(&base, &comps).unwrap();
    let g = Geometry::from_case(&base);
    group.bench_function("mode_shape_3d_all_nodes", |b| {
        b.iter(|| mode_shape_3d(&g, black_box(&comps), &sys, 0).unwrap())
    });
    group.finish();

    // Issue 13 goal: the converged formulation (residual-flexibility
    // attachment modes, 0.01 m pads, 3-D kinematics) ≤ 5 ms per
    // configuration once the component bases exist.
    let converged = Case::duke()
        .with_overrides(
            &[
                ("modes.synthesis", "residual_flexibility"),
                ("B.hinge.pad_width", "0.01"),
                ("C.hinge.pad_width", "0.01"),
                ("B.hinge.kinematics", "3d"),
                ("C.hinge.kinematics", "3d"),
            ]
            .map(|(a, b)| (a.to_string(), b.to_string())),
        )
        .unwrap();
    let comps = pipeline::component_modes(&converged).unwrap();
    let fold: Vec<Case> = [0.0, 30.0, 60.0]
        .iter()
        .map(|&t| pipeline::case_with_value(&converged, "C.fold_angle", t).unwrap())
        .collect();
    let mut group = c.benchmark_group("system_modes_duke_converged");
    group.bench_function("fold_angle_change", |b| {
        b.iter(|| {
            i = (i + 1) % 3;
            synthesize(&Geometry::from_case(&fold[i]), black_box(&comps), &params).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_system_modes);
criterion_main!(benches);
