//! Polynomial surfaces: `quadric { <A,B,C>, <D,E,F>, <G,H,I>, J }`,
//! `cubic { <20 coefficients> }`, `quartic { <35 coefficients> }` and
//! `poly { Order, <coefficients> }` (order 2 to 35), all the zero set of
//! one polynomial f(x, y, z); inside is where f < 0. `sturm` is accepted and
//! changes nothing (`roots` is always the robust solver).
//!
//! The coefficients come in POV-Ray's order: the terms x^i y^j z^k sorted by
//! the power of x descending, then of y, then of z (so a quartic begins x⁴,
//! x³y, x³z, x³, x²y², ... and ends with the constant). These surfaces are
//! unbounded: scenes bound them with `bounded_by` or `clipped_by`.

use glam::{DMat3, DVec2, DVec3};

use super::roots::{quadratic_in, roots_in, MAX_DEGREE};
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    order: usize,
    /// The non-zero terms: coefficient and powers of x, y, z.
    terms: Vec<(f64, [u8; 3])>,
    /// For order 1 and 2 (`quadric`, shapes.inc's cylinders and cones): the
    /// same polynomial as `p·Ap + b·p + c`, solved in closed form.
    quadric: Option<Quadric>,
    /// The quadric again where its matrix is diagonal (shapes.inc's
    /// cylinders, cones, spheres, ellipsoids, paraboloids): fewer products.
    diagonal: Option<Diagonal>,
    /// The polynomial along a ray `p0 + d·s`, expanded once: every term
    /// x^i y^j z^k turned by the binomial theorem into monomials in the six
    /// numbers p0ₓ, dₓ, p0ᵧ, dᵧ, p0_z, d_z, equal ones merged, sorted by the
    /// power of s they belong to. A ray then costs a table of powers, one
    /// product per factor and at most three per monomial, with no per-term
    /// convolutions.
    ray_terms: Vec<RayMonomial>,
    /// `ray_terms[ray_start[m]..ray_start[m + 1]]` make the coefficient of
    /// s^m.
    ray_start: Vec<u32>,
    /// The per-axis products `p0^(i-a) d^a` the monomials use, each once:
    /// the factor table's slots from 1 on (slot 0 holds 1).
    factors: Vec<Factor>,
    /// The radius of a ball around the origin outside which f > 0, where
    /// one can be proved (`bounding_radius`): the surface and the inside
    /// lie within it, so the shape gets a finite box and a ray's roots are
    /// sought only over its chord of the ball.
    radius: Option<f64>,
}

/// A radius outside which f > 0, when the terms of highest degree n
/// dominate everywhere. For |p| = ρ the top terms with even powers and
/// positive coefficients are at least L ρ^n, with L the larger of two
/// bounds: the pure powers a x^n + b y^n + c z^n alone are at least
/// min(a, b, c) 3^(1 - n/2) ρ^n (power mean); and in X = x², Y = y², Z = z²
/// those terms are a form of degree n/2 on the simplex X + Y + Z = ρ²,
/// which is a weighted mean of its Bernstein coefficients (coefficient over
/// multinomial, zero where a term is missing), so at least their minimum
/// (exact for (x² + y² + z²)²). Every other term is at most |coefficient|
/// ρ^degree in size. The radius is where that lower bound, a polynomial in
/// ρ with one sign change, turns positive. `None` where it never does (open
/// surfaces such as paraboloids, saddles, cylinders).
fn bounding_radius(terms: &[(f64, [u8; 3])]) -> Option<f64> {
    let degree = |e: [u8; 3]| e.iter().map(|&k| k as usize).sum::<usize>();
    let n = terms.iter().map(|&(_, e)| degree(e)).max()?;
    if n == 0 || n % 2 == 1 {
        return None;
    }
    let half = n / 2;
    let fact = |k: usize| (1..=k).fold(1.0f64, |a, i| a * i as f64);
    let mut pure = [0.0f64; 3];
    // Bernstein coefficients of the even top terms, indexed by (a, b).
    let mut simplex = vec![0.0f64; (half + 1) * (half + 1)];
    let mut lower = vec![0.0f64; n + 1];
    for &(c, e) in terms {
        let d = degree(e);
        if d == n && c > 0.0 && e.iter().all(|&k| k % 2 == 0) {
            if let Some(axis) = (0..3).find(|&a| e[a] as usize == n) {
                pure[axis] = c;
            }
            let (a, b, k) = (e[0] as usize / 2, e[1] as usize / 2, e[2] as usize / 2);
            simplex[a * (half + 1) + b] = c / (fact(half) / (fact(a) * fact(b) * fact(k)));
        } else {
            lower[d] += c.abs();
        }
    }
    let power_mean =
        pure.iter().fold(f64::INFINITY, |m, &c| m.min(c)) * 3f64.powf(1.0 - n as f64 / 2.0);
    let mut bernstein = f64::INFINITY;
    for a in 0..=half {
        for b in 0..=half - a {
            bernstein = bernstein.min(simplex[a * (half + 1) + b]);
        }
    }
    let lead = power_mean.max(bernstein) - lower[n];
    if !(lead > 0.0) {
        return None;
    }
    // g(ρ) = lead ρ^n - Σ lower[k] ρ^k: negative below its one positive
    // root, positive above.
    let g =
        |r: f64| lead * r.powi(n as i32) - (0..n).map(|k| lower[k] * r.powi(k as i32)).sum::<f64>();
    let mut hi = 1.0;
    while g(hi) <= 0.0 {
        hi *= 2.0;
        if hi > 1e150 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi * (1.0 + 1e-6) + 1e-12)
}

