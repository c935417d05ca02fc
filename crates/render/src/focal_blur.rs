//! Focal blur: many rays per pixel through a round lens.
//!
//! ```pov
//! camera { ... aperture 0.4 blur_samples [MIN,] MAX focal_point <0,0,5>
//!          confidence 0.9 variance 1/128 }
//! ```
//!
//! As POV-Ray's manual describes it: each ray starts at a point of a lens
//! of diameter `aperture` centred on the camera location, and passes
//! through the point where the pinhole ray meets the plane in focus (the
//! plane through `focal_point` facing the camera). Lens points come from a
//! hexagonal pattern when `blur_samples` is 4, 7, 19 or 37 and from a
//! Halton sequence in the disc otherwise; each ray is also jittered inside
//! its pixel. After `MIN` samples, sampling stops as soon as the mean is
//! within `variance` of the true colour with probability `confidence`.
//!
//! Determinism: the lens sequence is fixed and the jitter is a hash of the
//! pixel and sample number, so the image does not depend on tile order.
//!
//! Every sample but the first depends only on the pixel and the sample
//! number, not on the position inside the pixel: a pixel's centre sample
//! and its anti-aliasing supersamples share them. They are kept for the
//! last pixel traced, and while a tile is anti-aliased for all of its
//! pixels (`PixelSamples`), and reused, so a supersampled pixel traces its
//! later lens samples once instead of once per supersample.

use crate::camera::FocalBlur;
use crate::trace::{Radiance, TraceContext, Tracer};
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::hash::{BuildHasherDefault, Hasher};

/// The mean colour of the pixel at (`x`, `y`) over lens samples.
pub fn trace(
    tracer: &Tracer,
    blur: &FocalBlur,
    x: f64,
    y: f64,
    ctx: &mut TraceContext,
) -> Radiance {
    let n_max = blur.max_samples.max(1);
    let z = blur.z;
    let (fx, fy) = (x.floor(), y.floor());
    let (px, py) = (fx as i64 as u64, fy as i64 as u64);
    let reuse = tracer.rays_independent();
    ctx.lens_samples
        .select(reuse.then_some((px, py)), n_max as usize - 1);
    let mut sum = DVec3::ZERO;
    let mut sum_sq = DVec3::ZERO;
    let mut transparency = 0.0;
    let mut n = 0u32;
    while n < n_max {
        let known = (n as usize)
            .checked_sub(1)
            .and_then(|i| ctx.lens_samples.samples.get(i).copied());
        let (c, t) = match known {
            Some(s) => s,
            None => {
                let lens = blur
                    .lens
                    .get(n as usize)
                    .copied()
                    .unwrap_or_else(|| lens_point(n, n_max));
                let (jx, jy) = hash2(px, py, n as u64);
                // The first ray goes through the pixel position itself.
                let (sx, sy) = if n == 0 { (x, y) } else { (fx + jx, fy + jy) };
                let r = match tracer.camera.ray_through_lens(sx, sy, lens) {
                    Some(ray) => tracer.trace_camera_ray(&ray, ctx),
                    None => Radiance::NO_RAY,
                };
                let s = (r.color.clamp(DVec3::ZERO, DVec3::ONE), r.transparency);
                // Samples are found in order: sample n is the n-th kept.
                if n > 0 && reuse {
                    ctx.lens_samples.samples.push(s);
                }
                s
            }
        };
        sum += c;
        sum_sq += c * c;
        transparency += t;
        n += 1;
        if n >= blur.min_samples.max(2) {
            let nf = n as f64;
            // `nf / (nf - 1)` and `z² / nf`, computed once per camera.
            let (bessel, scale) = blur
                .stop_factors
                .get(n as usize)
                .copied()
                .unwrap_or_else(|| stop_factor(z, n));
            let mean = sum / nf;
            let var = ((sum_sq / nf - mean * mean) * bessel).max(DVec3::ZERO);
            // Half width of the confidence interval of the mean, squared.
            let spread = var * scale;
            // The components are never NaN (colours are clamped, `max`
            // drops NaN), so this is `spread.max_element() <= variance`.
            if spread.x <= blur.variance && spread.y <= blur.variance && spread.z <= blur.variance {
                break;
            }
        }
    }
    Radiance {
        color: sum / n as f64,
        transparency: transparency / n as f64,
    }
}

