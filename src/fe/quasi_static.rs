//! The quasi-static response of a crossing: the bridge under the static axle loads alone at
//! each instant, read at every node (deflection, and the moment from element equilibrium,
//! `recovery.rs`) and at extra points between nodes (`statics::deflection_at`, `moment_at`).
//!
//! The static response is linear in the load vector f = Σₐ Pₐ Nₐ (Hermite shape functions of
//! each axle's element), so with u⁽ʲ⁾ = K⁻¹ eⱼ for every free DOF j (one refined solve each,
//! `StaticSolver`), every quantity q is Σⱼ fⱼ q(u⁽ʲ⁾): its influence line (Maxwell–Betti). The
//! lines are computed once per bridge and evaluated along the axle paths, four DOFs per axle;
//! the recovered nodal moments add the axle's own share in its element exactly as
//! `Recovery::nodal` does. When the table (DOFs × quantities floats) is too big, or costs more
//! solves than the crossing has steps, each instant is a refined solve instead (the same
//! quantities, same order, to round-off).

use crate::error::Result;
use crate::fe::assembly::BridgeSystem;
use crate::fe::element::Element;
use crate::fe::reactions::StaticReactions;
use crate::fe::recovery::{PointLoad, Recovery};
use crate::fe::statics::{deflection_at, moment_at, unit_solutions, StaticSolver};
use crate::fe::support_rotations::StaticRotations;
use crate::model::mesh::Mesh;
use crate::model::run_params::RunParams;
use crate::model::traffic::Traffic;
use crate::results::static_extremes::StaticExtremes;

/// Largest influence table kept in memory: 2²² floats (32 MiB), about 1,000 elements.
pub const MAX_TABLE_FLOATS: usize = 1 << 22;

/// The influence lines of a bridge: row j holds every quantity for a unit load on DOF j:
/// node deflections, node moments, then (deflection, moment) at each extra point.
#[derive(Debug, Clone)]
pub struct InfluenceLines {
    points: Vec<f64>,
    width: usize,
    table: Vec<f64>,
}

/// Quantities per unit solution: nodes × 2 + points × 2.
fn width(mesh: &Mesh, points: &[f64]) -> usize {
    2 * mesh.nodes.len() + 2 * points.len()
}

/// Whether the table for `points` fits in `max_floats`.
pub fn fits(mesh: &Mesh, sys: &BridgeSystem, points: &[f64], max_floats: usize) -> bool {
    sys.size().saturating_mul(width(mesh, points)) <= max_floats
}

/// The quantities of one static solution `u` (padded with a zero slot) into `out`; `moment`
/// and `shear` are node-sized scratch.
#[allow(clippy::too_many_arguments)]
fn read(
    mesh: &Mesh,
    sys: &BridgeSystem,
    recovery: &mut Recovery,
    points: &[f64],
    u: &[f64],
    loads: &[PointLoad],
    scratch: (&mut [f64], &mut [f64]),
    out: &mut [f64],
) {
    let (moment, shear) = scratch;
    let nn = mesh.nodes.len();
    recovery.nodal(u, None, loads, moment, shear);
    for (o, d) in out[..nn].iter_mut().zip(&sys.dofs.node_dofs) {
        *o = d[0].map_or(0.0, |i| u[i]);
    }
    out[nn..2 * nn].copy_from_slice(moment);
    for (k, &x) in points.iter().enumerate() {
        out[2 * nn + 2 * k] = deflection_at(mesh, sys, u, x).unwrap_or(0.0);
        out[2 * nn + 2 * k + 1] = moment_at(mesh, sys, u, x).unwrap_or(0.0);
    }
}

impl InfluenceLines {
    /// One refined static solve per free DOF. Fails as `StaticSolver::new` does (a mechanism,
    /// a mesh too fine for double precision).
    pub fn new(mesh: &Mesh, sys: &BridgeSystem, points: &[f64]) -> Result<InfluenceLines> {
        let (n, nn, w) = (sys.size(), mesh.nodes.len(), width(mesh, points));
        let mut recovery = Recovery::new(mesh, sys);
        let (mut moment, mut shear) = (vec![0.0; nn], vec![0.0; nn]);
        let mut table = vec![0.0; n * w];
        unit_solutions(mesh, sys, |j, u| {
            let row = &mut table[j * w..(j + 1) * w];
            let scratch = (&mut moment[..], &mut shear[..]);
            read(mesh, sys, &mut recovery, points, u, &[], scratch, row);
            Ok(())
        })?;
        Ok(InfluenceLines {
            points: points.to_vec(),
            width: w,
            table,
        })
    }

