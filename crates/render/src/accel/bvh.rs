//! A bounding volume hierarchy built with the binned surface area heuristic.
//!
//! Nodes live in one flat array in depth-first order: an interior node's
//! left child follows it, its right child is named by index. Node boxes are
//! stored in f32 rounded outwards (32-byte nodes), and tested in f64, so no
//! surface can be culled by rounding. Traversal is iterative with a fixed
//! stack on the program stack and visits the nearer child first, which lets
//! a nearest-hit query shrink its interval early; the tree depth is capped so
//! that stack can never overflow.

use glam::{DVec3, Vec3A};

use crate::math::Aabb;

/// Deepest node level; deeper subtrees become (large) leaves. It bounds the
/// traversal stack, which holds at most one entry per level plus one.
const MAX_DEPTH: usize = 62;
const STACK: usize = MAX_DEPTH + 2;
/// Leaves this small are never split: testing two items (mesh faces)
/// costs about what the extra node would, and halving the node count halves
/// build time and memory. [`Bvh::build_objects`] splits down to one item.
const MIN_LEAF: usize = 2;
/// Leaves never hold more unless their items cannot be separated.
const MAX_LEAF: usize = 8;
const BINS: usize = 16;
/// Cost of visiting a node relative to testing one item (SAH).
const TRAVERSAL_COST: f32 = 1.0;
/// The same for whole objects, whose tests cost several node visits each
/// (a sphere about one and a half, a box three, a cylinder six): at the
/// items' cost two stacked objects stayed one leaf, and every ray meeting
/// the pair's box tested both (granite's 19,200 camera rays made 40,890
/// object tests; POV-Ray reports 20,695, one per object box crossed).
const OBJECT_TRAVERSAL_COST: f32 = 0.25;

/// When a node stops splitting: at `min` items or fewer, and where the
/// surface area heuristic, with a node visit costing `traversal_cost`
/// item tests, finds no cheaper split.
#[derive(Clone, Copy)]
struct LeafRule {
    min: usize,
    traversal_cost: f32,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    min: [f32; 3],
    /// Leaf: first slot of its items. Interior: index of the right child.
    index: u32,
    max: [f32; 3],
    /// Number of items of a leaf; 0 for an interior node.
    count: u32,
}

impl Node {
    /// The entry parameter of the ray in the box, as [`Aabb::hit`] finds
    /// it. With [`RayClass::Finite`] (the ray's origin and `inv_dir` are
    /// finite and `inv_dir` has no zero component) no slab parameter can
    /// be NaN, and plain comparisons give the same answer without the
    /// NaN-aware `min`/`max` (five instructions each, about a third of a
    /// BVH query's instructions); [`RayClass::Parallel`] rays (some
    /// component of `inv_dir` infinite) have their `0·∞` parameters
    /// replaced first ([`slab_entry_parallel`]).
    ///
    /// Inlined into the traversal loop, with the rare other rays out of
    /// line (otherwise the whole test was a call, ~40 instructions, 4.5M
    /// times in camera_blur).
    #[inline(always)]
    fn hit(
        &self,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        t_max: f64,
        class: RayClass,
    ) -> Option<f64> {
        let min = DVec3::new(self.min[0] as f64, self.min[1] as f64, self.min[2] as f64);
        let max = DVec3::new(self.max[0] as f64, self.max[1] as f64, self.max[2] as f64);
        match class {
            RayClass::Finite => slab_entry(min, max, origin, inv_dir, t_min, t_max),
            RayClass::Parallel => slab_entry_parallel(min, max, origin, inv_dir, t_min, t_max),
            RayClass::Other => self.hit_nan_aware(origin, inv_dir, t_min, t_max),
        }
    }

    /// [`Node::hit`] for a ray whose slab parameters can be NaN.
    #[cold]
    #[inline(never)]
    fn hit_nan_aware(&self, origin: DVec3, inv_dir: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
        let min = DVec3::new(self.min[0] as f64, self.min[1] as f64, self.min[2] as f64);
        let max = DVec3::new(self.max[0] as f64, self.max[1] as f64, self.max[2] as f64);
        Aabb { min, max }
            .hit(origin, inv_dir, t_min, t_max)
            .map(|(near, _)| near)
    }
}

/// The entry parameter of a ray whose slab parameters are never NaN in the
/// box `min`..`max` (the test of [`Node::hit`]).
#[inline(always)]
fn slab_entry(
    min: DVec3,
    max: DVec3,
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let t0 = (min - origin) * inv_dir;
    let t1 = (max - origin) * inv_dir;
    slab_parameters_entry(t0, t1, t_min, t_max)
}

/// The entry parameter from the slab parameters `t0` (at `min`) and `t1`
/// (at `max`), none of them NaN, by plain comparisons.
#[inline(always)]
fn slab_parameters_entry(t0: DVec3, t1: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
    let lo = |a: f64, b: f64| if b < a { b } else { a };
    let hi = |a: f64, b: f64| if b > a { b } else { a };
    let near = hi(
        hi(hi(lo(t0.x, t1.x), lo(t0.y, t1.y)), lo(t0.z, t1.z)),
        t_min,
    );
    let far = lo(
        lo(lo(hi(t0.x, t1.x), hi(t0.y, t1.y)), hi(t0.z, t1.z)),
        t_max,
    );
    (near <= far).then_some(near)
}

/// [`slab_entry`] for a ray with a finite origin whose `inv_dir` has no
/// NaN or zero component but may have infinite ones (a direction parallel
/// to an axis plane, as an orthographic camera's along `z` gives): the
/// answer of [`Aabb::hit`], whose NaN-aware `min`/`max` drop a NaN
/// parameter, without them (the rule out of line cost 111 instructions a
/// node, a quarter of tex_pavement3.pov's instructions). A parameter is NaN
/// only as `0·∞`, the origin on a side's plane with the ray parallel to
/// it. On the near side (`min`) that NaN is taken as `inv_dir` and on the
/// far side (`max`) as `-inv_dir`, which gives the axis the interval
/// Aabb::hit gives it for a box with `min <= max`: where one side's
/// parameter is NaN the other's is the same infinity, and with both NaN
/// (a flat box) the axis bounds nothing.
#[inline(always)]
fn slab_entry_parallel(
    min: DVec3,
    max: DVec3,
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let or = |t: f64, v: f64| if t.is_nan() { v } else { t };
    let t0 = (min - origin) * inv_dir;
    let t1 = (max - origin) * inv_dir;
    let t0 = DVec3::new(
        or(t0.x, inv_dir.x),
        or(t0.y, inv_dir.y),
        or(t0.z, inv_dir.z),
    );
    let t1 = DVec3::new(
        or(t1.x, -inv_dir.x),
        or(t1.y, -inv_dir.y),
        or(t1.z, -inv_dir.z),
    );
    slab_parameters_entry(t0, t1, t_min, t_max)
}

