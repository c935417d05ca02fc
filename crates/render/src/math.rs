//! Rays, bounding boxes and transforms in f64, as POV-Ray computes geometry
//! in double precision.

use glam::{DAffine3, DMat3, DVec3};

/// A ray `origin + t * dir`. In world space `dir` is unit length; in object
/// space (after `object_from_world`) it generally is not, and `t` keeps the
/// world-space meaning.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub origin: DVec3,
    pub dir: DVec3,
}

impl Ray {
    pub fn new(origin: DVec3, dir: DVec3) -> Self {
        Ray { origin, dir }
    }

    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }

    /// The same ray in another frame. The direction is not renormalised, so
    /// a parameter `t` names the same point in both frames.
    pub fn transformed(&self, m: &DAffine3) -> Ray {
        Ray {
            origin: m.transform_point3(self.origin),
            dir: m.transform_vector3(self.dir),
        }
    }
}

/// An axis-aligned bounding box. `Aabb::EMPTY` (min > max) contains nothing
/// and is the identity of `union`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::INFINITY,
        max: DVec3::NEG_INFINITY,
    };

    pub fn new(a: DVec3, b: DVec3) -> Self {
        Aabb {
            min: a.min(b),
            max: a.max(b),
        }
    }

    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Self {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.grow(p))
    }

    pub fn is_empty(&self) -> bool {
        !(self.min.cmple(self.max).all())
    }

    pub fn grow(self, p: DVec3) -> Self {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    pub fn union(self, o: Aabb) -> Self {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The common part; empty when they do not overlap.
    pub fn intersection(self, o: Aabb) -> Self {
        Aabb {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Grown by `rel` times its largest coordinate magnitude (plus a tiny
    /// absolute margin), so that rounding in transforms and slab tests can
    /// never cull a surface lying exactly on the box, such as a triangle in
    /// an axis plane.
    pub fn padded(&self, rel: f64) -> Self {
        let m = self.min.abs().max(self.max.abs()).max_element();
        let pad = DVec3::splat(m * rel + 1e-12);
        Aabb {
            min: self.min - pad,
            max: self.max + pad,
        }
    }

    /// The box enclosing this one after an affine map (the 8 corners).
    pub fn transformed(&self, m: &DAffine3) -> Self {
        if self.is_empty() {
            return *self;
        }
        // Each output coordinate is an affine function of the input, so its
        // extremes come from picking min or max per input axis.
        let mut min = m.translation;
        let mut max = m.translation;
        let cols = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis];
        for (i, c) in cols.iter().enumerate() {
            let a = *c * self.min[i];
            let b = *c * self.max[i];
            min += a.min(b);
            max += a.max(b);
        }
        Aabb { min, max }
    }

    /// Whether the ray meets the box in `[t_min, t_max]`: exactly
    /// `hit(..).is_some()`, but with plain comparisons where no slab
    /// parameter is NaN. They pick the same values as the NaN-aware `min`
    /// and `max` of `hit` (up to the sign of a zero, which `<=` does not
    /// see), in a fraction of the instructions.
    #[inline]
    pub fn crosses(&self, origin: DVec3, inv_dir: DVec3, t_min: f64, t_max: f64) -> bool {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        if t0.is_nan() || t1.is_nan() || t_min.is_nan() || t_max.is_nan() {
            return self.hit(origin, inv_dir, t_min, t_max).is_some();
        }
        let lo = |a: f64, b: f64| if a < b { a } else { b };
        let hi = |a: f64, b: f64| if a > b { a } else { b };
        let near = hi(
            hi(hi(lo(t0.x, t1.x), lo(t0.y, t1.y)), lo(t0.z, t1.z)),
            t_min,
        );
        let far = lo(
            lo(lo(hi(t0.x, t1.x), hi(t0.y, t1.y)), hi(t0.z, t1.z)),
            t_max,
        );
        near <= far
    }

    /// The entry and exit parameters of the ray in the box clipped to
    /// `[t_min, t_max]`, or `None` when the ray misses it there.
    #[inline]
    pub fn hit(&self, origin: DVec3, inv_dir: DVec3, t_min: f64, t_max: f64) -> Option<(f64, f64)> {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        // `min`/`max` of glam return the non-NaN operand, so a ray parallel to
        // a slab and starting on its boundary (0 * inf) does not reject it.
        let near = t0.min(t1).max_element().max(t_min);
        let far = t0.max(t1).min_element().min(t_max);
        (near <= far).then_some((near, far))
    }
}

/// The index of the largest component.
pub fn max_axis(v: DVec3) -> usize {
    if v.x >= v.y && v.x >= v.z {
        0
    } else if v.y >= v.z {
        1
    } else {
        2
    }
}

/// An object's placement: the map from world to object space for rays and
/// points, and the map taking object-space normals back to world space (the
/// inverse transpose of `world_from_object`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub object_from_world: DAffine3,
    pub world_normal_from_object: DMat3,
    /// `object_from_world` only translates (its matrix is the identity, as
    /// for most objects): rays, points and normals skip the matrix
    /// products, whose terms `1·x + 0·y + 0·z` are `x` (only the sign of a
    /// zero may differ).
    translates_only: bool,
}

impl Placement {
    pub fn new(world_from_object: &DAffine3) -> Self {
        let object_from_world = world_from_object.inverse();
        Placement {
            object_from_world,
            world_normal_from_object: object_from_world.matrix3.transpose(),
            translates_only: object_from_world.matrix3 == DMat3::IDENTITY,
        }
    }

    #[inline]
    pub fn point_to_object(&self, p: DVec3) -> DVec3 {
        if self.translates_only {
            return p + self.object_from_world.translation;
        }
        self.object_from_world.transform_point3(p)
    }

    #[inline]
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        if self.translates_only {
            return Ray {
                origin: ray.origin + self.object_from_world.translation,
                dir: ray.dir,
            };
        }
        ray.transformed(&self.object_from_world)
    }

    /// The unit world-space normal for an object-space normal of any length.
    #[inline]
    pub fn normal_to_world(&self, n: DVec3) -> DVec3 {
        if self.translates_only {
            return n.normalize_or_zero();
        }
        (self.world_normal_from_object * n).normalize_or_zero()
    }
}

/// A tiny deterministic generator for test data.
#[cfg(test)]
pub(crate) struct Lcg(pub u64);

#[cfg(test)]
impl Lcg {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    pub fn vec(&mut self, lo: f64, hi: f64) -> DVec3 {
        DVec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aabb_slab_test_handles_axis_parallel_rays() {
        let b = Aabb::new(DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0));
        let dir = DVec3::new(1.0, 0.0, 0.0);
        // A ray in the plane of a flat box, along it.
        let hit = b.hit(DVec3::new(-1.0, 0.0, 0.5), dir.recip(), 0.0, f64::INFINITY);
        assert_eq!(hit, Some((1.0, 2.0)));
        // Beside it.
        assert!(b
            .hit(DVec3::new(-1.0, 0.5, 0.5), dir.recip(), 0.0, 10.0)
            .is_none());
    }

    #[test]
    fn aabb_transformed_encloses_rotated_corners() {
        let b = Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0));
        let m = DAffine3::from_rotation_y(0.7) * DAffine3::from_scale(DVec3::new(2.0, 1.0, 0.5));
        let t = b.transformed(&m);
        for i in 0..8 {
            let c = DVec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            );
            assert!(t.padded(1e-12).contains(m.transform_point3(c)));
        }
        assert!(Aabb::EMPTY.transformed(&m).is_empty());
    }

    #[test]
    fn placement_maps_normals_by_inverse_transpose() {
        let m = DAffine3::from_scale(DVec3::new(4.0, 1.0, 1.0));
        let p = Placement::new(&m);
        // The normal of the plane x + y = 0 after stretching x.
        let n = p.normal_to_world(DVec3::new(1.0, 1.0, 0.0));
        let tangent = m.transform_vector3(DVec3::new(1.0, -1.0, 0.0));
        assert!(n.dot(tangent).abs() < 1e-12);
        assert!((n.length() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn translated_placement_matches_the_full_products() {
        let mut rng = Lcg(7);
        for _ in 0..200 {
            let m = DAffine3::from_translation(rng.vec(-50.0, 50.0));
            let p = Placement::new(&m);
            assert!(p.translates_only);
            let ray = Ray::new(rng.vec(-100.0, 100.0), rng.vec(-1.0, 1.0));
            let full = ray.transformed(&p.object_from_world);
            let fast = p.ray_to_object(&ray);
            assert_eq!((fast.origin, fast.dir), (full.origin, full.dir));
            let q = rng.vec(-100.0, 100.0);
            assert_eq!(
                p.point_to_object(q),
                p.object_from_world.transform_point3(q)
            );
            let n = rng.vec(-1.0, 1.0);
            assert_eq!(
                p.normal_to_world(n),
                (p.world_normal_from_object * n).normalize_or_zero()
            );
        }
        let scaled = Placement::new(&DAffine3::from_scale(DVec3::new(1.0, 2.0, 1.0)));
        assert!(!scaled.translates_only);
    }

    /// `crosses` is `hit(..).is_some()`, also for rays along slab faces
    /// (0·∞ slab parameters), boxes open on some sides and empty boxes.
    #[test]
    fn crosses_agrees_with_hit() {
        let mut rng = Lcg(3);
        let grid = |rng: &mut Lcg| (rng.range(-2.0, 2.0) * 2.0).round() / 2.0;
        for k in 0..20_000 {
            let a = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
            let b = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
            let mut bx = Aabb::new(a.min(b), a.max(b));
            match k % 4 {
                0 => bx.max.x = f64::INFINITY,
                1 => bx.min.y = f64::NEG_INFINITY,
                2 => bx = Aabb::EMPTY,
                _ => {}
            }
            let origin = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
            let dir = if k % 3 == 0 {
                [DVec3::X, DVec3::Y, -DVec3::Z][k % 9 / 3]
            } else {
                rng.unit()
            };
            let inv = dir.recip();
            for (t_min, t_max) in [(0.0, f64::INFINITY), (1e-6, 2.5), (-1.0, 0.0)] {
                assert_eq!(
                    bx.crosses(origin, inv, t_min, t_max),
                    bx.hit(origin, inv, t_min, t_max).is_some(),
                    "{bx:?} {origin} {dir} {t_min} {t_max}"
                );
            }
        }
    }
}

/// Uniform numbers in [0, 1) from a xorshift sequence: random inputs for
/// the tests that compare a fast path with the general one, bit for bit.
#[cfg(test)]
pub(crate) fn xorshift(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
