//! The recursive (Whitted) integrator with POV-Ray's shading model.
//!
//! At each hit, for every texture layer (top first):
//! `ambient·C·ambient_light + emission·C` and, per light that is not blocked,
//! `diffuse·C·(N·L)^brilliance + phong·(R·L)^phong_size + specular·(N·H)^(1/roughness)`,
//! then mirror reflection; the layer's filter and transmit let the layers
//! below, and finally the refracted or straight-through ray, show through.
//! Opaque terms are scaled by `1 - filter - transmit`; transmitted light is
//! tinted by `filter·C + transmit`. Recursion stops at `max_trace_level` or
//! when a ray's weight falls below `adc_bailout`.

use crate::camera::PreparedCamera;
use crate::geometry::{Geometry, Occlusion, RayKind, Scratch, SurfaceHit};
use crate::math::Ray;
use crate::texture::{Layer, PreparedPigment, PreparedTexture, SurfaceLayers, TextureContext};
use glam::{DAffine3, DVec3};
use scene::{Color, Finish, Interior, LightKind, LightSource, Scene};

/// Offset along a ray below which a hit counts as the surface the ray left.
const T_MIN: f64 = 1e-6;

/// At most this many objects in reach of an area light's shadow rays are
/// tested one by one; with more, the rays go through the BVH.
const FAN_OBJECTS: usize = 8;

/// At most this many area-light samples are prepared together.
const SAMPLE_BATCH: usize = 8;

/// The colour a ray brings back and how much of the background shows
/// through along it (for the alpha channel).
#[derive(Clone, Copy, Debug, Default)]
pub struct Radiance {
    pub color: DVec3,
    pub transparency: f64,
}

impl Radiance {
    /// Where a camera shoots no ray: black and transparent, as in POV-Ray.
    pub const NO_RAY: Radiance = Radiance {
        color: DVec3::ZERO,
        transparency: 1.0,
    };
}

/// A layer's mirror reflection: the ray to trace and what becomes of the
/// light it brings back.
#[derive(Clone, Copy, Debug)]
struct Mirror {
    /// Unit direction from the hit point.
    dir: DVec3,
    /// The ray's weight (for `adc_bailout`).
    weight: f64,
    /// `reflection` at this angle, per channel.
    amount: DVec3,
    /// `reflection { exponent }`.
    exponent: f64,
}

impl Mirror {
    /// The reflected light, from the colour the mirror ray saw.
    fn light(&self, seen: DVec3) -> DVec3 {
        let mut c = seen;
        if self.exponent != 1.0 && self.exponent > 0.0 {
            c = c.max(DVec3::ZERO).powf(self.exponent);
        }
        c * self.amount
    }
}

struct PreparedLight {
    location: DVec3,
    color: DVec3,
    kind: LightKind,
    /// Unit vector from the light towards `point_at`.
    spot_dir: DVec3,
    cos_radius: f64,
    cos_falloff: f64,
    radius: f64,
    falloff: f64,
    tightness: f64,
    parallel: bool,
    shadowless: bool,
    fade: Option<(f64, f64)>,
    area: Option<AreaGrid>,
    /// `projected_through { }`: only light passing through this object
    /// arrives.
    projected_through: Option<Geometry>,
    /// `media_interaction`: the light is scattered by media.
    media_interaction: bool,
    /// `media_attenuation`: atmospheric media dims the light.
    media_attenuation: bool,
}

/// An area light's array of point lights, used for shadows only: as in
/// POV-Ray, a surface is lit as by a point light at the centre, dimmed by
/// the fraction of the array it sees.
struct AreaGrid {
    axis1: DVec3,
    axis2: DVec3,
    size1: u32,
    size2: u32,
    /// `adaptive N`: the number of forced subdivisions before the corners
    /// of a cell may be trusted; `None` tests every point of the array.
    adaptive: Option<u32>,
    jitter: bool,
    circular: bool,
    orient: bool,
    /// `1/(size - 1)`: the step between grid points (0 for a single one).
    step1: f64,
    step2: f64,
}

impl AreaGrid {
    /// The position of array point (`i`, `j`) relative to the light's
    /// centre, for a point lit at `towards` (for `orient`) and a jitter
    /// seed.
    fn offset(&self, i: u32, j: u32, frame: (DVec3, DVec3), seed: u64) -> DVec3 {
        // Grid point k of n lies at k/(n-1) - 1/2 along its axis; jitter
        // moves it by up to half a step either way.
        let (mut a, mut b) = (i as f64, j as f64);
        if self.jitter {
            let (ja, jb) = hash2(seed ^ ((i as u64) << 32 | j as u64));
            a += ja - 0.5;
            b += jb - 0.5;
        }
        let (mut a, mut b) = (a * self.step1 - 0.5, b * self.step2 - 0.5);
        if self.size1 <= 1 {
            a = 0.0;
        }
        if self.size2 <= 1 {
            b = 0.0;
        }
        if self.circular {
            // Squash the square onto the disc it encloses, along rays from
            // the centre.
            let r = a.hypot(b);
            if r > 1e-12 {
                let k = a.abs().max(b.abs()) / r;
                a *= k;
                b *= k;
            }
        }
        frame.0 * a + frame.1 * b
    }

    /// Corners, in order around it, of a parallelogram holding every
    /// point of the array (jittered or not) around `centre`.
    fn hull(&self, centre: DVec3, frame: (DVec3, DVec3)) -> [DVec3; 4] {
        // Grid points lie within ±1/2 of an axis, jitter adds half a step;
        // the tiny excess covers rounding.
        let reach = |n: u32| {
            let jitter = if self.jitter && n > 1 {
                0.5 / (n - 1) as f64
            } else {
                0.0
            };
            (if n > 1 { 0.5 } else { 0.0 } + jitter) * (1.0 + 1e-9) + 1e-12
        };
        let (a, b) = (frame.0 * reach(self.size1), frame.1 * reach(self.size2));
        [
            centre - a - b,
            centre + a - b,
            centre + a + b,
            centre - a + b,
        ]
    }

    /// The array's axes, turned to face `dir` (unit, from the light to the
    /// lit point) with `orient`.
    fn frame(&self, dir: DVec3) -> (DVec3, DVec3) {
        if !self.orient {
            return (self.axis1, self.axis2);
        }
        let len = self.axis1.length();
        let mut u = dir.cross(self.axis2).normalize_or_zero();
        if u == DVec3::ZERO {
            u = dir.any_orthonormal_vector();
        }
        let v = dir.cross(u).normalize_or_zero();
        // POV-Ray requires (and corrects to) equal axis lengths here.
        (u * len, v * len)
    }
}

impl PreparedLight {
    fn new(l: &LightSource) -> Self {
        let spot_dir = (l.point_at - l.location).normalize_or_zero();
        let area = l.area.as_ref().and_then(|a| {
            (a.size1 * a.size2 > 1).then_some(AreaGrid {
                axis1: a.axis1,
                axis2: a.axis2,
                size1: a.size1,
                size2: a.size2,
                adaptive: a.adaptive,
                jitter: a.jitter,
                circular: a.circular,
                orient: a.orient,
                step1: if a.size1 > 1 {
                    1.0 / (a.size1 - 1) as f64
                } else {
                    0.0
                },
                step2: if a.size2 > 1 {
                    1.0 / (a.size2 - 1) as f64
                } else {
                    0.0
                },
            })
        });
        let fade = match (l.fade_distance, l.fade_power) {
            (Some(d), Some(p)) if d > 0.0 && p > 0.0 => Some((d, p)),
            _ => None,
        };
        PreparedLight {
            location: l.location,
            color: l.color.rgb_vec(),
            kind: l.kind,
            spot_dir,
            cos_radius: l.radius.to_radians().cos(),
            cos_falloff: l.falloff.to_radians().cos(),
            radius: l.radius,
            falloff: l.falloff,
            tightness: l.tightness,
            // A cylinder light's rays run along its axis, as a parallel
            // light's do (measured against POV-Ray 3.7).
            parallel: l.parallel || l.kind == LightKind::Cylinder,
            shadowless: l.shadowless,
            fade,
            area,
            projected_through: l
                .projected_through
                .as_ref()
                .map(|o| Geometry::build(std::slice::from_ref(&**o))),
            media_interaction: l.media_interaction,
            media_attenuation: l.media_attenuation,
        }
    }

    /// Spotlight and cylinder-light cone factor for a direction from the
    /// light towards the lit point.
    fn cone_factor(&self, to_point: DVec3, point: DVec3) -> f64 {
        match self.kind {
            LightKind::Point => 1.0,
            LightKind::Spot => {
                let cos_a = to_point.dot(self.spot_dir);
                if cos_a < self.cos_falloff {
                    return 0.0;
                }
                let mut k = if self.tightness > 0.0 {
                    cos_a.max(0.0).powf(self.tightness)
                } else {
                    1.0
                };
                if cos_a < self.cos_radius {
                    k *= smoothstep(self.cos_falloff, self.cos_radius, cos_a);
                }
                k
            }
            LightKind::Cylinder => {
                let along = (point - self.location).dot(self.spot_dir);
                if along < 0.0 {
                    return 0.0;
                }
                let dist = (point - self.location - self.spot_dir * along).length();
                if dist > self.falloff {
                    return 0.0;
                }
                let mut k = if self.tightness > 0.0 {
                    (1.0 - dist / self.falloff.max(1e-12))
                        .max(0.0)
                        .powf(self.tightness)
                } else {
                    1.0
                };
                if dist > self.radius {
                    k *= 1.0 - smoothstep(self.radius, self.falloff, dist);
                }
                k
            }
        }
    }
}

/// The layer of the usual plain texture (one layer, a solid pigment, no
/// normal) at a point with unit normal `n`: what `texture.evaluate`
/// would push as its only layer, in a stack of weight 1. The evaluation's
/// call, and the pigment's, cost more than the layer itself.
#[inline(always)]
fn plain_layer(texture: &PreparedTexture, n: DVec3) -> Option<Layer<'_>> {
    if let PreparedTexture::Layers(plain) = texture {
        if let [l] = &plain[..] {
            if let (PreparedPigment::Solid(c), None) = (&l.pigment, &l.normal) {
                return Some(Layer {
                    color: *c,
                    finish: &l.finish,
                    normal: n,
                });
            }
        }
    }
    None
}

/// `v.max_element() > t` by three comparisons, without `f64::max`'s NaN
/// handling (about 8 instructions a component, several times per shaded
/// layer). The same answer: `max` skips NaN components, and a NaN is not
/// greater than `t`.
#[inline(always)]
fn exceeds(v: DVec3, t: f64) -> bool {
    v.x > t || v.y > t || v.z > t
}

/// `v.max_element() <= 0.0`: no component is positive, and not all are NaN
/// (their `max_element` is NaN, which is not `<= 0`).
#[inline(always)]
fn nowhere_positive(v: DVec3) -> bool {
    !exceeds(v, 0.0) && !(v.x.is_nan() && v.y.is_nan() && v.z.is_nan())
}

