//! `strahl`: renders POV-Ray 3.7 scenes.
//!
//! ```text
//! strahl +Iscene.pov +Oscene.png +W640 +H480 +A0.3     POV-Ray style
//! strahl render scene.pov -o scene.png --width 640     long options
//! strahl check scene.pov                               parse only
//! ```
//!
//! The only crate that prints and calls `process::exit`.

mod farm;
mod queries;
mod settings;

use anyhow::{anyhow, bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use settings::{FileType, Frame, Settings};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const POV_HELP: &str = "\
strahl renders POV-Ray 3.7 scene files by recursive ray tracing.

Usage:
  strahl [OPTIONS] [FILE.ini]... [+I]SCENE.pov
  strahl render SCENE.pov [-o OUT] [--width N] [--height N] ...   (strahl render --help)
  strahl check SCENE.pov                                          parse only
  strahl merge -o OUT.png PART.png...                             assemble shards

POV-Ray style options (also as Key=Value in .ini files):
  +I<file>        input scene (Input_File_Name)
  +O<file>        output image (Output_File_Name); default: scene name, .png
  +W<n> +H<n>     image width and height (Width, Height; default 800x600)
  +A[t] / -A      anti-aliasing on with threshold t (default 0.3) / off
  +AM1 / +AM2     sampling method: adaptive, or adaptive recursive
  +R<n>           anti-aliasing depth, 1..9 (default 3)
  +J[n] / -J      jitter anti-aliasing samples by n (default 1.0) / off
  +WT<n>          number of render threads (default: all cores)
  +L<dir>         add an include folder (Library_Path)
  +Q<n>           quality (accepted; strahl always renders at full quality)
  +FN / +FN16     PNG output, 8 or 16 bits per channel
  +FP             PPM output
  +UA             write an alpha channel (transparent background)
  +SR +ER +SC +EC partial render: rows/columns, as fractions or pixels
  +K<n>           clock value
  +KFI<n> +KFF<n> initial and final frame (animation; output names numbered)
  +KI<n> +KF<n>   initial and final clock; +KC cyclic animation
  +SF<n> +EF<n>   render only frames n..m of the animation
  +C              continue an interrupted render from its saved state
  --shard K/N     render part K of N (rows, or frames when animating)
  Declare=N=V     declare a float identifier
  +D / -D         display (accepted and ignored: strahl has no window)
  +V / -V         progress and summary / quiet
  --allow-read DIR, --allow-write DIR   widen the file-access policy
  --allow-shellout                      allow .ini shell-out commands
  --max-memory BYTES                    memory budget for scene and image (default 4G)
";

#[derive(Parser)]
#[command(name = "strahl", version, about = "Renders POV-Ray 3.7 scene files")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to an image file.
    Render(RenderArgs),
    /// Parse a scene without rendering it; exit 0 when it parses.
    Check(CheckArgs),
    /// Assemble the parts of a sharded render into one image.
    Merge(MergeArgs),
}

#[derive(Args)]
struct MergeArgs {
    /// The image to write.
    #[arg(short, long)]
    output: PathBuf,
    /// The shard images (PNG files written with --shard or +SR/+ER/+SC/+EC).
    #[arg(required = true)]
    parts: Vec<PathBuf>,
}

#[derive(Args)]
struct CommonArgs {
    /// Add an include folder (like +L).
    #[arg(short = 'L', long = "library-path")]
    library_path: Vec<PathBuf>,
    /// Allow the scene to read files below DIR.
    #[arg(long = "allow-read", value_name = "DIR")]
    allow_read: Vec<PathBuf>,
    /// Allow the scene to write files below DIR.
    #[arg(long = "allow-write", value_name = "DIR")]
    allow_write: Vec<PathBuf>,
    /// Memory budget for the scene and the image, e.g. 512M or 8G (default 4G).
    #[arg(long = "max-memory", value_name = "BYTES", value_parser = parse_bytes)]
    max_memory: Option<u64>,
}

