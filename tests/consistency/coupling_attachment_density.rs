//! Consistency of the component mode synthesis (issue 3, test d): once the
//! attachment points are dense, the system modes do not depend on how many
//! points share a given total hinge stiffness.
//!
//! Case: the embedded duke case (Tang & Dowell 2008, Sec. III; inputs as
//! labelled in duke.toml), with each hinge's points replaced by n points at
//! the centres of n equal intervals of the hinge chord and the paper's total
//! stiffness spread evenly over them: K_A,total = 5 × 0.18, K_B,total =
//! 3 × 0.18 N m/rad (so the energy of a uniform relative rotation is the
//! same for every n). Regression at this mesh, not a published value.
//!
//! Measured with the default `CouplingParams` (rank tolerance 1e-3):
//!
//! | n | rank C | f₁ | f₂ | f₃ | f₄ | f₅ | f₆ [Hz] |
//! |---|---|---|---|---|---|---|---|
//! | 5 | 10 | 3.138 | 12.915 | 19.284 | 33.464 | 43.518 | 58.846 |
//! | 10 | 15 | 3.170 | 13.017 | 24.067 | 34.488 | 60.272 | 67.745 |
//! | 20 | 15 | 3.166 | 13.014 | 23.997 | 34.480 | 60.158 | 67.484 |
//! | 40 | 15 | 3.166 | 13.013 | 23.978 | 34.478 | 60.130 | 67.428 |
//! | 80 | 15 | 3.166 | 13.013 | 23.974 | 34.478 | 60.126 | 67.417 |
//!
//! With a round-off rank tolerance (1e-10) the same sequence locks: rank 34
//! of 36 coordinates and only two system modes left from n = 20 on (see
//! `CouplingParams::rank_tolerance`); that is asserted too, as the reason
//! for the default.
//!
//! Asserted: the rank is the same for n = 20, 40, 80; the first six
//! frequencies change by less than 1e-3 (relative) from n = 20 to 40 and by
//! less than 3e-4 from 40 to 80; the strict tolerance leaves ≤ 2 modes.

use fw_core::case::Case;
use fw_core::coupling::CouplingParams;
use fw_core::pipeline;
use fw_core::structure::PlateModes;

fn points(chord: f64, n: usize) -> String {
    let v: Vec<String> = (0..n)
        .map(|i| format!("{}", chord * (i as f64 + 0.5) / n as f64))
        .collect();
    format!("[{}]", v.join(", "))
}

fn dense(base: &Case, n: usize) -> Case {
    base.with_overrides(&[
        ("B.hinge.points".into(), points(0.24384, n)),
        (
            "B.hinge.stiffness".into(),
            format!("{}", 5.0 * 0.18 / n as f64),
        ),
        ("C.hinge.points".into(), points(0.1016, n)),
        (
            "C.hinge.stiffness".into(),
            format!("{}", 3.0 * 0.18 / n as f64),
        ),
    ])
    .unwrap()
}

fn run(case: &Case, comps: &[PlateModes], p: &CouplingParams) -> (usize, Vec<f64>) {
    let s = pipeline::system_modes_with(case, comps, p).unwrap();
    (s.constraint_rank, s.frequencies_hz())
}

#[test]
fn duke_dense_attachment_points_converge() {
    let base = Case::duke();
    // The plates do not depend on the hinge: computed once (the paper's point).
    let comps = pipeline::component_modes(&base).unwrap();
    let p = CouplingParams::default();
    let results: Vec<(usize, Vec<f64>)> = [20, 40, 80]
        .iter()
        .map(|&n| run(&dense(&base, n), &comps, &p))
        .collect();
    for (n, (rank, f)) in [20, 40, 80].iter().zip(&results) {
        println!("n = {n}: rank {rank}, {:?}", &f[..6]);
    }
    assert_eq!(results[0].0, results[1].0);
    assert_eq!(results[1].0, results[2].0);
    for (pair, tol) in [((0, 1), 1e-3), ((1, 2), 3e-4)] {
        let (a, b) = (&results[pair.0].1, &results[pair.1].1);
        for i in 0..6 {
            let d = (a[i] - b[i]).abs() / b[i];
            assert!(d < tol, "mode {}: {} vs {} ({d:e})", i + 1, a[i], b[i]);
        }
    }
    let strict = CouplingParams {
        rank_tolerance: 1e-10,
        ..CouplingParams::default()
    };
    let (_, f) = run(&dense(&base, 40), &comps, &strict);
    assert!(f.len() <= 2, "strict tolerance left {} modes", f.len());
}
