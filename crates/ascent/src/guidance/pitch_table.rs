//! Steering from a table: the thrust's angle above the local horizon, in the launch plane,
//! against time since the stage's ignition, linearly interpolated.
//!
//! This is how POST-style tools and the optimiser (`crate::optimize`) express an open-loop
//! steering history. Between two table times the angle is linear in time; before the first
//! time and after the last it is held. Two equal consecutive times make a step: the angle
//! jumps there to the second value. Every table time inside the burn is an event of the law,
//! so no integration step straddles a kink or a step of the steering.
//!
//! The law cuts off when the orbital energy reaches the target's (the semi-major axis reaches
//! the target radius), as the seed's stage-2 law does; a stage that never gets there burns to
//! depletion.

use std::sync::Arc;

use nalgebra::Vector3;
use ode::Direction;

use super::seed::downrange_horizontal;
use super::{FlightContext, Guidance, Phase, Steering, Transition};
use crate::state::State;

/// Why a table is not a steering history.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SteeringTableError {
    #[error("needs at least one entry")]
    Empty,
    #[error("{times} times but {angles} angles")]
    Lengths { times: usize, angles: usize },
    #[error("entry {index}: {reason}")]
    Entry { index: usize, reason: String },
}

/// A validated steering history of one stage: times from ignition (s, non-decreasing, at most
/// two equal in a row) and angles above the local horizon (rad, in [−π/2, π/2]).
#[derive(Clone, Debug, PartialEq)]
pub struct SteeringTable {
    times_s: Vec<f64>,
    angles_rad: Vec<f64>,
}

impl SteeringTable {
    pub fn new(times_s: Vec<f64>, angles_rad: Vec<f64>) -> Result<Self, SteeringTableError> {
        if times_s.len() != angles_rad.len() {
            return Err(SteeringTableError::Lengths {
                times: times_s.len(),
                angles: angles_rad.len(),
            });
        }
        if times_s.is_empty() {
            return Err(SteeringTableError::Empty);
        }
        let entry = |index: usize, reason: &str| SteeringTableError::Entry {
            index,
            reason: reason.to_string(),
        };
        for (i, (&t, &a)) in times_s.iter().zip(&angles_rad).enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(entry(i, "time must be finite and >= 0"));
            }
            if !(a.is_finite() && a.abs() <= std::f64::consts::FRAC_PI_2) {
                return Err(entry(i, "angle must be finite and within ±90°"));
            }
            if i > 0 && t < times_s[i - 1] {
                return Err(entry(i, "times must not decrease"));
            }
            if i > 1 && t == times_s[i - 1] && t == times_s[i - 2] {
                return Err(entry(i, "at most two entries may share a time (a step)"));
            }
        }
        Ok(SteeringTable {
            times_s,
            angles_rad,
        })
    }

    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    pub fn angles_rad(&self) -> &[f64] {
        &self.angles_rad
    }

    /// Number of table times at or before `stage_time_s`.
    fn passed(&self, stage_time_s: f64) -> usize {
        self.times_s.partition_point(|&t| t <= stage_time_s)
    }

    /// The angle on the piece after `passed` table times, at `stage_time_s` (rad).
    fn angle_on(&self, passed: usize, stage_time_s: f64) -> f64 {
        let n = self.times_s.len();
        match passed {
            0 => self.angles_rad[0],
            k if k >= n => self.angles_rad[n - 1],
            k => {
                let (t0, t1) = (self.times_s[k - 1], self.times_s[k]);
                let (a0, a1) = (self.angles_rad[k - 1], self.angles_rad[k]);
                a0 + (a1 - a0) * (stage_time_s - t0) / (t1 - t0)
            }
        }
    }

    /// The interpolated angle at a time since ignition (rad); at a step, the later value.
    pub fn angle_at(&self, stage_time_s: f64) -> f64 {
        self.angle_on(self.passed(stage_time_s), stage_time_s)
    }
}

/// The unit vector in the launch plane at `angle_rad` above the local horizon, downrange:
/// cos χ · (downrange horizontal) + sin χ · r̂.
pub fn launch_plane_direction(angle_rad: f64, state: &State, ctx: &FlightContext) -> Vector3<f64> {
    let (s, c) = angle_rad.sin_cos();
    c * downrange_horizontal(&state.r, ctx) + s * state.r.normalize()
}

