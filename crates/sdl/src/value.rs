//! Values an identifier can hold (`#declare X = ...`) and numeric values
//! with POV-Ray's promotion rules: a float promotes to a vector of any size
//! by copying itself into every component; a shorter vector promotes to a
//! longer one by padding with zeros. Colours are five-component vectors
//! (red, green, blue, filter, transmit).

use std::cell::RefCell;
use std::rc::Rc;

use scene::{
    Camera, Color, ColorMap, DAffine3, DVec3, Finish, Fog, Interior, LightSource, Normal, Object,
    Pigment, Rainbow, SharedMap, SkySphere, Texture,
};

use crate::lexer::Sym;
use crate::source::Span;

/// A float or a 2- to 5-component vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Num {
    Float(f64),
    Vec(u8, [f64; 5]),
}

impl Num {
    pub fn vec3(v: DVec3) -> Num {
        Num::Vec(3, [v.x, v.y, v.z, 0.0, 0.0])
    }

    pub fn color(c: Color) -> Num {
        Num::Vec(5, [c.r, c.g, c.b, c.f, c.t])
    }

    /// Components after promotion to `n` components.
    ///
    /// Written as fixed five-component loops, which compile to selects:
    /// a copy of a slice of variable length was a call to `memcpy` for
    /// every colour read.
    pub fn components(self, n: usize) -> [f64; 5] {
        let mut out = [0.0; 5];
        match self {
            Num::Float(f) => {
                // A float fills only the components asked for: `rgb 0.8` has
                // no filter or transmit, `color 0.8` (five) sets all of them.
                for (i, x) in out.iter_mut().enumerate() {
                    if i < n {
                        *x = f;
                    }
                }
            }
            Num::Vec(k, v) => {
                let m = n.min(k as usize);
                for (i, x) in out.iter_mut().enumerate() {
                    if i < m {
                        *x = v[i];
                    }
                }
            }
        }
        out
    }

    pub fn size(self) -> usize {
        match self {
            Num::Float(_) => 1,
            Num::Vec(n, _) => n as usize,
        }
    }

    pub fn to_vec3(self) -> DVec3 {
        let c = self.components(3);
        DVec3::new(c[0], c[1], c[2])
    }

    pub fn to_color(self) -> Color {
        let c = self.components(5);
        Color::rgbft(c[0], c[1], c[2], c[3], c[4])
    }

    /// Applies `f` component-wise after promoting both to the larger size.
    /// Two floats, the common case, take no call.
    #[inline]
    pub fn zip(self, o: Num, mut f: impl FnMut(f64, f64) -> f64) -> Num {
        match (self, o) {
            (Num::Float(a), Num::Float(b)) => Num::Float(f(a, b)),
            _ => self.zip_vectors(o, f),
        }
    }

    #[inline(never)]
    fn zip_vectors(self, o: Num, mut f: impl FnMut(f64, f64) -> f64) -> Num {
        let n = self.size().max(o.size());
        let a = self.components(n);
        let b = o.components(n);
        let mut out = [0.0; 5];
        for i in 0..n {
            out[i] = f(a[i], b[i]);
        }
        Num::Vec(n as u8, out)
    }

    pub fn map(self, f: impl Fn(f64) -> f64) -> Num {
        match self {
            Num::Float(a) => Num::Float(f(a)),
            Num::Vec(n, mut v) => {
                for x in v.iter_mut().take(n as usize) {
                    *x = f(*x);
                }
                Num::Vec(n, v)
            }
        }
    }
}

/// An array value (`array[3][2]`); elements start undefined.
#[derive(Clone, Debug)]
pub struct Array {
    pub dims: Vec<usize>,
    pub data: Vec<Option<Value>>,
}

/// A `#macro` definition: its body is replayed from tokens.
#[derive(Debug)]
pub struct Macro {
    pub name: Sym,
    /// Parameter names; `true` when declared `optional`.
    pub params: Vec<(Sym, bool)>,
    /// Lexed on the first call: most macros of the standard includes are
    /// never called, and lexing without interning is what the `#macro`
    /// directive pays to find the `#end`.
    pub body: std::cell::RefCell<MacroBody>,
    pub span: Span,
}

/// Where a macro's tokens come from.
#[derive(Debug)]
pub enum MacroBody {
    /// Not called yet: the body is `text[start..end]` of file `file`, in
    /// bytes (from its first token to the `#end`), already scanned without
    /// error when the macro was defined.
    Text {
        text: std::sync::Arc<str>,
        file: crate::source::FileId,
        start: usize,
        end: usize,
    },
    /// `toks[start..end]`: the body's own tokens, or for a macro defined
    /// inside another macro's body, a slice of that body.
    Tokens {
        toks: Rc<[crate::lexer::Token]>,
        start: usize,
        end: usize,
    },
}

/// `spline { }` values are the function crate's splines, so a spline
/// function (`function { spline { } }`) evaluates the same points.
pub use scene::function::{Spline, SplineKind};

/// An object value as the parser carries it: the scene object (absent for a
/// bare light) plus any light sources inside it, which move with it.
#[derive(Clone, Debug)]
pub struct Obj {
    pub object: Option<Object>,
    pub lights: Vec<LightSource>,
}

impl Obj {
    pub fn transform(&mut self, m: &DAffine3) {
        if let Some(o) = &mut self.object {
            o.transform(m);
        }
        for l in &mut self.lights {
            l.transform(m);
        }
    }
}

/// `material { texture interior }`.
#[derive(Clone, Debug, Default)]
pub struct Material {
    pub texture: Option<Texture>,
    pub interior_texture: Option<Texture>,
    pub interior: Option<Interior>,
}

