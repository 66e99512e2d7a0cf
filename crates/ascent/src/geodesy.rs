//! Geodetic coordinates on a body's reference ellipsoid, the local North-East-Down frame and
//! surface distances.
//!
//! Geodetic latitude φ is the angle between the ellipsoid normal and the equator, height h the
//! distance along that normal: a point at (φ, λ, h) sits at
//!
//! ```text
//! x = (N + h) cos φ cos λ,   y = (N + h) cos φ sin λ,   z = (N (1 − e²) + h) sin φ
//! N = a / √(1 − e² sin² φ),  e² = f (2 − f)
//! ```
//!
//! in planet-fixed coordinates. The inverse (Cartesian to geodetic) and the geodesics are those of
//! the `geo3d` crate: Vermeille's closed form with Karney's refinements and one correction step
//! (nanometre accuracy from the centre to far above the surface), and Karney's geodesic
//! algorithm. On a sphere (f = 0) every function here reduces to the spherical formula, computed
//! directly so that the seed's numbers stay bit for bit.
//!
//! The ellipsoid is symmetric about the spin axis, so latitude, height and the NED axes of a
//! point can be computed from its PCI coordinates at any time; only the longitude turns with
//! the body.

use nalgebra::{Matrix3, Vector3};

use crate::body::Body;

/// A point given by geodetic latitude, longitude (east positive) and height above the reference
/// ellipsoid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub height_m: f64,
}

