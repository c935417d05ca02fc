//! `intersection { plane { N1, d1 } plane { N2, d2 } ... }` with nothing
//! but planes that carry no texture, interior, flags or clipping of their
//! own (shapes.inc's Tetrahedron, Octahedron, Dodecahedron, Icosahedron,
//! Rhomboid, Hexagon): a convex polyhedron, intersected in one pass by
//! clipping the ray against every half space (the ray is inside from the
//! last plane it enters to the first it leaves) instead of intersecting
//! each plane and testing the others' insides as CSG does. The hits, their
//! normals and the planes' uv are those of the CSG: a plane's hit counts
//! when the point lies inside (or on) every other plane.
//!
//! Only bounded polyhedra are made (the geometry keeps unbounded ones, such
//! as a wedge of two planes, as CSG, whose bounds come from clipping); the
//! planes are in world space, so the leaf has no transform.

use glam::{DAffine3, DVec2, DVec3};

use super::LocalHit;
use crate::math::{Aabb, Ray};

/// At most this many planes make a polyhedron (its bounds enumerate the
/// triples of planes).
pub const MAX_PLANES: usize = 32;

#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    /// Unit outward normals and distances: inside is `n·p <= d`.
    normals: Vec<DVec3>,
    distances: Vec<f64>,
    /// Each plane's `object_from_world`, for its uv (the plane's own x, y).
    uv_frames: Vec<DAffine3>,
    bounds: Aabb,
}

impl Polyhedron {
    /// From planes `n·p = d` in their own frames (`n` need not be unit)
    /// and each frame's `world_from_local`. `None` when the planes do not
    /// bound a solid with a vertex (unbounded, empty or degenerate).
    pub fn new(planes: &[(DVec3, f64, DAffine3)]) -> Option<Polyhedron> {
        if planes.len() < 4 || planes.len() > MAX_PLANES {
            return None;
        }
        let mut normals = Vec::with_capacity(planes.len());
        let mut distances = Vec::with_capacity(planes.len());
        let mut uv_frames = Vec::with_capacity(planes.len());
        for &(n, d, world_from_local) in planes {
            let n = n.normalize_or(DVec3::Y);
            let local_from_world = world_from_local.inverse();
            if !local_from_world.is_finite() {
                return None;
            }
            // n·p = d in the plane's frame is (M⁻ᵀ n)·q = d in the world.
            let wn = local_from_world.matrix3.transpose() * n;
            let len = wn.length();
            if !(len > 0.0 && len.is_finite()) {
                return None;
            }
            let on = world_from_local.transform_point3(n * d);
            let wn = wn / len;
            normals.push(wn);
            distances.push(wn.dot(on));
            uv_frames.push(local_from_world);
        }
        let bounds = vertex_bounds(&normals, &distances)?;
        Some(Polyhedron {
            normals,
            distances,
            uv_frames,
            bounds,
        })
    }

    /// The polyhedron that `o` is, if it is an intersection of bare planes
    /// (see the module docs).
    pub fn of_intersection(o: &scene::Object) -> Option<Polyhedron> {
        let scene::Shape::Intersection(kids) = &o.shape else {
            return None;
        };
        let mut planes = Vec::with_capacity(kids.len());
        for k in kids {
            let scene::Shape::Plane { normal, distance } = &k.shape else {
                return None;
            };
            let bare = k.texture.is_none()
                && k.interior_texture.is_none()
                && k.interior.is_none()
                && k.flags == scene::ObjectFlags::default()
                && k.bounded_by.is_empty()
                && k.clipped_by.is_empty()
                && k.light_group.is_none();
            if !bare {
                return None;
            }
            planes.push((*normal, *distance, k.transform.world_from_local));
        }
        Polyhedron::new(&planes)
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The ray's stretch inside: entry and exit parameters with their
    /// planes (`usize::MAX` where the ray starts or ends inside, which
    /// cannot happen for a bounded polyhedron and a finite ray).
    fn span(&self, ray: &Ray) -> Option<(f64, usize, f64, usize)> {
        let (mut t0, mut i0) = (f64::NEG_INFINITY, usize::MAX);
        let (mut t1, mut i1) = (f64::INFINITY, usize::MAX);
        for (i, (n, &d)) in self.normals.iter().zip(&self.distances).enumerate() {
            let denom = n.dot(ray.dir);
            let num = d - n.dot(ray.origin);
            if denom == 0.0 {
                // Parallel: inside all along, or never.
                if num < 0.0 {
                    return None;
                }
                continue;
            }
            let t = num / denom;
            if denom < 0.0 {
                if t > t0 {
                    (t0, i0) = (t, i);
                }
            } else if t < t1 {
                (t1, i1) = (t, i);
            }
        }
        (t0 <= t1).then_some((t0, i0, t1, i1))
    }

    fn hit(&self, ray: &Ray, t: f64, i: usize) -> LocalHit {
        let p = self.uv_frames[i].transform_point3(ray.at(t));
        LocalHit::new(t, self.normals[i], DVec2::new(p.x, p.y))
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((t0, i0, t1, i1)) = self.span(ray) else {
            return;
        };
        if i0 != usize::MAX && t0 > t_min && t0 < t_max {
            out.push(self.hit(ray, t0, i0));
        }
        if i1 != usize::MAX && t1 > t_min && t1 < t_max {
            out.push(self.hit(ray, t1, i1));
        }
    }

    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let (t0, i0, t1, i1) = self.span(ray)?;
        if i0 != usize::MAX && t0 > t_min && t0 < t_max {
            Some(self.hit(ray, t0, i0))
        } else if i1 != usize::MAX && t1 > t_min && t1 < t_max {
            Some(self.hit(ray, t1, i1))
        } else {
            None
        }
    }

