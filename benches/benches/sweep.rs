//! The eigen-sweep of the duke case (Eqs. 19–20), issue 7's speed targets:
//!
//! - `duke_one_speed`: the roots at 20 m/s two ways — the dense
//!   full-order eigenproblem (n_Γ + 2R = 971, what the paper solves per
//!   speed) and Newton on the condensed 2R × 2R system for the R branch
//!   roots through the lattice transfer function (wake eliminated: the fast
//!   path's per-speed work);
//! - `duke_sweep_141_speeds`: the case's own grid (5–40 m/s by 0.25) on the
//!   fast and full-order paths, side by side (the full one takes ≈ 1 min
//!   per iteration, so this group runs ≈ 10 min).
//! - `duke_basis`: the per-geometry work (lattice, A⁻¹B, then the wake
//!   elimination for the fast path), which a sweep or a hinge-stiffness
//!   study pays once and a fold-angle study once per angle.
//!
//! The sweep groups build those bases once outside the timed loops.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::c64;
use fw_core::aeroelastic::{FastOrder, FullOrder, RootSource, Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline::{self, FlutterModel};

fn duke_model(solver: Solver) -> FlutterModel {
    let case = Case::duke();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let t = std::time::Instant::now();
    let basis = pipeline::aero_basis(&case, &comps, solver).unwrap();
    eprintln!("{solver:?} basis in {:.2} s", t.elapsed().as_secs_f64());
    pipeline::flutter_model(&case, &system, &basis).unwrap()
}

fn bench(c: &mut Criterion) {
    let model = duke_model(Solver::Fast);
    let full = FullOrder {
        lattice: model.lattice.get().unwrap(),
        structure: &model.structure,
        density: 1.225,
        scheme: Scheme::Exact,
    };
    let fast = FastOrder::new(
        model.transfer.as_ref().unwrap(),
        &model.lattice,
        &model.structure,
        1.225,
        Scheme::Exact,
    );
    // Branch roots at 19.75 m/s as the Newton guesses at 20 m/s (one grid step).
    let sweep = pipeline::sweep_model(
        &model,
        1.225,
        &Case::duke().speeds(),
        Scheme::Exact,
        &|_| {},
    )
    .unwrap();
    let k = sweep
        .speeds
        .iter()
        .position(|&u| (u - 19.75).abs() < 1e-9)
        .unwrap();
    let guesses: Vec<c64> = sweep
        .branches
        .iter()
        .map(|b| c64::new(b.damping[k], 2.0 * std::f64::consts::PI * b.frequency_hz[k]))
        .collect();
    let case = Case::duke();
    let comps = pipeline::component_modes(&case).unwrap();
    let mut g = c.benchmark_group("duke_basis");
    g.sample_size(10);
    g.bench_function("fast_basis", |b| {
        b.iter(|| pipeline::aero_basis(&case, &comps, Solver::Fast).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("duke_one_speed");
    g.sample_size(10);
    g.bench_function("full_order_roots", |b| b.iter(|| full.roots(20.0).unwrap()));
    g.bench_function("newton_branch_roots", |b| {
        b.iter(|| fast.newton_roots(20.0, 1.0, &guesses).unwrap())
    });
    g.finish();

    let speeds141 = Case::duke().speeds();
    let full_model = FlutterModel {
        structure: model.structure.clone(),
        lattice: model.lattice.clone(),
        transfer: None,
    };
    let mut g = c.benchmark_group("duke_sweep_141_speeds");
    g.sample_size(10);
    g.bench_function("fast", |b| {
        b.iter(|| pipeline::sweep_model(&model, 1.225, &speeds141, Scheme::Exact, &|_| {}).unwrap())
    });
    g.bench_function("full", |b| {
        b.iter(|| {
            pipeline::sweep_model(&full_model, 1.225, &speeds141, Scheme::Exact, &|_| {}).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
