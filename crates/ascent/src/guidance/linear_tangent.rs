//! Linear and bilinear tangent steering: the open-loop form of the minimum-propellant ascent
//! in uniform gravity (Bryson & Ho, *Applied Optimal Control*, 1975, chapter 2).
//!
//! ```text
//! tan χ = (a + b t) / (1 + c t)      thrust = unit((1 + c t) x̂ + (a + b t) ŷ)
//! ```
//!
//! with χ the thrust angle above the fixed inertial horizontal x̂ of the steering frame, ŷ its
//! vertical, and t the time since the frame's epoch. With c = 0 this is the linear tangent law
//! (optimal when the downrange distance at cutoff is free); c ≠ 0 gives the bilinear tangent
//! (optimal with all of the cutoff position given). The vector form keeps the direction
//! continuous where 1 + c t changes sign.
//!
//! The frame is fixed at the epoch: at the stage's ignition (x̂ the local horizontal downrange
//! in the launch plane, ŷ the local vertical), or at lift-off (the launch frame), which lets
//! one law with one (a, b) span several stages. The coefficients are solved on the exact
//! simulation by the tangent targeting solver (`solve_linear_tangent`). Cutoff, as for the seed's
//! explicit law, when the specific energy reaches the target orbit's (a = r_target).

use nalgebra::Vector3;
use ode::Direction;

use super::{FlightContext, Guidance, Phase, Steering, Transition};
use crate::state::State;

/// When the steering frame and the clock of the law start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentEpoch {
    /// At this stage's ignition, in the local horizontal and vertical there.
    Ignition,
    /// At lift-off, in the launch frame (mission time).
    Liftoff,
}

/// The coefficients of tan χ = (a + b t) / (1 + c t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentCoefficients {
    /// tan χ at the epoch.
    pub a: f64,
    /// Rate of the numerator (1/s).
    pub b_per_s: f64,
}

/// A linear (or bilinear) tangent law as the scenario gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearTangentSettings {
    pub epoch: TangentEpoch,
    /// `None` until solved by targeting.
    pub coefficients: Option<TangentCoefficients>,
    /// Rate of the denominator c (1/s); 0 for the linear tangent law.
    pub c_per_s: f64,
}

/// The law for one stage.
#[derive(Clone, Debug)]
pub struct LinearTangent {
    settings: LinearTangentSettings,
    coefficients: TangentCoefficients,
    /// Horizontal and vertical axes of the steering frame, and its epoch (s).
    frame: Option<(Vector3<f64>, Vector3<f64>, f64)>,
}

impl LinearTangent {
    /// The law with solved coefficients.
    pub fn new(settings: LinearTangentSettings, coefficients: TangentCoefficients) -> Self {
        LinearTangent {
            settings,
            coefficients,
            frame: None,
        }
    }

    /// The thrust direction at time `t`: unit((1 + c τ) x̂ + (a + b τ) ŷ), τ = t − epoch.
    pub fn direction(&self, t: f64) -> Option<Vector3<f64>> {
        let (x, y, epoch) = self.frame?;
        let tau = t - epoch;
        let TangentCoefficients { a, b_per_s } = self.coefficients;
        Some(((1.0 + self.settings.c_per_s * tau) * x + (a + b_per_s * tau) * y).normalize())
    }
}

impl Guidance for LinearTangent {
    fn phase(&self) -> Phase {
        Phase::LinearTangent
    }

    fn start(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        if self.frame.is_none() {
            self.frame = Some(match self.settings.epoch {
                TangentEpoch::Liftoff => (ctx.launch.downrange, ctx.launch.up, 0.0),
                TangentEpoch::Ignition => {
                    let up = state.r.normalize();
                    let horizontal = ctx.launch.plane_normal().cross(&up).normalize();
                    (horizontal, up, t)
                }
            });
        }
        if ctx.energy_past_target_j_kg(state) >= 0.0 {
            return Transition::Cutoff;
        }
        Transition::Continue
    }

    fn steer(&self, t: f64, state: &State, _ctx: &FlightContext) -> Steering {
        Steering::full_thrust(self.direction(t).unwrap_or_else(|| state.r.normalize()))
    }

    /// One event: the cutoff, when the energy reaches the target's.
    fn events(&self) -> Vec<Direction> {
        vec![Direction::Rising]
    }

    fn event_value(&self, _i: usize, _t: f64, state: &State, ctx: &FlightContext) -> f64 {
        ctx.energy_past_target_j_kg(state)
    }

    fn on_event(&mut self, _i: usize, _t: f64, _state: &State, _ctx: &FlightContext) -> Transition {
        Transition::Cutoff
    }
}
