//! `isosurface { function { f(x,y,z) } [contained_by { box { <-1,-1,-1>,
//! <1,1,1> } | sphere { C, r } }] [threshold 0] [accuracy 0.001]
//! [max_gradient 1.1] [evaluate a, b, c] [open] [max_trace 1 |
//! all_intersections] }`: the surface f = threshold inside its container;
//! inside is where f < threshold. Unless `open`, the container's surface
//! closes the solid where it cuts through the inside.
//!
//! Search: with the gradient bounded by `max_gradient` G, f cannot reach
//! the threshold within |f - threshold| / G of a point, so the ray may
//! advance by that much (at least `accuracy`). It tries 1.6 times as far,
//! kept when the free distances of both ends cover the step, else it takes
//! the plain step and keeps to plain steps from there; a sign change found
//! that way is narrowed by bisection down to `accuracy`. Normals are central
//! differences of f. `max_trace` limits how many surface crossings a ray
//! reports (all with `all_intersections`).

use glam::{DVec2, DVec3};
use scene::function::Function;
use scene::ContainedBy;

use super::LocalHit;
use crate::math::{Aabb, Ray};

/// Steps a ray may take before it is given up (a function far steeper than
/// its max_gradient would otherwise stall the search).
const MAX_STEPS: usize = 20_000;

/// Steps are stretched to this multiple of the distance the gradient bound
/// guarantees free of the surface, as long as the free balls around the
/// two ends of a step still meet (over-relaxed sphere tracing, Keinert et
/// al. 2014): no crossing the bound rules out is skipped.
const OVER_RELAXATION: f64 = 1.6;

#[derive(Clone, Debug, PartialEq)]
pub struct Isosurface {
    function: Function,
    container: ContainedBy,
    threshold: f64,
    accuracy: f64,
    max_gradient: f64,
    open: bool,
    max_hits: usize,
}

impl Isosurface {
    pub fn new(iso: &scene::Isosurface) -> Isosurface {
        let max_gradient = match iso.evaluate {
            // `evaluate P0, P1, P2`: POV-Ray adapts the gradient from P0 as
            // a lower bound; using it as the bound keeps the search safe.
            Some([p0, _, _]) if p0 > 0.0 => p0.max(iso.max_gradient),
            _ => iso.max_gradient,
        };
        Isosurface {
            // Evaluated many times a ray: fused and folded, same values.
            function: iso.function.optimized(),
            container: iso.contained_by,
            threshold: iso.threshold,
            accuracy: iso.accuracy.max(1e-7),
            max_gradient: max_gradient.abs().max(1e-6),
            open: iso.open,
            max_hits: if iso.all_intersections {
                usize::MAX
            } else {
                iso.max_trace.max(1) as usize
            },
        }
    }

    fn f(&self, p: DVec3) -> f64 {
        self.function.eval(&[p.x, p.y, p.z]) - self.threshold
    }

    fn gradient(&self, p: DVec3) -> DVec3 {
        let e = self.accuracy.max(1e-6);
        let g = |a: DVec3| self.f(p + a) - self.f(p - a);
        DVec3::new(
            g(DVec3::new(e, 0.0, 0.0)),
            g(DVec3::new(0.0, e, 0.0)),
            g(DVec3::new(0.0, 0.0, e)),
        )
    }

    pub fn bounds(&self) -> Aabb {
        match self.container {
            ContainedBy::Box { corner1, corner2 } => Aabb::new(corner1, corner2),
            ContainedBy::Sphere { center, radius } => {
                Aabb::new(center - DVec3::splat(radius), center + DVec3::splat(radius))
            }
        }
    }

    fn in_container(&self, p: DVec3) -> bool {
        match self.container {
            ContainedBy::Box { corner1, corner2 } => {
                p.cmpge(corner1.min(corner2)).all() && p.cmple(corner1.max(corner2)).all()
            }
            ContainedBy::Sphere { center, radius } => {
                (p - center).length_squared() <= radius * radius
            }
        }
    }

