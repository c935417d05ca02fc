//! The prepared, world-space geometry of a scene: primitives with their
//! placements, CSG trees, materials, and the BVH over top-level objects.
//!
//! CSG follows POV-Ray's definitions, hit by hit (each crossing of a child
//! surface is kept or dropped on its own, by `inside` tests at its point):
//!
//! ```pov
//! union        { A B ... }  // every surface of every child
//! merge        { A B ... }  // surfaces of a child not inside another child
//! intersection { A B ... }  // surfaces of a child inside all the others
//! difference   { A B ... }  // A ∩ ¬B ∩ ¬C ...: B's surfaces (normals
//!                           // flipped) inside A, A's outside B, C, ...
//! object { A inverse }      // same surfaces, normals flipped, inside swapped
//! object { A clipped_by { B ... } }  // A's surfaces inside all of B ...
//! object { A bounded_by { B ... } }  // A, skipped when the ray misses B ...
//! ```
//!
//! Inside: a union or merge contains what any child contains, an
//! intersection what all do, a difference what its first child contains and
//! the others do not; `inverse` negates; clipping objects must also contain
//! the point.
//!
//! Top-level plain unions (no `inverse`, `clipped_by` or `bounded_by`) are
//! split into their children, as POV-Ray does, so that each part gets its
//! own place in the BVH. Every node keeps a box around its surface and one
//! around its solid, which may be infinite on some sides (`accel::bounds`):
//! an intersection of infinite shapes, such as shapes.inc's `Cylinder_Y`
//! between two planes, meets its children's boxes and gets a finite one.
//! Objects whose surface box is still infinite (planes, and CSG or clipped
//! objects open to infinity) are tested on every ray.

use glam::{DVec2, DVec3};
use scene::ObjectFlags;

use crate::accel::bounds::{self, Separable, ALL};
use crate::accel::Bvh;
use crate::math::{Aabb, Placement, Ray};
use crate::shape::{LocalHit, Primitive};

/// The distance along a ray below which a hit counts as the surface the
/// ray left. Hit points are accurate to about 1e-12 relative in scenes of
/// ordinary scale, so this leaves a wide margin without swallowing thin
/// features.
pub const EPSILON: f64 = 1e-6;

/// Which kind of ray is traced; each kind skips the objects marked to be
/// invisible to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayKind {
    /// Skips `no_image` objects.
    Camera,
    /// Reflection and refraction rays; skip `no_reflection` objects.
    Secondary,
    /// Skips `no_shadow` objects.
    Shadow,
    /// Radiosity's gathering rays; skip `no_radiosity` objects (and see
    /// `no_image` and `no_reflection` ones, measured).
    Radiosity,
}

impl RayKind {
    fn skips(self, flags: &ObjectFlags) -> bool {
        match self {
            RayKind::Camera => flags.no_image,
            RayKind::Secondary => flags.no_reflection,
            RayKind::Shadow => flags.no_shadow,
            RayKind::Radiosity => flags.no_radiosity,
        }
    }
}

/// What a shadow ray meets on its way to a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Occlusion {
    /// Nothing: the light arrives whole.
    Clear,
    /// An opaque surface: no light arrives.
    Opaque,
    /// Only transparent surfaces; the nearest one.
    Transparent(SurfaceHit),
}

/// A crossing that the shadow query passed whole (`Geometry::occlusion`'s
/// `through`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Passed {
    pub t: f64,
    /// Index into `Geometry::materials()`.
    pub material: u32,
    /// The top-level node crossed.
    pub node: u32,
    /// Whether the ray enters the solid there, for boxes and spheres (as
    /// `Geometry::convex_crossings` tells it); false for other shapes.
    pub entering: bool,
}

/// What a shadow ray meets on one top-level object.
enum ShadowHit {
    None,
    Opaque,
    Transparent(CsgHit),
}

/// What a visible leaf is made of, with inheritance already resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafMaterial {
    /// Index into `Geometry::textures()`; `None` means the default texture.
    pub texture: Option<u32>,
    pub interior_texture: Option<u32>,
    /// Index into `Geometry::interiors()`.
    pub interior: Option<u32>,
    /// Index into `Geometry::light_groups()`: the innermost light_group
    /// the leaf is in; `None` for objects outside every group.
    pub light_group: Option<u32>,
    /// Index into `Geometry::blob_texturings()`: a blob whose components
    /// carry their own textures.
    pub blob: Option<u32>,
    /// Effective flags: the `no_shadow`, `no_image`, `no_reflection`,
    /// `double_illuminate` and `hollow` of enclosing CSG objects apply to
    /// their children.
    pub flags: ObjectFlags,
}

/// The nearest surface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// World distance along the unit-length ray.
    pub t: f64,
    /// World-space hit point.
    pub point: DVec3,
    /// World-space unit normal, pointing out of the solid (flipped on holes
    /// cut by `difference` and on `inverse` objects); for flat shapes their
    /// natural normal, for smooth triangles the interpolated one.
    pub normal: DVec3,
    /// Surface coordinates where the shape defines them, else zero; zero
    /// too where the material's textures never read them
    /// (`Geometry::set_uv_readers`).
    pub uv: DVec2,
    /// Index into `Geometry::materials()`.
    pub material: u32,
    /// The leaf hit, for [`Geometry::object_point`].
    leaf: u32,
}

/// Reusable per-thread buffers for ray queries, so that tracing allocates
/// nothing once they have grown to the scene's needs.
#[derive(Default)]
pub struct Scratch {
    local: Vec<LocalHit>,
    hits: Vec<CsgHit>,
    /// A CSG node's candidate crossings, nearest first: (t, index into
    /// `hits`, child index).
    order: Vec<(f64, u32, u32)>,
}

/// A crossing found while evaluating CSG: which leaf, in object terms, and
/// whether an odd number of `inverse`/subtraction steps flip its normal.
#[derive(Clone, Copy, Debug)]
struct CsgHit {
    leaf: u32,
    flip: bool,
    local: LocalHit,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CsgOp {
    Union,
    Merge,
    Intersection,
    Difference,
}

#[derive(Debug)]
enum NodeKind {
    Leaf(Box<Leaf>),
    Csg { op: CsgOp, children: Span },
}

#[derive(Debug)]
struct Leaf {
    prim: Primitive,
    placement: Placement,
    /// Index into `materials`; `u32::MAX` for clipping and bounding shapes,
    /// which are never seen.
    material: u32,
    /// For meshes with per-face textures: the material of mesh texture 0;
    /// texture k has material `face_materials + k`.
    face_materials: u32,
    flags: ObjectFlags,
    /// Planes: their object-space normal, which all their hits carry, and
    /// its world normal, so that a hit's normal is not normalised again.
    flat_normal: Option<(DVec3, DVec3)>,
}

/// A range of `Geometry::links`.
#[derive(Clone, Copy, Debug, Default)]
struct Span {
    start: u32,
    len: u32,
}

impl Span {
    fn range(self) -> std::ops::Range<usize> {
        self.start as usize..(self.start + self.len) as usize
    }
}

#[derive(Debug)]
struct Node {
    kind: NodeKind,
    inverse: bool,
    clipped_by: Span,
    bounded_by: Span,
    /// A box holding every surface point the node can report; infinite on
    /// the sides where the surface is.
    surface: Aabb,
    /// A box holding every point inside the node; empty when it has no
    /// inside.
    solid: Aabb,
    /// For leaves that are quadrics (`Primitive::quadric`) whose world
    /// form has no cross terms: the form, zero on the surface; `inside`
    /// and `outside` are `<= 0` at points inside and outside the node.
    forms: Option<Forms>,
    /// Per `RayKind`: every visible leaf below is skipped by that kind.
    skipped: [bool; 4],
    /// A clipped polynomial leaf whose `surface` box holds every point it
    /// can report: no `bounded_by`, or the same objects as its clips
    /// (`bounded_by { clipped_by }`). Its roots are sought only over the
    /// ray's span in that box.
    span_solve: bool,
    /// The surface box padded as the BVH holds it, where it is finite and
    /// not empty: the box test of the shadow query for the objects it tries
    /// outside the BVH (`Geometry::may_cross`). Leaves only: a CSG node's
    /// shadow test begins with its surface box.
    cull: Option<Aabb>,
    /// A CSG node whose children are all simple leaves (`is_simple_leaf`),
    /// at most `MAX_SIMPLE_KIDS` of them: its crossings are found without
    /// hit lists (`Geometry::nearest_simple`).
    simple_kids: bool,
    /// `simple_kids`, and every child has the same material (contents,
    /// not index): a shadow ray's verdict on the node is that of its
    /// nearest kept crossing.
    uniform_kids: bool,
}

/// Tags an index into `Scratch::local` (not `Scratch::hits`) in
/// `Scratch::order`.
const LOCAL_CROSSING: u32 = 1 << 31;

/// At most this many children make a CSG node of simple leaves.
const MAX_SIMPLE_KIDS: usize = 8;

/// A crossing of a simple CSG child (see `Node::simple_kids`), packed
/// beside its parameter: the child's index, and for boxes the face axis
/// and whether it is the far side of the slabs (`BoxShape::slabs`). The
/// parameters and these tags are kept in two arrays, which are cleared
/// for every query in a few wide stores (an array of structs took two
/// stores a slot, 32 of the 78 instructions before the first child).
#[derive(Clone, Copy, Default)]
struct SimpleCrossing(u32);

impl SimpleCrossing {
    fn new(kid: usize, axis: usize, far: bool) -> Self {
        SimpleCrossing(kid as u32 | (axis as u32) << 16 | (far as u32) << 24)
    }

    fn kid(self) -> usize {
        (self.0 & 0xffff) as usize
    }

    fn axis(self) -> usize {
        (self.0 >> 16 & 0xff) as usize
    }

    fn far(self) -> bool {
        self.0 >> 24 != 0
    }
}

impl Node {
    /// A plane or box leaf without clipping or bounding: its crossings
    /// and inside test are cheap enough to judge in place.
    fn is_simple_leaf(&self) -> bool {
        matches!(&self.kind, NodeKind::Leaf(l) if matches!(l.prim, Primitive::Plane(_) | Primitive::Box(_)))
            && self.clipped_by.len == 0
            && self.bounded_by.len == 0
    }
}

/// A quadric leaf's world-space forms, which narrow CSG boxes.
#[derive(Clone, Copy, Debug)]
struct Forms {
    surface: Separable,
    inside: Separable,
    /// `None` for clipped leaves: outside the clip is outside the node.
    outside: Option<Separable>,
}

/// The ray with its reciprocal direction, for box tests along the way.
struct WorldRay<'a> {
    ray: &'a Ray,
    inv_dir: DVec3,
}

/// Inherited properties while walking the scene's object tree.
#[derive(Clone, Copy, Default)]
struct Inherited {
    light_group: Option<u32>,
    texture: Option<u32>,
    interior_texture: Option<u32>,
    interior: Option<u32>,
    flags: ObjectFlags,
}

/// The scene's geometry, ready for ray queries.
#[derive(Debug, Default)]
pub struct Geometry {
    /// Height-field images that could not be read or decoded (the field is
    /// left out); the caller reports them.
    pub load_errors: Vec<crate::texture::image::ImageError>,
    nodes: Vec<Node>,
    /// Child, clipping and bounding node lists, referred to by `Span`s.
    links: Vec<u32>,
    textures: Vec<scene::Texture>,
    interiors: Vec<scene::Interior>,
    light_groups: Vec<scene::LightGroup>,
    materials: Vec<LeafMaterial>,
    blob_texturings: Vec<crate::blob_texture::BlobTexturing>,
    /// Top-level objects (after splitting unions) with their interiors.
    top: Vec<(u32, Option<u32>)>,
    bvh: Bvh,
    /// Node ids of BVH slots.
    bvh_nodes: Vec<u32>,
    /// Objects with unbounded surfaces, tested on every ray.
    unbounded: Vec<u32>,
    bounds: Aabb,
    /// Per material: whether its textures read the surface's uv; empty
    /// when all may.
    uv_readers: Vec<bool>,
    /// Per node: the top-level object it belongs to (filled as they are
    /// built), then, once the geometry is built, that object where it is
    /// isolated (`u32::MAX` elsewhere): its box is clear of every other
    /// object's box and of every unbounded plane, so a ray starting on its
    /// surface meets it before anything else if it meets it at all
    /// ([`Geometry::intersect_from`]).
    isolated: Vec<u32>,
}

/// At most this many top-level objects are checked for isolation (pair by
/// pair).
const ISOLATION_OBJECTS: usize = 64;

