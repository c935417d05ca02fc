//! LDR FLIP, the perceptual image difference of Andersson et al. 2020,
//! "FLIP: A Difference Evaluator for Alternating Images" (HPG 2020).
//!
//! Written here from the paper's description. Per pixel it yields an error
//! in `[0, 1]`; the mean over the image is the number the conformance report
//! quotes. The pipeline:
//!
//! 1. **Colour.** Both sRGB images go to linear RGB, then XYZ, then YCxCz
//!    (a linearised CIELAB: `Y = 116 y - 16`, `Cx = 500 (x - y)`,
//!    `Cz = 200 (y - z)`, relative to the D65 white of the sRGB primaries).
//! 2. **Spatial filtering.** Each YCxCz channel is convolved with a contrast
//!    sensitivity filter, a sum of Gaussians in visual degrees (achromatic,
//!    red-green and blue-yellow constants below), sized for the viewing
//!    condition given as pixels per degree (67 by default: a 0.7 m wide
//!    3840-pixel monitor seen from 0.7 m). Image borders are clamped.
//! 3. **Colour difference.** The filtered images go back to linear RGB,
//!    clamped to the unit cube, then to CIELAB with the Hunt effect
//!    (`a, b` scaled by `0.01 L`). The HyAB distance
//!    `|ΔL| + sqrt(Δa² + Δb²)` raised to `qc = 0.7` is remapped so that the
//!    lower `pc = 0.4` of the largest possible difference (that between
//!    Hunt-adjusted green and blue) covers `[0, pt = 0.95]` and the rest
//!    covers `[pt, 1]`.
//! 4. **Features.** On the unfiltered luminance `y`, edges (first
//!    derivative of a Gaussian of width `w = 0.082` degrees) and points
//!    (second derivative) are detected; their magnitudes' largest
//!    difference, scaled by `1/sqrt(2)` and raised to `qf = 0.5`, is the
//!    feature difference `ΔE_f`.
//! 5. **Result.** `ΔE = ΔE_c ^ (1 - ΔE_f)`: feature differences amplify
//!    colour differences.

use crate::image::RgbImage;
use std::f32::consts::PI;

/// Pixels per degree of visual angle assumed by FLIP's reference setup.
pub const DEFAULT_PIXELS_PER_DEGREE: f32 = 67.0;

const QC: f32 = 0.7;
const QF: f32 = 0.5;
const PC: f32 = 0.4;
const PT: f32 = 0.95;
/// Peak-to-trough width of the human edge detector, in degrees.
const EDGE_WIDTH: f32 = 0.082;

/// Contrast sensitivity filters as `(a, b)` Gaussian terms, per YCxCz
/// channel: `a * sqrt(pi / b) * exp(-pi² d² / b)` for distance `d` in degrees.
const CSF: [[(f32, f32); 2]; 3] = [
    [(1.0, 0.0047), (0.0, 1e-5)],
    [(1.0, 0.0053), (0.0, 1e-5)],
    [(34.1, 0.04), (13.5, 0.025)],
];

/// Linear sRGB to XYZ, the exact rational form of the sRGB primaries.
const RGB_TO_XYZ: [[f32; 3]; 3] = [
    [
        10135552.0 / 24577794.0,
        8788810.0 / 24577794.0,
        4435075.0 / 24577794.0,
    ],
    [
        2613072.0 / 12288897.0,
        8788810.0 / 12288897.0,
        887015.0 / 12288897.0,
    ],
    [
        1425312.0 / 73733382.0,
        8788810.0 / 73733382.0,
        70074185.0 / 73733382.0,
    ],
];

/// Why two images cannot be compared.
#[derive(Debug, PartialEq, Eq)]
pub enum FlipError {
    SizeMismatch {
        reference: (usize, usize),
        test: (usize, usize),
    },
    Empty,
}

impl std::fmt::Display for FlipError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FlipError::SizeMismatch { reference, test } => write!(
                f,
                "size mismatch: reference {}x{}, test {}x{}",
                reference.0, reference.1, test.0, test.1
            ),
            FlipError::Empty => write!(f, "empty image"),
        }
    }
}

impl std::error::Error for FlipError {}

/// Per-pixel FLIP errors, row-major.
#[derive(Clone, Debug)]
pub struct FlipMap {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
}

impl FlipMap {
    pub fn mean(&self) -> f64 {
        let sum: f64 = self.values.iter().map(|&v| f64::from(v)).sum();
        sum / self.values.len() as f64
    }
}

