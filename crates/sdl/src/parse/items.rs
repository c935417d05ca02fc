//! Scene-level statements and the remaining value kinds.
//!
//! ```pov
//! camera { [perspective|orthographic|fisheye|...] location V look_at V
//!          direction V right V up V sky V angle F TRANSFORMS }
//! global_settings { assumed_gamma 1.0 max_trace_level 5 ambient_light C ... }
//! background { color C }     sky_sphere { pigment { } }
//! fog { fog_type 1 distance F color C }   rainbow { direction V angle F width F ... }
//! spline { cubic_spline 0, <0,0,0> 1, <1,1,0> }
//! ```
//!
//! Camera modifiers apply in order, as in POV-Ray, except transforms, which
//! apply at the end of the block: `look_at` turns the
//! direction towards the point keeping the lengths of direction, right and
//! up, using `sky` for up, and keeps the handedness of the vectors before
//! it; `angle` sets the direction's length from the right vector's length
//! as it is at that point (`|direction| = 0.5 |right| / tan(angle / 2)`).

use std::rc::Rc;

use scene::{
    Camera, CameraKind, Color, DAffine3, DVec3, Fog, MeshCamera, Rainbow, SkySphere, Transform,
};

use super::object::{is_object_keyword, MAX_OBJECT_DEPTH};
use super::{PResult, Parser};
use crate::lexer::{Interner, Punct, Tok};
use crate::source::Span;
use crate::value::{Spline, SplineKind, Value};

/// Top-level objects a scene's object list has room for from the start
/// (2.5 KB of the heap), after its first growth (20 KB of the heap), and
/// after its second (a fresh mapping). A first room of 64 put the
/// scene's next allocations 20 KB further on, and a small scene's heap
/// over a page more than it needed.
const FIRST_OBJECTS: usize = 8;
const GROWN_OBJECTS: usize = 64;
const TOP_LEVEL_OBJECTS: usize = 4096;

impl<'o> Parser<'o> {
    /// Top-level statements up to the end of the scene file.
    pub fn parse_scene(&mut self) -> PResult<()> {
        // Room for the objects of small scenes, reserved before the first.
        // An object is 320 bytes, and a vector grown by doubling copied
        // float5's 2,700 into fresh pages at every step (about 320 page
        // faults of its 730), so the list grows in two steps, to 64 and
        // then to 4096 at once, whose pages no object reaches are never
        // touched.
        // A first reserve that large was a fresh 1.3 MB mapping for every
        // scene, a system call and a page fault.
        self.scene.objects.reserve(FIRST_OBJECTS);
        loop {
            let t = self.peek_token()?;
            match t.tok {
                Tok::Eof => {
                    if let Some(c) = self.conds.last() {
                        return Err(self.err(c.span(), "this block has no #end"));
                    }
                    break;
                }
                Tok::P(Punct::Semi) => {
                    self.bump();
                }
                Tok::Ident(s) => match Interner::keyword(s) {
                    Some(k) => self.scene_statement(k, t.span)?,
                    None => return Err(self.top_level_identifier(s, t.span)),
                },
                _ => return self.unexpected("an object or scene statement"),
            }
        }
        self.finish_scene();
        Ok(())
    }

    /// The error for an identifier where a statement belongs.
    #[cold]
    #[inline(never)]
    fn top_level_identifier(
        &self,
        s: crate::lexer::Sym,
        span: Span,
    ) -> Box<crate::diag::Diagnostic> {
        let name = self.interner.str(s).to_string();
        match self.lookup(s) {
            Some(Value::Object(_)) => self.err(
                span,
                format!("an object identifier must be used as object {{ {name} }}"),
            ),
            Some(v) => self.err(
                span,
                format!(
                    "unexpected {} identifier '{name}' at the top level",
                    v.type_name()
                ),
            ),
            None => self.undeclared(span, s),
        }
    }

    #[inline(never)]
    fn finish_scene(&mut self) {
        let dt = scene::Texture::Plain(Box::new(self.default_texture.clone()));
        for o in &mut self.scene.objects {
            if o.texture.is_none() {
                o.texture = Some(dt.clone());
            }
        }
        self.scene.version = self.version;
    }

