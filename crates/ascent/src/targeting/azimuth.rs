//! Refinement of the launch azimuth on the simulation: vary the azimuth, achieve the target
//! inclination at cutoff.
//!
//! The spherical-trigonometry azimuth of [`crate::launch::launch_azimuth_rad`] is an impulsive
//! estimate; a real ascent steers for minutes while the planet turns under it. From that
//! estimate a bracket is widened until the inclination error at cutoff changes sign, then
//! Brent's root finder (argmin's `BrentRoot`) solves it on the exact simulation.

use crate::flight::{Flight, FlightError};
use crate::launch::{AzimuthBranch, LaunchAzimuth};
use crate::mission::Mission;
use crate::targeting::{Goal, Vary};

/// Tolerance of the refined azimuth (rad): 6e-8°, far below any inclination requirement.
const AZIMUTH_TOLERANCE_RAD: f64 = 1e-9;

/// Half-width of the first bracket around the analytic azimuth (rad); doubled until the
/// inclination error changes sign.
const FIRST_BRACKET_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Widest half-bracket tried (rad).
const LAST_BRACKET_RAD: f64 = 16.0 * std::f64::consts::PI / 180.0;

/// Why no azimuth was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AzimuthError {
    #[error("this mission has no target inclination")]
    NoTargetInclination,
    #[error(
        "no azimuth within {half_width_deg}° of {analytic_deg}° reaches inclination \
         {inclination_deg}°"
    )]
    NoBracket {
        analytic_deg: f64,
        half_width_deg: f64,
        inclination_deg: f64,
    },
    #[error(transparent)]
    Flight(#[from] FlightError),
    #[error("the root finder failed: {0}")]
    Solver(String),
}

/// The refined azimuth and the flight it gives.
#[derive(Clone, Debug)]
pub struct AzimuthSolution {
    /// The formula's azimuth, where the refinement started (rad).
    pub analytic_rad: f64,
    /// The mission with the refined azimuth.
    pub mission: Mission,
    pub flight: Flight,
    /// Flights flown to find it.
    pub flights: usize,
}

impl Mission {
    /// This mission launched at another azimuth (rad).
    pub fn with_azimuth(&self, azimuth_rad: f64) -> Mission {
        let mut m = self.clone();
        m.environment.launch.azimuth_rad = azimuth_rad;
        m
    }

    /// The mission as it will fly: with its solved azimuth refined on the simulation when the
    /// scenario asks for it ([`LaunchAzimuth::Solved`] with `refine`), else unchanged.
    pub fn with_resolved_azimuth(self) -> Result<Mission, AzimuthError> {
        match self.environment.launch_azimuth {
            LaunchAzimuth::Solved { refine: true, .. } => Ok(self.with_targeted_azimuth()?.mission),
            _ => Ok(self),
        }
    }

    /// The mission whose azimuth puts the orbit at cutoff on the target inclination: from its
    /// current azimuth, a bracket widened until the inclination error changes sign, then Brent's
    /// method on the simulation.
    pub fn with_targeted_azimuth(&self) -> Result<AzimuthSolution, AzimuthError> {
        let target_rad = self
            .guidance
            .target
            .inclination_rad
            .ok_or(AzimuthError::NoTargetInclination)?;
        let branch = match self.environment.launch_azimuth {
            LaunchAzimuth::Solved { branch, .. } | LaunchAzimuth::Refined { branch, .. } => branch,
            LaunchAzimuth::Given => {
                if self.environment.launch.azimuth_rad.cos() >= 0.0 {
                    AzimuthBranch::Northbound
                } else {
                    AzimuthBranch::Southbound
                }
            }
        };
        // Vary the azimuth; achieve the target inclination at cutoff.
        let vary: Vary<f64, FlightError> = Vary::new(self, |m, az| Ok(m.with_azimuth(az)));
        let error = |azimuth_rad: f64| {
            vary.achieved(azimuth_rad, |flight| {
                flight.orbit.inclination_rad - target_rad
            })
        };
        let az0 = self.environment.launch.azimuth_rad;
        let e0 = error(az0)?;
        let azimuth_rad = if e0 == 0.0 {
            az0
        } else {
            let mut half = FIRST_BRACKET_RAD;
            let (a, b) = loop {
                if error(az0 - half)?.signum() != e0.signum() {
                    break (az0 - half, az0);
                }
                if error(az0 + half)?.signum() != e0.signum() {
                    break (az0, az0 + half);
                }
                half *= 2.0;
                if half > LAST_BRACKET_RAD {
                    return Err(AzimuthError::NoBracket {
                        analytic_deg: az0.to_degrees(),
                        half_width_deg: LAST_BRACKET_RAD.to_degrees(),
                        inclination_deg: target_rad.to_degrees(),
                    });
                }
            };
            Goal(error)
                .root(a, b, AZIMUTH_TOLERANCE_RAD, 100)
                .map_err(AzimuthError::Solver)?
        };
        let mut mission = self.with_azimuth(azimuth_rad.rem_euclid(std::f64::consts::TAU));
        mission.environment.launch_azimuth = LaunchAzimuth::Refined {
            branch,
            analytic_rad: az0,
        };
        let flight = vary.fly_mission(&mission)?;
        Ok(AzimuthSolution {
            analytic_rad: az0,
            mission,
            flight,
            flights: vary.flights(),
        })
    }
}
