//! The `tiling` pattern: tiles of the x-z plane, as POV-Ray 3.7 draws
//! them (measured, docs/noise.md "Tiling").
//!
//! ```pov
//! pigment { tiling 5 color_map { [0 Red] [0.2 White] [1/3 Green] ... } }
//! ```
//!
//! A tiling of `N` tile types reads `(t + b) / N` in a tile of type `t`,
//! where the bevel `b = 1 − d / r` grows linearly from 0 where the tile is
//! farthest from its edges to 1 on its edges (`d` the distance to the
//! nearest edge, `r` the largest such distance in the tile). Each tiling
//! is a lattice (two period vectors) and the convex tiles of one period.

use glam::{DMat2, DVec2, DVec3};
use std::sync::OnceLock;

/// One convex tile: its vertices (counter-clockwise in x-z) and type.
struct Tile {
    /// Edge origins and inward unit normals.
    edges: Vec<(DVec2, DVec2)>,
    inradius: f64,
    kind: f64,
}

struct Tiling {
    lattice: DMat2,
    from_world: DMat2,
    tiles: Vec<Tile>,
    types: f64,
}

impl Tile {
    fn new(vertices: &[DVec2], inradius: f64, kind: u32) -> Self {
        let n = vertices.len();
        let edges = (0..n)
            .map(|i| {
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let e = (b - a).normalize();
                (a, DVec2::new(-e.y, e.x))
            })
            .collect();
        Tile {
            edges,
            inradius,
            kind: kind as f64,
        }
    }

    /// The signed distance to the nearest edge (positive inside).
    #[inline]
    fn depth(&self, q: DVec2) -> f64 {
        self.edges
            .iter()
            .map(|(a, n)| (q - *a).dot(*n))
            .fold(f64::INFINITY, f64::min)
    }
}

impl Tiling {
    fn new(a: DVec2, b: DVec2, types: u32, tiles: Vec<Tile>) -> Self {
        let lattice = DMat2::from_cols(a, b);
        Tiling {
            lattice,
            from_world: lattice.inverse(),
            tiles,
            types: types as f64,
        }
    }

    fn value(&self, p: DVec2) -> f64 {
        let uv = (self.from_world * p).floor();
        let q = p - self.lattice * uv;
        let (mut best, mut value) = (f64::NEG_INFINITY, 0.0);
        // The tiles of a period lie within two periods of its cell.
        for i in -2..=2 {
            for j in -2..=2 {
                let shifted = q - self.lattice * DVec2::new(i as f64, j as f64);
                for t in &self.tiles {
                    let d = t.depth(shifted);
                    if d > best {
                        best = d;
                        value = (t.kind + 1.0 - d / t.inradius) / self.types;
                    }
                }
            }
        }
        value.clamp(0.0, 1.0)
    }
}

const SQRT3: f64 = 1.732_050_807_568_877_2;

fn v(x: f64, z: f64) -> DVec2 {
    DVec2::new(x, z)
}

fn build(n: u32) -> Option<Tiling> {
    let h = SQRT3 / 2.0;
    let hexagon = |c: DVec2| -> Vec<DVec2> {
        (0..6)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_3;
                c + v(a.cos(), a.sin())
            })
            .collect()
    };
    Some(match n {
        // Unit squares on the integer lattice.
        1 => Tiling::new(
            v(1.0, 0.0),
            v(0.0, 1.0),
            1,
            vec![Tile::new(
                &[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)],
                0.5,
                0,
            )],
        ),
        // Hexagons of circumradius 1, corners on the x axis, one centred
        // at (−1, 0).
        2 => Tiling::new(
            v(1.5, h),
            v(0.0, 2.0 * h),
            1,
            vec![Tile::new(&hexagon(v(-1.0, 0.0)), h, 0)],
        ),
        // Triangles of side 1: up-pointing on [k, k+1] (type 0), the
        // down-pointing between them type 1.
        3 => Tiling::new(
            v(1.0, 0.0),
            v(0.5, h),
            2,
            vec![
                Tile::new(&[v(0.0, 0.0), v(1.0, 0.0), v(0.5, h)], h / 3.0, 0),
                Tile::new(&[v(1.0, 0.0), v(1.5, h), v(0.5, h)], h / 3.0, 1),
            ],
        ),
        // 60° rhombi of side 1, all alike.
        4 => Tiling::new(
            v(1.0, 0.0),
            v(0.5, h),
            1,
            vec![Tile::new(
                &[v(0.0, 0.0), v(1.0, 0.0), v(1.5, h), v(0.5, h)],
                h / 2.0,
                0,
            )],
        ),
        // Each hexagon of tiling 2 (centred at (0.5, h)) cut into three
        // rhombi from its centre.
        5 => {
            let c = v(0.5, h);
            let hx = hexagon(c);
            Tiling::new(
                v(1.5, h),
                v(0.0, 2.0 * h),
                3,
                vec![
                    Tile::new(&[c, hx[0], hx[1], hx[2]], h / 2.0, 2),
                    Tile::new(&[c, hx[2], hx[3], hx[4]], h / 2.0, 1),
                    Tile::new(&[c, hx[4], hx[5], hx[0]], h / 2.0, 0),
                ],
            )
        }
        // Herringbone of 2×1 bricks: lying ones type 0, standing ones 1.
        6 => Tiling::new(
            v(1.0, 1.0),
            v(2.0, -2.0),
            2,
            vec![
                Tile::new(
                    &[v(-1.0, 2.0), v(1.0, 2.0), v(1.0, 3.0), v(-1.0, 3.0)],
                    0.5,
                    0,
                ),
                Tile::new(
                    &[v(1.0, 1.0), v(2.0, 1.0), v(2.0, 3.0), v(1.0, 3.0)],
                    0.5,
                    1,
                ),
            ],
        ),
        _ => return None,
    })
}

/// The tiling pattern's value at a pattern-space point (0 for the tilings
/// not reproduced yet, 7 to 27; the parser warns).
pub fn tiling(n: u32, p: DVec3) -> f64 {
    static TILINGS: OnceLock<Vec<Option<Tiling>>> = OnceLock::new();
    let all = TILINGS.get_or_init(|| (0..=27).map(build).collect());
    match all.get(n as usize) {
        Some(Some(t)) => t.value(v(p.x, p.z)),
        _ => 0.0,
    }
}
