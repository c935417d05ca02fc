//! Tiling 25: Penrose's first tiling (P1) of pentagons, stars, boats and
//! diamonds, as POV-Ray 3.7 lays it out (measured, docs/noise.md "Tiling
//! 25 (P1)").
//!
//! All edges are 1. The tiling is the fixed point of the P1 substitution
//! (scale φ²) with a type 0 pentagon at the origin. In that substitution a
//! tile of side φ² is covered by whole tiles of side 1 that stick out of
//! it (a diamond across each edge of a pentagon, a star or boat at its
//! corners); the children here are all the small tiles that overlap the
//! big one, so neighbouring tiles share some children. Which children a
//! tile has depends on more than its shape and pentagon type, so the
//! hierarchy has 18 classes of tile (read off POV-Ray's tiling by the
//! tiles' neighbourhoods; each class's children were the same at every
//! one of its instances, and they cover the parent without gaps or
//! overlaps).
//!
//! A point is located by walking down from one big pentagon at the origin,
//! level by level keeping every child that may still hold the point (its
//! descendants reach at most `reach` tile sizes from its centre): about
//! three tiles a level, `ln |p| / ln φ²` levels, no allocation. A grid
//! over each class's frame says which of its children may hold points
//! there, so that only about 1.4 of a tile's 11 children are tried.
//!
//! The value is `(t + b) / 6` with the tile type `t` (pentagons 0, 1, 2,
//! star 3, boat 4, diamond 5) and the bevel `b = max(0, 1 − k·d)`,
//! `k` = 3.430089 as tiling 27. `d` is the distance to the tile's edges,
//! except that a star is read as five kites (centre, concave corner, tip,
//! concave corner) and a boat's three points likewise: there `d` is the
//! distance to the two edge lines of the kite the point is in, so the
//! bevel runs past the concave corners as straight lines.

use glam::DVec2;
use std::sync::OnceLock;

use super::penrose::UNIT_36;

const PHI2: f64 = 2.618_033_988_749_895;
/// Circumradius of the unit pentagon, 1 / (2 sin 36°).
const R: f64 = 0.850_650_808_352_039_9;
/// Inradius of the unit pentagon, R cos 36°.
const PENTAGON_IN: f64 = 0.688_190_960_235_586_8;
/// A star's tips are φR from its centre, its concave corners R/φ.
const STAR_TIP: f64 = 1.376_381_920_471_173_6;
/// Distance of the lines of a star's edges from its centre (R/φ cos 36°).
const STAR_LINE: f64 = 0.425_325_404_176_02;
/// A boat's back edge: `x` = R/φ cos 108° in its frame.
const BOAT_BACK: f64 = -0.162_459_848_116_453_11;
/// Half diagonals of the diamond (cos 18°, sin 18°).
const DIAMOND_LONG: f64 = 0.951_056_516_295_153_5;
const DIAMOND_SHORT: f64 = 0.309_016_994_374_947_45;
const INV_BEVEL: f64 = 3.430_089;

/// Distances of a child's centre from its parent's, in child sizes:
/// the centre, a pentagon's corner child (φR), a parent corner (φ²R), a
/// parent pentagon's edge (φ² R cos 36°) and the pentagon and the star or
/// boat inside a diamond.
const DIST: [f64; 6] = [
    0.0,
    1.376_381_920_471_173_6,
    2.227_032_728_823_213_2,
    1.801_707_324_647_193_5,
    0.262_865_556_059_566_3,
    1.113_516_364_411_607,
];

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    /// Corners at 0°, 72°, ... in the tile's frame.
    Pentagon,
    /// Tips at 0°, 72°, ..., concave corners at 36°, 108°, ...
    Star,
    /// A star's tips at 0° and ±72° and its inner pentagon cut by the
    /// straight back edge between the corners at ±108°.
    Boat,
    /// Long axis along 0°.
    Diamond,
}

/// A child: its class, its frame's turn and the direction of its centre
/// (both in steps of 36° from the parent's frame) and its distance
/// (`DIST`).
#[derive(Clone, Copy)]
struct Child {
    class: u8,
    turn: u8,
    dist: u8,
    dir: u8,
}

const fn c(class: u8, turn: u8, dist: u8, dir: u8) -> Child {
    Child {
        class,
        turn,
        dist,
        dir,
    }
}

