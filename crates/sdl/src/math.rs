//! The transcendental functions the parser itself calls (rotations,
//! camera angles, sRGB colours), from the `libm` crate rather than the C
//! library.
//!
//! Two reasons. The C library's `sincos`, `tan` and `pow` read tables of
//! several pages each; in a short parse each of those pages is a page
//! fault of its own (about 2.5 us apiece on the machines we measure on:
//! five of the twenty faults of `textures/patterns/fractals3.pov`'s
//! parse came from one `rotate`). `libm`'s routines are polynomials with
//! small tables linked into the binary beside the parser. And they are
//! the same code on every platform, so a scene's transforms do not depend
//! on the C library's version.
//!
//! Functions a scene calls by name (`sin`, `pow` ...) are evaluated by
//! `scene::function`, whose code the renderer shares; they are not here.

/// `(sin a, cos a)`, `a` in radians.
#[inline]
pub fn sin_cos(a: f64) -> (f64, f64) {
    libm::sincos(a)
}

#[inline]
pub fn tan(a: f64) -> f64 {
    libm::tan(a)
}

#[inline]
pub fn atan(a: f64) -> f64 {
    libm::atan(a)
}

/// `atan2(y, x)`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within two units in the last place of the standard library's value.
    fn close(got: f64, want: f64) -> bool {
        (got - want).abs() <= 2.0 * f64::EPSILON * want.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn agrees_with_the_standard_library() {
        for i in -720..=720 {
            let a = f64::from(i) * 0.5f64.to_radians() + 1e-3 * f64::from(i % 7);
            let (s, c) = sin_cos(a);
            assert!(close(s, a.sin()), "sin {a}");
            assert!(close(c, a.cos()), "cos {a}");
            assert!(close(tan(a), a.tan()), "tan {a}");
            assert!(close(atan(a), a.atan()), "atan {a}");
            assert!(close(atan2(s, c + 0.5), s.atan2(c + 0.5)), "atan2 {a}");
        }
        for i in 0..=200 {
            let x = f64::from(i) / 200.0;
            assert!(close(pow(x, 2.4), x.powf(2.4)), "pow {x}");
            assert!(close(pow(x, 1.0 / 2.2), x.powf(1.0 / 2.2)), "pow {x}");
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(pow(0.0, 2.4), 0.0);
        assert_eq!(pow(1.0, 1.0 / 2.2), 1.0);
    }
}
