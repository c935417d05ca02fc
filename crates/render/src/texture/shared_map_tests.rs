//! Maps shared between declared values (`scene::SharedMap`): prepared
//! once per (map, transform), with the transforms a shared map still
//! holds applied as if they had moved its entries.

use super::{PreparedPigment, PreparedTexture, TextureContext};
use glam::{DAffine3, DVec3};
use scene::{
    Color, Normal, NormalKind, Pattern, PatternSpec, Pigment, PigmentKind, PlainTexture, Texture,
    Transform,
};
use std::sync::Arc;

fn checker(a: Pigment, b: Pigment) -> Pigment {
    Pigment {
        kind: PigmentKind::PigmentMapped {
            pattern: Box::new(PatternSpec::new(Pattern::Checker)),
            map: vec![(0.0, a), (1.0, b)].into(),
        },
        ..Pigment::default()
    }
}

/// `gradient DIR` through a black-to-red-to-white colour map.
fn gradient(dir: DVec3) -> Pigment {
    Pigment {
        kind: PigmentKind::ColorMapped {
            pattern: Box::new(PatternSpec::new(Pattern::Gradient(dir))),
            map: vec![
                (0.0, Color::BLACK),
                (0.5, Color::rgb(1.0, 0.0, 0.0)),
                (1.0, Color::WHITE),
            ],
        },
        ..Pigment::default()
    }
}

/// `p` with every transform a shared map holds applied to its entries
/// (copying them, as the parser did before maps kept their transforms).
fn resolved(p: &Pigment) -> Pigment {
    let mut p = p.clone();
    if let PigmentKind::PigmentMapped { map, .. } = &mut p.kind {
        for (_, e) in map.make_mut() {
            *e = resolved(e);
        }
    }
    p
}

fn holds_moved(p: &Pigment) -> bool {
    match &p.kind {
        PigmentKind::PigmentMapped { map, .. } => {
            map.moved().is_some() || map.entries().iter().any(|(_, e)| holds_moved(e))
        }
        _ => false,
    }
}

/// A pigment map three levels deep whose maps are shared, as declared
/// values are, and moved after they were shared.
fn declared_tree(kept: &mut Vec<Pigment>) -> Pigment {
    let mut g = gradient(DVec3::X);
    g.transform(&DAffine3::from_scale(DVec3::splat(0.3)));
    let mut g2 = g.clone();
    g2.transform(&DAffine3::from_rotation_y(0.7));
    let mut inner = checker(g, g2);
    inner.transform(&DAffine3::from_scale(DVec3::splat(0.4)));
    kept.push(inner.clone());
    let mut mid = inner.clone();
    mid.transform(&DAffine3::from_rotation_z(0.3));
    mid.transform(&DAffine3::from_translation(DVec3::new(0.1, 0.2, 0.3)));
    let mut top = checker(mid, inner);
    kept.push(top.clone());
    top.transform(&DAffine3::from_rotation_x(0.2));
    top.transform(&DAffine3::from_scale(DVec3::new(1.3, 0.9, 1.1)));
    let mut used = top.clone();
    used.transform(&DAffine3::from_axis_angle(DVec3::ONE.normalize(), 0.4));
    kept.push(top);
    used
}

#[test]
fn moved_maps_render_as_if_their_entries_had_moved() {
    let mut kept = Vec::new();
    let lazy = declared_tree(&mut kept);
    assert!(holds_moved(&lazy));
    let eager = resolved(&lazy);
    assert!(!holds_moved(&eager));
    let ctx = TextureContext::default();
    let (a, b) = (
        PreparedPigment::new(&lazy, &ctx),
        PreparedPigment::new(&eager, &ctx),
    );
    let mut rand = crate::math::xorshift(7);
    for _ in 0..2000 {
        let p = DVec3::new(rand(), rand(), rand()) * 6.0 - 3.0;
        let (ca, cb) = (a.color_at(p), b.color_at(p));
        let d = (ca.rgb_vec() - cb.rgb_vec()).abs().max_element();
        assert!(d < 1e-9, "at {p}: {ca:?} against {cb:?}");
    }
}

