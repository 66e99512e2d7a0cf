//! The central body: gravitational parameter, shape, rotation and gravity field.
//!
//! A body is data. The planet-centred inertial frame (PCI) has its z axis along the spin axis
//! (towards the north pole) and its x axis through the prime meridian at t = 0, so the body
//! rotates by `ω·t` about +z. A dated flight's inertial frame is the body's ICRF-aligned
//! equatorial frame of the epoch (x along the IAU node, [`crate::orientation`]): the prime
//! meridian is then at W(t₀) from x at t = 0 and the body rotates by W(t₀) + ω t. Its surface is the reference ellipsoid of equatorial radius `a` and
//! flattening `f` (a sphere when f = 0); geodetic coordinates on it live in [`crate::geodesy`].
//!
//! Presets, with their sources:
//!
//! | preset | μ (m³/s²) | a (km) | f | J2 | rotation |
//! |---|---|---|---|---|---|
//! | `mars_seed` | 4.28283e13 | 3396.19 | 0 | 0 | 88,560 s (the seed's solar day) |
//! | `mars` | 4.282837500e13 | 3396.19 | 0.005886008 | 1.956389e-3 | 88,642.66 s sidereal |
//! | `earth_wgs84` | 3.986004418e14 | 6378.137 | 1/298.257223563 | 1.082629821313e-3 | 7.292115e-5 rad/s |
//! | `moon` | 4.902800066e12 | 1737.4 | 0 | 2.03360e-4 | 27.321661 d sidereal |

use nalgebra::Vector3;

use crate::wind::Wind;

/// A rotating, gravitating planet or moon.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    /// Gravitational parameter μ = GM (m³/s²).
    pub gm_m3_s2: f64,
    /// Equatorial radius a (m): the semi-major axis of the reference ellipsoid and the reference
    /// radius of the J2 term.
    pub equatorial_radius_m: f64,
    /// Flattening f = (a − b) / a of the reference ellipsoid (b the polar radius); 0 for a
    /// sphere, on which every geodetic quantity is the spherical one.
    pub flattening: f64,
    /// Rotation rate about +z (rad/s), 2π / sidereal period.
    pub rotation_rate_rad_s: f64,
    /// Second zonal harmonic (dimensionless, unnormalised, referred to the equatorial radius).
    pub j2: f64,
    pub gravity_model: GravityModel,
    /// Angle of the prime meridian from the inertial x axis at t = 0 (rad): W(t₀) of the IAU
    /// model for a dated flight ([`crate::orientation`]), 0 for an undated one, whose inertial
    /// x axis is the prime meridian at t = 0.
    pub prime_meridian_at_t0_rad: f64,
    /// The air's motion relative to the rotating planet (still in every preset).
    pub wind: Wind,
}

/// The shape of the gravity field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GravityModel {
    /// Central field of μ plus the body's J2 term (the point-mass field when `j2 = 0`).
    Central,
    /// Central field of μ alone, whatever the body's J2.
    PointMass,
    /// The same acceleration everywhere (m/s², PCI): the flat-planet field of analytic checks.
    Uniform(Vector3<f64>),
}

/// Names of the built-in bodies, for [`Body::preset`].
pub const PRESETS: [&str; 4] = ["mars_seed", "mars", "earth_wgs84", "moon"];

impl Body {
    /// The seed's Mars: μ = 4.28283e13 m³/s², R = 3396.19 km, one rotation per 88,560 s (the
    /// seed takes the solar day as the rotation period), a sphere without J2. Source: the seed
    /// paper, section III.
    pub fn mars_seed() -> Body {
        Body {
            name: "mars_seed".to_string(),
            gm_m3_s2: 4.28283e13,
            equatorial_radius_m: 3396.19e3,
            flattening: 0.0,
            rotation_rate_rad_s: 2.0 * std::f64::consts::PI / 88_560.0,
            j2: 0.0,
            gravity_model: GravityModel::Central,
            prime_meridian_at_t0_rad: 0.0,
            wind: Wind::Still,
        }
    }