struct Class {
    /// The tile type `t` of the value.
    value: u8,
    shape: Shape,
    /// How far (in tile sizes) from its centre the tile's descendants
    /// reach at most.
    reach: f64,
    children: &'static [Child],
}

/// The class of the pentagon at the origin (its own centre child).
const ORIGIN: usize = 2;

#[rustfmt::skip]
const CLASSES: [Class; 18] = [
    // Type 0 pentagons: a pentagon turned 36° at the centre, type 2 or 1
    // pentagons at the corners, diamonds across the edges.
    Class { value: 0, shape: Shape::Pentagon, reach: 1.0515, children: &[c(2, 1, 0, 0), c(12, 0, 1, 0), c(8, 0, 1, 2), c(8, 2, 1, 4), c(12, 6, 1, 6), c(8, 6, 1, 8), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 5, 3, 5), c(17, 7, 3, 7), c(17, 9, 3, 9)] },
    Class { value: 0, shape: Shape::Pentagon, reach: 1.0515, children: &[c(2, 1, 0, 0), c(8, 8, 1, 0), c(8, 0, 1, 2), c(8, 2, 1, 4), c(8, 4, 1, 6), c(12, 8, 1, 8), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 5, 3, 5), c(17, 7, 3, 7), c(17, 9, 3, 9)] },
    Class { value: 0, shape: Shape::Pentagon, reach: 1.0515, children: &[c(2, 1, 0, 0), c(8, 8, 1, 0), c(8, 0, 1, 2), c(8, 2, 1, 4), c(8, 4, 1, 6), c(8, 6, 1, 8), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 5, 3, 5), c(17, 7, 3, 7), c(17, 9, 3, 9)] },
    // Type 1 pentagons: stars and boats centred on some corners.
    Class { value: 1, shape: Shape::Pentagon, reach: 1.3764, children: &[c(0, 1, 0, 0), c(3, 4, 1, 0), c(6, 4, 1, 2), c(10, 2, 1, 4), c(7, 6, 1, 6), c(4, 2, 1, 8), c(16, 0, 2, 3), c(16, 8, 2, 5), c(13, 8, 2, 9), c(17, 6, 3, 1), c(17, 2, 3, 7)] },
    Class { value: 1, shape: Shape::Pentagon, reach: 1.3764, children: &[c(0, 5, 0, 0), c(7, 0, 1, 0), c(4, 6, 1, 2), c(3, 8, 1, 4), c(6, 8, 1, 6), c(10, 6, 1, 8), c(13, 6, 2, 3), c(16, 4, 2, 7), c(16, 2, 2, 9), c(17, 6, 3, 1), c(17, 0, 3, 5)] },
    Class { value: 1, shape: Shape::Pentagon, reach: 1.3764, children: &[c(0, 9, 0, 0), c(6, 2, 1, 0), c(10, 0, 1, 2), c(7, 4, 1, 4), c(4, 0, 1, 6), c(3, 2, 1, 8), c(16, 8, 2, 1), c(16, 6, 2, 3), c(14, 8, 2, 7), c(17, 0, 3, 5), c(17, 4, 3, 9)] },
    Class { value: 1, shape: Shape::Pentagon, reach: 1.3764, children: &[c(0, 7, 0, 0), c(10, 8, 1, 0), c(7, 2, 1, 2), c(4, 8, 1, 4), c(3, 0, 1, 6), c(6, 0, 1, 8), c(16, 4, 2, 1), c(13, 8, 2, 5), c(16, 6, 2, 9), c(17, 8, 3, 3), c(17, 2, 3, 7)] },
    Class { value: 1, shape: Shape::Pentagon, reach: 1.3764, children: &[c(0, 5, 0, 0), c(7, 0, 1, 0), c(4, 6, 1, 2), c(3, 8, 1, 4), c(6, 8, 1, 6), c(10, 6, 1, 8), c(13, 2, 2, 3), c(16, 4, 2, 7), c(16, 2, 2, 9), c(17, 6, 3, 1), c(17, 0, 3, 5)] },
    // Type 2 pentagons: boats at two corners.
    Class { value: 2, shape: Shape::Pentagon, reach: 1.3764, children: &[c(1, 9, 0, 0), c(9, 0, 1, 0), c(8, 0, 1, 2), c(11, 2, 1, 4), c(7, 6, 1, 6), c(6, 0, 1, 8), c(16, 8, 2, 5), c(16, 6, 2, 9), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 2, 3, 7)] },
    Class { value: 2, shape: Shape::Pentagon, reach: 1.3764, children: &[c(1, 7, 0, 0), c(8, 8, 1, 0), c(11, 0, 1, 2), c(7, 4, 1, 4), c(6, 8, 1, 6), c(9, 8, 1, 8), c(16, 6, 2, 3), c(16, 4, 2, 7), c(17, 1, 3, 1), c(17, 0, 3, 5), c(17, 9, 3, 9)] },
    Class { value: 2, shape: Shape::Pentagon, reach: 1.3764, children: &[c(1, 9, 0, 0), c(9, 0, 1, 0), c(8, 0, 1, 2), c(11, 2, 1, 4), c(7, 6, 1, 6), c(6, 0, 1, 8), c(16, 8, 2, 5), c(16, 6, 2, 9), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 2, 3, 7)] },
    Class { value: 2, shape: Shape::Pentagon, reach: 1.3764, children: &[c(1, 9, 0, 0), c(9, 0, 1, 0), c(8, 0, 1, 2), c(11, 2, 1, 4), c(7, 6, 1, 6), c(6, 0, 1, 8), c(16, 8, 2, 5), c(16, 6, 2, 9), c(17, 1, 3, 1), c(17, 3, 3, 3), c(17, 2, 3, 7)] },
    Class { value: 2, shape: Shape::Pentagon, reach: 1.3764, children: &[c(1, 7, 0, 0), c(8, 8, 1, 0), c(11, 0, 1, 2), c(7, 4, 1, 4), c(6, 8, 1, 6), c(9, 8, 1, 8), c(16, 6, 2, 3), c(16, 4, 2, 7), c(17, 1, 3, 1), c(17, 0, 3, 5), c(17, 9, 3, 9)] },
    // Stars: a star turned 36° at the centre, type 1 pentagons in its
    // concave corners, boats at its tips.
    Class { value: 3, shape: Shape::Star, reach: 1.3764, children: &[c(15, 1, 0, 0), c(5, 3, 1, 0), c(5, 5, 1, 2), c(5, 7, 1, 4), c(5, 9, 1, 6), c(5, 1, 1, 8), c(16, 0, 2, 0), c(16, 2, 2, 2), c(16, 4, 2, 4), c(16, 6, 2, 6), c(16, 8, 2, 8)] },
    Class { value: 3, shape: Shape::Star, reach: 1.3764, children: &[c(15, 1, 0, 0), c(5, 3, 1, 0), c(5, 5, 1, 2), c(5, 7, 1, 4), c(5, 9, 1, 6), c(5, 1, 1, 8), c(16, 0, 2, 0), c(16, 2, 2, 2), c(16, 4, 2, 4), c(16, 6, 2, 6), c(16, 8, 2, 8)] },
    Class { value: 3, shape: Shape::Star, reach: 1.3764, children: &[c(15, 1, 0, 0), c(5, 3, 1, 0), c(5, 5, 1, 2), c(5, 7, 1, 4), c(5, 9, 1, 6), c(5, 1, 1, 8), c(16, 0, 2, 0), c(16, 2, 2, 2), c(16, 4, 2, 4), c(16, 6, 2, 6), c(16, 8, 2, 8)] },
    // The boat: the same around its three tips and the star's centre.
    Class { value: 4, shape: Shape::Boat, reach: 1.3764, children: &[c(14, 1, 0, 0), c(5, 3, 1, 0), c(5, 5, 1, 2), c(5, 1, 1, 8), c(16, 0, 2, 0), c(16, 2, 2, 2), c(16, 8, 2, 8)] },
    // The diamond: a type 1 pentagon, a star at its 0° tip, a boat at
    // the other.
    Class { value: 5, shape: Shape::Diamond, reach: 0.9511, children: &[c(5, 8, 4, 5), c(13, 6, 5, 0), c(16, 5, 5, 5)] },
];