impl Geometry {
    /// Prepares the scene's objects. A leaf without a texture takes its
    /// nearest CSG ancestor's, and likewise for interior and interior
    /// texture.
    pub fn build(objects: &[scene::Object]) -> Geometry {
        let mut g = Geometry::default();
        for o in objects {
            g.add_top(o, Inherited::default());
        }
        let mut boxes = Vec::new();
        let mut ids = Vec::new();
        for &(id, _) in &g.top {
            let b = g.nodes[id as usize].surface;
            if b.is_empty() {
                continue;
            }
            if bounds::is_finite(&b) {
                boxes.push(b.padded(1e-9));
                ids.push(id);
            } else {
                g.unbounded.push(id);
            }
        }
        let (bvh, order) = Bvh::build_objects(&boxes);
        g.bounds = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(*b));
        g.mark_isolated(&boxes, &ids);
        g.bvh_nodes = order.iter().map(|&k| ids[k as usize]).collect();
        g.bvh = bvh;
        g
    }

    /// Turns `isolated` from each node's top-level object into that object
    /// where it is isolated: bounded (`boxes[k]` for `ids[k]`, as the BVH
    /// holds them), its box apart from every other one by a gap far beyond
    /// rounding, and every unbounded object a plain plane with the whole
    /// box on one side of it. A ray from a point of such an object's
    /// surface that meets it there meets nothing else first: its path up to
    /// that hit lies in the box, and every other surface outside.
    fn mark_isolated(&mut self, boxes: &[Aabb], ids: &[u32]) {
        let margin = |b: &Aabb| 1e-7 * (1.0 + b.min.abs().max(b.max.abs()).max_element());
        let apart = |a: &Aabb, b: &Aabb| {
            let m = margin(a).max(margin(b));
            a.max.x + m < b.min.x
                || b.max.x + m < a.min.x
                || a.max.y + m < b.min.y
                || b.max.y + m < a.min.y
                || a.max.z + m < b.min.z
                || b.max.z + m < a.min.z
        };
        let beside_planes = |b: &Aabb| {
            self.unbounded.iter().all(|&u| {
                let node = &self.nodes[u as usize];
                let NodeKind::Leaf(leaf) = &node.kind else {
                    return false;
                };
                let Primitive::Plane(plane) = &leaf.prim else {
                    return false;
                };
                if node.clipped_by.len != 0 || node.bounded_by.len != 0 {
                    return false;
                }
                let m = margin(b);
                let (mut below, mut above) = (true, true);
                for k in 0..8 {
                    let c = DVec3::new(
                        if k & 1 == 0 { b.min.x } else { b.max.x },
                        if k & 2 == 0 { b.min.y } else { b.max.y },
                        if k & 4 == 0 { b.min.z } else { b.max.z },
                    );
                    let q = leaf.placement.point_to_object(c);
                    let s = plane.normal.dot(q) - plane.distance;
                    let scale = m * (1.0 + q.abs().max_element());
                    below &= s < -scale;
                    above &= s > scale;
                }
                below || above
            })
        };
        let mut alone = vec![false; self.nodes.len()];
        if ids.len() <= ISOLATION_OBJECTS {
            for (k, b) in boxes.iter().enumerate() {
                alone[ids[k] as usize] = beside_planes(b)
                    && boxes.iter().enumerate().all(|(j, o)| j == k || apart(b, o));
            }
        }
        for top in &mut self.isolated {
            if !alone[*top as usize] {
                *top = u32::MAX;
            }
        }
    }

    /// The top-level object of `hit` where it is isolated (see
    /// [`Geometry::intersect_from`]).
    #[inline]
    pub fn isolated_object(&self, hit: &SurfaceHit) -> Option<u32> {
        let top = *self.isolated.get(hit.leaf as usize)?;
        (top != u32::MAX).then_some(top)
    }

    /// [`Geometry::intersect`] for a ray from a point of the surface of
    /// `object`, an isolated object ([`Geometry::isolated_object`]), such
    /// as one refracted into it: where `object` has a hit it is the
    /// nearest (the ray meets nothing else on the way there), so the other
    /// objects are tested only when it has none. The same hit as
    /// `intersect`, which would find it with `nearest_in` too.
    pub fn intersect_from(
        &self,
        object: u32,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
    ) -> Option<SurfaceHit> {
        let wray = WorldRay {
            ray,
            inv_dir: ray.dir.recip(),
        };
        match self.nearest_in(object, &wray, t_min, t_max, kind, scratch) {
            Some(h) => Some(self.surface_hit(ray, &h)),
            None => self.intersect(ray, t_min, t_max, kind, scratch),
        }
    }

    pub fn textures(&self) -> &[scene::Texture] {
        &self.textures
    }

    /// Blobs with component textures (`LeafMaterial::blob`).
    pub fn blob_texturings(&self) -> &[crate::blob_texture::BlobTexturing] {
        &self.blob_texturings
    }

    pub fn interiors(&self) -> &[scene::Interior] {
        &self.interiors
    }

    /// The light groups leaves refer to (`LeafMaterial::light_group`).
    pub fn light_groups(&self) -> &[scene::LightGroup] {
        &self.light_groups
    }

    pub fn materials(&self) -> &[LeafMaterial] {
        &self.materials
    }

    /// Which materials' textures read the surface's uv (`uv_mapping`),
    /// one flag per material: the hits of the others get no uv, which for
    /// spheres and boxes would be computed per shaded hit.
    pub fn set_uv_readers(&mut self, readers: Vec<bool>) {
        debug_assert_eq!(readers.len(), self.materials.len());
        self.uv_readers = readers;
    }

    /// The hit point in the space of the primitive hit.
    pub fn object_point(&self, hit: &SurfaceHit) -> DVec3 {
        self.leaf(hit.leaf).placement.point_to_object(hit.point)
    }

    /// The box around all bounded objects (empty when there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Whether every object is bounded: all surfaces lie in
    /// [`Geometry::bounds`].
    pub fn all_bounded(&self) -> bool {
        self.unbounded.is_empty()
    }

    /// The nearest hit with `t` in `(t_min, t_max)`; `ray.dir` is unit
    /// length, in world space. Camera rays skip `no_image` leaves, secondary
    /// rays `no_reflection` leaves, shadow rays `no_shadow` leaves.
    pub fn intersect(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
    ) -> Option<SurfaceHit> {
        let wray = WorldRay {
            ray,
            inv_dir: ray.dir.recip(),
        };
        let mut best: Option<CsgHit> = None;
        let t_end = self.bvh.traverse(
            ray.origin,
            wray.inv_dir,
            t_min,
            t_max,
            |first, count, mut t_end| {
                for slot in first..first + count {
                    let id = self.bvh_nodes[slot as usize];
                    if let Some(h) = self.nearest_in(id, &wray, t_min, t_end, kind, scratch) {
                        t_end = h.local.t;
                        best = Some(h);
                    }
                }
                t_end
            },
        );
        // POV-Ray tests the unbounded objects first: at an exact tie with a
        // bounded object's hit (a box standing on the floor plane, seen
        // from inside the box), the unbounded one is the hit. Among
        // themselves, as among bounded ones, the first declared wins.
        let mut t_end = if best.is_some() {
            t_end.next_up()
        } else {
            t_end
        };
        for &id in &self.unbounded {
            if let Some(h) = self.nearest_unbounded(id, &wray, t_min, t_end, kind, scratch) {
                t_end = h.local.t;
                best = Some(h);
            }
        }
        best.map(|h| self.surface_hit(ray, &h))
    }

    /// The geometry's only object, where it is one bounded leaf without
    /// clipping or bounding (whatever its shape).
    fn single_plain_leaf(&self) -> Option<(&Node, &Leaf)> {
        let [id] = self.bvh_nodes[..] else {
            return None;
        };
        if !self.unbounded.is_empty() {
            return None;
        }
        let node = &self.nodes[id as usize];
        let NodeKind::Leaf(leaf) = &node.kind else {
            return None;
        };
        if node.clipped_by.len != 0 || node.bounded_by.len != 0 {
            return None;
        }
        Some((node, leaf))
    }

    /// Where the geometry is one box or sphere (a single bounded leaf
    /// without clipping or bounding, not skipped by `kind`): the
    /// crossings of `ray` with `t` in `(t_min, ∞)`, near to far, as `(t,
    /// entering)`: the `t` of the hits that [`Geometry::intersect`] finds
    /// from `t_min` and from just past each crossing (a box's slabs and a
    /// sphere's roots do not depend on the interval), and whether the ray
    /// enters the solid there (the near slab or root; the far one of an
    /// `inverse` shape), so a caller walking the crossings needs one query
    /// instead of one per crossing (media containers). `None` for any
    /// other geometry.
    pub fn convex_crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        kind: RayKind,
    ) -> Option<([(f64, bool); 2], usize)> {
        let (node, leaf) = self.single_plain_leaf()?;
        if node.skipped[kind as usize] {
            return None;
        }
        let oray = leaf.placement.ray_to_object(ray);
        let Some((near, far)) = convex_pair(&leaf.prim, &oray)? else {
            return Some(([(0.0, false); 2], 0));
        };
        let mut out = [(0.0, false); 2];
        let mut n = 0;
        for (t, entering) in [(near, !node.inverse), (far, node.inverse)] {
            if t > t_min && t < f64::INFINITY {
                out[n] = (t, entering);
                n += 1;
            }
        }
        Some((out, n))
    }

    /// Where this geometry is one box or sphere (as for
    /// [`Geometry::convex_crossings`]): the top-level node of `other` that
    /// is the same shape in the same place (equal data, so its crossings
    /// have the same `t` bit for bit), when exactly one is, and it is a
    /// plain leaf.
    pub fn same_convex_in(&self, other: &Geometry) -> Option<u32> {
        let (node, leaf) = self.single_plain_leaf()?;
        let same = |o: &Node| {
            let NodeKind::Leaf(l) = &o.kind else {
                return false;
            };
            let shape = match (&leaf.prim, &l.prim) {
                (Primitive::Box(a), Primitive::Box(b)) => a == b,
                (Primitive::Sphere(a), Primitive::Sphere(b)) => a == b,
                _ => false,
            };
            shape
                && l.placement == leaf.placement
                && o.inverse == node.inverse
                && o.clipped_by.len == 0
                && o.bounded_by.len == 0
        };
        let mut found = None;
        for &(top, _) in &other.top {
            if same(&other.nodes[top as usize]) {
                if found.is_some() {
                    return None;
                }
                found = Some(top);
            }
        }
        found
    }

    /// [`Geometry::nearest_in`] for an unbounded object, with plain planes
    /// (most of them: floors, walls, skies) tested in place: the same
    /// arithmetic as `Plane::nearest` by way of `nearest_in`, without the
    /// two calls and their dispatch, which cost more than the plane test
    /// itself on every ray.
    #[inline(always)]
    fn nearest_unbounded(
        &self,
        id: u32,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
    ) -> Option<CsgHit> {
        let node = &self.nodes[id as usize];
        if let NodeKind::Leaf(leaf) = &node.kind {
            if let Primitive::Plane(plane) = &leaf.prim {
                if node.clipped_by.len == 0 && node.bounded_by.len == 0 {
                    if node.skipped[kind as usize] {
                        return None;
                    }
                    let oray = leaf.placement.ray_to_object(wray.ray);
                    let t = plane.crossing(&oray, t_min, t_max)?;
                    return Some(CsgHit {
                        leaf: id,
                        flip: node.inverse,
                        local: plane.hit_at(&oray, t),
                    });
                }
            }
        }
        self.nearest_in(id, wray, t_min, t_max, kind, scratch)
    }

    /// The shadow query between `t_min` and `t_max`: whether an opaque
    /// surface (one whose material `opaque` accepts) lies anywhere on the
    /// segment, and otherwise the nearest (transparent) hit, from which the
    /// caller continues. Unlike [`Geometry::intersect`] it stops at the
    /// first opaque surface found, in any order: light crossing the segment
    /// is zero wherever that surface is. `objects`, when given, are the only
    /// top-level objects the segment can meet (as [`Geometry::fan_objects`]
    /// finds them): only they are tested, without the BVH and the unbounded
    /// objects. `hint` is a top-level object to try first (the last
    /// blocker; `u32::MAX` for none); it is updated to the object that
    /// blocked. `opaque` must judge a material by its contents alone
    /// (equal `LeafMaterial`s, equal verdicts).
    ///
    /// `through` names the materials whose surfaces the caller passes
    /// without looking at the hit (a constant shadow filter: a clear
    /// container's walls): every crossing in the segment of a plain leaf
    /// of such a material (no CSG, clipping or bounding; not a mesh) is
    /// written to `crossings`, near to far, instead of
    /// being a transparent hit, so one query walks through any number of
    /// them. Only those nearer than the `Transparent` hit are kept. A
    /// material `opaque` accepts blocks, whatever `through` says.
    #[allow(clippy::too_many_arguments)]
    pub fn occlusion(
        &self,
        objects: Option<&[u32]>,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
        opaque: impl Fn(u32) -> bool,
        through: impl Fn(u32) -> bool,
        crossings: &mut Vec<Passed>,
        hint: &mut u32,
    ) -> Occlusion {
        let wray = WorldRay {
            ray,
            inv_dir: ray.dir.recip(),
        };
        crossings.clear();
        let mut best: Option<CsgHit> = None;
        // Whether object `id` blocks the segment; else its transparent hit
        // is kept if it is the nearest so far, or its crossings recorded.
        let mut test = |id: u32, best: &mut Option<CsgHit>, scratch: &mut Scratch| -> bool {
            if let Some(m) = self.passed_leaf(id, kind, &opaque, &through) {
                self.leaf_crossings(id, &wray, t_min, t_max, scratch, |t, entering| {
                    crossings.push(Passed {
                        t,
                        material: m,
                        node: id,
                        entering,
                    })
                });
                return false;
            }
            match self.shadow_hit_in(id, &wray, t_min, t_max, kind, scratch, &opaque) {
                ShadowHit::Opaque => true,
                ShadowHit::Transparent(h) => {
                    if best.is_none_or(|b| h.local.t < b.local.t) {
                        *best = Some(h);
                    }
                    false
                }
                ShadowHit::None => false,
            }
        };
        let tried = *hint;
        if tried != u32::MAX
            && objects.is_none_or(|o| o.contains(&tried))
            && self.may_cross(tried, &wray, t_min, t_max)
            && test(tried, &mut best, scratch)
        {
            return Occlusion::Opaque;
        }
        let blocker = match objects {
            Some(objects) => objects
                .iter()
                .copied()
                .find(|&id| id != tried && test(id, &mut best, scratch)),
            None => {
                let mut blocker = self.unbounded.iter().copied().find(|&id| {
                    id != tried
                        && self.may_cross(id, &wray, t_min, t_max)
                        && test(id, &mut best, scratch)
                });
                if blocker.is_none() {
                    self.bvh.traverse(
                        ray.origin,
                        wray.inv_dir,
                        t_min,
                        t_max,
                        |first, count, t_end| {
                            for slot in first..first + count {
                                let id = self.bvh_nodes[slot as usize];
                                if id != tried && test(id, &mut best, scratch) {
                                    blocker = Some(id);
                                    // Ends the traversal: no box is nearer
                                    // than -inf.
                                    return f64::NEG_INFINITY;
                                }
                            }
                            t_end
                        },
                    );
                }
                blocker
            }
        };
        if let Some(id) = blocker {
            *hint = id;
            return Occlusion::Opaque;
        }
        if !crossings.is_empty() {
            if let Some(h) = &best {
                crossings.retain(|c| c.t < h.local.t);
            }
            crossings.sort_unstable_by(|a, b| a.t.total_cmp(&b.t));
        }
        match best {
            Some(h) => Occlusion::Transparent(self.surface_hit(ray, &h)),
            None => Occlusion::Clear,
        }
    }

    /// The material of top-level node `id` where the shadow query takes
    /// all its crossings whole (`occlusion`'s `through`): a plain leaf of
    /// one of the shapes `leaf_crossings` knows, not skipped by `kind`, whose
    /// material is passed through and not opaque.
    #[inline]
    fn passed_leaf(
        &self,
        id: u32,
        kind: RayKind,
        opaque: &impl Fn(u32) -> bool,
        through: &impl Fn(u32) -> bool,
    ) -> Option<u32> {
        let node = &self.nodes[id as usize];
        let NodeKind::Leaf(leaf) = &node.kind else {
            return None;
        };
        let plain =
            node.clipped_by.len == 0 && node.bounded_by.len == 0 && !node.skipped[kind as usize];
        let known = matches!(
            leaf.prim,
            Primitive::Box(_)
                | Primitive::Sphere(_)
                | Primitive::Plane(_)
                | Primitive::Cylinder(_)
                | Primitive::Cone(_)
                | Primitive::Disc(_)
                | Primitive::Torus(_)
                | Primitive::Triangle(_)
                | Primitive::SmoothTriangle(_)
                | Primitive::Polygon(_)
        );
        let m = leaf.material;
        (plain && known && m != u32::MAX && through(m) && !opaque(m)).then_some(m)
    }

    /// Every crossing of plain leaf `id` (a shape `passed_leaf` accepts)
    /// with `t` in `(t_min, t_max)`, each `t` as its `nearest` query
    /// computes it, and for boxes and spheres whether the ray enters there
    /// (as [`Geometry::convex_crossings`] has it).
    fn leaf_crossings(
        &self,
        id: u32,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        scratch: &mut Scratch,
        mut found: impl FnMut(f64, bool),
    ) {
        let node = &self.nodes[id as usize];
        let NodeKind::Leaf(leaf) = &node.kind else {
            return;
        };
        let oray = leaf.placement.ray_to_object(wray.ray);
        let mut keep = |t: f64, entering: bool| {
            if t > t_min && t < t_max {
                found(t, entering);
            }
        };
        if let Some(pair) = convex_pair(&leaf.prim, &oray) {
            if let Some((t0, t1)) = pair {
                keep(t0, !node.inverse);
                keep(t1, node.inverse);
            }
            return;
        }
        match &leaf.prim {
            Primitive::Plane(p) => {
                if let Some(t) = p.crossing(&oray, t_min, t_max) {
                    keep(t, false);
                }
            }
            prim => {
                let from = scratch.local.len();
                prim.intersect(&oray, t_min, t_max, &mut scratch.local);
                for h in &scratch.local[from..] {
                    keep(h.t, false);
                }
                scratch.local.truncate(from);
            }
        }
    }

    /// False where top-level node `id` surely has no crossing in `(t_min,
    /// t_max)`: a plain plane that the ray does not cross there (the plane's
    /// own test, without the hit), or a bounded object whose box (as the BVH
    /// holds it) the ray misses. The shadow query's last blocker is tried
    /// outside the BVH, and the unbounded objects (mostly floors, which
    /// the shadow rays leaving them never cross) on every ray: in
    /// camera_blur these tests took 13% of the instructions.
    #[inline(always)]
    fn may_cross(&self, id: u32, wray: &WorldRay, t_min: f64, t_max: f64) -> bool {
        let node = &self.nodes[id as usize];
        if let NodeKind::Leaf(leaf) = &node.kind {
            if let Primitive::Plane(plane) = &leaf.prim {
                if node.clipped_by.len == 0 && node.bounded_by.len == 0 {
                    let oray = leaf.placement.ray_to_object(wray.ray);
                    return plane.crossing(&oray, t_min, t_max).is_some();
                }
            }
        }
        node.cull
            .is_none_or(|b| b.crosses(wray.ray.origin, wray.inv_dir, t_min, t_max))
    }

    /// What a shadow ray meets on top-level node `id` in `(t_min, t_max)`:
    /// an opaque visible surface, else the nearest transparent one. A CSG
    /// node's children are collected one at a time and the search ends at
    /// the first opaque crossing that survives the CSG rules: a ray through
    /// the solid part of a `difference` never needs the subtracted shapes'
    /// crossings.
    #[allow(clippy::too_many_arguments)]
    fn shadow_hit_in(
        &self,
        id: u32,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
        opaque: &impl Fn(u32) -> bool,
    ) -> ShadowHit {
        let node = &self.nodes[id as usize];
        let NodeKind::Csg { op, children } = &node.kind else {
            if let NodeKind::Leaf(leaf) = &node.kind {
                // An opaque plain leaf blocks wherever the ray crosses it:
                // the crossing's normal is never needed (an isosurface's
                // costs six function evaluations). A mesh's faces may differ.
                if node.clipped_by.len == 0
                    && node.bounded_by.len == 0
                    && !matches!(leaf.prim, Primitive::Mesh(_))
                    && opaque(leaf.material)
                {
                    if node.skipped[kind as usize] {
                        return ShadowHit::None;
                    }
                    let oray = leaf.placement.ray_to_object(wray.ray);
                    return if leaf.prim.crosses(&oray, t_min, t_max, &mut scratch.local) {
                        ShadowHit::Opaque
                    } else {
                        ShadowHit::None
                    };
                }
            }
            return match self.nearest_in(id, wray, t_min, t_max, kind, scratch) {
                Some(h) if opaque(self.hit_material(&h)) => ShadowHit::Opaque,
                Some(h) => ShadowHit::Transparent(h),
                None => ShadowHit::None,
            };
        };
        if node.skipped[kind as usize] {
            return ShadowHit::None;
        }
        if node.surface != ALL
            && !node
                .surface
                .crosses(wray.ray.origin, wray.inv_dir, t_min, t_max)
        {
            return ShadowHit::None;
        }
        if node.bounded_by.len > 0 && !self.passes_bounds(node, wray, t_min, t_max, scratch) {
            return ShadowHit::None;
        }
        let kids = &self.links[children.range()];
        if node.uniform_kids {
            // Every kept crossing is as opaque as the nearest one.
            return match self.nearest_simple(node, *op, kids, wray, t_min, t_max, kind) {
                Some(h) if opaque(self.hit_material(&h)) => ShadowHit::Opaque,
                Some(h) => ShadowHit::Transparent(h),
                None => ShadowHit::None,
            };
        }
        // As `collect` does for this node, child by child.
        let start = scratch.hits.len();
        let clips = &self.links[node.clipped_by.range()];
        let kept = |i: usize, h: &CsgHit| {
            let p = wray.ray.at(h.local.t);
            let by_op = *op == CsgOp::Union || self.csg_keeps(*op, kids, i, p);
            by_op && clips.iter().all(|&c| self.inside_node(c, p))
        };
        let mut best: Option<CsgHit> = None;
        // Whether a kept crossing blocks the ray; else the nearest so far.
        let mut blocks = |h: &CsgHit| {
            if kind.skips(&self.leaf(h.leaf).flags) {
                return false;
            }
            if opaque(self.hit_material(h)) {
                return true;
            }
            if best.is_none_or(|b| h.local.t < b.local.t) {
                best = Some(*h);
            }
            false
        };
        let mut blocked = false;
        for (i, &child) in kids.iter().enumerate() {
            let subtracted = *op == CsgOp::Difference && i > 0;
            let flip = node.inverse ^ subtracted;
            let cnode = &self.nodes[child as usize];
            match &cnode.kind {
                // A plain leaf's crossings are judged as they come, without
                // the hit list.
                NodeKind::Leaf(leaf) if cnode.clipped_by.len == 0 && cnode.bounded_by.len == 0 => {
                    let from = scratch.local.len();
                    if !plain_leaf_crossings(
                        node,
                        cnode,
                        leaf,
                        wray,
                        t_min,
                        t_max,
                        &mut scratch.local,
                    ) {
                        continue;
                    }
                    for &local in &scratch.local[from..] {
                        let h = CsgHit {
                            leaf: child,
                            flip: flip ^ cnode.inverse,
                            local,
                        };
                        if kept(i, &h) && blocks(&h) {
                            blocked = true;
                            break;
                        }
                    }
                    scratch.local.truncate(from);
                }
                _ => {
                    let from = scratch.hits.len();
                    self.collect(child, wray, t_min, t_max, flip, scratch);
                    for h in &scratch.hits[from..] {
                        if kept(i, h) && blocks(h) {
                            blocked = true;
                            break;
                        }
                    }
                    scratch.hits.truncate(from);
                }
            }
            if blocked {
                break;
            }
        }
        scratch.hits.truncate(start);
        match best {
            _ if blocked => ShadowHit::Opaque,
            Some(h) => ShadowHit::Transparent(h),
            None => ShadowHit::None,
        }
    }

    /// Whether no shadow ray from `p` to any point of the convex
    /// quadrilateral `quad` (corners in order around it) can meet a surface:
    /// a conservative test (false when unsure) that lets an area light skip
    /// its shadow rays where the whole light is in view. Every unbounded
    /// object must be a plain plane with the whole quadrilateral on one
    /// side and `p` on it or on the same side; every bounded object's box
    /// must lie outside the pyramid from `p` to `quad`. `t_min` is the
    /// shadow rays' distance below which hits do not count.
    pub fn fan_clear(&self, p: DVec3, quad: [DVec3; 4], t_min: f64) -> bool {
        let mut objects = Vec::new();
        self.fan_objects(p, quad, t_min, 0, &mut objects)
    }

    /// The top-level objects that a shadow ray from `p` to a point of the
    /// convex quadrilateral `quad` (corners in order around it) may meet,
    /// written to `objects` (cleared first): unbounded objects other than
    /// planes that the whole pyramid from `p` to `quad` lies on one side
    /// of (as [`Geometry::fan_clear`] tells them), and bounded objects whose
    /// box meets that pyramid. False, with `objects` in no useful state,
    /// when there are more than `limit` of them. `t_min` is the shadow
    /// rays' distance below which hits do not count.
    pub fn fan_objects(
        &self,
        p: DVec3,
        quad: [DVec3; 4],
        t_min: f64,
        limit: usize,
        objects: &mut Vec<u32>,
    ) -> bool {
        objects.clear();
        let kind = RayKind::Shadow;
        let reach = quad.iter().map(|c| (*c - p).length()).fold(0.0, f64::max);
        for &id in &self.unbounded {
            let node = &self.nodes[id as usize];
            if node.skipped[kind as usize] {
                continue;
            }
            if !self.plane_clear_of_fan(node, p, quad, reach, t_min) {
                if objects.len() >= limit {
                    return false;
                }
                objects.push(id);
            }
        }
        // The pyramid's faces, as outward planes (n, n·x on the face).
        let centroid = (p + quad[0] + quad[1] + quad[2] + quad[3]) / 5.0;
        let mut faces = [(DVec3::ZERO, 0.0); 5];
        let mut n_faces = 0;
        let tris = [
            (p, quad[0], quad[1]),
            (p, quad[1], quad[2]),
            (p, quad[2], quad[3]),
            (p, quad[3], quad[0]),
            (quad[0], quad[1], quad[2]),
        ];
        for (a, b, c) in tris {
            let n = (b - a).cross(c - a);
            let len = n.length();
            if !(len > 1e-12 * (1.0 + reach * reach)) {
                continue;
            }
            let n = n / len;
            let n = if n.dot(centroid - a) > 0.0 { -n } else { n };
            faces[n_faces] = (n, n.dot(a));
            n_faces += 1;
        }
        // Crossings within t_min of p do not count: the part of the
        // pyramid that matters lies in the hull of `quad` and the points
        // t_min from p along its edges (every ray of the pyramid crosses
        // the hull of those points within t_min of p). Its box clears a
        // surface that p lies on and the light is in front of.
        let mut lo = quad[0];
        let mut hi = quad[0];
        for c in quad {
            let edge = c - p;
            let len = edge.length();
            let tip = if len > t_min {
                p + edge * (t_min / len)
            } else {
                p
            };
            lo = lo.min(c).min(tip);
            hi = hi.max(c).max(tip);
        }
        let margin = 1e-9 * (1.0 + lo.abs().max(hi.abs()).max_element());
        let faces = &faces[..n_faces];
        let overlaps = |b: &Aabb| {
            if b.min.cmpgt(hi + margin).any() || b.max.cmplt(lo - margin).any() {
                return false;
            }
            // Outside a face: the box's corner least far along its normal
            // is beyond it.
            !faces.iter().any(|&(n, d)| {
                let x = DVec3::select(n.cmpge(DVec3::ZERO), b.min, b.max);
                n.dot(x) > d + margin
            })
        };
        !self.bvh.any_leaf(overlaps, |first, count| {
            (first..first + count).any(|slot| {
                let id = self.bvh_nodes[slot as usize];
                let node = &self.nodes[id as usize];
                if node.skipped[kind as usize] || !overlaps(&node.surface) {
                    return false;
                }
                if objects.len() >= limit {
                    return true;
                }
                objects.push(id);
                false
            })
        })
    }

    /// Whether unbounded node `node` is a plain plane that no segment from
    /// `p` to a point of `quad` (at most `reach` long) crosses beyond
    /// `t_min`.
    fn plane_clear_of_fan(
        &self,
        node: &Node,
        p: DVec3,
        quad: [DVec3; 4],
        reach: f64,
        t_min: f64,
    ) -> bool {
        let NodeKind::Leaf(leaf) = &node.kind else {
            return false;
        };
        let Primitive::Plane(plane) = &leaf.prim else {
            return false;
        };
        if node.clipped_by.len > 0 || node.bounded_by.len > 0 {
            return false;
        }
        let f = |x: DVec3| plane.normal.dot(leaf.placement.point_to_object(x)) - plane.distance;
        let fq = quad.map(f);
        let sign = if fq[0] > 0.0 { 1.0 } else { -1.0 };
        let scale = 1.0 + p.abs().max_element() + reach;
        let eta = 1e-9 * scale;
        let near = fq.iter().map(|v| v * sign).fold(f64::INFINITY, f64::min);
        if near <= eta {
            return false;
        }
        let fp = f(p) * sign;
        // p may sit on the plane (it is often its surface): a crossing
        // there lies within t_min of p.
        !(fp < -eta || (fp < eta && 2.0 * eta * reach / near >= 0.5 * t_min))
    }

    /// The material index of a recorded hit (per-face for meshes).
    fn hit_material(&self, h: &CsgHit) -> u32 {
        let leaf = self.leaf(h.leaf);
        match &leaf.prim {
            Primitive::Mesh(m) => m
                .face_texture(h.local.face)
                .map_or(leaf.material, |k| leaf.face_materials + k),
            _ => leaf.material,
        }
    }

    /// Whether a world point is inside any top-level object.
    pub fn inside(&self, p: DVec3) -> bool {
        self.top.iter().any(|&(id, _)| self.inside_node(id, p))
    }

    /// The number of top-level objects (plain unions count as their parts).
    pub fn object_count(&self) -> usize {
        self.top.len()
    }

    /// Whether a world point is inside top-level object `i`.
    pub fn inside_object(&self, i: usize, p: DVec3) -> bool {
        self.inside_node(self.top[i].0, p)
    }

    /// The material of the first visible leaf of top-level object `i`
    /// (CSG flags such as `hollow` reach every leaf alike).
    pub fn object_material(&self, i: usize) -> Option<u32> {
        let mut id = self.top[i].0;
        loop {
            match &self.nodes[id as usize].kind {
                NodeKind::Leaf(l) => return (l.material != u32::MAX).then_some(l.material),
                NodeKind::Csg { children, .. } => id = *self.links[children.range()].first()?,
            }
        }
    }

    /// The interior top-level object `i` was given (or inherited from a
    /// split union), as an index into `interiors()`.
    pub fn object_interior(&self, i: usize) -> Option<u32> {
        self.top[i].1
    }

    fn leaf(&self, id: u32) -> &Leaf {
        match &self.nodes[id as usize].kind {
            NodeKind::Leaf(l) => l,
            NodeKind::Csg { .. } => unreachable!("hits are recorded on leaves"),
        }
    }

    fn surface_hit(&self, ray: &Ray, h: &CsgHit) -> SurfaceHit {
        let leaf = self.leaf(h.leaf);
        let point = ray.at(h.local.t);
        let normal = world_normal(leaf, h.local.normal, ray, h.flip);
        let material = self.hit_material(h);
        let uv = match &leaf.prim {
            _ if self.uv_readers.get(material as usize) == Some(&false) => DVec2::ZERO,
            // Boxes and spheres leave uv to the hit that is kept.
            Primitive::Box(b) => {
                let local = leaf.placement.ray_to_object(ray).at(h.local.t);
                b.uv(local, h.local.normal)
            }
            Primitive::Sphere(s) => s.uv(h.local.normal),
            _ => h.local.uv,
        };
        SurfaceHit {
            t: h.local.t,
            point,
            normal,
            uv,
            material,
            leaf: h.leaf,
        }
    }

    /// The nearest visible hit on top-level node `id` in `(t_min, t_max)`.
    fn nearest_in(
        &self,
        id: u32,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
    ) -> Option<CsgHit> {
        let node = &self.nodes[id as usize];
        if node.skipped[kind as usize] {
            return None;
        }
        if let NodeKind::Leaf(leaf) = &node.kind {
            if node.clipped_by.len == 0 && node.bounded_by.len == 0 {
                // The common case needs no hit list.
                let oray = leaf.placement.ray_to_object(wray.ray);
                let local = leaf.prim.nearest(&oray, t_min, t_max, &mut scratch.local)?;
                return Some(CsgHit {
                    leaf: id,
                    flip: node.inverse,
                    local,
                });
            }
        }
        if let NodeKind::Csg { op, children } = &node.kind {
            return self.nearest_csg(node, *op, *children, wray, t_min, t_max, kind, scratch);
        }
        let start = scratch.hits.len();
        self.collect(id, wray, t_min, t_max, false, scratch);
        let best = scratch.hits[start..]
            .iter()
            .filter(|h| !kind.skips(&self.leaf(h.leaf).flags))
            .min_by(|a, b| a.local.t.total_cmp(&b.local.t))
            .copied();
        scratch.hits.truncate(start);
        best
    }

    /// The nearest visible crossing of top-level CSG node `node` that
    /// survives its rules and clipping: the hit `collect` would keep with
    /// the least `t` (the first of equal ones), found by collecting each
    /// child's crossings and judging them nearest first, so that the
    /// inside tests stop at the first one kept (a ray entering an
    /// intersection needs no tests of the crossings behind its entry).
    /// Kept out of line: inlined, it made the plain leaves' path through
    /// `nearest_in` slower.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn nearest_csg(
        &self,
        node: &Node,
        op: CsgOp,
        children: Span,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
        scratch: &mut Scratch,
    ) -> Option<CsgHit> {
        // The node's own tests, as in `collect`.
        if node.surface != ALL
            && !node
                .surface
                .crosses(wray.ray.origin, wray.inv_dir, t_min, t_max)
        {
            return None;
        }
        if node.bounded_by.len > 0 && !self.passes_bounds(node, wray, t_min, t_max, scratch) {
            return None;
        }
        let kids = &self.links[children.range()];
        if node.simple_kids {
            return self.nearest_simple(node, op, kids, wray, t_min, t_max, kind);
        }
        let start = scratch.hits.len();
        let local_start = scratch.local.len();
        let order_start = scratch.order.len();
        for (i, &child) in kids.iter().enumerate() {
            let subtracted = op == CsgOp::Difference && i > 0;
            let cnode = &self.nodes[child as usize];
            match &cnode.kind {
                // A plain leaf's crossings stay in `scratch.local` (tagged
                // `LOCAL_CROSSING` in `order`): `collect`'s box test and
                // intersection without its hit list; only the kept one
                // becomes a `CsgHit`.
                NodeKind::Leaf(leaf) if cnode.clipped_by.len == 0 && cnode.bounded_by.len == 0 => {
                    let from = scratch.local.len();
                    if !plain_leaf_crossings(
                        node,
                        cnode,
                        leaf,
                        wray,
                        t_min,
                        t_max,
                        &mut scratch.local,
                    ) {
                        continue;
                    }
                    for (k, l) in scratch.local.iter().enumerate().skip(from) {
                        scratch
                            .order
                            .push((l.t, k as u32 | LOCAL_CROSSING, i as u32));
                    }
                }
                _ => {
                    let from = scratch.hits.len();
                    self.collect(
                        child,
                        wray,
                        t_min,
                        t_max,
                        node.inverse ^ subtracted,
                        scratch,
                    );
                    for (k, h) in scratch.hits.iter().enumerate().skip(from) {
                        scratch.order.push((h.local.t, k as u32, i as u32));
                    }
                }
            }
        }
        // Insertion sort, stable: equal crossings stay in collection order.
        let order = &mut scratch.order[order_start..];
        for j in 1..order.len() {
            let mut k = j;
            while k > 0 && order[k - 1].0.total_cmp(&order[k].0).is_gt() {
                order.swap(k - 1, k);
                k -= 1;
            }
        }
        let clips = &self.links[node.clipped_by.range()];
        let (hits, local) = (&scratch.hits, &scratch.local);
        let hit_of = |k: u32, i: usize| {
            if k & LOCAL_CROSSING != 0 {
                let child = kids[i];
                let subtracted = op == CsgOp::Difference && i > 0;
                CsgHit {
                    leaf: child,
                    flip: node.inverse ^ subtracted ^ self.nodes[child as usize].inverse,
                    local: local[(k & !LOCAL_CROSSING) as usize],
                }
            } else {
                hits[k as usize]
            }
        };
        let mut best = None;
        for (n, &(t, k, i)) in order.iter().enumerate() {
            let i = i as usize;
            let h = hit_of(k, i);
            if kind.skips(&self.leaf(h.leaf).flags) {
                continue;
            }
            let p = wray.ray.at(t);
            // The child of the next crossing first: where the ray has not
            // yet entered it, it is the one that rejects this crossing.
            let kept = op == CsgOp::Union || {
                let next = order.get(n + 1).map_or(i, |x| x.2 as usize);
                (next == i || self.keeps_by(op, next, kids[next], p))
                    && kids
                        .iter()
                        .enumerate()
                        .all(|(j, &c)| j == i || j == next || self.keeps_by(op, j, c, p))
            };
            if kept && clips.iter().all(|&c| self.inside_node(c, p)) {
                best = Some(h);
                break;
            }
        }
        scratch.order.truncate(order_start);
        scratch.hits.truncate(start);
        scratch.local.truncate(local_start);
        best
    }

    /// [`Geometry::nearest_csg`] for a node of simple leaves
    /// (`Node::simple_kids`), after the node's own tests: the same
    /// crossings (the primitive's own arithmetic, kept where the ray meets
    /// the child's box), sorted alike, judged nearest first by the same inside
    /// tests, so the same hit, bit for bit; but in fixed arrays, and each
    /// candidate is tested first against the child of the crossing after
    /// it, which is the one that rejects it when the ray has not yet
    /// entered that child (an intersection's entries come in a row).
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn nearest_simple(
        &self,
        node: &Node,
        op: CsgOp,
        kids: &[u32],
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        kind: RayKind,
    ) -> Option<CsgHit> {
        let ray = wray.ray;
        let mut ts = [0.0; 2 * MAX_SIMPLE_KIDS];
        let mut xs = [SimpleCrossing::default(); 2 * MAX_SIMPLE_KIDS];
        let mut n = 0;
        for (i, &child) in kids.iter().enumerate() {
            let cnode = &self.nodes[child as usize];
            let NodeKind::Leaf(leaf) = &cnode.kind else {
                unreachable!("simple children are leaves");
            };
            let from = n;
            let oray = leaf.placement.ray_to_object(ray);
            match &leaf.prim {
                Primitive::Plane(plane) => {
                    if let Some(t) = plane.crossing(&oray, t_min, t_max) {
                        ts[n] = t;
                        xs[n] = SimpleCrossing::new(i, 0, false);
                        n += 1;
                    }
                }
                Primitive::Box(b) => {
                    // (Not `flatten`ed: its iterator state went through
                    // memory.)
                    if let Some(slabs) = b.slabs(&oray) {
                        for (t, axis, sign) in slabs {
                            if t > t_min && t < t_max {
                                ts[n] = t;
                                xs[n] = SimpleCrossing::new(i, axis, sign > 0.0);
                                n += 1;
                            }
                        }
                    }
                }
                _ => unreachable!("simple children are planes and boxes"),
            }
            // `collect`'s box test, which drops the child's crossings where
            // the ray misses its surface box: only needed where it has
            // crossings (a box equal to the node's was passed by the
            // caller).
            if n > from
                && cnode.surface != ALL
                && cnode.surface != node.surface
                && !cnode
                    .surface
                    .crosses(ray.origin, wray.inv_dir, t_min, t_max)
            {
                n = from;
            }
        }
        // Insertion sort, stable, as in `nearest_csg`.
        let (ts, xs) = (&mut ts[..n], &mut xs[..n]);
        for j in 1..n {
            let mut k = j;
            while k > 0 && ts[k - 1].total_cmp(&ts[k]).is_gt() {
                ts.swap(k - 1, k);
                xs.swap(k - 1, k);
                k -= 1;
            }
        }
        let clips = &self.links[node.clipped_by.range()];
        for (k, (&t, &x)) in ts.iter().zip(xs.iter()).enumerate() {
            let i = x.kid();
            let cnode = &self.nodes[kids[i] as usize];
            let NodeKind::Leaf(leaf) = &cnode.kind else {
                unreachable!("simple children are leaves");
            };
            if kind.skips(&leaf.flags) {
                continue;
            }
            let p = ray.at(t);
            let next = xs.get(k + 1).map_or(i, |y| y.kid());
            let kept = op == CsgOp::Union
                || ((next == i || self.simple_keeps(op, kids, next, p))
                    && (0..kids.len())
                        .all(|j| j == i || j == next || self.simple_keeps(op, kids, j, p)));
            if !kept || !clips.iter().all(|&c| self.inside_node(c, p)) {
                continue;
            }
            let oray = leaf.placement.ray_to_object(ray);
            let local = match &leaf.prim {
                Primitive::Plane(plane) => plane.hit_at(&oray, t),
                Primitive::Box(b) => {
                    let sign = if x.far() { 1.0 } else { -1.0 };
                    b.hit(&oray, t, x.axis(), sign)
                }
                _ => unreachable!("simple children are planes and boxes"),
            };
            let subtracted = op == CsgOp::Difference && i > 0;
            return Some(CsgHit {
                leaf: kids[i],
                flip: node.inverse ^ subtracted ^ cnode.inverse,
                local,
            });
        }
        None
    }

    /// `csg_keeps` for a child of a `simple_kids` node: whether child `j`
    /// holds `p` as the operation wants. Inlined into `nearest_simple`
    /// (as a closure it was a call, 1.2M times in interior_dispersion).
    #[inline(always)]
    fn simple_keeps(&self, op: CsgOp, kids: &[u32], j: usize, p: DVec3) -> bool {
        let other = &self.nodes[kids[j] as usize];
        let inside = other.solid.contains(p)
            && match &other.kind {
                NodeKind::Leaf(l) => {
                    let q = l.placement.point_to_object(p);
                    let shape_inside = match &l.prim {
                        Primitive::Plane(plane) => plane.inside(q),
                        Primitive::Box(b) => b.inside(q),
                        _ => unreachable!("simple children are planes and boxes"),
                    };
                    shape_inside != other.inverse
                }
                NodeKind::Csg { .. } => unreachable!("simple children are leaves"),
            };
        match op {
            CsgOp::Union => true,
            CsgOp::Merge => !inside,
            CsgOp::Intersection => inside,
            CsgOp::Difference => inside == (j == 0),
        }
    }

    /// Appends to `scratch.hits` every crossing of node `id`'s surface in
    /// `(t_min, t_max)` that survives its CSG rules and clipping.
    fn collect(
        &self,
        id: u32,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        flip: bool,
        scratch: &mut Scratch,
    ) {
        let node = &self.nodes[id as usize];
        let mut span = (t_min, t_max);
        if node.surface != ALL {
            match node
                .surface
                .hit(wray.ray.origin, wray.inv_dir, t_min, t_max)
            {
                Some(s) => span = s,
                None => return,
            }
        }
        if node.bounded_by.len > 0 && !self.passes_bounds(node, wray, t_min, t_max, scratch) {
            return;
        }
        let flip = flip ^ node.inverse;
        let start = scratch.hits.len();
        match &node.kind {
            NodeKind::Leaf(leaf) => {
                let oray = leaf.placement.ray_to_object(wray.ray);
                let from = scratch.local.len();
                // A clipped polynomial reports only points inside its clips,
                // so its roots are needed only over the ray's span in their
                // box (padded for rounding): the solver isolates fewer roots
                // in a shorter interval. Not with other bounded_by objects,
                // whose box need not hold the surface (shapes.inc's
                // Pyramid2).
                let (lo, hi) = if node.span_solve {
                    let pad = |t: f64| 1e-9 * (1.0 + t.abs());
                    (
                        (span.0 - pad(span.0)).max(t_min),
                        (span.1 + pad(span.1)).min(t_max),
                    )
                } else {
                    (t_min, t_max)
                };
                leaf.prim.intersect(&oray, lo, hi, &mut scratch.local);
                scratch
                    .hits
                    .extend(scratch.local.drain(from..).map(|local| CsgHit {
                        leaf: id,
                        flip,
                        local,
                    }));
            }
            NodeKind::Csg { op, children } => {
                let kids = &self.links[children.range()];
                for (i, &child) in kids.iter().enumerate() {
                    let from = scratch.hits.len();
                    let subtracted = *op == CsgOp::Difference && i > 0;
                    self.collect(child, wray, t_min, t_max, flip ^ subtracted, scratch);
                    if *op == CsgOp::Union {
                        continue;
                    }
                    let keep = |h: &CsgHit| self.csg_keeps(*op, kids, i, wray.ray.at(h.local.t));
                    retain_from(&mut scratch.hits, from, keep);
                }
            }
        }
        if node.clipped_by.len > 0 {
            let clips = &self.links[node.clipped_by.range()];
            retain_from(&mut scratch.hits, start, |h| {
                let p = wray.ray.at(h.local.t);
                clips.iter().all(|&c| self.inside_node(c, p))
            });
        }
    }

    /// `bounded_by`: the ray must meet one of the bounding shapes, or start
    /// inside one.
    fn passes_bounds(
        &self,
        node: &Node,
        wray: &WorldRay,
        t_min: f64,
        t_max: f64,
        scratch: &mut Scratch,
    ) -> bool {
        let start_point = wray.ray.at(t_min);
        self.links[node.bounded_by.range()].iter().any(|&b| {
            if self.inside_node(b, start_point) {
                return true;
            }
            let from = scratch.hits.len();
            self.collect(b, wray, t_min, t_max, false, scratch);
            let hit = scratch.hits.len() > from;
            scratch.hits.truncate(from);
            hit
        })
    }

    /// Whether a crossing of child `i` at `p` is a surface of a merge,
    /// intersection or difference over `kids`: outside every other child
    /// (merge), inside all of them (intersection), or inside the first and
    /// outside the subtracted ones (difference).
    fn csg_keeps(&self, op: CsgOp, kids: &[u32], i: usize, p: DVec3) -> bool {
        kids.iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .all(|(j, &other)| self.keeps_by(op, j, other, p))
    }

    /// Whether child `j` (node `other`) holds `p` as `op` wants of a
    /// crossing of another child (see `csg_keeps`).
    #[inline(always)]
    fn keeps_by(&self, op: CsgOp, j: usize, other: u32, p: DVec3) -> bool {
        let inside = self.inside_node(other, p);
        match op {
            CsgOp::Merge => !inside,
            CsgOp::Intersection => inside,
            _ => inside == (j == 0),
        }
    }

    fn inside_node(&self, id: u32, p: DVec3) -> bool {
        let node = &self.nodes[id as usize];
        // The solid box holds the node's inside after `inverse` and
        // clipping.
        if !node.solid.contains(p) {
            return false;
        }
        let shape_inside = match &node.kind {
            NodeKind::Leaf(leaf) => {
                let q = leaf.placement.point_to_object(p);
                match &leaf.prim {
                    // Polynomials (CSG's quadrics) without the dispatch's
                    // call.
                    Primitive::Poly(s) => s.inside(q),
                    prim => prim.inside(q),
                }
            }
            NodeKind::Csg { op, children } => {
                let mut kids = self.links[children.range()]
                    .iter()
                    .map(|&c| self.inside_node(c, p));
                match op {
                    CsgOp::Union | CsgOp::Merge => kids.any(|x| x),
                    CsgOp::Intersection => kids.all(|x| x),
                    CsgOp::Difference => kids.next().unwrap_or(false) && !kids.any(|x| x),
                }
            }
        };
        (shape_inside != node.inverse)
            && self.links[node.clipped_by.range()]
                .iter()
                .all(|&c| self.inside_node(c, p))
    }

    fn add_top(&mut self, o: &scene::Object, inh: Inherited) {
        if let scene::Shape::Union(children) = &o.shape {
            if !o.flags.inverse && o.clipped_by.is_empty() && o.bounded_by.is_empty() {
                let inh = self.inherit(o, inh);
                for c in children {
                    self.add_top(c, inh);
                }
                return;
            }
        }
        let inherited = self.inherit(o, inh);
        let id = self.build_node(o, Some(inherited), false);
        self.top.push((id, inherited.interior));
        // The object's nodes are the ones built since the last one's.
        self.isolated.resize(self.nodes.len(), id);
    }

    fn push_interior(&mut self, i: scene::Interior) -> u32 {
        self.interiors.push(i);
        self.interiors.len() as u32 - 1
    }

    fn push_texture(&mut self, t: scene::Texture) -> u32 {
        self.textures.push(t);
        self.textures.len() as u32 - 1
    }

    /// What children of `o` inherit from it.
    fn inherit(&mut self, o: &scene::Object, inh: Inherited) -> Inherited {
        let f = &o.flags;
        let light_group = match &o.light_group {
            Some(g) => {
                self.light_groups.push((**g).clone());
                Some(self.light_groups.len() as u32 - 1)
            }
            None => inh.light_group,
        };
        Inherited {
            light_group,
            texture: o
                .texture
                .clone()
                .map(|t| self.push_texture(t))
                .or(inh.texture),
            interior_texture: o
                .interior_texture
                .clone()
                .map(|t| self.push_texture(t))
                .or(inh.interior_texture),
            interior: o
                .interior
                .as_deref()
                .map(|i| self.push_interior(i.clone()))
                .or(inh.interior),
            flags: ObjectFlags {
                no_shadow: f.no_shadow || inh.flags.no_shadow,
                no_image: f.no_image || inh.flags.no_image,
                no_reflection: f.no_reflection || inh.flags.no_reflection,
                no_radiosity: f.no_radiosity || inh.flags.no_radiosity,
                double_illuminate: f.double_illuminate || inh.flags.double_illuminate,
                // A CSG's `hollow` is set on each of its children.
                hollow: inh.flags.hollow.or(f.hollow),
                inverse: f.inverse,
                sturm: f.sturm,
            },
        }
    }

    /// Adds `o` and everything below it; `visible` carries what a visible
    /// object inherits from its parent, `None` for clipping and bounding
    /// shapes.
    fn add_node(&mut self, o: &scene::Object, visible: Option<Inherited>, inverted: bool) -> u32 {
        let inherited = visible.map(|inh| self.inherit(o, inh));
        self.build_node(o, inherited, inverted)
    }

    /// Adds `o`, whose own texture, interior and flags are already folded
    /// into `inherited`. `inverted`: an ancestor is `inverse` or `o` lies in
    /// a subtracted part of a `difference`.
    ///
    /// Once inverted, a union is the intersection of its inverted children
    /// (De Morgan), so it loses the surfaces that lie inside its other
    /// children, as a merge does; inverting it again does not bring them
    /// back. Measured with POV-Ray 3.7: `difference { box, union { two
    /// overlapping spheres } }` shows no wall between the spheres' holes, nor
    /// does `union { ... } inverse` clipped by a box, nor the inverse of a
    /// `difference` that subtracts such a union.
    fn build_node(
        &mut self,
        o: &scene::Object,
        inherited: Option<Inherited>,
        inverted: bool,
    ) -> u32 {
        let clipped_by = self.add_list(&o.clipped_by);
        let bounded_by = self.add_list(&o.bounded_by);
        let inverse = o.flags.inverse;
        let prim = Primitive::from_scene(&o.shape).or_else(|| {
            crate::shape::Polyhedron::of_intersection(o).map(|p| Primitive::Polyhedron(Box::new(p)))
        });
        if let (Some(Primitive::Empty), scene::Shape::HeightField(hf)) = (&prim, &o.shape) {
            self.load_errors
                .extend(crate::shape::height_field::HeightField::load_error(hf));
        }
        let (kind, surface, solid, forms, skipped) = match prim {
            Some(prim) => self.leaf_node(o, prim, inherited, clipped_by.len > 0),
            None => {
                let inverted = inverted || inverse;
                let op = match &o.shape {
                    scene::Shape::Union(_) if inverted => CsgOp::Merge,
                    scene::Shape::Union(_) => CsgOp::Union,
                    scene::Shape::Merge(_) => CsgOp::Merge,
                    scene::Shape::Intersection(_) => CsgOp::Intersection,
                    _ => CsgOp::Difference,
                };
                let ids: Vec<u32> = o
                    .children()
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let subtracted = op == CsgOp::Difference && i > 0;
                        self.add_node(c, inherited, inverted || subtracted)
                    })
                    .collect();
                let kids: Vec<&Node> = ids.iter().map(|&c| &self.nodes[c as usize]).collect();
                let (surface, solid) = csg_bounds(op, &kids);
                let mut skipped = [true; 4];
                for k in &kids {
                    for (s, ks) in skipped.iter_mut().zip(k.skipped) {
                        *s &= ks;
                    }
                }
                let start = self.links.len() as u32;
                self.links.extend(&ids);
                let solid = if inverse { ALL } else { solid };
                (
                    NodeKind::Csg {
                        op,
                        children: Span {
                            start,
                            len: ids.len() as u32,
                        },
                    },
                    surface,
                    solid,
                    None,
                    skipped,
                )
            }
        };
        let mut surface = surface;
        let mut solid = solid;
        let mut clip_forms = Vec::new();
        // A height field is solid below its surface at any depth, but
        // POV-Ray bounds what it clips by its box alone: a ray that misses
        // the box misses the object (a cylinder clipped by one ends at the
        // box's floor, objects/csg/hfclip.pov: "clipped on both the top and
        // the bottom"), and one that crosses it meets the object anywhere
        // on its way (measured: in perspective the front wall of a clipped
        // cylinder shows below the floor of the box, down to where the
        // rays to it enter the box's front face). So the box takes the
        // place of the object's own.
        let mut height_field_box = None;
        let mut clips_solid = ALL;
        for &c in &self.links[clipped_by.range()] {
            let clip = &self.nodes[c as usize];
            clips_solid = meet(clips_solid, clip.solid);
            solid = meet(solid, clip.solid);
            if let NodeKind::Leaf(l) = &clip.kind {
                if matches!(l.prim, Primitive::HeightField(_)) && !clip.inverse {
                    height_field_box = Some(meet(height_field_box.unwrap_or(ALL), clip.surface));
                }
            }
            clip_forms.extend(clip.forms.map(|f| f.inside));
        }
        if clipped_by.len > 0 {
            surface = meet(height_field_box.unwrap_or(surface), clips_solid);
        }
        surface = bounds::refine(surface, &clip_forms);
        solid = bounds::refine(solid, &clip_forms);
        // POV-Ray puts a bounded object into its bounding slabs by the
        // bound's box.
        for &b in &self.links[bounded_by.range()] {
            let n = &self.nodes[b as usize];
            surface = meet(surface, n.surface.union(n.solid));
        }
        let span_solve = matches!(&kind, NodeKind::Leaf(l) if matches!(l.prim, Primitive::Poly(_)))
            && !o.clipped_by.is_empty()
            && (o.bounded_by.is_empty() || o.bounded_by == o.clipped_by);
        let (simple_kids, uniform_kids) = match &kind {
            NodeKind::Csg { children, .. } => {
                let kids = &self.links[children.range()];
                let simple = kids.len() <= MAX_SIMPLE_KIDS
                    && kids
                        .iter()
                        .all(|&k| self.nodes[k as usize].is_simple_leaf());
                let material = |k: u32| match &self.nodes[k as usize].kind {
                    NodeKind::Leaf(l) if l.material != u32::MAX => {
                        Some(self.materials[l.material as usize])
                    }
                    _ => None,
                };
                let first = kids.first().and_then(|&k| material(k));
                let uniform =
                    simple && first.is_some() && kids.iter().all(|&k| material(k) == first);
                (simple, uniform)
            }
            NodeKind::Leaf(_) => (false, false),
        };
        // A CSG node's shadow test starts with its surface box anyway.
        let cull = (matches!(kind, NodeKind::Leaf(_))
            && bounds::is_finite(&surface)
            && !surface.is_empty())
        .then(|| surface.padded(1e-9));
        self.nodes.push(Node {
            kind,
            inverse,
            clipped_by,
            bounded_by,
            surface,
            solid,
            forms,
            skipped,
            span_solve,
            cull,
            simple_kids,
            uniform_kids,
        });
        self.nodes.len() as u32 - 1
    }

    fn add_list(&mut self, objects: &[scene::Object]) -> Span {
        let ids: Vec<u32> = objects
            .iter()
            .map(|c| self.add_node(c, None, false))
            .collect();
        let start = self.links.len() as u32;
        self.links.extend(ids);
        Span {
            start,
            len: objects.len() as u32,
        }
    }

    fn leaf_node(
        &mut self,
        o: &scene::Object,
        prim: Primitive,
        inherited: Option<Inherited>,
        clipped: bool,
    ) -> (NodeKind, Aabb, Aabb, Option<Forms>, [bool; 4]) {
        let world = &o.transform.world_from_local;
        let placement = Placement::new(world);
        let inverse = o.flags.inverse;
        let form = prim
            .quadric()
            .and_then(|(a, b, c)| Separable::from_quadric(&a, b, c, &placement.object_from_world));
        let forms = form.map(|q| Forms {
            surface: q,
            inside: if inverse { q.negated() } else { q },
            outside: (!clipped).then_some(if inverse { q } else { q.negated() }),
        });
        let local = prim.bounds().unwrap_or(ALL);
        let mut surface = bounds::pad(bounds::transform(&local, world));
        let solid = match &prim {
            _ if inverse => ALL,
            // A height field is solid below its surface at any depth.
            Primitive::Plane(_) | Primitive::Disc(_) | Primitive::HeightField(_) => ALL,
            Primitive::Triangle(_)
            | Primitive::SmoothTriangle(_)
            | Primitive::Polygon(_)
            | Primitive::Empty => Aabb::EMPTY,
            Primitive::Mesh(m) if !m.has_inside() => Aabb::EMPTY,
            _ => surface,
        };
        let mut solid = solid;
        if let Some(f) = forms {
            surface = bounds::refine(surface, &[f.surface, f.surface.negated()]);
            solid = bounds::refine(solid, &[f.inside]);
        }
        let (material, face_materials, flags) = match inherited {
            Some(inh) => {
                let blob = match &o.shape {
                    scene::Shape::Blob(b) if b.textures.iter().any(Option::is_some) => {
                        let t =
                            crate::blob_texture::BlobTexturing::new(b, |t| self.push_texture(t));
                        self.blob_texturings.push(t);
                        Some(self.blob_texturings.len() as u32 - 1)
                    }
                    _ => None,
                };
                let base = LeafMaterial {
                    texture: inh.texture,
                    interior_texture: inh.interior_texture,
                    interior: inh.interior,
                    light_group: inh.light_group,
                    blob,
                    flags: inh.flags,
                };
                self.materials.push(base);
                let material = self.materials.len() as u32 - 1;
                let face_materials = self.materials.len() as u32;
                if let scene::Shape::Mesh(m) = &o.shape {
                    for t in &m.textures {
                        let texture = Some(self.push_texture(t.clone()));
                        self.materials.push(LeafMaterial { texture, ..base });
                    }
                }
                (material, face_materials, inh.flags)
            }
            None => (u32::MAX, u32::MAX, o.flags),
        };
        let skipped = match inherited {
            Some(_) => [
                RayKind::Camera,
                RayKind::Secondary,
                RayKind::Shadow,
                RayKind::Radiosity,
            ]
            .map(|k| k.skips(&flags)),
            None => [true; 4],
        };
        let flat_normal = match &prim {
            Primitive::Plane(plane) => {
                Some((plane.normal, placement.normal_to_world(plane.normal)))
            }
            _ => None,
        };
        let leaf = Leaf {
            prim,
            placement,
            material,
            face_materials,
            flags,
            flat_normal,
        };
        (
            NodeKind::Leaf(Box::new(leaf)),
            surface,
            solid,
            forms,
            skipped,
        )
    }
}

