//! Radiosity: diffuse inter-reflection through an irradiance cache
//! (docs/radiosity.md).
//!
//! ```pov
//! global_settings { radiosity { count 35 error_bound 1.8 recursion_limit 2
//!   pretrace_start 0.08 pretrace_end 0.04 low_error_factor 0.5
//!   minimum_reuse 0.015 maximum_reuse 0.2 nearest_count 5
//!   gray_threshold 0 brightness 1 max_sample -1 media off normal off } }
//! ```
//!
//! With radiosity the ambient term of a finish is replaced by
//! `diffuse·C·E·brightness`, `E` the cosine-weighted mean of the radiance
//! arriving at the point (measured against POV-Ray: a white floor under a
//! background of 0.5 renders at 0.5). `E` is gathered by `count` rays in a
//! fixed set of cosine-weighted directions turned into the surface's frame,
//! and kept with the harmonic mean distance `R` of what the rays hit
//! (clamped to `minimum_reuse`..`maximum_reuse` times the distance from
//! the viewer). A sample at `pᵢ` with normal `nᵢ` is reused at `p`, `n`
//! while Ward's error `|p − pᵢ|/Rᵢ + √(1 − n·nᵢ)` stays below the error
//! bound; the reused value is the mean weighted by the inverse error.
//!
//! Determinism: the cache is built before the render by pretrace passes
//! over fixed pixel grids (block sizes from `pretrace_start` down to
//! `pretrace_end`); each pass reads only the samples of the passes before
//! it, its new samples are gathered in parallel and added in pixel order,
//! and the error bound is lowered by `low_error_factor` while passes run.
//! The final render reads the frozen cache; where no sample is valid the
//! irradiance is gathered on the spot and kept only for the rest of the
//! same pixel (its other camera rays and bounces), so no result depends on
//! which thread rendered what first.

use glam::DVec3;
use std::collections::HashMap;

/// One cached irradiance value.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sample {
    pub point: DVec3,
    pub normal: DVec3,
    pub irradiance: DVec3,
    /// Harmonic mean distance to the surfaces the gather rays hit, clamped.
    pub radius: f64,
}

/// The frozen cache: samples and a uniform grid over their reach.
#[derive(Default)]
pub(crate) struct Cache {
    samples: Vec<Sample>,
    cell: f64,
    grid: HashMap<(i64, i64, i64), Vec<u32>>,
    /// Samples reaching over too many cells to list in each.
    large: Vec<u32>,
}

/// Cells a sample may be listed in before it goes to `large`.
const MAX_CELLS: i64 = 512;

