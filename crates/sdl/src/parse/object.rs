//! Objects and their modifiers.
//!
//! ```pov
//! sphere { <0,1,0>, 1 }            plane { y, 0 }        box { <-1,-1,-1>, 1 }
//! cylinder { 0, y, 0.5 [open] }    cone { 0, 1, y, 0.5 [open] }
//! torus { 1, 0.25 }                disc { 0, y, 1 [, 0.5] }
//! triangle { A, B, C }             smooth_triangle { A, NA, B, NB, C, NC }
//! polygon { 4, <0,0>, <1,0>, <1,1>, <0,1> }
//! mesh { triangle { ... } ... [inside_vector V] }    mesh2 { vertex_vectors { ... } ... }
//! union | merge | intersection | difference { OBJECT... }
//! object { Ident | OBJECT  MODIFIERS }
//! light_source { <1,2,3>, color White [spotlight ...] }
//!
//! MODIFIERS: translate V | rotate V | scale V | matrix <12 floats> |
//!   transform { ... } | transform Ident | texture { } | pigment { } |
//!   normal { } | finish { } | interior { } | material { } |
//!   interior_texture { } | bounded_by { } | clipped_by { } | no_shadow |
//!   no_image | no_reflection | hollow [B] | double_illuminate | inverse | sturm
//! ```
//!
//! The shapes with a syntax of their own (defaults in brackets):
//!
//! ```pov
//! lathe { [linear_spline|quadratic_spline|cubic_spline|bezier_spline] n, <r,y>... }
//! prism { [SPLINE] [linear_sweep|conic_sweep] h1, h2, n, <x,z>... [open] }
//! sor { n, <r,y>... [open] }            superellipsoid { <e, n> }
//! blob { [threshold 1] sphere { C, r, [strength] s } cylinder { A, B, r, s }
//!        component s, r, C }
//! height_field { [png|tga|pgm|ppm|...] "file" | function W, H { f } [smooth]
//!                [water_level 0] }
//! text { ttf "font.ttf" "string" thickness, <offset> }
//! julia_fractal { <c4> [quaternion|hypercomplex] [sqr|cube|...|pwr(x,y)]
//!                 [max_iteration 20] [precision 20] [slice <0,0,0,1>, 0] }
//! isosurface { function { f } [contained_by { box {-1,1} }] [threshold 0]
//!              [accuracy 0.001] [max_gradient 1.1] [evaluate a,b,c] [open]
//!              [max_trace 1 | all_intersections] }
//! parametric { function {fx} function {fy} function {fz} <u1,v1>, <u2,v2>
//!              [contained_by {..}] [accuracy 0.001] [precompute n x,y,z] }
//! quadric { <A,B,C>, <D,E,F>, <G,H,I>, J }    cubic { <20 floats> }
//! quartic { <35 floats> }                     poly { order, <coefficients> }
//! bicubic_patch { type T [flatness F] [u_steps 3] [v_steps 3] <16 points> }
//! sphere_sweep { linear_spline|b_spline|cubic_spline n, <C>, r ... [tolerance t] }
//! polynomial { order, xyz(i,j,k): value ... }
//! ovus { bottom_radius, top_radius }
//! lemon { <base>, base_radius, <cap>, cap_radius, inner_radius [open] }
//! ```
//!
//! Transforms fold eagerly into the object (`scene::Object::transform`).
//! `polynomial { Order, xyz(i,j,k): value ... }` takes its terms in any
//! order and becomes the same `Shape::Poly` as `poly`.

use std::rc::Rc;

use scene::{
    BicubicPatch, Blob, BlobComponent, ContainedBy, DAffine3, DVec2, DVec3, HeightField,
    HeightFieldSource, Isosurface, JuliaFractal, JuliaFunction, Lathe, Lemon, LightKind,
    LightSource, Mesh, MeshFace, Object, Parametric, Poly, Prism, Shape, Sor, SphereSweep,
    SplineKind, SweepKind, Text, Texture,
};

use super::{PResult, Parser};
use crate::lexer::{Interner, Punct, Tok};
use crate::source::Span;
use crate::value::{Material, Obj, Value};

/// POV-Ray's highest `poly` order.
/// The deepest tree a scene may hold: CSG levels with clipping and
/// bounding objects, and below them textures, maps, patterns, pattern
/// objects and functions (`scene::depth`), or a function's calls. A
/// declared value used inside its own new value (`#declare A = union {
/// object { A } ... }` or `#declare P = pigment { checker pigment { P } ...
/// }` in a loop) deepens the tree without nesting any braces, so
/// `MAX_NESTING` does not bound it; the renderer's threads get a stack
/// sized for this depth.
pub const MAX_OBJECT_DEPTH: usize = scene::depth::MAX_DEPTH;

const MAX_POLY_ORDER: u32 = 35;

/// Image types a height_field may name before its file.
const HEIGHT_FIELD_TYPES: &[&str] = &[
    "gif", "tga", "iff", "ppm", "pgm", "png", "jpeg", "tiff", "sys", "exr", "hdr", "pot",
];

/// Shapes with a syntax of their own, read by `parse_special_shape`.
const SPECIAL_SHAPES: &[&str] = &[
    "lathe",
    "prism",
    "sor",
    "superellipsoid",
    "blob",
    "height_field",
    "text",
    "julia_fractal",
    "isosurface",
    "parametric",
    "quadric",
    "cubic",
    "quartic",
    "poly",
    "bicubic_patch",
    "sphere_sweep",
    "ovus",
    "lemon",
];

pub fn is_object_keyword(k: &str) -> bool {
    matches!(
        k,
        "sphere"
            | "plane"
            | "box"
            | "cylinder"
            | "cone"
            | "torus"
            | "disc"
            | "triangle"
            | "smooth_triangle"
            | "polygon"
            | "mesh"
            | "mesh2"
            | "union"
            | "merge"
            | "intersection"
            | "difference"
            | "object"
            | "light_source"
            | "light_group"
    ) || k == "polynomial"
        || SPECIAL_SHAPES.contains(&k)
}

impl<'o> Parser<'o> {
    /// An object statement starting at keyword `k` (not yet consumed).
    pub fn parse_object(&mut self, k: &'static str) -> PResult<Obj> {
        let span = self.bump().span;
        self.enter(span)?;
        // CSG goes straight to its own parser, so that a level of CSG
        // nesting costs the stack one frame of `parse_csg`, not that and
        // one of `parse_object_inner`.
        let r = if matches!(
            k,
            "union" | "merge" | "intersection" | "difference" | "light_group"
        ) {
            self.expect(Punct::LBrace)
                .and_then(|_| self.parse_csg(k, span))
        } else {
            self.parse_object_inner(k, span)
        };
        self.leave();
        r
    }

    #[inline(never)]
    fn parse_object_inner(&mut self, k: &'static str, span: Span) -> PResult<Obj> {
        self.expect(Punct::LBrace)?;
        if k == "light_source" {
            return self.light_object(span);
        }
        let mut obj = self.object_head(k, span)?;
        self.object_modifiers(&mut obj, k)?;
        Ok(obj)
    }

    #[inline(never)]
    fn light_object(&mut self, span: Span) -> PResult<Obj> {
        let l = self.parse_light_body(span)?;
        Ok(Obj {
            object: None,
            lights: vec![l],
        })
    }

    /// The shape of an object (or the object it copies), before its
    /// modifiers. Not inlined: its temporaries would otherwise stay in the
    /// frame of `parse_object_inner`, which is live through the modifiers
    /// and so under every texture, pattern and transform of the object.
    #[inline(never)]
    fn object_head(&mut self, k: &'static str, span: Span) -> PResult<Obj> {
        Ok(match k {
            "object" => self.object_ref()?,
            "mesh" => self.parse_mesh(span)?,
            "mesh2" => self.parse_mesh2(span)?,
            "polynomial" => Obj {
                object: Some(Object::new(
                    Shape::Poly(Box::new(self.parse_polynomial()?)),
                    span,
                )),
                lights: vec![],
            },
            _ if SPECIAL_SHAPES.contains(&k) => {
                let shape = self.parse_special_shape(k, span)?;
                Obj {
                    object: Some(Object::new(shape, span)),
                    lights: vec![],
                }
            }
            _ => {
                let shape = self.parse_shape_params(k, span)?;
                Obj {
                    object: Some(Object::new(shape, span)),
                    lights: vec![],
                }
            }
        })
    }

    /// `object { Ident ... }` or `object { sphere { } ... }`.
    fn object_ref(&mut self) -> PResult<Obj> {
        let t = self.peek_token()?;
        match t.tok {
            Tok::Ident(s) => {
                if let Some(k) = Interner::keyword(s) {
                    if is_object_keyword(k) {
                        return self.parse_object(k);
                    }
                    return self.unexpected("an object");
                }
                match self.lookup(s).cloned() {
                    Some(v) => {
                        self.bump();
                        let v = self.index_value(v, s, t.span)?;
                        match v {
                            Value::Object(o) => {
                                self.charge(crate::value::object_cost(&o), t.span)?;
                                Ok(Rc::unwrap_or_clone(o))
                            }
                            other => Err(self.err(
                                t.span,
                                format!(
                                    "expected an object but '{}' is a {}",
                                    self.interner.str(s),
                                    other.type_name()
                                ),
                            )),
                        }
                    }
                    None => Err(self.undeclared(t.span, s)),
                }
            }
            _ => self.unexpected("an object identifier"),
        }
    }

