//! `text { ttf "font.ttf" "string" Thickness, <Offset> }`: the string's
//! glyphs in the x-y plane, baseline on y = 0, starting at the origin and
//! extruded from z = 0 to z = Thickness. Glyphs are scaled so the font's em
//! is one unit. The first glyph's left edge is put at x = 0 (measured with
//! `povray`); each next glyph follows by the previous one's advance width
//! plus `Offset` (a float offset is <Offset, Offset, Offset>, as any float
//! promoted to a vector), plus the pair's kerning from the font's `kern`
//! table, as POV-Ray does.
//!
//! Each glyph's outline (lines and quadratic or cubic Bézier curves, read
//! with `ttf-parser`) is one `prism` with bezier segments, intersected
//! directly, so curves stay exact at any size. Contours that overlap make
//! holes by the even-odd rule, which is what TrueType's hole contours
//! (wound the other way) give for well-formed fonts.

use glam::{DVec2, DVec3};

use super::prism::Prism;
use super::spline::Segment;
use super::LocalHit;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug, PartialEq)]
pub struct Text {
    /// One prism per glyph, in prism space: (x, z, y) of text space.
    glyphs: Vec<Prism>,
    bounds: Aabb,
}

/// The horizontal kerning of the glyph pair in font units: the sum over
/// the `kern` table's horizontal subtables (0 without a table). A format 0
/// list is searched from its start: fonts do not always sort it as the
/// format asks (timrom.ttf lists "T" "period" after "T" "y", so a binary
/// search misses "T" "o"), and POV-Ray finds those pairs (measured).
fn kerning(
    face: &ttf_parser::Face<'_>,
    left: ttf_parser::GlyphId,
    right: ttf_parser::GlyphId,
) -> i32 {
    use ttf_parser::kern::Format;
    let Some(kern) = face.tables().kern else {
        return 0;
    };
    kern.subtables
        .into_iter()
        .filter(|s| s.horizontal && !s.variable && !s.has_cross_stream)
        .filter_map(|s| match s.format {
            Format::Format0(list) => list
                .pairs
                .into_iter()
                .find(|p| p.left() == left && p.right() == right)
                .map(|p| p.value),
            _ => s.glyphs_kerning(left, right),
        })
        .map(i32::from)
        .sum()
}

/// Text space and the glyph prisms' space differ by swapping y and z.
fn swap(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.z, v.y)
}

struct Outline {
    scale: f64,
    shift: DVec2,
    start: DVec2,
    last: DVec2,
    segments: Vec<Segment>,
}

impl Outline {
    fn p(&self, x: f32, y: f32) -> DVec2 {
        DVec2::new(f64::from(x), f64::from(y)) * self.scale + self.shift
    }
}

impl ttf_parser::OutlineBuilder for Outline {
    fn move_to(&mut self, x: f32, y: f32) {
        self.start = self.p(x, y);
        self.last = self.start;
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let p = self.p(x, y);
        if p != self.last {
            self.segments.push(Segment::linear(self.last, p));
        }
        self.last = p;
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (c, p) = (self.p(x1, y1), self.p(x, y));
        self.segments
            .push(Segment::quadratic_bezier(self.last, c, p));
        self.last = p;
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (c1, c2, p) = (self.p(x1, y1), self.p(x2, y2), self.p(x, y));
        self.segments.push(Segment::bezier(self.last, c1, c2, p));
        self.last = p;
    }
    fn close(&mut self) {
        if self.last != self.start {
            self.segments.push(Segment::linear(self.last, self.start));
        }
        self.last = self.start;
    }
}

/// The glyph for `ch`: from a Unicode character map, else (fonts such as
/// povlogo.ttf have none) from a Windows symbol map, where symbol fonts put
/// their characters at 0xF000 + code, or a Macintosh Roman one.
fn glyph_index(face: &ttf_parser::Face, ch: char) -> Option<ttf_parser::GlyphId> {
    if let Some(id) = face.glyph_index(ch) {
        return Some(id);
    }
    let code = ch as u32;
    let cmap = face.tables().cmap?;
    cmap.subtables.into_iter().find_map(|t| {
        use ttf_parser::PlatformId;
        match (t.platform_id, t.encoding_id) {
            (PlatformId::Windows, 0) => {
                t.glyph_index(0xF000 + code).or_else(|| t.glyph_index(code))
            }
            (PlatformId::Macintosh, 0) if code < 128 => t.glyph_index(code),
            _ => None,
        }
        .filter(|id| id.0 != 0)
    })
}

