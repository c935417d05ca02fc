//! The 2-D curves of `lathe` and `prism` as polynomial segments, and the
//! even-odd point-in-region test the prism (and `text`) use.
//!
//! Each segment is a polynomial of degree 1 to 3 in s ∈ [0, 1]. How the
//! point list becomes segments (POV-Ray's rules):
//!
//! - `linear_spline`: each point to the next;
//! - `quadratic_spline`: P[i] to P[i+1], the tangent at P[i] being
//!   (P[i+1] - P[i-1]) / 2 (the first point only steers; measured with
//!   `povray`);
//! - `cubic_spline`: P[i] to P[i+1] as a Catmull-Rom curve, P[i-1] and P[i+2]
//!   giving the tangents (the first and last points only steer);
//! - `bezier_spline`: every four points are one cubic Bézier segment.

use glam::DVec2;
use scene::SplineKind;

use super::roots::{roots_in, MAX_DEGREE};

/// One curve segment: `x(s) = x[0] + x[1] s + x[2] s² + x[3] s³`, same for y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub x: [f64; 4],
    pub y: [f64; 4],
}

fn poly4(c: &[f64; 4], s: f64) -> f64 {
    ((c[3] * s + c[2]) * s + c[1]) * s + c[0]
}

fn dpoly4(c: &[f64; 4], s: f64) -> f64 {
    (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1]
}

impl Segment {
    pub fn linear(a: DVec2, b: DVec2) -> Segment {
        Segment {
            x: [a.x, b.x - a.x, 0.0, 0.0],
            y: [a.y, b.y - a.y, 0.0, 0.0],
        }
    }

    /// From P[i] to P[i+1] with the tangent (P[i+1] - P[i-1]) / 2 at P[i].
    pub fn quadratic(prev: DVec2, a: DVec2, b: DVec2) -> Segment {
        let t = (b - prev) * 0.5;
        let q = b - a - t;
        Segment {
            x: [a.x, t.x, q.x, 0.0],
            y: [a.y, t.y, q.y, 0.0],
        }
    }

    /// Catmull-Rom from p1 to p2.
    pub fn cubic(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2) -> Segment {
        let c1 = (p2 - p0) * 0.5;
        let c2 = p0 - p1 * 2.5 + p2 * 2.0 - p3 * 0.5;
        let c3 = (p1 - p2) * 1.5 + (p3 - p0) * 0.5;
        Segment {
            x: [p1.x, c1.x, c2.x, c3.x],
            y: [p1.y, c1.y, c2.y, c3.y],
        }
    }

    pub fn bezier(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2) -> Segment {
        let c1 = (p1 - p0) * 3.0;
        let c2 = (p0 - p1 * 2.0 + p2) * 3.0;
        let c3 = p3 - p0 + (p1 - p2) * 3.0;
        Segment {
            x: [p0.x, c1.x, c2.x, c3.x],
            y: [p0.y, c1.y, c2.y, c3.y],
        }
    }

    pub fn at(&self, s: f64) -> DVec2 {
        DVec2::new(poly4(&self.x, s), poly4(&self.y, s))
    }

    pub fn tangent(&self, s: f64) -> DVec2 {
        DVec2::new(dpoly4(&self.x, s), dpoly4(&self.y, s))
    }

    /// The coefficients' degree (1 to 3).
    pub fn degree(&self) -> usize {
        if self.x[3] != 0.0 || self.y[3] != 0.0 {
            3
        } else if self.x[2] != 0.0 || self.y[2] != 0.0 {
            2
        } else {
            1
        }
    }

