//! Textures prepared for rendering: patterns get their inverse transforms
//! and warps precomputed, images are loaded once, and evaluation at a hit
//! point yields the stack of lit layers the integrator shades.
//!
//! ```pov
//! texture { pigment { checker color Red color White } finish { phong 1 } }
//! texture { T1 } texture { T2 }            // layered: T2 over T1
//! texture { gradient y texture_map { [0 T1] [1 T2] } }
//! pigment { average pigment_map { [1 P1] [2 P2] } }
//! pigment { image_map { png "a.png" map_type 1 } }
//! ```

pub mod bump_map;
pub mod crackle;
pub mod density;
pub mod image;
pub mod normal;
pub mod pattern;
pub mod pavement;
pub mod tiling;
pub mod warp;

/// POV-Ray's noise lives in `scene` (pure math the scene language's
/// functions use too).
pub use scene::noise;

use glam::{DAffine3, DVec2, DVec3};
use image::{map_point, Filter, Image, ImageSpace};
use noise::NoiseGenerator;
use normal::PreparedNormal;
pub use pattern::PreparedPattern;
use scene::{Color, Finish, ImageMap, Pattern, Pigment, PigmentKind, Scene, Texture};
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

/// An image file with the gamma the scene decodes it with.
/// File, `gamma` override, and whether it is loaded raw (bump maps).
type ImageKey = (String, Option<u64>, bool);

/// What preparing textures needs from the scene, and the image cache
/// (each file is read once, however many textures name it).
#[derive(Debug, Default)]
pub struct TextureContext {
    pub noise_generator: NoiseGenerator,
    /// `global_settings { number_of_waves }` (ripples and waves); 0 means
    /// POV-Ray's default, 10.
    pub number_of_waves: u32,
    pub image_space: image::ImageSpace,
    images: RefCell<HashMap<ImageKey, Option<Arc<Image>>>>,
    /// Images that could not be loaded; they render as grey pigments and
    /// flat normals. The caller reports them.
    pub errors: RefCell<Vec<image::ImageError>>,
}

impl TextureContext {
    pub fn new(scene: &Scene) -> Self {
        TextureContext {
            noise_generator: NoiseGenerator::from_number(scene.global.noise_generator),
            number_of_waves: scene.global.number_of_waves,
            image_space: image::ImageSpace::for_scene(
                scene.global.assumed_gamma,
                scene.declared_version,
            ),
            ..Default::default()
        }
    }

    /// The decoded image a map names, loaded on first use.
    pub fn image(&self, map: &ImageMap) -> Option<Arc<Image>> {
        let img = self.image_in(map, self.image_space)?;
        if (!map.filter.is_empty() || !map.transmit.is_empty()) && img.indices.is_none() {
            self.errors.borrow_mut().push(image::ImageError::NoPalette {
                path: map.path.clone(),
            });
        }
        Some(img)
    }

    /// The image of a `bump_map` or `image_pattern`: its file values as
    /// they are, unless the map gives a `gamma` (POV-Ray reads a greyscale
    /// ramp as an even slope whatever assumed_gamma is; measured).
    pub fn raw_image(&self, map: &ImageMap) -> Option<Arc<Image>> {
        self.image_in(map, ImageSpace::Legacy)
    }

    fn image_in(&self, map: &ImageMap, space: ImageSpace) -> Option<Arc<Image>> {
        let key = (
            map.path.clone(),
            map.gamma.map(f64::to_bits),
            space == ImageSpace::Legacy,
        );
        if let Some(hit) = self.images.borrow().get(&key) {
            return hit.clone();
        }
        let loaded = match Image::load_into(&map.path, map.gamma, space) {
            Ok(img) => Some(Arc::new(img)),
            Err(e) => {
                self.errors.borrow_mut().push(e);
                None
            }
        };
        self.images.borrow_mut().insert(key, loaded.clone());
        loaded
    }
}