impl Text {
    /// `None` when the font cannot be read or no glyph has an outline.
    pub fn new(t: &scene::Text) -> Option<Text> {
        let data = std::fs::read(&t.font).ok()?;
        let face = ttf_parser::Face::parse(&data, 0).ok()?;
        let scale = 1.0 / f64::from(face.units_per_em());
        let mut pen = DVec3::ZERO;
        let mut glyphs = Vec::new();
        let mut previous = None;
        for ch in t.string.chars() {
            let Some(id) = glyph_index(&face, ch) else {
                pen.x += 0.5;
                previous = None;
                continue;
            };
            // Pairs the font's `kern` table names move closer or apart, as
            // in POV-Ray ("AV" in timrom.ttf: -0.187 em, measured).
            if let Some(left) = previous {
                pen.x += f64::from(kerning(&face, left, id)) * scale;
            }
            previous = Some(id);
            // POV-Ray starts the string at the first glyph's left edge, not
            // at its origin (measured with `povray`).
            if glyphs.is_empty() && pen.x == 0.0 {
                pen.x = -face
                    .glyph_bounding_box(id)
                    .map_or(0.0, |b| f64::from(b.x_min) * scale);
            }
            let mut outline = Outline {
                scale,
                shift: DVec2::new(pen.x, pen.y),
                start: DVec2::ZERO,
                last: DVec2::ZERO,
                segments: Vec::new(),
            };
            face.outline_glyph(id, &mut outline);
            let (z0, z1) = (pen.z, pen.z + t.thickness);
            if let Some(p) = Prism::from_segments(outline.segments, z0, z1, false, false) {
                glyphs.push(p);
            }
            let advance = face
                .glyph_hor_advance(id)
                .map_or(0.5, |a| f64::from(a) * scale);
            pen += DVec3::new(advance, 0.0, 0.0) + t.offset;
        }
        let bounds = glyphs
            .iter()
            .fold(Aabb::EMPTY, |a, g| a.union(g.bounds().padded(1e-9)));
        (!glyphs.is_empty()).then(|| Text {
            bounds: Aabb::new(swap(bounds.min), swap(bounds.max)),
            glyphs,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let r = Ray::new(swap(ray.origin), swap(ray.dir));
        for g in &self.glyphs {
            g.hits(&r, t_min, t_max, &mut |mut h| {
                h.normal = swap(h.normal);
                out.push(h);
            });
        }
    }

    /// The nearest crossing in `(t_min, t_max)`: each glyph is searched
    /// only up to the nearest crossing found so far.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let r = Ray::new(swap(ray.origin), swap(ray.dir));
        let mut best: Option<LocalHit> = None;
        for g in &self.glyphs {
            let limit = best.map_or(t_max, |b| b.t);
            if let Some(h) = g.nearest(&r, t_min, limit) {
                best = Some(h);
            }
        }
        best.map(|mut h| {
            h.normal = swap(h.normal);
            h
        })
    }

    pub fn inside(&self, p: DVec3) -> bool {
        let q = swap(p);
        self.glyphs.iter().any(|g| g.inside(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn povray_fonts_make_solid_glyphs() {
        let font = "/usr/share/povray-3.7/include/timrom.ttf";
        if !std::path::Path::new(font).exists() {
            return;
        }
        let t = Text::new(&scene::Text {
            font: font.into(),
            string: "O".into(),
            thickness: 0.5,
            offset: DVec3::ZERO,
        })
        .unwrap();
        let b = t.bounds();
        assert!(b.max.y > 0.6 && b.max.y < 1.0 && b.min.z >= -1e-6 && b.max.z <= 0.5 + 1e-6);
        // The O's ring is solid, its middle is a hole.
        let mid = DVec3::new((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0, 0.25);
        assert!(!t.inside(mid));
        assert!(t.inside(DVec3::new(b.min.x + 0.03, mid.y, 0.25)));
        let mut hits = Vec::new();
        t.intersect(
            &Ray::new(DVec3::new(mid.x, mid.y, -5.0), DVec3::Z),
            0.0,
            f64::INFINITY,
            &mut hits,
        );
        assert!(hits.is_empty());
        t.intersect(
            &Ray::new(DVec3::new(b.min.x - 1.0, mid.y, 0.25), DVec3::X),
            0.0,
            f64::INFINITY,
            &mut hits,
        );
        assert_eq!(hits.len(), 4);
        assert!(hits[0].normal.normalize().x < -0.9);
    }

    #[test]
    fn kerning_pairs_move_glyphs_even_in_unsorted_tables() {
        let font = "/usr/share/povray-3.7/include/timrom.ttf";
        if !std::path::Path::new(font).exists() {
            return;
        }
        let text = |s: &str| {
            Text::new(&scene::Text {
                font: font.into(),
                string: s.into(),
                thickness: 0.5,
                offset: DVec3::ZERO,
            })
            .unwrap()
            .bounds()
        };
        let data = std::fs::read(font).unwrap();
        let face = ttf_parser::Face::parse(&data, 0).unwrap();
        let id = |c| face.glyph_index(c).unwrap();
        let em = f64::from(face.units_per_em());
        let advance = |c| f64::from(face.glyph_hor_advance(id(c)).unwrap()) / em;
        let right = |c| f64::from(face.glyph_bounding_box(id(c)).unwrap().x_max) / em;
        let left = |c| f64::from(face.glyph_bounding_box(id(c)).unwrap().x_min) / em;
        // timrom.ttf: "A" "V" -187 units, "T" "o" -42 (listed out of the
        // format's order), "o" "L" none.
        for (pair, kern) in [("AV", -0.187), ("To", -0.042), ("oL", 0.0)] {
            let mut c = pair.chars();
            let (a, b) = (c.next().unwrap(), c.next().unwrap());
            let unkerned = -left(a) + advance(a) + right(b);
            let got = text(pair).max.x;
            assert!(
                (got - (unkerned + kern)).abs() < 1e-6,
                "{pair}: {got} vs {unkerned} + {kern}"
            );
        }
    }

    #[test]
    fn symbol_fonts_find_their_glyphs() {
        // povlogo.ttf has only a symbol character map.
        let font = "/usr/share/povray-3.7/include/povlogo.ttf";
        if !std::path::Path::new(font).exists() {
            return;
        }
        let t = Text::new(&scene::Text {
            font: font.into(),
            string: "P".into(),
            thickness: 0.5,
            offset: DVec3::ZERO,
        });
        assert!(t.is_some_and(|t| t.bounds().max.y > 0.5));
    }
}
