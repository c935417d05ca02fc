//! The scene model: plain owned data built by the `sdl` front end and read by
//! `render`. No behaviour beyond defaults and a few constructors.
//!
//! Transforms are folded eagerly: when the scene language applies `translate`,
//! `rotate`, `scale`, `matrix` or `transform` to an object, the front end
//! composes it into every primitive, texture and clipping object beneath it.
//! So every `Transform` stored here maps from that item's own space to world
//! space (`world_from_object`, `world_from_pattern`), and CSG nodes carry no
//! transform of their own.

pub mod depth;
pub mod function;
pub mod noise;
pub mod texture;

pub use glam::{DAffine3, DMat3, DVec2, DVec3};
pub use texture::*;

/// A byte range in a source file. Line and column are computed only when a
/// diagnostic is printed (see `sdl::source`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    pub file: u32,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(file: u32, start: u32, end: u32) -> Self {
        Span { file, start, end }
    }
    /// The smallest span covering both (same file assumed).
    pub fn to(self, other: Span) -> Span {
        if self.file != other.file {
            return self;
        }
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

/// A POV-Ray colour: red, green, blue, filter, transmit, in linear working space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub f: f64,
    pub t: f64,
}

impl Color {
    pub const BLACK: Color = Color {
        r: 0.0,
        g: 0.0,
        b: 0.0,
        f: 0.0,
        t: 0.0,
    };
    pub const WHITE: Color = Color {
        r: 1.0,
        g: 1.0,
        b: 1.0,
        f: 0.0,
        t: 0.0,
    };
    pub fn rgb(r: f64, g: f64, b: f64) -> Self {
        Color {
            r,
            g,
            b,
            f: 0.0,
            t: 0.0,
        }
    }
    pub fn gray(v: f64) -> Self {
        Color::rgb(v, v, v)
    }
    pub fn rgbft(r: f64, g: f64, b: f64, f: f64, t: f64) -> Self {
        Color { r, g, b, f, t }
    }
    pub fn rgb_vec(self) -> DVec3 {
        DVec3::new(self.r, self.g, self.b)
    }
    pub fn scale(self, k: f64) -> Self {
        Color {
            r: self.r * k,
            g: self.g * k,
            b: self.b * k,
            f: self.f * k,
            t: self.t * k,
        }
    }
    pub fn add(self, o: Color) -> Self {
        Color {
            r: self.r + o.r,
            g: self.g + o.g,
            b: self.b + o.b,
            f: self.f + o.f,
            t: self.t + o.t,
        }
    }
    /// Linear interpolation of all five channels.
    pub fn lerp(self, o: Color, k: f64) -> Self {
        self.scale(1.0 - k).add(o.scale(k))
    }
}

/// An affine transform from an item's own space to world space. `None`-like
/// identity is represented by `DAffine3::IDENTITY`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub world_from_local: DAffine3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            world_from_local: DAffine3::IDENTITY,
        }
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        world_from_local: DAffine3::IDENTITY,
    };
    pub fn new(m: DAffine3) -> Self {
        Transform {
            world_from_local: m,
        }
    }
    /// Applies `outer` after `self` (as a later `translate` in the scene does).
    pub fn then(self, outer: &DAffine3) -> Self {
        Transform {
            world_from_local: *outer * self.world_from_local,
        }
    }
    pub fn is_identity(&self) -> bool {
        self.world_from_local == DAffine3::IDENTITY
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct GlobalSettings {
    /// `assumed_gamma`; `None` when the scene does not set it.
    pub assumed_gamma: Option<f64>,
    pub max_trace_level: u32,
    pub adc_bailout: f64,
    pub ambient_light: Color,
    pub irid_wavelength: Color,
    pub number_of_waves: u32,
    pub noise_generator: u32,
    pub charset_utf8: bool,
    /// `radiosity { }`; `None` when the scene has none (docs/radiosity.md).
    pub radiosity: Option<Radiosity>,
}

/// `global_settings { radiosity { } }` (docs/radiosity.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Radiosity {
    pub adc_bailout: f64,
    pub always_sample: bool,
    pub brightness: f64,
    pub count: u32,
    pub error_bound: f64,
    pub gray_threshold: f64,
    pub low_error_factor: f64,
    pub max_sample: f64,
    pub maximum_reuse: f64,
    pub minimum_reuse: f64,
    pub nearest_count: u32,
    pub pretrace_start: f64,
    pub pretrace_end: f64,
    pub recursion_limit: u32,
    /// `media on`: gather rays see media.
    pub media: bool,
    /// `normal on`: gathering uses perturbed normals.
    pub normal: bool,
}

