//! Harmonic heave and pitch of a very high aspect-ratio wing against
//! Theodorsen's function.
//!
//! Source (published): T. Theodorsen, "General theory of aerodynamic
//! instability and the mechanism of flutter", NACA Report 496 (1935). Lift
//! per unit span of a flat plate (semichord b, k = ωb/U, heave h down,
//! pitch α nose up about x = a b from mid-chord), motion ∝ e^{iωt}:
//!
//!     L = π ρ b² (ḧ + U α̇ − b a α̈) + 2π ρ U b C(k) [ḣ + U α + b(½ − a) α̇],
//!     C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)),
//!
//! exact within linear potential theory; C(k) is evaluated here from the
//! integral representations of J₀, J₁, Y₀, Y₁ (relative error < 1e-9).
//!
//! Model: the span-1000c wing of wagner_indicial_lift.rs, Δx = c/20, wake
//! 40 c, α_wake = 0.99, mid-span strip lift from the frequency response of
//! the discrete-time lattice (the GAF machinery). Tolerance: 2 % of |L| and
//! 1.5° of phase for 0.05 ≤ k ≤ 0.5, which brackets the duke case's flutter
//! range k ≈ 0.05–0.3: the lattice's steady mid-span slope is 0.1 % low, the
//! wake truncation at 40 c is below 0.5 % there (aero_convergence.rs), and
//! the discretisation error grows like k Δx/c. Measured at Δx = c/20: ≤ 1.4 %
//! and ≤ 0.9° up to k = 0.5. At k = 1 (not asserted) the heave lift is 2.7 %
//! high at Δx = c/20 and 1.45 % at c/40 — first order in Δx, the O(Δx)
//! excess of Eq. (15)'s Σ_{i≤j} in the added-mass term.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec, ModalSamples};
use fw_core::geometry::{ComponentGeometry, Geometry, rotation_x};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug)]
struct C(f64, f64);
impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
    fn arg(self) -> f64 {
        self.1.atan2(self.0)
    }
}

/// Simpson's rule on [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// J_n(x), Y_n(x) for n = 0, 1 (Watson's integral representations).
fn bessel(n: i32, x: f64) -> (f64, f64) {
    let nf = n as f64;
    let j = simpson(|t| (nf * t - x * t.sin()).cos(), 0.0, PI, 4000) / PI;
    let y1 = simpson(|t| (x * t.sin() - nf * t).sin(), 0.0, PI, 4000) / PI;
    let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
    let tmax = (60.0 / x).asinh() + 2.0;
    let y2 = simpson(
        |t| ((nf * t).exp() + sign * (-nf * t).exp()) * (-x * t.sinh()).exp(),
        0.0,
        tmax,
        200_000,
    ) / PI;
    (j, y1 - y2)
}

/// Theodorsen's C(k).
fn theodorsen(k: f64) -> C {
    let (j0, y0) = bessel(0, k);
    let (j1, y1) = bessel(1, k);
    let h0 = C(j0, -y0);
    let h1 = C(j1, -y1);
    h1.div(h1.add(C(0.0, 1.0).mul(h0)))
}

fn wing(m: usize, wake_chords: f64) -> AeroModel {
    let parts = [(1.0, 4), (9.0, 6), (490.0, 10)];
    let mut comps = Vec::new();
    let mut y = 0.0;
    for (i, (span, _)) in parts.iter().enumerate() {
        comps.push(ComponentGeometry {
            name: format!("W{i}"),
            index: i,
            root_chord: 1.0,
            tip_chord: 1.0,
            span: *span,
            le_sweep: 0.0,
            fold_angle: 0.0,
            origin: [0.0, y, 0.0].into(),
            rotation: rotation_x(0.0),
        });
        y += span;
    }
    let nw = (wake_chords * m as f64).round() as usize;
    let spec = LatticeSpec {
        panel_length: 1.0 / m as f64,
        wake_relaxation: 0.99,
        mirror: true,
        strips: parts.iter().map(|p| p.1).collect(),
        wake_panels: vec![nw; parts.len()],
    };
    let g = Geometry {
        components: comps,
        hinges: vec![],
    };
    AeroModel::new(
        &g,
        &spec,
        AeroReference {
            area: None,
            chord: Some(1.0),
        },
    )
    .unwrap()
}

#[test]
fn theodorsen_function_is_exact_at_known_points() {
    // C(0) = 1, C(∞) = 1/2; tabulated C(0.1) = 0.8319 − 0.1723 i
    // (Bisplinghoff, Ashley & Halfman, Aeroelasticity, Table 5-1).
    let c = theodorsen(0.1);
    assert!(
        (c.0 - 0.8319).abs() < 2e-4 && (c.1 + 0.1723).abs() < 2e-4,
        "{c:?}"
    );
}

#[test]
fn harmonic_lift_follows_theodorsen() {
    let model = wing(20, 40.0);
    let pts = model.lattice.sample_points();
    // Mode 0: heave w = ν (up); mode 1: pitch α = ν about the quarter chord.
    let samples = ModalSamples::from_fn(&pts, 2, |r, _, p| {
        if r == 0 {
            (1.0, 0.0)
        } else {
            (-(p[0] - 0.25), -1.0)
        }
    });
    let mid = model.lattice.strips[0].clone();
    let (bw, c) = (mid.width, mid.chord);
    let b = 0.5 * c;
    println!("   k   mode   |L| lattice  |L| Theodorsen  phase lattice  Theodorsen");
    for k in [0.05, 0.1, 0.2, 0.3, 0.5] {
        let fr = model.frequency_response(&samples, k).unwrap();
        let ck = theodorsen(k);
        let pi = C(PI, 0.0);
        let ik = C(0.0, k);
        // Heave (h = −ν): L/(q c) per unit ν = (πk² − 2πik C)/b.
        let heave = C(PI * k * k / b, 0.0).add(C(-2.0 * PI / b, 0.0).mul(ik).mul(ck));
        // Pitch about a = −½: π(ik − k²/2) + 2π C (1 + ik).
        let pitch = pi
            .mul(ik.add(C(-0.5 * k * k, 0.0)))
            .add(C(2.0 * PI, 0.0).mul(ck).mul(C(1.0, k)));
        for (mode, exact) in [(0usize, heave), (1, pitch)] {
            let s = fr.forces[mode][mid.wing()]
                .iter()
                .fold(C(0.0, 0.0), |a, f| a.add(C(f.re, f.im)));
            let lat = C(s.0 / (bw * c), s.1 / (bw * c));
            let (ml, me) = (lat.abs(), exact.abs());
            let (pl, pe) = (lat.arg().to_degrees(), exact.arg().to_degrees());
            println!("{k:5.2}  {mode}  {ml:10.4}  {me:10.4}  {pl:9.2}°  {pe:9.2}°");
            assert!(
                (ml / me - 1.0).abs() < 0.02,
                "k = {k}, mode {mode}: |L| {ml} vs {me}"
            );
            let dp = (pl - pe + 540.0) % 360.0 - 180.0;
            assert!(dp.abs() < 1.5, "k = {k}, mode {mode}: phase {pl} vs {pe}");
        }
    }
}
