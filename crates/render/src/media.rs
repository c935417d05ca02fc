//! Participating media inside objects (docs/media.md).
//!
//! ```pov
//! sphere { 0, 1 pigment { rgbt 1 } hollow
//!   interior { media { emission 0.5 absorption 0.2 scattering { 1, 0.3 extinction 1 }
//!     density { spherical color_map { [0 rgb 0] [1 rgb 1] } } } } }
//! ```
//!
//! Every object whose interior holds media is a *container*, kept in its
//! own small [`Geometry`]. For each ray segment the tracer follows (from
//! its origin to the surface it hits), the parts of the segment inside each
//! container are found by intersecting the segment with the container
//! alone and counting entries and exits, so the camera or a light may be
//! inside, and containers need not know the interior stack of the ray.
//! Along each inside part the media's optical depth and the light it adds
//! (emission, and light from light sources scattered towards the viewer)
//! are integrated:
//!
//! `L = L_behind·T(a, b) + ∫ T(a, s)·(e(s) + σ_s(s)·Σ_lights L_i·phase) ds`,
//! `T(a, s) = exp(−∫ σ_t)`, `σ_t = density·(absorption + extinction·scattering)`.
//!
//! Constant media without scattering are integrated exactly; scattering
//! media of constant density are summed as POV-Ray does
//! ([`integrate_constant`]); otherwise the part is cut into
//! `intervals·samples` steps whose ends are sampled, each
//! step split in two (up to `aa_level` times) while its ends differ by
//! more than `aa_threshold`, and integrated by the trapezoid rule. The
//! sample points are fixed by the segment, so the result does not depend
//! on threads.

use crate::geometry::{Geometry, Passed, RayKind, Scratch};
use crate::math::{Aabb, Ray};
use crate::texture::{PreparedPigment, TextureContext};
use glam::DVec3;

/// The most surface crossings of one container followed along a segment.
const MAX_CROSSINGS: usize = 32;

struct PreparedScattering {
    kind: u32,
    color: DVec3,
    eccentricity: f64,
}

struct PreparedMedia {
    absorption: DVec3,
    emission: DVec3,
    scattering: Option<PreparedScattering>,
    density: Vec<PreparedPigment>,
    /// `absorption + extinction·scattering`, per unit density.
    extinction: DVec3,
    steps: u32,
    /// `(steps, steps per interval)` of a view ray's part where every
    /// density is constant ([`view_steps`]).
    view_steps: (u32, u32),
    aa_level: u32,
    aa_threshold: f64,
}

impl PreparedMedia {
    fn new(m: &scene::Media, ctx: &TextureContext) -> Self {
        let absorption = m.absorption.rgb_vec();
        let extinction = absorption
            + m.scattering
                .as_ref()
                .map_or(DVec3::ZERO, |s| s.color.rgb_vec() * s.extinction);
        PreparedMedia {
            absorption,
            extinction,
            emission: m.emission.rgb_vec(),
            scattering: m.scattering.as_ref().map(|s| PreparedScattering {
                kind: s.kind,
                color: s.color.rgb_vec(),
                eccentricity: s.eccentricity,
            }),
            density: m
                .density
                .iter()
                .map(|d| PreparedPigment::new(d, ctx))
                .collect(),
            steps: (m.intervals.max(1) * m.samples.1.max(1)).min(4096),
            view_steps: view_steps(m),
            aa_level: m.aa_level,
            aa_threshold: m.aa_threshold,
        }
    }

    fn constant_density(&self) -> Option<DVec3> {
        let mut d = DVec3::ONE;
        for p in &self.density {
            match p {
                PreparedPigment::Solid(c) => d *= c.rgb_vec(),
                _ => return None,
            }
        }
        Some(d)
    }

    fn density_at(&self, p: DVec3) -> DVec3 {
        let mut d = DVec3::ONE;
        for pig in &self.density {
            d *= pig.color_at(p).rgb_vec();
        }
        d
    }
}

