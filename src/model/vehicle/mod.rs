//! Vehicle models behind one interface. Each model file turns its parameters into a
//! `VehicleSystem`: mass, damping and stiffness matrices over its DOFs (tyres grounded), its
//! axles, and its static axle loads (seed eq. 10). Displacements are measured from static
//! equilibrium, upward positive, as in the seed (§3.1).

mod axle_train;
mod half_car;
mod moving_force;
mod moving_mass;
mod quarter_car;
mod sprung_mass;

pub use axle_train::AxleTrain;
pub use half_car::HalfCar;
pub use moving_force::MovingForce;
pub use moving_mass::MovingMass;
pub use quarter_car::QuarterCar;
pub use sprung_mass::SprungMass;

use crate::error::{Result, VbiError};
use nalgebra::DMatrix;

/// How an axle meets the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// a constant force, no vehicle DOF
    Force,
    /// a mass riding rigidly on the road point (it follows w, ẇ, ẅ of the contact point)
    Rigid { mass: f64 },
    /// a spring and dashpot (N/m, N s/m) between vehicle DOF `dof` and the road point
    Tyre {
        dof: usize,
        stiffness: f64,
        damping: f64,
    },
}

/// One axle: where it is and how it loads the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// distance behind the first axle, m (first = 0)
    pub offset: f64,
    pub contact: Contact,
    /// static load on the road, N, downward positive (seed eq. 10: f_g1, f_g2)
    pub static_load: f64,
}

/// A vehicle as the time loop sees it.
#[derive(Debug, Clone)]
pub struct VehicleSystem {
    /// DOF names for output, e.g. "body_bounce_m"
    pub dof_names: Vec<String>,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub axles: Vec<Axle>,
    /// distance of the centre of gravity behind the first axle, m
    pub cg_offset: f64,
    /// total mass, kg (sum of all masses, for the weight check)
    pub total_mass: f64,
    /// where the people (and the body) are: ride-comfort points, each a DOF whose acceleration
    /// is rated by ISO 2631-1 (`ride.rs`)
    pub comfort_points: Vec<ComfortPoint>,
}

/// A DOF whose acceleration is rated for ride comfort, with the ISO 2631-1 weighting that
/// applies to it (Wk: vertical, seated; We: rotational).
#[derive(Debug, Clone, PartialEq)]
pub struct ComfortPoint {
    /// "driver", "passenger", "body", "body_pitch"
    pub name: String,
    pub dof: usize,
    pub weighting: crate::results::weighting::Weighting,
}

impl ComfortPoint {
    pub fn new(
        name: &str,
        dof: usize,
        weighting: crate::results::weighting::Weighting,
    ) -> ComfortPoint {
        ComfortPoint {
            name: name.to_string(),
            dof,
            weighting,
        }
    }
}

impl VehicleSystem {
    pub fn dofs(&self) -> usize {
        self.dof_names.len()
    }

    /// Distance from the first to the last axle, m.
    pub fn length(&self) -> f64 {
        self.axles.iter().map(|a| a.offset).fold(0.0, f64::max)
    }

    pub fn static_loads(&self) -> Vec<f64> {
        self.axles.iter().map(|a| a.static_load).collect()
    }
}

/// Builder of symmetric vehicle matrices from springs and dashpots acting on linear combinations
/// of the DOFs: an element of extension δ = aᵀz adds k a aᵀ (from U = ½ k δ², seed eq. 6) and
/// a dashpot c a aᵀ (from R = ½ c δ̇², seed eq. 11).
pub(crate) struct Springs {
    pub k: DMatrix<f64>,
    pub c: DMatrix<f64>,
}

impl Springs {
    pub fn new(n: usize) -> Springs {
        Springs {
            k: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
        }
    }

    /// Add stiffness `k` and damping `c` acting on δ = Σ coef·z[dof].
    pub fn add(&mut self, terms: &[(usize, f64)], k: f64, c: f64) {
        for &(i, ai) in terms {
            for &(j, aj) in terms {
                self.k[(i, j)] += k * ai * aj;
                self.c[(i, j)] += c * ai * aj;
            }
        }
    }
}

/// A model's parameters: `validate()` then `build()`.
pub trait VehicleModel {
    fn validate(&self, file: &str) -> Result<()>;
    fn build(&self, gravity: f64) -> VehicleSystem;
}

/// The five models, chosen by `model = "..."` in `[vehicle]`.
#[derive(Debug, Clone, PartialEq)]
pub enum Vehicle {
    MovingForce(MovingForce),
    MovingMass(MovingMass),
    SprungMass(SprungMass),
    QuarterCar(QuarterCar),
    HalfCar(HalfCar),
    AxleTrain(AxleTrain),
}

impl Vehicle {
    pub const NAMES: [&'static str; 6] = [
        "moving-force",
        "moving-mass",
        "sprung-mass",
        "quarter-car",
        "half-car",
        "axle-train",
    ];

