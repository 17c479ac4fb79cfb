//! Static solutions K x = f: consistent loads of point and distributed forces, and the solve.

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::conditioning::slenderness;
pub use crate::fe::conditioning::{
    conditioning_limit, estimated_contraction, is_shifted, preconditioner_shift, MAX_CONTRACTION,
    SHIFTED_ABOVE,
};
use crate::fe::deflation::Deflation;
use crate::fe::element::Element;
use crate::fe::factor::SpdFactor;
use crate::fe::pcg::{Operators, Pcg, PcgFailure};
use crate::model::mesh::Mesh;

/// Add a point force `p` (N, upward positive) at `x` through the Hermite shape functions.
/// Returns false (and adds nothing) when `x` is off the mesh.
pub fn add_point_load(mesh: &Mesh, sys: &BridgeSystem, x: f64, p: f64, f: &mut [f64]) -> bool {
    let Some(loc) = mesh.locate(x) else {
        return false;
    };
    let sh = Element::at(mesh, &loc).shape(loc.s);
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
        let fe = Element::of(mesh, e).uniform_load(q);
        for (k, d) in sys.dofs.element(e).iter().enumerate() {
            if let Some(i) = d {
                f[*i] += fe[k];
            }
        }
    }
    f
}

/// Refinement stops when a correction is below this fraction of the solution.
const REFINE_TOLERANCE: f64 = 1e-15;
/// Stationary refinement serves meshes whose first solve is at most this wrong (each
/// correction gains three digits or more, five reach 1e-15: about 3,200 elements over a span);
/// finer ones are solved by conjugate gradients (`pcg.rs`), which converge on them in a few
/// iterations where the stationary corrections would need dozens, or diverge past 1, and
/// refined from a nearby solution by deflated corrections (`deflation.rs`) where those work.
pub const STATIONARY_UP_TO: f64 = 1e-3;
/// Conjugate-gradient iterations a solve may take: a few per slow mode the factor gets wrong
/// (measured: 2 to 4 per solve at 10,000 elements over 100 m, about 20 at 100,000).
const MAX_PCG_ITERATIONS: usize = 200;

/// How a `StaticSolver` refines its first solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refinement {
    /// u += K̃⁻¹(f − K u), the residual in deformation form (`BridgeSystem::internal_force`)
    Stationary,
    /// conjugate gradients on the exact element-by-element K, preconditioned by the factor
    Pcg,
    /// u += B(f − K u), B the factor corrected on the slow directions it gets wrong
    /// (`deflation.rs`), stopping when the measured contraction times the correction is below
    /// the tolerance; conjugate gradients where it stalls
    Deflated,
    /// conjugate gradients on the exact element-by-element K, preconditioned by the factor of
    /// K + σM (`StaticSolver::shift`): past `SHIFTED_ABOVE` K's own factor is not positive
    /// definite, or wrong by far more than 1, on its slow modes
    Shifted,
}

/// Tries of the shifted factor (σ raised tenfold each time the factor or the conjugate
/// gradients find it indefinite; `conditioning::preconditioner_shift` is the first σ).
const SHIFT_TRIES: usize = 4;

/// The deflated correction serves meshes where it brings the first-solve error to at most
/// this (measured): each correction then gains four digits or more.
pub const DEFLATED_UP_TO: f64 = 1e-4;
/// The deflated first-solve error aimed at when choosing the block: from `DEFLATION_START`
/// directions per span, doubled until it is met (measured on the seed span at 10,000
/// elements, plain error 4.0e-2: 2 directions 4.5e-6, 4 7.2e-8, 8 2.3e-9, 18 2.2e-11).
const DEFLATION_AIM: f64 = 1e-8;
const DEFLATION_START: usize = 4;
/// At most this many deflation directions (each costs two products and an update over the
/// DOFs a correction).
const MAX_DEFLATION: usize = 64;
/// The error a deflated correction leaves is taken as this many times its measured
/// contraction times the correction (the measurement scatters with the load).
const CONTRACTION_MARGIN: f64 = 10.0;

