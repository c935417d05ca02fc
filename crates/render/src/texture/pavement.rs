//! The `pavement` pattern: the x-z plane paved with one polyform tile
//! (measured, docs/noise.md "Pavement").
//!
//! ```pov
//! pigment { pavement number_of_sides 6 number_of_tiles 1 pattern 1
//!           exterior 0 interior 0 form 0 color_map { ... } }
//! ```
//!
//! Only the pavings by a single basic polygon are reproduced so far, with
//! the default corner shapes: they read the bevel `1 − d/w` (clamped at
//! 0), `d` the distance to the nearest edge. The others read 0 (the parser
//! warns).

use glam::{DVec2, DVec3};

const SQRT3: f64 = 1.732_050_807_568_877_2;

/// Whether strahl reproduces this paving (the parser warns otherwise).
pub fn supported(sides: u32, tiles: u32, exterior: u32, form: u32) -> bool {
    // Corner shaping of one triangle or square follows `exterior` alone,
    // of one hexagon `form` alone (measured; `interior` shapes concave
    // corners, which these tiles do not have).
    tiles == 1
        && match sides {
            3 | 4 => exterior == 0,
            6 => form == 0,
            _ => false,
        }
}

/// The pavement pattern's value at a pattern-space point.
pub fn pavement(sides: u32, tiles: u32, exterior: u32, form: u32, p: DVec3) -> f64 {
    if !supported(sides, tiles, exterior, form) {
        return 0.0;
    }
    let q = DVec2::new(p.x, p.z);
    match sides {
        // Tiling 3's triangles and tiling 1's squares, with one type.
        3 => super::tiling::bevel(3, q),
        4 => super::tiling::bevel(1, q),
        // Tiling 2's hexagons moved to centre one at (1, 0), bevelled over
        // √3/6 (a third of their inradius): their centres are flat.
        _ => {
            let b = super::tiling::bevel(2, q - DVec2::new(2.0, 0.0));
            let d = (1.0 - b) * SQRT3 / 2.0;
            (1.0 - d / (SQRT3 / 6.0)).max(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_tiles_bevel_to_their_edges() {
        // Squares are tiling 1 with one type: 1 − 2d.
        let sq = pavement(4, 1, 0, 0, DVec3::new(0.5, 0.0, 0.2));
        assert!((sq - 0.6).abs() < 1e-12);
        // Hexagons centred at (1, 0) are flat inside, 1 on their edges.
        assert_eq!(pavement(6, 1, 2, 0, DVec3::new(1.0, 0.0, 0.1)), 0.0);
        let edge = pavement(6, 1, 0, 0, DVec3::new(1.0, 0.0, SQRT3 / 2.0 - 1e-9));
        assert!((edge - 1.0).abs() < 1e-6);
        // Pavings not reproduced read 0.
        assert_eq!(pavement(4, 2, 0, 0, DVec3::new(0.5, 0.0, 0.2)), 0.0);
        assert_eq!(pavement(3, 1, 1, 0, DVec3::new(0.5, 0.0, 0.2)), 0.0);
    }
}