/// A ray as [`Poly::ray_frame`] gives it.
#[derive(Clone, Copy)]
struct RayFrame {
    len: f64,
    d: DVec3,
    u0: f64,
    p0: DVec3,
    lo: f64,
    hi: f64,
}

/// `k · p0ₓ^(i-a) dₓ^a · p0ᵧ^(j-b) dᵧ^b · p0_z^(l-m) d_z^m`, one monomial of
/// the coefficient of s^(a + b + m), as `k · f[x] · f[y] · f[z]`: the
/// slots of its three axes' factors in the table of a ray's factors
/// ([`Factor`]), slot 0 (which holds 1) for an axis whose power is zero.
/// A factor of 1 changes no product, so this gives the bits of
/// `k · (p0ₓ^(i-a) dₓ^a) · (p0ᵧ^(j-b) dᵧ^b) · (p0_z^(l-m) d_z^m)` written
/// out in full.
#[derive(Clone, Copy, Debug, PartialEq)]
struct RayMonomial {
    k: f64,
    f: [u16; 3],
}

/// The product `p0^(i-a) · d^a` along one axis: where its two powers lie
/// in a ray's flat table of powers, whose row r (from r·N on, `N` =
/// [`powers_len`]) holds the powers of p0ₓ, dₓ, p0ᵧ, dᵧ, p0_z, d_z in turn.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Factor {
    p: u8,
    d: u8,
}

/// The length of a row of powers for a polynomial of order `order`: one
/// more than the order, rounded up to the few table sizes compiled.
fn powers_len(order: usize) -> usize {
    match order {
        0..=4 => 5,
        5..=8 => 9,
        9..=16 => 17,
        _ => MAX_DEGREE + 1,
    }
}

/// `x^0 ..= x^top` (`top` below `N`), each to the bit as `x.powi(e)`
/// gives it: a run-time exponent goes to compiler-builtins' `__powidf2`,
/// which multiplies 1 by the squares x, x², x⁴, ... for the set bits of
/// `e`, the lowest first. So x^e is x^(e - h) · x^h, h the highest power
/// of two in e: one product per power, and no call.
fn powers<const N: usize>(x: f64, top: usize) -> [f64; N] {
    let mut p = [1.0f64; N];
    // x^h, h the highest power of two not above e.
    let (mut square, mut h) = (x, 1);
    for e in 1..=top {
        if e == 2 * h {
            square *= square;
            h = e;
        }
        p[e] = p[e - h] * square;
    }
    p
}

/// The binomial coefficient, exact in f64 for n <= 35.
fn binomial(n: usize, k: usize) -> f64 {
    (0..k)
        .fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
        .round()
}

/// The monomial table of `Poly::ray_terms`, its starts per power of s and
/// the factors its monomials use.
fn ray_table(order: usize, terms: &[(f64, [u8; 3])]) -> (Vec<RayMonomial>, Vec<u32>, Vec<Factor>) {
    // Keyed by the power of s, then per axis by (i, a): the order the
    // monomials have always been summed in (the same sums, the same bits).
    type Key = (usize, [(usize, usize); 3]);
    let mut merged: std::collections::BTreeMap<Key, f64> = Default::default();
    for &(c, [i, j, l]) in terms {
        let (i, j, l) = (i as usize, j as usize, l as usize);
        for a in 0..=i {
            for b in 0..=j {
                for m in 0..=l {
                    let k = c * binomial(i, a) * binomial(j, b) * binomial(l, m);
                    *merged
                        .entry((a + b + m, [(i, a), (j, b), (l, m)]))
                        .or_insert(0.0) += k;
                }
            }
        }
    }
    let mut factors: Vec<Factor> = Vec::new();
    let row = powers_len(order);
    let mut slot = |axis: usize, (i, a): (usize, usize)| -> u16 {
        if i == 0 {
            return 0;
        }
        // At most 5·36 + 35: a byte.
        let f = Factor {
            p: (2 * axis * row + i - a) as u8,
            d: ((2 * axis + 1) * row + a) as u8,
        };
        let at = factors.iter().position(|&g| g == f).unwrap_or_else(|| {
            factors.push(f);
            factors.len() - 1
        });
        at as u16 + 1
    };
    let mut table = Vec::with_capacity(merged.len());
    let mut start = vec![0u32; order + 2];
    for ((power, axes), k) in merged {
        if k != 0.0 {
            let f = [slot(0, axes[0]), slot(1, axes[1]), slot(2, axes[2])];
            table.push(RayMonomial { k, f });
            start[power + 1] += 1;
        }
    }
    for m in 1..start.len() {
        start[m] += start[m - 1];
    }
    (table, start, factors)
}

/// A polynomial of degree at most two, `p·(A p) + b·p + c` with symmetric
/// `A`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadric {
    pub a: DMat3,
    pub b: DVec3,
    pub c: f64,
}

impl Quadric {
    #[inline]
    pub fn eval(&self, p: DVec3) -> f64 {
        p.dot(self.a * p) + self.b.dot(p) + self.c
    }

    #[inline]
    pub fn gradient(&self, p: DVec3) -> DVec3 {
        2.0 * (self.a * p) + self.b
    }

    /// The coefficients of the polynomial along `p0 + d·s`, from the
    /// constant term up.
    #[inline]
    pub fn along(&self, p0: DVec3, d: DVec3) -> [f64; 3] {
        let ad = self.a * d;
        [self.eval(p0), 2.0 * p0.dot(ad) + self.b.dot(d), d.dot(ad)]
    }
}

