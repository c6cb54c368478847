//! The small expression language of task nodes (locations, inputs, conditions, assignments).
//!
//! ```text
//! expr    := or
//! or      := and (("||" | "or") and)*
//! and     := not (("&&" | "and") not)*
//! not     := ("!" | "not") not | cmp
//! cmp     := add (("==" | "!=" | "<" | "<=" | ">" | ">=") add)?
//! add     := mul (("+" | "-") mul)*          + also concatenates text
//! mul     := unary (("*" | "/" | "%") unary)*
//! unary   := "-" unary | postfix
//! postfix := primary ("." ident)*            a.b reads property b of instance a
//! primary := number | 'text' | "text" | true | false | null | ident | ident "(" args ")"
//!          | "(" expr ")" | "[" exprs "]" | "{" 'key' ":" expr, ... "}"
//! ```
//! Identifiers are variables; instance ids are text (`'shipping'`). Values are JSON values.
//! `and`/`or`/`not` and conditions need true/false (no truthiness); `==` compares numbers
//! numerically; `+` adds numbers, concatenates text (when either side is text) and lists.
//!
//! Functions ([`FUNCTIONS`]; KB functions go through [`crate::KbView`]):
//! - `isa(x, 'Concept')`, `prop(x, 'Parent.property')` (= `x.property` for plain names),
//!   `has(x, 'property')`, `exists(x)`, `label(x)`, `instances_of('Concept')`
//! - `location_of(x)` — effective location, following carriers ([`crate::kb::location_of`])
//! - `nearest(concepts, from[, {'property': value}])` — nearest instance or null
//! - `fits(a, b)`, `fitting(concepts, b)` — compatibility through the KB's interfaces (Fig. 76)
//! - `len`, `contains`, `first`, `abs`, `min`, `max`, `text`, `default(x, fallback)`
//! - `context('worker_location')` — a value of the call's context ([`crate::RunOptions`])

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::fmt;

