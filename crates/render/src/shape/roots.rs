//! Real polynomial roots in an interval, for the quartic torus and the other
//! polynomial surfaces.
//!
//! The roots of a polynomial are separated by the roots of its derivative:
//! between two neighbouring critical points the polynomial is monotone, so it
//! has a root there exactly when it changes sign, and a bracketed Newton
//! iteration (falling back to bisection) finds it to full precision. Applied
//! recursively down to the quadratic this finds every simple real root in the
//! interval, never a spurious one, and needs no tolerance tuning — the
//! robustness POV-Ray gets from Sturm sequences, at a similar cost.

/// The highest degree handled (POV-Ray's `poly` goes up to order 35).
pub const MAX_DEGREE: usize = 35;

/// Evaluates `c[0] + c[1] x + ... + c[n] x^n`.
#[inline]
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// Writes the real roots of `c[0] + c[1] x + ... + c[n] x^n` that lie in
/// `[lo, hi]` into `out` in ascending order and returns how many there are.
/// Roots of even multiplicity (tangencies) may be missed: a ray grazing a
/// surface does not hit it. `c.len()` must not exceed `MAX_DEGREE + 1`,
/// nor `M + 1` (`out` holds as many roots as the degree).
pub fn roots_in<const M: usize>(c: &[f64], lo: f64, hi: f64, out: &mut [f64; M]) -> usize {
    assert!(c.len() <= M + 1, "degree {} above {M}", c.len() - 1);
    if let Ok(&c) = <&[f64; 3]>::try_from(c) {
        return quadratic_in(c, lo, hi, out);
    }
    if c.len() <= 9 {
        solve::<9>(c, lo, hi, out, true)
    } else {
        solve::<{ MAX_DEGREE + 1 }>(c, lo, hi, out, true)
    }
}

/// [`roots_in`] for `c[0] + c[1] x + c[2] x²` (quadrics, lathes' and
/// sors' quadratics), written out: the steps `solve` takes for three
/// coefficients (the zero leading terms dropped, Cauchy's bound, the
/// interval clamped to it, then the linear or the quadratic formula) in
/// the same order, so the roots are the same to the bit, without the
/// set-up for higher degrees. `out` holds at least two.
#[inline(always)]
pub fn quadratic_in(c: [f64; 3], lo: f64, hi: f64, out: &mut [f64]) -> usize {
    let [c0, c1, c2] = c;
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return 0;
    }
    // `solve`'s bound: 1 plus the largest |c_k / lead| (NaN ratios
    // skipped by `max`), the ratios taken from the lowest power up.
    // `lo.max(-bound)` and `hi.min(bound)`: neither is NaN here, nor is
    // the bound (at least 1) zero, so plain comparisons do.
    let clamp = |bound: f64| {
        (
            if lo < -bound { -bound } else { lo },
            if hi > bound { bound } else { hi },
        )
    };
    if c2 != 0.0 {
        let bound = 1.0 + 0.0f64.max((c0 / c2).abs()).max((c1 / c2).abs());
        let (lo, hi) = clamp(bound);
        if lo > hi {
            return 0;
        }
        quadratic(c2, c1, c0, lo, hi, out)
    } else if c1 != 0.0 {
        let bound = 1.0 + 0.0f64.max((c0 / c1).abs());
        let (lo, hi) = clamp(bound);
        if lo > hi {
            return 0;
        }
        let x = -c0 / c1;
        usize::from(push_if_in(out, 0, x, lo, hi))
    } else {
        0
    }
}

