//! The one recorder of a crossing, shared by the FE and the modal loops: each loop reads its
//! field into the recorder's buffers (probes, envelope points) and hands over the vehicle
//! state and the contact forces; the recorder keeps the histories, envelopes, the seed's
//! maxima over x per step (§5 step 2), snapshots, energy and contact loss. A new output
//! quantity is added here once.

use crate::model::run_params::RunParams;
use crate::model::run_params::{AccelerationCutoff, ContactModel};
use crate::model::traffic::Traffic;
use crate::results::run_result::{AccelerationFilter, AirborneInterval, ContactLoss, RunResult};
use crate::results::running::{abs_max_first, all_finite, Running, RunningAbs};

/// One probe's reading at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ProbeSample {
    /// deflection w, m
    pub w: f64,
    /// bending moment M = −EI w'', N m
    pub m: f64,
    /// shear V = dM/dx, N
    pub v: f64,
    /// ẇ, m/s
    pub velocity: f64,
    /// ẅ, m/s²
    pub acceleration: f64,
}

/// The vehicle state and contact forces of one instant.
#[derive(Debug, Clone, Copy)]
pub struct VehicleSample<'s> {
    pub z: &'s [f64],
    pub zd: &'s [f64],
    pub zdd: &'s [f64],
    /// per axle, compressive positive, N
    pub forces: &'s [f64],
}

/// Records one crossing into a `RunResult` whose buffers are sized up front, so the time loop
/// never reallocates them.
#[derive(Debug)]
pub struct Recorder {
    res: RunResult,
    histories: bool,
    snapshot_every: usize,
    /// keep the raw ẅ rows for a cut-off (`RunResult::acceleration_series`)
    keep_acceleration: bool,
    /// the envelopes while the run goes on, moved into the result by `finish`
    deflection: Running,
    moment: Running,
    shear: Running,
    acceleration: RunningAbs,
    /// the probes' readings of the instant, filled by the loop before `record`
    pub probes: Vec<ProbeSample>,
    /// deflection, moment and shear at the envelope points, filled by the loop before `record`
    pub field_w: Vec<f64>,
    pub field_m: Vec<f64>,
    pub field_v: Vec<f64>,
    /// deck acceleration ẅ at the envelope points, m/s², filled by the loop before `record`
    /// (unfiltered; a cut-off is applied by the loop or after the run, see `RunResult`)
    pub field_a: Vec<f64>,
}

