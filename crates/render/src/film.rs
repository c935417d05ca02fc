//! The image: tiles traced in parallel, anti-aliased as POV-Ray does.
//!
//! Every sample position is a pure function of its pixel coordinates (and,
//! with jitter, of a hash of them), and every tile computes the neighbour
//! samples it needs itself, so the image is the same bytes on any number of
//! threads and in any tile order.
//!
//! - Method 1 (`+AM1`, adaptive, non-recursive): one ray through each pixel
//!   centre; within a 32×32 block, in raster order, a pixel whose centre
//!   differs from the final colour of its left or upper neighbour by more
//!   than the threshold (sum of absolute rgb differences) is super-sampled
//!   on a depth×depth grid, and so is that neighbour. Across the block edge
//!   (and the image edge) the pixel is compared with the centre samples of
//!   the pixels beyond it, on all four sides, and only it is refined. These
//!   rules were found by rendering test patterns with POV-Ray.
//!   The pixel is the mean
//!   of its centre sample and the grid (measured against POV-Ray: +R3 gives
//!   ten samples, the grid at (i + 0.5)/3). Colours are compared in
//!   anti-aliasing gamma space (see `differs`).
//! - Method 2 (`+AM2`, adaptive, recursive): rays at the pixel corners; while
//!   the corners of a (sub-)pixel differ by more than the threshold and the
//!   depth allows, it is split in four, at most `depth - 1` times (measured:
//!   POV-Ray's +R1 never splits, +R3 resolves quarter pixels).

use crate::trace::{Radiance, TraceContext, Tracer};
use glam::DVec3;
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntiAlias {
    pub threshold: f64,
    pub method: u32,
    pub depth: u32,
    /// Jitter amount (`+J`), 0 for none.
    pub jitter: f64,
}

impl Default for AntiAlias {
    fn default() -> Self {
        AntiAlias {
            threshold: 0.3,
            method: 1,
            depth: 3,
            jitter: 0.0,
        }
    }
}

/// Which part of the image to render, in pixels (end exclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

/// Linear RGBA pixels of a rendered window, row-major.
#[derive(Clone, Debug)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub window: Window,
    /// `[r, g, b, alpha]` for every pixel of the window.
    pub pixels: Vec<[f32; 4]>,
    pub rays: u64,
}

/// Tile size, and the block size of POV-Ray's anti-aliasing decisions
/// (POV-Ray 3.7's default `Render_Block_Size`): tiles are aligned to a
/// grid of this size from the image's top-left corner, whatever window is
/// rendered, so shards make the same decisions as a whole render.
pub const TILE: u32 = 32;

/// The tiles of a window in row-major order.
pub fn tiles(window: Window) -> Vec<Window> {
    let mut out = Vec::new();
    let t = TILE;
    let mut y = window.y0;
    while y < window.y1 {
        let mut x = window.x0;
        let y1 = ((y / t + 1) * t).min(window.y1);
        while x < window.x1 {
            let x1 = ((x / t + 1) * t).min(window.x1);
            out.push(Window {
                x0: x,
                y0: y,
                x1,
                y1,
            });
            x = x1;
        }
        y = y1;
    }
    out
}

/// A finished tile: its window and its pixels, row-major.
pub type TileResult = (Window, Vec<[f32; 4]>);

/// Renders `window` of a `width`×`height` image; `progress` is called with
/// the number of pixels finished after each tile.
pub fn render(
    tracer: &Tracer,
    width: u32,
    height: u32,
    window: Window,
    aa: Option<AntiAlias>,
    progress: &(dyn Fn(u64) + Sync),
) -> Film {
    let (done, rays) = render_tiles(tracer, &tiles(window), aa, &|tile, _| {
        progress(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as u64);
        true
    });
    assemble(width, height, window, &done, rays)
}

