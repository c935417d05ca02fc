//! The `pavement` pattern: the x-z plane paved with one polyform tile
//! (measured, docs/noise.md "Pavement").
//!
//! ```pov
//! pigment { pavement number_of_sides 4 number_of_tiles 5 pattern 3
//!           exterior 0 interior 0 form 0 color_map { ... } }
//! ```
//!
//! The value is a bevel `1 − d/w`, clamped to 0..1: 0 inside a tile, 1 on
//! its edges. Every layout of triangles, squares and hexagons is
//! reproduced (`pavement/tables.rs`). With the default corners
//! (`exterior`, `interior`, `form` 0) `d` is the distance to the nearest
//! tile edge, mitred at concave corners; 1 cuts a corner straight across,
//! 2 rounds it: `exterior` a tile's tips, `form` the corners where it
//! turns, `interior` its concave corners (`form 3` on squares: the turning
//! corners take the exterior and interior shapes).

mod tables;

use glam::{DVec2, DVec3};
use scene::texture::Pattern;
use tables::{Layout, HEXAGONS, SQUARES, TRIANGLES};

const SQRT3: f64 = 1.732_050_807_568_877_2;
/// The height of a unit triangle, √3/2.
const H: f64 = SQRT3 / 2.0;

/// The pavement pattern's value at a pattern-space point (0 for other
/// patterns).
pub fn pavement(pattern: &Pattern, p: DVec3) -> f64 {
    let Pattern::Pavement {
        sides,
        tiles,
        number,
        exterior,
        interior,
        form,
    } = *pattern
    else {
        return 0.0;
    };
    let q = DVec2::new(p.x, p.z);
    let table: &[&[Layout]] = match sides {
        3 => &TRIANGLES,
        4 => &SQUARES,
        6 => &HEXAGONS,
        _ => return 0.0,
    };
    let Some(layout) = (tiles as usize)
        .checked_sub(1)
        .and_then(|t| table.get(t))
        .and_then(|l| l.get((number as usize).checked_sub(1)?))
    else {
        return 0.0;
    };
    let corners = Corners {
        exterior,
        interior,
        form,
    };
    match sides {
        3 => triangles(layout, q, corners),
        4 => squares(layout, q, corners),
        _ => hexagons(layout, q, corners),
    }
}

/// The edge bits of the layout's cells around `(i, j)`: `f(di, dj)` reads
/// cell `(i + di, j + dj)` (wrapped to the period) for offsets of -1 to 1.
/// The point's cell is wrapped once, its neighbours by a step across the
/// period's border (two `rem_euclid`s a cell were most of a triangle's
/// nine reads).
#[inline]
fn cells(layout: &Layout, i: i64, j: i64) -> impl Fn(i64, i64) -> u8 + '_ {
    let (w, h) = (layout.width as i64, layout.height as i64);
    let (a0, b0) = (i.rem_euclid(w), j.rem_euclid(h));
    let wrap = |x: i64, n: i64| {
        if x < 0 {
            x + n
        } else if x >= n {
            x - n
        } else {
            x
        }
    };
    move |di, dj| {
        let (a, b) = (wrap(a0 + di, w), wrap(b0 + dj, h));
        layout.edges[(b * w + a) as usize] - b'0'
    }
}

/// The corner shapes a pavement asks for: `exterior`, `interior` (0 to
/// 2) and `form` (0 to 3).
#[derive(Clone, Copy)]
struct Corners {
    exterior: u32,
    interior: u32,
    form: u32,
}

/// The distance norm a corner value picks on a square cell: 0 the
/// largest coordinate (square corners), 1 their sum (cut straight across
/// the diagonal), 2 Euclidean (round).
#[inline]
fn square_norm(kind: u32, du: f64, dv: f64) -> f64 {
    let (du, dv) = (du.abs(), dv.abs());
    match kind {
        0 => du.max(dv),
        1 => du + dv,
        _ => du.hypot(dv),
    }
}