/// `cos^brilliance`, without a `powf` for the default brilliance of 1.
fn brilliance(cos: f64, b: f64) -> f64 {
    if b == 1.0 {
        cos
    } else {
        cos.powf(b)
    }
}

fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    if b <= a {
        return if x >= b { 1.0 } else { 0.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// What the stacks of layers of a shaded hit share (`Tracer::shade`).
struct Surface<'a> {
    ray: &'a Ray,
    hit: &'a SurfaceHit,
    /// The ray enters the object (meets the outside of its surface).
    entering: bool,
    interior: Option<&'a Interior>,
    depth: u32,
    weight: f64,
    /// The top layer's mirror ray waits for the transmitted one.
    may_reflect_totally: bool,
}

struct PreparedSky {
    pigments: Vec<PreparedPigment>,
    pattern_from_world: DAffine3,
}

/// Per-thread state: reusable buffers and counters.
#[derive(Default)]
pub struct TraceContext {
    scratch: Scratch,
    /// For media containers' own queries (crate::media).
    media_scratch: Scratch,
    /// Per light: the top-level object that last blocked a shadow ray
    /// towards it (`u32::MAX`: none), tried first by the next one.
    blockers: Vec<u32>,
    /// The crossings a shadow query passed whole (`Geometry::occlusion`).
    shadow_crossings: Vec<crate::geometry::Passed>,
    /// Adaptive area-light samples of the current lit point, by grid cell,
    /// valid where the stamp equals `area_stamp`: cells share their edge
    /// samples, which are computed once.
    area_samples: Vec<(u64, DVec3)>,
    area_stamp: u64,
    /// While an area light's array is sampled: the objects its shadow rays
    /// can meet (`Geometry::fan_objects`), valid when `fan_known`.
    fan: Vec<u32>,
    fan_known: bool,
    /// On a ray split by a dispersive interior: the exponent `s` of its
    /// wavelength sample (its index of refraction is `ior·dispersion^s`).
    wavelength: Option<f64>,
    /// `(dispersion, dispersion^s)` for the current `wavelength`: a
    /// dispersed ray crosses the same interior's surfaces several times.
    dispersion_power: Option<(f64, f64)>,
    /// Radiosity: how many gathers deep the current ray is (0: not in one).
    rad_level: u32,
    /// Radiosity pretrace: the error bound is lowered and the samples
    /// gathered are reported.
    rad_pretrace: bool,
    /// The radiosity samples gathered for the current pixel, reused by its
    /// other rays (crate::radiosity).
    rad_pixel: Vec<crate::radiosity::Sample>,
    /// How many solid objects (not `hollow`, without media) the current
    /// ray is inside: fog and media are not computed there (POV-Ray 3.7,
    /// measured: a glass sphere that is not hollow holds no fog).
    solid: u32,
    /// The interior (index) whose object the hit of the last traced ray
    /// leaves, if it is such an exit: `fade_distance` applies only then.
    exited: Option<u32>,
    /// Focal blur: the lens samples after the first of the last pixel
    /// traced (crate::focal_blur).
    pub(crate) lens_samples: crate::focal_blur::PixelSamples,
    pub rays: u64,
}

impl TraceContext {
    /// `dispersion^s` for the current wavelength sample `s`, remembered for
    /// the last interior's `dispersion`.
    fn dispersion_power(&mut self, dispersion: f64, s: f64) -> f64 {
        match self.dispersion_power {
            Some((d, f)) if d == dispersion => f,
            _ => {
                let f = dispersion.powf(s);
                self.dispersion_power = Some((dispersion, f));
                f
            }
        }
    }
}

/// `radiosity { }` ready to render: its settings, gather directions and
/// the cache the pretrace built.
struct RadiosityState {
    settings: scene::Radiosity,
    directions: Vec<DVec3>,
    cache: crate::radiosity::Cache,
}

/// Options for the integrator that come from the command line.
#[derive(Clone, Debug, Default)]
pub struct TraceOptions {
    /// `+UA`: the background is transparent.
    pub alpha: bool,
    /// `+R`-independent override of `max_trace_level` (`None`: the scene's).
    pub max_trace_level: Option<u32>,
}

/// A scene ready to be traced: geometry, prepared textures and lights.
pub struct Tracer {
    geometry: Geometry,
    textures: Vec<PreparedTexture>,
    /// Per texture: whether no point of it lets light through, so that a
    /// shadow ray hitting it is blocked without evaluating it.
    texture_opaque: Vec<bool>,
    /// Per texture: the filter of a shadow ray crossing it where that is
    /// the same everywhere (every layer a plain colour), as
    /// `shadow_filter` would compute it from the evaluated layers.
    texture_shadow_filter: Vec<Option<DVec3>>,
    /// Per material: its texture's constant shadow filter where a shadow
    /// ray crossing it needs nothing else (no caustics, no fade), so that
    /// the query may pass it whole.
    material_filter: Vec<Option<DVec3>>,
    default_texture: PreparedTexture,
    interiors: Vec<Interior>,
    /// Per interior that splits rays into wavelengths: the colour weight of
    /// each of its `dispersion_samples` and `dispersion^s` for its exponent
    /// `s` (empty for the others).
    spectra: Vec<Vec<(DVec3, f64)>>,
    lights: Vec<PreparedLight>,
    /// Per light group of the geometry, plus one for objects outside every
    /// group (index 0): which lights light its objects.
    lit_by: Vec<Vec<bool>>,
    sky: Option<PreparedSky>,
    /// Objects with media in their interior (none: no cost per ray).
    media: Option<crate::media::MediaSet>,
    radiosity: Option<RadiosityState>,
    /// `#version` below 3.7: finish ambient counts under radiosity too.
    legacy_ambient: bool,
    fogs: Vec<crate::atmosphere::PreparedFog>,
    /// How many solid objects hold the camera (see `TraceContext::solid`).
    camera_solid: u32,
    rainbows: Vec<scene::Rainbow>,
    background: Color,
    alpha: bool,
    ambient_light: DVec3,
    /// `irid_wavelength`: the wavelengths iridescence assumes for r, g, b.
    irid_wavelength: DVec3,
    max_trace_level: u32,
    adc_bailout: f64,
    pub camera: PreparedCamera,
    /// Images the scene names that could not be read or decoded (they
    /// render as grey pigments and flat normals); the caller reports them.
    pub image_errors: Vec<crate::texture::image::ImageError>,
}

impl Tracer {
    pub fn new(scene: &Scene, width: u32, height: u32, opts: &TraceOptions) -> Self {
        // looks_like objects join the scene at their lights, casting no
        // shadows; the scene's own objects are not copied unless needed.
        let looks_like: Vec<scene::Object> = scene
            .lights
            .iter()
            .filter_map(|l| {
                let mut o = (**l.looks_like.as_ref()?).clone();
                o.transform(&DAffine3::from_translation(l.location));
                o.flags.no_shadow = true;
                Some(o)
            })
            .collect();
        let mut geometry = if looks_like.is_empty() {
            Geometry::build(&scene.objects)
        } else {
            let mut objects = scene.objects.clone();
            objects.extend(looks_like.iter().cloned());
            Geometry::build(&objects)
        };
        let texture_ctx = TextureContext::new(scene);
        let texture_opaque = geometry
            .textures()
            .iter()
            .map(|t| !texture_ctx.texture_may_transmit(t))
            .collect();
        let textures: Vec<PreparedTexture> = geometry
            .textures()
            .iter()
            .map(|t| PreparedTexture::new(t, &texture_ctx))
            .collect();
        let texture_shadow_filter: Vec<Option<DVec3>> =
            textures.iter().map(constant_shadow_filter).collect();
        let interiors = geometry.interiors().to_vec();
        let material_filter = geometry
            .materials()
            .iter()
            .map(|m| {
                let plain = m
                    .interior
                    .and_then(|i| interiors.get(i as usize))
                    .is_none_or(|i| !(i.caustics > 0.0) && !(i.fade_power > 0.0));
                m.texture
                    .filter(|_| plain)
                    .and_then(|i| texture_shadow_filter[i as usize])
            })
            .collect();
        let spectra = interiors
            .iter()
            .map(|i| {
                if disperses(i) {
                    let n = dispersion_samples(i);
                    (0..n)
                        .map(|k| {
                            let s = wavelength_exponent(k, n);
                            (spectrum_weight(k, n), i.dispersion.powf(s))
                        })
                        .collect()
                } else {
                    Vec::new()
                }
            })
            .collect();
        let mut media = if looks_like.is_empty() {
            crate::media::MediaSet::new(&scene.objects, &scene.media, &texture_ctx)
        } else {
            let mut objects = scene.objects.clone();
            objects.extend(looks_like.iter().cloned());
            crate::media::MediaSet::new(&objects, &scene.media, &texture_ctx)
        };
        if let Some(m) = &mut media {
            m.link(&geometry);
        }
        let sky = scene.sky_sphere.as_ref().map(|s| PreparedSky {
            pigments: s
                .pigments
                .iter()
                .rev()
                .map(|p| PreparedPigment::new(p, &texture_ctx))
                .collect(),
            pattern_from_world: s.transform.world_from_local.inverse(),
        });
        let default_texture =
            PreparedTexture::new(&scene::Texture::Plain(Box::default()), &texture_ctx);
        let reads_uv = |t: Option<u32>| {
            t.and_then(|i| textures.get(i as usize))
                .unwrap_or(&default_texture)
                .reads_uv()
        };
        // (Blobs with component textures are taken to read it.)
        let uv_readers = geometry
            .materials()
            .iter()
            .map(|m| m.blob.is_some() || reads_uv(m.texture) || reads_uv(m.interior_texture))
            .collect();
        geometry.set_uv_readers(uv_readers);
        let load_errors = std::mem::take(&mut geometry.load_errors);
        let global: Vec<bool> = scene
            .lights
            .iter()
            .map(|l| l.light_group.is_none())
            .collect();
        let mut lit_by = vec![global.clone()];
        for g in geometry.light_groups() {
            lit_by.push(
                scene
                    .lights
                    .iter()
                    .map(|l| match l.light_group {
                        Some(id) => g.ids.contains(&id),
                        None => g.global_lights,
                    })
                    .collect(),
            );
        }
        let mut tracer = Tracer {
            lit_by,
            geometry,
            textures,
            texture_opaque,
            texture_shadow_filter,
            material_filter,
            default_texture,
            interiors,
            spectra,
            lights: scene.lights.iter().map(PreparedLight::new).collect(),
            sky,
            media,
            fogs: crate::atmosphere::prepare_fogs(scene),
            camera_solid: 0,
            rainbows: scene.rainbows.clone(),
            background: scene
                .background
                .unwrap_or(Color::rgbft(0.0, 0.0, 0.0, 0.0, 1.0)),
            alpha: opts.alpha,
            ambient_light: scene.global.ambient_light.rgb_vec(),
            irid_wavelength: scene.global.irid_wavelength.rgb_vec(),
            max_trace_level: opts
                .max_trace_level
                .unwrap_or(scene.global.max_trace_level)
                .max(1),
            adc_bailout: scene.global.adc_bailout,
            camera: PreparedCamera::new(&scene.camera, width, height, &texture_ctx),
            image_errors: load_errors
                .into_iter()
                .chain(texture_ctx.errors.take())
                .collect(),
            legacy_ambient: scene.version < 3.7,
            radiosity: scene.global.radiosity.as_ref().map(|r| RadiosityState {
                settings: r.clone(),
                directions: crate::radiosity::directions(r.count),
                cache: crate::radiosity::Cache::default(),
            }),
        };
        if !tracer.fogs.is_empty() || tracer.media.is_some() {
            tracer.camera_solid = tracer.solids_holding(tracer.camera.location());
        }
        if tracer.radiosity.is_some() {
            tracer.pretrace(width, height);
        }
        tracer
    }

    /// The radiosity pretrace (crate::radiosity): passes over pixel grids
    /// of halving block sizes, each gathering where the cache so far does
    /// not reach, its samples added in pixel order.
    fn pretrace(&mut self, width: u32, height: u32) {
        use rayon::prelude::*;
        let Some(rad) = &self.radiosity else {
            return;
        };
        let settings = rad.settings.clone();
        let size = width.max(height) as f64;
        let end = (settings.pretrace_end * size).max(1.0);
        let mut block = (settings.pretrace_start * size).max(end);
        let mut samples = Vec::new();
        loop {
            let step = (block.round() as u32).max(1);
            let mut pixels = Vec::new();
            for y in (step / 2..height).step_by(step as usize) {
                for x in (step / 2..width).step_by(step as usize) {
                    pixels.push((x, y));
                }
            }
            let this = &*self;
            let found: Vec<Vec<crate::radiosity::Sample>> = pixels
                .par_iter()
                .map_init(TraceContext::default, |ctx, &(x, y)| {
                    ctx.rad_pretrace = true;
                    this.trace_pixel(x as f64 + 0.5, y as f64 + 0.5, ctx);
                    std::mem::take(&mut ctx.rad_pixel)
                })
                .collect();
            samples.extend(found.into_iter().flatten());
            if let Some(rad) = &mut self.radiosity {
                rad.cache = crate::radiosity::Cache::new(samples.clone(), settings.error_bound);
            }
            if block <= end * 1.01 {
                break;
            }
            block = (block / 2.0).max(end);
        }
    }

    /// The irradiance arriving at `p` (unit normal `n`, seen from `dist`
    /// away): from the cache, else gathered on the spot (and, in the
    /// pretrace, reported as a new sample). Kept out of `shade`, which
    /// needs it only under radiosity.
    #[inline(never)]
    fn irradiance(
        &self,
        rad: &RadiosityState,
        p: DVec3,
        n: DVec3,
        dist: f64,
        depth: u32,
        ctx: &mut TraceContext,
    ) -> DVec3 {
        let s = &rad.settings;
        let mut bound = if ctx.rad_pretrace {
            s.error_bound * s.low_error_factor
        } else {
            s.error_bound
        };
        // Deeper bounces matter less: their samples are reused twice as
        // far per level.
        bound *= (1u32 << ctx.rad_level.min(4)) as f64;
        if let Some(e) = rad.cache.lookup(p, n, bound) {
            return e;
        }
        if let Some(e) = crate::radiosity::lookup_in(&ctx.rad_pixel, p, n, bound) {
            return e;
        }
        let sample = self.gather(rad, p, n, dist, depth, ctx);
        ctx.rad_pixel.push(sample);
        sample.irradiance
    }

    /// Gathers a radiosity sample: the mean radiance over the cosine-
    /// weighted directions about `n` (fewer at each deeper bounce).
    fn gather(
        &self,
        rad: &RadiosityState,
        p: DVec3,
        n: DVec3,
        dist: f64,
        depth: u32,
        ctx: &mut TraceContext,
    ) -> crate::radiosity::Sample {
        let s = &rad.settings;
        let (t1, t2) = n.any_orthonormal_pair();
        let stride = 1usize << (2 * ctx.rad_level.min(3));
        // Each gather ray carries its share of the sample, so that
        // adc_bailout prunes the reflections its hit would spawn.
        let share = 1.0 / rad.directions.len().div_ceil(stride).max(1) as f64;
        ctx.rad_level += 1;
        let mut sum = DVec3::ZERO;
        let mut inverse_dist = 0.0;
        let mut used = 0u32;
        for d in rad.directions.iter().step_by(stride) {
            let w = t1 * d.x + t2 * d.y + n * d.z;
            let (r, t) = self.trace(
                &Ray::new(p, w),
                depth + 1,
                share,
                RayKind::Radiosity,
                None,
                ctx,
            );
            let mut c = r.color;
            if s.max_sample > 0.0 {
                let m = c.max_element();
                if m > s.max_sample {
                    c *= s.max_sample / m;
                }
            }
            sum += c;
            if t.is_finite() {
                inverse_dist += 1.0 / t.max(1e-9);
            }
            used += 1;
        }
        ctx.rad_level -= 1;
        let used = used.max(1) as f64;
        let harmonic = if inverse_dist > 0.0 {
            used / inverse_dist
        } else {
            f64::INFINITY
        };
        let lo = s.minimum_reuse * dist;
        let hi = (s.maximum_reuse * dist).max(lo);
        crate::radiosity::Sample {
            point: p,
            normal: n,
            irradiance: crate::radiosity::gray(sum / used, s.gray_threshold),
            radius: harmonic.clamp(lo, hi).max(1e-9),
        }
    }

    /// Traces the camera ray through image position (`x`, `y`): with focal
    /// blur, the mean of rays through the lens; with a mesh camera of
    /// several rays per pixel, the mean of the rays that exist.
    pub fn trace_pixel(&self, x: f64, y: f64, ctx: &mut TraceContext) -> Radiance {
        // A pixel's radiosity samples serve only itself: its result is a
        // function of its position alone.
        ctx.rad_pixel.clear();
        if let Some(blur) = &self.camera.blur {
            return crate::focal_blur::trace(self, blur, x, y, ctx);
        }
        let n = self.camera.rays_per_pixel();
        if n > 1 {
            let mut sum = Radiance::default();
            let mut shot = 0;
            for i in 0..n {
                if let Some(ray) = self.camera.mesh_ray(x, y, i) {
                    let r = self.trace_camera_ray(&ray, ctx);
                    sum.color += r.color;
                    sum.transparency += r.transparency;
                    shot += 1;
                }
            }
            if shot == 0 {
                return Radiance::NO_RAY;
            }
            sum.color /= shot as f64;
            sum.transparency /= shot as f64;
            return sum;
        }
        match self.camera.ray(x, y) {
            Some(ray) => self.trace_camera_ray(&ray, ctx),
            None => Radiance::NO_RAY,
        }
    }

    /// Traces one primary ray (limited to a mesh camera's max distance).
    pub(crate) fn trace_camera_ray(&self, ray: &Ray, ctx: &mut TraceContext) -> Radiance {
        ctx.solid = self.camera_solid;
        let max_t = self.camera.max_distance();
        if max_t.is_finite() {
            ctx.rays += 1;
            let hit = self
                .geometry
                .intersect(ray, T_MIN, max_t, RayKind::Camera, &mut ctx.scratch);
            let (mut r, dist) = match hit {
                None => (self.miss(ray), f64::INFINITY),
                Some(h) => (self.shade(ray, &h, 1, 1.0, ctx), h.t),
            };
            if self.media.is_some() && ctx.solid == 0 {
                self.apply_media(ray, dist, &mut r, ctx);
            }
            return r;
        }
        self.trace(ray, 1, 1.0, RayKind::Camera, None, ctx).0
    }

    /// Whether a camera ray's radiance is a function of the ray alone. Not
    /// under radiosity, where a pixel's rays share the samples its first
    /// rays gathered (`TraceContext::rad_pixel`).
    pub(crate) fn rays_independent(&self) -> bool {
        self.radiosity.is_none()
    }

    fn miss(&self, ray: &Ray) -> Radiance {
        let mut color = self.background.rgb_vec();
        let mut transparency = if self.alpha {
            self.background.t.max(self.background.f)
        } else {
            0.0
        };
        if let Some(sky) = &self.sky {
            let d = sky
                .pattern_from_world
                .transform_vector3(ray.dir)
                .normalize_or_zero();
            // Layers were stored top first; blend each over what lies below.
            let mut acc = DVec3::ZERO;
            let mut remaining = 1.0;
            for p in &sky.pigments {
                let c = p.color_at(d);
                let tr = (c.f + c.t).clamp(0.0, 1.0);
                acc += c.rgb_vec() * (1.0 - tr) * remaining;
                remaining *= tr;
            }
            color = acc + color * remaining;
            transparency *= remaining;
        }
        Radiance {
            color,
            transparency,
        }
    }

    /// Traces `ray`; returns the radiance and the hit distance (infinite
    /// on a miss). `from`: an isolated object whose surface the ray leaves
    /// into it (see [`Tracer::entering_isolated`]), tested first.
    fn trace(
        &self,
        ray: &Ray,
        depth: u32,
        weight: f64,
        kind: RayKind,
        from: Option<u32>,
        ctx: &mut TraceContext,
    ) -> (Radiance, f64) {
        ctx.rays += 1;
        let hit = match from {
            Some(object) => self.geometry.intersect_from(
                object,
                ray,
                T_MIN,
                f64::INFINITY,
                kind,
                &mut ctx.scratch,
            ),
            None => self
                .geometry
                .intersect(ray, T_MIN, f64::INFINITY, kind, &mut ctx.scratch),
        };
        let (mut r, dist, exited) = match hit {
            None => (self.miss(ray), f64::INFINITY, None),
            Some(h) => {
                let r = self.shade(ray, &h, depth, weight, ctx);
                let exited = if ray.dir.dot(h.normal) > 0.0 {
                    self.geometry.materials()[h.material as usize].interior
                } else {
                    None
                };
                (r, h.t, exited)
            }
        };
        ctx.exited = exited;
        if ctx.solid > 0 {
            // Inside a solid object: no fog, no media.
            return (r, dist);
        }
        // Gather rays see media only with radiosity's `media on`.
        if self.media.is_some()
            && (ctx.rad_level == 0 || self.radiosity.as_ref().is_some_and(|r| r.settings.media))
        {
            self.apply_media(ray, dist, &mut r, ctx);
        }
        // (A call per ray otherwise: 16M instructions in camera_blur.)
        if !self.rainbows.is_empty() {
            crate::atmosphere::apply_rainbows(&self.rainbows, ray, dist, &mut r);
        }
        crate::atmosphere::apply_fogs(&self.fogs, ray, dist, &mut r);
        (r, dist)
    }

    /// Media along `ray` up to `dist` dim what the ray brought back and
    /// add their own light (crate::media).
    fn apply_media(&self, ray: &Ray, dist: f64, r: &mut Radiance, ctx: &mut TraceContext) {
        let Some(media) = &self.media else {
            return;
        };
        // Containers are queried with their own scratch, lent out while the
        // shadow rays of scattering use the main one.
        let mut splits = [0.0; 16];
        let mut n = 0;
        for light in &self.lights {
            if light.media_interaction && matches!(light.kind, LightKind::Spot) {
                for t in cone_crossings(ray, light.location, light.spot_dir, light.cos_falloff) {
                    if n < splits.len() && t > 0.0 && t < dist {
                        splits[n] = t;
                        n += 1;
                    }
                }
            }
        }
        let splits = &mut splits[..n];
        splits.sort_by(f64::total_cmp);
        let mut scratch = std::mem::take(&mut ctx.media_scratch);
        let effect = media.along(ray, dist, splits, &mut scratch, &mut |p, kind, ecc| {
            self.media_in_scatter(p, ray.dir, kind, ecc, ctx)
        });
        ctx.media_scratch = scratch;
        r.color = r.color * effect.transmittance + effect.added;
    }

    /// The light of the light sources arriving at `p` inside a medium,
    /// weighted by the phase function for the view along `view` (point
    /// lights: area lights count as their centre).
    fn media_in_scatter(
        &self,
        p: DVec3,
        view: DVec3,
        kind: u32,
        eccentricity: f64,
        ctx: &mut TraceContext,
    ) -> DVec3 {
        let mut sum = DVec3::ZERO;
        for (li, light) in self.lights.iter().enumerate() {
            if !light.media_interaction {
                continue;
            }
            let (l_dir, dist, mut intensity) = self.light_towards(light, p);
            if intensity.max_element() <= 0.0 {
                continue;
            }
            if !light.shadowless || light.projected_through.is_some() {
                let q = if light.parallel {
                    p + l_dir * dist
                } else {
                    light.location
                };
                intensity *= self.visibility_towards(li, light, p, q, ctx);
                if intensity.max_element() <= 0.0 {
                    continue;
                }
            }
            sum += intensity * crate::media::phase(kind, eccentricity, l_dir.dot(view));
        }
        sum
    }

    /// The isolated object (`Geometry::isolated_object`) of `hit` where a
    /// ray from it along `dir` goes into it (a refracted ray entering,
    /// a mirror ray inside): its next hit is most likely on the same
    /// object, which is then the only one tested.
    #[inline]
    fn entering_isolated(&self, hit: &SurfaceHit, dir: DVec3) -> Option<u32> {
        if dir.dot(hit.normal) < 0.0 {
            self.geometry.isolated_object(hit)
        } else {
            None
        }
    }

    fn texture_of(&self, index: Option<u32>) -> &PreparedTexture {
        index
            .and_then(|i| self.textures.get(i as usize))
            .unwrap_or(&self.default_texture)
    }

    fn shade(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        depth: u32,
        weight: f64,
        ctx: &mut TraceContext,
    ) -> Radiance {
        let mat = &self.geometry.materials()[hit.material as usize];
        let interior = mat.interior.and_then(|i| self.interiors.get(i as usize));
        let entering = hit.normal.dot(ray.dir) < 0.0;
        // Shade with the normal facing the viewer, as POV-Ray does.
        let n = if entering { hit.normal } else { -hit.normal };
        let texture = match (entering, mat.interior_texture) {
            (false, Some(i)) => self.texture_of(Some(i)),
            _ => self.texture_of(mat.texture),
        };
        let blob = mat
            .blob
            .filter(|_| entering || mat.interior_texture.is_none());
        // Where the refracted ray would be reflected totally, POV-Ray 3.7
        // traces one mirror ray whose light arrives whole, untinted, in
        // place of the transmitted light and of the top layer's reflection
        // (measured: a filtering, reflecting ceiling seen from inside shows
        // exactly the floor's colour plus its own ambient, whatever its
        // filter and reflection). So the top layer's mirror ray waits until
        // the transmitted ray is known. Not where the ray splits into
        // wavelengths, which are summed over the spectrum.
        let may_reflect_totally = interior.is_some_and(|i| {
            (i.ior - 1.0).abs() > 1e-9
                && ((i.dispersion - 1.0).abs() <= 1e-9 || ctx.wavelength.is_some())
        });
        let mut out = Radiance::default();
        let surface = Surface {
            ray,
            hit,
            entering,
            interior,
            depth,
            weight,
            may_reflect_totally,
        };
        // The usual texture (one layer, a solid pigment, no normal) is
        // shaded as the one stack of weight 1 it makes, without the layer
        // lists.
        if let (None, Some(layer)) = (blob, plain_layer(texture, n)) {
            let layers = std::slice::from_ref(&layer);
            let indirect = self.indirect(&surface, n, layers, ctx);
            self.shade_stack(&surface, layers, 1.0, indirect, &mut out, ctx);
            return out;
        }
        let mut layers = SurfaceLayers::at_uv(hit.uv);
        match blob {
            Some(b) => self.evaluate_blob(b, hit, n, mat.texture, texture, &mut layers),
            None => texture.evaluate(hit.point, n, 1.0, &mut layers),
        }
        let indirect = self.indirect(&surface, n, &layers.layers, ctx);
        for &(w, start, end) in &layers.stacks {
            let stack = &layers.layers[start..end];
            self.shade_stack(&surface, stack, w, indirect, &mut out, ctx);
        }
        out
    }

    /// Radiosity's light at a shaded point, which replaces the ambient
    /// term (`None` without radiosity); zero past `recursion_limit` or
    /// where no layer is diffuse and opaque in part.
    fn indirect(
        &self,
        s: &Surface,
        n: DVec3,
        layers: &[Layer],
        ctx: &mut TraceContext,
    ) -> Option<DVec3> {
        self.radiosity.as_ref().map(|rad| {
            let wants = ctx.rad_level < rad.settings.recursion_limit
                && layers
                    .iter()
                    .any(|l| l.finish.diffuse != 0.0 && l.color.f + l.color.t < 1.0);
            if wants {
                self.irradiance(rad, s.hit.point, n, s.hit.t, s.depth, ctx)
                    * rad.settings.brightness
            } else {
                DVec3::ZERO
            }
        })
    }

    /// One stack of layers (top first) of weight `w`, with what its layers
    /// let through, added to `out`.
    fn shade_stack(
        &self,
        s: &Surface,
        layers: &[Layer],
        w: f64,
        indirect: Option<DVec3>,
        out: &mut Radiance,
        ctx: &mut TraceContext,
    ) {
        let (ray, hit, depth, weight) = (s.ray, s.hit, s.depth, s.weight);
        let mut remaining = DVec3::ONE;
        let mut mirror = None;
        for (k, layer) in layers.iter().enumerate() {
            let c = layer.color;
            let lit = self.shade_layer(
                ray,
                hit,
                layer.normal,
                c,
                layer.finish,
                s.interior,
                indirect,
                depth,
                weight * w,
                k == 0 && s.may_reflect_totally,
                ctx,
            );
            out.color += lit.0 * remaining * w;
            remaining *= lit.1;
            mirror = mirror.or(lit.2);
        }
        if exceeds(remaining, 1e-6) {
            let (t, total) = self.transmit(
                ray,
                hit,
                s.entering,
                s.interior,
                depth,
                weight * w * remaining.max_element(),
                weight * w,
                ctx,
            );
            if total {
                out.color += t.color * w;
                out.transparency += t.transparency * w;
                return;
            }
            out.color += t.color * remaining * w;
            out.transparency += t.transparency * remaining.max_element().min(1.0) * w;
        }
        if let Some(m) = &mirror {
            let rray = Ray::new(hit.point, m.dir);
            let from = self.entering_isolated(hit, m.dir);
            let (r, _) = self.trace(&rray, depth + 1, m.weight, RayKind::Secondary, from, ctx);
            out.color += m.light(r.color) * w;
        }
    }

    /// The layers of blob `b`, whose components carry textures: each
    /// component's texture (`own` where it has none), weighted by its share
    /// of the field (crate::blob_texture); `fallback` where no component
    /// reaches the point. Out of line: `shade` needs it rarely.
    #[inline(never)]
    fn evaluate_blob<'a>(
        &'a self,
        b: u32,
        hit: &SurfaceHit,
        n: DVec3,
        own: Option<u32>,
        fallback: &'a PreparedTexture,
        layers: &mut SurfaceLayers<'a>,
    ) {
        let object_point = self.geometry.object_point(hit);
        self.geometry.blob_texturings()[b as usize].for_each(object_point, |t, w| {
            self.texture_of(t.or(own)).evaluate(hit.point, n, w, layers)
        });
        if layers.stacks.is_empty() {
            fallback.evaluate(hit.point, n, 1.0, layers);
        }
    }

    /// One texture layer's own light (ambient, emission, lights, reflection)
    /// and the filter through which the layers below are seen.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn shade_layer(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        n: DVec3,
        c: Color,
        finish: &Finish,
        interior: Option<&Interior>,
        indirect: Option<DVec3>,
        depth: u32,
        weight: f64,
        defer_mirror: bool,
        ctx: &mut TraceContext,
    ) -> (DVec3, DVec3, Option<Mirror>) {
        let rgb = c.rgb_vec();
        // Not clamped: POV-Ray lets filter + transmit exceed 1, and scenes
        // use that (advanced/bwstripe.pov's `transmit 100` in front of the
        // camera turns the image into high-contrast stripes).
        let opacity = 1.0 - c.f - c.t;
        let mut see_through = (rgb * c.f + DVec3::splat(c.t)) * finish.refraction;

        let ambient = rgb * finish.ambient.rgb_vec() * self.ambient_light * opacity;
        let mut out = match indirect {
            // Before #version 3.7 ambient still glows under radiosity.
            Some(e) if self.legacy_ambient => ambient + rgb * e * (finish.diffuse * opacity),
            Some(e) => rgb * e * (finish.diffuse * opacity),
            None => ambient,
        };
        out += rgb * finish.emission.rgb_vec() * opacity;

        let reflect_dir = ray.dir - n * (2.0 * ray.dir.dot(n));
        let wants_diffuse = finish.diffuse != 0.0 && opacity != 0.0;
        let material = &self.geometry.materials()[hit.material as usize];
        let double_illuminate = material.flags.double_illuminate;
        let lit_by = &self.lit_by[material.light_group.map_or(0, |g| g as usize + 1)];
        let wants_highlight = finish.phong != 0.0 || finish.specular != 0.0;
        if wants_diffuse || wants_highlight {
            let metal_tint = DVec3::ONE.lerp(rgb, finish.metallic.clamp(0.0, 1.0));
            for (li, light) in self.lights.iter().enumerate() {
                if !lit_by[li] {
                    continue;
                }
                let (l_dir, dist, mut intensity) = self.light_towards(light, hit.point);
                if nowhere_positive(intensity) {
                    continue;
                }
                let mut cos_i = n.dot(l_dir);
                if cos_i <= 0.0 {
                    // double_illuminate lights the side facing away too.
                    if !double_illuminate {
                        continue;
                    }
                    cos_i = -cos_i;
                }
                if !light.shadowless || light.projected_through.is_some() {
                    intensity *= self.light_visibility(li, light, hit.point, l_dir, dist, ctx);
                    if nowhere_positive(intensity) {
                        continue;
                    }
                }
                if wants_diffuse {
                    let mut k = finish.diffuse * brilliance(cos_i, finish.brilliance);
                    if finish.crand > 0.0 {
                        k -= finish.crand * crand_draw(hit.point, li);
                    }
                    let mut lit = rgb * intensity * (k * opacity);
                    if let Some((amount, thickness, turbulence)) = finish.irid {
                        lit *=
                            self.iridescence(hit, n, ray.dir, cos_i, amount, thickness, turbulence);
                    }
                    out += lit;
                }
                // POV-Ray 3.7 draws no highlights from shadowless lights
                // (measured: phong and specular both vanish).
                if light.shadowless {
                    continue;
                }
                if finish.phong != 0.0 {
                    let cos_r = reflect_dir.dot(l_dir);
                    if cos_r > 0.0 {
                        out +=
                            intensity * metal_tint * (finish.phong * cos_r.powf(finish.phong_size));
                    }
                }
                if finish.specular != 0.0 {
                    let h = (l_dir - ray.dir).normalize_or_zero();
                    let cos_h = n.dot(h);
                    if cos_h > 0.0 {
                        let e = 1.0 / finish.roughness.max(1e-6);
                        out += intensity * metal_tint * (finish.specular * cos_h.powf(e));
                    }
                }
            }
        }

        let mut mirror = None;
        let refl = &finish.reflection;
        // `max.max(min).max_element() > 0`: some component of either.
        let reflects = exceeds(refl.max.rgb_vec(), 0.0) || exceeds(refl.min.rgb_vec(), 0.0);
        if reflects && depth < self.max_trace_level {
            let cos_v = (-ray.dir.dot(n)).clamp(0.0, 1.0);
            let (lo, hi) = (refl.min.rgb_vec(), refl.max.rgb_vec());
            let mut amount = if refl.fresnel {
                let ior = interior.map_or(1.0, |i| i.ior);
                lo + (hi - lo) * fresnel(cos_v, ior)
            } else if lo != hi {
                lo + (hi - lo) * (1.0 - cos_v).powf(refl.falloff.max(1e-6))
            } else {
                hi
            };
            if refl.metallic > 0.0 {
                let k = refl.metallic * (1.0 - (1.0 - cos_v).powi(5));
                amount *= DVec3::ONE.lerp(rgb, k.clamp(0.0, 1.0));
            }
            let w = weight * amount.max_element();
            if w >= self.adc_bailout {
                let m = Mirror {
                    dir: mirror_direction(ray.dir, n, hit.normal, reflect_dir),
                    weight: w,
                    amount,
                    exponent: refl.exponent,
                };
                if defer_mirror {
                    mirror = Some(m);
                } else {
                    let rray = Ray::new(hit.point, m.dir);
                    let from = self.entering_isolated(hit, m.dir);
                    let (r, _) = self.trace(&rray, depth + 1, w, RayKind::Secondary, from, ctx);
                    out += m.light(r.color);
                }
            }
            if finish.conserve_energy {
                see_through *= DVec3::ONE - amount.clamp(DVec3::ZERO, DVec3::ONE);
            }
        }
        (out, see_through, mirror)
    }

    /// Thin-film interference (`irid { amount thickness T turbulence U }`)
    /// as a factor on a light's diffuse term: per channel
    /// `1 + amount·cos(2π·d·(cos_light + cos_view)/λ)`, with `λ` from
    /// `irid_wavelength` (measured against POV-Ray at normal and oblique
    /// light and view). Turbulence varies the film thickness `d` with the
    /// solid noise of the point.
    /// Kept out of line: inlined, the compiler started the noise for every
    /// shaded layer, iridescent or not.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn iridescence(
        &self,
        hit: &SurfaceHit,
        n: DVec3,
        view: DVec3,
        cos_light: f64,
        amount: f64,
        thickness: f64,
        turbulence: f64,
    ) -> DVec3 {
        let mut d = thickness;
        if turbulence != 0.0 {
            let noise = scene::noise::noise(
                self.geometry.object_point(hit),
                scene::noise::NoiseGenerator::default(),
            );
            d += turbulence * (noise - 0.5);
        }
        let cos_view = view.dot(n).abs();
        let phase = std::f64::consts::TAU * d * (cos_light + cos_view);
        let l = self.irid_wavelength.max(DVec3::splat(1e-6));
        DVec3::new(
            1.0 + amount * (phase / l.x).cos(),
            1.0 + amount * (phase / l.y).cos(),
            1.0 + amount * (phase / l.z).cos(),
        )
    }

    /// The light arriving through the surface: refracted when the interior
    /// has an index of refraction other than 1, straight on otherwise.
    /// Also returns whether the ray was reflected totally; that ray is
    /// traced with `total_weight` (see [`Tracer::shade`]).
    #[allow(clippy::too_many_arguments)]
    fn transmit(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        entering: bool,
        interior: Option<&Interior>,
        depth: u32,
        weight: f64,
        total_weight: f64,
        ctx: &mut TraceContext,
    ) -> (Radiance, bool) {
        if depth >= self.max_trace_level || weight < self.adc_bailout {
            return (Radiance::default(), false);
        }
        let mut ior = interior.map_or(1.0, |i| i.ior);
        if let Some(i) = interior.filter(|i| disperses(i)) {
            match ctx.wavelength {
                // A dispersed ray keeps its wavelength.
                Some(s) => ior *= ctx.dispersion_power(i.dispersion, s),
                None => {
                    let r = self.disperse(ray, hit, entering, i, depth, weight, ctx);
                    return (r, false);
                }
            }
        }
        let mut total = false;
        let dir = if (ior - 1.0).abs() > 1e-9 {
            let n = if entering { hit.normal } else { -hit.normal };
            let eta = if entering { 1.0 / ior } else { ior };
            let cos_i = -ray.dir.dot(n);
            let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
            if k < 0.0 {
                total = true;
                (ray.dir + n * (2.0 * cos_i)).normalize()
            } else {
                (ray.dir * eta + n * (eta * cos_i - k.sqrt())).normalize()
            }
        } else {
            ray.dir
        };
        let tray = Ray::new(hit.point, dir);
        let inside_after = dir.dot(hit.normal) < 0.0;
        let solid_before = ctx.solid;
        // A totally reflected ray stays on its side of the surface.
        if self.is_solid(hit.material) && !total {
            ctx.solid = if inside_after {
                ctx.solid + 1
            } else {
                ctx.solid.saturating_sub(1)
            };
        }
        let w = if total { total_weight } else { weight };
        let from = if inside_after {
            self.geometry.isolated_object(hit)
        } else {
            None
        };
        let (mut r, dist) = self.trace(&tray, depth + 1, w, RayKind::Secondary, from, ctx);
        ctx.solid = solid_before;
        // Light travelling inside an interior with fade_distance is absorbed
        // where the ray leaves that object again. POV-Ray 3.7 (measured)
        // does not fade a ray that meets another object inside, nor one
        // that leaves through a part clipped away.
        if let Some(i) = interior {
            let own = self.geometry.materials()[hit.material as usize].interior;
            if inside_after && dist.is_finite() && own.is_some() && ctx.exited == own {
                r.color *= fade(i, dist);
            }
        }
        (r, total)
    }

    /// Dispersion: the transmitted ray split into `n` wavelength samples,
    /// violet to red, sample `k` with index of refraction
    /// `ior·dispersion^(1/2 − (k+½)/n)` and the colour weight of its part of
    /// the spectrum (measured from POV-Ray's renders through a prism).
    #[allow(clippy::too_many_arguments)]
    fn disperse(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        entering: bool,
        interior: &Interior,
        depth: u32,
        weight: f64,
        ctx: &mut TraceContext,
    ) -> Radiance {
        let n = dispersion_samples(interior);
        // The weights and powers prepared for the hit's interior
        // (`interior` is it).
        let weights = self.geometry.materials()[hit.material as usize]
            .interior
            .and_then(|i| self.spectra.get(i as usize))
            .filter(|w| w.len() == n as usize);
        let mut sum = Radiance::default();
        for k in 0..n {
            ctx.wavelength = Some(wavelength_exponent(k, n));
            // The power its crossings of this interior use, known.
            ctx.dispersion_power = weights.map(|w| (interior.dispersion, w[k as usize].1));
            let (r, _) = self.transmit(
                ray,
                hit,
                entering,
                Some(interior),
                depth,
                weight,
                weight,
                ctx,
            );
            let w = weights.map_or_else(|| spectrum_weight(k, n), |w| w[k as usize].0);
            sum.color += r.color * w;
            sum.transparency += r.transparency / n as f64;
        }
        ctx.wavelength = None;
        sum
    }

    /// Direction, distance and unshadowed intensity of a light at a point.
    fn light_towards(&self, light: &PreparedLight, p: DVec3) -> (DVec3, f64, DVec3) {
        let pos = light.location;
        let (l_dir, dist) = if light.parallel {
            let d = -light.spot_dir;
            // Parallel light comes from the plane through the light's position.
            (d, (pos - p).dot(d).max(0.0))
        } else {
            let v = pos - p;
            let dist = v.length();
            if dist <= 0.0 {
                return (DVec3::Z, 0.0, DVec3::ZERO);
            }
            (v / dist, dist)
        };
        // POV-Ray 3.7 applies a spotlight's or cylinder light's cone only
        // to lights that cast shadows: a shadowless one lights everything
        // (measured; fading still applies).
        let mut k = if light.shadowless {
            1.0
        } else {
            light.cone_factor(-l_dir, p)
        };
        if let Some((fd, fp)) = light.fade {
            k *= 2.0 / (1.0 + (dist / fd).powf(fp));
        }
        (l_dir, dist, light.color * k)
    }

    /// How much of `light` reaches `p` (direction `l_dir` and distance
    /// `dist` to the light's centre): the shadow test, averaged over an
    /// area light's array.
    fn light_visibility(
        &self,
        li: usize,
        light: &PreparedLight,
        p: DVec3,
        l_dir: DVec3,
        dist: f64,
        ctx: &mut TraceContext,
    ) -> DVec3 {
        // Gather rays see an area light's shadows as a point light's: the
        // softness is lost in the mean over the gather.
        let area = match &light.area {
            Some(a) if ctx.rad_level == 0 => a,
            _ => return self.visibility_towards(li, light, p, p + l_dir * dist, ctx),
        };
        let frame = area.frame(-l_dir);
        let seed = point_seed(p);
        let centre = if light.parallel {
            // A parallel area light: its array lies in the plane through
            // the light facing the lit point.
            p + l_dir * dist
        } else {
            light.location
        };
        let (n1, n2) = (area.size1, area.size2);
        // The few objects that the shadow rays to the array can meet: its
        // rays test only those. Where there are none, the whole light is in
        // view, every shadow ray would come back clear and the mean would
        // be exactly one: skip them.
        let known = self.geometry.fan_objects(
            p,
            area.hull(centre, frame),
            T_MIN,
            FAN_OBJECTS,
            &mut ctx.fan,
        );
        if known
            && ctx.fan.is_empty()
            && light.projected_through.is_none()
            && self.media.as_ref().is_none_or(|m| !m.casts_shadow)
        {
            return DVec3::ONE;
        }
        ctx.fan_known = known;
        let cells = (n1 * n2) as usize;
        if ctx.area_samples.len() < cells {
            ctx.area_samples.resize(cells, (0, DVec3::ZERO));
        }
        ctx.area_stamp += 1;
        let stamp = ctx.area_stamp;
        // Samples come in small batches: the directions of those not yet
        // known are found first, so that their square roots and divisions
        // overlap, then their shadow rays are traced.
        let mut sample = |cells: &[(u32, u32)], out: &mut [DVec3], ctx: &mut TraceContext| {
            let mut todo = [(0usize, DVec3::ZERO, 0.0); SAMPLE_BATCH];
            let mut n = 0;
            // Which outputs wait for a ray of `todo` (a cell may be asked
            // for twice).
            let mut pending = [false; SAMPLE_BATCH];
            for (o, &(i, j)) in cells.iter().enumerate() {
                let k = (j * n1 + i) as usize;
                let (s, v) = ctx.area_samples[k];
                if s == stamp {
                    out[o] = v;
                    continue;
                }
                pending[o] = true;
                if todo[..n].iter().any(|t| t.0 == k) {
                    continue;
                }
                let v = centre + area.offset(i, j, frame, seed) - p;
                let dist = v.length();
                if dist <= 0.0 {
                    ctx.area_samples[k] = (stamp, DVec3::ONE);
                    out[o] = DVec3::ONE;
                    pending[o] = false;
                } else {
                    todo[n] = (k, v / dist, dist);
                    n += 1;
                }
            }
            for &(k, dir, dist) in &todo[..n] {
                let v = self.visibility_along(li, light, p, dir, dist, ctx);
                ctx.area_samples[k] = (stamp, v);
            }
            for (o, &(i, j)) in cells.iter().enumerate() {
                if pending[o] {
                    out[o] = ctx.area_samples[(j * n1 + i) as usize].1;
                }
            }
        };
        let seen = match area.adaptive {
            None => {
                let mut sum = DVec3::ZERO;
                let mut row = [(0, 0); SAMPLE_BATCH];
                let mut got = [DVec3::ZERO; SAMPLE_BATCH];
                for j in 0..n2 {
                    for i0 in (0..n1).step_by(SAMPLE_BATCH) {
                        let m = (n1 - i0).min(SAMPLE_BATCH as u32) as usize;
                        for (d, cell) in row[..m].iter_mut().enumerate() {
                            *cell = (i0 + d as u32, j);
                        }
                        sample(&row[..m], &mut got[..m], ctx);
                        for v in &got[..m] {
                            sum += *v;
                        }
                    }
                }
                sum / (n1 * n2) as f64
            }
            Some(level) => {
                let mut corners = [DVec3::ZERO; 4];
                sample(
                    &[(0, 0), (n1 - 1, 0), (0, n2 - 1), (n1 - 1, n2 - 1)],
                    &mut corners,
                    ctx,
                );
                adaptive_cell(&mut sample, (0, 0, n1 - 1, n2 - 1), &corners, level, ctx)
            }
        };
        ctx.fan_known = false;
        seen
    }

    /// The shadow test from `p` to the light point `q`, through a
    /// projected_through object if the light has one.
    fn visibility_towards(
        &self,
        li: usize,
        light: &PreparedLight,
        p: DVec3,
        q: DVec3,
        ctx: &mut TraceContext,
    ) -> DVec3 {
        let v = q - p;
        let dist = v.length();
        if dist <= 0.0 {
            return DVec3::ONE;
        }
        self.visibility_along(li, light, p, v / dist, dist, ctx)
    }

    /// The shadow test from `p` along unit `dir` to a light point `dist`
    /// away (see [`Tracer::visibility_towards`]).
    fn visibility_along(
        &self,
        li: usize,
        light: &PreparedLight,
        p: DVec3,
        dir: DVec3,
        dist: f64,
        ctx: &mut TraceContext,
    ) -> DVec3 {
        let mut reach = dist;
        if let Some(through) = &light.projected_through {
            // Only light that passed through the object arrives, and
            // nothing between it and the light casts a shadow.
            ctx.rays += 1;
            let ray = Ray::new(p, dir);
            match through.intersect(&ray, T_MIN, dist, RayKind::Shadow, &mut ctx.scratch) {
                Some(h) => reach = h.t,
                None => return DVec3::ZERO,
            }
            if light.shadowless {
                return DVec3::ONE;
            }
        }
        let (f, crossed, one_query) = self.shadow_filter(li, p, dir, reach, ctx);
        match &self.media {
            Some(m) if m.casts_shadow && f.max_element() > 0.0 => {
                let atmosphere = light.media_attenuation.then_some(reach);
                // One query from `p` along `dir` listed every crossing of
                // the containers linked to the scene's shapes.
                let walked = one_query.then_some(&ctx.shadow_crossings[..]);
                f * m.shadow(p, dir, crossed, atmosphere, &mut ctx.scratch, walked)
            }
            _ => f,
        }
    }

    /// The fraction of light passing from `p` towards a light at `dist`:
    /// zero behind an opaque object, tinted by `filter·C + transmit` through
    /// each transparent surface; and the distance from `p` to the last
    /// transparent surface the shadow ray crossed (0 when none), the part
    /// of the path where POV-Ray lets media dim the light; and whether one
    /// query from `p` found that all (`ctx.shadow_crossings` then lists
    /// every crossing it passed).
    fn shadow_filter(
        &self,
        li: usize,
        p: DVec3,
        dir: DVec3,
        dist: f64,
        ctx: &mut TraceContext,
    ) -> (DVec3, f64, bool) {
        if ctx.blockers.len() < self.lights.len() {
            ctx.blockers.resize(self.lights.len(), u32::MAX);
        }
        // `media_attenuation`: fog dims the light over the stretches of the
        // shadow ray outside solid objects (POV-Ray 3.7, measured).
        let fog_dims = self.lights[li].media_attenuation && !self.fogs.is_empty();
        // The first query from `p`; most shadow rays end with it, behind an
        // opaque surface or with nothing in the way, and skip the walk's
        // set-up (the rest is out of line, in `shadow_walk`).
        let seen = self.shadow_query(li, &Ray::new(p, dir), dist - T_MIN, fog_dims, ctx);
        match seen {
            Occlusion::Opaque => {
                ctx.rays += 1;
                (DVec3::ZERO, 0.0, false)
            }
            // What the walk returns when its first query passed nothing.
            Occlusion::Clear if !fog_dims && ctx.shadow_crossings.is_empty() => {
                ctx.rays += 1;
                (DVec3::ONE, dist - dist, true)
            }
            _ => self.shadow_walk(li, p, dir, dist, fog_dims, seen, ctx),
        }
    }

    /// Whether material `m` stops a shadow ray whole. The default texture
    /// is opaque black.
    #[inline]
    fn shadow_opaque(&self, m: u32) -> bool {
        self.geometry.materials()[m as usize]
            .texture
            .is_none_or(|i| self.texture_opaque[i as usize])
    }

    /// Surfaces whose filter is a constant and that need nothing else
    /// (no caustics, no fade, not a solid that fog skips) are passed
    /// whole by one shadow query, which lists their crossings: a clear
    /// container's walls need no query each.
    #[inline]
    fn shadow_passes(&self, m: u32, fog_dims: bool) -> bool {
        self.material_filter[m as usize].is_some() && !(fog_dims && self.is_solid(m))
    }

    /// One occlusion query of a shadow ray towards light `li`, from `T_MIN`
    /// to `t_max` along `ray`; an area light's shadow rays test only the
    /// objects in its reach (`ctx.fan`, when known).
    #[inline(always)]
    fn shadow_query(
        &self,
        li: usize,
        ray: &Ray,
        t_max: f64,
        fog_dims: bool,
        ctx: &mut TraceContext,
    ) -> Occlusion {
        let fan = ctx.fan_known.then_some(&ctx.fan[..]);
        self.geometry.occlusion(
            fan,
            ray,
            T_MIN,
            t_max,
            RayKind::Shadow,
            &mut ctx.scratch,
            |m| self.shadow_opaque(m),
            |m| self.shadow_passes(m, fog_dims),
            &mut ctx.shadow_crossings,
            &mut ctx.blockers[li],
        )
    }

    /// [`Tracer::shadow_filter`] past its first query, whose result is
    /// `first`: the light filtered through the surfaces passed, the
    /// transparent ones met, the queries on from each.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn shadow_walk(
        &self,
        li: usize,
        p: DVec3,
        dir: DVec3,
        dist: f64,
        fog_dims: bool,
        first: Occlusion,
        ctx: &mut TraceContext,
    ) -> (DVec3, f64, bool) {
        let mut first = Some(first);
        let mut factor = DVec3::ONE;
        let mut origin = p;
        let mut remaining = dist;
        let materials = self.geometry.materials();
        let mut solid_len = 0.0;
        let fogged = |factor: DVec3, solid_len: f64| {
            if fog_dims && dist.is_finite() {
                let ray = Ray::new(p, dir);
                factor * crate::atmosphere::fog_keep(&self.fogs, &ray, (dist - solid_len).max(0.0))
            } else {
                factor
            }
        };
        // Every surface crossed counts as one shadow ray, as when each began
        // a query of its own. There is no limit on how many are crossed:
        // POV-Ray 3.7 filters the light through all of them (200 filtering
        // planes dim it by 0.99^200, measured), and each step moves on by
        // more than T_MIN, so the walk ends.
        let mut queries = 0;
        loop {
            queries += 1;
            let ray = Ray::new(origin, dir);
            let seen = match first.take() {
                Some(seen) => seen,
                None => self.shadow_query(li, &ray, remaining - T_MIN, fog_dims, ctx),
            };
            if matches!(seen, Occlusion::Opaque) {
                ctx.rays += 1;
                return (DVec3::ZERO, 0.0, false);
            }
            // The passed surfaces near to far, each as the query from the
            // last would find it: not within T_MIN of it.
            let mut last = 0.0;
            for c in &ctx.shadow_crossings {
                if c.t - last <= T_MIN {
                    continue;
                }
                ctx.rays += 1;
                if let Some(f) = self.material_filter[c.material as usize] {
                    factor *= f;
                }
                if factor.max_element() < 1e-4 {
                    return (DVec3::ZERO, 0.0, false);
                }
                last = c.t;
            }
            let h = match seen {
                Occlusion::Transparent(h) if h.t - last > T_MIN => h,
                Occlusion::Transparent(_) => {
                    // The next surface lies within T_MIN of the last
                    // passed one: the query goes on from there.
                    origin = ray.at(last);
                    remaining -= last;
                    continue;
                }
                _ => {
                    ctx.rays += 1;
                    remaining -= last;
                    return (fogged(factor, solid_len), dist - remaining, queries == 1);
                }
            };
            ctx.rays += 1;
            let mat = &materials[h.material as usize];
            let interior = mat.interior.and_then(|i| self.interiors.get(i as usize));
            // Simulated caustics (`interior { caustics P }`): each surface
            // the shadow ray crosses brightens the light it lets through by
            // 1 + |cos θ|^(45·P), θ between the ray and the (perturbed)
            // normal. Measured in POV-Ray 3.7: the exponent is 45·P to
            // 0.01% over θ 5°–60° and P 0.1–3, for both faces of a slab.
            let caustics = interior.map_or(0.0, |i| i.caustics);
            let fixed = mat
                .texture
                .filter(|_| !(caustics > 0.0))
                .and_then(|i| self.texture_shadow_filter[i as usize]);
            let mut layers = SurfaceLayers::at_uv(h.uv);
            // As for camera rays, the texture sees the normal facing the
            // ray's origin (normal patterns perturb it on that side).
            let facing = if dir.dot(h.normal) > 0.0 {
                -h.normal
            } else {
                h.normal
            };
            if fixed.is_none() {
                self.texture_of(mat.texture)
                    .evaluate(h.point, facing, 1.0, &mut layers);
            }
            let mut through = fixed.unwrap_or(DVec3::ZERO);
            for &(w, start, end) in &layers.stacks {
                let mut f = DVec3::ONE;
                for l in &layers.layers[start..end] {
                    f *= layer_shadow_filter(&l.color);
                }
                if caustics > 0.0 {
                    let n = layers.layers.get(start).map_or(facing, |l| l.normal);
                    let cos = (dir.dot(n) / (dir.length() * n.length())).abs();
                    f *= 1.0 + cos.powf(45.0 * caustics);
                }
                through += f * w;
            }
            factor *= through;
            // Leaving a solid whose interior fades light: the stretch from
            // the previous surface (or the lit point) was inside it. POV-Ray
            // leaves shadows alone when fade_power is 0 (measured).
            if dir.dot(h.normal) > 0.0 {
                // From the last surface passed in this query.
                let inside = h.t - last;
                if let Some(i) = interior {
                    if i.fade_power > 0.0 {
                        factor *= fade(i, inside);
                    }
                }
                if fog_dims && self.is_solid(h.material) {
                    solid_len += inside;
                }
            }
            if factor.max_element() < 1e-4 {
                return (DVec3::ZERO, 0.0, false);
            }
            origin = h.point;
            remaining -= h.t;
        }
    }

    /// Whether the object of material `m` is solid for fog and media: not
    /// `hollow` and without media of its own.
    fn is_solid(&self, m: u32) -> bool {
        let mat = &self.geometry.materials()[m as usize];
        mat.flags.hollow != Some(true)
            && mat
                .interior
                .and_then(|i| self.geometry.interiors().get(i as usize))
                .is_none_or(|i| i.media.is_empty())
    }

    /// How many solid top-level objects hold point `p`.
    fn solids_holding(&self, p: DVec3) -> u32 {
        let g = &self.geometry;
        (0..g.object_count())
            .filter(|&i| {
                g.object_material(i).is_some_and(|m| self.is_solid(m)) && g.inside_object(i, p)
            })
            .count() as u32
    }
}

