//! PEG on a flight that leaves its solution's path every cycle: an unmodelled force, the same
//! each cycle (drag, an ambient-pressure loss, a rigid body's attitude lag do this), moves the
//! flight off the path guidance predicts by far more than the corrector's tolerance, so every
//! cycle solves. Warm-started from the last cycle's solution plus the correction the last
//! cycles needed, extrapolated (`peg::solver`), a cycle's first prediction already meets the
//! tolerances: one prediction a solve. The steering it converges to is the one a cold solve
//! from the same state finds.

use crate::common::*;

use ascent::guidance::peg::plan::BurnPlan;
use ascent::guidance::peg::solver::{self, FreeRange};
use ascent::guidance::peg::{Peg, PegSettings};
use ascent::guidance::{FlightContext, Guidance, Transition};
use ascent::state::State;

/// Stage 2 of `seed-peg` from its MECO, PEG driven cycle by cycle, the truth (adaptive DOP853
/// at 1e-12) adding 0.05 m/s² against the MECO velocity to gravity and thrust: 0.05 m/s of
/// deviation a cycle, as `seed-6dof` leaves its path by (0.03–0.1 m/s). Measured: every cycle
/// solves; the first takes 6 predictions (the plain warm start, whose carried Jacobian goes
/// stale on the larger step), the second 3 (one correction to hold on to), every later one 1; the
/// last cycle's steering is 3.3e-8 s of t_go, 2.2e-7 m/s of Δv and 2.4e-9 rad from the cold
/// solve's.
#[test]
fn a_warm_off_path_cycle_takes_one_prediction_and_finds_the_cold_solution() {
    let m = mission(SEED_PEG);
    let flight = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let meco = flight.meco.as_ref().unwrap();
    let t0 = meco.time_s;
    let mut state = State {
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
    assert_eq!(peg.start(t0, &state, &ctx), Transition::Continue);
    assert!(peg.converged());

    let stage = &m.vehicle.stages[1];
    let (thrust, ve) = (stage.thrust_n(), stage.exhaust_velocity_m_s());
    let bias = -0.05 * meco.state.v.normalize();
    let options = ode::Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..ode::Options::default()
    };
    const CYCLES: usize = 40;
    let mut per_cycle = Vec::with_capacity(CYCLES);
    let mut t = t0;
    for k in 1..=CYCLES {
        let rhs = |t: f64, y: &[f64; 7], dy: &mut [f64; 7]| {
            let s = State::from_vector(y);
            let a = body.gravity(&s.r) + thrust / s.m * peg.steer(t, &s, &ctx).direction + bias;
            *dy = [s.v.x, s.v.y, s.v.z, a.x, a.y, a.z, -thrust / ve];
        };
        let end = t0 + k as f64;
        let flown =
            ode::integrate(&rhs, t, state.to_vector(), end, &[], &options, &mut |_| {}).unwrap();
        (t, state) = (flown.t, State::from_vector(&flown.y));
        let before = peg.predictions();
        assert_eq!(peg.on_event(0, t, &state, &ctx), Transition::Continue);
        assert!(peg.converged(), "cycle {k} did not converge");
        per_cycle.push(peg.predictions() - before);
    }
    // Off the path every cycle: no cycle keeps its solution.
    assert_eq!(peg.cycle_counts(), (0, CYCLES + 1), "kept, solved");
    // The plain warm start (no correction history yet) needs more than one prediction: the
    // deviation is real. From two cycles of history on (a line, then a quadratic), one.
    assert!(per_cycle[0] >= 2, "{per_cycle:?}");
    assert!(
        per_cycle[2..].iter().all(|&n| n == 1),
        "predictions per cycle {per_cycle:?}"
    );

    // The converged steering of the last cycle against a cold solve from the same state.
    let warm = peg.solution().unwrap();
    let plan = BurnPlan::from_vehicle(&m.vehicle, 1, state.m);
    let target = ascent::guidance::peg::insertion_target(&ctx, t + warm.time_to_go_s);
    let cold = solver::solve(
        body,
        &target,
        &plan,
        FreeRange::Transversality,
        t,
        &state,
        None,
    );
    assert!(cold.converged && cold.feasible, "{cold:?}");
    assert!(cold.predictions > 10, "{} predictions", cold.predictions);
    // Both within the corrector's 1e-5 m/s of the same root: Δv to go to 1e-5 m/s, t_go to
    // 2e-6 s (1e-5 m/s at 5 m/s²), the thrust direction to 1e-8 rad.
    let dt_go = cold.time_to_go_s - warm.time_to_go_s;
    let ddv = cold.delta_v_to_go_m_s - warm.delta_v_to_go_m_s;
    assert!(dt_go.abs() < 2e-6, "t_go differs by {dt_go:e} s");
    assert!(ddv.abs() < 1e-5, "Δv to go differs by {ddv:e} m/s");
    for tau in [0.0, 50.0, 100.0, 150.0] {
        let angle = (cold.direction(t + tau) - warm.direction(t + tau)).norm();
        assert!(angle < 1e-8, "τ = {tau} s: {angle:e} rad apart");
    }
}
