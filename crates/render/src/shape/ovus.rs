//! `ovus { Bottom_radius, Top_radius }` and `lemon { <Base>, Base_radius,
//! <Cap>, Cap_radius, Inner_radius [open] }`: solids of revolution whose
//! side is an arc of a circle turned around the axis (the inner, "lemon"
//! part of a spindle torus).
//!
//! The ovus, measured from `povray` silhouettes (1000 px orthographic
//! renders, profile within half a pixel for top/bottom ratios 0.1 to 1.8):
//! a bottom sphere of radius Rb at the origin and a top sphere of radius Rt
//! centred at (0, Rb, 0), joined by an arc of radius Rc = 2·max(Rb, Rt)
//! tangent to both from outside (its circle holds both spheres). The arc's
//! centre (c, h) in the (r, y) half plane solves |(c, h)| = Rc - Rb and
//! |(c, h - Rb)| = Rc - Rt; c <= 0. Below the bottom tangent point the
//! surface is the bottom sphere, above the top tangent point the top sphere.
//! With Rt >= 2·Rb the top sphere holds the bottom one and the ovus is that
//! sphere (the manual says so).
//!
//! The lemon is not in POV-Ray 3.7.0 (its parser rejects the keyword); it is
//! drawn as POV-Ray 3.8 documents it: an arc of radius Inner_radius through
//! (Base_radius, 0) and (Cap_radius, |Cap - Base|), bulging away from the
//! axis, closed by flat caps unless `open`.

use glam::{DVec2, DVec3};

use super::roots::{roots_in, MAX_DEGREE};
use super::sphere::Sphere;
use super::LocalHit;
use crate::math::{Aabb, Ray};

/// The surface r = c + sqrt(R² - (y - h)²) around the y axis, in the
/// meridian plane the circle of centre (c, h) and radius R on the side
/// r >= c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    c: f64,
    h: f64,
    radius: f64,
}

impl Arc {
    /// The crossings of the revolved circle branch between heights `y0` and
    /// `y1`, with `keep` deciding by the meridian point (r, y) which belong
    /// to the shape (it must reject points outside `[y0, y1]`).
    #[allow(clippy::too_many_arguments)]
    fn intersect(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        (y0, y1): (f64, f64),
        keep: impl Fn(DVec2) -> bool,
        out: &mut Vec<LocalHit>,
    ) {
        let len = ray.dir.length();
        if len == 0.0 {
            return;
        }
        let d = ray.dir / len;
        let o = ray.origin - DVec3::new(0.0, self.h, 0.0);
        let (big, small) = (self.c.abs(), self.radius);
        // Start the quartic where the ray enters the bounding sphere, so its
        // coefficients stay of the shape's size.
        let bound = big + small;
        let b = o.dot(d);
        let disc = b * b - (o.length_squared() - bound * bound);
        if disc < 0.0 {
            return;
        }
        let u0 = (-b - disc.sqrt()).max(t_min * len);
        let u1 = (-b + disc.sqrt()).min(t_max * len);
        // Only the part of the branch between y0 and y1 is ever kept: the
        // ray's span in that slab and in the cylinder around it is all the
        // quartic needs to be solved over. Most of the spindle torus (the
        // other branch, the rest of the circle) lies outside, so fewer
        // roots are polished, over a shorter interval.
        let Some((u0, u1)) = self.span(o, d, y0, y1, bound, u0, u1) else {
            return;
        };
        let p0 = o + d * u0;
        let mut roots = [0.0; MAX_DEGREE];
        let n = if big <= 1e-12 * small {
            // A circle centred on the axis turns into a sphere.
            let f = p0.dot(d);
            let c = [p0.length_squared() - small * small, 2.0 * f, 1.0];
            roots_in(&c, 0.0, u1 - u0, &mut roots)
        } else {
            // (p·p + c² - R²)² = 4c²(x² + z²): both branches r = ±c + ...
            let e = p0.length_squared() + big * big - small * small;
            let f = p0.dot(d);
            let r4 = 4.0 * big * big;
            let c = [
                e * e - r4 * (p0.x * p0.x + p0.z * p0.z),
                4.0 * e * f - 2.0 * r4 * (p0.x * d.x + p0.z * d.z),
                4.0 * f * f + 2.0 * e - r4 * (d.x * d.x + d.z * d.z),
                4.0 * f,
                1.0,
            ];
            roots_in(&c, 0.0, u1 - u0, &mut roots)
        };
        for &s in &roots[..n] {
            let t = (u0 + s) / len;
            if !(t > t_min && t < t_max) {
                continue;
            }
            let p = ray.at(t);
            let r = (p.x * p.x + p.z * p.z).sqrt();
            let y = p.y - self.h;
            // This branch, not its mirror r = -c + ...: the one whose circle
            // equation the point meets more closely.
            let ours = ((r - self.c).powi(2) + y * y - small * small).abs();
            let mirror = ((r + self.c).powi(2) + y * y - small * small).abs();
            if r < self.c || ours > mirror || !keep(DVec2::new(r, p.y)) {
                continue;
            }
            out.push(LocalHit::new(t, self.normal(p, r), DVec2::ZERO));
        }
    }

