//! Bounding boxes that may be infinite on some sides, for CSG built from
//! unbounded shapes.
//!
//! POV-Ray scenes build finite solids out of infinite ones: shapes.inc's
//! `Cylinder_Y` is the quadric `x² + z² - 1`, and
//!
//! ```pov
//! intersection { plane { y, 10 } object { Cylinder_Y scale 2 } plane { -y, -8 } }
//! ```
//!
//! is a finite disc. Boxes here use `±inf` for the open sides: a plane
//! `y = 10` has the surface box `(-inf, 10, -inf)..(inf, 10, inf)` and the
//! solid box `(-inf, -inf, -inf)..(inf, 10, inf)`; `Cylinder_Y` is the slab
//! `|x| <= 1, |z| <= 1` in both. An intersection meets its children's boxes
//! and then shrinks the meet with each child that is a quadric (planes,
//! spheres and order-2 polynomials whose world-space form has no cross
//! terms): within the box, `a_k x_k² + b_k x_k <= -c - Σ_{l≠k} min_l`
//! confines each axis `k` in turn ([`refine`]), which is what turns
//! `intersection { plane plane Hyperboloid_Y }` into a finite box.
//!
//! Every box a rule produces is widened by a relative margin (`pad`), so
//! rounding can never cull a surface lying on a box face; a derived box can
//! shrink to a sliver but is never declared empty by rounding.

use glam::{DAffine3, DMat3, DVec3};

use crate::math::Aabb;

/// All of space: the box of an unbounded set.
pub const ALL: Aabb = Aabb {
    min: DVec3::NEG_INFINITY,
    max: DVec3::INFINITY,
};

/// Relative widening of derived boxes.
const PAD: f64 = 1e-9;

/// Whether the box is finite on every side (an empty box counts as finite:
/// it holds nothing).
pub fn is_finite(b: &Aabb) -> bool {
    b.is_empty() || (b.min.is_finite() && b.max.is_finite())
}

/// `b` widened by `PAD` times its largest finite coordinate magnitude (plus
/// a tiny absolute margin); infinite sides stay infinite, empty boxes empty.
pub fn pad(b: Aabb) -> Aabb {
    if b.is_empty() {
        return b;
    }
    let mut m: f64 = 0.0;
    for v in [b.min, b.max] {
        for x in v.to_array() {
            if x.is_finite() {
                m = m.max(x.abs());
            }
        }
    }
    let pad = DVec3::splat(m * PAD + 1e-12);
    Aabb {
        min: b.min - pad,
        max: b.max + pad,
    }
}

/// The box holding the image of `b` under `m`, where `b` may have infinite
/// sides. A matrix entry whose magnitude is below 1e-12 of its row's
/// largest is taken as zero against an infinite extent (the `cos 90°` of
/// `rotate 90*x` is 6e-17, not 0), so an axis-aligned slab stays a slab
/// when it is turned by right angles; the error this allows is 1e-12 of
/// the distance along the open axis, far below any padding once the box is
/// met with a finite one.
pub fn transform(b: &Aabb, m: &DAffine3) -> Aabb {
    if b.is_empty() {
        return *b;
    }
    if is_finite(b) {
        return b.transformed(m);
    }
    let rows = m.matrix3.transpose();
    let mut min = m.translation;
    let mut max = m.translation;
    for j in 0..3 {
        let row = rows.col(j);
        let big = row.abs().max_element();
        for i in 0..3 {
            let k = row[i];
            let (lo, hi) = (b.min[i], b.max[i]);
            let infinite = !(lo.is_finite() && hi.is_finite());
            if k == 0.0 || (infinite && k.abs() <= 1e-12 * big) {
                continue;
            }
            let (a, c) = (k * lo, k * hi);
            min[j] += a.min(c);
            max[j] += a.max(c);
        }
    }
    Aabb { min, max }
}

/// A quadric without cross terms, `Σ a_k x_k² + b_k x_k + c`, standing for
/// the set where it is `<= 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separable {
    pub a: DVec3,
    pub b: DVec3,
    pub c: f64,
}