/// Levels of at most this many: beyond φ^(2·MAX_LEVEL) ≈ 10¹⁸ points read 0.
const MAX_LEVEL: i32 = 44;

#[derive(Clone, Copy)]
struct Piece {
    class: u8,
    turn: u8,
    centre: DVec2,
}

#[inline]
fn unit(turn: u8) -> DVec2 {
    DVec2::from(UNIT_36[turn as usize % 10])
}

impl Piece {
    /// `p` in the tile's frame (unit size).
    #[inline]
    fn local(&self, p: DVec2) -> DVec2 {
        let u = unit(self.turn);
        let d = p - self.centre;
        DVec2::new(d.x * u.x + d.y * u.y, d.y * u.x - d.x * u.y)
    }
}

/// The star's kite around the tip nearest `q` (tips at 0°, 72°, ...):
/// `q` turned into that kite's frame.
#[inline]
fn kite(q: DVec2) -> (usize, DVec2) {
    let mut best = (0, f64::NEG_INFINITY);
    for k in 0..5 {
        let d = q.dot(DVec2::from(UNIT_36[2 * k]));
        if d > best.1 {
            best = (k, d);
        }
    }
    let u = DVec2::from(UNIT_36[2 * best.0]);
    (
        best.0,
        DVec2::new(q.x * u.x + q.y * u.y, q.y * u.x - q.x * u.y),
    )
}

