//! The minimum-propellant ascent against an independent direct-collocation solution
//! (Hermite–Simpson, 100 nodes per phase, checked by forward integration) of the same vehicle:
//!
//! | case | Δv (m/s) | final mass (kg) |
//! |---|---|---|
//! | 200 km, stage 2 lit at MECO | 4139.0 | 33,489 |
//! | 200 km, free coast (about 350 s) | 3821.9 | 35,898 |
//! | 250 km, no coast / free coast | 4319.5 / 3897.2 (less checked: 0.5 %) | |
//! | 200 km, 11 s vertical rise first, no coast | 4144.6 | |
//!
//! The tests use a coarser grid than the command's default (10 control intervals in 2 shooting
//! segments per stage instead of 20 in 4) to keep them short: the optimal steering is smooth
//! and nearly linear in time, and the coarse grid's Δv agrees with the default's to 0.01 m/s.
//! Every optimum is verified by flying its steering with the ordinary simulator.

use ascent::flight::Outcome;
use ascent::optimize::{AscentOptions, Grid, OptimalAscent, optimal_ascent};
use ascent::targeting::best_pitch;
use ascent::{Mission, Scenario};
use std::sync::OnceLock;

const TEST_GRID: Grid = Grid {
    control_intervals: 10,
    segments_per_stage: 2,
    steps_per_interval: 2,
};

fn mission(altitude_km: f64) -> Mission {
    let mut s = Scenario::seed();
    s.target.altitude_km = altitude_km;
    s.to_mission().unwrap()
}

fn solve(altitude_km: f64, allow_coast: bool, vertical_rise_s: Option<f64>) -> OptimalAscent {
    optimal_ascent(
        &mission(altitude_km),
        &AscentOptions {
            allow_coast,
            vertical_rise_s,
            grid: TEST_GRID,
        },
    )
    .unwrap()
}

/// The optimum to 200 km circular (without or with a free coast), solved once per test binary:
/// several tests read it.
fn optimum_200_km(allow_coast: bool) -> &'static OptimalAscent {
    static DIRECT: OnceLock<OptimalAscent> = OnceLock::new();
    static COAST: OnceLock<OptimalAscent> = OnceLock::new();
    let cell = if allow_coast { &COAST } else { &DIRECT };
    cell.get_or_init(|| solve(200.0, allow_coast, None))
}

/// The forward-propagated flight reaches the circular target orbit within 1 km and 1 m/s, with
/// the mass the optimiser predicted; its Δv budget closes.
fn assert_verified(o: &OptimalAscent) {
    let m = &o.mission;
    let f = &o.flight;
    assert_eq!(f.outcome, Outcome::Orbit, "{}", f.message);
    let radius = m.environment.body.equatorial_radius_m;
    let target = m.guidance.target.altitude_m;
    let peri = f.orbit.periapsis_radius_m - radius;
    let apo = f.orbit.apoapsis_radius_m - radius;
    assert!(
        (peri - target).abs() < 1e3 && (apo - target).abs() < 1e3,
        "{peri} × {apo}"
    );
    let seco = f.seco.as_ref().unwrap();
    assert!(
        (seco.inertial_speed_m_s - m.guidance.target.speed_m_s(&m.environment.body)).abs() < 1.0
    );
    assert!((seco.altitude_m - target).abs() < 1e3);
    assert!(
        (seco.state.m - o.predicted_final_mass_kg).abs() < 0.5,
        "{} vs {}",
        seco.state.m,
        o.predicted_final_mass_kg
    );
    // ∫F/m dt = (|v_SECO| − |v_pad|) + gravity + steering + drag losses.
    assert!(f.budget.residual_m_s().abs() < 1e-4, "{:?}", f.budget);
    assert!((f.budget.rotation_gain_m_s - 240.954).abs() < 1e-3);
    // Above the impulsive bound from the rotating surface (3410 m/s to 200 km).
    assert!(f.budget.ideal_m_s > 3410.0);
}

fn within(got: f64, want: f64, fraction: f64) -> bool {
    (got - want).abs() <= fraction * want
}

#[test]
fn optimum_to_200_km_without_coast_is_the_collocation_optimum() {
    let o = optimum_200_km(false);
    assert_verified(o);
    let dv = o.flight.budget.ideal_m_s;
    let mass = o.flight.seco.as_ref().unwrap().state.m;
    assert!(within(dv, 4139.0, 0.0025), "{dv}");
    assert!(within(mass, 33_489.0, 0.0025), "{mass}");
    assert_eq!(o.coast_s, 0.0);
    // 110 m/s better than the best the seed's guidance can do (4249.5 m/s).
    let seed = best_pitch(&mission(200.0), (2f64.to_radians(), 8f64.to_radians())).unwrap();
    assert!(dv < seed.flight.budget.ideal_m_s - 100.0);
}

