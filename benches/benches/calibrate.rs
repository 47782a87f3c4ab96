//! Model updating: the duke calibration of docs/correlation.md — the paper
//! formulation (duke as embedded) fitted to the θ_C = 0° vibration-test
//! frequencies of Table 1 (data/duke_table1_test.toml) with the five free
//! parameters of the protocol (B, C spans and sweeps, E of aluminium),
//! the default multi-start (the reconstruction plus the best 2 of 8 Halton
//! points). Each sample is a whole `fw calibrate` (plates recomputed as the
//! parameters change). Goal (issue 14): < 30 s on this machine.
//!
//! Run: `cargo bench -p fw-benches --bench calibrate`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fw_core::calibrate::{CalibrationParams, FreeParameter, MeasuredData, calibrate};
use fw_core::case::Case;

const FREE: &str = "B.span=0.0889:0.2667,C.span=0.0762:0.2286,B.le_sweep=0:58,\
                    C.le_sweep=0:38.7,materials.aluminium.youngs_modulus=68e9:73e9";

fn bench_calibrate(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/duke_table1_test.toml");
    let data = MeasuredData::from_path(&path)
        .unwrap()
        .select("--use", &["theta_c_0".to_string()])
        .unwrap();
    let free = FreeParameter::parse_list(FREE).unwrap();
    let case = Case::duke();
    let params = CalibrationParams::default();
    let mut group = c.benchmark_group("calibrate_duke");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(1));
    group.bench_function("theta_c_0_five_parameters", |b| {
        b.iter(|| black_box(calibrate(&case, &data, &free, &params).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench_calibrate);
criterion_main!(benches);