    /// `[u0, u1]` narrowed to where the unit-speed ray `o + d·u` (in the
    /// frame centred at (0, h, 0)) is within heights `y0..y1` and within the
    /// arc's largest radius there, padded for rounding; `None` where it
    /// misses that cylinder piece.
    #[allow(clippy::too_many_arguments)]
    fn span(
        &self,
        o: DVec3,
        d: DVec3,
        y0: f64,
        y1: f64,
        scale: f64,
        mut u0: f64,
        mut u1: f64,
    ) -> Option<(f64, f64)> {
        let pad = 1e-9 * scale;
        let (y0, y1) = (y0 - self.h - pad, y1 - self.h + pad);
        if d.y != 0.0 {
            let (a, b) = ((y0 - o.y) / d.y, (y1 - o.y) / d.y);
            u0 = u0.max(a.min(b));
            u1 = u1.min(a.max(b));
        } else if o.y < y0 || o.y > y1 {
            return None;
        }
        let r = self.max_radius(y0 + self.h, y1 + self.h).max(0.0) + pad;
        let a = d.x * d.x + d.z * d.z;
        let b = o.x * d.x + o.z * d.z;
        let c = o.x * o.x + o.z * o.z - r * r;
        if a == 0.0 {
            if c > 0.0 {
                return None;
            }
        } else {
            let disc = b * b - a * c;
            if disc < 0.0 {
                return None;
            }
            let q = disc.sqrt();
            u0 = u0.max((-b - q) / a - pad);
            u1 = u1.min((-b + q) / a + pad);
        }
        (u0 <= u1).then_some((u0, u1))
    }

    fn normal(&self, p: DVec3, r: f64) -> DVec3 {
        if r == 0.0 {
            return DVec3::new(0.0, (p.y - self.h).signum(), 0.0);
        }
        let k = self.c / r;
        p - DVec3::new(p.x * k, self.h, p.z * k)
    }

    /// Inside the circle in the meridian plane.
    fn holds(&self, q: DVec2) -> bool {
        (q.x - self.c).powi(2) + (q.y - self.h).powi(2) < self.radius * self.radius
    }

