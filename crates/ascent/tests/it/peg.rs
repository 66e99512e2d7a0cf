//! PEG: its steering solution against the analytic flat-planet optimum, and the seed vehicle
//! under PEG against the minimum-propellant ascent of the same staging (an independent
//! direct-collocation solution), under knowledge errors, and at two integrator tolerances.

use crate::common;

use ascent::guidance::peg::plan::BurnPlan;
use ascent::guidance::peg::solver::{self, CutoffTarget, FreeRange};
use ascent::guidance::{GuidanceLaw, ThrottleLimits};
use ascent::launch::LaunchFrame;
use ascent::state::State;
use ascent::{Outcome, Scenario};
use common::*;
use nalgebra::Vector3;

#[test]
fn peg_solution_on_a_flat_planet_is_the_linear_tangent_optimum() {
    // From rest, uniform g = 3.711 m/s², one stage to 60 km with no vertical velocity. The
    // optimum burns the whole stage (T = 248.8 s) along tan χ = a + b t and reaches the speed
    // u*. PEG asked for u* by the same stage with a tonne more propellant (same ignition
    // mass, so the same acceleration) must cut off at T on the same steering, from its very
    // first cycle.
    let g = 3.711;
    let body = flat_planet(g);
    let vehicle = flat_test_vehicle();
    let optimum = FlatOptimum::solve(g, &vehicle, 60e3);
    let frame = LaunchFrame::new(&body, &ascent::launch::LaunchSite::seed());
    let target = CutoffTarget::Flat {
        origin: frame.site_position,
        up: frame.up,
        downrange: frame.downrange,
        height_m: 60e3,
        speed_m_s: optimum.speed_m_s,
    };
    let state = State {
        r: frame.site_position,
        v: Vector3::zeros(),
        m: vehicle.ignition_mass_kg(0),
    };
    let mut longer = vehicle.clone();
    longer.stages[0].dry_mass_kg -= 1000.0;
    longer.stages[0].propellant_mass_kg += 1000.0;
    let plan = BurnPlan::from_vehicle(&longer, 0, state.m);
    let s = solver::solve(
        &body,
        &target,
        &plan,
        FreeRange::Transversality,
        0.0,
        &state,
        None,
    );
    assert!(s.converged && s.feasible, "{s:?}");
    assert!(
        (s.time_to_go_s - optimum.burn_time_s).abs() < 1e-6,
        "t_go {} vs {}",
        s.time_to_go_s,
        optimum.burn_time_s
    );
    for t in [0.0, 60.0, 120.0, 180.0, 240.0] {
        let d = s.direction(t);
        let peg = d.dot(&frame.up).atan2(d.dot(&frame.downrange));
        let best = (optimum.a + optimum.b_per_s * t).atan();
        assert!(
            (peg - best).abs() < 1e-8,
            "t = {t}: PEG {}°, optimum {}°",
            peg.to_degrees(),
            best.to_degrees()
        );
    }
    // UPFG's own rule (λ̇ ⊥ λ) reaches the same cutoff on a slightly different path, 0.02 s
    // longer: not the optimum.
    let upfg = solver::solve(&body, &target, &plan, FreeRange::Upfg, 0.0, &state, None);
    assert!(upfg.converged);
    assert!(
        upfg.time_to_go_s > optimum.burn_time_s + 0.01,
        "{}",
        upfg.time_to_go_s
    );
}