#[derive(Clone, Debug)]
pub enum PreparedPigment {
    Solid(Color),
    ColorMapped {
        pattern: PreparedPattern,
        map: Vec<(f64, Color)>,
    },
    PigmentMapped {
        pattern: PreparedPattern,
        map: Vec<(f64, PreparedPigment)>,
    },
    /// `average`: the map's pigments weighted by their map values.
    Average(Vec<(f64, PreparedPigment)>),
    Image {
        image: Arc<Image>,
        map: Box<ImageMap>,
        pattern_from_world: DAffine3,
        /// The pigment's turbulence and warps, when it has any.
        modifiers: Option<Box<PreparedPattern>>,
    },
    /// `image_pattern`: the image's grey value (or alpha) through a map.
    ImagePattern {
        image: Arc<Image>,
        map: Box<ImageMap>,
        pattern: PreparedPattern,
        colors: Vec<(f64, Color)>,
    },
    /// An image that could not be loaded.
    Missing,
}

impl PreparedPigment {
    pub fn new(p: &Pigment, ctx: &TextureContext) -> Self {
        match &p.kind {
            PigmentKind::Solid(c) => PreparedPigment::Solid(*c),
            PigmentKind::ColorMapped { pattern, map } => {
                let prepared = PreparedPattern::with_context(pattern, ctx);
                let map = if map.is_empty() {
                    &scene::texture::default_color_map(&pattern.pattern)
                } else {
                    map
                };
                if let Pattern::ImagePattern(im) = &pattern.pattern {
                    // Measured: image_pattern reads the file's values as
                    // they are, without decoding their gamma, whatever
                    // assumed_gamma is.
                    return match ctx.raw_image(im) {
                        Some(image) => PreparedPigment::ImagePattern {
                            image,
                            map: im.clone(),
                            pattern: prepared,
                            colors: map.clone(),
                        },
                        None => PreparedPigment::Missing,
                    };
                }
                PreparedPigment::ColorMapped {
                    pattern: prepared,
                    map: map.clone(),
                }
            }
            PigmentKind::PigmentMapped { pattern, map } => {
                let map = map
                    .iter()
                    .map(|(v, p)| (*v, PreparedPigment::new(p, ctx)))
                    .collect();
                if matches!(pattern.pattern, Pattern::Average) {
                    return PreparedPigment::Average(map);
                }
                PreparedPigment::PigmentMapped {
                    pattern: PreparedPattern::with_context(pattern, ctx),
                    map,
                }
            }
            PigmentKind::Image(im) => match ctx.image(im) {
                Some(image) => PreparedPigment::Image {
                    image,
                    map: im.clone(),
                    pattern_from_world: p.transform.world_from_local.inverse(),
                    modifiers: im
                        .modifiers
                        .as_ref()
                        .map(|s| Box::new(PreparedPattern::with_context(s, ctx))),
                },
                None => PreparedPigment::Missing,
            },
        }
    }

    /// The colour at a world point (for sky spheres: a direction).
    pub fn color_at(&self, p: DVec3) -> Color {
        self.color_at_normal(p, DVec3::ZERO)
    }

