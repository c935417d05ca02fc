//! Language directives, expanded as the token stream is read:
//!
//! ```pov
//! #include "colors.inc"
//! #declare Name = VALUE;          #local Name = VALUE;     #undef Name
//! #declare A[1][2] = VALUE;
//! #if (C) ... #elseif (D) ... #else ... #end    #ifdef (Name) ... #end
//! #switch (V) #case (1) ... #break #range (2, 4) ... #else ... #end
//! #while (C) ... #end               #for (I, 0, 10 [, STEP]) ... #end
//! #macro Name(A, optional B) ... #end
//! #version 3.7;   #default { finish { ambient 0.2 } }
//! #debug "text"   #warning "text"   #error "text"
//! #fopen F "name" read|write|append   #read (F, A, B)   #write (F, "x", A)   #fclose F
//! ```
//!
//! Skipped branches are scanned without evaluation (and, in a file, without
//! interning), counting nested blocks. A `#while` is re-run by jumping back
//! to its directive, a `#for` to the token after its `)`.

use std::rc::Rc;

use super::{Cond, DeclGuard, FrameKind, PResult, Parser};
use crate::lexer::{Interner, Punct, Sym, Tok};
use crate::source::Span;
use crate::value::{Array, FileHandle, Macro, MacroBody, Num, Value};

/// What a skip stops at (always also at the block's `#end`).
#[derive(Clone, Copy, PartialEq)]
enum Skip {
    /// A false `#if` branch: stop at `#else`, `#elseif` or `#end`.
    Branch,
    /// Stop only at the matching `#end`.
    ToEnd,
    /// Looking for a matching case: `#case`, `#range`, `#else`, `#end`.
    Case,
}

impl<'o> Parser<'o> {
    pub(super) fn directive(&mut self, d: Sym, span: Span) -> PResult<()> {
        let name = match Interner::keyword(d) {
            Some(k) => k,
            None => {
                return Err(self.err(
                    span,
                    format!("unknown directive '#{}'", self.interner.str(d)),
                ))
            }
        };
        match name {
            "declare" | "local" => self.declare(name == "local", span),
            "undef" => {
                let t = self.raw_next()?;
                match t.tok {
                    Tok::Ident(s) => {
                        self.undef(s);
                        Ok(())
                    }
                    _ => Err(self.err(t.span, "expected an identifier after #undef")),
                }
            }
            "include" => self.include(span),
            "if" => {
                let c = self.cond_float()?;
                self.branch(c, span)
            }
            "ifdef" | "ifndef" => {
                let defined = self.ifdef_test()?;
                self.branch(defined == (name == "ifdef"), span)
            }
            "elseif" | "else" => self.else_in_running_block(name, span),
            "end" => self.end(span),
            "while" => {
                let pos = self.frames.last().map_or(0, |f| f.src.last_pos(span));
                let c = self.cond_float()?;
                if c {
                    self.conds.push(Cond::While { pos, span });
                    Ok(())
                } else {
                    self.skip(Skip::ToEnd, span)?;
                    self.loop_finished();
                    Ok(())
                }
            }
            "for" => self.for_loop(span),
            "switch" => {
                let v = self.cond_float_value()?;
                self.conds.push(Cond::Switch {
                    value: v,
                    matched: false,
                    span,
                });
                self.seek_case(span)
            }
            "case" | "range" => self.case_in_running_block(span),
            "break" => self.break_block(span),
            "macro" => self.define_macro(span),
            "version" => {
                let v = self.parse_float()?;
                self.eat(Punct::Semi)?;
                self.version = v;
                self.scene.version = v;
                if self.scene.declared_version.is_none() {
                    self.scene.declared_version = Some(v);
                }
                Ok(())
            }
            "default" => self.default_directive(),
            "debug" | "render" | "statistics" => {
                let s = self.parse_string()?;
                self.debug_output.push(s.to_string());
                Ok(())
            }
            "warning" => {
                let s = self.parse_string()?;
                self.warn(span, format!("#warning: {s}"));
                Ok(())
            }
            "error" => {
                let s = self.parse_string()?;
                Err(self.err(span, format!("#error: {s}")))
            }
            "fopen" => self.fopen(span),
            "fclose" => {
                let t = self.raw_next()?;
                if let Tok::Ident(s) = t.tok {
                    if let Some(Value::File(f)) = self.lookup(s) {
                        crate::outfile::close_handle(&mut f.borrow_mut())
                            .map_err(|e| self.err(t.span, e))?;
                        self.files_changed();
                    }
                    self.undef(s);
                }
                Ok(())
            }
            "read" => self.read_directive(span),
            "write" => self.write_directive(span),
            _ => Err(self.err(span, format!("unknown directive '#{name}'"))),
        }
    }

    pub(crate) fn directive_pub(&mut self, d: Sym, span: Span) -> PResult<()> {
        self.directive(d, span)
    }