/// An object whose interior holds media, or the atmosphere (no geometry:
/// everywhere).
struct Container {
    geometry: Option<Geometry>,
    /// A box that every crossing of the geometry lies in, where it has one
    /// (no unbounded parts): a ray that misses it has no crossing, and no
    /// part inside the container (`inside_parts`).
    reach: Option<Aabb>,
    media: Vec<PreparedMedia>,
    /// Every density constant and nothing scattered: closed-form integrals.
    constant: Option<(DVec3, DVec3)>,
    /// Absorbing or extinguishing media dim shadow rays, unless the
    /// container is `no_shadow`.
    casts_shadow: bool,
    /// `(steps, aa_level, aa_threshold)`: the finest sampling any of the
    /// media asks for ([`sampling`]).
    sampling: (u32, u32, f64),
    /// Where every density is constant (scattering: nothing else takes
    /// the sampled path then), how a view ray's part is sampled
    /// ([`integrate_constant`]): the most steps and the most
    /// steps per interval any of the media asks for.
    constant_density: Option<(u32, u32)>,
    /// Where every density is constant (scattering or not): the extinction
    /// of a shadow ray per unit length, the same at every sample, which no
    /// aa split can refine (its ends never differ).
    shadow_sigma: Option<DVec3>,
    /// The top-level node of the scene's geometry that is this container's
    /// one box or sphere ([`Geometry::same_convex_in`]): the shadow query's
    /// crossings of it are this container's.
    scene_node: Option<u32>,
}

/// The scene's media containers.
pub(crate) struct MediaSet {
    containers: Vec<Container>,
    /// `media { }` outside any object: along every ray that hits something.
    atmosphere: Option<Container>,
    /// Whether any container dims shadow rays.
    pub casts_shadow: bool,
}

/// One point of a sampled segment: extinction and added light per unit
/// length.
#[derive(Clone, Copy)]
struct Sample {
    sigma: DVec3,
    source: DVec3,
}

/// What a ray picks up along a segment: the transmittance and the light
/// added in front of whatever lies behind.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MediaEffect {
    pub transmittance: DVec3,
    pub added: DVec3,
}

impl MediaSet {
    /// The containers among `objects` (an object with media in its
    /// interior, whole; media on objects inside it are not looked for).
    pub fn new(
        objects: &[scene::Object],
        atmosphere: &[scene::Media],
        ctx: &TextureContext,
    ) -> Option<MediaSet> {
        let mut containers = Vec::new();
        collect(objects, ctx, &mut containers);
        let atmosphere =
            (!atmosphere.is_empty()).then(|| Container::new(None, atmosphere, false, ctx));
        if containers.is_empty() && atmosphere.is_none() {
            return None;
        }
        let casts_shadow = containers.iter().any(|c| c.casts_shadow) || atmosphere.is_some();
        Some(MediaSet {
            containers,
            atmosphere,
            casts_shadow,
        })
    }

    /// The effect of every container along `ray` from its origin to `t_end`
    /// (infinite on a miss). `in_scatter(p, kind, eccentricity)` is the
    /// light from light sources scattered at `p` towards the ray's origin,
    /// per unit of scattering colour. `splits` (sorted) are distances
    /// where the light changes abruptly (spotlight cones): sampling starts
    /// afresh there, as POV-Ray's lit and unlit intervals do.
    pub fn along(
        &self,
        ray: &Ray,
        t_end: f64,
        splits: &[f64],
        scratch: &mut Scratch,
        in_scatter: &mut dyn FnMut(DVec3, u32, f64) -> DVec3,
    ) -> MediaEffect {
        let mut effect = MediaEffect {
            transmittance: DVec3::ONE,
            added: DVec3::ZERO,
        };
        let mut parts = [(0.0, 0.0); MAX_CROSSINGS];
        if let Some(a) = &self.atmosphere {
            if t_end.is_finite() {
                let (t, add) = a.integrate(ray, 0.0, t_end, splits, in_scatter);
                effect.added = add;
                effect.transmittance = t;
            }
        }
        let inv_dir = ray.dir.recip();
        for c in &self.containers {
            let Some(g) = &c.geometry else { continue };
            if !c.may_meet(ray, inv_dir) {
                continue;
            }
            let mut n = 0;
            inside_parts(g, ray, t_end, scratch, |a, b| {
                parts[n] = (a, b);
                n += 1;
            });
            // Far to near: each part dims what lies behind it.
            for &(a, b) in parts[..n].iter().rev() {
                let (t, add) = c.integrate(ray, a, b, splits, in_scatter);
                effect.added = effect.added * t + add;
                effect.transmittance *= t;
            }
        }
        effect
    }