/// Children beyond this many narrow an intersection's or difference's
/// boxes by their own boxes only, not by their quadric forms (the rule
/// costs the square of the count).
const MAX_FORM_CHILDREN: usize = 16;

/// `prim.intersect`, with polynomials (CSG's quadrics) called without
/// the dispatch's call.
#[inline(always)]
fn intersect_leaf(prim: &Primitive, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
    match prim {
        Primitive::Poly(s) => s.intersect(ray, t_min, t_max, out),
        prim => prim.intersect(ray, t_min, t_max, out),
    }
}

/// Appends the crossings of `cnode`, a plain leaf child (no clips, no
/// bounds) of CSG node `parent`, to `out`, as `collect` finds them without
/// its hit list; `false`, adding none, where the ray misses the child's
/// box (a box equal to the parent's the caller has passed already).
#[inline(always)]
fn plain_leaf_crossings(
    parent: &Node,
    cnode: &Node,
    leaf: &Leaf,
    wray: &WorldRay,
    t_min: f64,
    t_max: f64,
    out: &mut Vec<LocalHit>,
) -> bool {
    if cnode.surface != ALL
        && cnode.surface != parent.surface
        && !cnode
            .surface
            .crosses(wray.ray.origin, wray.inv_dir, t_min, t_max)
    {
        return false;
    }
    let oray = leaf.placement.ray_to_object(wray.ray);
    intersect_leaf(&leaf.prim, &oray, t_min, t_max, out);
    true
}

