//! The vehicles of one crossing: each with its entry time (when its first axle reaches its
//! entry end) and direction, all at the run's speed law u(τ) = v τ + ½ a τ², τ = t − entry.
//! The time loops carry them in one coupled system: their DOFs stacked in order, their axles
//! in order, each axle placed by its own vehicle's kinematics; the matrices stay per vehicle
//! (`blocks`), never stacked densely, and a vehicle is carried only over its window
//! (`windows`: while it is on the road, plus `after_exit`). With an approach
//! (`road.approach_m`) every vehicle first rides that far on rigid ground before its entry
//! end, at its initial speed, and the run goes on until the last axle is as far past the exit.

use crate::error::Result;
use crate::model::direction::Direction;
use crate::model::mesh::Mesh;
use crate::model::run_params::{exit_time, RunParams};
use crate::model::vehicle::{Contact, Vehicle, VehicleSystem};
use nalgebra::DMatrix;

/// When and from which end a vehicle enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// when the first axle reaches the entry end, s
    pub entry_time: f64,
    pub direction: Direction,
}

impl Placement {
    /// Distance the front axle has travelled from the entry end at time t (negative before
    /// entry: the vehicle approaches at its initial speed), m.
    #[inline]
    pub fn travelled(&self, p: &RunParams, t: f64) -> f64 {
        let tau = t - self.entry_time;
        if tau >= 0.0 {
            p.travelled(tau)
        } else {
            p.speed * tau
        }
    }

    /// dx/dt of the vehicle's axles along the deck coordinate at t, m/s.
    #[inline]
    pub fn velocity_x(&self, p: &RunParams, t: f64) -> f64 {
        let tau = (t - self.entry_time).max(0.0);
        self.direction.sign() * (p.speed + p.acceleration * tau)
    }

    /// d²x/dt² of the vehicle's axles along the deck coordinate, m/s².
    #[inline]
    pub fn acceleration_x(&self, p: &RunParams) -> f64 {
        self.direction.sign() * p.acceleration
    }

    /// Deck coordinate at t of the axle `offset` metres behind the front axle on the deck
    /// [start, end].
    #[inline]
    pub fn position(&self, p: &RunParams, start: f64, end: f64, t: f64, offset: f64) -> f64 {
        self.direction
            .position(start, end, self.travelled(p, t), offset)
    }
}

/// A vehicle of a scenario with its entry.
#[derive(Debug, Clone)]
pub struct PlacedVehicle {
    pub vehicle: Vehicle,
    pub placement: Placement,
}

/// The vehicles of a run stacked into one system.
#[derive(Debug, Clone)]
pub struct Traffic {
    /// the DOFs and axles of vehicle 1, then 2, … (axles' tyre DOFs and comfort points in
    /// this numbering); with several vehicles the DOF names carry the prefix `v1_`, `v2_`, ….
    /// Its matrices are empty (0 × 0): each vehicle's are in `blocks` (`stacked` builds
    /// the dense ones where a method needs them)
    pub system: VehicleSystem,
    /// each vehicle's own system (its DOFs numbered from 0)
    pub blocks: Vec<VehicleSystem>,
    pub placements: Vec<Placement>,
    /// the vehicle of each axle
    pub axle_vehicle: Vec<usize>,
    /// the first DOF of each vehicle
    pub dof_start: Vec<usize>,
    /// each axle's label in output names: "1", "2", … or "v1_1", "v2_1", …
    pub axle_names: Vec<String>,
    /// each DOF's vehicle and its name within the vehicle
    pub dof_names: Vec<(usize, String)>,
    /// each vehicle's first-to-last-axle length and c.g. offset behind its first axle, m
    pub lengths: Vec<f64>,
    pub cg_offsets: Vec<f64>,
    /// m of rigid ground ridden before the entry end and after the exit end (`with_approach`)
    pub approach: f64,
    /// s by which `with_approach` delayed every entry: the time the first front axle takes
    /// to ride the approach (0 without one)
    pub lead_time: f64,
}

impl Traffic {
    /// One vehicle entering at t = 0 from `direction`'s end: the names are the vehicle's own.
    pub fn single(vehicle: &VehicleSystem, direction: Direction) -> Traffic {
        let placement = Placement {
            entry_time: 0.0,
            direction,
        };
        Traffic::new(&[(vehicle.clone(), placement)])
    }

