//! Pattern and pigment functions and functions.inc internals, parsed by
//! `sdl` with the renderer's evaluator installed (as the `strahl` binary
//! does). Expected values were printed by POV-Ray 3.7 (`#debug` at 1x1).

use sdl::{parse_str, ParseOptions};

fn debug(src: &str) -> String {
    render::pattern_fn::install();
    match parse_str("t.pov", src, &ParseOptions::default()) {
        Ok(p) => p.debug_output.concat(),
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    }
}

fn floats(src: &str) -> Vec<f64> {
    debug(src)
        .split([' ', '\n', ','])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= tol * w.abs().max(1.0),
            "{got:?} != {want:?}"
        );
    }
}

const PIGMENT_FN: &str = "#declare P = function { pigment { gradient x color_map \
    { [0 rgb <1,0,0>] [1 rgbft <0,0.5,1,0.3,0.6>] } } }\n";

#[test]
fn pattern_functions_give_the_map_value() {
    let got = floats(
        "#declare Fc = function { pattern { checker } }
         #declare Fh = function { pattern { hexagon } }
         #declare Fg = function { pattern { gradient x scale 0.3 turbulence 0.3 } }
         #declare Fw = function { pattern { wood } }
         #declare Fa = function { pattern { agate } }
         #declare Fm = function { pattern { marble frequency 3 } }
         #debug concat(str(Fc(1.5,0.5,0.5),0,10), \" \", str(Fh(1.5,0.5,0.5),0,10), \" \")
         #debug concat(str(Fg(0.3,0.1,0.2),0,10), \" \", str(Fw(0.3,0.7,0.2),0,10), \" \")
         #debug concat(str(Fa(0.3,0.7,0.2),0,10), \" \", str(Fm(0.3,0.7,0.2),0,10), \" \")
         #declare G = function { Fa(x, y, z) + 1 }
         #debug str(G(0.3,0.7,0.2),0,10)",
    );
    assert_close(
        &got,
        &[
            1.0,
            2.0,
            0.931448029,
            0.4768453788,
            0.8996134818,
            0.2,
            1.8996134818,
        ],
        1e-8,
    );
}

#[test]
fn pigment_functions_give_colours_and_components() {
    let got = floats(&format!(
        "{PIGMENT_FN}
         #declare F = function {{ P(x,y,z).red + P(x,y,z).transmit * 10 }}
         #declare G = function {{ P(x,y,z).grey + P(x,y,z).t }}
         #declare C = P(0.25, 0, 0);
         #debug concat(vstr(5, C, \",\", 0, 10), \" \")
         #debug concat(str(F(0.25,0,0),0,10), \" \", str(G(0.25,0,0),0,10), \" \")
         #debug str(P(0.25,0,0).v, 0, 10)"
    ));
    // POV-Ray keeps filter and transmit in single precision (0.0750000030).
    assert_close(
        &got,
        &[0.75, 0.125, 0.25, 0.075, 0.15, 2.25, 0.399875, 0.125],
        1e-7,
    );
}

#[test]
fn a_pigment_function_needs_a_component_in_a_function() {
    render::pattern_fn::install();
    let src = format!("{PIGMENT_FN}#declare F = function {{ P(x,y,z) }}");
    let f = parse_str("t.pov", &src, &ParseOptions::default()).unwrap_err();
    assert!(f.error.message.contains("component"), "{}", f.error.message);
}

#[test]
fn an_unsupported_internal_warns_where_the_scene_calls_it() {
    let dir = std::env::temp_dir().join(format!("strahl-fn-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A stand-in for POV-Ray's functions.inc: declarations alone are quiet.
    // Every number of 3.7's functions.inc is modelled now, so the warning
    // is shown with a number strahl does not know.
    std::fs::write(
        dir.join("functions.inc"),
        "#declare f_future = function { internal(200) }\n\
         #declare f_spiral = function { internal(64) }\n",
    )
    .unwrap();
    let scene = dir.join("t.pov");
    std::fs::write(
        &scene,
        "#include \"functions.inc\"\n\
         #declare F = function { f_future(x, y, z, 1) }\n\
         #declare G = function { f_future(x, y, z, 1) + 1 }\n",
    )
    .unwrap();
    let parsed = sdl::parse_file(&scene, &ParseOptions::default()).expect("parses");
    let warnings: Vec<String> = parsed
        .warnings
        .iter()
        .map(|w| parsed.sources.location(w.span) + ": " + &w.message)
        .filter(|w| w.contains("internal"))
        .collect();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("t.pov:2:"), "{warnings:?}");
}
