//! Running a renderer as a child process: a time limit, a log file and a
//! private working folder.

use anyhow::{Context, Result};
use std::ffi::OsString;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How a child process ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    Code(i32),
    /// Killed by a signal it did not ask for (a crash).
    Signal(i32),
    /// Ran past its time limit and was killed.
    Timeout,
}

#[derive(Clone, Copy, Debug)]
pub struct Finished {
    pub exit: Exit,
    /// Wall-clock seconds from spawn to exit (or to the kill).
    pub seconds: f64,
}

/// Runs `program args` in `cwd`, stdout and stderr both into `log`, killed
/// after `timeout`.
pub fn run(
    program: &Path,
    args: &[OsString],
    cwd: &Path,
    log: &Path,
    timeout: Duration,
) -> Result<Finished> {
    run_with_env(program, args, &[], cwd, log, timeout)
}

/// [`run`] with `env` added to the child's environment.
pub fn run_with_env(
    program: &Path,
    args: &[OsString],
    env: &[(&str, &std::ffi::OsStr)],
    cwd: &Path,
    log: &Path,
    timeout: Duration,
) -> Result<Finished> {
    let out = File::create(log).with_context(|| format!("creating log {}", log.display()))?;
    let err = out.try_clone()?;
    let start = Instant::now();
    let mut child = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .spawn()
        .with_context(|| format!("starting {}", program.display()))?;
    wait_or_kill(&mut child, start, timeout)
}

/// Waits for `child` (spawned at `start`), killing it once `timeout` has
/// passed since then.
///
/// The wait blocks: this process does not wake while the child runs. It
/// used to poll, every 100 us for the parse benchmark's runs of strahl,
/// and on a two-core machine those wake-ups took strahl's core often
/// enough to add a quarter to a sub-millisecond parse (marble.pov: 568 us
/// median blocking against 723 us polling, 15 runs each after a POV-Ray
/// run), while POV-Ray's parse, 0.7 s after its start, met the 5 ms polls
/// of the backed-off loop. A watchdog thread sleeps until the deadline
/// and kills the child if it is still running; the child is reaped only
/// after the watchdog has finished, so it never signals a reused pid.
#[cfg(target_os = "linux")]
fn wait_or_kill(
    child: &mut std::process::Child,
    start: Instant,
    timeout: Duration,
) -> Result<Finished> {
    let pid = i32::try_from(child.id()).context("child pid out of range")?;
    let (done, exited) = std::sync::mpsc::channel::<()>();
    // A limit too large for the clock is no limit.
    let deadline = start.checked_add(timeout);
    let (seconds, killed) = std::thread::scope(|s| -> Result<(f64, bool)> {
        let watchdog = s.spawn(move || {
            let waited = match deadline {
                Some(d) => exited.recv_timeout(d.saturating_duration_since(Instant::now())),
                None => exited
                    .recv()
                    .map_err(|_| std::sync::mpsc::RecvTimeoutError::Disconnected),
            };
            match waited {
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    // SAFETY: kill has no memory effects; `pid` is our
                    // child, not yet reaped (at most a zombie), so it
                    // names no other process.
                    unsafe { sys::kill(pid, sys::SIGKILL) };
                    true
                }
                _ => false,
            }
        });
        let waited = wait_exited(pid);
        let seconds = start.elapsed().as_secs_f64();
        drop(done);
        let killed = watchdog.join().expect("the watchdog thread panicked");
        waited?;
        Ok((seconds, killed))
    })?;
    let status = child.wait()?;
    Ok(Finished {
        exit: if killed {
            Exit::Timeout
        } else {
            exit_of(status)
        },
        seconds,
    })
}

/// Blocks until child `pid` has ended, leaving it unreaped (`WNOWAIT`).
#[cfg(target_os = "linux")]
fn wait_exited(pid: i32) -> Result<()> {
    let mut info = [0u64; 16];
    loop {
        // SAFETY: `info` is a writable siginfo_t (128 bytes) that waitid
        // fills and does not keep.
        let r = unsafe {
            sys::waitid(
                sys::P_PID,
                pid as u32,
                info.as_mut_ptr().cast(),
                sys::WEXITED | sys::WNOWAIT,
            )
        };
        if r == 0 {
            return Ok(());
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e).context("waiting for a child process");
        }
    }
}

#[cfg(target_os = "linux")]
mod sys {
    pub const P_PID: u32 = 1;
    pub const WEXITED: i32 = 4;
    pub const WNOWAIT: i32 = 0x0100_0000;
    pub const SIGKILL: i32 = 9;
    extern "C" {
        pub fn waitid(idtype: u32, id: u32, info: *mut u8, options: i32) -> i32;
        pub fn kill(pid: i32, sig: i32) -> i32;
    }
}

