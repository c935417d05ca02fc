//! Render-farm support: shards of an image, merging them back, and the
//! resumable state of an interrupted render (`+C`).
//!
//! A shard is an ordinary PNG of a band of rows, with three text chunks:
//! `strahl-size` (the full image, `WxH`), `strahl-window` (`x0,y0,x1,y1`, end
//! exclusive) and `strahl-checksum` (of the parsed scene and every option
//! that changes pixels). `strahl merge` checks that the parts agree and
//! tile the image exactly, and writes the same bytes an unsplit render
//! writes.

use anyhow::{bail, Context, Result};
use render::Window;
use std::fmt::Write as _;
use std::hash::Hasher;
use std::path::{Path, PathBuf};

pub const SIZE_KEY: &str = "strahl-size";
pub const WINDOW_KEY: &str = "strahl-window";
pub const CHECKSUM_KEY: &str = "strahl-checksum";

/// A `fmt::Write` sink that hashes what is written, so that a big scene
/// is hashed without building its whole text.
struct HashWriter(fnv::FnvHasher);

impl std::fmt::Write for HashWriter {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.write(s.as_bytes());
        Ok(())
    }
}

/// A checksum of the parsed scene and the options that decide its pixels.
/// Shared maps are hashed once each ([`scene::debug_shared_once`]): a map
/// used twice at every level of a deep chain does not make the text
/// exponential.
pub fn checksum(scene: &scene::Scene, pixel_options: &str) -> u64 {
    let mut w = HashWriter(fnv::FnvHasher::default());
    scene::debug_shared_once(|| {
        let _ = write!(w, "{scene:?}\n{pixel_options}");
    });
    w.0.finish()
}

/// Parses `K/N` (1 <= K <= N).
pub fn parse_shard(s: &str) -> Result<(u32, u32)> {
    let (k, n) = s
        .split_once('/')
        .context("--shard expects K/N, for example 2/8")?;
    let (k, n): (u32, u32) = (
        k.trim().parse().context("--shard K")?,
        n.trim().parse().context("--shard N")?,
    );
    if n == 0 || k == 0 || k > n {
        bail!("--shard {k}/{n}: K must be between 1 and N");
    }
    Ok((k, n))
}

/// The rows of shard `k` of `n` of a `width`×`height` image: contiguous
/// bands whose sizes differ by at most one row.
pub fn shard_window(k: u32, n: u32, width: u32, height: u32) -> Window {
    let y0 = (height as u64 * (k - 1) as u64 / n as u64) as u32;
    let y1 = (height as u64 * k as u64 / n as u64) as u32;
    Window {
        x0: 0,
        y0,
        x1: width,
        y1,
    }
}

/// Which of `frames` shard `k` of `n` renders when animating: contiguous runs.
pub fn shard_frames(k: u32, n: u32, frames: &[i64]) -> Vec<i64> {
    let len = frames.len() as u64;
    let a = (len * (k - 1) as u64 / n as u64) as usize;
    let b = (len * k as u64 / n as u64) as usize;
    frames[a..b].to_vec()
}

pub fn window_text(w: &Window) -> String {
    format!("{},{},{},{}", w.x0, w.y0, w.x1, w.y1)
}

struct Part {
    path: PathBuf,
    size: (u32, u32),
    window: Window,
    checksum: String,
    info: (png::ColorType, png::BitDepth),
    /// The transfer the shard's values are encoded with (its gAMA/sRGB chunks).
    tag: render::output::FileGamma,
    data: Vec<u8>,
}

fn read_part(path: &Path) -> Result<Part> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let dec = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = dec
        .read_info()
        .with_context(|| format!("{} is not a PNG file", path.display()))?;
    let text = |key: &str| {
        reader
            .info()
            .uncompressed_latin1_text
            .iter()
            .find(|t| t.keyword == key)
            .map(|t| t.text.clone())
    };
    let (Some(size), Some(window), Some(checksum)) =
        (text(SIZE_KEY), text(WINDOW_KEY), text(CHECKSUM_KEY))
    else {
        bail!(
            "{} is not a strahl shard (it has no strahl-window/strahl-checksum)",
            path.display()
        );
    };
    let bad = || anyhow::anyhow!("{}: malformed shard metadata", path.display());
    let (w, h) = size.split_once('x').ok_or_else(bad)?;
    let size = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    let v: Vec<u32> = window
        .split(',')
        .map(|x| x.parse().map_err(|_| bad()))
        .collect::<Result<_>>()?;
    if v.len() != 4 {
        return Err(bad());
    }
    let window = Window {
        x0: v[0],
        y0: v[1],
        x1: v[2],
        y1: v[3],
    };
    let tag = match (reader.info().srgb, reader.info().source_gamma) {
        (None, Some(g)) if g.into_value() > 0.0 => {
            render::output::FileGamma::Power(1.0 / g.into_value() as f64)
        }
        _ => render::output::FileGamma::Srgb,
    };
    let mut data = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut data)
        .with_context(|| format!("cannot decode {}", path.display()))?;
    data.truncate(info.buffer_size());
    if info.width != window.x1 - window.x0 || info.height != window.y1 - window.y0 {
        bail!(
            "{}: image size does not match its strahl-window",
            path.display()
        );
    }
    Ok(Part {
        path: path.to_path_buf(),
        size,
        tag,
        window,
        checksum,
        info: (info.color_type, info.bit_depth),
        data,
    })
}