    /// The colour at a world point with unit normal `n` (slope patterns
    /// read it).
    pub fn color_at_normal(&self, p: DVec3, n: DVec3) -> Color {
        match self {
            PreparedPigment::Solid(c) => *c,
            PreparedPigment::ColorMapped { pattern, map } => {
                let v = pattern.value(p, n);
                if pattern.block {
                    block_entry(map, v).map(|(_, c)| *c).unwrap_or(Color::BLACK)
                } else {
                    map_lookup(map, v, |a, b, k| a.lerp(*b, k)).unwrap_or(Color::BLACK)
                }
            }
            PreparedPigment::PigmentMapped { pattern, map } => {
                let v = pattern.value(p, n);
                if pattern.block {
                    return block_entry(map, v)
                        .map(|(_, pg)| pg.color_at_normal(p, n))
                        .unwrap_or(Color::BLACK);
                }
                match map_bracket(map, v) {
                    (Some(a), Some(b), k) if k > 0.0 => map[a]
                        .1
                        .color_at_normal(p, n)
                        .lerp(map[b].1.color_at_normal(p, n), k),
                    (Some(a), _, _) => map[a].1.color_at_normal(p, n),
                    _ => Color::BLACK,
                }
            }
            PreparedPigment::Average(map) => {
                let total: f64 = map.iter().map(|(w, _)| *w).sum();
                if total == 0.0 {
                    return Color::BLACK;
                }
                map.iter().fold(Color::BLACK, |acc, (w, pg)| {
                    acc.add(pg.color_at_normal(p, n).scale(w / total))
                })
            }
            PreparedPigment::Image {
                image,
                map,
                pattern_from_world,
                modifiers,
            } => {
                let q = match modifiers {
                    Some(m) => m.displaced(m.local_point(p)),
                    None => pattern_from_world.transform_point3(p),
                };
                let Some((u, v)) = map_point(q, map) else {
                    // Outside a `once` image the surface is clear.
                    return Color::rgbft(1.0, 1.0, 1.0, 0.0, 1.0);
                };
                image_color(image, map, u, v)
            }
            PreparedPigment::ImagePattern {
                image,
                map,
                pattern,
                colors,
            } => {
                let Some((u, v)) = map_point(pattern.local_point(p), map) else {
                    return map_lookup(colors, 0.0, |a, b, k| a.lerp(*b, k))
                        .unwrap_or(Color::BLACK);
                };
                let Some(filter) = Filter::of(map.interpolate) else {
                    // POV-Ray reads 0 for an `interpolate` it has no
                    // filter for (measured with 1, 5 and 9).
                    return map_lookup(colors, pattern.shape(0.0), |a, b, k| a.lerp(*b, k))
                        .unwrap_or(Color::BLACK);
                };
                let c = image.sample(u, v, filter, map.once);
                let value = if map.use_alpha && image.alpha {
                    // The transparency: 1 for a clear texel (measured with
                    // alpha channels and palette tRNS; an opaque palette
                    // reads 0).
                    1.0 - c[3] as f64
                } else if map.use_alpha {
                    // Measured: without an alpha channel POV-Ray reads the
                    // red value.
                    c[0] as f64
                } else {
                    // POV-Ray's grey value of a colour.
                    (0.297 * c[0] + 0.589 * c[1] + 0.114 * c[2]) as f64
                };
                // Measured: Catmull-Rom's overshoots read 0 and 1.
                let value = value.clamp(0.0, 1.0);
                map_lookup(colors, pattern.shape(value), |a, b, k| a.lerp(*b, k))
                    .unwrap_or(Color::BLACK)
            }
            PreparedPigment::Missing => Color::gray(0.5),
        }
    }
}

/// An image map's colour with its `filter`/`transmit` modifiers. A
/// palette image's texels each have a filter and transmit (their alpha,
/// their index's `filter`/`transmit`, or `filter all`/`transmit all`),
/// interpolated with the colours; otherwise the alpha is interpolated
/// and `transmit all` adds to its transparency (measured: alpha 128 with
/// `transmit all 0.3` transmits 0.798, with 0.9 it transmits 1.398).
/// With `interpolate 3` POV-Ray's transparency of an alpha image is not
/// the Catmull-Rom of the alpha (up to 0.05 off; not reproduced, issue 4).
fn image_color(image: &Image, map: &ImageMap, u: f64, v: f64) -> Color {
    // The parser accepts only the `interpolate` values with a filter.
    let filter = Filter::of(map.interpolate).unwrap_or(Filter::Nearest);
    let Some(indices) = &image.indices else {
        let c = image.sample(u, v, filter, map.once);
        let t = 1.0 - c[3] as f64 + map.transmit_all.unwrap_or(0.0);
        let f = map.filter_all.unwrap_or(0.0);
        return Color::rgbft(c[0] as f64, c[1] as f64, c[2] as f64, f, t);
    };
    let per_index = |list: &[(u32, f64)], i: usize| {
        let index = indices[i] as u32;
        list.iter().find(|(k, _)| *k == index).map(|(_, a)| *a)
    };
    let mut sum = [0.0f64; 5];
    image.taps(u, v, filter, map.once, |i, w| {
        let c = image.pixels[i];
        let f = map.filter_all.or(per_index(&map.filter, i)).unwrap_or(0.0);
        let t = map
            .transmit_all
            .or(per_index(&map.transmit, i))
            .unwrap_or(1.0 - c[3] as f64);
        let texel = [c[0] as f64, c[1] as f64, c[2] as f64, f, t];
        for (s, c) in sum.iter_mut().zip(texel) {
            *s += c * w;
        }
    });
    let [r, g, b, f, t] = sum;
    Color::rgbft(r, g, b, f, t)
}

