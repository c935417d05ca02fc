//! Diagnostics as data, rendered in one place like rustc:
//!
//! ```text
//! scene.pov:12:7: error: expected ',' but found '}'
//!    12 | sphere { <0,0,0> 1 }
//!       |       ^
//! note: in macro Foo, called at a.pov:12:3
//! note: included from b.pov:3:1
//! ```

use crate::source::{SourceMap, Span};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub span: Span,
    pub message: String,
    /// Free-form notes first, then the macro-call and include chain, innermost first.
    pub notes: Vec<Note>,
}

/// A note under a diagnostic, optionally pointing at a location.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    pub message: String,
    pub span: Option<Span>,
}

impl Diagnostic {
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            span,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            span,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    pub fn with_note(mut self, message: impl Into<String>, span: Option<Span>) -> Self {
        self.notes.push(Note {
            message: message.into(),
            span,
        });
        self
    }

    /// The rustc-like text, without colour, ending in a newline.
    pub fn render(&self, sources: &SourceMap) -> String {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let mut out = format!(
            "{}: {}: {}\n",
            sources.location(self.span),
            kind,
            self.message
        );
        if let Some(f) = sources.file(self.span.file) {
            let (line, col) = f.line_col(self.span.start);
            let text = f.line_text(line);
            let num = line.to_string();
            let pad = " ".repeat(num.len());
            // Carets cover the span, clipped to its first line. A long line
            // (generated scenes put a whole scene on one) is shown as a
            // window around the caret, its cut ends marked with "...".
            let chars: Vec<char> = text.chars().collect();
            let c0 = (col - 1).min(chars.len());
            let (from, to) = if chars.len() <= MAX_SHOWN {
                (0, chars.len())
            } else {
                let from = c0.saturating_sub(SHOWN_BEFORE).min(chars.len() - MAX_SHOWN);
                (from, from + MAX_SHOWN)
            };
            let head = if from > 0 { "..." } else { "" };
            let tail = if to < chars.len() { "..." } else { "" };
            let shown: String = chars[from..to].iter().collect();
            let span_len = (self.span.end.saturating_sub(self.span.start)) as usize;
            let width = f
                .text
                .get(
                    self.span.start as usize
                        ..(self.span.start as usize + span_len).min(f.text.len()),
                )
                .map_or(1, |s| s.chars().take_while(|&c| c != '\n').count())
                .clamp(1, to.saturating_sub(c0).max(1));
            let lead: String = " ".repeat(head.len())
                + &chars[from..c0]
                    .iter()
                    .map(|&c| if c == '\t' { '\t' } else { ' ' })
                    .collect::<String>();
            out.push_str(&format!(
                "{num} | {head}{shown}{tail}\n{pad} | {lead}{}\n",
                "^".repeat(width)
            ));
        }
        for n in &self.notes {
            match n.span {
                Some(s) => out.push_str(&format!("note: {} {}\n", n.message, sources.location(s))),
                None => out.push_str(&format!("note: {}\n", n.message)),
            }
        }
        out
    }
}

/// The most characters of a source line shown under a diagnostic, and how
/// many of them come before the caret when the line is cut.
const MAX_SHOWN: usize = 160;
const SHOWN_BEFORE: usize = 60;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_caret_under_span() {
        let mut m = SourceMap::new();
        let id = m.add(
            "s.pov".into(),
            "s.pov".into(),
            "sphere { <0,0,0> 1 }\n".into(),
        );
        let d = Diagnostic::error(Span::new(id, 17, 18), "expected ','")
            .with_note("included from", Some(Span::new(id, 0, 1)));
        assert_eq!(
            d.render(&m),
            "s.pov:1:18: error: expected ','\n1 | sphere { <0,0,0> 1 }\n  |                  ^\nnote: included from s.pov:1:1\n"
        );
    }

    #[test]
    fn a_long_line_is_shown_as_a_window_around_the_caret() {
        let mut m = SourceMap::new();
        let line = format!("{}sphere {{ 0 1 }}{}", "x ".repeat(500), " y".repeat(500));
        let id = m.add("l.pov".into(), "l.pov".into(), format!("{line}\n").into());
        // The '1' after "sphere { 0 ".
        let at = 1000 + 11;
        let d = Diagnostic::error(Span::new(id, at, at + 1), "expected ','");
        let shown = format!("...{}...", &line[at as usize - 60..at as usize + 100]);
        assert_eq!(
            d.render(&m),
            format!(
                "l.pov:1:{}: error: expected ','\n1 | {shown}\n  | {}^\n",
                at + 1,
                " ".repeat(63)
            )
        );
        // Near the start only the end is cut.
        let d = Diagnostic::error(Span::new(id, 2, 3), "here");
        assert!(d
            .render(&m)
            .contains(&format!("1 | {}...\n  |   ^\n", &line[..160])));
    }
}