    pub fn points(&self) -> &[f64] {
        &self.points
    }
}

/// The quasi-static quantities of a crossing instant by instant, by influence lines or by a
/// refined solve per instant.
pub struct QuasiStatic<'a> {
    mesh: &'a Mesh,
    sys: &'a BridgeSystem,
    traffic: &'a Traffic,
    params: &'a RunParams,
    points: Vec<f64>,
    lines: Lines<'a>,
    loads: Vec<PointLoad>,
    /// the quantities of the last instant
    pub values: Vec<f64>,
    /// the reactions' influence lines (`fe/reactions.rs`)
    supports: StaticReactions,
    /// the reacting supports' reactions of the last instant, N, upward positive
    pub reactions: Vec<f64>,
    /// the deck's rotations' influence lines at those supports (`fe/support_rotations.rs`)
    rotation_lines: StaticRotations,
    /// the deck's rotations there at the last instant, rad
    pub rotations: Vec<f64>,
}

enum Lines<'a> {
    Table(std::borrow::Cow<'a, InfluenceLines>),
    Solve(Box<PerStep<'a>>),
}

/// A per-instant solve stops when its correction is below this fraction of |u|: the paths are
/// one to 1e-12 of each quantity's largest value (`tests/quasi_static_lines.rs`), finer than the
/// ten significant digits the CSVs print; the error left is about a contraction times it.
pub const PER_STEP_TOLERANCE: f64 = 1e-12;

/// The fallback: the last four instants' solutions, extrapolated by the cubic through them,
/// start the solve of the next. The loads move by v dt and a point load's static solution is
/// a cubic in its position within an element and over any stretch it crosses no node of the
/// quantity's own (Green's function of EI w'''' = δ; the Hermite nodal values are exact), so
/// the guess is wrong only near the loads, where the preconditioner is good: a linear guess
/// leaves a smooth error of order (v dt / L)² that the slow modes must remove.
struct PerStep<'a> {
    solver: StaticSolver<'a>,
    recovery: Recovery,
    f: Vec<f64>,
    u: Vec<f64>,
    /// the solutions of the three instants before `u`'s, latest first
    before: [Vec<f64>; 3],
    /// corrections (or CG iterations) made, over every instant
    corrections: usize,
    moment: Vec<f64>,
    shear: Vec<f64>,
}

