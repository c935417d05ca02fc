//! `lathe { [linear_spline|quadratic_spline|cubic_spline|bezier_spline]
//! n, <r1, y1>, ... [sturm] }`: a 2-D curve in the (radius, height) plane
//! turned around the y axis. Linear by default; `sturm` is accepted and
//! changes nothing. Inside is decided by the even-odd rule in the (r, y)
//! plane, so a closed curve makes a solid.
//!
//! uv, measured with `uv_mapping` gradients in `povray`: u is the angle
//! around y, 0 at +x rising through +z (so -z, facing the default camera,
//! is 0.75); v the position along the curve, an equal share per segment,
//! from 0 to 1.
//!
//! A ray o + t·d meets the surface where x² + z² = r(s)² and y = y(s).
//! Eliminating t through y gives one polynomial in s of twice the spline
//! degree per segment: a·(y(s) - o_y)² + 2b·d_y·(y(s) - o_y) + c·d_y² =
//! r(s)²·d_y², with a = d_x² + d_z², b = o_x d_x + o_z d_z, c = o_x² + o_z².
//! A horizontal ray (d_y ≈ 0) solves y(s) = o_y first, then the circle.

use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

use super::roots::{roots_in, MAX_DEGREE};
use super::spline::{lathe_segments, Segment};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Lathe {
    segments: Vec<Segment>,
    /// Per segment: the y range and the radius range, to skip segments a
    /// ray cannot meet.
    extents: Vec<Extent>,
    /// A binary hierarchy over runs of neighbouring segments (depth-first
    /// order, the left child follows its parent), each node bounding its
    /// run's heights and radii: a ray visits only the runs whose ring it
    /// can reach, so a lathe of hundreds of points costs a few tests per
    /// ray, not one per segment.
    nodes: Vec<Node>,
    /// Segments by height: the y range of the bounds cut into equal bands,
    /// band `b` listing the segments whose y range meets it
    /// (`band_segs[band_start[b]..band_start[b + 1]]`), so that the inside
    /// test only visits the segments at the height of its point.
    band_start: Vec<u32>,
    band_segs: Vec<u32>,
    bounds: Aabb,
}

/// The y range and the radius range of a segment or of a run of them.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Extent {
    y0: f64,
    y1: f64,
    r_min: f64,
    r_max: f64,
}