/// Functions known to the evaluator, with their arity (min, max).
pub const FUNCTIONS: &[(&str, usize, usize)] = &[
    ("isa", 2, 2),
    ("prop", 2, 2),
    ("has", 2, 2),
    ("location_of", 1, 1),
    ("nearest", 2, 3),
    ("instances_of", 1, 1),
    ("label", 1, 1),
    ("exists", 1, 1),
    ("len", 1, 1),
    ("contains", 2, 2),
    ("first", 1, 1),
    ("abs", 1, 1),
    ("min", 2, 2),
    ("max", 2, 2),
    ("text", 1, 1),
    ("fits", 2, 2),
    ("fitting", 2, 2),
    ("context", 1, 1),
    ("default", 2, 2),
];

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Expr {
    Lit(Value),
    Var(String),
    List(Vec<Expr>),
    Map(Vec<(String, Expr)>),
    Prop(Box<Expr>, String),
    Not(Box<Expr>),
    Neg(Box<Expr>),
    Bin(BinOp, Box<Expr>, Box<Expr>),
    Call(String, Vec<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BinOp {
    Or,
    And,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    Add,
    Sub,
    Mul,
    Div,
    Rem,
}

/// A syntax error with the byte offset where it was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    pub offset: usize,
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at character {}: {}", self.offset + 1, self.message)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Str(String),
    Ident(String),
    Sym(&'static str),
}

fn lex(src: &str) -> Result<Vec<(usize, Tok)>, ParseError> {
    let chars: Vec<(usize, char)> = src.char_indices().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let err = |offset: usize, message: String| ParseError { offset, message };
    while i < chars.len() {
        let (pos, c) = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() {
            let start = i;
            while i < chars.len() && (chars[i].1.is_ascii_digit() || chars[i].1 == '.') {
                i += 1;
            }
            let text: String = chars[start..i].iter().map(|(_, c)| *c).collect();
            let n = text
                .parse::<f64>()
                .map_err(|_| err(pos, format!("bad number `{text}`")))?;
            out.push((pos, Tok::Num(n)));
        } else if c == '\'' || c == '"' {
            let mut s = String::new();
            i += 1;
            loop {
                match chars.get(i) {
                    None => return Err(err(pos, "unterminated string".into())),
                    Some((_, '\\')) => {
                        if let Some((_, e)) = chars.get(i + 1) {
                            s.push(*e);
                        }
                        i += 2;
                    }
                    Some((_, q)) if *q == c => {
                        i += 1;
                        break;
                    }
                    Some((_, ch)) => {
                        s.push(*ch);
                        i += 1;
                    }
                }
            }
            out.push((pos, Tok::Str(s)));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].1.is_alphanumeric() || chars[i].1 == '_') {
                i += 1;
            }
            out.push((
                pos,
                Tok::Ident(chars[start..i].iter().map(|(_, c)| *c).collect()),
            ));
        } else {
            let two: String = chars[i..chars.len().min(i + 2)]
                .iter()
                .map(|(_, c)| *c)
                .collect();
            const TWO: &[&str] = &["==", "!=", "<=", ">=", "&&", "||"];
            const ONE: &[&str] = &[
                "<", ">", "+", "-", "*", "/", "%", "!", "(", ")", "[", "]", "{", "}", ",", ".", ":",
            ];
            if let Some(s) = TWO.iter().find(|s| **s == two) {
                out.push((pos, Tok::Sym(s)));
                i += 2;
            } else if let Some(s) = ONE.iter().find(|s| s.starts_with(c)) {
                out.push((pos, Tok::Sym(s)));
                i += 1;
            } else {
                return Err(err(pos, format!("unexpected character `{c}`")));
            }
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(usize, Tok)>,
    pos: usize,
    end: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|(_, t)| t)
    }
    fn offset(&self) -> usize {
        self.toks.get(self.pos).map(|(o, _)| *o).unwrap_or(self.end)
    }
    fn fail<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            offset: self.offset(),
            message: message.into(),
        })
    }
    fn eat_sym(&mut self, s: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Sym(x)) if *x == s) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn eat_word(&mut self, w: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Ident(x)) if x == w) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, s: &str) -> Result<(), ParseError> {
        if self.eat_sym(s) {
            Ok(())
        } else {
            self.fail(format!("expected `{s}`"))
        }
    }

    fn or(&mut self) -> Result<Expr, ParseError> {
        let mut l = self.and()?;
        while self.eat_sym("||") || self.eat_word("or") {
            l = Expr::Bin(BinOp::Or, Box::new(l), Box::new(self.and()?));
        }
        Ok(l)
    }
    fn and(&mut self) -> Result<Expr, ParseError> {
        let mut l = self.not()?;
        while self.eat_sym("&&") || self.eat_word("and") {
            l = Expr::Bin(BinOp::And, Box::new(l), Box::new(self.not()?));
        }
        Ok(l)
    }
    fn not(&mut self) -> Result<Expr, ParseError> {
        if self.eat_sym("!") || self.eat_word("not") {
            return Ok(Expr::Not(Box::new(self.not()?)));
        }
        self.cmp()
    }
    fn cmp(&mut self) -> Result<Expr, ParseError> {
        let l = self.add()?;
        let ops = [
            ("==", BinOp::Eq),
            ("!=", BinOp::Ne),
            ("<=", BinOp::Le),
            (">=", BinOp::Ge),
            ("<", BinOp::Lt),
            (">", BinOp::Gt),
        ];
        for (s, op) in ops {
            if self.eat_sym(s) {
                return Ok(Expr::Bin(op, Box::new(l), Box::new(self.add()?)));
            }
        }
        Ok(l)
    }
    fn add(&mut self) -> Result<Expr, ParseError> {
        let mut l = self.mul()?;
        loop {
            let op = if self.eat_sym("+") {
                BinOp::Add
            } else if self.eat_sym("-") {
                BinOp::Sub
            } else {
                return Ok(l);
            };
            l = Expr::Bin(op, Box::new(l), Box::new(self.mul()?));
        }
    }
    fn mul(&mut self) -> Result<Expr, ParseError> {
        let mut l = self.unary()?;
        loop {
            let op = if self.eat_sym("*") {
                BinOp::Mul
            } else if self.eat_sym("/") {
                BinOp::Div
            } else if self.eat_sym("%") {
                BinOp::Rem
            } else {
                return Ok(l);
            };
            l = Expr::Bin(op, Box::new(l), Box::new(self.unary()?));
        }
    }
    fn unary(&mut self) -> Result<Expr, ParseError> {
        if self.eat_sym("-") {
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        let mut e = self.primary()?;
        while self.eat_sym(".") {
            match self.peek().cloned() {
                Some(Tok::Ident(name)) => {
                    self.pos += 1;
                    e = Expr::Prop(Box::new(e), name);
                }
                _ => return self.fail("expected a property name after `.`"),
            }
        }
        Ok(e)
    }
    fn list(&mut self, close: &str) -> Result<Vec<Expr>, ParseError> {
        let mut items = Vec::new();
        if self.eat_sym(close) {
            return Ok(items);
        }
        loop {
            items.push(self.or()?);
            if self.eat_sym(close) {
                return Ok(items);
            }
            self.expect(",")?;
        }
    }
    fn primary(&mut self) -> Result<Expr, ParseError> {
        let Some(tok) = self.peek().cloned() else {
            return self.fail("unexpected end of expression");
        };
        self.pos += 1;
        match tok {
            Tok::Num(n) => Ok(Expr::Lit(number(n))),
            Tok::Str(s) => Ok(Expr::Lit(Value::String(s))),
            Tok::Ident(w) => match w.as_str() {
                "true" => Ok(Expr::Lit(Value::Bool(true))),
                "false" => Ok(Expr::Lit(Value::Bool(false))),
                "null" => Ok(Expr::Lit(Value::Null)),
                _ if self.eat_sym("(") => {
                    let Some((_, min, max)) = FUNCTIONS.iter().find(|(f, _, _)| *f == w) else {
                        self.pos -= 1;
                        return self.fail(format!("unknown function `{w}`"));
                    };
                    let args = self.list(")")?;
                    if args.len() < *min || args.len() > *max {
                        return self.fail(format!(
                            "`{w}` takes {} argument(s), got {}",
                            if min == max {
                                min.to_string()
                            } else {
                                format!("{min}–{max}")
                            },
                            args.len()
                        ));
                    }
                    Ok(Expr::Call(w, args))
                }
                _ => Ok(Expr::Var(w)),
            },
            Tok::Sym("(") => {
                let e = self.or()?;
                self.expect(")")?;
                Ok(e)
            }
            Tok::Sym("[") => Ok(Expr::List(self.list("]")?)),
            Tok::Sym("{") => {
                let mut entries = Vec::new();
                if self.eat_sym("}") {
                    return Ok(Expr::Map(entries));
                }
                loop {
                    let key = match self.peek().cloned() {
                        Some(Tok::Str(s)) | Some(Tok::Ident(s)) => s,
                        _ => return self.fail("expected a key"),
                    };
                    self.pos += 1;
                    self.expect(":")?;
                    entries.push((key, self.or()?));
                    if self.eat_sym("}") {
                        return Ok(Expr::Map(entries));
                    }
                    self.expect(",")?;
                }
            }
            Tok::Sym(s) => {
                self.pos -= 1;
                self.fail(format!("unexpected `{s}`"))
            }
        }
    }
}

