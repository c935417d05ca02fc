//! `sphere_sweep { linear_spline | b_spline | cubic_spline n, <C1>, r1, ...
//! [tolerance 1e-6] }`: the space a sphere of varying radius fills moving
//! along a spline through (or near) the given spheres.
//!
//! A linear sweep is exactly the union of its spheres and of the cones
//! tangent to each neighbouring pair. The curved sweeps (a uniform cubic
//! B-spline, or a Catmull-Rom cubic through the inner spheres; the first and
//! last sphere only steer, n - 3 segments) are sampled into short linear
//! pieces and built the same way, which is accurate well below a pixel for
//! the sample counts used. The surface is every part's surface not inside
//! another part; inside is inside any part.

use glam::DVec3;
use scene::SweepKind;

use super::cone::Cone;
use super::sphere::Sphere;
use super::LocalHit;
use crate::math::{Aabb, Ray};

/// Linear pieces per spline segment.
const PIECES_PER_SEGMENT: usize = 24;

#[derive(Clone, Debug, PartialEq)]
enum Part {
    Sphere(Sphere),
    Cone(Cone),
}

impl Part {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        match self {
            Part::Sphere(s) => s.intersect(ray, t_min, t_max, out),
            Part::Cone(c) => c.intersect(ray, t_min, t_max, out),
        }
    }

    fn inside(&self, p: DVec3) -> bool {
        match self {
            Part::Sphere(s) => s.inside(p),
            Part::Cone(c) => c.inside(p),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct SphereSweep {
    parts: Vec<(Part, Aabb)>,
    bounds: Aabb,
}

/// The spheres along the sweep's centre line, densely for curved kinds.
fn samples(kind: SweepKind, s: &[(DVec3, f64)]) -> Vec<(DVec3, f64)> {
    let point = |i: usize| s[i].0.extend(s[i].1);
    let mut out = Vec::new();
    match kind {
        SweepKind::Linear => return s.to_vec(),
        SweepKind::BSpline | SweepKind::CubicSpline => {
            for i in 0..s.len().saturating_sub(3) {
                let (p0, p1, p2, p3) = (point(i), point(i + 1), point(i + 2), point(i + 3));
                let last = i + 4 == s.len();
                let steps = PIECES_PER_SEGMENT + usize::from(last);
                for k in 0..steps {
                    let t = k as f64 / PIECES_PER_SEGMENT as f64;
                    let (t2, t3) = (t * t, t * t * t);
                    let q = if kind == SweepKind::BSpline {
                        (p0 * (1.0 - t).powi(3)
                            + p1 * (3.0 * t3 - 6.0 * t2 + 4.0)
                            + p2 * (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0)
                            + p3 * t3)
                            / 6.0
                    } else {
                        (p1 * 2.0
                            + (p2 - p0) * t
                            + (p0 * 2.0 - p1 * 5.0 + p2 * 4.0 - p3) * t2
                            + (p1 * 3.0 - p0 - p2 * 3.0 + p3) * t3)
                            * 0.5
                    };
                    out.push((q.truncate(), q.w));
                }
            }
        }
    }
    out
}

impl SphereSweep {
    pub fn new(sweep: &scene::SphereSweep) -> Option<SphereSweep> {
        let min = if sweep.kind == SweepKind::Linear {
            2
        } else {
            4
        };
        if sweep.spheres.len() < min {
            return None;
        }
        let pts = samples(sweep.kind, &sweep.spheres);
        let mut parts = Vec::new();
        for &(c, r) in &pts {
            if r > 0.0 {
                parts.push(Part::Sphere(Sphere {
                    center: c,
                    radius: r,
                }));
            }
        }
        for w in pts.windows(2) {
            let ((c1, r1), (c2, r2)) = (w[0], w[1]);
            let d = (c2 - c1).length();
            // One sphere inside the other: no tube between them.
            if d <= (r1 - r2).abs() {
                continue;
            }
            let axis = (c2 - c1) / d;
            // The cone touches both spheres along circles shifted by r·sinα.
            let sin = (r1 - r2) / d;
            let cos = (1.0 - sin * sin).max(0.0).sqrt();
            let (b, t) = (c1 + axis * (r1 * sin), c2 + axis * (r2 * sin));
            if let Some(cone) = Cone::new(b, r1 * cos, t, r2 * cos, true) {
                parts.push(Part::Cone(cone));
            }
        }
        let parts: Vec<(Part, Aabb)> = parts
            .into_iter()
            .map(|p| {
                let b = match &p {
                    Part::Sphere(s) => s.bounds(),
                    Part::Cone(c) => c.bounds(),
                };
                (p, b.padded(1e-9))
            })
            .collect();
        let bounds = parts.iter().fold(Aabb::EMPTY, |a, p| a.union(p.1));
        (!parts.is_empty()).then_some(SphereSweep { parts, bounds })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let inv = ray.dir.recip();
        if self.bounds.hit(ray.origin, inv, t_min, t_max).is_none() {
            return;
        }
        let mut local = Vec::new();
        for (i, (part, b)) in self.parts.iter().enumerate() {
            if b.hit(ray.origin, inv, t_min, t_max).is_none() {
                continue;
            }
            local.clear();
            part.intersect(ray, t_min, t_max, &mut local);
            for h in &local {
                let p = ray.at(h.t);
                let covered = self
                    .parts
                    .iter()
                    .enumerate()
                    .any(|(j, (q, qb))| j != i && qb.contains(p) && q.inside(p));
                if !covered {
                    out.push(*h);
                }
            }
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        self.bounds.contains(p) && self.parts.iter().any(|(q, b)| b.contains(p) && q.inside(p))
    }
}
