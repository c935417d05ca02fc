//! The scene language front end: POV-Ray 3.7 scene files to `scene::Scene`.
//!
//! ```no_run
//! let opts = sdl::ParseOptions::default();
//! match sdl::parse_file(std::path::Path::new("scene.pov"), &opts) {
//!     Ok(p) => println!("{} objects", p.scene.objects.len()),
//!     Err(f) => eprint!("{}", f.error.render(&f.sources)),
//! }
//! ```
//!
//! See `docs/sdl.md` for the design: a token stream with directives
//! expanded on the fly feeding an evaluating recursive-descent parser.

pub mod bounds;
pub mod builtins;
pub mod diag;
pub mod function;
pub mod fxhash;
pub mod keywords;
pub mod lexer;
pub mod math;
pub mod outfile;
pub mod parse;
pub mod queries;
pub mod rand;
pub mod source;
pub mod value;

use std::path::{Path, PathBuf};

pub use diag::{Diagnostic, Note, Severity};
pub use source::SourceMap;

/// Standard include folders searched after the library paths, when present.
const STANDARD_INCLUDES: &[&str] = &[
    "/usr/share/povray-3.7/include",
    "/usr/share/povray/include",
    "/usr/local/share/povray-3.7/include",
];

/// Stack for the parser: deep but bounded recursion (nesting is
/// limited to `parse::MAX_NESTING` levels and calls to `MAX_CALL_DEPTH`).
const PARSER_STACK: usize = 512 << 20;

#[derive(Clone, Debug)]
pub struct ParseOptions {
    /// `+L` paths and `Library_Path`, searched after the scene's folder.
    pub library_paths: Vec<PathBuf>,
    pub clock: f64,
    pub clock_delta: f64,
    pub frame_number: i64,
    pub initial_frame: i64,
    pub final_frame: i64,
    pub initial_clock: f64,
    pub final_clock: f64,
    pub clock_on: bool,
    pub image_width: u32,
    pub image_height: u32,
    /// `Declare=NAME=VALUE` from the command line.
    pub declares: Vec<(String, f64)>,
    /// Extra folders the scene may read (besides its own and the library paths).
    pub allow_read: Vec<PathBuf>,
    /// Extra folders the scene may write (besides its own).
    pub allow_write: Vec<PathBuf>,
    /// Whether the scene's own folder is writable (the default). Tools that
    /// parse untrusted text from their working folder (the fuzz targets,
    /// the corpus test) turn it off so that `#fopen ... write` can create
    /// nothing but in `allow_write`.
    pub scene_dir_writable: bool,
    /// Byte budget for arrays, strings and meshes.
    pub max_memory: u64,
    /// The renderer's geometry for `trace`, `inside` and `min_extent`
    /// (see `queries`); without it the analytic shapes of `bounds` answer.
    pub geometry: Option<queries::Geometry>,
    /// Stop with an error after this many tokens have been read (macro and
    /// loop bodies count each time they run). An endless `#while` is the
    /// scene's right, so the default is unlimited; fuzzing and corpus runs
    /// set a bound.
    pub max_tokens: u64,
    /// Never free the parser's own state (symbol tables, macros, file
    /// texts): for a process that ends right after the parse, as `strahl
    /// check` does, where even handing it to a thread to free costs time.
    /// Off by default: the state goes with the result
    /// ([`Parsed::parser_state`]) and is freed on a detached thread when
    /// that is dropped (after a failed parse, at once).
    pub leak_parser_state: bool,
}

impl Default for ParseOptions {
    fn default() -> Self {
        ParseOptions {
            library_paths: Vec::new(),
            clock: 0.0,
            clock_delta: 0.0,
            frame_number: 0,
            initial_frame: 1,
            final_frame: 1,
            initial_clock: 0.0,
            final_clock: 1.0,
            clock_on: false,
            image_width: 320,
            image_height: 240,
            declares: Vec::new(),
            allow_read: Vec::new(),
            allow_write: Vec::new(),
            scene_dir_writable: true,
            max_memory: 4 << 30,
            geometry: None,
            max_tokens: u64::MAX,
            leak_parser_state: false,
        }
    }
}

impl ParseOptions {
    /// The library paths followed by the standard include folders that exist.
    pub fn all_library_paths(&self) -> Vec<PathBuf> {
        self.library_paths_then(&standard_include_folders())
    }