/// Where `ray` crosses the double cone with apex `apex`, unit axis `axis`
/// and half-angle cosine `cos` (NaN where it does not).
fn cone_crossings(ray: &Ray, apex: DVec3, axis: DVec3, cos: f64) -> [f64; 2] {
    let w = ray.origin - apex;
    let c2 = cos * cos;
    let (vd, wd) = (ray.dir.dot(axis), w.dot(axis));
    let a = vd * vd - c2;
    let b = 2.0 * (wd * vd - c2 * w.dot(ray.dir));
    let c = wd * wd - c2 * w.length_squared();
    if a.abs() < 1e-12 {
        return [if b.abs() > 1e-12 { -c / b } else { f64::NAN }, f64::NAN];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [f64::NAN; 2];
    }
    let r = disc.sqrt();
    [(-b - r) / (2.0 * a), (-b + r) / (2.0 * a)]
}

/// What a layer of colour `c` lets through a shadow ray: `filter·C +
/// transmit`. One function for the evaluated layers and the prepared
/// constant filters, so that both give the same bits.
#[inline]
fn layer_shadow_filter(c: &Color) -> DVec3 {
    c.rgb_vec() * c.f + DVec3::splat(c.t)
}

/// The filter `Tracer::shadow_filter` computes for a shadow ray crossing
/// `t` (without caustics), where it is the same at every point: the
/// product over the layers of `filter·C + transmit`, for a texture whose
/// layers are all plain colours (one stack of weight 1), with the same
/// operations in the same order.
fn constant_shadow_filter(t: &PreparedTexture) -> Option<DVec3> {
    let PreparedTexture::Layers(layers) = t else {
        return None;
    };
    let mut f = DVec3::ONE;
    for l in layers {
        let PreparedPigment::Solid(c) = &l.pigment else {
            return None;
        };
        f *= layer_shadow_filter(c);
    }
    Some(DVec3::ZERO + f * 1.0)
}

