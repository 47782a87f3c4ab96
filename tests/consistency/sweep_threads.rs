//! The sweep is deterministic: identical results (to the last bit) with 1
//! and 2 worker threads, on both solver paths.

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;

#[test]
fn duke_sweep_identical_for_1_and_2_threads() {
    let case = Case::duke();
    let speeds = [10.0, 11.0, 12.0, 13.0];
    for solver in [Solver::Fast, Solver::Full] {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    pipeline::sweep(&case, &speeds, solver, Scheme::Exact, &|_| {}).unwrap()
                })
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one, two, "{solver:?}");
        assert!(
            !one.flutter.is_empty(),
            "the duke case flutters near 11.3 m/s"
        );
    }
}
