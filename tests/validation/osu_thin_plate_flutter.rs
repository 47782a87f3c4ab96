//! Independent whole-chain flutter check (issue 5): a cantilevered thin
//! rectangular aluminium plate wing in low-speed flow, against MSC Nastran
//! SOL 145 (doublet lattice, p-k method) on the same plate.
//!
//! Source: the public NASTRAN data set of Zhao, Prince & Kapania,
//! "Tightly Coupled Geometrically Nonlinear Structural and Aeroelastic
//! Analysis of Flexible Wing Plate Model", AIAA SciTech 2025 Forum,
//! AIAA 2025-0418, doi:10.2514/6.2025-0418 — GitHub repository
//! `ASML-OSU/plate_flutter`, commit 49004c08d4934742d12edc03372dbae80af094cf
//! (its README: the thin metal plate of Miglani et al., AIAA 2021-1497,
//! "inspired from Prof. Dowell's team's model", AIAA 2019-1862). Files:
//!
//! * `Sol145/Sol145e_pk_openjet_Nomodaldamp.bdf`: `MAT1 1 9.2418+6 3.4993+6
//!   0.097464` (E [psi], G [psi], weight density [lbf/in³]; ν left blank, so
//!   Nastran takes ν = E/2G − 1); `AERO … 5.9400 1.0761-7 0` (reference
//!   density [lbf s²/in⁴], SYMXZ = 0: isolated wing, no reflection plane —
//!   the "openjet" set-up); `FLFACT 1 0.967` (density ratio); `FLFACT 2 .1`
//!   (Mach 0.1); `CAERO1 … 36 24` boxes on the 5.94 in × 10.83 in planform;
//!   `SPC1 1 123456 1 THRU 11` (root chord clamped); `PARAM LMODES 10`;
//!   `PARAM VREF 39.37` (velocities printed in m/s); no structural damping.
//! * `NASTRAN_plate_flutter/Sol145/platedowellopenjet.dat` (the included
//!   structural model): GRIDs 0…5.94 in chordwise (11) × 0…10.83 in
//!   spanwise (21), unswept and untapered (the title "15-DEG SWEPT" is left
//!   over from Nastran example HA145E; the grid is rectangular);
//!   `PSHELL 1 1 .016` (thickness 0.016 in); `PARAM WTMASS .0025901`.
//!   The f06 grid-point weight generator (mass 0.1003181 lbf, c.g. at
//!   2.97 in, 5.415 in) confirms this is the model that was run.
//! * `Sol145/sol145e_pk_openjet_nomodaldamp.f06`: real eigenvalues (page
//!   108) 4.3457, 17.073, 27.121, 56.379, 76.387 Hz …; FLUTTER SUMMARY,
//!   POINT 2 (pages 117–118): damping g = −1.6869e−2 at 16.3167 m/s
//!   (11.5286 Hz) and +7.3000e−3 at 16.7267 m/s (11.2361 Hz) — linear
//!   interpolation gives the reference flutter point **U_F = 16.60 m/s,
//!   f_F = 11.32 Hz**; POINT 1 (page 115) turns into a real root that
//!   crosses zero between 21.6487 and 22.0589 m/s: divergence at
//!   **U_D = 21.94 m/s**.
//!
//! This is a computed (linear potential-flow) reference, not a wind-tunnel
//! measurement: a different code and a different unsteady method (the
//! frequency-domain doublet lattice, Mach 0.1) on exactly the same plate
//! and air, so the comparison isolates the chain itself — plate modes,
//! time-domain vortex lattice, discrete-time state space.
//!
//! Units converted here: 1 in = 0.0254 m, 1 lbf = 4.4482216 N, 1 psi =
//! 6894.757 Pa. E = 63.720 GPa, ν = 9.2418/(2·3.4993) − 1 = 0.32052,
//! ρ_s = 0.097464 · 0.0025901 lbf s²/in⁴ = 2697.8 kg/m³, h = 0.4064 mm,
//! c = 0.150876 m, s = 0.275082 m, ρ_air = 0.967 · 1.0761e−7 lbf s²/in⁴ =
//! 1.11207 kg/m³.
//!
//! Measured on this machine (2026-12), structural mesh 10 × 20 (Nastran's
//! own 10 × 20 CQUAD4 grid); natural frequencies 4.345, 17.10, 27.06,
//! 56.33, 75.77 Hz (within 0.25 % of Nastran for the first four, 0.8 %
//! for the fifth):
//!
//! | Δx | strips | wake | U_F [m/s] | f_F [Hz] | U_D [m/s] |
//! |---|---|---|---|---|---|
//! | c/10 | 18 | 6 c  | 16.06 (−3.3 %) | 11.75 (+3.7 %) | 21.80 (−0.7 %) |
//! | c/10 | 18 | 12 c | 16.06 | 11.76 | — |
//! | c/10 | 28 | 6 c  | 16.18 | 11.73 | — |
//! | c/16 | 18 | 6 c  | 16.33 (−1.6 %) | 11.52 (+1.8 %) | — |
//! | c/16 | 28 | 6 c  | 16.44 (−1.0 %) | 11.50 (+1.6 %) | — |
//! | c/20 | 28 | 6 c  | 16.52 (−0.5 %) | 11.43 (+1.0 %) | — |
//!
//! The wake length does not matter (6 → 12 chords: < 0.1 %); the lattice
//! step does, at first order (c/10 → c/16: +1.7 % in speed, −2.0 % in
//! frequency, towards Nastran), as in the typical-section test; from c/16
//! to c/20 (28 strips) the change is down to +0.5 % and −0.6 %, and 18 → 28
//! strips moves the c/16 point by +0.7 %, −0.2 %. The c/20 point costs
//! ~5 min on 2 cores, so the test runs c/16 × 18 strips (whole test
//! ~40 s). At c/10 the 97 Hz and 135 Hz branches also show a spurious
//! slight positive damping (reduced frequency ωb/U ≈ 4.6 is under-resolved
//! by ten chordwise panels); at c/16 it is gone, so the test uses c/16.
//!
//! The p-k half of issue 18 (`osu_thin_plate_pk_matches_nastran_pk`):
//! foldwing's p-k sweep (`fw sweep --method pk`) at Δx = c/16 on
//! Nastran's own velocity grid of POINT 2 (FLUTTER SUMMARY, pages 117–118,
//! VELOCITY / DAMPING / FREQUENCY columns, quoted in [`NASTRAN_VG`]) side
//! by side with Nastran's p-k and foldwing's eigen-sweep (docs/pk.md,
//! section generated here; `FW_BLESS=1 cargo test --release -p fw-tests
//! --test validation osu_thin_plate_pk -- --include-ignored`). The run's
//! MKAERO2 list is k = 0.001 … 0.200 (step 0.001), its FLUTTER EPS 1e-3;
//! its flutter point converges at KFREQ 0.3349, beyond the list (Nastran
//! extrapolates; foldwing's p-k refuses to).
//!
//! Asserted (issue 5): at Δx = c/16 the critical instability is flutter of
//! the second (first-torsion) branch with speed and frequency within 5 %
//! of Nastran; refining c/10 → c/16 moves it towards Nastran (speed up,
//! frequency down) by less than 3 %; the coarse sweep, extended to 23 m/s,
//! also finds divergence within 5 % of Nastran's.

