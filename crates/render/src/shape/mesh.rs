//! `mesh { triangle {..} smooth_triangle {..} ... [inside_vector <V>] }` and
//! `mesh2 { vertex_vectors {..} normal_vectors {..} uv_vectors {..}
//! texture_list {..} face_indices {..} normal_indices {..} uv_indices {..} }`,
//! both already reduced by the front end to `scene::Mesh`: shared vertex,
//! normal and uv arrays and faces indexing them.
//!
//! A face with normal indices is a smooth triangle, else a flat one; uv
//! vectors are interpolated across a face. A mesh has no inside unless it
//! has an `inside_vector`: then a point is inside when a ray from it along
//! that vector crosses the mesh an odd number of times (as POV-Ray does;
//! meaningful for closed meshes only).
//!
//! Storage is compact: the vertex, normal and uv arrays once, each face as
//! three vertex indices in BVH leaf order (so a leaf's triangles sit
//! together in memory), and per-face normal, uv and texture indices only
//! where the mesh has them and they differ from the vertex indices (a
//! `mesh2` whose normals follow its vertices stores no normal indices).
//! The BVH is built straight from the faces, without a box per face.

use glam::{DVec2, DVec3};

use super::triangle::{interpolate_normal, intersect_triangle};
use super::LocalHit;
use crate::accel::Bvh;
use crate::math::{Aabb, Ray};

#[derive(Clone, Debug)]
pub struct MeshShape {
    vertices: Vec<DVec3>,
    normals: Vec<DVec3>,
    uvs: Vec<DVec2>,
    /// Vertex indices per face, in BVH slot order.
    tris: Vec<[u32; 3]>,
    normal_tris: FaceIndices,
    uv_tris: FaceIndices,
    /// Per slot, the index into `scene::Mesh::textures` or `NONE`; empty
    /// when no face has a texture of its own.
    textures: Vec<u32>,
    bvh: Bvh,
    inside_vector: Option<DVec3>,
}

/// Marks a face without normals, uv or texture in the per-slot arrays.
const NONE: u32 = u32::MAX;

/// Which normals (or uvs) a face's corners use.
#[derive(Clone, Debug, PartialEq)]
enum FaceIndices {
    /// No face has any.
    None,
    /// Every face uses those of its vertices.
    ByVertex,
    /// Per slot; `[NONE; 3]` for a face without.
    PerSlot(Vec<[u32; 3]>),
}

impl FaceIndices {
    /// The kind a mesh needs, from each face's own indices.
    fn kind<'a>(faces: impl Iterator<Item = (&'a [u32; 3], Option<&'a [u32; 3]>)>) -> FaceIndices {
        let (mut any, mut all_by_vertex) = (false, true);
        for (v, idx) in faces {
            any |= idx.is_some();
            all_by_vertex &= idx == Some(v);
        }
        match (any, all_by_vertex) {
            (false, _) => FaceIndices::None,
            (true, true) => FaceIndices::ByVertex,
            (true, false) => FaceIndices::PerSlot(Vec::new()),
        }
    }

    #[inline]
    fn get(&self, slot: u32, tri: [u32; 3]) -> Option<[u32; 3]> {
        match self {
            FaceIndices::None => None,
            FaceIndices::ByVertex => Some(tri),
            FaceIndices::PerSlot(v) => Some(v[slot as usize]).filter(|i| i[0] != NONE),
        }
    }
}

impl MeshShape {
    /// Drops faces that are degenerate or index out of range, which can never
    /// be hit.
    pub fn new(mesh: &scene::Mesh) -> Self {
        let nv = mesh.vertices.len() as u32;
        let in_range = |idx: &Option<[u32; 3]>, len: usize| {
            idx.is_none_or(|i| i.iter().all(|&k| (k as usize) < len))
        };
        let usable: Vec<u32> = (0..mesh.faces.len() as u32)
            .filter(|&i| {
                let f = &mesh.faces[i as usize];
                if f.v.iter().any(|&k| k >= nv)
                    || !in_range(&f.n, mesh.normals.len())
                    || !in_range(&f.uv, mesh.uvs.len())
                {
                    return false;
                }
                let [a, b, c] = f.v.map(|k| mesh.vertices[k as usize]);
                (b - a).cross(c - a) != DVec3::ZERO
            })
            .collect();
        let face = |k: u32| &mesh.faces[usable[k as usize] as usize];
        let (bvh, order) = Bvh::build_with(usable.len(), |k| {
            Aabb::from_points(face(k as u32).v.map(|i| mesh.vertices[i as usize]))
        });
        let used = || usable.iter().map(|&i| &mesh.faces[i as usize]);
        let per_slot =
            |kind: FaceIndices, pick: fn(&scene::MeshFace) -> Option<[u32; 3]>| match kind {
                FaceIndices::PerSlot(_) => FaceIndices::PerSlot(
                    order
                        .iter()
                        .map(|&k| pick(face(k)).unwrap_or([NONE; 3]))
                        .collect(),
                ),
                other => other,
            };
        let normal_tris = per_slot(
            FaceIndices::kind(used().map(|f| (&f.v, f.n.as_ref()))),
            |f| f.n,
        );
        let uv_tris = per_slot(
            FaceIndices::kind(used().map(|f| (&f.v, f.uv.as_ref()))),
            |f| f.uv,
        );
        let texture_of = |f: &scene::MeshFace| {
            f.tex
                .map(|t| t[0])
                .filter(|&t| (t as usize) < mesh.textures.len())
        };
        let textures = if used().any(|f| texture_of(f).is_some()) {
            order
                .iter()
                .map(|&k| texture_of(face(k)).unwrap_or(NONE))
                .collect()
        } else {
            Vec::new()
        };
        MeshShape {
            vertices: mesh.vertices.clone(),
            normals: if normal_tris == FaceIndices::None {
                Vec::new()
            } else {
                mesh.normals.clone()
            },
            uvs: if uv_tris == FaceIndices::None {
                Vec::new()
            } else {
                mesh.uvs.clone()
            },
            tris: order.iter().map(|&k| face(k).v).collect(),
            normal_tris,
            uv_tris,
            textures,
            bvh,
            inside_vector: mesh.inside_vector.and_then(|v| v.try_normalize()),
        }
    }

