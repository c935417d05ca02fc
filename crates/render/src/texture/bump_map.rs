//! `bump_map`: the relief of an image, as POV-Ray 3.7 draws it
//! (measured; docs/noise.md "bump_map").
//!
//! ```pov
//! normal { bump_map { png "relief.png" bump_size 2 interpolate 2 once } scale 4 }
//! normal { bump_map { gif "index.gif" use_index map_type 1 } }
//! ```
//!
//! Each texel has a height: the grey of its file values (no gamma
//! decoding unless the map gives `gamma`), or its palette index with
//! `use_index`. At a point, three heights are read, at the point itself
//! and one pixel down-right and down-left of it; their differences tilt
//! the normal in a frame built around the pattern's y axis.

use super::image::{filter_taps, map_point, Filter, Image};
use glam::{DAffine3, DMat3, DVec3};
use scene::ImageMap;

/// The heights of an image's texels, rows from the top.
#[derive(Clone, Debug)]
pub struct HeightField {
    width: usize,
    height: usize,
    heights: Vec<f64>,
}

impl HeightField {
    /// The heights POV-Ray gives the texels of `image` (loaded with its file
    /// values as they are, unless the map names a `gamma`).
    pub fn new(image: &Image, use_index: bool) -> Self {
        let heights = match (&image.indices, use_index) {
            // One unit of height per palette index (index 1 over index 0
            // tilts the normal by bump_size, measured).
            (Some(indices), true) => indices.iter().map(|&i| i as f64).collect(),
            _ => image.pixels.iter().map(texel_height).collect(),
        };
        HeightField {
            width: image.width,
            height: image.height,
            heights,
        }
    }

    /// The height at pixel coordinates (x right, y up, texel centres at
    /// half-integers), read with `filter` as an image map reads colours
    /// (crate::texture::image::filter_taps). Points outside the image read
    /// it repeated, also with `once` (measured).
    fn sample(&self, x: f64, y: f64, filter: Filter, once: bool) -> f64 {
        let mut sum = 0.0;
        filter_taps(self.width, self.height, x, y, filter, once, |i, w| {
            sum += self.heights[i] * w
        });
        sum
    }

    /// The tilts along u and v, per unit of bump_size, at pixel
    /// coordinates (x, y), y up: from the heights at the point (h0) and one
    /// pixel below it and to the right (h1) and to the left (h2).
    fn tilts(&self, x: f64, y: f64, filter: Filter, once: bool) -> (f64, f64) {
        let h0 = self.sample(x, y, filter, once);
        let h1 = self.sample(x + 1.0, y - 1.0, filter, once);
        let h2 = self.sample(x - 1.0, y - 1.0, filter, once);
        (-(h1 - h2) * 0.5, -(h0 - (h1 + h2) * 0.5))
    }
}

/// A texel's height from its colour: the grey `0.297 r + 0.589 g + 0.114 b`
/// of the values (an 8-bit greyscale PNG's are whole grey levels already,
/// crate::texture::image).
fn texel_height(c: &[f32; 4]) -> f64 {
    0.297 * c[0] as f64 + 0.589 * c[1] as f64 + 0.114 * c[2] as f64
}

/// A `bump_map` made ready to perturb normals.
#[derive(Clone, Debug)]
pub struct PreparedBumpMap {
    heights: HeightField,
    map: Box<ImageMap>,
    /// `None` for the `interpolate` values that draw no relief.
    filter: Option<Filter>,
    bump_size: f64,
    pattern_from_world: DAffine3,
    /// Carries world normals into pattern space (the transpose of the
    /// pattern's linear part).
    pattern_normal_from_world: DMat3,
    /// Carries pattern-space normals back into world space.
    world_normal_from_pattern: DMat3,
}

