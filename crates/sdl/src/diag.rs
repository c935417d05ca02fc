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
            // Carets cover the span, clipped to its first line.
            let rest: String = text.chars().skip(col - 1).collect();
            let span_len = (self.span.end.saturating_sub(self.span.start)) as usize;
            let width = f
                .text
                .get(
                    self.span.start as usize
                        ..(self.span.start as usize + span_len).min(f.text.len()),
                )
                .map_or(1, |s| s.chars().take_while(|&c| c != '\n').count())
                .clamp(1, rest.chars().count().max(1));
            let lead: String = text
                .chars()
                .take(col - 1)
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            out.push_str(&format!(
                "{num} | {text}\n{pad} | {lead}{}\n",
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
}
