//! Ride comfort of a crossing: ISO 2631-1 measures (`comfort.rs`) of the accelerations at the
//! vehicle's comfort points (the driver's and passenger's seats, the body at its c.g., the
//! body's pitch), over the time the vehicle is on the bridge, over the whole run, and, with
//! an approach (`road.approach_m`), over the approach before the deck: the road alone on
//! rigid ground, the steady part to compare the bridge's with.

use crate::results::comfort::{self, ComfortMeasures, ComfortParams};
use crate::results::run_result::RunResult;

/// One comfort point's measures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointComfort {
    pub point: String,
    /// on the bridge: from the first front axle's entry (`t_entry`) to the last axle's exit
    #[serde(flatten)]
    pub measures: ComfortMeasures,
    /// the whole run, t = 0 to its end (the approaches and `after_exit` included)
    pub whole_run: ComfortMeasures,
    /// the approach before the deck, t = 0 to `t_entry` (the filter's start-up included);
    /// `None` without an approach or when it holds fewer than two samples
    #[serde(skip_serializing_if = "Option::is_none")]
    pub approach: Option<ComfortMeasures>,
}

/// The measures of every comfort point of `res`, rated over the window from the front axle's
/// entry (`t_entry`: 0, or the time it rode the approach) to the last axle's exit (`t_exit`),
/// over the whole run and over the approach before the deck; `a_w_whole_m_s2` is the whole
/// run's a_w. Err(reason) when there is nothing to rate or the record cannot be rated (a time
/// step above 1/160 s, which cannot carry the weighted band up to 80 Hz).
pub fn ride_comfort(res: &RunResult) -> Result<Vec<PointComfort>, String> {
    let (tl, vehicles) = (&res.timeline, &res.vehicles);
    if vehicles.comfort_points.is_empty() {
        return Err("the vehicle model has no seats or body to rate".into());
    }
    let rate = 1.0 / tl.dt;
    if rate < crate::results::weighting::MIN_SAMPLE_RATE_HZ {
        return Err(format!(
            "run.dt = {} s samples at {rate:.4} Hz, below the {} Hz that ISO 2631-1's weightings (up to 80 Hz) need",
            tl.dt,
            crate::results::weighting::MIN_SAMPLE_RATE_HZ
        ));
    }
    let t_end = *tl.times.last().unwrap_or(&0.0);
    vehicles
        .comfort_points
        .iter()
        .map(|c| {
            // a vehicle is kept in its window (`VehicleHistories::first_step`): its record
            // starts at t0, and the times below are counted from there
            let t0 = tl
                .times
                .get(vehicles.first_of_dof(c.dof))
                .copied()
                .unwrap_or(0.0);
            let window = |from: f64, to: Option<f64>| ComfortParams {
                weighting: c.weighting,
                from_s: Some((from - t0).max(0.0)),
                to_s: to.map(|t| t - t0),
                ..Default::default()
            };
            let bridge = window(tl.t_entry, Some(tl.t_exit.min(t_end)));
            let rate = |y: &[f64], p: &ComfortParams| comfort::measures(y, tl.dt, p);
            let y = comfort::weighted(&vehicles.acceleration[c.dof], tl.dt, &bridge);
            y.and_then(|y| {
                Ok(PointComfort {
                    point: c.name.clone(),
                    measures: rate(&y, &bridge)?,
                    whole_run: rate(&y, &window(0.0, None))?,
                    approach: (tl.t_entry > t0)
                        .then(|| rate(&y, &window(0.0, Some(tl.t_entry))).ok())
                        .flatten(),
                })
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