    /// Position of the next token in the current frame.
    fn frame_pos(&self) -> usize {
        self.frames.last().map_or(0, |f| f.src.next_pos())
    }

    /// Continues the current frame at `pos` (a loop's start).
    fn set_frame_pos(&mut self, pos: usize) -> PResult<()> {
        if let Some(f) = self.frames.last_mut() {
            if let Err(mut d) = f.src.jump(pos, &mut self.interner) {
                self.add_backtrace(&mut d);
                return Err(d);
            }
        }
        Ok(())
    }

    /// After a loop ended: when no other loop of the frame runs, its replay
    /// log is dropped.
    fn loop_finished(&mut self) {
        let Some(f) = self.frames.last_mut() else {
            return;
        };
        let running = self.conds[f.cond_base.min(self.conds.len())..]
            .iter()
            .any(|c| matches!(c, Cond::While { .. } | Cond::For { .. }));
        if !running {
            f.src.drop_log(&mut self.interner);
        }
    }

    fn cond_float_value(&mut self) -> PResult<f64> {
        self.paren_float()
    }

    /// A directive's `(condition)`, read without looking past the `)` so
    /// that the block's first directive runs only if the branch is taken.
    fn cond_float(&mut self) -> PResult<bool> {
        Ok(self.paren_float()? != 0.0)
    }

    fn ifdef_test(&mut self) -> PResult<bool> {
        self.expect(Punct::LParen)?;
        let t = self.raw_next()?;
        let Tok::Ident(s) = t.tok else {
            return Err(self.err(t.span, "expected an identifier in #ifdef"));
        };
        let mut defined = self.is_defined(s);
        // `#ifdef (A[i])` tests one array element.
        if self.raw_peek() == Some(Tok::P(Punct::LBrack)) {
            let arr = self.lookup(s).cloned();
            let mut idx = Vec::new();
            while self.eat(Punct::LBrack)? {
                idx.push(self.parse_float()?);
                self.expect(Punct::RBrack)?;
            }
            defined = match arr {
                Some(Value::Array(a)) => flat_index(&a, &idx)
                    .and_then(|i| a.data.get(i))
                    .is_some_and(|e| e.is_some()),
                _ => false,
            };
        }
        self.expect(Punct::RParen)?;
        Ok(defined)
    }

