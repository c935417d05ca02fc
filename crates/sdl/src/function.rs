//! `function { }` bodies, compiled to `scene::function` bytecode.
//!
//! ```pov
//! #declare F = function { x*x + y*y + z*z - 1 }
//! #declare G = function(a, b) { max(a, b) + F(a, b, 0) }
//! #declare f_sphere = function { internal(61) }
//! ```
//!
//! The body is read through the normal token stream, so macros expand
//! inside it. Declared floats become constants; declared functions become
//! calls. All operators are allowed at any level (there are no vectors in a
//! float function, so `<` is always a comparison).

use std::rc::Rc;
use std::sync::Arc;

use scene::function::{Component, Fn1, Fn2, Function, Op, VectorFunction, ARGS_OF_CALLER};
use scene::{Pattern, PatternSpec, Pigment, PigmentKind};

use crate::lexer::{Interner, Punct, Sym, Tok};
use crate::parse::{PResult, Parser};
use crate::source::Span;
use crate::value::{Num, Value};
use scene::depth::MAX_DEPTH as MAX_OBJECT_DEPTH;

struct Code {
    ops: Vec<Op>,
    depth: usize,
    max: usize,
    params: Vec<Sym>,
}

impl Code {
    fn push(&mut self, op: Op, pops: usize) {
        self.depth = self.depth.saturating_sub(pops) + 1;
        self.max = self.max.max(self.depth);
        self.ops.push(op);
    }
}

/// Functions are prepared away from the scene, so their patterns take the
/// noise generator global_settings gives before them (func_gradient.pov
/// sets 1), unless they name their own.
fn set_generator(spec: &mut PatternSpec, global: u32) {
    spec.noise_generator.get_or_insert(global);
    if let Pattern::PigmentPattern(p) = &mut spec.pattern {
        set_pigment_generator(p, global);
    }
}

fn set_pigment_generator(p: &mut Pigment, global: u32) {
    match &mut p.kind {
        PigmentKind::ColorMapped { pattern, .. } => set_generator(pattern, global),
        PigmentKind::PigmentMapped { pattern, map } => {
            set_generator(pattern, global);
            for (_, m) in map.make_mut() {
                set_pigment_generator(m, global);
            }
        }
        _ => {}
    }
}

impl<'o> Parser<'o> {
    /// After `function`: `[(params)] { body }`. A function whose calls
    /// (with the patterns and pigments they reach) nest deeper than
    /// [`MAX_OBJECT_DEPTH`] levels is an error at its start: each level is
    /// a frame of the evaluator or of the renderer's pattern code.
    pub fn parse_function_body(&mut self) -> PResult<Rc<Function>> {
        let span = self.span()?;
        let f = self.function_definition()?;
        if f.nesting() > MAX_OBJECT_DEPTH {
            return Err(self.err(
                span,
                format!(
                    "this function nests {} levels deep (the functions it calls, their \
                     patterns and pigments), deeper than {MAX_OBJECT_DEPTH}",
                    f.nesting()
                ),
            ));
        }
        Ok(f)
    }

    fn function_definition(&mut self) -> PResult<Rc<Function>> {
        let mut params = Vec::new();
        if self.eat(Punct::LParen)? {
            loop {
                let t = self.peek_token()?;
                match t.tok {
                    Tok::Ident(s) => {
                        self.bump();
                        params.push(s);
                    }
                    Tok::P(Punct::RParen) => {}
                    _ => return self.unexpected("a parameter name"),
                }
                if !self.eat(Punct::Comma)? {
                    break;
                }
            }
            self.expect(Punct::RParen)?;
        } else {
            params = vec![self.intern("x"), self.intern("y"), self.intern("z")];
        }
        self.expect(Punct::LBrace)?;
        let names: Vec<String> = params
            .iter()
            .map(|p| self.interner.str(*p).to_string())
            .collect();
        match self.peek_kw()? {
            Some("pattern") => {
                let kspan = self.bump().span;
                let pigment = self.parse_pigment_body()?;
                self.expect(Punct::RBrace)?;
                let mut spec = match pigment.kind {
                    PigmentKind::ColorMapped { pattern, .. }
                    | PigmentKind::PigmentMapped { pattern, .. } => *pattern,
                    _ => return Err(self.err(kspan, "a pattern function needs a pattern")),
                };
                set_generator(&mut spec, self.scene.global.noise_generator);
                self.warn_without_backend(kspan);
                return Ok(Rc::new(Function::pattern(names, spec)));
            }
            Some("pigment") => {
                let kspan = self.bump().span;
                let mut pigment = self.parse_pigment_body()?;
                set_pigment_generator(&mut pigment, self.scene.global.noise_generator);
                self.expect(Punct::RBrace)?;
                self.warn_without_backend(kspan);
                return Ok(Rc::new(Function::pigment(names, pigment)));
            }
            Some("spline") => {
                self.bump();
                let spline = self.parse_spline()?;
                self.expect(Punct::RBrace)?;
                return Ok(Rc::new(Function::vector(
                    names,
                    VectorFunction::Spline(spline),
                )));
            }
            Some("transform") => {
                self.bump();
                let m = self.parse_transform_value()?;
                self.expect(Punct::RBrace)?;
                return Ok(Rc::new(Function::vector(
                    names,
                    VectorFunction::Transform(m),
                )));
            }
            _ => {}
        }
        let mut code = Code {
            ops: Vec::new(),
            depth: 0,
            max: 0,
            params,
        };
        self.fn_expr(&mut code)?;
        self.expect(Punct::RBrace)?;
        Ok(Rc::new(Function::new(names, code.ops, code.max.max(1))))
    }