/// A JSON number, integral when possible (so `1 + 1` prints as `2`).
pub fn number(n: f64) -> Value {
    if n.fract() == 0.0 && n.abs() < 9.0e15 {
        Value::from(n as i64)
    } else {
        serde_json::Number::from_f64(n)
            .map(Value::Number)
            .unwrap_or(Value::Null)
    }
}

/// Parsed expressions and texts by their source, per thread: a run evaluates the same few
/// sources over and over (every simulated path, every step of a loop). Bounded: it forgets
/// everything when full.
struct ParseCache {
    exprs: foldhash::HashMap<String, Result<std::sync::Arc<Expr>, ParseError>>,
    texts: foldhash::HashMap<String, Result<std::sync::Arc<Vec<Piece>>, ParseError>>,
}

const PARSE_CACHE_ENTRIES: usize = 4096;

thread_local! {
    static PARSED: std::cell::RefCell<ParseCache> = std::cell::RefCell::new(ParseCache {
        exprs: Default::default(),
        texts: Default::default(),
    });
}

fn remembered<T: Clone>(
    map: &mut foldhash::HashMap<String, T>,
    src: &str,
    make: impl FnOnce() -> T,
) -> T {
    if let Some(hit) = map.get(src) {
        return hit.clone();
    }
    if map.len() >= PARSE_CACHE_ENTRIES {
        map.clear();
    }
    let made = make();
    map.insert(src.to_string(), made.clone());
    made
}

/// [`parse`], remembered per thread.
pub fn parse_cached(src: &str) -> Result<std::sync::Arc<Expr>, ParseError> {
    PARSED.with(|c| {
        remembered(&mut c.borrow_mut().exprs, src, || {
            parse(src).map(std::sync::Arc::new)
        })
    })
}

