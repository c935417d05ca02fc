//! Cameras: image-plane positions to world rays.
//!
//! ```pov
//! camera { location <0,2,-5> look_at <0,0,0> angle 60 }
//! camera { orthographic location <0,0,-10> right 8*x up 6*y }
//! camera { fisheye | ultra_wide_angle | omnimax | panoramic | spherical
//!          | cylinder 1..4  angle H [, V] ... }
//! camera { mesh_camera { RAYS DISTRIBUTION [DISTANCE] mesh { M } ... } [smooth] }
//! camera { ... aperture A blur_samples [MIN,] MAX focal_point P
//!          confidence C variance V normal { bumps 0.5 } }
//! ```
//!
//! The front end has already applied every camera modifier, so `direction`,
//! `right` and `up` are final. Image row 0 is at the top (`+up`).
//!
//! The projections were measured against POV-Ray 3.7 by rendering a sphere
//! around the camera whose colour encodes the direction of the ray that hit
//! it (docs/cameras.md). With `u`, `v` the image position in [0, 1] from the
//! top-left corner, `x = u - ½`, `y = ½ - v`, and `R̂ Û D̂` the unit camera
//! vectors:
//!
//! - perspective: `D + x·R + y·U`; orthographic: origin moved by `x·R + y·U`.
//! - fisheye: `(2x, 2y)` scaled by the larger of |R|/|U| on the longer axis,
//!   radius `r > 1` shoots no ray; polar angle `r·angle/2` from `D̂`.
//! - ultra_wide_angle: `a = x·angle`, `b = y·angle·|U|/|R|`; direction
//!   `(sin a, sin b, cos a·cos b)` in the `R̂ Û D̂` frame.
//! - panoramic: `φ = x·π`, `θ = y·π`; `cos θ sin φ·R + sin θ·U + cos θ cos φ·D`
//!   with the vectors' own lengths (the axes of an ellipsoid).
//! - spherical: as panoramic with the unit vectors, `φ = x·angle`,
//!   `θ = y·v_angle` (v_angle defaults to half of angle).
//! - cylinder 1: `sin φ R̂ + cos φ D̂ + y·U`, `φ = x·angle`; cylinder 2:
//!   `x·R + sin θ Û + cos θ D̂`, `θ = y·angle`; cylinder 3 and 4 are 1 and 2
//!   with the viewpoint moved along the axis (`y·U`, `x·R`) instead.
//! - omnimax: a fisheye with a quintic polar angle, shifted down on a wide
//!   image so that the zenith is at the top edge (see `omnimax`).
//!
//! A position that has no ray (outside the fisheye circle, a mesh face that
//! does not exist) renders black and transparent, as in POV-Ray.

use crate::math::Ray;
use crate::texture::normal::PreparedNormal;
use crate::texture::TextureContext;
use glam::{DVec2, DVec3};
use scene::{Camera, CameraKind, MeshCamera};
use std::f64::consts::PI;

/// Omnimax polar angle `a1·r + a3·r³ + a5·r⁵` (radians) of the radius on
/// the image, fitted to POV-Ray 3.7's rays to 2e-5 over 801x801 pixels.
const OMNIMAX_POLAR: [f64; 3] = [1.411_269_3, -0.094_391_4, 0.256_741_1];
/// Vertical shift of a wide omnimax view, in half-heights: the bottom edge
/// then sits 45° below the horizon (`OMNIMAX_POLAR` of `(1-c)/(1+c)` is π/4).
const OMNIMAX_SHIFT: f64 = 0.283_458_2;

#[derive(Clone, Debug)]
pub struct PreparedCamera {
    kind: CameraKind,
    location: DVec3,
    direction: DVec3,
    right: DVec3,
    up: DVec3,
    /// Unit camera frame.
    r_hat: DVec3,
    u_hat: DVec3,
    d_hat: DVec3,
    /// Horizontal and vertical viewing angles in radians.
    h_angle: f64,
    v_angle: f64,
    width: f64,
    height: f64,
    /// `normal { }`: perturbs every camera ray.
    normal: Option<PreparedNormal>,
    mesh: Option<PreparedMeshCamera>,
    /// Focal blur: lens radius and the distance of the plane in focus.
    pub blur: Option<FocalBlur>,
}

