//! Normal perturbation: `normal { }` as a height field or POV-Ray's
//! dedicated bump functions.
//!
//! ```pov
//! normal { bumps 0.4 scale 0.2 }              // also dents, wrinkles, ripples, waves, quilted
//! normal { granite 0.5 accuracy 0.02 }        // any pattern, sampled around the point
//! normal { gradient x slope_map { [0 <0,1>] [0.5 <1,0>] [1 <0,-1>] } }
//! normal { gradient x normal_map { [0 bumps 1] [1 dents 1] } }
//! normal { bump_map { png "b.png" bump_size 2 } }
//! ```

use super::bump_map::PreparedBumpMap;
use super::noise::{dnoise, noise};
use super::pattern::PreparedPattern;
use super::{entries_moved, moved_by, TextureContext};
use glam::{DAffine3, DVec3};
use scene::{Normal, NormalKind, Pattern};
use std::f64::consts::TAU;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub enum PreparedNormal {
    Pattern {
        pattern: PreparedPattern,
        slope_map: Vec<(f64, (f64, f64))>,
        bump_size: f64,
        accuracy: f64,
    },
    Mapped {
        pattern: PreparedPattern,
        /// Shared by every use of the scene map it was prepared from
        /// (`MapMemo`).
        map: Arc<[(f64, PreparedNormal)]>,
    },
    BumpMap(Box<PreparedBumpMap>),
    /// A bump map whose image could not be loaded: no perturbation.
    Unperturbed,
}

impl PreparedNormal {
    pub fn new(n: &Normal, ctx: &TextureContext) -> Self {
        Self::moved(n, None, ctx)
    }

    /// `n` moved by `moved` (a map's transform not yet applied to its
    /// entries, `scene::SharedMap`), as `Normal::transform` would move it.
    pub(crate) fn moved(n: &Normal, moved: Option<&DAffine3>, ctx: &TextureContext) -> Self {
        // A uv-mapped normal lives in the surface's uv space.
        let moved = moved.filter(|_| !n.uv_mapping);
        match &n.kind {
            NormalKind::Pattern { pattern, slope_map } => PreparedNormal::Pattern {
                pattern: PreparedPattern::with_context_moved(pattern, moved, ctx),
                slope_map: slope_map.clone(),
                bump_size: n.bump_size,
                accuracy: if n.accuracy > 0.0 { n.accuracy } else { 0.02 },
            },
            NormalKind::NormalMapped { pattern, map } => {
                let inner = entries_moved(map.moved(), moved);
                let inner = inner.as_ref();
                PreparedNormal::Mapped {
                    pattern: PreparedPattern::with_context_moved(pattern, moved, ctx),
                    map: ctx.normal_maps.get_or_make(map, inner, || {
                        map.entries()
                            .iter()
                            .map(|(v, m)| (*v, PreparedNormal::moved(m, inner, ctx)))
                            .collect()
                    }),
                }
            }
            NormalKind::BumpMap { image, use_index } => match ctx.raw_image(image) {
                Some(img) => PreparedNormal::BumpMap(Box::new(PreparedBumpMap::new(
                    &img,
                    image,
                    n.bump_size,
                    *use_index,
                    moved_by(&n.transform.world_from_local, moved),
                ))),
                None => PreparedNormal::Unperturbed,
            },
        }
    }

    /// The perturbed unit normal at world point `p` for unit normal `n`.
    pub fn perturb(&self, p: DVec3, n: DVec3) -> DVec3 {
        match self {
            PreparedNormal::Pattern {
                pattern,
                slope_map,
                bump_size,
                accuracy,
            } => {
                // POV-Ray perturbs in pattern space: the normal is taken
                // there and made unit, so scaling a normal pattern does not
                // change how steep its bumps look (measured).
                let n_pattern = (pattern.pattern_normal_from_world * n)
                    .try_normalize()
                    .unwrap_or(n);
                let q = pattern.local_point(p);
                let bent =
                    n_pattern + pattern_offset(pattern, slope_map, q, n, *accuracy) * *bump_size;
                (pattern.world_gradient_from_pattern * bent)
                    .try_normalize()
                    .unwrap_or(n)
            }
            PreparedNormal::BumpMap(b) => b.perturb(p, n),
            PreparedNormal::Mapped { .. } => (n + self.offset(p, n)).try_normalize().unwrap_or(n),
            PreparedNormal::Unperturbed => n,
        }
    }

