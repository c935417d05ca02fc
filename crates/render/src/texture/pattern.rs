//! Pattern functions: a point in pattern space to a value, with POV-Ray
//! 3.7's turbulence, warps, frequency, phase and wave forms.
//!
//! ```pov
//! pigment { checker color Red color White }
//! pigment { gradient y color_map { [0 Red] [1 Blue] } frequency 2 phase 0.1 sine_wave }
//! pigment { marble turbulence 0.5 octaves 6 omega 0.5 lambda 2 noise_generator 2 }
//! pigment { wood warp { turbulence 0.2 } rotate x*90 warp { repeat 2*x } }
//! ```
//!
//! The value pipeline is POV-Ray's: world point → pattern space (the
//! pattern's transform, then warps and transforms between them, outermost
//! first) → the classic `turbulence` displacement (innermost, whatever its
//! place in the scene) → the pattern → frequency, phase, the fold into
//! [0, 1] and the wave form (not for block patterns). See `docs/noise.md`.

use super::crackle;
use super::density::DensityGrid;
use super::image::{map_point, Filter, Image};
use super::noise::{
    dnoise, dturbulence, noise, noise_many, stretched_noise, stretched_noise_many, turbulence,
    NoiseGenerator, Turbulence,
};
use super::warp::PreparedWarp;
use super::{PreparedPigment, TextureContext};
use crate::geometry::Geometry;
use glam::{DAffine3, DMat3, DVec3};
use scene::{Color, Pattern, PatternSpec, WaveType};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;
use std::sync::OnceLock;

/// Block patterns choose a map entry by index instead of blending.
pub fn is_block(p: &Pattern) -> bool {
    matches!(
        p,
        Pattern::Checker
            | Pattern::Hexagon
            | Pattern::Brick { .. }
            | Pattern::Square
            | Pattern::Triangular
            | Pattern::Object(_)
            | Pattern::MaterialMap(_)
    )
}

/// Patterns that use the classic turbulence themselves instead of being
/// displaced by it.
fn has_own_turbulence(p: &Pattern) -> bool {
    matches!(
        p,
        Pattern::Marble | Pattern::Wood | Pattern::Spiral1(_) | Pattern::Spiral2(_)
    )
}

/// A pattern ready to evaluate: inverse transform, warps in evaluation
/// order, turbulence with POV-Ray's single-precision parameters.
#[derive(Clone, Debug)]
pub struct PreparedPattern {
    pub pattern: Pattern,
    pub pattern_from_world: DAffine3,
    /// Takes a world-space gradient (or normal) into pattern space's dual:
    /// `transpose(pattern_from_world)` maps pattern gradients to world.
    pub world_gradient_from_pattern: DMat3,
    /// Takes a world normal into pattern space (`transpose(world_from_pattern)`).
    pub pattern_normal_from_world: DMat3,
    warps: Vec<PreparedWarp>,
    turbulence: Option<Turbulence>,
    generator: NoiseGenerator,
    /// How many of the wave sources ripples and waves sum
    /// (`global_settings { number_of_waves }`, 1 to [`WAVE_SOURCES`]).
    waves: usize,
    frequency: f64,
    phase: f64,
    wave: WaveType,
    pub block: bool,
    /// A `checker` without warps or turbulence: [`PreparedPattern::value`]
    /// reads it straight from the transformed point (a checkered floor's
    /// value took about 180 instructions through the general path's
    /// calls).
    plain_checker: bool,
    /// The pigment of a `pigment_pattern`, prepared by `with_context`.
    pigment: Option<Arc<PreparedPigment>>,
    /// The voxels of a `density_file`, loaded by `with_context`.
    density: Option<Arc<DensityGrid>>,
    /// The object of an `object` pattern, prepared for inside tests.
    object: Option<Arc<Geometry>>,
    /// The image of a `material_map`, loaded by `with_context`.
    image: Option<Arc<Image>>,
}

impl PreparedPattern {
    pub fn new(spec: &PatternSpec, global_generator: NoiseGenerator) -> Self {
        Self::moved(spec, None, global_generator)
    }

