//! Pitch targeting: vary the pitch-over angle; achieve the target orbit with the most
//! propellant left. The stage-1 pitch-over angle that reaches the target
//! orbit with the most propellant left (the largest SECO mass).
//!
//! The seed's author found 4.35° "after repeated trial and error". Here a coarse scan of the
//! bracket finds the best pitch that reaches orbit, and Brent's method (argmin's `BrentOpt`:
//! parabolic steps with golden-section safeguards) refines it between the scan's neighbours.
//! Pitches that miss the orbit score below every pitch that reaches it, so the objective stays
//! unimodal across the edge of the feasible range.
//!
//! Constraints on the orbit reached ("periapsis at least 199 km") are solved the same way:
//! the edge of the range of pitches that meet them is a root of the constraint margin, found
//! by argmin's `BrentRoot` on the exact simulation, and the constrained best is the better of
//! the interior optimum and the edges.

use argmin::core::Executor;
use argmin::solver::brent::BrentOpt;

use crate::flight::{Flight, FlightError, Outcome};
use crate::guidance::GuidanceLaw;
use crate::mission::Mission;
use crate::targeting::{Goal, Vary};

/// Points of the coarse scan over the bracket.
const SCAN_POINTS: usize = 24;

/// Brent's absolute tolerance on the pitch angle (rad): 6e-8°.
const PITCH_TOLERANCE_RAD: f64 = 1e-9;

/// Added to the cost of a pitch that does not reach orbit (kg).
const MISS_PENALTY_KG: f64 = 1e9;

/// Why targeting found no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TargetingError {
    #[error("no stage of this mission flies a law with a pitch-over angle")]
    NoPitchLaw,
    #[error("no pitch-over angle between {lo_deg}° and {hi_deg}° reaches orbit")]
    NoOrbit { lo_deg: f64, hi_deg: f64 },
    #[error(
        "no pitch-over angle between {lo_deg}° and {hi_deg}° reaches orbit within the constraints"
    )]
    NoFeasible { lo_deg: f64, hi_deg: f64 },
    #[error("invalid pitch bracket: {0}")]
    Bracket(String),
    #[error(transparent)]
    Flight(#[from] FlightError),
    #[error("the 1-D optimiser failed: {0}")]
    Solver(String),
}

/// The targeted pitch-over angle and the flight it gives.
#[derive(Clone, Debug)]
pub struct PitchSolution {
    pub pitch_rad: f64,
    /// The mission with the solved pitch.
    pub mission: Mission,
    pub flight: Flight,
    /// Flights flown to find it.
    pub flights: usize,
    /// Pitches below and above the solution where a constraint becomes active (rad): the
    /// ends of the range that meets the constraints, where a constraint (not the bracket or
    /// the orbit) sets them.
    pub constraint_edges_rad: (Option<f64>, Option<f64>),
}

impl Mission {
    /// This mission with the pitch-over angle of its first law that has one set to
    /// `pitch_rad`; `None` when no law has one.
    pub fn with_pitch(&self, pitch_rad: f64) -> Option<Mission> {
        let mut m = self.clone();
        *m.guidance
            .laws
            .iter_mut()
            .find_map(GuidanceLaw::pitch_over_angle_mut)? = pitch_rad;
        Some(m)
    }
}

/// A requirement on the osculating orbit at cutoff that a targeted pitch must also meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OrbitConstraint {
    /// Periapsis altitude at least this (m).
    MinPeriapsisAltitude(f64),
    /// Apoapsis altitude at most this (m).
    MaxApoapsisAltitude(f64),
}

impl OrbitConstraint {
    /// How far inside the constraint the flight ends (m): ≥ 0 when it is met.
    pub fn margin_m(&self, mission: &Mission, flight: &Flight) -> f64 {
        let radius = mission.environment.body.equatorial_radius_m;
        match *self {
            OrbitConstraint::MinPeriapsisAltitude(h) => {
                flight.orbit.periapsis_radius_m - radius - h
            }
            // An unbound orbit is far outside; keep the margin finite for the root finder.
            OrbitConstraint::MaxApoapsisAltitude(h) => {
                h - (flight.orbit.apoapsis_radius_m.min(UNBOUND_APOAPSIS_M) - radius)
            }
        }
    }
}

