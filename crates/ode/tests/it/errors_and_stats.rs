//! Option validation, failure modes (non-finite derivatives, too many steps, step-size
//! underflow) and the exact evaluation-count identities.

use crate::common;

use common::*;
use ode::{Direction, Error, Event, Method, Options, Stop, integrate};

fn name_of(err: Error) -> &'static str {
    match err {
        Error::InvalidOption { name, .. } => name,
        other => panic!("expected InvalidOption, got {other:?}"),
    }
}

#[test]
fn invalid_options_are_rejected_by_name() {
    let good = Options::default();
    assert_eq!(good.validate(), Ok(()));
    assert_eq!(
        Options {
            max_step: f64::INFINITY,
            initial_step: Some(0.1),
            ..good.clone()
        }
        .validate(),
        Ok(())
    );
    let cases: Vec<(Options, &str)> = vec![
        (
            Options {
                rtol: 0.0,
                ..good.clone()
            },
            "rtol",
        ),
        (
            Options {
                rtol: 1.0,
                ..good.clone()
            },
            "rtol",
        ),
        (
            Options {
                rtol: -1e-6,
                ..good.clone()
            },
            "rtol",
        ),
        (
            Options {
                rtol: f64::NAN,
                ..good.clone()
            },
            "rtol",
        ),
        (
            Options {
                atol: 0.0,
                ..good.clone()
            },
            "atol",
        ),
        (
            Options {
                atol: f64::INFINITY,
                ..good.clone()
            },
            "atol",
        ),
        (
            Options {
                atol: f64::NAN,
                ..good.clone()
            },
            "atol",
        ),
        (
            Options {
                max_step: 0.0,
                ..good.clone()
            },
            "max_step",
        ),
        (
            Options {
                max_step: -1.0,
                ..good.clone()
            },
            "max_step",
        ),
        (
            Options {
                max_step: f64::NAN,
                ..good.clone()
            },
            "max_step",
        ),
        (
            Options {
                initial_step: Some(0.0),
                ..good.clone()
            },
            "initial_step",
        ),
        (
            Options {
                initial_step: Some(-0.1),
                ..good.clone()
            },
            "initial_step",
        ),
        (
            Options {
                initial_step: Some(f64::INFINITY),
                ..good.clone()
            },
            "initial_step",
        ),
        (
            Options {
                initial_step: Some(f64::NAN),
                ..good.clone()
            },
            "initial_step",
        ),
        (
            Options {
                max_steps: 0,
                ..good.clone()
            },
            "max_steps",
        ),
    ];
    for (opts, want) in cases {
        assert_eq!(name_of(opts.validate().unwrap_err()), want, "{opts:?}");
        // integrate validates first, before calling the system.
        let r = integrate(
            &|_t: f64, _y: &[f64; 1], _d: &mut [f64; 1]| panic!("called"),
            0.0,
            [1.0],
            1.0,
            &[],
            &opts,
            &mut ignore,
        );
        assert_eq!(name_of(r.unwrap_err()), want);
    }
    let message = Options {
        atol: -1.0,
        ..good.clone()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(message.contains("`atol`"), "{message}");
}

#[test]
fn non_finite_times_and_states_are_rejected_by_name() {
    let opts = Options::default();
    let run = |t0: f64, y0: [f64; 2], t_end: f64| {
        integrate(&oscillator, t0, y0, t_end, &[], &opts, &mut ignore)
    };
    assert_eq!(name_of(run(f64::NAN, [1.0, 0.0], 1.0).unwrap_err()), "t0");
    assert_eq!(
        name_of(run(0.0, [1.0, 0.0], f64::INFINITY).unwrap_err()),
        "t_end"
    );
    assert_eq!(name_of(run(0.0, [1.0, f64::NAN], 1.0).unwrap_err()), "y0");
}

#[test]
fn nan_derivative_gives_non_finite_error() {
    // f is NaN from t = 1 on: the integration cannot get past 1.
    let sys =
        |t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = if t >= 1.0 { f64::NAN } else { 1.0 };
    for method in METHODS {
        let err = integrate(
            &sys,
            0.0,
            [0.0],
            3.0,
            &[],
            &options(method, 1e-8),
            &mut ignore,
        )
        .unwrap_err();
        match err {
            Error::NonFinite { t } => assert!(t <= 1.0 && t > 1.0 - 1e-10, "{method:?}: t = {t}"),
            other => panic!("{method:?}: {other:?}"),
        }
    }
    // NaN at the very start.
    let nan = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
    let err = integrate(&nan, 0.5, [0.0], 3.0, &[], &Options::default(), &mut ignore).unwrap_err();
    assert_eq!(err, Error::NonFinite { t: 0.5 });
    // State-dependent NaN (a square root of a negative number), hit as the solution gets there.
    let sqrt = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -(y[0]).sqrt() - 1.0;
    let err = integrate(
        &sqrt,
        0.0,
        [1.0],
        5.0,
        &[],
        &Options::default(),
        &mut ignore,
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::NonFinite { t } if t > 0.5 && t < 1.0),
        "{err:?}"
    );
}

#[test]
fn non_finite_trial_step_is_retried_with_a_smaller_step() {
    // The exact solution sin(20t) stays in [−1, 1], where f is finite; an oversized first step
    // leaves that region (f = NaN there), is rejected and shrunk, and the run succeeds.
    let nans = std::cell::Cell::new(0u32);
    let sys = |t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if y[0].abs() > 1.05 {
            nans.set(nans.get() + 1);
            f64::NAN
        } else {
            20.0 * (20.0 * t).cos()
        }
    };
    for method in METHODS {
        nans.set(0);
        let opts = Options {
            initial_step: Some(3.0),
            ..options(method, 1e-10)
        };
        let sol = integrate(&sys, 0.0, [0.0], 3.0, &[], &opts, &mut ignore).unwrap();
        assert!(
            nans.get() > 0,
            "{method:?}: the test needs a NaN trial step"
        );
        assert!(sol.stats.rejected_steps >= 1, "{method:?}: {:?}", sol.stats);
        assert!(
            (sol.y[0] - 60f64.sin()).abs() < 1e-8,
            "{method:?}: {}",
            sol.y[0]
        );
    }
}

