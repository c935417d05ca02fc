//! Warps: maps from a point to the point a pattern is evaluated at.
//!
//! ```pov
//! pigment { wood
//!   warp { turbulence <0,1,1> octaves 3 lambda 1.5 omega 0.3 }
//!   warp { repeat 2*x offset z*0.05 flip <1,1,0> }
//!   warp { black_hole <0,0,0>, 0.5 falloff 2 strength 1 inverse }
//!   warp { black_hole <1,1,0>, 0.5 repeat <3,3,0> turbulence <1,1,0> }
//!   warp { cylindrical orientation y dist_exp 1 }   // also spherical, toroidal
//!   warp { planar <0,0,1>, 0 }  warp { cubic }
//!   scale 2                                        // order relative to warps matters
//! }
//! ```
//!
//! The scene lists warps in scene order, innermost first, with
//! `Warp::Transform(world_from_local)` for a transform written between
//! warps. Evaluation walks the list backwards from the outer space.

use super::crackle::cell_offset;
use super::noise::{dturbulence, Turbulence};
use glam::{DAffine3, DVec3};
use scene::{BlackHoleCell, Warp};
use std::f64::consts::{PI, TAU};

#[derive(Clone, Debug)]
pub enum PreparedWarp {
    Turbulence(Turbulence),
    Repeat {
        axis: usize,
        width: f64,
        offset: DVec3,
        flip: [bool; 3],
    },
    BlackHole {
        center: DVec3,
        radius: f64,
        strength: f64,
        falloff: f64,
        inverse: bool,
        repeat: Option<DVec3>,
        /// The most each repeated hole is moved by along each axis (zero
        /// without `turbulence` or `repeat`).
        turbulence: DVec3,
    },
    /// Maps around an axis (`orientation`, made unit) to a unit square.
    Cylindrical {
        frame: DAffine3,
        dist_exp: f64,
    },
    Spherical {
        frame: DAffine3,
        dist_exp: f64,
    },
    Toroidal {
        frame: DAffine3,
        dist_exp: f64,
        major_radius: f64,
    },
    Planar {
        normal: DVec3,
        offset: f64,
    },
    Cubic,
    /// `local_from_outer` of a transform written between warps.
    Transform(DAffine3),
}

impl PreparedWarp {
    pub fn new(w: &Warp) -> Self {
        match w {
            Warp::Turbulence {
                turbulence,
                octaves,
                omega,
                lambda,
            } => PreparedWarp::Turbulence(Turbulence::new(*turbulence, *octaves, *omega, *lambda)),
            Warp::Repeat {
                direction,
                offset,
                flip,
            } => {
                let axis = if direction.x != 0.0 {
                    0
                } else if direction.y != 0.0 {
                    1
                } else {
                    2
                };
                PreparedWarp::Repeat {
                    axis,
                    width: direction[axis],
                    offset: *offset,
                    flip: [flip.x != 0.0, flip.y != 0.0, flip.z != 0.0],
                }
            }
            Warp::BlackHole {
                center,
                radius,
                strength,
                falloff,
                inverse,
                repeat,
                turbulence,
            } => {
                // Measured (testdata/warps_repeat.*): along each repeated
                // axis the centre is an offset into the cell [0, repeat),
                // and the cell is fitted around the hole (BlackHoleCell).
                // Turbulence needs a repeat: alone it does nothing.
                let (center, repeat, turbulence) = match repeat {
                    Some(r) => {
                        let t = turbulence.unwrap_or(DVec3::ZERO);
                        let cell = BlackHoleCell::fit(*center, *radius, *r, t);
                        (cell.center, Some(cell.repeat), t)
                    }
                    None => (*center, None, DVec3::ZERO),
                };
                PreparedWarp::BlackHole {
                    center,
                    radius: *radius,
                    strength: *strength,
                    falloff: *falloff,
                    inverse: *inverse,
                    repeat,
                    turbulence,
                }
            }
            Warp::Cylindrical {
                orientation,
                dist_exp,
            } => PreparedWarp::Cylindrical {
                frame: mapping_frame(*orientation),
                dist_exp: *dist_exp,
            },
            Warp::Spherical {
                orientation,
                dist_exp,
            } => PreparedWarp::Spherical {
                frame: mapping_frame(*orientation),
                dist_exp: *dist_exp,
            },
            Warp::Toroidal {
                orientation,
                dist_exp,
                major_radius,
            } => PreparedWarp::Toroidal {
                frame: mapping_frame(*orientation),
                dist_exp: *dist_exp,
                major_radius: *major_radius,
            },
            Warp::Planar {
                orientation,
                offset,
            } => PreparedWarp::Planar {
                normal: orientation.normalize_or_zero(),
                offset: *offset,
            },
            Warp::Cubic => PreparedWarp::Cubic,
            Warp::Transform(m) => PreparedWarp::Transform(m.inverse()),
        }
    }