    /// The pattern moved by `moved` after its own transform (a map's
    /// transform not yet applied to its entries, `scene::SharedMap`).
    fn moved(
        spec: &PatternSpec,
        moved: Option<&DAffine3>,
        global_generator: NoiseGenerator,
    ) -> Self {
        let world_from_pattern = super::moved_by(&spec.transform.world_from_local, moved);
        let pattern_from_world = world_from_pattern.inverse();
        let pattern = match &spec.pattern {
            // POV-Ray normalises the gradient direction.
            Pattern::Gradient(v) => Pattern::Gradient(v.normalize_or_zero()),
            p => p.clone(),
        };
        let turbulence = spec
            .turbulence
            .filter(|t| *t != DVec3::ZERO)
            .map(|t| Turbulence::new(t, spec.octaves, spec.omega, spec.lambda));
        PreparedPattern {
            block: is_block(&pattern),
            plain_checker: matches!(pattern, Pattern::Checker)
                && spec.warps.is_empty()
                && turbulence.is_none(),
            pattern,
            pattern_from_world,
            world_gradient_from_pattern: pattern_from_world.matrix3.transpose(),
            pattern_normal_from_world: world_from_pattern.matrix3.transpose(),
            warps: spec.warps.iter().rev().map(PreparedWarp::new).collect(),
            turbulence,
            generator: spec
                .noise_generator
                .map_or(global_generator, NoiseGenerator::from_number),
            waves: WAVE_SOURCES,
            // Stored in single precision by POV-Ray.
            frequency: spec.frequency as f32 as f64,
            phase: spec.phase as f32 as f64,
            wave: spec.wave,
            pigment: None,
            density: None,
            image: None,
            object: match &spec.pattern {
                Pattern::Object(o) => Some(Arc::new(Geometry::build(std::slice::from_ref(o)))),
                _ => None,
            },
        }
    }

    /// Prepares a pattern whose evaluation needs more of the scene than
    /// the noise generator (`pigment_pattern`'s pigment, `density_file`'s
    /// voxels; a file that cannot be read is reported in `ctx.errors` and
    /// reads 0).
    pub fn with_context(spec: &PatternSpec, ctx: &TextureContext) -> Self {
        Self::with_context_moved(spec, None, ctx)
    }

    /// [`PreparedPattern::with_context`], moved by `moved` after the
    /// pattern's own transform.
    pub(crate) fn with_context_moved(
        spec: &PatternSpec,
        moved: Option<&DAffine3>,
        ctx: &TextureContext,
    ) -> Self {
        let mut prepared = PreparedPattern::moved(spec, moved, ctx.noise_generator);
        prepared.set_number_of_waves(ctx.number_of_waves);
        match &spec.pattern {
            Pattern::PigmentPattern(pg) => {
                prepared.pigment = Some(Arc::new(PreparedPigment::new(pg, ctx)));
            }
            Pattern::MaterialMap(im) => prepared.image = ctx.image(im),
            Pattern::DensityFile { path, .. } => match DensityGrid::load(path) {
                Ok(grid) => prepared.density = Some(Arc::new(grid)),
                Err(e) => ctx.errors.borrow_mut().push(e),
            },
            _ => {}
        }
        prepared
    }

    /// The pattern-space point for a world point (before the classic
    /// turbulence).
    pub fn local_point(&self, p_world: DVec3) -> DVec3 {
        let mut p = self.pattern_from_world.transform_point3(p_world);
        for w in &self.warps {
            p = w.apply(p);
        }
        p
    }

    /// The pattern's value at a world point with unit world normal `n`:
    /// in [0, 1] for continuous patterns, the block index for block
    /// patterns.
    #[inline]
    pub fn value(&self, p_world: DVec3, n_world: DVec3) -> f64 {
        if self.plain_checker {
            // What `local_point`, `raw_at_local` and `raw` give it.
            return checker_at(self.pattern_from_world.transform_point3(p_world));
        }
        self.value_at_local(self.local_point(p_world), n_world)
    }

    /// The value at a pattern-space point (after warps), as `value` gives it.
    pub fn value_at_local(&self, p: DVec3, n_world: DVec3) -> f64 {
        let raw = self.raw_at_local(p, n_world);
        if self.block {
            return raw;
        }
        self.shape(raw)
    }

    /// `value_at_local` at four pattern-space points (a normal's
    /// tetrahedron samples), bit-identical; the noise patterns evaluate
    /// their noise for the four at once.
    pub fn values_at_local4(&self, p: [DVec3; 4], n_world: DVec3) -> [f64; 4] {
        let p = match &self.turbulence {
            Some(t) if !has_own_turbulence(&self.pattern) => {
                p.map(|q| q + t.amount * dturbulence(q, t))
            }
            _ => p,
        };
        let g = self.generator;
        let raw = match &self.pattern {
            Pattern::Granite => granite4(&p, g),
            Pattern::Bozo | Pattern::Spotted | Pattern::Bumps => noise_many(&p, g),
            Pattern::Dents => noise_many(&p, g).map(|v| v.powi(3)),
            _ => p.map(|q| self.raw(q, n_world)),
        };
        if self.block {
            return raw;
        }
        let mut v = raw;
        for x in v.iter_mut() {
            *x = self.shape(*x);
        }
        v
    }

    /// A pattern-space point moved by the classic `turbulence` (image
    /// maps use it to place the image).
    pub fn displaced(&self, p: DVec3) -> DVec3 {
        match &self.turbulence {
            Some(t) => p + t.amount * dturbulence(p, t),
            None => p,
        }
    }

