//! Validation of the time march with a nonlinear spring
//! ([`fw_core::timedomain`], Eq. 19 with a hinge law): limit-cycle
//! oscillation (LCO) of the typical section with a hardening cubic pitch
//! spring, amplitude and frequency against airspeed.
//!
//! Source: B. H. K. Lee, S. J. Price, Y. S. Wong, "Nonlinear aeroelastic
//! analysis of airfoils: bifurcation and chaos", Prog. Aerospace Sci. 35
//! (1999) 205–334, the cubic restoring force in pitch,
//! M(α) = K_α (α + β_α α³), on their standard section: μ = 100,
//! a_h = −1/2, x_α = 1/4, r_α = 1/2, ω̄ = ω_ξ/ω_α = 0.2, no structural
//! damping, β_α = 3; linear flutter speed U*_L = U/(bω_α) = 6.2851
//! (published, Wagner's function in R. T. Jones' two-exponential form). The
//! reference curve is the first-order harmonic balance of that review (the
//! describing function of the cubic: for α = A cos ωt the fundamental of
//! α + β_α α³ is (1 + ¾ β_α A²) A cos ωt, so an LCO of pitch amplitude A
//! sits where the linear section with the pitch stiffness
//! K_eq = K_α (1 + ¾ β_α A²) is neutrally stable: U_LCO(A) = U_F(K_eq)).
//! The test evaluates it with the 2-D k-method on Theodorsen's loads (the
//! same C(k) approximation), which reproduces the published U*_L below; the
//! amplitude scales as 1/√β_α, so A √β_α against U/U_L is the curve for
//! any β_α.
//!
//! What differs from the source: the lattice wing is 3-D (a semi-span of
//! 12 chords on the reflection plane, aspect ratio 24, 8 strips, a wake of
//! 16 chords relaxed at its end), discrete in space (Δx = c/8) and time
//! (Δt = Δx/U), where the source is 2-D and continuous; the speeds are
//! therefore taken relative to each model's own linear flutter speed
//! (U/U_L, as the source plots them). The time march keeps every harmonic,
//! the reference only the first (its error grows with β_α A²).
//!
//! Asserted: the 2-D reference reproduces the published U*_L to 0.1 %; at
//! U/U_L = 1.05, 1.1, 1.2 the march settles on an LCO (the settling test of
//! `fw lco`) whose first-harmonic pitch amplitude is within 5 % of the
//! reference's and whose frequency is within 5 % of the reference's
//! (each relative to its own linear flutter frequency).
//!
//! Convergence (measured once, at U/U_L = 1.1 and 1.2; amplitude error
//! against the 2-D reference): see the table in docs/lco.md, section
//! "Typical section with a cubic pitch spring".

use fw_core::aero::{DenseLattice, LatticeTransfer};
use fw_core::aeroelastic::{Scheme, TrackParams, sweep_fast};
use fw_core::case::HingeLaw;
use fw_core::report::InstabilityKind;
use fw_core::timedomain::lco::{LcoParams, dominant_frequency, steady, tail_start};
use fw_core::timedomain::{
    Disturbance, DivergenceLimits, HingeSet, Response, Sample, Sensor, Simulation, Sink,
};
use fw_tests::typical_section::{LatticeSection, LatticeSpec, Section, theodorsen_flutter};
use rayon::prelude::*;

/// Lee, Price & Wong's standard section (module doc, published).
pub const LEE: Section = Section {
    a: -0.5,
    x_theta: 0.25,
    mu: 100.0,
    r2: 0.25,
    sigma: 0.2,
};

/// β_α of the source (published).
pub const BETA: f64 = 3.0;

/// The published linear flutter speed U*_L = U_L/(bω_α).
const U_STAR_L: f64 = 6.2851;

/// The speeds U/U_L of the comparison.
const RATIOS: [f64; 3] = [1.05, 1.1, 1.2];

