//! Textures of single blob components (docs/shapes.md).
//!
//! ```pov
//! blob { threshold 0.5
//!   sphere { <-0.6, 0, 0>, 1, 1 pigment { rgb <1, 0, 0> } }
//!   sphere { <0.6, 0, 0>, 1, 1 }          // the blob's texture
//!   pigment { rgb <0, 0, 1> } }
//! ```
//!
//! Measured against POV-Ray 3.7: at a surface point each component whose
//! field there is not zero shades with its own texture (the blob's when it
//! has none), weighted by `|f_i| / Σ|f_j|`, the share of the field's
//! magnitudes; negative components take part with their magnitude. A
//! component's field is `s·(1 − d²/r²)²` within its radius, `d` the distance
//! to its centre (or its cylinder's axis segment) in its own space.

use glam::{DAffine3, DVec3};

/// One component, as the field sees it.
#[derive(Debug)]
struct Part {
    local_from_blob: DAffine3,
    a: DVec3,
    axis: DVec3,
    length: f64,
    r2: f64,
    strength: f64,
    /// Index into `Geometry::textures()`; `None`: the blob's texture.
    texture: Option<u32>,
}

/// The components of a blob whose components carry textures.
#[derive(Debug, Default)]
pub struct BlobTexturing {
    parts: Vec<Part>,
}

impl BlobTexturing {
    /// `push_texture` stores a component's texture and gives its index.
    pub fn new(b: &scene::Blob, mut push_texture: impl FnMut(scene::Texture) -> u32) -> Self {
        let mut parts = Vec::new();
        for (i, c) in b.components.iter().enumerate() {
            let m = c.blob_from_component;
            if c.radius <= 0.0 || c.strength == 0.0 || m.matrix3.determinant() == 0.0 {
                continue;
            }
            let ab = c.b - c.a;
            let length = ab.length();
            parts.push(Part {
                local_from_blob: m.inverse(),
                a: c.a,
                axis: if length > 0.0 {
                    ab / length
                } else {
                    DVec3::ZERO
                },
                length,
                r2: c.radius * c.radius,
                strength: c.strength,
                texture: b.textures.get(i).cloned().flatten().map(&mut push_texture),
            });
        }
        BlobTexturing { parts }
    }

    /// Calls `f(texture, weight)` for each component at blob-space point
    /// `p` whose field is not zero there; the weights sum to 1. Nothing is
    /// called where no component reaches.
    pub fn for_each(&self, p: DVec3, mut f: impl FnMut(Option<u32>, f64)) {
        let field = |c: &Part| {
            let q = c.local_from_blob.transform_point3(p);
            let w = q - c.a;
            let s = w.dot(c.axis).clamp(0.0, c.length);
            let d2 = (w - c.axis * s).length_squared() / c.r2;
            if d2 < 1.0 {
                let k = 1.0 - d2;
                (c.strength * k * k).abs()
            } else {
                0.0
            }
        };
        let total: f64 = self.parts.iter().map(field).sum();
        if total <= 0.0 {
            return;
        }
        for c in &self.parts {
            let v = field(c);
            if v > 0.0 {
                f(c.texture, v / total);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: f64, strength: f64) -> scene::BlobComponent {
        scene::BlobComponent {
            a: DVec3::new(x, 0.0, 0.0),
            b: DVec3::new(x, 0.0, 0.0),
            radius: 1.0,
            strength,
            blob_from_component: DAffine3::IDENTITY,
        }
    }

    /// POV-Ray 3.7, two unit spheres at x = ∓0.6 (red, and the blob's
    /// blue) and a negative one: the surface point (0.005, -0.005, -0.248)
    /// is 0.392 red, 0.202 green, 0.407 blue.
    #[test]
    fn weights_are_shares_of_field_magnitudes() {
        let mut neg = sphere(0.0, -0.5);
        neg.a = DVec3::new(0.0, -0.3, -0.5);
        neg.b = neg.a;
        neg.radius = 0.6;
        let b = scene::Blob {
            threshold: 0.5,
            components: vec![sphere(-0.6, 1.0), sphere(0.6, 1.0), neg],
            textures: vec![
                Some(scene::Texture::Plain(Box::default())),
                None,
                Some(scene::Texture::Plain(Box::default())),
            ],
        };
        let mut next = 0;
        let t = BlobTexturing::new(&b, |_| {
            next += 1;
            next - 1
        });
        let mut w = [0.0; 3];
        t.for_each(DVec3::new(0.005, -0.005, -0.248), |tex, v| match tex {
            Some(0) => w[0] += v,
            None => w[2] += v,
            Some(_) => w[1] += v,
        });
        for (got, want) in w.iter().zip([0.392, 0.202, 0.407]) {
            assert!((got - want).abs() < 0.004, "{w:?}");
        }
    }
}
