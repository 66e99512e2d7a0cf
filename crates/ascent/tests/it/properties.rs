//! Invariants of every flight, on random valid scenarios (proptest, bounded in time: a few dozen
//! cases of small flights).
//!
//! - mass never increases along a flight;
//! - the altitude is never below the surface, except at a located impact, where it is zero;
//! - events come in time order, and so do samples;
//! - every figure of the summary is finite;
//! - in an unpowered coast in vacuum about a spherical, point-mass planet the specific energy
//!   v²/2 − μ/r is constant (to 1e-9 relative).

use ascent::{EventKind, FlyOptions, Outcome, Scenario};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Tolerance on "altitude ≥ 0" between located events (m): the samples are on the dense
/// output, at the integrator's accuracy.
const SURFACE_TOLERANCE_M: f64 = 1e-6;

/// How close to the surface a located impact is (m): its time is located on the dense output
/// to rounding, and its state is then recomputed by a fresh step to that time, which agrees with
/// the dense output to the integrator's tolerance: a few times the tolerance times the radius.
fn impact_tolerance_m(mission: &ascent::Mission) -> f64 {
    10.0 * mission.run.integrator.rtol.max(mission.run.integrator.atol)
        * mission.environment.body.equatorial_radius_m
}

/// A perturbation of the seed vehicle (two RL-10B-2 stages, seed laws) that stays valid: the
/// ranges keep every stage's dry mass positive (burn time × mass flow below the stage's share
/// of the stack). Stage 1's thrust ranges from 0.3 to 1.1 times the seed's, so the pad
/// thrust-to-weight spans about 0.53 to 1.96 (the seed's is 1.78): about a quarter of the
/// vehicles cannot lift off.
#[derive(Clone, Debug)]
struct Variant {
    pitch_deg: f64,
    stage1_thrust_factor: f64,
    stage2_thrust_factor: f64,
    stage1_burn_factor: f64,
    stage2_burn_factor: f64,
    payload_kg: f64,
    target_altitude_km: f64,
    latitude_deg: f64,
    longitude_deg: f64,
    azimuth_deg: f64,
    stage2_coast_s: f64,
    /// `None`: the seed's drag-free vehicle; `Some(cd)`: with drag at this coefficient.
    drag_coefficient: Option<f64>,
}

fn variant() -> impl Strategy<Value = Variant> {
    (
        (
            3.5..6.5f64,
            0.3..1.1f64,
            0.9..1.05f64,
            0.9..1.0f64,
            0.95..1.0f64,
        ),
        (22_500.0..25_500.0f64, 150.0..300.0f64, -30.0..30.0f64),
        (-180.0..180.0f64, 60.0..120.0f64, 0.0..60.0f64),
        proptest::option::of(0.3..1.2f64),
    )
        .prop_map(
            |((pitch, t1, t2, b1, b2), (payload, alt, lat), (lon, az, coast), cd)| Variant {
                pitch_deg: pitch,
                stage1_thrust_factor: t1,
                stage2_thrust_factor: t2,
                stage1_burn_factor: b1,
                stage2_burn_factor: b2,
                payload_kg: payload,
                target_altitude_km: alt,
                latitude_deg: lat,
                longitude_deg: lon,
                azimuth_deg: az,
                stage2_coast_s: coast,
                drag_coefficient: cd,
            },
        )
}

impl Variant {
    /// The scenario, written as a user would (the keys of `examples/seed.toml` and
    /// `examples/seed-drag.toml`).
    fn toml(&self) -> String {
        let aero = match self.drag_coefficient {
            None => "drag = false\nreference_area_m2 = 20.0\ndrag_coefficient = 1.2".to_string(),
            Some(cd) => format!("drag = true\nreference_area_m2 = 20.0\ndrag_coefficient = {cd}"),
        };
        format!(
            r#"name = "property"

[body]
preset = "mars_seed"

[atmosphere]
model = "mars_glenn"
vacuum_above_km = 100.0

[launch]
latitude_deg = {lat}
longitude_deg = {lon}
altitude_m = 0.0
azimuth_deg = {az}

[target]
altitude_km = {alt}

[vehicle]
payload_mass_kg = {payload}

[aerodynamics]
{aero}

[[stage]]
name = "stage 1"
initial_mass_kg = 99958.0
burn_time_s = {burn1}
engine_count = 6

[stage.engine]
name = "RL-10B-2"
thrust_n = {thrust1}
isp_s = 465.5

[stage.guidance]
law = "seed_gravity_turn"
pitch_deg = {pitch}
vertical_rise_m = 100.0

[[stage]]
name = "stage 2"
initial_mass_kg = 42982.0
burn_time_s = {burn2}
engine_count = 2
ignition_delay_s = {coast}

[stage.engine]
name = "RL-10B-2"
thrust_n = {thrust2}
isp_s = 465.5

[stage.guidance]
law = "seed_explicit"
terminal_freeze_s = 30.0

[integrator]
method = "dop853"
rtol = 1e-9
atol = 1e-9

[output]
step_s = 5.0
coast_until_s = 1500.0

[constants]
standard_gravity_m_s2 = 9.806
"#,
            lat = self.latitude_deg,
            lon = self.longitude_deg,
            az = self.azimuth_deg,
            alt = self.target_altitude_km,
            payload = self.payload_kg,
            burn1 = 332.7 * self.stage1_burn_factor,
            thrust1 = 110_100.0 * self.stage1_thrust_factor,
            pitch = self.pitch_deg,
            burn2 = 316.0 * self.stage2_burn_factor,
            coast = self.stage2_coast_s,
            thrust2 = 110_100.0 * self.stage2_thrust_factor,
        )
    }
}