use std::fmt::Write as _;
use std::sync::OnceLock;

use fw_core::aeroelastic::{Scheme, Solver};
use fw_core::case::Case;
use fw_core::pipeline;
use fw_core::report::{CrossingKind, InstabilityKind, SweepResult};

/// Nastran SOL 145 flutter speed [m/s] (interpolated, see the header).
const U_F_REF: f64 = 16.60;
/// Nastran SOL 145 flutter frequency [Hz].
const F_F_REF: f64 = 11.32;
/// Nastran SOL 145 divergence speed [m/s].
const U_D_REF: f64 = 21.94;
/// Nastran SOL 145 p-k, POINT 2 (first torsion), f06 pages 117–118: the
/// velocity [m/s] (PARAM VREF 39.37), damping g and frequency [Hz] rows
/// from 14.27 to 19.19 m/s, quoted.
const NASTRAN_VG: [(f64, f64, f64); 13] = [
    (14.265939, -8.1631501e-2, 12.944212),
    (14.675895, -7.4567247e-2, 12.674783),
    (15.086106, -6.5037368e-2, 12.396837),
    (15.496317, -5.2578495e-2, 12.111827),
    (15.906528, -3.6688735e-2, 11.821612),
    (16.316739, -1.6868966e-2, 11.528633),
    (16.726695, 7.2999915e-3, 11.236057),
    (17.136906, 3.6102519e-2, 10.947347),
    (17.547117, 6.9669837e-2, 10.665158),
    (17.957328, 1.0779964e-1, 10.392673),
    (18.367539, 1.5008863e-1, 10.131813),
    (18.777496, 1.9595374e-1, 9.8835143),
    (19.187706, 2.4484626e-1, 9.6472088),
];
/// Chord [m]: 5.94 in.
const CHORD: f64 = 0.150876;