/// Polyominoes: unit cells on the integer grid, bevelled over ½. Within a
/// cell only its own edges and corners are nearer than ½, so the cell's
/// four edge flags and whether each corner lies on a tile edge decide
/// (measured, docs/noise.md "Pavement"):
///
/// * a cell with two adjacent tile edges whose far corner is a concave
///   corner of the tile turns the tile's side: with `form` 0 to 2 the
///   whole cell bevels around that corner, `d = min(r, 1 − r)` with `r`
///   the form's norm from the corner;
/// * otherwise, in a quarter of the cell whose corner is a convex corner
///   of the tile, `d = ½ − r` with `r` the exterior's norm from the cell's
///   centre;
/// * elsewhere `d` is the distance to the nearest of the cell's tile
///   edges or, by the interior's norm, to a concave corner.
fn squares(layout: &Layout, q: DVec2, corners: Corners) -> f64 {
    let (i, j) = (q.x.floor(), q.y.floor());
    let (u, v) = (q.x - i, q.y - j);
    let (i, j) = (i as i64, j as i64);
    // Bit 1: the cell's low-x edge is a tile edge; bit 2: its low-z edge.
    let f = cells(layout, i, j);
    let here = f(0, 0);
    let (left, low) = (here & 1 != 0, here & 2 != 0);
    let (right, high) = (f(1, 0) & 1 != 0, f(0, 1) & 2 != 0);
    let on_edge =
        |ci: i64, cj: i64| f(ci, cj) != 0 || f(ci, cj - 1) & 1 != 0 || f(ci - 1, cj) & 2 != 0;
    let bevel = |d: f64| (1.0 - 2.0 * d).clamp(0.0, 1.0);
    if left != right && low != high && corners.form != 3 {
        // The far corner's two edges are not tile edges: on a tile edge it
        // is concave.
        let (ci, cj) = (i64::from(left), i64::from(low));
        if on_edge(ci, cj) {
            let r = square_norm(corners.form, u - ci as f64, v - cj as f64);
            return bevel(r.min(1.0 - r));
        }
    }
    let convex = if u < 0.5 { left } else { right } && if v < 0.5 { low } else { high };
    if convex {
        return bevel(0.5 - square_norm(corners.exterior, u - 0.5, v - 0.5));
    }
    let mut d = f64::INFINITY;
    for (edge, dist) in [(left, u), (low, v), (right, 1.0 - u), (high, 1.0 - v)] {
        if edge {
            d = d.min(dist);
        }
    }
    // A corner on a tile edge that is not one of this cell's own edges is
    // a concave corner of the tile; at the others the norm is never
    // nearer than the cell's own edge.
    for (ci, cj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        let r = square_norm(corners.interior, u - ci as f64, v - cj as f64);
        if r < d && on_edge(ci, cj) {
            d = r;
        }
    }
    bevel(d)
}

/// Unit directions at multiples of 30°.
const DIRS30: [DVec2; 12] = [
    DVec2::new(1.0, 0.0),
    DVec2::new(H, 0.5),
    DVec2::new(0.5, H),
    DVec2::new(0.0, 1.0),
    DVec2::new(-0.5, H),
    DVec2::new(-H, 0.5),
    DVec2::new(-1.0, 0.0),
    DVec2::new(-H, -0.5),
    DVec2::new(-0.5, -H),
    DVec2::new(0.0, -1.0),
    DVec2::new(0.5, -H),
    DVec2::new(H, -0.5),
];

/// The bevel width of triangles and hexagons, √3/6.
const W: f64 = SQRT3 / 6.0;