    fn branch(&mut self, taken: bool, span: Span) -> PResult<()> {
        if taken {
            self.conds.push(Cond::If { span });
            return Ok(());
        }
        loop {
            let (stop, at) = self.skip(Skip::Branch, span)?;
            match stop {
                "else" => {
                    self.conds.push(Cond::If { span: at });
                    return Ok(());
                }
                "elseif" => {
                    if self.cond_float()? {
                        self.conds.push(Cond::If { span: at });
                        return Ok(());
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// `#else`/`#elseif` met while running a taken branch: the rest of the
    /// block is skipped.
    fn else_in_running_block(&mut self, name: &str, span: Span) -> PResult<()> {
        let base = self.frames.last().map_or(0, |f| f.cond_base);
        match self.conds.last() {
            Some(Cond::If { .. }) if self.conds.len() > base => {
                self.conds.pop();
                self.skip(Skip::ToEnd, span).map(|_| ())
            }
            // In a switch, `#else` after a taken case falls through.
            Some(Cond::Switch { .. }) if name == "else" && self.conds.len() > base => Ok(()),
            _ => Err(self.err(span, format!("#{name} without #if"))),
        }
    }

    fn end(&mut self, span: Span) -> PResult<()> {
        let base = self.frames.last().map_or(0, |f| f.cond_base);
        if self.conds.len() <= base {
            return Err(self.err(span, "#end without a block to close"));
        }
        match self.conds.pop() {
            Some(Cond::While { pos, .. }) => self.set_frame_pos(pos),
            Some(Cond::For {
                pos,
                var,
                end,
                step,
                span: fspan,
            }) => {
                let v = match self.lookup(var) {
                    Some(Value::Num(Num::Float(v))) => *v,
                    _ => return Err(self.err(fspan, "the #for loop variable is no longer a float")),
                };
                let next = v + step;
                if for_continues(next, end, step) {
                    self.set_var(false, var, Value::Num(Num::Float(next)));
                    self.conds.push(Cond::For {
                        pos,
                        var,
                        end,
                        step,
                        span: fspan,
                    });
                    self.set_frame_pos(pos)
                } else {
                    self.loop_finished();
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }

    fn for_loop(&mut self, span: Span) -> PResult<()> {
        self.expect(Punct::LParen)?;
        let t = self.raw_next()?;
        let Tok::Ident(var) = t.tok else {
            return Err(self.err(t.span, "expected the loop variable's name"));
        };
        if Interner::keyword(var).is_some() {
            return Err(self.err(t.span, "a keyword cannot be a loop variable"));
        }
        self.expect(Punct::Comma)?;
        let start = self.parse_float()?;
        self.expect(Punct::Comma)?;
        let end = self.parse_float()?;
        let step = if self.eat(Punct::Comma)? {
            self.parse_float()?
        } else {
            1.0
        };
        if self.cur.is_none() && self.raw_peek() == Some(Tok::P(Punct::RParen)) {
            self.raw_next()?;
        } else {
            self.expect(Punct::RParen)?;
        }
        if step == 0.0 {
            return Err(self.err(span, "#for step must not be 0"));
        }
        self.set_var(false, var, Value::Num(Num::Float(start)));
        if for_continues(start, end, step) {
            let pos = self.frame_pos();
            self.conds.push(Cond::For {
                pos,
                var,
                end,
                step,
                span,
            });
            Ok(())
        } else {
            self.skip(Skip::ToEnd, span)?;
            self.loop_finished();
            Ok(())
        }
    }

    /// After `#switch`: skip to the first case that matches.
    fn seek_case(&mut self, span: Span) -> PResult<()> {
        loop {
            let (stop, _) = self.skip(Skip::Case, span)?;
            let value = match self.conds.last() {
                Some(Cond::Switch { value, .. }) => *value,
                _ => return Ok(()),
            };
            let hit = match stop {
                "case" => {
                    let v = self.paren_float()?;
                    (v - value).abs() < 1e-10
                }
                "range" => {
                    self.expect(Punct::LParen)?;
                    let a = self.parse_float()?;
                    self.expect(Punct::Comma)?;
                    let b = self.parse_float()?;
                    self.close_paren()?;
                    a <= value && value <= b
                }
                "else" => true,
                _ => {
                    // The `#end` closed the switch.
                    self.conds.pop();
                    return Ok(());
                }
            };
            if hit {
                if let Some(Cond::Switch { matched, .. }) = self.conds.last_mut() {
                    *matched = true;
                }
                return Ok(());
            }
        }
    }

    /// A `)` read without looking past it (directive headers end there).
    fn close_paren(&mut self) -> PResult<()> {
        if self.cur.is_none() && self.raw_peek() == Some(Tok::P(Punct::RParen)) {
            self.raw_next()?;
            Ok(())
        } else {
            self.expect(Punct::RParen).map(|_| ())
        }
    }

    fn paren_float(&mut self) -> PResult<f64> {
        self.expect(Punct::LParen)?;
        let v = self.parse_full_float()?;
        self.close_paren()?;
        Ok(v)
    }

    /// `#case`/`#range` met while running a taken case: fall through.
    fn case_in_running_block(&mut self, span: Span) -> PResult<()> {
        match self.conds.last() {
            Some(Cond::Switch { .. }) => {
                self.expect(Punct::LParen)?;
                self.parse_float()?;
                if self.eat(Punct::Comma)? {
                    self.parse_float()?;
                }
                self.close_paren()
            }
            _ => Err(self.err(span, "#case outside #switch")),
        }
    }

    /// `#break`: leaves the innermost `#switch`, `#while` or `#for`.
    fn break_block(&mut self, span: Span) -> PResult<()> {
        let base = self.frames.last().map_or(0, |f| f.cond_base);
        let Some(k) = self.conds[base..].iter().rposition(|c| {
            matches!(
                c,
                Cond::Switch { .. } | Cond::While { .. } | Cond::For { .. }
            )
        }) else {
            return Err(self.err(span, "#break outside #switch, #while or #for"));
        };
        let n = self.conds.len() - (base + k);
        self.conds.truncate(base + k);
        for _ in 0..n {
            self.skip(Skip::ToEnd, span)?;
        }
        self.loop_finished();
        Ok(())
    }

    /// Scans raw tokens of the current frame to the stop named by `mode`,
    /// counting nested blocks; returns the directive that stopped it and its
    /// span, with the frame positioned after it.
    fn skip(&mut self, mode: Skip, from: Span) -> PResult<(&'static str, Span)> {
        let Some(f) = self.frames.last_mut() else {
            return Ok(("end", from));
        };
        let mut depth = 0u32;
        let result = loop {
            let t = match f.src.directive_skipping(&mut self.interner) {
                Ok(t) => t,
                Err(e) => break Err(e),
            };
            let stop = match t.tok {
                Tok::Eof => {
                    break Err(Box::new(crate::diag::Diagnostic::error(
                        from,
                        "this block has no #end",
                    )))
                }
                Tok::Directive(d) => match Interner::keyword(d) {
                    Some("if" | "ifdef" | "ifndef" | "while" | "for" | "switch" | "macro") => {
                        depth += 1;
                        None
                    }
                    Some("end") if depth > 0 => {
                        depth -= 1;
                        None
                    }
                    Some("end") => Some("end"),
                    Some(k @ ("else" | "elseif")) if depth == 0 && mode == Skip::Branch => Some(k),
                    Some(k @ ("case" | "range" | "else")) if depth == 0 && mode == Skip::Case => {
                        Some(k)
                    }
                    _ => None,
                },
                _ => None,
            };
            if let Some(k) = stop {
                break Ok((k, t.span));
            }
        };
        f.src.end_skip(&mut self.interner);
        result.map_err(|mut d| {
            self.add_backtrace(&mut d);
            d
        })
    }

    fn declare(&mut self, local: bool, span: Span) -> PResult<()> {
        let mut t = self.raw_next()?;
        // `#declare deprecated [once] "message" Name = ...`: the message is
        // for users of the identifier; strahl reads and drops it.
        if matches!(t.tok, Tok::Ident(s) if Interner::keyword(s) == Some("deprecated")) {
            if self.raw_peek_keyword() == Some("once") {
                self.raw_next()?;
            }
            self.parse_string()?;
            t = self.raw_next()?;
        }
        let Tok::Ident(name) = t.tok else {
            return Err(self.err(
                t.span,
                format!("expected an identifier but found {}", self.describe(t.tok)),
            ));
        };
        if let Some(k) = Interner::keyword(name) {
            return Err(self.err(t.span, format!("'{k}' is a keyword and cannot be declared")));
        }
        // The target table is fixed before the value is read: reading it may
        // run a macro whose frame is still open when the value ends.
        let target = if local {
            self.local_target(name)
        } else {
            self.declare_target(name)
        };
        // Array element assignment.
        let mut index = Vec::new();
        if self.raw_peek() == Some(Tok::P(Punct::LBrack)) {
            while self.eat(Punct::LBrack)? {
                index.push((self.parse_float()?, self.last_span()));
                self.expect(Punct::RBrack)?;
            }
        }
        self.expect(Punct::Eq)?;
        // POV-Ray 3.7 refuses to overwrite a function (in any visible
        // scope, array elements too) and to turn another kind of
        // identifier into a function; other changes of kind are allowed.
        let existing = self.declared_kind(name, &index);
        if existing == Some("function") {
            return Err(self.err(
                t.span,
                format!(
                    "'{}' is a function and cannot be redeclared; #undef it first",
                    self.interner.str(name)
                ),
            ));
        }
        let saved = self.decl_guard.replace(DeclGuard {
            frames: self.frames.len(),
            conds: self.conds.len(),
            armed: false,
        });
        let value = self.parse_rvalue();
        self.decl_guard = saved;
        let value = value?;
        if let (Value::Function(_), Some(kind)) = (&value, existing) {
            return Err(self.err(
                t.span,
                format!(
                    "'{}' is a {kind} identifier and cannot be redefined as a function",
                    self.interner.str(name)
                ),
            ));
        }
        let numeric = matches!(value, Value::Num(_));
        if index.is_empty() {
            self.charge(value.approx_size(), span)?;
            self.write_target(target, value);
        } else {
            self.assign_element(target, name, &index, value, t.span)?;
        }
        // A numeric value has already looked at the next token; others stop
        // at their closing brace, and the `;` is optional.
        if numeric {
            self.eat(Punct::Semi)?;
        } else if self.cur.is_none() && self.raw_peek() == Some(Tok::P(Punct::Semi)) {
            self.raw_next()?;
        } else if self.cur.map(|c| c.tok) == Some(Tok::P(Punct::Semi)) {
            self.bump();
        }
        Ok(())
    }

    /// The kind of value `name` (or its element at `index`) holds now, as
    /// `#declare` and `#local` would see it.
    fn declared_kind(&self, name: Sym, index: &[(f64, Span)]) -> Option<&'static str> {
        let v = self.lookup(name)?;
        if index.is_empty() {
            return Some(v.type_name());
        }
        let Value::Array(arr) = v else { return None };
        let idx: Vec<f64> = index.iter().map(|i| i.0).collect();
        let i = flat_index(arr, &idx)?;
        arr.data.get(i)?.as_ref().map(Value::type_name)
    }

    fn assign_element(
        &mut self,
        target: super::Target,
        name: Sym,
        index: &[(f64, Span)],
        value: Value,
        span: Span,
    ) -> PResult<()> {
        let nm = self.interner.str(name).to_string();
        if target.element.is_some() {
            return Err(self.err(
                span,
                format!("'{nm}' stands for an array element and cannot be indexed"),
            ));
        }
        let Some(Value::Array(arr)) = self.scopes.get_mut(target.depth, target.sym) else {
            return Err(self.err(span, format!("'{nm}' is not an array")));
        };
        let arr = Rc::make_mut(arr);
        let idx: Vec<f64> = index.iter().map(|i| i.0).collect();
        match flat_index(arr, &idx) {
            Some(i) if i < arr.data.len() => {
                arr.data[i] = Some(value);
                Ok(())
            }
            _ => {
                let dims = arr.dims.clone();
                Err(self.err(
                    index[0].1,
                    format!(
                        "index {:?} is outside the array '{nm}' of size {dims:?}",
                        idx
                    ),
                ))
            }
        }
    }

    fn include(&mut self, span: Span) -> PResult<()> {
        let name = self.parse_string()?;
        let path = self.find_readable(&name, span, &[".inc", ".pov"])?;
        let seen = self.file_cache.contains_key(&path);
        let (file, text) = self.load_file(&path, &name, span)?;
        // A file read before that is wrapped whole in `#ifndef (X) ... #end`
        // (every standard include is) does nothing once X is defined: it is
        // not read again. math.inc is included by transforms.inc, shapes.inc
        // and many scenes; each repeat used to lex its 16 KB to skip it.
        if seen {
            let guard = match self.include_guards.get(&file) {
                Some(g) => *g,
                None => {
                    let g = include_guard(file, &text, &mut self.interner);
                    self.include_guards.insert(file, g);
                    g
                }
            };
            if guard.is_some_and(|g| self.is_defined(g)) {
                return Ok(());
            }
        }
        let cursor = super::stream::TextCursor::new(file, text, &mut self.interner);
        self.push_frame(
            super::stream::Source::Text(cursor),
            file,
            FrameKind::Include { at: span },
            span,
        )
    }

    fn define_macro(&mut self, span: Span) -> PResult<()> {
        let t = self.raw_next()?;
        let Tok::Ident(name) = t.tok else {
            return Err(self.err(t.span, "expected the macro's name"));
        };
        if Interner::keyword(name).is_some() {
            return Err(self.err(t.span, "a keyword cannot name a macro"));
        }
        let lp = self.raw_next()?;
        if lp.tok != Tok::P(Punct::LParen) {
            return Err(self.err(lp.span, "expected '(' after the macro name"));
        }
        let mut params = Vec::new();
        loop {
            let p = self.raw_next()?;
            match p.tok {
                Tok::P(Punct::RParen) => break,
                Tok::P(Punct::Comma) => continue,
                Tok::Ident(s) if Interner::keyword(s) == Some("optional") => {
                    let q = self.raw_next()?;
                    let Tok::Ident(q) = q.tok else {
                        return Err(self.err(q.span, "expected a parameter name"));
                    };
                    params.push((q, true));
                }
                Tok::Ident(s) if Interner::keyword(s).is_none() => params.push((s, false)),
                _ => {
                    return Err(self.err(
                        p.span,
                        format!(
                            "expected a parameter name but found {}",
                            self.describe(p.tok)
                        ),
                    ))
                }
            }
        }
        let Some(f) = self.frames.last() else {
            return Ok(());
        };
        // A macro defined in a macro body is a slice of that body; one in a
        // file keeps the byte range of its body, lexed on the first call.
        let start = f.src.next_pos();
        let text = f.src.text();
        let tokens = f.src.tokens();
        let (_, end_span) = self.skip(Skip::ToEnd, span)?;
        let body = match (tokens, text) {
            (Some(toks), _) => {
                let end = self
                    .frames
                    .last()
                    .map_or(start, |f| f.src.last_pos(end_span));
                MacroBody::Tokens { toks, start, end }
            }
            (None, Some(text)) => MacroBody::Text {
                text,
                file: end_span.file,
                start,
                end: end_span.start as usize,
            },
            (None, None) => unreachable!("a frame is a file or a macro body"),
        };
        let m = Macro {
            name,
            params,
            body: std::cell::RefCell::new(body),
            span: t.span,
        };
        self.mark_macro_like(name);
        self.scopes.insert(0, name, Value::Macro(Rc::new(m)));
        Ok(())
    }

    pub(super) fn invoke_macro(&mut self, m: Rc<Macro>, at: Span) -> PResult<()> {
        let name = self.interner.str(m.name).to_string();
        if self.peek()? != Tok::P(Punct::LParen) {
            let t = self.peek_token()?;
            return Err(self.err(
                t.span,
                format!(
                    "expected '(' after macro {name} but found {}",
                    self.describe(t.tok)
                ),
            ));
        }
        self.bump();
        let mut args: Vec<Option<Value>> = Vec::new();
        if !self.at(Punct::RParen)? {
            loop {
                if self.eat(Punct::Comma)? {
                    args.push(None);
                    continue;
                }
                if self.at(Punct::RParen)? {
                    args.push(None);
                    break;
                }
                let v = self.macro_arg()?;
                args.push(Some(v));
                if self.eat(Punct::Comma)? {
                    if self.at(Punct::RParen)? {
                        break;
                    }
                    continue;
                }
                // POV-Ray makes the comma between arguments optional, as
                // between vector components: `Align(Obj -y, <0,0,0>)`.
                if self.at(Punct::RParen)? {
                    break;
                }
                if self.peek()? == Tok::Eof {
                    return self.unexpected("',' or ')' in the macro call");
                }
            }
        }
        // The ')' is consumed without fetching past it.
        self.bump();
        let call = at.to(self.last_span());
        if args.len() > m.params.len() && args[m.params.len()..].iter().any(|a| a.is_some()) {
            return Err(self.err(
                call,
                format!(
                    "macro {name} takes {} parameters but {} were given",
                    m.params.len(),
                    args.len()
                ),
            ));
        }
        for (i, (p, optional)) in m.params.iter().enumerate() {
            if args.get(i).is_none_or(|a| a.is_none()) && !optional {
                return Err(self.err(
                    call,
                    format!(
                        "macro {name} needs parameter '{}' (argument {})",
                        self.interner.str(*p),
                        i + 1
                    ),
                ));
            }
        }
        let (toks, pos, end) = self.macro_tokens(&m)?;
        self.push_frame(
            super::stream::Source::Tokens { toks, pos, end },
            m.span.file,
            FrameKind::Macro { name: m.name, at },
            at,
        )?;
        for ((p, _), a) in m.params.iter().zip(args) {
            if let Some(v) = a {
                self.mark_macro_like(*p);
                let top = self.scopes.len() - 1;
                self.scopes.insert(top, *p, v);
            }
        }
        Ok(())
    }

    /// The tokens of a macro's body, lexed (and interned) on its first call.
    fn macro_tokens(&mut self, m: &Macro) -> PResult<(Rc<[crate::lexer::Token]>, usize, usize)> {
        let mut body = m.body.borrow_mut();
        if let MacroBody::Text {
            text,
            file,
            start,
            end,
        } = &*body
        {
            // Room for a token per three bytes of text: the bodies of the
            // standard includes' macros have one per 4.5 bytes (median; one
            // in ten has more than one per 2.9), so most are lexed without
            // the doublings' copies, each into fresh memory (a 40-line
            // macro is 20 KB of tokens). What is left unused is never
            // touched, and it is freed when the tokens are copied into
            // the body's slice. (A scratch vector kept for all bodies saved
            // the copies too but kept its pages from other allocations:
            // five more page faults for double_illuminate.pov.)
            let mut toks = Vec::with_capacity((*end - *start) / 3 + 16);
            let mut pos = *start;
            loop {
                let t = crate::lexer::next_token(*file, text, &mut pos, &mut self.interner)
                    .map_err(|mut d| {
                        self.add_backtrace(&mut d);
                        d
                    })?;
                if t.tok == Tok::Eof || t.span.start as usize >= *end {
                    break;
                }
                toks.push(t);
            }
            let n = toks.len();
            *body = MacroBody::Tokens {
                toks: Rc::from(toks),
                start: 0,
                end: n,
            };
        }
        match &*body {
            MacroBody::Tokens { toks, start, end } => Ok((toks.clone(), *start, *end)),
            MacroBody::Text { .. } => unreachable!("lexed above"),
        }
    }

    /// A macro argument: a bare identifier or array element followed by
    /// `,` or `)` is passed by reference (the macro may `#declare` it;
    /// measured: `#macro M(X) #declare X = 5; #end M(A[1])` sets A[1],
    /// with the index taken at the call); anything else by value.
    fn macro_arg(&mut self) -> PResult<Value> {
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if Interner::keyword(s).is_none() {
                match self.raw_peek() {
                    Some(Tok::P(Punct::Comma | Punct::RParen))
                        if !matches!(self.lookup(s), Some(Value::Macro(_))) =>
                    {
                        self.bump();
                        let target = self.declare_target(s);
                        return Ok(Value::Alias(target.depth, target.sym, target.element));
                    }
                    Some(Tok::P(Punct::LBrack)) => {
                        if let Some(Value::Array(a)) = self.lookup(s) {
                            let a = Value::Array(a.clone());
                            self.bump();
                            let (e, flat) = self.index_element(a, s, t.span)?;
                            let target = self.declare_target(s);
                            if let (Some(i), None, Some(Tok::P(Punct::Comma | Punct::RParen))) =
                                (flat, target.element, self.raw_peek())
                            {
                                return Ok(Value::Alias(target.depth, target.sym, Some(i)));
                            }
                            return self.continue_value(e, t.span);
                        }
                    }
                    _ => {}
                }
            }
        }
        self.parse_rvalue()
    }

    fn default_directive(&mut self) -> PResult<()> {
        self.expect(Punct::LBrace)?;
        loop {
            let span = self.span()?;
            match self.peek_kw()? {
                Some("texture") => {
                    self.bump();
                    let t = self.parse_texture_body()?;
                    if let scene::Texture::Plain(p) = t {
                        self.default_texture = *p;
                    }
                }
                Some("pigment") => {
                    self.bump();
                    let p = self.parse_pigment_body()?;
                    self.default_texture.pigment = p;
                }
                Some("finish") => {
                    self.bump();
                    let f = self.parse_finish_body(Some(self.default_texture.finish.clone()))?;
                    self.default_texture.finish = f;
                }
                Some("normal") => {
                    self.bump();
                    let n = self.parse_normal_body()?;
                    self.default_texture.normal = Some(n);
                }
                Some("radiosity" | "photons" | "interior") => {
                    self.bump();
                    self.skip_block(span, "this #default item")?;
                }
                _ => break,
            }
        }
        self.expect(Punct::RBrace)?;
        Ok(())
    }

    fn fopen(&mut self, span: Span) -> PResult<()> {
        let t = self.raw_next()?;
        let Tok::Ident(var) = t.tok else {
            return Err(self.err(t.span, "expected a file identifier after #fopen"));
        };
        let name = self.parse_string()?;
        let mode = self.peek_kw()?;
        let mode_span = self.span()?;
        let handle = match mode {
            Some("read") => {
                self.bump();
                let path = self.find_readable(&name, span, &[])?;
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| self.err(span, format!("cannot read {}: {e}", path.display())))?;
                self.charge(text.len() as u64, span)?;
                FileHandle {
                    path,
                    write: None,
                    text,
                    pos: 0,
                }
            }
            Some("write" | "append") => {
                self.bump();
                let base = self.scene_dir().join(&*name);
                let path = self.check_access(&base, true, span)?;
                let f = crate::outfile::OutFile::open(&path, mode == Some("append"), span)
                    .map_err(|e| self.err(span, format!("cannot open {}: {e}", path.display())))?;
                self.files_changed();
                FileHandle {
                    path,
                    write: Some(f),
                    text: String::new(),
                    pos: 0,
                }
            }
            _ => return Err(self.err(mode_span, "expected read, write or append")),
        };
        let handle = Rc::new(std::cell::RefCell::new(handle));
        self.out_files.push(Rc::downgrade(&handle));
        self.set_var(false, var, Value::File(handle));
        Ok(())
    }

    fn file_arg(&mut self) -> PResult<Rc<std::cell::RefCell<FileHandle>>> {
        self.expect(Punct::LParen)?;
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if let Some(Value::File(f)) = self.lookup(s) {
                let f = f.clone();
                self.bump();
                return Ok(f);
            }
        }
        Err(self.err(t.span, "expected a file opened with #fopen"))
    }

    fn write_directive(&mut self, span: Span) -> PResult<()> {
        let f = self.file_arg()?;
        let mut out = String::new();
        self.eat(Punct::Comma)?;
        while !self.at(Punct::RParen)? {
            if self.is_string_start()? {
                out.push_str(&self.parse_string()?);
            } else {
                let v = self.parse_num()?;
                out.push_str(&write_num(v));
            }
            self.eat(Punct::Comma)?;
        }
        self.close_paren()?;
        let mut h = f.borrow_mut();
        if let Some(w) = &mut h.write {
            w.write_all(out.as_bytes())
                .map_err(|e| self.err(span, format!("write failed: {e}")))?;
        } else {
            return Err(self.err(span, "the file was not opened for writing"));
        }
        Ok(())
    }

    fn read_directive(&mut self, span: Span) -> PResult<()> {
        let f = self.file_arg()?;
        let mut vars = Vec::new();
        while self.eat(Punct::Comma)? {
            let t = self.peek_token()?;
            let Tok::Ident(s) = t.tok else {
                return Err(self.err(t.span, "expected an identifier to read into"));
            };
            self.bump();
            vars.push(s);
        }
        self.close_paren()?;
        for v in vars {
            let item = {
                let mut h = f.borrow_mut();
                let pos = h.pos;
                let (item, used) = read_item(&h.text[pos..]);
                h.pos += used;
                item
            };
            match item {
                Some(val) => self.set_var(false, v, val),
                None => {
                    // At end of file the identifier is left undefined.
                    self.undef(v);
                    let _ = span;
                }
            }
        }
        Ok(())
    }
}

fn for_continues(v: f64, end: f64, step: f64) -> bool {
    if step > 0.0 {
        v <= end + 1e-10 * end.abs().max(1.0)
    } else {
        v >= end - 1e-10 * end.abs().max(1.0)
    }
}

/// Row-major index of an element, if every index is within its dimension.
pub fn flat_index(a: &Array, idx: &[f64]) -> Option<usize> {
    if idx.len() != a.dims.len() {
        return None;
    }
    let mut flat = 0usize;
    for (i, d) in idx.iter().zip(&a.dims) {
        if *i < 0.0 || *i as usize >= *d {
            return None;
        }
        flat = flat * d + *i as usize;
    }
    Some(flat)
}

fn write_num(v: Num) -> String {
    match v {
        Num::Float(f) => format!("{f}"),
        Num::Vec(n, c) => {
            let parts: Vec<String> = c[..n as usize].iter().map(|x| format!("{x}")).collect();
            format!("<{}>", parts.join(","))
        }
    }
}

/// Reads one comma-separated item of a `#read` file: a float, a vector
/// `<a, b, c>` or a quoted string. Returns the value and bytes consumed.
fn read_item(s: &str) -> (Option<Value>, usize) {
    let b = s.as_bytes();
    let mut i = 0;
    let skip_ws = |i: &mut usize| {
        while *i < b.len() && (b[*i].is_ascii_whitespace() || b[*i] == b',') {
            *i += 1;
        }
    };
    skip_ws(&mut i);
    if i >= b.len() {
        return (None, i);
    }
    let num_at = |i: &mut usize| -> Option<f64> {
        while *i < b.len() && b[*i].is_ascii_whitespace() {
            *i += 1;
        }
        let st = *i;
        while *i < b.len()
            && (b[*i].is_ascii_digit() || matches!(b[*i], b'.' | b'-' | b'+' | b'e' | b'E'))
        {
            *i += 1;
        }
        s[st..*i].parse().ok()
    };
    match b[i] {
        b'"' => {
            let st = i + 1;
            let mut j = st;
            while j < b.len() && b[j] != b'"' {
                j += 1;
            }
            (
                Some(Value::Str(s[st..j.min(b.len())].into())),
                (j + 1).min(b.len()),
            )
        }
        b'<' => {
            i += 1;
            let mut comps = [0.0; 5];
            let mut n = 0;
            while n < 5 {
                match num_at(&mut i) {
                    Some(v) => {
                        comps[n] = v;
                        n += 1;
                    }
                    None => break,
                }
                while i < b.len() && b[i].is_ascii_whitespace() {
                    i += 1;
                }
                if i < b.len() && b[i] == b',' {
                    i += 1;
                } else {
                    break;
                }
            }
            while i < b.len() && b[i] != b'>' {
                i += 1;
            }
            (
                Some(Value::Num(Num::Vec(n.max(2) as u8, comps))),
                (i + 1).min(b.len()),
            )
        }
        _ => match num_at(&mut i) {
            Some(v) => (Some(Value::Num(Num::Float(v))), i),
            None => (None, b.len()),
        },
    }
}

/// The identifier X of a file whose tokens are exactly `#ifndef (X) ...
/// #end`, the `#end` closing the `#ifndef`; `None` for any other file (or
/// one that does not lex).
fn include_guard(file: crate::source::FileId, text: &str, interner: &mut Interner) -> Option<Sym> {
    use crate::lexer::{next_token, skip_to_directive};
    let mut pos = 0;
    let mut next = |interner: &mut Interner| next_token(file, text, &mut pos, interner).ok();
    let is_directive = |t: Tok, interner: &Interner, name: &str| matches!(t, Tok::Directive(d) if interner.str(d) == name);
    if !is_directive(next(interner)?.tok, interner, "ifndef") {
        return None;
    }
    if next(interner)?.tok != Tok::P(Punct::LParen) {
        return None;
    }
    let Tok::Ident(guard) = next(interner)?.tok else {
        return None;
    };
    if Interner::keyword(guard).is_some() || next(interner)?.tok != Tok::P(Punct::RParen) {
        return None;
    }
    let mut depth = 1usize;
    loop {
        let t = skip_to_directive(file, text, &mut pos, interner).ok()?;
        match t.tok {
            Tok::Eof => return None,
            Tok::Directive(d) => match interner.str(d) {
                "if" | "ifdef" | "ifndef" | "while" | "for" | "switch" | "macro" => depth += 1,
                "end" => {
                    depth -= 1;
                    if depth == 0 {
                        let after =
                            crate::lexer::skip_token(file, text, &mut pos, interner).ok()?;
                        return (after.tok == Tok::Eof).then_some(guard);
                    }
                }
                _ => {}
            },
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn include_guards_cover_the_whole_file() {
        let guard = |text: &str| {
            let mut i = Interner::default();
            include_guard(0, text, &mut i).map(|g| i.str(g).to_string())
        };
        let whole = "// c\n#ifndef (G_Inc)\n#declare G_Inc = 1;\n#if (1) #end\n#macro M() #end\n#end\n// tail\n";
        assert_eq!(guard(whole).as_deref(), Some("G_Inc"));
        assert_eq!(guard("#ifndef(G) #end #declare X = 1;"), None);
        assert_eq!(guard("#declare X = 1; #ifndef(G) #end"), None);
        assert_eq!(guard("#ifdef(G) #end"), None);
        assert_eq!(guard("#ifndef(G) #while (0) #end"), None);
        assert_eq!(guard("#ifndef(G) \"#end\" #end"), Some("G".to_string()));
    }
}
