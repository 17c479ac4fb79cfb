//! One crossing of a scenario by the chosen method: finite elements (`fe::coupled`) or the
//! seed's modal method (`modal::integrator`), on a bridge prepared once or for this run.

use crate::error::Result;
use crate::fe::assembly::BridgeSystem;
use crate::fe::prepared::PreparedBridge;
use crate::modal::integrator::{simulate_modal_traffic, ModalBasis};
use crate::model::scenario::{Method, Scenario};
use crate::results::run_result::RunResult;

impl Scenario {
    /// Run the crossing with the chosen method.
    pub fn run_with(&self, method: Method) -> Result<RunResult> {
        self.run_on(None, method)
    }

    /// Assemble and run the crossing with finite elements.
    pub fn run(&self) -> Result<RunResult> {
        self.run_on(None, Method::Fe)
    }

    /// Run the crossing; an FE run uses `prepared` when given (built for this scenario's
    /// bridge and settings, see `prepare`).
    pub fn run_on(
        &self,
        prepared: Option<&PreparedBridge<'_>>,
        method: Method,
    ) -> Result<RunResult> {
        let traffic = self.traffic();
        match method {
            Method::Fe => match prepared {
                Some(prep) => {
                    crate::fe::coupled::simulate_prepared(prep, &traffic, &self.road, &self.params)
                }
                None => {
                    let sys = self.bridge.assemble()?;
                    let prep = self.prepare(&sys)?;
                    crate::fe::coupled::simulate_prepared(&prep, &traffic, &self.road, &self.params)
                }
            },
            Method::Modal { modes } => {
                let basis = ModalBasis::for_mesh(&self.bridge.mesh, modes)?;
                simulate_modal_traffic(
                    &self.bridge.mesh,
                    &basis,
                    &traffic,
                    &self.road,
                    &self.params,
                    Default::default(),
                )
            }
        }
    }

    /// The bridge prepared for this scenario's runs (at any speed): `sys` is its assembled
    /// system (`assemble`).
    pub fn prepare<'a>(&'a self, sys: &'a BridgeSystem) -> Result<PreparedBridge<'a>> {
        let axles = self.traffic().system.axles.len();
        PreparedBridge::new(&self.bridge.mesh, sys, &self.params, 1 + axles)
    }
}
