//! Images for `image_map`, `bump_map` and `image_pattern`: loading (PNG,
//! PPM/PGM, TGA), POV-Ray 3.7's gamma rules and the mapping of a point onto
//! the image.
//!
//! ```pov
//! pigment { image_map { png "wall.png" map_type 0 interpolate 2 once
//!                       filter all 0.5 transmit 2, 1.0 gamma 2.2 } }
//! normal  { bump_map  { tga "bumps.tga" bump_size 2 use_index } }
//! pigment { image_pattern { pgm "mask.pgm" } color_map { [0 Black] [1 White] } }
//! ```
//!
//! `map_type` 0 lays the image on the unit square of the x-y plane
//! (repeated unless `once`), 1 wraps it around a sphere, 2 around a
//! cylinder (y from 0 to 1), 5 around a torus (major radius 1).

use super::density::catmull_rom;
use glam::DVec3;
use scene::ImageMap;
use std::f64::consts::{PI, TAU};
use std::path::Path;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ImageError {
    #[error("cannot read image {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot decode image {path}: {message}")]
    Decode { path: String, message: String },
    /// `filter N, x` or `transmit N, x` in an image_map whose image has
    /// no palette (POV-Ray: a parse error).
    #[error(
        "image {path} has no palette, so 'filter' and 'transmit' cannot name its colours by index"
    )]
    NoPalette { path: String },
}

/// A decoded image: linear RGB with alpha, rows from the top. Palette
/// images keep their indices for per-index filter/transmit and `use_index`.
#[derive(Clone, Debug)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 4]>,
    pub indices: Option<Vec<u8>>,
    /// Whether the file has an alpha channel or a palette (whose entries
    /// may be transparent): `image_pattern`'s `use_alpha` reads it.
    pub alpha: bool,
    /// An 8-bit (or lower) greyscale PNG without alpha, whose values
    /// POV-Ray keeps as whole grey levels of the working space.
    pub grey8_png: bool,
}

/// The space image colours are loaded into (see [`Image::load_into`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum ImageSpace {
    /// Linear light (assumed_gamma 1).
    #[default]
    Linear,
    /// The working space of `assumed_gamma` g != 1.
    Gamma(f64),
    /// A scene declaring `#version` below 3.7: the file's values unchanged
    /// unless the map gives a `gamma`.
    Legacy,
}

impl ImageSpace {
    pub fn for_scene(assumed_gamma: Option<f64>, declared_version: Option<f64>) -> Self {
        let legacy = declared_version.is_none_or(|v| v < 3.7 - 1e-9);
        match assumed_gamma {
            _ if legacy => ImageSpace::Legacy,
            Some(g) if (g - 1.0).abs() > 1e-9 && g > 0.0 => ImageSpace::Gamma(g),
            _ => ImageSpace::Linear,
        }
    }
}

/// The sRGB transfer function, which POV-Ray 3.7 assumes for 8-bit image
/// files that do not state a gamma.
fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

impl Image {
    /// Loads an image file; `gamma` overrides the file's own encoding
    /// (POV-Ray's `gamma` keyword in the map).
    pub fn load(path: &str, gamma: Option<f64>) -> Result<Image, ImageError> {
        Image::load_into(path, gamma, ImageSpace::Linear)
    }

    /// Loads an image file's colours into the scene's working space:
    /// POV-Ray 3.7 decodes them to linear light and then to the
    /// `assumed_gamma` space (so that an image looks the same whatever
    /// assumed_gamma is), while a scene declaring `#version` below 3.7 takes
    /// the file's values as they are (both measured).
    pub fn load_into(
        path: &str,
        gamma: Option<f64>,
        space: ImageSpace,
    ) -> Result<Image, ImageError> {
        let bytes = std::fs::read(Path::new(path)).map_err(|source| ImageError::Io {
            path: path.into(),
            source,
        })?;
        let decode_err = |message: String| ImageError::Decode {
            path: path.into(),
            message,
        };
        let lower = path.to_ascii_lowercase();
        let (img, file_gamma) = if bytes.starts_with(b"\x89PNG") {
            decode_png(&bytes).map_err(decode_err)?
        } else if bytes.first() == Some(&b'P')
            && matches!(bytes.get(1), Some(b'2' | b'3' | b'5' | b'6'))
        {
            // POV-Ray 3.7 takes PPM/PGM values as they are, in the working
            // space (measured: 128 reads 0.502 with assumed_gamma 1, and
            // 200 is written as linear (200/255)^2.2 with assumed_gamma 2.2).
            let img = decode_pnm(&bytes).map_err(decode_err)?;
            let space = if gamma.is_none() {
                ImageSpace::Legacy
            } else {
                space
            };
            return Ok(decode_colours(img, gamma, None, space));
        } else if lower.ends_with(".tga") {
            (decode_tga(&bytes).map_err(decode_err)?, None)
        } else if bytes.starts_with(&[0xFF, 0xD8]) {
            (decode_jpeg(&bytes).map_err(decode_err)?, None)
        } else if bytes.starts_with(b"GIF8") {
            (decode_gif(&bytes).map_err(decode_err)?, None)
        } else {
            return Err(decode_err(
                "unsupported format (strahl reads PNG, JPEG, GIF, PPM/PGM and TGA)".into(),
            ));
        };
        Ok(decode_colours(img, gamma, file_gamma, space))
    }

