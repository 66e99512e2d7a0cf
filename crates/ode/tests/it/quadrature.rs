//! Quadrature components (`System::rhs_quadrature`): integrals along the solution by the step's
//! own weights, checked against closed forms, and shown not to touch the steps or the state.

use crate::common;

use common::*;
use ode::{
    DenseStep, Direction, Event, Method, Options, QUADRATURES, Quadrature, Stop, System, integrate,
};

/// The oscillator `[cos t, −sin t]` with the integrands `x²`, `1`, `t` and `x v`:
/// `∫₀ᵀ cos² = T/2 + sin 2T / 4`, `T`, `T²/2`, `∫₀ᵀ −cos t sin t = −sin² T / 2`.
struct Oscillator {
    quadrature: bool,
}

impl System<2> for Oscillator {
    fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        oscillator(t, y, dy);
    }
    fn has_quadrature(&self) -> bool {
        self.quadrature
    }
    fn rhs_quadrature(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2], q: &mut Quadrature) {
        oscillator(t, y, dy);
        *q = [y[0] * y[0], 1.0, t, y[0] * y[1]];
    }
}

fn oscillator_integrals(t: f64) -> Quadrature {
    [
        t / 2.0 + (2.0 * t).sin() / 4.0,
        t,
        t * t / 2.0,
        -t.sin().powi(2) / 2.0,
    ]
}

/// The sum of the steps' quadratures, and every step's end integrands against `q(t_end, y_end)`.
fn integrate_quadrature<'s, S: System<2>>(
    system: &'s S,
    t_end: f64,
    events: &[Event<'_, 2>],
    options: &Options,
    q_of: impl Fn(f64, &[f64; 2]) -> Quadrature,
) -> (ode::Solution<2>, Quadrature, Vec<DenseStep<'s, 2>>) {
    let mut sum = [0.0; QUADRATURES];
    let mut steps = Vec::new();
    let sol = integrate(system, 0.0, [1.0, 0.0], t_end, events, options, &mut |s| {
        for (a, b) in sum.iter_mut().zip(s.quadrature()) {
            *a += b;
        }
        steps.push(s.clone());
    })
    .unwrap();
    for s in &steps {
        assert_eq!(
            *s.quadrature_end(),
            q_of(s.t_end(), &s.y_end()),
            "the end integrands are q(t_end, y_end)"
        );
    }
    (sol, sum, steps)
}

const ALL_METHODS: [(Method, f64, f64); 4] = [
    // (method, rtol = atol, allowed error of the integrals)
    (Method::Dp5, 1e-10, 1e-8),
    (Method::Dop853, 1e-10, 1e-9),
    (Method::Ros34pw2, 1e-7, 5e-5),
    (Method::Ark436, 1e-8, 1e-5),
];

#[test]
fn oscillator_integrals_match_the_closed_forms() {
    let q_of = |t: f64, y: &[f64; 2]| [y[0] * y[0], 1.0, t, y[0] * y[1]];
    for (method, tol, allowed) in ALL_METHODS {
        let system = Oscillator { quadrature: true };
        let t_end = 10.0;
        let (_, got, _) = integrate_quadrature(&system, t_end, &[], &options(method, tol), q_of);
        let want = oscillator_integrals(t_end);
        let err = max_abs_diff(&got, &want);
        eprintln!("{method:?}: quadrature error {err:.3e}");
        assert!(err < allowed, "{method:?}: {got:?} against {want:?}");
        // A constant and a linear integrand are integrated exactly by any consistent weights.
        assert!((got[1] - want[1]).abs() < 1e-12 && (got[2] - want[2]).abs() < 1e-10);
    }
}

#[test]
fn quadrature_leaves_the_steps_and_the_state_bit_for_bit() {
    let q_of = |t: f64, y: &[f64; 2]| [y[0] * y[0], 1.0, t, y[0] * y[1]];
    let half = |_t: f64, y: &[f64; 2]| y[0] - 0.5;
    for (method, tol, allowed) in ALL_METHODS {
        let events = [Event {
            function: &half,
            direction: Direction::Falling,
            terminal: true,
        }];
        let opts = options(method, tol);
        let with =
            integrate_quadrature(&Oscillator { quadrature: true }, 10.0, &events, &opts, q_of);
        let without = integrate_quadrature(
            &Oscillator { quadrature: false },
            10.0,
            &events,
            &opts,
            |_, _| [0.0; QUADRATURES],
        );
        assert_eq!(with.0.stop, Stop::Event(0));
        assert_eq!(
            (with.0.t, with.0.y, with.0.stats),
            (without.0.t, without.0.y, without.0.stats)
        );
        assert_eq!(with.2.len(), without.2.len());
        for (a, b) in with.2.iter().zip(&without.2) {
            assert_eq!((a.t_end(), a.y_end()), (b.t_end(), b.y_end()));
            assert_eq!(
                a.eval(0.5 * (a.t_start() + a.t_end())),
                b.eval(0.5 * (b.t_start() + b.t_end()))
            );
        }
        assert_eq!(without.1, [0.0; QUADRATURES], "no integrands, no integrals");
        // The snapped last step ends the integrals at the event, t = π/3.
        let want = oscillator_integrals(std::f64::consts::FRAC_PI_3);
        let err = max_abs_diff(&with.1, &want);
        assert!(err < allowed, "{method:?}: {:?} against {want:?}", with.1);
    }
}

/// The Kepler orbit (μ = 1, a = 1, e = 0.6, period 2π) with `1/r²` and `r`: over one period
/// `∫ dt/r² = 2π / h` (the angle swept, dθ/dt = h/r²) and `∫ r dt = 2π a (1 + e²/2)` (the
/// time mean of r).
struct Kepler;

impl System<4> for Kepler {
    fn rhs(&self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
        kepler(t, y, dy);
    }
    fn has_quadrature(&self) -> bool {
        true
    }
    fn rhs_quadrature(&self, t: f64, y: &[f64; 4], dy: &mut [f64; 4], q: &mut Quadrature) {
        kepler(t, y, dy);
        let r2 = y[0] * y[0] + y[1] * y[1];
        q[0] = 1.0 / r2;
        q[1] = r2.sqrt();
    }
}

#[test]
fn kepler_angle_and_mean_radius_over_a_period() {
    let e: f64 = 0.6;
    let y0 = kepler_periapsis(e);
    let h = kepler_momentum(&y0);
    let period = 2.0 * std::f64::consts::PI;
    for (method, tol, allowed) in [
        (Method::Dp5, 1e-11, 1e-8),
        (Method::Dop853, 1e-11, 1e-9),
        (Method::Ros34pw2, 1e-8, 1e-4),
        (Method::Ark436, 1e-9, 1e-5),
    ] {
        let mut sum = [0.0; QUADRATURES];
        let sol = integrate(
            &Kepler,
            0.0,
            y0,
            period,
            &[],
            &options(method, tol),
            &mut |s| {
                for (a, b) in sum.iter_mut().zip(s.quadrature()) {
                    *a += b;
                }
            },
        )
        .unwrap();
        let angle_err = (sum[0] - period / h).abs() * h; // in radians
        let mean_err = (sum[1] - period * (1.0 + e * e / 2.0)).abs();
        eprintln!(
            "{method:?}: angle error {angle_err:.3e} rad, ∫r error {mean_err:.3e}, {:?}",
            sol.stats
        );
        assert!(
            angle_err < allowed && mean_err < allowed,
            "{method:?}: {sum:?}"
        );
        assert_eq!((sum[2], sum[3]), (0.0, 0.0), "unused integrands stay zero");
    }
}
