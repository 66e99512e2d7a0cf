//! A rigid-body vehicle as data: its inertia (of the unpowered vehicle, and of the stack while
//! each stage burns, linear in the propellant mass), its attitude and rates at t = 0, and, for a
//! powered vehicle, its attitude control and aerodynamic moments ([`crate::control`]).

use nalgebra::{Matrix3, Vector3};

use crate::attitude::Inertia;
use crate::control::{AeroMoments, AttitudeControl};

/// The mass properties of the stack while one stage burns: its inertia tensor and the distance
/// from the engines' gimbal point forward to the centre of mass, full (at ignition) and dry (at
/// burnout), linear in the stack's mass in between.
#[derive(Clone, Debug, PartialEq)]
pub struct StageMassProperties {
    /// Stack mass at ignition and at burnout (kg).
    pub mass_full_kg: f64,
    pub mass_dry_kg: f64,
    pub inertia_full: Inertia,
    pub inertia_dry: Inertia,
    /// Gimbal point behind the centre of mass at ignition and at burnout (m, > 0).
    pub gimbal_arm_full_m: f64,
    pub gimbal_arm_dry_m: f64,
}

/// The mass properties at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Inertia tensor (kg m²) and its inverse.
    pub tensor: Matrix3<f64>,
    pub inverse: Matrix3<f64>,
    /// dI/dm (m²): the tensor's rate is dI/dt = (dI/dm) dm/dt.
    pub tensor_per_kg: Matrix3<f64>,
    /// Gimbal point behind the centre of mass (m); 0 without engines.
    pub gimbal_arm_m: f64,
}

/// A rigid-body flight's data: the inertia (of the unpowered vehicle, and of the stack while
/// each stage burns), the attitude at t = 0 relative to the local NED axes there, a constant
/// body-axis moment (zero unless a test or a stuck thruster holds one), and, for a powered
/// vehicle, its attitude control and aerodynamic moments.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// The inertia where no stage's mass range applies (an unpowered vehicle).
    pub inertia: Inertia,
    /// Per stage, in firing order (empty for an unpowered vehicle).
    pub stages: Vec<StageMassProperties>,
    /// 3-2-1 Euler angles `[yaw, pitch, roll]` at t = 0 relative to local NED (rad); `None`:
    /// on the pad, nose up with the body z axis along the launch azimuth (yaw = azimuth, pitch
    /// 90°, roll 0); from a given state, level and north.
    pub initial_euler_321_ned_rad: Option<[f64; 3]>,
    /// Body rates relative to inertial space at t = 0 (rad/s).
    pub initial_body_rates_rad_s: Vector3<f64>,
    /// A moment held on the body, in body axes (N m).
    pub applied_moment_n_m: Vector3<f64>,
    /// The engine gimbal and the attitude controller (a powered vehicle needs them).
    pub control: Option<AttitudeControl>,
    /// Normal force, static margin and rate damping (`None`: no aerodynamic moment).
    pub aero: Option<AeroMoments>,
}

impl RigidBody {
    /// The mass properties of a stack of mass `m` (kg): those of the stage whose mass range
    /// holds `m` (the ranges of a stack's stages do not overlap: separation drops the dry
    /// stage), linear in the mass within it; else the vehicle's own inertia.
    pub fn mass_properties(&self, m: f64) -> MassProperties {
        let stage = self
            .stages
            .iter()
            .find(|s| m <= s.mass_full_kg * (1.0 + 1e-12) && m >= s.mass_dry_kg * (1.0 - 1e-12));
        match stage {
            Some(s) => {
                let span = s.mass_full_kg - s.mass_dry_kg;
                let f = ((m - s.mass_dry_kg) / span).clamp(0.0, 1.0);
                let (full, dry) = (s.inertia_full.tensor(), s.inertia_dry.tensor());
                let change = full - dry;
                let tensor = dry + f * change;
                MassProperties {
                    tensor,
                    inverse: inverse_of(&tensor).unwrap_or(*s.inertia_dry.inverse()),
                    tensor_per_kg: change / span,
                    gimbal_arm_m: s.gimbal_arm_dry_m
                        + f * (s.gimbal_arm_full_m - s.gimbal_arm_dry_m),
                }
            }
            None => MassProperties {
                tensor: *self.inertia.tensor(),
                inverse: *self.inertia.inverse(),
                tensor_per_kg: Matrix3::zeros(),
                gimbal_arm_m: 0.0,
            },
        }
    }
}

/// The inverse of an interpolated inertia tensor, `None` if singular: for a diagonal tensor (the
/// principal axes along the body axes, as for every axisymmetric stack) the reciprocals of the
/// diagonal, three divisions instead of the general 3×3 cofactor inverse (which gives the same
/// to rounding, its (m₂₂ m₃₃)/(m₁₁ m₂₂ m₃₃) against 1/m₁₁).
#[inline]
fn inverse_of(tensor: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let t = tensor;
    let diagonal = t.m12 == 0.0
        && t.m13 == 0.0
        && t.m21 == 0.0
        && t.m23 == 0.0
        && t.m31 == 0.0
        && t.m32 == 0.0;
    if !diagonal {
        return tensor.try_inverse();
    }
    let d = Vector3::new(t.m11, t.m22, t.m33);
    if d.iter().any(|&x| x == 0.0) {
        return None;
    }
    Some(Matrix3::from_diagonal(&d.map(|x| 1.0 / x)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diagonal_inverse_is_the_general_one_to_rounding() {
        // Against nalgebra's cofactor inverse, entry by entry to 2 ulps; off-diagonal tensors
        // take the general inverse unchanged; a zero moment is singular.
        for d in [[312369.0, 6979276.0, 6979276.0], [86681.5, 232487.25, 1e-3]] {
            let t = Matrix3::from_diagonal(&Vector3::from(d));
            let (fast, general) = (inverse_of(&t).unwrap(), t.try_inverse().unwrap());
            for (a, b) in fast.iter().zip(general.iter()) {
                assert!((a - b).abs() <= 2.0 * f64::EPSILON * b.abs(), "{a} {b}");
            }
            assert!((fast * t - Matrix3::identity()).abs().max() < 1e-15);
        }
        let mut t = Matrix3::from_diagonal(&Vector3::new(3.0, 5.0, 7.0));
        t.m12 = 0.5;
        t.m21 = 0.5;
        assert_eq!(inverse_of(&t), t.try_inverse());
        assert_eq!(
            inverse_of(&Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 2.0))),
            None
        );
    }
}
