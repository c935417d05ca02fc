//! Image files: POV-Ray 3.7's gamma rules, PNG (8/16 bit, optional alpha)
//! and PPM, written to a temporary file and renamed into place when complete.
//!
//! Gamma (see docs/gamma.md): the scene's colours are in the working space
//! of `assumed_gamma` (1.0 when a 3.7 scene does not set it). A pixel value
//! `c` is decoded to linear light as `c^assumed_gamma` and then encoded with
//! the sRGB transfer function, which is what POV-Ray 3.7 writes to PNG files
//! by default (`File_Gamma=sRGB`). Scenes without `assumed_gamma` whose
//! `#version` is below 3.7, or that have no `#version` at all, are treated
//! as pre-3.7 scenes, as POV-Ray 3.7 does: no gamma handling, values are
//! written as computed.
//!
//! `File_Gamma` picks the encoding: `sRGB` (the default) or a power law
//! `lin^(1/g)`, for every format (PNG 8/16 bit and PPM alike, measured
//! against POV-Ray 3.7). PNG files record it: a gAMA chunk of `1/g` (0.45455
//! for sRGB) and, for sRGB, an sRGB chunk. Pre-3.7 scenes ignore it.

use crate::film::Film;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Png { bits16: bool },
    Ppm,
}

/// The output file's transfer function (`File_Gamma`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum FileGamma {
    /// The sRGB curve (POV-Ray's default).
    #[default]
    Srgb,
    /// A power law: linear `l` is written as `l^(1/g)`.
    Power(f64),
}

