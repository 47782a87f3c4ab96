//! The sweep is deterministic: identical results (to the last bit) with 1
//! and 2 worker threads, on both solver paths — on the duke case at twice
//! its element size (the same code paths, a quarter of the lattice states,
//! so the dense path runs in seconds).

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;

#[test]
fn duke_sweep_identical_for_1_and_2_threads() {
    let case = Case::duke()
        .with_overrides(&[
            ("lattice.panel_length".into(), "0.02032".into()),
            ("A.wake_panels".into(), "30".into()),
            ("B.wake_panels".into(), "24".into()),
            ("C.wake_panels".into(), "15".into()),
        ])
        .unwrap();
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