/// [`roots_in`]; `narrow` first drops the parts of the interval where the
/// polynomial keeps one sign (the roots of the derivatives, found by the
/// recursion, need no such pass: the monotone pieces are found either way).
/// The scratch tables hold `N` entries, at least `c.len()`: zeroing tables
/// sized for degree 35 at every level would cost the quartics more than
/// their roots.
fn solve<const N: usize>(c: &[f64], lo: f64, hi: f64, out: &mut [f64], narrow: bool) -> usize {
    let mut n = c.len();
    while n > 0 && c[n - 1] == 0.0 {
        n -= 1;
    }
    let c = &c[..n];
    if n < 2 || lo.is_nan() || hi.is_nan() || lo > hi {
        return 0;
    }
    // Cauchy's bound: no root has a magnitude above it, so an unbounded
    // interval can be made finite for bisection.
    let lead = c[n - 1];
    let mut bound = 1.0
        + c[..n - 1]
            .iter()
            .fold(0.0_f64, |m, &k| m.max((k / lead).abs()));
    if n > 3 && (lo < -bound || hi > bound) {
        // Fujiwara's bound, 2 max |c_k / c_n|^(1/(n-k)), is far tighter
        // when the coefficients are large; a tight interval saves the
        // Newton steps that crawl in from a far end.
        // The largest root is taken in the log domain: one log2 per
        // coefficient and one exp2 instead of a powf each.
        let deg = n - 1;
        let l = c[..deg]
            .iter()
            .enumerate()
            .fold(f64::NEG_INFINITY, |m, (k, &ck)| {
                let r = (ck / lead).abs() * if k == 0 { 0.5 } else { 1.0 };
                m.max(r.log2() / (deg - k) as f64)
            });
        let f = l.exp2();
        bound = bound.min(2.0 * f);
    }
    let (mut lo, mut hi) = (lo.max(-bound), hi.min(bound));
    if lo > hi {
        return 0;
    }
    if narrow && n > 3 {
        // Scratch sized to fit: zeroing degree-35 tables would cost the
        // quartics more than the test saves.
        let span = match n - 1 {
            3 => sign_changing_span::<N, 3>(c, lo, hi),
            4 => sign_changing_span::<N, 4>(c, lo, hi),
            5 => sign_changing_span::<N, 5>(c, lo, hi),
            6 => sign_changing_span::<N, 6>(c, lo, hi),
            7 => sign_changing_span::<N, 7>(c, lo, hi),
            8 => sign_changing_span::<N, 8>(c, lo, hi),
            _ => sign_changing_span::<N, 0>(c, lo, hi),
        };
        match span {
            Some((a, b)) => (lo, hi) = (a, b),
            None => return 0,
        }
    }
    match n {
        2 => {
            let x = -c[0] / c[1];
            usize::from(push_if_in(out, 0, x, lo, hi))
        }
        3 => quadratic(c[2], c[1], c[0], lo, hi, out),
        _ => {
            let mut d = [0.0; N];
            for i in 1..n {
                d[i - 1] = c[i] * i as f64;
            }
            let mut crit = [0.0; N];
            let m = solve::<N>(&d[..n - 1], lo, hi, &mut crit, false);
            let mut count = 0;
            let mut a = lo;
            let mut fa = eval(c, a);
            for &b in crit[..m].iter().chain(std::iter::once(&hi)) {
                let fb = eval(c, b);
                if fa == 0.0 {
                    if count == 0 || out[count - 1] != a {
                        out[count] = a;
                        count += 1;
                    }
                } else if fb != 0.0 && (fa < 0.0) != (fb < 0.0) {
                    out[count] = bracketed_newton(c, &d[..n - 1], a, b, fa, fb);
                    count += 1;
                }
                a = b;
                fa = fb;
            }
            if fa == 0.0 && (count == 0 || out[count - 1] != a) {
                out[count] = a;
                count += 1;
            }
            count
        }
    }
}

/// How many times [`sign_changing_span`] halves the interval.
const SPAN_DEPTH: u32 = 4;