/// A quadric `a·(p∘p) + b·p + c` whose matrix is diagonal, `a` its
/// diagonal: [`Quadric`]'s sums with the products by the zero entries left
/// out. For a finite point or ray each value is [`Quadric`]'s (the same
/// products, summed in the same order), except that a zero may differ in
/// sign: a dropped product is a zero entry times a finite number, ±0, and
/// adding ±0 changes no other value. The users keep the bits: `inside`
/// compares with 0; the ray's coefficients fall back to [`Quadric`]'s where
/// one is 0; the gradient adds `b` last, whose entries are never -0 (a zero
/// plus a non-zero entry of `b` is that entry, ±0 + +0 is +0).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Diagonal {
    a: DVec3,
    b: DVec3,
    /// Whether `b` has a non-zero entry (else its products are left out).
    linear: bool,
    c: f64,
}

impl Diagonal {
    /// `q` as a [`Diagonal`], where its matrix is diagonal and no entry of
    /// `b` is -0.
    fn new(q: &Quadric) -> Option<Diagonal> {
        let m = q.a;
        let off = [
            m.x_axis.y, m.x_axis.z, m.y_axis.x, m.y_axis.z, m.z_axis.x, m.z_axis.y,
        ];
        let negative_zero =
            q.b.to_array()
                .iter()
                .any(|&v| v == 0.0 && v.is_sign_negative());
        (off.iter().all(|&v| v == 0.0) && !negative_zero).then(|| Diagonal {
            a: DVec3::new(m.x_axis.x, m.y_axis.y, m.z_axis.z),
            b: q.b,
            linear: q.b != DVec3::ZERO,
            c: q.c,
        })
    }

    /// `p·(a∘p)`, summed as `Quadric::eval`'s `p·(A p)`.
    #[inline(always)]
    fn square(&self, p: DVec3, q: DVec3) -> f64 {
        p.dot(self.a * q)
    }

    /// [`Quadric::eval`] but for the sign of a zero (`p` finite).
    #[inline(always)]
    fn eval(&self, p: DVec3) -> f64 {
        let square = self.square(p, p);
        let v = if self.linear {
            square + self.b.dot(p)
        } else {
            square
        };
        v + self.c
    }

    /// [`Quadric::gradient`] to the bit (`p` finite).
    #[inline(always)]
    fn gradient(&self, p: DVec3) -> DVec3 {
        2.0 * (self.a * p) + self.b
    }

    /// [`Quadric::along`] but for the sign of a zero (`p0` and `d`
    /// finite).
    #[inline(always)]
    fn along(&self, p0: DVec3, d: DVec3) -> [f64; 3] {
        let ad = self.a * d;
        let c1 = if self.linear {
            2.0 * p0.dot(ad) + self.b.dot(d)
        } else {
            2.0 * p0.dot(ad)
        };
        [self.eval(p0), c1, d.dot(ad)]
    }
}

/// The hits of a quadric along a ray: the roots in `frame`'s interval of
/// the polynomial whose coefficients `along(p0, d)` gives, with the
/// gradients `normal` gives.
#[inline(always)]
fn quadric_hits(
    frame: &RayFrame,
    t_min: f64,
    t_max: f64,
    out: &mut Vec<LocalHit>,
    along: impl Fn(DVec3, DVec3) -> [f64; 3],
    normal: impl Fn(DVec3) -> DVec3,
) {
    let RayFrame {
        len,
        d,
        u0,
        p0,
        lo,
        hi,
    } = *frame;
    let mut roots = [0.0; 2];
    let count = quadratic_in(along(p0, d), lo, hi, &mut roots);
    for &s in &roots[..count] {
        let t = (s + u0) / len;
        if t > t_min && t < t_max {
            out.push(LocalHit::new(t, normal(p0 + d * s), DVec2::ZERO));
        }
    }
}

/// [`Quadric::along`] out of line: the diagonal quadrics' rare case.
#[cold]
#[inline(never)]
fn dense_along(q: &Quadric, p0: DVec3, d: DVec3) -> [f64; 3] {
    q.along(p0, d)
}

/// [`Quadric::gradient`] out of line: the diagonal quadrics' rare case.
#[cold]
#[inline(never)]
fn dense_gradient(q: &Quadric, p: DVec3) -> DVec3 {
    q.gradient(p)
}

/// Whether every component of the vectors is finite: their sum is where
/// they are (or a sum that overflows says no, which only costs the caller
/// its slower path).
#[inline(always)]
fn all_finite(v: &[DVec3]) -> bool {
    v.iter().map(|v| v.x + v.y + v.z).sum::<f64>().is_finite()
}

impl Poly {
    /// `None` for an order above [`MAX_DEGREE`], a wrong coefficient count or
    /// a polynomial without terms.
    pub fn new(order: u32, coefficients: &[f64]) -> Option<Poly> {
        let order = order as usize;
        if !(1..=MAX_DEGREE).contains(&order) {
            return None;
        }
        let mut terms = Vec::new();
        let mut it = coefficients.iter();
        for i in (0..=order).rev() {
            for j in (0..=order - i).rev() {
                for k in (0..=order - i - j).rev() {
                    let c = *it.next()?;
                    if c != 0.0 {
                        terms.push((c, [i as u8, j as u8, k as u8]));
                    }
                }
            }
        }
        if it.next().is_some() || terms.is_empty() {
            return None;
        }
        let quadric = (order <= 2).then(|| {
            let mut q = Quadric {
                a: DMat3::ZERO,
                b: DVec3::ZERO,
                c: 0.0,
            };
            for &(k, e) in &terms {
                let axes: Vec<usize> = (0..3)
                    .flat_map(|a| std::iter::repeat_n(a, e[a] as usize))
                    .collect();
                match axes[..] {
                    [] => q.c += k,
                    [i] => q.b[i] += k,
                    [i, j] if i == j => q.a.col_mut(i)[i] += k,
                    [i, j] => {
                        q.a.col_mut(i)[j] += 0.5 * k;
                        q.a.col_mut(j)[i] += 0.5 * k;
                    }
                    _ => unreachable!("order 2 has no cubic terms"),
                }
            }
            q
        });
        let (ray_terms, ray_start, factors) = ray_table(order, &terms);
        let radius = bounding_radius(&terms);
        Some(Poly {
            order,
            terms,
            diagonal: quadric.as_ref().and_then(Diagonal::new),
            quadric,
            ray_terms,
            ray_start,
            factors,
            radius,
        })
    }