/// How a ray's slab parameters are computed: [`RayClass::Finite`] where
/// none can be NaN ([`finite_ray`]), [`RayClass::Parallel`] where only
/// `0·∞` can make one NaN ([`parallel_ray`]), and by the NaN-aware rule
/// otherwise.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum RayClass {
    Finite,
    Parallel,
    Other,
}

fn ray_class(origin: DVec3, inv_dir: DVec3) -> RayClass {
    if finite_ray(origin, inv_dir) {
        RayClass::Finite
    } else if parallel_ray(origin, inv_dir) {
        RayClass::Parallel
    } else {
        RayClass::Other
    }
}

/// Whether the ray's origin is finite and `inv_dir` has neither NaN nor
/// zero components (infinite ones allowed), on the bits as [`finite_ray`].
fn parallel_ray(origin: DVec3, inv_dir: DVec3) -> bool {
    const MAGNITUDE: u64 = !(1 << 63);
    const INFINITE: u64 = 0x7ff0_0000_0000_0000;
    let finite = |x: f64| ((x.to_bits() & MAGNITUDE) < INFINITE) as u8;
    let nonzero_number = |x: f64| ((x.to_bits() & MAGNITUDE).wrapping_sub(1) < INFINITE) as u8;
    (finite(origin.x)
        & finite(origin.y)
        & finite(origin.z)
        & nonzero_number(inv_dir.x)
        & nonzero_number(inv_dir.y)
        & nonzero_number(inv_dir.z))
        != 0
}

/// Whether a ray's slab parameters against finite boxes are never NaN
/// (no `0·∞`): its origin and `inv_dir` are finite and `inv_dir` has no
/// zero component.
/// Tested on the bits, without branches: `|x|` below infinity (NaN is
/// above it), and for `inv_dir` also above zero (`is_finite` and `cmpne`
/// per component took 37 instructions, a fifth of a small scene's
/// traversal).
#[inline]
fn finite_ray(origin: DVec3, inv_dir: DVec3) -> bool {
    const MAGNITUDE: u64 = !(1 << 63);
    const INFINITE: u64 = 0x7ff0_0000_0000_0000;
    let finite = |x: f64| ((x.to_bits() & MAGNITUDE) < INFINITE) as u8;
    let finite_nonzero = |x: f64| ((x.to_bits() & MAGNITUDE).wrapping_sub(1) < INFINITE - 1) as u8;
    (finite(origin.x)
        & finite(origin.y)
        & finite(origin.z)
        & finite_nonzero(inv_dir.x)
        & finite_nonzero(inv_dir.y)
        & finite_nonzero(inv_dir.z))
        != 0
}

/// The hierarchy. Leaves refer to *slots* `0..n`; `Bvh::build` returns the
/// order in which the caller must store its items so that slot `k` holds
/// item `order[k]`.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// The deepest node level: traversal needs a stack of `depth + 2`.
    depth: usize,
    /// Trees of three to [`SMALL`] leaves: their leaves' boxes side by
    /// side, for [`SmallTree::traverse`].
    small: Option<Box<SmallTree>>,
}

/// The most leaves a tree may have for [`SmallTree::traverse`].
const SMALL: usize = 16;
/// Leaves tested together: the slab arithmetic of a group is written per
/// lane, and the compiler puts the lanes in one AVX2 register (two SSE2
/// ones without AVX2).
const LANES: usize = 4;

/// The boxes of [`LANES`] leaves in f64 (exactly their nodes' f32
/// bounds), by axis then lane.
#[derive(Clone, Copy, Debug, Default)]
struct LeafGroup {
    min: [[f64; LANES]; 3],
    max: [[f64; LANES]; 3],
}

/// A tree of a few leaves, tested leaf by leaf (every leaf's box in a few
/// SIMD operations) instead of node by node ([`Bvh::traverse_with`] tests
/// two boxes for every interior node it reaches).
#[derive(Clone, Debug)]
struct SmallTree {
    /// The leaves' boxes, leaf `k` (the `k`-th leaf in node order, which
    /// is depth-first) in lane `k % LANES` of group `k / LANES`.
    groups: [LeafGroup; SMALL / LANES],
    /// How many groups hold leaves.
    used: usize,
    /// The leaves that exist: bit `k` for leaf `k`.
    valid: u32,
    /// Whether the CPU has AVX2, for [`SmallTree::crossed`].
    avx2: bool,
    /// Whether some leaf's box is flat (`min == max` on an axis). The
    /// [`RayClass::Parallel`] test is not monotonic in the bounds there: a
    /// ray parallel to the flat side, in its plane, crosses the flat box
    /// (both parameters `0·∞`, the axis bounds nothing) but not a parent
    /// box with that plane as a side (`[∞, ∞]` or `[-∞, -∞]`), so the tree
    /// would not reach a leaf the leaf test finds: such trees take
    /// [`Bvh::traverse_with`] for those rays.
    flat: bool,
    /// Each leaf's first slot and item count.
    leaves: [(u32, u32); SMALL],
    /// For each node, the leaves of its subtree as a bit mask.
    below: Vec<u32>,
}

/// An item's box in f32, rounded outwards (SIMD lanes: the builder is
/// bound by these min/max operations). The item's index travels beside it
/// in a parallel array.
#[derive(Clone, Copy)]
struct PrimRef {
    min: Vec3A,
    max: Vec3A,
}

impl PrimRef {
    /// Twice the centroid: the factor cancels out in binning.
    fn centroid2(&self) -> Vec3A {
        self.min + self.max
    }
}

fn half_area(min: Vec3A, max: Vec3A) -> f32 {
    let e = (max - min).max(Vec3A::ZERO);
    e.x * e.y + e.y * e.z + e.z * e.x
}

fn max_axis(v: Vec3A) -> usize {
    if v.x >= v.y && v.x >= v.z {
        0
    } else if v.y >= v.z {
        1
    } else {
        2
    }
}

fn round_down(x: f64) -> f32 {
    let f = x as f32;
    if f as f64 > x {
        f.next_down()
    } else {
        f
    }
}

fn round_up(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up()
    } else {
        f
    }
}

impl Bvh {
    /// Builds over finite, non-empty boxes.
    pub fn build(bounds: &[Aabb]) -> (Bvh, Vec<u32>) {
        Bvh::build_with(bounds.len(), |i| bounds[i])
    }

    /// Builds over `n` items whose boxes `bounds_of` gives, so that callers
    /// with many items (a mesh's faces) need not keep a box per item.
    pub fn build_with(n: usize, bounds_of: impl Fn(usize) -> Aabb) -> (Bvh, Vec<u32>) {
        let rule = LeafRule {
            min: MIN_LEAF,
            traversal_cost: TRAVERSAL_COST,
        };
        Bvh::build_leaves(n, bounds_of, rule)
    }

