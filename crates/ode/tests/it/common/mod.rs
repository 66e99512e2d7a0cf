//! Shared test problems with known solutions.
#![allow(dead_code)]

use ode::{Method, Options};

pub const METHODS: [Method; 2] = [Method::Dp5, Method::Dop853];

/// `x'' = −x` as `[x, v]`; with `x(0) = 1, v(0) = 0` the solution is `[cos t, −sin t]`.
pub fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

pub fn oscillator_exact(t: f64) -> [f64; 2] {
    [t.cos(), -t.sin()]
}

/// Kepler two-body problem, μ = 1, state `[x, y, vx, vy]`.
pub fn kepler(_t: f64, s: &[f64; 4], ds: &mut [f64; 4]) {
    let r2 = s[0] * s[0] + s[1] * s[1];
    let r3 = r2 * r2.sqrt();
    ds[0] = s[2];
    ds[1] = s[3];
    ds[2] = -s[0] / r3;
    ds[3] = -s[1] / r3;
}

/// Periapsis state of an orbit with semi-major axis 1 and eccentricity `e` (period 2π).
pub fn kepler_periapsis(e: f64) -> [f64; 4] {
    [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
}

pub fn kepler_energy(s: &[f64; 4]) -> f64 {
    0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / (s[0] * s[0] + s[1] * s[1]).sqrt()
}

pub fn kepler_momentum(s: &[f64; 4]) -> f64 {
    s[0] * s[3] - s[1] * s[2]
}

pub fn options(method: Method, tol: f64) -> Options {
    Options {
        method,
        rtol: tol,
        atol: tol,
        ..Options::default()
    }
}

pub fn max_abs_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub fn norm<const N: usize>(a: &[f64; N]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// An observer that ignores the steps.
pub fn ignore<const N: usize>(_: &ode::DenseStep<N>) {}
