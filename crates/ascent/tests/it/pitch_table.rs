//! The `pitch_table` guidance law against an independent integration in polar coordinates.

use ascent::guidance::Phase;
use ascent::scenario::GuidanceSpec;
use ascent::{EventKind, FlyOptions, Scenario};
use ode::Method;

/// Planar flight over a non-rotating frame in polar coordinates (r, θ, v_r, v_θ, m), thrust at
/// `angle(t)` above the local horizon: an independent statement of the equations of motion
/// and of the law's geometry for an equatorial launch due east.
fn polar_flight(
    mu: f64,
    thrust_n: f64,
    flow_kg_s: f64,
    angle: impl Fn(f64) -> f64,
) -> impl Fn(f64, &[f64; 5], &mut [f64; 5]) {
    move |t, y, dy| {
        let [r, _theta, vr, vt, m] = *y;
        let a = if flow_kg_s > 0.0 { thrust_n / m } else { 0.0 };
        let chi = angle(t);
        dy[0] = vr;
        dy[1] = vt / r;
        dy[2] = vt * vt / r - mu / (r * r) + a * chi.sin();
        dy[3] = -vr * vt / r + a * chi.cos();
        dy[4] = -flow_kg_s;
    }
}

/// Integrates the polar equations over `[0, t_end]` of a stage steered by a table (times
/// from ignition, degrees): one fixed-step DOP853 run of 0.05 s steps per piece of the table,
/// each with that piece's linear angle, so no step sees a kink or a step of the steering.
fn fly_table(
    mu: f64,
    (thrust_n, flow_kg_s): (f64, f64),
    (times, angles_deg): (&[f64], &[f64]),
    y0: [f64; 5],
    t_end: f64,
) -> [f64; 5] {
    let mut knots: Vec<f64> = times
        .iter()
        .copied()
        .filter(|&t| t > 0.0 && t < t_end)
        .collect();
    knots.dedup();
    knots.insert(0, 0.0);
    knots.push(t_end);
    let mut y = y0;
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        // The piece after `a`: the last table entry at or before a, and the next one.
        let k = times.partition_point(|&x| x <= a);
        let angle = |t: f64| {
            let deg = if k == 0 {
                angles_deg[0]
            } else if k == times.len() {
                angles_deg[k - 1]
            } else {
                let f = (t - times[k - 1]) / (times[k] - times[k - 1]);
                angles_deg[k - 1] + f * (angles_deg[k] - angles_deg[k - 1])
            };
            deg.to_radians()
        };
        let f = polar_flight(mu, thrust_n, flow_kg_s, angle);
        let steps = ((b - a) / 0.05).ceil() as usize;
        y = ode::integrate_fixed(&f, Method::Dop853, a, y, b, steps);
    }
    y
}