/// An open `#fopen` file.
#[derive(Debug)]
pub struct FileHandle {
    pub path: std::path::PathBuf,
    pub write: Option<crate::outfile::OutFile>,
    /// Remaining text of a file opened for reading, and the read offset.
    pub text: String,
    pub pos: usize,
}

#[derive(Clone, Debug)]
pub enum Value {
    Num(Num),
    Str(Rc<str>),
    Array(Rc<Array>),
    Object(Rc<Obj>),
    Texture(Rc<Texture>),
    Pigment(Rc<Pigment>),
    Normal(Rc<Normal>),
    /// Shared with the textures that use it (`PlainTexture::finish`).
    Finish(std::sync::Arc<Finish>),
    Interior(Rc<Interior>),
    Media(Rc<scene::Media>),
    /// `density { }`: kept as a pigment whose grey level is the density.
    Density(Rc<Pigment>),
    DensityMap(SharedMap<Pigment>),
    Material(Rc<Material>),
    Camera(Rc<Camera>),
    /// Boxed: a 96-byte matrix would make every value (and every symbol
    /// table slot, and every move of a value) twice as big.
    Transform(Rc<DAffine3>),
    ColorMap(Rc<ColorMap>),
    /// Maps are shared with the scene values that use them (`SharedMap`).
    PigmentMap(SharedMap<Pigment>),
    NormalMap(SharedMap<Normal>),
    TextureMap(SharedMap<Texture>),
    SlopeMap(Rc<Vec<(f64, (f64, f64))>>),
    Spline(Rc<Spline>),
    Function(Rc<scene::function::Function>),
    Fog(Rc<Fog>),
    Rainbow(Rc<Rainbow>),
    SkySphere(Rc<SkySphere>),
    Macro(Rc<Macro>),
    File(Rc<RefCell<FileHandle>>),
    /// A by-reference macro parameter: the caller's identifier in the
    /// symbol table at that depth, or with an element index (row-major)
    /// one element of the caller's array (`M(A[1])`).
    Alias(usize, Sym, Option<usize>),
    /// A value of a feature strahl parses but does not model (media,
    /// density, photons blocks, ...); using it is allowed and does nothing.
    Unsupported(&'static str),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Num(Num::Float(_)) => "float",
            Value::Num(Num::Vec(5, _)) => "color",
            Value::Num(Num::Vec(..)) => "vector",
            Value::Str(_) => "string",
            Value::Array(_) => "array",
            Value::Object(_) => "object",
            Value::Texture(_) => "texture",
            Value::Pigment(_) => "pigment",
            Value::Normal(_) => "normal",
            Value::Finish(_) => "finish",
            Value::Interior(_) => "interior",
            Value::Media(_) => "media",
            Value::Density(_) => "density",
            Value::DensityMap(_) => "density_map",
            Value::Material(_) => "material",
            Value::Camera(_) => "camera",
            Value::Transform(_) => "transform",
            Value::ColorMap(_) => "color_map",
            Value::PigmentMap(_) => "pigment_map",
            Value::NormalMap(_) => "normal_map",
            Value::TextureMap(_) => "texture_map",
            Value::SlopeMap(_) => "slope_map",
            Value::Spline(_) => "spline",
            Value::Function(_) => "function",
            Value::Fog(_) => "fog",
            Value::Rainbow(_) => "rainbow",
            Value::SkySphere(_) => "sky_sphere",
            Value::Macro(_) => "macro",
            Value::File(_) => "file",
            Value::Alias(..) => "reference",
            Value::Unsupported(n) => n,
        }
    }

    /// Rough heap size, for the memory budget.
    pub fn approx_size(&self) -> u64 {
        match self {
            Value::Str(s) => s.len() as u64 + 16,
            Value::Array(a) => a.data.len() as u64 * 48,
            _ => 48,
        }
    }
}

/// Rough bytes of a deep copy of an object value, charged to the memory
/// budget when a declared object is copied (`object { Ident }`): a loop
/// that keeps copying a large CSG or mesh must hit the budget, not the
/// machine's memory.
pub fn object_cost(o: &Obj) -> u64 {
    o.object.as_ref().map_or(0, scene_object_cost) + 128 * o.lights.len() as u64
}

fn scene_object_cost(o: &scene::Object) -> u64 {
    let children: u64 = o
        .bounded_by
        .iter()
        .chain(&o.clipped_by)
        .map(scene_object_cost)
        .sum();
    let shape = match &o.shape {
        scene::Shape::Union(c)
        | scene::Shape::Merge(c)
        | scene::Shape::Intersection(c)
        | scene::Shape::Difference(c) => c.iter().map(scene_object_cost).sum(),
        scene::Shape::Mesh(m) => {
            24 * (m.vertices.len() + m.normals.len()) as u64
                + 16 * m.uvs.len() as u64
                + 48 * m.faces.len() as u64
                + TEXTURE_COST * m.textures.len() as u64
        }
        scene::Shape::Blob(b) => {
            (std::mem::size_of::<scene::BlobComponent>() * b.components.len()) as u64
        }
        scene::Shape::Polygon { points } => 24 * points.len() as u64,
        scene::Shape::Lathe(l) => 16 * l.points.len() as u64,
        scene::Shape::Prism(p) => 16 * p.points.len() as u64,
        scene::Shape::Sor(s) => 16 * s.points.len() as u64,
        scene::Shape::SphereSweep(s) => 32 * s.spheres.len() as u64,
        _ => 0,
    };
    let own = std::mem::size_of::<scene::Object>() as u64
        + TEXTURE_COST * (u64::from(o.texture.is_some()) + u64::from(o.interior_texture.is_some()));
    own + shape + children
}

/// A texture's heap part (pattern, maps, boxed layers): measured RSS per
/// copied textured primitive was about 2 KiB.
const TEXTURE_COST: u64 = 2048;