impl Recorder {
    /// Buffers for a run of `steps` steps with envelopes at `points` and `snapshots` kept
    /// fields.
    pub fn new(
        params: &RunParams,
        traffic: &Traffic,
        points: &[f64],
        steps: usize,
        snapshots: usize,
        t_exit: f64,
    ) -> Recorder {
        let cap = steps + 1;
        let series = |k: usize| {
            (0..k)
                .map(|_| Vec::with_capacity(cap))
                .collect::<Vec<Vec<f64>>>()
        };
        let np = params.probes.len();
        let vehicle = &traffic.system;
        let nv = vehicle.dofs();
        // a low-pass cut-off filters whole records after the run: keep ẅ at every envelope
        // point and probe (points × steps, counted by studies/budget.rs)
        let kept = match params.acceleration_cutoff {
            AccelerationCutoff::None => 0,
            _ => points.len() + np,
        };
        let res = RunResult {
            times: Vec::with_capacity(cap),
            x_front: Vec::with_capacity(cap),
            probes: params.probes.clone(),
            probe_deflection: series(np),
            probe_velocity: series(np),
            probe_acceleration: series(np),
            probe_moment: series(np),
            probe_shear: series(np),
            vehicle: series(nv),
            vehicle_velocity: series(nv),
            vehicle_acceleration: series(nv),
            vehicle_names: vehicle.dof_names.clone(),
            vehicle_dofs: traffic.dof_names.clone(),
            axle_names: traffic.axle_names.clone(),
            comfort_points: vehicle.comfort_points.clone(),
            contact_force: series(vehicle.axles.len()),
            nodes: points.to_vec(),
            // the envelopes are kept in `Running` buffers and moved here by `finish`
            max_abs_deflection: Vec::new(),
            t_deflection: Vec::new(),
            max_abs_moment: Vec::new(),
            t_moment: Vec::new(),
            deflection_range: Vec::new(),
            moment_range: Vec::new(),
            shear_range: Vec::new(),
            max_abs_acceleration: Vec::new(),
            t_acceleration: Vec::new(),
            acceleration_filter: AccelerationFilter::Unfiltered,
            probe_max_abs_acceleration: vec![0.0; np],
            probe_t_acceleration: vec![0.0; np],
            acceleration_series: Vec::with_capacity(cap * kept),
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
            airborne: (params.contact == ContactModel::Unilateral).then(Vec::new),
            t_exit,
            t_entry: traffic.lead_time,
            cg_offsets: traffic
                .placements
                .iter()
                .zip(&traffic.cg_offsets)
                .map(|(p, c)| p.direction.sign() * c)
                .collect(),
            direction: traffic.placements[0].direction,
            dt: params.dt,
        };
        Recorder {
            res,
            histories: params.histories,
            snapshot_every: params.snapshot_every,
            keep_acceleration: kept > 0,
            deflection: Running::new(points.len()),
            moment: Running::new(points.len()),
            shear: Running::new(points.len()),
            acceleration: RunningAbs::new(points.len()),
            probes: vec![ProbeSample::default(); np],
            field_w: vec![0.0; points.len()],
            field_m: vec![0.0; points.len()],
            field_v: vec![0.0; points.len()],
            field_a: vec![0.0; points.len()],
        }
    }

    /// Keep no ẅ histories (a loop that limits the frequency itself, by modal truncation,
    /// needs none): frees the buffers `new` sized for a cut-off.
    pub fn without_acceleration_series(mut self) -> Recorder {
        self.res.acceleration_series = Vec::new();
        self.keep_acceleration = false;
        self
    }

    /// What has been recorded so far (for error messages).
    pub fn result(&self) -> &RunResult {
        &self.res
    }

    /// Keep step `step` at time `t`: the front axle at `x_front`, the probe and field buffers
    /// as filled by the loop, the vehicle's state and contact forces. The probe, vehicle and
    /// contact histories are kept with `RunParams::histories`, the vehicle's accelerations
    /// always (ride comfort needs them). Err(i) names the first envelope point whose value is
    /// not finite.
    pub fn record(
        &mut self,
        step: usize,
        t: f64,
        x_front: f64,
        vehicle: VehicleSample<'_>,
    ) -> std::result::Result<(), usize> {
        let res = &mut self.res;
        res.times.push(t);
        res.x_front.push(x_front);
        if self.histories {
            for (k, p) in self.probes.iter().enumerate() {
                res.probe_deflection[k].push(p.w);
                res.probe_moment[k].push(p.m);
                res.probe_shear[k].push(p.v);
                res.probe_velocity[k].push(p.velocity);
                res.probe_acceleration[k].push(p.acceleration);
            }
            for (k, v) in vehicle.z.iter().enumerate() {
                res.vehicle[k].push(*v);
                res.vehicle_velocity[k].push(vehicle.zd[k]);
            }
            for (k, f) in vehicle.forces.iter().enumerate() {
                res.contact_force[k].push(*f);
            }
        }
        for (k, a) in vehicle.zdd.iter().enumerate() {
            res.vehicle_acceleration[k].push(*a);
        }
        for (k, p) in self.probes.iter().enumerate() {
            let aa = p.acceleration.abs();
            if aa > res.probe_max_abs_acceleration[k] {
                res.probe_max_abs_acceleration[k] = aa;
                res.probe_t_acceleration[k] = t;
            }
            if self.keep_acceleration {
                res.acceleration_series.push(p.acceleration);
            }
        }
        let snapshot = self.snapshot_every > 0 && step.is_multiple_of(self.snapshot_every);
        self.record_fields(t, snapshot)
    }

