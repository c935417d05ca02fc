//! `julia_fractal { <p4> [quaternion|hypercomplex] [sqr|cube|exp|reciprocal|
//! sin|asin|sinh|asinh|cos|acos|cosh|acosh|tan|atan|tanh|atanh|ln|
//! pwr(x, y)] [max_iteration 20] [precision 20] [slice <0,0,0,1>, 0] }`:
//! a 3-D slice of a 4-D Julia set. A point h0 is inside when the sequence
//! h(n+1) = f(h(n)) + p stays within radius 2 (squared norm 4) for
//! `max_iteration` steps. The 3-D point (x, y, z) becomes the 4-D point on
//! the slice hyperplane n·h = d with the same x, y, z (so the normal's
//! fourth component must not be 0).
//!
//! Quaternions multiply non-commutatively; a function f of a quaternion
//! a + v (v the vector part) is f(a + i|v|) with i turned towards v̂, the
//! usual extension. Hypercomplex numbers (ij = k, k² = 1, commutative) split
//! into two complex numbers, z ± w with h = z + k·w, on which f acts alone.
//!
//! Search: rays meet a ball that holds the whole set (`escape_radius`).
//! Outside the set a ray marches by 1.5 times the distance bound G / 2|∇G|
//! of the escape potential G = ln|h_n| (the classic |h| ln|h| / 2|h'| for
//! `sqr`, a lower bound about half the true distance; hypercomplex `sqr` and
//! `cube` split into two complex orbits, each with its own bound), from a
//! tenth of 1/precision to four times it; inside, by 1/precision. A change
//! of inside is narrowed by the Illinois method on a level function that is
//! positive exactly outside and continuous across the surface, with
//! bisection where it is slow. Normals are the potential's gradient.

use glam::{DVec2, DVec3, DVec4};
use scene::JuliaFunction;

use super::LocalHit;
use crate::math::{Aabb, Ray};

const BAILOUT2: f64 = 4.0;
/// The bounding sphere's radius.
const RADIUS: f64 = 2.0;
/// Hypercomplex functions other than sqr and cube escape at |h| > 4 and
/// reach that far: a silhouette of hypercomplex `sin` in `povray` matches
/// this to 1% of its pixels, against 73% with |h| > 2.
const WIDE_BAILOUT2: f64 = 16.0;
const WIDE_RADIUS: f64 = 4.0;
/// Outside, a ray advances by this multiple of the distance bound, which is
/// a lower bound about half the true distance (exactly so for complex `sqr`
/// Julia sets): measured on the golden scenes, 1.5 changes about 0.3% of the
/// quaternion hits (thin features within a step) and saves a third of the
/// steps.
const RELAX: f64 = 1.5;
/// Crossings are narrowed to this (object units): far below what shading
/// can see.
const CROSSING_TOLERANCE: f64 = 1e-10;

#[derive(Clone, Debug, PartialEq)]
pub struct Julia {
    c: DVec4,
    hypercomplex: bool,
    function: JuliaFunction,
    max_iteration: u32,
    step: f64,
    /// w = (d - n.xyz · p) / n.w.
    slice: DVec4,
    slice_distance: f64,
    bailout2: f64,
    radius: f64,
}

type C = DVec2;