#[derive(Args)]
struct RenderArgs {
    /// The scene file (.pov).
    scene: PathBuf,
    /// Output image; default: the scene's name with .png.
    #[arg(short, long)]
    output: Option<PathBuf>,
    #[arg(long, default_value_t = 800)]
    width: u32,
    #[arg(long, default_value_t = 600)]
    height: u32,
    /// Anti-aliasing threshold (turns anti-aliasing on).
    #[arg(long, value_name = "THRESHOLD")]
    antialias: Option<f64>,
    /// Anti-aliasing sampling method, 1 or 2.
    #[arg(long, default_value_t = 1)]
    sampling_method: u32,
    /// Anti-aliasing depth, 1 to 9.
    #[arg(long, default_value_t = 3)]
    aa_depth: u32,
    /// Jitter amount for anti-aliasing samples.
    #[arg(long)]
    jitter: Option<f64>,
    /// Render threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Output format: png, png16 or ppm.
    #[arg(long, default_value = "png")]
    format: String,
    /// Write an alpha channel.
    #[arg(long)]
    alpha: bool,
    /// No progress or summary.
    #[arg(short, long)]
    quiet: bool,
    /// Render part K of N: a band of rows, or a run of frames when animating.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Continue an interrupted render from its saved state (like +C).
    #[arg(long = "continue")]
    continue_render: bool,
    #[command(flatten)]
    common: CommonArgs,
}

#[derive(Args)]
struct CheckArgs {
    /// The scene file (.pov).
    scene: PathBuf,
    #[command(flatten)]
    common: CommonArgs,
}

/// Access-policy switches that are not POV-Ray options.
#[derive(Default)]
struct Policy {
    allow_read: Vec<PathBuf>,
    allow_write: Vec<PathBuf>,
    allow_shellout: bool,
    /// Memory budget in bytes for what a scene may allocate (arrays,
    /// strings, meshes) and for the image; `None` is the default budget.
    max_memory: Option<u64>,
}

impl Policy {
    /// The policy the subcommands' long options give (shell-out commands
    /// come only from .ini files, which the subcommands do not read).
    fn from_args(a: &CommonArgs) -> Self {
        Policy {
            allow_read: a.allow_read.clone(),
            allow_write: a.allow_write.clone(),
            allow_shellout: false,
            max_memory: a.max_memory,
        }
    }

    fn max_memory(&self) -> u64 {
        self.max_memory
            .unwrap_or_else(|| sdl::ParseOptions::default().max_memory)
    }
}

/// Parses a byte count with an optional K, M, G or T suffix (powers of 1024).
fn parse_bytes(s: &str) -> Result<u64> {
    let t = s.trim();
    let (num, shift) = match t.chars().last().map(|c| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 10),
        Some('M') => (&t[..t.len() - 1], 20),
        Some('G') => (&t[..t.len() - 1], 30),
        Some('T') => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let n: u64 = num
        .trim()
        .parse()
        .map_err(|_| anyhow!("invalid byte count '{s}' (e.g. 512M, 8G)"))?;
    n.checked_mul(1u64 << shift)
        .ok_or_else(|| anyhow!("byte count '{s}' is too large"))
}

/// Lets glibc grow a heap 8 MiB at a time. glibc grows a non-main thread's
/// heap by the bytes asked for: with the parser on a thread of its own, a
/// scene with the standard includes made about 260 `mprotect` calls, 8% of
/// `strahl check`'s CPU time (measured with strace and perf); the main
/// heap's `brk` steps are likewise few. The pages are still only touched
/// as used.
fn grow_heaps_in_large_steps() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        const M_TOP_PAD: i32 = -2;
        // SAFETY: mallopt only changes an allocator tuning value; it is
        // called before any other thread exists.
        unsafe {
            mallopt(M_TOP_PAD, 8 << 20);
        }
    }
}