    /// Applies the warp to a point of the space outside it.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        match self {
            PreparedWarp::Turbulence(t) => p + t.amount * dturbulence(p, t),
            PreparedWarp::Repeat {
                axis,
                width,
                offset,
                flip,
            } => {
                let mut q = p;
                let n = (p[*axis] / width).floor();
                q[*axis] -= n * width;
                q += *offset * n;
                if n.rem_euclid(2.0) == 1.0 {
                    for k in 0..3 {
                        if flip[k] {
                            q[k] = if k == *axis { width - q[k] } else { -q[k] };
                        }
                    }
                }
                q
            }
            PreparedWarp::BlackHole {
                center,
                radius,
                strength,
                falloff,
                inverse,
                repeat,
                turbulence,
            } => {
                let mut c = *center;
                if let Some(r) = repeat {
                    let mut cell = [0i64; 3];
                    for k in 0..3 {
                        if r[k] > 0.0 {
                            let n = (p[k] / r[k]).floor();
                            c[k] += n * r[k];
                            cell[k] = n as i64;
                        }
                    }
                    // Measured: each cell's hole moves by the turbulence
                    // times crackle's feature point offset of the cell
                    // index (0 along axes that do not repeat), the same
                    // for every scene.
                    if *turbulence != DVec3::ZERO {
                        c += *turbulence * cell_offset(cell[0], cell[1], cell[2]);
                    }
                }
                let d = p - c;
                let len = d.length();
                if len >= *radius || len == 0.0 {
                    return p;
                }
                let closeness = 1.0 - len / radius;
                // Movement is clipped to the distance from the centre.
                let k = (closeness.powf(*falloff) * strength).min(1.0);
                // Measured: the point is pushed away from the centre (so the
                // pattern looks drawn in), towards it with `inverse`.
                if *inverse {
                    p - d * k
                } else {
                    p + d * k
                }
            }
            // Measured: the mapping warps work around the y axis of the
            // unwarped point, with the angle u = atan2(z, x)/2π in [0, 1);
            // `dist_exp` scales u (and v) by the distance to the power
            // given, and the result is then turned by the orientation's
            // frame.
            PreparedWarp::Cylindrical { frame, dist_exp } => {
                let d = p.x.hypot(p.z);
                let k = d.powf(*dist_exp);
                frame.transform_point3(DVec3::new(angle_xz(p) * k, p.y, d))
            }
            PreparedWarp::Spherical { frame, dist_exp } => {
                let r = p.length();
                if r == 0.0 {
                    return frame.transform_point3(DVec3::ZERO);
                }
                let k = r.powf(*dist_exp);
                let v = 0.5 + (p.y / r).clamp(-1.0, 1.0).asin() / PI;
                frame.transform_point3(DVec3::new(angle_xz(p) * k, v * k, r))
            }
            PreparedWarp::Toroidal {
                frame,
                dist_exp,
                major_radius,
            } => {
                let ring = p.x.hypot(p.z) - major_radius;
                let d = ring.hypot(p.y);
                let k = d.powf(*dist_exp);
                let v = 0.5 + p.y.atan2(ring) / TAU;
                frame.transform_point3(DVec3::new(angle_xz(p) * k, v * k, d))
            }
            PreparedWarp::Planar {
                normal: n,
                offset: d,
            } => {
                // The pattern of one plane extruded along z: the point's z
                // is dropped and (x, y) are laid into the plane of normal n
                // at distance d. Measured against POV-Ray 3.7 basis vector
                // by basis vector: the map is linear but not a rotation
                // unless n is an axis (for n = z it is (x, y, d)).
                DVec3::new(
                    p.x * (n.y + n.z) + d * n.x,
                    p.y * (n.x + n.z) - d * n.y,
                    -p.x * n.x + p.y * n.y + d * n.z,
                )
            }
            PreparedWarp::Cubic => cubic_map(p),
            PreparedWarp::Transform(local_from_outer) => local_from_outer.transform_point3(p),
        }
    }
}

