//! Golden-image tests: every case of tests/golden.txt is rendered by the
//! `strahl` binary at 160x120 and compared with POV-Ray 3.7's committed
//! reference render by PSNR, so the suite runs without POV-Ray installed.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read_rgb(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = dec.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png data");
    let channels = info.color_type.samples();
    let rgb = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| {
            if channels >= 3 {
                [p[0], p[1], p[2]]
            } else {
                [p[0], p[0], p[0]]
            }
        })
        .collect();
    (info.width, info.height, rgb)
}

fn psnr(a: &[u8], b: &[u8]) -> f64 {
    let mse: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (*x as f64 - *y as f64).powi(2))
        .sum::<f64>()
        / a.len() as f64;
    if mse == 0.0 {
        return f64::INFINITY;
    }
    10.0 * (255.0f64 * 255.0 / mse).log10()
}

#[test]
fn golden_images_match_povray() {
    let root = root();
    let list = std::fs::read_to_string(root.join("tests/golden.txt")).expect("tests/golden.txt");
    let out_dir = std::env::temp_dir().join(format!("strahl-golden-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    let mut failures = Vec::new();
    let mut report = String::new();
    for line in list
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let (name, scene, min_psnr) = (fields[0], fields[1], fields[2].parse::<f64>().unwrap());
        let extra: Vec<&str> = if fields.len() > 3 {
            fields[3..].to_vec()
        } else {
            vec!["-A"]
        };
        let out = out_dir.join(format!("{name}.png"));
        let status = Command::new(env!("CARGO_BIN_EXE_strahl"))
            .current_dir(root.join("tests/scenes"))
            .arg(format!("+I{scene}"))
            .arg(format!("+O{}", out.display()))
            .args(["+W160", "+H120", "-D", "-V"])
            .args(&extra)
            // Lets a scene draw what POV-Ray 3.7 lacks (lemon) where the
            // reference draws an equivalent construction.
            .arg("Declare=STRAHL=1")
            .output()
            .expect("run strahl");
        if !status.status.success() {
            failures.push(format!(
                "{name}: strahl failed: {}",
                String::from_utf8_lossy(&status.stderr)
            ));
            continue;
        }
        let (w, h, ours) = read_rgb(&out);
        let (rw, rh, reference) = read_rgb(&root.join(format!("tests/references/{name}.png")));
        assert_eq!((w, h), (rw, rh), "{name}: size");
        let p = psnr(&ours, &reference);
        report.push_str(&format!("{name:22} PSNR {p:6.2} dB (min {min_psnr})\n"));
        if p < min_psnr {
            failures.push(format!(
                "{name}: PSNR {p:.2} dB below {min_psnr} dB (output kept in {})",
                out.display()
            ));
        }
    }
    eprint!("{report}");
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}
