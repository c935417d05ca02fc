//! The Penrose tilings of the `tiling` pattern: 26 (kites and darts) and
//! 27 (thick and thin rhombs), as POV-Ray 3.7 lays them out (measured,
//! docs/noise.md "Penrose tilings").
//!
//! Both are the tilings with five-fold symmetry about the origin, built by
//! deflating Robinson triangles (half tiles, golden triangles of apex 36°
//! or 108°) from a ring of ten triangles around the origin. A point is
//! located by walking down that hierarchy: start from a ring big enough to
//! hold it, and at each level keep the one child triangle that holds it.
//! That is O(log |p|) levels of two or three triangle tests, in f64, with
//! no allocation. Each thread keeps its last walk per tiling, and a close
//! point starts below the levels whose tests must come out the same for
//! it (`Walk`). The ring is deflated a number of times fixed modulo 4 (the
//! central patch repeats with period 4 in the level count), so every ring
//! size gives the same tiling.
//!
//! The value is `(t + b) / 2` with `t` 0 for kites and thick rhombs and 1
//! for darts and thin rhombs, and the bevel `b = max(0, 1 − d/w)`, `d` the
//! distance to the nearest of the half tile's two outer edges (its third
//! edge is the tile's mirror axis, which does not bevel).

use glam::DVec2;

const PHI: f64 = 1.618_033_988_749_895;
const INV_PHI: f64 = PHI - 1.0;

/// Unit vectors at 0°, 36°, ..., 324°.
pub(super) const UNIT_36: [[f64; 2]; 10] = {
    const C36: f64 = 0.809_016_994_374_947_5;
    const S36: f64 = 0.587_785_252_292_473_1;
    const C72: f64 = 0.309_016_994_374_947_45;
    const S72: f64 = 0.951_056_516_295_153_5;
    [
        [1.0, 0.0],
        [C36, S36],
        [C72, S72],
        [-C72, S72],
        [-C36, S36],
        [-1.0, 0.0],
        [-C36, -S36],
        [-C72, -S72],
        [C72, -S72],
        [C36, -S36],
    ]
};

/// A Robinson triangle, acute (apex 36°, legs φ times its base) or obtuse
/// (apex 108°, base φ times its legs). The roles of its corners depend on
/// the tiling: see `Kind`.
#[derive(Clone, Copy)]
struct Half {
    obtuse: bool,
    a: DVec2,
    b: DVec2,
    c: DVec2,
}

impl Half {
    fn new(obtuse: bool, a: DVec2, b: DVec2, c: DVec2) -> Self {
        Half { obtuse, a, b, c }
    }

    /// The smallest signed distance from `p` to the triangle's edges,
    /// positive inside (either winding).
    fn depth(&self, p: DVec2) -> f64 {
        let turn = self.turn();
        let side = |u: DVec2, v: DVec2| {
            let e = v - u;
            turn * e.perp_dot(p - u) / e.length()
        };
        side(self.a, self.b)
            .min(side(self.b, self.c))
            .min(side(self.c, self.a))
    }

    fn turn(&self) -> f64 {
        if (self.b - self.a).perp_dot(self.c - self.a) >= 0.0 {
            1.0
        } else {
            -1.0
        }
    }

    /// Whether `p` is inside or on the triangle (exact sign tests, no
    /// square roots: the fast path of the point location).
    #[inline]
    fn holds(&self, p: DVec2) -> bool {
        let turn = self.turn();
        turn * (self.b - self.a).perp_dot(p - self.a) >= 0.0
            && turn * (self.c - self.b).perp_dot(p - self.b) >= 0.0
            && turn * (self.a - self.c).perp_dot(p - self.c) >= 0.0
    }
}

/// The triangle of `candidates` that holds `p`: the first one that holds
/// it, or where rounding leaves it in none, the one it is deepest in (and
/// then `false`).
#[inline]
fn pick(candidates: &[Half], p: DVec2) -> (Half, bool) {
    if let Some(t) = candidates.iter().find(|t| t.holds(p)) {
        return (*t, true);
    }
    let mut best = candidates[0];
    let mut deepest = best.depth(p);
    for t in &candidates[1..] {
        let d = t.depth(p);
        if d > deepest {
            (best, deepest) = (*t, d);
        }
    }
    (best, false)
}

#[inline]
fn towards(from: DVec2, to: DVec2, t: f64) -> DVec2 {
    from + (to - from) * t
}