#[test]
fn peg_reaches_the_seed_orbit_within_one_percent_of_the_optimum() {
    // To 200 km (the scenarios) and to 250 km, against the optimum of the same staging.
    for (toml, altitude_km, optimum) in [
        (SEED_PEG, 200.0, OPTIMUM_NO_COAST_M_S),
        (SEED_PEG_COAST, 200.0, OPTIMUM_WITH_COAST_M_S),
        (SEED_PEG, 250.0, OPTIMUM_250_KM_NO_COAST_M_S),
        (SEED_PEG_COAST, 250.0, OPTIMUM_250_KM_WITH_COAST_M_S),
    ] {
        let mission = to_altitude(toml, altitude_km);
        let s = fly(&mission);
        assert_eq!(s.outcome, Outcome::Orbit, "{}", mission.name);
        // The promise is 1 km and 1 m/s; PEG's cutoff is far better than that.
        assert!(orbit_error_km(&s) < 0.001, "{}: {s:?}", mission.name);
        assert!(
            (s.seco_speed_m_s.unwrap() - s.required_speed_m_s).abs() < 0.01,
            "{}",
            mission.name
        );
        let excess = s.delta_v_m_s / optimum - 1.0;
        assert!(
            (0.0..0.01).contains(&excess),
            "{}: Δv {} is {:.3} % above the optimum {optimum}",
            mission.name,
            s.delta_v_m_s,
            100.0 * excess
        );
    }
}

#[test]
fn peg_and_the_upfg_rule_both_reach_orbit_and_transversality_costs_less() {
    let mut m = mission(SEED_PEG);
    let nominal = fly(&m);
    for law in &mut m.guidance.laws {
        if let GuidanceLaw::Peg(s) = law {
            s.free_range = FreeRange::Upfg;
        }
    }
    let upfg = fly(&m);
    assert!(orbit_error_km(&upfg) < 0.001);
    assert!(nominal.delta_v_m_s < upfg.delta_v_m_s);
}

#[test]
fn peg_does_not_depend_on_the_integrator_step() {
    // Guidance cycles are located time events and the steering is a fixed function of time
    // between them: rtol 1e-8 and 1e-11 (and DP5 against DOP853) fly the same ascent.
    let run = |method: &str, rtol: f64| {
        let mut s = Scenario::from_toml(SEED_PEG_COAST).unwrap();
        s.integrator.method = method.to_string();
        s.integrator.rtol = rtol;
        s.integrator.atol = rtol;
        fly(&s.to_mission().unwrap())
    };
    let fine = run("dop853", 1e-11);
    for coarse in [run("dop853", 1e-8), run("dp5", 1e-11)] {
        assert!((coarse.seco_time_s.unwrap() - fine.seco_time_s.unwrap()).abs() < 1e-7);
        assert!((coarse.seco_mass_kg.unwrap() - fine.seco_mass_kg.unwrap()).abs() < 1e-4);
        assert!((coarse.periapsis_altitude_km - fine.periapsis_altitude_km).abs() < 1e-6);
        assert!((coarse.delta_v_m_s - fine.delta_v_m_s).abs() < 1e-5);
    }
}

#[test]
fn peg_absorbs_stage_1_errors_that_throw_the_seed_law_off() {
    // Thrust ±3 % and Isp ±1 % on stage 1, unknown to PEG (its model stays nominal), or the
    // pitch-over off by ±0.5°: PEG still reaches 200 km within 2 km (here: within metres),
    // closer than the seed's laws under the same error.
    let peg = mission(SEED_PEG);
    let seed = Scenario::seed().to_mission().unwrap();
    for d in DISPERSIONS {
        let p = fly(&d.apply(&peg));
        let s = fly(&d.apply(&seed));
        assert_eq!(p.outcome, Outcome::Orbit, "{}", d.name);
        let (pe, se) = (orbit_error_km(&p), orbit_error_km(&s));
        assert!(pe < 2.0, "{}: PEG misses by {pe} km", d.name);
        assert!(pe < se, "{}: PEG {pe} km, seed {se} km", d.name);
    }
}

#[test]
fn peg_within_a_g_limit_still_reaches_the_orbit() {
    // PEG plans at full thrust; the limiter throttles stage 1 near MECO and the closed loop
    // absorbs the difference.
    let mut m = mission(SEED_PEG);
    m.vehicle.stages[0].engine.min_throttle = 0.5;
    m.guidance.throttle_limits = ThrottleLimits {
        max_g_load: Some(1.2),
        max_dynamic_pressure_pa: None,
    };
    let s = fly(&m);
    assert!(orbit_error_km(&s) < 0.001);
    assert!((s.max_g - 1.2).abs() < 1e-9, "{}", s.max_g);
}