/// Signed distance to the two edge lines of a star's kite along 0°
/// (positive inside).
#[inline]
fn kite_depth(q: DVec2) -> f64 {
    let n = DVec2::from(UNIT_36[2]);
    let a = STAR_LINE - (q.x * n.x + q.y * n.y);
    let b = STAR_LINE - (q.x * n.x - q.y * n.y);
    a.min(b)
}

fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// How deep `q` (tile frame) lies inside the shape: the signed distance
/// to its boundary (positive inside; for stars and boats to the kite
/// lines of the point's kite).
fn depth(shape: Shape, q: DVec2) -> f64 {
    match shape {
        Shape::Pentagon => {
            let mut d = f64::INFINITY;
            for k in 0..5 {
                d = d.min(PENTAGON_IN - q.dot(DVec2::from(UNIT_36[2 * k + 1])));
            }
            d
        }
        Shape::Star => kite_depth(kite(q).1),
        Shape::Boat => {
            let (k, r) = kite(q);
            if k <= 1 || k == 4 {
                kite_depth(r)
            } else {
                q.x - BOAT_BACK
            }
        }
        Shape::Diamond => {
            DIAMOND_LONG * DIAMOND_SHORT - (q.x.abs() * DIAMOND_SHORT + q.y.abs() * DIAMOND_LONG)
        }
    }
}

/// The distance that the bevel reads (see the module comment).
fn bevel_distance(shape: Shape, q: DVec2) -> f64 {
    match shape {
        Shape::Boat => {
            let at = |k: usize, r: f64| DVec2::from(UNIT_36[k % 10]) * r;
            let corners = [
                at(0, STAR_TIP),
                at(1, R / 1.618_033_988_749_895),
                at(2, STAR_TIP),
                at(3, R / 1.618_033_988_749_895),
                at(7, R / 1.618_033_988_749_895),
                at(8, STAR_TIP),
                at(9, R / 1.618_033_988_749_895),
            ];
            let mut d = f64::INFINITY;
            for i in 0..7 {
                d = d.min(segment_distance(q, corners[i], corners[(i + 1) % 7]));
            }
            let (k, r) = kite(q);
            if k <= 1 || k == 4 {
                d = d.min(kite_depth(r));
            }
            d
        }
        _ => depth(shape, q),
    }
}

/// Tiles kept a level at most: 5 are seen (3.4 on average without the
/// child masks, 2.6 with them).
const CAPACITY: usize = 16;

/// Side of the grid of `ChildMasks`, in cells.
const GRID: usize = 32;
/// The grid covers ±`GRID_HALF` child sizes around a parent's centre:
/// more than the parent's reach (at most 1.3764 φ² = 3.604).
const GRID_HALF: f64 = 3.7;
const CELL: f64 = 2.0 * GRID_HALF / GRID as f64;
/// How much bigger than the descendants' discs a cell's children are
/// taken to be, in child sizes: far more than the rounding of a point's
/// frame below `FAR`.
const MARGIN: f64 = 1e-3;
/// Beyond this distance from the origin `locate` tries every child.
const FAR: f64 = 1e8;
/// How many levels below a child its descendants' discs are taken to
/// bound the region it covers.
const REFINE: u32 = 2;

