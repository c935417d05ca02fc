//! Textures, pigments, normals, finishes, interiors, patterns and maps.
//!
//! ```pov
//! texture { [Ident] pigment { } normal { } finish { } TRANSFORMS }
//! texture { PATTERN texture_map { [0 T1] [1 T2] } }   texture { checker texture { } texture { } }
//! pigment { [Ident] COLOR | PATTERN [color_map { [0 rgb 0] [1 rgb 1] } | pigment_map { }] MODIFIERS }
//! pigment { checker color Red color White }   pigment { image_map { png "a.png" } }
//! normal  { PATTERN [BUMP_SIZE] [slope_map { }] | bump_map { } MODIFIERS }
//! finish  { [Ident] ambient C diffuse [albedo] F [, F] phong F reflection { MIN, MAX fresnel } ... }
//! interior { ior F caustics F dispersion F fade_distance F fade_power F fade_color C media { } }
//!
//! MODIFIERS: turbulence V octaves N omega F lambda F frequency F phase F
//!   ramp_wave | triangle_wave | sine_wave | scallop_wave | cubic_wave | poly_wave F
//!   warp { ... } TRANSFORMS quick_color C noise_generator N
//! ```
//!
//! A pattern given without a map has an empty map: the renderer then uses
//! the pattern's built-in default colours.

use std::rc::Rc;
use std::sync::Arc;

use scene::{
    BlackHoleCell, Color, ColorMap, DVec3, Finish, ImageMap, Interior, Media, Normal, NormalKind,
    Pattern, PatternSpec, PatternedTexture, Pigment, PigmentKind, Reflection, Scattering,
    SharedMap, Texture, Transform, Warp, WaveType,
};

use super::{PResult, Parser};
use crate::lexer::{Interner, Punct, Tok};
use crate::source::Span;
use crate::value::{Num, Value};

const IMAGE_TYPES: &[&str] = &[
    "gif", "tga", "iff", "ppm", "pgm", "png", "jpeg", "tiff", "sys", "exr", "hdr",
];

/// What a pattern's values select from.
enum MapSel {
    None,
    Colors(ColorMap),
    Pigments(Vec<(f64, Pigment)>),
    Normals(Vec<(f64, Normal)>),
    Textures(Vec<(f64, Texture)>),
}

impl<'o> Parser<'o> {
    // ----- texture -------------------------------------------------------

