//! Geometry queries the scene language needs while parsing: bounding boxes
//! (`min_extent`, `max_extent`), point containment (`inside`) and ray hits
//! (`trace`), for the shapes of `scene::Shape`.

use scene::{DVec3, Object, Shape};

use crate::value::Obj;

/// World-space bounding box of an object value (an empty box is reported as
/// POV-Ray does for unbounded objects: very large extents).
pub fn object_bounds(o: &Obj) -> (DVec3, DVec3) {
    match &o.object {
        Some(obj) => bounds(obj).unwrap_or((DVec3::splat(-1e10), DVec3::splat(1e10))),
        None => (DVec3::ZERO, DVec3::ZERO),
    }
}

fn union_box(a: Option<(DVec3, DVec3)>, b: Option<(DVec3, DVec3)>) -> Option<(DVec3, DVec3)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (x, None) | (None, x) => x,
    }
}

/// Bounds of a shape's local box under the object's transform; `None` for
/// infinite shapes.
fn bounds(o: &Object) -> Option<(DVec3, DVec3)> {
    let local = match &o.shape {
        Shape::Sphere { center, radius } => Some((
            *center - DVec3::splat(*radius),
            *center + DVec3::splat(*radius),
        )),
        Shape::Box { corner1, corner2 } => Some((corner1.min(*corner2), corner1.max(*corner2))),
        Shape::Cylinder {
            base, cap, radius, ..
        } => Some((
            base.min(*cap) - DVec3::splat(*radius),
            base.max(*cap) + DVec3::splat(*radius),
        )),
        Shape::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
            ..
        } => {
            let r = base_radius.abs().max(cap_radius.abs());
            Some((
                base.min(*cap) - DVec3::splat(r),
                base.max(*cap) + DVec3::splat(r),
            ))
        }
        Shape::Torus { major, minor } => {
            let r = major + minor;
            Some((DVec3::new(-r, -minor, -r), DVec3::new(r, *minor, r)))
        }
        Shape::Disc { center, radius, .. } => Some((
            *center - DVec3::splat(*radius),
            *center + DVec3::splat(*radius),
        )),
        Shape::Triangle { p } | Shape::SmoothTriangle { p, .. } => {
            Some((p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2])))
        }
        Shape::Polygon { points } => points
            .iter()
            .fold(None, |acc, p| union_box(acc, Some((*p, *p)))),
        Shape::Mesh(m) => m
            .vertices
            .iter()
            .fold(None, |acc, p| union_box(acc, Some((*p, *p)))),
        Shape::Union(c) | Shape::Merge(c) => {
            return c
                .iter()
                .try_fold(None, |acc, ch| bounds(ch).map(|b| union_box(acc, Some(b))))
                .flatten();
        }
        Shape::Intersection(c) => {
            let mut acc: Option<(DVec3, DVec3)> = None;
            for ch in c {
                if let Some(b) = bounds(ch) {
                    acc = Some(match acc {
                        Some(a) => (a.0.max(b.0), a.1.min(b.1)),
                        None => b,
                    });
                }
            }
            return acc;
        }
        Shape::Difference(c) => return c.first().and_then(bounds),
        Shape::Lathe(l) => revolved(&l.points),
        Shape::Sor(s) => revolved(&s.points),
        Shape::Prism(p) => {
            let (lo, hi) = points2_box(&p.points)?;
            let (y0, y1) = (p.height1.min(p.height2), p.height1.max(p.height2));
            if p.conic {
                let k = y0.abs().max(y1.abs());
                let r = lo.abs().max(hi.abs()) * k;
                Some((DVec3::new(-r.x, y0, -r.y), DVec3::new(r.x, y1, r.y)))
            } else {
                Some((DVec3::new(lo.x, y0, lo.y), DVec3::new(hi.x, y1, hi.y)))
            }
        }
        Shape::Superellipsoid { .. } => Some((DVec3::splat(-1.0), DVec3::splat(1.0))),
        Shape::Blob(b) => b
            .components
            .iter()
            .filter(|c| c.strength > 0.0)
            .map(|c| {
                let r = DVec3::splat(c.radius);
                corners_box(&c.blob_from_component, (c.a.min(c.b) - r, c.a.max(c.b) + r))
            })
            .fold(None, |acc, b| union_box(acc, Some(b))),
        Shape::HeightField(_) => Some((DVec3::ZERO, DVec3::ONE)),
        // Glyphs are about 1 unit high and at most about as wide.
        Shape::Text(t) => {
            let n = t.string.chars().count() as f64;
            let o = t.offset * (n - 1.0).max(0.0);
            Some((
                DVec3::new(0.0, -0.25, 0.0).min(o),
                DVec3::new(n, 1.0, t.thickness).max(o + DVec3::new(1.0, 1.0, t.thickness)),
            ))
        }
        Shape::JuliaFractal(_) => Some((DVec3::splat(-2.0), DVec3::splat(2.0))),
        Shape::Isosurface(i) => Some(container_box(&i.contained_by)),
        Shape::Parametric(p) => Some(container_box(&p.contained_by)),
        Shape::BicubicPatch(b) => b
            .points
            .iter()
            .fold(None, |acc, p| union_box(acc, Some((*p, *p)))),
        Shape::SphereSweep(s) => s
            .spheres
            .iter()
            .map(|&(c, r)| (c - DVec3::splat(r), c + DVec3::splat(r)))
            .fold(None, |acc, b| union_box(acc, Some(b))),
        Shape::Ovus {
            bottom_radius,
            top_radius,
        } => {
            // The joining arc has radius 2·max(radii) around a centre on
            // the far side of the axis (docs/geometry.md), so it stays
            // within that radius of the axis.
            let r = 2.0 * bottom_radius.max(*top_radius);
            Some((
                DVec3::new(-r, -bottom_radius, -r),
                DVec3::new(r, bottom_radius + top_radius, r),
            ))
        }
        Shape::Lemon(l) => {
            let r = DVec3::splat(l.base_radius.max(l.cap_radius).max(l.inner_radius));
            Some((l.base.min(l.cap) - r, l.base.max(l.cap) + r))
        }
        Shape::Plane { .. } | Shape::Poly(_) | Shape::Unsupported(_) => None,
    }?;
    Some(corners_box(&o.transform.world_from_local, local))
}