/// A hit's unit world normal from its object-space one, turned over on
/// `inverse` objects.
#[inline(always)]
fn world_normal(leaf: &Leaf, local: DVec3, ray: &Ray, flip: bool) -> DVec3 {
    let mut normal = match leaf.flat_normal {
        Some((flat, world)) if flat == local => world,
        _ => leaf.placement.normal_to_world(local),
    };
    if normal == DVec3::ZERO {
        // A degenerate spot (a cone's apex): face the ray.
        normal = -ray.dir;
    }
    if flip {
        -normal
    } else {
        normal
    }
}

/// The surface and solid boxes of a CSG node from its children's.
fn csg_bounds(op: CsgOp, kids: &[&Node]) -> (Aabb, Aabb) {
    match op {
        CsgOp::Union | CsgOp::Merge => (
            kids.iter().fold(Aabb::EMPTY, |a, k| a.union(k.surface)),
            kids.iter().fold(Aabb::EMPTY, |a, k| a.union(k.solid)),
        ),
        CsgOp::Intersection | CsgOp::Difference => {
            // A difference is the intersection with the later children
            // complemented; a complement's box is all of space, but a
            // quadric's complement is a quadric.
            let complemented = |j: usize| op == CsgOp::Difference && j > 0;
            let solid_of = |j: usize| {
                if complemented(j) {
                    ALL
                } else {
                    kids[j].solid
                }
            };
            let form_of = |j: usize| {
                let f = kids[j].forms?;
                if complemented(j) {
                    f.outside
                } else {
                    Some(f.inside)
                }
            };
            let use_forms = kids.len() <= MAX_FORM_CHILDREN;
            let mut forms = Vec::new();
            // Child i's surviving surface lies inside every other child.
            let surface = (0..kids.len())
                .map(|i| {
                    let b = (0..kids.len())
                        .filter(|&j| j != i)
                        .fold(kids[i].surface, |s, j| meet(s, solid_of(j)));
                    if !use_forms {
                        return b;
                    }
                    forms.clear();
                    if let Some(f) = kids[i].forms {
                        forms.extend([f.surface, f.surface.negated()]);
                    }
                    forms.extend((0..kids.len()).filter(|&j| j != i).filter_map(form_of));
                    bounds::refine(b, &forms)
                })
                .fold(Aabb::EMPTY, |a, b| a.union(b));
            let solid = (0..kids.len()).fold(ALL, |s, j| meet(s, solid_of(j)));
            let solid = if use_forms {
                let all: Vec<Separable> = (0..kids.len()).filter_map(form_of).collect();
                bounds::refine(solid, &all)
            } else {
                solid
            };
            (surface, solid)
        }
    }
}