    /// Builds over the boxes of whole objects, whose tests cost several
    /// node tests each (a cylinder about six): pairs are split too where
    /// the surface area heuristic prefers it, so that a ray near one object
    /// does not test its neighbour (camera_blur tested its cylinder on most
    /// rays past the sphere).
    pub fn build_objects(bounds: &[Aabb]) -> (Bvh, Vec<u32>) {
        let rule = LeafRule {
            min: 1,
            traversal_cost: OBJECT_TRAVERSAL_COST,
        };
        Bvh::build_leaves(bounds.len(), |i| bounds[i], rule)
    }

    fn build_leaves(
        n: usize,
        bounds_of: impl Fn(usize) -> Aabb,
        rule: LeafRule,
    ) -> (Bvh, Vec<u32>) {
        let down = |v: DVec3| Vec3A::new(round_down(v.x), round_down(v.y), round_down(v.z));
        let up = |v: DVec3| Vec3A::new(round_up(v.x), round_up(v.y), round_up(v.z));
        let mut refs: Vec<PrimRef> = (0..n)
            .map(|i| {
                let b = bounds_of(i);
                PrimRef {
                    min: down(b.min),
                    max: up(b.max),
                }
            })
            .collect();
        let mut ids: Vec<u32> = (0..n as u32).collect();
        // Leaves hold two items or more but for odd splits: about n nodes.
        let mut nodes = Vec::with_capacity(n + n / 4);
        if !refs.is_empty() {
            let ext = Extent::of(&refs);
            build_node(
                Items {
                    refs: &mut refs,
                    ids: &mut ids,
                },
                ext,
                0,
                0,
                0,
                rule,
                &mut nodes,
            );
        }
        nodes.shrink_to_fit();
        let depth = tree_depth(&nodes);
        let small = SmallTree::of(&nodes).map(Box::new);
        (
            Bvh {
                nodes,
                depth,
                small,
            },
            ids,
        )
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The box around everything.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| Aabb {
            min: DVec3::new(n.min[0] as f64, n.min[1] as f64, n.min[2] as f64),
            max: DVec3::new(n.max[0] as f64, n.max[1] as f64, n.max[2] as f64),
        })
    }

    /// Visits, nearest box first, every leaf whose box the ray crosses in
    /// `[t_min, t_max]`, as `visit(first_slot, count, t_max)`; `visit`
    /// returns the interval end to continue with (smaller once it found a
    /// hit, to cull farther boxes). Returns the final `t_max`.
    ///
    /// Always inlined, with its callers' `visit` closures: out of line (as
    /// the compiler left it once the leaf tests were added) camera_blur
    /// took 891.0M instructions, inlined 871.9M (callgrind, 160x120).
    #[inline(always)]
    pub fn traverse(
        &self,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        t_max: f64,
        visit: impl FnMut(u32, u32, f64) -> f64,
    ) -> f64 {
        // The stack is filled before use; a small tree gets a small one, as
        // clearing the full one took a sixth of a shadow query's time
        // (lights/shadows.pov). Scenes of a few objects test their leaves
        // alone, and two objects need no stack.
        let class = ray_class(origin, inv_dir);
        if self.nodes.len() == 3 && class == RayClass::Finite {
            return self.traverse_pair(origin, inv_dir, t_min, t_max, visit);
        }
        if let Some(small) = &self.small {
            match class {
                RayClass::Finite => {
                    return small.traverse::<false>(
                        &self.nodes,
                        origin,
                        inv_dir,
                        t_min,
                        t_max,
                        visit,
                    )
                }
                RayClass::Parallel if !small.flat => {
                    return small.traverse::<true>(
                        &self.nodes,
                        origin,
                        inv_dir,
                        t_min,
                        t_max,
                        visit,
                    )
                }
                RayClass::Parallel | RayClass::Other => {}
            }
        }
        if self.depth + 2 <= 4 {
            self.traverse_with::<4>(origin, inv_dir, t_min, t_max, class, visit)
        } else if self.depth + 2 <= 8 {
            self.traverse_with::<8>(origin, inv_dir, t_min, t_max, class, visit)
        } else if self.depth + 2 <= 24 {
            self.traverse_with::<24>(origin, inv_dir, t_min, t_max, class, visit)
        } else {
            self.traverse_with::<STACK>(origin, inv_dir, t_min, t_max, class, visit)
        }
    }

    /// [`Bvh::traverse_with`] for a root over two leaves (a tree of three
    /// nodes) and a ray with `finite` slab parameters: the same leaf tests,
    /// visits and order, without the stack, and without the root's box,
    /// which holds the leaves' boxes (their union in f32), so that no ray
    /// crosses a leaf's box and misses the root's (the slab parameters
    /// are monotonic in the box's bounds).
    #[inline]
    fn traverse_pair(
        &self,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        mut t_max: f64,
        mut visit: impl FnMut(u32, u32, f64) -> f64,
    ) -> f64 {
        let (l, r) = (&self.nodes[1], &self.nodes[self.nodes[0].index as usize]);
        let hl = l.hit(origin, inv_dir, t_min, t_max, RayClass::Finite);
        let hr = r.hit(origin, inv_dir, t_min, t_max, RayClass::Finite);
        let (first, second) = match (hl, hr) {
            (Some(a), Some(b)) if a <= b => ((l, a), Some((r, b))),
            (Some(a), Some(b)) => ((r, b), Some((l, a))),
            (Some(a), None) => ((l, a), None),
            (None, Some(b)) => ((r, b), None),
            (None, None) => return t_max,
        };
        if !(first.1 > t_max) {
            t_max = visit(first.0.index, first.0.count, t_max);
        }
        if let Some((node, near)) = second {
            if !(near > t_max) {
                t_max = visit(node.index, node.count, t_max);
            }
        }
        t_max
    }

    #[inline]
    fn traverse_with<const N: usize>(
        &self,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        mut t_max: f64,
        class: RayClass,
        mut visit: impl FnMut(u32, u32, f64) -> f64,
    ) -> f64 {
        let Some(root) = self.nodes.first() else {
            return t_max;
        };
        let Some(near) = root.hit(origin, inv_dir, t_min, t_max, class) else {
            return t_max;
        };
        let mut stack = [(0u32, 0.0f64); N];
        stack[0] = (0, near);
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let (index, near) = stack[sp];
            if near > t_max {
                continue;
            }
            let node = &self.nodes[index as usize];
            if node.count > 0 {
                t_max = visit(node.index, node.count, t_max);
                continue;
            }
            let (l, r) = (index + 1, node.index);
            let hl = self.nodes[l as usize].hit(origin, inv_dir, t_min, t_max, class);
            let hr = self.nodes[r as usize].hit(origin, inv_dir, t_min, t_max, class);
            match (hl, hr) {
                (Some(a), Some(b)) => {
                    let (first, second) = if a <= b {
                        ((l, a), (r, b))
                    } else {
                        ((r, b), (l, a))
                    };
                    stack[sp] = second;
                    stack[sp + 1] = first;
                    sp += 2;
                }
                (Some(a), None) => {
                    stack[sp] = (l, a);
                    sp += 1;
                }
                (None, Some(b)) => {
                    stack[sp] = (r, b);
                    sp += 1;
                }
                (None, None) => {}
            }
        }
        t_max
    }

    /// Visits every leaf whose box `overlaps` accepts (and whose ancestors'
    /// boxes it accepts), as `visit(first_slot, count)`; stops and returns
    /// true as soon as `visit` does.
    pub fn any_leaf(
        &self,
        overlaps: impl Fn(&Aabb) -> bool,
        visit: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        // As in `traverse`: a small tree gets a small stack, since the
        // stack is cleared on every call.
        if self.depth + 2 <= 8 {
            self.any_leaf_with::<8>(overlaps, visit)
        } else if self.depth + 2 <= 24 {
            self.any_leaf_with::<24>(overlaps, visit)
        } else {
            self.any_leaf_with::<STACK>(overlaps, visit)
        }
    }

    #[inline]
    fn any_leaf_with<const N: usize>(
        &self,
        overlaps: impl Fn(&Aabb) -> bool,
        mut visit: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        let node_box = |n: &Node| Aabb {
            min: DVec3::new(n.min[0] as f64, n.min[1] as f64, n.min[2] as f64),
            max: DVec3::new(n.max[0] as f64, n.max[1] as f64, n.max[2] as f64),
        };
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = [0u32; N];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let index = stack[sp];
            let node = &self.nodes[index as usize];
            if !overlaps(&node_box(node)) {
                continue;
            }
            if node.count > 0 {
                if visit(node.index, node.count) {
                    return true;
                }
                continue;
            }
            stack[sp] = node.index;
            stack[sp + 1] = index + 1;
            sp += 2;
        }
        false
    }
}

