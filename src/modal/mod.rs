//! The seed's modal (Galerkin) method: eigenfunction basis and its integrators.

pub mod basis;
pub mod dopri;
pub mod eigenfunctions;
pub mod integrator;
pub mod shear;
