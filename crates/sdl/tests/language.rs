//! The language core: expressions, directives, macros and objects, checked
//! through `#debug` output and the built scene.

use sdl::{parse_str, ParseOptions};

fn debug(src: &str) -> Vec<String> {
    match parse_str("t.pov", src, &ParseOptions::default()) {
        Ok(p) => p.debug_output,
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    }
}

fn one(src: &str) -> String {
    debug(src).concat()
}

#[test]
fn arithmetic_precedence_and_promotion() {
    assert_eq!(one("#debug str(2 + 3 * 4 - -1, 0, 1)"), "15.0");
    assert_eq!(
        one("#declare V = <1,2,3> + 1; #debug vstr(3, V, \",\", 0, 0)"),
        "2,3,4"
    );
    assert_eq!(one("#debug str((1 < 2 ? 5 : 6), 0, 0)"), "5");
    assert_eq!(one("#debug str((1 & 0) | 1, 0, 0)"), "1");
    assert_eq!(one("#debug str(<1,2,3>.y, 0, 0)"), "2");
    assert_eq!(
        one("#declare W = <1,2> + <1,2,3,4>; #debug vstr(4, W, \",\", 0, 0)"),
        "2,4,3,4"
    );
}

#[test]
fn negative_numbers_match_povray() {
    // Results checked against POV-Ray 3.7 `#debug` output: a signed number
    // alone, one that continues an expression, components without commas,
    // one from a macro that ends before the operator, and a negated vector.
    let out = debug(concat!(
        "#macro M() -2 #end\n",
        "#declare V = <-1, -2*3, -4/2+1, - 5>;\n",
        "#debug vstr(4, V, \",\", 0, 0)\n",
        "#declare W = < -1 0 -0.5 >;\n",
        "#debug vstr(3, W, \",\", 0, 1)\n",
        "#declare A = -2 - -3; #declare B = -1.5*-2; #declare C = M()*3; #declare D = -x;\n",
        "#debug concat(str(A,0,0), \" \", str(B,0,0), \" \", str(C,0,0), \" \", vstr(3, D, \",\", 0, 0))\n",
        "#declare E = <1 -2 3>;\n",
        "#debug vstr(2, E, \",\", 0, 0)\n",
        "#declare F = <-2.5e1, -1, -.5>;\n",
        "#debug vstr(3, F, \",\", 0, 1)\n",
    ));
    assert_eq!(
        out,
        [
            "-1,-6,-1,-5",
            "-1.0,-0.5,0.0",
            "1 3 -6 -1,-0,-0",
            "-1,3",
            "-25.0,-1.0,-0.5"
        ]
    );
}

#[test]
fn colour_rules_match_povray() {
    // Results checked against POV-Ray 3.7 `#debug` output.
    assert_eq!(
        one("#declare C = color 0.5; #debug vstr(5, C, \",\", 0, 1)"),
        "0.5,0.5,0.5,0.5,0.5"
    );
    assert_eq!(
        one("#declare C = rgb <1,1,1>*0.5 + 1; #debug vstr(5, C, \",\", 0, 1)"),
        "1.5,1.5,1.5,0.0,0.0"
    );
    assert_eq!(
        one("#declare C = rgb 1 + <1,2,3>; #debug vstr(5, C, \",\", 0, 0)"),
        "2,3,4,0,0"
    );
    assert_eq!(
        one("#declare C = color red 1 green 0.5; #debug vstr(5, C, \",\", 0, 1)"),
        "1.0,0.5,0.0,0.0,0.0"
    );
    assert_eq!(
        one("#declare C = rgbf <1,2,3,4> red 7; #debug vstr(5, C, \",\", 0, 0)"),
        "7,2,3,4,0"
    );
    assert_eq!(
        one("#declare C = rgbt <1,2,3,4>; #debug str(C.transmit, 0, 0)"),
        "4"
    );
    // sRGB colours land in assumed_gamma's space; the first assumed_gamma
    // counts (POV-Ray 3.7: 0.214041 and 0.496227 for srgb 0.5 at 1 and 2.2).
    let srgb = "#declare C = srgb <0.5,0.2,0.9>; #debug vstr(3, C, \",\", 0, 6)";
    assert_eq!(
        one(&format!("global_settings {{ assumed_gamma 1 }} {srgb}")),
        "0.214041,0.033105,0.787412"
    );
    assert_eq!(
        one(&format!(
            "global_settings {{ assumed_gamma 2.2 }} global_settings {{ assumed_gamma 1 }} {srgb}"
        )),
        "0.496227,0.212433,0.897055"
    );
}