/// K factorised once, with solves refined to the exact element equations.
///
/// A beam's stiffness matrix has a condition number of about 0.4 (L/h)⁴ (L a span, h an
/// element), so one Cholesky solve in double precision loses that many digits: 2e-6 at 1,000
/// elements on the seed's 100 m span, 9 % at 10,000 (measured; `validation/fine-meshes.md`).
/// The factor's round-off acts like a fixed perturbation of K, so each iteration of
/// stationary refinement, u += K̃⁻¹(f − K u) with K u from `BridgeSystem::internal_force`,
/// shrinks the error by that same factor (Higham 2002, §12.1); above `STATIONARY_UP_TO` the
/// solves are conjugate gradients with the factor as preconditioner and the exact residual
/// (`pcg.rs`), which converge beyond the point where the stationary iteration diverges.
/// `contraction` is measured on the bridge itself: the first-solve error of unit loads at the
/// span midpoints.
pub struct StaticSolver<'a> {
    mesh: &'a Mesh,
    sys: &'a BridgeSystem,
    factor: SpdFactor,
    r: Vec<f64>,
    kx: Vec<f64>,
    pcg: Pcg,
    d: Vec<f64>,
    deflation: Option<Deflation>,
    /// relative error of one unrefined solve, the factor refinement shrinks the error by
    pub contraction: f64,
    /// relative error of one deflated solve (`Refinement::Deflated`; 0 otherwise)
    pub deflated: f64,
    /// the refinement chosen from `contraction`
    pub refinement: Refinement,
    /// σ of the factor K + σM (0: K's own factor)
    pub shift: f64,
}