    /// The first instant an axle's contact force `f` is tensile, at deck coordinate `x`.
    #[inline]
    pub fn contact_force(&mut self, axle: usize, t: f64, x: f64, f: f64) {
        if f < 0.0 && self.res.contact_loss.is_none() {
            self.res.contact_loss = Some(ContactLoss { axle, t, x });
        }
    }

    /// Axle `axle` left the road (`took_off`) or landed at time `t`, deck coordinate `x`.
    pub fn contact_event(&mut self, axle: usize, t: f64, x: f64, took_off: bool) {
        let Some(v) = self.res.airborne.as_mut() else {
            return;
        };
        if took_off {
            if self.res.contact_loss.is_none() {
                self.res.contact_loss = Some(ContactLoss { axle, t, x });
            }
            v.push(AirborneInterval {
                axle,
                t_off: t,
                x_off: x,
                t_land: None,
                x_land: None,
                landing_peak: 0.0,
            });
        } else if let Some(i) = v.iter_mut().rev().find(|i| i.axle == axle) {
            (i.t_land, i.x_land) = (Some(t), Some(x));
        }
    }

    /// Fold the instant's tyre forces into the peak after each axle's last landing.
    pub fn landing_forces(&mut self, forces: &[f64]) {
        let Some(v) = self.res.airborne.as_mut() else {
            return;
        };
        for (a, &f) in forces.iter().enumerate() {
            if let Some(i) = v.iter_mut().rev().find(|i| i.axle == a) {
                if i.t_land.is_some() {
                    i.landing_peak = i.landing_peak.max(f);
                }
            }
        }
    }

    /// The bridge's mechanical energy of the instant.
    #[inline]
    pub fn energy(&mut self, e: f64) {
        self.res.energy.push(e);
    }

    pub fn finish(mut self) -> RunResult {
        let res = &mut self.res;
        res.deflection_range = self.deflection.extremes();
        res.moment_range = self.moment.extremes();
        res.shear_range = self.shear.extremes();
        (res.max_abs_deflection, res.t_deflection) = self.deflection.abs_peaks();
        (res.max_abs_moment, res.t_moment) = self.moment.abs_peaks();
        (res.max_abs_acceleration, res.t_acceleration) =
            (self.acceleration.max, self.acceleration.t);
        self.res
    }

    /// Fold the instant's fields into the envelopes, the seed's y_max^x(t) and M_max^x(t),
    /// and, when `snapshot`, the kept fields.
    fn record_fields(&mut self, t: f64, snapshot: bool) -> std::result::Result<(), usize> {
        let (w, m, v, a) = (&self.field_w, &self.field_m, &self.field_v, &self.field_a);
        if !all_finite(w, m, v) {
            let bad = |x: &f64| !x.is_finite();
            return Err((0..w.len())
                .find(|&i| bad(&w[i]) || bad(&m[i]) || bad(&v[i]))
                .expect("a non-finite value"));
        }
        let res = &mut self.res;
        if self.keep_acceleration {
            res.acceleration_series.extend_from_slice(a);
        }
        self.deflection.add(t, w);
        self.moment.add(t, m);
        self.shear.add(t, v);
        self.acceleration.add(t, a);
        let at = |p: Option<(f64, usize)>| p.map_or((0.0, 0.0), |(v, i)| (v, res.nodes[i]));
        let (dx, mx) = (at(abs_max_first(w)), at(abs_max_first(m)));
        res.deflection_max_x.push(dx);
        res.moment_max_x.push(mx);
        if snapshot {
            let k = res.snapshot_times.len();
            res.snapshot_times.push(t);
            // buffers sized up front are filled in place; otherwise they grow here
            if k < res.snapshot_deflection.len() {
                res.snapshot_deflection[k].extend_from_slice(w);
                res.snapshot_moment[k].extend_from_slice(m);
            } else {
                res.snapshot_deflection.push(w.to_vec());
                res.snapshot_moment.push(m.to_vec());
            }
        }
        Ok(())
    }
}
