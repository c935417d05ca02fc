//! Render settings from POV-Ray style switches (`+W640 -A +FN16`) and `.ini`
//! files (`Width=640`), applied in command-line order as POV-Ray does.

use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileType {
    Png,
    Ppm,
}

/// One settings struct for everything a render is told from outside.
#[derive(Clone, Debug)]
pub struct Settings {
    pub input: Option<PathBuf>,
    pub output: Option<PathBuf>,
    pub output_to_file: bool,
    pub width: u32,
    pub height: u32,
    pub antialias: bool,
    pub aa_threshold: f64,
    pub aa_method: u32,
    pub aa_depth: u32,
    pub jitter: bool,
    pub jitter_amount: f64,
    pub verbose: bool,
    pub threads: Option<usize>,
    pub library_paths: Vec<PathBuf>,
    pub quality: u32,
    pub file_type: FileType,
    pub bits16: bool,
    /// `File_Gamma`: the output file's transfer function.
    pub file_gamma: render::output::FileGamma,
    pub alpha: bool,
    pub declares: Vec<(String, f64)>,
    pub clock: f64,
    /// Partial render bounds as given: (start_row, end_row, start_col, end_col).
    pub rows: (Option<f64>, Option<f64>),
    pub cols: (Option<f64>, Option<f64>),
    /// Shell-out commands named in .ini files (refused unless allowed).
    pub shellouts: Vec<(String, String)>,
    /// `+C`: continue an interrupted render from its saved state.
    pub continue_render: bool,
    /// File-access policy widened from an .ini file (`Allow_Read=DIR`,
    /// `Allow_Write=DIR`, `Allow_Shellout=on`); the command line adds to it.
    pub allow_read: Vec<PathBuf>,
    pub allow_write: Vec<PathBuf>,
    pub allow_shellout: bool,
    /// `--shard K/N`.
    pub shard: Option<(u32, u32)>,
    pub animation: Animation,
}

/// POV-Ray's animation options (`+KFI +KFF +KI +KF +KC +SF +EF`).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    pub initial_frame: i64,
    pub final_frame: Option<i64>,
    pub initial_clock: f64,
    pub final_clock: f64,
    pub cyclic: bool,
    pub subset_start: Option<i64>,
    pub subset_end: Option<i64>,
    /// An initial or final frame was given: POV-Ray then renders frames
    /// (numbered output, `frame_number` set) even when there is one.
    pub frames_given: bool,
}

impl Default for Animation {
    fn default() -> Self {
        Animation {
            initial_frame: 1,
            final_frame: None,
            initial_clock: 0.0,
            final_clock: 1.0,
            cyclic: false,
            subset_start: None,
            subset_end: None,
            frames_given: false,
        }
    }
}

/// One frame of an animation: its number and clock values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub number: i64,
    pub clock: f64,
    pub clock_delta: f64,
}

impl Animation {
    /// Whether these options describe an animation: more than one frame,
    /// or an initial or final frame given (POV-Ray 3.7 renders `+KFI25
    /// +KFF25` as frame 25, output `name25.png`; measured).
    pub fn is_on(&self) -> bool {
        self.frames_given || self.final_frame.is_some_and(|f| f > self.initial_frame)
    }

    /// The frames to render, with POV-Ray's clock: `initial_clock` at the
    /// first frame rising linearly to `final_clock` at the last (cyclic
    /// animations stop one step short, so the loop closes).
    pub fn frames(&self) -> Vec<Frame> {
        let first = self.initial_frame;
        let last = self.final_frame.unwrap_or(first).max(first);
        let steps = (last - first + i64::from(self.cyclic)).max(1) as f64;
        let delta = (self.final_clock - self.initial_clock) / steps;
        let lo = self.subset_start.unwrap_or(first).max(first);
        let hi = self.subset_end.unwrap_or(last).min(last);
        (lo..=hi)
            .map(|n| Frame {
                number: n,
                clock: self.initial_clock + delta * (n - first) as f64,
                clock_delta: delta,
            })
            .collect()
    }