impl Geodetic {
    fn to_geo3d(self) -> geo3d::Geodetic {
        geo3d::Geodetic::new(
            self.latitude_rad.to_degrees(),
            self.longitude_rad.to_degrees(),
            self.height_m,
        )
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap_pi(angle: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let x = angle.rem_euclid(tau);
    if x > std::f64::consts::PI { x - tau } else { x }
}

/// Unit vectors north, east and down at geodetic latitude `lat` and longitude `lon`, in the
/// frame the longitude is measured in (rows of the frame → NED rotation).
pub fn ned_axes(lat: f64, lon: f64) -> Matrix3<f64> {
    let (sin_lat, cos_lat) = lat.sin_cos();
    let (sin_lon, cos_lon) = lon.sin_cos();
    Matrix3::new(
        -sin_lat * cos_lon,
        -sin_lat * sin_lon,
        cos_lat,
        -sin_lon,
        cos_lon,
        0.0,
        -cos_lat * cos_lon,
        -cos_lat * sin_lon,
        -sin_lat,
    )
}

impl Body {
    fn ellipsoid(&self) -> geo3d::Ellipsoid {
        geo3d::Ellipsoid::new(self.equatorial_radius_m, self.flattening)
    }

    /// Planet-fixed position of a geodetic point (m).
    pub fn geodetic_to_fixed(&self, g: &Geodetic) -> Vector3<f64> {
        if self.is_spherical() {
            let (sin_lat, cos_lat) = g.latitude_rad.sin_cos();
            let (sin_lon, cos_lon) = g.longitude_rad.sin_cos();
            let up = Vector3::new(cos_lat * cos_lon, cos_lat * sin_lon, sin_lat);
            return (self.equatorial_radius_m + g.height_m) * up;
        }
        let e = self.ellipsoid().to_ecef(g.to_geo3d());
        Vector3::new(e.x, e.y, e.z)
    }

    /// Geodetic coordinates of a planet-fixed position.
    pub fn fixed_to_geodetic(&self, x: &Vector3<f64>) -> Geodetic {
        let (latitude_rad, height_m) = self.geodetic_latitude_and_height(x);
        Geodetic {
            latitude_rad,
            longitude_rad: x.y.atan2(x.x),
            height_m,
        }
    }

    /// Geodetic latitude (rad) and height (m) of a position, planet-fixed or PCI alike.
    pub fn geodetic_latitude_and_height(&self, r: &Vector3<f64>) -> (f64, f64) {
        if self.is_spherical() {
            let rho = r.x.hypot(r.y);
            return (r.z.atan2(rho), r.norm() - self.equatorial_radius_m);
        }
        let g = self
            .ellipsoid()
            .to_geodetic(geo3d::Ecef::new(r.x, r.y, r.z));
        (g.lat_deg.to_radians(), g.height_m)
    }

    /// Geodetic coordinates at time `t` of a PCI position (longitude planet-fixed, in (−π, π]).
    pub fn geodetic_at(&self, t: f64, r: &Vector3<f64>) -> Geodetic {
        let (latitude_rad, height_m) = self.geodetic_latitude_and_height(r);
        Geodetic {
            latitude_rad,
            longitude_rad: wrap_pi(r.y.atan2(r.x) - self.rotation_angle_rad(t)),
            height_m,
        }
    }

    /// PCI position at time `t` of a geodetic point.
    pub fn inertial_position(&self, t: f64, g: &Geodetic) -> Vector3<f64> {
        self.fixed_to_inertial(t, &self.geodetic_to_fixed(g))
    }

    /// Outward unit normal of the ellipsoid through a position (the local geodetic "up"), in the
    /// frame of `r`.
    pub fn geodetic_up(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let (lat, _) = self.geodetic_latitude_and_height(r);
        let lon = r.y.atan2(r.x);
        -ned_axes(lat, lon).row(2).transpose()
    }

    /// The point of the surface below `r`: the foot of the ellipsoid normal through it (on a
    /// sphere R r̂), in the frame of `r`.
    pub fn surface_point_below(&self, r: &Vector3<f64>) -> Vector3<f64> {
        if self.is_spherical() {
            return self.equatorial_radius_m * r.normalize();
        }
        let (lat, h) = self.geodetic_latitude_and_height(r);
        let lon = r.y.atan2(r.x);
        r + h * ned_axes(lat, lon).row(2).transpose()
    }

    /// Rotation from PCI to the local North-East-Down axes at a PCI position.
    pub fn ned_rotation(&self, r: &Vector3<f64>) -> Matrix3<f64> {
        let (lat, _) = self.geodetic_latitude_and_height(r);
        ned_axes(lat, r.y.atan2(r.x))
    }

    /// Velocity relative to the rotating planet, v − ω × r, in North-East-Down components at the
    /// vehicle's position (m/s): what a flight simulator of the planet-fixed frame reports.
    pub fn velocity_ned(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        self.ned_rotation(r) * self.planet_relative_velocity(r, v)
    }

    /// PCI velocity at PCI position `r` of a velocity given relative to the planet in NED
    /// components: v = ω × r + Rᵀ v_ned.
    pub fn velocity_from_ned(&self, r: &Vector3<f64>, v_ned: &Vector3<f64>) -> Vector3<f64> {
        self.angular_velocity().cross(r) + self.ned_rotation(r).transpose() * v_ned
    }

    /// Length of the shortest path along the surface between two points (m): the geodesic of the
    /// ellipsoid (Karney's algorithm), on a sphere R times the central angle. Heights are
    /// ignored.
    pub fn surface_distance_m(&self, a: &Geodetic, b: &Geodetic) -> f64 {
        if self.is_spherical() {
            let up = |g: &Geodetic| {
                self.geodetic_to_fixed(&Geodetic {
                    height_m: 0.0,
                    ..*g
                })
            };
            let (ua, ub) = (up(a).normalize(), up(b).normalize());
            return self.equatorial_radius_m * ua.cross(&ub).norm().atan2(ua.dot(&ub));
        }
        self.ellipsoid()
            .geodesic_inverse(a.to_geo3d(), b.to_geo3d())
            .map_or(f64::NAN, |g| g.distance_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    #[test]
    fn wgs84_point_has_the_published_cartesian_coordinates() {
        // The NGS/NOAA example of geodetic → ECEF on WGS 84 (checked against the closed form):
        // φ = 0, λ = 0, h = 9144 m is x = a + h; the pole at h = 0 is z = b = 6356752.314245 m.
        let earth = Body::earth_wgs84();
        let x = earth.geodetic_to_fixed(&Geodetic {
            latitude_rad: 0.0,
            longitude_rad: 0.0,
            height_m: 9144.0,
        });
        assert!((x - Vector3::new(6_387_281.0, 0.0, 0.0)).norm() < 1e-9);
        let pole = earth.geodetic_to_fixed(&Geodetic {
            latitude_rad: deg(90.0),
            longitude_rad: 0.0,
            height_m: 0.0,
        });
        assert!((pole.z - 6_356_752.314_245).abs() < 1e-6, "{}", pole.z);
        // At 45° the prime-vertical formula by hand.
        let (a, f) = (6_378_137.0, 1.0 / 298.257_223_563);
        let e2 = f * (2.0 - f);
        let phi = deg(45.0);
        let n = a / (1.0 - e2 * phi.sin().powi(2)).sqrt();
        let g = Geodetic {
            latitude_rad: phi,
            longitude_rad: deg(30.0),
            height_m: 1000.0,
        };
        let x = earth.geodetic_to_fixed(&g);
        let want = Vector3::new(
            (n + 1000.0) * phi.cos() * deg(30.0).cos(),
            (n + 1000.0) * phi.cos() * deg(30.0).sin(),
            (n * (1.0 - e2) + 1000.0) * phi.sin(),
        );
        assert!((x - want).norm() < 1e-8);
    }

    #[test]
    fn geodetic_round_trips_on_an_ellipsoid() {
        let mars = Body::mars();
        for (lat, lon, h) in [
            (18.4, 77.5, 0.0),
            (-63.0, -170.0, 250e3),
            (89.9, 10.0, 5e3),
            (0.0, 180.0, -2e3),
        ] {
            let g = Geodetic {
                latitude_rad: deg(lat),
                longitude_rad: deg(lon),
                height_m: h,
            };
            let back = mars.fixed_to_geodetic(&mars.geodetic_to_fixed(&g));
            assert!((back.latitude_rad - g.latitude_rad).abs() < 1e-14, "{lat}");
            assert!(wrap_pi(back.longitude_rad - g.longitude_rad).abs() < 1e-14);
            assert!((back.height_m - h).abs() < 1e-8, "{}", back.height_m - h);
        }
    }

    #[test]
    fn the_normal_points_along_the_height_gradient() {
        // Moving along the geodetic up by δ raises the height by δ and keeps the latitude.
        let mars = Body::mars();
        let r = mars.geodetic_to_fixed(&Geodetic {
            latitude_rad: deg(40.0),
            longitude_rad: deg(-20.0),
            height_m: 3000.0,
        });
        let up = mars.geodetic_up(&r);
        let (lat0, h0) = mars.geodetic_latitude_and_height(&r);
        let (lat1, h1) = mars.geodetic_latitude_and_height(&(r + 10.0 * up));
        assert!((h1 - h0 - 10.0).abs() < 1e-8);
        assert!((lat1 - lat0).abs() < 1e-15);
        // The foot of the normal is on the surface.
        let foot = mars.surface_point_below(&r);
        assert!(mars.altitude_m(&foot).abs() < 1e-8);
        assert!(((r - foot).norm() - 3000.0).abs() < 1e-8);
    }

    #[test]
    fn ned_velocity_round_trips_and_rest_is_corotation() {
        let earth = Body::earth_wgs84();
        let r = earth.inertial_position(
            120.0,
            &Geodetic {
                latitude_rad: deg(28.5),
                longitude_rad: deg(-80.6),
                height_m: 10.0,
            },
        );
        let v_ned = Vector3::new(100.0, -250.0, 30.0);
        let v = earth.velocity_from_ned(&r, &v_ned);
        assert!((earth.velocity_ned(&r, &v) - v_ned).norm() < 1e-11);
        let rest = earth.velocity_from_ned(&r, &Vector3::zeros());
        assert!((rest - earth.angular_velocity().cross(&r)).norm() < 1e-12);
        // Down is towards the inside: r · down < 0, and north has a positive z.
        let m = earth.ned_rotation(&r);
        assert!(m.row(2).transpose().dot(&r) < 0.0 && m[(0, 2)] > 0.0);
        assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-15);
    }

    #[test]
    fn surface_distance_is_the_geodesic() {
        // A quarter of the equator is a·π/2 on any ellipsoid; a quarter meridian of WGS 84 is
        // 10,001,965.729 m (the meridian quadrant, NIMA TR8350.2).
        let earth = Body::earth_wgs84();
        let at = |lat: f64, lon: f64| Geodetic {
            latitude_rad: deg(lat),
            longitude_rad: deg(lon),
            height_m: 0.0,
        };
        let q = earth.surface_distance_m(&at(0.0, 0.0), &at(0.0, 90.0));
        assert!((q - 6_378_137.0 * std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        let m = earth.surface_distance_m(&at(0.0, 0.0), &at(90.0, 0.0));
        assert!((m - 10_001_965.729).abs() < 1e-3, "{m}");
        // On the seed's sphere: R times the central angle.
        let mars = Body::mars_seed();
        let d = mars.surface_distance_m(&at(0.0, 0.0), &at(0.0, 1.0));
        assert!((d - 3396.19e3 * deg(1.0)).abs() < 1e-6);
    }
}
