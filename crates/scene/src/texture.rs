//! Textures: pigment, normal, finish, and the patterns and maps they use.
//!
//! ```pov
//! texture {
//!   pigment { checker color Red color White scale 2 }
//!   normal  { bumps 0.4 scale 0.2 }
//!   finish  { ambient 0.1 diffuse 0.6 phong 1 reflection { 0.1 0.5 fresnel } }
//! }
//! ```

use std::sync::Arc;

use crate::{Color, DAffine3, DVec3, Object, Transform};

#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    Plain(Box<PlainTexture>),
    /// Layers in scene order: the first is the bottom layer, later ones are
    /// laid over it (through their filter/transmit).
    Layered(Vec<PlainTexture>),
    /// `texture { pattern texture_map { ... } }`, `checker texture{} texture{}`,
    /// `material_map`.
    Patterned(Box<PatternedTexture>),
}

impl Texture {
    pub fn transform(&mut self, m: &DAffine3) {
        match self {
            Texture::Plain(p) => p.transform(m),
            Texture::Layered(l) => l.iter_mut().for_each(|p| p.transform(m)),
            Texture::Patterned(p) => {
                if !p.uv_mapping {
                    p.pattern.transform = p.pattern.transform.then(m);
                }
                for (_, t) in Arc::make_mut(&mut p.map) {
                    t.transform(m);
                }
            }
        }
    }

