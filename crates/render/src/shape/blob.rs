//! `blob { threshold T sphere { C, r, [strength] s } cylinder { A, B, r, s }
//! component s, r, C ... [hierarchy] [sturm] }` (threshold 1 by default).
//!
//! Each component adds a field s·(1 - d²/r²)² within its radius, d being
//! the distance to its centre (sphere) or its axis segment (cylinder, whose
//! ends are hemispheres); the surface is where the sum equals the threshold,
//! inside where it is greater. Components may carry transforms of their own
//! (an unevenly scaled sphere is an ellipsoid).
//!
//! Along a ray every d² is a quadratic in t, so between the points where
//! the ray enters or leaves component regions the field is one quartic:
//! the ray is cut there and each piece solved exactly, as POV-Ray does.
//! A stretch where the field cannot reach the threshold (every term at its
//! own peak) is not solved, and the nearest-hit query stops at the first
//! root.
//! `sturm` and `hierarchy` change nothing.

use glam::{DAffine3, DMat3, DVec2, DVec3};
use smallvec::SmallVec;

use super::roots::roots_in;
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
struct Component {
    /// Component space from blob space.
    local_from_blob: DAffine3,
    /// The transpose of `local_from_blob`'s linear part, for gradients.
    grad_to_blob: DMat3,
    a: DVec3,
    /// Unit axis and length (zero for spheres).
    axis: DVec3,
    length: f64,
    r2: f64,
    strength: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Blob {
    components: Vec<Component>,
    threshold: f64,
    bounds: Aabb,
}

/// A piece of a ray inside one component region, from `t0` to `t1`.
#[derive(Clone, Copy)]
struct Piece {
    t0: f64,
    t1: f64,
    strength: f64,
    /// `1 - d²(t)/r² = k0 + k1 t + k2 t²`.
    k: [f64; 3],
    /// The component's field `s·(1 - d²/r²)²` as a quartic in `t`.
    field: [f64; 5],
}

impl Piece {
    /// The piece of component `c` from `t0` to `t1` where `d²(t) = q0 + q1
    /// t + q2 t²`.
    fn new(t0: f64, t1: f64, c: &Component, q: [f64; 3]) -> Piece {
        let k = [1.0 - q[0] / c.r2, -q[1] / c.r2, -q[2] / c.r2];
        let s = c.strength;
        Piece {
            t0,
            t1,
            strength: s,
            k,
            field: [
                s * k[0] * k[0],
                s * 2.0 * k[0] * k[1],
                s * (k[1] * k[1] + 2.0 * k[0] * k[2]),
                s * 2.0 * k[1] * k[2],
                s * k[2] * k[2],
            ],
        }
    }
}

impl Blob {
    pub fn new(b: &scene::Blob) -> Option<Blob> {
        let mut bounds = Aabb::EMPTY;
        let mut components = Vec::new();
        for c in &b.components {
            if c.radius <= 0.0 || c.strength == 0.0 {
                continue;
            }
            let m = c.blob_from_component;
            if m.matrix3.determinant() == 0.0 {
                continue;
            }
            let local_from_blob = m.inverse();
            let ab = c.b - c.a;
            let length = ab.length();
            let axis = if length > 0.0 {
                ab / length
            } else {
                DVec3::ZERO
            };
            if c.strength > 0.0 {
                let r = DVec3::splat(c.radius);
                let local = Aabb::new(c.a.min(c.b) - r, c.a.max(c.b) + r);
                bounds = bounds.union(local.transformed(&m));
            }
            components.push(Component {
                local_from_blob,
                grad_to_blob: local_from_blob.matrix3.transpose(),
                a: c.a,
                axis,
                length,
                r2: c.radius * c.radius,
                strength: c.strength,
            });
        }
        (!components.is_empty() && !bounds.is_empty()).then_some(Blob {
            components,
            threshold: b.threshold,
            bounds,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The field and its gradient at a blob-space point.
    fn field(&self, p: DVec3) -> (f64, DVec3) {
        let mut f = 0.0;
        let mut g = DVec3::ZERO;
        for c in &self.components {
            let q = c.local_from_blob.transform_point3(p);
            let w = q - c.a;
            let s = w.dot(c.axis).clamp(0.0, c.length);
            let v = w - c.axis * s;
            let d2 = v.length_squared();
            if d2 < c.r2 {
                let k = 1.0 - d2 / c.r2;
                f += c.strength * k * k;
                // d/dq of s·(1 - d²/r²)² = -4 s k v / r².
                g += c.grad_to_blob * (v * (-4.0 * c.strength * k / c.r2));
            }
        }
        (f, g)
    }

    /// Appends the pieces of the ray (origin `o`, direction `d` in blob
    /// space) inside component `i`'s region.
    fn pieces(&self, i: usize, o: DVec3, d: DVec3, out: &mut SmallVec<[Piece; 16]>) {
        let c = &self.components[i];
        let lo = c.local_from_blob.transform_point3(o) - c.a;
        let ld = c.local_from_blob.transform_vector3(d);
        let sphere = |center: DVec3, out: &mut SmallVec<[Piece; 16]>| {
            let w = lo - center;
            let (qa, qb, qc) = (ld.dot(ld), 2.0 * w.dot(ld), w.dot(w));
            let disc = qb * qb - 4.0 * qa * (qc - c.r2);
            if disc <= 0.0 || qa == 0.0 {
                return;
            }
            let r = disc.sqrt();
            let (t0, t1) = ((-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa));
            out.push(Piece::new(t0, t1, c, [qc, qb, qa]));
        };
        if c.length == 0.0 {
            sphere(DVec3::ZERO, out);
            return;
        }
        // A capsule: the cylinder part where 0 <= s <= L, hemispheres beyond.
        let (s0, sd) = (lo.dot(c.axis), ld.dot(c.axis));
        let (wp, dp) = (lo - c.axis * s0, ld - c.axis * sd);
        let (qa, qb, qc) = (dp.dot(dp), 2.0 * wp.dot(dp), wp.dot(wp));
        // The slab 0 <= s <= L along the ray.
        let (sa, sb) = if sd != 0.0 {
            let (x, y) = (-s0 / sd, (c.length - s0) / sd);
            (x.min(y), x.max(y))
        } else if (0.0..=c.length).contains(&s0) {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (1.0, 0.0)
        };
        if sa < sb {
            let disc = qb * qb - 4.0 * qa * (qc - c.r2);
            let (ca, cb) = if qa == 0.0 {
                if qc < c.r2 {
                    (f64::NEG_INFINITY, f64::INFINITY)
                } else {
                    (1.0, 0.0)
                }
            } else if disc > 0.0 {
                let r = disc.sqrt();
                ((-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa))
            } else {
                (1.0, 0.0)
            };
            let (t0, t1) = (sa.max(ca), sb.min(cb));
            if t0 < t1 {
                out.push(Piece::new(t0, t1, c, [qc, qb, qa]));
            }
        }
        // Hemispheres: each sphere's span, clipped to its side of the slab.
        for (center, below) in [(DVec3::ZERO, true), (c.axis * c.length, false)] {
            let from = out.len();
            sphere(center, out);
            if out.len() > from {
                let p = &mut out[from];
                let (mut t0, mut t1) = (p.t0, p.t1);
                if sd != 0.0 {
                    // Where s crosses this end's plane, and whether the part
                    // beyond the end (s < 0, or s > L) comes before it.
                    let (cut, beyond_is_before) = if below {
                        (-s0 / sd, sd > 0.0)
                    } else {
                        ((c.length - s0) / sd, sd < 0.0)
                    };
                    if beyond_is_before {
                        t1 = t1.min(cut);
                    } else {
                        t0 = t0.max(cut);
                    }
                } else if (below && s0 >= 0.0) || (!below && s0 <= c.length) {
                    // A ray parallel to the slab is beside one end only.
                    t1 = t0;
                }
                if t0 < t1 {
                    p.t0 = t0;
                    p.t1 = t1;
                } else {
                    out.truncate(from);
                }
            }
        }
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.crossings(ray, t_min, t_max, |t| {
            out.push(self.hit(ray, t));
            false
        });
    }

    /// The nearest crossing: the pieces are solved near to far and the
    /// search ends at the first root, whose normal alone is worked out.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut first = None;
        self.crossings(ray, t_min, t_max, |t| {
            first = Some(t);
            true
        });
        first.map(|t| self.hit(ray, t))
    }

    /// Whether `nearest` finds a hit, without its normal.
    pub fn crosses(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let mut any = false;
        self.crossings(ray, t_min, t_max, |_| {
            any = true;
            true
        });
        any
    }

    fn hit(&self, ray: &Ray, t: f64) -> LocalHit {
        let (_, g) = self.field(ray.at(t));
        LocalHit::new(t, -g, DVec2::ZERO)
    }

    /// Calls `found(t)` for each crossing in `(t_min, t_max)`, in ascending
    /// order (the stretches between cuts come near to far and each gives
    /// its roots ascending), until it returns true.
    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, mut found: impl FnMut(f64) -> bool) {
        let Some((u0, u1)) =
            self.bounds
                .padded(1e-9)
                .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
        // Solve from the box entry for well-sized coefficients; `t` below is
        // measured from there.
        let o = ray.at(u0);
        let mut pieces = SmallVec::<[Piece; 16]>::new();
        for i in 0..self.components.len() {
            self.pieces(i, o, ray.dir, &mut pieces);
        }
        if pieces.is_empty() {
            return;
        }
        let span = u1 - u0;
        let mut cuts = SmallVec::<[f64; 36]>::new();
        cuts.extend(
            pieces
                .iter()
                .flat_map(|p| [p.t0, p.t1])
                .filter(|&t| t > 0.0 && t < span),
        );
        cuts.push(0.0);
        cuts.push(span);
        cuts.sort_unstable_by(f64::total_cmp);
        cuts.dedup();
        let mut roots = [0.0; 4];
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mid = 0.5 * (a + b);
            // Σ s·(1 - d²/r²)² - threshold over the pieces covering (a, b).
            let mut poly = [-self.threshold, 0.0, 0.0, 0.0, 0.0];
            let mut any = false;
            // The most the sum can reach on [a, b] (each positive term at
            // its own peak), and a bound on the rounding of the expanded
            // polynomial there, far above the true one.
            let (mut top, mut slack) = (0.0, 1e-9 * self.threshold.abs());
            for p in pieces.iter().filter(|p| p.t0 <= mid && p.t1 >= mid) {
                for (sum, term) in poly.iter_mut().zip(p.field) {
                    *sum += term;
                }
                any = true;
                let (k, s) = (p.k, p.strength);
                let k_at = |t: f64| k[0] + t * (k[1] + t * k[2]);
                let size = k[0].abs() + b * (k[1].abs() + b * k[2].abs());
                slack += 1e-12 * s.abs() * size * size;
                if s > 0.0 {
                    // k is concave in t: its square peaks at an end or at
                    // k's own peak.
                    let mut k2 = k_at(a).powi(2).max(k_at(b).powi(2));
                    if k[2] < 0.0 {
                        k2 = k2.max(k_at((-k[1] / (2.0 * k[2])).clamp(a, b)).powi(2));
                    }
                    top += s * k2;
                }
            }
            if !any || top < self.threshold - slack {
                // The field stays below the threshold: no crossing.
                continue;
            }
            let n = roots_in(&poly, a, b, &mut roots);
            for &t in &roots[..n] {
                let t = u0 + t;
                if t > t_min && t < t_max && found(t) {
                    return;
                }
            }
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        self.bounds.contains(p) && self.field(p).0 > self.threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(a: DVec3, b: DVec3, radius: f64) -> scene::BlobComponent {
        scene::BlobComponent {
            a,
            b,
            radius,
            strength: 1.0,
            blob_from_component: DAffine3::IDENTITY,
        }
    }

    /// Along random rays the field found by the pieces must be continuous:
    /// the crossings alternate inside and outside.
    #[test]
    fn capsule_field_is_continuous() {
        let b = Blob::new(&scene::Blob {
            threshold: 0.5,
            components: vec![part(
                DVec3::new(-0.5, -0.5, 0.2),
                DVec3::new(0.5, -0.8, 0.4),
                0.5,
            )],
            textures: Vec::new(),
        })
        .unwrap();
        let mut rng = crate::math::Lcg(5);
        for _ in 0..3000 {
            let o = rng.unit() * 4.0;
            let ray = Ray::new(o, rng.vec(-0.6, 0.6) - o);
            let mut hits = Vec::new();
            b.intersect(&ray, 0.0, f64::INFINITY, &mut hits);
            assert!(hits.len() % 2 == 0, "{ray:?} {hits:?}");
        }
    }
}
