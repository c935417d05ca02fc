//! The conformance report: `summary.tsv` for tools and diffs, `index.html`
//! for people.
//!
//! Both are written from plain [`SceneResult`]s, so the report can be
//! produced (and tested) without running either renderer. File paths in a
//! result are relative to the report folder and `/`-separated; the HTML
//! links them relatively, so the folder can be moved or archived whole.

use crate::runner::Status;
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// FLIP thresholds the totals count matches against.
pub const MATCH_THRESHOLDS: [f64; 3] = [0.05, 0.10, 0.20];

/// One renderer's side of a scene.
#[derive(Clone, Debug)]
pub struct EngineResult {
    pub status: Status,
    pub seconds: Option<f64>,
    /// Taken from the cache rather than rendered in this run.
    pub cached: bool,
    /// Warning and error lines, in order.
    pub messages: Vec<String>,
    pub image: Option<String>,
    pub log: Option<String>,
}

impl EngineResult {
    /// The line that best says what happened: for a failed render its
    /// first error, otherwise its first warning.
    pub fn headline(&self) -> Option<&str> {
        let is_error =
            |m: &&String| m.contains("error:") || m.contains("Error") || m.contains("panicked at");
        let first_error = match self.status {
            Status::Ok => None,
            _ => self.messages.iter().find(is_error),
        };
        first_error.or(self.messages.first()).map(String::as_str)
    }
}

#[derive(Clone, Debug)]
pub struct SceneResult {
    /// Path relative to the scenes folder, `/`-separated.
    pub scene: String,
    pub strahl: EngineResult,
    pub povray: EngineResult,
    pub flip: Option<f64>,
    pub psnr: Option<f64>,
    pub heatmap: Option<String>,
    /// Anything else worth knowing (size mismatch, unreadable image, ...).
    pub note: Option<String>,
}

impl SceneResult {
    pub fn matches_within(&self, threshold: f64) -> bool {
        self.flip.is_some_and(|f| f <= threshold)
    }

    pub fn folder(&self) -> &str {
        crate::scenes::top_folder(&self.scene)
    }
}

/// Counts for a set of scenes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Totals {
    pub scenes: usize,
    pub povray_ok: usize,
    /// strahl got past parsing: it rendered, or failed while rendering.
    pub parsed: usize,
    pub rendered: usize,
    /// Matched within each of [`MATCH_THRESHOLDS`].
    pub matched: [usize; 3],
}

impl Totals {
    fn add(&mut self, r: &SceneResult) {
        self.scenes += 1;
        self.povray_ok += usize::from(r.povray.status == Status::Ok);
        self.parsed += usize::from(matches!(r.strahl.status, Status::Ok | Status::RenderError));
        self.rendered += usize::from(r.strahl.status == Status::Ok);
        for (count, t) in self.matched.iter_mut().zip(MATCH_THRESHOLDS) {
            *count += usize::from(r.matches_within(t));
        }
    }
}

/// Totals over all scenes, then per top-level folder (sorted).
pub fn totals(results: &[SceneResult]) -> (Totals, Vec<(String, Totals)>) {
    let mut all = Totals::default();
    let mut folders: BTreeMap<String, Totals> = BTreeMap::new();
    for r in results {
        all.add(r);
        folders.entry(r.folder().to_string()).or_default().add(r);
    }
    (all, folders.into_iter().collect())
}

/// What the report says about how it was made.
#[derive(Clone, Debug, Default)]
pub struct RunInfo {
    pub povray_version: String,
    pub strahl: String,
    pub width: u32,
    pub height: u32,
    /// The options both renderers got, for the record.
    pub options: String,
}

pub const TSV_HEADER: &str =
    "scene\tstrahl\tpovray\tflip\tpsnr\tstrahl_s\tpovray_s\tstrahl_message\tnote";

