//! The evaluating recursive-descent parser and its token stream.
//!
//! Tokens come from a stack of frames (the scene file, include files, macro
//! bodies). A file frame is a lexer cursor over the file's text, so memory
//! grows with the text and the live values, not with the number of tokens;
//! a macro body is a slice of tokens lexed on the macro's first call,
//! and loop bodies are replayed from a log (see `stream`). Directives (`#declare`,
//! `#if`, `#while`, `#macro`, `#include`, ...) are expanded while the next
//! token is fetched, so they may appear anywhere, even in the middle of an
//! expression, as in POV-Ray.
//!
//! The lookahead is lazy: `peek()` fetches (and expands) the next token only
//! when asked, and `bump()` consumes it without fetching another. So after
//! `#declare S = sphere { 0, 1 }` the parser has not yet looked past `}` when
//! it stores `S`, and a following `#declare T = S;` sees it.

mod directives;
mod expr;
mod items;
mod object;
mod stream;
mod symbols;
mod texture;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use scene::{PlainTexture, Scene};

use crate::diag::Diagnostic;
use crate::fxhash::{FxHashMap, StableHashMap};
use crate::lexer::{Interner, Punct, Sym, Tok, Token};
use crate::source::{FileId, SourceMap, Span};
use crate::value::{Num, Value};
use crate::ParseOptions;

pub type PResult<T> = Result<T, Box<Diagnostic>>;

/// Deepest nesting of macro calls and include files.
pub const MAX_CALL_DEPTH: usize = 200;
/// Deepest nesting of parentheses, blocks and expressions.
pub const MAX_NESTING: u32 = 500;

/// Where an assignment writes: the identifier `sym` in symbol table
/// `depth`, or one element of the array there.
#[derive(Clone, Copy, Debug)]
pub(super) struct Target {
    pub depth: usize,
    pub sym: Sym,
    pub element: Option<usize>,
}

impl Target {
    fn plain(depth: usize, sym: Sym) -> Target {
        Target {
            depth,
            sym,
            element: None,
        }
    }
}

#[derive(Clone, Debug)]
enum FrameKind {
    File,
    Include { at: Span },
    Macro { name: Sym, at: Span },
}

struct Frame {
    src: stream::Source,
    /// The file the tokens come from (a macro's: where it was defined).
    file: FileId,
    kind: FrameKind,
    /// Length of the conditional stack when the frame was entered.
    cond_base: usize,
    /// Whether the frame owns a symbol table (`scopes` entry).
    scoped: bool,
}

/// An open `#if`/`#while`/`#for`/`#switch` block.
#[derive(Clone, Debug)]
enum Cond {
    /// Inside the taken branch of an `#if`; an `#else` skips to `#end`.
    If { span: Span },
    /// Inside a `#while`, whose directive is at frame position `pos`.
    While { pos: usize, span: Span },
    For {
        pos: usize,
        var: Sym,
        end: f64,
        step: f64,
        span: Span,
    },
    /// Inside a `#switch`; `matched` once a case was taken.
    Switch {
        value: f64,
        matched: bool,
        span: Span,
    },
}

impl Cond {
    pub(crate) fn span(&self) -> Span {
        match self {
            Cond::If { span }
            | Cond::While { span, .. }
            | Cond::For { span, .. }
            | Cond::Switch { span, .. } => *span,
        }
    }
}

/// A `#declare` whose value is being read: a directive that cannot belong
/// to the value ends it (POV-Ray 3.5+ wants a `;` after numeric values).
#[derive(Clone, Copy)]
pub(crate) struct DeclGuard {
    frames: usize,
    conds: usize,
    /// Set once a token of the value was consumed: a directive can then
    /// only follow a complete value.
    armed: bool,
}

pub struct Parser<'o> {
    pub opts: &'o ParseOptions,
    pub sources: SourceMap,
    pub interner: Interner,
    /// Texts of the files read so far, by path; emptied when the scene
    /// writes a file (`files_changed`).
    file_cache: FxHashMap<PathBuf, (FileId, Arc<str>)>,
    /// Include files wrapped whole in `#ifndef (X) ... #end`, by file: X.
    include_guards: StableHashMap<FileId, Option<Sym>>,
    frames: Vec<Frame>,
    conds: Vec<Cond>,
    scopes: symbols::Scopes,
    cur: Option<Token>,
    /// A token handed back to the stream (a directive that ended a value).
    pushback: Option<Token>,
    last_span: Span,
    pub(crate) decl_guard: Option<DeclGuard>,
    pub scene: Scene,
    pub warnings: Vec<Diagnostic>,
    warned: crate::fxhash::FxHashSet<String>,
    pub debug_output: Vec<String>,
    /// Every data file (image, height field, density) the scene names, as
    /// resolved, with where it is named: the first place for each path.
    pub data_files: Vec<(String, Span)>,
    /// Every file opened for writing, closed at the end of the parse (`outfile`).
    pub(crate) out_files: Vec<std::rc::Weak<std::cell::RefCell<crate::value::FileHandle>>>,
    pub default_texture: PlainTexture,
    pub version: f64,
    nesting: u32,
    mem_used: u64,
    /// The scene file's folder as given; its canonical form, below which
    /// reads and writes are allowed, is the roots' `scene_dir`.
    given_dir: PathBuf,
    /// Random streams made by `seed()`, indexed by the float it returns.
    pub rand_streams: Vec<u32>,
    /// Tokens read so far, against `ParseOptions::max_tokens`.
    tokens_read: u64,
    /// Objects prepared by `ParseOptions::geometry`, by value identity (the
    /// `Rc` is kept so that the address stays unique).
    pub(crate) prepared: StableHashMap<*const crate::value::Obj, PreparedEntry>,
    pub functions_warned: bool,
    /// By symbol: whether it ever named a macro or a macro parameter (a
    /// parameter may stand for a macro, by reference). Only these can
    /// expand, so other identifiers skip the symbol-table look-up.
    macro_like: Vec<bool>,
    /// The include search and the folders of the file policy, made at the
    /// first file the scene names; each of their costly parts (see
    /// `AccessRoots`) is resolved once per parse, when first needed.
    access: std::cell::OnceCell<AccessRoots>,
}

