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
//! Transforms fold eagerly into the object (`scene::Object::transform`).
//! Shapes strahl does not draw yet are read in full (their blocks are read
//! through the token stream, so loops and macros inside them still run) and
//! become `Shape::Unsupported` with one warning per kind.

use std::rc::Rc;

use scene::{DAffine3, DVec3, LightKind, LightSource, Mesh, MeshFace, Object, Shape, Texture};

use super::{PResult, Parser};
use crate::lexer::{Interner, Punct, Tok};
use crate::source::Span;
use crate::value::{Material, Obj, Value};

const UNSUPPORTED_SHAPES: &[&str] = &[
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
    "polynomial",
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
    ) || UNSUPPORTED_SHAPES.contains(&k)
}

impl<'o> Parser<'o> {
    /// An object statement starting at keyword `k` (not yet consumed).
    pub fn parse_object(&mut self, k: &'static str) -> PResult<Obj> {
        let span = self.bump().span;
        self.enter(span)?;
        let r = self.parse_object_inner(k, span);
        self.leave();
        r
    }

    fn parse_object_inner(&mut self, k: &'static str, span: Span) -> PResult<Obj> {
        self.expect(Punct::LBrace)?;
        if k == "light_source" {
            let l = self.parse_light_body(span)?;
            return Ok(Obj {
                object: None,
                lights: vec![l],
            });
        }
        let mut obj = match k {
            "object" => self.object_ref()?,
            "union" | "merge" | "intersection" | "difference" | "light_group" => {
                return self.parse_csg(k, span)
            }
            "mesh" => self.parse_mesh(span)?,
            "mesh2" => self.parse_mesh2(span)?,
            _ if UNSUPPORTED_SHAPES.contains(&k) => {
                self.unsupported(k, span);
                self.skip_rest_of_block(span)?;
                return Ok(Obj {
                    object: Some(Object::new(Shape::Unsupported(k), span)),
                    lights: vec![],
                });
            }
            _ => {
                let shape = self.parse_shape_params(k, span)?;
                Obj {
                    object: Some(Object::new(shape, span)),
                    lights: vec![],
                }
            }
        };
        self.object_modifiers(&mut obj, k)?;
        Ok(obj)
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
                            Value::Object(o) => Ok(Rc::unwrap_or_clone(o)),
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
                    None => Err(self.err(
                        t.span,
                        format!("undeclared identifier '{}'", self.interner.str(s)),
                    )),
                }
            }
            _ => self.unexpected("an object identifier"),
        }
    }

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
                // POV-Ray normalizes the normal and scales the distance with it.
                Shape::Plane {
                    normal: normal / len,
                    distance: distance * len,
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
                    n: [v[1], v[3], v[5]],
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
            self.warn_once(
                "light_group",
                span,
                "light_group is read as a union; its lights light the whole scene",
            );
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
        match kw {
            "texture" => {
                self.bump();
                let t = self.parse_texture_body()?;
                o.texture = Some(match o.texture.take() {
                    None => t,
                    Some(old) => layer(old, t),
                });
            }
            "pigment" => {
                self.bump();
                let tex = o
                    .texture
                    .get_or_insert_with(|| Texture::Plain(Box::new(self.default_texture.clone())));
                let mut top = top_layer(tex);
                let p = self.parse_pigment_body_from(top.as_ref().map(|t| t.pigment.clone()))?;
                if let Some(t) = top.as_mut() {
                    t.pigment = p;
                }
                set_top_layer(o.texture.as_mut().expect("texture"), top);
            }
            "finish" => {
                self.bump();
                let tex = o
                    .texture
                    .get_or_insert_with(|| Texture::Plain(Box::new(self.default_texture.clone())));
                let mut top = top_layer(tex);
                let f = self.parse_finish_body(top.as_ref().map(|t| t.finish.clone()))?;
                if let Some(t) = top.as_mut() {
                    t.finish = f;
                }
                set_top_layer(o.texture.as_mut().expect("texture"), top);
            }
            "normal" => {
                self.bump();
                let tex = o
                    .texture
                    .get_or_insert_with(|| Texture::Plain(Box::new(self.default_texture.clone())));
                let mut top = top_layer(tex);
                let n = self.parse_normal_body_from(top.as_ref().and_then(|t| t.normal.clone()))?;
                if let Some(t) = top.as_mut() {
                    t.normal = Some(n);
                }
                set_top_layer(o.texture.as_mut().expect("texture"), top);
            }
            "interior_texture" => {
                self.bump();
                o.interior_texture = Some(self.parse_texture_body()?);
            }
            "interior" => {
                self.bump();
                let i = self.parse_interior_body(o.interior.take())?;
                o.interior = Some(i);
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
                    o.interior = Some(i);
                }
            }
            "bounded_by" | "clipped_by" => {
                self.bump();
                self.expect(Punct::LBrace)?;
                let mut list = Vec::new();
                // `clipped_by { bounded_by }` reuses the bounding objects.
                if kw == "clipped_by" && self.eat_kw("bounded_by")? {
                    list = o.bounded_by.clone();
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
                    _ => self.warn(span, format!("'open' has no effect on {k}")),
                }
            }
            "global_lights" => {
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
                        let m = *m;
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
                    let x = *x;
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

    fn parse_mesh(&mut self, span: Span) -> PResult<Obj> {
        let mut mesh = Mesh::default();
        let mut index = std::collections::HashMap::<[u64; 3], u32>::new();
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
                    for _ in 0..n {
                        self.comma()?;
                        let v = self.index3()?;
                        let mut face = MeshFace {
                            v,
                            ..Default::default()
                        };
                        // Up to three texture indices may follow the face.
                        let mut tex = Vec::new();
                        while tex.len() < 3
                            && self.at(Punct::Comma)?
                            && self.raw_peek() != Some(Tok::P(Punct::Lt))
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
        Ok((n as usize).min(1 << 16))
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
                        adaptive: 0,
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
                            "adaptive" => a.adaptive = v.max(0.0) as u32,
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
    let mut layers = match old {
        Texture::Layered(l) => l,
        Texture::Plain(p) => vec![*p],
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

fn top_layer(t: &Texture) -> Option<scene::PlainTexture> {
    match t {
        Texture::Plain(p) => Some((**p).clone()),
        Texture::Layered(l) => l.last().cloned(),
        Texture::Patterned(_) => None,
    }
}

fn set_top_layer(t: &mut Texture, top: Option<scene::PlainTexture>) {
    let Some(top) = top else { return };
    match t {
        Texture::Plain(p) => **p = top,
        Texture::Layered(l) => {
            if let Some(last) = l.last_mut() {
                *last = top;
            }
        }
        Texture::Patterned(_) => {}
    }
}