    // Not inlined: the shape's temporaries stay out of the frame of
    // `parse_object_inner`, which is live through the object's modifiers
    // (textures, their patterns and maps), the deepest part of its parse.
    #[inline(never)]
    fn parse_shape_params(&mut self, k: &str, span: Span) -> PResult<Shape> {
        Ok(match k {
            "sphere" => {
                let center = self.parse_vector()?;
                self.comma()?;
                let radius = self.parse_float()?;
                Shape::Sphere { center, radius }
            }
            "plane" => {
                let normal = self.parse_vector()?;
                self.comma()?;
                let distance = self.parse_float()?;
                let len = normal.length();
                if len == 0.0 {
                    return Err(self.err(span, "plane normal has zero length"));
                }
                // POV-Ray normalizes the normal and keeps the distance:
                // `plane { 2*y, 0.5 }` lies at y = 0.5 (measured).
                Shape::Plane {
                    normal: normal / len,
                    distance,
                }
            }
            "box" => {
                let a = self.parse_vector()?;
                self.comma()?;
                let b = self.parse_vector()?;
                Shape::Box {
                    corner1: a,
                    corner2: b,
                }
            }
            "cylinder" => {
                let base = self.parse_vector()?;
                self.comma()?;
                let cap = self.parse_vector()?;
                self.comma()?;
                let radius = self.parse_float()?;
                Shape::Cylinder {
                    base,
                    cap,
                    radius,
                    open: false,
                }
            }
            "cone" => {
                let base = self.parse_vector()?;
                self.comma()?;
                let base_radius = self.parse_float()?;
                self.comma()?;
                let cap = self.parse_vector()?;
                self.comma()?;
                let cap_radius = self.parse_float()?;
                Shape::Cone {
                    base,
                    base_radius,
                    cap,
                    cap_radius,
                    open: false,
                }
            }
            "torus" => {
                let major = self.parse_float()?;
                self.comma()?;
                let minor = self.parse_float()?;
                Shape::Torus { major, minor }
            }
            "disc" => {
                let center = self.parse_vector()?;
                self.comma()?;
                let normal = self.parse_vector()?.normalize_or_zero();
                self.comma()?;
                let radius = self.parse_float()?;
                let hole_radius = if self.eat(Punct::Comma)? {
                    self.parse_float()?
                } else {
                    0.0
                };
                Shape::Disc {
                    center,
                    normal,
                    radius,
                    hole_radius,
                }
            }
            "triangle" => {
                let p = self.points::<3>()?;
                Shape::Triangle { p }
            }
            "smooth_triangle" => {
                let v = self.points::<6>()?;
                Shape::SmoothTriangle {
                    p: [v[0], v[2], v[4]],
                    n: Box::new([v[1], v[3], v[5]]),
                }
            }
            "polygon" => {
                let n = self.parse_int()?;
                if n < 3 {
                    return Err(self.err(span, "a polygon needs at least 3 points"));
                }
                self.charge(n as u64 * 24, span)?;
                let mut points = Vec::with_capacity(n.min(1 << 20) as usize);
                for _ in 0..n {
                    self.comma()?;
                    let c = self.parse_num()?.components(3);
                    points.push(DVec3::new(c[0], c[1], c[2]));
                }
                Shape::Polygon { points }
            }
            _ => return Err(self.err(span, format!("'{k}' is not an object"))),
        })
    }

    /// The shapes with a body of their own syntax (lathe, prism, blob, ...),
    /// after `{`, up to their modifiers.
    // Not inlined, as `parse_shape_params`.
    #[inline(never)]
    fn parse_special_shape(&mut self, k: &'static str, span: Span) -> PResult<Shape> {
        Ok(match k {
            "lathe" => {
                let spline = self.spline_kind()?.unwrap_or_default();
                let points = self.point_list2(span)?;
                Shape::Lathe(Box::new(Lathe { spline, points }))
            }
            "prism" => {
                let mut p = Prism::default();
                loop {
                    if let Some(s) = self.spline_kind()? {
                        p.spline = s;
                    } else if self.eat_kw("linear_sweep")? {
                        p.conic = false;
                    } else if self.eat_kw("conic_sweep")? {
                        p.conic = true;
                    } else {
                        break;
                    }
                }
                p.height1 = self.parse_float()?;
                self.comma()?;
                p.height2 = self.parse_float()?;
                self.comma()?;
                p.points = self.point_list2(span)?;
                Shape::Prism(Box::new(p))
            }
            "sor" => {
                let points = self.point_list2(span)?;
                Shape::Sor(Box::new(Sor {
                    points,
                    open: false,
                }))
            }
            "superellipsoid" => {
                let v = self.parse_vec2()?;
                Shape::Superellipsoid { e: v.x, n: v.y }
            }
            "blob" => Shape::Blob(Box::new(self.parse_blob_items(span)?)),
            "height_field" => self.parse_height_field(span)?,
            "text" => {
                let font = if self.eat_kw("ttf")? {
                    let name = self.parse_string()?;
                    match self.find_readable(&name, span, &[".ttf"]) {
                        Ok(p) => p.to_string_lossy().to_string(),
                        Err(e) if e.message.contains("outside the permitted") => return Err(e),
                        Err(_) => {
                            self.warn(span, format!("font file '{name}' not found"));
                            name.to_string()
                        }
                    }
                } else if self.eat_kw("internal")? {
                    // POV-Ray's built-in font 0 is timrom.ttf.
                    self.parse_float()?;
                    match self.find_readable("timrom.ttf", span, &[]) {
                        Ok(p) => p.to_string_lossy().to_string(),
                        Err(_) => String::new(),
                    }
                } else {
                    return self.unexpected("ttf or internal");
                };
                self.comma()?;
                let string = self.parse_string()?.to_string();
                self.comma()?;
                let thickness = self.parse_float()?;
                self.comma()?;
                let offset = self.parse_num()?.components(3);
                Shape::Text(Box::new(Text {
                    font,
                    string,
                    thickness,
                    offset: DVec3::new(offset[0], offset[1], offset[2]),
                }))
            }
            "julia_fractal" => Shape::JuliaFractal(Box::new(self.parse_julia(span)?)),
            "isosurface" => Shape::Isosurface(Box::new(self.parse_isosurface(span)?)),
            "parametric" => Shape::Parametric(Box::new(self.parse_parametric(span)?)),
            "quadric" => {
                let a = self.parse_vector()?;
                self.comma()?;
                let b = self.parse_vector()?;
                self.comma()?;
                let c = self.parse_vector()?;
                self.comma()?;
                let j = self.parse_float()?;
                // A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J
                // in poly order: x², xy, xz, x, y², yz, y, z², z, 1.
                Shape::Poly(Box::new(Poly {
                    order: 2,
                    coefficients: vec![a.x, b.x, b.y, c.x, a.y, b.z, c.y, a.z, c.z, j],
                }))
            }
            "cubic" | "quartic" | "poly" => {
                let order = match k {
                    "cubic" => 3,
                    "quartic" => 4,
                    _ => {
                        let n = self.parse_float()?;
                        self.comma()?;
                        if !(2.0..=MAX_POLY_ORDER as f64).contains(&n) {
                            return Err(self.err(
                                span,
                                format!("poly order must be 2 to {MAX_POLY_ORDER}, not {n}"),
                            ));
                        }
                        n as u32
                    }
                };
                let want = ((order + 1) * (order + 2) * (order + 3) / 6) as usize;
                let coefficients = self.float_list_in_angles(span)?;
                if coefficients.len() != want {
                    return Err(self.err(
                        span.to(self.last_span()),
                        format!(
                            "a {k} of order {order} needs {want} coefficients, not {}",
                            coefficients.len()
                        ),
                    ));
                }
                Shape::Poly(Box::new(Poly {
                    order,
                    coefficients,
                }))
            }
            "bicubic_patch" => {
                let mut patch = BicubicPatch {
                    patch_type: 0,
                    flatness: 0.0,
                    u_steps: 3,
                    v_steps: 3,
                    points: [DVec3::ZERO; 16],
                };
                loop {
                    match self.peek_kw()? {
                        Some("type") => {
                            self.bump();
                            patch.patch_type = self.parse_float()? as u32;
                        }
                        Some("flatness") => {
                            self.bump();
                            patch.flatness = self.parse_float()?;
                        }
                        Some("u_steps") => {
                            self.bump();
                            patch.u_steps = self.parse_float()?.clamp(0.0, 10.0) as u32;
                        }
                        Some("v_steps") => {
                            self.bump();
                            patch.v_steps = self.parse_float()?.clamp(0.0, 10.0) as u32;
                        }
                        Some("accuracy") => {
                            self.bump();
                            self.parse_float()?;
                        }
                        _ => break,
                    }
                    self.eat(Punct::Comma)?;
                }
                for (i, p) in patch.points.iter_mut().enumerate() {
                    if i > 0 {
                        self.comma()?;
                    }
                    *p = self.parse_vector()?;
                }
                Shape::BicubicPatch(Box::new(patch))
            }
            "sphere_sweep" => {
                let kind = match self.peek_kw()? {
                    Some("linear_spline") => SweepKind::Linear,
                    Some("b_spline") => SweepKind::BSpline,
                    Some("cubic_spline") => SweepKind::CubicSpline,
                    _ => return self.unexpected("linear_spline, b_spline or cubic_spline"),
                };
                self.bump();
                let n = self.parse_int()?;
                if n < 0 {
                    return Err(self.err(span, "negative sphere count"));
                }
                self.charge(n as u64 * 32, span)?;
                let mut spheres = Vec::new();
                for _ in 0..n {
                    self.comma()?;
                    let c = self.parse_vector()?;
                    self.comma()?;
                    let r = self.parse_float()?;
                    spheres.push((c, r));
                }
                let mut tolerance = 1e-6;
                if self.eat_kw("tolerance")? {
                    tolerance = self.parse_float()?;
                }
                Shape::SphereSweep(Box::new(SphereSweep {
                    kind,
                    spheres,
                    tolerance,
                }))
            }
            "ovus" => {
                let bottom_radius = self.parse_float()?;
                self.comma()?;
                let top_radius = self.parse_float()?;
                if top_radius >= 2.0 * bottom_radius {
                    // POV-Ray warns too, and draws the same sphere.
                    self.warn(
                        span.to(self.last_span()),
                        "an ovus whose top radius is at least twice its bottom radius is a sphere",
                    );
                }
                Shape::Ovus {
                    bottom_radius,
                    top_radius,
                }
            }
            "lemon" => {
                let base = self.parse_vector()?;
                self.comma()?;
                let base_radius = self.parse_float()?;
                self.comma()?;
                let cap = self.parse_vector()?;
                self.comma()?;
                let cap_radius = self.parse_float()?;
                self.comma()?;
                let inner_radius = self.parse_float()?;
                let chord = DVec2::new(cap_radius - base_radius, (cap - base).length());
                if chord.y == 0.0 || inner_radius < chord.length() / 2.0 {
                    self.warn(
                        span.to(self.last_span()),
                        "this lemon's inner radius cannot reach from its base to its cap; it draws nothing",
                    );
                }
                Shape::Lemon(Box::new(Lemon {
                    base,
                    base_radius,
                    cap,
                    cap_radius,
                    inner_radius,
                    open: false,
                }))
            }
            _ => return Err(self.err(span, format!("'{k}' is not an object"))),
        })
    }