/// The part of `[lo, hi]` where `c` (degree 3 or more) may have roots, or
/// `None` where it has none there. Over an interval a polynomial is a
/// weighted mean of its Bernstein coefficients, so where they all have one
/// sign it has that sign throughout; the interval is halved (de Casteljau)
/// down to `SPAN_DEPTH` levels, and the pieces that keep a sign are dropped.
/// Coefficients within a rounding margin of zero count as either sign, so
/// a piece is only dropped where that is certain: a ray that misses a
/// surface is told so here, cheaply, instead of by polishing every
/// critical point of every derivative.
///
/// `D`, where it is not 0, is the degree: the loops then have constant
/// lengths, unrolled, and the binomial coefficients are folded.
fn sign_changing_span<const N: usize, const D: usize>(
    c: &[f64],
    lo: f64,
    hi: f64,
) -> Option<(f64, f64)> {
    let n = degree::<D>(c.len() - 1);
    let w = hi - lo;
    if !w.is_finite() || w <= 0.0 {
        return Some((lo, hi));
    }
    // q(u) = c(lo + w u) on [0, 1]: a Taylor shift to lo, then a scale.
    let mut q = [0.0f64; N];
    q[..=n].copy_from_slice(c);
    for k in 0..n {
        for j in (k..n).rev() {
            q[j] += lo * q[j + 1];
        }
    }
    let mut wk = 1.0;
    for qk in &mut q[1..=n] {
        wk *= w;
        *qk *= wk;
    }
    // Every intermediate sum above and below is bounded by this.
    let scale = c
        .iter()
        .rev()
        .fold(0.0, |acc, &k| acc * (lo.abs() + w) + k.abs());
    let margin = 1e-10 * scale;
    if !margin.is_finite() {
        return Some((lo, hi));
    }
    // Bernstein coefficients: b_k = sum over i <= k of C(k, i) / C(n, i) q_i.
    let mut binom = 1.0;
    for (i, qi) in q[..=n].iter_mut().enumerate().skip(1) {
        binom = binom * (n + 1 - i) as f64 / i as f64;
        *qi /= binom;
    }
    // Exclusive ranges: inclusive ones keep these loops from unrolling.
    for j in 1..n + 1 {
        for i in (j..n + 1).rev() {
            q[i] += q[i - 1];
        }
    }
    hull::<N, D>(&q, n, margin, SPAN_DEPTH)
        .map(|(u0, u1)| (lo + w * u0, if u1 >= 1.0 { hi } else { lo + w * u1 }))
}

/// Whether Bernstein coefficients `b` prove one sign, beyond `margin`.
fn keeps_sign(b: &[f64], margin: f64) -> bool {
    b.iter().all(|&x| x > margin) || b.iter().all(|&x| x < -margin)
}

/// The degree: `D`, or where that is 0, `n`.
#[inline(always)]
fn degree<const D: usize>(n: usize) -> usize {
    if D > 0 {
        D
    } else {
        n
    }
}

/// de Casteljau at the midpoint: the coefficients of the left and the
/// right half of the interval of `b` (degree `n`, or `D` where that is not
/// 0). Each averaging row gives the left half its first entry; what is left
/// of the rows, worked in place, is the right half.
#[inline(always)]
fn halves<const N: usize, const D: usize>(b: &[f64; N], n: usize) -> ([f64; N], [f64; N]) {
    let n = degree::<D>(n);
    let mut left = *b;
    let mut right = *b;
    for (r, first) in (1..n + 1).zip(&mut left[1..n + 1]) {
        for i in 0..n - r + 1 {
            right[i] = 0.5 * (right[i] + right[i + 1]);
        }
        *first = right[0];
    }
    (left, right)
}

/// A piece of the interval: its Bernstein coefficients, its ends, and how
/// many more times it may be halved.
type Piece<const N: usize> = ([f64; N], f64, f64, u32);

/// The hull of the pieces of `[0, 1]` (Bernstein coefficients `b`, degree
/// `n`), halved `depth` times, where the polynomial may vanish: a piece is
/// kept where neither it nor a larger piece holding it proves one sign.
/// Only the outermost pieces bound the hull: the leftmost is sought from
/// the left, keeping the right halves passed on the way down to it, and the
/// rightmost then from the right among those, nearest the right end first
/// (where none holds one, the leftmost piece is the only one). The pieces
/// between are never split.
fn hull<const N: usize, const D: usize>(
    b: &[f64; N],
    n: usize,
    margin: f64,
    depth: u32,
) -> Option<(f64, f64)> {
    let n = degree::<D>(n);
    // Most rays that miss are told so here, before any scratch is set up.
    if keeps_sign(&b[..=n], margin) {
        return None;
    }
    let mut passed = [([0.0f64; N], 0.0f64, 0.0f64, 0u32); SPAN_DEPTH as usize];
    let mut count = 0;
    let first = leftmost::<N, D>((*b, 0.0, 1.0, depth), n, margin, &mut passed, &mut count)?;
    let last = passed[..count]
        .iter()
        .rev()
        .find_map(|piece| rightmost::<N, D>(piece, n, margin))
        .unwrap_or(first.1);
    Some((first.0, last))
}