/// Which children of a tile can hold points of each cell of a grid over
/// the tile's frame (in child sizes): bit `k` for `children[k]`, set where
/// the discs of the child's descendants `REFINE` levels down (which hold
/// all of its descendants) come within `MARGIN` of the cell. Only a hint
/// for `locate`, which still tests each child it tries against its own
/// disc: a child left out could never hold the point, so the tile found
/// and the order of the candidates, hence the value, are the same as when
/// every child is tried, but far fewer are.
struct ChildMasks {
    cells: Vec<[u16; GRID * GRID]>,
}

impl ChildMasks {
    fn get() -> &'static ChildMasks {
        static MASKS: OnceLock<ChildMasks> = OnceLock::new();
        MASKS.get_or_init(ChildMasks::new)
    }

    fn new() -> Self {
        let mut cells = vec![[0u16; GRID * GRID]; CLASSES.len()];
        for (class, mask) in CLASSES.iter().zip(&mut cells) {
            for (k, child) in class.children.iter().enumerate() {
                let tile = Piece {
                    class: child.class,
                    turn: child.turn,
                    centre: DVec2::from(UNIT_36[child.dir as usize]) * DIST[child.dist as usize],
                };
                mark(mask, 1 << k, tile, 1.0, REFINE);
            }
        }
        ChildMasks { cells }
    }

    /// The children of a tile of class `class` that may hold the point at
    /// `q` of its frame (in child sizes), and how far (in child sizes) `q`
    /// may move with the same answer (0 off the grid).
    #[inline]
    fn at(&self, class: u8, q: DVec2) -> (u16, f64) {
        let x = (q.x + GRID_HALF) * (1.0 / CELL);
        let y = (q.y + GRID_HALF) * (1.0 / CELL);
        if x >= 0.0 && y >= 0.0 && x < GRID as f64 && y < GRID as f64 {
            // Truncation is `floor` here, and needs no call into libm.
            let (i, j) = (x as usize, y as usize);
            let (fx, fy) = (x - i as f64, y - j as f64);
            let slack = fx.min(1.0 - fx).min(fy.min(1.0 - fy)) * CELL;
            let mask = self.cells[class as usize][j * GRID + i];
            (mask, slack)
        } else {
            ((1u16 << CLASSES[class as usize].children.len()) - 1, 0.0)
        }
    }
}

/// Sets `bit` in the cells of `mask` near the discs of the descendants
/// `levels` down of `tile` (of size `size`).
fn mark(mask: &mut [u16; GRID * GRID], bit: u16, tile: Piece, size: f64, levels: u32) {
    let class = &CLASSES[tile.class as usize];
    if levels > 0 {
        for child in class.children {
            let child = Piece {
                class: child.class,
                turn: (tile.turn + child.turn) % 10,
                centre: tile.centre
                    + unit(tile.turn + child.dir) * (DIST[child.dist as usize] * size / PHI2),
            };
            mark(mask, bit, child, size / PHI2, levels - 1);
        }
        return;
    }
    let centre = tile.centre;
    let r = class.reach * size + MARGIN;
    let cell_range = |c: f64| {
        let lo = ((c - r + GRID_HALF) / CELL).max(0.0) as usize;
        let hi = ((c + r + GRID_HALF) / CELL).min(GRID as f64 - 1.0) as usize;
        lo..=hi
    };
    for j in cell_range(centre.y) {
        for i in cell_range(centre.x) {
            let lo = DVec2::new(i as f64, j as f64) * CELL - GRID_HALF;
            let nearest = centre.clamp(lo, lo + CELL);
            if nearest.distance_squared(centre) <= r * r {
                mask[j * GRID + i] |= bit;
            }
        }
    }
}

/// The number of levels of the walk for a point `r` from the origin and
/// the size of the pentagon it starts from.
fn top(r: f64) -> (usize, f64) {
    let mut level = 0;
    let mut size = 1.0;
    while 0.5 * size < r && level < MAX_LEVEL {
        level += 1;
        size *= PHI2;
    }
    (level as usize + 1, size * PHI2)
}

/// The pentagon at the origin that a walk of `levels` levels starts from:
/// it is its own centre child, turned by 36°.
fn root(levels: usize) -> Piece {
    Piece {
        class: ORIGIN as u8,
        turn: ((levels + 1) % 2) as u8,
        centre: DVec2::ZERO,
    }
}