/// The plate as a case file; `n_dx` chordwise lattice panels (also the
/// case of tests/validation/osu_nastran_modes_flutter.rs).
pub(crate) fn plate(n_dx: usize, strips: usize, wake_chords: usize) -> Case {
    let text = format!(
        r#"
title = "ASML-OSU/plate_flutter thin aluminium plate, open jet (AIAA 2025-0418 data set)"

[flow]
density = 1.11207      # [kg/m^3] [quoted] AERO RHOREF 1.0761e-7 lbf s^2/in^4 x FLFACT 1 ratio 0.967
speeds = [14.0, 19.0, 1.0]  # [m/s] [assumed] replaced by the test's grid

[lattice]
panel_length = {dx}    # [m] [assumed] c/{n_dx}, chosen by the convergence study in the header
wake_relaxation = 0.99 # [assumed] the project's default truncated-wake factor
mirror = false         # [quoted] AERO SYMXZ = 0: isolated wing in an open jet, no wall image

[modes]
component_modes = 10   # [quoted] PARAM LMODES 10
system_modes = 10      # [quoted] one component: all 10 modes, as in the Nastran run
damping_ratio = 0.0    # [quoted] "Nomodaldamp": TABDMP1/SDAMPING commented out

[materials.al]
youngs_modulus = 63.720e9  # [Pa] [quoted] MAT1 E = 9.2418e6 psi
poisson_ratio = 0.32052    # [-] [quoted] MAT1 G = 3.4993e6 psi, nu = E/2G - 1
density = 2697.8           # [kg/m^3] [quoted] MAT1 0.097464 lbf/in^3 x WTMASS 0.0025901

[[components]]
name = "W"
material = "al"
thickness = 4.064e-4   # [m] [quoted] PSHELL T = 0.016 in
root_chord = {CHORD}   # [m] [quoted] GRID x = 0 ... 5.94 in
tip_chord = {CHORD}    # [m] [quoted] untapered
span = 0.275082        # [m] [quoted] GRID y = 0 ... 10.83 in
le_sweep = 0.0         # [deg] [quoted] unswept grid
mesh = [10, 20]        # [quoted] Nastran's 10 x 20 CQUAD4 mesh (modes converged, see header)
strips = {strips}      # [assumed] spanwise lattice strips (Nastran: 36 DLM boxes)
wake_panels = {wake}   # [assumed] {wake_chords} chords of wake; 12 chords changes nothing
support = "clamped"    # [quoted] SPC1 123456 on the root grids 1-11
"#,
        dx = CHORD / n_dx as f64,
        wake = wake_chords * n_dx,
    );
    Case::from_toml_str(&text).expect("plate case")
}

