//! How deeply a scene's trees nest: objects in CSG, textures in texture
//! maps, pigments in pigment maps, objects in object patterns, functions
//! calling functions.
//!
//! The renderer prepares and evaluates these trees by recursion, one stack
//! frame (or a few) per level, so the front end rejects trees deeper than
//! it allows and the render threads get a stack sized for the deepest one.
//! Declared values make any depth cheap to write (`#declare P =
//! pigment { checker pigment { P } pigment { rgb 0 } }` in a loop), so the
//! depth is measured here with a heap stack, never by recursion.

use crate::function::{Function, Op};
use crate::texture::{NormalKind, Pattern, PatternSpec, PigmentKind, PlainTexture};
use crate::{Interior, Normal, Object, Pigment, Shape, Texture};

/// The deepest tree the front end accepts (`sdl`'s `MAX_OBJECT_DEPTH`).
pub const MAX_DEPTH: usize = 10_000;

/// A node of the walk.
enum Node<'a> {
    Object(&'a Object),
    Texture(&'a Texture),
    Plain(&'a PlainTexture),
    Pigment(&'a Pigment),
    Normal(&'a Normal),
    Pattern(&'a PatternSpec),
    Interior(&'a Interior),
}

/// Walks from `root` (level 1) and returns the deepest level reached.
/// Every node is one level below the node that holds it; a function adds
/// its own [`Function::nesting`] to the level of the node that uses it.
fn deepest(root: Node<'_>) -> usize {
    let mut deepest = 0;
    let mut todo: Vec<(Node<'_>, usize)> = vec![(root, 1)];
    while let Some((node, d)) = todo.pop() {
        deepest = deepest.max(d);
        let below = d + 1;
        let mut function = |f: &Function| deepest = deepest.max(d + f.nesting());
        match node {
            Node::Object(o) => {
                let children = match &o.shape {
                    Shape::Union(c)
                    | Shape::Merge(c)
                    | Shape::Intersection(c)
                    | Shape::Difference(c) => &c[..],
                    _ => &[],
                };
                for c in children.iter().chain(&o.bounded_by).chain(&o.clipped_by) {
                    todo.push((Node::Object(c), below));
                }
                for t in o.texture.iter().chain(&o.interior_texture) {
                    todo.push((Node::Texture(t), below));
                }
                if let Some(i) = &o.interior {
                    todo.push((Node::Interior(i), below));
                }
                match &o.shape {
                    Shape::Mesh(m) => {
                        for t in &m.textures {
                            todo.push((Node::Texture(t), below));
                        }
                    }
                    Shape::Blob(b) => {
                        for t in b.textures.iter().flatten() {
                            todo.push((Node::Texture(t), below));
                        }
                    }
                    Shape::Isosurface(iso) => function(&iso.function),
                    Shape::Parametric(p) => p.functions.iter().for_each(&mut function),
                    Shape::HeightField(h) => {
                        if let crate::HeightFieldSource::Function { function: f, .. } = &h.source {
                            function(f)
                        }
                    }
                    _ => {}
                }
            }
            Node::Texture(t) => match t {
                Texture::Plain(p) => todo.push((Node::Plain(p), below)),
                Texture::Layered(layers) => {
                    for p in layers {
                        todo.push((Node::Plain(p), below));
                    }
                }
                Texture::Patterned(p) => {
                    todo.push((Node::Pattern(&p.pattern), below));
                    for (_, t) in &p.map {
                        todo.push((Node::Texture(t), below));
                    }
                }
            },
            Node::Plain(p) => {
                todo.push((Node::Pigment(&p.pigment), below));
                if let Some(n) = &p.normal {
                    todo.push((Node::Normal(n), below));
                }
            }
            Node::Pigment(p) => match &p.kind {
                PigmentKind::Solid(_) => {}
                PigmentKind::ColorMapped { pattern, .. } => {
                    todo.push((Node::Pattern(pattern), below))
                }
                PigmentKind::PigmentMapped { pattern, map } => {
                    todo.push((Node::Pattern(pattern), below));
                    for (_, p) in map {
                        todo.push((Node::Pigment(p), below));
                    }
                }
                PigmentKind::Image(im) => {
                    if let Some(spec) = &im.modifiers {
                        todo.push((Node::Pattern(spec), below));
                    }
                }
            },
            Node::Normal(n) => match &n.kind {
                NormalKind::Pattern { pattern, .. } => todo.push((Node::Pattern(pattern), below)),
                NormalKind::NormalMapped { pattern, map } => {
                    todo.push((Node::Pattern(pattern), below));
                    for (_, n) in map {
                        todo.push((Node::Normal(n), below));
                    }
                }
                NormalKind::BumpMap { .. } => {}
            },
            Node::Pattern(spec) => match &spec.pattern {
                Pattern::Object(o) => todo.push((Node::Object(o), below)),
                Pattern::PigmentPattern(p) => todo.push((Node::Pigment(p), below)),
                Pattern::UserFunction(f) => function(f),
                _ => {}
            },
            Node::Interior(i) => {
                for m in &i.media {
                    for p in &m.density {
                        todo.push((Node::Pigment(p), below));
                    }
                }
            }
        }
    }
    deepest
}

/// The levels of an object's tree: 1 for a primitive, one more than its
/// deepest child, clipping or bounding object, texture, interior or
/// function (a texture counts its maps, patterns and pattern objects).
pub fn object_depth(o: &Object) -> usize {
    deepest(Node::Object(o))
}

/// The levels of a pigment's tree: 1 for a solid pigment, one more than
/// its deepest map entry or pattern.
pub fn pigment_depth(p: &Pigment) -> usize {
    deepest(Node::Pigment(p))
}

/// The levels of a pattern's tree: 1, or one more than its object,
/// pigment or function.
pub fn pattern_depth(p: &PatternSpec) -> usize {
    deepest(Node::Pattern(p))
}

/// The levels of a normal's tree.
pub fn normal_depth(n: &Normal) -> usize {
    deepest(Node::Normal(n))
}

/// The levels of evaluation below a function's own that its ops need: a
/// call needs the callee's [`Function::nesting`], a pattern or pigment
/// function the depth of its pattern or pigment.
pub(crate) fn ops_nesting(code: &[Op]) -> usize {
    code.iter()
        .map(|op| match op {
            Op::Call(f, _) => f.nesting(),
            Op::Pattern(p) => pattern_depth(&p.spec),
            Op::Pigment(p, _) => pigment_depth(&p.pigment),
            _ => 0,
        })
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::PatternSpec;
    use crate::{Color, Span};

    fn checker(a: Pigment, b: Pigment) -> Pigment {
        Pigment {
            kind: PigmentKind::PigmentMapped {
                pattern: Box::new(PatternSpec::new(Pattern::Checker)),
                map: vec![(0.0, a), (1.0, b)],
            },
            ..Pigment::default()
        }
    }

    #[test]
    fn a_pigment_chain_counts_every_level() {
        let mut p = Pigment::solid(Color::WHITE);
        assert_eq!(pigment_depth(&p), 1);
        for _ in 0..50_000 {
            p = checker(p, Pigment::solid(Color::BLACK));
        }
        // 50,000 maps, each one level, and the last solid pigment.
        assert_eq!(pigment_depth(&p), 50_001);
        let mut o = Object::new(
            Shape::Sphere {
                center: glam::DVec3::ZERO,
                radius: 1.0,
            },
            Span::default(),
        );
        o.texture = Some(Texture::Plain(Box::new(PlainTexture {
            pigment: p,
            ..PlainTexture::default()
        })));
        // The object, its texture, the plain texture, its pigment chain.
        let depth = object_depth(&o);
        // Freeing the chain recurses; keep it off the test thread's stack
        // (also when the assertion fails).
        std::mem::forget(o);
        assert_eq!(depth, 50_004);
    }

    #[test]
    fn a_function_chain_is_measured_once_per_function() {
        use std::sync::Arc;
        let xyz = || vec!["x".into(), "y".into(), "z".into()];
        let mut f = Arc::new(Function::new(xyz(), vec![Op::Internal(999, 0)], 1));
        assert_eq!(f.nesting(), 1);
        assert_eq!(f.unsupported_internal(), Some(999));
        // 100,000 calls deep: each function looks only at its own ops (the
        // chain was walked again at every call site before, 5e9 steps).
        for _ in 0..100_000 {
            let code = vec![Op::Arg(0), Op::Arg(1), Op::Arg(2), Op::Call(f, 3)];
            f = Arc::new(Function::new(xyz(), code, 3));
        }
        let (nesting, unsupported) = (f.nesting(), f.unsupported_internal());
        std::mem::forget(f);
        assert_eq!(nesting, 100_001);
        assert_eq!(unsupported, Some(999));
        // A pigment function adds its pigment's depth.
        let p = checker(Pigment::solid(Color::WHITE), Pigment::solid(Color::BLACK));
        assert_eq!(Function::pigment(xyz(), p).nesting(), 3);
    }

    #[test]
    fn the_scene_counts_its_sky_and_functions() {
        let mut scene = crate::Scene::default();
        assert_eq!(scene.max_object_depth(), 0);
        let mut p = Pigment::solid(Color::WHITE);
        for _ in 0..20 {
            p = checker(p, Pigment::solid(Color::BLACK));
        }
        scene.sky_sphere = Some(crate::SkySphere {
            pigments: vec![p],
            emission: Color::WHITE,
            transform: crate::Transform::IDENTITY,
        });
        assert_eq!(scene.max_object_depth(), 21);
    }

    #[test]
    fn an_object_pattern_counts_its_object() {
        let inner = Object::new(
            Shape::Sphere {
                center: glam::DVec3::ZERO,
                radius: 1.0,
            },
            Span::default(),
        );
        let spec = PatternSpec::new(Pattern::Object(Box::new(inner)));
        assert_eq!(pattern_depth(&spec), 2);
        assert_eq!(pattern_depth(&PatternSpec::new(Pattern::Bozo)), 1);
    }
}
