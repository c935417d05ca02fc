//! Crackle and cells: POV-Ray 3.7's feature points, as measured.
//!
//! ```pov
//! pigment { crackle form <-1, 1, 0> metric 2 offset 0 color_map { ... } }
//! pigment { crackle solid }
//! pigment { cells }
//! ```
//!
//! Every unit cell `c` holds one feature point. The cell's lattice hash
//! `h = scene::noise::cell_hash(c)` (0..4096) indexes a fixed sequence of
//! 4098 unsigned 32-bit numbers `r`; the point is
//! `c + (r[h], r[h+1], r[h+2]) / 2³²` and `cells` reads `r[h] / 2³²`.
//! The sequence was measured from POV-Ray 3.7's output (docs/noise.md,
//! "Crackle and cells"), and is stored in `crackle_points.bin`
//! (little-endian).

use super::noise::{cell_hash, noise, NoiseGenerator};
use glam::DVec3;

static SEQUENCE: &[u8; 4098 * 4] = include_bytes!("crackle_points.bin");

#[inline]
fn r(i: usize) -> f64 {
    let b = &SEQUENCE[4 * i..4 * i + 4];
    u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64 * (1.0 / 4_294_967_296.0)
}

#[inline]
fn lattice(c: DVec3) -> usize {
    cell_hash(c.x as i64, c.y as i64, c.z as i64)
}

/// The `cells` value of the unit cell around `p`.
pub fn cells(p: DVec3) -> f64 {
    r(lattice(p.floor()))
}

/// The feature point of the unit cell whose lower corner is `c`.
#[inline(always)]
pub fn feature_point(c: DVec3) -> DVec3 {
    c + cell_offset(c.x as i64, c.y as i64, c.z as i64)
}

/// `(r[h], r[h+1], r[h+2]) / 2³²` for the lattice hash `h` of the integer
/// cell `(x, y, z)`: the feature point's place in its cell, each component
/// in [0, 1). The turbulence of repeated black holes reads it too.
#[inline(always)]
pub fn cell_offset(x: i64, y: i64, z: i64) -> DVec3 {
    let h = cell_hash(x, y, z);
    DVec3::new(r(h), r(h + 1), r(h + 2))
}

/// The 27 cells around a point's as offsets `(dx, dy, dz)` plus one
/// (indices into per-axis tables) with each one's place in the scan `dz`, `dy`, `dx` from -1 to 1 (the order that
/// decides which of equally near feature points is the nearest), the
/// point's own cell first, then those sharing a face, an edge, a corner
/// with it: nearer cells first, so that the farther ones are mostly
/// ruled out by [`crackle`]'s bound before their feature point is found.
const CELLS: [(u8, u8, u8, u8); 27] = {
    let mut cells = [(0, 0, 0, 0); 27];
    let mut n = 0;
    let mut sides = 0;
    while sides <= 3 {
        let mut at = 0;
        while at < 27 {
            let (i, j, k) = (at % 3, at / 3 % 3, at / 9);
            if (i != 1) as u8 + (j != 1) as u8 + (k != 1) as u8 == sides {
                cells[n] = (i as u8, j as u8, k as u8, at as u8);
                n += 1;
            }
            at += 1;
        }
        sides += 1;
    }
    cells
};

/// Crackle: `form` weighs the distances to the nearest three feature
/// points of the 27 cells around `p` under the Minkowski `metric`;
/// `offset` acts as a fourth coordinate of every distance (measured:
/// `(Σ|dᵢ|ᵐ + |offset|ᵐ)^(1/m)`); `solid` reads the noise at the nearest
/// feature point (of equally near ones, the first in the scan `dz`, `dy`,
/// `dx` from -1 to 1).
///
/// Metrics 1 and 2 search the cells nearest first ([`nearest_three`]);
/// other metrics scan them all ([`crackle_scan`]), as `powf` is not known
/// to be monotonic, which the search's bound needs.
pub fn crackle(
    p: DVec3,
    form: DVec3,
    metric: f64,
    offset: f64,
    solid: bool,
    generator: NoiseGenerator,
) -> f64 {
    if metric != 2.0 && metric != 1.0 {
        return crackle_scan(p, form, metric, offset, solid, generator);
    }
    let offset_m = offset.abs().powf(metric);
    let (d, nearest) = if metric == 2.0 {
        nearest_three::<true>(p, offset_m)
    } else {
        nearest_three::<false>(p, offset_m)
    };
    if solid {
        return noise(nearest, generator);
    }
    // Measured: the value is clamped to [0, 1] (a far F1 under metric 1
    // reads 1, not a wrapped value).
    (form.x * d[0] + form.y * d[1] + form.z * d[2]).clamp(0.0, 1.0)
}

