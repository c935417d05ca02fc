//! The lexer: text to tokens, no evaluation.
//!
//! Tokens of POV-Ray 3.7: numbers (`1`, `.5`, `2.`, `1e-3`), strings with
//! the escapes `\\ \" \' \n \t \r \a \b \f \v \0`, identifiers and
//! keywords (interned symbols), directives (`#declare`, `# if`: the `#` and
//! the word become one token), punctuation and operators. Comments are `//`
//! to end of line and `/* */`, which nest (POV-Ray allows nesting).
//!
//! A file is lexed once in full; macro and loop bodies are replayed by
//! index from the cached token vector, never re-lexed or copied.

use std::rc::Rc;

use crate::diag::Diagnostic;
use crate::fxhash::FxHashMap;
use crate::keywords::KEYWORDS;
use crate::source::{FileId, Span};

/// An interned identifier, keyword or string.
pub type Sym = u32;

/// Interns identifiers and string literals. Keywords come first.
#[derive(Debug)]
pub struct Interner {
    map: FxHashMap<Rc<str>, Sym>,
    strs: Vec<Rc<str>>,
}

impl Default for Interner {
    fn default() -> Self {
        let mut i = Interner {
            map: FxHashMap::default(),
            strs: Vec::new(),
        };
        for k in KEYWORDS {
            i.intern(k);
        }
        i
    }
}

impl Interner {
    pub fn intern(&mut self, s: &str) -> Sym {
        if let Some(&id) = self.map.get(s) {
            return id;
        }
        let rc: Rc<str> = s.into();
        let id = self.strs.len() as Sym;
        self.strs.push(rc.clone());
        self.map.insert(rc, id);
        id
    }

    pub fn get(&self, s: &str) -> Option<Sym> {
        self.map.get(s).copied()
    }

    pub fn str(&self, id: Sym) -> &str {
        self.strs.get(id as usize).map_or("", |s| s)
    }

