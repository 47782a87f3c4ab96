//! The eigen-sweep of the duke case (Eqs. 19–20), issue 7's speed targets:
//!
//! - `duke_one_speed`: the roots at 20 m/s three ways — the dense
//!   full-order eigenproblem (n_Γ + 2R = 971, what the paper solves per
//!   speed), the dense reduced one (r + 2R), and Newton on the condensed
//!   2R × 2R system for the R branch roots (the fast path's per-speed work);
//! - `duke_sweep_141_speeds`: the case's own grid (5–40 m/s by 0.25) on the
//!   full-order path and on the fast path, side by side (the full one takes
//!   ≈ 1 min per iteration, so this group runs ≈ 10 min).
//!
//! - `duke_basis`: the fast path's per-geometry work (lattice, A⁻¹B,
//!   balanced reduction, Hessenberg form), which a sweep or a
//!   hinge-stiffness study pays once and a fold-angle study once per angle.
//!
//! The sweep groups build that basis once outside the timed loops.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::c64;
use fw_core::aeroelastic::continuation::BranchSolver;
use fw_core::aeroelastic::sweep::RootSource;
use fw_core::aeroelastic::{FullOrder, ReducedOrder, Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline::{self, FlutterModel};

fn duke_model() -> FlutterModel {
    let case = Case::duke();
    let comps = pipeline::component_modes(&case).unwrap();
    let system = pipeline::system_modes(&case, &comps).unwrap();
    let t = std::time::Instant::now();
    let basis = pipeline::aero_basis(&case, &comps, Solver::Fast).unwrap();
    eprintln!(
        "basis: lattice + A⁻¹B + reduction (r = {}) + Hessenberg form in {:.2} s",
        basis.rom.as_ref().unwrap().order(),
        t.elapsed().as_secs_f64()
    );
    pipeline::flutter_model(&case, &system, &basis).unwrap()
}

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let model = duke_model();
    let fast_aero = model.rom.as_ref().unwrap();
    let full = FullOrder {
        pre: &model.pre,
        structure: &model.structure,
        density: 1.225,
        scheme: Scheme::Exact,
    };
    let fast = ReducedOrder {
        rom: &fast_aero.reduced,
        full: &fast_aero.full,
        structure: &model.structure,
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
    g.finish();

    let mut g = c.benchmark_group("duke_one_speed");
    g.sample_size(10);
    g.bench_function("full_order_roots", |b| b.iter(|| full.roots(20.0).unwrap()));
    g.bench_function("reduced_roots", |b| b.iter(|| fast.roots(20.0).unwrap()));
    g.bench_function("newton_branch_roots", |b| {
        b.iter(|| fast.solve(20.0, 1.0, &guesses).unwrap())
    });
    g.finish();

    let speeds141 = Case::duke().speeds();
    let full_model = FlutterModel {
        structure: model.structure.clone(),
        pre: model.pre.clone(),
        rom: None,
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