impl SmallTree {
    /// The leaf-by-leaf form of a built tree of three to [`SMALL`] leaves.
    fn of(nodes: &[Node]) -> Option<SmallTree> {
        let n = nodes.iter().filter(|n| n.count > 0).count();
        if !(3..=SMALL).contains(&n) {
            return None;
        }
        let mut tree = SmallTree {
            groups: [LeafGroup::default(); SMALL / LANES],
            used: n.div_ceil(LANES),
            valid: (1u32 << n) - 1,
            avx2: has_avx2(),
            flat: nodes
                .iter()
                .any(|n| n.count > 0 && (0..3).any(|a| n.min[a] == n.max[a])),
            leaves: [(0, 0); SMALL],
            below: vec![0; nodes.len()],
        };
        let mut k = 0;
        let mut number = vec![0u32; nodes.len()];
        for (i, node) in nodes.iter().enumerate() {
            if node.count == 0 {
                continue;
            }
            let group = &mut tree.groups[k / LANES];
            for axis in 0..3 {
                group.min[axis][k % LANES] = node.min[axis] as f64;
                group.max[axis][k % LANES] = node.max[axis] as f64;
            }
            tree.leaves[k] = (node.index, node.count);
            number[i] = k as u32;
            k += 1;
        }
        // Children follow their parents, so a backward pass sees both
        // children of a node before the node.
        for i in (0..nodes.len()).rev() {
            let node = &nodes[i];
            tree.below[i] = if node.count > 0 {
                1 << number[i]
            } else {
                tree.below[i + 1] | tree.below[node.index as usize]
            };
        }
        Some(tree)
    }

    /// [`Bvh::traverse_with`] by the leaves' boxes, for a ray of class
    /// [`RayClass::Finite`] (`PARALLEL` false) or [`RayClass::Parallel`]:
    /// the same leaves visited in the same order with the same `t_max`.
    ///
    /// Why that holds: a box that holds another is entered no later and
    /// left no sooner (the slab parameters are monotonic in the bounds),
    /// so every ancestor of a leaf whose box the ray crosses within the
    /// current `t_max` is crossed too, and the tree visits exactly the
    /// leaves whose boxes are crossed, skipping at the visit those that
    /// start beyond the `t_max` of that moment. Only their order needs the
    /// tree ([`SmallTree::traverse_crossed`]). Most rays cross one leaf's
    /// box or none, and test no interior node.
    #[inline]
    fn traverse<const PARALLEL: bool>(
        &self,
        nodes: &[Node],
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        t_max: f64,
        mut visit: impl FnMut(u32, u32, f64) -> f64,
    ) -> f64 {
        let crossed = self.crossed::<PARALLEL>(origin, inv_dir, t_min, t_max);
        if crossed == 0 {
            return t_max;
        }
        if crossed & (crossed - 1) == 0 {
            let (first, count) = self.leaves[crossed.trailing_zeros() as usize];
            return visit(first, count, t_max);
        }
        self.traverse_crossed::<PARALLEL, _>(
            nodes, crossed, origin, inv_dir, t_min, t_max, &mut visit,
        )
    }

    /// The leaves whose boxes the ray crosses within `t_min..=t_max`, as
    /// bits: by [`group_crossings`], compiled for AVX2 where the CPU has it
    /// (four lanes in a register; the same operations, so the same bits).
    #[inline(always)]
    fn crossed<const PARALLEL: bool>(
        &self,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        t_max: f64,
    ) -> u32 {
        let groups = &self.groups[..self.used];
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU has AVX2.
            return unsafe { crossings_avx2::<PARALLEL>(groups, origin, inv_dir, t_min, t_max) }
                & self.valid;
        }
        crossings::<PARALLEL>(groups, origin, inv_dir, t_min, t_max) & self.valid
    }

    /// [`SmallTree::traverse`] where the ray crosses two leaves' boxes or
    /// more (`crossed`): the tree's walk, entering only subtrees that hold
    /// crossed leaves. Where both children of a node hold some, the child
    /// the tree takes first (the nearer entry, the left one on a tie) is
    /// found from the two children's boxes, as the tree finds it; a child
    /// whose box is not crossed within the current `t_max` holds no leaf
    /// that is still visited, and is left out, as the tree leaves it. A
    /// crossed leaf is visited unless it starts beyond the current
    /// `t_max`, as in the tree.
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn traverse_crossed<const PARALLEL: bool, F: FnMut(u32, u32, f64) -> f64>(
        &self,
        nodes: &[Node],
        crossed: u32,
        origin: DVec3,
        inv_dir: DVec3,
        t_min: f64,
        mut t_max: f64,
        visit: &mut F,
    ) -> f64 {
        let class = if PARALLEL {
            RayClass::Parallel
        } else {
            RayClass::Finite
        };
        // Depth first from the root: at most one entry per level and one
        // more, and a tree of n leaves is at most n - 1 levels deep.
        let mut stack = [0u32; SMALL];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let index = stack[sp];
            let node = &nodes[index as usize];
            if node.count > 0 {
                // The leaf's box is crossed, so this misses only where it
                // starts beyond `t_max`.
                if node.hit(origin, inv_dir, t_min, t_max, class).is_some() {
                    t_max = visit(node.index, node.count, t_max);
                }
                continue;
            }
            let (l, r) = (index + 1, node.index);
            let in_l = crossed & self.below[l as usize] != 0;
            let in_r = crossed & self.below[r as usize] != 0;
            let (first, second) = match (in_l, in_r) {
                (true, true) => {
                    let hl = nodes[l as usize].hit(origin, inv_dir, t_min, t_max, class);
                    let hr = nodes[r as usize].hit(origin, inv_dir, t_min, t_max, class);
                    match (hl, hr) {
                        (Some(a), Some(b)) if a <= b => (l, Some(r)),
                        (Some(_), Some(_)) => (r, Some(l)),
                        (Some(_), None) => (l, None),
                        (None, Some(_)) => (r, None),
                        (None, None) => continue,
                    }
                }
                (true, false) => (l, None),
                (false, true) => (r, None),
                (false, false) => continue,
            };
            if let Some(second) = second {
                stack[sp] = second;
                sp += 1;
            }
            stack[sp] = first;
            sp += 1;
        }
        t_max
    }
}