#[inline]
fn line_distance(p: DVec2, u: DVec2, v: DVec2) -> f64 {
    let e = v - u;
    (e.perp_dot(p - u) / e.length()).abs()
}

/// Which of the two Penrose tilings is built.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// Tiling 26: kite halves (acute: `a` apex, `b` side corner, `c` tip;
    /// the axis is `ac`) and dart halves (obtuse: `a` tip, `b` side
    /// corner, `c` the reflex corner; the axis is `ac`). Long edge 1.
    KitesDarts,
    /// Tiling 27: thin rhomb halves (acute) and thick rhomb halves
    /// (obtuse), `a` the apex; the halves of a rhomb share `bc`. Side 1.
    Rhombs,
}

impl Kind {
    /// The deflation level's residue modulo 4 that reproduces POV-Ray.
    fn residue(self) -> u32 {
        match self {
            Kind::KitesDarts => 0,
            Kind::Rhombs => 3,
        }
    }

    /// The ten triangles around the origin, legs `r`. Tiling 26: a sun of
    /// five kites, apexes at the origin, axes at 0°, 72°, ...; tiling 27:
    /// ten thin rhomb halves, apexes at the origin, legs at multiples of
    /// 36° (they deflate into a star of thick rhombs).
    fn seed(self, r: f64, i: usize) -> Half {
        let at = |k: usize| DVec2::from(UNIT_36[k % 10]) * r;
        match self {
            Kind::KitesDarts => {
                let axis = 2 * (i / 2);
                let side = if i % 2 == 0 { axis + 9 } else { axis + 1 };
                Half::new(false, DVec2::ZERO, at(side), at(axis))
            }
            Kind::Rhombs => {
                let (b, c) = if i % 2 == 0 { (i + 1, i) } else { (i, i + 1) };
                Half::new(false, DVec2::ZERO, at(b), at(c))
            }
        }
    }

    /// The children of one deflation step (scale 1/φ), into `out`;
    /// returns how many.
    fn deflate(self, t: &Half, out: &mut [Half; 3]) -> usize {
        let (a, b, c) = (t.a, t.b, t.c);
        match (self, t.obtuse) {
            (Kind::KitesDarts, false) => {
                // A dart half at the apex, two kite halves at the side
                // corner.
                let s = towards(a, c, INV_PHI);
                let r = towards(a, b, INV_PHI * INV_PHI);
                out[0] = Half::new(true, a, s, r);
                out[1] = Half::new(false, b, r, s);
                out[2] = Half::new(false, b, c, s);
                3
            }
            (Kind::KitesDarts, true) => {
                // A kite half at the tip, a dart half at the side corner.
                let p = towards(a, b, INV_PHI);
                out[0] = Half::new(false, a, p, c);
                out[1] = Half::new(true, b, c, p);
                2
            }
            (Kind::Rhombs, false) => {
                let p = towards(a, b, INV_PHI);
                out[0] = Half::new(false, c, p, b);
                out[1] = Half::new(true, p, c, a);
                2
            }
            (Kind::Rhombs, true) => {
                let q = towards(b, a, INV_PHI);
                let r = towards(b, c, INV_PHI);
                out[0] = Half::new(true, r, c, a);
                out[1] = Half::new(true, q, r, b);
                out[2] = Half::new(false, r, q, a);
                3
            }
        }
    }

    /// The distance from `p` to the edges of `t` that are edges of its
    /// tile.
    fn edge_distance(self, t: &Half, p: DVec2) -> f64 {
        let ab = line_distance(p, t.a, t.b);
        match self {
            Kind::KitesDarts => ab.min(line_distance(p, t.b, t.c)),
            Kind::Rhombs => ab.min(line_distance(p, t.a, t.c)),
        }
    }

    /// 1 / the bevel width (measured: 4.46 for 26, 3.430089 for 27).
    fn inv_bevel(self) -> f64 {
        match self {
            Kind::KitesDarts => 4.46,
            Kind::Rhombs => 3.430_089,
        }
    }
}

/// Deepest level used: rings beyond φ^MAX_LEVEL (about 10¹⁸) are not
/// built; points beyond them read the outermost triangle's value.
const MAX_LEVEL: u32 = 88;

/// The number of deflations of the walk to `p` and the legs of its ring.
fn ring_size(kind: Kind, p: DVec2) -> (u32, f64) {
    // The ring's inner radius is cos 18° ≈ 0.951 of its legs.
    let reach = p.length() / 0.9;
    let mut level = kind.residue();
    let mut r = PHI.powi(level as i32);
    while r < reach && level + 4 <= MAX_LEVEL {
        level += 4;
        r *= PHI * PHI * PHI * PHI;
    }
    (level, r)
}

