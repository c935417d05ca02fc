//! Atmosphere: `fog`, constant and ground fog, blended over what a ray
//! sees.
//!
//! ```pov
//! fog { distance 150 color rgb <0.3, 0.5, 0.2> }                 // fog_type 1
//! fog { fog_type 2 distance 300 color rgbt <1, 1, 1, 0.2>
//!       fog_offset 0.1 fog_alt 1.5 up y
//!       turbulence 0.5 octaves 6 omega 0.5 lambda 2 turb_depth 0.5 }
//! ```
//!
//! POV-Ray's rules (manual, section "Fog", and measurement): a ray of
//! length d keeps `exp(-d·ρ̄/D)` of what it sees, where D is `distance`
//! and ρ̄ the mean fog density along it. Constant fog has density 1
//! everywhere; ground fog has density 1 at heights (along `up`) up to
//! `fog_offset` and, as POV-Ray 3.7 computes it (measured; the manual's
//! formula reads differently), `1/(1 + ((h − fog_offset)/fog_alt)²)`
//! above, integrated between the heights of the ray's ends. Turbulence
//! thins that optical depth by a factor read at the ray's midpoint (see
//! [`PreparedFog::transmittance`]). The fog colour's transmit is a floor
//! on how much of the scene shows through, its filter tints what shows
//! through, and several fogs add their colours (see [`apply_fogs`]).
//! Rainbows: [`apply_rainbows`]; docs/atmosphere.md.

use crate::math::Ray;
use crate::trace::Radiance;
use glam::DVec3;
use scene::noise::{turbulence, NoiseGenerator, Turbulence};
use scene::{Color, Fog, Rainbow, Scene};

/// A fog ready to trace: the scene's fog, its turbulence parameters in
/// POV-Ray's precision and the scene's noise generator (which the fog's
/// turbulence follows, measured).
#[derive(Clone, Debug)]
pub struct PreparedFog {
    fog: Fog,
    turbulence: Option<Turbulence>,
    generator: NoiseGenerator,
}

/// The scene's fogs, prepared; fogs with no `distance` are off (POV-Ray
/// treats a distance of 0 so) and left out.
pub fn prepare_fogs(scene: &Scene) -> Vec<PreparedFog> {
    let generator = NoiseGenerator::from_number(scene.global.noise_generator);
    scene
        .fogs
        .iter()
        .filter(|f| f.distance > 0.0)
        .map(|f| PreparedFog::new(f, generator))
        .collect()
}

impl PreparedFog {
    pub fn new(fog: &Fog, generator: NoiseGenerator) -> Self {
        PreparedFog {
            turbulence: fog
                .turbulence
                .map(|amount| Turbulence::new(amount, fog.octaves, fog.omega, fog.lambda)),
            fog: fog.clone(),
            generator,
        }
    }

    /// The fraction of the light a ray segment of length `dist` (in units
    /// of the ray's direction; infinite for a ray that leaves the scene)
    /// keeps through the fog, before the colour's transmit floor.
    ///
    /// Turbulence (POV-Ray 3.7, measured to 10⁻⁵ on 1×1 renders): with
    /// `d` the segment's length, `T` the scalar turbulence (the fog's
    /// octaves, omega, lambda and the scene's noise generator) at the
    /// segment's midpoint multiplied component-wise by the turbulence
    /// amount, and `s = min(1, turb_depth·T)`, the optical depth τ becomes
    /// `τ·(1 − s·exp(−d/D))`, for ground fog as for constant fog. The
    /// fog's transformations do not move the point (measured).
    pub fn transmittance(&self, ray: &Ray, dist: f64) -> f64 {
        let fog = &self.fog;
        let len = ray.dir.length();
        if len == 0.0 || fog.distance <= 0.0 {
            return 1.0;
        }
        let length = dist * len;
        let mut optical = if fog.fog_type == 2 {
            ground_fog_depth(fog, ray.origin, ray.dir / len, length)
        } else {
            length
        };
        if let (Some(t), true) = (&self.turbulence, length.is_finite()) {
            let mid = ray.origin + ray.dir * (dist * 0.5);
            let s = (fog.turb_depth * turbulence(mid * t.amount, t, self.generator)).min(1.0);
            optical *= 1.0 - s * (-length / fog.distance).exp();
        }
        if optical.is_finite() {
            (-optical / fog.distance).exp()
        } else {
            0.0
        }
    }
}

