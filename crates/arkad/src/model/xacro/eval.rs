//! Values and the evaluation of expressions with Python's semantics, as xacro's `eval` gives
//! them: integers and floats (true division `/`, floor division `//`, a modulo with the sign
//! of the divisor, `**`), strings (`+` concatenates), booleans that count as integers, `and`
//! / `or` returning an operand, chained comparisons; the builtins xacro exposes (`min`, `max`,
//! `round`, `int`, `float`, `str`, `bool`, `len`; `python.abs`) and Python's `math` module, also
//! without the `math.` prefix as xacro allows (`pi`, `radians(90)`).
//!
//! Where Python would answer with a big integer or a huge string, the evaluation stops with an
//! error instead (integers are 64-bit; strings and lists are bounded by
//! [`MAX_VALUE_BYTES`]).

use std::fmt::Write as _;
use std::rc::Rc;

use super::parser::{BinOp, CmpOp, Expr};
use super::tree::Element;

/// Largest string or list an expression may build (16 MiB).
pub(super) const MAX_VALUE_BYTES: usize = 16 << 20;

/// A value of the symbol table or of an expression.
#[derive(Debug, Clone)]
pub(super) enum Value {
    Int(i64),
    Float(f64),
    Str(Rc<str>),
    Bool(bool),
    None,
    List(Rc<Vec<Value>>),
    /// A builtin function, by name.
    Builtin(&'static str),
    /// `math` or `python`: the builtin namespaces.
    Module(&'static str),
    /// A namespace of properties made by `<xacro:include ns="…">`: its symbol table.
    Namespace(usize),
    /// A block (a `*`/`**` macro argument or a block property): only `insert_block` uses it.
    Block(Rc<Element>),
}

/// What the evaluation asks of the symbol table.
pub(super) trait Resolver {
    /// The value of a name in the current scope (`Err` when undefined).
    fn name(&mut self, name: &str) -> Result<Value, String>;
    /// The value of `name` in namespace `table`.
    fn member(&mut self, table: usize, name: &str) -> Result<Value, String>;
    /// Counts one step of work against the budget of the whole expansion.
    fn tick(&mut self) -> Result<(), String>;
}

impl Value {
    /// Python's `str(value)`.
    pub(super) fn to_text(&self) -> String {
        match self {
            Value::Int(v) => v.to_string(),
            Value::Float(v) => float_repr(*v),
            Value::Str(s) => s.to_string(),
            Value::Bool(true) => "True".to_string(),
            Value::Bool(false) => "False".to_string(),
            Value::None => "None".to_string(),
            Value::List(items) => {
                let mut s = String::from("[");
                for (k, v) in items.iter().enumerate() {
                    if k > 0 {
                        s.push_str(", ");
                    }
                    match v {
                        Value::Str(t) => {
                            let _ = write!(s, "'{t}'");
                        }
                        other => s.push_str(&other.to_text()),
                    }
                }
                s.push(']');
                s
            }
            Value::Builtin(n) => format!("<built-in function {n}>"),
            Value::Module(n) => format!("<module '{n}'>"),
            Value::Namespace(_) => "<namespace>".to_string(),
            Value::Block(e) => format!("<block {}>", e.name),
        }
    }

    /// Python's truth value.
    pub(super) fn truthy(&self) -> bool {
        match self {
            Value::Int(v) => *v != 0,
            Value::Float(v) => *v != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::Bool(b) => *b,
            Value::None => false,
            Value::List(l) => !l.is_empty(),
            _ => true,
        }
    }

    fn type_name(&self) -> &'static str {
        match self {
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Str(_) => "str",
            Value::Bool(_) => "bool",
            Value::None => "NoneType",
            Value::List(_) => "list",
            Value::Builtin(_) => "builtin_function",
            Value::Module(_) => "module",
            Value::Namespace(_) => "namespace",
            Value::Block(_) => "block",
        }
    }

    /// The integer of an `int` or `bool`.
    fn as_int(&self) -> Option<i64> {
        match self {
            Value::Int(v) => Some(*v),
            Value::Bool(b) => Some(i64::from(*b)),
            _ => None,
        }
    }

    /// The float of a number.
    fn as_float(&self) -> Option<f64> {
        match self {
            Value::Float(v) => Some(*v),
            _ => self.as_int().map(|v| v as f64),
        }
    }
}

/// Python's `repr(float)`: the shortest digits that read back exactly, in positional notation
/// for decimal exponents −4 to 15 (`0.0001`, `1e+16`, `1e-05`), always with a point or an
/// exponent.
pub(super) fn float_repr(v: f64) -> String {
    if v.is_nan() {
        return "nan".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "-0.0" } else { "0.0" }.to_string();
    }
    // `{:e}` is the shortest round-trip digits: "d.ddde±x".
    let sci = format!("{:e}", v.abs());
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    let sign = if v < 0.0 { "-" } else { "" };
    if (-4..16).contains(&exponent) {
        let point = exponent + 1;
        let text = if point <= 0 {
            format!("0.{}{}", "0".repeat((-point) as usize), digits)
        } else if point as usize >= digits.len() {
            format!("{}{}.0", digits, "0".repeat(point as usize - digits.len()))
        } else {
            format!(
                "{}.{}",
                &digits[..point as usize],
                &digits[point as usize..]
            )
        };
        format!("{sign}{text}")
    } else {
        let m = if digits.len() > 1 {
            format!("{}.{}", &digits[..1], &digits[1..])
        } else {
            digits
        };
        let es = if exponent < 0 { '-' } else { '+' };
        format!("{sign}{m}e{es}{:02}", exponent.abs())
    }
}

