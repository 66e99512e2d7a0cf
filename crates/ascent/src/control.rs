//! Thrust-vector control of a rigid-body vehicle: the engine gimbal (an actuator with angle and
//! rate limits and a first-order lag), the attitude controller that points the body's x axis
//! along the thrust direction the guidance commands, roll damping by a reaction-control
//! torque, and the aerodynamic normal force and moments (static margin, rate damping).
//!
//! **Gimbal.** The engines of the burning stage swivel together about pitch (δ_p, about body y)
//! and yaw (δ_y, about body z); the thrust points along
//! t_b = (cos δ_p cos δ_y, −sin δ_y, sin δ_p cos δ_y) in body axes and acts at the gimbal point
//! a distance l behind the centre of mass, so its moment is
//! M = (−l, 0, 0) × T t_b = (0, T l sin δ_p cos δ_y, T l sin δ_y). The angles are states: the
//! actuator follows its command δ_c with a first-order lag τ within its rate limit,
//! dδ/dt = ρ tanh((δ_c − δ) / (τ ρ)), and the command is held within the angle limit L as
//! δ_c = L tanh(δ_raw / L). The saturations are smooth (tanh), so the dynamics have no kink
//! the integrator would straddle; within a third of the limits they are linear to 1 %.
//!
//! **Controller.** A PD law on the attitude error, with its gains from the inertia and the
//! chosen closed-loop bandwidth ω_n and damping ζ (the user sets the bandwidth, not raw gains):
//! the body moment it asks for is M_c = I (ω_n² e − 2 ζ ω_n ω) about y and z, with e the small
//! rotation that would turn the body x axis onto the commanded direction (pitch error
//! atan2(−d_z, d_x), yaw error atan2(d_y, d_x) of the command d in body axes). The gimbal command
//! is δ_raw = asin(M_c / (T l)) (clamped). Roll is damped by a reaction-control torque
//! M_x = −M_rcs tanh(I_xx 2 ζ ω_n p / M_rcs); the roll angle is free (guidance commands a
//! direction only). A second-order loop of bandwidth ω_n tracks a steady aerodynamic moment
//! M_a with the error M_a / (I ω_n²) (no integral term).
//!
//! **Aerodynamics.** The normal force of the air-relative velocity V_b = (u, v, w) in body
//! axes, F_N = −q̄ S C_Nα(M) (0, v, w) / |V| (C_N ≈ C_Nα sin α), acts at the centre of pressure
//! a static margin x_sm behind the centre of mass (x_sm > 0 stable), M_N = (−x_sm, 0, 0) × F_N;
//! the rate damping is that of NASA's brick model (`brick_aero.dml`, NASA/TM-2015-218675):
//! L = q̄ S d Clp p d / 2V, M = q̄ S d Cmq q d / 2V, N = q̄ S d Cnr r d / 2V with the reference
//! length d for span and chord.

use nalgebra::Vector3;

use crate::aerodynamics::MachTable;

/// The gimbal actuator and the attitude controller's settings (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct AttitudeControl {
    /// Closed-loop bandwidth ω_n of the pitch and yaw loops (rad/s).
    pub bandwidth_rad_s: f64,
    /// Damping ratio ζ.
    pub damping: f64,
    /// Gimbal angle limit L (rad, > 0), each axis.
    pub gimbal_limit_rad: f64,
    /// Gimbal rate limit ρ (rad/s, > 0).
    pub gimbal_rate_rad_s: f64,
    /// The actuator's first-order time constant τ (s, > 0).
    pub actuator_time_constant_s: f64,
    /// Largest roll torque of the reaction-control system (N m, > 0).
    pub roll_torque_n_m: f64,
    /// The attitude error beyond which the vehicle is lost (rad): the flight ends as
    /// `attitude_lost` when the body axis is this far off the commanded direction.
    pub max_attitude_error_rad: f64,
}

