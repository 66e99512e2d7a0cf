//! Verification of the engine against analytic solutions.

use crate::common;

use common::*;

use ascent::body::Body;
use ascent::dynamics::{EquationsOfMotion, PoweredFlight};
use ascent::guidance::{FlightContext, GuidanceLaw, Phase};
use ascent::launch::LaunchFrame;
use ascent::orbit::{Orbit, TargetOrbit};
use ascent::state::State;
use ascent::vehicle::{Stage, Vehicle};
use ascent::{EventKind, FlyOptions, Mission, Scenario};
use nalgebra::Vector3;

fn seed_mission() -> Mission {
    Scenario::seed().to_mission().unwrap()
}

#[test]
fn kepler_coast_returns_to_its_start_after_one_period() {
    // An ellipse around the seed's Mars (a = 5000 km, e = 0.3), started at periapsis with an
    // out-of-plane tilt: after one period 2π√(a³/μ) the state must return, and energy, angular
    // momentum and the eccentricity vector must be conserved.
    let body = Body::mars_seed();
    let mu = body.gm_m3_s2;
    let (a, e) = (5.0e6_f64, 0.3_f64);
    let rp = a * (1.0 - e);
    let vp = (mu * (1.0 + e) / rp).sqrt();
    let tilt = 0.4_f64;
    let y0 = State {
        r: Vector3::new(rp, 0.0, 0.0),
        v: Vector3::new(0.0, vp * tilt.cos(), vp * tilt.sin()),
        m: 1000.0,
    };
    let period = 2.0 * std::f64::consts::PI * (a.powi(3) / mu).sqrt();
    let eom = EquationsOfMotion {
        body: &body,
        powered: None,
        drag: None,
        rigid_body: None,
    };
    let y1 = integrate(&eom, y0, period);
    assert!(
        (y1.r - y0.r).norm() / y0.r.norm() < 1e-9,
        "{}",
        (y1.r - y0.r).norm()
    );
    assert!((y1.v - y0.v).norm() / y0.v.norm() < 1e-9);
    let o0 = Orbit::from_state(mu, &y0.r, &y0.v);
    let o1 = Orbit::from_state(mu, &y1.r, &y1.v);
    assert!(((o1.energy_j_kg - o0.energy_j_kg) / o0.energy_j_kg).abs() < 1e-10);
    let h0 = y0.r.cross(&y0.v);
    assert!((y1.r.cross(&y1.v) - h0).norm() / h0.norm() < 1e-10);
    assert!((o1.eccentricity - e).abs() < 1e-10);
    assert!((o1.semi_major_axis_m - a).abs() / a < 1e-10);
}

fn one_stage_vehicle(dry: f64, propellant: f64) -> Vehicle {
    Vehicle {
        payload_mass_kg: 0.0,
        stages: vec![Stage {
            name: "test".into(),
            dry_mass_kg: dry,
            propellant_mass_kg: propellant,
            engine: ascent::propulsion::Engine::rl10b2_seed(),
            engine_count: 2,
            ignition_delay_s: 0.0,
            boosters: Vec::new(),
            jettisons: Vec::new(),
            aerodynamics: None,
        }],
        aerodynamics: None,
        rigid_body: None,
    }
}

#[test]
fn thrust_without_gravity_gives_tsiolkovsky() {
    // μ = 0: Δv = v_e ln(m0/m1) exactly, along the thrust.
    let body = Body {
        gm_m3_s2: 0.0,
        rotation_rate_rad_s: 0.0,
        ..Body::mars_seed()
    };
    let mission = seed_mission();
    let frame = LaunchFrame::new(&body, &mission.environment.launch);
    let vehicle = one_stage_vehicle(5_000.0, 20_000.0);
    let target = TargetOrbit::circular(2e5);
    let dir = Vector3::new(0.6, -0.8, 0.0);
    let guidance = FixedDirection(dir);
    let eom = EquationsOfMotion {
        body: &body,
        powered: Some(PoweredFlight {
            guidance: &guidance,
            ctx: FlightContext {
                body: &body,
                launch: &frame,
                target: &target,
                vehicle: &vehicle,
                stage_index: 0,
                ignition_time_s: 0.0,
            },
            ambient: &ascent::atmosphere::Vacuum,
        }),
        drag: None,
        rigid_body: None,
    };
    let y0 = State {
        r: Vector3::new(1e7, 0.0, 0.0),
        v: Vector3::new(10.0, 20.0, 30.0),
        m: 25_000.0,
    };
    let burn = vehicle.stages[0].burn_time_s();
    let y1 = integrate(&eom, y0, burn);
    let ve = vehicle.stages[0].exhaust_velocity_m_s();
    let dv = ve * (25_000.0_f64 / 5_000.0).ln();
    assert!((y1.m - 5_000.0).abs() < 1e-8);
    assert!(((y1.v - y0.v).norm() - dv).abs() / dv < 1e-11);
    assert!((y1.v - y0.v).normalize().dot(&dir) > 1.0 - 1e-14);
}