impl Default for Radiosity {
    fn default() -> Self {
        Radiosity {
            adc_bailout: 0.01,
            always_sample: false,
            brightness: 1.0,
            count: 35,
            error_bound: 1.8,
            gray_threshold: 0.0,
            low_error_factor: 0.5,
            max_sample: -1.0,
            maximum_reuse: 0.2,
            minimum_reuse: 0.015,
            nearest_count: 5,
            pretrace_start: 0.08,
            pretrace_end: 0.04,
            recursion_limit: 2,
            media: false,
            normal: false,
        }
    }
}

impl Default for GlobalSettings {
    fn default() -> Self {
        GlobalSettings {
            assumed_gamma: None,
            max_trace_level: 5,
            adc_bailout: 1.0 / 255.0,
            ambient_light: Color::WHITE,
            irid_wavelength: Color::rgb(0.70, 0.52, 0.48),
            number_of_waves: 10,
            noise_generator: 2,
            charset_utf8: false,
            radiosity: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CameraKind {
    #[default]
    Perspective,
    Orthographic,
    Fisheye,
    UltraWideAngle,
    Omnimax,
    Panoramic,
    Cylinder(u8),
    Spherical,
    /// `mesh_camera { }`: the rays come from the faces in `Camera::mesh`.
    Mesh,
}

/// `mesh_camera { rays_per_pixel distribution [max_distance] mesh { } ... }`
/// with the meshes in world space.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MeshCamera {
    pub rays_per_pixel: u32,
    pub distribution: u32,
    pub max_distance: f64,
    pub meshes: Vec<Mesh>,
    /// `smooth`: interpolate the vertex normals (distribution 3).
    pub smooth: bool,
}

/// The camera after all its modifiers were applied in scene order: the
/// vectors are final and in world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub kind: CameraKind,
    pub location: DVec3,
    pub direction: DVec3,
    pub right: DVec3,
    pub up: DVec3,
    pub sky: DVec3,
    /// Horizontal field of view in degrees when `angle` was given.
    pub angle: Option<f64>,
    /// Second angle (vertical) for spherical cameras.
    pub v_angle: Option<f64>,
    pub aperture: f64,
    pub blur_samples: (u32, u32),
    pub focal_point: DVec3,
    pub confidence: f64,
    pub variance: f64,
    /// The last `look_at` point (POV-Ray's default is `<0,0,1>`); an
    /// orthographic camera with `angle` sizes its view by the distance to it.
    pub look_at: DVec3,
    /// `normal { }`: perturbs the camera rays.
    pub normal: Option<Normal>,
    pub mesh: Option<MeshCamera>,
    pub span: Span,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            kind: CameraKind::Perspective,
            location: DVec3::ZERO,
            direction: DVec3::Z,
            right: DVec3::new(1.33, 0.0, 0.0),
            up: DVec3::Y,
            sky: DVec3::Y,
            angle: None,
            v_angle: None,
            aperture: 0.0,
            blur_samples: (0, 0),
            focal_point: DVec3::new(0.0, 0.0, 1.0),
            confidence: 0.9,
            variance: 1.0 / 128.0,
            look_at: DVec3::Z,
            normal: None,
            mesh: None,
            span: Span::default(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LightKind {
    #[default]
    Point,
    Spot,
    Cylinder,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    pub axis1: DVec3,
    pub axis2: DVec3,
    pub size1: u32,
    pub size2: u32,
    /// `adaptive N`; `None` samples the whole array.
    pub adaptive: Option<u32>,
    pub jitter: bool,
    pub circular: bool,
    pub orient: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LightSource {
    pub location: DVec3,
    pub color: Color,
    pub kind: LightKind,
    pub point_at: DVec3,
    /// Spot/cylinder cone angles in degrees (`radius`, `falloff`).
    pub radius: f64,
    pub falloff: f64,
    pub tightness: f64,
    pub parallel: bool,
    pub shadowless: bool,
    pub fade_distance: Option<f64>,
    pub fade_power: Option<f64>,
    pub area: Option<AreaLight>,
    pub looks_like: Option<Box<Object>>,
    pub projected_through: Option<Box<Object>>,
    pub media_interaction: bool,
    pub media_attenuation: bool,
    /// The innermost `light_group` the light belongs to: it lights only the
    /// objects of that group (and of groups nested in it). `None`: a global
    /// light.
    pub light_group: Option<u32>,
    pub span: Span,
}

impl Default for LightSource {
    fn default() -> Self {
        LightSource {
            location: DVec3::ZERO,
            color: Color::WHITE,
            kind: LightKind::Point,
            point_at: DVec3::new(0.0, 0.0, 1.0),
            radius: 30.0,
            falloff: 45.0,
            tightness: 0.0,
            parallel: false,
            shadowless: false,
            fade_distance: None,
            fade_power: None,
            area: None,
            looks_like: None,
            projected_through: None,
            media_interaction: true,
            media_attenuation: false,
            light_group: None,
            span: Span::default(),
        }
    }
}

impl LightSource {
    /// Applies a transform to the light's position and direction vectors.
    pub fn transform(&mut self, m: &DAffine3) {
        self.location = m.transform_point3(self.location);
        self.point_at = m.transform_point3(self.point_at);
        if let Some(a) = &mut self.area {
            a.axis1 = m.transform_vector3(a.axis1);
            a.axis2 = m.transform_vector3(a.axis2);
        }
        if let Some(o) = &mut self.looks_like {
            o.transform(m);
        }
        if let Some(o) = &mut self.projected_through {
            o.transform(m);
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObjectFlags {
    pub no_shadow: bool,
    pub no_image: bool,
    pub no_reflection: bool,
    /// `no_radiosity`: invisible to radiosity's gathering rays.
    pub no_radiosity: bool,
    pub hollow: Option<bool>,
    pub double_illuminate: bool,
    /// `inverse`: inside and outside swap.
    pub inverse: bool,
    pub sturm: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Sphere {
        center: DVec3,
        radius: f64,
    },
    /// `plane { normal, distance }`: the points p with normal·p = distance,
    /// inside on the side opposite the normal.
    Plane {
        normal: DVec3,
        distance: f64,
    },
    Box {
        corner1: DVec3,
        corner2: DVec3,
    },
    Cylinder {
        base: DVec3,
        cap: DVec3,
        radius: f64,
        open: bool,
    },
    Cone {
        base: DVec3,
        base_radius: f64,
        cap: DVec3,
        cap_radius: f64,
        open: bool,
    },
    /// Torus around the y axis.
    Torus {
        major: f64,
        minor: f64,
    },
    Disc {
        center: DVec3,
        normal: DVec3,
        radius: f64,
        hole_radius: f64,
    },
    Triangle {
        p: [DVec3; 3],
    },
    /// The normals are boxed: they would make every `Shape`, and so every
    /// `Object` the parser moves, 64 bytes larger.
    SmoothTriangle {
        p: [DVec3; 3],
        n: Box<[DVec3; 3]>,
    },
    /// Closed polygons in one plane; each sub-polygon is a closed point list.
    Polygon {
        points: Vec<DVec3>,
    },
    Mesh(Box<Mesh>),
    Lathe(Box<Lathe>),
    Prism(Box<Prism>),
    Sor(Box<Sor>),
    /// `superellipsoid { <e, n> }`.
    Superellipsoid {
        e: f64,
        n: f64,
    },
    Blob(Box<Blob>),
    HeightField(Box<HeightField>),
    Text(Box<Text>),
    JuliaFractal(Box<JuliaFractal>),
    Isosurface(Box<Isosurface>),
    Parametric(Box<Parametric>),
    /// `poly`, `cubic`, `quartic` and `quadric`: the zero set of a polynomial
    /// in x, y, z.
    Poly(Box<Poly>),
    BicubicPatch(Box<BicubicPatch>),
    SphereSweep(Box<SphereSweep>),
    /// `ovus { bottom_radius, top_radius }`.
    Ovus {
        bottom_radius: f64,
        top_radius: f64,
    },
    Lemon(Box<Lemon>),
    Union(Vec<Object>),
    Merge(Vec<Object>),
    Intersection(Vec<Object>),
    Difference(Vec<Object>),
    /// A shape the front end parsed but `render` cannot draw yet; it renders
    /// as nothing. The front end has already warned.
    Unsupported(&'static str),
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    pub vertices: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub uvs: Vec<DVec2>,
    pub textures: Vec<Texture>,
    pub faces: Vec<MeshFace>,
    pub inside_vector: Option<DVec3>,
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct MeshFace {
    pub v: [u32; 3],
    pub n: Option<[u32; 3]>,
    pub uv: Option<[u32; 3]>,
    /// Index into `Mesh::textures`, or up to three for per-vertex textures.
    pub tex: Option<[u32; 3]>,
}

/// The curve kinds of `lathe` and `prism`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SplineKind {
    #[default]
    Linear,
    Quadratic,
    Cubic,
    Bezier,
}

/// `lathe { [SPLINE] n, <r, y>... }`: a 2-D curve turned around the y axis.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Lathe {
    pub spline: SplineKind,
    pub points: Vec<DVec2>,
}

/// `prism { [SPLINE] [SWEEP] h1, h2, n, <x, z>... [open] }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Prism {
    pub spline: SplineKind,
    /// `conic_sweep`: the curves scale with y from the origin.
    pub conic: bool,
    pub height1: f64,
    pub height2: f64,
    pub points: Vec<DVec2>,
    pub open: bool,
}

/// `sor { n, <r, y>... [open] }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sor {
    pub points: Vec<DVec2>,
    pub open: bool,
}

/// `blob { threshold T sphere {..} cylinder {..} ... }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Blob {
    pub threshold: f64,
    pub components: Vec<BlobComponent>,
    /// Component textures, by component index (empty when no component
    /// has one; `None`: the blob's texture). Where the surface is, each
    /// texture is shaded and weighted by its component's share of the
    /// field there (docs/shapes.md, measured).
    pub textures: Vec<Option<Texture>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct BlobComponent {
    /// A sphere has `a == b`.
    pub a: DVec3,
    pub b: DVec3,
    pub radius: f64,
    pub strength: f64,
    /// Maps the component's own space into the blob's.
    pub blob_from_component: DAffine3,
}

#[derive(Clone, Debug, PartialEq)]
pub enum HeightFieldSource {
    /// An image file, already resolved on the include path.
    Image(String),
    /// `function W, H { f(x, y, z) }`, sampled at x, y in [0, 1].
    Function {
        width: u32,
        height: u32,
        function: function::Function,
    },
}

/// `height_field { png "f.png" [smooth] [water_level W] }`: the unit box,
/// heights along y.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightField {
    pub source: HeightFieldSource,
    pub smooth: bool,
    pub water_level: f64,
}

/// `text { ttf "font.ttf" "string" thickness, <offset> }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Text {
    /// The font file, resolved on the include path.
    pub font: String,
    pub string: String,
    pub thickness: f64,
    pub offset: DVec3,
}

#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum JuliaFunction {
    #[default]
    Sqr,
    Cube,
    Exp,
    Reciprocal,
    Sin,
    Asin,
    Sinh,
    Asinh,
    Cos,
    Acos,
    Cosh,
    Acosh,
    Tan,
    Atan,
    Tanh,
    Atanh,
    Ln,
    Pwr(f64, f64),
}

/// `julia_fractal { <c4> [quaternion|hypercomplex] [FUNCTION] max_iteration N
/// precision P slice <n4>, d }`.
#[derive(Clone, Debug, PartialEq)]
pub struct JuliaFractal {
    pub c: [f64; 4],
    pub hypercomplex: bool,
    pub function: JuliaFunction,
    pub max_iteration: u32,
    pub precision: f64,
    pub slice: [f64; 4],
    pub slice_distance: f64,
}

/// The region an isosurface or parametric lives in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContainedBy {
    Box { corner1: DVec3, corner2: DVec3 },
    Sphere { center: DVec3, radius: f64 },
}

/// `isosurface { function {..} contained_by {..} threshold T accuracy A
/// max_gradient G [evaluate a,b,c] [open] [max_trace N | all_intersections] }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Isosurface {
    pub function: function::Function,
    pub contained_by: ContainedBy,
    pub threshold: f64,
    pub accuracy: f64,
    pub max_gradient: f64,
    pub evaluate: Option<[f64; 3]>,
    pub open: bool,
    pub max_trace: u32,
    pub all_intersections: bool,
}

