//! Closed-form references: Frýba's series for moving forces and the single-span frequency equations.

pub mod analytic;
pub mod beta_l;
pub mod closed_form;
pub mod timoshenko;