fn grid(start: f64, stop: f64, step: f64) -> Vec<f64> {
    let n = ((stop - start) / step).round() as usize;
    (0..=n).map(|i| start + step * i as f64).collect()
}

/// The sweep of the plate case with `chordwise` panels over `lo..=hi` m/s
/// by 1 m/s.
fn sweep(chordwise: usize, lo: f64, hi: f64, solver: Solver) -> fw_core::report::SweepResult {
    pipeline::sweep(
        &plate(chordwise, 18, 6),
        &grid(lo, hi, 1.0),
        solver,
        Scheme::Exact,
        &|_| {},
    )
    .expect("plate sweep")
}

/// The asserted c/16 eigen-sweep over 14–19 m/s, shared by both tests.
fn fine_eigen() -> &'static SweepResult {
    static S: OnceLock<SweepResult> = OnceLock::new();
    S.get_or_init(|| sweep(16, 14.0, 19.0, Solver::Fast))
}

/// The c/10 eigen-sweep over 14–23 m/s, past divergence, shared by the
/// flutter test and the fast/full divergence consistency test.
fn coarse_eigen() -> &'static SweepResult {
    static S: OnceLock<SweepResult> = OnceLock::new();
    S.get_or_init(|| sweep(10, 14.0, 23.0, Solver::Fast))
}

fn rel(x: f64, reference: f64) -> f64 {
    (x - reference) / reference
}

#[test]
#[ignore = "validation tier"]
fn osu_thin_plate_flutter_matches_nastran() {
    // Fine lattice: the asserted result.
    let fine = fine_eigen();
    let crit = fine.critical.clone().expect("an instability in 14-19 m/s");
    eprintln!(
        "c/16: critical {} at U = {:.3} m/s ({:+.2} %), f = {:.3} Hz ({:+.2} %)",
        crit.kind,
        crit.speed,
        100.0 * rel(crit.speed, U_F_REF),
        crit.frequency_hz,
        100.0 * rel(crit.frequency_hz, F_F_REF)
    );
    assert_eq!(crit.kind, InstabilityKind::Flutter);
    let onset = fine
        .flutter
        .iter()
        .find(|p| p.kind == CrossingKind::Onset && p.speed == crit.speed)
        .expect("the critical point is a flutter onset");
    assert_eq!(onset.branch, 1, "flutter of the first-torsion branch");
    assert!(
        rel(crit.speed, U_F_REF).abs() < 0.05,
        "flutter speed {:.3} m/s vs Nastran {U_F_REF}",
        crit.speed
    );
    assert!(
        rel(crit.frequency_hz, F_F_REF).abs() < 0.05,
        "flutter frequency {:.3} Hz vs Nastran {F_F_REF}",
        crit.frequency_hz
    );

    // Coarse lattice, extended past divergence: convergence trend and U_D.
    let coarse = coarse_eigen();
    let c = coarse
        .flutter
        .iter()
        .find(|p| p.kind == CrossingKind::Onset && p.branch == 1)
        .expect("coarse flutter onset of the torsion branch");
    let du = rel(crit.speed, c.speed);
    let df = rel(crit.frequency_hz, c.frequency_hz);
    eprintln!(
        "c/10: U = {:.3} m/s, f = {:.3} Hz; c/10 -> c/16: {:+.2} % speed, {:+.2} % frequency",
        c.speed,
        c.frequency_hz,
        100.0 * du,
        100.0 * df
    );
    assert!(du > 0.0 && du < 0.03, "speed change c/10 -> c/16: {du:e}");
    assert!(
        df < 0.0 && df > -0.03,
        "frequency change c/10 -> c/16: {df:e}"
    );
    let div = coarse.divergence.clone().expect("divergence below 23 m/s");
    eprintln!(
        "c/10: divergence at U = {:.3} m/s ({:+.2} %)",
        div.speed,
        100.0 * rel(div.speed, U_D_REF)
    );
    assert!(
        rel(div.speed, U_D_REF).abs() < 0.05,
        "divergence {:.3} m/s vs Nastran {U_D_REF}",
        div.speed
    );
}