/// Every number in a serialised summary (absent figures are left out of TOML, not NaN).
fn numbers(value: &toml::Value, out: &mut Vec<(String, f64)>, key: &str) {
    match value {
        toml::Value::Float(x) => out.push((key.to_string(), *x)),
        toml::Value::Integer(i) => out.push((key.to_string(), *i as f64)),
        toml::Value::Table(t) => t.iter().for_each(|(k, v)| numbers(v, out, k)),
        toml::Value::Array(a) => a.iter().for_each(|v| numbers(v, out, key)),
        _ => {}
    }
}

/// `cases` cases from a fixed seed, so that CI flies the same scenarios every time; set
/// `PROPTEST_RNG_SEED` to explore others. Failures are not written into the source tree.
fn config(cases: u32) -> ProptestConfig {
    let default = ProptestConfig::default();
    ProptestConfig {
        cases,
        // A failure is shrunk, but each shrink step is a whole flight: keep it short.
        max_shrink_iters: 32,
        failure_persistence: None,
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            default.rng_seed
        } else {
            RngSeed::Fixed(0x5eed_a5ce_u64)
        },
        ..default
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn flights_keep_their_invariants(v in variant()) {
        let text = v.toml();
        let scenario = Scenario::from_toml(&text).unwrap();
        let mission = scenario.to_mission().unwrap_or_else(|e| panic!("{e}\n{text}"));
        let flight = mission
            .fly(&FlyOptions {
                record_step_s: Some(5.0),
                coast_until_s: Some(1500.0),
            })
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        // A vehicle lifts off exactly when its pad thrust exceeds its weight (away from the
        // edge, where the pad's centripetal relief of 0.2 % decides).
        let weight = mission.vehicle.ignition_mass_kg(0) * mission.environment.body.surface_gravity_m_s2();
        let thrust_to_weight = mission.vehicle.stages[0].thrust_n() / weight;
        if thrust_to_weight < 0.99 {
            prop_assert_eq!(flight.outcome, Outcome::NoLiftoff);
            prop_assert!(flight.samples.iter().all(|s| s.time_s == 0.0));
        } else if thrust_to_weight > 1.01 {
            prop_assert!(flight.outcome != Outcome::NoLiftoff);
        }

        // Samples and events in time order.
        for pair in flight.samples.windows(2) {
            prop_assert!(pair[1].time_s >= pair[0].time_s, "samples {} then {}", pair[0].time_s, pair[1].time_s);
        }
        for pair in flight.events.windows(2) {
            prop_assert!(
                pair[1].sample.time_s >= pair[0].sample.time_s,
                "{} at {} s after {} at {} s",
                pair[1].label, pair[1].sample.time_s, pair[0].label, pair[0].sample.time_s
            );
        }
        // Mass never increases, across samples and across events.
        for pair in flight.samples.windows(2) {
            prop_assert!(pair[1].state.m <= pair[0].state.m, "mass grows at {} s", pair[1].time_s);
        }
        for pair in flight.events.windows(2) {
            prop_assert!(pair[1].sample.state.m <= pair[0].sample.state.m, "mass grows at {}", pair[1].label);
        }
        // Never below the surface; an impact is located on it (to the event's time tolerance).
        let impact_s = flight.event(EventKind::Impact).map(|e| e.sample.time_s);
        let impact_tolerance = impact_tolerance_m(&mission);
        for s in &flight.samples {
            if Some(s.time_s) == impact_s {
                prop_assert!(s.altitude_m.abs() < impact_tolerance, "impact at {} m", s.altitude_m);
            } else {
                prop_assert!(s.altitude_m >= -SURFACE_TOLERANCE_M, "{} m at {} s\n{text}", s.altitude_m, s.time_s);
            }
        }
        for e in &flight.events {
            if e.kind == EventKind::Impact || Some(e.sample.time_s) == impact_s {
                // The impact, and what the flight logs at its time (the end of the run).
                prop_assert!(e.sample.altitude_m.abs() < impact_tolerance, "{} at {} m", e.label, e.sample.altitude_m);
            } else {
                prop_assert!(e.sample.altitude_m >= -SURFACE_TOLERANCE_M, "{} at {} m", e.label, e.sample.altitude_m);
            }
        }
        // Nothing flies on after an impact (the outcome is the ascent's: an impact in the
        // coast after a burnout is still `propellant_exhausted`).
        if let Some(t) = impact_s {
            prop_assert!(matches!(flight.outcome, Outcome::Impact | Outcome::PropellantExhausted));
            prop_assert!(flight.samples.iter().all(|s| s.time_s <= t));
            prop_assert!(flight.events.iter().all(|e| e.sample.time_s <= t));
        }
        // Every reported figure finite.
        let summary = flight.summary(&mission);
        let value = toml::Value::try_from(&summary).unwrap();
        let mut figures = Vec::new();
        numbers(&value, &mut figures, "");
        prop_assert!(figures.len() > 20);
        for (key, x) in figures {
            prop_assert!(x.is_finite(), "{key} = {x} ({:?})\n{text}", summary.outcome);
        }
    }
}

