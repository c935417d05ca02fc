//! `cargo xtask pgo`: the release binary built with profile-guided
//! optimization, `target/pgo/strahl`.
//!
//! Three steps, each in a target folder of its own under `target/pgo` so
//! that the plain release build in `target/release` is left alone:
//!
//! 1. strahl built with `-Cprofile-generate` (instrumented: every branch
//!    and call counted);
//! 2. that binary renders the training scenes (the bundled
//!    `tests/scenes/*.pov`, small) and `llvm-profdata` merges the counts;
//! 3. strahl built again with `-Cprofile-use`, which lets LLVM inline and
//!    lay out code by what ran: the hot paths of the lexer and parser
//!    straight and together, the error paths out of the way.
//!
//! The gain is small and mostly in short parses, whose time is first-time
//! costs (code fetched and mapped, branches not yet predicted): over the
//! 40 sample scenes with the highest parse ratios, strahl's parse times
//! fell by 5% (geometric mean; `cargo xtask bench --parse`, one run each);
//! a fractals3 parse ran 1,170 distinct lines of code instead of 1,310;
//! render times did not change measurably. The profile is made afresh by
//! every run, from the code as it is, so nothing in the repository goes
//! stale; the toolchain's own `llvm-profdata` (rustup's `llvm-tools`
//! component) reads what its compiler wrote.
//!
//! Then every training scene is rendered again with the final binary and
//! must give the exit status and the image bytes that the instrumented one
//! gave: both are the same program, built two ways.

use crate::args::{self, Arg, Args};
use crate::process::{self, Exit, Sandbox};
use crate::runner::{Engine, RenderSettings};
use anyhow::{bail, Context, Result};
use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Duration;

pub const USAGE: &str = "\
cargo xtask pgo [OPTIONS]