    /// The library paths followed by those of `standard` not among them.
    pub(crate) fn library_paths_then(&self, standard: &[PathBuf]) -> Vec<PathBuf> {
        let mut v = self.library_paths.clone();
        for p in standard {
            if !v.contains(p) {
                v.push(p.clone());
            }
        }
        v
    }
}

/// The standard include folders that exist, in search order.
pub(crate) fn standard_include_folders() -> Vec<PathBuf> {
    STANDARD_INCLUDES
        .iter()
        .map(PathBuf::from)
        .filter(|p| p.is_dir())
        .collect()
}

/// A parsed scene.
#[derive(Debug)]
pub struct Parsed {
    pub scene: scene::Scene,
    pub warnings: Vec<Diagnostic>,
    pub sources: SourceMap,
    /// `#debug` (and `#render`, `#statistics`) text, in order.
    pub debug_output: Vec<String>,
    /// The data files (images, height fields, densities) the scene names,
    /// each with the place it is first named, for errors found on reading
    /// them after the parse.
    pub data_files: Vec<(String, scene::Span)>,
    /// The parser's own state, freed on a thread of its own when this is
    /// dropped. Its holder picks the moment: a process's first thread
    /// costs about 0.15 ms to start (most of an empty scene's parse when
    /// it was started before the result was handed back), and the CLI
    /// starts its render threads first.
    pub parser_state: ParserState,
}

/// What a parse leaves besides its result (symbol tables, macros,
/// prepared `trace` geometry, file texts); dropping it frees that on a
/// detached thread. The default holds nothing.
#[derive(Default)]
pub struct ParserState(Option<Leftover>);

impl Drop for ParserState {
    fn drop(&mut self) {
        if let Some(leftover) = self.0.take() {
            free_in_background(leftover);
        }
    }
}

impl std::fmt::Debug for ParserState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "ParserState(held)"
        } else {
            "ParserState(none)"
        })
    }
}

/// A failed parse: the error, the warnings before it, and the sources.
#[derive(Debug)]
pub struct Failure {
    pub error: Diagnostic,
    pub warnings: Vec<Diagnostic>,
    pub sources: SourceMap,
    pub debug_output: Vec<String>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.error.render(&self.sources))
    }
}

impl std::error::Error for Failure {}

/// Parses a scene file.
// The `Failure` shape is the CLI contract; it is built once per parse.
#[allow(clippy::result_large_err)]
pub fn parse_file(path: &Path, opts: &ParseOptions) -> Result<Parsed, Failure> {
    let name = path.display().to_string();
    let text = match source::read_text(path) {
        Ok(t) => t,
        Err(e) => {
            let mut sources = SourceMap::new();
            let id = sources.add(name.clone(), path.to_path_buf(), "".into());
            return Err(Failure {
                error: Diagnostic::error(
                    scene::Span::new(id, 0, 0),
                    format!("cannot read {name}: {e}"),
                ),
                warnings: Vec::new(),
                sources,
                debug_output: Vec::new(),
            });
        }
    };
    let dir = path
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .unwrap_or(Path::new("."));
    run(&name, path.to_path_buf(), dir.to_path_buf(), text, opts)
}

/// Parses scene text (for tests and tools); includes resolve relative to
/// the current folder.
#[allow(clippy::result_large_err)]
pub fn parse_str(name: &str, text: &str, opts: &ParseOptions) -> Result<Parsed, Failure> {
    let dir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    run(name, dir.join(name), dir, text.into(), opts)
}

#[allow(clippy::result_large_err)]
fn run(
    name: &str,
    path: PathBuf,
    dir: PathBuf,
    text: std::sync::Arc<str>,
    opts: &ParseOptions,
) -> Result<Parsed, Failure> {
    // The parser recurses; it runs on the calling thread, on a stack of
    // its own large enough for the nesting limits. A thread of its own (as
    // before) cost up to 1.5 ms of wall time per parse in waking it on
    // another CPU.
    let (result, stack) = match on_parser_stack(|| parse_and_hand_back(name, path, dir, text, opts))
    {
        Ok(r) => r,
        Err(why) => return Err(internal_failure(why)),
    };
    let mut result = *result;
    // Unmapping the stack (a system call, and the pages the parse used)
    // goes with the parser's state: never for a process that ends now, on
    // the thread that frees the state otherwise.
    if opts.leak_parser_state {
        std::mem::forget(stack);
    } else if let Ok(Parsed {
        parser_state: ParserState(Some(leftover)),
        ..
    }) = &mut result
    {
        leftover.stack = Some(stack);
    }
    result
}