/// Renders the given tiles in parallel. `on_tile` sees each finished tile
/// and returns whether to go on; once it says stop, tiles not yet started
/// are skipped (an interrupted render). Returns the finished tiles in the
/// given order and the number of rays traced.
pub fn render_tiles(
    tracer: &Tracer,
    tiles: &[Window],
    aa: Option<AntiAlias>,
    on_tile: &(dyn Fn(Window, &[[f32; 4]]) -> bool + Sync),
) -> (Vec<TileResult>, u64) {
    let stop = std::sync::atomic::AtomicBool::new(false);
    // Method 1 compares pixels with the centre samples just beyond their
    // tile; those are the neighbouring tiles' own centre samples, so they
    // are shared instead of traced twice.
    let shared = match aa {
        Some(a) if a.method != 2 => CentreSamples::around(tiles),
        _ => None,
    };
    // A context serves the tiles of one rayon job in turn, keeping its
    // allocations (hit lists, the lens samples' vectors and map), which a
    // context per tile made anew: its caches change only speed, and the
    // lens samples are dropped between tiles, so each tile's pixels and
    // ray count are as a fresh context gives them.
    let results: Vec<Option<(TileResult, u64)>> = tiles
        .par_iter()
        .map_init(TraceContext::default, |ctx, tile| {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return None;
            }
            ctx.lens_samples.clear();
            let rays_before = ctx.rays;
            let px = match aa {
                Some(a) if a.method != 2 => {
                    render_tile_adaptive(tracer, *tile, a, shared.as_ref(), ctx)
                }
                _ => render_tile(tracer, *tile, aa, ctx),
            };
            if !on_tile(*tile, &px) {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            }
            Some(((*tile, px), ctx.rays - rays_before))
        })
        .collect();
    let mut rays = 0;
    let done = results
        .into_iter()
        .flatten()
        .map(|(t, r)| {
            rays += r;
            t
        })
        .collect();
    (done, rays)
}

/// Puts finished tiles together into the film of `window`; pixels of tiles
/// not given stay black and transparent.
pub fn assemble(width: u32, height: u32, window: Window, tiles: &[TileResult], rays: u64) -> Film {
    let ww = (window.x1 - window.x0) as usize;
    let mut pixels = vec![[0.0f32; 4]; ww * (window.y1 - window.y0) as usize];
    for (tile, px) in tiles {
        let tw = (tile.x1 - tile.x0) as usize;
        for (row, chunk) in px.chunks(tw).enumerate() {
            let y = (tile.y0 - window.y0) as usize + row;
            let x = (tile.x0 - window.x0) as usize;
            pixels[y * ww + x..y * ww + x + tw].copy_from_slice(chunk);
        }
    }
    Film {
        width,
        height,
        window,
        pixels,
        rays,
    }
}

/// Renders one tile; also usable on its own for resumable renders.
pub fn render_tile(
    tracer: &Tracer,
    tile: Window,
    aa: Option<AntiAlias>,
    ctx: &mut TraceContext,
) -> Vec<[f32; 4]> {
    match aa {
        None => {
            let mut out = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
            for y in tile.y0..tile.y1 {
                for x in tile.x0..tile.x1 {
                    out.push(to_pixel(
                        tracer.trace_pixel(x as f64 + 0.5, y as f64 + 0.5, ctx),
                        1.0,
                    ));
                }
            }
            out
        }
        Some(aa) if aa.method == 2 => render_tile_recursive(tracer, tile, aa, ctx),
        Some(aa) => render_tile_adaptive(tracer, tile, aa, None, ctx),
    }
}

/// The centre samples of method 1 that tiles share: the rows and columns
/// along tile edges (each tile's outer pixels and the ring just beyond it),
/// each traced once by whichever tile needs it first. A centre sample is a
/// pure function of its pixel (per-thread caches change only speed), so
/// sharing them changes no pixel and no ray count, whatever the thread
/// count or tile order. Only edge lines are kept, about an eighth of the
/// image, so the memory stays well below the film's.
struct CentreSamples {
    x0: i64,
    y0: i64,
    /// Per grid row (column): its index among the edge rows (columns), or
    /// `u32::MAX`.
    row_index: Vec<u32>,
    col_index: Vec<u32>,
    /// Edge rows, full width; then edge columns, full height, without the
    /// cells already in an edge row (never looked up there).
    rows: Vec<std::sync::OnceLock<Radiance>>,
    cols: Vec<std::sync::OnceLock<Radiance>>,
}

