//! User-defined functions (`function { x*x + y*y - 1 }`) compiled by the
//! front end to a small stack bytecode, and its evaluator.
//!
//! The code is in postfix order: each op pops its operands from the value
//! stack and pushes its result. Evaluation allocates nothing when the
//! function needs fewer than [`INLINE_STACK`] stack slots (the front end
//! computes `max_stack`), so the renderer may call it per ray.
//!
//! Pattern and pigment functions (`function { pattern { agate } }`,
//! `function { pigment { ... } }`) hold the scene's pattern or pigment data;
//! the renderer, which owns pattern evaluation, installs a
//! [`TextureBackend`] at start-up (`render::pattern_fn::install`). Each
//! pattern is prepared once, on first evaluation, and then evaluated
//! without allocation.

use std::fmt;
use std::sync::{Arc, OnceLock};

use crate::{Color, PatternSpec, Pigment};

/// `Op::Internal` argument count meaning "the enclosing function's arguments".
pub const ARGS_OF_CALLER: u8 = 255;

/// Stack slots evaluated without allocation.
pub const INLINE_STACK: usize = 64;

/// The stack of functions that need few slots (`max_stack`), cheaper to
/// clear.
const SMALL_STACK: usize = 16;

/// A float function of up to 255 parameters (`x, y, z` by default).
/// Built by [`Function::new`], which also records what the code reaches
/// through the functions it calls, so that no question about a chain of
/// calls walks the chain again.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    pub params: Vec<String>,
    pub code: Vec<Op>,
    pub max_stack: usize,
    /// [`Function::nesting`].
    nesting: usize,
    /// [`Function::unsupported_internal`].
    unsupported: Option<u16>,
}

/// Built-in functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fn1 {
    Abs,
    Acos,
    Acosh,
    Asin,
    Asinh,
    Atan,
    Atanh,
    Ceil,
    Cos,
    Cosh,
    Degrees,
    Exp,
    Floor,
    Int,
    Ln,
    Log,
    Radians,
    Sin,
    Sinh,
    Sqr,
    Sqrt,
    Tan,
    Tanh,
}

impl Fn1 {
    /// The one-argument function a POV-Ray keyword names (`sin`, `sqrt`, ...),
    /// shared by the parser's evaluator and the function compiler.
    pub fn from_keyword(k: &str) -> Option<Fn1> {
        match k {
            "abs" => Some(Fn1::Abs),
            "acos" => Some(Fn1::Acos),
            "acosh" => Some(Fn1::Acosh),
            "asin" => Some(Fn1::Asin),
            "asinh" => Some(Fn1::Asinh),
            "atan" => Some(Fn1::Atan),
            "atanh" => Some(Fn1::Atanh),
            "ceil" => Some(Fn1::Ceil),
            "cos" => Some(Fn1::Cos),
            "cosh" => Some(Fn1::Cosh),
            "degrees" => Some(Fn1::Degrees),
            "exp" => Some(Fn1::Exp),
            "floor" => Some(Fn1::Floor),
            "int" => Some(Fn1::Int),
            "ln" => Some(Fn1::Ln),
            "log" => Some(Fn1::Log),
            "radians" => Some(Fn1::Radians),
            "sin" => Some(Fn1::Sin),
            "sinh" => Some(Fn1::Sinh),
            "sqr" => Some(Fn1::Sqr),
            "sqrt" => Some(Fn1::Sqrt),
            "tan" => Some(Fn1::Tan),
            "tanh" => Some(Fn1::Tanh),
            _ => None,
        }
    }
}

/// Built-in functions of two arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fn2 {
    Atan2,
    Mod,
    Pow,
    Min,
    Max,
    Div,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    Const(f64),
    /// Push parameter `n`.
    Arg(u8),
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Not,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    /// `c ? a : b` with all three evaluated (operands are pure).
    Cond,
    Call1(Fn1),
    Call2(Fn2),
    /// `select(a, b, c [, d])`: negative, zero (or non-negative), positive.
    Select(u8),
    /// Another user function with `n` arguments taken from the stack.
    Call(Arc<Function>, u8),
    /// An internal function of functions.inc (`internal(n)`) with `n`
    /// arguments taken from the stack, or with the function's own arguments
    /// when `n` is [`ARGS_OF_CALLER`] (the body `function { internal(61) }`).
    Internal(u16, u8),
    /// `function { pattern { ... } }`: the pattern's value at the point
    /// popped from the stack (x, y, z).
    Pattern(Arc<PatternFunction>),
    /// One component of a pigment function's colour at the point popped
    /// from the stack (`F(x, y, z).red`).
    Pigment(Arc<PigmentFunction>, Component),
    /// Component `n` (0 to 4: x, y, z, filter, transmit) of a vector
    /// function's value, its arguments popped from the stack
    /// ([`VectorFunction::arity`] of them): `F(x, y, z).y`.
    Vector(Arc<VectorFunction>, u8),
    /// Fused forms that [`Function::optimized`] makes: the top of the stack
    /// combined with parameter `n` or a constant as the right operand, in
    /// place (`x*x` is `Arg(0), MulArg(0)`).
    AddArg(u8),
    SubArg(u8),
    MulArg(u8),
    DivArg(u8),
    AddConst(f64),
    SubConst(f64),
    MulConst(f64),
    DivConst(f64),
    /// Parameter `i` times parameter `j` (`x*x`) or a constant (`x*4`),
    /// pushed: `Arg(i)` and `MulArg(j)` or `MulConst(c)` in one op.
    ArgMulArg(u8, u8),
    ArgMulConst(u8, f64),
}

/// POV-Ray 3.7's vector functions, the two kinds the manual lists:
/// `function { spline { ... } }`, of one parameter, whose value has the
/// spline's vector size (at least 2, measured), and `function { transform
/// { ... } }`, the transformed point of its three parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum VectorFunction {
    Spline(Spline),
    /// The transform maps the argument point (as a point: translations
    /// apply).
    Transform(glam::DAffine3),
}

impl VectorFunction {
    /// How many arguments the function takes.
    pub fn arity(&self) -> usize {
        match self {
            VectorFunction::Spline(_) => 1,
            VectorFunction::Transform(_) => 3,
        }
    }

    /// The number of components of its value.
    pub fn size(&self) -> u8 {
        match self {
            VectorFunction::Spline(s) => s.size().max(2),
            VectorFunction::Transform(_) => 3,
        }
    }

    /// The value at `args` (missing ones are 0), all five components.
    pub fn eval(&self, args: &[f64]) -> [f64; 5] {
        let g = |i: usize| args.get(i).copied().unwrap_or(0.0);
        match self {
            VectorFunction::Spline(s) => s.eval(g(0)),
            VectorFunction::Transform(m) => {
                let p = m.transform_point3(glam::DVec3::new(g(0), g(1), g(2)));
                [p.x, p.y, p.z, 0.0, 0.0]
            }
        }
    }
}

/// The member selecting a float from a pigment function's colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    Red,
    Green,
    Blue,
    Filter,
    Transmit,
    Gray,
}

impl Component {
    /// The member names POV-Ray accepts after a pigment function call
    /// (measured: `.x .u` are red, `.y .v` green, `.z` blue, `.t` filter).
    pub fn from_member(name: &str) -> Option<Component> {
        Some(match name {
            "red" | "x" | "u" => Component::Red,
            "green" | "y" | "v" => Component::Green,
            "blue" | "z" => Component::Blue,
            "filter" | "t" => Component::Filter,
            "transmit" => Component::Transmit,
            "gray" | "grey" => Component::Gray,
            _ => return None,
        })
    }

    pub fn of(self, c: Color) -> f64 {
        match self {
            Component::Red => c.r,
            Component::Green => c.g,
            Component::Blue => c.b,
            Component::Filter => c.f,
            Component::Transmit => c.t,
            Component::Gray => gray(c),
        }
    }
}

/// POV-Ray 3.7's grey value of a colour (measured with `.gray`).
pub fn gray(c: Color) -> f64 {
    0.297 * c.r + 0.589 * c.g + 0.114 * c.b
}

/// Evaluates patterns and pigments for functions; implemented by the
/// renderer, which owns pattern evaluation.
pub trait TextureBackend: Send + Sync {
    fn prepare_pattern(&self, spec: &PatternSpec) -> Box<dyn PatternEval>;
    fn prepare_pigment(&self, pigment: &Pigment) -> Box<dyn PigmentEval>;
}

/// A prepared pattern: its value in [0, 1] (the block index for block
/// patterns) at a point in the function's space.
pub trait PatternEval: Send + Sync {
    fn value(&self, p: glam::DVec3) -> f64;
}

/// A prepared pigment: its colour at a point in the function's space.
pub trait PigmentEval: Send + Sync {
    fn color(&self, p: glam::DVec3) -> Color;
}

static BACKEND: OnceLock<Box<dyn TextureBackend>> = OnceLock::new();

/// Installs the evaluator of pattern and pigment functions; the first
/// installation wins (it is process-wide). Returns whether this one did.
pub fn set_backend(backend: Box<dyn TextureBackend>) -> bool {
    BACKEND.set(backend).is_ok()
}

/// Whether pattern and pigment functions can be evaluated (a backend is
/// installed). Without one they evaluate to 0.
pub fn has_backend() -> bool {
    BACKEND.get().is_some()
}

/// The pattern of `function { pattern { ... } }`, prepared on first use.
pub struct PatternFunction {
    pub spec: PatternSpec,
    prepared: OnceLock<Option<Box<dyn PatternEval>>>,
}

impl PatternFunction {
    pub fn new(spec: PatternSpec) -> Self {
        PatternFunction {
            spec,
            prepared: OnceLock::new(),
        }
    }

    pub fn value(&self, p: glam::DVec3) -> f64 {
        let prepared = self
            .prepared
            .get_or_init(|| BACKEND.get().map(|b| b.prepare_pattern(&self.spec)));
        prepared.as_ref().map_or(0.0, |e| e.value(p))
    }
}

impl PartialEq for PatternFunction {
    fn eq(&self, o: &Self) -> bool {
        self.spec == o.spec
    }
}

impl fmt::Debug for PatternFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("PatternFunction").field(&self.spec).finish()
    }
}

/// The pigment of `function { pigment { ... } }`, prepared on first use.
pub struct PigmentFunction {
    pub pigment: Pigment,
    prepared: OnceLock<Option<Box<dyn PigmentEval>>>,
}

impl PigmentFunction {
    pub fn new(pigment: Pigment) -> Self {
        PigmentFunction {
            pigment,
            prepared: OnceLock::new(),
        }
    }

