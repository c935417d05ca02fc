//! The lexer accepts any text: tokens or a located diagnostic, no panic.
//! The skipping lexer (used for false `#if` branches) reads the same
//! tokens with the same spans and fails at the same place.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sdl::lexer::{next_token, skip_token, Interner, Tok};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut interner = Interner::default();
    let whole = sdl::lexer::lex(0, &text, &mut interner);
    if let Ok(tokens) = &whole {
        // Every span lies inside the text and the stream ends with Eof.
        assert!(tokens.iter().all(|t| t.span.end as usize <= text.len()));
        assert!(tokens.last().is_some_and(|t| t.tok == Tok::Eof));
    }
    let mut fresh = Interner::default();
    let (mut a, mut b) = (0usize, 0usize);
    loop {
        let read = next_token(0, &text, &mut a, &mut fresh);
        let skipped = skip_token(0, &text, &mut b, &fresh);
        assert_eq!(a, b, "cursor positions differ");
        match (read, skipped) {
            (Ok(r), Ok(s)) => {
                assert_eq!(r.span, s.span);
                assert_eq!(
                    std::mem::discriminant(&r.tok),
                    std::mem::discriminant(&s.tok)
                );
                if let (Tok::Directive(x), Tok::Directive(y)) = (r.tok, s.tok) {
                    // Known names are found without interning.
                    assert_eq!(x, y);
                }
                if r.tok == Tok::Eof {
                    break;
                }
            }
            (Err(r), Err(s)) => {
                assert_eq!(r.span, s.span);
                assert_eq!(r.message, s.message);
                assert!(whole.is_err());
                break;
            }
            (r, s) => panic!("next_token {r:?} but skip_token {s:?}"),
        }
    }
});