/// `parametric { function {x(u,v)} function {y(u,v)} function {z(u,v)}
/// <u1,v1>, <u2,v2> [contained_by {..}] [accuracy A] [precompute ..] }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Parametric {
    pub functions: [function::Function; 3],
    pub uv_min: DVec2,
    pub uv_max: DVec2,
    pub contained_by: ContainedBy,
    pub accuracy: f64,
}

/// A polynomial surface: `coefficients` in POV-Ray's `poly` order (the
/// powers of x descending, then of y, then of z).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Poly {
    pub order: u32,
    pub coefficients: Vec<f64>,
}

/// `bicubic_patch { type T [flatness F] u_steps U v_steps V <16 points> }`.
#[derive(Clone, Debug, PartialEq)]
pub struct BicubicPatch {
    pub patch_type: u32,
    pub flatness: f64,
    pub u_steps: u32,
    pub v_steps: u32,
    pub points: [DVec3; 16],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SweepKind {
    #[default]
    Linear,
    BSpline,
    CubicSpline,
}

/// `sphere_sweep { linear_spline | b_spline | cubic_spline n, <c>, r ... }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SphereSweep {
    pub kind: SweepKind,
    pub spheres: Vec<(DVec3, f64)>,
    pub tolerance: f64,
}

/// `lemon { <base>, base_radius, <cap>, cap_radius, inner_radius [open] }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lemon {
    pub base: DVec3,
    pub base_radius: f64,
    pub cap: DVec3,
    pub cap_radius: f64,
    pub inner_radius: f64,
    pub open: bool,
}

