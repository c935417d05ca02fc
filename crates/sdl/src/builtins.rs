//! Built-in functions of the scene language (POV-Ray 3.7 reference,
//! sections 3.3.1.5.4, 3.3.1.6.5 and 3.3.1.9.4):
//!
//! ```pov
//! abs(F) acos(F) ... vlength(V) vdot(V,V) min(F,...) max(F,...) mod(A,B)
//! select(A,B,C[,D]) rand(S) seed(F) strlen(S) strcmp(S,S) val(S) asc(S)
//! vrotate(V,R) vaxis_rotate(V,A,F) vcross(V,V) vnormalize(V) vturbulence(L,O,G,V)
//! min_extent(O) max_extent(O) trace(O,P,D[,N]) inside(O,P)
//! concat(S,...) str(F,W,P) substr(S,P,L) strupr(S) strlwr(S) chr(F) vstr(N,V,S,W,P)
//! datetime(F[,S]) file_exists(S) defined(I) dimensions(A) dimension_size(A,N)
//! ```

use std::rc::Rc;

use scene::{DAffine3, DMat3, DVec3};

use crate::lexer::{Interner, Punct, Tok};
use crate::parse::{PResult, Parser};
use crate::source::Span;
use crate::value::{Num, Spline, Value};

impl<'o> Parser<'o> {
    /// A numeric built-in whose keyword was just consumed; `None` when the
    /// keyword is not a numeric function.
    pub(crate) fn builtin_call(&mut self, k: &str, span: Span) -> PResult<Option<Num>> {
        use scene::function::{call1, call2, Fn1, Fn2};
        let f1 = Fn1::from_keyword(k);
        if let Some(f) = f1 {
            let a = self.fargs(1, 1, span)?;
            return Ok(Some(Num::Float(call1(f, a[0]))));
        }
        let f2 = match k {
            "atan2" => Some(Fn2::Atan2),
            "mod" => Some(Fn2::Mod),
            "pow" => Some(Fn2::Pow),
            "div" => Some(Fn2::Div),
            _ => None,
        };
        if let Some(f) = f2 {
            let a = self.fargs(2, 2, span)?;
            return Ok(Some(Num::Float(call2(f, a[0], a[1]))));
        }
        let v = match k {
            "atand" => {
                let a = self.fargs(1, 1, span)?;
                Num::Float(crate::math::atan(a[0]).to_degrees())
            }
            "min" | "max" => {
                let a = self.fargs(1, usize::MAX, span)?;
                let r = a
                    .iter()
                    .copied()
                    .reduce(|x, y| if k == "min" { x.min(y) } else { x.max(y) });
                Num::Float(r.unwrap_or(0.0))
            }
            "select" => {
                let a = self.fargs(3, 4, span)?;
                Num::Float(if a[0] < 0.0 {
                    a[1]
                } else if a.len() == 4 {
                    if a[0] == 0.0 {
                        a[2]
                    } else {
                        a[3]
                    }
                } else {
                    a[2]
                })
            }
            "bitwise_and" | "bitwise_or" | "bitwise_xor" => {
                let a = self.fargs(2, usize::MAX, span)?;
                let mut r = a[0] as i64;
                for x in &a[1..] {
                    let x = *x as i64;
                    r = match k {
                        "bitwise_and" => r & x,
                        "bitwise_or" => r | x,
                        _ => r ^ x,
                    };
                }
                Num::Float(r as f64)
            }
            "seed" => {
                let a = self.fargs(1, 1, span)?;
                self.rand_streams.push(crate::rand::seed_state(a[0]));
                Num::Float((self.rand_streams.len() - 1) as f64)
            }
            "rand" => {
                let a = self.fargs(1, 1, span)?;
                let i = a[0];
                let Some(st) = (i >= 0.0)
                    .then(|| self.rand_streams.get_mut(i as usize))
                    .flatten()
                else {
                    return Err(self.err(span, "rand() needs a stream made by seed()"));
                };
                Num::Float(crate::rand::next(st))
            }
            "vlength" => {
                self.expect(Punct::LParen)?;
                let v = self.parse_full()?;
                self.expect(Punct::RParen)?;
                let c = v.components(5);
                Num::Float(
                    c[..v.size().max(3)]
                        .iter()
                        .map(|x| x * x)
                        .sum::<f64>()
                        .sqrt(),
                )
            }
            "vdot" => {
                let (a, b) = self.two_vectors()?;
                Num::Float(a.dot(b))
            }
            "vcross" => {
                let (a, b) = self.two_vectors()?;
                Num::vec3(a.cross(b))
            }
            "vnormalize" => {
                self.expect(Punct::LParen)?;
                let a = self.parse_full()?.to_vec3();
                self.expect(Punct::RParen)?;
                if a.length() == 0.0 {
                    self.warn(span, "normalizing a zero-length vector");
                    Num::vec3(DVec3::ZERO)
                } else {
                    Num::vec3(a / a.length())
                }
            }
            "vrotate" => {
                let (a, b) = self.two_vectors()?;
                Num::vec3(rotation(b).transform_vector3(a))
            }
            "vaxis_rotate" => {
                self.expect(Punct::LParen)?;
                let a = self.parse_full()?.to_vec3();
                self.expect(Punct::Comma)?;
                let axis = self.parse_full()?.to_vec3();
                self.expect(Punct::Comma)?;
                let ang = self.parse_full_float()?;
                self.expect(Punct::RParen)?;
                Num::vec3(axis_rotation(axis, ang).transform_vector3(a))
            }
            "vturbulence" => {
                // vturbulence(Lambda, Omega, Octaves, A): the displacement
                // a turbulence warp of amount 1 gives at A.
                self.expect(Punct::LParen)?;
                let lambda = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let omega = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let octaves = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let a = self.parse_full()?.to_vec3();
                self.expect(Punct::RParen)?;
                let octaves = octaves.clamp(1.0, 10.0) as u32;
                let t = scene::noise::Turbulence::new(DVec3::ONE, octaves, omega, lambda);
                Num::vec3(scene::noise::dturbulence(a, &t))
            }
            "strlen" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect(Punct::RParen)?;
                Num::Float(s.chars().count() as f64)
            }
            "strcmp" => {
                self.expect(Punct::LParen)?;
                let a = self.parse_string()?;
                self.expect(Punct::Comma)?;
                let b = self.parse_string()?;
                self.expect(Punct::RParen)?;
                Num::Float(match a.cmp(&b) {
                    std::cmp::Ordering::Less => -1.0,
                    std::cmp::Ordering::Equal => 0.0,
                    std::cmp::Ordering::Greater => 1.0,
                })
            }
            "val" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect(Punct::RParen)?;
                Num::Float(leading_float(&s))
            }
            "asc" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect(Punct::RParen)?;
                Num::Float(s.chars().next().map_or(0.0, |c| c as u32 as f64))
            }
            "file_exists" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect(Punct::RParen)?;
                let found = self.find_readable(&s, span, &[]).is_ok();
                Num::Float(if found { 1.0 } else { 0.0 })
            }
            "defined" => {
                self.expect(Punct::LParen)?;
                let t = self.raw_next_pub()?;
                let d = match t.tok {
                    Tok::Ident(s) => self.is_defined(s),
                    _ => false,
                };
                self.expect(Punct::RParen)?;
                Num::Float(if d { 1.0 } else { 0.0 })
            }
            "dimensions" | "dimension_size" => {
                self.expect(Punct::LParen)?;
                let t = self.peek_token()?;
                let arr = match t.tok {
                    Tok::Ident(s) => match self.lookup(s) {
                        Some(Value::Array(a)) => a.clone(),
                        _ => return Err(self.err(t.span, "expected an array identifier")),
                    },
                    _ => return Err(self.err(t.span, "expected an array identifier")),
                };
                self.bump();
                let r = if k == "dimensions" {
                    arr.dims.len() as f64
                } else {
                    self.expect(Punct::Comma)?;
                    let n = self.parse_full_float()? as usize;
                    arr.dims.get(n.wrapping_sub(1)).map_or(0.0, |&d| d as f64)
                };
                self.expect(Punct::RParen)?;
                Num::Float(r)
            }
            "min_extent" | "max_extent" => {
                self.expect(Punct::LParen)?;
                let o = self.parse_object_arg()?;
                self.expect(Punct::RParen)?;
                let (lo, hi) = match self.prepared_object(&o) {
                    // POV-Ray reports unbounded objects with huge extents.
                    Some(g) => g
                        .bounds()
                        .unwrap_or((DVec3::splat(-1e10), DVec3::splat(1e10))),
                    None => crate::bounds::object_bounds(&o),
                };
                Num::vec3(if k == "min_extent" { lo } else { hi })
            }
            "inside" => {
                self.expect(Punct::LParen)?;
                let o = self.parse_object_arg()?;
                self.expect(Punct::Comma)?;
                let p = self.parse_full()?.to_vec3();
                self.expect(Punct::RParen)?;
                let inside = match self.prepared_object(&o) {
                    Some(g) => g.inside(p),
                    None => crate::bounds::inside(&o, p),
                };
                Num::Float(if inside { 1.0 } else { 0.0 })
            }
            "trace" => {
                self.expect(Punct::LParen)?;
                let o = self.parse_object_arg()?;
                self.expect(Punct::Comma)?;
                let p = self.parse_full()?.to_vec3();
                self.expect(Punct::Comma)?;
                let d = self.parse_full()?.to_vec3();
                let hit = match self.prepared_object(&o) {
                    Some(g) => g.trace(p, d),
                    None => crate::bounds::trace(&o, p, d),
                };
                if self.eat(Punct::Comma)? {
                    let t = self.peek_token()?;
                    let Tok::Ident(s) = t.tok else {
                        return Err(self.err(t.span, "expected an identifier for the normal"));
                    };
                    self.bump();
                    let n = hit.map_or(DVec3::ZERO, |h| h.1);
                    self.set_var(false, s, Value::Num(Num::vec3(n)));
                }
                self.expect(Punct::RParen)?;
                Num::vec3(hit.map_or(DVec3::ZERO, |h| h.0))
            }
            _ => return Ok(None),
        };
        Ok(Some(v))
    }

    fn two_vectors(&mut self) -> PResult<(DVec3, DVec3)> {
        self.expect(Punct::LParen)?;
        let a = self.parse_full()?.to_vec3();
        self.expect(Punct::Comma)?;
        let b = self.parse_full()?.to_vec3();
        self.expect(Punct::RParen)?;
        Ok((a, b))
    }

    /// `(f, ...)` with between `min` and `max` floats.
    fn fargs(&mut self, min: usize, max: usize, span: Span) -> PResult<Vec<f64>> {
        let a = self.float_args()?;
        if a.len() < min || a.len() > max {
            let want = if min == max {
                format!("{min}")
            } else {
                format!("at least {min}")
            };
            return Err(self.err(
                span.to(self.last_span()),
                format!("expected {want} arguments but found {}", a.len()),
            ));
        }
        Ok(a)
    }

    /// The caller's prepared geometry for an object value, made once per
    /// value; `None` when no geometry was supplied or the value holds no
    /// object (a bare light source).
    fn prepared_object(
        &mut self,
        o: &Rc<crate::value::Obj>,
    ) -> Option<&dyn crate::queries::PreparedObject> {
        let geometry = self.opts.geometry.as_ref()?;
        let key = Rc::as_ptr(o);
        if !self.prepared.contains_key(&key) {
            let prepared = o.object.as_ref().map(|obj| geometry.0.prepare(obj));
            // Scenes that build a new object per call would grow the cache
            // without bound; start afresh instead.
            if self.prepared.len() >= 4096 {
                self.prepared.clear();
            }
            self.prepared.insert(key, (o.clone(), prepared));
        }
        self.prepared.get(&key)?.1.as_deref()
    }

    /// An object argument of `min_extent`, `trace`, `inside`.
    fn parse_object_arg(&mut self) -> PResult<Rc<crate::value::Obj>> {
        let t = self.peek_token()?;
        if let Tok::Ident(s) = t.tok {
            if Interner::keyword(s).is_none() {
                if let Some(Value::Object(o)) = self.lookup(s) {
                    let o = o.clone();
                    self.bump();
                    return Ok(o);
                }
            }
        }
        match self.parse_rvalue()? {
            Value::Object(o) => Ok(o),
            other => Err(self.err(
                t.span,
                format!("expected an object but found a {}", other.type_name()),
            )),
        }
    }

    /// A string built-in whose keyword was just consumed.
    pub(crate) fn string_builtin(&mut self, k: &str, span: Span) -> PResult<Option<Rc<str>>> {
        let s: String = match k {
            "concat" => {
                self.expect(Punct::LParen)?;
                let mut s = String::new();
                loop {
                    s.push_str(&self.parse_string()?);
                    if !self.eat(Punct::Comma)? {
                        break;
                    }
                }
                self.expect_close()?;
                s
            }
            "str" => {
                self.expect(Punct::LParen)?;
                let v = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let w = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let p = self.parse_full_float()?;
                self.expect_close()?;
                self.charge(formatted_len(w, p), span)?;
                format_float(v, w as i64, p as i64)
            }
            "vstr" => {
                self.expect(Punct::LParen)?;
                let n = self.parse_full_float()? as usize;
                self.expect(Punct::Comma)?;
                let v = self.parse_full()?;
                self.expect(Punct::Comma)?;
                let sep = self.parse_string()?;
                self.expect(Punct::Comma)?;
                let w = self.parse_full_float()?;
                self.expect(Punct::Comma)?;
                let p = self.parse_full_float()?;
                self.expect_close()?;
                let c = v.components(5);
                let n = n.clamp(1, 5);
                self.charge(formatted_len(w, p).saturating_mul(n as u64), span)?;
                let parts: Vec<String> = c[..n]
                    .iter()
                    .map(|x| format_float(*x, w as i64, p as i64))
                    .collect();
                parts.join(&sep)
            }
            "chr" => {
                let a = self.float_args()?;
                let c = a.first().copied().unwrap_or(0.0) as u32;
                char::from_u32(c).map(String::from).unwrap_or_default()
            }
            "substr" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect(Punct::Comma)?;
                let p = self.parse_full_float()? as i64;
                self.expect(Punct::Comma)?;
                let l = self.parse_full_float()? as i64;
                self.expect_close()?;
                let chars: Vec<char> = s.chars().collect();
                if p < 1 || l < 0 || (p - 1 + l) as usize > chars.len() {
                    return Err(self.err(
                        span.to(self.last_span()),
                        "substr() range is outside the string",
                    ));
                }
                chars[(p - 1) as usize..(p - 1 + l) as usize]
                    .iter()
                    .collect()
            }
            "strupr" | "strlwr" => {
                self.expect(Punct::LParen)?;
                let s = self.parse_string()?;
                self.expect_close()?;
                if k == "strupr" {
                    s.to_uppercase()
                } else {
                    s.to_lowercase()
                }
            }
            "datetime" => {
                self.expect(Punct::LParen)?;
                let t = self.parse_full_float()?;
                let fmt = if self.eat(Punct::Comma)? {
                    Some(self.parse_string()?)
                } else {
                    None
                };
                self.expect_close()?;
                datetime(t, fmt.as_deref())
            }
            _ => return Ok(None),
        };
        self.charge(s.len() as u64, span)?;
        Ok(Some(s.into()))
    }

    /// A `)` ending a string function: consumed without looking further
    /// (strings end directives like `#debug`).
    fn expect_close(&mut self) -> PResult<()> {
        self.expect(Punct::RParen).map(|_| ())
    }

    pub(crate) fn raw_next_pub(&mut self) -> PResult<crate::lexer::Token> {
        // `defined(X)` must not expand X (it may be a macro).
        if let Some(t) = self.take_cur() {
            return Ok(t);
        }
        self.raw_token()
    }
}