/// The include search path and the policy's folders.
///
/// Each part costs system calls and is made when first needed: a scene
/// whose includes all lie in its own folder (or another folder searched
/// before the standard ones) never looks for the standard include
/// folders (a `stat` each), and one whose files are all plain entries of
/// searched folders never resolves any folder (the working folder, a
/// `readlink` per component of each). For `objects/prism3b.pov`, with one
/// include beside it, that was 10 of the parse's 16 system calls.
struct AccessRoots {
    /// The scene's folder as given, then the library paths, as given.
    search: Vec<PathBuf>,
    /// The standard include folders that exist (a `stat` each).
    standard_dirs: std::cell::OnceCell<Vec<PathBuf>>,
    /// Those of them that are not library paths, searched after `search`.
    standard_search: std::cell::OnceCell<Vec<PathBuf>>,
    /// The policy's folders, canonical.
    policy: std::cell::OnceCell<Policy>,
    allow_read: Vec<PathBuf>,
    allow_write: Vec<PathBuf>,
    scene_dir_writable: bool,
    /// Canonical forms of the paths checked so far, by their bytes (as
    /// the probes).
    canonical: std::cell::RefCell<FxHashMap<OsString, PathBuf>>,
    /// What `lstat` (and `stat` for a link) told of the paths probed so
    /// far: a template scene resolves its dozen includes and their
    /// includes of each other (math.inc four times) through the same
    /// folders, each failed try a system call. Files the scene writes
    /// clear it (`forget_probes`), so `#include` and `file_exists` find a
    /// file written earlier in the same parse. Keyed by the path's bytes:
    /// `Path`'s own hash and equality go component by component (a
    /// thousand instructions a path with SipHash), and they would take
    /// `dir/` for `dir`, which `lstat` does not.
    probes: std::cell::RefCell<FxHashMap<OsString, Probe>>,
}

/// The file policy's folders, canonical.
struct Policy {
    /// The scene file's folder.
    scene_dir: PathBuf,
    read: Vec<PathBuf>,
    write: Vec<PathBuf>,
    standard: Vec<PathBuf>,
}

/// What a path named when it was probed.
#[derive(Clone, Copy)]
enum Probe {
    /// Nothing (or nothing this process may look at).
    Missing,
    /// Something; `file`: a file, directly or through links; `link`: the
    /// path itself is a symbolic link.
    Exists { file: bool, link: bool },
}

impl AccessRoots {
    /// The roots for a scene in `scene_dir` (as given: `.` for none).
    fn new(opts: &ParseOptions, scene_dir: &Path) -> Self {
        let mut search = vec![scene_dir.to_path_buf()];
        search.extend(opts.library_paths.iter().cloned());
        AccessRoots {
            search,
            standard_dirs: std::cell::OnceCell::new(),
            standard_search: std::cell::OnceCell::new(),
            policy: std::cell::OnceCell::new(),
            allow_read: opts.allow_read.clone(),
            allow_write: opts.allow_write.clone(),
            scene_dir_writable: opts.scene_dir_writable,
            canonical: Default::default(),
            probes: Default::default(),
        }
    }

    /// The standard include folders that exist, looked for once.
    fn standard_dirs(&self) -> &[PathBuf] {
        self.standard_dirs
            .get_or_init(crate::standard_include_folders)
    }

    /// The standard include folders searched after the library paths.
    fn standard_search(&self) -> &[PathBuf] {
        self.standard_search.get_or_init(|| {
            self.standard_dirs()
                .iter()
                .filter(|d| !self.search[1..].contains(d))
                .cloned()
                .collect()
        })
    }

    /// The policy's folders, resolved at the first call.
    fn policy(&self) -> &Policy {
        self.policy.get_or_init(|| {
            // Each folder is resolved once (the scene's folder is a read
            // and a write root, a standard folder a library path too), and
            // the results seed the cache of canonical paths: every include
            // found in a library folder has it as its parent.
            let mut known = self.canonical.borrow_mut();
            let given = &self.search[0];
            let scene_dir = canonical(given);
            known.insert(given.as_os_str().to_owned(), scene_dir.clone());
            // A canonical path is its own canonical form.
            known.insert(scene_dir.as_os_str().to_owned(), scene_dir.clone());
            let mut canon = |p: &Path| -> PathBuf {
                known
                    .entry(p.as_os_str().to_owned())
                    .or_insert_with(|| canonical(p))
                    .clone()
            };
            let standard_dirs = self.standard_dirs();
            let read = self
                .search
                .iter()
                .chain(standard_dirs)
                .chain(&self.allow_read)
                .map(|p| canon(p))
                .collect();
            let write = std::iter::once(given)
                .filter(|_| self.scene_dir_writable)
                .chain(&self.allow_write)
                .map(|p| canon(p))
                .collect();
            let standard = standard_dirs.iter().map(|p| canon(p)).collect();
            Policy {
                scene_dir,
                read,
                write,
                standard,
            }
        })
    }