/// An object of the scene: a shape with its material, flags and modifiers.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub shape: Shape,
    /// `world_from_object` for primitives; identity for CSG nodes (their
    /// transforms were pushed into their children).
    pub transform: Transform,
    /// `None` means inherit from the enclosing CSG, else the default texture.
    pub texture: Option<Texture>,
    pub interior_texture: Option<Texture>,
    /// Boxed, as `light_group`: most objects have neither, and an
    /// `Object` is moved often while it is parsed.
    pub interior: Option<Box<Interior>>,
    pub flags: ObjectFlags,
    pub bounded_by: Vec<Object>,
    pub clipped_by: Vec<Object>,
    /// Set on a `light_group`'s object: the groups whose lights light it
    /// (objects below inherit it, an inner group's own tag wins).
    pub light_group: Option<Box<LightGroup>>,
    pub span: Span,
}

/// A `light_group`'s membership: the ids of the group and of the groups
/// enclosing it (their lights light its objects), and `global_lights`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightGroup {
    pub ids: Vec<u32>,
    pub global_lights: bool,
}

impl Object {
    pub fn new(shape: Shape, span: Span) -> Self {
        Object {
            shape,
            transform: Transform::IDENTITY,
            texture: None,
            interior_texture: None,
            interior: None,
            flags: ObjectFlags::default(),
            bounded_by: Vec::new(),
            clipped_by: Vec::new(),
            light_group: None,
            span,
        }
    }