    /// `{ ... }` of a texture (the keyword was consumed).
    pub fn parse_texture_body(&mut self) -> PResult<Texture> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let r = self.texture_contents(Punct::RBrace);
        self.leave();
        r
    }

    /// Texture items up to and including `close`.
    fn texture_contents(&mut self, close: Punct) -> PResult<Texture> {
        let mut tex: Option<Texture> = None;
        // `uv_mapping` may come first, before the texture's pattern.
        let mut uv_mapping: Option<Span> = None;
        let span = self.span()?;
        if self.eat_kw("uv_mapping")? {
            uv_mapping = Some(span);
        }
        let span = self.span()?;
        match self.take_ident_value()? {
            Some(Value::Texture(x)) => tex = Some((*x).clone()),
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a texture but found a {}", other.type_name()),
                ))
            }
            None => {}
        }
        // A patterned texture: `PATTERN texture_map { }` or block textures.
        if tex.is_none() {
            if let Some(k) = self.peek_kw()? {
                if k == "tiles" {
                    // Obsolete `tiles { TEXTURE... tile2 TEXTURE... }`: a
                    // checker of textures, each tile's textures layered.
                    // The first tile lies where checker's second colour does
                    // (measured: x, z in [-1, 0) × [0, 1) shows tile 1), and
                    // POV-Ray requires `tile2`.
                    self.bump();
                    self.expect(Punct::LBrace)?;
                    let mut tiles: [Option<Texture>; 2] = [None, None];
                    let mut second = false;
                    loop {
                        if !second && self.eat_kw("tile2")? {
                            second = true;
                            continue;
                        }
                        if second && self.eat(Punct::RBrace)? {
                            break;
                        }
                        if !self.eat_kw("texture")? {
                            return self.unexpected(if second {
                                "texture or '}'"
                            } else {
                                "texture or tile2"
                            });
                        }
                        let t = self.parse_texture_body()?;
                        let slot = &mut tiles[usize::from(second)];
                        *slot = Some(match slot.take() {
                            Some(old) => super::object::layer(old, t),
                            None => t,
                        });
                    }
                    let [first, second] = tiles.map(|t| {
                        t.unwrap_or_else(|| Texture::Plain(Box::new(self.default_texture.clone())))
                    });
                    tex = Some(Texture::Patterned(Box::new(PatternedTexture {
                        pattern: PatternSpec::new(Pattern::Checker),
                        map: vec![(0.0, second), (1.0, first)].into(),
                        uv_mapping: false,
                    })));
                } else if k == "material_map" {
                    let span = self.bump().span;
                    tex = Some(self.parse_material_map(span)?);
                } else if matches!(k, "pigment" | "normal" | "finish") {
                    // The usual first item of a plain texture: no pattern
                    // (parse_pattern's table is long).
                } else if let Some(spec) = self.parse_pattern(k)? {
                    let map = self.block_items(&spec.pattern, BlockKind::Texture)?;
                    let map = match map {
                        MapSel::Textures(t) => t,
                        _ => Vec::new(),
                    };
                    tex = Some(Texture::Patterned(Box::new(PatternedTexture {
                        pattern: spec,
                        map: map.into(),
                        uv_mapping: false,
                    })));
                }
            }
        }
        let mut tex = tex.unwrap_or_else(|| Texture::Plain(Box::new(self.default_texture.clone())));
        loop {
            if self.eat(close)? {
                if let Texture::Patterned(pt) = &tex {
                    self.pavement_check(&pt.pattern.pattern)?;
                }
                if uv_mapping.is_some() {
                    tex.set_uv_mapping();
                }
                return Ok(tex);
            }
            if let Some(m) = self.parse_transform_item()? {
                tex.transform(&m);
                continue;
            }
            let span = self.span()?;
            if self.eat_kw("uv_mapping")? {
                uv_mapping = Some(span);
                continue;
            }
            match (&mut tex, self.peek_kw()?) {
                (Texture::Plain(p), Some("pigment")) => {
                    self.bump();
                    self.parse_pigment_body_into(&mut p.pigment)?;
                }
                (Texture::Plain(p), Some("normal")) => {
                    self.bump();
                    p.normal = Some(self.parse_normal_body_from(p.normal.take())?);
                }
                (Texture::Plain(p), Some("finish")) => {
                    self.bump();
                    p.finish = self.parse_finish_body(Some(p.finish.clone()))?;
                }
                (Texture::Layered(l), Some(k @ ("pigment" | "normal" | "finish"))) => {
                    self.bump();
                    if let Some(p) = l.last_mut() {
                        match k {
                            "pigment" => self.parse_pigment_body_into(&mut p.pigment)?,
                            "normal" => {
                                p.normal = Some(self.parse_normal_body_from(p.normal.take())?)
                            }
                            _ => p.finish = self.parse_finish_body(Some(p.finish.clone()))?,
                        }
                    }
                }
                (Texture::Patterned(pt), Some("texture_map")) => {
                    self.bump();
                    pt.map = self.texture_map_body()?;
                }
                (Texture::Patterned(pt), _) => {
                    if !self.pattern_modifier(&mut pt.pattern)? {
                        return self.unexpected("a texture modifier");
                    }
                }
                (Texture::Plain(p), Some(k)) if is_pattern_modifier(k) => {
                    // Pattern modifiers on a plain texture (old syntax) apply to its pigment.
                    match &mut p.pigment.kind {
                        PigmentKind::ColorMapped { pattern, .. }
                        | PigmentKind::PigmentMapped { pattern, .. } => {
                            self.pattern_modifier(pattern)?;
                        }
                        _ => {
                            self.warn(
                                span,
                                format!("'{k}' has no pattern to modify here; ignored"),
                            );
                            let mut spec = PatternSpec::new(Pattern::Planar);
                            self.pattern_modifier(&mut spec)?;
                        }
                    }
                }
                _ => return self.unexpected("a texture item"),
            }
        }
    }

    fn texture_map_body(&mut self) -> PResult<SharedMap<Texture>> {
        self.map_body(
            |v| match v {
                Value::TextureMap(m) => Some(m.clone()),
                _ => None,
            },
            |p| p.texture_contents(Punct::RBrack),
        )
    }

    /// `{ [value ENTRY] ... }` or `{ DeclaredMap }`: the body shared by
    /// texture_map, pigment_map and normal_map. `declared` picks a map of
    /// the right kind out of an identifier's value; `entry` parses one
    /// entry's contents up to its `]`. A declared map is shared, not
    /// copied.
    fn map_body<T>(
        &mut self,
        declared: impl Fn(&Value) -> Option<SharedMap<T>>,
        mut entry: impl FnMut(&mut Self) -> PResult<T>,
    ) -> PResult<SharedMap<T>> {
        self.expect(Punct::LBrace)?;
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(m) = self.lookup(s).and_then(&declared) {
                self.bump();
                self.expect(Punct::RBrace)?;
                return Ok(m);
            }
        }
        let mut out = Vec::new();
        while self.eat(Punct::LBrack)? {
            let v = self.map_entry_value()?;
            self.eat(Punct::Comma)?;
            out.push((v, entry(self)?));
        }
        self.expect(Punct::RBrace)?;
        Ok(out.into())
    }

    // ----- pigment -------------------------------------------------------

    pub fn parse_pigment_body(&mut self) -> PResult<Pigment> {
        self.parse_pigment_body_from(None)
    }

    /// `{ ... }` of a pigment, modifying `base` if given.
    pub fn parse_pigment_body_from(&mut self, base: Option<Pigment>) -> PResult<Pigment> {
        let mut pig = base.unwrap_or_default();
        self.parse_pigment_body_into(&mut pig)?;
        Ok(pig)
    }

    /// `{ ... }` of a pigment that modifies `pig` in place: a pigment is
    /// 192 bytes, and one taken out of a texture, passed in as the base and
    /// handed back was copied three times more per block.
    pub fn parse_pigment_body_into(&mut self, pig: &mut Pigment) -> PResult<()> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let r = self.pigment_contents(pig, Punct::RBrace);
        self.leave();
        r
    }

    /// Whether a colour expression starts here.
    fn is_color_start(&mut self) -> PResult<bool> {
        Ok(match self.peek()? {
            Tok::P(Punct::Lt | Punct::LParen | Punct::Minus) | Tok::Num(_) => true,
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => matches!(
                    k,
                    "color"
                        | "colour"
                        | "rgb"
                        | "rgbf"
                        | "rgbt"
                        | "rgbft"
                        | "srgb"
                        | "srgbf"
                        | "srgbt"
                        | "srgbft"
                        | "red"
                        | "green"
                        | "blue"
                        | "filter"
                        | "transmit"
                ),
                None => matches!(self.lookup(s), Some(Value::Num(_))),
            },
            _ => false,
        })
    }

    /// Pigment items up to and including `close`, modifying `target`
    /// (which a new pigment, `Ident`, colour or pattern, replaces).
    fn pigment_contents(&mut self, target: &mut Pigment, close: Punct) -> PResult<()> {
        let mut uv_mapping = self.eat_kw("uv_mapping")?;
        self.pigment_start(target)?;
        let pig = target;
        // The pigment's own transforms apply in uv space too; only the
        // object's, later, do not.
        uv_mapping |= std::mem::take(&mut pig.uv_mapping);
        loop {
            if self.eat(close)? {
                if let PigmentKind::ColorMapped { pattern, .. }
                | PigmentKind::PigmentMapped { pattern, .. } = &pig.kind
                {
                    self.pavement_check(&pattern.pattern)?;
                }
                pig.uv_mapping = uv_mapping;
                return Ok(());
            }
            if let Some(m) = self.parse_transform_item()? {
                pig.transform(&m);
                continue;
            }
            let span = self.span()?;
            match self.peek_kw()? {
                Some("color_map" | "colour_map") => {
                    self.bump();
                    let map = self.color_map_body()?;
                    self.replace_map(&mut pig.kind, span, "color_map", |pattern| {
                        PigmentKind::ColorMapped { pattern, map }
                    });
                }
                Some("pigment_map") => {
                    self.bump();
                    let map = self.pigment_map_body()?;
                    self.replace_map(&mut pig.kind, span, "pigment_map", |pattern| {
                        PigmentKind::PigmentMapped { pattern, map }
                    });
                }
                Some("quick_color" | "quick_colour") => {
                    self.bump();
                    pig.quick_color = Some(self.parse_color()?);
                }
                Some("uv_mapping") => {
                    self.bump();
                    uv_mapping = true;
                }
                _ => {
                    if !self.pigment_pattern_modifier(pig)? {
                        // A colour after an image map or solid colour (`pigment { P color Red }`).
                        if self.is_color_start()? {
                            pig.kind = PigmentKind::Solid(self.parse_color()?);
                            continue;
                        }
                        return self.unexpected("a pigment modifier or '}'");
                    }
                }
            }
        }
    }

    // The start of a pigment's block (an identifier, a colour, an image
    // map or a pattern) and its pattern modifiers are not inlined into
    // `pigment_contents`: their temporaries would sit in its frame, which
    // is live through the whole block (its colour map, its transforms).

    /// What a pigment block starts with, made the pigment.
    #[inline(never)]
    fn pigment_start(&mut self, target: &mut Pigment) -> PResult<()> {
        // Whether a new pigment replaced the target.
        let mut fresh = true;
        let span = self.span()?;
        match self.take_ident_value()? {
            Some(Value::Pigment(p)) => *target = (*p).clone(),
            Some(Value::Num(n)) => *target = Pigment::solid(self.color_continuing(n)?),
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a pigment but found a {}", other.type_name()),
                ))
            }
            None => fresh = false,
        }
        if !fresh && self.is_color_start()? {
            *target = Pigment::solid(self.parse_color()?);
            fresh = true;
        }
        if !fresh {
            if let Some(k) = self.peek_kw()? {
                if k == "image_map" {
                    let span = self.bump().span;
                    let im = self.parse_image_block(
                        span,
                        ImageBlock::ImageMap,
                        &mut BumpModifiers::default(),
                    )?;
                    *target = Pigment {
                        kind: PigmentKind::Image(Box::new(im)),
                        ..Default::default()
                    };
                } else if let Some(spec) = self.parse_pattern(k)? {
                    let kind = match self.block_items(&spec.pattern, BlockKind::Pigment)? {
                        MapSel::Pigments(map) => PigmentKind::PigmentMapped {
                            pattern: Box::new(spec),
                            map: map.into(),
                        },
                        MapSel::Colors(map) => PigmentKind::ColorMapped {
                            pattern: Box::new(spec),
                            map,
                        },
                        _ => PigmentKind::ColorMapped {
                            pattern: Box::new(spec),
                            map: Vec::new(),
                        },
                    };
                    *target = Pigment {
                        kind,
                        ..Default::default()
                    };
                }
            }
        }
        Ok(())
    }

    /// A pattern modifier of the pigment's pattern (or image); `false` if
    /// the next token is none.
    #[inline(never)]
    fn pigment_pattern_modifier(&mut self, pig: &mut Pigment) -> PResult<bool> {
        Ok(match &mut pig.kind {
            PigmentKind::ColorMapped { pattern, .. }
            | PigmentKind::PigmentMapped { pattern, .. } => self.pattern_modifier(pattern)?,
            PigmentKind::Image(im) => {
                // Turbulence and warps move the image as they
                // would a pattern.
                let mut spec = im.modifiers.take().unwrap_or_else(|| {
                    let mut s = PatternSpec::new(Pattern::Planar);
                    s.transform = pig.transform;
                    Box::new(s)
                });
                let applied = self.pattern_modifier(&mut spec)?;
                if applied {
                    im.modifiers = Some(spec);
                }
                applied
            }
            _ => {
                let mut dummy = PatternSpec::new(Pattern::Planar);
                self.pattern_modifier(&mut dummy)?
            }
        })
    }

    /// `color_map { [F C] ... }` or `{ Ident }` (the keyword was consumed).
    pub fn color_map_body(&mut self) -> PResult<ColorMap> {
        let open = self.expect(Punct::LBrace)?;
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::ColorMap(m)) = self.lookup(s) {
                let m = (**m).clone();
                self.bump();
                self.expect(Punct::RBrace)?;
                return Ok(m);
            }
        }
        let mut out = Vec::new();
        while self.eat(Punct::LBrack)? {
            let v = self.parse_float()?;
            self.eat(Punct::Comma)?;
            // Old style: `[F1, F2 color C1 color C2]`.
            if !self.is_color_start_strict()? {
                let v2 = self.parse_float()?;
                let c1 = self.parse_color()?;
                self.eat(Punct::Comma)?;
                let c2 = self.parse_color()?;
                out.push((v, c1));
                out.push((v2, c2));
            } else {
                let c = self.parse_color()?;
                out.push((v, c));
            }
            self.expect(Punct::RBrack)?;
            if out.len() > 256 {
                return Err(self.err(open, "a color_map has at most 256 entries"));
            }
        }
        self.expect(Punct::RBrace)?;
        Ok(out)
    }

    /// A colour start that is not a plain number (to tell old-style ranges).
    fn is_color_start_strict(&mut self) -> PResult<bool> {
        Ok(match self.peek()? {
            Tok::Num(_) | Tok::P(Punct::Minus | Punct::LParen) => false,
            Tok::Ident(s) if Interner::keyword(s).is_none() => {
                matches!(self.lookup(s), Some(Value::Num(Num::Vec(..))))
            }
            _ => self.is_color_start()?,
        })
    }

    /// A new map for a patterned pigment or density, keeping its pattern
    /// (`make` builds the new kind); without a pattern the map is ignored
    /// with a warning naming `what`.
    fn replace_map(
        &mut self,
        kind: &mut PigmentKind,
        span: Span,
        what: &str,
        make: impl FnOnce(Box<PatternSpec>) -> PigmentKind,
    ) {
        *kind = match std::mem::replace(kind, PigmentKind::Solid(Color::BLACK)) {
            PigmentKind::ColorMapped { pattern, .. }
            | PigmentKind::PigmentMapped { pattern, .. } => make(pattern),
            other => {
                self.warn(span, format!("a {what} needs a pattern; ignored"));
                other
            }
        };
    }

    fn pigment_map_body(&mut self) -> PResult<SharedMap<Pigment>> {
        self.map_body(
            |v| match v {
                Value::PigmentMap(m) => Some(m.clone()),
                _ => None,
            },
            |p| {
                let mut pig = Pigment::default();
                p.pigment_contents(&mut pig, Punct::RBrack)?;
                Ok(pig)
            },
        )
    }

    fn normal_map_body(&mut self) -> PResult<SharedMap<Normal>> {
        self.map_body(
            |v| match v {
                Value::NormalMap(m) => Some(m.clone()),
                _ => None,
            },
            |p| p.normal_contents(None, Punct::RBrack),
        )
    }

    /// The value of a map entry; `average` maps may omit it (weight 1).
    fn map_entry_value(&mut self) -> PResult<f64> {
        if self.starts_float()? {
            self.parse_float()
        } else {
            Ok(1.0)
        }
    }

    fn slope_map_body(&mut self) -> PResult<Vec<(f64, (f64, f64))>> {
        self.expect(Punct::LBrace)?;
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::SlopeMap(m)) = self.lookup(s) {
                let m = (**m).clone();
                self.bump();
                self.expect(Punct::RBrace)?;
                return Ok(m);
            }
        }
        let mut out = Vec::new();
        while self.eat(Punct::LBrack)? {
            let v = self.parse_float()?;
            self.eat(Punct::Comma)?;
            let p = self.parse_vec2()?;
            self.expect(Punct::RBrack)?;
            out.push((v, (p.x, p.y)));
        }
        self.expect(Punct::RBrace)?;
        Ok(out)
    }

    /// Values for a standalone `#declare M = color_map { ... }` etc.
    pub fn parse_map_value(&mut self, k: &str) -> PResult<Value> {
        self.bump();
        Ok(match k {
            "color_map" | "colour_map" => Value::ColorMap(Rc::new(self.color_map_body()?)),
            "pigment_map" => Value::PigmentMap(self.pigment_map_body()?),
            "normal_map" => Value::NormalMap(self.normal_map_body()?),
            "texture_map" => Value::TextureMap(self.texture_map_body()?),
            _ => Value::SlopeMap(Rc::new(self.slope_map_body()?)),
        })
    }

    /// Items a block pattern takes directly: `checker C1, C2`,
    /// `checker pigment { } pigment { }`, `hexagon texture { } ...`.
    fn block_items(&mut self, p: &Pattern, kind: BlockKind) -> PResult<MapSel> {
        let max = match p {
            Pattern::Checker | Pattern::Brick { .. } => 2,
            Pattern::Hexagon => 3,
            Pattern::Square => 4,
            Pattern::Triangular => 6,
            Pattern::Object(_) => 2,
            _ => return Ok(MapSel::None),
        };
        let mut colors = Vec::new();
        let mut pigs = Vec::new();
        let mut norms = Vec::new();
        let mut texs = Vec::new();
        let mut i = 0;
        while i < max {
            if i > 0 {
                self.eat(Punct::Comma)?;
            }
            let kw = self.peek_kw()?;
            match (kind, kw) {
                (BlockKind::Pigment, Some("pigment")) => {
                    self.bump();
                    pigs.push((i as f64, self.parse_pigment_body()?));
                }
                (BlockKind::Normal, Some("normal")) => {
                    self.bump();
                    norms.push((i as f64, self.parse_normal_body_from(None)?));
                }
                (BlockKind::Texture, Some("texture")) => {
                    self.bump();
                    texs.push((i as f64, self.parse_texture_body()?));
                }
                (BlockKind::Pigment, _) if self.is_color_start_strict()? => {
                    colors.push((i as f64, self.parse_color()?));
                }
                _ => break,
            }
            i += 1;
        }
        if i > 0 && matches!(p, Pattern::Object(_)) {
            self.expect(Punct::RBrace)?;
        }
        Ok(if !pigs.is_empty() {
            // Mixed colours and pigments: colours become solid pigments.
            let mut all: Vec<(f64, Pigment)> = colors
                .into_iter()
                .map(|(v, c)| (v, Pigment::solid(c)))
                .collect();
            all.extend(pigs);
            all.sort_by(|a, b| a.0.total_cmp(&b.0));
            MapSel::Pigments(all)
        } else if !colors.is_empty() {
            MapSel::Colors(colors)
        } else if !norms.is_empty() {
            MapSel::Normals(norms)
        } else if !texs.is_empty() {
            MapSel::Textures(texs)
        } else {
            MapSel::None
        })
    }

    // ----- patterns ------------------------------------------------------

    /// A pattern keyword and its own parameters, if `k` names a pattern.
    pub fn parse_pattern(&mut self, k: &'static str) -> PResult<Option<PatternSpec>> {
        let pattern = match k {
            "agate" => Pattern::Agate { turb: 1.0 },
            "average" => Pattern::Average,
            "boxed" => Pattern::Boxed,
            "bozo" => Pattern::Bozo,
            "brick" => Pattern::Brick {
                size: DVec3::new(8.0, 3.0, 4.5),
                mortar: 0.5,
            },
            "bumps" => Pattern::Bumps,
            "cells" => Pattern::Cells,
            "checker" => Pattern::Checker,
            "crackle" => Pattern::Crackle {
                form: DVec3::new(-1.0, 1.0, 0.0),
                metric: 2.0,
                offset: 0.0,
                solid: false,
            },
            "cylindrical" => Pattern::Cylindrical,
            "dents" => Pattern::Dents,
            "facets" => Pattern::Facets {
                coords: 0.0,
                size: 0.1,
            },
            "gradient" => Pattern::Gradient(DVec3::ZERO),
            "granite" => Pattern::Granite,
            "hexagon" => Pattern::Hexagon,
            "leopard" => Pattern::Leopard,
            "marble" => Pattern::Marble,
            "onion" => Pattern::Onion,
            "pavement" => Pattern::Pavement {
                sides: 3,
                tiles: 1,
                number: 1,
                exterior: 0,
                interior: 0,
                form: 0,
            },
            "planar" => Pattern::Planar,
            "quilted" => Pattern::Quilted { c0: 1.0, c1: 1.0 },
            "radial" => Pattern::Radial,
            "ripples" => Pattern::Ripples,
            "slope" => Pattern::Slope {
                direction: DVec3::Y,
                low: 0.0,
                high: 1.0,
                point_at: false,
                altitude: None,
            },
            "spherical" => Pattern::Spherical,
            "spiral1" => Pattern::Spiral1(1.0),
            "spiral2" => Pattern::Spiral2(1.0),
            "spotted" => Pattern::Spotted,
            "square" => Pattern::Square,
            "tiling" => Pattern::Tiling(1),
            "triangular" => Pattern::Triangular,
            "waves" => Pattern::Waves,
            "wood" => Pattern::Wood,
            "wrinkles" => Pattern::Wrinkles,
            "julia" => Pattern::Julia {
                c: (0.0, 0.0),
                iterations: 0,
                exponent: 2.0,
                interior: (0, 1.0),
                exterior: (1, 1.0),
            },
            "mandel" => Pattern::Mandel {
                iterations: 0,
                exponent: 2.0,
                interior: (0, 1.0),
                exterior: (1, 1.0),
            },
            "magnet" => Pattern::Magnet {
                kind: 1,
                iterations: 0,
                julia: None,
                interior: (0, 1.0),
                exterior: (1, 1.0),
            },
            "function" | "object" | "image_pattern" | "density_file" | "pigment_pattern"
            | "cubic" | "aoi" => Pattern::Unsupported(""),
            _ => return Ok(None),
        };
        let span = self.bump().span;
        let pattern = match pattern {
            Pattern::Gradient(_) => Pattern::Gradient(self.parse_vector()?),
            Pattern::Spiral1(_) => Pattern::Spiral1(self.parse_float()?),
            Pattern::Spiral2(_) => Pattern::Spiral2(self.parse_float()?),
            Pattern::Tiling(_) => {
                let at = self.span()?;
                let n = self.parse_float()?;
                if !(1.0..28.0).contains(&n) {
                    return Err(self.err(at, "tiling number must be between 1 and 27"));
                }
                Pattern::Tiling(n as u32)
            }
            Pattern::Slope { .. } => self.slope_params()?,
            Pattern::Julia {
                exponent,
                interior,
                exterior,
                ..
            } => {
                let c = self.parse_vec2()?;
                self.eat(Punct::Comma)?;
                let it = self.parse_float()? as u32;
                Pattern::Julia {
                    c: (c.x, c.y),
                    iterations: it,
                    exponent,
                    interior,
                    exterior,
                }
            }
            Pattern::Mandel {
                exponent,
                interior,
                exterior,
                ..
            } => {
                let it = self.parse_float()? as u32;
                Pattern::Mandel {
                    iterations: it,
                    exponent,
                    interior,
                    exterior,
                }
            }
            Pattern::Magnet {
                interior, exterior, ..
            } => {
                let kind = self.parse_float()? as u32;
                let (julia, it) = if self.eat_kw("julia")? {
                    let c = self.parse_vec2()?;
                    self.eat(Punct::Comma)?;
                    (Some((c.x, c.y)), self.parse_float()? as u32)
                } else {
                    self.eat_kw("mandel")?;
                    (None, self.parse_float()? as u32)
                };
                Pattern::Magnet {
                    kind,
                    iterations: it,
                    julia,
                    interior,
                    exterior,
                }
            }
            Pattern::Unsupported(_) => self.special_pattern(k, span)?,
            p => p,
        };
        Ok(Some(PatternSpec::new(pattern)))
    }

    fn slope_params(&mut self) -> PResult<Pattern> {
        let braced = self.eat(Punct::LBrace)?;
        let point_at = braced && self.eat_kw("point_at")?;
        let direction = self.parse_vector()?;
        let (mut low, mut high) = (0.0, 1.0);
        if self.eat(Punct::Comma)? {
            low = self.parse_float()?;
            self.expect(Punct::Comma)?;
            high = self.parse_float()?;
        }
        let mut altitude = None;
        if braced {
            if !point_at && self.eat_kw("altitude")? {
                let a = self.parse_vector()?;
                let (mut lo, mut hi) = (0.0, 1.0);
                if self.eat(Punct::Comma)? {
                    lo = self.parse_float()?;
                    self.expect(Punct::Comma)?;
                    hi = self.parse_float()?;
                }
                altitude = Some((a, lo, hi));
            }
            self.expect(Punct::RBrace)?;
        }
        Ok(Pattern::Slope {
            direction,
            low,
            high,
            point_at,
            altitude,
        })
    }

    /// Patterns with a block of their own: function, object, image_pattern,
    /// density_file, pigment_pattern.
    fn special_pattern(&mut self, k: &'static str, span: Span) -> PResult<Pattern> {
        Ok(match k {
            "function" => {
                let f = self.parse_function_body()?;
                Pattern::UserFunction(std::sync::Arc::new((*f).clone()))
            }
            "object" => {
                // `object { OBJECT [LIST_ITEM_A, LIST_ITEM_B] }`: the items
                // and the closing brace are read by `block_items`.
                self.expect(Punct::LBrace)?;
                let o = self.parse_object_statement()?;
                self.eat(Punct::RBrace)?;
                match o.object {
                    Some(obj) => Pattern::Object(Box::new(obj)),
                    None => Pattern::Unsupported("object"),
                }
            }
            "image_pattern" => {
                let im = self.parse_image_map(span)?;
                Pattern::ImagePattern(Box::new(im))
            }
            "density_file" => {
                self.eat_kw("df3")?;
                let path = self.file_path(span, "density")?;
                let mut interpolate = 0;
                if self.eat_kw("interpolate")? {
                    interpolate = self.parse_float()? as u32;
                }
                Pattern::DensityFile {
                    path: path.to_string(),
                    interpolate,
                }
            }
            "pigment_pattern" => Pattern::PigmentPattern(Box::new(self.parse_pigment_body()?)),
            "cubic" => {
                self.unsupported("the cubic pattern", span);
                Pattern::Unsupported("cubic")
            }
            _ => {
                self.unsupported("the aoi pattern", span);
                Pattern::Unsupported("aoi")
            }
        })
    }

    /// One pattern modifier; `false` if the next token is not one.
    fn pattern_modifier(&mut self, p: &mut PatternSpec) -> PResult<bool> {
        if let Some(m) = self.parse_transform_item()? {
            p.transform = p.transform.then(&m);
            return Ok(true);
        }
        let span = self.span()?;
        let Some(k) = self.peek_kw()? else {
            return Ok(false);
        };
        match k {
            "turbulence" => {
                self.bump();
                p.turbulence = Some(self.parse_vector()?);
            }
            "octaves" => {
                self.bump();
                p.octaves = self.parse_float()?.clamp(1.0, 10.0) as u32;
            }
            "omega" => {
                self.bump();
                p.omega = self.parse_float()?;
            }
            "lambda" => {
                self.bump();
                p.lambda = self.parse_float()?;
            }
            "frequency" => {
                self.bump();
                p.frequency = self.parse_float()?;
            }
            "phase" => {
                self.bump();
                p.phase = self.parse_float()?;
            }
            "ramp_wave" | "triangle_wave" | "sine_wave" | "scallop_wave" | "cubic_wave" => {
                self.bump();
                p.wave = match k {
                    "ramp_wave" => WaveType::Ramp,
                    "triangle_wave" => WaveType::Triangle,
                    "sine_wave" => WaveType::Sine,
                    "scallop_wave" => WaveType::Scallop,
                    _ => WaveType::Cubic,
                };
            }
            "poly_wave" => {
                self.bump();
                let e = if self.starts_float()? {
                    self.parse_float()?
                } else {
                    1.0
                };
                p.wave = WaveType::Poly(e);
            }
            "warp" => {
                self.bump();
                let w = self.parse_warp(span)?;
                p.warps.push(Warp::Transform(p.transform.world_from_local));
                p.warps.push(w);
                p.transform = Transform::IDENTITY;
            }
            "noise_generator" => {
                self.bump();
                let g = self.parse_float()? as u32;
                p.noise_generator = Some(g);
            }
            "agate_turb" => {
                self.bump();
                let v = self.parse_float()?;
                if let Pattern::Agate { turb } = &mut p.pattern {
                    *turb = v;
                }
            }
            "brick_size" | "mortar" => {
                self.bump();
                if k == "brick_size" {
                    let v = self.parse_vector()?;
                    if let Pattern::Brick { size, .. } = &mut p.pattern {
                        *size = v;
                    }
                } else {
                    let v = self.parse_float()?;
                    if let Pattern::Brick { mortar, .. } = &mut p.pattern {
                        *mortar = v;
                    }
                }
            }
            "form" | "metric" | "offset" | "solid" => {
                self.bump();
                match (&mut p.pattern, k) {
                    (Pattern::Crackle { form, .. }, "form") => *form = self.parse_vector()?,
                    (Pattern::Crackle { metric, .. }, "metric") => *metric = self.parse_float()?,
                    (Pattern::Crackle { offset, .. }, "offset") => *offset = self.parse_float()?,
                    (Pattern::Crackle { solid, .. }, "solid") => *solid = true,
                    (Pattern::Pavement { form, .. }, "form") => {
                        *form = scene::texture::pavement_corner(self.parse_float()?, 4)
                    }
                    (_, "solid") => {}
                    _ => {
                        self.parse_num()?;
                    }
                }
            }
            "coords" | "size" => {
                self.bump();
                let v = self.parse_float()?;
                if let Pattern::Facets { coords, size } = &mut p.pattern {
                    if k == "coords" {
                        *coords = v;
                    } else {
                        *size = v;
                    }
                }
            }
            "control0" | "control1" => {
                self.bump();
                let v = self.parse_float()?;
                if let Pattern::Quilted { c0, c1 } = &mut p.pattern {
                    if k == "control0" {
                        *c0 = v;
                    } else {
                        *c1 = v;
                    }
                }
            }
            "number_of_sides" | "number_of_tiles" | "pattern" | "exterior" | "interior" => {
                self.bump();
                let x = self.parse_float()?;
                let v = x as u32;
                let second = if matches!(k, "exterior" | "interior") && self.eat(Punct::Comma)? {
                    Some(self.parse_float()?)
                } else {
                    None
                };
                match &mut p.pattern {
                    Pattern::Pavement {
                        sides,
                        tiles,
                        number,
                        exterior,
                        interior,
                        ..
                    } => match k {
                        "number_of_sides" => *sides = v,
                        "number_of_tiles" => *tiles = v,
                        "pattern" => *number = v,
                        "exterior" => *exterior = scene::texture::pavement_corner(x, 3),
                        _ => *interior = scene::texture::pavement_corner(x, 3),
                    },
                    Pattern::Julia {
                        interior, exterior, ..
                    }
                    | Pattern::Mandel {
                        interior, exterior, ..
                    }
                    | Pattern::Magnet {
                        interior, exterior, ..
                    } => {
                        if v > 6 {
                            return Err(
                                self.err(span, format!("fractal {k} types are 0 to 6, not {v}"))
                            );
                        }
                        let pair = (v, second.unwrap_or(1.0));
                        if k == "exterior" {
                            *exterior = pair;
                        } else {
                            *interior = pair;
                        }
                    }
                    _ => {}
                }
            }
            "exponent" => {
                self.bump();
                let v = self.parse_float()?;
                if let Pattern::Julia { exponent, .. } | Pattern::Mandel { exponent, .. } =
                    &mut p.pattern
                {
                    *exponent = v;
                }
            }
            "max_iteration" => {
                self.bump();
                let v = self.parse_float()? as u32;
                if let Pattern::Julia { iterations, .. }
                | Pattern::Mandel { iterations, .. }
                | Pattern::Magnet { iterations, .. } = &mut p.pattern
                {
                    *iterations = v;
                }
            }
            "orientation" | "dist_exp" | "major_radius" => {
                self.bump();
                self.parse_num()?;
            }
            "interpolate" => {
                self.bump();
                let v = self.parse_float()? as u32;
                if let Pattern::DensityFile { interpolate, .. } = &mut p.pattern {
                    *interpolate = v;
                }
            }
            "use_color" | "use_colour" | "use_index" | "use_alpha" | "once" => {
                self.bump();
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// Whether a float expression starts here (for optional float params).
    pub fn starts_float(&mut self) -> PResult<bool> {
        Ok(match self.peek()? {
            Tok::Num(_) | Tok::P(Punct::LParen | Punct::Minus | Punct::Plus) => true,
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => matches!(
                    k,
                    "abs"
                        | "sqrt"
                        | "pow"
                        | "sin"
                        | "cos"
                        | "min"
                        | "max"
                        | "int"
                        | "floor"
                        | "ceil"
                        | "pi"
                        | "clock"
                        | "exp"
                        | "ln"
                        | "log"
                        | "mod"
                        | "rand"
                        | "select"
                        | "tan"
                        | "atan2"
                        | "degrees"
                        | "radians"
                        | "vlength"
                        | "vdot"
                        | "div"
                        | "strlen"
                        | "val"
                        | "true"
                        | "false"
                        | "on"
                        | "off"
                        | "yes"
                        | "no"
                        | "image_width"
                        | "image_height"
                        | "frame_number"
                        | "clock_delta"
                        | "version"
                ),
                None => matches!(self.lookup(s), Some(Value::Num(Num::Float(_)))),
            },
            _ => false,
        })
    }

    /// POV-Ray's warnings for a repeated black hole whose cell is too small
    /// (the renderer widens it, `scene::BlackHoleCell`): one when the
    /// repeat is read, for a cell narrower than centre + radius, and one
    /// more when the turbulence does not fit either.
    fn check_black_hole_cell(
        &mut self,
        center: DVec3,
        radius: f64,
        repeat: Option<DVec3>,
        turbulence: Option<DVec3>,
        repeat_span: Span,
        turbulence_span: Span,
    ) {
        let Some(repeat) = repeat else {
            if turbulence.is_some() {
                self.warn(
                    turbulence_span,
                    "black_hole turbulence has no effect without repeat",
                );
            }
            return;
        };
        let plain = BlackHoleCell::fit(center, radius, repeat, DVec3::ZERO);
        let moved = BlackHoleCell::fit(center, radius, repeat, turbulence.unwrap_or_default());
        const AXES: [&str; 3] = ["x", "y", "z"];
        for (k, axis) in AXES.into_iter().enumerate() {
            if plain.widened[k] {
                self.warn(
                    repeat_span,
                    format!(
                        "black_hole repeat vector {axis} too small; increased to {}",
                        plain.repeat[k]
                    ),
                );
            }
        }
        for (k, axis) in AXES.into_iter().enumerate() {
            if moved.repeat[k] > plain.repeat[k] {
                self.warn(
                    turbulence_span,
                    format!(
                        "black_hole repeat vector {axis} too small for the turbulence; increased to {}",
                        moved.repeat[k]
                    ),
                );
            }
        }
    }

    fn parse_warp(&mut self, span: Span) -> PResult<Warp> {
        self.expect(Punct::LBrace)?;
        let k = self.peek_kw()?;
        let w = match k {
            Some("turbulence") => {
                self.bump();
                let t = self.parse_vector()?;
                let (mut octaves, mut omega, mut lambda) = (6, 0.5, 2.0);
                loop {
                    match self.peek_kw()? {
                        Some("octaves") => {
                            self.bump();
                            octaves = self.parse_float()?.clamp(1.0, 10.0) as u32;
                        }
                        Some("omega") => {
                            self.bump();
                            omega = self.parse_float()?;
                        }
                        Some("lambda") => {
                            self.bump();
                            lambda = self.parse_float()?;
                        }
                        _ => break,
                    }
                }
                Warp::Turbulence {
                    turbulence: t,
                    octaves,
                    omega,
                    lambda,
                }
            }
            Some("repeat") => {
                self.bump();
                let direction = self.parse_vector()?;
                let (mut offset, mut flip) = (DVec3::ZERO, DVec3::ZERO);
                loop {
                    match self.peek_kw()? {
                        Some("offset") => {
                            self.bump();
                            offset = self.parse_vector()?;
                        }
                        Some("flip") => {
                            self.bump();
                            flip = self.parse_vector()?;
                        }
                        _ => break,
                    }
                }
                Warp::Repeat {
                    direction,
                    offset,
                    flip,
                }
            }
            Some("black_hole") => {
                self.bump();
                let center = self.parse_vector()?;
                self.expect(Punct::Comma)?;
                let radius = self.parse_float()?;
                let (mut strength, mut falloff, mut inverse, mut repeat, mut turbulence) =
                    (1.0, 2.0, false, None, None);
                let (mut repeat_span, mut turbulence_span) = (span, span);
                loop {
                    match self.peek_kw()? {
                        Some("strength") => {
                            self.bump();
                            strength = self.parse_float()?;
                        }
                        Some("falloff") => {
                            self.bump();
                            falloff = self.parse_float()?;
                        }
                        Some("inverse") => {
                            self.bump();
                            inverse = true;
                        }
                        Some("repeat") => {
                            repeat_span = self.bump().span;
                            repeat = Some(self.parse_vector()?);
                        }
                        Some("turbulence") => {
                            turbulence_span = self.bump().span;
                            turbulence = Some(self.parse_vector()?);
                        }
                        _ => break,
                    }
                }
                self.check_black_hole_cell(
                    center,
                    radius,
                    repeat,
                    turbulence,
                    repeat_span,
                    turbulence_span,
                );
                Warp::BlackHole {
                    center,
                    radius,
                    strength,
                    falloff,
                    inverse,
                    repeat,
                    turbulence,
                }
            }
            Some(m @ ("cylindrical" | "spherical" | "toroidal" | "planar")) => {
                self.bump();
                let (mut orientation, mut dist_exp, mut major_radius, mut offset) =
                    (DVec3::Z, 0.0, 1.0, 0.0);
                if m == "planar" && self.starts_vector()? {
                    orientation = self.parse_vector()?;
                    if self.eat(Punct::Comma)? {
                        offset = self.parse_float()?;
                    }
                }
                loop {
                    match self.peek_kw()? {
                        Some("orientation") => {
                            self.bump();
                            orientation = self.parse_vector()?;
                        }
                        Some("dist_exp") => {
                            self.bump();
                            dist_exp = self.parse_float()?;
                        }
                        Some("major_radius") => {
                            self.bump();
                            major_radius = self.parse_float()?;
                        }
                        _ => break,
                    }
                }
                match m {
                    "cylindrical" => Warp::Cylindrical {
                        orientation,
                        dist_exp,
                    },
                    "spherical" => Warp::Spherical {
                        orientation,
                        dist_exp,
                    },
                    "toroidal" => Warp::Toroidal {
                        orientation,
                        dist_exp,
                        major_radius,
                    },
                    _ => Warp::Planar {
                        orientation,
                        offset,
                    },
                }
            }
            Some("cubic") => {
                self.bump();
                Warp::Cubic
            }
            _ => return Err(self.err(span, "expected a warp type")),
        };
        self.expect(Punct::RBrace)?;
        Ok(w)
    }

    fn starts_vector(&mut self) -> PResult<bool> {
        Ok(match self.peek()? {
            Tok::P(Punct::Lt | Punct::Minus) | Tok::Num(_) => true,
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => matches!(k, "x" | "y" | "z"),
                None => matches!(self.lookup(s), Some(Value::Num(_))),
            },
            _ => false,
        })
    }

    // ----- image maps ----------------------------------------------------

    /// `{ [TYPE] "file" [map_type N] [interpolate N] [once] ... }` after
    /// `image_map`, `image_pattern` or `bump_map`.
    /// `material_map { TYPE "file" [map_type N] [once] [interpolate N]
    /// TEXTURE... [TRANSFORMATIONS] }`.
    fn parse_material_map(&mut self, span: Span) -> PResult<Texture> {
        self.expect(Punct::LBrace)?;
        if let Some(k) = self.peek_kw()? {
            if IMAGE_TYPES.contains(&k) {
                self.bump();
            }
        }
        let path = self.file_path(span, "image")?;
        let mut im = ImageMap::new(&path);
        let mut map = Vec::new();
        let mut transform = Transform::IDENTITY;
        loop {
            if self.eat(Punct::RBrace)? {
                break;
            }
            if let Some(m) = self.parse_transform_item()? {
                transform = transform.then(&m);
                continue;
            }
            match self.peek_kw()? {
                Some("map_type") => {
                    self.bump();
                    im.map_type = self.parse_float()? as u32;
                }
                Some("interpolate") => {
                    self.bump();
                    im.interpolate = self.parse_float()? as u32;
                }
                Some("once") => {
                    self.bump();
                    im.once = true;
                }
                Some("texture") => {
                    self.bump();
                    let t = self.parse_texture_body()?;
                    map.push((map.len() as f64, t));
                }
                _ => return self.unexpected("a texture, a material_map modifier or '}'"),
            }
        }
        if map.is_empty() {
            return Err(self.err(span, "a material_map needs at least one texture"));
        }
        let mut spec = PatternSpec::new(Pattern::MaterialMap(Box::new(im)));
        spec.transform = transform;
        let mut tex = Texture::Patterned(Box::new(PatternedTexture {
            pattern: PatternSpec::new(Pattern::Checker),
            map: map.into(),
            uv_mapping: false,
        }));
        // The transforms inside the map move the image and its textures.
        tex.transform(&transform.world_from_local);
        if let Texture::Patterned(p) = &mut tex {
            p.pattern = spec;
        }
        Ok(tex)
    }

    /// A data file's name (image, height field, density), resolved against
    /// the search path. A missing file is only warned about (the render
    /// shows it as missing); one outside the permitted folders is an error.
    pub(crate) fn file_path(&mut self, span: Span, what: &str) -> PResult<String> {
        let name = self.parse_string()?;
        let path = match self.find_readable(&name, span, &[]) {
            Ok(p) => p.to_string_lossy().to_string(),
            Err(e) if e.message.contains("outside the permitted") => return Err(e),
            Err(_) => {
                self.warn(span, format!("{what} file '{name}' not found"));
                name.to_string()
            }
        };
        if !self.data_files.iter().any(|(p, _)| *p == path) {
            self.data_files.push((path.clone(), span));
        }
        Ok(path)
    }

    /// An `image_pattern` block.
    pub fn parse_image_map(&mut self, span: Span) -> PResult<ImageMap> {
        self.parse_image_block(
            span,
            ImageBlock::ImagePattern,
            &mut BumpModifiers::default(),
        )
    }

    /// An image map's block, with the modifiers only a `bump_map` reads
    /// (`bump_size`, `use_index`, `use_color`) stored in `bump`.
    fn parse_image_block(
        &mut self,
        span: Span,
        block: ImageBlock,
        bump: &mut BumpModifiers,
    ) -> PResult<ImageMap> {
        self.expect(Punct::LBrace)?;
        if let Some(k) = self.peek_kw()? {
            if IMAGE_TYPES.contains(&k) {
                self.bump();
            } else if k == "function" {
                self.bump();
                self.unsupported("function image maps", span);
                self.parse_float()?;
                self.expect(Punct::Comma)?;
                self.parse_float()?;
                self.skip_block(span, "function")?;
                self.skip_rest_of_block(span)?;
                return Ok(ImageMap::new(""));
            }
        }
        let path = self.file_path(span, "image")?;
        let mut im = ImageMap::new(&path);
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(im);
            }
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("an image_map modifier or '}'");
            };
            self.bump();
            match k {
                "filter" | "transmit" | "bump_size" | "use_alpha" if !block.takes(k) => {
                    return Err(self.err(
                        self.last_span(),
                        format!(
                            "'{k}' is not a {} modifier (POV-Ray 3.7 rejects it here)",
                            block.name()
                        ),
                    ))
                }
                "map_type" => im.map_type = self.parse_float()? as u32,
                "interpolate" => {
                    let at = self.span()?;
                    im.interpolate = self.parse_float()?.max(0.0) as u32;
                    // POV-Ray 3.7 stops at each other value in an image_map
                    // ("Invalid interpolate value"); image_pattern and
                    // bump_map take any (measured).
                    if block == ImageBlock::ImageMap && !matches!(im.interpolate, 2..=4) {
                        return Err(self.err(
                            at,
                            "invalid interpolate value: an image_map takes 2 (bilinear), \
                             3 (bicubic) or 4 (normalized distance)",
                        ));
                    }
                }
                "once" => im.once = true,
                "use_alpha" => im.use_alpha = true,
                "use_index" => bump.use_index = true,
                "use_color" | "use_colour" => bump.use_index = false,
                "premultiplied" => {}
                "gamma" => {
                    im.gamma = Some(if self.eat_kw("srgb")? {
                        -1.0
                    } else {
                        self.parse_float()?
                    });
                }
                "filter" | "transmit" => {
                    let all = self.eat_kw("all")?;
                    if all {
                        let v = self.parse_float()?;
                        if k == "filter" {
                            im.filter_all = Some(v);
                        } else {
                            im.transmit_all = Some(v);
                        }
                    } else {
                        let i = self.parse_float()? as u32;
                        self.expect(Punct::Comma)?;
                        let v = self.parse_float()?;
                        if k == "filter" {
                            im.filter.push((i, v));
                        } else {
                            im.transmit.push((i, v));
                        }
                    }
                }
                "bump_size" => bump.bump_size = Some(self.parse_float()?),
                _ => {
                    return Err(self.err(
                        self.last_span(),
                        format!("unexpected '{k}' in an image map"),
                    ))
                }
            }
        }
    }

    // ----- normal --------------------------------------------------------

    pub fn parse_normal_body(&mut self) -> PResult<Normal> {
        self.parse_normal_body_from(None)
    }

    pub fn parse_normal_body_from(&mut self, base: Option<Normal>) -> PResult<Normal> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let r = self.normal_contents(base, Punct::RBrace);
        self.leave();
        r
    }

    fn normal_contents(&mut self, base: Option<Normal>, close: Punct) -> PResult<Normal> {
        let mut n: Option<Normal> = None;
        // `uv_mapping` may come first, or anywhere among the modifiers.
        let mut uv_mapping = self.eat_kw("uv_mapping")?;
        let span = self.span()?;
        match self.take_ident_value()? {
            Some(Value::Normal(x)) => n = Some((*x).clone()),
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a normal but found a {}", other.type_name()),
                ))
            }
            None => {}
        }
        if n.is_none() {
            if let Some(k) = self.peek_kw()? {
                if k == "bump_map" {
                    let span = self.bump().span;
                    let mut mods = BumpModifiers::default();
                    let im = self.parse_image_block(span, ImageBlock::BumpMap, &mut mods)?;
                    n = Some(Normal {
                        kind: NormalKind::BumpMap {
                            image: Box::new(im),
                            use_index: mods.use_index,
                        },
                        // POV-Ray's default is 0.5 (measured); a bump_size
                        // after the map overrides the one inside it.
                        bump_size: mods.bump_size.unwrap_or(0.5),
                        accuracy: 0.02,
                        transform: Transform::IDENTITY,
                        uv_mapping: false,
                    });
                } else if let Some(spec) = self.parse_pattern(k)? {
                    let block = self.block_items(&spec.pattern, BlockKind::Normal)?;
                    let mut bump_size = 0.5;
                    if self.at(Punct::Comma)? {
                        self.bump();
                    }
                    if self.starts_float()? {
                        bump_size = self.parse_float()?;
                    }
                    let kind = match block {
                        MapSel::Normals(map) => NormalKind::NormalMapped {
                            pattern: Box::new(spec),
                            map: map.into(),
                        },
                        _ => NormalKind::Pattern {
                            pattern: Box::new(spec),
                            slope_map: Vec::new(),
                        },
                    };
                    n = Some(Normal {
                        kind,
                        bump_size,
                        accuracy: 0.02,
                        transform: Transform::IDENTITY,
                        uv_mapping: false,
                    });
                }
            }
        }
        let mut n = n.or(base).unwrap_or_else(|| Normal {
            kind: NormalKind::Pattern {
                pattern: Box::new(PatternSpec::new(Pattern::Unsupported("no pattern"))),
                slope_map: Vec::new(),
            },
            bump_size: 0.0,
            accuracy: 0.02,
            transform: Transform::IDENTITY,
            uv_mapping: false,
        });
        loop {
            if self.eat(close)? {
                if uv_mapping {
                    n.set_uv_mapping();
                }
                if let NormalKind::Pattern { pattern, .. }
                | NormalKind::NormalMapped { pattern, .. } = &n.kind
                {
                    self.pavement_check(&pattern.pattern)?;
                }
                return Ok(n);
            }
            if let Some(m) = self.parse_transform_item()? {
                n.transform(&m);
                continue;
            }
            match self.peek_kw()? {
                Some("bump_size") => {
                    self.bump();
                    n.bump_size = self.parse_float()?;
                }
                Some("accuracy") => {
                    self.bump();
                    n.accuracy = self.parse_float()?;
                }
                Some("no_bump_scale") => {
                    self.bump();
                }
                Some("uv_mapping") => {
                    self.bump();
                    uv_mapping = true;
                }
                Some("slope_map") => {
                    self.bump();
                    let m = self.slope_map_body()?;
                    if let NormalKind::Pattern { slope_map, .. } = &mut n.kind {
                        *slope_map = m;
                    }
                }
                Some("normal_map") => {
                    self.bump();
                    let m = self.normal_map_body()?;
                    n.kind = match std::mem::replace(&mut n.kind, dummy_normal_kind()) {
                        NormalKind::Pattern { pattern, .. }
                        | NormalKind::NormalMapped { pattern, .. } => {
                            NormalKind::NormalMapped { pattern, map: m }
                        }
                        other => other,
                    };
                }
                _ => {
                    let applied = match &mut n.kind {
                        NormalKind::Pattern { pattern, .. }
                        | NormalKind::NormalMapped { pattern, .. } => {
                            self.pattern_modifier(pattern)?
                        }
                        NormalKind::BumpMap { .. } => {
                            let mut dummy = PatternSpec::new(Pattern::Planar);
                            self.pattern_modifier(&mut dummy)?
                        }
                    };
                    if !applied {
                        return self.unexpected("a normal modifier or '}'");
                    }
                }
            }
        }
    }

    // ----- finish --------------------------------------------------------

    /// `{ ... }` of a finish, modifying `base` (or the default finish).
    /// The finish stays shared with `base` or the declared finish it names
    /// until an item changes it.
    pub fn parse_finish_body(&mut self, base: Option<Arc<Finish>>) -> PResult<Arc<Finish>> {
        self.expect(Punct::LBrace)?;
        let mut shared = base.unwrap_or_default();
        let span = self.span()?;
        match self.take_ident_value()? {
            Some(Value::Finish(x)) => shared = x,
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a finish but found a {}", other.type_name()),
                ))
            }
            None => {}
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(shared);
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a finish item or '}'");
            };
            self.bump();
            let f = Arc::make_mut(&mut shared);
            match k {
                "ambient" => f.ambient = self.parse_color()?,
                "emission" => f.emission = self.parse_color()?,
                "diffuse" => {
                    f.diffuse_albedo = self.eat_kw("albedo")?;
                    f.diffuse = self.parse_float()?;
                    if self.eat(Punct::Comma)? {
                        f.diffuse_back = self.parse_float()?;
                    }
                }
                "brilliance" => f.brilliance = self.parse_float()?,
                "phong" => {
                    self.eat_kw("albedo")?;
                    f.phong = self.parse_float()?;
                }
                "phong_size" => f.phong_size = self.parse_float()?,
                "specular" => {
                    self.eat_kw("albedo")?;
                    f.specular = self.parse_float()?;
                }
                "roughness" => f.roughness = self.parse_float()?,
                "metallic" => {
                    f.metallic = if self.starts_float()? {
                        self.parse_float()?
                    } else {
                        1.0
                    };
                }
                "reflection" => {
                    if self.at(Punct::LBrace)? {
                        self.bump();
                        f.reflection = self.reflection_block(f.reflection.clone())?;
                    } else {
                        // Old syntax: `reflection C` sets both ends.
                        let c = self.parse_color()?;
                        f.reflection.min = c;
                        f.reflection.max = c;
                    }
                }
                "reflection_exponent" => f.reflection.exponent = self.parse_float()?,
                "conserve_energy" => f.conserve_energy = self.opt_bool()?,
                "crand" => f.crand = self.parse_float()?,
                "irid" => {
                    self.expect(Punct::LBrace)?;
                    let amount = self.parse_float()?;
                    let (mut thickness, mut turb) = (0.0, 0.0);
                    loop {
                        if self.eat(Punct::RBrace)? {
                            break;
                        }
                        match self.peek_kw()? {
                            Some("thickness") => {
                                self.bump();
                                thickness = self.parse_float()?;
                            }
                            Some("turbulence") => {
                                self.bump();
                                turb = self.parse_vector()?.x;
                            }
                            _ => return self.unexpected("thickness, turbulence or '}'"),
                        }
                    }
                    f.irid = Some((amount, thickness, turb));
                }
                "subsurface" => {
                    self.unsupported("subsurface", span);
                    self.skip_block(span, k)?;
                    f.subsurface = true;
                }
                "fresnel" => {
                    f.reflection.fresnel = self.opt_bool()?;
                }
                "refraction" | "ior" | "caustics" => {
                    self.warn_once(
                        "finish-interior",
                        span,
                        format!(
                            "'{k}' in finish is obsolete (POV-Ray 3.0); applied as before, but it belongs in interior {{ }}"
                        ),
                    );
                    let v = self.parse_float()?;
                    match k {
                        "refraction" => f.refraction = v,
                        "ior" => f.ior = Some(v),
                        _ => f.caustics = Some(v),
                    }
                }
                _ => return Err(self.err(span, format!("unexpected '{k}' in a finish"))),
            }
        }
    }

    fn reflection_block(&mut self, mut r: Reflection) -> PResult<Reflection> {
        if self.is_color_start()?
            && !matches!(
                self.peek_kw()?,
                Some("fresnel" | "falloff" | "exponent" | "metallic")
            )
        {
            let a = self.parse_color()?;
            let comma = self.eat(Punct::Comma)?;
            if comma
                || (self.is_color_start()?
                    && !matches!(
                        self.peek_kw()?,
                        Some("fresnel" | "falloff" | "exponent" | "metallic")
                    ))
            {
                r.min = a;
                r.max = self.parse_color()?;
            } else {
                r.min = a;
                r.max = a;
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(r);
            }
            match self.peek_kw()? {
                Some("fresnel") => {
                    self.bump();
                    r.fresnel = self.opt_bool()?;
                }
                Some("falloff") => {
                    self.bump();
                    r.falloff = self.parse_float()?;
                }
                Some("exponent") => {
                    self.bump();
                    r.exponent = self.parse_float()?;
                }
                Some("metallic") => {
                    self.bump();
                    r.metallic = if self.starts_float()? {
                        self.parse_float()?
                    } else {
                        1.0
                    };
                }
                _ => return self.unexpected("a reflection item or '}'"),
            }
        }
    }

    // ----- interior ------------------------------------------------------

    pub fn parse_interior_body(&mut self, base: Option<Interior>) -> PResult<Interior> {
        self.expect(Punct::LBrace)?;
        let mut i = base.unwrap_or_default();
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Interior(x)) = self.lookup(s) {
                i = (**x).clone();
                self.bump();
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(i);
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("an interior item or '}'");
            };
            self.bump();
            match k {
                "ior" => i.ior = self.parse_float()?,
                "caustics" => i.caustics = self.parse_float()?,
                "dispersion" => i.dispersion = self.parse_float()?,
                "dispersion_samples" => i.dispersion_samples = self.parse_float()?.max(2.0) as u32,
                "fade_distance" => i.fade_distance = self.parse_float()?,
                "fade_power" => i.fade_power = self.parse_float()?,
                "fade_color" | "fade_colour" => i.fade_color = self.parse_color()?,
                "media" => {
                    let m = self.parse_media_body()?;
                    i.media.push(m);
                }
                _ => return Err(self.err(span, format!("unexpected '{k}' in an interior"))),
            }
        }
    }

    // ----- media ---------------------------------------------------------

    /// `{ [Ident] ITEMS }` of a media (the keyword was consumed):
    ///
    /// ```pov
    /// media { method 3 intervals 1 samples 1, 1 confidence 0.9 variance 1/128
    ///   ratio 0.9 jitter 0 aa_level 3 aa_threshold 0.1
    ///   absorption C emission C scattering { 1, C eccentricity E extinction X }
    ///   density { PATTERN color_map { } | density_map { } } TRANSFORMS }
    /// ```
    ///
    /// Transforms move the densities given so far (docs/media.md).
    pub fn parse_media_body(&mut self) -> PResult<Media> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let mut m = Media::default();
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::Media(x)) = self.lookup(s) {
                m = (**x).clone();
                self.bump();
            }
        }
        loop {
            if self.eat(Punct::RBrace)? {
                self.leave();
                return Ok(m);
            }
            if let Some(t) = self.parse_transform_item()? {
                for d in &mut m.density {
                    d.transform(&t);
                }
                continue;
            }
            let span = self.span()?;
            let Some(k) = self.peek_kw()? else {
                return self.unexpected("a media item or '}'");
            };
            self.bump();
            match k {
                "method" => m.method = self.parse_float()?.clamp(1.0, 3.0) as u32,
                "intervals" => m.intervals = self.parse_float()?.max(1.0) as u32,
                "samples" => {
                    let lo = self.parse_float()?.max(1.0) as u32;
                    let hi = if self.eat(Punct::Comma)? {
                        self.parse_float()?.max(1.0) as u32
                    } else {
                        lo
                    };
                    m.samples = (lo, hi.max(lo));
                    m.samples_given = true;
                }
                "confidence" => m.confidence = self.parse_float()?,
                "variance" => m.variance = self.parse_float()?,
                "ratio" => m.ratio = self.parse_float()?,
                "jitter" => m.jitter = self.parse_float()?,
                "aa_level" => m.aa_level = self.parse_float()?.clamp(0.0, 16.0) as u32,
                "aa_threshold" => m.aa_threshold = self.parse_float()?,
                "absorption" => m.absorption = self.parse_color()?,
                "emission" => m.emission = self.parse_color()?,
                "scattering" => m.scattering = Some(self.parse_scattering()?),
                "density" => {
                    let d = self.parse_density_body()?;
                    m.density.push(d);
                }
                "light_group" | "collect" => {
                    self.unsupported(&format!("media {k}"), span);
                    self.opt_bool()?;
                }
                _ => return Err(self.err(span, format!("unexpected '{k}' in a media"))),
            }
        }
    }

    /// `{ type, COLOR [eccentricity E] [extinction X] }` of `scattering`.
    fn parse_scattering(&mut self) -> PResult<Scattering> {
        self.expect(Punct::LBrace)?;
        let span = self.span()?;
        let kind = self.parse_float()?;
        if !(1.0..=5.0).contains(&kind.round()) {
            return Err(self.err(span, "a scattering type is 1 to 5"));
        }
        self.eat(Punct::Comma)?;
        let color = self.parse_color()?;
        let mut s = Scattering {
            kind: kind.round() as u32,
            color,
            eccentricity: 0.0,
            extinction: 1.0,
        };
        loop {
            if self.eat(Punct::RBrace)? {
                return Ok(s);
            }
            let span = self.span()?;
            match self.peek_kw()? {
                Some("eccentricity") => {
                    self.bump();
                    s.eccentricity = self.parse_float()?;
                }
                Some("extinction") => {
                    self.bump();
                    s.extinction = self.parse_float()?;
                }
                _ => {
                    return Err(self.err(span, "expected eccentricity, extinction or '}'"));
                }
            }
        }
    }

    /// `{ ... }` of a density (the keyword was consumed). A density is kept
    /// as a pigment whose grey level is the density; a pattern without a map
    /// reads as its value (black at 0, white at 1).
    pub fn parse_density_body(&mut self) -> PResult<Pigment> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let r = self.density_contents(Punct::RBrace);
        self.leave();
        r
    }

    fn density_contents(&mut self, close: Punct) -> PResult<Pigment> {
        let span = self.span()?;
        let mut d = match self.take_ident_value()? {
            Some(Value::Density(p)) => Some((*p).clone()),
            Some(Value::Num(n)) => Some(Pigment::solid(self.color_continuing(n)?)),
            Some(other) => {
                return Err(self.err(
                    span,
                    format!("expected a density but found a {}", other.type_name()),
                ))
            }
            None => None,
        };
        if d.is_none() && self.is_color_start()? {
            d = Some(Pigment::solid(self.parse_color()?));
        }
        if d.is_none() {
            if let Some(k) = self.peek_kw()? {
                if let Some(spec) = self.parse_pattern(k)? {
                    let block = matches!(
                        spec.pattern,
                        Pattern::Checker
                            | Pattern::Brick { .. }
                            | Pattern::Hexagon
                            | Pattern::Square
                            | Pattern::Triangular
                            | Pattern::Object(_)
                    );
                    let mut list: Vec<(f64, Pigment)> = Vec::new();
                    if block {
                        loop {
                            self.eat(Punct::Comma)?;
                            if self.eat_kw("density")? {
                                let e = self.parse_density_body()?;
                                list.push((list.len() as f64, e));
                            } else if self.is_color_start_strict()? {
                                let c = self.parse_color()?;
                                list.push((list.len() as f64, Pigment::solid(c)));
                            } else {
                                break;
                            }
                        }
                        if matches!(spec.pattern, Pattern::Object(_)) {
                            self.expect(Punct::RBrace)?;
                        }
                    }
                    let kind = if list.is_empty() {
                        PigmentKind::ColorMapped {
                            pattern: Box::new(spec),
                            map: Vec::new(),
                        }
                    } else {
                        PigmentKind::PigmentMapped {
                            pattern: Box::new(spec),
                            map: list.into(),
                        }
                    };
                    d = Some(Pigment {
                        kind,
                        ..Default::default()
                    });
                }
            }
        }
        let mut d = d.unwrap_or_else(|| Pigment::solid(Color::WHITE));
        loop {
            if self.eat(close)? {
                if let PigmentKind::ColorMapped { map, .. } = &mut d.kind {
                    if map.is_empty() {
                        *map = vec![(0.0, Color::BLACK), (1.0, Color::WHITE)];
                    }
                }
                return Ok(d);
            }
            if let Some(m) = self.parse_transform_item()? {
                d.transform(&m);
                continue;
            }
            let span = self.span()?;
            match self.peek_kw()? {
                Some("color_map" | "colour_map") => {
                    self.bump();
                    let map = self.color_map_body()?;
                    self.replace_map(&mut d.kind, span, "color_map", |pattern| {
                        PigmentKind::ColorMapped { pattern, map }
                    });
                }
                Some("density_map") => {
                    self.bump();
                    let map = self.density_map_body()?;
                    self.replace_map(&mut d.kind, span, "density_map", |pattern| {
                        PigmentKind::PigmentMapped { pattern, map }
                    });
                }
                _ => {
                    let applied = match &mut d.kind {
                        PigmentKind::ColorMapped { pattern, .. }
                        | PigmentKind::PigmentMapped { pattern, .. } => {
                            self.pattern_modifier(pattern)?
                        }
                        _ => {
                            let mut dummy = PatternSpec::new(Pattern::Planar);
                            self.pattern_modifier(&mut dummy)?
                        }
                    };
                    if !applied {
                        if self.is_color_start()? {
                            d.kind = PigmentKind::Solid(self.parse_color()?);
                            continue;
                        }
                        return self.unexpected("a density modifier or '}'");
                    }
                }
            }
        }
    }

    /// `density_map { [F DENSITY_BODY] ... }` or `{ Ident }`.
    pub fn density_map_body(&mut self) -> PResult<SharedMap<Pigment>> {
        self.map_body(
            |v| match v {
                Value::DensityMap(m) => Some(m.clone()),
                _ => None,
            },
            |p| p.density_contents(Punct::RBrack),
        )
    }
}

