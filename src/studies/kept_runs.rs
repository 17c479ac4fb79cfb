//! The grid runs a sweep keeps whole (issue 17): at chosen grid speeds the sweep runs the
//! crossing recording what a later user wants (probes, histories, snapshots), takes its row
//! from that run and hands the run on, so the figures need not cross at those speeds again.
//! Recording more changes no number: the recorder only keeps what it would otherwise drop.

use crate::error::{Result, VbiError};
use crate::model::run_params::RunParams;
use crate::results::run_result::RunResult;

/// What a run records beyond the sweep's, applied to its settings at its speed.
type Record = dyn Fn(&mut RunParams) + Send + Sync;

/// Which grid runs a sweep keeps, and what they record.
pub struct Keep {
    /// the speeds whose grid runs are kept, km/h; a speed off the grid keeps nothing
    pub speeds: Vec<f64>,
    record: Box<Record>,
}

impl std::fmt::Debug for Keep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Keep")
            .field("speeds", &self.speeds)
            .finish()
    }
}

impl Keep {
    /// Keep no run.
    pub fn none() -> Keep {
        Keep::at(vec![], |_| {})
    }

    /// Keep the grid runs at `speeds` (km/h), recording as `record` sets; `record` may change
    /// only the probes, the histories and the snapshots (see [`Keep::params`]).
    pub fn at(speeds: Vec<f64>, record: impl Fn(&mut RunParams) + Send + Sync + 'static) -> Keep {
        Keep {
            speeds,
            record: Box::new(record),
        }
    }

    /// Whether the grid run at `kmh` is kept: that very speed (a speed a rounding apart is
    /// another crossing).
    pub fn wants(&self, kmh: f64) -> bool {
        self.speeds.contains(&kmh)
    }

    /// The settings of a kept run: `base` (the sweep's, at its speed) with the recording of
    /// `record`; an error if `record` changed anything that would move a number.
    pub fn params(&self, base: &RunParams) -> Result<RunParams> {
        let mut p = base.clone();
        (self.record)(&mut p);
        let mut same = p.clone();
        same.probes.clone_from(&base.probes);
        same.histories = base.histories;
        same.snapshot_every = base.snapshot_every;
        if same != *base {
            return Err(VbiError::Usage(
                "a kept sweep run may change only what it records (probes, histories, snapshots)"
                    .into(),
            ));
        }
        Ok(p)
    }
}

/// The runs a sweep kept, with their speeds (km/h).
#[derive(Debug, Clone, Default)]
pub struct KeptRuns(pub Vec<(f64, RunResult)>);

impl KeptRuns {
    /// The kept run at `kmh`, taken out (none if that speed was not kept).
    pub fn take(&mut self, kmh: f64) -> Option<RunResult> {
        let k = self.0.iter().position(|(v, _)| *v == kmh)?;
        Some(self.0.remove(k).1)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_run_only_records_more() {
        let base = RunParams {
            histories: false,
            ..Default::default()
        };
        let keep = Keep::at(vec![56.0], |p| {
            p.probes = vec![50.0];
            p.histories = true;
            p.snapshot_every = 7;
        });
        let p = keep.params(&base).unwrap();
        assert_eq!(
            (p.probes.as_slice(), p.histories),
            ([50.0].as_slice(), true)
        );
        assert_eq!(p.snapshot_every, 7);
        assert!(keep.wants(56.0) && !keep.wants(56.0 + 1e-12));
        // a different time step is a different crossing
        let bad = Keep::at(vec![56.0], |p| p.dt *= 0.5);
        assert!(bad.params(&base).is_err());
    }
}