    pub fn is_csg(&self) -> bool {
        matches!(
            self.shape,
            Shape::Union(_) | Shape::Merge(_) | Shape::Intersection(_) | Shape::Difference(_)
        )
    }

    pub fn children(&self) -> &[Object] {
        match &self.shape {
            Shape::Union(c) | Shape::Merge(c) | Shape::Intersection(c) | Shape::Difference(c) => c,
            _ => &[],
        }
    }

    /// The levels of the object tree below and including this object:
    /// 1 for a primitive, one more than its deepest child, clipping or
    /// bounding object, texture (with its maps, patterns and pattern
    /// objects), interior or function ([`depth::object_depth`]). Walks the
    /// tree with a heap stack, so any depth is safe to measure.
    pub fn depth(&self) -> usize {
        depth::object_depth(self)
    }

    /// Applies a transform after everything applied so far: to the shape
    /// (or, for CSG, to every child), its textures, and its clipping and
    /// bounding objects.
    pub fn transform(&mut self, m: &DAffine3) {
        match &mut self.shape {
            Shape::Union(c) | Shape::Merge(c) | Shape::Intersection(c) | Shape::Difference(c) => {
                for child in c {
                    child.transform(m);
                }
            }
            _ => self.transform = self.transform.then(m),
        }
        if let Shape::Blob(b) = &mut self.shape {
            for t in b.textures.iter_mut().flatten() {
                t.transform(m);
            }
        }
        if let Some(t) = &mut self.texture {
            t.transform(m);
        }
        if let Some(t) = &mut self.interior_texture {
            t.transform(m);
        }
        if let Some(i) = &mut self.interior {
            i.transform(m);
        }
        if let Shape::Mesh(mesh) = &mut self.shape {
            for t in &mut mesh.textures {
                t.transform(m);
            }
        }
        for o in self.bounded_by.iter_mut().chain(self.clipped_by.iter_mut()) {
            o.transform(m);
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Interior {
    pub ior: f64,
    pub caustics: f64,
    pub dispersion: f64,
    pub dispersion_samples: u32,
    pub fade_distance: f64,
    pub fade_power: f64,
    pub fade_color: Color,
    /// `media { }` blocks, each computed on its own and added (docs/media.md).
    pub media: Vec<Media>,
}

/// `media { }` in an interior: what the particles do to light passing
/// through the object (docs/media.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Media {
    pub method: u32,
    pub intervals: u32,
    /// `samples min, max`.
    pub samples: (u32, u32),
    /// Whether the medium says `samples`: POV-Ray samples one that does
    /// not as with `samples 10` (docs/media.md).
    pub samples_given: bool,
    pub confidence: f64,
    pub variance: f64,
    pub ratio: f64,
    pub jitter: f64,
    pub aa_level: u32,
    pub aa_threshold: f64,
    pub absorption: Color,
    pub emission: Color,
    pub scattering: Option<Scattering>,
    /// `density { }` blocks: their colours multiply. None: density 1.
    pub density: Vec<Pigment>,
}

impl Default for Media {
    fn default() -> Self {
        Media {
            method: 3,
            intervals: 1,
            samples: (1, 1),
            samples_given: false,
            confidence: 0.9,
            variance: 1.0 / 128.0,
            ratio: 0.9,
            jitter: 0.0,
            aa_level: 3,
            aa_threshold: 0.1,
            absorption: Color::BLACK,
            emission: Color::BLACK,
            scattering: None,
            density: Vec::new(),
        }
    }
}

/// `scattering { type, color eccentricity E extinction X }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scattering {
    /// 1 isotropic, 2 Mie haze, 3 Mie murky, 4 Rayleigh, 5 Henyey-Greenstein.
    pub kind: u32,
    pub color: Color,
    pub eccentricity: f64,
    pub extinction: f64,
}

impl Interior {
    /// Moves the media's density patterns with the object.
    pub fn transform(&mut self, m: &DAffine3) {
        for media in &mut self.media {
            for d in &mut media.density {
                d.transform(m);
            }
        }
    }
}

impl Default for Interior {
    fn default() -> Self {
        Interior {
            ior: 1.0,
            caustics: 0.0,
            dispersion: 1.0,
            dispersion_samples: 7,
            fade_distance: 0.0,
            fade_power: 0.0,
            fade_color: Color::BLACK,
            media: Vec::new(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fog {
    pub fog_type: u32,
    pub distance: f64,
    pub color: Color,
    pub fog_offset: f64,
    pub fog_alt: f64,
    pub up: DVec3,
    /// `turbulence <v>`: the amount; with `octaves`, `omega`, `lambda`
    /// (defaults 6, 0.5, 2) it thins the fog along each ray (docs/atmosphere.md).
    pub turbulence: Option<DVec3>,
    pub octaves: u32,
    pub omega: f64,
    pub lambda: f64,
    pub turb_depth: f64,
    pub warp: Warps,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rainbow {
    pub direction: DVec3,
    pub angle: f64,
    pub width: f64,
    pub distance: f64,
    pub jitter: f64,
    pub up: DVec3,
    pub arc_angle: f64,
    pub falloff_angle: f64,
    pub color_map: ColorMap,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SkySphere {
    pub pigments: Vec<Pigment>,
    pub emission: Color,
    pub transform: Transform,
}

/// A whole scene, as the front end built it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    pub camera: Camera,
    pub lights: Vec<LightSource>,
    pub objects: Vec<Object>,
    /// `background { colour }`; black and fully transparent when absent
    /// (POV-Ray 3.7 writes alpha 0 there with +UA).
    pub background: Option<Color>,
    pub global: GlobalSettings,
    pub fogs: Vec<Fog>,
    /// Atmospheric `media { }` (outside any object; docs/media.md).
    pub media: Vec<Media>,
    pub rainbows: Vec<Rainbow>,
    pub sky_sphere: Option<SkySphere>,
    /// The `#version` in force at the end of parsing (3.7 by default), which
    /// decides the gamma rules.
    pub version: f64,
    /// `#version` at the first statement, if the scene set one.
    pub declared_version: Option<f64>,
    /// Functions used by patterns (`Pattern::Function` indexes this).
    pub functions: Vec<function::Function>,
}

impl Scene {
    /// The deepest tree of the scene: its objects' ([`Object::depth`]),
    /// counting the objects of lights (`looks_like`, `projected_through`),
    /// the sky sphere's pigments, the camera's normal, the atmosphere's
    /// densities and the pattern functions ([`function::Function::nesting`]).
    pub fn max_object_depth(&self) -> usize {
        let lights = self.lights.iter().flat_map(|l| {
            l.looks_like
                .iter()
                .chain(&l.projected_through)
                .map(|o| o.depth())
        });
        let sky = self
            .sky_sphere
            .iter()
            .flat_map(|s| s.pigments.iter().map(depth::pigment_depth));
        let media = self
            .media
            .iter()
            .flat_map(|m| m.density.iter().map(depth::pigment_depth));
        self.objects
            .iter()
            .map(Object::depth)
            .chain(lights)
            .chain(sky)
            .chain(media)
            .chain(self.camera.normal.iter().map(depth::normal_depth))
            .chain(self.functions.iter().map(function::Function::nesting))
            .max()
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere() -> Object {
        Object::new(
            Shape::Sphere {
                center: DVec3::ZERO,
                radius: 1.0,
            },
            Span::default(),
        )
    }

    #[test]
    fn depth_counts_csg_clipping_and_bounding_levels() {
        assert_eq!(sphere().depth(), 1);
        let mut clipped = sphere();
        clipped
            .clipped_by
            .push(Object::new(Shape::Union(vec![sphere()]), Span::default()));
        assert_eq!(clipped.depth(), 3);
        let mut chain = sphere();
        for _ in 0..100_000 {
            chain = Object::new(Shape::Intersection(vec![chain, sphere()]), Span::default());
        }
        let mut top = Object::new(Shape::Union(vec![sphere(), clipped]), Span::default());
        top.bounded_by.push(chain);
        assert_eq!(top.depth(), 100_002);
        // Freeing a tree this deep recurses too; it is left to leak here
        // rather than sized for the test thread's stack.
        std::mem::forget(top);
    }
}
