//! Expressions f(x, y) for height fields: parsed without recursion into postfix code and
//! evaluated with second-order jets (forward-mode automatic differentiation), so f, its first
//! and its second partial derivatives come from one pass, exact to rounding, in time and memory
//! linear in the expression's length — whatever its nesting depth or number of factors.
//!
//! Syntax: numbers (`2`, `0.5`, `.5`, `1e3`, `2.5E-4`), `x`, `y`, the constants `PI`/`π`,
//! `E`/`e`, `TAU`/`τ`, `+ - * / ^` with the usual precedence (`^` binds tightest and to the
//! right; a sign binds looser than `^`, so `-x^2` is −(x²) and `2^-1` is ½), parentheses, and
//! the functions `abs signum sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh floor
//! round ceil trunc fract exp sqrt cbrt ln log log2 log10` (`log` is `ln`) and `atan2(y, x)`,
//! `min(a, b)`, `max(a, b)`.

/// The longest expression accepted, characters: far beyond any hand-written surface (a
/// 40-term polynomial is under 1,000) while keeping each evaluation cheap.
pub const MAX_EXPR_CHARS: usize = 10_000;

/// Why a text is not an expression.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParseError {
    /// Longer than [`MAX_EXPR_CHARS`].
    #[error("is {len} characters long; at most {max} are allowed")]
    TooLong {
        /// Its length.
        len: usize,
        /// The limit.
        max: usize,
    },
    /// Nothing but blanks.
    #[error("is empty")]
    Empty,
    /// A syntax error at a character position (1-based).
    #[error("at character {at}: {what}")]
    Syntax {
        /// Position, 1-based.
        at: usize,
        /// What was wrong there.
        what: String,
    },
    /// A name that is neither x, y, a constant nor a function.
    #[error("uses the variable `{0}`; only x and y are allowed")]
    UnknownVariable(String),
    /// A name followed by `(` that is no function.
    #[error("uses the unknown function `{0}`")]
    UnknownFunction(String),
}

/// f and its partial derivatives up to second order at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    /// f.
    pub v: f64,
    /// ∂f/∂x.
    pub dx: f64,
    /// ∂f/∂y.
    pub dy: f64,
    /// ∂²f/∂x².
    pub dxx: f64,
    /// ∂²f/∂x∂y.
    pub dxy: f64,
    /// ∂²f/∂y².
    pub dyy: f64,
}

impl Jet {
    /// A constant.
    pub fn constant(v: f64) -> Jet {
        Jet {
            v,
            dx: 0.0,
            dy: 0.0,
            dxx: 0.0,
            dxy: 0.0,
            dyy: 0.0,
        }
    }

    fn is_constant(&self) -> bool {
        [self.dx, self.dy, self.dxx, self.dxy, self.dyy] == [0.0; 5]
    }

    /// g(self) from g, g' and g'' at self's value (the chain rule to second order).
    fn chain(self, g0: f64, g1: f64, g2: f64) -> Jet {
        Jet {
            v: g0,
            dx: g1 * self.dx,
            dy: g1 * self.dy,
            dxx: g2 * self.dx * self.dx + g1 * self.dxx,
            dxy: g2 * self.dx * self.dy + g1 * self.dxy,
            dyy: g2 * self.dy * self.dy + g1 * self.dyy,
        }
    }

    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            dx: self.dx + o.dx,
            dy: self.dy + o.dy,
            dxx: self.dxx + o.dxx,
            dxy: self.dxy + o.dxy,
            dyy: self.dyy + o.dyy,
        }
    }

    fn neg(self) -> Jet {
        self.chain(-self.v, -1.0, 0.0)
    }

    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            dx: self.dx * o.v + self.v * o.dx,
            dy: self.dy * o.v + self.v * o.dy,
            dxx: self.dxx * o.v + 2.0 * self.dx * o.dx + self.v * o.dxx,
            dxy: self.dxy * o.v + self.dx * o.dy + self.dy * o.dx + self.v * o.dxy,
            dyy: self.dyy * o.v + 2.0 * self.dy * o.dy + self.v * o.dyy,
        }
    }

    fn recip(self) -> Jet {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    fn pow(self, e: Jet) -> Jet {
        if !e.is_constant() {
            // a^b = exp(b ln a), defined for a > 0.
            return Func::Exp.apply(e.mul(Func::Ln.apply(self)));
        }
        let p = e.v;
        let a = self.v;
        // p·a^(p−1) and p(p−1)·a^(p−2), with the factor 0 winning over a 0^negative.
        let g1 = if p == 0.0 { 0.0 } else { p * a.powf(p - 1.0) };
        let g2 = if p == 0.0 || p == 1.0 {
            0.0
        } else {
            p * (p - 1.0) * a.powf(p - 2.0)
        };
        self.chain(a.powf(p), g1, g2)
    }
}

