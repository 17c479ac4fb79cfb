//! Settings of one crossing (SI units; km/h only at the edges) and the crossing's duration.

use crate::error::{Result, VbiError};
pub use crate::model::direction::Direction;
use crate::model::mesh::Mesh;
use crate::number_text::num;

/// Run settings (SI units; the CLI converts km/h).
#[derive(Debug, Clone, PartialEq)]
pub struct RunParams {
    /// initial speed of the vehicle, m/s
    pub speed: f64,
    /// constant acceleration, m/s²
    pub acceleration: f64,
    pub dt: f64,
    pub beta: f64,
    pub gamma: f64,
    /// free vibration after the last axle leaves, s
    pub after_exit: f64,
    pub gravity: f64,
    /// probe positions, m
    pub probes: Vec<f64>,
    /// include v ∂y/∂x in ẇ (and the convective terms of eq. 4 for rigid masses)
    pub convective: bool,
    /// record the bridge's mechanical energy ½ẏᵀMẏ + ½yᵀKy every step
    pub record_energy: bool,
    /// keep the nodal deflection and moment fields every this many steps (0: never), for
    /// waterfall figures
    pub snapshot_every: usize,
    /// record probe, vehicle and contact histories (a sweep needs only the envelopes)
    pub histories: bool,
    /// envelopes on points this far apart (m) instead of at the nodes, so meshes can be compared
    /// at the same x
    pub envelope_spacing: Option<f64>,
    /// which end the vehicle enters from
    pub direction: Direction,
    /// refine each step's solve (iterative refinement with a deformation-form residual):
    /// `None` decides from the bridge's measured round-off (`coupled::REFINE_ABOVE`)
    pub refine: Option<bool>,
    /// how tyres meet the road: glued (`Bonded`, the seed's model) or able to leave it
    pub contact: ContactModel,
    /// `run.acceleration_cutoff_hz`: the frequency up to which deck acceleration is counted
    pub acceleration_cutoff: AccelerationCutoff,
}

/// `run.acceleration_cutoff_hz = number | "en1991-2" | "none"`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum AccelerationCutoff {
    /// EN 1991-2 §6.4.6.5(3): the greater of 30 Hz, 1.5 f1 and f3 of the bridge
    #[default]
    En1991_2,
    /// a cut-off in Hz
    Hz(f64),
    /// no cut-off: every frequency the step resolves
    None,
}

/// `run.contact`: whether a tyre may leave the road.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// tyres stay glued to the road; a tensile tyre force is only reported (`ContactLoss`)
    #[default]
    Bonded,
    /// a tyre whose force would become tensile leaves the road and lands when its
    /// compression is positive again (`fe/stepper.rs`)
    Unilateral,
}

impl RunParams {
    /// Distance the front axle has travelled from the entry end at time t: v t + ½ a t², m.
    pub fn travelled(&self, t: f64) -> f64 {
        self.speed * t + 0.5 * self.acceleration * t * t
    }

    /// dx/dt of every axle along the deck coordinate, signed by the direction, m/s.
    pub fn velocity_x(&self, t: f64) -> f64 {
        self.direction.sign() * (self.speed + self.acceleration * t)
    }

    /// d²x/dt² of every axle along the deck coordinate, m/s².
    pub fn acceleration_x(&self) -> f64 {
        self.direction.sign() * self.acceleration
    }

    /// Newmark's β and γ of this run.
    pub fn newmark(&self) -> NewmarkParams {
        NewmarkParams {
            beta: self.beta,
            gamma: self.gamma,
        }
    }

    /// Time steps of this run's dt in `duration` seconds (`step_count`).
    pub fn steps(&self, duration: f64) -> usize {
        step_count(duration, self.dt)
    }

    /// Deck coordinate at time t of the axle `offset` metres behind the front axle.
    pub fn axle_x(&self, mesh: &Mesh, t: f64, offset: f64) -> f64 {
        self.direction
            .position(mesh.start(), mesh.end(), self.travelled(t), offset)
    }
}

impl Default for RunParams {
    fn default() -> Self {
        RunParams {
            speed: 20.0,
            acceleration: 0.0,
            dt: 1e-3,
            beta: 0.25,
            gamma: 0.5,
            after_exit: 0.0,
            gravity: 9.81,
            probes: vec![],
            convective: true,
            record_energy: false,
            snapshot_every: 0,
            histories: true,
            envelope_spacing: None,
            direction: Direction::LeftToRight,
            refine: None,
            contact: ContactModel::Bonded,
            acceleration_cutoff: AccelerationCutoff::default(),
        }
    }
}

impl RunParams {
    /// Refuse unilateral contact in a solver (`what`, with the reason) that supports only
    /// bonded tyres.
    pub fn bonded_only(&self, what: &str) -> Result<()> {
        if self.contact == ContactModel::Unilateral {
            return Err(VbiError::input(
                "",
                "run.contact",
                format!("= \"unilateral\" is not supported by {what}: use the FE methods (fe or fe-modal), or run.contact = \"bonded\""),
            ));
        }
        Ok(())
    }