/// The mapping of a parser stack, unmapped when dropped (never while the
/// parser runs on it: it is handed out once `on_parser_stack` has left it).
#[cfg(unix)]
struct ParserStack {
    base: *mut libc::c_void,
    len: usize,
}

#[cfg(not(unix))]
struct ParserStack;

#[cfg(unix)]
impl Drop for ParserStack {
    fn drop(&mut self) {
        // SAFETY: the mapping was made by `on_parser_stack`, nothing runs
        // on it or points into it any more, and it is unmapped once.
        unsafe {
            libc::munmap(self.base, self.len);
        }
    }
}

// SAFETY: the mapping is plain memory that nothing refers into once the
// parse has left it; any thread may unmap it.
#[cfg(unix)]
unsafe impl Send for ParserStack {}

/// Runs `f` on the calling thread on a fresh stack of `PARSER_STACK`
/// bytes (see [`map_parser_stack`]); returns its result and the stack,
/// which is unmapped when that is dropped. A panic in `f` comes back as an
/// error.
#[cfg(unix)]
fn on_parser_stack<R>(f: impl FnOnce() -> R) -> Result<(R, ParserStack), &'static str> {
    let (mapping, stack) = map_parser_stack()?;
    // The callback must not unwind through the stack switch: a panic is
    // caught on the new stack and reported after it.
    // SAFETY: `stack` is the top `PARSER_STACK` bytes of the mapping,
    // which nothing else uses and which outlives the call.
    let r = unsafe {
        psm::on_stack(stack, PARSER_STACK, move || {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        })
    };
    match r {
        Ok(r) => Ok((r, mapping)),
        Err(_) => Err("the parser panicked"),
    }
}

/// A mapping for a parser stack, mapped as it is touched, with no
/// accessible memory right below it, so that an overflow faults; and the
/// lowest address of its `PARSER_STACK` bytes of stack.
///
/// On Linux the mapping is a `MAP_GROWSDOWN` one: the kernel keeps its
/// stack guard gap (1 MB by default) below it free of other mappings, and
/// lets it grow into that gap only within `RLIMIT_STACK`, which 512 MB is
/// beyond, so an access below it faults. That takes one system call; a
/// plain mapping with an inaccessible guard page of its own (elsewhere)
/// takes a second, `mprotect`: 4 us of a small scene's parse here.
#[cfg(unix)]
fn map_parser_stack() -> Result<(ParserStack, *mut u8), &'static str> {
    // SAFETY: sysconf has no preconditions.
    let page = usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) })
        .ok()
        .filter(|&p| p >= 4096 && p.is_power_of_two())
        .unwrap_or(4096);
    // The lowest page is not part of the stack: it is the guard elsewhere.
    let len = PARSER_STACK + page;
    #[cfg(any(target_os = "linux", target_os = "android"))]
    const GROWS_DOWN: libc::c_int = libc::MAP_GROWSDOWN;
    #[cfg(not(any(target_os = "linux", target_os = "android")))]
    const GROWS_DOWN: libc::c_int = 0;
    // SAFETY: a new private anonymous mapping that nothing else uses; the
    // returned `ParserStack` unmaps it.
    unsafe {
        let base = libc::mmap(
            std::ptr::null_mut(),
            len,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE
                | libc::MAP_ANONYMOUS
                | libc::MAP_NORESERVE
                | libc::MAP_STACK
                | GROWS_DOWN,
            -1,
            0,
        );
        if base == libc::MAP_FAILED {
            return Err("cannot map the parser's stack");
        }
        if GROWS_DOWN == 0 && libc::mprotect(base, page, libc::PROT_NONE) != 0 {
            libc::munmap(base, len);
            return Err("cannot map the parser's stack");
        }
        Ok((ParserStack { base, len }, base.cast::<u8>().add(page)))
    }
}

#[cfg(not(unix))]
fn on_parser_stack<R>(f: impl FnOnce() -> R) -> Result<(R, ParserStack), &'static str> {
    stacker::grow(PARSER_STACK, || {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
    })
    .map(|r| (r, ParserStack))
    .map_err(|_| "the parser panicked")
}