    /// The output name of frame `n`: the stem with the frame number padded
    /// to as many digits as the final frame has (`anim03.png` of 12).
    pub fn numbered(&self, path: &Path, n: i64) -> PathBuf {
        let digits = self.final_frame.unwrap_or(n).to_string().len();
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let ext = path
            .extension()
            .map(|e| format!(".{}", e.to_string_lossy()))
            .unwrap_or_default();
        path.with_file_name(format!("{stem}{n:0digits$}{ext}"))
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            input: None,
            output: None,
            output_to_file: true,
            width: 800,
            height: 600,
            antialias: false,
            aa_threshold: 0.3,
            aa_method: 1,
            aa_depth: 3,
            // POV-Ray 3.7 jitters anti-aliasing samples unless told -J.
            jitter: true,
            jitter_amount: 1.0,
            verbose: true,
            threads: None,
            library_paths: Vec::new(),
            quality: 9,
            file_type: FileType::Png,
            bits16: false,
            file_gamma: render::output::FileGamma::Srgb,
            alpha: false,
            declares: Vec::new(),
            clock: 0.0,
            rows: (None, None),
            cols: (None, None),
            shellouts: Vec::new(),
            continue_render: false,
            allow_read: Vec::new(),
            allow_write: Vec::new(),
            allow_shellout: false,
            shard: None,
            animation: Animation::default(),
        }
    }
}

#[derive(Debug, PartialEq)]
pub struct SettingsError(pub String);

impl std::fmt::Display for SettingsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn num<T: std::str::FromStr>(what: &str, s: &str) -> Result<T, SettingsError> {
    s.trim()
        .parse()
        .map_err(|_| SettingsError(format!("invalid value '{s}' for {what}")))
}

fn boolean(what: &str, s: &str) -> Result<bool, SettingsError> {
    match s.trim().to_ascii_lowercase().as_str() {
        "on" | "true" | "yes" | "1" => Ok(true),
        "off" | "false" | "no" | "0" => Ok(false),
        _ => Err(SettingsError(format!("invalid boolean '{s}' for {what}"))),
    }
}

impl Settings {
    /// Applies one command-line argument: a `+X`/`-X` switch, an `.ini`
    /// file, or the scene file.
    pub fn apply_arg(&mut self, arg: &str) -> Result<(), SettingsError> {
        if let Some(rest) = arg.strip_prefix('+') {
            return self.apply_switch(true, rest);
        }
        if let Some(rest) = arg.strip_prefix('-') {
            if !rest.is_empty() && !rest.starts_with('-') {
                return self.apply_switch(false, rest);
            }
            return Err(SettingsError(format!(
                "unknown option '{arg}' (see strahl --help)"
            )));
        }
        if let Some((k, v)) = arg.split_once('=') {
            return self.apply_ini_key(k, v, Path::new("."));
        }
        let path = Path::new(arg);
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ini"))
        {
            return self.apply_ini_file(path);
        }
        self.input = Some(path.to_path_buf());
        Ok(())
    }