pub(crate) fn block_entry<T>(map: &[(f64, T)], v: f64) -> Option<&(f64, T)> {
    let i = (v.max(0.0) as usize).min(map.len().saturating_sub(1));
    map.get(i)
}

/// Finds the map entries around `v`: (lower index, upper index, blend factor).
pub(crate) fn map_bracket<T>(map: &[(f64, T)], v: f64) -> (Option<usize>, Option<usize>, f64) {
    if map.is_empty() {
        return (None, None, 0.0);
    }
    if v <= map[0].0 {
        return (Some(0), None, 0.0);
    }
    for i in 1..map.len() {
        if v < map[i].0 {
            let (v0, v1) = (map[i - 1].0, map[i].0);
            let k = if v1 > v0 { (v - v0) / (v1 - v0) } else { 0.0 };
            return (Some(i - 1), Some(i), k);
        }
    }
    (Some(map.len() - 1), None, 0.0)
}

fn map_lookup<T: Copy>(map: &[(f64, T)], v: f64, lerp: impl Fn(&T, &T, f64) -> T) -> Option<T> {
    match map_bracket(map, v) {
        (Some(a), Some(b), k) => Some(lerp(&map[a].1, &map[b].1, k)),
        (Some(a), None, _) => Some(map[a].1),
        _ => None,
    }
}

#[derive(Clone, Debug)]
pub struct PreparedPlain {
    pub pigment: PreparedPigment,
    /// The pigment has `uv_mapping`: it reads the surface's (u, v, 0).
    pub uv_mapping: bool,
    pub normal: Option<PreparedNormal>,
    /// The normal has `uv_mapping`: its pattern reads the surface's
    /// (u, v, 0), and the vector it adds in its pattern space is added to
    /// the world normal as if that space were world space (measured:
    /// `uv_mapping gradient x` tilts every face of a turned box towards
    /// world −x).
    pub normal_uv_mapping: bool,
    pub finish: Finish,
}

#[derive(Clone, Debug)]
pub enum PreparedTexture {
    /// Layers top first.
    Layers(Vec<PreparedPlain>),
    Patterned {
        pattern: Box<PreparedPattern>,
        map: Vec<(f64, PreparedTexture)>,
        /// `uv_mapping`: the pattern reads the surface's (u, v, 0).
        uv_mapping: bool,
    },
}

/// One texture layer evaluated at a point: its colour, finish and the
/// shading normal (the geometric normal perturbed by the layer's `normal`).
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    pub color: Color,
    pub finish: &'a Finish,
    pub normal: DVec3,
}

/// The layers to shade at a point, each stack weighted (texture maps blend
/// the shading of two textures).
///
/// Kept inline (no heap allocation per ray) for up to two stacks of four
/// layers, which covers nearly every texture.
pub struct SurfaceLayers<'a> {
    /// (weight, start, end) into `layers`.
    pub stacks: smallvec::SmallVec<[(f64, usize, usize); 2]>,
    pub layers: smallvec::SmallVec<[Layer<'a>; 4]>,
    /// The surface coordinates of the point, for `uv_mapping` pigments.
    pub uv: DVec2,
}

impl<'a> SurfaceLayers<'a> {
    pub fn new() -> Self {
        Self::at_uv(DVec2::ZERO)
    }

    /// Layers for a surface point with coordinates `uv`.
    pub fn at_uv(uv: DVec2) -> Self {
        SurfaceLayers {
            stacks: smallvec::SmallVec::new(),
            layers: smallvec::SmallVec::new(),
            uv,
        }
    }
}

impl Default for SurfaceLayers<'_> {
    fn default() -> Self {
        Self::new()
    }
}