/// One level of the walk: the children of `parents` (of size `size`)
/// that may hold `p`, into `out`; returns how many, and how far `p` may
/// move with the same children kept (every test made comes out the same
/// there).
fn step(
    parents: &[Piece],
    size: f64,
    p: DVec2,
    masks: Option<&ChildMasks>,
    out: &mut [Piece; CAPACITY],
) -> (usize, f64) {
    let inv_size = 1.0 / size;
    let tol = 1e-6 * size;
    let mut slack = f64::INFINITY;
    let mut n = 0;
    for parent in parents {
        let children = CLASSES[parent.class as usize].children;
        let mut candidates = match masks {
            Some(masks) => {
                let (mask, cell_slack) = masks.at(parent.class, parent.local(p) * inv_size);
                slack = slack.min(cell_slack * size);
                mask
            }
            None => (1u16 << children.len()) - 1,
        };
        while candidates != 0 {
            let child = &children[candidates.trailing_zeros() as usize];
            candidates &= candidates - 1;
            let class = &CLASSES[child.class as usize];
            let v = unit(parent.turn + child.dir) * (DIST[child.dist as usize] * size);
            let centre = parent.centre + v;
            let (d, reach) = (p.distance(centre), class.reach * size * (1.0 + 1e-9));
            slack = slack.min((d - reach).abs());
            if d > reach {
                continue;
            }
            if out[..n]
                .iter()
                .any(|q| q.centre.distance_squared(centre) < tol * tol)
            {
                continue;
            }
            if n < CAPACITY {
                out[n] = Piece {
                    class: child.class,
                    turn: (parent.turn + child.turn) % 10,
                    centre,
                };
                n += 1;
            }
        }
    }
    // Far more than the rounding of the distances and frames compared.
    (n, slack - 1e-9 * size)
}

/// Of the tiles left at the last level, the one `p` lies deepest in.
fn deepest(tiles: &[Piece], p: DVec2) -> Option<Piece> {
    let mut best: Option<(Piece, f64)> = None;
    for t in tiles {
        let d = depth(CLASSES[t.class as usize].shape, t.local(p));
        if best.is_none_or(|(_, b)| d > b) {
            best = Some((*t, d));
        }
    }
    best.map(|(t, _)| t)
}

/// The tile that holds `p`, or none beyond the deepest level.
fn locate(p: DVec2) -> Option<Piece> {
    let r = p.length();
    if r > FAR {
        // Far out, rounding in the frames of the small tiles outgrows
        // the margin of the child masks: there every child is tried.
        return locate_with(p, false);
    }
    WALK.with_borrow_mut(|walk| walk.locate(p, r))
}

/// `locate` without the walk of the last point, trying every child of each
/// tile kept if `every_child` (or beyond `FAR`) instead of those its child
/// masks name.
fn locate_with(p: DVec2, every_child: bool) -> Option<Piece> {
    let r = p.length();
    let (levels, mut size) = top(r);
    let masks = (!every_child && r <= FAR).then(ChildMasks::get);
    let root = root(levels);
    let [mut now, mut next] = [&mut [root; CAPACITY], &mut [root; CAPACITY]];
    let mut count = 1;
    for _ in 0..levels {
        size /= PHI2;
        let (n, _) = step(&now[..count], size, p, masks, next);
        if n == 0 {
            return None;
        }
        std::mem::swap(&mut now, &mut next);
        count = n;
    }
    deepest(&now[..count], p)
}

/// The levels of the walk to one point, kept per thread for the next:
/// points of a pattern come in runs of close ones (neighbouring pixels and
/// samples), and a level whose tests all come out the same for the next
/// point holds the same tiles, so the walk to that point starts below the
/// deepest such level. Every tile it then keeps and the one it finds are
/// those of a walk from the top, to the bit, whatever points came before.
struct Walk {
    /// Levels of the walk stored (0: none); a point with another number
    /// of levels starts from the top.
    levels: usize,
    steps: [Step; MAX_LEVEL as usize + 1],
}

