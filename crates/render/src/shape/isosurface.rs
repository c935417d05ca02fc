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
//! reports (all with `all_intersections`); the nearest-hit query stops at
//! the first.

use glam::{DVec2, DVec3};
use scene::function::Function;
use scene::ContainedBy;

use super::{HitSink, LocalHit, NearestHit};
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

    /// Offers every crossing in `(t_min, t_max)` (up to `max_trace`).
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut impl HitSink) {
        self.search(ray, t_min, t_max, false, out);
    }

    /// The nearest crossing in `(t_min, t_max)`: the search offers its
    /// crossings nearest first, so it stops at the first one, the hit that
    /// the minimum over `intersect`'s would be.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut sink = NearestHit::default();
        self.search(ray, t_min, t_max, true, &mut sink);
        sink.0
    }

    /// Whether `nearest` finds a hit: the same search, stopped at the first
    /// crossing before its normal is worked out.
    pub fn crosses(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        /// Notes that a crossing was offered, and builds no hit.
        struct Any(bool);
        impl HitSink for Any {
            fn offer(&mut self, _t: f64, _hit: impl FnOnce() -> LocalHit) {
                self.0 = true;
            }
        }
        let mut any = Any(false);
        self.search(ray, t_min, t_max, true, &mut any);
        any.0
    }

    /// The march along the ray, offering crossings in increasing `t`: the
    /// container's near wall, the surface crossings, the far wall. With
    /// `first_only` it returns after the first.
    fn search(&self, ray: &Ray, t_min: f64, t_max: f64, first_only: bool, out: &mut impl HitSink) {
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
        // The container's walls where they cut the inside. Where the near
        // wall is tested, the march starts there (`lo` is `a`), from the
        // same value.
        let mut f_lo = None;
        if !self.open && a > t_min && a < t_max {
            let fa = self.f(ray.at(a));
            if fa < 0.0 {
                out.offer(a, || LocalHit::new(a, na, DVec2::ZERO));
                if first_only {
                    return;
                }
                found += 1;
            }
            f_lo = Some(fa);
        }
        // Distances below are in object units along the unit direction.
        // Reciprocals keep two divisions out of the step's dependency chain.
        let step_min = self.accuracy;
        let (inv_gradient, inv_len) = (1.0 / self.max_gradient, 1.0 / len);
        let mut t = lo;
        let mut ft = f_lo.unwrap_or_else(|| self.f(ray.at(t)));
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
                    out.offer(th, || {
                        let g = self.gradient(ray.at(th));
                        let n = if g == DVec3::ZERO { -ray.dir } else { g };
                        LocalHit::new(th, n, DVec2::ZERO)
                    });
                    if first_only {
                        return;
                    }
                    found += 1;
                }
            }
            t = tn;
            ft = fn_;
        }
        // A march that ran to the far wall has its value there (`t` is
        // `hi`, which is `b` where the wall lies before `t_max`).
        if !self.open
            && b > t_min
            && b < t_max
            && found <= self.max_hits
            && (if t == b { ft } else { self.f(ray.at(b)) }) < 0.0
        {
            out.offer(b, || LocalHit::new(b, nb, DVec2::ZERO));
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        self.in_container(p) && self.f(p) < 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::function::{Fn1, Op};

    /// Two nested shells, | x² + y² + z² - 0.5 | - 0.15: up to four
    /// crossings a ray.
    fn shells() -> Function {
        let sq = |i| [Op::Arg(i), Op::Arg(i), Op::Mul];
        let mut code: Vec<Op> = sq(0).into();
        code.extend(sq(1));
        code.push(Op::Add);
        code.extend(sq(2));
        code.extend([
            Op::Add,
            Op::Const(0.5),
            Op::Sub,
            Op::Call1(Fn1::Abs),
            Op::Const(0.15),
            Op::Sub,
        ]);
        Function::new(vec!["x".into(), "y".into(), "z".into()], code, 3)
    }

    /// The nearest-hit query stops at the first crossing and gives the hit,
    /// to the bit, that the minimum over every crossing gives: open and
    /// closed, box and sphere containers, any max_trace, rays from outside,
    /// inside and on the container's walls.
    #[test]
    fn nearest_is_the_first_of_all_crossings() {
        let mut uniform = crate::math::xorshift(0x2545_f491_4f6c_dd1d);
        let mut random = move || uniform() * 2.0 - 1.0;
        let containers = [
            ContainedBy::Box {
                corner1: DVec3::new(-0.9, -0.7, -1.0),
                corner2: DVec3::new(0.8, 0.9, 0.6),
            },
            ContainedBy::Sphere {
                center: DVec3::new(0.1, 0.0, -0.1),
                radius: 0.85,
            },
        ];
        let (mut hits, mut several) = (0, 0);
        for container in containers {
            for (open, max_trace, all_intersections) in [
                (false, 1, false),
                (true, 2, false),
                (false, 3, true),
                (true, 1, true),
            ] {
                let iso = Isosurface::new(&scene::Isosurface {
                    function: shells(),
                    contained_by: container,
                    threshold: 0.0,
                    accuracy: 1e-4,
                    max_gradient: 2.5,
                    evaluate: None,
                    open,
                    max_trace,
                    all_intersections,
                });
                for i in 0..300 {
                    let origin = DVec3::new(random(), random(), random()) * 2.0;
                    // Aimed at the shells' middle from anywhere (some
                    // rays start inside them or inside the container).
                    let target = DVec3::new(random(), random(), random()) * 0.6;
                    let ray = Ray::new(origin, target - origin);
                    let t_min = if i % 3 == 0 {
                        0.0
                    } else {
                        0.3 * random().abs()
                    };
                    let mut all = Vec::new();
                    iso.intersect(&ray, t_min, f64::INFINITY, &mut all);
                    let want = all.iter().copied().min_by(|a, b| a.t.total_cmp(&b.t));
                    let got = iso.nearest(&ray, t_min, f64::INFINITY);
                    let bits = |h: Option<LocalHit>| {
                        h.map(|h| [h.t, h.normal.x, h.normal.y, h.normal.z].map(f64::to_bits))
                    };
                    assert_eq!(bits(got), bits(want), "ray {ray:?} from {t_min}");
                    hits += usize::from(got.is_some());
                    several += usize::from(all.len() > 1);
                }
            }
        }
        // The rays meet the shells, and often more than once.
        assert!(
            hits > 600 && several > 300,
            "{hits} hits, {several} with more"
        );
    }
}