    fn fn_expr(&mut self, c: &mut Code) -> PResult<()> {
        let span = self.span()?;
        self.enter(span)?;
        self.fn_logical(c)?;
        if self.eat(Punct::Question)? {
            self.fn_expr(c)?;
            self.expect(Punct::Colon)?;
            self.fn_expr(c)?;
            c.push(Op::Cond, 3);
        }
        self.leave();
        Ok(())
    }

    fn fn_logical(&mut self, c: &mut Code) -> PResult<()> {
        self.fn_relational(c)?;
        loop {
            let op = match self.peek()? {
                Tok::P(Punct::And) => Op::And,
                Tok::P(Punct::Or) => Op::Or,
                _ => return Ok(()),
            };
            self.bump();
            self.fn_relational(c)?;
            c.push(op, 2);
        }
    }

    fn fn_relational(&mut self, c: &mut Code) -> PResult<()> {
        self.fn_additive(c)?;
        loop {
            let op = match self.peek()? {
                Tok::P(Punct::Lt) => Op::Lt,
                Tok::P(Punct::Le) => Op::Le,
                Tok::P(Punct::Gt) => Op::Gt,
                Tok::P(Punct::Ge) => Op::Ge,
                Tok::P(Punct::Eq) => Op::Eq,
                Tok::P(Punct::Ne) => Op::Ne,
                _ => return Ok(()),
            };
            self.bump();
            self.fn_additive(c)?;
            c.push(op, 2);
        }
    }

    fn fn_additive(&mut self, c: &mut Code) -> PResult<()> {
        self.fn_term(c)?;
        loop {
            let op = match self.peek()? {
                Tok::P(Punct::Plus) => Op::Add,
                Tok::P(Punct::Minus) => Op::Sub,
                _ => return Ok(()),
            };
            self.bump();
            self.fn_term(c)?;
            c.push(op, 2);
        }
    }

    fn fn_term(&mut self, c: &mut Code) -> PResult<()> {
        self.fn_unary(c)?;
        loop {
            let op = match self.peek()? {
                Tok::P(Punct::Star) => Op::Mul,
                Tok::P(Punct::Slash) => Op::Div,
                _ => return Ok(()),
            };
            self.bump();
            self.fn_unary(c)?;
            c.push(op, 2);
        }
    }

    fn fn_unary(&mut self, c: &mut Code) -> PResult<()> {
        match self.peek()? {
            Tok::P(Punct::Minus) => {
                let s = self.bump().span;
                self.enter(s)?;
                self.fn_unary(c)?;
                self.leave();
                c.push(Op::Neg, 1);
                Ok(())
            }
            Tok::P(Punct::Plus) => {
                self.bump();
                self.fn_unary(c)
            }
            Tok::P(Punct::Not) => {
                self.bump();
                self.fn_unary(c)?;
                c.push(Op::Not, 1);
                Ok(())
            }
            _ => self.fn_primary(c),
        }
    }

    /// Arguments `( e, e, ... )` compiled onto the stack; returns their count.
    fn fn_args(&mut self, c: &mut Code) -> PResult<usize> {
        self.expect(Punct::LParen)?;
        let mut n = 0;
        if self.eat(Punct::RParen)? {
            return Ok(0);
        }
        loop {
            self.fn_expr(c)?;
            n += 1;
            if !self.eat(Punct::Comma)? {
                break;
            }
        }
        self.expect(Punct::RParen)?;
        Ok(n)
    }