    /// Not inlined: its locals (the object just read) would otherwise
    /// stay in `parse_scene`'s frame, under every directive of the scene
    /// and so at the bottom of nearly every chain of the parse's frames.
    #[inline(never)]
    fn scene_statement(&mut self, k: &'static str, span: Span) -> PResult<()> {
        if is_object_keyword(k) {
            let o = self.parse_object(k)?;
            let light_objects = o.lights.iter().flat_map(|l| {
                l.looks_like
                    .iter()
                    .chain(&l.projected_through)
                    .map(|b| &**b)
            });
            for obj in o.object.iter().chain(light_objects) {
                let depth = obj.depth();
                if depth > MAX_OBJECT_DEPTH {
                    return Err(self.err(
                        obj.span,
                        format!(
                            "this object's tree (its CSG, textures, maps, patterns and \
                             functions) is {depth} levels deep, deeper than {MAX_OBJECT_DEPTH}"
                        ),
                    ));
                }
            }
            if let Some(obj) = o.object {
                let n = self.scene.objects.len();
                if n == self.scene.objects.capacity() && n < TOP_LEVEL_OBJECTS {
                    let room = if n < GROWN_OBJECTS {
                        GROWN_OBJECTS
                    } else {
                        TOP_LEVEL_OBJECTS
                    };
                    self.scene.objects.reserve_exact(room - n);
                }
                self.scene.objects.push(obj);
            }
            self.scene.lights.extend(o.lights);
            return Ok(());
        }
        self.scene_item(k, span)
    }

    /// A top-level statement other than an object. Not inlined into
    /// `parse_scene`: its values (a camera, a sky sphere, a fog ...) would
    /// make that frame, live through every object's parse, 2 KB larger.
    #[inline(never)]
    fn scene_item(&mut self, k: &'static str, span: Span) -> PResult<()> {
        match k {
            "camera" => {
                self.bump();
                self.scene.camera = self.parse_camera(span)?;
            }
            "global_settings" => {
                self.bump();
                self.parse_global_settings()?;
            }
            "background" => {
                self.bump();
                self.expect(Punct::LBrace)?;
                let c = self.parse_color()?;
                self.expect(Punct::RBrace)?;
                self.scene.background = Some(c);
            }
            "fog" => {
                self.bump();
                let f = self.parse_fog()?;
                self.scene.fogs.push(f);
            }
            "rainbow" => {
                self.bump();
                let r = self.parse_rainbow()?;
                self.scene.rainbows.push(r);
            }
            "sky_sphere" => {
                self.bump();
                let s = self.parse_sky_sphere()?;
                self.scene.sky_sphere = Some(s);
            }
            "media" => {
                self.bump();
                let m = self.parse_media_body()?;
                self.scene.media.push(m);
            }
            "photons" | "radiosity" => {
                self.bump();
                self.unsupported(k, span);
                self.skip_block(span, k)?;
            }
            // Pre-3.0 syntax: directive words without '#'.
            "default" | "declare" | "local" | "include" | "version" => {
                let t = self.bump();
                self.warn_once(
                    "directive-without-hash",
                    span,
                    format!("'{k}' without '#' is obsolete syntax"),
                );
                if let Tok::Ident(s) = t.tok {
                    self.directive_pub(s, span)?;
                }
            }
            _ => {
                return Err(self.err(
                    span,
                    format!("expected an object or scene statement but found keyword '{k}'"),
                ))
            }
        }
        Ok(())
    }

    /// A value introduced by keyword `k` (for `#declare` and macro
    /// arguments); `None` when `k` starts a numeric or string expression.
    pub fn parse_keyword_value(&mut self, k: &'static str, span: Span) -> PResult<Option<Value>> {
        if is_object_keyword(k) {
            return self.object_value(k);
        }
        self.non_object_value(k, span)
    }

    /// Apart from `non_object_value`, so that the temporaries of the other
    /// kinds of value do not sit in the frames under an object's parse.
    #[inline(never)]
    fn object_value(&mut self, k: &'static str) -> PResult<Option<Value>> {
        let o = self.parse_object(k)?;
        Ok(Some(Value::Object(Rc::new(o))))
    }