impl<'a> StaticSolver<'a> {
    pub fn new(mesh: &'a Mesh, sys: &'a BridgeSystem) -> Result<StaticSolver<'a>> {
        if let Some(mode) = mesh.rigid_body_mode() {
            return Err(VbiError::Numerical(format!(
                "static solve: the supports leave a rigid-body mode free: {mode}"
            )));
        }
        // the one refusal of fine meshes, monotone in the element count (`Mesh::too_fine`)
        if let Some(m) = mesh.too_fine() {
            return Err(VbiError::Numerical(m));
        }
        if is_shifted(mesh) {
            return Self::shifted(mesh, sys);
        }
        // a failure below that is named by its cause: a Timoshenko shear rigidity far too
        // small, else the factor's own explanation
        let shear = |other: VbiError| match mesh.shear_limited() {
            Some(m) => VbiError::Numerical(m),
            None => other,
        };
        let factor = SpdFactor::new(sys, &sys.k).map_err(|e| {
            shear(VbiError::Numerical(format!(
                "static solve: K is singular or indefinite {}",
                e.explain(mesh, sys)
            )))
        })?;
        let n = sys.size();
        let mut s = StaticSolver::with_factor(mesh, sys, factor, Refinement::Stationary, 0.0);
        let mut f = vec![0.0; n];
        for x in mesh.span_midpoints() {
            add_point_load(mesh, sys, x, -1.0, &mut f);
        }
        let mut plain = f.clone();
        s.factor.solve_in_place(&mut plain, 1);
        let mut refined = plain.clone();
        // the contraction is not known yet: refine as far as it goes, by conjugate gradients
        // when the stationary corrections stall or converge too slowly to be the cheaper
        s.contraction = 0.5;
        let stationary = s.refine_stationary(&f, &mut refined, REFINE_TOLERANCE);
        let measure = |refined: &[f64]| {
            let norm = max_abs(refined);
            if norm > 0.0 {
                plain
                    .iter()
                    .zip(refined)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
                    / norm
            } else {
                0.0
            }
        };
        s.contraction = measure(&refined);
        // a Timoshenko shear rigidity far too small stalls the stationary corrections at the
        // element's own round-off, which no iteration removes: refused as before CG existed
        if let (Err(e), Some(_)) = (&stationary, mesh.shear_limited()) {
            return Err(shear(VbiError::Numerical(e.to_string())));
        }
        if stationary.is_err() || s.contraction > STATIONARY_UP_TO {
            s.refinement = Refinement::Pcg;
            refined.copy_from_slice(&plain);
            s.refine_pcg(&f, &mut refined, REFINE_TOLERANCE)
                .map_err(shear)?;
            s.contraction = measure(&refined);
            s.choose_deflation(&f, &refined).map_err(shear)?;
        }
        // a measured contraction scatters with the rounding: it names a cause, it does not
        // decide whether a mesh runs
        if s.contraction > MAX_CONTRACTION {
            if let Some(m) = mesh.shear_limited() {
                return Err(VbiError::Numerical(m));
            }
        }
        Ok(s)
    }

    /// A solver on `factor` (of K + `shift` M) with its scratch, before its error is measured.
    fn with_factor(
        mesh: &'a Mesh,
        sys: &'a BridgeSystem,
        factor: SpdFactor,
        refinement: Refinement,
        shift: f64,
    ) -> StaticSolver<'a> {
        let n = sys.size();
        StaticSolver {
            mesh,
            sys,
            factor,
            r: vec![0.0; n],
            kx: vec![0.0; n],
            pcg: Pcg::new(n),
            d: vec![0.0; n],
            deflation: None,
            contraction: 0.0,
            deflated: 0.0,
            refinement,
            shift,
        }
    }

    /// The solver of a mesh past `SHIFTED_ABOVE`: the factor of K + σM (σ from
    /// `SHIFT_MARGIN`, raised tenfold while the factor or the conjugate gradients on the
    /// midspan probes find it indefinite) preconditions conjugate gradients on the exact K.
    /// `contraction` is the probes' first-solve error with that factor (about 1: the shift
    /// hides the slow modes, which the iterations recover).
    fn shifted(mesh: &'a Mesh, sys: &'a BridgeSystem) -> Result<StaticSolver<'a>> {
        let n = sys.size();
        let mut f = vec![0.0; n];
        for x in mesh.span_midpoints() {
            add_point_load(mesh, sys, x, -1.0, &mut f);
        }
        let mut sigma = preconditioner_shift(sys);
        let mut last = String::new();
        for _ in 0..SHIFT_TRIES {
            let vals = sys.combine(&[(1.0, &sys.k), (sigma, &sys.m)]);
            match SpdFactor::new(sys, &vals) {
                Err(e) => last = e.explain(mesh, sys),
                Ok(factor) => {
                    let mut s =
                        StaticSolver::with_factor(mesh, sys, factor, Refinement::Shifted, sigma);
                    let mut u = f.clone();
                    s.factor.solve_in_place(&mut u, 1);
                    let plain = u.clone();
                    match s.refine_pcg(&f, &mut u, REFINE_TOLERANCE) {
                        Ok(_) => {
                            s.contraction = relative_difference(&plain, &u);
                            return Ok(s);
                        }
                        Err(e) => last = e.to_string(),
                    }
                }
            }
            sigma *= 10.0;
        }
        Err(VbiError::Numerical(mesh.shear_limited().unwrap_or_else(
            || {
                format!(
                    "static solve: the shifted stiffness K + sigma M (sigma up to {:.3e} 1/s^2) \
                 does not precondition the solves of this mesh ({last}); {}",
                    sigma / 10.0,
                    conditioning_limit(mesh, MAX_CONTRACTION)
                )
            },
        )))
    }

    /// For many refinements from nearby solutions (the quasi-static instants): past
    /// `SHIFTED_ABOVE`, the shifted factor corrected on the slow modes its shift hides
    /// (`deflation.rs`; `Refinement::Deflated` when that brings its error to
    /// `DEFLATED_UP_TO`). Measured at 100,000 elements on the seed span: 64 directions, a
    /// first-solve error of 3.5e-8 against about 1, 0.071 s an instant against 0.143 s, for
    /// about 11 s of set-up. Other solvers are returned as they are.
    pub fn deflated_if_shifted(mut self) -> Result<StaticSolver<'a>> {
        if self.refinement != Refinement::Shifted {
            return Ok(self);
        }
        let (mesh, sys) = (self.mesh, self.sys);
        let mut f = vec![0.0; sys.size()];
        for x in mesh.span_midpoints() {
            add_point_load(mesh, sys, x, -1.0, &mut f);
        }
        let mut u = vec![0.0; f.len()];
        self.solve(&f, &mut u)?;
        self.choose_deflation(&f, &u)?;
        Ok(self)
    }

    /// Solve K u = f into `u`, refined until the correction is below 1e-15 of |u|.
    pub fn solve(&mut self, f: &[f64], u: &mut [f64]) -> Result<()> {
        u.copy_from_slice(f);
        self.factor.solve_in_place(u, 1);
        // a solve from scratch (influence lines, reactions: a few per bridge, loads of any
        // kind) by conjugate gradients; the deflated corrections serve refinements from a
        // nearby solution (`refine`, the quasi-static instants), where the load is a point load
        // like the probes its contraction was measured on
        if self.refinement == Refinement::Deflated {
            return self.refine_pcg(f, u, REFINE_TOLERANCE).map(|_| ());
        }
        self.refine(f, u, REFINE_TOLERANCE).map(|_| ())
    }

    /// The deflation directions in use (0 unless `Refinement::Deflated`).
    pub fn deflation_size(&self) -> usize {
        self.deflation.as_ref().map_or(0, Deflation::size)
    }

    /// `u` = K̃⁻¹`u`: one unrefined solve with the factor (what refinement starts from).
    pub fn first_solve(&mut self, u: &mut [f64]) {
        self.factor.solve_in_place(u, 1);
    }

    /// Refine `u` (a first solve, or a nearby solution as the starting guess) towards K u = f
    /// until a correction is below `tol` of |u|, by the bridge's `refinement`. Returns the
    /// number of corrections (or CG iterations) made.
    pub fn refine(&mut self, f: &[f64], u: &mut [f64], tol: f64) -> Result<usize> {
        match self.refinement {
            Refinement::Stationary => self.refine_stationary(f, u, tol),
            Refinement::Pcg | Refinement::Shifted => self.refine_pcg(f, u, tol),
            Refinement::Deflated => self.refine_deflated(f, u, tol),
        }
    }

    /// Build the deflated preconditioner (`deflation.rs`) and take it when its measured
    /// first-solve error (on `f`, whose refined solution is `exact`) is below `DEFLATED_UP_TO`.
    fn choose_deflation(&mut self, f: &[f64], exact: &[f64]) -> Result<()> {
        let (mesh, sys, n) = (self.mesh, self.sys, self.sys.size());
        // a second probe, off every symmetry: the midspan loads leave antisymmetric modes out
        let mut g = vec![0.0; n];
        add_point_load(mesh, sys, mesh.nodes[0] + 0.3 * mesh.length(), -1.0, &mut g);
        let mut g_exact = g.clone();
        self.factor.solve_in_place(&mut g_exact, 1);
        self.refine_pcg(&g, &mut g_exact, REFINE_TOLERANCE)?;
        let spans = mesh.support_positions().len().saturating_sub(1).max(1);
        let mut m = DEFLATION_START * spans;
        loop {
            // m point loads spread along the deck start the subspace iteration
            let (x0, len) = (mesh.nodes[0], mesh.length());
            let mut loads = vec![0.0; m * n];
            for (j, col) in loads.chunks_exact_mut(n).enumerate() {
                add_point_load(mesh, sys, x0 + len * (j as f64 + 0.5) / m as f64, 1.0, col);
            }
            let Some(mut defl) = Deflation::new(mesh, sys, &mut self.factor, loads) else {
                return Ok(());
            };
            let mut err = 0.0f64;
            for (load, sol) in [(f, exact), (&g[..], &g_exact[..])] {
                defl.apply(&mut self.factor, load, &mut self.d);
                err = err.max(relative_difference(&self.d, sol));
            }
            if err <= DEFLATION_AIM || 2 * m > MAX_DEFLATION {
                if err <= DEFLATED_UP_TO {
                    self.deflated = err;
                    self.deflation = Some(defl);
                    self.refinement = Refinement::Deflated;
                }
                return Ok(());
            }
            m *= 2;
        }
    }

    /// `refine` by deflated corrections (`Refinement::Deflated`): u += B(f − K u) until the
    /// error left, the contraction times the correction, is below `tol` |u|: after the first
    /// correction `CONTRACTION_MARGIN` × the measured contraction (one correction from a good
    /// guess), after more the larger of that and the ratio of the last two corrections; by
    /// conjugate gradients where they stall.
    fn refine_deflated(&mut self, f: &[f64], u: &mut [f64], tol: f64) -> Result<usize> {
        if f.iter().all(|&v| v == 0.0) {
            u.iter_mut().for_each(|v| *v = 0.0);
            return Ok(0);
        }
        let c = CONTRACTION_MARGIN * self.deflated.max(f64::EPSILON);
        let floor = stall_floor(self.mesh);
        let mut last = f64::INFINITY;
        for k in 0..MAX_ITERATIONS {
            self.sys.internal_force(self.mesh, u, &mut self.kx);
            for i in 0..u.len() {
                self.r[i] = f[i] - self.kx[i];
            }
            let defl = self.deflation.as_mut().expect("Deflated has its block");
            defl.apply(&mut self.factor, &self.r, &mut self.d);
            for (ui, di) in u.iter_mut().zip(&self.d) {
                *ui += di;
            }
            let (norm, step) = (max_abs(u), max_abs(&self.d));
            // the contraction on this load, once two corrections show it (a load unlike the
            // probes, e.g. a support's stiffness row, can contract far more slowly)
            let est = if k == 0 { c } else { c.max(step / last) };
            if est * step <= tol * norm || step <= 4.0 * f64::EPSILON * norm {
                return Ok(k + 1);
            }
            if k >= 1 && step > 0.5 * last {
                // at the residual's round-off floor the corrections stop shrinking: converged
                if step <= floor * norm {
                    return Ok(k + 1);
                }
                return self.refine_pcg(f, u, tol).map(|i| i + k + 1);
            }
            last = step;
        }
        self.refine_pcg(f, u, tol).map(|i| i + MAX_ITERATIONS)
    }

    /// `refine` by conjugate gradients on the exact K (`pcg.rs`) whatever `refinement` says;
    /// fails with the cause when they do not converge.
    pub fn refine_pcg(&mut self, f: &[f64], u: &mut [f64], tol: f64) -> Result<usize> {
        let (mesh, sys) = (self.mesh, self.sys);
        // K u in deformation form both for the residual and for the products: it keeps rigid
        // motions force-free to the last bit, where a product with the element matrices'
        // rounded entries (even summed exactly) is off by about ε (L/h)² on smooth u (2.4e-9
        // at 10,000 elements over 100 m, measured), so one PCG pass is the solve
        let mut fast = |x: &[f64], out: &mut [f64]| sys.internal_force(mesh, x, out);
        let kx = &mut self.kx;
        let mut exact = |x: &[f64], b: &[f64], out: &mut [f64]| {
            sys.internal_force(mesh, x, kx);
            for i in 0..out.len() {
                out[i] = b[i] - kx[i];
            }
        };
        let mut ops = Operators {
            exact: &mut exact,
            fast: &mut fast,
            eta: 0.0,
        };
        let out = self
            .pcg
            .solve(&mut ops, &mut self.factor, f, u, tol, MAX_PCG_ITERATIONS);
        out.map_err(|e| {
            let why = match e {
                PcgFailure::Indefinite => self.contraction.max(MAX_CONTRACTION),
                PcgFailure::NoConvergence { last } => last.max(MAX_CONTRACTION),
            };
            VbiError::Numerical(
                self.mesh
                    .shear_limited()
                    .unwrap_or_else(|| conditioning_limit(self.mesh, why)),
            )
        })
    }

    /// `refine` by stationary corrections whatever `refinement` says; fails when they stall
    /// above `stall_floor`.
    pub fn refine_stationary(&mut self, f: &[f64], u: &mut [f64], tol: f64) -> Result<usize> {
        // no load (e.g. the vehicle has left the bridge): the solution is exactly zero, and
        // a relative test could only be met once the corrections underflowed
        if f.iter().all(|&v| v == 0.0) {
            u.iter_mut().for_each(|v| *v = 0.0);
            return Ok(0);
        }
        let mut last = f64::INFINITY;
        for k in 0..MAX_ITERATIONS {
            self.sys.internal_force(self.mesh, u, &mut self.kx);
            for i in 0..u.len() {
                self.r[i] = f[i] - self.kx[i];
            }
            self.factor.solve_in_place(&mut self.r, 1);
            for i in 0..u.len() {
                u[i] += self.r[i];
            }
            let norm = max_abs(u);
            let step = max_abs(&self.r);
            if step <= tol * norm || step == 0.0 {
                return Ok(k + 1);
            }
            if k >= 2 && step > 0.9 * last {
                // stagnation at the round-off floor of the residual is convergence
                if step <= stall_floor(self.mesh) * norm {
                    return Ok(k + 1);
                }
                // named by its cause: a Timoshenko shear rigidity far too small, else h
                return Err(VbiError::Numerical(
                    self.mesh
                        .shear_limited()
                        .unwrap_or_else(|| conditioning_limit(self.mesh, step / last)),
                ));
            }
            last = step;
        }
        Ok(MAX_ITERATIONS)
    }
}