    fn fn_primary(&mut self, c: &mut Code) -> PResult<()> {
        let t = self.peek_token()?;
        match t.tok {
            Tok::Num(v) => {
                self.bump();
                c.push(Op::Const(v), 0);
                Ok(())
            }
            Tok::P(Punct::LParen) => {
                self.bump();
                self.fn_expr(c)?;
                self.expect(Punct::RParen)?;
                Ok(())
            }
            Tok::Ident(s) => {
                if let Some(i) = c.params.iter().position(|p| *p == s) {
                    self.bump();
                    c.push(Op::Arg(i as u8), 0);
                    return self.fn_member(c, t.span);
                }
                match Interner::keyword(s) {
                    Some(k) => self.fn_keyword(c, k, t.span),
                    None => self.fn_ident(c, s, t.span),
                }
            }
            _ => self.unexpected("a function expression"),
        }
    }

    /// `.x` after a value is not meaningful for floats; reject it clearly.
    fn fn_member(&mut self, _c: &mut Code, span: Span) -> PResult<()> {
        if self.at(Punct::Dot)? {
            return Err(self.err(
                span,
                "component access inside a float function is not supported",
            ));
        }
        Ok(())
    }

    fn fn_ident(&mut self, c: &mut Code, s: Sym, span: Span) -> PResult<()> {
        let v = match self.lookup(s) {
            Some(v) => v.clone(),
            None => {
                return Err(self.err(
                    span,
                    format!(
                        "undeclared identifier '{}' in function",
                        self.interner.str(s)
                    ),
                ))
            }
        };
        self.bump();
        match v {
            Value::Num(Num::Float(f)) => {
                c.push(Op::Const(f), 0);
                Ok(())
            }
            Value::Num(n @ Num::Vec(..)) => {
                // A vector constant with a component selector.
                let n = self.postfix(n)?;
                match n {
                    Num::Float(f) => {
                        c.push(Op::Const(f), 0);
                        Ok(())
                    }
                    _ => Err(self.err(span, "a vector cannot be used in a float function")),
                }
            }
            Value::Function(f) => {
                self.warn_unsupported_internal(&f, span);
                let n = if self.at(Punct::LParen)? {
                    self.fn_args(c)?
                } else {
                    0
                };
                if n > 254 {
                    return Err(self.err(span, "too many arguments"));
                }
                if let Some(pigment) = f.as_pigment() {
                    if n > 3 {
                        return Err(self.err(span, "a pigment function takes 3 arguments"));
                    }
                    // A pigment function's colour needs a member: `.red`.
                    let component = self.fn_color_member(span)?;
                    for _ in n..3 {
                        c.push(Op::Const(0.0), 0);
                    }
                    c.push(Op::Pigment(pigment.clone(), component), 3);
                    return Ok(());
                }
                if let Some(vector) = f.as_vector() {
                    // A vector function's value needs a member: `F(t).y`
                    // (POV-Ray: "Expected '.'").
                    let arity = vector.arity();
                    if n > arity {
                        return Err(self.err(
                            span,
                            format!("this vector function takes {arity} argument(s)"),
                        ));
                    }
                    let component = self.fn_vector_member(span, vector.size())?;
                    for _ in n..arity {
                        c.push(Op::Const(0.0), 0);
                    }
                    c.push(Op::Vector(vector.clone(), component), arity);
                    return Ok(());
                }
                let f: Arc<Function> = Arc::new((*f).clone());
                c.push(Op::Call(f, n as u8), n);
                if self.at(Punct::Dot)? {
                    let at = self.span()?;
                    return Err(self.err(at, "a float function has no components ('.' after it)"));
                }
                Ok(())
            }
            other => Err(self.err(
                span,
                format!("a {} cannot be used in a function", other.type_name()),
            )),
        }
    }

    /// `.x`, `.v`, `.blue`, `.t`, ... after a vector function call in a
    /// function: the component's index, which must be below `size`.
    fn fn_vector_member(&mut self, call: Span, size: u8) -> PResult<u8> {
        if !self.eat(Punct::Dot)? {
            return Err(self.err(
                call,
                "a vector function used in a function needs a component: .x, .y, .z, ...",
            ));
        }
        let t = self.peek_token()?;
        let name = match t.tok {
            Tok::Ident(s) => self.interner.str(s).to_string(),
            _ => String::new(),
        };
        // The member names of vectors in expressions (`postfix`).
        let index = match name.as_str() {
            "x" | "u" | "red" => 0,
            "y" | "v" | "green" => 1,
            "z" | "blue" => 2,
            "t" | "filter" => 3,
            "transmit" => 4,
            _ => {
                return Err(self.err(
                    t.span,
                    format!("'{name}' is not a component of a vector function's value"),
                ))
            }
        };
        if index >= size {
            return Err(self.err(
                t.span,
                format!("the vector function's value has no component '{name}'"),
            ));
        }
        self.bump();
        Ok(index)
    }