/// What the fogs do over the first `dist` of `ray`: the factor on the
/// light behind them (each fog's `k·(1 − f + f·c)`), on its alpha (each
/// `k`), and the light they add (`Σ (1 − kᵢ)·cᵢ`), where
/// `k = max(transmittance, transmit)`.
fn fog_effect(fogs: &[PreparedFog], ray: &Ray, dist: f64) -> (DVec3, f64, DVec3) {
    let mut keep = DVec3::ONE;
    let mut alpha_keep = 1.0;
    let mut add = DVec3::ZERO;
    for fog in fogs {
        let color = fog.fog.color;
        let k = fog.transmittance(ray, dist).max(color.t);
        let c = color.rgb_vec();
        keep *= k * (DVec3::splat(1.0 - color.f) + c * color.f);
        alpha_keep *= k;
        add += c * (1.0 - k);
    }
    (keep, alpha_keep, add)
}

/// Blends every fog's colour into what the ray saw, as POV-Ray 3.7 does
/// (measured): each fog keeps `k = max(exp(-depth/D), transmit)` of the
/// light behind it, its filter tints that kept part by its colour, and
/// the fogs' own colours add up independently of their order:
/// `obj · Π kᵢ(1 − fᵢ + fᵢ·cᵢ) + Σ (1 − kᵢ)·cᵢ`.
pub fn apply_fogs(fogs: &[PreparedFog], ray: &Ray, dist: f64, r: &mut Radiance) {
    if fogs.is_empty() {
        return;
    }
    let (keep, alpha_keep, add) = fog_effect(fogs, ray, dist);
    r.color = r.color * keep + add;
    r.transparency *= alpha_keep;
}

/// What the fogs let through over the first `dist` of `ray`: each fog's
/// `k·(1 − f + f·c)` as in [`apply_fogs`], without the fog's own colour
/// (light reaching a surface through fog, `media_attenuation on`).
pub fn fog_keep(fogs: &[PreparedFog], ray: &Ray, dist: f64) -> DVec3 {
    fog_effect(fogs, ray, dist).0
}

/// Blends every rainbow into what the ray saw (POV-Ray 3.7, manual and
/// measurement). A ray at angle θ from the rainbow's `direction` inside
/// `angle ± width/2` takes the colour map at `(θ − angle + width/2)/width`
/// (plus `jitter` noise); with `k = max(exp(-depth/distance), transmit)`
/// the result is `obj·k·(1 − f' + f'·c) + (1 − k)·c`, where the effective
/// filter is `f' = filter·(1 − k)` (measured). An `arc_angle` below 360
/// keeps the arc within ±arc/2 of `up` (around the direction); between
/// ±falloff/2 and ±arc/2 its weight falls as 1 − smoothstep (measured).
pub fn apply_rainbows(rainbows: &[Rainbow], ray: &Ray, dist: f64, r: &mut Radiance) {
    for rb in rainbows {
        apply_rainbow(rb, ray, dist, r);
    }
}

