//! The lexer: text to tokens, no evaluation.
//!
//! Tokens of POV-Ray 3.7: numbers (`1`, `.5`, `2.`, `1e-3`), strings with
//! the escapes `\\ \" \' \n \t \r \a \b \f \v \0`, identifiers and
//! keywords (interned symbols), directives (`#declare`, `# if`: the `#` and
//! the word become one token), punctuation and operators. Comments are `//`
//! to end of line and `/* */`, which nest (POV-Ray allows nesting).
//!
//! The lexer is a cursor over the text: [`next_token`] reads the one token
//! at a byte offset and moves the offset past it. The parser keeps the text
//! and an offset per open file, never a token vector for a whole file (the
//! tokens of a 47 MB mesh file would take about 900 MB). [`skip_token`]
//! reads the same token without interning anything, and
//! [`skip_to_directive`] passes over text to its next directive without
//! making tokens (false branches, macro bodies at their definition);
//! [`lex`] collects a whole text (tests and fuzzing).

use std::rc::Rc;

use crate::diag::Diagnostic;
use crate::keywords::KEYWORDS;
use crate::source::{FileId, Span};

/// An interned identifier, keyword or string.
pub type Sym = u32;

/// The symbol that [`skip_token`] gives names it did not intern.
pub const NOT_INTERNED: Sym = Sym::MAX;

/// Interns identifiers and string literals. Keywords come first.
///
/// The table is open addressing over `(hash, symbol)` slots: the lexer
/// hashes a name's bytes once (word by word) and compares bytes only on a
/// matching hash, with no `String` made for a name already known. The
/// keywords' slots are built at compile time ([`KEYWORD_SLOTS`]) and stay
/// there, read-only: a name is looked for among them first, then in the
/// interner's own table, which holds the other names only. (A new
/// interner was a 32 KB copy of the keyword table, eight fresh pages and
/// 33,000 instructions of every parse, an empty scene's among them.)
/// The other names are kept one after another in one string, not an
/// allocation each (the standard includes of a template scene intern
/// about 1350 names; their mallocs were 1.3 % of its parse).
#[derive(Debug)]
pub struct Interner {
    /// Slots of the names that are not keywords, a power of two of them,
    /// at most half full.
    slots: Vec<Slot>,
    /// The names that are not keywords, one after another.
    text: String,
    /// By name: where it ends in `text` (it starts where the one before
    /// ends). Symbol `KEYWORDS.len() + i` is name `i`.
    ends: Vec<u32>,
    /// String literals handed out as `Rc<str>` (`rc`), by name, made
    /// once each.
    shared: Vec<Option<Rc<str>>>,
}

#[derive(Clone, Copy, Debug)]
struct Slot {
    /// The low half of the name's hash (the high bits pick the slot).
    tag: u32,
    /// `EMPTY` for a free slot.
    sym: Sym,
}

const EMPTY: Sym = Sym::MAX;

/// Keywords as symbols: `0..KEYWORD_COUNT`.
const KEYWORD_COUNT: usize = KEYWORDS.len();

/// Slots of the keyword table: a tenth of them full, so that a name that
/// is no keyword usually meets a free slot at once.
const KEYWORD_TABLE_SLOTS: usize = 4096;

/// Slots of a new interner's table of other names: 64 names before it
/// grows by doubling (colors.inc declares about 130, a template scene's
/// dozen standard includes about 1300), in 1 KB. Every slot is written
/// when the table is made: a table of 1024 was two fresh pages of the
/// heap, two page faults in the parse of a small scene with no include.
const INITIAL_SLOTS: usize = 128;

/// Bytes of names a new interner has room for before its text grows by
/// doubling (a template scene's names are about 16 KB).
const INITIAL_NAME_BYTES: usize = 1 << 10;

/// `a == b`, names of up to 16 bytes compared inline by overlapping words
/// (no call to the C library's `bcmp`).
#[inline(always)]
fn same_bytes(a: &[u8], b: &[u8]) -> bool {
    let n = a.len();
    if n != b.len() {
        return false;
    }
    let w8 = |s: &[u8], at: usize| u64::from_le_bytes(s[at..at + 8].try_into().unwrap());
    let w4 = |s: &[u8], at: usize| u32::from_le_bytes(s[at..at + 4].try_into().unwrap());
    match n {
        0 => true,
        1..=3 => a[0] == b[0] && a[n / 2] == b[n / 2] && a[n - 1] == b[n - 1],
        4..=7 => w4(a, 0) == w4(b, 0) && w4(a, n - 4) == w4(b, n - 4),
        8..=16 => w8(a, 0) == w8(b, 0) && w8(a, n - 8) == w8(b, n - 8),
        _ => a == b,
    }
}

fn hash_name(s: &[u8]) -> u64 {
    use std::hash::Hasher;
    let mut h = crate::fxhash::FxHasher::default();
    h.write(s);
    fold_hash(h.finish())
}

/// Fx hashing ends in a multiplication, whose high bits are the best
/// mixed: they pick the slot, and are folded into the low half, the slot's
/// tag (on its own the low half ignores the high bytes of the last word:
/// `T_Stone1` and `T_Stone2` would share it).
#[inline(always)]
const fn fold_hash(h: u64) -> u64 {
    h ^ (h >> 32)
}

/// [`hash_name`] at compile time: the same words (eight bytes little-endian,
/// the last one padded with zeros) through the same steps as
/// `fxhash::FxHasher` (checked by a test).
const fn hash_name_const(s: &[u8]) -> u64 {
    const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;
    let mut h = 0u64;
    let mut i = 0;
    while i < s.len() {
        let mut w = 0u64;
        let mut k = 0;
        while k < 8 && i + k < s.len() {
            w |= (s[i + k] as u64) << (8 * k);
            k += 1;
        }
        h = (h.rotate_left(5) ^ w).wrapping_mul(SEED);
        i += 8;
    }
    fold_hash(h)
}

/// The slot a name hashed to `h` probes first in a table of `n` slots.
#[inline(always)]
const fn home_slot(h: u64, n: usize) -> usize {
    (h >> 32) as usize & (n - 1)
}

