//! Expressions, evaluated as they are read.
//!
//! ```pov
//! 2*(A + 1)   <1, 2, 3>*0.5 + x   (A < B ? 1 : 0)   V.y   C.filter
//! rgb <1, 0.5, 0>   rgbft 1   color Red filter 0.5   color red 1 green .5
//! concat("a", str(I, 0, 2))   Arr[3][1]   MyFunction(1, 2, 3)   MySpline(0.5)
//! ```
//!
//! Precedence, lowest first: `? :`, then `&` `|`, then the relational
//! operators, then `+ -`, then `* /`, then unary `+ - !`, then `.x`. As in
//! POV-Ray, relational, logical and conditional operators are read only
//! inside parentheses (and function arguments): outside them `<` and `>`
//! delimit vectors. `rgb` and friends apply to the whole additive expression
//! that follows them (`rgb 1 + <1,2,3>` is `rgb <2,3,4>`).

use std::rc::Rc;

use scene::{Color, DVec2, DVec3};

use super::{PResult, Parser, MAX_NESTING};
use crate::lexer::{Interner, Punct, Tok};
use crate::source::Span;
use crate::value::{Array, Num, SplineKind, Value};

const EPSILON: f64 = 1e-10;

/// Binary operator precedences, lowest first (`? :` is below them all).
const LOGICAL: u8 = 1;
const RELATIONAL: u8 = 2;
const ADDITIVE: u8 = 3;
const MULTIPLICATIVE: u8 = 4;

/// The precedence of a binary operator; 0 for other punctuation.
#[inline]
fn precedence(p: Punct) -> u8 {
    match p {
        Punct::And | Punct::Or => LOGICAL,
        Punct::Lt | Punct::Le | Punct::Gt | Punct::Ge | Punct::Eq | Punct::Ne => RELATIONAL,
        Punct::Plus | Punct::Minus => ADDITIVE,
        Punct::Star | Punct::Slash => MULTIPLICATIVE,
        _ => 0,
    }
}