    /// Links each container that is one box or sphere to the same shape in
    /// the scene's geometry, whose crossings a shadow query lists.
    pub fn link(&mut self, scene: &Geometry) {
        for c in &mut self.containers {
            c.scene_node = c.geometry.as_ref().and_then(|g| g.same_convex_in(scene));
        }
    }

    /// The transmittance of the shadow-casting containers from `p` along
    /// `dir` over `crossed`, the distance to the last surface the shadow
    /// ray passed through (POV-Ray 3.7, measured: media dims the light only
    /// up to there, so a light inside a container shines undimmed on what
    /// shares the container with it), and of the atmosphere over
    /// `atmosphere` (the distance to the light, when it has
    /// `media_attenuation on`). `walked`: where one shadow query from `p`
    /// along `dir` (the same ray) found all that `crossed` comes from, the
    /// crossings it passed, every one between `t_min` (1e-6) and the light
    /// less `t_min`: a linked container's crossings are taken from there.
    pub fn shadow(
        &self,
        p: DVec3,
        dir: DVec3,
        crossed: f64,
        atmosphere: Option<f64>,
        scratch: &mut Scratch,
        walked: Option<&[Passed]>,
    ) -> DVec3 {
        let ray = Ray::new(p, dir);
        let mut t = DVec3::ONE;
        if let (Some(a), Some(dist)) = (&self.atmosphere, atmosphere) {
            if dist.is_finite() {
                t = a.transmittance(&ray, 0.0, dist);
            }
        }
        if crossed <= 0.0 {
            return t;
        }
        let dist = crossed;
        let inv_dir = dir.recip();
        for c in self.containers.iter().filter(|c| c.casts_shadow) {
            let Some(g) = &c.geometry else { continue };
            if let (Some(node), Some(walked)) = (c.scene_node, walked) {
                // The crossings the convex query would give, past 1e-6
                // as the walk's are: those short of the light are all
                // listed, and where one is, the rest lie past `dist` and
                // change no part (docs/media.md). Where none is, the
                // origin may be inside: the container's own query tells.
                let mut crossings = [(0.0f64, 0i32); 2];
                let mut n = 0;
                let mut last = 0.0;
                let mut beyond = false;
                for w in walked.iter().filter(|w| w.node == node) {
                    if n == 2 || beyond {
                        break;
                    }
                    if w.t > last + 1e-6 {
                        crossings[n] = (w.t, if w.entering { 1 } else { -1 });
                        n += 1;
                        last = w.t;
                        beyond = w.t >= dist;
                    }
                }
                if n > 0 {
                    parts_between(&crossings[..n], beyond, dist, |a, b| {
                        t *= c.transmittance(&ray, a, b);
                    });
                    continue;
                }
            }
            if !c.may_meet(&ray, inv_dir) {
                continue;
            }
            inside_parts(g, &ray, dist, scratch, |a, b| {
                t *= c.transmittance(&ray, a, b);
            });
        }
        t
    }
}

fn collect(objects: &[scene::Object], ctx: &TextureContext, out: &mut Vec<Container>) {
    for o in objects {
        match &o.interior {
            Some(i) if !i.media.is_empty() => {
                let mut shape = o.clone();
                shape.flags.no_image = false;
                shape.flags.no_reflection = false;
                shape.flags.no_shadow = false;
                let mut geometry = Geometry::build(std::slice::from_ref(&shape));
                // Only the crossings' distances and sides are read.
                let none = vec![false; geometry.materials().len()];
                geometry.set_uv_readers(none);
                out.push(Container::new(
                    Some(geometry),
                    &i.media,
                    !o.flags.no_shadow,
                    ctx,
                ));
            }
            _ => collect(o.children(), ctx, out),
        }
    }
}