/// The pitch-table law of one flight: the table and the piece of it being flown.
#[derive(Clone, Debug)]
pub struct PitchTable {
    table: Arc<SteeringTable>,
    /// Table times passed so far.
    passed: usize,
}

impl PitchTable {
    pub fn new(table: Arc<SteeringTable>) -> PitchTable {
        PitchTable { table, passed: 0 }
    }

    fn energy_event(state: &State, ctx: &FlightContext) -> f64 {
        let energy = 0.5 * state.v.norm_squared() - ctx.body.gm_m3_s2 / state.r.norm();
        energy - ctx.target.energy_j_kg(ctx.body)
    }

    fn next_time_s(&self) -> Option<f64> {
        self.table.times_s.get(self.passed).copied()
    }
}

impl Guidance for PitchTable {
    fn phase(&self) -> Phase {
        Phase::PitchTable
    }

    fn start(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        if Self::energy_event(state, ctx) >= 0.0 {
            return Transition::Cutoff;
        }
        self.passed = self.passed.max(self.table.passed(t - ctx.ignition_time_s));
        Transition::Continue
    }

    fn steer(&self, t: f64, state: &State, ctx: &FlightContext) -> Steering {
        let chi = self.table.angle_on(self.passed, t - ctx.ignition_time_s);
        Steering::full_thrust(launch_plane_direction(chi, state, ctx))
    }

    fn events(&self) -> Vec<Direction> {
        // 0: cutoff at the target energy; 1: the next table time.
        match self.next_time_s() {
            Some(_) => vec![Direction::Rising, Direction::Rising],
            None => vec![Direction::Rising],
        }
    }

    fn event_value(&self, i: usize, t: f64, state: &State, ctx: &FlightContext) -> f64 {
        match (i, self.next_time_s()) {
            (1, Some(next)) => t - ctx.ignition_time_s - next,
            _ => Self::energy_event(state, ctx),
        }
    }

    fn on_event(&mut self, i: usize, _t: f64, _state: &State, _ctx: &FlightContext) -> Transition {
        if i == 0 {
            return Transition::Cutoff;
        }
        // Past this time and every one equal to it (a step); `start` catches up from there.
        let passed = self.next_time_s().map_or(self.passed, |next| {
            self.table.times_s.partition_point(|&t| t <= next)
        });
        self.passed = passed.max(self.passed + 1);
        Transition::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(t: &[f64], a_deg: &[f64]) -> SteeringTable {
        SteeringTable::new(t.to_vec(), a_deg.iter().map(|a| a.to_radians()).collect()).unwrap()
    }

    #[test]
    fn interpolates_linearly_holds_the_ends_and_steps_at_repeated_times() {
        let t = table(&[10.0, 20.0, 20.0, 40.0], &[80.0, 60.0, 30.0, 10.0]);
        let deg = |s: f64| t.angle_at(s).to_degrees();
        assert!((deg(0.0) - 80.0).abs() < 1e-12);
        assert!((deg(15.0) - 70.0).abs() < 1e-12);
        assert!((deg(19.999_999) - 60.0).abs() < 1e-5);
        assert!((deg(20.0) - 30.0).abs() < 1e-12);
        assert!((deg(30.0) - 20.0).abs() < 1e-12);
        assert!((deg(100.0) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_tables_that_are_not_histories() {
        let rad = |v: &[f64]| v.to_vec();
        assert_eq!(
            SteeringTable::new(vec![], vec![]),
            Err(SteeringTableError::Empty)
        );
        assert!(SteeringTable::new(vec![0.0, 1.0], rad(&[0.1])).is_err());
        assert!(SteeringTable::new(vec![0.0, 2.0, 1.0], rad(&[0.1, 0.1, 0.1])).is_err());
        assert!(SteeringTable::new(vec![1.0, 1.0, 1.0], rad(&[0.1, 0.2, 0.3])).is_err());
        assert!(SteeringTable::new(vec![0.0, f64::NAN], rad(&[0.1, 0.1])).is_err());
        assert!(SteeringTable::new(vec![0.0, 1.0], rad(&[0.1, 2.0])).is_err());
        assert!(SteeringTable::new(vec![-1.0, 1.0], rad(&[0.1, 0.1])).is_err());
    }
}
