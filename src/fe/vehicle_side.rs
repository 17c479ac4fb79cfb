//! The vehicle side of a coupled Newmark stepper, the same for direct FE and fe-modal: the
//! vehicle DOFs' state z, ż, z̈, the tyres' contact forces and (airborne) compressions, each
//! vehicle's effective matrix A_v = K_v + a0 M_v + a1 C_v with its inverse (per vehicle: the
//! stacked A_v is block-diagonal), the tyres' contact states of unilateral contact
//! (`flight.rs`), and which vehicles the step carries: those whose window
//! (`Traffic::windows`) holds the step. A vehicle outside its window is at rest before it
//! and no longer read after it, so a step costs O(DOFs of the vehicles on the road).

use crate::error::{Result, VbiError};
use crate::fe::flight::Flight;
use crate::fe::newmark::Newmark;
use crate::model::run_params::ContactModel;
use crate::model::traffic::Traffic;
use crate::results::recorder::VehicleSample;
use nalgebra::DMatrix;
use std::ops::Range;

pub struct VehicleSide {
    pub z: Vec<f64>,
    pub zd: Vec<f64>,
    pub zdd: Vec<f64>,
    /// contact forces of the instant, compressive positive, N
    pub forces: Vec<f64>,
    /// per axle: an airborne tyre's compression P + k_t (w − z_j), N
    pub gap: Vec<f64>,
    /// per vehicle: A_v and its inverse
    pub av: Vec<DMatrix<f64>>,
    pub av_inv: Vec<DMatrix<f64>>,
    /// per vehicle: its first DOF; per DOF: its vehicle
    pub start: Vec<usize>,
    pub vehicle_of: Vec<usize>,
    /// unilateral contact (`None`: bonded tyres)
    pub flight: Option<Flight>,
    /// the vehicles the step carries, ascending, and their DOFs and axles
    pub active: Vec<usize>,
    pub dofs: Vec<Range<usize>>,
    pub axles: Vec<Range<usize>>,
    /// per vehicle: its window of steps, inclusive; the vehicles by window start
    windows: Vec<(usize, usize)>,
    by_start: Vec<usize>,
    next: usize,
    /// each vehicle's DOFs and axles in the stacked numbering
    dof_range: Vec<Range<usize>>,
    axle_range: Vec<Range<usize>>,
}

