//! The `pavement` pattern: the x-z plane paved with one polyform tile
//! (measured, docs/noise.md "Pavement").
//!
//! ```pov
//! pigment { pavement number_of_sides 4 number_of_tiles 5 pattern 3
//!           exterior 0 interior 0 form 0 color_map { ... } }
//! ```
//!
//! The value is a bevel `1 − d/w`, clamped at 0: 0 inside a tile, 1 on its
//! edges. Every layout of triangles, squares and hexagons is reproduced
//! (`pavement/tables.rs`), all with the default corners (`exterior`,
//! `interior`, `form` 0): `d` is the distance to the nearest tile edge,
//! mitred at concave corners. The parser warns where other corners are
//! asked for.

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
        ..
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
    match sides {
        3 => triangles(layout, q),
        4 => squares(layout, q),
        _ => hexagons(layout, q),
    }
}

/// The edge bits of the layout's cell at `(i, j)` (wrapped to its period).
#[inline]
fn flags(layout: &Layout, i: i64, j: i64) -> u8 {
    let (w, h) = (layout.width as i64, layout.height as i64);
    let (a, b) = (i.rem_euclid(w), j.rem_euclid(h));
    layout.edges[(b * w + a) as usize] - b'0'
}

/// Polyominoes: unit cells on the integer grid, bevelled over ½. Within a
/// cell only its own edges and corners are nearer than ½, so the cell's
/// four edge flags and whether each corner lies on a tile edge decide.
fn squares(layout: &Layout, q: DVec2) -> f64 {
    let (i, j) = (q.x.floor(), q.y.floor());
    let (u, v) = (q.x - i, q.y - j);
    let (i, j) = (i as i64, j as i64);
    // Bit 1: the cell's low-x edge is a tile edge; bit 2: its low-z edge.
    let f = |di: i64, dj: i64| flags(layout, i + di, j + dj);
    let here = f(0, 0);
    let (right, top) = (f(1, 0), f(0, 1));
    let mut d = f64::INFINITY;
    for (edge, dist) in [
        (here & 1, u),
        (here & 2, v),
        (right & 1, 1.0 - u),
        (top & 2, 1.0 - v),
    ] {
        if edge != 0 {
            d = d.min(dist);
        }
    }
    // A corner on a tile edge that is not one of this cell's own edges is
    // a concave corner of the tile: its bevel is square (mitred), the
    // larger of the distances to the corner's two lines.
    let on_edge =
        |ci: i64, cj: i64| f(ci, cj) != 0 || f(ci, cj - 1) & 1 != 0 || f(ci - 1, cj) & 2 != 0;
    for (ci, cj, du, dv) in [
        (0, 0, u, v),
        (1, 0, 1.0 - u, v),
        (0, 1, u, 1.0 - v),
        (1, 1, 1.0 - u, 1.0 - v),
    ] {
        if du.max(dv) < d && on_edge(ci, cj) {
            d = du.max(dv);
        }
    }
    (1.0 - 2.0 * d).max(0.0)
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

/// Polyiamonds: unit triangles, bevelled over their inradius √3/6. The
/// distance is taken at the triangle's three corners: around a corner
/// the tile's edges are some of the six grid rays from it; the nearest
/// tile edge on either side of this triangle bounds the tile's angle
/// there, whose bevel is mitred (the larger distance to the two edges'
/// lines), and cut square across its bisector where the angle is 300°
/// (measured).
fn triangles(layout: &Layout, q: DVec2) -> f64 {
    let b = q.y / H;
    let a = q.x - 0.5 * b;
    let (i, j) = (a.floor(), b.floor());
    let (fa, fb) = (a - i, b - j);
    let (i, j) = (i as i64, j as i64);
    let local = DVec2::new(fa + 0.5 * fb, fb * H);
    let f = |di: i64, dj: i64| flags(layout, i + di, j + dj);
    // Corners as (skew offset, index of this triangle among the six
    // around the corner, counter-clockwise from +x).
    let corners = if fa + fb < 1.0 {
        [(0, 0, 0), (1, 0, 2), (0, 1, 4)]
    } else {
        [(1, 0, 1), (1, 1, 3), (0, 1, 5)]
    };
    let mut d = f64::INFINITY;
    for (ci, cj, k) in corners {
        // Grid ray r leaves the corner at r·60°; bit r: it is a tile edge.
        let (here, left, below) = (f(ci, cj), f(ci - 1, cj), f(ci, cj - 1));
        let rays = (here & 2) >> 1
            | (here & 1) << 1
            | (left & 4)
            | (left & 2) << 2
            | (below & 1) << 4
            | (below & 4) << 3;
        if rays == 0 {
            continue;
        }
        let c = DVec2::new(ci as f64 + 0.5 * cj as f64, cj as f64 * H);
        let v = local - c;
        let line = |r: usize| {
            let e = DIRS30[2 * (r % 6)];
            (e.x * v.y - e.y * v.x).abs()
        };
        let set = |r: usize| rays & (1 << (r % 6)) != 0;
        // Triangle k lies between rays k and k + 1.
        let ccw = (1..=6).find(|&m| set(k + m)).unwrap_or(6);
        let cw = (0..6).find(|&m| set(k + 6 - m)).unwrap_or(0);
        let mut corner = line(k + ccw).max(line(k + 6 - cw));
        if ccw + cw == 5 {
            corner = corner.max(v.dot(DIRS30[(2 * k + 12 + ccw - cw) % 12]));
        }
        d = d.min(corner);
        if set(k) {
            d = d.min(line(k));
        }
        if set(k + 1) {
            d = d.min(line(k + 1));
        }
    }
    (1.0 - d / (SQRT3 / 6.0)).max(0.0)
}

/// Polyhexes: hexagons of circumradius 1 bevelled over √3/6, a third of
/// their inradius. A hexagon's corners join three hexagons, so a concave
/// corner's mitre never reaches past the nearer of its two edges: the
/// distance to the nearest of the hexagon's own tile edges decides.
fn hexagons(layout: &Layout, q: DVec2) -> f64 {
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
    let (here, left, below, upper_left) = (
        flags(layout, i, j),
        flags(layout, i - 1, j),
        flags(layout, i, j - 1),
        flags(layout, i - 1, j + 1),
    );
    // Edge normals at 90°, 30°, −30°, −90°, 210°, 150°.
    let mut d = f64::INFINITY;
    for (edge, n) in [
        (here & 1, 3),
        (here & 2, 1),
        (here & 4, 11),
        (below & 1, 9),
        (left & 2, 7),
        (upper_left & 4, 5),
    ] {
        if edge != 0 {
            d = d.min(H - r.dot(DIRS30[n]));
        }
    }
    (1.0 - d / (SQRT3 / 6.0)).max(0.0)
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
}
