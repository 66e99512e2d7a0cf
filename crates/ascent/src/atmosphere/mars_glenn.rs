//! The seed's Mars atmosphere (NASA Glenn Research Center equations).

use super::{AirState, Atmosphere};

/// Specific gas constant of the NASA Glenn Mars model, 0.1921 kJ/(kg·K) (J/(kg·K)).
pub const MARS_GAS_CONSTANT: f64 = 192.1;

/// Ratio of specific heats of the Martian CO₂ atmosphere.
pub const MARS_GAMMA: f64 = 1.29;

/// The NASA Glenn Research Center Mars atmosphere, exactly as the seed's code evaluates it
/// (<https://www1.grc.nasa.gov/beginners-guide-to-aeronautics/mars-atmosphere-equation-metric/>):
///
/// - T = −31 − 0.000998 h (°C) below 7000 m, −23.4 − 0.00222 h above, clamped at −273.1 °C;
/// - p = 0.699 exp(−0.00009 h) (kPa);
/// - ρ = p / (0.1921 (T + 273.1)) (kg/m³);
/// - ρ = 0 at and above `vacuum_above_m` (the seed: 100 km).
///
/// Temperatures are reported in kelvin as T + 273.1, the seed's conversion. The speed of sound
/// is √(γ R T) with the model's gas constant R = 192.1 J/(kg·K) and γ = 1.29 for the CO₂
/// atmosphere (NASA Glenn's value for Mars).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarsGlenn {
    /// Altitude from which the model is vacuum (m); `None` keeps the equations everywhere.
    pub vacuum_above_m: Option<f64>,
}

/// Where the two temperature branches meet (m): the temperature jumps by 0.95 K there.
const BRANCH_ALTITUDE_M: f64 = 7000.0;

/// Where the upper branch reaches −273.1 °C and the clamp starts (m): (273.1 − 23.4) / 0.00222.
/// Just below it the density p / (R T) grows without bound as T → 0, a defect of extending the
/// fit that far; the seed's 100 km vacuum cut avoids it.
const CLAMP_ALTITUDE_M: f64 = (273.1 - 23.4) / 0.00222;

impl MarsGlenn {
    /// The seed's configuration: vacuum above 100 km.
    pub const SEED: MarsGlenn = MarsGlenn {
        vacuum_above_m: Some(100e3),
    };
}

impl MarsGlenn {
    /// Temperature T + 273.1 (K, the seed's conversion) at `h` (m).
    #[inline]
    fn temperature_k(h: f64) -> f64 {
        let celsius = if h < BRANCH_ALTITUDE_M {
            -31.0 - 0.000998 * h
        } else {
            -23.4 - 0.00222 * h
        }
        .max(-273.1);
        celsius + 273.1
    }

    /// Pressure p = 0.699 exp(−0.00009 h) (kPa) at `h` (m).
    #[inline]
    fn pressure_kpa(h: f64) -> f64 {
        0.699 * (-0.00009 * h).exp()
    }

    /// Whether `h` (m) is at or above the vacuum cut.
    #[inline]
    fn is_vacuum(&self, h: f64) -> bool {
        self.vacuum_above_m.is_some_and(|top| h >= top)
    }

    /// ρ = p / (0.1921 T), 0 in the vacuum or at T ≤ 0 (kg/m³).
    #[inline]
    fn density_of(vacuum: bool, kpa: f64, temperature_k: f64) -> f64 {
        if vacuum || temperature_k <= 0.0 {
            0.0
        } else {
            kpa / (0.1921 * temperature_k)
        }
    }
}

impl Atmosphere for MarsGlenn {
    fn air(&self, altitude_m: f64) -> AirState {
        let h = altitude_m;
        let temperature_k = Self::temperature_k(h);
        let vacuum = self.is_vacuum(h);
        // In the vacuum the pressure is not read.
        let kpa = if vacuum { 0.0 } else { Self::pressure_kpa(h) };
        let density = Self::density_of(vacuum, kpa, temperature_k);
        AirState {
            temperature_k,
            pressure_pa: if vacuum { 0.0 } else { kpa * 1e3 },
            density_kg_m3: density,
            speed_of_sound_m_s: (MARS_GAMMA * MARS_GAS_CONSTANT * temperature_k.max(0.0)).sqrt(),
        }
    }

