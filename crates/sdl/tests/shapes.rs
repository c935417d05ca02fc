//! Shapes with a syntax of their own, checked through the built scene.

use scene::Shape;
use sdl::{parse_str, ParseOptions};

fn shape(src: &str) -> Shape {
    match parse_str("t.pov", src, &ParseOptions::default()) {
        Ok(p) => p.scene.objects[0].shape.clone(),
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    }
}

fn coefficients(src: &str) -> (u32, Vec<f64>) {
    match shape(src) {
        Shape::Poly(p) => (p.order, p.coefficients),
        other => panic!("{other:?}"),
    }
}

#[test]
fn polynomial_terms_land_where_poly_puts_them() {
    // The manual's torus, as `polynomial` and as `quartic`: the same
    // coefficients whatever order the terms come in.
    let terms = [
        "xyz(4,0,0):1",
        "xyz(2,2,0):2",
        "xyz(2,0,2):2",
        "xyz(2,0,0):-104",
        "xyz(0,4,0):1",
        "xyz(0,2,2):2",
        "xyz(0,2,0):56",
        "xyz(0,0,4):1",
        "xyz(0,0,2):-104",
        "xyz(0,0,0):784",
    ];
    let forward = format!("polynomial {{ 4, {} sturm }}", terms.join(", "));
    let mut rev = terms;
    rev.reverse();
    let backward = format!("polynomial {{ 4 {} }}", rev.join(" "));
    // The manual's own quartic torus.
    let quartic = "quartic { <1, 0, 0, 0, 2, 0, 0, 2, 0, -104, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             1, 0, 0, 2, 0, 56, 0, 0, 0, 0, 1, 0, -104, 0, 784> }";
    let want = coefficients(quartic);
    assert_eq!(coefficients(&forward), want);
    assert_eq!(coefficients(&backward), want);
}

#[test]
fn polynomial_every_term_has_its_own_slot() {
    // For each order, a polynomial with one term must have exactly one
    // non-zero coefficient, and distinct terms distinct slots.
    for order in [2u32, 3, 5, 7] {
        let mut seen = std::collections::HashSet::new();
        for i in 0..=order {
            for j in 0..=order - i {
                for k in 0..=order - i - j {
                    let (o, c) =
                        coefficients(&format!("polynomial {{ {order}, xyz({i},{j},{k}):3 }}"));
                    assert_eq!(o, order);
                    let nz: Vec<usize> = (0..c.len()).filter(|&n| c[n] != 0.0).collect();
                    assert_eq!(nz.len(), 1);
                    assert!(seen.insert(nz[0]), "xyz({i},{j},{k}) reuses slot {}", nz[0]);
                }
            }
        }
        assert_eq!(
            seen.len(),
            ((order + 1) * (order + 2) * (order + 3) / 6) as usize
        );
    }
    // quadric's documented order: x², xy, xz, x, y², yz, y, z², z, 1.
    let (_, c) = coefficients("polynomial { 2, xyz(0,1,1):5, xyz(1,0,0):7, xyz(0,0,0):-1 }");
    assert_eq!(c, vec![0.0, 0.0, 0.0, 7.0, 0.0, 5.0, 0.0, 0.0, 0.0, -1.0]);
    // The last definition of a term wins.
    let (_, c) = coefficients("polynomial { 2, xyz(2,0,0):1, xyz(2,0,0):4 }");
    assert_eq!(c[0], 4.0);
}

#[test]
fn polynomial_errors_are_located() {
    for src in [
        "polynomial { 2, xyz(2,1,0):1 }",
        "polynomial { 40, xyz(1,0,0):1 }",
        "polynomial { 2, xyz(1,0):1 }",
        "polynomial { 2, xyz(-1,0,0):1 }",
    ] {
        let f = parse_str("t.pov", src, &ParseOptions::default()).unwrap_err();
        assert!(f.error.span.start > 0, "{src}");
    }
}

#[test]
fn plane_keeps_its_distance_when_the_normal_is_normalised() {
    // Measured with povray: plane { 2*y, 0.5 } lies at y = 0.5.
    match shape("plane { 2*y, 0.5 }") {
        Shape::Plane { normal, distance } => {
            assert_eq!(normal, scene::DVec3::Y);
            assert_eq!(distance, 0.5);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn ovus_warns_when_it_is_a_sphere() {
    // `lemon` is not a keyword of POV-Ray 3.7 (nor of the lexer yet).
    for (src, warns) in [("ovus { 1, 0.5 }", false), ("ovus { 0.5, 1 }", true)] {
        let p = parse_str("t.pov", src, &ParseOptions::default()).unwrap();
        assert_eq!(!p.warnings.is_empty(), warns, "{src}: {:?}", p.warnings);
    }
}

#[test]
fn quaternion_julia_takes_only_sqr_and_cube() {
    for (src, ok) in [
        ("julia_fractal { <0.4,0.2,0.1,0> cube }", true),
        ("julia_fractal { <0.4,0.2,0.1,0> exp hypercomplex }", true),
        ("julia_fractal { <0.4,0.2,0.1,0> exp }", false),
        (
            "julia_fractal { <0.4,0.2,0.1,0> hypercomplex sin quaternion }",
            false,
        ),
    ] {
        assert_eq!(
            parse_str("t.pov", src, &ParseOptions::default()).is_ok(),
            ok,
            "{src}"
        );
    }
}

/// A medium that names `samples` is marked so, one that does not is not:
/// POV-Ray samples the latter as with `samples 10`, unlike `samples 1`.
#[test]
fn media_remember_whether_samples_was_given() {
    let media = |m: &str| {
        let src = format!(
            "sphere {{ 0, 1 hollow interior {{ media {{ scattering {{ 1, 0.5 }} {m} }} }} }}"
        );
        match parse_str("t.pov", &src, &ParseOptions::default()) {
            Ok(p) => p.scene.objects[0].interior.as_ref().unwrap().media[0].clone(),
            Err(f) => panic!("{}", f.error.render(&f.sources)),
        }
    };
    let none = media("");
    assert!(!none.samples_given);
    let one = media("samples 1");
    assert!(one.samples_given && one.samples == (1, 1));
    let two = media("samples 2, 5");
    assert!(two.samples_given && two.samples == (2, 5));
}