/// The vehicle's aerodynamic normal force and moments.
#[derive(Clone, Debug, PartialEq)]
pub struct AeroMoments {
    /// C_Nα (per rad) against Mach number.
    pub normal_force_slope_per_rad: MachTable,
    /// Centre of pressure behind the centre of mass (m; negative: ahead, unstable).
    pub static_margin_m: f64,
    /// Reference length d (m) of the moments (span and chord).
    pub reference_length_m: f64,
    /// Roll, pitch, yaw damping derivatives Clp, Cmq, Cnr (per rad).
    pub damping_per_rad: [f64; 3],
}

/// The air at the vehicle, as the aerodynamic model needs it.
#[derive(Clone, Copy, Debug)]
pub struct AirData {
    /// Air-relative velocity in body axes (m/s).
    pub velocity_body_m_s: Vector3<f64>,
    /// Dynamic pressure (Pa).
    pub dynamic_pressure_pa: f64,
    pub mach: f64,
    /// Reference area S (m²).
    pub reference_area_m2: f64,
}

impl AeroMoments {
    /// Normal force and moment about the centre of mass, body axes (N, N m), at body rates
    /// `omega` (rad/s).
    pub fn force_and_moment(
        &self,
        air: &AirData,
        omega: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let speed = air.velocity_body_m_s.norm();
        if speed == 0.0 || air.dynamic_pressure_pa == 0.0 {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let qs = air.dynamic_pressure_pa * air.reference_area_m2;
        let v = air.velocity_body_m_s;
        let cn = self.normal_force_slope_per_rad.at(air.mach);
        let force = -qs * cn * Vector3::new(0.0, v.y, v.z) / speed;
        let arm = Vector3::new(-self.static_margin_m, 0.0, 0.0);
        let d = self.reference_length_m;
        let damping = qs * d * d / (2.0 * speed)
            * Vector3::new(
                self.damping_per_rad[0] * omega.x,
                self.damping_per_rad[1] * omega.y,
                self.damping_per_rad[2] * omega.z,
            );
        (force, arm.cross(&force) + damping)
    }
}

/// Thrust direction in body axes for gimbal angles (pitch, yaw) (rad).
#[inline]
pub fn thrust_direction_body(gimbal: &[f64; 2]) -> Vector3<f64> {
    let (sp, cp) = small_sin_cos(gimbal[0]);
    let (sy, cy) = small_sin_cos(gimbal[1]);
    Vector3::new(cp * cy, -sy, sp * cy)
}

/// Pitch and yaw errors (rad) that turn the body x axis onto the direction `d_body` (body axes).
#[inline]
pub fn pointing_error(d_body: &Vector3<f64>) -> [f64; 2] {
    [
        small_atan2(-d_body.z, d_body.x),
        small_atan2(d_body.y, d_body.x),
    ]
}

/// Below this (rad, or |y/x| for [`small_atan2`]) the truncated Taylor series of
/// [`small_sin_cos`], [`small_tanh`] and [`small_atan2`] are exact to rounding. The rigid body evaluates the
/// gimbal's sin/cos and the pointing error's atan2 pair at every right-hand side, with the
/// angles there a few degrees (the gimbal within its limit, the body near the commanded
/// direction): the series are a few multiply-adds against libm's 60 to 130 instructions a
/// call, which they fall back to beyond.
const SMALL_ANGLE: f64 = 0.125;

/// sin x and cos x: for |x| ≤ [`SMALL_ANGLE`] their Taylor series to x¹¹ and x¹⁰ (the first
/// terms left out, x¹³/13! and x¹²/12!, are below 10⁻¹⁹ of the result), else `f64::sin_cos`.
#[inline]
fn small_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SMALL_ANGLE || x.is_nan() {
        return x.sin_cos();
    }
    let x2 = x * x;
    let sin = x + x
        * x2
        * (-1.0 / 6.0
            + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0 - x2 / 39916800.0))));
    let cos = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 - x2 / 3628800.0))));
    (sin, cos)
}

