//! `sor { n, <r1, y1>, ... <rn, yn> [open] [sturm] }`: a surface of
//! revolution around y whose squared radius is a cubic in the height,
//! r² = A h³ + B h² + C h + D, one cubic per segment. Segment j runs from
//! P[j] to P[j+1] (j = 1 .. n-3, so the first and last points only give the
//! slopes): it matches r² at both ends and the slopes of r² estimated from
//! the neighbours, 2 r(j)·(r(j+1) - r(j-1)) / (h(j+1) - h(j-1)). Unless
//! `open`, flat caps close it at the lowest and highest on-curve points.
//! Inside: between the caps and within the radius. `sturm` changes nothing.
//!
//! uv (measured with `povray`): u is the angle around y, v runs from the
//! bottom cap (0) to the top (1), an equal share per segment.

use glam::{DVec2, DVec3};
use smallvec::SmallVec;
use std::cell::Cell;
use std::f64::consts::TAU;

use super::roots::{roots_in, MAX_DEGREE};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Sor {
    segments: Vec<Segment>,
    /// How far above a segment's largest r² the squared distance from the
    /// axis must stay for the segment to be passed unsolved: a margin far
    /// above the rounding of the cubic's coefficients.
    cull_margin: f64,
    base: (f64, f64),
    cap: (f64, f64),
    open: bool,
    bounds: Aabb,
}

#[derive(Clone, Debug, PartialEq)]
struct Segment {
    y0: f64,
    y1: f64,
    /// r² = k[0] + k[1] y + k[2] y² + k[3] y³ between `y0` and `y1`.
    k: [f64; 4],
    /// The largest r² between `y0` and `y1`.
    r2_max: f64,
}

