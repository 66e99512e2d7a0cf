//! The launch site and the launch-aligned inertial frame.
//!
//! The launch frame is inertial, centred on the body and frozen at lift-off: x along the launch
//! azimuth (horizontal), y along the pad's vertical (the ellipsoid normal; on a sphere the line
//! from the centre through the pad), z = x × y. For the seed's equatorial launch due east it is
//! exactly the seed's frame: the vehicle starts at (0, R, 0) with velocity (ωR, 0, 0), and z
//! points to the south pole.
//!
//! The *launch plane* is the plane through the body's centre that contains the pad and the
//! launch azimuth; guidance laws that fly "in plane" steer in it.

use nalgebra::{Matrix3, Vector3};

use crate::body::Body;
use crate::geodesy::Geodetic;

/// Where and in which direction the vehicle lifts off.
#[derive(Clone, Debug, PartialEq)]
pub struct LaunchSite {
    /// Geodetic latitude (rad).
    pub latitude_rad: f64,
    /// Longitude, east positive (rad).
    pub longitude_rad: f64,
    /// Geodetic height of the pad above the reference ellipsoid (m).
    pub altitude_m: f64,
    /// Launch azimuth, clockwise from north (rad): π/2 is due east.
    pub azimuth_rad: f64,
}

impl LaunchSite {
    /// The pad as a geodetic point.
    pub fn geodetic(&self) -> Geodetic {
        Geodetic {
            latitude_rad: self.latitude_rad,
            longitude_rad: self.longitude_rad,
            height_m: self.altitude_m,
        }
    }

    /// The seed's site: on the equator, launching due east.
    pub fn seed() -> LaunchSite {
        LaunchSite {
            latitude_rad: 0.0,
            longitude_rad: 0.0,
            altitude_m: 0.0,
            azimuth_rad: std::f64::consts::FRAC_PI_2,
        }
    }
}

/// Where the flight starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InitialCondition {
    /// At rest on the rotating surface at the launch site (a lift-off).
    Pad,
    /// A given state at t = 0 (PCI position, m, and inertial velocity, m/s); the launch site is
    /// then the point below it.
    State {
        position_m: Vector3<f64>,
        velocity_m_s: Vector3<f64>,
    },
}

/// The launch-aligned inertial frame, as unit vectors in PCI coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct LaunchFrame {
    /// Horizontal, along the launch azimuth, at lift-off.
    pub downrange: Vector3<f64>,
    /// The pad's vertical at lift-off (the ellipsoid normal, geodetic up).
    pub up: Vector3<f64>,
    /// downrange × up (for a launch due east from the equator: the south pole).
    pub cross: Vector3<f64>,
    /// Position of the pad at lift-off (PCI, m).
    pub site_position: Vector3<f64>,
    /// Geodetic height of the pad above the reference ellipsoid (m): where the seed's laws put
    /// the ground (for a given initial state, the height of the point it starts at).
    pub site_height_m: f64,
    /// Unit normal of the launch plane, computed once (guidance asks for it at every step).
    normal: Vector3<f64>,
}

impl LaunchFrame {
    /// The frame of a site on `body` at lift-off (t = 0).
    pub fn new(body: &Body, site: &LaunchSite) -> LaunchFrame {
        let (sin_lat, cos_lat) = site.latitude_rad.sin_cos();
        let (sin_lon, cos_lon) = site.longitude_rad.sin_cos();
        let up = Vector3::new(cos_lat * cos_lon, cos_lat * sin_lon, sin_lat);
        let east = Vector3::new(-sin_lon, cos_lon, 0.0);
        let north = Vector3::new(-sin_lat * cos_lon, -sin_lat * sin_lon, cos_lat);
        let (sin_az, cos_az) = site.azimuth_rad.sin_cos();
        let downrange = cos_az * north + sin_az * east;
        let site_position = body.geodetic_to_fixed(&site.geodetic());
        LaunchFrame {
            downrange,
            up,
            cross: downrange.cross(&up),
            site_position,
            site_height_m: site.altitude_m,
            normal: site_position.cross(&downrange).normalize(),
        }
    }

    /// Normal of the launch plane (through the centre, the pad and the azimuth) in the sense of
    /// the angular momentum of a flight along it. On a sphere it is −z of the frame.
    pub fn plane_normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// Rotation from PCI to launch-frame coordinates.
    pub fn pci_to_launch(&self) -> Matrix3<f64> {
        Matrix3::from_rows(&[
            self.downrange.transpose(),
            self.up.transpose(),
            self.cross.transpose(),
        ])
    }

    /// Launch-frame coordinates of a PCI vector.
    pub fn to_launch(&self, x: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(self.downrange.dot(x), self.up.dot(x), self.cross.dot(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_site_gives_the_seed_initial_state() {
        // The seed: r0 = (0, R, 0), v0 = (ωR, 0, 0) in its frame.
        let mars = Body::mars_seed();
        let frame = LaunchFrame::new(&mars, &LaunchSite::seed());
        let r0 = frame.site_position;
        let v0 = mars.angular_velocity().cross(&r0);
        let r = frame.to_launch(&r0);
        let v = frame.to_launch(&v0);
        let big_r = mars.equatorial_radius_m;
        assert!(r.x.abs() < 1e-9 && (r.y - big_r).abs() < 1e-9 && r.z.abs() < 1e-9);
        assert!((v.x - mars.rotation_rate_rad_s * big_r).abs() < 1e-12);
        assert!(v.y.abs() < 1e-12 && v.z.abs() < 1e-12);
        // z of the seed's frame points to the south pole.
        assert!((frame.cross - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    }

    #[test]
    fn launch_frame_is_orthonormal_and_right_handed() {
        let mars = Body::mars_seed();
        let site = LaunchSite {
            latitude_rad: 0.3,
            longitude_rad: 1.3,
            altitude_m: 100.0,
            azimuth_rad: 0.7,
        };
        let m = LaunchFrame::new(&mars, &site).pci_to_launch();
        assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-15);
        assert!((m.determinant() - 1.0).abs() < 1e-15);
    }
}
