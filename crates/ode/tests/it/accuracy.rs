//! Accuracy against analytic solutions: harmonic oscillator (endpoint and dense output), Kepler
//! orbit (return to start, invariants), backward integration, a linear problem.

use crate::common;

use common::*;
use ode::{DenseStep, Method, Stop, integrate};

#[test]
fn oscillator_endpoint_both_methods() {
    for method in METHODS {
        let sol = integrate(
            &oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &[],
            &options(method, 1e-12),
            &mut ignore,
        )
        .unwrap();
        assert_eq!(sol.stop, Stop::EndTime);
        assert_eq!(sol.t, 10.0, "last step must land exactly on t_end");
        let err = max_abs_diff(&sol.y, &oscillator_exact(10.0));
        eprintln!(
            "{method:?}: oscillator error at t = 10: {err:.3e}, {:?}",
            sol.stats
        );
        assert!(err < 1e-9, "{method:?}: {err:e}");
    }
}

/// Collects every accepted step and checks the dense output at interior points.
fn dense_error(method: Method, tol: f64) -> f64 {
    let mut steps: Vec<DenseStep<2>> = Vec::new();
    let sol = integrate(
        &oscillator,
        0.0,
        [1.0, 0.0],
        10.0,
        &[],
        &options(method, tol),
        &mut |s| steps.push(s.clone()),
    )
    .unwrap();
    assert_eq!(steps.len() as u64, sol.stats.accepted_steps);
    // Consecutive steps tile [0, 10]; the ends are the stored states.
    assert_eq!(steps[0].t_start(), 0.0);
    assert_eq!(steps.last().unwrap().t_end(), 10.0);
    for w in steps.windows(2) {
        assert_eq!(w[0].t_end(), w[1].t_start());
        assert_eq!(w[0].y_end(), w[1].y_start());
    }
    let mut worst: f64 = 0.0;
    for s in &steps {
        assert_eq!(s.eval(s.t_start()), s.y_start());
        assert_eq!(s.eval(s.t_end()), s.y_end());
        for j in 1..20 {
            let t = s.t_start() + (s.t_end() - s.t_start()) * j as f64 / 20.0;
            worst = worst.max(max_abs_diff(&s.eval(t), &oscillator_exact(t)));
        }
    }
    worst
}

#[test]
fn dense_output_matches_analytic_solution() {
    // At rtol = atol = 1e-12 the global error over [0, 10] is ~1e-11; the interpolant must add
    // no more than the same order (DOPRI5's 4th-order contd5 is looser than its 5th-order steps).
    let dp5 = dense_error(Method::Dp5, 1e-12);
    let dop = dense_error(Method::Dop853, 1e-12);
    eprintln!("dense output max error: DP5 {dp5:.3e}, DOP853 {dop:.3e}");
    assert!(dp5 < 1e-9, "DP5 dense error {dp5:e}");
    // A wrong DOP853 interpolant (e.g. mis-indexed extra stages) gives ~5e-7 here.
    assert!(dop < 1e-10, "DOP853 dense error {dop:e}");
    // At a loose tolerance the steps are long; the 7th-order interpolant still follows the solution.
    let dop_loose = dense_error(Method::Dop853, 1e-6);
    eprintln!("DOP853 dense output at tol 1e-6: {dop_loose:.3e}");
    assert!(dop_loose < 1e-5, "{dop_loose:e}");
}

#[test]
fn kepler_orbit_returns_to_start_and_conserves_invariants() {
    let e = 0.5;
    let y0 = kepler_periapsis(e);
    let period = 2.0 * std::f64::consts::PI;
    for method in METHODS {
        let mut drift_e: f64 = 0.0;
        let mut drift_h: f64 = 0.0;
        let (e0, h0) = (kepler_energy(&y0), kepler_momentum(&y0));
        let sol = integrate(
            &kepler,
            0.0,
            y0,
            period,
            &[],
            &options(method, 1e-12),
            &mut |s| {
                let y = s.y_end();
                drift_e = drift_e.max(((kepler_energy(&y) - e0) / e0).abs());
                drift_h = drift_h.max(((kepler_momentum(&y) - h0) / h0).abs());
            },
        )
        .unwrap();
        let pos_err = ((sol.y[0] - y0[0]).powi(2) + (sol.y[1] - y0[1]).powi(2)).sqrt() / (1.0 - e);
        eprintln!(
            "{method:?}: Kepler e=0.5 one period: position rel. error {pos_err:.3e}, energy drift \
             {drift_e:.3e}, momentum drift {drift_h:.3e}, {:?}",
            sol.stats
        );
        assert!(pos_err < 1e-9, "{method:?}: {pos_err:e}");
        assert!(drift_e < 1e-10, "{method:?}: energy {drift_e:e}");
        assert!(drift_h < 1e-10, "{method:?}: momentum {drift_h:e}");
    }
}