/// A lens sample: colour (clamped) and transparency.
type LensSample = (DVec3, f64);

/// The lens samples after the first of the current pixel, in order
/// (samples 1, 2, ...), and, while `keep` is on, those of the other pixels
/// traced since, by pixel (as `trace` names it: the floor of its position,
/// cast through i64). Vectors no longer needed are kept for later pixels
/// (`spare`) and new ones are made with room for a pixel's samples: each
/// pixel's vector was grown several times, and hashing the pixel with
/// SipHash cost more than the test of a sample (together about 4% of
/// camera_blur.pov).
#[derive(Default)]
pub(crate) struct PixelSamples {
    pixel: Option<(u64, u64)>,
    samples: Vec<LensSample>,
    keep: bool,
    kept: HashMap<(u64, u64), Vec<LensSample>, BuildHasherDefault<PixelHasher>>,
    spare: Vec<Vec<LensSample>>,
}

impl PixelSamples {
    /// Makes `pixel` current, with the samples known for it (none for
    /// `None`); a pixel without any gets room for `room` of them (at most
    /// 64).
    fn select(&mut self, pixel: Option<(u64, u64)>, room: usize) {
        if pixel.is_some() && pixel == self.pixel {
            return;
        }
        let before = std::mem::take(&mut self.samples);
        match self.pixel {
            Some(p) if self.keep && !before.is_empty() => {
                if let Some(old) = self.kept.insert(p, before) {
                    recycle(&mut self.spare, old);
                }
            }
            _ => recycle(&mut self.spare, before),
        }
        let known = match pixel {
            Some(p) if self.keep => self.kept.remove(&p),
            _ => None,
        };
        self.samples = known.unwrap_or_else(|| {
            self.spare
                .pop()
                .unwrap_or_else(|| Vec::with_capacity(room.min(64)))
        });
        self.pixel = pixel;
    }

    /// Starts (`true`) or ends keeping the samples of every pixel, not only
    /// the current one's; either way the samples kept so far are dropped.
    pub(crate) fn keep_all(&mut self, on: bool) {
        for (_, v) in self.kept.drain() {
            recycle(&mut self.spare, v);
        }
        self.keep = on;
    }

    /// Forgets every pixel's samples and stops keeping them all, as a new
    /// `PixelSamples` (keeping the vectors' allocations).
    pub(crate) fn clear(&mut self) {
        self.keep_all(false);
        recycle(&mut self.spare, std::mem::take(&mut self.samples));
        self.pixel = None;
    }

    /// Forgets the samples of pixel (`x`, `y`).
    pub(crate) fn forget(&mut self, x: i64, y: i64) {
        let p = (x as u64, y as u64);
        if self.pixel == Some(p) {
            self.pixel = None;
            self.samples.clear();
        }
        if let Some(v) = self.kept.remove(&p) {
            recycle(&mut self.spare, v);
        }
    }
}

/// Keeps `v`'s allocation for a later pixel.
fn recycle(spare: &mut Vec<Vec<LensSample>>, mut v: Vec<LensSample>) {
    if v.capacity() > 0 {
        v.clear();
        spare.push(v);
    }
}

/// A hasher for pixel coordinates (two `u64`s): one multiply-rotate step
/// per word (as FxHash), where the map's order never matters.
#[derive(Default)]
pub(crate) struct PixelHasher(u64);

impl Hasher for PixelHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// The lens points of the first sample numbers (at most 4096) for `total`
/// samples, computed once per camera (they took a fifth of a blurred
/// pixel's time when computed per ray).
pub(crate) fn lens_points(total: u32) -> Vec<DVec2> {
    let total = total.max(1);
    (0..total.min(4096)).map(|i| lens_point(i, total)).collect()
}