    #[inline(never)]
    fn non_object_value(&mut self, k: &'static str, span: Span) -> PResult<Option<Value>> {
        let v = match k {
            "texture" => {
                self.bump();
                let mut t = self.parse_texture_body()?;
                // `#declare T = texture { } texture { }` declares layers; the
                // raw lookahead does not run a following directive early.
                while self.raw_peek_keyword() == Some("texture") {
                    self.bump_raw()?;
                    let top = self.parse_texture_body()?;
                    t = super::object::layer(t, top);
                }
                Value::Texture(Rc::new(t))
            }
            "pigment" => {
                self.bump();
                Value::Pigment(Rc::new(self.parse_pigment_body()?))
            }
            "normal" => {
                self.bump();
                Value::Normal(Rc::new(self.parse_normal_body()?))
            }
            "finish" => {
                self.bump();
                // A declared finish starts from the #default finish, as in
                // POV-Ray 3.7 (measured: `#default { finish { ambient 0 } }`
                // then `#declare F = finish { diffuse 0.7 }` has ambient 0).
                let base = self.default_texture.finish.clone();
                Value::Finish(self.parse_finish_body(Some(base))?)
            }
            "interior" => {
                self.bump();
                Value::Interior(Rc::new(self.parse_interior_body(None)?))
            }
            "material" => {
                self.bump();
                Value::Material(Rc::new(self.parse_material_body()?))
            }
            "camera" => {
                self.bump();
                Value::Camera(Rc::new(self.parse_camera(span)?))
            }
            "transform" => {
                self.bump();
                Value::Transform(Rc::new(self.parse_transform_value()?))
            }
            "color_map" | "colour_map" | "pigment_map" | "normal_map" | "texture_map"
            | "slope_map" => self.parse_map_value(k)?,
            "spline" => {
                self.bump();
                Value::Spline(Rc::new(self.parse_spline()?))
            }
            "function" => {
                self.bump();
                Value::Function(self.parse_function_body()?)
            }
            "array" => {
                self.bump();
                self.parse_array(span)?
            }
            "fog" => {
                self.bump();
                Value::Fog(Rc::new(self.parse_fog()?))
            }
            "rainbow" => {
                self.bump();
                Value::Rainbow(Rc::new(self.parse_rainbow()?))
            }
            "sky_sphere" => {
                self.bump();
                Value::SkySphere(Rc::new(self.parse_sky_sphere()?))
            }
            "media" => {
                self.bump();
                Value::Media(Rc::new(self.parse_media_body()?))
            }
            "density" => {
                self.bump();
                Value::Density(Rc::new(self.parse_density_body()?))
            }
            "density_map" => {
                self.bump();
                Value::DensityMap(self.density_map_body()?)
            }
            "photons" | "interior_texture" | "radiosity" => {
                self.bump();
                self.unsupported(k, span);
                self.skip_block(span, k)?;
                Value::Unsupported(k)
            }
            _ => return Ok(None),
        };
        Ok(Some(v))
    }

