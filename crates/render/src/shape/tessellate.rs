//! Shapes drawn as triangle meshes of their exact surface, with normals and
//! uv coordinates computed on the surface itself.
//!
//! ```pov
//! bicubic_patch { type 0|1 [flatness F] [u_steps 3] [v_steps 3]
//!                 <P11>, <P12>, <P13>, <P14>, ... <P44> }
//! parametric { function { x(u,v) } function { y(u,v) } function { z(u,v) }
//!              <u1, v1>, <u2, v2> [contained_by { box {..} | sphere {..} }]
//!              [accuracy 0.001] [precompute ..] }
//! ```
//!
//! A bicubic patch is a cubic Bézier surface over its 4×4 control points
//! (rows along v, columns along u); POV-Ray itself cuts it into
//! 2^u_steps × 2^v_steps pieces, and so does strahl, with normals from the
//! surface's derivatives so the pieces shade smoothly. uv is (u, v) over
//! the patch. A parametric surface is sampled on a grid of (u, v) and
//! clipped to its container; uv is the sample's (u, v).

use glam::{DVec2, DVec3};
use scene::{ContainedBy, Mesh, MeshFace};

/// Grid cells along each parameter of a parametric surface.
const PARAMETRIC_GRID: usize = 128;

fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

fn bernstein_d(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * s - 6.0 * t * s,
        6.0 * t * s - 3.0 * t * t,
        3.0 * t * t,
    ]
}

/// A (rows+1)×(cols+1) vertex grid as a mesh: vertices, normals and uvs
/// indexed alike, two triangles per cell.
fn grid_mesh(
    cols: usize,
    rows: usize,
    mut at: impl FnMut(usize, usize) -> (DVec3, DVec3, DVec2),
    keep: impl Fn(DVec3) -> bool,
) -> Mesh {
    let mut m = Mesh::default();
    for j in 0..=rows {
        for i in 0..=cols {
            let (p, n, uv) = at(i, j);
            m.vertices.push(p);
            m.normals.push(n);
            m.uvs.push(uv);
        }
    }
    let idx = |i: usize, j: usize| (j * (cols + 1) + i) as u32;
    for j in 0..rows {
        for i in 0..cols {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1));
            for v in [[a, b, d], [a, d, c]] {
                let centre = v
                    .iter()
                    .map(|&k| m.vertices[k as usize])
                    .fold(DVec3::ZERO, |s, p| s + p)
                    / 3.0;
                if !keep(centre) {
                    continue;
                }
                // A degenerate normal (a pole of the surface) makes the face flat.
                let smooth = v
                    .iter()
                    .all(|&k| m.normals[k as usize].length_squared() > 1e-300);
                m.faces.push(MeshFace {
                    v,
                    n: smooth.then_some(v),
                    uv: Some(v),
                    tex: None,
                });
            }
        }
    }
    m
}

pub fn bicubic_mesh(b: &scene::BicubicPatch) -> Mesh {
    let cols = 1usize << b.u_steps.min(8);
    let rows = 1usize << b.v_steps.min(8);
    let p = &b.points;
    let eval = |u: f64, v: f64| {
        let (bu, bv, du, dv) = (bernstein(u), bernstein(v), bernstein_d(u), bernstein_d(v));
        let mut pt = DVec3::ZERO;
        let mut pu = DVec3::ZERO;
        let mut pv = DVec3::ZERO;
        for r in 0..4 {
            for c in 0..4 {
                let q = p[r * 4 + c];
                pt += q * (bv[r] * bu[c]);
                pu += q * (bv[r] * du[c]);
                pv += q * (dv[r] * bu[c]);
            }
        }
        (pt, pu.cross(pv))
    };
    grid_mesh(
        cols,
        rows,
        |i, j| {
            let (u, v) = (i as f64 / cols as f64, j as f64 / rows as f64);
            let (pt, n) = eval(u, v);
            (pt, n, DVec2::new(u, v))
        },
        |_| true,
    )
}

pub fn parametric_mesh(p: &scene::Parametric) -> Mesh {
    let n = PARAMETRIC_GRID;
    let (lo, hi) = (p.uv_min, p.uv_max);
    let f = |u: f64, v: f64| {
        let args = [u, v];
        DVec3::new(
            p.functions[0].eval(&args),
            p.functions[1].eval(&args),
            p.functions[2].eval(&args),
        )
    };
    let du = (hi.x - lo.x) * 1e-5;
    let dv = (hi.y - lo.y) * 1e-5;
    let container = p.contained_by;
    grid_mesh(
        n,
        n,
        |i, j| {
            let u = lo.x + (hi.x - lo.x) * i as f64 / n as f64;
            let v = lo.y + (hi.y - lo.y) * j as f64 / n as f64;
            let pu = f(u + du, v) - f(u - du, v);
            let pv = f(u, v + dv) - f(u, v - dv);
            (f(u, v), pu.cross(pv), DVec2::new(u, v))
        },
        move |c| match container {
            ContainedBy::Box { corner1, corner2 } => {
                c.cmpge(corner1.min(corner2)).all() && c.cmple(corner1.max(corner2)).all()
            }
            ContainedBy::Sphere { center, radius } => (c - center).length() <= radius,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_bicubic_patch_is_its_control_square() {
        let mut points = [DVec3::ZERO; 16];
        for r in 0..4 {
            for c in 0..4 {
                points[r * 4 + c] = DVec3::new(c as f64, 0.0, r as f64);
            }
        }
        let m = bicubic_mesh(&scene::BicubicPatch {
            patch_type: 0,
            flatness: 0.0,
            u_steps: 2,
            v_steps: 3,
            points,
        });
        assert_eq!(m.faces.len(), 2 * 4 * 8);
        assert!(m
            .vertices
            .iter()
            .all(|p| p.y == 0.0 && p.x <= 3.0 && p.z <= 3.0));
        assert!(m
            .normals
            .iter()
            .all(|n| n.normalize().abs_diff_eq(-DVec3::Y, 1e-9)
                || n.normalize().abs_diff_eq(DVec3::Y, 1e-9)));
    }
}