/// Functions of one argument, by their names in [`Func::NAMES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    Abs,
    Signum,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Floor,
    Round,
    Ceil,
    Trunc,
    Fract,
    Exp,
    Sqrt,
    Cbrt,
    Ln,
    Log2,
    Log10,
}

impl Func {
    const NAMES: [(&'static str, Func); 26] = [
        ("abs", Func::Abs),
        ("signum", Func::Signum),
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("asin", Func::Asin),
        ("acos", Func::Acos),
        ("atan", Func::Atan),
        ("sinh", Func::Sinh),
        ("cosh", Func::Cosh),
        ("tanh", Func::Tanh),
        ("asinh", Func::Asinh),
        ("acosh", Func::Acosh),
        ("atanh", Func::Atanh),
        ("floor", Func::Floor),
        ("round", Func::Round),
        ("ceil", Func::Ceil),
        ("trunc", Func::Trunc),
        ("fract", Func::Fract),
        ("exp", Func::Exp),
        ("sqrt", Func::Sqrt),
        ("cbrt", Func::Cbrt),
        ("ln", Func::Ln),
        ("log", Func::Ln),
        ("log2", Func::Log2),
        ("log10", Func::Log10),
    ];

    fn named(name: &str) -> Option<Func> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, f)| *f)
    }

    /// The function of a jet: its value, first and second derivative at `a.v` fed to the chain
    /// rule. Step functions have derivative 0 between their steps.
    fn apply(self, a: Jet) -> Jet {
        let t = a.v;
        let (g0, g1, g2) = match self {
            Func::Abs => (t.abs(), t.signum(), 0.0),
            Func::Signum => (t.signum(), 0.0, 0.0),
            Func::Floor => (t.floor(), 0.0, 0.0),
            Func::Round => (t.round(), 0.0, 0.0),
            Func::Ceil => (t.ceil(), 0.0, 0.0),
            Func::Trunc => (t.trunc(), 0.0, 0.0),
            Func::Fract => (t.fract(), 1.0, 0.0),
            Func::Sin => (t.sin(), t.cos(), -t.sin()),
            Func::Cos => (t.cos(), -t.sin(), -t.cos()),
            Func::Tan => {
                let v = t.tan();
                let s = 1.0 + v * v;
                (v, s, 2.0 * v * s)
            }
            Func::Asin => {
                let q = 1.0 - t * t;
                (t.asin(), 1.0 / q.sqrt(), t / (q * q.sqrt()))
            }
            Func::Acos => {
                let q = 1.0 - t * t;
                (t.acos(), -1.0 / q.sqrt(), -t / (q * q.sqrt()))
            }
            Func::Atan => {
                let q = 1.0 + t * t;
                (t.atan(), 1.0 / q, -2.0 * t / (q * q))
            }
            Func::Sinh => (t.sinh(), t.cosh(), t.sinh()),
            Func::Cosh => (t.cosh(), t.sinh(), t.cosh()),
            Func::Tanh => {
                let v = t.tanh();
                let s = 1.0 - v * v;
                (v, s, -2.0 * v * s)
            }
            Func::Asinh => {
                let q = t * t + 1.0;
                (t.asinh(), 1.0 / q.sqrt(), -t / (q * q.sqrt()))
            }
            Func::Acosh => {
                let q = t * t - 1.0;
                (t.acosh(), 1.0 / q.sqrt(), -t / (q * q.sqrt()))
            }
            Func::Atanh => {
                let q = 1.0 - t * t;
                (t.atanh(), 1.0 / q, 2.0 * t / (q * q))
            }
            Func::Exp => {
                let v = t.exp();
                (v, v, v)
            }
            Func::Sqrt => {
                let s = t.sqrt();
                (s, 0.5 / s, -0.25 / (s * t))
            }
            Func::Cbrt => {
                let c = t.cbrt();
                (c, 1.0 / (3.0 * c * c), -2.0 / (9.0 * c * c * c * c * c))
            }
            Func::Ln => (t.ln(), 1.0 / t, -1.0 / (t * t)),
            Func::Log2 => log_base(t, std::f64::consts::LN_2),
            Func::Log10 => log_base(t, std::f64::consts::LN_10),
        };
        a.chain(g0, g1, g2)
    }
}