    fn apply_switch(&mut self, on: bool, s: &str) -> Result<(), SettingsError> {
        let upper = s.to_ascii_uppercase();
        let tail = |n: usize| &s[n..];
        let bad = || {
            SettingsError(format!(
                "unknown option '{}{s}' (see strahl --help)",
                if on { '+' } else { '-' }
            ))
        };
        // Longer prefixes first.
        if upper.starts_with("AM") {
            self.aa_method = num("+AM", tail(2))?;
            if !(1..=2).contains(&self.aa_method) {
                return Err(SettingsError("sampling method must be 1 or 2".into()));
            }
        } else if upper.starts_with("AG") {
            let _: f64 = num("+AG", tail(2))?;
        } else if upper.starts_with("FN") {
            self.file_type = FileType::Png;
            self.output_to_file = on;
            let bits = tail(2);
            self.bits16 = !bits.is_empty() && num::<u32>("+FN", bits)? > 8;
        } else if upper.starts_with("FP") {
            self.file_type = FileType::Ppm;
            self.output_to_file = on;
            let bits = tail(2);
            self.bits16 = !bits.is_empty() && num::<u32>("+FP", bits)? > 8;
        } else if upper == "F" {
            self.output_to_file = on;
        } else if upper.starts_with("WT") {
            self.threads = Some(num("+WT", tail(2))?);
        } else if upper.starts_with("UA") {
            self.alpha = on;
        } else if upper.starts_with("SR") {
            self.rows.0 = Some(num("+SR", tail(2))?);
        } else if upper.starts_with("ER") {
            self.rows.1 = Some(num("+ER", tail(2))?);
        } else if upper.starts_with("SC") {
            self.cols.0 = Some(num("+SC", tail(2))?);
        } else if upper.starts_with("EC") {
            self.cols.1 = Some(num("+EC", tail(2))?);
        } else if upper.starts_with("KFI") {
            self.animation.initial_frame = num("+KFI", tail(3))?;
            self.animation.frames_given = true;
        } else if upper.starts_with("KFF") {
            self.animation.final_frame = Some(num("+KFF", tail(3))?);
            self.animation.frames_given = true;
        } else if upper.starts_with("KI") {
            self.animation.initial_clock = num("+KI", tail(2))?;
        } else if upper.starts_with("KF") {
            self.animation.final_clock = num("+KF", tail(2))?;
        } else if upper.starts_with("KC") {
            self.animation.cyclic = on;
        } else if upper.starts_with("SF") {
            self.animation.subset_start = Some(num("+SF", tail(2))?);
        } else if upper.starts_with("EF") {
            self.animation.subset_end = Some(num("+EF", tail(2))?);
        } else if upper.starts_with('K') {
            self.clock = num("+K", tail(1))?;
        } else if upper == "C" {
            self.continue_render = on;
        } else if upper.starts_with('I') {
            self.input = Some(PathBuf::from(tail(1)));
        } else if upper.starts_with('O') {
            self.output = Some(PathBuf::from(tail(1)));
        } else if upper.starts_with('W') {
            self.width = num("+W", tail(1))?;
        } else if upper.starts_with('H') {
            self.height = num("+H", tail(1))?;
        } else if upper.starts_with('A') {
            self.antialias = on;
            if s.len() > 1 {
                self.aa_threshold = num("+A", tail(1))?;
            }
        } else if upper.starts_with('R') {
            self.aa_depth = num("+R", tail(1))?;
            if !(1..=9).contains(&self.aa_depth) {
                return Err(SettingsError(
                    "anti-aliasing depth must be between 1 and 9".into(),
                ));
            }
        } else if upper.starts_with('J') {
            self.jitter = on;
            if s.len() > 1 {
                self.jitter_amount = num("+J", tail(1))?;
                if self.jitter_amount <= 0.0 {
                    self.jitter = false;
                }
            }
        } else if upper.starts_with('D') || upper.starts_with('P') || upper.starts_with('X') {
            // Display window, pause and abort-on-key: strahl has no window.
        } else if upper.starts_with('V') {
            self.verbose = on;
        } else if upper.starts_with('Q') {
            self.quality = num("+Q", tail(1))?;
        } else if upper.starts_with('L') {
            self.library_paths.push(PathBuf::from(tail(1)));
        } else if upper.starts_with("GA")
            || upper.starts_with("GD")
            || upper.starts_with("GF")
            || upper.starts_with("GR")
            || upper.starts_with("GS")
            || upper.starts_with("GW")
            || upper.starts_with("GP")
        {
            // Console stream routing: strahl prints diagnostics to stderr.
        } else {
            return Err(bad());
        }
        Ok(())
    }

