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
//! Search: outside the set a ray marches by the distance bound G / 2|∇G| of
//! the escape potential G = ln|h_n| (the classic |h| ln|h| / 2|h'| for
//! `sqr`), from a tenth of 1/precision to four times it; inside, by
//! 1/precision. A change of inside is narrowed by bisection. Normals are the
//! potential's gradient.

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

/// Quaternion product, stored as (x, y, z, w) = (real, i, j, k).
fn qmul(a: DVec4, b: DVec4) -> DVec4 {
    let (ar, br) = (a.x, b.x);
    let (ai, bi) = (DVec3::new(a.y, a.z, a.w), DVec3::new(b.y, b.z, b.w));
    let r = ar * br - ai.dot(bi);
    let v = bi * ar + ai * br + ai.cross(bi);
    DVec4::new(r, v.x, v.y, v.z)
}

impl Julia {
    pub fn new(j: &scene::JuliaFractal) -> Option<Julia> {
        let n = DVec4::from_array(j.slice);
        if n.w == 0.0 {
            return None;
        }
        let wide =
            j.hypercomplex && !matches!(j.function, JuliaFunction::Sqr | JuliaFunction::Cube);
        Some(Julia {
            c: DVec4::from_array(j.c),
            hypercomplex: j.hypercomplex,
            function: j.function,
            max_iteration: j.max_iteration.max(1),
            step: 1.0 / j.precision.max(1.0),
            slice: n,
            slice_distance: j.slice_distance,
            bailout2: if wide { WIDE_BAILOUT2 } else { BAILOUT2 },
            radius: if wide { WIDE_RADIUS } else { RADIUS },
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

    /// One step of f: quaternion or hypercomplex.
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
                JuliaFunction::Cube => qmul(qmul(h, h), h),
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
    /// `sqr` and `cube` track |h'| along the orbit (|h'| grows by 2|h| or
    /// 3|h|² a step); other functions difference the potential.
    fn distance(&self, p: DVec3) -> f64 {
        let power = match self.function {
            JuliaFunction::Sqr => Some(2),
            JuliaFunction::Cube => Some(3),
            _ => None,
        };
        if let Some(k) = power {
            let mut h = self.lift(p);
            let mut dh = 1.0f64;
            let mut escaped = false;
            for n in 0..self.max_iteration + 8 {
                let r2 = h.length_squared();
                if r2 > BAILOUT2 && n < self.max_iteration {
                    escaped = true;
                }
                if r2 > 1e8 || !r2.is_finite() || (n >= self.max_iteration && !escaped) {
                    break;
                }
                let r = r2.sqrt();
                dh *= if k == 2 { 2.0 * r } else { 3.0 * r2 };
                h = self.f(h) + self.c;
            }
            if !escaped {
                return 0.0;
            }
            let r = h.length();
            return if r > 1.0 {
                0.5 * r * r.ln() / dh.max(1e-300)
            } else {
                0.0
            };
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

    pub fn inside(&self, p: DVec3) -> bool {
        p.length_squared() <= self.radius * self.radius
            && self.orbit(p, self.max_iteration).0 == self.max_iteration
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.march(ray, t_min, t_max, |h| {
            out.push(h);
            true
        });
    }

    /// The nearest crossing: the march stops at the first one.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut first = None;
        self.march(ray, t_min, t_max, |h| {
            first = Some(h);
            false
        });
        first
    }

    /// Marches along the ray, passing each crossing in order of distance
    /// to `found`, which says whether to go on.
    fn march(&self, ray: &Ray, t_min: f64, t_max: f64, mut found: impl FnMut(LocalHit) -> bool) {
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
                dist.clamp(floor, 4.0 * self.step)
            };
            let un = (u + step).min(u1);
            dist = self.distance(o + d * un);
            let now_in = dist == 0.0;
            if now_in != was_in {
                let (mut a, mut c) = (u, un);
                // To 1e-10 of the unit set's size (at most 40 halvings):
                // far below what shading can see.
                for _ in 0..40 {
                    if c - a <= 1e-10 {
                        break;
                    }
                    let m = 0.5 * (a + c);
                    if self.inside(o + d * m) == was_in {
                        a = m;
                    } else {
                        c = m;
                    }
                }
                let t = 0.5 * (a + c) / len;
                if t > t_min && t < t_max {
                    let p = o + d * (t * len);
                    if !found(LocalHit::new(t, self.normal(p), DVec2::ZERO)) {
                        return;
                    }
                }
                was_in = now_in;
            }
            u = un;
        }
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