/// Focal-blur settings (`aperture`, `blur_samples`, `confidence`,
/// `variance`) with the focal plane as a distance along the view direction.
#[derive(Clone, Debug)]
pub struct FocalBlur {
    pub aperture: f64,
    pub focal_distance: f64,
    pub min_samples: u32,
    pub max_samples: u32,
    pub confidence: f64,
    pub variance: f64,
    /// The lens point of each sample number, `0..max_samples`, in the
    /// unit disc (`focal_blur::lens_points`).
    pub lens: Vec<DVec2>,
    /// The normal quantile of `confidence` (`focal_blur::confidence_z`).
    pub z: f64,
    /// The stopping test's factors by sample count
    /// (`focal_blur::stop_factors`).
    pub stop_factors: Vec<(f64, f64)>,
}

impl PreparedCamera {
    pub fn new(c: &Camera, width: u32, height: u32, textures: &TextureContext) -> Self {
        let d_hat = c.direction.normalize_or_zero();
        let r_hat = c.right.normalize_or_zero();
        let u_hat = c.up.normalize_or_zero();
        let default_angle = || {
            // As for a perspective camera: the angle the right vector spans.
            2.0 * (0.5 * c.right.length()).atan2(c.direction.length())
        };
        let (h_angle, v_angle) = match c.kind {
            CameraKind::Spherical => {
                let h = c.angle.unwrap_or(360.0);
                (h.to_radians(), c.v_angle.unwrap_or(h * 0.5).to_radians())
            }
            CameraKind::UltraWideAngle => {
                let h = c.angle.map_or_else(default_angle, f64::to_radians);
                (h, h * c.up.length() / c.right.length().max(1e-12))
            }
            _ => {
                let h = c.angle.map_or_else(default_angle, f64::to_radians);
                (h, h)
            }
        };
        let focal_distance = (c.focal_point - c.location).dot(d_hat);
        let z = crate::focal_blur::confidence_z(c.confidence);
        let blur = (c.aperture > 0.0 && c.blur_samples.1 > 0).then(|| FocalBlur {
            aperture: c.aperture,
            focal_distance: if focal_distance > 1e-9 {
                focal_distance
            } else {
                1.0
            },
            min_samples: c.blur_samples.0.clamp(1, c.blur_samples.1),
            max_samples: c.blur_samples.1,
            confidence: c.confidence,
            variance: c.variance,
            lens: crate::focal_blur::lens_points(c.blur_samples.1),
            z,
            stop_factors: crate::focal_blur::stop_factors(z, c.blur_samples.1),
        });
        PreparedCamera {
            kind: c.kind,
            location: c.location,
            direction: c.direction,
            right: c.right,
            up: c.up,
            r_hat,
            u_hat,
            d_hat,
            h_angle,
            v_angle,
            width: width as f64,
            height: height as f64,
            normal: c.normal.as_ref().map(|n| PreparedNormal::new(n, textures)),
            mesh: c
                .mesh
                .as_ref()
                .map(|m| PreparedMeshCamera::new(m, c.location.z, c.direction.z)),
            blur,
        }
    }

    /// The ray through image position (`x`, `y`) in pixels, where (0, 0) is
    /// the top-left corner of the image and pixel centres are at `i + 0.5`.
    pub fn ray(&self, x: f64, y: f64) -> Option<Ray> {
        self.ray_through_lens(x, y, DVec2::ZERO)
    }

    /// Like `ray`, for a camera whose rays may start on a lens: `lens` is a
    /// point of the unit disc, scaled by the aperture. The ray still passes
    /// through the point in focus of the pinhole ray.
    pub fn ray_through_lens(&self, x: f64, y: f64, lens: DVec2) -> Option<Ray> {
        let mut ray = self.pinhole_ray(x, y)?;
        if let Some(n) = &self.normal {
            // POV-Ray evaluates the pattern at the image position, centred
            // and in [-½, ½]² whatever the image's aspect (measured with a
            // `spherical` normal), and bends the direction as a normal.
            let p = DVec3::new(x / self.width - 0.5, 0.5 - y / self.height, 0.0);
            let d = n.perturb(p, ray.dir);
            if d != DVec3::ZERO {
                ray.dir = d.normalize();
            }
        }
        if let Some(b) = &self.blur {
            if lens != DVec2::ZERO {
                let cos = ray.dir.dot(self.d_hat);
                if cos > 1e-9 {
                    let focus = ray.origin + ray.dir * (b.focal_distance / cos);
                    let offset = (self.r_hat * lens.x + self.u_hat * lens.y) * (b.aperture * 0.5);
                    let origin = ray.origin + offset;
                    ray = Ray::new(origin, (focus - origin).normalize());
                }
            }
        }
        Some(ray)
    }

