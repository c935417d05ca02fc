//! Pattern values compared with POV-Ray 3.7's own.
//!
//! The files in `testdata/` were measured by rendering the `.pov` beside
//! them with POV-Ray 3.7.0.10 (`povray +Ipats.pov -F -D +W1 +H1`; for
//! noise.pov also `Declare=NG=1` and `=2`): each scene declares
//! `function { pattern { ... } }` for the patterns in the `.list` file and
//! writes, for random points, `x y z` and each pattern's value with 14
//! decimals.

use super::noise::NoiseGenerator;
use super::pattern::PreparedPattern;
use glam::DVec3;
use scene::{Pattern, PatternSpec, WaveType};
use std::f64::consts::TAU;

fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

fn spec(p: Pattern) -> PatternSpec {
    PatternSpec::new(p)
}

fn turb(mut s: PatternSpec, t: f64) -> PatternSpec {
    s.turbulence = Some(DVec3::splat(t));
    s
}

/// The pattern a name of the `.list` files stands for, where strahl is
/// expected to match POV-Ray.
fn named(name: &str) -> Option<PatternSpec> {
    let s = match name {
        "granite" => spec(Pattern::Granite),
        "marble" => spec(Pattern::Marble),
        "marble turbulence 0.5" => turb(spec(Pattern::Marble), 0.5),
        "wood" => spec(Pattern::Wood),
        "wood turbulence 0.3" => turb(spec(Pattern::Wood), 0.3),
        "wood turbulence 0.3 octaves 2" => {
            let mut s = turb(spec(Pattern::Wood), 0.3);
            s.octaves = 2;
            s
        }
        "agate" => spec(Pattern::Agate { turb: 1.0 }),
        "agate agate_turb 0.5 turbulence 0.3 octaves 3" => {
            let mut s = turb(spec(Pattern::Agate { turb: 0.5 }), 0.3);
            s.octaves = 3;
            s
        }
        "marble turbulence <0.5,0.2,0.1> octaves 3 omega 0.6 lambda 2.5" => {
            let mut s = spec(Pattern::Marble);
            s.turbulence = Some(DVec3::new(0.5, 0.2, 0.1));
            s.octaves = 3;
            s.omega = 0.6;
            s.lambda = 2.5;
            s
        }
        "spotted" => spec(Pattern::Spotted),
        "bumps" => spec(Pattern::Bumps),
        "dents" => spec(Pattern::Dents),
        "wrinkles" => spec(Pattern::Wrinkles),
        "wrinkles turbulence 0.2" => turb(spec(Pattern::Wrinkles), 0.2),
        "granite turbulence 0.2" => turb(spec(Pattern::Granite), 0.2),
        "leopard" => spec(Pattern::Leopard),
        "leopard turbulence 0.3" => turb(spec(Pattern::Leopard), 0.3),
        "ripples" => spec(Pattern::Ripples),
        "onion" => spec(Pattern::Onion),
        "spiral1 3" => spec(Pattern::Spiral1(3.0)),
        "spiral2 3" => spec(Pattern::Spiral2(3.0)),
        "radial" => spec(Pattern::Radial),
        "bozo scale 0.5" => {
            let mut s = spec(Pattern::Bozo);
            s.transform = scene::Transform::new(glam::DAffine3::from_scale(DVec3::splat(0.5)));
            s
        }
        "bozo" => spec(Pattern::Bozo),
        "bozo turbulence 0.5" => turb(spec(Pattern::Bozo), 0.5),
        "bozo turbulence 0.7 octaves 3 omega 0.6 lambda 2.5" => {
            let mut s = turb(spec(Pattern::Bozo), 0.7);
            s.octaves = 3;
            s.omega = 0.6;
            s.lambda = 2.5;
            s
        }
        "spherical" => spec(Pattern::Spherical),
        "cylindrical" => spec(Pattern::Cylindrical),
        "boxed" => spec(Pattern::Boxed),
        "planar" => spec(Pattern::Planar),
        "checker" => spec(Pattern::Checker),
        "quilted" => spec(Pattern::Quilted { c0: 1.0, c1: 1.0 }),
        "quilted control0 0.2 control1 0.9" => spec(Pattern::Quilted { c0: 0.2, c1: 0.9 }),
        "gradient <1,2,0>" => spec(Pattern::Gradient(DVec3::new(1.0, 2.0, 0.0))),
        "granite noise_generator 1" => {
            let mut s = spec(Pattern::Granite);
            s.noise_generator = Some(1);
            s
        }
        "bozo noise_generator 3" => {
            let mut s = spec(Pattern::Bozo);
            s.noise_generator = Some(3);
            s
        }
        _ => {
            let (wave, rest) = name.strip_prefix("gradient x ")?.split_once('_')?;
            let mut s = spec(Pattern::Gradient(DVec3::X));
            s.wave = match wave {
                "sine" => WaveType::Sine,
                "scallop" => WaveType::Scallop,
                "cubic" => WaveType::Cubic,
                "triangle" => WaveType::Triangle,
                "poly" => WaveType::Poly(2.0),
                _ => return None,
            };
            if rest.contains("frequency 2 phase 0.3") {
                s.frequency = 2.0;
                s.phase = 0.3;
            }
            s
        }
    };
    Some(s)
}