/// Evaluates `e`.
pub(super) fn eval(e: &Expr, r: &mut dyn Resolver) -> Result<Value, String> {
    r.tick()?;
    Ok(match e {
        Expr::Int(v) => Value::Int(*v),
        Expr::Float(v) => Value::Float(*v),
        Expr::Str(s) => Value::Str(Rc::from(s.as_str())),
        Expr::Bool(b) => Value::Bool(*b),
        Expr::None => Value::None,
        Expr::Name(n) => r.name(n)?,
        Expr::List(items) => {
            let values = items
                .iter()
                .map(|i| eval(i, r))
                .collect::<Result<Vec<_>, _>>()?;
            Value::List(Rc::new(values))
        }
        Expr::Attr(base, name) => match eval(base, r)? {
            Value::Module(m) => module_member(m, name)?,
            Value::Namespace(t) => r.member(t, name)?,
            other => {
                return Err(format!(
                    "'{}' object has no attribute '{name}'",
                    other.type_name()
                ))
            }
        },
        Expr::Call(f, args) => {
            let f = eval(f, r)?;
            let args = args
                .iter()
                .map(|a| eval(a, r))
                .collect::<Result<Vec<_>, _>>()?;
            match f {
                Value::Builtin(name) => call(name, &args)?,
                other => return Err(format!("'{}' object is not callable", other.type_name())),
            }
        }
        Expr::Index(base, index) => {
            let base = eval(base, r)?;
            let index = eval(index, r)?;
            subscript(&base, &index)?
        }
        Expr::Neg(a) => match eval(a, r)? {
            Value::Float(v) => Value::Float(-v),
            v => match v.as_int() {
                Some(i) => Value::Int(i.checked_neg().ok_or("integer overflow")?),
                None => return Err(format!("bad operand type for unary -: '{}'", v.type_name())),
            },
        },
        Expr::Pos(a) => match eval(a, r)? {
            v @ Value::Float(_) => v,
            v => match v.as_int() {
                Some(i) => Value::Int(i),
                None => return Err(format!("bad operand type for unary +: '{}'", v.type_name())),
            },
        },
        Expr::Not(a) => Value::Bool(!eval(a, r)?.truthy()),
        Expr::Binary(op, a, b) => {
            let a = eval(a, r)?;
            let b = eval(b, r)?;
            binary(*op, &a, &b)?
        }
        Expr::Compare(first, rest) => {
            let mut left = eval(first, r)?;
            for (op, e) in rest {
                let right = eval(e, r)?;
                if !compare(*op, &left, &right)? {
                    return Ok(Value::Bool(false));
                }
                left = right;
            }
            Value::Bool(true)
        }
        Expr::And(a, b) => {
            let a = eval(a, r)?;
            if a.truthy() {
                eval(b, r)?
            } else {
                a
            }
        }
        Expr::Or(a, b) => {
            let a = eval(a, r)?;
            if a.truthy() {
                a
            } else {
                eval(b, r)?
            }
        }
        Expr::IfElse(c, a, b) => {
            if eval(c, r)?.truthy() {
                eval(a, r)?
            } else {
                eval(b, r)?
            }
        }
    })
}

