//! Derived flight quantities and the trajectory as recorded samples.
//!
//! Air-relative quantities use the one air-relative velocity of
//! [`Body::air_relative_velocity`], v − ω × r at the vehicle (the air co-rotating with the
//! planet where the vehicle is): air speed, air flight-path angle, dynamic pressure
//! ½ ρ |v_air|², Mach number and drag. Downrange is the surface distance from the launch site,
//! which rotates with the body (on a sphere the arc R·Δθ, on an ellipsoid the geodesic).
//! Position is also reported geodetically (latitude, longitude, height on the reference
//! ellipsoid) with the velocity relative to the rotating planet, v − ω × r, in North-East-Down
//! components. (The seed's own ground velocity, against the surface point below the vehicle,
//! lives only inside its gravity-turn law, [`crate::guidance::seed`].)

use nalgebra::Vector3;

use crate::aerodynamics::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::body::Body;
use crate::dynamics::{AirLoad, State};
use crate::guidance::{Phase, Steering};
use crate::launch::LaunchFrame;

/// One point of the trajectory with everything a user plots.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub time_s: f64,
    /// Burning (or, in a coast, last burnt) stage, 1-based.
    pub stage: usize,
    pub phase: Phase,
    /// PCI state.
    pub state: State,
    /// Geodetic latitude (rad).
    pub latitude_rad: f64,
    /// Planet-fixed longitude, east positive, in (−π, π] (rad).
    pub longitude_rad: f64,
    /// Geodetic height above the reference ellipsoid (m).
    pub altitude_m: f64,
    /// Velocity relative to the rotating planet, v − ω × r, as (north, east, down) (m/s).
    pub velocity_ned_m_s: Vector3<f64>,
    pub downrange_m: f64,
    pub inertial_speed_m_s: f64,
    /// Speed relative to the air, |v − ω × r| (m/s).
    pub air_speed_m_s: f64,
    /// Inertial flight-path angle above the local horizon (rad).
    pub flight_path_angle_rad: f64,
    /// Flight-path angle of the air-relative velocity above the local horizon (rad).
    pub air_flight_path_angle_rad: f64,
    /// ½ ρ(h) |v_air|² (Pa).
    pub dynamic_pressure_pa: f64,
    /// Non-gravitational acceleration over standard gravity (thrust / m / g₀ without drag).
    pub g_load: f64,
    /// Thrust magnitude (N); 0 when coasting.
    pub thrust_n: f64,
    /// Thrust direction above the local horizon (rad); `None` when coasting.
    pub steering_angle_rad: Option<f64>,
    /// Mach number against the co-rotating air; `None` where there is no air.
    pub mach: Option<f64>,
    /// Drag magnitude (N); 0 without drag or air.
    pub drag_n: f64,
}

/// Computes derived quantities from the state.
#[derive(Clone, Copy, Debug)]
pub struct Observables<'a> {
    pub body: &'a Body,
    pub atmosphere: &'a dyn Atmosphere,
    pub launch: &'a LaunchFrame,
    /// Standard gravity for g-loads (m/s²).
    pub standard_gravity_m_s2: f64,
    /// The vehicle's drag model when drag is on.
    pub aerodynamics: Option<&'a Aerodynamics>,
}