/// tanh x: for |x| ≤ [`SMALL_ANGLE`] its Taylor series to x¹⁵ (the coefficients
/// 2²ⁿ (2²ⁿ − 1) B₂ₙ / (2n)!; the first left out, 6404582 x¹⁷ / 10854718875, is below 10⁻¹⁸ of
/// the result), else `f64::tanh`. The controller's saturations and the actuator's rate take
/// five per evaluation, their arguments small away from the limits.
#[inline]
fn small_tanh(x: f64) -> f64 {
    if x.abs() > SMALL_ANGLE || x.is_nan() {
        return x.tanh();
    }
    let x2 = x * x;
    x + x
        * x2
        * (-1.0 / 3.0
            + x2 * (2.0 / 15.0
                + x2 * (-17.0 / 315.0
                    + x2 * (62.0 / 2835.0
                        + x2 * (-1382.0 / 155925.0
                            + x2 * (21844.0 / 6081075.0 - x2 * 929569.0 / 638512875.0))))))
}

/// atan2(y, x): for x > 0 and |y| ≤ [`SMALL_ANGLE`] x the Taylor series of atan t, t = y/x,
/// to t¹⁹ (t²¹/21 is below 10⁻¹⁸ of t), else `f64::atan2`.
#[inline]
fn small_atan2(y: f64, x: f64) -> f64 {
    if !(x > 0.0 && y.abs() <= SMALL_ANGLE * x) {
        return y.atan2(x);
    }
    let t = y / x;
    let t2 = t * t;
    let mut sum = -1.0 / 19.0;
    for k in (1..9).rev() {
        sum = 1.0 / f64::from(2 * k + 1) * if k % 2 == 0 { 1.0 } else { -1.0 } + t2 * sum;
    }
    t + t * t2 * sum
}

/// The angle between the body x axis and `d_body` (rad).
#[inline]
pub fn attitude_error_rad(d_body: &Vector3<f64>) -> f64 {
    let n = d_body.norm();
    if n == 0.0 {
        return 0.0;
    }
    (d_body.x / n).clamp(-1.0, 1.0).acos()
}

impl AttitudeControl {
    /// The gimbal command (pitch, yaw) (rad, within the limit) and the roll torque (N m) that
    /// point the body along `d_body` (the commanded thrust direction in body axes), for body
    /// rates `omega`, inertia diagonal `inertia` (kg m²), thrust `thrust_n` and gimbal arm
    /// `arm_m` (m).
    pub fn command(
        &self,
        d_body: &Vector3<f64>,
        omega: &Vector3<f64>,
        inertia: &Vector3<f64>,
        thrust_n: f64,
        arm_m: f64,
    ) -> ([f64; 2], f64) {
        let (wn, zeta) = (self.bandwidth_rad_s, self.damping);
        let [e_pitch, e_yaw] = pointing_error(d_body);
        let m_pitch = inertia.y * (wn * wn * e_pitch - 2.0 * zeta * wn * omega.y);
        let m_yaw = inertia.z * (wn * wn * e_yaw - 2.0 * zeta * wn * omega.z);
        let authority = thrust_n * arm_m;
        let raw = |m: f64| {
            if authority > 0.0 {
                (m / authority).clamp(-1.0, 1.0).asin()
            } else {
                0.0
            }
        };
        let limit = self.gimbal_limit_rad;
        let hold = |x: f64| limit * small_tanh(x / limit);
        let roll = -self.roll_torque_n_m
            * small_tanh(inertia.x * 2.0 * zeta * wn * omega.x / self.roll_torque_n_m);
        ([hold(raw(m_pitch)), hold(raw(m_yaw))], roll)
    }

    /// The gimbal's rates towards its command (rad/s): first-order lag within the rate limit.
    #[inline]
    pub fn gimbal_rates(&self, command: &[f64; 2], gimbal: &[f64; 2]) -> [f64; 2] {
        let rho = self.gimbal_rate_rad_s;
        let tau = self.actuator_time_constant_s;
        [0, 1].map(|i| rho * small_tanh((command[i] - gimbal[i]) / (tau * rho)))
    }

