//! Before a run: estimates of its steps, memory, output size and time, checked against limits,
//! so that a slip (a speed of 1e-6 km/h, `after_exit = 1e16`, 100000 modes) is refused with the
//! numbers and the parameter that lifts the limit (`allow_large`) instead of exhausting the
//! machine.
//!
//! The estimates are rough (within a factor of about two); the time assumes about 1e9
//! floating-point operations per second, calibrated on the FE loop.

use crate::error::{msg, Param, Result, VbiError};
use crate::model::scenario::{Method, Scenario};

const GIB: f64 = (1u64 << 30) as f64;
const MIB: f64 = (1u64 << 20) as f64;

/// Above these a run is refused unless `allow_large`.
pub const MAX_MEMORY: f64 = 4.0 * GIB;
pub const MAX_OUTPUT: f64 = 2.0 * GIB;
pub const MAX_SECONDS: f64 = 3600.0;
/// Above these a run gets a warning.
pub const WARN_MEMORY: f64 = 512.0 * MIB;
pub const WARN_OUTPUT: f64 = 256.0 * MIB;
pub const WARN_SECONDS: f64 = 60.0;

/// How a deck-acceleration cut-off weighs in the estimate (refusals name it).
const ACCEL_HINT: &str = "a deck-acceleration cut-off keeps the acceleration at every node over every step; run.acceleration_cutoff_hz = \"none\" does without";

/// Floating-point operations per second assumed for the time estimate.
const FLOPS: f64 = 1e9;
/// Bytes per free DOF of the FE bridge: sparse M, K, C, the factor and the state vectors.
const BYTES_PER_DOF: f64 = 1000.0;
/// Bytes of one CSV cell as vbi formats it (`-1.234567890e-3,`).
const CELL_BYTES: f64 = 17.0;

/// What a run will take.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// time steps, summed over the run's crossings
    pub steps: f64,
    /// peak memory, bytes
    pub memory: f64,
    /// bytes written
    pub output: f64,
    /// wall-clock seconds
    pub seconds: f64,
}

impl Estimate {
    /// Two parts run one after the other: steps, output and time add, memory is the larger.
    pub fn then(self, o: Estimate) -> Estimate {
        Estimate {
            steps: self.steps + o.steps,
            memory: self.memory.max(o.memory),
            output: self.output + o.output,
            seconds: self.seconds + o.seconds,
        }
    }

    /// "5.2e4 steps, 120 MiB of memory, 80 MiB of output, about 3 s" (no steps named for work
    /// without a time loop, e.g. `vbi modes`).
    pub fn describe(&self) -> String {
        let steps = if self.steps == 0.0 {
            String::new()
        } else {
            format!("{:.2e} time steps, ", self.steps)
        };
        format!(
            "{steps}{} of memory, {} of output, about {}",
            bytes(self.memory),
            bytes(self.output),
            duration(self.seconds)
        )
    }

    /// What would make the run smaller: for work without time steps (an eigen-solve) only the
    /// modes and the mesh count.
    fn remedy(&self) -> String {
        if self.steps == 0.0 {
            "ask for fewer modes or use fewer elements".to_string()
        } else {
            format!("use a larger time step, a higher speed, a shorter after_exit or fewer elements or modes ({ACCEL_HINT})")
        }
    }

    /// `Ok(Some(warning))` above the warning limits, an error above the refusal limits unless
    /// `allow_large` (and, even then, when the memory exceeds the machine's); `what` names the
    /// run in the messages.
    pub fn check(&self, what: &str, allow_large: bool) -> Result<Option<String>> {
        let over: Vec<&str> = [
            (self.memory > MAX_MEMORY, "memory"),
            (self.output > MAX_OUTPUT, "output"),
            (self.seconds > MAX_SECONDS, "time"),
        ]
        .iter()
        .filter(|(o, _)| *o || !self.is_finite())
        .map(|(_, n)| *n)
        .collect();
        let limits = format!(
            "limits {} of memory, {} of output, {}",
            bytes(MAX_MEMORY),
            bytes(MAX_OUTPUT),
            duration(MAX_SECONDS)
        );
        if let Some(total) = physical_memory() {
            if self.memory > total || !self.memory.is_finite() {
                return Err(VbiError::too_large(format!(
                    "{what} needs an estimated {}, more than this machine's {} of memory: {}",
                    self.describe(),
                    bytes(total),
                    self.remedy()
                )));
            }
        }
        if !over.is_empty() && !allow_large {
            return Err(VbiError::too_large(msg![
                format!(
                    "{what} needs an estimated {} (over the {} limit; {limits}): pass ",
                    self.describe(),
                    over.join(" and ")
                ),
                Param::AllowLarge.on(),
                format!(" to run it anyway, or {}", self.remedy())
            ]));
        }
        let warn =
            self.memory > WARN_MEMORY || self.output > WARN_OUTPUT || self.seconds > WARN_SECONDS;
        Ok(warn.then(|| format!("{what} is large: an estimated {}", self.describe())))
    }