#[derive(Clone, Copy, PartialEq)]
enum BlockKind {
    Pigment,
    Normal,
    Texture,
}

fn is_pattern_modifier(k: &str) -> bool {
    matches!(
        k,
        "turbulence"
            | "octaves"
            | "omega"
            | "lambda"
            | "frequency"
            | "phase"
            | "ramp_wave"
            | "triangle_wave"
            | "sine_wave"
            | "scallop_wave"
            | "cubic_wave"
            | "poly_wave"
            | "warp"
            | "noise_generator"
    )
}

fn dummy_normal_kind() -> NormalKind {
    NormalKind::Pattern {
        pattern: Box::new(PatternSpec::new(Pattern::Planar)),
        slope_map: Vec::new(),
    }
}

/// What a `bump_map` block says beyond its image.
#[derive(Default)]
struct BumpModifiers {
    bump_size: Option<f64>,
    use_index: bool,
}

/// The blocks that read an image, which differ in what they accept.
#[derive(Clone, Copy, PartialEq)]
enum ImageBlock {
    ImageMap,
    ImagePattern,
    BumpMap,
}

impl ImageBlock {
    fn name(self) -> &'static str {
        match self {
            ImageBlock::ImageMap => "image_map",
            ImageBlock::ImagePattern => "image_pattern",
            ImageBlock::BumpMap => "bump_map",
        }
    }

    /// Whether the block takes a modifier that only one kind reads
    /// (measured: POV-Ray 3.7 stops with "No matching }" at the others).
    fn takes(self, keyword: &str) -> bool {
        match keyword {
            "filter" | "transmit" => self == ImageBlock::ImageMap,
            "bump_size" => self == ImageBlock::BumpMap,
            "use_alpha" => self == ImageBlock::ImagePattern,
            _ => true,
        }
    }
}