    /// Whether `p` is a plain entry, no symbolic link, of a folder that
    /// the include search goes through as it is given (the scene's, a
    /// library path, a standard include folder): such a file lies below a
    /// read root with no folder resolved (`canonical(root)/name` is its
    /// canonical path, and the root's canonical form is a read root).
    fn plainly_in_search_folder(&self, p: &Path) -> bool {
        let (Some(parent), Some(name)) = (p.parent(), p.file_name()) else {
            return false;
        };
        if parent.join(name).as_os_str() != p.as_os_str() {
            return false;
        }
        let dot = |d: &Path| d.as_os_str().is_empty() || d.as_os_str() == ".";
        let same = |d: &PathBuf| d.as_path() == parent || (dot(d) && dot(parent));
        let searched = self.search.iter().any(same)
            || self
                .standard_search
                .get()
                .is_some_and(|s| s.iter().any(same));
        searched
            && matches!(
                self.probe(p),
                Probe::Exists {
                    file: true,
                    link: false
                }
            )
    }

    /// What `p` is, from the probe cache or one `lstat` (and a `stat` when
    /// `p` is a symbolic link).
    fn probe(&self, p: &Path) -> Probe {
        if let Some(&k) = self.probes.borrow().get(p.as_os_str()) {
            return k;
        }
        let k = match p.symlink_metadata() {
            Ok(m) if m.file_type().is_symlink() => Probe::Exists {
                file: p.is_file(),
                link: true,
            },
            Ok(m) => Probe::Exists {
                file: m.is_file(),
                link: false,
            },
            Err(_) => Probe::Missing,
        };
        self.probes.borrow_mut().insert(p.as_os_str().to_owned(), k);
        k
    }

    /// Whether `p` is a file, following links (`Path::is_file`).
    fn is_file(&self, p: &Path) -> bool {
        matches!(self.probe(p), Probe::Exists { file: true, .. })
    }

    /// Forgets what the probes found: the scene has created a file.
    fn forget_probes(&self) {
        self.probes.borrow_mut().clear();
    }

    /// `canonical(p)`, from the cached canonical folder of `p` where `p`
    /// exists and is no symbolic link itself: one `lstat` instead of a
    /// `readlink` per component (an include file's five or six), none for
    /// a path found by the include search. A path spelled otherwise than
    /// its parent and name (`dir/`, `a//b`) takes the full way: a trailing
    /// `/` would make `lstat` follow a link.
    fn canonical(&self, p: &Path) -> PathBuf {
        if let Some(c) = self.canonical.borrow().get(p.as_os_str()) {
            return c.clone();
        }
        let mut parts = p.components();
        let c = match (parts.next_back(), parts.as_path()) {
            (Some(std::path::Component::Normal(name)), parent)
                if !parent.as_os_str().is_empty()
                    && parent.join(name).as_os_str() == p.as_os_str()
                    && matches!(self.probe(p), Probe::Exists { link: false, .. }) =>
            {
                self.canonical(parent).join(name)
            }
            _ => canonical(p),
        };
        self.canonical
            .borrow_mut()
            .insert(p.as_os_str().to_owned(), c.clone());
        c
    }
}

impl<'o> Parser<'o> {
    /// A parser for a scene in `scene_dir` (made canonical when the scene
    /// first names a file).
    pub fn new(opts: &'o ParseOptions, scene_dir: PathBuf) -> Self {
        Parser {
            access: std::cell::OnceCell::new(),
            opts,
            sources: SourceMap::new(),
            interner: Interner::default(),
            file_cache: FxHashMap::default(),
            include_guards: StableHashMap::default(),
            frames: Vec::new(),
            conds: Vec::new(),
            // The standard includes declare about 1500 names (textures.inc,
            // colors.inc, ...): growing the global table step by step was a
            // visible part of their parse, so it grows in two steps
            // (`Scopes::insert`): from room for 32 names (2 KB of the heap)
            // to 256 (colors.inc's 130, 16 KB of the heap), then to 4096
            // (a fresh mapping).
            scopes: symbols::Scopes::with_capacity(32),
            cur: None,
            pushback: None,
            last_span: Span::default(),
            decl_guard: None,
            scene: Scene {
                version: 3.7,
                ..Default::default()
            },
            warnings: Vec::new(),
            warned: Default::default(),
            debug_output: Vec::new(),
            data_files: Vec::new(),
            out_files: Vec::new(),
            default_texture: PlainTexture::default(),
            version: 3.7,
            nesting: 0,
            mem_used: 0,
            given_dir: scene_dir,
            rand_streams: Vec::new(),
            tokens_read: 0,
            prepared: StableHashMap::default(),
            functions_warned: false,
            macro_like: Vec::new(),
        }
    }