    /// Mars as currently measured.
    ///
    /// - μ = 42,828.3750 km³/s² and J2 = −√5 C̄20 = 1.956608e-3 at 3396.0 km, from the MRO120D
    ///   gravity field (Konopliv et al. 2016, *Icarus* 274, 253–260; PDS `jgmro_120d_sha.tab`),
    ///   here referred to the equatorial radius: J2 = 1.956608e-3 · (3396.0 / 3396.19)².
    /// - Equatorial radius 3396.19 km and polar radius 3376.20 km (IAU WGCCRE 2015, Archinal et
    ///   al. 2018, *Celest. Mech. Dyn. Astr.* 130:22), so f = 19.99 / 3396.19.
    /// - Rotation: the IAU prime-meridian rate W = 350.89198226°/day, a sidereal period of
    ///   88,642.66 s.
    pub fn mars() -> Body {
        let a_km = 3396.19;
        Body {
            name: "mars".to_string(),
            gm_m3_s2: 4.282_837_50e13,
            equatorial_radius_m: a_km * 1e3,
            flattening: (a_km - 3376.20) / a_km,
            rotation_rate_rad_s: 350.891_982_26_f64.to_radians() / 86_400.0,
            j2: 1.956_608e-3 * (3396.0 / a_km) * (3396.0 / a_km),
            gravity_model: GravityModel::Central,
            prime_meridian_at_t0_rad: 0.0,
            wind: Wind::Still,
        }
    }

    /// The Earth of WGS 84 (NIMA TR8350.2, 3rd ed., and NGA.STND.0036 for EGM2008): a =
    /// 6378.137 km, 1/f = 298.257223563, μ = 3.986004418e14 m³/s², ω = 7.292115e-5 rad/s, J2 =
    /// −√5 C̄20 = 1.082629821313e-3 (C̄20 = −4.84166774985e-4).
    pub fn earth_wgs84() -> Body {
        Body {
            name: "earth_wgs84".to_string(),
            gm_m3_s2: 3.986_004_418e14,
            equatorial_radius_m: 6_378_137.0,
            flattening: 1.0 / 298.257_223_563,
            rotation_rate_rad_s: 7.292_115e-5,
            j2: 1.082_629_821_313e-3,
            gravity_model: GravityModel::Central,
            prime_meridian_at_t0_rad: 0.0,
            wind: Wind::Still,
        }
    }

    /// The Moon: μ = 4902.800066 km³/s² (JPL DE430, Folkner et al. 2014, IPN PR 42-196), the IAU
    /// mean radius 1737.4 km as a sphere (Archinal et al. 2018), J2 = 2.0322e-4 at 1738.0 km from
    /// the GRAIL field GL0660B (Konopliv et al. 2013, *JGR Planets* 118) referred to 1737.4 km,
    /// and the synchronous sidereal rotation W = 13.17635815°/day (27.321661 days).
    pub fn moon() -> Body {
        let a_km = 1737.4;
        Body {
            name: "moon".to_string(),
            gm_m3_s2: 4.902_800_066e12,
            equatorial_radius_m: a_km * 1e3,
            flattening: 0.0,
            rotation_rate_rad_s: 13.176_358_15_f64.to_radians() / 86_400.0,
            j2: 2.0322e-4 * (1738.0 / a_km) * (1738.0 / a_km),
            gravity_model: GravityModel::Central,
            prime_meridian_at_t0_rad: 0.0,
            wind: Wind::Still,
        }
    }