fn main() -> ExitCode {
    grow_heaps_in_large_steps();
    render::pattern_fn::install();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("render") | Some("check") | Some("merge") | Some("help") => run_subcommand(),
        Some("--help") | Some("-h") | None => {
            print!("{POV_HELP}");
            Ok(ExitCode::SUCCESS)
        }
        Some("--version") => {
            println!("strahl {}", env!("CARGO_PKG_VERSION"));
            Ok(ExitCode::SUCCESS)
        }
        _ => run_povray_style(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("strahl: error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run_subcommand() -> Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return Ok(ExitCode::from(code));
        }
    };
    match cli.command {
        Command::Render(a) => {
            let mut s = Settings {
                input: Some(a.scene),
                output: a.output,
                width: a.width,
                height: a.height,
                ..Default::default()
            };
            if let Some(t) = a.antialias {
                s.antialias = true;
                s.aa_threshold = t;
            }
            s.aa_method = a.sampling_method;
            s.aa_depth = a.aa_depth;
            if let Some(j) = a.jitter {
                s.jitter = j > 0.0;
                s.jitter_amount = j;
            }
            s.threads = a.threads;
            match a.format.as_str() {
                "png" => {}
                "png16" => s.bits16 = true,
                "ppm" => s.file_type = FileType::Ppm,
                other => bail!("unknown format '{other}' (png, png16 or ppm)"),
            }
            s.alpha = a.alpha;
            s.verbose = !a.quiet;
            s.shard = a.shard.as_deref().map(farm::parse_shard).transpose()?;
            s.continue_render = a.continue_render;
            let policy = Policy::from_args(&a.common);
            s.library_paths = a.common.library_path;
            render(&s, &policy)
        }
        Command::Merge(a) => {
            farm::merge(&a.output, &a.parts)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Check(a) => {
            let policy = Policy::from_args(&a.common);
            let s = Settings {
                input: Some(a.scene),
                library_paths: a.common.library_path,
                ..Default::default()
            };
            check(&s, &policy)
        }
    }
}

fn run_povray_style(args: &[String]) -> Result<ExitCode> {
    let mut s = Settings::default();
    let mut policy = Policy::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--allow-read" => policy.allow_read.push(
                it.next()
                    .ok_or_else(|| anyhow!("--allow-read needs a folder"))?
                    .into(),
            ),
            "--allow-write" => policy.allow_write.push(
                it.next()
                    .ok_or_else(|| anyhow!("--allow-write needs a folder"))?
                    .into(),
            ),
            "--allow-shellout" => policy.allow_shellout = true,
            "--max-memory" => {
                policy.max_memory = Some(parse_bytes(
                    it.next()
                        .ok_or_else(|| anyhow!("--max-memory needs a size"))?,
                )?)
            }
            "--shard" => {
                s.shard = Some(farm::parse_shard(
                    it.next().ok_or_else(|| anyhow!("--shard needs K/N"))?,
                )?)
            }
            a if a.starts_with("--shard=") => {
                s.shard = Some(farm::parse_shard(&a["--shard=".len()..])?)
            }
            _ => s.apply_arg(a).map_err(|e| anyhow!("{e}"))?,
        }
    }
    render(&s, &policy)
}

fn parse_options(s: &Settings, policy: &Policy, frame: Option<Frame>) -> sdl::ParseOptions {
    let mut o = sdl::ParseOptions::default();
    o.geometry = Some(sdl::queries::Geometry(std::sync::Arc::new(
        queries::RenderQueries,
    )));
    o.allow_read.extend(s.allow_read.iter().cloned());
    o.allow_write.extend(s.allow_write.iter().cloned());
    o.library_paths = s.library_paths.clone();
    o.clock = s.clock;
    let anim = &s.animation;
    o.initial_frame = anim.initial_frame;
    o.final_frame = anim.final_frame.unwrap_or(anim.initial_frame);
    o.initial_clock = anim.initial_clock;
    o.final_clock = anim.final_clock;
    if let Some(f) = frame {
        o.clock = f.clock;
        o.clock_delta = f.clock_delta;
        o.frame_number = f.number;
        o.clock_on = true;
    }
    o.image_width = s.width;
    o.image_height = s.height;
    o.declares = s.declares.clone();
    o.allow_read.extend(policy.allow_read.iter().cloned());
    o.allow_write.extend(policy.allow_write.iter().cloned());
    o.max_memory = policy.max_memory();
    if let Some(out) = s.output_path() {
        let dir = out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map(PathBuf::from)
            .unwrap_or_else(|| ".".into());
        o.allow_read.push(dir.clone());
        o.allow_write.push(dir);
    }
    o
}