/// First-order harmonic balance on the 2-D section: (U_LCO/U_L,
/// ω_LCO/ω_L) of an LCO of pitch amplitude `amp` [rad] (module doc).
pub fn harmonic_balance_2d(s: &Section, beta: f64, amp: f64) -> (f64, f64) {
    let kappa = 1.0 + 0.75 * beta * amp * amp;
    let (u0, w0) = theodorsen_flutter(s);
    let (u, w) = theodorsen_flutter(&s.with_pitch_stiffness_factor(kappa));
    // Both nondimensional by their own ω_θ: ω_θ,eq = ω_θ √κ.
    (u * kappa.sqrt() / u0, w * kappa.sqrt() / w0)
}

/// The reference pitch amplitude [rad] and frequency ratio ω/ω_L at
/// U/U_L = `ratio` (bisection on the amplitude).
pub fn reference(s: &Section, beta: f64, ratio: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, 2.0 / beta.sqrt());
    assert!(harmonic_balance_2d(s, beta, hi).0 > ratio);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if harmonic_balance_2d(s, beta, m).0 < ratio {
            lo = m;
        } else {
            hi = m;
        }
    }
    let a = 0.5 * (lo + hi);
    (a, harmonic_balance_2d(s, beta, a).1)
}

/// The lattice of the comparison (module doc): semichord 0.05 m,
/// ω_α = 2π·10 rad/s (any values: the results are nondimensional).
pub fn lattice_spec(n_chord: usize, wake_chords: usize) -> LatticeSpec {
    let (b, omega) = (0.05, 2.0 * std::f64::consts::PI * 10.0);
    let u_l = U_STAR_L * b * omega;
    LatticeSpec {
        b,
        omega_theta: omega,
        density: 1.225,
        n_chord,
        span_chords: 12.0,
        strips: 8,
        wake_chords,
        speeds: [0.8 * u_l, 1.2 * u_l, 0.02 * u_l],
    }
}

/// The lattice section's linear flutter speed [m/s] and frequency [Hz].
pub fn lattice_flutter(sec: &LatticeSection, density: f64) -> (f64, f64) {
    let transfer = LatticeTransfer::from_operator(&sec.map.operator).unwrap();
    let res = sweep_fast(
        &DenseLattice::from_map(sec.map.clone()),
        &transfer,
        &sec.structure,
        density,
        &sec.case.speeds(),
        Scheme::Exact,
        &TrackParams::default(),
        &|_| {},
    )
    .unwrap();
    let crit = res.critical.expect("the section flutters near U*_L");
    assert_eq!(crit.kind, InstabilityKind::Flutter);
    (crit.speed, crit.frequency_hz)
}

/// Keeps α after step `start`.
struct PitchTail {
    start: usize,
    alpha: Vec<f64>,
}

impl Sink for PitchTail {
    fn record(&mut self, s: &Sample) -> fw_core::Result<()> {
        if s.step >= self.start {
            self.alpha.push(s.displacement[0]);
        }
        Ok(())
    }
}

/// The steady pitch response of one march.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchLco {
    /// The settling test's verdict on α.
    pub response: Response,
    /// First-harmonic amplitude of α over the tail [rad].
    pub amplitude: f64,
    /// Peak |α − ᾱ| over the tail [rad].
    pub peak: f64,
    /// Dominant frequency [Hz].
    pub frequency_hz: f64,
}

