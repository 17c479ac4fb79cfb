//! The finite-element bridge: Hermite element, assembly, factorisation, modes, statics, Newmark and the coupled time loop.

pub mod assembly;
pub mod banded;
pub mod contact;
pub mod coupled;
pub mod element;
pub mod factor;
pub mod factor_error;
pub mod modes;
pub mod newmark;
pub mod recovery;
pub mod residual;
pub mod statics;
