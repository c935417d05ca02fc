//! `plane { <Normal>, Distance }`: the surface `N·p = Distance` for the unit
//! normal `N = Normal/|Normal|` (POV-Ray normalises the normal, so the plane
//! lies `Distance` units from the origin along it). The inside is the half
//! space the normal points away from; the plane is unbounded.

use glam::{DVec2, DVec3};

use super::LocalHit;
use crate::math::Ray;

#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    /// Unit length.
    pub normal: DVec3,
    pub distance: f64,
}

impl Plane {
    pub fn new(normal: DVec3, distance: f64) -> Self {
        Plane {
            normal: normal.normalize_or(DVec3::Y),
            distance,
        }
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        out.extend(self.nearest(ray, t_min, t_max));
    }

    /// The crossing in `(t_min, t_max)`, if any.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let t = self.crossing(ray, t_min, t_max)?;
        Some(self.hit_at(ray, t))
    }

    /// The hit at a crossing `t` that [`Plane::crossing`] found.
    #[inline]
    pub(crate) fn hit_at(&self, ray: &Ray, t: f64) -> LocalHit {
        LocalHit::new(t, self.normal, Self::uv(ray.at(t)))
    }

    /// The parameter of the crossing in `(t_min, t_max)`, if any: the test
    /// that [`Plane::nearest`] makes, for callers that need only whether
    /// there is one.
    #[inline]
    pub fn crossing(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let denom = self.normal.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = (self.distance - self.normal.dot(ray.origin)) / denom;
        (t > t_min && t < t_max).then_some(t)
    }

    /// POV-Ray's plane uv: the object-space x and y of the point (measured
    /// with `uv_mapping gradient x` and `gradient y` on `plane { y, -1 }`).
    fn uv(p: DVec3) -> DVec2 {
        DVec2::new(p.x, p.y)
    }

    /// The plane itself belongs to the inside, as in POV-Ray.
    pub fn inside(&self, p: DVec3) -> bool {
        self.normal.dot(p) <= self.distance
    }
}