    /// The largest r on the arc between heights y0 and y1.
    fn max_radius(&self, y0: f64, y1: f64) -> f64 {
        let y = self.h.clamp(y0, y1);
        self.c
            + (self.radius * self.radius - (y - self.h).powi(2))
                .max(0.0)
                .sqrt()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Ovus {
    /// The top sphere swallows the bottom one.
    Sphere(Sphere),
    Joined {
        bottom: f64,
        top: f64,
        arc: Arc,
        /// Heights of the arc's tangent points on the bottom and top spheres.
        y_bottom: f64,
        y_top: f64,
    },
}

impl Ovus {
    /// `None` when neither radius is positive.
    pub fn new(bottom: f64, top: f64) -> Option<Ovus> {
        if top <= 0.0 && bottom <= 0.0 {
            return None;
        }
        let top = top.max(0.0);
        let bottom = bottom.max(0.0);
        if top >= 2.0 * bottom {
            return Some(Ovus::Sphere(Sphere {
                center: DVec3::new(0.0, bottom, 0.0),
                radius: top,
            }));
        }
        let rc = 2.0 * bottom.max(top);
        // |(c, h)| = rc - bottom and |(c, h - bottom)| = rc - top.
        let h = ((rc - bottom).powi(2) - (rc - top).powi(2) + bottom * bottom) / (2.0 * bottom);
        let c = -((rc - bottom).powi(2) - h * h).max(0.0).sqrt();
        let centre = DVec2::new(c, h);
        // The tangent point lies on the line from the arc's centre through
        // the sphere's centre, rc from the arc's centre.
        let tangent_y = |sphere: DVec2| {
            let v = sphere - centre;
            let l = v.length();
            if l == 0.0 {
                sphere.y
            } else {
                centre.y + rc * v.y / l
            }
        };
        Some(Ovus::Joined {
            bottom,
            top,
            arc: Arc { c, h, radius: rc },
            y_bottom: tangent_y(DVec2::ZERO),
            y_top: tangent_y(DVec2::new(0.0, bottom)),
        })
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        match self {
            Ovus::Sphere(s) => s.intersect(ray, t_min, t_max, out),
            &Ovus::Joined {
                bottom,
                top,
                arc,
                y_bottom,
                y_top,
            } => {
                let first = out.len();
                Sphere {
                    center: DVec3::ZERO,
                    radius: bottom,
                }
                .intersect(ray, t_min, t_max, out);
                retain_from(out, first, |h| ray.at(h.t).y <= y_bottom);
                let start = out.len();
                if top > 0.0 {
                    Sphere {
                        center: DVec3::new(0.0, bottom, 0.0),
                        radius: top,
                    }
                    .intersect(ray, t_min, t_max, out);
                    retain_from(out, start, |h| ray.at(h.t).y >= y_top);
                }
                arc.intersect(
                    ray,
                    t_min,
                    t_max,
                    (y_bottom, y_top),
                    |q| q.y > y_bottom && q.y < y_top,
                    out,
                );
                for h in &mut out[first..] {
                    h.uv = ovus_uv(ray.at(h.t), top);
                }
            }
        }
    }

    pub fn inside(&self, p: DVec3) -> bool {
        match self {
            Ovus::Sphere(s) => s.inside(p),
            &Ovus::Joined {
                bottom,
                top,
                arc,
                y_bottom,
                y_top,
            } => {
                if p.y <= y_bottom {
                    p.length_squared() < bottom * bottom
                } else if p.y >= y_top {
                    (p - DVec3::new(0.0, bottom, 0.0)).length_squared() < top * top
                } else {
                    arc.holds(DVec2::new((p.x * p.x + p.z * p.z).sqrt(), p.y))
                }
            }
        }
    }

    pub fn bounds(&self) -> Aabb {
        match self {
            Ovus::Sphere(s) => s.bounds(),
            &Ovus::Joined {
                bottom,
                top,
                arc,
                y_bottom,
                y_top,
            } => {
                let r = bottom.max(top).max(arc.max_radius(y_bottom, y_top));
                Aabb::new(DVec3::new(-r, -bottom, -r), DVec3::new(r, bottom + top, r))
            }
        }
    }
}

/// Keeps, among `out[start..]`, the hits `keep` accepts.
fn retain_from(out: &mut Vec<LocalHit>, start: usize, keep: impl Fn(&LocalHit) -> bool) {
    let mut w = start;
    for i in start..out.len() {
        if keep(&out[i]) {
            out[w] = out[i];
            w += 1;
        }
    }
    out.truncate(w);
}

/// POV-Ray's ovus uv (measured with `uv_mapping` gradients in `povray`):
/// u is the longitude around y, 0 at +x rising through +z (the front,
/// -z, is 0.75); v the latitude seen from the point (0, Rt/2, 0), 0 at the
/// bottom and 1 at the top.
fn ovus_uv(p: DVec3, top: f64) -> DVec2 {
    use std::f64::consts::{PI, TAU};
    let u = (p.z.atan2(p.x) / TAU).rem_euclid(1.0);
    let r = (p.x * p.x + p.z * p.z).sqrt();
    let v = (p.y - top / 2.0).atan2(r) / PI + 0.5;
    DVec2::new(u, v)
}

/// A lemon in its own frame: the axis along y from 0 to `length`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lemon {
    /// Rows: the local x, y (axis) and z directions in object space.
    local_x: DVec3,
    axis: DVec3,
    local_z: DVec3,
    base: DVec3,
    length: f64,
    base_radius: f64,
    cap_radius: f64,
    arc: Arc,
    open: bool,
}

impl Lemon {
    /// `None` for coincident ends, an inner radius too small to reach from
    /// one end to the other, or an arc that is not a function of the height
    /// (an end on the axis side of the arc's centre).
    pub fn new(l: &scene::Lemon) -> Option<Lemon> {
        let axis_v = l.cap - l.base;
        let length = axis_v.length();
        if length == 0.0 || l.base_radius < 0.0 || l.cap_radius < 0.0 {
            return None;
        }
        let axis = axis_v / length;
        let local_x = axis.any_orthonormal_vector();
        let local_z = local_x.cross(axis);
        let p1 = DVec2::new(l.base_radius, 0.0);
        let p2 = DVec2::new(l.cap_radius, length);
        let chord = p2 - p1;
        let q = chord.length();
        let half = q / 2.0;
        if l.inner_radius < half {
            return None;
        }
        let u = chord / q;
        // The normal with r decreasing: the centre lies towards the axis, so
        // the arc bulges outwards.
        let toward_axis = DVec2::new(-u.y, u.x);
        let mid = (p1 + p2) / 2.0;
        let centre = mid + toward_axis * (l.inner_radius * l.inner_radius - half * half).sqrt();
        if l.base_radius < centre.x || l.cap_radius < centre.x {
            return None;
        }
        Some(Lemon {
            local_x,
            axis,
            local_z,
            base: l.base,
            length,
            base_radius: l.base_radius,
            cap_radius: l.cap_radius,
            arc: Arc {
                c: centre.x,
                h: centre.y,
                radius: l.inner_radius,
            },
            open: l.open,
        })
    }

    fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.local_x), v.dot(self.axis), v.dot(self.local_z))
    }

    fn to_object(&self, v: DVec3) -> DVec3 {
        self.local_x * v.x + self.axis * v.y + self.local_z * v.z
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        // An orthonormal frame keeps t.
        let local = Ray::new(
            self.to_local(ray.origin - self.base),
            self.to_local(ray.dir),
        );
        let start = out.len();
        let length = self.length;
        self.arc.intersect(
            &local,
            t_min,
            t_max,
            (0.0, length),
            |q| q.y >= 0.0 && q.y <= length,
            out,
        );
        if !self.open && local.dir.y != 0.0 {
            for (y, r, n) in [
                (0.0, self.base_radius, -1.0),
                (self.length, self.cap_radius, 1.0),
            ] {
                let t = (y - local.origin.y) / local.dir.y;
                if t > t_min && t < t_max {
                    let p = local.at(t);
                    if p.x * p.x + p.z * p.z <= r * r {
                        out.push(LocalHit::new(t, DVec3::new(0.0, n, 0.0), DVec2::ZERO));
                    }
                }
            }
        }
        for h in &mut out[start..] {
            let p = local.at(h.t);
            h.normal = self.to_object(h.normal);
            h.uv = DVec2::new(
                (p.z.atan2(p.x) / std::f64::consts::TAU).rem_euclid(1.0),
                (p.y / self.length).clamp(0.0, 1.0),
            );
        }
    }

    /// Open lemons keep the closed one's inside, like open cylinders.
    pub fn inside(&self, p: DVec3) -> bool {
        let q = self.to_local(p - self.base);
        if q.y <= 0.0 || q.y >= self.length {
            return false;
        }
        let r = (q.x * q.x + q.z * q.z).sqrt();
        let k = self.arc.radius * self.arc.radius - (q.y - self.arc.h).powi(2);
        k > 0.0 && r < self.arc.c + k.sqrt()
    }

    pub fn bounds(&self) -> Aabb {
        let r = self
            .base_radius
            .max(self.cap_radius)
            .max(self.arc.max_radius(0.0, self.length));
        let ends = [self.base, self.base + self.axis * self.length];
        // A disc of radius r around each end, perpendicular to the axis.
        let a = self.axis;
        let ext = DVec3::new(
            (1.0 - a.x * a.x).max(0.0).sqrt(),
            (1.0 - a.y * a.y).max(0.0).sqrt(),
            (1.0 - a.z * a.z).max(0.0).sqrt(),
        ) * r;
        Aabb::from_points(ends.iter().flat_map(|&e| [e - ext, e + ext]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ovus_profile(o: &Ovus, y: f64) -> f64 {
        // The silhouette radius at height y, found by bisection on inside.
        let (mut lo, mut hi) = (0.0, 10.0);
        if !o.inside(DVec3::new(0.0, y, 0.0)) {
            return 0.0;
        }
        for _ in 0..60 {
            let m = (lo + hi) / 2.0;
            if o.inside(DVec3::new(m, y, 0.0)) {
                lo = m;
            } else {
                hi = m;
            }
        }
        lo
    }

    /// Radii measured with `povray` (1000 px orthographic silhouette of
    /// `ovus { 1, 0.6 }`, to half a pixel = 0.002).
    #[test]
    fn ovus_profile_matches_povray() {
        let o = Ovus::new(1.0, 0.6).unwrap();
        // The bottom sphere, the arc and the top sphere.
        for (y, r) in [
            (-0.498, 0.868),
            (0.398, 0.964),
            (1.002, 0.744),
            (1.402, 0.444),
        ] {
            let got = ovus_profile(&o, y);
            assert!((got - r).abs() < 0.003, "y {y}: {got} vs {r}");
        }
        // The arc joins the spheres smoothly: no step in the profile.
        let mut last = ovus_profile(&o, -0.99);
        for i in 1..250 {
            let y = -0.99 + i as f64 * 0.01;
            let r = ovus_profile(&o, y);
            assert!((r - last).abs() < 0.06, "step at {y}: {last} -> {r}");
            last = r;
        }
    }

    /// uv measured with `povray` (uv_mapping gradient x / y, 400 px) on the
    /// front of `ovus { 1, 0.6 }`, seen along +z.
    #[test]
    fn ovus_uv_matches_povray() {
        let o = Ovus::new(1.0, 0.6).unwrap();
        for (x, y, u, v) in [
            (0.0, -0.9, 0.75, 0.110),
            (0.0, 0.0, 0.75, 0.404),
            (0.0, 1.0, 0.75, 0.737),
            (0.0, 1.4, 0.75, 0.875),
            (-0.5, 0.0, 0.667, 0.404),
            (0.8, 0.3, 0.902, 0.498),
        ] {
            let mut hits = Vec::new();
            o.intersect(
                &Ray::new(DVec3::new(x, y, -5.0), DVec3::Z),
                0.0,
                f64::INFINITY,
                &mut hits,
            );
            let h = hits.iter().min_by(|a, b| a.t.total_cmp(&b.t)).unwrap();
            assert!(
                (h.uv.x - u).abs() < 0.01 && (h.uv.y - v).abs() < 0.01,
                "({x}, {y}): {:?} vs ({u}, {v})",
                h.uv
            );
        }
    }

    #[test]
    fn big_top_makes_a_sphere() {
        let o = Ovus::new(0.5, 1.2).unwrap();
        assert!(matches!(o, Ovus::Sphere(_)));
        assert!(o.inside(DVec3::new(0.0, 1.6, 0.0)));
        assert!(!o.inside(DVec3::new(0.0, 1.8, 0.0)));
        assert!(Ovus::new(0.0, 0.0).is_none());
    }

    #[test]
    fn lemon_ends_and_bulge() {
        let l = Lemon::new(&scene::Lemon {
            base: DVec3::new(0.0, -1.0, 0.0),
            base_radius: 0.2,
            cap: DVec3::new(0.0, 1.0, 0.0),
            cap_radius: 0.2,
            inner_radius: 1.5,
            open: false,
        })
        .unwrap();
        // The bulge at the middle: the circle through (0.2, ±1) with radius
        // 1.5 centred on y = 0 reaches r = 0.2 - sqrt(1.5² - 1) + 1.5.
        let bulge = 0.2 - (1.5f64 * 1.5 - 1.0).sqrt() + 1.5;
        assert!(l.inside(DVec3::new(bulge - 1e-6, 0.0, 0.0)));
        assert!(!l.inside(DVec3::new(bulge + 1e-6, 0.0, 0.0)));
        assert!(!l.inside(DVec3::new(0.0, 1.01, 0.0)));
        let mut hits = Vec::new();
        l.intersect(
            &Ray::new(DVec3::new(0.0, 3.0, 0.0), -DVec3::Y),
            0.0,
            f64::INFINITY,
            &mut hits,
        );
        hits.sort_by(|a, b| a.t.total_cmp(&b.t));
        assert_eq!(hits.len(), 2, "{hits:?}");
        assert!((hits[0].t - 2.0).abs() < 1e-9 && (hits[1].t - 4.0).abs() < 1e-9);
        assert!(Lemon::new(&scene::Lemon {
            inner_radius: 0.5,
            ..scene::Lemon {
                base: DVec3::ZERO,
                base_radius: 0.0,
                cap: DVec3::Y * 2.0,
                cap_radius: 0.0,
                inner_radius: 0.0,
                open: false,
            }
        })
        .is_none());
    }
}