    /// The vector added to the world normal (before renormalising).
    fn offset(&self, p: DVec3, n: DVec3) -> DVec3 {
        match self {
            PreparedNormal::Pattern { .. } | PreparedNormal::BumpMap(_) => self.perturb(p, n) - n,
            PreparedNormal::Mapped { pattern, map } => {
                if matches!(pattern.pattern, Pattern::Average) {
                    // `average`: the entries' normals weighted by their map
                    // values.
                    let total: f64 = map.iter().map(|(w, _)| *w).sum();
                    if total == 0.0 {
                        return DVec3::ZERO;
                    }
                    return map.iter().fold(DVec3::ZERO, |acc, (w, m)| {
                        acc + m.offset(p, n) * (*w / total)
                    });
                }
                let v = pattern.value(p, n);
                if pattern.block {
                    let i = (v.max(0.0) as usize).min(map.len().saturating_sub(1));
                    return map.get(i).map_or(DVec3::ZERO, |(_, m)| m.offset(p, n));
                }
                match super::map_bracket(map, v) {
                    (Some(a), Some(b), k) => {
                        map[a].1.offset(p, n) * (1.0 - k) + map[b].1.offset(p, n) * k
                    }
                    (Some(a), None, _) => map[a].1.offset(p, n),
                    _ => DVec3::ZERO,
                }
            }
            PreparedNormal::Unperturbed => DVec3::ZERO,
        }
    }
}

/// The pattern-space vector a normal pattern adds to the unit pattern-space
/// normal at pattern point `q`, per unit of `bump_size`. Bumps, dents,
/// wrinkles, quilted, ripples and waves have their own vector functions; any other
/// pattern is sampled at the corners of a tetrahedron `accuracy` away and
/// its height gradient taken (POV-Ray scales that gradient by 0.1,
/// measured with `gradient x`).
fn pattern_offset(
    pattern: &PreparedPattern,
    slope_map: &[(f64, (f64, f64))],
    q: DVec3,
    n: DVec3,
    accuracy: f64,
) -> DVec3 {
    // The dedicated vector functions read the point moved by the classic
    // `turbulence`, as the sampled patterns do at each of their samples
    // (measured: bumps, dents, wrinkles, quilted, ripples, waves).
    let sampled = !matches!(
        pattern.pattern,
        Pattern::Bumps
            | Pattern::Dents
            | Pattern::Wrinkles
            | Pattern::Quilted { .. }
            | Pattern::Ripples
            | Pattern::Waves
    );
    let q = if sampled { q } else { pattern.displaced(q) };
    match &pattern.pattern {
        Pattern::Bumps => dnoise(q),
        Pattern::Dents => dnoise(q) * noise(q, pattern.generator()).powi(3),
        Pattern::Wrinkles => {
            // Ten octaves of the vector noise, each component taken as its
            // magnitude (measured: POV-Ray's wrinkles only tilt towards +x,
            // +y, +z in pattern space).
            let mut v = DVec3::ZERO;
            let (mut l, mut o) = (1.0, 1.0);
            for _ in 0..10 {
                v += o * dnoise(q * l).abs();
                l *= 2.0;
                o *= 0.5;
            }
            v
        }
        Pattern::Quilted { c0, c1 } => {
            // Measured: the normal leans away from the cell's centre by
            // `2/√3 · Q(|v|) · v`, `v` the point relative to the centre and
            // `Q` the pattern's control cubic. POV-Ray's cell of a negative
            // coordinate is the one below its truncation, so an exact
            // negative integer lies at the top of the cell below (v = +½),
            // where any other integer lies at the bottom (v = −½).
            let cell = |x: f64| if x < 0.0 { x.trunc() - 1.0 } else { x.trunc() };
            let v = q - DVec3::new(cell(q.x), cell(q.y), cell(q.z)) - DVec3::splat(0.5);
            v * (super::pattern::quilt_cubic(v.length(), *c0, *c1) * 2.0 / 3f64.sqrt())
        }
        Pattern::Ripples | Pattern::Waves => {
            // Each source tilts the normal along its unit direction by the
            // sine of its wave (measured for ripples; frequency and phase
            // act once here).
            let (freq, phase) = pattern.frequency_phase();
            let waves = matches!(pattern.pattern, Pattern::Waves);
            let mut v = DVec3::ZERO;
            let sources = pattern.wave_sources();
            for (i, s) in sources.iter().enumerate() {
                let d = q - *s;
                let len = d.length();
                if len == 0.0 {
                    continue;
                }
                let f = if waves {
                    super::pattern::wave_frequency(i)
                } else {
                    1.0
                };
                let k = (TAU * (len * freq * f + phase)).sin() / len;
                v += d * (if waves { k / f } else { k });
            }
            v / sources.len() as f64
        }
        _ => {
            // POV-Ray samples the height at the corners of a regular
            // tetrahedron of circumradius `accuracy` and adds
            // `−0.1 · Σ height(q + accuracy·d̂ᵢ)·d̂ᵢ / accuracy` (for a smooth
            // height 4/3 of its gradient).
            let values = pattern.values_at_local4(SAMPLES.map(|d| q + d * accuracy), n);
            let mut sum = DVec3::ZERO;
            for (d, v) in SAMPLES.into_iter().zip(values) {
                sum += d * slope_height(slope_map, v);
            }
            sum * (-0.1 / accuracy)
        }
    }
}

