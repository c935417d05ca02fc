//! The `strahl` command line: options, errors, atomic output, shards,
//! merging, resuming and animation.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn strahl(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_strahl"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run strahl")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/scenes")
        .canonicalize()
        .unwrap()
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("strahl-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scene_arg(name: &str) -> String {
    format!("+I{}", scenes().join(name).display())
}

#[test]
fn unknown_option_is_a_clear_error() {
    let d = tempdir("unknown");
    let o = strahl(&d, &["+Zq", "+Ifoo.pov"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("unknown option '+Zq'"),
        "{}",
        stderr(&o)
    );
    let o = strahl(&d, &["render", "--bogus", "x.pov"]);
    assert_ne!(o.status.code(), Some(0));
}

#[test]
fn help_lists_options() {
    let o = strahl(Path::new("."), &["--help"]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("+W<n>") && out.contains("+FN16") && out.contains("--shard"));
    let o = strahl(Path::new("."), &["render", "--help"]);
    assert!(o.status.success());
}

#[test]
fn render_subcommand_and_povray_style_agree() {
    let d = tempdir("agree");
    let a = strahl(
        &d,
        &[
            &scene_arg("basic_sphere.pov"),
            "+Oa.png",
            "+W64",
            "+H48",
            "-V",
        ],
    );
    assert!(a.status.success(), "{}", stderr(&a));
    let scene = scenes().join("basic_sphere.pov");
    let b = strahl(
        &d,
        &[
            "render",
            scene.to_str().unwrap(),
            "-o",
            "b.png",
            "--width",
            "64",
            "--height",
            "48",
            "-q",
        ],
    );
    assert!(b.status.success(), "{}", stderr(&b));
    assert_eq!(
        std::fs::read(d.join("a.png")).unwrap(),
        std::fs::read(d.join("b.png")).unwrap()
    );
}

#[test]
fn ppm_and_16_bit_png() {
    let d = tempdir("formats");
    let o = strahl(
        &d,
        &[
            &scene_arg("basic_sphere.pov"),
            "+Oa.ppm",
            "+FP",
            "+W8",
            "+H6",
            "-V",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ppm = std::fs::read(d.join("a.ppm")).unwrap();
    assert!(ppm.starts_with(b"P6\n8 6\n255\n"));
    assert_eq!(ppm.len(), "P6\n8 6\n255\n".len() + 8 * 6 * 3);
    let o = strahl(
        &d,
        &[
            &scene_arg("basic_sphere.pov"),
            "+Ob.png",
            "+FN16",
            "+UA",
            "+W8",
            "+H6",
            "-V",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let dec = png::Decoder::new(std::fs::File::open(d.join("b.png")).unwrap());
    let r = dec.read_info().unwrap();
    assert_eq!(r.info().bit_depth, png::BitDepth::Sixteen);
    assert_eq!(r.info().color_type, png::ColorType::Rgba);
}

#[test]
fn failed_render_leaves_existing_output_untouched() {
    let d = tempdir("atomic");
    std::fs::write(
        d.join("bad.pov"),
        "sphere { <0,0,0>, 1 pigment { color Nope } }\n",
    )
    .unwrap();
    std::fs::write(d.join("out.png"), b"previous").unwrap();
    let o = strahl(&d, &["+Ibad.pov", "+Oout.png", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("bad.pov:1:") && err.contains("error:"),
        "{err}"
    );
    assert!(
        err.contains("Nope"),
        "the undefined identifier is named: {err}"
    );
    assert_eq!(std::fs::read(d.join("out.png")).unwrap(), b"previous");
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn unreadable_image_is_a_located_error() {
    let d = tempdir("badimage");
    // A file that claims to be a PNG but is not one (POV-Ray: "Cannot read
    // PNG data"); a missing file is only warned about, as before.
    std::fs::write(d.join("junk.png"), b"not an image").unwrap();
    std::fs::write(
        d.join("scene.pov"),
        "camera { location -3*z look_at 0 }\n\
         plane { z, 0 pigment { image_map { png \"junk.png\" } } }\n",
    )
    .unwrap();
    std::fs::write(d.join("out.png"), b"previous").unwrap();
    let o = strahl(&d, &["+Iscene.pov", "+Oout.png", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("scene.pov:2:")
            && err.contains("error: cannot decode image")
            && err.contains("junk.png"),
        "{err}"
    );
    assert_eq!(std::fs::read(d.join("out.png")).unwrap(), b"previous");
    std::fs::write(
        d.join("missing.pov"),
        "plane { z, 0 pigment { image_map { png \"nowhere.png\" } } }\n",
    )
    .unwrap();
    let o = strahl(&d, &["+Imissing.pov", "+Oout2.png", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: image file 'nowhere.png' not found"));
    // Palette-index filter on an image without a palette (POV-Ray: "Keyword
    // 'filter' cannot be used with non color-mapped image").
    std::fs::write(d.join("rgb.ppm"), b"P6\n1 1\n255\n\xff\x00\x00").unwrap();
    std::fs::write(
        d.join("index.pov"),
        "plane { z, 0\n  pigment { image_map { ppm \"rgb.ppm\" filter 0, 0.5 } } }\n",
    )
    .unwrap();
    let o = strahl(&d, &["+Iindex.pov", "+Oout3.png", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("index.pov:2:13: error:") && err.contains("no palette"),
        "{err}"
    );
    assert!(!d.join("out3.png").exists());
    // A height field's image too (it was left out without a word).
    std::fs::write(
        d.join("field.pov"),
        "camera { location <0, 3, -3> look_at 0 }\nheight_field { png \"junk.png\" }\n",
    )
    .unwrap();
    let o = strahl(&d, &["+Ifield.pov", "+Oout4.png", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("field.pov:2:") && err.contains("cannot decode image"),
        "{err}"
    );
}

#[test]
fn check_exits_zero_only_for_good_scenes() {
    let d = tempdir("check");
    let good = scenes().join("csg.pov");
    assert!(strahl(&d, &["check", good.to_str().unwrap()])
        .status
        .success());
    std::fs::write(d.join("bad.pov"), "sphere { <0,0,0>, }\n").unwrap();
    assert_eq!(strahl(&d, &["check", "bad.pov"]).status.code(), Some(1));
}

#[test]
fn shards_merge_to_the_unsplit_image() {
    let d = tempdir("shards");
    let common = [
        scene_arg("antialias.pov"),
        "+W64".into(),
        "+H48".into(),
        "+A0.1".into(),
        "+J".into(),
        "-V".into(),
    ];
    let args = |extra: &[&str]| -> Vec<String> {
        common
            .iter()
            .cloned()
            .chain(extra.iter().map(|s| s.to_string()))
            .collect()
    };
    let run = |a: Vec<String>| {
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = strahl(&d, &refs);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    run(args(&["+Ofull.png", "+WT1"]));
    for k in 1..=3 {
        run(args(&[
            &format!("+Opart{k}.png"),
            "--shard",
            &format!("{k}/3"),
            "+WT2",
        ]));
    }
    let o = strahl(
        &d,
        &[
            "merge",
            "-o",
            "merged.png",
            "part3.png",
            "part1.png",
            "part2.png",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(d.join("full.png")).unwrap(),
        std::fs::read(d.join("merged.png")).unwrap()
    );

    // A missing part, an overlap and a part of another render are refused.
    let o = strahl(&d, &["merge", "-o", "m2.png", "part1.png", "part2.png"]);
    assert!(
        !o.status.success() && stderr(&o).contains("missing"),
        "{}",
        stderr(&o)
    );
    let o = strahl(
        &d,
        &[
            "merge",
            "-o",
            "m3.png",
            "part1.png",
            "part1.png",
            "part2.png",
            "part3.png",
        ],
    );
    assert!(
        !o.status.success() && stderr(&o).contains("overlap"),
        "{}",
        stderr(&o)
    );
    run(vec![
        scene_arg("csg.pov"),
        "+W64".into(),
        "+H48".into(),
        "-V".into(),
        "+Oother.png".into(),
        "--shard".into(),
        "2/3".into(),
    ]);
    let o = strahl(
        &d,
        &[
            "merge",
            "-o",
            "m4.png",
            "part1.png",
            "other.png",
            "part3.png",
        ],
    );
    assert!(
        !o.status.success() && stderr(&o).contains("different scenes"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("m2.png").exists() && !d.join("m3.png").exists() && !d.join("m4.png").exists());
}

#[test]
fn interrupted_render_continues_with_plus_c() {
    let d = tempdir("resume");
    let base = [
        scene_arg("basic_sphere.pov"),
        "+W200".to_string(),
        "+H100".to_string(),
        "-V".to_string(),
    ];
    let mut full: Vec<String> = base.to_vec();
    full.push("+Ofull.png".into());
    let refs: Vec<&str> = full.iter().map(String::as_str).collect();
    assert!(strahl(&d, &refs).status.success());

    let mut part: Vec<String> = base.to_vec();
    part.push("+Oout.png".into());
    part.push("+WT1".into());
    let refs: Vec<&str> = part.iter().map(String::as_str).collect();
    let o = Command::new(env!("CARGO_BIN_EXE_strahl"))
        .current_dir(&d)
        .args(&refs)
        .env("STRAHL_STOP_AFTER_TILES", "5")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(d.join("out.png.strahl-state").exists());
    assert!(!d.join("out.png").exists());

    // Another scene's state is refused.
    let mut other = part.clone();
    other[0] = scene_arg("csg.pov");
    other.push("+C".into());
    let refs: Vec<&str> = other.iter().map(String::as_str).collect();
    let o = strahl(&d, &refs);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("another scene or other options"),
        "{}",
        stderr(&o)
    );

    part.push("+C".into());
    let refs: Vec<&str> = part.iter().map(String::as_str).collect();
    let o = strahl(&d, &refs);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(d.join("full.png")).unwrap(),
        std::fs::read(d.join("out.png")).unwrap()
    );
    assert!(!d.join("out.png.strahl-state").exists());
}

#[test]
fn animation_frames_are_numbered_and_shardable() {
    let d = tempdir("anim");
    let o = strahl(
        &d,
        &[
            &scene_arg("animation.pov"),
            "+Oanim.png",
            "+W32",
            "+H24",
            "+KFI1",
            "+KFF12",
            "+SF2",
            "+EF4",
            "-V",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["anim02.png", "anim03.png", "anim04.png"] {
        assert!(d.join(f).exists(), "{f}");
    }
    assert!(!d.join("anim01.png").exists() && !d.join("anim05.png").exists());
    assert_ne!(
        std::fs::read(d.join("anim02.png")).unwrap(),
        std::fs::read(d.join("anim04.png")).unwrap()
    );
    // Shard 2 of 6 of 12 frames renders frames 3 and 4, identical to the plain render.
    std::fs::create_dir_all(d.join("sh")).unwrap();
    let o = strahl(
        &d,
        &[
            &scene_arg("animation.pov"),
            "+Osh/anim.png",
            "+W32",
            "+H24",
            "+KFI1",
            "+KFF12",
            "--shard",
            "2/6",
            "-V",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(d.join("sh"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["anim03.png", "anim04.png"]);
    assert_eq!(
        std::fs::read(d.join("sh/anim03.png")).unwrap(),
        std::fs::read(d.join("anim03.png")).unwrap()
    );
}

#[test]
fn shell_out_commands_are_refused() {
    let d = tempdir("shellout");
    std::fs::write(
        d.join("r.ini"),
        format!(
            "Input_File_Name={}\nPre_Scene_Command=touch pwned\nWidth=8\nHeight=8\n",
            scenes().join("basic_sphere.pov").display()
        ),
    )
    .unwrap();
    let o = strahl(&d, &["r.ini", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("refused"), "{}", stderr(&o));
    assert!(!d.join("pwned").exists());
    // Allowed explicitly, the command runs.
    let o = strahl(&d, &["r.ini", "-V", "--allow-shellout"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("pwned").exists());
}

#[test]
fn absurd_image_size_is_refused_quickly() {
    let d = tempdir("huge");
    let o = strahl(
        &d,
        &[&scene_arg("basic_sphere.pov"), "+W200000", "+H200000", "-V"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("memory budget"), "{}", stderr(&o));
}

#[test]
fn ini_files_set_options() {
    let d = tempdir("ini");
    std::fs::write(
        d.join("r.ini"),
        format!("; a comment\n[Section]\nInput_File_Name={}\nOutput_File_Name=x.png\nWidth=16\nHeight=12\nAntialias=on\n", scenes().join("basic_sphere.pov").display()),
    )
    .unwrap();
    let o = strahl(&d, &["r.ini", "-V"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dec = png::Decoder::new(std::fs::File::open(d.join("x.png")).unwrap());
    let r = dec.read_info().unwrap();
    assert_eq!((r.info().width, r.info().height), (16, 12));
}

#[test]
fn memory_budget_gives_located_errors() {
    let d = tempdir("memory");
    std::fs::write(d.join("huge.pov"), "#declare A = array[2000000000];\n").unwrap();
    let start = std::time::Instant::now();
    let o = strahl(&d, &["+Ihuge.pov", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("huge.pov:1:"), "{}", stderr(&o));
    assert!(start.elapsed().as_secs() < 10);
    std::fs::write(d.join("mid.pov"), "#declare A = array[10000000];\n").unwrap();
    let o = strahl(&d, &["+Imid.pov", "+Ook.png", "+W8", "+H8", "-V"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = strahl(
        &d,
        &["+Imid.pov", "+W8", "+H8", "-V", "--max-memory", "16M"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("mid.pov:1:"), "{}", stderr(&o));
    let o = strahl(
        &d,
        &["+Imid.pov", "+W4000", "+H4000", "-V", "--max-memory", "64M"],
    );
    assert!(stderr(&o).contains("memory budget"), "{}", stderr(&o));
    assert!(!d.join("mid.png").exists());
    // A huge str() width is charged before it is formatted (found by the
    // parser fuzz target: an allocation too big to attempt).
    std::fs::write(d.join("wide.pov"), "#declare S = str(1, 1e18, 0);\n").unwrap();
    let o = strahl(&d, &["+Iwide.pov", "+W8", "+H8", "-V"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("wide.pov:1:14"), "{}", stderr(&o));
}

#[test]
fn trace_inside_and_extents_use_the_renderers_geometry() {
    let d = tempdir("queries");
    std::fs::write(
        d.join("q.pov"),
        "#declare S = union { sphere { 0, 1 } box { <2,-1,-1>, <3,1,1> } }\n#declare N = <0,0,0>;\n\
         #declare P = trace(S, <0,0,-5>, <0,0,1>, N);\n\
         #debug concat(\"P=\", vstr(3, P, \",\", 0, 3), \" N=\", vstr(3, N, \",\", 0, 3), \" in=\", str(inside(S, <2.5,0,0>),0,0), \" max=\", vstr(3, max_extent(S), \",\", 0, 1), \"\\n\")\n",
    )
    .unwrap();
    let o = strahl(&d, &["check", "q.pov"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("P=0.000,0.000,-1.000 N=0.000,0.000,-1.000 in=1 max=3.0,1.0,1.0"),
        "{}",
        stderr(&o)
    );
}

/// A chain of declared functions, each calling the one before, evaluates
/// by recursion: 9000 levels render (they were walked again at every call
/// site, quadratic in the chain), and a chain deeper than the limit is a
/// located error, not a stack overflow on a render thread.
#[test]
fn deep_function_chains_render_or_are_located_errors() {
    let d = tempdir("deepfn");
    let chain = |n: usize| {
        let mut s = String::from(
            "camera { location <0,0,-4> look_at 0 }\nlight_source { <5,5,-10> rgb 1 }\n\
             #declare F0 = function { x }\n",
        );
        for i in 1..n {
            s += &format!("#declare F{i} = function {{ F{}(x,y,z)*1.0001 }}\n", i - 1);
        }
        s += &format!(
            "sphere {{ 0, 1 pigment {{ function {{ F{}(x,y,z) }} }} }}\n",
            n - 1
        );
        s
    };
    std::fs::write(d.join("ok.pov"), chain(9000)).unwrap();
    let o = strahl(&d, &["+Iok.pov", "+W8", "+H8", "+Ook.png", "-V"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("ok.png").exists());
    std::fs::write(d.join("deep.pov"), chain(10_000)).unwrap();
    let o = strahl(&d, &["+Ideep.pov", "+W8", "+H8", "+Odeep.png", "-V"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "deep.pov:10003:34: error: this function nests 10001 levels deep (the functions \
             it calls, their patterns and pigments), deeper than 10000"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("deep.png").exists());
}

/// A declared object used inside its own new value deepens the tree without
/// nesting braces: 2000 levels of CSG must render (building the geometry,
/// tracing camera, shadow and reflected rays through it, hashing the scene
/// for a shard and freeing it), not overflow a stack.
#[test]
fn deep_object_tree_renders() {
    let d = tempdir("deep");
    std::fs::write(
        d.join("deep.pov"),
        "camera { location <0,0,-10> look_at 0 }\n\
         light_source { <5,5,-10> rgb 1 }\n\
         #declare A = sphere { 0, 1 }\n\
         #for (i, 1, 2000)\n\
         #switch (mod(i, 4))\n\
         #case (0) #declare A = intersection { object { A } sphere { 0, 1.5 } } #break\n\
         #case (1) #declare A = union { object { A } sphere { 0.001*y, 0.9 } } #break\n\
         #case (2) #declare A = difference { object { A } sphere { 5*x, 0.1 } } #break\n\
         #case (3) #declare A = merge { object { A } sphere { 0, 0.5 } clipped_by { sphere { 0, 2 } } } #break\n\
         #end\n\
         #end\n\
         object { A pigment { rgb 1 } finish { reflection 0.3 } }\n\
         plane { y, -2 pigment { rgb 1 } }\n",
    )
    .unwrap();
    for args in [
        &["+Ideep.pov", "+W8", "+H8", "+Ofull.png", "-V"][..],
        &[
            "+Ideep.pov",
            "+W8",
            "+H8",
            "+Opart.png",
            "--shard",
            "1/2",
            "-V",
        ][..],
    ] {
        let o = strahl(&d, args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert!(d.join("full.png").exists() && d.join("part.png").exists());
}

/// Declared maps are shared, so a tree that uses the level below twice
/// has 2^n paths through n maps, and a chain of moved declared values
/// (`pigment { checker pigment { Q } pigment { rgb 0 } scale 1.001 }`)
/// kept copying the levels below: 40 doubling levels of pigments (moved
/// differently on each path), normals and textures, and 6000 moved levels,
/// render (they took 2^40 preparation steps, and 6000^2/2 copies).
#[test]
fn shared_maps_render_in_the_number_of_maps() {
    let d = tempdir("sharedmaps");
    std::fs::write(
        d.join("maps.pov"),
        "camera { location <0,0,-4> look_at 0 }\n\
         light_source { <5,5,-10> rgb 1 }\n\
         #declare P = pigment { gradient x }\n\
         #declare N = normal { bumps 0.5 scale 0.1 }\n\
         #declare T = texture { pigment { rgb <1,0.8,0.2> transmit 0.2 } normal { N } }\n\
         #declare Q = pigment { rgb 1 }\n\
         #for (I, 1, 40)\n\
         #declare P = pigment { checker pigment { P } pigment { P rotate 90*z } scale 1.01 }\n\
         #declare N = normal { hexagon normal { N } normal { N } normal { N } rotate 10*y }\n\
         #declare T = texture { checker texture { T } texture { T } scale 1.01 }\n\
         #end\n\
         #for (I, 1, 6000)\n\
         #declare Q = pigment { checker pigment { Q } pigment { rgb 0 } scale 1.001 }\n\
         #end\n\
         sphere { -x, 0.5 pigment { P } rotate 5*y }\n\
         sphere { x, 0.5 pigment { rgb 1 } normal { N } }\n\
         sphere { y, 0.5 texture { T } translate 0.1*y }\n\
         sphere { -y, 0.5 pigment { Q } }\n",
    )
    .unwrap();
    let o = strahl(&d, &["+Imaps.pov", "+W160", "+H120", "+Omaps.png", "-V"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("maps.png").exists());
}

#[test]
fn messages_after_unterminated_debug_text_start_their_own_line() {
    let d = tempdir("debugline");
    std::fs::write(
        d.join("a.pov"),
        "#debug \"no line break\"\nsphere { 0, 1 pigment { rgb 1 } }\n",
    )
    .unwrap();
    let o = strahl(&d, &["+Ia.pov", "+Oa.png", "+W2", "+H2", "-D"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("no line break\nstrahl: "), "{err}");
    std::fs::write(d.join("b.pov"), "#debug \"x\"\n#error \"stop\"\n").unwrap();
    let o = strahl(&d, &["check", "b.pov"]);
    let err = stderr(&o);
    assert!(err.starts_with("x\nb.pov:2:"), "{err}");
    // Text that ends its own line gets no blank line after it.
    std::fs::write(d.join("c.pov"), "#debug \"y\\n\"\n#error \"stop\"\n").unwrap();
    let err = stderr(&strahl(&d, &["check", "c.pov"]));
    assert!(err.starts_with("y\nc.pov:2:"), "{err}");
}