fn apply_rainbow(rb: &Rainbow, ray: &Ray, dist: f64, r: &mut Radiance) {
    if rb.width <= 0.0 || rb.color_map.is_empty() {
        return;
    }
    let (Some(d), Some(axis)) = (ray.dir.try_normalize(), rb.direction.try_normalize()) else {
        return;
    };
    let theta = d.dot(axis).clamp(-1.0, 1.0).acos().to_degrees();
    let mut index = (theta - rb.angle + rb.width / 2.0) / rb.width;
    if rb.jitter != 0.0 {
        index += rb.jitter * (direction_hash(d) - 0.5);
    }
    if !(0.0..=1.0).contains(&index) {
        return;
    }
    let mut weight = 1.0;
    if rb.arc_angle < 360.0 {
        let up = rb.up - axis * rb.up.dot(axis);
        let side = d - axis * d.dot(axis);
        let (Some(up), Some(side)) = (up.try_normalize(), side.try_normalize()) else {
            return;
        };
        let phi = side.dot(up).clamp(-1.0, 1.0).acos().to_degrees();
        let arc = rb.arc_angle / 2.0;
        let fall = (rb.falloff_angle / 2.0).min(arc);
        if phi > arc {
            return;
        }
        if phi > fall && arc > fall {
            let t = (phi - fall) / (arc - fall);
            weight = 1.0 - t * t * (3.0 - 2.0 * t);
        }
    }
    let c = map_color(&rb.color_map, index);
    let k_exp = if rb.distance > 0.0 && dist.is_finite() {
        (-dist * ray.dir.length() / rb.distance).exp()
    } else {
        0.0
    };
    let k = k_exp.max(c.t);
    let f = c.f * (1.0 - k);
    let rgb = c.rgb_vec();
    let full = r.color * (k * (DVec3::splat(1.0 - f) + rgb * f)) + rgb * (1.0 - k);
    r.color += (full - r.color) * weight;
    r.transparency *= 1.0 - weight * (1.0 - k);
}

/// The colour map at `v`, linearly between its entries.
fn map_color(map: &[(f64, Color)], v: f64) -> Color {
    let Some(i) = map.iter().position(|(at, _)| *at > v) else {
        return map[map.len() - 1].1;
    };
    if i == 0 {
        return map[0].1;
    }
    let (a, ca) = map[i - 1];
    let (b, cb) = map[i];
    if b > a {
        ca.lerp(cb, (v - a) / (b - a))
    } else {
        cb
    }
}