    /// Reads an `.ini` file: `Key=Value` lines, `;` comments, `[Section]`
    /// headers (all sections are read), and bare switches.
    pub fn apply_ini_file(&mut self, path: &Path) -> Result<(), SettingsError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SettingsError(format!("cannot read {}: {e}", path.display())))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        for (n, line) in text.lines().enumerate() {
            let line = line.split(';').next().unwrap_or("").trim();
            if line.is_empty() || line.starts_with('[') {
                continue;
            }
            let r = if let Some((k, v)) = line.split_once('=') {
                self.apply_ini_key(k.trim(), v.trim(), dir)
            } else {
                line.split_whitespace().try_for_each(|a| self.apply_arg(a))
            };
            r.map_err(|e| SettingsError(format!("{}:{}: {}", path.display(), n + 1, e.0)))?;
        }
        Ok(())
    }

    fn apply_ini_key(&mut self, key: &str, v: &str, dir: &Path) -> Result<(), SettingsError> {
        let v = v.trim().trim_matches('"');
        match key.trim().to_ascii_lowercase().as_str() {
            "input_file_name" => self.input = Some(dir.join(v)),
            "output_file_name" => self.output = Some(PathBuf::from(v)),
            "width" => self.width = num(key, v)?,
            "height" => self.height = num(key, v)?,
            "antialias" => self.antialias = boolean(key, v)?,
            "antialias_threshold" => self.aa_threshold = num(key, v)?,
            "antialias_depth" => self.aa_depth = num(key, v)?,
            "antialias_gamma" => {}
            "sampling_method" => self.aa_method = num(key, v)?,
            "jitter" => self.jitter = boolean(key, v)?,
            "jitter_amount" => self.jitter_amount = num(key, v)?,
            "library_path" => self.library_paths.push(dir.join(v)),
            "quality" => self.quality = num(key, v)?,
            "output_alpha" => self.alpha = boolean(key, v)?,
            "output_to_file" => self.output_to_file = boolean(key, v)?,
            "output_file_type" => {
                self.file_type = match v.to_ascii_uppercase().as_str() {
                    "N" => FileType::Png,
                    "P" => FileType::Ppm,
                    other => {
                        return Err(SettingsError(format!(
                            "output file type '{other}' is not supported"
                        )))
                    }
                }
            }
            "bits_per_color" => self.bits16 = num::<u32>(key, v)? > 8,
            "verbose" => self.verbose = boolean(key, v)?,
            "work_threads" => self.threads = Some(num(key, v)?),
            "clock" => self.clock = num(key, v)?,
            "initial_frame" => {
                self.animation.initial_frame = num(key, v)?;
                self.animation.frames_given = true;
            }
            "final_frame" => {
                self.animation.final_frame = Some(num(key, v)?);
                self.animation.frames_given = true;
            }
            "initial_clock" => self.animation.initial_clock = num(key, v)?,
            "final_clock" => self.animation.final_clock = num(key, v)?,
            "cyclic_animation" => self.animation.cyclic = boolean(key, v)?,
            "subset_start_frame" => self.animation.subset_start = Some(num(key, v)?),
            "subset_end_frame" => self.animation.subset_end = Some(num(key, v)?),
            "continue_trace" => self.continue_render = boolean(key, v)?,
            "allow_read" => self.allow_read.push(dir.join(v)),
            "allow_write" => self.allow_write.push(dir.join(v)),
            "allow_shellout" => self.allow_shellout = boolean(key, v)?,
            "start_row" => self.rows.0 = Some(num(key, v)?),
            "end_row" => self.rows.1 = Some(num(key, v)?),
            "start_column" => self.cols.0 = Some(num(key, v)?),
            "end_column" => self.cols.1 = Some(num(key, v)?),
            "declare" => {
                let (name, value) = v
                    .split_once('=')
                    .ok_or_else(|| SettingsError(format!("Declare needs NAME=VALUE, got '{v}'")))?;
                self.declares
                    .push((name.trim().to_string(), num(key, value)?));
            }
            "file_gamma" => {
                self.file_gamma = if v.trim().eq_ignore_ascii_case("srgb") {
                    render::output::FileGamma::Srgb
                } else {
                    match num::<f64>(key, v)? {
                        g if g > 0.0 && g.is_finite() => render::output::FileGamma::Power(g),
                        _ => {
                            return Err(SettingsError(format!(
                                "File_Gamma must be sRGB or a positive number, got '{v}'"
                            )))
                        }
                    }
                };
            }
            "display" | "pause_when_done" | "test_abort" | "test_abort_count" | "display_gamma"
            | "create_ini" | "all_console" | "debug_console" | "fatal_console"
            | "render_console" | "statistic_console" | "warning_console" | "preview_start_size"
            | "preview_end_size" => {}
            k if k.ends_with("_command") || k.ends_with("_return") => {
                self.shellouts.push((key.to_string(), v.to_string()));
            }
            _ => return Err(SettingsError(format!("unknown .ini option '{key}'"))),
        }
        Ok(())
    }

    /// The output path POV-Ray would choose: `+O` as given (a directory gets
    /// the scene's name inside it), else the scene's name with the format's
    /// extension in the current directory.
    pub fn output_path(&self) -> Option<PathBuf> {
        let ext = match self.file_type {
            FileType::Png => "png",
            FileType::Ppm => "ppm",
        };
        let stem = self.input.as_ref()?.file_stem()?.to_owned();
        let mut name = PathBuf::from(stem);
        name.set_extension(ext);
        match &self.output {
            Some(o) if o.as_os_str().to_string_lossy().ends_with('/') || o.is_dir() => {
                Some(o.join(name))
            }
            Some(o) => Some(o.clone()),
            None => Some(name),
        }
    }

    /// The pixel window from `+SR/+ER/+SC/+EC`: values of at most 1 are
    /// fractions of the image, larger ones 1-based pixel numbers.
    pub fn window(&self) -> Result<Option<render::Window>, SettingsError> {
        if self.rows == (None, None) && self.cols == (None, None) {
            return Ok(None);
        }
        let start = |v: Option<f64>, n: u32| match v {
            None => 0,
            Some(f) if f <= 1.0 => (f * n as f64).floor() as u32,
            Some(p) => (p as u32).saturating_sub(1),
        };
        let end = |v: Option<f64>, n: u32| match v {
            None => n,
            Some(f) if f <= 1.0 => (f * n as f64).ceil() as u32,
            Some(p) => p as u32,
        };
        let (y0, y1) = (
            start(self.rows.0, self.height),
            end(self.rows.1, self.height).min(self.height),
        );
        let (x0, x1) = (
            start(self.cols.0, self.width),
            end(self.cols.1, self.width).min(self.width),
        );
        if y0 >= y1 || x0 >= x1 {
            return Err(SettingsError("the partial-render window is empty".into()));
        }
        Ok(Some(render::Window { x0, y0, x1, y1 }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Settings, SettingsError> {
        let mut s = Settings::default();
        for a in args {
            s.apply_arg(a)?;
        }
        Ok(s)
    }

    #[test]
    fn povray_switches() {
        let s = parse(&[
            "+Ia.pov",
            "+Oout.png",
            "+W640",
            "+H480",
            "+A0.1",
            "+AM2",
            "+R4",
            "+J0.5",
            "-D",
            "+WT2",
            "+FN16",
            "+UA",
            "-V",
            "+L/inc",
        ])
        .unwrap();
        assert_eq!(s.input.as_deref(), Some(Path::new("a.pov")));
        assert_eq!((s.width, s.height), (640, 480));
        assert!(s.antialias && s.aa_threshold == 0.1 && s.aa_method == 2 && s.aa_depth == 4);
        assert!(s.jitter && s.jitter_amount == 0.5);
        assert_eq!(s.threads, Some(2));
        assert!(s.bits16 && s.alpha && !s.verbose);
        assert_eq!(s.library_paths, vec![PathBuf::from("/inc")]);
    }

    #[test]
    fn file_gamma_takes_srgb_or_a_power() {
        use render::output::FileGamma;
        assert_eq!(parse(&[]).unwrap().file_gamma, FileGamma::Srgb);
        let s = parse(&["File_Gamma=1.8"]).unwrap();
        assert_eq!(s.file_gamma, FileGamma::Power(1.8));
        let s = parse(&["File_Gamma=2.2", "File_Gamma=srgb"]).unwrap();
        assert_eq!(s.file_gamma, FileGamma::Srgb);
        assert!(parse(&["File_Gamma=0"]).is_err());
        assert!(parse(&["File_Gamma=bright"]).is_err());
    }

    #[test]
    fn minus_a_keeps_threshold_for_later() {
        let s = parse(&["-A0.2"]).unwrap();
        assert!(!s.antialias);
        assert_eq!(s.aa_threshold, 0.2);
    }

    #[test]
    fn unknown_switch_is_an_error() {
        assert!(parse(&["+Zfoo"]).is_err());
        assert!(parse(&["--bogus"]).is_err());
        assert!(parse(&["+Wabc"]).is_err());
    }

    #[test]
    fn output_names() {
        let s = parse(&["+Iscenes/glass.pov"]).unwrap();
        assert_eq!(s.output_path(), Some(PathBuf::from("glass.png")));
        let s = parse(&["+Iglass.pov", "+FP"]).unwrap();
        assert_eq!(s.output_path(), Some(PathBuf::from("glass.ppm")));
    }

    #[test]
    fn animation_frames_and_names() {
        let s = parse(&["+KFI1", "+KFF12", "+KI0", "+KF1"]).unwrap();
        assert!(s.animation.is_on());
        let f = s.animation.frames();
        assert_eq!(f.len(), 12);
        assert_eq!(f[0].clock, 0.0);
        assert!((f[11].clock - 1.0).abs() < 1e-12);
        assert_eq!(
            s.animation.numbered(Path::new("out/anim.png"), 3),
            PathBuf::from("out/anim03.png")
        );
        let s = parse(&["+KFF4", "+KC", "+SF2", "+EF3"]).unwrap();
        let f = s.animation.frames();
        assert_eq!(f.iter().map(|f| f.number).collect::<Vec<_>>(), vec![2, 3]);
        assert!((f[0].clock - 0.25).abs() < 1e-12);
        let mut s = Settings::default();
        s.apply_ini_key("Final_Frame", "5", Path::new(".")).unwrap();
        assert_eq!(s.animation.final_frame, Some(5));
        // One frame given is still an animation, as in POV-Ray: frame 25
        // only, clock at its start, output numbered.
        let s = parse(&["+KFI25", "+KFF25"]).unwrap();
        assert!(s.animation.is_on());
        let f = s.animation.frames();
        assert_eq!(f.iter().map(|f| f.number).collect::<Vec<_>>(), vec![25]);
        assert_eq!(f[0].clock, 0.0);
        assert_eq!(
            s.animation.numbered(Path::new("a.png"), 25),
            PathBuf::from("a25.png")
        );
        let s = parse(&["+KFI3"]).unwrap();
        assert_eq!(s.animation.frames().len(), 1);
        assert!(s.animation.is_on());
        assert!(!parse(&["+W8"]).unwrap().animation.is_on());
    }

    #[test]
    fn partial_windows() {
        let s = parse(&["+W100", "+H50", "+SR0.5", "+ER1.0"]).unwrap();
        assert_eq!(
            s.window().unwrap(),
            Some(render::Window {
                x0: 0,
                y0: 25,
                x1: 100,
                y1: 50
            })
        );
        let s = parse(&["+W100", "+H50", "+SC11", "+EC20"]).unwrap();
        assert_eq!(
            s.window().unwrap(),
            Some(render::Window {
                x0: 10,
                y0: 0,
                x1: 20,
                y1: 50
            })
        );
    }
}
