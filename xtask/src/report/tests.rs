//! The report built from synthetic renders, and checked in a headless
//! browser where one is installed.

use super::*;
use crate::conformance::assemble;
use crate::floor;
use crate::image::{write_png_rgb8, RgbImage};
use crate::runner::Outcome;
use std::path::{Path, PathBuf};
use std::time::Duration;

const CHROMIUM: &str = "/usr/bin/chromium";

fn png(path: &Path, w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) {
    let img = RgbImage::from_fn(w, h, f);
    write_png_rgb8(path, w, h, &crate::image::to_rgb8(&img)).unwrap();
}

fn outcome(status: Status, image: Option<PathBuf>, messages: &[&str], seconds: f64) -> Outcome {
    Outcome {
        status,
        seconds,
        image,
        messages: messages.iter().map(|m| m.to_string()).collect(),
        note: None,
    }
}

/// What a scene's two renders left behind, as the runner would.
struct Fake {
    scene: &'static str,
    povray: Option<fn(usize, usize) -> [f32; 3]>,
    strahl: Option<fn(usize, usize) -> [f32; 3]>,
    strahl_status: Status,
    strahl_size: (usize, usize),
    messages: &'static [&'static str],
}

fn gradient(x: usize, y: usize) -> [f32; 3] {
    [x as f32 / 16.0, y as f32 / 12.0, 0.5]
}

fn brighter(x: usize, y: usize) -> [f32; 3] {
    gradient(x, y).map(|c| (c + 0.004).min(1.0))
}

fn inverted(x: usize, y: usize) -> [f32; 3] {
    gradient(x, y).map(|c| 1.0 - c)
}

/// Two small synthetic result sets (POV-Ray's renders and strahl's) for
/// six scenes in three folders, assembled into results under `out`.
fn synthetic(out: &Path) -> Vec<SceneResult> {
    let fakes = [
        Fake {
            scene: "advanced/same.pov",
            povray: Some(gradient),
            strahl: Some(gradient),
            strahl_status: Status::Ok,
            strahl_size: (16, 12),
            messages: &[],
        },
        Fake {
            scene: "advanced/close.pov",
            povray: Some(gradient),
            strahl: Some(brighter),
            strahl_status: Status::Ok,
            strahl_size: (16, 12),
            messages: &["close.pov:4:2: warning: 'photons' is not supported; ignored"],
        },
        Fake {
            scene: "objects/wrong.pov",
            povray: Some(gradient),
            strahl: Some(inverted),
            strahl_status: Status::Ok,
            strahl_size: (16, 12),
            messages: &[],
        },
        Fake {
            scene: "objects/broken.pov",
            povray: Some(gradient),
            strahl: None,
            strahl_status: Status::ParseError,
            strahl_size: (16, 12),
            messages: &[
                "broken.pov:1:1: warning: no #version",
                "broken.pov:3:1: error: expected '}' <here> & \"there\"",
            ],
        },
        Fake {
            scene: "objects/size.pov",
            povray: Some(gradient),
            strahl: Some(gradient),
            strahl_status: Status::Ok,
            strahl_size: (8, 6),
            messages: &[],
        },
        Fake {
            scene: "textures/slow one.pov",
            povray: None,
            strahl: Some(gradient),
            strahl_status: Status::Ok,
            strahl_size: (16, 12),
            messages: &[],
        },
    ];
    fakes
        .iter()
        .map(|f| {
            let rel = format!("scenes/{}", f.scene.trim_end_matches(".pov"));
            let dir = out.join(&rel);
            std::fs::create_dir_all(&dir).unwrap();
            let povray_image = f.povray.map(|p| {
                png(&dir.join("povray.png"), 16, 12, p);
                dir.join("povray.png")
            });
            let strahl_image = f.strahl.map(|s| {
                png(&dir.join("strahl.png"), f.strahl_size.0, f.strahl_size.1, s);
                dir.join("strahl.png")
            });
            std::fs::write(dir.join("strahl.log"), f.messages.join("\n")).unwrap();
            std::fs::write(dir.join("povray.log"), "POV-Ray finished\n").unwrap();
            let povray_status = if povray_image.is_some() {
                Status::Ok
            } else {
                Status::Timeout
            };
            assemble(
                f.scene,
                out,
                &rel,
                (
                    outcome(f.strahl_status, strahl_image, f.messages, 0.25),
                    false,
                ),
                (outcome(povray_status, povray_image, &[], 1.5), true),
            )
        })
        .collect()
}

