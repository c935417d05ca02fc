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

use std::sync::OnceLock;

use glam::{DVec2, DVec3};

use super::spline::{prism_segments, roots01, Region, Segment};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Prism {
    region: Region,
    /// Per segment, which side of it is inside, found once on the first
    /// ray that reaches the prism's box: 1 along (t_z, -t_x) of its
    /// tangent t, -1 the other way, 0 where it cannot be known once for
    /// the whole segment (another segment comes near it, or it turns back)
    /// and the hit point is tested instead. Found lazily because the
    /// probes cost more than the rest of the build, and the scene
    /// language's `min_extent`/`max_extent` of `text` (shapes.inc's
    /// `Text_Width`, called per letter by `Circle_Text`) builds glyphs
    /// only for their bounds.
    inner_side: OnceLock<Vec<i8>>,
    y0: f64,
    y1: f64,
    conic: bool,
    open: bool,
    bounds: Aabb,
    /// `bounds` padded for the ray's first test (kept, not padded per ray).
    padded: Aabb,
}

/// Whether two straight segments stay more than `eps` apart: neither's
/// ends come within `eps` of the other, and they do not cross.
fn lines_apart(a: (DVec2, DVec2), b: (DVec2, DVec2), eps: f64) -> bool {
    let to_piece = |p: DVec2, (q0, q1): (DVec2, DVec2)| {
        let d = q1 - q0;
        let s = if d == DVec2::ZERO {
            0.0
        } else {
            ((p - q0).dot(d) / d.length_squared()).clamp(0.0, 1.0)
        };
        p.distance(q0 + d * s)
    };
    let near = to_piece(a.0, b) <= eps
        || to_piece(a.1, b) <= eps
        || to_piece(b.0, a) <= eps
        || to_piece(b.1, a) <= eps;
    if near {
        return false;
    }
    // With every end more than eps from the other piece, the sides the
    // ends lie on are clear, and the pieces cross exactly where each
    // separates the other's ends.
    let side = |p: DVec2, (q0, q1): (DVec2, DVec2)| (q1 - q0).perp_dot(p - q0) > 0.0;
    let cross = side(a.0, b) != side(a.1, b) && side(b.0, a) != side(b.1, a);
    !cross
}

/// The side of each segment that is inside the region (see
/// `Prism::inner_side`). A segment that no other segment comes near, but
/// the ones it joins, is crossed by no other, so by the even-odd rule one
/// side of it is inside all along; it is found by probing a few points.
/// Boxes that meet tell which segments may come near; two straight
/// segments whose boxes meet are then measured.
fn inner_sides(region: &Region) -> Vec<i8> {
    let segs = &region.segments;
    let joined = |i: usize, j: usize| {
        let (a, b) = (&segs[i], &segs[j]);
        let eps = 1e-9 * (1.0 + a.at(0.0).abs().max(a.at(1.0).abs()).max_element());
        a.at(1.0).distance(b.at(0.0)) <= eps || b.at(1.0).distance(a.at(0.0)) <= eps
    };
    // Far beyond the hit test's probe (1e-7 of the point's size).
    let gap = 1e-5 * (1.0 + region.lo.abs().max(region.hi.abs()).max_element());
    let apart = |i: usize, j: usize| {
        let (a, b) = (&segs[i], &segs[j]);
        a.degree() == 1
            && b.degree() == 1
            && lines_apart((a.at(0.0), a.at(1.0)), (b.at(0.0), b.at(1.0)), gap)
    };
    (0..segs.len())
        .map(|i| {
            let (lo, hi) = region.boxes[i];
            let mut alone = true;
            region.for_each_near(lo, hi, |j| alone &= j == i || joined(i, j) || apart(i, j));
            if !alone {
                return 0;
            }
            let size = (hi - lo).length();
            let mut side = 0;
            for s in [0.25, 0.5, 0.75] {
                let (q, t) = (segs[i].at(s), segs[i].tangent(s));
                let n = DVec2::new(t.y, -t.x).normalize_or_zero();
                let e = (1e-6 * (1.0 + q.length())).min(0.01 * size);
                let (plus, minus) = (region.inside(q + n * e), region.inside(q - n * e));
                let this = match (plus, minus) {
                    (true, false) => 1,
                    (false, true) => -1,
                    _ => return 0,
                };
                if side != 0 && this != side {
                    return 0;
                }
                side = this;
            }
            side
        })
        .collect()
}

