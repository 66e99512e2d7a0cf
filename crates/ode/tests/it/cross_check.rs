//! Cross-check against the `ode_solvers` crate (an independent implementation of Hairer's
//! DOPRI5 and DOP853): same problem, same tolerances, final states agree to tolerance level.

use crate::common;

use common::*;
use ode::{Method, integrate};
use ode_solvers::{Dop853, Dopri5, OutputType, SVector};

type V2 = SVector<f64, 2>;
type V4 = SVector<f64, 4>;

/// Lotka–Volterra `x' = 1.5x − xy, y' = −3y + xy`.
fn lotka(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = 1.5 * y[0] - y[0] * y[1];
    dy[1] = -3.0 * y[1] + y[0] * y[1];
}

struct Lotka;
impl ode_solvers::System<f64, V2> for Lotka {
    fn system(&self, t: f64, y: &V2, dy: &mut V2) {
        let mut out = [0.0; 2];
        lotka(t, &[y[0], y[1]], &mut out);
        dy.copy_from_slice(&out);
    }
}

/// Restricted three-body problem (Arenstorf orbit, Hairer–Nørsett–Wanner I, II.0).
const MU: f64 = 0.012277471;
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_4];
const ARENSTORF_PERIOD: f64 = 17.065_216_560_157_964;

fn arenstorf(_t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
    let mu1 = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
    let d2 = ((y[0] - mu1).powi(2) + y[1].powi(2)).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
    dy[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
}

struct Arenstorf;
impl ode_solvers::System<f64, V4> for Arenstorf {
    fn system(&self, t: f64, y: &V4, dy: &mut V4) {
        let mut out = [0.0; 4];
        arenstorf(t, &[y[0], y[1], y[2], y[3]], &mut out);
        dy.copy_from_slice(&out);
    }
}

fn theirs_lotka(method: Method, t_end: f64, tol: f64) -> [f64; 2] {
    let y0 = V2::new(10.0, 5.0);
    let y = match method {
        Method::Dp5 => {
            let mut s = Dopri5::new(Lotka, 0.0, t_end, t_end, y0, tol, tol);
            s.set_output(OutputType::Sparse);
            s.integrate().unwrap();
            *s.y_out().last().unwrap()
        }
        Method::Dop853 => {
            let mut s = Dop853::new(Lotka, 0.0, t_end, t_end, y0, tol, tol);
            s.set_output(OutputType::Sparse);
            s.integrate().unwrap();
            *s.y_out().last().unwrap()
        }
        Method::Ros34pw2 | Method::Ark436 => {
            unreachable!("ode_solvers has neither ROS34PW2 nor ARK4(3)6L")
        }
    };
    [y[0], y[1]]
}

fn theirs_arenstorf(method: Method, t_end: f64, tol: f64) -> [f64; 4] {
    let y0 = V4::from_column_slice(&ARENSTORF_Y0);
    let y = match method {
        Method::Dp5 => {
            let mut s = Dopri5::new(Arenstorf, 0.0, t_end, t_end, y0, tol, tol);
            s.set_output(OutputType::Sparse);
            s.integrate().unwrap();
            *s.y_out().last().unwrap()
        }
        Method::Dop853 => {
            let mut s = Dop853::new(Arenstorf, 0.0, t_end, t_end, y0, tol, tol);
            s.set_output(OutputType::Sparse);
            s.integrate().unwrap();
            *s.y_out().last().unwrap()
        }
        Method::Ros34pw2 | Method::Ark436 => {
            unreachable!("ode_solvers has neither ROS34PW2 nor ARK4(3)6L")
        }
    };
    [y[0], y[1], y[2], y[3]]
}

/// Runs both crates at `tol` and checks that they agree far inside the tolerance (both follow
/// Hairer's codes, with the same `hinit` and controller, so they take the same steps and differ
/// only by round-off, amplified by the problem's sensitivity), and that both are as accurate
/// as each other against a tight reference.
fn compare<const N: usize>(
    label: &str,
    method: Method,
    tol: f64,
    ours: [f64; N],
    theirs: [f64; N],
    reference: [f64; N],
    agree: f64,
) {
    let scale = norm(&reference);
    let diff = max_abs_diff(&ours, &theirs) / scale;
    let e_ours = max_abs_diff(&ours, &reference) / scale;
    let e_theirs = max_abs_diff(&theirs, &reference) / scale;
    eprintln!(
        "{method:?} {label} tol {tol:e}: |ours − ode_solvers|/|y| {diff:.3e}; errors vs reference: ours {e_ours:.3e}, ode_solvers {e_theirs:.3e}"
    );
    assert!(
        diff < agree,
        "{method:?} {label} tol {tol:e}: differ by {diff:e}"
    );
    assert!((e_ours - e_theirs).abs() <= 0.01 * e_theirs.max(e_ours) + agree);
}

#[test]
fn lotka_volterra_agrees_with_ode_solvers() {
    let t_end = 10.0;
    let y0 = [10.0, 5.0];
    let reference = integrate(
        &lotka,
        0.0,
        y0,
        t_end,
        &[],
        &options(Method::Dop853, 1e-14),
        &mut ignore,
    )
    .unwrap()
    .y;
    for method in METHODS {
        for tol in [1e-8, 1e-10] {
            let ours = integrate(
                &lotka,
                0.0,
                y0,
                t_end,
                &[],
                &options(method, tol),
                &mut ignore,
            )
            .unwrap()
            .y;
            let theirs = theirs_lotka(method, t_end, tol);
            // Measured differences: ≤ 2e-14.
            compare(
                "Lotka–Volterra [0, 10]",
                method,
                tol,
                ours,
                theirs,
                reference,
                1e-3 * tol,
            );
        }
    }
}

#[test]
fn arenstorf_agrees_with_ode_solvers() {
    // Over a quarter orbit the two agree to ≤ 2.5e-13 (measured); over the whole orbit, with its
    // close approach to the Moon, round-off differences grow to ≤ 2.4e-10 (measured), still far
    // below the global error of either run there (≥ 3.8e-7).
    for (label, t_end, agree) in [
        ("Arenstorf [0, T/4]", ARENSTORF_PERIOD / 4.0, 1e-2),
        ("Arenstorf [0, T]", ARENSTORF_PERIOD, 1e1),
    ] {
        let reference = integrate(
            &arenstorf,
            0.0,
            ARENSTORF_Y0,
            t_end,
            &[],
            &options(Method::Dop853, 1e-14),
            &mut ignore,
        )
        .unwrap()
        .y;
        if t_end == ARENSTORF_PERIOD {
            // The orbit is periodic: the tight reference returns to the start.
            let ret = max_abs_diff(&reference, &ARENSTORF_Y0);
            eprintln!("Arenstorf reference after one period: return error {ret:.3e}");
            assert!(ret < 1e-9, "{ret:e}");
        }
        for method in METHODS {
            for tol in [1e-8, 1e-10] {
                let ours = integrate(
                    &arenstorf,
                    0.0,
                    ARENSTORF_Y0,
                    t_end,
                    &[],
                    &options(method, tol),
                    &mut ignore,
                )
                .unwrap()
                .y;
                let theirs = theirs_arenstorf(method, t_end, tol);
                compare(label, method, tol, ours, theirs, reference, agree * tol);
            }
        }
    }
}
