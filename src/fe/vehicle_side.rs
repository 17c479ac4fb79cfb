//! The vehicle side of a coupled Newmark stepper, the same for direct FE and fe-modal: the
//! vehicle DOFs' state z, ż, z̈, the tyres' contact forces and (airborne) compressions, the
//! effective matrix A_v = K_v + a0 M_v + a1 C_v of the grounded vehicle with its inverse, and
//! the tyres' contact states of unilateral contact (`flight.rs`).

use crate::error::{Result, VbiError};
use crate::fe::flight::Flight;
use crate::fe::newmark::Newmark;
use crate::model::run_params::ContactModel;
use crate::model::vehicle::VehicleSystem;
use crate::results::recorder::VehicleSample;
use nalgebra::DMatrix;

pub struct VehicleSide {
    pub z: Vec<f64>,
    pub zd: Vec<f64>,
    pub zdd: Vec<f64>,
    /// contact forces of the instant, compressive positive, N
    pub forces: Vec<f64>,
    /// per axle: an airborne tyre's compression P + k_t (w − z_j), N
    pub gap: Vec<f64>,
    pub av: DMatrix<f64>,
    pub av_inv: DMatrix<f64>,
    /// unilateral contact (`None`: bonded tyres)
    pub flight: Option<Flight>,
}

impl VehicleSide {
    /// The instant's vehicle state and forces for the recorder.
    pub fn sample(&self) -> VehicleSample<'_> {
        VehicleSample {
            z: &self.z,
            zd: &self.zd,
            zdd: &self.zdd,
            forces: &self.forces,
        }
    }

    /// The vehicle at rest in static equilibrium (each tyre carries its static load), A_v
    /// inverted once; `bridge_len` is the bridge state's length, for the flight's saved steps.
    pub fn new(
        vehicle: &VehicleSystem,
        nm: &Newmark,
        contact: ContactModel,
        bridge_len: usize,
    ) -> Result<VehicleSide> {
        let (nv, na) = (vehicle.dofs(), vehicle.axles.len());
        let av = &vehicle.stiffness + &vehicle.mass * nm.a0 + &vehicle.damping * nm.a1;
        let av_inv = if nv > 0 {
            av.clone().try_inverse().ok_or_else(|| {
                VbiError::Numerical("the vehicle's effective matrix is singular".into())
            })?
        } else {
            DMatrix::zeros(0, 0)
        };
        let flight = (contact == ContactModel::Unilateral)
            .then(|| Flight::new(vehicle, &av, &av_inv, nm.a1, bridge_len));
        Ok(VehicleSide {
            z: vec![0.0; nv],
            zd: vec![0.0; nv],
            zdd: vec![0.0; nv],
            forces: vehicle.axles.iter().map(|ax| ax.static_load).collect(),
            gap: vec![0.0; na],
            av,
            av_inv,
            flight,
        })
    }
}