#[test]
fn a_pitch_table_flight_matches_a_polar_integration_of_the_same_steering() {
    // The seed vehicle on tables: stage 1 vertical for 10 s, a step to 70°, then down to 5°;
    // stage 2 from 10° to −5° over 200 s from its own ignition. MECO (332.7 s) and the state
    // 100 s after stage-2 ignition must agree with the polar integration (fixed DOP853 steps of
    // 0.05 s that land on every table time) to 1e-3 m and 1e-6 m/s.
    let t1 = [0.0, 10.0, 10.0, 100.0, 200.0, 332.7];
    let a1 = [90.0, 90.0, 70.0, 45.0, 20.0, 5.0];
    let t2 = [0.0, 200.0];
    let a2 = [10.0, -5.0];
    let mut scenario = Scenario::seed();
    scenario.stages[0].guidance = GuidanceSpec::PitchTable {
        time_s: t1.to_vec(),
        steering_angle_deg: a1.to_vec(),
        file: None,
    };
    scenario.stages[1].guidance = GuidanceSpec::PitchTable {
        time_s: t2.to_vec(),
        steering_angle_deg: a2.to_vec(),
        file: None,
    };
    scenario.body.rotation_period_s = Some(1e300);
    scenario.integrator.rtol = 1e-12;
    scenario.integrator.atol = 1e-12;
    let mission = scenario.to_mission().unwrap();
    let flight = mission
        .fly(&FlyOptions {
            record_step_s: Some(1.0),
            coast_until_s: None,
        })
        .unwrap();
    let body = &mission.environment.body;
    let stage = |k: usize| {
        let s = &mission.vehicle.stages[k];
        (s.thrust_n(), s.mass_flow_kg_s())
    };
    let y0 = [
        body.equatorial_radius_m,
        0.0,
        0.0,
        0.0,
        mission.vehicle.ignition_mass_kg(0),
    ];
    let burn1 = mission.vehicle.stages[0].burn_time_s();
    let meco = fly_table(body.gm_m3_s2, stage(0), (&t1, &a1), y0, burn1);
    let speed = |y: &[f64; 5]| (y[2] * y[2] + y[3] * y[3]).sqrt();
    let m = flight.meco.as_ref().unwrap();
    assert!((m.time_s - burn1).abs() < 1e-9);
    assert!(
        (m.state.r.norm() - meco[0]).abs() < 1e-3,
        "{} {}",
        m.state.r.norm(),
        meco[0]
    );
    assert!((m.inertial_speed_m_s - speed(&meco)).abs() < 1e-6);

    let mut y2 = meco;
    y2[4] = mission.vehicle.ignition_mass_kg(1);
    // The first output sample after 100 s of stage 2.
    let t_sample = (burn1 + 100.0).ceil();
    let at = fly_table(body.gm_m3_s2, stage(1), (&t2, &a2), y2, t_sample - burn1);
    let sample = flight
        .samples
        .iter()
        .find(|s| s.stage == 2 && s.time_s == t_sample)
        .expect("a sample 100 s into stage 2");
    assert!((sample.state.r.norm() - at[0]).abs() < 1e-3);
    assert!((sample.inertial_speed_m_s - speed(&at)).abs() < 1e-6);
    let steering = sample.steering_angle_rad.unwrap().to_degrees();
    let expected = 10.0 - 15.0 * (t_sample - burn1) / 200.0;
    assert!((steering - expected).abs() < 1e-9, "{steering}");
    // Stage 1 flies the table from lift-off, stage 2 from its ignition.
    let starts: Vec<f64> = flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::PhaseStart(Phase::PitchTable))
        .map(|e| e.sample.time_s)
        .collect();
    assert_eq!(starts.len(), 2);
    assert!(
        starts[0] == 0.0 && (starts[1] - burn1).abs() < 1e-9,
        "{starts:?}"
    );
}

#[test]
fn pitch_table_keys_are_validated_by_name() {
    let text = ascent::scenario::SEED_SCENARIO_TOML.replace(
        "law = \"seed_explicit\"\nterminal_freeze_s = 30.0",
        "law = \"pitch_table\"\ntime_s = [0.0, 100.0, 50.0]\nsteering_angle_deg = [10.0, 5.0, 0.0]",
    );
    let err = Scenario::from_toml(&text)
        .unwrap()
        .to_mission()
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("stage[2].guidance.time_s") && err.contains("decrease"),
        "{err}"
    );
    let text = ascent::scenario::SEED_SCENARIO_TOML.replace(
        "law = \"seed_explicit\"\nterminal_freeze_s = 30.0",
        "law = \"pitch_table\"\nfile = \"steering.csv\"",
    );
    let err = Scenario::from_toml(&text)
        .unwrap()
        .to_mission()
        .unwrap_err()
        .to_string();
    assert!(err.contains("stage[2].guidance.file"), "{err}");
}

#[test]
fn a_table_time_on_burnout_still_stages() {
    // Regression: a table whose last time is the stage's burn time put a guidance event on top
    // of burnout; when it was located just past burnout the burnout event could not fire any
    // more and stage 1 burnt on past its propellant. For several spacings of the table (so
    // that the event falls on either side of burnout) MECO must come at the burnout mass.
    let base = Scenario::seed();
    let mission = base.to_mission().unwrap();
    let burn = mission.vehicle.stages[0].burn_time_s();
    for n in 5..=30 {
        let mut scenario = base.clone();
        let times: Vec<f64> = (0..=n).map(|j| j as f64 * (burn / n as f64)).collect();
        let angles: Vec<f64> = (0..=n).map(|j| 62.0 - 61.0 * j as f64 / n as f64).collect();
        scenario.stages[0].guidance = GuidanceSpec::PitchTable {
            time_s: times,
            steering_angle_deg: angles,
            file: None,
        };
        let m = scenario.to_mission().unwrap();
        let flight = m.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let meco = flight.event(EventKind::Burnout).expect("MECO");
        assert!(
            (meco.sample.time_s - burn).abs() < 1e-9,
            "{n}: {}",
            meco.sample.time_s
        );
        assert!((meco.sample.state.m - m.vehicle.burnout_mass_kg(0)).abs() < 1e-6);
        assert!(flight.event(EventKind::Ignition).is_some());
    }
}
