//! The whole front end accepts any text: a scene or a located diagnostic,
//! never a panic, a stack overflow or an unbounded run (the token budget
//! stands in for the scene's right to loop forever). Nothing is written:
//! `#fopen ... write` is refused (the scene folder, the fuzzer's working
//! folder, is read-only to it), so mutated file names leave no files behind.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let opts = sdl::ParseOptions {
        max_tokens: 200_000,
        max_memory: 64 << 20,
        scene_dir_writable: false,
        ..sdl::ParseOptions::default()
    };
    if let Err(e) = sdl::parse_str("fuzz.pov", &text, &opts) {
        // A panic on the parser thread comes back as this exact message.
        assert_ne!(e.error.message, "the parser panicked");
    }
});
