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
use scene::{
    Color, Finish, ImageMap, Normal, Pattern, Pigment, PigmentKind, Scene, SharedMap, Texture,
};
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
    pigment_maps: MapMemo<Pigment, Arc<[(f64, PreparedPigment)]>>,
    pub(crate) normal_maps: MapMemo<Normal, Arc<[(f64, PreparedNormal)]>>,
    /// Prepared texture maps, and whether some entry reads the surface's uv.
    texture_maps: MapMemo<Texture, (Arc<[(f64, PreparedTexture)]>, bool)>,
    transmitting_pigment_maps: MapMemo<Pigment, bool>,
    transmitting_texture_maps: MapMemo<Texture, bool>,
}

/// What the renderer made of each map of the scene, by the map's shared
/// entries (their address) and the transform the entries still take
/// there (`SharedMap::moved`, composed with the transforms of the values
/// above it). Declared values share their maps, so a map can be reached
/// by many paths: `pigment { checker pigment { P } pigment { P } }`
/// declared forty times over has 2^40 paths through 40 maps. Each is
/// prepared once per context, so preparing costs the number of distinct
/// (map, transform) pairs. Each record holds its scene map, so no address
/// is reused while the context lives; the result is the same whatever
/// the addresses are.
pub(crate) struct MapMemo<S, P> {
    done: RefCell<HashMap<MapKey, (Arc<Vec<(f64, S)>>, P)>>,
}

type MapKey = (usize, Option<[u64; 12]>);

impl<S, P> Default for MapMemo<S, P> {
    fn default() -> Self {
        MapMemo {
            done: RefCell::default(),
        }
    }
}

impl<S, P> std::fmt::Debug for MapMemo<S, P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MapMemo({} maps)", self.done.borrow().len())
    }
}

impl<S, P: Clone> MapMemo<S, P> {
    /// What `make` makes of `map` with its entries moved by `moved`, made
    /// once.
    pub(crate) fn get_or_make(
        &self,
        map: &SharedMap<S>,
        moved: Option<&DAffine3>,
        make: impl FnOnce() -> P,
    ) -> P {
        let shared = map.shared();
        let key = (
            Arc::as_ptr(shared) as usize,
            moved.map(|m| m.to_cols_array().map(f64::to_bits)),
        );
        if let Some((_, made)) = self.done.borrow().get(&key) {
            return made.clone();
        }
        let made = make();
        self.done
            .borrow_mut()
            .insert(key, (shared.clone(), made.clone()));
        made
    }
}

/// The transform a map's entries take when the value holding the map is
/// moved by `outer`: the map's own `moved` first, then `outer`.
pub(crate) fn entries_moved(map: Option<&DAffine3>, outer: Option<&DAffine3>) -> Option<DAffine3> {
    match (map, outer) {
        (Some(m), Some(o)) => Some(*o * *m),
        (m, o) => m.or(o).copied(),
    }
}

