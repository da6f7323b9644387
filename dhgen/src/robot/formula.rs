//! The expressions a robot file may write in place of a number: `"a1"`, `"pi/2"`,
//! `"-L3 + 0.1"`, `"2*L"`, `"(a + b)^2"`.
//!
//! Grammar (usual precedence, `^` binds tightest and to the right):
//! `sum := product (("+" | "-") product)*`, `product := unary (("*" | "/") unary)*`,
//! `unary := ("-" | "+") unary | power`, `power := degrees ("^" unary)?`,
//! `degrees := atom ("deg" | "°")?`, `atom := number | name | "(" sum ")"`. Numbers are decimal
//! (`0.4318`, `1e-3`) and exact. `x deg` (or `x°`) is `x·π/180`: `"90 deg"` is exactly π/2.

use crate::diag::Diagnostic;
use crate::sym::num::{self, Rat};
use std::ops::Range;

/// A parsed expression, with the byte range of the robot file each node came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// What the node is.
    pub kind: FormulaKind,
    /// Where it was written.
    pub span: Range<usize>,
}

/// The nodes of a [`Formula`].
#[derive(Clone, Debug, PartialEq)]
pub enum FormulaKind {
    /// An exact number.
    Num(Rat),
    /// A name: `pi` or a parameter.
    Name(String),
    /// `-x`.
    Neg(Box<Formula>),
    /// `x op y`.
    Bin(Op, Box<Formula>, Box<Formula>),
    /// `x deg` or `x°`: `x` degrees, `x·π/180`.
    Deg(Box<Formula>),
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// How deeply expressions may nest before the parser gives up (no stack overflow on any input).
const MAX_DEPTH: usize = 64;

impl Formula {
    /// The number `k`, located at `span`.
    pub fn num(k: Rat, span: Range<usize>) -> Self {
        Self { kind: FormulaKind::Num(k), span }
    }

    /// Parses `text`, which starts at byte `base` of the robot file.
    ///
    /// # Errors
    /// A located diagnostic when `text` is not an expression.
    pub fn parse(text: &str, base: usize) -> Result<Formula, Diagnostic> {
        let tokens = lex(text, base)?;
        let end = base + text.len();
        let mut p = Parser { tokens, pos: 0, end, depth: 0 };
        if p.tokens.is_empty() {
            return Err(Diagnostic::new("empty expression", base..end.max(base + 1)));
        }
        let f = p.sum()?;
        if let Some(t) = p.tokens.get(p.pos) {
            return Err(Diagnostic::new(format!("unexpected `{}` after the expression", t.text), t.span.clone()));
        }
        Ok(f)
    }

    /// The value, given the values of the names (`pi` is built in). `None` for an unknown name;
    /// the result may be infinite or NaN (callers check).
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match &self.kind {
            FormulaKind::Num(k) => num::to_f64(k),
            FormulaKind::Name(n) if n == "pi" => std::f64::consts::PI,
            FormulaKind::Name(n) => lookup(n)?,
            FormulaKind::Neg(x) => -x.eval(lookup)?,
            FormulaKind::Deg(x) => x.eval(lookup)?.to_radians(),
            FormulaKind::Bin(op, a, b) => {
                let (a, b) = (a.eval(lookup)?, b.eval(lookup)?);
                match op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Pow => a.powf(b),
                }
            }
        })
    }

    /// Every name the expression uses, with its place.
    pub fn names(&self) -> Vec<(&str, Range<usize>)> {
        let mut out = Vec::new();
        self.collect_names(&mut out);
        out
    }

    fn collect_names<'a>(&'a self, out: &mut Vec<(&'a str, Range<usize>)>) {
        match &self.kind {
            FormulaKind::Num(_) => {}
            FormulaKind::Name(n) => out.push((n, self.span.clone())),
            FormulaKind::Neg(x) | FormulaKind::Deg(x) => x.collect_names(out),
            FormulaKind::Bin(_, a, b) => {
                a.collect_names(out);
                b.collect_names(out);
            }
        }
    }
}

