//! The renderer: takes a `scene::Scene` and options, returns pixels.
//!
//! `geometry` (shapes, CSG, BVH) answers ray queries against the prepared
//! scene; `trace` shades hits recursively; `film` turns samples into
//! anti-aliased pixels and `output` writes image files.

pub mod accel;
pub mod atmosphere;
pub mod blob_texture;
pub mod camera;
pub mod film;
pub mod focal_blur;
pub mod geometry;
pub mod math;
pub mod media;
pub mod output;
pub mod pattern_fn;
pub mod radiosity;
pub mod shape;
pub mod texture;
pub mod trace;

pub use film::{AntiAlias, Film, Window};
pub use trace::{TraceOptions, Tracer};

/// Everything the command line decides about a render.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    pub window: Option<Window>,
    pub antialias: Option<AntiAlias>,
    pub trace: TraceOptions,
}

/// Renders a scene.
pub fn render(scene: &scene::Scene, opts: &RenderOptions, progress: &(dyn Fn(u64) + Sync)) -> Film {
    let tracer = Tracer::new(scene, opts.width, opts.height, &opts.trace);
    let window = opts.window.unwrap_or(Window {
        x0: 0,
        y0: 0,
        x1: opts.width,
        y1: opts.height,
    });
    film::render(
        &tracer,
        opts.width,
        opts.height,
        window,
        opts.antialias,
        progress,
    )
}
