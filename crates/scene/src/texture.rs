//! Textures: pigment, normal, finish, and the patterns and maps they use.
//!
//! ```pov
//! texture {
//!   pigment { checker color Red color White scale 2 }
//!   normal  { bumps 0.4 scale 0.2 }
//!   finish  { ambient 0.1 diffuse 0.6 phong 1 reflection { 0.1 0.5 fresnel } }
//! }
//! ```

use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;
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
                p.map.transform(m);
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
                for (_, t) in p.map.make_mut() {
                    t.set_uv_mapping();
                }
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PatternedTexture {
    pub pattern: PatternSpec,
    /// Shared with the declared texture or map it came from (see
    /// [`SharedMap`]).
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

/// The entries of a pigment, normal, texture or density map, `(value,
/// entry)` in ascending value order. A use of a declared value
/// (`pigment { P }`, `pigment_map { M }`) shares its map instead of
/// copying the tree below it, so a chain of declarations that each use the
/// one before costs linear time, not quadratic.
///
/// A transform moves every entry of a map. Applied to the entries of a
/// shared map it would copy the map, and the maps below it, each level of
/// a chain of declared, transformed values (`#declare P = pigment {
/// checker pigment { P } pigment { rgb 0 } scale 1.001 }`) copying all
/// the levels below again. So a shared map keeps the transforms given to
/// it since it was shared, composed into one (`moved`), and the entries
/// take it only when they are read: the renderer prepares a map's entries
/// moved by it ([`SharedMap::moved`]), and [`SharedMap::make_mut`]
/// applies it before it lets an entry change. A map held only here, with
/// nothing kept, takes a transform at once, as an entry's own transforms
/// would (no copy; its entries' transforms compose in scene order).
#[derive(Clone, PartialEq)]
pub struct SharedMap<T> {
    entries: Arc<Vec<(f64, T)>>,
    /// `world_from_map`: the transforms not yet applied to the entries,
    /// the latest outermost.
    moved: Option<Box<DAffine3>>,
}

thread_local! {
    /// While [`debug_shared_once`] runs on this thread: the shared maps
    /// its `Debug` text has printed, by address, each with its ordinal.
    static PRINTED: RefCell<Option<HashMap<usize, usize>>> = const { RefCell::new(None) };
}

/// Runs `f` (which formats values with `Debug`) so that a shared map met
/// again prints as `same_as: K`, the ordinal of its first print, instead of
/// its entries once more. A map used twice at each of 40 levels prints in
/// 40 steps, not 2^40. The text depends only on which maps the scene
/// shares, not on addresses, so it is the same on every run and machine
/// (the render farm's scene checksum relies on that).
pub fn debug_shared_once<R>(f: impl FnOnce() -> R) -> R {
    struct Reset(Option<HashMap<usize, usize>>);
    impl Drop for Reset {
        fn drop(&mut self) {
            let old = self.0.take();
            PRINTED.with(|p| *p.borrow_mut() = old);
        }
    }
    let outer = PRINTED.with(|p| p.borrow_mut().replace(HashMap::new()));
    let _reset = Reset(outer);
    f()
}

impl<T: fmt::Debug> fmt::Debug for SharedMap<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let address = Arc::as_ptr(&self.entries) as usize;
        let again = PRINTED.with(|p| {
            let mut p = p.borrow_mut();
            let printed = p.as_mut()?;
            let next = printed.len();
            match printed.entry(address) {
                std::collections::hash_map::Entry::Occupied(e) => Some(*e.get()),
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(next);
                    None
                }
            }
        });
        let mut s = f.debug_struct("SharedMap");
        match again {
            Some(k) => s.field("same_as", &k),
            None => s.field("entries", &self.entries),
        };
        s.field("moved", &self.moved).finish()
    }
}

/// A map entry: what a transform of its map moves.
pub trait MapEntry: Clone {
    fn transform(&mut self, m: &DAffine3);
}

impl MapEntry for Pigment {
    fn transform(&mut self, m: &DAffine3) {
        Pigment::transform(self, m)
    }
}

