//! The additive (IMEX) pair ARK4(3)6L[2]SA: its order with equal steps on a non-stiff problem
//! split in two coupled parts and on the explicit part alone, on a stiff Prothero–Robinson
//! problem with its stiff part implicit (against the closed form), adaptive steps over a stiff
//! decay that bounds the explicit pairs, and an event on its dense output.

use crate::common;

use common::*;
use ode::{
    Direction, Event, Method, Options, Quadrature, Stop, System, integrate, integrate_fixed,
};
use std::f64::consts::PI;

/// Prothero–Robinson, y' = λ (y − φ(t)) + φ'(t) with φ = cos, y(0) = 1: y = cos t exactly.
/// The whole right-hand side is the implicit part (as the gimbal actuator's rows of a rigid
/// body are: the command φ is a given function of the stage), solved in closed form.
struct ProtheroRobinson(f64);

impl System<1> for ProtheroRobinson {
    fn rhs(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
        dy[0] = self.0 * (y[0] - t.cos()) - t.sin();
    }
    fn imex_stage(
        &self,
        t: f64,
        z: &[f64; 1],
        hg: f64,
        y: &mut [f64; 1],
        f: &mut [f64; 1],
        f_implicit: &mut [f64; 1],
        _q: Option<&mut Quadrature>,
    ) {
        // Y = z + hγ (λ (Y − cos t) − sin t).
        let lambda = self.0;
        y[0] = (z[0] - hg * (lambda * t.cos() + t.sin())) / (1.0 - hg * lambda);
        f[0] = lambda * (y[0] - t.cos()) - t.sin();
        f_implicit[0] = f[0];
    }
}

/// u' = −v, v' = u + λ (v − sin t) from (1, 0): u = cos t, v = sin t. The v row is the
/// implicit part (it depends on u, which the stage keeps at z), u' the explicit one, so the
/// coupling conditions of the pair are exercised.
struct CoupledRotation(f64);

impl System<2> for CoupledRotation {
    fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = -y[1];
        dy[1] = y[0] + self.0 * (y[1] - t.sin());
    }
    fn imex_stage(
        &self,
        t: f64,
        z: &[f64; 2],
        hg: f64,
        y: &mut [f64; 2],
        f: &mut [f64; 2],
        f_implicit: &mut [f64; 2],
        _q: Option<&mut Quadrature>,
    ) {
        let lambda = self.0;
        y[0] = z[0];
        y[1] = (z[1] + hg * (z[0] - lambda * t.sin())) / (1.0 - hg * lambda);
        *f_implicit = [0.0, y[0] + lambda * (y[1] - t.sin())];
        *f = [-y[1], f_implicit[1]];
    }
}

fn observed_order(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn ark436_is_fourth_order_on_non_stiff_problems_split_or_not() {
    let coupled: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|&n| {
            let y = integrate_fixed(
                &CoupledRotation(-1.0),
                Method::Ark436,
                0.0,
                [1.0, 0.0],
                10.0,
                n,
            );
            max_abs_diff(&y, &[10f64.cos(), 10f64.sin()])
        })
        .collect();
    let y0 = kepler_periapsis(0.3);
    let explicit: Vec<f64> = [200, 400, 800]
        .iter()
        .map(|&n| {
            let y = integrate_fixed(&kepler, Method::Ark436, 0.0, y0, 2.0 * PI, n);
            max_abs_diff(&y, &y0)
        })
        .collect();
    for (label, errors) in [
        ("coupled split", coupled),
        ("Kepler e=0.3, explicit", explicit),
    ] {
        let p = observed_order(&errors);
        eprintln!("ARK4(3)6L {label}: errors {errors:?}, observed orders {p:.3?}");
        for pi in p {
            assert!((pi - 4.0).abs() < 0.25, "{label}: observed order {pi}");
        }
    }
}

#[test]
fn ark436_converges_on_a_stiff_prothero_robinson_problem() {
    // λ = −1e4 with h from 0.1 to 0.0125 (|hλ| from 1000 to 125): in this stiff regime the
    // stiffly accurate ESDIRK converges at its stage order 2 (the error ≈ C h²/|λ|, order
    // reduction: Hairer & Wanner, *Solving ODEs II*, Sec. IV.15), not at its classical order 4;
    // the explicit pairs are unstable at these steps.
    let system = ProtheroRobinson(-1e4);
    let errors: Vec<f64> = [100, 200, 400, 800]
        .iter()
        .map(|&n| {
            let y = integrate_fixed(&system, Method::Ark436, 0.0, [1.0], 10.0, n);
            (y[0] - 10f64.cos()).abs()
        })
        .collect();
    let p = observed_order(&errors);
    eprintln!("ARK4(3)6L Prothero–Robinson λ = −1e4: errors {errors:?}, observed orders {p:.3?}");
    for pi in &p {
        assert!((pi - 2.0).abs() < 0.25, "observed order {pi}");
    }
    // The 1/|λ| factor: far below the error of a step of the non-stiff problem.
    assert!(errors[0] < 1e-7, "{errors:?}");
}

#[test]
fn ark436_steps_over_a_stiff_decay_that_bounds_the_explicit_pairs() {
    let system = ProtheroRobinson(-1e4);
    let run = |method| {
        let options = Options {
            method,
            rtol: 1e-6,
            atol: 1e-6,
            max_steps: 1_000_000,
            ..Options::default()
        };
        integrate(&system, 0.0, [1.0], 10.0, &[], &options, &mut |_| {}).unwrap()
    };
    let (ark, dp5) = (run(Method::Ark436), run(Method::Dp5));
    let err = (ark.y[0] - 10f64.cos()).abs();
    eprintln!(
        "Prothero–Robinson λ = −1e4 to t = 10: ARK4(3)6L {:?}, error {err:.2e}; DOPRI5 {:?}",
        ark.stats, dp5.stats
    );
    assert!(err < 1e-6, "{err:e}");
    assert!(ark.stats.accepted_steps < 300, "{:?}", ark.stats);
    assert!(dp5.stats.accepted_steps > 20_000, "{:?}", dp5.stats);
}

#[test]
fn ark436_locates_an_event_on_its_dense_output() {
    // The coupled rotation's u = cos t falls through 0.5 at t = π/3.
    let half = |_t: f64, y: &[f64; 2]| y[0] - 0.5;
    let events = [Event {
        function: &half,
        direction: Direction::Falling,
        terminal: true,
    }];
    let options = Options {
        method: Method::Ark436,
        rtol: 1e-10,
        atol: 1e-10,
        ..Options::default()
    };
    let mut last_end = 0.0;
    let sol = integrate(
        &CoupledRotation(-1.0),
        0.0,
        [1.0, 0.0],
        10.0,
        &events,
        &options,
        &mut |s| {
            last_end = s.t_end();
        },
    )
    .unwrap();
    assert_eq!(sol.stop, Stop::Event(0));
    assert!((sol.t - PI / 3.0).abs() < 1e-8, "{}", sol.t - PI / 3.0);
    assert_eq!(last_end, sol.t);
    assert!((sol.y[0] - 0.5).abs() < 1e-8 && (sol.y[1] - (PI / 3.0).sin()).abs() < 1e-8);
}
