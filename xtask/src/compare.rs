//! Comparing a strahl image with POV-Ray's: mean FLIP, PSNR and a heat map.

use crate::flip::{self, FlipMap};
use crate::image::{self, RgbImage};
use anyhow::Result;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub mean_flip: f64,
    pub psnr: f64,
}

/// Compares `test` against `reference` and writes the FLIP error map,
/// coloured, to `heatmap`.
pub fn compare(reference: &RgbImage, test: &RgbImage, heatmap: &Path) -> Result<Comparison> {
    let map = flip::flip(reference, test, flip::DEFAULT_PIXELS_PER_DEGREE)?;
    let psnr = flip::psnr(reference, test)?;
    write_heatmap(&map, heatmap)?;
    Ok(Comparison {
        mean_flip: map.mean(),
        psnr,
    })
}

pub fn write_heatmap(map: &FlipMap, path: &Path) -> Result<()> {
    let pixels: Vec<[u8; 3]> = map.values.iter().map(|&v| magma(v)).collect();
    image::write_png_rgb8(path, map.width, map.height, &pixels)
}

/// The magma colour map (black, purple, orange, pale yellow), the one
/// FLIP's own tools use for error maps, by linear interpolation between
/// nine evenly spaced stops of it.
pub fn magma(value: f32) -> [u8; 3] {
    const STOPS: [[u8; 3]; 9] = [
        [0x00, 0x00, 0x04],
        [0x1d, 0x11, 0x47],
        [0x51, 0x12, 0x7c],
        [0x82, 0x26, 0x81],
        [0xb6, 0x36, 0x79],
        [0xe6, 0x51, 0x64],
        [0xfb, 0x88, 0x61],
        [0xfe, 0xc2, 0x87],
        [0xfc, 0xfd, 0xbf],
    ];
    let v = if value.is_nan() {
        1.0
    } else {
        value.clamp(0.0, 1.0)
    };
    let scaled = v * (STOPS.len() - 1) as f32;
    let i = (scaled as usize).min(STOPS.len() - 2);
    let t = scaled - i as f32;
    [0, 1, 2].map(|c| {
        let (a, b) = (f32::from(STOPS[i][c]), f32::from(STOPS[i + 1][c]));
        (a + (b - a) * t).round() as u8
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magma_ends_and_monotone_brightness() {
        assert_eq!(magma(0.0), [0, 0, 4]);
        assert_eq!(magma(1.0), [0xfc, 0xfd, 0xbf]);
        assert_eq!(magma(-3.0), magma(0.0));
        assert_eq!(magma(f32::NAN), magma(1.0));
        let brightness = |c: [u8; 3]| c.iter().map(|&v| u32::from(v)).sum::<u32>();
        let mut last = 0;
        for i in 0..=100 {
            let b = brightness(magma(i as f32 / 100.0));
            assert!(b + 3 >= last, "at {i}");
            last = b;
        }
    }

    #[test]
    fn compare_writes_a_heatmap() {
        let dir = crate::testutil::temp_dir("compare");
        let a = RgbImage::from_fn(8, 6, |x, _| [x as f32 / 8.0; 3]);
        let b = RgbImage::from_fn(8, 6, |x, _| [(x as f32 / 8.0 + 0.1).min(1.0); 3]);
        let heat = dir.join("heat.png");
        let same = compare(&a, &a, &heat).unwrap();
        assert_eq!(same.mean_flip, 0.0);
        assert!(same.psnr.is_infinite());
        let diff = compare(&a, &b, &heat).unwrap();
        assert!(diff.mean_flip > 0.0 && diff.psnr.is_finite());
        let back = image::read_png(&heat).unwrap();
        assert_eq!((back.width, back.height), (8, 6));
        let other = RgbImage::from_fn(4, 4, |_, _| [0.0; 3]);
        assert!(compare(&a, &other, &heat).is_err());
    }
}