impl Extent {
    fn union(self, o: Extent) -> Extent {
        Extent {
            y0: self.y0.min(o.y0),
            y1: self.y1.max(o.y1),
            r_min: self.r_min.min(o.r_min),
            r_max: self.r_max.max(o.r_max),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    extent: Extent,
    /// Leaf: segments `first..first + count`; inner node: `count == 0` and
    /// `first` is the index of the right child.
    first: u32,
    count: u32,
}

/// Segments per leaf of the hierarchy.
const LEAF_SEGMENTS: usize = 2;

/// Multiplies two polynomials given by ascending coefficients.
pub(crate) fn poly_mul(a: &[f64], b: &[f64], out: &mut [f64]) {
    out[..a.len() + b.len() - 1].fill(0.0);
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
}

/// A ray in the lathe's terms, from its bounding box entry at unit speed:
/// height `o_y + d_y·t` and squared distance from the axis
/// `a·t² + 2b·t + c`, for `t` in `[0, t_len]`.
struct RingRay {
    o_y: f64,
    d_y: f64,
    a: f64,
    b: f64,
    c: f64,
    t_len: f64,
    horizontal: bool,
}

impl RingRay {
    /// Whether the ray can meet a curve within `e`: it passes the slab of
    /// heights at a distance from the axis within the radius range.
    fn meets(&self, e: &Extent) -> bool {
        let (ta, tb) = if self.horizontal {
            if self.o_y < e.y0 || self.o_y > e.y1 {
                return false;
            }
            (0.0, self.t_len)
        } else {
            let (ta, tb) = ((e.y0 - self.o_y) / self.d_y, (e.y1 - self.o_y) / self.d_y);
            let (ta, tb) = (ta.min(tb).max(0.0), ta.max(tb).min(self.t_len));
            if ta > tb {
                return false;
            }
            (ta, tb)
        };
        let f = |t: f64| (self.a * t + 2.0 * self.b) * t + self.c;
        // The squared distance is convex in t: its least value is at the
        // nearest approach to the axis, its greatest at an end.
        let m = if self.a > 0.0 {
            (-self.b / self.a).clamp(ta, tb)
        } else {
            ta
        };
        let (near, far) = (f(m), f(ta).max(f(tb)));
        let r_max = e.r_max * (1.0 + 1e-9) + 1e-9;
        let r_min = (e.r_min * (1.0 - 1e-9) - 1e-9).max(0.0);
        near <= r_max * r_max && far >= r_min * r_min
    }
}

impl Lathe {
    /// `None` when the points make no segment.
    pub fn new(kind: scene::SplineKind, points: &[DVec2]) -> Option<Lathe> {
        let segments = lathe_segments(kind, points);
        if segments.is_empty() {
            return None;
        }
        let extents: Vec<_> = segments
            .iter()
            .map(|s| {
                let (lo, hi) = s.bounds();
                let (r0, r1) = (lo.x.abs(), hi.x.abs());
                Extent {
                    y0: lo.y,
                    y1: hi.y,
                    // A segment crossing the axis comes near it.
                    r_min: if lo.x * hi.x > 0.0 { r0.min(r1) } else { 0.0 },
                    r_max: r0.max(r1),
                }
            })
            .collect();
        let r = extents.iter().fold(0.0f64, |m, e| m.max(e.r_max));
        let y0 = extents.iter().fold(f64::INFINITY, |m, e| m.min(e.y0));
        let y1 = extents.iter().fold(f64::NEG_INFINITY, |m, e| m.max(e.y1));
        let bounds = Aabb::new(DVec3::new(-r, y0, -r), DVec3::new(r, y1, r));
        let bands = segments.len().clamp(1, 1024);
        let mut nodes = Vec::with_capacity(2 * segments.len() / LEAF_SEGMENTS + 1);
        build_nodes(&extents, 0, extents.len(), &mut nodes);
        let mut lathe = Lathe {
            segments,
            extents,
            nodes,
            band_start: Vec::new(),
            band_segs: Vec::new(),
            bounds,
        };
        let mut start = vec![0u32; bands + 1];
        let mut segs = Vec::new();
        for (b, st) in start.iter_mut().enumerate().take(bands) {
            *st = segs.len() as u32;
            let (lo, hi) = lathe.band_range(b, bands);
            for (i, e) in lathe.extents.iter().enumerate() {
                if e.y0 <= hi && e.y1 >= lo {
                    segs.push(i as u32);
                }
            }
        }
        start[bands] = segs.len() as u32;
        lathe.band_start = start;
        lathe.band_segs = segs;
        Some(lathe)
    }

    /// The y range of band `b` of `bands`, padded a little so that a
    /// segment ending on a band edge is listed on both sides.
    fn band_range(&self, b: usize, bands: usize) -> (f64, f64) {
        let (y0, y1) = (self.bounds.min.y, self.bounds.max.y);
        let h = (y1 - y0) / bands as f64;
        let pad = 1e-9 * (1.0 + y0.abs().max(y1.abs()));
        (y0 + h * b as f64 - pad, y0 + h * (b + 1) as f64 + pad)
    }

    /// The band holding height `y` (clamped to the bounds).
    fn band_of(&self, y: f64) -> usize {
        let bands = self.band_start.len() - 1;
        let (y0, y1) = (self.bounds.min.y, self.bounds.max.y);
        if y1 <= y0 {
            return 0;
        }
        let f = ((y - y0) / (y1 - y0) * bands as f64).floor();
        if f.is_nan() {
            0
        } else {
            (f.max(0.0) as usize).min(bands - 1)
        }
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.crossings(ray, t_min, t_max, |t, seg, s| {
            out.push(self.hit(ray, t, seg, s));
        });
    }

    /// The nearest hit: the normal and uv are worked out for that one only.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut best: Option<(f64, usize, f64)> = None;
        self.crossings(ray, t_min, t_max, |t, seg, s| {
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, seg, s));
            }
        });
        best.map(|(t, seg, s)| self.hit(ray, t, seg, s))
    }

    /// The hit at ray parameter `t` on segment `seg` at curve parameter `s`.
    fn hit(&self, ray: &Ray, t: f64, seg: usize, s: f64) -> LocalHit {
        let p = ray.at(t);
        let sg = &self.segments[seg];
        let tan = sg.tangent(s);
        let r = DVec2::new(p.x, p.z).length();
        let radial = if r > 0.0 {
            DVec2::new(p.x, p.z) / r
        } else {
            DVec2::X
        };
        // The curve's normal in the (r, y) plane, then turned outwards by
        // testing which side is inside.
        let n2 = DVec2::new(tan.y, -tan.x);
        let mut n = DVec3::new(n2.x * radial.x, n2.y, n2.x * radial.y);
        if n == DVec3::ZERO {
            n = DVec3::new(radial.x, 0.0, radial.y);
        }
        let probe = n.normalize() * 1e-7 * (1.0 + p.length());
        if self.inside(p + probe) && !self.inside(p - probe) {
            n = -n;
        }
        let u = p.z.atan2(p.x).rem_euclid(TAU) / TAU;
        let v = (seg as f64 + s) / self.segments.len() as f64;
        LocalHit::new(t, n, DVec2::new(u, v))
    }

    /// Calls `found(t, segment, s)` for every crossing of the ray with the
    /// curve's surface in `(t_min, t_max)`, in segment order.
    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, mut found: impl FnMut(f64, usize, f64)) {
        let len = ray.dir.length();
        let Some((u0, u1)) = self.bounds.padded(1e-9).hit(
            ray.origin,
            ray.dir.recip(),
            t_min.max(-1e300),
            t_max.min(1e300),
        ) else {
            return;
        };
        if len == 0.0 {
            return;
        }
        // Unit-speed parameter from the bounding box entry, for accuracy.
        let d = ray.dir / len;
        let t0 = u0;
        let o = ray.at(t0);
        let ring = RingRay {
            o_y: o.y,
            d_y: d.y,
            a: d.x * d.x + d.z * d.z,
            b: o.x * d.x + o.z * d.z,
            c: o.x * o.x + o.z * o.z,
            t_len: (u1 - u0) * len * (1.0 + 1e-9) + 1e-9,
            horizontal: d.y.abs() < 1e-9,
        };
        let (a, b, c) = (ring.a, ring.b, ring.c);
        let mut roots = [0.0; MAX_DEGREE];
        let mut push = |t_unit: f64, seg: usize, s: f64| {
            let t = t0 + t_unit / len;
            if t <= t_min || t >= t_max || t > u1 * (1.0 + 1e-9) + 1e-9 {
                return;
            }
            found(t, seg, s);
        };
        let mut stack = [0u32; 64];
        let mut top = 0;
        let mut node = 0usize;
        loop {
            let nd = &self.nodes[node];
            if ring.meets(&nd.extent) {
                if nd.count == 0 {
                    // Left child next, right child later.
                    stack[top] = nd.first;
                    top += 1;
                    node += 1;
                    continue;
                }
                let first = nd.first as usize;
                for i in first..first + nd.count as usize {
                    if nd.count > 1 && !ring.meets(&self.extents[i]) {
                        continue;
                    }
                    let seg = &self.segments[i];
                    let k = seg.degree();
                    let ys = [seg.y[0] - o.y, seg.y[1], seg.y[2], seg.y[3]];
                    let xs = seg.x;
                    if ring.horizontal {
                        let n = roots_in(&ys[..=k], 0.0, 1.0, &mut roots);
                        for &s in &roots[..n] {
                            let r = seg.at(s).x;
                            let disc = b * b - a * (c - r * r);
                            if a == 0.0 || disc < 0.0 {
                                continue;
                            }
                            let q = disc.sqrt();
                            for t in [(-b - q) / a, (-b + q) / a] {
                                push(t, i, s);
                            }
                        }
                        continue;
                    }
                    // a·Y² + 2b·dy·Y + c·dy² - R²·dy² with Y = y(s) - o_y.
                    let mut yy = [0.0; 7];
                    let mut rr = [0.0; 7];
                    poly_mul(&ys[..=k], &ys[..=k], &mut yy);
                    poly_mul(&xs[..=k], &xs[..=k], &mut rr);
                    let mut p = [0.0; 7];
                    for j in 0..=2 * k {
                        p[j] = a * yy[j] - rr[j] * d.y * d.y;
                    }
                    for j in 0..=k {
                        p[j] += 2.0 * b * d.y * ys[j];
                    }
                    p[0] += c * d.y * d.y;
                    let n = roots_in(&p[..=2 * k], 0.0, 1.0, &mut roots);
                    for &s in &roots[..n] {
                        let t = (seg.at(s).y - o.y) / d.y;
                        push(t, i, s);
                    }
                }
            }
            if top == 0 {
                break;
            }
            top -= 1;
            node = stack[top] as usize;
        }
    }

    /// Even-odd rule in the (r, y) plane: crossings of the ray from (r, y)
    /// towards larger radii.
    pub fn inside(&self, p: DVec3) -> bool {
        if !self.bounds.contains(p) {
            return false;
        }
        let q = DVec2::new(DVec2::new(p.x, p.z).length(), p.y);
        let mut roots = [0.0; 3];
        let mut crossings = 0;
        let b = self.band_of(q.y);
        let band = &self.band_segs[self.band_start[b] as usize..self.band_start[b + 1] as usize];
        for &i in band {
            let (seg, e) = (&self.segments[i as usize], &self.extents[i as usize]);
            if q.y < e.y0 || q.y > e.y1 || q.x > e.r_max * (1.0 + 1e-12) + 1e-12 {
                continue;
            }
            let n = seg.solve_y(q.y, &mut roots);
            crossings += roots[..n].iter().filter(|&&s| seg.at(s).x > q.x).count();
        }
        crossings % 2 == 1
    }
}