#[derive(Clone, Copy)]
struct Step {
    /// The size of the level's tiles.
    size: f64,
    /// The point that the level was made for, and the square of the
    /// distance from it within which its tests all come out the same
    /// (negative where none may be skipped).
    point: DVec2,
    slack2: f64,
    count: usize,
    tiles: [Piece; CAPACITY],
}

thread_local! {
    static WALK: std::cell::RefCell<Box<Walk>> = std::cell::RefCell::new(Box::new(Walk {
        levels: 0,
        steps: [Step {
            size: 0.0,
            point: DVec2::ZERO,
            slack2: -1.0,
            count: 0,
            tiles: [root(0); CAPACITY],
        }; MAX_LEVEL as usize + 1],
    }));
}

impl Walk {
    /// `locate` for a point `r` (at most `FAR`) from the origin.
    fn locate(&mut self, p: DVec2, r: f64) -> Option<Piece> {
        let (levels, root_size) = top(r);
        let mut start = 0;
        if self.levels == levels {
            while start < levels
                && self.steps[start].point.distance_squared(p) < self.steps[start].slack2
            {
                start += 1;
            }
        } else {
            self.levels = levels;
        }
        let masks = Some(ChildMasks::get());
        let root = [root(levels)];
        for i in start..levels {
            let (done, rest) = self.steps.split_at_mut(i);
            let (parents, size) = match done.last() {
                Some(parent) => (&parent.tiles[..parent.count], parent.size),
                None => (&root[..], root_size),
            };
            let step_now = &mut rest[0];
            step_now.size = size / PHI2;
            let (n, slack) = step(parents, step_now.size, p, masks, &mut step_now.tiles);
            step_now.point = p;
            step_now.count = n;
            step_now.slack2 = if slack > 0.0 && n > 0 {
                slack * slack
            } else {
                -1.0
            };
            if n == 0 {
                return None;
            }
        }
        let last = &self.steps[levels - 1];
        deepest(&last.tiles[..last.count], p)
    }
}