#[test]
fn peg_inserts_at_the_periapsis_of_an_elliptical_target() {
    // 200 × 300 km: PEG aims at r_p = R + 200 km, horizontal, at the periapsis speed of
    // vis-viva, v² = μ (2/r_p − 1/a), a = R + 250 km. The orbit flown must be that ellipse.
    let mut s = Scenario::from_toml(SEED_PEG).unwrap();
    s.target.apoapsis_altitude_km = Some(300.0);
    let mission = s.to_mission().unwrap();
    let summary = fly(&mission);
    assert_eq!(summary.outcome, Outcome::Orbit, "{}", summary.message);
    assert!(
        (summary.periapsis_altitude_km - 200.0).abs() < 0.01,
        "{summary:?}"
    );
    assert!(
        (summary.apoapsis_altitude_km.unwrap() - 300.0).abs() < 0.01,
        "{summary:?}"
    );
    let (mu, r_p) = (
        mission.environment.body.gm_m3_s2,
        mission.environment.body.equatorial_radius_m + 200e3,
    );
    let a = mission.environment.body.equatorial_radius_m + 250e3;
    let v_p = (mu * (2.0 / r_p - 1.0 / a)).sqrt();
    assert!((summary.seco_speed_m_s.unwrap() - v_p).abs() < 0.01);
    // A circular target costs less.
    assert!(summary.delta_v_m_s > fly(&to_altitude(SEED_PEG, 200.0)).delta_v_m_s);
}

#[test]
fn an_elliptical_target_needs_peg_on_the_last_stage() {
    let mut s = Scenario::seed();
    s.target.apoapsis_altitude_km = Some(300.0);
    let err = s.to_mission().unwrap_err().to_string();
    assert!(err.contains("target.apoapsis_altitude_km"), "{err}");
}

/// The Atlas V 531's core and Centaur (no solid boosters), PEG on both stages: a long first
/// stage (226 s at lift-off T/W 1.15) that PEG flies from 100 s on. The numbers and their
/// source (PEGAS's Atlas V definition) are in the example file.
const ATLAS_V_CORE_PEG: &str = include_str!("../../../../examples/atlas-v-core-peg.toml");

/// The events the guidance wrote into the log (non-convergence, out of reach, failure).
fn guidance_notes(flight: &ascent::Flight) -> Vec<String> {
    flight
        .events
        .iter()
        .filter(|e| e.kind == ascent::EventKind::Guidance)
        .map(|e| e.label.clone())
        .collect()
}

#[test]
fn peg_reaches_orbit_from_every_lift_off_program_and_azimuth_of_a_long_first_stage() {
    // 4 pitch-over angles × 2 vertical rises × 3 azimuths = 24 variants, each also flown at an
    // azimuth 0.01° away. Every one must reach 200 km circular within 1 km (PEG's cutoff is
    // within metres), with every guidance cycle converged (no note in the log), and the
    // neighbour must land within a metre of it: the outcome is not a knife edge.
    let nominal = mission(ATLAS_V_CORE_PEG);
    let mut variants = 0;
    for pitch_deg in [1.0_f64, 2.0, 3.0, 4.0] {
        for rise_m in [1000.0, 3000.0] {
            for azimuth_deg in [0.0_f64, 45.0, 90.0] {
                let mut apoapses = Vec::new();
                for nudge_deg in [0.0, 0.01] {
                    let mut m = nominal.clone();
                    m.environment.launch.azimuth_rad = (azimuth_deg + nudge_deg).to_radians();
                    let GuidanceLaw::Peg(settings) = &mut m.guidance.laws[0] else {
                        panic!("stage 1 flies PEG");
                    };
                    let liftoff = settings.liftoff.as_mut().unwrap();
                    liftoff.pitch_rad = pitch_deg.to_radians();
                    liftoff.vertical_rise_m = rise_m;
                    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
                    let s = flight.summary(&m);
                    let name = format!(
                        "pitch {pitch_deg}°, rise {rise_m} m, az {azimuth_deg}°+{nudge_deg}"
                    );
                    assert_eq!(s.outcome, Outcome::Orbit, "{name}: {}", s.message);
                    assert!(orbit_error_km(&s) < 0.001, "{name}: {s:?}");
                    let notes = guidance_notes(&flight);
                    assert!(notes.is_empty(), "{name}: {notes:?}");
                    apoapses.push(s.apoapsis_altitude_km.unwrap());
                }
                assert!((apoapses[0] - apoapses[1]).abs() < 1e-3, "{apoapses:?}");
                variants += 1;
            }
        }
    }
    assert_eq!(variants, 24);
}