#[derive(Debug, Clone)]
struct Token {
    kind: Tok,
    text: String,
    span: Range<usize>,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Rat),
    Name(String),
    Sym(char),
}

fn lex(text: &str, base: usize) -> Result<Vec<Token>, Diagnostic> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || c == b'.' {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.' || bytes[i] == b'_') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let lit = &text[start..i];
            let span = base + start..base + i;
            let value = num::parse_decimal(lit).ok_or_else(|| {
                Diagnostic::new(format!("`{lit}` is not a number that can be represented"), span.clone())
            })?;
            out.push(Token { kind: Tok::Num(value), text: lit.into(), span });
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let name = &text[start..i];
            out.push(Token { kind: Tok::Name(name.into()), text: name.into(), span: base + start..base + i });
            continue;
        }
        if text[start..].starts_with('°') {
            i += '°'.len_utf8();
            out.push(Token { kind: Tok::Sym('°'), text: "°".into(), span: base + start..base + i });
            continue;
        }
        if b"+-*/^()".contains(&c) {
            i += 1;
            out.push(Token { kind: Tok::Sym(c as char), text: (c as char).to_string(), span: base + start..base + i });
            continue;
        }
        let ch = text[start..].chars().next().unwrap_or('?');
        return Err(Diagnostic::new(
            format!("unexpected character `{ch}` in an expression"),
            base + start..base + start + ch.len_utf8(),
        )
        .with_help("expressions use numbers, parameter names, `pi`, `+ - * / ^`, parentheses and `deg`"));
    }
    Ok(out)
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    end: usize,
    depth: usize,
}

impl Parser {
    fn peek_sym(&self, c: char) -> bool {
        matches!(self.tokens.get(self.pos), Some(Token { kind: Tok::Sym(s), .. }) if *s == c)
    }