impl PreparedBumpMap {
    pub fn new(
        image: &Image,
        map: &ImageMap,
        bump_size: f64,
        use_index: bool,
        world_from_pattern: DAffine3,
    ) -> Self {
        let pattern_from_world = world_from_pattern.inverse();
        // Any `interpolate` value other than 0, 2, 3 and 4 draws no relief
        // at all (measured with 1, 5, 6 and 7).
        let filter = Filter::of(map.interpolate);
        PreparedBumpMap {
            heights: HeightField::new(image, use_index),
            map: Box::new(map.clone()),
            filter,
            bump_size,
            pattern_from_world,
            pattern_normal_from_world: world_from_pattern.matrix3.transpose(),
            world_normal_from_pattern: pattern_from_world.matrix3.transpose(),
        }
    }

    /// The perturbed unit normal at world point `p` for the unit normal `n`
    /// that faces the viewer.
    pub fn perturb(&self, p: DVec3, n: DVec3) -> DVec3 {
        let Some(filter) = self.filter else {
            return n;
        };
        let local = self.pattern_from_world.transform_point3(p);
        // Outside a `once` image the normal is left alone; inside, the
        // samples beside the point wrap around the image (measured).
        let Some((u, v)) = map_point(local, &self.map) else {
            return n;
        };
        let h = &self.heights;
        let (tu, tv) = h.tilts(
            u * h.width as f64,
            v * h.height as f64,
            filter,
            self.map.once,
        );
        let Some(n_pattern) = (self.pattern_normal_from_world * n).try_normalize() else {
            return n;
        };
        let (axis_u, axis_v) = tangent_frame(n_pattern);
        let bent = n_pattern + (axis_u * tu + axis_v * tv) * self.bump_size;
        (self.world_normal_from_pattern * bent)
            .try_normalize()
            .unwrap_or(n)
    }
}