    /// The raw pattern value at a pattern-space point (turbulence included).
    pub fn raw_at_local(&self, p: DVec3, n_world: DVec3) -> f64 {
        let p = match &self.turbulence {
            Some(t) if !has_own_turbulence(&self.pattern) => p + t.amount * dturbulence(p, t),
            _ => p,
        };
        self.raw(p, n_world)
    }

    /// Frequency, phase, the fold into [0, 1] and the wave form. (Ripples
    /// and waves use frequency and phase inside as well: measured, POV-Ray
    /// applies them twice there.)
    pub fn shape(&self, raw: f64) -> f64 {
        apply_wave(self.wave, fold(raw * self.frequency + self.phase))
    }

    fn raw(&self, p: DVec3, n_world: DVec3) -> f64 {
        let g = self.generator;
        match &self.pattern {
            Pattern::Agate { turb } => {
                let t = self
                    .turbulence
                    .unwrap_or(Turbulence::new(DVec3::ZERO, 6, 0.5, 2.0));
                let v = 1.3 * turb * turbulence(p, &t, g) + 1.1 * p.z;
                (0.5 * ((TAU * v).sin() + 1.0)).clamp(0.0, 1.0).powf(0.77)
            }
            Pattern::Boxed => 1.0 - p.abs().max_element().min(1.0),
            Pattern::Bozo | Pattern::Spotted | Pattern::Bumps => noise(p, g),
            Pattern::Dents => noise(p, g).powi(3),
            Pattern::Brick { size, mortar } => brick(p, *size, *mortar),
            Pattern::Cells => crackle::cells(p),
            Pattern::Checker => checker_at(p),
            Pattern::Crackle {
                form,
                metric,
                offset,
                solid,
            } => crackle::crackle(p, *form, *metric, *offset, *solid, g),
            Pattern::Cylindrical => 1.0 - p.x.hypot(p.z).min(1.0),
            Pattern::Facets { .. } => 0.0,
            Pattern::Gradient(axis) => fold_above_one(p.dot(*axis)),
            Pattern::Granite => granite(p, g),
            Pattern::Hexagon => hexagon(p),
            Pattern::Leopard => {
                let v = (p.x.sin() + p.y.sin() + p.z.sin()) / 3.0;
                v * v
            }
            Pattern::Marble => p.x + self.own_turbulence(p),
            Pattern::Onion => fold_above_one(p.length()),
            Pattern::Planar => 1.0 - p.y.abs().min(1.0),
            Pattern::Quilted { c0, c1 } => quilted(p, *c0, *c1),
            Pattern::Radial => {
                // POV-Ray's raw value runs over [0.25, 1.25) (measured: the
                // first quarter turn is folded with the 1.00001 period).
                let v = (-p.z).atan2(p.x) / TAU;
                if v < 0.25 {
                    v + 1.0
                } else {
                    v
                }
            }
            Pattern::Ripples => {
                let mut sum = 0.0;
                let sources = self.wave_sources();
                for s in sources {
                    let len = (p - *s).length();
                    let len = if len == 0.0 { 1.0 } else { len };
                    sum += (TAU * (len * self.frequency + self.phase)).sin();
                }
                0.5 * (1.0 + sum / sources.len() as f64)
            }
            Pattern::Waves => {
                let mut sum = 0.0;
                let sources = self.wave_sources();
                for (i, s) in sources.iter().enumerate() {
                    let f = wave_frequency(i);
                    let len = (p - *s).length();
                    let len = if len == 0.0 { 1.0 } else { len };
                    sum += (TAU * (len * self.frequency * f + self.phase)).sin() / f;
                }
                0.2 * (2.5 + sum / sources.len() as f64)
            }
            Pattern::Slope {
                direction,
                low,
                high,
                point_at,
                altitude,
            } => {
                // Measured: the slope is linear in the angle between the
                // normal and the direction (1 along it, 0.5 across, 0
                // against), mapped from [low, high] without clamping; values
                // above 1 wrap as gradient's do.
                let n_local = (self.pattern_normal_from_world * n_world).normalize_or_zero();
                let d = if *point_at {
                    (*direction - p).normalize_or_zero()
                } else {
                    direction.normalize_or_zero()
                };
                let mut v = 1.0 - n_local.dot(d).clamp(-1.0, 1.0).acos() / PI;
                if high != low {
                    v = (v - low) / (high - low);
                }
                let v = match altitude {
                    // The slope and the gradient along `a` over [lo, hi],
                    // weighted by the lengths of the two vectors.
                    Some((a, lo, hi)) if *a != DVec3::ZERO && !*point_at => {
                        let (ws, wa) = (direction.length(), a.length());
                        let mut g = p.dot(*a / wa);
                        if hi != lo {
                            g = (g - lo) / (hi - lo);
                        }
                        (ws * v + wa * g) / (ws + wa)
                    }
                    _ => v,
                };
                fold_above_one(v)
            }
            Pattern::Spherical => 1.0 - p.length().min(1.0),
            Pattern::Spiral1(arms) => {
                let r = p.x.hypot(p.y);
                r + p.z + arms * spiral_angle(p) + self.own_turbulence(p)
            }
            Pattern::Spiral2(arms) => {
                // Measured: the triangle wave of spiral1's value plus the
                // triangle wave of the distance from the z axis, both
                // taken modulo 1 (not POV-Ray's 1.00001 fold).
                let r = p.x.hypot(p.y);
                let v = r + p.z + arms * spiral_angle(p) + self.own_turbulence(p);
                let tri = |v: f64| apply_wave(WaveType::Triangle, v - v.floor());
                tri(v) + tri(r)
            }
            Pattern::Square => {
                // Measured: cells with odd x read 3 or 2 (z even, odd),
                // cells with even x read 0 or 1.
                let q = (p + DVec3::splat(1e-10)).floor();
                let z_odd = q.z.rem_euclid(2.0);
                if q.x.rem_euclid(2.0) == 0.0 {
                    z_odd
                } else {
                    3.0 - z_odd
                }
            }
            Pattern::Triangular => triangular(p),
            Pattern::Wood => {
                let (x, y) = match &self.turbulence {
                    Some(t) => {
                        let d = dturbulence(p, t);
                        (
                            p.x + (TAU * (p.x + d.x) * t.amount.x).sin(),
                            p.y + (TAU * (p.y + d.y) * t.amount.y).sin(),
                        )
                    }
                    None => (p.x, p.y),
                };
                x.hypot(y)
            }
            Pattern::Wrinkles => {
                let mut v = stretched_noise(p, g);
                let (mut l, mut o) = (2.0, 0.5);
                for _ in 1..10 {
                    v += o * stretched_noise(p * l, g);
                    l *= 2.0;
                    o *= 0.5;
                }
                v / 2.0
            }
            Pattern::Julia {
                c,
                iterations,
                exponent,
                interior,
                exterior,
            } => Fractal {
                iterations: *iterations,
                interior: *interior,
                exterior: *exterior,
            }
            .power(p.x, p.y, c.0, c.1, *exponent),
            Pattern::Mandel {
                iterations,
                exponent,
                interior,
                exterior,
            } => Fractal {
                iterations: *iterations,
                interior: *interior,
                exterior: *exterior,
            }
            .power(p.x, p.y, p.x, p.y, *exponent),
            Pattern::Magnet {
                kind,
                iterations,
                julia,
                interior,
                exterior,
            } => {
                let f = Fractal {
                    iterations: *iterations,
                    interior: *interior,
                    exterior: *exterior,
                };
                match julia {
                    Some(c) => f.magnet(*kind, p.x, p.y, c.0, c.1, false),
                    None => f.magnet(*kind, 0.0, 0.0, p.x, p.y, true),
                }
            }
            // Measured: values above 1 wrap as gradient's do.
            Pattern::UserFunction(f) => fold_above_one(f.eval(&[p.x, p.y, p.z])),
            Pattern::PigmentPattern(_) if self.pigment.is_some() => {
                let c = self
                    .pigment
                    .as_ref()
                    .map_or(Color::BLACK, |pg| pg.color_at(p));
                // POV-Ray's grey value of a colour.
                0.297 * c.r + 0.589 * c.g + 0.114 * c.b
            }
            Pattern::DensityFile { interpolate, .. } => self
                .density
                .as_ref()
                .map_or(0.0, |g| g.sample(p, *interpolate)),
            // Block 0 outside the object, 1 inside.
            Pattern::Object(_) => match &self.object {
                Some(g) if g.inside(p) => 1.0,
                _ => 0.0,
            },
            Pattern::MaterialMap(im) => match (&self.image, map_point(p, im)) {
                (Some(image), Some((u, v))) => match image.index_at(u, v) {
                    Some(i) => i as f64,
                    None => {
                        let c = image.sample(u, v, Filter::Nearest, false);
                        (255.0 * (0.297 * c[0] + 0.589 * c[1] + 0.114 * c[2]) as f64).round()
                    }
                },
                _ => 0.0,
            },
            Pattern::Tiling(n) => super::tiling::tiling(*n, p),
            Pattern::Pavement { .. } => super::pavement::pavement(&self.pattern, p),
            Pattern::Average
            | Pattern::ImagePattern(_)
            | Pattern::PigmentPattern(_)
            | Pattern::Unsupported(_) => 0.0,
        }
    }