/// Consistency, not validation: the fast path's divergence of the c/10
/// plate (sign of det T(1), bisection, 20–23 m/s) against the dense
/// full-order pencil of Eq. (20), `z L y = −R y`: `det(L + R) / det L =
/// Π (1 − z_i)` is negative exactly when an odd number of real roots lies
/// beyond z = 1, so the full-order divergence lies within h of the fast
/// one when that sign flips between `U − h` and `U + h`, h = min(0.01 m/s,
/// error estimate + 0.005 m/s) — and against the 14–23 m/s sweep of the
/// flutter test.
#[test]
#[ignore = "validation tier"]
fn osu_thin_plate_divergence_fast_matches_full() {
    let case = plate(10, 18, 6);
    let near = sweep(10, 20.0, 23.0, Solver::Fast)
        .divergence
        .expect("fast divergence in 20-23 m/s");
    let h = 0.01f64.min(near.error_estimate + 0.005);
    let divergent = |u: f64| {
        let p = pipeline::state_space(&case, u, Scheme::Exact).expect("the plate's pencil");
        det_sign(&(&p.lhs + &p.rhs)) * det_sign(&p.lhs) < 0.0
    };
    eprintln!(
        "c/10: divergence fast {:.4} m/s (estimate {:.1e}); full-order pencil checked at ±{h:.1e}",
        near.speed, near.error_estimate
    );
    assert!(
        !divergent(near.speed - h),
        "full order divergent below {near:?}"
    );
    assert!(
        divergent(near.speed + h),
        "full order not divergent above {near:?}"
    );
    let div = coarse_eigen()
        .divergence
        .clone()
        .expect("divergence below 23 m/s");
    assert!(
        (near.speed - div.speed).abs() <= 0.01,
        "{near:?} vs {div:?}"
    );
}

/// The sign of det A (±1; 0 if singular), from its partial-pivoting LU:
/// the signs of U's diagonal and the parity of the row permutation (the
/// determinant itself over- or underflows at n ≈ 10³).
fn det_sign(a: &faer::Mat<f64>) -> f64 {
    let lu = a.partial_piv_lu();
    let u = lu.U();
    let mut sign = 1.0;
    for i in 0..u.nrows() {
        let d = u[(i, i)];
        if d == 0.0 {
            return 0.0;
        }
        sign *= d.signum();
    }
    let (forward, _) = lu.P().arrays();
    let mut seen = vec![false; forward.len()];
    for start in 0..forward.len() {
        let mut len = 0;
        let mut j = start;
        while !seen[j] {
            seen[j] = true;
            j = forward[j];
            len += 1;
        }
        if len % 2 == 0 && len > 0 {
            sign = -sign;
        }
    }
    sign
}

/// The first onset of branch 1 (first torsion): (speed, frequency).
fn torsion_onset(r: &SweepResult) -> (f64, f64) {
    let f = r
        .flutter
        .iter()
        .find(|p| p.kind == CrossingKind::Onset && p.branch == 1)
        .expect("flutter onset of the torsion branch");
    (f.speed, f.frequency_hz)
}

