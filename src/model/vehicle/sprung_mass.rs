//! One mass on a spring and dashpot over a massless wheel: the classic 1-DOF verification
//! vehicle (e.g. Yang & Yau 1997; Biggs 1964 §8.4).

use super::{check, Axle, ComfortPoint, Contact, ParamError, Springs, VehicleModel, VehicleSystem};
use crate::model::weighting::Weighting;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SprungMass {
    /// kg
    pub mass: f64,
    /// N/m
    pub stiffness: f64,
    /// N s/m
    #[serde(default)]
    pub damping: f64,
}

impl VehicleModel for SprungMass {
    fn validate(&self) -> Result<(), ParamError> {
        check("mass", self.mass, false, "kg")?;
        check("stiffness", self.stiffness, false, "N/m")?;
        check("damping", self.damping, true, "N s/m")
    }

    fn build(&self, g: f64) -> VehicleSystem {
        let mut s = Springs::new(1);
        s.add(&[(0, 1.0)], self.stiffness, self.damping);
        VehicleSystem {
            dof_names: vec!["mass_bounce_m".into()],
            mass: DMatrix::from_element(1, 1, self.mass),
            damping: s.c,
            stiffness: s.k,
            axles: vec![Axle {
                offset: 0.0,
                contact: Contact::Tyre {
                    dof: 0,
                    stiffness: self.stiffness,
                    damping: self.damping,
                },
                static_load: self.mass * g,
            }],
            cg_offset: 0.0,
            total_mass: self.mass,
            comfort_points: vec![ComfortPoint::new("body", 0, Weighting::Wk)],
        }
    }
}