#[test]
fn forward_then_backward_returns_to_start() {
    let y0 = kepler_periapsis(0.5);
    for method in METHODS {
        let opts = options(method, 1e-13);
        let fwd = integrate(&kepler, 0.0, y0, 5.0, &[], &opts, &mut ignore).unwrap();
        let mut t_prev = 5.0;
        let back = integrate(&kepler, 5.0, fwd.y, 0.0, &[], &opts, &mut |s| {
            // Backward steps run from later to earlier times.
            assert!(s.t_end() < s.t_start());
            assert_eq!(s.t_start(), t_prev);
            t_prev = s.t_end();
        })
        .unwrap();
        assert_eq!(back.t, 0.0);
        let rel = max_abs_diff(&back.y, &y0) / norm(&y0);
        eprintln!("{method:?}: forward/backward round trip rel. error {rel:.3e}");
        assert!(rel < 1e-9, "{method:?}: {rel:e}");
        // Backward against the analytic oscillator as well.
        let sol = integrate(&oscillator, 0.0, [1.0, 0.0], -7.0, &[], &opts, &mut ignore).unwrap();
        let err = max_abs_diff(&sol.y, &oscillator_exact(-7.0));
        assert!(err < 1e-10, "{method:?}: backward oscillator {err:e}");
    }
}

#[test]
fn zero_length_interval_takes_no_step() {
    let mut calls = 0;
    let sol = integrate(
        &oscillator,
        2.0,
        [1.0, 0.5],
        2.0,
        &[],
        &options(Method::Dp5, 1e-8),
        &mut |_| calls += 1,
    )
    .unwrap();
    assert_eq!(calls, 0);
    assert_eq!(sol.t, 2.0);
    assert_eq!(sol.y, [1.0, 0.5]);
    assert_eq!(sol.stats, ode::Stats::default());
}

#[test]
fn max_step_is_respected() {
    for method in METHODS {
        let opts = ode::Options {
            max_step: 0.25,
            ..options(method, 1e-6)
        };
        let mut longest: f64 = 0.0;
        let sol = integrate(&oscillator, 0.0, [1.0, 0.0], 3.0, &[], &opts, &mut |s| {
            assert!(s.h().abs() <= 0.25, "{method:?}: step {}", s.h());
            longest = longest.max((s.t_end() - s.t_start()).abs())
        })
        .unwrap();
        // The time differences carry the rounding of t + h.
        assert!(longest <= 0.25 * (1.0 + 1e-14), "{method:?}: {longest}");
        assert!(sol.stats.accepted_steps >= 12);
        assert!(sol.next_step <= 0.25);
    }
}

#[test]
fn chained_calls_continue_with_the_proposed_step() {
    // Integrating [0, 10] in two calls, the second starting with `next_step`, gives the same
    // accuracy as one call.
    for method in METHODS {
        let opts = options(method, 1e-11);
        let a = integrate(&oscillator, 0.0, [1.0, 0.0], 4.0, &[], &opts, &mut ignore).unwrap();
        assert!(a.next_step > 0.0 && a.next_step.is_finite());
        let opts2 = ode::Options {
            initial_step: Some(a.next_step),
            ..opts.clone()
        };
        let b = integrate(&oscillator, a.t, a.y, 10.0, &[], &opts2, &mut ignore).unwrap();
        // No hinit in the second call: 1 evaluation for f(t0) plus the steps.
        assert_eq!(
            b.stats.rejected_steps, 0,
            "{method:?}: the proposed step should be accepted"
        );
        let err = max_abs_diff(&b.y, &oscillator_exact(10.0));
        assert!(err < 1e-9, "{method:?}: {err:e}");
    }
}

#[test]
fn interpolants_built_late_are_those_built_at_once() {
    // A step's interpolant is built on first use from the step's own stages, even when the
    // observer keeps the step and reads it only after the integration (the integrator reuses
    // the stage block of a step nobody kept): the same numbers, bit for bit.
    for method in [
        Method::Dp5,
        Method::Dop853,
        Method::Ros34pw2,
        Method::Ark436,
    ] {
        let opts = options(method, 1e-8);
        let mid = |s: &DenseStep<4>| 0.5 * (s.t_start() + s.t_end());
        let mut at_once = Vec::new();
        integrate(
            &kepler,
            0.0,
            kepler_periapsis(0.5),
            6.0,
            &[],
            &opts,
            &mut |s| {
                at_once.push(s.eval(mid(s)));
            },
        )
        .unwrap();
        let mut kept = Vec::new();
        let mut count = 0;
        integrate(
            &kepler,
            0.0,
            kepler_periapsis(0.5),
            6.0,
            &[],
            &opts,
            &mut |s| {
                // Every other step kept, so that the others' blocks are reused.
                if count % 2 == 0 {
                    kept.push(s.clone());
                }
                count += 1;
            },
        )
        .unwrap();
        assert!(kept.len() > 5, "{method:?}");
        for (i, s) in kept.iter().enumerate() {
            assert!(!s.is_interpolated());
            assert_eq!(s.eval(mid(s)), at_once[2 * i], "{method:?}: step {}", 2 * i);
        }
    }
}