impl MapEntry for Normal {
    fn transform(&mut self, m: &DAffine3) {
        Normal::transform(self, m)
    }
}

impl MapEntry for Texture {
    fn transform(&mut self, m: &DAffine3) {
        Texture::transform(self, m)
    }
}

impl<T> From<Vec<(f64, T)>> for SharedMap<T> {
    fn from(entries: Vec<(f64, T)>) -> Self {
        SharedMap {
            entries: Arc::new(entries),
            moved: None,
        }
    }
}

impl<T> SharedMap<T> {
    /// The entries as they are stored, without the transform [`moved`]
    /// still holds: for what a transform does not change (colours,
    /// finishes, depth). Whoever places an entry applies `moved` to it.
    ///
    /// [`moved`]: SharedMap::moved
    pub fn entries(&self) -> &[(f64, T)] {
        &self.entries
    }

    /// The transform still to be applied to every entry (`world_from_map`;
    /// `None` for none).
    pub fn moved(&self) -> Option<&DAffine3> {
        self.moved.as_deref()
    }

    /// The shared entries themselves, for identity: every map that shares
    /// them has the same address here, whatever its `moved`.
    pub fn shared(&self) -> &Arc<Vec<(f64, T)>> {
        &self.entries
    }
}

impl<T: MapEntry> SharedMap<T> {
    /// Moves every entry by `m` (after the transforms given before).
    pub fn transform(&mut self, m: &DAffine3) {
        match (&mut self.moved, Arc::get_mut(&mut self.entries)) {
            (None, Some(entries)) => {
                for (_, e) in entries {
                    e.transform(m);
                }
            }
            (Some(moved), _) => **moved = *m * **moved,
            (None, None) => self.moved = Some(Box::new(*m)),
        }
    }