#[test]
fn loops_conditionals_and_switch() {
    let src = "#declare I = 0; #while (I < 3) #debug str(I,0,0) #declare I = I + 1; #end
               #for (J, 1, 7, 3) #debug str(J,0,0) #end
               #if (0) #debug \"no\" #elseif (1) #debug \"yes\" #else #debug \"no\" #end
               #switch (2) #case (1) #debug \"a\" #break #range (2, 3) #debug \"b\" #break #else #debug \"c\" #end";
    assert_eq!(one(src), "012147yesb");
}

#[test]
fn macros_locals_and_references() {
    let src = "#declare A = 1;
               #macro Add(P, Q) #declare P = P + Q; #end
               Add(A, 10)
               #macro Sq(X) (X * X) #end
               #local L = 5;
               #macro Fact(N) #if (N <= 1) 1 #else N * Fact(N - 1) #end #end
               #debug concat(str(A,0,0), \" \", str(Sq(3) + 1, 0, 0), \" \", str(Fact(5), 0, 0))";
    assert_eq!(one(src), "11 10 120");
}

#[test]
fn declare_without_semicolon_before_directive() {
    let src = "#macro Two() 2 #end
               #local T = Two()
               #if (T = 2) #debug \"two\" #end";
    assert_eq!(one(src), "two");
}