/// March the lattice section with the cubic pitch spring of `beta` at
/// `speed` [m/s] for `periods` periods of the pitch frequency ω_θ, from
/// rest with α = `alpha0` [rad]; the last half is analysed.
pub fn march_lco(
    sec: &LatticeSection,
    spec: &LatticeSpec,
    beta: f64,
    speed: f64,
    periods: f64,
    alpha0: f64,
) -> PitchLco {
    let k = sec.pitch_stiffness;
    let hinges = HingeSet {
        rotation: faer::Mat::from_fn(1, 2, |_, r| sec.T[1][r]),
        stiffness: vec![k],
        laws: vec![Some(HingeLaw::Cubic {
            k3: beta * k,
            preload: 0.0,
        })],
        names: vec!["pitch".into()],
    };
    let sensors = [Sensor {
        name: "alpha".into(),
        shape: vec![sec.T[1][0], sec.T[1][1]],
    }];
    let nu = sec.modal_coordinates(0.0, alpha0);
    let dist: Vec<Disturbance> = (0..2)
        .map(|m| Disturbance::ModalDisplacement {
            mode: m,
            value: nu[m],
        })
        .collect();
    let mut sim = Simulation::new(
        &sec.map,
        &sec.structure,
        speed,
        spec.density,
        Scheme::Exact,
        &hinges,
        &sensors,
        &dist,
        DivergenceLimits::default(),
    )
    .unwrap();
    let dt = sim.dt();
    let duration = periods * std::f64::consts::TAU / spec.omega_theta;
    let steps = (duration / dt).ceil() as usize;
    let params = LcoParams::default();
    let mut tail = PitchTail {
        start: tail_start(steps + 1, &params),
        alpha: Vec::new(),
    };
    sim.run(steps, 1, &mut tail, &|_| {}).unwrap();
    let st = steady(&tail.alpha, dt, &params);
    let f = dominant_frequency(&tail.alpha, dt);
    PitchLco {
        response: st.response,
        amplitude: first_harmonic(&tail.alpha, dt, f),
        peak: st.peak,
        frequency_hz: f,
    }
}

/// Amplitude of the least-squares fit a + c cos ωt + s sin ωt to `y`
/// (ω = 2π `f`, samples every `dt`), over a whole number of periods.
fn first_harmonic(y: &[f64], dt: f64, f: f64) -> f64 {
    let per = 1.0 / (f * dt);
    let n = ((y.len() as f64 / per).floor() * per).round() as usize;
    let y = &y[y.len() - n.min(y.len())..];
    let w = std::f64::consts::TAU * f * dt;
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let (mut c, mut s) = (0.0, 0.0);
    for (i, v) in y.iter().enumerate() {
        c += (v - mean) * (w * i as f64).cos();
        s += (v - mean) * (w * i as f64).sin();
    }
    2.0 * c.hypot(s) / n
}

#[test]
fn lee_price_wong_linear_flutter_speed() {
    let (u, w) = theodorsen_flutter(&LEE);
    eprintln!("2-D k-method: U*_L = {u:.4} (published {U_STAR_L}), ω_F/ω_α = {w:.4}");
    assert!((u / U_STAR_L - 1.0).abs() < 1e-3, "{u}");
}

#[test]
#[ignore = "validation tier"]
fn lee_price_wong_cubic_pitch_lco_on_the_lattice() {
    let spec = lattice_spec(8, 16);
    let sec = LatticeSection::new(&LEE, &spec);
    let (u_l, f_l) = lattice_flutter(&sec, spec.density);
    let runs: Vec<(f64, (f64, f64), PitchLco)> = RATIOS
        .par_iter()
        .map(|&r| {
            let refr = reference(&LEE, BETA, r);
            (r, refr, march_lco(&sec, &spec, BETA, r * u_l, 150.0, 0.05))
        })
        .collect();
    for (r, (a_ref, w_ref), lco) in &runs {
        let f_ratio = lco.frequency_hz / f_l;
        eprintln!(
            "U/U_L = {r}: {:?}; α amplitude {:.4} rad (peak {:.4}) vs HB 2-D {a_ref:.4} ({:+.2} %); \
             ω/ω_L {f_ratio:.4} vs {w_ref:.4} ({:+.2} %)",
            lco.response,
            lco.amplitude,
            lco.peak,
            100.0 * (lco.amplitude / a_ref - 1.0),
            100.0 * (f_ratio / w_ref - 1.0)
        );
        assert_eq!(lco.response, Response::Lco, "U/U_L = {r}");
        assert!((lco.amplitude / a_ref - 1.0).abs() < 0.05, "U/U_L = {r}");
        assert!((f_ratio / w_ref - 1.0).abs() < 0.05, "U/U_L = {r}");
    }
}