fn info() -> RunInfo {
    RunInfo {
        povray_version: "POV-Ray 3.7.0.10".into(),
        strahl: "target/release/strahl".into(),
        width: 16,
        height: 12,
        options: "+W16 +H12 -A -D +WT1".into(),
    }
}

fn by_name<'a>(results: &'a [SceneResult], name: &str) -> &'a SceneResult {
    results.iter().find(|r| r.scene == name).unwrap()
}

#[test]
fn results_are_compared_and_counted() {
    let out = crate::testutil::temp_dir("report-results");
    let results = synthetic(&out);
    assert_eq!(by_name(&results, "advanced/same.pov").flip, Some(0.0));
    let close = by_name(&results, "advanced/close.pov").flip.unwrap();
    let wrong = by_name(&results, "objects/wrong.pov").flip.unwrap();
    assert!(close > 0.0 && close < 0.10, "{close}");
    assert!(wrong > 0.20, "{wrong}");
    let size = by_name(&results, "objects/size.pov");
    assert_eq!(size.flip, None);
    assert!(size.note.as_deref().unwrap().contains("size mismatch"));
    assert!(by_name(&results, "objects/broken.pov").heatmap.is_none());

    let (all, folders) = totals(&results);
    assert_eq!(
        all,
        Totals {
            scenes: 6,
            povray_ok: 5,
            parsed: 5,
            rendered: 5,
            matched: [2, 2, 2],
        }
    );
    let names: Vec<&str> = folders.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["advanced", "objects", "textures"]);
    assert_eq!(folders[1].1.scenes, 3);
    assert_eq!(folders[1].1.matched, [0, 0, 0]);
}

#[test]
fn summary_tsv_has_one_row_per_scene() {
    let out = crate::testutil::temp_dir("report-tsv");
    let results = synthetic(&out);
    let text = tsv(&results);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], TSV_HEADER);
    assert_eq!(lines.len(), 7);
    for line in &lines {
        assert_eq!(line.split('\t').count(), 9, "{line}");
    }
    let first: Vec<&str> = lines[1].split('\t').collect();
    assert_eq!(first[0], "advanced/close.pov");
    assert_eq!(first[1], "ok");
    let parse_error = lines
        .iter()
        .find(|l| l.starts_with("objects/broken.pov"))
        .unwrap();
    let fields: Vec<&str> = parse_error.split('\t').collect();
    assert_eq!(&fields[1..4], ["parse-error", "ok", "-"]);
    assert_eq!(fields[5], "0.250");
    assert!(fields[7].starts_with("broken.pov:3:1: error:"));
    let same = lines
        .iter()
        .find(|l| l.starts_with("advanced/same.pov"))
        .unwrap();
    assert!(same.contains("\t0.000000\tinf\t"));
}

