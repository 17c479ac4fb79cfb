//! Deck acceleration counted up to a frequency cut-off (EN 1991-2 §6.4.6.5(3)) for the methods
//! that integrate every frequency (direct FE, the seed's modal method): the raw ẅ histories the
//! recorder kept at every envelope point and probe are low-passed after the run by the
//! zero-phase Butterworth of `lowpass.rs` (all columns at once, `lowpass_columns.rs`), and the
//! peaks |ẅ| and their times are taken from the filtered records.

use crate::error::{Result, VbiError};
use crate::results::lowpass::{LowPass, ORDER};
use crate::results::run_result::{AccelerationFilter, RunResult};

impl RunResult {
    /// Limit the deck acceleration to `cutoff_hz` (`None`: keep every frequency, the peaks
    /// the recorder found online): filter the kept histories, replace `max_abs_acceleration`,
    /// `t_acceleration` and the probes' peaks with those of the filtered records, set
    /// `acceleration_filter` and free the histories. An error, never a silently unfiltered
    /// result, when the histories were not kept or the step cannot resolve the cut-off.
    pub fn apply_acceleration_cutoff(&mut self, cutoff_hz: Option<f64>) -> Result<()> {
        let Some(fc) = cutoff_hz else {
            self.acceleration_filter = AccelerationFilter::Unfiltered;
            self.acceleration_series = Vec::new();
            return Ok(());
        };
        crate::results::lowpass::check_step(fc, self.dt)?;
        let (points, probes) = (self.nodes.len(), self.probes.len());
        let (steps, width) = (self.times.len(), points + probes);
        if self.acceleration_series.len() != steps * width {
            return Err(VbiError::Numerical(format!(
                "the deck-acceleration cut-off {fc} Hz needs the ẅ histories of all {points} envelope points and {probes} probes over {steps} steps, which this run did not keep (RunParams::acceleration_cutoff was \"none\" when it was recorded)"
            )));
        }
        let filter = LowPass::butterworth(ORDER, fc, 1.0 / self.dt)?;
        let rows = std::mem::take(&mut self.acceleration_series);
        let peaks = filter.peaks_columns(&rows, width);
        drop(rows);
        for (k, p) in peaks.iter().enumerate() {
            let (a, t) = (p.abs, p.row.map_or(0.0, |i| self.times[i]));
            if !a.is_finite() {
                return Err(VbiError::Numerical(format!(
                    "the low-passed deck acceleration is not finite at {}",
                    if k < probes {
                        format!("the probe at x = {} m", self.probes[k])
                    } else {
                        format!("x = {} m", self.nodes[k - probes])
                    }
                )));
            }
            if k < probes {
                (
                    self.probe_max_abs_acceleration[k],
                    self.probe_t_acceleration[k],
                ) = (a, t);
            } else {
                (
                    self.max_abs_acceleration[k - probes],
                    self.t_acceleration[k - probes],
                ) = (a, t);
            }
        }
        self.acceleration_filter = AccelerationFilter::ZeroPhaseLowPass { cutoff_hz: fc };
        Ok(())
    }

    /// The largest deck acceleration over the envelope points: (max |ẅ| in m/s², x in m,
    /// t in s), after `acceleration_filter`.
    pub fn max_acceleration(&self) -> (f64, f64, f64) {
        let (i, a) =
            self.max_abs_acceleration
                .iter()
                .enumerate()
                .fold(
                    (0, 0.0f64),
                    |(j, m), (i, &a)| if a > m { (i, a) } else { (j, m) },
                );
        (
            a,
            self.nodes.get(i).copied().unwrap_or(0.0),
            self.t_acceleration.get(i).copied().unwrap_or(0.0),
        )
    }
}
