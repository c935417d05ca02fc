//! The lexer accepts any text: tokens or a located diagnostic, no panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut interner = sdl::lexer::Interner::default();
    if let Ok(tokens) = sdl::lexer::lex(0, &text, &mut interner) {
        // Every span lies inside the text and the stream ends with Eof.
        assert!(tokens.iter().all(|t| t.span.end as usize <= text.len()));
        assert!(tokens.last().is_some_and(|t| t.tok == sdl::lexer::Tok::Eof));
    }
});