    /// The gimbal angles of an implicit Runge–Kutta stage (`ode::System::imex_stage`): the
    /// root δ of δ = z + hγ ρ tanh((δ_c − δ)/(τ ρ)) on each axis, for the stage's explicit
    /// part `z`, the command δ_c (which does not depend on δ) and `hg` = hγ.
    ///
    /// g(δ) = δ − z − hγ ρ tanh((δ_c − δ)/(τ ρ)) is increasing for hγ ≥ 0 (g′ = 1 + (hγ/τ)
    /// sech² ≥ 1), and for either sign g(z − |hγ| ρ) ≤ 0 ≤ g(z + |hγ| ρ): Newton's method
    /// from the linear lag's root (z + (hγ/τ) δ_c)/(1 + hγ/τ), kept inside that bracket by
    /// bisection, to round-off (two or three iterations). `hg = 0` gives `z`.
    pub fn implicit_gimbal(&self, command: &[f64; 2], z: &[f64; 2], hg: f64) -> [f64; 2] {
        if hg == 0.0 {
            return *z;
        }
        let rho = self.gimbal_rate_rad_s;
        let tau = self.actuator_time_constant_s;
        let k = hg / tau;
        [0, 1].map(|i| {
            let (c, z) = (command[i], z[i]);
            let reach = hg.abs() * rho;
            let (mut lo, mut hi) = (z - reach, z + reach);
            let mut d = ((z + k * c) / (1.0 + k)).max(lo).min(hi);
            for _ in 0..60 {
                let th = small_tanh((c - d) / (tau * rho));
                let g = d - z - hg * rho * th;
                if g > 0.0 {
                    hi = d;
                } else if g < 0.0 {
                    lo = d;
                } else {
                    break;
                }
                let step = g / (1.0 + k * (1.0 - th * th));
                let next = d - step;
                if next >= lo && next <= hi {
                    d = next;
                    // Newton's step at round-off (angles below 1e-12 rad count as 0).
                    if step.abs() <= 4.0 * f64::EPSILON * (d.abs() + 1e-12) {
                        break;
                    }
                } else {
                    d = 0.5 * (lo + hi);
                }
            }
            d
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn the_small_angle_series_are_libms_to_rounding() {
        // Against libm over the series' range and past it (where they are libm's), both signs,
        // to 2 ulps (the series' terms left out are below 1e-18 of the result).
        let mut worst: f64 = 0.0;
        for i in -1000..=1000 {
            let x = 0.2 * f64::from(i) / 1000.0 + 1e-7;
            let (s, c) = small_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
            worst = worst.max(ulps(small_tanh(x), x.tanh()));
            for r in [1.0, 0.3, 7e4] {
                worst = worst.max(ulps(small_atan2(x * r, r), (x * r).atan2(r)));
            }
        }
        assert!(worst <= 2.0, "{worst} ulps");
        assert_eq!(small_sin_cos(0.0), (0.0, 1.0));
        assert_eq!(small_tanh(0.0), 0.0);
        assert_eq!(small_tanh(3.0), 3.0f64.tanh());
        assert_eq!(small_atan2(0.0, 2.0), 0.0);
        // Off the series' domain: libm's own values (negative x, large ratios, NaN).
        assert_eq!(small_atan2(0.01, -1.0), 0.01f64.atan2(-1.0));
        assert_eq!(small_atan2(3.0, 1.0), 3.0f64.atan2(1.0));
        assert!(small_atan2(f64::NAN, 1.0).is_nan() && small_sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn a_deflected_gimbal_turns_the_nose_the_right_way() {
        // Positive pitch deflection: thrust gains a +z (down) component, and at the gimbal
        // behind the centre of mass it pitches the nose up (+M_y).
        let t = thrust_direction_body(&[0.05, 0.0]);
        let m = Vector3::new(-2.0, 0.0, 0.0).cross(&(1000.0 * t));
        assert!(m.y > 0.0 && m.z.abs() < 1e-12, "{m}");
        let t = thrust_direction_body(&[0.0, 0.05]);
        let m = Vector3::new(-2.0, 0.0, 0.0).cross(&(1000.0 * t));
        assert!(m.z > 0.0 && m.y.abs() < 1e-12, "{m}");
        // A command above the nose (−z) is a positive pitch error; to the right (+y) a positive
        // yaw error.
        let [p, y] = pointing_error(&Vector3::new(1.0, 0.1, -0.2));
        assert!(p > 0.0 && y > 0.0);
    }

    /// A controller with ±4° (0.07 rad) and 0.17 rad/s gimbal limits and a 0.05 s lag.
    fn small_vehicle_control() -> AttitudeControl {
        AttitudeControl {
            bandwidth_rad_s: 1.0,
            damping: 0.7,
            gimbal_limit_rad: 0.07,
            gimbal_rate_rad_s: 0.17,
            actuator_time_constant_s: 0.05,
            roll_torque_n_m: 100.0,
            max_attitude_error_rad: 0.3,
        }
    }

    #[test]
    fn the_gimbal_stays_within_its_angle_and_rate_limits() {
        let c = small_vehicle_control();
        let (cmd, roll) = c.command(
            &Vector3::new(0.0, 0.0, -1.0),
            &Vector3::new(5.0, 0.0, 0.0),
            &Vector3::new(1e3, 1e5, 1e5),
            1e3,
            1.0,
        );
        assert!(
            cmd[0] > 0.0 && cmd[0] <= 0.07 && cmd[1].abs() < 1e-12,
            "{cmd:?}"
        );
        assert!((-100.0..0.0).contains(&roll));
        let rates = c.gimbal_rates(&[0.07, -0.07], &[-0.07, 0.07]);
        assert!(rates[0] > 0.0 && rates[0] <= 0.17 && rates[1] < 0.0 && rates[1] >= -0.17);
        // Small errors: the lag's linear rate (δ_c − δ) / τ, to 1e-4 (tanh x = x (1 − x²/3)).
        let small = c.gimbal_rates(&[1e-4, 0.0], &[0.0, 0.0]);
        assert!(
            (small[0] - 1e-4 / 0.05).abs() < 1e-4 * 1e-4 / 0.05,
            "{small:?}"
        );
    }

    #[test]
    fn the_implicit_gimbal_solves_its_stage_equation() {
        let c = small_vehicle_control();
        // Linear (small error), rate-limited (large error) and step-size extremes, both signs of
        // the step: the residual δ − z − hγ δ̇(δ) is round-off.
        for (command, z) in [
            ([0.001, -0.0005], [0.0, 0.0]),
            ([0.07, -0.07], [-0.07, 0.07]),
        ] {
            for hg in [1e-6, 0.01, 0.25, 5.0, -0.01] {
                let d = c.implicit_gimbal(&command, &z, hg);
                let rates = c.gimbal_rates(&command, &d);
                for i in 0..2 {
                    // In angle: the residual over g′ ≤ 1 + |hγ|/τ, a few ulps of 0.07 rad.
                    let residual = d[i] - z[i] - hg * rates[i];
                    let angle = residual.abs() / (1.0 + hg.abs() / 0.05);
                    assert!(angle < 1e-16, "{hg}: {residual:e}");
                }
                if hg > 0.0 {
                    // Between z and the command (the lag moves towards it, never past it).
                    for i in 0..2 {
                        let (lo, hi) = (z[i].min(command[i]), z[i].max(command[i]));
                        assert!(d[i] >= lo && d[i] <= hi, "{hg}: {d:?}");
                    }
                }
            }
        }
        assert_eq!(
            c.implicit_gimbal(&[0.05, 0.02], &[0.01, 0.0], 0.0),
            [0.01, 0.0]
        );
    }

    #[test]
    fn a_positive_static_margin_turns_the_nose_into_the_wind() {
        let aero = AeroMoments {
            normal_force_slope_per_rad: MachTable::new(vec![0.0], vec![2.0]).unwrap(),
            static_margin_m: 1.0,
            reference_length_m: 3.0,
            damping_per_rad: [-1.0, -1.0, -1.0],
        };
        // Air from below the nose (w > 0: α > 0).
        let air = AirData {
            velocity_body_m_s: Vector3::new(100.0, 0.0, 5.0),
            dynamic_pressure_pa: 1e3,
            mach: 0.3,
            reference_area_m2: 7.0,
        };
        let (f, m) = aero.force_and_moment(&air, &Vector3::zeros());
        assert!(f.z < 0.0, "lift up the body: {f}");
        // Nose down (−M_y) lowers α.
        assert!(m.y < 0.0, "{m}");
        let (_, damped) = aero.force_and_moment(&air, &Vector3::new(0.1, 0.1, 0.1));
        assert!(damped.x < 0.0 && damped.y < m.y);
    }
}