/// Checks every pattern of a measured file that strahl should reproduce;
/// returns how many were checked.
fn check_file(list: &str, data: &str, tolerance: f64) -> usize {
    check_file_with(list, data, tolerance, NoiseGenerator::RangeCorrected)
}

/// `check_file` with the given noise generator in global_settings.
fn check_file_with(list: &str, data: &str, tolerance: f64, generator: NoiseGenerator) -> usize {
    let names: Vec<&str> = list.lines().collect();
    let data = rows(data);
    let mut checked = 0;
    for (k, name) in names.iter().enumerate() {
        let Some(s) = named(name) else { continue };
        let pat = PreparedPattern::new(&s, generator);
        let mut worst: f64 = 0.0;
        for r in &data {
            let p = DVec3::new(r[0], r[1], r[2]);
            worst = worst.max((pat.value(p, DVec3::Y) - r[3 + k]).abs());
        }
        assert!(
            worst < tolerance,
            "{name}: differs from POV-Ray by up to {worst}"
        );
        checked += 1;
    }
    checked
}

#[test]
fn noise_patterns_match_povray() {
    let n = check_file(
        include_str!("testdata/pats.list"),
        include_str!("testdata/pats.txt"),
        1e-9,
    );
    assert!(n >= 25, "only {n} patterns checked");
}

#[test]
fn shape_patterns_and_waves_match_povray() {
    let n = check_file(
        include_str!("testdata/pats2.list"),
        include_str!("testdata/pats2.txt"),
        1e-9,
    );
    assert!(n >= 14, "only {n} patterns checked");
}

/// Columns of `testdata/noise*.txt`: point, bozo, bozo with `turbulence
/// 0.5`, bozo with `turbulence 0.7 octaves 3 omega 0.6 lambda 2.5`.
#[test]
fn noise_and_turbulence_match_povray_for_generators_1_and_2() {
    for (g, data) in [
        (1, include_str!("testdata/noise1.txt")),
        (2, include_str!("testdata/noise2.txt")),
    ] {
        let generator = NoiseGenerator::from_number(g);
        let plain = PreparedPattern::new(&spec(Pattern::Bozo), generator);
        let t1 = PreparedPattern::new(&turb(spec(Pattern::Bozo), 0.5), generator);
        let mut s3 = turb(spec(Pattern::Bozo), 0.7);
        s3.octaves = 3;
        s3.omega = 0.6;
        s3.lambda = 2.5;
        let t3 = PreparedPattern::new(&s3, generator);
        for r in rows(data) {
            let p = DVec3::new(r[0], r[1], r[2]);
            assert!(
                (plain.value(p, DVec3::Y) - r[3]).abs() < 1e-10,
                "noise {g} at {p}"
            );
            assert!(
                (t1.value(p, DVec3::Y) - r[4]).abs() < 1e-10,
                "turbulence {g} at {p}"
            );
            assert!(
                (t3.value(p, DVec3::Y) - r[5]).abs() < 1e-7,
                "turbulence octaves 3, {g} at {p}"
            );
        }
    }
}

/// `noise_generator 3` (docs/noise.md, "Generator 3"): the noise patterns
/// and turbulence of `testdata/noise3.list` near the origin, and bozo at
/// up to 3·10⁷ from it (`noise3far.txt`: beyond −10⁷ the lattice shift no
/// longer makes coordinates positive).
#[test]
fn noise_generator_3_matches_povray() {
    let n = check_file_with(
        include_str!("testdata/noise3.list"),
        include_str!("testdata/noise3.txt"),
        1e-10,
        NoiseGenerator::Perlin,
    );
    assert_eq!(n, 16, "every pattern of noise3.list is checked");
    let bozo = PreparedPattern::new(&spec(Pattern::Bozo), NoiseGenerator::Perlin);
    let far = rows(include_str!("testdata/noise3far.txt"));
    assert_eq!(far.len(), 300);
    for r in far {
        let p = DVec3::new(r[0], r[1], r[2]);
        let v = bozo.value(p, DVec3::Y);
        assert!(
            (v - r[3]).abs() < 1e-12,
            "noise 3 at {p}: {v}, POV-Ray {}",
            r[3]
        );
    }
}

#[test]
fn gradient_folds_like_povray() {
    let g = PreparedPattern::new(
        &spec(Pattern::Gradient(DVec3::X)),
        NoiseGenerator::RangeCorrected,
    );
    // Measured: gradient x at x = -9.3, -2, 1, 2.
    for (x, want) in [(-9.3, 0.70009), (-2.0, 0.00001), (1.0, 1.0), (2.0, 0.0)] {
        assert!(
            (g.value(DVec3::new(x, 0.0, 0.0), DVec3::Y) - want).abs() < 1e-9,
            "x = {x}"
        );
    }
}