    fn is_finite(&self) -> bool {
        self.steps.is_finite()
            && self.memory.is_finite()
            && self.output.is_finite()
            && self.seconds.is_finite()
    }
}

/// Total memory of this machine from /proc/meminfo (Linux), bytes.
fn physical_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

fn bytes(b: f64) -> String {
    if !b.is_finite() {
        return "unbounded".into();
    }
    match b {
        b if b >= 1024.0 * GIB => format!("{:.3e} GiB", b / GIB),
        b if b >= GIB => format!("{:.1} GiB", b / GIB),
        b if b >= MIB => format!("{:.0} MiB", b / MIB),
        b => format!("{:.0} kiB", (b / 1024.0).max(1.0)),
    }
}

fn duration(s: f64) -> String {
    if !s.is_finite() {
        return "forever".into();
    }
    match s {
        s if s >= 86400.0 * 365.0 => format!("{:.1e} years", s / (86400.0 * 365.0)),
        s if s >= 86400.0 => format!("{:.1} days", s / 86400.0),
        s if s >= 3600.0 => format!("{:.1} h", s / 3600.0),
        s if s >= 60.0 => format!("{:.0} min", s / 60.0),
        s => format!("{:.0} s", s.max(1.0)),
    }
}

/// The sizes of a crossing that do not depend on the method.
struct Shape {
    /// time steps (f64: a slip can ask for more than usize holds)
    steps: f64,
    /// seconds simulated
    duration: f64,
    /// the bridge's columns recorded per step, and those written to history.csv
    recorded: f64,
    written: f64,
    nodes: f64,
    axles: f64,
    /// the axles on the deck, averaged over the run's time (and the mean of their cube)
    on_deck: f64,
    on_deck_cubed: f64,
    /// per step, averaged over the run: the vehicles carried (those in their windows,
    /// `Traffic::windows`), their DOFs, Σ n_k² of their blocks and their axles
    carried: f64,
    carried_dofs: f64,
    carried_dofs2: f64,
    carried_axles: f64,
    /// the vehicles' kept values over their windows (z, ż, z̈ per DOF, a force per axle),
    /// summed over the run
    vehicle_values: f64,
    /// Σ n_k² over every vehicle (their blocks live for the whole run)
    dofs2: f64,
    vehicles: f64,
}

fn shape(sc: &Scenario) -> Result<Shape> {
    let p = &sc.params;
    let traffic = sc.traffic();
    let veh = &traffic.system;
    let mesh = &sc.bridge.mesh;
    let duration = traffic.end_time(p, mesh.length())? + p.after_exit;
    let steps = p.steps(duration) as f64;
    let np = p.probes.len() as f64;
    // each vehicle's window; a step count too large for usize has no windows to count
    let windows = if steps < 1e12 {
        traffic.run_windows(p, mesh.length())?.1
    } else {
        vec![(0, usize::MAX - 1); traffic.blocks.len()]
    };
    let (mut carried, mut dofs, mut dofs2, mut axles, mut values, mut all2) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, (b, w)) in traffic.blocks.iter().zip(&windows).enumerate() {
        let span = (w.1 as f64 - w.0 as f64 + 1.0).min(steps + 1.0);
        let (n, na) = (b.dofs() as f64, traffic.axle_range(k).len() as f64);
        carried += span;
        dofs += span * n;
        dofs2 += span * n * n;
        axles += span * na;
        values += span * (3.0 * n + na);
        all2 += n * n;
    }
    let per_step = |x: f64| x / (steps + 1.0);
    // the axles on the deck at a few hundred instants of the run
    let samples = 256;
    let (lo, hi) = (mesh.start(), mesh.end());
    let (mut on, mut on3) = (0.0, 0.0);
    for i in 0..samples {
        let t = duration * (i as f64 + 0.5) / samples as f64;
        let m = (0..veh.axles.len())
            .filter(|&a| (lo..=hi).contains(&traffic.axle_x(p, mesh, t, a)))
            .count() as f64;
        on += m / samples as f64;
        on3 += m * m * m / samples as f64;
    }
    Ok(Shape {
        steps,
        duration,
        on_deck: on,
        on_deck_cubed: on3,
        carried: per_step(carried),
        carried_dofs: per_step(dofs),
        carried_dofs2: per_step(dofs2),
        carried_axles: per_step(axles),
        vehicle_values: values,
        dofs2: all2,
        vehicles: traffic.placements.len() as f64,
        // times, x_front, 5 per probe, the two per-step maxima
        recorded: 4.0 + 5.0 * np,
        written: 2.0 + 5.0 * np,
        nodes: mesh.nodes.len() as f64,
        axles: veh.axles.len() as f64,
    })
}