    /// A box around the segment (its control polygon's, generous for the
    /// monomial form: the curve's extremes are sampled and padded).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        let mut lo = self.at(0.0).min(self.at(1.0));
        let mut hi = self.at(0.0).max(self.at(1.0));
        // Extremes of each coordinate lie where its derivative vanishes.
        for c in [&self.x, &self.y] {
            let d = [c[1], 2.0 * c[2], 3.0 * c[3]];
            let mut r = [0.0; MAX_DEGREE];
            let n = roots_in(&d, 0.0, 1.0, &mut r);
            for &s in &r[..n] {
                let p = self.at(s);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// The parameters in [0, 1) where y(s) = y0.
    pub fn solve_y(&self, y0: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
        let c = [self.y[0] - y0, self.y[1], self.y[2], self.y[3]];
        let n = roots_in(&c[..=self.degree()], 0.0, 1.0, out);
        // Half-open, so a shared end point counts for one segment only.
        let mut k = 0;
        for i in 0..n {
            if out[i] < 1.0 {
                out[k] = out[i];
                k += 1;
            }
        }
        k
    }
}

/// The segments of a lathe curve (one open polyline of pieces).
pub fn lathe_segments(kind: SplineKind, p: &[DVec2]) -> Vec<Segment> {
    match kind {
        SplineKind::Linear => p.windows(2).map(|w| Segment::linear(w[0], w[1])).collect(),
        SplineKind::Quadratic => p
            .windows(3)
            .map(|w| Segment::quadratic(w[0], w[1], w[2]))
            .collect(),
        SplineKind::Cubic => p
            .windows(4)
            .map(|w| Segment::cubic(w[0], w[1], w[2], w[3]))
            .collect(),
        SplineKind::Bezier => p
            .chunks_exact(4)
            .map(|w| Segment::bezier(w[0], w[1], w[2], w[3]))
            .collect(),
    }
}

/// The segments of a prism's closed sub-curves. A sub-curve ends where its
/// first (on-curve) point comes again; linear ones are closed
/// automatically if the last is left open.
pub fn prism_segments(kind: SplineKind, p: &[DVec2]) -> Vec<Segment> {
    let mut out = Vec::new();
    match kind {
        SplineKind::Linear => {
            let mut start = 0;
            let mut i = 0;
            while i + 1 < p.len() {
                out.push(Segment::linear(p[i], p[i + 1]));
                i += 1;
                if p[i] == p[start] {
                    start = i + 1;
                    i += 1;
                }
            }
            if start < p.len() && p[p.len() - 1] != p[start] {
                out.push(Segment::linear(p[p.len() - 1], p[start]));
            }
        }
        SplineKind::Quadratic | SplineKind::Cubic => {
            let cubic = kind == SplineKind::Cubic;
            // [control, first, ..., first again, (end control)]
            let mut c = 0;
            while c + 2 < p.len() {
                let first = c + 1;
                let mut i = first;
                loop {
                    if i + 1 >= p.len() {
                        return out;
                    }
                    if cubic {
                        if i + 2 >= p.len() {
                            return out;
                        }
                        out.push(Segment::cubic(p[i - 1], p[i], p[i + 1], p[i + 2]));
                    } else {
                        out.push(Segment::quadratic(p[i - 1], p[i], p[i + 1]));
                    }
                    i += 1;
                    if p[i] == p[first] {
                        break;
                    }
                }
                c = i + usize::from(cubic) + 1;
            }
        }
        SplineKind::Bezier => {
            out = lathe_segments(kind, p);
        }
    }
    out
}

/// Whether a point is inside the region bounded by the closed segments,
/// by the even-odd rule: the crossings of a ray from it towards +x.
pub fn inside_region(segments: &[Segment], q: DVec2) -> bool {
    let mut roots = [0.0; MAX_DEGREE];
    let mut crossings = 0;
    for seg in segments {
        let (lo, hi) = (
            seg.y[0].min(seg.y[0] + seg.y[1] + seg.y[2] + seg.y[3]),
            seg.y[0].max(seg.y[0] + seg.y[1] + seg.y[2] + seg.y[3]),
        );
        if seg.degree() == 1 && (q.y < lo || q.y > hi) {
            continue;
        }
        let n = seg.solve_y(q.y, &mut roots);
        crossings += roots[..n].iter().filter(|&&s| seg.at(s).x > q.x).count();
    }
    crossings % 2 == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn catmull_rom_passes_through_its_inner_points() {
        let s = Segment::cubic(v(0.0, 0.0), v(1.0, 1.0), v(2.0, 0.5), v(3.0, 3.0));
        assert!(s.at(0.0).abs_diff_eq(v(1.0, 1.0), 1e-12));
        assert!(s.at(1.0).abs_diff_eq(v(2.0, 0.5), 1e-12));
        assert!(s.tangent(0.0).abs_diff_eq(v(1.0, 0.25), 1e-12));
    }

    #[test]
    fn bezier_ends_at_its_end_points() {
        let s = Segment::bezier(v(0.0, 0.0), v(1.0, 2.0), v(2.0, 2.0), v(3.0, 0.0));
        assert!(s.at(1.0).abs_diff_eq(v(3.0, 0.0), 1e-12));
        assert!(s.tangent(0.0).abs_diff_eq(v(3.0, 6.0), 1e-12));
    }

    #[test]
    fn linear_prism_sub_curves_close_and_nest() {
        // The manual's frame: an outer and an inner rectangle.
        let pts = [
            v(0.0, 0.0),
            v(6.0, 0.0),
            v(6.0, 8.0),
            v(0.0, 8.0),
            v(0.0, 0.0),
            v(1.0, 1.0),
            v(5.0, 1.0),
            v(5.0, 7.0),
            v(1.0, 7.0),
        ];
        let segs = prism_segments(SplineKind::Linear, &pts);
        assert_eq!(segs.len(), 8);
        assert!(inside_region(&segs, v(0.5, 4.0)));
        assert!(!inside_region(&segs, v(3.0, 4.0)));
        assert!(!inside_region(&segs, v(7.0, 4.0)));
    }

    #[test]
    fn quadratic_and_cubic_prisms_follow_the_manual() {
        let q = [
            v(1.0, -1.0),
            v(0.0, 0.0),
            v(6.0, 0.0),
            v(6.0, 8.0),
            v(0.0, 8.0),
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(1.0, 1.0),
            v(5.0, 1.0),
            v(5.0, 7.0),
            v(1.0, 7.0),
            v(1.0, 1.0),
        ];
        assert_eq!(prism_segments(SplineKind::Quadratic, &q).len(), 8);
        let c = [
            v(1.0, -1.0),
            v(0.0, 0.0),
            v(6.0, 0.0),
            v(6.0, 8.0),
            v(0.0, 8.0),
            v(0.0, 0.0),
            v(-1.0, 1.0),
            v(2.0, 0.0),
            v(1.0, 1.0),
            v(5.0, 1.0),
            v(5.0, 7.0),
            v(1.0, 7.0),
            v(1.0, 1.0),
            v(0.0, 2.0),
        ];
        let segs = prism_segments(SplineKind::Cubic, &c);
        assert_eq!(segs.len(), 8);
        assert!(inside_region(&segs, v(0.5, 4.0)));
        assert!(!inside_region(&segs, v(3.0, 4.0)));
    }
}
