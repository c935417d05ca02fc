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

/// Parts per group of the coarse bounding test.
const GROUP: usize = 8;

#[derive(Clone, Debug, PartialEq)]
pub struct SphereSweep {
    parts: Vec<(Part, Aabb)>,
    /// The boxes of `parts` in runs of `GROUP` (neighbours along the
    /// sweep, so the runs are compact): a ray or point outside a run's box
    /// is outside all of its parts' boxes, and a curved sweep has hundreds
    /// of parts.
    groups: Vec<Aabb>,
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

/// Whether the ray may meet the box in `(t_min, t_max)`: `Aabb::hit`'s
/// slab test with plain comparisons (a third of its instructions, which go
/// to NaN handling), where an axis whose slab gives NaN (a ray in a face's
/// plane) leaves the span as it is. So it passes wherever `Aabb::hit` does
/// (it can only also pass a box a ray grazes along a face, and a part lies
/// strictly inside its padded box), on a part's box or its run's.
#[inline]
fn meets(b: &Aabb, o: DVec3, inv: DVec3, t_min: f64, t_max: f64) -> bool {
    let (mut near, mut far) = (t_min, t_max);
    // Written out per axis: a loop over the components stays a loop.
    let mut slab = |min: f64, max: f64, o: f64, inv: f64| {
        let a = (min - o) * inv;
        let c = (max - o) * inv;
        let (lo, hi) = if a < c {
            (a, c)
        } else if c <= a {
            (c, a)
        } else {
            return;
        };
        if lo > near {
            near = lo;
        }
        if hi < far {
            far = hi;
        }
    };
    slab(b.min.x, b.max.x, o.x, inv.x);
    slab(b.min.y, b.max.y, o.y, inv.y);
    slab(b.min.z, b.max.z, o.z, inv.z);
    near <= far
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
        let groups = parts
            .chunks(GROUP)
            .map(|run| run.iter().fold(Aabb::EMPTY, |a, p| a.union(p.1)))
            .collect();
        (!parts.is_empty()).then_some(SphereSweep {
            parts,
            groups,
            bounds,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The parts of the runs whose box passes `test`, with their indices,
    /// in order.
    fn parts_where<'a>(
        &'a self,
        test: impl Fn(&Aabb) -> bool + 'a,
    ) -> impl Iterator<Item = (usize, &'a (Part, Aabb))> + 'a {
        self.groups
            .iter()
            .enumerate()
            .filter(move |(_, g)| test(g))
            .flat_map(move |(g, _)| {
                let from = g * GROUP;
                let to = (from + GROUP).min(self.parts.len());
                (from..to).zip(&self.parts[from..to])
            })
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let inv = ray.dir.recip();
        if self.bounds.hit(ray.origin, inv, t_min, t_max).is_none() {
            return;
        }
        let meets = |b: &Aabb| meets(b, ray.origin, inv, t_min, t_max);
        for (i, (part, b)) in self.parts_where(meets) {
            if !meets(b) {
                continue;
            }
            // The part's crossings go straight to `out`; those inside
            // another part are taken out again, the rest keep their order.
            let start = out.len();
            part.intersect(ray, t_min, t_max, out);
            let mut kept = start;
            for k in start..out.len() {
                let h = out[k];
                let p = ray.at(h.t);
                let covered = self
                    .parts_where(|g| g.contains(p))
                    .any(|(j, (q, qb))| j != i && qb.contains(p) && q.inside(p));
                if !covered {
                    out[kept] = h;
                    kept += 1;
                }
            }
            out.truncate(kept);
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        self.bounds.contains(p)
            && self
                .parts_where(|g| g.contains(p))
                .any(|(_, (q, b))| b.contains(p) && q.inside(p))
    }
}