    /// Several vehicles in one system.
    pub fn new(vehicles: &[(VehicleSystem, Placement)]) -> Traffic {
        let several = vehicles.len() > 1;
        let nv: usize = vehicles.iter().map(|(v, _)| v.dofs()).sum();
        let mut sys = VehicleSystem {
            dof_names: Vec::with_capacity(nv),
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            axles: Vec::new(),
            cg_offset: vehicles.first().map_or(0.0, |(v, _)| v.cg_offset),
            total_mass: vehicles.iter().map(|(v, _)| v.total_mass).sum(),
            comfort_points: Vec::new(),
        };
        let mut t = Traffic {
            system: VehicleSystem { ..sys.clone() },
            blocks: vehicles.iter().map(|(v, _)| v.clone()).collect(),
            placements: vehicles.iter().map(|(_, p)| *p).collect(),
            axle_vehicle: Vec::new(),
            dof_start: Vec::new(),
            axle_names: Vec::new(),
            dof_names: Vec::new(),
            lengths: vehicles.iter().map(|(v, _)| v.length()).collect(),
            cg_offsets: vehicles.iter().map(|(v, _)| v.cg_offset).collect(),
            approach: 0.0,
            lead_time: 0.0,
        };
        let mut start = 0;
        for (k, (v, _)) in vehicles.iter().enumerate() {
            let prefix = if several {
                format!("v{}_", k + 1)
            } else {
                String::new()
            };
            let n = v.dofs();
            for name in &v.dof_names {
                sys.dof_names.push(format!("{prefix}{name}"));
                t.dof_names.push((k, name.clone()));
            }
            for (i, ax) in v.axles.iter().enumerate() {
                let mut ax = *ax;
                if let Contact::Tyre { dof, .. } = &mut ax.contact {
                    *dof += start;
                }
                sys.axles.push(ax);
                t.axle_vehicle.push(k);
                t.axle_names.push(format!("{prefix}{}", i + 1));
            }
            for c in &v.comfort_points {
                let mut c = c.clone();
                c.dof += start;
                if several {
                    c.name = format!("{prefix}{}", c.name);
                }
                sys.comfort_points.push(c);
            }
            t.dof_start.push(start);
            start += n;
        }
        t.system = sys;
        t
    }

    /// The dense block-diagonal mass, damping and stiffness of every vehicle stacked (the
    /// modal method integrates them as one system; the FE loops keep the blocks).
    pub fn stacked(&self) -> [DMatrix<f64>; 3] {
        let nv = self.system.dofs();
        let mut out = [(); 3].map(|_| DMatrix::zeros(nv, nv));
        for (v, &s) in self.blocks.iter().zip(&self.dof_start) {
            for (o, m) in out.iter_mut().zip([&v.mass, &v.damping, &v.stiffness]) {
                o.view_mut((s, s), (v.dofs(), v.dofs())).copy_from(m);
            }
        }
        out
    }

    /// Each vehicle's DOFs in the stacked numbering.
    #[inline]
    pub fn dof_range(&self, k: usize) -> std::ops::Range<usize> {
        self.dof_start[k]..self.dof_start[k] + self.blocks[k].dofs()
    }

    /// Each vehicle's axles in the stacked numbering (they are in vehicle order).
    pub fn axle_range(&self, k: usize) -> std::ops::Range<usize> {
        let a0 = self.axle_vehicle.partition_point(|&v| v < k);
        a0..self.axle_vehicle.partition_point(|&v| v <= k)
    }

    /// Each vehicle's window of `dt` steps, (first, last), inclusive, in a run of `steps`
    /// steps on a deck `deck` metres long: from the step before its front axle reaches the
    /// road (`approach` before its entry end; the deck without one) to the first step after
    /// its last axle has left it (`approach` past its exit end) plus `after_exit`. Before it
    /// the vehicle stands at rest in static equilibrium on level ground (the road is zero
    /// beyond the approaches, `Road::at`); after it no axle touches the deck or the profile
    /// again and the vehicle no longer matters to the run, so a time loop carries it only
    /// in its window. One vehicle's window is the whole run.
    pub fn windows(
        &self,
        params: &RunParams,
        deck: f64,
        steps: usize,
    ) -> Result<Vec<(usize, usize)>> {
        let reach = deck + self.approach;
        self.placements
            .iter()
            .zip(&self.lengths)
            .map(|(p, len)| {
                let start = p.entry_time - self.lead_time;
                // one step early: the first step then starts from the rest it keeps
                let first = ((start / params.dt).floor() as usize).saturating_sub(1);
                let end = p.entry_time + exit_time(params, reach + len)? + params.after_exit;
                Ok((first.min(steps), params.steps(end).min(steps)))
            })
            .collect()
    }

