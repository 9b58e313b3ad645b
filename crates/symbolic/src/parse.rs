//! The parser: an expression string to a syntax tree whose names carry their byte spans.
//!
//! Grammar (lowest precedence first): `sum := product (('+' | '-') product)*`,
//! `product := unary (('*' | '/') unary)*`, `unary := ('-' | '+') unary | power`,
//! `power := atom (('^' | '**') unary)?` (right-associative, so `-x^2` is `-(x^2)` and
//! `2^-1` is allowed), `atom := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'`.
//! Numbers are decimal with an optional exponent (`1`, `0.5`, `.5`, `3e7`, `2.5E-3`); names are
//! `[A-Za-z_][A-Za-z0-9_]*`.

use crate::error::{ExprError, Span};

/// A binary operator of the syntax tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `a + b`
    Add,
    /// `a - b`
    Sub,
    /// `a * b`
    Mul,
    /// `a / b`
    Div,
    /// `a ^ b`
    Pow,
}

/// A parsed expression, before names are resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number literal.
    Num(f64),
    /// A name (a variable, parameter, definition or constant such as `pi`), with its span.
    Name(String, Span),
    /// A function call `name(args…)`, with the span of the function name.
    Call(String, Span, Vec<Ast>),
    /// Unary minus.
    Neg(Box<Ast>),
    /// A binary operation.
    Binary(BinOp, Box<Ast>, Box<Ast>),
}

impl Ast {
    /// Every name the expression refers to (not function names), with spans, in source order.
    pub fn names(&self) -> Vec<(&str, Span)> {
        let mut out = Vec::new();
        self.collect_names(&mut out);
        out
    }

    fn collect_names<'a>(&'a self, out: &mut Vec<(&'a str, Span)>) {
        match self {
            Ast::Num(_) => {}
            Ast::Name(n, s) => out.push((n, *s)),
            Ast::Call(_, _, args) => args.iter().for_each(|a| a.collect_names(out)),
            Ast::Neg(a) => a.collect_names(out),
            Ast::Binary(_, a, b) => {
                a.collect_names(out);
                b.collect_names(out);
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    Comma,
    Open,
    Close,
    End,
}

struct Lexer<'a> {
    src: &'a str,
    pos: usize,
}

impl Lexer<'_> {
    fn next(&mut self) -> Result<(Tok, Span), ExprError> {
        let bytes = self.src.as_bytes();
        while self.pos < bytes.len() && bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        let start = self.pos;
        let Some(&c) = bytes.get(start) else {
            return Ok((Tok::End, Span::new(start, 0)));
        };
        let one = |tok| Ok((tok, Span::new(start, 1)));
        self.pos += 1;
        match c {
            b'+' | b'-' | b'/' | b'^' => one(Tok::Op(c as char)),
            b'*' if bytes.get(start + 1) == Some(&b'*') => {
                self.pos += 1;
                Ok((Tok::Op('^'), Span::new(start, 2)))
            }
            b'*' => one(Tok::Op('*')),
            b',' => one(Tok::Comma),
            b'(' => one(Tok::Open),
            b')' => one(Tok::Close),
            b'0'..=b'9' | b'.' => {
                let digits = |p: &mut usize| {
                    while *p < bytes.len() && bytes[*p].is_ascii_digit() {
                        *p += 1;
                    }
                };
                let mut p = start;
                digits(&mut p);
                if bytes.get(p) == Some(&b'.') {
                    p += 1;
                    digits(&mut p);
                }
                if matches!(bytes.get(p), Some(b'e' | b'E')) {
                    let mut e = p + 1;
                    if matches!(bytes.get(e), Some(b'+' | b'-')) {
                        e += 1;
                    }
                    if bytes.get(e).is_some_and(u8::is_ascii_digit) {
                        digits(&mut e);
                        p = e;
                    }
                }
                self.pos = p;
                let text = &self.src[start..p];
                text.parse::<f64>()
                    .map(|v| (Tok::Num(v), Span::new(start, p - start)))
                    .map_err(|_| {
                        ExprError::syntax(
                            Span::new(start, p - start),
                            format!("`{text}` is not a number"),
                        )
                    })
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                let mut p = start + 1;
                while p < bytes.len() && (bytes[p].is_ascii_alphanumeric() || bytes[p] == b'_') {
                    p += 1;
                }
                self.pos = p;
                Ok((
                    Tok::Name(self.src[start..p].to_owned()),
                    Span::new(start, p - start),
                ))
            }
            _ => {
                let ch = self.src[start..].chars().next().unwrap_or('?');
                let len = ch.len_utf8();
                self.pos = start + len;
                Err(ExprError::syntax(
                    Span::new(start, len),
                    format!("unexpected character `{ch}`"),
                ))
            }
        }
    }
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    tok: Tok,
    span: Span,
}

/// Parses an expression string into its syntax tree; errors carry the offending token's span.
pub fn parse(src: &str) -> Result<Ast, ExprError> {
    let mut lexer = Lexer { src, pos: 0 };
    let (tok, span) = lexer.next()?;
    let mut p = Parser { lexer, tok, span };
    if p.tok == Tok::End {
        return Err(ExprError::syntax(p.span, "empty expression"));
    }
    let ast = p.sum()?;
    match p.tok {
        Tok::End => Ok(ast),
        Tok::Close => Err(ExprError::syntax(p.span, "unmatched `)`")),
        _ => Err(ExprError::syntax(
            p.span,
            "expected an operator or the end of the expression",
        )),
    }
}

impl Parser<'_> {
    fn bump(&mut self) -> Result<(), ExprError> {
        let (tok, span) = self.lexer.next()?;
        self.tok = tok;
        self.span = span;
        Ok(())
    }