/// log_b(t) and its derivatives, with ln b given.
fn log_base(t: f64, ln_b: f64) -> (f64, f64, f64) {
    (t.ln() / ln_b, 1.0 / (t * ln_b), -1.0 / (t * t * ln_b))
}

/// Functions of two arguments, written `name(a, b)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func2 {
    /// atan2(y, x): the angle of (x, y).
    Atan2,
    /// The smaller argument.
    Min,
    /// The larger argument.
    Max,
}

impl Func2 {
    fn named(name: &str) -> Option<Func2> {
        match name {
            "atan2" => Some(Func2::Atan2),
            "min" => Some(Func2::Min),
            "max" => Some(Func2::Max),
            _ => None,
        }
    }

    fn apply(self, a: Jet, b: Jet) -> Jet {
        match self {
            Func2::Min => {
                if b.v < a.v {
                    b
                } else {
                    a
                }
            }
            Func2::Max => {
                if b.v > a.v {
                    b
                } else {
                    a
                }
            }
            Func2::Atan2 => {
                // atan2(a, b) differs from atan(a/b) (or from −atan(b/a)) by a constant: take
                // the derivatives from the quotient whose denominator is the larger.
                let d = if b.v.abs() >= a.v.abs() {
                    Func::Atan.apply(a.mul(b.recip()))
                } else {
                    Func::Atan.apply(b.mul(a.recip())).neg()
                };
                Jet {
                    v: a.v.atan2(b.v),
                    ..d
                }
            }
        }
    }
}

/// One instruction of the postfix code.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Num(f64),
    X,
    Y,
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Call(Func),
    Call2(Func2),
}

/// A parsed expression in x and y.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    code: Vec<Op>,
    /// The deepest the evaluation stack gets.
    depth: usize,
}

impl Expr {
    /// Parses `text`.
    pub fn parse(text: &str) -> Result<Expr, ParseError> {
        let len = text.chars().count();
        if len > MAX_EXPR_CHARS {
            return Err(ParseError::TooLong {
                len,
                max: MAX_EXPR_CHARS,
            });
        }
        let tokens = tokenize(text)?;
        if tokens.is_empty() {
            return Err(ParseError::Empty);
        }
        let code = to_postfix(&tokens)?;
        let depth = stack_depth(&code);
        Ok(Expr { code, depth })
    }

    /// f and its derivatives at (x, y).
    pub fn eval(&self, x: f64, y: f64) -> Jet {
        let mut stack: Vec<Jet> = Vec::with_capacity(self.depth);
        for op in &self.code {
            let top = match *op {
                Op::Num(v) => Jet::constant(v),
                Op::X => Jet {
                    dx: 1.0,
                    ..Jet::constant(x)
                },
                Op::Y => Jet {
                    dy: 1.0,
                    ..Jet::constant(y)
                },
                Op::Neg => pop(&mut stack).neg(),
                Op::Call(f) => f.apply(pop(&mut stack)),
                Op::Add => pop2(&mut stack, Jet::add),
                Op::Sub => pop2(&mut stack, |a, b| a.add(b.neg())),
                Op::Mul => pop2(&mut stack, Jet::mul),
                Op::Div => pop2(&mut stack, |a, b| a.mul(b.recip())),
                Op::Pow => pop2(&mut stack, Jet::pow),
                Op::Call2(f) => pop2(&mut stack, |a, b| f.apply(a, b)),
            };
            stack.push(top);
        }
        pop(&mut stack)
    }
}

/// The top of a stack the parser has checked never to underflow.
fn pop(stack: &mut Vec<Jet>) -> Jet {
    stack.pop().unwrap_or(Jet::constant(f64::NAN))
}

/// `f(a, b)` of the two top entries, `b` the top.
fn pop2(stack: &mut Vec<Jet>, f: impl FnOnce(Jet, Jet) -> Jet) -> Jet {
    let b = pop(stack);
    let a = pop(stack);
    f(a, b)
}

/// The deepest the evaluation stack gets running `code`.
fn stack_depth(code: &[Op]) -> usize {
    let (mut depth, mut max) = (0usize, 0usize);
    for op in code {
        match op {
            Op::Num(_) | Op::X | Op::Y => depth += 1,
            Op::Neg | Op::Call(_) => {}
            _ => depth = depth.saturating_sub(1),
        }
        max = max.max(depth);
    }
    max
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Num(f64),
    Name(String),
    Op(char),
    Open,
    Close,
    Comma,
}

