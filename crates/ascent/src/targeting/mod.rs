//! Targeting on the exact simulation: vary one parameter of a mission, fly it, and solve for
//! the value whose flight achieves a goal.
//!
//! The model is GMAT's Target / Vary / Achieve sequence: a *Vary* names the parameter and how
//! a value of it goes into the mission ([`Vary`]), an *Achieve* is a goal measured on the
//! flight of that mission (a miss to drive to zero, or a figure to maximise), and a solver
//! (argmin's Brent methods, or Newton) drives the parameter. Each solver here is one such
//! sequence:
//!
//! - [`azimuth`]: vary the launch azimuth; achieve the target inclination at cutoff.
//! - [`pitch`]: vary the pitch-over angle; achieve the largest SECO mass, in orbit, within
//!   constraints on the orbit.
//! - [`tangent`]: vary the coefficients (a, b) of the tangent laws; achieve r = r_target and
//!   ṙ = 0 at cutoff.
//!
//! Every flight is the ordinary simulation of the whole mission (`FlyOptions::SUMMARY_ONLY`),
//! so a solution is exactly what `ascent run` flies.

pub mod azimuth;
pub mod pitch;
pub mod tangent;

use std::cell::Cell;
use std::fmt::Display;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentRoot;

use crate::flight::{Flight, FlightError};
use crate::mission::{FlyOptions, Mission};

pub use azimuth::{AzimuthError, AzimuthSolution};
pub use pitch::{
    OrbitConstraint, PitchSolution, TargetingError, best_pitch, best_pitch_subject_to,
};
pub use tangent::{TangentSolution, TangentTargetingError, solve_linear_tangent};

/// One varied parameter of a mission: the mission, how a value `P` of the parameter goes into
/// it (the error `E` when it cannot), and the count of flights flown while solving.
pub struct Vary<'a, P, E> {
    mission: &'a Mission,
    set: fn(&Mission, P) -> Result<Mission, E>,
    flights: Cell<usize>,
}

impl<'a, P, E: From<FlightError>> Vary<'a, P, E> {
    /// Varies a parameter of `mission`; `set` builds the mission with a value of it.
    pub fn new(mission: &'a Mission, set: fn(&Mission, P) -> Result<Mission, E>) -> Self {
        Vary {
            mission,
            set,
            flights: Cell::new(0),
        }
    }

    /// The mission whose parameter is varied, as given.
    pub fn mission(&self) -> &'a Mission {
        self.mission
    }

    /// The mission with the parameter at `value` (not flown).
    pub fn with(&self, value: P) -> Result<Mission, E> {
        (self.set)(self.mission, value)
    }

    /// Flies a mission (one of this parameter's), counting the flight.
    pub fn fly_mission(&self, mission: &Mission) -> Result<Flight, E> {
        self.flights.set(self.flights.get() + 1);
        Ok(mission.fly(&FlyOptions::SUMMARY_ONLY)?)
    }

    /// Flies the mission with the parameter at `value`.
    pub fn fly(&self, value: P) -> Result<Flight, E> {
        let mission = self.with(value)?;
        self.fly_mission(&mission)
    }

    /// What the flight with the parameter at `value` achieves, as `goal` measures it.
    pub fn achieved<G>(&self, value: P, goal: impl FnOnce(&Flight) -> G) -> Result<G, E> {
        Ok(goal(&self.fly(value)?))
    }

    /// Flights flown so far.
    pub fn flights(&self) -> usize {
        self.flights.get()
    }
}

/// A goal of a scalar parameter as argmin's cost function: the closure flies the mission at
/// the parameter and measures the flight (a miss for a root finder, a cost for a minimiser).
pub struct Goal<F>(pub F);

impl<F, E> CostFunction for Goal<F>
where
    F: Fn(f64) -> Result<f64, E>,
    E: Display,
{
    type Param = f64;
    type Output = f64;

    fn cost(&self, value: &f64) -> Result<f64, argmin::core::Error> {
        (self.0)(*value).map_err(|e| argmin::core::Error::msg(e.to_string()))
    }
}

impl<F, E> Goal<F>
where
    F: Fn(f64) -> Result<f64, E>,
    E: Display,
{
    /// The parameter in [`lo`, `hi`] at which the goal's miss is zero, located by argmin's
    /// `BrentRoot` to `tolerance` in at most `max_iters` flights; the solver's failure in words.
    pub fn root(self, lo: f64, hi: f64, tolerance: f64, max_iters: u64) -> Result<f64, String> {
        let result = Executor::new(self, BrentRoot::new(lo, hi, tolerance))
            .configure(|state| state.max_iters(max_iters))
            .run()
            .map_err(|e| e.to_string())?;
        result
            .state()
            .best_param
            .ok_or_else(|| "no root found".to_string())
    }
}
