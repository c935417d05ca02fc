//! `seed()` and `rand()` streams.
//!
//! TODO(issue 3): this is a placeholder linear congruential stream, not yet
//! POV-Ray's; the exact generator is to be found by experiment with
//! `#debug str(rand(S), 0, 10)`, described in docs/sdl-rand.md, then coded.
//! Scenes that place objects with `rand` parse, but place them differently.

/// The state of a stream made by `seed(F)`.
pub fn seed_state(f: f64) -> u32 {
    f as i64 as u32
}

/// The next number of the stream, in [0, 1].
pub fn next(state: &mut u32) -> f64 {
    *state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
    f64::from((*state >> 16) & 0x7fff) / 32767.0
}