fn type_error(op: &str, a: &Value, b: &Value) -> String {
    format!(
        "unsupported operand type(s) for {op}: '{}' and '{}'",
        a.type_name(),
        b.type_name()
    )
}

/// A float result, refusing NaN from finite operands (never a NaN in the robot).
fn float(v: f64, what: &str) -> Result<Value, String> {
    if v.is_nan() {
        Err(format!("{what}: result is not a number"))
    } else {
        Ok(Value::Float(v))
    }
}

fn repeat(items: usize, times: i64) -> Result<usize, String> {
    let n = usize::try_from(times.max(0)).unwrap_or(usize::MAX);
    match items.checked_mul(n) {
        Some(total) if total <= MAX_VALUE_BYTES => Ok(n),
        _ => Err(format!(
            "repetition result larger than {MAX_VALUE_BYTES} bytes"
        )),
    }
}

fn binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, String> {
    let symbol = match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::FloorDiv => "//",
        BinOp::Mod => "%",
        BinOp::Pow => "**",
    };
    // Sequences first: concatenation and repetition.
    match (op, a, b) {
        (BinOp::Add, Value::Str(x), Value::Str(y)) => {
            if x.len() + y.len() > MAX_VALUE_BYTES {
                return Err(format!("string longer than {MAX_VALUE_BYTES} bytes"));
            }
            return Ok(Value::Str(Rc::from(format!("{x}{y}").as_str())));
        }
        (BinOp::Add, Value::List(x), Value::List(y)) => {
            repeat(x.len() + y.len(), 1)?;
            let mut v = x.as_ref().clone();
            v.extend(y.iter().cloned());
            return Ok(Value::List(Rc::new(v)));
        }
        (BinOp::Mul, Value::Str(s), n) | (BinOp::Mul, n, Value::Str(s)) if n.as_int().is_some() => {
            let times = repeat(s.len(), n.as_int().unwrap_or(0))?;
            return Ok(Value::Str(Rc::from(s.repeat(times).as_str())));
        }
        (BinOp::Mul, Value::List(l), n) | (BinOp::Mul, n, Value::List(l))
            if n.as_int().is_some() =>
        {
            let times = repeat(l.len(), n.as_int().unwrap_or(0))?;
            let v: Vec<Value> = (0..times).flat_map(|_| l.iter().cloned()).collect();
            return Ok(Value::List(Rc::new(v)));
        }
        _ => {}
    }
    if let (Some(x), Some(y)) = (a.as_int(), b.as_int()) {
        return int_binary(op, x, y);
    }
    let (Some(x), Some(y)) = (a.as_float(), b.as_float()) else {
        return Err(type_error(symbol, a, b));
    };
    match op {
        BinOp::Add => float(x + y, "+"),
        BinOp::Sub => float(x - y, "-"),
        BinOp::Mul => float(x * y, "*"),
        BinOp::Div | BinOp::FloorDiv | BinOp::Mod if y == 0.0 => {
            Err("float division by zero".to_string())
        }
        BinOp::Div => float(x / y, "/"),
        BinOp::FloorDiv => float((x / y).floor(), "//"),
        BinOp::Mod => {
            let m = x % y;
            float(
                if m != 0.0 && (m < 0.0) != (y < 0.0) {
                    m + y
                } else {
                    m
                },
                "%",
            )
        }
        BinOp::Pow => {
            if x == 0.0 && y < 0.0 {
                return Err("0.0 cannot be raised to a negative power".to_string());
            }
            if x < 0.0 && y.fract() != 0.0 {
                return Err("a negative number raised to a fractional power is complex".to_string());
            }
            let v = x.powf(y);
            if v.is_infinite() && x.is_finite() && y.is_finite() {
                return Err("numerical result out of range".to_string());
            }
            float(v, "**")
        }
    }
}