    /// `polynomial { Order, xyz(i, j, k): value ... }`: terms in any order,
    /// a repeated term keeps its last value, missing terms are 0.
    // Not inlined, as `parse_shape_params`.
    #[inline(never)]
    fn parse_polynomial(&mut self) -> PResult<Poly> {
        let at = self.span()?;
        let n = self.parse_float()?;
        if !(2.0..=MAX_POLY_ORDER as f64).contains(&n) {
            return Err(self.err(
                at.to(self.last_span()),
                format!("polynomial order must be 2 to {MAX_POLY_ORDER}, not {n}"),
            ));
        }
        let order = n as u32;
        self.comma()?;
        let mut coefficients = vec![0.0; poly_term_count(order)];
        loop {
            let t = self.peek_token()?;
            // `xyz` is not a reserved word of the lexer; only here does it
            // open a term.
            let Tok::Ident(s) = t.tok else { break };
            if Interner::keyword(s).is_some() || self.interner.str(s) != "xyz" {
                break;
            }
            self.bump();
            self.expect(Punct::LParen)?;
            let mut powers = [0u32; 3];
            for (i, p) in powers.iter_mut().enumerate() {
                if i > 0 {
                    self.expect(Punct::Comma)?;
                }
                let at = self.span()?;
                let v = self.parse_float()?;
                if v < 0.0 || v.fract() != 0.0 {
                    return Err(self.err(
                        at.to(self.last_span()),
                        format!("a polynomial term's power must be a whole number >= 0, not {v}"),
                    ));
                }
                *p = v as u32;
            }
            self.expect(Punct::RParen)?;
            let term_span = t.span.to(self.last_span());
            self.expect(Punct::Colon)?;
            let value = self.parse_float()?;
            let Some(index) = poly_term_index(order, powers) else {
                return Err(self.err(
                    term_span,
                    format!(
                        "xyz({},{},{}) has a degree above the polynomial's order {order}",
                        powers[0], powers[1], powers[2]
                    ),
                ));
            };
            coefficients[index] = value;
            self.comma()?;
        }
        Ok(Poly {
            order,
            coefficients,
        })
    }

    fn spline_kind(&mut self) -> PResult<Option<SplineKind>> {
        let s = match self.peek_kw()? {
            Some("linear_spline") => SplineKind::Linear,
            Some("quadratic_spline") => SplineKind::Quadratic,
            Some("cubic_spline") => SplineKind::Cubic,
            Some("bezier_spline") => SplineKind::Bezier,
            _ => return Ok(None),
        };
        self.bump();
        Ok(Some(s))
    }

    /// `n, <a, b>, <c, d>, ...` (commas optional between points).
    fn point_list2(&mut self, span: Span) -> PResult<Vec<DVec2>> {
        let n = self.parse_int()?;
        if n < 0 {
            return Err(self.err(span, "negative point count"));
        }
        self.charge(n as u64 * 16, span)?;
        let mut points = Vec::new();
        for _ in 0..n {
            self.comma()?;
            points.push(self.parse_vec2()?);
        }
        Ok(points)
    }

    /// `<f1, f2, ...>` of any length (poly coefficients).
    fn float_list_in_angles(&mut self, span: Span) -> PResult<Vec<f64>> {
        self.expect(Punct::Lt)?;
        let mut v = Vec::new();
        loop {
            v.push(self.parse_float()?);
            self.charge(8, span)?;
            if !self.eat(Punct::Comma)? && self.at(Punct::Gt)? {
                break;
            }
            if self.at(Punct::Gt)? {
                break;
            }
        }
        self.expect(Punct::Gt)?;
        Ok(v)
    }

    /// The components and `threshold` of a blob, up to its first modifier.
    fn parse_blob_items(&mut self, span: Span) -> PResult<Blob> {
        let mut blob = Blob {
            threshold: 1.0,
            components: Vec::new(),
            textures: Vec::new(),
        };
        loop {
            match self.peek_kw()? {
                Some("threshold") => {
                    self.bump();
                    blob.threshold = self.parse_float()?;
                }
                Some("hierarchy") => {
                    self.bump();
                    self.opt_bool()?;
                }
                Some("component") => {
                    self.bump();
                    let strength = self.parse_float()?;
                    self.comma()?;
                    let radius = self.parse_float()?;
                    self.comma()?;
                    let c = self.parse_vector()?;
                    blob.components.push(BlobComponent {
                        a: c,
                        b: c,
                        radius,
                        strength,
                        blob_from_component: DAffine3::IDENTITY,
                    });
                }
                Some(k @ ("sphere" | "cylinder")) => {
                    let cspan = self.bump().span;
                    self.expect(Punct::LBrace)?;
                    let a = self.parse_vector()?;
                    self.comma()?;
                    let b = if k == "cylinder" {
                        let b = self.parse_vector()?;
                        self.comma()?;
                        b
                    } else {
                        a
                    };
                    let radius = self.parse_float()?;
                    self.comma()?;
                    self.eat_kw("strength")?;
                    let strength = self.parse_float()?;
                    let mut m = DAffine3::IDENTITY;
                    let mut tex: Option<Texture> = None;
                    loop {
                        if self.eat(Punct::RBrace)? {
                            break;
                        }
                        if let Some(t) = self.parse_transform_item()? {
                            m = t * m;
                            if let Some(tex) = &mut tex {
                                tex.transform(&t);
                            }
                            continue;
                        }
                        let kw = self.peek_kw()?.unwrap_or("");
                        if !self.modify_top_layer(&mut tex, kw)? {
                            return self.unexpected("a blob component modifier or '}'");
                        }
                    }
                    let _ = cspan;
                    if tex.is_some() {
                        blob.textures.resize(blob.components.len(), None);
                        blob.textures.push(tex);
                    } else if !blob.textures.is_empty() {
                        blob.textures.push(None);
                    }
                    blob.components.push(BlobComponent {
                        a,
                        b,
                        radius,
                        strength,
                        blob_from_component: m,
                    });
                }
                _ => break,
            }
            self.eat(Punct::Comma)?;
        }
        let _ = span;
        Ok(blob)
    }