    fn own_turbulence(&self, p: DVec3) -> f64 {
        match &self.turbulence {
            Some(t) => t.amount.x * turbulence(p, t, self.generator),
            None => 0.0,
        }
    }

    /// The noise generator in force for this pattern.
    pub fn generator(&self) -> NoiseGenerator {
        self.generator
    }

    /// Frequency and phase as POV-Ray stores them.
    pub fn frequency_phase(&self) -> (f64, f64) {
        (self.frequency, self.phase)
    }

    /// Measured: with `number_of_waves N` POV-Ray's renders take the mean
    /// over the first N sources (and their frequencies) for ripples and
    /// waves. Only ten frequencies are known, so N is taken into 1..=10;
    /// 0 (a default [`super::TextureContext`], as pattern functions use:
    /// POV-Ray's functions ignore the setting, measured) keeps 10.
    pub fn set_number_of_waves(&mut self, n: u32) {
        self.waves = match n {
            0 => WAVE_SOURCES,
            n => (n as usize).min(WAVE_SOURCES),
        };
    }

    /// The ripple and wave sources this pattern sums, with their indices.
    pub(crate) fn wave_sources(&self) -> &'static [DVec3] {
        &wave_sources()[..self.waves]
    }
}

/// Checker's value at pattern-space point `p`.
#[inline]
fn checker_at(p: DVec3) -> f64 {
    // A tiny nudge keeps faces lying exactly on integer planes (a
    // checkered plane at y=0) on one consistent side.
    checker_parity(p + DVec3::splat(1e-10))
}