    pub fn color(&self, p: glam::DVec3) -> Color {
        let prepared = self
            .prepared
            .get_or_init(|| BACKEND.get().map(|b| b.prepare_pigment(&self.pigment)));
        prepared.as_ref().map_or(Color::BLACK, |e| e.color(p))
    }
}

impl PartialEq for PigmentFunction {
    fn eq(&self, o: &Self) -> bool {
        self.pigment == o.pigment
    }
}

impl fmt::Debug for PigmentFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("PigmentFunction")
            .field(&self.pigment)
            .finish()
    }
}

impl Function {
    /// A function of `code` (postfix, needing `max_stack` stack slots).
    pub fn new(params: Vec<String>, code: Vec<Op>, max_stack: usize) -> Function {
        let nesting = 1 + crate::depth::ops_nesting(&code);
        let unsupported = code.iter().find_map(|op| match op {
            Op::Internal(id, _) if !internal_supported(*id) => Some(*id),
            Op::Call(f, _) => f.unsupported,
            _ => None,
        });
        Function {
            params,
            code,
            max_stack,
            nesting,
            unsupported,
        }
    }

    /// Levels of evaluation, each a frame of the evaluator or of the
    /// renderer's pattern code: 1, plus the most that any op needs (a
    /// call its callee's nesting, a pattern or pigment function its
    /// pattern's or pigment's depth, `crate::depth`).
    pub fn nesting(&self) -> usize {
        self.nesting
    }

    /// `function { pattern { ... } }` over the parameters (the first three
    /// are the point).
    pub fn pattern(params: Vec<String>, spec: PatternSpec) -> Function {
        Function::new(
            params,
            vec![
                Op::Arg(0),
                Op::Arg(1),
                Op::Arg(2),
                Op::Pattern(Arc::new(PatternFunction::new(spec))),
            ],
            3,
        )
    }

    /// `function { pigment { ... } }`; as a float it is the colour's grey.
    pub fn pigment(params: Vec<String>, pigment: Pigment) -> Function {
        Function::new(
            params,
            vec![
                Op::Arg(0),
                Op::Arg(1),
                Op::Arg(2),
                Op::Pigment(Arc::new(PigmentFunction::new(pigment)), Component::Gray),
            ],
            3,
        )
    }

    /// A vector function: its arguments pushed in order, then
    /// [`Op::Vector`]; as a float it is the first component.
    pub fn vector(params: Vec<String>, f: VectorFunction) -> Function {
        let n = f.arity();
        let mut code: Vec<Op> = (0..n as u8).map(Op::Arg).collect();
        code.push(Op::Vector(Arc::new(f), 0));
        Function::new(params, code, n)
    }

    /// The vector function of one built by [`Function::vector`].
    pub fn as_vector(&self) -> Option<&Arc<VectorFunction>> {
        match self.code.last() {
            Some(Op::Vector(f, 0)) if self.code.len() == f.arity() + 1 => Some(f),
            _ => None,
        }
    }

    /// A vector function's value at `args`: the components and the size.
    pub fn eval_vector(&self, args: &[f64]) -> Option<([f64; 5], u8)> {
        self.as_vector().map(|f| (f.eval(args), f.size()))
    }

    /// The pigment of a pigment function (one built by [`Function::pigment`]).
    pub fn as_pigment(&self) -> Option<&Arc<PigmentFunction>> {
        match self.code.as_slice() {
            [Op::Arg(0), Op::Arg(1), Op::Arg(2), Op::Pigment(p, _)] => Some(p),
            _ => None,
        }
    }

    /// A pigment function's colour at the point given by `args`.
    pub fn eval_color(&self, args: &[f64]) -> Option<Color> {
        let g = |i: usize| args.get(i).copied().unwrap_or(0.0);
        self.as_pigment()
            .map(|p| p.color(glam::DVec3::new(g(0), g(1), g(2))))
    }

    /// An internal function number this function uses (directly or through
    /// the functions it calls) that [`internal`] does not model.
    pub fn unsupported_internal(&self) -> Option<u16> {
        self.unsupported
    }

    /// The same function in fewer ops, for callers that evaluate it many
    /// times (isosurfaces): the arithmetic of constants is done here, a
    /// parameter or constant right operand is fused into its operator (a
    /// parameter times another or a constant into one push), and
    /// a call of a function whose whole body is an internal function
    /// (functions.inc's `f_sphere` and the like) becomes that internal
    /// function on the same arguments; called functions are optimized too.
    /// `pow` by a constant 1 goes and by 2 becomes a square (IEEE gives
    /// both the same bits). Every value is computed by the same operations
    /// in the same order, so results are bit-identical. `max_stack` still bounds the stack, which
    /// only gets shallower.
    pub fn optimized(&self) -> Function {
        let mut code: Vec<Op> = Vec::with_capacity(self.code.len());
        for op in &self.code {
            let op = match op {
                Op::Call(f, n) => match f.code.as_slice() {
                    [Op::Internal(id, ARGS_OF_CALLER)] => Op::Internal(*id, *n),
                    _ => Op::Call(Arc::new(f.optimized()), *n),
                },
                op => op.clone(),
            };
            // pow(a, 1) is a, bit for bit (NaN, infinities and -0
            // included): the call goes and the base stays on the stack.
            if let (Op::Call2(Fn2::Pow), [.., Op::Const(c)]) = (&op, code.as_slice()) {
                if *c == 1.0 {
                    code.pop();
                    continue;
                }
            }
            let fused = match (&op, code.as_slice()) {
                (Op::Call2(f), [.., Op::Const(a), Op::Const(b)]) => {
                    let (a, b) = (*a, *b);
                    code.truncate(code.len() - 2);
                    Some(Op::Const(call2(*f, a, b)))
                }
                // pow(a, 2) is a·a, bit for bit: both round the exact
                // square once (checked on 2·10⁷ random bases).
                (Op::Call2(Fn2::Pow), [.., Op::Const(c)]) if *c == 2.0 => {
                    code.pop();
                    Some(Op::Call1(Fn1::Sqr))
                }
                (Op::Add | Op::Sub | Op::Mul | Op::Div, [.., Op::Const(a), Op::Const(b)]) => {
                    let (a, b) = (*a, *b);
                    code.truncate(code.len() - 2);
                    Some(Op::Const(match op {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        _ => a / b,
                    }))
                }
                (Op::Add | Op::Sub | Op::Mul | Op::Div, [.., Op::Arg(i)]) => {
                    let i = *i;
                    code.pop();
                    Some(match op {
                        Op::Add => Op::AddArg(i),
                        Op::Sub => Op::SubArg(i),
                        Op::Mul => Op::MulArg(i),
                        _ => Op::DivArg(i),
                    })
                }
                (Op::Add | Op::Sub | Op::Mul | Op::Div, [.., Op::Const(c)]) => {
                    let c = *c;
                    code.pop();
                    Some(match op {
                        Op::Add => Op::AddConst(c),
                        Op::Sub => Op::SubConst(c),
                        Op::Mul => Op::MulConst(c),
                        _ => Op::DivConst(c),
                    })
                }
                (Op::Neg, [.., Op::Const(a)]) => {
                    let a = *a;
                    code.pop();
                    Some(Op::Const(-a))
                }
                (Op::Call1(f), [.., Op::Const(a)]) => {
                    let a = *a;
                    code.pop();
                    Some(Op::Const(call1(*f, a)))
                }
                _ => None,
            };
            let op = fused.unwrap_or(op);
            let last_arg = match code.last() {
                Some(Op::Arg(i)) => Some(*i),
                _ => None,
            };
            let op = match (op, last_arg) {
                (Op::MulArg(j), Some(i)) => {
                    code.pop();
                    Op::ArgMulArg(i, j)
                }
                (Op::MulConst(c), Some(i)) => {
                    code.pop();
                    Op::ArgMulConst(i, c)
                }
                (op, _) => op,
            };
            code.push(op);
        }
        Function::new(self.params.clone(), code, self.max_stack)
    }

    /// Evaluates with `args` bound to the parameters (missing ones are 0).
    pub fn eval(&self, args: &[f64]) -> f64 {
        // Zeroing all 64 inline slots for every call was 5% of an
        // isosurface render: most functions need a handful. `run` keeps
        // the top of the stack in a register and leaves slot 0 unused, so
        // `max_stack` values need `max_stack` slots.
        if self.max_stack < SMALL_STACK {
            let mut stack = [0.0f64; SMALL_STACK];
            self.run(args, &mut stack)
        } else if self.max_stack < INLINE_STACK {
            let mut stack = [0.0f64; INLINE_STACK];
            self.run(args, &mut stack)
        } else {
            let mut stack = vec![0.0f64; self.max_stack + 1];
            self.run(args, stack.as_mut_slice())
        }
    }

