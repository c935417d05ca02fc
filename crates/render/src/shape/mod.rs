//! Primitive shapes in object space, one file per POV-Ray primitive, and the
//! flat `Primitive` enum that dispatches to them without dynamic calls.
//!
//! Preconditions shared by every routine here: the ray is in the shape's
//! own (object) space, with a direction of any non-zero length; `t` is the
//! parameter of that ray, which `geometry` keeps equal to the world-space
//! distance. Hits are reported with `t_min < t < t_max` only.

pub mod blob;
pub mod box_shape;
pub mod cone;
pub mod cylinder;
pub mod disc;
pub mod height_field;
pub mod isosurface;
pub mod julia;
pub mod lathe;
pub mod mesh;
pub mod ovus;
pub mod plane;
pub mod poly;
pub mod polygon;
pub mod polyhedron;
pub mod prism;
pub mod roots;
pub mod sor;
pub mod sphere;
pub mod sphere_sweep;
pub mod spline;
pub mod superellipsoid;
pub mod tessellate;
pub mod text;
pub mod torus;
pub mod triangle;

use glam::{DMat3, DVec2, DVec3};

use crate::math::{Aabb, Ray};
pub use blob::Blob;
pub use box_shape::BoxShape;
pub use cone::Cone;
pub use cylinder::Cylinder;
pub use disc::Disc;
pub use height_field::HeightField;
pub use isosurface::Isosurface;
pub use julia::Julia;
pub use lathe::Lathe;
pub use mesh::MeshShape;
pub use ovus::{Lemon, Ovus};
pub use plane::Plane;
pub use poly::Poly;
pub use polygon::Polygon;
pub use polyhedron::Polyhedron;
pub use prism::Prism;
pub use sor::Sor;
pub use sphere::Sphere;
pub use sphere_sweep::SphereSweep;
pub use superellipsoid::Superellipsoid;
pub use text::Text;
pub use torus::Torus;
pub use triangle::{SmoothTriangle, Triangle};

/// One ray-surface crossing in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalHit {
    pub t: f64,
    /// Object-space normal pointing out of the shape, of any non-zero length.
    pub normal: DVec3,
    pub uv: DVec2,
    /// Which face of a mesh was hit (for per-face textures); 0 otherwise.
    pub face: u32,
}

/// The nearest crossing a shape's `intersect` offers.
#[inline]
fn nearest_of(intersect: impl FnOnce(&mut NearestHit)) -> Option<LocalHit> {
    let mut sink = NearestHit::default();
    intersect(&mut sink);
    sink.0
}

impl LocalHit {
    pub fn new(t: f64, normal: DVec3, uv: DVec2) -> Self {
        LocalHit {
            t,
            normal,
            uv,
            face: 0,
        }
    }
}

/// Where a shape reports its crossings: every one (a `Vec`, for CSG and
/// inside tests) or only the nearest ([`NearestHit`], the common query). A
/// shape offers each crossing's `t` first and builds the hit (normal, uv)
/// only when the sink keeps it.
pub trait HitSink {
    fn offer(&mut self, t: f64, hit: impl FnOnce() -> LocalHit);
}

impl HitSink for Vec<LocalHit> {
    #[inline]
    fn offer(&mut self, _t: f64, hit: impl FnOnce() -> LocalHit) {
        self.push(hit());
    }
}

/// Keeps the nearest crossing offered, the first of equal ones: the same
/// hit as taking the minimum of the full list.
#[derive(Default)]
pub struct NearestHit(pub Option<LocalHit>);

impl HitSink for NearestHit {
    #[inline]
    fn offer(&mut self, t: f64, hit: impl FnOnce() -> LocalHit) {
        if self
            .0
            .as_ref()
            .is_none_or(|best| t.total_cmp(&best.t).is_lt())
        {
            self.0 = Some(hit());
        }
    }
}

