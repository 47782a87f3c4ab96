//! The steady response of one simulation: amplitude after the transient,
//! a settling test, and the dominant frequency.
//!
//! Settling test ([`LcoParams`]): the tail of the record (its last
//! `tail_fraction`, default ½) is cut into `windows` (default 4) equal
//! windows and the peak |y| of each is taken. With a the first window's
//! peak and b the last's:
//!
//! - **lco**: every window peak within `settle_tolerance` (default 5 %)
//!   of their mean, and the mean above `floor` (default 1e-9, in the
//!   signal's unit) — a settled oscillation of finite amplitude;
//! - **stable**: b < a / (1 + tol), or the mean below the floor — the
//!   response is still dying out (or has);
//! - **growing**: b > a (1 + tol) — still growing when the run ends;
//! - otherwise **unsettled** (the windows differ by more than the
//!   tolerance without a trend: beats slower than a window, or chaos).
//!
//! Amplitude: peak |y − ȳ| and RMS of y − ȳ over the tail (ȳ its mean, a
//! static offset of preload). Dominant frequency: the largest peak of the
//! Hann-windowed real FFT of y − ȳ over the tail, refined by a parabola
//! through the log-magnitudes of the peak bin and its neighbours.

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// Knobs of the settling test (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct LcoParams {
    /// Fraction of the record analysed, at its end [-]. Default 0.5.
    pub tail_fraction: f64,
    /// Windows of the settling test. Default 4.
    pub windows: usize,
    /// Relative spread of the window peaks of a settled response [-].
    /// Default 0.05.
    pub settle_tolerance: f64,
    /// Amplitude below which the response counts as decayed [signal unit].
    /// Default 1e-9.
    pub floor: f64,
}

impl Default for LcoParams {
    fn default() -> Self {
        LcoParams {
            tail_fraction: 0.5,
            windows: 4,
            settle_tolerance: 0.05,
            floor: 1e-9,
        }
    }
}

/// What the response does at the end of the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Response {
    /// Decaying (or decayed).
    Stable,
    /// A settled limit-cycle oscillation.
    Lco,
    /// Still growing.
    Growing,
    /// Window peaks differ without a trend.
    Unsettled,
    /// The march blew up (see the point's `diverged_at`).
    Diverged,
}

crate::keyword::keyword_enum!(Response, "response", {
    Stable => "stable",
    Lco => "lco",
    Growing => "growing",
    Unsettled => "unsettled",
    Diverged => "diverged",
});

/// The steady response of one signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Steady {
    /// The settling test's verdict.
    pub response: Response,
    /// Peak |y − ȳ| over the tail [signal unit].
    pub peak: f64,
    /// RMS of y − ȳ over the tail [signal unit].
    pub rms: f64,
    /// Mean ȳ over the tail [signal unit].
    pub mean: f64,
    /// Dominant frequency [Hz] (0 for a signal without oscillation).
    pub frequency_hz: f64,
    /// Peak |y − ȳ| per settling window [signal unit].
    pub window_peaks: Vec<f64>,
}

/// The index where the analysed tail of `len` samples starts.
pub fn tail_start(len: usize, params: &LcoParams) -> usize {
    let f = params.tail_fraction.clamp(0.0, 1.0);
    len - ((len as f64 * f).round() as usize).min(len)
}

