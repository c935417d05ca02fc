//! Shadow rays through many transparent surfaces, parsed by `sdl` and
//! rendered by `render` as the `strahl` binary does. Expected values were
//! measured with POV-Ray 3.7 (`+FN16 File_Gamma=1.0`, 8x8 renders).

use sdl::{parse_str, ParseOptions};

/// The linear colour at the centre of an 8x8 render of a white floor lit
/// straight from above, through `n` horizontal planes between the light
/// and the floor, each filtering with `filter`.
fn floor_through_planes(n: u32, filter: &str, opaque_above: bool) -> [f32; 3] {
    let src = format!(
        "#version 3.7;
         global_settings {{ assumed_gamma 1 max_trace_level 5 }}
         camera {{ location <0,5,-0.01> look_at <0,0,0> angle 30 }}
         light_source {{ <0,50,0> color rgb 1 }}
         plane {{ y, 0 pigment {{ rgb 1 }} finish {{ ambient 0 diffuse 1 }} }}
         #for (I, 0, {n} - 1)
           plane {{ y, 10 + I*0.1 hollow pigment {{ rgbf {filter} }}
                    finish {{ ambient 0 diffuse 0 }} }}
         #end
         {}",
        if opaque_above {
            "plane { y, 45 pigment { rgb 1 } }"
        } else {
            ""
        }
    );
    let parsed = match parse_str("planes.pov", &src, &ParseOptions::default()) {
        Ok(p) => p,
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    };
    let opts = render::RenderOptions {
        width: 8,
        height: 8,
        window: None,
        antialias: None,
        trace: Default::default(),
    };
    let film = render::render(&parsed.scene, &opts, &|_| {});
    let c = film.pixels[4 * 8 + 4];
    [c[0], c[1], c[2]]
}

#[test]
fn shadow_rays_filter_through_any_number_of_surfaces() {
    // POV-Ray: 200 planes of filter <1,0.99,0.98> give <1, 0.134, 0.0176>
    // (65534, 8780, 1153 of 65535): every plane filters, not only the
    // first 64 (which would leave 0.99^64 = 0.526).
    let c = floor_through_planes(200, "<1,0.99,0.98,1>", false);
    let want = [1.0, 0.99f32.powi(200), 0.98f32.powi(200)];
    for k in 0..3 {
        assert!((c[k] - want[k]).abs() < 2e-3, "{c:?} != {want:?}");
    }
    // An opaque plane beyond them blocks the light.
    assert_eq!(floor_through_planes(200, "<1,0.99,0.98,1>", true), [0.0; 3]);
}