#[test]
#[ignore = "validation tier"]
fn osu_thin_plate_pk_matches_nastran_pk() {
    let case = plate(16, 18, 6);
    let grid: Vec<f64> = NASTRAN_VG.iter().map(|r| r.0).collect();
    let pk = pipeline::sweep_pk(&case, &grid, &|_| {}).expect("p-k sweep of the plate");
    let crit = pk.critical.clone().expect("an instability in 14-19 m/s");
    assert_eq!(crit.kind, InstabilityKind::Flutter);
    let (up, fp) = torsion_onset(&pk);
    assert_eq!(crit.speed, up, "the critical point is the torsion onset");
    let (ue, fe) = torsion_onset(fine_eigen());
    // Validation: Nastran's p-k on the same plate (doublet lattice), within
    // the 5 % of the eigen-sweep's own check.
    assert!(
        rel(up, U_F_REF).abs() < 0.05,
        "p-k U_F {up} vs Nastran {U_F_REF}"
    );
    assert!(
        rel(fp, F_F_REF).abs() < 0.05,
        "p-k f_F {fp} vs Nastran {F_F_REF}"
    );
    // Consistency: p-k against the eigen-sweep on the same lattice, within
    // the eigen-sweep's structural-step term (ωΔt)²/12 (docs/pk.md) plus
    // the default list's interpolation.
    let dt = CHORD / 16.0 / ue;
    let bound = (2.0 * std::f64::consts::PI * fe * dt).powi(2) / 12.0;
    eprintln!(
        "p-k {up:.4} m/s {fp:.4} Hz; eigen {ue:.4} {fe:.4}; rel {:.2e} (bound {bound:.2e})",
        rel(up, ue)
    );
    assert!(rel(up, ue).abs() < bound, "p-k {up} vs eigen {ue}");
    // The V-g curve: the sign of g agrees with Nastran's at every one of
    // its velocities outside the interval between the two flutter speeds.
    let g = pk.branches[1].g.as_ref().expect("p-k g");
    let (lo, hi) = (up.min(U_F_REF), up.max(U_F_REF));
    for (j, &(v, gn, _)) in NASTRAN_VG.iter().enumerate() {
        let gf = g[j].expect("a complex torsion root");
        if v < lo || v > hi {
            assert_eq!(
                gf > 0.0,
                gn > 0.0,
                "g at {v} m/s: foldwing {gf}, Nastran {gn}"
            );
        }
    }
    let mut out = String::new();
    let _ = write!(
        out,
        "The OSU thin plate (`tests/validation/osu_thin_plate_flutter.rs`: Zhao, Prince & \
         Kapania, AIAA 2025-0418, data set `ASML-OSU/plate_flutter`), Δx = c/16, 18 strips; \
         branch 2 (first torsion) at Nastran's velocities of POINT 2. Nastran: SOL 145 p-k, \
         doublet lattice at Mach 0.1 (f06 pages 117–118, quoted); foldwing: `--method pk` \
         (default k list, {} nodes):\n\n\
         | V [m/s] | g Nastran | g foldwing p-k | f Nastran [Hz] | f foldwing p-k [Hz] | k foldwing |\n\
         |---|---|---|---|---|---|\n",
        pk.pk.as_ref().map_or(0, |p| p.reduced_frequencies.len())
    );
    let br = &pk.branches[1];
    for (j, &(v, gn, fnas)) in NASTRAN_VG.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {v:.4} | {gn:+.4} | {:+.4} | {fnas:.3} | {:.3} | {:.4} |",
            g[j].unwrap_or(f64::NAN),
            br.frequency_hz[j],
            br.reduced_frequency.as_ref().map_or(f64::NAN, |k| k[j])
        );
    }
    let _ = write!(
        out,
        "\nFlutter of the torsion branch:\n\n| | U_F [m/s] | f_F [Hz] |\n|---|---|---|\n\
         | Nastran SOL 145 p-k (interpolated between its rows at g = 0) | {U_F_REF:.2} | {F_F_REF:.2} |\n\
         | foldwing p-k, c/16 | {up:.3} ({:+.2} %) | {fp:.3} ({:+.2} %) |\n\
         | foldwing eigen-sweep, c/16 | {ue:.3} ({:+.2} %) | {fe:.3} ({:+.2} %) |\n\
         | foldwing p-k − eigen-sweep | {:+.2e} | {:+.2e} |\n",
        100.0 * rel(up, U_F_REF),
        100.0 * rel(fp, F_F_REF),
        100.0 * rel(ue, U_F_REF),
        100.0 * rel(fe, F_F_REF),
        up - ue,
        fp - fe
    );
    fw_tests::generated::check_section(
        "pk.md",
        "pk-osu",
        &out,
        "FW_BLESS=1 cargo test --release -p fw-tests --test validation osu_thin_plate_pk -- --include-ignored",
    );
}