/// Checker's value at `q`: the parity (0 or 1) of the sum of its cell's
/// integer coordinates, `(⌊x⌋ + ⌊y⌋ + ⌊z⌋) mod 2`. Computed in integers
/// where the coordinates allow it (the float `floor` and `rem_euclid` are
/// library calls, a few percent of a checkered scene's time); the result is
/// the same as the float formula's, which far points and NaN still use.
#[inline]
fn checker_parity(q: DVec3) -> f64 {
    // Below 2^50 the float sum of three cells is exact, as is the integer.
    const EXACT: f64 = (1u64 << 50) as f64;
    if q.abs().max_element() < EXACT {
        let cell = |x: f64| {
            let t = x as i64;
            if (t as f64) > x {
                t - 1
            } else {
                t
            }
        };
        return ((cell(q.x) + cell(q.y) + cell(q.z)) & 1) as f64;
    }
    let c = q.floor();
    (c.x + c.y + c.z).rem_euclid(2.0)
}

/// POV-Ray 3.7 folds values into [0, 1] with a period of 1.00001 (so
/// `gradient x` reads 0.70009 at x = −9.3).
pub fn fold(v: f64) -> f64 {
    const PERIOD: f64 = 1.00001;
    // Most values already lie in one period, where `%` (a library call)
    // would return them unchanged.
    if (0.0..PERIOD).contains(&v) {
        return v;
    }
    // Within two periods of 0, `%` is one subtraction of the period, which
    // is exact there (Sterbenz: the operands are within a factor 2), so the
    // same bits as the library call.
    if v >= 0.0 {
        if v < 2.0 * PERIOD {
            v - PERIOD
        } else {
            v % PERIOD
        }
    } else if v > -PERIOD {
        1.0 + v
    } else if v > -2.0 * PERIOD {
        // `v % PERIOD` is `v + PERIOD` here, but −0 at v = −PERIOD.
        let r = v + PERIOD;
        if r < 0.0 {
            1.0 + r
        } else {
            -0.0
        }
    } else {
        let r = v % PERIOD;
        if r < 0.0 {
            1.0 + r
        } else {
            r
        }
    }
}

/// Gradient and onion wrap values above 1 themselves (x = 1 reads 1,
/// x = 2 reads 0).
fn fold_above_one(v: f64) -> f64 {
    if v > 1.0 {
        // Below 2, `%` is the exact subtraction of 1.
        if v < 2.0 {
            v - 1.0
        } else {
            v % 1.0
        }
    } else {
        v
    }
}

pub fn apply_wave(wave: WaveType, v: f64) -> f64 {
    match wave {
        WaveType::Ramp => v,
        WaveType::Triangle => {
            if v < 0.5 {
                2.0 * v
            } else {
                2.0 - 2.0 * v
            }
        }
        WaveType::Sine => 0.5 * (1.0 + (v * TAU).sin()),
        WaveType::Scallop => (v * PI).sin().abs(),
        WaveType::Cubic => v * v * (3.0 - 2.0 * v),
        WaveType::Poly(e) => v.max(0.0).powf(e),
    }
}

/// The angle around z, in [0, 1), that spiral patterns wind by.
fn spiral_angle(p: DVec3) -> f64 {
    if p.x.abs() < 1e-10 && p.y.abs() < 1e-10 {
        return 0.0;
    }
    let v = p.x.atan2(-p.y) / TAU;
    if v < 0.0 {
        v + 1.0
    } else {
        v
    }
}

pub(crate) const WAVE_SOURCES: usize = 10;

/// The ripple and wave centres: the normalised vector noise at (i, 0, 0).
pub(crate) fn wave_sources() -> &'static [DVec3; WAVE_SOURCES] {
    static SOURCES: OnceLock<[DVec3; WAVE_SOURCES]> = OnceLock::new();
    SOURCES.get_or_init(|| {
        std::array::from_fn(|i| dnoise(DVec3::new(i as f64, 0.0, 0.0)).normalize_or_zero())
    })
}