fn internal_failure(msg: &str) -> Failure {
    let mut sources = SourceMap::new();
    let id = sources.add("<internal>".into(), PathBuf::new(), "".into());
    Failure {
        error: Diagnostic::error(scene::Span::new(id, 0, 0), msg),
        warnings: Vec::new(),
        sources,
        debug_output: Vec::new(),
    }
}

/// The parser's state once its result is out (symbol tables, macros,
/// prepared `trace` geometry, file texts: 2 to 5 % of the parse of a scene
/// with the standard includes to free), with the copy of the options it
/// borrows. The parser is boxed, so that `Parsed`, which holds this, is
/// small: results of 3.4 KB moved by value through the parse's first
/// frames made them 14 KB, four fresh pages of the parser's stack.
struct Leftover {
    parser: std::mem::ManuallyDrop<Box<parse::Parser<'static>>>,
    /// From `Box::into_raw`; `parser` borrows it, so it is freed after.
    opts: *mut ParseOptions,
    /// The stack the parse ran on, once it has left it; unmapped last.
    stack: Option<ParserStack>,
}

impl Drop for Leftover {
    fn drop(&mut self) {
        // SAFETY: the parser is dropped once, here, and nothing uses it
        // after; then nothing borrows the options any more, and `opts`
        // came from `Box::into_raw` and is freed once.
        unsafe {
            std::mem::ManuallyDrop::drop(&mut self.parser);
            drop(Box::from_raw(self.opts));
        }
    }
}

// SAFETY: a `Leftover` is the whole state of one parse and nothing else
// refers into it: the rest of what the parse returns (`Parsed` but for
// its `parser_state`, `Failure`) is `Send` (asserted below), so it holds
// none of the parser's `Rc`s, and the parser keeps no thread-local state.
// Moving all of it to another thread moves every owner of each `Rc` and
// `RefCell` together.
unsafe impl Send for Leftover {}

const _: () = {
    const fn send<T: Send>() {}
    send::<scene::Scene>();
    send::<Vec<Diagnostic>>();
    send::<SourceMap>();
    send::<Vec<String>>();
    send::<Vec<(String, scene::Span)>>();
    send::<Failure>();
};

/// Frees the parser's state on a thread of its own that nobody waits for,
/// so the caller has its result at once (a process that exits first never
/// pays for it). The thread gets the parser's stack: dropping deep values
/// recurses.
fn free_in_background(leftover: Leftover) {
    let ours = std::sync::Arc::new(std::sync::Mutex::new(Some(leftover)));
    let theirs = ours.clone();
    let spawned = std::thread::Builder::new()
        .stack_size(PARSER_STACK)
        .spawn(move || drop(theirs.lock().ok().and_then(|mut l| l.take())));
    if spawned.is_err() {
        // Without a thread (a process limit), on a stack of its own here.
        if let Some(l) = ours.lock().ok().and_then(|mut l| l.take()) {
            // The stack made for this is unmapped at once, after it.
            let _ = on_parser_stack(move || drop(l));
        }
    }
}

/// Parses on the calling thread's current stack and returns the result;
/// the parser's own state is freed in the background.
///
/// The result comes back boxed, and the parser is made in a frame of its
/// own: every page of the parser's stack that the parse reaches is a page
/// fault (about 2.5 us here), and the result (1.2 KB) copied through the
/// layers of the stack switch and the parser (2.4 KB) made on the stack
/// before it went to the heap put 8 KB above the parse's first frame.
#[allow(clippy::result_large_err)]
fn parse_and_hand_back(
    name: &str,
    path: PathBuf,
    dir: PathBuf,
    text: std::sync::Arc<str>,
    opts: &ParseOptions,
) -> Box<Result<Parsed, Failure>> {
    let opts: *mut ParseOptions = Box::into_raw(Box::new(opts.clone()));
    // SAFETY: the options live until the `Leftover` that holds this
    // parser frees them, after the parser.
    let opts_ref: &'static ParseOptions = unsafe { &*opts };
    let mut p = new_parser(opts_ref, dir);
    let result = p.start(name, path, text).and_then(|_| p.parse_scene());
    hand_back(p, opts, result)
}

