//! Where a frame's raw tokens come from.
//!
//! A file is read by a lexer cursor: one token of lookahead is kept (so the
//! parser can peek through `&self`), and nothing else of the file is held
//! but its text. Positions in a file are byte offsets of token starts.
//!
//! `#while` and `#for` jump back to the start of their body. The first jump
//! back lexes the body once more into a log, and later iterations replay the
//! log instead of lexing again; the log holds one loop body at a time (the
//! outermost one jumped to) and is dropped when no loop of the frame runs.
//!
//! A macro body is a token slice, lexed from the file's text on the
//! macro's first call (`#macro` only scans to its `#end`, interning
//! nothing). Positions in it are indices.

use std::rc::Rc;
use std::sync::Arc;

use crate::diag::Diagnostic;
use crate::lexer::{next_token, next_token_into, skip_to_directive, Interner, Tok, Token};
use crate::source::{FileId, Span};

/// A file being read token by token.
pub(super) struct TextCursor {
    text: Arc<str>,
    file: FileId,
    /// Byte offset where lexing continues after `next`.
    after: usize,
    /// The token lexed ahead (`None` only while a skip is lexing). An error
    /// is kept until the token is fetched, so that it is reported in order.
    next: Option<Result<Token, Box<Diagnostic>>>,
    /// Offset where `next` was lexed from.
    next_from: usize,
    /// Tokens of a loop body, in text order and contiguous.
    log: Vec<Token>,
    /// While replaying: the index in `log` of the next token.
    replay: Option<usize>,
}

impl TextCursor {
    pub(super) fn new(file: FileId, text: Arc<str>, interner: &mut Interner) -> Self {
        let mut c = TextCursor {
            text,
            file,
            after: 0,
            next: None,
            next_from: 0,
            log: Vec::new(),
            replay: None,
        };
        c.lex_next(0, interner);
        c
    }

    fn lex_next(&mut self, from: usize, interner: &mut Interner) {
        self.next_from = from;
        self.after = from;
        self.next = Some(next_token(self.file, &self.text, &mut self.after, interner));
    }

    /// Byte offset after the last logged token: where lexing resumes when
    /// the replay runs out.
    fn log_end(&self) -> usize {
        self.log.last().map_or(0, |t| t.span.end as usize)
    }

    fn peek(&self) -> Option<Tok> {
        if let Some(i) = self.replay {
            return Some(self.log[i].tok);
        }
        match &self.next {
            Some(Ok(t)) => Some(t.tok),
            _ => None,
        }
    }

    /// The next token when it is at hand (the lookahead, not the end and
    /// not an error: those go through `fetch`), stored in `out`; whether
    /// there was one.
    #[inline(always)]
    fn fetch_ready(&mut self, interner: &mut Interner, out: &mut Option<Token>) -> bool {
        if let Some(i) = self.replay {
            // A loop body's replay; its last token goes through `fetch`,
            // which lexes on after the log.
            if i + 1 >= self.log.len() {
                return false;
            }
            *out = Some(self.log[i]);
            self.replay = Some(i + 1);
            return true;
        }
        // The token goes to `out` before the next one is lexed straight
        // into the lookahead slot: storing a whole `Option<Result<..>>`
        // would drop the old one (a call), and a token returned by value
        // was copied three times more.
        let Some(Ok(slot)) = &mut self.next else {
            return false;
        };
        if matches!(slot.tok, Tok::Eof) {
            return false;
        }
        *out = Some(*slot);
        self.next_from = self.after;
        if let Err(e) = next_token_into(self.file, &self.text, &mut self.after, interner, slot) {
            self.next = Some(Err(e));
        }
        true
    }

    /// The next token; at the end of the file `Eof`, again and again.
    fn fetch(&mut self, interner: &mut Interner) -> Result<Token, Box<Diagnostic>> {
        if let Some(i) = self.replay {
            let t = self.log[i];
            if i + 1 < self.log.len() {
                self.replay = Some(i + 1);
            } else {
                self.replay = None;
                self.lex_next(self.log_end(), interner);
            }
            return Ok(t);
        }
        let t = match self.next.take() {
            Some(r) => r?,
            None => next_token(self.file, &self.text, &mut self.after, interner)?,
        };
        if t.tok == Tok::Eof {
            self.next = Some(Ok(t));
        } else {
            let from = self.after;
            self.lex_next(from, interner);
        }
        Ok(t)
    }