/// `summary.tsv`: one row per scene, sorted by scene name; `-` where a
/// value does not apply.
pub fn tsv(results: &[SceneResult]) -> String {
    let mut rows: Vec<&SceneResult> = results.iter().collect();
    rows.sort_by(|a, b| a.scene.cmp(&b.scene));
    let mut out = String::from(TSV_HEADER);
    out.push('\n');
    for r in rows {
        let fields = [
            tsv_field(&r.scene),
            r.strahl.status.as_str().to_string(),
            r.povray.status.as_str().to_string(),
            r.flip.map_or("-".into(), |f| format!("{f:.6}")),
            r.psnr.map_or("-".into(), format_psnr),
            r.strahl.seconds.map_or("-".into(), |s| format!("{s:.3}")),
            r.povray.seconds.map_or("-".into(), |s| format!("{s:.3}")),
            r.strahl.headline().map_or("-".into(), tsv_field),
            r.note.as_deref().map_or("-".into(), tsv_field),
        ];
        out.push_str(&fields.join("\t"));
        out.push('\n');
    }
    out
}

fn tsv_field(text: &str) -> String {
    let cleaned: String = text
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if cleaned.trim().is_empty() {
        "-".into()
    } else {
        cleaned
    }
}

fn format_psnr(p: f64) -> String {
    if p.is_infinite() {
        "inf".into()
    } else {
        format!("{p:.2}")
    }
}

/// Worst first: scenes strahl could not render (or that could not be
/// compared) while POV-Ray could, then compared scenes by descending FLIP,
/// then scenes POV-Ray itself failed on.
pub fn report_order(results: &[SceneResult]) -> Vec<&SceneResult> {
    let rank = |r: &SceneResult| -> (u8, f64) {
        match (r.povray.status, r.flip) {
            (Status::Ok, Some(f)) => (1, -f),
            (Status::Ok, None) => (0, 0.0),
            _ => (2, 0.0),
        }
    };
    let mut rows: Vec<&SceneResult> = results.iter().collect();
    rows.sort_by(|a, b| {
        let (ra, rb) = (rank(a), rank(b));
        ra.0.cmp(&rb.0)
            .then(ra.1.total_cmp(&rb.1))
            .then_with(|| a.scene.cmp(&b.scene))
    });
    rows
}

/// `index.html`.
pub fn html(results: &[SceneResult], info: &RunInfo) -> String {
    let mut h = String::new();
    let (all, folders) = totals(results);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>strahl conformance</title>\n<style>{STYLE}</style>\n</head>\n\
         <body data-images=\"pending\">\n<h1>strahl conformance against POV-Ray</h1>\n\
         <p class=\"meta\">{} · {}x{} · options <code>{}</code> · strahl <code>{}</code></p>\n",
        esc(&info.povray_version),
        info.width,
        info.height,
        esc(&info.options),
        esc(&info.strahl),
    );
    h.push_str(
        "<h2>Totals</h2>\n<table class=\"totals\">\n<tr><th>folder</th><th>scenes</th>\
        <th>POV-Ray ok</th><th>strahl parsed</th><th>strahl rendered</th>",
    );
    for t in MATCH_THRESHOLDS {
        let _ = write!(h, "<th>FLIP ≤ {t:.2}</th>");
    }
    h.push_str("</tr>\n");
    totals_row(&mut h, "all", &all, true);
    for (folder, t) in &folders {
        totals_row(&mut h, folder, t, false);
    }
    h.push_str(
        "</table>\n<p class=\"meta\">Matches count scenes both renderers rendered \
        whose mean FLIP (POV-Ray as reference) is at most the threshold.</p>\n",
    );

    let _ = writeln!(h, "<h2>Scenes, worst first ({})</h2>", results.len());
    let scale = if info.width <= 320 { 2 } else { 1 };
    let (img_w, img_h) = (info.width * scale, info.height * scale);
    for r in report_order(results) {
        scene_card(&mut h, r, img_w, img_h);
    }
    h.push_str(CHECK_SCRIPT);
    h.push_str("</body>\n</html>\n");
    h
}

