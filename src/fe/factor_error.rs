//! Why a factorisation failed, and what that means on the mesh.

use crate::fe::assembly::BridgeSystem;
use crate::model::mesh::Mesh;

/// Why a factorisation failed. With the natural ordering the failing pivot is a DOF number.
#[derive(Debug, Clone, PartialEq)]
pub enum FactorError {
    /// an entry of A in this DOF's column is NaN or infinite
    NonFinite { dof: usize },
    /// the pivot of this DOF was not positive: A is singular or indefinite there
    NotPositiveDefinite { dof: Option<usize> },
    /// faer's symbolic analysis or memory failed
    Other(String),
}

impl std::fmt::Display for FactorError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FactorError::NonFinite { dof } => write!(f, "a non-finite entry in column {dof}"),
            FactorError::NotPositiveDefinite { dof: Some(d) } => {
                write!(f, "pivot {d} is not positive")
            }
            FactorError::NotPositiveDefinite { dof: None } => write!(f, "a pivot is not positive"),
            FactorError::Other(m) => f.write_str(m),
        }
    }
}

impl FactorError {
    /// What made A singular, indefinite or non-finite, in the user's terms: the node, its
    /// position and the kind of DOF, and the likely cause found on the mesh.
    pub fn explain(&self, mesh: &Mesh, sys: &BridgeSystem) -> String {
        let dof = match self {
            FactorError::NonFinite { dof } => Some(*dof),
            FactorError::NotPositiveDefinite { dof } => *dof,
            FactorError::Other(m) => return m.clone(),
        };
        let at = dof
            .and_then(|d| crate::fe::assembly::describe_dof(mesh, sys, d))
            .unwrap_or_else(|| "an unknown DOF".into());
        let cause = if let FactorError::NonFinite { .. } = self {
            "an entry is NaN or infinite: check the section values and the time step".to_string()
        } else if let Some(mode) = mesh.rigid_body_mode() {
            format!("the supports leave a rigid-body mode free: {mode}")
        } else if let Some((e, s)) = mesh
            .sections
            .iter()
            .enumerate()
            .find(|(_, s)| !(s.ei > 0.0 && s.mass >= 0.0 && s.damping >= 0.0))
        {
            format!(
                "element {} has EI = {} N m^2, mass = {} kg/m, damping = {} N s/m^2 (expected EI > 0, the others >= 0)",
                e + 1,
                s.ei,
                s.mass,
                s.damping
            )
        } else if let Some(shear) = mesh.shear_limited() {
            shear
        } else {
            let (lo, hi) = mesh
                .sections
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
                    (lo.min(s.ei), hi.max(s.ei))
                });
            format!(
                "no unsupported part or non-physical section found; EI ranges over {:.1e} (a contrast above ~1e12 loses positive definiteness to round-off)",
                hi / lo
            )
        };
        format!("at {at}: {cause}")
    }
}
