//! `cargo xtask link-order`: writes `crates/cli/link-order.txt`, the
//! functions strahl runs on a set of scenes, which `crates/cli/build.rs`
//! hands to the linker so that they lie together in the binary (see that
//! file for why).
//!
//! Each scene is rendered at 1x1 on one thread under valgrind's callgrind,
//! twice (the parse alone, then the whole run), with names left mangled,
//! as the linker knows them. The functions the parse ran come first, those
//! that the most scenes' parses ran first (see [`order`]), then the rest
//! of the run's (start-up, scene set-up, the pixel, the PNG), busiest
//! first, so that the hottest code shares pages and cache lines. Rust's symbol
//! hashes depend on the crate and the toolchain, not on where the source
//! is checked out, so the list holds across clones; a function that was
//! renamed or removed since is skipped by the linker, and rerunning this
//! task after larger changes brings the list up to date.

use crate::args::{Arg, Args};
use crate::process::{self, Exit, Sandbox};
use anyhow::{bail, Context, Result};
use std::collections::HashMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

pub const USAGE: &str = "\
cargo xtask link-order [OPTIONS]

Runs strahl under valgrind's callgrind on each scene (1x1, one thread) and
writes the mangled names of the functions it ran, the parse's first, for
crates/cli/build.rs to give the linker. Needs valgrind.

  --scenes GLOB    scenes to run, relative to the repository
                   (default tests/scenes/*.pov; an empty scene is added)
  --strahl PATH    strahl binary (default target/release/strahl)
  --out PATH       the list (default crates/cli/link-order.txt)
  --check          write nothing: fail when fewer than half the listed
                   functions are in the binary (a new toolchain changes
                   every symbol's hash, and then the list needs rewriting)
";

/// The added scene of numbers (see `main`).
const NUMBERS_SCENE: &str = "\
#declare A = 0.749979169204317290207435344827 - 0.749968488051973540207435344827;
#declare B = <1e-3, .5, 2E+2, 7., 12345678901234567890123>;
#declare C = -0.596201137068877025831455721002 * 1.5e-310;
";

struct Options {
    scenes: String,
    strahl: PathBuf,
    out: PathBuf,
    check: bool,
}

fn parse_options(mut args: Args) -> Result<Option<Options>> {
    let root = crate::repo_root();
    let mut o = Options {
        scenes: "tests/scenes/*.pov".into(),
        strahl: root.join("target/release/strahl"),
        out: root.join("crates/cli/link-order.txt"),
        check: false,
    };
    while let Some(arg) = args.next_arg() {
        match arg {
            Arg::Flag(flag, inline) => match flag.as_str() {
                "scenes" => o.scenes = args.value(&flag, inline)?,
                "strahl" => o.strahl = PathBuf::from(args.value(&flag, inline)?),
                "out" => o.out = PathBuf::from(args.value(&flag, inline)?),
                "check" => o.check = true,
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

pub fn main(args: Args) -> Result<ExitCode> {
    let Some(o) = parse_options(args)? else {
        return Ok(ExitCode::SUCCESS);
    };
    if !o.strahl.is_file() {
        bail!(
            "no strahl binary at {}; build it with cargo build --release -p strahl",
            o.strahl.display()
        );
    }
    if o.check {
        return check(&o.strahl, &o.out);
    }
    let root = crate::repo_root();
    let mut scenes: Vec<PathBuf> = crate::scenes::files_matching(&root, &o.scenes)
        .into_iter()
        .map(|(_, path)| path)
        .collect();
    if scenes.is_empty() {
        bail!("no scene matches {}", o.scenes);
    }
    let work = Sandbox::empty()?;
    let empty = work.path().join("empty.pov");
    std::fs::write(&empty, "")?;
    scenes.insert(0, empty);
    // Numbers in every form the lexer reads; mantissas of more than 19
    // digits (textures/patterns/fractals3.pov has six) take the standard
    // library's slower conversion, which no test scene reaches.
    let numbers = work.path().join("numbers.pov");
    std::fs::write(&numbers, NUMBERS_SCENE)?;
    scenes.insert(1, numbers);
    let mut parse = HashMap::new();
    let mut rest = HashMap::new();
    // How many scenes' parses ran each function.
    let mut uses: HashMap<String, usize> = HashMap::new();
    for (i, scene) in scenes.iter().enumerate() {
        // Two runs: the parse alone (collection on inside sdl::parse_file),
        // and the whole run. (Dumping at the parse's end instead does not
        // work: the parse runs on a stack of its own, and callgrind does
        // not see it return.) Both run in one copy of the scene's folder.
        let sandbox = Sandbox::copy_of(scene.parent().unwrap_or(Path::new(".")))?;
        for (parse_only, into) in [(true, &mut parse), (false, &mut rest)] {
            let profile = work.path().join(format!("cg.{i}.{parse_only}"));
            callgrind(
                &o.strahl,
                scene,
                &sandbox,
                &profile,
                parse_only,
                work.path(),
            )?;
            let text = std::fs::read_to_string(&profile)
                .with_context(|| format!("reading {}", profile.display()))?;
            for (name, cost) in self_costs(&text) {
                if parse_only && cost > 0 {
                    *uses.entry(name.clone()).or_insert(0) += 1;
                }
                *into.entry(name).or_insert(0u64) += cost;
            }
        }
        eprint!("\rlink-order: {}/{} scenes", i + 1, scenes.len());
    }
    eprintln!();
    let names = order(&parse, &uses, &rest);
    let mut text = format!(
        "# strahl's functions in the order the linker lays them out (crates/cli/build.rs).\n\
         # Written by `cargo xtask link-order` from callgrind runs of {} scenes ({}, an\n\
         # empty one and one of numbers) at 1x1; the parse's functions first. Do not edit by hand.\n",
        scenes.len(),
        o.scenes
    );
    for n in &names {
        text.push_str(n);
        text.push('\n');
    }
    std::fs::write(&o.out, text).with_context(|| format!("writing {}", o.out.display()))?;
    println!(
        "{} functions ({} of the parse) written to {}",
        names.len(),
        parse.len(),
        o.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// How many of the listed functions the binary defines; fails below half.
fn check(strahl: &Path, list: &Path) -> Result<ExitCode> {
    let text =
        std::fs::read_to_string(list).with_context(|| format!("reading {}", list.display()))?;
    let listed = listed_names(&text);
    let out = std::process::Command::new("nm")
        .arg("--defined-only")
        .arg(strahl)
        .output()
        .context("running nm (binutils)")?;
    if !out.status.success() {
        bail!("nm {} failed", strahl.display());
    }
    let defined: std::collections::HashSet<&str> = std::str::from_utf8(&out.stdout)
        .context("nm's output is not UTF-8")?
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    let found = listed.iter().filter(|n| defined.contains(*n)).count();
    println!(
        "link-order: {found} of {} listed functions are in {}",
        listed.len(),
        strahl.display()
    );
    if found * 2 < listed.len() {
        eprintln!(
            "link-order: the list is stale (a new toolchain or much changed code); rewrite it with cargo xtask link-order"
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// The names of a list, without its comment lines.
fn listed_names(text: &str) -> Vec<&str> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .collect()
}

/// Renders `scene` at 1x1 under callgrind in `sandbox` (a copy of its
/// folder), counting only inside the parse when `parse_only`.
fn callgrind(
    strahl: &Path,
    scene: &Path,
    sandbox: &Sandbox,
    profile: &Path,
    parse_only: bool,
    work: &Path,
) -> Result<()> {
    let dir = scene.parent().unwrap_or(Path::new("."));
    let name = scene.file_name().map(OsString::from).unwrap_or_default();
    let mut input = OsString::from("+I");
    input.push(&name);
    let mut output = OsString::from("+O");
    output.push(sandbox.path().join("link-order.png"));
    let mut library = OsString::from("+L");
    library.push(dir);
    let mut args: Vec<OsString> = vec![
        "--tool=callgrind".into(),
        "--demangle=no".into(),
        "--compress-strings=no".into(),
        "--compress-pos=no".into(),
    ];
    if parse_only {
        args.push("--toggle-collect=_ZN3sdl10parse_file*".into());
    }
    args.extend([
        {
            let mut a = OsString::from("--callgrind-out-file=");
            a.push(profile);
            a
        },
        strahl.as_os_str().to_owned(),
        input,
        output,
        "+W1".into(),
        "+H1".into(),
        "-A".into(),
        "+WT1".into(),
        library,
    ]);
    let log = work.join("callgrind.log");
    let done = process::run(
        Path::new("valgrind"),
        &args,
        sandbox.path(),
        &log,
        Duration::from_secs(600),
    )
    .context("running valgrind (apt-get install valgrind)")?;
    if done.exit != Exit::Code(0) {
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        bail!(
            "callgrind of {} ended with {:?}:\n{}",
            scene.display(),
            done.exit,
            text.lines().rev().take(10).collect::<Vec<_>>().join("\n")
        );
    }
    Ok(())
}

/// Self cost (instructions) by function name in a callgrind profile
/// written with `--compress-strings=no`: the cost lines under each `fn=`,
/// leaving out the inclusive cost line after each `calls=`. Recursion
/// levels (`name'2`) count as the function.
pub fn self_costs(text: &str) -> HashMap<String, u64> {
    let mut costs = HashMap::new();
    let mut current: Option<String> = None;
    let mut after_calls = false;
    for line in text.lines() {
        if let Some(name) = line.strip_prefix("fn=") {
            let name = match name.rsplit_once('\'') {
                Some((base, level)) if level.bytes().all(|b| b.is_ascii_digit()) => base,
                _ => name,
            };
            current = Some(name.to_string());
            after_calls = false;
            continue;
        }
        if line.starts_with("calls=") {
            after_calls = true;
            continue;
        }
        let first = line.bytes().next();
        if !first.is_some_and(|b| b.is_ascii_digit() || b == b'+' || b == b'-' || b == b'*') {
            continue;
        }
        if std::mem::take(&mut after_calls) {
            continue;
        }
        let Some(name) = &current else { continue };
        // `position cost`: with one event (Ir), the second field.
        if let Some(cost) = line
            .split_whitespace()
            .nth(1)
            .and_then(|c| c.parse::<u64>().ok())
        {
            *costs.entry(name.clone()).or_insert(0) += cost;
        }
    }
    costs
}

/// The ordering: Rust functions of the parse, those that more scenes'
/// parses ran first and by cost among equals, then the rest of the run's
/// by cost.
///
/// Why by scenes first: a small scene's parse runs the functions every
/// parse runs (reading the file, setting up, the lexer, expressions,
/// objects) and a few of its own. Ranked by cost summed over all the
/// scenes, the cheap ones of those common functions (the set-up, run once)
/// lay behind the busy functions of a few large scenes, at the far end of
/// the parse's 700 KB, where each cost a small scene a window of its own.
pub fn order(
    parse: &HashMap<String, u64>,
    uses: &HashMap<String, usize>,
    rest: &HashMap<String, u64>,
) -> Vec<String> {
    let ours = |n: &str| n.starts_with("_ZN") || n.starts_with("_R") || n.starts_with("rust_psm");
    let ranked = |m: &HashMap<String, u64>, uses: Option<&HashMap<String, usize>>| {
        let mut v: Vec<(&String, usize, u64)> = m
            .iter()
            .filter(|(n, c)| ours(n) && **c > 0)
            .map(|(n, c)| (n, uses.and_then(|u| u.get(n)).copied().unwrap_or(0), *c))
            .collect();
        v.sort_by(|a, b| {
            b.1.cmp(&a.1)
                .then_with(|| b.2.cmp(&a.2))
                .then_with(|| a.0.cmp(b.0))
        });
        v.into_iter().map(|(n, _, _)| n.clone()).collect::<Vec<_>>()
    };
    let mut names = ranked(parse, Some(uses));
    let seen: std::collections::HashSet<String> = names.iter().cloned().collect();
    names.extend(ranked(rest, None).into_iter().filter(|n| !seen.contains(n)));
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map<T: Copy>(pairs: &[(&str, T)]) -> HashMap<String, T> {
        pairs.iter().map(|&(n, c)| (n.to_string(), c)).collect()
    }

    #[test]
    fn self_costs_skip_inclusive_call_lines() {
        let text = "\
events: Ir
fn=_ZN1a1f17h0123456789abcdefE
10 5
11 7
cfn=_ZN1a1g17h0123456789abcdefE
calls=2 20
11 100
12 1
fn=_ZN1a1g17h0123456789abcdefE'2
20 40
fn=memcpy
1 9
";
        let c = self_costs(text);
        assert_eq!(c["_ZN1a1f17h0123456789abcdefE"], 13);
        assert_eq!(c["_ZN1a1g17h0123456789abcdefE"], 40);
        assert_eq!(c["memcpy"], 9);
    }

    #[test]
    fn listed_names_skip_comments_and_blanks() {
        assert_eq!(
            listed_names("# head\n_ZN1a\n\n  _ZN1b \n"),
            ["_ZN1a", "_ZN1b"]
        );
    }

    #[test]
    fn parse_functions_first_then_the_rest_by_cost() {
        let parse: HashMap<String, u64> = map(&[("_ZN1p", 5), ("_ZN1q", 9), ("memcpy", 50)]);
        let rest: HashMap<String, u64> = map(&[("_ZN1q", 100), ("_ZN1r", 1), ("_ZN1s", 0)]);
        let uses: HashMap<String, usize> = map(&[("_ZN1p", 2), ("_ZN1q", 2)]);
        assert_eq!(order(&parse, &uses, &rest), ["_ZN1q", "_ZN1p", "_ZN1r"]);
    }

    #[test]
    fn functions_more_parses_ran_come_first() {
        // `_ZN1once` is cheap but every parse runs it; `_ZN1big` is the
        // busiest, in one scene only.
        let parse: HashMap<String, u64> =
            map(&[("_ZN1big", 900), ("_ZN1once", 3), ("_ZN1mid", 40)]);
        let uses: HashMap<String, usize> = map(&[("_ZN1big", 1), ("_ZN1once", 5), ("_ZN1mid", 5)]);
        assert_eq!(
            order(&parse, &uses, &HashMap::new()),
            ["_ZN1mid", "_ZN1once", "_ZN1big"]
        );
    }
}
