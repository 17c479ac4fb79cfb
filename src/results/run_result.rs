//! What a crossing records: probe and vehicle histories, envelopes, the seed's maxima over x per
//! step, field snapshots, contact loss. Shared by the FE and the modal paths.

use crate::model::run_params::{Direction, RunParams};
use crate::model::vehicle::VehicleSystem;

/// First instant a tyre would pull on the road (the seed's onset of separation, §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLoss {
    pub axle: usize,
    pub t: f64,
    pub x: f64,
}

/// The largest and the smallest value a quantity took over time, with their times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    pub max: f64,
    pub t_max: f64,
    pub min: f64,
    pub t_min: f64,
}

impl Default for Extremes {
    fn default() -> Self {
        Extremes {
            max: f64::NEG_INFINITY,
            t_max: 0.0,
            min: f64::INFINITY,
            t_min: 0.0,
        }
    }
}

impl Extremes {
    #[inline]
    pub fn add(&mut self, t: f64, v: f64) {
        if v > self.max {
            (self.max, self.t_max) = (v, t);
        }
        if v < self.min {
            (self.min, self.t_min) = (v, t);
        }
    }

    /// Extremes of a history sampled at `times`.
    pub fn of(times: &[f64], values: &[f64]) -> Extremes {
        let mut e = Extremes::default();
        for (t, v) in times.iter().zip(values) {
            e.add(*t, *v);
        }
        e
    }
}

/// Everything recorded during a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub times: Vec<f64>,
    /// deck coordinate of the front axle, m
    pub x_front: Vec<f64>,
    pub probes: Vec<f64>,
    /// [probe][step]
    pub probe_deflection: Vec<Vec<f64>>,
    pub probe_velocity: Vec<Vec<f64>>,
    pub probe_acceleration: Vec<Vec<f64>>,
    pub probe_moment: Vec<Vec<f64>>,
    /// shear V = dM/dx = −EI y''' (element value; averaged on a node), N
    pub probe_shear: Vec<Vec<f64>>,
    /// [dof][step]
    pub vehicle: Vec<Vec<f64>>,
    /// [dof][step], m/s or rad/s (with the histories)
    pub vehicle_velocity: Vec<Vec<f64>>,
    /// [dof][step], m/s² or rad/s², recorded in every run (ride comfort needs it)
    pub vehicle_acceleration: Vec<Vec<f64>>,
    pub vehicle_names: Vec<String>,
    /// the vehicle's ride-comfort points (seats, body)
    pub comfort_points: Vec<crate::model::vehicle::ComfortPoint>,
    /// [axle][step], compressive positive, N
    pub contact_force: Vec<Vec<f64>>,
    /// node positions and, per node, max |y| and max |M| over time with their times
    pub nodes: Vec<f64>,
    pub max_abs_deflection: Vec<f64>,
    pub t_deflection: Vec<f64>,
    pub max_abs_moment: Vec<f64>,
    pub t_moment: Vec<f64>,
    /// per node, the signed extremes over time of deflection (m, upward positive), moment (N m,
    /// M = −EI y'', sagging negative) and shear (N), each with its time
    pub deflection_range: Vec<Extremes>,
    pub moment_range: Vec<Extremes>,
    pub shear_range: Vec<Extremes>,
    /// per step: max over x of |y| and of |M| with where (the seed's y_max^x(t), §5 step 2)
    pub deflection_max_x: Vec<(f64, f64)>,
    pub moment_max_x: Vec<(f64, f64)>,
    pub energy: Vec<f64>,
    /// field snapshots: times, and per snapshot the nodal deflections and moments
    pub snapshot_times: Vec<f64>,
    pub snapshot_deflection: Vec<Vec<f64>>,
    pub snapshot_moment: Vec<Vec<f64>>,
    pub contact_loss: Option<ContactLoss>,
    pub t_exit: f64,
    /// x_front − x_cg: the c.g.'s offset behind the front axle along +x (negative when the
    /// vehicle travels right to left), m
    pub cg_offset: f64,
    pub direction: Direction,
    pub dt: f64,
}