/// The ring's triangle that holds `p`.
fn ring_pick(kind: Kind, r: f64, p: DVec2) -> (Half, bool) {
    let mut ring = [Half::new(false, DVec2::ZERO, DVec2::ZERO, DVec2::ZERO); 10];
    for (i, t) in ring.iter_mut().enumerate() {
        *t = kind.seed(r, i);
    }
    pick(&ring, p)
}

/// The half tile that holds `p` (the deepest one where it lies on edges),
/// by the walk down from the ring, starting from the walk to this thread's
/// last point of the tiling.
fn locate(kind: Kind, p: DVec2) -> Half {
    WALKS.with_borrow_mut(|walks| walks[kind as usize].locate(kind, p))
}

/// The levels of the walk to one point, kept per thread and tiling for
/// the next: points of a pattern come in runs of close ones (neighbouring
/// pixels and samples). Each level's triangle lies inside its parent's,
/// and its siblings tile the parent, so a point that lies inside one of
/// the stored triangles by more than a margin far above rounding (1e-9 of
/// the ring: closer to the point that the level was made for than that
/// point's depth in it, less the margin) lies that deep inside every
/// triangle above it too, outside their siblings, and every sign test down
/// to there comes out as it did. The walk to the next point starts below
/// the deepest level where this holds, and every triangle it keeps and
/// the one it finds are those of a walk from the top, to the bit,
/// whatever points came before.
struct Walk {
    /// The deflations of the walk stored (`u32::MAX`: none); a point with
    /// another ring starts from the top.
    level: u32,
    /// Step `i`: the triangle after `i` deflations (0: the ring's); each
    /// is a child of the one before.
    steps: [Step; MAX_LEVEL as usize + 1],
}

#[derive(Clone, Copy)]
struct Step {
    tri: Half,
    /// The point that the step was made for, and the square of the
    /// distance from it within which points lie deeper than the margin in
    /// `tri` (negative where none may be taken to).
    point: DVec2,
    slack2: f64,
}

thread_local! {
    static WALKS: std::cell::RefCell<Box<[Walk; 2]>> =
        std::cell::RefCell::new(Box::new([Walk::new(), Walk::new()]));
}

impl Walk {
    /// A walk with no levels stored.
    fn new() -> Self {
        Walk {
            level: u32::MAX,
            steps: [Step {
                tri: Half::new(false, DVec2::ZERO, DVec2::ZERO, DVec2::ZERO),
                point: DVec2::ZERO,
                slack2: -1.0,
            }; MAX_LEVEL as usize + 1],
        }
    }

    fn locate(&mut self, kind: Kind, p: DVec2) -> Half {
        let (level, r) = ring_size(kind, p);
        let last = level as usize;
        let mut start = 0;
        if self.level == level {
            if let Some(i) = self.steps[..=last]
                .iter()
                .rposition(|s| s.point.distance_squared(p) < s.slack2)
            {
                if i == last {
                    return self.steps[last].tri;
                }
                start = i + 1;
            }
        } else {
            self.level = level;
        }
        // Far above the rounding of the vertices and the sign tests (a few
        // ulps of the ring, which reaches beyond |p|).
        let margin = 1e-9 * r;
        let mut children = [self.steps[0].tri; 3];
        for i in start..=last {
            let (tri, held) = if i == 0 {
                ring_pick(kind, r, p)
            } else {
                let n = kind.deflate(&self.steps[i - 1].tri, &mut children);
                pick(&children[..n], p)
            };
            let slack = if held { tri.depth(p) - margin } else { -1.0 };
            self.steps[i] = Step {
                tri,
                point: p,
                slack2: if slack > 0.0 { slack * slack } else { -1.0 },
            };
        }
        self.steps[last].tri
    }
}

fn value(kind: Kind, p: DVec2) -> f64 {
    if !p.is_finite() {
        return 0.0;
    }
    let t = locate(kind, p);
    let bevel = (1.0 - kind.edge_distance(&t, p) * kind.inv_bevel()).max(0.0);
    let kind_index = if t.obtuse == (kind == Kind::KitesDarts) {
        1.0
    } else {
        0.0
    };
    ((kind_index + bevel) / 2.0).clamp(0.0, 1.0)
}

/// Tiling 26 (kites 0, darts 1) at a point of the x-z plane.
pub fn kites_and_darts(p: DVec2) -> f64 {
    value(Kind::KitesDarts, p)
}