/// POV-Ray's adaptive area-light sampling of the grid cell
/// (`i0`, `j0`)–(`i1`, `j1`) with its corner results `c` (in the order
/// (i0,j0), (i1,j0), (i0,j1), (i1,j1)): while `force` is above zero, or the
/// corners disagree, the cell is split in four at its middle points, until
/// cells are one grid step wide.
fn adaptive_cell(
    sample: &mut impl FnMut(&[(u32, u32)], &mut [DVec3], &mut TraceContext),
    cell: (u32, u32, u32, u32),
    c: &[DVec3; 4],
    force: u32,
    ctx: &mut TraceContext,
) -> DVec3 {
    if cell_settled(cell, c, force) {
        return corner_mean(c);
    }
    adaptive_split(sample, cell, c, force, ctx)
}

/// Whether [`adaptive_cell`] takes the mean of cell `cell`'s corners `c`
/// as it is: one grid step wide, or no split forced and the corners agree.
#[inline(always)]
fn cell_settled((i0, j0, i1, j1): (u32, u32, u32, u32), c: &[DVec3; 4], force: u32) -> bool {
    let splittable = i1 - i0 > 1 || j1 - j0 > 1;
    // Shadow samples are mostly exactly 0 or 1: equal corners agree at once.
    let agree = |x: &DVec3| *x == c[0] || (*x - c[0]).abs().max_element() < 1.0 / 128.0;
    !splittable || (force == 0 && agree(&c[1]) && agree(&c[2]) && agree(&c[3]))
}

