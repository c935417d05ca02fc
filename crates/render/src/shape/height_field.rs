//! `height_field { [png|tga|pgm|ppm|...] "file" | function W, H { f }
//! [smooth] [water_level 0] }`: the unit square of the x-z plane raised to
//! heights from 0 to 1 read from an image (or sampled from a function), one
//! grid point per pixel, each square of four points split into two
//! triangles (2·(W-1)·(H-1) for a W×H image).
//!
//! Heights, as POV-Ray reads them: the palette index of palette images, the
//! grey value of grey images, and for colour images the red and green bytes
//! as the high and low bytes of a 16-bit number (the TGA/PPM height
//! convention). Pixel (column i, row j from the top) lies at x = i/(W-1),
//! z = 1 - j/(H-1): the image seen from above, its top at the far side
//! (checked with `povray`). A function gives the height at (x, z) as
//! f(x, 1 - z, 0), as if it were drawn into such an image (also measured). `smooth` gives
//! the triangles normals interpolated from the grid's slopes;
//! `water_level` drops the triangles below it. Inside is under the surface,
//! at any depth (measured with inside() in `povray`).

use glam::{DVec2, DVec3};

use super::mesh::MeshShape;
use super::LocalHit;
use crate::math::{Aabb, Ray};
use crate::texture::image::Image;

#[derive(Clone, Debug)]
pub struct HeightField {
    mesh: MeshShape,
    width: usize,
    depth: usize,
    heights: Vec<f64>,
}