impl CentreSamples {
    /// `None` for no tiles.
    fn around(tiles: &[Window]) -> Option<Self> {
        let x0 = tiles.iter().map(|t| t.x0).min()? as i64 - 1;
        let y0 = tiles.iter().map(|t| t.y0).min()? as i64 - 1;
        let x1 = tiles.iter().map(|t| t.x1).max()? as i64 + 1;
        let y1 = tiles.iter().map(|t| t.y1).max()? as i64 + 1;
        let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
        let mut row_index = vec![u32::MAX; h];
        let mut col_index = vec![u32::MAX; w];
        for t in tiles {
            for y in [t.y0 as i64 - 1, t.y0 as i64, t.y1 as i64 - 1, t.y1 as i64] {
                row_index[(y - y0) as usize] = 0;
            }
            for x in [t.x0 as i64 - 1, t.x0 as i64, t.x1 as i64 - 1, t.x1 as i64] {
                col_index[(x - x0) as usize] = 0;
            }
        }
        let number = |index: &mut Vec<u32>| {
            let mut n = 0;
            for v in index.iter_mut().filter(|v| **v == 0) {
                *v = n;
                n += 1;
            }
            n as usize
        };
        let (n_rows, n_cols) = (number(&mut row_index), number(&mut col_index));
        let mut rows = Vec::new();
        rows.resize_with(n_rows * w, std::sync::OnceLock::new);
        let mut cols = Vec::new();
        cols.resize_with(n_cols * h, std::sync::OnceLock::new);
        Some(CentreSamples {
            x0,
            y0,
            row_index,
            col_index,
            rows,
            cols,
        })
    }

    /// The shared cell of pixel (`x`, `y`), if it lies on an edge line.
    fn cell(&self, x: i64, y: i64) -> Option<&std::sync::OnceLock<Radiance>> {
        let (cx, cy) = ((x - self.x0) as usize, (y - self.y0) as usize);
        let (w, h) = (self.col_index.len(), self.row_index.len());
        match (self.row_index.get(cy), self.col_index.get(cx)) {
            (Some(&r), Some(_)) if r != u32::MAX => Some(&self.rows[r as usize * w + cx]),
            (Some(_), Some(&c)) if c != u32::MAX => Some(&self.cols[c as usize * h + cy]),
            _ => None,
        }
    }

    fn get(&self, tracer: &Tracer, x: i64, y: i64, ctx: &mut TraceContext) -> Radiance {
        match self.cell(x, y) {
            Some(cell) => *cell.get_or_init(|| centre_sample(tracer, x, y, ctx)),
            None => centre_sample(tracer, x, y, ctx),
        }
    }

    fn is_shared(&self, x: i64, y: i64) -> bool {
        self.cell(x, y).is_some()
    }
}

fn centre_sample(tracer: &Tracer, x: i64, y: i64, ctx: &mut TraceContext) -> Radiance {
    tracer.trace_pixel(x as f64 + 0.5, y as f64 + 0.5, ctx)
}

fn to_pixel(r: Radiance, n: f64) -> [f32; 4] {
    let c = r.color / n;
    [
        c.x as f32,
        c.y as f32,
        c.z as f32,
        (1.0 - r.transparency / n).clamp(0.0, 1.0) as f32,
    ]
}

/// POV-Ray 3.7 compares samples after raising them to 1/`Antialias_Gamma`
/// (default 2.5), measured: grey 0.5 against 0.4 is supersampled at
/// threshold 0.15 but not 0.25 (0.194 apart in that space, 0.3 linearly).
const ANTIALIAS_GAMMA: f64 = 2.5;

/// Whether two samples differ by more than the threshold: the sum of the
/// absolute rgb differences, in anti-aliasing gamma space.
fn differs(a: &Radiance, b: &Radiance, threshold: f64) -> bool {
    differs_in_aa_space(aa_space(a.color), aa_space(b.color), threshold)
}

/// A colour in anti-aliasing gamma space.
fn aa_space(c: DVec3) -> DVec3 {
    c.clamp(DVec3::ZERO, DVec3::ONE).powf(1.0 / ANTIALIAS_GAMMA)
}

fn differs_in_aa_space(a: DVec3, b: DVec3, threshold: f64) -> bool {
    let d = (a - b).abs();
    d.x + d.y + d.z > threshold
}

