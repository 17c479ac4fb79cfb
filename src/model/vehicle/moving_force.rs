//! Constant axle loads at fixed spacings, no interaction (Frýba 1999, ch. 1).

use super::{Axle, Contact, ParamError, VehicleModel, VehicleSystem};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingForce {
    /// downward axle loads, N
    pub loads: Vec<f64>,
    /// distance of each axle behind the first, m (first = 0)
    #[serde(default = "first_only")]
    pub offsets: Vec<f64>,
}

pub(crate) fn first_only() -> Vec<f64> {
    vec![0.0]
}

/// A DOF-free vehicle of axles at `offsets`, one per value (load or mass); the c.g. is the
/// value-weighted mean offset.
pub(crate) fn axle_train(
    values: &[f64],
    offsets: &[f64],
    total_mass: f64,
    axle: impl Fn(f64, f64) -> Axle,
) -> VehicleSystem {
    let sum: f64 = values.iter().sum();
    let cg = values.iter().zip(offsets).map(|(v, o)| v * o).sum::<f64>() / sum;
    VehicleSystem {
        dof_names: vec![],
        mass: DMatrix::zeros(0, 0),
        damping: DMatrix::zeros(0, 0),
        stiffness: DMatrix::zeros(0, 0),
        axles: values
            .iter()
            .zip(offsets)
            .map(|(&v, &o)| axle(v, o))
            .collect(),
        cg_offset: cg,
        total_mass,
        comfort_points: vec![],
    }
}

/// Shared checks of an axle list: same length as the offsets, offsets from 0, non-decreasing.
pub(crate) fn check_axles(
    values: &[f64],
    key: &str,
    unit: &str,
    offsets: &[f64],
) -> Result<(), ParamError> {
    let err = |k: &str, m: String| ParamError::new(k, m);
    if values.is_empty() {
        return Err(err(
            key,
            format!("is empty: expected at least one value in {unit}"),
        ));
    }
    if values.len() != offsets.len() {
        return Err(err(
            "offsets",
            format!(
                "has {} entries for {} axles: expected one offset (m) per axle, the first 0",
                offsets.len(),
                values.len()
            ),
        ));
    }
    for (i, &v) in values.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(err(
                key,
                format!(
                    "axle {} = {v}: expected a finite number > 0 in {unit}",
                    i + 1
                ),
            ));
        }
    }
    if offsets[0] != 0.0 {
        return Err(err(
            "offsets",
            format!(
                "first offset = {}: the first axle is the reference, its offset must be 0 m",
                offsets[0]
            ),
        ));
    }
    for w in offsets.windows(2) {
        if !(w[1].is_finite() && w[1] >= w[0]) {
            return Err(err("offsets", format!("{} after {}: offsets must be finite and non-decreasing (m behind the first axle)", w[1], w[0])));
        }
    }
    Ok(())
}

impl VehicleModel for MovingForce {
    fn validate(&self) -> Result<(), ParamError> {
        check_axles(&self.loads, "loads", "N", &self.offsets)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        let total: f64 = self.loads.iter().sum();
        axle_train(&self.loads, &self.offsets, total / g, |p, o| Axle {
            offset: o,
            contact: Contact::Force,
            static_load: p,
        })
    }
}
