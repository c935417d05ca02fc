//! The file-access policy and the limits of issue 9 (docs/security.md):
//! each denied access or exceeded limit is a located error, and nothing is
//! written.

use std::path::{Path, PathBuf};

use sdl::{parse_file, ParseOptions};

/// A fresh folder tree `ROOT/scenes/NAME` with a sibling `ROOT/outside`.
fn sandbox(name: &str) -> (PathBuf, PathBuf) {
    let root = std::env::temp_dir().join(format!("strahl-sec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let scene = root.join("scenes").join(name);
    let outside = root.join("outside");
    std::fs::create_dir_all(&scene).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("secret.inc"), "#declare Secret = 42;\n").unwrap();
    (scene, outside)
}

/// Parses `text` as `DIR/scene.pov` and returns the rendered error.
fn error_of(dir: &Path, text: &str, opts: &ParseOptions) -> String {
    let path = dir.join("scene.pov");
    std::fs::write(&path, text).unwrap();
    match parse_file(&path, opts) {
        Ok(_) => panic!("the scene should fail:\n{text}"),
        Err(f) => f.error.render(&f.sources),
    }
}

fn parses(dir: &Path, text: &str, opts: &ParseOptions) {
    let path = dir.join("scene.pov");
    std::fs::write(&path, text).unwrap();
    if let Err(f) = parse_file(&path, opts) {
        panic!("{}", f.error.render(&f.sources));
    }
}

/// The error is located on `line:col` of the scene and says `what`.
fn assert_located(err: &str, line_col: &str, what: &str) {
    let first = err.lines().next().unwrap_or("");
    assert!(
        first.contains(&format!("scene.pov:{line_col}: error: ")) && first.contains(what),
        "expected `scene.pov:{line_col}: error: ...{what}...`, got:\n{err}"
    );
}

#[test]
fn include_by_traversal_is_refused() {
    let (scene, _) = sandbox("traversal");
    let e = error_of(
        &scene,
        "#version 3.7;\n#include \"../../outside/secret.inc\"\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:1", "is outside the permitted folders");
    assert!(e.contains("outside/secret.inc"), "{e}");
}

#[test]
fn absolute_paths_are_refused() {
    let (scene, outside) = sandbox("absolute");
    let src = format!(
        "#version 3.7;\n#include \"{}\"\n",
        outside.join("secret.inc").display()
    );
    let e = error_of(&scene, &src, &ParseOptions::default());
    assert_located(&e, "2:1", "reading");
    // The same file is fine once its folder is allowed.
    let opts = ParseOptions {
        allow_read: vec![outside.clone()],
        ..ParseOptions::default()
    };
    parses(&scene, &src, &opts);
}

#[cfg(unix)]
#[test]
fn symbolic_link_out_of_the_scene_folder_is_refused() {
    let (scene, outside) = sandbox("symlink");
    std::os::unix::fs::symlink(outside.join("secret.inc"), scene.join("link.inc")).unwrap();
    std::os::unix::fs::symlink(&outside, scene.join("linkdir")).unwrap();
    let e = error_of(
        &scene,
        "#version 3.7;\n#include \"link.inc\"\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:1", "is outside the permitted folders");
    let e = error_of(
        &scene,
        "#version 3.7;\n#fopen F \"linkdir/new.txt\" write\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:1", "writing");
    assert!(!outside.join("new.txt").exists());
    // Resolved folders are cached: a file of the scene folder read first
    // does not let a link beside it, or a file below a linked folder, pass.
    std::fs::write(scene.join("ok.inc"), "#declare Ok = 1;\n").unwrap();
    let e = error_of(
        &scene,
        "#version 3.7;\n#include \"ok.inc\"\n#include \"link.inc\"\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "3:1", "is outside the permitted folders");
    let e = error_of(
        &scene,
        "#version 3.7;\n#include \"ok.inc\"\n#include \"linkdir/secret.inc\"\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "3:1", "is outside the permitted folders");
    std::fs::create_dir_all(scene.join("sub")).unwrap();
    let e = error_of(
        &scene,
        "#version 3.7;\n#include \"ok.inc\"\n#include \"sub/../linkdir/secret.inc\"\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "3:1", "is outside the permitted folders");
}

/// A library path may be given through a linked folder; its plain files
/// are read without resolving it, but a link among them that leads out of
/// every permitted folder is still refused.
#[cfg(unix)]
#[test]
fn library_paths_as_given_and_links_in_them() {
    let (scene, outside) = sandbox("libpath");
    let lib = scene.parent().unwrap().join("lib-libpath");
    std::fs::create_dir_all(&lib).unwrap();
    std::fs::write(lib.join("plain.inc"), "#declare Plain = 1;\n").unwrap();
    std::os::unix::fs::symlink(outside.join("secret.inc"), lib.join("away.inc")).unwrap();
    let linked = scene.parent().unwrap().join("linked-libpath");
    let _ = std::fs::remove_file(&linked);
    std::os::unix::fs::symlink(&lib, &linked).unwrap();
    for dir in [&lib, &linked] {
        let opts = ParseOptions {
            library_paths: vec![dir.clone()],
            ..ParseOptions::default()
        };
        parses(
            &scene,
            "#version 3.7;\n#include \"plain.inc\"\n#if (Plain != 1) #error \"\" #end\n",
            &opts,
        );
        let e = error_of(
            &scene,
            "#version 3.7;\n#include \"plain.inc\"\n#include \"away\"\n",
            &opts,
        );
        assert_located(&e, "3:1", "is outside the permitted folders");
    }
}

#[test]
fn reading_with_fopen_outside_is_refused() {
    let (scene, _) = sandbox("fopen_read");
    let e = error_of(
        &scene,
        "#version 3.7;\n#fopen F \"../../outside/secret.inc\" read\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:1", "reading");
}

#[test]
fn writes_outside_are_refused_and_nothing_is_written() {
    let (scene, outside) = sandbox("write");
    for mode in ["write", "append"] {
        let target = outside.join(format!("{mode}.txt"));
        let src = format!(
            "#version 3.7;\n#fopen F \"{}\" {mode}\n#write(F, \"x\")\n",
            target.display()
        );
        let e = error_of(&scene, &src, &ParseOptions::default());
        assert_located(&e, "2:1", "writing");
        assert!(!target.exists(), "{} was created", target.display());
    }
    let e = error_of(
        &scene,
        "#version 3.7;\n#fopen F \"../../outside/t.txt\" write\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:1", "writing");
    assert!(!outside.join("t.txt").exists());
    // Inside the scene folder, and in an allowed folder, writing works.
    parses(
        &scene,
        "#version 3.7;\n#fopen F \"ok.txt\" write\n#write(F, \"x\")\n#fclose F\n",
        &ParseOptions::default(),
    );
    assert!(scene.join("ok.txt").exists());
    let opts = ParseOptions {
        allow_write: vec![outside.clone()],
        ..ParseOptions::default()
    };
    parses(
        &scene,
        "#version 3.7;\n#fopen F \"../../outside/ok.txt\" write\n#fclose F\n",
        &opts,
    );
    assert!(outside.join("ok.txt").exists());
}

/// With `scene_dir_writable` off (the fuzz targets and the corpus test)
/// a scene can write nowhere but in `allow_write`, and a refused `#fopen`
/// creates nothing.
#[test]
fn scene_folder_can_be_made_read_only() {
    let (scene, outside) = sandbox("readonly");
    let read_only = ParseOptions {
        scene_dir_writable: false,
        ..ParseOptions::default()
    };
    let e = error_of(
        &scene,
        "#version 3.7;\n#fopen F \"out.txt\" write\n#write(F, \"x\")\n",
        &read_only,
    );
    assert_located(&e, "2:1", "writing");
    assert!(!scene.join("out.txt").exists());
    let e = error_of(
        &scene,
        "#version 3.7;\n#fopen F \"out.txt\" append\n",
        &read_only,
    );
    assert_located(&e, "2:1", "writing");
    assert!(!scene.join("out.txt").exists());
    // Reading the folder still works, and allow_write still widens.
    std::fs::write(scene.join("in.inc"), "#declare A = 1;\n").unwrap();
    let opts = ParseOptions {
        allow_write: vec![outside.clone()],
        ..read_only
    };
    parses(
        &scene,
        "#version 3.7;\n#include \"in.inc\"\n#fopen F \"../../outside/w.txt\" write\n#fclose F\n",
        &opts,
    );
    assert!(outside.join("w.txt").exists());
}

#[test]
fn image_files_outside_are_refused() {
    let (scene, outside) = sandbox("image");
    std::fs::write(outside.join("a.png"), b"not really a png").unwrap();
    let e = error_of(
        &scene,
        "#version 3.7;\nplane { y, 0 pigment { image_map { png \"../../outside/a.png\" } } }\n",
        &ParseOptions::default(),
    );
    assert!(
        e.contains(": error: ") && e.contains("outside the permitted"),
        "{e}"
    );
}

#[test]
fn huge_array_is_a_located_error() {
    let (scene, _) = sandbox("array");
    let e = error_of(
        &scene,
        "#version 3.7;\n#declare A = array[2000000000];\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:14", "memory budget");
    let e = error_of(
        &scene,
        "#version 3.7;\n#declare A = array[100000][100000];\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:14", "memory budget");
}

#[test]
fn string_growth_is_bounded_by_the_budget() {
    let (scene, _) = sandbox("string");
    let opts = ParseOptions {
        max_memory: 64 << 20,
        ..ParseOptions::default()
    };
    let e = error_of(
        &scene,
        "#version 3.7;\n#declare S = \"0123456789abcdef\";\n#while (1)\n  #declare S = concat(S, S);\n#end\n",
        &opts,
    );
    assert_located(&e, "4:3", "memory budget");
}

#[test]
fn macro_recursion_is_a_located_error() {
    let (scene, _) = sandbox("recursion");
    let e = error_of(
        &scene,
        "#version 3.7;\n#macro R(N) R(N + 1) #end\nR(0)\n",
        &ParseOptions::default(),
    );
    assert_located(&e, "2:13", "nested deeper than 200 levels");
    assert!(e.contains("note: in macro R"), "{e}");
}

#[test]
fn include_recursion_is_a_located_error() {
    let (scene, _) = sandbox("include_depth");
    std::fs::write(scene.join("self.inc"), "#include \"self.inc\"\n").unwrap();
    let path = scene.join("scene.pov");
    std::fs::write(&path, "#version 3.7;\n#include \"self.inc\"\n").unwrap();
    let f = parse_file(&path, &ParseOptions::default()).expect_err("endless include");
    let e = f.error.render(&f.sources);
    assert!(
        e.starts_with("self.inc:1:1: error: macro calls and includes nested deeper than 200"),
        "{e}"
    );
    assert!(e.contains("note: included from"), "{e}");
}

#[test]
fn included_text_counts_against_the_budget() {
    let (scene, _) = sandbox("include_budget");
    std::fs::write(scene.join("big.inc"), "// ".repeat(100_000)).unwrap();
    let opts = ParseOptions {
        max_memory: 100_000,
        ..ParseOptions::default()
    };
    let e = error_of(&scene, "#version 3.7;\n#include \"big.inc\"\n", &opts);
    assert_located(&e, "2:1", "memory budget of 100000 bytes");
}

#[test]
fn deep_nesting_is_a_located_error_not_a_stack_overflow() {
    let (scene, _) = sandbox("nesting");
    let src = format!(
        "#version 3.7;\n#declare X = {}1{};\n",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let e = error_of(&scene, &src, &ParseOptions::default());
    assert_located(&e, "2:514", "nesting deeper than 500 levels");
    let src = format!("#version 3.7;\n{}", "union { ".repeat(5000));
    let e = error_of(&scene, &src, &ParseOptions::default());
    assert!(e.contains("nesting deeper than 500 levels"), "{e}");
}

/// The include search remembers what it probed, but a file the scene
/// writes is found afterwards (by `file_exists` and `#include`), and an
/// include reached through a symbolic link is read.
#[test]
fn files_written_during_the_parse_are_found() {
    let (scene, _) = sandbox("written");
    std::fs::write(scene.join("real.inc"), "#declare Linked = 5;\n").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(scene.join("real.inc"), scene.join("link.inc")).unwrap();
    #[cfg(not(unix))]
    std::fs::copy(scene.join("real.inc"), scene.join("link.inc")).unwrap();
    let path = scene.join("scene.pov");
    std::fs::write(
        &path,
        "#version 3.7;\n\
         #declare Before = file_exists(\"made.inc\");\n\
         #fopen F \"made.inc\" write\n\
         #write(F, \"#declare Made = 7;\\n\")\n\
         #fclose F\n\
         #declare After = file_exists(\"made.inc\");\n\
         #include \"made\"\n\
         #include \"link.inc\"\n\
         #debug concat(str(Before,0,0), \" \", str(After,0,0), \" \", str(Made,0,0), \" \", str(Linked,0,0), \"\\n\")\n",
    )
    .unwrap();
    match parse_file(&path, &ParseOptions::default()) {
        Ok(p) => assert_eq!(p.debug_output.concat(), "0 1 7 5\n"),
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    }
}

/// A file included, written anew and included again is read again, as
/// POV-Ray 3.7 does (it prints "first 1" then "second 2" for this scene).
#[test]
fn a_file_rewritten_during_the_parse_is_read_again() {
    let (scene, _) = sandbox("rewritten");
    let path = scene.join("scene.pov");
    std::fs::write(
        &path,
        "#version 3.7;\n\
         #fopen F \"gen.inc\" write\n\
         #write(F, \"#declare A = 1;\\n\")\n\
         #fclose F\n\
         #include \"gen.inc\"\n\
         #debug concat(\"first \", str(A,0,0), \"\\n\")\n\
         #fopen F \"gen.inc\" write\n\
         #write(F, \"#declare A = 2;\\n\")\n\
         #fclose F\n\
         #include \"gen.inc\"\n\
         #debug concat(\"second \", str(A,0,0), \"\\n\")\n",
    )
    .unwrap();
    match parse_file(&path, &ParseOptions::default()) {
        Ok(p) => assert_eq!(p.debug_output.concat(), "first 1\nsecond 2\n"),
        Err(f) => panic!("{}", f.error.render(&f.sources)),
    }
}