/// The angle around the y axis, from +x towards +z, in [0, 1).
fn angle_xz(p: DVec3) -> f64 {
    let u = p.z.atan2(p.x) / TAU;
    if u < 0.0 {
        u + 1.0
    } else {
        u
    }
}

/// The linear map the mapping warps' result `(a, b, c)` goes through for
/// the unit orientation `n` (measured for ±x, ±y, ±z, <0.6,0.8,0>,
/// <0,0.6,0.8>, <0.8,0,0.6> and <1,2,3> by fitting a 3×3 matrix to
/// POV-Ray's results, exact to 1e-10): `(a(ny + nz) + c·nx,
/// b(nx + nz) − c·ny, −a·nx + b·ny + c·nz)`, the map of the planar warp,
/// which is a rotation only for the axes (orientation z is the identity).
fn mapping_frame(orientation: DVec3) -> DAffine3 {
    let n = orientation.normalize_or_zero();
    if n == DVec3::ZERO {
        return DAffine3::IDENTITY;
    }
    DAffine3::from_mat3(glam::DMat3::from_cols(
        DVec3::new(n.y + n.z, 0.0, -n.x),
        DVec3::new(0.0, n.x + n.z, n.y),
        DVec3::new(n.x, -n.y, n.z),
    ))
}

/// The box uv-mapping of a cube around the origin: each face gets one cell
/// of a 4×3 layout of the unit square (the cross of an unfolded cube;
/// measured: −x, +z, +x, −z along the middle row, −y below and +y above
/// the +z cell).
fn cubic_map(p: DVec3) -> DVec3 {
    let a = p.abs();
    let (u, v, cu, cv) = if a.x >= a.y && a.x >= a.z {
        if p.x > 0.0 {
            (-p.z / a.x, p.y / a.x, 2.0, 1.0)
        } else {
            (p.z / a.x, p.y / a.x, 0.0, 1.0)
        }
    } else if a.y >= a.z {
        if p.y > 0.0 {
            (p.x / a.y, -p.z / a.y, 1.0, 2.0)
        } else {
            (p.x / a.y, p.z / a.y, 1.0, 0.0)
        }
    } else if p.z > 0.0 {
        (p.x / a.z, p.y / a.z, 1.0, 1.0)
    } else {
        (-p.x / a.z, p.y / a.z, 3.0, 1.0)
    };
    if !u.is_finite() {
        return DVec3::ZERO;
    }
    // Measured: the third coordinate is the largest distance along an axis.
    DVec3::new(
        (cu + 0.5 + 0.5 * u) / 4.0,
        (cv + 0.5 + 0.5 * v) / 3.0,
        a.max_element(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeat_takes_the_coordinate_modulo_the_width() {
        let w = PreparedWarp::new(&Warp::Repeat {
            direction: DVec3::new(2.0, 0.0, 0.0),
            offset: DVec3::new(0.0, 0.0, 0.05),
            flip: DVec3::ZERO,
        });
        let q = w.apply(DVec3::new(5.0, 1.0, 0.0));
        assert!((q - DVec3::new(1.0, 1.0, 0.1)).length() < 1e-12);
    }

    #[test]
    fn black_hole_pushes_points_out() {
        let w = PreparedWarp::new(&Warp::BlackHole {
            center: DVec3::ZERO,
            radius: 1.0,
            strength: 1.0,
            falloff: 2.0,
            inverse: false,
            repeat: None,
            turbulence: None,
        });
        // POV-Ray reads the pattern at 0.5·(1 + 0.5²) here.
        let q = w.apply(DVec3::new(0.5, 0.0, 0.0));
        assert!((q.x - 0.625).abs() < 1e-12);
        assert_eq!(
            w.apply(DVec3::new(2.0, 0.0, 0.0)),
            DVec3::new(2.0, 0.0, 0.0)
        );
    }
}