#[test]
fn arrays_and_strings() {
    let src = "#declare A = array[2][2] { {1, 2}, {3, 4} };
               #declare A[1][0] = 7;
               #declare S = array[3];
               #debug concat(str(A[1][0] + A[0][1], 0, 0), \" \", str(dimension_size(A, 2), 0, 0), \" \",
                   substr(\"hello\", 2, 3), strupr(\"ab\"), \" \", str(strlen(\"abc\"), 0, 0))
               #ifdef (S[0]) #debug \"!\" #end";
    assert_eq!(one(src), "9 2 ellAB 3");
}

#[test]
fn objects_transforms_and_default_texture() {
    let src = "#default { finish { ambient 0.3 } }
               #declare S = sphere { 0, 1 }
               object { S translate x*2 }
               union { box { 0, 1 } cylinder { 0, y, 1 open } pigment { rgb 1 } }
               light_source { <0, 10, 0>, rgb 1 spotlight point_at 0 }";
    let p = parse_str("t.pov", src, &ParseOptions::default()).unwrap();
    assert_eq!(p.scene.objects.len(), 2);
    assert_eq!(p.scene.lights.len(), 1);
    let o = &p.scene.objects[0];
    assert_eq!(o.transform.world_from_local.translation.x, 2.0);
    match o.texture.as_ref().unwrap() {
        scene::Texture::Plain(t) => assert_eq!(t.finish.ambient.r, 0.3),
        other => panic!("{other:?}"),
    }
}

#[test]
fn declared_finish_starts_from_the_default_finish() {
    let src = "#default { finish { ambient 0 } }
               #declare F = finish { diffuse 0.7 }
               sphere { 0, 1 finish { F } }";
    let p = parse_str("t.pov", src, &ParseOptions::default()).unwrap();
    match p.scene.objects[0].texture.as_ref().unwrap() {
        scene::Texture::Plain(t) => {
            assert_eq!(t.finish.ambient.r, 0.0);
            assert_eq!(t.finish.diffuse, 0.7);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn camera_look_at_keeps_lengths() {
    let src = "camera { location <0, 0, -10> right x*4/3 up y angle 90 look_at <10, 0, -10> }";
    let p = parse_str("t.pov", src, &ParseOptions::default()).unwrap();
    let c = &p.scene.camera;
    let want = 0.5 * (4.0 / 3.0) / (45f64).to_radians().tan();
    assert!((c.direction.length() - want).abs() < 1e-9);
    assert!((c.direction.normalize() - scene::DVec3::X).length() < 1e-9);
    assert!((c.right.normalize() - -scene::DVec3::Z).length() < 1e-9);
}

#[test]
fn functions_compile_and_evaluate() {
    let src = "#declare F = function(a, b) { max(a, b) * 2 + (a < b) }
               #declare G = function { x*x + y*y + z*z - 1 }
               #debug concat(str(F(1, 3), 0, 0), \" \", str(G(1, 1, 1), 0, 0))";
    assert_eq!(one(src), "7 2");
}

#[test]
fn nesting_limits_give_errors_not_crashes() {
    let deep = format!("#declare X = {}1{};", "(".repeat(5000), ")".repeat(5000));
    let e = parse_str("t.pov", &deep, &ParseOptions::default()).unwrap_err();
    assert!(e.error.message.contains("nesting"), "{}", e.error.message);
    let objs = format!("{}{}", "union { ".repeat(3000), "}".repeat(3000));
    assert!(parse_str("t.pov", &objs, &ParseOptions::default()).is_err());
}

#[test]
fn standard_include_files_parse() {
    let dir = std::path::Path::new("/usr/share/povray-3.7/include");
    if !dir.is_dir() {
        eprintln!("skipped: {} is absent", dir.display());
        return;
    }
    let mut failed = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "inc") {
            continue;
        }
        // Several includes use colors.inc and shapes.inc without including them.
        let src = format!(
            "#version 3.7;\n#include \"colors.inc\"\n#include \"shapes.inc\"\n#include \"{}\"\n",
            p.display()
        );
        if let Err(f) = parse_str("inc.pov", &src, &ParseOptions::default()) {
            failed.push(f.error.render(&f.sources));
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// functions.inc internals against values printed by POV-Ray 3.7
/// (`str(f_xxx(...), 0, 12)`).
#[test]
fn functions_inc_internals_match_povray() {
    let cases = [
        ("f_r(-1.3, -1.2, 0.7)", 1.902629759044),
        ("f_th(-0.7, 0.2, 0.9)", -0.661043168851),
        ("f_ph(-1.3, -1.2, 0.7)", 2.253258967306),
        ("f_ellipsoid(-0.7, 0.2, 0.9, 1.5, 2, 0.5)", 1.210371843691),
        ("f_paraboloid(-1.3, -1.2, 0.7, 1.3)", -4.394),
        ("f_torus2(-0.7, 0.2, 0.9, 1.2, 1, 0.3)", 0.165),
        ("f_torus2(-1.3, -1.2, 0.7, 1.2, 1, 0.3)", -10.0),
        ("f_heart(-0.7, 0.2, 0.9, 1.1)", -0.5575966),
        (
            "f_rounded_box(-0.7, 0.2, 0.9, 0.1, 0.5, 0.6, 0.7)",
            0.324263068712,
        ),
        (
            "f_rounded_box(-1.3, -1.2, 0.7, 0.1, 0.5, 0.6, 0.7)",
            1.044551314226,
        ),
        ("f_sphere(-1.3, -1.2, 0.7, 0.7)", 1.202629759044),
        ("f_torus(-0.7, 0.2, 0.9, 1, 0.3)", -0.055768245714),
        ("f_comma(-0.25, 0.1, 0.85, 1)", -0.158126986274),
        ("f_comma(-1.2, 0.3, -0.4, 1)", 0.4),
        ("f_comma(0.3, 0.2, 0.1, 2)", -0.265153077165),
        ("f_comma(-0.5, 0.2, 0.4, -1)", 0.9472135955),
        ("f_comma(0, 0.1, 0, 1)", 0.009803893669),
        ("f_comma(-1, 0, 0.5, 0.5)", 0.5753439884),
        (
            "f_helical_torus(1.843, 0.689, 0.217, 2, 5, 1, 0, 0.1, 0.6, 1.5, 4, 0.3, 0.5)",
            1.203942120446,
        ),
        (
            "f_helical_torus(2.353, -1.239, -0.468, 2, 3, 1, 0.1, 0.05, 0.5, 1, 0, 0, 0)",
            1.371714656597,
        ),
        (
            "f_helical_torus(-2.821, -0.844, 0.032, 2, 3, 1, 0.1, 0.05, 0.5, 1, 0, 0, 0)",
            0.923875402873,
        ),
        (
            "f_helical_torus(1.189, -0.479, -2.067, 2, 4, 0.5, 0.1, 0, -0.5, 1, 0, 0, 0)",
            0.01428078037,
        ),
        (
            "f_helical_torus(2.743, -0.49, -2.444, 2, 3, 0, 0, 0, 0.5, -1, 0, 0, 0)",
            5.173851521224,
        ),
        (
            "f_helical_torus(0, 0.5, 0, 1.3, 2.5, 0.7, 0.2, 0.1, -0.4, -1.2, 5, 1.5, 1.7)",
            1.044500608259,
        ),
    ];
    let mut src = String::from("#include \"functions.inc\"\n");
    for (call, _) in &cases {
        src.push_str(&format!("#debug concat(str({call}, 0, 12), \"\\n\")\n"));
    }
    let out = one(&src);
    for ((call, want), got) in cases.iter().zip(out.lines()) {
        let got: f64 = got.parse().unwrap();
        assert!((got - want).abs() < 2e-12, "{call}: {got} != {want}");
    }
}

/// `trace`, `inside` and the extents ask the caller's geometry when one is
/// given, preparing each object value once.
#[test]
fn geometry_queries_use_the_supplied_geometry() {
    use sdl::queries::{Geometry, PreparedObject, SceneQueries};
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    struct Fake(AtomicUsize);
    struct Unit;
    impl PreparedObject for Unit {
        fn trace(
            &self,
            _o: scene::DVec3,
            _d: scene::DVec3,
        ) -> Option<(scene::DVec3, scene::DVec3)> {
            Some((scene::DVec3::new(7.0, 8.0, 9.0), scene::DVec3::Y))
        }
        fn inside(&self, p: scene::DVec3) -> bool {
            p.length() < 5.0
        }
        fn bounds(&self) -> Option<(scene::DVec3, scene::DVec3)> {
            Some((scene::DVec3::splat(-2.0), scene::DVec3::splat(3.0)))
        }
    }
    impl SceneQueries for Fake {
        fn prepare(&self, _o: &scene::Object) -> Box<dyn PreparedObject> {
            self.0.fetch_add(1, Ordering::Relaxed);
            Box::new(Unit)
        }
    }
    let fake = Arc::new(Fake(AtomicUsize::new(0)));
    let opts = ParseOptions {
        geometry: Some(Geometry(fake.clone())),
        ..ParseOptions::default()
    };
    let src = "#declare O = sphere { 0, 1 }\n\
        #declare N = <0, 0, 0>;\n\
        #declare P = trace(O, <0, 10, 0>, -y, N);\n\
        #declare Q = trace(O, <0, 10, 0>, -y);\n\
        #debug concat(vstr(3, P, \",\", 0, 0), \" \", vstr(3, N, \",\", 0, 0), \" \")\n\
        #debug concat(str(inside(O, <4, 0, 0>), 0, 0), str(inside(O, <6, 0, 0>), 0, 0), \" \")\n\
        #debug vstr(3, max_extent(O), \",\", 0, 0)\n";
    let p = parse_str("t.pov", src, &opts).unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(p.debug_output.concat(), "7,8,9 0,1,0 10 3,3,3");
    assert_eq!(fake.0.load(Ordering::Relaxed), 1);
}

/// Sloppy syntax POV-Ray accepts (checked with `povray`): a `#` that no
/// name follows, macro arguments without commas, `mesh { MeshIdent }`,
/// and division by zero (a warning and +inf).
#[test]
fn povray_leniencies() {
    assert_eq!(one("#declare A = 1; #\n#debug str(A, 0, 0)"), "1");
    assert_eq!(
        one("#macro M(A, B, C) #debug vstr(3, B + C, \",\", 0, 0) #end M(1 y z)"),
        "0,1,1"
    );
    assert_eq!(
        one("#macro O() sphere { 0, 1 } #end\n\
             #macro M(A, B, C) #debug vstr(3, B, \",\", 0, 0) #end M(O() -y, <1, 2, 3>)"),
        "-0,-1,-0"
    );
    let p = parse_str(
        "t.pov",
        "#declare M = mesh { triangle { 0, x, y } }\nmesh { M translate z }\n\
         #declare D = -1 / 0;\n#debug str((D > 1e300), 0, 0)",
        &ParseOptions::default(),
    )
    .unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(p.scene.objects.len(), 1);
    assert_eq!(p.debug_output.concat(), "1");
    assert!(p.warnings.iter().any(|w| w.message == "divide by zero"));
}

/// Spline and transform functions (`function { spline { } }`,
/// `function { transform { } }`) and their members inside functions;
/// the expected strings are POV-Ray 3.7's `#debug` output of the same
/// scene.
#[test]
fn vector_functions_match_povray() {
    let src = r#"
#declare T = function { transform { rotate <90, 0, 0> scale 4 translate <1,2,3> } }
#declare V = T(4, 3, 7);
#debug concat("T ", vstr(3, V, ",", 0, 6), "\n")
#declare S = spline { linear_spline 0.0, <0,0,0> 0.5, <1,2,3> 1.0, <0,0,0> }
#declare F = function { spline { S } }
#declare W = F(0.7);
#debug concat("S ", vstr(3, W, ",", 0, 6), "\n")
#declare G = function { spline { cubic_spline -1,<1,2> 0,<3,1> 1,<0,5> 2,<2,2> } }
#debug concat("G ", vstr(2, G(0.3), ",", 0, 6), "\n")
#declare H = function { spline { natural_spline 0,<1,2,3,4,5> 1,<2,2,2,2,2> 2,<5,4,3,2,1> } }
#debug concat("H ", vstr(5, H(0.4), ",", 0, 6), "\n")
#debug concat("Hf ", str(H(0.4).filter, 0, 6), " ", str(H(0.4).transmit,0,6), " ", str(H(0.4).t,0,6), "\n")
#declare U = function { T(x, y, z).y + F(x).z }
#debug concat("U ", str(U(0.25, 0.5, -1), 0, 6), "\n")
#declare U2 = function { T(x, y, z).u * 10 + G(y).v }
#debug concat("U2 ", str(U2(0.25, 0.5, -1), 0, 6), "\n")
#debug concat("Tx ", str(T(1,2,3).x, 0, 6), "\n")
#declare S1 = function { spline { linear_spline 0, 1, 1, 3 } }
#declare K = function { S1(x).x * 2 }
#declare KK = function { S1(x).y * 2 }
#debug concat("K ", str(K(0.25,0,0), 0, 6), " ", str(KK(0.25,0,0), 0, 6), " ", str(S1(0.25).y, 0, 6), "\n")
"#;
    assert_eq!(
        debug(src),
        [
            "T 17.000000,-26.000000,15.000000\n",
            "S 0.600000,1.200000,1.800000\n",
            "G 2.310000,2.053000\n",
            "H 1.232000,1.832000,2.432000,3.032000,3.632000\n",
            "Hf 3.032000 3.632000 3.032000\n",
            "U 7.500000\n",
            "U2 23.125000\n",
            "Tx 5.000000\n",
            "K 3.000000 3.000000 1.500000\n",
        ]
    );
}

/// A macro parameter given a bare identifier is that identifier: `#local`
/// and `#declare` of the parameter assign the caller's variable, through
/// nested calls too; a parenthesised argument is a copy. The strings are
/// POV-Ray 3.7's `#debug` output of the same scene (tracevines.pov relies
/// on it: its branches hand their end point back through `Start`).
#[test]
fn identifier_arguments_are_passed_by_reference() {
    let src = r#"
#macro M(A) #local A = 5; #end
#macro D(A) #declare A = 7; #end
#macro Inc(A) #local A = A + 1; #end
#macro Nest(A) Inc(A) #end
#macro Outer() #local L = 1; Inc(L) #debug concat("local ", str(L, 0, 0), "\n") #end
#declare B = 1; M(B) #debug concat("M ", str(B, 0, 0), "\n")
#declare B = 1; D(B) #debug concat("D ", str(B, 0, 0), "\n")
#declare B = 1; Inc(B) Inc(B) #debug concat("Inc ", str(B, 0, 0), "\n")
Outer()
#declare B = 1; Inc((B)) #debug concat("paren ", str(B, 0, 0), "\n")
#declare B = 1; Nest(B) #debug concat("nest ", str(B, 0, 0), "\n")
"#;
    assert_eq!(
        debug(src),
        [
            "M 5\n",
            "D 7\n",
            "Inc 3\n",
            "local 2\n",
            "paren 1\n",
            "nest 2\n"
        ]
    );
}

/// An array element given as a macro argument is that element: the macro
/// assigns it with `#declare` or `#local`, the index is taken at the call,
/// nested calls pass it on, and an element that is the start of a longer
/// expression is a value. The strings are POV-Ray 3.7's `#debug` output
/// of the same scene.
#[test]
fn array_element_arguments_are_passed_by_reference() {
    let src = r#"
#declare A = array[3] {1,2,3};
#declare C = A;
#macro M(X) #declare X = 5; #end
#macro L(X) #local X = 7; #end
#macro Inc(X) #declare X = X + 1; #end
#macro N(Y) M(Y) #end
#macro P(X) #debug concat("p ", str(X,0,0), "\n") #end
#macro Show() #debug concat(str(A[0],0,0),str(A[1],0,0),str(A[2],0,0),"\n") #end
M(A[1]) Show()
L(A[2]) Show()
Inc(A[0]) Inc(A[0]) Show()
#declare B = array[2][2] {{1,2},{3,4}};
#declare I = 1;
M(B[I][0])
#macro Q(X) #declare I = 0; #declare X = 9; #end
Q(B[I][1])
#debug concat(str(B[0][0],0,0),str(B[0][1],0,0),str(B[1][0],0,0),str(B[1][1],0,0),"\n")
N(A[0]) Show()
M((A[2])) Show()
#macro W(X) #declare A[0] = 8; P(X) #end
W(A[0])
#debug concat("copy ", str(C[0],0,0), "\n")
P(A[1]+10) P(A[2]*2)
#declare V = array[2] {<1,2,3>, <4,5,6>};
P(V[1].y)
#macro Sw(X, Y) #local T = X; #declare X = Y; #declare Y = T; #end
Sw(A[0], A[2]) Show()
#declare S = array[2] {"a","b"};
#macro T(X) #declare X = concat(X,"z"); #end
T(S[1])
#debug concat(S[1], "\n")
"#;
    assert_eq!(
        debug(src).concat(),
        "153\n157\n357\n1259\n557\n557\np 8\ncopy 1\np 15\np 14\np 5\n758\nbz\n"
    );
}

/// A float spline gives POV-Ray's 2-vector <v, v>: padded with zeros
/// where a larger vector is needed, rejected where a float is expected.
/// The strings are POV-Ray 3.7's `#debug` output of the same lines.
#[test]
fn a_float_spline_gives_a_two_vector() {
    let src = r#"
#declare S = spline { linear_spline 0, 1, 1, 3, 2, 4 }
#debug concat(vstr(3, S(0.5), ",", 0, 3), "\n")
#debug concat(vstr(3, S(0.5) + 1, ",", 0, 3), "\n")
#debug concat(vstr(3, S(0.5) * <1,2,3>, ",", 0, 3), "\n")
#debug concat(vstr(5, <1,2,3,4,5> + S(0.5), ",", 0, 3), "\n")
#debug concat(str(S(1.5).y, 0, 3), " ", str(vlength(S(0.5)), 0, 3), "\n")
"#;
    assert_eq!(
        debug(src),
        [
            "2.000,2.000,0.000\n",
            "3.000,3.000,0.000\n",
            "2.000,4.000,0.000\n",
            "3.000,4.000,3.000,4.000,5.000\n",
            "3.500 2.828\n",
        ]
    );
    let f = parse_str(
        "t.pov",
        "#declare S = spline { 0, 1, 1, 3 }\nsphere { 0, S(0.5) }",
        &ParseOptions::default(),
    )
    .err()
    .expect("a float spline is not a float");
    assert!(f.error.message.contains("float"), "{}", f.error.message);
}

#[test]
fn a_vector_function_in_a_function_needs_a_member() {
    let src = "#declare T = function { transform { scale 2 } }\n\
               #declare N = function { T(x, y, z) }\n";
    let f = parse_str("t.pov", src, &ParseOptions::default()).unwrap_err();
    assert!(f.error.message.contains("component"), "{}", f.error.message);
    let src = "#declare S = function { spline { 0, <1,2> 1, <3,4> } }\n\
               #declare N = function { S(x).z }\n";
    let f = parse_str("t.pov", src, &ParseOptions::default()).unwrap_err();
    assert!(
        f.error.message.contains("no component"),
        "{}",
        f.error.message
    );
}

#[test]
fn vturbulence_matches_povray() {
    // Values printed by POV-Ray 3.7 (#debug vstr(3, ..., ",", 0, 6)); the
    // octave count is clamped to 1..=10 as there.
    let cases = [
        ("2,0.5,6,<0.3,1.7,-2.2>", "0.089618,0.255222,0.123399"),
        ("2.5,0.7,3,<10.1,-3,0.5>", "-0.065758,0.381010,0.050079"),
        ("2,0.5,1,<0.1,0.2,0.3>", "-0.200757,-0.100724,-0.461230"),
        ("2,0.5,0,<0.1,0.2,0.3>", "-0.200757,-0.100724,-0.461230"),
        ("2,0.5,20,<0.1,0.2,0.3>", "-0.050302,-0.207277,-0.551974"),
    ];
    for (args, want) in cases {
        let src = format!("#debug vstr(3, vturbulence({args}), \",\", 0, 6)");
        assert_eq!(one(&src), want, "vturbulence({args})");
    }
}

#[test]
fn bump_map_keeps_its_bump_size_and_use_index() {
    // POV-Ray: bump_size 0.5 unless the map or the normal after it gives
    // one (the later wins); use_index until a use_color.
    let src = r#"sphere { 0, 1 normal { bump_map { png "b.png" } } }
               sphere { 0, 1 normal { bump_map { png "b.png" bump_size 3 use_index } } }
               sphere { 0, 1 normal { bump_map { png "b.png" bump_size 3 use_index use_color } bump_size -2 } }"#;
    let p = parse_str("t.pov", src, &ParseOptions::default()).unwrap();
    let got: Vec<(f64, bool)> = p
        .scene
        .objects
        .iter()
        .map(|o| match o.texture.as_ref().unwrap() {
            scene::Texture::Plain(t) => {
                let n = t.normal.as_ref().unwrap();
                match &n.kind {
                    scene::NormalKind::BumpMap { use_index, .. } => (n.bump_size, *use_index),
                    other => panic!("{other:?}"),
                }
            }
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(got, [(0.5, false), (3.0, true), (-2.0, false)]);
}

#[test]
fn image_blocks_take_what_povray_takes() {
    // Measured with POV-Ray 3.7: an image_map's interpolate must be 2, 3
    // or 4 ("Invalid interpolate value", also for an earlier one that a
    // later one would replace); filter/transmit belong to image_map,
    // bump_size to bump_map, use_alpha to image_pattern.
    let rejected = [
        (
            "pigment { image_map { png \"a.png\" interpolate 0 } }",
            "interpolate",
        ),
        (
            "pigment { image_map { png \"a.png\" interpolate 1.9 } }",
            "interpolate",
        ),
        (
            "pigment { image_map { png \"a.png\" interpolate 5 } }",
            "interpolate",
        ),
        (
            "pigment { image_map { png \"a.png\" interpolate 0 interpolate 2 } }",
            "interpolate",
        ),
        (
            "pigment { image_map { png \"a.png\" use_alpha } }",
            "use_alpha",
        ),
        (
            "pigment { image_map { png \"a.png\" bump_size 2 } }",
            "bump_size",
        ),
        (
            "pigment { image_pattern { png \"a.png\" filter all 0.5 } }",
            "filter",
        ),
        (
            "pigment { image_pattern { png \"a.png\" transmit 1, 0.5 } }",
            "transmit",
        ),
        (
            "normal { bump_map { png \"a.png\" transmit all 0.5 } }",
            "transmit",
        ),
        (
            "normal { bump_map { png \"a.png\" use_alpha } }",
            "use_alpha",
        ),
    ];
    for (block, word) in rejected {
        let src = format!("plane {{ y, 0 {block} }}");
        let f = parse_str("t.pov", &src, &ParseOptions::default()).unwrap_err();
        assert!(
            f.error.message.contains(word),
            "{block}: {}",
            f.error.message
        );
    }
    let accepted = [
        "pigment { image_map { png \"a.png\" interpolate 2.5 filter all 0.5 transmit 1, 0.3 } }",
        "pigment { image_map { png \"a.png\" interpolate 4.9 } }",
        "pigment { image_pattern { png \"a.png\" interpolate 0 use_alpha } }",
        "pigment { image_pattern { png \"a.png\" interpolate 7 } }",
        "normal { bump_map { png \"a.png\" interpolate 1 bump_size 2 } }",
    ];
    for block in accepted {
        let src = format!("plane {{ y, 0 {block} }}");
        if let Err(f) = parse_str("t.pov", &src, &ParseOptions::default()) {
            panic!("{block}: {}", f.error.message);
        }
    }
}