    /// The postfix interpreter. With `d` values on the stack, the top one
    /// is `acc` and the others are slots 1 to `d - 1`: an operator that
    /// takes the top value and a parameter or constant touches no memory.
    fn run<S: Slots + ?Sized>(&self, args: &[f64], stack: &mut S) -> f64 {
        let arg = |i: u8| args.get(i as usize).copied().unwrap_or(0.0);
        let mut d = 0usize;
        let mut acc = 0.0f64;
        macro_rules! push {
            ($v:expr) => {{
                let v = $v;
                *stack.slot(d) = acc;
                acc = v;
                d += 1;
            }};
        }
        // The second value from the top, popped.
        macro_rules! pop_below {
            () => {{
                d -= 1;
                *stack.slot(d)
            }};
        }
        // The top `n` values as one slice (the top moved into its slot),
        // replaced by the value `f` computes from them.
        macro_rules! call_n {
            ($n:expr, $f:expr) => {{
                let n: usize = $n;
                *stack.slot(d) = acc;
                // The values below the arguments stay in their slots.
                acc = $f(stack.range(d + 1 - n, d + 1));
                d = d + 1 - n;
            }};
        }
        for op in &self.code {
            match op {
                Op::Const(c) => push!(*c),
                Op::Arg(i) => push!(arg(*i)),
                Op::Neg => acc = -acc,
                Op::Not => acc = b(acc == 0.0),
                Op::Call1(f) => acc = call1(*f, acc),
                Op::Cond => {
                    let e = acc;
                    let t = pop_below!();
                    let c = pop_below!();
                    acc = if c != 0.0 { t } else { e };
                }
                Op::Select(n) => {
                    let four = *n == 4;
                    let dd = if four { acc } else { f64::NAN };
                    let c = if four { pop_below!() } else { acc };
                    let bb = pop_below!();
                    let a = pop_below!();
                    acc = if a < 0.0 {
                        bb
                    } else if four {
                        if a == 0.0 {
                            c
                        } else {
                            dd
                        }
                    } else {
                        c
                    };
                }
                Op::Call(f, n) => call_n!(*n as usize, |s: &[f64]| f.eval(s)),
                Op::Internal(id, ARGS_OF_CALLER) => push!(internal(*id, args)),
                Op::Internal(id, n) => call_n!(*n as usize, |s: &[f64]| internal(*id, s)),
                Op::Pattern(f) => {
                    call_n!(3, |s: &[f64]| f.value(glam::DVec3::new(s[0], s[1], s[2])))
                }
                Op::Pigment(f, c) => call_n!(3, |s: &[f64]| c
                    .of(f.color(glam::DVec3::new(s[0], s[1], s[2])))),
                Op::Vector(f, c) => {
                    call_n!(f.arity(), |s: &[f64]| f.eval(s)[*c as usize])
                }
                Op::AddArg(i) => acc += arg(*i),
                Op::SubArg(i) => acc -= arg(*i),
                Op::MulArg(i) => acc *= arg(*i),
                Op::DivArg(i) => acc /= arg(*i),
                Op::AddConst(c) => acc += c,
                Op::SubConst(c) => acc -= c,
                Op::MulConst(c) => acc *= c,
                Op::DivConst(c) => acc /= c,
                Op::ArgMulArg(i, j) => push!(arg(*i) * arg(*j)),
                Op::ArgMulConst(i, c) => push!(arg(*i) * c),
                Op::Add => acc = pop_below!() + acc,
                Op::Sub => acc = pop_below!() - acc,
                Op::Mul => acc = pop_below!() * acc,
                Op::Div => acc = pop_below!() / acc,
                Op::Lt => acc = b(pop_below!() < acc),
                Op::Le => acc = b(pop_below!() <= acc),
                Op::Gt => acc = b(pop_below!() > acc),
                Op::Ge => acc = b(pop_below!() >= acc),
                Op::Eq => acc = b(pop_below!() == acc),
                Op::Ne => acc = b(pop_below!() != acc),
                Op::And => {
                    let l = pop_below!();
                    acc = b(l != 0.0 && acc != 0.0);
                }
                Op::Or => {
                    let l = pop_below!();
                    acc = b(l != 0.0 || acc != 0.0);
                }
                Op::Call2(f) => acc = call2(*f, pop_below!(), acc),
            }
        }
        if d == 0 {
            0.0
        } else {
            acc
        }
    }
}

/// The value stack of [`Function::run`]. The inline arrays have
/// power-of-two sizes and index modulo their size, which takes the bounds
/// checks out of the loop (`eval` picks an array larger than the stack).
trait Slots {
    fn slot(&mut self, i: usize) -> &mut f64;
    fn range(&self, from: usize, to: usize) -> &[f64];
}

impl<const N: usize> Slots for [f64; N] {
    fn slot(&mut self, i: usize) -> &mut f64 {
        &mut self[i % N]
    }
    fn range(&self, from: usize, to: usize) -> &[f64] {
        &self[from..to]
    }
}

impl Slots for [f64] {
    fn slot(&mut self, i: usize) -> &mut f64 {
        &mut self[i]
    }
    fn range(&self, from: usize, to: usize) -> &[f64] {
        &self[from..to]
    }
}

fn b(x: bool) -> f64 {
    if x {
        1.0
    } else {
        0.0
    }
}

pub fn call1(f: Fn1, x: f64) -> f64 {
    match f {
        Fn1::Abs => x.abs(),
        Fn1::Acos => x.acos(),
        Fn1::Acosh => x.acosh(),
        Fn1::Asin => x.asin(),
        Fn1::Asinh => x.asinh(),
        Fn1::Atan => x.atan(),
        Fn1::Atanh => x.atanh(),
        Fn1::Ceil => x.ceil(),
        Fn1::Cos => x.cos(),
        Fn1::Cosh => x.cosh(),
        Fn1::Degrees => x.to_degrees(),
        Fn1::Exp => x.exp(),
        Fn1::Floor => x.floor(),
        Fn1::Int => x.trunc(),
        Fn1::Ln => x.ln(),
        Fn1::Log => x.log10(),
        Fn1::Radians => x.to_radians(),
        Fn1::Sin => x.sin(),
        Fn1::Sinh => x.sinh(),
        Fn1::Sqr => x * x,
        Fn1::Sqrt => x.sqrt(),
        Fn1::Tan => x.tan(),
        Fn1::Tanh => x.tanh(),
    }
}

pub fn call2(f: Fn2, a: f64, c: f64) -> f64 {
    match f {
        Fn2::Atan2 => a.atan2(c),
        // POV-Ray's mod keeps the sign of the dividend (C fmod).
        Fn2::Mod => a % c,
        Fn2::Pow => a.powf(c),
        Fn2::Min => a.min(c),
        Fn2::Max => a.max(c),
        Fn2::Div => (a / c).trunc(),
    }
}