/// The parse's result and the parser's state, once the parse has run.
/// Split from `parse_and_hand_back`, whose frame lies under every frame of
/// the parse: its locals (the result, and the scene moved through it)
/// made that frame 1.6 KB instead of 0.4 KB, which every chain of the
/// parse's frames sat on.
#[inline(never)]
#[allow(clippy::result_large_err)]
fn hand_back(
    mut p: Box<parse::Parser<'static>>,
    opts: *mut ParseOptions,
    result: parse::PResult<()>,
) -> Box<Result<Parsed, Failure>> {
    let leak = p.opts.leak_parser_state;
    let closed = outfile::close_all(&p.out_files);
    let result = match (result, closed) {
        (Ok(()), Err(e)) => Err(e),
        (Err(e), Err(c)) => {
            p.warnings.push(Diagnostic {
                severity: Severity::Warning,
                ..*c
            });
            Err(e)
        }
        (r, Ok(())) => r,
    };
    let warnings = std::mem::take(&mut p.warnings);
    let sources = std::mem::take(&mut p.sources);
    let debug_output = std::mem::take(&mut p.debug_output);
    let mut out = Box::new(match result {
        Ok(()) => Ok(Parsed {
            scene: std::mem::take(&mut p.scene),
            warnings,
            sources,
            debug_output,
            data_files: std::mem::take(&mut p.data_files),
            parser_state: ParserState::default(),
        }),
        Err(e) => Err(Failure {
            error: *e,
            warnings,
            sources,
            debug_output,
        }),
    });
    let leftover = Leftover {
        parser: std::mem::ManuallyDrop::new(p),
        opts,
        stack: None,
    };
    if leak {
        std::mem::forget(leftover);
        return out;
    }
    match &mut *out {
        Ok(parsed) => parsed.parser_state = ParserState(Some(leftover)),
        Err(_) => free_in_background(leftover),
    }
    out
}

/// A new parser on the heap, made in this frame, which has returned by
/// the time the parse runs (see `parse_and_hand_back`).
#[inline(never)]
fn new_parser(opts: &'static ParseOptions, dir: PathBuf) -> Box<parse::Parser<'static>> {
    Box::new(parse::Parser::new(opts, dir))
}

#[cfg(all(test, unix))]
mod tests {
    /// An overflow of a parser stack faults before it reaches other
    /// memory. The test runs itself again as a child process, which maps a
    /// parser stack, asks for a mapping right below it, and writes a byte a
    /// page from the stack's lowest address down: it must die of SIGSEGV
    /// before a write would land in the other mapping (exit status 3). The
    /// child's stack size limit is the usual 8 MB, as a larger one would
    /// let a Linux stack mapping grow into its guard gap.
    #[test]
    fn an_overflow_of_the_parser_stack_faults() {
        use std::os::unix::process::ExitStatusExt;
        const CHILD: &str = "SDL_PARSER_STACK_GUARD_CHILD";
        if std::env::var_os(CHILD).is_some() {
            // SAFETY: plain system calls, and writes that are meant to
            // fault, below the stack, where nothing of this process is.
            unsafe {
                let mut limit = libc::rlimit {
                    rlim_cur: 0,
                    rlim_max: 0,
                };
                libc::getrlimit(libc::RLIMIT_STACK, &mut limit);
                limit.rlim_cur = 8 << 20;
                libc::setrlimit(libc::RLIMIT_STACK, &limit);
                let (mapping, low) = super::map_parser_stack().expect("mapped");
                let size = 64 << 10;
                // Asked for right below the mapping (a hint, which the
                // kernel follows where the place is free).
                let near = libc::mmap(
                    mapping
                        .base
                        .cast::<u8>()
                        .wrapping_sub(size)
                        .cast::<libc::c_void>(),
                    size,
                    libc::PROT_READ | libc::PROT_WRITE,
                    libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                    -1,
                    0,
                )
                .cast::<u8>();
                assert!(near.cast::<libc::c_void>() != libc::MAP_FAILED);
                let mut at = low.wrapping_sub(1);
                for _ in 0..(4 << 20) / 4096 {
                    if at >= near && at < near.wrapping_add(size) {
                        std::process::exit(3);
                    }
                    std::ptr::write_volatile(at, 1);
                    at = at.wrapping_sub(4096);
                }
            }
            // Not reached when the guard holds.
            std::process::exit(0);
        }
        let exe = std::env::current_exe().unwrap();
        let status = std::process::Command::new(exe)
            .args([
                "--exact",
                "tests::an_overflow_of_the_parser_stack_faults",
                "--test-threads=1",
            ])
            .env(CHILD, "1")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        assert_eq!(status.signal(), Some(libc::SIGSEGV), "{status:?}");
    }
}