    fn parse_height_field(&mut self, span: Span) -> PResult<Shape> {
        let source = if self.eat_kw("function")? {
            let w = self.parse_float()?;
            self.comma()?;
            let h = self.parse_float()?;
            let f = self.parse_function_body()?;
            HeightFieldSource::Function {
                width: w.clamp(2.0, 65536.0) as u32,
                height: h.clamp(2.0, 65536.0) as u32,
                function: (*f).clone(),
            }
        } else {
            if let Some(k) = self.peek_kw()? {
                if HEIGHT_FIELD_TYPES.contains(&k) {
                    self.bump();
                }
            }
            let path = self.file_path(span, "height_field")?;
            HeightFieldSource::Image(path)
        };
        // `gamma` and `premultiplied` do not change heights.
        loop {
            if self.eat_kw("gamma")? {
                self.parse_float()?;
            } else if self.eat_kw("premultiplied")? {
                self.opt_bool()?;
            } else {
                break;
            }
        }
        Ok(Shape::HeightField(Box::new(HeightField {
            source,
            smooth: false,
            water_level: 0.0,
        })))
    }

    fn parse_julia(&mut self, span: Span) -> PResult<JuliaFractal> {
        let c = self.parse_num()?.components(4);
        let mut j = JuliaFractal {
            c: [c[0], c[1], c[2], c[3]],
            hypercomplex: false,
            function: JuliaFunction::Sqr,
            max_iteration: 20,
            precision: 20.0,
            slice: [0.0, 0.0, 0.0, 1.0],
            slice_distance: 0.0,
        };
        while let Some(k) = self.peek_kw()? {
            let f = match k {
                "quaternion" => {
                    self.bump();
                    j.hypercomplex = false;
                    continue;
                }
                "hypercomplex" => {
                    self.bump();
                    j.hypercomplex = true;
                    continue;
                }
                "max_iteration" => {
                    self.bump();
                    j.max_iteration = self.parse_float()?.max(1.0) as u32;
                    continue;
                }
                "precision" => {
                    self.bump();
                    j.precision = self.parse_float()?.max(1.0);
                    continue;
                }
                "slice" => {
                    self.bump();
                    let s = self.parse_num()?.components(4);
                    self.comma()?;
                    j.slice = [s[0], s[1], s[2], s[3]];
                    j.slice_distance = self.parse_float()?;
                    continue;
                }
                "pwr" => {
                    self.bump();
                    self.expect(Punct::LParen)?;
                    let x = self.parse_float()?;
                    self.comma()?;
                    let y = self.parse_float()?;
                    self.expect(Punct::RParen)?;
                    j.function = JuliaFunction::Pwr(x, y);
                    continue;
                }
                "sqr" => JuliaFunction::Sqr,
                "cube" => JuliaFunction::Cube,
                "exp" => JuliaFunction::Exp,
                "reciprocal" => JuliaFunction::Reciprocal,
                "sin" => JuliaFunction::Sin,
                "asin" => JuliaFunction::Asin,
                "sinh" => JuliaFunction::Sinh,
                "asinh" => JuliaFunction::Asinh,
                "cos" => JuliaFunction::Cos,
                "acos" => JuliaFunction::Acos,
                "cosh" => JuliaFunction::Cosh,
                "acosh" => JuliaFunction::Acosh,
                "tan" => JuliaFunction::Tan,
                "atan" => JuliaFunction::Atan,
                "tanh" => JuliaFunction::Tanh,
                "atanh" => JuliaFunction::Atanh,
                "ln" => JuliaFunction::Ln,
                _ => break,
            };
            self.bump();
            j.function = f;
        }
        // POV-Ray refuses the other functions with quaternions, whatever
        // the order of the keywords (measured).
        if !j.hypercomplex && !matches!(j.function, JuliaFunction::Sqr | JuliaFunction::Cube) {
            return Err(self.err(
                span.to(self.last_span()),
                "only sqr and cube work with quaternion julia fractals; add hypercomplex",
            ));
        }
        Ok(j)
    }

    /// `contained_by { box { A, B } | sphere { C, R } }` after the keyword.
    fn parse_contained_by(&mut self, span: Span) -> PResult<ContainedBy> {
        self.expect(Punct::LBrace)?;
        let c = self.parse_object_statement()?;
        self.expect(Punct::RBrace)?;
        let Some(o) = c.object else {
            return Err(self.err(span, "contained_by needs a box or a sphere"));
        };
        // The container's own transform is applied to its defining points,
        // which is exact for translations and uniform scales.
        let m = o.transform.world_from_local;
        Ok(match o.shape {
            Shape::Box { corner1, corner2 } => {
                let a = m.transform_point3(corner1);
                let b = m.transform_point3(corner2);
                ContainedBy::Box {
                    corner1: a.min(b),
                    corner2: a.max(b),
                }
            }
            Shape::Sphere { center, radius } => ContainedBy::Sphere {
                center: m.transform_point3(center),
                radius: radius * m.matrix3.x_axis.length(),
            },
            _ => return Err(self.err(span, "contained_by needs a box or a sphere")),
        })
    }

    fn parse_isosurface(&mut self, span: Span) -> PResult<Isosurface> {
        let mut iso = Isosurface {
            function: scene::function::Function::new(
                Vec::new(),
                vec![scene::function::Op::Const(1.0)],
                1,
            ),
            contained_by: ContainedBy::Box {
                corner1: DVec3::splat(-1.0),
                corner2: DVec3::splat(1.0),
            },
            threshold: 0.0,
            accuracy: 0.001,
            max_gradient: 1.1,
            evaluate: None,
            open: false,
            max_trace: 1,
            all_intersections: false,
        };
        loop {
            let kspan = self.span()?;
            match self.peek_kw()? {
                Some("function") => {
                    self.bump();
                    iso.function = (*self.parse_function_body()?).clone();
                }
                Some("contained_by") => {
                    self.bump();
                    iso.contained_by = self.parse_contained_by(kspan)?;
                }
                Some("threshold") => {
                    self.bump();
                    iso.threshold = self.parse_float()?;
                }
                Some("accuracy") => {
                    self.bump();
                    iso.accuracy = self.parse_float()?.max(1e-9);
                }
                Some("max_gradient") => {
                    self.bump();
                    iso.max_gradient = self.parse_float()?;
                }
                Some("evaluate") => {
                    self.bump();
                    let a = self.parse_float()?;
                    self.comma()?;
                    let b = self.parse_float()?;
                    self.comma()?;
                    let c = self.parse_float()?;
                    iso.evaluate = Some([a, b, c]);
                }
                Some("open") => {
                    self.bump();
                    iso.open = true;
                }
                Some("max_trace") => {
                    self.bump();
                    iso.max_trace = self.parse_float()?.max(1.0) as u32;
                }
                Some("all_intersections") => {
                    self.bump();
                    iso.all_intersections = true;
                }
                Some("polarity") => {
                    self.bump();
                    self.opt_bool()?;
                    self.unsupported("isosurface polarity", kspan);
                }
                _ => break,
            }
        }
        let _ = span;
        Ok(iso)
    }

    fn parse_parametric(&mut self, span: Span) -> PResult<Parametric> {
        let mut fs = Vec::new();
        for _ in 0..3 {
            if !self.eat_kw("function")? {
                return self.unexpected("function");
            }
            fs.push((*self.parse_function_body()?).clone());
        }
        let uv_min = self.parse_vec2()?;
        self.comma()?;
        let uv_max = self.parse_vec2()?;
        let mut p = Parametric {
            functions: [fs[0].clone(), fs[1].clone(), fs[2].clone()],
            uv_min,
            uv_max,
            contained_by: ContainedBy::Box {
                corner1: DVec3::splat(-1.0),
                corner2: DVec3::splat(1.0),
            },
            accuracy: 0.001,
        };
        loop {
            let kspan = self.span()?;
            match self.peek_kw()? {
                Some("contained_by") => {
                    self.bump();
                    p.contained_by = self.parse_contained_by(kspan)?;
                }
                Some("max_gradient") => {
                    self.bump();
                    self.parse_float()?;
                }
                Some("accuracy") => {
                    self.bump();
                    p.accuracy = self.parse_float()?;
                }
                Some("precompute") => {
                    self.bump();
                    self.parse_float()?;
                    // The axis list: `x, y, z` in any subset.
                    while matches!(self.peek_kw()?, Some("x" | "y" | "z")) || self.at_xyz()? {
                        self.bump();
                        self.eat(Punct::Comma)?;
                    }
                }
                _ => break,
            }
        }
        let _ = span;
        Ok(p)
    }

    fn at_xyz(&mut self) -> PResult<bool> {
        let t = self.peek_token()?;
        Ok(match t.tok {
            Tok::Ident(s) => matches!(self.interner.str(s), "x" | "y" | "z"),
            _ => false,
        })
    }

    /// `N` comma-separated vectors.
    fn points<const N: usize>(&mut self) -> PResult<[DVec3; N]> {
        let mut p = [DVec3::ZERO; N];
        for (i, slot) in p.iter_mut().enumerate() {
            if i > 0 {
                self.comma()?;
            }
            *slot = self.parse_vector()?;
        }
        Ok(p)
    }