/// The internal functions behind functions.inc, by number. Arguments are
/// `x, y, z` then the function's own parameters. Each formula here was
/// checked against values printed by POV-Ray 3.7 (`sdl` tests); numbers
/// not modelled yet evaluate to 0 (the front end warns once per scene).
pub fn internal(id: u16, a: &[f64]) -> f64 {
    let g = |i: usize| a.get(i).copied().unwrap_or(0.0);
    let (x, y, z) = (g(0), g(1), g(2));
    // Functions with a field strength are clipped to POV-Ray's field
    // limit of 10 either side (measured).
    let field = |v: f64| v.clamp(-10.0, 10.0);
    match id {
        // f_ellipsoid(x,y,z, inverse scales sx, sy, sz)
        17 => ((x * g(3)).powi(2) + (y * g(4)).powi(2) + (z * g(5)).powi(2)).sqrt(),
        // f_heart(x,y,z, field strength)
        23 => {
            let s = 2.0 * x * x + y * y + z * z - 1.0;
            field(-g(3) * (s * s * s - 0.1 * x * x * z * z * z - y * y * z * z * z))
        }
        // f_paraboloid(x,y,z, field strength)
        45 => g(3) * (y - x * x - z * z),
        // f_ph(x,y,z): the latitude angle from +y
        47 => {
            let r = (x * x + y * y + z * z).sqrt();
            if r > 0.0 {
                (y / r).acos()
            } else {
                0.0
            }
        }
        // f_r(x,y,z): the distance from the origin
        57 => (x * x + y * y + z * z).sqrt(),
        // f_noise3d(x,y,z): POV-Ray's solid noise with the default
        // generator (the one bozo uses), in [0, 1].
        76 => crate::noise::noise(
            glam::DVec3::new(x, y, z),
            crate::noise::NoiseGenerator::default(),
        ),
        // f_rounded_box(x,y,z, radius, sx, sy, sz); POV-Ray's values are
        // 1e-6 below the exact distance.
        60 => {
            let r = g(3);
            let qx = (x.abs() - g(4) + r).max(0.0);
            let qy = (y.abs() - g(5) + r).max(0.0);
            let qz = (z.abs() - g(6) + r).max(0.0);
            (qx * qx + qy * qy + qz * qz).sqrt() - r - 1e-6
        }
        // f_comma(x,y,z, scale s), measured in POV-Ray 3.7 (exact at 30000
        // random points for s = 1, 2, 0.5, 0, -1, -0.3): a ball of radius
        // s/2 centred at (s/2, 0, 0) joined to a tail, a tube about the
        // circle of radius 3s/4 around (-s/4, 0, 0) in the xz plane whose
        // radius is (s/2) cos(θ/2), θ = |atan2(z, x)| the angle about the
        // origin (so it tapers to nothing at (-s, 0, 0)); the tail is cut
        // off at z = 0. On the y axis x reads 1e-4.
        9 => {
            let s = g(3);
            let x = if x == 0.0 && z == 0.0 { 1e-4 } else { x };
            let ball = ((x - 0.5 * s).powi(2) + y * y + z * z).sqrt() - 0.5 * s;
            let d = 0.75 * s - (x + 0.25 * s).hypot(z);
            let theta = z.atan2(x).abs();
            let tail = y.hypot(d) - 0.5 * s * (0.5 * theta).cos();
            ball.min(tail.max(-z))
        }
        // f_helical_torus(x,y,z, P0..P9), measured in POV-Ray 3.7 (issue #3;
        // docs/sdl.md). With ρ = |(x, z)|, the tube distance
        // T = |(ρ - P0, y)|, θ = atan2(-x, z) about the major circle and
        // ψ = atan2(P0 - ρ, y) about the tube (θ = -π/2 on the y axis): a = P1 θ + P2 ψ, and d is
        // a - π wrapped into [-π, π] (the strands sit at a ≡ π).
        // h = min(T + P5, √((T - P5)² + P6 d²)), where a negative square
        // (P6 < 0) wins that min and loses the next one, as POV-Ray's NaN
        // does; the grooves scale the fatness P3 by
        // cos(P7 atan2(P8 d, T - P5) + P9 θ); f = min(h - P3 groove,
        // P0 + ρ - P5) - P4.
        24 => {
            use std::f64::consts::{PI, TAU};
            let (major, loops, twist, fat) = (g(3), g(4), g(5), g(6));
            let (threshold, minor, strand) = (g(7), g(8), g(9));
            let (period, amplitude, phase) = (g(10), g(11), g(12));
            let rho = x.hypot(z);
            let t = (rho - major).hypot(y);
            // On the y axis POV-Ray reads θ = -π/2.
            let theta = if x == 0.0 && z == 0.0 {
                -0.5 * PI
            } else {
                (-x).atan2(z)
            };
            let a = loops * theta + twist * (major - rho).atan2(y);
            let d = (a - PI).rem_euclid(TAU);
            let d = if d > PI { d - TAU } else { d };
            let h = ((t - minor).powi(2) + strand * d * d).sqrt();
            let outer = t + minor;
            let h = if outer < h { outer } else { h };
            let groove = (period * (amplitude * d).atan2(t - minor) + phase * theta).cos();
            let v = h - fat * groove;
            let core = major + rho - minor;
            (if v < core { v } else { core }) - threshold
        }
        // f_sphere(x,y,z, radius)
        61 => (x * x + y * y + z * z).sqrt() - g(3),
        // f_th(x,y,z): the longitude angle about +y
        69 => x.atan2(z),
        // f_torus(x,y,z, major, minor)
        70 => {
            let r = (x * x + z * z).sqrt() - g(3);
            (r * r + y * y).sqrt() - g(4)
        }
        // f_torus2(x,y,z, field strength, major, minor)
        71 => {
            let (major, minor) = (g(4), g(5));
            let s = x * x + y * y + z * z + major * major - minor * minor;
            field(-g(3) * (s * s - 4.0 * major * major * (x * x + z * z)))
        }
        // f_crossed_trough(x,y,z, field strength)
        11 => field(g(3) * poly(x, y, z, CROSSED_TROUGH)),
        // f_cubic_saddle(x,y,z, field strength)
        12 => field(g(3) * poly(x, y, z, CUBIC_SADDLE)),
        // f_cushion(x,y,z, field strength)
        13 => field(g(3) * poly(x, y, z, CUSHION)),
        // f_devils_curve(x,y,z, field strength)
        14 => field(g(3) * poly(x, y, z, DEVILS_CURVE)),
        // f_glob(x,y,z, field strength)
        22 => field(g(3) * poly(x, y, z, GLOB)),
        // f_hunt_surface(x,y,z, field strength)
        30 => field(g(3) * poly(x, y, z, HUNT_SURFACE)),
        // f_klein_bottle(x,y,z, field strength)
        35 => field(g(3) * poly(x, y, z, KLEIN_BOTTLE)),
        // f_kummer_surface_v1(x,y,z, field strength)
        36 => field(g(3) * poly(x, y, z, KUMMER_SURFACE_V1)),
        // f_lemniscate_of_gerono(x,y,z, field strength)
        38 => field(g(3) * poly(x, y, z, LEMNISCATE_OF_GERONO)),
        // f_mitre(x,y,z, field strength)
        41 => field(g(3) * poly(x, y, z, MITRE)),
        // f_nodal_cubic(x,y,z, field strength)
        42 => field(g(3) * poly(x, y, z, NODAL_CUBIC)),
        // f_odd(x,y,z, field strength)
        43 => field(g(3) * poly(x, y, z, ODD)),
        // f_pillow(x,y,z, field strength)
        48 => field(g(3) * poly(x, y, z, PILLOW)),
        // f_piriform(x,y,z, field strength)
        49 => field(g(3) * poly(x, y, z, PIRIFORM)),
        // f_quartic_paraboloid(x,y,z, field strength)
        54 => field(g(3) * poly(x, y, z, QUARTIC_PARABOLOID)),
        // f_quartic_saddle(x,y,z, field strength)
        55 => field(g(3) * poly(x, y, z, QUARTIC_SADDLE)),
        // f_steiners_roman(x,y,z, field strength)
        65 => field(g(3) * poly(x, y, z, STEINERS_ROMAN)),
        // f_torus_gumdrop(x,y,z, field strength)
        72 => field(g(3) * poly(x, y, z, TORUS_GUMDROP)),
        // f_umbrella(x,y,z, field strength)
        73 => field(g(3) * poly(x, y, z, UMBRELLA)),
        // f_bicorn(x,y,z, field strength, a): y^2 (a^2 - rho) - (rho + 2ay - a^2)^2
        // with rho = x^2 + z^2.
        4 => {
            let (a, rho) = (g(4), x * x + z * z);
            let q = rho + 2.0 * a * y - a * a;
            field(g(3) * (y * y * (a * a - rho) - q * q))
        }
        // f_bifolia(x,y,z, field strength, a): a y (x^2 + z^2) - r^4.
        5 => {
            let r2 = x * x + y * y + z * z;
            field(g(3) * (g(4) * y * (x * x + z * z) - r2 * r2))
        }
        // f_boy_surface(x,y,z, field strength, scale): the scale multiplies
        // the whole polynomial (measured).
        8 => field(g(3) * g(4) * poly(x, y, z, BOY_SURFACE)),
        // f_folium_surface(x,y,z, field strength, neck a, divergence b).
        20 => {
            let (a, b) = (g(4), g(5));
            let s = y * y + z * z;
            field(g(3) * (s * (1.0 - (4.0 * a - b) * x) + (1.0 + b) * x * x))
        }
        // f_hyperbolic_torus(x,y,z, field strength, major R, minor r).
        31 => {
            let (r2, m2) = (g(4) * g(4), g(5) * g(5));
            let q = x * x + y * y - z * z;
            field(
                g(3) * (-q * q + 2.0 * (r2 + m2) * (x * x - z * z)
                    - 2.0 * (r2 - m2) * y * y
                    - (r2 - m2) * (r2 - m2)),
            )
        }
        // f_kampyle_of_eudoxus(x,y,z, field strength, a, b):
        // b^2 x^4 - (a b)^2 x^2 - y^2 - z^2.
        33 => {
            let (a, b) = (g(4), g(5));
            field(g(3) * (b * b * x.powi(4) - (a * b).powi(2) * x * x - y * y - z * z))
        }
        // f_kummer_surface_v2(x,y,z, field strength, a, b, c):
        // 1 - a r^2 - c xyz - (x^4 + y^4 + z^4) - b (x^2y^2 + y^2z^2 + z^2x^2).
        37 => {
            let (a, b, c) = (g(4), g(5), g(6));
            let (x2, y2, z2) = (x * x, y * y, z * z);
            field(
                g(3) * (1.0
                    - a * (x2 + y2 + z2)
                    - c * x * y * z
                    - (x2 * x2 + y2 * y2 + z2 * z2)
                    - b * (x2 * y2 + y2 * z2 + z2 * x2)),
            )
        }
        // f_ovals_of_cassini(x,y,z, field strength, major a, filling b,
        // thickness c).
        44 => {
            let (a2, b, c) = (g(4) * g(4), g(5), g(6));
            let r2 = x * x + y * y + z * z;
            field(
                g(3) * (-r2 * r2 - 2.0 * a2 * y * y + a2 * (c - 2.0) * (x * x + z * z) - a2 * a2
                    + b * b),
            )
        }
        // f_parabolic_torus(x,y,z, field strength, major R, minor r).
        46 => {
            let (r2, m2) = (g(4) * g(4), g(5) * g(5));
            let s = x * x + y * y;
            field(
                g(3) * (-s * s + 2.0 * z * s - z * z + (r2 + m2) * (x * x - z)
                    - (r2 - m2) * y * y
                    - (r2 - m2) * (r2 - m2)),
            )
        }
        // f_quartic_cylinder(x,y,z, field strength, diameter a, width b).
        56 => {
            let (a, b) = (g(4), g(5));
            let rho = x * x + z * z;
            field(g(3) * (b * b * (a * a - rho) - y * y * rho))
        }
        // f_strophoid(x,y,z, field strength, size a, sharpness b, flatness c).
        66 => {
            let (a, b, c) = (g(4), g(5), g(6));
            field(g(3) * (c * c * x * x * (x + a) + (x - b) * (y * y + z * z)))
        }
        // f_algbr_cyl1..4(x,y,z, field strength, field limit, SOR switch,
        // SOR offset, SOR angle): plane curves, clipped at the field limit.
        0..=3 => {
            let (u, v) = sor_uv(x, y, z, g(5), g(6), g(7));
            let curve = match id {
                0 => v * v - u * u + u.abs().powi(3),
                1 => 2.0 * v.powi(3) + 3.0 * u * u * v - v * v - v.powi(4) - 2.0 * u.powi(4),
                2 => -v * v + u * v * v + 2.0 * u * u * v - u * u * v * v - u.powi(4),
                _ => {
                    let r2 = u * u + v * v;
                    v.powi(3) - 3.0 * u * u * v - r2 * r2
                }
            };
            let limit = g(4).abs();
            (g(3) * curve).clamp(-limit, limit)
        }
        // f_devils_curve_2d(x,y,z, field strength, a, b, SOR switch,
        // offset, angle): v^4 - u^4 + a^2 u^2 - b^2 v^2.
        15 => {
            let (a, b) = (g(4), g(5));
            let (u, v) = sor_uv(x, y, z, g(6), g(7), g(8));
            field(g(3) * (v.powi(4) - u.powi(4) + a * a * u * u - b * b * v * v))
        }
        // f_folium_surface_2d(x,y,z, field strength, neck a, divergence b,
        // SOR switch, offset, angle).
        21 => {
            let (a, b) = (g(4), g(5));
            let (u, v) = sor_uv(x, y, z, g(6), g(7), g(8));
            field(-g(3) * (v * v * (1.0 - (4.0 * a - b) * u) + (1.0 + b) * u * u))
        }
        // f_kampyle_of_eudoxus_2d(x,y,z, field strength, a, b, SOR switch,
        // offset, angle): b^2 u^4 - a b^3 u^2 - v^2.
        34 => {
            let (a, b) = (g(4), g(5));
            let (u, v) = sor_uv(x, y, z, g(6), g(7), g(8));
            field(g(3) * (b * b * u.powi(4) - a * b.powi(3) * u * u - v * v))
        }
        // f_lemniscate_of_gerono_2d(x,y,z, field strength, a, b, SOR switch,
        // offset, angle): (a b)^2 u^2 - b^2 u^4 - v^2.
        39 => {
            let (a, b) = (g(4), g(5));
            let (u, v) = sor_uv(x, y, z, g(6), g(7), g(8));
            field(g(3) * ((a * b).powi(2) * u * u - b * b * u.powi(4) - v * v))
        }
        // f_piriform_2d(x,y,z, field strength, a, b, c, SOR switch, offset,
        // angle): a c^2 u^3 + b c^2 u^4 - v^2.
        50 => {
            let (a, b, c) = (g(4), g(5), g(6));
            let (u, v) = sor_uv(x, y, z, g(7), g(8), g(9));
            field(g(3) * (c * c * u.powi(3) * (a + b * u) - v * v))
        }
        // f_strophoid_2d(x,y,z, field strength, a, b, c, SOR switch,
        // offset, angle): f_strophoid's curve in the plane.
        67 => {
            let (a, b, c) = (g(4), g(5), g(6));
            let (u, v) = sor_uv(x, y, z, g(7), g(8), g(9));
            field(g(3) * (c * c * u * u * (u + a) + (u - b) * v * v))
        }
        // f_witch_of_agnesi(x,y,z, field strength, a): a (1 - y) - y (x^2 + z^2).
        74 => field(g(3) * (g(4) * (1.0 - y) - y * (x * x + z * z))),
        // f_witch_of_agnesi_2d(x,y,z, field strength, a, b, SOR switch,
        // offset, angle): b - v (u^2 + a^2).
        75 => {
            let (a, b) = (g(4), g(5));
            let (u, v) = sor_uv(x, y, z, g(6), g(7), g(8));
            field(g(3) * (b - v * (u * u + a * a)))
        }
        // f_helix1(x,y,z, count, period, minor r, major R, shape, cross
        // section type, cross section angle): `count` strands; strand k
        // lies at angle pi (2k + 1) / count - period y. The cross section
        // is measured in (rho - R, angle offset / (period shape)), rotated
        // by the angle, never more than rho + R - r (measured).
        25 => {
            let (n, period, r, major) = (g(3), g(4), g(5), g(6));
            let rho = x.hypot(z);
            let spacing = std::f64::consts::TAU / n;
            let mut d = (z.atan2(x) - (std::f64::consts::PI / n - period * y)).rem_euclid(spacing);
            if d > spacing / 2.0 {
                d -= spacing;
            }
            let scale = period * g(7);
            let b = if scale != 0.0 { d / scale } else { 0.0 };
            let (s, c) = g(9).to_radians().sin_cos();
            let a = rho - major;
            let dist = cross_section(c * a - s * b, s * a + c * b, g(8));
            (dist - r).min(rho + major - r)
        }
        // f_polytubes(x,y,z, count, c0..c4): `count` tubes about the y
        // axis, tube k at angle pi/2 + 2 pi k / count and at distance
        // c0 + c1 y + ... + c4 y^4 from the axis (the opposite side when
        // negative); the value is the distance to the nearest tube's centre
        // in the horizontal plane (measured).
        52 => {
            let c = g(4) + y * (g(5) + y * (g(6) + y * (g(7) + y * g(8))));
            let mut centre = std::f64::consts::FRAC_PI_2;
            if c < 0.0 {
                centre += std::f64::consts::PI;
            }
            let spacing = std::f64::consts::TAU / g(3);
            let mut d = (z.atan2(x) - centre).rem_euclid(spacing);
            if d > spacing / 2.0 {
                d -= spacing;
            }
            let rho = x.hypot(z);
            let (s, co) = d.sin_cos();
            (rho * s).hypot(rho * co - c.abs())
        }
        // f_blob2(x,y,z, separation, inverse size k, strength c, threshold
        // t): t - c (exp(-k r1^2) + exp(-k r2^2)), the second component at
        // x = separation.
        7 => {
            let (sep, k, c, t) = (g(3), g(4), g(5), g(6));
            let r1 = x * x + y * y + z * z;
            let r2 = (x - sep).powi(2) + y * y + z * z;
            t - c * ((-k * r1).exp() + (-k * r2).exp())
        }
        // f_poly4(x,y,z, c0..c4): the distance from the y axis minus
        // c0 + c1 y + ... + c4 y^4.
        51 => x.hypot(z) - (g(3) + y * (g(4) + y * (g(5) + y * (g(6) + y * g(7))))),
        // f_mesh1(x,y,z, x spacing, z spacing, xz thickness, weave
        // amplitude, y thickness): threads along x at z = k dz and along z
        // at x = k dx, thread k of family f raised by (-1)^(k+f) amplitude
        // cos(pi u / spacing along it); the value is the distance to the
        // nearest thread with offsets scaled by the thicknesses (measured).
        40 => {
            let (dx, dz, tx, amp, ty) = (g(3), g(4), g(5), g(6), g(7));
            let mut best = f64::INFINITY;
            for (family, u, w, du, dw) in [(0, x, z, dx, dz), (1, z, x, dz, dx)] {
                let k = (w / dw).round();
                for kk in [k - 1.0, k, k + 1.0] {
                    let sign = if (kk as i64 + family).rem_euclid(2) == 0 {
                        1.0
                    } else {
                        -1.0
                    };
                    let yc = amp * sign * (std::f64::consts::PI * u / du).cos();
                    best = best.min(((w - kk * dw) * tx).hypot((y - yc) * ty));
                }
            }
            best
        }
        // f_spiral(x,y,z, winding distance w, thickness, outer radius,
        // unused, unused, cross section type): an Archimedean spiral in the
        // xz plane whose windings cross +x at w/2 + k w, the cross section
        // in (radial offset, y), no further out than the outer radius
        // (measured).
        64 => {
            let (w, t, outer) = (g(3), g(4), g(5));
            let rho = x.hypot(z);
            let mut d = (rho + w * z.atan2(x) / std::f64::consts::TAU - w / 2.0).rem_euclid(w);
            if d > w / 2.0 {
                d -= w;
            }
            (cross_section(d, y, g(8)) - t).max((x * x + y * y + z * z).sqrt() - outer)
        }
        // f_spikes_2d(x,y,z, height, x frequency, z frequency, rate):
        // y - height cos(fx x) cos(fz z) exp(-rate (x^2 + z^2)).
        63 => {
            let damp = (-g(6) * (x * x + z * z)).exp();
            y - g(3) * (g(4) * x).cos() * (g(5) * z).cos() * damp
        }
        // f_cross_ellipsoids / f_isect_ellipsoids(x,y,z, eccentricity e,
        // inverse size k, diameter c, threshold t): t - c times the largest
        // (union) or smallest (intersection) of exp(-k (x^2 + e (y^2 + z^2)))
        // and its two rotations; f_flange_cover(x,y,z, spikiness e, inverse
        // size k, flange c, threshold t): t - c times their sum (measured).
        10 | 19 | 32 => {
            let (e, k, c, t) = (g(3), g(4), g(5), g(6));
            let (x2, y2, z2) = (x * x, y * y, z * z);
            let q = [x2 + e * (y2 + z2), y2 + e * (x2 + z2), z2 + e * (x2 + y2)];
            let v = q.map(|q| (-k * q).exp());
            let pick = if id == 10 {
                v[0].max(v[1]).max(v[2])
            } else if id == 19 {
                v[0] + v[1] + v[2]
            } else {
                v[0].min(v[1]).min(v[2])
            };
            t - c * pick
        }
        // f_hex_x(x,y,z, unused): the hexagonal distance (sides facing
        // +-x and +-60 degrees) from the nearest centre of a lattice
        // spanned by <sqrt 3, 0> and <sqrt 3 / 2, 1.5> in the xy plane.
        27 => hex_x(x, y),
        // f_hex_y(x,y,z, unused): the distance to the nearest line of a
        // triangular grid (lines 1.5 apart at 0, 60 and 120 degrees).
        28 => {
            let line = |d: f64| (d - 1.5 * (d / 1.5).round()).abs();
            let (s, c) = (3f64.sqrt() / 2.0, 0.5);
            line(y).min(line(s * x - c * y)).min(line(s * x + c * y))
        }
        // f_superellipsoid(x,y,z, e, n): 1 - the superquadric "radius"
        // ((|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n))^(n/2).
        68 => {
            let (e, n) = (g(3), g(4));
            let s =
                (x.abs().powf(2.0 / e) + y.abs().powf(2.0 / e)).powf(e / n) + z.abs().powf(2.0 / n);
            1.0 - s.powf(n / 2.0)
        }
        // f_ridged_mf(x,y,z, H, lacunarity, octaves, offset, gain,
        // generator): Musgrave's ridged multifractal (docs/sdl.md).
        59 => ridged_mf(
            glam::DVec3::new(x, y, z),
            g(3),
            g(4),
            g(5),
            g(6),
            g(7),
            generator(g(8)),
        ),
        // f_blob(x,y,z, separation, strength s1, inverse radius k1,
        // strength s2, inverse radius k2): components at x = -separation/2
        // and +separation/2, each -s (1 - k^2 r^2)^2 inside its radius
        // (measured).
        6 => {
            let component = |cx: f64, s: f64, k: f64| {
                let r2 = ((x - cx).powi(2) + y * y + z * z) * k * k;
                if r2 < 1.0 {
                    s * (1.0 - r2).powi(2)
                } else {
                    0.0
                }
            };
            -(component(-g(3) / 2.0, g(4), g(5)) + component(g(3) / 2.0, g(6), g(7)))
        }
        // f_dupin_cyclid(x,y,z, field strength, major R, minor r, x
        // displacement dx, y displacement dy, inversion radius k): the torus
        // about y, displaced, seen through the inversion p -> k^2 p / |p|^2,
        // multiplied out by |p|^4. POV-Ray's polynomial carries an extra
        // 8 (R^2 - r^2) dy Y term (measured, residual < 1e-14).
        16 => {
            let (major, minor, dx, dy, k2) = (g(4), g(5), g(6), g(7), g(8) * g(8));
            let s = x * x + y * y + z * z;
            let a = major * major - minor * minor;
            let u = k2 * k2 - 2.0 * k2 * (dx * x + dy * y) + (dx * dx + dy * dy + a) * s;
            let t = u * u - 4.0 * major * major * ((k2 * x - dx * s).powi(2) + k2 * k2 * z * z)
                + 8.0 * a * dy * k2 * y * s;
            field(-g(3) * t)
        }
        // f_enneper(x,y,z, field strength): (A - 2 z^2 / 9)^3 + 1.5 A^2 with
        // A = (x^2 - y^2) / (2 z), where 1/z is taken as 5 for |z| < 0.2
        // (measured: a polynomial in that band, symmetric in z).
        18 => {
            let inv_z = if z.abs() >= 0.2 { 1.0 / z } else { 5.0 };
            let a = (x * x - y * y) * inv_z / 2.0;
            field(g(3) * ((a - 2.0 / 9.0 * z * z).powi(3) + 1.5 * a * a))
        }
        // f_helix2(x,y,z, unused, period, minor r, major R, unused, cross
        // section type, cross section angle): one strand at angle
        // period * y; the cross section is measured in the horizontal plane
        // along the strand's radial and tangential directions. The angle
        // has no effect in POV-Ray 3.7 (measured).
        26 => {
            let (period, r, major) = (g(4), g(5), g(6));
            let (s, c) = (period * y).sin_cos();
            let (a, b) = (x - major * c, z - major * s);
            cross_section(c * a + s * b, c * b - s * a, g(8)) - r
        }
        // f_quantum(x,y,z, unused): 1.2 - 1.6 (r^2 - 3 y^2)^2 exp(-c r),
        // a 3d_z2 orbital density; c is 4/3 to 8 digits (1.33333332,
        // measured: the exact 4/3 is 1e-8 off).
        53 => {
            let r2 = x * x + y * y + z * z;
            let q = r2 - 3.0 * y * y;
            1.2 - 1.6 * q * q * (-1.333_333_32 * r2.sqrt()).exp()
        }
        // f_spikes(x,y,z, spikiness e, hollowness k, size c, roundness
        // w, fatness t): c (sum of exp(-k q_i) - t exp(-w r^2)) with
        // q = x^2 + e (y^2 + z^2) and its two rotations (measured).
        62 => {
            let (e, k, c, w, t) = (g(3), g(4), g(5), g(6), g(7));
            let (x2, y2, z2) = (x * x, y * y, z * z);
            let sum = [x2 + e * (y2 + z2), y2 + e * (x2 + z2), z2 + e * (x2 + y2)]
                .iter()
                .map(|q| (-k * q).exp())
                .sum::<f64>();
            c * (sum - t * (-w * (x2 + y2 + z2)).exp())
        }
        // f_hetero_mf(x,y,z, H, lacunarity, octaves, offset, T,
        // generator): Musgrave's hetero terrain (docs/sdl.md).
        29 => hetero_mf(
            glam::DVec3::new(x, y, z),
            [g(3), g(4), g(5), g(6), g(7)],
            generator(g(8)),
        ),
        // f_ridge(x,y,z, lambda, octaves, omega, offset, ridge,
        // generator): a normalised fractal sum of ridged noise
        // (docs/sdl.md).
        58 => ridge(
            glam::DVec3::new(x, y, z),
            [g(3), g(4), g(5), g(6), g(7)],
            generator(g(8)),
        ),
        // f_noise_generator(x,y,z, generator): f_noise3d with generator
        // 1, 2 or 3.
        78 => crate::noise::noise(
            glam::DVec3::new(x, y, z),
            crate::noise::NoiseGenerator::from_number(g(3) as u32),
        ),
        _ => 0.0,
    }
}

