//! The seed case and its neighbours against independent references.
//!
//! - `SEED_TABLE`: the reference figures of the seed case (pitch 4.35°, 200 km), computed twice
//!   independently (the seed's MATLAB code in GNU Octave at tolerance 1e-12, and a DOP853
//!   implementation with exact events at rtol 1e-12), agreeing to 1e-4 kg and 1e-5 km.
//! - `REFERENCES`: other pitch angles and targets from `validation/seed_reference.py`, a SciPy
//!   DOP853 (rtol 1e-12) rewrite of the seed's appendix code in the seed's own frame, which
//!   shares no code with this crate.
//!
//! Tolerances are the ones the project promises: SECO time ±0.01 s, SECO mass ±0.1 kg,
//! periapsis and apoapsis ±0.01 km, e ±2e-6, Δv ±0.1 m/s, MECO altitude ±0.01 km and speed
//! ±0.01 m/s, max Q ±0.01 Pa (altitude ±0.01 km, time ±0.01 s), max g ±0.001. Dynamic pressure is ½ ρ |v − ω × r|², against the air at the vehicle.

use ascent::{FlyOptions, Outcome, Scenario, Summary};

fn fly(pitch_deg: f64, target_altitude_km: f64) -> Summary {
    let mut scenario = Scenario::seed();
    scenario.set_pitch_deg(pitch_deg).unwrap();
    scenario.target.altitude_km = target_altitude_km;
    let mission = scenario.to_mission().unwrap();
    mission
        .fly(&FlyOptions::SUMMARY_ONLY)
        .unwrap()
        .summary(&mission)
}

fn assert_close(name: &str, got: Option<f64>, want: f64, tol: f64) {
    let got = got.unwrap_or_else(|| panic!("{name} missing"));
    assert!(
        (got - want).abs() <= tol,
        "{name}: got {got}, want {want} ± {tol} (off by {:.3e})",
        got - want
    );
}

#[test]
fn seed_case_reproduces_the_reference_table() {
    let s = fly(4.35, 200.0);
    assert_eq!(s.outcome, Outcome::Orbit);
    assert!(s.reached_orbit);
    // The table's figures as published (rounded): tolerances include that rounding.
    assert_close("pitch-over start", s.pitchover_time_s, 8.249, 0.0005);
    assert_close("gravity turn start", s.gravity_turn_time_s, 15.120, 0.0005);
    assert_close("MECO time", s.meco_time_s, 332.7, 1e-9);
    assert_close("MECO altitude", s.meco_altitude_km, 133.109, 0.01);
    assert_close("MECO speed", s.meco_speed_m_s, 2480.785, 0.01);
    assert_close("SECO time", s.seco_time_s, 546.175, 0.01);
    assert_close("SECO mass", s.seco_mass_kg, 32_684.02, 0.1);
    assert_close("SECO altitude", s.seco_altitude_km, 200.918, 0.001);
    assert_close("SECO speed", s.seco_speed_m_s, 3450.112, 0.01);
    assert_close("periapsis", Some(s.periapsis_altitude_km), 196.897, 0.01);
    assert_close("apoapsis", s.apoapsis_altitude_km, 203.103, 0.01);
    assert_close("eccentricity", Some(s.eccentricity), 8.630e-4, 2e-6);
    assert_close("delta-v", Some(s.delta_v_m_s), 4250.03, 0.1);
    // Max Q against the air co-rotating at the vehicle, v − ω × r (`validation/seed_reference.py`
    // prints 294.342 Pa at 16.8429 km, 105.446 s; the seed's own q, against the surface point
    // below, was 295.44 Pa at 16.88 km, 105.58 s).
    assert_close("max Q", s.max_q_pa, 294.34, 0.01);
    assert_close("max Q altitude", s.max_q_altitude_km, 16.84, 0.01);
    assert_close("max Q time", s.max_q_time_s, 105.45, 0.01);
    assert_close("max g", Some(s.max_g), 1.300, 0.001);
    // The seed: "Required v = 3450.993200".
    assert_close(
        "required speed",
        Some(s.required_speed_m_s),
        3450.9932,
        1e-4,
    );
}

