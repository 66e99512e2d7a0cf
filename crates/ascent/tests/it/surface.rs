//! The surface is a located event in every phase: a vehicle that cannot lift off ends on the
//! pad as `no_liftoff`, one that starts on the surface going down impacts where it starts,
//! and no flight records a sample below the surface.

use ascent::{Flight, Mission, Outcome, Scenario};

const SEED: &str = include_str!("../../../../examples/seed.toml");
const ATMOS_09: &str = include_str!("../../../../examples/nesc-atmos-09.toml");

/// The seed with stage 1's engines at `thrust_n` each (stage 2 unchanged).
fn seed_with_stage_1_thrust(thrust_n: f64) -> Mission {
    let text = SEED.replacen(
        "thrust_n = 110100.0",
        &format!("thrust_n = {thrust_n:?}"),
        1,
    );
    Scenario::from_toml(&text).unwrap().to_mission().unwrap()
}

fn full_run(mission: &Mission) -> Flight {
    mission.fly(&mission.full_run()).unwrap()
}

/// The lowest recorded altitude (m).
fn lowest_altitude_m(flight: &Flight) -> f64 {
    flight
        .samples
        .iter()
        .map(|s| s.altitude_m)
        .fold(f64::INFINITY, f64::min)
}

/// The seed's weight on its equatorial pad (N), from the sphere's formula: m (μ/R² − ω² R),
/// gravity less the centripetal acceleration of the rotating ground.
fn seed_pad_weight_n(mission: &Mission) -> f64 {
    let b = &mission.environment.body;
    let r = b.equatorial_radius_m;
    let m0 = mission.vehicle.ignition_mass_kg(0);
    m0 * (b.gm_m3_s2 / (r * r) - b.rotation_rate_rad_s.powi(2) * r)
}

#[test]
fn thrust_below_the_weight_ends_as_no_liftoff_at_t_0() {
    let mission = seed_with_stage_1_thrust(1000.0);
    let flight = full_run(&mission);
    assert_eq!(flight.outcome, Outcome::NoLiftoff, "{}", flight.message);
    assert_eq!(flight.outcome.name(), "no_liftoff");
    let last = flight.samples.last().unwrap();
    assert_eq!(last.time_s, 0.0);
    assert!(lowest_altitude_m(&flight) >= -1e-6);
    // The message names the thrust (6 engines × 1000 N) and the weight on the pad.
    let weight = seed_pad_weight_n(&mission);
    assert!(flight.message.contains("6000.0 N"), "{}", flight.message);
    assert!(
        flight.message.contains(&format!("{weight:.1} N")),
        "{} (weight {weight:.1} N)",
        flight.message
    );
}

#[test]
fn the_liftoff_threshold_is_a_thrust_to_weight_of_one() {
    let mission = seed_with_stage_1_thrust(1000.0);
    let per_engine_at_unit_ratio = seed_pad_weight_n(&mission) / 6.0;
    let below = full_run(&seed_with_stage_1_thrust(0.99 * per_engine_at_unit_ratio));
    assert_eq!(below.outcome, Outcome::NoLiftoff, "{}", below.message);
    let above = full_run(&seed_with_stage_1_thrust(1.01 * per_engine_at_unit_ratio));
    assert_ne!(above.outcome, Outcome::NoLiftoff, "{}", above.message);
    // Barely lifting off, it rises, burns out and falls back: the impact is located.
    assert!(above.samples.last().unwrap().time_s > 1.0);
    assert!(
        lowest_altitude_m(&above) >= -1e-6,
        "{}",
        lowest_altitude_m(&above)
    );
}

#[test]
fn a_start_on_the_surface_going_down_is_an_impact_at_t_0() {
    let text = ATMOS_09.replace(
        "velocity_ned_m_s = [0.0, 304.8, -304.8]",
        "velocity_ned_m_s = [0.0, 304.8, 100.0]",
    );
    assert_ne!(text, ATMOS_09);
    let mission = Scenario::from_toml(&text).unwrap().to_mission().unwrap();
    let flight = full_run(&mission);
    assert_eq!(flight.outcome, Outcome::Impact, "{}", flight.message);
    assert_eq!(flight.samples.last().unwrap().time_s, 0.0);
    assert!(lowest_altitude_m(&flight) >= -1e-6);
}

#[test]
fn a_start_above_the_surface_going_down_impacts_at_the_located_time() {
    // From 10 m at 100 m/s down the vehicle reaches the ground after about 0.1 s (gravity and
    // drag change it by well under a millisecond: g t²/2 ≈ 5 cm).
    let text = ATMOS_09
        .replace(
            "velocity_ned_m_s = [0.0, 304.8, -304.8]",
            "velocity_ned_m_s = [0.0, 0.0, 100.0]",
        )
        .replace("altitude_m = 0.0", "altitude_m = 10.0");
    let mission = Scenario::from_toml(&text).unwrap().to_mission().unwrap();
    let flight = full_run(&mission);
    assert_eq!(flight.outcome, Outcome::Impact, "{}", flight.message);
    let t = flight.samples.last().unwrap().time_s;
    assert!((t - 0.1).abs() < 1e-3, "{t}");
    assert!(lowest_altitude_m(&flight) >= -1e-6);
}
