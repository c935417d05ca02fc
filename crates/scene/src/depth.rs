//! How deeply a scene's trees nest: objects in CSG, textures in texture
//! maps, pigments in pigment maps, objects in object patterns, functions
//! calling functions.
//!
//! The renderer prepares and evaluates these trees by recursion, one stack
//! frame (or a few) per level, so the front end rejects trees deeper than
//! it allows and the render threads get a stack sized for the deepest one.
//! Declared values make any depth cheap to write (`#declare P =
//! pigment { checker pigment { P } pigment { rgb 0 } }` in a loop), so the
//! depth is measured here with a heap stack, never by recursion. A map
//! that several entries share (`pigment { checker pigment { P } pigment
//! { P } }`, declared values are shared, not copied) is walked again only
//! where it is reached at a deeper level than before, so a tree that
//! doubles at every level costs its number of distinct maps, not 2^n.

use crate::function::{Function, Op};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, DefaultHasher};

use crate::texture::{NormalKind, Pattern, PatternSpec, PigmentKind, PlainTexture, SharedMap};
use crate::{Interior, Normal, Object, Pigment, Shape, Texture};

/// The deepest tree the front end accepts (`sdl`'s `MAX_OBJECT_DEPTH`).
pub const MAX_DEPTH: usize = 10_000;

/// A node of the walk.
#[derive(Clone, Copy)]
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
    let mut todo = Todo::new();
    todo.push((root, 1));
    // The deepest level each shared map's entries were walked at, by the
    // map's address (the tree is borrowed for the whole walk, so addresses
    // are not reused). A map reached again at no deeper level can add
    // nothing deeper than its first walk did. A map held once (most maps)
    // is reached only as often as its holder, so it needs no entry.
    // Fixed hash keys: std's random ones cost a system call (getrandom)
    // in every parse that shares a map; addresses need no flood defence.
    let mut walked: Option<HashMap<usize, usize, BuildHasherDefault<DefaultHasher>>> = None;
    let mut first_walk = |map: usize, level: usize| {
        let walked = walked.get_or_insert_with(HashMap::default);
        match walked.get(&map) {
            Some(&before) if before >= level => false,
            _ => {
                walked.insert(map, level);
                true
            }
        }
    };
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
                    if shared(&p.map).is_none_or(|m| first_walk(m, below)) {
                        for (_, t) in p.map.entries() {
                            todo.push((Node::Texture(t), below));
                        }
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
                    if shared(map).is_none_or(|m| first_walk(m, below)) {
                        for (_, p) in map.entries() {
                            todo.push((Node::Pigment(p), below));
                        }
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
                    if shared(map).is_none_or(|m| first_walk(m, below)) {
                        for (_, n) in map.entries() {
                            todo.push((Node::Normal(n), below));
                        }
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

/// The walk's stack: the first few entries inline, so that the usual
/// object (a primitive, its texture, pigment and finish) costs no heap
/// allocation; LIFO order throughout.
struct Todo<'a> {
    inline: [Option<(Node<'a>, usize)>; 8],
    len: usize,
    spill: Vec<(Node<'a>, usize)>,
}

impl<'a> Todo<'a> {
    fn new() -> Self {
        Todo {
            inline: [None; 8],
            len: 0,
            spill: Vec::new(),
        }
    }

    fn push(&mut self, entry: (Node<'a>, usize)) {
        if self.len < self.inline.len() {
            self.inline[self.len] = Some(entry);
            self.len += 1;
        } else {
            self.spill.push(entry);
        }
    }

    fn pop(&mut self) -> Option<(Node<'a>, usize)> {
        if let Some(entry) = self.spill.pop() {
            return Some(entry);
        }
        self.len = self.len.checked_sub(1)?;
        self.inline[self.len].take()
    }
}

/// A shared map's address, or `None` for a map held only here.
fn shared<T>(map: &SharedMap<T>) -> Option<usize> {
    let entries = map.shared();
    (std::sync::Arc::strong_count(entries) > 1).then(|| std::sync::Arc::as_ptr(entries) as usize)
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
    use crate::texture::tests::checker;
    use crate::{Color, Span};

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
    fn a_shared_map_is_walked_once_per_level() {
        // 200 levels that each use the level below twice: 2^200 paths
        // through 200 distinct maps.
        let mut p = Pigment::solid(Color::WHITE);
        for _ in 0..200 {
            p = checker(p.clone(), p);
        }
        assert_eq!(pigment_depth(&p), 201);
        // A map reached deeper on a later path is walked again there.
        let shallow = checker(Pigment::solid(Color::WHITE), Pigment::solid(Color::BLACK));
        let deep = checker(checker(shallow.clone(), shallow.clone()), shallow);
        assert_eq!(pigment_depth(&deep), 4);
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