/// One crossing by `method`; `histories`: history.csv is written (simulate), not only kept.
pub fn crossing(sc: &Scenario, method: Method, histories: bool) -> Result<Estimate> {
    let s = shape(sc)?;
    let record = (s.steps + 1.0) * s.recorded * 8.0 + s.vehicle_values * 8.0;
    let output = if histories {
        // history.csv, and the vehicles' columns over their windows (vehicle_<k>.csv)
        (s.steps + 1.0) * s.written * CELL_BYTES
            + (s.vehicle_values + s.carried * (s.steps + 1.0)) * CELL_BYTES
            + s.nodes * 5.0 * CELL_BYTES
    } else {
        0.0
    };
    let snapshots = match sc.params.snapshot_every {
        0 => 0.0,
        k => s.steps / k as f64 * s.nodes * 16.0,
    };
    let (model, ops) = match method {
        Method::Fe => {
            let dofs = 2.0 * s.nodes;
            (
                dofs * BYTES_PER_DOF + vehicle_matrices(&s),
                s.steps * (dofs * (1.0 + s.on_deck) * 15.0 + vehicle_step_ops(&s)),
            )
        }
        Method::FeModal { modes, .. } => {
            let dofs = 2.0 * s.nodes;
            // the modes: a guess of 20 for a cut-off; the eigen-solve as `eigen` (a beam's band: 3)
            let n = match modes {
                crate::model::scenario::ModeSelection::Count(c) => c as f64,
                crate::model::scenario::ModeSelection::UpToHz(_) => 20f64.min(dofs),
            };
            let refined = crate::fe::conditioning::is_shifted(&sc.bridge.mesh);
            let basis = eigen(dofs as usize, n as usize, 3, refined);
            (
                (dofs * n * 8.0 + s.nodes * n * 24.0).max(basis.memory),
                basis.seconds * FLOPS
                    + s.steps
                        * (n * (s.carried_axles * 8.0 + s.nodes * 8.0 + n * 2.0)
                            + s.nodes * 12.0
                            + vehicle_step_ops(&s)),
            )
        }
        Method::Modal { modes } => {
            let mut n = modes as f64;
            // the explicit integrator's steps are bounded by the highest mode's period
            let b = sc.bridge.mesh.sections.first();
            let mut omega_max = b.map_or(0.0, |b| {
                let beta = n * std::f64::consts::PI / sc.bridge.mesh.length();
                (b.ei / b.mass).sqrt() * beta * beta
            });
            // a Timoshenko span adds the upper branch: twice the modes, up to its highest ω
            if let Some(&crate::model::mesh::Section {
                ei,
                mass,
                beam: crate::model::mesh::Beam::Timoshenko { kga, i_over_a },
                ..
            }) = b
            {
                let beam = crate::reference::timoshenko::SimplySupported {
                    length: sc.bridge.mesh.length(),
                    ei,
                    kga,
                    mass,
                    rotary: mass * i_over_a,
                };
                omega_max = omega_max.max(beam.omega2_shear(modes).sqrt());
                n *= 2.0;
            }
            let substeps = s.steps.max(s.duration * omega_max / 3.0);
            (
                3.0 * n * n * 8.0 + n * s.nodes * 8.0,
                substeps * 7.0 * (n * n * n / 6.0 + n * n * (1.0 + s.axles))
                    + s.steps * s.nodes * n * 4.0,
            )
        }
    };
    Ok(Estimate {
        steps: s.steps,
        memory: model + record + snapshots + output * HISTORY_COPIES + traffic_bytes(&s),
        output,
        seconds: ops / FLOPS + output * 5e-9 + s.steps * s.carried * POST_PER_VEHICLE_STEP,
    })
}