impl FileGamma {
    /// The decoding gamma a PNG gAMA chunk records the inverse of.
    fn decoding_gamma(self) -> f64 {
        match self {
            FileGamma::Srgb => 2.2,
            FileGamma::Power(g) => g,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gamma {
    /// Decode with `assumed_gamma`, encode with the file's transfer.
    Encode { assumed_gamma: f64, file: FileGamma },
    /// No conversion.
    Off,
}

impl Gamma {
    /// POV-Ray 3.7's rule from the scene's `assumed_gamma` and the
    /// `#version` it declared, if any, with the sRGB file gamma.
    pub fn for_scene(assumed_gamma: Option<f64>, declared_version: Option<f64>) -> Gamma {
        Gamma::for_scene_and_file(assumed_gamma, declared_version, FileGamma::Srgb)
    }

    /// As [`Gamma::for_scene`], with the `File_Gamma` setting.
    pub fn for_scene_and_file(
        assumed_gamma: Option<f64>,
        declared_version: Option<f64>,
        file: FileGamma,
    ) -> Gamma {
        match (assumed_gamma, declared_version) {
            (Some(g), _) => Gamma::Encode {
                assumed_gamma: g,
                file,
            },
            (None, Some(v)) if v >= 3.7 - 1e-9 => Gamma::Encode {
                assumed_gamma: 1.0,
                file,
            },
            _ => Gamma::Off,
        }
    }

    /// Encodes one channel value to the file's [0, 1] range.
    pub fn encode(self, c: f32) -> f32 {
        let c = c.clamp(0.0, 1.0);
        match self {
            Gamma::Off => c,
            Gamma::Encode {
                assumed_gamma,
                file,
            } => {
                let lin = if assumed_gamma == 1.0 {
                    c
                } else {
                    c.powf(assumed_gamma as f32)
                };
                match file {
                    FileGamma::Srgb if lin <= 0.003_130_8 => lin * 12.92,
                    FileGamma::Srgb => 1.055 * lin.powf(1.0 / 2.4) - 0.055,
                    FileGamma::Power(g) if g == 1.0 => lin,
                    FileGamma::Power(g) => lin.powf(1.0 / g as f32),
                }
            }
        }
    }

    /// The transfer a PNG file is tagged with (pre-3.7 output is tagged
    /// sRGB, as POV-Ray 3.7 does).
    fn file_tag(self) -> FileGamma {
        match self {
            Gamma::Off => FileGamma::Srgb,
            Gamma::Encode { file, .. } => file,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot encode {path}: {message}")]
    Encode { path: PathBuf, message: String },
}

/// Quantised pixels, ready for a file: rows of `channels` values.
pub struct Encoded {
    pub width: u32,
    pub height: u32,
    pub channels: usize,
    pub bits16: bool,
    pub data: Vec<u16>,
    /// The transfer the values are encoded with (PNG metadata).
    pub tag: FileGamma,
}

/// Converts a film to file values.
pub fn encode(film: &Film, gamma: Gamma, alpha: bool, bits16: bool) -> Encoded {
    let channels = if alpha { 4 } else { 3 };
    let max = if bits16 { 65535.0 } else { 255.0 };
    let q = |v: f32| (v * max + 0.5).floor().clamp(0.0, max) as u16;
    let mut data = Vec::with_capacity(film.pixels.len() * channels);
    for p in &film.pixels {
        data.push(q(gamma.encode(p[0])));
        data.push(q(gamma.encode(p[1])));
        data.push(q(gamma.encode(p[2])));
        if alpha {
            data.push(q(p[3].clamp(0.0, 1.0)));
        }
    }
    Encoded {
        width: film.window.x1 - film.window.x0,
        height: film.window.y1 - film.window.y0,
        channels,
        bits16,
        data,
        tag: gamma.file_tag(),
    }
}

/// Writes `img` to `path` atomically: into `path.tmp-PID` first, renamed when
/// complete, so a failed run leaves any existing file untouched.
pub fn write(
    path: &Path,
    img: &Encoded,
    format: Format,
    extra_text: &[(&str, String)],
) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".tmp-{}", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let file = std::fs::File::create(&tmp).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        match format {
            Format::Png { .. } => {
                write_png(&mut w, img, extra_text).map_err(|e| OutputError::Encode {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                })?
            }
            Format::Ppm => write_ppm(&mut w, img).map_err(io)?,
        }
        let file = w.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn write_png<W: Write>(
    w: W,
    img: &Encoded,
    extra_text: &[(&str, String)],
) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, img.width, img.height);
    enc.set_color(if img.channels == 4 {
        png::ColorType::Rgba
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(if img.bits16 {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    // gAMA stores 100000 / gamma (45455 beside the sRGB chunk, as the PNG
    // specification recommends and POV-Ray writes).
    enc.set_source_gamma(png::ScaledFloat::from_scaled(
        (100_000.0 / img.tag.decoding_gamma()).round() as u32,
    ));
    if img.tag == FileGamma::Srgb {
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    }
    for (k, v) in extra_text {
        enc.add_text_chunk(k.to_string(), v.clone())?;
    }
    let mut writer = enc.write_header()?;
    let bytes: Vec<u8> = if img.bits16 {
        img.data.iter().flat_map(|v| v.to_be_bytes()).collect()
    } else {
        img.data.iter().map(|&v| v as u8).collect()
    };
    writer.write_image_data(&bytes)?;
    writer.finish()
}

fn write_ppm<W: Write>(mut w: W, img: &Encoded) -> std::io::Result<()> {
    let max = if img.bits16 { 65535 } else { 255 };
    write!(w, "P6\n{} {}\n{}\n", img.width, img.height, max)?;
    let mut bytes = Vec::with_capacity(img.data.len() * 2);
    for px in img.data.chunks(img.channels) {
        for &v in &px[..3] {
            if img.bits16 {
                bytes.extend_from_slice(&v.to_be_bytes());
            } else {
                bytes.push(v as u8);
            }
        }
    }
    w.write_all(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_povray_mid_grey() {
        // POV-Ray 3.7 writes linear 0.5 as 188 with assumed_gamma 1.
        let g = Gamma::for_scene(None, Some(3.7));
        assert_eq!((g.encode(0.5) * 255.0 + 0.5).floor() as u32, 188);
        // With assumed_gamma 2.2 the value comes out nearly unchanged.
        let g = Gamma::for_scene(Some(2.2), Some(3.7));
        assert_eq!((g.encode(0.5) * 255.0 + 0.5).floor() as u32, 128);
        // Legacy scenes, and scenes without #version: no gamma handling.
        assert_eq!(Gamma::for_scene(None, Some(3.6)), Gamma::Off);
        // File_Gamma (POV-Ray 3.7, rgb <0.5, 0.2, 0.05>, assumed_gamma 1):
        // 1.0 gives 128 51 13, 2.2 gives 186 123 65.
        let q = |g: Gamma, c: f32| (g.encode(c) * 255.0 + 0.5).floor() as u32;
        let lin = Gamma::for_scene_and_file(Some(1.0), Some(3.7), FileGamma::Power(1.0));
        assert_eq!([q(lin, 0.5), q(lin, 0.2), q(lin, 0.05)], [128, 51, 13]);
        let g22 = Gamma::for_scene_and_file(Some(1.0), Some(3.7), FileGamma::Power(2.2));
        assert_eq!([q(g22, 0.5), q(g22, 0.2), q(g22, 0.05)], [186, 123, 65]);
        // assumed_gamma 2.2 with File_Gamma 1.8 gives 109 36 7.
        let g = Gamma::for_scene_and_file(Some(2.2), Some(3.7), FileGamma::Power(1.8));
        assert_eq!([q(g, 0.5), q(g, 0.2), q(g, 0.05)], [109, 36, 7]);
        // Pre-3.7 scenes ignore it.
        let off = Gamma::for_scene_and_file(None, Some(3.6), FileGamma::Power(1.0));
        assert_eq!(off, Gamma::Off);
        assert_eq!(Gamma::for_scene(None, None), Gamma::Off);
    }
}
