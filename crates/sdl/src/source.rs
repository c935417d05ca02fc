//! Source files and positions.
//!
//! Every token carries a [`Span`] (file id and byte range); line and column
//! are computed here only when a diagnostic is printed. The map also owns the
//! include search: a name is tried in the folder of the including file, then
//! the scene's folder, then each library path in order (POV-Ray's rule for
//! `#include "name"` and for image, font and mesh file names).

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

pub use scene::Span;

/// Index of a file in the [`SourceMap`].
pub type FileId = u32;

#[derive(Debug, Clone)]
pub struct SourceFile {
    /// The name as the user or the scene wrote it (used in messages).
    pub name: String,
    pub path: PathBuf,
    pub text: Arc<str>,
    /// Byte offsets of line starts, computed when a diagnostic first needs
    /// them (most parses print none).
    line_starts: OnceLock<Vec<u32>>,
}

impl SourceFile {
    fn new(name: String, path: PathBuf, text: Arc<str>) -> Self {
        SourceFile {
            name,
            path,
            text,
            line_starts: OnceLock::new(),
        }
    }

    fn line_starts(&self) -> &[u32] {
        self.line_starts.get_or_init(|| {
            let mut v = vec![0];
            v.extend(
                self.text
                    .bytes()
                    .enumerate()
                    .filter(|&(_, b)| b == b'\n')
                    .map(|(i, _)| i as u32 + 1),
            );
            v
        })
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: u32) -> (usize, usize) {
        let starts = self.line_starts();
        let line = match starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = starts[line] as usize;
        let end = (offset as usize).min(self.text.len());
        let col = self
            .text
            .get(start..end)
            .map_or(end - start, |s| s.chars().count());
        (line + 1, col + 1)
    }

    /// The text of a 1-based line, without its line break.
    pub fn line_text(&self, line: usize) -> &str {
        let starts = self.line_starts();
        let Some(&start) = starts.get(line.wrapping_sub(1)) else {
            return "";
        };
        let end = starts.get(line).map_or(self.text.len(), |&e| e as usize);
        self.text
            .get(start as usize..end)
            .unwrap_or("")
            .trim_end_matches(['\n', '\r'])
    }
}

/// All files read while parsing a scene.
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn new() -> Self {
        SourceMap::default()
    }

    pub fn add(&mut self, name: String, path: PathBuf, text: Arc<str>) -> FileId {
        self.files.push(SourceFile::new(name, path, text));
        (self.files.len() - 1) as FileId
    }

    pub fn file(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id as usize)
    }

    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// `name:line:col` of the start of a span.
    pub fn location(&self, span: Span) -> String {
        match self.file(span.file) {
            Some(f) => {
                let (l, c) = f.line_col(span.start);
                format!("{}:{}:{}", f.name, l, c)
            }
            None => "<unknown>".to_string(),
        }
    }
}

/// Finds `name` the way POV-Ray does: absolute names as given; relative
/// names in `first` (the including file's folder), then in each of `dirs`.
/// POV-Ray also tries a few extensions for include files when the name has
/// none; `exts` lists those tried after the bare name.
pub fn resolve(
    name: &str,
    first: Option<&Path>,
    dirs: &[PathBuf],
    exts: &[&str],
) -> Option<PathBuf> {
    let p = Path::new(name);
    let try_one = |base: &Path| -> Option<PathBuf> {
        let cand = base.join(p);
        if cand.is_file() {
            return Some(cand);
        }
        if p.extension().is_none() {
            for e in exts {
                let c = base.join(format!("{name}{e}"));
                if c.is_file() {
                    return Some(c);
                }
            }
        }
        None
    };
    if p.is_absolute() {
        return try_one(Path::new(""));
    }
    // The including file's folder is often the scene folder, which also
    // heads `dirs`; each folder is probed once (a failed probe is a stat).
    let order: Vec<&Path> = first
        .into_iter()
        .chain(dirs.iter().map(|d| d.as_path()))
        .collect();
    order
        .iter()
        .enumerate()
        .filter(|&(i, d)| !order[..i].contains(d))
        .find_map(|(_, d)| try_one(d))
}

/// File bytes as text: valid UTF-8 as is (validated quickly), anything
/// else with invalid sequences replaced, as POV-Ray reads bytes anyway.
pub fn decode(bytes: Vec<u8>) -> String {
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let mut m = SourceMap::new();
        let id = m.add("a.pov".into(), "a.pov".into(), "ab\ncdé\nx".into());
        let f = m.file(id).unwrap();
        assert_eq!(f.line_col(0), (1, 1));
        assert_eq!(f.line_col(4), (2, 2));
        assert_eq!(f.line_col(8), (3, 1));
        assert_eq!(f.line_text(2), "cdé");
        assert_eq!(m.location(Span::new(id, 3, 4)), "a.pov:2:1");
    }
}
