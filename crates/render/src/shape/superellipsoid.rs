//! `superellipsoid { <e, n> }`: the points where
//! (|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n) <= 1, inside the box from
//! <-1,-1,-1> to <1,1,1>. e = n = 1 is the unit sphere; small values give
//! rounded boxes. Both exponents must be positive.
//!
//! With r = 2/n the function is N(x, y)^r + |z|^r - 1, N the 2/e-norm of
//! (x, y). For e, n <= 2 (rounded boxes and cylinders, the sphere) both
//! exponents are at least one and the function is convex: along a ray it has
//! at most two roots, and Newton steps taken from the ends of the ray's span
//! in the box approach them from outside without overshooting (a convex
//! function lies above its tangents), so a handful of evaluations find them
//! or prove there are none (the steps cross, or the slope turns). For
//! e, n >= 2 (stars) the function is concave inside each octant, so the same
//! holds for its negation on each piece of the ray between the planes
//! x = 0, y = 0, z = 0. Other exponent pairs are sampled on each piece and
//! a sign change is narrowed by bisection.

use glam::{DVec2, DVec3};

use super::LocalHit;
use crate::math::{Aabb, Ray};

/// Samples per piece of the ray between the coordinate planes.
const SAMPLES: usize = 24;

#[derive(Clone, Debug, PartialEq)]
pub struct Superellipsoid {
    /// 2/e, e/n and 2/n.
    a: f64,
    b: f64,
    c: f64,
    /// The same exponents as integers where they are whole numbers (the
    /// common e, n = 1, 0.5, 0.25, 0.2, ...): `powi` costs a few
    /// multiplications where `powf` costs a logarithm and an exponential.
    ai: Option<i32>,
    bi: Option<i32>,
    ci: Option<i32>,
}

#[inline]
fn pow(x: f64, e: f64, ei: Option<i32>) -> f64 {
    match ei {
        Some(1) => x,
        Some(i) => x.powi(i),
        None => x.powf(e),
    }
}

fn whole(e: f64) -> Option<i32> {
    (e == e.round() && (1.0..=64.0).contains(&e)).then_some(e as i32)
}

impl Superellipsoid {
    pub fn new(e: f64, n: f64) -> Option<Superellipsoid> {
        // POV-Ray clamps the exponents away from zero.
        let (e, n) = (e.max(1e-3), n.max(1e-3));
        let (a, b, c) = (2.0 / e, e / n, 2.0 / n);
        (e.is_finite() && n.is_finite()).then_some(Superellipsoid {
            a,
            b,
            c,
            ai: whole(a),
            bi: whole(b),
            ci: whole(c),
        })
    }

    fn eval(&self, p: DVec3) -> f64 {
        let p = p.abs();
        let xy = pow(p.x, self.a, self.ai) + pow(p.y, self.a, self.ai);
        pow(xy, self.b, self.bi) + pow(p.z, self.c, self.ci) - 1.0
    }