impl Separable {
    /// The world-space form of the object-space quadric `p·(A p) + b·p + c`
    /// (`A` symmetric) for an object placed by `object_from_world`; `None`
    /// when the world form has cross terms (a cylinder turned by 45°).
    pub fn from_quadric(
        a: &DMat3,
        b: DVec3,
        c: f64,
        object_from_world: &DAffine3,
    ) -> Option<Separable> {
        // p = L x + l: the quadric in x is x·(LᵀAL)x + (2LᵀA l + Lᵀb)·x + ...
        let l = object_from_world.matrix3;
        let l0 = object_from_world.translation;
        let aw = l.transpose() * *a * l;
        let bw = l.transpose() * (2.0 * (*a * l0) + b);
        let cw = l0.dot(*a * l0) + b.dot(l0) + c;
        let diag = DVec3::new(aw.x_axis.x, aw.y_axis.y, aw.z_axis.z);
        let scale = diag.abs().max_element().max(bw.abs().max_element());
        let cross = aw
            .y_axis
            .x
            .abs()
            .max(aw.z_axis.x.abs())
            .max(aw.z_axis.y.abs());
        if !(scale.is_finite() && cw.is_finite()) || cross > 1e-12 * scale {
            return None;
        }
        Some(Separable {
            a: diag,
            b: bw,
            c: cw,
        })
    }

    pub fn negated(self) -> Separable {
        Separable {
            a: -self.a,
            b: -self.b,
            c: -self.c,
        }
    }
}

/// The least value of `a x² + b x` for `x` in `[lo, hi]` (`lo <= hi`, either
/// may be infinite); `-inf` when unbounded below.
fn least(a: f64, b: f64, lo: f64, hi: f64) -> f64 {
    let f = |x: f64| a * x * x + b * x;
    if a > 0.0 {
        f((-b / (2.0 * a)).clamp(lo, hi))
    } else if a < 0.0 {
        if lo.is_finite() && hi.is_finite() {
            f(lo).min(f(hi))
        } else {
            f64::NEG_INFINITY
        }
    } else if b > 0.0 {
        if lo.is_finite() {
            b * lo
        } else {
            f64::NEG_INFINITY
        }
    } else if b < 0.0 {
        if hi.is_finite() {
            b * hi
        } else {
            f64::NEG_INFINITY
        }
    } else {
        0.0
    }
}

/// The interval of `x` where `a x² + b x <= r`, when it is one interval
/// (`a >= 0`); `None` when it gives no bound. A set empty by a margin
/// within rounding comes back as the single point nearest to it.
fn solve(a: f64, b: f64, r: f64) -> Option<(f64, f64)> {
    if !r.is_finite() {
        return None;
    }
    if a > 0.0 {
        let v = -b / (2.0 * a);
        let d = (r / a + v * v).max(0.0).sqrt();
        Some((v - d, v + d))
    } else if a < 0.0 {
        None
    } else if b > 0.0 {
        Some((f64::NEG_INFINITY, r / b))
    } else if b < 0.0 {
        Some((r / b, f64::INFINITY))
    } else {
        None
    }
}