/// Solves the 4x4 system `m x = b` by Gaussian elimination with pivoting.
fn solve4(mut m: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..4 {
            let f = m[r][col] / m[col][col];
            let pivot = m[col];
            for (x, p) in m[r].iter_mut().zip(pivot).skip(col) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        let s: f64 = (r + 1..4).map(|c| m[r][c] * x[c]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    Some(x)
}

impl Sor {
    /// `None` with fewer than four points or heights that do not rise.
    pub fn new(points: &[DVec2], open: bool) -> Option<Sor> {
        if points.len() < 4 {
            return None;
        }
        let mut segments = Vec::new();
        let mut rmax = 0.0f64;
        for j in 1..points.len() - 2 {
            let (p0, p1, p2, p3) = (points[j - 1], points[j], points[j + 1], points[j + 2]);
            if p2.y <= p1.y || p2.y == p0.y || p3.y == p1.y {
                return None;
            }
            let k1 = 2.0 * p1.x * (p2.x - p0.x) / (p2.y - p0.y);
            let k2 = 2.0 * p2.x * (p3.x - p1.x) / (p3.y - p1.y);
            let row = |h: f64| [h * h * h, h * h, h, 1.0];
            let drow = |h: f64| [3.0 * h * h, 2.0 * h, 1.0, 0.0];
            let x = solve4(
                [row(p1.y), row(p2.y), drow(p1.y), drow(p2.y)],
                [p1.x * p1.x, p2.x * p2.x, k1, k2],
            )?;
            let c = [x[3], x[2], x[1], x[0]];
            // The largest r² on the segment: at the ends or where it turns.
            let mut r2 = (p1.x * p1.x).max(p2.x * p2.x);
            let mut roots = [0.0; MAX_DEGREE];
            let n = roots_in(&[c[1], 2.0 * c[2], 3.0 * c[3]], p1.y, p2.y, &mut roots);
            for &h in &roots[..n] {
                r2 = r2.max(super::roots::eval(&c, h));
            }
            rmax = rmax.max(r2.max(0.0).sqrt());
            segments.push(Segment {
                y0: p1.y,
                y1: p2.y,
                k: c,
                r2_max: r2,
            });
        }
        let first = points[1];
        let last = points[points.len() - 2];
        Some(Sor {
            bounds: Aabb::new(
                DVec3::new(-rmax, first.y, -rmax),
                DVec3::new(rmax, last.y, rmax),
            ),
            segments,
            cull_margin: 1e-6 * rmax * rmax,
            base: (first.y, first.x.abs()),
            cap: (last.y, last.x.abs()),
            open,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn radius2_at(&self, y: f64) -> Option<f64> {
        let seg = self
            .segments
            .iter()
            .find(|s| y >= s.y0 && y <= s.y1)
            .or_else(|| self.segments.last().filter(|s| y == s.y1))?;
        Some(super::roots::eval(&seg.k, y))
    }

    /// POV-Ray's sor uv (measured with `uv_mapping` gradients): u the angle
    /// from +x through +z (-z is 0.75), v rising by 1/segments per segment,
    /// linearly with the height within each.
    fn uv(&self, p: DVec3) -> DVec2 {
        let u = p.z.atan2(p.x).rem_euclid(TAU) / TAU;
        let n = self.segments.len();
        let k = self
            .segments
            .iter()
            .position(|s| p.y <= s.y1)
            .unwrap_or(n.saturating_sub(1));
        let v = self.segments.get(k).map_or(0.0, |&Segment { y0, y1, .. }| {
            let s = if y1 > y0 { (p.y - y0) / (y1 - y0) } else { 0.0 };
            (k as f64 + s.clamp(0.0, 1.0)) / n as f64
        });
        DVec2::new(u, v)
    }

    /// Every crossing, segment by segment from the bottom, then the caps.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let mut found = SmallVec::<[(f64, usize); 8]>::new();
        self.crossings(ray, t_min, t_max, |_| true, |t, part| found.push((t, part)));
        // Stable: each segment's roots stay ascending.
        found.sort_by_key(|&(_, part)| part);
        out.extend(found.iter().map(|&(t, part)| self.hit(ray, t, part)));
    }

    /// The nearest crossing, the first of equal ones in `intersect`'s order
    /// (segments bottom to top, then the base and top caps): the same hit
    /// as the least of `intersect`'s. Segments wholly behind the nearest
    /// crossing so far are not solved, and only the hit kept gets its
    /// normal and uv.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let best: Cell<Option<(f64, usize)>> = Cell::new(None);
        self.crossings(
            ray,
            t_min,
            t_max,
            |from| best.get().is_none_or(|b| from <= b.0),
            |t, part| {
                if best
                    .get()
                    .is_none_or(|b| t < b.0 || (t == b.0 && part < b.1))
                {
                    best.set(Some((t, part)));
                }
            },
        );
        best.get().map(|(t, part)| self.hit(ray, t, part))
    }

    /// The hit at `t` on segment `part`, or on the base (`part` = the
    /// number of segments) or top cap (one more).
    fn hit(&self, ray: &Ray, t: f64, part: usize) -> LocalHit {
        let p = ray.at(t);
        let normal = match self.segments.get(part) {
            Some(seg) => {
                let k = seg.k;
                let dr2 = k[1] + 2.0 * k[2] * p.y + 3.0 * k[3] * p.y * p.y;
                DVec3::new(2.0 * p.x, -dr2, 2.0 * p.z)
            }
            None if part == self.segments.len() => DVec3::new(0.0, -1.0, 0.0),
            None => DVec3::new(0.0, 1.0, 0.0),
        };
        LocalHit::new(t, normal, self.uv(p))
    }

    /// Calls `found(t, part)` for each crossing in `(t_min, t_max)` (`part`
    /// as [`Sor::hit`] takes it). The caps come first and the segments in
    /// the order the ray meets them; `wanted(t)` says whether a segment
    /// whose stretch begins at `t` is still of use.
    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut wanted: impl FnMut(f64) -> bool,
        mut found: impl FnMut(f64, usize),
    ) {
        let len = ray.dir.length();
        let Some((u0, _)) = self
            .bounds
            .padded(1e-9)
            .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
        if len == 0.0 {
            return;
        }
        let d = ray.dir / len;
        let o = ray.at(u0);
        let nseg = self.segments.len();
        if !self.open && d.y != 0.0 {
            for (i, (y, r)) in [self.base, self.cap].into_iter().enumerate() {
                let s = (y - o.y) / d.y;
                let t = u0 + s / len;
                if t > t_min && t < t_max {
                    let p = ray.at(t);
                    if p.x * p.x + p.z * p.z <= r * r {
                        found(t, nseg + i);
                    }
                }
            }
        }
        let (a, b, c) = (
            d.x * d.x + d.z * d.z,
            2.0 * (o.x * d.x + o.z * d.z),
            o.x * o.x + o.z * o.z,
        );
        let mut roots = [0.0; 3];
        for j in 0..nseg {
            // Downward rays meet the segments top first.
            let j = if d.y < 0.0 { nseg - 1 - j } else { j };
            let seg = &self.segments[j];
            // x² + z² - r²(y) along the ray: a cubic in the unit parameter.
            let (ta, tb) = if d.y != 0.0 {
                let (ta, tb) = ((seg.y0 - o.y) / d.y, (seg.y1 - o.y) / d.y);
                (ta.min(tb), ta.max(tb))
            } else if o.y >= seg.y0 && o.y <= seg.y1 {
                (0.0, (t_max - u0) * len)
            } else {
                continue;
            };
            let ta = ta.max(0.0);
            if tb < ta || !wanted(u0 + ta / len) {
                continue;
            }
            // Where the ray stays farther from the axis than the segment
            // ever reaches, x² + z² - r² keeps its sign: nothing to solve.
            let s = if a > 0.0 {
                (-b / (2.0 * a)).clamp(ta, tb)
            } else {
                ta
            };
            if (a * s + b) * s + c > seg.r2_max + self.cull_margin {
                continue;
            }
            let k = seg.k;
            // r²(oy + dy·s) expanded in s.
            let (oy, dy) = (o.y, d.y);
            let r2 = [
                k[0] + k[1] * oy + k[2] * oy * oy + k[3] * oy * oy * oy,
                k[1] * dy + 2.0 * k[2] * oy * dy + 3.0 * k[3] * oy * oy * dy,
                k[2] * dy * dy + 3.0 * k[3] * oy * dy * dy,
                k[3] * dy * dy * dy,
            ];
            let poly = [c - r2[0], b - r2[1], a - r2[2], -r2[3]];
            let n = roots_in(&poly, ta, tb, &mut roots);
            for &s in &roots[..n] {
                let t = u0 + s / len;
                if t > t_min && t < t_max {
                    found(t, j);
                }
            }
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        if p.y < self.base.0 || p.y > self.cap.0 {
            return false;
        }
        self.radius2_at(p.y)
            .is_some_and(|r2| p.x * p.x + p.z * p.z < r2)
    }
}
