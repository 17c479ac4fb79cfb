//! The coupled bridge + vehicle time loop (Newmark-β, no iteration between subsystems).
//!
//! Per step the unknowns are the bridge DOFs y and the vehicle DOFs z at tₙ₊₁. With Newmark's
//! ẏ = a1 y + ẏ*, ÿ = a0 y + ÿ*, every contact term is linear in y: axle a on the bridge loads
//! it through its shape vector nₐ with pₐ = −(Pₐ + hₐᵀy + qₐ − κₐ z_j − q'ₐ). The bridge matrix
//! A = K + a0 M + a1 C never changes and is factorised once; one solve with 1 + m columns gives
//! Y0 = A⁻¹b and Wₐ = A⁻¹nₐ, and the m scalars sₐ = hₐᵀy follow from an m × m system (Woodbury
//! on the contact terms, Schur complement on the vehicle's constant effective matrix). A step
//! costs one sparse triangular solve pair with 1 + m columns, two sparse products and O(m²):
//! O(DOFs), nothing factorised, nothing allocated.

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::contact::ContactPoint;
use crate::fe::element::Element;
use crate::fe::factor::SpdFactor;
use crate::fe::newmark::Newmark;
use crate::fe::recovery::{PointLoad, Recovery};
use crate::model::mesh::Mesh;
use crate::model::road::{Road, RoadValue};
pub use crate::model::run_params::{exit_time, Direction, RunParams};
use crate::model::vehicle::{Contact, VehicleSystem};
pub use crate::results::run_result::{ContactLoss, RunResult};
use nalgebra::DMatrix;

/// Refine each step when one unrefined static solve of the bridge is wrong by more than this:
/// the factor's round-off acts on the slow modes as a fixed error of K, so the dynamic
/// response inherits about that relative error (measured; `validation/fine-meshes.md`).
const REFINE_ABOVE: f64 = 1e-9;

/// One element's share of a probe reading: padded DOFs, N for w, −EI N''/count for M,
/// −EI N'''/count for the shear V = dM/dx, 1/count.
type ProbePart = (usize, [usize; 4], [f64; 4], [f64; 4], [f64; 4], f64);

/// Where a probe reads the field: elements, weights on their DOFs for w and for w''.
#[derive(Debug, Clone)]
struct Probe {
    parts: Vec<ProbePart>,
    /// the node the probe sits on: its moment and shear come from element equilibrium
    node: Option<usize>,
}

impl Probe {
    fn new(mesh: &Mesh, sys: &BridgeSystem, x: f64) -> Option<Probe> {
        let loc = mesh.locate(x)?;
        let pad = sys.size();
        let mut elems = vec![(loc.element, loc.s)];
        // on an interior node the moment is averaged between the two elements (curvature jumps)
        let node = mesh
            .nodes
            .iter()
            .position(|&xn| (xn - x).abs() <= 1e-12 * mesh.length().max(1.0));
        if let Some(i) = node {
            elems.clear();
            if i > 0 {
                elems.push((i - 1, 1.0));
            }
            if i < mesh.nodes.len() - 1 {
                elems.push((i, 0.0));
            }
        }
        let w = 1.0 / elems.len() as f64;
        let parts = elems
            .into_iter()
            .map(|(e, s)| {
                let el = Element::of(mesh, e);
                (
                    e,
                    sys.dofs.element(e).map(|d| d.unwrap_or(pad)),
                    el.shape(s).n,
                    el.moment_row(s).map(|v| v * w),
                    el.shear_row(s).map(|v| v * w),
                    w,
                )
            })
            .collect();
        Some(Probe { parts, node })
    }

    /// (deflection, moment, shear), the last two from the nodal recovery on a node.
    #[inline]
    fn read_with(&self, u: &[f64], moment: &[f64], shear: &[f64]) -> (f64, f64, f64) {
        let (w, m, v) = self.read(u);
        match self.node {
            Some(i) => (w, moment[i], shear[i]),
            None => (w, m, v),
        }
    }

