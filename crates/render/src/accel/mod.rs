//! Acceleration structures: a bounding volume hierarchy used both over the
//! scene's top-level objects and inside each mesh.

pub mod bounds;
pub mod bvh;

pub use bvh::Bvh;
