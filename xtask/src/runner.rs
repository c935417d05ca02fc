//! Rendering one scene with strahl or POV-Ray and judging how it went.

use crate::process::{self, Exit, Sandbox};
use anyhow::Result;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The most warning lines, and separately error lines, kept per render:
/// a flood of warnings must not hide the error that ended the render.
const MAX_MESSAGES: usize = 50;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    Strahl,
    Povray,
}

impl Engine {
    pub fn name(self) -> &'static str {
        match self {
            Engine::Strahl => "strahl",
            Engine::Povray => "povray",
        }
    }
}

/// How a render ended, as the report names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok,
    ParseError,
    RenderError,
    Timeout,
    Crash,
}

impl Status {
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::ParseError,
        Status::RenderError,
        Status::Timeout,
        Status::Crash,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::ParseError => "parse-error",
            Status::RenderError => "render-error",
            Status::Timeout => "timeout",
            Status::Crash => "crash",
        }
    }

    pub fn parse(text: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.as_str() == text)
    }
}

/// Options shared by both renderers.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// `None`: `-A`; `Some(t)`: `+A<t>`.
    pub antialias: Option<f64>,
    /// `+WT<n>`: POV-Ray's worker threads, and strahl's.
    pub threads: usize,
    /// Library paths (`+L`) before the scene's own folder.
    pub include_dirs: Vec<PathBuf>,
    pub timeout: Duration,
}

impl RenderSettings {
    /// The options that change POV-Ray's output, for the cache key.
    pub fn signature(&self) -> String {
        let aa = match self.antialias {
            None => "-A".to_string(),
            Some(t) => format!("+A{t}"),
        };
        format!(
            "+W{} +H{} {aa} -D +WT{}",
            self.width, self.height, self.threads
        )
    }

    /// Command-line options for rendering `input` (a name in the working
    /// folder) into `output`.
    pub fn args(
        &self,
        engine: Engine,
        input: &str,
        output: &Path,
        scene_dir: &Path,
    ) -> Vec<OsString> {
        let mut args: Vec<OsString> = vec![
            format!("+I{input}").into(),
            concat_os("+O", output.as_os_str()),
            format!("+W{}", self.width).into(),
            format!("+H{}", self.height).into(),
            match self.antialias {
                None => "-A".into(),
                Some(t) => format!("+A{t}").into(),
            },
            "-D".into(),
        ];
        for dir in self
            .include_dirs
            .iter()
            .map(PathBuf::as_path)
            .chain([scene_dir])
        {
            args.push(concat_os("+L", dir.as_os_str()));
        }
        args.push(format!("+WT{}", self.threads).into());
        if engine == Engine::Povray {
            // PNG output whatever a user's povray.ini says.
            args.push("+FN".into());
        }
        args
    }
}

fn concat_os(prefix: &str, value: &std::ffi::OsStr) -> OsString {
    let mut s = OsString::from(prefix);
    s.push(value);
    s
}

/// What one render produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub status: Status,
    pub seconds: f64,
    /// The image, when the render succeeded.
    pub image: Option<PathBuf>,
    /// Warning and error lines from the log, in order.
    pub messages: Vec<String>,
    /// Why the status is what it is, when the log does not say.
    pub note: Option<String>,
}

/// Renders `scene` with `engine` in a private copy of the scene's folder.
/// The image goes to `image_out`, the console output to `log`.
pub fn render(
    engine: Engine,
    program: &Path,
    scene: &Path,
    settings: &RenderSettings,
    image_out: &Path,
    log: &Path,
) -> Result<Outcome> {
    let scene_dir = scene.parent().unwrap_or(Path::new("."));
    let file_name = scene
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| anyhow::anyhow!("scene {} has no usable file name", scene.display()))?;
    let sandbox = Sandbox::copy_of(scene_dir)?;
    // POV-Ray may only write in its working folder (and /tmp): render there
    // and move the image out afterwards.
    let local_out = sandbox.path().join(format!("{}-out.png", engine.name()));
    let args = settings.args(engine, file_name, &local_out, scene_dir);
    let finished = process::run(program, &args, sandbox.path(), log, settings.timeout)?;
    let image_ok = std::fs::metadata(&local_out).is_ok_and(|m| m.is_file() && m.len() > 0);
    let log_text = String::from_utf8_lossy(&std::fs::read(log).unwrap_or_default()).into_owned();
    let (status, note) = match engine {
        Engine::Strahl => classify_strahl(finished.exit, &log_text, image_ok),
        Engine::Povray => classify_povray(finished.exit, &log_text, image_ok),
    };
    let image = if status == Status::Ok {
        move_file(&local_out, image_out)?;
        Some(image_out.to_path_buf())
    } else {
        None
    };
    let messages = match engine {
        Engine::Strahl => strahl_messages(&log_text),
        Engine::Povray => povray_messages(&log_text),
    };
    Ok(Outcome {
        status,
        seconds: finished.seconds,
        image,
        messages,
        note,
    })
}