impl HeightField {
    /// `None` when the image cannot be read (the front end has warned when
    /// the file was missing) or has fewer than 2×2 pixels.
    pub fn new(hf: &scene::HeightField) -> Option<HeightField> {
        let (width, depth, heights) = match &hf.source {
            scene::HeightFieldSource::Image(path) => 'image: {
                let img = Image::load(path, Some(1.0)).ok()?;
                if path.to_ascii_lowercase().ends_with(".pot") {
                    // Fractint's continuous potential: a palette GIF twice
                    // as wide as the field, high bytes on the left half and
                    // low bytes on the right.
                    let idx = img.indices.as_ref()?;
                    let half = img.width / 2;
                    let rows: Vec<f64> = idx
                        .chunks_exact(img.width)
                        .rev()
                        .flat_map(|row| {
                            (0..half).map(move |i| {
                                (f64::from(row[i]) * 256.0 + f64::from(row[i + half])) / 65535.0
                            })
                        })
                        .collect();
                    break 'image (half, img.height, rows);
                }
                let tga_like = {
                    let l = path.to_ascii_lowercase();
                    l.ends_with(".tga") || l.ends_with(".ppm")
                };
                let heights: Vec<f64> = match &img.indices {
                    Some(idx) => idx.iter().map(|&i| f64::from(i) / 255.0).collect(),
                    None => img
                        .pixels
                        .iter()
                        .map(|p| {
                            let gray = p[0] == p[1] && p[1] == p[2];
                            if gray && !tga_like {
                                f64::from(p[0])
                            } else {
                                let hi = (f64::from(p[0]) * 255.0).round();
                                let lo = (f64::from(p[1]) * 255.0).round();
                                (hi * 256.0 + lo) / 65535.0
                            }
                        })
                        .collect(),
                };
                // Rows from the image's bottom, so row j lies at z = j/(H-1).
                let rows: Vec<f64> = heights
                    .chunks_exact(img.width)
                    .rev()
                    .flatten()
                    .copied()
                    .collect();
                (img.width, img.height, rows)
            }
            scene::HeightFieldSource::Function {
                width,
                height,
                function,
            } => {
                let (w, h) = (*width as usize, *height as usize);
                let mut v = Vec::with_capacity(w * h);
                for j in 0..h {
                    for i in 0..w {
                        let x = i as f64 / (w - 1) as f64;
                        let z = j as f64 / (h - 1) as f64;
                        v.push(function.eval(&[x, 1.0 - z, 0.0]).clamp(0.0, 1.0));
                    }
                }
                (w, h, v)
            }
        };
        if width < 2 || depth < 2 {
            return None;
        }
        let at = |i: usize, j: usize| heights[j * width + i];
        let point = |i: usize, j: usize| {
            DVec3::new(
                i as f64 / (width - 1) as f64,
                at(i, j),
                j as f64 / (depth - 1) as f64,
            )
        };
        let mut mesh = scene::Mesh::default();
        mesh.vertices.reserve(width * depth);
        for j in 0..depth {
            for i in 0..width {
                mesh.vertices.push(point(i, j));
            }
        }
        if hf.smooth {
            let (sx, sz) = ((width - 1) as f64, (depth - 1) as f64);
            for j in 0..depth {
                for i in 0..width {
                    let (i0, i1) = (i.saturating_sub(1), (i + 1).min(width - 1));
                    let (j0, j1) = (j.saturating_sub(1), (j + 1).min(depth - 1));
                    let dx = (at(i1, j) - at(i0, j)) * sx / (i1 - i0) as f64;
                    let dz = (at(i, j1) - at(i, j0)) * sz / (j1 - j0) as f64;
                    mesh.normals.push(DVec3::new(-dx, 1.0, -dz));
                }
            }
        }
        let idx = |i: usize, j: usize| (j * width + i) as u32;
        for j in 0..depth - 1 {
            for i in 0..width - 1 {
                let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1));
                for tri in [[a, b, d], [a, d, c]] {
                    let low = tri.iter().all(|&k| heights[k as usize] <= hf.water_level);
                    if hf.water_level > 0.0 && low {
                        continue;
                    }
                    mesh.faces.push(scene::MeshFace {
                        v: tri,
                        n: hf.smooth.then_some(tri),
                        uv: None,
                        tex: None,
                    });
                }
            }
        }
        Some(HeightField {
            mesh: MeshShape::new(&mesh),
            width,
            depth,
            heights,
        })
    }

    pub fn bounds(&self) -> Aabb {
        self.mesh.bounds()
    }

    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        self.mesh
            .nearest(ray, t_min, t_max)
            .map(|h| self.with_uv(ray, h))
    }

    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        let from = out.len();
        self.mesh.intersect(ray, t_min, t_max, out);
        for h in &mut out[from..] {
            *h = self.with_uv(ray, *h);
        }
    }

    /// uv is the point's x and z (POV-Ray's uv mapping of height fields).
    fn with_uv(&self, ray: &Ray, mut h: LocalHit) -> LocalHit {
        let p = ray.at(h.t);
        h.uv = DVec2::new(p.x, p.z);
        h.face = 0;
        h
    }

    /// Below the surface (on the same two triangles per square the surface
    /// uses) and above y = 0.
    /// Under the surface, within the unit square in x-z, however far down:
    /// `povray`'s inside() says so for points below y = 0 too.
    pub fn inside(&self, p: DVec3) -> bool {
        if !(0.0..=1.0).contains(&p.x) || !(0.0..=1.0).contains(&p.z) {
            return false;
        }
        let fx = p.x * (self.width - 1) as f64;
        let fz = p.z * (self.depth - 1) as f64;
        let i = (fx as usize).min(self.width - 2);
        let j = (fz as usize).min(self.depth - 2);
        let (u, v) = (fx - i as f64, fz - j as f64);
        let h = |i: usize, j: usize| self.heights[j * self.width + i];
        let (a, b, c, d) = (h(i, j), h(i + 1, j), h(i, j + 1), h(i + 1, j + 1));
        // Triangles (a, b, d) below the diagonal u >= v, (a, d, c) above.
        let y = if u >= v {
            a + (b - a) * u + (d - b) * v
        } else {
            a + (c - a) * v + (d - c) * u
        };
        p.y < y
    }
}