impl VehicleSide {
    /// The instant's vehicle state and forces for the recorder.
    pub fn sample(&self) -> VehicleSample<'_> {
        VehicleSample {
            z: &self.z,
            zd: &self.zd,
            zdd: &self.zdd,
            forces: &self.forces,
            active: &self.active,
        }
    }

    /// The vehicles at rest in static equilibrium (each tyre carries its static load), each
    /// A_v inverted once; `bridge_len` is the bridge state's length, for the flight's saved
    /// steps; `windows` each vehicle's steps (`Traffic::windows`). The vehicles of step 0
    /// are carried.
    pub fn new(
        traffic: &Traffic,
        nm: &Newmark,
        contact: ContactModel,
        bridge_len: usize,
        windows: Vec<(usize, usize)>,
    ) -> Result<VehicleSide> {
        let vehicle = &traffic.system;
        let (nv, na, nveh) = (vehicle.dofs(), vehicle.axles.len(), traffic.blocks.len());
        // the stacked inverse was an LU's once there were more than 4 DOFs (nalgebra's
        // closed forms below): the blocks are inverted the same way, to the same digits
        let lu = nv > 4;
        let mut av = Vec::with_capacity(nveh);
        let mut av_inv = Vec::with_capacity(nveh);
        for b in &traffic.blocks {
            let a = &b.stiffness + &b.mass * nm.a0 + &b.damping * nm.a1;
            let inv = if b.dofs() == 0 {
                Some(DMatrix::zeros(0, 0))
            } else if lu {
                a.clone().lu().try_inverse()
            } else {
                a.clone().try_inverse()
            };
            av_inv.push(inv.ok_or_else(|| {
                VbiError::Numerical("the vehicle's effective matrix is singular".into())
            })?);
            av.push(a);
        }
        let dof_range: Vec<_> = (0..nveh).map(|k| traffic.dof_range(k)).collect();
        let axle_range: Vec<_> = (0..nveh).map(|k| traffic.axle_range(k)).collect();
        let mut vehicle_of = vec![0; nv];
        for (k, r) in dof_range.iter().enumerate() {
            vehicle_of[r.clone()].iter_mut().for_each(|v| *v = k);
        }
        let flight = (contact == ContactModel::Unilateral)
            .then(|| Flight::new(traffic, &av, &av_inv, nm.a1, bridge_len));
        let mut by_start: Vec<usize> = (0..nveh).collect();
        by_start.sort_by_key(|&k| (windows[k].0, k));
        let most = most_at_once(&windows);
        let mut side = VehicleSide {
            z: vec![0.0; nv],
            zd: vec![0.0; nv],
            zdd: vec![0.0; nv],
            forces: vehicle.axles.iter().map(|ax| ax.static_load).collect(),
            gap: vec![0.0; na],
            av,
            av_inv,
            start: traffic.dof_start.clone(),
            vehicle_of,
            flight,
            active: Vec::with_capacity(most),
            dofs: Vec::with_capacity(most),
            axles: Vec::with_capacity(most),
            windows,
            by_start,
            next: 0,
            dof_range,
            axle_range,
        };
        side.carry(0);
        Ok(side)
    }

    /// The vehicles of step `step`: those whose window ended before it are dropped, those
    /// whose window starts at it are taken on (at rest, as they stood). Allocates nothing:
    /// the lists hold the most vehicles any step carries.
    pub fn carry(&mut self, step: usize) {
        let w = &self.windows;
        let before = self.active.len();
        self.active.retain(|&k| w[k].1 >= step);
        let mut changed = self.active.len() != before;
        while self.next < self.by_start.len() && w[self.by_start[self.next]].0 <= step {
            let k = self.by_start[self.next];
            self.next += 1;
            if w[k].1 >= step {
                let at = self.active.partition_point(|&j| j < k);
                self.active.insert(at, k);
                changed = true;
            }
        }
        if changed {
            self.dofs.clear();
            self.axles.clear();
            for &k in &self.active {
                self.dofs.push(self.dof_range[k].clone());
                self.axles.push(self.axle_range[k].clone());
            }
        }
    }

    /// (A_v⁻¹)_ij in the stacked numbering (zero between vehicles).
    #[inline]
    pub fn inv(&self, i: usize, j: usize) -> f64 {
        let k = self.vehicle_of[i];
        if self.vehicle_of[j] != k {
            return 0.0;
        }
        let s = self.start[k];
        self.av_inv[k][(i - s, j - s)]
    }

    /// out = A_v⁻¹ r over the carried vehicles' DOFs (stacked numbering).
    #[inline]
    pub fn solve_into(&self, r: &[f64], out: &mut [f64]) {
        for (&k, range) in self.active.iter().zip(&self.dofs) {
            block_mul(&self.av_inv[k], range.start, r, out);
        }
    }
}

/// out[s..s+n] = b r[s..s+n] for a block b of size n at DOF s.
#[inline]
pub fn block_mul(b: &DMatrix<f64>, s: usize, r: &[f64], out: &mut [f64]) {
    let n = b.nrows();
    for i in 0..n {
        out[s + i] = (0..n).map(|j| b[(i, j)] * r[s + j]).sum();
    }
}

/// The most windows that hold one step at once.
pub fn most_at_once(windows: &[(usize, usize)]) -> usize {
    most_weighted(windows, |_| 1)
}

/// The most axles of the vehicles whose windows hold one step at once.
pub fn most_axles(traffic: &Traffic, windows: &[(usize, usize)]) -> usize {
    most_weighted(windows, |k| traffic.axle_range(k).len())
}

/// The most DOFs of the vehicles whose windows hold one step at once.
pub fn most_dofs(traffic: &Traffic, windows: &[(usize, usize)]) -> usize {
    most_weighted(windows, |k| traffic.blocks[k].dofs())
}

/// The largest sum of `weight(k)` over the windows k that hold one step.
fn most_weighted(windows: &[(usize, usize)], weight: impl Fn(usize) -> usize) -> usize {
    let mut ev: Vec<(usize, i64)> = windows
        .iter()
        .enumerate()
        .flat_map(|(k, &(a, b))| {
            let w = weight(k) as i64;
            [(a, w), (b + 1, -w)]
        })
        .collect();
    // at one step the ends come first (a window ending at b is gone at b + 1)
    ev.sort_unstable();
    let (mut now, mut most) = (0i64, 0i64);
    for (_, d) in ev {
        now += d;
        most = most.max(now);
    }
    most as usize
}
