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
    resolve_with(name, first, dirs, exts, &mut |p| p.is_file())
}

/// [`resolve`] with `is_file` answering whether a candidate path is a
/// file (the parser answers from what it has probed before).
pub fn resolve_with(
    name: &str,
    first: Option<&Path>,
    dirs: &[PathBuf],
    exts: &[&str],
    is_file: &mut dyn FnMut(&Path) -> bool,
) -> Option<PathBuf> {
    let p = Path::new(name);
    let mut try_one = |base: &Path| -> Option<PathBuf> {
        let cand = base.join(p);
        if is_file(&cand) {
            return Some(cand);
        }
        if p.extension().is_none() {
            for e in exts {
                let c = base.join(format!("{name}{e}"));
                if is_file(&c) {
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

/// A file's text, read into one allocation of the file's size: valid
/// UTF-8 as is (validated quickly), anything else with invalid sequences
/// replaced, as POV-Ray reads bytes anyway. (Reading into a `Vec` and
/// copying it into an `Arc<str>` touched every page of the text twice: a
/// template scene's dozen standard includes, 300 KB, cost about 60 page
/// faults more.)
pub fn read_text(path: &Path) -> std::io::Result<Arc<str>> {
    let bytes = read_bytes(path)?;
    Ok(if ascii(&bytes) || std::str::from_utf8(&bytes).is_ok() {
        // SAFETY: `str` has the layout of `[u8]`, and the bytes were just
        // checked to be UTF-8 (ASCII is); the pointer comes from
        // `Arc::into_raw` and goes back to an `Arc` once.
        unsafe { Arc::from_raw(Arc::into_raw(bytes) as *const str) }
    } else {
        String::from_utf8_lossy(&bytes).into()
    })
}

/// Whether `b` is all ASCII, 32 bytes a step (the standard includes are):
/// a fifth of the instructions of the UTF-8 check, which remains for the
/// rest.
fn ascii(b: &[u8]) -> bool {
    const HIGHS: u64 = 0x8080_8080_8080_8080;
    let word = |c: &[u8]| u64::from_le_bytes(c.try_into().expect("8 bytes"));
    let mut chunks = b.chunks_exact(32);
    for c in &mut chunks {
        if (word(&c[..8]) | word(&c[8..16]) | word(&c[16..24]) | word(&c[24..])) & HIGHS != 0 {
            return false;
        }
    }
    chunks.remainder().is_ascii()
}

/// Files up to this size are read by one `read`, without asking their
/// size first: most scenes and include files are smaller, and the `fstat`
/// that sized the buffer was a system call per file, 3 to 7 us when the
/// kernel's code is cold (at the start of a parse).
const FIRST_READ: usize = 16 << 10;

/// The bytes of a file in an `Arc` of their length.
///
/// A read of a file stops short of what it was asked for only at the end,
/// so a first read that leaves part of its `FIRST_READ` bytes unfilled has
/// read the whole file. A larger file is sized and the rest read straight
/// into an `Arc` of its length, with one byte past the expected end asked
/// for by the same call to show whether the file ended there (a second read
/// to see the end cost a system call per file).
#[cfg(unix)]
fn read_bytes(path: &Path) -> std::io::Result<Arc<[u8]>> {
    use std::os::fd::AsRawFd;
    let file = std::fs::File::open(path)?;
    let fd = file.as_raw_fd();
    let mut first: Vec<u8> = Vec::with_capacity(FIRST_READ);
    let n = loop {
        // SAFETY: `first` has room for FIRST_READ bytes, which `read` fills
        // with at most that many.
        let n = unsafe { libc::read(fd, first.as_mut_ptr().cast::<libc::c_void>(), FIRST_READ) };
        if n >= 0 {
            break n as usize;
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
        }
    };
    // SAFETY: `read` wrote the first `n` bytes (n <= FIRST_READ).
    unsafe { first.set_len(n) };
    if n < FIRST_READ {
        return Ok(Arc::from(first));
    }
    let len = file.metadata()?.len();
    let Ok(len) = usize::try_from(len) else {
        return std::fs::read(path).map(Arc::from);
    };
    if len < FIRST_READ {
        // It shrank after the first read: read it again the plain way.
        return std::fs::read(path).map(Arc::from);
    }
    let mut buf = Arc::<[u8]>::new_uninit_slice(len);
    let dst = Arc::get_mut(&mut buf).expect("a new Arc has no other owner");
    for (d, &b) in dst.iter_mut().zip(&first) {
        d.write(b);
    }
    drop(first);
    let mut filled = FIRST_READ;
    let mut probe = [0u8; 1];
    loop {
        let rest = len - filled;
        let parts = [
            libc::iovec {
                iov_base: dst[filled..].as_mut_ptr().cast::<libc::c_void>(),
                iov_len: rest,
            },
            libc::iovec {
                iov_base: probe.as_mut_ptr().cast::<libc::c_void>(),
                iov_len: 1,
            },
        ];
        // SAFETY: the two parts are `rest` writable bytes of `dst` and the
        // byte of `probe`, which `readv` fills with at most that many.
        let n = unsafe { libc::readv(fd, parts.as_ptr(), 2) };
        if n < 0 {
            let e = std::io::Error::last_os_error();
            if e.kind() == std::io::ErrorKind::Interrupted {
                continue;
            }
            return Err(e);
        }
        let n = n as usize;
        if n > rest {
            // The file grew while it was read: read it again the plain way.
            return std::fs::read(path).map(Arc::from);
        }
        if n == 0 && filled < len {
            // It shrank: keep what there is.
            // SAFETY: the first `filled` bytes were written above.
            let got = unsafe { std::slice::from_raw_parts(dst.as_ptr().cast::<u8>(), filled) };
            return Ok(Arc::from(got));
        }
        // A call that left the probe byte unfilled met the end (for a file
        // of exactly FIRST_READ bytes, the first call asks for the probe
        // byte alone).
        filled += n;
        if filled == len {
            break;
        }
    }
    // SAFETY: all `len` bytes were written, the first FIRST_READ from
    // `first`, the rest by `readv`.
    Ok(unsafe { buf.assume_init() })
}

#[cfg(not(unix))]
fn read_bytes(path: &Path) -> std::io::Result<Arc<[u8]>> {
    std::fs::read(path).map(Arc::from)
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

    #[test]
    fn ascii_finds_any_high_byte() {
        for n in [0, 1, 31, 32, 33, 64, 100] {
            let mut b = vec![b'a'; n];
            assert!(ascii(&b));
            for i in 0..n {
                b[i] = 0xc3;
                assert!(!ascii(&b), "length {n}, high byte at {i}");
                b[i] = b'a';
            }
        }
    }

    #[test]
    fn read_text_reads_whole_files_and_replaces_invalid_utf8() {
        let dir = std::env::temp_dir().join(format!("sdl-read-text-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cases: [(&[u8], &str); 4] = [
            (b"", ""),
            (b"sphere{0,1}\n", "sphere{0,1}\n"),
            ("// caf\u{e9}\n".as_bytes(), "// caf\u{e9}\n"),
            (b"a\xffb", "a\u{fffd}b"),
        ];
        for (i, (bytes, text)) in cases.iter().enumerate() {
            let p = dir.join(format!("{i}.inc"));
            std::fs::write(&p, bytes).unwrap();
            assert_eq!(&*read_text(&p).unwrap(), *text);
        }
        // Around the first read's size, and well past it.
        let sizes = [
            FIRST_READ - 1,
            FIRST_READ,
            FIRST_READ + 1,
            2 * FIRST_READ,
            200_000,
        ];
        for n in sizes {
            let big: String = (0..n).map(|i| char::from(b'a' + (i % 26) as u8)).collect();
            let p = dir.join(format!("big{n}.inc"));
            std::fs::write(&p, &big).unwrap();
            assert_eq!(&*read_text(&p).unwrap(), big, "{n} bytes");
        }
        assert!(read_text(&dir.join("missing.inc")).is_err());
        assert!(read_text(&dir).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