/// Parses the scene, printing warnings and `#debug` output; on failure
/// prints the error and returns `None`. With `exits_after` (the process
/// ends after this parse) the parser's own state is never freed. Also
/// returns the parse time: like POV-Ray's `Parse Time`, it starts when
/// the scene is read, after the options and include paths are set up.
fn parse(
    s: &Settings,
    policy: &Policy,
    frame: Option<Frame>,
    exits_after: bool,
) -> Result<(Option<sdl::Parsed>, std::time::Duration)> {
    let input = s
        .input
        .as_ref()
        .ok_or_else(|| anyhow!("no input scene given (use +Iscene.pov)"))?;
    if !input.exists() {
        bail!("cannot open scene file {}", input.display());
    }
    let mut opts = parse_options(s, policy, frame);
    opts.leak_parser_state = exits_after;
    let start = Instant::now();
    // The scene's messages go to stderr in one write: stderr is unbuffered,
    // and a write per `#debug` or warning cost ~2 us each inside the parse
    // time (incdemo/debug.pov writes 40).
    let mut text = String::new();
    let result = match sdl::parse_file(input, &opts) {
        Ok(p) => {
            push_messages(&mut text, &p.debug_output, &p.warnings, &p.sources);
            Some(p)
        }
        Err(f) => {
            let diagnostics = f.warnings.iter().chain(std::iter::once(&f.error));
            push_messages(&mut text, &f.debug_output, diagnostics, &f.sources);
            None
        }
    };
    if !text.is_empty() {
        use std::io::Write;
        // Like eprint!: a closed stderr is not the scene's failure.
        let _ = std::io::stderr().lock().write_all(text.as_bytes());
    }
    Ok((result, start.elapsed()))
}

/// The scene's `#debug` text, then its diagnostics, a line each.
fn push_messages<'a>(
    text: &mut String,
    debug_output: &[String],
    diagnostics: impl IntoIterator<Item = &'a sdl::Diagnostic>,
    sources: &sdl::SourceMap,
) {
    push_debug_output(text, debug_output);
    for d in diagnostics {
        text.push_str(&d.render(sources));
        text.push('\n');
    }
}

/// The scene's `#debug` text as it wrote it; when it ends inside a line,
/// a line break follows, so that warnings, errors and the summary line
/// after it start a line of their own (`FILE:LINE:COL: ...`, `strahl: ...`).
fn push_debug_output(text: &mut String, chunks: &[String]) {
    for chunk in chunks {
        text.push_str(chunk);
    }
    if chunks
        .iter()
        .rev()
        .find(|c| !c.is_empty())
        .is_some_and(|c| !c.ends_with('\n'))
    {
        text.push('\n');
    }
}

fn check(s: &Settings, policy: &Policy) -> Result<ExitCode> {
    Ok(match parse(s, policy, None, true)?.0 {
        Some(parsed) => {
            // The process ends now: freeing the scene object by object
            // would only cost time (4 to 12 % of `check` on big scenes).
            std::mem::forget(parsed);
            ExitCode::SUCCESS
        }
        None => ExitCode::from(1),
    })
}

/// The text chunks every image strahl writes carries.
pub fn software_text() -> Vec<(&'static str, String)> {
    vec![("Software", format!("strahl {}", env!("CARGO_PKG_VERSION")))]
}

