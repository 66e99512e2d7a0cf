//! Event location on x'' = −x, x(0) = 1 (x = cos t, v = −sin t), and on y' = 1.

use crate::common;

use common::*;
use ode::{DenseStep, Direction, Event, Method, Stop, integrate};
use std::f64::consts::PI;

fn x_minus(level: f64) -> impl Fn(f64, &[f64; 2]) -> f64 {
    move |_t, y| y[0] - level
}

fn ev<'a>(f: &'a dyn ode::EventFunction<2>, direction: Direction, terminal: bool) -> Event<'a, 2> {
    Event {
        function: f,
        direction,
        terminal,
    }
}

#[test]
fn first_crossing_of_half_is_at_pi_over_3() {
    let g = x_minus(0.5);
    for method in METHODS {
        let mut last: Option<DenseStep<2>> = None;
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &[ev(&g, Direction::Falling, true)],
            &options(method, 1e-10),
            &mut |s| last = Some(s.clone()),
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::Event(0));
        let dt = (sol.t - PI / 3.0).abs();
        let dy = max_abs_diff(&sol.y, &oscillator_exact(sol.t));
        eprintln!("{method:?}: event time error {dt:.3e} s, snapped state error {dy:.3e}");
        assert!(dt < 1e-9, "{method:?}: {dt:e}");
        // The snapped state is a genuine RK step to the event time: analytic to tolerance level.
        assert!(dy < 1e-9, "{method:?}: {dy:e}");
        assert_eq!(sol.hits.len(), 1);
        assert_eq!(sol.hits[0].t, sol.t);
        assert_eq!(sol.hits[0].y, sol.y);
        assert!(!sol.hits[0].rising);
        // The observer got the truncated step, ending at the event with the snapped state.
        let last = last.unwrap();
        assert_eq!(last.t_end(), sol.t);
        assert_eq!(last.y_end(), sol.y);
        assert!(sol.next_step > 0.0);
    }
}

#[test]
fn direction_filters_pick_the_right_crossings() {
    // cos t = 0.5 on [0, 12.5]: π/3 (falling), 5π/3 (rising), 7π/3 (falling), 11π/3 (rising).
    let g = x_minus(0.5);
    let cases = [
        (Direction::Falling, vec![PI / 3.0, 7.0 * PI / 3.0]),
        (Direction::Rising, vec![5.0 * PI / 3.0, 11.0 * PI / 3.0]),
        (
            Direction::Either,
            vec![PI / 3.0, 5.0 * PI / 3.0, 7.0 * PI / 3.0, 11.0 * PI / 3.0],
        ),
    ];
    for method in METHODS {
        for (direction, expected) in &cases {
            let sol = integrate(
                &oscillator,
                0.0,
                [1.0, 0.0],
                12.5,
                &[ev(&g, *direction, false)],
                &options(method, 1e-10),
                &mut ignore,
            )
            .unwrap();
            assert_eq!(sol.stop, Stop::EndTime);
            let times: Vec<f64> = sol.hits.iter().map(|h| h.t).collect();
            assert_eq!(
                times.len(),
                expected.len(),
                "{method:?} {direction:?}: {times:?}"
            );
            for (hit, want) in sol.hits.iter().zip(expected) {
                assert!(
                    (hit.t - want).abs() < 1e-9,
                    "{method:?} {direction:?}: {} vs {want}",
                    hit.t
                );
                assert_eq!(hit.rising, hit.y[1] > 0.0, "rising iff x increasing there");
                // Non-terminal hits carry the interpolated state.
                assert!(max_abs_diff(&hit.y, &oscillator_exact(hit.t)) < 1e-9);
            }
        }
        // As terminal events: Rising stops at 5π/3, Either at π/3.
        for (direction, want) in [
            (Direction::Rising, 5.0 * PI / 3.0),
            (Direction::Either, PI / 3.0),
        ] {
            let sol = integrate(
                &oscillator,
                0.0,
                [1.0, 0.0],
                12.5,
                &[ev(&g, direction, true)],
                &options(method, 1e-10),
                &mut ignore,
            )
            .unwrap();
            assert_eq!(sol.stop, Stop::Event(0));
            assert!(
                (sol.t - want).abs() < 1e-9,
                "{method:?} {direction:?}: {}",
                sol.t
            );
        }
    }
}