/// K⁻¹eⱼ for every free DOF j in turn, one refined solve each (`StaticSolver`), handed to
/// `each` padded with the zero slot of the constrained DOFs: the unit solutions that influence
/// lines (`quasi_static.rs`) and fe-modal's residual table are read from.
pub fn unit_solutions(
    mesh: &Mesh,
    sys: &BridgeSystem,
    mut each: impl FnMut(usize, &mut [f64]) -> Result<()>,
) -> Result<()> {
    let n = sys.size();
    let mut solver = StaticSolver::new(mesh, sys)?;
    let (mut f, mut u) = (vec![0.0; n], vec![0.0; n + 1]);
    for j in 0..n {
        f[j] = 1.0;
        solver.solve(&f, &mut u[..n])?;
        f[j] = 0.0;
        u[n] = 0.0;
        each(j, &mut u)?;
    }
    Ok(())
}

/// A refinement that stalls with its corrections below this fraction of |u| has converged:
/// the residual's own round-off, about ε (L/h)² with L the longest span and h the shortest
/// element (measured on unit loads of the 100 m seed span: 1.7e-12 at 200 elements, 2.8e-11
/// at 500, 3.8e-10 at 2,000, 6.5e-9 at 8,000; ε (L/h)² = 4.4e-12, 2.8e-11, 4.4e-10,
/// 7.1e-9), taken 10× over and never below 1e-11. A fixed 1e-11 once refused the seed span
/// in 500 elements; a stall above the floor (a Timoshenko shear rigidity far too small) is
/// still refused.
fn stall_floor(mesh: &Mesh) -> f64 {
    let r = slenderness(mesh);
    (10.0 * f64::EPSILON * r * r).max(1e-11)
}