#[inline(always)]
fn corner_mean(c: &[DVec3; 4]) -> DVec3 {
    (c[0] + c[1] + c[2] + c[3]) * 0.25
}

/// [`adaptive_cell`] of a cell that is split: its middle points sampled,
/// and each quarter that is settled averaged here, without a call of its
/// own (most are: 515,000 of 672,000 quarters in lights/arealit3 at
/// 160x120 +A0.3).
fn adaptive_split(
    sample: &mut impl FnMut(&[(u32, u32)], &mut [DVec3], &mut TraceContext),
    (i0, j0, i1, j1): (u32, u32, u32, u32),
    c: &[DVec3; 4],
    force: u32,
    ctx: &mut TraceContext,
) -> DVec3 {
    let im = (i0 + i1) / 2;
    let jm = (j0 + j1) / 2;
    let mut m = [DVec3::ZERO; 5];
    sample(
        &[(im, j0), (i0, jm), (im, jm), (i1, jm), (im, j1)],
        &mut m,
        ctx,
    );
    let [top, left, mid, right, bottom] = m;
    let f = force.saturating_sub(1);
    // Written out, not a closure: the compiler kept a closure out of line,
    // a call per quarter again.
    let (c0, q0) = ((i0, j0, im, jm), [c[0], top, left, mid]);
    let s0 = if cell_settled(c0, &q0, f) {
        corner_mean(&q0)
    } else {
        adaptive_split(sample, c0, &q0, f, ctx)
    };
    let (c1, q1) = ((im, j0, i1, jm), [top, c[1], mid, right]);
    let s1 = if cell_settled(c1, &q1, f) {
        corner_mean(&q1)
    } else {
        adaptive_split(sample, c1, &q1, f, ctx)
    };
    let (c2, q2) = ((i0, jm, im, j1), [left, mid, c[2], bottom]);
    let s2 = if cell_settled(c2, &q2, f) {
        corner_mean(&q2)
    } else {
        adaptive_split(sample, c2, &q2, f, ctx)
    };
    let (c3, q3) = ((im, jm, i1, j1), [mid, right, bottom, c[3]]);
    let s3 = if cell_settled(c3, &q3, f) {
        corner_mean(&q3)
    } else {
        adaptive_split(sample, c3, &q3, f, ctx)
    };
    let sum = s0 + s1 + s2 + s3;
    sum * 0.25
}