#[test]
fn non_terminal_events_are_recorded_before_a_terminal_one() {
    // x = 0.5 (non-terminal, either way) and v = 0 rising (terminal, at t = π).
    let gx = x_minus(0.5);
    let gv = |_t: f64, y: &[f64; 2]| y[1];
    for method in METHODS {
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &[
                ev(&gx, Direction::Either, false),
                ev(&gv, Direction::Rising, true),
            ],
            &options(method, 1e-10),
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::Event(1));
        assert_eq!(sol.hits.len(), 2, "{:?}", sol.hits);
        assert_eq!(sol.hits[0].index, 0);
        assert!((sol.hits[0].t - PI / 3.0).abs() < 1e-9);
        assert_eq!(sol.hits[1].index, 1);
        assert!(sol.hits[1].rising);
        assert!((sol.t - PI).abs() < 1e-9, "{method:?}: {}", sol.t);
        assert!(max_abs_diff(&sol.y, &[-1.0, 0.0]) < 1e-9);
    }
}

#[test]
fn several_events_in_one_step_are_sorted_and_cut_at_the_terminal_one() {
    // Crossings of x = 0.500, 0.499, 0.498, 0.497 lie within 0.0035 s, inside one step (checked
    // below); given out of order, with 0.498 terminal: 0.500 and 0.499 are recorded, 0.497 (later)
    // is not.
    let (a, b, c, d) = (
        x_minus(0.500),
        x_minus(0.499),
        x_minus(0.498),
        x_minus(0.497),
    );
    let events = [
        ev(&b, Direction::Falling, false),
        ev(&d, Direction::Falling, false),
        ev(&c, Direction::Falling, true),
        ev(&a, Direction::Falling, false),
    ];
    for method in METHODS {
        let mut last: Option<DenseStep<2>> = None;
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &events,
            &options(method, 1e-10),
            &mut |s| last = Some(s.clone()),
        )
        .unwrap();
        let last = last.unwrap();
        assert_eq!(sol.stop, Stop::Event(2));
        let idx: Vec<usize> = sol.hits.iter().map(|h| h.index).collect();
        assert_eq!(idx, vec![3, 0, 2], "{method:?}");
        for (hit, level) in sol.hits.iter().zip([0.500f64, 0.499, 0.498]) {
            let err = (hit.t - level.acos()).abs();
            assert!(err < 1e-9, "{method:?} level {level}: {err:e}");
        }
        // All three lie in the last (truncated) step, i.e. they were found in one step.
        for hit in &sol.hits {
            assert!(
                hit.t > last.t_start() && hit.t <= last.t_end(),
                "{method:?}: {} not in [{}, {}]",
                hit.t,
                last.t_start(),
                last.t_end()
            );
        }
    }
}

#[test]
fn event_exactly_at_t0_does_not_fire() {
    // g = x − 1 is 0 at t0 and then negative: not a falling crossing (it never was positive).
    let g_x = x_minus(1.0);
    // g = v is 0 at t0, negative on (0, π), rising through 0 at π: only π counts.
    let g_v = |_t: f64, y: &[f64; 2]| y[1];
    for method in METHODS {
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            4.0,
            &[
                ev(&g_x, Direction::Either, true),
                ev(&g_v, Direction::Either, false),
            ],
            &options(method, 1e-10),
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::EndTime);
        assert_eq!(sol.hits.len(), 1, "{:?}", sol.hits);
        assert_eq!(sol.hits[0].index, 1);
        assert!(sol.hits[0].rising);
        assert!((sol.hits[0].t - PI).abs() < 1e-9);
    }
}

#[test]
fn linear_growth_event_is_exact() {
    let sys = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = 1.0;
    let g = |_t: f64, y: &[f64; 1]| y[0] - 0.3;
    for method in METHODS {
        let sol = integrate(
            &sys,
            0.0,
            [0.0],
            1.0,
            &[Event {
                function: &g,
                direction: Direction::Rising,
                terminal: true,
            }],
            &options(method, 1e-8),
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::Event(0));
        let err = (sol.t - 0.3).abs();
        eprintln!("{method:?}: linear event error {err:.3e}");
        assert!(err < 1e-12, "{method:?}: {err:e}");
        assert!((sol.y[0] - 0.3).abs() < 1e-12);
    }
}

