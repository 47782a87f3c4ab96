//! End-to-end validation of the aeroelastic stage (Eqs. 14, 18–20) and the
//! lattice: the classical two-degree-of-freedom typical section (heave h,
//! pitch α) on a very high aspect-ratio rigid wing, against 2-D Theodorsen
//! flutter theory.
//!
//! Case: Hodges & Pierce, *Introduction to Structural Dynamics and
//! Aeroelasticity* (2nd ed., 2011), Sec. 5.5 flutter example: a = −1/5,
//! e = −1/10 (x_θ = e − a = 0.1), μ = m/(πρb²) = 20, r² = 6/25,
//! σ = ω_h/ω_θ = 2/5. Their p-k/Theodorsen result is U_F/(bω_θ) ≈ 2.17,
//! ω_F/ω_θ ≈ 0.64 (read from their Figs. 5.13–5.14). The test recomputes
//! the 2-D reference itself with the k-method on Theodorsen's loads (exact
//! C(k) from Bessel functions would be ideal; R. T. Jones' two-term
//! approximation C(k) ≈ 1 − 0.165/(1 − 0.0455 i/k) − 0.335/(1 − 0.3 i/k)
//! is within ~1 % and is used), checks it against the book's value, then
//! compares the lattice's flutter speed and frequency with it.
//!
//! The lattice wing is a semi-span of aspect ratio s/c = 12 on the
//! reflection plane (full aspect ratio 24), 8 strips, wake 8 chords
//! (relaxed), at Δx = c/8 and c/16, swept by the fast path (equal to the
//! dense full-order sweep to 1e-10 m/s, tests/consistency). Measured:
//!
//! | Δx | U_F vs 2-D | f_F vs 2-D |
//! |---|---|---|
//! | c/8  | −0.09 % | +5.47 % |
//! | c/16 | +0.69 % | +3.30 % |
//!
//! (a semi-span of 30 c at c/8 gives −0.39 %, +4.86 %: the frequency offset
//! is not a finite-span effect but the Δx discretisation of the apparent
//! mass term of Eq. (15), first order in Δx as in the Theodorsen test of
//! the lattice). Asserted: the speed within 2 % at both Δx (an a priori
//! bound for aspect ratio 24 and the discrete wake), the frequency error
//! decreasing with Δx, and its first-order Richardson extrapolation
//! 2 f(c/16) − f(c/8) within 2 % of the 2-D value. A sign or scaling error
//! in the pressure (Eq. 15), the downwash map (Eq. 13) or the structural
//! step moves these by far more.

use fw_core::aero::{DenseLattice, LatticeTransfer};
use fw_core::aeroelastic::{Scheme, TrackParams, sweep_fast};
use fw_core::report::InstabilityKind;
use fw_tests::typical_section::{LatticeSection, LatticeSpec, Section, theodorsen_flutter};

#[test]
fn theodorsen_typical_section_reference() {
    // Hodges & Pierce Sec. 5.5: U_F/(bω_θ) ≈ 2.17, ω_F/ω_θ ≈ 0.64.
    let s = Section {
        a: -0.2,
        x_theta: 0.1,
        mu: 20.0,
        r2: 0.24,
        sigma: 0.4,
    };
    let (u, w) = theodorsen_flutter(&s);
    eprintln!("2-D k-method: U_F/(bω_θ) = {u:.4}, ω_F/ω_θ = {w:.4}");
    assert!((u - 2.17).abs() < 0.05, "{u}");
    assert!((w - 0.64).abs() < 0.03, "{w}");
}

/// Flutter speed [m/s] and frequency [Hz] of the section on a lattice of
/// `n_chord` elements per chord.
fn lattice_flutter(s: &Section, n_chord: usize) -> (f64, f64) {
    let spec = LatticeSpec {
        b: 0.05,
        omega_theta: 2.0 * std::f64::consts::PI * 10.0,
        density: 1.225,
        n_chord,
        span_chords: 12.0,
        strips: 8,
        wake_chords: 8,
        speeds: [4.0, 10.0, 0.5],
    };
    let sec = LatticeSection::new(s, &spec);
    let speeds = sec.case.speeds();
    let transfer = LatticeTransfer::from_operator(&sec.map.operator).unwrap();
    let res = sweep_fast(
        &DenseLattice::from_map(sec.map.clone()),
        &transfer,
        &sec.structure,
        spec.density,
        &speeds,
        Scheme::Exact,
        &TrackParams::default(),
        &|_| {},
    )
    .unwrap();
    let crit = res.critical.expect("the section flutters in 4–10 m/s");
    assert_eq!(crit.kind, InstabilityKind::Flutter);
    (crit.speed, crit.frequency_hz)
}

#[test]
#[ignore = "validation tier"]
fn typical_section_flutter_on_the_lattice() {
    let s = Section {
        a: -0.2,
        x_theta: 0.1,
        mu: 20.0,
        r2: 0.24,
        sigma: 0.4,
    };
    let (u2d, w2d) = theodorsen_flutter(&s);
    let (b, omega_theta) = (0.05, 2.0 * std::f64::consts::PI * 10.0);
    let u_ref = u2d * b * omega_theta;
    let f_ref = w2d * omega_theta / (2.0 * std::f64::consts::PI);
    let (u8, f8) = lattice_flutter(&s, 8);
    let (u16, f16) = lattice_flutter(&s, 16);
    for (n, u, f) in [(8, u8, f8), (16, u16, f16)] {
        eprintln!(
            "lattice c/{n}: U_F = {u:.3} m/s, f_F = {f:.3} Hz; 2-D Theodorsen: {u_ref:.3} m/s, {f_ref:.3} Hz ({:+.2} %, {:+.2} %)",
            100.0 * (u / u_ref - 1.0),
            100.0 * (f / f_ref - 1.0)
        );
        assert!((u / u_ref - 1.0).abs() < 0.02);
    }
    assert!(
        (f16 - f_ref).abs() < (f8 - f_ref).abs(),
        "the frequency converges with Δx"
    );
    let f_ext = 2.0 * f16 - f8;
    eprintln!(
        "Richardson (first order): f_F = {f_ext:.3} Hz ({:+.2} %)",
        100.0 * (f_ext / f_ref - 1.0)
    );
    assert!((f_ext / f_ref - 1.0).abs() < 0.02);
}