/// Whether the CPU has AVX2 (for [`SmallTree::crossed`]).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`crossings`] with AVX2 written out, a group's four lanes in one
/// register: each lane's answer from the same operations in the same order
/// (`lo(a, b)`, `b < a ? b : a`, is `vminpd(b, a)`, whose first operand is
/// taken where it is smaller; `hi` likewise `vmaxpd`), so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn crossings_avx2<const PARALLEL: bool>(
    groups: &[LeafGroup],
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
) -> u32 {
    use std::arch::x86_64::*;
    let o = origin.to_array().map(|x| _mm256_set1_pd(x));
    let inv = inv_dir.to_array().map(|x| _mm256_set1_pd(x));
    let neg_inv = inv_dir.to_array().map(|x| _mm256_set1_pd(-x));
    let (t_min, t_max) = (_mm256_set1_pd(t_min), _mm256_set1_pd(t_max));
    let mut crossed = 0;
    for (g, group) in groups.iter().enumerate() {
        let (mut near, mut far) = (t_min, t_max);
        for axis in 0..3 {
            // SAFETY: each row is four f64.
            let (min, max) = unsafe {
                (
                    _mm256_loadu_pd(group.min[axis].as_ptr()),
                    _mm256_loadu_pd(group.max[axis].as_ptr()),
                )
            };
            let mut t0 = _mm256_mul_pd(_mm256_sub_pd(min, o[axis]), inv[axis]);
            let mut t1 = _mm256_mul_pd(_mm256_sub_pd(max, o[axis]), inv[axis]);
            if PARALLEL {
                t0 = _mm256_blendv_pd(t0, inv[axis], _mm256_cmp_pd::<_CMP_UNORD_Q>(t0, t0));
                t1 = _mm256_blendv_pd(t1, neg_inv[axis], _mm256_cmp_pd::<_CMP_UNORD_Q>(t1, t1));
            }
            let (a, b) = (_mm256_min_pd(t1, t0), _mm256_max_pd(t1, t0));
            (near, far) = if axis == 0 {
                (a, b)
            } else {
                (_mm256_max_pd(a, near), _mm256_min_pd(b, far))
            };
        }
        near = _mm256_max_pd(t_min, near);
        far = _mm256_min_pd(t_max, far);
        let mask = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(near, far)) as u32;
        crossed |= mask << (g * LANES);
    }
    crossed
}

/// The boxes of `groups` that the ray crosses within `t_min..=t_max`, as
/// bits, lane `l` of group `g` at bit `g·LANES + l`.
#[inline(always)]
fn crossings<const PARALLEL: bool>(
    groups: &[LeafGroup],
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
) -> u32 {
    let mut crossed = 0;
    for (g, group) in groups.iter().enumerate() {
        crossed |= group_crossings::<PARALLEL>(group, origin, inv_dir, t_min, t_max) << (g * LANES);
    }
    crossed
}

/// Which boxes of a group the ray crosses within `t_min..=t_max`, as bits:
/// per lane the arithmetic of [`slab_entry`] (`PARALLEL` false) or
/// [`slab_entry_parallel`], in the same order, so each lane's answer is
/// that of [`Node::hit`].
#[inline(always)]
fn group_crossings<const PARALLEL: bool>(
    group: &LeafGroup,
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
) -> u32 {
    let lo = |a: f64, b: f64| if b < a { b } else { a };
    let hi = |a: f64, b: f64| if b > a { b } else { a };
    let or = |t: f64, v: f64| if PARALLEL && t.is_nan() { v } else { t };
    let o = origin.to_array();
    let inv = inv_dir.to_array();
    let mut near = [0.0; LANES];
    let mut far = [0.0; LANES];
    for axis in 0..3 {
        for l in 0..LANES {
            let t0 = or((group.min[axis][l] - o[axis]) * inv[axis], inv[axis]);
            let t1 = or((group.max[axis][l] - o[axis]) * inv[axis], -inv[axis]);
            let (a, b) = (lo(t0, t1), hi(t0, t1));
            if axis == 0 {
                (near[l], far[l]) = (a, b);
            } else {
                (near[l], far[l]) = (hi(near[l], a), lo(far[l], b));
            }
        }
    }
    let mut mask = 0;
    for l in 0..LANES {
        mask |= ((hi(near[l], t_min) <= lo(far[l], t_max)) as u32) << l;
    }
    mask
}

/// The deepest level of a built tree (the root is level 0).
fn tree_depth(nodes: &[Node]) -> usize {
    let mut deepest = 0;
    let mut todo = Vec::new();
    if !nodes.is_empty() {
        todo.push((0usize, 0usize));
    }
    while let Some((i, d)) = todo.pop() {
        deepest = deepest.max(d);
        let n = &nodes[i];
        if n.count == 0 {
            todo.push((i + 1, d + 1));
            todo.push((n.index as usize, d + 1));
        }
    }
    deepest
}

/// The box of a set of items and the box of their (doubled) centroids.
#[derive(Clone, Copy)]
struct Extent {
    min: Vec3A,
    max: Vec3A,
    cmin: Vec3A,
    cmax: Vec3A,
}

const EMPTY_EXTENT: Extent = Extent {
    min: Vec3A::INFINITY,
    max: Vec3A::NEG_INFINITY,
    cmin: Vec3A::INFINITY,
    cmax: Vec3A::NEG_INFINITY,
};

impl Extent {
    fn of(refs: &[PrimRef]) -> Extent {
        refs.iter().fold(EMPTY_EXTENT, |e, r| e.add(r))
    }