/// Stand-in apoapsis radius of an unbound orbit (m).
const UNBOUND_APOAPSIS_M: f64 = 1e12;

/// A constraint edge found by the root finder counts as met within this margin (m).
const EDGE_TOLERANCE_M: f64 = 1e-3;

/// Brent's absolute tolerance on a constraint edge (rad).
const EDGE_PITCH_TOLERANCE_RAD: f64 = 1e-11;

/// Flies pitch-over angles of one mission, counting the flights.
struct PitchFlights<'a> {
    vary: Vary<'a, f64, TargetingError>,
    constraints: &'a [OrbitConstraint],
}

impl PitchFlights<'_> {
    fn fly(&self, pitch_rad: f64) -> Result<Flight, TargetingError> {
        self.vary.fly(pitch_rad)
    }

    /// The smallest constraint margin (m); +∞ without constraints.
    fn margin_m(&self, flight: &Flight) -> f64 {
        self.constraints
            .iter()
            .map(|c| c.margin_m(self.vary.mission(), flight))
            .fold(f64::INFINITY, f64::min)
    }

    /// Reaches orbit and meets every constraint to `tolerance_m`.
    fn feasible(&self, flight: &Flight, tolerance_m: f64) -> bool {
        flight.outcome == Outcome::Orbit && self.margin_m(flight) >= -tolerance_m
    }

    fn seco_mass(flight: &Flight) -> f64 {
        flight.seco.as_ref().map_or(0.0, |s| s.state.m)
    }

    /// The pitch between `a` (feasible) and `b` (in orbit, outside a constraint) where the
    /// smallest margin crosses zero.
    fn edge(&self, a: f64, b: f64) -> Result<f64, TargetingError> {
        let margin =
            Goal(|pitch_rad: f64| Ok::<_, TargetingError>(self.margin_m(&self.fly(pitch_rad)?)));
        margin
            .root(a.min(b), a.max(b), EDGE_PITCH_TOLERANCE_RAD, 200)
            .map_err(TargetingError::Solver)
    }
}

/// The pitch-over angle in `bracket_rad` that reaches orbit with the largest SECO mass.
pub fn best_pitch(
    mission: &Mission,
    bracket_rad: (f64, f64),
) -> Result<PitchSolution, TargetingError> {
    best_pitch_subject_to(mission, bracket_rad, &[])
}

