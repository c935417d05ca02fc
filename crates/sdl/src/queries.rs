//! Geometry queries for `trace()`, `inside()`, `min_extent()` and
//! `max_extent()`, answered by the renderer's geometry when the caller
//! supplies it.
//!
//! ```pov
//! #declare P = trace(Obj, <0, 10, 0>, -y, N);   // hit point, normal in N
//! #if (inside(Obj, <0, 1, 0>)) ... #end
//! ```
//!
//! `sdl` must not depend on `render`, yet these functions need the exact
//! intersection code of every shape (meshes, isosurfaces, text, CSG). So the
//! caller (the `strahl` binary) hands in a [`SceneQueries`] built on
//! `render`, and the parser asks it. Without one, the analytic shapes of
//! `crate::bounds` answer, which covers the common primitives.
//!
//! An object is prepared once per declared value: scenes call `trace` in
//! loops (thousands of times on one mesh), so the parser caches the
//! prepared form by the identity of the object value.

use std::sync::Arc;

use scene::DVec3;

/// Prepares objects for repeated queries. Implemented by the caller over
/// the renderer's geometry; `Send + Sync`: the parser's state, options
/// included, is freed on a thread of its own.
pub trait SceneQueries: Send + Sync {
    /// Builds the query structure for one object (world space, transforms
    /// already folded in, as `scene::Object` holds them).
    fn prepare(&self, object: &scene::Object) -> Box<dyn PreparedObject>;
}

/// One object ready for queries. Points and directions are in world space.
pub trait PreparedObject {
    /// The first hit of the ray `origin + t * dir`, `t > 0`, with the unit
    /// surface normal there; `dir` need not be unit length.
    fn trace(&self, origin: DVec3, dir: DVec3) -> Option<(DVec3, DVec3)>;
    /// Whether the point is inside the solid.
    fn inside(&self, p: DVec3) -> bool;
    /// The bounding box; `None` for an unbounded object.
    fn bounds(&self) -> Option<(DVec3, DVec3)>;
}

/// The caller-supplied geometry of `ParseOptions::geometry`.
#[derive(Clone)]
pub struct Geometry(pub Arc<dyn SceneQueries>);

impl std::fmt::Debug for Geometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Geometry(..)")
    }
}
