//! strahl's development tasks, run as `cargo xtask <task>`:
//!
//! - `conformance`: render POV-Ray's sample scenes with strahl and POV-Ray
//!   and report how close strahl comes (see `docs/conformance.md`);
//! - `bench`: time strahl against POV-Ray on a fixed list of scenes;
//! - `link-order`: list the functions strahl runs, for the linker's layout;
//! - `pgo`: build strahl with profile-guided optimization.

mod args;
mod bench;
mod cache;
mod compare;
mod conformance;
mod flip;
mod floor;
mod image;
mod link_order;
mod pgo;
mod process;
mod report;
mod runner;
mod scenes;
#[cfg(test)]
mod testutil;

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
usage: cargo xtask <task> [OPTIONS]

tasks:
  conformance   compare strahl with POV-Ray on POV-Ray's sample scenes
  bench         time strahl against POV-Ray
  link-order    list the functions strahl runs, for the linker (needs valgrind)
  pgo           build target/pgo/strahl with profile-guided optimization

`cargo xtask <task> --help` lists a task's options.
";

fn main() -> ExitCode {
    let mut argv = std::env::args().skip(1);
    let task = argv.next();
    let rest = args::Args::new(argv);
    let result = match task.as_deref() {
        Some("conformance") => conformance::main(rest),
        Some("bench") => bench::main(rest),
        Some("link-order") => link_order::main(rest),
        Some("pgo") => pgo::main(rest),
        Some("help" | "--help" | "-h") => {
            print!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => {
            eprint!("unknown task {other:?}\n\n{USAGE}");
            return ExitCode::from(2);
        }
        None => {
            eprint!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (xtask's parent folder).
pub fn repo_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(PathBuf::from).unwrap_or(manifest)
}

/// Cores to use by default.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