#[test]
fn checker_alternates_and_slope_reads_the_normal() {
    let c = PreparedPattern::new(&spec(Pattern::Checker), NoiseGenerator::RangeCorrected);
    assert_eq!(c.value(DVec3::new(0.5, 0.0, 0.5), DVec3::Y), 0.0);
    assert_eq!(c.value(DVec3::new(1.5, 0.0, 0.5), DVec3::Y), 1.0);
    let s = PreparedPattern::new(
        &spec(Pattern::Slope {
            direction: DVec3::Y,
            low: 0.0,
            high: 0.0,
            point_at: false,
            altitude: None,
        }),
        NoiseGenerator::RangeCorrected,
    );
    assert!((s.value(DVec3::ZERO, DVec3::Y) - 1.0).abs() < 1e-9);
    assert!((s.value(DVec3::ZERO, DVec3::X) - 0.5).abs() < 1e-9);
}

/// A plain checker's value (read straight from the transformed point)
/// is the general path's (`local_point`, `value_at_local`), bit for bit,
/// scaled, rotated and moved, and on the cells' planes.
#[test]
fn plain_checker_reads_as_the_general_path() {
    let mut s = spec(Pattern::Checker);
    s.transform = scene::Transform::new(
        glam::DAffine3::from_translation(DVec3::new(0.3, -2.0, 0.1))
            * glam::DAffine3::from_rotation_y(0.4)
            * glam::DAffine3::from_scale(DVec3::new(0.7, 1.0, 2.5)),
    );
    let c = PreparedPattern::new(&s, NoiseGenerator::RangeCorrected);
    let mut rng = crate::math::Lcg(5);
    let (mut zeros, mut ones) = (0, 0);
    for k in 0..2000 {
        let mut p = rng.vec(-6.0, 6.0);
        if k % 3 == 0 {
            p = p.round();
        }
        let want = c.value_at_local(c.local_point(p), DVec3::Y);
        assert_eq!(c.value(p, DVec3::Y).to_bits(), want.to_bits(), "at {p}");
        zeros += (want == 0.0) as u32;
        ones += (want == 1.0) as u32;
    }
    assert!(zeros > 500 && ones > 500, "{zeros} {ones}");
}

/// The patterns of `testdata/fractals.list`, in its order.
fn fractal_specs() -> Vec<PatternSpec> {
    let mandel = |iterations, exponent, interior, exterior| {
        spec(Pattern::Mandel {
            iterations,
            exponent,
            interior,
            exterior,
        })
    };
    let julia = |c, iterations, exponent, interior, exterior| {
        spec(Pattern::Julia {
            c,
            iterations,
            exponent,
            interior,
            exterior,
        })
    };
    let magnet = |kind, julia, interior, exterior| {
        spec(Pattern::Magnet {
            kind,
            iterations: 40,
            julia,
            interior,
            exterior,
        })
    };
    let mut v = vec![mandel(30, 2.0, (0, 1.0), (1, 1.0))];
    for e in 0..7 {
        v.push(mandel(30, 2.0, (e, 0.41), (e, 0.37)));
    }
    v.extend([
        mandel(30, 3.0, (0, 1.0), (1, 1.0)),
        mandel(20, 5.0, (1, 1.0), (1, 1.0)),
        julia((0.3, 0.4), 30, 2.0, (0, 1.0), (1, 1.0)),
        julia((-0.5, 0.5), 20, 4.0, (2, 1.0), (6, 0.1)),
        magnet(1, None, (0, 1.0), (1, 1.0)),
        magnet(2, None, (0, 1.0), (1, 1.0)),
        magnet(1, Some((0.3, 0.4)), (1, 1.0), (1, 1.0)),
        magnet(2, Some((0.3, 0.4)), (0, 1.0), (2, 1.0)),
    ]);
    v
}

#[test]
fn fractal_patterns_and_their_colourings_match_povray() {
    let names: Vec<&str> = include_str!("testdata/fractals.list").lines().collect();
    let specs = fractal_specs();
    assert_eq!(names.len(), specs.len());
    for (k, (name, s)) in names.iter().zip(&specs).enumerate() {
        let pat = PreparedPattern::new(s, NoiseGenerator::RangeCorrected);
        for r in rows(include_str!("testdata/fractals.txt")) {
            let p = DVec3::new(r[0], r[1], r[2]);
            let got = pat.value(p, DVec3::Y);
            assert!(
                (got - r[3 + k]).abs() < 1e-9,
                "{name} at {p}: {got}, POV-Ray {}",
                r[3 + k]
            );
        }
    }
}

/// `testdata/quilted_normal.txt`: points of the plane `y = 0.3` and the
/// unit normal POV-Ray shades there with `normal { quilted 0.4 control0 0.3
/// control1 0.8 scale 0.7 }`, read from a 16-bit render lit by three
/// parallel lights (one per normal component).
#[test]
fn quilted_normal_matches_povray() {
    check_quilted_normal(
        glam::DAffine3::from_scale(DVec3::splat(0.7)),
        0.4,
        include_str!("testdata/quilted_normal.txt"),
    );
}