    fn pinhole_ray(&self, px: f64, py: f64) -> Option<Ray> {
        let u = px / self.width;
        let v = py / self.height;
        let (x, y) = (u - 0.5, 0.5 - v);
        let frame = |a: f64, b: f64, c: f64| self.r_hat * a + self.u_hat * b + self.d_hat * c;
        let ray = |origin: DVec3, d: DVec3| {
            let len = d.length();
            (len > 0.0).then(|| Ray::new(origin, d / len))
        };
        match self.kind {
            CameraKind::Perspective => {
                ray(self.location, self.direction + self.right * x + self.up * y)
            }
            CameraKind::Orthographic => {
                ray(self.location + self.right * x + self.up * y, self.d_hat)
            }
            CameraKind::Fisheye => {
                let (mut x0, mut y0) = (2.0 * x, 2.0 * y);
                let (lx, ly) = (self.right.length(), self.up.length());
                if lx > ly {
                    x0 *= lx / ly;
                } else {
                    y0 *= ly / lx;
                }
                let r = x0.hypot(y0);
                if r > 1.0 {
                    return None;
                }
                let theta = r * self.h_angle * 0.5;
                let phi = y0.atan2(x0);
                ray(
                    self.location,
                    frame(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    ),
                )
            }
            CameraKind::UltraWideAngle => {
                let (a, b) = (x * self.h_angle, y * self.v_angle);
                ray(self.location, frame(a.sin(), b.sin(), a.cos() * b.cos()))
            }
            CameraKind::Omnimax => self.omnimax(x, y),
            CameraKind::Panoramic => {
                let (phi, theta) = (x * PI, y * PI);
                ray(
                    self.location,
                    self.right * (theta.cos() * phi.sin())
                        + self.up * theta.sin()
                        + self.direction * (theta.cos() * phi.cos()),
                )
            }
            CameraKind::Spherical => {
                let (phi, theta) = (x * self.h_angle, y * self.v_angle);
                ray(
                    self.location,
                    frame(
                        theta.cos() * phi.sin(),
                        theta.sin(),
                        theta.cos() * phi.cos(),
                    ),
                )
            }
            CameraKind::Cylinder(k) => {
                let vertical = k == 1 || k == 3;
                let moving = k >= 3;
                let (angle, along) = if vertical {
                    (x * self.h_angle, self.up * y)
                } else {
                    (y * self.h_angle, self.right * x)
                };
                let around = if vertical {
                    frame(angle.sin(), 0.0, angle.cos())
                } else {
                    frame(0.0, angle.sin(), angle.cos())
                };
                if moving {
                    ray(self.location + along, around)
                } else {
                    ray(self.location, around + along)
                }
            }
            CameraKind::Mesh => self.mesh.as_ref()?.ray(px, py, self.width, self.height),
        }
    }

    /// Omnimax (measured, docs/cameras.md): a fisheye whose polar angle is
    /// the odd quintic `OMNIMAX_POLAR` of the radius. With `X = 2x`,
    /// `Y = 2y`: a tall or square view uses `(X, Y·|U|/|R|)`; a wide one
    /// `(X·|R|/|U|, Y + c) / (1 + c)`, which puts the zenith at the top edge
    /// and 45° below the horizon at the bottom edge. Directions more than 45°
    /// below the horizon, and radii over 1, shoot no ray.
    fn omnimax(&self, x: f64, y: f64) -> Option<Ray> {
        let (lx, ly) = (self.right.length(), self.up.length());
        let (x0, y0) = (2.0 * x, 2.0 * y);
        let (u, w) = if lx > ly {
            let c = OMNIMAX_SHIFT;
            (x0 * lx / ly / (1.0 + c), (y0 + c) / (1.0 + c))
        } else {
            (x0, y0 * ly / lx)
        };
        let r = u.hypot(w);
        if r > 1.0 {
            return None;
        }
        let [a1, a3, a5] = OMNIMAX_POLAR;
        let r2 = r * r;
        let theta = r * (a1 + r2 * (a3 + r2 * a5));
        let phi = w.atan2(u);
        let (st, ct) = theta.sin_cos();
        let (up, right) = (st * phi.sin(), st * phi.cos());
        if up + ct < 0.0 {
            return None;
        }
        let d = self.r_hat * right + self.u_hat * up + self.d_hat * ct;
        Some(Ray::new(self.location, d.normalize()))
    }