/// The noise generator a multifractal's parameter names: 0 and 1 are the
/// original generator (measured), 2 range-corrected, 3 Perlin.
fn generator(n: f64) -> crate::noise::NoiseGenerator {
    match n as i64 {
        2 => crate::noise::NoiseGenerator::RangeCorrected,
        3 => crate::noise::NoiseGenerator::Perlin,
        _ => crate::noise::NoiseGenerator::Original,
    }
}

/// Musgrave's ridged multifractal over POV-Ray's noise taken to [-1, 1].
/// Octave i (from 0) adds `(offset - |noise|)^2`, weighted by the previous
/// octave's signal times `gain` (clamped to [0, 1]) and by `lacunarity^(-i H)`;
/// octaves continue while `i < octaves`.
fn ridged_mf(
    p: glam::DVec3,
    h: f64,
    lacunarity: f64,
    octaves: f64,
    offset: f64,
    gain: f64,
    gen: crate::noise::NoiseGenerator,
) -> f64 {
    let snoise = |q: glam::DVec3| 2.0 * crate::noise::noise(q, gen) - 1.0;
    let mut signal = offset - snoise(p).abs();
    signal *= signal;
    let mut result = signal;
    let (mut q, mut freq) = (p, 1.0);
    let mut i = 1.0;
    // At most 64 octaves: beyond that the weights vanish.
    while i < octaves && i < 64.0 {
        q *= lacunarity;
        freq *= lacunarity;
        let weight = (signal * gain).clamp(0.0, 1.0);
        signal = offset - snoise(q).abs();
        signal *= signal * weight;
        result += signal * freq.powf(-h);
        i += 1.0;
    }
    result
}