/// Per-source frequencies of `waves`, measured: POV-Ray's waves are
/// `0.5 + 0.2 · mean sin(2π·fᵢ·|p − sᵢ|)/fᵢ` over the ripple sources `sᵢ`,
/// and fitting that to 4000 values gave these `fᵢ` (residual below 10⁻¹⁰;
/// no rule that generates them was found, docs/noise.md).
const WAVE_FREQUENCIES: [f64; WAVE_SOURCES] = [
    0.919115878781,
    0.960041199987,
    0.433169652394,
    0.709301126133,
    0.689189428388,
    0.991444746239,
    0.782972808008,
    0.400667439802,
    0.229672231208,
    0.168513138218,
];

pub(crate) fn wave_frequency(i: usize) -> f64 {
    WAVE_FREQUENCIES[i]
}

/// Granite: `Σ_{i=0..5} |0.5 − G(4·2ⁱ·p)| / 2ⁱ` with `G` the stretched
/// noise (docs/noise.md); the six octaves are one batch of noise. Where
/// the CPU has AVX2 the whole sum is compiled for it (the octave loops
/// around the noise kernel too); AVX2 fuses no multiply-add, so both give
/// the same bits.
fn granite(p: DVec3, g: NoiseGenerator) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { granite_avx2(p, g) };
    }
    granite_at(p, g)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn granite_avx2(p: DVec3, g: NoiseGenerator) -> f64 {
    granite_at(p, g)
}

#[inline(always)]
fn granite_at(p: DVec3, g: NoiseGenerator) -> f64 {
    let n = stretched_noise_many(
        &std::array::from_fn::<_, 6, _>(|i| p * (4.0 * OCTAVE[i])),
        g,
    );
    let mut sum = 0.0;
    for (v, scale) in n.into_iter().zip(OCTAVE_WEIGHT) {
        sum += (0.5 - v).abs() * scale;
    }
    sum
}

/// Granite at four points (a normal's samples), the 24 noise values in
/// one batch; each value bit-identical to `granite`'s. With AVX2 where the
/// CPU has it, as `granite`.
fn granite4(p: &[DVec3; 4], g: NoiseGenerator) -> [f64; 4] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { granite4_avx2(p, g) };
    }
    granite4_at(p, g)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn granite4_avx2(p: &[DVec3; 4], g: NoiseGenerator) -> [f64; 4] {
    granite4_at(p, g)
}

#[inline(always)]
fn granite4_at(p: &[DVec3; 4], g: NoiseGenerator) -> [f64; 4] {
    // Filled octave by octave in place (an array built by `from_fn` was
    // copied once more before the call).
    let mut q = [DVec3::ZERO; 24];
    for (o, freq) in OCTAVE.into_iter().enumerate() {
        for j in 0..4 {
            q[4 * o + j] = p[j] * (4.0 * freq);
        }
    }
    let n = stretched_noise_many(&q, g);
    // Octave by octave, so that each point's sum is taken in `granite`'s
    // order and the four points' terms sit side by side.
    let mut sum = [0.0; 4];
    for (o, scale) in OCTAVE_WEIGHT.into_iter().enumerate() {
        for (j, s) in sum.iter_mut().enumerate() {
            *s += (0.5 - n[4 * o + j]).abs() * scale;
        }
    }
    sum
}

/// Granite's octave frequencies.
const OCTAVE: [f64; 6] = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0];

/// Their reciprocals, each term's weight: powers of two, so multiplying by
/// one gives the same bits as dividing by its frequency (both are the
/// exact quotient, rounded once), without six or 24 divisions per call.
const OCTAVE_WEIGHT: [f64; 6] = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];

/// Bricks in x (length), y (courses) and z; every other course is shifted
/// by half a brick in x and z. Mortar is 0, brick 1.
fn brick(p: DVec3, size: DVec3, mortar: f64) -> f64 {
    // Measured layout: courses of height size.y; even courses are shifted
    // half a brick along z, odd ones half a brick along x; the mortar is
    // the last `mortar` of each period on every axis.
    let odd_course = (p.y / size.y).floor().rem_euclid(2.0) == 1.0;
    let mut q = p;
    if odd_course {
        q.x += size.x * 0.5;
    } else {
        q.z += size.z * 0.5;
    }
    let in_mortar = |v: f64, s: f64| v.rem_euclid(s) >= s - mortar;
    if in_mortar(q.x, size.x) || in_mortar(q.y, size.y) || in_mortar(q.z, size.z) {
        0.0
    } else {
        1.0
    }
}