    /// Makes `text` the main file, the bottom frame.
    pub fn start(&mut self, name: &str, path: PathBuf, text: Arc<str>) -> PResult<()> {
        let id = self.sources.add(name.to_string(), path, text.clone());
        let cursor = stream::TextCursor::new(id, text, &mut self.interner);
        self.frames.push(Frame {
            src: stream::Source::Text(cursor),
            file: id,
            kind: FrameKind::File,
            cond_base: 0,
            scoped: false,
        });
        for (name, v) in &self.opts.declares {
            let s = self.interner.intern(name);
            self.scopes.insert(0, s, Value::Num(Num::Float(*v)));
        }
        Ok(())
    }

    // ----- diagnostics -------------------------------------------------

    /// An error at `span` with the macro-call and include chain as notes.
    pub fn err(&self, span: Span, msg: impl Into<String>) -> Box<Diagnostic> {
        let mut d = Diagnostic::error(span, msg);
        self.add_backtrace(&mut d);
        Box::new(d)
    }

    /// `undeclared identifier 'X'`, with the nearest keyword or declared
    /// identifier as a hint (`spher` -> `sphere`).
    pub fn undeclared(&self, span: Span, s: Sym) -> Box<Diagnostic> {
        let name = self.interner.str(s);
        let mut d = Diagnostic::error(span, format!("undeclared identifier '{name}'"));
        if let Some(best) = self.similar_name(name) {
            d = d.with_note(format!("did you mean '{best}'?"), None);
        }
        self.add_backtrace(&mut d);
        Box::new(d)
    }

    /// The keyword or visible identifier closest to `name` by edit distance
    /// (at most 1 for short names, 2 otherwise); ties go to the smaller name.
    fn similar_name(&self, name: &str) -> Option<String> {
        let limit = if name.len() <= 4 { 1 } else { 2 };
        let declared = self.scopes.keys().map(|k| self.interner.str(k));
        let mut best: Option<(usize, &str)> = None;
        for cand in crate::keywords::KEYWORDS.iter().copied().chain(declared) {
            if cand == name || cand.len().abs_diff(name.len()) > limit {
                continue;
            }
            let d = edit_distance(name.as_bytes(), cand.as_bytes());
            if d <= limit && best.is_none_or(|(bd, bc)| (d, cand) < (bd, bc)) {
                best = Some((d, cand));
            }
        }
        best.map(|(_, c)| c.to_string())
    }

    fn add_backtrace(&self, d: &mut Diagnostic) {
        let first = d.notes.len();
        for f in self.frames.iter().rev() {
            match &f.kind {
                FrameKind::File => {}
                FrameKind::Include { at } => d.notes.push(crate::diag::Note {
                    message: "included from".into(),
                    span: Some(*at),
                }),
                FrameKind::Macro { name, at, .. } => d.notes.push(crate::diag::Note {
                    message: format!("in macro {}, called at", self.interner.str(*name)),
                    span: Some(*at),
                }),
            }
        }
        // Deep recursion repeats one call site; show it once with a count.
        let notes: Vec<crate::diag::Note> = d.notes.drain(first..).collect();
        let mut i = 0;
        while i < notes.len() {
            let n = notes[i..].iter().take_while(|x| **x == notes[i]).count();
            let mut note = notes[i].clone();
            if n > 1 {
                note.message = note.message.replacen(
                    ", called at",
                    &format!(" ({n} nested calls), called at"),
                    1,
                );
            }
            d.notes.push(note);
            i += n;
        }
    }

    pub fn warn(&mut self, span: Span, msg: impl Into<String>) {
        let mut d = Diagnostic::warning(span, msg);
        self.add_backtrace(&mut d);
        self.warnings.push(d);
    }

    /// Warns once per `key` for the whole parse (unsupported features).
    pub fn warn_once(&mut self, key: &str, span: Span, msg: impl Into<String>) {
        // Checked before the key is copied: a warning inside a loop is
        // asked for on every pass.
        if !self.warned.contains(key) {
            self.warned.insert(key.to_string());
            self.warn(span, msg);
        }
    }

    pub fn unsupported(&mut self, what: &str, span: Span) {
        self.warn_once(what, span, format!("{what} is not supported yet; ignored"));
    }

    /// Charges `bytes` to the memory budget.
    pub fn charge(&mut self, bytes: u64, span: Span) -> PResult<()> {
        self.mem_used = self.mem_used.saturating_add(bytes);
        if self.mem_used > self.opts.max_memory {
            return Err(self.err(
                span,
                format!(
                    "the scene needs more than the memory budget of {} bytes",
                    self.opts.max_memory
                ),
            ));
        }
        Ok(())
    }

