//! `height_field { [png|tga|pgm|ppm|...] "file" | function W, H { f }
//! [smooth] [water_level 0] }`: the unit square of the x-z plane raised to
//! heights from 0 to 1 read from an image (or sampled from a function), one
//! grid point per pixel, each square of four points split into two
//! triangles (2·(W-1)·(H-1) for a W×H image).
//!
//! Heights, as POV-Ray reads them: the palette index of palette images, the
//! grey value of grey images, and for colour images the red and green bytes
//! as the high and low bytes of a 16-bit number (the TGA/PPM height
//! convention). Pixel (column i, row j from the top) lies at x = i/(W-1),
//! z = 1 - j/(H-1): the image seen from above, its top at the far side
//! (checked with `povray`). A function gives the height at (x, z) as
//! f(x, 1 - z, 0), as if it were drawn into such an image, quantized to 16
//! bits as POV-Ray does (see `function_height`; also measured). `smooth` gives
//! the triangles normals interpolated from the grid's slopes;
//! `water_level` drops the triangles below it. Inside is under the surface,
//! at any depth (measured with inside() in `povray`).
//!
//! Rays walk the grid instead of a triangle hierarchy: a 2-D DDA over
//! blocks of 8×8 squares, then over the squares of each block whose height
//! range the ray's height range meets there, testing each square's two
//! triangles, nearest first, so the walk stops at the first square past the
//! nearest hit.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use super::triangle::{interpolate_normal, intersect_triangle};
use super::LocalHit;
use crate::math::{Aabb, Ray};
use crate::texture::image::Image;

/// Squares per side of a block of the coarse walk.
const BLOCK: usize = 8;

#[derive(Clone, Debug)]
pub struct HeightField {
    width: usize,
    depth: usize,
    heights: Vec<f64>,
    /// Per grid point, the smooth normal (empty without `smooth`).
    normals: Vec<DVec3>,
    water_level: f64,
    /// Per square (row-major, (width-1)·(depth-1)), the heights it spans;
    /// empty (lo > hi) when water_level drops both its triangles.
    square_range: Vec<(f64, f64)>,
    /// The same per block of BLOCK×BLOCK squares.
    block_range: Vec<(f64, f64)>,
    blocks: (usize, usize),
    bounds: Aabb,
}

/// `n` as a float: the same value as `n as f64` for any grid size, in one
/// instruction (an unsigned 64-bit conversion takes six on x86-64, and the
/// walk converts a cell index at every step).
#[inline]
fn float(n: usize) -> f64 {
    n as i64 as f64
}