    /// The texel index at (u, v), for palette images.
    pub fn index_at(&self, u: f64, v: f64) -> Option<u8> {
        let idx = self.indices.as_ref()?;
        let mut index = 0;
        self.taps(u, v, Filter::Nearest, false, |i, _| index = idx[i]);
        Some(index)
    }

    /// Calls `tap(pixel, weight)` for the texels (indices into `pixels`)
    /// that `filter` reads at image coordinates (u, v) in [0, 1)² (v up).
    pub fn taps(&self, u: f64, v: f64, filter: Filter, once: bool, tap: impl FnMut(usize, f64)) {
        let (x, y) = (u * self.width as f64, v * self.height as f64);
        filter_taps(self.width, self.height, x, y, filter, once, tap);
    }

    /// The colour at image coordinates (u, v) in [0, 1)² (v up).
    pub fn sample(&self, u: f64, v: f64, filter: Filter, once: bool) -> [f32; 4] {
        let mut sum = [0.0f64; 4];
        self.taps(u, v, filter, once, |i, w| {
            for (s, c) in sum.iter_mut().zip(self.pixels[i]) {
                *s += c as f64 * w;
            }
        });
        sum.map(|s| s as f32)
    }
}

/// Takes a decoded image's colours (file values in [0, 1]) into `space`:
/// `gamma` is the map's `gamma` (negative for `srgb`), `file_gamma` the
/// file's own (`None`: sRGB).
fn decode_colours(
    mut img: Image,
    gamma: Option<f64>,
    file_gamma: Option<f64>,
    space: ImageSpace,
) -> Image {
    let to_linear = |v: f32| -> f32 {
        match gamma.or(file_gamma) {
            Some(g) if (g - 1.0).abs() < 1e-9 => v,
            Some(g) if g > 0.0 => v.powf(g as f32),
            _ => srgb_to_linear(v),
        }
    };
    let decode = |v: f32| -> f32 {
        match space {
            ImageSpace::Linear => to_linear(v),
            ImageSpace::Legacy if gamma.is_none() => v,
            ImageSpace::Legacy => to_linear(v),
            ImageSpace::Gamma(g) => to_linear(v).max(0.0).powf((1.0 / g) as f32),
        }
    };
    for p in &mut img.pixels {
        for c in p.iter_mut().take(3) {
            *c = decode(*c);
        }
        if img.grey8_png {
            // POV-Ray keeps an 8-bit greyscale PNG as whole grey levels of
            // the working space: the grey 0.297 r + 0.589 g + 0.114 b in
            // single precision, rounded down (measured: levels 12, 90 and
            // 200 read 11, 89 and 199 undecoded, and with assumed_gamma 2.2
            // sRGB level 200 reads level 198).
            let grey = (0.297f32 * p[0] + 0.589f32 * p[1]) + 0.114f32 * p[2];
            let level = (grey * 255.0).floor() / 255.0;
            p[0] = level;
            p[1] = level;
            p[2] = level;
        }
    }
    img
}

/// How an image is read between texel centres: POV-Ray's `interpolate`
/// (measured for image_map, image_pattern and bump_map; docs/noise.md
/// "Image filters").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// No `interpolate` (or 0): the texel the point lies in.
    Nearest,
    /// `interpolate 2`: bilinear between the four nearest texel centres.
    Bilinear,
    /// `interpolate 3`: Catmull-Rom in x and in y over the 4×4 nearest
    /// texels.
    Bicubic,
    /// `interpolate 4`: the four nearest texels weighted by the inverse
    /// square of their distance (normalised; on a centre, that texel).
    InverseSquare,
}