#[test]
fn vertical_ascent_in_uniform_gravity_matches_the_rocket_equation() {
    // v(t) = v_e ln(m0/m) − g t, and the height above.
    let g = 3.711;
    let body = flat_planet(g);
    let mission = seed_mission();
    let frame = LaunchFrame::new(&body, &mission.environment.launch);
    let vehicle = one_stage_vehicle(5_000.0, 15_000.0);
    let target = TargetOrbit::circular(2e5);
    let guidance = FixedDirection(frame.up);
    let eom = EquationsOfMotion {
        body: &body,
        powered: Some(PoweredFlight {
            guidance: &guidance,
            ctx: FlightContext {
                body: &body,
                launch: &frame,
                target: &target,
                vehicle: &vehicle,
                stage_index: 0,
                ignition_time_s: 0.0,
            },
            ambient: &ascent::atmosphere::Vacuum,
        }),
        drag: None,
        rigid_body: None,
    };
    let m0 = 20_000.0;
    let y0 = State {
        r: frame.site_position,
        v: Vector3::zeros(),
        m: m0,
    };
    let stage = &vehicle.stages[0];
    let (ve, mdot) = (stage.exhaust_velocity_m_s(), stage.mass_flow_kg_s());
    for t in [10.0, 100.0, 250.0] {
        let y = integrate(&eom, y0, t);
        let m = m0 - mdot * t;
        let v = ve * (m0 / m).ln() - g * t;
        assert!((y.v.dot(&frame.up) - v).abs() < 1e-9 * v, "t = {t}");
        let h = vertical_height(ve, m0, mdot, g, t);
        let got = (y.r - frame.site_position).dot(&frame.up);
        assert!((got - h).abs() < 1e-9 * h, "t = {t}: {got} vs {h}");
    }
}

#[test]
fn pitch_over_event_lands_on_the_analytic_crossing_time() {
    // Fly the seed's stage-1 law on a flat, non-rotating planet: the vertical rise ends when
    // h(t) = 100 m, whose root is found here from the closed form to 1e-13 s.
    let g = 3.711;
    let mut mission = seed_mission();
    mission.environment.body = flat_planet(g);
    mission.vehicle = one_stage_vehicle(20_000.0, 30_000.0);
    mission.guidance.laws = vec![GuidanceLaw::SeedGravityTurn {
        pitch_rad: 4.35_f64.to_radians(),
        vertical_rise_m: 100.0,
    }];
    let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
    let t_event = flight
        .event(EventKind::PhaseStart(Phase::PitchOver))
        .expect("pitch-over")
        .sample
        .time_s;
    let stage = &mission.vehicle.stages[0];
    let (ve, mdot) = (stage.exhaust_velocity_m_s(), stage.mass_flow_kg_s());
    let m0 = mission.vehicle.ignition_mass_kg(0);
    let (mut lo, mut hi) = (0.0_f64, 60.0_f64);
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if vertical_height(ve, m0, mdot, g, mid) < 100.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(
        (t_event - lo).abs() < 1e-9,
        "event at {t_event}, analytic {lo}"
    );
}

#[test]
fn the_vehicle_on_the_pad_moves_with_the_surface() {
    // The seed: v_surf = 2π · 3396.19 km / 88,560 s = 240.95 m/s.
    let mission = seed_mission();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let pad = &flight.samples[0];
    assert_eq!(pad.time_s, 0.0);
    assert!((pad.inertial_speed_m_s - 240.95).abs() < 0.005);
    assert!(pad.air_speed_m_s < 1e-9);
    assert!(pad.altitude_m.abs() < 1e-9);
}

#[test]
fn delta_v_quadrature_equals_the_rocket_equation() {
    // The flight integrates ∫F/m dt by Gauss–Legendre on the dense output; at constant Isp it is
    // Σ v_e ln(m_ignition / m_end) per stage.
    let mission = seed_mission();
    let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
    let ve = mission.vehicle.stages[0].exhaust_velocity_m_s();
    let meco = flight.meco.as_ref().unwrap().state.m;
    let seco = flight.seco.as_ref().unwrap().state.m;
    let expected = ve * (mission.vehicle.ignition_mass_kg(0) / meco).ln()
        + ve * (mission.vehicle.ignition_mass_kg(1) / seco).ln();
    assert!(
        (flight.budget.ideal_m_s - expected).abs() < 1e-8 * expected,
        "{} vs {expected}",
        flight.budget.ideal_m_s
    );
}