/// Copies of history.csv's text held while it is written (cells, lines, the file's bytes).
const HISTORY_COPIES: f64 = 3.0;
/// Per vehicle and step of its window, the passes after the stepping (the comfort filters,
/// the quasi-static maxima, the files): measured 3.6 µs a half-car-step over 300 half-cars
/// 0.1 s apart on a 20 m span (1.5e5 half-car-steps, 0.55 s beyond the stepping).
const POST_PER_VEHICLE_STEP: f64 = 4e-6;
/// Per axle carried and step, the stepper's contact terms (measured 3.5 µs with 10 half-cars
/// in the stacked solve; a carried axle's share of a stream step is about 1 µs).
const CONTACT_OPS: f64 = 1500.0;

/// Bytes of the vehicles' blocks: mass, damping, stiffness, A_v and its inverse, and their
/// copies for a unilateral contact, per vehicle (never stacked).
fn vehicle_matrices(s: &Shape) -> f64 {
    8.0 * s.dofs2 * 8.0 + s.vehicles * 600.0
}

/// Bytes per vehicle beyond the recorder's columns: the per-DOF and per-axle state, names
/// and windows (the recorded values are in `Shape::vehicle_values`).
fn traffic_bytes(s: &Shape) -> f64 {
    s.vehicles * 2000.0
}

/// One step's work on the vehicles it carries (in their windows), in flop-equivalents: the
/// block products M_v z̈*, C_v ż*, A_v⁻¹ r_v (2 flops an entry each), each carried axle's
/// contact terms, and the contact system of the axles on the deck (m³ and m · n_v).
fn vehicle_step_ops(s: &Shape) -> f64 {
    6.0 * s.carried_dofs2
        + s.carried_axles * CONTACT_OPS
        + 2.0 * s.on_deck_cubed
        + 2.0 * s.on_deck * s.carried_dofs
}

/// Iterations of the subspace iteration assumed: its block of 2p columns gains a factor
/// (λ_p/λ_2p)² ≈ 1/256 a sweep on a beam's λ ∝ k⁴, so 1e-12 takes about five.
const EIGEN_ITERATIONS: f64 = 6.0;

/// Operations per DOF of one refined shift-invert solve past `statics::SHIFTED_ABOVE`
/// (`fe/modes/refined_solve.rs`: CG in passes, about 100 steps of a band solve and a product):
/// measured at 100,000 elements, 0.3 s a solve of 200,000 DOFs at this module's 1e9 a second.
const REFINED_SOLVE_OPS_PER_DOF: f64 = 1500.0;

/// The lowest `count` modes of `n` DOFs of half-bandwidth `band` (`vbi modes`, fe-modal's
/// basis): shift-invert subspace iteration on a block of q = max(2p, p + 8) columns (each
/// sweep: q banded solves with their refinement, an M-orthonormalisation and two projections
/// of n q² each, a q × q eigenproblem, the rotation), or a dense solve of n³ when the block
/// fills more than half the space (`fe::modes`). `refined`: the mesh is past
/// `statics::SHIFTED_ABOVE` (each solve about `REFINED_SOLVE_OPS_PER_DOF` n, and the block's
/// element strains kept; 40 modes of 200,000 DOFs: estimated 4 min and 690 MiB, measured
/// 141 s of CPU in 4 sweeps and 790 MiB).
pub fn eigen(n: usize, count: usize, band: usize, refined: bool) -> Estimate {
    let (nf, p, b) = (n as f64, count as f64, band.max(1) as f64);
    let q = (2.0 * p).max(p + 8.0).min(nf);
    let (solve, strains) = if refined {
        (REFINED_SOLVE_OPS_PER_DOF, 12.0 * nf * q)
    } else {
        (30.0 * b, 0.0)
    };
    let (ops, memory) = if 2.0 * q <= nf {
        let sweep = 10.0 * nf * q * q + solve * nf * q + 30.0 * q * q * q;
        (
            EIGEN_ITERATIONS * sweep,
            4.0 * nf * q * 8.0 + 6.0 * q * q * 8.0 + nf * b * 8.0 * 4.0 + strains,
        )
    } else {
        (10.0 * nf * nf * nf, 4.0 * nf * nf * 8.0)
    };
    Estimate {
        steps: 0.0,
        memory,
        output: nf * p * CELL_BYTES,
        seconds: ops / FLOPS,
    }
}