/// Checks `normal { quilted control0 0.3 control1 0.8 }` with the given
/// placement and bump_size against POV-Ray's normals of the plane `y = c`
/// in `data` (rows of point, normal).
fn check_quilted_normal(placement: glam::DAffine3, bump_size: f64, data: &str) {
    let mut s = spec(Pattern::Quilted { c0: 0.3, c1: 0.8 });
    s.transform = scene::Transform::new(placement);
    let normal = scene::Normal {
        kind: scene::NormalKind::Pattern {
            pattern: Box::new(s),
            slope_map: Vec::new(),
        },
        bump_size,
        accuracy: 0.02,
        transform: scene::Transform::IDENTITY,
        uv_mapping: false,
    };
    let prepared = super::normal::PreparedNormal::new(&normal, &super::TextureContext::default());
    for r in rows(data) {
        let p = DVec3::new(r[0], r[1], r[2]);
        let want = DVec3::new(r[3], r[4], r[5]);
        let got = prepared.perturb(p, DVec3::Y);
        assert!(
            (got - want).length() < 2e-3,
            "at {p}: {got}, POV-Ray {want}"
        );
    }
}

/// `testdata/quilted_normal_edge.txt`: points of the plane `y = −1`, an
/// exact cell boundary, and POV-Ray's normal there under `normal { quilted
/// 0.6 control0 0.3 control1 0.8 translate <0.1, 0, 0.3> }` (measured with
/// `quilted_edge.pov`). POV-Ray puts an exact negative integer at the top
/// of the cell below, where y = 0 is at the bottom of its cell: the points
/// are those where the two planes differ most (by 0.07 to 0.15).
#[test]
fn quilted_normal_at_negative_cell_boundaries_matches_povray() {
    check_quilted_normal(
        glam::DAffine3::from_translation(DVec3::new(0.1, 0.0, 0.3)),
        0.6,
        include_str!("testdata/quilted_normal_edge.txt"),
    );
}

/// POV-Ray's shading normal on the plane `y = 0` under `normal { gradient x
/// slope_map { [0 <0,1>] [0.2 <1,2>] [1 <0,-1>] } }` (default bump_size
/// 0.5), read from a 16-bit render lit by three parallel lights. The two
/// segments differ in width, so a slope read per unit of pattern value
/// (rather than per unit of the segment) tilts the normal differently.
#[test]
fn slope_map_normal_matches_povray() {
    let normal = scene::Normal {
        kind: scene::NormalKind::Pattern {
            pattern: Box::new(spec(Pattern::Gradient(DVec3::X))),
            slope_map: vec![(0.0, (0.0, 1.0)), (0.2, (1.0, 2.0)), (1.0, (0.0, -1.0))],
        },
        bump_size: 0.5,
        accuracy: 0.02,
        transform: scene::Transform::IDENTITY,
        uv_mapping: false,
    };
    let prepared = super::normal::PreparedNormal::new(&normal, &super::TextureContext::default());
    for (x, nx, ny) in [
        (0.1005, -0.251121, 0.967956),
        (0.1505, -0.382443, 0.923980),
        (0.1855, -0.468265, 0.883589),
        (0.1955, -0.386511, 0.922286),
        (0.3005, -0.048306, 0.998825),
        (0.6005, 0.145921, 0.989303),
        (0.9005, 0.130664, 0.991424),
    ] {
        let got = prepared.perturb(DVec3::new(x, 0.0, 0.3), DVec3::Y);
        let want = DVec3::new(nx, ny, 0.0);
        assert!(
            (got - want).length() < 1e-4,
            "at x = {x}: {got}, POV-Ray {want}"
        );
    }
}

/// `testdata/density.txt`: POV-Ray's `density_file` values for
/// `testdata/density.df3` (made by `tests/scenes/tex_density_df3.py`)
/// without interpolation, trilinear and tricubic.
#[test]
fn density_file_matches_povray() {
    let grid = super::density::DensityGrid::parse(include_bytes!("testdata/density.df3")).unwrap();
    for r in rows(include_str!("testdata/density.txt")) {
        let p = DVec3::new(r[0], r[1], r[2]);
        assert!((grid.sample(p, 0) - r[3]).abs() < 1e-6, "nearest at {p}");
        assert!((grid.sample(p, 1) - r[4]).abs() < 1e-6, "trilinear at {p}");
        assert!((grid.sample(p, 2) - r[5]).abs() < 1e-6, "tricubic at {p}");
    }
}

/// `testdata/density_edges.list`: grids varying along one axis (`nx ny nz
/// axis` and the values as bytes); `density_edges.txt`: `grid x y z` and
/// POV-Ray's `interpolate 2` value along that axis (measured with
/// `density_edges.pov`), where the stencil reaches past either side.
#[test]
fn tricubic_density_wraps_like_povray_at_the_edges() {
    let grids: Vec<_> = rows(include_str!("testdata/density_edges.list"))
        .iter()
        .map(|r| {
            let size = [r[0], r[1], r[2]].map(|v| v as usize);
            let axis = r[3] as usize;
            let mut bytes: Vec<u8> = size
                .iter()
                .flat_map(|&n| (n as u16).to_be_bytes())
                .collect();
            for k in 0..size[2] {
                for j in 0..size[1] {
                    for i in 0..size[0] {
                        bytes.push(r[4 + [i, j, k][axis]] as u8);
                    }
                }
            }
            super::density::DensityGrid::parse(&bytes).unwrap()
        })
        .collect();
    for r in rows(include_str!("testdata/density_edges.txt")) {
        let p = DVec3::new(r[1], r[2], r[3]);
        let got = grids[r[0] as usize].sample(p, 2);
        assert!(
            (got - r[4]).abs() < 1e-6,
            "grid {} at {p}: {got}, POV-Ray {}",
            r[0],
            r[4]
        );
    }
}

