//! PEG: its steering solution against the analytic flat-planet optimum, and the seed vehicle
//! under PEG against the minimum-propellant ascent of the same staging (an independent
//! direct-collocation solution), under knowledge errors, and at two integrator tolerances.

mod common;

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
