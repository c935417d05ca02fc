//! `seed()` and `rand()` streams, reproducing POV-Ray 3.7's numbers.
//!
//! ```pov
//! #declare S = seed(12345);
//! #declare R = rand(S);   // in [0, 1]
//! ```
//!
//! The generator was found by experiment (docs/sdl-rand.md): a 32-bit
//! linear congruential stream `x <- 1812433253 x + 12345 (mod 2^32)` whose
//! state starts at the seed; each `rand` steps once and returns the new
//! state divided by `2^32 - 1`.

/// Multiplier of the stream.
const MUL: u32 = 1_812_433_253;
/// Increment of the stream.
const INC: u32 = 12_345;

/// The state of a stream made by `seed(F)`.
///
/// POV-Ray truncates the float towards zero to a 32-bit signed integer;
/// a value outside that range (or NaN) becomes `-2^31`, as the x86
/// conversion instruction yields.
pub fn seed_state(f: f64) -> u32 {
    let t = f.trunc();
    if t.is_nan() || !(-2_147_483_648.0..=2_147_483_647.0).contains(&t) {
        i32::MIN as u32
    } else {
        t as i32 as u32
    }
}

/// The next number of the stream, in [0, 1].
pub fn next(state: &mut u32) -> f64 {
    *state = state.wrapping_mul(MUL).wrapping_add(INC);
    f64::from(*state) / f64::from(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn draws(seed: f64, n: usize) -> Vec<String> {
        let mut s = seed_state(seed);
        (0..n).map(|_| format!("{:.16}", next(&mut s))).collect()
    }

    /// Values printed by POV-Ray 3.7 with `str(rand(S), 0, 16)`.
    #[test]
    fn matches_povray() {
        assert_eq!(
            draws(0.0, 3),
            [
                "0.0000028742942966",
                "0.4665636845088014",
                "0.2490702288339544"
            ]
        );
        assert_eq!(
            draws(1.0, 3),
            [
                "0.4219928752682155",
                "0.4871211982069353",
                "0.6658962156311368"
            ]
        );
        assert_eq!(
            draws(12345.0, 3),
            [
                "0.4665636845088014",
                "0.2490702288339544",
                "0.9658760421364280"
            ]
        );
        assert_eq!(
            draws(100000.0, 3),
            [
                "0.0000904409680726",
                "0.2179330192082406",
                "0.8477402422222635"
            ]
        );
        assert_eq!(
            draws(-1.0, 3),
            [
                "0.5780128735532083",
                "0.4460061708106673",
                "0.8322442422696027"
            ]
        );
        assert_eq!(draws(2.7, 1), ["0.8439828762421344"]);
        assert_eq!(draws(-2.7, 1), ["0.1560228725792893"]);
        assert_eq!(draws(7.0, 1), ["0.9539328806460678"]);
        assert_eq!(draws(2147483647.5, 1), ["0.0780128734367930"]);
        for out_of_range in [3e9, -3e9, 2147483648.0, 4294967301.0] {
            assert_eq!(draws(out_of_range, 1), ["0.5000028744107119"]);
        }
        assert_eq!(draws(42.0, 1001)[1000], "0.7660756864971657");
    }
}