impl Container {
    fn new(
        geometry: Option<Geometry>,
        media: &[scene::Media],
        shadows: bool,
        ctx: &TextureContext,
    ) -> Container {
        let media: Vec<PreparedMedia> = media.iter().map(|m| PreparedMedia::new(m, ctx)).collect();
        let constant = media
            .iter()
            .all(|m| m.scattering.is_none())
            .then(|| {
                let mut sigma = DVec3::ZERO;
                let mut emission = DVec3::ZERO;
                for m in &media {
                    let d = m.constant_density()?;
                    sigma += m.absorption * d;
                    emission += m.emission * d;
                }
                Some((sigma, emission))
            })
            .flatten();
        let casts_shadow = shadows && media.iter().any(|m| m.extinction.max_element() > 0.0);
        let scatters = media.iter().any(|m| m.scattering.is_some());
        let sampling = sampling(&media, scatters);
        let constant_density = media
            .iter()
            .all(|m| m.constant_density().is_some())
            .then(|| {
                let steps = media.iter().map(|m| m.view_steps.0).max().unwrap_or(2);
                let per = media.iter().map(|m| m.view_steps.1).max().unwrap_or(2);
                (steps, per)
            });
        // The sum as a shadow ray's sample adds it up (`transmittance`).
        let shadow_sigma = media
            .iter()
            .try_fold(DVec3::ZERO, |sigma, m| {
                let d = m.constant_density()?;
                Some(if m.extinction.max_element() > 0.0 {
                    sigma + m.extinction * d
                } else {
                    sigma
                })
            })
            // Equal ends split only under a negative threshold.
            .filter(|s| s.is_finite() && (sampling.1 == 0 || !(0.0 > sampling.2)));
        let reach = geometry
            .as_ref()
            .filter(|g| g.all_bounded())
            .map(|g| g.bounds().padded(1e-7));
        Container {
            geometry,
            reach,
            media,
            constant,
            casts_shadow,
            sampling,
            constant_density,
            shadow_sigma,
            scene_node: None,
        }
    }
}

/// The parts of `ray` between its origin and `t_end` that lie inside the
/// container, near to far, each given to `part(a, b)`. Entries and exits
/// are counted, so overlapping pieces of a union work; the depth at the
/// origin is the least that never goes negative.
fn inside_parts(
    g: &Geometry,
    ray: &Ray,
    t_end: f64,
    scratch: &mut Scratch,
    part: impl FnMut(f64, f64),
) {
    // Each crossing is the nearest one past the last (by 1e-6); one
    // crossing past the end tells whether the end is inside.
    if let Some((list, m)) = g.convex_crossings(ray, 1e-6, RayKind::Secondary) {
        let mut crossings = [(0.0f64, 0i32); 2];
        let mut n = 0;
        let mut t = 0.0;
        let mut beyond = false;
        for &(tc, entering) in &list[..m] {
            if tc > t + 1e-6 {
                crossings[n] = (tc, if entering { 1 } else { -1 });
                n += 1;
                t = tc;
                if tc >= t_end {
                    beyond = true;
                    break;
                }
            }
        }
        return parts_between(&crossings[..n], beyond, t_end, part);
    }
    let mut crossings = [(0.0f64, 0i32); MAX_CROSSINGS];
    let mut n = 0;
    let mut t = 0.0;
    let mut beyond = false;
    while n < MAX_CROSSINGS {
        let Some(h) = g.intersect(ray, t + 1e-6, f64::INFINITY, RayKind::Secondary, scratch) else {
            break;
        };
        crossings[n] = (h.t, if h.normal.dot(ray.dir) < 0.0 { 1 } else { -1 });
        n += 1;
        t = h.t;
        if h.t >= t_end {
            beyond = true;
            break;
        }
    }
    parts_between(&crossings[..n], beyond, t_end, part)
}

/// The inside parts of `[0, t_end]` from the crossings `(t, +1 entering or
/// -1 leaving)` near to far; `beyond`: the last lies at or past `t_end`.
fn parts_between(
    crossings: &[(f64, i32)],
    beyond: bool,
    t_end: f64,
    mut part: impl FnMut(f64, f64),
) {
    let mut depth = 0;
    let mut lowest = 0;
    for &(_, s) in crossings {
        depth += s;
        lowest = lowest.min(depth);
    }
    let mut depth = -lowest;
    let mut start = 0.0;
    let mut parts = 0;
    for &(tc, s) in crossings {
        let was_inside = depth > 0;
        depth += s;
        let tc = tc.min(t_end);
        if was_inside && depth <= 0 && tc > start {
            part(start, tc);
            parts += 1;
        } else if !was_inside && depth > 0 {
            start = tc;
        }
        if tc >= t_end {
            break;
        }
    }
    // Inside at the end of a finite segment that no crossing closed (the
    // search stopped early).
    if depth > 0 && !beyond && t_end.is_finite() && parts < MAX_CROSSINGS && t_end > start {
        part(start, t_end);
    }
}