/// The tokens with their 1-based character positions.
fn tokenize(text: &str) -> Result<Vec<(usize, Token)>, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let at = i + 1;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let token = if c.is_ascii_digit() || c == '.' {
            let (value, end) = number(&chars, i)?;
            i = end;
            Token::Num(value)
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            Token::Name(chars[start..i].iter().collect())
        } else {
            i += 1;
            match c {
                '+' | '-' | '*' | '/' | '^' => Token::Op(c),
                '(' => Token::Open,
                ')' => Token::Close,
                ',' => Token::Comma,
                other => {
                    return Err(ParseError::Syntax {
                        at,
                        what: format!("unexpected character {other:?}"),
                    })
                }
            }
        };
        out.push((at, token));
    }
    Ok(out)
}

/// The number starting at `chars[start]`: digits, an optional fraction, an optional exponent.
fn number(chars: &[char], start: usize) -> Result<(f64, usize), ParseError> {
    let digits = |mut i: usize| {
        while i < chars.len() && chars[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = digits(start);
    if i < chars.len() && chars[i] == '.' {
        i = digits(i + 1);
    }
    if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
        let mut j = i + 1;
        if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
            j += 1;
        }
        // An exponent needs a digit; else the `e` is the next token (`2e` is 2 then e).
        if j < chars.len() && chars[j].is_ascii_digit() {
            i = digits(j);
        }
    }
    let text: String = chars[start..i].iter().collect();
    text.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .map(|v| (v, i))
        .ok_or_else(|| ParseError::Syntax {
            at: start + 1,
            what: format!("{text:?} is not a finite number"),
        })
}

/// An entry of the operator stack of the shunting-yard conversion.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pending {
    /// A binary operator or a sign.
    Op(Op),
    /// An opening parenthesis; `call` is the function it opens the arguments of, with the
    /// commas seen so far.
    Open { call: Option<Callee>, commas: usize },
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Callee {
    One(Func),
    Two(Func2),
}

/// (precedence, right-associative) of a pending operator.
fn precedence(op: Op) -> (u8, bool) {
    match op {
        Op::Add | Op::Sub => (1, false),
        Op::Mul | Op::Div => (2, false),
        // A sign binds looser than ^ (−x^2 = −(x²)) and tighter than * and /.
        Op::Neg => (3, true),
        Op::Pow => (4, true),
        _ => (0, false),
    }
}