    /// The run's step count (until the last axle has ridden the approach past the exit,
    /// then `after_exit`) and each vehicle's window of steps (`windows`).
    pub fn run_windows(
        &self,
        params: &RunParams,
        deck: f64,
    ) -> Result<(usize, Vec<(usize, usize)>)> {
        let steps = params.steps(self.end_time(params, deck)? + params.after_exit);
        Ok((steps, self.windows(params, deck, steps)?))
    }

    /// The placement of axle `a`'s vehicle.
    #[inline]
    pub fn placement(&self, a: usize) -> &Placement {
        &self.placements[self.axle_vehicle[a]]
    }

    /// Deck coordinate of axle `a` at time t on `mesh`.
    #[inline]
    pub fn axle_x(&self, params: &RunParams, mesh: &Mesh, t: f64, a: usize) -> f64 {
        let offset = self.system.axles[a].offset;
        self.placement(a)
            .position(params, mesh.start(), mesh.end(), t, offset)
    }

    /// Deck coordinate of the first vehicle's front axle at time t on `mesh`.
    #[inline]
    pub fn front_x(&self, params: &RunParams, mesh: &Mesh, t: f64) -> f64 {
        self.placements[0].position(params, mesh.start(), mesh.end(), t, 0.0)
    }

    /// The same vehicles riding `approach` metres of rigid ground before the deck and after
    /// it: every entry is delayed by approach / v₀ (before its entry a vehicle moves at its
    /// initial speed, `Placement::travelled`), so at t = 0 the front axle of a vehicle
    /// entering first is `approach` before its entry end; the run (`end_time`) goes on until
    /// the last axle is `approach` past its exit end. `approach` = 0 changes nothing.
    pub fn with_approach(mut self, approach: f64, params: &RunParams) -> Traffic {
        if approach > 0.0 {
            let lead = approach / params.speed;
            for p in &mut self.placements {
                p.entry_time += lead;
            }
            self.approach = approach;
            self.lead_time = lead;
        }
        self
    }

    /// When the last axle of the last vehicle leaves a deck `deck` metres long.
    pub fn exit_time(&self, params: &RunParams, deck: f64) -> Result<f64> {
        self.exit_after(params, deck)
    }

    /// The end of the crossing before `after_exit`: `exit_time`, or with an approach, when
    /// the last axle is `approach` metres past the deck's exit end.
    pub fn end_time(&self, params: &RunParams, deck: f64) -> Result<f64> {
        if self.approach > 0.0 {
            self.exit_after(params, deck + self.approach)
        } else {
            self.exit_after(params, deck)
        }
    }

    /// When every vehicle's last axle is `distance` past its entry end.
    fn exit_after(&self, params: &RunParams, distance: f64) -> Result<f64> {
        let mut t: f64 = 0.0;
        for (p, len) in self.placements.iter().zip(&self.lengths) {
            t = t.max(p.entry_time + exit_time(params, distance + len)?);
        }
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vehicle::QuarterCar;

    #[test]
    fn an_approach_delays_the_entry_and_extends_the_run_by_its_length() {
        let car = Vehicle::QuarterCar(QuarterCar::seed()).build(9.81);
        let p = RunParams {
            speed: 20.0,
            acceleration: 0.5,
            ..Default::default()
        };
        let plain = Traffic::single(&car, Direction::LeftToRight);
        let same = plain.clone().with_approach(0.0, &p);
        assert_eq!(same.placements, plain.placements);
        assert_eq!(
            same.end_time(&p, 50.0).unwrap(),
            plain.exit_time(&p, 50.0).unwrap()
        );
        let t = plain.with_approach(30.0, &p);
        // 30 m at the initial 20 m/s before the entry, then v t + ½ a t² over 50 + 30 m
        assert_eq!(t.lead_time, 1.5);
        assert_eq!(t.placements[0].travelled(&p, 0.0), -30.0);
        let after = |d: f64| ((20.0f64 * 20.0 + 2.0 * 0.5 * d).sqrt() - 20.0) / 0.5;
        assert!((t.exit_time(&p, 50.0).unwrap() - (1.5 + after(50.0))).abs() < 1e-12);
        assert!((t.end_time(&p, 50.0).unwrap() - (1.5 + after(80.0))).abs() < 1e-12);
    }
}