/// A bound on the bytes `format_float` writes for width `w` and precision
/// `p` (as parsed), charged to the memory budget before formatting, so that
/// `str(x, 1e18, 0)` is a located error rather than a failed allocation.
fn formatted_len(w: f64, p: f64) -> u64 {
    let digits = if p < 0.0 { 6.0 } else { p };
    (w.abs() as u64)
        .saturating_add(digits as u64)
        .saturating_add(340)
}

/// POV-Ray's `str(F, W, P)`: width `W` (negative pads with zeros), `P`
/// decimals (negative: as many as needed, up to 6 by default in C's %f).
pub fn format_float(v: f64, w: i64, p: i64) -> String {
    let prec = if p < 0 { 6 } else { p as usize };
    let s = format!("{v:.prec$}");
    let width = w.unsigned_abs() as usize;
    if s.len() >= width {
        return s;
    }
    if w < 0 {
        let (sign, digits) = if let Some(d) = s.strip_prefix('-') {
            ("-", d)
        } else {
            ("", s.as_str())
        };
        format!("{sign}{}{digits}", "0".repeat(width - s.len()))
    } else {
        format!("{}{s}", " ".repeat(width - s.len()))
    }
}

fn leading_float(s: &str) -> f64 {
    let t = s.trim_start();
    let mut end = 0;
    for (i, c) in t.char_indices() {
        if c.is_ascii_digit()
            || c == '.'
            || ((c == '-' || c == '+') && i == 0)
            || c == 'e'
            || c == 'E'
        {
            end = i + c.len_utf8();
        } else {
            break;
        }
    }
    (0..=end)
        .rev()
        .find_map(|e| t[..e].parse::<f64>().ok())
        .unwrap_or(0.0)
}