/// The box around a box's eight corners after an affine map.
fn corners_box(m: &scene::DAffine3, local: (DVec3, DVec3)) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for i in 0..8 {
        let c = DVec3::new(
            if i & 1 == 0 { local.0.x } else { local.1.x },
            if i & 2 == 0 { local.0.y } else { local.1.y },
            if i & 4 == 0 { local.0.z } else { local.1.z },
        );
        let w = m.transform_point3(c);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    (lo, hi)
}

fn points2_box(points: &[scene::DVec2]) -> Option<(scene::DVec2, scene::DVec2)> {
    let first = *points.first()?;
    Some(
        points
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
    )
}

/// The box of a curve of (radius, height) points turned around y.
fn revolved(points: &[scene::DVec2]) -> Option<(DVec3, DVec3)> {
    let (lo, hi) = points2_box(points)?;
    let r = lo.x.abs().max(hi.x.abs());
    Some((DVec3::new(-r, lo.y, -r), DVec3::new(r, hi.y, r)))
}

fn container_box(c: &scene::ContainedBy) -> (DVec3, DVec3) {
    match *c {
        scene::ContainedBy::Box { corner1, corner2 } => {
            (corner1.min(corner2), corner1.max(corner2))
        }
        scene::ContainedBy::Sphere { center, radius } => {
            (center - DVec3::splat(radius), center + DVec3::splat(radius))
        }
    }
}

/// Whether a world-space point is inside an object value.
pub fn inside(o: &Obj, p: DVec3) -> bool {
    o.object.as_ref().is_some_and(|obj| inside_obj(obj, p))
}

fn inside_obj(o: &Object, p: DVec3) -> bool {
    let r = match &o.shape {
        Shape::Union(c) | Shape::Merge(c) => c.iter().any(|ch| inside_obj(ch, p)),
        Shape::Intersection(c) => c.iter().all(|ch| inside_obj(ch, p)),
        Shape::Difference(c) => {
            c.first().is_some_and(|f| inside_obj(f, p))
                && !c.iter().skip(1).any(|ch| inside_obj(ch, p))
        }
        _ => {
            let q = o.transform.world_from_local.inverse().transform_point3(p);
            match &o.shape {
                Shape::Sphere { center, radius } => {
                    (q - *center).length_squared() < radius * radius
                }
                Shape::Box { corner1, corner2 } => {
                    let lo = corner1.min(*corner2);
                    let hi = corner1.max(*corner2);
                    q.cmpgt(lo).all() && q.cmplt(hi).all()
                }
                Shape::Plane { normal, distance } => normal.dot(q) < *distance,
                Shape::Cylinder {
                    base,
                    cap,
                    radius,
                    open: false,
                } => {
                    let axis = *cap - *base;
                    let t = (q - *base).dot(axis) / axis.length_squared();
                    let d = (q - *base - axis * t).length();
                    (0.0..=1.0).contains(&t) && d < *radius
                }
                Shape::Torus { major, minor } => {
                    let r = (q.x * q.x + q.z * q.z).sqrt() - major;
                    r * r + q.y * q.y < minor * minor
                }
                _ => false,
            }
        }
    };
    r != o.flags.inverse
}

/// The first hit of a ray with an object value: point and normal.
pub fn trace(o: &Obj, origin: DVec3, dir: DVec3) -> Option<(DVec3, DVec3)> {
    let obj = o.object.as_ref()?;
    let d = dir.normalize_or_zero();
    if d == DVec3::ZERO {
        return None;
    }
    hit(obj, origin, d).map(|(t, n)| (origin + d * t, n))
}