    /// Whether the mesh has an `inside_vector`, without which nothing is
    /// inside it.
    pub fn has_inside(&self) -> bool {
        self.inside_vector.is_some()
    }

    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// The index into `scene::Mesh::textures` of the face a hit landed on.
    pub fn face_texture(&self, face: u32) -> Option<u32> {
        self.textures
            .get(face as usize)
            .copied()
            .filter(|&t| t != NONE)
    }

    #[inline]
    fn hit_face(&self, ray: &Ray, slot: u32) -> Option<(f64, f64, f64)> {
        let [a, b, c] = self.tris[slot as usize];
        let v = &self.vertices;
        intersect_triangle(ray, v[a as usize], v[b as usize], v[c as usize])
    }

    fn local_hit(&self, slot: u32, t: f64, b1: f64, b2: f64) -> LocalHit {
        let tri = self.tris[slot as usize];
        let [a, b, c] = tri.map(|k| self.vertices[k as usize]);
        // POV-Ray's face orientation (see Triangle::normal).
        let flat = (c - a).cross(b - a);
        let normal = self
            .normal_tris
            .get(slot, tri)
            .and_then(|n| interpolate_normal(&n.map(|k| self.normals[k as usize]), b1, b2))
            .unwrap_or(flat);
        let uv = self.uv_tris.get(slot, tri).map_or(DVec2::ZERO, |i| {
            let [ua, ub, uc] = i.map(|k| self.uvs[k as usize]);
            ua * (1.0 - b1 - b2) + ub * b1 + uc * b2
        });
        LocalHit {
            t,
            normal,
            uv,
            face: slot,
        }
    }