/// The steady response of the tail `y` (already cut, [`tail_start`])
/// sampled every `dt` [s].
pub fn steady(y: &[f64], dt: f64, params: &LcoParams) -> Steady {
    let n = y.len();
    if n < 2 * params.windows.max(1) {
        return Steady {
            response: Response::Unsettled,
            peak: 0.0,
            rms: 0.0,
            mean: 0.0,
            frequency_hz: 0.0,
            window_peaks: Vec::new(),
        };
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let dev: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let peak = dev.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let rms = (dev.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    let w = params.windows.max(1);
    let len = n / w;
    let window_peaks: Vec<f64> = (0..w)
        .map(|k| {
            dev[k * len..(k + 1) * len]
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()))
        })
        .collect();
    let tol = params.settle_tolerance;
    let avg = window_peaks.iter().sum::<f64>() / w as f64;
    let (a, b) = (window_peaks[0], window_peaks[w - 1]);
    let response = if avg <= params.floor {
        Response::Stable
    } else if window_peaks.iter().all(|p| (p - avg).abs() <= tol * avg) {
        Response::Lco
    } else if b < a / (1.0 + tol) {
        Response::Stable
    } else if b > a * (1.0 + tol) {
        Response::Growing
    } else {
        Response::Unsettled
    };
    let frequency_hz = if peak > 0.0 {
        dominant_frequency(&dev, dt)
    } else {
        0.0
    };
    Steady {
        response,
        peak,
        rms,
        mean,
        frequency_hz,
        window_peaks,
    }
}

/// The dominant frequency [Hz] of `y` sampled every `dt` [s] (module doc).
pub fn dominant_frequency(y: &[f64], dt: f64) -> f64 {
    let n = y.len();
    if n < 4 {
        return 0.0;
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = y
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos();
            v * w
        })
        .collect();
    let mut spectrum = fft.make_output_vec();
    if fft.process(&mut input, &mut spectrum).is_err() {
        return 0.0;
    }
    let mag: Vec<f64> = spectrum.iter().map(|c| c.norm()).collect();
    // Skip the DC bin (the mean is removed; Hann leaks into bin 1 only).
    let (k, _) =
        mag.iter().enumerate().skip(1).fold(
            (1, 0.0),
            |(bk, bv), (i, &v)| if v > bv { (i, v) } else { (bk, bv) },
        );
    let shift = if k + 1 < mag.len() && mag[k - 1] > 0.0 && mag[k + 1] > 0.0 {
        let (l, c, r) = (mag[k - 1].ln(), mag[k].ln(), mag[k + 1].ln());
        let den = l - 2.0 * c + r;
        if den < 0.0 { 0.5 * (l - r) / den } else { 0.0 }
    } else {
        0.0
    };
    (k as f64 + shift) / (n as f64 * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(n: usize, dt: f64, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..n).map(|i| f(i as f64 * dt)).collect()
    }

    #[test]
    fn frequency_of_a_sine_off_the_bins() {
        let dt = 5e-4;
        let y = signal(8000, dt, |t| {
            0.3 + 2.0 * (std::f64::consts::TAU * 11.37 * t).sin()
        });
        let s = steady(&y, dt, &LcoParams::default());
        // Bin spacing 0.25 Hz; the parabola refines to a few thousandths.
        assert!((s.frequency_hz - 11.37).abs() < 0.01, "{}", s.frequency_hz);
        assert_eq!(s.response, Response::Lco);
        // 45.48 cycles: the mean of the partial cycle errs by ≤ 2/(π·45).
        assert!((s.mean - 0.3).abs() < 0.015, "{}", s.mean);
        assert!((s.peak - 2.0).abs() < 0.015 && (s.rms - 2.0 / 2f64.sqrt()).abs() < 0.015);
    }

    #[test]
    fn decaying_and_growing_are_told_apart() {
        let dt = 1e-3;
        let sine = |t: f64| (std::f64::consts::TAU * 8.0 * t).sin();
        let p = LcoParams::default();
        let d = steady(&signal(4000, dt, |t| (-0.5 * t).exp() * sine(t)), dt, &p);
        assert_eq!(d.response, Response::Stable);
        let g = steady(&signal(4000, dt, |t| (0.5 * t).exp() * sine(t)), dt, &p);
        assert_eq!(g.response, Response::Growing);
        let z = steady(&vec![0.0; 4000], dt, &p);
        assert_eq!(z.response, Response::Stable);
        assert_eq!(z.frequency_hz, 0.0);
    }

    #[test]
    fn tail_is_the_last_fraction() {
        let p = LcoParams::default();
        assert_eq!(tail_start(100, &p), 50);
        assert_eq!(tail_start(101, &p), 50);
    }
}