/// Refinement gives up after this many corrections (at the accepted contraction 0.2, 1e-16
/// needs 23).
const MAX_ITERATIONS: usize = 40;

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// max |a − b| / max |b|.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let norm = max_abs(b);
    if norm == 0.0 {
        return 0.0;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / norm
}

/// Solve K x = f to round-off of the exact element equations (`StaticSolver`); fails with a
/// clear message when the supports leave a mechanism or the mesh is too fine.
pub fn solve(mesh: &Mesh, sys: &BridgeSystem, f: &[f64]) -> Result<Vec<f64>> {
    let mut s = StaticSolver::new(mesh, sys)?;
    let mut x = vec![0.0; f.len()];
    s.solve(f, &mut x)?;
    Ok(x)
}

/// Deflection at `x` from the nodal solution (Hermite interpolation).
pub fn deflection_at(mesh: &Mesh, sys: &BridgeSystem, u: &[f64], x: f64) -> Option<f64> {
    let loc = mesh.locate(x)?;
    let sh = Element::at(mesh, &loc).shape(loc.s);
    let ue = sys.dofs.gather(loc.element, u);
    Some(sh.n.iter().zip(ue).map(|(a, b)| a * b).sum())
}

/// Bending moment at `x` inside the element holding it (`Element::moment`).
pub fn moment_at(mesh: &Mesh, sys: &BridgeSystem, u: &[f64], x: f64) -> Option<f64> {
    let loc = mesh.locate(x)?;
    let ue = sys.dofs.gather(loc.element, u);
    Some(Element::at(mesh, &loc).moment(loc.s, &ue))
}