/// LDR FLIP of `test` against `reference` (both sRGB-encoded).
pub fn flip(
    reference: &RgbImage,
    test: &RgbImage,
    pixels_per_degree: f32,
) -> Result<FlipMap, FlipError> {
    let (w, h) = (reference.width, reference.height);
    if (w, h) != (test.width, test.height) {
        return Err(FlipError::SizeMismatch {
            reference: (w, h),
            test: (test.width, test.height),
        });
    }
    if w == 0 || h == 0 {
        return Err(FlipError::Empty);
    }
    let colour = ColourSpace::new();
    let ref_ycxcz = colour.to_ycxcz_planes(reference);
    let test_ycxcz = colour.to_ycxcz_planes(test);

    let filters = CsfFilters::new(pixels_per_degree);
    let ref_lab = colour.filtered_hunt_lab(&filters.apply(&ref_ycxcz));
    let test_lab = colour.filtered_hunt_lab(&filters.apply(&test_ycxcz));
    let cmax = colour.max_hunt_distance().powf(QC);

    let features = FeatureFilters::new(pixels_per_degree);
    let ref_features = features.detect(&luminance(&ref_ycxcz[0]));
    let test_features = features.detect(&luminance(&test_ycxcz[0]));

    let values = (0..w * h)
        .map(|i| {
            let delta_c = redistribute(hyab(ref_lab[i], test_lab[i]).powf(QC), cmax);
            let edge = (ref_features.edges[i] - test_features.edges[i]).abs();
            let point = (ref_features.points[i] - test_features.points[i]).abs();
            let delta_f = (edge.max(point) / std::f32::consts::SQRT_2).powf(QF);
            delta_c.powf(1.0 - delta_f)
        })
        .collect();
    Ok(FlipMap {
        width: w,
        height: h,
        values,
    })
}

/// PSNR in dB over the three sRGB channels, peak 1.0; infinite for
/// identical images.
pub fn psnr(reference: &RgbImage, test: &RgbImage) -> Result<f64, FlipError> {
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(FlipError::SizeMismatch {
            reference: (reference.width, reference.height),
            test: (test.width, test.height),
        });
    }
    if reference.pixels.is_empty() {
        return Err(FlipError::Empty);
    }
    let sum: f64 = reference
        .pixels
        .iter()
        .zip(&test.pixels)
        .flat_map(|(a, b)| (0..3).map(move |c| f64::from(a[c] - b[c]).powi(2)))
        .sum();
    let mse = sum / (3 * reference.pixels.len()) as f64;
    Ok(if mse == 0.0 {
        f64::INFINITY
    } else {
        -10.0 * mse.log10()
    })
}

/// A single-channel image.
#[derive(Clone, Debug)]
struct Plane {
    width: usize,
    height: usize,
    values: Vec<f32>,
}

impl Plane {
    fn at_clamped(&self, x: isize, y: isize) -> f32 {
        let x = x.clamp(0, self.width as isize - 1) as usize;
        let y = y.clamp(0, self.height as isize - 1) as usize;
        self.values[y * self.width + x]
    }

    /// Correlates with the separable kernel `kx(x) * ky(y)`, both of odd
    /// length and centred, clamping at the borders.
    fn filter_separable(&self, kx: &[f32], ky: &[f32]) -> Plane {
        let (w, h) = (self.width, self.height);
        let (rx, ry) = ((kx.len() / 2) as isize, (ky.len() / 2) as isize);
        let mut rows = Plane {
            width: w,
            height: h,
            values: vec![0.0; w * h],
        };
        for y in 0..h {
            for x in 0..w {
                rows.values[y * w + x] = kx
                    .iter()
                    .enumerate()
                    .map(|(k, &weight)| {
                        weight * self.at_clamped(x as isize + k as isize - rx, y as isize)
                    })
                    .sum();
            }
        }
        let mut out = Plane {
            width: w,
            height: h,
            values: vec![0.0; w * h],
        };
        for y in 0..h {
            for x in 0..w {
                out.values[y * w + x] = ky
                    .iter()
                    .enumerate()
                    .map(|(k, &weight)| {
                        weight * rows.at_clamped(x as isize, y as isize + k as isize - ry)
                    })
                    .sum();
            }
        }
        out
    }
}