/// The pattern-space directions a bump map tilts the unit normal `n`
/// along: v along the pattern's y axis made perpendicular to `n`, u
/// perpendicular to both (`n × v`, so +x on a surface that faces −z).
/// Where `n` is along y, u is x (measured: the relief stays the same as
/// on a surface facing −z).
fn tangent_frame(n: DVec3) -> (DVec3, DVec3) {
    match (DVec3::Y - n * n.y).try_normalize() {
        Some(v) => (n.cross(v), v),
        None => (DVec3::X, DVec3::X.cross(n)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: usize, height: usize, grey: &[u8]) -> Image {
        Image {
            width,
            height,
            pixels: grey
                .iter()
                .map(|&g| {
                    let v = g as f32 / 255.0;
                    [v, v, v, 1.0]
                })
                .collect(),
            indices: None,
            alpha: false,
            grey8_png: false,
        }
    }

    #[test]
    fn a_lone_texel_tilts_three_points() {
        // One raised texel (row 2, column 2 of 5x5): measured tilts at the
        // texel itself (v: −h) and one row above it, a column either side
        // (u: ∓h/2, v: +h/2); nowhere else.
        let mut g = [0u8; 25];
        g[12] = 255;
        let field = HeightField::new(&image(5, 5, &g), false);
        for y in 0..5 {
            for x in 0..5 {
                let t = field.tilts(x as f64 + 0.5, y as f64 + 0.5, Filter::Nearest, false);
                // y counts up from the bottom: the texel is at y = 2, the
                // row above it at y = 3.
                let want = match (x, y) {
                    (2, 2) => (0.0, -1.0),
                    (1, 3) => (-0.5, 0.5),
                    (3, 3) => (0.5, 0.5),
                    _ => (0.0, 0.0),
                };
                let off = (t.0 - want.0).abs().max((t.1 - want.1).abs());
                assert!(off < 1e-12, "texel ({x}, {y}): {t:?}");
            }
        }
    }

    #[test]
    fn interpolated_heights_follow_the_measured_kernels() {
        let mut g = [0u8; 16];
        g[9] = 255; // column 1, row 2 from the top: y = 1 from the bottom
        let field = HeightField::new(&image(4, 4, &g), false);
        // A quarter pixel from the texel's centre in x and y: bilinear
        // (3/4)², and the inverse-square weights 0.978 of POV-Ray's
        // `interpolate 4` at 1/16 px (measured 0.9783).
        let bilinear = field.sample(1.75, 1.75, Filter::Bilinear, false);
        assert!((bilinear - 0.5625).abs() < 1e-12);
        let near = field.sample(1.5625, 1.5625, Filter::InverseSquare, false);
        assert!((near - 0.97833).abs() < 1e-4, "{near}");
        let centre = field.sample(1.5, 1.5, Filter::InverseSquare, false);
        assert!((centre - 1.0).abs() < 1e-12);
        // On the texel's centre row but off its centre, the row above
        // counts as well as the texel's own (measured; the row below does
        // not).
        let on_row = field.sample(1.75, 1.5, Filter::InverseSquare, false);
        let weights = [1.0 / 0.0625, 1.0 / 0.5625, 1.0 / 1.0625, 1.0 / 1.5625];
        assert!((on_row - weights[0] / weights.iter().sum::<f64>()).abs() < 1e-12);
    }

    #[test]
    fn once_keeps_filters_inside_the_image() {
        // A raised texel in the top row, column 1 of 4x4; a point a quarter
        // pixel above its centre. Repeated, the bilinear filter blends in
        // the bottom row; with `once` the top row continues (measured:
        // 0.75 of the height against 0.5625).
        let mut g = [0u8; 16];
        g[1] = 255;
        let field = HeightField::new(&image(4, 4, &g), false);
        let (x, y) = (1.25, 3.75);
        assert!((field.sample(x, y, Filter::Bilinear, false) - 0.5625).abs() < 1e-12);
        assert!((field.sample(x, y, Filter::Bilinear, true) - 0.75).abs() < 1e-12);
        // A point outside the image reads it repeated, once or not.
        assert!((field.sample(x, y - 4.0, Filter::Bilinear, true) - 0.75).abs() < 1e-12);
        assert!((field.sample(1.5, 7.5, Filter::Nearest, true) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn frame_follows_the_pattern_y_axis() {
        let (u, v) = tangent_frame(DVec3::NEG_Z);
        assert_eq!((u, v), (DVec3::X, DVec3::Y));
        // A surface turned about x keeps u along x; v leans with it.
        let n = DVec3::new(0.0, 0.5, -0.75f64.sqrt());
        let (u, v) = tangent_frame(n);
        assert!((u - DVec3::X).length() < 1e-12);
        assert!((v - DVec3::new(0.0, 0.75f64.sqrt(), 0.5)).length() < 1e-12);
        // Along y, u falls back to x.
        assert_eq!(tangent_frame(DVec3::Y).0, DVec3::X);
        assert_eq!(tangent_frame(DVec3::NEG_Y).0, DVec3::X);
    }

    #[test]
    fn tilt_scales_with_bump_size_not_with_the_map() {
        // A ramp of 2 levels a pixel, bump_size 10, on a plane facing −z:
        // measured normal (−0.07819, 0, −0.99693), also with the map
        // scaled by 3; `scale <3, 1, 1>` divides the u tilt by 3.
        let ramp: Vec<u8> = (0..64 * 64).map(|i| 2 * (i % 64) as u8).collect();
        let img = image(64, 64, &ramp);
        let map = ImageMap::new("");
        let p = DVec3::new(0.4, 0.3, 0.0);
        for (scale, want_x) in [
            (DVec3::ONE, 0.07819),
            (DVec3::splat(3.0), 0.07819),
            (DVec3::new(3.0, 1.0, 1.0), 0.02614),
        ] {
            let bump = PreparedBumpMap::new(&img, &map, 10.0, false, DAffine3::from_scale(scale));
            let got = bump.perturb(p * scale, DVec3::NEG_Z);
            assert!(
                (got.x + want_x).abs() < 2e-5 && got.y.abs() < 1e-12,
                "{scale}: {got}"
            );
        }
    }
}