/// A value in [0, 1) fixed by a direction (jitter: deterministic).
fn direction_hash(d: DVec3) -> f64 {
    let mut h = d.x.to_bits() ^ d.y.to_bits().rotate_left(21) ^ d.z.to_bits().rotate_left(42);
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^= h >> 33;
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// ∫ density dt along the unit direction `dir` from `origin` for `length`.
fn ground_fog_depth(fog: &Fog, origin: DVec3, dir: DVec3, length: f64) -> f64 {
    let up = fog.up.try_normalize().unwrap_or(DVec3::Y);
    let h0 = origin.dot(up);
    let rate = dir.dot(up);
    let density = |h: f64| density_at(fog, h);
    if rate.abs() < 1e-9 {
        return length * density(h0);
    }
    let h1 = if length.is_finite() {
        h0 + rate * length
    } else if rate > 0.0 {
        f64::INFINITY
    } else {
        return f64::INFINITY;
    };
    (height_integral(fog, h1) - height_integral(fog, h0)) / rate
}

fn density_at(fog: &Fog, h: f64) -> f64 {
    if h <= fog.fog_offset {
        return 1.0;
    }
    if fog.fog_alt <= 0.0 {
        return 0.0;
    }
    let u = (h - fog.fog_offset) / fog.fog_alt;
    1.0 / (1.0 + u * u)
}

/// An antiderivative of the ground fog density over height: linear below
/// the offset, `alt·atan((h − offset)/alt)` above.
fn height_integral(fog: &Fog, h: f64) -> f64 {
    let alt = fog.fog_alt;
    if h <= fog.fog_offset {
        return h - fog.fog_offset;
    }
    if alt <= 0.0 {
        return 0.0;
    }
    if h.is_infinite() {
        return alt * std::f64::consts::FRAC_PI_2;
    }
    alt * ((h - fog.fog_offset) / alt).atan()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fog(fog_type: u32, turbulence: Option<DVec3>, turb_depth: f64) -> Fog {
        Fog {
            fog_type,
            distance: 10.0,
            color: Color::BLACK,
            fog_offset: 1.0,
            fog_alt: 2.0,
            up: DVec3::Y,
            turbulence,
            octaves: 6,
            omega: 0.5,
            lambda: 2.0,
            turb_depth,
            warp: Vec::new(),
        }
    }

    fn transmittance(f: &Fog, ray: &Ray, dist: f64) -> f64 {
        PreparedFog::new(f, NoiseGenerator::RangeCorrected).transmittance(ray, dist)
    }

    #[test]
    fn ground_fog_is_dense_below_its_offset_and_thin_above() {
        let f = fog(2, None, 0.5);
        let flat_low = Ray::new(DVec3::ZERO, DVec3::X);
        assert!((transmittance(&f, &flat_low, 10.0) - (-1.0f64).exp()).abs() < 1e-12);
        // At offset + alt the density is a half.
        let flat_high = Ray::new(DVec3::new(0.0, 3.0, 0.0), DVec3::X);
        assert!((transmittance(&f, &flat_high, 10.0) - (-0.5f64).exp()).abs() < 1e-12);
    }

    #[test]
    fn rising_ray_integrates_the_density() {
        let f = fog(2, None, 0.5);
        // From height 1 straight up to 3: ∫ 1/(1 + ((h-1)/2)²) dh = 2·atan 1.
        let up = Ray::new(DVec3::new(0.0, 1.0, 0.0), DVec3::Y);
        let pi = std::f64::consts::PI;
        assert!((transmittance(&f, &up, 2.0) - (-pi / 20.0).exp()).abs() < 1e-12);
        // Up to infinity: π.
        let k = transmittance(&f, &up, f64::INFINITY);
        assert!((k - (-pi / 10.0).exp()).abs() < 1e-12);
    }

    /// POV-Ray 3.7 renders (1×1, 16-bit PPM, linear): a white fog over a
    /// black hollow sphere or plane at distance `dist`; the value is
    /// 1 − pixel, good to 10⁻⁵.
    #[test]
    fn turbulence_thins_the_fog_as_pov_ray_does() {
        let ray = Ray::new(DVec3::new(0.37, 0.0, 0.0), DVec3::Z);
        let cases = [
            // amount 1, turb_depth 0.5
            (fog(1, Some(DVec3::ONE), 0.5), 0.488365),
            // turb_depth·T above 1 is taken as 1
            (fog(1, Some(DVec3::ONE), 1.0), 0.531456),
            // amount 0: the turbulence at the origin still counts
            (fog(1, Some(DVec3::ZERO), 1.0), 1.0 - 0.605447),
        ];
        for (f, want) in cases {
            let got = transmittance(&f, &ray, 10.0);
            assert!((got - want).abs() < 2e-5, "{got} vs {want}");
        }
        let f = fog(1, Some(DVec3::ONE), 0.5);
        let got = PreparedFog::new(&f, NoiseGenerator::Original).transmittance(&ray, 10.0);
        assert!((got - (1.0 - 0.515511)).abs() < 2e-5, "{got}");
        // Ground fog, a slanted ray, an uneven amount: the same factor on
        // the ground fog's optical depth.
        let ray = Ray::new(
            DVec3::new(0.37, 0.5, 0.0),
            DVec3::new(0.3, 0.2, 1.0).normalize(),
        );
        let plain = transmittance(&fog(2, None, 0.5), &ray, 8.0);
        assert!((plain - (1.0 - 0.532708)).abs() < 2e-5, "{plain}");
        let f = fog(2, Some(DVec3::new(0.5, 1.0, 1.5)), 0.5);
        let got = transmittance(&f, &ray, 8.0);
        assert!((got - (1.0 - 0.467842)).abs() < 2e-5, "{got}");
        // The background: no change.
        let far = transmittance(&f, &ray, f64::INFINITY);
        assert_eq!(far, transmittance(&fog(2, None, 0.5), &ray, f64::INFINITY));
    }
}