#[test]
fn too_many_steps() {
    for method in METHODS {
        let opts = Options {
            max_steps: 5,
            ..options(method, 1e-10)
        };
        match integrate(&oscillator, 0.0, [1.0, 0.0], 100.0, &[], &opts, &mut ignore).unwrap_err() {
            Error::TooManySteps { t, max_steps } => {
                assert_eq!(max_steps, 5);
                assert!(t > 0.0 && t < 100.0);
            }
            other => panic!("{other:?}"),
        }
        // Exactly enough steps is fine: a one-step run with max_steps = 1.
        let opts = Options {
            max_steps: 1,
            initial_step: Some(0.01),
            ..options(method, 1e-6)
        };
        let sol = integrate(&oscillator, 0.0, [1.0, 0.0], 0.01, &[], &opts, &mut ignore).unwrap();
        assert_eq!(sol.stats.accepted_steps, 1);
    }
}

#[test]
fn blow_up_gives_step_size_too_small() {
    // y' = y², y(0) = 1 has y = 1/(1 − t): the steps shrink towards t = 1 until they are too small.
    let sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0] * y[0];
    for method in METHODS {
        let err = integrate(
            &sys,
            0.0,
            [1.0],
            2.0,
            &[],
            &options(method, 1e-8),
            &mut ignore,
        )
        .unwrap_err();
        match err {
            Error::StepSizeTooSmall { t } => assert!((t - 1.0).abs() < 1e-6, "{method:?}: {t}"),
            other => panic!("{method:?}: {other:?}"),
        }
    }
}

#[test]
fn evaluation_count_identities() {
    // Kepler e = 0.9 makes the controller reject steps, so both terms of the identity matter.
    let y0 = kepler_periapsis(0.9);
    let t_end = 2.0 * std::f64::consts::PI;
    // (method, per attempt, per accepted step, the dense-output stages of an interpolated step,
    // a tolerance at which the controller rejects some steps)
    for (method, per_attempt, per_accept, per_interpolant, tol) in [
        (Method::Dp5, 6, 0, 0, 1e-9),
        (Method::Dop853, 11, 1, 3, 1e-9),
        (Method::Ark436, 5, 1, 0, 1e-6),
    ] {
        // With hinit: 1 (f(t0)) + 1 (hinit's Euler probe).
        let s = integrate(
            &kepler,
            0.0,
            y0,
            t_end,
            &[],
            &options(method, tol),
            &mut ignore,
        )
        .unwrap()
        .stats;
        eprintln!("{method:?}: {s:?}");
        assert!(s.rejected_steps > 0, "{method:?}: want some rejections");
        assert_eq!(
            s.evaluations,
            per_attempt * (s.accepted_steps + s.rejected_steps) + per_accept * s.accepted_steps + 2
        );
        // Given initial step: no hinit.
        let opts = Options {
            initial_step: Some(1e-3),
            ..options(method, tol)
        };
        let s = integrate(&kepler, 0.0, y0, t_end, &[], &opts, &mut ignore)
            .unwrap()
            .stats;
        assert_eq!(
            s.evaluations,
            per_attempt * (s.accepted_steps + s.rejected_steps) + per_accept * s.accepted_steps + 1
        );
        // A terminal event inside a step adds the interpolant of the step it is located in
        // (DOP853's dense-output stages) and one snapping step (its stages and, for DOP853, its
        // FSAL-like stage).
        let g = |_t: f64, y: &[f64; 4]| y[1] + 0.3;
        let events = [Event {
            function: &g,
            direction: Direction::Falling,
            terminal: true,
        }];
        let sol = integrate(
            &kepler,
            0.0,
            y0,
            t_end,
            &events,
            &options(method, tol),
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::Event(0));
        let s = sol.stats;
        assert_eq!(
            s.evaluations,
            per_attempt * (s.accepted_steps + s.rejected_steps)
                + per_accept * s.accepted_steps
                + 2
                + per_interpolant
                + per_attempt
                + per_accept
        );
        // The observer reading every step's interior builds every interpolant itself: the
        // integrator counts none of those stages.
        let mut interpolated = 0;
        let s = integrate(
            &kepler,
            0.0,
            y0,
            t_end,
            &[],
            &options(method, tol),
            &mut |step| {
                let mid = step.eval(0.5 * (step.t_start() + step.t_end()));
                assert!(mid.iter().all(|v| v.is_finite()));
                interpolated += u64::from(step.is_interpolated());
            },
        )
        .unwrap()
        .stats;
        assert_eq!(interpolated, s.accepted_steps);
        assert_eq!(
            s.evaluations,
            per_attempt * (s.accepted_steps + s.rejected_steps) + per_accept * s.accepted_steps + 2
        );
    }
}

#[test]
fn stats_add_assign() {
    let mut a = ode::Stats {
        evaluations: 10,
        accepted_steps: 2,
        rejected_steps: 1,
    };
    a += ode::Stats {
        evaluations: 5,
        accepted_steps: 1,
        rejected_steps: 0,
    };
    assert_eq!(
        a,
        ode::Stats {
            evaluations: 15,
            accepted_steps: 3,
            rejected_steps: 1
        }
    );
}