/// Polyiamonds: unit triangles, bevelled over their inradius √3/6
/// (measured, docs/noise.md "Pavement"). The distance is taken at the
/// triangle's three corners: around a corner the tile's edges are some of
/// the six grid rays from it, and the nearest tile edge on either side of
/// this triangle bounds the tile's angle there. By default that angle's
/// bevel is mitred (the larger distance to the two edges' lines), and cut
/// square across its bisector where the angle is 300°; where neither of
/// the triangle's own edges at the corner is a tile edge, `interior` 1
/// and 2 bevel it instead by √3/2 times the larger projection on those
/// own edges or the distance to the corner. In the part of the triangle
/// nearest a 60° corner `exterior` 1 cuts the bevel across the bisector
/// and 2 rounds it around the incentre; nearest a 120° corner `form` 1
/// and 2 do the same for the hexagon the corner belongs to.
fn triangles(layout: &Layout, q: DVec2, corners: Corners) -> f64 {
    let b = q.y / H;
    let a = q.x - 0.5 * b;
    let (i, j) = (a.floor(), b.floor());
    let (fa, fb) = (a - i, b - j);
    let (i, j) = (i as i64, j as i64);
    let local = DVec2::new(fa + 0.5 * fb, fb * H);
    let f = cells(layout, i, j);
    // Corners as (skew offset, index of this triangle among the six
    // around the corner, counter-clockwise from +x).
    let tips = if fa + fb < 1.0 {
        [(0, 0, 0), (1, 0, 2), (0, 1, 4)]
    } else {
        [(1, 0, 1), (1, 1, 3), (0, 1, 5)]
    };
    let mut d = f64::INFINITY;
    // The nearest corner: its distance, the tile's angle there in 60°
    // steps (0: inside the tile), the point from it and its bisector.
    let mut nearest = (f64::INFINITY, 0, DVec2::ZERO, DVec2::ZERO);
    for (ci, cj, k) in tips {
        // Grid ray r leaves the corner at r·60°; bit r: it is a tile edge.
        let (here, left, below) = (f(ci, cj), f(ci - 1, cj), f(ci, cj - 1));
        let rays = (here & 2) >> 1
            | (here & 1) << 1
            | (left & 4)
            | (left & 2) << 2
            | (below & 1) << 4
            | (below & 4) << 3;
        let c = DVec2::new(ci as f64 + 0.5 * cj as f64, cj as f64 * H);
        let v = local - c;
        let dist = v.length_squared();
        if rays == 0 {
            if dist < nearest.0 {
                nearest = (dist, 0, v, DVec2::ZERO);
            }
            continue;
        }
        let line = |r: usize| {
            let e = DIRS30[2 * (r % 6)];
            (e.x * v.y - e.y * v.x).abs()
        };
        let set = |r: usize| rays & (1 << (r % 6)) != 0;
        // Triangle k lies between rays k and k + 1.
        let (ccw, cw) = edge_steps(rays, k);
        let bisector = DIRS30[(2 * k + 12 + ccw - cw) % 12];
        if dist < nearest.0 {
            nearest = (dist, ccw + cw, v, bisector);
        }
        let corner = if !set(k) && !set(k + 1) && corners.interior != 0 {
            let (e1, e2) = (DIRS30[2 * (k % 6)], DIRS30[2 * ((k + 1) % 6)]);
            if corners.interior == 1 {
                H * v.dot(e1).max(v.dot(e2))
            } else {
                H * v.length()
            }
        } else if ccw + cw == 5 {
            line(k + ccw).max(line(k + 6 - cw)).max(v.dot(bisector))
        } else {
            line(k + ccw).max(line(k + 6 - cw))
        };
        d = d.min(corner);
        if set(k) {
            d = d.min(line(k));
        }
        if set(k + 1) {
            d = d.min(line(k + 1));
        }
    }
    let (_, angle, v, bisector) = nearest;
    match (angle, corners.exterior, corners.form) {
        (1, 1, _) => d = d.min(v.dot(bisector) - W),
        (1, 2, _) => d = W - (v - 2.0 * W * bisector).length(),
        (2, _, 1) => d = v.dot(bisector) * (2.0 / SQRT3) - W,
        (2, _, 2) => d = H - (v - bisector).length(),
        _ => {}
    }
    (1.0 - d / W).clamp(0.0, 1.0)
}

/// From triangle `k` at a corner whose tile edges are the bits of `rays`
/// (not 0), the steps to the first tile edge counter-clockwise from ray
/// `k` (1 to 6) and clockwise from ray `k` (0 to 5): the lowest and
/// highest set bits of the rays turned so that ray `k + 1` is bit 0 and
/// ray `k` bit 5.
#[inline]
fn edge_steps(rays: u8, k: usize) -> (usize, usize) {
    let s = (k + 1) % 6;
    let turned = u32::from((rays >> s | rays << (6 - s)) & 63);
    (
        turned.trailing_zeros() as usize + 1,
        turned.leading_zeros() as usize - 26,
    )
}