    /// On a face counts as inside, as for planes.
    pub fn inside(&self, p: DVec3) -> bool {
        self.normals
            .iter()
            .zip(&self.distances)
            .all(|(n, &d)| n.dot(p) <= d)
    }
}

/// The box around the vertices of `n_i·p <= d_i`, or `None` unless the
/// solid is bounded and has a vertex.
fn vertex_bounds(normals: &[DVec3], distances: &[f64]) -> Option<Aabb> {
    let k = normals.len();
    // Bounded exactly when no direction u ≠ 0 has n_i·u <= 0 for every i;
    // such a cone of directions has an edge along some n_i × n_j.
    for i in 0..k {
        for j in i + 1..k {
            let u = normals[i].cross(normals[j]);
            if u.length_squared() < 1e-20 {
                continue;
            }
            for u in [u, -u] {
                if normals.iter().all(|n| n.dot(u) <= 1e-12) {
                    return None;
                }
            }
        }
    }
    let scale = 1.0 + distances.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for a in 0..k {
        for b in a + 1..k {
            let ab = normals[a].cross(normals[b]);
            for c in b + 1..k {
                let det = normals[c].dot(ab);
                if det.abs() < 1e-12 {
                    continue;
                }
                let p = (normals[b].cross(normals[c]) * distances[a]
                    + normals[c].cross(normals[a]) * distances[b]
                    + ab * distances[c])
                    / det;
                if normals
                    .iter()
                    .zip(distances)
                    .all(|(n, &d)| n.dot(p) <= d + 1e-9 * scale)
                {
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
    }
    (lo.cmple(hi).all() && lo.is_finite() && hi.is_finite()).then(|| Aabb::new(lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Polyhedron {
        let id = DAffine3::IDENTITY;
        let planes: Vec<_> = [DVec3::X, DVec3::Y, DVec3::Z]
            .into_iter()
            .flat_map(|a| [(a, 1.0, id), (-a, 1.0, id)])
            .collect();
        Polyhedron::new(&planes).unwrap()
    }

    #[test]
    fn a_cube_of_six_planes() {
        let c = cube();
        assert_eq!(c.bounds(), Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0)));
        let ray = Ray::new(DVec3::new(0.2, 0.3, -5.0), DVec3::Z);
        let mut out = Vec::new();
        c.intersect(&ray, 0.0, f64::INFINITY, &mut out);
        assert_eq!(out.len(), 2);
        assert_eq!((out[0].t, out[0].normal), (4.0, -DVec3::Z));
        assert_eq!((out[1].t, out[1].normal), (6.0, DVec3::Z));
        assert_eq!(c.nearest(&ray, 5.0, 100.0).unwrap().t, 6.0);
        assert!(c.inside(DVec3::new(1.0, 0.0, 0.0)));
        assert!(!c.inside(DVec3::new(1.1, 0.0, 0.0)));
        let miss = Ray::new(DVec3::new(1.5, 0.0, -5.0), DVec3::Z);
        assert!(c.nearest(&miss, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn open_sets_are_not_polyhedra() {
        let id = DAffine3::IDENTITY;
        // Five faces of a cube: open towards +z.
        let planes = [
            (DVec3::X, 1.0, id),
            (-DVec3::X, 1.0, id),
            (DVec3::Y, 1.0, id),
            (-DVec3::Y, 1.0, id),
            (-DVec3::Z, 1.0, id),
        ];
        assert!(Polyhedron::new(&planes).is_none());
    }

    #[test]
    fn planes_in_their_own_frames() {
        // plane { y, 1 } turned to face +x and moved by 2 along x.
        let m = DAffine3::from_translation(DVec3::new(2.0, 0.0, 0.0))
            * DAffine3::from_rotation_z(-std::f64::consts::FRAC_PI_2);
        let id = DAffine3::IDENTITY;
        let planes = [
            (DVec3::Y, 1.0, m),
            (-DVec3::X, 1.0, id),
            (DVec3::Y, 1.0, id),
            (-DVec3::Y, 1.0, id),
            (DVec3::Z, 1.0, id),
            (-DVec3::Z, 1.0, id),
        ];
        let c = Polyhedron::new(&planes).unwrap();
        let b = c.bounds();
        assert!((b.max.x - 3.0).abs() < 1e-12 && (b.min.x + 1.0).abs() < 1e-12);
        let h = c
            .nearest(&Ray::new(DVec3::new(9.0, 0.5, 0.25), -DVec3::X), 0.0, 1e9)
            .unwrap();
        assert!((h.t - 6.0).abs() < 1e-12);
        assert!((h.normal - DVec3::X).length() < 1e-12);
        // uv: the plane's own x and y at the hit, (-0.5, 1) in its frame.
        assert!((h.uv - DVec2::new(-0.5, 1.0)).length() < 1e-12, "{}", h.uv);
    }
}