/// Musgrave's hetero terrain over POV-Ray's noise taken to [-1, 1]
/// (`params`: H, lacunarity, octaves, offset, T). The value starts at
/// `offset + noise(p)`; each further whole octave i adds
/// `(noise(p lacunarity^i) + offset) lacunarity^(-i H) value^k`, k the
/// integer part of T (0 below 1); a fractional rest of the octave count
/// adds that fraction of the next octave times the value (measured).
fn hetero_mf(p: glam::DVec3, params: [f64; 5], gen: crate::noise::NoiseGenerator) -> f64 {
    let [h, lacunarity, octaves, offset, t] = params;
    let snoise = |q: glam::DVec3| 2.0 * crate::noise::noise(q, gen) - 1.0;
    let k = if t >= 1.0 { t.min(64.0) as i32 } else { 0 };
    let mut value = offset + snoise(p);
    let (mut q, mut freq) = (p, 1.0);
    let mut i = 1.0;
    // At most 64 octaves: beyond that the weights vanish.
    while i < octaves && i < 64.0 {
        q *= lacunarity;
        freq *= lacunarity;
        value += (snoise(q) + offset) * freq.powf(-h) * value.powi(k);
        i += 1.0;
    }
    let rest = octaves - octaves.floor();
    if rest > 0.0 && octaves < 64.0 {
        q *= lacunarity;
        freq *= lacunarity;
        value += rest * (snoise(q) + offset) * freq.powf(-h) * value;
    }
    value
}

/// f_ridge (`params`: lambda, octaves, omega, offset, ridge): octave i
/// samples noise n in [0, 1] at `p lambda^i` and takes the ridge
/// `|n - ridge| / max(ridge, 1 - ridge)`; the octaves are averaged with
/// weights `omega^i` (at least one whole octave, a fractional rest
/// weighted by its fraction), and the offset is applied the same way:
/// `(mean - offset) / max(offset, 1 - offset)` (measured).
fn ridge(p: glam::DVec3, params: [f64; 5], gen: crate::noise::NoiseGenerator) -> f64 {
    let [lambda, octaves, omega, offset, ridge] = params;
    let whole = octaves.floor().clamp(1.0, 64.0) as usize;
    let rest = if octaves < 64.0 {
        octaves - octaves.floor()
    } else {
        0.0
    };
    let ridge_scale = ridge.max(1.0 - ridge);
    let (mut q, mut weight) = (p, 1.0);
    let (mut sum, mut weights) = (0.0, 0.0);
    for i in 0..=whole {
        let w = if i < whole { weight } else { weight * rest };
        if w == 0.0 && i == whole {
            break;
        }
        let n = crate::noise::noise(q, gen);
        sum += w * (n - ridge).abs() / ridge_scale;
        weights += w;
        q *= lambda;
        weight *= omega;
    }
    (sum / weights - offset) / offset.max(1.0 - offset)
}

/// `spline { }`: control points sorted by `t` (value, vector size) and an
/// interpolation kind. The natural spline's second derivatives are solved
/// once, when the points are set ([`Spline::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    pub kind: SplineKind,
    points: Vec<SplinePoint>,
    moments: Vec<[f64; 5]>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplineKind {
    Linear,
    Quadratic,
    Cubic,
    Natural,
}

impl Spline {
    /// A spline over `points` (t, value, vector size), sorted here by t.
    pub fn new(kind: SplineKind, mut points: Vec<SplinePoint>) -> Spline {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut s = Spline {
            kind,
            points,
            moments: Vec::new(),
        };
        s.set_kind(kind);
        s
    }

    pub fn points(&self) -> &[SplinePoint] {
        &self.points
    }

    /// Changes the interpolation (`S(t, cubic_spline)`, `spline { S
    /// natural_spline }`).
    pub fn set_kind(&mut self, kind: SplineKind) {
        self.kind = kind;
        self.moments = if kind == SplineKind::Natural {
            natural_moments(&self.points)
        } else {
            Vec::new()
        };
    }

    /// The largest vector size among the points (3 when there are none).
    pub fn size(&self) -> u8 {
        self.points.iter().map(|q| q.2).max().unwrap_or(3)
    }

    /// The spline at `t` as POV-Ray 3.7 evaluates it (measured, docs/sdl.md
    /// "Splines"), all five components.
    pub fn eval(&self, t: f64) -> [f64; 5] {
        let p = &self.points;
        if p.is_empty() {
            return [0.0; 5];
        }
        match self.kind {
            SplineKind::Linear => linear_spline(p, t),
            SplineKind::Quadratic => quadratic_spline(p, t),
            SplineKind::Cubic => cubic_spline(p, t),
            SplineKind::Natural => natural_spline(p, &self.moments, t),
        }
    }
}

/// A control point: t, the value's five components, its vector size.
pub type SplinePoint = (f64, [f64; 5], u8);

/// The segment `i` with `p[i].0 <= t < p[i+1].0` among `lo..=hi-1`.
fn segment(p: &[SplinePoint], t: f64, lo: usize, hi: usize) -> usize {
    let k = p[lo..=hi].partition_point(|q| q.0 <= t);
    (lo + k.saturating_sub(1)).min(hi - 1)
}

fn lerp5(a: &[f64; 5], b: &[f64; 5], u: f64) -> [f64; 5] {
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * u)
}

/// Straight segments, clamped to the end points outside their range.
fn linear_spline(p: &[SplinePoint], t: f64) -> [f64; 5] {
    let last = p.len() - 1;
    if last == 0 || t <= p[0].0 {
        return p[0].1;
    }
    if t >= p[last].0 {
        return p[last].1;
    }
    let i = segment(p, t, 0, last);
    let h = p[i + 1].0 - p[i].0;
    let u = if h > 0.0 { (t - p[i].0) / h } else { 0.0 };
    lerp5(&p[i].1, &p[i + 1].1, u)
}

/// Each segment `i` follows the parabola through points `i-1, i, i+1`
/// (the first one through points 0, 1, 2); clamped outside.
fn quadratic_spline(p: &[SplinePoint], t: f64) -> [f64; 5] {
    let last = p.len() - 1;
    if last < 2 {
        return linear_spline(p, t);
    }
    if t <= p[0].0 {
        return p[0].1;
    }
    if t >= p[last].0 {
        return p[last].1;
    }
    let i = segment(p, t, 0, last).max(1);
    let (a, b, c) = (&p[i - 1], &p[i], &p[i + 1]);
    // Newton form with divided differences.
    std::array::from_fn(|k| {
        let d1 = divided(a.1[k], b.1[k], a.0, b.0);
        let d2 = divided(b.1[k], c.1[k], b.0, c.0);
        let d12 = divided(d1, d2, a.0, c.0);
        a.1[k] + (t - a.0) * (d1 + (t - b.0) * d12)
    })
}

fn divided(fa: f64, fb: f64, ta: f64, tb: f64) -> f64 {
    if tb != ta {
        (fb - fa) / (tb - ta)
    } else {
        0.0
    }
}

/// Cubic Hermite segments between the second and the next-to-last point
/// (the end points only shape the slopes); the slope at a point is the
/// mean of the slopes of its two neighbouring chords. Clamped to the
/// second and next-to-last point outside; with two points, their mean.
fn cubic_spline(p: &[SplinePoint], t: f64) -> [f64; 5] {
    let n = p.len();
    match n {
        1 => return p[0].1,
        2 => return lerp5(&p[0].1, &p[1].1, 0.5),
        _ => {}
    }
    if t <= p[1].0 || n == 3 {
        return p[1].1;
    }
    if t >= p[n - 2].0 {
        return p[n - 2].1;
    }
    let i = segment(p, t, 1, n - 2);
    let h = p[i + 1].0 - p[i].0;
    let u = if h > 0.0 { (t - p[i].0) / h } else { 0.0 };
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    std::array::from_fn(|k| {
        let chord = |j: usize| divided(p[j].1[k], p[j + 1].1[k], p[j].0, p[j + 1].0);
        let m0 = 0.5 * (chord(i - 1) + chord(i));
        let m1 = 0.5 * (chord(i) + chord(i + 1));
        h00 * p[i].1[k] + h10 * h * m0 + h01 * p[i + 1].1[k] + h11 * h * m1
    })
}