struct Reference {
    pitch_deg: f64,
    target_altitude_km: f64,
    orbit: bool,
    pitchover_time_s: f64,
    gravity_turn_time_s: f64,
    meco_altitude_km: f64,
    meco_speed_m_s: f64,
    max_q_pa: f64,
    max_q_altitude_km: f64,
    max_q_time_s: f64,
    seco_time_s: f64,
    seco_mass_kg: f64,
    seco_altitude_km: f64,
    seco_speed_m_s: f64,
    periapsis_altitude_km: f64,
    apoapsis_altitude_km: f64,
    eccentricity: f64,
    delta_v_m_s: f64,
}

const REFERENCES: [Reference; 6] = [
    Reference {
        pitch_deg: 4.35,
        target_altitude_km: 200.0,
        orbit: true,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.119607426087901,
        meco_altitude_km: 133.10858966359635,
        meco_speed_m_s: 2480.78466461076,
        max_q_pa: 294.3421332697115,
        max_q_altitude_km: 16.842870076446793,
        max_q_time_s: 105.44600350275287,
        seco_time_s: 546.1746588918874,
        seco_mass_kg: 32684.01941554588,
        seco_altitude_km: 200.91844183254895,
        seco_speed_m_s: 3450.111952926233,
        periapsis_altitude_km: 196.89664701845405,
        apoapsis_altitude_km: 203.10335298154362,
        eccentricity: 0.0008629557897510981,
        delta_v_m_s: 4250.027663707189,
    },
    Reference {
        pitch_deg: 4.0,
        target_altitude_km: 200.0,
        orbit: true,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.145083071755037,
        meco_altitude_km: 145.88251582555054,
        meco_speed_m_s: 2431.6831831507834,
        max_q_pa: 283.7599037565461,
        max_q_altitude_km: 16.297715133602733,
        max_q_time_s: 103.05061371570226,
        seco_time_s: 584.4901691175227,
        seco_mass_kg: 30835.68583611683,
        seco_altitude_km: 200.85431933747464,
        seco_speed_m_s: 3450.173471303321,
        periapsis_altitude_km: 197.39504820858548,
        apoapsis_altitude_km: 202.60495179141174,
        eccentricity: 0.0007243643387622471,
        delta_v_m_s: 4515.754900019853,
    },
    Reference {
        pitch_deg: 5.0,
        target_altitude_km: 250.0,
        orbit: false,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.082083193304626,
        meco_altitude_km: 109.87939405508573,
        meco_speed_m_s: 2565.5180975551284,
        max_q_pa: 318.82093395015335,
        max_q_altitude_km: 18.081549956184347,
        max_q_time_s: 110.98766197820878,
        seco_time_s: 648.7,
        seco_mass_kg: 27738.214711482226,
        seco_altitude_km: 250.75879192619072,
        seco_speed_m_s: 3398.6528802913326,
        periapsis_altitude_km: 126.02782050160691,
        apoapsis_altitude_km: 257.7028930797726,
        eccentricity: 0.01834908599291255,
        delta_v_m_s: 4998.980583625735,
    },
    Reference {
        pitch_deg: 4.6,
        target_altitude_km: 150.0,
        orbit: true,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.103872949132217,
        meco_altitude_km: 124.08267025928897,
        meco_speed_m_s: 2514.3479784569067,
        max_q_pa: 302.941279349318,
        max_q_altitude_km: 17.280717079984026,
        max_q_time_s: 107.38920044134505,
        seco_time_s: 564.3221742450942,
        seco_mass_kg: 31808.586416924445,
        seco_altitude_km: 150.82906927708163,
        seco_speed_m_s: 3474.4245358145836,
        periapsis_altitude_km: 147.49597951592645,
        apoapsis_altitude_km: 152.50402048407403,
        eccentricity: 0.000706115714068781,
        delta_v_m_s: 4373.959028950161,
    },
    Reference {
        pitch_deg: 3.5,
        target_altitude_km: 200.0,
        orbit: false,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.190755326142778,
        meco_altitude_km: 164.2360619670511,
        meco_speed_m_s: 2357.198231736157,
        max_q_pa: 271.1647364925594,
        max_q_altitude_km: 15.63726403852133,
        max_q_time_s: 100.18308850615863,
        seco_time_s: 648.7,
        seco_mass_kg: 27738.214711482236,
        seco_altitude_km: 200.47702102990914,
        seco_speed_m_s: 3339.564121047235,
        periapsis_altitude_km: -228.56425872298516,
        apoapsis_altitude_km: 200.57999035125926,
        eccentricity: 0.0634416237754535,
        delta_v_m_s: 4998.980583625731,
    },
    Reference {
        pitch_deg: 6.0,
        target_altitude_km: 200.0,
        orbit: false,
        pitchover_time_s: 8.249002177304773,
        gravity_turn_time_s: 15.040683616534901,
        meco_altitude_km: 76.0156273975838,
        meco_speed_m_s: 2680.8391169150386,
        max_q_pa: 374.6331186715576,
        max_q_altitude_km: 20.943450985888486,
        max_q_time_s: 124.2461361650503,
        seco_time_s: 648.7,
        seco_mass_kg: 27738.21471148224,
        seco_altitude_km: 200.19087751384498,
        seco_speed_m_s: 3251.8245445366633,
        periapsis_altitude_km: -524.5946496534096,
        apoapsis_altitude_km: 200.24119302714615,
        eccentricity: 0.11206445085218833,
        delta_v_m_s: 4998.980583625733,
    },
];