/// `testdata/warps.txt`: for random points, where POV-Ray evaluates the
/// pattern under each warp of `testdata/warps.list` (read back through
/// `gradient` patterns spanning ±50 at 14 decimals).
#[test]
fn mapping_and_black_hole_warps_match_povray() {
    use scene::Warp;
    let warps = [
        Warp::Cylindrical {
            orientation: DVec3::Z,
            dist_exp: 0.0,
        },
        Warp::Cylindrical {
            orientation: DVec3::Y,
            dist_exp: 1.0,
        },
        Warp::Spherical {
            orientation: DVec3::Z,
            dist_exp: 0.5,
        },
        Warp::Spherical {
            orientation: DVec3::X,
            dist_exp: 0.0,
        },
        Warp::Toroidal {
            orientation: DVec3::Z,
            dist_exp: 1.0,
            major_radius: 0.3,
        },
        Warp::BlackHole {
            center: DVec3::new(0.1, 0.0, 0.0),
            radius: 0.9,
            strength: 1.5,
            falloff: 2.0,
            inverse: false,
            repeat: None,
            turbulence: None,
        },
        Warp::BlackHole {
            center: DVec3::new(0.0, 0.2, 0.0),
            radius: 1.2,
            strength: 1.0,
            falloff: 3.0,
            inverse: true,
            repeat: None,
            turbulence: None,
        },
    ];
    let names: Vec<&str> = include_str!("testdata/warps.list").lines().collect();
    assert_eq!(names.len(), warps.len());
    for r in rows(include_str!("testdata/warps.txt")) {
        let p = DVec3::new(r[0], r[1], r[2]);
        for (k, w) in warps.iter().enumerate() {
            let want = DVec3::new(r[3 + 3 * k], r[4 + 3 * k], r[5 + 3 * k]);
            let got = super::warp::PreparedWarp::new(w).apply(p);
            assert!(
                (got - want).length() < 1e-6,
                "{} at {p}: {got}, POV-Ray {want}",
                names[k]
            );
        }
    }
}

/// Checks rows `index x y z wx wy wz` of `data` (where POV-Ray evaluates
/// the pattern at `x y z` under warp `index`, named by line `index` of
/// `list`) to within `tol`; returns how many points the warps move.
fn check_indexed_warps(
    warps: &[super::warp::PreparedWarp],
    list: &str,
    data: &str,
    tol: f64,
) -> usize {
    let names: Vec<&str> = list.lines().collect();
    assert_eq!(names.len(), warps.len());
    let mut moved = 0;
    for r in rows(data) {
        let k = r[0] as usize;
        let p = DVec3::new(r[1], r[2], r[3]);
        let want = DVec3::new(r[4], r[5], r[6]);
        moved += usize::from((want - p).length() > 1e-9);
        let got = warps[k].apply(p);
        assert!(
            (got - want).length() < tol,
            "{} at {p}: {got}, POV-Ray {want}",
            names[k]
        );
    }
    moved
}

/// `testdata/warps_repeat.txt`: `index x y z` and where POV-Ray evaluates
/// the pattern under the black hole of line `index` of
/// `testdata/warps_repeat.list` (measured with `warps_repeat.pov`, points
/// near the repeated holes, including centres below the radius and repeats
/// narrower than centre + radius).
#[test]
fn repeated_black_holes_match_povray() {
    use scene::Warp;
    let warps = [
        (
            DVec3::new(0.8, 0.0, 0.0),
            0.3,
            1.0,
            2.0,
            false,
            DVec3::new(2.0, 0.0, 0.0),
        ),
        (
            DVec3::new(0.5, 0.0, 0.0),
            0.5,
            1.0,
            2.0,
            false,
            DVec3::new(0.8, 0.0, 0.0),
        ),
        (
            DVec3::new(1.8, 0.0, 0.0),
            0.3,
            1.0,
            2.0,
            false,
            DVec3::new(2.0, 0.0, 0.0),
        ),
        (
            DVec3::new(0.7, 0.6, 0.1),
            0.4,
            1.5,
            1.0,
            true,
            DVec3::new(1.5, 1.2, 0.0),
        ),
        (
            DVec3::new(-0.7, 0.0, 0.5),
            0.4,
            1.0,
            2.0,
            false,
            DVec3::new(1.5, 0.0, 2.0),
        ),
    ]
    .map(|(center, radius, strength, falloff, inverse, repeat)| {
        super::warp::PreparedWarp::new(&Warp::BlackHole {
            center,
            radius,
            strength,
            falloff,
            inverse,
            repeat: Some(repeat),
            turbulence: None,
        })
    });
    let moved = check_indexed_warps(
        &warps,
        include_str!("testdata/warps_repeat.list"),
        include_str!("testdata/warps_repeat.txt"),
        1e-6,
    );
    // Most sample points lie inside a hole.
    assert!(moved > 200, "{moved}");
}