fn totals_row(h: &mut String, name: &str, t: &Totals, all: bool) {
    let _ = write!(
        h,
        "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
        if all { " class=\"all\"" } else { "" },
        esc(name),
        t.scenes,
        t.povray_ok,
        t.parsed,
        t.rendered
    );
    for m in t.matched {
        let _ = write!(h, "<td>{m}</td>");
    }
    h.push_str("</tr>\n");
}

fn scene_card(h: &mut String, r: &SceneResult, img_w: u32, img_h: u32) {
    let verdict = match r.flip {
        Some(f) if f <= MATCH_THRESHOLDS[0] => "good",
        Some(f) if f <= MATCH_THRESHOLDS[2] => "fair",
        Some(_) => "bad",
        None if r.povray.status != Status::Ok => "na",
        None => "bad",
    };
    let flip = r
        .flip
        .map_or("FLIP –".to_string(), |f| format!("FLIP {f:.4}"));
    let _ = write!(
        h,
        "<section class=\"scene {verdict}\" id=\"{id}\">\n<h3><a href=\"#{id}\">{name}</a> \
         <span class=\"flip\">{flip}</span></h3>\n<p class=\"facts\">strahl <b class=\"st {sc}\">{s}</b> {st} · \
         POV-Ray <b class=\"st {pc}\">{p}</b> {pt} · PSNR {psnr}</p>\n",
        id = esc(&r.scene),
        name = esc(&r.scene),
        sc = r.strahl.status.as_str(),
        s = r.strahl.status.as_str(),
        st = seconds(&r.strahl),
        pc = r.povray.status.as_str(),
        p = r.povray.status.as_str(),
        pt = seconds(&r.povray),
        psnr = r.psnr.map_or("–".into(), |p| format_psnr(p) + " dB"),
    );
    if let Some(note) = &r.note {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(note));
    }
    h.push_str("<div class=\"images\">\n");
    for (caption, file) in [
        ("POV-Ray", &r.povray.image),
        ("strahl", &r.strahl.image),
        ("FLIP error", &r.heatmap),
    ] {
        match file {
            Some(path) => {
                let _ = writeln!(
                    h,
                    "<figure><img src=\"{}\" width=\"{img_w}\" height=\"{img_h}\" alt=\"{caption}\">\
                     <figcaption>{caption}</figcaption></figure>",
                    esc(&url_path(path))
                );
            }
            None => {
                let _ = writeln!(
                    h,
                    "<figure><div class=\"missing\" style=\"width:{img_w}px;height:{img_h}px\">no image</div>\
                     <figcaption>{caption}</figcaption></figure>"
                );
            }
        }
    }
    h.push_str("</div>\n");
    if r.strahl.status != Status::Ok {
        if let Some(line) = r.strahl.headline() {
            let _ = writeln!(h, "<pre class=\"headline\">{}</pre>", esc(line));
        }
    }
    messages(h, "strahl", &r.strahl, r.strahl.messages.len() <= 8);
    messages(h, "POV-Ray", &r.povray, false);
    h.push_str("</section>\n");
}

fn seconds(e: &EngineResult) -> String {
    let cached = if e.cached { ", cached" } else { "" };
    e.seconds
        .map_or(String::new(), |s| format!("({s:.2} s{cached})"))
}

fn messages(h: &mut String, who: &str, e: &EngineResult, open: bool) {
    let log = e.log.as_ref().map_or(String::new(), |l| {
        format!(" · <a href=\"{}\">full log</a>", esc(&url_path(l)))
    });
    if e.messages.is_empty() {
        let _ = writeln!(h, "<p class=\"msgs\">{who}: no warnings{log}</p>");
        return;
    }
    let _ = write!(
        h,
        "<details{}><summary>{who}: {} warning/error line{}{log}</summary><pre>",
        if open { " open" } else { "" },
        e.messages.len(),
        if e.messages.len() == 1 { "" } else { "s" }
    );
    for m in &e.messages {
        let _ = writeln!(h, "{}", esc(m));
    }
    h.push_str("</pre></details>\n");
}