/// A deterministic hash of a sample's coordinates to two numbers in [0, 1).
fn jitter_hash(x: u32, y: u32, i: u32) -> (f64, f64) {
    let mut h = (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ (i as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
    let mut next = || {
        h ^= h >> 33;
        h = h.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
        h ^= h >> 33;
        h = h.wrapping_mul(0xC4CE_B9FE_1A85_EC53);
        h ^= h >> 33;
        (h >> 11) as f64 / (1u64 << 53) as f64
    };
    (next(), next())
}

fn render_tile_adaptive(
    tracer: &Tracer,
    tile: Window,
    aa: AntiAlias,
    shared: Option<&CentreSamples>,
    ctx: &mut TraceContext,
) -> Vec<[f32; 4]> {
    // Centre samples of the tile plus a one-pixel border on every side,
    // also beyond the image edges (POV-Ray compares with those too). The
    // corners of the border are never compared, so they are not traced.
    let (bx0, by0) = (tile.x0 as i64 - 1, tile.y0 as i64 - 1);
    let (bx1, by1) = (tile.x1 as i64 + 1, tile.y1 as i64 + 1);
    let bw = (bx1 - bx0) as usize;
    let mut centre = Vec::with_capacity(bw * (by1 - by0) as usize);
    // Focal blur keeps the lens samples of the centre samples for the
    // supersamples of the same pixels (crate::focal_blur). Not those of
    // shared centre samples, which this tile may or may not be the one to
    // trace: its ray count stays a function of the tile alone.
    ctx.lens_samples.keep_all(true);
    for y in by0..by1 {
        for x in bx0..bx1 {
            let corner = (x == bx0 || x == bx1 - 1) && (y == by0 || y == by1 - 1);
            centre.push(if corner {
                Radiance::default()
            } else if let Some(s) = shared {
                let r = s.get(tracer, x, y, ctx);
                if s.is_shared(x, y) {
                    ctx.lens_samples.forget(x, y);
                }
                r
            } else {
                centre_sample(tracer, x, y, ctx)
            });
        }
    }
    // Colours are compared in anti-aliasing space; convert each sample once.
    let centre_aa: Vec<DVec3> = centre.iter().map(|r| aa_space(r.color)).collect();
    let at_index = |x: i64, y: i64| (y - by0) as usize * bw + (x - bx0) as usize;
    let at = |x: i64, y: i64| centre[at_index(x, y)];
    let at_aa = |x: i64, y: i64| centre_aa[at_index(x, y)];
    let tw = (tile.x1 - tile.x0) as usize;
    let idx = |x: u32, y: u32| (y - tile.y0) as usize * tw + (x - tile.x0) as usize;
    let mut fin: Vec<Radiance> = Vec::with_capacity(tw * (tile.y1 - tile.y0) as usize);
    let mut fin_aa: Vec<DVec3> = Vec::with_capacity(fin.capacity());
    let mut n_samples: Vec<u32> = Vec::with_capacity(fin.capacity());
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            fin.push(at(x as i64, y as i64));
            fin_aa.push(at_aa(x as i64, y as i64));
            n_samples.push(1);
        }
    }
    let supersample = |x: u32,
                       y: u32,
                       fin: &mut Vec<Radiance>,
                       fin_aa: &mut Vec<DVec3>,
                       n_samples: &mut Vec<u32>,
                       ctx: &mut TraceContext| {
        let i = idx(x, y);
        if n_samples[i] > 1 {
            return;
        }
        let n = aa.depth.max(1);
        let mut sum = fin[i];
        for j in 0..n {
            for k in 0..n {
                let (mut dx, mut dy) = ((k as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                if aa.jitter > 0.0 {
                    let (jx, jy) = jitter_hash(x, y, j * n + k);
                    dx += (jx - 0.5) * aa.jitter / n as f64;
                    dy += (jy - 0.5) * aa.jitter / n as f64;
                }
                let s = tracer.trace_pixel(x as f64 + dx, y as f64 + dy, ctx);
                sum.color += s.color;
                sum.transparency += s.transparency;
            }
        }
        let total = n * n + 1;
        fin[i] = Radiance {
            color: sum.color / total as f64,
            transparency: sum.transparency / total as f64,
        };
        fin_aa[i] = aa_space(fin[i].color);
        n_samples[i] = total;
    };
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            let (xi, yi) = (x as i64, y as i64);
            let c = at_aa(xi, yi);
            let mut refine = aa.threshold <= 0.0;
            for (nx, ny) in [(xi - 1, yi), (xi, yi - 1)] {
                let inside = nx >= tile.x0 as i64 && ny >= tile.y0 as i64;
                if inside {
                    if differs_in_aa_space(c, fin_aa[idx(nx as u32, ny as u32)], aa.threshold) {
                        refine = true;
                        supersample(
                            nx as u32,
                            ny as u32,
                            &mut fin,
                            &mut fin_aa,
                            &mut n_samples,
                            ctx,
                        );
                    }
                } else if differs_in_aa_space(c, at_aa(nx, ny), aa.threshold) {
                    refine = true;
                }
            }
            for (nx, ny, ok) in [
                (xi + 1, yi, x + 1 >= tile.x1),
                (xi, yi + 1, y + 1 >= tile.y1),
            ] {
                if ok && differs_in_aa_space(c, at_aa(nx, ny), aa.threshold) {
                    refine = true;
                }
            }
            if refine {
                supersample(x, y, &mut fin, &mut fin_aa, &mut n_samples, ctx);
            }
        }
    }
    ctx.lens_samples.keep_all(false);
    fin.into_iter().map(|r| to_pixel(r, 1.0)).collect()
}