/// Assembles shards into the full image at `out`.
pub fn merge(out: &Path, parts: &[PathBuf]) -> Result<()> {
    if parts.is_empty() {
        bail!("merge needs the shard files to assemble");
    }
    let parts: Vec<Part> = parts.iter().map(|p| read_part(p)).collect::<Result<_>>()?;
    let first = &parts[0];
    for p in &parts[1..] {
        if p.checksum != first.checksum || p.size != first.size {
            bail!(
                "{} and {} come from different scenes or options (checksums {} and {})",
                first.path.display(),
                p.path.display(),
                first.checksum,
                p.checksum
            );
        }
        if p.info != first.info {
            bail!(
                "{} and {} have different pixel formats",
                first.path.display(),
                p.path.display()
            );
        }
    }
    let (width, height) = first.size;
    let channels = first.info.0.samples();
    let bytes_per_sample = if first.info.1 == png::BitDepth::Sixteen {
        2
    } else {
        1
    };
    let bpp = channels * bytes_per_sample;
    let mut owner: Vec<Option<usize>> = vec![None; width as usize * height as usize];
    let mut image = vec![0u8; width as usize * height as usize * bpp];
    for (i, p) in parts.iter().enumerate() {
        let w = p.window;
        if w.x1 > width || w.y1 > height || w.x0 >= w.x1 || w.y0 >= w.y1 {
            bail!(
                "{}: window {} lies outside the {width}x{height} image",
                p.path.display(),
                window_text(&w)
            );
        }
        let pw = (w.x1 - w.x0) as usize;
        for y in w.y0..w.y1 {
            for x in w.x0..w.x1 {
                let idx = y as usize * width as usize + x as usize;
                if let Some(j) = owner[idx] {
                    bail!(
                        "{} and {} overlap at pixel ({x}, {y})",
                        parts[j].path.display(),
                        p.path.display()
                    );
                }
                owner[idx] = Some(i);
            }
            let src = ((y - w.y0) as usize * pw) * bpp;
            let dst = (y as usize * width as usize + w.x0 as usize) * bpp;
            image[dst..dst + pw * bpp].copy_from_slice(&p.data[src..src + pw * bpp]);
        }
    }
    if let Some(missing) = owner.iter().position(Option::is_none) {
        let (x, y) = (missing % width as usize, missing / width as usize);
        bail!("the parts do not cover the image: pixel ({x}, {y}) is missing (is a shard absent?)");
    }
    let data: Vec<u16> = if bytes_per_sample == 2 {
        image
            .chunks(2)
            .map(|c| u16::from_be_bytes([c[0], c[1]]))
            .collect()
    } else {
        image.iter().map(|&b| b as u16).collect()
    };
    let encoded = render::output::Encoded {
        width,
        height,
        channels,
        bits16: bytes_per_sample == 2,
        data,
        tag: parts[0].tag,
    };
    render::output::write(
        out,
        &encoded,
        render::output::Format::Png {
            bits16: bytes_per_sample == 2,
        },
        &crate::software_text(),
    )?;
    Ok(())
}

/// The saved state of an interrupted render: the finished tiles.
pub struct State {
    pub checksum: u64,
    pub tiles: Vec<render::film::TileResult>,
}

const STATE_MAGIC: &[u8; 8] = b"STRAHLS1";

pub fn state_path(output: &Path) -> PathBuf {
    let mut s = output.as_os_str().to_owned();
    s.push(".strahl-state");
    PathBuf::from(s)
}