    /// (deflection, bending moment, shear force) at the probe.
    #[inline]
    fn read(&self, u: &[f64]) -> (f64, f64, f64) {
        let (mut w, mut m, mut v) = (0.0, 0.0, 0.0);
        for (_, d, n, b, c, f) in &self.parts {
            let mut ww = 0.0;
            for k in 0..4 {
                ww += n[k] * u[d[k]];
                m += b[k] * u[d[k]];
                v += c[k] * u[d[k]];
            }
            w += f * ww;
        }
        (w, m, v)
    }
}

/// Solve the m × m system `a x = b` in place by Gaussian elimination with partial pivoting
/// (m is the number of axles on the bridge; no allocation).
fn small_solve(a: &mut [f64], b: &mut [f64], m: usize, stride: usize) -> bool {
    for c in 0..m {
        let p = (c..m)
            .max_by(|&i, &j| a[i * stride + c].abs().total_cmp(&a[j * stride + c].abs()))
            .unwrap_or(c);
        if a[p * stride + c] == 0.0 || !a[p * stride + c].is_finite() {
            return false;
        }
        if p != c {
            for k in 0..m {
                a.swap(p * stride + k, c * stride + k);
            }
            b.swap(p, c);
        }
        for r in c + 1..m {
            let f = a[r * stride + c] / a[c * stride + c];
            for k in c..m {
                a[r * stride + k] -= f * a[c * stride + k];
            }
            b[r] -= f * b[c];
        }
    }
    for c in (0..m).rev() {
        let mut s = b[c];
        for k in c + 1..m {
            s -= a[c * stride + k] * b[k];
        }
        b[c] = s / a[c * stride + c];
    }
    true
}

/// Consistent initial bridge acceleration: M ÿ₀ = F₀ with the bridge at rest and the vehicle in
/// static equilibrium. F₀ is zero unless an axle stands on a free DOF at t = 0 (e.g. a vehicle
/// entering at a cantilever tip); a rigid mass there adds m n nᵀ to M (Woodbury on M's factor).
/// Newmark's average acceleration never forgets an inconsistent ÿ₀, so this matters.
fn initial_acceleration(
    mesh: &Mesh,
    sys: &BridgeSystem,
    vehicle: &VehicleSystem,
    direction: Direction,
    ydd: &mut [f64],
) -> Result<()> {
    let n = sys.size();
    let mut f = vec![0.0; n];
    let mut rigid: Vec<(ContactPoint, f64)> = Vec::new();
    for ax in &vehicle.axles {
        let x = direction.position(mesh.start(), mesh.end(), 0.0, ax.offset);
        if let Some(c) = ContactPoint::at(mesh, &sys.dofs, x) {
            for k in 0..4 {
                if c.dofs[k] < n {
                    f[c.dofs[k]] -= c.n[k] * ax.static_load;
                }
            }
            if let Contact::Rigid { mass } = ax.contact {
                rigid.push((c, mass));
            }
        }
    }
    if f.iter().all(|&v| v == 0.0) {
        return Ok(());
    }
    let mut fac = SpdFactor::with_columns(sys, &sys.m, 1 + rigid.len()).map_err(|e| {
        VbiError::Numerical(format!(
            "the bridge mass matrix is not positive definite {}",
            e.explain(mesh, sys)
        ))
    })?;
    let m = rigid.len();
    let mut block = vec![0.0; n * (1 + m)];
    block[..n].copy_from_slice(&f);
    for (j, (c, _)) in rigid.iter().enumerate() {
        for k in 0..4 {
            if c.dofs[k] < n {
                block[(j + 1) * n + c.dofs[k]] += c.n[k];
            }
        }
    }
    fac.solve_in_place(&mut block, 1 + m);
    if m > 0 {
        // (D⁻¹ + Nᵀ M⁻¹ N) s = Nᵀ M⁻¹ f, ÿ = M⁻¹ f − M⁻¹ N s
        let mut a = vec![0.0; m * m];
        let mut b = vec![0.0; m];
        let mut padded = vec![0.0; n + 1];
        for i in 0..m {
            let c = &rigid[i].0;
            padded[..n].copy_from_slice(&block[..n]);
            b[i] = c.dot(&c.n, &padded);
            for j in 0..m {
                padded[..n].copy_from_slice(&block[(j + 1) * n..(j + 2) * n]);
                a[i * m + j] = c.dot(&c.n, &padded) + if i == j { 1.0 / rigid[i].1 } else { 0.0 };
            }
        }
        if !small_solve(&mut a, &mut b, m, m) {
            return Err(VbiError::Numerical(
                "singular initial contact system".into(),
            ));
        }
        for j in 0..m {
            for i in 0..n {
                block[i] -= block[(j + 1) * n + i] * b[j];
            }
        }
    }
    ydd[..n].copy_from_slice(&block[..n]);
    Ok(())
}

