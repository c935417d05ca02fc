//! Lays out the release binary's code in the order of `link-order.txt`
//! when the linker can (lld's `--symbol-ordering-file`, the default linker
//! of x86_64 Linux since Rust 1.90; mold has it too).
//!
//! Why: a new process meets each page of code it runs for the first time
//! as a page fault, and the kernel maps a fault's neighbours only within
//! the same 64 KB. Scattered over the 4 MB of code, the parser's functions
//! cost a small scene's parse a fault for nearly every function it runs
//! (objects/blob1c.pov: 65,000 instructions, and its parse took 0.23 ms
//! against 0.1 ms for an empty scene). Listed together, the code a parse
//! runs lies in a few such windows. `cargo xtask link-order` writes the
//! list (see docs/architecture.md, "Code layout").
//!
//! The linker is asked only after a probe: a tiny program linked the same
//! way (same rustc, target, flags and linker) with an empty ordering file.
//! A linker without the option (GNU ld) builds strahl as before.
//! `STRAHL_LINK_ORDER=0` turns the layout off.

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=link-order.txt");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=STRAHL_LINK_ORDER");
    if std::env::var_os("STRAHL_LINK_ORDER").is_some_and(|v| v == "0") {
        return;
    }
    let env = |k: &str| std::env::var(k).unwrap_or_default();
    // Debug builds start no faster for it; leave their links alone.
    if env("CARGO_CFG_TARGET_OS") != "linux" || env("PROFILE") != "release" {
        return;
    }
    let list = PathBuf::from(env("CARGO_MANIFEST_DIR")).join("link-order.txt");
    if !list.is_file() {
        return;
    }
    let out = PathBuf::from(env("OUT_DIR"));
    if !linker_orders_symbols(&out) {
        println!(
            "cargo:warning=the linker has no --symbol-ordering-file; strahl's code keeps the default layout"
        );
        return;
    }
    for arg in [
        format!("-Wl,--symbol-ordering-file={}", list.display()),
        // Names that a change of the code removed are no error.
        "-Wl,--no-warn-symbol-ordering".to_string(),
    ] {
        println!("cargo:rustc-link-arg-bin=strahl={arg}");
    }
}

/// Whether a program links with the ordering options, linked as strahl is.
fn linker_orders_symbols(out: &Path) -> bool {
    let dir = out.join("link-order-probe");
    if std::fs::create_dir_all(&dir).is_err() {
        return false;
    }
    let src = dir.join("probe.rs");
    let order = dir.join("order.txt");
    if std::fs::write(&src, "fn main() {}\n").is_err()
        || std::fs::write(&order, "# empty\n").is_err()
    {
        return false;
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let mut cmd = Command::new(rustc);
    cmd.arg(&src)
        .arg("-o")
        .arg(dir.join("probe"))
        .arg("--target")
        .arg(std::env::var("TARGET").unwrap_or_default());
    // The flags cargo gives every crate (RUSTFLAGS, config), which may pick
    // the linker.
    if let Ok(flags) = std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        cmd.args(flags.split('\x1f').filter(|f| !f.is_empty()));
    }
    if let Ok(linker) = std::env::var("RUSTC_LINKER") {
        cmd.arg(format!("-Clinker={linker}"));
    }
    cmd.arg(format!(
        "-Clink-arg=-Wl,--symbol-ordering-file={}",
        order.display()
    ))
    .arg("-Clink-arg=-Wl,--no-warn-symbol-ordering");
    cmd.output().is_ok_and(|o| o.status.success())
}
