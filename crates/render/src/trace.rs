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
use crate::geometry::{Geometry, RayKind, Scratch, SurfaceHit};
use crate::math::Ray;
use crate::texture::{PreparedPigment, PreparedTexture, SurfaceLayers, TextureContext};
use glam::{DAffine3, DVec3};
use scene::{Color, Finish, Interior, LightKind, LightSource, Scene};

/// Offset along a ray below which a hit counts as the surface the ray left.
const T_MIN: f64 = 1e-6;

/// The colour a ray brings back and how much of the background shows
/// through along it (for the alpha channel).
#[derive(Clone, Copy, Debug, Default)]
pub struct Radiance {
    pub color: DVec3,
    pub transparency: f64,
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
    /// Sample offsets of an area light (one zero offset for point lights).
    samples: Vec<DVec3>,
}

impl PreparedLight {
    fn new(l: &LightSource) -> Self {
        let spot_dir = (l.point_at - l.location).normalize_or_zero();
        let samples = match &l.area {
            Some(a) if a.size1 * a.size2 > 1 => {
                let mut s = Vec::with_capacity((a.size1 * a.size2) as usize);
                for j in 0..a.size2 {
                    for i in 0..a.size1 {
                        let fi = if a.size1 > 1 {
                            i as f64 / (a.size1 - 1) as f64 - 0.5
                        } else {
                            0.0
                        };
                        let fj = if a.size2 > 1 {
                            j as f64 / (a.size2 - 1) as f64 - 0.5
                        } else {
                            0.0
                        };
                        s.push(a.axis1 * fi + a.axis2 * fj);
                    }
                }
                s
            }
            _ => vec![DVec3::ZERO],
        };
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
            parallel: l.parallel,
            shadowless: l.shadowless,
            fade,
            samples,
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

fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    if b <= a {
        return if x >= b { 1.0 } else { 0.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

struct PreparedSky {
    pigments: Vec<PreparedPigment>,
    pattern_from_world: DAffine3,
}

/// Per-thread state: reusable buffers and counters.
#[derive(Default)]
pub struct TraceContext {
    scratch: Scratch,
    pub rays: u64,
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
    default_texture: PreparedTexture,
    interiors: Vec<Interior>,
    lights: Vec<PreparedLight>,
    sky: Option<PreparedSky>,
    fogs: Vec<scene::Fog>,
    background: Color,
    alpha: bool,
    ambient_light: DVec3,
    max_trace_level: u32,
    adc_bailout: f64,
    pub camera: PreparedCamera,
}

impl Tracer {
    pub fn new(scene: &Scene, width: u32, height: u32, opts: &TraceOptions) -> Self {
        let mut objects = scene.objects.clone();
        for l in &scene.lights {
            if let Some(o) = &l.looks_like {
                let mut o = (**o).clone();
                o.transform(&DAffine3::from_translation(l.location));
                o.flags.no_shadow = true;
                objects.push(o);
            }
        }
        let geometry = Geometry::build(&objects);
        let texture_ctx = TextureContext::new(scene);
        let textures = geometry
            .textures()
            .iter()
            .map(|t| PreparedTexture::new(t, &texture_ctx))
            .collect();
        let interiors = geometry.interiors().to_vec();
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
        Tracer {
            geometry,
            textures,
            default_texture,
            interiors,
            lights: scene.lights.iter().map(PreparedLight::new).collect(),
            sky,
            fogs: scene.fogs.clone(),
            background: scene
                .background
                .unwrap_or(Color::rgbft(0.0, 0.0, 0.0, 0.0, 1.0)),
            alpha: opts.alpha,
            ambient_light: scene.global.ambient_light.rgb_vec(),
            max_trace_level: opts
                .max_trace_level
                .unwrap_or(scene.global.max_trace_level)
                .max(1),
            adc_bailout: scene.global.adc_bailout,
            camera: PreparedCamera::new(&scene.camera, width, height),
        }
    }

    /// Traces the camera ray through image position (`x`, `y`).
    pub fn trace_pixel(&self, x: f64, y: f64, ctx: &mut TraceContext) -> Radiance {
        match self.camera.ray(x, y) {
            Some(ray) => self.trace(&ray, 1, 1.0, RayKind::Camera, ctx).0,
            None => Radiance::default(),
        }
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
    /// on a miss).
    fn trace(
        &self,
        ray: &Ray,
        depth: u32,
        weight: f64,
        kind: RayKind,
        ctx: &mut TraceContext,
    ) -> (Radiance, f64) {
        ctx.rays += 1;
        let hit = self
            .geometry
            .intersect(ray, T_MIN, f64::INFINITY, kind, &mut ctx.scratch);
        let (mut r, dist) = match hit {
            None => (self.miss(ray), f64::INFINITY),
            Some(h) => (self.shade(ray, &h, depth, weight, ctx), h.t),
        };
        for fog in &self.fogs {
            apply_fog(fog, dist, &mut r);
        }
        (r, dist)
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
        let mut layers = SurfaceLayers::new();
        texture.evaluate(hit.point, n, 1.0, &mut layers);

        let mut color = DVec3::ZERO;
        let mut transparency = 0.0;
        for &(w, start, end) in &layers.stacks {
            let mut remaining = DVec3::ONE;
            for layer in &layers.layers[start..end] {
                let c = layer.color;
                let lit = self.shade_layer(
                    ray,
                    hit,
                    layer.normal,
                    c,
                    layer.finish,
                    interior,
                    depth,
                    weight * w,
                    ctx,
                );
                color += lit.0 * remaining * w;
                remaining *= lit.1;
            }
            if remaining.max_element() > 1e-6 {
                let t = self.transmit(
                    ray,
                    hit,
                    entering,
                    interior,
                    depth,
                    weight * w * remaining.max_element(),
                    ctx,
                );
                color += t.color * remaining * w;
                transparency += t.transparency * remaining.max_element().min(1.0) * w;
            }
        }
        Radiance {
            color,
            transparency,
        }
    }

    /// One texture layer's own light (ambient, emission, lights, reflection)
    /// and the filter through which the layers below are seen.
    #[allow(clippy::too_many_arguments)]
    fn shade_layer(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        n: DVec3,
        c: Color,
        finish: &Finish,
        interior: Option<&Interior>,
        depth: u32,
        weight: f64,
        ctx: &mut TraceContext,
    ) -> (DVec3, DVec3) {
        let rgb = c.rgb_vec();
        let opacity = (1.0 - c.f - c.t).clamp(0.0, 1.0);
        let mut see_through = rgb * c.f + DVec3::splat(c.t);

        let mut out = rgb * finish.ambient.rgb_vec() * self.ambient_light * opacity;
        out += rgb * finish.emission.rgb_vec() * opacity;

        let reflect_dir = ray.dir - n * (2.0 * ray.dir.dot(n));
        let wants_diffuse = finish.diffuse != 0.0 && opacity > 0.0;
        let double_illuminate = self.geometry.materials()[hit.material as usize]
            .flags
            .double_illuminate;
        let wants_highlight = finish.phong != 0.0 || finish.specular != 0.0;
        if wants_diffuse || wants_highlight {
            let metal_tint = DVec3::ONE.lerp(rgb, finish.metallic.clamp(0.0, 1.0));
            for light in &self.lights {
                let samples = light.samples.len() as f64;
                for offset in &light.samples {
                    let (l_dir, dist, mut intensity) =
                        self.light_towards(light, *offset, hit.point);
                    if intensity.max_element() <= 0.0 {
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
                    if !light.shadowless {
                        intensity *= self.shadow_filter(hit.point, l_dir, dist, ctx);
                        if intensity.max_element() <= 0.0 {
                            continue;
                        }
                    }
                    intensity /= samples;
                    if wants_diffuse {
                        out += rgb
                            * intensity
                            * (finish.diffuse * opacity * cos_i.powf(finish.brilliance));
                    }
                    if finish.phong != 0.0 {
                        let cos_r = reflect_dir.dot(l_dir);
                        if cos_r > 0.0 {
                            out += intensity
                                * metal_tint
                                * (finish.phong * cos_r.powf(finish.phong_size));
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
        }

        let refl = &finish.reflection;
        let max_refl = refl.max.rgb_vec().max(refl.min.rgb_vec());
        if max_refl.max_element() > 0.0 && depth < self.max_trace_level {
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
                let rray = Ray::new(hit.point, reflect_dir.normalize());
                let (r, _) = self.trace(&rray, depth + 1, w, RayKind::Secondary, ctx);
                let mut rc = r.color;
                if refl.exponent != 1.0 && refl.exponent > 0.0 {
                    rc = rc.max(DVec3::ZERO).powf(refl.exponent);
                }
                out += rc * amount;
            }
            if finish.conserve_energy {
                see_through *= DVec3::ONE - amount.clamp(DVec3::ZERO, DVec3::ONE);
            }
        }
        (out, see_through)
    }

    /// The light arriving through the surface: refracted when the interior
    /// has an index of refraction other than 1, straight on otherwise.
    #[allow(clippy::too_many_arguments)]
    fn transmit(
        &self,
        ray: &Ray,
        hit: &SurfaceHit,
        entering: bool,
        interior: Option<&Interior>,
        depth: u32,
        weight: f64,
        ctx: &mut TraceContext,
    ) -> Radiance {
        if depth >= self.max_trace_level || weight < self.adc_bailout {
            return Radiance::default();
        }
        let ior = interior.map_or(1.0, |i| i.ior);
        let dir = if (ior - 1.0).abs() > 1e-9 {
            let n = if entering { hit.normal } else { -hit.normal };
            let eta = if entering { 1.0 / ior } else { ior };
            let cos_i = -ray.dir.dot(n);
            let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
            if k < 0.0 {
                // Total internal reflection.
                ray.dir + n * (2.0 * cos_i)
            } else {
                (ray.dir * eta + n * (eta * cos_i - k.sqrt())).normalize()
            }
        } else {
            ray.dir
        };
        let tray = Ray::new(hit.point, dir);
        let (mut r, dist) = self.trace(&tray, depth + 1, weight, RayKind::Secondary, ctx);
        // Light travelling inside an interior with fade_distance is absorbed.
        let inside_after = dir.dot(hit.normal) < 0.0;
        if let Some(i) = interior {
            if inside_after && i.fade_distance > 0.0 && dist.is_finite() {
                let att = if i.fade_power >= 1000.0 {
                    (-dist / i.fade_distance).exp()
                } else {
                    1.0 / (1.0 + (dist / i.fade_distance).powf(i.fade_power.max(0.0)))
                };
                r.color *= DVec3::splat(att) + i.fade_color.rgb_vec() * (1.0 - att);
            }
        }
        r
    }

    /// Direction, distance and unshadowed intensity of a light at a point.
    fn light_towards(&self, light: &PreparedLight, offset: DVec3, p: DVec3) -> (DVec3, f64, DVec3) {
        let pos = light.location + offset;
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
        let mut k = light.cone_factor(-l_dir, p);
        if let Some((fd, fp)) = light.fade {
            k *= 2.0 / (1.0 + (dist / fd).powf(fp));
        }
        (l_dir, dist, light.color * k)
    }

    /// The fraction of light passing from `p` towards a light at `dist`:
    /// zero behind an opaque object, tinted by `filter·C + transmit` through
    /// each transparent surface.
    fn shadow_filter(&self, p: DVec3, dir: DVec3, dist: f64, ctx: &mut TraceContext) -> DVec3 {
        let mut factor = DVec3::ONE;
        let mut origin = p;
        let mut remaining = dist;
        for _ in 0..64 {
            ctx.rays += 1;
            let ray = Ray::new(origin, dir);
            let Some(h) = self.geometry.intersect(
                &ray,
                T_MIN,
                remaining - T_MIN,
                RayKind::Shadow,
                &mut ctx.scratch,
            ) else {
                return factor;
            };
            let mat = &self.geometry.materials()[h.material as usize];
            let mut layers = SurfaceLayers::new();
            self.texture_of(mat.texture)
                .evaluate(h.point, h.normal, 1.0, &mut layers);
            let mut through = DVec3::ZERO;
            for &(w, start, end) in &layers.stacks {
                let mut f = DVec3::ONE;
                for l in &layers.layers[start..end] {
                    f *= l.color.rgb_vec() * l.color.f + DVec3::splat(l.color.t);
                }
                through += f * w;
            }
            factor *= through;
            if factor.max_element() < 1e-4 {
                return DVec3::ZERO;
            }
            origin = h.point;
            remaining -= h.t;
        }
        factor
    }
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

fn apply_fog(fog: &scene::Fog, dist: f64, r: &mut Radiance) {
    if fog.distance <= 0.0 {
        return;
    }
    let k = if dist.is_finite() {
        (-dist / fog.distance).exp()
    } else {
        0.0
    };
    let fog_rgb = fog.color.rgb_vec();
    // The fog colour's transmit lets that much of the scene through anyway.
    let k = k + (1.0 - k) * fog.color.t.clamp(0.0, 1.0);
    r.color = r.color * k + fog_rgb * (1.0 - k);
    r.transparency *= k;
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