/// Σ vₖ u[dofₖ] over the contact's free DOFs, for an unpadded column `u` of length n.
#[inline]
fn dot_free(c: &ContactPoint, v: &[f64; 4], u: &[f64]) -> f64 {
    (0..4)
        .filter(|&k| c.dofs[k] < u.len())
        .map(|k| v[k] * u[c.dofs[k]])
        .sum()
}

/// The contact coupling of one step: the solved columns Wₐ = A⁻¹nₐ (in `block`, column
/// `col[a]`), G and S, from which any right-hand side's coupled solution follows in O(m·n).
struct Coupling<'s> {
    n: usize,
    na: usize,
    active: &'s [usize],
    col: &'s [usize],
    on: &'s [Option<ContactPoint>],
    h: &'s [[f64; 4]],
    kappa: &'s [f64],
    tyre_dof: &'s [Option<usize>],
    av_inv: &'s DMatrix<f64>,
    g: &'s [f64],
    smat: &'s [f64],
    block: &'s [f64],
}

impl Coupling<'_> {
    /// From Y0 = A⁻¹b (padded, `y0[n] = 0`) and Z0 = A_v⁻¹r_v: sₐ = hₐᵀy from S s = hᵀY0 +
    /// G κ Z0, then z = Z0 + Σ_c A_v⁻¹ e_{j_c} s_c and y = Y0 − Σ_b W_b (s_b − κ_b z_{j_b}).
    /// `small` holds a copy of S (eliminated in place). False when S is singular.
    fn solve(
        &self,
        y0: &[f64],
        z0: &[f64],
        small: &mut [f64],
        svec: &mut [f64],
        y: &mut [f64],
        z: &mut [f64],
    ) -> bool {
        let (n, na, m) = (self.n, self.na, self.active.len());
        z.copy_from_slice(z0);
        y[..n].copy_from_slice(&y0[..n]);
        if m == 0 {
            return true;
        }
        for (i, &a) in self.active.iter().enumerate() {
            let ca = self.on[a].as_ref().expect("active axles are on the bridge");
            let mut rhs = ca.dot(&self.h[a], y0);
            for (j, &b) in self.active.iter().enumerate() {
                if let Some(jb) = self.tyre_dof[b] {
                    rhs += self.g[i * na + j] * self.kappa[b] * z0[jb];
                }
            }
            svec[i] = rhs;
        }
        small[..na * na].copy_from_slice(&self.smat[..na * na]);
        if !small_solve(small, svec, m, na) {
            return false;
        }
        for (l, &c) in self.active.iter().enumerate() {
            if let Some(jc) = self.tyre_dof[c] {
                for i in 0..z.len() {
                    z[i] += self.av_inv[(i, jc)] * svec[l];
                }
            }
        }
        for (j, &b) in self.active.iter().enumerate() {
            let coef = svec[j] - self.tyre_dof[b].map_or(0.0, |jb| self.kappa[b] * z[jb]);
            let w = &self.block[self.col[b] * n..(self.col[b] + 1) * n];
            for i in 0..n {
                y[i] -= w[i] * coef;
            }
        }
        true
    }
}