    /// The ray's span in the container, with the container's normals there.
    fn span(&self, ray: &Ray) -> Option<(f64, f64, DVec3, DVec3)> {
        match self.container {
            ContainedBy::Box { corner1, corner2 } => {
                let (lo, hi) = (corner1.min(corner2), corner1.max(corner2));
                let inv = ray.dir.recip();
                let t0 = (lo - ray.origin) * inv;
                let t1 = (hi - ray.origin) * inv;
                let (near, far) = (t0.min(t1), t0.max(t1));
                let (a, b) = (near.max_element(), far.min_element());
                if a > b || a.is_nan() || b.is_nan() {
                    return None;
                }
                let axis_n = |v: DVec3, t: f64, sign: f64| {
                    let i = (0..3).find(|&i| v[i] == t).unwrap_or(0);
                    let mut n = DVec3::ZERO;
                    n[i] = sign * ray.dir[i].signum();
                    n
                };
                Some((a, b, axis_n(near, a, -1.0), axis_n(far, b, 1.0)))
            }
            ContainedBy::Sphere { center, radius } => {
                let w = ray.origin - center;
                let (qa, qb, qc) = (
                    ray.dir.length_squared(),
                    w.dot(ray.dir),
                    w.length_squared() - radius * radius,
                );
                let disc = qb * qb - qa * qc;
                if disc < 0.0 || qa == 0.0 {
                    return None;
                }
                let r = disc.sqrt();
                let (a, b) = ((-qb - r) / qa, (-qb + r) / qa);
                Some((a, b, ray.at(a) - center, ray.at(b) - center))
            }
        }
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((a, b, na, nb)) = self.span(ray) else {
            return;
        };
        let len = ray.dir.length();
        if len == 0.0 {
            return;
        }
        let (lo, hi) = (a.max(t_min), b.min(t_max));
        if lo >= hi {
            return;
        }
        let mut found = 0;
        // The container's walls where they cut the inside.
        if !self.open && a > t_min && a < t_max && self.f(ray.at(a)) < 0.0 {
            out.push(LocalHit::new(a, na, DVec2::ZERO));
            found += 1;
        }
        // Distances below are in object units along the unit direction.
        // Reciprocals keep two divisions out of the step's dependency chain.
        let step_min = self.accuracy;
        let (inv_gradient, inv_len) = (1.0 / self.max_gradient, 1.0 / len);
        let mut t = lo;
        let mut ft = self.f(ray.at(t));
        let mut steps = 0;
        let mut relax = OVER_RELAXATION;
        while t < hi && found < self.max_hits && steps < MAX_STEPS {
            steps += 1;
            let free = ft.abs() * inv_gradient;
            let safe = free.max(step_min);
            // Below `accuracy` the step is not bounded by the gradient.
            let stretch = if free > step_min { relax } else { 1.0 };
            let mut tn = (t + stretch * safe * inv_len).min(hi);
            let mut fn_ = self.f(ray.at(tn));
            if stretch > 1.0
                && (ft < 0.0) == (fn_ < 0.0)
                && (tn - t) * len > safe + fn_.abs() * inv_gradient
            {
                // The two balls free of the surface leave a gap between
                // them that may hide a pair of crossings: take the safe
                // step, and no longer stretch steps on this ray.
                relax = 1.0;
                steps += 1;
                tn = (t + safe * inv_len).min(hi);
                fn_ = self.f(ray.at(tn));
            }
            if (ft < 0.0) != (fn_ < 0.0) {
                let (mut x, mut y, neg_x) = (t, tn, ft < 0.0);
                while (y - x) * len > self.accuracy * 0.5 {
                    let m = 0.5 * (x + y);
                    if (self.f(ray.at(m)) < 0.0) == neg_x {
                        x = m;
                    } else {
                        y = m;
                    }
                }
                let th = 0.5 * (x + y);
                // A ray leaving the surface (shadow, reflection) starts up to
                // `accuracy` off it: it must not find its own start again.
                let own_start = a < lo && (th - lo) * len < self.accuracy;
                if th > t_min && th < t_max && !own_start {
                    let g = self.gradient(ray.at(th));
                    let n = if g == DVec3::ZERO { -ray.dir } else { g };
                    out.push(LocalHit::new(th, n, DVec2::ZERO));
                    found += 1;
                }
            }
            t = tn;
            ft = fn_;
        }
        if !self.open && b > t_min && b < t_max && found <= self.max_hits && self.f(ray.at(b)) < 0.0
        {
            out.push(LocalHit::new(b, nb, DVec2::ZERO));
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        self.in_container(p) && self.f(p) < 0.0
    }
}