/// The leftmost kept piece of `piece` (as [`hull`] keeps them); the right
/// halves it passed on the way down are appended to `passed`, the deepest
/// first.
fn leftmost<const N: usize, const D: usize>(
    piece: Piece<N>,
    n: usize,
    margin: f64,
    passed: &mut [Piece<N>],
    count: &mut usize,
) -> Option<(f64, f64)> {
    let n = degree::<D>(n);
    let (b, u0, u1, depth) = piece;
    if keeps_sign(&b[..=n], margin) {
        return None;
    }
    if depth == 0 {
        return Some((u0, u1));
    }
    let (left, right) = halves::<N, D>(&b, n);
    let mid = 0.5 * (u0 + u1);
    match leftmost::<N, D>((left, u0, mid, depth - 1), n, margin, passed, count) {
        Some(found) => {
            passed[*count] = (right, mid, u1, depth - 1);
            *count += 1;
            Some(found)
        }
        None => leftmost::<N, D>((right, mid, u1, depth - 1), n, margin, passed, count),
    }
}

/// The right end of the rightmost kept piece of `piece`.
fn rightmost<const N: usize, const D: usize>(
    piece: &Piece<N>,
    n: usize,
    margin: f64,
) -> Option<f64> {
    let n = degree::<D>(n);
    let (b, u0, u1, depth) = piece;
    if keeps_sign(&b[..=n], margin) {
        return None;
    }
    if *depth == 0 {
        return Some(*u1);
    }
    let (left, right) = halves::<N, D>(b, n);
    let mid = 0.5 * (u0 + u1);
    rightmost::<N, D>(&(right, mid, *u1, depth - 1), n, margin)
        .or_else(|| rightmost::<N, D>(&(left, *u0, mid, depth - 1), n, margin))
}

#[inline]
fn push_if_in(out: &mut [f64], i: usize, x: f64, lo: f64, hi: f64) -> bool {
    let ok = x >= lo && x <= hi;
    if ok {
        out[i] = x;
    }
    ok
}

/// The roots in `[lo, hi]` of `a x² + b x + c` (a ≠ 0), ascending, with
/// the cancellation-free form of the formula; `out` holds at least two.
#[inline]
pub fn quadratic(a: f64, b: f64, c: f64, lo: f64, hi: f64, out: &mut [f64]) -> usize {
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return 0;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (mut x0, mut x1) = (q / a, if q != 0.0 { c / q } else { q / a });
    if x0 > x1 {
        std::mem::swap(&mut x0, &mut x1);
    }
    let mut n = usize::from(push_if_in(out, 0, x0, lo, hi));
    if x1 != x0 && push_if_in(out, n, x1, lo, hi) {
        n += 1;
    }
    n
}

/// The root of a polynomial monotone on `[a, b]` with a sign change there:
/// Newton steps, replaced by bisection where they would leave the bracket or
/// do not at least halve the previous step (as Numerical Recipes' `rtsafe`
/// does), so a far start costs a few bisections instead of many short Newton
/// steps. `d` is the derivative of `c`, `fa` and `fb` the values at the
/// ends (of opposite signs); prism and text use this directly for their
/// cubics.
pub fn bracketed_newton(c: &[f64], d: &[f64], a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    // Quartics (blobs, tori, most polys) and cubics get the evaluations
    // unrolled, the loop over coefficients gone: the same products and sums.
    if let (Ok(c), Ok(d)) = (<&[f64; 5]>::try_from(c), <&[f64; 4]>::try_from(d)) {
        return newton_steps(|x| eval(c, x), |x| eval(d, x), a, b, fa, fb);
    }
    if let (Ok(c), Ok(d)) = (<&[f64; 4]>::try_from(c), <&[f64; 3]>::try_from(d)) {
        return newton_steps(|x| eval(c, x), |x| eval(d, x), a, b, fa, fb);
    }
    newton_steps(|x| eval(c, x), |x| eval(d, x), a, b, fa, fb)
}