/// Appends the node over segments `lo..hi` and its subtree.
fn build_nodes(extents: &[Extent], lo: usize, hi: usize, nodes: &mut Vec<Node>) {
    let extent = extents[lo + 1..hi]
        .iter()
        .fold(extents[lo], |u, &e| u.union(e));
    let at = nodes.len();
    nodes.push(Node {
        extent,
        first: lo as u32,
        count: (hi - lo) as u32,
    });
    if hi - lo <= LEAF_SEGMENTS {
        return;
    }
    let mid = lo + (hi - lo) / 2;
    build_nodes(extents, lo, mid, nodes);
    nodes[at].first = nodes.len() as u32;
    nodes[at].count = 0;
    build_nodes(extents, mid, hi, nodes);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit sphere as a lathe of `n` linear segments from pole to pole.
    fn sphere(n: usize) -> Lathe {
        let points: Vec<_> = (0..=n)
            .map(|i| {
                let a = std::f64::consts::PI * (i as f64 / n as f64 - 0.5);
                DVec2::new(a.cos().max(0.0), a.sin())
            })
            .collect();
        Lathe::new(scene::SplineKind::Linear, &points).unwrap()
    }

    #[test]
    fn hierarchy_finds_the_hits_of_a_fine_lathe() {
        let lathe = sphere(400);
        let mut out = Vec::new();
        for k in 0..50 {
            let f = k as f64 / 50.0;
            let origin = DVec3::new(-3.0 + f, 2.0 * f - 1.0, -4.0);
            let target = DVec3::new(0.3 * f, 0.8 - 1.6 * f, 0.1);
            let ray = Ray::new(origin, target - origin);
            out.clear();
            lathe.intersect(&ray, 1e-9, f64::INFINITY, &mut out);
            // The analytic sphere's crossings.
            let (a, b, c) = (
                ray.dir.length_squared(),
                ray.origin.dot(ray.dir),
                ray.origin.length_squared() - 1.0,
            );
            let q = (b * b - a * c).sqrt();
            let expect = [(-b - q) / a, (-b + q) / a];
            let mut ts: Vec<_> = out.iter().map(|h| h.t).collect();
            ts.sort_by(f64::total_cmp);
            // A ray through a vertex meets both segments there.
            ts.dedup();
            assert_eq!(ts.len(), 2, "ray {k}: {ts:?}");
            for (t, e) in ts.iter().zip(expect) {
                assert!((t - e).abs() < 1e-3, "ray {k}: {t} against {e}");
            }
            let near = lathe.nearest(&ray, 1e-9, f64::INFINITY).unwrap();
            assert_eq!(near.t, ts[0]);
            assert!(near.normal.dot(ray.dir) < 0.0, "ray {k}: normal faces in");
        }
    }
}