fn render(s: &Settings, policy: &Policy) -> Result<ExitCode> {
    if !s.shellouts.is_empty() && !(policy.allow_shellout || s.allow_shellout) {
        let (k, v) = &s.shellouts[0];
        bail!("shell-out command {k}={v} refused: scenes may not run programs unless --allow-shellout is given");
    }
    if s.width == 0 || s.height == 0 {
        bail!("image size {}x{} is empty", s.width, s.height);
    }
    // Four f32 channels per pixel plus encoding: refuse absurd sizes up front.
    let bytes = s.width as u64 * s.height as u64 * 24;
    let budget = policy.max_memory();
    if bytes > budget {
        bail!(
            "image size {}x{} needs about {} MiB, more than the memory budget of {} MiB",
            s.width,
            s.height,
            bytes >> 20,
            budget >> 20
        );
    }
    if s.shard.is_some() && s.window().map_err(|e| anyhow!("{e}"))?.is_some() {
        bail!("--shard and +SR/+ER/+SC/+EC cannot be combined");
    }
    let out_path = s
        .output_path()
        .ok_or_else(|| anyhow!("no input scene given (use +Iscene.pov)"))?;
    shell_out(s, "pre_scene_command")?;
    let code = render_frames(s, policy, &out_path)?;
    if code == ExitCode::SUCCESS {
        shell_out(s, "post_scene_command")?;
    }
    Ok(code)
}

/// Runs the .ini shell-out command `key` (e.g. `Pre_Scene_Command`) with
/// `sh -c`, when the scene's .ini named one; `render` has already refused
/// them unless they are allowed.
fn shell_out(s: &Settings, key: &str) -> Result<()> {
    for (k, cmd) in &s.shellouts {
        if k.eq_ignore_ascii_case(key) {
            let status = std::process::Command::new("sh")
                .arg("-c")
                .arg(cmd)
                .status()
                .with_context(|| format!("cannot run {k}"))?;
            if !status.success() {
                bail!("{k} '{cmd}' failed with {status}");
            }
        }
    }
    Ok(())
}