fn mat_mul(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

fn invert(m: &[[f32; 3]; 3]) -> [[f32; 3]; 3] {
    let m = m.map(|row| row.map(f64::from));
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    let det = m[0][0] * cof(1, 2, 1, 2) - m[0][1] * cof(1, 2, 0, 2) + m[0][2] * cof(1, 2, 0, 1);
    let adj = [
        [cof(1, 2, 1, 2), -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
        [-cof(1, 2, 0, 2), cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
        [cof(1, 2, 0, 1), -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
    ];
    adj.map(|row| row.map(|v| (v / det) as f32))
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The colour transforms, with the white point taken from the primaries.
struct ColourSpace {
    xyz_to_rgb: [[f32; 3]; 3],
    white: [f32; 3],
}

impl ColourSpace {
    fn new() -> Self {
        ColourSpace {
            xyz_to_rgb: invert(&RGB_TO_XYZ),
            white: mat_mul(&RGB_TO_XYZ, [1.0, 1.0, 1.0]),
        }
    }

    /// sRGB image to three YCxCz planes.
    fn to_ycxcz_planes(&self, image: &RgbImage) -> [Plane; 3] {
        let mut planes = [0, 1, 2].map(|_| Plane {
            width: image.width,
            height: image.height,
            values: Vec::with_capacity(image.pixels.len()),
        });
        for p in &image.pixels {
            let xyz = mat_mul(&RGB_TO_XYZ, p.map(srgb_to_linear));
            let [x, y, z] = [0, 1, 2].map(|i| xyz[i] / self.white[i]);
            planes[0].values.push(116.0 * y - 16.0);
            planes[1].values.push(500.0 * (x - y));
            planes[2].values.push(200.0 * (y - z));
        }
        planes
    }

    fn ycxcz_to_linear_rgb(&self, ycxcz: [f32; 3]) -> [f32; 3] {
        let y = (ycxcz[0] + 16.0) / 116.0;
        let x = ycxcz[1] / 500.0 + y;
        let z = y - ycxcz[2] / 200.0;
        let xyz = [x * self.white[0], y * self.white[1], z * self.white[2]];
        mat_mul(&self.xyz_to_rgb, xyz)
    }

    fn linear_rgb_to_hunt_lab(&self, rgb: [f32; 3]) -> [f32; 3] {
        let xyz = mat_mul(&RGB_TO_XYZ, rgb);
        let f = |t: f32| {
            const DELTA: f32 = 6.0 / 29.0;
            if t > DELTA * DELTA * DELTA {
                t.cbrt()
            } else {
                t / (3.0 * DELTA * DELTA) + 4.0 / 29.0
            }
        };
        let [fx, fy, fz] = [0, 1, 2].map(|i| f(xyz[i] / self.white[i]));
        let l = 116.0 * fy - 16.0;
        let a = 500.0 * (fx - fy);
        let b = 200.0 * (fy - fz);
        // Hunt effect: chroma appears weaker at low luminance.
        [l, 0.01 * l * a, 0.01 * l * b]
    }

    /// Filtered YCxCz planes to Hunt-adjusted CIELAB per pixel.
    fn filtered_hunt_lab(&self, planes: &[Plane; 3]) -> Vec<[f32; 3]> {
        (0..planes[0].values.len())
            .map(|i| {
                let rgb = self
                    .ycxcz_to_linear_rgb([0, 1, 2].map(|c| planes[c].values[i]))
                    .map(|c| c.clamp(0.0, 1.0));
                self.linear_rgb_to_hunt_lab(rgb)
            })
            .collect()
    }

    /// HyAB distance between Hunt-adjusted pure green and pure blue, the
    /// largest colour difference FLIP expects.
    fn max_hunt_distance(&self) -> f32 {
        hyab(
            self.linear_rgb_to_hunt_lab([0.0, 1.0, 0.0]),
            self.linear_rgb_to_hunt_lab([0.0, 0.0, 1.0]),
        )
    }
}

fn hyab(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).abs() + ((a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Maps `[0, pc*cmax)` to `[0, pt)` and `[pc*cmax, cmax]` to `[pt, 1]`.
fn redistribute(power_delta: f32, cmax: f32) -> f32 {
    let knee = PC * cmax;
    if power_delta < knee {
        PT / knee * power_delta
    } else {
        PT + (power_delta - knee) / (cmax - knee) * (1.0 - PT)
    }
}

/// Luminance `y` in `[0, 1]` from the YCxCz `Y` plane.
fn luminance(y_plane: &Plane) -> Plane {
    Plane {
        width: y_plane.width,
        height: y_plane.height,
        values: y_plane.values.iter().map(|&v| (v + 16.0) / 116.0).collect(),
    }
}

/// One channel's filter: a weighted sum of separable, normalised Gaussians.
struct Csf {
    terms: Vec<(f32, Vec<f32>)>,
}

struct CsfFilters {
    channels: [Csf; 3],
}

impl CsfFilters {
    fn new(pixels_per_degree: f32) -> Self {
        let max_b = CSF.iter().flatten().map(|&(_, b)| b).fold(0.0f32, f32::max);
        let radius = (3.0 * (max_b / (2.0 * PI * PI)).sqrt() * pixels_per_degree).ceil() as isize;
        let dx = 1.0 / pixels_per_degree;
        let channels = CSF.map(|terms| {
            // The 2D kernel is sum_i a_i sqrt(pi/b_i) g_i(x) g_i(y), then
            // normalised to unit sum; each term is separable.
            let mut weighted: Vec<(f32, Vec<f32>)> = terms
                .iter()
                .filter(|&&(a, _)| a > 0.0)
                .map(|&(a, b)| {
                    let g: Vec<f32> = (-radius..=radius)
                        .map(|i| {
                            let d = i as f32 * dx;
                            (-PI * PI * d * d / b).exp()
                        })
                        .collect();
                    let sum: f32 = g.iter().sum();
                    let weight = a * (PI / b).sqrt() * sum * sum;
                    (weight, g.iter().map(|v| v / sum).collect())
                })
                .collect();
            let total: f32 = weighted.iter().map(|(w, _)| w).sum();
            for (w, _) in &mut weighted {
                *w /= total;
            }
            Csf { terms: weighted }
        });
        CsfFilters { channels }
    }

    fn apply(&self, planes: &[Plane; 3]) -> [Plane; 3] {
        [0, 1, 2].map(|c| {
            let mut out = Plane {
                width: planes[c].width,
                height: planes[c].height,
                values: vec![0.0; planes[c].values.len()],
            };
            for (weight, kernel) in &self.channels[c].terms {
                let filtered = planes[c].filter_separable(kernel, kernel);
                for (o, v) in out.values.iter_mut().zip(&filtered.values) {
                    *o += weight * v;
                }
            }
            out
        })
    }
}

struct Features {
    edges: Vec<f32>,
    points: Vec<f32>,
}

/// Edge and point detectors as separable kernels: the derivative factor
/// along one axis times a normalised Gaussian along the other.
struct FeatureFilters {
    gaussian: Vec<f32>,
    edge: Vec<f32>,
    point: Vec<f32>,
}

impl FeatureFilters {
    fn new(pixels_per_degree: f32) -> Self {
        let sd = 0.5 * EDGE_WIDTH * pixels_per_degree;
        let radius = (3.0 * sd).ceil() as isize;
        let taps: Vec<f32> = (-radius..=radius).map(|i| i as f32).collect();
        let g: Vec<f32> = taps
            .iter()
            .map(|x| (-x * x / (2.0 * sd * sd)).exp())
            .collect();
        let g_sum: f32 = g.iter().sum();
        let gaussian = g.iter().map(|v| v / g_sum).collect();
        let edge = normalise_signed(taps.iter().zip(&g).map(|(x, g)| -x * g).collect());
        let point = normalise_signed(
            taps.iter()
                .zip(&g)
                .map(|(x, g)| (x * x / (sd * sd) - 1.0) * g)
                .collect(),
        );
        FeatureFilters {
            gaussian,
            edge,
            point,
        }
    }

    fn detect(&self, y: &Plane) -> Features {
        let magnitude = |kernel: &[f32]| -> Vec<f32> {
            let along_x = y.filter_separable(kernel, &self.gaussian);
            let along_y = y.filter_separable(&self.gaussian, kernel);
            along_x
                .values
                .iter()
                .zip(&along_y.values)
                .map(|(a, b)| a.hypot(*b))
                .collect()
        };
        Features {
            edges: magnitude(&self.edge),
            points: magnitude(&self.point),
        }
    }
}

/// Scales positive weights to sum to 1 and negative weights to sum to -1.
fn normalise_signed(mut kernel: Vec<f32>) -> Vec<f32> {
    let positive: f32 = kernel.iter().filter(|v| **v > 0.0).sum();
    let negative: f32 = -kernel.iter().filter(|v| **v < 0.0).sum::<f32>();
    for v in &mut kernel {
        if *v > 0.0 {
            *v /= positive;
        } else if *v < 0.0 {
            *v /= negative;
        }
    }
    kernel
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: usize = 40;
    const H: usize = 30;

    /// An image from 8-bit values, so that the same integers can be fed to
    /// NVIDIA's reference implementation (`flip-evaluator` on PyPI).
    fn image(f: impl Fn(usize, usize, usize) -> i64) -> RgbImage {
        RgbImage::from_fn(W, H, |x, y| {
            [0, 1, 2].map(|c| f(x, y, c).clamp(0, 255) as f32 / 255.0)
        })
    }

    fn mean_flip(a: &RgbImage, b: &RgbImage) -> f64 {
        flip(a, b, DEFAULT_PIXELS_PER_DEGREE).unwrap().mean()
    }

    fn pattern(x: usize, y: usize, c: usize) -> i64 {
        ((x * 37 + y * 91 + c * 50 + (x * y) % 23 * 11) % 256) as i64
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = image(pattern);
        let map = flip(&a, &a, DEFAULT_PIXELS_PER_DEGREE).unwrap();
        assert!(map.values.iter().all(|&v| v == 0.0));
        assert_eq!(psnr(&a, &a).unwrap(), f64::INFINITY);
    }

    // Expected means below come from flip-evaluator 1.7 (NVIDIA's reference,
    // LDR mode, 67 PPD) run on the same 40x30 8-bit images.

    #[test]
    fn black_against_white_is_near_one() {
        let mean = mean_flip(&image(|_, _, _| 0), &image(|_, _, _| 255));
        assert!((mean - 0.967_397).abs() < 1e-4, "{mean}");
    }

    #[test]
    fn red_against_green() {
        let red = image(|_, _, c| if c == 0 { 255 } else { 0 });
        let green = image(|_, _, c| if c == 1 { 255 } else { 0 });
        let mean = mean_flip(&red, &green);
        assert!((mean - 0.986_681).abs() < 1e-4, "{mean}");
    }

    #[test]
    fn shifted_square_shows_edges_only() {
        let square = |x0: usize| {
            move |x: usize, y: usize, _| {
                if (x0..x0 + 10).contains(&x) && (8..18).contains(&y) {
                    255
                } else {
                    0
                }
            }
        };
        let map = flip(
            &image(square(10)),
            &image(square(11)),
            DEFAULT_PIXELS_PER_DEGREE,
        )
        .unwrap();
        let mean = map.mean();
        assert!((mean - 0.067_370).abs() < 1e-4, "{mean}");
        assert_eq!(map.values[0], 0.0);
        assert!((map.values[8 * W + 10] - 0.593_254).abs() < 5e-4);
    }

    #[test]
    fn small_noise_gives_small_error() {
        let noisy = image(|x, y, c| pattern(x, y, c) + ((x * 7 + y * 13 + c * 5) % 7) as i64 - 3);
        let mean = mean_flip(&image(pattern), &noisy);
        assert!((mean - 0.045_436).abs() < 1e-4, "{mean}");
        let p = psnr(&image(pattern), &noisy).unwrap();
        assert!(p > 35.0 && p < 45.0, "{p}");
    }

    #[test]
    fn brightness_offset_on_gradient() {
        let base = |x: usize, _: usize, c: usize| ((x * 6 + c * 20) % 256) as i64;
        let mean = mean_flip(&image(base), &image(|x, y, c| base(x, y, c) + 8));
        assert!((mean - 0.170_082).abs() < 1e-4, "{mean}");
    }

    #[test]
    fn errors_stay_in_unit_range() {
        let a = image(pattern);
        let b = image(|x, y, c| 255 - pattern(y % W, x % H, (c + 1) % 3));
        let map = flip(&a, &b, DEFAULT_PIXELS_PER_DEGREE).unwrap();
        assert!(map.values.iter().all(|v| (0.0..=1.0).contains(v)));
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let a = RgbImage::from_fn(4, 4, |_, _| [0.0; 3]);
        let b = RgbImage::from_fn(4, 5, |_, _| [0.0; 3]);
        assert!(matches!(
            flip(&a, &b, DEFAULT_PIXELS_PER_DEGREE),
            Err(FlipError::SizeMismatch { .. })
        ));
        assert!(psnr(&a, &b).is_err());
        let empty = RgbImage::from_fn(0, 0, |_, _| [0.0; 3]);
        assert_eq!(flip(&empty, &empty, 67.0).unwrap_err(), FlipError::Empty);
    }

    #[test]
    fn one_pixel_images_work() {
        let a = RgbImage::from_fn(1, 1, |_, _| [0.2, 0.4, 0.6]);
        let b = RgbImage::from_fn(1, 1, |_, _| [0.2, 0.4, 0.7]);
        let mean = flip(&a, &b, DEFAULT_PIXELS_PER_DEGREE).unwrap().mean();
        assert!(mean > 0.0 && mean < 0.5, "{mean}");
    }
}
