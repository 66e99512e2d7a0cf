//! Atmosphere models: temperature, pressure, density and speed of sound against altitude.
//!
//! One file per model; [`AtmosphereModel`] is the scenario's choice among them.
//!
//! The speed of sound is a = √(γ R T) = √(γ p / ρ) for an ideal gas. For the Martian CO₂
//! atmosphere the models use [`MARS_GAS_CONSTANT`] R = 192.1 J/(kg·K) (NASA Glenn's 0.1921
//! kJ/(kg·K); the universal gas constant over the mean molar mass of Martian air, 8.3145 / 0.04334
//! kg/mol, gives 191.8) and [`MARS_GAMMA`] γ = 1.29 (CO₂ near 250–300 K).

/// The state of the air at one altitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirState {
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
    /// Speed of sound √(γ R T) (m/s).
    pub speed_of_sound_m_s: f64,
}

impl AirState {
    pub const VACUUM: AirState = AirState {
        temperature_k: 0.0,
        pressure_pa: 0.0,
        density_kg_m3: 0.0,
        speed_of_sound_m_s: 0.0,
    };
}

/// An atmosphere model: air properties as a function of altitude above the surface.
pub trait Atmosphere: Send + Sync + std::fmt::Debug {
    fn air(&self, altitude_m: f64) -> AirState;

    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.air(altitude_m).density_kg_m3
    }

    /// Altitudes (m, increasing) where the model's density, pressure or speed of sound jumps.
    /// When the air enters the equations of motion (drag, or thrust that depends on ambient
    /// pressure) the flight ends an integration segment at each crossing, so that no step
    /// straddles a jump. Kinks (continuous values, discontinuous slopes) are left to the
    /// step-size control.
    fn discontinuities_m(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// No atmosphere at all.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vacuum;

impl Atmosphere for Vacuum {
    fn air(&self, _altitude_m: f64) -> AirState {
        AirState::VACUUM
    }
}

/// A model's air with its density, and with it its pressure at the same temperature, scaled by
/// a constant factor: a denser or thinner day than the model's (a Monte Carlo dispersion). The
/// speed of sound √(γ p / ρ) and the altitudes of the model's jumps stay as they are.
#[derive(Clone, Copy, Debug)]
pub struct DensityScaled<'a> {
    pub model: &'a dyn Atmosphere,
    /// ρ / ρ_model (1: the model itself, exactly).
    pub scale: f64,
}

impl Atmosphere for DensityScaled<'_> {
    fn air(&self, altitude_m: f64) -> AirState {
        let air = self.model.air(altitude_m);
        AirState {
            density_kg_m3: air.density_kg_m3 * self.scale,
            pressure_pa: air.pressure_pa * self.scale,
            ..air
        }
    }

    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.model.density_kg_m3(altitude_m) * self.scale
    }

    fn discontinuities_m(&self) -> Vec<f64> {
        self.model.discontinuities_m()
    }
}

mod exponential;
mod mars_glenn;
mod table;
mod us76;

pub use exponential::Exponential;
pub use mars_glenn::{MARS_GAMMA, MARS_GAS_CONSTANT, MarsGlenn};
pub use table::{AtmosphereTable, TableError};
pub use us76::{US76_EARTH_RADIUS_M, Us76};

/// The atmosphere a scenario chooses.
#[derive(Clone, Debug, PartialEq)]
pub enum AtmosphereModel {
    Vacuum,
    MarsGlenn(MarsGlenn),
    Exponential(Exponential),
    Table(AtmosphereTable),
    /// The U.S. Standard Atmosphere 1976 (0–86 km).
    Us76,
}

impl AtmosphereModel {
    /// The model's name as a scenario's `atmosphere.model` writes it.
    pub fn name(&self) -> &'static str {
        match self {
            AtmosphereModel::Vacuum => "vacuum",
            AtmosphereModel::MarsGlenn(_) => "mars_glenn",
            AtmosphereModel::Exponential(_) => "exponential",
            AtmosphereModel::Table(_) => "table",
            AtmosphereModel::Us76 => "us76",
        }
    }

    fn model(&self) -> &dyn Atmosphere {
        match self {
            AtmosphereModel::Vacuum => &Vacuum,
            AtmosphereModel::MarsGlenn(m) => m,
            AtmosphereModel::Exponential(m) => m,
            AtmosphereModel::Table(m) => m,
            AtmosphereModel::Us76 => &Us76,
        }
    }
}

impl Atmosphere for AtmosphereModel {
    #[inline]
    fn air(&self, altitude_m: f64) -> AirState {
        match self {
            AtmosphereModel::Vacuum => AirState::VACUUM,
            AtmosphereModel::MarsGlenn(m) => m.air(altitude_m),
            AtmosphereModel::Exponential(m) => m.air(altitude_m),
            AtmosphereModel::Table(m) => m.air(altitude_m),
            AtmosphereModel::Us76 => Us76.air(altitude_m),
        }
    }

    /// The model's own density (which may skip what the rest of the air needs).
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        match self {
            AtmosphereModel::Vacuum => 0.0,
            AtmosphereModel::MarsGlenn(m) => m.density_kg_m3(altitude_m),
            AtmosphereModel::Exponential(m) => m.density_kg_m3(altitude_m),
            AtmosphereModel::Table(m) => m.density_kg_m3(altitude_m),
            AtmosphereModel::Us76 => Us76.density_kg_m3(altitude_m),
        }
    }

    fn discontinuities_m(&self) -> Vec<f64> {
        self.model().discontinuities_m()
    }
}