    fn sum(&mut self) -> Result<Ast, ExprError> {
        let mut lhs = self.product()?;
        while let Tok::Op(c @ ('+' | '-')) = self.tok {
            self.bump()?;
            let rhs = self.product()?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            lhs = Ast::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn product(&mut self) -> Result<Ast, ExprError> {
        let mut lhs = self.unary()?;
        while let Tok::Op(c @ ('*' | '/')) = self.tok {
            self.bump()?;
            let rhs = self.unary()?;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            lhs = Ast::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Ast, ExprError> {
        match self.tok {
            Tok::Op('-') => {
                self.bump()?;
                Ok(Ast::Neg(Box::new(self.unary()?)))
            }
            Tok::Op('+') => {
                self.bump()?;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Ast, ExprError> {
        let base = self.atom()?;
        if self.tok == Tok::Op('^') {
            self.bump()?;
            let exp = self.unary()?;
            return Ok(Ast::Binary(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Ast, ExprError> {
        let span = self.span;
        match std::mem::replace(&mut self.tok, Tok::End) {
            Tok::Num(v) => {
                self.bump()?;
                Ok(Ast::Num(v))
            }
            Tok::Name(name) => {
                self.bump()?;
                if self.tok != Tok::Open {
                    return Ok(Ast::Name(name, span));
                }
                self.bump()?;
                let mut args = vec![self.sum()?];
                while self.tok == Tok::Comma {
                    self.bump()?;
                    args.push(self.sum()?);
                }
                self.expect_close("to close the argument list")?;
                Ok(Ast::Call(name, span, args))
            }
            Tok::Open => {
                self.bump()?;
                let inner = self.sum()?;
                self.expect_close("to match `(`")?;
                Ok(inner)
            }
            tok => {
                self.tok = tok;
                let what = match self.tok {
                    Tok::End => "expected a value, found the end of the expression",
                    Tok::Close => "expected a value, found `)`",
                    Tok::Comma => "expected a value, found `,`",
                    _ => "expected a value, found an operator",
                };
                Err(ExprError::syntax(span, what))
            }
        }
    }

    fn expect_close(&mut self, why: &str) -> Result<(), ExprError> {
        if self.tok == Tok::Close {
            self.bump()
        } else {
            Err(ExprError::syntax(self.span, format!("expected `)` {why}")))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_associativity() {
        let a = parse("-x^2 + 3*y/2").unwrap();
        let Ast::Binary(BinOp::Add, lhs, _) = a else {
            panic!("{a:?}")
        };
        assert!(matches!(*lhs, Ast::Neg(ref p) if matches!(**p, Ast::Binary(BinOp::Pow, ..))));
        assert_eq!(parse("2**3").unwrap(), parse("2^3").unwrap());
    }

    #[test]
    fn errors_point_at_the_token() {
        let e = parse("x + * y").unwrap_err();
        assert_eq!(e.span, Span::new(4, 1));
        let e = parse("sin(x").unwrap_err();
        assert_eq!(e.span, Span::new(5, 0));
        let e = parse("a $ b").unwrap_err();
        assert_eq!(e.span, Span::new(2, 1));
        let e = parse("(a) b").unwrap_err();
        assert_eq!(e.span, Span::new(4, 1));
        let e = parse("   ").unwrap_err();
        assert_eq!(e.span.len, 0);
    }

    #[test]
    fn numbers_and_names() {
        assert_eq!(parse("2.5e-3").unwrap(), Ast::Num(2.5e-3));
        assert_eq!(parse(".5").unwrap(), Ast::Num(0.5));
        let a = parse("q1_dot * m_e").unwrap();
        let names: Vec<_> = a
            .names()
            .into_iter()
            .map(|(n, s)| (n.to_owned(), s))
            .collect();
        assert_eq!(
            names,
            vec![
                ("q1_dot".to_owned(), Span::new(0, 6)),
                ("m_e".to_owned(), Span::new(9, 3))
            ]
        );
    }
}