    /// The next directive of a skip, or `Eof`: logged and looked-ahead
    /// tokens first, then text scanned without making tokens.
    fn directive_skipping(&mut self, interner: &Interner) -> Result<Token, Box<Diagnostic>> {
        while let Some(i) = self.replay {
            let t = self.log[i];
            if i + 1 < self.log.len() {
                self.replay = Some(i + 1);
            } else {
                self.replay = None;
                self.after = self.log_end();
                self.next = None;
            }
            if matches!(t.tok, Tok::Directive(_)) {
                return Ok(t);
            }
        }
        if let Some(r) = self.next.take() {
            let t = r?;
            match t.tok {
                Tok::Eof => {
                    self.next = Some(Ok(t));
                    return Ok(t);
                }
                Tok::Directive(_) => return Ok(t),
                _ => {}
            }
        }
        let t = skip_to_directive(self.file, &self.text, &mut self.after, interner)?;
        if t.tok == Tok::Eof {
            self.next = Some(Ok(t));
        }
        Ok(t)
    }

    /// Lexes the lookahead again after a skip.
    fn end_skip(&mut self, interner: &mut Interner) {
        if self.replay.is_none() && self.next.is_none() {
            self.lex_next(self.after, interner);
        }
    }

    /// Offset of the next token.
    fn next_pos(&self) -> usize {
        match (self.replay, &self.next) {
            (Some(i), _) => self.log[i].span.start as usize,
            (None, Some(Ok(t))) => t.span.start as usize,
            (None, Some(Err(_))) => self.next_from,
            (None, None) => self.after,
        }
    }

    /// Continues at the token that starts at byte `pos` (a loop's start).
    fn jump(&mut self, pos: usize, interner: &mut Interner) -> Result<(), Box<Diagnostic>> {
        let covered = self
            .log
            .first()
            .is_some_and(|f| f.span.start as usize <= pos && pos < self.log_end());
        if covered {
            if let Ok(i) = self
                .log
                .binary_search_by_key(&pos, |t| t.span.start as usize)
            {
                self.replay = Some(i);
                return Ok(());
            }
        }
        // Log the text from `pos` up to everything lexed so far.
        let frontier = if self.replay.is_some() {
            self.log_end()
        } else {
            self.next_pos()
        };
        self.log.clear();
        let mut at = pos;
        while at < frontier {
            let t = next_token(self.file, &self.text, &mut at, interner)?;
            if t.tok == Tok::Eof || t.span.start as usize >= frontier {
                break;
            }
            self.log.push(t);
        }
        if self.log.is_empty() {
            self.replay = None;
            self.lex_next(pos, interner);
        } else {
            self.replay = Some(0);
        }
        Ok(())
    }

    /// Drops the loop log (no loop of this file runs any more).
    fn drop_log(&mut self, interner: &mut Interner) {
        if self.log.is_empty() {
            return;
        }
        if self.replay.is_some() {
            let pos = self.next_pos();
            self.replay = None;
            self.lex_next(pos, interner);
        }
        self.log = Vec::new();
    }
}

/// The tokens of one open frame.
pub(super) enum Source {
    Text(TextCursor),
    /// A macro body: `toks[pos..end]` are still to come.
    Tokens {
        toks: Rc<[Token]>,
        pos: usize,
        end: usize,
    },
}

impl Source {
    /// The next token, or `None` when the frame is exhausted. The bottom
    /// file keeps answering `Eof` (the caller decides).
    #[inline]
    pub(super) fn fetch(&mut self, interner: &mut Interner) -> Result<Token, Box<Diagnostic>> {
        match self {
            Source::Text(c) => c.fetch(interner),
            Source::Tokens { toks, pos, end } => {
                if *pos < *end {
                    *pos += 1;
                    Ok(toks[*pos - 1])
                } else {
                    Ok(Token {
                        tok: Tok::Eof,
                        span: toks
                            .get(*end)
                            .or(toks.last())
                            .map_or(Span::default(), |t| Span {
                                start: t.span.end,
                                ..t.span
                            }),
                    })
                }
            }
        }
    }