    /// A built-in body by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Option<Body> {
        match name {
            "mars_seed" => Some(Body::mars_seed()),
            "mars" => Some(Body::mars()),
            "earth_wgs84" => Some(Body::earth_wgs84()),
            "moon" => Some(Body::moon()),
            _ => None,
        }
    }

    /// Whether the surface is a sphere (f = 0).
    pub fn is_spherical(&self) -> bool {
        self.flattening == 0.0
    }

    /// Polar radius b = a (1 − f) (m).
    pub fn polar_radius_m(&self) -> f64 {
        self.equatorial_radius_m * (1.0 - self.flattening)
    }

    /// Angular velocity vector of the body in the PCI frame (rad/s).
    pub fn angular_velocity(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rotation_rate_rad_s)
    }

    /// Rotation period (s).
    pub fn rotation_period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.rotation_rate_rad_s
    }

    /// Point-mass gravity at the surface, μ/R² (m/s²).
    pub fn surface_gravity_m_s2(&self) -> f64 {
        self.gm_m3_s2 / (self.equatorial_radius_m * self.equatorial_radius_m)
    }

    /// Height above the surface of an inertial position (m): the geodetic height above the
    /// reference ellipsoid, which on a sphere is |r| − R. The ellipsoid is symmetric about the
    /// spin axis, so the height needs no time.
    pub fn altitude_m(&self, r: &Vector3<f64>) -> f64 {
        if self.is_spherical() {
            return r.norm() - self.equatorial_radius_m;
        }
        self.geodetic_latitude_and_height(r).1
    }

    /// Gravitational acceleration at PCI position `r` (m/s²): −μ r/|r|³, plus the J2 term
    /// (Vallado, *Fundamentals of Astrodynamics*, eq. 8-30) in the central model when `j2 ≠ 0`.
    #[inline]
    pub fn gravity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let with_j2 = match self.gravity_model {
            GravityModel::Uniform(g) => return g,
            GravityModel::PointMass => false,
            GravityModel::Central => self.j2 != 0.0,
        };
        let r2 = r.norm_squared();
        let rn = r2.sqrt();
        let point = -self.gm_m3_s2 / (r2 * rn) * r;
        if !with_j2 {
            return point;
        }
        let re = self.equatorial_radius_m;
        let k = -1.5 * self.j2 * self.gm_m3_s2 * re * re / (r2 * r2 * rn);
        let zz = 5.0 * r.z * r.z / r2;
        point + k * Vector3::new(r.x * (1.0 - zz), r.y * (1.0 - zz), r.z * (3.0 - zz))
    }

    /// Inertial velocity of the surface point below `r`: ω × r_s with r_s the foot of the
    /// ellipsoid normal through `r` (on a sphere R r̂) (m/s). This is the seed's "surface velocity
    /// under the vehicle", which only the seed's gravity-turn law subtracts
    /// ([`crate::guidance::seed`]); every air quantity uses [`Body::air_relative_velocity`].
    pub fn surface_velocity_below(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.angular_velocity().cross(&self.surface_point_below(r))
    }

    /// Velocity of the co-rotating atmosphere at `r`: ω × r (m/s).
    pub fn atmosphere_velocity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.angular_velocity().cross(r)
    }

    /// Velocity relative to the rotating planet at PCI position `r` of inertial velocity `v`:
    /// v − ω × r (m/s), the kinematic velocity in the planet-fixed frame (the NED columns).
    #[inline]
    pub fn planet_relative_velocity(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        v - self.atmosphere_velocity(r)
    }

    /// The one air-relative velocity, v − ω × r − w (m/s): the air co-rotates with the planet
    /// at the vehicle's own position (ω × r) and moves over it with the wind w, given in the
    /// local North-East-Down axes at the geodetic height ([`Body::wind`]). Dynamic pressure,
    /// Mach number, drag, the throttle's Q limit and the air speed and air flight-path angle
    /// columns all take it from here. In still air it is [`Body::planet_relative_velocity`].
    #[inline]
    pub fn air_relative_velocity(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let relative = self.planet_relative_velocity(r, v);
        if self.wind.is_still() {
            return relative;
        }
        relative - self.wind_velocity(r)
    }

    /// The wind at PCI position `r` (m/s, PCI): the NED wind at the geodetic height there,
    /// turned into PCI axes (zero in still air).
    pub fn wind_velocity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        if self.wind.is_still() {
            return Vector3::zeros();
        }
        let rho_squared = r.x * r.x + r.y * r.y;
        if self.is_spherical() && rho_squared > 0.0 {
            // On a sphere the NED axes without trigonometry (the rigid body reads the wind at
            // every evaluation): east = (−y, x, 0)/ρ, north = (−z x, −z y, ρ²)/(ρ |r|),
            // down = −r/|r|, the columns of `ned_rotation`'s transpose; the height |r| − R
            // from the same |r| (`altitude_m`'s on a sphere), ρ a square root, not `hypot`.
            let rn = r.norm();
            let w = self.wind.ned_m_s(rn - self.equatorial_radius_m);
            let rho = rho_squared.sqrt();
            let (east, north) = (w.y / rho, w.x / (rho * rn));
            return Vector3::new(
                -east * r.y - north * r.z * r.x - w.z * r.x / rn,
                east * r.x - north * r.z * r.y - w.z * r.y / rn,
                north * rho * rho - w.z * r.z / rn,
            );
        }
        let w = self.wind.ned_m_s(self.altitude_m(r));
        self.ned_rotation(r).transpose() * w
    }

    /// Rotation angle of the body at time `t` (rad): W(t₀) + ω t, the angle of the prime
    /// meridian from the inertial x axis (ω t exactly for an undated flight).
    pub fn rotation_angle_rad(&self, t: f64) -> f64 {
        let turned = self.rotation_rate_rad_s * t;
        if self.prime_meridian_at_t0_rad == 0.0 {
            turned
        } else {
            turned + self.prime_meridian_at_t0_rad
        }
    }

    /// Planet-fixed coordinates at t = 0 of an inertial vector (the vector itself when
    /// undated).
    pub fn inertial_to_fixed_at_t0(&self, x: &Vector3<f64>) -> Vector3<f64> {
        if self.prime_meridian_at_t0_rad == 0.0 {
            *x
        } else {
            self.inertial_to_fixed(0.0, x)
        }
    }

    /// Inertial coordinates at t = 0 of a planet-fixed vector. For an undated flight the two
    /// frames coincide at t = 0 and the vector is returned as it is, bit for bit.
    pub fn fixed_at_t0_to_inertial(&self, x: &Vector3<f64>) -> Vector3<f64> {
        if self.prime_meridian_at_t0_rad == 0.0 {
            *x
        } else {
            self.fixed_to_inertial(0.0, x)
        }
    }

    /// Planet-fixed coordinates of an inertial vector at time `t` (rotation by −ω t about z).
    pub fn inertial_to_fixed(&self, t: f64, x: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = self.rotation_angle_rad(t).sin_cos();
        Vector3::new(c * x.x + s * x.y, -s * x.x + c * x.y, x.z)
    }

    /// Inertial coordinates of a planet-fixed vector at time `t` (rotation by +ω t about z).
    pub fn fixed_to_inertial(&self, t: f64, x: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = self.rotation_angle_rad(t).sin_cos();
        Vector3::new(c * x.x - s * x.y, s * x.x + c * x.y, x.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spherical_wind_is_the_ned_wind_turned_by_ned_rotation() {
        // The trigonometry-free NED axes of `wind_velocity` on a sphere against the rotation
        // of `ned_rotation` (latitude and longitude by atan2, axes by sin/cos), to 1e-12 m/s.
        let mut mars = Body::mars_seed();
        let w = Vector3::new(7.0, -25.0, 3.0);
        mars.wind = Wind::Constant(w);
        for r in [
            Vector3::new(3.4e6, 1.0e5, -2.0e5),
            Vector3::new(-1.2e6, 2.9e6, 1.5e6),
            Vector3::new(1.0e3, -2.0e3, -3.5e6),
        ] {
            let expected = mars.ned_rotation(&r).transpose() * w;
            let got = mars.wind_velocity(&r);
            assert!((got - expected).norm() < 1e-12, "{got} vs {expected}");
        }
    }

    #[test]
    fn seed_surface_speed_is_the_seed_value() {
        // The seed: v_surf = 2π R / 88560 = 240.95 m/s.
        let mars = Body::mars_seed();
        let v = mars.surface_velocity_below(&Vector3::new(0.0, mars.equatorial_radius_m, 0.0));
        let expected = 2.0 * std::f64::consts::PI * 3396.19e3 / 88_560.0;
        assert!((v.norm() - expected).abs() < 1e-9);
        assert!((v.norm() - 240.95).abs() < 0.005);
    }

    #[test]
    fn fixed_and_inertial_are_inverse_rotations() {
        let mars = Body::mars_seed();
        let x = Vector3::new(1.0, -2.0, 3.0);
        let back = mars.fixed_to_inertial(1234.5, &mars.inertial_to_fixed(1234.5, &x));
        assert!((back - x).norm() < 1e-14);
    }

    #[test]
    fn j2_gravity_matches_the_potential_gradient() {
        // Central difference of U = μ/r (1 − J2 (R/r)² (3 sin²φ − 1)/2) against the closed form.
        let body = Body {
            j2: 1.96045e-3,
            ..Body::mars_seed()
        };
        let potential = |r: &Vector3<f64>| {
            let rn = r.norm();
            let s = r.z / rn;
            let re = body.equatorial_radius_m;
            body.gm_m3_s2 / rn * (1.0 - body.j2 * (re / rn).powi(2) * (3.0 * s * s - 1.0) / 2.0)
        };
        let r = Vector3::new(2.1e6, -1.7e6, 2.3e6);
        let h = 1.0;
        let mut grad = Vector3::zeros();
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = h;
            grad[i] = (potential(&(r + e)) - potential(&(r - e))) / (2.0 * h);
        }
        let g = body.gravity(&r);
        assert!((g - grad).norm() / g.norm() < 1e-8, "{g} vs {grad}");
    }
}