impl RunResult {
    /// Buffers for a run of `steps` steps with envelopes at `points`, sized up front so the time
    /// loop never reallocates them.
    pub fn empty(
        params: &RunParams,
        vehicle: &VehicleSystem,
        points: &[f64],
        steps: usize,
        snapshots: usize,
        t_exit: f64,
    ) -> RunResult {
        let cap = steps + 1;
        let series = |k: usize| {
            (0..k)
                .map(|_| Vec::with_capacity(cap))
                .collect::<Vec<Vec<f64>>>()
        };
        let np = params.probes.len();
        RunResult {
            times: Vec::with_capacity(cap),
            x_front: Vec::with_capacity(cap),
            probes: params.probes.clone(),
            probe_deflection: series(np),
            probe_velocity: series(np),
            probe_acceleration: series(np),
            probe_moment: series(np),
            probe_shear: series(np),
            vehicle: series(vehicle.dofs()),
            vehicle_velocity: series(vehicle.dofs()),
            vehicle_acceleration: series(vehicle.dofs()),
            vehicle_names: vehicle.dof_names.clone(),
            comfort_points: vehicle.comfort_points.clone(),
            contact_force: series(vehicle.axles.len()),
            nodes: points.to_vec(),
            max_abs_deflection: vec![0.0; points.len()],
            t_deflection: vec![0.0; points.len()],
            max_abs_moment: vec![0.0; points.len()],
            t_moment: vec![0.0; points.len()],
            deflection_range: vec![Extremes::default(); points.len()],
            moment_range: vec![Extremes::default(); points.len()],
            shear_range: vec![Extremes::default(); points.len()],
            deflection_max_x: Vec::with_capacity(cap),
            moment_max_x: Vec::with_capacity(cap),
            energy: Vec::with_capacity(if params.record_energy { cap } else { 0 }),
            snapshot_times: Vec::with_capacity(snapshots),
            snapshot_deflection: (0..snapshots)
                .map(|_| Vec::with_capacity(points.len()))
                .collect(),
            snapshot_moment: (0..snapshots)
                .map(|_| Vec::with_capacity(points.len()))
                .collect(),
            contact_loss: None,
            t_exit,
            cg_offset: params.direction.sign() * vehicle.cg_offset,
            direction: params.direction,
            dt: params.dt,
        }
    }
}

impl RunResult {
    /// "the vehicle's <name>" for the first non-finite entry of the vehicle state `z`.
    pub fn nonfinite_vehicle_dof(&self, z: &[f64]) -> Option<String> {
        z.iter()
            .position(|v| !v.is_finite())
            .map(|k| format!("the vehicle's {}", self.vehicle_names[k]))
    }

    /// Fold one instant's fields (deflection `w`, moment `m`, shear `v` at the envelope points)
    /// into the envelopes, the seed's y_max^x(t) and M_max^x(t), and, when `snapshot`, the kept
    /// fields. Err(i) names the first point whose value is not finite.
    pub fn record_fields(
        &mut self,
        t: f64,
        w: &[f64],
        m: &[f64],
        v: &[f64],
        snapshot: bool,
    ) -> std::result::Result<(), usize> {
        let (mut ymax, mut yx, mut mmax, mut mx) = (0.0f64, 0.0, 0.0f64, 0.0);
        for i in 0..w.len() {
            let (wa, ma) = (w[i].abs(), m[i].abs());
            if !(wa.is_finite() && ma.is_finite() && v[i].is_finite()) {
                return Err(i);
            }
            self.deflection_range[i].add(t, w[i]);
            self.moment_range[i].add(t, m[i]);
            self.shear_range[i].add(t, v[i]);
            if wa > self.max_abs_deflection[i] {
                self.max_abs_deflection[i] = wa;
                self.t_deflection[i] = t;
            }
            if ma > self.max_abs_moment[i] {
                self.max_abs_moment[i] = ma;
                self.t_moment[i] = t;
            }
            if wa > ymax {
                (ymax, yx) = (wa, self.nodes[i]);
            }
            if ma > mmax {
                (mmax, mx) = (ma, self.nodes[i]);
            }
        }
        self.deflection_max_x.push((ymax, yx));
        self.moment_max_x.push((mmax, mx));
        if snapshot {
            let k = self.snapshot_times.len();
            self.snapshot_times.push(t);
            // buffers sized up front by `empty` are filled in place; otherwise they grow here
            if k < self.snapshot_deflection.len() {
                self.snapshot_deflection[k].extend_from_slice(w);
                self.snapshot_moment[k].extend_from_slice(m);
            } else {
                self.snapshot_deflection.push(w.to_vec());
                self.snapshot_moment.push(m.to_vec());
            }
        }
        Ok(())
    }
}