#[test]
fn events_backward_in_time_use_the_order_of_integration() {
    // From t = 0 to −3, x = cos t falls from 1 through 0.5 at t = −π/3 as the integration
    // proceeds, so that crossing is Falling.
    let g = x_minus(0.5);
    for method in METHODS {
        let run = |direction| {
            integrate(
                &oscillator,
                0.0,
                [1.0, 0.0],
                -3.0,
                &[ev(&g, direction, true)],
                &options(method, 1e-10),
                &mut ignore,
            )
            .unwrap()
        };
        let falling = run(Direction::Falling);
        assert_eq!(falling.stop, Stop::Event(0));
        assert!(
            (falling.t + PI / 3.0).abs() < 1e-9,
            "{method:?}: {}",
            falling.t
        );
        assert!(!falling.hits[0].rising);
        assert!(max_abs_diff(&falling.y, &oscillator_exact(falling.t)) < 1e-9);
        let rising = run(Direction::Rising);
        assert_eq!(rising.stop, Stop::EndTime);
        assert!(rising.hits.is_empty());
    }
}

#[test]
fn event_time_does_not_depend_on_the_step_sequence() {
    // Different tolerances give different steps; the event time agrees to the accuracy of the
    // looser run (DOP853 at 1e-6 is already ~1e-7 accurate here).
    let g = x_minus(0.5);
    let mut times = Vec::new();
    for tol in [1e-6, 1e-9, 1e-12] {
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &[ev(&g, Direction::Falling, true)],
            &options(Method::Dop853, tol),
            &mut ignore,
        )
        .unwrap();
        times.push(sol.t);
    }
    eprintln!(
        "DOP853 event times at tol 1e-6/1e-9/1e-12 minus π/3: {:?}",
        times.iter().map(|t| t - PI / 3.0).collect::<Vec<_>>()
    );
    assert!((times[0] - PI / 3.0).abs() < 1e-5);
    assert!((times[1] - PI / 3.0).abs() < 1e-8);
    assert!((times[2] - PI / 3.0).abs() < 1e-11);
}

#[test]
fn event_exactly_at_a_step_end_needs_no_snap() {
    // g = t − 0.5 with a first step of exactly 0.5: g is exactly 0 at the end of the first step,
    // which fires (a zero at the step end counts) without root finding or a snapping step.
    let g = |t: f64, _y: &[f64; 2]| t - 0.5;
    for (method, per_attempt, per_accept) in [
        (Method::Dp5, 6, 0),
        (Method::Dop853, 11, 1),
        (Method::Ark436, 5, 1),
    ] {
        // Loose tolerance, so that the 0.5 step is accepted by both methods.
        let opts = ode::Options {
            initial_step: Some(0.5),
            ..options(method, 1e-4)
        };
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            2.0,
            &[ev(&g, Direction::Rising, true)],
            &opts,
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::Event(0));
        assert_eq!(sol.t, 0.5);
        let s = sol.stats;
        assert_eq!((s.accepted_steps, s.rejected_steps), (1, 0));
        assert_eq!(
            s.evaluations,
            1 + per_attempt + per_accept,
            "{method:?}: no snapping step"
        );
        assert!(max_abs_diff(&sol.y, &oscillator_exact(0.5)) < 1e-4);
        // A time event elsewhere is located to round-off.
        let g = |t: f64, _y: &[f64; 2]| t - 1.2345;
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            2.0,
            &[ev(&g, Direction::Rising, true)],
            &opts,
            &mut ignore,
        )
        .unwrap();
        assert!(
            (sol.t - 1.2345).abs() <= 4.0 * f64::EPSILON,
            "{method:?}: {}",
            sol.t
        );
        assert!(
            sol.t >= 1.2345,
            "the reported time lies on the far side of the crossing"
        );
    }
}

#[test]
fn chained_phases_with_events() {
    // Phase 1 stops at x = 0.5 (falling); phase 2 starts there and stops at v = 0 (rising, t = π).
    // The state handed over is the snapped one, so phase 2 ends as accurately as one run would.
    let gx = x_minus(0.5);
    let gv = |_t: f64, y: &[f64; 2]| y[1];
    for method in METHODS {
        let opts = options(method, 1e-11);
        let p1 = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &[ev(&gx, Direction::Falling, true)],
            &opts,
            &mut ignore,
        )
        .unwrap();
        let opts2 = ode::Options {
            initial_step: Some(p1.next_step),
            ..opts.clone()
        };
        let p2 = integrate(
            &oscillator,
            p1.t,
            p1.y,
            10.0,
            &[ev(&gv, Direction::Rising, true)],
            &opts2,
            &mut ignore,
        )
        .unwrap();
        assert_eq!(p2.stop, Stop::Event(0));
        assert!((p2.t - PI).abs() < 1e-10, "{method:?}: {}", p2.t - PI);
        assert!(max_abs_diff(&p2.y, &[-1.0, 0.0]) < 1e-10);
    }
}