/// Frýba's series with `modes` terms on the crossing's time grid (validation references).
pub fn closed_form(sc: &Scenario, modes: usize) -> Result<Estimate> {
    let s = shape(sc)?;
    let evals = (s.steps / 5.0 * s.nodes * 2.0 + s.steps * 2.0) * s.axles.max(1.0);
    Ok(Estimate {
        steps: s.steps,
        memory: s.steps * 24.0,
        output: 0.0,
        seconds: evals * modes as f64 * 20.0 / FLOPS,
    })
}

/// The quasi-static response on the crossing's time grid (one solve per step).
pub fn quasi_static(sc: &Scenario) -> Result<Estimate> {
    let s = shape(sc)?;
    let dofs = 2.0 * s.nodes;
    Ok(Estimate {
        steps: s.steps,
        memory: dofs * BYTES_PER_DOF + s.steps * 24.0,
        output: 0.0,
        seconds: s.steps * (dofs * 30.0 + s.nodes * 50.0) / FLOPS,
    })
}

/// A sweep over `speeds` (km/h) on `threads` threads, its refinement and, with `figures`,
/// the runs and data of the figures.
pub fn sweep(
    sc: &Scenario,
    method: Method,
    speeds: &[f64],
    threads: usize,
    figures: bool,
) -> Result<Estimate> {
    let at = |kmh: f64| -> Result<Estimate> {
        let mut s = sc.clone();
        s.params.speed = kmh / 3.6;
        crossing(&s, method, false)
    };
    let (Some(&lo), Some(&hi)) = (
        speeds.iter().min_by(|a, b| a.total_cmp(b)),
        speeds.iter().max_by(|a, b| a.total_cmp(b)),
    ) else {
        return Ok(Estimate::default());
    };
    let slow = at(lo)?;
    let mid = at(0.5 * (lo + hi))?;
    let mut steps = 0.0;
    let mut seconds = 0.0;
    for &v in speeds {
        let e = at(v)?;
        steps += e.steps;
        seconds += e.seconds;
    }
    // Brent's refinement: about 15 runs for each of the two maxima
    steps += 30.0 * mid.steps;
    seconds += 30.0 * mid.seconds;
    let par = threads.clamp(1, speeds.len().max(1)) as f64;
    let mut e = Estimate {
        steps,
        memory: slow.memory * par,
        output: speeds.len() as f64 * 200.0,
        seconds: seconds / par,
    };
    if figures {
        // a few crossings with histories and snapshots, their data kept as CSV, 30-odd images
        let mut h = sc.clone();
        h.params.speed = lo.min(crate::studies::figure_runs::HISTORY_SPEEDS[0]) / 3.6;
        let run = crossing(&h, method, true)?;
        e = e.then(Estimate {
            steps: 6.0 * run.steps,
            memory: 3.0 * run.memory,
            output: 3.0 * run.output + 40.0 * MIB,
            seconds: 6.0 * run.seconds,
        });
    }
    Ok(e)
}

/// The FE crossing of `sc` with its bridge refined to `elements` per span and time step `dt`,
/// without building that mesh.
pub fn refined_crossing(sc: &Scenario, elements: usize, spans: usize, dt: f64) -> Result<Estimate> {
    let s = shape(sc)?;
    let nodes = (elements * spans) as f64 + 1.0;
    let steps = crate::model::run_params::step_count(s.duration, dt) as f64;
    let dofs = 2.0 * nodes;
    let record = (steps + 1.0) * s.recorded * 8.0;
    Ok(Estimate {
        steps,
        memory: dofs * BYTES_PER_DOF + record + vehicle_matrices(&s),
        output: 0.0,
        seconds: steps * (dofs * (1.0 + s.on_deck) * 15.0 + vehicle_step_ops(&s)) / FLOPS
            + steps * s.carried * POST_PER_VEHICLE_STEP,
    })
}

#[cfg(test)]
#[path = "budget_tests.rs"]
mod tests;