impl Container {
    /// False where the line of `ray` (`inv_dir` its reciprocal direction)
    /// misses the container's box: then it has no crossing anywhere along
    /// the ray.
    #[inline]
    fn may_meet(&self, ray: &Ray, inv_dir: DVec3) -> bool {
        self.reach
            .is_none_or(|b| b.crosses(ray.origin, inv_dir, 0.0, f64::INFINITY))
    }

    /// Transmittance and added light over `[a, b]` along `ray`.
    fn integrate(
        &self,
        ray: &Ray,
        a: f64,
        b: f64,
        splits: &[f64],
        in_scatter: &mut dyn FnMut(DVec3, u32, f64) -> DVec3,
    ) -> (DVec3, DVec3) {
        let len = b - a;
        if let Some((sigma, emission)) = self.constant {
            let t = (-sigma * len).exp();
            let added = DVec3::new(
                emitted(emission.x, sigma.x, len),
                emitted(emission.y, sigma.y, len),
                emitted(emission.z, sigma.z, len),
            );
            return (t, added);
        }
        let mut sample = |s: f64| {
            let p = ray.at(s);
            let mut sigma = DVec3::ZERO;
            let mut source = DVec3::ZERO;
            for m in &self.media {
                let d = m.density_at(p);
                if d == DVec3::ZERO {
                    continue;
                }
                sigma += m.extinction * d;
                source += m.emission * d;
                if let Some(sc) = &m.scattering {
                    let c = sc.color * d;
                    if c.max_element() > 0.0 {
                        source += c * in_scatter(p, sc.kind, sc.eccentricity);
                    }
                }
            }
            Sample { sigma, source }
        };
        // A part cut at a spotlight's cone keeps the trapezoid steps below:
        // POV-Ray's lit and unlit intervals are not matched, and with
        // `integrate_constant` interior/media/media1, media2 and media3
        // (spotlights) drew further from POV-Ray's renders.
        if let Some((steps, per_interval)) = self.constant_density {
            if !splits.iter().any(|&t| t > a && t < b) {
                return integrate_constant(&mut sample, a, b, steps, per_interval);
            }
        }
        let (steps, level, threshold) = self.sampling;
        let mut acc = (DVec3::ONE, DVec3::ZERO);
        let mut prev = sample(a);
        let mut s0 = a;
        let ends = splits
            .iter()
            .copied()
            .filter(|&t| t > a && t < b)
            .chain(std::iter::once(b));
        for end in ends {
            let h = (end - s0) / steps as f64;
            let mut last = s0;
            for i in 1..=steps {
                let s1 = if i == steps { end } else { s0 + h * i as f64 };
                let next = sample(s1);
                step(
                    &mut sample,
                    (last, prev),
                    (s1, next),
                    level,
                    threshold,
                    &mut acc,
                );
                prev = next;
                last = s1;
            }
            s0 = end;
        }
        acc
    }

    /// Transmittance only, for shadow rays.
    fn transmittance(&self, ray: &Ray, a: f64, b: f64) -> DVec3 {
        let len = b - a;
        if let Some((sigma, _)) = self.constant {
            return (-sigma * len).exp();
        }
        let (steps, level, threshold) = self.sampling;
        let h = len / steps as f64;
        if let Some(sigma) = self.shadow_sigma {
            // The trapezoid steps of the general case below, bit for bit:
            // each multiplies by the exponential of its own length (which
            // rounding varies slightly from step to step), computed once
            // per distinct length.
            let rate = -(sigma + sigma);
            let mut t = DVec3::ONE;
            let mut last = (f64::NAN, DVec3::ONE);
            for i in 1..=steps {
                let s1 = a + h * i as f64;
                let hi = s1 - (s1 - h);
                if hi != last.0 {
                    last = (hi, exp3(rate * (0.5 * hi)));
                }
                t *= last.1;
            }
            return t;
        }
        let mut sample = |s: f64| {
            let p = ray.at(s);
            let mut sigma = DVec3::ZERO;
            for m in &self.media {
                let e = m.extinction;
                if e.max_element() > 0.0 {
                    sigma += e * m.density_at(p);
                }
            }
            Sample {
                sigma,
                source: DVec3::ZERO,
            }
        };
        let mut acc = (DVec3::ONE, DVec3::ZERO);
        let mut prev = sample(a);
        for i in 1..=steps {
            let s1 = a + h * i as f64;
            let next = sample(s1);
            step(
                &mut sample,
                (s1 - h, prev),
                (s1, next),
                level,
                threshold,
                &mut acc,
            );
            prev = next;
        }
        acc.0
    }
}