    /// The polynomial as a quadric, for order 1 and 2.
    pub fn quadric(&self) -> Option<&Quadric> {
        self.quadric.as_ref()
    }

    #[inline]
    pub fn eval(&self, p: DVec3) -> f64 {
        match &self.quadric {
            Some(q) => q.eval(p),
            None => self.eval_poly(p),
        }
    }

    /// [`Poly::eval`] for order 3 and up (not inlined into the quadrics'
    /// callers, for the same reason as `intersect_poly`).
    #[inline(never)]
    fn eval_poly(&self, p: DVec3) -> f64 {
        match self.order {
            0..=4 => self.eval_with::<5>(p),
            5..=8 => self.eval_with::<9>(p),
            _ => self.eval_with::<{ MAX_DEGREE + 1 }>(p),
        }
    }

    /// [`Poly::eval`] for an order below `N`: `Σ c · x^i · y^j · z^k`, the
    /// powers from tables ([`powers`]).
    fn eval_with<const N: usize>(&self, p: DVec3) -> f64 {
        let [px, py, pz] = [p.x, p.y, p.z].map(|v| powers::<N>(v, self.order));
        self.terms
            .iter()
            .map(|&(c, [i, j, k])| c * px[usize::from(i)] * py[usize::from(j)] * pz[usize::from(k)])
            .sum()
    }

    pub fn gradient(&self, p: DVec3) -> DVec3 {
        if let Some(q) = &self.quadric {
            return q.gradient(p);
        }
        match self.order {
            0..=4 => self.gradient_with::<5>(p),
            5..=8 => self.gradient_with::<9>(p),
            _ => self.gradient_with::<{ MAX_DEGREE + 1 }>(p),
        }
    }

    /// [`Poly::gradient`] for an order below `N`, the powers from tables
    /// ([`powers`]).
    fn gradient_with<const N: usize>(&self, p: DVec3) -> DVec3 {
        let [px, py, pz] = [p.x, p.y, p.z].map(|v| powers::<N>(v, self.order));
        // d/dv v^e = e v^(e-1), and 0 where e is 0.
        let dpw = |pw: &[f64; N], e: u8| {
            if e == 0 {
                0.0
            } else {
                e as f64 * pw[usize::from(e) - 1]
            }
        };
        let mut g = DVec3::ZERO;
        for &(c, [i, j, k]) in &self.terms {
            let (xi, yj, zk) = (px[usize::from(i)], py[usize::from(j)], pz[usize::from(k)]);
            g.x += c * dpw(&px, i) * yj * zk;
            g.y += c * xi * dpw(&py, j) * zk;
            g.z += c * xi * yj * dpw(&pz, k);
        }
        g
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        match &self.quadric {
            Some(q) => self.intersect_quadric(q, ray, t_min, t_max, out),
            None => self.intersect_poly(ray, t_min, t_max, out),
        }
    }