#[derive(Clone, Debug)]
pub enum Primitive {
    Sphere(Sphere),
    Plane(Plane),
    Box(BoxShape),
    Cylinder(Cylinder),
    Cone(Box<Cone>),
    Torus(Torus),
    Disc(Box<Disc>),
    Triangle(Box<Triangle>),
    SmoothTriangle(Box<SmoothTriangle>),
    Polygon(Box<Polygon>),
    Mesh(Box<MeshShape>),
    Lathe(Box<Lathe>),
    Prism(Box<Prism>),
    Sor(Box<Sor>),
    Superellipsoid(Box<Superellipsoid>),
    Blob(Box<Blob>),
    HeightField(Box<HeightField>),
    Isosurface(Box<Isosurface>),
    Poly(Box<Poly>),
    Julia(Box<Julia>),
    SphereSweep(Box<SphereSweep>),
    Text(Box<Text>),
    Ovus(Box<Ovus>),
    Lemon(Box<Lemon>),
    /// An intersection of bare planes (built by the geometry, not by
    /// `from_scene`).
    Polyhedron(Box<Polyhedron>),
    /// Degenerate or unsupported shapes: never hit, never inside.
    Empty,
}

impl Primitive {
    /// The primitive for a non-CSG scene shape; `None` for CSG nodes.
    pub fn from_scene(shape: &scene::Shape) -> Option<Primitive> {
        use scene::Shape as S;
        Some(match shape {
            S::Sphere { center, radius } => {
                if *radius > 0.0 {
                    Primitive::Sphere(Sphere {
                        center: *center,
                        radius: *radius,
                    })
                } else {
                    Primitive::Empty
                }
            }
            S::Plane { normal, distance } => Primitive::Plane(Plane::new(*normal, *distance)),
            S::Box { corner1, corner2 } => Primitive::Box(BoxShape::new(*corner1, *corner2)),
            S::Cylinder {
                base,
                cap,
                radius,
                open,
            } => Cylinder::new(*base, *cap, *radius, *open)
                .map_or(Primitive::Empty, Primitive::Cylinder),
            S::Cone {
                base,
                base_radius,
                cap,
                cap_radius,
                open,
            } => Cone::new(*base, *base_radius, *cap, *cap_radius, *open)
                .map_or(Primitive::Empty, |c| Primitive::Cone(Box::new(c))),
            S::Torus { major, minor } => Primitive::Torus(Torus {
                major: *major,
                minor: *minor,
            }),
            S::Disc {
                center,
                normal,
                radius,
                hole_radius,
            } => Primitive::Disc(Box::new(Disc::new(*center, *normal, *radius, *hole_radius))),
            S::Triangle { p } => Primitive::Triangle(Box::new(Triangle { p: *p })),
            S::SmoothTriangle { p, n } => {
                Primitive::SmoothTriangle(Box::new(SmoothTriangle { p: *p, n: **n }))
            }
            S::Polygon { points } => {
                Polygon::new(points).map_or(Primitive::Empty, |p| Primitive::Polygon(Box::new(p)))
            }
            S::Mesh(m) => Primitive::Mesh(Box::new(MeshShape::new(m))),
            S::Lathe(l) => boxed(Lathe::new(l.spline, &l.points), Primitive::Lathe),
            S::Prism(p) => boxed(Prism::new(p), Primitive::Prism),
            S::Sor(s) => boxed(Sor::new(&s.points, s.open), Primitive::Sor),
            S::Superellipsoid { e, n } => {
                boxed(Superellipsoid::new(*e, *n), Primitive::Superellipsoid)
            }
            S::Blob(b) => boxed(Blob::new(b), Primitive::Blob),
            S::HeightField(h) => boxed(HeightField::new(h), Primitive::HeightField),
            S::Isosurface(i) => Primitive::Isosurface(Box::new(Isosurface::new(i))),
            S::Poly(p) => boxed(Poly::new(p.order, &p.coefficients), Primitive::Poly),
            S::JuliaFractal(j) => boxed(Julia::new(j), Primitive::Julia),
            S::SphereSweep(s) => boxed(SphereSweep::new(s), Primitive::SphereSweep),
            S::Text(t) => boxed(Text::new(t), Primitive::Text),
            S::BicubicPatch(b) => mesh(&tessellate::bicubic_mesh(b)),
            S::Parametric(p) => mesh(&tessellate::parametric_mesh(p)),
            S::Unsupported(_) => Primitive::Empty,
            S::Ovus {
                bottom_radius,
                top_radius,
            } => boxed(Ovus::new(*bottom_radius, *top_radius), Primitive::Ovus),
            S::Lemon(l) => boxed(Lemon::new(l), Primitive::Lemon),
            S::Union(_) | S::Merge(_) | S::Intersection(_) | S::Difference(_) => return None,
        })
    }