/// Per sample count `n` (index, up to 4096): the factors of the stopping
/// test, `n / (n − 1)` (the unbiased variance) and `z² / n` (the squared
/// confidence half width of the mean per unit variance), computed once per
/// camera instead of by two divisions per sample.
pub(crate) fn stop_factors(z: f64, total: u32) -> Vec<(f64, f64)> {
    (0..=total.clamp(1, 4096))
        .map(|n| stop_factor(z, n))
        .collect()
}

fn stop_factor(z: f64, n: u32) -> (f64, f64) {
    let nf = n as f64;
    (nf / (nf - 1.0), z * z / nf)
}

/// The two-sided normal quantile for a confidence in [0, 1).
pub(crate) fn confidence_z(confidence: f64) -> f64 {
    let p = confidence.clamp(0.0, 0.999_999);
    // Inverse error function by Newton's method on erf(z/√2) = p.
    let mut z: f64 = 1.0;
    for _ in 0..50 {
        let f = erf(z / std::f64::consts::SQRT_2) - p;
        let df = (2.0 / std::f64::consts::PI).sqrt() * (-z * z / 2.0).exp();
        let step = f / df.max(1e-12);
        z -= step;
        if step.abs() < 1e-12 {
            break;
        }
    }
    z.max(0.0)
}

/// Abramowitz–Stegun 7.1.26 (error below 1.5e-7, enough for a threshold).
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t
            + 0.254_829_592)
            * t
            * (-x * x).exp();
    if x >= 0.0 {
        y
    } else {
        -y
    }
}

/// The `i`-th lens point in the unit disc for `total` samples.
fn lens_point(i: u32, total: u32) -> DVec2 {
    if let Some(rings) = hex_rings(total) {
        return hex_point(i, rings);
    }
    if i == 0 {
        return DVec2::ZERO;
    }
    let r = halton(i, 2).sqrt();
    let a = TAU * halton(i, 3);
    DVec2::new(r * a.cos(), r * a.sin())
}

/// Sample counts that fill whole hexagonal rings: 7 = 1 + 6, 19 = 7 + 12,
/// 37 = 19 + 18 (4 is the centre and a triangle).
fn hex_rings(total: u32) -> Option<u32> {
    match total {
        4 => Some(0),
        7 => Some(1),
        19 => Some(2),
        37 => Some(3),
        _ => None,
    }
}

fn hex_point(i: u32, rings: u32) -> DVec2 {
    if i == 0 {
        return DVec2::ZERO;
    }
    if rings == 0 {
        let a = TAU * (i - 1) as f64 / 3.0 + TAU / 4.0;
        return DVec2::new(a.cos(), a.sin());
    }
    // Ring k holds 6k points; walk the hexagon's sides.
    let mut k = 1;
    let mut j = i - 1;
    while j >= 6 * k {
        j -= 6 * k;
        k += 1;
    }
    let side = j / k;
    let step = j % k;
    let corner = |s: u32| {
        let a = TAU * s as f64 / 6.0;
        DVec2::new(a.cos(), a.sin())
    };
    let p = corner(side) * k as f64 + (corner(side + 1) - corner(side)) * step as f64;
    p / rings as f64
}