/// The common part of two boxes, `Aabb::EMPTY` when they do not overlap
/// (so that a union of such results stays empty).
fn meet(a: Aabb, b: Aabb) -> Aabb {
    let m = a.intersection(b);
    if m.is_empty() {
        Aabb::EMPTY
    } else {
        m
    }
}

/// Keeps the elements of `v[from..]` for which `keep` holds, in order.
fn retain_from<T: Copy>(v: &mut Vec<T>, from: usize, mut keep: impl FnMut(&T) -> bool) {
    let mut w = from;
    for r in from..v.len() {
        if keep(&v[r]) {
            v[w] = v[r];
            w += 1;
        }
    }
    v.truncate(w);
}

/// A box's or a sphere's two crossings of the object-space ray `oray`,
/// near then far, whatever the interval (its slabs, its roots); `Some(None)`
/// where the line misses it, `None` for any other shape.
#[inline(always)]
fn convex_pair(prim: &Primitive, oray: &Ray) -> Option<Option<(f64, f64)>> {
    match prim {
        Primitive::Box(b) => Some(b.slabs(oray).map(|[(t0, _, _), (t1, _, _)]| (t0, t1))),
        Primitive::Sphere(s) => Some(s.roots(oray)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Lcg;
    use glam::DAffine3;
    use scene::{Object, Shape, Span as SrcSpan};

    fn obj(shape: Shape) -> Object {
        Object::new(shape, SrcSpan::default())
    }

    fn sphere(c: DVec3, r: f64) -> Object {
        obj(Shape::Sphere {
            center: c,
            radius: r,
        })
    }

    fn cube(a: f64) -> Object {
        obj(Shape::Box {
            corner1: DVec3::splat(-a),
            corner2: DVec3::splat(a),
        })
    }

    fn hit(g: &Geometry, o: DVec3, d: DVec3) -> Option<SurfaceHit> {
        g.intersect(
            &Ray::new(o, d.normalize()),
            EPSILON,
            f64::INFINITY,
            RayKind::Camera,
            &mut Scratch::default(),
        )
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-9
    }

    #[test]
    fn transformed_sphere_reports_world_distance_and_unit_normal() {
        let mut s = sphere(DVec3::ZERO, 1.0);
        s.transform(
            &(DAffine3::from_translation(DVec3::new(0.0, 0.0, 10.0))
                * DAffine3::from_scale(DVec3::splat(2.0))),
        );
        let g = Geometry::build(&[s]);
        let h = hit(&g, DVec3::ZERO, DVec3::Z).unwrap();
        assert!((h.t - 8.0).abs() < 1e-12);
        assert!(close(h.normal, -DVec3::Z));
        assert!(close(g.object_point(&h), -DVec3::Z));
        // Anisotropic scale: the normal is the inverse transpose, normalised.
        let mut e = sphere(DVec3::ZERO, 1.0);
        e.transform(&DAffine3::from_scale(DVec3::new(4.0, 1.0, 1.0)));
        let g = Geometry::build(&[e]);
        let h = hit(&g, DVec3::new(-10.0, 0.5, 0.0), DVec3::X).unwrap();
        assert!((h.normal.length() - 1.0).abs() < 1e-12);
        let p = g.object_point(&h);
        let tangent = DAffine3::from_scale(DVec3::new(4.0, 1.0, 1.0))
            .transform_vector3(DVec3::new(p.y, -p.x, 0.0));
        assert!(h.normal.dot(tangent).abs() < 1e-9);
    }

    #[test]
    fn difference_of_box_and_sphere() {
        let d = obj(Shape::Difference(vec![cube(1.0), sphere(DVec3::ZERO, 0.9)]));
        let g = Geometry::build(&[d]);
        let h = hit(&g, DVec3::new(0.0, 0.0, -5.0), DVec3::Z).unwrap();
        assert!((h.t - 4.0).abs() < 1e-12 && close(h.normal, -DVec3::Z));
        // From inside the solid, the hole's wall faces into the hole.
        let h = hit(&g, DVec3::new(0.0, 0.0, -0.95), DVec3::Z).unwrap();
        assert!((h.t - 0.05).abs() < 1e-12);
        assert!(close(h.normal, DVec3::Z), "{:?}", h.normal);
        // Inside the hole, the far wall faces back at the ray.
        let h = hit(&g, DVec3::ZERO, DVec3::Z).unwrap();
        assert!((h.t - 0.9).abs() < 1e-12 && close(h.normal, -DVec3::Z));
        assert!(g.inside(DVec3::new(0.0, 0.0, -0.95)));
        assert!(!g.inside(DVec3::ZERO));
        assert!(!g.inside(DVec3::new(2.0, 0.0, 0.0)));
        // A sphere larger than the box's half-width removes the face centres.
        let d = obj(Shape::Difference(vec![cube(1.0), sphere(DVec3::ZERO, 1.2)]));
        let g = Geometry::build(&[d]);
        assert!(hit(&g, DVec3::new(0.3, 0.3, -5.0), DVec3::Z).is_none());
        let h = hit(&g, DVec3::new(0.9, 0.9, -5.0), DVec3::Z).unwrap();
        assert!((h.t - 4.0).abs() < 1e-12);
    }

    #[test]
    fn intersection_keeps_surfaces_inside_all_others() {
        let box_ = obj(Shape::Box {
            corner1: DVec3::ZERO,
            corner2: DVec3::splat(2.0),
        });
        let i = obj(Shape::Intersection(vec![sphere(DVec3::ZERO, 1.0), box_]));
        let g = Geometry::build(&[i]);
        let h = hit(&g, DVec3::new(0.5, 0.5, -5.0), DVec3::Z).unwrap();
        assert!((h.t - 5.0).abs() < 1e-12 && close(h.normal, -DVec3::Z));
        // Outside the octant: nothing.
        assert!(hit(&g, DVec3::new(-0.5, 0.5, -5.0), DVec3::Z).is_none());
        // The bounds are the octant of the sphere.
        let b = g.bounds();
        assert!(
            b.min.cmpge(DVec3::splat(-1e-6)).all() && b.max.cmple(DVec3::splat(1.0 + 1e-6)).all()
        );
    }

    #[test]
    fn merge_removes_interior_surfaces() {
        let parts = || {
            vec![
                sphere(DVec3::new(-0.5, 0.0, 0.0), 1.0),
                sphere(DVec3::new(0.5, 0.0, 0.0), 1.0),
            ]
        };
        let u = Geometry::build(&[obj(Shape::Union(parts()))]);
        let m = Geometry::build(&[obj(Shape::Merge(parts()))]);
        assert!((hit(&u, DVec3::ZERO, DVec3::X).unwrap().t - 0.5).abs() < 1e-12);
        assert!((hit(&m, DVec3::ZERO, DVec3::X).unwrap().t - 1.5).abs() < 1e-12);
        assert!((hit(&m, DVec3::new(-5.0, 0.0, 0.0), DVec3::X).unwrap().t - 3.5).abs() < 1e-12);
        // The plain union was split into two top-level objects.
        assert_eq!(u.object_count(), 2);
        assert_eq!(m.object_count(), 1);
    }

    #[test]
    fn inverse_flips_inside_and_normal() {
        let mut s = sphere(DVec3::ZERO, 1.0);
        s.flags.inverse = true;
        let g = Geometry::build(&[s]);
        assert!(g.inside(DVec3::splat(5.0)) && !g.inside(DVec3::ZERO));
        let h = hit(&g, DVec3::new(0.0, 0.0, -5.0), DVec3::Z).unwrap();
        assert!((h.t - 4.0).abs() < 1e-12 && close(h.normal, DVec3::Z));
        // An inverted sphere is unbounded space: intersecting it with a box
        // is the box with a spherical hole.
        let mut hole = sphere(DVec3::ZERO, 0.5);
        hole.flags.inverse = true;
        let g = Geometry::build(&[obj(Shape::Intersection(vec![cube(1.0), hole]))]);
        let h = hit(&g, DVec3::ZERO, DVec3::Z).unwrap();
        assert!((h.t - 0.5).abs() < 1e-12 && close(h.normal, -DVec3::Z));
    }

    #[test]
    fn clipped_by_keeps_surfaces_inside_the_clip() {
        let mut s = sphere(DVec3::ZERO, 1.0);
        s.clipped_by.push(obj(Shape::Plane {
            normal: DVec3::Y,
            distance: 0.0,
        }));
        let g = Geometry::build(&[s]);
        // The top half is gone; the ray sees the inside of the bottom.
        let h = hit(&g, DVec3::new(0.0, 5.0, 0.0), -DVec3::Y).unwrap();
        assert!((h.t - 6.0).abs() < 1e-12 && close(h.normal, -DVec3::Y));
        assert!(g.inside(DVec3::new(0.0, -0.5, 0.0)) && !g.inside(DVec3::new(0.0, 0.5, 0.0)));
        // Clipped to the lower half space, the sphere is bounded again.
        assert!(g.unbounded.is_empty());
    }

    #[test]
    fn bounded_by_skips_rays_missing_the_bound() {
        let mut s = sphere(DVec3::ZERO, 1.0);
        // A deliberately wrong bound, to see that it is used.
        s.bounded_by.push(obj(Shape::Box {
            corner1: DVec3::new(-1.0, -1.0, -1.0),
            corner2: DVec3::new(1.0, 0.0, 1.0),
        }));
        let g = Geometry::build(&[s]);
        assert!(hit(&g, DVec3::new(0.0, 0.5, -5.0), DVec3::Z).is_none());
        assert!(hit(&g, DVec3::new(0.0, -0.5, -5.0), DVec3::Z).is_some());
        // A ray that meets the bound sees the whole object.
        let h = hit(&g, DVec3::new(0.0, 5.0, 0.0), -DVec3::Y).unwrap();
        assert!((h.t - 4.0).abs() < 1e-12);
    }

    #[test]
    fn materials_and_flags_are_inherited() {
        let tex = scene::Texture::Plain(Box::default());
        let mut inner = sphere(DVec3::new(3.0, 0.0, 0.0), 1.0);
        inner.interior = Some(Box::new(scene::Interior {
            ior: 1.5,
            ..Default::default()
        }));
        let mut u = obj(Shape::Union(vec![sphere(DVec3::ZERO, 1.0), inner]));
        u.texture = Some(tex);
        u.flags.no_shadow = true;
        let mut m = obj(Shape::Merge(vec![u]));
        m.flags.hollow = Some(true);
        let g = Geometry::build(&[m]);
        assert_eq!(g.textures().len(), 1);
        assert_eq!(g.materials().len(), 2);
        for mat in g.materials() {
            assert_eq!(mat.texture, Some(0));
            assert!(mat.flags.no_shadow && mat.flags.hollow == Some(true));
        }
        assert_eq!(g.materials()[0].interior, None);
        assert_eq!(g.materials()[1].interior, Some(0));
        let ray = Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z);
        let mut scratch = Scratch::default();
        assert!(g
            .intersect(&ray, EPSILON, f64::INFINITY, RayKind::Shadow, &mut scratch)
            .is_none());
        assert!(g
            .intersect(
                &ray,
                EPSILON,
                f64::INFINITY,
                RayKind::Secondary,
                &mut scratch
            )
            .is_some());
    }

    #[test]
    fn ray_kinds_skip_their_flagged_leaves_inside_csg() {
        let mut a = sphere(DVec3::ZERO, 1.0);
        a.flags.no_image = true;
        let b = sphere(DVec3::new(0.0, 0.0, 3.0), 1.0);
        let g = Geometry::build(&[obj(Shape::Merge(vec![a, b]))]);
        let h = hit(&g, DVec3::new(0.0, 0.0, -5.0), DVec3::Z).unwrap();
        assert!((h.t - 7.0).abs() < 1e-12);
        let mut scratch = Scratch::default();
        let ray = Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z);
        let h = g
            .intersect(&ray, EPSILON, f64::INFINITY, RayKind::Shadow, &mut scratch)
            .unwrap();
        assert!((h.t - 4.0).abs() < 1e-12);
    }

    #[test]
    fn planes_are_unbounded_and_inside_is_below() {
        let g = Geometry::build(&[obj(Shape::Plane {
            normal: DVec3::new(0.0, 2.0, 0.0),
            distance: 1.0,
        })]);
        assert_eq!(g.unbounded.len(), 1);
        assert!(g.bounds().is_empty());
        let h = hit(&g, DVec3::new(0.0, 5.0, 0.0), -DVec3::Y).unwrap();
        // The normal is normalised first: the plane is y = 1.
        assert!((h.t - 4.0).abs() < 1e-12 && close(h.normal, DVec3::Y));
        assert!(g.inside(DVec3::ZERO) && !g.inside(DVec3::new(0.0, 2.0, 0.0)));
    }

    #[test]
    fn fan_clear_sees_blockers_between_point_and_light() {
        let ground = obj(Shape::Plane {
            normal: DVec3::Y,
            distance: 0.0,
        });
        let quad = [
            DVec3::new(-1.0, 10.0, -1.0),
            DVec3::new(1.0, 10.0, -1.0),
            DVec3::new(1.0, 10.0, 1.0),
            DVec3::new(-1.0, 10.0, 1.0),
        ];
        let p = DVec3::ZERO;
        let g = Geometry::build(&[ground.clone(), sphere(DVec3::new(0.0, 5.0, 0.0), 1.0)]);
        assert!(!g.fan_clear(p, quad, 1e-6));
        let g = Geometry::build(&[ground.clone(), sphere(DVec3::new(4.0, 5.0, 0.0), 1.0)]);
        assert!(g.fan_clear(p, quad, 1e-6));
        // A point below the plane would see it.
        assert!(!g.fan_clear(DVec3::new(0.0, -1.0, 0.0), quad, 1e-6));
        // A light straddling the plane.
        let low = quad.map(|c| c - DVec3::new(0.0, 10.5, 0.0));
        assert!(!g.fan_clear(DVec3::new(0.0, 1.0, 0.0), low, 1e-6));
    }

    #[test]
    fn mesh_faces_carry_their_textures() {
        let mesh = scene::Mesh {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)],
            textures: vec![scene::Texture::Plain(Box::default())],
            faces: vec![
                scene::MeshFace {
                    v: [0, 1, 2],
                    ..Default::default()
                },
                scene::MeshFace {
                    v: [1, 3, 2],
                    tex: Some([0, 0, 0]),
                    ..Default::default()
                },
            ],
            ..Default::default()
        };
        let g = Geometry::build(&[obj(Shape::Mesh(Box::new(mesh)))]);
        let a = hit(&g, DVec3::new(0.2, 0.2, -1.0), DVec3::Z).unwrap();
        let b = hit(&g, DVec3::new(0.8, 0.8, -1.0), DVec3::Z).unwrap();
        assert_eq!(g.materials()[a.material as usize].texture, None);
        assert_eq!(g.materials()[b.material as usize].texture, Some(0));
    }

    fn random_object(rng: &mut Lcg) -> Object {
        let v = |rng: &mut Lcg| rng.vec(-1.0, 1.0);
        let mut o = match (rng.next_f64() * 9.0) as u32 {
            0 => sphere(v(rng), rng.range(0.1, 1.0)),
            1 => obj(Shape::Box {
                corner1: v(rng),
                corner2: v(rng),
            }),
            2 => obj(Shape::Cylinder {
                base: v(rng),
                cap: v(rng),
                radius: rng.range(0.05, 0.5),
                open: rng.next_f64() < 0.5,
            }),
            3 => obj(Shape::Cone {
                base: v(rng),
                base_radius: rng.range(0.0, 0.6),
                cap: v(rng),
                cap_radius: rng.range(0.0, 0.6),
                open: false,
            }),
            4 => obj(Shape::Torus {
                major: rng.range(0.2, 1.0),
                minor: rng.range(0.05, 0.3),
            }),
            5 => obj(Shape::Triangle {
                p: [v(rng), v(rng), v(rng)],
            }),
            6 => obj(Shape::Disc {
                center: v(rng),
                normal: v(rng),
                radius: rng.range(0.2, 1.0),
                hole_radius: 0.1,
            }),
            7 => obj(Shape::Difference(vec![
                cube(0.6),
                sphere(v(rng) * 0.5, rng.range(0.3, 0.8)),
            ])),
            _ => obj(Shape::Intersection(vec![
                sphere(DVec3::ZERO, 0.8),
                obj(Shape::Plane {
                    normal: v(rng),
                    distance: 0.1,
                }),
            ])),
        };
        let m = DAffine3::from_translation(rng.vec(-8.0, 8.0))
            * DAffine3::from_axis_angle(rng.unit(), rng.range(0.0, 6.0))
            * DAffine3::from_scale(rng.vec(0.3, 2.0));
        o.transform(&m);
        o
    }

    /// The shadow query that passes plain surfaces whole (`through`) finds
    /// the surfaces a chain of queries finds, each started just past the
    /// last surface (as shadow rays were traced before it): the same ones,
    /// at the same distances, in the same order, CSG (never passed whole)
    /// included.
    #[test]
    fn one_shadow_query_passes_what_restarted_queries_find() {
        // Every surface on the segment, near to far: a query from just
        // past the last one found, `through` passing all it may.
        fn walk(g: &Geometry, ray: &Ray, passes: bool, listed: &mut usize) -> Vec<f64> {
            let (mut scratch, mut list, mut hint) = (Scratch::default(), Vec::new(), u32::MAX);
            let mut found: Vec<f64> = Vec::new();
            loop {
                let from = found.last().map_or(EPSILON, |&t| t + EPSILON);
                let seen = g.occlusion(
                    None,
                    ray,
                    from,
                    40.0,
                    RayKind::Shadow,
                    &mut scratch,
                    |_| false,
                    |_| passes,
                    &mut list,
                    &mut hint,
                );
                // As `shadow_filter` takes them: none within EPSILON of
                // the one before.
                *listed += list.len();
                for c in &list {
                    if found.last().is_none_or(|&t| c.t - t > EPSILON) {
                        found.push(c.t);
                    }
                }
                match seen {
                    Occlusion::Transparent(h) => found.push(h.t),
                    Occlusion::Clear => return found,
                    Occlusion::Opaque => panic!("nothing is opaque"),
                }
            }
        }
        let mut rng = Lcg(37);
        let (mut surfaces, mut listed, mut none) = (0, 0, 0);
        for _ in 0..12 {
            let objects: Vec<Object> = (0..80).map(|_| random_object(&mut rng)).collect();
            let g = Geometry::build(&objects);
            for _ in 0..500 {
                let origin = rng.vec(-12.0, 12.0);
                let ray = Ray::new(origin, (rng.vec(-8.0, 8.0) - origin).normalize());
                let passed = walk(&g, &ray, true, &mut listed);
                let restarted = walk(&g, &ray, false, &mut none);
                assert_eq!(passed.len(), restarted.len(), "{ray:?}");
                for (a, b) in passed.iter().zip(&restarted) {
                    assert!(
                        (a - b).abs() <= 1e-9 * b.max(1.0),
                        "{a} against {b}: {ray:?}"
                    );
                }
                surfaces += passed.len();
            }
        }
        assert!(
            surfaces > 3000,
            "too few surfaces ({surfaces}) to mean anything"
        );
        assert_eq!(none, 0, "surfaces passed whole without `through`");
        assert!(
            listed * 2 > surfaces,
            "only {listed} of {surfaces} surfaces passed whole"
        );
    }

    /// The BVH finds the same nearest hit as testing every object.
    #[test]
    fn bvh_matches_brute_force() {
        let mut rng = Lcg(21);
        for scene_no in 0..6 {
            let objects: Vec<Object> = (0..40 + scene_no * 60)
                .map(|_| random_object(&mut rng))
                .collect();
            let g = Geometry::build(&objects);
            let mut scratch = Scratch::default();
            let mut hits = 0;
            for _ in 0..2000 {
                let origin = rng.vec(-12.0, 12.0);
                let ray = Ray::new(origin, (rng.vec(-8.0, 8.0) - origin).normalize());
                let wray = WorldRay {
                    ray: &ray,
                    inv_dir: ray.dir.recip(),
                };
                let fast = g.intersect(&ray, EPSILON, f64::INFINITY, RayKind::Camera, &mut scratch);
                let slow = g
                    .top
                    .iter()
                    .filter_map(|&(id, _)| {
                        g.nearest_in(
                            id,
                            &wray,
                            EPSILON,
                            f64::INFINITY,
                            RayKind::Camera,
                            &mut scratch,
                        )
                    })
                    .min_by(|a, b| a.local.t.total_cmp(&b.local.t))
                    .map(|h| g.surface_hit(&ray, &h));
                assert_eq!(fast.map(|h| h.t), slow.map(|h| h.t));
                hits += usize::from(fast.is_some());
                assert!(scratch.hits.is_empty() && scratch.local.is_empty());
            }
            assert!(hits > 200, "too few hits ({hits}) to mean anything");
        }
    }

    fn quadric(c: [f64; 10]) -> Object {
        obj(Shape::Poly(Box::new(scene::Poly {
            order: 2,
            coefficients: c.to_vec(),
        })))
    }

    fn plane(normal: DVec3, distance: f64) -> Object {
        obj(Shape::Plane { normal, distance })
    }

    /// CSG of infinite shapes, as chess2.pov builds its pieces, placed by
    /// right-angle turns (so that their boxes stay slabs) or at random.
    fn random_infinite_csg(rng: &mut Lcg) -> Object {
        // x² + z² - 1, x² - y² + z² - 1, x² - y² + z²: shapes.inc's
        // Cylinder_Y, Hyperboloid_Y and QCone_Y.
        let cylinder = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0];
        let hyperboloid = [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0];
        let cone = [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let (y0, y1) = (rng.range(-1.5, 0.0), rng.range(0.2, 1.5));
        let slab = || [plane(DVec3::Y, y1), plane(-DVec3::Y, -y0)];
        let mut o = match (rng.next_f64() * 5.0) as u32 {
            0 => {
                // A tilted top: bounded once the cylinder bounds x and z.
                let tilt = DVec3::new(rng.range(-0.3, 0.3), 1.0, rng.range(-0.3, 0.3));
                let k = vec![quadric(cylinder), plane(tilt, y1), plane(-DVec3::Y, -y0)];
                obj(Shape::Intersection(k))
            }
            1 => {
                let mut k = vec![quadric(hyperboloid)];
                k.extend(slab());
                k.push(obj(Shape::Union(vec![
                    plane(DVec3::X, 0.3),
                    plane(DVec3::Z, -0.2),
                ])));
                obj(Shape::Intersection(k))
            }
            2 => {
                let mut hole = quadric(cylinder);
                hole.transform(&DAffine3::from_scale(DVec3::splat(0.5)));
                hole.flags.inverse = true;
                let mut k = vec![quadric(cone), hole];
                k.extend(slab());
                obj(Shape::Intersection(k))
            }
            3 => {
                let mut body = vec![quadric(cylinder)];
                body.extend(slab());
                let mut cut = quadric(cylinder);
                cut.transform(&DAffine3::from_scale(DVec3::new(0.6, 1.0, 0.6)));
                obj(Shape::Difference(vec![
                    obj(Shape::Intersection(body)),
                    cut,
                    sphere(v3(rng.range(-1.0, 1.0), y1, 0.0), 0.5),
                ]))
            }
            _ => {
                let mut inv = plane(DVec3::Y, y0);
                inv.flags.inverse = true;
                obj(Shape::Intersection(vec![
                    sphere(DVec3::ZERO, 1.2),
                    inv,
                    plane(DVec3::new(1.0, 0.2, 0.0), 0.5),
                ]))
            }
        };
        let m = if rng.next_f64() < 0.5 {
            let turn = [DVec3::X, DVec3::Y, DVec3::Z][(rng.next_f64() * 3.0) as usize];
            DAffine3::from_translation(rng.vec(-8.0, 8.0))
                * DAffine3::from_axis_angle(
                    turn,
                    std::f64::consts::FRAC_PI_2 * (rng.next_f64() * 4.0).floor(),
                )
                * DAffine3::from_scale(rng.vec(0.3, 2.0))
        } else {
            DAffine3::from_translation(rng.vec(-8.0, 8.0))
                * DAffine3::from_axis_angle(rng.unit(), rng.range(0.0, 6.0))
                * DAffine3::from_scale(rng.vec(0.3, 2.0))
        };
        o.transform(&m);
        o
    }

    fn v3(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    /// The same geometry with every box made all of space and no BVH: the
    /// reference for box culling.
    fn without_boxes(mut g: Geometry) -> Geometry {
        for n in &mut g.nodes {
            n.surface = ALL;
            n.solid = ALL;
        }
        g.unbounded = g.top.iter().map(|&(id, _)| id).collect();
        g.bvh = Bvh::default();
        g.bvh_nodes.clear();
        g
    }

    /// CSG of 2 to 5 planes and boxes (some inverse, some turned, some
    /// with faces on a shared grid so that rays meet edges and coincident
    /// faces): the nodes that `nearest_simple` serves.
    fn random_simple_csg(rng: &mut Lcg) -> Object {
        let grid = |rng: &mut Lcg| (rng.range(-2.0, 2.0) * 2.0).round() / 2.0;
        let kids = (0..2 + (rng.next_f64() * 4.0) as usize)
            .map(|_| {
                let mut k = if rng.next_f64() < 0.5 {
                    let a = v3(grid(rng), grid(rng), grid(rng));
                    obj(Shape::Box {
                        corner1: a,
                        corner2: a + v3(grid(rng), grid(rng), grid(rng)),
                    })
                } else if rng.next_f64() < 0.5 {
                    let axis = [DVec3::X, DVec3::Y, DVec3::Z][(rng.next_f64() * 3.0) as usize];
                    plane(if rng.next_f64() < 0.5 { axis } else { -axis }, grid(rng))
                } else {
                    plane(rng.unit(), rng.range(-1.0, 1.0))
                };
                if rng.next_f64() < 0.2 {
                    k.flags.inverse = true;
                }
                if rng.next_f64() < 0.3 {
                    k.transform(&DAffine3::from_axis_angle(rng.unit(), rng.range(0.0, 6.0)));
                }
                k
            })
            .collect();
        match (rng.next_f64() * 4.0) as u32 {
            0 => obj(Shape::Difference(kids)),
            1 => obj(Shape::Merge(kids)),
            _ => obj(Shape::Intersection(kids)),
        }
    }

    /// `nearest_simple` finds the very hit of the general CSG path (every
    /// field, bit for bit) for camera and shadow rays, including rays along
    /// the axes through edges and faces of grid-aligned boxes and planes.
    #[test]
    fn simple_csg_matches_the_general_path() {
        let mut rng = Lcg(11);
        let mut scratch = Scratch::default();
        let (mut hits, mut simple) = (0, 0);
        for _ in 0..300 {
            let objects = [random_simple_csg(&mut rng)];
            let g = Geometry::build(&objects);
            let mut general = Geometry::build(&objects);
            for n in &mut general.nodes {
                simple += usize::from(n.simple_kids);
                n.simple_kids = false;
                n.uniform_kids = false;
            }
            for k in 0..200 {
                let ray = if k % 2 == 0 {
                    let origin = rng.vec(-6.0, 6.0);
                    Ray::new(origin, (rng.vec(-2.0, 2.0) - origin).normalize())
                } else {
                    let axis = [DVec3::X, DVec3::Y, DVec3::Z][k / 2 % 3];
                    let on_grid = |rng: &mut Lcg| (rng.range(-3.0, 3.0) * 4.0).round() / 4.0;
                    let origin = v3(on_grid(&mut rng), on_grid(&mut rng), on_grid(&mut rng));
                    Ray::new(origin - axis * 8.0, axis)
                };
                for kind in [RayKind::Camera, RayKind::Shadow] {
                    let a = g.intersect(&ray, EPSILON, f64::INFINITY, kind, &mut scratch);
                    let b = general.intersect(&ray, EPSILON, f64::INFINITY, kind, &mut scratch);
                    assert_eq!(a, b, "{ray:?}");
                    hits += usize::from(a.is_some());
                }
                for opaque in [false, true] {
                    let occlusion = |g: &Geometry, scratch: &mut Scratch| {
                        let mut hint = u32::MAX;
                        g.occlusion(
                            None,
                            &ray,
                            EPSILON,
                            20.0,
                            RayKind::Shadow,
                            scratch,
                            |_| opaque,
                            |_| false,
                            &mut Vec::new(),
                            &mut hint,
                        )
                    };
                    assert_eq!(
                        occlusion(&g, &mut scratch),
                        occlusion(&general, &mut scratch)
                    );
                }
            }
        }
        assert!(simple >= 200, "only {simple} simple nodes");
        assert!(hits > 20_000, "too few hits ({hits}) to mean anything");
    }

    /// Rays from a point of an isolated object's surface: `intersect_from`
    /// finds the hit `intersect` finds, bit for bit, over scenes of
    /// scattered objects and CSG of planes and boxes, some with a floor.
    #[test]
    fn isolated_objects_are_hit_first() {
        let mut rng = Lcg(53);
        let mut scratch = Scratch::default();
        let (mut isolated, mut served) = (0, 0);
        for scene_no in 0..24 {
            let mut objects: Vec<Object> = (0..6 + scene_no % 7)
                .map(|k| {
                    let mut o = if k % 3 == 0 {
                        // A prism: a box cut by planes (`nearest_simple`).
                        let mut kids = vec![cube(1.0)];
                        kids.extend((0..1 + k % 3).map(|_| plane(rng.unit(), rng.range(0.0, 0.8))));
                        let mut o = obj(Shape::Intersection(kids));
                        o.transform(&DAffine3::from_axis_angle(rng.unit(), rng.range(0.0, 6.0)));
                        o
                    } else {
                        let mut o = random_object(&mut rng);
                        o.transform(&DAffine3::from_scale(DVec3::splat(0.4)));
                        o
                    };
                    // Every third scene crowded: few objects isolated.
                    let spread = if scene_no % 3 == 0 { 2.0 } else { 10.0 };
                    o.transform(&DAffine3::from_translation(rng.vec(-spread, spread)));
                    o
                })
                .collect();
            if scene_no % 2 == 0 {
                // A floor through some of the objects.
                objects.push(plane(DVec3::Y, rng.range(-6.0, 0.0)));
            }
            let g = Geometry::build(&objects);
            isolated += g
                .top
                .iter()
                .filter(|&&(id, _)| g.isolated[id as usize] == id)
                .count();
            for _ in 0..1000 {
                let origin = rng.vec(-20.0, 20.0);
                let ray = Ray::new(origin, (rng.vec(-10.0, 10.0) - origin).normalize());
                let Some(h) =
                    g.intersect(&ray, EPSILON, f64::INFINITY, RayKind::Camera, &mut scratch)
                else {
                    continue;
                };
                let Some(object) = g.isolated_object(&h) else {
                    continue;
                };
                for _ in 0..4 {
                    let mut dir = rng.unit();
                    if dir.dot(h.normal) > 0.0 && rng.next_f64() < 0.8 {
                        dir = -dir;
                    }
                    let next = Ray::new(h.point, dir);
                    let full =
                        g.intersect(&next, EPSILON, f64::INFINITY, RayKind::Camera, &mut scratch);
                    let from = g.intersect_from(
                        object,
                        &next,
                        EPSILON,
                        f64::INFINITY,
                        RayKind::Camera,
                        &mut scratch,
                    );
                    assert_eq!(full, from, "{next:?}");
                    served +=
                        usize::from(full.is_some_and(|f| g.isolated[f.leaf as usize] == object));
                }
            }
        }
        assert!(isolated > 120, "only {isolated} isolated objects");
        assert!(
            served > 1500,
            "only {served} rays met their isolated object"
        );
    }

    /// Boxes of CSG built from infinite shapes cull nothing they should
    /// not: hits and inside tests agree with the geometry without boxes,
    /// and most such pieces get finite boxes.
    #[test]
    fn infinite_csg_bounds_are_safe() {
        let mut rng = Lcg(5);
        for _ in 0..6 {
            let objects: Vec<Object> = (0..60).map(|_| random_infinite_csg(&mut rng)).collect();
            let g = Geometry::build(&objects);
            let bounded = g.bvh_nodes.len();
            assert!(bounded >= 15, "only {bounded} of 60 pieces bounded");
            let reference = without_boxes(Geometry::build(&objects));
            let mut scratch = Scratch::default();
            let mut hits = 0;
            for _ in 0..3000 {
                let origin = rng.vec(-12.0, 12.0);
                let ray = Ray::new(origin, (rng.vec(-8.0, 8.0) - origin).normalize());
                let fast = g.intersect(&ray, EPSILON, f64::INFINITY, RayKind::Camera, &mut scratch);
                let slow = reference.intersect(
                    &ray,
                    EPSILON,
                    f64::INFINITY,
                    RayKind::Camera,
                    &mut scratch,
                );
                assert_eq!(fast.map(|h| h.t), slow.map(|h| h.t));
                hits += usize::from(fast.is_some());
                let p = rng.vec(-10.0, 10.0);
                for i in 0..g.object_count() {
                    assert_eq!(g.inside_object(i, p), reference.inside_object(i, p));
                }
            }
            assert!(hits > 300, "too few hits ({hits}) to mean anything");
        }
    }
}