    /// Not inlined into `parse_object`, whose frame is under every other
    /// object's parse.
    #[inline(never)]
    fn parse_csg(&mut self, k: &'static str, span: Span) -> PResult<Obj> {
        let mut children = Vec::new();
        let mut lights = Vec::new();
        // Children come first, then modifiers; POV-Ray allows them mixed.
        let mut holder = Obj {
            object: Some(Object::new(Shape::Union(Vec::new()), span)),
            lights: Vec::new(),
        };
        loop {
            let t = self.peek_token()?;
            if let Tok::Ident(s) = t.tok {
                let kw = Interner::keyword(s);
                let is_obj = match kw {
                    Some(k2) => is_object_keyword(k2),
                    None => matches!(self.lookup(s), Some(Value::Object(_))),
                };
                if is_obj {
                    let child = match kw {
                        Some(k2) => self.parse_object(k2)?,
                        None => {
                            // A bare object identifier inside CSG (POV-Ray allows it).
                            self.bump();
                            match self.lookup(s).cloned() {
                                Some(Value::Object(o)) => Rc::unwrap_or_clone(o),
                                _ => unreachable_obj(),
                            }
                        }
                    };
                    if let Some(o) = child.object {
                        children.push(o);
                    }
                    lights.extend(child.lights);
                    continue;
                }
            }
            if self.at(Punct::RBrace)? {
                self.bump();
                break;
            }
            // A modifier: applies to the children gathered so far.
            let shape = match k {
                "merge" => Shape::Merge(std::mem::take(&mut children)),
                "intersection" => Shape::Intersection(std::mem::take(&mut children)),
                "difference" => Shape::Difference(std::mem::take(&mut children)),
                _ => Shape::Union(std::mem::take(&mut children)),
            };
            let mut o = holder
                .object
                .take()
                .unwrap_or_else(|| Object::new(Shape::Union(Vec::new()), span));
            o.shape = shape;
            holder.object = Some(o);
            holder.lights = std::mem::take(&mut lights);
            if !self.object_modifier(&mut holder, k)? {
                return self.unexpected("an object or object modifier");
            }
            let o = holder.object.as_mut().expect("csg holder");
            children = match std::mem::replace(&mut o.shape, Shape::Union(Vec::new())) {
                Shape::Union(c)
                | Shape::Merge(c)
                | Shape::Intersection(c)
                | Shape::Difference(c) => c,
                _ => Vec::new(),
            };
            lights = std::mem::take(&mut holder.lights);
        }
        let mut o = holder
            .object
            .take()
            .unwrap_or_else(|| Object::new(Shape::Union(Vec::new()), span));
        o.shape = match k {
            "merge" => Shape::Merge(children),
            "intersection" => Shape::Intersection(children),
            "difference" => Shape::Difference(children),
            _ => Shape::Union(children),
        };
        if k == "light_group" {
            // The group's lights light only its objects; the tags of
            // groups nested inside gain this group's id.
            let id = o
                .light_group
                .as_ref()
                .and_then(|g| g.ids.first().copied())
                .unwrap_or_else(next_light_group);
            for l in &mut lights {
                l.light_group.get_or_insert(id);
            }
            let g = o.light_group.get_or_insert_with(Box::default);
            if g.ids.is_empty() {
                g.ids.push(id);
            }
            let global = g.global_lights;
            if let Shape::Union(c) = &mut o.shape {
                for child in c {
                    add_enclosing_group(child, id, global);
                }
            }
        }
        let empty_union = matches!(&o.shape, Shape::Union(c) if c.is_empty());
        Ok(Obj {
            object: if empty_union && !lights.is_empty() {
                None
            } else {
                Some(o)
            },
            lights,
        })
    }

    /// Modifiers up to and including the closing brace.
    pub fn object_modifiers(&mut self, obj: &mut Obj, k: &str) -> PResult<()> {
        loop {
            if self.eat(Punct::RBrace)? {
                if let Some(o) = obj.object.as_mut() {
                    legacy_finish_interior(o);
                }
                return Ok(());
            }
            if self.eat(Punct::Comma)? {
                continue;
            }
            if !self.object_modifier(obj, k)? {
                return self.unexpected("an object modifier or '}'");
            }
        }
    }