fn datetime(t: f64, fmt: Option<&str>) -> String {
    // Days since 2000-01-01 (POV-Ray's epoch for `now`).
    let secs = (t * 86400.0).round() as i64 + 946_684_800;
    let days = secs.div_euclid(86400);
    let rem = secs.rem_euclid(86400);
    let (y, m, d) = civil_from_days(days);
    let (hh, mm, ss) = (rem / 3600, rem / 60 % 60, rem % 60);
    let fmt = fmt.unwrap_or("%Y-%m-%d %H:%M:%SZ");
    let mut out = String::new();
    let mut it = fmt.chars();
    while let Some(c) = it.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        match it.next() {
            Some('Y') => out.push_str(&format!("{y:04}")),
            Some('m') => out.push_str(&format!("{m:02}")),
            Some('d') => out.push_str(&format!("{d:02}")),
            Some('H') => out.push_str(&format!("{hh:02}")),
            Some('M') => out.push_str(&format!("{mm:02}")),
            Some('S') => out.push_str(&format!("{ss:02}")),
            Some('%') => out.push('%'),
            Some(o) => {
                out.push('%');
                out.push(o);
            }
            None => out.push('%'),
        }
    }
    out
}

/// Gregorian date of a day count since 1970-01-01.
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// POV-Ray's `rotate <a, b, c>`: about x, then y, then z, in degrees.
pub fn rotation(r: DVec3) -> DAffine3 {
    let r = r * (std::f64::consts::PI / 180.0);
    let (sx, cx) = crate::math::sin_cos(r.x);
    let (sy, cy) = crate::math::sin_cos(r.y);
    let (sz, cz) = crate::math::sin_cos(r.z);
    // Columns of the rotations about x, y and z, each right-handed.
    let rx = DMat3::from_cols(DVec3::X, DVec3::new(0.0, cx, sx), DVec3::new(0.0, -sx, cx));
    let ry = DMat3::from_cols(DVec3::new(cy, 0.0, -sy), DVec3::Y, DVec3::new(sy, 0.0, cy));
    let rz = DMat3::from_cols(DVec3::new(cz, sz, 0.0), DVec3::new(-sz, cz, 0.0), DVec3::Z);
    DAffine3::from_mat3(rz * ry * rx)
}