impl Observables<'_> {
    /// Velocity relative to the air (m/s): [`Body::air_relative_velocity`].
    pub fn air_velocity(&self, state: &State) -> Vector3<f64> {
        self.body.air_relative_velocity(&state.r, &state.v)
    }

    /// Dynamic pressure ½ ρ(h) |v_air|² (Pa).
    pub fn dynamic_pressure_pa(&self, state: &State) -> f64 {
        let rho = self
            .atmosphere
            .density_kg_m3(self.body.altitude_m(&state.r));
        0.5 * rho * self.air_velocity(state).norm_squared()
    }

    /// Mach number and drag at a state.
    #[inline]
    pub fn air_load(&self, state: &State) -> AirLoad {
        let air = self.atmosphere.air(self.body.altitude_m(&state.r));
        AirLoad::at(&air, self.body, state, self.aerodynamics)
    }

    /// Signed surface distance from the launch site at time `t` (m), positive downrange: on a
    /// sphere R times the planet-fixed angle between the site and the point below the vehicle,
    /// on an ellipsoid the geodesic between them.
    pub fn downrange_m(&self, t: f64, r: &Vector3<f64>) -> f64 {
        let fixed = self.body.inertial_to_fixed(t, r);
        let site = self.launch.site_position.normalize();
        let below = fixed.normalize();
        let cross = site.cross(&below);
        let sign = if cross.dot(&self.launch.plane_normal()) < 0.0 {
            -1.0
        } else {
            1.0
        };
        if !self.body.is_spherical() {
            let body = self.body;
            let from = body.fixed_to_geodetic(&self.launch.site_position);
            return sign * body.surface_distance_m(&from, &body.fixed_to_geodetic(&fixed));
        }
        let angle = cross.norm().atan2(site.dot(&below));
        sign * self.body.equatorial_radius_m * angle
    }

    /// The sample at a state; `thrust` is the force and steering when powered.
    pub fn sample(
        &self,
        t: f64,
        stage: usize,
        phase: Phase,
        state: &State,
        thrust: Option<(Vector3<f64>, Steering)>,
    ) -> Sample {
        let r_hat = state.r.normalize();
        let v_air = self.air_velocity(state);
        let above_horizon = |x: &Vector3<f64>| {
            let n = x.norm();
            if n == 0.0 {
                0.0
            } else {
                (r_hat.dot(x) / n).clamp(-1.0, 1.0).asin()
            }
        };
        let (thrust_n, steering_angle_rad) = match thrust {
            Some((force, steering)) => (force.norm(), Some(above_horizon(&steering.direction))),
            None => (0.0, None),
        };
        let air_load = self.air_load(state);
        let geodetic = self.body.geodetic_at(t, &state.r);
        Sample {
            time_s: t,
            stage,
            phase,
            state: *state,
            latitude_rad: geodetic.latitude_rad,
            longitude_rad: geodetic.longitude_rad,
            altitude_m: geodetic.height_m,
            velocity_ned_m_s: self.body.velocity_ned(&state.r, &state.v),
            downrange_m: self.downrange_m(t, &state.r),
            inertial_speed_m_s: state.v.norm(),
            air_speed_m_s: v_air.norm(),
            flight_path_angle_rad: above_horizon(&state.v),
            air_flight_path_angle_rad: above_horizon(&v_air),
            dynamic_pressure_pa: self.dynamic_pressure_pa(state),
            g_load: thrust_n / state.m / self.standard_gravity_m_s2,
            thrust_n,
            steering_angle_rad,
            mach: air_load.mach,
            drag_n: air_load.drag.norm(),
        }
    }
}

/// Maximises a function on `[a, b]` by golden-section search to `tol` in the argument.
/// Returns (argmax, max). Used to place the maximum of a smooth quantity between samples.
pub fn golden_section_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > tol {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = f(d);
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}

/// Five-point Gauss–Legendre nodes and weights on [0, 1] (exact for polynomials of degree 9):
/// with the step lengths of rtol 1e-10 the Δv budget of the seed closes to 2e-7 m/s.
pub const GAUSS_LEGENDRE_5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_02, 0.118_463_442_528_094_64),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_15),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_15),
    (0.953_089_922_969_331_9, 0.118_463_442_528_094_64),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_peak() {
        // Near a smooth maximum f changes by (Δx)², so x is resolved only to about
        // √ε · scale ≈ 1e-8: that, not the bracket tolerance, bounds the answer.
        let (t, v) = golden_section_max(|x| 3.0 - (x - 1.234).powi(2), 0.0, 5.0, 1e-10);
        assert!((t - 1.234).abs() < 5e-8, "{t}");
        assert!((v - 3.0).abs() < 1e-15);
    }

    #[test]
    fn gauss_legendre_5_integrates_degree_9_exactly() {
        // ∫₀¹ x⁹ dx = 1/10, and the weights sum to 1.
        let s: f64 = GAUSS_LEGENDRE_5.iter().map(|(x, w)| w * x.powi(9)).sum();
        assert!((s - 0.1).abs() < 1e-15);
        let total: f64 = GAUSS_LEGENDRE_5.iter().map(|(_, w)| w).sum();
        assert!((total - 1.0).abs() < 1e-15);
    }
}