impl PreparedTexture {
    pub fn new(t: &Texture, ctx: &TextureContext) -> Self {
        match t {
            Texture::Plain(p) => PreparedTexture::Layers(vec![PreparedPlain::new(p, ctx)]),
            Texture::Layered(l) => PreparedTexture::Layers(
                l.iter().rev().map(|p| PreparedPlain::new(p, ctx)).collect(),
            ),
            Texture::Patterned(p) => PreparedTexture::Patterned {
                pattern: Box::new(PreparedPattern::with_context(&p.pattern, ctx)),
                map: p
                    .map
                    .iter()
                    .map(|(v, t)| (*v, PreparedTexture::new(t, ctx)))
                    .collect(),
                uv_mapping: p.uv_mapping,
            },
        }
    }

    /// Whether [`PreparedTexture::evaluate`] reads the surface's uv
    /// (`SurfaceLayers::uv`): some layer's pigment or normal, or some
    /// texture pattern, has `uv_mapping`.
    pub fn reads_uv(&self) -> bool {
        match self {
            PreparedTexture::Layers(layers) => {
                layers.iter().any(|l| l.uv_mapping || l.normal_uv_mapping)
            }
            PreparedTexture::Patterned {
                map, uv_mapping, ..
            } => *uv_mapping || map.iter().any(|(_, t)| t.reads_uv()),
        }
    }

    /// Collects the layer stacks to shade at world point `p` whose unit
    /// geometric normal is `n`.
    pub fn evaluate<'a>(&'a self, p: DVec3, n: DVec3, weight: f64, out: &mut SurfaceLayers<'a>) {
        match self {
            PreparedTexture::Layers(layers) => {
                let start = out.layers.len();
                let uv = DVec3::new(out.uv.x, out.uv.y, 0.0);
                // Pushed one by one: `extend` spent about 70 instructions
                // per call sizing the vector for the usual single layer.
                for l in layers.iter() {
                    let normal = l.normal.as_ref().map_or(n, |pn| {
                        pn.perturb(if l.normal_uv_mapping { uv } else { p }, n)
                    });
                    out.layers.push(Layer {
                        color: l.color_at(if l.uv_mapping { uv } else { p }, normal),
                        finish: &l.finish,
                        normal,
                    });
                }
                out.stacks.push((weight, start, out.layers.len()));
            }
            PreparedTexture::Patterned {
                pattern,
                map,
                uv_mapping,
            } => {
                if matches!(pattern.pattern, Pattern::Average) {
                    // `average`: every entry shaded, weighted by its value.
                    let total: f64 = map.iter().map(|(w, _)| *w).sum();
                    if total != 0.0 {
                        for (w, t) in map {
                            t.evaluate(p, n, weight * w / total, out);
                        }
                    }
                    return;
                }
                let v = if *uv_mapping {
                    pattern.value(DVec3::new(out.uv.x, out.uv.y, 0.0), n)
                } else {
                    pattern.value(p, n)
                };
                if pattern.block {
                    if let Some((_, t)) = block_entry(map, v) {
                        t.evaluate(p, n, weight, out);
                    }
                    return;
                }
                match map_bracket(map, v) {
                    (Some(a), Some(b), k) if k > 0.0 => {
                        map[a].1.evaluate(p, n, weight * (1.0 - k), out);
                        map[b].1.evaluate(p, n, weight * k, out);
                    }
                    (Some(a), _, _) => map[a].1.evaluate(p, n, weight, out),
                    _ => {}
                }
            }
        }
    }
}

impl PreparedPlain {
    fn new(p: &scene::PlainTexture, ctx: &TextureContext) -> Self {
        PreparedPlain {
            pigment: PreparedPigment::new(&p.pigment, ctx),
            uv_mapping: p.pigment.uv_mapping,
            normal: p.normal.as_ref().map(|n| PreparedNormal::new(n, ctx)),
            normal_uv_mapping: p.normal.as_ref().is_some_and(|n| n.uv_mapping),
            finish: (*p.finish).clone(),
        }
    }

    /// The layer's colour (`crand` graininess darkens the diffuse light,
    /// in the tracer).
    fn color_at(&self, p: DVec3, n: DVec3) -> Color {
        self.pigment.color_at_normal(p, n)
    }
}

#[cfg(test)]
mod tests;