#[test]
fn other_pitch_angles_and_targets_match_the_independent_reference() {
    for r in &REFERENCES {
        let s = fly(r.pitch_deg, r.target_altitude_km);
        let case = format!("pitch {}°, {} km", r.pitch_deg, r.target_altitude_km);
        assert_eq!(s.reached_orbit, r.orbit, "{case}: {}", s.message);
        let check = |name: &str, got: Option<f64>, want: f64, tol: f64| {
            assert_close(&format!("{case}: {name}"), got, want, tol)
        };
        check(
            "pitch-over start",
            s.pitchover_time_s,
            r.pitchover_time_s,
            1e-6,
        );
        check(
            "gravity turn start",
            s.gravity_turn_time_s,
            r.gravity_turn_time_s,
            1e-6,
        );
        check(
            "MECO altitude",
            s.meco_altitude_km,
            r.meco_altitude_km,
            0.01,
        );
        check("MECO speed", s.meco_speed_m_s, r.meco_speed_m_s, 0.01);
        // The reference samples q every 1 ms: 0.01 Pa, km and s hold with room.
        check("max Q", s.max_q_pa, r.max_q_pa, 0.01);
        check(
            "max Q altitude",
            s.max_q_altitude_km,
            r.max_q_altitude_km,
            0.01,
        );
        check("max Q time", s.max_q_time_s, r.max_q_time_s, 0.01);
        check("SECO time", s.seco_time_s, r.seco_time_s, 0.01);
        check("SECO mass", s.seco_mass_kg, r.seco_mass_kg, 0.1);
        check(
            "SECO altitude",
            s.seco_altitude_km,
            r.seco_altitude_km,
            0.01,
        );
        check("SECO speed", s.seco_speed_m_s, r.seco_speed_m_s, 0.01);
        check(
            "periapsis",
            Some(s.periapsis_altitude_km),
            r.periapsis_altitude_km,
            0.01,
        );
        check(
            "apoapsis",
            s.apoapsis_altitude_km,
            r.apoapsis_altitude_km,
            0.01,
        );
        check("eccentricity", Some(s.eccentricity), r.eccentricity, 2e-6);
        check("delta-v", Some(s.delta_v_m_s), r.delta_v_m_s, 0.1);
    }
}

