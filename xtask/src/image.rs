//! PNG input and output for the comparison tools.
//!
//! Images are read as sRGB-encoded RGB in `[0, 1]`, whatever the PNG's
//! colour type or bit depth; an alpha channel is ignored, since both
//! renderers are run without `+UA`.

use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// An sRGB-encoded image, row-major, top row first, channels in `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    #[cfg(test)]
    pub fn from_fn(width: usize, height: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Self {
        let mut pixels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                pixels.push(f(x, y));
            }
        }
        RgbImage {
            width,
            height,
            pixels,
        }
    }
}

pub fn read_png(path: &Path) -> Result<RgbImage> {
    let file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    // Palette and low bit depths become 8-bit samples; 16-bit stays 16-bit.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder
        .read_info()
        .with_context(|| format!("reading PNG header of {}", path.display()))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .with_context(|| format!("decoding {}", path.display()))?;
    let bytes = &buf[..info.buffer_size()];
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => bail!("{}: palette was not expanded", path.display()),
    };
    let wide = match info.bit_depth {
        png::BitDepth::Eight => false,
        png::BitDepth::Sixteen => true,
        other => bail!("{}: unexpected bit depth {other:?}", path.display()),
    };
    let (width, height) = (info.width as usize, info.height as usize);
    let sample = |i: usize| -> f32 {
        if wide {
            f32::from(u16::from_be_bytes([bytes[2 * i], bytes[2 * i + 1]])) / 65535.0
        } else {
            f32::from(bytes[i]) / 255.0
        }
    };
    let stride = info.line_size / if wide { 2 } else { 1 };
    let mut pixels = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            let base = y * stride + x * channels;
            pixels.push(if channels >= 3 {
                [sample(base), sample(base + 1), sample(base + 2)]
            } else {
                let v = sample(base);
                [v, v, v]
            });
        }
    }
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}

/// Writes 8-bit RGB pixels (`width * height` of them) as a PNG, through a
/// temporary file renamed into place.
pub fn write_png_rgb8(path: &Path, width: usize, height: usize, pixels: &[[u8; 3]]) -> Result<()> {
    if pixels.len() != width * height {
        bail!(
            "{}: {} pixels for {width}x{height}",
            path.display(),
            pixels.len()
        );
    }
    let tmp = path.with_extension("png.tmp");
    {
        let file = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut encoder = png::Encoder::new(BufWriter::new(file), width as u32, height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        let data: Vec<u8> = pixels.iter().flatten().copied().collect();
        writer.write_image_data(&data)?;
        writer.finish()?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}

/// Quantises an sRGB image to 8 bits a channel.
#[cfg(test)]
pub fn to_rgb8(image: &RgbImage) -> Vec<[u8; 3]> {
    image
        .pixels
        .iter()
        .map(|p| p.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip() {
        let dir = crate::testutil::temp_dir("image");
        let path = dir.join("a.png");
        let img = RgbImage::from_fn(3, 2, |x, y| [x as f32 / 2.0, y as f32, 0.2]);
        write_png_rgb8(&path, 3, 2, &to_rgb8(&img)).unwrap();
        let back = read_png(&path).unwrap();
        assert_eq!((back.width, back.height), (3, 2));
        for (a, b) in img.pixels.iter().zip(&back.pixels) {
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() <= 0.5 / 255.0 + 1e-6);
            }
        }
    }

    #[test]
    fn bad_png_is_an_error() {
        let dir = crate::testutil::temp_dir("image-bad");
        let path = dir.join("bad.png");
        std::fs::write(&path, b"not a png").unwrap();
        assert!(read_png(&path).is_err());
        assert!(read_png(&dir.join("missing.png")).is_err());
    }
}
