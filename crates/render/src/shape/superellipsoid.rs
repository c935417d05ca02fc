//! `superellipsoid { <e, n> }`: the points where
//! (|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n) <= 1, inside the box from
//! <-1,-1,-1> to <1,1,1>. e = n = 1 is the unit sphere; small values give
//! rounded boxes. Both exponents must be positive.
//!
//! The ray's span inside the box is cut at the planes x = 0, y = 0, z = 0
//! (where the function is not smooth) and sampled; a sign change of the
//! implicit function is then narrowed by bisection to full precision.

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
}

impl Superellipsoid {
    pub fn new(e: f64, n: f64) -> Option<Superellipsoid> {
        // POV-Ray clamps the exponents away from zero.
        let (e, n) = (e.max(1e-3), n.max(1e-3));
        (e.is_finite() && n.is_finite()).then_some(Superellipsoid {
            a: 2.0 / e,
            b: e / n,
            c: 2.0 / n,
        })
    }

    fn eval(&self, p: DVec3) -> f64 {
        let p = p.abs();
        let xy = p.x.powf(self.a) + p.y.powf(self.a);
        xy.powf(self.b) + p.z.powf(self.c) - 1.0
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

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some((t0, t1)) =
            self.bounds()
                .padded(1e-9)
                .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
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
        let mut ts = [0.0; SAMPLES + 1];
        let mut fs = [0.0; SAMPLES + 1];
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            for i in 0..=SAMPLES {
                ts[i] = a + (b - a) * i as f64 / SAMPLES as f64;
                fs[i] = self.eval(ray.at(ts[i]));
            }
            let mut push = |t: f64| {
                if t > t_min && t < t_max {
                    out.push(LocalHit::new(t, self.gradient(ray.at(t)), DVec2::ZERO));
                }
            };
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