/// [`parse_interpolated`], remembered per thread.
pub fn parse_interpolated_cached(text: &str) -> Result<std::sync::Arc<Vec<Piece>>, ParseError> {
    PARSED.with(|c| {
        remembered(&mut c.borrow_mut().texts, text, || {
            parse_interpolated(text).map(std::sync::Arc::new)
        })
    })
}

pub fn parse(src: &str) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser {
        toks,
        pos: 0,
        end: src.len(),
    };
    let e = p.or()?;
    if p.pos < p.toks.len() {
        return p.fail("unexpected text after the expression");
    }
    Ok(e)
}

impl Expr {
    /// The variables the expression reads, in order of appearance.
    pub fn vars(&self) -> Vec<String> {
        let mut out = Vec::new();
        self.collect_vars(&mut out);
        out
    }

    fn collect_vars(&self, out: &mut Vec<String>) {
        match self {
            Expr::Lit(_) => {}
            Expr::Var(v) => {
                if !out.contains(v) {
                    out.push(v.clone())
                }
            }
            Expr::List(xs) | Expr::Call(_, xs) => xs.iter().for_each(|x| x.collect_vars(out)),
            Expr::Map(kv) => kv.iter().for_each(|(_, x)| x.collect_vars(out)),
            Expr::Prop(x, _) | Expr::Not(x) | Expr::Neg(x) => x.collect_vars(out),
            Expr::Bin(_, a, b) => {
                a.collect_vars(out);
                b.collect_vars(out);
            }
        }
    }

    /// The variable name when the expression is just a variable (used for free-variable tracing).
    pub fn as_var(&self) -> Option<&str> {
        match self {
            Expr::Var(v) => Some(v),
            _ => None,
        }
    }
}

/// Splits a text with `{expr}` placeholders into literal and expression parts.
pub fn parse_interpolated(text: &str) -> Result<Vec<Piece>, ParseError> {
    let mut pieces = Vec::new();
    let mut rest = text;
    let mut base = 0;
    while let Some(open) = rest.find('{') {
        if open > 0 {
            pieces.push(Piece::Text(rest[..open].to_string()));
        }
        let Some(close) = rest[open..].find('}') else {
            return Err(ParseError {
                offset: base + open,
                message: "unclosed `{`".into(),
            });
        };
        let inner = &rest[open + 1..open + close];
        let e = parse(inner).map_err(|e| ParseError {
            offset: base + open + 1 + e.offset,
            message: e.message,
        })?;
        pieces.push(Piece::Expr(e));
        base += open + close + 1;
        rest = &rest[open + close + 1..];
    }
    if !rest.is_empty() {
        pieces.push(Piece::Text(rest.to_string()));
    }
    Ok(pieces)
}

/// A part of an interpolated text.
#[derive(Clone, Debug, PartialEq)]
pub enum Piece {
    Text(String),
    Expr(Expr),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_postfix() {
        let e = parse("a + 2 * b.size == 7 && !done").unwrap();
        let Expr::Bin(BinOp::And, l, r) = e else {
            panic!("and on top")
        };
        assert!(matches!(*r, Expr::Not(_)));
        let Expr::Bin(BinOp::Eq, sum, _) = *l else {
            panic!("eq below and")
        };
        let Expr::Bin(BinOp::Add, _, prod) = *sum else {
            panic!("add below eq")
        };
        let Expr::Bin(BinOp::Mul, _, p) = *prod else {
            panic!("mul below add")
        };
        assert_eq!(
            *p,
            Expr::Prop(Box::new(Expr::Var("b".into())), "size".into())
        );
    }

    #[test]
    fn collections_and_calls() {
        let e = parse("nearest(['Screw', 'Metal'], workbench, {'fits': target})").unwrap();
        assert_eq!(
            e.vars(),
            vec!["workbench".to_string(), "target".to_string()]
        );
    }

    #[test]
    fn errors_point_at_the_problem() {
        let e = parse("a + ").unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(parse("frobnicate(1)")
            .unwrap_err()
            .message
            .contains("unknown function"));
        assert!(parse("isa(x)").unwrap_err().message.contains("takes 2"));
        assert!(parse("'open").unwrap_err().message.contains("unterminated"));
        assert!(parse("a b").is_err());
        assert!(parse("a # b").is_err());
    }

    #[test]
    fn interpolation() {
        let p = parse_interpolated("Bringing {label(object)} to {destination}.").unwrap();
        assert_eq!(p.len(), 5);
        assert!(parse_interpolated("broken {").is_err());
        assert!(parse_interpolated("bad {1 +}").is_err());
    }
}