/// Escapes text for HTML content and attribute values.
pub fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Percent-encodes a relative `/`-separated path for use in a URL.
pub fn url_path(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

const STYLE: &str = "
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; }
code { font-size: 90%; }
.meta { color: #666; }
table.totals { border-collapse: collapse; }
table.totals td, table.totals th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
table.totals td:first-child { text-align: left; }
table.totals tr.all { font-weight: bold; background: #f3f3f3; }
section.scene { border-left: 6px solid #999; padding: 0.2em 0 0.4em 0.8em; margin: 1.2em 0; }
section.good { border-color: #2a2; } section.fair { border-color: #d90; }
section.bad { border-color: #c22; } section.na { border-color: #bbb; }
h3 { margin: 0.2em 0; font-size: 1.05em; } h3 a { color: inherit; }
.flip { font-weight: normal; color: #555; margin-left: 1em; }
.facts, .msgs, .note { margin: 0.2em 0; }
.note { color: #a40; }
.st.ok { color: #2a2; } .st.parse-error, .st.render-error, .st.timeout, .st.crash { color: #c22; }
.images { display: flex; gap: 8px; flex-wrap: wrap; }
figure { margin: 0; }
figure img { image-rendering: pixelated; display: block; background: #eee; }
figcaption { font-size: 12px; color: #666; }
.missing { display: flex; align-items: center; justify-content: center; background: #eee; color: #888; }
pre.headline { background: #fdecec; }
pre { background: #f6f6f6; padding: 4px 6px; margin: 0.2em 0; white-space: pre-wrap; font-size: 12px; }
";

/// Marks `<body data-images>` with `ok` once every image has loaded, or
/// `broken N` when N did not: a headless browser can read that back.
const CHECK_SCRIPT: &str = "<script>
window.addEventListener('load', function () {
  var broken = 0;
  for (var i = 0; i < document.images.length; i++) {
    var img = document.images[i];
    if (!(img.complete && img.naturalWidth > 0)) broken++;
  }
  document.body.setAttribute('data-images', broken === 0 ? 'ok' : 'broken ' + broken);
});
</script>
";

/// Writes `summary.tsv` and `index.html` into `out_dir`.
pub fn write(out_dir: &Path, results: &[SceneResult], info: &RunInfo) -> Result<()> {
    let tsv_path = out_dir.join("summary.tsv");
    std::fs::write(&tsv_path, tsv(results))
        .with_context(|| format!("writing {}", tsv_path.display()))?;
    let html_path = out_dir.join("index.html");
    std::fs::write(&html_path, html(results, info))
        .with_context(|| format!("writing {}", html_path.display()))?;
    Ok(())
}

/// Totals as a plain-text table for the console.
pub fn console_totals(results: &[SceneResult]) -> String {
    let (all, folders) = totals(results);
    let mut out = format!(
        "{:<20} {:>6} {:>7} {:>7} {:>8} {:>6} {:>6} {:>6}\n",
        "folder", "scenes", "pov-ok", "parsed", "rendered", "≤0.05", "≤0.10", "≤0.20"
    );
    let mut row = |name: &str, t: &Totals| {
        let _ = writeln!(
            out,
            "{:<20} {:>6} {:>7} {:>7} {:>8} {:>6} {:>6} {:>6}",
            name,
            t.scenes,
            t.povray_ok,
            t.parsed,
            t.rendered,
            t.matched[0],
            t.matched[1],
            t.matched[2]
        );
    };
    for (folder, t) in &folders {
        row(folder, t);
    }
    row("all", &all);
    out
}

#[cfg(test)]
mod tests;