    fn model(&self) -> &dyn VehicleModel {
        match self {
            Vehicle::MovingForce(v) => v,
            Vehicle::MovingMass(v) => v,
            Vehicle::SprungMass(v) => v,
            Vehicle::QuarterCar(v) => v,
            Vehicle::HalfCar(v) => v,
            Vehicle::AxleTrain(v) => v,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Vehicle::MovingForce(_) => "moving-force",
            Vehicle::MovingMass(_) => "moving-mass",
            Vehicle::SprungMass(_) => "sprung-mass",
            Vehicle::QuarterCar(_) => "quarter-car",
            Vehicle::HalfCar(_) => "half-car",
            Vehicle::AxleTrain(_) => "axle-train",
        }
    }

    pub fn validate(&self, file: &str) -> Result<()> {
        self.model().validate(file)
    }

    pub fn build(&self, gravity: f64) -> VehicleSystem {
        self.model().build(gravity)
    }

    /// Parse the `[vehicle]` table: `model`, an optional `preset`, and the model's own keys,
    /// which override the preset.
    pub fn from_table(table: &toml::Table, file: &str, text: &str) -> Result<Vehicle> {
        let line = |key: &str| crate::input::case::key_line(text, &format!("vehicle.{key}"));
        let err = |key: &str, message: String| VbiError::Input {
            file: file.to_string(),
            line: line(key),
            key: format!("vehicle.{key}"),
            message,
        };
        let model = match table.get("model") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(err(
                    "model",
                    format!("= {other}: expected one of {}", Self::NAMES.join(" | ")),
                ))
            }
            None => {
                return Err(err(
                    "model",
                    format!("missing: expected one of {}", Self::NAMES.join(" | ")),
                ))
            }
        };
        let preset = match table.get("preset") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(other) => {
                return Err(err(
                    "preset",
                    format!("= {other}: expected \"seed-half-car\" or \"seed-quarter-car\""),
                ))
            }
        };
        let mut keys = table.clone();
        keys.remove("model");
        keys.remove("preset");
        let de = |(key, msg): (String, String)| VbiError::Input {
            file: file.to_string(),
            line: line(&key),
            key: format!("vehicle.{key}"),
            message: format!("{msg} (model \"{model}\")"),
        };
        let check_preset = |allowed: &[&str]| -> Result<()> {
            match &preset {
                Some(p) if !allowed.contains(&p.as_str()) => Err(err(
                    "preset",
                    format!(
                        "\"{p}\" does not apply to model \"{model}\": expected {}",
                        if allowed.is_empty() {
                            "no preset".to_string()
                        } else {
                            allowed.join(" or ")
                        }
                    ),
                )),
                _ => Ok(()),
            }
        };
        let v = match model.as_str() {
            "moving-force" => {
                check_preset(&[])?;
                Vehicle::MovingForce(spec(&keys).map_err(de)?)
            }
            "moving-mass" => {
                check_preset(&[])?;
                Vehicle::MovingMass(spec(&keys).map_err(de)?)
            }
            "sprung-mass" => {
                check_preset(&[])?;
                Vehicle::SprungMass(spec(&keys).map_err(de)?)
            }
            "quarter-car" => {
                check_preset(&["seed-quarter-car"])?;
                let spec: quarter_car::QuarterCarSpec = spec(&keys).map_err(de)?;
                Vehicle::QuarterCar(spec.resolve(preset.is_some()).map_err(|k| {
                    err(
                        k,
                        "missing: give it, or use preset = \"seed-quarter-car\"".into(),
                    )
                })?)
            }
            "half-car" => {
                check_preset(&["seed-half-car"])?;
                let spec: half_car::HalfCarSpec = spec(&keys).map_err(de)?;
                Vehicle::HalfCar(spec.resolve(preset.is_some()).map_err(|k| {
                    err(
                        k,
                        "missing: give it, or use preset = \"seed-half-car\"".into(),
                    )
                })?)
            }
            "axle-train" => Vehicle::AxleTrain(train(&keys, preset.as_deref(), file, &err)?),
            other => {
                return Err(err(
                    "model",
                    format!(
                        "\"{other}\" is not a vehicle model: expected one of {}",
                        Self::NAMES.join(" | ")
                    ),
                ))
            }
        };
        v.validate(file).map_err(|e| match e {
            VbiError::Input {
                file, key, message, ..
            } => {
                let short = key.trim_start_matches("vehicle.").to_string();
                VbiError::Input {
                    file,
                    line: line(&short),
                    key,
                    message,
                }
            }
            other => other,
        })?;
        Ok(v)
    }
}

