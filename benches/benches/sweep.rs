//! The eigen-sweep of the duke case (Eqs. 19–20), issue 7's speed targets:
//!
//! - `duke_one_speed`: the roots at 20 m/s four ways — the dense
//!   full-order eigenproblem (n_Γ + 2R = 971, what the paper solves per
//!   speed), the dense reduced one (r + 2R), and Newton on the condensed
//!   2R × 2R system for the R branch roots, with the exact lattice transfer
//!   function (wake eliminated: the fast path's per-speed work) and with
//!   the reduced one;
//! - `duke_sweep_141_speeds`: the case's own grid (5–40 m/s by 0.25) on the
//!   fast, reduced and full-order paths, side by side (the full one takes
//!   ≈ 1 min per iteration, so this group runs ≈ 10 min).
//!
//! - `duke_basis`: the per-geometry work (lattice, A⁻¹B, then the wake
//!   elimination for the fast path, or the balanced reduction and the
//!   Hessenberg form for the reduced one), which a sweep or a
//!   hinge-stiffness study pays once and a fold-angle study once per angle.
//!
//! The sweep groups build those bases once outside the timed loops.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::c64;
use fw_core::aeroelastic::continuation::BranchSolver;
use fw_core::aeroelastic::sweep::RootSource;
use fw_core::aeroelastic::{ExactOrder, FullOrder, ReducedOrder, Scheme, Solver};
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
    faer::set_global_parallelism(faer::Par::Seq);
    let model = duke_model(Solver::Fast);
    let reduced_model = duke_model(Solver::Reduced);
    let full = FullOrder {
        pre: &model.pre,
        structure: &model.structure,
        density: 1.225,
        scheme: Scheme::Exact,
    };
    let exact = ExactOrder {
        aero: model.exact.as_ref().unwrap(),
        full: FullOrder {
            pre: &model.pre,
            structure: &model.structure,
            density: 1.225,
            scheme: Scheme::Exact,
        },
    };
    let balanced = reduced_model.rom.as_ref().unwrap();
    let reduced = ReducedOrder {
        rom: &balanced.reduced,
        full: &balanced.full,
        structure: &reduced_model.structure,
        density: 1.225,
        scheme: Scheme::Exact,
    };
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
    g.bench_function("reduced_basis", |b| {
        b.iter(|| pipeline::aero_basis(&case, &comps, Solver::Reduced).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("duke_one_speed");
    g.sample_size(10);
    g.bench_function("full_order_roots", |b| b.iter(|| full.roots(20.0).unwrap()));
    g.bench_function("reduced_roots", |b| b.iter(|| reduced.roots(20.0).unwrap()));
    g.bench_function("newton_branch_roots", |b| {
        b.iter(|| exact.solve(20.0, 1.0, &guesses).unwrap())
    });
    g.bench_function("newton_branch_roots_reduced", |b| {
        b.iter(|| reduced.solve(20.0, 1.0, &guesses).unwrap())
    });
    g.finish();

    let speeds141 = Case::duke().speeds();
    let full_model = FlutterModel {
        structure: model.structure.clone(),
        pre: model.pre.clone(),
        rom: None,
        exact: None,
    };
    let mut g = c.benchmark_group("duke_sweep_141_speeds");
    g.sample_size(10);
    g.bench_function("fast", |b| {
        b.iter(|| pipeline::sweep_model(&model, 1.225, &speeds141, Scheme::Exact, &|_| {}).unwrap())
    });
    g.bench_function("reduced", |b| {
        b.iter(|| {
            pipeline::sweep_model(&reduced_model, 1.225, &speeds141, Scheme::Exact, &|_| {})
                .unwrap()
        })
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
