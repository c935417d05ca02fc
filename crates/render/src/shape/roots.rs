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
/// surface does not hit it. `c.len()` must not exceed `MAX_DEGREE + 1`.
pub fn roots_in(c: &[f64], lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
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
    let (lo, hi) = (lo.max(-bound), hi.min(bound));
    if lo > hi {
        return 0;
    }
    match n {
        2 => {
            let x = -c[0] / c[1];
            usize::from(push_if_in(out, 0, x, lo, hi))
        }
        3 => quadratic(c[2], c[1], c[0], lo, hi, out),
        _ => {
            let mut d = [0.0; MAX_DEGREE];
            for i in 1..n {
                d[i - 1] = c[i] * i as f64;
            }
            let mut crit = [0.0; MAX_DEGREE];
            let m = roots_in(&d[..n - 1], lo, hi, &mut crit);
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
                    out[count] = bracketed_newton(c, &d[..n - 1], a, b, fa);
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

fn push_if_in(out: &mut [f64; MAX_DEGREE], i: usize, x: f64, lo: f64, hi: f64) -> bool {
    let ok = x >= lo && x <= hi;
    if ok {
        out[i] = x;
    }
    ok
}

/// `a x² + b x + c` with the cancellation-free form of the formula.
fn quadratic(a: f64, b: f64, c: f64, lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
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
/// steps. `d` is the derivative of `c`; prism and text (`spline::roots01`)
/// use it for their cubics.
pub fn bracketed_newton(c: &[f64], d: &[f64], mut a: f64, mut b: f64, fa: f64) -> f64 {
    let a_negative = fa < 0.0;
    // Steps below this are rounding noise: a root near zero would otherwise
    // be polished to a relative precision the coefficients do not have.
    let tol = 1e-15 * a.abs().max(b.abs()).max(1e-300);
    let mut x = 0.5 * (a + b);
    let mut step_before = b - a;
    let mut step = step_before;
    for _ in 0..100 {
        let f = eval(c, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let df = eval(d, x);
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
}