    #[inline]
    fn add(self, r: &PrimRef) -> Extent {
        let c = r.centroid2();
        Extent {
            min: self.min.min(r.min),
            max: self.max.max(r.max),
            cmin: self.cmin.min(c),
            cmax: self.cmax.max(c),
        }
    }

    fn union(self, o: &Extent) -> Extent {
        Extent {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
            cmin: self.cmin.min(o.cmin),
            cmax: self.cmax.max(o.cmax),
        }
    }
}

/// The items of a subtree: boxes and original indices, permuted together.
struct Items<'a> {
    refs: &'a mut [PrimRef],
    ids: &'a mut [u32],
}

impl<'a> Items<'a> {
    fn split_at(self, mid: usize) -> (Items<'a>, Items<'a>) {
        let (lr, rr) = self.refs.split_at_mut(mid);
        let (li, ri) = self.ids.split_at_mut(mid);
        (Items { refs: lr, ids: li }, Items { refs: rr, ids: ri })
    }

    fn halves(&self) -> (usize, Extent, Extent) {
        let mid = self.refs.len() / 2;
        (
            mid,
            Extent::of(&self.refs[..mid]),
            Extent::of(&self.refs[mid..]),
        )
    }
}

/// Subtrees at least this large build their two halves in parallel.
const PARALLEL_ITEMS: usize = 16 * 1024;

/// Builds the subtree over `items` (slots `offset..`) into `nodes`, with
/// the subtree's node indices counted from `base`; its root is the first
/// node it pushes.
fn build_node(
    mut items: Items,
    ext: Extent,
    offset: u32,
    depth: usize,
    base: u32,
    rule: LeafRule,
    nodes: &mut Vec<Node>,
) {
    let index = nodes.len();
    let n = items.refs.len();
    nodes.push(Node {
        min: ext.min.to_array(),
        index: offset,
        max: ext.max.to_array(),
        count: n as u32,
    });
    if n <= rule.min || depth >= MAX_DEPTH {
        return;
    }
    let extent = ext.cmax - ext.cmin;
    let axis = max_axis(extent);
    let (mid, left, right) = if extent[axis] > 0.0 && extent[axis].is_finite() {
        match sah_split(
            &mut items,
            axis,
            ext.cmin[axis],
            extent[axis],
            half_area(ext.min, ext.max),
            rule.traversal_cost,
        ) {
            Some(split) => split,
            None => return,
        }
    } else if n <= MAX_LEAF {
        return;
    } else {
        // Coincident centroids: split by count to bound the leaf size.
        items.halves()
    };
    let (litems, ritems) = items.split_at(mid);
    let roffset = offset + mid as u32;
    let right_index = if n >= PARALLEL_ITEMS {
        // Build the right half into its own array, then append it with its
        // interior links moved to their final place.
        let mut right_nodes = Vec::new();
        rayon::join(
            || build_node(litems, left, offset, depth + 1, base, rule, nodes),
            || build_node(ritems, right, roffset, depth + 1, 0, rule, &mut right_nodes),
        );
        let shift = base + nodes.len() as u32;
        nodes.extend(right_nodes.into_iter().map(|mut node| {
            if node.count == 0 {
                node.index += shift;
            }
            node
        }));
        shift
    } else {
        build_node(litems, left, offset, depth + 1, base, rule, nodes);
        let r = base + nodes.len() as u32;
        build_node(ritems, right, roffset, depth + 1, base, rule, nodes);
        r
    };
    let node = &mut nodes[index];
    node.index = right_index;
    node.count = 0;
}

