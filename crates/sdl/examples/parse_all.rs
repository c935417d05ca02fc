//! Parses every `.pov` file under a folder (default: POV-Ray's sample
//! scenes) and every standard include file, and reports counts and the first
//! error of each failing file.
//!
//! ```text
//! cargo run -p sdl --example parse_all [-- FOLDER] [-v] [--size=WxH]
//! ```
//!
//! `--size` sets `image_width`/`image_height` (default 320x240); compare
//! parse times with POV-Ray's `+W1 +H1` runs using `--size=1x1`, since some
//! scenes build a mesh per pixel.

use std::path::{Path, PathBuf};
use std::time::Instant;

fn collect(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, ext, out);
        } else if p.extension().is_some_and(|e| e == ext) {
            out.push(p);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let verbose = args.iter().any(|a| a == "-v");
    let size = args
        .iter()
        .find_map(|a| a.strip_prefix("--size="))
        .and_then(|s| s.split_once('x'))
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
    let root = args
        .iter()
        .find(|a| !a.starts_with('-'))
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/share/povray-3.7/scenes"));
    let mut files = Vec::new();
    collect(&root, "pov", &mut files);
    let mut ok = 0;
    let mut reasons: std::collections::BTreeMap<String, usize> = Default::default();
    let start = Instant::now();
    for f in &files {
        let mut opts = sdl::ParseOptions::default();
        if let Some((w, h)) = size {
            opts.image_width = w;
            opts.image_height = h;
        }
        if let Some(d) = f.parent() {
            opts.library_paths.push(d.to_path_buf());
        }
        let t = Instant::now();
        match sdl::parse_file(f, &opts) {
            Ok(p) => {
                ok += 1;
                if verbose {
                    println!(
                        "ok   {} ({} objects, {} warnings, {:.2} ms)",
                        f.display(),
                        p.scene.objects.len(),
                        p.warnings.len(),
                        t.elapsed().as_secs_f64() * 1e3
                    );
                }
            }
            Err(e) => {
                let msg = e.error.render(&e.sources);
                let first = msg.lines().next().unwrap_or("").to_string();
                println!("FAIL {}\n     {first}", f.display());
                let reason = first
                    .split(": error: ")
                    .nth(1)
                    .unwrap_or(&first)
                    .to_string();
                let key: String = reason
                    .split('\'')
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(60)
                    .collect();
                *reasons.entry(key).or_default() += 1;
            }
        }
    }
    println!(
        "\nscenes: {ok} / {} parsed ({:.1}%) in {:.1} s",
        files.len(),
        100.0 * ok as f64 / files.len().max(1) as f64,
        start.elapsed().as_secs_f64()
    );
    let mut top: Vec<_> = reasons.into_iter().collect();
    top.sort_by_key(|e| std::cmp::Reverse(e.1));
    for (r, n) in top.iter().take(15) {
        println!("  {n:4}  {r}");
    }
    // Every standard include file on its own.
    let inc = Path::new("/usr/share/povray-3.7/include");
    let mut incs = Vec::new();
    collect(inc, "inc", &mut incs);
    let mut inc_ok = 0;
    for f in &incs {
        let text = format!(
            "#version 3.7;\n#include \"colors.inc\"\n#include \"shapes.inc\"\n#include \"{}\"\n",
            f.display()
        );
        match sdl::parse_str("include_test.pov", &text, &sdl::ParseOptions::default()) {
            Ok(_) => inc_ok += 1,
            Err(e) => println!(
                "FAIL {}\n     {}",
                f.display(),
                e.error.render(&e.sources).lines().next().unwrap_or("")
            ),
        }
    }
    println!("includes: {inc_ok} / {} parsed", incs.len());
}
