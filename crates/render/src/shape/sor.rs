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
use std::f64::consts::TAU;

use super::roots::{roots_in, MAX_DEGREE};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Sor {
    /// Per segment: y range and [D, C, B, A] (ascending powers of h).
    segments: Vec<(f64, f64, [f64; 4])>,
    base: (f64, f64),
    cap: (f64, f64),
    open: bool,
    bounds: Aabb,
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
            segments.push((p1.y, p2.y, c));
        }
        let first = points[1];
        let last = points[points.len() - 2];
        Some(Sor {
            bounds: Aabb::new(
                DVec3::new(-rmax, first.y, -rmax),
                DVec3::new(rmax, last.y, rmax),
            ),
            segments,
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
            .find(|s| y >= s.0 && y <= s.1)
            .or_else(|| self.segments.last().filter(|s| y == s.1))?;
        Some(super::roots::eval(&seg.2, y))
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
            .position(|s| p.y <= s.1)
            .unwrap_or(n.saturating_sub(1));
        let v = self.segments.get(k).map_or(0.0, |&(y0, y1, _)| {
            let s = if y1 > y0 { (p.y - y0) / (y1 - y0) } else { 0.0 };
            (k as f64 + s.clamp(0.0, 1.0)) / n as f64
        });
        DVec2::new(u, v)
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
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
        let (a, b, c) = (
            d.x * d.x + d.z * d.z,
            2.0 * (o.x * d.x + o.z * d.z),
            o.x * o.x + o.z * o.z,
        );
        let mut roots = [0.0; MAX_DEGREE];
        for &(y0, y1, k) in &self.segments {
            // x² + z² - r²(y) along the ray: a cubic in the unit parameter.
            let (ta, tb) = if d.y != 0.0 {
                let (ta, tb) = ((y0 - o.y) / d.y, (y1 - o.y) / d.y);
                (ta.min(tb), ta.max(tb))
            } else if o.y >= y0 && o.y <= y1 {
                (0.0, (t_max - u0) * len)
            } else {
                continue;
            };
            let ta = ta.max(0.0);
            if tb < ta {
                continue;
            }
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
                    let p = ray.at(t);
                    let dr2 = k[1] + 2.0 * k[2] * p.y + 3.0 * k[3] * p.y * p.y;
                    out.push(LocalHit::new(
                        t,
                        DVec3::new(2.0 * p.x, -dr2, 2.0 * p.z),
                        self.uv(p),
                    ));
                }
            }
        }
        if self.open || d.y == 0.0 {
            return;
        }
        for (y, r, ny) in [
            (self.base.0, self.base.1, -1.0),
            (self.cap.0, self.cap.1, 1.0),
        ] {
            let s = (y - o.y) / d.y;
            let t = u0 + s / len;
            if t > t_min && t < t_max {
                let p = ray.at(t);
                if p.x * p.x + p.z * p.z <= r * r {
                    out.push(LocalHit::new(t, DVec3::new(0.0, ny, 0.0), self.uv(p)));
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