/// The colour keywords that take an expression: `rgb 1`, `srgbft <...>`.
#[inline]
fn is_rgb_keyword(k: &str) -> bool {
    matches!(
        k,
        "rgb" | "rgbf" | "rgbt" | "rgbft" | "srgb" | "srgbf" | "srgbt" | "srgbft"
    )
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

impl<'o> Parser<'o> {
    // ----- typed entry points -----------------------------------------

    /// A float (arithmetic expression).
    pub fn parse_float(&mut self) -> PResult<f64> {
        let span = self.span()?;
        match self.parse_num()? {
            Num::Float(f) => Ok(f),
            Num::Vec(..) => Err(self.err(
                span.to(self.last_span()),
                "expected a float but found a vector",
            )),
        }
    }

    /// A float where relational and logical operators are allowed.
    pub fn parse_full_float(&mut self) -> PResult<f64> {
        let span = self.span()?;
        match self.parse_full()? {
            Num::Float(f) => Ok(f),
            Num::Vec(..) => Err(self.err(
                span.to(self.last_span()),
                "expected a float but found a vector",
            )),
        }
    }

    pub fn parse_int(&mut self) -> PResult<i64> {
        Ok(self.parse_float()? as i64)
    }

    pub fn parse_vector(&mut self) -> PResult<DVec3> {
        Ok(self.parse_num()?.to_vec3())
    }

    pub fn parse_vec2(&mut self) -> PResult<DVec2> {
        let c = self.parse_num()?.components(2);
        Ok(DVec2::new(c[0], c[1]))
    }

    /// A colour in a colour context: `[color|colour] EXPR [red F] [filter F] ...`.
    pub fn parse_color(&mut self) -> PResult<Color> {
        let mut start = self.peek_kw()?;
        if matches!(start, Some("color" | "colour")) {
            self.bump();
            start = self.peek_kw()?;
        }
        let n = match start {
            Some("red" | "green" | "blue" | "filter" | "transmit" | "gray") => {
                Num::Vec(5, [0.0; 5])
            }
            Some(k) if is_rgb_keyword(k) => {
                // Its modifiers were applied; none can follow them.
                let span = self.span()?;
                return Ok(self.rgb_num(k, span)?.to_color());
            }
            _ => self.parse_num()?,
        };
        let c = self.color_modifiers(n)?;
        Ok(Num::Vec(5, c).to_color())
    }

    /// `parse_num` at a loaded `rgb`-like keyword, without the descent's
    /// calls: the keyword takes the whole additive expression after it and
    /// then its modifiers, each of which takes one too, so no operator or
    /// `.` can follow and the descent's levels would only hand the colour
    /// up. The same nesting level (and error at the limit) as parse_num.
    #[inline(never)]
    fn rgb_num(&mut self, k: &'static str, span: Span) -> PResult<Num> {
        self.enter(span)?;
        let r = self.rgb_primary(k, span);
        self.leave();
        r
    }

    /// `parse_num` at a loaded `color` keyword, as `rgb_num` (a colour's
    /// expression and each modifier take the whole additive expression).
    #[inline(never)]
    fn color_num(&mut self, span: Span) -> PResult<Num> {
        self.enter(span)?;
        let r = self.parse_color();
        self.leave();
        Ok(Num::color(r?))
    }

    /// `red F green F ...` after a colour value (they replace components).
    fn color_modifiers(&mut self, n: Num) -> PResult<[f64; 5]> {
        let mut c = n.components(5);
        loop {
            let i = match self.peek_kw()? {
                Some("red") => 0,
                Some("green") => 1,
                Some("blue") => 2,
                Some("filter") => 3,
                Some("transmit") => 4,
                _ => return Ok(c),
            };
            self.bump();
            c[i] = self.parse_float()?;
        }
    }

    // ----- grammar -------------------------------------------------------

    /// A number token, or an identifier declared as a number, that is a
    /// whole expression: the raw token after it cannot continue one
    /// (`full`: nor a relational, logical or conditional one) and is no
    /// directive or identifier that might expand. Most expressions in
    /// scenes are plain numbers (vector components, keyword arguments) or
    /// loop variables (array indices), so this skips the descent.
    #[inline]
    fn plain_operand(&mut self, full: bool) -> PResult<Option<Num>> {
        match self.peek()? {
            Tok::Num(v) => Ok(self.ends_expression(full).then(|| {
                self.bump();
                Num::Float(v)
            })),
            Tok::Ident(s) if Interner::keyword(s).is_none() => self.plain_identifier(s, full),
            Tok::P(Punct::Minus) if !full => self.negative_number(),
            _ => Ok(None),
        }
    }

    /// A `-` (loaded) and a number token, the usual negative vector
    /// component or argument of meshes and other generated data
    /// (`<1.3297,-0.4467,2.4>`); `None`, consuming nothing, when no number
    /// follows the `-` or the nesting is near its limit. The same steps
    /// as the descent (parse_num, binary, unary_operator), with their
    /// nesting levels, without its calls.
    #[inline(never)]
    fn negative_number(&mut self) -> PResult<Option<Num>> {
        // The descent's two levels cannot exceed the limit here.
        if self.nesting + 2 > MAX_NESTING || !matches!(self.raw_peek(), Some(Tok::Num(_))) {
            return Ok(None);
        }
        self.bump();
        self.nesting += 2;
        let v = self.signed_operand();
        self.leave();
        let v = v?.map(|a| -a);
        let r = self.climb(v, ADDITIVE, MULTIPLICATIVE);
        self.leave();
        r.map(Some)
    }

    /// The additive expression whose first operand `v` (a number token
    /// and its components) was read outside the descent: the operators
    /// that follow, at parse_num's nesting level as the descent would
    /// apply them. The caller has checked that the level fits.
    #[inline]
    fn continue_operand(&mut self, v: Num) -> PResult<Num> {
        match self.peek()? {
            Tok::P(op) if (ADDITIVE..=MULTIPLICATIVE).contains(&precedence(op)) => {
                self.nesting += 1;
                let r = self.climb_operators(v, ADDITIVE, MULTIPLICATIVE);
                self.leave();
                r
            }
            _ => Ok(v),
        }
    }

    #[inline(never)]
    fn plain_identifier(&mut self, s: crate::lexer::Sym, full: bool) -> PResult<Option<Num>> {
        let n = match self.lookup(s) {
            Some(Value::Num(n)) => *n,
            _ => return Ok(None),
        };
        Ok(self.ends_expression(full).then(|| {
            self.bump();
            n
        }))
    }

    /// Whether the raw token after the loaded one ends the expression.
    #[inline]
    fn ends_expression(&self, full: bool) -> bool {
        match self.raw_peek() {
            Some(Tok::P(p)) => match p {
                Punct::Plus | Punct::Minus | Punct::Star | Punct::Slash | Punct::Dot => false,
                Punct::Comma | Punct::RParen | Punct::RBrace | Punct::RBrack | Punct::Semi => true,
                _ => !full,
            },
            Some(Tok::Num(_) | Tok::Str(_) | Tok::Eof) => true,
            Some(Tok::Ident(s)) => Interner::keyword(s).is_some(),
            Some(Tok::Directive(_)) | None => false,
        }
    }

    /// An arithmetic expression: `+ - * /`, unary operators, primaries.
    pub fn parse_num(&mut self) -> PResult<Num> {
        if let Some(n) = self.plain_operand(false)? {
            return Ok(n);
        }
        let span = self.span()?;
        self.enter(span)?;
        let r = self.binary(ADDITIVE);
        self.leave();
        r
    }

    /// A full expression: conditional, logical and relational operators too.
    pub fn parse_full(&mut self) -> PResult<Num> {
        if let Some(n) = self.plain_operand(true)? {
            return Ok(n);
        }
        let span = self.span()?;
        self.enter(span)?;
        let r = self.conditional();
        self.leave();
        r
    }

    fn conditional(&mut self) -> PResult<Num> {
        let c = self.binary(LOGICAL)?;
        if self.eat(Punct::Question)? {
            let a = self.conditional()?;
            self.expect(Punct::Colon)?;
            let b = self.conditional()?;
            let cv = match c {
                Num::Float(f) => f,
                Num::Vec(_, v) => v[0],
            };
            return Ok(if cv != 0.0 { a } else { b });
        }
        Ok(c)
    }

    /// The binary operators of precedence `min` and above, by precedence
    /// climbing: one call per operand instead of one per level. An operand
    /// at the relational level may be a string comparison, which is a
    /// whole relational term (`("a" = S) & B`, not `("a" = S) = 1`).
    fn binary(&mut self, min: u8) -> PResult<Num> {
        if min <= RELATIONAL && self.is_string_start()? {
            let l = self.string_comparison()?;
            return self.climb(l, min, LOGICAL);
        }
        let l = self.unary()?;
        self.climb(l, min, MULTIPLICATIVE)
    }

    /// Applies the operators of precedence `min..=max` that follow `l`,
    /// left to right; a right operand takes the operators that bind more
    /// tightly than its own.
    #[inline]
    fn climb(&mut self, l: Num, min: u8, max: u8) -> PResult<Num> {
        // Most operands are followed by no operator of the range.
        match self.peek()? {
            Tok::P(op) if (min..=max).contains(&precedence(op)) => {
                self.climb_operators(l, min, max)
            }
            _ => Ok(l),
        }
    }

    #[inline(never)]
    fn climb_operators(&mut self, mut l: Num, min: u8, max: u8) -> PResult<Num> {
        loop {
            let Tok::P(op) = self.peek()? else {
                return Ok(l);
            };
            let prec = precedence(op);
            if prec < min || prec > max {
                return Ok(l);
            }
            let at = self.bump().span;
            let r = if prec == MULTIPLICATIVE {
                self.unary()?
            } else {
                self.binary(prec + 1)?
            };
            l = match op {
                Punct::Plus => l.zip(r, |a, b| a + b),
                Punct::Minus => l.zip(r, |a, b| a - b),
                Punct::Star => l.zip(r, |a, b| a * b),
                Punct::Slash => self.divide(l, r, at),
                Punct::And => l.zip(r, |a, b| truth(a != 0.0 && b != 0.0)),
                Punct::Or => l.zip(r, |a, b| truth(a != 0.0 || b != 0.0)),
                Punct::Lt => l.zip(r, |a, b| truth(a < b)),
                Punct::Le => l.zip(r, |a, b| truth(a <= b)),
                Punct::Gt => l.zip(r, |a, b| truth(a > b)),
                Punct::Ge => l.zip(r, |a, b| truth(a >= b)),
                Punct::Eq => l.zip(r, |a, b| truth((a - b).abs() < EPSILON)),
                _ => l.zip(r, |a, b| truth((a - b).abs() >= EPSILON)),
            };
        }
    }

    /// `("a" < S)`: strings compare by their bytes.
    fn string_comparison(&mut self) -> PResult<Num> {
        let a = self.parse_string()?;
        let op = match self.peek()? {
            Tok::P(p @ (Punct::Lt | Punct::Le | Punct::Gt | Punct::Ge | Punct::Eq | Punct::Ne)) => {
                p
            }
            _ => return self.unexpected("a comparison operator after the string"),
        };
        self.bump();
        let b = self.parse_string()?;
        let o = a.cmp(&b);
        use std::cmp::Ordering::*;
        let r = match op {
            Punct::Lt => o == Less,
            Punct::Le => o != Greater,
            Punct::Gt => o == Greater,
            Punct::Ge => o != Less,
            Punct::Eq => o == Equal,
            _ => o != Equal,
        };
        Ok(Num::Float(truth(r)))
    }

    /// `l / r` as POV-Ray computes it: dividing by zero warns and gives
    /// `+inf` whatever the sign of the dividend (checked with `povray`).
    fn divide(&mut self, l: Num, r: Num, at: Span) -> Num {
        let mut by_zero = false;
        let q = l.zip(r, |a, b| {
            if b == 0.0 {
                by_zero = true;
                f64::INFINITY
            } else {
                a / b
            }
        });
        if by_zero {
            self.warn(at, "divide by zero");
        }
        q
    }

    #[inline]
    fn unary(&mut self) -> PResult<Num> {
        match self.peek()? {
            Tok::P(Punct::Minus | Punct::Plus | Punct::Not) => self.unary_operator(),
            _ => {
                let p = self.primary()?;
                self.postfix(p)
            }
        }
    }

    /// `-`, `+` or `!` and its operand.
    #[inline(never)]
    /// The operand after a sign: a number token at once (`-1.5`, the
    /// common case, with its postfix), else a unary expression.
    fn signed_operand(&mut self) -> PResult<Num> {
        match self.peek() {
            Ok(Tok::Num(n)) => {
                self.bump();
                self.postfix(Num::Float(n))
            }
            Ok(_) => self.unary(),
            Err(e) => Err(e),
        }
    }

    fn unary_operator(&mut self) -> PResult<Num> {
        let t = self.bump();
        self.enter(t.span)?;
        let v = self.signed_operand();
        self.leave();
        let v = v?;
        Ok(match t.tok {
            Tok::P(Punct::Minus) => v.map(|a| -a),
            Tok::P(Punct::Not) => v.map(|a| truth(a == 0.0)),
            _ => v,
        })
    }

    /// `.x`, `.red`, ... component access.
    #[inline]
    pub(crate) fn postfix(&mut self, v: Num) -> PResult<Num> {
        if self.at(Punct::Dot)? {
            self.components(v)
        } else {
            Ok(v)
        }
    }

    #[inline(never)]
    fn components(&mut self, mut v: Num) -> PResult<Num> {
        while self.at(Punct::Dot)? {
            self.bump();
            let t = self.peek_token()?;
            let name = match t.tok {
                Tok::Ident(s) => Interner::keyword(s).unwrap_or(""),
                _ => "",
            };
            let idx = match name {
                "x" | "u" | "red" => 0,
                "y" | "v" | "green" => 1,
                "z" | "blue" => 2,
                "t" | "filter" => 3,
                "transmit" => 4,
                "gray" | "grey" => {
                    self.bump();
                    let c = v.components(3);
                    v = Num::Float(0.297 * c[0] + 0.589 * c[1] + 0.114 * c[2]);
                    continue;
                }
                _ => {
                    return Err(self.err(
                        t.span,
                        format!(
                            "expected a component name after '.' but found {}",
                            self.describe(t.tok)
                        ),
                    ))
                }
            };
            self.bump();
            match v {
                Num::Vec(n, c) if idx < n as usize => v = Num::Float(c[idx]),
                Num::Float(_) => return Err(self.err(t.span, "'.' applied to a float")),
                _ => return Err(self.err(t.span, format!("the vector has no component '{name}'"))),
            }
        }
        Ok(v)
    }

    #[inline(always)]
    fn primary(&mut self) -> PResult<Num> {
        let t = self.peek_token()?;
        match t.tok {
            Tok::Num(n) => {
                self.bump();
                Ok(Num::Float(n))
            }
            Tok::P(Punct::LParen) => self.parenthesized(),
            Tok::P(Punct::Lt) => self.vector_literal(),
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => self.keyword_primary(k, t.span),
                None => self.ident_primary(s, t.span),
            },
            _ => self.unexpected("a numeric expression"),
        }
    }

    #[inline(never)]
    fn parenthesized(&mut self) -> PResult<Num> {
        self.bump();
        let v = self.parse_full()?;
        self.expect(Punct::RParen)?;
        Ok(v)
    }

    #[inline(never)]
    fn vector_literal(&mut self) -> PResult<Num> {
        let open = self.bump().span;
        self.enter(open)?;
        let mut c = [0.0; 5];
        let mut n = 0;
        loop {
            let t = self.peek_token()?;
            let component = match t.tok {
                // A number token, the usual component: taken as parse_num
                // would take it, without its call, and continued by the
                // operators that follow it, if any. The token after it is
                // loaded here, not looked at twice (the comma check needs
                // it anyway).
                Tok::Num(f) if self.nesting < MAX_NESTING => {
                    self.bump();
                    let v = self.postfix(Num::Float(f))?;
                    self.continue_operand(v)?
                }
                _ => self.parse_num()?,
            };
            let f = match component {
                Num::Float(f) => f,
                Num::Vec(..) => {
                    return Err(self.err(
                        t.span.to(self.last_span()),
                        "a vector component must be a float",
                    ))
                }
            };
            if n == 5 {
                return Err(self.err(t.span, "a vector has at most 5 components"));
            }
            c[n] = f;
            n += 1;
            // POV-Ray accepts components without commas (`< -1 0 0 >`).
            if !self.eat(Punct::Comma)? && self.at(Punct::Gt)? {
                break;
            }
            // A trailing comma before '>' (`<1, 2, 3,>`) is accepted too.
            if self.at(Punct::Gt)? {
                break;
            }
        }
        self.expect(Punct::Gt)?;
        self.leave();
        if n < 2 {
            return Err(self.err(
                open.to(self.last_span()),
                "a vector needs at least 2 components",
            ));
        }
        Ok(Num::Vec(n as u8, c))
    }

    #[inline]
    fn ident_primary(&mut self, s: crate::lexer::Sym, span: Span) -> PResult<Num> {
        // Declared numbers are most identifiers in expressions: copy the
        // number, not the whole value.
        if let Some(Value::Num(n)) = self.lookup(s) {
            let n = *n;
            self.bump();
            return Ok(n);
        }
        self.ident_value(s, span)
    }

    /// An identifier whose value is no number: an array element, a
    /// function or spline call.
    #[inline(never)]
    fn ident_value(&mut self, s: crate::lexer::Sym, span: Span) -> PResult<Num> {
        let v = match self.lookup(s) {
            Some(v) => v.clone(),
            None => return Err(self.undeclared(span, s)),
        };
        self.bump();
        let v = self.index_value(v, s, span)?;
        self.value_as_num(v, span)
    }

    /// Applies `[i][j]` indices to an array value.
    pub fn index_value(&mut self, v: Value, s: crate::lexer::Sym, span: Span) -> PResult<Value> {
        Ok(self.index_element(v, s, span)?.0)
    }

    /// `index_value`, also giving the row-major index of the element when
    /// exactly one array was indexed (not an array inside an array).
    pub fn index_element(
        &mut self,
        mut v: Value,
        s: crate::lexer::Sym,
        span: Span,
    ) -> PResult<(Value, Option<usize>)> {
        let mut levels = 0;
        let mut flat = None;
        while let Value::Array(a) = &v {
            if !self.at(Punct::LBrack)? {
                break;
            }
            let a = a.clone();
            // Arrays have at most 5 dimensions (POV-Ray's limit); more
            // indices than that are read and reported as out of range.
            let mut idx = [0.0; 8];
            let dims = a.dims.len().min(idx.len());
            let mut last = span;
            for slot in idx.iter_mut().take(dims) {
                self.expect(Punct::LBrack)?;
                *slot = self.parse_float()?;
                last = self.expect(Punct::RBrack)?;
            }
            let idx = &idx[..dims];
            let Some(i) = super::directives::flat_index(&a, idx) else {
                let name = self.interner.str(s).to_string();
                return Err(self.err(
                    span.to(last),
                    format!(
                        "index {idx:?} is outside the array '{name}' of size {:?}",
                        a.dims
                    ),
                ));
            };
            levels += 1;
            flat = Some(i);
            v = match a.data.get(i) {
                Some(Some(e)) => e.clone(),
                _ => {
                    let name = self.interner.str(s).to_string();
                    return Err(self.err(
                        span.to(last),
                        format!("element {idx:?} of array '{name}' is not initialised"),
                    ));
                }
            };
        }
        Ok((v, if levels == 1 { flat } else { None }))
    }

    /// A value used in a numeric expression: functions and splines are
    /// called with the arguments that follow.
    fn value_as_num(&mut self, v: Value, span: Span) -> PResult<Num> {
        match v {
            Value::Num(n) => Ok(n),
            Value::Function(f) => {
                let args = if self.at(Punct::LParen)? {
                    self.float_args()?
                } else {
                    Vec::new()
                };
                self.warn_unsupported_internal(&f, span);
                // A pigment function gives its colour (`P(1,2,3).red`), a
                // spline or transform function its vector.
                if let Some(c) = f.eval_color(&args) {
                    return Ok(Num::color(c));
                }
                if let Some((c, n)) = f.eval_vector(&args) {
                    return Ok(Num::Vec(n, c));
                }
                Ok(Num::Float(f.eval(&args)))
            }
            Value::Spline(sp) => {
                self.expect(Punct::LParen)?;
                let t = self.parse_full_float()?;
                // An optional spline type after the parameter overrides it.
                let mut kind = sp.kind;
                if self.eat(Punct::Comma)? {
                    kind = match self.peek_kw()? {
                        Some("linear_spline") => SplineKind::Linear,
                        Some("quadratic_spline") => SplineKind::Quadratic,
                        Some("cubic_spline") => SplineKind::Cubic,
                        Some("natural_spline") => SplineKind::Natural,
                        _ => return self.unexpected("a spline type"),
                    };
                    self.bump();
                }
                self.expect(Punct::RParen)?;
                if kind == sp.kind {
                    Ok(crate::builtins::eval_spline(&sp, t))
                } else {
                    let mut other = (*sp).clone();
                    other.set_kind(kind);
                    Ok(crate::builtins::eval_spline(&other, t))
                }
            }
            other => Err(self.err(
                span,
                format!(
                    "expected a numeric value but this is a {}",
                    other.type_name()
                ),
            )),
        }
    }

    /// `( f, f, ... )` evaluated as floats.
    pub fn float_args(&mut self) -> PResult<Vec<f64>> {
        self.expect(Punct::LParen)?;
        // Room for most calls' arguments, allocated once.
        let mut out = Vec::with_capacity(4);
        if self.eat(Punct::RParen)? {
            return Ok(out);
        }
        loop {
            out.push(self.parse_full_float()?);
            if !self.eat(Punct::Comma)? {
                break;
            }
        }
        self.expect(Punct::RParen)?;
        Ok(out)
    }

    #[inline(never)]
    fn keyword_primary(&mut self, k: &'static str, span: Span) -> PResult<Num> {
        let o = self.opts;
        let constant = match k {
            "pi" => Some(Num::Float(std::f64::consts::PI)),
            "true" | "yes" | "on" => Some(Num::Float(1.0)),
            "false" | "no" | "off" => Some(Num::Float(0.0)),
            "clock" => Some(Num::Float(o.clock)),
            "clock_delta" => Some(Num::Float(o.clock_delta)),
            "clock_on" => Some(Num::Float(truth(o.clock_on))),
            "frame_number" => Some(Num::Float(o.frame_number as f64)),
            "initial_frame" => Some(Num::Float(o.initial_frame as f64)),
            "final_frame" => Some(Num::Float(o.final_frame as f64)),
            "initial_clock" => Some(Num::Float(o.initial_clock)),
            "final_clock" => Some(Num::Float(o.final_clock)),
            "image_width" => Some(Num::Float(o.image_width as f64)),
            "image_height" => Some(Num::Float(o.image_height as f64)),
            "version" => Some(Num::Float(self.version)),
            "x" => Some(Num::Vec(3, [1.0, 0.0, 0.0, 0.0, 0.0])),
            "y" => Some(Num::Vec(3, [0.0, 1.0, 0.0, 0.0, 0.0])),
            "z" => Some(Num::Vec(3, [0.0, 0.0, 1.0, 0.0, 0.0])),
            "t" => Some(Num::Vec(4, [0.0, 0.0, 0.0, 1.0, 0.0])),
            "u" => Some(Num::Vec(2, [1.0, 0.0, 0.0, 0.0, 0.0])),
            "v" => Some(Num::Vec(2, [0.0, 1.0, 0.0, 0.0, 0.0])),
            _ => None,
        };
        if let Some(c) = constant {
            self.bump();
            return Ok(c);
        }
        match k {
            "color" | "colour" => {
                let c = self.parse_color()?;
                Ok(Num::color(c))
            }
            "rgb" | "rgbf" | "rgbt" | "rgbft" | "srgb" | "srgbf" | "srgbt" | "srgbft" => {
                self.rgb_primary(k, span)
            }
            "red" | "green" | "blue" | "filter" | "transmit" => {
                let c = self.color_modifiers(Num::Vec(5, [0.0; 5]))?;
                Ok(Num::Vec(5, c))
            }
            _ => {
                self.bump();
                match self.builtin_call(k, span)? {
                    Some(v) => Ok(v),
                    None => Err(self.err(
                        span,
                        format!("expected a numeric expression but found keyword '{k}'"),
                    )),
                }
            }
        }
    }

    /// `rgb EXPR [modifiers]` and the other colour keywords that take an
    /// expression (the keyword is loaded): the additive expression after
    /// the keyword is the colour, then `red F` ... replace components.
    #[inline(never)]
    fn rgb_primary(&mut self, k: &'static str, span: Span) -> PResult<Num> {
        self.bump();
        let v = self.parse_num()?;
        let srgb = k.starts_with('s');
        let kind = k.trim_start_matches('s');
        let n = match kind {
            "rgb" => 3,
            "rgbf" | "rgbt" => 4,
            _ => 5,
        };
        let mut c = v.components(n);
        if kind == "rgbt" {
            c[4] = c[3];
            c[3] = 0.0;
        }
        if srgb {
            // sRGB colours are converted into the working space of
            // assumed_gamma, so it must be known (as in POV-Ray 3.7).
            let Some(g) = self.scene.global.assumed_gamma else {
                return Err(self.err(
                    span,
                    format!("'{k}' colours need assumed_gamma set first (in global_settings before them)"),
                ));
            };
            for x in c.iter_mut().take(3) {
                *x = srgb_to_linear(*x);
                if g != 1.0 && g > 0.0 && *x > 0.0 {
                    *x = crate::math::pow(*x, 1.0 / g);
                }
            }
        }
        Ok(Num::Vec(5, self.color_modifiers(Num::Vec(5, c))?))
    }

    // ----- strings -------------------------------------------------------

    /// Whether a string expression starts here.
    pub fn is_string_start(&mut self) -> PResult<bool> {
        Ok(match self.peek()? {
            Tok::Str(_) => true,
            Tok::Ident(s) => match Interner::keyword(s) {
                Some(k) => matches!(
                    k,
                    "concat" | "str" | "chr" | "substr" | "strupr" | "strlwr" | "vstr" | "datetime"
                ),
                None => self.string_ident(s),
            },
            _ => false,
        })
    }

    fn string_ident(&self, s: crate::lexer::Sym) -> bool {
        match self.lookup(s) {
            Some(Value::Str(_)) => true,
            Some(Value::Array(a)) => matches!(a.data.iter().flatten().next(), Some(Value::Str(_))),
            _ => false,
        }
    }

    /// A string expression. Never looks past its last token.
    pub fn parse_string(&mut self) -> PResult<Rc<str>> {
        let t = self.peek_token()?;
        match t.tok {
            Tok::Str(s) => {
                self.bump();
                Ok(self.interner.rc(s))
            }
            Tok::Ident(s) => {
                match Interner::keyword(s) {
                    Some(k) => {
                        self.bump();
                        match self.string_builtin(k, t.span)? {
                            Some(s) => Ok(s),
                            None => Err(self
                                .err(t.span, format!("expected a string but found keyword '{k}'"))),
                        }
                    }
                    None => {
                        let v = match self.lookup(s) {
                            Some(v) => v.clone(),
                            None => return Err(self.undeclared(t.span, s)),
                        };
                        self.bump();
                        let v = if matches!(v, Value::Array(_))
                            && self.raw_peek() == Some(Tok::P(Punct::LBrack))
                        {
                            self.index_value(v, s, t.span)?
                        } else {
                            v
                        };
                        match v {
                            Value::Str(s) => Ok(s),
                            other => Err(self.err(
                                t.span,
                                format!("expected a string but this is a {}", other.type_name()),
                            )),
                        }
                    }
                }
            }
            _ => self.unexpected("a string"),
        }
    }

    // ----- any value -----------------------------------------------------

    /// The right-hand side of `#declare` or a macro argument: any value.
    pub fn parse_rvalue(&mut self) -> PResult<Value> {
        let t = self.peek_token()?;
        match t.tok {
            Tok::Str(_) => return Ok(Value::Str(self.parse_string()?)),
            Tok::Ident(s) => {
                if let Some(k) = Interner::keyword(s) {
                    // A colour, the usual declared value of colour
                    // includes: no block value or string starts with it.
                    if is_rgb_keyword(k) {
                        return Ok(Value::Num(self.rgb_num(k, t.span)?));
                    }
                    if matches!(k, "color" | "colour") {
                        return Ok(Value::Num(self.color_num(t.span)?));
                    }
                    // Values in braces end at their `}`: directives inside
                    // them belong to them, not to the declaration.
                    let guard = self.decl_guard.take();
                    let v = self.parse_keyword_value(k, t.span);
                    self.decl_guard = guard;
                    if let Some(v) = v? {
                        return Ok(v);
                    }
                    if self.is_string_start()? {
                        return Ok(Value::Str(self.parse_string()?));
                    }
                } else {
                    let v = match self.lookup(s) {
                        Some(v) => v.clone(),
                        None => return Err(self.undeclared(t.span, s)),
                    };
                    let numeric_like =
                        matches!(v, Value::Num(_) | Value::Function(_) | Value::Spline(_));
                    if !numeric_like {
                        // Non-numeric values (objects, textures, strings,
                        // arrays, ...) are copied; an array element may be a
                        // number that continues into an expression.
                        self.bump();
                        let e = if matches!(v, Value::Array(_))
                            && self.raw_peek() == Some(Tok::P(Punct::LBrack))
                        {
                            self.index_value(v, s, t.span)?
                        } else {
                            v
                        };
                        return self.continue_value(e, t.span);
                    }
                }
            }
            _ => {}
        }
        Ok(Value::Num(self.parse_num()?))
    }

    /// The rest of an rvalue whose first operand `e` (an identifier's
    /// value or array element) was read: numbers, functions and splines
    /// continue into an expression, other values stand alone.
    pub(crate) fn continue_value(&mut self, e: Value, span: Span) -> PResult<Value> {
        match e {
            Value::Num(n) => {
                let n = self.postfix(n)?;
                Ok(Value::Num(self.continue_additive(n)?))
            }
            Value::Function(_) | Value::Spline(_) => {
                let n = self.value_as_num(e, span)?;
                let n = self.postfix(n)?;
                Ok(Value::Num(self.continue_additive(n)?))
            }
            other => Ok(other),
        }
    }

    /// If a declared identifier comes next whose value is not a number (or
    /// is an array), consumes it with its indices and returns the value.
    pub(crate) fn take_ident_value(&mut self) -> PResult<Option<Value>> {
        let t = self.peek_token()?;
        let Tok::Ident(s) = t.tok else {
            return Ok(None);
        };
        if Interner::keyword(s).is_some() {
            return Ok(None);
        }
        let v = match self.lookup(s) {
            Some(v @ Value::Array(_)) => v.clone(),
            Some(Value::Num(_) | Value::Function(_) | Value::Spline(_) | Value::Macro(_))
            | None => return Ok(None),
            Some(v) => v.clone(),
        };
        self.bump();
        Ok(Some(self.index_value(v, s, t.span)?))
    }

    /// A colour expression whose first operand was already read.
    pub(crate) fn color_continuing(&mut self, first: Num) -> PResult<Color> {
        let n = self.postfix(first)?;
        let n = self.continue_additive(n)?;
        let c = self.color_modifiers(n)?;
        Ok(Num::Vec(5, c).to_color())
    }

    /// The rest of an additive expression whose first operand is `first`.
    fn continue_additive(&mut self, first: Num) -> PResult<Num> {
        self.climb(first, ADDITIVE, MULTIPLICATIVE)
    }

    /// `array[N][M] [{ init, ... }]`.
    pub fn parse_array(&mut self, span: Span) -> PResult<Value> {
        let mut dims = Vec::new();
        loop {
            if dims.is_empty() {
                self.expect(Punct::LBrack)?;
            } else if self.next_is_raw(Punct::LBrack) {
                self.bump_raw()?;
            } else {
                break;
            }
            let s = self.span()?;
            let d = self.parse_float()?;
            if d.is_nan() || d < 1.0 || d > u32::MAX as f64 {
                return Err(self.err(
                    s.to(self.last_span()),
                    format!("array size {d} is not a positive integer"),
                ));
            }
            dims.push(d as usize);
            self.expect(Punct::RBrack)?;
        }
        if dims.is_empty() {
            return Err(self.err(span, "expected '[' after array"));
        }
        let total = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        let Some(total) = total else {
            return Err(self.err(span, "the array is too large"));
        };
        self.charge((total as u64).saturating_mul(48), span.to(self.last_span()))?;
        let mut data = vec![None; total];
        // Look for `{` without running a directive that may follow the
        // declaration (`#declare A = array[3]  #declare A[0] = 1;`).
        if self.next_is_raw(Punct::LBrace) {
            let mut k = 0usize;
            self.array_init(&dims, 0, &mut data, &mut k)?;
        }
        Ok(Value::Array(Rc::new(Array { dims, data })))
    }

    fn array_init(
        &mut self,
        dims: &[usize],
        level: usize,
        data: &mut [Option<Value>],
        k: &mut usize,
    ) -> PResult<()> {
        let open = self.expect(Punct::LBrace)?;
        self.enter(open)?;
        let mut count = 0;
        loop {
            if self.at(Punct::RBrace)? {
                break;
            }
            if count >= dims[level] {
                return self.unexpected("'}' (more initialisers than the array's size)");
            }
            if level + 1 < dims.len() {
                self.array_init(dims, level + 1, data, k)?;
            } else {
                let v = self.parse_rvalue()?;
                if let Some(slot) = data.get_mut(*k) {
                    *slot = Some(v);
                }
                *k += 1;
            }
            count += 1;
            // Commas between initialisers are optional in POV-Ray.
            self.eat(Punct::Comma)?;
        }
        self.leave();
        if count < dims[level] {
            let s = self.span()?;
            return Err(self.err(
                s,
                format!("expected {} initialisers but found {count}", dims[level]),
            ));
        }
        // The closing brace is consumed without looking further.
        self.expect(Punct::RBrace)?;
        Ok(())
    }
}

/// sRGB transfer function decode (IEC 61966-2-1).
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        crate::math::pow((c + 0.055) / 1.055, 2.4)
    }
}