/// `testdata/warps_turb.txt`: `index x y z` and where POV-Ray evaluates the
/// pattern under the black hole of line `index` of
/// `testdata/warps_turb.list`: repeated holes moved by `turbulence`
/// (measured with `warps_repeat.pov`, points near the moved holes in cells
/// -6..6, including a turbulence along an axis that does not repeat, a
/// negative one and one that widens the cell).
#[test]
fn turbulent_black_holes_match_povray() {
    use scene::Warp;
    let v = DVec3::new;
    let warps = [
        (
            v(0.5, 0.5, 0.0),
            0.4,
            1.0,
            2.0,
            false,
            v(2.0, 2.0, 0.0),
            v(0.8, 0.6, 0.3),
        ),
        (
            v(0.6, 0.5, 0.4),
            0.4,
            1.5,
            1.0,
            true,
            v(1.5, 1.4, 1.3),
            v(0.4, 0.3, 0.2),
        ),
        (
            v(0.5, 0.5, 0.5),
            0.5,
            2.0,
            3.0,
            false,
            v(1.0, 1.0, 1.0),
            v(0.5, -0.3, 0.25),
        ),
    ]
    .map(
        |(center, radius, strength, falloff, inverse, repeat, turbulence)| {
            super::warp::PreparedWarp::new(&Warp::BlackHole {
                center,
                radius,
                strength,
                falloff,
                inverse,
                repeat: Some(repeat),
                turbulence: Some(turbulence),
            })
        },
    );
    let moved = check_indexed_warps(
        &warps,
        include_str!("testdata/warps_turb.list"),
        include_str!("testdata/warps_turb.txt"),
        1e-8,
    );
    // Most sample points lie inside a moved hole, where a hole at its
    // unmoved place would give other values.
    assert!(moved > 100, "{moved}");
}

/// `testdata/warps_orient.txt`: `index x y z` and where POV-Ray evaluates
/// the pattern under the mapping warp of line `index` of
/// `testdata/warps_orient.list`, orientations off the axes (measured with
/// `warps_repeat.pov`, its `WS` set to the list's line).
#[test]
fn mapping_warps_with_any_orientation_match_povray() {
    use scene::Warp;
    let v = DVec3::new;
    let warps = [
        Warp::Cylindrical {
            orientation: v(1.0, 1.0, 0.0),
            dist_exp: 0.0,
        },
        Warp::Cylindrical {
            orientation: v(0.0, 0.6, 0.8),
            dist_exp: 0.5,
        },
        Warp::Spherical {
            orientation: v(1.0, 2.0, 3.0),
            dist_exp: 0.0,
        },
        Warp::Spherical {
            orientation: v(-0.3, 1.0, 0.2),
            dist_exp: 1.0,
        },
        Warp::Toroidal {
            orientation: v(-1.0, 0.0, 1.0),
            dist_exp: 0.0,
            major_radius: 0.5,
        },
        Warp::Toroidal {
            orientation: v(0.5, -1.0, 2.0),
            dist_exp: 0.7,
            major_radius: 0.8,
        },
        Warp::Cylindrical {
            orientation: -DVec3::Y,
            dist_exp: 0.0,
        },
        Warp::Spherical {
            orientation: -DVec3::X,
            dist_exp: 0.0,
        },
    ]
    .map(|w| super::warp::PreparedWarp::new(&w));
    let _ = check_indexed_warps(
        &warps,
        include_str!("testdata/warps_orient.list"),
        include_str!("testdata/warps_orient.txt"),
        1e-6,
    );
}

/// `testdata/slopemt_dat_36.jpg` is a POV-Ray sample height-field image (a
/// baseline JPEG); `slopemt_dat_36.txt` holds every 7th pixel of every 7th
/// row as libjpeg decodes it. Integer and float inverse DCTs may differ by
/// one level.
#[test]
fn jpeg_decodes_like_libjpeg() {
    let d = super::image::decode_jpeg(include_bytes!("testdata/slopemt_dat_36.jpg")).unwrap();
    assert_eq!((d.width, d.height), (160, 120));
    let mut worst = 0;
    for (j, row) in rows(include_str!("testdata/slopemt_dat_36.txt"))
        .iter()
        .enumerate()
    {
        for (i, want) in row.iter().enumerate() {
            let p = d.pixels[(j * 7) * 160 + i * 7].map(|v| (v * 255.0).round() as i32);
            assert_eq!(p[0], p[2], "grey image decodes grey");
            worst = worst.max((p[0] - *want as i32).abs());
        }
    }
    assert!(worst <= 1, "differs from libjpeg by up to {worst}");
}