    pub fn validate(&self) -> Result<()> {
        let bad = |k: &str, m: String| Err(VbiError::input("", k, m));
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return bad(
                "run.speed_kmh",
                format!("= {} km/h: expected a speed > 0", num(self.speed * 3.6)),
            );
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad(
                "run.dt",
                format!("= {} s: expected a time step > 0", num(self.dt)),
            );
        }
        if !self.acceleration.is_finite() {
            return bad(
                "run.acceleration",
                format!(
                    "= {}: expected a finite number in m/s^2",
                    num(self.acceleration)
                ),
            );
        }
        if !(self.after_exit.is_finite() && self.after_exit >= 0.0) {
            return bad(
                "run.after_exit",
                format!("= {} s: expected a duration >= 0", num(self.after_exit)),
            );
        }
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return bad(
                "run.gravity",
                format!(
                    "= {}: expected a finite number >= 0 in m/s^2",
                    num(self.gravity)
                ),
            );
        }
        self.newmark().validate(self.dt)
    }
}

/// Newmark's parameters β, γ as values (Newmark 1959; Bathe 1996, §9.2.4): their checks and
/// stability range. The integrator's constants are `fe::newmark::Newmark`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    pub beta: f64,
    pub gamma: f64,
}

impl NewmarkParams {
    /// A time step > 0 and positive β, γ.
    pub fn validate(&self, dt: f64) -> Result<()> {
        let (beta, gamma) = (self.beta, self.gamma);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(VbiError::input(
                "",
                "run.dt",
                format!("= {}: expected a time step > 0 s", num(dt)),
            ));
        }
        if !(beta.is_finite() && beta > 0.0 && gamma.is_finite() && gamma > 0.0) {
            return Err(VbiError::input(
                "",
                "run.beta",
                format!(
                    "beta = {}, gamma = {}: expected positive Newmark parameters",
                    num(beta),
                    num(gamma)
                ),
            ));
        }
        Ok(())
    }

    /// Unconditional stability of the linear method: γ ≥ ½ and β ≥ (γ + ½)²/4.
    pub fn unconditionally_stable(&self) -> bool {
        self.gamma >= 0.5 && self.beta >= 0.25 * (self.gamma + 0.5).powi(2) - 1e-15
    }

    /// For parameters outside the unconditionally stable range: the bound Ω on ω·dt below which
    /// an undamped mode stays bounded, Ω = 1/√(γ/2 − β) for γ ≥ ½ (Hughes 1987, §9.1.3); 0 for
    /// γ < ½, which amplifies every mode. `None` when no bound applies.
    pub fn critical_omega_dt(&self) -> Option<f64> {
        if self.unconditionally_stable() {
            None
        } else if self.gamma < 0.5 {
            Some(0.0)
        } else if self.beta < 0.5 * self.gamma {
            Some(1.0 / (0.5 * self.gamma - self.beta).sqrt())
        } else {
            None
        }
    }
}

/// Time steps of `dt` that cover `duration`: the last step reaches or passes its end (a
/// duration within 1e-9 steps of a whole number takes that number), at least one.
pub fn step_count(duration: f64, dt: f64) -> usize {
    (duration / dt - 1e-9).ceil().max(1.0) as usize
}

/// Fewest time steps an axle may take to cross the deck: a peak sampled this coarsely is off
/// by up to 1 − cos(π/20) = 1.2 % (a half-sine's maximum between samples).
pub const MIN_STEPS_ON_DECK: f64 = 20.0;
/// Below this many steps per crossing vbi warns (peak sampling error up to 1.2e-4).
pub const WARN_STEPS_ON_DECK: f64 = 200.0;

/// Refuse a crossing that one axle completes in fewer than `MIN_STEPS_ON_DECK` steps: its
/// peaks would fall between samples (or the whole crossing inside one step). Returns the
/// number of steps an axle spends on the deck.
pub fn check_resolution(params: &RunParams, deck: f64) -> Result<f64> {
    let t = exit_time(params, deck)?;
    let steps = t / params.dt;
    if steps < MIN_STEPS_ON_DECK {
        return Err(VbiError::input(
            "",
            "run.dt",
            format!(
                "= {} s: an axle crosses the {deck} m deck in {t:.4e} s, only {steps:.2} steps, so the peak response would be missed; use dt <= {:.3e} s (the crossing time / {})",
                num(params.dt),
                t / WARN_STEPS_ON_DECK,
                WARN_STEPS_ON_DECK
            ),
        ));
    }
    Ok(steps)
}

/// Time until the last axle leaves the deck under u(t) = v t + ½ a t².
pub fn exit_time(params: &RunParams, distance: f64) -> Result<f64> {
    let (v, a) = (params.speed, params.acceleration);
    if a == 0.0 {
        return Ok(distance / v);
    }
    let disc = v * v + 2.0 * a * distance;
    if disc < 0.0 {
        return Err(VbiError::input(
            "",
            "run.acceleration",
            format!("= {} m/s^2: the vehicle stops after {:.3} m, before its last axle leaves the bridge ({distance:.3} m)", num(a), -v * v / (2.0 * a)),
        ));
    }
    Ok((disc.sqrt() - v) / a)
}
