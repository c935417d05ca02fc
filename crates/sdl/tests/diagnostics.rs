//! Diagnostics snapshots: every `tests/diagnostics/NAME.pov` is parsed and
//! its warnings and error, rendered, must equal `NAME.stderr` exactly.
//! Run with `STRAHL_BLESS=1` to rewrite the snapshots.

use std::path::Path;

fn render(path: &Path) -> String {
    let opts = sdl::ParseOptions::default();
    let mut out = String::new();
    match sdl::parse_file(path, &opts) {
        Ok(p) => {
            for w in &p.warnings {
                out.push_str(&w.render(&p.sources));
            }
            out.push_str("(no error)\n");
        }
        Err(f) => {
            for w in &f.warnings {
                out.push_str(&w.render(&f.sources));
            }
            out.push_str(&f.error.render(&f.sources));
        }
    }
    out
}

#[test]
fn diagnostics_match_snapshots() {
    let dir = Path::new("tests/diagnostics");
    let bless = std::env::var_os("STRAHL_BLESS").is_some();
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("tests/diagnostics exists")
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    let mut failures = Vec::new();
    let mut count = 0;
    for p in entries
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "pov"))
    {
        count += 1;
        let got = render(&p);
        let snap = p.with_extension("stderr");
        if bless {
            std::fs::write(&snap, &got).expect("write snapshot");
            continue;
        }
        let want = std::fs::read_to_string(&snap).unwrap_or_default();
        if got != want {
            failures.push(format!(
                "{}:\n--- expected\n{want}--- got\n{got}",
                p.display()
            ));
        }
    }
    assert!(count > 0);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