    /// The entries to change, copied first if they are shared, with the
    /// transform `moved` held applied to them.
    pub fn make_mut(&mut self) -> &mut Vec<(f64, T)> {
        let entries = Arc::make_mut(&mut self.entries);
        if let Some(m) = self.moved.take() {
            for (_, e) in entries.iter_mut() {
                e.transform(&m);
            }
        }
        entries
    }
}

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
                map.transform(m);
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
            for (_, n) in map.make_mut() {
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
                map.transform(m);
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
pub(crate) mod tests {
    use super::*;

    /// A checker pigment of `a` and `b` (also the depth tests' builder).
    pub(crate) fn checker(a: Pigment, b: Pigment) -> Pigment {
        Pigment {
            kind: PigmentKind::PigmentMapped {
                pattern: Box::new(PatternSpec::new(Pattern::Checker)),
                map: vec![(0.0, a), (1.0, b)].into(),
            },
            ..Pigment::default()
        }
    }

    fn map_of(p: &Pigment) -> &SharedMap<Pigment> {
        match &p.kind {
            PigmentKind::PigmentMapped { map, .. } => map,
            _ => panic!("not a pigment map"),
        }
    }

    #[test]
    fn debug_text_prints_each_shared_map_once() {
        // Each level uses the one below twice: 2^40 paths, 40 maps; every
        // level but the lowest (two plain colours) meets its map again.
        let mut p = Pigment::solid(Color::WHITE);
        for _ in 0..40 {
            p = checker(p.clone(), p);
        }
        let text = debug_shared_once(|| format!("{p:?}"));
        assert_eq!(text.matches("same_as").count(), 39);
        // About 1.4 KB a level: linear in the depth, where 2^40 paths would
        // never finish.
        assert!(text.len() < 40 * 2_000, "{} bytes", text.len());
        // The same text again (ordinals, not addresses), and the ordinary
        // text outside debug_shared_once.
        assert_eq!(debug_shared_once(|| format!("{p:?}")), text);
        let small = checker(Pigment::solid(Color::WHITE), Pigment::default());
        assert!(!format!("{small:?}").contains("same_as"));
    }

    #[test]
    fn a_transformed_chain_shares_every_level() {
        // `#declare Q = pigment { checker pigment { Q } pigment { rgb 0 }
        // scale 1.001 }` 6000 times: each level's transform moves the
        // shared level below without copying it (which copied all the
        // levels below again, quadratic in the chain).
        let scale = DAffine3::from_scale(DVec3::splat(1.001));
        let mut declared = Pigment::solid(Color::WHITE);
        for level in 0..6000 {
            let mut q = checker(declared.clone(), Pigment::solid(Color::BLACK));
            q.transform(&scale);
            let below = &map_of(&q).entries()[0].1;
            if level > 0 {
                let (old, new) = (map_of(&declared), map_of(below));
                assert!(Arc::ptr_eq(old.shared(), new.shared()), "level {level}");
                assert_eq!(old.moved(), None);
                assert_eq!(new.moved(), Some(&scale));
                assert_eq!(
                    below.transform.world_from_local,
                    scale * declared.transform.world_from_local
                );
            }
            declared = q;
        }
        // Freeing the chain recurses; keep it off the test thread's stack.
        std::mem::forget(declared);
    }

    #[test]
    fn a_map_held_once_takes_a_transform_at_once() {
        let mut p = checker(Pigment::solid(Color::WHITE), Pigment::solid(Color::BLACK));
        let m = DAffine3::from_translation(DVec3::X);
        p.transform(&m);
        let map = map_of(&p);
        assert_eq!(map.moved(), None);
        assert_eq!(map.entries()[1].1.transform.world_from_local, m);
    }

    #[test]
    fn moved_transforms_compose_and_are_applied_before_a_change() {
        let inner = checker(Pigment::solid(Color::WHITE), Pigment::solid(Color::BLACK));
        let mut p = inner.clone();
        let (a, b) = (
            DAffine3::from_rotation_y(0.5),
            DAffine3::from_translation(DVec3::new(1.0, 2.0, 3.0)),
        );
        p.transform(&a);
        p.transform(&b);
        let PigmentKind::PigmentMapped { map, .. } = &mut p.kind else {
            unreachable!()
        };
        assert_eq!(map.moved(), Some(&(b * a)));
        // A change copies the shared entries and moves them first; the
        // declared value keeps its own.
        map.make_mut()[0].1.quick_color = Some(Color::WHITE);
        assert_eq!(map.moved(), None);
        assert_eq!(map.entries()[0].1.transform.world_from_local, b * a);
        assert_eq!(map_of(&inner).entries()[0].1.transform, Transform::IDENTITY);
        assert_eq!(map_of(&inner).entries()[0].1.quick_color, None);
    }

    #[test]
    fn uv_mapping_a_texture_moves_its_shared_map_first() {
        // `texture { T scale 2 uv_mapping }` with T declared: the scale
        // moves T's map entries, then uv_mapping fixes their pigments (a
        // later transform, the object's, no longer moves them).
        let plain = |c| {
            Texture::Plain(Box::new(PlainTexture {
                pigment: checker(Pigment::solid(c), Pigment::solid(Color::BLACK)),
                ..PlainTexture::default()
            }))
        };
        let declared = Texture::Patterned(Box::new(PatternedTexture {
            pattern: PatternSpec::new(Pattern::Checker),
            map: vec![(0.0, plain(Color::WHITE)), (1.0, plain(Color::BLACK))].into(),
            uv_mapping: false,
        }));
        let mut t = declared.clone();
        let (scale, object) = (
            DAffine3::from_scale(DVec3::splat(2.0)),
            DAffine3::from_translation(DVec3::X),
        );
        t.transform(&scale);
        t.set_uv_mapping();
        t.transform(&object);
        let Texture::Patterned(p) = &t else {
            unreachable!()
        };
        assert_eq!(p.pattern.transform.world_from_local, scale);
        for (_, e) in p.map.entries() {
            let Texture::Plain(e) = e else { unreachable!() };
            assert!(e.pigment.uv_mapping);
            assert_eq!(e.pigment.transform.world_from_local, scale);
        }
        let Texture::Patterned(d) = &declared else {
            unreachable!()
        };
        assert!(!d.uv_mapping && d.map.moved().is_none());
    }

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