/// The keywords' slots, as inserting them in order into an empty table
/// of [`KEYWORD_TABLE_SLOTS`] leaves them.
static KEYWORD_SLOTS: [Slot; KEYWORD_TABLE_SLOTS] = {
    let mut t = [Slot { tag: 0, sym: EMPTY }; KEYWORD_TABLE_SLOTS];
    let mut k = 0;
    while k < KEYWORD_COUNT {
        let h = hash_name_const(KEYWORDS[k].as_bytes());
        let mut i = home_slot(h, KEYWORD_TABLE_SLOTS);
        while t[i].sym != EMPTY {
            i = (i + 1) & (KEYWORD_TABLE_SLOTS - 1);
        }
        t[i] = Slot {
            tag: h as u32,
            sym: k as Sym,
        };
        k += 1;
    }
    t
};

impl Default for Interner {
    fn default() -> Self {
        Interner {
            slots: vec![Slot { tag: 0, sym: EMPTY }; INITIAL_SLOTS],
            text: String::with_capacity(INITIAL_NAME_BYTES),
            ends: Vec::with_capacity(INITIAL_SLOTS / 2),
            shared: Vec::new(),
        }
    }
}

impl Interner {
    pub fn intern(&mut self, s: &str) -> Sym {
        self.intern_bytes(s.as_bytes())
    }

    /// Interns a name given as bytes of the scene's text: a slice between
    /// ASCII bytes of valid UTF-8 (or a string literal's escapes applied),
    /// so valid UTF-8 itself.
    #[inline]
    fn intern_bytes(&mut self, s: &[u8]) -> Sym {
        let h = hash_name(s);
        match self.find(s, h) {
            Ok(sym) => sym,
            Err(_) => self.insert_new(s, h),
        }
    }

    /// [`Interner::intern_bytes`] for [`next_token`], which is inlined
    /// into the parser: a call there, not the interning itself.
    #[inline(never)]
    fn intern_name(&mut self, s: &[u8]) -> Sym {
        self.intern_bytes(s)
    }

    /// The bytes of symbol `sym` (which exists).
    #[inline(always)]
    fn name_bytes(&self, sym: Sym) -> &[u8] {
        match KEYWORDS.get(sym as usize) {
            Some(k) => k.as_bytes(),
            None => self.nth_name(sym as usize - KEYWORD_COUNT).as_bytes(),
        }
    }

    /// Name `i` (not a keyword), or "" when there is none.
    #[inline(always)]
    fn nth_name(&self, i: usize) -> &str {
        let Some(&end) = self.ends.get(i) else {
            return "";
        };
        let start = match i {
            0 => 0,
            _ => self.ends[i - 1],
        };
        // Names end on whole characters: each was pushed whole.
        self.text.get(start as usize..end as usize).unwrap_or("")
    }

    /// The symbol of `s`, or the free slot of the names' table where it
    /// would go.
    #[inline(always)]
    fn find(&self, s: &[u8], h: u64) -> Result<Sym, usize> {
        let tag = h as u32;
        let mut i = home_slot(h, KEYWORD_TABLE_SLOTS);
        loop {
            let slot = KEYWORD_SLOTS[i];
            if slot.sym == EMPTY {
                break;
            }
            if slot.tag == tag && same_bytes(KEYWORDS[slot.sym as usize].as_bytes(), s) {
                return Ok(slot.sym);
            }
            i = (i + 1) & (KEYWORD_TABLE_SLOTS - 1);
        }
        let mask = self.slots.len() - 1;
        let mut i = home_slot(h, self.slots.len());
        loop {
            let slot = self.slots[i];
            if slot.sym == EMPTY {
                return Err(i);
            }
            if slot.tag == tag
                && same_bytes(
                    self.nth_name(slot.sym as usize - KEYWORD_COUNT).as_bytes(),
                    s,
                )
            {
                return Ok(slot.sym);
            }
            i = (i + 1) & mask;
        }
    }

    #[inline(never)]
    fn insert_new(&mut self, s: &[u8], h: u64) -> Sym {
        // Names are ASCII but for strings that are not: no validation of
        // those (the general check cost a hundred instructions a name).
        let sym = (KEYWORD_COUNT + self.ends.len()) as Sym;
        if (self.ends.len() + 1) * 2 > self.slots.len() {
            self.grow();
        }
        let Err(at) = self.find(s, h) else {
            unreachable!("insert_new is given new names only")
        };
        self.slots[at] = Slot { tag: h as u32, sym };
        if s.is_ascii() {
            // SAFETY: ASCII bytes are UTF-8.
            self.text
                .push_str(unsafe { std::str::from_utf8_unchecked(s) });
        } else {
            self.text.push_str(&String::from_utf8_lossy(s));
        }
        let end = u32::try_from(self.text.len()).expect("names fit in 4 GB");
        self.ends.push(end);
        sym
    }

    fn grow(&mut self) {
        let old = std::mem::take(&mut self.slots);
        let n = old.len() * 2;
        self.slots = vec![Slot { tag: 0, sym: EMPTY }; n];
        for slot in old.into_iter().filter(|s| s.sym != EMPTY) {
            let h = hash_name(self.name_bytes(slot.sym));
            let mut i = home_slot(h, n);
            while self.slots[i].sym != EMPTY {
                i = (i + 1) & (n - 1);
            }
            self.slots[i] = slot;
        }
    }

    pub fn get(&self, s: &str) -> Option<Sym> {
        self.get_bytes(s.as_bytes())
    }

    #[inline]
    fn get_bytes(&self, s: &[u8]) -> Option<Sym> {
        self.find(s, hash_name(s)).ok()
    }

    pub fn str(&self, id: Sym) -> &str {
        match KEYWORDS.get(id as usize) {
            Some(k) => k,
            None => self.nth_name((id as usize).wrapping_sub(KEYWORD_COUNT)),
        }
    }

    /// The text of `id` as a shared string (made on the first call for
    /// each name, shared after).
    pub fn rc(&mut self, id: Sym) -> Rc<str> {
        if let Some(k) = KEYWORDS.get(id as usize) {
            return (*k).into();
        }
        let i = (id as usize).wrapping_sub(KEYWORD_COUNT);
        if i >= self.ends.len() {
            return "".into();
        }
        if i >= self.shared.len() {
            self.shared.resize(i + 1, None);
        }
        if let Some(r) = &self.shared[i] {
            return r.clone();
        }
        let r: Rc<str> = self.nth_name(i).into();
        self.shared[i] = Some(r.clone());
        r
    }