/// Run one crossing.
pub fn simulate(
    mesh: &Mesh,
    sys: &BridgeSystem,
    vehicle: &VehicleSystem,
    road: &Road,
    params: &RunParams,
) -> Result<RunResult> {
    params.validate()?;
    let nm = Newmark::new(params.beta, params.gamma, params.dt)?;
    let n = sys.size();
    let nv = vehicle.dofs();
    let na = vehicle.axles.len();
    let deck = mesh.length();
    let x0 = mesh.start();
    crate::model::run_params::check_resolution(params, deck)?;
    let t_exit = exit_time(params, deck + vehicle.length())?;
    let steps = ((t_exit + params.after_exit) / params.dt - 1e-9)
        .ceil()
        .max(1.0) as usize;

    // A = K + a0 M + a1 C, factorised once; scratch for 1 + na right-hand sides.
    let a_vals = sys.combine(&[(1.0, &sys.k), (nm.a0, &sys.m), (nm.a1, &sys.c)]);
    let mut factor = SpdFactor::with_columns(sys, &a_vals, 1 + na).map_err(|e| {
        VbiError::Numerical(format!(
            "the effective bridge matrix K + a0 M + a1 C is not positive definite {}",
            e.explain(mesh, sys)
        ))
    })?;
    // vehicle: A_v = K_v + a0 M_v + a1 C_v (tyres grounded), inverted once
    let av = &vehicle.stiffness + &vehicle.mass * nm.a0 + &vehicle.damping * nm.a1;
    let av_inv = if nv > 0 {
        av.clone().try_inverse().ok_or_else(|| {
            VbiError::Numerical("the vehicle's effective matrix is singular".into())
        })?
    } else {
        DMatrix::zeros(0, 0)
    };

    let c_over_m = sys.mass_proportional_damping();
    // state (bridge vectors padded with one zero slot for constrained DOFs)
    let mut y = vec![0.0; n + 1];
    let mut yd = vec![0.0; n + 1];
    let mut ydd = vec![0.0; n + 1];
    let mut yds = vec![0.0; n + 1];
    let mut ydds = vec![0.0; n + 1];
    let mut rb = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let mut block = vec![0.0; n * (1 + na)];
    let (mut z, mut zd, mut zdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let (mut zds, mut zdds, mut rv, mut z0) =
        (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    // per-axle work
    let mut on: Vec<Option<ContactPoint>> = vec![None; na];
    let mut col: Vec<usize> = vec![0; na]; // column in `block` of an on-bridge axle
    let mut h = vec![[0.0f64; 4]; na];
    let mut kappa = vec![0.0; na];
    let mut road_v: Vec<RoadValue> = vec![[0.0; 3]; na];
    let mut active: Vec<usize> = Vec::with_capacity(na);
    let mut smat = vec![0.0; na * na];
    let mut small = vec![0.0; na * na];
    let mut svec = vec![0.0; na];
    let mut g = vec![0.0; na * na];
    let tyre_dof: Vec<Option<usize>> = vehicle
        .axles
        .iter()
        .map(|ax| match ax.contact {
            Contact::Tyre { dof, .. } => Some(dof),
            _ => None,
        })
        .collect();
    // iterative refinement, where the bridge's round-off would show (StaticSolver)
    let refine = match params.refine {
        Some(r) => r,
        // a bridge free to move as a rigid body has no static solution to measure it on
        None if mesh.rigid_body_mode().is_some() => false,
        None => crate::fe::statics::StaticSolver::new(mesh, sys)?.contraction > REFINE_ABOVE,
    };
    let mut y0 = vec![0.0; n + 1];
    let (mut dy, mut kx) = (vec![0.0; n + 1], vec![0.0; n]);
    let (mut dz0, mut zres, mut dz) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);

    let probes: Vec<Probe> = params
        .probes
        .iter()
        .map(|&x| {
            Probe::new(mesh, sys, x).ok_or_else(|| {
                VbiError::input(
                    "",
                    "run.probes",
                    format!(
                        "probe at {x} m is off the bridge ({} m to {} m)",
                        mesh.start(),
                        mesh.end()
                    ),
                )
            })
        })
        .collect::<Result<_>>()?;
    let n_snap = steps
        .checked_div(params.snapshot_every)
        .map_or(0, |k| k + 1);
    // envelope points: the nodes (values from the recovery) or points read through the
    // element interpolation (`Mesh::envelope_points`)
    let points = mesh.envelope_points(params.envelope_spacing);
    let grid: Vec<Probe> = if points.len() != mesh.nodes.len() {
        points
            .iter()
            .map(|&x| Probe::new(mesh, sys, x).expect("grid points lie on the mesh"))
            .collect()
    } else {
        Vec::new()
    };
    let mut field_w = vec![0.0; points.len()];
    let mut field_m = vec![0.0; points.len()];
    let mut res = RunResult::empty(params, vehicle, &points, steps, n_snap, t_exit);
    let mut node_moment = vec![0.0; mesh.nodes.len()];
    let mut node_shear = vec![0.0; mesh.nodes.len()];
    let mut recovery = Recovery::new(mesh, sys);
    let mut loads: Vec<PointLoad> = Vec::with_capacity(na);
    let node_w: Vec<usize> = sys
        .dofs
        .node_dofs
        .iter()
        .map(|d| d[0].unwrap_or(n))
        .collect();
    // the shear at every envelope point
    let mut field_v = vec![0.0; points.len()];

    let mut record = |step: usize,
                      t: f64,
                      xf: f64,
                      y: &[f64],
                      yd: &[f64],
                      ydd: &[f64],
                      z: &[f64],
                      zd: &[f64],
                      zdd: &[f64],
                      forces: &[f64],
                      loads: &[PointLoad],
                      res: &mut RunResult|
     -> Result<()> {
        res.times.push(t);
        res.x_front.push(xf);
        // nodal moments and shears from element equilibrium (recovery.rs)
        recovery.nodal(y, Some((yd, ydd)), loads, &mut node_moment, &mut node_shear);
        if params.histories {
            for (k, p) in probes.iter().enumerate() {
                let (w, m, v) = p.read_with(y, &node_moment, &node_shear);
                res.probe_deflection[k].push(w);
                res.probe_moment[k].push(m);
                res.probe_shear[k].push(v);
                res.probe_velocity[k].push(p.read(yd).0);
                res.probe_acceleration[k].push(p.read(ydd).0);
            }
            for (k, v) in z.iter().enumerate() {
                res.vehicle[k].push(*v);
                res.vehicle_velocity[k].push(zd[k]);
            }
            for (k, f) in forces.iter().enumerate() {
                res.contact_force[k].push(*f);
            }
        }
        for (k, a) in zdd.iter().enumerate() {
            res.vehicle_acceleration[k].push(*a);
        }
        if grid.is_empty() {
            for i in 0..node_w.len() {
                field_w[i] = y[node_w[i]];
                field_m[i] = node_moment[i];
            }
        } else {
            for (i, p) in grid.iter().enumerate() {
                let (w, m, _) = p.read_with(y, &node_moment, &node_shear);
                field_w[i] = w;
                field_m[i] = m;
            }
        }
        // nodal shear from element equilibrium (recovery.rs), like the moment
        if grid.is_empty() {
            field_v.copy_from_slice(&node_shear);
        } else {
            for (i, p) in grid.iter().enumerate() {
                field_v[i] = p.read_with(y, &node_moment, &node_shear).2;
            }
        }
        let snapshot = params.snapshot_every > 0 && step.is_multiple_of(params.snapshot_every);
        res.record_fields(t, &field_w, &field_m, &field_v, snapshot)
            .map_err(|i| {
                // name the first DOF that is no longer finite, bridge first, then the vehicle
                // (the recovered forces use ẏ and ÿ, which may overflow before y does)
                let bad = |u: &[f64]| u[..n].iter().position(|v| !v.is_finite());
                // a field can overflow from a state that is still finite: then the largest DOF
                let largest = || {
                    (0..n).max_by(|&a, &b| ydd[a].abs().total_cmp(&ydd[b].abs()))
                };
                let what = match bad(y).or_else(|| bad(ydd)).or_else(|| bad(yd)) {
                    Some(d) => crate::fe::assembly::describe_dof(mesh, sys, d),
                    None => res
                        .nonfinite_vehicle_dof(z)
                        .or_else(|| largest().and_then(|d| crate::fe::assembly::describe_dof(mesh, sys, d))),
                }
                .unwrap_or_else(|| format!("the field at x = {} m", res.nodes[i]));
                let hint = if nm.unconditionally_stable() {
                    "; check the inputs for extreme values".to_string()
                } else if nm.gamma < 0.5 {
                    format!(
                        "; Newmark gamma = {} < 0.5 amplifies every mode: use gamma = 0.5, beta = 0.25",
                        nm.gamma
                    )
                } else {
                    format!(
                        "; Newmark beta = {}, gamma = {} are only conditionally stable: use beta = 0.25, gamma = 0.5 or a smaller dt",
                        nm.beta, nm.gamma
                    )
                };
                VbiError::Numerical(format!(
                    "the state became non-finite at step {step} (t = {t:.6} s), first at {what}{hint}"
                ))
            })?;
        Ok(())
    };
    let mut forces = vec![0.0; na];
    for (a, ax) in vehicle.axles.iter().enumerate() {
        // at t = 0 the vehicle rests in static equilibrium, so each tyre carries its static load
        forces[a] = ax.static_load;
    }
    let (dir, x_end) = (params.direction, mesh.end());
    initial_acceleration(mesh, sys, vehicle, dir, &mut ydd)?;
    let xf0 = dir.position(x0, x_end, 0.0, 0.0);
    for (a, ax) in vehicle.axles.iter().enumerate() {
        let x = dir.position(x0, x_end, 0.0, ax.offset);
        if let Some(c) = ContactPoint::at(mesh, &sys.dofs, x) {
            loads.push(PointLoad {
                element: c.element,
                n: c.n,
                force: -forces[a],
            });
        }
    }
    record(
        0, 0.0, xf0, &y, &yd, &ydd, &z, &zd, &zdd, &forces, &loads, &mut res,
    )?;

    for step in 1..=steps {
        crate::progress::step(step);
        let t = step as f64 * params.dt;
        let u = params.travelled(t);
        // velocity and acceleration along +x (eqs. 3–4 differentiate along the deck)
        let (v, acc) = (params.velocity_x(t), params.acceleration_x());
        let xf = dir.position(x0, x_end, u, 0.0);
        nm.predict(&y[..n], &yd[..n], &ydd[..n], &mut yds[..n], &mut ydds[..n]);
        nm.predict(&z, &zd, &zdd, &mut zds, &mut zdds);
        // bridge right-hand side −(M ÿ* + C ẏ*)
        match c_over_m {
            Some(r) => {
                for i in 0..n {
                    tmp[i] = ydds[i] + r * yds[i];
                }
                sys.matvec(&sys.m, &tmp, &mut rb);
            }
            None => sys.matvec2(&sys.m, &ydds[..n], &sys.c, &yds[..n], &mut rb),
        }
        rb.iter_mut().for_each(|v| *v = -*v);
        // vehicle right-hand side −(M_v z̈* + C_v ż*)
        for i in 0..nv {
            let mut s = 0.0;
            for j in 0..nv {
                s += vehicle.mass[(i, j)] * zdds[j] + vehicle.damping[(i, j)] * zds[j];
            }
            rv[i] = -s;
        }
        active.clear();
        for (a, ax) in vehicle.axles.iter().enumerate() {
            let x = dir.position(x0, x_end, u, ax.offset);
            let cp = ContactPoint::at(mesh, &sys.dofs, x);
            on[a] = cp;
            road_v[a] = road.at(x - x0, deck);
            kappa[a] = 0.0;
            let Some(c) = cp else { continue };
            let [r, r1, r2] = road_v[a];
            let conv = if params.convective { v } else { 0.0 };
            // load on the bridge = −nₐ (Pₐ + extra); extra collects the known part of eqs. 2–4
            let extra = match ax.contact {
                Contact::Force => {
                    h[a] = [0.0; 4];
                    0.0
                }
                Contact::Rigid { mass } => {
                    // ẅ = nᵀÿ + 2v n'ᵀẏ + (v² n'' + a n')ᵀ y + v² r'' + a r'   (seed eq. 4)
                    let (cv, ca) = (conv, if params.convective { acc } else { 0.0 });
                    for k in 0..4 {
                        h[a][k] = mass
                            * (nm.a0 * c.n[k]
                                + 2.0 * cv * nm.a1 * c.dn[k]
                                + (cv * cv * c.ddn[k] + ca * c.dn[k]));
                    }
                    active.push(a);
                    mass * (c.dot(&c.n, &ydds)
                        + 2.0 * cv * c.dot(&c.dn, &yds)
                        + v * v * r2
                        + acc * r1)
                }
                Contact::Tyre {
                    dof,
                    stiffness: kt,
                    damping: ct,
                } => {
                    // tyre force kt (w − z_j) + ct (ẇ − ż_j), w = nᵀy + r (eq. 2),
                    // ẇ = nᵀẏ + v n'ᵀy + v r' (eq. 3; the seed's eq. 18 prints y for ẏ here)
                    for k in 0..4 {
                        h[a][k] = kt * c.n[k] + ct * (nm.a1 * c.n[k] + conv * c.dn[k]);
                    }
                    kappa[a] = kt + ct * nm.a1;
                    let q = kt * r + ct * (c.dot(&c.n, &yds) + v * r1);
                    rv[dof] += q;
                    active.push(a);
                    q - ct * zds[dof]
                }
            };
            let p = ax.static_load + extra;
            for k in 0..4 {
                if c.dofs[k] < n {
                    rb[c.dofs[k]] -= c.n[k] * p;
                }
            }
        }
        // Z0 = A_v⁻¹ r_v
        for i in 0..nv {
            z0[i] = (0..nv).map(|j| av_inv[(i, j)] * rv[j]).sum();
        }
        // one solve: [b | n_a for coupled axles]
        let m = active.len();
        block[..n].copy_from_slice(&rb);
        for (ci, &a) in active.iter().enumerate() {
            let c = on[a].as_ref().expect("active axles are on the bridge");
            let colv = &mut block[(ci + 1) * n..(ci + 2) * n];
            colv.iter_mut().for_each(|v| *v = 0.0);
            for k in 0..4 {
                if c.dofs[k] < n {
                    colv[c.dofs[k]] += c.n[k];
                }
            }
            col[a] = ci + 1;
        }
        factor.solve_in_place(&mut block[..n * (1 + m)], 1 + m);
        if m > 0 {
            // G_ab = h_aᵀ W_b, S = I + G − G diag(κ) F with F_bc = (A_v⁻¹)_{j_b j_c}
            for (i, &a) in active.iter().enumerate() {
                let ca = on[a].as_ref().expect("active axles are on the bridge");
                for (j, &b) in active.iter().enumerate() {
                    g[i * na + j] = dot_free(ca, &h[a], &block[col[b] * n..(col[b] + 1) * n]);
                }
            }
            for (i, _) in active.iter().enumerate() {
                for (l, &c) in active.iter().enumerate() {
                    let mut s = if i == l { 1.0 } else { 0.0 } + g[i * na + l];
                    if let Some(jc) = tyre_dof[c] {
                        for (j, &b) in active.iter().enumerate() {
                            if let Some(jb) = tyre_dof[b] {
                                s -= g[i * na + j] * kappa[b] * av_inv[(jb, jc)];
                            }
                        }
                    }
                    smat[i * na + l] = s;
                }
            }
        }
        let coupling = Coupling {
            n,
            na,
            active: &active,
            col: &col,
            on: &on,
            h: &h,
            kappa: &kappa,
            tyre_dof: &tyre_dof,
            av_inv: &av_inv,
            g: &g,
            smat: &smat,
            block: &block,
        };
        y0[..n].copy_from_slice(&block[..n]);
        if !coupling.solve(&y0, &z0, &mut small, &mut svec, &mut y, &mut z) {
            return Err(VbiError::Numerical(format!(
                "singular contact system at step {step} (t = {t:.6} s)"
            )));
        }
        if refine {
            // one step of iterative refinement on the coupled equations: their residual at
            // (y, z), the bridge's with K y in deformation form, solved with the same factor
            sys.effective_residual(mesh, nm.a0, nm.a1, &y[..n], &rb, &mut kx, &mut y0[..n]);
            for &b in &active {
                let cb = on[b].as_ref().expect("active axles are on the bridge");
                let coef = cb.dot(&h[b], &y) - tyre_dof[b].map_or(0.0, |jb| kappa[b] * z[jb]);
                for k in 0..4 {
                    if cb.dofs[k] < n {
                        y0[cb.dofs[k]] -= cb.n[k] * coef;
                    }
                }
            }
            for i in 0..nv {
                let s: f64 = (0..nv).map(|j| av[(i, j)] * z[j]).sum();
                dz0[i] = rv[i] - s;
            }
            for &c in &active {
                if let Some(jc) = tyre_dof[c] {
                    dz0[jc] += on[c].as_ref().expect("on the bridge").dot(&h[c], &y);
                }
            }
            for i in 0..nv {
                zres[i] = (0..nv).map(|j| av_inv[(i, j)] * dz0[j]).sum();
            }
            factor.solve_in_place(&mut y0[..n], 1);
            if !coupling.solve(&y0, &zres, &mut small, &mut svec, &mut dy, &mut dz) {
                return Err(VbiError::Numerical(format!(
                    "singular contact system at step {step} (t = {t:.6} s)"
                )));
            }
            for i in 0..n {
                y[i] += dy[i];
            }
            for i in 0..nv {
                z[i] += dz[i];
            }
        }
        nm.correct(&y[..n], &yds[..n], &ydds[..n], &mut yd[..n], &mut ydd[..n]);
        nm.correct(&z, &zds, &zdds, &mut zd, &mut zdd);
        // contact forces, compressive positive
        for (a, ax) in vehicle.axles.iter().enumerate() {
            let [r, r1, r2] = road_v[a];
            let conv = if params.convective { v } else { 0.0 };
            forces[a] = ax.static_load
                + match (ax.contact, on[a]) {
                    (Contact::Force, _) => 0.0,
                    (Contact::Rigid { mass }, Some(c)) => {
                        let ca = if params.convective { acc } else { 0.0 };
                        let wdd = c.dot(&c.n, &ydd)
                            + 2.0 * conv * c.dot(&c.dn, &yd)
                            + conv * conv * c.dot(&c.ddn, &y)
                            + ca * c.dot(&c.dn, &y)
                            + v * v * r2
                            + acc * r1;
                        mass * wdd
                    }
                    (Contact::Rigid { .. }, None) => 0.0,
                    (
                        Contact::Tyre {
                            dof,
                            stiffness,
                            damping,
                        },
                        Some(c),
                    ) => {
                        let w = c.dot(&c.n, &y) + r;
                        let wd = c.dot(&c.n, &yd) + conv * c.dot(&c.dn, &y) + v * r1;
                        stiffness * (w - z[dof]) + damping * (wd - zd[dof])
                    }
                    (
                        Contact::Tyre {
                            dof,
                            stiffness,
                            damping,
                        },
                        None,
                    ) => -stiffness * z[dof] - damping * zd[dof],
                };
            if forces[a] < 0.0 && res.contact_loss.is_none() {
                res.contact_loss = Some(ContactLoss {
                    axle: a,
                    t,
                    x: dir.position(x0, x_end, u, ax.offset),
                });
            }
        }
        if params.record_energy {
            sys.matvec(&sys.m, &yd[..n], &mut tmp);
            let kin: f64 = tmp.iter().zip(&yd[..n]).map(|(a, b)| a * b).sum();
            res.energy
                .push(0.5 * kin + 0.5 * sys.stiffness_form(mesh, &y[..n]));
        }
        loads.clear();
        for (a, c) in on.iter().enumerate() {
            if let Some(c) = c {
                loads.push(PointLoad {
                    element: c.element,
                    n: c.n,
                    force: -forces[a],
                });
            }
        }
        record(
            step, t, xf, &y, &yd, &ydd, &z, &zd, &zdd, &forces, &loads, &mut res,
        )?;
    }
    if params.record_energy {
        res.energy.insert(0, 0.0);
    }
    Ok(res)
}