/// Whether the cubic `c[0] + c[1] s + c[2] s² + c[3] s³` keeps one sign
/// on `[0, 1]` with a margin that rounding cannot cross, so `roots01`
/// would find no root there: its Bernstein coefficients (the curve lies in
/// their hull) are all positive or all negative, each by more than the
/// error of evaluating it (a few units in the last place of the sum of
/// the coefficients' sizes).
#[inline(always)]
fn keeps_sign(c: &[f64; 4]) -> bool {
    let b1 = c[0] + c[1] / 3.0;
    let b2 = b1 + (c[1] + c[2]) / 3.0;
    let b3 = c[0] + c[1] + c[2] + c[3];
    let margin = 1e-12 * (c[0].abs() + c[1].abs() + c[2].abs() + c[3].abs());
    let lo = c[0].min(b1).min(b2).min(b3);
    let hi = c[0].max(b1).max(b2).max(b3);
    lo > margin || hi < -margin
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
        let region = Region::new(segments);
        let (lo, hi) = (region.lo, region.hi);
        let bounds = if conic {
            // The section at height y is the curve scaled by y.
            let s = y0.abs().max(y1.abs());
            let r = lo.abs().max(hi.abs()) * s;
            Aabb::new(DVec3::new(-r.x, y0, -r.y), DVec3::new(r.x, y1, r.y))
        } else {
            Aabb::new(DVec3::new(lo.x, y0, lo.y), DVec3::new(hi.x, y1, hi.y))
        };
        Some(Prism {
            inner_side: OnceLock::new(),
            region,
            y0,
            y1,
            conic,
            open,
            bounds,
            padded: bounds.padded(1e-9),
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Whether the point of the curve plane is inside the curves.
    fn inside_section(&self, q: DVec2) -> bool {
        self.region.inside(q)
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
        self.hits(ray, t_min, t_max, &mut |h| out.push(h));
    }

    /// The nearest crossing in `(t_min, t_max)`: the first of the least `t`
    /// that `hits` emits, found with the search bounded by the nearest so
    /// far (a crossing at or beyond it would not replace it).
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut best: Option<LocalHit> = None;
        self.hits_below::<false, _>(ray, t_min, t_max, &mut |h| {
            best = Some(h);
            h.t
        });
        best
    }

    /// Whether the ray crosses the surface in `(t_min, t_max)`: the search
    /// stops at the first crossing it finds, trying the caps first (one
    /// inside test each, where the sides need every near segment's roots;
    /// which crossing is found does not matter).
    pub fn crosses(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let mut found = false;
        self.hits_below::<true, _>(ray, t_min, t_max, &mut |_| {
            found = true;
            t_min
        });
        found
    }

    /// Calls `emit` with every crossing in `(t_min, t_max)`, in no
    /// particular order.
    pub fn hits(&self, ray: &Ray, t_min: f64, t_max: f64, emit: &mut impl FnMut(LocalHit)) {
        self.hits_below::<false, _>(ray, t_min, t_max, &mut |h| {
            emit(h);
            t_max
        });
    }

    /// `hits` (sides first, then the nearer cap; the caps first where
    /// `CAPS_FIRST`), where `emit` returns the
    /// new upper end of the interval: crossings at or beyond it are not
    /// computed (nor their normals and inside tests), and none is emitted
    /// once it is at most `t_min`.
    fn hits_below<const CAPS_FIRST: bool, F: FnMut(LocalHit) -> f64>(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        emit: &mut F,
    ) {
        let Some((u0, u1)) = self.padded.hit(ray.origin, ray.dir.recip(), t_min, t_max) else {
            return;
        };
        let len = ray.dir.length();
        if len == 0.0 {
            return;
        }
        let d = ray.dir / len;
        let o = ray.at(u0);
        let s_max = (u1 - u0) * len;
        let inner_side = self.inner_side.get_or_init(|| inner_sides(&self.region));
        let (cx, cz, c0) = if self.conic {
            (
                o.y * d.z - o.z * d.y,
                o.x * d.y - o.y * d.x,
                o.z * d.x - o.x * d.z,
            )
        } else {
            (d.z, -d.x, d.x * o.z - d.z * o.x)
        };
        // The nearer cap first, so that a hit on it bounds the other's
        // test. (Their t differ: the heights do.)
        let test_caps = |limit: &mut f64, emit: &mut F| {
            if self.open || d.y == 0.0 {
                return;
            }
            let cap_t = |y: f64| u0 + (y - o.y) / d.y / len;
            let (t0, t1) = (cap_t(self.y0), cap_t(self.y1));
            let caps = if t1 < t0 {
                [(self.y1, 1.0, t1), (self.y0, -1.0, t0)]
            } else {
                [(self.y0, -1.0, t0), (self.y1, 1.0, t1)]
            };
            for (y, ny, t) in caps {
                if t <= t_min || t >= *limit {
                    continue;
                }
                let p = ray.at(t);
                if let Some(q) = self.section(DVec3::new(p.x, y, p.z)) {
                    if self.inside_section(q) {
                        *limit = emit(LocalHit::new(t, DVec3::new(0.0, ny, 0.0), q));
                    }
                }
            }
        };
        let mut limit = t_max;
        if CAPS_FIRST {
            test_caps(&mut limit, emit);
        }
        let side = |i: usize| {
            if limit <= t_min {
                return;
            }
            let seg = &self.region.segments[i];
            let mut c = [0.0; 4];
            for (ci, (x, z)) in c.iter_mut().zip(seg.x.iter().zip(&seg.y)) {
                *ci = cx * x + cz * z;
            }
            c[0] += c0;
            if keeps_sign(&c) {
                return;
            }
            let mut roots = [0.0; 3];
            let n = roots01(&c, &mut roots);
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
                if t <= t_min || t >= limit {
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
                let n2 = DVec2::new(n.x, n.z);
                let along = n2.dot(DVec2::new(tan.y, -tan.x));
                let inner = inner_side[i];
                let flip = if inner != 0 && along != 0.0 {
                    (along > 0.0) == (inner > 0)
                } else {
                    let e = 1e-7 * (1.0 + q.length());
                    let probe = n2.normalize_or_zero() * e;
                    let qs = if self.conic { q } else { DVec2::new(p.x, p.z) };
                    self.inside_section(qs + probe)
                };
                if flip {
                    n = -n;
                }
                limit = emit(LocalHit::new(t, n, DVec2::new(q.x, q.y)));
            }
        };
        // The ray's footprint in the curve plane, to skip far segments. A
        // conic prism's section of a point is the central projection
        // (x/y, z/y), which maps the ray's piece on one side of y = 0 to a
        // straight piece too.
        let p1 = o + d * s_max;
        if !self.conic {
            let (q0, q1) = (DVec2::new(o.x, o.z), DVec2::new(p1.x, p1.z));
            self.region.for_each_near(q0.min(q1), q0.max(q1), side);
        } else if (o.y > 0.0 && p1.y > 0.0) || (o.y < 0.0 && p1.y < 0.0) {
            let (q0, q1) = (
                DVec2::new(o.x / o.y, o.z / o.y),
                DVec2::new(p1.x / p1.y, p1.z / p1.y),
            );
            let pad = 1e-9 * (1.0 + q0.abs().max(q1.abs()).max_element());
            self.region
                .for_each_near(q0.min(q1) - pad, q0.max(q1) + pad, side);
        } else {
            (0..self.region.segments.len()).for_each(side);
        }
        if !CAPS_FIRST {
            test_caps(&mut limit, emit);
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        if p.y < self.y0 || p.y > self.y1 || !self.bounds.contains(p) {
            return false;
        }
        self.section(p).is_some_and(|q| self.inside_section(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::SplineKind;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn straight_segments_are_apart_only_when_clear() {
        let a = (v(0.0, 0.0), v(1.0, 0.0));
        assert!(lines_apart(a, (v(0.0, 1.0), v(1.0, 1.0)), 1e-6));
        assert!(lines_apart(a, (v(2.0, -1.0), v(2.0, 1.0)), 1e-6));
        // Crossing, touching at an end, and passing just within eps.
        assert!(!lines_apart(a, (v(0.5, -1.0), v(0.5, 1.0)), 1e-6));
        assert!(!lines_apart(a, (v(0.5, 0.0), v(0.5, 1.0)), 1e-6));
        assert!(!lines_apart(a, (v(0.5, 1e-7), v(0.5, 1.0)), 1e-6));
        assert!(!lines_apart(a, (v(-1.0, -1.0), v(2.0, 2.0)), 1e-6));
    }

    /// The star of objects/prism1.pov, whose segments' boxes meet at
    /// corners: each segment knows its inner side, and it is the side a
    /// probe finds inside.
    #[test]
    fn straight_segments_with_meeting_boxes_know_their_inner_side() {
        let points = [
            v(0.2, -1.0),
            v(0.2, 0.2),
            v(1.0, -0.2),
            v(1.0, 0.2),
            v(0.2, 1.0),
            v(-0.2, 1.0),
            v(-1.0, 0.2),
            v(-1.0, -0.2),
            v(-0.2, 0.2),
            v(-0.2, -1.0),
            v(0.2, -1.0),
        ];
        let region = Region::new(prism_segments(SplineKind::Linear, &points));
        let sides = inner_sides(&region);
        for (seg, &side) in region.segments.iter().zip(&sides) {
            assert_ne!(side, 0, "{seg:?}");
            let t = seg.tangent(0.5);
            let n = DVec2::new(t.y, -t.x).normalize() * 1e-4;
            assert_eq!(region.inside(seg.at(0.5) + n), side > 0, "{seg:?}");
        }
        // A segment crossed by another keeps no side.
        let crossed = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(0.0, 1.0),
            v(2.0, 1.0),
            v(0.0, 0.0),
        ];
        let region = Region::new(prism_segments(SplineKind::Linear, &crossed));
        assert!(inner_sides(&region).contains(&0));
    }
}
