//! The `pavement` pattern: the x-z plane paved with one polyform tile
//! (measured, docs/noise.md "Pavement").
//!
//! ```pov
//! pigment { pavement number_of_sides 4 number_of_tiles 5 pattern 3
//!           exterior 0 interior 0 form 0 color_map { ... } }
//! ```
//!
//! The value is a bevel `1 − d/w`, clamped at 0: 0 inside a tile, 1 on its
//! edges. Squares of any number of tiles are reproduced, triangles and
//! hexagons as single tiles; the others read 0. All are drawn with the
//! default corners (`exterior`, `interior`, `form` 0): `d` the distance to
//! the nearest tile edge, and at a concave corner the larger of the two
//! distances to its edges. The parser warns where that differs.

mod tables;

use glam::{DVec2, DVec3};
use scene::texture::Pattern;
use tables::{Layout, SQUARES};

const SQRT3: f64 = 1.732_050_807_568_877_2;

fn square_layout(tiles: u32, number: u32) -> Option<&'static Layout> {
    let patterns = SQUARES.get((tiles as usize).checked_sub(1)?)?;
    patterns.get((number as usize).checked_sub(1)?)
}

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
    match (sides, tiles) {
        (3, 1) => super::tiling::bevel(3, q),
        (4, _) => square_layout(tiles, number).map_or(0.0, |l| squares(l, q)),
        // Tiling 2's hexagons moved to centre one at (1, 0), bevelled over
        // √3/6 (a third of their inradius): their centres are flat.
        (6, 1) => {
            let b = super::tiling::bevel(2, q - DVec2::new(2.0, 0.0));
            let d = (1.0 - b) * SQRT3 / 2.0;
            (1.0 - d / (SQRT3 / 6.0)).max(0.0)
        }
        _ => 0.0,
    }
}

/// Polyominoes: unit cells on the integer grid, bevelled over ½. Within a
/// cell only its own edges and corners are nearer than ½, so the cell's
/// four edge flags and whether each corner lies on a tile edge decide.
fn squares(layout: &Layout, q: DVec2) -> f64 {
    let (i, j) = (q.x.floor(), q.y.floor());
    let (u, v) = (q.x - i, q.y - j);
    let (w, h) = (layout.width as i64, layout.height as i64);
    let (i, j) = ((i as i64).rem_euclid(w), (j as i64).rem_euclid(h));
    // Bit 1: the cell's low-x edge is a tile edge; bit 2: its low-z edge.
    let flags = |di: i64, dj: i64| -> u8 {
        let (a, b) = ((i + di).rem_euclid(w), (j + dj).rem_euclid(h));
        layout.edges[(b * w + a) as usize] - b'0'
    };
    let here = flags(0, 0);
    let (right, top) = (flags(1, 0), flags(0, 1));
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
    // a concave corner of the tile: its bevel is square (pointy), the
    // larger of the distances to the corner's two lines.
    let on_edge = |ci: i64, cj: i64| -> bool {
        flags(ci, cj) != 0 || flags(ci, cj - 1) & 1 != 0 || flags(ci - 1, cj) & 2 != 0
    };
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pave(sides: u32, tiles: u32, number: u32, exterior: u32, form: u32, p: DVec3) -> f64 {
        let pattern = Pattern::Pavement {
            sides,
            tiles,
            number,
            exterior,
            interior: 0,
            form,
        };
        pavement(&pattern, p)
    }

    #[test]
    fn single_tiles_bevel_to_their_edges() {
        // Squares are tiling 1 with one type: 1 − 2d.
        let sq = pave(4, 1, 1, 0, 0, DVec3::new(0.5, 0.0, 0.2));
        assert!((sq - 0.6).abs() < 1e-12);
        // Hexagons centred at (1, 0) are flat inside, 1 on their edges.
        assert_eq!(pave(6, 1, 1, 2, 0, DVec3::new(1.0, 0.0, 0.1)), 0.0);
        let edge = pave(6, 1, 1, 0, 0, DVec3::new(1.0, 0.0, SQRT3 / 2.0 - 1e-9));
        assert!((edge - 1.0).abs() < 1e-6);
        // Pavings not reproduced read 0.
        assert_eq!(pave(3, 2, 1, 0, 0, DVec3::new(0.5, 0.0, 0.2)), 0.0);
    }

    #[test]
    fn every_square_layout_is_periodic_polyominoes() {
        // Every tile of every layout has `number_of_tiles` cells: cells
        // joined across edges that are not tile edges, on the torus of
        // the layout's period.
        for (t, patterns) in SQUARES.iter().enumerate() {
            for l in patterns.iter() {
                let (w, h) = (l.width, l.height);
                assert_eq!(l.edges.len(), w * h);
                let mut root: Vec<usize> = (0..w * h).collect();
                fn find(r: &mut [usize], mut a: usize) -> usize {
                    while r[a] != a {
                        a = r[a];
                    }
                    a
                }
                for c in 0..w * h {
                    let (x, z) = (c % w, c / w);
                    let f = l.edges[c] - b'0';
                    for (bit, other) in [(1, z * w + (x + w - 1) % w), (2, (z + h - 1) % h * w + x)]
                    {
                        if f & bit == 0 {
                            let (a, b) = (find(&mut root, c), find(&mut root, other));
                            root[a] = b;
                        }
                    }
                }
                let mut sizes = std::collections::HashMap::new();
                for c in 0..w * h {
                    *sizes.entry(find(&mut root, c)).or_insert(0) += 1;
                }
                assert!(sizes.values().all(|&n| n == t + 1), "{t} {:?}", l.edges);
            }
        }
    }

    /// `testdata/pavement.txt`: POV-Ray 3.7's squares, every
    /// `number_of_tiles` and `pattern`, at random points (rendered from
    /// `testdata/pavement.pov`; colours are single precision there).
    #[test]
    fn squares_match_povray() {
        let data = include_str!("testdata/pavement.txt");
        for line in data.lines() {
            let r: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let p = DVec3::new(r[0], 0.0, r[1]);
            let mut want = r[2..].iter();
            for (t, patterns) in SQUARES.iter().enumerate() {
                for n in 1..=patterns.len() as u32 {
                    let got = pave(4, t as u32 + 1, n, 0, 0, p);
                    let want = want.next().unwrap();
                    assert!(
                        (got - want).abs() < 1e-6,
                        "{} tiles, pattern {n} at {p}: {got} vs {want}",
                        t + 1
                    );
                }
            }
            assert!(want.next().is_none());
        }
    }
}
