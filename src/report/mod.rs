//! Files written for the user: atomic outputs, CSV tables, figures and plots.

pub mod figures;
pub mod output;
pub mod plot;
pub mod tables;
