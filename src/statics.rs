//! Static solutions K x = f: consistent loads of point and distributed forces, and the solve.

use crate::assembly::BridgeSystem;
use crate::element;
use crate::error::{Result, VbiError};
use crate::factor::SpdFactor;
use crate::mesh::Mesh;

/// Add a point force `p` (N, upward positive) at `x` through the Hermite shape functions.
/// Returns false (and adds nothing) when `x` is off the mesh.
pub fn add_point_load(mesh: &Mesh, sys: &BridgeSystem, x: f64, p: f64, f: &mut [f64]) -> bool {
    let Some(loc) = mesh.locate(x) else {
        return false;
    };
    let sh = element::shape(loc.s, loc.h);
    for (k, d) in sys.dofs.element(loc.element).iter().enumerate() {
        if let Some(i) = d {
            f[*i] += p * sh.n[k];
        }
    }
    true
}

/// Consistent nodal loads of a uniform load `q` (N/m, upward positive) over the whole mesh.
pub fn uniform_load(mesh: &Mesh, sys: &BridgeSystem, q: f64) -> Vec<f64> {
    let mut f = vec![0.0; sys.size()];
    for e in 0..mesh.element_count() {
        let fe = element::uniform_load(q, mesh.element_length(e));
        for (k, d) in sys.dofs.element(e).iter().enumerate() {
            if let Some(i) = d {
                f[*i] += fe[k];
            }
        }
    }
    f
}

/// Solve K x = f; fails with a clear message when the supports leave a mechanism.
pub fn solve(mesh: &Mesh, sys: &BridgeSystem, f: &[f64]) -> Result<Vec<f64>> {
    if let Some(mode) = mesh.rigid_body_mode() {
        return Err(VbiError::Numerical(format!(
            "static solve: the supports leave a rigid-body mode free: {mode}"
        )));
    }
    let mut fac = SpdFactor::new(sys, &sys.k).map_err(|e| {
        VbiError::Numerical(format!(
            "static solve: K is singular or indefinite ({e}); do the supports restrain rigid-body motion?"
        ))
    })?;
    let mut x = f.to_vec();
    fac.solve_in_place(&mut x, 1);
    Ok(x)
}

/// Deflection at `x` from the nodal solution (Hermite interpolation).
pub fn deflection_at(mesh: &Mesh, sys: &BridgeSystem, u: &[f64], x: f64) -> Option<f64> {
    let loc = mesh.locate(x)?;
    let sh = element::shape(loc.s, loc.h);
    let ue = sys.dofs.gather(loc.element, u);
    Some(sh.n.iter().zip(ue).map(|(a, b)| a * b).sum())
}

/// Bending moment M = −EI w'' at `x` inside the element holding it.
pub fn moment_at(mesh: &Mesh, sys: &BridgeSystem, u: &[f64], x: f64) -> Option<f64> {
    let loc = mesh.locate(x)?;
    let sh = element::shape(loc.s, loc.h);
    let ue = sys.dofs.gather(loc.element, u);
    let curv: f64 = sh.ddn.iter().zip(ue).map(|(a, b)| a * b).sum();
    Some(-mesh.sections[loc.element].ei * curv)
}
