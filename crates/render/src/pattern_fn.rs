//! The evaluator behind pattern and pigment functions of the scene
//! language, installed into `scene::function` at start-up.
//!
//! ```pov
//! #declare F = function { pattern { agate turbulence 0.3 scale 2 } }
//! #declare P = function { pigment { gradient x color_map { [0 Red] [1 Blue] } } }
//! isosurface { function { F(x, y, z) - P(x, y, z).red } }
//! ```
//!
//! A pattern function gives the value the pattern feeds a colour map
//! (transforms, warps, turbulence, frequency, phase and wave applied; the
//! block index for block patterns, as POV-Ray 3.7 prints it); a pigment
//! function gives the pigment's colour. Each is prepared once, with the
//! default noise generator, when first evaluated.

use glam::DVec3;
use scene::function::{PatternEval, PigmentEval, TextureBackend};
use scene::{Color, PatternSpec, Pigment};

use crate::texture::{PreparedPattern, PreparedPigment, TextureContext};

struct Backend;

struct PatternFn(PreparedPattern);

struct PigmentFn(PreparedPigment);

impl PatternEval for PatternFn {
    fn value(&self, p: DVec3) -> f64 {
        self.0.value(p, DVec3::ZERO)
    }
}

impl PigmentEval for PigmentFn {
    fn color(&self, p: DVec3) -> Color {
        self.0.color_at(p)
    }
}

impl TextureBackend for Backend {
    fn prepare_pattern(&self, spec: &PatternSpec) -> Box<dyn PatternEval> {
        Box::new(PatternFn(PreparedPattern::with_context(
            spec,
            &TextureContext::default(),
        )))
    }

    fn prepare_pigment(&self, pigment: &Pigment) -> Box<dyn PigmentEval> {
        Box::new(PigmentFn(PreparedPigment::new(
            pigment,
            &TextureContext::default(),
        )))
    }
}

/// Lets `scene::function` evaluate pattern and pigment functions. Call it
/// before parsing; calling it again does nothing.
pub fn install() {
    scene::function::set_backend(Box::new(Backend));
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::function::Function;
    use scene::{Pattern, PigmentKind};

    #[test]
    fn pattern_function_gives_the_map_value() {
        install();
        let mut spec = PatternSpec::new(Pattern::Gradient(DVec3::X));
        spec.frequency = 2.0;
        let f = Function::pattern(vec!["x".into(), "y".into(), "z".into()], spec);
        // Measured with POV-Ray 3.7: `function { pattern { gradient x
        // frequency 2 } }` at x = 0.3, 0.8, 1.7.
        for (x, v) in [(0.3, 0.6), (0.8, 0.59999), (1.7, 0.39999)] {
            assert!((f.eval(&[x, 0.0, 0.0]) - v).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn pigment_function_gives_the_colour() {
        install();
        let pigment = Pigment {
            kind: PigmentKind::ColorMapped {
                pattern: Box::new(PatternSpec::new(Pattern::Gradient(DVec3::X))),
                map: vec![
                    (0.0, Color::rgb(1.0, 0.0, 0.0)),
                    (1.0, Color::rgbft(0.0, 0.5, 1.0, 0.3, 0.6)),
                ],
            },
            ..Default::default()
        };
        let f = Function::pigment(vec!["x".into(), "y".into(), "z".into()], pigment);
        // Measured with POV-Ray 3.7: P(0.25,0,0) is <0.75, 0.125, 0.25,
        // 0.075, 0.15> and its .gray 0.324875.
        let c = f.eval_color(&[0.25, 0.0, 0.0]).unwrap();
        for (a, b) in [
            (c.r, 0.75),
            (c.g, 0.125),
            (c.b, 0.25),
            (c.f, 0.075),
            (c.t, 0.15),
        ] {
            assert!((a - b).abs() < 1e-6, "{c:?}");
        }
        assert!((f.eval(&[0.25, 0.0, 0.0]) - 0.324875).abs() < 1e-9);
    }
}