    /// `uv_mapping` on the whole texture: its patterns, pigments (not its
    /// normals) and the textures of its maps are read at the surface's
    /// (u, v, 0), and later
    /// transformations (the object's) no longer move them.
    pub fn set_uv_mapping(&mut self) {
        match self {
            Texture::Plain(p) => p.set_uv_mapping(),
            Texture::Layered(l) => l.iter_mut().for_each(|p| p.set_uv_mapping()),
            Texture::Patterned(p) => {
                p.uv_mapping = true;
                for (_, t) in Arc::make_mut(&mut p.map) {
                    t.set_uv_mapping();
                }
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PatternedTexture {
    pub pattern: PatternSpec,
    /// Shared with the declared texture or map it came from; a transform
    /// copies it first (see [`SharedMap`]).
    pub map: SharedMap<Texture>,
    /// `uv_mapping`: the pattern is read at the surface's (u, v, 0).
    pub uv_mapping: bool,
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct PlainTexture {
    pub pigment: Pigment,
    pub normal: Option<Normal>,
    /// Shared with the declared or `#default` finish it came from (a
    /// texture is copied per object; its finish, 344 bytes, rarely
    /// changes); a change copies it first (`Arc::make_mut`).
    pub finish: Arc<Finish>,
}

impl PlainTexture {
    /// `uv_mapping` on the texture: its pigment. Its normal stays a
    /// solid one, read at the surface point and moved by the object
    /// (measured: `texture { uv_mapping normal { gradient y } }` on a
    /// turned box renders as without `uv_mapping`, not as
    /// `normal { uv_mapping gradient y }`).
    pub fn set_uv_mapping(&mut self) {
        self.pigment.uv_mapping = true;
    }

    pub fn transform(&mut self, m: &DAffine3) {
        self.pigment.transform(m);
        if let Some(n) = &mut self.normal {
            n.transform(m);
        }
    }
}

/// The entries of a pigment, normal or texture map, `(value, entry)` in
/// ascending value order. A use of a declared value (`pigment { P }`,
/// `pigment_map { M }`) shares its map instead of copying the tree below
/// it, so a chain of declarations that each use the one before costs
/// linear time, not quadratic; changing an entry (a transform, which
/// moves every entry) copies the map first if it is shared, so the
/// declared value never changes.
pub type SharedMap<T> = Arc<Vec<(f64, T)>>;

/// A pattern with the modifiers every pattern takes, in its own space.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternSpec {
    pub pattern: Pattern,
    pub turbulence: Option<DVec3>,
    pub octaves: u32,
    pub omega: f64,
    pub lambda: f64,
    pub frequency: f64,
    pub phase: f64,
    pub wave: WaveType,
    pub warps: Warps,
    /// `world_from_pattern`.
    pub transform: Transform,
    /// `noise_generator` given in the pattern; `None` uses global_settings'.
    pub noise_generator: Option<u32>,
}

impl PatternSpec {
    pub fn new(pattern: Pattern) -> Self {
        PatternSpec {
            turbulence: None,
            octaves: 6,
            omega: 0.5,
            lambda: 2.0,
            frequency: 1.0,
            phase: 0.0,
            wave: default_wave(&pattern),
            warps: Vec::new(),
            transform: Transform::IDENTITY,
            noise_generator: None,
            pattern,
        }
    }
}

/// How many `pattern`s POV-Ray 3.7 has for a pavement by `tiles` basic
/// polygons of `sides` sides (its manual's table); `None` where it rejects
/// the combination.
pub fn pavement_patterns(sides: u32, tiles: u32) -> Option<u32> {
    let counts: &[u32] = match sides {
        3 => &[1, 1, 1, 3, 4, 12],
        4 => &[1, 1, 2, 5, 12, 35],
        6 => &[1, 1, 3, 7, 22],
        _ => return None,
    };
    counts.get((tiles as usize).checked_sub(1)?).copied()
}

/// A pavement `exterior`, `interior` or `form` value as POV-Ray reads it
/// (measured): truncated to an integer of which only the low byte counts
/// (numbers outside the 32-bit range read 0), then taken modulo `kinds`,
/// 3 for `exterior` and `interior`, 4 for `form`. So `exterior -1` is 0,
/// `exterior -2` and `exterior 5` are 2, `form 7` is 3.
pub fn pavement_corner(value: f64, kinds: u32) -> u32 {
    let byte = if (-2_147_483_648.0..2_147_483_648.0).contains(&value) {
        value as i32 as u8
    } else {
        0
    };
    u32::from(byte) % kinds
}

/// POV-Ray draws marble, wood, spiral1 and spiral2 with a triangle wave
/// unless the scene names another.
pub fn default_wave(p: &Pattern) -> WaveType {
    match p {
        Pattern::Marble | Pattern::Wood | Pattern::Spiral1(_) | Pattern::Spiral2(_) => {
            WaveType::Triangle
        }
        _ => WaveType::Ramp,
    }
}

pub type Warps = Vec<Warp>;

#[derive(Clone, Debug, PartialEq)]
pub enum Warp {
    Turbulence {
        turbulence: DVec3,
        octaves: u32,
        omega: f64,
        lambda: f64,
    },
    Repeat {
        direction: DVec3,
        offset: DVec3,
        flip: DVec3,
    },
    BlackHole {
        center: DVec3,
        radius: f64,
        strength: f64,
        falloff: f64,
        inverse: bool,
        repeat: Option<DVec3>,
        turbulence: Option<DVec3>,
    },
    Cylindrical {
        orientation: DVec3,
        dist_exp: f64,
    },
    Spherical {
        orientation: DVec3,
        dist_exp: f64,
    },
    Toroidal {
        orientation: DVec3,
        dist_exp: f64,
        major_radius: f64,
    },
    Planar {
        orientation: DVec3,
        offset: f64,
    },
    Cubic,
    /// A transform between warps (POV-Ray applies them in the given order).
    /// The list is in scene order, innermost first; a transform written
    /// after the last warp belongs in `PatternSpec::transform` instead.
    Transform(DAffine3),
}

/// A repeated black hole's cell as POV-Ray fits it (measured, docs/noise.md
/// "Warps"): along each axis with a repeat above 0 the centre (an offset
/// into the cell) is raised to at least the radius, silently, and the
/// repeat to at least `centre + radius` and then to at least
/// `centre + radius + turbulence`, so that the hole, moved by up to its
/// turbulence, stays inside its cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlackHoleCell {
    pub center: DVec3,
    pub repeat: DVec3,
    /// The axes whose repeat was widened (POV-Ray warns "repeat vector X
    /// too small" for each).
    pub widened: [bool; 3],
}

impl BlackHoleCell {
    pub fn fit(center: DVec3, radius: f64, repeat: DVec3, turbulence: DVec3) -> Self {
        let mut cell = BlackHoleCell {
            center,
            repeat,
            widened: [false; 3],
        };
        for k in 0..3 {
            if repeat[k] > 0.0 {
                let c = center[k].max(radius);
                // A negative turbulence widens nothing (measured).
                let need = (c + radius).max(c + radius + turbulence[k]);
                cell.center[k] = c;
                if repeat[k] < need {
                    cell.repeat[k] = need;
                    cell.widened[k] = true;
                }
            }
        }
        cell
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum WaveType {
    #[default]
    Ramp,
    Triangle,
    Sine,
    Scallop,
    Cubic,
    Poly(f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum CrackleForm {
    #[default]
    Default,
    Solid,
}

/// Every pattern of POV-Ray 3.7. Values are the pattern's own parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    Agate {
        turb: f64,
    },
    Average,
    Boxed,
    Bozo,
    Brick {
        size: DVec3,
        mortar: f64,
    },
    Bumps,
    Cells,
    Checker,
    Crackle {
        form: DVec3,
        metric: f64,
        offset: f64,
        solid: bool,
    },
    Cylindrical,
    Dents,
    Facets {
        coords: f64,
        size: f64,
    },
    Gradient(DVec3),
    Granite,
    Hexagon,
    Leopard,
    Marble,
    Onion,
    /// `pavement`: `number_of_sides`, `number_of_tiles`, `pattern` (its
    /// `number`), `exterior`, `interior` (0 to 2) and `form` (0 to 3), as
    /// `pavement_corner` reduces them.
    Pavement {
        sides: u32,
        tiles: u32,
        number: u32,
        exterior: u32,
        interior: u32,
        form: u32,
    },
    Planar,
    Quilted {
        c0: f64,
        c1: f64,
    },
    Radial,
    Ripples,
    /// `slope { <direction> [, low, high] [altitude <a> [, low, high]] }`,
    /// or with `point_at`, `direction` is the reference point.
    Slope {
        direction: DVec3,
        low: f64,
        high: f64,
        point_at: bool,
        /// `altitude` direction and its gradient's range.
        altitude: Option<(DVec3, f64, f64)>,
    },
    Spherical,
    Spiral1(f64),
    Spiral2(f64),
    Spotted,
    Square,
    Tiling(u32),
    Triangular,
    Waves,
    Wood,
    Wrinkles,
    Julia {
        c: (f64, f64),
        iterations: u32,
        exponent: f64,
        interior: (u32, f64),
        exterior: (u32, f64),
    },
    Mandel {
        iterations: u32,
        exponent: f64,
        interior: (u32, f64),
        exterior: (u32, f64),
    },
    /// `magnet 1|2 mandel N` (`julia: None`) or `magnet 1|2 julia C, N`.
    Magnet {
        kind: u32,
        iterations: u32,
        julia: Option<(f64, f64)>,
        interior: (u32, f64),
        exterior: (u32, f64),
    },
    /// `function { ... }` pattern carrying its compiled function.
    UserFunction(std::sync::Arc<crate::function::Function>),
    Object(Box<Object>),
    ImagePattern(Box<ImageMap>),
    /// `material_map { png "file" TEXTURE... }`: a block pattern whose
    /// value is the image's palette index (or its grey level 0..255)
    /// where the image is mapped; indices past the last texture take the
    /// last (measured).
    MaterialMap(Box<ImageMap>),
    /// `pigment_pattern { pigment }`: the pigment's grey value, with the
    /// pigment in pattern space.
    PigmentPattern(Box<Pigment>),
    DensityFile {
        path: String,
        interpolate: u32,
    },
    /// A pattern the renderer cannot evaluate; it evaluates to 0.
    Unsupported(&'static str),
}

/// Colour map entries `(value, colour)` in ascending value order. For block
/// patterns (checker, hexagon, brick, ...) given colours directly, the
/// entries are the block colours in order and the value is the block index.
pub type ColorMap = Vec<(f64, Color)>;

/// The pattern variants box their `PatternSpec` (312 bytes) so that a solid
/// pigment, the common case, stays small: the parser copies pigments and
/// whole default textures once per object.
#[derive(Clone, Debug, PartialEq)]
pub enum PigmentKind {
    Solid(Color),
    /// A pattern through a colour map.
    ColorMapped {
        pattern: Box<PatternSpec>,
        map: ColorMap,
    },
    /// A pattern through a pigment map (also `checker pigment{} pigment{}`
    /// and `average`).
    PigmentMapped {
        pattern: Box<PatternSpec>,
        map: SharedMap<Pigment>,
    },
    Image(Box<ImageMap>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Pigment {
    pub kind: PigmentKind,
    /// `world_from_pattern` for solid pigments and image maps (patterns carry
    /// their own in `PatternSpec`).
    pub transform: Transform,
    pub quick_color: Option<Color>,
    /// `uv_mapping`: the pigment is evaluated at the surface's (u, v, 0);
    /// the object's transforms no longer move it.
    pub uv_mapping: bool,
}

impl Default for Pigment {
    /// POV-Ray's default pigment is black.
    fn default() -> Self {
        Pigment {
            kind: PigmentKind::Solid(Color::BLACK),
            transform: Transform::IDENTITY,
            quick_color: None,
            uv_mapping: false,
        }
    }
}

impl Pigment {
    pub fn solid(c: Color) -> Self {
        Pigment {
            kind: PigmentKind::Solid(c),
            ..Default::default()
        }
    }
    pub fn transform(&mut self, m: &DAffine3) {
        if self.uv_mapping {
            // Lives in the surface's uv space.
            return;
        }
        self.transform = self.transform.then(m);
        match &mut self.kind {
            PigmentKind::Solid(_) => {}
            PigmentKind::ColorMapped { pattern, .. } => {
                pattern.transform = pattern.transform.then(m)
            }
            PigmentKind::PigmentMapped { pattern, map } => {
                pattern.transform = pattern.transform.then(m);
                for (_, p) in Arc::make_mut(map) {
                    p.transform(m);
                }
            }
            PigmentKind::Image(im) => {
                if let Some(spec) = &mut im.modifiers {
                    spec.transform = spec.transform.then(m);
                }
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImageMap {
    pub path: String,
    pub map_type: u32,
    pub interpolate: u32,
    pub once: bool,
    pub filter_all: Option<f64>,
    pub transmit_all: Option<f64>,
    /// Per palette-index filter/transmit: (index, amount).
    pub filter: Vec<(u32, f64)>,
    pub transmit: Vec<(u32, f64)>,
    pub gamma: Option<f64>,
    pub use_alpha: bool,
    /// `turbulence` and `warp`s given to an `image_map` pigment: the
    /// pigment's placement as a pattern would have it (its transform
    /// included), or `None` when the pigment has neither.
    pub modifiers: Option<Box<PatternSpec>>,
}

impl ImageMap {
    /// A map of the image at `path` with POV-Ray's defaults: planar, not
    /// interpolated, repeated, no filter or transmit, the file's gamma.
    pub fn new(path: &str) -> Self {
        ImageMap {
            path: path.to_string(),
            map_type: 0,
            interpolate: 0,
            once: false,
            filter_all: None,
            transmit_all: None,
            filter: Vec::new(),
            transmit: Vec::new(),
            gamma: None,
            use_alpha: false,
            modifiers: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum NormalKind {
    /// A pattern used as a height field, scaled by `bump_size`.
    Pattern {
        pattern: Box<PatternSpec>,
        slope_map: Vec<(f64, (f64, f64))>,
    },
    NormalMapped {
        pattern: Box<PatternSpec>,
        map: SharedMap<Normal>,
    },
    /// `bump_map { }`; its `bump_size` is the normal's.
    BumpMap {
        image: Box<ImageMap>,
        use_index: bool,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Normal {
    pub kind: NormalKind,
    pub bump_size: f64,
    pub accuracy: f64,
    /// `world_from_pattern`.
    pub transform: Transform,
    /// `uv_mapping`: the normal's pattern is read at the surface's
    /// (u, v, 0) and the object's transforms no longer move it.
    pub uv_mapping: bool,
}

impl Normal {
    /// `uv_mapping` on the normal and on the normals of its map.
    pub fn set_uv_mapping(&mut self) {
        self.uv_mapping = true;
        if let NormalKind::NormalMapped { map, .. } = &mut self.kind {
            for (_, n) in Arc::make_mut(map) {
                n.set_uv_mapping();
            }
        }
    }

    pub fn transform(&mut self, m: &DAffine3) {
        if self.uv_mapping {
            // Lives in the surface's uv space.
            return;
        }
        self.transform = self.transform.then(m);
        match &mut self.kind {
            NormalKind::Pattern { pattern, .. } => pattern.transform = pattern.transform.then(m),
            NormalKind::NormalMapped { pattern, map } => {
                pattern.transform = pattern.transform.then(m);
                for (_, n) in Arc::make_mut(map) {
                    n.transform(m);
                }
            }
            NormalKind::BumpMap { .. } => {}
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Reflection {
    pub min: Color,
    pub max: Color,
    pub fresnel: bool,
    pub falloff: f64,
    pub exponent: f64,
    pub metallic: f64,
}

impl Default for Reflection {
    fn default() -> Self {
        Reflection {
            min: Color::BLACK,
            max: Color::BLACK,
            fresnel: false,
            falloff: 1.0,
            exponent: 1.0,
            metallic: 0.0,
        }
    }
}

/// `finish { }` with POV-Ray 3.7's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Finish {
    pub ambient: Color,
    pub emission: Color,
    pub diffuse: f64,
    /// `diffuse albedo`: the amount is scaled to conserve energy.
    pub diffuse_albedo: bool,
    /// Back-side diffuse (`diffuse A, B`).
    pub diffuse_back: f64,
    pub brilliance: f64,
    pub phong: f64,
    pub phong_size: f64,
    pub specular: f64,
    pub roughness: f64,
    pub metallic: f64,
    pub reflection: Reflection,
    pub conserve_energy: bool,
    pub crand: f64,
    pub irid: Option<(f64, f64, f64)>,
    pub subsurface: bool,
    /// POV-Ray 3.0's `refraction` in a finish: scales the light seen
    /// through the surface (its filter and transmit), 1 by default; 0 makes
    /// a transparent surface opaque black. Shadows are not changed.
    pub refraction: f64,
    /// POV-Ray 3.0's `ior` and `caustics` in a finish: they set the object's
    /// interior, whatever order the interior and the finish come in.
    pub ior: Option<f64>,
    pub caustics: Option<f64>,
}

impl Default for Finish {
    fn default() -> Self {
        Finish {
            ambient: Color::gray(0.1),
            emission: Color::BLACK,
            diffuse: 0.6,
            diffuse_albedo: false,
            diffuse_back: 0.0,
            brilliance: 1.0,
            phong: 0.0,
            phong_size: 40.0,
            specular: 0.0,
            roughness: 0.05,
            metallic: 0.0,
            reflection: Reflection::default(),
            conserve_energy: false,
            crand: 0.0,
            irid: None,
            subsurface: false,
            refraction: 1.0,
            ior: None,
            caustics: None,
        }
    }
}

/// The colour map POV-Ray 3.7 gives a pattern used in a pigment without
/// one (measured with `function { pigment { P } }`): most patterns get a
/// black-to-white ramp; agate, bozo, marble, radial and wood have colours
/// of their own, and block patterns their default block colours. (The
/// triangular colours were measured by rendering.)
pub fn default_color_map(p: &Pattern) -> ColorMap {
    let c = Color::rgb;
    match p {
        Pattern::Agate { .. } => vec![
            (0.0, c(1.0, 1.0, 1.0)),
            (0.5, c(0.95, 0.75, 0.5)),
            (0.5, c(0.9, 0.7, 0.5)),
            (0.6, c(0.9, 0.7, 0.4)),
            (0.6, c(1.0, 0.7, 0.4)),
            (1.0, c(0.6, 0.3, 0.0)),
        ],
        Pattern::Bozo => vec![
            (0.0, c(1.0, 1.0, 1.0)),
            (0.4, c(1.0, 1.0, 1.0)),
            (0.4, c(0.0, 1.0, 0.0)),
            (0.6, c(0.0, 1.0, 0.0)),
            (0.6, c(0.0, 0.0, 1.0)),
            (0.8, c(0.0, 0.0, 1.0)),
            (0.8, c(1.0, 0.0, 0.0)),
            (1.0, c(1.0, 0.0, 0.0)),
        ],
        Pattern::Marble => vec![
            (0.0, c(0.9, 0.8, 0.8)),
            (0.9, c(0.9, 0.08, 0.08)),
            (0.9, c(0.0, 0.0, 0.0)),
            (1.0, c(0.0, 0.0, 0.0)),
        ],
        Pattern::Radial => vec![
            (0.0, c(0.0, 1.0, 1.0)),
            (1.0 / 3.0, c(1.0, 1.0, 0.0)),
            (2.0 / 3.0, c(1.0, 0.0, 1.0)),
            (1.0, c(0.0, 1.0, 1.0)),
        ],
        Pattern::Wood => vec![
            (0.0, c(0.666, 0.312, 0.2)),
            (0.6, c(0.666, 0.312, 0.2)),
            (0.6, c(0.4, 0.1333, 0.066)),
            (1.0, c(0.4, 0.1333, 0.066)),
        ],
        Pattern::Checker => vec![(0.0, c(0.0, 0.0, 1.0)), (1.0, c(0.0, 1.0, 0.0))],
        Pattern::Hexagon => vec![
            (0.0, c(0.0, 0.0, 1.0)),
            (1.0, c(0.0, 1.0, 0.0)),
            (2.0, c(1.0, 0.0, 0.0)),
        ],
        Pattern::Brick { .. } => vec![(0.0, c(0.5, 0.5, 0.5)), (1.0, c(0.6, 0.15, 0.15))],
        Pattern::Square => vec![
            (0.0, c(1.0, 0.0, 0.0)),
            (1.0, c(0.0, 1.0, 0.0)),
            (2.0, c(0.0, 0.0, 1.0)),
            (3.0, c(1.0, 1.0, 0.0)),
        ],
        Pattern::Triangular => vec![
            (0.0, c(1.0, 0.0, 0.0)),
            (1.0, c(0.0, 1.0, 0.0)),
            (2.0, c(0.0, 0.0, 1.0)),
            (3.0, c(1.0, 1.0, 0.0)),
            (4.0, c(0.0, 1.0, 1.0)),
            (5.0, c(1.0, 0.0, 1.0)),
        ],
        _ => vec![(0.0, Color::BLACK), (1.0, c(1.0, 1.0, 1.0))],
    }
}

#[cfg(test)]
mod tests {
    use super::pavement_corner;

    #[test]
    fn pavement_corners_read_as_povray_reads_them() {
        // Measured with POV-Ray 3.7 on the L-tromino.
        for (value, exterior) in [
            (0.0, 0),
            (1.99, 1),
            (-0.5, 0),
            (-1.5, 0),
            (-1.0, 0),
            (-2.0, 2),
            (-5.0, 2),
            (4.0, 1),
            (257.0, 1),
            (300.0, 2),
            (4_294_967_297.0, 0),
            (f64::NAN, 0),
        ] {
            assert_eq!(pavement_corner(value, 3), exterior, "exterior {value}");
        }
        for (value, form) in [(3.5, 3), (7.0, 3), (-1.0, 3), (-3.0, 1), (259.0, 3)] {
            assert_eq!(pavement_corner(value, 4), form, "form {value}");
        }
    }
}
