//! Ride comfort of a crossing: ISO 2631-1 measures (`comfort.rs`) of the accelerations at the
//! vehicle's comfort points (the driver's and passenger's seats, the body at its c.g., the
//! body's pitch), over the time the vehicle is on the bridge and over the whole run.

use crate::results::comfort::{self, ComfortMeasures, ComfortParams};
use crate::results::run_result::RunResult;

/// One comfort point's measures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointComfort {
    pub point: String,
    #[serde(flatten)]
    pub measures: ComfortMeasures,
}

/// The measures of every comfort point of `res`, rated over the window from the front axle's
/// entry (t = 0) to the last axle's exit (`t_exit`); `a_w_whole_m_s2` covers the whole run.
/// Err(reason) when there is nothing to rate or the record cannot be rated (a time step above
/// 1/160 s, which cannot carry the weighted band up to 80 Hz).
pub fn ride_comfort(res: &RunResult) -> Result<Vec<PointComfort>, String> {
    if res.comfort_points.is_empty() {
        return Err("the vehicle model has no seats or body to rate".into());
    }
    let rate = 1.0 / res.dt;
    if rate < crate::results::weighting::MIN_SAMPLE_RATE_HZ {
        return Err(format!(
            "run.dt = {} s samples at {rate:.4} Hz, below the {} Hz that ISO 2631-1's weightings (up to 80 Hz) need",
            res.dt,
            crate::results::weighting::MIN_SAMPLE_RATE_HZ
        ));
    }
    res.comfort_points
        .iter()
        .map(|c| {
            let params = ComfortParams {
                weighting: c.weighting,
                from_s: Some(0.0),
                to_s: Some(res.t_exit.min(*res.times.last().unwrap_or(&0.0))),
                ..Default::default()
            };
            comfort::evaluate(&res.vehicle_acceleration[c.dof], res.dt, &params)
                .map(|measures| PointComfort {
                    point: c.name.clone(),
                    measures,
                })
                .map_err(|e| format!("{}: {e}", c.name))
        })
        .collect()
}

/// The weighted r.m.s. on the bridge of the comfort point `name`, if rated.
pub fn a_w(rated: &[PointComfort], name: &str) -> Option<f64> {
    rated
        .iter()
        .find(|p| p.point == name)
        .map(|p| p.measures.a_w_m_s2)
}