/// The second derivatives of the natural cubic spline through all points
/// (zero at both ends), by the tridiagonal (Thomas) solve; empty below
/// three points.
fn natural_moments(p: &[SplinePoint]) -> Vec<[f64; 5]> {
    let n = p.len();
    if n < 3 {
        return Vec::new();
    }
    let h = |j: usize| p[j + 1].0 - p[j].0;
    let mut m = vec![[0.0; 5]; n];
    let mut diag = vec![0.0; n];
    let mut rhs = vec![[0.0; 5]; n];
    for j in 1..n - 1 {
        let mut d = 2.0 * (h(j - 1) + h(j));
        let w = if j > 1 { h(j - 1) / diag[j - 1] } else { 0.0 };
        d -= w * h(j - 1);
        diag[j] = d;
        for k in 0..5 {
            let r = 6.0
                * (divided(p[j].1[k], p[j + 1].1[k], p[j].0, p[j + 1].0)
                    - divided(p[j - 1].1[k], p[j].1[k], p[j - 1].0, p[j].0));
            rhs[j][k] = r - w * rhs[j - 1][k];
        }
    }
    for j in (1..n - 1).rev() {
        for k in 0..5 {
            let next = if j + 1 < n - 1 {
                h(j) * m[j + 1][k]
            } else {
                0.0
            };
            m[j][k] = if diag[j] != 0.0 {
                (rhs[j][k] - next) / diag[j]
            } else {
                0.0
            };
        }
    }
    m
}

/// The natural cubic spline with second derivatives `m`
/// ([`natural_moments`]); clamped outside.
fn natural_spline(p: &[SplinePoint], m: &[[f64; 5]], t: f64) -> [f64; 5] {
    let n = p.len();
    if n < 3 || m.len() != n {
        return linear_spline(p, t);
    }
    if t <= p[0].0 {
        return p[0].1;
    }
    if t >= p[n - 1].0 {
        return p[n - 1].1;
    }
    let i = segment(p, t, 0, n - 1);
    let hh = p[i + 1].0 - p[i].0;
    if hh <= 0.0 {
        return p[i].1;
    }
    let a = p[i + 1].0 - t;
    let b = t - p[i].0;
    std::array::from_fn(|k| {
        m[i][k] * a * a * a / (6.0 * hh)
            + m[i + 1][k] * b * b * b / (6.0 * hh)
            + (p[i].1[k] / hh - m[i][k] * hh / 6.0) * a
            + (p[i + 1].1[k] / hh - m[i + 1][k] * hh / 6.0) * b
    })
}

/// A polynomial given as (coefficient, x, y, z exponents) terms.
fn poly(x: f64, y: f64, z: f64, terms: &[(f64, i32, i32, i32)]) -> f64 {
    terms
        .iter()
        .map(|&(k, a, b, c)| k * x.powi(a) * y.powi(b) * z.powi(c))
        .sum()
}

// The algebraic surfaces of functions.inc, as polynomials fitted exactly
// (residual below 1e-10) to POV-Ray's values at 400 points with field
// strength 0.001 (tools/functions-inc/fit.py).
/// f_crossed_trough: measured coefficients (x, y, z exponents).
const CROSSED_TROUGH: &[(f64, i32, i32, i32)] = &[(-1.0, 0, 1, 0), (1.0, 2, 0, 2)];
/// f_cubic_saddle: measured coefficients (x, y, z exponents).
const CUBIC_SADDLE: &[(f64, i32, i32, i32)] = &[(1.0, 0, 0, 1), (1.0, 0, 3, 0), (-1.0, 3, 0, 0)];
/// f_cushion: measured coefficients (x, y, z exponents).
const CUSHION: &[(f64, i32, i32, i32)] = &[
    (-2.0, 0, 0, 2),
    (1.0, 0, 2, 0),
    (1.0, 2, 0, 0),
    (2.0, 0, 0, 3),
    (2.0, 0, 2, 1),
    (-1.0, 0, 0, 4),
    (-1.0, 0, 2, 2),
    (-1.0, 0, 4, 0),
    (1.0, 2, 0, 2),
    (-2.0, 2, 2, 0),
    (-1.0, 4, 0, 0),
];
/// f_devils_curve: measured coefficients (x, y, z exponents).
const DEVILS_CURVE: &[(f64, i32, i32, i32)] = &[
    (-0.25, 0, 2, 0),
    (0.36, 2, 0, 0),
    (-1.0, 0, 0, 4),
    (1.0, 0, 4, 0),
    (-2.0, 2, 0, 2),
    (-1.0, 4, 0, 0),
];
/// f_glob: measured coefficients (x, y, z exponents).
const GLOB: &[(f64, i32, i32, i32)] = &[
    (-1.0, 0, 0, 2),
    (-1.0, 0, 2, 0),
    (0.5, 4, 0, 0),
    (0.5, 5, 0, 0),
];
/// f_hunt_surface: measured coefficients (x, y, z exponents).
const HUNT_SURFACE: &[(f64, i32, i32, i32)] = &[
    (4900.0, 0, 0, 0),
    (-4620.0, 0, 0, 2),
    (-1380.0, 0, 2, 0),
    (-84.0, 2, 0, 0),
    (-276.0, 0, 0, 4),
    (528.0, 0, 2, 2),
    (129.0, 0, 4, 0),
    (960.0, 2, 0, 2),
    (150.0, 2, 2, 0),
    (-87.0, 4, 0, 0),
    (-4.0, 0, 0, 6),
    (-12.0, 0, 2, 4),
    (-12.0, 0, 4, 2),
    (-4.0, 0, 6, 0),
    (-12.0, 2, 0, 4),
    (-24.0, 2, 2, 2),
    (-12.0, 2, 4, 0),
    (-12.0, 4, 0, 2),
    (-12.0, 4, 2, 0),
    (-4.0, 6, 0, 0),
];
/// f_klein_bottle: measured coefficients (x, y, z exponents).
const KLEIN_BOTTLE: &[(f64, i32, i32, i32)] = &[
    (1.0, 0, 0, 0),
    (2.0, 0, 1, 0),
    (-11.0, 0, 0, 2),
    (-7.0, 0, 2, 0),
    (16.0, 1, 0, 1),
    (-3.0, 2, 0, 0),
    (12.0, 0, 1, 2),
    (-12.0, 0, 3, 0),
    (32.0, 1, 1, 1),
    (-4.0, 2, 1, 0),
    (11.0, 0, 0, 4),
    (18.0, 0, 2, 2),
    (7.0, 0, 4, 0),
    (-16.0, 1, 0, 3),
    (-16.0, 1, 2, 1),
    (14.0, 2, 0, 2),
    (10.0, 2, 2, 0),
    (-16.0, 3, 0, 1),
    (3.0, 4, 0, 0),
    (2.0, 0, 1, 4),
    (4.0, 0, 3, 2),
    (2.0, 0, 5, 0),
    (4.0, 2, 1, 2),
    (4.0, 2, 3, 0),
    (2.0, 4, 1, 0),
    (-1.0, 0, 0, 6),
    (-3.0, 0, 2, 4),
    (-3.0, 0, 4, 2),
    (-1.0, 0, 6, 0),
    (-3.0, 2, 0, 4),
    (-6.0, 2, 2, 2),
    (-3.0, 2, 4, 0),
    (-3.0, 4, 0, 2),
    (-3.0, 4, 2, 0),
    (-1.0, 6, 0, 0),
];
/// f_kummer_surface_v1: measured coefficients (x, y, z exponents).
const KUMMER_SURFACE_V1: &[(f64, i32, i32, i32)] = &[
    (-1.0, 0, 0, 0),
    (1.0, 0, 0, 2),
    (1.0, 0, 2, 0),
    (1.0, 2, 0, 0),
    (-1.0, 0, 0, 4),
    (1.0, 0, 2, 2),
    (-1.0, 0, 4, 0),
    (1.0, 2, 0, 2),
    (1.0, 2, 2, 0),
    (-1.0, 4, 0, 0),
];
/// f_lemniscate_of_gerono: measured coefficients (x, y, z exponents).
const LEMNISCATE_OF_GERONO: &[(f64, i32, i32, i32)] = &[
    (-1.0, 0, 0, 2),
    (-1.0, 0, 2, 0),
    (1.0, 2, 0, 0),
    (-1.0, 4, 0, 0),
];
/// f_mitre: measured coefficients (x, y, z exponents).
const MITRE: &[(f64, i32, i32, i32)] = &[
    (1.0, 0, 2, 0),
    (-1.0, 0, 2, 2),
    (-1.0, 0, 4, 0),
    (-4.0, 2, 0, 2),
    (-4.0, 2, 2, 0),
    (-4.0, 4, 0, 0),
];
/// f_nodal_cubic: measured coefficients (x, y, z exponents).
const NODAL_CUBIC: &[(f64, i32, i32, i32)] = &[(6.0, 0, 1, 1), (-1.0, 0, 0, 3), (-1.0, 0, 3, 0)];
/// f_odd: measured equal to f_cushion (POV-Ray gives both the same
/// values: internal 43 and internal 13).
const ODD: &[(f64, i32, i32, i32)] = CUSHION;
/// f_pillow: measured coefficients (x, y, z exponents).
const PILLOW: &[(f64, i32, i32, i32)] = &[
    (-1.0, 0, 0, 2),
    (-1.0, 0, 2, 0),
    (-1.0, 2, 0, 0),
    (1.0, 0, 0, 4),
    (1.0, 0, 4, 0),
    (1.0, 4, 0, 0),
];
/// f_piriform: measured coefficients (x, y, z exponents).
const PIRIFORM: &[(f64, i32, i32, i32)] = &[
    (1.0, 0, 0, 2),
    (1.0, 0, 2, 0),
    (-1.0, 3, 0, 0),
    (1.0, 4, 0, 0),
];
/// f_quartic_paraboloid: measured coefficients (x, y, z exponents).
const QUARTIC_PARABOLOID: &[(f64, i32, i32, i32)] =
    &[(1.0, 0, 1, 0), (-1.0, 0, 0, 4), (-1.0, 4, 0, 0)];