    /// `texture`, `pigment`, `normal` or `finish` (keyword `kw`, next) on an
    /// object's or blob component's texture `tex`: a texture is layered over
    /// it; a pigment, normal or finish replaces that part of its top layer,
    /// starting from the default texture. `false` for any other keyword.
    fn modify_top_layer(&mut self, tex: &mut Option<Texture>, kw: &str) -> PResult<bool> {
        match kw {
            "texture" => self.modifier_texture(tex)?,
            "pigment" | "normal" | "finish" => {
                self.bump();
                let cur = tex.get_or_insert_with(|| self.default_layer());
                // The pigment is parsed into the top layer in place; for a
                // normal or finish only that part is copied as the base, and
                // the layer is changed once the block has parsed.
                match kw {
                    "pigment" => match top_layer_mut(cur) {
                        // A parse error ends the parse, so nothing sees
                        // a half-changed pigment.
                        Some(t) => self.parse_pigment_body_into(&mut t.pigment)?,
                        None => {
                            self.parse_pigment_body_from(None)?;
                        }
                    },
                    "normal" => self.modifier_normal(cur)?,
                    _ => self.modifier_finish(cur)?,
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    // The texture, normal and finish modifiers and the default layer are
    // not inlined into `modify_top_layer`: their temporaries would sit in
    // its frame, which is under every pigment of every object.

    #[inline(never)]
    fn modifier_texture(&mut self, tex: &mut Option<Texture>) -> PResult<()> {
        self.bump();
        let t = self.parse_texture_body()?;
        *tex = Some(match tex.take() {
            None => t,
            Some(old) => layer(old, t),
        });
        Ok(())
    }

    #[inline(never)]
    fn modifier_normal(&mut self, cur: &mut Texture) -> PResult<()> {
        let base = top_layer(cur).and_then(|t| t.normal.clone());
        let n = self.parse_normal_body_from(base)?;
        if let Some(t) = top_layer_mut(cur) {
            t.normal = Some(n);
        }
        Ok(())
    }

    #[inline(never)]
    fn modifier_finish(&mut self, cur: &mut Texture) -> PResult<()> {
        let base = top_layer(cur).map(|t| t.finish.clone());
        let f = self.parse_finish_body(base)?;
        if let Some(t) = top_layer_mut(cur) {
            t.finish = f;
        }
        Ok(())
    }

    #[inline(never)]
    fn default_layer(&self) -> Texture {
        Texture::Plain(Box::new(self.default_texture.clone()))
    }

    /// One object modifier; `false` if the next token is not one.
    fn object_modifier(&mut self, obj: &mut Obj, k: &str) -> PResult<bool> {
        if let Some(m) = self.parse_transform_item()? {
            obj.transform(&m);
            return Ok(true);
        }
        let span = self.span()?;
        let Some(kw) = self.peek_kw()? else {
            return Ok(false);
        };
        let Some(o) = obj.object.as_mut() else {
            // A light: only transforms apply.
            return Ok(false);
        };
        if self.modify_top_layer(&mut o.texture, kw)? {
            return Ok(true);
        }
        self.other_modifier(o, kw, k, span)
    }

    /// An object modifier other than a transform or a texture part. Not
    /// inlined: its temporaries (interiors, materials, bounding lists)
    /// would otherwise stay in `object_modifier`'s frame, under every
    /// texture and pattern of every object.
    #[inline(never)]
    fn other_modifier(
        &mut self,
        o: &mut Object,
        kw: &'static str,
        k: &str,
        span: Span,
    ) -> PResult<bool> {
        match kw {
            "interior_texture" => {
                self.bump();
                o.interior_texture = Some(self.parse_texture_body()?);
            }
            "interior" => {
                self.bump();
                let i = self.parse_interior_body(o.interior.take().map(|b| *b))?;
                o.interior = Some(Box::new(i));
            }
            "material" => {
                self.bump();
                let m = self.parse_material_body()?;
                if let Some(t) = m.texture {
                    o.texture = Some(t);
                }
                if let Some(t) = m.interior_texture {
                    o.interior_texture = Some(t);
                }
                if let Some(i) = m.interior {
                    o.interior = Some(Box::new(i));
                }
            }
            "bounded_by" | "clipped_by" => {
                self.bump();
                self.expect(Punct::LBrace)?;
                let mut list = Vec::new();
                // `clipped_by { bounded_by }` reuses the bounding objects,
                // `bounded_by { clipped_by }` the clipping ones.
                if kw == "clipped_by" && self.eat_kw("bounded_by")? {
                    list = o.bounded_by.clone();
                    self.expect(Punct::RBrace)?;
                } else if kw == "bounded_by" && self.eat_kw("clipped_by")? {
                    list = o.clipped_by.clone();
                    self.expect(Punct::RBrace)?;
                } else {
                    while !self.eat(Punct::RBrace)? {
                        let c = self.parse_object_statement()?;
                        if let Some(c) = c.object {
                            list.push(c);
                        }
                    }
                }
                if kw == "bounded_by" {
                    o.bounded_by.extend(list);
                } else {
                    o.clipped_by.extend(list);
                }
            }
            "no_shadow" => {
                self.bump();
                o.flags.no_shadow = true;
            }
            "no_image" => {
                self.bump();
                o.flags.no_image = self.opt_bool()?;
            }
            "no_reflection" => {
                self.bump();
                o.flags.no_reflection = self.opt_bool()?;
            }
            "no_radiosity" => {
                self.bump();
                o.flags.no_radiosity = self.opt_bool()?;
            }
            "hollow" => {
                self.bump();
                o.flags.hollow = Some(self.opt_bool()?);
            }
            "double_illuminate" => {
                self.bump();
                o.flags.double_illuminate = self.opt_bool()?;
            }
            "inverse" => {
                self.bump();
                o.flags.inverse = !o.flags.inverse;
            }
            "sturm" => {
                self.bump();
                o.flags.sturm = self.opt_bool()?;
            }
            "open" => {
                self.bump();
                match &mut o.shape {
                    Shape::Cylinder { open, .. } | Shape::Cone { open, .. } => *open = true,
                    Shape::Prism(p) => p.open = true,
                    Shape::Sor(p) => p.open = true,
                    Shape::Lemon(p) => p.open = true,
                    Shape::Isosurface(p) => p.open = true,
                    _ => self.warn(span, format!("'open' has no effect on {k}")),
                }
            }
            "global_lights" => {
                self.bump();
                let on = self.opt_bool()?;
                if k == "light_group" || o.light_group.is_some() {
                    o.light_group.get_or_insert_with(Box::default).global_lights = on;
                } else {
                    self.warn(span, "'global_lights' outside a light_group is ignored");
                }
            }
            "smooth" if matches!(o.shape, Shape::HeightField(_)) => {
                self.bump();
                if let Shape::HeightField(h) = &mut o.shape {
                    h.smooth = true;
                }
            }
            "water_level" => {
                self.bump();
                let w = self.parse_float()?;
                match &mut o.shape {
                    Shape::HeightField(h) => h.water_level = w,
                    _ => self.warn(span, format!("'water_level' has no effect on {k}")),
                }
            }
            "threshold" if matches!(o.shape, Shape::Blob(_)) => {
                self.bump();
                let v = self.parse_float()?;
                if let Shape::Blob(b) = &mut o.shape {
                    b.threshold = v;
                }
            }
            "hierarchy" => {
                self.bump();
                self.opt_bool()?;
            }
            "split_union" | "cutaway_textures" | "uv_mapping" | "smooth" => {
                self.bump();
                if kw == "split_union" {
                    self.opt_bool()?;
                }
            }
            "photons" | "radiosity" => {
                self.bump();
                self.unsupported(&format!("object {kw}"), span);
                self.skip_block(span, kw)?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// An optional boolean after a flag keyword (`hollow`, `hollow off`).
    pub fn opt_bool(&mut self) -> PResult<bool> {
        match self.peek()? {
            Tok::Num(_) | Tok::P(Punct::LParen) => Ok(self.parse_float()? != 0.0),
            Tok::Ident(s) => match Interner::keyword(s) {
                Some("on" | "off" | "true" | "false" | "yes" | "no") => {
                    Ok(self.parse_float()? != 0.0)
                }
                None if matches!(self.lookup(s), Some(Value::Num(_))) => {
                    Ok(self.parse_float()? != 0.0)
                }
                _ => Ok(true),
            },
            _ => Ok(true),
        }
    }

    /// Any object statement, or an object identifier (in `bounded_by` etc).
    pub fn parse_object_statement(&mut self) -> PResult<Obj> {
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            match Interner::keyword(s) {
                Some(k) if is_object_keyword(k) => return self.parse_object(k),
                None => {
                    if let Some(Value::Object(o)) = self.lookup(s) {
                        let o = Rc::unwrap_or_clone(o.clone());
                        self.bump();
                        return Ok(o);
                    }
                }
                _ => {}
            }
        }
        self.unexpected("an object")
    }

    /// `translate V`, `rotate V`, `scale V`, `matrix <...>`, `transform ...`.
    pub fn parse_transform_item(&mut self) -> PResult<Option<DAffine3>> {
        let span = self.span()?;
        let m = match self.peek_kw()? {
            Some("translate") => {
                self.bump();
                DAffine3::from_translation(self.parse_vector()?)
            }
            Some("rotate") => {
                self.bump();
                crate::builtins::rotation(self.parse_vector()?)
            }
            Some("scale") => {
                self.bump();
                let mut s = self.parse_vector()?;
                for i in 0..3 {
                    if s[i] == 0.0 {
                        self.warn(span.to(self.last_span()), "scale by 0 changed to 1");
                        s[i] = 1.0;
                    }
                }
                DAffine3::from_scale(s)
            }
            Some("matrix") => {
                self.bump();
                let open = self.expect(Punct::Lt)?;
                let mut v = [0.0; 12];
                for (i, x) in v.iter_mut().enumerate() {
                    if i > 0 {
                        self.comma()?;
                    }
                    *x = self.parse_float()?;
                }
                self.expect(Punct::Gt)?;
                let _ = open;
                DAffine3::from_cols_array(&v)
            }
            Some("transform") => {
                self.bump();
                self.parse_transform_value()?
            }
            _ => return Ok(None),
        };
        Ok(Some(m))
    }

    /// After `transform`: `{ items }` or an identifier (optionally `inverse`).
    pub fn parse_transform_value(&mut self) -> PResult<DAffine3> {
        if self.at(Punct::LBrace)? {
            self.bump();
            self.parse_transform_block_body()
        } else {
            let t = self.peek_token()?;
            match t.tok {
                Tok::Ident(s) => match self.lookup(s) {
                    Some(Value::Transform(m)) => {
                        let m = **m;
                        self.bump();
                        Ok(m)
                    }
                    _ => self.unexpected("a transform"),
                },
                _ => self.unexpected("a transform"),
            }
        }
    }

    /// The inside of `transform { ... }` up to and including `}`.
    pub fn parse_transform_block_body(&mut self) -> PResult<DAffine3> {
        let mut m = DAffine3::IDENTITY;
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(m);
            }
            if let Some(t) = self.parse_transform_item()? {
                m = t * m;
                continue;
            }
            if self.eat_kw("inverse")? {
                m = m.inverse();
                continue;
            }
            let t = self.peek_token()?;
            if let Tok::Ident(s) = t.tok {
                if let Some(Value::Transform(x)) = self.lookup(s) {
                    let x = **x;
                    self.bump();
                    m = x * m;
                    continue;
                }
            }
            return self.unexpected("a transformation or '}'");
        }
    }

    /// Skips a `{ ... }` block through the expanded token stream (so its
    /// directives still run); the next token must be `{`.
    pub fn skip_block(&mut self, span: Span, what: &str) -> PResult<()> {
        if !self.at(Punct::LBrace)? {
            // Keywords like `photons` may also appear without a block.
            let _ = what;
            return Ok(());
        }
        self.bump();
        self.skip_rest_of_block(span)
    }

    /// Skips to the `}` matching an already consumed `{`.
    pub fn skip_rest_of_block(&mut self, span: Span) -> PResult<()> {
        let mut depth = 1u32;
        loop {
            match self.peek()? {
                Tok::P(Punct::LBrace) => depth += 1,
                Tok::P(Punct::RBrace) => {
                    depth -= 1;
                    if depth == 0 {
                        self.bump();
                        return Ok(());
                    }
                }
                Tok::Eof => return Err(self.err(span, "this block is not closed")),
                _ => {}
            }
            self.bump();
        }
    }

    // Not inlined, as `parse_shape_params`.
    #[inline(never)]
    fn parse_mesh(&mut self, span: Span) -> PResult<Obj> {
        // `mesh { MeshIdent modifiers }` copies a declared mesh (POV-Ray
        // accepts no triangles after it).
        if let Tok::Ident(s) = self.peek()? {
            if let Some(Value::Object(o)) = self.lookup(s) {
                if matches!(o.object.as_ref().map(|o| &o.shape), Some(Shape::Mesh(_))) {
                    let o = Rc::unwrap_or_clone(o.clone());
                    self.bump();
                    return Ok(o);
                }
            }
        }
        let mut mesh = Mesh::default();
        let mut index = crate::fxhash::StableHashMap::<[u64; 3], u32>::default();
        let mut vid = |mesh: &mut Mesh, p: DVec3| -> u32 {
            let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            *index.entry(key).or_insert_with(|| {
                mesh.vertices.push(p);
                (mesh.vertices.len() - 1) as u32
            })
        };
        loop {
            let k = self.peek_kw()?;
            match k {
                Some("triangle" | "smooth_triangle") => {
                    let tspan = self.bump().span;
                    self.expect(Punct::LBrace)?;
                    let smooth = k == Some("smooth_triangle");
                    let mut face = MeshFace::default();
                    if smooth {
                        let v = self.points::<6>()?;
                        for (i, slot) in face.v.iter_mut().enumerate() {
                            *slot = vid(&mut mesh, v[2 * i]);
                        }
                        let base = mesh.normals.len() as u32;
                        mesh.normals.extend([v[1], v[3], v[5]]);
                        face.n = Some([base, base + 1, base + 2]);
                    } else {
                        let v = self.points::<3>()?;
                        for (i, slot) in face.v.iter_mut().enumerate() {
                            *slot = vid(&mut mesh, v[i]);
                        }
                    }
                    if self.eat_kw("uv_vectors")? {
                        let base = mesh.uvs.len() as u32;
                        for i in 0..3 {
                            if i > 0 {
                                self.comma()?;
                            }
                            let uv = self.parse_vec2()?;
                            mesh.uvs.push(uv);
                        }
                        face.uv = Some([base, base + 1, base + 2]);
                    }
                    if self.eat_kw("texture")? {
                        let t = self.texture_ident_or_body()?;
                        mesh.textures.push(t);
                        let ti = (mesh.textures.len() - 1) as u32;
                        face.tex = Some([ti; 3]);
                    }
                    self.expect(Punct::RBrace)?;
                    let _ = tspan;
                    self.charge(64, span)?;
                    mesh.faces.push(face);
                }
                Some("inside_vector") => {
                    self.bump();
                    mesh.inside_vector = Some(self.parse_vector()?);
                }
                _ => break,
            }
        }
        Ok(Obj {
            object: Some(Object::new(Shape::Mesh(Box::new(mesh)), span)),
            lights: vec![],
        })
    }

    /// `texture { ... }` or `texture Ident` after the keyword was consumed
    /// (mesh triangles allow the latter).
    fn texture_ident_or_body(&mut self) -> PResult<Texture> {
        if self.at(Punct::LBrace)? {
            return self.parse_texture_body();
        }
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Texture(tx)) = self.lookup(s) {
                let tx = (**tx).clone();
                self.bump();
                return Ok(tx);
            }
        }
        self.unexpected("a texture")
    }

    // Not inlined, as `parse_shape_params`.
    #[inline(never)]
    fn parse_mesh2(&mut self, span: Span) -> PResult<Obj> {
        let mut mesh = Mesh::default();
        let mut normal_idx: Vec<[u32; 3]> = Vec::new();
        let mut uv_idx: Vec<[u32; 3]> = Vec::new();
        loop {
            let k = self.peek_kw()?;
            let kspan = self.span()?;
            match k {
                Some("vertex_vectors" | "normal_vectors") => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let n = self.count(kspan, 24)?;
                    let mut v = Vec::with_capacity(n);
                    for _ in 0..n {
                        self.comma()?;
                        v.push(self.parse_vector()?);
                    }
                    self.eat(Punct::Comma)?;
                    self.expect(Punct::RBrace)?;
                    if k == Some("vertex_vectors") {
                        mesh.vertices = v;
                    } else {
                        mesh.normals = v;
                    }
                }
                Some("uv_vectors") => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let n = self.count(kspan, 16)?;
                    mesh.uvs.reserve_exact(n);
                    for _ in 0..n {
                        self.comma()?;
                        let uv = self.parse_vec2()?;
                        mesh.uvs.push(uv);
                    }
                    self.eat(Punct::Comma)?;
                    self.expect(Punct::RBrace)?;
                }
                Some("texture_list") => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let n = self.count(kspan, 64)?;
                    for _ in 0..n {
                        self.eat(Punct::Comma)?;
                        if !self.eat_kw("texture")? {
                            return self.unexpected("texture");
                        }
                        let t = self.texture_ident_or_body()?;
                        mesh.textures.push(t);
                    }
                    self.eat(Punct::Comma)?;
                    self.expect(Punct::RBrace)?;
                }
                Some("face_indices") => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let n = self.count(kspan, 48)?;
                    mesh.faces.reserve_exact(n);
                    for _ in 0..n {
                        self.comma()?;
                        let v = self.index3()?;
                        let mut face = MeshFace {
                            v,
                            ..Default::default()
                        };
                        // Up to three texture indices may follow the face,
                        // only when there is a texture_list (shapes.inc
                        // writes faces as `F1+A, F2+A`).
                        let mut tex = Vec::new();
                        while tex.len() < 3
                            && !mesh.textures.is_empty()
                            && self.at(Punct::Comma)?
                            && !matches!(self.raw_peek(), Some(Tok::P(Punct::Lt | Punct::RBrace)))
                        {
                            self.bump();
                            tex.push(self.parse_float()? as u32);
                        }
                        face.tex = match tex.len() {
                            0 => None,
                            1 => Some([tex[0]; 3]),
                            2 => Some([tex[0], tex[1], tex[1]]),
                            _ => Some([tex[0], tex[1], tex[2]]),
                        };
                        mesh.faces.push(face);
                    }
                    self.eat(Punct::Comma)?;
                    self.expect(Punct::RBrace)?;
                }
                Some("normal_indices" | "uv_indices") => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let n = self.count(kspan, 12)?;
                    let mut list = Vec::with_capacity(n);
                    for _ in 0..n {
                        self.comma()?;
                        list.push(self.index3()?);
                    }
                    self.eat(Punct::Comma)?;
                    self.expect(Punct::RBrace)?;
                    if k == Some("normal_indices") {
                        normal_idx = list;
                    } else {
                        uv_idx = list;
                    }
                }
                Some("inside_vector") => {
                    self.bump();
                    mesh.inside_vector = Some(self.parse_vector()?);
                }
                _ => break,
            }
        }
        // Without normal_indices, normals are indexed like the vertices.
        let nv = mesh.vertices.len();
        for (i, f) in mesh.faces.iter_mut().enumerate() {
            if let Some(n) = normal_idx.get(i) {
                f.n = Some(*n);
            } else if !mesh.normals.is_empty() && mesh.normals.len() == nv {
                f.n = Some(f.v);
            }
            if let Some(uv) = uv_idx.get(i) {
                f.uv = Some(*uv);
            } else if !mesh.uvs.is_empty() && mesh.uvs.len() == nv {
                f.uv = Some(f.v);
            }
        }
        for f in &mesh.faces {
            if f.v.iter().any(|&v| v as usize >= nv) {
                return Err(self.err(
                    span,
                    format!("mesh2 face index out of range (there are {nv} vertices)"),
                ));
            }
        }
        Ok(Obj {
            object: Some(Object::new(Shape::Mesh(Box::new(mesh)), span)),
            lights: vec![],
        })
    }

    /// The element count that opens a mesh2 list, checked against the budget.
    fn count(&mut self, span: Span, elem: u64) -> PResult<usize> {
        let n = self.parse_float()?;
        if !(0.0..=u32::MAX as f64).contains(&n) {
            return Err(self.err(span, format!("invalid element count {n}")));
        }
        self.charge(n as u64 * elem, span)?;
        Ok(n as usize)
    }

    fn index3(&mut self) -> PResult<[u32; 3]> {
        let c = self.parse_num()?.components(3);
        Ok([
            c[0].max(0.0) as u32,
            c[1].max(0.0) as u32,
            c[2].max(0.0) as u32,
        ])
    }

    /// `light_source { location, color MODIFIERS }` after `{`.
    // Not inlined, as `parse_shape_params`.
    #[inline(never)]
    pub fn parse_light_body(&mut self, span: Span) -> PResult<LightSource> {
        let mut l = LightSource {
            span,
            ..Default::default()
        };
        // `light_source { Ident ... }` copies a declared light.
        let t = self.peek_token()?;
        let mut from_ident = false;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Object(o)) = self.lookup(s) {
                if let Some(first) = o.lights.first() {
                    l = first.clone();
                    self.bump();
                    from_ident = true;
                }
            }
        }
        if !from_ident {
            l.location = self.parse_vector()?;
            self.eat(Punct::Comma)?;
            l.color = self.parse_color()?;
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(l);
            }
            if let Some(m) = self.parse_transform_item()? {
                l.transform(&m);
                continue;
            }
            let kspan = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a light_source modifier or '}'");
            };
            match k {
                "color" | "colour" | "rgb" | "rgbf" | "rgbt" | "rgbft" | "srgb" => {
                    l.color = self.parse_color()?
                }
                "spotlight" => {
                    self.bump();
                    l.kind = LightKind::Spot;
                }
                "cylinder" => {
                    self.bump();
                    l.kind = LightKind::Cylinder;
                }
                "parallel" => {
                    self.bump();
                    l.parallel = true;
                }
                "shadowless" => {
                    self.bump();
                    l.shadowless = true;
                }
                "point_at" => {
                    self.bump();
                    l.point_at = self.parse_vector()?;
                }
                "radius" => {
                    self.bump();
                    l.radius = self.parse_float()?;
                }
                "falloff" => {
                    self.bump();
                    l.falloff = self.parse_float()?;
                }
                "tightness" => {
                    self.bump();
                    l.tightness = self.parse_float()?;
                }
                "fade_distance" => {
                    self.bump();
                    l.fade_distance = Some(self.parse_float()?);
                }
                "fade_power" => {
                    self.bump();
                    l.fade_power = Some(self.parse_float()?);
                }
                "area_light" => {
                    self.bump();
                    let axis1 = self.parse_vector()?;
                    self.comma()?;
                    let axis2 = self.parse_vector()?;
                    self.comma()?;
                    let size1 = self.parse_float()?.max(1.0) as u32;
                    self.comma()?;
                    let size2 = self.parse_float()?.max(1.0) as u32;
                    l.area = Some(scene::AreaLight {
                        axis1,
                        axis2,
                        size1,
                        size2,
                        adaptive: None,
                        jitter: false,
                        circular: false,
                        orient: false,
                    });
                }
                "adaptive" | "jitter" | "circular" | "orient" => {
                    self.bump();
                    let v = if k == "adaptive" {
                        self.parse_float()?
                    } else {
                        f64::from(u8::from(self.opt_bool()?))
                    };
                    match l.area.as_mut() {
                        Some(a) => match k {
                            "adaptive" => a.adaptive = Some(v.max(0.0) as u32),
                            "jitter" => a.jitter = v != 0.0,
                            "circular" => a.circular = v != 0.0,
                            _ => a.orient = v != 0.0,
                        },
                        None => self.warn(kspan, format!("'{k}' without area_light is ignored")),
                    }
                }
                "area_illumination" => {
                    self.bump();
                    self.opt_bool()?;
                    self.unsupported("area_illumination", kspan);
                }
                "looks_like" | "projected_through" => {
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let o = self.parse_object_statement()?;
                    // Further modifiers may follow the object inside the block.
                    let mut o = o;
                    self.object_modifiers(&mut o, k)?;
                    if let Some(obj) = o.object {
                        if k == "looks_like" {
                            l.looks_like = Some(Box::new(obj));
                        } else {
                            l.projected_through = Some(Box::new(obj));
                        }
                    }
                }
                "media_interaction" => {
                    self.bump();
                    l.media_interaction = self.opt_bool()?;
                }
                "media_attenuation" => {
                    self.bump();
                    l.media_attenuation = self.opt_bool()?;
                }
                "photons" => {
                    self.bump();
                    self.unsupported("photons", kspan);
                    self.skip_block(kspan, "photons")?;
                }
                _ => return self.unexpected("a light_source modifier or '}'"),
            }
        }
    }

    /// `material { [Ident] texture { } interior { } ... }` after the keyword.
    pub fn parse_material_body(&mut self) -> PResult<Material> {
        self.expect(Punct::LBrace)?;
        let mut m = Material::default();
        let span = self.span()?;
        match self.take_ident_value()? {
            Some(Value::Material(x)) => m = (*x).clone(),
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a material but found a {}", other.type_name()),
                ))
            }
            None => {}
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(m);
            }
            if let Some(x) = self.parse_transform_item()? {
                for t in m.texture.iter_mut().chain(m.interior_texture.iter_mut()) {
                    t.transform(&x);
                }
                continue;
            }
            match self.peek_kw()? {
                Some("texture") => {
                    self.bump();
                    let t = self.parse_texture_body()?;
                    m.texture = Some(match m.texture.take() {
                        None => t,
                        Some(old) => layer(old, t),
                    });
                }
                Some("interior_texture") => {
                    self.bump();
                    m.interior_texture = Some(self.parse_texture_body()?);
                }
                Some("interior") => {
                    self.bump();
                    m.interior = Some(self.parse_interior_body(m.interior.take())?);
                }
                _ => return self.unexpected("texture, interior or '}'"),
            }
        }
    }
}