fn int_binary(op: BinOp, x: i64, y: i64) -> Result<Value, String> {
    let overflow = || "integer overflow (arkad's integers are 64-bit)".to_string();
    Ok(match op {
        BinOp::Add => Value::Int(x.checked_add(y).ok_or_else(overflow)?),
        BinOp::Sub => Value::Int(x.checked_sub(y).ok_or_else(overflow)?),
        BinOp::Mul => Value::Int(x.checked_mul(y).ok_or_else(overflow)?),
        BinOp::Div if y == 0 => return Err("division by zero".to_string()),
        BinOp::Div => Value::Float(x as f64 / y as f64),
        BinOp::FloorDiv | BinOp::Mod if y == 0 => {
            return Err("integer division or modulo by zero".to_string())
        }
        BinOp::FloorDiv => Value::Int(
            x.checked_div_euclid(y)
                .map_or_else(|| Err(overflow()), |_| Ok(floor_div(x, y)))?,
        ),
        BinOp::Mod => Value::Int(x.checked_rem(y).map_or_else(
            || Err(overflow()),
            |m| {
                Ok(if m != 0 && (m < 0) != (y < 0) {
                    m + y
                } else {
                    m
                })
            },
        )?),
        BinOp::Pow if y < 0 => {
            if x == 0 {
                return Err("0.0 cannot be raised to a negative power".to_string());
            }
            Value::Float((x as f64).powf(y as f64))
        }
        BinOp::Pow => Value::Int(
            u32::try_from(y)
                .ok()
                .and_then(|e| x.checked_pow(e))
                .ok_or_else(overflow)?,
        ),
    })
}

/// Python's floor division of integers (rounding toward −∞).
fn floor_div(x: i64, y: i64) -> i64 {
    let q = x / y;
    if (x % y != 0) && ((x < 0) != (y < 0)) {
        q - 1
    } else {
        q
    }
}

fn compare(op: CmpOp, a: &Value, b: &Value) -> Result<bool, String> {
    if matches!(op, CmpOp::In | CmpOp::NotIn) {
        let found = match (a, b) {
            (Value::Str(x), Value::Str(y)) => y.contains(x.as_ref()),
            (x, Value::List(items)) => items.iter().any(|i| equal(x, i)),
            _ => {
                return Err(format!(
                    "argument of type '{}' is not iterable",
                    b.type_name()
                ))
            }
        };
        return Ok(found == (op == CmpOp::In));
    }
    if op == CmpOp::Eq {
        return Ok(equal(a, b));
    }
    if op == CmpOp::Ne {
        return Ok(!equal(a, b));
    }
    let ordering = match (a, b) {
        (Value::Str(x), Value::Str(y)) => x.cmp(y),
        _ => match (a.as_float(), b.as_float()) {
            (Some(x), Some(y)) => match x.partial_cmp(&y) {
                Some(o) => o,
                None => return Ok(false),
            },
            _ => {
                return Err(format!(
                    "'<' not supported between instances of '{}' and '{}'",
                    a.type_name(),
                    b.type_name()
                ))
            }
        },
    };
    Ok(match op {
        CmpOp::Lt => ordering.is_lt(),
        CmpOp::Le => ordering.is_le(),
        CmpOp::Gt => ordering.is_gt(),
        _ => ordering.is_ge(),
    })
}