/// Van der Corput radical inverse of `i` in `base`.
fn halton(mut i: u32, base: u32) -> f64 {
    let mut f = 1.0;
    let mut r = 0.0;
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

/// Two numbers in [0, 1) from a pixel and sample number.
fn hash2(x: u64, y: u64, i: u64) -> (f64, f64) {
    let mut h = x.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ y.wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ i.wrapping_mul(0x1656_67B1_9E37_79F9)
        ^ 0x5851_F42D_4C95_7F2D;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lens_points_lie_in_the_disc() {
        for total in [4, 7, 19, 37, 10, 100] {
            for i in 0..total {
                assert!(lens_point(i, total).length() <= 1.0 + 1e-12, "{total} {i}");
            }
        }
    }

    #[test]
    fn hexagonal_rings_are_distinct() {
        let pts: Vec<DVec2> = (0..37).map(|i| hex_point(i, 3)).collect();
        for (a, p) in pts.iter().enumerate() {
            for q in &pts[a + 1..] {
                assert!((*p - *q).length() > 0.1);
            }
        }
    }

    /// A blurred camera over a checkered plane and a sphere, with `min`
    /// to `max` lens samples.
    fn blurred_scene(min: u32, max: u32) -> scene::Scene {
        use scene::{Color, Object, Pigment, PlainTexture, Shape, Span, Texture};
        let mut s = scene::Scene::default();
        s.camera.location = DVec3::new(0.0, 2.0, -7.0);
        s.camera.aperture = 0.8;
        s.camera.blur_samples = (min, max);
        s.camera.focal_point = DVec3::new(0.0, 2.0, 0.0);
        s.camera.variance = 1e-5;
        s.lights.push(scene::LightSource {
            location: DVec3::new(-5.0, 10.0, -8.0),
            ..Default::default()
        });
        let textured = |shape: Shape, color: Color| {
            let mut o = Object::new(shape, Span::default());
            o.texture = Some(Texture::Plain(Box::new(PlainTexture {
                pigment: Pigment::solid(color),
                normal: None,
                finish: Default::default(),
            })));
            o
        };
        s.objects.push(textured(
            Shape::Sphere {
                center: DVec3::new(0.0, 2.0, 0.0),
                radius: 1.0,
            },
            Color::rgb(1.0, 0.5, 0.3),
        ));
        s.objects.push(textured(
            Shape::Plane {
                normal: DVec3::Y,
                distance: 0.0,
            },
            Color::gray(0.8),
        ));
        s
    }

    /// A pixel's supersamples reuse the lens samples the previous position
    /// in the pixel traced: each gives what it gives traced alone, whether
    /// it needs fewer samples than the one before or more.
    #[test]
    fn reused_lens_samples_change_nothing() {
        let s = blurred_scene(4, 30);
        let tracer = Tracer::new(&s, 40, 30, &Default::default());
        let blur = tracer.camera.blur.as_ref().expect("blurred camera");
        let alone = |x: f64, y: f64| trace(&tracer, blur, x, y, &mut TraceContext::default());
        let mut ctx = TraceContext::default();
        let mut distinct = 0;
        for (px, py) in [(24.0, 15.0), (20.0, 27.0), (20.0, 15.0)] {
            let mut first = None;
            for (dx, dy) in [(0.5, 0.5), (0.1, 0.2), (0.9, 0.7), (0.3, 0.95)] {
                let (x, y) = (px + dx, py + dy);
                let got = trace(&tracer, blur, x, y, &mut ctx);
                let want = alone(x, y);
                assert_eq!(got.color, want.color, "at ({x}, {y})");
                assert_eq!(got.transparency, want.transparency, "at ({x}, {y})");
                if *first.get_or_insert(want.color) != want.color {
                    distinct += 1;
                }
            }
        }
        // The first sample differs inside a pixel, so results do too: the
        // reuse is not just handing back the whole pixel.
        assert!(distinct > 0);
        // Kept for every pixel: positions of three pixels, interleaved.
        let mut ctx = TraceContext::default();
        ctx.lens_samples.keep_all(true);
        for (dx, dy) in [(0.5, 0.5), (0.1, 0.2), (0.9, 0.7)] {
            for (px, py) in [(24.0, 15.0), (20.0, 27.0), (20.0, 15.0)] {
                let (x, y) = (px + dx, py + dy);
                let got = trace(&tracer, blur, x, y, &mut ctx);
                let want = alone(x, y);
                assert_eq!(got.color, want.color, "at ({x}, {y})");
                assert_eq!(got.transparency, want.transparency, "at ({x}, {y})");
            }
        }
        assert_eq!(ctx.lens_samples.kept.len(), 2);
    }

    #[test]
    fn confidence_quantiles() {
        assert!((confidence_z(0.9) - 1.6449).abs() < 1e-3);
        assert!((confidence_z(0.95) - 1.96).abs() < 1e-3);
    }
}