    /// The density alone, the same number as [`MarsGlenn::air`]'s: above the vacuum cut
    /// (most of an ascent's steps, whose dynamic pressure the flight tracks) without the
    /// exponential.
    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        let h = altitude_m;
        if self.is_vacuum(h) {
            return 0.0;
        }
        Self::density_of(false, Self::pressure_kpa(h), Self::temperature_k(h))
    }

    /// The branch switch at 7 km, the temperature clamp and the vacuum cut, those that lie
    /// below the cut.
    fn discontinuities_m(&self) -> Vec<f64> {
        let top = self.vacuum_above_m.unwrap_or(f64::INFINITY);
        let mut at: Vec<f64> = [BRANCH_ALTITUDE_M, CLAMP_ALTITUDE_M]
            .into_iter()
            .filter(|&h| h < top)
            .collect();
        at.extend(self.vacuum_above_m);
        at
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_density_alone_is_the_airs_to_the_bit() {
        // Through the branch switch, the vacuum cut (with and without one) and the clamp: the
        // shortcut density is the full air state's, bit for bit, and 0 from the cut up.
        let no_cut = MarsGlenn {
            vacuum_above_m: None,
        };
        let mut h = -500.0;
        while h < 120e3 {
            for model in [MarsGlenn::SEED, no_cut] {
                let full = model.air(h).density_kg_m3;
                assert_eq!(model.density_kg_m3(h).to_bits(), full.to_bits(), "{h} m");
            }
            h += 137.3;
        }
        for h in [7000.0, 100e3, CLAMP_ALTITUDE_M, 1e6] {
            for model in [MarsGlenn::SEED, no_cut] {
                let full = model.air(h).density_kg_m3;
                assert_eq!(model.density_kg_m3(h).to_bits(), full.to_bits(), "{h} m");
            }
        }
        assert_eq!(MarsGlenn::SEED.density_kg_m3(100e3), 0.0);
        assert!(MarsGlenn::SEED.density_kg_m3(99_999.0) > 0.0);
        // The scenario's model dispatches to the same number.
        let model = super::super::AtmosphereModel::MarsGlenn(MarsGlenn::SEED);
        for h in [0.0, 6999.0, 50e3, 100e3] {
            assert_eq!(model.density_kg_m3(h), MarsGlenn::SEED.air(h).density_kg_m3);
        }
    }

    #[test]
    fn glenn_surface_values_follow_the_equations() {
        // h = 0: T = −31 °C, p = 0.699 kPa, ρ = 0.699 / (0.1921 · 242.1) = 0.015030 kg/m³.
        let air = MarsGlenn::SEED.air(0.0);
        assert!((air.temperature_k - 242.1).abs() < 1e-12);
        assert!((air.pressure_pa - 699.0).abs() < 1e-9);
        assert!((air.density_kg_m3 - 0.699 / (0.1921 * 242.1)).abs() < 1e-15);
        assert!((air.density_kg_m3 - 0.015030).abs() < 5e-7);
    }

    #[test]
    fn glenn_upper_branch_and_vacuum_cut() {
        let h = 20e3_f64;
        let t = -23.4 - 0.00222 * h + 273.1;
        let rho = 0.699 * (-0.00009 * h).exp() / (0.1921 * t);
        assert!((MarsGlenn::SEED.density_kg_m3(h) - rho).abs() < 1e-16);
        assert_eq!(MarsGlenn::SEED.density_kg_m3(100e3), 0.0);
        assert!(MarsGlenn::SEED.density_kg_m3(99.9e3) > 0.0);
        // Without the cut the temperature clamp at −273.1 °C (above 112.5 km) gives no density.
        let open = MarsGlenn {
            vacuum_above_m: None,
        };
        assert!(open.density_kg_m3(105e3) > 0.0);
        assert_eq!(open.density_kg_m3(120e3), 0.0);
    }

    #[test]
    fn glenn_lists_its_jumps() {
        // The temperature jumps at 7 km: −37.986 °C below, −38.940 °C above.
        let below = MarsGlenn::SEED.air(7000.0 - 1e-9).temperature_k;
        let above = MarsGlenn::SEED.air(7000.0).temperature_k;
        assert!((below - above - 0.954).abs() < 1e-6, "{below} {above}");
        assert_eq!(MarsGlenn::SEED.discontinuities_m(), vec![7000.0, 100e3]);
        let open = MarsGlenn {
            vacuum_above_m: None,
        };
        let at = open.discontinuities_m();
        assert_eq!(at.len(), 2);
        assert!((at[1] - 112_477.477).abs() < 1e-3, "{at:?}");
        assert!(open.air(at[1] - 1.0).temperature_k > 0.0);
        assert_eq!(open.air(at[1] + 1e-6).density_kg_m3, 0.0);
    }

    #[test]
    fn glenn_pressure_and_speed_of_sound() {
        // h = 3 km (lower branch): T = −31 − 2.994 = −33.994 °C = 239.106 K,
        // p = 699 e^(−0.27) = 533.602 Pa, a = √(1.29 · 192.1 · 239.106) = 243.4186 m/s.
        let air = MarsGlenn::SEED.air(3000.0);
        assert!((air.temperature_k - 239.106).abs() < 1e-9);
        assert!((air.pressure_pa - 533.602_266_5).abs() < 1e-6);
        assert!((air.speed_of_sound_m_s - 243.418_608_1).abs() < 1e-6);
        // h = 20 km (upper branch): T = 205.3 K, a = 225.5553 m/s.
        let air = MarsGlenn::SEED.air(20e3);
        assert!((air.speed_of_sound_m_s - 225.555_287_5).abs() < 1e-6);
        // Above the cut: vacuum (no pressure either), but still a temperature.
        let air = MarsGlenn::SEED.air(150e3);
        assert_eq!(air.pressure_pa, 0.0);
        assert_eq!(air.density_kg_m3, 0.0);
        // Without the cut, above the clamp: 0 K, no sound.
        let open = MarsGlenn {
            vacuum_above_m: None,
        };
        assert_eq!(open.air(120e3).speed_of_sound_m_s, 0.0);
        assert!(open.air(120e3).pressure_pa > 0.0);
    }

    #[test]
    fn glenn_cut_at_a_jump_is_listed_once() {
        // A vacuum cut at the branch altitude: one discontinuity, not the same one twice.
        let cut = MarsGlenn {
            vacuum_above_m: Some(7000.0),
        };
        assert_eq!(cut.discontinuities_m(), vec![7000.0]);
        let low = MarsGlenn {
            vacuum_above_m: Some(5000.0),
        };
        assert_eq!(low.discontinuities_m(), vec![5000.0]);
    }
}