/// The three smallest `distance`s from `p` to the feature points of the
/// 27 cells around it, in order, and the nearest point (of equally near
/// ones, the first in the scan), as [`crackle_scan`] finds them, for a
/// `distance` of the coordinate differences' magnitudes that is
/// increasing in each (metrics 1 and 2).
///
/// The cells are tried nearest first ([`CELLS`]), and one is skipped where
/// even the nearest place it could hold a point is farther than the third
/// distance found so far: that bound is `distance` of the gaps between `p`
/// and the cell's sides, which are at most the feature point's coordinate
/// differences (rounding is monotonic), so a skipped cell's point would be
/// farther still, and changes nothing. Not far from the origin, where
/// `base ± 1` may round.
#[inline(always)]
fn nearest_three<const EUCLID: bool>(p: DVec3, offset_m: f64) -> ([f64; 3], DVec3) {
    // Metric 2 (`EUCLID`) or 1, as crackle_scan computes them.
    let distance = |v: DVec3| {
        if EUCLID {
            (v.length_squared() + offset_m).sqrt()
        } else {
            v.x + v.y + v.z + offset_m
        }
    };
    let base = p.floor();
    let bounded = p.abs().max_element() < 1e15;
    // Per axis, the cells' lower corners below, around and above `p`
    // (`base + d`, as the scan adds them), and the gaps from `p` to those
    // cells (squared for metric 2: the bound is `distance` of the gaps,
    // whose squares `length_squared` would take).
    let corner = |b: f64| [b + -1.0, b + 0.0, b + 1.0];
    let gap = |b: f64, x: f64| {
        let g = [x - b, 0.0, (b + 1.0) - x];
        if EUCLID {
            g.map(|g| g * g)
        } else {
            g
        }
    };
    let (cx, cy, cz) = (corner(base.x), corner(base.y), corner(base.z));
    let (gx, gy, gz) = (gap(base.x, p.x), gap(base.y, p.y), gap(base.z, p.z));
    let mut d = [f64::INFINITY; 3];
    let mut nearest = base;
    let mut nearest_at = 0;
    for &(i, j, k, at) in &CELLS {
        let (i, j, k) = (i as usize, j as usize, k as usize);
        if bounded {
            let sum = gx[i] + gy[j] + gz[k] + offset_m;
            let bound = if EUCLID { sum.sqrt() } else { sum };
            if bound > d[2] {
                continue;
            }
        }
        let q = feature_point(DVec3::new(cx[i], cy[j], cz[k]));
        let dist = distance((q - p).abs());
        // `nearest` is only ever set by a distance below infinity, after
        // which `d[0]` is finite and `nearest_at` names it.
        if dist < d[0] || (dist == d[0] && at < nearest_at) {
            nearest = q;
            nearest_at = at;
        }
        if dist < d[0] {
            d = [dist, d[0], d[1]];
        } else if dist < d[1] {
            d = [d[0], dist, d[1]];
        } else if dist < d[2] {
            d[2] = dist;
        }
    }
    (d, nearest)
}

/// [`crackle`] by a scan of all 27 cells in order (which the search of
/// [`nearest_three`] matches bit for bit).
pub(crate) fn crackle_scan(
    p: DVec3,
    form: DVec3,
    metric: f64,
    offset: f64,
    solid: bool,
    generator: NoiseGenerator,
) -> f64 {
    let base = p.floor();
    let offset_m = offset.abs().powf(metric);
    let mut d = [f64::INFINITY; 3];
    let mut nearest = base;
    for dz in -1..=1 {
        for dy in -1..=1 {
            for dx in -1..=1 {
                let c = base + DVec3::new(dx as f64, dy as f64, dz as f64);
                let q = feature_point(c);
                let v = (q - p).abs();
                let dist = if metric == 2.0 {
                    (v.length_squared() + offset_m).sqrt()
                } else if metric == 1.0 {
                    v.x + v.y + v.z + offset_m
                } else {
                    (v.x.powf(metric) + v.y.powf(metric) + v.z.powf(metric) + offset_m)
                        .powf(1.0 / metric)
                };
                if dist < d[0] {
                    d = [dist, d[0], d[1]];
                    nearest = q;
                } else if dist < d[1] {
                    d = [d[0], dist, d[1]];
                } else if dist < d[2] {
                    d[2] = dist;
                }
            }
        }
    }
    if solid {
        return noise(nearest, generator);
    }
    (form.x * d[0] + form.y * d[1] + form.z * d[2]).clamp(0.0, 1.0)
}