    /// What `fetch` gives when that is a token of the frame, neither its
    /// end nor an error: the parser's fast path, inlined where it reads.
    /// The token goes to `out` (the parser's lookahead slot, which is
    /// empty); the result says whether there was one.
    #[inline(always)]
    pub(super) fn fetch_ready(&mut self, interner: &mut Interner, out: &mut Option<Token>) -> bool {
        match self {
            Source::Text(c) => c.fetch_ready(interner, out),
            Source::Tokens { toks, pos, end } => {
                if *pos < *end {
                    *out = Some(toks[*pos]);
                    *pos += 1;
                    true
                } else {
                    false
                }
            }
        }
    }

    /// The next token without consuming it: `Eof` at the end, `None` when
    /// lexing it failed (the error comes with `fetch`).
    #[inline]
    pub(super) fn peek(&self) -> Option<Tok> {
        match self {
            Source::Text(c) => c.peek(),
            Source::Tokens { toks, pos, end } => {
                Some(if pos < end { toks[*pos].tok } else { Tok::Eof })
            }
        }
    }

    /// For scanning over a skipped block (a false branch, a macro
    /// definition): the next directive or the end of the frame (`Eof`),
    /// the tokens between left out; names are not interned.
    pub(super) fn directive_skipping(
        &mut self,
        interner: &mut Interner,
    ) -> Result<Token, Box<Diagnostic>> {
        match self {
            Source::Text(c) => c.directive_skipping(interner),
            Source::Tokens { .. } => loop {
                let t = self.fetch(interner)?;
                if matches!(t.tok, Tok::Directive(_) | Tok::Eof) {
                    return Ok(t);
                }
            },
        }
    }

    pub(super) fn end_skip(&mut self, interner: &mut Interner) {
        if let Source::Text(c) = self {
            c.end_skip(interner);
        }
    }

    /// Position of the next token: a byte offset in a file, an index in a
    /// macro body.
    pub(super) fn next_pos(&self) -> usize {
        match self {
            Source::Text(c) => c.next_pos(),
            Source::Tokens { pos, .. } => *pos,
        }
    }

    /// Position of the token just fetched, whose span is `span`.
    pub(super) fn last_pos(&self, span: Span) -> usize {
        match self {
            Source::Text(_) => span.start as usize,
            Source::Tokens { pos, .. } => pos.saturating_sub(1),
        }
    }

    /// Continues at a position given by `next_pos` or `last_pos`.
    pub(super) fn jump(
        &mut self,
        to: usize,
        interner: &mut Interner,
    ) -> Result<(), Box<Diagnostic>> {
        match self {
            Source::Text(c) => c.jump(to, interner),
            Source::Tokens { pos, .. } => {
                *pos = to;
                Ok(())
            }
        }
    }

    pub(super) fn drop_log(&mut self, interner: &mut Interner) {
        if let Source::Text(c) = self {
            c.drop_log(interner);
        }
    }

    /// Whether the next token is the end of the frame.
    pub(super) fn at_end(&self) -> bool {
        match self {
            Source::Text(c) => c.peek() == Some(Tok::Eof),
            Source::Tokens { pos, end, .. } => pos >= end,
        }
    }

    /// The text a file frame is read from, if this is one.
    pub(super) fn text(&self) -> Option<Arc<str>> {
        match self {
            Source::Text(c) => Some(c.text.clone()),
            Source::Tokens { .. } => None,
        }
    }