    /// The ray in the frame the roots are sought in: its length `len`, its
    /// unit direction `d`, the parameter `u0` of its point `p0` nearest the
    /// origin, and the interval of `s` (the unit-speed parameter from `p0`)
    /// to search. Solving in `s`, where the coefficients are smallest, is
    /// what keeps high-order roots accurate for far-away cameras. `None`
    /// where the ray has no direction or misses the bounding ball.
    #[inline(always)]
    fn ray_frame(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<RayFrame> {
        let len = ray.dir.length();
        if len == 0.0 {
            return None;
        }
        let d = ray.dir / len;
        let u0 = -ray.origin.dot(d);
        let p0 = ray.origin + d * u0;
        let (mut lo, mut hi) = (t_min * len - u0, t_max * len - u0);
        if let Some(r) = self.radius {
            // The chord of the bounding ball: p0 is the ray's point nearest
            // its centre.
            let h2 = p0.length_squared();
            if h2 >= r * r {
                return None;
            }
            let half = (r * r - h2).sqrt();
            (lo, hi) = (lo.max(-half), hi.min(half));
            if lo > hi {
                return None;
            }
        }
        Some(RayFrame {
            len,
            d,
            u0,
            p0,
            lo,
            hi,
        })
    }

    /// [`Poly::intersect`] for order 1 and 2: the polynomial in `s` from
    /// the matrix form, no tables, and its roots by the quadratic formula
    /// ([`quadratic_in`], the roots [`roots_in`] gives, to the bit).
    fn intersect_quadric(
        &self,
        q: &Quadric,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<LocalHit>,
    ) {
        let Some(frame) = self.ray_frame(ray, t_min, t_max) else {
            return;
        };
        match &self.diagonal {
            Some(g) => quadric_hits(
                &frame,
                t_min,
                t_max,
                out,
                |p0, d| {
                    // The same values but for zeros' signs; where one is 0
                    // (a ray through an axis or along one) the dense form
                    // gives its sign.
                    if all_finite(&[p0, d]) {
                        let c = g.along(p0, d);
                        if c.iter().all(|&k| k != 0.0) {
                            return c;
                        }
                    }
                    dense_along(q, p0, d)
                },
                |p| {
                    if all_finite(&[p]) {
                        g.gradient(p)
                    } else {
                        dense_gradient(q, p)
                    }
                },
            ),
            None => quadric_hits(
                &frame,
                t_min,
                t_max,
                out,
                |p0, d| q.along(p0, d),
                |p| q.gradient(p),
            ),
        }
    }

    /// [`Poly::intersect`] for order 3 and up. Not inlined: its tables
    /// would give the quadrics' path their stack frame (and its probes).
    #[inline(never)]
    fn intersect_poly(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let Some(RayFrame {
            len,
            d,
            u0,
            p0,
            lo,
            hi,
        }) = self.ray_frame(ray, t_min, t_max)
        else {
            return;
        };
        let mut hit = |s: f64| {
            let t = (s + u0) / len;
            if t > t_min && t < t_max {
                let p = p0 + d * s;
                out.push(LocalHit::new(t, self.gradient(p), DVec2::ZERO));
            }
        };
        match (self.order, self.factors.len()) {
            (0..=4, 0..=15) => self.roots_along::<5, 32, 16>(p0, d, lo, hi, &mut hit),
            (0..=4, _) => self.roots_along::<5, 32, 64>(p0, d, lo, hi, &mut hit),
            (5..=8, _) => self.roots_along::<9, 64, 256>(p0, d, lo, hi, &mut hit),
            (9..=16, _) => self.roots_along::<17, 128, 512>(p0, d, lo, hi, &mut hit),
            _ => self.roots_along::<{ MAX_DEGREE + 1 }, 256, 2048>(p0, d, lo, hi, &mut hit),
        }
    }

    /// The roots in `[lo, hi]` of the polynomial along `p0 + d·s`, in
    /// ascending order, for an order below `N` (tables as `coefficients`).
    fn roots_along<const N: usize, const P: usize, const F: usize>(
        &self,
        p0: DVec3,
        d: DVec3,
        lo: f64,
        hi: f64,
        hit: &mut impl FnMut(f64),
    ) {
        let c = self.coefficients::<N, P, F>(p0, d);
        // At most `order` roots: a table sized to the order, not to 35.
        let mut roots = [0.0; N];
        let count = roots_in(&c[..=self.order], lo, hi, &mut roots);
        for &s in &roots[..count] {
            hit(s);
        }
    }

    /// The coefficients in `s` of the polynomial along `p0 + d·s`, for an
    /// order below `N` (the tables are sized to fit: zeroing tables sized
    /// for degree 35 on every ray would dominate low orders). `P`, a power
    /// of two of at least `6 N`, sizes the flat table of powers (row r, from
    /// r·N on, holds the powers of p0ₓ, dₓ, p0ᵧ, dᵧ, p0_z, d_z in turn); `F`,
    /// a power of two above the factor count, the table of factors. Masking
    /// an index by a table's size less one lets the compiler drop its
    /// bounds check.
    fn coefficients<const N: usize, const P: usize, const F: usize>(
        &self,
        p0: DVec3,
        d: DVec3,
    ) -> [f64; N] {
        debug_assert!(P.is_power_of_two() && P >= 6 * N);
        debug_assert!(F.is_power_of_two() && F > self.factors.len());
        debug_assert_eq!(N, powers_len(self.order));
        // The small tables are filled whole, with loops of constant length
        // the compiler unrolls; the entries above the order are never read.
        let top = if N <= 9 { N - 1 } else { self.order };
        let mut pw = [1.0f64; P];
        for (r, x) in [p0.x, d.x, p0.y, d.y, p0.z, d.z].into_iter().enumerate() {
            let row = &mut pw[r * N..(r + 1) * N];
            for e in 1..=top {
                row[e] = row[e - 1] * x;
            }
        }
        let mut f = [1.0f64; F];
        let (pmask, fmask) = (P - 1, F - 1);
        for (slot, g) in f[1..].iter_mut().zip(&self.factors) {
            *slot = pw[usize::from(g.p) & pmask] * pw[usize::from(g.d) & pmask];
        }
        let mut c = [0.0f64; N];
        for (cm, ends) in c[..=self.order].iter_mut().zip(self.ray_start.windows(2)) {
            *cm = self.ray_terms[ends[0] as usize..ends[1] as usize]
                .iter()
                .map(|t| {
                    let [x, y, z] = t.f.map(|i| usize::from(i) & fmask);
                    t.k * f[x] * f[y] * f[z]
                })
                .sum();
        }
        c
    }

    #[inline]
    pub fn inside(&self, p: DVec3) -> bool {
        // A zero's sign does not change the comparison.
        if let Some(g) = &self.diagonal {
            if all_finite(&[p]) {
                return g.eval(p) < 0.0;
            }
        }
        self.eval(p) < 0.0
    }

    /// A box around the ball outside which f > 0, where one is known; the
    /// others are unbounded (scenes bound them with `clipped_by` or
    /// `bounded_by`).
    pub fn bounds(&self) -> Option<Aabb> {
        self.radius
            .map(|r| Aabb::new(DVec3::splat(-r), DVec3::splat(r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exponents of POV-Ray's coefficient order for degree `n`: powers
    /// of x, then y, then z, descending.
    fn term_order(n: usize) -> Vec<[usize; 3]> {
        let mut e = Vec::new();
        for i in (0..=n).rev() {
            for j in (0..=n - i).rev() {
                for k in (0..=n - i - j).rev() {
                    e.push([i, j, k]);
                }
            }
        }
        e
    }

    /// The unit sphere as a quadric: x² + y² + z² - 1.
    fn sphere() -> Poly {
        Poly::new(2, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -1.0]).unwrap()
    }

    #[test]
    fn quadric_sphere_is_hit_twice() {
        let mut out = Vec::new();
        sphere().intersect(
            &Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::new(0.0, 0.0, 2.0)),
            0.0,
            f64::INFINITY,
            &mut out,
        );
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        assert_eq!(out.len(), 2);
        assert!((out[0].t - 2.0).abs() < 1e-12 && (out[1].t - 3.0).abs() < 1e-12);
        assert!(out[0].normal.normalize().abs_diff_eq(-DVec3::Z, 1e-12));
    }

    #[test]
    fn quartic_torus_matches_the_torus_equation() {
        let p = Poly::new(4, &torus_coefficients()).unwrap();
        let mut out = Vec::new();
        p.intersect(
            &Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X),
            0.0,
            f64::INFINITY,
            &mut out,
        );
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        let ts: Vec<f64> = out.iter().map(|h| h.t).collect();
        let want = [3.75, 4.25, 5.75, 6.25];
        assert_eq!(ts.len(), 4, "{ts:?}");
        for (a, b) in ts.iter().zip(want) {
            assert!((a - b).abs() < 1e-9, "{ts:?}");
        }
        assert!(p.inside(DVec3::new(1.0, 0.0, 0.0)));
        assert!(!p.inside(DVec3::ZERO));
    }

    /// (x² + y² + z² + R² - r²)² - 4R²(x² + z²), R = 1, r = 0.25, as in
    /// shapesq.inc's torus-like quartics, written out term by term.
    fn torus_coefficients() -> Vec<f64> {
        let (r2, s2) = (1.0f64, 0.0625f64);
        let k = r2 - s2;
        let mut c = vec![0.0; 35];
        // Index of x^i y^j z^k in POV-Ray's order.
        let idx = |i: usize, j: usize, l: usize| {
            let mut n = 0;
            for a in (0..=4usize).rev() {
                for b in (0..=4 - a).rev() {
                    for d in (0..=4 - a - b).rev() {
                        if (a, b, d) == (i, j, l) {
                            return n;
                        }
                        n += 1;
                    }
                }
            }
            unreachable!()
        };
        c[idx(4, 0, 0)] = 1.0;
        c[idx(0, 4, 0)] = 1.0;
        c[idx(0, 0, 4)] = 1.0;
        c[idx(2, 2, 0)] = 2.0;
        c[idx(2, 0, 2)] = 2.0;
        c[idx(0, 2, 2)] = 2.0;
        c[idx(2, 0, 0)] = 2.0 * k - 4.0 * r2;
        c[idx(0, 2, 0)] = 2.0 * k;
        c[idx(0, 0, 2)] = 2.0 * k - 4.0 * r2;
        c[idx(0, 0, 0)] = k * k;
        c
    }

    /// The closed-form quadric finds the hits of the general solver: the
    /// same polynomial written as a cubic with zero cubic terms.
    #[test]
    fn quadric_matches_the_general_solver() {
        let mut rng = crate::math::Lcg(7);
        for _ in 0..200 {
            let q: Vec<f64> = (0..10).map(|_| rng.range(-2.0, 2.0)).collect();
            let quad = term_order(2);
            let cubic: Vec<f64> = term_order(3)
                .iter()
                .map(|e| quad.iter().position(|f| f == e).map_or(0.0, |i| q[i]))
                .collect();
            let (a, b) = (Poly::new(2, &q).unwrap(), Poly::new(3, &cubic).unwrap());
            assert!(a.quadric().is_some() && b.quadric().is_none());
            let p = rng.vec(-1.0, 1.0);
            assert!((a.eval(p) - b.eval(p)).abs() < 1e-12);
            assert!(a.gradient(p).abs_diff_eq(b.gradient(p), 1e-12));
            let ray = Ray::new(rng.vec(-5.0, 5.0), rng.vec(-1.0, 1.0));
            let (mut ha, mut hb) = (Vec::new(), Vec::new());
            a.intersect(&ray, 0.0, 100.0, &mut ha);
            b.intersect(&ray, 0.0, 100.0, &mut hb);
            assert_eq!(ha.len(), hb.len());
            ha.sort_by(|x, y| x.t.total_cmp(&y.t));
            hb.sort_by(|x, y| x.t.total_cmp(&y.t));
            for (x, y) in ha.iter().zip(&hb) {
                assert!((x.t - y.t).abs() < 1e-9 * x.t.abs().max(1.0));
                assert!(x.normal.abs_diff_eq(y.normal, 1e-9));
            }
        }
    }

    /// The diagonal quadrics' shortcut gives the dense form's hits and
    /// inside tests to the bit, on rays through the origin, along and
    /// across the axes, with zero components of either sign, and not
    /// finite.
    #[test]
    fn diagonal_quadrics_keep_the_bits() {
        // x², xy, xz, x, y², yz, y, z², z, 1 (and x, y, z, 1 for order 1).
        let shapes: [(u32, &[f64]); 8] = [
            (2, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -1.0]),
            (2, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0]),
            (2, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0]),
            (2, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -1.0]),
            (2, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0]),
            (2, &[1.0, 0.0, 0.0, -2.0, 2.0, 0.0, 0.0, 0.5, 1.0, -1.0]),
            (2, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, -0.25]),
            (1, &[0.0, 1.0, 0.0, -0.5]),
        ];
        let mut rng = crate::math::Lcg(29);
        let pick = |rng: &mut crate::math::Lcg| match (rng.range(0.0, 8.0)) as u32 {
            0 => 0.0,
            1 => -0.0,
            2 => 1.0,
            3 => -0.5,
            _ => rng.range(-3.0, 3.0),
        };
        let axes = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            -DVec3::X,
            -DVec3::Y,
            -DVec3::Z,
        ];
        let bits = |h: &LocalHit| [h.t, h.normal.x, h.normal.y, h.normal.z].map(f64::to_bits);
        for (order, coefficients) in shapes {
            let fast = Poly::new(order, coefficients).unwrap();
            assert!(fast.diagonal.is_some());
            let dense = Poly {
                diagonal: None,
                ..fast.clone()
            };
            for i in 0..20_000 {
                let o = DVec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng)) * 4.0;
                let d = match i % 5 {
                    0 => axes[i / 5 % 6],
                    1 => -o,
                    2 => DVec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng)),
                    _ => rng.vec(-1.0, 1.0),
                };
                let o = if i % 97 == 0 {
                    o + DVec3::X * f64::INFINITY
                } else {
                    o
                };
                let ray = Ray::new(o, d);
                let t_min = if i % 2 == 0 { 0.0 } else { 1e-6 };
                let (mut a, mut b) = (Vec::new(), Vec::new());
                fast.intersect(&ray, t_min, f64::INFINITY, &mut a);
                dense.intersect(&ray, t_min, f64::INFINITY, &mut b);
                assert_eq!(
                    a.iter().map(bits).collect::<Vec<_>>(),
                    b.iter().map(bits).collect::<Vec<_>>(),
                    "{ray:?}"
                );
                for h in &b {
                    let p = ray.at(h.t);
                    assert_eq!(fast.inside(p), dense.inside(p), "{p}");
                }
                assert_eq!(fast.inside(o), dense.inside(o), "{o}");
                assert_eq!(fast.inside(d), dense.inside(d), "{d}");
            }
        }
    }

    #[test]
    fn wrong_coefficient_counts_are_rejected() {
        assert!(Poly::new(3, &[1.0; 19]).is_none());
        assert!(Poly::new(3, &[1.0; 20]).is_some());
        assert!(Poly::new(2, &[0.0; 10]).is_none());
    }

    /// The expanded ray polynomial agrees with the surface's polynomial
    /// evaluated along the ray, for dense polynomials of several orders.
    #[test]
    fn ray_coefficients_match_direct_evaluation() {
        let mut rng = crate::math::Lcg(11);
        for order in [3usize, 4, 5, 7, 9] {
            let count = (order + 1) * (order + 2) * (order + 3) / 6;
            let coeffs: Vec<f64> = (0..count).map(|_| rng.range(-1.0, 1.0)).collect();
            let p = Poly::new(order as u32, &coeffs).unwrap();
            let (p0, d) = (rng.vec(-1.0, 1.0), rng.vec(-1.0, 1.0));
            let c = ray_coefficients(&p, p0, d);
            for s in [-1.3, -0.2, 0.0, 0.7, 1.1] {
                let want = p.eval(p0 + d * s);
                let got = super::super::roots::eval(&c[..=order], s);
                assert!(
                    (got - want).abs() < 1e-10 * (1.0 + want.abs()),
                    "order {order}: {got} vs {want}"
                );
            }
        }
    }

    /// A ray tangent to a quartic torus (grazing the top of its tube) gives
    /// no hit or hits at the tangent point only; a ray just below it gives
    /// the four crossings.
    #[test]
    fn tangent_rays_graze() {
        // (x² + y² + z² + 1 - 0.0625)² - 4(x² + z²): R = 1, r = 0.25.
        let c = torus_coefficients();
        let p = Poly::new(4, &c).unwrap();
        let mut out = Vec::new();
        p.intersect(
            &Ray::new(DVec3::new(-5.0, 0.25, 0.0), DVec3::X),
            0.0,
            f64::INFINITY,
            &mut out,
        );
        for h in &out {
            assert!(
                (h.t - 4.0).abs() < 1e-3 || (h.t - 6.0).abs() < 1e-3,
                "{out:?}"
            );
        }
        out.clear();
        p.intersect(
            &Ray::new(DVec3::new(-5.0, 0.2499, 0.0), DVec3::X),
            0.0,
            f64::INFINITY,
            &mut out,
        );
        assert_eq!(out.len(), 4, "{out:?}");
    }

    /// The radius bound holds the surface: f > 0 on and beyond it, and the
    /// open surfaces get none.
    #[test]
    fn bounding_radius_encloses_the_surface() {
        let torus = Poly::new(4, &torus_coefficients()).unwrap();
        let eighth = {
            // x⁸ + y⁸ + z⁸ - 0.5, plus a mixed term of odd powers.
            let mut c = vec![0.0; 165];
            let idx = term_order(8);
            let at = |e: [usize; 3]| idx.iter().position(|&f| f == e).unwrap();
            c[at([8, 0, 0])] = 1.0;
            c[at([0, 8, 0])] = 1.0;
            c[at([0, 0, 8])] = 1.0;
            c[at([1, 1, 1])] = 0.3;
            c[at([0, 0, 0])] = -0.5;
            Poly::new(8, &c).unwrap()
        };
        let mut rng = crate::math::Lcg(3);
        for p in [&torus, &eighth, &sphere()] {
            let r = p.radius.expect("bounded");
            for _ in 0..2000 {
                let v = rng.vec(-1.0, 1.0);
                if v.length_squared() < 1e-6 {
                    continue;
                }
                let q = v.normalize() * r * rng.range(1.0, 3.0);
                assert!(p.eval(q) > 0.0, "f({q}) = {}", p.eval(q));
            }
            assert!(p.bounds().is_some());
        }
        assert!(r_is_loose_but_finite(&torus));
        // A paraboloid and a saddle are open: no radius.
        assert!(
            Poly::new(2, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0])
                .unwrap()
                .bounds()
                .is_none()
        );
        assert!(Poly::new(
            3,
            &[
                1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                0.0, -1.0, 0.0, 0.0
            ]
        )
        .unwrap()
        .bounds()
        .is_none());
    }

    /// The coefficients along a ray by the tables `intersect` picks.
    fn ray_coefficients(p: &Poly, p0: DVec3, d: DVec3) -> Vec<f64> {
        let n = p.order;
        match (n, p.factors.len()) {
            (0..=4, 0..=15) => p.coefficients::<5, 32, 16>(p0, d)[..=n].to_vec(),
            (0..=4, _) => p.coefficients::<5, 32, 64>(p0, d)[..=n].to_vec(),
            (5..=8, _) => p.coefficients::<9, 64, 256>(p0, d)[..=n].to_vec(),
            (9..=16, _) => p.coefficients::<17, 128, 512>(p0, d)[..=n].to_vec(),
            _ => p.coefficients::<{ MAX_DEGREE + 1 }, 256, 2048>(p0, d)[..=n].to_vec(),
        }
    }

    /// The coefficients along a ray with every monomial's product written
    /// out in full, `k · (p0ₓ^(i-a) dₓ^a) · (p0ᵧ^(j-b) dᵧ^b) · (p0_z^(l-m)
    /// d_z^m)` (powers by repeated products), summed in the table's order.
    fn ray_coefficients_in_full(p: &Poly, p0: DVec3, d: DVec3) -> Vec<f64> {
        let power = |x: f64, e: usize| (0..e).fold(1.0, |acc, _| acc * x);
        let xs = [p0.x, d.x, p0.y, d.y, p0.z, d.z];
        let row = powers_len(p.order);
        let axis_factor = |axis: usize, slot: u16| {
            if slot == 0 {
                return 1.0;
            }
            let g = p.factors[usize::from(slot) - 1];
            let (pr, dr) = (usize::from(g.p) / row, usize::from(g.d) / row);
            assert_eq!((pr, dr), (2 * axis, 2 * axis + 1));
            power(xs[pr], usize::from(g.p) % row) * power(xs[dr], usize::from(g.d) % row)
        };
        (0..=p.order)
            .map(|m| {
                p.ray_terms[p.ray_start[m] as usize..p.ray_start[m + 1] as usize]
                    .iter()
                    .map(|t| {
                        t.k * axis_factor(0, t.f[0])
                            * axis_factor(1, t.f[1])
                            * axis_factor(2, t.f[2])
                    })
                    .sum()
            })
            .collect()
    }

    /// The tables of powers hold what `powi` gives, to the bit, for every
    /// exponent up to the highest order and values small, large, negative
    /// and not finite.
    #[test]
    fn powers_are_powi_to_the_bit() {
        let mut uniform = crate::math::xorshift(0x2545_f491_4f6c_dd1d);
        let mut xs: Vec<f64> = (0..2000)
            .map(|i| (uniform() * 2.0 - 1.0) * [1e-3, 0.7, 3.0, 1e5][i % 4])
            .collect();
        xs.extend([
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
        for x in xs {
            let p = powers::<{ MAX_DEGREE + 1 }>(x, MAX_DEGREE);
            let q = powers::<5>(x, 4);
            for e in 0..=MAX_DEGREE {
                // A run-time exponent, as `eval` and `gradient` had.
                let want = x.powi(std::hint::black_box(e as i32));
                assert_eq!(p[e].to_bits(), want.to_bits(), "{x}^{e}");
                if e < 5 {
                    assert_eq!(q[e].to_bits(), want.to_bits(), "{x}^{e}");
                }
            }
        }
    }

    /// The table of factors, each product taken once, gives the
    /// coefficients along a ray to the bit, sparse and dense, low and high
    /// orders, for every size of table.
    #[test]
    fn shared_factors_change_no_coefficient() {
        let mut uniform = crate::math::xorshift(0x9e37_79b9_7f4a_7c15);
        let mut random = move || uniform() * 2.0 - 1.0;
        let mut tables = std::collections::BTreeSet::new();
        for (i, order) in [3, 4, 4, 6, 8, 11, 17, 24].into_iter().enumerate() {
            let count = (order + 1) * (order + 2) * (order + 3) / 6;
            // Every other polynomial dense, the others with a few terms.
            let dense = i % 2 == 0;
            let coefficients: Vec<f64> = (0..count)
                .map(|_| {
                    let c = random();
                    if dense || c.abs() > 0.8 {
                        c * 10.0
                    } else {
                        0.0
                    }
                })
                .collect();
            let Some(poly) = Poly::new(order as u32, &coefficients) else {
                continue;
            };
            tables.insert((order.min(9), poly.factors.len() <= 15));
            for _ in 0..50 {
                let p0 = DVec3::new(random(), random(), random()) * 3.0;
                let d = DVec3::new(random(), random(), random()).normalize();
                let bits = |c: Vec<f64>| c.into_iter().map(f64::to_bits).collect::<Vec<_>>();
                assert_eq!(
                    bits(ray_coefficients(&poly, p0, d)),
                    bits(ray_coefficients_in_full(&poly, p0, d)),
                    "order {order}"
                );
            }
        }
        // Both tables of order 4 and higher orders' are tried.
        assert!(
            tables.contains(&(4, true)) && tables.contains(&(4, false)),
            "{tables:?}"
        );
        assert!(tables.len() >= 5, "{tables:?}");
    }

    fn r_is_loose_but_finite(p: &Poly) -> bool {
        p.radius.is_some_and(|r| r >= 1.25 && r < 3.0)
    }
}