/// The unit directions in which POV-Ray samples a pattern around the
/// point for its normal: a regular tetrahedron with a corner on +y and one
/// in the x-y plane towards +x (measured: a `gradient` step in x, y or z
/// perturbs the normal over exactly the ranges these offsets reach, and
/// the perturbation in each range is the one this sum gives, to 10⁻³).
const SAMPLES: [DVec3; 4] = [
    DVec3::new(0.0, 1.0, 0.0),
    DVec3::new(0.942_809_041_582_063_4, -1.0 / 3.0, 0.0),
    DVec3::new(-0.471_404_520_791_031_7, -1.0 / 3.0, 0.816_496_580_927_726),
    DVec3::new(-0.471_404_520_791_031_7, -1.0 / 3.0, -0.816_496_580_927_726),
];

/// The height a `slope_map` gives a pattern value: cubic Hermite pieces
/// through the entries' (height, slope); without a map, the value itself.
/// POV-Ray reads each slope relative to its segment: the tangent is the
/// slope per unit of the segment's own parameter `t` in [0, 1], not per
/// unit of pattern value (measured: `[0 <0,1>] [0.2 <1,2>] [1 <0,-1>]`
/// under `gradient x` gives dh/dt = 1 and 2 at the ends of the short
/// segment, 2 and −1 at the ends of the long one).
fn slope_height(map: &[(f64, (f64, f64))], v: f64) -> f64 {
    match super::map_bracket(map, v) {
        (Some(a), Some(b), t) => {
            let (_, (ha, sa)) = map[a];
            let (_, (hb, sb)) = map[b];
            let (t2, t3) = (t * t, t * t * t);
            (2.0 * t3 - 3.0 * t2 + 1.0) * ha
                + (t3 - 2.0 * t2 + t) * sa
                + (-2.0 * t3 + 3.0 * t2) * hb
                + (t3 - t2) * sb
        }
        (Some(a), None, _) => map[a].1 .0,
        _ => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_map_interpolates_heights() {
        let map = vec![(0.0, (0.0, 1.0)), (1.0, (1.0, 1.0))];
        assert!((slope_height(&map, 0.5) - 0.5).abs() < 1e-12);
    }
}