fn equal(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Str(x), Value::Str(y)) => x == y,
        (Value::None, Value::None) => true,
        (Value::List(x), Value::List(y)) => {
            x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| equal(p, q))
        }
        _ => match (a.as_int(), b.as_int()) {
            (Some(x), Some(y)) => x == y,
            _ => match (a.as_float(), b.as_float()) {
                (Some(x), Some(y)) => x == y,
                _ => false,
            },
        },
    }
}

fn subscript(base: &Value, index: &Value) -> Result<Value, String> {
    let Some(i) = index.as_int() else {
        return Err(format!(
            "indices must be integers, not {}",
            index.type_name()
        ));
    };
    let pick = |len: usize| -> Result<usize, String> {
        let k = if i < 0 { len as i64 + i } else { i };
        usize::try_from(k)
            .ok()
            .filter(|&k| k < len)
            .ok_or_else(|| "index out of range".to_string())
    };
    match base {
        Value::List(items) => Ok(items[pick(items.len())?].clone()),
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            Ok(Value::Str(Rc::from(
                chars[pick(chars.len())?].to_string().as_str(),
            )))
        }
        other => Err(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

/// The builtin functions xacro 2.1.1 exposes by their bare names (`abs` only as
/// `python.abs`).
const BUILTINS: [&str; 8] = ["min", "max", "round", "int", "float", "str", "bool", "len"];

/// The members of the `python` namespace.
const PYTHON_BUILTINS: [&str; 9] = [
    "abs", "min", "max", "round", "int", "float", "str", "bool", "len",
];

const MATH_FUNCTIONS: [&str; 33] = [
    "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh",
    "acosh", "atanh", "exp", "expm1", "log", "log10", "log2", "log1p", "pow", "fabs", "floor",
    "ceil", "trunc", "fmod", "hypot", "degrees", "radians", "copysign", "isnan", "isinf",
    "isfinite",
];

/// A global name: the builtins, `math`, `python`, and the math module's members.
pub(super) fn global(name: &str) -> Option<Value> {
    if let Some(b) = BUILTINS.iter().find(|b| **b == name) {
        return Some(Value::Builtin(b));
    }
    match name {
        "math" => Some(Value::Module("math")),
        "python" => Some(Value::Module("python")),
        _ => module_member("math", name).ok(),
    }
}

fn module_member(module: &str, name: &str) -> Result<Value, String> {
    if module == "python" {
        return PYTHON_BUILTINS
            .iter()
            .find(|b| **b == name)
            .map(|b| Value::Builtin(b))
            .ok_or_else(|| format!("python.{name} is not supported by arkad's xacro"));
    }
    Ok(match name {
        "pi" => Value::Float(std::f64::consts::PI),
        "e" => Value::Float(std::f64::consts::E),
        "tau" => Value::Float(std::f64::consts::TAU),
        "inf" => Value::Float(f64::INFINITY),
        _ => match MATH_FUNCTIONS.iter().find(|f| **f == name) {
            Some(f) => Value::Builtin(f),
            None => return Err(format!("math.{name} is not supported by arkad's xacro")),
        },
    })
}

fn arity(name: &str, args: &[Value], n: usize) -> Result<(), String> {
    if args.len() == n {
        Ok(())
    } else {
        Err(format!(
            "{name}() takes {n} argument{}, got {}",
            if n == 1 { "" } else { "s" },
            args.len()
        ))
    }
}

fn number(name: &str, v: &Value) -> Result<f64, String> {
    v.as_float()
        .ok_or_else(|| format!("{name}(): must be a real number, not {}", v.type_name()))
}

/// A math function of one argument, refusing arguments outside its domain as Python does
/// ("math domain error").
fn unary_math(name: &str, x: f64) -> Result<Value, String> {
    let domain = || Err(format!("{name}(): math domain error"));
    let v = match name {
        "sqrt" if x < 0.0 => return domain(),
        "sqrt" => x.sqrt(),
        "sin" => x.sin(),
        "cos" => x.cos(),
        "tan" => x.tan(),
        "asin" | "acos" if !(-1.0..=1.0).contains(&x) => return domain(),
        "asin" => x.asin(),
        "acos" => x.acos(),
        "atan" => x.atan(),
        "sinh" => x.sinh(),
        "cosh" => x.cosh(),
        "tanh" => x.tanh(),
        "asinh" => x.asinh(),
        "acosh" if x < 1.0 => return domain(),
        "acosh" => x.acosh(),
        "atanh" if x.abs() >= 1.0 => return domain(),
        "atanh" => x.atanh(),
        "exp" => x.exp(),
        "expm1" => x.exp_m1(),
        "log" | "log10" | "log2" if x <= 0.0 => return domain(),
        "log" => x.ln(),
        "log10" => x.log10(),
        "log2" => x.log2(),
        "log1p" if x <= -1.0 => return domain(),
        "log1p" => x.ln_1p(),
        "fabs" => x.abs(),
        "degrees" => x.to_degrees(),
        "radians" => x.to_radians(),
        "isnan" => return Ok(Value::Bool(x.is_nan())),
        "isinf" => return Ok(Value::Bool(x.is_infinite())),
        "isfinite" => return Ok(Value::Bool(x.is_finite())),
        "floor" | "ceil" | "trunc" => {
            let r = match name {
                "floor" => x.floor(),
                "ceil" => x.ceil(),
                _ => x.trunc(),
            };
            return to_int(r, name);
        }
        _ => return Err(format!("{name}() takes 2 arguments, got 1")),
    };
    if (v.is_nan() || v.is_infinite()) && x.is_finite() {
        return Err(format!("{name}(): math range error"));
    }
    float(v, name)
}

fn to_int(v: f64, name: &str) -> Result<Value, String> {
    if !v.is_finite() {
        return Err(format!(
            "{name}(): cannot convert {} to an integer",
            float_repr(v)
        ));
    }
    if v.abs() >= 9.2e18 {
        return Err(format!(
            "{name}(): integer overflow (arkad's integers are 64-bit)"
        ));
    }
    Ok(Value::Int(v as i64))
}

/// Python's `round(x)`: halves to even.
fn round_half_even(x: f64) -> f64 {
    let r = x.round();
    if (x - x.trunc()).abs() == 0.5 {
        2.0 * (x / 2.0).round()
    } else {
        r
    }
}

fn call(name: &str, args: &[Value]) -> Result<Value, String> {
    match name {
        "abs" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Float(v) => Ok(Value::Float(v.abs())),
                v => v
                    .as_int()
                    .and_then(i64::checked_abs)
                    .map(Value::Int)
                    .ok_or_else(|| format!("bad operand type for abs(): '{}'", v.type_name())),
            }
        }
        "min" | "max" => {
            let items: Vec<Value> = match args {
                [Value::List(l)] => l.as_ref().clone(),
                _ => args.to_vec(),
            };
            let mut best = items
                .first()
                .cloned()
                .ok_or_else(|| format!("{name}() arg is an empty sequence"))?;
            for v in &items[1..] {
                let better = if name == "min" {
                    compare(CmpOp::Lt, v, &best)?
                } else {
                    compare(CmpOp::Gt, v, &best)?
                };
                if better {
                    best = v.clone();
                }
            }
            Ok(best)
        }
        "round" => match args {
            [x] => to_int(round_half_even(number(name, x)?), name),
            [x, n] => {
                let x = number(name, x)?;
                let n = n
                    .as_int()
                    .ok_or("round(): the number of digits must be an integer")?
                    .clamp(-400, 400);
                let k = 10f64.powi(n as i32);
                if !k.is_finite() || k == 0.0 {
                    return Ok(Value::Float(if n > 0 { x } else { 0.0 }));
                }
                // Decimal rounding through the shortest text, as Python rounds the exact value.
                let text = format!("{:.*}", n.max(0) as usize, x);
                let v = if n >= 0 {
                    text.parse::<f64>().unwrap_or(x)
                } else {
                    round_half_even(x / k) * k
                };
                float(v, name)
            }
            _ => Err(format!(
                "round() takes 1 or 2 arguments, got {}",
                args.len()
            )),
        },
        "int" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Float(v) => to_int(v.trunc(), name),
                Value::Str(s) => s
                    .trim()
                    .parse::<i64>()
                    .map(Value::Int)
                    .map_err(|_| format!("invalid literal for int() with base 10: '{s}'")),
                v => v.as_int().map(Value::Int).ok_or_else(|| {
                    format!("int() argument must be a number, not '{}'", v.type_name())
                }),
            }
        }
        "float" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Str(s) => parse_python_float(s)
                    .map(Value::Float)
                    .ok_or_else(|| format!("could not convert string to float: '{s}'")),
                v => v.as_float().map(Value::Float).ok_or_else(|| {
                    format!("float() argument must be a number, not '{}'", v.type_name())
                }),
            }
        }
        "str" => {
            arity(name, args, 1)?;
            Ok(Value::Str(Rc::from(args[0].to_text().as_str())))
        }
        "bool" => {
            arity(name, args, 1)?;
            Ok(Value::Bool(args[0].truthy()))
        }
        "len" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Str(s) => Ok(Value::Int(s.chars().count() as i64)),
                Value::List(l) => Ok(Value::Int(l.len() as i64)),
                v => Err(format!("object of type '{}' has no len()", v.type_name())),
            }
        }
        "log" if args.len() == 2 => {
            let x = number(name, &args[0])?;
            let b = number(name, &args[1])?;
            if x <= 0.0 || b <= 0.0 || b == 1.0 {
                return Err("log(): math domain error".to_string());
            }
            float(x.ln() / b.ln(), name)
        }
        "atan2" | "pow" | "fmod" | "hypot" | "copysign" => {
            arity(name, args, 2)?;
            let x = number(name, &args[0])?;
            let y = number(name, &args[1])?;
            let v = match name {
                "atan2" => x.atan2(y),
                "pow" => {
                    if (x == 0.0 && y < 0.0) || (x < 0.0 && y.fract() != 0.0 && y.is_finite()) {
                        return Err("pow(): math domain error".to_string());
                    }
                    x.powf(y)
                }
                "fmod" if y == 0.0 || x.is_infinite() => {
                    return Err("fmod(): math domain error".to_string())
                }
                "fmod" => x % y,
                "hypot" => x.hypot(y),
                _ => x.copysign(y),
            };
            if v.is_infinite() && x.is_finite() && y.is_finite() {
                return Err(format!("{name}(): math range error"));
            }
            float(v, name)
        }
        _ => {
            arity(name, args, 1)?;
            unary_math(name, number(name, &args[0])?)
        }
    }
}