/// A coasting body in vacuum about the seed's sphere with gravity as μ alone.
fn coast_scenario(altitude_km: f64, north: f64, east: f64, down: f64, latitude_deg: f64) -> String {
    format!(
        r#"name = "vacuum-coast"

[body]
preset = "mars_seed"
gravity = "point_mass"

[atmosphere]
model = "vacuum"

[initial_state]
latitude_deg = {latitude_deg}
longitude_deg = 0.0
altitude_m = {altitude_m}
velocity_ned_m_s = [{north}, {east}, {down}]

[vehicle]
payload_mass_kg = 1000.0

[integrator]
method = "dop853"
rtol = 1e-12
atol = 1e-12

[output]
step_s = 5.0

[end]
time_s = 4000.0
"#,
        altitude_m = altitude_km * 1e3
    )
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn vacuum_coast_conserves_energy(
        altitude_km in 50.0..2000.0f64,
        north in -2000.0..2000.0f64,
        east in 1000.0..4000.0f64,
        down in -500.0..500.0f64,
        latitude_deg in -60.0..60.0f64,
    ) {
        let text = coast_scenario(altitude_km, north, east, down, latitude_deg);
        let mission = Scenario::from_toml(&text).unwrap().to_mission().unwrap();
        let gm = mission.environment.body.gm_m3_s2;
        let flight = mission.fly(&mission.full_run()).unwrap();
        let energy = |s: &ascent::trajectory::Sample| {
            0.5 * s.state.v.norm_squared() - gm / s.state.r.norm()
        };
        let e0 = energy(&flight.samples[0]);
        // Relative to the specific potential at the start, μ/r0: near escape speed the energy
        // itself is a small difference of large terms.
        let scale = gm / flight.samples[0].state.r.norm();
        prop_assert!(flight.samples.len() >= 3);
        let impact_s = flight.event(EventKind::Impact).map(|e| e.sample.time_s);
        for s in &flight.samples {
            let rel = ((energy(s) - e0) / scale).abs();
            prop_assert!(rel < 1e-9, "energy drifts {rel:e} at {} s", s.time_s);
            if Some(s.time_s) == impact_s {
                prop_assert!(s.altitude_m.abs() < impact_tolerance_m(&mission));
            } else {
                prop_assert!(s.altitude_m >= -SURFACE_TOLERANCE_M, "{} m at {} s", s.altitude_m, s.time_s);
            }
            prop_assert_eq!(s.state.m, 1000.0);
        }
    }
}

/// The strategy does generate both sides of lift-off (so the no-lift-off branch above is
/// exercised): of 64 drawn vehicles, some cannot leave the pad and most can.
#[test]
fn the_generated_vehicles_fall_on_both_sides_of_lift_off() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::new(config(64));
    let (mut below, mut above) = (0, 0);
    for _ in 0..64 {
        let v = variant().new_tree(&mut runner).unwrap().current();
        let mission = Scenario::from_toml(&v.toml())
            .unwrap()
            .to_mission()
            .unwrap();
        let weight =
            mission.vehicle.ignition_mass_kg(0) * mission.environment.body.surface_gravity_m_s2();
        if mission.vehicle.stages[0].thrust_n() / weight < 1.0 {
            below += 1;
        } else {
            above += 1;
        }
    }
    assert!(below >= 5 && above >= 32, "{below} below, {above} above");
}
