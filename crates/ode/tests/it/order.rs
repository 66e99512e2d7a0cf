//! Convergence orders: fixed steps (the order of each pair) and the adaptive driver's
//! work–precision slope.

use crate::common;

use common::*;
use ode::{Method, integrate, integrate_fixed};
use std::f64::consts::PI;

/// Observed orders `log2(e(n) / e(2n))` for step counts `n, 2n, 4n, …`.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn check_orders(label: &str, method: Method, steps: &[usize], error: impl Fn(usize) -> f64) {
    let errors: Vec<f64> = steps.iter().map(|&n| error(n)).collect();
    let p = orders(&errors);
    let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
    eprintln!("{method:?} {label}: steps {steps:?}, errors {shown:?}, observed orders {p:.3?}");
    let want = f64::from(method.order());
    for pi in p {
        assert!(
            (pi - want).abs() < 0.5,
            "{method:?} {label}: observed order {pi}, expected {want}"
        );
    }
}

#[test]
fn fixed_step_order_on_the_oscillator() {
    // Linear, so only the order conditions of the stability polynomial are probed; the errors
    // stay well above round-off (≥ 1e-13) for these step counts.
    let error = |method| {
        move |n| {
            let y = integrate_fixed(&oscillator, method, 0.0, [1.0, 0.0], 10.0, n);
            max_abs_diff(&y, &oscillator_exact(10.0))
        }
    };
    check_orders(
        "oscillator [0, 10]",
        Method::Dp5,
        &[20, 40, 80, 160],
        error(Method::Dp5),
    );
    check_orders(
        "oscillator [0, 10]",
        Method::Dop853,
        &[10, 20, 40, 80],
        error(Method::Dop853),
    );
}

#[test]
fn fixed_step_order_on_the_kepler_problem() {
    // Nonlinear (all elementary differentials matter). Kepler e = 0.3 over one period with equal
    // steps; the exact end state is the start. DOP853 approaches 8 from below with this few steps
    // (measured 7.60 for 48 → 96), so it starts at 64 steps; 192 steps reach ~3e-14 (round-off
    // floor ~1e-14 beyond).
    let y0 = kepler_periapsis(0.3);
    let error = |method| {
        move |n| max_abs_diff(&integrate_fixed(&kepler, method, 0.0, y0, 2.0 * PI, n), &y0)
    };
    check_orders(
        "Kepler e=0.3",
        Method::Dp5,
        &[200, 400, 800, 1600],
        error(Method::Dp5),
    );
    check_orders(
        "Kepler e=0.3",
        Method::Dop853,
        &[64, 128],
        error(Method::Dop853),
    );
    check_orders(
        "Kepler e=0.3",
        Method::Dop853,
        &[96, 192],
        error(Method::Dop853),
    );
}

#[test]
fn fixed_step_edge_cases() {
    let sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0];
    assert_eq!(
        integrate_fixed(&sys, Method::Dp5, 0.0, [1.0], 0.1, 0),
        [1.0]
    );
    assert_eq!(
        integrate_fixed(&sys, Method::Dop853, 0.3, [2.0], 0.3, 5),
        [2.0]
    );
    // One step of y' = y over h = 0.1: DP5's local error is ~h⁶/6!·|1 − 6!·Σb·…| ≈ 2.6e-10;
    // DOP853's (~h⁹/9!) is below round-off.
    let e = 0.1f64.exp();
    let dp5 = (integrate_fixed(&sys, Method::Dp5, 0.0, [1.0], 0.1, 1)[0] - e).abs();
    let dop = (integrate_fixed(&sys, Method::Dop853, 0.0, [1.0], 0.1, 1)[0] - e).abs();
    assert!(dp5 > 1e-11 && dp5 < 1e-9, "{dp5:e}");
    assert!(dop < 1e-15, "{dop:e}");
    // Backwards with fixed steps.
    let back = integrate_fixed(&sys, Method::Dop853, 0.0, [1.0], -1.0, 20)[0];
    assert!((back - (-1f64).exp()).abs() < 1e-13);
}

/// Least-squares slope of log(error) against log(evaluations) over rtol = atol = 1e-6 … 1e-11
/// (half-decade steps).
fn work_precision_slope(method: Method) -> f64 {
    let y0 = kepler_periapsis(0.5);
    let mut pts = Vec::new();
    for i in 0..11 {
        let tol = 10f64.powf(-6.0 - 0.5 * f64::from(i));
        let sol = integrate(
            &kepler,
            0.0,
            y0,
            2.0 * PI,
            &[],
            &options(method, tol),
            &mut ignore,
        )
        .unwrap();
        let err = max_abs_diff(&sol.y, &y0);
        pts.push(((sol.stats.evaluations as f64).ln(), err.ln()));
    }
    // The error does go down with the tolerance, by about the factor asked for.
    let span = (pts[0].1 - pts[10].1) / 10f64.ln();
    assert!(
        span > 3.5 && span < 6.5,
        "{method:?}: error fell by 10^{span:.2} over 5 decades"
    );
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn adaptive_work_precision_slope() {
    // Measured on Kepler e = 0.5 (this test): DP5 −5.92, DOP853 −7.65. On other problems the
    // DP5 slope was −5.0 … −5.9 and the DOP853 slope −6.7 … −10.0 (oscillator −9.1, Kepler
    // e = 0.3 −6.7, e = 0.1 over 3 periods −10.0): the global error of an adaptive run is only
    // roughly proportional to the tolerance (error contributions partly cancel, differently at each
    // tolerance), and with DOP853's few, long steps this noise moves the fitted slope by ±1.5.
    // The bands allow that spread around the nominal −5 and −8 and still separate the two orders.
    let dp5 = work_precision_slope(Method::Dp5);
    let dop = work_precision_slope(Method::Dop853);
    eprintln!(
        "work-precision slopes (Kepler e=0.5, tol 1e-6..1e-11): DP5 {dp5:.3}, DOP853 {dop:.3}"
    );
    assert!((-6.5..=-4.0).contains(&dp5), "DP5 slope {dp5}");
    assert!((-9.5..=-6.5).contains(&dop), "DOP853 slope {dop}");
}