/// Writes the state atomically (temporary file, then rename).
pub fn save_state(path: &Path, state: &State) -> Result<()> {
    let mut buf = Vec::new();
    buf.extend_from_slice(STATE_MAGIC);
    buf.extend_from_slice(&state.checksum.to_le_bytes());
    buf.extend_from_slice(&(state.tiles.len() as u64).to_le_bytes());
    for (w, px) in &state.tiles {
        for v in [w.x0, w.y0, w.x1, w.y1] {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        for p in px {
            for c in p {
                buf.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, &buf).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

pub fn load_state(path: &Path) -> Result<Option<State>> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let bad = || anyhow::anyhow!("{} is not a strahl render state", path.display());
    let mut pos = 0usize;
    let mut take = |n: usize| -> Result<&[u8]> {
        let s = bytes.get(pos..pos + n).ok_or_else(bad)?;
        pos += n;
        Ok(s)
    };
    if take(8)? != STATE_MAGIC {
        return Err(bad());
    }
    let u64_of = |b: &[u8]| u64::from_le_bytes(b.try_into().unwrap_or([0; 8]));
    let checksum = u64_of(take(8)?);
    let count = u64_of(take(8)?);
    let mut tiles = Vec::new();
    for _ in 0..count {
        let mut v = [0u32; 4];
        for x in &mut v {
            *x = u32::from_le_bytes(take(4)?.try_into().map_err(|_| bad())?);
        }
        let w = Window {
            x0: v[0],
            y0: v[1],
            x1: v[2],
            y1: v[3],
        };
        let n = (w.x1.saturating_sub(w.x0) as usize) * (w.y1.saturating_sub(w.y0) as usize);
        let raw = take(n * 16)?;
        let px = raw
            .chunks(16)
            .map(|c| {
                let f = |i: usize| f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
                [f(0), f(4), f(8), f(12)]
            })
            .collect();
        tiles.push((w, px));
    }
    Ok(Some(State { checksum, tiles }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksums_of_deeply_shared_maps_are_quick_and_tell_scenes_apart() {
        // 40 levels, each using the one below twice: 2^40 paths through
        // the maps, which the scene's plain Debug text would spell out.
        let scene = |top: &str| {
            let src = format!(
                "#declare P = pigment {{ rgb 1 }}
                 #for (I, 1, 40)
                   #declare P = pigment {{ checker pigment {{ P }} pigment {{ P }} scale 1.5 }}
                 #end
                 sphere {{ 0, 1 pigment {{ P }} }}
                 sphere {{ 0, 2 pigment {{ {top} }} }}"
            );
            sdl::parse_str("deep.pov", &src, &sdl::ParseOptions::default())
                .unwrap_or_else(|_| panic!("parses"))
                .scene
        };
        let a = checksum(&scene("P"), "+W8");
        assert_eq!(a, checksum(&scene("P"), "+W8"));
        assert_ne!(a, checksum(&scene("rgb 1"), "+W8"));
        assert_ne!(a, checksum(&scene("P"), "+W9"));
    }

    #[test]
    fn shards_tile_the_rows_exactly() {
        for n in 1..10 {
            let mut next = 0;
            for k in 1..=n {
                let w = shard_window(k, n, 7, 23);
                assert_eq!(w.y0, next);
                next = w.y1;
            }
            assert_eq!(next, 23);
        }
    }

    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("2/8").unwrap(), (2, 8));
        assert!(parse_shard("0/8").is_err());
        assert!(parse_shard("9/8").is_err());
        assert!(parse_shard("x").is_err());
    }

    #[test]
    fn frames_split_contiguously() {
        let frames: Vec<i64> = (1..=10).collect();
        let all: Vec<i64> = (1..=3).flat_map(|k| shard_frames(k, 3, &frames)).collect();
        assert_eq!(all, frames);
    }

    #[test]
    fn state_round_trips() {
        let dir = std::env::temp_dir().join(format!("strahl-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("s.state");
        let w = Window {
            x0: 0,
            y0: 0,
            x1: 2,
            y1: 1,
        };
        save_state(
            &p,
            &State {
                checksum: 42,
                tiles: vec![(w, vec![[1.0, 2.0, 3.0, 4.0], [0.5; 4]])],
            },
        )
        .unwrap();
        let s = load_state(&p).unwrap().unwrap();
        assert_eq!(s.checksum, 42);
        assert_eq!(s.tiles[0].0, w);
        assert_eq!(s.tiles[0].1[1], [0.5; 4]);
        std::fs::write(&p, b"garbage").unwrap();
        assert!(load_state(&p).is_err());
    }
}