fn unreachable_obj() -> Obj {
    Obj {
        object: None,
        lights: Vec::new(),
    }
}

/// Lays texture `t` over `old` (later textures are upper layers).
pub fn layer(old: Texture, t: Texture) -> Texture {
    let added = match &t {
        Texture::Plain(_) => 1,
        Texture::Layered(l) => l.len(),
        Texture::Patterned(_) => 0,
    };
    let mut layers = match old {
        Texture::Layered(mut l) => {
            l.reserve(added);
            l
        }
        // Room for the layers there are: a vector grown from one layer
        // would have room for four.
        Texture::Plain(p) => {
            let mut l = Vec::with_capacity(1 + added);
            l.push(*p);
            l
        }
        other => return other_layered(other, t),
    };
    match t {
        Texture::Plain(p) => layers.push(*p),
        Texture::Layered(l) => layers.extend(l),
        other => return other,
    }
    Texture::Layered(layers)
}

fn other_layered(_old: Texture, t: Texture) -> Texture {
    // POV-Ray cannot layer over a patterned texture; the new one wins.
    t
}

/// POV-Ray 3.0's `ior` and `caustics` in an object's finish set its
/// interior, overriding `interior { }` in either order; the first layer
/// that has one counts. Measured in POV-Ray 3.7: finish `caustics c` draws
/// the highlight of interior `caustics c/45` (docs/architecture.md, Rules).
fn legacy_finish_interior(o: &mut scene::Object) {
    /// Calls `f` on every finish of `t`, layers and map entries in order,
    /// except in a map `seen` holds: one already walked, which a later
    /// walk could only repeat (declared texture maps are shared, so a map
    /// may be reached by 2^n paths).
    fn finishes(
        t: &Texture,
        seen: &mut crate::fxhash::StableHashSet<*const ()>,
        f: &mut impl FnMut(&scene::Finish),
    ) {
        match t {
            Texture::Plain(p) => f(&p.finish),
            Texture::Layered(l) => l.iter().for_each(|p| f(&p.finish)),
            Texture::Patterned(p) => {
                if seen.insert(std::sync::Arc::as_ptr(p.map.shared()).cast()) {
                    p.map
                        .entries()
                        .iter()
                        .for_each(|(_, t)| finishes(t, seen, f));
                }
            }
        }
    }
    let Some(t) = &o.texture else { return };
    // The first finish that sets each wins.
    let (mut ior, mut caustics) = (None, None);
    finishes(t, &mut Default::default(), &mut |f| {
        ior = ior.or(f.ior);
        caustics = caustics.or(f.caustics);
    });
    if ior.is_none() && caustics.is_none() {
        return;
    }
    let i = o.interior.get_or_insert_with(Box::default);
    if let Some(v) = ior {
        i.ior = v;
    }
    if let Some(v) = caustics {
        i.caustics = v / 45.0;
    }
}