    pub fn rc(&self, id: Sym) -> Rc<str> {
        self.strs
            .get(id as usize)
            .cloned()
            .unwrap_or_else(|| "".into())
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

#[derive(Clone, Copy, Debug, PartialEq)]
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

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Cursor<'_> {
    fn first(&self) -> u8 {
        self.bytes.get(self.pos).copied().unwrap_or(0)
    }
    fn second(&self) -> u8 {
        self.bytes.get(self.pos + 1).copied().unwrap_or(0)
    }
    fn bump(&mut self) -> u8 {
        let c = self.first();
        self.pos += 1;
        c
    }
    fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }
    fn eat_while(&mut self, f: impl Fn(u8) -> bool) {
        while !self.at_end() && f(self.first()) {
            self.pos += 1;
        }
    }
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Lexes a whole file. The result always ends with an `Eof` token.
pub fn lex(file: FileId, text: &str, interner: &mut Interner) -> Result<Vec<Token>, Diagnostic> {
    let mut c = Cursor {
        bytes: text.as_bytes(),
        pos: 0,
    };
    let mut out = Vec::with_capacity(text.len() / 4);
    let span = |s: usize, e: usize| Span::new(file, s as u32, e as u32);
    loop {
        skip_trivia(&mut c, file)?;
        let start = c.pos;
        if c.at_end() {
            out.push(Token {
                tok: Tok::Eof,
                span: span(start, start),
            });
            return Ok(out);
        }
        let ch = c.bump();
        let tok = match ch {
            b'0'..=b'9' => lex_number(&mut c, start, text),
            b'.' if c.first().is_ascii_digit() => lex_number(&mut c, start, text),
            b'"' => Tok::Str(lex_string(&mut c, start, file, text, interner)?),
            b'#' => {
                c.eat_while(|b| b.is_ascii_whitespace());
                let ws = c.pos;
                c.eat_while(is_ident_char);
                if ws == c.pos {
                    // POV-Ray drops a '#' that no name follows
                    // (`look_at <0,2,0>#` in image_size.pov).
                    continue;
                }
                Tok::Directive(interner.intern(&text[ws..c.pos]))
            }
            _ if is_ident_start(ch) => {
                c.eat_while(is_ident_char);
                Tok::Ident(interner.intern(&text[start..c.pos]))
            }
            _ => {
                use Punct::*;
                let p = match ch {
                    b'{' => LBrace,
                    b'}' => RBrace,
                    b'(' => LParen,
                    b')' => RParen,
                    b'[' => LBrack,
                    b']' => RBrack,
                    b'<' if c.first() == b'=' => {
                        c.bump();
                        Le
                    }
                    b'>' if c.first() == b'=' => {
                        c.bump();
                        Ge
                    }
                    b'!' if c.first() == b'=' => {
                        c.bump();
                        Ne
                    }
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
                    _ => {
                        let ch = text[start..].chars().next().unwrap_or('?');
                        let end = start + ch.len_utf8();
                        return Err(Diagnostic::error(
                            span(start, end),
                            format!("unexpected character '{}'", ch.escape_debug()),
                        ));
                    }
                };
                Tok::P(p)
            }
        };
        out.push(Token {
            tok,
            span: span(start, c.pos),
        });
    }
}

fn skip_trivia(c: &mut Cursor, file: FileId) -> Result<(), Diagnostic> {
    loop {
        match c.first() {
            b' ' | b'\t' | b'\n' | b'\r' | 0x0c | 0x0b => {
                c.bump();
            }
            // A stray NUL or end-of-file marker (DOS files end in ^Z).
            0x1a => {
                c.bump();
            }
            b'/' if c.second() == b'/' => c.eat_while(|b| b != b'\n'),
            b'/' if c.second() == b'*' => {
                let start = c.pos;
                c.pos += 2;
                let mut depth = 1;
                while depth > 0 {
                    if c.at_end() {
                        return Err(Diagnostic::error(
                            Span::new(file, start as u32, start as u32 + 2),
                            "unterminated comment",
                        ));
                    }
                    if c.first() == b'*' && c.second() == b'/' {
                        depth -= 1;
                        c.pos += 2;
                    } else if c.first() == b'/' && c.second() == b'*' {
                        depth += 1;
                        c.pos += 2;
                    } else {
                        c.bump();
                    }
                }
            }
            0 if c.at_end() => return Ok(()),
            _ => return Ok(()),
        }
    }
}

fn lex_number(c: &mut Cursor, start: usize, text: &str) -> Tok {
    c.eat_while(|b| b.is_ascii_digit());
    if c.first() == b'.' {
        c.bump();
        c.eat_while(|b| b.is_ascii_digit());
    }
    if matches!(c.first(), b'e' | b'E') {
        let save = c.pos;
        c.bump();
        if matches!(c.first(), b'+' | b'-') {
            c.bump();
        }
        if c.first().is_ascii_digit() {
            c.eat_while(|b| b.is_ascii_digit());
        } else {
            c.pos = save;
        }
    }
    let s = &text[start..c.pos];
    let s = s.strip_suffix('.').unwrap_or(s);
    Tok::Num(s.parse::<f64>().unwrap_or(0.0))
}

fn lex_string(
    c: &mut Cursor,
    start: usize,
    file: FileId,
    text: &str,
    interner: &mut Interner,
) -> Result<Sym, Diagnostic> {
    let mut s = String::new();
    let mut run = c.pos;
    loop {
        if c.at_end() {
            return Err(Diagnostic::error(
                Span::new(file, start as u32, start as u32 + 1),
                "unterminated string",
            ));
        }
        match c.first() {
            b'"' => {
                s.push_str(&text[run..c.pos]);
                c.bump();
                return Ok(interner.intern(&s));
            }
            b'\\' => {
                s.push_str(&text[run..c.pos]);
                c.bump();
                let e = c.first();
                let rep = match e {
                    b'\\' => Some('\\'),
                    b'"' => Some('"'),
                    b'\'' => Some('\''),
                    b'n' => Some('\n'),
                    b't' => Some('\t'),
                    b'r' => Some('\r'),
                    b'a' => Some('\u{7}'),
                    b'b' => Some('\u{8}'),
                    b'f' => Some('\u{c}'),
                    b'v' => Some('\u{b}'),
                    b'0' => Some('\0'),
                    _ => None,
                };
                match rep {
                    Some(ch) => {
                        s.push(ch);
                        c.bump();
                    }
                    // Unknown escapes keep the backslash (Windows paths).
                    None => s.push('\\'),
                }
                run = c.pos;
            }
            _ => {
                c.bump();
            }
        }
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

    #[test]
    fn unterminated_comment_is_located() {
        let mut i = Interner::default();
        let e = lex(0, "x /* y", &mut i).unwrap_err();
        assert_eq!(e.span.start, 2);
    }
}
