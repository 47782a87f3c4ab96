//! Structure stage: natural modes of one 30 × 30 plate component.
//!
//! Component B of the embedded `duke` case (free–free aluminium trapezoid,
//! 961 nodes, 2883 equations), 10 elastic + 3 rigid = 13 modes, as the
//! pipeline computes them: `plate_modes` (assembly + block shift-invert
//! Lanczos on the sparse K, M) against the dense reference of the same
//! assembled matrices (`assemble` + `dense_eigenvalues`: dense Cholesky of
//! M, C = L⁻¹ K L⁻ᵀ, all eigenvalues). Goals: sparse < 0.2 s and ≥ 10×
//! faster than dense.
//!
//! Run: `cargo bench -p fw-benches --bench plate_modes`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fw_core::case::Case;
use fw_core::pipeline;
use fw_core::structure::eigen::dense_eigenvalues;
use fw_core::structure::{LanczosParams, assemble, component_basis, plate_modes};

fn bench_plate_modes(c: &mut Criterion) {
    let spec = Case::duke().plate_spec(1);
    assert_eq!(spec.mesh, [30, 30]);
    let params = LanczosParams::default();
    let mut group = c.benchmark_group("plate_modes_duke_b_30x30");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("sparse_lanczos_13_modes", |b| {
        b.iter(|| {
            let modes = plate_modes(black_box(&spec), 10, &params).unwrap();
            assert_eq!(modes.n_modes(), 13);
            modes
        })
    });
    // Issue 13 goal: the converged basis (10 elastic modes + rigid + in-plane
    // rigid + residual-flexibility attachment modes of B's two hinges with
    // 0.01 m pads, 3-D kinematics) within 2× `sparse_lanczos_13_modes`.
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
    let options = pipeline::all_basis_options(&converged).unwrap().remove(1);
    group.bench_function("converged_basis_with_attachment_modes", |b| {
        b.iter(|| {
            let modes = component_basis(black_box(&spec), 10, &options, &params).unwrap();
            assert!(modes.n_modes() > 16);
            modes
        })
    });
    group.bench_function("dense_all_eigenvalues", |b| {
        b.iter(|| {
            let sys = assemble(black_box(&spec)).unwrap();
            dense_eigenvalues(sys.K.as_ref(), sys.M.as_ref()).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_plate_modes);
criterion_main!(benches);