/// `model = "axle-train"`: `preset = "hslm-a1"` … `"hslm-a10"`, or `path` to an `x_m,load_n`
/// table (relative to the case file; at most 64 MiB), not both.
fn train(
    keys: &toml::Table,
    preset: Option<&str>,
    file: &str,
    err: &dyn Fn(&str, String) -> VbiError,
) -> Result<AxleTrain> {
    if let Some(k) = keys.keys().find(|k| k.as_str() != "path") {
        return Err(err(
            k,
            "is not a key of model \"axle-train\": expected preset or path".into(),
        ));
    }
    let path = match keys.get("path") {
        None => None,
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(other) => {
            return Err(err(
                "path",
                format!("= {other}: expected a file name in quotes"),
            ))
        }
    };
    match (preset, path) {
        (Some(p), None) => AxleTrain::preset(p).ok_or_else(|| {
            err(
                "preset",
                format!(
                    "\"{p}\" is not a train: expected one of {}",
                    axle_train::preset_names().join(" | ")
                ),
            )
        }),
        (None, Some(p)) => {
            let base = std::path::Path::new(file)
                .parent()
                .unwrap_or(std::path::Path::new(""));
            let full = base.join(&p);
            let text = read_capped(&full)?;
            AxleTrain::from_csv(&full, &text)
        }
        (Some(_), Some(_)) => Err(err(
            "path",
            "and preset are both given: expected one of them".into(),
        )),
        (None, None) => Err(err(
            "preset",
            format!(
                "missing: give preset = {} or path = \"train.csv\" (columns x_m,load_n)",
                axle_train::preset_names().join(" | ")
            ),
        )),
    }
}

/// Read a text file of at most 64 MiB.
fn read_capped(path: &std::path::Path) -> Result<String> {
    use std::io::Read;
    const CAP: u64 = 64 << 20;
    let f = std::fs::File::open(path).map_err(|e| VbiError::io(path, e))?;
    let mut text = String::new();
    f.take(CAP + 1)
        .read_to_string(&mut text)
        .map_err(|e| VbiError::io(path, e))?;
    if text.len() as u64 > CAP {
        return Err(VbiError::input(
            &path.display().to_string(),
            "",
            "is larger than 64 MiB: expected a train table of at most that size",
        ));
    }
    Ok(text)
}

/// Deserialize a model's keys. Err((key, message)): serde names unknown and missing keys in
/// its message, but a wrong type from a `toml::Value` comes without one, so the keys are then
/// tried one at a time: only the offending one fails other than by a missing field.
fn spec<T: serde::de::DeserializeOwned>(
    keys: &toml::Table,
) -> std::result::Result<T, (String, String)> {
    toml::Value::Table(keys.clone())
        .try_into::<T>()
        .map_err(|e| {
            let msg = crate::input::case::with_suggestion(&e.message().trim().replace('\n', " "));
            let mut key = msg.split('`').nth(1).unwrap_or("").to_string();
            if key.is_empty() {
                let culprit = keys.iter().find(|(k, v)| {
                    let one = toml::Table::from_iter([((*k).clone(), (*v).clone())]);
                    toml::Value::Table(one)
                        .try_into::<T>()
                        .is_err_and(|e| !e.message().contains("missing field"))
                });
                if let Some((k, _)) = culprit {
                    key = k.clone();
                }
            }
            (key, crate::input::case::plain_types(&msg))
        })
}

/// Check a value is finite and > 0 (or ≥ 0 when `zero_ok`); errors name `vehicle.<key>`.
pub(crate) fn check(file: &str, key: &str, v: f64, zero_ok: bool, unit: &str) -> Result<()> {
    let ok = v.is_finite() && (v > 0.0 || zero_ok && v == 0.0);
    if ok {
        Ok(())
    } else {
        let what = if zero_ok { ">= 0" } else { "> 0" };
        Err(VbiError::Input {
            file: file.to_string(),
            line: None,
            key: format!("vehicle.{key}"),
            message: format!("= {v}: expected a finite number {what} in {unit}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<Vehicle> {
        vec![
            Vehicle::MovingForce(MovingForce {
                loads: vec![1e4, 2e4],
                offsets: vec![0.0, 3.0],
            }),
            Vehicle::MovingMass(MovingMass {
                masses: vec![1e3, 2e3],
                offsets: vec![0.0, 4.0],
            }),
            Vehicle::SprungMass(SprungMass {
                mass: 5e3,
                stiffness: 1e6,
                damping: 1e3,
            }),
            Vehicle::QuarterCar(QuarterCar::seed()),
            Vehicle::HalfCar(HalfCar::seed()),
        ]
    }

    #[test]
    fn static_axle_loads_sum_to_the_total_weight() {
        let g = 9.81;
        for v in all() {
            let s = v.build(g);
            let total: f64 = s.static_loads().iter().sum();
            assert!(
                (total - s.total_mass * g).abs() < 1e-9 * total,
                "{}: {total} vs {}",
                v.name(),
                s.total_mass * g
            );
        }
    }

    #[test]
    fn vehicle_matrices_are_symmetric_and_stiffness_positive_definite() {
        for v in all() {
            let s = v.build(9.81);
            assert_eq!(s.mass, s.mass.transpose());
            assert_eq!(s.stiffness, s.stiffness.transpose());
            assert_eq!(s.damping, s.damping.transpose());
            if s.dofs() > 0 {
                // tyres are grounded, so K of a vehicle alone is positive definite
                assert!(s.stiffness.clone().cholesky().is_some(), "{}", v.name());
                assert!(s.mass.clone().cholesky().is_some(), "{}", v.name());
            }
        }
    }
}