/// Tiling 25 at a point of the x-z plane.
pub fn pentagons(p: DVec2) -> f64 {
    if !p.is_finite() {
        return 0.0;
    }
    let Some(tile) = locate(p) else {
        return 0.0;
    };
    let class = &CLASSES[tile.class as usize];
    let d = bevel_distance(class.shape, tile.local(p));
    let bevel = (1.0 - d * INV_BEVEL).max(0.0);
    ((f64::from(class.value) + bevel) / 6.0).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift;

    fn check(data: &str, columns: (usize, usize, usize)) -> usize {
        let mut n = 0;
        for line in data.lines() {
            let r: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let p = DVec2::new(r[columns.0], r[columns.1]);
            let (got, want) = (pentagons(p), r[columns.2]);
            // POV-Ray's colour map is single precision: its values are up to
            // 1.1e-6 off.
            assert!(
                (got - want).abs() < 2e-6,
                "tiling 25 at {p}: {got} vs {want}"
            );
            n += 1;
        }
        n
    }

    /// `testdata/penrose.txt`: POV-Ray 3.7's tiling 25 at random points
    /// out to 10⁵ (single precision there).
    #[test]
    fn pentagons_match_povray_at_random_points() {
        assert_eq!(
            check(include_str!("../testdata/penrose.txt"), (0, 2, 3)),
            200
        );
    }

    /// `testdata/pentagons.txt`: polar grids over two stars and two boats
    /// (near the origin and near (12345, −6789)), where the bevel follows
    /// the kites' edge lines past the concave corners.
    #[test]
    fn stars_and_boats_bevel_as_povray() {
        assert_eq!(
            check(include_str!("../testdata/pentagons.txt"), (0, 1, 2)),
            1008
        );
    }

    /// The same tile, to the bit (or no tile on both sides).
    fn same_piece(a: Option<Piece>, b: Option<Piece>) -> bool {
        match (a, b) {
            (Some(a), Some(b)) => {
                a.class == b.class
                    && a.turn == b.turn
                    && a.centre.x.to_bits() == b.centre.x.to_bits()
                    && a.centre.y.to_bits() == b.centre.y.to_bits()
            }
            (None, None) => true,
            _ => false,
        }
    }

    /// The child masks only skip children that cannot hold the point: the
    /// tile found is the same, to the bit, as when every child is tried,
    /// at random points out to beyond `FAR` and on the mirror lines.
    #[test]
    fn child_masks_change_no_tile() {
        let mut random = xorshift(0x2545_f491_4f6c_dd1d);
        for i in 0..20_000 {
            let r = 10f64.powf(-2.0 + 11.0 * random());
            let turn = if i % 4 == 0 {
                // On a mirror line of the tiling.
                std::f64::consts::PI / 5.0 * (random() * 10.0).floor()
            } else {
                std::f64::consts::TAU * random()
            };
            let p = DVec2::from_angle(turn) * r;
            assert!(same_piece(locate(p), locate_with(p, true)), "at {p}");
        }
    }

    /// Runs of close points, as neighbouring pixels and samples give, from
    /// the walk kept per thread find the same tiles as walks from the top
    /// trying every child.
    #[test]
    fn walks_from_the_last_point_change_no_tile() {
        let mut random = xorshift(0x9e37_79b9_7f4a_7c15);
        let (mut skipped, mut levels) = (0, 0);
        for _ in 0..200 {
            let r = 10f64.powf(-1.0 + 9.0 * random());
            let mut p = DVec2::from_angle(std::f64::consts::TAU * random()) * r;
            let step = 10f64.powf(-6.0 + 6.0 * random());
            for _ in 0..100 {
                p += DVec2::new(random() - 0.5, random() - 0.5) * step;
                let got = locate(p);
                WALK.with_borrow(|walk| {
                    let steps = &walk.steps[..walk.levels];
                    skipped += steps.iter().filter(|s| s.point != p).count();
                    levels += steps.len();
                });
                let want = locate_with(p, true);
                assert!(same_piece(got, want), "at {p}");
            }
        }
        // Most levels are skipped.
        assert!(2 * skipped > levels, "{skipped} of {levels} levels skipped");
    }

    #[test]
    fn children_cover_their_parent_once() {
        // Every class's children tile the parent (scale φ²) without gaps
        // or overlaps: test a grid of points of each parent.
        for (i, class) in CLASSES.iter().enumerate() {
            let mut inside = 0;
            for a in -40..=40 {
                for b in -40..=40 {
                    let p = DVec2::new(a as f64, b as f64) * (0.09 * PHI2 / 2.6)
                        + DVec2::new(1e-3, 2e-3);
                    if depth(class.shape, p / PHI2) <= 1e-9 {
                        continue;
                    }
                    inside += 1;
                    let holders = class
                        .children
                        .iter()
                        .filter(|c| {
                            let child = Piece {
                                class: c.class,
                                turn: c.turn,
                                centre: DVec2::from(UNIT_36[c.dir as usize])
                                    * DIST[c.dist as usize],
                            };
                            let d = depth(CLASSES[c.class as usize].shape, child.local(p));
                            d > 1e-9
                        })
                        .count();
                    let on_edge = class.children.iter().any(|c| {
                        let child = Piece {
                            class: c.class,
                            turn: c.turn,
                            centre: DVec2::from(UNIT_36[c.dir as usize]) * DIST[c.dist as usize],
                        };
                        depth(CLASSES[c.class as usize].shape, child.local(p)).abs() < 1e-9
                    });
                    assert!(
                        holders == 1 || on_edge,
                        "class {i} at {p}: {holders} children"
                    );
                }
            }
            assert!(inside > 100, "class {i}");
        }
    }

    #[test]
    fn five_fold_symmetric_with_a_pentagon_at_the_origin() {
        let turn = DVec2::from_angle(72f64.to_radians());
        for p in [
            DVec2::new(3.3, 1.7),
            DVec2::new(-41.2, 17.9),
            DVec2::new(610.3, -95.1),
        ] {
            assert!((pentagons(p) - pentagons(turn.rotate(p))).abs() < 1e-9);
            let mirror = DVec2::new(p.x, -p.y);
            assert!((pentagons(p) - pentagons(mirror)).abs() < 1e-9);
        }
        // A type 0 pentagon at the origin, flat inside, a corner at 180°.
        assert_eq!(pentagons(DVec2::ZERO), 0.0);
        assert!(pentagons(DVec2::new(-0.84, 0.0)) > 0.9 / 6.0);
        assert!(pentagons(DVec2::new(0.60, 0.0)) < 0.8 / 6.0);
        assert_eq!(pentagons(DVec2::new(f64::NAN, 0.0)), 0.0);
    }
}