fn render_frames(s: &Settings, policy: &Policy, out_path: &std::path::Path) -> Result<ExitCode> {
    let out_path = out_path.to_path_buf();
    if !s.animation.is_on() {
        let window = match s.shard {
            Some((k, n)) => Some(farm::shard_window(k, n, s.width, s.height)),
            None => s.window().map_err(|e| anyhow!("{e}"))?,
        };
        return render_frame(s, policy, None, window, &out_path);
    }
    let mut frames = s.animation.frames();
    if let Some((k, n)) = s.shard {
        let numbers: Vec<i64> = frames.iter().map(|f| f.number).collect();
        let mine = farm::shard_frames(k, n, &numbers);
        frames.retain(|f| mine.contains(&f.number));
    }
    let window = s.window().map_err(|e| anyhow!("{e}"))?;
    for f in frames {
        shell_out(s, "pre_frame_command")?;
        let code = render_frame(
            s,
            policy,
            Some(f),
            window,
            &s.animation.numbered(&out_path, f.number),
        )?;
        if code != ExitCode::SUCCESS {
            return Ok(code);
        }
        shell_out(s, "post_frame_command")?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The options that decide pixel values, for checksums.
fn pixel_options(s: &Settings, window: Option<render::Window>) -> String {
    format!(
        "{}x{} aa={}:{}:{}:{} jitter={}:{} alpha={} bits16={} type={:?} file_gamma={:?} window={:?}",
        s.width,
        s.height,
        s.antialias,
        s.aa_threshold,
        s.aa_method,
        s.aa_depth,
        s.jitter,
        s.jitter_amount,
        s.alpha,
        s.bits16,
        s.file_type,
        s.file_gamma,
        window
    )
}

fn render_frame(
    s: &Settings,
    policy: &Policy,
    frame: Option<Frame>,
    window: Option<render::Window>,
    out_path: &std::path::Path,
) -> Result<ExitCode> {
    let (Some(mut parsed), parse_time) = parse(s, policy, frame, false)? else {
        return Ok(ExitCode::from(1));
    };
    // Freed on a thread of its own once the render threads are started
    // (sdl::Parsed::parser_state).
    let parser_state = std::mem::take(&mut parsed.parser_state);

    // Preparing, tracing, hashing and freeing the object tree recurse once
    // per level of it, so the render threads get a stack sized for the
    // scene's deepest tree (at most sdl's `MAX_OBJECT_DEPTH` levels), and
    // the rest of the frame, down to freeing the scene, runs on one of them.
    let stack = RENDER_STACK_BASE + parsed.scene.max_object_depth() * RENDER_STACK_PER_LEVEL;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new().stack_size(stack);
        if let Some(n) = s.threads {
            b = b.num_threads(n.max(1));
        }
        b.build().context("cannot start render threads")?
    };
    drop(parser_state);
    pool.install(move || render_parsed(s, window, out_path, parsed, parse_time))
}

/// Bytes of stack for a render thread, and the bytes more for each level
/// of the deepest object tree: a 2000-level chain of intersections,
/// unions, differences and merges, with shadows and reflection, needed
/// 3 MiB in all (2.5 MiB overflowed), about 1.5 KiB a level; the margin
/// is tenfold.
const RENDER_STACK_BASE: usize = 8 << 20;
const RENDER_STACK_PER_LEVEL: usize = 16 << 10;

/// Renders a parsed frame; runs on a render thread.
fn render_parsed(
    s: &Settings,
    window: Option<render::Window>,
    out_path: &std::path::Path,
    parsed: sdl::Parsed,
    parse_time: std::time::Duration,
) -> Result<ExitCode> {
    let aa = s.antialias.then_some(render::AntiAlias {
        threshold: s.aa_threshold,
        method: s.aa_method,
        depth: s.aa_depth,
        jitter: if s.jitter { s.jitter_amount } else { 0.0 },
    });
    let full = render::Window {
        x0: 0,
        y0: 0,
        x1: s.width,
        y1: s.height,
    };
    let win = window.unwrap_or(full);
    // Checksums hash the whole parsed scene, which is slow for big meshes:
    // computed only when a part, a saved state or +C needs one.
    let checksum = || farm::checksum(&parsed.scene, &pixel_options(s, None));
    let state_checksum_cell = std::sync::OnceLock::new();
    let state_checksum = || {
        *state_checksum_cell
            .get_or_init(|| farm::checksum(&parsed.scene, &pixel_options(s, Some(win))))
    };
    let state_path = farm::state_path(out_path);

    // Tiles finished by an earlier, interrupted run.
    let mut done: Vec<render::film::TileResult> = Vec::new();
    if s.continue_render {
        if let Some(state) = farm::load_state(&state_path)? {
            if state.checksum != state_checksum() {
                bail!(
                    "{} was saved for another scene or other options; remove it or render without +C",
                    state_path.display()
                );
            }
            done = state.tiles;
        }
    }
    let all_tiles = render::film::tiles(win);
    let todo: Vec<render::Window> = all_tiles
        .iter()
        .filter(|t| !done.iter().any(|(d, _)| d == *t))
        .copied()
        .collect();

    let total: u64 = todo
        .iter()
        .map(|t| ((t.x1 - t.x0) * (t.y1 - t.y0)) as u64)
        .sum();
    let bar = (s.verbose && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {percent}% {elapsed_precise} eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let interrupted = interrupt_flag();
    // STRAHL_STOP_AFTER_TILES=N simulates an interruption after N tiles (tests).
    let stop_after: Option<usize> = std::env::var("STRAHL_STOP_AFTER_TILES")
        .ok()
        .and_then(|v| v.parse().ok());
    let finished = std::sync::Mutex::new(std::mem::take(&mut done));
    let new_tiles = std::sync::atomic::AtomicUsize::new(0);
    let last_save = std::sync::Mutex::new(Instant::now());
    let render_start = Instant::now();
    let tracer = render::Tracer::new(
        &parsed.scene,
        s.width,
        s.height,
        &render::TraceOptions {
            alpha: s.alpha,
            max_trace_level: None,
        },
    );
    if report_image_errors(&parsed, &tracer.image_errors) {
        return Ok(ExitCode::from(1));
    }
    let (_, rays) = {
        render::film::render_tiles(&tracer, &todo, aa, &|tile, px| {
            if let Some(b) = &bar {
                b.inc(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as u64);
            }
            let mut fin = finished.lock().unwrap_or_else(|e| e.into_inner());
            fin.push((tile, px.to_vec()));
            let n = new_tiles.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            // Save the partial state now and then, so an interrupted render can continue.
            let mut last = last_save.lock().unwrap_or_else(|e| e.into_inner());
            if last.elapsed().as_secs_f64() > 5.0 {
                let _ = farm::save_state(
                    &state_path,
                    &farm::State {
                        checksum: state_checksum(),
                        tiles: fin.clone(),
                    },
                );
                *last = Instant::now();
            }
            let stop = interrupted.load(std::sync::atomic::Ordering::SeqCst)
                || stop_after.is_some_and(|k| n >= k);
            !stop
        })
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let render_time = render_start.elapsed();
    let finished = finished.into_inner().unwrap_or_else(|e| e.into_inner());
    if finished.len() < all_tiles.len() {
        farm::save_state(
            &state_path,
            &farm::State {
                checksum: state_checksum(),
                tiles: finished,
            },
        )?;
        eprintln!(
            "strahl: render interrupted; its state is saved in {}: run the same command with +C to continue",
            state_path.display()
        );
        return Ok(ExitCode::from(130));
    }
    let film = render::film::assemble(s.width, s.height, win, &finished, rays);

    if s.output_to_file {
        let gamma = render::output::Gamma::for_scene_and_file(
            parsed.scene.global.assumed_gamma,
            parsed.scene.declared_version,
            s.file_gamma,
        );
        let encoded = render::output::encode(&film, gamma, s.alpha, s.bits16);
        let format = match s.file_type {
            FileType::Png => render::output::Format::Png { bits16: s.bits16 },
            FileType::Ppm => render::output::Format::Ppm,
        };
        let mut text = software_text();
        if win != full {
            if s.file_type != FileType::Png {
                bail!("partial renders and shards are written as PNG (use +FN)");
            }
            text.push((farm::SIZE_KEY, format!("{}x{}", s.width, s.height)));
            text.push((farm::WINDOW_KEY, farm::window_text(&win)));
            text.push((farm::CHECKSUM_KEY, format!("{:016x}", checksum())));
        }
        render::output::write(out_path, &encoded, format, &text)?;
    }
    let _ = std::fs::remove_file(&state_path);
    if s.verbose {
        let secs = render_time.as_secs_f64();
        eprintln!(
            "strahl: {} {}x{}: parse {:.6}s, render {:.2}s, {} rays, {:.0} rays/s",
            out_path.display(),
            s.width,
            s.height,
            parse_time.as_secs_f64(),
            secs,
            rays,
            rays as f64 / secs.max(1e-9)
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Set when the user presses Ctrl-C: the render stops after the tiles in
/// flight and saves its state.
/// Prints an error for each image the scene names that could not be read
/// or decoded, at the place the scene names it, as POV-Ray stops on them;
/// a missing file was warned about during the parse and renders as grey.
/// Returns whether there was one.
fn report_image_errors(
    parsed: &sdl::Parsed,
    errors: &[render::texture::image::ImageError],
) -> bool {
    use render::texture::image::ImageError;
    let mut any = false;
    let mut reported = std::collections::HashSet::new();
    for e in errors {
        let path = match e {
            ImageError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
                continue
            }
            ImageError::Io { path, .. }
            | ImageError::Decode { path, .. }
            | ImageError::NoPalette { path } => path,
        };
        let message = e.to_string();
        if !reported.insert(message.clone()) {
            continue;
        }
        any = true;
        match parsed.data_files.iter().find(|(p, _)| p == path) {
            Some((_, span)) => eprintln!(
                "{}",
                sdl::diag::Diagnostic::error(*span, message).render(&parsed.sources)
            ),
            None => eprintln!("strahl: error: {message}"),
        }
    }
    any
}

fn interrupt_flag() -> &'static std::sync::atomic::AtomicBool {
    static FLAG: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        let _ = ctrlc::set_handler(|| FLAG.store(true, std::sync::atomic::Ordering::SeqCst));
    });
    &FLAG
}