/// The shunting-yard conversion to postfix, checking the syntax as it goes: `operand` says
/// whether a value (number, name, `(`, sign or function) is expected next.
fn to_postfix(tokens: &[(usize, Token)]) -> Result<Vec<Op>, ParseError> {
    let mut out = Vec::with_capacity(tokens.len());
    let mut pending: Vec<Pending> = Vec::new();
    let mut operand = true;
    let syntax = |at: usize, what: &str| ParseError::Syntax {
        at,
        what: what.to_string(),
    };
    for (k, (at, token)) in tokens.iter().enumerate() {
        let at = *at;
        match token {
            Token::Num(_) | Token::Name(_) if !operand => {
                return Err(syntax(at, "expected an operator or ')'"))
            }
            Token::Num(v) => {
                out.push(Op::Num(*v));
                operand = false;
            }
            Token::Name(name) => {
                let opens = matches!(tokens.get(k + 1), Some((_, Token::Open)));
                if opens {
                    let call = Func::named(name)
                        .map(Callee::One)
                        .or(Func2::named(name).map(Callee::Two))
                        .ok_or_else(|| ParseError::UnknownFunction(name.clone()))?;
                    pending.push(Pending::Open {
                        call: Some(call),
                        commas: 0,
                    });
                    // The `(` that follows is this call's: skip it by expecting it.
                    continue;
                }
                out.push(match name.as_str() {
                    "x" => Op::X,
                    "y" => Op::Y,
                    "PI" | "π" => Op::Num(std::f64::consts::PI),
                    "E" | "e" => Op::Num(std::f64::consts::E),
                    "TAU" | "τ" => Op::Num(std::f64::consts::TAU),
                    _ if Func::named(name).is_some() || Func2::named(name).is_some() => {
                        return Err(syntax(at, &format!("`{name}` needs its argument in ( )")))
                    }
                    _ => return Err(ParseError::UnknownVariable(name.clone())),
                });
                operand = false;
            }
            Token::Open => {
                let after_call = k > 0
                    && matches!(tokens[k - 1].1, Token::Name(ref n)
                        if Func::named(n).is_some() || Func2::named(n).is_some());
                if !operand {
                    return Err(syntax(at, "expected an operator before '('"));
                }
                if !after_call {
                    pending.push(Pending::Open {
                        call: None,
                        commas: 0,
                    });
                }
            }
            Token::Op(c) if operand => match c {
                '-' => pending.push(Pending::Op(Op::Neg)),
                '+' => {}
                _ => return Err(syntax(at, &format!("expected a value before '{c}'"))),
            },
            Token::Op(c) => {
                let op = match c {
                    '+' => Op::Add,
                    '-' => Op::Sub,
                    '*' => Op::Mul,
                    '/' => Op::Div,
                    _ => Op::Pow,
                };
                let (p, right) = precedence(op);
                while let Some(&Pending::Op(top)) = pending.last() {
                    let (q, _) = precedence(top);
                    if q > p || (q == p && !right) {
                        out.push(top);
                        pending.pop();
                    } else {
                        break;
                    }
                }
                pending.push(Pending::Op(op));
                operand = true;
            }
            Token::Comma | Token::Close if operand => {
                return Err(syntax(at, "expected a value"));
            }
            Token::Comma => {
                flush_operators(&mut pending, &mut out);
                match pending.last_mut() {
                    Some(Pending::Open {
                        call: Some(Callee::Two(_)),
                        commas,
                    }) if *commas == 0 => *commas += 1,
                    _ => return Err(syntax(at, "unexpected ','")),
                }
                operand = true;
            }
            Token::Close => {
                flush_operators(&mut pending, &mut out);
                match pending.pop() {
                    Some(Pending::Open { call, commas }) => match (call, commas) {
                        (None, 0) => {}
                        (Some(Callee::One(f)), 0) => out.push(Op::Call(f)),
                        (Some(Callee::Two(f)), 1) => out.push(Op::Call2(f)),
                        _ => return Err(syntax(at, "wrong number of arguments")),
                    },
                    _ => return Err(syntax(at, "unmatched ')'")),
                }
                // A sign before the parenthesis applies to it.
                operand = false;
            }
        }
    }
    let end = tokens.last().map_or(1, |(at, _)| at + 1);
    if operand {
        return Err(syntax(end, "the expression ends where a value is expected"));
    }
    while let Some(p) = pending.pop() {
        match p {
            Pending::Op(op) => out.push(op),
            Pending::Open { .. } => return Err(syntax(end, "missing ')'")),
        }
    }
    Ok(out)
}