/// Hexagons of circumradius 1 in the x-z plane with corners on the x axis,
/// one centred at the origin (colour 0); the hexagon at (0, √3) has colour
/// 1 and the one at (1.5, √3/2) colour 2 (measured).
fn hexagon(p: DVec3) -> f64 {
    // On z = 0, where hexagons meet along edges for 1 < |x| < 2 (mod 3),
    // POV-Ray takes the hexagon on the +z side (measured: the row of
    // colours at z = 0 is the row at z = 1e-9, not the one at -1e-9);
    // the cube rounding below would split each such edge in two. z = 0 is
    // the only one of those edges a float can hit exactly (a box face in
    // the plane, as in tests/scenes/tex_maps.pov).
    let z = if p.z == 0.0 { 1e-9 } else { p.z };
    // Axial coordinates of a flat-topped hexagon grid, rounded to the
    // nearest centre in cube coordinates.
    let q = p.x * (2.0 / 3.0);
    let r = -p.x / 3.0 + z * (3f64.sqrt() / 3.0);
    let s = -q - r;
    let (mut rq, rs, mut rr) = (q.round(), s.round(), r.round());
    let (dq, ds, dr) = ((rq - q).abs(), (rs - s).abs(), (rr - r).abs());
    if dq > ds && dq > dr {
        rq = -rs - rr;
    } else if ds <= dr {
        rr = -rq - rs;
    }
    (2.0 * rq + rr).rem_euclid(3.0)
}

/// Equilateral triangles of side 1 in rows of height √3/2 along z
/// (measured): in even rows the up-pointing triangles stand on [k, k+1]
/// and read 0, 4, 2 for k mod 3 = 0, 1, 2, the down-pointing ones centred
/// on x = k read 1, 3, 5; odd rows are shifted half a triangle, with
/// up-pointing triangles centred on x = k reading 4, 2, 0 and down-pointing
/// ones on [k, k+1] reading 5, 1, 3.
fn triangular(p: DVec3) -> f64 {
    let zr = p.z / (3f64.sqrt() / 2.0);
    let row = zr.floor();
    let fz = zr - row;
    let odd = row.rem_euclid(2.0) == 1.0;
    let x = if odd { p.x + 0.5 } else { p.x };
    let k = x.floor();
    let fx = x - k;
    let up = (fx - 0.5).abs() < 0.5 * (1.0 - fz);
    let pick = |table: [f64; 3], v: f64| table[v.rem_euclid(3.0) as usize % 3];
    match (odd, up) {
        (false, true) => pick([0.0, 4.0, 2.0], k),
        (false, false) => pick([1.0, 3.0, 5.0], if fx < 0.5 { k } else { k + 1.0 }),
        (true, true) => pick([4.0, 2.0, 0.0], k),
        (true, false) => pick([5.0, 1.0, 3.0], if fx < 0.5 { k - 1.0 } else { k }),
    }
}

/// The quilted cushion, as measured: with `v` the point relative to its
/// unit cell's centre, the value is `|v|₁ · Q(|v|) / (1.5·√3)` (see
/// `quilt_cubic`).
fn quilted(p: DVec3, c0: f64, c1: f64) -> f64 {
    let v = p - p.floor() - DVec3::splat(0.5);
    (v.x.abs() + v.y.abs() + v.z.abs()) * quilt_cubic(v.length(), c0, c1) / (1.5 * 3f64.sqrt())
}

/// `Q(t) = t³ + 3t(1−t)²·c0 + 3t²(1−t)·c1`, the cubic through 0 and 1
/// whose end slopes quilted's controls set (POV-Ray keeps them in single
/// precision).
pub(crate) fn quilt_cubic(t: f64, c0: f64, c1: f64) -> f64 {
    let (c0, c1) = (c0 as f32 as f64, c1 as f32 as f64);
    let it = 1.0 - t;
    t * t * t + 3.0 * t * it * it * c0 + 3.0 * t * t * it * c1
}

/// The escape-time fractals (julia, mandel, magnet) with POV-Ray's
/// interior and exterior colourings (measured, docs/noise.md).
struct Fractal {
    iterations: u32,
    interior: (u32, f64),
    exterior: (u32, f64),
}

impl Fractal {
    /// `z → z^exponent + c` from `z = z0`, escaping at `|z|² > 4`.
    /// Mandel starts at `z0 = c`; the exponent is an integer power.
    fn power(&self, zx: f64, zy: f64, cx: f64, cy: f64, exponent: f64) -> f64 {
        let e = (exponent as i32).clamp(2, 33);
        let (mut x, mut y) = (zx, zy);
        let mut min_r2 = x * x + y * y;
        for i in 0..self.iterations {
            let (mut px, mut py) = (x, y);
            for _ in 1..e {
                (px, py) = (px * x - py * y, px * y + py * x);
            }
            x = px + cx;
            y = py + cy;
            let r2 = x * x + y * y;
            min_r2 = min_r2.min(r2);
            if r2 > 4.0 {
                return self.exterior_value(i, x, y);
            }
        }
        self.interior_value(x, y, min_r2)
    }