    pub fn parse_camera(&mut self, span: Span) -> PResult<Camera> {
        self.expect(Punct::LBrace)?;
        let mut c = Camera {
            span,
            ..Default::default()
        };
        let mut from_identifier = false;
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Camera(x)) = self.lookup(s) {
                c = (**x).clone();
                self.bump();
                from_identifier = true;
            }
        }
        // An orthographic camera with `angle` is sized at the end, from the
        // distance to the final look_at point (measured with POV-Ray: the
        // order of angle and look_at does not matter).
        let mut ortho_angle = None;
        // A perspective camera's angle sets the direction's length at the
        // end, from the final right vector (measured: `angle 55 right x*2`
        // and `angle 55 direction z*3` render as with angle last).
        let mut persp_angle: Option<f64> = None;
        // An orthographic camera with neither right nor up written (nor
        // angle) keeps the perspective camera's view at the look_at
        // distance (measured: location <0,0,-6> look_at 0 sees 8 x 6 units;
        // with `right x*1.33` written, 1.33 x 1). A declared camera was
        // sized when it was declared.
        let mut right_or_up_written = from_identifier;
        // look_at turns the camera at the end of the block, after every
        // vector (measured: `look_at 0 right x*4/3` renders as `right
        // x*4/3 look_at 0`, likewise for up, direction and sky).
        let mut pending_look_at = None;
        // POV-Ray applies the camera's transforms after everything else,
        // whatever their place in the block (measured: `rotate` before
        // `look_at` still turns the looked-at view).
        let mut transform = DAffine3::IDENTITY;
        loop {
            if self.eat(Punct::RBrace)? {
                if let Some(at) = pending_look_at {
                    look_at(&mut c, at);
                }
                if c.kind == CameraKind::Orthographic {
                    let a = ortho_angle.or_else(|| {
                        (!right_or_up_written).then(|| {
                            2.0 * crate::math::atan2(0.5 * c.right.length(), c.direction.length())
                                .to_degrees()
                        })
                    });
                    if let Some(a) = a {
                        orthographic_angle(&mut c, a);
                    }
                }
                if let (CameraKind::Perspective, Some(a)) = (c.kind, persp_angle) {
                    let len = 0.5 * c.right.length() / crate::math::tan(a.to_radians() / 2.0);
                    c.direction = c.direction.normalize_or_zero() * len;
                }
                transform_camera(&mut c, &transform);
                return Ok(c);
            }
            if let Some(m) = self.parse_transform_item()? {
                transform = m * transform;
                continue;
            }
            let kspan = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a camera item or '}'");
            };
            self.bump();
            match k {
                "perspective" => c.kind = CameraKind::Perspective,
                "orthographic" => c.kind = CameraKind::Orthographic,
                "fisheye" => c.kind = CameraKind::Fisheye,
                "ultra_wide_angle" => c.kind = CameraKind::UltraWideAngle,
                "omnimax" => c.kind = CameraKind::Omnimax,
                "panoramic" => c.kind = CameraKind::Panoramic,
                "spherical" => c.kind = CameraKind::Spherical,
                "cylinder" => {
                    c.kind = CameraKind::Cylinder(self.parse_float()?.clamp(1.0, 4.0) as u8)
                }
                "mesh_camera" => {
                    c.kind = CameraKind::Mesh;
                    c.mesh = Some(self.parse_mesh_camera()?);
                }
                "smooth" => {
                    if let Some(m) = &mut c.mesh {
                        m.smooth = true;
                    }
                }
                "location" => c.location = self.parse_vector()?,
                "direction" => c.direction = self.parse_vector()?,
                "right" => {
                    c.right = self.parse_vector()?;
                    right_or_up_written = true;
                }
                "up" => {
                    c.up = self.parse_vector()?;
                    right_or_up_written = true;
                }
                "sky" => c.sky = self.parse_vector()?,
                "look_at" => {
                    let at = self.parse_vector()?;
                    c.look_at = at;
                    pending_look_at = Some(at);
                }
                "angle" => {
                    // `angle` alone is allowed for orthographic cameras: it
                    // then keeps the view of the perspective camera.
                    let a = if self.starts_float()? {
                        Some(self.parse_float()?)
                    } else {
                        None
                    };
                    if let Some(a) = a {
                        c.angle = Some(a);
                        if self.starts_float()? || self.at(Punct::Comma)? {
                            self.eat(Punct::Comma)?;
                            c.v_angle = Some(self.parse_float()?);
                        }
                    }
                    match c.kind {
                        CameraKind::Perspective => {
                            let a = a.unwrap_or(0.0);
                            if !(0.0..180.0).contains(&a) || a == 0.0 {
                                return Err(self.err(
                                    kspan.to(self.last_span()),
                                    "a perspective camera's angle must be between 0 and 180 degrees",
                                ));
                            }
                            persp_angle = Some(a);
                        }
                        CameraKind::Orthographic => {
                            let default = 2.0
                                * crate::math::atan2(0.5 * c.right.length(), c.direction.length())
                                    .to_degrees();
                            ortho_angle = Some(a.unwrap_or(default));
                        }
                        _ => {}
                    }
                }
                "aperture" => c.aperture = self.parse_float()?,
                "blur_samples" => {
                    let a = self.parse_float()?;
                    if self.eat(Punct::Comma)? {
                        let b = self.parse_float()?;
                        c.blur_samples = (a.max(0.0) as u32, b.max(0.0) as u32);
                    } else {
                        // POV-Ray's default minimum: 4, or 7 from 7 samples on.
                        let max = a.max(0.0) as u32;
                        c.blur_samples = (if max < 7 { 4 } else { 7 }, max);
                    }
                }
                "focal_point" => c.focal_point = self.parse_vector()?,
                "confidence" => c.confidence = self.parse_float()?,
                "variance" => c.variance = self.parse_float()?,
                "normal" => {
                    let n = self.parse_normal_body()?;
                    c.normal = Some(n);
                }
                "bokeh" => {
                    self.unsupported("camera bokeh", kspan);
                    self.skip_block(kspan, k)?;
                }
                _ => return Err(self.err(kspan, format!("unexpected '{k}' in a camera"))),
            }
        }
    }

    /// `mesh_camera { RAYS DISTRIBUTION [DISTANCE] mesh { Ident TRANSFORMS } ... [smooth] }`
    /// after the keyword.
    fn parse_mesh_camera(&mut self) -> PResult<MeshCamera> {
        self.expect(Punct::LBrace)?;
        let mut m = MeshCamera {
            rays_per_pixel: self.parse_float()?.max(1.0) as u32,
            ..Default::default()
        };
        self.eat(Punct::Comma)?;
        m.distribution = self.parse_float()?.clamp(0.0, 3.0) as u32;
        self.eat(Punct::Comma)?;
        if self.starts_float()? {
            m.max_distance = self.parse_float()?;
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(m);
            }
            let kspan = self.span()?;
            // `smooth` may also stand inside the block, after the meshes
            // (camera/mesh_camera/meshcam_persp_demo_uv.pov; POV-Ray accepts it).
            if self.peek_kw()? == Some("smooth") {
                self.bump();
                m.smooth = true;
                continue;
            }
            if self.peek_kw()? != Some("mesh") {
                return self.unexpected("mesh { }, smooth or '}' in mesh_camera");
            }
            self.bump();
            self.expect(Punct::LBrace)?;
            let t = self.peek_token()?;
            let mut object = match t.tok {
                Tok::Ident(s) => match self.lookup(s) {
                    Some(Value::Object(o)) => o.object.clone(),
                    _ => None,
                },
                _ => None,
            };
            let Some(mut o) = object.take() else {
                return self.unexpected("a declared mesh identifier");
            };
            self.bump();
            loop {
                if self.eat(Punct::RBrace)? {
                    break;
                }
                match self.parse_transform_item()? {
                    Some(t) => o.transform(&t),
                    None => return self.unexpected("a transform or '}'"),
                }
            }
            match o.shape {
                scene::Shape::Mesh(mut mesh) => {
                    // The object keeps its transform apart from the mesh
                    // data; the camera needs the faces where they are.
                    let world = o.transform.world_from_local;
                    if world != DAffine3::IDENTITY {
                        let normal_from_local = world.matrix3.inverse().transpose();
                        for v in &mut mesh.vertices {
                            *v = world.transform_point3(*v);
                        }
                        for n in &mut mesh.normals {
                            *n = normal_from_local * *n;
                        }
                    }
                    m.meshes.push(*mesh)
                }
                _ => return Err(self.err(kspan, "mesh_camera needs mesh or mesh2 objects")),
            }
        }
    }

    fn parse_global_settings(&mut self) -> PResult<()> {
        self.expect(Punct::LBrace)?;
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(());
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a global setting or '}'");
            };
            self.bump();
            let g = &mut self.scene.global;
            match k {
                "assumed_gamma" => {
                    let v = self.parse_float()?;
                    // As in POV-Ray 3.7, the first one counts: sRGB colours
                    // already converted with it stay right.
                    if self.scene.global.assumed_gamma.is_some() {
                        self.warn(span, "a second assumed_gamma is ignored (the first counts)");
                    } else {
                        self.scene.global.assumed_gamma = Some(v);
                    }
                }
                "max_trace_level" => {
                    let v = self.parse_float()?;
                    self.scene.global.max_trace_level = v.max(1.0) as u32;
                }
                "adc_bailout" => {
                    let v = self.parse_float()?;
                    self.scene.global.adc_bailout = v;
                }
                "ambient_light" => {
                    let c = self.parse_color()?;
                    self.scene.global.ambient_light = c;
                }
                "irid_wavelength" => {
                    let c = self.parse_color()?;
                    self.scene.global.irid_wavelength = c;
                }
                "number_of_waves" => {
                    let span = self.span()?;
                    let v = self.parse_float()?;
                    if v > 10.0 {
                        self.warn_once(
                            "number_of_waves",
                            span,
                            "number_of_waves above 10: strahl knows the frequencies of POV-Ray's \
                             first 10 wave sources only, and uses those 10",
                        );
                    }
                    self.scene.global.number_of_waves = v.max(1.0) as u32;
                }
                "noise_generator" => {
                    let v = self.parse_float()?;
                    self.scene.global.noise_generator = v.clamp(1.0, 3.0) as u32;
                }
                "charset" => {
                    let _ = g;
                    let t = self.peek_kw()?;
                    self.bump();
                    self.scene.global.charset_utf8 = t == Some("utf8");
                }
                "hf_gray_16" => {
                    self.opt_bool()?;
                }
                "max_intersections" | "mm_per_unit" => {
                    self.parse_float()?;
                }
                "radiosity" => {
                    let r = self.parse_radiosity()?;
                    self.scene.global.radiosity = Some(r);
                }
                "photons" | "subsurface" => {
                    self.unsupported(k, span);
                    self.skip_block(span, k)?;
                }
                _ => return Err(self.err(span, format!("unexpected '{k}' in global_settings"))),
            }
        }
    }

    /// `radiosity { ITEMS }` of global_settings (docs/radiosity.md).
    fn parse_radiosity(&mut self) -> PResult<scene::Radiosity> {
        self.expect(Punct::LBrace)?;
        let mut r = scene::Radiosity::default();
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(r);
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a radiosity item or '}'");
            };
            self.bump();
            match k {
                "adc_bailout" => r.adc_bailout = self.parse_float()?,
                "always_sample" => r.always_sample = self.opt_bool()?,
                "brightness" => r.brightness = self.parse_float()?,
                "count" => {
                    r.count = self.parse_float()?.clamp(1.0, 65536.0) as u32;
                    if self.eat(Punct::Comma)? {
                        self.parse_float()?;
                        self.warn_once(
                            "radiosity count pool",
                            span,
                            "radiosity count's second value (the direction pool) is ignored",
                        );
                    }
                }
                "error_bound" => r.error_bound = self.parse_float()?,
                "gray_threshold" => r.gray_threshold = self.parse_float()?.clamp(0.0, 1.0),
                "low_error_factor" => r.low_error_factor = self.parse_float()?,
                "max_sample" => r.max_sample = self.parse_float()?,
                "maximum_reuse" => r.maximum_reuse = self.parse_float()?,
                "minimum_reuse" => r.minimum_reuse = self.parse_float()?,
                "nearest_count" => {
                    r.nearest_count = self.parse_float()?.clamp(1.0, 20.0) as u32;
                    if self.eat(Punct::Comma)? {
                        self.parse_float()?;
                    }
                }
                "pretrace_start" => r.pretrace_start = self.parse_float()?,
                "pretrace_end" => r.pretrace_end = self.parse_float()?,
                "recursion_limit" => {
                    r.recursion_limit = self.parse_float()?.clamp(1.0, 20.0) as u32
                }
                "media" => r.media = self.opt_bool()?,
                "normal" => r.normal = self.opt_bool()?,
                "subsurface" => {
                    self.opt_bool()?;
                }
                "save_file" | "load_file" => {
                    self.unsupported(&format!("radiosity {k}"), span);
                    self.parse_string()?;
                }
                _ => return Err(self.err(span, format!("unexpected '{k}' in radiosity"))),
            }
        }
    }

    fn parse_fog(&mut self) -> PResult<Fog> {
        self.expect(Punct::LBrace)?;
        let mut f = Fog {
            fog_type: 1,
            distance: 0.0,
            color: Color::BLACK,
            fog_offset: 0.0,
            fog_alt: 0.0,
            up: DVec3::Y,
            turbulence: None,
            octaves: 6,
            omega: 0.5,
            lambda: 2.0,
            turb_depth: 0.5,
            warp: Vec::new(),
        };
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Fog(x)) = self.lookup(s) {
                f = (**x).clone();
                self.bump();
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(f);
            }
            if let Some(m) = self.parse_transform_item()? {
                f.up = m.transform_vector3(f.up);
                f.warp.push(scene::Warp::Transform(m));
                continue;
            }
            let span = self.span()?;
            match self.peek_kw()? {
                Some(
                    "color" | "colour" | "rgb" | "rgbf" | "rgbt" | "rgbft" | "srgb" | "srgbf"
                    | "srgbt" | "srgbft",
                ) => f.color = self.parse_color()?,
                Some(k) => {
                    self.bump();
                    match k {
                        "fog_type" => f.fog_type = self.parse_float()? as u32,
                        "distance" => f.distance = self.parse_float()?,
                        "fog_offset" => f.fog_offset = self.parse_float()?,
                        "fog_alt" => f.fog_alt = self.parse_float()?,
                        "up" => f.up = self.parse_vector()?,
                        "turbulence" => f.turbulence = Some(self.parse_vector()?),
                        "turb_depth" => f.turb_depth = self.parse_float()?,
                        "octaves" => f.octaves = self.parse_float()?.clamp(1.0, 10.0) as u32,
                        "omega" => f.omega = self.parse_float()?,
                        "lambda" => f.lambda = self.parse_float()?,
                        _ => return Err(self.err(span, format!("unexpected '{k}' in fog"))),
                    }
                }
                None => f.color = self.parse_color()?,
            }
        }
    }

    fn parse_rainbow(&mut self) -> PResult<Rainbow> {
        self.expect(Punct::LBrace)?;
        let mut r = Rainbow {
            direction: DVec3::Z,
            angle: 0.0,
            width: 0.0,
            distance: 0.0,
            jitter: 0.0,
            up: DVec3::Y,
            // Measured: without `arc_angle` the rainbow is a full circle
            // (the manual's default of 180 shows only once it is given).
            arc_angle: 360.0,
            falloff_angle: 360.0,
            color_map: Vec::new(),
        };
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Rainbow(x)) = self.lookup(s) {
                r = (**x).clone();
                self.bump();
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(r);
            }
            if let Some(m) = self.parse_transform_item()? {
                r.direction = m.transform_vector3(r.direction);
                r.up = m.transform_vector3(r.up);
                continue;
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a rainbow item or '}'");
            };
            self.bump();
            match k {
                "direction" => r.direction = self.parse_vector()?,
                "angle" => r.angle = self.parse_float()?,
                "width" => r.width = self.parse_float()?,
                "distance" => r.distance = self.parse_float()?,
                "jitter" => r.jitter = self.parse_float()?,
                "up" => r.up = self.parse_vector()?,
                "arc_angle" => r.arc_angle = self.parse_float()?,
                "falloff_angle" => r.falloff_angle = self.parse_float()?,
                "color_map" | "colour_map" => r.color_map = self.color_map_body()?,
                _ => return Err(self.err(span, format!("unexpected '{k}' in rainbow"))),
            }
        }
    }

    fn parse_sky_sphere(&mut self) -> PResult<SkySphere> {
        self.expect(Punct::LBrace)?;
        let mut s = SkySphere {
            pigments: Vec::new(),
            emission: Color::WHITE,
            transform: Transform::IDENTITY,
        };
        let t = self.peek_token()?;
        if let Tok::Ident(id) = t.tok {
            if let Some(Value::SkySphere(x)) = self.lookup(id) {
                s = (**x).clone();
                self.bump();
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(s);
            }
            if let Some(m) = self.parse_transform_item()? {
                s.transform = s.transform.then(&m);
                for p in &mut s.pigments {
                    p.transform(&m);
                }
                continue;
            }
            let span = self.span()?;
            match self.peek_kw()? {
                Some("pigment") => {
                    self.bump();
                    let p = self.parse_pigment_body()?;
                    s.pigments.push(p);
                }
                Some("emission") => {
                    self.bump();
                    s.emission = self.parse_color()?;
                }
                _ => {
                    return Err(self.err(
                        span,
                        "expected pigment, emission, a transform or '}' in sky_sphere",
                    ))
                }
            }
        }
    }

    /// `spline { [type] T, V [,] T, V ... }` after the keyword.
    pub fn parse_spline(&mut self) -> PResult<Spline> {
        self.expect(Punct::LBrace)?;
        let (mut kind, mut points) = (SplineKind::Linear, Vec::new());
        let t = self.peek_token()?;
        if let Tok::Ident(id) = t.tok {
            if let Some(Value::Spline(x)) = self.lookup(id) {
                kind = x.kind;
                points = x.points().to_vec();
                self.bump();
            }
        }
        loop {
            match self.peek_kw()? {
                Some("linear_spline") => kind = SplineKind::Linear,
                Some("quadratic_spline") => kind = SplineKind::Quadratic,
                Some("cubic_spline" | "bezier_spline") => kind = SplineKind::Cubic,
                Some("natural_spline") => kind = SplineKind::Natural,
                _ => break,
            }
            self.bump();
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(Spline::new(kind, points));
            }
            let span = self.span()?;
            let t = self.parse_float()?;
            self.comma()?;
            let v = self.parse_num()?;
            let n = v.size() as u8;
            points.push((t, v.components(5), n));
            self.eat(Punct::Comma)?;
            self.charge(56, span)?;
        }
    }
}