#[test]
fn peg_reaches_400_km_from_the_seed_pad_near_the_optimum() {
    // The seed vehicle's reach is about 447 km (the minimum-propellant ascent of `ascent
    // optimize` needs 4974.8 m/s at 440 km, rising 3.3 m/s per km, and the stages hold
    // 4999.0 m/s). At 400 km PEG once failed from lift-off; the optimum is 4840.8 m/s.
    let m = to_altitude(SEED_PEG, 400.0);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let s = flight.summary(&m);
    assert_eq!(s.outcome, Outcome::Orbit, "{}", s.message);
    assert!(orbit_error_km(&s) < 0.001, "{s:?}");
    let excess = s.delta_v_m_s / 4840.8 - 1.0;
    assert!((0.0..0.001).contains(&excess), "Δv {}", s.delta_v_m_s);
    assert!(guidance_notes(&flight).is_empty());
}

#[test]
fn peg_says_when_the_target_is_out_of_reach() {
    // 450 km: just beyond the vehicle's reach. PEG's converged steering needs more than the
    // stages hold; it says by how much from its first cycle and flies to depletion.
    let m = to_altitude(SEED_PEG, 450.0);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    assert_eq!(
        flight.outcome,
        Outcome::PropellantExhausted,
        "{}",
        flight.message
    );
    let notes = guidance_notes(&flight);
    assert!(
        notes[0].starts_with("stage 1: the target is out of reach"),
        "{notes:?}"
    );
    // The shortfall it names is what the optimum's slope predicts: 4974.8 + 3.34 × 10 m/s
    // against 4999.0 m/s, about 9 m/s for the optimum; PEG's path, a little longer, 12.3.
    let short: f64 = notes[0]
        .split(" m/s short")
        .next()
        .and_then(|s| s.rsplit('(').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((5.0..20.0).contains(&short), "{short}");
    // Far out of reach, no steering converges at all: the flight ends as guidance_failed,
    // naming the stage and the time, after holding the lift-off program for ten cycles.
    let m = to_altitude(SEED_PEG, 5000.0);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    assert_eq!(flight.outcome, Outcome::GuidanceFailed);
    assert!(
        flight.message.starts_with("guidance failed at t = ")
            && flight
                .message
                .contains("during stage 1: PEG found no converged steering"),
        "{}",
        flight.message
    );
    let notes = guidance_notes(&flight);
    assert!(
        notes[0].contains("holding the lift-off program"),
        "{notes:?}"
    );
    assert_eq!(
        notes.len(),
        2,
        "one note when it stops converging, one when it fails"
    );
}

#[test]
fn the_seed_law_with_no_steering_to_the_target_fails_by_name() {
    // 5000 km: the target's circular speed (2258.5 m/s) is below the horizontal speed at stage-2
    // ignition, so the seed's time-to-go is negative from the start. The flight once cut
    // stage 2 off at ignition with nothing burned and called it done.
    let m = to_altitude(include_str!("../../../../examples/seed.toml"), 5000.0);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    assert_eq!(flight.outcome, Outcome::GuidanceFailed);
    assert!(
        flight
            .message
            .contains("during stage 2: seed_explicit has no steering"),
        "{}",
        flight.message
    );
    let v_circular =
        (m.environment.body.gm_m3_s2 / (m.environment.body.equatorial_radius_m + 5e6)).sqrt();
    assert!(flight.message.contains(&format!("{v_circular:.1} m/s")));
}

#[test]
fn peg_under_a_g_limit_freezes_for_its_own_time_to_go_and_inserts_on_target() {
    // 0.6 g on both stages of the seed vehicle under PEG: stage 2 is throttled from 37.4 t on,
    // through its terminal freeze. PEG plans the throttled burn (constant acceleration), so
    // the freeze, entered at the first cycle with t_go < 10 s, lasts between 9 and 10 s, and
    // the orbit is on target. Planned at full thrust it lasted 11.2 s and missed by 1.8 km.
    let mut m = mission(SEED_PEG);
    m.vehicle.stages[0].engine.min_throttle = 0.4;
    m.vehicle.stages[1].engine.min_throttle = 0.5;
    m.guidance.throttle_limits = ThrottleLimits {
        max_g_load: Some(0.6),
        max_dynamic_pressure_pa: None,
    };
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let s = flight.summary(&m);
    assert_eq!(s.outcome, Outcome::Orbit, "{}", s.message);
    assert!(orbit_error_km(&s) < 0.001, "{s:?}");
    assert!((s.max_g - 0.6).abs() < 1e-9);
    let at = |kind: ascent::EventKind| {
        flight
            .events
            .iter()
            .find(|e| e.kind == kind)
            .map(|e| e.sample.time_s)
            .unwrap()
    };
    let freeze = at(ascent::EventKind::PhaseStart(
        ascent::guidance::Phase::TerminalGuidance,
    ));
    let limited = flight
        .events
        .iter()
        .filter(|e| {
            e.kind == ascent::EventKind::Throttle(ascent::guidance::ThrottleMode::GLoadLimit)
        })
        .map(|e| e.sample.time_s)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(limited < freeze, "stage 2 throttled before the freeze");
    let frozen = at(ascent::EventKind::Cutoff) - freeze;
    assert!((9.0..=10.0).contains(&frozen), "frozen {frozen} s");
}

#[test]
fn peg_on_stage_2_alone_converges_from_every_meco_of_the_seed_pitch_range() {
    // The seed's stage 1 (gravity turn) at pitch-overs from 3° to 6.5°, then PEG from a cold
    // start at stage-2 ignition: every cycle converges. Where the MECO leaves the orbit within
    // reach, PEG reaches it; where not (the steepest and flattest starts), it says by how much
    // it is short and burns to depletion, never flying an unconverged iterate.
    let mut m = Scenario::seed().to_mission().unwrap();
    m.guidance.laws[1] = GuidanceLaw::Peg(ascent::guidance::PegSettings {
        cycle_s: 1.0,
        terminal_freeze_s: 10.0,
        free_range: FreeRange::Transversality,
        liftoff: None,
        vehicle_model: None,
        abort_to_orbit: None,
    });
    let (mut reached, mut short) = (0, 0);
    for pitch_deg in [3.0_f64, 3.5, 4.0, 4.35, 5.0, 5.5, 6.0, 6.5] {
        *m.guidance.laws[0].pitch_over_angle_mut().unwrap() = pitch_deg.to_radians();
        let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
        let notes = guidance_notes(&flight);
        let s = flight.summary(&m);
        match s.outcome {
            Outcome::Orbit => {
                assert!(orbit_error_km(&s) < 0.001, "{pitch_deg}°: {s:?}");
                assert!(notes.is_empty(), "{pitch_deg}°: {notes:?}");
                reached += 1;
            }
            Outcome::PropellantExhausted => {
                assert_eq!(notes.len(), 1, "{pitch_deg}°: {notes:?}");
                assert!(notes[0].contains("out of reach"), "{pitch_deg}°: {notes:?}");
                short += 1;
            }
            other => panic!("{pitch_deg}°: {other:?}: {}", s.message),
        }
    }
    // Measured: 3.5° to 6° reach it; 3° and 6.5° leave it out of reach.
    assert_eq!((reached, short), (6, 2));
}

#[test]
fn a_solution_handed_across_staging_starts_the_next_stage_warm() {
    // At the seed's MECO (PEG on both stages, 400 km), the last stage-1 solution re-based to
    // stage 2's ignition mass warm-starts stage 2's first cycle: it converges in at most two
    // predictions, to the same cutoff as a cold start, which needs many more.
    let m = to_altitude(SEED_PEG, 400.0);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let meco = flight.meco.as_ref().unwrap().state;
    let frame = m.launch_frame();
    let target = CutoffTarget::Insertion {
        radius_m: m.guidance.target.radius_m(&m.environment.body),
        speed_m_s: m.guidance.target.insertion_speed_m_s(&m.environment.body),
        flight_path_angle_rad: 0.0,
        plane_normal: frame.plane_normal(),
    };
    let t = flight.meco.as_ref().unwrap().time_s;
    let solve = |stage: usize, state: &State, previous: Option<&solver::PegSolution>| {
        let plan = BurnPlan::from_vehicle(&m.vehicle, stage, state.m);
        let s = solver::solve(
            &m.environment.body,
            &target,
            &plan,
            FreeRange::Transversality,
            t,
            state,
            previous,
        );
        assert!(s.converged && s.feasible, "{s:?}");
        s
    };
    let last_of_stage_1 = solve(0, &meco, None);
    let lit = State {
        m: m.vehicle.ignition_mass_kg(1),
        ..meco
    };
    let cold = solve(1, &lit, None);
    let handed = last_of_stage_1.rebased(0.0, lit.m);
    let warm = solve(1, &lit, Some(&handed));
    assert!(warm.predictions <= 2, "{} predictions", warm.predictions);
    assert!(cold.predictions > 10, "{} predictions", cold.predictions);
    assert!((warm.time_to_go_s - cold.time_to_go_s).abs() < 1e-6);
    assert!((warm.delta_v_to_go_m_s - cold.delta_v_to_go_m_s).abs() < 1e-6);
}

/// Stage 2 of `seed-peg` from its MECO, PEG driven cycle by cycle. The first cycle solves; one
/// second later the state flown on that steering (integrated by adaptive DOP853 at 1e-12, the
/// truth) is on the solution's path, so the cycle keeps the solution and predicts nothing; an
/// independent cold solve from that state finds the same steering and cutoff, within the
/// corrector's tolerance. Off the path it solves: after
/// a 1 mm/s kick (over the 200 s to go, 0.2 m of cutoff position against the 1 mm tolerance),
/// and after an engine out (the plan changed, though the state has not moved yet).
#[test]
fn a_cycle_on_the_solutions_path_keeps_it_and_one_off_it_solves() {
    use ascent::guidance::peg::{Peg, PegSettings};
    use ascent::guidance::{FlightContext, Guidance, Transition};

    let m = mission(SEED_PEG);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let meco = flight.meco.as_ref().unwrap();
    let t0 = meco.time_s;
    let lit = State {
        m: m.vehicle.ignition_mass_kg(1),
        ..meco.state
    };
    let frame = m.launch_frame();
    let body = &m.environment.body;
    let ctx = FlightContext {
        body,
        launch: &frame,
        target: &m.guidance.target,
        vehicle: &m.vehicle,
        stage_index: 1,
        ignition_time_s: t0,
    };
    let mut peg = Peg::new(PegSettings {
        cycle_s: 1.0,
        terminal_freeze_s: 10.0,
        free_range: FreeRange::Transversality,
        liftoff: None,
        vehicle_model: None,
        abort_to_orbit: None,
    });
    assert_eq!(peg.start(t0, &lit, &ctx), Transition::Continue);
    assert_eq!(peg.cycle_counts(), (0, 1));
    let solved = peg.solution().unwrap().clone();

    // The truth: gravity and the stage's full thrust along PEG's steering, for one cycle.
    let stage = &m.vehicle.stages[1];
    let (thrust, ve) = (stage.thrust_n(), stage.exhaust_velocity_m_s());
    let rhs = |t: f64, y: &[f64; 7], dy: &mut [f64; 7]| {
        let s = State::from_vector(y);
        let a = body.gravity(&s.r) + thrust / s.m * peg.steer(t, &s, &ctx).direction;
        *dy = [s.v.x, s.v.y, s.v.z, a.x, a.y, a.z, -thrust / ve];
    };
    let options = ode::Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..ode::Options::default()
    };
    let flown = ode::integrate(
        &rhs,
        t0,
        lit.to_vector(),
        t0 + 1.0,
        &[],
        &options,
        &mut |_| {},
    )
    .unwrap();
    let t1 = flown.t;
    let on_path = State::from_vector(&flown.y);

    let mut kept = peg.clone();
    assert_eq!(kept.on_event(0, t1, &on_path, &ctx), Transition::Continue);
    assert_eq!(kept.cycle_counts(), (1, 1), "kept, solved");
    let k = kept.solution().unwrap();
    assert_eq!(k, &solved, "the kept steering is the solution of t0");
    let plan = BurnPlan::from_vehicle(&m.vehicle, 1, on_path.m);
    let target = ascent::guidance::peg::insertion_target(&ctx, t0 + solved.time_to_go_s);
    let cold = solver::solve(
        body,
        &target,
        &plan,
        FreeRange::Transversality,
        t1,
        &on_path,
        None,
    );
    assert!(cold.converged && cold.feasible, "{cold:?}");
    let flown_dv = ve * (lit.m / on_path.m).ln();
    let dt_go = cold.time_to_go_s - (solved.time_to_go_s - (t1 - t0));
    let ddv = cold.delta_v_to_go_m_s - (solved.delta_v_to_go_m_s - flown_dv);
    // Within the corrector's own 1e-5 m/s (2e-6 s of burn at 5 m/s²); measured 2.5e-8 s,
    // 1.6e-7 m/s and 9e-10 rad.
    assert!(dt_go.abs() < 2e-6, "t_go differs by {dt_go:e} s");
    assert!(ddv.abs() < 1e-5, "Δv to go differs by {ddv:e} m/s");
    for tau in [0.0, 50.0, 100.0, 150.0] {
        // The chord between unit vectors: the angle, resolved below acos's 1e-8.
        let angle = (cold.direction(t1 + tau) - solved.direction(t1 + tau)).norm();
        assert!(angle < 1e-8, "τ = {tau} s: {angle:e} rad apart");
    }

    // Off the path: a 1 mm/s kick.
    let mut kicked = peg.clone();
    let off = State {
        v: on_path.v + Vector3::new(0.0, 0.0, 1e-3),
        ..on_path
    };
    assert_eq!(kicked.on_event(0, t1, &off, &ctx), Transition::Continue);
    assert_eq!(kicked.cycle_counts(), (0, 2), "kept, solved");

    // An engine out at the cycle: the state is still on the path, the plan is not.
    let mut one_engine = m.vehicle.clone();
    one_engine.stages[1].engine_count = 1;
    let failed = FlightContext {
        vehicle: &one_engine,
        ..ctx
    };
    let mut out = peg.clone();
    out.on_event(0, t1, &on_path, &failed);
    assert_eq!(out.cycle_counts(), (0, 2), "kept, solved");
}
