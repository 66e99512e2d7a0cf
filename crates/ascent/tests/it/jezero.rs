//! An inclined ascent on the real Mars: the seed vehicle from Jezero crater (18.4° N, 77.5° E)
//! to a 200 km circular orbit of 25° inclination (`examples/jezero-25deg.toml`).
//!
//! The launch azimuth comes from spherical trigonometry with the rotation correction, checked
//! here against the formula written out independently; refined on the simulation, the orbit at
//! cutoff must have the target inclination within 0.05°.

use ascent::launch::LaunchAzimuth;
use ascent::{FlyOptions, Outcome, Scenario};

const JEZERO: &str = include_str!("../../../../examples/jezero-25deg.toml");

#[test]
fn analytic_azimuth_is_the_rotation_corrected_spherical_triangle() {
    let mission = Scenario::from_toml(JEZERO).unwrap().to_mission().unwrap();
    assert!(matches!(
        mission.environment.launch_azimuth,
        LaunchAzimuth::Solved { refine: true, .. }
    ));
    // The pad on the IAU ellipsoid: geocentric latitude and distance from the spin axis.
    let body = &mission.environment.body;
    let (a, f) = (body.equatorial_radius_m, body.flattening);
    let e2 = f * (2.0 - f);
    let phi = 18.4f64.to_radians();
    let n = a / (1.0 - e2 * phi.sin().powi(2)).sqrt();
    let (rho, z) = (n * phi.cos(), n * (1.0 - e2) * phi.sin());
    let geocentric = z.atan2(rho);
    // sin β_I = cos i / cos φ_c; tan β = (v sin β_I − ω ρ) / (v cos β_I), v circular at 200 km.
    let i = 25f64.to_radians();
    let beta_i = (i.cos() / geocentric.cos()).asin();
    let v = (body.gm_m3_s2 / (a + 200e3)).sqrt();
    let beta = (v * beta_i.sin() - body.rotation_rate_rad_s * rho).atan2(v * beta_i.cos());
    assert!((mission.environment.launch.azimuth_rad - beta).abs() < 1e-12);
    assert!(
        (beta.to_degrees() - 71.345).abs() < 0.001,
        "{}",
        beta.to_degrees()
    );
}

#[test]
fn jezero_ascent_reaches_25_degrees_within_0_05() {
    let mission = Scenario::from_toml(JEZERO).unwrap().to_mission().unwrap();
    // The impulsive formula alone misses by 0.4°: the ascent turns with the planet for minutes.
    let analytic = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
    let miss = analytic.orbit.inclination_rad.to_degrees() - 25.0;
    assert!(miss.abs() > 0.05, "{miss}");
    let solution = mission.with_targeted_azimuth().unwrap();
    let flight = &solution.flight;
    assert_eq!(flight.outcome, Outcome::Orbit, "{}", flight.message);
    let inclination = flight.orbit.inclination_rad.to_degrees();
    assert!((inclination - 25.0).abs() < 0.05, "{inclination}");
    // The seed's law still puts the orbit where it puts the equatorial one: 200 ± 4 km.
    let radius = mission.environment.body.equatorial_radius_m;
    for r in [
        flight.orbit.periapsis_radius_m,
        flight.orbit.apoapsis_radius_m,
    ] {
        assert!(
            ((r - radius) / 1e3 - 200.0).abs() < 4.0,
            "{}",
            (r - radius) / 1e3
        );
    }
    assert!(solution.flights < 30, "{} flights", solution.flights);
    // What `ascent run` flies is the same mission.
    let resolved = mission.with_resolved_azimuth().unwrap();
    assert_eq!(
        resolved.environment.launch.azimuth_rad,
        solution.mission.environment.launch.azimuth_rad
    );
}

#[test]
fn from_a_raised_pad_on_the_ellipsoid_the_vehicle_waits_for_its_pitch_over() {
    // 131 m above the IAU ellipsoid at 18.4° N the seed law sees the vehicle at rest on the
    // ground (the surface point below, raised to the pad, moves with it): the pitch-over comes
    // 100 m above the pad and the ascent reaches the orbit it reaches from the ellipsoid.
    let fly_from = |altitude_m: f64| {
        let mut scenario = Scenario::from_toml(JEZERO).unwrap();
        scenario.launch.altitude_m = altitude_m;
        let mission = scenario.to_mission().unwrap();
        let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let pitch_over_m = flight
            .event(ascent::EventKind::PhaseStart(
                ascent::guidance::Phase::PitchOver,
            ))
            .map(|e| e.sample.altitude_m);
        (flight.summary(&mission), pitch_over_m)
    };
    let (ground, _) = fly_from(0.0);
    let (raised, pitch_over_m) = fly_from(131.0);
    assert_eq!(raised.outcome, Outcome::Orbit, "{}", raised.message);
    let h = pitch_over_m.expect("a pitch-over");
    assert!((h - 231.0).abs() < 1e-6, "pitch-over at {h} m");
    let dt = raised.pitchover_time_s.unwrap() - ground.pitchover_time_s.unwrap();
    assert!(dt.abs() < 1e-3, "{dt} s");
    let dp = raised.periapsis_altitude_km - ground.periapsis_altitude_km;
    let di = raised.inclination_deg - ground.inclination_deg;
    assert!(dp.abs() < 1.0 && di.abs() < 0.01, "{dp} km, {di}°");
}
