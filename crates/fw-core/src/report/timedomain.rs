//! Results of the time march: the `fw lco` document (one point per
//! speed) and the summary of one `fw simulate` run.

use serde::{Deserialize, Serialize};

use crate::timedomain::{Response, Steady};

/// The steady response at one speed (`fw lco`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LcoPoint {
    /// Airspeed U [m/s].
    pub speed: f64,
    /// The settling test's verdict on the monitored velocity
    /// ([`crate::timedomain::lco`]).
    pub response: Response,
    /// The monitored sensor's velocity after the transient [m/s]: peak,
    /// RMS, dominant frequency [Hz], window peaks.
    pub velocity: Steady,
    /// Peak |w − w̄| of the monitored sensor's deflection after the
    /// transient [m].
    pub displacement_peak: f64,
    /// Peak |θ| over every hinge attachment after the transient [deg].
    pub hinge_rotation_peak_deg: f64,
    /// Simulated time at which the march diverged [s] (response `diverged`).
    pub diverged_at: Option<f64>,
    /// Why it diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diverged_reason: Option<String>,
    /// Lattice steps taken.
    pub steps: usize,
}

/// `fw lco`: the LCO amplitude and frequency against airspeed (the
/// paper's Fig. 21 as numbers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LcoReport {
    /// Case title.
    pub title: String,
    /// The monitored sensor (the first one).
    pub sensor: String,
    /// Simulated duration per speed [s].
    pub duration: f64,
    /// Fraction of the record analysed, at its end [-].
    pub tail_fraction: f64,
    /// The disturbances as given.
    pub disturbances: Vec<String>,
    /// One point per speed, in the order given.
    pub points: Vec<LcoPoint>,
    /// The lowest speed whose response is a settled LCO, if any [m/s].
    pub lco_onset: Option<f64>,
}

impl LcoReport {
    /// The lowest speed with [`Response::Lco`].
    pub fn onset(points: &[LcoPoint]) -> Option<f64> {
        points
            .iter()
            .filter(|p| p.response == Response::Lco)
            .map(|p| p.speed)
            .fold(None, |a: Option<f64>, u| Some(a.map_or(u, |a| a.min(u))))
    }
}
