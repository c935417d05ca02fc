//! Cameras: image-plane positions to world rays.
//!
//! ```pov
//! camera { location <0,2,-5> look_at <0,0,0> angle 60 }
//! camera { orthographic location <0,0,-10> right 8*x up 6*y }
//! ```
//!
//! The front end has already applied every camera modifier, so `direction`,
//! `right` and `up` are final. As in POV-Ray, the full image spans one
//! `right` vector horizontally and one `up` vector vertically, centred on
//! `direction`; image row 0 is at the top (`+up`).

use crate::math::Ray;
use glam::DVec3;
use scene::{Camera, CameraKind};

#[derive(Clone, Debug)]
pub struct PreparedCamera {
    kind: CameraKind,
    location: DVec3,
    direction: DVec3,
    right: DVec3,
    up: DVec3,
    width: f64,
    height: f64,
}

impl PreparedCamera {
    pub fn new(c: &Camera, width: u32, height: u32) -> Self {
        PreparedCamera {
            kind: c.kind,
            location: c.location,
            direction: c.direction,
            right: c.right,
            up: c.up,
            width: width as f64,
            height: height as f64,
        }
    }

    /// The ray through image position (`x`, `y`) in pixels, where (0, 0) is
    /// the top-left corner of the image and pixel centres are at `i + 0.5`.
    pub fn ray(&self, x: f64, y: f64) -> Option<Ray> {
        let u = x / self.width - 0.5;
        let v = 0.5 - y / self.height;
        match self.kind {
            CameraKind::Orthographic => {
                let origin = self.location + self.right * u + self.up * v;
                Some(Ray::new(origin, self.direction.normalize()))
            }
            _ => {
                let d = self.direction + self.right * u + self.up * v;
                let len = d.length();
                (len > 0.0).then(|| Ray::new(self.location, d / len))
            }
        }
    }
}