impl Filter {
    /// The filter of an `interpolate` value, or `None` for the values
    /// POV-Ray gives no filter (1 and 5 and up: an image_pattern then
    /// reads 0 everywhere and a bump_map is flat; an image_map pigment
    /// rejects them while parsing).
    pub fn of(interpolate: u32) -> Option<Filter> {
        match interpolate {
            0 => Some(Filter::Nearest),
            2 => Some(Filter::Bilinear),
            3 => Some(Filter::Bicubic),
            4 => Some(Filter::InverseSquare),
            _ => None,
        }
    }
}

/// Calls `tap(pixel, weight)` for the texels of a `width`×`height` image
/// (pixel = row from the top × width + column) that `filter` reads at
/// pixel coordinates (x, y): x right, y up, texel centres at
/// half-integers. A point on a texel's edge (or less than 1e-10 texel
/// short of it) reads the texel right of and above the edge, and the filters choose their texels from the same
/// rounding (measured, docs/noise.md). Beyond the image's edges the texels
/// repeat; with `once` the point is first taken into the image (repeated)
/// and the filters do not reach across its edges: the edge texels continue.
pub fn filter_taps(
    width: usize,
    height: usize,
    x: f64,
    y: f64,
    filter: Filter,
    once: bool,
    mut tap: impl FnMut(usize, f64),
) {
    let (w, h) = (width as i64, height as i64);
    let (x, y) = if once {
        (x.rem_euclid(width as f64), y.rem_euclid(height as f64))
    } else {
        (x, y)
    };
    let mut texel = |col: i64, row: i64, weight: f64| {
        let (col, row) = if once {
            (col.clamp(0, w - 1), row.clamp(0, h - 1))
        } else {
            (col.rem_euclid(w), row.rem_euclid(h))
        };
        tap((h - 1 - row) as usize * width + col as usize, weight);
    };
    if filter == Filter::Nearest {
        // POV-Ray takes a point less than 1e-10 texel short of an edge
        // as on it (measured: one texel to the unit, a point moved left
        // of an edge by 1e-10 still reads the texel right of it, by
        // 1.2e-10 the one left; two texels to the unit, 2e-10 and
        // 2.5e-10), so a point whose exact place is on an edge reads the
        // texel right of and above it whatever the last bit of its
        // arithmetic.
        const EDGE: f64 = 1e-10;
        return texel((x + EDGE).floor() as i64, (y + EDGE).floor() as i64, 1.0);
    }
    let (fx, fy) = (x - 0.5, y - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    match filter {
        Filter::Bilinear => {
            texel(x0, y0, (1.0 - tx) * (1.0 - ty));
            texel(x0 + 1, y0, tx * (1.0 - ty));
            texel(x0, y0 + 1, (1.0 - tx) * ty);
            texel(x0 + 1, y0 + 1, tx * ty);
        }
        Filter::Bicubic => {
            let (wx, wy) = (catmull_rom(tx), catmull_rom(ty));
            for (j, wy) in wy.iter().enumerate() {
                for (i, wx) in wx.iter().enumerate() {
                    texel(x0 - 1 + i as i64, y0 - 1 + j as i64, wx * wy);
                }
            }
        }
        _ => {
            // Each corner's distance from the point is (tx − dx, ty − dy).
            let corners = [(0, 0), (1, 0), (0, 1), (1, 1)];
            let d2 = corners.map(|(dx, dy)| {
                let (ex, ey) = (tx - dx as f64, ty - dy as f64);
                ex * ex + ey * ey
            });
            if let Some(k) = d2.iter().position(|&d| d == 0.0) {
                let (dx, dy) = corners[k];
                return texel(x0 + dx, y0 + dy, 1.0);
            }
            let total: f64 = d2.iter().map(|d| 1.0 / d).sum();
            for ((dx, dy), d) in corners.into_iter().zip(d2) {
                texel(x0 + dx, y0 + dy, 1.0 / d / total);
            }
        }
    }
}

/// Image coordinates of a pattern-space point for a map type, or `None`
/// where a `once` image does not cover the point.
pub fn map_point(p: DVec3, map: &ImageMap) -> Option<(f64, f64)> {
    // Around the y axis u grows from +x towards +z, so a left-handed
    // viewer looking along +z sees the image unmirrored (checked against
    // POV-Ray with test.png on a sphere).
    let (u, v) = match map.map_type {
        1 => {
            let r = p.length();
            if r == 0.0 {
                return Some((0.0, 0.5));
            }
            let u = p.z.atan2(p.x) / TAU;
            let u = if u < 0.0 { u + 1.0 } else { u };
            (u, 1.0 - (p.y / r).clamp(-1.0, 1.0).acos() / PI)
        }
        2 => {
            let u = p.z.atan2(p.x) / TAU;
            (if u < 0.0 { u + 1.0 } else { u }, p.y)
        }
        5 => {
            let u = p.z.atan2(p.x) / TAU;
            let ring = p.x.hypot(p.z) - 1.0;
            // The image's top and bottom edges meet on the inner rim (the
            // manual; measured with test.png): v is ½ on the outer rim,
            // ¾ on top.
            let v = 0.5 + p.y.atan2(ring) / TAU;
            (if u < 0.0 { u + 1.0 } else { u }, v)
        }
        _ => (p.x, p.y),
    };
    if map.once && !((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)) {
        return None;
    }
    Some((u - u.floor(), v - v.floor()))
}

/// Spreads the pixels of a PNG with 1, 2 or 4 bits per sample (one
/// sample: grey or palette index) to one byte each; grey levels are
/// stretched to 0..=255, palette indices kept.
fn unpack_bits(buf: &[u8], frame: &png::OutputInfo) -> Vec<u8> {
    let bits = frame.bit_depth as usize;
    let (w, h) = (frame.width as usize, frame.height as usize);
    let per_byte = 8 / bits;
    let mask = (1u8 << bits) - 1;
    let scale = if frame.color_type == png::ColorType::Grayscale {
        255 / mask
    } else {
        1
    };
    let mut out = Vec::with_capacity(w * h);
    for row in buf.chunks(frame.line_size).take(h) {
        for x in 0..w {
            let byte = row[x / per_byte];
            let shift = 8 - bits * (x % per_byte + 1);
            out.push(((byte >> shift) & mask) * scale);
        }
    }
    out
}

fn decode_png(bytes: &[u8]) -> Result<(Image, Option<f64>), String> {
    // 16-bit samples are kept: POV-Ray reads all 16 bits of a PNG.
    let decoder = png::Decoder::new(bytes);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let info = reader.info();
    let file_gamma = if info.srgb.is_some() {
        None
    } else {
        info.gama_chunk.map(|g| 1.0 / g.into_value() as f64)
    };
    let palette = info.palette.as_ref().map(|p| p.to_vec());
    let trns = info.trns.as_ref().map(|t| t.to_vec());
    let source_depth = info.bit_depth;
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let (w, h) = (frame.width as usize, frame.height as usize);
    let unpacked;
    let data = match frame.bit_depth {
        png::BitDepth::One | png::BitDepth::Two | png::BitDepth::Four => {
            unpacked = unpack_bits(&buf, &frame);
            &unpacked[..]
        }
        _ => &buf[..frame.buffer_size()],
    };
    let mut pixels = Vec::with_capacity(w * h);
    let mut indices = None;
    let n = |v: u8| v as f32 / 255.0;
    // Samples as 0..=1, 8 or 16 bits (big-endian) each.
    let samples: Vec<f32> = if frame.bit_depth == png::BitDepth::Sixteen {
        data.chunks_exact(2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]) as f32 / 65535.0)
            .collect()
    } else if frame.color_type == png::ColorType::Indexed {
        Vec::new()
    } else {
        data.iter().map(|&v| n(v)).collect()
    };
    match frame.color_type {
        png::ColorType::Grayscale => pixels.extend(samples.iter().map(|&g| [g, g, g, 1.0])),
        png::ColorType::GrayscaleAlpha => {
            pixels.extend(samples.chunks_exact(2).map(|c| [c[0], c[0], c[0], c[1]]))
        }
        png::ColorType::Rgb => {
            pixels.extend(samples.chunks_exact(3).map(|c| [c[0], c[1], c[2], 1.0]))
        }
        png::ColorType::Rgba => {
            pixels.extend(samples.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]))
        }
        png::ColorType::Indexed => {
            let pal = palette.ok_or("indexed PNG without palette")?;
            for &i in data {
                if i as usize * 3 + 2 >= pal.len() {
                    return Err("palette index out of range".into());
                }
                let k = i as usize * 3;
                let a = trns
                    .as_ref()
                    .and_then(|t| t.get(i as usize))
                    .copied()
                    .unwrap_or(255);
                pixels.push([n(pal[k]), n(pal[k + 1]), n(pal[k + 2]), n(a)]);
            }
            indices = Some(data.to_vec());
        }
    }
    if pixels.len() != w * h {
        return Err("unexpected PNG layout".into());
    }
    Ok((
        Image {
            width: w,
            height: h,
            pixels,
            indices,
            alpha: matches!(
                frame.color_type,
                png::ColorType::GrayscaleAlpha | png::ColorType::Rgba | png::ColorType::Indexed
            ),
            grey8_png: frame.color_type == png::ColorType::Grayscale
                && source_depth != png::BitDepth::Sixteen,
        },
        file_gamma,
    ))
}

