//! `box { <Corner_1>, <Corner_2> }`: the axis-aligned box between two
//! opposite corners, given in any order.

use glam::{DVec2, DVec3};

use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct BoxShape {
    pub min: DVec3,
    pub max: DVec3,
}

impl BoxShape {
    pub fn new(a: DVec3, b: DVec3) -> Self {
        BoxShape {
            min: a.min(b),
            max: a.max(b),
        }
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some(slabs) = self.slabs(ray) else {
            return;
        };
        for (t, axis, sign) in slabs {
            if t > t_min && t < t_max {
                out.push(self.hit(ray, t, axis, sign));
            }
        }
    }

    /// The nearest crossing in `(t_min, t_max)`, without a list.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let slabs = self.slabs(ray)?;
        let (t, axis, sign) = slabs
            .into_iter()
            .find(|&(t, _, _)| t > t_min && t < t_max)?;
        Some(self.hit(ray, t, axis, sign))
    }

    /// A crossing; its uv is left zero, for [`BoxShape::uv`] to fill in
    /// for the one hit that is shaded (most crossings are shadow rays' or
    /// CSG's, which never need it).
    pub(crate) fn hit(&self, ray: &Ray, t: f64, axis: usize, sign: f64) -> LocalHit {
        let mut n = DVec3::ZERO;
        // Entering through a face means moving against its normal.
        n[axis] = sign * ray.dir[axis].signum();
        LocalHit::new(t, n, DVec2::ZERO)
    }

    /// The entry and exit (ray parameter, face axis, sign) of the slabs
    /// test, or `None` when the ray misses. The axes are taken x, y, z, as
    /// written out: as a loop (not unrolled) each axis cost about 35
    /// instructions, most of them picking the components by index.
    #[inline]
    pub(crate) fn slabs(&self, ray: &Ray) -> Option<[(f64, usize, f64); 2]> {
        let mut s = Slabs {
            near: f64::NEG_INFINITY,
            far: f64::INFINITY,
            near_axis: 0,
            far_axis: 0,
        };
        let (o, d) = (ray.origin, ray.dir);
        if !(s.axis(0, o.x, d.x, self.min.x, self.max.x)
            && s.axis(1, o.y, d.y, self.min.y, self.max.y)
            && s.axis(2, o.z, d.z, self.min.z, self.max.z))
        {
            return None;
        }
        if s.near > s.far {
            return None;
        }
        Some([(s.near, s.near_axis, -1.0), (s.far, s.far_axis, 1.0)])
    }

    /// POV-Ray's box uv map (checked against `povray`): the faces unfolded
    /// into the unit square. The middle third of `v` holds, left to right,
    /// the -x, +z, +x and -z faces (a quarter of `u` each, going around);
    /// +y sits above and -y below the +z face.
    /// `p` is the hit point and `n` its normal, in the box's space.
    pub fn uv(&self, p: DVec3, n: DVec3) -> DVec2 {
        let e = self.max - self.min;
        let q = (p - self.min) / e.max(DVec3::splat(f64::MIN_POSITIVE));
        let (u, v) = if n.x < 0.0 {
            (q.z, q.y)
        } else if n.z > 0.0 {
            (1.0 + q.x, q.y)
        } else if n.x > 0.0 {
            (3.0 - q.z, q.y)
        } else if n.z < 0.0 {
            (4.0 - q.x, q.y)
        } else if n.y > 0.0 {
            (1.0 + q.x, 2.0 - q.z)
        } else {
            (1.0 + q.x, -1.0 + q.z)
        };
        DVec2::new(u / 4.0, (v + 1.0) / 3.0)
    }

    /// The faces belong to the inside, as in POV-Ray (a `clipped_by` box
    /// keeps a surface lying on one of its faces).
    pub fn inside(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.min,
            max: self.max,
        }
    }
}

/// The slabs test's state: the latest entry and earliest exit so far, and
/// the axes of their faces.
struct Slabs {
    near: f64,
    far: f64,
    near_axis: usize,
    far_axis: usize,
}

impl Slabs {
    /// Narrows the interval by the slab of axis `i` (ray origin `o` and
    /// direction `d` along it, slab `lo..hi`); false where the ray misses.
    #[inline(always)]
    fn axis(&mut self, i: usize, o: f64, d: f64, lo: f64, hi: f64) -> bool {
        if d == 0.0 {
            // Parallel to this pair of faces: inside the slab or a miss.
            return !(o < lo || o > hi);
        }
        let (mut t0, mut t1) = ((lo - o) / d, (hi - o) / d);
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        if t0 > self.near {
            self.near = t0;
            self.near_axis = i;
        }
        if t1 < self.far {
            self.far = t1;
            self.far_axis = i;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hits(b: &BoxShape, ray: &Ray) -> Vec<LocalHit> {
        let mut out = Vec::new();
        b.intersect(ray, 1e-6, f64::INFINITY, &mut out);
        out
    }

    #[test]
    fn faces_and_normals() {
        let b = BoxShape::new(DVec3::splat(1.0), DVec3::splat(-1.0));
        let h = hits(&b, &Ray::new(DVec3::new(0.2, 0.3, -5.0), DVec3::Z));
        assert_eq!(h.iter().map(|h| h.t).collect::<Vec<_>>(), vec![4.0, 6.0]);
        assert_eq!(h[0].normal, -DVec3::Z);
        assert_eq!(h[1].normal, DVec3::Z);
        // From inside: only the exit.
        let h = hits(&b, &Ray::new(DVec3::ZERO, -DVec3::X));
        assert_eq!(h.len(), 1);
        assert_eq!(h[0].normal, -DVec3::X);
        // Parallel to a face pair, outside the slab.
        assert!(hits(&b, &Ray::new(DVec3::new(0.0, 2.0, -5.0), DVec3::Z)).is_empty());
        // Behind.
        assert!(hits(&b, &Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::Z)).is_empty());
    }

    #[test]
    fn uv_follows_povray_unfolded_cube() {
        let b = BoxShape::new(DVec3::splat(-1.0), DVec3::splat(1.0));
        let uv = |p: DVec3, n: DVec3| b.uv(p, n);
        let close = |a: DVec2, x: f64, y: f64| (a - DVec2::new(x, y)).length() < 1e-12;
        // Values read from povray renders of `uv_mapping gradient x/y`.
        assert!(close(uv(DVec3::new(-1.0, 0.0, -1.0), -DVec3::X), 0.0, 0.5));
        assert!(close(
            uv(DVec3::new(1.0, 1.0, -1.0), -DVec3::Z),
            0.75,
            2.0 / 3.0
        ));
        assert!(close(uv(DVec3::new(1.0, 0.0, 1.0), DVec3::Z), 0.5, 0.5));
        assert!(close(uv(DVec3::new(1.0, 0.0, -1.0), DVec3::X), 0.75, 0.5));
        assert!(close(uv(DVec3::new(-1.0, 1.0, -1.0), DVec3::Y), 0.25, 1.0));
        assert!(close(
            uv(DVec3::new(-1.0, -1.0, 1.0), -DVec3::Y),
            0.25,
            1.0 / 3.0
        ));
    }

    #[test]
    fn inside_includes_the_faces() {
        let b = BoxShape::new(DVec3::ZERO, DVec3::ONE);
        assert!(b.inside(DVec3::splat(0.5)));
        assert!(!b.inside(DVec3::new(0.5, 0.5, 1.5)));
        assert!(b.inside(DVec3::new(0.5, 0.5, 1.0)));
        assert!(!b.inside(DVec3::new(0.5, 0.5, 1.0 + 1e-12)));
    }
}