Builds strahl with profile-guided optimization into target/pgo/strahl: an
instrumented build, a training run of it over the scenes, then a build that
uses the merged profile; then checks that the final binary renders every
training scene exactly as the instrumented one did. Needs llvm-profdata from
the toolchain (rustup component add llvm-tools) or given by LLVM_PROFDATA.

  --scenes GLOB   training scenes, relative to the repository
                  (default tests/scenes/*.pov)
  --size WxH      training image size (default 64x48)
  --out PATH      where the final binary is copied (default target/pgo/strahl)
";

struct Options {
    scenes: String,
    /// The training renders: no anti-aliasing, every core.
    settings: RenderSettings,
    out: PathBuf,
}

fn parse_options(mut args: Args) -> Result<Option<Options>> {
    let root = crate::repo_root();
    let mut o = Options {
        scenes: "tests/scenes/*.pov".into(),
        settings: RenderSettings {
            width: 64,
            height: 48,
            antialias: None,
            threads: crate::cores(),
            include_dirs: Vec::new(),
            timeout: Duration::from_secs(300),
        },
        out: root.join("target/pgo/strahl"),
    };
    while let Some(arg) = args.next_arg() {
        match arg {
            Arg::Flag(flag, inline) => match flag.as_str() {
                "scenes" => o.scenes = args.value(&flag, inline)?,
                "size" => {
                    (o.settings.width, o.settings.height) =
                        args::parse_size(&args.value(&flag, inline)?)?;
                }
                "out" => o.out = PathBuf::from(args.value(&flag, inline)?),
                "help" => {
                    print!("{USAGE}");
                    return Ok(None);
                }
                _ => bail!("unknown option --{flag}\n\n{USAGE}"),
            },
            Arg::Positional(p) => bail!("unexpected argument {p:?}\n\n{USAGE}"),
        }
    }
    Ok(Some(o))
}

/// How one training scene ended: its exit and the image it wrote, if any.
#[derive(PartialEq)]
struct Outcome {
    exit: Exit,
    image: Option<Vec<u8>>,
}

pub fn main(args: Args) -> Result<ExitCode> {
    let Some(o) = parse_options(args)? else {
        return Ok(ExitCode::SUCCESS);
    };
    let root = crate::repo_root();
    let scenes: Vec<PathBuf> = crate::scenes::files_matching(&root, &o.scenes)
        .into_iter()
        .map(|(_, path)| path)
        .collect();
    if scenes.is_empty() {
        bail!("no scene matches {}", o.scenes);
    }
    let rustc = tool_from_env("RUSTC", "rustc");
    let host = host_triple(&rustc)?;
    let profdata = find_profdata(&rustc, &host)?;
    let pgo = root.join("target/pgo");
    let raw = pgo.join("profiles");
    match std::fs::remove_dir_all(&raw) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(e).with_context(|| format!("removing {}", raw.display())),
    }
    std::fs::create_dir_all(&raw).with_context(|| format!("creating {}", raw.display()))?;

    eprintln!("pgo: 1/3 instrumented build");
    let mut generate = OsString::from("-Cprofile-generate=");
    generate.push(&raw);
    let scratch = pgo.join("build-profiles");
    let instrumented = build(&root, &pgo.join("generate"), &generate, &scratch)?;

    eprintln!("pgo: 2/3 training on {} scenes", scenes.len());
    let mut profile_file = raw.clone().into_os_string();
    profile_file.push("/strahl-%m.profraw");
    let env = [("LLVM_PROFILE_FILE", profile_file.as_os_str())];
    let mut trained = Vec::new();
    for scene in &scenes {
        trained.push(render(&instrumented, scene, &o, &env)?);
    }
    let merged = pgo.join("strahl.profdata");
    let status = Command::new(&profdata)
        .arg("merge")
        .arg("-o")
        .arg(&merged)
        .arg(&raw)
        .status()
        .with_context(|| format!("running {}", profdata.display()))?;
    if !status.success() {
        bail!("{} merge failed ({status})", profdata.display());
    }

    eprintln!("pgo: 3/3 optimized build");
    let mut use_profile = OsString::from("-Cprofile-use=");
    use_profile.push(&merged);
    let optimized = build(&root, &pgo.join("use"), &use_profile, &scratch)?;

    let mut differ = Vec::new();
    for (scene, before) in scenes.iter().zip(&trained) {
        if render(&optimized, scene, &o, &[])? != *before {
            differ.push(scene.display().to_string());
        }
    }
    if !differ.is_empty() {
        bail!(
            "the optimized build renders {} of {} training scenes differently from the instrumented one:\n  {}",
            differ.len(),
            scenes.len(),
            differ.join("\n  ")
        );
    }
    if let Some(dir) = o.out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    // Copied, not linked: a later build in target/pgo/use leaves it as is.
    let _ = std::fs::remove_file(&o.out);
    std::fs::copy(&optimized, &o.out)
        .with_context(|| format!("copying {} to {}", optimized.display(), o.out.display()))?;
    println!(
        "pgo: {} (trained on {} scenes, each rendered the same by both builds)",
        o.out.display(),
        scenes.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// `name`'s program from the environment variable `var` (as cargo sets
/// `CARGO` and `RUSTC` for what it runs), else `name` on the PATH.
fn tool_from_env(var: &str, name: &str) -> PathBuf {
    std::env::var_os(var)
        .filter(|v| !v.is_empty())
        .map_or_else(|| PathBuf::from(name), PathBuf::from)
}

fn host_triple(rustc: &Path) -> Result<String> {
    let out = Command::new(rustc)
        .arg("-vV")
        .output()
        .with_context(|| format!("running {} -vV", rustc.display()))?;
    host_of(&String::from_utf8_lossy(&out.stdout))
        .with_context(|| format!("no host line in {} -vV", rustc.display()))
}

/// The `host:` line of `rustc -vV`.
fn host_of(version: &str) -> Option<String> {
    version
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .map(|h| h.trim().to_string())
}

/// `LLVM_PROFDATA`, else the toolchain's own (`llvm-tools`), which reads
/// the profiles of the LLVM inside this rustc; an older system
/// `llvm-profdata` may not.
fn find_profdata(rustc: &Path, host: &str) -> Result<PathBuf> {
    if let Some(p) = std::env::var_os("LLVM_PROFDATA").filter(|v| !v.is_empty()) {
        return Ok(PathBuf::from(p));
    }
    let out = Command::new(rustc)
        .args(["--print", "sysroot"])
        .output()
        .with_context(|| format!("running {} --print sysroot", rustc.display()))?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let tool = toolchain_profdata(&sysroot, host);
    if !tool.is_file() {
        bail!(
            "no {}: install the toolchain's LLVM tools with `rustup component add llvm-tools`, or set LLVM_PROFDATA",
            tool.display()
        );
    }
    Ok(tool)
}

fn toolchain_profdata(sysroot: &Path, host: &str) -> PathBuf {
    let exe = if cfg!(windows) {
        "llvm-profdata.exe"
    } else {
        "llvm-profdata"
    };
    sysroot.join("lib/rustlib").join(host).join("bin").join(exe)
}

/// Builds strahl in release mode into `target_dir` with `flag` added to
/// the compiler's flags, and returns the binary.
///
/// For the host, as the plain release build is, not `--target HOST`: that
/// changes every symbol's hash, and the linker's layout list
/// (crates/cli/link-order.txt, by mangled name) would match nothing. So
/// the flag reaches the build scripts and proc macros too; what those
/// instrumented programs count while the build runs them goes to
/// `scratch`, not into the training profile.
fn build(root: &Path, target_dir: &Path, flag: &OsStr, scratch: &Path) -> Result<PathBuf> {
    let cargo = tool_from_env("CARGO", "cargo");
    let mut rustflags = std::env::var_os("RUSTFLAGS").unwrap_or_default();
    if !rustflags.is_empty() {
        rustflags.push(" ");
    }
    rustflags.push(flag);
    let status = Command::new(&cargo)
        .current_dir(root)
        .args(["build", "--release", "--package", "strahl"])
        .env("CARGO_TARGET_DIR", target_dir)
        .env("LLVM_PROFILE_FILE", scratch.join("build-%m.profraw"))
        .env("RUSTFLAGS", &rustflags)
        // A flag list given the other way would take precedence over it.
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .status()
        .with_context(|| format!("running {}", cargo.display()))?;
    if !status.success() {
        bail!("cargo build ({}) failed: {status}", flag.to_string_lossy());
    }
    let bin = target_dir
        .join("release")
        .join(format!("strahl{}", std::env::consts::EXE_SUFFIX));
    if !bin.is_file() {
        bail!("the build left no {}", bin.display());
    }
    Ok(bin)
}

/// Renders `scene` in a copy of its folder, as the conformance runs do
/// (scenes may write files), and reads back the image.
fn render(strahl: &Path, scene: &Path, o: &Options, env: &[(&str, &OsStr)]) -> Result<Outcome> {
    let dir = scene.parent().unwrap_or(Path::new("."));
    let sandbox = Sandbox::copy_of(dir)?;
    let image = sandbox.path().join("pgo-training.png");
    let name = scene.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let args = o.settings.args(Engine::Strahl, name, &image, dir);
    let log = sandbox.path().join("pgo-training.log");
    let done = process::run_with_env(strahl, &args, env, sandbox.path(), &log, o.settings.timeout)?;
    if matches!(done.exit, Exit::Signal(_) | Exit::Timeout) {
        bail!(
            "{} on {}: {:?}",
            strahl.display(),
            scene.display(),
            done.exit
        );
    }
    Ok(Outcome {
        exit: done.exit,
        image: std::fs::read(&image).ok(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_from_rustc_version() {
        let v = "rustc 1.95.0 (59807616e 2026-04-14)\nbinary: rustc\nhost: x86_64-unknown-linux-gnu\nrelease: 1.95.0\n";
        assert_eq!(host_of(v).as_deref(), Some("x86_64-unknown-linux-gnu"));
        assert_eq!(host_of("rustc 1.95.0\n"), None);
    }

    #[test]
    fn profdata_in_the_toolchain() {
        let p = toolchain_profdata(Path::new("/r/tc"), "x86_64-unknown-linux-gnu");
        assert!(p.starts_with("/r/tc/lib/rustlib/x86_64-unknown-linux-gnu/bin"));
        assert!(p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("llvm-profdata"));
    }

    #[test]
    fn options() {
        let o = parse_options(Args::new(
            ["--size", "32x24", "--scenes", "examples/*.pov"].map(String::from),
        ))
        .unwrap()
        .unwrap();
        assert_eq!((o.settings.width, o.settings.height), (32, 24));
        assert_eq!(o.scenes, "examples/*.pov");
        assert!(parse_options(Args::new(["--bogus".to_string()])).is_err());
    }
}