/// The finest sampling any of `media` asks for: `(steps, aa_level,
/// aa_threshold)`.
fn sampling(media: &[PreparedMedia], scatters: bool) -> (u32, u32, f64) {
    // Scattered light varies along the ray with the light's shadow; two
    // steps at least come closest to POV-Ray's integral (measured on a lit
    // sphere of constant scattering media).
    let least = if scatters { 2 } else { 1 };
    let steps = media.iter().map(|m| m.steps).max().unwrap_or(1).max(least);
    let level = media.iter().map(|m| m.aa_level).max().unwrap_or(0);
    let threshold = media
        .iter()
        .map(|m| m.aa_threshold)
        .fold(f64::INFINITY, f64::min);
    (steps, level, threshold)
}

/// A medium's `samples` (least, most) as POV-Ray 3.7 takes them: without
/// `samples` it samples as with `samples 10` (measured: identical renders
/// of a lit sphere; `samples 1`, 2 and 3 differ from them).
fn pov_samples(m: &scene::Media) -> (u32, u32) {
    if !m.samples_given {
        (10, 10)
    } else {
        m.samples
    }
}

/// How POV-Ray 3.7 cuts a view ray's part for a medium: `(steps, steps
/// per interval)`. Measured with 1x1 16-bit renders of a slab of constant
/// media: with `samples` n (the most, at least 3) each interval takes
/// n/2 + 1 steps, rounded down (1 to 3 give 2, 4 and 5 give 3, 8 and 9
/// give 5, 16 and 17 give 9); media that scatter take that many per
/// interval, media that only emit and absorb that many in all
/// (`intervals` 1 to 10 gave the same).
fn view_steps(m: &scene::Media) -> (u32, u32) {
    let per_interval = pov_samples(m).1.max(3) / 2 + 1;
    let intervals = if m.scattering.is_some() {
        m.intervals.max(1)
    } else {
        1
    };
    ((intervals * per_interval).min(4096), per_interval)
}

/// Transmittance and added light over `[a, b]` where every density is
/// constant, so only the light scattered varies (with the lights'
/// shadows), as POV-Ray 3.7 sums them: `steps` equal steps, each adding its length times the source at one point, dimmed
/// only by the steps in front of it. Measured (1x1 16-bit renders):
/// emission e and absorption σ over a length L in n steps give
/// `e·(L/n)·Σ_{i<n} exp(−σ·i·L/n)` to 1e-5 (σL 0.25 to 8, n 2 to 9), as
/// does scattering lit by a light inside the container; light that grows
/// along the step (a slab lit from behind) reads as though taken near the
/// step's start: `1/(2(k + 1))` of the step in, with k steps per interval
/// (within 1% of POV-Ray's light for samples 1 to 8, intervals 1 and 2;
/// a linear emission density gives the same offsets, 1/6 for k = 2 and 1/8
/// for k = 3).
fn integrate_constant(
    sample: &mut impl FnMut(f64) -> Sample,
    a: f64,
    b: f64,
    steps: u32,
    per_interval: u32,
) -> (DVec3, DVec3) {
    let offset = 1.0 / (2.0 * (per_interval + 1) as f64);
    let h = (b - a) / steps as f64;
    let mut acc = (DVec3::ONE, DVec3::ZERO);
    for i in 0..steps {
        let v = sample(a + h * (i as f64 + offset));
        acc.1 += acc.0 * v.source * h;
        acc.0 *= exp3(-v.sigma * h);
    }
    acc
}

/// `∫₀ᴸ e·exp(−σs) ds`.
fn emitted(e: f64, sigma: f64, len: f64) -> f64 {
    if e == 0.0 {
        0.0
    } else if sigma * len < 1e-9 {
        e * len
    } else {
        e * (1.0 - (-sigma * len).exp()) / sigma
    }
}

