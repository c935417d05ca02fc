//! `cargo xtask bench`: strahl's speed against POV-Ray's on a fixed list of
//! scenes.
//!
//! Render mode times whole renders (640x480, `+A0.3`, all threads by
//! default); `--parse` mode times parsing alone, like with like: the
//! `Parse Time` POV-Ray reports in its statistics for a 1x1 render leaves
//! out its start-up, so strahl's figure leaves out its own (see
//! [`PARSE_HELP`]). The two renderers run alternately, so slow drift in the
//! machine's speed affects both alike; each number is the median of the
//! runs.

use crate::args::{self, Arg, Args};
use crate::conformance::resolve_program;
use crate::process::{Exit, Finished, Sandbox};
use crate::runner::{self, Engine, RenderSettings, Status};
use crate::scenes;
use anyhow::{bail, Context, Result};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

pub const USAGE: &str = "\
cargo xtask bench [OPTIONS]

Times strahl against POV-Ray, alternating them, median of N runs.

  --scenes FILE    scene list (default xtask/bench-scenes.txt): paths relative
                   to the repository or to the sample scenes folder; a line
                   may be a glob within the repository (tests/scenes/*.pov)
  --runs N         runs per renderer and scene (default 5)
  --size WxH       image size (default 640x480)
  --threads N      +WT<N> for both (default: number of cores)
  --parse          time parsing only (see below)
  --timeout S      per-run time limit in seconds (default 600)
  --strahl PATH    strahl binary (default target/release/strahl)
  --povray PATH    POV-Ray binary (default: povray on PATH)
  --samples DIR    sample scenes (default /usr/share/povray-3.7/scenes)
  --include DIR    POV-Ray include files (default /usr/share/povray-3.7/include)
  --over R         with --parse: list the scenes whose ratio is above R
                   (default 0.5, the target: half POV-Ray's parse time)
  --cpu            with --parse: compare CPU time, not wall time (for a
                   loaded machine)
  --jobs N         with --parse: POV-Ray runs at once (default 2; see below)
";

/// How `--parse` compares, printed with `--help`.
pub const PARSE_HELP: &str = "\
Parse times (--parse):
  POV-Ray: the `Parse Time` of its statistics for a 1x1 render (+W1 +H1 -A
    +WT1). POV-Ray starts that clock when it begins to read the scene, after
    its own start-up and include-path set-up, and stops it before bounding.
  strahl: rendered with the same options (the scene sees the same
    image_width and image_height). The parse time is the one strahl's
    summary line reports (`strahl: out.png 1x1: parse 0.0123s, ...`) when it
    gives at least four decimals; otherwise that figure when it is at
    least 0.1 s, and below that the render's wall time less strahl's
    start-up, the median wall time of rendering an empty scene the same
    way, measured first (printed in the header).
  --cpu: POV-Ray's parse CPU-seconds (the line below Parse Time) against
    the CPU time of `strahl check FILE -L DIR...` less that of the empty
    scene. On a busy machine wall times of a few milliseconds are mostly
    waiting. `check` has no image size option: scenes see its default
    image_width and image_height (800x600), not 1x1, which matters only
    to scenes that loop over the image size (mesh_camera/ess/ess-*.pov).
  Runs: POV-Ray --runs times, as often as strahl when its median
    reading is under 10 ms, and at least 36 times under 2 ms (its
    readings are then mostly 0 and 1, and their mean over 9 runs is
    uncertain by up to 0.17 ms); strahl three times as often, at least 9 (a run
    costs it milliseconds, POV-Ray's start-up alone 0.7 s): on a shared
    machine a few-millisecond parse is sometimes several times slower
    because another process took the core, and the median of more runs
    rejects those. strahl's figure is the median of its runs. POV-Ray's
    readings are whole milliseconds (a 1 ms clock read twice: a 1.4 ms
    parse reads 1 or 2, an empty scene's 0.3 ms 0 or 1), so under 10 ms its
    figure is their mean, less the readings more than a tick above the
    median; from 10 ms on, their median.
  --jobs: POV-Ray's runs of a scene start --jobs at a time (a run is 0.7 s
    of wall time but about 20 ms of CPU, mostly asleep); strahl's runs
    are one at a time.
  The bench blocks while a renderer runs (it does not poll, so it never
    takes the renderer's core). Ratios are strahl / POV-Ray; the
  summary gives their geometric mean and the scenes above --over.
";

/// How many times `--parse` runs strahl for `runs` runs of POV-Ray (see
/// PARSE_HELP).
fn strahl_parse_runs(runs: usize) -> usize {
    (runs * 3).max(9)
}

struct Options {
    list: PathBuf,
    runs: usize,
    width: u32,
    height: u32,
    threads: usize,
    parse: bool,
    timeout: Duration,
    strahl: PathBuf,
    povray: PathBuf,
    samples: PathBuf,
    include: PathBuf,
    over: f64,
    cpu: bool,
    jobs: usize,
}

fn parse_options(mut args: Args) -> Result<Options> {
    let root = crate::repo_root();
    let mut o = Options {
        list: root.join("xtask/bench-scenes.txt"),
        runs: 5,
        width: 640,
        height: 480,
        threads: crate::cores(),
        parse: false,
        timeout: Duration::from_secs(600),
        strahl: root.join("target/release/strahl"),
        povray: PathBuf::from("povray"),
        samples: PathBuf::from(scenes::DEFAULT_SCENES_DIR),
        include: PathBuf::from(scenes::DEFAULT_INCLUDE_DIR),
        over: 0.5,
        cpu: false,
        jobs: 2,
    };
    while let Some(arg) = args.next_arg() {
        let Arg::Flag(flag, inline) = arg else {
            bail!("unexpected argument {arg:?}\n\n{USAGE}");
        };
        match flag.as_str() {
            "scenes" => o.list = args.value(&flag, inline)?.into(),
            "runs" => o.runs = args.parsed::<usize>(&flag, inline)?.max(1),
            "size" => (o.width, o.height) = args::parse_size(&args.value(&flag, inline)?)?,
            "threads" => o.threads = args.parsed::<usize>(&flag, inline)?.max(1),
            "parse" => {
                args::no_value(&flag, &inline)?;
                o.parse = true;
            }
            "timeout" => {
                let s: f64 = args.parsed(&flag, inline)?;
                if !(s > 0.0 && s.is_finite()) {
                    bail!("--timeout must be a positive number of seconds");
                }
                o.timeout = Duration::from_secs_f64(s);
            }
            "strahl" => o.strahl = args.value(&flag, inline)?.into(),
            "povray" => o.povray = args.value(&flag, inline)?.into(),
            "samples" => o.samples = args.value(&flag, inline)?.into(),
            "include" => o.include = args.value(&flag, inline)?.into(),
            "over" => o.over = args.parsed(&flag, inline)?,
            "jobs" => o.jobs = args.parsed::<usize>(&flag, inline)?.max(1),
            "cpu" => {
                args::no_value(&flag, &inline)?;
                o.cpu = true;
            }
            "help" => {
                print!("{USAGE}\n{PARSE_HELP}");
                std::process::exit(0);
            }
            _ => bail!("unknown option --{flag}\n\n{USAGE}"),
        }
    }
    Ok(o)
}

/// A scene to time: how the table names it, and where it is.
struct BenchScene {
    label: String,
    path: PathBuf,
}

/// Resolves list entries against the repository, then the sample scenes.
fn resolve_scenes(entries: &[String], root: &Path, samples: &Path) -> Vec<BenchScene> {
    let mut out = Vec::new();
    for entry in entries {
        if entry.contains(['*', '?', '[']) {
            let found: Vec<BenchScene> = scenes::files_matching(root, entry)
                .into_iter()
                .map(|(label, path)| BenchScene { label, path })
                .collect();
            if found.is_empty() {
                eprintln!("note: {entry} matches no file yet");
            }
            out.extend(found);
            continue;
        }
        let candidates = [root.join(entry), samples.join(entry)];
        match candidates.into_iter().find(|p| p.is_file()) {
            Some(path) => out.push(BenchScene {
                label: entry.clone(),
                path,
            }),
            None => eprintln!(
                "warning: {entry} is neither in the repository nor a sample scene; skipped"
            ),
        }
    }
    out
}

pub fn main(args: Args) -> Result<ExitCode> {
    let o = parse_options(args)?;
    let root = crate::repo_root();
    let entries = scenes::read_list(&o.list)?;
    let list = resolve_scenes(&entries, &root, &o.samples);
    if list.is_empty() {
        bail!("no scenes to time in {}", o.list.display());
    }
    let strahl = resolve_program(&o.strahl).with_context(|| {
        "no strahl binary; build it with `cargo build --release -p strahl` or pass --strahl PATH"
    })?;
    let povray = resolve_program(&o.povray).with_context(|| scenes::INSTALL_HINT)?;
    let version = runner::povray_version(&povray)?;
    let logs = Sandbox::empty()?;
    if o.parse {
        parse_bench(&o, &list, &strahl, &povray, &version, logs.path())
    } else {
        render_bench(&o, &list, &strahl, &povray, &version, logs.path())
    }
}

fn render_bench(
    o: &Options,
    list: &[BenchScene],
    strahl: &Path,
    povray: &Path,
    version: &str,
    scratch: &Path,
) -> Result<ExitCode> {
    let settings = RenderSettings {
        width: o.width,
        height: o.height,
        antialias: Some(0.3),
        threads: o.threads,
        include_dirs: vec![o.include.clone()],
        timeout: o.timeout,
    };
    println!(
        "bench: {} scenes, {} runs, {}; strahl {} vs {version}",
        list.len(),
        o.runs,
        settings.signature(),
        strahl.display()
    );
    let mut rows = Vec::new();
    for scene in list {
        let mut times = [Vec::new(), Vec::new()];
        let mut failed = [None, None];
        for run in 0..o.runs {
            for (i, (engine, program)) in [(Engine::Strahl, strahl), (Engine::Povray, povray)]
                .into_iter()
                .enumerate()
            {
                if failed[i].is_some() {
                    continue;
                }
                let image = scratch.join(format!("{}.png", engine.name()));
                let log = scratch.join(format!("{}.log", engine.name()));
                let outcome =
                    runner::render(engine, program, &scene.path, &settings, &image, &log)?;
                if outcome.status == Status::Ok {
                    times[i].push(outcome.seconds);
                } else {
                    eprintln!(
                        "{}: {} {} on run {}{}",
                        scene.label,
                        engine.name(),
                        outcome.status.as_str(),
                        run + 1,
                        outcome
                            .messages
                            .first()
                            .map_or(String::new(), |m| format!(": {m}"))
                    );
                    failed[i] = Some(outcome.status);
                }
            }
        }
        let row = Row {
            label: scene.label.clone(),
            strahl: median_or_failure(&mut times[0], failed[0]),
            povray: median_or_failure(&mut times[1], failed[1]),
        };
        println!("  {}", row.line());
        rows.push(row);
    }
    print_table(&["strahl s", "povray s"], &rows);
    Ok(ExitCode::SUCCESS)
}

fn parse_bench(
    o: &Options,
    list: &[BenchScene],
    strahl: &Path,
    povray: &Path,
    version: &str,
    scratch: &Path,
) -> Result<ExitCode> {
    let settings = RenderSettings {
        width: 1,
        height: 1,
        antialias: None,
        threads: 1,
        include_dirs: vec![o.include.clone()],
        timeout: o.timeout,
    };
    let clock = StrahlClock::new(strahl, &settings, o.runs, o.cpu, scratch)?;
    println!(
        "bench --parse: {} scenes, {} runs of POV-Ray, {} of strahl; {} vs {version} Parse Time at 1x1",
        list.len(),
        o.runs,
        strahl_parse_runs(o.runs),
        clock.describe()
    );
    let mut rows = Vec::new();
    let strahl_runs = strahl_parse_runs(o.runs);
    for scene in list {
        let mut times = [Vec::new(), Vec::new()];
        let mut failed = [None, None];
        // POV-Ray runs --runs times, then as often as strahl when its
        // readings are short enough for the clock's ticks to matter.
        let mut povray_runs = o.runs;
        let mut round = 0;
        loop {
            if failed[0].is_none() && round < strahl_runs {
                match clock.parse_seconds(&scene.path)? {
                    Ok(seconds) => times[0].push(seconds),
                    Err(status) => failed[0] = Some(status),
                }
            }
            round += 1;
            if failed[1].is_none() && times[1].len() < povray_runs {
                let batch = o.jobs.min(povray_runs - times[1].len());
                for reading in
                    povray_parse_batch(o, povray, &scene.path, &settings, scratch, batch)?
                {
                    match reading {
                        Ok(seconds) => times[1].push(seconds),
                        Err(status) => failed[1] = Some(status),
                    }
                }
                if times[1].len() >= o.runs {
                    let m = median(&mut times[1].clone());
                    if m.is_some_and(|m| m < SHORT_PARSE) {
                        povray_runs = povray_runs.max(strahl_runs);
                    }
                    if m.is_some_and(|m| m < TINY_PARSE) {
                        povray_runs = povray_runs.max(TINY_RUNS);
                    }
                }
            }
            let strahl_done = failed[0].is_some() || round >= strahl_runs;
            let povray_done = failed[1].is_some() || times[1].len() >= povray_runs;
            if strahl_done && povray_done {
                break;
            }
        }
        let row = Row {
            label: scene.label.clone(),
            strahl: median_or_failure(&mut times[0], failed[0]),
            povray: match failed[1] {
                Some(status) => Err(status),
                None => tick_estimate(&mut times[1]).ok_or(Status::RenderError),
            },
        };
        println!("  {}", row.line());
        rows.push(row);
    }
    print_table(&["strahl s", "povray s"], &rows);
    let over: Vec<&Row> = rows
        .iter()
        .filter(|r| r.ratio().is_some_and(|q| q > o.over))
        .collect();
    println!(
        "{} of {} compared scenes above ratio {}{}",
        over.len(),
        rows.iter().filter(|r| r.ratio().is_some()).count(),
        o.over,
        if over.is_empty() { "" } else { ":" }
    );
    for r in over {
        println!("  {}", r.line());
    }
    Ok(ExitCode::SUCCESS)
}

/// POV-Ray's parse readings below this many seconds are few clock ticks:
/// they get more runs and [`tick_estimate`].
const SHORT_PARSE: f64 = 0.010;

/// Below this median reading POV-Ray's parse is under a tick or two: its
/// readings are mostly 0 and 1 ms, and their mean, the estimate, is a
/// share of ones. Over 9 runs that share is uncertain by up to 0.17 ms
/// (a 0.5 ms parse reads 1 in half the runs: sqrt(0.25 / 9)); over
/// [`TINY_RUNS`], 0.08 ms.
const TINY_PARSE: f64 = 0.002;
const TINY_RUNS: usize = 36;

/// Runs POV-Ray `count` times on `scene` at once (its runs mostly sleep:
/// 0.7 s of wall time, 20 ms of CPU) and reads each one's parse time.
fn povray_parse_batch(
    o: &Options,
    povray: &Path,
    scene: &Path,
    settings: &RenderSettings,
    scratch: &Path,
    count: usize,
) -> Result<Vec<Timing>> {
    std::thread::scope(|s| {
        let jobs: Vec<_> = (0..count)
            .map(|job| {
                s.spawn(move || -> Result<Timing> {
                    let log = scratch.join(format!("povray-{job}.log"));
                    let outcome = runner::render(
                        Engine::Povray,
                        povray,
                        scene,
                        settings,
                        &scratch.join(format!("povray-{job}.png")),
                        &log,
                    )?;
                    let text = String::from_utf8_lossy(&std::fs::read(&log).unwrap_or_default())
                        .into_owned();
                    let seconds = if o.cpu {
                        povray_parse_cpu_seconds(&text)
                    } else {
                        povray_parse_seconds(&text)
                    };
                    Ok(match (outcome.status, seconds) {
                        (Status::Ok, Some(seconds)) => Ok(seconds),
                        (status, _) => Err(status),
                    })
                })
            })
            .collect();
        jobs.into_iter()
            .map(|j| j.join().expect("a POV-Ray run's thread panicked"))
            .collect()
    })
}

/// POV-Ray's parse time from its readings. They are whole milliseconds,
/// the difference of two readings of a 1 ms clock, so a parse of 1.4 ms
/// reads 1 or 2 (an empty scene's 0.3 ms reads 0 or 1) and a median of
/// them is a whole number of ticks, off by up to one. Their mean is the
/// true time; readings more than a tick above the median (another process
/// took the core) are left out of it. From [`SHORT_PARSE`] on, the median.
pub fn tick_estimate(readings: &mut [f64]) -> Option<f64> {
    let m = median(readings)?;
    if m >= SHORT_PARSE {
        return Some(m);
    }
    let kept: Vec<f64> = readings
        .iter()
        .copied()
        .filter(|&r| r <= m + 0.0015)
        .collect();
    Some(kept.iter().sum::<f64>() / kept.len() as f64)
}

/// How strahl's parse time is measured: its own report, or wall time less
/// start-up.
struct StrahlClock {
    program: PathBuf,
    settings: RenderSettings,
    /// The render summary line gives the parse time to 0.1 ms or better
    /// (to the microsecond since session 16).
    reports: bool,
    /// Median wall time of rendering an empty scene.
    startup: f64,
    /// Compare CPU time; `startup` is then CPU time too.
    cpu: bool,
}

impl StrahlClock {
    fn new(
        program: &Path,
        settings: &RenderSettings,
        runs: usize,
        cpu: bool,
        scratch: &Path,
    ) -> Result<StrahlClock> {
        let mut clock = StrahlClock {
            program: program.to_path_buf(),
            settings: settings.clone(),
            reports: false,
            startup: 0.0,
            cpu,
        };
        let empty = scratch.join("bench-empty");
        std::fs::create_dir_all(&empty)?;
        std::fs::write(empty.join("empty.pov"), "")?;
        let mut times = Vec::new();
        for _ in 0..runs.max(5) {
            let (finished, cpu_seconds, log) = clock.render(&empty.join("empty.pov"))?;
            if finished.exit == Exit::Code(0) {
                times.push(if cpu { cpu_seconds } else { finished.seconds });
                clock.reports = strahl_parse_seconds(&log).is_some_and(|(_, digits)| digits >= 4);
            }
        }
        clock.startup = median(&mut times)
            .context("strahl cannot render an empty scene; cannot time its start-up")?;
        Ok(clock)
    }

    fn describe(&self) -> String {
        if self.cpu {
            format!(
                "{} CPU time less {:.1} ms start-up, against POV-Ray's parse CPU-seconds",
                self.program.display(),
                self.startup * 1e3
            )
        } else if self.reports {
            format!("strahl's own parse time ({})", self.program.display())
        } else {
            format!(
                "{} wall time less {:.1} ms start-up",
                self.program.display(),
                self.startup * 1e3
            )
        }
    }

    /// Renders `scene` with POV-Ray's settings in a copy of its folder;
    /// returns how it ended, its CPU seconds and its output.
    fn render(&self, scene: &Path) -> Result<(Finished, f64, String)> {
        let scene_dir = scene.parent().unwrap_or(Path::new("."));
        let sandbox = Sandbox::copy_of(scene_dir)?;
        let file_name = scene.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let out = sandbox.path().join("strahl-out.png");
        let args = if self.cpu {
            // Parsing alone: a render's set-up would count in its CPU time.
            let mut args: Vec<OsString> = vec!["check".into(), file_name.into()];
            for dir in self.settings.include_dirs.iter().map(PathBuf::as_path) {
                args.extend(["-L".into(), dir.as_os_str().to_owned()]);
            }
            args.extend(["-L".into(), scene_dir.as_os_str().to_owned()]);
            args
        } else {
            self.settings
                .args(Engine::Strahl, file_name, &out, scene_dir)
        };
        let log = sandbox.path().join("strahl-bench.log");
        let (finished, cpu) = run_timed(
            &self.program,
            &args,
            sandbox.path(),
            &log,
            self.settings.timeout,
        )?;
        let text = String::from_utf8_lossy(&std::fs::read(&log).unwrap_or_default()).into_owned();
        Ok((finished, cpu, text))
    }

    /// strahl's parse time for `scene`, or how the render failed.
    fn parse_seconds(&self, scene: &Path) -> Result<Result<f64, Status>> {
        let (finished, cpu, log) = self.render(scene)?;
        Ok(match finished.exit {
            Exit::Code(0) if self.cpu => Ok((cpu - self.startup).max(1e-4)),
            Exit::Code(0) => Ok(match strahl_parse_seconds(&log) {
                Some((seconds, _)) if self.reports => seconds,
                // Two decimals are precise enough from 0.1 s on, and leave
                // out the render's set-up.
                Some((seconds, _)) if seconds >= 0.1 => seconds,
                // Below the clock's resolution a ratio means nothing.
                _ => (finished.seconds - self.startup).max(1e-4),
            }),
            Exit::Code(1) if log.contains(": error:") => Err(Status::ParseError),
            Exit::Code(_) => Err(Status::RenderError),
            Exit::Timeout => Err(Status::Timeout),
            Exit::Signal(_) => Err(Status::Crash),
        })
    }
}

/// The parse seconds of strahl's render summary line (`strahl: out.png
/// 1x1: parse 0.0123s, render ...`) and how many decimals they have.
pub fn strahl_parse_seconds(log: &str) -> Option<(f64, usize)> {
    // The summary is the last line that has it: a scene's `#debug` text
    // before it may not end its line (older strahl did not break it).
    let line = log
        .lines()
        .rev()
        .find_map(|l| Some(&l[l.find("strahl: ")?..]))?;
    let figure = line.split(": parse ").nth(1)?.split('s').next()?;
    let digits = figure.split_once('.').map_or(0, |(_, d)| d.len());
    Some((figure.parse().ok()?, digits))
}

/// `process::run`, also returning the child's CPU time (user and system).
fn run_timed(
    program: &Path,
    args: &[OsString],
    cwd: &Path,
    log: &Path,
    timeout: Duration,
) -> Result<(Finished, f64)> {
    let cpu_before = children_cpu_seconds();
    let finished = crate::process::run(program, args, cwd, log, timeout)?;
    Ok((finished, children_cpu_seconds() - cpu_before))
}

/// User and system CPU seconds of all the children waited for so far
/// (`getrusage(RUSAGE_CHILDREN)`), to the microsecond.
fn children_cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timeval {
        sec: i64,
        usec: i64,
    }
    #[repr(C)]
    struct Rusage {
        utime: Timeval,
        stime: Timeval,
        rest: [i64; 14],
    }
    extern "C" {
        fn getrusage(who: i32, usage: *mut Rusage) -> i32;
    }
    const RUSAGE_CHILDREN: i32 = -1;
    let mut r = Rusage {
        utime: Timeval { sec: 0, usec: 0 },
        stime: Timeval { sec: 0, usec: 0 },
        rest: [0; 14],
    };
    // SAFETY: `r` is a writable `struct rusage` of the C layout (Linux,
    // 64-bit), which getrusage fills and does not keep.
    if unsafe { getrusage(RUSAGE_CHILDREN, &mut r) } != 0 {
        return 0.0;
    }
    let t = |v: &Timeval| v.sec as f64 + v.usec as f64 * 1e-6;
    t(&r.utime) + t(&r.stime)
}

/// The CPU seconds of POV-Ray's parse, from the `using 1 thread(s) with
/// 0.010 CPU-seconds total` line under `Parse Time`.
pub fn povray_parse_cpu_seconds(log: &str) -> Option<f64> {
    let mut lines = log.lines();
    lines.find(|l| l.trim_start().starts_with("Parse Time:"))?;
    let next = lines.next()?;
    let before = next.split(" CPU-seconds").next()?;
    before.split_whitespace().last()?.parse().ok()
}

/// The seconds in POV-Ray's `Parse Time: 0 hours 0 minutes 0 seconds
/// (0.021 seconds)` statistics line.
pub fn povray_parse_seconds(log: &str) -> Option<f64> {
    let line = log
        .lines()
        .find(|l| l.trim_start().starts_with("Parse Time:"))?;
    let inner = line.rsplit_once('(')?.1;
    inner.split_whitespace().next()?.parse().ok()
}

/// A median, or the status that stopped the runs.
type Timing = Result<f64, Status>;

fn median_or_failure(times: &mut [f64], failed: Option<Status>) -> Timing {
    match failed {
        Some(status) => Err(status),
        None => median(times).ok_or(Status::RenderError),
    }
}

pub fn median(times: &mut [f64]) -> Option<f64> {
    if times.is_empty() {
        return None;
    }
    times.sort_by(f64::total_cmp);
    let mid = times.len() / 2;
    Some(if times.len() % 2 == 1 {
        times[mid]
    } else {
        (times[mid - 1] + times[mid]) / 2.0
    })
}

struct Row {
    label: String,
    strahl: Timing,
    povray: Timing,
}

impl Row {
    fn ratio(&self) -> Option<f64> {
        match (self.strahl, self.povray) {
            (Ok(s), Ok(p)) if p > 0.0 => Some(s / p),
            _ => None,
        }
    }

    fn line(&self) -> String {
        let t = |t: &Timing| match t {
            // Parses of a millisecond or less need the microseconds.
            Ok(s) if *s < 0.1 => format!("{s:.6}"),
            Ok(s) => format!("{s:.4}"),
            Err(status) => status.as_str().to_string(),
        };
        format!(
            "{:<44} {:>12} {:>12} {:>8}",
            self.label,
            t(&self.strahl),
            t(&self.povray),
            self.ratio().map_or("-".into(), |r| format!("{r:.3}"))
        )
    }
}

/// Geometric mean of the ratios that exist.
fn geometric_mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v.ln(), n + 1));
    (n > 0).then(|| (sum / n as f64).exp())
}

fn print_table(columns: &[&str; 2], rows: &[Row]) {
    println!();
    println!(
        "{:<44} {:>12} {:>12} {:>8}",
        "scene", columns[0], columns[1], "ratio"
    );
    for row in rows {
        println!("{}", row.line());
    }
    let compared = rows.iter().filter(|r| r.ratio().is_some()).count();
    match geometric_mean(rows.iter().filter_map(Row::ratio)) {
        Some(g) => println!(
            "geometric-mean ratio strahl/povray over {compared} of {} scenes: {g:.3}",
            rows.len()
        ),
        None => println!("no scene ran with both renderers"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&mut []), None);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
    }

    #[test]
    fn geometric_means() {
        let g = geometric_mean([2.0, 8.0].into_iter()).unwrap();
        assert!((g - 4.0).abs() < 1e-12);
        assert_eq!(geometric_mean(std::iter::empty()), None);
    }

    #[test]
    fn tick_readings_average_below_ten_ms() {
        assert_eq!(tick_estimate(&mut []), None);
        // A third of an empty scene's readings are 1 ms: 0.33 ms.
        let mut empty = [0.0, 0.001, 0.0, 0.0, 0.001, 0.0, 0.0, 0.0, 0.001];
        assert!((tick_estimate(&mut empty).unwrap() - 0.000_333).abs() < 1e-5);
        // An outlier far above the median is left out of the mean.
        let mut short = [0.001, 0.002, 0.001, 0.009, 0.001, 0.002];
        assert!((tick_estimate(&mut short).unwrap() - 0.0014).abs() < 1e-6);
        // Long parses keep the median.
        let mut long = [0.020, 0.021, 0.050];
        assert_eq!(tick_estimate(&mut long), Some(0.021));
    }

    #[test]
    fn parse_time_from_povray_stats() {
        let log =
            "Parser Time\n  Parse Time:       0 hours  0 minutes  0 seconds (0.021 seconds)\n\
                   \x20             using 1 thread(s) with 0.010 CPU-seconds total\n";
        assert_eq!(povray_parse_seconds(log), Some(0.021));
        assert_eq!(povray_parse_cpu_seconds(log), Some(0.010));
        assert_eq!(povray_parse_cpu_seconds("Parse Time: (1 seconds)\n"), None);
        assert_eq!(povray_parse_seconds("no stats"), None);
    }

    #[test]
    fn children_cpu_time_grows() {
        let before = children_cpu_seconds();
        let spin = "i=0; while [ $i -lt 20000 ]; do i=$((i+1)); done";
        std::process::Command::new("sh")
            .args(["-c", spin])
            .status()
            .unwrap();
        assert!(children_cpu_seconds() > before);
    }

    #[test]
    fn parse_time_from_strahl_summary() {
        let log = "x.pov:1:1: warning: w\nstrahl: o.png 1x1: parse 0.0123s, render 0.01s, 1 rays\n";
        assert_eq!(strahl_parse_seconds(log), Some((0.0123, 4)));
        let coarse = "strahl: o.png 1x1: parse 0.00s, render 0.01s, 1 rays, 80 rays/s\n";
        assert_eq!(strahl_parse_seconds(coarse), Some((0.0, 2)));
        assert_eq!(strahl_parse_seconds("x.pov:1:1: error: e"), None);
        let unbroken = "Generated o.htmlstrahl: o.png 1x1: parse 0.0058s, render 0.00s\n";
        assert_eq!(strahl_parse_seconds(unbroken), Some((0.0058, 4)));
    }

    #[test]
    fn list_entries_resolve_in_repo_then_samples() {
        let root = crate::testutil::temp_dir("bench-root");
        let samples = crate::testutil::temp_dir("bench-samples");
        std::fs::create_dir_all(root.join("tests/scenes")).unwrap();
        std::fs::write(root.join("tests/scenes/b.pov"), "").unwrap();
        std::fs::write(root.join("tests/scenes/a.pov"), "").unwrap();
        std::fs::write(root.join("tests/scenes/a.inc"), "").unwrap();
        std::fs::create_dir_all(samples.join("advanced")).unwrap();
        std::fs::write(samples.join("advanced/chess2.pov"), "").unwrap();
        let entries = [
            "tests/scenes/*.pov",
            "advanced/chess2.pov",
            "missing.pov",
            "none/*.pov",
        ]
        .map(String::from);
        let labels: Vec<String> = resolve_scenes(&entries, &root, &samples)
            .into_iter()
            .map(|s| s.label)
            .collect();
        assert_eq!(
            labels,
            [
                "tests/scenes/a.pov",
                "tests/scenes/b.pov",
                "advanced/chess2.pov"
            ]
        );
    }
}