    /// Where the camera stands (a mesh camera's rays start elsewhere).
    pub fn location(&self) -> DVec3 {
        self.location
    }

    /// How far camera rays reach: a mesh camera's `max distance`, if set.
    pub fn max_distance(&self) -> f64 {
        match &self.mesh {
            Some(m) if m.max_distance > 1e-9 => m.max_distance,
            _ => f64::INFINITY,
        }
    }

    /// Rays a mesh camera shoots per pixel (1 for other cameras).
    pub fn rays_per_pixel(&self) -> u32 {
        self.mesh.as_ref().map_or(1, |m| m.rays_per_pixel)
    }

    /// The `i`-th of several rays of a mesh camera for pixel (`px`, `py`).
    pub fn mesh_ray(&self, px: f64, py: f64, i: u32) -> Option<Ray> {
        self.mesh
            .as_ref()?
            .ray_n(px, py, self.width, self.height, i)
    }
}

/// A mesh camera: rays start on mesh faces (their centroids, or the point
/// with the pixel's uv coordinates) and leave along the face normals.
#[derive(Clone, Debug)]
struct PreparedMeshCamera {
    rays_per_pixel: u32,
    distribution: u32,
    max_distance: f64,
    smooth: bool,
    /// Offset of the origin along the normal (`location.z`).
    offset: f64,
    /// `direction.z < 0` shoots the rays against the normals.
    reverse: bool,
    meshes: Vec<Vec<MeshFaceCamera>>,
}

#[derive(Clone, Debug)]
struct MeshFaceCamera {
    v: [DVec3; 3],
    n: Option<[DVec3; 3]>,
    uv: Option<[DVec2; 3]>,
}

impl MeshFaceCamera {
    /// The face normal a mesh camera shoots along: `(v2 - v0) × (v1 - v0)`,
    /// measured (meshcam_macros.inc's faces, listed clockwise as seen from
    /// the camera, look forwards).
    fn normal(&self) -> DVec3 {
        (self.v[2] - self.v[0])
            .cross(self.v[1] - self.v[0])
            .normalize_or_zero()
    }
}

impl PreparedMeshCamera {
    fn new(m: &MeshCamera, offset: f64, dir_z: f64) -> Self {
        let meshes = m
            .meshes
            .iter()
            .map(|mesh| {
                mesh.faces
                    .iter()
                    .map(|f| {
                        let v = f.v.map(|i| mesh.vertices[i as usize]);
                        let n = f.n.map(|n| n.map(|i| mesh.normals[i as usize]));
                        let uv = f.uv.map(|uv| uv.map(|i| mesh.uvs[i as usize]));
                        MeshFaceCamera { v, n, uv }
                    })
                    .collect()
            })
            .collect();
        PreparedMeshCamera {
            rays_per_pixel: m.rays_per_pixel.max(1),
            distribution: m.distribution,
            max_distance: m.max_distance,
            smooth: m.smooth,
            offset,
            reverse: dir_z < -1e-9,
            meshes,
        }
    }

    fn ray(&self, px: f64, py: f64, w: f64, h: f64) -> Option<Ray> {
        self.ray_n(px, py, w, h, 0)
    }