/// `crackle.txt` and `crackle2.txt` hold `x y z` and six crackle variants
/// each (see the `.pov` beside them); `cells.txt` the cells value at cell
/// centres. POV-Ray's function patterns clamp to [0, 1].
#[test]
fn crackle_and_cells_match_povray() {
    use super::crackle::{cells, crackle};
    let g = NoiseGenerator::RangeCorrected;
    let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let sets: [(&str, [(DVec3, f64, f64, bool); 6]); 2] = [
        (
            include_str!("testdata/crackle.txt"),
            [
                (v(-1.0, 1.0, 0.0), 2.0, 0.0, false),
                (v(0.0, 0.0, 1.0), 2.0, 0.0, false),
                (v(-1.0, 1.0, 0.0), 1.0, 0.0, false),
                (v(1.0, 0.5, 0.2), 3.0, 0.5, false),
                (v(-1.0, 1.0, 0.0), 2.0, 0.0, true),
                (v(0.0, 1.0, 0.0), 2.0, 0.0, false),
            ],
        ),
        (
            include_str!("testdata/crackle2.txt"),
            [
                (v(1.0, 0.0, 0.0), 3.0, 0.0, false),
                (v(1.0, 0.0, 0.0), 2.0, 0.5, false),
                (v(1.0, 0.0, 0.0), 2.5, 0.0, false),
                (v(0.0, 0.5, 0.0), 3.0, 0.0, false),
                (v(1.0, 0.0, 0.0), 1.0, 0.3, false),
                (v(0.0, 0.0, 0.3), 3.0, 0.0, false),
            ],
        ),
    ];
    for (data, variants) in sets {
        for r in rows(data) {
            let p = v(r[0], r[1], r[2]);
            for (k, (form, metric, offset, solid)) in variants.iter().enumerate() {
                let got = crackle(p, *form, *metric, *offset, *solid, g).clamp(0.0, 1.0);
                assert!(
                    (got - r[3 + k]).abs() < 1e-9,
                    "crackle variant {k} at {p}: {got} vs POV-Ray {}",
                    r[3 + k]
                );
            }
        }
    }
    for r in rows(include_str!("testdata/cells.txt")) {
        let p = v(r[0] + 0.5, r[1] + 0.5, r[2] + 0.5);
        assert!((cells(p) - r[3]).abs() < 1e-12, "cells at {p}");
    }
}

/// `testdata/waves.txt`: point and POV-Ray's `waves` value there (written
/// by `testdata/waves.pov`).
#[test]
fn waves_match_povray() {
    let w = PreparedPattern::new(&spec(Pattern::Waves), NoiseGenerator::RangeCorrected);
    let data = rows(include_str!("testdata/waves.txt"));
    assert_eq!(data.len(), 20);
    for r in data {
        let p = DVec3::new(r[0], r[1], r[2]);
        assert!((w.value(p, DVec3::Y) - r[3]).abs() < 1e-9, "waves at {p}");
    }
}

/// POV-Ray's `magnet 1 mandel 50 interior 1,1` and `magnet 2 mandel 50
/// interior 1,1` at points that never escape: the smallest |z| of the
/// orbit leaves out the start z₀ = 0 (measured with `#write`).
#[test]
fn magnet_mandel_interior_1_leaves_out_the_start() {
    let magnet = |kind| {
        PreparedPattern::new(
            &spec(Pattern::Magnet {
                kind,
                iterations: 50,
                julia: None,
                interior: (1, 1.0),
                exterior: (1, 1.0),
            }),
            NoiseGenerator::RangeCorrected,
        )
    };
    let (m1, m2) = (magnet(1), magnet(2));
    for (x, y, v1, v2) in [
        (0.9, 0.25, 0.05431853319254, 0.07173191268918),
        (0.96, 0.274, 0.05849469453126, 0.07805781996613),
        (1.04, 0.306, 0.07373146491357, 0.10390426596922),
    ] {
        let p = DVec3::new(x, y, 0.0);
        assert!((m1.value(p, DVec3::Y) - v1).abs() < 1e-9, "magnet 1 at {p}");
        assert!((m2.value(p, DVec3::Y) - v2).abs() < 1e-9, "magnet 2 at {p}");
    }
}

/// With `number_of_waves 1` POV-Ray's ripples and waves follow the first
/// source alone (measured on renders, within 2/255).
#[test]
fn number_of_waves_takes_the_first_sources() {
    let s0 = super::pattern::wave_sources()[0];
    let f0 = super::pattern::wave_frequency(0);
    let mut waves = PreparedPattern::new(&spec(Pattern::Waves), NoiseGenerator::RangeCorrected);
    let mut ripples = PreparedPattern::new(&spec(Pattern::Ripples), NoiseGenerator::RangeCorrected);
    waves.set_number_of_waves(1);
    ripples.set_number_of_waves(1);
    let p = DVec3::new(1.3, -0.4, 0.0);
    let d = (p - s0).length();
    let w = 0.5 + 0.2 * (TAU * f0 * d).sin() / f0;
    let r = 0.5 * (1.0 + (TAU * d).sin());
    assert!((waves.value(p, DVec3::Y) - w).abs() < 1e-12);
    assert!((ripples.value(p, DVec3::Y) - r).abs() < 1e-12);
}