    /// `.red`, `.gray`, ... after a pigment function call in a function.
    fn fn_color_member(&mut self, call: Span) -> PResult<Component> {
        if !self.eat(Punct::Dot)? {
            return Err(self.err(
                call,
                "a pigment function used in a function needs a component: \
                 .red, .green, .blue, .filter, .transmit or .gray",
            ));
        }
        let t = self.peek_token()?;
        let name = match t.tok {
            Tok::Ident(s) => self.interner.str(s).to_string(),
            _ => String::new(),
        };
        match Component::from_member(&name) {
            Some(k) => {
                self.bump();
                Ok(k)
            }
            None => Err(self.err(
                t.span,
                format!("'{name}' is not a component of a pigment function's colour"),
            )),
        }
    }

    /// One warning where a scene uses a function that needs an internal
    /// function strahl does not model.
    pub(crate) fn warn_unsupported_internal(&mut self, f: &Function, span: Span) {
        if let Some(id) = f.unsupported_internal() {
            self.warn_once(
                &format!("internal{id}"),
                span,
                format!("internal function {id} (functions.inc) is not supported yet; it evaluates to 0"),
            );
        }
    }

    /// Whether `span` lies in POV-Ray's functions.inc.
    fn in_functions_inc(&self, span: Span) -> bool {
        self.sources
            .file(span.file)
            .is_some_and(|f| f.path.file_name().is_some_and(|n| n == "functions.inc"))
    }

    fn warn_without_backend(&mut self, span: Span) {
        if !scene::function::has_backend() {
            self.warn_once(
                "function-backend",
                span,
                "pattern and pigment functions cannot be evaluated here; they evaluate to 0",
            );
        }
    }

    fn fn_keyword(&mut self, c: &mut Code, k: &'static str, span: Span) -> PResult<()> {
        let f1 = Fn1::from_keyword(k);
        let f2 = match k {
            "atan2" => Some(Fn2::Atan2),
            "mod" => Some(Fn2::Mod),
            "pow" => Some(Fn2::Pow),
            "div" => Some(Fn2::Div),
            "min" => Some(Fn2::Min),
            "max" => Some(Fn2::Max),
            _ => None,
        };
        let constant = match k {
            "pi" => Some(std::f64::consts::PI),
            "true" | "yes" | "on" => Some(1.0),
            "false" | "no" | "off" => Some(0.0),
            "clock" => Some(self.opts.clock),
            "image_width" => Some(self.opts.image_width as f64),
            "image_height" => Some(self.opts.image_height as f64),
            "frame_number" => Some(self.opts.frame_number as f64),
            _ => None,
        };
        self.bump();
        if let Some(v) = constant {
            c.push(Op::Const(v), 0);
            return Ok(());
        }
        if let Some(f) = f1 {
            let n = self.fn_args(c)?;
            if n != 1 {
                return Err(self.err(span, format!("{k} takes 1 argument")));
            }
            c.push(Op::Call1(f), 1);
            return Ok(());
        }
        if let Some(f) = f2 {
            let n = self.fn_args(c)?;
            if n < 2 || (n > 2 && !matches!(f, Fn2::Min | Fn2::Max)) {
                return Err(self.err(span, format!("{k} takes 2 arguments")));
            }
            // min/max of more than two arguments fold pairwise.
            for _ in 1..n {
                c.push(Op::Call2(f), 2);
            }
            return Ok(());
        }
        match k {
            "select" => {
                let n = self.fn_args(c)?;
                if !(3..=4).contains(&n) {
                    return Err(self.err(span, "select takes 3 or 4 arguments"));
                }
                c.push(Op::Select(n as u8), n);
                Ok(())
            }
            "internal" => {
                self.expect(Punct::LParen)?;
                let id = self.parse_float()?;
                self.expect(Punct::RParen)?;
                if !(0.0..=u16::MAX as f64).contains(&id) {
                    return Err(self.err(span, "invalid internal function number"));
                }
                // Unsupported numbers warn where a scene uses them, not in
                // functions.inc, which declares them all.
                if !scene::function::internal_supported(id as u16) && !self.in_functions_inc(span) {
                    self.warn_once(
                        &format!("internal{}", id as u16),
                        span,
                        format!(
                            "internal function {} is not supported yet; it evaluates to 0",
                            id as u16
                        ),
                    );
                }
                c.push(Op::Internal(id as u16, ARGS_OF_CALLER), 0);
                Ok(())
            }
            _ => Err(self.err(span, format!("'{k}' cannot be used in a function"))),
        }
    }
}