fn move_file(from: &Path, to: &Path) -> Result<()> {
    if std::fs::rename(from, to).is_err() {
        // Across file systems: copy, and let the sandbox remove the original.
        std::fs::copy(from, to)?;
    }
    Ok(())
}

/// strahl exits 0 on success and 1 on an error it reports; anything else
/// (a panic exits 101) or a signal is a crash. An error with a
/// `file:line:col:` location comes from the scene text: a parse error.
pub fn classify_strahl(exit: Exit, log: &str, image_ok: bool) -> (Status, Option<String>) {
    match exit {
        Exit::Timeout => (Status::Timeout, None),
        Exit::Signal(sig) => (Status::Crash, Some(format!("killed by signal {sig}"))),
        Exit::Code(0) if image_ok => (Status::Ok, None),
        Exit::Code(0) => (
            Status::RenderError,
            Some("exited 0 without writing an image".into()),
        ),
        _ if log.contains("panicked at") => (Status::Crash, Some("panicked".into())),
        Exit::Code(1) => {
            let located = log.lines().any(|l| is_located_error(l.trim()));
            if located {
                (Status::ParseError, None)
            } else {
                (Status::RenderError, None)
            }
        }
        Exit::Code(code) => (Status::Crash, Some(format!("exit code {code}"))),
    }
}

/// `file:line:col: error: ...`
fn is_located_error(line: &str) -> bool {
    let Some((location, _)) = line.split_once(": error:") else {
        return false;
    };
    let mut parts = location.rsplitn(3, ':');
    let col = parts.next().unwrap_or("");
    let line_no = parts.next().unwrap_or("");
    let file = parts.next().unwrap_or("");
    !file.is_empty() && is_number(line_no) && is_number(col)
}

fn is_number(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

/// POV-Ray exits 0 on success and non-zero on failure; a parse failure
/// says `Parse Error` on the console.
pub fn classify_povray(exit: Exit, log: &str, image_ok: bool) -> (Status, Option<String>) {
    match exit {
        Exit::Timeout => (Status::Timeout, None),
        Exit::Signal(sig) => (Status::Crash, Some(format!("killed by signal {sig}"))),
        Exit::Code(0) if image_ok => (Status::Ok, None),
        Exit::Code(0) => (
            Status::RenderError,
            Some("exited 0 without writing an image".into()),
        ),
        Exit::Code(_) if log.contains("Parse Error") || log.contains("error in parser") => {
            (Status::ParseError, None)
        }
        Exit::Code(code) => (Status::RenderError, Some(format!("exit code {code}"))),
    }
}

/// Console lines, splitting at carriage returns too (progress counters).
fn console_lines(log: &str) -> impl Iterator<Item = &str> {
    log.split(['\n', '\r'])
        .map(str::trim)
        .filter(|l| !l.is_empty())
}

/// strahl's diagnostics: `[file:line:col: ]warning: ...` and `... error: ...`.
pub fn strahl_messages(log: &str) -> Vec<String> {
    keep_messages(
        console_lines(log),
        |l| l.starts_with("warning:") || l.contains(": warning:"),
        |l| l.starts_with("error:") || l.contains(": error:") || l.contains("panicked at"),
    )
}

/// POV-Ray's: `File 'x.pov' line 3: Parse Warning: ...`, `Parse Error`,
/// `Fatal error in parser`, `Render failed` and the like.
pub fn povray_messages(log: &str) -> Vec<String> {
    keep_messages(
        console_lines(log),
        |l| l.contains("Warning:"),
        |l| l.contains("Error:") || l.contains("Fatal error") || l.contains("Render failed"),
    )
}

/// The warning and error lines, in order, up to [`MAX_MESSAGES`] of each.
fn keep_messages<'a>(
    lines: impl Iterator<Item = &'a str>,
    is_warning: impl Fn(&str) -> bool,
    is_error: impl Fn(&str) -> bool,
) -> Vec<String> {
    let (mut warnings, mut errors) = (0, 0);
    let mut kept = Vec::new();
    for line in lines {
        let counter = if is_error(line) {
            &mut errors
        } else if is_warning(line) {
            &mut warnings
        } else {
            continue;
        };
        if *counter < MAX_MESSAGES {
            *counter += 1;
            kept.push(line.to_string());
        }
    }
    kept
}

