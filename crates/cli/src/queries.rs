//! The renderer's geometry behind the scene language's `trace()`,
//! `inside()`, `min_extent()` and `max_extent()`: the front end asks
//! through `sdl::queries`, so `sdl` never depends on `render`.

use glam::DVec3;
use render::geometry::{Geometry, RayKind, Scratch, EPSILON};
use render::math::Ray;
use std::cell::RefCell;

pub struct RenderQueries;

impl sdl::queries::SceneQueries for RenderQueries {
    fn prepare(&self, object: &scene::Object) -> Box<dyn sdl::queries::PreparedObject> {
        Box::new(Prepared {
            geometry: Geometry::build(std::slice::from_ref(object)),
            scratch: RefCell::default(),
        })
    }
}

struct Prepared {
    geometry: Geometry,
    scratch: RefCell<Scratch>,
}

impl sdl::queries::PreparedObject for Prepared {
    fn trace(&self, origin: DVec3, dir: DVec3) -> Option<(DVec3, DVec3)> {
        let len = dir.length();
        if !(len > 0.0) {
            return None;
        }
        let ray = Ray::new(origin, dir / len);
        let mut scratch = self.scratch.borrow_mut();
        // trace() sees every object, whatever its no_image/no_shadow flags;
        // no_reflection is the rarest of them.
        self.geometry
            .intersect(
                &ray,
                EPSILON,
                f64::INFINITY,
                RayKind::Secondary,
                &mut scratch,
            )
            .map(|h| (h.point, h.normal))
    }

    fn inside(&self, p: DVec3) -> bool {
        self.geometry.inside(p)
    }

    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let b = self.geometry.bounds();
        (!b.is_empty() && b.min.is_finite() && b.max.is_finite()).then_some((b.min, b.max))
    }
}