    /// Magnet type 1: `z → ((z² + c − 1) / (2z + c − 2))²`; type 2:
    /// `z → ((z³ + 3(c−1)z + (c−1)(c−2)) / (3z² + 3(c−2)z + (c−1)(c−2) + 1))²`.
    /// A point is outside once `|z|² > 10⁴` or `|z − 1|² < 10⁻⁴` (the
    /// attracting fixed point 1), as measured. The mandel form (`z0 = 0`)
    /// leaves its start out of interior 1's smallest |z| (measured: its
    /// interior does not read 0); the julia form counts `z0`.
    fn magnet(&self, kind: u32, zx: f64, zy: f64, cx: f64, cy: f64, mandel_form: bool) -> f64 {
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let div = |a: (f64, f64), b: (f64, f64)| {
            let d = b.0 * b.0 + b.1 * b.1;
            ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
        };
        let c = (cx, cy);
        let c1 = (cx - 1.0, cy);
        let c2 = (cx - 2.0, cy);
        let mut z = (zx, zy);
        let mut min_r2 = if mandel_form {
            f64::INFINITY
        } else {
            z.0 * z.0 + z.1 * z.1
        };
        for i in 0..self.iterations {
            let q = if kind == 2 {
                let z2 = mul(z, z);
                let z3 = mul(z2, z);
                let c12 = mul(c1, c2);
                let a = mul((3.0, 0.0), mul(c1, z));
                let num = (z3.0 + a.0 + c12.0, z3.1 + a.1 + c12.1);
                let b = mul((3.0, 0.0), mul(c2, z));
                let den = (3.0 * z2.0 + b.0 + c12.0 + 1.0, 3.0 * z2.1 + b.1 + c12.1);
                div(num, den)
            } else {
                let z2 = mul(z, z);
                let num = (z2.0 + c.0 - 1.0, z2.1 + c.1);
                let den = (2.0 * z.0 + c.0 - 2.0, 2.0 * z.1 + c.1);
                div(num, den)
            };
            z = mul(q, q);
            let r2 = z.0 * z.0 + z.1 * z.1;
            min_r2 = min_r2.min(r2);
            let d1 = (z.0 - 1.0) * (z.0 - 1.0) + z.1 * z.1;
            if r2 > 1e4 || d1 < 1e-4 {
                return self.exterior_value(i, z.0, z.1);
            }
        }
        self.interior_value(z.0, z.1, min_r2)
    }

    /// Exterior type 1 is the escape iteration over the iteration count
    /// (not scaled by the factor); 0 is the factor itself.
    fn exterior_value(&self, i: u32, x: f64, y: f64) -> f64 {
        let (kind, factor) = self.exterior;
        match kind {
            1 => i as f64 / self.iterations as f64,
            6 => factor * x.hypot(y),
            _ => orbit_value(kind, factor, x, y),
        }
    }

    /// Interior type 1 is the smallest |z| of the orbit; type 6 reads
    /// `x² + factor·y²` of the last point (measured: POV-Ray scales only
    /// the imaginary term, and exterior 6 reads `factor·|z|`).
    fn interior_value(&self, x: f64, y: f64, min_r2: f64) -> f64 {
        let (kind, factor) = self.interior;
        match kind {
            1 => factor * min_r2.sqrt(),
            6 => x * x + factor * y * y,
            _ => orbit_value(kind, factor, x, y),
        }
    }
}

/// The colourings shared by the interior and the exterior.
fn orbit_value(kind: u32, factor: f64, x: f64, y: f64) -> f64 {
    match kind {
        2 => factor * x,
        3 => factor * y,
        4 => factor * x * x,
        5 => factor * y * y,
        _ => factor,
    }
}

#[cfg(test)]
mod fold_tests {
    use super::{fold, fold_above_one};

    /// The subtraction shortcuts give the bits of the `%` definitions,
    /// including at the period boundaries and their neighbours.
    #[test]
    fn shortcuts_match_the_remainder() {
        const P: f64 = 1.00001;
        // Measured: a negative remainder gets 1 added; an exact negative
        // multiple of the period has the remainder −0 and reads 0.
        let by_rem = |v: f64| {
            let r = v % P;
            if r < 0.0 {
                1.0 + r
            } else {
                r
            }
        };
        let above_one_by_rem = |v: f64| if v > 1.0 { v % 1.0 } else { v };
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            2.0,
            3.0,
            P,
            2.0 * P,
            3.0 * P,
            7.0 * P,
            f64::INFINITY,
        ];
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..20000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push((x >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0);
        }
        for v in values.clone() {
            values.extend([v.next_up(), v.next_down()]);
        }
        for v in values.iter().flat_map(|&v| [v, -v]) {
            assert_eq!(fold(v).to_bits(), by_rem(v).to_bits(), "fold({v:e})");
            assert_eq!(
                fold_above_one(v).to_bits(),
                above_one_by_rem(v).to_bits(),
                "fold_above_one({v:e})"
            );
        }
        assert!(fold(f64::NAN).is_nan());
    }
}
