//! The point-mass state and its equations of motion in the planet-centred inertial frame.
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

use crate::atmosphere::{AirState, Atmosphere};
use crate::body::Body;
use crate::guidance::{FlightContext, Guidance, Steering};
use crate::vehicle::Aerodynamics;

/// Size of the integrated state vector [r, v, m].
pub const STATE_DIM: usize = 7;

/// Position (m), velocity (m/s) and mass (kg), PCI frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub r: Vector3<f64>,
    pub v: Vector3<f64>,
    pub m: f64,
}

impl State {
    #[inline]
    pub fn from_vector(y: &[f64; STATE_DIM]) -> State {
        State {
            r: Vector3::new(y[0], y[1], y[2]),
            v: Vector3::new(y[3], y[4], y[5]),
            m: y[6],
        }
    }

    #[inline]
    pub fn to_vector(&self) -> [f64; STATE_DIM] {
        [
            self.r.x, self.r.y, self.r.z, self.v.x, self.v.y, self.v.z, self.m,
        ]
    }
}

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

/// Drag of the vehicle in an atmosphere.
#[derive(Clone, Copy, Debug)]
pub struct Drag<'a> {
    pub atmosphere: &'a dyn Atmosphere,
    pub aerodynamics: &'a Aerodynamics,
}

/// The air around the vehicle: Mach number and drag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirLoad {
    /// |v_rel| / a; `None` where there is no air (zero density).
    pub mach: Option<f64>,
    /// Drag force (N, PCI).
    pub drag: Vector3<f64>,
}

impl AirLoad {
    pub const NONE: AirLoad = AirLoad {
        mach: None,
        drag: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Mach number and drag at a state, for a vehicle with `aerodynamics` (none: no drag).
    #[inline]
    pub fn at(
        air: &AirState,
        body: &Body,
        state: &State,
        aerodynamics: Option<&Aerodynamics>,
    ) -> AirLoad {
        if air.density_kg_m3 == 0.0 {
            return AirLoad::NONE;
        }
        let v_rel = body.air_relative_velocity(&state.r, &state.v);
        let speed = v_rel.norm();
        let mach = if air.speed_of_sound_m_s > 0.0 {
            speed / air.speed_of_sound_m_s
        } else {
            0.0
        };
        let drag = match aerodynamics {
            Some(a) => {
                -0.5 * air.density_kg_m3
                    * speed
                    * a.reference_area_m2
                    * a.drag_coefficient.at(mach)
                    * v_rel
            }
            None => Vector3::zeros(),
        };
        AirLoad {
            mach: Some(mach),
            drag,
        }
    }
}

impl Drag<'_> {
    /// Mach number and drag force on a vehicle at `state` around `body`.
    #[inline]
    pub fn load(&self, body: &Body, state: &State) -> AirLoad {
        let air = self.atmosphere.air(body.altitude_m(&state.r));
        AirLoad::at(&air, body, state, Some(self.aerodynamics))
    }

    /// Drag force (N, PCI) on a vehicle at `state` around `body`.
    #[inline]
    pub fn force(&self, body: &Body, state: &State) -> Vector3<f64> {
        self.load(body, state).drag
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
        [state.v.x, state.v.y, state.v.z, a.x, a.y, a.z, -mdot]
    }
}

impl ode::System<STATE_DIM> for EquationsOfMotion<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; STATE_DIM], dydt: &mut [f64; STATE_DIM]) {
        *dydt = self.derivative(t, &State::from_vector(y));
    }
}