impl<'a> QuasiStatic<'a> {
    /// Read at the nodes and at `points`, with the given lines (`None`: a solve per instant).
    pub fn new(
        mesh: &'a Mesh,
        sys: &'a BridgeSystem,
        traffic: &'a Traffic,
        params: &'a RunParams,
        points: &[f64],
        lines: Option<std::borrow::Cow<'a, InfluenceLines>>,
    ) -> Result<QuasiStatic<'a>> {
        let (n, nn) = (sys.size(), mesh.nodes.len());
        let lines = match lines {
            Some(l) => {
                debug_assert_eq!(l.points, points);
                Lines::Table(l)
            }
            None => Lines::Solve(Box::new(PerStep {
                solver: StaticSolver::new(mesh, sys)?.deflated_if_shifted()?,
                recovery: Recovery::new(mesh, sys),
                f: vec![0.0; n],
                u: vec![0.0; n + 1],
                before: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
                corrections: 0,
                moment: vec![0.0; nn],
                shear: vec![0.0; nn],
            })),
        };
        let supports = StaticReactions::new(mesh, sys)?;
        let rotation_lines = StaticRotations::new(mesh, sys)?;
        Ok(QuasiStatic {
            rotations: vec![0.0; rotation_lines.lines.len()],
            rotation_lines,
            reactions: vec![0.0; supports.nodes.len()],
            supports,
            mesh,
            sys,
            traffic,
            params,
            points: points.to_vec(),
            lines,
            loads: Vec::with_capacity(traffic.system.axles.len()),
            values: vec![0.0; width(mesh, points)],
        })
    }

    /// Influence lines when they fit in `max_floats` and cost fewer solves than `steps`.
    pub fn choose(
        mesh: &'a Mesh,
        sys: &'a BridgeSystem,
        traffic: &'a Traffic,
        params: &'a RunParams,
        points: &[f64],
        steps: usize,
        max_floats: usize,
    ) -> Result<QuasiStatic<'a>> {
        let lines = if fits(mesh, sys, points, max_floats) && sys.size() <= steps {
            Some(std::borrow::Cow::Owned(InfluenceLines::new(
                mesh, sys, points,
            )?))
        } else {
            None
        };
        QuasiStatic::new(mesh, sys, traffic, params, points, lines)
    }

    /// The quantities at time t into `values`: node deflections, node moments, then
    /// (deflection, moment) at each point. Allocates nothing.
    pub fn at(&mut self, t: f64) -> Result<&[f64]> {
        let (mesh, sys, p) = (self.mesh, self.sys, self.params);
        self.loads.clear();
        for (a, ax) in self.traffic.system.axles.iter().enumerate() {
            let x = self.traffic.axle_x(p, mesh, t, a);
            if let Some(loc) = mesh.locate(x) {
                self.loads.push(PointLoad {
                    element: loc.element,
                    n: Element::at(mesh, &loc).shape(loc.s).n,
                    force: -ax.static_load,
                });
            }
        }
        self.supports.at(sys, &self.loads, &mut self.reactions);
        self.rotation_lines
            .at(sys, &self.loads, &mut self.rotations);
        match &mut self.lines {
            Lines::Table(l) => {
                evaluate(mesh, sys, l, &self.loads, &mut self.values);
            }
            Lines::Solve(s) => {
                s.f.iter_mut().for_each(|v| *v = 0.0);
                for l in &self.loads {
                    for (k, d) in sys.dofs.element(l.element).iter().enumerate() {
                        if let Some(i) = d {
                            s.f[*i] += l.force * l.n[k];
                        }
                    }
                }
                let n = sys.size();
                let [b1, b2, b3] = &mut s.before;
                for i in 0..n {
                    // the cubic through the last four instants, one step on
                    let guess = 4.0 * s.u[i] - 6.0 * b1[i] + 4.0 * b2[i] - b3[i];
                    b3[i] = b2[i];
                    b2[i] = b1[i];
                    b1[i] = s.u[i];
                    s.u[i] = guess;
                }
                s.corrections += s.solver.refine(&s.f, &mut s.u[..n], PER_STEP_TOLERANCE)?;
                let scratch = (&mut s.moment[..], &mut s.shear[..]);
                let (rec, pts) = (&mut s.recovery, &self.points);
                read(
                    mesh,
                    sys,
                    rec,
                    pts,
                    &s.u,
                    &self.loads,
                    scratch,
                    &mut self.values,
                );
            }
        }
        Ok(&self.values)
    }

    /// The corrections (or CG iterations) the per-instant solves made so far; 0 on lines.
    pub fn corrections(&self) -> usize {
        match &self.lines {
            Lines::Table(_) => 0,
            Lines::Solve(s) => s.corrections,
        }
    }

    /// Whether the instants are read from influence lines.
    pub fn uses_lines(&self) -> bool {
        matches!(self.lines, Lines::Table(_))
    }
}

/// Σ over the loads' DOFs of force · N · row, plus each load's share in its element's end
/// moments (`Recovery::nodal`: f = Kₑuₑ − N P, M(x₀) = wₗ f_θ₀, M(x₁) = −wᵣ f_θ₁).
fn evaluate(
    mesh: &Mesh,
    sys: &BridgeSystem,
    l: &InfluenceLines,
    loads: &[PointLoad],
    out: &mut [f64],
) {
    out.iter_mut().for_each(|v| *v = 0.0);
    let w = l.width;
    for load in loads {
        for (k, d) in sys.dofs.element(load.element).iter().enumerate() {
            let Some(j) = d else { continue };
            let c = load.force * load.n[k];
            for (o, r) in out.iter_mut().zip(&l.table[j * w..(j + 1) * w]) {
                *o += c * r;
            }
        }
    }
    let (nn, ne) = (mesh.nodes.len(), mesh.element_count());
    for load in loads {
        let e = load.element;
        let wl = if e == 0 { 1.0 } else { 0.5 };
        let wr = if e == ne - 1 { 1.0 } else { 0.5 };
        out[nn + e] -= wl * load.n[1] * load.force;
        out[nn + e + 1] += wr * load.n[3] * load.force;
    }
}

