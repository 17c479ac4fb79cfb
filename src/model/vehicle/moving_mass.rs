//! Masses riding rigidly on the beam with the full kinematics of the contact point (seed eq. 4:
//! ∂²y/∂t² + 2v ∂²y/∂x∂t + v² ∂²y/∂x² + a ∂y/∂x).

use super::moving_force::{axle_train, check_axles};
use super::{Axle, Contact, ParamError, VehicleModel, VehicleSystem};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingMass {
    /// kg
    pub masses: Vec<f64>,
    /// distance of each mass behind the first, m (first = 0)
    #[serde(default = "super::moving_force::first_only")]
    pub offsets: Vec<f64>,
}

impl VehicleModel for MovingMass {
    fn validate(&self) -> Result<(), ParamError> {
        check_axles(&self.masses, "masses", "kg", &self.offsets)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        let total: f64 = self.masses.iter().sum();
        axle_train(&self.masses, &self.offsets, total, |m, o| Axle {
            offset: o,
            contact: Contact::Rigid { mass: m },
            static_load: m * g,
        })
    }
}