/// A seed for area-light jitter from the bits of the lit point: the same
/// point always gets the same jitter, whatever thread shades it.
/// crand: a random darkening of each light's diffuse term, uniform in
/// [0, crand]·C·L whatever the angle (measured). POV-Ray's is truly random;
/// ours is a hash of the point and light, the same on every run. Kept out
/// of line: inlined, the compiler computed the hash for every shaded layer,
/// crand or not.
#[inline(never)]
fn crand_draw(p: DVec3, light: usize) -> f64 {
    let seed = point_seed(p) ^ (light as u64).wrapping_mul(0x9E37_79B9);
    hash2(seed).0
}

fn point_seed(p: DVec3) -> u64 {
    let mut h = 0x243F_6A88_85A3_08D3u64;
    for c in [p.x, p.y, p.z] {
        h = (h ^ c.to_bits()).wrapping_mul(0x1000_0000_01B3);
        h ^= h >> 29;
    }
    h
}

/// Two numbers in [0, 1) from a 64-bit seed (splitmix64 finaliser).
fn hash2(seed: u64) -> (f64, f64) {
    let mut h = seed;
    let mut next = || {
        h = h.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = h;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    (next(), next())
}

/// The unit direction of the mirror ray for view direction `d` at a
/// surface whose shading normal is `n` and whose normal before any
/// `normal { }` perturbation is `raw` (on either side), given `reflected`,
/// `d` reflected about `n`. Where `reflected` would leave below the
/// surface, POV-Ray 3.7 turns it back (measured, reading directions off a
/// sky_sphere: bumps, gradient and function normals): it is mirrored
/// across the surface's tangent plane where `n` faces the viewer, and
/// replaced by the reflection about the unperturbed normal where `n` faces
/// away. Highlights keep the plain reflection (measured with phong), and a
/// smooth triangle's interpolated normal is its unperturbed one.
fn mirror_direction(d: DVec3, n: DVec3, raw: DVec3, reflected: DVec3) -> DVec3 {
    let up = if raw.dot(d) < 0.0 { raw } else { -raw };
    let rise = reflected.dot(up);
    let dir = if rise >= 0.0 {
        reflected
    } else if d.dot(n) > 0.0 {
        d - up * (2.0 * d.dot(up))
    } else {
        reflected - up * (2.0 * rise)
    };
    dir.normalize()
}

/// Schlick-free exact Fresnel reflectance for unpolarised light going from
/// a medium of index 1 into one of index `ior`.
fn fresnel(cos_i: f64, ior: f64) -> f64 {
    let g2 = ior * ior + cos_i * cos_i - 1.0;
    if g2 < 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let a = (g - cos_i) / (g + cos_i);
    let b = (cos_i * (g + cos_i) - 1.0) / (cos_i * (g - cos_i) + 1.0);
    0.5 * a * a * (1.0 + b * b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_rays_stay_above_the_surface() {
        let reflect = |d: DVec3, n: DVec3| d - n * (2.0 * d.dot(n));
        let d = DVec3::new(0.0, -0.2, 1.0).normalize();
        // Unperturbed (either side of the raw normal): the plain reflection.
        for raw in [DVec3::Y, -DVec3::Y] {
            let r = mirror_direction(d, DVec3::Y, raw, reflect(d, DVec3::Y));
            assert_eq!(r, reflect(d, DVec3::Y).normalize());
        }
        // Tilted so that the reflection dives, the normal still facing the
        // viewer: mirrored across the plane.
        let n = DVec3::new(0.0, 1.0, 0.15).normalize();
        assert!(d.dot(n) < 0.0 && reflect(d, n).y < 0.0);
        let r = mirror_direction(d, n, DVec3::Y, reflect(d, n));
        let want = reflect(d, n) * DVec3::new(1.0, -1.0, 1.0);
        assert!((r - want.normalize()).length() < 1e-15);
        // Tilted past facing away: the reflection about the raw normal.
        let n = DVec3::new(0.0, 0.3, 0.95).normalize();
        assert!(d.dot(n) > 0.0 && reflect(d, n).y < 0.0);
        let r = mirror_direction(d, n, DVec3::Y, reflect(d, n));
        assert!((r - reflect(d, DVec3::Y).normalize()).length() < 1e-15);
    }

    #[test]
    fn fresnel_limits() {
        assert!((fresnel(1.0, 1.5) - 0.04).abs() < 1e-3);
        assert!((fresnel(0.0, 1.5) - 1.0).abs() < 1e-6);
        assert!(fresnel(1.0, 1.0).abs() < 1e-12);
    }

    #[test]
    fn smoothstep_edges() {
        assert_eq!(smoothstep(0.0, 1.0, -1.0), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 2.0), 1.0);
        assert!((smoothstep(0.0, 1.0, 0.5) - 0.5).abs() < 1e-12);
    }

    /// POV-Ray 3.7, a white plane lit and seen straight through a clear
    /// slab 1 thick (fade_distance 1, fade_color <0.35, 0.42, 0.85>): the
    /// light crosses it twice, so the pixel is the fade over 2 units
    /// (16-bit linear output).
    #[test]
    fn interior_fade_as_measured() {
        let mut i = Interior {
            fade_distance: 1.0,
            fade_power: 1001.0,
            fade_color: Color::rgb(0.35, 0.42, 0.85),
            ..Interior::default()
        };
        let close = |a: DVec3, b: [f64; 3]| (a - DVec3::from(b)).abs().max_element() < 2e-5;
        assert!(close(fade(&i, 2.0), [0.27253, 0.31348, 0.74083]));
        i.fade_power = 2.0;
        let f = fade(&i, 1.0);
        assert!(close(f * f, [0.45562, 0.5041, 0.85562]));
    }
}

/// The part of light left after `dist` inside `interior` (`fade_distance`,
/// `fade_power`, `fade_color`); 1 when the interior does not fade.
/// POV-Ray 3.7 (measured, 16-bit renders through glass slabs): a
/// fade_power of 1000 or more fades each channel exponentially at the rate
/// `1 − fade_color`, `exp(−(1 − c)·d/D)`; a lower power blends towards the
/// fade colour, `a + c·(1 − a)` with `a = 1/(1 + (d/D)^power)`.
fn fade(interior: &Interior, dist: f64) -> DVec3 {
    if interior.fade_distance <= 0.0 {
        return DVec3::ONE;
    }
    let c = interior.fade_color.rgb_vec();
    let d = dist / interior.fade_distance;
    if interior.fade_power >= 1000.0 {
        return (-(DVec3::ONE - c) * d).exp();
    }
    // The common powers by multiplication: pow(d, 2) of the C library is
    // off by an ulp in about 0.1% of cases, where d·d is exact to rounding.
    let scaled = match interior.fade_power.max(0.0) {
        1.0 => d,
        2.0 => d * d,
        power => d.powf(power),
    };
    let att = 1.0 / (1.0 + scaled);
    DVec3::splat(att) + c * (1.0 - att)
}

/// Whether the interior splits the rays it refracts into wavelengths.
fn disperses(i: &Interior) -> bool {
    (i.dispersion - 1.0).abs() > 1e-9 && (i.ior - 1.0).abs() > 1e-9
}

/// How many wavelength samples a dispersing interior traces.
fn dispersion_samples(i: &Interior) -> u32 {
    i.dispersion_samples.max(2)
}

/// The exponent `s` of wavelength sample `k` of `n` (its index of
/// refraction is `ior·dispersion^s`), violet first.
fn wavelength_exponent(k: u32, n: u32) -> f64 {
    0.5 - (k as f64 + 0.5) / n as f64
}

/// The share of each of r, g, b that falls into sample `k` of `n` equal
/// parts of the spectrum (violet first): the integral of [`SPECTRUM`] over
/// `[k/n, (k+1)/n]`. Every channel's shares sum to 1, so white stays white.
fn spectrum_weight(k: u32, n: u32) -> DVec3 {
    let bins = SPECTRUM.len() as f64;
    let (a, b) = (k as f64 / n as f64 * bins, (k + 1) as f64 / n as f64 * bins);
    let mut w = DVec3::ZERO;
    let first = a.floor() as usize;
    let last = (b.ceil() as usize).min(SPECTRUM.len());
    for (i, c) in SPECTRUM.iter().enumerate().take(last).skip(first) {
        let overlap = (b.min(i as f64 + 1.0) - a.max(i as f64)).max(0.0);
        w += DVec3::from_array(*c) * overlap;
    }
    w
}

/// POV-Ray's dispersion spectrum: the share of r, g and b in each 64th of
/// the spectrum from violet to red, measured from a 64-sample render of a
/// slit seen through a prism (each column sums to 1).
const SPECTRUM: [[f64; 3]; 64] = [
    [0.00214, 0.00000, 0.00864],
    [0.00338, 0.00000, 0.01239],
    [0.00406, 0.00000, 0.01613],
    [0.00443, 0.00000, 0.01955],
    [0.00482, 0.00000, 0.02335],
    [0.00482, 0.00000, 0.02647],
    [0.00482, 0.00000, 0.02867],
    [0.00406, 0.00000, 0.03217],
    [0.00338, 0.00000, 0.03339],
    [0.00245, 0.00000, 0.03591],
    [0.00123, 0.00000, 0.03721],
    [0.00000, 0.00000, 0.03853],
    [0.00000, 0.00000, 0.03989],
    [0.00000, 0.00000, 0.04127],
    [0.00000, 0.00000, 0.04127],
    [0.00000, 0.00000, 0.04268],
    [0.00000, 0.00000, 0.04268],
    [0.00000, 0.00000, 0.04268],
    [0.00000, 0.00000, 0.04127],
    [0.00000, 0.00000, 0.04127],
    [0.00000, 0.00000, 0.03989],
    [0.00000, 0.00517, 0.03853],
    [0.00000, 0.00970, 0.03721],
    [0.00000, 0.01441, 0.03591],
    [0.00000, 0.01846, 0.03339],
    [0.00000, 0.02310, 0.03098],
    [0.00000, 0.02618, 0.02867],
    [0.00000, 0.02949, 0.02647],
    [0.00000, 0.03303, 0.02335],
    [0.00000, 0.03552, 0.01955],
    [0.00000, 0.03812, 0.01613],
    [0.00000, 0.03946, 0.01239],
    [0.00000, 0.04082, 0.00809],
    [0.00000, 0.04221, 0.00371],
    [0.00061, 0.04364, 0.00031],
    [0.00443, 0.04508, 0.00000],
    [0.01043, 0.04508, 0.00000],
    [0.01535, 0.04508, 0.00000],
    [0.02048, 0.04508, 0.00000],
    [0.02439, 0.04364, 0.00000],
    [0.02870, 0.04364, 0.00000],
    [0.03220, 0.04221, 0.00000],
    [0.03594, 0.04082, 0.00000],
    [0.03857, 0.03812, 0.00000],
    [0.04130, 0.03681, 0.00000],
    [0.04271, 0.03426, 0.00000],
    [0.04415, 0.03064, 0.00000],
    [0.04562, 0.02726, 0.00000],
    [0.04711, 0.02410, 0.00000],
    [0.04711, 0.02024, 0.00000],
    [0.04711, 0.01677, 0.00000],
    [0.04711, 0.01226, 0.00000],
    [0.04562, 0.00748, 0.00000],
    [0.04562, 0.00212, 0.00000],
    [0.04271, 0.00000, 0.00000],
    [0.04130, 0.00000, 0.00000],
    [0.03857, 0.00000, 0.00000],
    [0.03594, 0.00000, 0.00000],
    [0.03342, 0.00000, 0.00000],
    [0.02984, 0.00000, 0.00000],
    [0.02543, 0.00000, 0.00000],
    [0.02142, 0.00000, 0.00000],
    [0.01615, 0.00000, 0.00000],
    [0.01106, 0.00000, 0.00000],
];