/// The envelope points between nodes (spans of few elements), where the maxima are also read.
pub fn inner_points(mesh: &Mesh) -> Vec<f64> {
    mesh.envelope_points(None)
        .into_iter()
        .filter(|x| !mesh.nodes.contains(x))
        .collect()
}

/// max |y| and max |M| over the nodes and the inner points at each step 0..=`steps`.
pub fn maxima(qs: &mut QuasiStatic<'_>, steps: usize) -> Result<(f64, f64)> {
    extremes(qs, steps).map(|e| e.maxima())
}

/// `maxima`, and each reacting support's largest and smallest reaction and deck rotation over
/// the steps.
pub fn extremes(qs: &mut QuasiStatic<'_>, steps: usize) -> Result<StaticExtremes> {
    let (nn, dt) = (qs.mesh.nodes.len(), qs.params.dt);
    let (mut ym, mut mm) = (0.0f64, 0.0f64);
    let mut reactions = vec![(f64::NEG_INFINITY, f64::INFINITY); qs.reactions.len()];
    let mut rotations = vec![(f64::NEG_INFINITY, f64::INFINITY); qs.rotations.len()];
    for k in 0..=steps {
        let v = qs.at(k as f64 * dt)?;
        ym = v[..nn].iter().fold(ym, |a, x| a.max(x.abs()));
        mm = v[nn..2 * nn].iter().fold(mm, |a, x| a.max(x.abs()));
        for pair in v[2 * nn..].chunks_exact(2) {
            ym = ym.max(pair[0].abs());
            mm = mm.max(pair[1].abs());
        }
        for (r, &x) in reactions.iter_mut().zip(&qs.reactions) {
            *r = (r.0.max(x), r.1.min(x));
        }
        for (r, &x) in rotations.iter_mut().zip(&qs.rotations) {
            *r = (r.0.max(x), r.1.min(x));
        }
    }
    Ok(StaticExtremes {
        y: ym,
        m: mm,
        reactions,
        rotations,
    })
}

/// The quasi-static maxima of a crossing: max |y| and max |M| over the nodes, the inner
/// envelope points and the axle positions of every time step, with only the static axle loads
/// (the denominators of the dynamic amplification factors DAF = dynamic / static).
pub fn crossing_maxima(
    mesh: &Mesh,
    sys: &BridgeSystem,
    vehicle: &crate::model::vehicle::VehicleSystem,
    params: &RunParams,
) -> Result<(f64, f64)> {
    let traffic = Traffic::single(vehicle, params.direction);
    traffic_maxima(mesh, sys, &traffic, params)
}

/// `crossing_maxima` for several vehicles, each placed by its own entry time and direction
/// (with one vehicle entering at 0 the same instants and positions).
pub fn traffic_maxima(
    mesh: &Mesh,
    sys: &BridgeSystem,
    traffic: &Traffic,
    params: &RunParams,
) -> Result<(f64, f64)> {
    traffic_extremes(mesh, sys, traffic, params).map(|e| e.maxima())
}

/// `traffic_maxima` and the supports' static reactions' extremes.
pub fn traffic_extremes(
    mesh: &Mesh,
    sys: &BridgeSystem,
    traffic: &Traffic,
    params: &RunParams,
) -> Result<StaticExtremes> {
    let steps = params.steps(traffic.exit_time(params, mesh.length())?);
    let points = inner_points(mesh);
    let mut qs = QuasiStatic::choose(mesh, sys, traffic, params, &points, steps, MAX_TABLE_FLOATS)?;
    extremes(&mut qs, steps)
}
