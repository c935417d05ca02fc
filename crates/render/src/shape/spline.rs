//! The 2-D curves of `lathe` and `prism` as polynomial segments, and the
//! even-odd point-in-region test the prism (and `text`) use, banded in y
//! so it looks only at the segments near the point.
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

use super::roots::{self, bracketed_newton};
use glam::DVec2;
use scene::SplineKind;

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

    /// The quadratic Bézier curve from p0 to p2 with control point p1, kept
    /// of degree 2 so its roots come in closed form.
    pub fn quadratic_bezier(p0: DVec2, p1: DVec2, p2: DVec2) -> Segment {
        let c1 = (p1 - p0) * 2.0;
        let c2 = p0 - p1 * 2.0 + p2;
        Segment {
            x: [p0.x, c1.x, c2.x, 0.0],
            y: [p0.y, c1.y, c2.y, 0.0],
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
            let d = [c[1], 2.0 * c[2], 3.0 * c[3], 0.0];
            let mut r = [0.0; 3];
            let n = roots01(&d, &mut r);
            for &s in &r[..n] {
                let p = self.at(s);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// The parameters in [0, 1) where y(s) = y0.
    pub fn solve_y(&self, y0: f64, out: &mut [f64; 3]) -> usize {
        let c = [self.y[0] - y0, self.y[1], self.y[2], self.y[3]];
        let n = roots01(&c, out);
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

/// The real roots in [0, 1] of `c[0] + c[1] s + c[2] s² + c[3] s³`, in
/// ascending order: the same roots as `roots::roots_in(c, 0, 1)` (critical
/// points bracket the cubic's monotone pieces, bracketed Newton in each),
/// without its general-degree scratch arrays. Trailing zero coefficients
/// lower the degree.
pub fn roots01(c: &[f64; 4], out: &mut [f64; 3]) -> usize {
    let mut n = 4;
    while n > 0 && c[n - 1] == 0.0 {
        n -= 1;
    }
    match n {
        0 | 1 => 0,
        2 => {
            let x = -c[0] / c[1];
            out[0] = x;
            usize::from((0.0..=1.0).contains(&x))
        }
        3 => roots::quadratic(c[2], c[1], c[0], 0.0, 1.0, out),
        _ => {
            let d = [c[1], 2.0 * c[2], 3.0 * c[3]];
            let mut crit = [0.0; 3];
            let m = roots::quadratic(d[2], d[1], d[0], 0.0, 1.0, &mut crit);
            let mut count = 0;
            let mut a = 0.0;
            let mut fa = c[0];
            for &b in crit[..m].iter().chain(std::iter::once(&1.0)) {
                let fb = poly4(c, b);
                if fa == 0.0 {
                    if count == 0 || out[count - 1] != a {
                        out[count] = a;
                        count += 1;
                    }
                } else if fb != 0.0 && (fa < 0.0) != (fb < 0.0) {
                    out[count] = bracketed_newton(c, &d, a, b, fa, fb);
                    count += 1;
                }
                a = b;
                fa = fb;
            }
            if fa == 0.0 && (count == 0 || out[count - 1] != a) && count < 3 {
                out[count] = a;
                count += 1;
            }
            count
        }
    }
}

/// Closed curves made of segments, with horizontal bands over them so a
/// point-in-region test (and a query for the segments near a box) only
/// looks at the segments whose y-range meets the band it falls in.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub segments: Vec<Segment>,
    /// Per segment, its box (padded a little for rounding).
    pub boxes: Vec<(DVec2, DVec2)>,
    /// Box around all segments.
    pub lo: DVec2,
    pub hi: DVec2,
    /// Band of y: `((y - lo.y) * band_scale)` rounded down.
    band_scale: f64,
    bands: usize,
    /// `members[band_start[b]..band_start[b + 1]]`: the segments of band b.
    band_start: Vec<u32>,
    members: Vec<u32>,
    /// Per segment, the first band it is in.
    first_band: Vec<u32>,
}

impl Region {
    pub fn new(segments: Vec<Segment>) -> Region {
        let boxes: Vec<_> = segments
            .iter()
            .map(|s| {
                let (lo, hi) = s.bounds();
                let pad = 1e-9 * (1.0 + lo.abs().max(hi.abs()).max_element());
                (lo - pad, hi + pad)
            })
            .collect();
        let lo = boxes.iter().fold(DVec2::INFINITY, |m, b| m.min(b.0));
        let hi = boxes.iter().fold(DVec2::NEG_INFINITY, |m, b| m.max(b.1));
        let bands = (segments.len() / 2).clamp(1, 512);
        let height = hi.y - lo.y;
        let band_scale = if height > 0.0 && height.is_finite() {
            bands as f64 / height
        } else {
            0.0
        };
        let mut region = Region {
            segments,
            boxes,
            lo,
            hi,
            band_scale,
            bands,
            band_start: Vec::new(),
            members: Vec::new(),
            first_band: Vec::new(),
        };
        let ranges: Vec<_> = region
            .boxes
            .iter()
            .map(|b| (region.band(b.0.y), region.band(b.1.y)))
            .collect();
        let mut count = vec![0u32; bands + 1];
        for &(b0, b1) in &ranges {
            for c in &mut count[b0..=b1] {
                *c += 1;
            }
        }
        let mut start = 0;
        region.band_start = std::iter::once(0)
            .chain(count[..bands].iter().map(|&c| {
                start += c;
                start
            }))
            .collect();
        let mut fill = region.band_start.clone();
        region.members = vec![0; start as usize];
        for (i, &(b0, b1)) in ranges.iter().enumerate() {
            for f in &mut fill[b0..=b1] {
                region.members[*f as usize] = i as u32;
                *f += 1;
            }
        }
        region.first_band = ranges.iter().map(|r| r.0 as u32).collect();
        region
    }

    fn band(&self, y: f64) -> usize {
        let b = ((y - self.lo.y) * self.band_scale).floor();
        if b > 0.0 {
            (b as usize).min(self.bands - 1)
        } else {
            0
        }
    }

    fn band_members(&self, b: usize) -> &[u32] {
        &self.members[self.band_start[b] as usize..self.band_start[b + 1] as usize]
    }

    /// Whether a point is inside the region by the even-odd rule: the
    /// crossings of a ray from it towards +x.
    pub fn inside(&self, q: DVec2) -> bool {
        if !(q.y >= self.lo.y && q.y <= self.hi.y && q.x <= self.hi.x) {
            return false;
        }
        let mut roots = [0.0; 3];
        let mut crossings = 0;
        for &i in self.band_members(self.band(q.y)) {
            let (lo, hi) = self.boxes[i as usize];
            // A crossing lies within the box, so right of q only if the box
            // reaches right of q.
            if q.y < lo.y || q.y > hi.y || q.x > hi.x {
                continue;
            }
            let seg = &self.segments[i as usize];
            let n = seg.solve_y(q.y, &mut roots);
            crossings += roots[..n].iter().filter(|&&s| seg.at(s).x > q.x).count();
        }
        crossings % 2 == 1
    }

    /// Calls `f` once for each segment whose box meets the box `[lo, hi]`.
    #[inline]
    pub fn for_each_near(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(usize)) {
        if hi.x < self.lo.x || lo.x > self.hi.x || hi.y < self.lo.y || lo.y > self.hi.y {
            return;
        }
        let (b0, b1) = (self.band(lo.y), self.band(hi.y));
        for b in b0..=b1 {
            for &i in self.band_members(b) {
                let i = i as usize;
                // A segment in several of the bands is visited in the first.
                if (self.first_band[i] as usize).max(b0) != b {
                    continue;
                }
                let (blo, bhi) = self.boxes[i];
                if hi.x < blo.x || lo.x > bhi.x || hi.y < blo.y || lo.y > bhi.y {
                    continue;
                }
                f(i);
            }
        }
    }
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
        assert!(Region::new(segs.clone()).inside(v(0.5, 4.0)));
        assert!(!Region::new(segs.clone()).inside(v(3.0, 4.0)));
        assert!(!Region::new(segs.clone()).inside(v(7.0, 4.0)));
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
        assert!(Region::new(segs.clone()).inside(v(0.5, 4.0)));
        assert!(!Region::new(segs.clone()).inside(v(3.0, 4.0)));
    }
}
