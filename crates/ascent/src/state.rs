//! The point-mass state: position, velocity and mass in the planet-centred inertial frame, and
//! the layout of the vector the integrator carries.
//!
//! Only this module knows where r, v and m sit in the integrated vector: everything else reads
//! and writes them through [`State`] and the named accessors below.

use nalgebra::Vector3;

/// Size of the integrated state vector [r, v, m].
pub const STATE_DIM: usize = 7;

/// Where the mass sits in the integrated vector (after r and v).
const MASS: usize = 6;

/// Position (m), velocity (m/s) and mass (kg), PCI frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub r: Vector3<f64>,
    pub v: Vector3<f64>,
    pub m: f64,
}

impl State {
    /// The state held in an integrated vector.
    #[inline]
    pub fn from_vector(y: &[f64; STATE_DIM]) -> State {
        State {
            r: position_m(y),
            v: velocity_m_s(y),
            m: mass_kg(y),
        }
    }

    /// The integrated vector [r, v, m] of this state.
    #[inline]
    pub fn to_vector(&self) -> [f64; STATE_DIM] {
        derivative_vector(&self.r, &self.v, self.m)
    }

    /// Position (m, PCI).
    #[inline]
    pub fn position_m(&self) -> Vector3<f64> {
        self.r
    }

    /// Velocity (m/s, PCI).
    #[inline]
    pub fn velocity_m_s(&self) -> Vector3<f64> {
        self.v
    }

    /// Mass (kg).
    #[inline]
    pub fn mass_kg(&self) -> f64 {
        self.m
    }
}

/// Position (m) in an integrated vector.
#[inline]
pub fn position_m(y: &[f64; STATE_DIM]) -> Vector3<f64> {
    Vector3::new(y[0], y[1], y[2])
}

/// Velocity (m/s) in an integrated vector.
#[inline]
pub fn velocity_m_s(y: &[f64; STATE_DIM]) -> Vector3<f64> {
    Vector3::new(y[3], y[4], y[5])
}

/// Mass (kg) in an integrated vector.
#[inline]
pub fn mass_kg(y: &[f64; STATE_DIM]) -> f64 {
    y[MASS]
}

/// Sets the mass (kg) in an integrated vector: staging drops a stage, a planned burn starts at
/// its ignition mass.
#[inline]
pub fn set_mass_kg(y: &mut [f64; STATE_DIM], mass_kg: f64) {
    y[MASS] = mass_kg;
}

/// The vector [dr/dt, dv/dt, dm/dt] from the three rates, in the state's layout (also the
/// state vector [r, v, m] itself, given r, v and m).
#[inline]
pub fn derivative_vector(
    r_rate: &Vector3<f64>,
    v_rate: &Vector3<f64>,
    m_rate: f64,
) -> [f64; STATE_DIM] {
    [
        r_rate.x, r_rate.y, r_rate.z, v_rate.x, v_rate.y, v_rate.z, m_rate,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vector_round_trips_and_the_accessors_name_its_parts() {
        let s = State {
            r: Vector3::new(1.0, 2.0, 3.0),
            v: Vector3::new(4.0, 5.0, 6.0),
            m: 7.0,
        };
        let mut y = s.to_vector();
        assert_eq!(State::from_vector(&y), s);
        assert_eq!(position_m(&y), s.r);
        assert_eq!(velocity_m_s(&y), s.v);
        assert_eq!(mass_kg(&y), 7.0);
        set_mass_kg(&mut y, 8.5);
        assert_eq!(State::from_vector(&y).m, 8.5);
        assert_eq!(State::from_vector(&y).r, s.r);
    }
}
