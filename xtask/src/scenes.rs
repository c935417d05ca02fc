//! Finding POV-Ray's sample scenes and selecting among them.
//!
//! Scenes are named by their path relative to the scenes folder, with `/`
//! separators (`advanced/chess2.pov`); selection lists and the regression
//! floor use the same names.

use anyhow::{bail, Context, Result};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Where Debian's `povray-examples` puts the sample scenes (a symlink into
/// `/usr/share/doc/povray/examples`).
pub const DEFAULT_SCENES_DIR: &str = "/usr/share/povray-3.7/scenes";
/// Where Debian's `povray-includes` puts the standard include files.
pub const DEFAULT_INCLUDE_DIR: &str = "/usr/share/povray-3.7/include";
pub const INSTALL_HINT: &str = "install POV-Ray 3.7 and its samples with: \
     apt-get install povray povray-includes povray-examples";

/// A sample scene: its name and where it is.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Scene {
    /// Path relative to the scenes folder, `/`-separated.
    pub name: String,
    pub path: PathBuf,
}

/// The first path component of a scene name (`advanced`), or `.` for a
/// scene at the top of the scenes folder.
pub fn top_folder(name: &str) -> &str {
    match name.split_once('/') {
        Some((first, _)) => first,
        None => ".",
    }
}

/// Every `*.pov` under `root`, following symlinks, sorted by name.
pub fn discover(root: &Path) -> Result<Vec<Scene>> {
    if !root.is_dir() {
        bail!(
            "no POV-Ray sample scenes at {}; {INSTALL_HINT}",
            root.display()
        );
    }
    let mut scenes = Vec::new();
    let mut visited = BTreeSet::new();
    walk(root, root, &mut visited, &mut scenes)?;
    scenes.sort();
    Ok(scenes)
}

fn walk(
    root: &Path,
    dir: &Path,
    visited: &mut BTreeSet<PathBuf>,
    out: &mut Vec<Scene>,
) -> Result<()> {
    // Symlinked folders could form a cycle; visit each real folder once.
    let real = dir
        .canonicalize()
        .with_context(|| format!("resolving {}", dir.display()))?;
    if !visited.insert(real) {
        return Ok(());
    }
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .collect();
    entries.sort();
    for path in entries {
        // `metadata` follows symlinks, unlike `DirEntry::file_type`.
        let Ok(meta) = std::fs::metadata(&path) else {
            continue;
        };
        if meta.is_dir() {
            walk(root, &path, visited, out)?;
        } else if meta.is_file()
            && path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("pov"))
        {
            if let Some(name) = relative_name(root, &path) {
                out.push(Scene { name, path });
            }
        }
    }
    Ok(())
}

fn relative_name(root: &Path, path: &Path) -> Option<String> {
    let rel = path.strip_prefix(root).ok()?;
    let parts: Option<Vec<&str>> = rel.components().map(|c| c.as_os_str().to_str()).collect();
    Some(parts?.join("/"))
}

/// Reads a list file: one entry a line, `#` starts a comment, blank lines
/// are skipped.
pub fn read_list(path: &Path) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading list {}", path.display()))?;
    Ok(parse_list(&text))
}

pub fn parse_list(text: &str) -> Vec<String> {
    text.lines()
        .map(|line| line.split('#').next().unwrap_or("").trim())
        .filter(|line| !line.is_empty())
        .map(str::to_string)
        .collect()
}

/// Scene-selection patterns: a scene is selected when any pattern matches
/// its name, or, for a pattern without `/`, its file name. With no
/// patterns, everything is selected.
#[derive(Default, Debug)]
pub struct Selection {
    patterns: Vec<String>,
}

impl Selection {
    pub fn add(&mut self, pattern: impl Into<String>) {
        self.patterns.push(pattern.into());
    }

    pub fn matches(&self, name: &str) -> bool {
        if self.patterns.is_empty() {
            return true;
        }
        let file_name = name.rsplit('/').next().unwrap_or(name);
        self.patterns
            .iter()
            .any(|p| glob_match(p, name) || (!p.contains('/') && glob_match(p, file_name)))
    }

    /// Patterns that matched none of `names`: usually typos worth a warning.
    pub fn unmatched<'a>(&'a self, names: &[&str]) -> Vec<&'a str> {
        self.patterns
            .iter()
            .filter(|p| {
                let single = Selection {
                    patterns: vec![(*p).clone()],
                };
                !names.iter().any(|n| single.matches(n))
            })
            .map(String::as_str)
            .collect()
    }
}

/// Files matching `pattern` (`dir/sub/*.pov`: globs in the file name only)
/// under `root`, as (`dir/name`, path), sorted by name.
pub fn files_matching(root: &Path, pattern: &str) -> Vec<(String, PathBuf)> {
    let (dir, file_pattern) = pattern.rsplit_once('/').unwrap_or((".", pattern));
    let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
        return Vec::new();
    };
    let mut found: Vec<(String, PathBuf)> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            (glob_match(file_pattern, &name) && e.path().is_file())
                .then(|| (format!("{dir}/{name}"), e.path()))
        })
        .collect();
    found.sort();
    found
}

