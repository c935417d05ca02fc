//! End-to-end checks of the renderer on scenes built directly as data.

use glam::DVec3;
use render::{AntiAlias, RenderOptions, TraceOptions};
use scene::{
    Color, Finish, LightSource, Object, Pigment, PlainTexture, Scene, Shape, Span, Texture,
};

fn textured(shape: Shape, color: Color, finish: Finish) -> Object {
    let mut o = Object::new(shape, Span::default());
    o.texture = Some(Texture::Plain(Box::new(PlainTexture {
        pigment: Pigment::solid(color),
        normal: None,
        finish: finish.into(),
    })));
    o
}

fn test_scene() -> Scene {
    let mut s = Scene::default();
    s.camera.location = DVec3::new(0.0, 1.0, -5.0);
    s.lights.push(LightSource {
        location: DVec3::new(-5.0, 8.0, -6.0),
        ..Default::default()
    });
    s.objects.push(textured(
        Shape::Sphere {
            center: DVec3::new(0.0, 1.0, 0.0),
            radius: 1.0,
        },
        Color::rgb(0.9, 0.2, 0.1),
        Finish {
            phong: 0.8,
            ..Default::default()
        },
    ));
    s.objects.push(textured(
        Shape::Plane {
            normal: DVec3::Y,
            distance: 0.0,
        },
        Color::gray(0.8),
        Finish::default(),
    ));
    s
}

fn opts(aa: Option<AntiAlias>) -> RenderOptions {
    RenderOptions {
        width: 64,
        height: 48,
        window: None,
        antialias: aa,
        trace: TraceOptions::default(),
    }
}

#[test]
fn sphere_is_red_and_background_black() {
    let film = render::render(&test_scene(), &opts(None), &|_| {});
    assert_eq!(film.pixels.len(), 64 * 48);
    // The image centre looks at the sphere.
    let c = film.pixels[24 * 64 + 32];
    assert!(
        c[0] > 0.3 && c[0] > 2.0 * c[1] && c[0] > 2.0 * c[2],
        "centre {c:?}"
    );
    // The top row sees the black background.
    let t = film.pixels[2];
    assert!(t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0, "top {t:?}");
}

#[test]
fn output_is_identical_on_any_thread_count() {
    let scene = test_scene();
    let aa = Some(AntiAlias {
        threshold: 0.1,
        method: 1,
        depth: 3,
        jitter: 1.0,
    });
    let render_with = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| render::render(&scene, &opts(aa), &|_| {}))
            .pixels
    };
    assert_eq!(render_with(1), render_with(3));
}
