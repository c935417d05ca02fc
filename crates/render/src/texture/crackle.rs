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
#[inline]
pub fn feature_point(c: DVec3) -> DVec3 {
    c + cell_offset(c.x as i64, c.y as i64, c.z as i64)
}

/// `(r[h], r[h+1], r[h+2]) / 2³²` for the lattice hash `h` of the integer
/// cell `(x, y, z)`: the feature point's place in its cell, each component
/// in [0, 1). The turbulence of repeated black holes reads it too.
#[inline]
pub fn cell_offset(x: i64, y: i64, z: i64) -> DVec3 {
    let h = cell_hash(x, y, z);
    DVec3::new(r(h), r(h + 1), r(h + 2))
}

/// Crackle: `form` weighs the distances to the nearest three feature
/// points of the 27 cells around `p` under the Minkowski `metric`;
/// `offset` acts as a fourth coordinate of every distance (measured:
/// `(Σ|dᵢ|ᵐ + |offset|ᵐ)^(1/m)`); `solid` reads the noise at the nearest
/// feature point.
pub fn crackle(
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
    // Measured: the value is clamped to [0, 1] (a far F1 under metric 1
    // reads 1, not a wrapped value).
    (form.x * d[0] + form.y * d[1] + form.z * d[2]).clamp(0.0, 1.0)
}