/// The POV-Ray version line (`POV-Ray 3.7.0.10.unofficial`), from
/// `povray --version`.
pub fn povray_version(program: &Path) -> Result<String> {
    let output = std::process::Command::new(program)
        .arg("--version")
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| {
            anyhow::anyhow!(
                "cannot run {}: {e}; {}",
                program.display(),
                crate::scenes::INSTALL_HINT
            )
        })?;
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    text.lines()
        .map(str::trim)
        .find(|l| l.starts_with("POV-Ray "))
        .map(str::to_string)
        .ok_or_else(|| anyhow::anyhow!("{} --version printed no version line", program.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strahl_statuses() {
        let ok = classify_strahl(Exit::Code(0), "", true);
        assert_eq!(ok.0, Status::Ok);
        assert_eq!(
            classify_strahl(Exit::Code(0), "", false).0,
            Status::RenderError
        );
        let parse = "scene.pov:12:7: error: expected ','\n";
        assert_eq!(
            classify_strahl(Exit::Code(1), parse, false).0,
            Status::ParseError
        );
        let render = "error: out of memory building the BVH\n";
        assert_eq!(
            classify_strahl(Exit::Code(1), render, false).0,
            Status::RenderError
        );
        let panic = "thread 'main' panicked at src/x.rs:1:1:\n";
        assert_eq!(
            classify_strahl(Exit::Code(101), panic, false).0,
            Status::Crash
        );
        assert_eq!(classify_strahl(Exit::Code(2), "", false).0, Status::Crash);
        assert_eq!(
            classify_strahl(Exit::Signal(11), "", false).0,
            Status::Crash
        );
        assert_eq!(classify_strahl(Exit::Timeout, "", false).0, Status::Timeout);
    }

    #[test]
    fn located_errors() {
        assert!(is_located_error("a/b.pov:1:2: error: x"));
        assert!(is_located_error("C:/x.pov:10:20: error: x"));
        assert!(!is_located_error("error: x"));
        assert!(!is_located_error("b.pov: error: x"));
        assert!(!is_located_error("b.pov:1:x: error: x"));
    }

    #[test]
    fn povray_statuses() {
        let log = "File 'bad.pov' line 3: Parse Error: No matching } in 'sphere'\n\
                   Fatal error in parser: Cannot parse input.\nRender failed\n";
        assert_eq!(
            classify_povray(Exit::Code(1), log, false).0,
            Status::ParseError
        );
        assert_eq!(
            classify_povray(Exit::Code(1), "Render failed", false).0,
            Status::RenderError
        );
        assert_eq!(classify_povray(Exit::Code(0), "", true).0, Status::Ok);
        assert_eq!(povray_messages(log).len(), 3);
    }

    #[test]
    fn strahl_messages_are_picked_out() {
        let log =
            "Rendering 50%\rRendering 100%\nx.pov:1:1: warning: unused\nplain line\nerror: boom\n";
        assert_eq!(
            strahl_messages(log),
            vec!["x.pov:1:1: warning: unused", "error: boom"]
        );
        let flood = "a.pov:1:1: warning: w\n".repeat(80) + "a.pov:9:9: error: the end\n";
        let kept = strahl_messages(&flood);
        assert_eq!(kept.len(), MAX_MESSAGES + 1);
        assert_eq!(kept.last().unwrap(), "a.pov:9:9: error: the end");
    }

    #[test]
    fn args_have_the_documented_shape() {
        let settings = RenderSettings {
            width: 160,
            height: 120,
            antialias: None,
            threads: 1,
            include_dirs: vec!["/inc".into()],
            timeout: Duration::from_secs(1),
        };
        let args = settings.args(
            Engine::Povray,
            "a.pov",
            Path::new("/o/a.png"),
            Path::new("/s"),
        );
        let args: Vec<String> = args.into_iter().map(|a| a.into_string().unwrap()).collect();
        assert_eq!(
            args,
            [
                "+Ia.pov",
                "+O/o/a.png",
                "+W160",
                "+H120",
                "-A",
                "-D",
                "+L/inc",
                "+L/s",
                "+WT1",
                "+FN"
            ]
        );
        assert_eq!(settings.signature(), "+W160 +H120 -A -D +WT1");
    }
}