/// The pitch-over angle in `bracket_rad` with the largest SECO mass among those that reach
/// orbit and meet every constraint.
///
/// A scan finds the feasible scan point with the largest SECO mass. The SECO mass is unimodal
/// in the pitch, so within the range of feasible pitches around that point the constrained
/// best is either the unconstrained best or an edge of the range. Where a scan neighbour
/// reaches orbit but breaks a constraint, argmin's `BrentRoot` places the edge (the pitch where
/// the smallest margin is zero) on the exact simulation; `BrentOpt` refines the best inside
/// the edges, and the better of it and the edges is the answer. (The feasible pitches need not
/// be one interval: the seed's periapsis has a minimum near 4.4°, so "periapsis ≥ 197.5 km"
/// holds below about 3.96° and above about 5.52°; the scan picks the better range.)
pub fn best_pitch_subject_to(
    mission: &Mission,
    bracket_rad: (f64, f64),
    constraints: &[OrbitConstraint],
) -> Result<PitchSolution, TargetingError> {
    let (lo, hi) = bracket_rad;
    if !(lo.is_finite()
        && hi.is_finite()
        && lo > 0.0
        && hi > lo
        && hi < std::f64::consts::FRAC_PI_2)
    {
        return Err(TargetingError::Bracket(format!(
            "need 0° < low < high < 90°, got {}° to {}°",
            lo.to_degrees(),
            hi.to_degrees()
        )));
    }
    mission.with_pitch(lo).ok_or(TargetingError::NoPitchLaw)?;
    let flights = PitchFlights {
        vary: Vary::new(mission, |m, pitch_rad| {
            m.with_pitch(pitch_rad).ok_or(TargetingError::NoPitchLaw)
        }),
        constraints,
    };
    let step = (hi - lo) / (SCAN_POINTS - 1) as f64;
    let pitch = |i: usize| (lo + step * i as f64).min(hi);
    let scan = (0..SCAN_POINTS)
        .map(|i| flights.fly(pitch(i)))
        .collect::<Result<Vec<_>, _>>()?;
    let best = scan
        .iter()
        .enumerate()
        .filter(|(_, f)| flights.feasible(f, 0.0))
        .max_by(|a, b| PitchFlights::seco_mass(a.1).total_cmp(&PitchFlights::seco_mass(b.1)))
        .map(|(i, _)| i);
    let Some(i) = best else {
        return Err(if scan.iter().any(|f| f.outcome == Outcome::Orbit) {
            TargetingError::NoFeasible {
                lo_deg: lo.to_degrees(),
                hi_deg: hi.to_degrees(),
            }
        } else {
            TargetingError::NoOrbit {
                lo_deg: lo.to_degrees(),
                hi_deg: hi.to_degrees(),
            }
        });
    };
    // A neighbour in orbit but outside a constraint: the edge lies between it and the best.
    let constraint_edge = |j: Option<usize>| -> Result<Option<f64>, TargetingError> {
        match j {
            Some(j) if scan[j].outcome == Outcome::Orbit && !flights.feasible(&scan[j], 0.0) => {
                flights.edge(pitch(i), pitch(j)).map(Some)
            }
            _ => Ok(None),
        }
    };
    let below = constraint_edge(i.checked_sub(1))?;
    let above = constraint_edge((i + 1 < SCAN_POINTS).then_some(i + 1))?;
    let a = below.unwrap_or(pitch(i.saturating_sub(1)));
    let b = above.unwrap_or(pitch(i + 1));
    let solver = BrentOpt::new(a, b).set_tolerance(f64::EPSILON.sqrt(), PITCH_TOLERANCE_RAD);
    // SECO mass as a cost to minimise, with flights that miss the orbit or a constraint
    // penalised.
    let seco_mass_cost = Goal(|pitch_rad: f64| {
        let flight = flights.fly(pitch_rad)?;
        let mass = PitchFlights::seco_mass(&flight);
        Ok::<_, TargetingError>(if flights.feasible(&flight, 0.0) {
            -mass
        } else {
            MISS_PENALTY_KG - mass
        })
    });
    let result = Executor::new(seco_mass_cost, solver)
        .configure(|state| state.max_iters(200))
        .run()
        .map_err(|e| TargetingError::Solver(e.to_string()))?;
    let inside = result
        .state()
        .best_param
        .ok_or_else(|| TargetingError::Solver("no best point".to_string()))?;
    // The best of the interior optimum and the constraint edges.
    let mut chosen: Option<(f64, Flight)> = None;
    for p in [Some(inside), below, above].into_iter().flatten() {
        let flight = flights.fly(p)?;
        let better = chosen
            .as_ref()
            .is_none_or(|(_, f)| PitchFlights::seco_mass(&flight) > PitchFlights::seco_mass(f));
        if flights.feasible(&flight, EDGE_TOLERANCE_M) && better {
            chosen = Some((p, flight));
        }
    }
    let (pitch_rad, flight) = chosen.unwrap_or_else(|| (pitch(i), scan[i].clone()));
    let solved = flights.vary.with(pitch_rad)?;
    Ok(PitchSolution {
        pitch_rad,
        mission: solved,
        flight,
        flights: flights.vary.flights(),
        constraint_edges_rad: (below, above),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::FlyOptions;
    use crate::scenario::Scenario;

    #[test]
    fn seed_best_pitch_is_the_reference_optimum() {
        // The reference: 4.333° ± 0.003°, SECO mass 32,687.7 ± 0.5 kg, Δv 4249.5 ± 0.5 m/s; the
        // seed's 4.35° is within 4 kg of it.
        let mission = Scenario::seed().to_mission().unwrap();
        let bracket = (2f64.to_radians(), 8f64.to_radians());
        let s = best_pitch(&mission, bracket).unwrap();
        let mass = s.flight.seco.as_ref().unwrap().state.m;
        assert!(
            (s.pitch_rad.to_degrees() - 4.333).abs() < 0.003,
            "{}",
            s.pitch_rad.to_degrees()
        );
        assert!((mass - 32_687.7).abs() < 0.5, "{mass}");
        assert!((s.flight.budget.ideal_m_s - 4249.5).abs() < 0.5);
        let seed = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let seed_mass = seed.seco.as_ref().unwrap().state.m;
        assert!(mass > seed_mass && mass - seed_mass < 4.0);
        // Neighbouring angles do worse: it is a maximum.
        for d in [-0.01f64, 0.01] {
            let f = mission
                .with_pitch(s.pitch_rad + d.to_radians())
                .unwrap()
                .fly(&FlyOptions::SUMMARY_ONLY)
                .unwrap();
            assert!(f.seco.unwrap().state.m < mass);
        }
    }

    #[test]
    fn periapsis_constraint_moves_the_pitch_to_the_edge_where_it_holds() {
        // The seed's best pitch gives a periapsis of 196.9 km. Asking for 197.5 km moves the
        // answer to the edge of the feasible range, near 3.96°: there the periapsis is 197.5 km
        // (to the edge tolerance, checked by an independent flight), 0.001° outward it is more
        // (feasible) and 0.001° inward less, and the SECO mass is below the unconstrained best.
        let mission = Scenario::seed().to_mission().unwrap();
        let bracket = (2f64.to_radians(), 8f64.to_radians());
        let free = best_pitch(&mission, bracket).unwrap();
        let h = 197.5e3;
        let s = best_pitch_subject_to(
            &mission,
            bracket,
            &[OrbitConstraint::MinPeriapsisAltitude(h)],
        )
        .unwrap();
        let radius = mission.environment.body.equatorial_radius_m;
        let periapsis_at = |deg: f64| {
            let f = mission
                .with_pitch(deg.to_radians())
                .unwrap()
                .fly(&FlyOptions::SUMMARY_ONLY)
                .unwrap();
            (f.orbit.periapsis_radius_m - radius, f.seco.unwrap().state.m)
        };
        let deg = s.pitch_rad.to_degrees();
        assert!((3.9..4.0).contains(&deg), "{deg}");
        let (periapsis, mass) = periapsis_at(deg);
        assert!((periapsis - h).abs() < EDGE_TOLERANCE_M, "{periapsis}");
        assert!(periapsis_at(deg - 0.001).0 > h && periapsis_at(deg + 0.001).0 < h);
        assert_eq!(s.constraint_edges_rad.1, Some(s.pitch_rad));
        assert!(mass < free.flight.seco.unwrap().state.m - 1000.0);
    }

    #[test]
    fn an_inactive_constraint_leaves_the_best_pitch() {
        let mission = Scenario::seed().to_mission().unwrap();
        let bracket = (2f64.to_radians(), 8f64.to_radians());
        let free = best_pitch(&mission, bracket).unwrap();
        let s = best_pitch_subject_to(
            &mission,
            bracket,
            &[OrbitConstraint::MinPeriapsisAltitude(150e3)],
        )
        .unwrap();
        assert!((s.pitch_rad - free.pitch_rad).abs() < 1e-9);
    }

    #[test]
    fn a_bracket_without_orbit_is_an_error() {
        let mission = Scenario::seed().to_mission().unwrap();
        let err = best_pitch(&mission, (7f64.to_radians(), 9f64.to_radians())).unwrap_err();
        assert!(matches!(err, TargetingError::NoOrbit { .. }), "{err}");
    }
}