/// Partitions the items at the cheapest bin boundary along `axis`; returns
/// the size of the left part and the extents of both parts, or `None` when
/// a leaf is cheaper.
fn sah_split(
    items: &mut Items,
    axis: usize,
    cmin: f32,
    extent: f32,
    area: f32,
    traversal_cost: f32,
) -> Option<(usize, Extent, Extent)> {
    let n = items.refs.len();
    // Small nodes need fewer bins, and a node's fixed cost dominates there.
    let bins_used = n.clamp(4, BINS);
    let scale = bins_used as f32 / extent;
    let bin_of = |r: &PrimRef| (((r.centroid2()[axis] - cmin) * scale) as usize).min(bins_used - 1);
    let mut bins = [EMPTY_EXTENT; BINS];
    let mut counts = [0u32; BINS];
    for r in items.refs.iter() {
        let b = bin_of(r);
        bins[b] = bins[b].add(r);
        counts[b] += 1;
    }
    // Sweep from the right, then from the left, accumulating area × count.
    let mut right_cost = [0.0f32; BINS];
    let (mut acc, mut count) = (EMPTY_EXTENT, 0u32);
    for i in (1..bins_used).rev() {
        acc = acc.union(&bins[i]);
        count += counts[i];
        right_cost[i] = half_area(acc.min, acc.max) * count as f32;
    }
    let (mut acc, mut count) = (EMPTY_EXTENT, 0u32);
    let mut best = (f32::INFINITY, 0);
    for i in 0..bins_used - 1 {
        acc = acc.union(&bins[i]);
        count += counts[i];
        if count == 0 || count as usize == n {
            continue;
        }
        let cost = half_area(acc.min, acc.max) * count as f32 + right_cost[i + 1];
        if cost < best.0 {
            best = (cost, i);
        }
    }
    let split_cost = traversal_cost + best.0 / area.max(f32::MIN_POSITIVE);
    if best.0.is_infinite() || (n <= MAX_LEAF && split_cost >= n as f32) {
        return (n > MAX_LEAF).then(|| items.halves());
    }
    let mut mid = 0;
    for i in 0..n {
        if bin_of(&items.refs[i]) <= best.1 {
            items.refs.swap(i, mid);
            items.ids.swap(i, mid);
            mid += 1;
        }
    }
    let left = bins[..=best.1].iter().fold(EMPTY_EXTENT, |a, b| a.union(b));
    let right = bins[best.1 + 1..bins_used]
        .iter()
        .fold(EMPTY_EXTENT, |a, b| a.union(b));
    Some((mid, left, right))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Lcg;

    fn random_boxes(rng: &mut Lcg, n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|_| {
                let c = rng.vec(-10.0, 10.0);
                Aabb::new(c, c + rng.vec(0.0, 1.5))
            })
            .collect()
    }

    #[test]
    fn traversal_visits_exactly_the_boxes_the_ray_crosses() {
        let mut rng = Lcg(7);
        let boxes = random_boxes(&mut rng, 500);
        let (bvh, order) = Bvh::build(&boxes);
        let mut seen_all = vec![false; boxes.len()];
        for k in order.iter() {
            seen_all[*k as usize] = true;
        }
        assert!(seen_all.iter().all(|&s| s), "order is a permutation");
        for _ in 0..300 {
            let o = rng.vec(-15.0, 15.0);
            let d = (rng.vec(-1.0, 1.0)).normalize();
            let inv = d.recip();
            let mut visited = vec![false; boxes.len()];
            bvh.traverse(o, inv, 0.0, f64::INFINITY, |first, count, t| {
                for s in first..first + count {
                    visited[order[s as usize] as usize] = true;
                }
                t
            });
            for (i, b) in boxes.iter().enumerate() {
                if b.hit(o, inv, 0.0, f64::INFINITY).is_some() {
                    assert!(visited[i], "box {i} crossed but not visited");
                }
            }
        }
    }

    /// The two-leaf path visits what the stack traversal visits, in the
    /// same order with the same interval ends, also where a visit cuts the
    /// interval short (a hit) or ends the traversal (a shadow blocker).
    #[test]
    fn pair_traversal_matches_the_stack_traversal() {
        let mut rng = Lcg(11);
        let mut pairs = 0;
        for k in 0..2000 {
            let mut boxes = random_boxes(&mut rng, 2);
            if k % 5 == 0 {
                // Touching and overlapping boxes: equal entry distances.
                boxes[1] = Aabb::new(boxes[0].max - DVec3::splat(0.5), boxes[0].max + DVec3::ONE);
            }
            let (bvh, _) = Bvh::build_objects(&boxes);
            if bvh.nodes.len() != 3 {
                continue;
            }
            pairs += 1;
            let o = rng.vec(-15.0, 15.0);
            let aim = boxes[k % 2].min + rng.vec(0.0, 1.5);
            let d = (aim - o).normalize();
            let inv = d.recip();
            if !finite_ray(o, inv) {
                continue;
            }
            let t_max = if k % 3 == 0 { 30.0 } else { f64::INFINITY };
            let cut = rng.range(0.0, 40.0);
            let run = |pair: bool| {
                let mut calls = Vec::new();
                let visit = |first: u32, count: u32, t: f64| {
                    calls.push((first, count, t));
                    match k % 4 {
                        0 => t,
                        1 => f64::NEG_INFINITY,
                        _ => t.min(cut),
                    }
                };
                let end = if pair {
                    bvh.traverse_pair(o, inv, 0.0, t_max, visit)
                } else {
                    bvh.traverse_with::<4>(o, inv, 0.0, t_max, RayClass::Finite, visit)
                };
                (calls, end)
            };
            assert_eq!(run(true), run(false), "case {k}");
        }
        assert!(pairs > 1000);
    }

    /// A flat leaf box (a face in an axis plane) and a ray parallel to it,
    /// in its plane, on its parent's side: the leaf test alone crosses the
    /// flat box, which the tree never reaches, so a tree with a flat leaf
    /// traverses such rays node by node.
    #[test]
    fn small_tree_with_a_flat_leaf_takes_the_tree_for_parallel_rays() {
        let unit = |x0: f64, x1: f64| Aabb::new(DVec3::new(x0, 0.0, 0.0), DVec3::new(x1, 1.0, 1.0));
        let boxes = [
            unit(0.0, 0.0),
            unit(0.0, 0.5),
            unit(10.0, 11.0),
            unit(12.0, 13.0),
        ];
        let (bvh, _) = Bvh::build_objects(&boxes);
        let small = bvh.small.as_ref().expect("four leaves");
        assert!(small.flat);
        let (o, inv) = (
            DVec3::new(0.0, 0.5, -5.0),
            DVec3::new(0.0, 0.0, 1.0).recip(),
        );
        assert_eq!(ray_class(o, inv), RayClass::Parallel);
        assert_ne!(small.crossed::<true>(o, inv, 0.0, f64::INFINITY), 0);
        let run = |tree: bool| {
            let mut calls = Vec::new();
            let visit = |first: u32, count: u32, t: f64| {
                calls.push((first, count));
                t
            };
            if tree {
                bvh.traverse_with::<8>(o, inv, 0.0, f64::INFINITY, RayClass::Parallel, visit);
            } else {
                bvh.traverse(o, inv, 0.0, f64::INFINITY, visit);
            }
            calls
        };
        assert_eq!(run(false), run(true));
    }

    /// The leaf-by-leaf traversal of trees of 3 to 16 leaves visits what
    /// the stack traversal visits, in the same order with the same interval
    /// ends, for rays with finite and with infinite `inv_dir` components
    /// (from origins on the boxes' planes, where `0·∞` is NaN), also where a
    /// visit cuts the interval short or ends the traversal; rays crossing
    /// several leaves' boxes are met often.
    #[test]
    fn small_tree_traversal_matches_the_stack_traversal() {
        let mut rng = Lcg(17);
        let grid = |rng: &mut Lcg| (rng.range(-6.0, 6.0)).round();
        let (mut trees, mut single, mut several, mut parallel) = (0, 0, 0, 0);
        for k in 0..6000 {
            let n = 3 + k % 14;
            let mut boxes = random_boxes(&mut rng, n);
            if k % 2 == 0 {
                // Crowded: most rays cross several boxes.
                for b in &mut boxes {
                    let c = rng.vec(-1.5, 1.5);
                    *b = Aabb::new(c, c + rng.vec(0.5, 2.0));
                }
            }
            if k % 5 == 0 {
                // Touching and overlapping boxes: equal entry distances.
                boxes[1] = Aabb::new(boxes[0].max - DVec3::splat(0.5), boxes[0].max + DVec3::ONE);
            }
            if k % 7 == 0 {
                // Boxes on a grid and rays along its planes.
                for b in &mut boxes {
                    let c = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
                    *b = Aabb::new(c, c + DVec3::new(1.0, 2.0, 1.0));
                }
            }
            let (bvh, _) = if k % 3 == 0 {
                Bvh::build(&boxes)
            } else {
                Bvh::build_objects(&boxes)
            };
            let Some(small) = &bvh.small else {
                continue;
            };
            trees += 1;
            let (o, d) = if k % 7 == 0 {
                let o = DVec3::new(grid(&mut rng), grid(&mut rng), -9.0);
                let mut d = DVec3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), 1.0);
                d.x = if k % 2 == 0 { 0.0 } else { -0.0 };
                if k % 4 == 0 {
                    d.y = 0.0;
                }
                (o, d.normalize())
            } else {
                let o = rng.vec(-15.0, 15.0);
                let aim = if k % 2 == 0 {
                    rng.vec(-1.0, 1.0)
                } else {
                    boxes[k % boxes.len()].min + rng.vec(0.0, 1.5)
                };
                (o, (aim - o).normalize())
            };
            let inv = d.recip();
            let class = ray_class(o, inv);
            if class == RayClass::Other {
                continue;
            }
            parallel += (class == RayClass::Parallel) as u32;
            let t_max = if k % 3 == 0 { 30.0 } else { f64::INFINITY };
            let cut = rng.range(0.0, 40.0);
            let run = |leaves: bool| {
                let mut calls = Vec::new();
                let visit = |first: u32, count: u32, t: f64| {
                    calls.push((first, count, t.to_bits()));
                    match k % 4 {
                        0 => t,
                        1 => f64::NEG_INFINITY,
                        _ => t.min(cut),
                    }
                };
                let end = match (leaves, class) {
                    (true, RayClass::Parallel) => {
                        small.traverse::<true>(&bvh.nodes, o, inv, 0.0, t_max, visit)
                    }
                    (true, _) => small.traverse::<false>(&bvh.nodes, o, inv, 0.0, t_max, visit),
                    (false, _) => bvh.traverse_with::<24>(o, inv, 0.0, t_max, class, visit),
                };
                (calls, end.to_bits())
            };
            let (calls, end) = run(true);
            assert_eq!((calls, end), run(false), "case {k}");
            #[cfg(target_arch = "x86_64")]
            if small.avx2 {
                let groups = &small.groups[..small.used];
                // SAFETY: the CPU has AVX2.
                let (portable, avx2) = unsafe {
                    match class {
                        RayClass::Parallel => (
                            crossings::<true>(groups, o, inv, 0.0, t_max),
                            crossings_avx2::<true>(groups, o, inv, 0.0, t_max),
                        ),
                        _ => (
                            crossings::<false>(groups, o, inv, 0.0, t_max),
                            crossings_avx2::<false>(groups, o, inv, 0.0, t_max),
                        ),
                    }
                };
                assert_eq!(portable, avx2, "case {k}");
            }
            let mut crossed = 0;
            bvh.traverse_with::<24>(o, inv, 0.0, t_max, class, |_, _, t| {
                crossed += 1;
                t
            });
            single += (crossed == 1) as u32;
            several += (crossed > 1) as u32;
        }
        assert!(
            trees > 5000 && single > 1000 && several > 500 && parallel > 300,
            "{trees} {single} {several} {parallel}"
        );
    }

    /// Rays parallel to axis planes (infinite `inv_dir` components) from
    /// origins on the boxes' planes, where `0·∞` is NaN: the class's test
    /// gives the entry parameter of the NaN-aware rule, bit for bit, and
    /// the NaN case is met.
    #[test]
    fn parallel_rays_enter_boxes_as_the_nan_aware_rule_says() {
        let mut rng = Lcg(23);
        let grid = |rng: &mut Lcg| (rng.range(-3.0, 3.0)).round();
        let (mut nan, mut hits, mut misses) = (0, 0, 0);
        for k in 0..20000 {
            let a = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
            let b = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng));
            let node = Node {
                min: [
                    a.x.min(b.x) as f32,
                    a.y.min(b.y) as f32,
                    a.z.min(b.z) as f32,
                ],
                index: 0,
                max: [
                    a.x.max(b.x) as f32,
                    a.y.max(b.y) as f32,
                    a.z.max(b.z) as f32,
                ],
                count: 1,
            };
            let o = DVec3::new(grid(&mut rng), grid(&mut rng), grid(&mut rng) - 7.0);
            let aim = a + (b - a) * rng.next_f64();
            let mut d = (aim - o).normalize();
            // One or two components zero, of either sign.
            let zero = if k % 2 == 0 { 0.0 } else { -0.0 };
            d.x = zero;
            if k % 3 == 0 {
                d.y = -zero;
            }
            let d = d.normalize();
            let inv = d.recip();
            assert_eq!(ray_class(o, inv), RayClass::Parallel);
            let (t_min, t_max) = if k % 4 == 0 {
                (0.0, 4.0)
            } else {
                (1e-6, f64::INFINITY)
            };
            let want = node.hit_nan_aware(o, inv, t_min, t_max);
            let got = node.hit(o, inv, t_min, t_max, RayClass::Parallel);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "case {k}");
            let min = DVec3::new(node.min[0] as f64, node.min[1] as f64, node.min[2] as f64);
            let max = DVec3::new(node.max[0] as f64, node.max[1] as f64, node.max[2] as f64);
            nan += ((min - o) * inv).is_nan() as u32 | ((max - o) * inv).is_nan() as u32;
            hits += want.is_some() as u32;
            misses += want.is_none() as u32;
        }
        assert!(
            nan > 2000 && hits > 1000 && misses > 1000,
            "{nan} {hits} {misses}"
        );
    }

    #[test]
    fn ray_classes_as_the_components_say() {
        let values = [0.0, -0.0, 1.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        for &a in &values {
            for &b in &values {
                let o = DVec3::new(1.0, a, 2.0);
                let inv = DVec3::new(b, 3.0, -1.0);
                let numbers = inv.cmpne(DVec3::ZERO).all() && !inv.is_nan();
                let expect = if !(o.is_finite() && numbers) {
                    RayClass::Other
                } else if inv.is_finite() {
                    RayClass::Finite
                } else {
                    RayClass::Parallel
                };
                assert_eq!(ray_class(o, inv), expect, "{a} {b}");
            }
        }
    }

    #[test]
    fn finite_ray_as_the_components_say() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-310,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &a in &values {
            for &b in &values {
                let o = DVec3::new(1.0, a, 2.0);
                let inv = DVec3::new(b, 3.0, -1.0);
                let expect = o.is_finite() && inv.is_finite() && inv.cmpne(DVec3::ZERO).all();
                assert_eq!(finite_ray(o, inv), expect, "{a} {b}");
            }
        }
    }

    #[test]
    fn coincident_items_still_give_small_leaves() {
        let boxes = vec![Aabb::new(DVec3::ZERO, DVec3::ONE); 1000];
        let (bvh, _) = Bvh::build(&boxes);
        assert!(bvh.nodes.iter().all(|n| n.count as usize <= MAX_LEAF));
        assert_eq!(
            bvh.nodes.iter().map(|n| n.count as usize).sum::<usize>(),
            1000
        );
    }

    #[test]
    fn separated_objects_get_leaves_of_one() {
        // camera_blur's sphere, box and cylinder.
        let boxes = [
            Aabb::new(DVec3::new(-1.0, 0.0, -1.0), DVec3::new(1.0, 2.0, 1.0)),
            Aabb::new(DVec3::new(2.0, 0.0, 3.0), DVec3::new(3.0, 3.0, 4.0)),
            Aabb::new(DVec3::new(-2.4, 0.0, -3.4), DVec3::new(-1.6, 2.0, -2.6)),
        ];
        let (objects, _) = Bvh::build_objects(&boxes);
        assert!(objects.nodes.iter().all(|n| n.count <= 1));
        let (faces, _) = Bvh::build(&boxes);
        assert!(faces.nodes.iter().any(|n| n.count >= 2));
    }

    #[test]
    fn empty_bvh_visits_nothing() {
        let (bvh, order) = Bvh::build(&[]);
        assert!(order.is_empty() && bvh.is_empty());
        let t = bvh.traverse(DVec3::ZERO, DVec3::ONE, 0.0, 5.0, |_, _, _| unreachable!());
        assert_eq!(t, 5.0);
    }
}