/// Tiling 27 (thick rhombs 0, thin rhombs 1) at a point of the x-z plane.
pub fn rhombs(p: DVec2) -> f64 {
    value(Kind::Rhombs, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift;

    /// `testdata/penrose.txt`: POV-Ray 3.7's tilings 25 to 27 at random
    /// points out to 10⁵ (rendered from `testdata/penrose.pov`; single
    /// precision there).
    fn povray_samples() -> Vec<(DVec2, [f64; 3])> {
        include_str!("../testdata/penrose.txt")
            .lines()
            .map(|line| {
                let r: Vec<f64> = line
                    .split_whitespace()
                    .map(|t| t.parse().unwrap())
                    .collect();
                (DVec2::new(r[0], r[2]), [r[3], r[4], r[5]])
            })
            .collect()
    }

    #[test]
    fn kites_and_darts_match_povray() {
        for (p, want) in povray_samples() {
            let got = kites_and_darts(p);
            assert!(
                (got - want[1]).abs() < 1e-6,
                "tiling 26 at {p}: {got} vs {}",
                want[1]
            );
        }
    }

    #[test]
    fn rhombs_match_povray() {
        for (p, want) in povray_samples() {
            let got = rhombs(p);
            assert!(
                (got - want[2]).abs() < 1e-6,
                "tiling 27 at {p}: {got} vs {}",
                want[2]
            );
        }
    }

    /// The walk from the ring, with no levels stored.
    fn locate_from_top(kind: Kind, p: DVec2) -> Half {
        Walk::new().locate(kind, p)
    }

    fn same_half(a: &Half, b: &Half) -> bool {
        let bits = |t: &Half| [t.a.x, t.a.y, t.b.x, t.b.y, t.c.x, t.c.y].map(f64::to_bits);
        a.obtuse == b.obtuse && bits(a) == bits(b)
    }

    /// Runs of close points, as neighbouring pixels and samples give, from
    /// the walk kept per thread find the same triangles, to the bit, as
    /// walks from the top, for both tilings, including runs along the
    /// ring's edges (multiples of 36°) and steps down to 1e-13.
    #[test]
    fn walks_from_the_last_point_change_no_tile() {
        let mut random = xorshift(0x9e37_79b9_7f4a_7c15);
        let (mut skipped, mut steps) = (0, 0);
        for run in 0..400 {
            let kind = if run % 2 == 0 {
                Kind::KitesDarts
            } else {
                Kind::Rhombs
            };
            let r = 10f64.powf(-2.0 + 11.0 * random());
            let turn = if run % 5 == 0 {
                std::f64::consts::PI / 5.0 * (random() * 10.0).floor()
            } else {
                std::f64::consts::TAU * random()
            };
            let mut p = DVec2::from_angle(turn) * r;
            let step = 10f64.powf(-13.0 + 13.0 * random());
            for _ in 0..100 {
                p += DVec2::new(random() - 0.5, random() - 0.5) * step;
                let got = locate(kind, p);
                WALKS.with_borrow(|walks| {
                    let walk = &walks[kind as usize];
                    let stored = &walk.steps[..=walk.level as usize];
                    skipped += stored.iter().filter(|s| s.point != p).count();
                    steps += stored.len();
                });
                let want = locate_from_top(kind, p);
                assert!(same_half(&got, &want), "at {p}");
            }
        }
        // Most levels are skipped.
        assert!(2 * skipped > steps, "{skipped} of {steps} steps skipped");
    }

    #[test]
    fn layouts_are_five_fold_symmetric_about_the_origin() {
        let rotate = DVec2::from_angle(72f64.to_radians());
        for p in [
            DVec2::new(3.3, 1.7),
            DVec2::new(-41.2, 17.9),
            DVec2::new(610.3, -95.1),
        ] {
            let q = rotate.rotate(p);
            assert!((kites_and_darts(p) - kites_and_darts(q)).abs() < 1e-9);
            assert!((rhombs(p) - rhombs(q)).abs() < 1e-9);
        }
        // The sun of kites: the kite along +x has its tip at (1, 0).
        assert!((kites_and_darts(DVec2::new(1.0, 0.0)) - 0.5).abs() < 1e-12);
        assert!(kites_and_darts(DVec2::new(0.5, 0.0)) == 0.0);
        // Points that are not finite read 0.
        assert_eq!(rhombs(DVec2::new(f64::NAN, 0.0)), 0.0);
    }
}