/// Shrinks `b` to a box holding every point of `b` where all the `forms`
/// are `<= 0`. A few sweeps, as each axis narrowed can narrow the others.
pub fn refine(mut b: Aabb, forms: &[Separable]) -> Aabb {
    if forms.is_empty() || b.is_empty() {
        return b;
    }
    for _ in 0..3 {
        let before = b;
        for q in forms {
            let least3 = DVec3::new(
                least(q.a.x, q.b.x, b.min.x, b.max.x),
                least(q.a.y, q.b.y, b.min.y, b.max.y),
                least(q.a.z, q.b.z, b.min.z, b.max.z),
            );
            for k in 0..3 {
                let others: f64 = (0..3).filter(|&l| l != k).map(|l| least3[l]).sum();
                let Some((lo, hi)) = solve(q.a[k], q.b[k], -q.c - others) else {
                    continue;
                };
                let m = lo.abs().max(hi.abs());
                let margin = if m.is_finite() {
                    m * PAD + 1e-12
                } else {
                    lo.abs().min(hi.abs()) * PAD + 1e-12
                };
                let (lo, hi) = (lo - margin, hi + margin);
                // Never empty a box by rounding: clamp to the box instead.
                b.min[k] = b.min[k].max(lo.min(b.max[k]));
                b.max[k] = b.max[k].min(hi.max(b.min[k]));
            }
        }
        if b == before {
            break;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(n: DVec3, d: f64) -> Separable {
        Separable {
            a: DVec3::ZERO,
            b: n,
            c: -d,
        }
    }

    #[test]
    fn planes_and_cylinders_become_slabs() {
        let y_below_10 = refine(ALL, &[plane(DVec3::Y, 10.0)]);
        assert!(y_below_10.max.y >= 10.0 && y_below_10.max.y < 10.0 + 1e-6);
        assert_eq!(y_below_10.min.y, f64::NEG_INFINITY);
        assert_eq!(y_below_10.max.x, f64::INFINITY);
        // Cylinder_Y scaled by 2: x² + z² - 4.
        let cyl = Separable {
            a: DVec3::new(1.0, 0.0, 1.0),
            b: DVec3::ZERO,
            c: -4.0,
        };
        let b = refine(ALL, &[cyl, plane(DVec3::Y, 10.0), plane(-DVec3::Y, -8.0)]);
        assert!(is_finite(&b), "{b:?}");
        assert!((b.min - DVec3::new(-2.0, 8.0, -2.0)).abs().max_element() < 1e-6);
        assert!((b.max - DVec3::new(2.0, 10.0, 2.0)).abs().max_element() < 1e-6);
    }

    #[test]
    fn hyperboloid_between_planes_is_finite() {
        // x² - y² + z² - 1 (Hyperboloid_Y) for 2 <= y <= 3.
        let h = Separable {
            a: DVec3::new(1.0, -1.0, 1.0),
            b: DVec3::ZERO,
            c: -1.0,
        };
        let b = refine(ALL, &[h, plane(DVec3::Y, 3.0), plane(-DVec3::Y, -2.0)]);
        let r = 10f64.sqrt();
        assert!(is_finite(&b));
        assert!((b.max.x - r).abs() < 1e-6 && (b.min.z + r).abs() < 1e-6);
    }

    #[test]
    fn transformed_slabs_stay_slabs() {
        let slab = Aabb {
            min: DVec3::new(-1.0, f64::NEG_INFINITY, -1.0),
            max: DVec3::new(1.0, f64::INFINITY, 1.0),
        };
        let m = DAffine3::from_translation(DVec3::new(5.0, 0.0, 0.0))
            * DAffine3::from_rotation_x(std::f64::consts::FRAC_PI_2);
        let t = transform(&slab, &m);
        assert!((t.min.x - 4.0).abs() < 1e-12 && (t.max.x - 6.0).abs() < 1e-12);
        assert!((t.min.y + 1.0).abs() < 1e-12 && (t.max.y - 1.0).abs() < 1e-12);
        assert!(t.min.z == f64::NEG_INFINITY && t.max.z == f64::INFINITY);
        // At 45° the slab has no finite side in y or z.
        let t = transform(
            &slab,
            &DAffine3::from_rotation_x(std::f64::consts::FRAC_PI_4),
        );
        assert!(t.min.y == f64::NEG_INFINITY && t.max.z == f64::INFINITY);
        assert!((t.max.x - 1.0).abs() < 1e-12);
    }

    #[test]
    fn world_form_of_a_moved_quadric() {
        // The unit sphere scaled by (2, 1, 1) and moved to (3, 0, 0).
        let world_from_object = DAffine3::from_translation(DVec3::new(3.0, 0.0, 0.0))
            * DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0));
        let q = Separable::from_quadric(
            &DMat3::IDENTITY,
            DVec3::ZERO,
            -1.0,
            &world_from_object.inverse(),
        )
        .unwrap();
        let b = refine(ALL, &[q]);
        assert!((b.min.x - 1.0).abs() < 1e-6 && (b.max.x - 5.0).abs() < 1e-6);
        assert!((b.max.y - 1.0).abs() < 1e-6);
        // Turned by 45° about z it has cross terms.
        let turned = DAffine3::from_rotation_z(0.7) * world_from_object;
        assert!(
            Separable::from_quadric(&DMat3::IDENTITY, DVec3::ZERO, -1.0, &turned.inverse())
                .is_none()
        );
    }
}