fn transform_camera(c: &mut Camera, m: &DAffine3) {
    if *m == DAffine3::IDENTITY {
        return;
    }
    c.location = m.transform_point3(c.location);
    c.direction = m.transform_vector3(c.direction);
    c.right = m.transform_vector3(c.right);
    c.up = m.transform_vector3(c.up);
    c.sky = m.transform_vector3(c.sky);
    c.focal_point = m.transform_point3(c.focal_point);
    c.look_at = m.transform_point3(c.look_at);
}

/// `orthographic` with `angle`: the view spans what a perspective camera
/// with that angle sees at the look_at distance (right and up keep their
/// ratio).
fn orthographic_angle(c: &mut Camera, angle: f64) {
    let dist = (c.look_at - c.location).length();
    let width = 2.0 * dist * crate::math::tan(angle.to_radians() / 2.0);
    let rl = c.right.length();
    if rl > 0.0 && width > 0.0 {
        let k = width / rl;
        c.right *= k;
        c.up *= k;
    }
}

/// `look_at`: turn direction, right and up towards `at`, keeping lengths
/// and handedness.
fn look_at(c: &mut Camera, at: DVec3) {
    let (dl, rl, ul) = (c.direction.length(), c.right.length(), c.up.length());
    let handed = c.up.cross(c.direction).dot(c.right);
    let d = (at - c.location).normalize_or_zero();
    if d == DVec3::ZERO {
        return;
    }
    let mut r = c.sky.cross(d).normalize_or_zero();
    if r == DVec3::ZERO {
        // Looking along the sky vector: keep the old right direction.
        r = c.right.normalize_or_zero();
    }
    let u = d.cross(r).normalize_or_zero();
    c.direction = d * dl;
    c.right = r * rl;
    c.up = u * ul;
    // POV-Ray's test (measured over every axis and sign of right, up and
    // direction): only a positive triple product keeps the left-handed view;
    // a degenerate set (up or right along the direction, as in `up z` with
    // the default direction) turns into a right-handed one.
    if handed <= 0.0 {
        c.right = -c.right;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn looked(right: DVec3, up: DVec3, direction: DVec3) -> Camera {
        let mut c = Camera {
            right,
            up,
            direction,
            ..Default::default()
        };
        look_at(&mut c, DVec3::new(1.0, 2.0, 3.0));
        c
    }

    /// The handedness POV-Ray keeps through look_at (measured over every
    /// axis and sign of right and up): the sign of (up x direction) . right,
    /// with a degenerate set turning right-handed.
    #[test]
    fn look_at_handedness() {
        let triple = |c: &Camera| c.up.cross(c.direction).dot(c.right);
        let left = looked(DVec3::X, DVec3::Y, DVec3::Z);
        assert!(triple(&left) > 0.0);
        assert!(triple(&looked(-DVec3::X, DVec3::Y, DVec3::Z)) < 0.0);
        assert!(triple(&looked(DVec3::X, -DVec3::Y, DVec3::Z)) < 0.0);
        assert!(triple(&looked(DVec3::X, DVec3::Y, -DVec3::Z)) < 0.0);
        // `up z` with the default direction (objects/prism3.inc).
        let degenerate = looked(DVec3::X * 4.0 / 3.0, DVec3::Z, DVec3::Z);
        assert!(triple(&degenerate) < 0.0);
        assert!((degenerate.right.length() - 4.0 / 3.0).abs() < 1e-12);
        assert!((degenerate.up.dot(degenerate.direction)).abs() < 1e-12);
    }
}