fn decode_pnm(bytes: &[u8]) -> Result<Image, String> {
    let kind = bytes[1];
    let mut pos = 2;
    let mut header = [0usize; 3];
    for h in &mut header {
        loop {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if bytes.get(pos) == Some(&b'#') {
                while pos < bytes.len() && bytes[pos] != b'\n' {
                    pos += 1;
                }
            } else {
                break;
            }
        }
        let start = pos;
        while pos < bytes.len() && bytes[pos].is_ascii_digit() {
            pos += 1;
        }
        *h = std::str::from_utf8(&bytes[start..pos])
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or("bad PNM header")?;
    }
    let [w, h, maxval] = header;
    if w == 0 || h == 0 || maxval == 0 {
        return Err("bad PNM header".into());
    }
    let channels = if matches!(kind, b'3' | b'6') { 3 } else { 1 };
    let count = w * h * channels;
    let samples: Vec<f32> = if matches!(kind, b'5' | b'6') {
        let data = &bytes[pos + 1..];
        if maxval < 256 {
            data.iter()
                .take(count)
                .map(|&v| v as f32 / maxval as f32)
                .collect()
        } else {
            data.chunks_exact(2)
                .take(count)
                .map(|c| u16::from_be_bytes([c[0], c[1]]) as f32 / maxval as f32)
                .collect()
        }
    } else {
        std::str::from_utf8(&bytes[pos..])
            .map_err(|e| e.to_string())?
            .split_ascii_whitespace()
            .take(count)
            .map(|t| {
                t.parse::<f32>()
                    .map(|v| v / maxval as f32)
                    .map_err(|e| e.to_string())
            })
            .collect::<Result<_, _>>()?
    };
    if samples.len() != count {
        return Err("truncated PNM data".into());
    }
    let pixels = samples
        .chunks_exact(channels)
        .map(|c| {
            if channels == 3 {
                [c[0], c[1], c[2], 1.0]
            } else {
                [c[0], c[0], c[0], 1.0]
            }
        })
        .collect();
    Ok(Image {
        width: w,
        height: h,
        pixels,
        indices: None,
        alpha: false,
        grey8_png: false,
    })
}

