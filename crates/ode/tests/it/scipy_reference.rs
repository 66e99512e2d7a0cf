//! One step of each pair, and its dense output, against values printed by SciPy 1.17.1
//! (`scipy.integrate.RK45` / `DOP853`, which implement the same tableaux and interpolants):
//! Van der Pol `x' = v, v' = (1 − x²)v − x`, `(x, v)(0) = (2, 0)`, one accepted step h = 0.5.
//!
//! ```python
//! f = lambda t, y: np.array([y[1], (1 - y[0]**2) * y[1] - y[0]])
//! s = RK45(f, 0.0, np.array([2.0, 0.0]), 0.5, first_step=0.5, rtol=0.5, atol=0.5); s.step()
//! s.y, s.dense_output()(0.15), s.dense_output()(0.35)
//! ```

use crate::common;

use common::*;
use ode::{DenseStep, Method, Options, integrate};

fn vdp(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = (1.0 - y[0] * y[0]) * y[1] - y[0];
}

fn one_step(method: Method) -> DenseStep<'static, 2> {
    let opts = Options {
        method,
        rtol: 0.5,
        atol: 0.5,
        initial_step: Some(0.5),
        max_step: 0.5,
        max_steps: 1,
    };
    let mut step = None;
    let sol = integrate(&vdp, 0.0, [2.0, 0.0], 0.5, &[], &opts, &mut |s| {
        step = Some(s.clone())
    })
    .unwrap();
    assert_eq!(sol.stats.accepted_steps, 1);
    step.unwrap()
}

fn check(method: Method, y1: [f64; 2], at_015: [f64; 2], at_035: [f64; 2]) {
    let s = one_step(method);
    let e = [
        max_abs_diff(&s.y_end(), &y1),
        max_abs_diff(&s.eval(0.15), &at_015),
        max_abs_diff(&s.eval(0.35), &at_035),
    ];
    eprintln!(
        "{method:?}: |ours − SciPy| step {:.1e}, dense {:.1e} {:.1e}",
        e[0], e[1], e[2]
    );
    // Same formulas, different summation order: agreement to a few ulps.
    for d in e {
        assert!(d < 1e-14, "{method:?}: {e:?}");
    }
}

#[test]
fn dp5_step_and_dense_output_match_scipy_rk45() {
    check(
        Method::Dp5,
        [1.8319629671374356, -0.5572960583847927],
        [1.9831849695442254, -0.24308099768516062],
        [1.9111463693304502, -0.4538303408888224],
    );
}

#[test]
fn dop853_step_and_dense_output_match_scipy_dop853() {
    check(
        Method::Dop853,
        [1.8377199588103836, -0.534524837758885],
        [1.9805427226731607, -0.24137353897349365],
        [1.9109399665960898, -0.4372373318530569],
    );
}
