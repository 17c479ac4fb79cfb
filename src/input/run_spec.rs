//! `[run]`: speed, time step, Newmark parameters, probes, contact and the acceleration
//! cut-off; the keys (serde) and the checks that need no model (the scenario's run parameters
//! are built from them in `build.rs`).

use crate::error::{Result, VbiError};
use crate::number_text::num;
use serde::Deserialize;

/// An input error about `key`, located in the case.
type At<'a> = &'a dyn Fn(&str, String) -> VbiError;

/// `[run]`: speed, time step, Newmark parameters, probes. All optional.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub speed_kmh: Option<f64>,
    pub acceleration: Option<f64>,
    pub dt: Option<f64>,
    pub beta: Option<f64>,
    pub gamma: Option<f64>,
    pub after_exit: Option<f64>,
    pub gravity: Option<f64>,
    pub probes: Option<Vec<f64>>,
    /// include v ∂y/∂x in the tyre's road velocity (default true)
    pub convective: Option<bool>,
    /// "left-to-right" (default) or "right-to-left"
    pub direction: Option<crate::model::direction::Direction>,
    /// "bonded" (default) or "unilateral": may a tyre leave the road
    pub contact: Option<crate::model::run_params::ContactModel>,
    /// deck-acceleration cut-off: a number (Hz), "en1991-2" (default) or "none"
    pub acceleration_cutoff_hz: Option<toml::Value>,
}

impl RunSpec {
    /// Check every given value for physical sense; `err` locates an error at its key.
    pub fn check(&self, err: At) -> Result<()> {
        let pos = |key: &str, v: Option<f64>, unit: &str| -> Result<()> {
            match v {
                Some(x) if !(x.is_finite() && x > 0.0) => Err(err(
                    &format!("run.{key}"),
                    format!("= {}: expected a finite number > 0 in {unit}", num(x)),
                )),
                _ => Ok(()),
            }
        };
        pos("speed_kmh", self.speed_kmh, "km/h")?;
        pos("dt", self.dt, "s")?;
        pos("beta", self.beta, "(Newmark beta)")?;
        pos("gamma", self.gamma, "(Newmark gamma)")?;
        for (key, v, unit) in [
            ("after_exit", self.after_exit, "s"),
            ("gravity", self.gravity, "m/s^2"),
        ] {
            if let Some(x) = v {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(err(
                        &format!("run.{key}"),
                        format!("= {}: expected a finite number >= 0 in {unit}", num(x)),
                    ));
                }
            }
        }
        if let Some(a) = self.acceleration {
            if !a.is_finite() {
                return Err(err(
                    "run.acceleration",
                    format!("= {}: expected a finite number in m/s^2", num(a)),
                ));
            }
        }
        if let Some(p) = &self.probes {
            if let Some(x) = p.iter().find(|x| !x.is_finite()) {
                return Err(err(
                    "run.probes",
                    format!("contains {}: expected positions in m", num(*x)),
                ));
            }
        }
        Ok(())
    }
}
