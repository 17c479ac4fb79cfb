//! Masses riding rigidly on the beam with the full kinematics of the contact point (seed eq. 4:
//! ∂²y/∂t² + 2v ∂²y/∂x∂t + v² ∂²y/∂x² + a ∂y/∂x).

use super::moving_force::check_axles;
use super::{Axle, Contact, VehicleModel, VehicleSystem};
use crate::error::Result;
use nalgebra::DMatrix;
use serde::Deserialize;

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingMass {
    /// kg
    pub masses: Vec<f64>,
    /// distance of each mass behind the first, m (first = 0)
    #[serde(default = "first_only")]
    pub offsets: Vec<f64>,
}

fn first_only() -> Vec<f64> {
    vec![0.0]
}

impl VehicleModel for MovingMass {
    fn validate(&self, file: &str) -> Result<()> {
        check_axles(file, &self.masses, "masses", "kg", &self.offsets)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        let total: f64 = self.masses.iter().sum();
        let cg = self
            .masses
            .iter()
            .zip(&self.offsets)
            .map(|(m, o)| m * o)
            .sum::<f64>()
            / total;
        VehicleSystem {
            dof_names: vec![],
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            axles: self
                .masses
                .iter()
                .zip(&self.offsets)
                .map(|(&m, &o)| Axle {
                    offset: o,
                    contact: Contact::Rigid { mass: m },
                    static_load: m * g,
                })
                .collect(),
            cg_offset: cg,
            total_mass: total,
        }
    }
}