/// Shell-style glob on `/`-separated names: `*` and `?` stay within one
/// path component, `**` spans any number of components, `[abc]` and
/// `[a-z]` match one character of a set.
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    glob_at(&p, &n)
}

fn glob_at(p: &[char], n: &[char]) -> bool {
    match p.first() {
        None => n.is_empty(),
        Some('*') if p.get(1) == Some(&'*') => {
            // `**/` may also match nothing at all: `a/**/b` matches `a/b`.
            let rest = &p[2..];
            if let Some(after_slash) = rest.strip_prefix(&['/']) {
                if glob_at(after_slash, n) {
                    return true;
                }
            }
            (0..=n.len()).any(|i| glob_at(rest, &n[i..]))
        }
        Some('*') => {
            let rest = &p[1..];
            let limit = n.iter().position(|&c| c == '/').unwrap_or(n.len());
            (0..=limit).any(|i| glob_at(rest, &n[i..]))
        }
        Some('?') => n.first().is_some_and(|&c| c != '/') && glob_at(&p[1..], &n[1..]),
        Some('[') => match (n.first(), class_end(p)) {
            (Some(&c), Some(end)) => {
                c != '/' && class_matches(&p[1..end], c) && glob_at(&p[end + 1..], &n[1..])
            }
            (Some(&c), None) => c == '[' && glob_at(&p[1..], &n[1..]),
            (None, _) => false,
        },
        Some(&literal) => n.first() == Some(&literal) && glob_at(&p[1..], &n[1..]),
    }
}

fn class_end(p: &[char]) -> Option<usize> {
    // The first character after `[` (or `[!`) may be `]` itself.
    let start = if p.get(1) == Some(&'!') { 2 } else { 1 };
    (start + 1..p.len()).find(|&i| p[i] == ']')
}

fn class_matches(class: &[char], c: char) -> bool {
    let (negated, class) = match class.split_first() {
        Some(('!', rest)) => (true, rest),
        _ => (false, class),
    };
    let mut found = false;
    let mut i = 0;
    while i < class.len() {
        if i + 2 < class.len() && class[i + 1] == '-' {
            found |= (class[i]..=class[i + 2]).contains(&c);
            i += 3;
        } else {
            found |= class[i] == c;
            i += 1;
        }
    }
    found != negated
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs() {
        assert!(glob_match("advanced/*.pov", "advanced/chess2.pov"));
        assert!(!glob_match(
            "advanced/*.pov",
            "advanced/blocks/stackerday.pov"
        ));
        assert!(glob_match("advanced/**", "advanced/blocks/stackerday.pov"));
        assert!(glob_match("**/*.pov", "a.pov"));
        assert!(glob_match("a/**/b.pov", "a/b.pov"));
        assert!(glob_match("a/**/b.pov", "a/x/y/b.pov"));
        assert!(glob_match("chess?.pov", "chess2.pov"));
        assert!(!glob_match("chess?.pov", "chess.pov"));
        assert!(glob_match("[a-c]*.pov", "biscuit.pov"));
        assert!(!glob_match("[!a-c]*.pov", "biscuit.pov"));
        assert!(glob_match("x[", "x["));
        assert!(!glob_match("", "x"));
        assert!(glob_match("", ""));
    }

    #[test]
    fn selection_matches_names_and_file_names() {
        let mut sel = Selection::default();
        assert!(sel.matches("anything.pov"));
        sel.add("chess*");
        sel.add("objects/**");
        assert!(sel.matches("advanced/chess2.pov"));
        assert!(sel.matches("objects/blob.pov"));
        assert!(!sel.matches("advanced/abyss.pov"));
        assert_eq!(sel.unmatched(&["advanced/chess2.pov"]), vec!["objects/**"]);
    }

    #[test]
    fn lists_skip_comments_and_blanks() {
        let list = parse_list("# header\n\nadvanced/chess2.pov  # fast\n  objects/blob.pov\n");
        assert_eq!(list, vec!["advanced/chess2.pov", "objects/blob.pov"]);
    }

    #[test]
    fn discovery_follows_symlinks_and_sorts() {
        let dir = crate::testutil::temp_dir("discover");
        let real = dir.join("real");
        std::fs::create_dir_all(real.join("sub")).unwrap();
        std::fs::write(real.join("b.pov"), "").unwrap();
        std::fs::write(real.join("sub/a.POV"), "").unwrap();
        std::fs::write(real.join("notes.txt"), "").unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(&real, dir.join("link")).unwrap();
        let root = if cfg!(unix) { dir.join("link") } else { real };
        let names: Vec<String> = discover(&root)
            .unwrap()
            .into_iter()
            .map(|s| s.name)
            .collect();
        assert_eq!(names, vec!["b.pov", "sub/a.POV"]);
        assert!(discover(&dir.join("missing")).is_err());
    }
}