impl Cache {
    /// A cache over `samples`, each reaching `reach·radius`.
    pub fn new(samples: Vec<Sample>, reach: f64) -> Cache {
        if samples.is_empty() {
            return Cache::default();
        }
        let mut radii: Vec<f64> = samples.iter().map(|s| s.radius * reach).collect();
        radii.sort_by(f64::total_cmp);
        let cell = radii[radii.len() / 2].max(1e-9) * 2.0;
        let mut grid: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
        let mut large = Vec::new();
        let key = |v: f64| (v / cell).floor() as i64;
        for (i, s) in samples.iter().enumerate() {
            let r = s.radius * reach;
            let lo = s.point - DVec3::splat(r);
            let hi = s.point + DVec3::splat(r);
            let (x0, y0, z0) = (key(lo.x), key(lo.y), key(lo.z));
            let (x1, y1, z1) = (key(hi.x), key(hi.y), key(hi.z));
            if (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > MAX_CELLS {
                large.push(i as u32);
                continue;
            }
            for x in x0..=x1 {
                for y in y0..=y1 {
                    for z in z0..=z1 {
                        grid.entry((x, y, z)).or_default().push(i as u32);
                    }
                }
            }
        }
        Cache {
            samples,
            cell,
            grid,
            large,
        }
    }

    /// The irradiance at `p` (unit normal `n`) interpolated from the
    /// samples whose error there is below `error_bound`; `None` when none
    /// is.
    pub fn lookup(&self, p: DVec3, n: DVec3, error_bound: f64) -> Option<DVec3> {
        if self.samples.is_empty() {
            return None;
        }
        let key = (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
            (p.z / self.cell).floor() as i64,
        );
        let cell = self.grid.get(&key).map_or(&[][..], |v| &v[..]);
        let mut acc = (DVec3::ZERO, 0.0);
        for &i in cell.iter().chain(&self.large) {
            blend(&self.samples[i as usize], p, n, error_bound, &mut acc);
        }
        (acc.1 > 0.0).then(|| acc.0 / acc.1)
    }
}

/// The same lookup over a short list (the samples one pixel gathered).
pub(crate) fn lookup_in(samples: &[Sample], p: DVec3, n: DVec3, error_bound: f64) -> Option<DVec3> {
    let mut acc = (DVec3::ZERO, 0.0);
    for s in samples {
        blend(s, p, n, error_bound, &mut acc);
    }
    (acc.1 > 0.0).then(|| acc.0 / acc.1)
}

/// Adds sample `s` to the weighted sum `acc` if its error at `p`, `n` is
/// below `error_bound`.
fn blend(s: &Sample, p: DVec3, n: DVec3, error_bound: f64, acc: &mut (DVec3, f64)) {
    let d = p - s.point;
    let dist = d.length();
    if dist >= error_bound * s.radius {
        return;
    }
    // A sample in front of the point sees what the point does not.
    if d.dot(n + s.normal) < -0.1 * s.radius {
        return;
    }
    let err = dist / s.radius + (1.0 - n.dot(s.normal)).max(0.0).sqrt();
    if err >= error_bound {
        return;
    }
    let w = 1.0 / err.max(1e-4) - 1.0 / error_bound;
    acc.0 += s.irradiance * w;
    acc.1 += w;
}

/// `count` cosine-weighted directions about +z, spread by a golden-ratio
/// sequence (the same set for every sample, as in POV-Ray).
pub(crate) fn directions(count: u32) -> Vec<DVec3> {
    let n = count.max(1);
    const GOLDEN: f64 = 0.618_033_988_749_894_9;
    (0..n)
        .map(|i| {
            let u = (i as f64 + 0.5) / n as f64;
            let phi = std::f64::consts::TAU * (i as f64 * GOLDEN).fract();
            let r = u.sqrt();
            DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u).max(0.0).sqrt())
        })
        .collect()
}

/// `gray_threshold`: pulls a colour towards its grey by the amount.
pub(crate) fn gray(c: DVec3, amount: f64) -> DVec3 {
    if amount <= 0.0 {
        return c;
    }
    let g = (c.x + c.y + c.z) / 3.0;
    c.lerp(DVec3::splat(g), amount)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_are_cosine_weighted() {
        let d = directions(4000);
        // E[cos] = 2/3 for a cosine-weighted hemisphere.
        let mean = d.iter().map(|v| v.z).sum::<f64>() / d.len() as f64;
        assert!((mean - 2.0 / 3.0).abs() < 1e-3);
        assert!(d
            .iter()
            .all(|v| (v.length() - 1.0).abs() < 1e-9 && v.z > 0.0));
    }

    #[test]
    fn lookup_reuses_near_samples_only() {
        let s = Sample {
            point: DVec3::ZERO,
            normal: DVec3::Y,
            irradiance: DVec3::ONE,
            radius: 1.0,
        };
        let c = Cache::new(vec![s], 1.0);
        assert!(c.lookup(DVec3::new(0.2, 0.0, 0.0), DVec3::Y, 0.5).is_some());
        assert!(c.lookup(DVec3::new(0.6, 0.0, 0.0), DVec3::Y, 0.5).is_none());
        assert!(c.lookup(DVec3::ZERO, DVec3::X, 0.5).is_none());
    }
}
