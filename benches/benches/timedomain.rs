//! The time march of Eq. (19) on the duke case (issue 17's targets):
//!
//! - `duke_simulate_20ms`: 10 s of simulated response at 20 m/s (19 685
//!   lattice steps, goal ≤ 2 s wall), beside 1 s (the cost is linear in
//!   the duration and the memory flat: the samples stream to a sink that
//!   keeps nothing, the march holds one state). The run starts from rest:
//!   the linear duke model flutters at 11.35 m/s, so a disturbed run at
//!   20 m/s blows up within a fraction of a second, and the per-step work
//!   (the wake's free step, the 2R structural solve, the outputs) does not
//!   depend on the state.
//! - `duke_lco_30_speeds`: the LCO diagram at 30 speeds (5–19.5 m/s by
//!   0.5, 5 s each, freeplay of 0.5° on both hinges, the default impulse),
//!   goal ≤ 60 s on 2 cores; runs that blow up stop at the blow-up, as
//!   `fw lco` does.
//!
//! The time model (modes, lattice) is built once outside the timed loops.

use criterion::{Criterion, criterion_group, criterion_main};
use fw_core::aeroelastic::Scheme;
use fw_core::case::Case;
use fw_core::pipeline::timedomain;
use fw_core::timedomain::{LcoParams, Sample, Sink};

struct Discard;

impl Sink for Discard {
    fn record(&mut self, _: &Sample) -> fw_core::Result<()> {
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    let case = Case::duke();
    let model = timedomain::time_model(&case, &[]).unwrap();
    let mut g = c.benchmark_group("duke_simulate_20ms");
    g.sample_size(10);
    for duration in [1.0, 10.0] {
        g.bench_function(format!("{duration} s"), |b| {
            b.iter(|| {
                let (mut sim, steps) =
                    timedomain::simulation(&model, 20.0, duration, &[], Scheme::Exact).unwrap();
                sim.run(steps, 1, &mut Discard, &|_| {}).unwrap();
            })
        });
    }
    g.finish();

    let freeplay = "{kind=\"freeplay\",gap_deg=0.5}";
    let fp = case
        .with_overrides(&[
            ("B.hinge.nonlinearity".into(), freeplay.into()),
            ("C.hinge.nonlinearity".into(), freeplay.into()),
        ])
        .unwrap();
    let fp_model = timedomain::time_model(&fp, &[]).unwrap();
    let speeds: Vec<f64> = (0..30).map(|k| 5.0 + 0.5 * k as f64).collect();
    let mut g = c.benchmark_group("duke_lco_30_speeds");
    g.sample_size(10);
    g.bench_function("5 s each", |b| {
        b.iter(|| {
            timedomain::lco(
                &fp,
                &fp_model,
                &speeds,
                5.0,
                &[],
                &[],
                Scheme::Exact,
                &LcoParams::default(),
                &|_| {},
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