    /// Appends every crossing in `(t_min, t_max)` to `out`, in no particular
    /// order.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        match self {
            Primitive::Sphere(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Plane(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Box(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Cylinder(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Cone(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Torus(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Disc(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Triangle(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::SmoothTriangle(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Polygon(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Mesh(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Lathe(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Prism(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Sor(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Superellipsoid(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Blob(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::HeightField(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Isosurface(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Poly(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Julia(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::SphereSweep(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Text(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Ovus(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Lemon(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Polyhedron(s) => s.intersect(ray, t_min, t_max, out),
            Primitive::Empty => {}
        }
    }

    /// The nearest crossing in `(t_min, t_max)`. `scratch` is a reusable
    /// buffer; it is left as it was found.
    pub fn nearest(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        scratch: &mut Vec<LocalHit>,
    ) -> Option<LocalHit> {
        match self {
            Primitive::Mesh(m) => return m.nearest(ray, t_min, t_max),
            Primitive::HeightField(m) => return m.nearest(ray, t_min, t_max),
            Primitive::Sphere(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Plane(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Box(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Julia(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Lathe(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Polyhedron(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Prism(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Text(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Isosurface(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Blob(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Sor(s) => return s.nearest(ray, t_min, t_max),
            Primitive::Cylinder(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            Primitive::Cone(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            Primitive::Disc(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            Primitive::Torus(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            Primitive::Triangle(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            Primitive::SmoothTriangle(s) => {
                return nearest_of(|h| s.intersect(ray, t_min, t_max, h))
            }
            Primitive::Polygon(s) => return nearest_of(|h| s.intersect(ray, t_min, t_max, h)),
            _ => {}
        }
        let start = scratch.len();
        self.intersect(ray, t_min, t_max, scratch);
        let best = scratch[start..]
            .iter()
            .copied()
            .min_by(|a, b| a.t.total_cmp(&b.t));
        scratch.truncate(start);
        best
    }

    /// Whether the ray crosses the surface in `(t_min, t_max)`: `nearest`
    /// finds a hit exactly then. Shapes whose normals are dear find out
    /// without one.
    pub fn crosses(&self, ray: &Ray, t_min: f64, t_max: f64, scratch: &mut Vec<LocalHit>) -> bool {
        match self {
            Primitive::Isosurface(s) => s.crosses(ray, t_min, t_max),
            Primitive::Blob(s) => s.crosses(ray, t_min, t_max),
            Primitive::Julia(s) => s.crosses(ray, t_min, t_max),
            Primitive::Prism(s) => s.crosses(ray, t_min, t_max),
            _ => self.nearest(ray, t_min, t_max, scratch).is_some(),
        }
    }

    /// Whether an object-space point is inside the solid. Flat shapes
    /// (triangles, polygons, meshes without `inside_vector`) never are.
    pub fn inside(&self, p: DVec3) -> bool {
        match self {
            Primitive::Sphere(s) => s.inside(p),
            Primitive::Plane(s) => s.inside(p),
            Primitive::Box(s) => s.inside(p),
            Primitive::Cylinder(s) => s.inside(p),
            Primitive::Cone(s) => s.inside(p),
            Primitive::Torus(s) => s.inside(p),
            Primitive::Disc(s) => s.inside(p),
            Primitive::Mesh(s) => s.inside(p),
            Primitive::Lathe(s) => s.inside(p),
            Primitive::Prism(s) => s.inside(p),
            Primitive::Sor(s) => s.inside(p),
            Primitive::Superellipsoid(s) => s.inside(p),
            Primitive::Blob(s) => s.inside(p),
            Primitive::HeightField(s) => s.inside(p),
            Primitive::Isosurface(s) => s.inside(p),
            Primitive::Poly(s) => s.inside(p),
            Primitive::Julia(s) => s.inside(p),
            Primitive::SphereSweep(s) => s.inside(p),
            Primitive::Text(s) => s.inside(p),
            Primitive::Ovus(s) => s.inside(p),
            Primitive::Lemon(s) => s.inside(p),
            Primitive::Polyhedron(s) => s.inside(p),
            Primitive::Triangle(_)
            | Primitive::SmoothTriangle(_)
            | Primitive::Polygon(_)
            | Primitive::Empty => false,
        }
    }

    /// The shape as the quadric `p·(A p) + b·p + c`, negative inside, where
    /// it is one (planes, spheres, order-2 polynomials): for bounding CSG
    /// (`accel::bounds`).
    pub fn quadric(&self) -> Option<(DMat3, DVec3, f64)> {
        match self {
            Primitive::Plane(p) => Some((DMat3::ZERO, p.normal, -p.distance)),
            Primitive::Sphere(s) => Some((
                DMat3::IDENTITY,
                -2.0 * s.center,
                s.center.length_squared() - s.radius * s.radius,
            )),
            Primitive::Poly(p) => p.quadric().map(|q| (q.a, q.b, q.c)),
            _ => None,
        }
    }

    /// Object-space bounds; `None` when unbounded. An empty box means the
    /// shape has no surface at all.
    pub fn bounds(&self) -> Option<Aabb> {
        Some(match self {
            Primitive::Sphere(s) => s.bounds(),
            Primitive::Plane(_) => return None,
            Primitive::Box(s) => s.bounds(),
            Primitive::Cylinder(s) => s.bounds(),
            Primitive::Cone(s) => s.bounds(),
            Primitive::Torus(s) => s.bounds(),
            Primitive::Disc(s) => s.bounds(),
            Primitive::Triangle(s) => s.bounds(),
            Primitive::SmoothTriangle(s) => s.bounds(),
            Primitive::Polygon(s) => s.bounds(),
            Primitive::Mesh(s) => s.bounds(),
            Primitive::Lathe(s) => s.bounds(),
            Primitive::Prism(s) => s.bounds(),
            Primitive::Sor(s) => s.bounds(),
            Primitive::Superellipsoid(s) => s.bounds(),
            Primitive::Blob(s) => s.bounds(),
            Primitive::HeightField(s) => s.bounds(),
            Primitive::Isosurface(s) => s.bounds(),
            Primitive::Julia(s) => s.bounds(),
            Primitive::SphereSweep(s) => s.bounds(),
            Primitive::Text(s) => s.bounds(),
            Primitive::Ovus(s) => s.bounds(),
            Primitive::Lemon(s) => s.bounds(),
            Primitive::Polyhedron(s) => s.bounds(),
            Primitive::Poly(s) => return s.bounds(),
            Primitive::Empty => Aabb::EMPTY,
        })
    }
}

/// A mesh primitive, or `Empty` when no face is left.
fn mesh(m: &scene::Mesh) -> Primitive {
    if m.faces.is_empty() {
        Primitive::Empty
    } else {
        Primitive::Mesh(Box::new(MeshShape::new(m)))
    }
}

/// A boxed primitive, or `Empty` for a degenerate shape.
fn boxed<T>(shape: Option<T>, wrap: impl FnOnce(Box<T>) -> Primitive) -> Primitive {
    shape.map_or(Primitive::Empty, |s| wrap(Box::new(s)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Lcg;
    use scene::Shape as S;

    fn solids() -> Vec<(&'static str, Primitive)> {
        let v = DVec3::new;
        [
            (
                "sphere",
                S::Sphere {
                    center: v(0.5, -0.2, 0.1),
                    radius: 1.3,
                },
            ),
            (
                "box",
                S::Box {
                    corner1: v(1.0, -1.0, 0.5),
                    corner2: v(-0.5, 0.7, -1.2),
                },
            ),
            (
                "cylinder",
                S::Cylinder {
                    base: v(0.2, -1.0, 0.0),
                    cap: v(-0.3, 1.0, 0.4),
                    radius: 0.6,
                    open: false,
                },
            ),
            (
                "cone",
                S::Cone {
                    base: v(0.0, -1.0, 0.0),
                    base_radius: 1.0,
                    cap: v(0.2, 1.0, 0.1),
                    cap_radius: 0.3,
                    open: false,
                },
            ),
            (
                "pointed cone",
                S::Cone {
                    base: v(0.0, -1.0, 0.0),
                    base_radius: 0.0,
                    cap: v(0.0, 1.0, 0.5),
                    cap_radius: 0.8,
                    open: false,
                },
            ),
            (
                "torus",
                S::Torus {
                    major: 1.0,
                    minor: 0.35,
                },
            ),
            (
                "fat torus",
                S::Torus {
                    major: 0.5,
                    minor: 0.45,
                },
            ),
            (
                "linear lathe",
                S::Lathe(Box::new(scene::Lathe {
                    spline: scene::SplineKind::Linear,
                    points: pts(&[
                        (0.5, -1.0),
                        (1.0, -0.5),
                        (1.2, 0.5),
                        (0.3, 1.0),
                        (0.5, -1.0),
                    ]),
                })),
            ),
            (
                "cubic lathe",
                S::Lathe(Box::new(scene::Lathe {
                    spline: scene::SplineKind::Cubic,
                    points: pts(&[
                        (0.3, 1.0),
                        (0.5, -1.0),
                        (1.0, -0.5),
                        (1.2, 0.5),
                        (0.3, 1.0),
                        (0.5, -1.0),
                        (1.0, -0.5),
                    ]),
                })),
            ),
            (
                "linear prism with a hole",
                S::Prism(Box::new(scene::Prism {
                    spline: scene::SplineKind::Linear,
                    conic: false,
                    height1: -0.5,
                    height2: 0.8,
                    points: pts(&[
                        (-1.0, -1.0),
                        (1.0, -1.0),
                        (0.5, 1.0),
                        (-1.0, 1.0),
                        (-1.0, -1.0),
                        (-0.3, -0.3),
                        (0.3, -0.3),
                        (0.3, 0.3),
                        (-0.3, 0.3),
                    ]),
                    open: false,
                })),
            ),
            (
                "cubic prism",
                S::Prism(Box::new(scene::Prism {
                    spline: scene::SplineKind::Cubic,
                    conic: false,
                    height1: -0.5,
                    height2: 0.7,
                    points: pts(&[
                        (-1.0, 1.0),
                        (-0.8, -0.8),
                        (0.9, -0.7),
                        (0.8, 0.9),
                        (-0.7, 0.8),
                        (-0.8, -0.8),
                        (0.9, -0.7),
                    ]),
                    open: false,
                })),
            ),
            (
                "bezier conic prism",
                S::Prism(Box::new(scene::Prism {
                    spline: scene::SplineKind::Bezier,
                    conic: true,
                    height1: 0.2,
                    height2: 1.0,
                    points: pts(&[
                        (-1.0, 0.0),
                        (-1.0, 1.5),
                        (1.0, 1.5),
                        (1.0, 0.0),
                        (1.0, 0.0),
                        (1.0, -1.0),
                        (-1.0, -1.0),
                        (-1.0, 0.0),
                    ]),
                    open: false,
                })),
            ),
            (
                "sor",
                S::Sor(Box::new(scene::Sor {
                    points: pts(&[
                        (0.0, -1.5),
                        (0.6, -1.0),
                        (1.0, -0.3),
                        (0.4, 0.4),
                        (0.7, 1.0),
                        (0.9, 1.4),
                    ]),
                    open: false,
                })),
            ),
            ("superellipsoid", S::Superellipsoid { e: 0.4, n: 0.7 }),
            (
                "ovus",
                S::Ovus {
                    bottom_radius: 1.0,
                    top_radius: 0.6,
                },
            ),
            (
                "wide ovus",
                S::Ovus {
                    bottom_radius: 0.6,
                    top_radius: 1.0,
                },
            ),
            (
                "lemon",
                S::Lemon(Box::new(scene::Lemon {
                    base: v(0.0, -1.0, 0.2),
                    base_radius: 0.3,
                    cap: v(0.3, 1.0, 0.0),
                    cap_radius: 0.1,
                    inner_radius: 1.4,
                    open: false,
                })),
            ),
            (
                "blob",
                S::Blob(Box::new(scene::Blob {
                    threshold: 0.5,
                    components: vec![
                        blob_part(v(0.0, 0.0, 0.0), v(0.0, 0.0, 0.0), 1.0),
                        blob_part(v(0.8, 0.2, 0.0), v(0.8, 0.2, 0.0), 0.8),
                        blob_part(v(-0.5, -0.5, 0.2), v(0.5, -0.8, 0.4), 0.5),
                    ],
                    textures: Vec::new(),
                })),
            ),
            (
                "linear sphere sweep",
                S::SphereSweep(Box::new(scene::SphereSweep {
                    kind: scene::SweepKind::Linear,
                    spheres: vec![
                        (v(-1.0, 0.0, 0.0), 0.5),
                        (v(0.0, 0.8, 0.2), 0.2),
                        (v(1.0, 0.0, -0.3), 0.6),
                    ],
                    tolerance: 1e-6,
                })),
            ),
            (
                "b_spline sphere sweep",
                S::SphereSweep(Box::new(scene::SphereSweep {
                    kind: scene::SweepKind::BSpline,
                    spheres: vec![
                        (v(-1.5, 0.0, 0.0), 0.3),
                        (v(-0.5, 1.0, 0.0), 0.4),
                        (v(0.5, -1.0, 0.5), 0.2),
                        (v(1.5, 0.5, 0.0), 0.5),
                        (v(1.0, 1.0, 1.0), 0.3),
                    ],
                    tolerance: 1e-6,
                })),
            ),
            (
                "isosurface",
                S::Isosurface(Box::new(scene::Isosurface {
                    function: ball_function(0.8),
                    contained_by: scene::ContainedBy::Box {
                        corner1: v(-1.0, -1.0, -0.5),
                        corner2: v(1.0, 1.0, 1.0),
                    },
                    threshold: 0.0,
                    accuracy: 1e-7,
                    max_gradient: 2.1,
                    evaluate: None,
                    open: false,
                    max_trace: 1,
                    all_intersections: true,
                })),
            ),
        ]
        .into_iter()
        .map(|(name, s)| (name, Primitive::from_scene(&s).unwrap()))
        .collect()
    }

    /// x² + y² + z² - r², as the front end would compile it.
    fn ball_function(r2: f64) -> scene::function::Function {
        use scene::function::Op;
        let sq = |i| [Op::Arg(i), Op::Arg(i), Op::Mul];
        let mut code: Vec<Op> = sq(0).into();
        code.extend(sq(1));
        code.push(Op::Add);
        code.extend(sq(2));
        code.extend([Op::Add, Op::Const(r2), Op::Sub]);
        scene::function::Function::new(vec!["x".into(), "y".into(), "z".into()], code, 3)
    }

    fn pts(p: &[(f64, f64)]) -> Vec<DVec2> {
        p.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    fn blob_part(a: DVec3, b: DVec3, radius: f64) -> scene::BlobComponent {
        scene::BlobComponent {
            a,
            b,
            radius,
            strength: 1.0,
            blob_from_component: glam::DAffine3::IDENTITY,
        }
    }

    fn all_hits(p: &Primitive, ray: &Ray) -> Vec<LocalHit> {
        let mut hits = Vec::new();
        p.intersect(ray, 0.0, f64::INFINITY, &mut hits);
        hits.sort_by(|a, b| a.t.total_cmp(&b.t));
        hits
    }

    /// Random rays from outside: at points along each ray, `inside` must
    /// equal the parity of the crossings before them.
    #[test]
    fn inside_agrees_with_crossing_parity() {
        let mut rng = Lcg(11);
        for (name, p) in solids() {
            for _ in 0..2000 {
                let origin = rng.unit() * 5.0;
                let target = rng.vec(-1.0, 1.0);
                let ray = Ray::new(origin, (target - origin).normalize());
                let hits = all_hits(&p, &ray);
                assert!(
                    hits.len().is_multiple_of(2),
                    "{name}: odd crossing count {hits:?}"
                );
                for _ in 0..10 {
                    let s = rng.range(0.0, 10.0);
                    if hits.iter().any(|h| (h.t - s).abs() < 1e-7) {
                        continue;
                    }
                    let before = hits.iter().filter(|h| h.t < s).count();
                    assert_eq!(
                        p.inside(ray.at(s)),
                        before % 2 == 1,
                        "{name}: parity at {s} on {ray:?}, hits {hits:?}"
                    );
                }
            }
        }
    }

    /// `nearest` gives the hit that `intersect` lists with the least `t`
    /// (the first of equal ones), bit for bit, whatever the window:
    /// shapes that search near to far or skip parts must not change it;
    /// and `crosses` says whether there is one.
    #[test]
    fn nearest_is_the_least_of_all_hits() {
        let mut rng = Lcg(13);
        let mut open_sor = solids();
        open_sor.push((
            "open sor",
            Primitive::from_scene(&S::Sor(Box::new(scene::Sor {
                points: pts(&[(0.0, -0.2), (0.8, 0.0), (0.4, 0.8), (0.8, 1.6), (0.5, 2.0)]),
                open: true,
            })))
            .unwrap(),
        ));
        for (name, p) in open_sor {
            for i in 0..3000 {
                let origin = rng.unit() * 5.0;
                let target = rng.vec(-1.0, 1.0);
                // Some rays start inside, some leave from a surface.
                let (origin, dir) = match i % 4 {
                    0 => (origin, target - origin),
                    1 => (target, origin - target),
                    2 => (origin, DVec3::new(0.0, target.y - origin.y, 0.0)),
                    _ => (
                        origin,
                        DVec3::new(target.x - origin.x, 0.0, target.z - origin.z),
                    ),
                };
                let ray = Ray::new(origin, dir);
                let t_min = if i % 2 == 0 { 0.0 } else { rng.range(0.0, 6.0) };
                let t_max = if i % 5 == 0 {
                    rng.range(t_min, 8.0)
                } else {
                    f64::INFINITY
                };
                let mut all = Vec::new();
                p.intersect(&ray, t_min, t_max, &mut all);
                let least = all.iter().copied().min_by(|a, b| a.t.total_cmp(&b.t));
                let near = p.nearest(&ray, t_min, t_max, &mut Vec::new());
                // Spheres and boxes leave uv to the hit that is shaded.
                let key = |h: Option<LocalHit>| {
                    h.map(|h| match p {
                        Primitive::Sphere(_) | Primitive::Box(_) => {
                            (h.t, h.normal, DVec2::ZERO, h.face)
                        }
                        _ => (h.t, h.normal, h.uv, h.face),
                    })
                };
                assert_eq!(
                    key(near),
                    key(least),
                    "{name}: {ray:?} in ({t_min}, {t_max})"
                );
                assert_eq!(
                    p.crosses(&ray, t_min, t_max, &mut Vec::new()),
                    near.is_some(),
                    "{name} crosses: {ray:?} in ({t_min}, {t_max})"
                );
            }
        }
    }

    /// Every hit lies on the surface, with its normal pointing out: just
    /// behind it is inside, just in front outside.
    #[test]
    fn hits_lie_on_the_surface_with_outward_normals() {
        let mut rng = Lcg(12);
        for (name, p) in solids() {
            let mut count = 0;
            for _ in 0..3000 {
                let origin = rng.unit() * 4.0;
                let target = rng.vec(-1.0, 1.0);
                // Object-space rays need not be unit length.
                let ray = Ray::new(origin, (target - origin) * rng.range(0.1, 3.0));
                for h in all_hits(&p, &ray) {
                    let q = ray.at(h.t);
                    let n = h.normal.normalize();
                    assert!((n.length() - 1.0).abs() < 1e-12);
                    let eps = 1e-6;
                    // Skip edges and corners, where the side test is ambiguous.
                    let e = 1e-4;
                    let clean = p.inside(q - n * e) && !p.inside(q + n * e);
                    if clean || near_edge(&p, q) {
                        count += 1;
                        continue;
                    }
                    panic!(
                        "{name}: bad hit {h:?} at {q} ({} {})",
                        p.inside(q - n * eps),
                        p.inside(q + n * eps)
                    );
                }
            }
            assert!(count > 500, "{name}: only {count} hits");
        }
    }

    fn near_edge(p: &Primitive, q: DVec3) -> bool {
        // A point is near an edge when a small ball around it is cut by more
        // than one face: probe along the axes.
        let e = 2e-4;
        let probes = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            -DVec3::X,
            -DVec3::Y,
            -DVec3::Z,
        ];
        let inside = probes.iter().filter(|d| p.inside(q + **d * e)).count();
        !matches!(p, Primitive::Sphere(_) | Primitive::Torus(_)) && inside != 3
    }

    /// A ray aimed at a random surface point from outside reaches it (or a
    /// nearer surface point first).
    #[test]
    fn rays_aimed_at_surface_points_hit_them() {
        let mut rng = Lcg(13);
        for (name, p) in solids() {
            for _ in 0..2000 {
                // Find a surface point by shooting from the centre outwards.
                let b = p.bounds().unwrap();
                let from_inside = Ray::new(b.center(), rng.unit());
                if !p.inside(from_inside.origin) {
                    continue;
                }
                let Some(first) = all_hits(&p, &from_inside).first().copied() else {
                    panic!("{name}: no exit from inside");
                };
                let target = from_inside.at(first.t);
                let origin = target + rng.unit() * 6.0;
                let ray = Ray::new(origin, target - origin);
                let hits = all_hits(&p, &ray);
                // Isosurfaces are found to `accuracy` only, which a grazing
                // ray stretches along itself.
                let tol = if name == "isosurface" { 1e-4 } else { 1e-7 };
                assert!(
                    hits.iter().any(|h| (h.t - 1.0).abs() < tol)
                        || hits.first().is_some_and(|h| h.t < 1.0),
                    "{name}: missed {target} from {origin}: {hits:?}"
                );
            }
        }
    }

    /// uv on the front (-z) of a lathe and a sor, measured with `povray`
    /// (uv_mapping gradient x / y, orthographic, 400 px).
    #[test]
    fn lathe_and_sor_uv_match_povray() {
        let lathe = S::Lathe(Box::new(scene::Lathe {
            spline: scene::SplineKind::Linear,
            points: pts(&[(0.5, -0.5), (1.0, 0.0), (0.6, 1.5), (0.3, 2.0)]),
        }));
        let sor = S::Sor(Box::new(scene::Sor {
            points: pts(&[(0.2, -0.8), (0.5, -0.5), (1.0, 0.3), (0.6, 1.5), (0.5, 2.2)]),
            open: false,
        }));
        let cases: [(&S, &[(f64, f64, f64, f64)]); 2] = [
            (
                &lathe,
                &[
                    (0.0, -0.2, 0.75, 0.196),
                    (0.0, 0.5, 0.75, 0.443),
                    (0.0, 1.8, 0.75, 0.863),
                    (0.4, 0.5, 0.827, 0.443),
                ],
            ),
            (
                &sor,
                &[
                    (0.0, -0.2, 0.75, 0.184),
                    (0.0, 0.5, 0.75, 0.580),
                    (0.0, 1.4, 0.75, 0.957),
                    (0.4, 0.5, 0.816, 0.580),
                ],
            ),
        ];
        for (shape, points) in cases {
            let p = Primitive::from_scene(shape).unwrap();
            for &(x, y, u, v) in points {
                let ray = Ray::new(DVec3::new(x, y, -5.0), DVec3::Z);
                let h = all_hits(&p, &ray)[0];
                assert!(
                    (h.uv.x - u).abs() < 0.01 && (h.uv.y - v).abs() < 0.01,
                    "{shape:?} at ({x}, {y}): {:?} vs ({u}, {v})",
                    h.uv
                );
            }
        }
    }

    #[test]
    fn degenerate_shapes_are_empty() {
        let v = DVec3::new;
        for s in [
            S::Sphere {
                center: v(0.0, 0.0, 0.0),
                radius: 0.0,
            },
            S::Cylinder {
                base: v(0.0, 0.0, 0.0),
                cap: v(0.0, 0.0, 0.0),
                radius: 1.0,
                open: false,
            },
            S::Cylinder {
                base: v(0.0, 0.0, 0.0),
                cap: v(0.0, 1.0, 0.0),
                radius: 0.0,
                open: false,
            },
            S::Cone {
                base: v(0.0, 0.0, 0.0),
                base_radius: 0.0,
                cap: v(0.0, 1.0, 0.0),
                cap_radius: 0.0,
                open: false,
            },
            S::Polygon {
                points: vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0)],
            },
            S::Unsupported("blob"),
        ] {
            let p = Primitive::from_scene(&s).unwrap();
            assert!(matches!(p, Primitive::Empty), "{s:?}");
            assert!(p.bounds().unwrap().is_empty());
        }
        assert!(Primitive::from_scene(&S::Union(vec![])).is_none());
    }

    #[test]
    fn nearest_leaves_the_buffer_unchanged() {
        let p = Primitive::from_scene(&S::Sphere {
            center: DVec3::ZERO,
            radius: 1.0,
        })
        .unwrap();
        let mut buf = vec![LocalHit::new(9.0, DVec3::X, DVec2::ZERO)];
        let h = p
            .nearest(
                &Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z),
                0.0,
                100.0,
                &mut buf,
            )
            .unwrap();
        assert!((h.t - 4.0).abs() < 1e-12);
        assert_eq!(buf.len(), 1);
    }
}
