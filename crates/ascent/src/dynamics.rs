//! The point-mass equations of motion in the planet-centred inertial frame.
//!
//! ```text
//! dr/dt = v
//! dv/dt = g(r) + (F / m) t̂ − (½ ρ |v_rel| S C_D / m) v_rel
//! dm/dt = −ṁ
//! ```
//!
//! with g the body's gravity, F the thrust along the guidance's unit vector t̂ (less the
//! ambient-pressure loss of engines with a nozzle exit area), ṁ the propellant flow (the seed's
//! section III), and, when the vehicle has aerodynamics, drag against the velocity relative to
//! the co-rotating atmosphere v_rel = v − ω × r, with C_D a function of the Mach number
//! |v_rel| / a(h).

use nalgebra::Vector3;

use crate::aerodynamics::Drag;
use crate::atmosphere::Atmosphere;
use crate::body::Body;
use crate::guidance::{FlightContext, Guidance, Steering};
use crate::state::{STATE_DIM, State, derivative_vector};

/// The engines of the burning stage under a guidance law.
pub struct PoweredFlight<'a> {
    pub guidance: &'a dyn Guidance,
    pub ctx: FlightContext<'a>,
    /// The air whose pressure reduces the thrust of engines with a nozzle exit area.
    pub ambient: &'a dyn Atmosphere,
}

impl PoweredFlight<'_> {
    /// Thrust force (N, PCI), mass flow (kg/s) and the commanded steering at a state. The
    /// throttle is held within the engine's [minimum, 1].
    #[inline]
    pub fn thrust(&self, t: f64, state: &State) -> (Vector3<f64>, f64, Steering) {
        let mut steering = self.guidance.steer(t, state, &self.ctx);
        let stage = self.ctx.stage();
        steering.throttle = steering.throttle.clamp(stage.engine.min_throttle, 1.0);
        let pressure = if stage.engine.feels_ambient_pressure() {
            self.ambient
                .air(self.ctx.body.altitude_m(&state.r))
                .pressure_pa
        } else {
            0.0
        };
        let force = stage.thrust_at_n(pressure, steering.throttle) * steering.direction;
        (force, steering.throttle * stage.mass_flow_kg_s(), steering)
    }
}

/// Equations of motion of one flight segment: gravity, thrust when powered, drag when the
/// vehicle has aerodynamics.
pub struct EquationsOfMotion<'a> {
    pub body: &'a Body,
    pub powered: Option<PoweredFlight<'a>>,
    pub drag: Option<Drag<'a>>,
}

impl EquationsOfMotion<'_> {
    /// Thrust force, mass flow and steering when powered.
    #[inline]
    pub fn thrust(&self, t: f64, state: &State) -> Option<(Vector3<f64>, f64, Steering)> {
        self.powered.as_ref().map(|p| p.thrust(t, state))
    }

    /// The time derivative of the state.
    #[inline]
    pub fn derivative(&self, t: f64, state: &State) -> [f64; STATE_DIM] {
        let mut a = self.body.gravity(&state.r);
        let mut mdot = 0.0;
        if let Some((force, flow, _)) = self.thrust(t, state) {
            a += force / state.m;
            mdot = flow;
        }
        if let Some(drag) = &self.drag {
            a += drag.force(self.body, state) / state.m;
        }
        derivative_vector(&state.v, &a, -mdot)
    }
}

impl ode::System<STATE_DIM> for EquationsOfMotion<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; STATE_DIM], dydt: &mut [f64; STATE_DIM]) {
        *dydt = self.derivative(t, &State::from_vector(y));
    }
}