    /// The keyword spelled by `id`, if it is one.
    pub fn keyword(id: Sym) -> Option<&'static str> {
        KEYWORDS.get(id as usize).copied()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Punct {
    LBrace,
    RBrace,
    LParen,
    RParen,
    LBrack,
    RBrack,
    Lt,
    Gt,
    Le,
    Ge,
    Eq,
    Ne,
    Comma,
    Semi,
    Plus,
    Minus,
    Star,
    Slash,
    Dot,
    Question,
    Colon,
    Not,
    And,
    Or,
}

impl Punct {
    pub fn as_str(self) -> &'static str {
        use Punct::*;
        match self {
            LBrace => "{",
            RBrace => "}",
            LParen => "(",
            RParen => ")",
            LBrack => "[",
            RBrack => "]",
            Lt => "<",
            Gt => ">",
            Le => "<=",
            Ge => ">=",
            Eq => "=",
            Ne => "!=",
            Comma => ",",
            Semi => ";",
            Plus => "+",
            Minus => "-",
            Star => "*",
            Slash => "/",
            Dot => ".",
            Question => "?",
            Colon => ":",
            Not => "!",
            And => "&",
            Or => "|",
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub enum Tok {
    Num(f64),
    /// An identifier or keyword.
    Ident(Sym),
    /// A string literal, escapes already processed.
    Str(Sym),
    /// `#word`.
    Directive(Sym),
    P(Punct),
    Eof,
}

/// The derived comparison: written out to be inlined, so that a test like
/// `tok == Tok::P(Punct::Comma)` (the parser makes them for most tokens)
/// is a compare of tag and byte, not a call.
impl PartialEq for Tok {
    #[inline(always)]
    fn eq(&self, other: &Tok) -> bool {
        match (self, other) {
            (Tok::Num(a), Tok::Num(b)) => a == b,
            (Tok::Ident(a), Tok::Ident(b))
            | (Tok::Str(a), Tok::Str(b))
            | (Tok::Directive(a), Tok::Directive(b)) => a == b,
            (Tok::P(a), Tok::P(b)) => a == b,
            (Tok::Eof, Tok::Eof) => true,
            _ => false,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

/// What the lexer does with names and strings: intern them (tokens the
/// parser reads) or only look names up (tokens a skipped branch passes).
trait Names {
    /// Whether string literals are built (their escapes processed).
    const STRINGS: bool;
    /// A directive's name or a string literal's contents.
    fn name(&mut self, s: &[u8]) -> Sym;
    /// An identifier or keyword.
    fn ident(&mut self, s: &[u8]) -> Sym;
}

impl Names for Interner {
    const STRINGS: bool = true;
    #[inline]
    fn name(&mut self, s: &[u8]) -> Sym {
        self.intern_bytes(s)
    }
    #[inline]
    fn ident(&mut self, s: &[u8]) -> Sym {
        self.intern_bytes(s)
    }
}

/// Looks names up without interning: a skipped branch only needs to know
/// which directives it passes.
struct LookUp<'a>(&'a Interner);

impl Names for LookUp<'_> {
    const STRINGS: bool = false;
    #[inline]
    fn name(&mut self, s: &[u8]) -> Sym {
        self.0.get_bytes(s).unwrap_or(NOT_INTERNED)
    }
    /// A skipped branch only looks at directives.
    #[inline]
    fn ident(&mut self, _: &[u8]) -> Sym {
        NOT_INTERNED
    }
}

/// Reads the token at or after byte `*pos` of `text` (after whitespace and
/// comments) and moves `*pos` past it. At the end of the text it returns
/// `Eof` and leaves `*pos` at the end.
///
/// Most tokens are a name, a number, a punctuation mark or a directive
/// after blanks: those are read here, inlined where the parser pulls
/// tokens, and the rest (comments, strings, `/`, a `.` that may begin a
/// number, a `#` not followed by a name, errors, the end) by [`scan`],
/// whose prologue and epilogue were a third of its cost per token.
#[inline(always)]
pub fn next_token(
    file: FileId,
    text: &str,
    pos: &mut usize,
    interner: &mut Interner,
) -> Result<Token, Box<Diagnostic>> {
    let mut t = Token {
        tok: Tok::Eof,
        span: Span::default(),
    };
    next_token_into(file, text, pos, interner, &mut t)?;
    Ok(t)
}

/// [`next_token`] stored into `out` (left as it was on an error): the
/// parser's lookahead slot is written in place, where a token returned
/// by value was built on the stack and copied into it field by field.
#[inline(always)]
pub fn next_token_into(
    file: FileId,
    text: &str,
    pos: &mut usize,
    interner: &mut Interner,
    out: &mut Token,
) -> Result<(), Box<Diagnostic>> {
    let b = text.as_bytes();
    let mut i = *pos;
    while let Some(&c) = b.get(i) {
        if class(c) & BLANK == 0 {
            break;
        }
        i += 1;
    }
    if let Some(&c) = b.get(i) {
        let span = |e: usize| Span::new(file, i as u32, e as u32);
        let cl = class(c);
        if cl & IDENT_START != 0 {
            let e = eat_ident(b, i + 1);
            *pos = e;
            *out = Token {
                tok: Tok::Ident(interner.intern_name(&b[i..e])),
                span: span(e),
            };
            return Ok(());
        }
        if cl & DIGIT != 0 {
            let (v, e) = lex_number(b, i);
            *pos = e;
            *out = Token {
                tok: Tok::Num(v),
                span: span(e),
            };
            return Ok(());
        }
        if let Some(p) = PUNCT1[c as usize] {
            *pos = i + 1;
            *out = Token {
                tok: Tok::P(p),
                span: span(i + 1),
            };
            return Ok(());
        }
        // Vectors' `<` and `>`, and `#` with its name, are about one token
        // in eight of colors.inc; `scan`'s frame cost more than reading them.
        let next = b.get(i + 1).copied().unwrap_or(0);
        if let Some(pair) = PUNCT_EQ[c as usize] {
            let eq = usize::from(next == b'=');
            *pos = i + 1 + eq;
            *out = Token {
                tok: Tok::P(pair[eq]),
                span: span(i + 1 + eq),
            };
            return Ok(());
        }
        if c == b'#' && class(next) & IDENT_START != 0 {
            let e = eat_ident(b, i + 2);
            *pos = e;
            *out = Token {
                tok: Tok::Directive(interner.intern_name(&b[i + 1..e])),
                span: span(e),
            };
            return Ok(());
        }
    }
    *pos = i;
    *out = scan(file, text, pos, interner)?;
    Ok(())
}

/// The marks that are one token alone and another with a `=` after them:
/// `[alone, with '=']`.
static PUNCT_EQ: [Option<[Punct; 2]>; 256] = {
    let mut t = [None; 256];
    t[b'<' as usize] = Some([Punct::Lt, Punct::Le]);
    t[b'>' as usize] = Some([Punct::Gt, Punct::Ge]);
    t[b'!' as usize] = Some([Punct::Not, Punct::Ne]);
    t
};

/// The punctuation marks that are a token on their own whatever follows
/// (not `<`, `>`, `!`, which may take a `=`, `.`, which may begin a number,
/// or `/`, which may begin a comment).
static PUNCT1: [Option<Punct>; 256] = {
    let mut t = [None; 256];
    t[b'{' as usize] = Some(Punct::LBrace);
    t[b'}' as usize] = Some(Punct::RBrace);
    t[b'(' as usize] = Some(Punct::LParen);
    t[b')' as usize] = Some(Punct::RParen);
    t[b'[' as usize] = Some(Punct::LBrack);
    t[b']' as usize] = Some(Punct::RBrack);
    t[b'=' as usize] = Some(Punct::Eq);
    t[b',' as usize] = Some(Punct::Comma);
    t[b';' as usize] = Some(Punct::Semi);
    t[b'+' as usize] = Some(Punct::Plus);
    t[b'-' as usize] = Some(Punct::Minus);
    t[b'*' as usize] = Some(Punct::Star);
    t[b'?' as usize] = Some(Punct::Question);
    t[b':' as usize] = Some(Punct::Colon);
    t[b'&' as usize] = Some(Punct::And);
    t[b'|' as usize] = Some(Punct::Or);
    t
};

/// [`next_token`] for text that is passed over: identifiers and strings get
/// the symbol [`NOT_INTERNED`], directives their symbol if the name is
/// known (else `NOT_INTERNED`), nothing is interned and string escapes are
/// not processed; spans and errors are the same.
#[inline]
pub fn skip_token(
    file: FileId,
    text: &str,
    pos: &mut usize,
    interner: &Interner,
) -> Result<Token, Box<Diagnostic>> {
    scan(file, text, pos, &mut LookUp(interner))
}

/// The next directive token at or after byte `*pos`, or `Eof`, for text
/// that is passed over (a false branch, a macro's body at its definition):
/// what lies between is read with the lexer's rules (comments, strings,
/// characters that are no token are errors, as with [`skip_token`]) but
/// with no tokens made for the bytes between. Only a `#`, a `"`, a `/` or
/// a byte that begins no token can change what the lexer does there; every
/// other byte is passed.
pub fn skip_to_directive(
    file: FileId,
    text: &str,
    pos: &mut usize,
    interner: &Interner,
) -> Result<Token, Box<Diagnostic>> {
    let b = text.as_bytes();
    let mut i = *pos;
    loop {
        // Eight bytes at a time while all of them pass (macro bodies and
        // false branches are mostly names, numbers and blanks).
        while let Some(w) = b.get(i..i + 8) {
            let all = class(w[0])
                & class(w[1])
                & class(w[2])
                & class(w[3])
                & class(w[4])
                & class(w[5])
                & class(w[6])
                & class(w[7]);
            if all & PASS == 0 {
                break;
            }
            i += 8;
        }
        while let Some(&c) = b.get(i) {
            if class(c) & PASS == 0 {
                break;
            }
            i += 1;
        }
        *pos = i;
        let t = skip_token(file, text, pos, interner)?;
        if matches!(t.tok, Tok::Directive(_) | Tok::Eof) {
            return Ok(t);
        }
        i = *pos;
    }
}

/// Lexes a whole text. The result always ends with an `Eof` token.
pub fn lex(
    file: FileId,
    text: &str,
    interner: &mut Interner,
) -> Result<Vec<Token>, Box<Diagnostic>> {
    let mut pos = 0;
    let mut out = Vec::new();
    loop {
        let t = next_token(file, text, &mut pos, interner)?;
        out.push(t);
        if t.tok == Tok::Eof {
            return Ok(out);
        }
    }
}

/// Byte classes, one table look-up per byte.
const BLANK: u8 = 1;
const IDENT: u8 = 2;
const IDENT_START: u8 = 4;
const DIGIT: u8 = 8;
/// Bytes that [`skip_to_directive`] passes: all that begin or continue a
/// token other than a directive or a string, or a comment, and blanks.
const PASS: u8 = 16;

static CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut c = 0;
    while c < 256 {
        let b = c as u8;
        // A stray end-of-file marker (DOS files end in ^Z) is blank too.
        if matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0c | 0x0b | 0x1a) {
            t[c] = BLANK;
        }
        if b.is_ascii_alphabetic() || b == b'_' {
            t[c] = IDENT | IDENT_START;
        }
        if b.is_ascii_digit() {
            t[c] = IDENT | DIGIT;
        }
        if t[c] != 0 {
            t[c] |= PASS;
        }
        c += 1;
    }
    // Punctuation, less '/' (which may open a comment).
    let punct = b"{}()[]<>=!,;+-*.?:&|";
    let mut k = 0;
    while k < punct.len() {
        t[punct[k] as usize] |= PASS;
        k += 1;
    }
    t
};

#[inline]
fn class(c: u8) -> u8 {
    CLASS[c as usize]
}

/// Index of the first byte at or after `i` for which `f` is false.
#[inline]
fn eat_while(b: &[u8], mut i: usize, f: impl Fn(u8) -> bool) -> usize {
    while i < b.len() && f(b[i]) {
        i += 1;
    }
    i
}

/// Index of the first identifier byte at or after `i` that is not one.
#[inline]
fn eat_ident(b: &[u8], mut i: usize) -> usize {
    while let Some(&c) = b.get(i) {
        if class(c) & IDENT == 0 {
            break;
        }
        i += 1;
    }
    i
}

const ONES: u64 = 0x0101_0101_0101_0101;
const HIGHS: u64 = 0x8080_8080_8080_8080;

/// A word with the high bit set in the lowest byte of `w` that is zero
/// (and maybe in bytes above it); zero when no byte is.
#[inline]
fn zero_byte(w: u64) -> u64 {
    w.wrapping_sub(ONES) & !w & HIGHS
}

/// Index of the first byte at or after `i` that is `x` or `y`, else the
/// length; eight bytes at a time (comments are most of some files).
#[inline]
fn find_either(b: &[u8], mut i: usize, x: u8, y: u8) -> usize {
    let (px, py) = (ONES * u64::from(x), ONES * u64::from(y));
    while let Some(chunk) = b.get(i..i + 8) {
        let w = u64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        let hit = zero_byte(w ^ px) | zero_byte(w ^ py);
        if hit != 0 {
            return i + (hit.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    eat_while(b, i, |c| c != x && c != y)
}

fn scan<N: Names>(
    file: FileId,
    text: &str,
    pos: &mut usize,
    names: &mut N,
) -> Result<Token, Box<Diagnostic>> {
    let b = text.as_bytes();
    let span = |s: usize, e: usize| Span::new(file, s as u32, e as u32);
    loop {
        let start = skip_trivia(b, *pos, file)?;
        *pos = start;
        let Some(&ch) = b.get(start) else {
            return Ok(Token {
                tok: Tok::Eof,
                span: span(start, start),
            });
        };
        let mut i = start + 1;
        let cl = class(ch);
        let tok = if cl & IDENT_START != 0 {
            i = eat_ident(b, i);
            Tok::Ident(names.ident(&b[start..i]))
        } else if cl & DIGIT != 0 || (ch == b'.' && b.get(i).is_some_and(u8::is_ascii_digit)) {
            let (v, e) = lex_number(b, start);
            i = e;
            Tok::Num(v)
        } else {
            use Punct::*;
            let next_is_eq = b.get(i) == Some(&b'=');
            let p = match ch {
                b'{' => LBrace,
                b'}' => RBrace,
                b'(' => LParen,
                b')' => RParen,
                b'[' => LBrack,
                b']' => RBrack,
                b'<' if next_is_eq => Le,
                b'>' if next_is_eq => Ge,
                b'!' if next_is_eq => Ne,
                b'<' => Lt,
                b'>' => Gt,
                b'=' => Eq,
                b',' => Comma,
                b';' => Semi,
                b'+' => Plus,
                b'-' => Minus,
                b'*' => Star,
                b'/' => Slash,
                b'.' => Dot,
                b'?' => Question,
                b':' => Colon,
                b'!' => Not,
                b'&' => And,
                b'|' => Or,
                b'"' => {
                    let (s, e) = lex_string(b, start, file, names)?;
                    *pos = e;
                    return Ok(Token {
                        tok: Tok::Str(s),
                        span: span(start, e),
                    });
                }
                b'#' => {
                    let ws = eat_while(b, i, |c| c.is_ascii_whitespace());
                    i = eat_ident(b, ws);
                    if ws == i {
                        // POV-Ray drops a '#' that no name follows
                        // (`look_at <0,2,0>#` in image_size.pov).
                        *pos = i;
                        continue;
                    }
                    *pos = i;
                    return Ok(Token {
                        tok: Tok::Directive(names.name(&b[ws..i])),
                        span: span(start, i),
                    });
                }
                _ => {
                    let ch = text[start..].chars().next().unwrap_or('?');
                    let end = start + ch.len_utf8();
                    return Err(Box::new(Diagnostic::error(
                        span(start, end),
                        format!("unexpected character '{}'", ch.escape_debug()),
                    )));
                }
            };
            if matches!(p, Le | Ge | Ne) {
                i += 1;
            }
            Tok::P(p)
        };
        *pos = i;
        return Ok(Token {
            tok,
            span: span(start, i),
        });
    }
}

/// The offset of the first byte at or after `i` that is not whitespace or
/// part of a comment.
#[inline]
fn skip_trivia(b: &[u8], mut i: usize, file: FileId) -> Result<usize, Box<Diagnostic>> {
    loop {
        let Some(&c) = b.get(i) else {
            return Ok(i);
        };
        if class(c) & BLANK != 0 {
            i += 1;
            continue;
        }
        if c != b'/' {
            return Ok(i);
        }
        match b.get(i + 1) {
            Some(b'/') => i = find_either(b, i + 2, b'\n', b'\n'),
            Some(b'*') => i = skip_block_comment(b, i, file)?,
            _ => return Ok(i),
        }
    }
}

/// The offset after the `/* */` comment (nested ones included) that starts
/// at `start`.
fn skip_block_comment(b: &[u8], start: usize, file: FileId) -> Result<usize, Box<Diagnostic>> {
    let mut i = start + 2;
    let mut depth = 1u32;
    while depth > 0 {
        // Only a '*' or a '/' can begin the pair that ends or opens one.
        i = find_either(b, i, b'*', b'/');
        match (b.get(i), b.get(i + 1)) {
            (None, _) => {
                return Err(Box::new(Diagnostic::error(
                    Span::new(file, start as u32, start as u32 + 2),
                    "unterminated comment",
                )))
            }
            (Some(b'*'), Some(b'/')) => {
                depth -= 1;
                i += 2;
            }
            (Some(b'/'), Some(b'*')) => {
                depth += 1;
                i += 2;
            }
            _ => i += 1,
        }
    }
    Ok(i)
}

/// Exact powers of ten as doubles (10^22 is the largest).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Reads the number starting at `start`; returns its value and end.
///
/// Most numbers in scene files (mesh data above all) have few digits: when
/// the digits form an integer below 2^53 and the decimal exponent is at
/// most 22 either way, both are exact doubles and one correctly rounded
/// multiplication or division gives the correctly rounded value (Clinger's
/// fast path). Anything else goes to the standard library's parser.
#[inline(always)]
fn lex_number(b: &[u8], start: usize) -> (f64, usize) {
    match lex_short_decimal(b, start) {
        Some(short) => short,
        None => lex_long_number(b, start),
    }
}

/// [`lex_number`] for the numbers that [`lex_short_decimal`] does not take.
#[inline(never)]
fn lex_long_number(b: &[u8], start: usize) -> (f64, usize) {
    let mut i = start;
    let mut mantissa: u64 = 0;
    let mut digits = 0u32;
    let mut exp10: i32 = 0;
    while let Some(&c) = b.get(i).filter(|c| c.is_ascii_digit()) {
        if digits < 19 {
            mantissa = mantissa * 10 + u64::from(c - b'0');
            if mantissa != 0 {
                digits += 1;
            }
        } else {
            digits += 1;
        }
        i += 1;
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        while let Some(&c) = b.get(i).filter(|c| c.is_ascii_digit()) {
            if digits < 19 {
                mantissa = mantissa * 10 + u64::from(c - b'0');
                if mantissa != 0 {
                    digits += 1;
                }
                exp10 -= 1;
            } else {
                digits += 1;
            }
            i += 1;
        }
    }
    let mut exp_ok = true;
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        let negative = match b.get(j) {
            Some(b'-') => {
                j += 1;
                true
            }
            Some(b'+') => {
                j += 1;
                false
            }
            _ => false,
        };
        if b.get(j).is_some_and(u8::is_ascii_digit) {
            let mut e: i32 = 0;
            while let Some(&c) = b.get(j).filter(|c| c.is_ascii_digit()) {
                e = e.saturating_mul(10).saturating_add(i32::from(c - b'0'));
                j += 1;
            }
            if e > 100_000 {
                exp_ok = false;
            }
            exp10 = if negative {
                exp10.saturating_sub(e)
            } else {
                exp10.saturating_add(e)
            };
            i = j;
        }
    }
    if digits <= 15 && exp_ok && (-22..=22).contains(&exp10) {
        let m = mantissa as f64;
        let v = if exp10 < 0 {
            m / POW10[(-exp10) as usize]
        } else {
            m * POW10[exp10 as usize]
        };
        return (v, i);
    }
    // The slow path: many digits or a large exponent.
    let s = std::str::from_utf8(&b[start..i]).unwrap_or("0");
    let s = s.strip_suffix('.').unwrap_or(s);
    (s.parse::<f64>().unwrap_or(0.0), i)
}

/// Exact powers of ten as integers, for the digits after a point.
const POW10_U64: [u64; 8] = [1, 10, 100, 1000, 10_000, 100_000, 1_000_000, 10_000_000];

/// [`lex_number`] for the commonest numbers: at most seven digits before
/// the point and seven after it, no exponent, with eight bytes of text at
/// each of the two places (else `None`). The digits are found and
/// converted eight bytes at a time; the mantissa is below 10^14, so it and
/// the power of ten are exact doubles and their quotient is the correctly
/// rounded value, as in `lex_number`'s own fast path.
#[inline(always)]
fn lex_short_decimal(b: &[u8], start: usize) -> Option<(f64, usize)> {
    let w = word_at(b, start)?;
    let n_int = leading_digits(w);
    if n_int == 8 {
        return None;
    }
    let int = match n_int {
        0 => 0,
        // One digit, the commonest integer part, needs no conversion.
        1 => w & 0x0F,
        _ => digits_value(w, n_int),
    };
    let mut i = start + n_int as usize;
    // Below 10^7 here and below 10^14 with the fraction's digits: the
    // signed conversion (one instruction) is exact.
    let mut v = int as i64 as f64;
    // `i` is within the eight bytes read.
    if b[i] == b'.' {
        i += 1;
        let w = word_at(b, i)?;
        let n_frac = leading_digits(w);
        if n_frac == 8 {
            return None;
        }
        if n_frac > 0 {
            let m = int * POW10_U64[n_frac as usize] + digits_value(w, n_frac);
            v = m as i64 as f64 / POW10[n_frac as usize];
            i += n_frac as usize;
        }
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        return None;
    }
    Some((v, i))
}

/// Bytes `at..at + 8` as a word, the first byte lowest, if there are eight.
#[inline(always)]
fn word_at(b: &[u8], at: usize) -> Option<u64> {
    b.get(at..at + 8)
        .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
}

/// How many bytes of `w` (first byte lowest) are ASCII digits before the
/// first that is not one: 8 when all are.
#[inline(always)]
fn leading_digits(w: u64) -> u32 {
    const HIGH_NIBBLES: u64 = 0xF0F0_F0F0_F0F0_F0F0;
    const THREES: u64 = 0x3030_3030_3030_3030;
    // A digit's high nibble is 3, and stays 3 when 6 is added (its low
    // nibble is at most 9). Adding 6 carries out of a byte only above
    // 0xF9, which is no digit, so the carry changes only bytes after the
    // first non-digit; the same holds for the carries of the next step.
    let not_digit = ((w & HIGH_NIBBLES) ^ THREES)
        | ((w.wrapping_add(0x0606_0606_0606_0606) & HIGH_NIBBLES) ^ THREES);
    // The high bit of each byte of `not_digit` that is not zero.
    let nonzero = (not_digit.wrapping_add(0x7F7F_7F7F_7F7F_7F7F) | not_digit) & HIGHS;
    nonzero.trailing_zeros() / 8
}

/// The value of the first `n` (1 to 8) bytes of `w`, all ASCII digits, the
/// first byte the most significant digit.
#[inline(always)]
fn digits_value(w: u64, n: u32) -> u64 {
    // The digits move to the top bytes, zeros (leading digits) below.
    let mut v = (w << (8 * (8 - n))) & 0x0F0F_0F0F_0F0F_0F0F;
    // Pairs of digits, then of pairs, then of those: no lane overflows.
    v = (v * 10 + (v >> 8)) & 0x00FF_00FF_00FF_00FF;
    v = (v * 100 + (v >> 16)) & 0x0000_FFFF_0000_FFFF;
    (v * 10_000 + (v >> 32)) & 0xFFFF_FFFF
}

/// Reads the string literal whose `"` is at `start`; returns its symbol and
/// the offset after the closing quote.
fn lex_string<N: Names>(
    b: &[u8],
    start: usize,
    file: FileId,
    names: &mut N,
) -> Result<(Sym, usize), Box<Diagnostic>> {
    let mut i = start + 1;
    let mut s: Vec<u8> = Vec::new();
    let mut run = i;
    loop {
        i = find_either(b, i, b'"', b'\\');
        let Some(&c) = b.get(i) else {
            return Err(Box::new(Diagnostic::error(
                Span::new(file, start as u32, start as u32 + 1),
                "unterminated string",
            )));
        };
        if c == b'"' {
            if !N::STRINGS {
                return Ok((NOT_INTERNED, i + 1));
            }
            let sym = if s.is_empty() {
                names.name(&b[run..i])
            } else {
                s.extend_from_slice(&b[run..i]);
                names.name(&s)
            };
            return Ok((sym, i + 1));
        }
        let rep = match b.get(i + 1) {
            Some(b'\\') => Some(b'\\'),
            Some(b'"') => Some(b'"'),
            Some(b'\'') => Some(b'\''),
            Some(b'n') => Some(b'\n'),
            Some(b't') => Some(b'\t'),
            Some(b'r') => Some(b'\r'),
            Some(b'a') => Some(0x07),
            Some(b'b') => Some(0x08),
            Some(b'f') => Some(0x0c),
            Some(b'v') => Some(0x0b),
            Some(b'0') => Some(0),
            _ => None,
        };
        if N::STRINGS {
            s.extend_from_slice(&b[run..i]);
            // Unknown escapes keep the backslash (Windows paths).
            s.push(rep.unwrap_or(b'\\'));
        }
        i += if rep.is_some() { 2 } else { 1 };
        run = i;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        let mut i = Interner::default();
        lex(0, s, &mut i)
            .unwrap()
            .into_iter()
            .map(|t| t.tok)
            .collect()
    }

    #[test]
    fn interner_finds_every_name_after_growing() {
        let mut i = Interner::default();
        let slots = i.slots.len();
        let names: Vec<String> = (0..10_000).map(|k| format!("T_Stone{k}")).collect();
        let syms: Vec<Sym> = names.iter().map(|n| i.intern(n)).collect();
        assert!(i.slots.len() > slots);
        for (n, &s) in names.iter().zip(&syms) {
            assert_eq!(i.get(n), Some(s));
            assert_eq!(i.intern(n), s);
            assert_eq!(i.str(s), n);
            assert!(Interner::keyword(s).is_none());
        }
        for (k, kw) in KEYWORDS.iter().enumerate() {
            assert_eq!(i.get(kw), Some(k as Sym));
            assert_eq!(&*i.rc(k as Sym), *kw);
        }
        assert_eq!(i.get("T_Stone10000"), None);
    }

    /// A xorshift sequence of 64-bit numbers.
    fn xorshift(mut state: u64) -> impl FnMut() -> u64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        }
    }

    /// `next_token`'s inlined fast path reads what `scan` reads: the same
    /// tokens and errors, and offsets after tokens, on random text made of
    /// token bytes.
    #[test]
    fn the_fast_path_agrees_with_scan() {
        let alphabet: Vec<char> = " \n\t\r{}()[]<>=!,;+-*/.?:&|\"#\\abz_AZ09eE@é"
            .chars()
            .collect();
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
        for _ in 0..3000 {
            let len = (next() % 24) as usize;
            let text: String = (0..len)
                .map(|_| alphabet[(next() % alphabet.len() as u64) as usize])
                .collect();
            let (mut fast, mut slow) = (Interner::default(), Interner::default());
            let (mut p, mut q) = (0, 0);
            loop {
                let a = next_token(0, &text, &mut p, &mut fast);
                let b = scan(0, &text, &mut q, &mut slow);
                assert_eq!(a, b, "{text:?}");
                // (After an error the offset is not used again.)
                match a {
                    Ok(t) if t.tok != Tok::Eof => assert_eq!(p, q, "{text:?}"),
                    _ => break,
                }
            }
        }
    }

    #[test]
    fn keyword_slots_are_built_with_the_runtime_hash() {
        for (k, kw) in KEYWORDS.iter().enumerate() {
            assert_eq!(
                hash_name_const(kw.as_bytes()),
                hash_name(kw.as_bytes()),
                "{kw}"
            );
            assert_eq!(Interner::default().get(kw), Some(k as Sym));
        }
        for n in [
            "",
            "a",
            "abcdefg",
            "abcdefgh",
            "abcdefghi",
            "T_Stone10",
            "é \0 x",
        ] {
            assert_eq!(
                hash_name_const(n.as_bytes()),
                hash_name(n.as_bytes()),
                "{n}"
            );
        }
    }

    #[test]
    fn numbers() {
        assert_eq!(
            toks(".5 1e-3 2. 3")[..4],
            [Tok::Num(0.5), Tok::Num(0.001), Tok::Num(2.0), Tok::Num(3.0)]
        );
    }

    #[test]
    fn comments_nest_and_strings_escape() {
        let mut i = Interner::default();
        let t = lex(0, "/* a /* b */ c */ \"x\\ny\" // z\n#  declare", &mut i).unwrap();
        assert_eq!(t.len(), 3);
        assert_eq!(t[0].tok, Tok::Str(i.get("x\ny").unwrap()));
        assert_eq!(t[1].tok, Tok::Directive(i.get("declare").unwrap()));
    }

    #[test]
    fn operators_and_keywords() {
        let mut i = Interner::default();
        let t = lex(0, "<= != sphere Foo", &mut i).unwrap();
        assert_eq!(t[0].tok, Tok::P(Punct::Le));
        assert_eq!(t[1].tok, Tok::P(Punct::Ne));
        let Tok::Ident(s) = t[2].tok else { panic!() };
        assert_eq!(Interner::keyword(s), Some("sphere"));
        let Tok::Ident(f) = t[3].tok else { panic!() };
        assert_eq!(Interner::keyword(f), None);
    }

    /// The fast path must give the standard library's correctly rounded
    /// value for every number it takes.
    #[test]
    fn numbers_are_correctly_rounded() {
        let mut next = xorshift(0x2545_f491_4f6c_dd1d);
        let mut texts: Vec<String> = [
            "0.1",
            "0.2",
            "0.3",
            "1.7976931348623157",
            "9007199254740993",
            "123456789012345",
            "0.000000000000000000001",
            "4.35e-21",
            "1e22",
            "1e23",
            "7e-23",
            "00012.500",
            "2.",
            "3",
            "0.12345",
            "1e308",
            "1e-320",
            "1e400",
            "12345678901234567890123",
            "0.00000000000000000000123456789012345678901",
            "00000000000000000000001234.5678901234567890e-3",
            "1000000000000000000000000.5",
            "000",
            "0.",
            ".0",
        ]
        .map(String::from)
        .to_vec();
        for _ in 0..20_000 {
            let r = next();
            let digits = 1 + (r % 17) as usize;
            let mut s: String = (0..digits)
                .map(|k| char::from(b'0' + ((r >> (k * 3 + 8)) % 10) as u8))
                .collect();
            let point = (r >> 60) as usize % (digits + 1);
            s.insert(point, '.');
            if r & 1 == 1 {
                s.push_str(&format!("e{}", (r >> 20) as i64 % 30 - 15));
            }
            if s.starts_with('.') && s.len() == 1 {
                continue;
            }
            texts.push(s);
        }
        for s in &texts {
            let want: f64 = s.strip_suffix('.').unwrap_or(s).parse().unwrap();
            // Alone (too short for the eight-byte reads) and followed by
            // more text.
            for text in [s.clone(), format!("{s},<1, 2>"), format!("{s} x\n// c")] {
                let (got, end) = lex_number(text.as_bytes(), 0);
                assert_eq!(end, s.len(), "{text:?}");
                assert_eq!(got.to_bits(), want.to_bits(), "{text:?}");
            }
        }
    }

    /// The eight-byte digit reading agrees with reading byte by byte, for
    /// every run length and every byte that ends a run.
    #[test]
    fn digits_are_found_and_converted_eight_at_a_time() {
        let digits = b"90817263";
        for n in 0..=8usize {
            for stop in 0..=255u8 {
                let mut bytes = *digits;
                if n < 8 {
                    bytes[n] = stop;
                    // Bytes after the first non-digit may be anything.
                    for k in n + 1..8 {
                        bytes[k] = stop.wrapping_mul(k as u8 + 7);
                    }
                }
                let w = u64::from_le_bytes(bytes);
                let want = bytes.iter().take_while(|c| c.is_ascii_digit()).count();
                assert_eq!(leading_digits(w) as usize, want, "{bytes:?}");
                if want > 0 {
                    let value: u64 = std::str::from_utf8(&bytes[..want])
                        .unwrap()
                        .parse()
                        .unwrap();
                    assert_eq!(digits_value(w, want as u32), value, "{bytes:?}");
                }
            }
        }
    }

    /// The inline name comparison agrees with slice equality for every
    /// length and every differing byte.
    #[test]
    fn same_bytes_is_equality() {
        for n in 0..40usize {
            let a: Vec<u8> = (0..n).map(|k| b'a' + (k % 26) as u8).collect();
            assert!(same_bytes(&a, &a.clone()));
            assert!(!same_bytes(&a, &a[..n.saturating_sub(1)]) || n == 0);
            for k in 0..n {
                let mut b = a.clone();
                b[k] ^= 1;
                assert!(!same_bytes(&a, &b), "{n} {k}");
            }
        }
    }

    #[test]
    fn skipping_interns_nothing_but_finds_directives() {
        let mut i = Interner::default();
        let text = "Foo \"bar\\n\" #end // x\n#Baz";
        let before = i.ends.len();
        let mut pos = 0;
        let mut seen = Vec::new();
        loop {
            let t = skip_token(0, text, &mut pos, &i).unwrap();
            if t.tok == Tok::Eof {
                break;
            }
            seen.push(t);
        }
        assert_eq!(i.ends.len(), before);
        assert_eq!(seen[0].tok, Tok::Ident(NOT_INTERNED));
        assert_eq!(seen[1].tok, Tok::Str(NOT_INTERNED));
        assert_eq!(seen[2].tok, Tok::Directive(i.get("end").unwrap()));
        assert_eq!(seen[3].tok, Tok::Directive(NOT_INTERNED));
        // The same spans as the interning lexer.
        let all = lex(0, text, &mut i).unwrap();
        let spans: Vec<Span> = all[..4].iter().map(|t| t.span).collect();
        assert_eq!(spans, seen.iter().map(|t| t.span).collect::<Vec<_>>());
    }

    /// The directive scanner finds the directives, the end and the errors
    /// that lexing token by token finds.
    #[test]
    fn scanning_for_directives_agrees_with_the_lexer() {
        let texts = [
            "a 1.5e3 <1,2> #if (x) \"s#end\\\" #x\" // #no\n #end",
            "/* #a /* #b */ #c */ # declare X=1; #",
            "x \"\\\\\" #end \"\\q\" #else",
            "x @ #end",
            "\"unterminated #end",
            "/* open #end",
            "é #end",
            "\"é\" é",
            "a/b/*c*/#d//e\n#f",
            "# \t\n #g #12 #_h",
            "1.#e .5#f x#g \u{1a}#h",
        ];
        let i = Interner::default();
        type Outcome = Result<Vec<(Tok, Span)>, (Span, String)>;
        for text in texts {
            let by_token: Outcome = (|| {
                let mut out = Vec::new();
                let mut pos = 0;
                loop {
                    let t = skip_token(0, text, &mut pos, &i)
                        .map_err(|e| (e.span, e.message.clone()))?;
                    if matches!(t.tok, Tok::Directive(_) | Tok::Eof) {
                        out.push((t.tok, t.span));
                    }
                    if t.tok == Tok::Eof {
                        return Ok(out);
                    }
                }
            })();
            let scanned: Outcome = (|| {
                let mut out = Vec::new();
                let mut pos = 0;
                loop {
                    let t = skip_to_directive(0, text, &mut pos, &i)
                        .map_err(|e| (e.span, e.message.clone()))?;
                    out.push((t.tok, t.span));
                    if t.tok == Tok::Eof {
                        return Ok(out);
                    }
                }
            })();
            assert_eq!(scanned, by_token, "{text:?}");
        }
    }

    #[test]
    fn cursor_reads_one_token_at_a_time() {
        let mut i = Interner::default();
        let text = "  a /* c */ 1.5";
        let mut pos = 0;
        let a = next_token(0, text, &mut pos, &mut i).unwrap();
        assert_eq!((a.span.start, a.span.end, pos), (2, 3, 3));
        let n = next_token(0, text, &mut pos, &mut i).unwrap();
        assert_eq!(n.tok, Tok::Num(1.5));
        let e = next_token(0, text, &mut pos, &mut i).unwrap();
        assert_eq!((e.tok, pos), (Tok::Eof, text.len()));
        let e = next_token(0, text, &mut pos, &mut i).unwrap();
        assert_eq!((e.tok, pos), (Tok::Eof, text.len()));
    }

    #[test]
    fn unterminated_comment_is_located() {
        let mut i = Interner::default();
        let e = lex(0, "x /* y", &mut i).unwrap_err();
        assert_eq!(e.span.start, 2);
    }
}