/// `world_from_local` moved by `moved` after it (as `Transform::then`).
pub(crate) fn moved_by(world_from_local: &DAffine3, moved: Option<&DAffine3>) -> DAffine3 {
    match moved {
        Some(m) => *m * *world_from_local,
        None => *world_from_local,
    }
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

    /// Whether any point of a texture may let light through (filter or
    /// transmit above zero). Conservative: image maps may. Each map is
    /// looked at once per context, however many paths reach it.
    pub fn texture_may_transmit(&self, t: &Texture) -> bool {
        match t {
            Texture::Plain(p) => self.pigment_may_transmit(&p.pigment),
            // Light passes a layered texture only where every layer lets it.
            Texture::Layered(l) => l.iter().all(|p| self.pigment_may_transmit(&p.pigment)),
            Texture::Patterned(p) => {
                self.transmitting_texture_maps
                    .get_or_make(&p.map, None, || {
                        p.map
                            .entries()
                            .iter()
                            .any(|(_, t)| self.texture_may_transmit(t))
                    })
            }
        }
    }

    fn pigment_may_transmit(&self, p: &Pigment) -> bool {
        let see_through = |c: &Color| c.f > 0.0 || c.t > 0.0;
        match &p.kind {
            PigmentKind::Solid(c) => see_through(c),
            PigmentKind::ColorMapped { map, .. } => map.iter().any(|(_, c)| see_through(c)),
            PigmentKind::PigmentMapped { map, .. } => {
                self.transmitting_pigment_maps.get_or_make(map, None, || {
                    map.entries()
                        .iter()
                        .any(|(_, p)| self.pigment_may_transmit(p))
                })
            }
            PigmentKind::Image(_) => true,
        }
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
        /// Shared by every use of the scene map it was prepared from
        /// ([`MapMemo`]), as it was before the map was moved.
        map: Arc<[(f64, PreparedPigment)]>,
        /// Where the entries are read, if the map was moved after it was
        /// shared.
        moved: Option<Box<MapFrame>>,
    },
    /// `average`: the map's pigments weighted by their map values.
    Average {
        map: Arc<[(f64, PreparedPigment)]>,
        moved: Option<Box<MapFrame>>,
    },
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
        Self::moved(p, None, ctx)
    }

    /// `p` moved by `moved` (a map's transform not yet applied to its
    /// entries, `scene::SharedMap`), as `Pigment::transform` would move it.
    fn moved(p: &Pigment, moved: Option<&DAffine3>, ctx: &TextureContext) -> Self {
        // A uv-mapped pigment lives in the surface's uv space: no later
        // transform moves it.
        let moved = moved.filter(|_| !p.uv_mapping);
        match &p.kind {
            PigmentKind::Solid(c) => PreparedPigment::Solid(*c),
            PigmentKind::ColorMapped { pattern, map } => {
                let prepared = PreparedPattern::with_context_moved(pattern, moved, ctx);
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
                // The entries are prepared unmoved, once per map, and read
                // the point moved back (a map used by 2^n paths with a
                // different transform on each is still n maps).
                let frame = entries_moved(map.moved(), moved).map(|m| Box::new(MapFrame::new(&m)));
                let entries = ctx.pigment_maps.get_or_make(map, None, || {
                    map.entries()
                        .iter()
                        .map(|(v, p)| (*v, PreparedPigment::new(p, ctx)))
                        .collect()
                });
                if matches!(pattern.pattern, Pattern::Average) {
                    return PreparedPigment::Average {
                        map: entries,
                        moved: frame,
                    };
                }
                PreparedPigment::PigmentMapped {
                    pattern: PreparedPattern::with_context_moved(pattern, moved, ctx),
                    map: entries,
                    moved: frame,
                }
            }
            PigmentKind::Image(im) => match ctx.image(im) {
                Some(image) => PreparedPigment::Image {
                    image,
                    map: im.clone(),
                    pattern_from_world: moved_by(&p.transform.world_from_local, moved).inverse(),
                    modifiers: im
                        .modifiers
                        .as_ref()
                        .map(|s| Box::new(PreparedPattern::with_context_moved(s, moved, ctx))),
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
            PreparedPigment::PigmentMapped {
                pattern,
                map,
                moved,
            } => {
                let v = pattern.value(p, n);
                let (p, n) = MapFrame::read(moved, p, n);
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
            PreparedPigment::Average { map, moved } => {
                let total: f64 = map.iter().map(|(w, _)| *w).sum();
                if total == 0.0 {
                    return Color::BLACK;
                }
                let (p, n) = MapFrame::read(moved, p, n);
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

/// Where the entries of a pigment map moved after it was shared
/// (`scene::SharedMap::moved`) are read: the entries are prepared as the
/// map was shared, and read the point and normal taken back there, which
/// is where the moved entries would read them. (A uv-mapped pigment in
/// such a map moves with it: only a texture's own pigment reads uv.)
#[derive(Clone, Debug)]
pub struct MapFrame {
    map_from_world: DAffine3,
    /// `transpose(world_from_map)`: a world normal in map space, as a
    /// pattern takes normals (the patterns that read one make it unit).
    map_normal_from_world: glam::DMat3,
}

impl MapFrame {
    fn new(world_from_map: &DAffine3) -> Self {
        MapFrame {
            map_from_world: world_from_map.inverse(),
            map_normal_from_world: world_from_map.matrix3.transpose(),
        }
    }

    /// The point and normal where a map's entries read world point `p`
    /// with normal `n`.
    fn read(frame: &Option<Box<MapFrame>>, p: DVec3, n: DVec3) -> (DVec3, DVec3) {
        match frame {
            Some(f) => (
                f.map_from_world.transform_point3(p),
                f.map_normal_from_world * n,
            ),
            None => (p, n),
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

/// The entry of a block pattern's list for value `v` (0, 1, 2, ...). A
/// value past the end (a `material_map`'s palette index or grey level,
/// measured with POV-Ray 3.7 on 2 to 5 textures) takes the last entry when
/// it is one past the last index and wraps around the list (`v mod n`)
/// from there on: with three textures the indices 0 to 7 take 0, 1, 2, 2,
/// 1, 2, 0, 1.
pub(crate) fn block_entry<T>(map: &[(f64, T)], v: f64) -> Option<&(f64, T)> {
    let n = map.len();
    if n == 0 {
        return None;
    }
    let i = v.max(0.0) as usize;
    let i = match i.cmp(&n) {
        std::cmp::Ordering::Less => i,
        std::cmp::Ordering::Equal => n - 1,
        std::cmp::Ordering::Greater => i % n,
    };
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
        /// Shared by every use of the scene map it was prepared from
        /// ([`MapMemo`]).
        map: Arc<[(f64, PreparedTexture)]>,
        /// `uv_mapping`: the pattern reads the surface's (u, v, 0).
        uv_mapping: bool,
        /// Some texture of the map reads the surface's uv.
        map_reads_uv: bool,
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
        Self::moved(t, None, ctx)
    }

    /// `t` moved by `moved` (a map's transform not yet applied to its
    /// entries, `scene::SharedMap`), as `Texture::transform` would move it.
    fn moved(t: &Texture, moved: Option<&DAffine3>, ctx: &TextureContext) -> Self {
        match t {
            Texture::Plain(p) => PreparedTexture::Layers(vec![PreparedPlain::new(p, moved, ctx)]),
            Texture::Layered(l) => PreparedTexture::Layers(
                l.iter()
                    .rev()
                    .map(|p| PreparedPlain::new(p, moved, ctx))
                    .collect(),
            ),
            Texture::Patterned(p) => {
                // A uv-mapped pattern stays; the textures of its map move.
                let pattern_moved = moved.filter(|_| !p.uv_mapping);
                let inner = entries_moved(p.map.moved(), moved);
                let inner = inner.as_ref();
                let (map, map_reads_uv) = ctx.texture_maps.get_or_make(&p.map, inner, || {
                    let map: Arc<[_]> = p
                        .map
                        .entries()
                        .iter()
                        .map(|(v, t)| (*v, PreparedTexture::moved(t, inner, ctx)))
                        .collect();
                    let reads_uv = map.iter().any(|(_, t)| t.reads_uv());
                    (map, reads_uv)
                });
                PreparedTexture::Patterned {
                    pattern: Box::new(PreparedPattern::with_context_moved(
                        &p.pattern,
                        pattern_moved,
                        ctx,
                    )),
                    map,
                    uv_mapping: p.uv_mapping,
                    map_reads_uv,
                }
            }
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
                uv_mapping,
                map_reads_uv,
                ..
            } => *uv_mapping || *map_reads_uv,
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
                ..
            } => {
                if matches!(pattern.pattern, Pattern::Average) {
                    // `average`: every entry shaded, weighted by its value.
                    let total: f64 = map.iter().map(|(w, _)| *w).sum();
                    if total != 0.0 {
                        for (w, t) in map.iter() {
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
                    if let Some((_, t)) = block_entry(&map[..], v) {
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
    /// `p` moved by `moved` (see [`PreparedTexture::moved`]).
    fn new(p: &scene::PlainTexture, moved: Option<&DAffine3>, ctx: &TextureContext) -> Self {
        PreparedPlain {
            pigment: PreparedPigment::moved(&p.pigment, moved, ctx),
            uv_mapping: p.pigment.uv_mapping,
            normal: p
                .normal
                .as_ref()
                .map(|n| PreparedNormal::moved(n, moved, ctx)),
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
mod shared_map_tests;
#[cfg(test)]
mod tests;