    fn enter(&mut self, span: Range<usize>) -> Result<(), Diagnostic> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Diagnostic::new(format!("expression nested more than {MAX_DEPTH} deep"), span));
        }
        Ok(())
    }

    fn here(&self) -> Range<usize> {
        self.tokens.get(self.pos).map_or(self.end..self.end + 1, |t| t.span.clone())
    }

    fn sum(&mut self) -> Result<Formula, Diagnostic> {
        self.enter(self.here())?;
        let mut lhs = self.product()?;
        loop {
            let op = if self.peek_sym('+') {
                Op::Add
            } else if self.peek_sym('-') {
                Op::Sub
            } else {
                break;
            };
            self.pos += 1;
            let rhs = self.product()?;
            lhs = bin(op, lhs, rhs);
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn product(&mut self) -> Result<Formula, Diagnostic> {
        let mut lhs = self.unary()?;
        loop {
            let op = if self.peek_sym('*') {
                Op::Mul
            } else if self.peek_sym('/') {
                Op::Div
            } else {
                break;
            };
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = bin(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Formula, Diagnostic> {
        let here = self.here();
        if self.peek_sym('-') || self.peek_sym('+') {
            let negative = self.peek_sym('-');
            self.pos += 1;
            self.enter(here.clone())?;
            let x = self.unary()?;
            self.depth -= 1;
            let span = here.start..x.span.end;
            return Ok(if negative { Formula { kind: FormulaKind::Neg(Box::new(x)), span } } else { x });
        }
        self.power()
    }

    fn power(&mut self) -> Result<Formula, Diagnostic> {
        let base = self.degrees()?;
        if self.peek_sym('^') {
            self.pos += 1;
            self.enter(self.here())?;
            let exp = self.unary()?;
            self.depth -= 1;
            return Ok(bin(Op::Pow, base, exp));
        }
        Ok(base)
    }

    /// An atom, in degrees when `deg` or `°` follows it.
    fn degrees(&mut self) -> Result<Formula, Diagnostic> {
        let x = self.atom()?;
        let unit = match self.tokens.get(self.pos) {
            Some(Token { kind: Tok::Name(n), span, .. }) if n == "deg" => span.clone(),
            Some(Token { kind: Tok::Sym('°'), span, .. }) => span.clone(),
            _ => return Ok(x),
        };
        self.pos += 1;
        let span = x.span.start..unit.end;
        Ok(Formula { kind: FormulaKind::Deg(Box::new(x)), span })
    }

    fn atom(&mut self) -> Result<Formula, Diagnostic> {
        let Some(t) = self.tokens.get(self.pos).cloned() else {
            return Err(Diagnostic::new("the expression ends too early", self.end.saturating_sub(1)..self.end));
        };
        self.pos += 1;
        match t.kind {
            Tok::Num(k) => Ok(Formula { kind: FormulaKind::Num(k), span: t.span }),
            Tok::Name(n) => Ok(Formula { kind: FormulaKind::Name(n), span: t.span }),
            Tok::Sym('(') => {
                let inner = self.sum()?;
                if !self.peek_sym(')') {
                    return Err(Diagnostic::new("this `(` is not closed", t.span.clone())
                        .with_help("add the `)` that closes it"));
                }
                let close = self.tokens[self.pos].span.end;
                self.pos += 1;
                Ok(Formula { kind: inner.kind, span: t.span.start..close })
            }
            Tok::Sym(c) => Err(Diagnostic::new(format!("expected a number or a name, found `{c}`"), t.span)),
        }
    }
}

fn bin(op: Op, a: Formula, b: Formula) -> Formula {
    let span = a.span.start..b.span.end;
    Formula { kind: FormulaKind::Bin(op, Box::new(a), Box::new(b)), span }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> f64 {
        Formula::parse(text, 0)
            .unwrap()
            .eval(&|n| match n {
                "L" => Some(2.0),
                "a1" => Some(0.3),
                _ => None,
            })
            .unwrap()
    }

    #[test]
    fn precedence_and_values() {
        assert_eq!(value("1 + 2*3"), 7.0);
        assert_eq!(value("-L"), -2.0);
        assert_eq!(value("2*L"), 4.0);
        assert_eq!(value("-2^2"), -4.0);
        assert_eq!(value("2^3^2"), 512.0);
        assert_eq!(value("(1 + 2) * 3"), 9.0);
        assert_eq!(value("pi/2"), std::f64::consts::FRAC_PI_2);
        assert_eq!(value("-a1 + 0.1"), -0.3 + 0.1);
        assert_eq!(value("1e-3"), 0.001);
    }

    #[test]
    fn degrees() {
        assert_eq!(value("90 deg"), std::f64::consts::FRAC_PI_2);
        assert_eq!(value("90°"), std::f64::consts::FRAC_PI_2);
        assert_eq!(value("-170 deg"), -170f64.to_radians());
        assert_eq!(value("45 deg + 45°"), std::f64::consts::FRAC_PI_2);
        assert_eq!(value("(L + 1) deg"), 3f64.to_radians());
        let f = Formula::parse("30°", 4).unwrap();
        assert!(matches!(f.kind, FormulaKind::Deg(_)), "{f:?}");
        assert_eq!(f.span, 4..4 + "30°".len());
        // A unit alone is not an expression.
        assert!(Formula::parse("°", 0).is_err());
    }

    #[test]
    fn errors_are_located() {
        let e = Formula::parse("ninety degrees", 10).unwrap_err();
        assert_eq!(e.span, Some(17..24));
        let e = Formula::parse("1 + ", 0).unwrap_err();
        assert!(e.message.contains("ends too early"), "{e:?}");
        let e = Formula::parse("(1 + 2", 0).unwrap_err();
        assert!(e.message.contains("this `(` is not closed"), "{e:?}");
        assert_eq!(e.span, Some(0..1));
        let e = Formula::parse("2 $ 3", 0).unwrap_err();
        assert_eq!(e.span, Some(2..3));
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        assert!(Formula::parse(&deep, 0).is_err());
        let deep = "-".repeat(500) + "1";
        assert!(Formula::parse(&deep, 0).is_err());
        assert!(Formula::parse("", 0).is_err());
        assert!(Formula::parse("1e999", 0).is_err());
    }
}
