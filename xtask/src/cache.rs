//! POV-Ray renders, cached across conformance runs.
//!
//! An entry is keyed by the scene's name and text, the POV-Ray version and
//! the render options, and holds the image (when there was one), the
//! console log and a small `key=value` record of status and time. A
//! timeout is kept too, and retried only when the time limit has grown.

use crate::runner::{Outcome, Status};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Bumped when what an entry means changes.
const FORMAT: &str = "strahl-conformance-cache-v1";

pub struct PovrayCache {
    dir: PathBuf,
    version: String,
}

/// A cached POV-Ray render.
#[derive(Debug)]
pub struct Entry {
    pub outcome: Outcome,
    pub log: PathBuf,
}

impl PovrayCache {
    pub fn new(dir: PathBuf, povray_version: String) -> Result<Self> {
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(PovrayCache {
            dir,
            version: povray_version,
        })
    }

    pub fn key(&self, scene_name: &str, scene_text: &[u8], signature: &str) -> String {
        let mut h = Fnv1a::default();
        for part in [
            FORMAT.as_bytes(),
            self.version.as_bytes(),
            signature.as_bytes(),
            scene_name.as_bytes(),
            scene_text,
        ] {
            h.write(&(part.len() as u64).to_le_bytes());
            h.write(part);
        }
        format!("{:016x}", h.finish())
    }

    fn path(&self, key: &str, ext: &str) -> PathBuf {
        self.dir.join(format!("{key}.{ext}"))
    }

    /// The entry for `key`, unless missing, damaged, or a timeout under a
    /// shorter limit than `timeout`.
    pub fn load(&self, key: &str, timeout: Duration) -> Option<Entry> {
        let record = std::fs::read_to_string(self.path(key, "meta")).ok()?;
        let field = |name: &str| {
            record
                .lines()
                .find_map(|l| l.strip_prefix(name)?.strip_prefix('='))
                .map(str::to_string)
        };
        let status = Status::parse(&field("status")?)?;
        let seconds: f64 = field("seconds")?.parse().ok()?;
        let limit: f64 = field("timeout")?.parse().ok()?;
        if status == Status::Timeout && timeout.as_secs_f64() > limit {
            return None;
        }
        let image = if status == Status::Ok {
            let path = self.path(key, "png");
            if !path.is_file() {
                return None;
            }
            Some(path)
        } else {
            None
        };
        let log = self.path(key, "log");
        let messages = std::fs::read(&log)
            .map(|bytes| crate::runner::povray_messages(&String::from_utf8_lossy(&bytes)))
            .unwrap_or_default();
        Some(Entry {
            outcome: Outcome {
                status,
                seconds,
                image,
                messages,
                note: field("note").filter(|n| !n.is_empty()),
            },
            log,
        })
    }

    /// Records a fresh render; the image and log are copied in.
    pub fn store(&self, key: &str, outcome: &Outcome, log: &Path, timeout: Duration) -> Result<()> {
        if let Some(image) = &outcome.image {
            copy_atomically(image, &self.path(key, "png"))?;
        }
        copy_atomically(log, &self.path(key, "log"))?;
        let note = outcome.note.as_deref().unwrap_or("").replace('\n', " ");
        let record = format!(
            "status={}\nseconds={}\ntimeout={}\nversion={}\nnote={note}\n",
            outcome.status.as_str(),
            outcome.seconds,
            timeout.as_secs_f64(),
            self.version
        );
        // The record goes last: an entry without one is no entry.
        let meta = self.path(key, "meta");
        let tmp = meta.with_extension("meta.tmp");
        std::fs::write(&tmp, record)?;
        std::fs::rename(&tmp, &meta)?;
        Ok(())
    }
}

fn copy_atomically(from: &Path, to: &Path) -> Result<()> {
    let tmp = to.with_extension("tmp");
    std::fs::copy(from, &tmp)
        .with_context(|| format!("copying {} into the cache", from.display()))?;
    std::fs::rename(&tmp, to)?;
    Ok(())
}

/// 64-bit FNV-1a: plenty for a cache of a few hundred entries.
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(status: Status, image: Option<PathBuf>) -> Outcome {
        Outcome {
            status,
            seconds: 1.5,
            image,
            messages: vec![],
            note: Some("a note".into()),
        }
    }

    #[test]
    fn keys_depend_on_everything() {
        let dir = crate::testutil::temp_dir("cache-key");
        let a = PovrayCache::new(dir.clone(), "POV-Ray 3.7".into()).unwrap();
        let b = PovrayCache::new(dir, "POV-Ray 3.8".into()).unwrap();
        let k = a.key("x.pov", b"sphere{}", "+W1");
        assert_eq!(k, a.key("x.pov", b"sphere{}", "+W1"));
        assert_ne!(k, b.key("x.pov", b"sphere{}", "+W1"));
        assert_ne!(k, a.key("y.pov", b"sphere{}", "+W1"));
        assert_ne!(k, a.key("x.pov", b"sphere{ }", "+W1"));
        assert_ne!(k, a.key("x.pov", b"sphere{}", "+W2"));
    }

    #[test]
    fn store_and_load() {
        let dir = crate::testutil::temp_dir("cache");
        let cache = PovrayCache::new(dir.join("cache"), "v".into()).unwrap();
        let image = dir.join("i.png");
        let log = dir.join("l.txt");
        std::fs::write(&image, b"png").unwrap();
        std::fs::write(&log, "File 'a.pov' line 1: Parse Warning: hi\n").unwrap();
        let limit = Duration::from_secs(60);
        assert!(cache.load("k1", limit).is_none());
        cache
            .store("k1", &outcome(Status::Ok, Some(image)), &log, limit)
            .unwrap();
        let entry = cache.load("k1", limit).unwrap();
        assert_eq!(entry.outcome.status, Status::Ok);
        assert_eq!(entry.outcome.seconds, 1.5);
        assert_eq!(entry.outcome.note.as_deref(), Some("a note"));
        assert_eq!(entry.outcome.messages.len(), 1);
        assert_eq!(std::fs::read(entry.outcome.image.unwrap()).unwrap(), b"png");

        cache
            .store("k2", &outcome(Status::Timeout, None), &log, limit)
            .unwrap();
        assert!(cache.load("k2", limit).is_some());
        assert!(cache.load("k2", Duration::from_secs(30)).is_some());
        assert!(cache.load("k2", Duration::from_secs(120)).is_none());

        std::fs::write(dir.join("cache/k3.meta"), "status=bogus\n").unwrap();
        assert!(cache.load("k3", limit).is_none());
    }
}