    pub fn enter(&mut self, span: Span) -> PResult<()> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(self.err(span, format!("nesting deeper than {MAX_NESTING} levels")));
        }
        Ok(())
    }

    pub fn leave(&mut self) {
        self.nesting = self.nesting.saturating_sub(1);
    }

    // ----- raw token stream --------------------------------------------

    /// The next token without directive expansion; pops finished frames.
    fn raw_next(&mut self) -> PResult<Token> {
        match self.raw_next_ready() {
            Some(t) => Ok(t),
            None => self.raw_next_slow(),
        }
    }

    /// The next raw token when the current frame has it at hand (no
    /// pushback, no frame end, no error, below the token limit).
    #[inline(always)]
    fn raw_next_ready(&mut self) -> Option<Token> {
        if self.pushback.is_some() || self.tokens_read >= self.opts.max_tokens {
            return None;
        }
        let mut t = None;
        if !self
            .frames
            .last_mut()?
            .src
            .fetch_ready(&mut self.interner, &mut t)
        {
            return None;
        }
        self.tokens_read += 1;
        t
    }

    /// `raw_next_ready` into `cur` (which is empty); whether there was a
    /// token. Filling `cur` in place saves copies of it.
    #[inline(always)]
    fn raw_next_ready_into_cur(&mut self) -> bool {
        if self.pushback.is_some() || self.tokens_read >= self.opts.max_tokens {
            return false;
        }
        let Some(f) = self.frames.last_mut() else {
            return false;
        };
        if !f.src.fetch_ready(&mut self.interner, &mut self.cur) {
            return false;
        }
        self.tokens_read += 1;
        true
    }

    #[inline(never)]
    fn raw_next_slow(&mut self) -> PResult<Token> {
        if let Some(t) = self.pushback.take() {
            return Ok(t);
        }
        loop {
            let n = self.frames.len();
            let Some(f) = self.frames.last_mut() else {
                return Ok(Token {
                    tok: Tok::Eof,
                    span: self.last_span,
                });
            };
            if n > 1 && f.src.at_end() {
                self.pop_frame()?;
                continue;
            }
            let t = match f.src.fetch(&mut self.interner) {
                Ok(t) => t,
                Err(mut d) => {
                    self.add_backtrace(&mut d);
                    return Err(d);
                }
            };
            self.tokens_read += 1;
            if self.tokens_read > self.opts.max_tokens {
                return Err(self.err(
                    t.span,
                    format!("the scene read more than {} tokens", self.opts.max_tokens),
                ));
            }
            return Ok(t);
        }
    }

    /// The next raw token without consuming it (looks through frame ends).
    /// `None` when the next token is a lexing error (`raw_next` reports it).
    #[inline]
    pub(crate) fn raw_peek(&self) -> Option<Tok> {
        if self.pushback.is_none() {
            if let Some(f) = self.frames.last() {
                match f.src.peek() {
                    Some(Tok::Eof) => {}
                    other => return other,
                }
            }
        }
        self.raw_peek_through_frames()
    }

    #[inline(never)]
    fn raw_peek_through_frames(&self) -> Option<Tok> {
        if let Some(t) = self.pushback {
            return Some(t.tok);
        }
        for (i, f) in self.frames.iter().enumerate().rev() {
            match f.src.peek() {
                Some(Tok::Eof) if i > 0 => continue,
                other => return other,
            }
        }
        None
    }

    /// The keyword that comes next, by raw lookahead, when nothing is loaded.
    pub(crate) fn raw_peek_keyword(&self) -> Option<&'static str> {
        if self.cur.is_some() {
            return self.cur.and_then(|t| match t.tok {
                Tok::Ident(s) => Interner::keyword(s),
                _ => None,
            });
        }
        match self.raw_peek()? {
            Tok::Ident(s) => Interner::keyword(s),
            _ => None,
        }
    }

    /// Whether the next token is `p`, looking only at the raw stream when
    /// nothing is loaded (so a following directive does not run yet).
    pub(crate) fn next_is_raw(&self, p: Punct) -> bool {
        match self.cur {
            Some(t) => t.tok == Tok::P(p),
            None => self.raw_peek() == Some(Tok::P(p)),
        }
    }

    /// Consumes the token seen by `raw_peek_keyword` or `next_is_raw`.
    pub(crate) fn bump_raw(&mut self) -> PResult<()> {
        if self.cur.is_some() {
            self.bump();
        } else {
            self.raw_token()?;
        }
        Ok(())
    }

    fn pop_frame(&mut self) -> PResult<()> {
        let Some(f) = self.frames.last() else {
            return Ok(());
        };
        if self.conds.len() > f.cond_base {
            let c = self.conds[self.conds.len() - 1].span();
            return Err(self.err(c, "this block has no #end"));
        }
        let f = self.frames.pop().expect("frame exists");
        if f.scoped {
            self.scopes.pop();
        }
        Ok(())
    }

    fn push_frame(
        &mut self,
        src: stream::Source,
        file: FileId,
        kind: FrameKind,
        at: Span,
    ) -> PResult<()> {
        if self.frames.len() > MAX_CALL_DEPTH {
            return Err(self.err(
                at,
                format!("macro calls and includes nested deeper than {MAX_CALL_DEPTH} levels"),
            ));
        }
        self.frames.push(Frame {
            src,
            file,
            kind,
            cond_base: self.conds.len(),
            scoped: true,
        });
        self.scopes.push();
        Ok(())
    }

    // ----- expanded token stream ---------------------------------------

    /// Fetches the next token, expanding directives and macro calls. The
    /// check for a loaded token is inlined into every `peek`; the parser
    /// peeks several times per token.
    #[inline]
    fn fill(&mut self) -> PResult<()> {
        if self.cur.is_some() {
            return Ok(());
        }
        self.fill_expanding()
    }

    /// The common case apart from the loop: a token at hand that expands
    /// to nothing. Its path makes no call but the lexer's, so it saves and
    /// moves little.
    #[inline(never)]
    fn fill_expanding(&mut self) -> PResult<()> {
        if !self.raw_next_ready_into_cur() {
            return self.fill_loop();
        }
        let expands = match self.cur {
            Some(Token {
                tok: Tok::Directive(_),
                ..
            }) => true,
            Some(Token {
                tok: Tok::Ident(s), ..
            }) => self.may_be_macro(s),
            _ => false,
        };
        if !expands {
            return Ok(());
        }
        match self.cur.take() {
            Some(t) => self.fill_from(t),
            None => self.fill_loop(),
        }
    }

    /// Expands `t`, then fills as `fill_loop` does.
    #[inline(never)]
    fn fill_from(&mut self, t: Token) -> PResult<()> {
        match t.tok {
            Tok::Directive(d) => self.expand_directive(d, t)?,
            Tok::Ident(s) => self.expand_identifier(s, t)?,
            _ => self.cur = Some(t),
        }
        self.fill_loop()
    }

    #[inline(never)]
    fn fill_loop(&mut self) -> PResult<()> {
        while self.cur.is_none() {
            let t = match self.raw_next_ready() {
                Some(t) => t,
                None => self.raw_next_slow()?,
            };
            match t.tok {
                Tok::Directive(d) => self.expand_directive(d, t)?,
                Tok::Ident(s) if self.may_be_macro(s) => self.expand_identifier(s, t)?,
                _ => self.cur = Some(t),
            }
        }
        Ok(())
    }

    /// A directive met while filling: run it, or end the value it follows.
    #[inline(never)]
    fn expand_directive(&mut self, d: Sym, t: Token) -> PResult<()> {
        if let Some(g) = self.decl_guard {
            if self.directive_ends_value(d, g) {
                self.pushback = Some(t);
                self.cur = Some(Token {
                    tok: Tok::P(Punct::Semi),
                    span: Span {
                        end: t.span.start,
                        ..t.span
                    },
                });
                self.decl_guard = None;
                let name = self.interner.str(d).to_string();
                if self.version >= 3.5 {
                    self.warn(
                        Span {
                            end: t.span.start,
                            start: t.span.start,
                            ..t.span
                        },
                        format!("missing ';' before #{name}"),
                    );
                }
                return Ok(());
            }
        }
        self.directive(d, t.span)
    }

    /// An identifier that may name a macro: call it, or load the token.
    #[inline(never)]
    fn expand_identifier(&mut self, s: Sym, t: Token) -> PResult<()> {
        if let Some(Value::Macro(m)) = self.lookup(s) {
            let m = m.clone();
            self.invoke_macro(m, t.span)
        } else {
            self.cur = Some(t);
            Ok(())
        }
    }

    /// Whether `s` may be a macro here (see `macro_like`); keywords never are.
    #[inline]
    fn may_be_macro(&self, s: Sym) -> bool {
        Interner::keyword(s).is_none() && self.macro_like.get(s as usize).copied().unwrap_or(false)
    }

    /// Notes that `s` names a macro or a macro parameter.
    pub(super) fn mark_macro_like(&mut self, s: Sym) {
        let i = s as usize;
        if i >= self.macro_like.len() {
            self.macro_like.resize(i + 1, false);
        }
        self.macro_like[i] = true;
    }

    fn directive_ends_value(&self, d: Sym, g: DeclGuard) -> bool {
        if self.frames.len() != g.frames || !g.armed {
            return false;
        }
        match Interner::keyword(d) {
            Some("else" | "elseif" | "end" | "case" | "range" | "break") => {
                self.conds.len() <= g.conds
            }
            _ => true,
        }
    }

    #[inline]
    pub fn peek(&mut self) -> PResult<Tok> {
        self.fill()?;
        Ok(self.cur.map_or(Tok::Eof, |t| t.tok))
    }

    #[inline]
    pub fn peek_token(&mut self) -> PResult<Token> {
        self.fill()?;
        Ok(self.cur.unwrap_or(Token {
            tok: Tok::Eof,
            span: self.last_span,
        }))
    }

    /// Span of the next token.
    #[inline]
    pub fn span(&mut self) -> PResult<Span> {
        Ok(self.peek_token()?.span)
    }

    /// Consumes the current token (which must have been peeked).
    #[inline]
    pub fn bump(&mut self) -> Token {
        let t = self.cur.take().unwrap_or(Token {
            tok: Tok::Eof,
            span: self.last_span,
        });
        if let Some(g) = &mut self.decl_guard {
            g.armed = true;
        }
        self.last_span = t.span;
        t
    }

    /// Takes the loaded lookahead, if any, without fetching.
    pub(crate) fn take_cur(&mut self) -> Option<Token> {
        let t = self.cur.take();
        if let Some(t) = t {
            self.last_span = t.span;
        }
        t
    }

    /// The next token without directive or macro expansion.
    pub(crate) fn raw_token(&mut self) -> PResult<Token> {
        let t = self.raw_next()?;
        self.last_span = t.span;
        Ok(t)
    }

    pub fn last_span(&self) -> Span {
        self.last_span
    }

    #[inline]
    pub fn at(&mut self, p: Punct) -> PResult<bool> {
        Ok(self.peek()? == Tok::P(p))
    }

    #[inline]
    pub fn eat(&mut self, p: Punct) -> PResult<bool> {
        if self.at(p)? {
            self.bump();
            Ok(true)
        } else {
            Ok(false)
        }
    }

    /// POV-Ray's separating comma, which is optional almost everywhere.
    pub fn comma(&mut self) -> PResult<()> {
        self.eat(Punct::Comma).map(|_| ())
    }

    #[inline]
    pub fn expect(&mut self, p: Punct) -> PResult<Span> {
        self.fill()?;
        if let Some(t) = self.cur {
            if t.tok == Tok::P(p) {
                self.bump();
                return Ok(t.span);
            }
        }
        self.expect_slow(p)
    }

    #[inline(never)]
    fn expect_slow(&mut self, p: Punct) -> PResult<Span> {
        let t = self.peek_token()?;
        if t.tok == Tok::P(p) {
            self.bump();
            Ok(t.span)
        } else {
            Err(self.err(
                t.span,
                format!(
                    "expected '{}' but found {}",
                    p.as_str(),
                    self.describe(t.tok)
                ),
            ))
        }
    }

    /// The keyword at the cursor, if any.
    #[inline]
    pub fn peek_kw(&mut self) -> PResult<Option<&'static str>> {
        Ok(match self.peek()? {
            Tok::Ident(s) => Interner::keyword(s),
            _ => None,
        })
    }

    pub fn eat_kw(&mut self, kw: &str) -> PResult<bool> {
        if self.peek_kw()? == Some(kw) {
            self.bump();
            Ok(true)
        } else {
            Ok(false)
        }
    }

    pub fn describe(&self, t: Tok) -> String {
        match t {
            Tok::Num(n) => format!("number {n}"),
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => format!("keyword '{k}'"),
                None => format!("identifier '{}'", self.interner.str(s)),
            },
            Tok::Str(s) => format!("string \"{}\"", self.interner.str(s)),
            Tok::Directive(s) => format!("'#{}'", self.interner.str(s)),
            Tok::P(p) => format!("'{}'", p.as_str()),
            Tok::Eof => "end of file".to_string(),
        }
    }

    pub fn unexpected<T>(&mut self, what: &str) -> PResult<T> {
        let t = self.peek_token()?;
        Err(self.err(
            t.span,
            format!("expected {what} but found {}", self.describe(t.tok)),
        ))
    }

    // ----- symbol tables -----------------------------------------------

    /// The most local definition of `s`, following by-reference aliases
    /// (an element alias reads the array element).
    #[inline]
    pub fn lookup(&self, s: Sym) -> Option<&Value> {
        match self.scopes.innermost(s)? {
            Value::Alias(..) => self.lookup_through_alias(s),
            v => Some(v),
        }
    }

    #[inline(never)]
    fn lookup_through_alias(&self, s: Sym) -> Option<&Value> {
        let mut depth = self.scopes.len();
        let mut sym = s;
        let mut element = None;
        for _ in 0..(MAX_CALL_DEPTH + 2) {
            let (d, v) = self.scopes.find(sym, depth)?;
            match (v, element) {
                (Value::Alias(at, target, e), None) => {
                    depth = (*at + 1).min(d);
                    sym = *target;
                    element = *e;
                }
                (Value::Array(a), Some(i)) => return a.data.get(i)?.as_ref(),
                (_, Some(_)) => return None,
                (_, None) => return Some(v),
            }
        }
        None
    }

    /// Where `#declare` of `s` writes: the most local existing definition
    /// (through aliases), else the global table; with an element index
    /// when `s` stands for an array element.
    fn declare_target(&self, s: Sym) -> Target {
        let mut depth = self.scopes.len();
        let mut sym = s;
        for _ in 0..(MAX_CALL_DEPTH + 2) {
            let found = self.scopes.find(sym, depth);
            match found {
                Some((i, Value::Alias(at, target, Some(e)))) => {
                    // The alias was made to the array's own table.
                    return Target {
                        depth: (*at).min(i),
                        sym: *target,
                        element: Some(*e),
                    };
                }
                Some((i, Value::Alias(at, target, None))) => {
                    depth = (*at + 1).min(i);
                    sym = *target;
                }
                Some((i, _)) => return Target::plain(i, sym),
                None => return Target::plain(0, sym),
            }
        }
        Target::plain(0, sym)
    }

    /// Where `#local` of `s` writes: the innermost table, except that a
    /// parameter passed by reference writes through to the caller's
    /// variable (POV-Ray 3.7: `#macro Inc(A) #local A = A + 1; #end`
    /// increments the identifier given to `Inc`; measured).
    pub(super) fn local_target(&self, s: Sym) -> Target {
        let top = self.scopes.len() - 1;
        match self.scopes.get(top, s) {
            Some(Value::Alias(..)) => self.declare_target(s),
            _ => Target::plain(top, s),
        }
    }

    pub fn set_var(&mut self, local: bool, s: Sym, v: Value) {
        let target = if local {
            self.local_target(s)
        } else {
            self.declare_target(s)
        };
        self.write_target(target, v);
    }

    /// Stores `v` where `target` says: an identifier, or the array element
    /// a by-reference parameter stands for (copy on write if the array is
    /// shared; an element outside the array, which a redeclared array can
    /// leave, is not written).
    pub(super) fn write_target(&mut self, target: Target, v: Value) {
        if target.depth >= self.scopes.len() {
            return;
        }
        match target.element {
            None => {
                self.scopes.insert(target.depth, target.sym, v);
            }
            Some(i) => {
                if let Some(Value::Array(a)) = self.scopes.get_mut(target.depth, target.sym) {
                    if let Some(slot) = Rc::make_mut(a).data.get_mut(i) {
                        *slot = Some(v);
                    }
                }
            }
        }
    }

    fn undef(&mut self, s: Sym) {
        self.scopes.remove_innermost(s);
    }

    pub fn is_defined(&self, s: Sym) -> bool {
        self.lookup(s).is_some()
    }

    // ----- files ---------------------------------------------------------

    /// Reads (once per path) and returns a file's text.
    pub fn load_file(
        &mut self,
        path: &Path,
        name: &str,
        span: Span,
    ) -> PResult<(FileId, Arc<str>)> {
        if let Some(c) = self.file_cache.get(path) {
            return Ok(c.clone());
        }
        let text = crate::source::read_text(path)
            .map_err(|e| self.err(span, format!("cannot read {}: {e}", path.display())))?;
        self.charge(text.len() as u64, span)?;
        let id = self
            .sources
            .add(name.to_string(), path.to_path_buf(), text.clone());
        self.file_cache
            .insert(path.to_path_buf(), (id, text.clone()));
        Ok((id, text))
    }

    /// Folder of the file the current token comes from.
    pub fn current_dir(&self) -> Option<PathBuf> {
        let f = self.frames.last()?;
        self.sources
            .file(f.file)?
            .path
            .parent()
            .map(|p| p.to_path_buf())
    }

    /// Whether `dir` is the scene file's folder as it was given: the
    /// parent of the scene's path, `.` for a path with none.
    fn is_given_dir(&self, dir: &Path) -> bool {
        dir == self.given_dir || (dir.as_os_str().is_empty() && self.given_dir.as_os_str() == ".")
    }

    /// The file policy's roots, resolved at the first call.
    fn access(&self) -> &AccessRoots {
        self.access
            .get_or_init(|| AccessRoots::new(self.opts, &self.given_dir))
    }

    /// The scene file's folder, canonical (reads and writes are allowed
    /// below it).
    pub fn scene_dir(&self) -> &Path {
        &self.access().policy().scene_dir
    }

    /// Finds a file named by the scene and checks the read policy.
    pub fn find_readable(&mut self, name: &str, span: Span, exts: &[&str]) -> PResult<PathBuf> {
        let here = self.current_dir();
        let a = self.access();
        // The scene file's folder as given ("" for `scene.pov`) and the
        // canonical one that heads the search are one folder: a name that
        // is not in the one is not in the other, and its probe, a `stat`
        // for each include of the scene file, is not made twice.
        let search = match &here {
            Some(h) if self.is_given_dir(h) => &a.search[1..],
            _ => &a.search[..],
        };
        let mut is_file = |p: &Path| a.is_file(p);
        let found = crate::source::resolve_with(name, here.as_deref(), search, exts, &mut is_file)
            .or_else(|| {
                crate::source::resolve_with(name, None, a.standard_search(), exts, &mut is_file)
            });
        let Some(p) = found else {
            return Err(self.err(span, format!("cannot find file '{name}'")));
        };
        if !a.plainly_in_search_folder(&p) {
            self.check_access(&p, false, span)?;
        }
        Ok(p)
    }

    /// The file-access policy (issue 9): reads below the scene folder, the
    /// library paths and `allow_read`; writes below the scene folder and
    /// `allow_write`. Paths are canonicalized first (for a file that does
    /// not exist yet, its parent).
    pub fn check_access(&self, path: &Path, write: bool, span: Span) -> PResult<PathBuf> {
        let a = self.access();
        // The policy first: resolving its folders seeds the cache.
        let policy = a.policy();
        let canon = a.canonical(path);
        let roots = if write { &policy.write } else { &policy.read };
        let ok = roots.iter().any(|r| canon.starts_with(r))
            || (!write && self.in_standard_include_folder(path));
        if ok {
            Ok(canon)
        } else {
            let verb = if write { "writing" } else { "reading" };
            Err(self.err(
                span,
                format!(
                    "{verb} {} is outside the permitted folders",
                    canon.display()
                ),
            ))
        }
    }

    pub fn intern(&mut self, s: &str) -> Sym {
        self.interner.intern(s)
    }

    /// Notes that the scene has created, written or closed a file: the
    /// include search looks at the folders again, and a file included
    /// before is read again (a scene may `#include` what it wrote, write it
    /// anew and include it again, as POV-Ray allows).
    pub(crate) fn files_changed(&mut self) {
        // Roots not resolved yet have probed nothing.
        if let Some(a) = self.access.get() {
            a.forget_probes();
        }
        self.file_cache.clear();
    }

    /// Whether `path` names an entry of a standard include folder. Those
    /// folders belong to the POV-Ray installation, and their entries may be
    /// symbolic links into the system's font folder (`cyrvetic.ttf` ->
    /// `/usr/share/fonts/truetype/povray/`), so only the folders on the way
    /// are resolved, not the entry itself.
    fn in_standard_include_folder(&self, path: &Path) -> bool {
        let (Some(parent), Some(_)) = (path.parent(), path.file_name()) else {
            return false;
        };
        let a = self.access();
        let standard = &a.policy().standard;
        standard.contains(&a.canonical(parent))
    }
}

/// Levenshtein distance between two short byte strings.
fn edit_distance(a: &[u8], b: &[u8]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, &ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// A cached prepared object and the value it was made from.
pub(crate) type PreparedEntry = (
    Rc<crate::value::Obj>,
    Option<Box<dyn crate::queries::PreparedObject>>,
);

/// Resolves `..` and symbolic links; for a missing file, of its parent.
pub fn canonical(p: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(p)
    };
    match (abs.parent(), abs.file_name()) {
        (Some(parent), Some(name)) => canonical(parent).join(name),
        _ => abs,
    }
}
