//! `prism { [linear_spline|quadratic_spline|cubic_spline|bezier_spline]
//! [linear_sweep|conic_sweep] Height1, Height2, n, <x1, z1>, ... [open]
//! [sturm] }`: closed curves in the x-z plane swept along y between the two
//! heights (linear spline and linear sweep by default). Overlapping
//! sub-curves make holes (even-odd rule). `conic_sweep` scales the curves
//! with y, from a point at the origin to full size at y = 1. `open` drops
//! the two caps. `sturm` changes nothing.
//!
//! The side of one segment (x(s), z(s)) meets the ray o + t·d where
//! d_z (x(s) - o_x) = d_x (z(s) - o_z) (linear sweep) or, for the cone,
//! x(s)(o_y d_z - o_z d_y) + z(s)(o_x d_y - o_y d_x) + (o_z d_x - o_x d_z)
//! = 0: a polynomial of the spline's own degree in s.
//!
//! `text` uses this shape too, for each glyph (see `shape::text`).

use glam::{DVec2, DVec3};

use super::roots::{roots_in, MAX_DEGREE};
use super::spline::{inside_region, prism_segments, Segment};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Prism {
    segments: Vec<Segment>,
    /// Per segment, its box in the curve plane.
    boxes: Vec<(DVec2, DVec2)>,
    y0: f64,
    y1: f64,
    conic: bool,
    open: bool,
    bounds: Aabb,
}

impl Prism {
    /// `None` when the points make no closed curve.
    pub fn new(p: &scene::Prism) -> Option<Prism> {
        Prism::from_segments(
            prism_segments(p.spline, &p.points),
            p.height1,
            p.height2,
            p.conic,
            p.open,
        )
    }

    pub fn from_segments(
        segments: Vec<Segment>,
        h1: f64,
        h2: f64,
        conic: bool,
        open: bool,
    ) -> Option<Prism> {
        if segments.is_empty() || h1 == h2 {
            return None;
        }
        let (y0, y1) = (h1.min(h2), h1.max(h2));
        let boxes: Vec<_> = segments.iter().map(Segment::bounds).collect();
        let lo = boxes.iter().fold(DVec2::INFINITY, |m, b| m.min(b.0));
        let hi = boxes.iter().fold(DVec2::NEG_INFINITY, |m, b| m.max(b.1));
        let bounds = if conic {
            // The section at height y is the curve scaled by y.
            let s = y0.abs().max(y1.abs());
            let r = lo.abs().max(hi.abs()) * s;
            Aabb::new(DVec3::new(-r.x, y0, -r.y), DVec3::new(r.x, y1, r.y))
        } else {
            Aabb::new(DVec3::new(lo.x, y0, lo.y), DVec3::new(hi.x, y1, hi.y))
        };
        Some(Prism {
            segments,
            boxes,
            y0,
            y1,
            conic,
            open,
            bounds,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Whether the point of the curve plane is inside the curves.
    fn inside_section(&self, q: DVec2) -> bool {
        inside_region(&self.segments, q)
    }

    /// The section point of a 3-D point (undoing the conic scale).
    fn section(&self, p: DVec3) -> Option<DVec2> {
        if self.conic {
            (p.y != 0.0).then(|| DVec2::new(p.x / p.y, p.z / p.y))
        } else {
            Some(DVec2::new(p.x, p.z))
        }
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((u0, u1)) =
            self.bounds
                .padded(1e-9)
                .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
        let len = ray.dir.length();
        if len == 0.0 {
            return;
        }
        let d = ray.dir / len;
        let o = ray.at(u0);
        let s_max = (u1 - u0) * len;
        let mut roots = [0.0; MAX_DEGREE];
        // The ray's footprint in the curve plane, to skip far segments.
        let (q0, q1) = (
            DVec2::new(o.x, o.z),
            DVec2::new(o.x + d.x * s_max, o.z + d.z * s_max),
        );
        let (flo, fhi) = (q0.min(q1), q0.max(q1));
        for (seg, b) in self.segments.iter().zip(&self.boxes) {
            if !self.conic && (fhi.x < b.0.x || flo.x > b.1.x || fhi.y < b.0.y || flo.y > b.1.y) {
                continue;
            }
            let k = seg.degree();
            let mut c = [0.0; 4];
            let (cx, cz, c0) = if self.conic {
                (
                    o.y * d.z - o.z * d.y,
                    o.x * d.y - o.y * d.x,
                    o.z * d.x - o.x * d.z,
                )
            } else {
                (d.z, -d.x, d.x * o.z - d.z * o.x)
            };
            for (ci, (x, z)) in c.iter_mut().zip(seg.x.iter().zip(&seg.y)).take(k + 1) {
                *ci = cx * x + cz * z;
            }
            c[0] += c0;
            let n = roots_in(&c[..=k], 0.0, 1.0, &mut roots);
            for &s in &roots[..n] {
                let q = seg.at(s);
                let dist = if self.conic {
                    // o + u·d = (q·y, y, ...) with y = o_y + u·d_y.
                    let (ex, ez) = (q.x * d.y - d.x, q.y * d.y - d.z);
                    if ex.abs() > ez.abs() {
                        (o.x - q.x * o.y) / ex
                    } else if ez != 0.0 {
                        (o.z - q.y * o.y) / ez
                    } else {
                        continue;
                    }
                } else if d.x.abs() > d.z.abs() {
                    (q.x - o.x) / d.x
                } else if d.z != 0.0 {
                    (q.y - o.z) / d.z
                } else {
                    continue;
                };
                let t = u0 + dist / len;
                if t <= t_min || t >= t_max {
                    continue;
                }
                let p = ray.at(t);
                if p.y < self.y0 || p.y > self.y1 {
                    continue;
                }
                let tan = seg.tangent(s);
                let mut n = if self.conic {
                    // The surface (x(s)·y, y, z(s)·y): ∂/∂s × ∂/∂y.
                    let ds = DVec3::new(tan.x * p.y, 0.0, tan.y * p.y);
                    let dy = DVec3::new(q.x, 1.0, q.y);
                    ds.cross(dy)
                } else {
                    DVec3::new(tan.y, 0.0, -tan.x)
                };
                // Orient outwards: the side a little along n is outside.
                let e = 1e-7 * (1.0 + q.length());
                let probe = DVec2::new(n.x, n.z).normalize_or_zero() * e;
                let qs = if self.conic { q } else { DVec2::new(p.x, p.z) };
                if self.inside_section(qs + probe) {
                    n = -n;
                }
                out.push(LocalHit::new(t, n, DVec2::new(q.x, q.y)));
            }
        }
        if self.open || d.y == 0.0 {
            return;
        }
        for (y, ny) in [(self.y0, -1.0), (self.y1, 1.0)] {
            let t = u0 + (y - o.y) / d.y / len;
            if t <= t_min || t >= t_max {
                continue;
            }
            let p = ray.at(t);
            if let Some(q) = self.section(DVec3::new(p.x, y, p.z)) {
                if self.inside_section(q) {
                    out.push(LocalHit::new(t, DVec3::new(0.0, ny, 0.0), q));
                }
            }
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        if p.y < self.y0 || p.y > self.y1 || !self.bounds.contains(p) {
            return false;
        }
        self.section(p).is_some_and(|q| self.inside_section(q))
    }
}
