//! `cargo xtask conformance`: render POV-Ray's sample scenes with strahl
//! and with POV-Ray, compare, report.

use crate::args::{self, Arg, Args};
use crate::cache::PovrayCache;
use crate::compare;
use crate::floor;
use crate::image;
use crate::report::{self, EngineResult, RunInfo, SceneResult};
use crate::runner::{self, Engine, Outcome, RenderSettings, Status};
use crate::scenes::{self, Scene, Selection};
use anyhow::{bail, Context, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

pub const USAGE: &str = "\
cargo xtask conformance [OPTIONS]

Renders POV-Ray's sample scenes with strahl and with POV-Ray, compares the
images (mean FLIP, PSNR) and writes OUT/summary.tsv and OUT/index.html.

  --only GLOB          only scenes whose name (e.g. advanced/chess2.pov) or,
                       for a pattern without '/', file name matches; repeatable
  --only-list FILE     only the scenes (or globs) listed in FILE, one a line
  --size WxH           image size (default 160x120)
  --out DIR            report folder (default conformance-out in the repo)
  --jobs N             scenes rendered at once (default: number of cores)
  --timeout S          per-render time limit in seconds (default 60)
  --floor FILE         fail unless every scene listed in FILE matches within
                       mean FLIP 0.10 (listed scenes are always run)
  --write-floor FILE   write the scenes that match within 0.10 to FILE
  --strahl PATH        strahl binary (default target/release/strahl)
  --povray PATH        POV-Ray binary (default: povray on PATH)
  --scenes DIR         sample scenes (default /usr/share/povray-3.7/scenes)
  --include DIR        POV-Ray include files (default /usr/share/povray-3.7/include)
  --cache DIR          POV-Ray render cache (default target/conformance-cache)
  --no-cache           render with POV-Ray even when a cached render exists
";

struct Options {
    selection: Selection,
    width: u32,
    height: u32,
    out: PathBuf,
    jobs: usize,
    timeout: Duration,
    floor: Option<PathBuf>,
    write_floor: Option<PathBuf>,
    strahl: PathBuf,
    povray: PathBuf,
    scenes_dir: PathBuf,
    include_dir: PathBuf,
    cache_dir: Option<PathBuf>,
}

fn parse_options(mut args: Args) -> Result<Options> {
    let root = crate::repo_root();
    let mut o = Options {
        selection: Selection::default(),
        width: 160,
        height: 120,
        out: root.join("conformance-out"),
        jobs: crate::cores(),
        timeout: Duration::from_secs(60),
        floor: None,
        write_floor: None,
        strahl: root.join("target/release/strahl"),
        povray: PathBuf::from("povray"),
        scenes_dir: PathBuf::from(scenes::DEFAULT_SCENES_DIR),
        include_dir: PathBuf::from(scenes::DEFAULT_INCLUDE_DIR),
        cache_dir: Some(root.join("target/conformance-cache")),
    };
    while let Some(arg) = args.next_arg() {
        let Arg::Flag(flag, inline) = arg else {
            bail!("unexpected argument {arg:?}\n\n{USAGE}");
        };
        match flag.as_str() {
            "only" => o.selection.add(args.value(&flag, inline)?),
            "only-list" => {
                let file = PathBuf::from(args.value(&flag, inline)?);
                for pattern in scenes::read_list(&file)? {
                    o.selection.add(pattern);
                }
            }
            "size" => (o.width, o.height) = args::parse_size(&args.value(&flag, inline)?)?,
            "out" => o.out = args.value(&flag, inline)?.into(),
            "jobs" => o.jobs = args.parsed::<usize>(&flag, inline)?.max(1),
            "timeout" => {
                let s: f64 = args.parsed(&flag, inline)?;
                if !(s > 0.0 && s.is_finite()) {
                    bail!("--timeout must be a positive number of seconds");
                }
                o.timeout = Duration::from_secs_f64(s);
            }
            "floor" => o.floor = Some(args.value(&flag, inline)?.into()),
            "write-floor" => o.write_floor = Some(args.value(&flag, inline)?.into()),
            "strahl" => o.strahl = args.value(&flag, inline)?.into(),
            "povray" => o.povray = args.value(&flag, inline)?.into(),
            "scenes" => o.scenes_dir = args.value(&flag, inline)?.into(),
            "include" => o.include_dir = args.value(&flag, inline)?.into(),
            "cache" => o.cache_dir = Some(args.value(&flag, inline)?.into()),
            "no-cache" => {
                args::no_value(&flag, &inline)?;
                o.cache_dir = None;
            }
            "help" => {
                print!("{USAGE}");
                std::process::exit(0);
            }
            _ => bail!("unknown option --{flag}\n\n{USAGE}"),
        }
    }
    Ok(o)
}

/// Everything a scene job needs.
struct Job<'a> {
    settings: RenderSettings,
    strahl: &'a Path,
    povray: &'a Path,
    cache: Option<&'a PovrayCache>,
    out: &'a Path,
}