#[test]
fn too_steep_or_too_shallow_a_pitch_does_not_reach_orbit() {
    for pitch in [3.5, 6.0] {
        let s = fly(pitch, 200.0);
        assert!(!s.reached_orbit, "pitch {pitch}°");
        assert_eq!(s.outcome, Outcome::PropellantExhausted, "pitch {pitch}°");
        // Stage 2 burns its whole 316 s: SECO at 332.7 + 316 s.
        assert_close("burnout time", s.seco_time_s, 648.7, 1e-6);
        assert!(s.periapsis_altitude_km < 0.0);
        assert!(
            s.message
                .contains("stage 2 propellant exhausted at t = 648.700 s")
                && s.message.contains("periapsis -"),
            "{}",
            s.message
        );
    }
}

#[test]
fn the_two_integrators_agree_on_the_seed_case() {
    // DP5 and DOP853 are independent Runge–Kutta pairs: at tight tolerances they must agree far
    // inside the reference tolerances.
    let mut scenario = Scenario::seed();
    scenario.integrator.rtol = 1e-12;
    scenario.integrator.atol = 1e-12;
    let run = |method: &str| {
        let mut s = scenario.clone();
        s.integrator.method = method.to_string();
        let mission = s.to_mission().unwrap();
        mission
            .fly(&FlyOptions::SUMMARY_ONLY)
            .unwrap()
            .summary(&mission)
    };
    let (a, b) = (run("dop853"), run("dp5"));
    assert_close("SECO time", a.seco_time_s, b.seco_time_s.unwrap(), 1e-6);
    assert_close("SECO mass", a.seco_mass_kg, b.seco_mass_kg.unwrap(), 1e-5);
    assert_close(
        "periapsis",
        Some(a.periapsis_altitude_km),
        b.periapsis_altitude_km,
        1e-6,
    );
    assert_close("max Q", a.max_q_pa, b.max_q_pa.unwrap(), 1e-6);
    assert!(a.rhs_evaluations < b.rhs_evaluations);
}

#[test]
fn the_result_converges_with_the_tolerance() {
    // From rtol 1e-8 to the default 1e-10, the figures move by less than the reference's
    // tolerances; the default is then converged.
    let run = |rtol: f64| {
        let mut s = Scenario::seed();
        s.integrator.rtol = rtol;
        s.integrator.atol = rtol;
        let mission = s.to_mission().unwrap();
        mission
            .fly(&FlyOptions::SUMMARY_ONLY)
            .unwrap()
            .summary(&mission)
    };
    let (coarse, fine, finest) = (run(1e-8), run(1e-10), run(1e-13));
    for (name, x) in [("1e-8", &coarse), ("1e-10", &fine)] {
        assert_close(
            &format!("{name}: SECO mass"),
            x.seco_mass_kg,
            finest.seco_mass_kg.unwrap(),
            0.01,
        );
        assert_close(
            &format!("{name}: SECO time"),
            x.seco_time_s,
            finest.seco_time_s.unwrap(),
            1e-3,
        );
    }
    assert_close(
        "1e-10: periapsis",
        Some(fine.periapsis_altitude_km),
        finest.periapsis_altitude_km,
        1e-5,
    );
}

