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
    /// Per segment: the y range and the largest radius, to skip segments a
    /// ray cannot meet.
    extents: Vec<(f64, f64, f64)>,
    /// Segments by height: the y range of the bounds cut into equal bands,
    /// band `b` listing the segments whose y range meets it
    /// (`band_segs[band_start[b]..band_start[b + 1]]`), so that a ray and
    /// the inside test only visit the segments at the heights they reach.
    band_start: Vec<u32>,
    band_segs: Vec<u32>,
    bounds: Aabb,
}

/// Multiplies two polynomials given by ascending coefficients.
pub(crate) fn poly_mul(a: &[f64], b: &[f64], out: &mut [f64]) {
    out[..a.len() + b.len() - 1].fill(0.0);
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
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
                (lo.y, hi.y, lo.x.abs().max(hi.x.abs()))
            })
            .collect();
        let r = extents.iter().fold(0.0f64, |m, e| m.max(e.2));
        let y0 = extents.iter().fold(f64::INFINITY, |m, e| m.min(e.0));
        let y1 = extents.iter().fold(f64::NEG_INFINITY, |m, e| m.max(e.1));
        let bounds = Aabb::new(DVec3::new(-r, y0, -r), DVec3::new(r, y1, r));
        let bands = segments.len().clamp(1, 1024);
        let mut lathe = Lathe {
            segments,
            extents,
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
                if e.0 <= hi && e.1 >= lo {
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
        let (a, b, c) = (
            d.x * d.x + d.z * d.z,
            o.x * d.x + o.z * d.z,
            o.x * o.x + o.z * o.z,
        );
        let nseg = self.segments.len() as f64;
        let mut roots = [0.0; MAX_DEGREE];
        let push = |t_unit: f64, seg: usize, s: f64, out: &mut Vec<LocalHit>| {
            let t = t0 + t_unit / len;
            if t <= t_min || t >= t_max || t > u1 * (1.0 + 1e-9) + 1e-9 {
                return;
            }
            let p = ray.at(t);
            let sg = &self.segments[seg];
            let tan = sg.tangent(s);
            let r = DVec2::new(p.x, p.z).length();
            let radial = if r > 0.0 {
                DVec2::new(p.x, p.z) / r
            } else {
                DVec2::X
            };
            // The curve's normal in the (r, y) plane, then turned outwards
            // by testing which side is inside.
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
            let v = (seg as f64 + s) / nseg;
            out.push(LocalHit::new(t, n, DVec2::new(u, v)));
        };
        let horizontal = d.y.abs() < 1e-9;
        // The bands the ray's stretch inside the bounds passes; a segment
        // listed in several of them is tested in the first of those only.
        let (ya, yb) = {
            let y_end = o.y + d.y * ((u1 - u0) * len);
            (o.y.min(y_end), o.y.max(y_end))
        };
        let (b0, b1) = (self.band_of(ya), self.band_of(yb));
        let band_segs =
            &self.band_segs[self.band_start[b0] as usize..self.band_start[b1 + 1] as usize];
        for (k_in, &si) in band_segs.iter().enumerate() {
            let i = si as usize;
            // Position k_in lies in some band b >= b0; skip the segment if
            // an earlier band of the ray's range listed it already.
            let first = self.band_of(self.extents[i].0).max(b0);
            let pos = self.band_start[b0] as usize + k_in;
            if pos < self.band_start[first] as usize || pos >= self.band_start[first + 1] as usize {
                continue;
            }
            let seg = &self.segments[i];
            let (ylo, yhi, rmax) = self.extents[i];
            // Skip segments whose slab the ray misses.
            if horizontal {
                if o.y < ylo || o.y > yhi {
                    continue;
                }
            } else {
                let (ta, tb) = ((ylo - o.y) / d.y, (yhi - o.y) / d.y);
                let (ta, tb) = (ta.min(tb).max(0.0), ta.max(tb));
                if tb < 0.0 {
                    continue;
                }
                // The ray's nearest approach to the axis within the slab.
                let m = if a > 0.0 { (-b / a).clamp(ta, tb) } else { ta };
                if a * m * m + 2.0 * b * m + c > rmax * rmax * (1.0 + 1e-9) + 1e-12 {
                    continue;
                }
            }
            let k = seg.degree();
            let ys = [seg.y[0] - o.y, seg.y[1], seg.y[2], seg.y[3]];
            let xs = seg.x;
            if horizontal {
                let n = roots_in(&ys[..=k], 0.0, 1.0, &mut roots);
                for &s in &roots[..n] {
                    let r = seg.at(s).x;
                    let disc = b * b - a * (c - r * r);
                    if a == 0.0 || disc < 0.0 {
                        continue;
                    }
                    let q = disc.sqrt();
                    for t in [(-b - q) / a, (-b + q) / a] {
                        push(t, i, s, out);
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
                push(t, i, s, out);
            }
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
            if q.y < e.0 || q.y > e.1 {
                continue;
            }
            let n = seg.solve_y(q.y, &mut roots);
            crossings += roots[..n].iter().filter(|&&s| seg.at(s).x > q.x).count();
        }
        crossings % 2 == 1
    }
}
