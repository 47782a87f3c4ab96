//! Issue 7's scaling study: one 141-speed sweep of the duke case with the
//! lattice refined in Δx by 1×, 2× and 4× (wake lengths kept in metres, so
//! the wake panel counts double with each refinement; spanwise strips
//! unchanged). Prints a markdown table: lattice size, per-geometry set-up
//! (lattice and its modal products; the wake elimination of the fast path;
//! the dense `A⁻¹B`, which only the dense path and the fast path's deepest
//! fallback build), the fast sweep and its cost per speed, and one dense
//! full-order eigen-solve (the per-speed cost of the reference path).
//!
//! Run: `cargo bench --bench lattice_scaling` (≈ 2 min; the 4× set-up
//! dominates). Plain timing, not criterion: each configuration is built
//! once; the sweep is timed as the best of three.

use std::time::Instant;

use fw_core::aeroelastic::{FullOrder, RootSource, Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;

fn main() {
    println!(
        "| Δx refinement | n_Γ | lattice | wake elimination | dense A⁻¹B (fallback only) | fast sweep, 141 speeds | per speed | one full-order eigen-solve |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for f in [1usize, 2, 4] {
        let base = Case::duke();
        let mut ov = vec![(
            "lattice.panel_length".to_string(),
            format!(
                "{}",
                base.lattice.panel_length.expect("duke sets panel_length") / f as f64
            ),
        )];
        for c in &base.components {
            let w = c.wake_panels.expect("duke sets wake_panels");
            ov.push((format!("{}.wake_panels", c.name), format!("{}", w * f)));
        }
        let case = base.with_overrides(&ov).expect("refined case");
        let comps = pipeline::component_modes(&case).unwrap();
        let system = pipeline::system_modes(&case, &comps).unwrap();
        let t = Instant::now();
        let full_basis = pipeline::aero_basis(&case, &comps, Solver::Full).unwrap();
        let t_lattice = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let basis = pipeline::aero_basis(&case, &comps, Solver::Fast).unwrap();
        let t_exact = (t.elapsed().as_secs_f64() - t_lattice).max(0.0);
        let t = Instant::now();
        full_basis.lattice.get().unwrap();
        let t_dense = t.elapsed().as_secs_f64();
        drop(full_basis);
        let speeds = case.speeds();
        let best_of_three = |basis: &pipeline::AeroBasis| {
            let model = pipeline::flutter_model(&case, &system, basis).unwrap();
            let mut best = f64::INFINITY;
            let mut crit = None;
            for _ in 0..3 {
                let t = Instant::now();
                let res = pipeline::sweep_model(
                    &model,
                    case.flow.density,
                    &speeds,
                    Scheme::Exact,
                    &|_| {},
                )
                .unwrap();
                best = best.min(t.elapsed().as_secs_f64());
                crit = res.critical;
            }
            (best, crit, model)
        };
        let (best, crit, model) = best_of_three(&basis);
        let fallback = basis.lattice.is_built();
        let full = FullOrder {
            lattice: model.lattice.get().unwrap(),
            structure: &model.structure,
            density: case.flow.density,
            scheme: Scheme::Exact,
        };
        let t = Instant::now();
        full.roots(20.0).unwrap();
        let t_full = t.elapsed().as_secs_f64();
        let per = |t: f64| 1e3 * t / speeds.len() as f64;
        println!(
            "| {f}× | {} | {t_lattice:.2} s | {t_exact:.3} s | {t_dense:.2} s | {best:.3} s | {:.2} ms | {t_full:.2} s |",
            model.transfer.as_ref().map_or(0, |x| x.order()),
            per(best),
        );
        eprintln!("  {f}×: critical {crit:?}, dense fallback used: {fallback}");
    }
}