    /// The `i`-th ray of the pixel at (`px`, `py`) by the distribution rules
    /// of POV-Ray's manual (section 3.4.2.2.3).
    fn ray_n(&self, px: f64, py: f64, w: f64, h: f64, i: u32) -> Option<Ray> {
        // POV-Ray picks the face one row up: row 0 and row 1 of the image
        // both show the first row of faces, and the last row of faces is
        // never used (measured with meshcam_macros.inc's cameras). As if
        // the row were `(int)(y - 1)`, truncated towards zero, with `y` at
        // the pixel centre.
        let py = py - 1.0;
        let (xi, yi) = (px.floor().max(0.0), py.trunc().max(0.0));
        let pixel = (yi * w + xi) as usize;
        let (wi, hi) = (w as usize, h as usize);
        let face = match self.distribution {
            0 => self.meshes.get(i as usize)?.get(pixel)?,
            1 => {
                let mut k = pixel + wi * hi * i as usize;
                let mut found = None;
                for m in &self.meshes {
                    if k < m.len() {
                        found = Some(&m[k]);
                        break;
                    }
                    k -= m.len();
                }
                found?
            }
            2 => {
                let n = self.meshes.len().max(1);
                let block = (wi / n).max(1);
                let which = (xi as usize / block).min(n - 1);
                // The face is `row · block + x` with the image column `x`,
                // not the column within the block: block k shows the faces
                // k rows further down (measured with 2 and 3 blocks).
                let local = yi as usize * block + xi as usize;
                self.meshes.get(which)?.get(local)?
            }
            // Distribution 3 maps the image to uv with the pixel centres
            // half a pixel up and left of ours: (0, 0) is the centre of the
            // top-left pixel (measured with meshcam_macros.inc's uv meshes).
            _ => return self.uv_ray((px - 0.5) / w, 1.0 - (py + 0.5) / h),
        };
        let centroid = (face.v[0] + face.v[1] + face.v[2]) / 3.0;
        let n = match (&face.n, self.smooth) {
            (Some(n), true) => ((n[0] + n[1] + n[2]) / 3.0).normalize_or_zero(),
            _ => face.normal(),
        };
        self.ray_from(centroid, n)
    }

    /// Distribution 3: the face of the first mesh whose uv triangle holds
    /// (`u`, `v`), and the point there.
    fn uv_ray(&self, u: f64, v: f64) -> Option<Ray> {
        let p = DVec2::new(u, v);
        for f in self.meshes.first()? {
            let Some(t) = f.uv else { continue };
            let e1 = t[1] - t[0];
            let e2 = t[2] - t[0];
            let det = e1.perp_dot(e2);
            if det.abs() < 1e-15 {
                continue;
            }
            let q = p - t[0];
            let b1 = q.perp_dot(e2) / det;
            let b2 = e1.perp_dot(q) / det;
            let b0 = 1.0 - b1 - b2;
            if b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9 {
                continue;
            }
            let point = f.v[0] * b0 + f.v[1] * b1 + f.v[2] * b2;
            let n = match (&f.n, self.smooth) {
                (Some(n), true) => (n[0] * b0 + n[1] * b1 + n[2] * b2).normalize_or_zero(),
                _ => f.normal(),
            };
            return self.ray_from(point, n);
        }
        None
    }

