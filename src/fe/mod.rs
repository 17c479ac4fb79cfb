//! The finite-element bridge: Hermite element, assembly, factorisation, modes, statics, Newmark and the coupled time loop.

pub mod assembly;
pub mod band_rows;
pub mod banded;
pub mod contact;
pub mod coupled;
pub mod coupling;
pub mod cutoff;
pub mod dense_lu;
pub mod eb_end_forces;
pub mod element;
pub mod factor;
pub mod factor_error;
pub mod flight;
pub mod modal_superposition;
pub mod modes;
pub mod newmark;
pub mod prepared;
pub mod probe;
pub mod quasi_static;
pub mod recovery;
pub mod residual;
pub mod statics;
pub mod stepper;
pub mod switching;
pub mod time_loop;
pub mod vehicle_side;