#[test]
fn downrange_is_the_seeds_surface_arc() {
    // The seed: downrange = R (θ − ω t), θ = atan2(x, y) in its frame.
    let mission = seed_mission();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let frame = mission.launch_frame();
    let (r_mars, omega) = (
        mission.environment.body.equatorial_radius_m,
        mission.environment.body.rotation_rate_rad_s,
    );
    for s in flight.samples.iter().filter(|s| s.time_s < 1000.0) {
        let p = frame.to_launch(&s.state.r);
        let seed = r_mars * (p.x.atan2(p.y) - omega * s.time_s);
        assert!((s.downrange_m - seed).abs() < 1e-6, "t = {}", s.time_s);
    }
}

#[test]
fn the_coast_keeps_the_cutoff_orbit() {
    let mission = seed_mission();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let end = flight.samples.last().unwrap();
    assert!((end.time_s - 6500.0).abs() < 1e-9);
    let mu = mission.environment.body.gm_m3_s2;
    let o = Orbit::from_state(mu, &end.state.r, &end.state.v);
    assert!((o.periapsis_radius_m - flight.orbit.periapsis_radius_m).abs() < 1e-3);
    assert!((o.apoapsis_radius_m - flight.orbit.apoapsis_radius_m).abs() < 1e-3);
}

#[test]
fn samples_are_in_time_order_on_the_output_grid() {
    let mission = seed_mission();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let rows = flight.trajectory_rows();
    assert!(
        rows.windows(2)
            .all(|w| w[0].sample.time_s <= w[1].sample.time_s)
    );
    // Every whole second is there, and every event.
    for k in 0..=6500 {
        let t = f64::from(k);
        assert!(rows.iter().any(|r| r.sample.time_s == t), "t = {t}");
    }
    for e in &flight.events {
        assert!(
            rows.iter().any(|r| r.event == Some(e)),
            "event {} has no row",
            e.label
        );
    }
    // Events keep the timeline's order in the table, also at one instant (332.7 s: burnout,
    // separation, ignition, explicit guidance).
    let labelled: Vec<&str> = rows
        .iter()
        .filter_map(|r| r.event.map(|e| e.kind.name()))
        .collect();
    let timeline: Vec<&str> = flight.events.iter().map(|e| e.kind.name()).collect();
    assert_eq!(labelled, timeline);
}

#[test]
fn a_coast_between_stages_conserves_energy_and_ends_at_its_time() {
    // Stage 2 lit 100 s after MECO: the coast is a Kepler arc, so the specific energy at ignition
    // equals the energy at MECO; the stack mass drops to M0,2 at separation.
    let mut mission = seed_mission();
    mission.vehicle.stages[1].ignition_delay_s = 100.0;
    let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
    let energy =
        |s: &State| 0.5 * s.v.norm_squared() - mission.environment.body.gm_m3_s2 / s.r.norm();
    let meco = flight.meco.as_ref().unwrap();
    let ignition = flight.event(EventKind::Ignition).unwrap();
    assert!((ignition.sample.time_s - (332.7 + 100.0)).abs() < 1e-9);
    assert!((ignition.sample.state.m - 42_982.0).abs() < 1e-9);
    let (e0, e1) = (energy(&meco.state), energy(&ignition.sample.state));
    assert!(((e1 - e0) / e0).abs() < 1e-10, "{e0} vs {e1}");
    let separation = flight.event(EventKind::Separation).unwrap();
    assert_eq!(separation.sample.time_s, meco.time_s);
}

#[test]
fn the_delta_v_budget_closes() {
    // ∫F/m dt = (|v_SECO| − |v_pad|) + gravity + steering + drag losses, each integral taken
    // with the integrator's own steps (quadrature components, `dynamics::budget`): the residual
    // is integration error only (−3.9e-9 m/s for the seed at rtol 1e-10, −1.7e-9 with drag,
    // −2.2e-9 with the coast; 1.9e-7 for the seed by the earlier 5-point Gauss–Legendre rule on
    // the dense output). Checked for the seed, with drag on, and with a coast between the stages.
    let seed = seed_mission();
    let mut drag = seed.clone();
    drag.vehicle.aerodynamics = Some(ascent::vehicle::Aerodynamics {
        reference_area_m2: 20.0,
        drag_coefficient: ascent::vehicle::DragCoefficient::Constant(1.2),
    });
    let mut coast = seed.clone();
    coast.vehicle.stages[1].ignition_delay_s = 60.0;
    for (name, mission) in [("seed", &seed), ("drag", &drag), ("coast", &coast)] {
        let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let b = flight.budget;
        assert!(
            b.residual_m_s().abs() < 1e-8,
            "{name}: residual {}",
            b.residual_m_s()
        );
        assert!(
            b.gravity_loss_m_s > 500.0 && b.steering_loss_m_s > 0.0,
            "{name}: {b:?}"
        );
        assert!((b.rotation_gain_m_s - 240.954).abs() < 1e-3);
        if name == "drag" {
            assert!(b.drag_loss_m_s > 1.0, "{b:?}");
        } else {
            assert_eq!(b.drag_loss_m_s, 0.0);
        }
    }
}
