//! Unilateral tyre contact (`run.contact = "unilateral"`): which tyres are in the air, the
//! vehicle's effective matrix without their springs, and the location of each take-off and
//! landing inside its step.
//!
//! A tyre's force is F = P + k_t (w − z_j) + c_t (ẇ − ż_j) (seed eqs. 10–11, 18); it can
//! push, never pull. A grounded tyre whose F would become negative leaves the road; an
//! airborne one exerts no force (on the vehicle, F − P = −P: the static load it carried) and
//! lands when its compression δ = P + k_t (w − z_j) becomes positive. The step in which a
//! tyre switches is taken again with the new contact set, so the state at tₙ₊₁ obeys the
//! contact law; the switch time follows from linear interpolation of F (take-off) or δ
//! (landing) over the step. With the trapezoidal rule the force's kink inside the step costs
//! an impulse of O(dt²) per event, so the usual second order in dt is kept
//! (`tests/unilateral.rs` measures it).

use crate::model::traffic::Traffic;
use crate::model::vehicle::Contact;
use nalgebra::DMatrix;

/// How many times one step may be taken again for a change of contact set.
pub const MAX_SWITCHES: usize = 4;

/// The contact state of the tyres and the vehicle matrices that go with it.
#[derive(Debug, Clone)]
pub struct Flight {
    /// per axle: in the air after the last accepted step
    pub airborne: Vec<bool>,
    /// per axle: the time of this step's take-off or landing, s (NaN: none)
    pub event_t: Vec<f64>,
    /// per axle: k_t + c_t a1, the tyre's entry in the vehicle's effective matrix (0: no tyre)
    kappa: Vec<f64>,
    /// per axle: the tyre DOF (stacked numbering), its vehicle and that vehicle's first DOF
    dof: Vec<Option<usize>>,
    vehicle: Vec<usize>,
    start: Vec<usize>,
    /// per vehicle: the effective matrix and its inverse with every tyre grounded
    av_full: Vec<DMatrix<f64>>,
    av_inv_full: Vec<DMatrix<f64>>,
    /// per axle: F (grounded) or δ (airborne) at the start of the step, N
    prev: Vec<f64>,
    /// per axle: switched in this step (it does not switch back within it)
    switched: Vec<bool>,
    col: Vec<f64>,
    row: Vec<f64>,
    /// the state at the start of the step: y, ẏ, ÿ, z, ż, z̈
    saved: [Vec<f64>; 6],
}

impl Flight {
    /// All tyres on the road, each carrying its static load; `n` is the length of the
    /// bridge's state vectors (saved and restored with the vehicle's).
    pub fn new(
        traffic: &Traffic,
        av: &[DMatrix<f64>],
        av_inv: &[DMatrix<f64>],
        a1: f64,
        n: usize,
    ) -> Flight {
        let vehicle = &traffic.system;
        let na = vehicle.axles.len();
        let nv = vehicle.dofs();
        let widest = traffic.blocks.iter().map(|b| b.dofs()).max().unwrap_or(0);
        let (kappa, dof) = vehicle
            .axles
            .iter()
            .map(|ax| match ax.contact {
                Contact::Tyre {
                    dof,
                    stiffness,
                    damping,
                } => (stiffness + damping * a1, Some(dof)),
                _ => (0.0, None),
            })
            .unzip();
        Flight {
            airborne: vec![false; na],
            event_t: vec![f64::NAN; na],
            kappa,
            dof,
            vehicle: traffic.axle_vehicle.clone(),
            start: traffic.dof_start.clone(),
            av_full: av.to_vec(),
            av_inv_full: av_inv.to_vec(),
            prev: vehicle.axles.iter().map(|ax| ax.static_load).collect(),
            switched: vec![false; na],
            col: vec![0.0; widest],
            row: vec![0.0; widest],
            saved: [
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; nv],
                vec![0.0; nv],
                vec![0.0; nv],
            ],
        }
    }

    /// Keep the state at the start of a step.
    pub fn save(&mut self, state: [&[f64]; 6]) {
        for (s, v) in self.saved.iter_mut().zip(state) {
            s.copy_from_slice(v);
        }
        self.switched.iter_mut().for_each(|s| *s = false);
        self.event_t.iter_mut().for_each(|e| *e = f64::NAN);
    }

    /// Put the state at the start of the step back.
    pub fn restore(&self, state: [&mut [f64]; 6]) {
        for (v, s) in state.into_iter().zip(&self.saved) {
            v.copy_from_slice(s);
        }
    }

    /// After a trial step from t − dt to t with tyre forces `force` (grounded) and compressions
    /// `gap` (airborne): switch every tyre that broke the contact law, locating its switch by
    /// linear interpolation. True when the step must be taken again.
    pub fn check(&mut self, t: f64, dt: f64, force: &[f64], gap: &[f64]) -> bool {
        let mut changed = false;
        for a in 0..self.airborne.len() {
            if self.dof[a].is_none() || self.switched[a] {
                continue;
            }
            let now = if self.airborne[a] { gap[a] } else { force[a] };
            let broke = if self.airborne[a] {
                now > 0.0
            } else {
                now < 0.0
            };
            if broke {
                // the indicator goes from prev (≥ 0 grounded, ≤ 0 airborne) to now
                let p = self.prev[a];
                let theta = if p == now {
                    1.0
                } else {
                    (p / (p - now)).clamp(0.0, 1.0)
                };
                self.event_t[a] = t - dt + theta * dt;
                self.airborne[a] = !self.airborne[a];
                self.switched[a] = true;
                changed = true;
            }
        }
        changed
    }

    /// Accept the step: its indicators start the next one.
    pub fn accept(&mut self, force: &[f64], gap: &[f64]) {
        for a in 0..self.airborne.len() {
            self.prev[a] = if self.airborne[a] { gap[a] } else { force[a] };
        }
    }

    /// Each vehicle's effective matrix and inverse for the current contact set: each airborne
    /// tyre's κ removed from its A_v, the inverse by Sherman–Morrison,
    /// (A − κ e eᵀ)⁻¹ = A⁻¹ + κ A⁻¹e eᵀA⁻¹ / (1 − κ eᵀA⁻¹e). Allocates nothing.
    pub fn matrices(&mut self, avs: &mut [DMatrix<f64>], av_invs: &mut [DMatrix<f64>]) {
        for (a, f) in avs.iter_mut().zip(&self.av_full) {
            a.copy_from(f);
        }
        for (a, f) in av_invs.iter_mut().zip(&self.av_inv_full) {
            a.copy_from(f);
        }
        for a in 0..self.airborne.len() {
            let (Some(j), true) = (self.dof[a], self.airborne[a]) else {
                continue;
            };
            let v = self.vehicle[a];
            let (av, av_inv) = (&mut avs[v], &mut av_invs[v]);
            let (j, nv) = (j - self.start[v], av.nrows());
            let k = self.kappa[a];
            av[(j, j)] -= k;
            for i in 0..nv {
                self.col[i] = av_inv[(i, j)];
                self.row[i] = av_inv[(j, i)];
            }
            let den = 1.0 - k * av_inv[(j, j)];
            for i in 0..nv {
                for l in 0..nv {
                    av_inv[(i, l)] += k * self.col[i] * self.row[l] / den;
                }
            }
        }
    }
}
