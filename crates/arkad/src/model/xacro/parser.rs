//! The expressions inside `${…}`: a recursive-descent parser of the Python subset xacro
//! files use, with Python's precedence (The Python Language Reference, §6.17 "Operator
//! precedence"): `x if c else y`, `or`, `and`, `not`, comparisons (chained), `+ -`,
//! `* / // %`, unary `+ -`, `**`, then calls, attribute access, subscripts and atoms.
//! Bitwise operators, lambdas, comprehensions and dictionaries are not supported: they are
//! errors naming the token.

use super::lexer::{tokens, Token};

/// Deepest nesting of an expression tree: beyond it the text is refused, so that a hostile
/// `((((…` or `1+1+…+1` cannot exhaust the stack of the recursive evaluation.
pub(super) const MAX_EXPRESSION_DEPTH: usize = 100;

/// A binary arithmetic operator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    FloorDiv,
    Mod,
    Pow,
}

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    In,
    NotIn,
}

/// An expression tree.
#[derive(Debug, Clone)]
pub(super) enum Expr {
    Int(i64),
    Float(f64),
    Str(String),
    Bool(bool),
    None,
    Name(String),
    List(Vec<Expr>),
    Attr(Box<Expr>, String),
    Call(Box<Expr>, Vec<Expr>),
    Index(Box<Expr>, Box<Expr>),
    Neg(Box<Expr>),
    Pos(Box<Expr>),
    Not(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    Compare(Box<Expr>, Vec<(CmpOp, Expr)>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    IfElse(Box<Expr>, Box<Expr>, Box<Expr>),
}

/// Parses the text of one `${…}`.
pub(super) fn parse(text: &str) -> Result<Expr, String> {
    let tokens = tokens(text)?;
    if tokens.is_empty() {
        return Err("empty expression".to_string());
    }
    let mut p = Parser {
        tokens,
        pos: 0,
        depth: 0,
    };
    let e = p.conditional()?;
    match p.peek() {
        None => Ok(e),
        Some(t) => Err(format!("unexpected {} in expression", describe(t))),
    }
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    /// Current nesting, bounded by [`MAX_EXPRESSION_DEPTH`].
    depth: usize,
}

fn describe(t: &Token) -> String {
    match t {
        Token::Int(v) => format!("number {v}"),
        Token::Float(v) => format!("number {v}"),
        Token::Str(s) => format!("string '{s}'"),
        Token::Name(n) => format!("'{n}'"),
        Token::Op(o) => format!("'{o}'"),
    }
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }

    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Token::Op(o)) if *o == op)
    }

    fn is_name(&self, name: &str) -> bool {
        matches!(self.peek(), Some(Token::Name(n)) if n == name)
    }

    fn expect_op(&mut self, op: &str) -> Result<(), String> {
        if self.is_op(op) {
            self.pos += 1;
            Ok(())
        } else {
            Err(match self.peek() {
                Some(t) => format!("expected '{op}', found {}", describe(t)),
                None => format!("expected '{op}' at the end of the expression"),
            })
        }
    }

    /// Counts one level of nesting for the duration of `f`.
    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> Result<T, String>) -> Result<T, String> {
        self.depth += 1;
        if self.depth > MAX_EXPRESSION_DEPTH {
            return Err(format!(
                "expression nested deeper than {MAX_EXPRESSION_DEPTH} levels"
            ));
        }
        let r = f(self);
        self.depth -= 1;
        r
    }

    /// Every left-associative chain node also counts as a level: the tree's depth is what
    /// the evaluation recurses through.
    fn grow(&mut self, levels: &mut usize) -> Result<(), String> {
        *levels += 1;
        if self.depth + *levels > MAX_EXPRESSION_DEPTH {
            return Err(format!(
                "expression nested deeper than {MAX_EXPRESSION_DEPTH} levels"
            ));
        }
        Ok(())
    }

    fn conditional(&mut self) -> Result<Expr, String> {
        self.nested(|p| {
            let body = p.or()?;
            if p.is_name("if") {
                p.pos += 1;
                let cond = p.or()?;
                if !p.is_name("else") {
                    return Err("expected 'else' in a conditional expression".to_string());
                }
                p.pos += 1;
                let other = p.conditional()?;
                return Ok(Expr::IfElse(
                    Box::new(cond),
                    Box::new(body),
                    Box::new(other),
                ));
            }
            Ok(body)
        })
    }

    fn or(&mut self) -> Result<Expr, String> {
        let mut e = self.and()?;
        let mut levels = 0;
        while self.is_name("or") {
            self.pos += 1;
            self.grow(&mut levels)?;
            e = Expr::Or(Box::new(e), Box::new(self.and()?));
        }
        Ok(e)
    }

    fn and(&mut self) -> Result<Expr, String> {
        let mut e = self.not()?;
        let mut levels = 0;
        while self.is_name("and") {
            self.pos += 1;
            self.grow(&mut levels)?;
            e = Expr::And(Box::new(e), Box::new(self.not()?));
        }
        Ok(e)
    }

    fn not(&mut self) -> Result<Expr, String> {
        if self.is_name("not") {
            self.pos += 1;
            return self.nested(|p| Ok(Expr::Not(Box::new(p.not()?))));
        }
        self.comparison()
    }

    fn comparison(&mut self) -> Result<Expr, String> {
        let first = self.sum()?;
        let mut rest = Vec::new();
        loop {
            let op = match self.peek() {
                Some(Token::Op("<")) => CmpOp::Lt,
                Some(Token::Op("<=")) => CmpOp::Le,
                Some(Token::Op(">")) => CmpOp::Gt,
                Some(Token::Op(">=")) => CmpOp::Ge,
                Some(Token::Op("==")) => CmpOp::Eq,
                Some(Token::Op("!=")) => CmpOp::Ne,
                Some(Token::Name(n)) if n == "in" => CmpOp::In,
                Some(Token::Name(n)) if n == "not" => {
                    if !matches!(self.tokens.get(self.pos + 1), Some(Token::Name(m)) if m == "in") {
                        return Err("expected 'in' after 'not'".to_string());
                    }
                    self.pos += 1;
                    CmpOp::NotIn
                }
                Some(Token::Name(n)) if n == "is" => {
                    return Err("the operator 'is' is not supported".to_string())
                }
                _ => break,
            };
            self.pos += 1;
            rest.push((op, self.sum()?));
            if rest.len() > MAX_EXPRESSION_DEPTH {
                return Err("comparison chain too long".to_string());
            }
        }
        if rest.is_empty() {
            Ok(first)
        } else {
            Ok(Expr::Compare(Box::new(first), rest))
        }
    }

    fn sum(&mut self) -> Result<Expr, String> {
        let mut e = self.product()?;
        let mut levels = 0;
        loop {
            let op = if self.is_op("+") {
                BinOp::Add
            } else if self.is_op("-") {
                BinOp::Sub
            } else {
                break;
            };
            self.pos += 1;
            self.grow(&mut levels)?;
            e = Expr::Binary(op, Box::new(e), Box::new(self.product()?));
        }
        Ok(e)
    }

    fn product(&mut self) -> Result<Expr, String> {
        let mut e = self.unary()?;
        let mut levels = 0;
        loop {
            let op = match self.peek() {
                Some(Token::Op("*")) => BinOp::Mul,
                Some(Token::Op("/")) => BinOp::Div,
                Some(Token::Op("//")) => BinOp::FloorDiv,
                Some(Token::Op("%")) => BinOp::Mod,
                _ => break,
            };
            self.pos += 1;
            self.grow(&mut levels)?;
            e = Expr::Binary(op, Box::new(e), Box::new(self.unary()?));
        }
        Ok(e)
    }

    fn unary(&mut self) -> Result<Expr, String> {
        if self.is_op("-") {
            self.pos += 1;
            return self.nested(|p| Ok(Expr::Neg(Box::new(p.unary()?))));
        }
        if self.is_op("+") {
            self.pos += 1;
            return self.nested(|p| Ok(Expr::Pos(Box::new(p.unary()?))));
        }
        self.power()
    }

    /// `a ** b`: right-associative, binding tighter than a unary minus on its left
    /// (`-2**2` is −4) and looser than one on its right (`2**-1` is 0.5).
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.postfix()?;
        if self.is_op("**") {
            self.pos += 1;
            return self.nested(|p| {
                Ok(Expr::Binary(
                    BinOp::Pow,
                    Box::new(base),
                    Box::new(p.unary()?),
                ))
            });
        }
        Ok(base)
    }

    fn postfix(&mut self) -> Result<Expr, String> {
        let mut e = self.atom()?;
        let mut levels = 0;
        loop {
            if self.is_op(".") {
                self.pos += 1;
                let name = match self.peek() {
                    Some(Token::Name(n)) => n.clone(),
                    _ => return Err("expected a name after '.'".to_string()),
                };
                self.pos += 1;
                self.grow(&mut levels)?;
                e = Expr::Attr(Box::new(e), name);
            } else if self.is_op("(") {
                self.pos += 1;
                self.grow(&mut levels)?;
                let args = self.nested(|p| p.list_items(")"))?;
                e = Expr::Call(Box::new(e), args);
            } else if self.is_op("[") {
                self.pos += 1;
                self.grow(&mut levels)?;
                let index = self.nested(|p| p.conditional())?;
                self.expect_op("]")?;
                e = Expr::Index(Box::new(e), Box::new(index));
            } else {
                return Ok(e);
            }
        }
    }

    /// Comma-separated expressions up to `close` (a trailing comma allowed).
    fn list_items(&mut self, close: &str) -> Result<Vec<Expr>, String> {
        let mut items = Vec::new();
        while !self.is_op(close) {
            if matches!(self.peek(), Some(Token::Op("*")) | Some(Token::Op("**"))) {
                return Err("argument unpacking is not supported".to_string());
            }
            items.push(self.conditional()?);
            if !self.is_op(",") {
                break;
            }
            self.pos += 1;
        }
        self.expect_op(close)?;
        Ok(items)
    }

    fn atom(&mut self) -> Result<Expr, String> {
        let token = self
            .peek()
            .cloned()
            .ok_or_else(|| "the expression ends too early".to_string())?;
        self.pos += 1;
        Ok(match token {
            Token::Int(v) => Expr::Int(v),
            Token::Float(v) => Expr::Float(v),
            Token::Str(mut s) => {
                // Adjacent literals concatenate, as in Python.
                while let Some(Token::Str(t)) = self.peek() {
                    s.push_str(t);
                    self.pos += 1;
                }
                Expr::Str(s)
            }
            Token::Name(n) => match n.as_str() {
                "True" => Expr::Bool(true),
                "False" => Expr::Bool(false),
                "None" => Expr::None,
                "lambda" | "for" | "yield" | "await" | "import" | "is" | "if" | "else" | "and"
                | "or" | "in" => {
                    return Err(format!("unsupported Python construct '{n}' in expression"))
                }
                _ => Expr::Name(n),
            },
            Token::Op("(") => {
                let e = self.nested(|p| p.conditional())?;
                if self.is_op(",") {
                    return Err("tuples are not supported".to_string());
                }
                self.expect_op(")")?;
                e
            }
            Token::Op("[") => Expr::List(self.nested(|p| p.list_items("]"))?),
            t => return Err(format!("unexpected {} in expression", describe(&t))),
        })
    }
}