    fn ray_from(&self, point: DVec3, n: DVec3) -> Option<Ray> {
        if n == DVec3::ZERO {
            return None;
        }
        let dir = if self.reverse { -n } else { n };
        Some(Ray::new(point + n * self.offset, dir))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(kind: CameraKind, right: DVec3, up: DVec3, w: u32, h: u32) -> PreparedCamera {
        let c = Camera {
            kind,
            right,
            up,
            ..Default::default()
        };
        PreparedCamera::new(&c, w, h, &TextureContext::default())
    }

    /// Elevation of a ray above the right/direction plane, in degrees.
    fn elevation(r: &Ray) -> f64 {
        r.dir.y.asin().to_degrees()
    }

    #[test]
    fn omnimax_wide_view_spans_zenith_to_45_below() {
        let cam = camera(
            CameraKind::Omnimax,
            DVec3::X * 4.0 / 3.0,
            DVec3::Y,
            400,
            300,
        );
        // The image's vertical centre line, top edge to bottom edge.
        let top = cam.ray(200.0, 0.0).unwrap();
        let bottom = cam.ray(200.0, 300.0).unwrap();
        assert!((elevation(&top) - 90.0).abs() < 0.2, "{top:?}");
        assert!((elevation(&bottom) + 45.0).abs() < 0.01, "{bottom:?}");
        // The straight-ahead ray lies below the image centre.
        let centre = cam.ray(200.0, 150.0).unwrap();
        assert!(elevation(&centre) > 10.0);
        // The bottom corners are more than 45° down: no ray.
        assert!(cam.ray(1.0, 299.0).is_none());
    }

    #[test]
    fn omnimax_square_view_is_cut_45_below_the_horizon() {
        let cam = camera(CameraKind::Omnimax, DVec3::X, DVec3::Y, 200, 200);
        let centre = cam.ray(100.0, 100.0).unwrap();
        assert!((centre.dir - DVec3::Z).length() < 1e-12);
        // Straight down from the centre, rays stop at 45° below.
        let mut lowest = 0.0f64;
        for row in 100..200 {
            if let Some(r) = cam.ray(100.0, row as f64 + 0.5) {
                lowest = lowest.min(elevation(&r));
            }
        }
        assert!((-45.0..-44.0).contains(&lowest), "{lowest}");
        // Right edge: the polar angle is about 90° at the rim; where it
        // passes 90° (r = 1 exactly) the ray points backwards and, being
        // below the 45° cut, is dropped.
        let rim = cam.ray(199.5, 100.0).unwrap();
        assert!(rim.dir.z > 0.0 && rim.dir.z < 0.01, "{rim:?}");
        assert!(cam.ray(200.0, 100.0).is_none());
    }

    /// A mesh of one face per cell of a `w`×`h` grid, face `k` centred at
    /// x = k, listed clockwise as seen from -z (so it shoots towards +z).
    fn grid_mesh(faces: usize) -> scene::Mesh {
        let mut m = scene::Mesh::default();
        for k in 0..faces {
            let c = DVec3::new(k as f64, 0.0, 0.0);
            let base = m.vertices.len() as u32;
            m.vertices.push(c + DVec3::new(0.0, 0.2, 0.0));
            m.vertices.push(c + DVec3::new(0.1, -0.1, 0.0));
            m.vertices.push(c + DVec3::new(-0.1, -0.1, 0.0));
            m.faces.push(scene::MeshFace {
                v: [base, base + 1, base + 2],
                ..Default::default()
            });
        }
        m
    }

    fn mesh_camera(distribution: u32, meshes: Vec<scene::Mesh>, w: u32, h: u32) -> PreparedCamera {
        let c = Camera {
            kind: CameraKind::Mesh,
            mesh: Some(MeshCamera {
                rays_per_pixel: 1,
                distribution,
                meshes,
                ..Default::default()
            }),
            ..Default::default()
        };
        PreparedCamera::new(&c, w, h, &TextureContext::default())
    }

    /// Which face (by its x) the pixel's ray starts on.
    fn face_of(cam: &PreparedCamera, x: u32, y: u32) -> Option<f64> {
        cam.ray(x as f64 + 0.5, y as f64 + 0.5).map(|r| {
            assert!((r.dir - DVec3::Z).length() < 1e-12, "{r:?}");
            r.origin.x.round()
        })
    }

    #[test]
    fn mesh_camera_rows_are_one_up_as_in_povray() {
        // 3x3 image, 9 faces: rows 0 and 1 show face row 0, row 2 face row 1.
        let cam = mesh_camera(0, vec![grid_mesh(9)], 3, 3);
        assert_eq!(face_of(&cam, 1, 0), Some(1.0));
        assert_eq!(face_of(&cam, 1, 1), Some(1.0));
        assert_eq!(face_of(&cam, 2, 2), Some(5.0));
    }

    #[test]
    fn mesh_camera_blocks_index_by_image_column() {
        // Distribution 2, 4x2 image, two meshes: block k shows the faces k
        // rows further down (the face is row * block + image column).
        let cam = mesh_camera(2, vec![grid_mesh(8), grid_mesh(8)], 4, 2);
        assert_eq!(face_of(&cam, 0, 0), Some(0.0));
        assert_eq!(face_of(&cam, 3, 0), Some(3.0));
        assert_eq!(face_of(&cam, 3, 1), Some(3.0));
        // Distribution 1: the faces of both meshes in one list.
        let cam = mesh_camera(1, vec![grid_mesh(2), grid_mesh(8)], 2, 2);
        assert_eq!(face_of(&cam, 1, 0), Some(1.0));
        assert_eq!(face_of(&cam, 0, 1), Some(0.0));
        // Past the last face there is no ray.
        let cam = mesh_camera(0, vec![grid_mesh(3)], 2, 3);
        assert_eq!(face_of(&cam, 1, 2), None);
    }
}
