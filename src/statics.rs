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
            "static solve: K is singular or indefinite {}",
            e.explain(mesh, sys)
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

/// Nodal deflections and bending moments (M = −EI w'', the two elements' end values averaged
/// at interior nodes, as in the dynamic envelopes).
pub fn nodal_fields(mesh: &Mesh, sys: &BridgeSystem, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let nn = mesh.nodes.len();
    let w: Vec<f64> = sys
        .dofs
        .node_dofs
        .iter()
        .map(|d| d[0].map_or(0.0, |i| u[i]))
        .collect();
    let mut m = vec![0.0; nn];
    let ne = mesh.element_count();
    for e in 0..ne {
        let h = mesh.element_length(e);
        let ue = sys.dofs.gather(e, u);
        let ei = mesh.sections[e].ei;
        let end = |s: f64| {
            -ei * element::shape(s, h)
                .ddn
                .iter()
                .zip(&ue)
                .map(|(a, b)| a * b)
                .sum::<f64>()
        };
        m[e] += if e == 0 { end(0.0) } else { 0.5 * end(0.0) };
        m[e + 1] += if e == ne - 1 {
            end(1.0)
        } else {
            0.5 * end(1.0)
        };
    }
    (w, m)
}

/// The quasi-static maxima of a crossing: max |y| and max |M| over the nodes and over the axle
/// positions of every time step, with only the static axle loads (the denominators of the
/// dynamic amplification factors DAF = dynamic / static).
pub fn crossing_maxima(
    mesh: &Mesh,
    sys: &BridgeSystem,
    vehicle: &crate::vehicle::VehicleSystem,
    params: &crate::coupled::RunParams,
) -> Result<(f64, f64)> {
    if let Some(m) = mesh.rigid_body_mode() {
        return Err(VbiError::Numerical(format!(
            "static solve: the supports leave a rigid-body mode free: {m}"
        )));
    }
    let mut fac = SpdFactor::new(sys, &sys.k).map_err(|e| {
        VbiError::Numerical(format!(
            "static solve: K is singular or indefinite {}",
            e.explain(mesh, sys)
        ))
    })?;
    let t_exit = crate::coupled::exit_time(params, mesh.length() + vehicle.length())?;
    let steps = (t_exit / params.dt).ceil() as usize;
    let mut f = vec![0.0; sys.size()];
    let (mut ym, mut mm) = (0.0f64, 0.0f64);
    for k in 0..=steps {
        let t = k as f64 * params.dt;
        f.iter_mut().for_each(|v| *v = 0.0);
        for ax in &vehicle.axles {
            let x = params.axle_x(mesh, t, ax.offset);
            add_point_load(mesh, sys, x, -ax.static_load, &mut f);
        }
        fac.solve_in_place(&mut f, 1);
        let (w, m) = nodal_fields(mesh, sys, &f);
        ym = w.iter().fold(ym, |a, v| a.max(v.abs()));
        mm = m.iter().fold(mm, |a, v| a.max(v.abs()));
    }
    Ok((ym, mm))
}
