//! `sphere { <Center>, Radius }`: the points closer than `Radius` to `Center`.

use glam::{DVec2, DVec3};

use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    pub center: DVec3,
    pub radius: f64,
}

impl Sphere {
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((t0, t1)) = self.roots(ray) else {
            return;
        };
        for t in [t0, t1] {
            if t > t_min && t < t_max {
                let p = ray.at(t) - self.center;
                out.push(LocalHit::new(t, p, self.uv(p)));
            }
        }
    }

    /// The nearest crossing in `(t_min, t_max)`: the same as the first hit
    /// `intersect` reports, without a list (the common query), but with
    /// its uv left zero, for [`Sphere::uv`] of its normal to fill in for
    /// the one hit that is shaded (an arctangent and an arcsine that most
    /// nearest crossings, beaten by a nearer object or on shadow rays,
    /// never need).
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let (t0, t1) = self.roots(ray)?;
        let t = if t0 > t_min && t0 < t_max {
            t0
        } else if t1 > t_min && t1 < t_max {
            t1
        } else {
            return None;
        };
        let p = ray.at(t) - self.center;
        Some(LocalHit::new(t, p, DVec2::ZERO))
    }

    /// Both ray parameters where the ray meets the sphere, in order.
    #[inline]
    pub(crate) fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let oc = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let b = oc.dot(ray.dir);
        let r2 = self.radius * self.radius;
        // b² - a·c computed as a·(r² - |closest offset|²), which keeps its
        // precision when the ray starts far away (Ray Tracing Gems, ch. 7).
        let l = oc - ray.dir * (b / a);
        let disc = a * (r2 - l.length_squared());
        if disc < 0.0 || r2 <= 0.0 {
            return None;
        }
        let q = -b - disc.sqrt().copysign(b);
        let c = oc.length_squared() - r2;
        let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q / a) };
        Some((t0.min(t1), t0.max(t1)))
    }

    /// POV-Ray's spherical uv (checked against `povray`): `u` is the
    /// longitude, 0 at +x rising through +z, -x (0.5) and -z; `v` the
    /// latitude from the south pole (0) to the north pole (1). `p` is the
    /// point less the centre (the normal of the sphere's hits).
    pub fn uv(&self, p: DVec3) -> DVec2 {
        let n = p / self.radius;
        let u = (n.z.atan2(n.x) / std::f64::consts::TAU).rem_euclid(1.0);
        let v = 0.5 + n.y.clamp(-1.0, 1.0).asin() / std::f64::consts::PI;
        DVec2::new(u, v)
    }

    /// The surface itself is outside, as in POV-Ray (unlike box, plane and
    /// torus, whose surfaces are inside).
    pub fn inside(&self, p: DVec3) -> bool {
        (p - self.center).length_squared() < self.radius * self.radius
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::new(
            self.center - DVec3::splat(self.radius),
            self.center + DVec3::splat(self.radius),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hits(ray: &Ray) -> Vec<f64> {
        let mut out = Vec::new();
        Sphere {
            center: DVec3::ZERO,
            radius: 1.0,
        }
        .intersect(ray, 1e-6, f64::INFINITY, &mut out);
        out.iter().map(|h| h.t).collect()
    }

    #[test]
    fn from_outside_inside_and_behind() {
        assert_eq!(
            hits(&Ray::new(DVec3::new(0.0, 0.0, -3.0), DVec3::Z)),
            vec![2.0, 4.0]
        );
        assert_eq!(hits(&Ray::new(DVec3::ZERO, DVec3::Z)), vec![1.0]);
        assert!(hits(&Ray::new(DVec3::new(0.0, 0.0, 3.0), DVec3::Z)).is_empty());
        // Leaving the surface: the start point itself is not hit again.
        assert_eq!(
            hits(&Ray::new(DVec3::new(0.0, 0.0, -1.0), DVec3::Z)),
            vec![2.0]
        );
        // Grazing just outside misses.
        assert!(hits(&Ray::new(DVec3::new(0.0, 1.0 + 1e-9, -3.0), DVec3::Z)).is_empty());
    }

    #[test]
    fn far_rays_keep_precision() {
        let t = hits(&Ray::new(DVec3::new(0.3, 0.2, -1e7), DVec3::Z));
        let exact = 1e7 - (1.0f64 - 0.13).sqrt();
        assert!((t[0] - exact).abs() < 1e-8, "{}", t[0] - exact);
    }

    #[test]
    fn uv_covers_the_unit_square() {
        let s = Sphere {
            center: DVec3::ZERO,
            radius: 2.0,
        };
        assert!((s.uv(DVec3::new(0.0, 2.0, 0.0)).y - 1.0).abs() < 1e-12);
        assert!(s.uv(DVec3::new(0.0, -2.0, 0.0)).y.abs() < 1e-12);
        let u = |x: f64, z: f64| s.uv(DVec3::new(x, 0.0, z)).x;
        assert_eq!(u(2.0, 0.0), 0.0);
        assert!((u(0.0, 2.0) - 0.25).abs() < 1e-12);
        assert!((u(-2.0, 0.0) - 0.5).abs() < 1e-12);
        assert!((u(0.0, -2.0) - 0.75).abs() < 1e-12);
    }
}