/// A normal's four samples, evaluated together, read exactly what each
/// sample reads alone (the noise patterns batch their noise).
#[test]
fn four_samples_at_once_are_bit_identical() {
    for s in [
        spec(Pattern::Granite),
        turb(spec(Pattern::Granite), 0.4),
        spec(Pattern::Bozo),
        spec(Pattern::Dents),
        spec(Pattern::Marble),
    ] {
        let p = PreparedPattern::new(&s, NoiseGenerator::RangeCorrected);
        for i in 0..200 {
            let c = DVec3::new(
                i as f64 * 0.731 - 70.0,
                i as f64 * -0.377 + 3.0,
                i as f64 * 0.119,
            );
            let q = [0.0, 0.01, 0.02, 0.5].map(|d| c + DVec3::new(d, -d, d));
            let four = p.values_at_local4(q, DVec3::Y);
            for k in 0..4 {
                assert_eq!(
                    four[k].to_bits(),
                    p.value_at_local(q[k], DVec3::Y).to_bits()
                );
            }
        }
    }
}

#[test]
fn image_alpha_transmits_with_transmit_all_added() {
    // Measured with POV-Ray 3.7: alpha 128 with `transmit all 0.3`
    // transmits 0.798, with 0.9 it transmits 1.398 (not clamped); a
    // palette's transparent entry takes `transmit all` instead.
    let a = 128.0f32 / 255.0;
    let rgba = super::image::Image {
        width: 1,
        height: 1,
        pixels: vec![[0.5, 0.5, 0.5, a]],
        indices: None,
        alpha: true,
        grey8_png: false,
    };
    for (all, want) in [(0.3, 0.798), (0.9, 1.398)] {
        let map = scene::ImageMap {
            transmit_all: Some(all),
            filter_all: Some(0.5),
            ..scene::ImageMap::new("")
        };
        let c = super::image_color(&rgba, &map, 0.5, 0.5);
        assert!((c.t - want).abs() < 1e-3 && c.f == 0.5, "{all}: {c:?}");
    }
    let palette = super::image::Image {
        indices: Some(vec![0]),
        pixels: vec![[0.5, 0.5, 0.5, 0.0]],
        ..rgba
    };
    let map = scene::ImageMap {
        transmit_all: Some(0.3),
        ..scene::ImageMap::new("")
    };
    assert!((super::image_color(&palette, &map, 0.5, 0.5).t - 0.3).abs() < 1e-12);
}

/// Block lists past their end, as POV-Ray 3.7 maps a `material_map`'s
/// palette indices 0 to 15 onto 2 to 5 textures (measured with povray).
#[test]
fn block_entry_past_the_end_takes_the_last_then_wraps() {
    let povray: [&[usize]; 4] = [
        &[0, 1, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1],
        &[0, 1, 2, 2, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0],
        &[0, 1, 2, 3, 3, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3],
        &[0, 1, 2, 3, 4, 4, 1, 2, 3, 4, 0, 1, 2, 3, 4, 0],
    ];
    for (k, want) in povray.iter().enumerate() {
        let map: Vec<(f64, usize)> = (0..k + 2).map(|i| (i as f64, i)).collect();
        let got: Vec<usize> = (0..16)
            .map(|v| super::block_entry(&map, v as f64).unwrap().1)
            .collect();
        assert_eq!(&got[..], *want, "{} entries", k + 2);
    }
    assert!(super::block_entry::<usize>(&[], 3.0).is_none());
}
/// Crackle's bounded, nearest-first cell search gives the scan's value
/// bit for bit: metrics 1 and 2 (bounded) and others, with and without
/// offset, `solid` (the nearest point, of equally near ones the scan's
/// first), at random points, on the cell lattice and its half steps (where
/// feature points tie and bounds are zero), far out, and not finite.
#[test]
fn crackle_search_matches_the_full_scan() {
    use super::crackle::{crackle, crackle_scan};
    let mut rng = crate::math::Lcg(11);
    let g = NoiseGenerator::RangeCorrected;
    let variants = [
        (DVec3::new(-1.0, 1.0, 0.0), 2.0, 0.0),
        (DVec3::new(1.0, 0.0, 0.0), 1.0, 0.0),
        (DVec3::new(0.0, 0.5, 0.3), 2.0, 0.3),
        (DVec3::new(0.2, 0.3, 1.0), 1.0, -0.4),
        (DVec3::new(1.0, 0.0, 0.0), 2.5, 0.3),
        (DVec3::new(0.0, 1.0, 0.0), 0.5, 0.0),
    ];
    let special = [
        DVec3::new(1e15, -3.5, 2.0),
        DVec3::new(-4e16, 1.0, 7.25),
        DVec3::new(f64::NAN, 0.5, 0.5),
        DVec3::new(0.5, f64::INFINITY, 0.5),
        DVec3::new(-0.0, 0.0, -0.0),
    ];
    for k in 0..6000 {
        let mut p = rng.vec(-40.0, 40.0);
        match k % 4 {
            1 => p = p.round(),
            2 => p = (p * 2.0).round() * 0.5,
            _ => {}
        }
        if k < special.len() {
            p = special[k];
        }
        for (form, metric, offset) in variants {
            for solid in [false, true] {
                let got = crackle(p, form, metric, offset, solid, g);
                let want = crackle_scan(p, form, metric, offset, solid, g);
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "{form} {metric} {offset} {solid} at {p}"
                );
            }
        }
    }
}
