//! Files a scene writes: `#fopen ID "name" write` (or `append`), `#write
//! (ID, ...)`, `#fclose ID`.
//!
//! POV-Ray empties a file it opens for writing. Emptying a file that holds
//! data is slow on ext4: a file cut to nothing and written again is written
//! out to the disk when it is closed (ext4's `auto_da_alloc` rule for
//! files replaced by truncation), and the next truncation waits for that.
//! Measured here on the HTML pages that the portfolio scenes write on every
//! parse: 0.5 to 8 ms to open each page, against 0.1 ms to overwrite it.
//! So a file opened for writing is overwritten from its start and cut to
//! the length written when it is closed (`#fclose`, or the end of the
//! parse); what it held beyond that stays until then. The text of `#write`
//! is collected and handed to the system when [`FLUSH_AT`] bytes are
//! waiting and when the file is closed (POV-Ray's C streams buffer too),
//! not one system call per `#write`.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::Path;

use crate::source::Span;

/// Bytes of `#write` text kept before they are written.
pub const FLUSH_AT: usize = 64 << 10;

/// An open output file of a scene.
#[derive(Debug)]
pub struct OutFile {
    file: File,
    /// Text not yet handed to the system.
    pending: Vec<u8>,
    /// Bytes handed to the system since the file was opened.
    written: u64,
    /// For `write`: the file's length beyond `written` that closing cuts
    /// off (its old text). `None` for `append`.
    old_len: Option<u64>,
    /// The `#fopen`, for an error found when the parse closes the file.
    pub opened_at: Span,
}

impl OutFile {
    /// Opens `path` for `write` (from its start, cut when closed) or
    /// `append`, creating it if need be.
    pub fn open(path: &Path, append: bool, opened_at: Span) -> io::Result<OutFile> {
        let file = OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .open(path)?;
        let old_len = if append {
            None
        } else {
            Some(file.metadata()?.len())
        };
        Ok(OutFile {
            file,
            pending: Vec::new(),
            written: 0,
            old_len,
            opened_at,
        })
    }

    /// Adds `bytes` to the file.
    pub fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.pending.extend_from_slice(bytes);
        if self.pending.len() >= FLUSH_AT {
            self.flush_pending()?;
        }
        Ok(())
    }

    fn flush_pending(&mut self) -> io::Result<()> {
        if !self.pending.is_empty() {
            self.file.write_all(&self.pending)?;
            self.written += self.pending.len() as u64;
            self.pending.clear();
        }
        Ok(())
    }

    /// Writes what is waiting and cuts the old text off: the file then
    /// holds exactly what the scene wrote. Closing again (or dropping) does
    /// nothing more unless more was written.
    pub fn close(&mut self) -> io::Result<()> {
        self.flush_pending()?;
        if let Some(old) = self.old_len {
            if old > self.written {
                self.file.set_len(self.written)?;
            }
            self.old_len = Some(self.written);
        }
        Ok(())
    }
}

/// Closes the output file of an `#fopen` handle (`#fclose`); a handle
/// opened for reading has nothing to close.
pub fn close_handle(h: &mut crate::value::FileHandle) -> Result<(), String> {
    match &mut h.write {
        Some(f) => f
            .close()
            .map_err(|e| format!("cannot write {}: {e}", h.path.display())),
        None => Ok(()),
    }
}

/// Closes every output file still open at the end of a parse, so that
/// each holds its text when the parse returns (the parser's state may be
/// freed later or never); the first failure, at its `#fopen`.
pub fn close_all(
    files: &[std::rc::Weak<std::cell::RefCell<crate::value::FileHandle>>],
) -> Result<(), Box<crate::Diagnostic>> {
    let mut first = Ok(());
    for f in files.iter().filter_map(std::rc::Weak::upgrade) {
        let mut h = f.borrow_mut();
        let at = h.write.as_ref().map(|w| w.opened_at);
        if let (Err(msg), Some(at), Ok(())) = (close_handle(&mut h), at, &first) {
            first = Err(Box::new(crate::Diagnostic::error(at, msg)));
        }
    }
    first
}

impl Drop for OutFile {
    /// A file dropped unclosed (an `#fclose` of an identifier that was
    /// copied, a failed parse) still gets its text; errors were reported
    /// where that was possible (`close`).
    fn drop(&mut self) {
        let _ = self.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sdl-outfile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn write_replaces_a_longer_file_on_close() {
        let p = scratch("longer.txt");
        std::fs::write(&p, "old text that is longer").unwrap();
        let mut f = OutFile::open(&p, false, Span::default()).unwrap();
        f.write_all(b"new").unwrap();
        f.write_all(b" one").unwrap();
        f.close().unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new one");
        // More text after a close goes on from there.
        f.write_all(b"!").unwrap();
        drop(f);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new one!");
    }

    #[test]
    fn append_keeps_the_old_text_and_large_writes_go_out_early() {
        let p = scratch("append.txt");
        std::fs::write(&p, "abc").unwrap();
        let mut f = OutFile::open(&p, true, Span::default()).unwrap();
        let big = vec![b'x'; FLUSH_AT];
        f.write_all(&big).unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().len(), 3 + FLUSH_AT as u64);
        f.write_all(b"end").unwrap();
        drop(f);
        let text = std::fs::read(&p).unwrap();
        assert_eq!(text.len(), 6 + FLUSH_AT);
        assert!(text.starts_with(b"abcx") && text.ends_with(b"xend"));
    }
}