fn render_tile_recursive(
    tracer: &Tracer,
    tile: Window,
    aa: AntiAlias,
    ctx: &mut TraceContext,
) -> Vec<[f32; 4]> {
    // Corner samples shared by the pixels of the tile.
    let cw = (tile.x1 - tile.x0 + 1) as usize;
    let mut corners = Vec::with_capacity(cw * (tile.y1 - tile.y0 + 1) as usize);
    for y in tile.y0..=tile.y1 {
        for x in tile.x0..=tile.x1 {
            corners.push(tracer.trace_pixel(x as f64, y as f64, ctx));
        }
    }
    let at = |x: u32, y: u32| corners[(y - tile.y0) as usize * cw + (x - tile.x0) as usize];
    let mut out = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            let c = [at(x, y), at(x + 1, y), at(x, y + 1), at(x + 1, y + 1)];
            // POV-Ray's `+Rn` splits a pixel at most n - 1 times with method 2
            // (measured on a horizontal edge at known sub-pixel heights: +R1
            // gives the corners' mean, +R3 resolves quarter pixels).
            let levels = aa.depth.saturating_sub(1);
            let r = subdivide(tracer, x as f64, y as f64, 1.0, c, levels, aa, ctx);
            out.push(to_pixel(r, 1.0));
        }
    }
    out
}

/// Averages a square of side `size` at (`x`, `y`) from its corner samples
/// `c` (top-left, top-right, bottom-left, bottom-right), splitting it while
/// the corners disagree.
#[allow(clippy::too_many_arguments)]
fn subdivide(
    tracer: &Tracer,
    x: f64,
    y: f64,
    size: f64,
    c: [Radiance; 4],
    depth: u32,
    aa: AntiAlias,
    ctx: &mut TraceContext,
) -> Radiance {
    let disagree = depth > 0
        && (aa.threshold <= 0.0
            || differs(&c[0], &c[1], aa.threshold)
            || differs(&c[0], &c[2], aa.threshold)
            || differs(&c[1], &c[3], aa.threshold)
            || differs(&c[2], &c[3], aa.threshold));
    if !disagree {
        let color = (c[0].color + c[1].color + c[2].color + c[3].color) * 0.25;
        let transparency =
            (c[0].transparency + c[1].transparency + c[2].transparency + c[3].transparency) * 0.25;
        return Radiance {
            color,
            transparency,
        };
    }
    let h = size * 0.5;
    let mut s = |sx: f64, sy: f64| tracer.trace_pixel(sx, sy, ctx);
    let top = s(x + h, y);
    let left = s(x, y + h);
    let mid = s(x + h, y + h);
    let right = s(x + size, y + h);
    let bottom = s(x + h, y + size);
    let q = [
        subdivide(tracer, x, y, h, [c[0], top, left, mid], depth - 1, aa, ctx),
        subdivide(
            tracer,
            x + h,
            y,
            h,
            [top, c[1], mid, right],
            depth - 1,
            aa,
            ctx,
        ),
        subdivide(
            tracer,
            x,
            y + h,
            h,
            [left, mid, c[2], bottom],
            depth - 1,
            aa,
            ctx,
        ),
        subdivide(
            tracer,
            x + h,
            y + h,
            h,
            [mid, right, bottom, c[3]],
            depth - 1,
            aa,
            ctx,
        ),
    ];
    Radiance {
        color: (q[0].color + q[1].color + q[2].color + q[3].color) * 0.25,
        transparency: (q[0].transparency
            + q[1].transparency
            + q[2].transparency
            + q[3].transparency)
            * 0.25,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_window_exactly_once() {
        let w = Window {
            x0: 3,
            y0: 5,
            x1: 100,
            y1: 77,
        };
        let mut area = 0;
        for t in tiles(w) {
            assert!(t.x0 >= w.x0 && t.x1 <= w.x1 && t.y0 >= w.y0 && t.y1 <= w.y1);
            area += (t.x1 - t.x0) * (t.y1 - t.y0);
        }
        assert_eq!(area, 97 * 72);
    }

    #[test]
    fn jitter_is_deterministic_and_in_range() {
        for i in 0..100 {
            let a = jitter_hash(i, 2 * i, 3);
            assert_eq!(a, jitter_hash(i, 2 * i, 3));
            assert!((0.0..1.0).contains(&a.0) && (0.0..1.0).contains(&a.1));
        }
    }
}