    /// The cached tokens a macro body is read from, if this is one.
    pub(super) fn tokens(&self) -> Option<Rc<[Token]>> {
        match self {
            Source::Tokens { toks, .. } => Some(toks.clone()),
            Source::Text(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text_source(text: &str, i: &mut Interner) -> Source {
        Source::Text(TextCursor::new(0, text.into(), i))
    }

    fn nums(s: &mut Source, i: &mut Interner, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| match s.fetch(i).unwrap().tok {
                Tok::Num(v) => v,
                other => panic!("{other:?}"),
            })
            .collect()
    }

    #[test]
    fn jumps_back_replay_the_log_then_lex_on() {
        let mut i = Interner::default();
        let mut s = text_source("0 1 2 3 4 5", &mut i);
        assert_eq!(nums(&mut s, &mut i, 1), [0.0]);
        let loop_start = s.next_pos();
        assert_eq!(nums(&mut s, &mut i, 3), [1.0, 2.0, 3.0]);
        s.jump(loop_start, &mut i).unwrap();
        let Source::Text(c) = &s else { panic!() };
        assert_eq!(c.log.len(), 3);
        assert_eq!(nums(&mut s, &mut i, 3), [1.0, 2.0, 3.0]);
        // An inner jump inside the logged range replays without lexing.
        s.jump(loop_start + 2, &mut i).unwrap();
        assert_eq!(nums(&mut s, &mut i, 4), [2.0, 3.0, 4.0, 5.0]);
        assert_eq!(s.fetch(&mut i).unwrap().tok, Tok::Eof);
        assert!(s.at_end());
    }

    #[test]
    fn a_jump_before_the_log_relogs_the_larger_range() {
        let mut i = Interner::default();
        let mut s = text_source("0 1 2 3 4", &mut i);
        let outer = s.next_pos();
        nums(&mut s, &mut i, 2);
        let inner = s.next_pos();
        nums(&mut s, &mut i, 2);
        s.jump(inner, &mut i).unwrap();
        nums(&mut s, &mut i, 1);
        s.jump(outer, &mut i).unwrap();
        assert_eq!(nums(&mut s, &mut i, 5), [0.0, 1.0, 2.0, 3.0, 4.0]);
        s.drop_log(&mut i);
        let Source::Text(c) = &s else { panic!() };
        assert!(c.log.is_empty());
    }

    #[test]
    fn dropping_the_log_mid_replay_keeps_the_position() {
        let mut i = Interner::default();
        let mut s = text_source("0 1 2 3", &mut i);
        let start = s.next_pos();
        nums(&mut s, &mut i, 3);
        s.jump(start, &mut i).unwrap();
        nums(&mut s, &mut i, 1);
        s.drop_log(&mut i);
        assert_eq!(nums(&mut s, &mut i, 3), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn skipping_then_reading_again() {
        let mut i = Interner::default();
        let mut s = text_source("a b \"s\" qq #end c", &mut i);
        s.fetch(&mut i).unwrap();
        // The lookahead `b` is passed over, the rest is scanned unlexed.
        let end = s.directive_skipping(&mut i).unwrap();
        assert_eq!(end.tok, Tok::Directive(i.get("end").unwrap()));
        assert_eq!(i.get("qq"), None);
        s.end_skip(&mut i);
        let c = s.fetch(&mut i).unwrap();
        assert_eq!(c.tok, Tok::Ident(i.get("c").unwrap()));
    }

    #[test]
    fn skipping_through_a_replayed_loop_body() {
        let mut i = Interner::default();
        let mut s = text_source("a #x b #end c #y", &mut i);
        s.fetch(&mut i).unwrap();
        let body = s.next_pos();
        for _ in 0..3 {
            s.fetch(&mut i).unwrap();
        }
        s.jump(body, &mut i).unwrap();
        let x = s.directive_skipping(&mut i).unwrap();
        assert_eq!((x.span.start, x.span.end), (2, 4));
        let end = s.directive_skipping(&mut i).unwrap();
        assert_eq!(end.tok, Tok::Directive(i.get("end").unwrap()));
        // Past the log, scanning goes on in the text.
        let y = s.directive_skipping(&mut i).unwrap();
        assert_eq!((y.span.start, y.span.end), (14, 16));
        assert_eq!(s.directive_skipping(&mut i).unwrap().tok, Tok::Eof);
        s.end_skip(&mut i);
        assert_eq!(s.fetch(&mut i).unwrap().tok, Tok::Eof);
    }

    #[test]
    fn lex_errors_wait_for_their_token() {
        let mut i = Interner::default();
        let mut s = text_source("1 @", &mut i);
        assert_eq!(s.fetch(&mut i).unwrap().tok, Tok::Num(1.0));
        assert_eq!(s.peek(), None);
        let e = s.fetch(&mut i).unwrap_err();
        assert_eq!(e.span.start, 2);
    }
}