fn decode_tga(bytes: &[u8]) -> Result<Image, String> {
    if bytes.len() < 18 {
        return Err("truncated TGA header".into());
    }
    let id_len = bytes[0] as usize;
    let image_type = bytes[2];
    let w = u16::from_le_bytes([bytes[12], bytes[13]]) as usize;
    let h = u16::from_le_bytes([bytes[14], bytes[15]]) as usize;
    let bpp = bytes[16] as usize / 8;
    let top_down = bytes[17] & 0x20 != 0;
    if !matches!(image_type, 2 | 3 | 10 | 11) || !matches!(bpp, 1 | 3 | 4) {
        return Err(format!(
            "TGA type {image_type} with {} bits per pixel is not read (issue 4)",
            bpp * 8
        ));
    }
    let mut data = &bytes[18 + id_len..];
    let mut raw = Vec::with_capacity(w * h * bpp);
    if image_type >= 10 {
        while raw.len() < w * h * bpp {
            let (&head, rest) = data.split_first().ok_or("truncated TGA data")?;
            let n = (head & 0x7F) as usize + 1;
            if head & 0x80 != 0 {
                let px = rest.get(..bpp).ok_or("truncated TGA data")?;
                for _ in 0..n {
                    raw.extend_from_slice(px);
                }
                data = &rest[bpp..];
            } else {
                raw.extend_from_slice(rest.get(..n * bpp).ok_or("truncated TGA data")?);
                data = &rest[n * bpp..];
            }
        }
        raw.truncate(w * h * bpp);
    } else {
        raw.extend_from_slice(data.get(..w * h * bpp).ok_or("truncated TGA data")?);
    }
    let n = |v: u8| v as f32 / 255.0;
    let mut pixels = vec![[0.0f32; 4]; w * h];
    for (i, c) in raw.chunks_exact(bpp).enumerate() {
        let (x, y) = (i % w, i / w);
        let row = if top_down { y } else { h - 1 - y };
        pixels[row * w + x] = match bpp {
            1 => [n(c[0]), n(c[0]), n(c[0]), 1.0],
            3 => [n(c[2]), n(c[1]), n(c[0]), 1.0],
            _ => [n(c[2]), n(c[1]), n(c[0]), n(c[3])],
        };
    }
    Ok(Image {
        width: w,
        height: h,
        pixels,
        indices: None,
        alpha: bpp == 4,
        grey8_png: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_binary_pgm_and_samples_it() {
        let img = decode_pnm(b"P5\n2 1\n255\n\x00\xff").unwrap();
        assert_eq!(
            img.sample(0.25, 0.5, Filter::Nearest, false),
            [0.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            img.sample(0.75, 0.5, Filter::Nearest, false),
            [1.0, 1.0, 1.0, 1.0]
        );
    }

    /// A 16-bit PNG keeps all 16 bits of each sample, as in POV-Ray
    /// (measured: an image map of a 16-bit ramp in steps of 37/65535
    /// renders each step).
    #[test]
    fn keeps_sixteen_bit_png_samples() {
        let mut bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut bytes, 2, 1);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Sixteen);
            let mut w = enc.write_header().unwrap();
            let samples: [u16; 6] = [20000, 45535, 30123, 20037, 45498, 1];
            let data: Vec<u8> = samples.iter().flat_map(|v| v.to_be_bytes()).collect();
            w.write_image_data(&data).unwrap();
        }
        let (img, _) = decode_png(&bytes).unwrap();
        let v = |x: u16| x as f32 / 65535.0;
        assert_eq!(img.pixels[0], [v(20000), v(45535), v(30123), 1.0]);
        assert_eq!(img.pixels[1], [v(20037), v(45498), v(1), 1.0]);
        assert!(!img.grey8_png);
    }

    /// A `width`×`height` grey image, rows from the top.
    fn grey_image(width: usize, height: usize, grey: &[f32]) -> Image {
        Image {
            width,
            height,
            pixels: grey.iter().map(|&g| [g, g, g, 1.0]).collect(),
            indices: None,
            alpha: false,
            grey8_png: false,
        }
    }

    #[test]
    fn texel_edges_read_the_texel_right_and_above() {
        // 4×4, rows from the top 0..3, value = row * 4 + column.
        let v: Vec<f32> = (0..16).map(|i| i as f32).collect();
        let img = grey_image(4, 4, &v);
        let at = |u: f64, v: f64| img.sample(u, v, Filter::Nearest, false)[0];
        // u = 1/4 is column 1; v = 3/4 is the top row (row 0 from the top),
        // v = 1/4 the third from the top (measured with POV-Ray).
        assert_eq!(at(0.25, 0.1), 13.0);
        assert_eq!(at(0.1, 0.75), 0.0);
        assert_eq!(at(0.1, 0.25), 8.0);
        assert_eq!(at(0.0, 0.0), 12.0);
        // Less than 1e-10 texel short of an edge counts as on it; more
        // does not (measured).
        let short = |k: f64, d: f64| (k - d) / 4.0;
        assert_eq!(at(short(1.0, 5e-11), 0.1), 13.0);
        assert_eq!(at(0.1, short(3.0, 5e-11)), 0.0);
        assert_eq!(at(short(1.0, 2e-10), 0.1), 12.0);
        assert_eq!(at(0.1, short(3.0, 2e-10)), 4.0);
    }

    #[test]
    fn filters_follow_the_measured_kernels() {
        // A lone raised texel (column 1, row 1 from the top of 4×4); POV-Ray
        // 3.7 measured 1/16 texel from its centre in x and y: bicubic
        // 0.9813, inverse-square 0.9783; bicubic 1.4375 texels away in x
        // and y 0.0048 (the product of two negative lobes).
        let mut v = [0.0f32; 16];
        v[5] = 1.0;
        let img = grey_image(4, 4, &v);
        let at = |x: f64, y_down: f64, f| img.sample(x / 4.0, 1.0 - y_down / 4.0, f, false)[0];
        assert!((at(1.5625, 1.5625, Filter::Bicubic) - 0.9813).abs() < 1e-4);
        assert!((at(1.5625, 1.5625, Filter::InverseSquare) - 0.9783).abs() < 1e-4);
        assert!((at(0.0625, 0.0625, Filter::Bicubic) - 0.0048).abs() < 1e-4);
        assert!((at(1.5, 1.5, Filter::InverseSquare) - 1.0).abs() < 1e-12);
        assert!((at(1.75, 1.75, Filter::Bilinear) - 0.5625).abs() < 1e-6);
        // The bicubic's neighbours dip below zero; 3.8125 texels down (the
        // neighbourhood wraps to the top) it is positive again, measured
        // 0.0023 at x = 0.0625.
        assert!(at(1.5, 2.5625, Filter::Bicubic) < 0.0);
        assert!((at(0.0625, 3.8125, Filter::Bicubic) - 0.0023).abs() < 1e-4);
    }

    #[test]
    fn once_filters_keep_to_the_image() {
        // Columns 0.2, 0.4, 0.6, 0.8 in one row: at u = 0 the bilinear
        // filter reads the first texel alone with `once` (measured) and
        // blends in the last without it; u = 1 is u = 0 again.
        let img = grey_image(4, 1, &[0.2, 0.4, 0.6, 0.8]);
        let at = |u: f64, once| img.sample(u, 0.5, Filter::Bilinear, once)[0];
        assert!((at(0.0, true) - 0.2).abs() < 1e-6);
        assert!((at(0.0, false) - 0.5).abs() < 1e-6);
        let map = ImageMap {
            once: true,
            ..ImageMap::new("")
        };
        assert_eq!(map_point(DVec3::new(1.0, 1.0, 0.0), &map), Some((0.0, 0.0)));
        assert_eq!(map_point(DVec3::new(1.0 + 1e-9, 0.5, 0.0), &map), None);
    }

    #[test]
    fn interpolate_values_without_a_filter() {
        assert_eq!(Filter::of(0), Some(Filter::Nearest));
        assert_eq!(Filter::of(3), Some(Filter::Bicubic));
        assert_eq!(Filter::of(1), None);
        assert_eq!(Filter::of(5), None);
    }

    #[test]
    fn planar_once_leaves_the_outside_uncovered() {
        let map = ImageMap {
            once: true,
            ..ImageMap::new("")
        };
        assert_eq!(
            map_point(DVec3::new(0.5, 0.25, 3.0), &map),
            Some((0.5, 0.25))
        );
        assert_eq!(map_point(DVec3::new(1.5, 0.25, 0.0), &map), None);
    }

    #[test]
    fn grey8_png_levels_read_as_measured() {
        // The levels POV-Ray reads one lower from an 8-bit greyscale PNG
        // taken as it is (measured with one lone texel per level, as
        // bump_map heights and as image_map colours), up to 60.
        let grey = |levels: &[u8], space| {
            let img = Image {
                width: levels.len(),
                height: 1,
                pixels: levels.iter().map(|&g| [g as f32 / 255.0; 4]).collect(),
                indices: None,
                alpha: false,
                grey8_png: true,
            };
            decode_colours(img, None, None, space).pixels
        };
        let levels: Vec<u8> = (0..=60).collect();
        let lower: Vec<u8> = levels
            .iter()
            .zip(grey(&levels, ImageSpace::Legacy))
            .filter(|(&g, p)| p[0] < g as f32 / 255.0 - 1e-6)
            .map(|(&g, _)| g)
            .collect();
        assert_eq!(
            lower,
            [3, 5, 6, 10, 12, 20, 23, 24, 25, 29, 31, 35, 40, 43, 45, 46, 48, 50, 51, 53, 55, 58]
        );
        // Decoded, the levels of the working space: sRGB 200 is level 147
        // of linear light, and level 198 with assumed_gamma 2.2 (measured:
        // written as 147 and as linear 146.2/255).
        assert_eq!(grey(&[200], ImageSpace::Linear)[0][0], 147.0 / 255.0);
        assert_eq!(grey(&[200], ImageSpace::Gamma(2.2))[0][0], 198.0 / 255.0);
    }

    #[test]
    fn ppm_values_stay_in_the_working_space() {
        let ppm = b"P6\n1 1\n255\n\xc8\x80\x00";
        let path = std::env::temp_dir().join(format!("strahl-ppm-{}.ppm", std::process::id()));
        std::fs::write(&path, ppm).unwrap();
        let path = path.to_str().unwrap();
        for space in [
            ImageSpace::Linear,
            ImageSpace::Gamma(2.2),
            ImageSpace::Legacy,
        ] {
            let img = Image::load_into(path, None, space).unwrap();
            assert_eq!(img.pixels[0], [200.0 / 255.0, 128.0 / 255.0, 0.0, 1.0]);
        }
        // A map's gamma still decodes them.
        let img = Image::load_into(path, Some(2.0), ImageSpace::Linear).unwrap();
        assert!((img.pixels[0][1] - (128.0f32 / 255.0).powi(2)).abs() < 1e-6);
        let _ = std::fs::remove_file(path);
    }

    #[test]
    fn gamma_srgb_decodes_with_the_srgb_curve() {
        let img = Image {
            width: 1,
            height: 1,
            pixels: vec![[0.5, 0.5, 0.5, 1.0]],
            indices: None,
            alpha: false,
            grey8_png: false,
        };
        let img = decode_colours(img, Some(-1.0), Some(1.0), ImageSpace::Linear);
        assert!((img.pixels[0][0] - 0.214041).abs() < 1e-5);
    }

    #[test]
    fn srgb_decoding_matches_the_standard_curve() {
        assert!((srgb_to_linear(0.5) - 0.214041).abs() < 1e-5);
    }
}

