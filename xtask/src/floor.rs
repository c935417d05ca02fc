//! The regression floor: sample scenes strahl must keep matching.
//!
//! A floor file lists scene names (as in `summary.tsv`), one a line, `#`
//! comments allowed. A listed scene fails the floor unless both renderers
//! rendered it and its mean FLIP is at most [`FLOOR_THRESHOLD`].

use crate::report::SceneResult;
use anyhow::{Context, Result};
use std::path::Path;

pub const FLOOR_THRESHOLD: f64 = 0.10;

/// Each listed scene that fails, with why.
pub fn check(floor: &[String], results: &[SceneResult]) -> Vec<(String, String)> {
    floor
        .iter()
        .filter_map(|name| {
            let Some(r) = results.iter().find(|r| &r.scene == name) else {
                return Some((name.clone(), "not run".into()));
            };
            if r.matches_within(FLOOR_THRESHOLD) {
                return None;
            }
            let why = match r.flip {
                Some(f) => format!("mean FLIP {f:.4} > {FLOOR_THRESHOLD:.2}"),
                None => format!(
                    "strahl {}, POV-Ray {}{}",
                    r.strahl.status.as_str(),
                    r.povray.status.as_str(),
                    r.note
                        .as_deref()
                        .map_or(String::new(), |n| format!(" ({n})"))
                ),
            };
            Some((name.clone(), why))
        })
        .collect()
}

/// The scenes that currently match within the floor threshold, sorted.
pub fn matching(results: &[SceneResult]) -> Vec<&str> {
    let mut names: Vec<&str> = results
        .iter()
        .filter(|r| r.matches_within(FLOOR_THRESHOLD))
        .map(|r| r.scene.as_str())
        .collect();
    names.sort_unstable();
    names
}

pub fn write(path: &Path, results: &[SceneResult]) -> Result<usize> {
    let names = matching(results);
    let mut text = format!(
        "# Sample scenes strahl must match within mean FLIP {FLOOR_THRESHOLD:.2}.\n\
         # Written by `cargo xtask conformance --write-floor`; checked by `--floor`.\n"
    );
    for name in &names {
        text.push_str(name);
        text.push('\n');
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)?;
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    Ok(names.len())
}