impl Parser<'_> {
    /// A finished pavement (its modifiers come in any order), at the brace
    /// that closes it: an error where POV-Ray 3.7 rejects the combination,
    /// a warning where strahl does not reproduce its corners yet (issue 4).
    fn pavement_check(&mut self, pattern: &Pattern) -> PResult<()> {
        let Pattern::Pavement {
            sides,
            tiles,
            number,
            ..
        } = *pattern
        else {
            return Ok(());
        };
        let at = self.last_span();
        if !matches!(sides, 3 | 4 | 6) {
            let msg = format!("pavement number_of_sides must be 3, 4 or 6, not {sides}");
            return Err(self.err(at, msg));
        }
        let Some(count) = scene::texture::pavement_patterns(sides, tiles) else {
            let most = if sides == 6 { 5 } else { 6 };
            let msg = format!(
                "pavement number_of_tiles must be between 1 and {most} for \
                 number_of_sides {sides}, not {tiles}"
            );
            return Err(self.err(at, msg));
        };
        if !(1..=count).contains(&number) {
            let msg = format!(
                "pavement pattern must be between 1 and {count} for number_of_sides \
                 {sides} and number_of_tiles {tiles}, not {number}"
            );
            return Err(self.err(at, msg));
        }
        Ok(())
    }
}
