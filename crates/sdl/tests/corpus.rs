//! The stable stand-in for fuzzing (issue 3 item 6): every corpus scene is
//! truncated and mutated deterministically, and each variant must parse or
//! fail with a located diagnostic: never panic, never overflow the stack,
//! never run on past the token budget.
//!
//! The corpus is `tests/scenes`, the diagnostics scenes and the seeds of
//! `fuzz/corpus`, so the run takes seconds. `STRAHL_CORPUS=DIR` adds the
//! `.pov` files below DIR (for example POV-Ray's sample scenes) for a
//! longer run.

use std::path::{Path, PathBuf};

use sdl::{parse_str, ParseOptions};

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out);
        } else if p
            .extension()
            .is_some_and(|e| e == "pov" || e == "inc" || e == "txt")
        {
            out.push(p);
        }
    }
}

fn corpus() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    collect(&root.join("../../tests/scenes"), &mut files);
    collect(&root.join("tests/diagnostics"), &mut files);
    collect(&root.join("../../fuzz/corpus"), &mut files);
    if let Some(extra) = std::env::var_os("STRAHL_CORPUS") {
        collect(Path::new(&extra), &mut files);
    }
    files
}

/// Larger corpus files are skipped.
const MAX_FILE: usize = 256 << 10;

/// Bytes that most often change the meaning of a scene.
const MUTANTS: &[u8] = b"{}()<>[]#\"/*;,.-0e\n\xff";

/// The deterministic variants of one scene, made one at a time: prefixes
/// every 64 bytes (at most 256 of them, spread evenly over a large file),
/// byte replacements at scattered offsets, and the scene with one line
/// removed (every fifth line, at most 256 of them).
fn variants(text: &[u8]) -> impl Iterator<Item = Vec<u8>> + '_ {
    let step = (text.len() / 256).max(64);
    let prefixes = (0..text.len())
        .step_by(step)
        .map(|end| text[..end].to_vec());
    let flips = (0..if text.is_empty() { 0 } else { 48usize }).map(|k| {
        let mut v = text.to_vec();
        let at = (k * 7919 + 13) % v.len();
        v[at] = MUTANTS[k % MUTANTS.len()];
        v
    });
    let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
    let line_step = (lines.len() / 256).max(5);
    let removals = (0..lines.len()).step_by(line_step).map(move |skip| {
        let mut v = Vec::with_capacity(text.len());
        for (i, l) in lines.iter().enumerate() {
            if i != skip {
                v.extend_from_slice(l);
                v.push(b'\n');
            }
        }
        v
    });
    prefixes.chain(flips).chain(removals)
}

#[test]
fn mutated_and_truncated_scenes_never_panic() {
    let opts = ParseOptions {
        max_tokens: 2_000_000,
        max_memory: 256 << 20,
        // A variant may `#fopen` a file for writing: refused, so nothing is
        // created, not even in the scratch folder.
        scene_dir_writable: false,
        ..ParseOptions::default()
    };
    let files = corpus();
    // Includes and reads resolve in an empty folder, not the source tree.
    let scratch = std::env::temp_dir().join(format!("strahl-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch folder");
    std::env::set_current_dir(&scratch).expect("enter scratch folder");
    assert!(files.len() >= 10, "corpus too small: {}", files.len());
    let mut runs = 0usize;
    for f in &files {
        let text = std::fs::read(f).expect("corpus file");
        // Generated meshes (the mesh_camera demos write 14 MB includes)
        // would take minutes per variant and test nothing new.
        if text.len() > MAX_FILE {
            continue;
        }
        let verbose = std::env::var_os("STRAHL_CORPUS").is_some();
        for (i, v) in variants(&text).enumerate() {
            if verbose {
                eprintln!("{} variant {i}", f.display());
            }
            let src = String::from_utf8_lossy(&v);
            runs += 1;
            if let Err(e) = parse_str("mutant.pov", &src, &opts) {
                assert_ne!(
                    e.error.message,
                    "the parser panicked",
                    "{}: the parser panicked on this variant:\n{src}",
                    f.display()
                );
                // Every failure is a diagnostic that renders with a location.
                let shown = e.error.render(&e.sources);
                assert!(shown.contains(": error: "), "{shown}");
            }
        }
    }
    let created: Vec<_> = std::fs::read_dir(&scratch)
        .map(|rd| rd.flatten().map(|e| e.file_name()).collect())
        .unwrap_or_default();
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(
        created.is_empty(),
        "the variants created files: {created:?}"
    );
    assert!(runs > 500, "only {runs} variants");
}
