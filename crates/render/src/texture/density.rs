//! `density_file df3 "file.df3"`: a voxel grid over the unit cube.
//!
//! ```pov
//! pigment { density_file df3 "spiral.df3" interpolate 1 color_map { [0 rgb 0] [1 rgb 1] } }
//! ```
//!
//! The df3 file is three big-endian 16-bit sizes (x, y, z) and then the
//! voxels, x fastest, as 8-, 16- or 32-bit big-endian unsigned integers
//! (the width follows from the file's length). Measured against POV-Ray
//! 3.7: voxel `(i, j, k)` covers `[i/nx, (i+1)/nx)` and so on; without
//! interpolation a point reads the voxel it lies in; `interpolate 1` is
//! trilinear between voxels taken at their low corners (`p·n`), wrapping
//! around at the far side; `interpolate 2` is Catmull-Rom over 4×4×4
//! voxels the same way, where the stencil's index −1 reads voxel
//! `(2⁶⁴ − 1) mod n` (see `voxel`) and a negative result reads 0. Outside
//! the unit cube the pattern is 0.

use super::image::ImageError;

#[derive(Clone, Debug)]
pub struct DensityGrid {
    size: [usize; 3],
    /// Voxel values scaled to [0, 1].
    values: Vec<f32>,
}

impl DensityGrid {
    pub fn load(path: &str) -> Result<DensityGrid, ImageError> {
        let bytes = std::fs::read(path).map_err(|source| ImageError::Io {
            path: path.into(),
            source,
        })?;
        DensityGrid::parse(&bytes).map_err(|message| ImageError::Decode {
            path: path.into(),
            message,
        })
    }

    pub fn parse(bytes: &[u8]) -> Result<DensityGrid, String> {
        if bytes.len() < 6 {
            return Err("a df3 file needs a 6-byte header".into());
        }
        let dim = |i: usize| u16::from_be_bytes([bytes[i], bytes[i + 1]]) as usize;
        let size = [dim(0), dim(2), dim(4)];
        let count = size[0] * size[1] * size[2];
        if count == 0 {
            return Err("the df3 grid has no voxels".into());
        }
        let data = &bytes[6..];
        let width = match data.len() / count {
            1 => 1,
            2 | 3 => 2,
            w if w >= 4 => 4,
            _ => {
                return Err(format!(
                    "{} bytes of voxel data for {}x{}x{} voxels",
                    data.len(),
                    size[0],
                    size[1],
                    size[2]
                ))
            }
        };
        let max = match width {
            1 => 255.0,
            2 => 65535.0,
            _ => 4294967295.0,
        };
        let values = data
            .chunks_exact(width)
            .take(count)
            .map(|c| (c.iter().fold(0u64, |a, &b| (a << 8) | b as u64) as f64 / max) as f32)
            .collect();
        Ok(DensityGrid { size, values })
    }

    /// The voxel at indices wrapped as POV-Ray wraps them: as unsigned
    /// 64-bit numbers modulo the size, so index −1 reads voxel
    /// `(2⁶⁴ − 1) mod n` (measured for n = 3..7 and 9 on each axis: n − 1
    /// for n = 4, 0 for 3 and 5, 3 for 6, 1 for 7, 6 for 9), and indices
    /// past the far side wrap to the start.
    fn voxel(&self, i: i64, j: i64, k: i64) -> f64 {
        let [nx, ny, nz] = self.size;
        let wrap = |v: i64, n: usize| (v as u64 % n as u64) as usize;
        let (i, j, k) = (wrap(i, nx), wrap(j, ny), wrap(k, nz));
        self.values[(k * ny + j) * nx + i] as f64
    }

    /// The density at a point of pattern space.
    pub fn sample(&self, p: glam::DVec3, interpolate: u32) -> f64 {
        if !(0.0..=1.0).contains(&p.x) || !(0.0..=1.0).contains(&p.y) || !(0.0..=1.0).contains(&p.z)
        {
            return 0.0;
        }
        let [nx, ny, nz] = self.size;
        let g = [p.x * nx as f64, p.y * ny as f64, p.z * nz as f64];
        let base = g.map(|v| v.floor());
        let f = [g[0] - base[0], g[1] - base[1], g[2] - base[2]];
        let [i, j, k] = base.map(|v| v as i64);
        match interpolate {
            0 => {
                let [i, j, k] = [(i, nx), (j, ny), (k, nz)].map(|(v, n)| v.min(n as i64 - 1));
                self.voxel(i, j, k)
            }
            1 => {
                let mut sum = 0.0;
                for (dk, wz) in [(0, 1.0 - f[2]), (1, f[2])] {
                    for (dj, wy) in [(0, 1.0 - f[1]), (1, f[1])] {
                        for (di, wx) in [(0, 1.0 - f[0]), (1, f[0])] {
                            sum += wx * wy * wz * self.voxel(i + di, j + dj, k + dk);
                        }
                    }
                }
                sum
            }
            _ => {
                let w = f.map(catmull_rom);
                let mut sum = 0.0;
                for (c, wz) in w[2].iter().enumerate() {
                    for (b, wy) in w[1].iter().enumerate() {
                        for (a, wx) in w[0].iter().enumerate() {
                            let v =
                                self.voxel(i + a as i64 - 1, j + b as i64 - 1, k + c as i64 - 1);
                            sum += wx * wy * wz * v;
                        }
                    }
                }
                // Measured: an undershoot reads 0 (an overshoot above 1
                // wraps like any pattern value).
                sum.max(0.0)
            }
        }
    }
}

/// Catmull-Rom weights of the four samples around fraction `t`.
pub(super) fn catmull_rom(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}