/// Polyhexes: hexagons of circumradius 1 bevelled over √3/6, a third of
/// their inradius (measured, docs/noise.md "Pavement"). Three hexagons
/// meet at a corner, so by default a concave corner's mitre never
/// reaches past the nearer edge and the distance to the nearest of the
/// hexagon's own tile edges decides. Nearest a corner where both of its
/// edges are tile edges (120°), `form` 1 cuts the bevel across the
/// corner's bisector and 2 rounds it to the inscribed circle; at a
/// corner with one tile edge (a 240° corner of the tile) `interior` 1 and
/// 2 bevel the side of the other edge by √3/2 times the larger
/// projection on that edge or on the way to the centre, or the distance
/// to the corner.
fn hexagons(layout: &Layout, q: DVec2, corners: Corners) -> f64 {
    const A: DVec2 = DVec2::new(1.5, H);
    const B: DVec2 = DVec2::new(0.0, SQRT3);
    let p = q - DVec2::X;
    // Skew coordinates over A, B; the 60° rhombus they span splits into
    // two equilateral triangles of centres, so the nearest centre is one
    // of its corners.
    let v = p.y / SQRT3 - p.x / 3.0;
    let u = p.x / 1.5;
    let (u0, v0) = (u.floor(), v.floor());
    let (mut best, mut centre) = (f64::INFINITY, (0, 0, DVec2::ZERO));
    for (di, dj) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
        let c = A * (u0 + di) + B * (v0 + dj);
        let dd = p.distance_squared(c);
        if dd < best {
            best = dd;
            centre = ((u0 + di) as i64, (v0 + dj) as i64, c);
        }
    }
    let (i, j, c) = centre;
    let r = p - c;
    let f = cells(layout, i, j);
    let (here, left, below, upper_left) = (f(0, 0), f(-1, 0), f(0, -1), f(-1, 1));
    // Edge m joins corners m and m + 1 (corner m at m·60°); its normal is
    // at m·60° + 30°.
    let edge = [
        here & 2 != 0,
        here & 1 != 0,
        upper_left & 4 != 0,
        left & 2 != 0,
        below & 1 != 0,
        here & 4 != 0,
    ];
    let corner = |m: usize| DIRS30[2 * (m % 6)];
    let near = (0..6)
        .max_by(|&a, &b| r.dot(corner(a)).total_cmp(&r.dot(corner(b))))
        .unwrap_or(0);
    if edge[(near + 5) % 6] && edge[near] && matches!(corners.form, 1 | 2) {
        let d = if corners.form == 1 {
            (1.0 - r.dot(corner(near))) * (2.0 / SQRT3) - W
        } else {
            H - r.length()
        };
        return (1.0 - d / W).clamp(0.0, 1.0);
    }
    let mut d = f64::INFINITY;
    for (m, &tile_edge) in edge.iter().enumerate() {
        if tile_edge {
            d = d.min(H - r.dot(DIRS30[2 * m + 1]));
        }
    }
    if corners.interior != 0 {
        for m in 0..6 {
            let (before, after) = (edge[(m + 5) % 6], edge[m]);
            if before == after {
                continue;
            }
            let v = r - corner(m);
            let bevel = if corners.interior == 1 {
                // Along the corner's edge that is not a tile edge.
                let other = if before { corner(m + 1) } else { corner(m + 5) };
                H * v.dot(other - corner(m)).max(-v.dot(corner(m)))
            } else {
                H * v.length()
            };
            d = d.min(bevel);
        }
    }
    (1.0 - d / W).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pave(sides: u32, tiles: u32, number: u32, p: DVec3) -> f64 {
        let pattern = Pattern::Pavement {
            sides,
            tiles,
            number,
            exterior: 0,
            interior: 0,
            form: 0,
        };
        pavement(&pattern, p)
    }

    #[test]
    fn edge_steps_are_the_first_set_rays_either_way() {
        for rays in 1u8..64 {
            let set = |r: usize| rays & (1 << (r % 6)) != 0;
            for k in 0..6 {
                let ccw = (1..=6).find(|&m| set(k + m)).unwrap();
                let cw = (0..6).find(|&m| set(k + 6 - m)).unwrap();
                assert_eq!(edge_steps(rays, k), (ccw, cw), "rays {rays:06b}, k {k}");
            }
        }
    }

    #[test]
    fn single_tiles_bevel_to_their_edges() {
        // Squares are tiling 1 with one type: 1 − 2d.
        let sq = pave(4, 1, 1, DVec3::new(0.5, 0.0, 0.2));
        assert!((sq - 0.6).abs() < 1e-12);
        // Hexagons centred at (1, 0) are flat inside, 1 on their edges.
        assert_eq!(pave(6, 1, 1, DVec3::new(1.0, 0.0, 0.1)), 0.0);
        let edge = pave(6, 1, 1, DVec3::new(1.0, 0.0, H - 1e-9));
        assert!((edge - 1.0).abs() < 1e-6);
        // Triangles are tiling 3's: 0 at their centres.
        let centre = pave(3, 1, 1, DVec3::new(0.5, 0.0, SQRT3 / 6.0));
        assert!(centre.abs() < 1e-12);
        // Out of range reads 0 (the parser rejects it).
        assert_eq!(pave(6, 6, 1, DVec3::new(0.5, 0.0, 0.2)), 0.0);
        assert_eq!(pave(4, 2, 2, DVec3::new(0.5, 0.0, 0.2)), 0.0);
    }

    #[test]
    fn every_layout_is_periodic_polyforms() {
        // Every tile of every layout has `number_of_tiles` cells: cells
        // joined across edges that are not tile edges, on the torus of
        // the layout's period. Triangle cells hold two triangles.
        fn find(r: &mut [usize], mut a: usize) -> usize {
            while r[a] != a {
                a = r[a];
            }
            a
        }
        for (sides, table) in [(3, &TRIANGLES[..]), (4, &SQUARES[..]), (6, &HEXAGONS[..])] {
            for (t, patterns) in table.iter().enumerate() {
                for l in patterns.iter() {
                    let (w, h) = (l.width, l.height);
                    assert_eq!(l.edges.len(), w * h);
                    let per = if sides == 3 { 2 } else { 1 };
                    let id = |x: usize, z: usize, k: usize| ((z % h) * w + x % w) * per + k;
                    let mut joins = Vec::new();
                    for z in 0..h {
                        for x in 0..w {
                            let f = l.edges[z * w + x] - b'0';
                            let (xl, zb) = (x + w - 1, z + h - 1);
                            let across: &[(u8, usize)] = match sides {
                                3 => &[(1, id(xl, z, 1)), (2, id(x, zb, 1)), (4, id(x, z, 1))],
                                4 => &[(1, id(xl, z, 0)), (2, id(x, zb, 0))],
                                _ => &[
                                    (1, id(x, z + 1, 0)),
                                    (2, id(x + 1, z, 0)),
                                    (4, id(x + 1, zb, 0)),
                                ],
                            };
                            for &(bit, other) in across {
                                if f & bit == 0 {
                                    joins.push((id(x, z, 0), other));
                                }
                            }
                        }
                    }
                    let mut root: Vec<usize> = (0..w * h * per).collect();
                    for (a, b) in joins {
                        let (a, b) = (find(&mut root, a), find(&mut root, b));
                        root[a] = b;
                    }
                    let mut sizes = std::collections::HashMap::new();
                    for c in 0..w * h * per {
                        *sizes.entry(find(&mut root, c)).or_insert(0) += 1;
                    }
                    assert!(
                        sizes.values().all(|&n| n == t + 1),
                        "{sides} sides, {} tiles: {:?}",
                        t + 1,
                        l.edges
                    );
                }
            }
        }
    }

    /// `testdata/pavement.txt`: POV-Ray 3.7's triangles, squares and
    /// hexagons, every `number_of_tiles` and `pattern`, at random points
    /// (rendered from `testdata/pavement.pov`; colours are single
    /// precision there).
    #[test]
    fn pavements_match_povray() {
        let data = include_str!("testdata/pavement.txt");
        for line in data.lines() {
            let r: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let p = DVec3::new(r[0], 0.0, r[1]);
            let mut want = r[2..].iter();
            for (sides, table) in [(3, &TRIANGLES[..]), (4, &SQUARES[..]), (6, &HEXAGONS[..])] {
                for (t, patterns) in table.iter().enumerate() {
                    for n in 1..=patterns.len() as u32 {
                        let got = pave(sides, t as u32 + 1, n, p);
                        let want = want.next().unwrap();
                        assert!(
                            (got - want).abs() < 1e-6,
                            "{sides} sides, {} tiles, pattern {n} at {p}: {got} vs {want}",
                            t + 1
                        );
                    }
                }
            }
            assert!(want.next().is_none());
        }
    }

    /// `testdata/pavement_corners.txt`: POV-Ray 3.7's corner shapes, eight
    /// `exterior`, `interior`, `form` triples for every layout at 16
    /// random points each (rendered from `testdata/pavement_corners.pov`).
    #[test]
    fn corner_shapes_match_povray() {
        const SHAPES: [(u32, u32, u32); 8] = [
            (1, 1, 1),
            (2, 2, 2),
            (1, 2, 3),
            (2, 1, 3),
            (1, 0, 2),
            (2, 1, 0),
            (0, 2, 1),
            (1, 2, 2),
        ];
        let data = include_str!("testdata/pavement_corners.txt");
        let mut lines = 0;
        for line in data.lines() {
            let r: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(r.len(), 5 + SHAPES.len());
            let (sides, tiles, number) = (r[0] as u32, r[1] as u32, r[2] as u32);
            let p = DVec3::new(r[3], 0.0, r[4]);
            for (&(exterior, interior, form), want) in SHAPES.iter().zip(&r[5..]) {
                let pattern = Pattern::Pavement {
                    sides,
                    tiles,
                    number,
                    exterior,
                    interior,
                    form,
                };
                let got = pavement(&pattern, p);
                assert!(
                    (got - want).abs() < 1e-6,
                    "{sides} sides, {tiles} tiles, pattern {number}, exterior {exterior} \
                     interior {interior} form {form} at {p}: {got} vs {want}"
                );
            }
            lines += 1;
        }
        // 112 layouts, 16 points each.
        assert_eq!(lines, 112 * 16);
    }
}