/// The layer that `pigment`, `normal` and `finish` after a texture modify:
/// the texture itself, or the last of its layers (none of a patterned one).
fn top_layer(t: &Texture) -> Option<&scene::PlainTexture> {
    match t {
        Texture::Plain(p) => Some(&**p),
        Texture::Layered(l) => l.last(),
        Texture::Patterned(_) => None,
    }
}

fn top_layer_mut(t: &mut Texture) -> Option<&mut scene::PlainTexture> {
    match t {
        Texture::Plain(p) => Some(&mut **p),
        Texture::Layered(l) => l.last_mut(),
        Texture::Patterned(_) => None,
    }
}

/// How many terms a polynomial of `order` in x, y, z has.
fn poly_term_count(order: u32) -> usize {
    ((order + 1) * (order + 2) * (order + 3) / 6) as usize
}

/// The position of x^i y^j z^k in POV-Ray's `poly` coefficient order (the
/// power of x descending, then of y, then of z); `None` above `order`.
fn poly_term_index(order: u32, [i, j, k]: [u32; 3]) -> Option<usize> {
    if i + j + k > order {
        return None;
    }
    // Before x^i come the terms with a higher power of x: those of x^a hold
    // every y, z term of degree up to order - a.
    let mut index: usize = (i + 1..=order)
        .map(|a| ((order - a + 1) * (order - a + 2) / 2) as usize)
        .sum();
    // Within x^i, y^j' for j' > j comes first, with r - j' + 1 terms each.
    let r = order - i;
    index += (j + 1..=r).map(|jj| (r - jj + 1) as usize).sum::<usize>();
    // Within x^i y^j, z descends from r - j.
    index += (r - j - k) as usize;
    Some(index)
}

/// A process-wide fresh light_group id (ids only need to differ).
fn next_light_group() -> u32 {
    use std::sync::atomic::{AtomicU32, Ordering};
    static NEXT: AtomicU32 = AtomicU32::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Adds an enclosing group's id to every light_group tag in a subtree: a
/// nested group is lit by its parents' lights, the global ones included
/// when a parent has `global_lights on` (measured).
fn add_enclosing_group(o: &mut Object, id: u32, global: bool) {
    if let Some(g) = &mut o.light_group {
        g.ids.push(id);
        g.global_lights |= global;
    }
    match &mut o.shape {
        Shape::Union(c) | Shape::Merge(c) | Shape::Intersection(c) | Shape::Difference(c) => {
            for child in c {
                add_enclosing_group(child, id, global);
            }
        }
        _ => {}
    }
}