/// JPEG through zune-jpeg (baseline and progressive), as 8-bit RGB.
pub(super) fn decode_jpeg(bytes: &[u8]) -> Result<Image, String> {
    use zune_jpeg::zune_core::bytestream::ZCursor;
    use zune_jpeg::zune_core::colorspace::ColorSpace;
    use zune_jpeg::zune_core::options::DecoderOptions;
    let options = DecoderOptions::default().jpeg_set_out_colorspace(ColorSpace::RGB);
    let mut decoder = zune_jpeg::JpegDecoder::new_with_options(ZCursor::new(bytes), options);
    let rgb = decoder.decode().map_err(|e| format!("{e:?}"))?;
    let (width, height) = decoder
        .dimensions()
        .ok_or_else(|| "JPEG without a frame header".to_string())?;
    let pixels = rgb
        .chunks_exact(3)
        .map(|p| {
            [
                p[0] as f32 / 255.0,
                p[1] as f32 / 255.0,
                p[2] as f32 / 255.0,
                1.0,
            ]
        })
        .collect();
    Ok(Image {
        width,
        height,
        pixels,
        indices: None,
        alpha: false,
        grey8_png: false,
    })
}

/// GIF through the gif crate: the first frame, with its palette indices
/// kept for `use_index` (and the transparent index as transmit 1).
fn decode_gif(bytes: &[u8]) -> Result<Image, String> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(bytes).map_err(|e| e.to_string())?;
    let global = decoder.global_palette().map(|p| p.to_vec());
    let frame = decoder
        .read_next_frame()
        .map_err(|e| e.to_string())?
        .ok_or_else(|| "GIF without an image".to_string())?;
    let palette = frame
        .palette
        .clone()
        .or(global)
        .ok_or_else(|| "GIF without a palette".to_string())?;
    let (width, height) = (frame.width as usize, frame.height as usize);
    let transparent = frame.transparent;
    let mut pixels = Vec::with_capacity(width * height);
    let mut indices = Vec::with_capacity(width * height);
    for &i in frame.buffer.iter() {
        let k = i as usize * 3;
        let c = |j: usize| palette.get(k + j).copied().unwrap_or(0) as f32 / 255.0;
        let t = if transparent == Some(i) { 1.0 } else { 0.0 };
        pixels.push([c(0), c(1), c(2), 1.0 - t]);
        indices.push(i);
    }
    Ok(Image {
        width,
        height,
        pixels,
        indices: Some(indices),
        alpha: true,
        grey8_png: false,
    })
}