pub fn main(args: Args) -> Result<ExitCode> {
    let o = parse_options(args)?;
    if !o.include_dir.is_dir() {
        bail!(
            "no POV-Ray include files at {}; {}",
            o.include_dir.display(),
            scenes::INSTALL_HINT
        );
    }
    let all = scenes::discover(&o.scenes_dir)?;
    let floor_list = match &o.floor {
        Some(path) => scenes::read_list(path)?,
        None => Vec::new(),
    };
    for name in &floor_list {
        if !all.iter().any(|s| &s.name == name) {
            bail!("the floor lists {name}, which is not a sample scene");
        }
    }
    let names: Vec<&str> = all.iter().map(|s| s.name.as_str()).collect();
    for pattern in o.selection.unmatched(&names) {
        eprintln!("warning: --only {pattern:?} matches no sample scene");
    }
    let selected: Vec<&Scene> = all
        .iter()
        .filter(|s| o.selection.matches(&s.name) || floor_list.contains(&s.name))
        .collect();
    if selected.is_empty() {
        bail!("no scenes selected");
    }
    let strahl = resolve_program(&o.strahl).with_context(|| {
        "no strahl binary; build it with `cargo build --release -p strahl` or pass --strahl PATH"
    })?;
    let povray = resolve_program(&o.povray).with_context(|| scenes::INSTALL_HINT)?;
    let version = runner::povray_version(&povray)?;
    let cache = match &o.cache_dir {
        Some(dir) => Some(PovrayCache::new(dir.clone(), version.clone())?),
        None => None,
    };
    prepare_out_dir(&o.out)?;

    let settings = RenderSettings {
        width: o.width,
        height: o.height,
        antialias: None,
        threads: 1,
        include_dirs: vec![o.include_dir.clone()],
        timeout: o.timeout,
    };
    let job = Job {
        settings: settings.clone(),
        strahl: &strahl,
        povray: &povray,
        cache: cache.as_ref(),
        out: &o.out,
    };
    eprintln!(
        "conformance: {} scenes, {}x{}, {} jobs, {} s limit; {version}; strahl {}",
        selected.len(),
        o.width,
        o.height,
        o.jobs,
        o.timeout.as_secs_f64(),
        strahl.display()
    );
    let done = AtomicUsize::new(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(o.jobs)
        .build()
        .context("starting the job pool")?;
    let results: Vec<SceneResult> = pool.install(|| {
        selected
            .par_iter()
            .map(|scene| {
                let result = run_scene(&job, scene)
                    .with_context(|| format!("while running {}", scene.name))?;
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                eprintln!("[{n}/{}] {}", selected.len(), progress_line(&result));
                Ok(result)
            })
            .collect::<Result<Vec<_>>>()
    })?;

    let info = RunInfo {
        povray_version: version,
        strahl: strahl.display().to_string(),
        width: o.width,
        height: o.height,
        options: format!(
            "{} +L{} +L<scene folder>, {} s limit",
            settings.signature(),
            o.include_dir.display(),
            o.timeout.as_secs_f64()
        ),
    };
    report::write(&o.out, &results, &info)?;
    print!("{}", report::console_totals(&results));
    println!("report: {}", o.out.join("index.html").display());
    if let Some(path) = &o.write_floor {
        let n = floor::write(path, &results)?;
        println!("wrote {n} matching scenes to {}", path.display());
    }
    if o.floor.is_some() {
        let failures = floor::check(&floor_list, &results);
        if !failures.is_empty() {
            eprintln!(
                "regression floor: {} of {} scenes fail:",
                failures.len(),
                floor_list.len()
            );
            for (scene, why) in &failures {
                eprintln!("  {scene}: {why}");
            }
            return Ok(ExitCode::FAILURE);
        }
        println!("regression floor: all {} scenes match", floor_list.len());
    }
    Ok(ExitCode::SUCCESS)
}

/// A program path as given if it has a `/`, else looked up on `PATH`.
pub fn resolve_program(program: &Path) -> Result<PathBuf> {
    if program.components().count() > 1 {
        if program.is_file() {
            return Ok(program.to_path_buf());
        }
        bail!("{} does not exist", program.display());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .map(|dir| dir.join(program))
        .find(|p| p.is_file())
        .ok_or_else(|| anyhow::anyhow!("{} is not on PATH", program.display()))
}

/// Creates the report folder; its `scenes/` subfolder from an earlier run
/// is replaced, but only in a folder this tool made.
fn prepare_out_dir(out: &Path) -> Result<()> {
    const MARKER: &str = ".strahl-conformance";
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let scenes = out.join("scenes");
    if scenes.exists() {
        if !out.join(MARKER).exists() {
            bail!(
                "{} already has a scenes/ folder not written by this tool; choose another --out",
                out.display()
            );
        }
        std::fs::remove_dir_all(&scenes)
            .with_context(|| format!("clearing {}", scenes.display()))?;
    }
    std::fs::write(out.join(MARKER), "written by cargo xtask conformance\n")?;
    Ok(())
}

fn progress_line(r: &SceneResult) -> String {
    let side = |e: &EngineResult| {
        format!(
            "{}{}",
            e.status.as_str(),
            e.seconds.map_or(String::new(), |s| format!(
                " {s:.1}s{}",
                if e.cached { " cached" } else { "" }
            ))
        )
    };
    format!(
        "{}: strahl {}, povray {}{}",
        r.scene,
        side(&r.strahl),
        side(&r.povray),
        r.flip.map_or(String::new(), |f| format!(", FLIP {f:.4}"))
    )
}

/// Where a scene's files go in the report: `scenes/<name without .pov>/`.
fn scene_folder(name: &str) -> String {
    let stem = name
        .strip_suffix(".pov")
        .or_else(|| name.strip_suffix(".POV"))
        .unwrap_or(name);
    format!("scenes/{stem}")
}

fn run_scene(job: &Job, scene: &Scene) -> Result<SceneResult> {
    let rel = scene_folder(&scene.name);
    let dir = job.out.join(&rel);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;

    let (povray, povray_cached) = povray_render(job, scene, &dir)?;
    let strahl = runner::render(
        Engine::Strahl,
        job.strahl,
        &scene.path,
        &job.settings,
        &dir.join("strahl.png"),
        &dir.join("strahl.log"),
    )?;
    Ok(assemble(
        &scene.name,
        job.out,
        &rel,
        (strahl, false),
        (povray, povray_cached),
    ))
}

fn povray_render(job: &Job, scene: &Scene, dir: &Path) -> Result<(Outcome, bool)> {
    let image = dir.join("povray.png");
    let log = dir.join("povray.log");
    let key = match job.cache {
        Some(cache) => {
            let text = std::fs::read(&scene.path)
                .with_context(|| format!("reading {}", scene.path.display()))?;
            Some(cache.key(&scene.name, &text, &job.settings.signature()))
        }
        None => None,
    };
    if let (Some(cache), Some(key)) = (job.cache, &key) {
        if let Some(entry) = cache.load(key, job.settings.timeout) {
            let mut outcome = entry.outcome;
            if let Some(cached) = &outcome.image {
                std::fs::copy(cached, &image)?;
                outcome.image = Some(image);
            }
            // A cache entry without its log is still a usable entry.
            let _ = std::fs::copy(&entry.log, &log);
            return Ok((outcome, true));
        }
    }
    let outcome = runner::render(
        Engine::Povray,
        job.povray,
        &scene.path,
        &job.settings,
        &image,
        &log,
    )?;
    if let (Some(cache), Some(key)) = (job.cache, &key) {
        cache.store(key, &outcome, &log, job.settings.timeout)?;
    }
    Ok((outcome, false))
}

/// Builds a scene's result from both renders, comparing the images when
/// both exist. `rel` is the scene's folder relative to `out`, where the
/// images (`povray.png`, `strahl.png`) and logs already are; the heat map
/// is written there as `flip.png`.
pub fn assemble(
    scene: &str,
    out: &Path,
    rel: &str,
    strahl: (Outcome, bool),
    povray: (Outcome, bool),
) -> SceneResult {
    let engine_result = |(o, cached): (Outcome, bool), who: &str| {
        let log = format!("{rel}/{who}.log");
        EngineResult {
            status: o.status,
            seconds: Some(o.seconds),
            cached,
            messages: o.messages,
            image: o.image.map(|_| format!("{rel}/{who}.png")),
            log: out.join(&log).is_file().then_some(log),
        }
    };
    let mut notes: Vec<String> = Vec::new();
    notes.extend(strahl.0.note.as_ref().map(|n| format!("strahl: {n}")));
    notes.extend(povray.0.note.as_ref().map(|n| format!("POV-Ray: {n}")));
    let mut strahl = engine_result(strahl, "strahl");
    let mut povray = engine_result(povray, "povray");

    let load = |image: &Option<String>| image.as_ref().map(|p| image::read_png(&out.join(p)));
    let reference = match load(&povray.image) {
        Some(Err(e)) => {
            notes.push(format!("POV-Ray image unreadable: {e:#}"));
            povray.image = None;
            None
        }
        other => other.and_then(Result::ok),
    };
    let test = match load(&strahl.image) {
        Some(Err(e)) => {
            notes.push(format!("strahl wrote an unreadable image: {e:#}"));
            strahl.image = None;
            strahl.status = Status::RenderError;
            None
        }
        other => other.and_then(Result::ok),
    };
    let (mut flip, mut psnr, mut heatmap) = (None, None, None);
    if let (Some(reference), Some(test)) = (&reference, &test) {
        let heat_rel = format!("{rel}/flip.png");
        match compare::compare(reference, test, &out.join(&heat_rel)) {
            Ok(c) => {
                flip = Some(c.mean_flip);
                psnr = Some(c.psnr);
                heatmap = Some(heat_rel);
            }
            Err(e) => notes.push(format!("{e:#}")),
        }
    }
    SceneResult {
        scene: scene.to_string(),
        strahl,
        povray,
        flip,
        psnr,
        heatmap,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}