/// Moves the pending operators down to the innermost `(` to the output.
fn flush_operators(pending: &mut Vec<Pending>, out: &mut Vec<Op>) {
    while let Some(&Pending::Op(op)) = pending.last() {
        out.push(op);
        pending.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(text: &str, x: f64, y: f64) -> Jet {
        Expr::parse(text).unwrap().eval(x, y)
    }

    fn near(a: f64, b: f64) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }

    #[test]
    fn precedence_and_associativity_follow_mathematics() {
        assert_eq!(f("1 + 2 * 3", 0.0, 0.0).v, 7.0);
        assert_eq!(f("2 ^ 3 ^ 2", 0.0, 0.0).v, 512.0);
        assert_eq!(f("-x^2", 3.0, 0.0).v, -9.0);
        assert_eq!(f("2^-1", 0.0, 0.0).v, 0.5);
        assert_eq!(f("8 / 4 / 2", 0.0, 0.0).v, 1.0);
        assert_eq!(f("10 - 4 - 3", 0.0, 0.0).v, 3.0);
        assert_eq!(f("-(x - 1) * 2", 3.0, 0.0).v, -4.0);
        assert_eq!(f("---1", 0.0, 0.0).v, -1.0);
        assert_eq!(f("1e3*x*y", 2.0, 3.0).v, 6000.0);
        assert_eq!(f("2.5E-1 + .5", 0.0, 0.0).v, 0.75);
        assert_eq!(f("max(x, y) - min(x, y)", 2.0, 5.0).v, 3.0);
        near(f("2*PI - TAU + e - E", 0.0, 0.0).v, 0.0);
    }

    #[test]
    fn derivatives_are_exact_for_a_polynomial() {
        // f = x³y² − 2xy + 5: f_x = 3x²y² − 2y, f_xx = 6xy², f_xy = 6x²y − 2, f_yy = 2x³.
        let (x, y) = (1.5, -0.7);
        let j = f("x^3*y^2 - 2*x*y + 5", x, y);
        near(j.v, x.powi(3) * y * y - 2.0 * x * y + 5.0);
        near(j.dx, 3.0 * x * x * y * y - 2.0 * y);
        near(j.dy, 2.0 * x.powi(3) * y - 2.0 * x);
        near(j.dxx, 6.0 * x * y * y);
        near(j.dxy, 6.0 * x * x * y - 2.0);
        near(j.dyy, 2.0 * x.powi(3));
    }

    /// Every function's jet against central differences of its value.
    #[test]
    fn every_function_matches_finite_differences() {
        let h = 1e-4;
        for (name, _) in Func::NAMES {
            if ["floor", "round", "ceil", "trunc", "signum"].contains(&name) {
                continue;
            }
            // Inside each function's domain (acosh needs more than 1).
            let offset = if name == "acosh" { 1.4 } else { 0.4 };
            let text = format!("{name}(0.3*x + 0.2*y*y + {offset})");
            let e = Expr::parse(&text).unwrap();
            let (x, y) = (0.6, 0.5);
            let v = |dx: f64, dy: f64| e.eval(x + dx, y + dy).v;
            let j = e.eval(x, y);
            let tol = |d: f64| 1e-6 * d.abs().max(1.0);
            let fx = (v(h, 0.0) - v(-h, 0.0)) / (2.0 * h);
            let fyy = (v(0.0, h) - 2.0 * v(0.0, 0.0) + v(0.0, -h)) / (h * h);
            let fxy = (v(h, h) - v(h, -h) - v(-h, h) + v(-h, -h)) / (4.0 * h * h);
            assert!((j.dx - fx).abs() < tol(fx), "{name} dx {} vs {fx}", j.dx);
            assert!(
                (j.dyy - fyy).abs() < 1e3 * tol(fyy),
                "{name} dyy {} vs {fyy}",
                j.dyy
            );
            assert!(
                (j.dxy - fxy).abs() < 1e3 * tol(fxy),
                "{name} dxy {} vs {fxy}",
                j.dxy
            );
        }
    }

    #[test]
    fn powers_with_variable_exponents_and_atan2() {
        let (x, y) = (1.3, 0.8);
        let j = f("x^y", x, y);
        near(j.v, x.powf(y));
        near(j.dy, x.powf(y) * x.ln());
        near(j.dx, y * x.powf(y - 1.0));
        let a = f("atan2(y, x)", -x, y);
        near(a.v, y.atan2(-x));
        let r2 = x * x + y * y;
        near(a.dx, -y / r2);
        near(a.dy, -x / r2);
        // x^2 at 0: no 0 · ∞.
        let z = f("x^2 + x^1 + x^0", 0.0, 0.0);
        assert_eq!((z.v, z.dx, z.dxx), (1.0, 1.0, 2.0));
    }

    #[test]
    fn deep_and_long_expressions_cost_linear_time_and_no_stack() {
        let product = vec!["x"; 60].join("*");
        let j = f(&product, 1.01, 0.0);
        near(j.dxx, 60.0 * 59.0 * 1.01f64.powi(58));
        let nested = format!("{}x{}", "sin(".repeat(1000), ")".repeat(1000));
        assert!(f(&nested, 0.1, 0.0).v.is_finite());
        let sum = vec!["x"; 4000].join("+");
        assert_eq!(f(&sum, 1.0, 0.0).dx, 4000.0);
        let too_long = vec!["x"; 6000].join("+");
        assert!(matches!(
            Expr::parse(&too_long),
            Err(ParseError::TooLong {
                len: 11999,
                max: MAX_EXPR_CHARS
            })
        ));
    }

    #[test]
    fn bad_texts_are_refused_with_a_position() {
        for (text, needle) in [
            ("x*+*y", "at character 4"),
            ("x*(y", "missing ')'"),
            ("x)", "unmatched ')'"),
            ("x y", "at character 3"),
            ("sin x", "needs its argument"),
            ("atan2(x)", "wrong number of arguments"),
            ("sin(x, y)", "unexpected ','"),
            ("x $ y", "unexpected character '$'"),
            ("1e999", "not a finite number"),
            ("x*", "ends where a value is expected"),
        ] {
            let err = Expr::parse(text).unwrap_err().to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
        assert_eq!(Expr::parse(" "), Err(ParseError::Empty));
        assert_eq!(
            Expr::parse("x*t"),
            Err(ParseError::UnknownVariable("t".into()))
        );
        assert_eq!(
            Expr::parse("foo(x)"),
            Err(ParseError::UnknownFunction("foo".into()))
        );
    }
}