/// [`bracketed_newton`]'s iteration, `value` the polynomial and `slope`
/// its derivative.
#[inline(always)]
fn newton_steps(
    value: impl Fn(f64) -> f64,
    slope: impl Fn(f64) -> f64,
    mut a: f64,
    mut b: f64,
    fa: f64,
    fb: f64,
) -> f64 {
    let a_negative = fa < 0.0;
    // Steps below this are rounding noise: a root near zero would otherwise
    // be polished to a relative precision the coefficients do not have.
    let tol = 1e-15 * a.abs().max(b.abs()).max(1e-300);
    // The secant through the ends starts closer than the midpoint (the
    // function is monotone here); near a flat end, where it may start far
    // off, the rtsafe test below turns the slow steps into bisections.
    let w = fa / (fa - fb);
    let mut x = if w > 0.0 && w < 1.0 {
        a + (b - a) * w
    } else {
        0.5 * (a + b)
    };
    let mut step_before = b - a;
    let mut step = step_before;
    for _ in 0..100 {
        let f = value(x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let df = slope(x);
        let newton = x - f / df;
        // A Newton step below the tolerance means x is the root; it must
        // be taken before the bracket test, since at the root `x` is one
        // end of the bracket and the step rounds onto it.
        if (newton - x).abs() <= tol || b - a <= tol {
            return newton.clamp(a, b);
        }
        let next = if newton > a && newton < b && (2.0 * f).abs() <= (step_before * df).abs() {
            newton
        } else {
            0.5 * (a + b)
        };
        step_before = step;
        step = (next - x).abs();
        if next == a || next == b {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roots(c: &[f64], lo: f64, hi: f64) -> Vec<f64> {
        let mut out = [0.0; MAX_DEGREE];
        let n = roots_in(c, lo, hi, &mut out);
        out[..n].to_vec()
    }

    fn from_roots(rs: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in rs {
            let mut next = vec![0.0; c.len() + 1];
            for (i, &k) in c.iter().enumerate() {
                next[i + 1] += k;
                next[i] -= r * k;
            }
            c = next;
        }
        c
    }

    #[test]
    fn quartic_with_close_roots() {
        let want = [-3.0, 0.999, 1.001, 7.5];
        let got = roots(&from_roots(&want), -10.0, 10.0);
        assert_eq!(got.len(), 4);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-9, "{g} vs {w}");
        }
    }

    #[test]
    fn interval_restricts_roots() {
        let c = from_roots(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(roots(&c, 1.5, 3.5).len(), 2);
        assert!(roots(&c, 4.5, 9.0).is_empty());
    }

    #[test]
    fn no_real_roots_and_degenerate_leading_terms() {
        // x^4 + 1
        assert!(roots(&[1.0, 0.0, 0.0, 0.0, 1.0], -5.0, 5.0).is_empty());
        // (x - 2) with zero higher coefficients.
        assert_eq!(
            roots(&[-2.0, 1.0, 0.0, 0.0], f64::NEG_INFINITY, f64::INFINITY),
            vec![2.0]
        );
        // Constant: no roots.
        assert!(roots(&[3.0], -1.0, 1.0).is_empty());
    }

    #[test]
    fn high_degree_roots() {
        let want = [-2.5, -1.0, -0.5, 0.25, 1.0, 1.75, 3.0];
        let got = roots(&from_roots(&want), f64::NEG_INFINITY, f64::INFINITY);
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-9);
        }
    }

    /// A double root is a tangency: it may be reported (once, at the
    /// root) or missed, but the simple roots beside it are always found
    /// and nothing spurious appears.
    #[test]
    fn double_roots_are_tangencies() {
        for (double, simple) in [(1.0, [-2.0, 3.0]), (0.0, [-0.5, 0.25]), (2.5, [2.4, 2.6])] {
            let c = from_roots(&[double, double, simple[0], simple[1]]);
            let got = roots(&c, -10.0, 10.0);
            for w in simple {
                assert!(got.iter().any(|g| (g - w).abs() < 1e-9), "{w} in {got:?}");
            }
            assert!(got.len() <= 3, "{got:?}");
            for g in &got {
                assert!(
                    simple.iter().any(|w| (g - w).abs() < 1e-9) || (g - double).abs() < 1e-6,
                    "spurious {g} in {got:?}"
                );
            }
            assert!(got.windows(2).all(|w| w[0] < w[1]), "{got:?}");
        }
    }

    /// Roots exactly at the ends of the interval are reported, once.
    #[test]
    fn roots_at_the_interval_ends() {
        let c = from_roots(&[1.0, 2.0, 3.0, 4.0]);
        let got = roots(&c, 1.0, 4.0);
        assert_eq!(got.len(), 4, "{got:?}");
        assert_eq!((got[0], got[3]), (1.0, 4.0));
        for (g, w) in got.iter().zip([1.0, 2.0, 3.0, 4.0]) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
        assert_eq!(roots(&c, 2.0, 3.0), vec![2.0, 3.0]);
        // A cubic and a quadratic take other paths.
        assert_eq!(roots(&from_roots(&[-1.0, 0.5, 2.0]), -1.0, 2.0).len(), 3);
        assert_eq!(roots(&from_roots(&[-1.0, 2.0]), -1.0, 2.0), vec![-1.0, 2.0]);
    }

    /// A quartic whose roots crowd one end: the secant start lies far from
    /// the root, and bisection must still take over.
    #[test]
    fn roots_near_a_flat_end() {
        let want = [1e-7, 2e-7, 5.0, 9.0];
        let got = roots(&from_roots(&want), -1.0, 10.0);
        assert_eq!(got.len(), 4, "{got:?}");
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12 * w.max(1.0) + 1e-15, "{g} vs {w}");
        }
    }

    /// The written-out quadratic gives `solve`'s roots to the bit, for
    /// leading terms that vanish, ratios tiny and huge, values not finite
    /// and intervals of every kind.
    #[test]
    fn quadratic_in_is_solve_to_the_bit() {
        let mut rng = crate::math::Lcg(23);
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut pick = |i: usize| -> f64 {
            match i % 4 {
                0 => special[(rng.range(0.0, special.len() as f64) as usize).min(8)],
                1 => rng.range(-3.0, 3.0) * 10f64.powi(rng.range(-8.0, 8.0) as i32),
                _ => rng.range(-3.0, 3.0),
            }
        };
        for i in 0..200_000 {
            let c = [pick(i), pick(i / 4), pick(i / 16)];
            let (a, b) = (pick(i / 64), pick(i / 256));
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            let (lo, hi) = if i % 7 == 0 { (hi, lo) } else { (lo, hi) };
            let (mut want, mut got) = ([0.0; 9], [0.0; 2]);
            let n = solve::<9>(&c, lo, hi, &mut want, true);
            let m = quadratic_in(c, lo, hi, &mut got);
            let bits = |r: &[f64]| r.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&want[..n]), bits(&got[..m]), "{c:?} in [{lo}, {hi}]");
        }
    }

    /// Every kept piece, split as far as `depth` allows, each half by the
    /// averaging rows written out: the whole search that `hull`'s outermost
    /// pieces must bound.
    fn kept_pieces(
        b: &[f64],
        u0: f64,
        u1: f64,
        margin: f64,
        depth: u32,
        out: &mut Vec<(f64, f64)>,
    ) {
        if keeps_sign(b, margin) {
            return;
        }
        if depth == 0 {
            out.push((u0, u1));
            return;
        }
        let n = b.len() - 1;
        let mut row = b.to_vec();
        let (mut left, mut right) = (vec![b[0]], vec![b[n]]);
        for r in 1..=n {
            for i in 0..=n - r {
                row[i] = 0.5 * (row[i] + row[i + 1]);
            }
            left.push(row[0]);
            right.insert(0, row[n - r]);
        }
        let mid = 0.5 * (u0 + u1);
        kept_pieces(&left, u0, mid, margin, depth - 1, out);
        kept_pieces(&right, mid, u1, margin, depth - 1, out);
    }

    /// The hull of the kept pieces is found from its two ends: the same
    /// ends, to the bit, as splitting every piece, for random Bernstein
    /// coefficients: of polynomials with roots in and around [0, 1], the
    /// same lifted towards one sign, and near a line crossing zero once.
    #[test]
    fn hull_is_bounded_by_the_outermost_pieces() {
        let mut rng = crate::math::Lcg(17);
        let mut kinds = [0; 3];
        for i in 0..4000 {
            let deg = 3 + i % 6;
            let rs: Vec<f64> = (0..deg).map(|_| rng.range(-0.5, 1.5)).collect();
            let mut b = from_roots(&rs);
            for x in &mut b {
                *x += rng.range(-0.05, 0.05);
            }
            // Every third one lifted, most of the way to one sign or past
            // it: the misses, found at the top or by splitting.
            if i % 3 == 0 {
                let top = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let lift = top * rng.range(0.2, 1.2);
                b.iter_mut().for_each(|x| *x += lift);
            }
            // Every third one near u - t, which crosses zero once: a
            // single piece, or two where t lies near an edge.
            if i % 3 == 1 {
                let t = rng.range(0.0, 1.0);
                for (k, x) in b.iter_mut().enumerate() {
                    *x = k as f64 / deg as f64 - t + rng.range(-0.01, 0.01);
                }
            }
            let margin = if i % 4 == 0 { 0.0 } else { 1e-3 };
            let mut pieces = Vec::new();
            kept_pieces(&b, 0.0, 1.0, margin, SPAN_DEPTH, &mut pieces);
            let want = pieces
                .first()
                .map(|&(u0, _)| (u0, pieces.last().unwrap().1));
            let mut table = [0.0; MAX_DEGREE + 1];
            table[..b.len()].copy_from_slice(&b);
            let got = hull::<{ MAX_DEGREE + 1 }, 0>(&table, deg, margin, SPAN_DEPTH);
            let fixed = match deg {
                4 => hull::<{ MAX_DEGREE + 1 }, 4>(&table, deg, margin, SPAN_DEPTH),
                7 => hull::<{ MAX_DEGREE + 1 }, 7>(&table, deg, margin, SPAN_DEPTH),
                _ => got,
            };
            assert_eq!(fixed, got);
            assert_eq!(got, want, "{b:?}");
            kinds[pieces.len().min(2)] += 1;
        }
        // None, one and several pieces all occur.
        assert!(kinds.iter().all(|&k| k > 100), "{kinds:?}");
    }

    /// Dropping the pieces where the polynomial keeps its sign loses no
    /// root: random polynomials of degree 3 to 9, with and without.
    #[test]
    fn narrowing_keeps_every_root() {
        let mut rng = crate::math::Lcg(5);
        for i in 0..3000 {
            let deg = 3 + i % 7;
            let c: Vec<f64> = if i % 2 == 0 {
                (0..=deg).map(|_| rng.range(-3.0, 3.0)).collect()
            } else {
                let rs: Vec<f64> = (0..deg).map(|_| rng.range(-4.0, 4.0)).collect();
                from_roots(&rs)
            };
            let (lo, hi) = if i % 3 == 0 {
                (f64::NEG_INFINITY, f64::INFINITY)
            } else {
                let a = rng.range(-5.0, 5.0);
                (a, a + rng.range(0.0, 6.0))
            };
            let (mut with, mut without) = ([0.0; MAX_DEGREE], [0.0; MAX_DEGREE]);
            let n = solve::<{ MAX_DEGREE + 1 }>(&c, lo, hi, &mut with, true);
            let m = solve::<{ MAX_DEGREE + 1 }>(&c, lo, hi, &mut without, false);
            assert_eq!(
                n,
                m,
                "{c:?} in [{lo}, {hi}]: {:?} vs {:?}",
                &with[..n],
                &without[..m]
            );
            for (a, b) in with[..n].iter().zip(&without[..m]) {
                assert!((a - b).abs() < 1e-9 * a.abs().max(1.0), "{a} vs {b}");
            }
        }
    }
}
