//! The time march against the eigen-sweep (a consistency test: foldwing
//! against itself). With no hinge nonlinearity, the free response of the
//! march started on a branch's eigenvector decays or grows at exactly that
//! branch's root: the z identified from the marched states equals
//! `exp(λ Δt)` of the fast sweep's root (Newton continuation on the
//! lattice transfer function, a different algorithm) to ≤ 1e-8 relative.
//! Below the flutter speed the impulse response decays, above it grows.
//!
//! On the duke lattice at twice its element size (Δx = 2.032 cm, the wakes
//! as long in metres, as tests/consistency/fast_sweep_accuracy.rs), the
//! paper formulation of the embedded case.

use faer::c64;
use fw_core::aeroelastic::{March, MarchParams, Scheme, Solver, transition};
use fw_core::case::Case;
use fw_core::pipeline::{self, timedomain};
use fw_core::report::SweepResult;
use fw_core::timedomain::{History, Response, steady};

/// The coarse lattice keeps the 6 lowest system modes: at Δx = 2.032 cm
/// the 7th–10th (57–107 Hz) are sampled by under three lattice steps per
/// period at these speeds (mode 9 even turns spuriously unstable).
const COARSE: [(&str, &str); 5] = [
    ("modes.system_modes", "6"),
    ("lattice.panel_length", "0.02032"),
    ("A.wake_panels", "30"),
    ("B.wake_panels", "24"),
    ("C.wake_panels", "15"),
];

/// Sweep speeds [m/s] around the coarse lattice's flutter speed.
const SPEEDS: &[f64] = &[6.0, 8.0, 10.0, 12.0, 14.0];

fn coarse_case() -> Case {
    let ov: Vec<(String, String)> = COARSE
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Case::duke().with_overrides(&ov).unwrap()
}

fn sweep(case: &Case, speeds: &[f64]) -> SweepResult {
    pipeline::sweep(case, speeds, Solver::Fast, Scheme::Exact, &|_| {}).unwrap()
}

/// z from a marched sequence y_k that holds one complex pair: the
/// least-squares fit of `y_{k+2} = p y_{k+1} − q y_k` (p = 2 Re z,
/// q = |z|²) over every state component.
fn identify(y: &[Vec<f64>]) -> c64 {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..y.len() - 2 {
        for ((a, b), c) in y[k].iter().zip(&y[k + 1]).zip(&y[k + 2]) {
            let (u, v, w) = (*b, -a, *c);
            a11 += u * u;
            a12 += u * v;
            a22 += v * v;
            b1 += u * w;
            b2 += v * w;
        }
    }
    let det = a11 * a22 - a12 * a12;
    let p = (b1 * a22 - b2 * a12) / det;
    let q = (a11 * b2 - a12 * b1) / det;
    c64::new(0.5 * p, (q - 0.25 * p * p).max(0.0).sqrt())
}

#[test]
#[allow(non_snake_case)]
fn free_response_decays_and_grows_at_the_sweep_roots() {
    let case = coarse_case();
    let model = timedomain::time_model(&case, &[]).unwrap();
    let reference = sweep(&case, SPEEDS);
    let critical = reference.critical.as_ref().expect("a flutter speed").speed;
    eprintln!("coarse duke: critical {critical:.3} m/s");
    for (k, &speed) in reference.speeds.iter().enumerate().skip(1) {
        let dt = model.lattice.dt(speed);
        let S = transition(
            &model.lattice,
            &model.structure,
            speed,
            model.density,
            Scheme::Exact,
        )
        .unwrap();
        let evd = S.eigen().unwrap();
        let (U, Z) = (evd.U(), evd.S().column_vector());
        for (b, branch) in reference.branches.iter().enumerate().take(4) {
            let lambda = c64::new(
                branch.damping[k],
                std::f64::consts::TAU * branch.frequency_hz[k],
            );
            let z_sweep = (lambda * dt).exp();
            let (idx, _) = (0..Z.nrows())
                .map(|i| (i, (Z[i] - z_sweep).norm()))
                .fold((0, f64::INFINITY), |a, c| if c.1 < a.1 { c } else { a });
            // Start the march on Re v (v and its conjugate: one pair).
            let v: Vec<f64> = (0..U.nrows()).map(|i| U[(i, idx)].re).collect();
            let n = model.lattice.n_gamma();
            let R = model.lattice.n_modes();
            let mut march = March::new(
                &model.lattice,
                &model.structure,
                speed,
                model.density,
                Scheme::Exact,
                None,
                MarchParams::default(),
            )
            .unwrap();
            march.set_state(&v[..n], &v[n..n + R], &v[n + R..]).unwrap();
            let mut ys = Vec::new();
            for _ in 0..12 {
                let mut y = march.gamma();
                y.extend_from_slice(march.structural_state());
                ys.push(y);
                march.step().unwrap();
            }
            let z_march = identify(&ys);
            let rel = (z_march - z_sweep).norm() / z_sweep.norm();
            eprintln!(
                "U = {speed} m/s branch {}: |z| sweep {:.10} march {:.10}, rel. diff {rel:.1e}",
                b + 1,
                z_sweep.norm(),
                z_march.norm()
            );
            assert!(rel <= 1e-8, "U = {speed}, branch {}: {rel:e}", b + 1);
            // Decays below the flutter speed, the flutter branch grows above.
            if speed < critical {
                assert!(z_march.norm() < 1.0, "U = {speed} branch {}", b + 1);
            }
        }
        let unstable = reference.branches.iter().any(|br| br.damping[k] > 0.0);
        assert_eq!(unstable, speed > critical, "U = {speed}");
    }
}

/// The impulse response (the default disturbance, sensor B.tip_te) of the
/// linear march: stable below the flutter speed, growing above.
#[test]
fn impulse_response_decays_below_flutter_and_grows_above() {
    let case = coarse_case();
    let model = timedomain::time_model(&case, &[]).unwrap();
    let critical = sweep(&case, SPEEDS).critical.unwrap().speed;
    let dist = timedomain::disturbances(&model, &[]).unwrap();
    for (speed, expect) in [
        (0.8 * critical, Response::Stable),
        (1.05 * critical, Response::Growing),
    ] {
        let (mut sim, steps) =
            timedomain::simulation(&model, speed, 1.0, &dist, Scheme::Exact).unwrap();
        let mut h = History::default();
        sim.run(steps, 1, &mut h, &|_| {}).unwrap();
        let v: Vec<f64> = h.velocity.iter().map(|s| s[0]).collect();
        let tail = &v[v.len() / 2..];
        let s = steady(tail, sim.dt(), &Default::default());
        eprintln!(
            "U = {speed:.2} m/s: {:?}, window peaks {:?}",
            s.response, s.window_peaks
        );
        assert_eq!(s.response, expect, "U = {speed}");
    }
}