fn hit(o: &Object, orig: DVec3, dir: DVec3) -> Option<(f64, DVec3)> {
    match &o.shape {
        Shape::Union(c) | Shape::Merge(c) => c
            .iter()
            .filter_map(|ch| hit(ch, orig, dir))
            .min_by(|a, b| a.0.total_cmp(&b.0)),
        Shape::Intersection(_) | Shape::Difference(_) => {
            // March along the children's hits and keep the first that lies on the CSG surface.
            let mut ts: Vec<(f64, DVec3)> = o
                .children()
                .iter()
                .flat_map(|ch| all_hits(ch, orig, dir))
                .collect();
            ts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let wrap = crate::value::Obj {
                object: Some(o.clone()),
                lights: vec![],
            };
            ts.into_iter().find(|(t, _)| {
                let p = orig + dir * *t;
                let e = 1e-6;
                inside(&wrap, p - dir * e) != inside(&wrap, p + dir * e)
            })
        }
        _ => all_hits(o, orig, dir)
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0)),
    }
}

/// All positive ray parameters where the ray crosses a primitive.
fn all_hits(o: &Object, orig: DVec3, dir: DVec3) -> Vec<(f64, DVec3)> {
    if o.is_csg() {
        return o
            .children()
            .iter()
            .flat_map(|c| all_hits(c, orig, dir))
            .collect();
    }
    let m = o.transform.world_from_local;
    let inv = m.inverse();
    let lo = inv.transform_point3(orig);
    let ld = inv.transform_vector3(dir);
    let normal_to_world = |n: DVec3| inv.matrix3.transpose().mul_vec3(n).normalize_or_zero();
    let mut out = Vec::new();
    match &o.shape {
        Shape::Sphere { center, radius } => {
            let oc = lo - *center;
            let a = ld.dot(ld);
            let b = oc.dot(ld);
            let c = oc.dot(oc) - radius * radius;
            let disc = b * b - a * c;
            if disc >= 0.0 {
                for t in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
                    if t > 1e-9 {
                        out.push((t, normal_to_world(lo + ld * t - *center)));
                    }
                }
            }
        }
        Shape::Plane { normal, distance } => {
            let den = normal.dot(ld);
            if den != 0.0 {
                let t = (distance - normal.dot(lo)) / den;
                if t > 1e-9 {
                    out.push((t, normal_to_world(*normal)));
                }
            }
        }
        Shape::Box { corner1, corner2 } => {
            let bl = corner1.min(*corner2);
            let bh = corner1.max(*corner2);
            let mut tmin = f64::NEG_INFINITY;
            let mut tmax = f64::INFINITY;
            let (mut nmin, mut nmax) = (DVec3::ZERO, DVec3::ZERO);
            for i in 0..3 {
                if ld[i] == 0.0 {
                    if lo[i] < bl[i] || lo[i] > bh[i] {
                        return out;
                    }
                    continue;
                }
                let mut t0 = (bl[i] - lo[i]) / ld[i];
                let mut t1 = (bh[i] - lo[i]) / ld[i];
                let mut n = DVec3::ZERO;
                n[i] = -ld[i].signum();
                if t0 > t1 {
                    std::mem::swap(&mut t0, &mut t1);
                }
                if t0 > tmin {
                    tmin = t0;
                    nmin = n;
                }
                if t1 < tmax {
                    tmax = t1;
                    nmax = -n;
                }
            }
            if tmin <= tmax {
                if tmin > 1e-9 {
                    out.push((tmin, normal_to_world(nmin)));
                }
                if tmax > 1e-9 {
                    out.push((tmax, normal_to_world(nmax)));
                }
            }
        }
        Shape::Triangle { p } | Shape::SmoothTriangle { p, .. } => {
            let e1 = p[1] - p[0];
            let e2 = p[2] - p[0];
            let pv = ld.cross(e2);
            let det = e1.dot(pv);
            if det.abs() > 1e-12 {
                let tv = lo - p[0];
                let u = tv.dot(pv) / det;
                let q = tv.cross(e1);
                let v = ld.dot(q) / det;
                let t = e2.dot(q) / det;
                if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 1e-9 {
                    out.push((t, normal_to_world(e1.cross(e2))));
                }
            }
        }
        Shape::Mesh(mesh) => {
            for f in &mesh.faces {
                let g = |i: u32| mesh.vertices.get(i as usize).copied().unwrap_or_default();
                let tri = Object::new(
                    Shape::Triangle {
                        p: [g(f.v[0]), g(f.v[1]), g(f.v[2])],
                    },
                    o.span,
                );
                out.extend(
                    all_hits(&tri, lo, ld)
                        .into_iter()
                        .map(|(t, n)| (t, normal_to_world(n))),
                );
            }
        }
        _ => {}
    }
    // Parameters are along the world direction because `ld` is its image.
    out
}
