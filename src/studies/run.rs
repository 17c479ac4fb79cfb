//! One crossing of a scenario by the chosen method: finite elements (`fe::coupled`), FE mode
//! superposition (`fe::modal_superposition`) or the seed's modal method (`modal::integrator`),
//! on a bridge prepared once or for this run.

use crate::error::{msg, Param, Result};
use crate::fe::assembly::BridgeSystem;
use crate::fe::modal_superposition::{simulate_fe_modal, ModalBridge};
use crate::fe::prepared::{assemble, PreparedBridge};
use crate::modal::integrator::{simulate_modal_traffic, ModalBasis};
use crate::model::run_params::AccelerationCutoff;
use crate::model::scenario::{Method, ModalDamping, Scenario};
use crate::results::run_result::RunResult;

/// What a sweep prepares once for all its speeds: the factorised FE bridge, or the FE modes.
#[derive(Debug, Clone, Copy)]
pub enum Prepared<'p, 'a> {
    Fe(&'p PreparedBridge<'a>),
    FeModal(&'p ModalBridge<'a>),
}

/// Run the crossing of `sc` with the chosen method.
pub fn run(sc: &Scenario, method: Method) -> Result<RunResult> {
    run_prepared(sc, None, method)
}

/// Run the crossing on what `prepared` holds when it matches the method (else the bridge
/// is prepared for this run alone).
pub fn run_prepared(
    sc: &Scenario,
    prepared: Option<Prepared<'_, '_>>,
    method: Method,
) -> Result<RunResult> {
    let traffic = sc.traffic();
    match method {
        Method::Fe => {
            let (sys, own);
            let prep = match prepared {
                Some(Prepared::Fe(prep)) => prep,
                _ => {
                    sys = assemble(&sc.bridge)?;
                    own = prepare(sc, &sys)?;
                    &own
                }
            };
            // the deck acceleration up to the cut-off: the modes at or below it
            let cutoff = prep.acceleration_cutoff_hz(&sc.params)?;
            crate::fe::coupled::simulate_up_to(prep, &traffic, &sc.road, &sc.params, cutoff)
        }
        // the deck acceleration superposes only the modes at or below the cut-off
        Method::FeModal { .. } => match prepared {
            Some(Prepared::FeModal(basis)) => {
                simulate_fe_modal(basis, &traffic, &sc.road, &sc.params)
            }
            _ => {
                let sys = assemble(&sc.bridge)?;
                let basis = modal_bridge(sc, &sys, method)?;
                simulate_fe_modal(&basis, &traffic, &sc.road, &sc.params)
            }
        },
        Method::Modal { modes } => {
            let needs_fe = sc.params.acceleration_cutoff != AccelerationCutoff::None
                || sc.bridge.rayleigh.is_some();
            let sys = needs_fe.then(|| assemble(&sc.bridge)).transpose()?;
            let cutoff = match (&sys, sc.params.acceleration_cutoff) {
                (_, AccelerationCutoff::None) | (None, _) => None,
                (Some(sys), _) => acceleration_cutoff_hz(sc, sys)?,
            };
            let basis = modal_basis(sc, modes, sys.as_ref())?;
            // the deck acceleration sums the assumed modes at or below the cut-off
            simulate_modal_traffic(
                &sc.bridge.mesh,
                &basis.with_acceleration_cutoff(cutoff),
                &traffic,
                &sc.road,
                &sc.params,
                Default::default(),
            )
        }
    }
}

/// The deck-acceleration cut-off of this scenario's bridge (assembled as `sys`), Hz
/// (`fe::cutoff::resolve`), refused when the time step cannot resolve it.
pub fn acceleration_cutoff_hz(sc: &Scenario, sys: &BridgeSystem) -> Result<Option<f64>> {
    let hz = crate::fe::cutoff::resolve(sc.params.acceleration_cutoff, &sc.bridge.mesh, sys)?;
    if let Some(fc) = hz {
        crate::fe::cutoff::check_step(fc, sc.params.dt)?;
    }
    Ok(hz)
}

/// The seed's assumed modes for this scenario's bridge with its damping options: ζ on
/// every mode, or the Rayleigh coefficients direct FE assembles (in `sys`, required with
/// `[bridge.rayleigh]`), projected.
pub fn modal_basis(sc: &Scenario, modes: usize, sys: Option<&BridgeSystem>) -> Result<ModalBasis> {
    // the assumed modes are those of a uniform span: a stiffness change over a stretch is
    // beyond them (a zone of factor 1 changes nothing)
    if crate::model::damage::any_effective(&sc.bridge.damage) {
        return Err(crate::error::VbiError::usage(msg![
            "the modal method's assumed modes are those of a uniform span and cannot represent the damage zones ([[bridge.damage]] with a stiffness_factor below 1); use ",
            Param::Method.is_str("fe"),
            " (or fe-modal), which assemble the damaged sections"
        ]));
    }
    let basis = ModalBasis::for_mesh(&sc.bridge.mesh, modes)?;
    Ok(match (sc.bridge.damping_ratio, sys) {
        (Some(d), _) => basis.with_ratio(d.total()),
        (None, Some(s)) if sc.bridge.rayleigh.is_some() => {
            basis.with_rayleigh(s.rayleigh_alpha, s.rayleigh_beta)
        }
        _ => basis,
    })
}

/// The bridge prepared for this scenario's runs (at any speed): `sys` is its assembled
/// system (`assemble`).
pub fn prepare<'a>(sc: &'a Scenario, sys: &'a BridgeSystem) -> Result<PreparedBridge<'a>> {
    let axles = sc.traffic().system.axles.len();
    PreparedBridge::new(&sc.bridge.mesh, sys, &sc.params, 1 + axles)
}

/// The FE modes `method` (`Method::FeModal`) superposes, for runs at any speed; `sys` is
/// the assembled bridge (`assemble`).
pub fn modal_bridge<'a>(
    sc: &'a Scenario,
    sys: &'a BridgeSystem,
    method: Method,
) -> Result<ModalBridge<'a>> {
    match method {
        Method::FeModal { modes, damping } => {
            // a damping ratio is ζ on every mode unless `modal_damping` says otherwise
            let damping = match (damping, sc.bridge.damping_ratio) {
                (ModalDamping::Projected, Some(d)) => ModalDamping::Ratio(d.total()),
                _ => damping,
            };
            ModalBridge::new(&sc.bridge.mesh, sys, modes, damping)
        }
        other => Err(crate::error::VbiError::usage(msg![
            "a modal basis of FE modes is for ",
            Param::Method.is_str("fe-modal"),
            format!(", not {}", other.name())
        ])),
    }
}