/// The lesser of two floats in one instruction: `f64::min`'s care for NaN
/// costs the walk's every step several more, and no NaN reaches it (the
/// ray met the field's box).
#[inline]
fn least(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The ray's parameter interval in each cell of a grid over the x-z plane
/// (cells `size` wide from 0, columns `is`, rows `js`), visited in order
/// along the ray from t0 to t1 until `visit` returns false. At a corner
/// both side cells are visited (one with an empty interval), so no cell the
/// ray touches is skipped. A boundary's t is computed again only when the
/// walk crosses it.
#[allow(clippy::too_many_arguments)]
#[inline]
fn walk(
    o: DVec3,
    d: DVec3,
    size: DVec2,
    is: (usize, usize),
    js: (usize, usize),
    t0: f64,
    t1: f64,
    mut visit: impl FnMut(usize, usize, f64, f64) -> bool,
) {
    if is.0 >= is.1 || js.0 >= js.1 {
        return;
    }
    let p = o + d * t0;
    // floor(x / s) when it lies in the range, clamped to it: floor(k) >
    // r.0 exactly when k >= r.0 + 1, and then `as` truncates as floor
    // would (k is positive), with no call to floor.
    let cell = |x: f64, s: f64, r: (usize, usize)| {
        let k = x / s;
        if k >= float(r.0 + 1) {
            (k as usize).min(r.1 - 1)
        } else {
            r.0
        }
    };
    let (mut i, mut j) = (cell(p.x, size.x, is), cell(p.z, size.y, js));
    let bound_x = |i: usize| {
        if d.x > 0.0 {
            (float(i + 1) * size.x - o.x) / d.x
        } else if d.x < 0.0 {
            (float(i) * size.x - o.x) / d.x
        } else {
            f64::INFINITY
        }
    };
    let bound_z = |j: usize| {
        if d.z > 0.0 {
            (float(j + 1) * size.y - o.z) / d.z
        } else if d.z < 0.0 {
            (float(j) * size.y - o.z) / d.z
        } else {
            f64::INFINITY
        }
    };
    let (mut tx, mut tz) = (bound_x(i), bound_z(j));
    let mut ta = t0;
    loop {
        let tb = least(least(tz, tx), t1);
        let tb = if tb < ta { ta } else { tb };
        if !visit(i, j, ta, tb) || tb >= t1 {
            return;
        }
        if tx <= tz {
            if d.x > 0.0 && i + 1 < is.1 {
                i += 1;
            } else if d.x < 0.0 && i > is.0 {
                i -= 1;
            } else {
                return;
            }
            tx = bound_x(i);
        } else {
            if d.z > 0.0 && j + 1 < js.1 {
                j += 1;
            } else if d.z < 0.0 && j > js.0 {
                j -= 1;
            } else {
                return;
            }
            tz = bound_z(j);
        }
        ta = tb;
    }
}

/// The height POV-Ray gives a grid point of `height_field { function W, H
/// { f } }` whose function reads `v` (measured with `trace` in `povray`):
/// `v·65535` truncated to an integer, kept to its low 16 bits (so 1.5 wraps
/// to about 0.5 and −0.5 to 0.5 as well), over 65536. A function's highest
/// point is thus 65535/65536, not the 1 of a white image.
fn function_height(v: f64) -> f64 {
    // `as` truncates toward zero and maps NaN to 0.
    ((v * 65535.0) as i64).rem_euclid(65536) as f64 / 65536.0
}

impl HeightField {
    /// Why an image height field could not be built: its image cannot be
    /// read or decoded (`None` for a function field, a missing file, which
    /// the front end has warned about, or a readable image). Called only
    /// when `new` gave `None`, so the image is decoded again only then.
    pub fn load_error(hf: &scene::HeightField) -> Option<crate::texture::image::ImageError> {
        let scene::HeightFieldSource::Image(path) = &hf.source else {
            return None;
        };
        match Image::load(path, Some(1.0)) {
            Err(crate::texture::image::ImageError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound =>
            {
                None
            }
            Err(e) => Some(e),
            Ok(_) => None,
        }
    }

    /// `None` when the image cannot be read (the front end has warned when
    /// the file was missing) or has fewer than 2×2 pixels.
    pub fn new(hf: &scene::HeightField) -> Option<HeightField> {
        let (width, depth, heights) = match &hf.source {
            scene::HeightFieldSource::Image(path) => 'image: {
                let img = Image::load(path, Some(1.0)).ok()?;
                if path.to_ascii_lowercase().ends_with(".pot") {
                    // Fractint's continuous potential: a palette GIF twice
                    // as wide as the field, high bytes on the left half and
                    // low bytes on the right.
                    let idx = img.indices.as_ref()?;
                    let half = img.width / 2;
                    let rows: Vec<f64> = idx
                        .chunks_exact(img.width)
                        .rev()
                        .flat_map(|row| {
                            (0..half).map(move |i| {
                                (f64::from(row[i]) * 256.0 + f64::from(row[i + half])) / 65535.0
                            })
                        })
                        .collect();
                    break 'image (half, img.height, rows);
                }
                let tga_like = {
                    let l = path.to_ascii_lowercase();
                    l.ends_with(".tga") || l.ends_with(".ppm")
                };
                let heights: Vec<f64> = match &img.indices {
                    Some(idx) => idx.iter().map(|&i| f64::from(i) / 255.0).collect(),
                    None => img
                        .pixels
                        .iter()
                        .map(|p| {
                            let gray = p[0] == p[1] && p[1] == p[2];
                            if gray && !tga_like {
                                f64::from(p[0])
                            } else {
                                let hi = (f64::from(p[0]) * 255.0).round();
                                let lo = (f64::from(p[1]) * 255.0).round();
                                (hi * 256.0 + lo) / 65535.0
                            }
                        })
                        .collect(),
                };
                // Rows from the image's bottom, so row j lies at z = j/(H-1).
                let rows: Vec<f64> = heights
                    .chunks_exact(img.width)
                    .rev()
                    .flatten()
                    .copied()
                    .collect();
                (img.width, img.height, rows)
            }
            scene::HeightFieldSource::Function {
                width,
                height,
                function,
            } => {
                let (w, h) = (*width as usize, *height as usize);
                // Each height is a pure function of its grid point, so the
                // rows are evaluated in parallel (the same values on any
                // thread count). A 500x500 pigment function is most of the
                // parse time of scenes that `trace()` such a field
                // (advanced/landscape.pov).
                let v: Vec<f64> = (0..h)
                    .into_par_iter()
                    .flat_map_iter(|j| {
                        let z = j as f64 / (h - 1) as f64;
                        (0..w).map(move |i| {
                            let x = i as f64 / (w - 1) as f64;
                            function_height(function.eval(&[x, 1.0 - z, 0.0]))
                        })
                    })
                    .collect();
                (w, h, v)
            }
        };
        if width < 2 || depth < 2 {
            return None;
        }
        let at = |i: usize, j: usize| heights[j * width + i];
        let point = |i: usize, j: usize| {
            DVec3::new(
                i as f64 / (width - 1) as f64,
                at(i, j),
                j as f64 / (depth - 1) as f64,
            )
        };
        let (sx, sz) = ((width - 1) as f64, (depth - 1) as f64);
        let mut normals = Vec::new();
        if hf.smooth {
            normals.reserve(width * depth);
            for j in 0..depth {
                for i in 0..width {
                    let (i0, i1) = (i.saturating_sub(1), (i + 1).min(width - 1));
                    let (j0, j1) = (j.saturating_sub(1), (j + 1).min(depth - 1));
                    let dx = (at(i1, j) - at(i0, j)) * sx / (i1 - i0) as f64;
                    let dz = (at(i, j1) - at(i, j0)) * sz / (j1 - j0) as f64;
                    normals.push(DVec3::new(-dx, 1.0, -dz));
                }
            }
        }
        let mut field = HeightField {
            width,
            depth,
            normals,
            water_level: hf.water_level,
            square_range: Vec::with_capacity((width - 1) * (depth - 1)),
            block_range: Vec::new(),
            blocks: ((width - 1).div_ceil(BLOCK), (depth - 1).div_ceil(BLOCK)),
            bounds: Aabb::EMPTY,
            heights: Vec::new(),
        };
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        field.block_range = vec![empty; field.blocks.0 * field.blocks.1];
        for j in 0..depth - 1 {
            for i in 0..width - 1 {
                let corners = [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
                let kept = field.triangles(i, j, &heights).iter().any(|t| t.is_some());
                let range = if kept {
                    let lo = corners.iter().fold(f64::INFINITY, |m, &h| m.min(h));
                    let hi = corners.iter().fold(f64::NEG_INFINITY, |m, &h| m.max(h));
                    field.bounds = field.bounds.union(Aabb::new(
                        point(i, j).with_y(lo),
                        point(i + 1, j + 1).with_y(hi),
                    ));
                    (lo, hi)
                } else {
                    empty
                };
                field.square_range.push(range);
                let b = &mut field.block_range[(j / BLOCK) * field.blocks.0 + i / BLOCK];
                *b = (b.0.min(range.0), b.1.max(range.1));
            }
        }
        field.heights = heights;
        (field.bounds != Aabb::EMPTY).then_some(field)
    }

    /// The grid points of the square's two triangles (a, b, c) and
    /// (b, d, c), a at (i, j), b at (i+1, j), c at (i, j+1), d at
    /// (i+1, j+1): split along the diagonal from (i+1, j) to (i, j+1), as
    /// POV-Ray splits them (measured from renders of a grid with one raised
    /// point, for image and function height fields alike); `None` for one
    /// that water_level drops.
    #[inline]
    fn triangles(&self, i: usize, j: usize, heights: &[f64]) -> [Option<[(usize, usize); 3]>; 2] {
        let (a, b, c, d) = ((i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1));
        [[a, b, c], [b, d, c]].map(|tri| {
            let low = tri
                .iter()
                .all(|&(i, j)| heights[j * self.width + i] <= self.water_level);
            (!(self.water_level > 0.0 && low)).then_some(tri)
        })
    }

    #[inline]
    fn point(&self, (i, j): (usize, usize)) -> DVec3 {
        DVec3::new(
            float(i) / float(self.width - 1),
            self.heights[j * self.width + i],
            float(j) / float(self.depth - 1),
        )
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Calls `hit` with every crossing of a triangle in `(t_min, t_max)`, in
    /// order of the squares along the ray, until it returns false. It gets
    /// the t at which the ray enters the next square as its bound.
    fn walk_hits(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut hit: impl FnMut(f64, [(usize, usize); 3], f64, f64) -> bool,
        mut past: impl FnMut(f64) -> bool,
    ) {
        let Some((t0, t1)) =
            self.bounds
                .padded(1e-9)
                .hit(ray.origin, ray.dir.recip(), t_min, t_max)
        else {
            return;
        };
        let (o, d) = (ray.origin, ray.dir);
        let squares = (self.width - 1, self.depth - 1);
        let cell = DVec2::new(1.0 / squares.0 as f64, 1.0 / squares.1 as f64);
        let block = cell * BLOCK as f64;
        // The rounding margin of the height test, for the largest height
        // the ray has in the box (y is linear in t, so at an end): once per
        // ray, not per cell.
        let pad = 1e-9 * (1.0 + (o.y + d.y * t0).abs().max((o.y + d.y * t1).abs()));
        let overlaps = |(lo, hi): (f64, f64), ta: f64, tb: f64| {
            let (ya, yb) = (o.y + d.y * ta, o.y + d.y * tb);
            let (y0, y1) = if ya < yb { (ya, yb) } else { (yb, ya) };
            y0 <= hi + pad && y1 >= lo - pad
        };
        let mut go_on = true;
        walk(
            o,
            d,
            block,
            (0, self.blocks.0),
            (0, self.blocks.1),
            t0,
            t1,
            |bi, bj, ta, tb| {
                if past(ta) {
                    return false;
                }
                if !overlaps(self.block_range[bj * self.blocks.0 + bi], ta, tb) {
                    return true;
                }
                let is = (bi * BLOCK, ((bi + 1) * BLOCK).min(squares.0));
                let js = (bj * BLOCK, ((bj + 1) * BLOCK).min(squares.1));
                walk(o, d, cell, is, js, ta, tb, |i, j, sa, sb| {
                    if past(sa) {
                        go_on = false;
                        return false;
                    }
                    if !overlaps(self.square_range[j * squares.0 + i], sa, sb) {
                        return true;
                    }
                    let (a, b, c, dd) = ((i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1));
                    let (pa, pb, pc, pd) =
                        (self.point(a), self.point(b), self.point(c), self.point(dd));
                    let water = self.water_level > 0.0;
                    for (tri, [p0, p1, p2]) in
                        [([a, b, c], [pa, pb, pc]), ([b, dd, c], [pb, pd, pc])]
                    {
                        if water && p0.y.max(p1.y).max(p2.y) <= self.water_level {
                            continue;
                        }
                        if let Some((t, b1, b2)) = intersect_triangle(ray, p0, p1, p2) {
                            if t > t_min && t < t_max && !hit(t, tri, b1, b2) {
                                go_on = false;
                                return false;
                            }
                        }
                    }
                    true
                });
                go_on
            },
        );
    }

    fn local_hit(&self, ray: &Ray, t: f64, tri: [(usize, usize); 3], b1: f64, b2: f64) -> LocalHit {
        let [a, b, c] = tri.map(|k| self.point(k));
        let flat = (c - a).cross(b - a);
        let normal = if self.normals.is_empty() {
            flat
        } else {
            let n = tri.map(|(i, j)| self.normals[j * self.width + i]);
            interpolate_normal(&n, b1, b2).unwrap_or(flat)
        };
        // uv is the point's x and z (POV-Ray's uv mapping of height fields).
        let p = ray.at(t);
        LocalHit::new(t, normal, DVec2::new(p.x, p.z))
    }

    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut best: Option<(f64, [(usize, usize); 3], f64, f64)> = None;
        let best_t = std::cell::Cell::new(f64::INFINITY);
        self.walk_hits(
            ray,
            t_min,
            t_max,
            |t, tri, b1, b2| {
                if t < best_t.get() {
                    best_t.set(t);
                    best = Some((t, tri, b1, b2));
                }
                true
            },
            // A square entered after the nearest hit holds no nearer one.
            |ta| ta > best_t.get() + 1e-12 * (1.0 + best_t.get().abs()),
        );
        best.map(|(t, tri, b1, b2)| self.local_hit(ray, t, tri, b1, b2))
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.walk_hits(
            ray,
            t_min,
            t_max,
            |t, tri, b1, b2| {
                out.push(self.local_hit(ray, t, tri, b1, b2));
                true
            },
            |_| false,
        );
    }

    /// Below the surface (on the same two triangles per square the surface
    /// uses) and above y = 0.
    /// Under the surface, within the unit square in x-z, however far down:
    /// `povray`'s inside() says so for points below y = 0 too.
    pub fn inside(&self, p: DVec3) -> bool {
        if !(0.0..=1.0).contains(&p.x) || !(0.0..=1.0).contains(&p.z) {
            return false;
        }
        let fx = p.x * (self.width - 1) as f64;
        let fz = p.z * (self.depth - 1) as f64;
        let i = (fx as usize).min(self.width - 2);
        let j = (fz as usize).min(self.depth - 2);
        let (u, v) = (fx - i as f64, fz - j as f64);
        let h = |i: usize, j: usize| self.heights[j * self.width + i];
        let (a, b, c, d) = (h(i, j), h(i + 1, j), h(i, j + 1), h(i + 1, j + 1));
        // Triangles (a, b, c) where u + v <= 1, (b, d, c) beyond.
        let y = if u + v <= 1.0 {
            a + (b - a) * u + (c - a) * v
        } else {
            d + (c - d) * (1.0 - u) + (b - d) * (1.0 - v)
        };
        p.y < y
    }
}

#[cfg(test)]
mod tests {
    use super::function_height;

    #[test]
    fn function_heights_are_quantized_as_povray() {
        // (function value, height trace() reports in POV-Ray 3.7.0.10)
        let measured = [
            (1.0, 0.999984741),
            (0.5, 0.499984741),
            (0.3, 0.299987793),
            (0.123456, 0.123443604),
            (0.000001, 0.0),
            (0.00002, 0.000015259),
            (1.5, 0.499969482),
            (-0.5, 0.500015259),
            (2.0, 0.999969482),
            (0.999999, 0.999969482),
        ];
        for (v, h) in measured {
            assert!(
                (function_height(v) - h).abs() < 1e-9,
                "{v}: {} vs {h}",
                function_height(v)
            );
        }
        assert_eq!(function_height(f64::NAN), 0.0);
    }
}