/// Elsewhere: polls, with naps that double up to 5 ms.
#[cfg(not(target_os = "linux"))]
fn wait_or_kill(
    child: &mut std::process::Child,
    start: Instant,
    timeout: Duration,
) -> Result<Finished> {
    let mut nap = Duration::from_micros(500);
    loop {
        if let Some(status) = child.try_wait()? {
            let seconds = start.elapsed().as_secs_f64();
            return Ok(Finished {
                exit: exit_of(status),
                seconds,
            });
        }
        if start.elapsed() >= timeout {
            // The child may have exited in between; either way it is gone.
            let _ = child.kill();
            let _ = child.wait();
            return Ok(Finished {
                exit: Exit::Timeout,
                seconds: start.elapsed().as_secs_f64(),
            });
        }
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(5));
    }
}

fn exit_of(status: std::process::ExitStatus) -> Exit {
    if let Some(code) = status.code() {
        return Exit::Code(code);
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return Exit::Signal(signal);
        }
    }
    Exit::Signal(0)
}

/// A private copy of a scene's folder to run a renderer in, removed on
/// drop.
///
/// Why not the scene's folder itself: some sample scenes write files
/// (`#fopen ... write`: `fileio.pov`, `tiling.pov`, the `stacker*.pov`
/// family) that would land in the installed examples and race between
/// parallel jobs, and POV-Ray's default I/O restrictions only let it write
/// to the working folder and `/tmp`. The folder's files are copied (they
/// are small); its subfolders are linked.
pub struct Sandbox {
    dir: PathBuf,
}

impl Sandbox {
    pub fn copy_of(scene_dir: &Path) -> Result<Sandbox> {
        let sandbox = Sandbox::empty()?;
        let entries = std::fs::read_dir(scene_dir)
            .with_context(|| format!("listing {}", scene_dir.display()))?;
        for entry in entries.filter_map(|e| e.ok()) {
            let from = entry.path();
            let to = sandbox.dir.join(entry.file_name());
            let Ok(meta) = std::fs::metadata(&from) else {
                continue;
            };
            if meta.is_file() {
                std::fs::copy(&from, &to)
                    .with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
            } else if meta.is_dir() {
                link_dir(&from, &to)?;
            }
        }
        Ok(sandbox)
    }

    pub fn empty() -> Result<Sandbox> {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let base = std::env::temp_dir();
        loop {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir = base.join(format!("strahl-xtask-{}-{n}", std::process::id()));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(Sandbox { dir }),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(e).with_context(|| format!("creating {}", dir.display()));
                }
            }
        }
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        // Removes links, not what they point to.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[cfg(unix)]
fn link_dir(from: &Path, to: &Path) -> Result<()> {
    std::os::unix::fs::symlink(from, to)
        .with_context(|| format!("linking {} to {}", to.display(), from.display()))
}

#[cfg(not(unix))]
fn link_dir(_from: &Path, _to: &Path) -> Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn exit_codes_signals_and_timeouts() {
        let dir = crate::testutil::temp_dir("process");
        let log = dir.join("log.txt");
        let sh = Path::new("/bin/sh");
        let run_sh = |script: &str, limit: Duration| {
            run(sh, &["-c".into(), script.into()], &dir, &log, limit).unwrap()
        };
        let done = run_sh("echo out; echo err >&2; exit 3", Duration::from_secs(10));
        assert_eq!(done.exit, Exit::Code(3));
        let text = std::fs::read_to_string(&log).unwrap();
        assert!(text.contains("out") && text.contains("err"));
        assert_eq!(
            run_sh("kill -SEGV $$", Duration::from_secs(10)).exit,
            Exit::Signal(11)
        );
        let slow = run_sh("sleep 5", Duration::from_millis(200));
        assert_eq!(slow.exit, Exit::Timeout);
        assert!(slow.seconds < 4.0);
        assert!(run(
            &dir.join("no-such-program"),
            &[],
            &dir,
            &log,
            Duration::from_secs(1)
        )
        .is_err());
    }

    #[cfg(unix)]
    #[test]
    fn sandbox_copies_files_links_folders_and_cleans_up() {
        let scene_dir = crate::testutil::temp_dir("sandbox-src");
        std::fs::write(scene_dir.join("a.pov"), "x").unwrap();
        std::fs::create_dir(scene_dir.join("sub")).unwrap();
        std::fs::write(scene_dir.join("sub/inc.inc"), "y").unwrap();
        let kept;
        {
            let sandbox = Sandbox::copy_of(&scene_dir).unwrap();
            kept = sandbox.path().to_path_buf();
            assert_eq!(std::fs::read_to_string(kept.join("a.pov")).unwrap(), "x");
            assert_eq!(
                std::fs::read_to_string(kept.join("sub/inc.inc")).unwrap(),
                "y"
            );
            std::fs::write(kept.join("a.pov"), "changed").unwrap();
        }
        assert!(!kept.exists());
        assert_eq!(
            std::fs::read_to_string(scene_dir.join("a.pov")).unwrap(),
            "x"
        );
        assert!(scene_dir.join("sub/inc.inc").exists());
    }
}