    /// The nearest hit in `(t_min, t_max)`.
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut best: Option<(u32, f64, f64, f64)> = None;
        self.bvh.traverse(
            ray.origin,
            ray.dir.recip(),
            t_min,
            t_max,
            |first, count, mut t_end| {
                for slot in first..first + count {
                    if let Some((t, b1, b2)) = self.hit_face(ray, slot) {
                        if t > t_min && t < t_end {
                            t_end = t;
                            best = Some((slot, t, b1, b2));
                        }
                    }
                }
                t_end
            },
        );
        best.map(|(slot, t, b1, b2)| self.local_hit(slot, t, b1, b2))
    }

    /// Every hit in `(t_min, t_max)`, in no particular order.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<LocalHit>) {
        self.bvh.traverse(
            ray.origin,
            ray.dir.recip(),
            t_min,
            t_max,
            |first, count, t_end| {
                for slot in first..first + count {
                    if let Some((t, b1, b2)) = self.hit_face(ray, slot) {
                        if t > t_min && t < t_end {
                            out.push(self.local_hit(slot, t, b1, b2));
                        }
                    }
                }
                t_end
            },
        );
    }

    pub fn inside(&self, p: DVec3) -> bool {
        let Some(dir) = self.inside_vector else {
            return false;
        };
        let ray = Ray::new(p, dir);
        let mut crossings = 0u32;
        self.bvh
            .traverse(p, dir.recip(), 0.0, f64::INFINITY, |first, count, t_end| {
                for slot in first..first + count {
                    if self.hit_face(&ray, slot).is_some_and(|(t, _, _)| t > 0.0) {
                        crossings += 1;
                    }
                }
                t_end
            });
        crossings % 2 == 1
    }

    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Lcg;
    use crate::shape::BoxShape;

    /// The unit cube [-1, 1]³ as 12 triangles.
    fn cube_mesh(inside_vector: Option<DVec3>) -> scene::Mesh {
        let vertices = (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -1.0 } else { 1.0 },
                )
            })
            .collect();
        let quads = [
            [0, 1, 3, 2],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 3, 7, 5],
        ];
        let faces = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .map(|v| scene::MeshFace {
                v,
                ..Default::default()
            })
            .collect();
        scene::Mesh {
            vertices,
            faces,
            inside_vector,
            ..Default::default()
        }
    }

    #[test]
    fn closed_mesh_matches_the_box() {
        let m = MeshShape::new(&cube_mesh(Some(DVec3::new(0.3, 1.0, 0.1))));
        let b = BoxShape::new(DVec3::splat(-1.0), DVec3::splat(1.0));
        let mut rng = Lcg(5);
        for _ in 0..2000 {
            let o = rng.unit() * 4.0;
            let ray = Ray::new(o, rng.vec(-1.0, 1.0) - o);
            let mut want = Vec::new();
            b.intersect(&ray, 0.0, f64::INFINITY, &mut want);
            let nearest = m.nearest(&ray, 0.0, f64::INFINITY);
            let want_t = want.iter().map(|h| h.t).fold(f64::INFINITY, f64::min);
            assert_eq!(nearest.is_some(), want_t.is_finite());
            if let Some(h) = nearest {
                assert!((h.t - want_t).abs() < 1e-12);
            }
            let mut all = Vec::new();
            m.intersect(&ray, 0.0, f64::INFINITY, &mut all);
            // Rays through a shared edge may cross two triangles there.
            assert!(all.len() >= want.len());
            let p = rng.vec(-1.5, 1.5);
            assert_eq!(m.inside(p), b.inside(p), "{p}");
        }
        assert!(!MeshShape::new(&cube_mesh(None)).inside(DVec3::ZERO));
    }

    #[test]
    fn smooth_faces_and_uvs_interpolate() {
        let mesh = scene::Mesh {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            normals: vec![DVec3::Z, DVec3::X, DVec3::Y],
            uvs: vec![DVec2::ZERO, DVec2::X, DVec2::Y],
            faces: vec![scene::MeshFace {
                v: [0, 1, 2],
                n: Some([0, 1, 2]),
                uv: Some([0, 1, 2]),
                tex: None,
            }],
            ..Default::default()
        };
        let m = MeshShape::new(&mesh);
        let h = m
            .nearest(&Ray::new(DVec3::new(0.5, 0.25, -1.0), DVec3::Z), 0.0, 10.0)
            .unwrap();
        assert!((h.uv - DVec2::new(0.5, 0.25)).length() < 1e-12);
        assert!((h.normal - DVec3::new(0.5, 0.25, 0.25)).length() < 1e-12);
    }

    #[test]
    fn bad_faces_are_dropped() {
        let mesh = scene::Mesh {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0],
            faces: vec![
                scene::MeshFace {
                    v: [0, 1, 2],
                    ..Default::default()
                },
                scene::MeshFace {
                    v: [0, 1, 7],
                    ..Default::default()
                },
            ],
            ..Default::default()
        };
        let m = MeshShape::new(&mesh);
        assert_eq!(m.triangle_count(), 0);
        assert!(m.bounds().is_empty());
        assert!(m
            .nearest(&Ray::new(DVec3::new(0.5, 0.0, -1.0), DVec3::Z), 0.0, 10.0)
            .is_none());
    }

    /// A grid of `n × n × 2` triangles, for timing the build by hand:
    /// `cargo test -p render --lib mesh_build_timing -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn mesh_build_timing() {
        let n = 708u32; // about 1M triangles
        let mut rng = Lcg(9);
        let vertices = (0..(n + 1) * (n + 1))
            .map(|i| {
                DVec3::new(
                    (i % (n + 1)) as f64,
                    rng.range(0.0, 0.5),
                    (i / (n + 1)) as f64,
                )
            })
            .collect();
        let mut faces = Vec::new();
        for z in 0..n {
            for x in 0..n {
                let a = z * (n + 1) + x;
                faces.push(scene::MeshFace {
                    v: [a, a + 1, a + n + 1],
                    ..Default::default()
                });
                faces.push(scene::MeshFace {
                    v: [a + 1, a + n + 2, a + n + 1],
                    ..Default::default()
                });
            }
        }
        let mesh = scene::Mesh {
            vertices,
            faces,
            ..Default::default()
        };
        let start = std::time::Instant::now();
        let m = MeshShape::new(&mesh);
        let build = start.elapsed();
        let start = std::time::Instant::now();
        let mut hits = 0;
        let rays = 1_000_000;
        for _ in 0..rays {
            let o = DVec3::new(rng.range(0.0, n as f64), 10.0, rng.range(0.0, n as f64));
            let d = DVec3::new(rng.range(-1.0, 1.0), -1.0, rng.range(-1.0, 1.0));
            hits += usize::from(m.nearest(&Ray::new(o, d), 0.0, f64::INFINITY).is_some());
        }
        let trace = start.elapsed();
        println!(
            "{} triangles: build {:?}, {} rays in {:?} ({:.2} Mrays/s, {hits} hits)",
            m.triangle_count(),
            build,
            rays,
            trace,
            rays as f64 / trace.as_secs_f64() / 1e6
        );
    }
}