#[test]
fn a_map_used_twice_at_every_level_is_prepared_once_per_level() {
    // `#declare P = pigment { checker pigment { P } pigment { P } rotate
    // 10*y }` 40 times: 2^40 paths through 40 maps.
    let m = DAffine3::from_rotation_y(0.17);
    let mut p = gradient(DVec3::Y);
    for _ in 0..40 {
        p = checker(p.clone(), p);
        p.transform(&m);
    }
    let ctx = TextureContext::default();
    let mut prepared = PreparedPigment::new(&p, &ctx);
    assert_eq!(ctx.pigment_maps.done.borrow().len(), 40);
    // Both entries of each level are one prepared pigment map.
    for level in 0..40 {
        let PreparedPigment::PigmentMapped { map, .. } = prepared else {
            panic!("level {level} is not a pigment map");
        };
        match (&map[0].1, &map[1].1) {
            (
                PreparedPigment::PigmentMapped { map: a, .. },
                PreparedPigment::PigmentMapped { map: b, .. },
            ) => assert!(Arc::ptr_eq(a, b), "level {level}"),
            _ => assert_eq!(level, 39),
        }
        prepared = map[0].1.clone();
    }
    assert!(matches!(prepared, PreparedPigment::ColorMapped { .. }));
}

#[test]
fn a_map_moved_differently_on_each_path_is_prepared_once() {
    // `pigment { checker pigment { P } pigment { P rotate 90*z } }` 40
    // times: 2^40 paths, each with its own transform, through 40 maps.
    let m = DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_2);
    let mut p = gradient(DVec3::X);
    for _ in 0..40 {
        let mut turned = p.clone();
        turned.transform(&m);
        p = checker(p, turned);
        p.transform(&DAffine3::from_scale(DVec3::splat(1.02)));
    }
    let ctx = TextureContext::default();
    let prepared = PreparedPigment::new(&p, &ctx);
    assert_eq!(ctx.pigment_maps.done.borrow().len(), 40);
    // The same colours as the tree with its transforms applied to every
    // entry, ten levels of it (2^10 copies).
    let mut small = gradient(DVec3::X);
    for _ in 0..10 {
        let mut turned = small.clone();
        turned.transform(&m);
        small = checker(small, turned);
        small.transform(&DAffine3::from_scale(DVec3::splat(1.02)));
    }
    let (lazy, eager) = (
        PreparedPigment::new(&small, &ctx),
        PreparedPigment::new(&resolved(&small), &TextureContext::default()),
    );
    let mut rand = crate::math::xorshift(11);
    for _ in 0..500 {
        let q = DVec3::new(rand(), rand(), rand()) * 4.0 - 2.0;
        let d = (lazy.color_at(q).rgb_vec() - eager.color_at(q).rgb_vec()).abs();
        assert!(d.max_element() < 1e-9, "at {q}");
        let _ = prepared.color_at(q);
    }
}

#[test]
fn doubled_textures_and_normals_are_walked_once_per_map() {
    let m = DAffine3::from_rotation_z(0.3);
    let mut bottom = PlainTexture {
        pigment: gradient(DVec3::X),
        ..PlainTexture::default()
    };
    bottom.pigment.uv_mapping = true;
    if let PigmentKind::ColorMapped { map, .. } = &mut bottom.pigment.kind {
        map[1].1.t = 0.5;
    }
    let mut normal = Normal {
        kind: NormalKind::Pattern {
            pattern: Box::new(PatternSpec::new(Pattern::Bumps)),
            slope_map: Vec::new(),
        },
        bump_size: 0.5,
        accuracy: 0.02,
        transform: Transform::IDENTITY,
        uv_mapping: false,
    };
    for _ in 0..40 {
        normal = Normal {
            kind: NormalKind::NormalMapped {
                pattern: Box::new(PatternSpec::new(Pattern::Checker)),
                map: vec![(0.0, normal.clone()), (1.0, normal)].into(),
            },
            ..normal_defaults()
        };
        normal.transform(&m);
    }
    bottom.normal = Some(normal);
    let mut t = Texture::Plain(Box::new(bottom));
    for _ in 0..40 {
        t = Texture::Patterned(Box::new(scene::PatternedTexture {
            pattern: PatternSpec::new(Pattern::Checker),
            map: vec![(0.0, t.clone()), (1.0, t)].into(),
            uv_mapping: false,
        }));
        t.transform(&m);
    }
    let ctx = TextureContext::default();
    let prepared = PreparedTexture::new(&t, &ctx);
    assert!(prepared.reads_uv());
    assert!(ctx.texture_may_transmit(&t));
    assert_eq!(ctx.texture_maps.done.borrow().len(), 40);
    assert_eq!(ctx.transmitting_texture_maps.done.borrow().len(), 40);
    // The normal chain below the textures: once per (map, transform).
    assert_eq!(ctx.normal_maps.done.borrow().len(), 40);
}

fn normal_defaults() -> Normal {
    Normal {
        kind: NormalKind::BumpMap {
            image: Box::new(scene::ImageMap::new("")),
            use_index: false,
        },
        bump_size: 1.0,
        accuracy: 0.02,
        transform: Transform::IDENTITY,
        uv_mapping: false,
    }
}