/// `v.exp()`, with one exponential for equal components (grey media), the
/// same values.
#[inline]
fn exp3(v: DVec3) -> DVec3 {
    let x = v.x.exp();
    let y = if v.y == v.x { x } else { v.y.exp() };
    let z = if v.z == v.x {
        x
    } else if v.z == v.y {
        y
    } else {
        v.z.exp()
    };
    DVec3::new(x, y, z)
}

/// One trapezoid step from `(s0, v0)` to `(s1, v1)`, split at its middle
/// while its ends differ by more than `threshold` and `level` allows.
/// `acc` is (transmittance so far, light added so far).
fn step(
    sample: &mut impl FnMut(f64) -> Sample,
    (s0, v0): (f64, Sample),
    (s1, v1): (f64, Sample),
    level: u32,
    threshold: f64,
    acc: &mut (DVec3, DVec3),
) {
    if level > 0 {
        let differ = (v0.source - v1.source)
            .abs()
            .max((v0.sigma - v1.sigma).abs())
            .max_element();
        if differ > threshold {
            let sm = 0.5 * (s0 + s1);
            let vm = sample(sm);
            step(sample, (s0, v0), (sm, vm), level - 1, threshold, acc);
            step(sample, (sm, vm), (s1, v1), level - 1, threshold, acc);
            return;
        }
    }
    let h = s1 - s0;
    let t0 = acc.0;
    let t1 = t0 * exp3(-(v0.sigma + v1.sigma) * (0.5 * h));
    acc.1 += (v0.source * t0 + v1.source * t1) * (0.5 * h);
    acc.0 = t1;
}

/// The scattering phase functions. Isotropic scattering of light L by
/// colour C adds C·L per unit length, and Henyey-Greenstein averages 1 over
/// the sphere, both as measured against POV-Ray. The Mie and Rayleigh
/// functions have POV-Ray's shapes (forward lobes 9·x^8 and 50·x^32 with
/// x = (1+cos)/2 over a floor of 1; 1 + cos²) with POV-Ray's scales,
/// measured from renders of a slab of scattering media lit by a parallel
/// light at angles 0° to 180° (16-bit output, to 1e-5): they do not average
/// 1 over the sphere (1.153, 1.247 and 1.066 times that). `cos` is the
/// cosine between the direction the light travels and the direction
/// towards the viewer.
pub(crate) fn phase(kind: u32, eccentricity: f64, cos: f64) -> f64 {
    match kind {
        2 => 0.57666 * (1.0 + 9.0 * ((1.0 + cos) * 0.5).powi(8)),
        3 => 0.49571 * (1.0 + 50.0 * ((1.0 + cos) * 0.5).powi(32)),
        4 => 0.799367 * (1.0 + cos * cos),
        5 => {
            let g = eccentricity.clamp(-0.999, 0.999);
            (1.0 - g * g) / (1.0 + g * g - 2.0 * g * cos).powf(1.5)
        }
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_as_measured() {
        // Isotropic and Henyey-Greenstein average 1 over the sphere.
        for (kind, g) in [(1, 0.0), (5, 0.5), (5, -0.3)] {
            let n = 20000;
            let mean: f64 = (0..n)
                .map(|i| phase(kind, g, -1.0 + 2.0 * (i as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            assert!((mean - 1.0).abs() < 1e-3, "kind {kind}: {mean}");
        }
        // POV-Ray 3.7's pixel over its scattering colour (a slab of length
        // 1, a parallel light of 1; angle between the light's direction
        // and the direction to the eye; 16-bit pixels, so about 1e-5).
        for (kind, degrees, value) in [
            (2, 180.0, 0.57666),
            (2, 90.0, 0.596933),
            (2, 120.0, 0.576727),
            (3, 180.0, 0.49571),
            (3, 45.0, 0.651873),
            (4, 90.0, 0.799367),
            (4, 0.0, 1.598733),
            (4, 45.0, 1.19905),
        ] {
            let p = phase(kind, 0.0, f64::to_radians(degrees).cos());
            assert!(
                (p - value).abs() < 3e-5 * value,
                "kind {kind} at {degrees}: {p} vs {value}"
            );
        }
    }

    #[test]
    fn emission_closed_form() {
        assert!((emitted(0.5, 0.0, 2.0) - 1.0).abs() < 1e-12);
        assert!((emitted(0.5, 1.0, 1.0) - 0.5 * (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    }
}
