//! Tangent targeting: vary the coefficients (a, b) of tan χ = (a + b t) / (1 + c t) that
//! put the vehicle on the circular target orbit, solved on the exact simulation.
//!
//! The law cuts off when the semi-major axis reaches the target radius, so two conditions at
//! cutoff make the orbit the circular target: radius r = r_target and radial velocity ṙ = 0.
//! A coarse scan over the initial and final steering angles finds a start, and Newton's
//! method with a finite-difference Jacobian (steps halved while they do not reduce the miss)
//! solves the two conditions for (a, b). Every law without coefficients shares the solved
//! pair: one law with `epoch = liftoff` on two stages is one steering program across both.

use nalgebra::{Matrix2, Vector2};

use crate::flight::{Flight, FlightError};
use crate::guidance::{GuidanceLaw, TangentCoefficients};
use crate::mission::Mission;
use crate::targeting::Vary;

/// Steering angles of the scan, above the horizontal, at the start and at the end of the
/// laws' burns (deg).
const START_ANGLES_DEG: [f64; 8] = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0];
const END_ANGLES_DEG: [f64; 8] = [-50.0, -40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0];

/// The miss is in km of radius and m/s of radial velocity; met to 1 cm and 10 µm/s.
const MISS_TOLERANCE: f64 = 1e-5;
const MAX_NEWTON_STEPS: usize = 40;
const MAX_HALVINGS: usize = 12;
/// Finite-difference steps in a and in b (1/s).
const STEP_A: f64 = 1e-7;
const STEP_B_PER_S: f64 = 1e-9;

/// Why targeting found no coefficients.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TangentTargetingError {
    #[error("no stage flies a `linear_tangent` law without coefficients")]
    NothingToSolve,
    #[error(
        "no linear tangent steering reaches the target orbit (best miss: {radius_km:.3} km \
         in radius, {radial_speed_m_s:.3} m/s in radial speed)"
    )]
    NoSolution {
        radius_km: f64,
        radial_speed_m_s: f64,
    },
    #[error(transparent)]
    Flight(#[from] FlightError),
}

/// The solved coefficients and the flight they give.
#[derive(Clone, Debug)]
pub struct TangentSolution {
    pub coefficients: TangentCoefficients,
    /// The mission with the coefficients in place.
    pub mission: Mission,
    pub flight: Flight,
    /// Flights flown to find them.
    pub flights: usize,
}

impl Mission {
    /// This mission with `coefficients` in every tangent law that has none.
    pub fn with_tangent_coefficients(&self, coefficients: TangentCoefficients) -> Mission {
        let mut m = self.clone();
        for law in &mut m.guidance.laws {
            if let GuidanceLaw::LinearTangent(s) = law
                && s.coefficients.is_none()
            {
                s.coefficients = Some(coefficients);
            }
        }
        m
    }

    /// Whether some law still needs its coefficients solved.
    pub fn needs_targeting(&self) -> bool {
        self.guidance.laws.iter().any(GuidanceLaw::needs_targeting)
    }
}

/// (r − r_target in km, ṙ in m/s) at the end of powered flight, or where the flight ended:
/// the goal the coefficients achieve.
fn miss_at(
    vary: &Vary<TangentCoefficients, FlightError>,
    c: TangentCoefficients,
) -> Result<Vector2<f64>, FlightError> {
    let target = vary
        .mission()
        .guidance
        .target
        .radius_m(&vary.mission().environment.body);
    vary.achieved(c, |flight| {
        let end = flight
            .seco
            .as_ref()
            .or(flight.samples.last())
            .map(|s| s.state)
            .expect("a flight records its end");
        let r = end.r.norm();
        Vector2::new((r - target) / 1e3, end.v.dot(&end.r) / r)
    })
}

/// Duration of the burns the tangent laws fly at full thrust (s), to scale the scan.
fn tangent_burn_time_s(mission: &Mission) -> f64 {
    mission
        .guidance
        .laws
        .iter()
        .zip(&mission.vehicle.stages)
        .filter(|(law, _)| law.needs_targeting())
        .map(|(_, stage)| stage.burn_time_s())
        .sum()
}

/// Solves the coefficients of the mission's tangent laws that have none.
pub fn solve_linear_tangent(mission: &Mission) -> Result<TangentSolution, TangentTargetingError> {
    if !mission.needs_targeting() {
        return Err(TangentTargetingError::NothingToSolve);
    }
    let vary: Vary<TangentCoefficients, FlightError> =
        Vary::new(mission, |m, c| Ok(m.with_tangent_coefficients(c)));
    // The scan: straight lines in tan χ from each start angle to each end angle.
    let burn = tangent_burn_time_s(mission).max(1.0);
    let mut best: Option<(TangentCoefficients, Vector2<f64>)> = None;
    for start in START_ANGLES_DEG {
        for end in END_ANGLES_DEG {
            let a = start.to_radians().tan();
            let c = TangentCoefficients {
                a,
                b_per_s: (end.to_radians().tan() - a) / burn,
            };
            let miss = miss_at(&vary, c)?;
            if best.is_none_or(|(_, m)| miss.norm() < m.norm()) {
                best = Some((c, miss));
            }
        }
    }
    let (mut c, mut miss) = best.expect("the scan flies");
    let to_vector = |c: TangentCoefficients| Vector2::new(c.a, c.b_per_s);
    let from_vector = |x: Vector2<f64>| TangentCoefficients {
        a: x[0],
        b_per_s: x[1],
    };
    for _ in 0..MAX_NEWTON_STEPS {
        if miss.norm() < MISS_TOLERANCE {
            let mission = vary.with(c)?;
            let flight = vary.fly_mission(&mission)?;
            return Ok(TangentSolution {
                coefficients: c,
                mission,
                flight,
                flights: vary.flights(),
            });
        }
        let x = to_vector(c);
        let da = miss_at(&vary, from_vector(x + Vector2::new(STEP_A, 0.0)))?;
        let db = miss_at(&vary, from_vector(x + Vector2::new(0.0, STEP_B_PER_S)))?;
        let jacobian = Matrix2::from_columns(&[(da - miss) / STEP_A, (db - miss) / STEP_B_PER_S]);
        let Some(mut step) = jacobian.lu().solve(&(-miss)) else {
            break;
        };
        let mut improved = false;
        for _ in 0..MAX_HALVINGS {
            let trial = from_vector(x + step);
            let m = miss_at(&vary, trial)?;
            if m.norm() < miss.norm() {
                (c, miss) = (trial, m);
                improved = true;
                break;
            }
            step /= 2.0;
        }
        if !improved {
            break;
        }
    }
    Err(TangentTargetingError::NoSolution {
        radius_km: miss[0],
        radial_speed_m_s: miss[1],
    })
}