fn cmul(a: C, b: C) -> C {
    C::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

fn cdiv(a: C, b: C) -> C {
    let d = b.length_squared();
    if d == 0.0 {
        return C::new(f64::INFINITY, 0.0);
    }
    C::new(a.x * b.x + a.y * b.y, a.y * b.x - a.x * b.y) / d
}

fn cexp(a: C) -> C {
    let e = a.x.exp();
    C::new(e * a.y.cos(), e * a.y.sin())
}

fn cln(a: C) -> C {
    C::new(a.length().ln(), a.y.atan2(a.x))
}

fn csqrt(a: C) -> C {
    let r = a.length();
    let x = ((r + a.x) * 0.5).max(0.0).sqrt();
    let y = ((r - a.x) * 0.5).max(0.0).sqrt().copysign(a.y);
    C::new(x, y)
}

const I: C = C::new(0.0, 1.0);
const ONE: C = C::new(1.0, 0.0);

/// The complex function of a Julia fractal.
fn cfun(f: JuliaFunction, z: C) -> C {
    use JuliaFunction as F;
    let sin = |z: C| C::new(z.x.sin() * z.y.cosh(), z.x.cos() * z.y.sinh());
    let cos = |z: C| C::new(z.x.cos() * z.y.cosh(), -z.x.sin() * z.y.sinh());
    let sinh = |z: C| C::new(z.x.sinh() * z.y.cos(), z.x.cosh() * z.y.sin());
    let cosh = |z: C| C::new(z.x.cosh() * z.y.cos(), z.x.sinh() * z.y.sin());
    match f {
        F::Sqr => cmul(z, z),
        F::Cube => cmul(cmul(z, z), z),
        F::Exp => cexp(z),
        F::Reciprocal => cdiv(ONE, z),
        F::Sin => sin(z),
        F::Cos => cos(z),
        F::Sinh => sinh(z),
        F::Cosh => cosh(z),
        F::Tan => cdiv(sin(z), cos(z)),
        F::Tanh => cdiv(sinh(z), cosh(z)),
        F::Ln => cln(z),
        // asin z = -i ln(iz + sqrt(1 - z²)), and the like.
        F::Asin => cmul(-I, cln(cmul(I, z) + csqrt(ONE - cmul(z, z)))),
        F::Acos => cmul(-I, cln(z + cmul(I, csqrt(ONE - cmul(z, z))))),
        F::Asinh => cln(z + csqrt(cmul(z, z) + ONE)),
        F::Acosh => cln(z + cmul(csqrt(z + ONE), csqrt(z - ONE))),
        F::Atan => cmul(C::new(0.0, 0.5), cln(cdiv(I + z, I - z))),
        F::Atanh => cln(cdiv(ONE + z, ONE - z)) * 0.5,
        F::Pwr(x, y) => {
            if z == C::ZERO {
                C::ZERO
            } else {
                cexp(cmul(C::new(x, y), cln(z)))
            }
        }
    }
}

/// The radius of a ball that holds the whole set of f(h) = h^k: every
/// orbit from |h0| at or past it escapes within `max_iteration` steps.
/// |h^k + c| ≥ |h|^k - |c| (quaternion norms multiply; for hypercomplex
/// numbers, whose two complex parts u, v give |h|² = (|u|² + |v|²)/2, the
/// power mean gives |h^k| ≥ |h|^k), so |h_n| is at least r_n with
/// r_0 = |h0|, r_(n+1) = max(r_n^k - |c|, 0), which grows with r_0: the
/// radius is the least r_0 whose bound passes the bailout 2 in time (the
/// 3-D point is no longer than the 4-D point it lifts to). It is 2 when
/// that takes more steps than there are, and about 1.54 for |c| = 0.83 and
/// 8 steps: rays that miss the set march a shorter way, or not at all.
fn escape_radius(k: i32, c: f64, max_iteration: u32) -> f64 {
    let escapes = |r0: f64| {
        let mut r = r0;
        for _ in 0..max_iteration {
            if r * r > BAILOUT2 {
                return true;
            }
            r = (r.powi(k) - c).max(0.0);
        }
        false
    };
    if !escapes(RADIUS) {
        return RADIUS;
    }
    let (mut lo, mut hi) = (0.0, RADIUS);
    for _ in 0..64 {
        let m = 0.5 * (lo + hi);
        if escapes(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    hi
}

impl Julia {
    pub fn new(j: &scene::JuliaFractal) -> Option<Julia> {
        let n = DVec4::from_array(j.slice);
        if n.w == 0.0 {
            return None;
        }
        let wide =
            j.hypercomplex && !matches!(j.function, JuliaFunction::Sqr | JuliaFunction::Cube);
        let max_iteration = j.max_iteration.max(1);
        let c = DVec4::from_array(j.c);
        let radius = match j.function {
            JuliaFunction::Sqr => escape_radius(2, c.length(), max_iteration),
            JuliaFunction::Cube => escape_radius(3, c.length(), max_iteration),
            _ if wide => WIDE_RADIUS,
            _ => RADIUS,
        };
        Some(Julia {
            c,
            hypercomplex: j.hypercomplex,
            function: j.function,
            max_iteration,
            step: 1.0 / j.precision.max(1.0),
            slice: n,
            slice_distance: j.slice_distance,
            bailout2: if wide { WIDE_BAILOUT2 } else { BAILOUT2 },
            radius,
        })
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::new(DVec3::splat(-self.radius), DVec3::splat(self.radius))
    }

    fn lift(&self, p: DVec3) -> DVec4 {
        let n = self.slice;
        let w = (self.slice_distance - n.truncate().dot(p)) / n.w;
        p.extend(w)
    }

    /// One step of f: quaternion or hypercomplex. Inlined into the orbit
    /// loops, where the branches on the algebra and function are the same
    /// every step.
    #[inline(always)]
    fn f(&self, h: DVec4) -> DVec4 {
        if self.hypercomplex {
            // h = z + k·w with z = a + bi, w = d - ci.
            let z = C::new(h.x, h.y);
            let w = C::new(h.w, -h.z);
            let f1 = cfun(self.function, z - w);
            let f2 = cfun(self.function, z + w);
            let zz = (f1 + f2) * 0.5;
            let ww = (f2 - f1) * 0.5;
            DVec4::new(zz.x, zz.y, -ww.y, ww.x)
        } else {
            match self.function {
                JuliaFunction::Sqr => {
                    // qmul(h, h) without the cross product, which is zero.
                    let v = DVec3::new(h.y, h.z, h.w);
                    let va = v * h.x;
                    let v = va + va;
                    DVec4::new(
                        h.x * h.x - DVec3::new(h.y, h.z, h.w).length_squared(),
                        v.x,
                        v.y,
                        v.z,
                    )
                }
                JuliaFunction::Cube => {
                    // h = a + v: h² = a² - |v|² + 2av commutes with h, so
                    // h³ = a³ - 3a|v|² + (3a² - |v|²)v, without the two
                    // general products.
                    let v = DVec3::new(h.y, h.z, h.w);
                    let (a2, v2) = (h.x * h.x, v.length_squared());
                    let s = 3.0 * a2 - v2;
                    DVec4::new(h.x * (a2 - 3.0 * v2), v.x * s, v.y * s, v.z * s)
                }
                f => {
                    let v = DVec3::new(h.y, h.z, h.w);
                    let len = v.length();
                    let r = cfun(f, C::new(h.x, len));
                    let dir = if len > 0.0 { v / len } else { DVec3::X };
                    let vv = dir * r.y;
                    DVec4::new(r.x, vv.x, vv.y, vv.z)
                }
            }
        }
    }

    /// Iterates from a 3-D point; the iteration count reached and the
    /// final point.
    fn orbit(&self, p: DVec3, limit: u32) -> (u32, DVec4) {
        let mut h = self.lift(p);
        for n in 0..limit {
            if h.length_squared() > self.bailout2 || !h.is_finite() {
                return (n, h);
            }
            h = self.f(h) + self.c;
        }
        (limit, h)
    }

    /// ln|h_n| after exactly `n` steps (or where it overflows).
    fn potential(&self, p: DVec3, n: u32) -> f64 {
        let mut h = self.lift(p);
        for _ in 0..n {
            if h.length_squared() > 1e200 || !h.is_finite() {
                break;
            }
            h = self.f(h) + self.c;
        }
        0.5 * h.length_squared().max(1e-300).ln()
    }

    /// A lower bound of the distance to the set from an outside point, from
    /// the escape potential G: G / (2|∇G|), exact for conformal maps
    /// (quaternion `sqr` gives the classic |h| ln|h| / 2|h'|); 0 inside.
    /// Quaternion `sqr` and `cube` track |h'| along the orbit (|h'| grows
    /// by 2|h| or 3|h|² a step), hypercomplex ones split (`split_distance`);
    /// other functions difference the potential.
    fn distance(&self, p: DVec3) -> f64 {
        let power = match self.function {
            JuliaFunction::Sqr => Some(2),
            JuliaFunction::Cube => Some(3),
            _ => None,
        };
        if let (Some(k), true) = (power, self.hypercomplex) {
            return self.split_distance(p, k);
        }
        if let Some(k) = power {
            let mut h = self.lift(p);
            // |h'|², which grows by 4|h|² (sqr) or 9|h|⁴ (cube) a step: no
            // square root in the loop, whose latency bounded its speed.
            let mut dh2 = 1.0f64;
            let mut escaped = false;
            for n in 0..self.max_iteration + 8 {
                let r2 = h.length_squared();
                if r2 > BAILOUT2 && n < self.max_iteration {
                    escaped = true;
                }
                if r2 > 1e8 || !r2.is_finite() || (n >= self.max_iteration && !escaped) {
                    break;
                }
                dh2 *= if k == 2 { 4.0 * r2 } else { 9.0 * r2 * r2 };
                h = self.f(h) + self.c;
            }
            if !escaped {
                return 0.0;
            }
            // An escaped point is outside: never 0, the inside's mark.
            let r2 = h.length_squared();
            let bound = if r2 > 1.0 {
                0.25 * r2.sqrt() * r2.ln() / dh2.sqrt().max(1e-300)
            } else {
                0.0
            };
            return bound.max(f64::MIN_POSITIVE);
        }
        let (n, _) = self.orbit(p, self.max_iteration);
        if n == self.max_iteration {
            return 0.0;
        }
        // Iterate on until |h| is large, so ln|h| measures the escape well.
        let mut h = self.lift(p);
        let mut k = 0;
        while k < n + 8 && h.length_squared() < 1e8 {
            h = self.f(h) + self.c;
            k += 1;
        }
        let g = self.potential(p, k);
        let e = 1e-6 * (1.0 + p.length());
        let grad = DVec3::new(
            self.potential(p + DVec3::new(e, 0.0, 0.0), k) - g,
            self.potential(p + DVec3::new(0.0, e, 0.0), k) - g,
            self.potential(p + DVec3::new(0.0, 0.0, e), k) - g,
        ) / e;
        let len = grad.length();
        // The orbit escaped, so the point is outside even where the
        // potential overflows (sin and the like grow like e^|h|): step by
        // the precision there, never report 0 (inside).
        if g <= 0.0 || !len.is_finite() || len == 0.0 {
            return self.step;
        }
        0.5 * g / len
    }

    /// The distance bound of hypercomplex `sqr` and `cube`: h = z + k·w
    /// splits into the complex numbers u = z - w and v = z + w, which iterate
    /// alone (u → u^k + c_u) with |h|² = (|u|² + |v|²)/2. Each escaping part
    /// has the complex bound d = |u| ln|u| / 2|u'| in its own plane; a step
    /// of the 4-D point moves u and v by √2 times as much together, and a
    /// 3-D step moves the lifted point at most |n|/|n.w| times as far.
    fn split_distance(&self, p: DVec3, k: i32) -> f64 {
        let split = |h: DVec4| (C::new(h.x - h.w, h.y + h.z), C::new(h.x + h.w, h.y - h.z));
        let (mut u, mut v) = split(self.lift(p));
        let (cu, cv) = split(self.c);
        let power = |a: C| {
            if k == 2 {
                cmul(a, a)
            } else {
                cmul(cmul(a, a), a)
            }
        };
        // |u'|², |v'|²: they grow by k²|u|^(2k-2) a step.
        let (mut du2, mut dv2) = (1.0f64, 1.0f64);
        let mut escaped = false;
        for n in 0..self.max_iteration + 8 {
            let (ru2, rv2) = (u.length_squared(), v.length_squared());
            if n < self.max_iteration && (ru2 + rv2) * 0.5 > BAILOUT2 {
                escaped = true;
            }
            if ru2.max(rv2) > 1e8
                || !(ru2 + rv2).is_finite()
                || (n >= self.max_iteration && !escaped)
            {
                break;
            }
            let kk = (k * k) as f64;
            if k == 2 {
                du2 *= kk * ru2;
                dv2 *= kk * rv2;
            } else {
                du2 *= kk * ru2 * ru2;
                dv2 *= kk * rv2 * rv2;
            }
            u = power(u) + cu;
            v = power(v) + cv;
        }
        if !escaped {
            return 0.0;
        }
        let part = |r2: f64, d2: f64| {
            if r2 > BAILOUT2 && r2.is_finite() {
                0.25 * r2.sqrt() * r2.ln() / d2.sqrt().max(1e-300)
            } else {
                0.0
            }
        };
        let (du, dv) = (part(u.length_squared(), du2), part(v.length_squared(), dv2));
        let n = self.slice;
        let bound = ((du * du + dv * dv) * 0.5).sqrt() * n.w.abs() / n.length();
        bound.max(f64::MIN_POSITIVE)
    }

    pub fn inside(&self, p: DVec3) -> bool {
        p.length_squared() <= self.radius * self.radius
            && self.orbit(p, self.max_iteration).0 == self.max_iteration
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.march(ray, t_min, t_max, |t, p| {
            out.push(self.hit(t, p));
            true
        });
    }

    /// The nearest crossing: the march stops at the first one.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut first = None;
        self.march(ray, t_min, t_max, |t, p| {
            first = Some(self.hit(t, p));
            false
        });
        first
    }

    /// Whether `nearest` finds a hit, without its normal (six orbits).
    pub fn crosses(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let mut any = false;
        self.march(ray, t_min, t_max, |_, _| {
            any = true;
            false
        });
        any
    }

    fn hit(&self, t: f64, p: DVec3) -> LocalHit {
        LocalHit::new(t, self.normal(p), DVec2::ZERO)
    }

    /// Marches along the ray, passing each crossing (its `t` and point) in
    /// order of distance to `found`, which says whether to go on.
    fn march(&self, ray: &Ray, t_min: f64, t_max: f64, mut found: impl FnMut(f64, DVec3) -> bool) {
        let len = ray.dir.length();
        if len == 0.0 {
            return;
        }
        let (o, d) = (ray.origin, ray.dir / len);
        let b = o.dot(d);
        let disc = b * b - (o.length_squared() - self.radius * self.radius);
        if disc < 0.0 {
            return;
        }
        let (mut u, u1) = (
            (-b - disc.sqrt()).max(t_min * len),
            (-b + disc.sqrt()).min(t_max * len),
        );
        // One orbit per step: the distance bound is 0 exactly inside.
        let mut dist = self.distance(o + d * u);
        let mut was_in = dist == 0.0;
        let floor = self.step * 0.1;
        while u < u1 {
            // Outside, march by the distance bound; inside (a refracted or
            // shadow ray) by the precision step.
            let step = if was_in {
                self.step
            } else {
                (RELAX * dist).clamp(floor, 4.0 * self.step)
            };
            let un = (u + step).min(u1);
            dist = self.distance(o + d * un);
            let now_in = dist == 0.0;
            if now_in != was_in {
                let (a, c) = self.refine(o, d, u, un, was_in);
                let t = 0.5 * (a + c) / len;
                if t > t_min && t < t_max {
                    let p = o + d * (t * len);
                    if !found(t, p) {
                        return;
                    }
                }
                was_in = now_in;
            }
            u = un;
        }
    }

    /// ln(|h_j|² / bailout²) at the first orbit point past the bailout, or
    /// the largest over the orbit when none is: positive exactly where
    /// `inside` is false (within the bounding sphere), and continuous across
    /// the surface, so that a secant converges on it.
    fn level(&self, p: DVec3) -> f64 {
        let mut h = self.lift(p);
        let mut m = 1e-300f64;
        for _ in 0..self.max_iteration {
            let r2 = h.length_squared();
            if !r2.is_finite() {
                return f64::MAX;
            }
            if r2 > self.bailout2 {
                m = r2;
                break;
            }
            m = m.max(r2);
            h = self.f(h) + self.c;
        }
        (m / self.bailout2).ln()
    }

    /// Narrows the crossing between `a` (inside when `a_in`) and `c` (the
    /// other side) to `CROSSING_TOLERANCE`: the Illinois method on `level`,
    /// a bisection instead wherever the bracket did not halve in two steps.
    /// Half the orbits that bisection alone takes, to the same tolerance.
    fn refine(&self, o: DVec3, d: DVec3, mut a: f64, mut c: f64, a_in: bool) -> (f64, f64) {
        let mut ga = self.level(o + d * a);
        let mut gc = self.level(o + d * c);
        if (ga <= 0.0) != a_in || (gc <= 0.0) == a_in {
            // The ends disagree with the march (an orbit that overflowed):
            // bisect by side alone.
            ga = if a_in { -1.0 } else { 1.0 };
            gc = -ga;
        }
        // Which end the last step replaced (-1 a, 1 c), and the bracket's
        // widths two steps and one step ago.
        let mut side = 0i8;
        let mut widths = [f64::INFINITY; 2];
        for _ in 0..100 {
            let w = c - a;
            if w <= CROSSING_TOLERANCE {
                break;
            }
            let secant = a + w * (ga / (ga - gc));
            let m = if w > 0.5 * widths[0] || !(secant > a && secant < c) {
                0.5 * (a + c)
            } else {
                secant
            };
            widths = [widths[1], w];
            let gm = self.level(o + d * m);
            if (gm <= 0.0) == a_in {
                a = m;
                ga = gm;
                if side == -1 {
                    gc *= 0.5;
                }
                side = -1;
            } else {
                c = m;
                gc = gm;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
        }
        (a, c)
    }

    fn normal(&self, p: DVec3) -> DVec3 {
        let n = self.max_iteration;
        let e = 1e-5;
        let g = |a: DVec3| self.potential(p + a, n) - self.potential(p - a, n);
        let v = DVec3::new(
            g(DVec3::new(e, 0.0, 0.0)),
            g(DVec3::new(0.0, e, 0.0)),
            g(DVec3::new(0.0, 0.0, e)),
        );
        if v.is_finite() && v != DVec3::ZERO {
            v
        } else {
            p
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn julia(function: JuliaFunction) -> Julia {
        Julia::new(&scene::JuliaFractal {
            c: [0.1, 0.0, 0.0, 0.0],
            hypercomplex: true,
            function,
            max_iteration: 6,
            precision: 20.0,
            slice: [0.0, 0.0, 0.0, 1.0],
            slice_distance: 0.0,
        })
        .unwrap()
    }

    /// Hypercomplex sin keeps the real axis bounded (sin of a real is in
    /// [-1, 1]), and escapes only past |h| = 4 as in `povray`; sqr escapes
    /// past 2.
    #[test]
    fn escaped_points_are_never_at_distance_zero() {
        let sin = julia(JuliaFunction::Sin);
        for p in [
            DVec3::new(0.0, 3.9, 0.0),
            DVec3::new(1.0, 2.0, 2.5),
            DVec3::new(-3.0, 0.5, 2.0),
        ] {
            assert!(!sin.inside(p), "{p}");
            assert!(sin.distance(p) > 0.0, "{p}");
        }
    }

    /// The escape radius bounds every inside point: sampled densely in the
    /// radius-2 ball (with the fixed radius) for both algebras, sqr and cube.
    #[test]
    fn escape_radius_holds_the_set() {
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for (hypercomplex, function, c) in [
            (false, JuliaFunction::Sqr, [-0.083, 0.0, -0.83, -0.025]),
            (false, JuliaFunction::Cube, [0.33, 0.54, 0.52, 0.32]),
            (true, JuliaFunction::Sqr, [-0.4, 0.1, 0.1, 0.0]),
            (true, JuliaFunction::Cube, [-0.2, 0.4, 0.0, 0.1]),
        ] {
            for max_iteration in [2, 4, 8] {
                let spec = scene::JuliaFractal {
                    c,
                    hypercomplex,
                    function,
                    max_iteration,
                    precision: 20.0,
                    slice: [0.0, 0.0, 0.0, 1.0],
                    slice_distance: 0.0,
                };
                let j = Julia::new(&spec).unwrap();
                let wide = Julia {
                    radius: RADIUS,
                    ..j.clone()
                };
                assert!(j.radius < RADIUS || max_iteration <= 2, "{}", j.radius);
                for _ in 0..20000 {
                    let p = DVec3::new(rand(), rand(), rand());
                    if wide.inside(p) {
                        assert!(p.length() < j.radius, "{p} {}", j.radius);
                    }
                }
                // Just outside the radius along the real axis: escapes.
                assert!(
                    !wide.inside(DVec3::new(j.radius * 1.0001, 0.0, 0.0)) || j.radius == RADIUS
                );
            }
        }
    }

    /// Quaternion product, stored as (x, y, z, w) = (real, i, j, k).
    fn qmul(a: DVec4, b: DVec4) -> DVec4 {
        let (ar, br) = (a.x, b.x);
        let (ai, bi) = (DVec3::new(a.y, a.z, a.w), DVec3::new(b.y, b.z, b.w));
        let r = ar * br - ai.dot(bi);
        let v = bi * ar + ai * br + ai.cross(bi);
        DVec4::new(r, v.x, v.y, v.z)
    }

    /// The quaternion cube's short form is h·h·h to rounding.
    #[test]
    fn quaternion_cube_is_the_triple_product() {
        let mut j = julia(JuliaFunction::Cube);
        j.hypercomplex = false;
        for h in [
            DVec4::new(0.3, -0.7, 1.1, 0.2),
            DVec4::new(-1.4, 0.1, 0.5, -0.9),
            DVec4::new(0.0, 0.0, 0.0, 2.0),
        ] {
            let want = qmul(qmul(h, h), h);
            let got = j.f(h);
            assert!(
                (got - want).length() < 1e-14 * want.length().max(1.0),
                "{h}"
            );
        }
    }

    #[test]
    fn hypercomplex_transcendentals_escape_past_four() {
        let sin = julia(JuliaFunction::Sin);
        assert!(sin.inside(DVec3::new(3.0, 0.0, 0.0)));
        assert!(!sin.inside(DVec3::new(4.1, 0.0, 0.0)));
        assert_eq!(sin.bounds().max, DVec3::splat(4.0));
        let sqr = julia(JuliaFunction::Sqr);
        assert!(!sqr.inside(DVec3::new(3.0, 0.0, 0.0)));
        assert!(sqr.inside(DVec3::new(0.2, 0.0, 0.0)));
    }
}