/// f_quartic_saddle: measured coefficients (x, y, z exponents).
const QUARTIC_SADDLE: &[(f64, i32, i32, i32)] = &[(1.0, 0, 1, 0), (1.0, 0, 0, 4), (-1.0, 4, 0, 0)];
/// f_steiners_roman: measured coefficients (x, y, z exponents).
const STEINERS_ROMAN: &[(f64, i32, i32, i32)] = &[
    (-1.0, 1, 1, 1),
    (-1.0, 0, 2, 2),
    (-1.0, 2, 0, 2),
    (-1.0, 2, 2, 0),
];
/// f_torus_gumdrop: measured coefficients (x, y, z exponents).
const TORUS_GUMDROP: &[(f64, i32, i32, i32)] = &[
    (-17.0, 0, 0, 0),
    (20.0, 0, 0, 2),
    (20.0, 0, 2, 0),
    (20.0, 2, 0, 0),
    (-4.0, 0, 0, 4),
    (-8.0, 0, 2, 2),
    (-4.0, 0, 4, 0),
    (-17.0, 2, 0, 2),
    (-17.0, 2, 2, 0),
    (-4.0, 4, 0, 0),
];
/// f_umbrella: measured coefficients (x, y, z exponents).
const UMBRELLA: &[(f64, i32, i32, i32)] = &[(-1.0, 2, 0, 0), (1.0, 0, 1, 2)];

/// The plane coordinates (u, v) of a 2-D curve function: the curve is
/// extruded along z, or, with the SOR switch on (> 0), swept about the y
/// axis after being shifted by `offset` along x and rotated by `angle`
/// degrees about z (measured).
fn sor_uv(x: f64, y: f64, z: f64, switch: f64, offset: f64, angle: f64) -> (f64, f64) {
    if switch <= 0.0 {
        return (x, y);
    }
    let u = (x * x + z * z).sqrt() - offset;
    let (s, c) = angle.to_radians().sin_cos();
    (c * u - s * y, s * u + c * y)
}

/// The size of (a, b) in a helix or spiral cross section of type `t`:
/// the norm (|a|^n + |b|^n)^(1/n) with n = 2 / t, so 0 is a square, 1 a
/// circle, 2 a diamond and 3 a concave diamond (measured).
fn cross_section(a: f64, b: f64, t: f64) -> f64 {
    if t <= 0.0 {
        return a.abs().max(b.abs());
    }
    if t == 1.0 {
        return a.hypot(b);
    }
    let n = 2.0 / t;
    (a.abs().powf(n) + b.abs().powf(n)).powf(1.0 / n)
}

const SQRT_2: f64 = std::f64::consts::SQRT_2;

/// f_boy_surface at scale 1: measured coefficients (x, y, z exponents).
const BOY_SURFACE: &[(f64, i32, i32, i32)] = &[
    (64.0, 0, 0, 3),
    (-288.0, 0, 0, 4),
    (-144.0, 0, 2, 2),
    (-144.0, 2, 0, 2),
    (432.0, 0, 0, 5),
    (432.0 * SQRT_2, 0, 3, 2),
    (324.0, 0, 4, 1),
    (-1296.0 * SQRT_2, 2, 1, 2),
    (648.0, 2, 2, 1),
    (324.0, 4, 0, 1),
    (-216.0, 0, 0, 6),
    (324.0, 0, 2, 4),
    (-432.0 * SQRT_2, 0, 3, 3),
    (-810.0, 0, 4, 2),
    (-729.0, 0, 6, 0),
    (648.0 * SQRT_2, 1, 2, 3),
    (-2916.0 * SQRT_2, 1, 4, 1),
    (324.0, 2, 0, 4),
    (1296.0 * SQRT_2, 2, 1, 3),
    (-1620.0, 2, 2, 2),
    (-2187.0, 2, 4, 0),
    (-216.0 * SQRT_2, 3, 0, 3),
    (-1944.0 * SQRT_2, 3, 2, 1),
    (-810.0, 4, 0, 2),
    (-2187.0, 4, 2, 0),
    (972.0 * SQRT_2, 5, 0, 1),
    (-729.0, 6, 0, 0),
];

fn hex_x(x: f64, y: f64) -> f64 {
    let s3 = 3f64.sqrt();
    // Lattice coordinates along <sqrt 3, 0> and <sqrt 3 / 2, 1.5>.
    let j = (y / 1.5).round();
    let i = ((x - j * s3 / 2.0) / s3).round();
    let mut best = f64::INFINITY;
    for dj in -1..=1 {
        for di in -1..=1 {
            let (jj, ii) = (j + dj as f64, i + di as f64);
            let cx = ii * s3 + jj * s3 / 2.0;
            let cy = jj * 1.5;
            let (dx, dy) = (x - cx, y - cy);
            let d = dx
                .abs()
                .max((0.5 * dx + s3 / 2.0 * dy).abs())
                .max((0.5 * dx - s3 / 2.0 * dy).abs());
            best = best.min(d);
        }
    }
    best
}

/// Whether `internal` models function number `id`.
pub fn internal_supported(id: u16) -> bool {
    matches!(
        id,
        0 | 1
            | 2
            | 3
            | 4
            | 5
            | 6
            | 7
            | 8
            | 9
            | 10
            | 11
            | 12
            | 13
            | 14
            | 15
            | 16
            | 17
            | 18
            | 19
            | 20
            | 21
            | 22
            | 23
            | 24
            | 25
            | 26
            | 27
            | 28
            | 29
            | 30
            | 31
            | 32
            | 33
            | 34
            | 35
            | 36
            | 37
            | 38
            | 39
            | 40
            | 41
            | 42
            | 43
            | 44
            | 45
            | 46
            | 47
            | 48
            | 49
            | 50
            | 51
            | 52
            | 53
            | 54
            | 55
            | 56
            | 57
            | 58
            | 59
            | 60
            | 61
            | 62
            | 63
            | 64
            | 65
            | 66
            | 67
            | 68
            | 69
            | 70
            | 71
            | 72
            | 73
            | 74
            | 75
            | 76
            | 78
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f_noise3d_matches_povray() {
        // Measured with POV-Ray 3.7: #debug str(f_noise3d(x, y, z), 0, 10).
        for (p, v) in [
            ([0.3, 0.7, 1.1], 0.6895852173),
            ([-2.1, 5.3, 0.2], 0.4330293267),
            ([10.5, -3.3, 7.7], 0.5906852729),
        ] {
            assert!((internal(76, &p) - v).abs() < 1e-9, "{p:?}");
        }
    }

    #[test]
    fn evaluates_postfix() {
        // x*x + y*y - 1
        let f = Function::new(
            vec!["x".into(), "y".into(), "z".into()],
            vec![
                Op::Arg(0),
                Op::Arg(0),
                Op::Mul,
                Op::Arg(1),
                Op::Arg(1),
                Op::Mul,
                Op::Add,
                Op::Const(1.0),
                Op::Sub,
            ],
            3,
        );
        assert_eq!(f.eval(&[2.0, 1.0, 0.0]), 4.0);
    }

    /// `optimized` fuses and folds without changing a bit of the value.
    #[test]
    fn optimized_functions_give_the_same_bits() {
        let xyz = || vec!["x".into(), "y".into(), "z".into()];
        // f_sphere(x, y, z, r) as functions.inc declares it.
        let sphere = Arc::new(Function::new(
            vec!["x".into(), "y".into(), "z".into(), "r".into()],
            vec![Op::Internal(57, ARGS_OF_CALLER)],
            1,
        ));
        // 0.2*sin(6*x) - (1/3) + x/y - -(2) + f_r(x, y*1.5, z) * z
        let f = Function::new(
            xyz(),
            vec![
                Op::Const(0.2),
                Op::Const(6.0),
                Op::Arg(0),
                Op::Mul,
                Op::Call1(Fn1::Sin),
                Op::Mul,
                Op::Const(1.0),
                Op::Const(3.0),
                Op::Div,
                Op::Sub,
                Op::Arg(0),
                Op::Arg(1),
                Op::Div,
                Op::Add,
                Op::Const(2.0),
                Op::Neg,
                Op::Sub,
                Op::Arg(0),
                Op::Arg(1),
                Op::Const(1.5),
                Op::Mul,
                Op::Arg(2),
                Op::Call(sphere, 3),
                Op::Arg(2),
                Op::Mul,
                Op::Add,
            ],
            5,
        );
        let g = f.optimized();
        assert!(g.code.len() < 20, "{:?}", g.code);
        // pow(pow(x, 1) + pow(y, 2), 1) + pow(2, 3)
        let pow = Function::new(
            xyz(),
            vec![
                Op::Arg(0),
                Op::Const(1.0),
                Op::Call2(Fn2::Pow),
                Op::Arg(1),
                Op::Const(2.0),
                Op::Call2(Fn2::Pow),
                Op::Add,
                Op::Const(1.0),
                Op::Call2(Fn2::Pow),
                Op::Const(2.0),
                Op::Const(3.0),
                Op::Call2(Fn2::Pow),
                Op::Add,
            ],
            3,
        );
        let q = pow.optimized();
        assert!(
            q.code.iter().all(|op| !matches!(op, Op::Call2(Fn2::Pow))),
            "{:?}",
            q.code
        );
        for p in [[0.3, 0.7, 1.1], [-2.1, 5.3, 0.2], [-0.0, -1e300, 0.0]] {
            assert_eq!(pow.eval(&p).to_bits(), q.eval(&p).to_bits(), "{p:?}");
        }
        assert!(g.code.iter().all(|op| !matches!(op, Op::Call(..))));
        assert!(g.code.contains(&Op::ArgMulConst(1, 1.5)), "{:?}", g.code);
        // x*x*z + y*y - 0.5*z
        let sq = Function::new(
            xyz(),
            vec![
                Op::Arg(0),
                Op::Arg(0),
                Op::Mul,
                Op::Arg(2),
                Op::Mul,
                Op::Arg(1),
                Op::Arg(1),
                Op::Mul,
                Op::Add,
                Op::Const(0.5),
                Op::Arg(2),
                Op::Mul,
                Op::Sub,
            ],
            3,
        );
        let s = sq.optimized();
        assert_eq!(
            s.code
                .iter()
                .filter(|op| matches!(op, Op::ArgMulArg(..)))
                .count(),
            2,
            "{:?}",
            s.code
        );
        for p in [[0.3, 0.7, 1.1], [-2.1, 5.3, 0.2], [1e300, -0.0, f64::NAN]] {
            assert_eq!(sq.eval(&p).to_bits(), s.eval(&p).to_bits(), "{p:?}");
        }
        for p in [
            [0.3, 0.7, 1.1],
            [-2.1, 5.3, 0.2],
            [10.5, -3.3, 7.7],
            [0.0, 0.0, 0.0],
        ] {
            assert_eq!(f.eval(&p).to_bits(), g.eval(&p).to_bits(), "{p:?}");
        }
    }
}