/// Python's `float(text)`: surrounding whitespace, a sign, `inf`/`infinity`/`nan` in any case.
pub(super) fn parse_python_float(text: &str) -> Option<f64> {
    let t = text.trim();
    let lower = t.to_ascii_lowercase();
    let body = lower.trim_start_matches(['+', '-']);
    if matches!(body, "inf" | "infinity" | "nan") {
        return t.parse::<f64>().ok().or_else(|| {
            let v = if body == "nan" {
                f64::NAN
            } else {
                f64::INFINITY
            };
            Some(if lower.starts_with('-') { -v } else { v })
        });
    }
    // Rust also reads forms Python does not ("1." is fine in both; "e5" in neither).
    if t.is_empty() || t.contains('_') {
        return None;
    }
    t.parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::float_repr;

    #[test]
    fn floats_print_as_python_repr() {
        for (v, s) in [
            (1.0, "1.0"),
            (0.1, "0.1"),
            (246.0 / 255.0, "0.9647058823529412"),
            (1e16, "1e+16"),
            (1.5e-5, "1.5e-05"),
            (0.0001, "0.0001"),
            (-2.5, "-2.5"),
            (123456789012345.6, "123456789012345.6"),
            (1e22, "1e+22"),
        ] {
            assert_eq!(float_repr(v), s);
        }
    }
}