#[test]
fn a_failed_ascent_reports_the_max_q_of_its_powered_flight() {
    // Pitch 3.5° at 200 km: stage 2 is exhausted at 648.7 s on a suborbital path and the
    // drag-free vehicle falls back to the ground at 3.5 km/s 25 minutes later, through 82 kPa.
    // Max Q and max g are of the powered ascent; the fall's peak is a figure of its own.
    let mut scenario = Scenario::seed();
    scenario.set_pitch_deg(3.5).unwrap();
    let mission = scenario.to_mission().unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let s = flight.summary(&mission);
    assert_eq!(s.outcome, Outcome::PropellantExhausted);
    assert!(
        flight
            .events
            .iter()
            .any(|e| e.kind == ascent::EventKind::Impact),
        "the coast ends on the ground"
    );
    let cutoff_s = s.seco_time_s.unwrap();
    let powered: Vec<_> = flight
        .samples
        .iter()
        .filter(|x| x.time_s <= cutoff_s)
        .collect();
    let sampled_q = powered
        .iter()
        .map(|x| x.dynamic_pressure_pa)
        .fold(0.0, f64::max);
    let sampled_g = powered.iter().map(|x| x.g_load).fold(0.0, f64::max);
    let max_q = s.max_q_pa.unwrap();
    // The located maximum bounds the 1 s samples and is within 0.05 Pa of the top one (q is
    // flat at its peak); it is the independent reference's stage-1 peak.
    assert!(
        max_q >= sampled_q && max_q - sampled_q < 0.05,
        "{max_q} vs {sampled_q}"
    );
    assert_close("max Q", Some(max_q), 271.1647364925594, 0.01);
    assert!(s.max_q_time_s.unwrap() < cutoff_s);
    assert!(
        (s.max_g - sampled_g).abs() < 1e-12,
        "{} {sampled_g}",
        s.max_g
    );
    // The fall: far above the ascent's peak, after the burnout, and reported apart.
    let fall_q = s.unpowered_max_q_pa.unwrap();
    assert!(fall_q > 80e3, "{fall_q}");
    assert!(s.unpowered_max_q_time_s.unwrap() > cutoff_s + 1000.0);
    assert!(max_q < 1e-2 * fall_q);
}

#[test]
fn a_flight_into_orbit_has_no_unpowered_peak_above_the_ascent() {
    // The seed's coast after cutoff stays above 196 km, where the seed's air is vacuum.
    let mission = Scenario::seed().to_mission().unwrap();
    let s = mission.fly(&mission.full_run()).unwrap().summary(&mission);
    assert!(s.unpowered_max_q_pa.is_none_or(|q| q < 1e-6), "{s:?}");
    assert!(s.max_q_pa.unwrap() > 290.0);
}

#[test]
fn the_seed_vehicle_flies_the_same_ascent_from_a_raised_pad() {
    // From a pad 131 m above the reference sphere the vehicle is at rest on the ground: the
    // gravity turn waits for the pitch-over, which starts 100 m above the pad, and the ascent
    // is the one from the reference surface, 131 m higher up in thinner air and weaker gravity.
    let fly_from = |altitude_m: f64| {
        let mut scenario = Scenario::seed();
        scenario.launch.altitude_m = altitude_m;
        let mission = scenario.to_mission().unwrap();
        let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let pitch_over = flight
            .event(ascent::EventKind::PhaseStart(
                ascent::guidance::Phase::PitchOver,
            ))
            .map(|e| e.sample.altitude_m);
        (flight.summary(&mission), pitch_over)
    };
    let (ground, ground_pitch_over_m) = fly_from(0.0);
    let (raised, raised_pitch_over_m) = fly_from(131.0);
    assert_eq!(raised.outcome, Outcome::Orbit, "{}", raised.message);
    assert_close("pitch-over height", raised_pitch_over_m, 231.0, 1e-6);
    assert_close("pitch-over height at 0 m", ground_pitch_over_m, 100.0, 1e-6);
    // The 100 m rise takes the same time to 1 ms (gravity is 8e-5 weaker 131 m up).
    let t0 = ground.pitchover_time_s.unwrap();
    assert_close("pitch-over time", raised.pitchover_time_s, t0, 1e-3);
    let dt_turn = raised.gravity_turn_time_s.unwrap() - ground.gravity_turn_time_s.unwrap();
    assert!(dt_turn.abs() < 0.01, "gravity turn {dt_turn} s later");
    // A similar orbit: within a kilometre and a few kilograms of the reference-surface launch.
    let dp = raised.periapsis_altitude_km - ground.periapsis_altitude_km;
    let da = raised.apoapsis_altitude_km.unwrap() - ground.apoapsis_altitude_km.unwrap();
    let dm = raised.seco_mass_kg.unwrap() - ground.seco_mass_kg.unwrap();
    assert!(dp.abs() < 1.0 && da.abs() < 1.0, "{dp} km, {da} km");
    assert!(dm.abs() < 20.0, "{dm} kg");
}