#[test]
fn html_is_ordered_worst_first_and_links_relatively() {
    let out = crate::testutil::temp_dir("report-html");
    let results = synthetic(&out);
    let page = html(&results, &info());
    let pos = |name: &str| {
        page.find(&format!("id=\"{}\"", esc(name)))
            .unwrap_or_else(|| panic!("{name} missing"))
    };
    // Failures first, then by descending FLIP, POV-Ray's own failures last.
    assert!(pos("objects/broken.pov") < pos("objects/wrong.pov"));
    assert!(pos("objects/size.pov") < pos("objects/wrong.pov"));
    assert!(pos("objects/wrong.pov") < pos("advanced/close.pov"));
    assert!(pos("advanced/close.pov") < pos("advanced/same.pov"));
    assert!(pos("advanced/same.pov") < pos("textures/slow one.pov"));
    assert!(page.contains("expected &#39;}&#39; &lt;here&gt; &amp; &quot;there&quot;"));
    assert!(page.contains("scenes/textures/slow%20one/strahl.png"));
    // Every linked file exists, relative to the report.
    let mut links = 0;
    for part in page
        .split("src=\"")
        .skip(1)
        .chain(page.split("href=\"").skip(1))
    {
        let link = &part[..part.find('"').unwrap()];
        if link.starts_with('#') {
            continue;
        }
        assert!(!link.starts_with('/') && !link.contains("://"), "{link}");
        let path = link.replace("%20", " ");
        assert!(out.join(&path).is_file(), "{link}");
        links += 1;
    }
    assert!(links >= 20, "{links}");
}

#[test]
fn floor_checks_and_writes() {
    let out = crate::testutil::temp_dir("report-floor");
    let results = synthetic(&out);
    let list = [
        "advanced/same.pov",
        "advanced/close.pov",
        "objects/wrong.pov",
        "objects/broken.pov",
        "x.pov",
    ]
    .map(String::from);
    let failures = floor::check(&list, &results);
    let failed: Vec<&str> = failures.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(failed, ["objects/wrong.pov", "objects/broken.pov", "x.pov"]);
    assert!(failures[0].1.contains("mean FLIP"));
    assert!(failures[1].1.contains("parse-error"));
    assert_eq!(failures[2].1, "not run");
    let path = out.join("floor/floor.txt");
    assert_eq!(floor::write(&path, &results).unwrap(), 2);
    let written = crate::scenes::read_list(&path).unwrap();
    assert_eq!(written, ["advanced/close.pov", "advanced/same.pov"]);
    assert!(floor::check(&written, &results).is_empty());
}

/// What the page's own check wrote into `<body data-images>`, read from
/// the DOM headless Chromium dumps after loading it.
fn browser_verdict(index: &Path, scratch: &Path) -> String {
    let profile = scratch.join("profile");
    std::fs::create_dir_all(&profile).unwrap();
    let mut user_data = std::ffi::OsString::from("--user-data-dir=");
    user_data.push(&profile);
    let mut url = std::ffi::OsString::from("file://");
    url.push(index.canonicalize().unwrap());
    let args: Vec<std::ffi::OsString> = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--virtual-time-budget=5000",
        "--dump-dom",
    ]
    .into_iter()
    .map(Into::into)
    .chain([user_data, url])
    .collect();
    let log = scratch.join("dom.html");
    let done = crate::process::run(
        Path::new(CHROMIUM),
        &args,
        scratch,
        &log,
        Duration::from_secs(120),
    )
    .unwrap();
    let dom = std::fs::read_to_string(&log).unwrap_or_default();
    assert_eq!(
        done.exit,
        crate::process::Exit::Code(0),
        "chromium failed:\n{dom}"
    );
    let start = dom
        .find("data-images=\"")
        .unwrap_or_else(|| panic!("no data-images in the DOM:\n{dom}"))
        + "data-images=\"".len();
    dom[start..start + dom[start..].find('"').unwrap()].to_string()
}

#[test]
fn report_loads_in_a_headless_browser() {
    if !Path::new(CHROMIUM).exists() {
        eprintln!(
            "note: {CHROMIUM} not found; skipping the browser check (apt-get install chromium)"
        );
        return;
    }
    let out = crate::testutil::temp_dir("report-browser");
    let results = synthetic(&out);
    write(&out, &results, &info()).unwrap();
    let scratch = crate::testutil::temp_dir("report-browser-profile");
    assert_eq!(browser_verdict(&out.join("index.html"), &scratch), "ok");
    // The check itself must notice a missing image.
    std::fs::remove_file(out.join("scenes/objects/wrong/flip.png")).unwrap();
    assert_eq!(
        browser_verdict(&out.join("index.html"), &scratch),
        "broken 1"
    );
}