    fn gradient(&self, p: DVec3) -> DVec3 {
        let q = p.abs();
        let xy = q.x.powf(self.a) + q.y.powf(self.a);
        let k = if xy > 0.0 {
            self.b * xy.powf(self.b - 1.0) * self.a
        } else {
            0.0
        };
        let g = |v: f64, e: f64| if v > 0.0 { v.powf(e - 1.0) } else { 0.0 };
        DVec3::new(
            k * g(q.x, self.a) * p.x.signum(),
            k * g(q.y, self.a) * p.y.signum(),
            self.c * g(q.z, self.c) * p.z.signum(),
        )
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0))
    }

    /// The function and its derivative along the ray at `t`.
    #[inline]
    fn eval_slope(&self, ray: &Ray, t: f64) -> (f64, f64) {
        let p = ray.at(t);
        let q = p.abs();
        // d|v|^e/dt = e |v|^(e-1) sign(v) dv/dt, written with the power
        // already known; at v = 0 the limit is 0 for e > 1.
        let term = |pw: f64, v: f64, q: f64, e: f64, dv: f64| {
            if dv == 0.0 {
                return 0.0;
            }
            let lim = if q > 0.0 {
                pw / q
            } else if e > 1.0 {
                0.0
            } else if e == 1.0 {
                1.0
            } else {
                f64::INFINITY
            };
            e * lim * dv * v.signum()
        };
        let x = pow(q.x, self.a, self.ai);
        let y = pow(q.y, self.a, self.ai);
        let z = pow(q.z, self.c, self.ci);
        let s = x + y;
        let w = pow(s, self.b, self.bi);
        let dxy = term(x, p.x, q.x, self.a, ray.dir.x) + term(y, p.y, q.y, self.a, ray.dir.y);
        let ds = if s > 0.0 { self.b * w / s * dxy } else { 0.0 };
        (w + z - 1.0, ds + term(z, p.z, q.z, self.c, ray.dir.z))
    }

    /// The roots on `[a, b]` of `sign·f`, a convex function there (`sign` is
    /// 1 or -1), in ascending order.
    fn convex_roots(&self, ray: &Ray, sign: f64, mut a: f64, mut b: f64) -> [Option<f64>; 2] {
        let g = |t: f64| {
            let (f, d) = self.eval_slope(ray, t);
            (sign * f, sign * d)
        };
        let span = b - a;
        let tol = 1e-12 * span.max(1e-300);
        if sign < 0.0 {
            // A piece ends on a coordinate plane, where the slope of
            // |v|^e (e < 1) is infinite and the rounded point may lie on
            // the wrong side: start a hair inside.
            a += 1e-9 * span;
            b -= 1e-9 * span;
        }
        let (ga, mut da) = g(a);
        let (gb, mut db) = g(b);
        match (ga > 0.0, gb > 0.0) {
            (false, false) => [None, None],
            // g > 0 is outside for sign 1, inside for sign -1.
            // Newton from the g > 0 end approaches the root monotonically.
            (true, false) => [Some(self.bracketed(ray, a, b, sign < 0.0, a)), None],
            (false, true) => [Some(self.bracketed(ray, a, b, sign > 0.0, b)), None],
            (true, true) => {
                // Newton from both ends: each iterate stays outside, so a
                // slope pointing away or crossing iterates mean no root. The
                // first point found inside brackets both roots. A step too
                // small to trust (a steep slope) is replaced by a probe just
                // beyond it.
                let (mut a, mut b, mut ga, mut gb) = (a, b, ga, gb);
                let both = |a: f64, m: f64, b: f64| {
                    [
                        Some(self.bracketed(ray, a, m, sign < 0.0, a)),
                        Some(self.bracketed(ray, m, b, sign > 0.0, b)),
                    ]
                };
                for _ in 0..100 {
                    if !(da < 0.0 && db > 0.0) {
                        return [None, None];
                    }
                    let na = (a - ga / da).max(a + tol);
                    let (gn, dn) = g(na);
                    if gn <= 0.0 {
                        return both(a, na, b);
                    }
                    (a, ga, da) = (na, gn, dn);
                    let nb = (b - gb / db).min(b - tol);
                    if nb <= a {
                        return [None, None];
                    }
                    let (gn, dn) = g(nb);
                    if gn <= 0.0 {
                        return both(a, nb, b);
                    }
                    (b, gb, db) = (nb, gn, dn);
                }
                // Still creeping after 100 steps: a graze, no hit.
                [None, None]
            }
        }
    }

    /// The root of f on `[a, b]`, where f changes sign once (`a_inside`: f
    /// is negative at `a`): Newton steps kept inside the bracket, bisection
    /// where they leave it. The first step is taken from `start`.
    fn bracketed(&self, ray: &Ray, mut a: f64, mut b: f64, a_inside: bool, start: f64) -> f64 {
        // Steps shorter than `tol` are lengthened to it, so that a root near
        // a steep slope is passed and bracketed instead of crept up on.
        let tol = 1e-13 * a.abs().max(b.abs()).max(1e-300);
        let mut t = start;
        for _ in 0..100 {
            let (f, d) = self.eval_slope(ray, t);
            if f == 0.0 {
                return t;
            }
            if (f < 0.0) == a_inside {
                a = t;
            } else {
                b = t;
            }
            if b - a <= 2.0 * tol {
                break;
            }
            let newton = t - f / d;
            let mut next = if d.is_finite() && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            if (next - t).abs() < tol {
                next = (t + tol.copysign(next - t)).clamp(a, b);
            }
            t = next;
        }
        0.5 * (a + b)
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((t0, t1)) =
            self.bounds()
                .padded(1e-9)
                .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
        let mut push = |t: f64| {
            if t > t_min && t < t_max {
                out.push(LocalHit::new(t, self.gradient(ray.at(t)), DVec2::ZERO));
            }
        };
        let convex = self.a >= 1.0 && self.c >= 1.0;
        if convex {
            for t in self.convex_roots(ray, 1.0, t0, t1).into_iter().flatten() {
                push(t);
            }
            return;
        }
        // Break points: the box span and the coordinate plane crossings.
        let mut cuts = [t0, t1, t0, t0, t0];
        let mut n = 2;
        for a in 0..3 {
            if ray.dir[a] != 0.0 {
                let t = -ray.origin[a] / ray.dir[a];
                if t > t0 && t < t1 {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
        let cuts = &mut cuts[..n];
        cuts.sort_by(f64::total_cmp);
        if self.a <= 1.0 && self.c <= 1.0 {
            for w in cuts.windows(2) {
                if w[1] > w[0] {
                    for t in self
                        .convex_roots(ray, -1.0, w[0], w[1])
                        .into_iter()
                        .flatten()
                    {
                        push(t);
                    }
                }
            }
            return;
        }
        let mut ts = [0.0; SAMPLES + 1];
        let mut fs = [0.0; SAMPLES + 1];
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            for i in 0..=SAMPLES {
                ts[i] = a + (b - a) * i as f64 / SAMPLES as f64;
                fs[i] = self.eval(ray.at(ts[i]));
            }
            for i in 0..SAMPLES {
                if (fs[i] < 0.0) != (fs[i + 1] < 0.0) {
                    push(self.bisect(ray, ts[i], ts[i + 1], fs[i] < 0.0));
                } else if i > 0 && fs[i] > 0.0 && fs[i] < fs[i - 1] && fs[i] <= fs[i + 1] {
                    // A dip between samples may cross the surface twice
                    // (a ray grazing an edge): find its lowest point.
                    let m = self.minimum(ray, ts[i - 1], ts[i + 1]);
                    if self.eval(ray.at(m)) < 0.0 {
                        push(self.bisect(ray, ts[i - 1], m, false));
                        push(self.bisect(ray, m, ts[i + 1], true));
                    }
                }
            }
        }
    }

    /// Golden-section search for the lowest value of f on [a, b].
    fn minimum(&self, ray: &Ray, mut a: f64, mut b: f64) -> f64 {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let (mut fc, mut fd) = (self.eval(ray.at(c)), self.eval(ray.at(d)));
        for _ in 0..40 {
            if fc < 0.0 {
                return c;
            }
            if fd < 0.0 {
                return d;
            }
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = self.eval(ray.at(c));
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = self.eval(ray.at(d));
            }
        }
        0.5 * (a + b)
    }

    fn bisect(&self, ray: &Ray, mut a: f64, mut b: f64, a_inside: bool) -> f64 {
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if (self.eval(ray.at(m)) < 0.0) == a_inside {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }

    pub fn inside(&self, p: DVec3) -> bool {
        p.abs().max_element() <= 1.0 && self.eval(p) < 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sign change of the function along the ray, found by dense
    /// sampling of the box span.
    fn brute(s: &Superellipsoid, ray: &Ray) -> Vec<f64> {
        let Some((t0, t1)) = s.bounds().hit(ray.origin, ray.dir.recip(), 0.0, 1e9) else {
            return Vec::new();
        };
        let n = 20_000;
        let mut out = Vec::new();
        let mut prev = s.eval(ray.at(t0)) < 0.0;
        for i in 1..=n {
            let t = t0 + (t1 - t0) * i as f64 / n as f64;
            let now = s.eval(ray.at(t)) < 0.0;
            if now != prev {
                out.push(t);
            }
            prev = now;
        }
        out
    }

    #[test]
    fn roots_match_dense_sampling() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for (e, n) in [
            (0.25, 0.25),
            (1.0, 0.2),
            (1.0, 1.0),
            (2.5, 2.5),
            (3.0, 3.0),
            (0.5, 2.5),
        ] {
            let s = Superellipsoid::new(e, n).unwrap();
            for _ in 0..200 {
                let origin = DVec3::new(rnd(), rnd(), rnd()) * 3.0;
                let target = DVec3::new(rnd(), rnd(), rnd()) * 0.9;
                let ray = Ray::new(origin, target - origin);
                let mut hits = Vec::new();
                s.intersect(&ray, 1e-9, 1e9, &mut hits);
                let want = brute(&s, &ray);
                let got: Vec<f64> = hits.iter().map(|h| h.t).collect();
                let step = 3e-4;
                // Dense sampling misses pairs of roots closer than its step.
                if want.len() == got.len() {
                    for (g, w) in got.iter().zip(&want) {
                        assert!(
                            (g - w).abs() < step,
                            "<{e},{n}> {ray:?}: {got:?} vs {want:?}"
                        );
                    }
                } else {
                    assert!(
                        got.len() > want.len() && got.windows(2).any(|p| p[1] - p[0] < step),
                        "<{e},{n}> {ray:?}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }
}