/// Rotation by `deg` degrees about `axis`, in POV-Ray's sense (as
/// `vaxis_rotate` and `Axis_Rotate_Trans`).
pub fn axis_rotation(axis: DVec3, deg: f64) -> DAffine3 {
    let a = axis.normalize_or_zero();
    if a == DVec3::ZERO {
        return DAffine3::IDENTITY;
    }
    // Rodrigues' formula: cos I + sin [a]x + (1 - cos) a a^T.
    let (s, c) = crate::math::sin_cos(deg.to_radians());
    let k = 1.0 - c;
    let outer = |v: f64| a * (v * k);
    DAffine3::from_mat3(DMat3::from_cols(
        outer(a.x) + DVec3::new(c, a.z * s, -a.y * s),
        outer(a.y) + DVec3::new(-a.z * s, c, a.x * s),
        outer(a.z) + DVec3::new(a.y * s, -a.x * s, c),
    ))
}

/// Evaluates a spline at `t` as POV-Ray 3.7 does (measured with `povray`,
/// see docs/sdl.md "Splines"); the result has the largest vector size
/// among the points.
pub fn eval_spline(s: &Spline, t: f64) -> Num {
    let n = s.size();
    let c = s.eval(t);
    if n <= 1 {
        // POV-Ray keeps a float spline's values as 2-vectors <v, v>: `S(t)`
        // is a vector (`S(t).y` is v, `S(t) + <0,0,0>` is <v, v, 0>, and a
        // float context rejects it; measured).
        Num::Vec(2, [c[0], c[0], 0.0, 0.0, 0.0])
    } else {
        Num::Vec(n, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::value::SplineKind;

    #[test]
    fn rotations_match_glam() {
        let close = |a: DAffine3, b: DAffine3| {
            a.matrix3
                .to_cols_array()
                .iter()
                .zip(b.matrix3.to_cols_array())
                .all(|(x, y)| (x - y).abs() < 1e-15)
        };
        for r in [
            DVec3::new(30.0, 0.0, 0.0),
            DVec3::new(0.0, -45.0, 0.0),
            DVec3::new(0.0, 0.0, 90.0),
            DVec3::new(12.5, -70.0, 200.0),
        ] {
            let rad = r * (std::f64::consts::PI / 180.0);
            let want = DMat3::from_rotation_z(rad.z)
                * DMat3::from_rotation_y(rad.y)
                * DMat3::from_rotation_x(rad.x);
            assert!(close(rotation(r), DAffine3::from_mat3(want)), "rotate {r}");
        }
        for (axis, deg) in [
            (DVec3::X, 30.0),
            (DVec3::new(1.0, 2.0, -0.5), -75.0),
            (DVec3::new(0.0, 1.0, 1.0), 180.0),
        ] {
            let want = DMat3::from_axis_angle(axis.normalize(), f64::to_radians(deg));
            assert!(
                close(axis_rotation(axis, deg), DAffine3::from_mat3(want)),
                "axis {axis} {deg}"
            );
        }
        assert_eq!(axis_rotation(DVec3::ZERO, 30.0), DAffine3::IDENTITY);
    }

    #[test]
    fn str_formats_like_printf() {
        assert_eq!(format_float(1.23456, 0, 2), "1.23");
        assert_eq!(format_float(5.0, -4, 0), "0005");
        assert_eq!(format_float(5.0, 4, 0), "   5");
        assert_eq!(format_float(-5.0, -4, 0), "-005");
    }

    /// Values printed by POV-Ray 3.7 (`str(S(T).x, 0, 12)`) for the points
    /// t = 0 1 3 4 7 8, v = 0 1 4 2 5 3.
    #[test]
    fn splines_match_povray() {
        let ts = [0.0, 1.0, 3.0, 4.0, 7.0, 8.0];
        let vs = [0.0, 1.0, 4.0, 2.0, 5.0, 3.0];
        let make = |kind, n: usize| {
            Spline::new(
                kind,
                (0..n)
                    .map(|i| (ts[i], [vs[i], 0.0, 0.0, 0.0, 0.0], 2))
                    .collect(),
            )
        };
        let at = [-0.5, 1.25, 3.0, 4.75, 6.5, 8.25];
        let check = |s: &Spline, want: [f64; 6]| {
            for (t, w) in at.iter().zip(want) {
                let got = eval_spline(s, *t).components(5)[0];
                assert!((got - w).abs() < 1e-11, "{:?} at {t}: {got} != {w}", s.kind);
            }
        };
        check(
            &make(SplineKind::Linear, 6),
            [0.0, 1.375, 4.0, 2.75, 4.5, 3.0],
        );
        check(
            &make(SplineKind::Quadratic, 6),
            [0.0, 1.302083333333, 4.0, 1.484375, 3.5625, 3.0],
        );
        check(
            &make(SplineKind::Cubic, 6),
            [1.0, 1.375, 4.0, 2.328125, 4.916666666667, 5.0],
        );
        check(
            &make(SplineKind::Natural, 6),
            [
                0.0,
                1.486547167056,
                4.0,
                1.985105140187,
                4.928348909657,
                3.0,
            ],
        );
        check(
            &make(SplineKind::Natural, 3),
            [0.0, 1.306640625, 4.0, 4.0, 4.0, 4.0],
        );
        check(&make(SplineKind::Cubic, 2), [0.5; 6]);
    }

    #[test]
    fn rotate_z_takes_x_to_y() {
        let v = rotation(DVec3::new(0.0, 0.0, 90.0)).transform_vector3(DVec3::X);
        assert!((v - DVec3::Y).length() < 1e-12);
    }
}