#[test]
fn optimum_to_200_km_with_a_free_coast_is_the_collocation_optimum() {
    let o = optimum_200_km(true);
    assert_verified(o);
    let dv = o.flight.budget.ideal_m_s;
    let mass = o.flight.seco.as_ref().unwrap().state.m;
    assert!(within(dv, 3821.9, 0.0025), "{dv}");
    assert!(within(mass, 35_898.0, 0.0025), "{mass}");
    assert!((330.0..370.0).contains(&o.coast_s), "{}", o.coast_s);
    // The coast is flown: stage 2 lights that long after MECO.
    let meco = o.flight.meco.as_ref().unwrap().time_s;
    let ignition = o
        .flight
        .event(ascent::EventKind::Ignition)
        .unwrap()
        .sample
        .time_s;
    assert!((ignition - meco - o.coast_s).abs() < 1e-6);
}

#[test]
fn optima_to_250_km_match_the_collocation_to_half_a_percent() {
    let direct = solve(250.0, false, None);
    assert_verified(&direct);
    assert!(within(direct.flight.budget.ideal_m_s, 4319.5, 0.005));
    let coast = solve(250.0, true, None);
    assert_verified(&coast);
    assert!(within(coast.flight.budget.ideal_m_s, 3897.2, 0.005));
}

#[test]
fn a_vertical_rise_costs_delta_v() {
    // The collocation gives 4144.6 m/s with an 11 s vertical rise; this transcription gives
    // 4152.4 m/s (grid-converged: 20 and 40 intervals agree), within the 0.25 % tolerance.
    let o = solve(200.0, false, Some(11.0));
    assert_verified(&o);
    let dv = o.flight.budget.ideal_m_s;
    assert!(within(dv, 4144.6, 0.0025), "{dv}");
    // Vertical for the first 11 s, and dearer than the unconstrained optimum.
    let up = o.steering[0].angle_at(5.0).to_degrees();
    assert!((up - 90.0).abs() < 1e-12);
    assert!(dv > optimum_200_km(false).flight.budget.ideal_m_s + 1.0);
}

#[test]
fn the_optimum_with_drag_pays_a_drag_loss_and_is_still_verified() {
    // The seed with its drag estimate (20 m², C_D 1.2) turned on: the optimum must still reach
    // the orbit when flown, with a positive drag loss in a closing budget, and cost more than
    // the vacuum optimum.
    let mut s = Scenario::seed();
    s.aerodynamics.as_mut().unwrap().drag = true;
    let m = s.to_mission().unwrap();
    let o = optimal_ascent(
        &m,
        &AscentOptions {
            // The atmosphere model's kinks need the shorter steps `Grid::for_mission` takes.
            grid: Grid {
                steps_per_interval: Grid::for_mission(&m).steps_per_interval,
                ..TEST_GRID
            },
            ..AscentOptions::default()
        },
    )
    .unwrap();
    assert_verified(&o);
    assert!(o.flight.budget.drag_loss_m_s > 0.1, "{:?}", o.flight.budget);
    assert!(o.flight.budget.ideal_m_s > 4139.0);
}

#[test]
fn bad_options_are_errors() {
    let m = mission(200.0);
    for options in [
        AscentOptions {
            vertical_rise_s: Some(-1.0),
            ..AscentOptions::default()
        },
        AscentOptions {
            vertical_rise_s: Some(400.0),
            ..AscentOptions::default()
        },
        AscentOptions {
            grid: Grid {
                control_intervals: 10,
                segments_per_stage: 3,
                steps_per_interval: 2,
            },
            ..AscentOptions::default()
        },
    ] {
        assert!(optimal_ascent(&m, &options).is_err());
    }
}

#[test]
fn the_flown_pitch_tables_replay_the_optimisers_trajectory() {
    // The optimum's steering flown as pitch tables by the ordinary simulator (adaptive DOP853,
    // events, its own staging and cutoff) against the optimiser's fixed-step shooting nodes:
    // the same trajectory to within 1 cm at every node, coast included (2 µm measured: the
    // shooting flies the segments in sequence, so its nodes are one continuous trajectory).
    for allow_coast in [false, true] {
        let o = optimum_200_km(allow_coast);
        let samples = &o.flight.samples;
        let position_at = |t: f64| {
            let i = samples
                .partition_point(|s| s.time_s < t)
                .clamp(1, samples.len() - 1);
            let (a, b) = (&samples[i - 1], &samples[i]);
            let w = if b.time_s > a.time_s {
                (t - a.time_s) / (b.time_s - a.time_s)
            } else {
                0.0
            };
            a.state.r + w * (b.state.r - a.state.r)
        };
        assert!(o.shooting_nodes.len() >= 3);
        for (t, node) in &o.shooting_nodes {
            let miss = (position_at(*t) - node.r).norm();
            assert!(
                miss < 0.01,
                "coast {allow_coast}: {miss} m off at t = {t} s"
            );
        }
    }
}

#[test]
fn a_target_beyond_the_vehicles_reach_is_named_so() {
    // The seed vehicle's reach is 447 km (the optimum there needs 4998.1 m/s of the 4999.0 it
    // holds; PEG reaches 446 km). At 500 km the optimiser burns everything and still misses:
    // that is the answer, not a solver failure.
    let err = optimal_ascent(
        &mission(500.0),
        &AscentOptions {
            grid: TEST_GRID,
            ..AscentOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(err, ascent::optimize::OptimizeError::OutOfReach { .. }),
        "{err}"
    );
    assert!(err.to_string().starts_with("the target is out of reach"));
}
