//! Lexing: text into its `${…}` expressions, `$(…)` substitution arguments, `$$` escapes and
//! plain runs (xacro 2.1.1's `LEXER`), and an expression into tokens (a subset of Python's).

/// A piece of attribute or element text.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Chunk<'a> {
    /// Plain text, copied as is.
    Text(&'a str),
    /// The inside of `${…}`: an expression.
    Expr(&'a str),
    /// The inside of `$(…)`: a substitution argument such as `find pkg` or `arg name`.
    Extension(&'a str),
}

/// Splits `text` as xacro does: `$$…{` or `$$…(` drops one `$` (the escape), `${` runs to the
/// first `}` and `$(` to the first `)` (neither nests), and a `$` before anything else is
/// text. An unclosed `${` or `$(` is an error naming the rest of the text.
pub(super) fn chunks(text: &str) -> Result<Vec<Chunk<'_>>, String> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let bytes = rest.as_bytes();
        if bytes[0] != b'$' {
            let end = rest.find('$').unwrap_or(rest.len());
            out.push(Chunk::Text(&rest[..end]));
            rest = &rest[end..];
            continue;
        }
        let dollars = bytes.iter().take_while(|&&b| b == b'$').count();
        let next = bytes.get(dollars).copied();
        if dollars >= 2 && matches!(next, Some(b'{') | Some(b'(')) {
            out.push(Chunk::Text(&rest[1..=dollars]));
            rest = &rest[dollars + 1..];
        } else if dollars == 1 && next == Some(b'{') {
            let end = rest
                .find('}')
                .ok_or_else(|| format!("unclosed '${{' in '{}'", clip(rest)))?;
            out.push(Chunk::Expr(&rest[2..end]));
            rest = &rest[end + 1..];
        } else if dollars == 1 && next == Some(b'(') {
            let end = rest
                .find(')')
                .ok_or_else(|| format!("unclosed '$(' in '{}'", clip(rest)))?;
            out.push(Chunk::Extension(&rest[2..end]));
            rest = &rest[end + 1..];
        } else if dollars == 1 {
            // `$` followed by other characters, or alone at the end: text up to the next `$`.
            let end = rest[1..].find('$').map_or(rest.len(), |k| k + 1);
            out.push(Chunk::Text(&rest[..end]));
            rest = &rest[end..];
        } else {
            return Err(format!("invalid expression: '{}'", clip(rest)));
        }
    }
    Ok(out)
}

/// At most 60 characters of `s`, for messages.
pub(super) fn clip(s: &str) -> String {
    let mut c: String = s.chars().take(60).collect();
    if c.len() < s.len() {
        c.push('…');
    }
    c
}

/// A token of an expression.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Token {
    Int(i64),
    Float(f64),
    Str(String),
    Name(String),
    /// An operator or punctuation: `+ - * / // % ** ( ) [ ] , . < <= > >= == !=`.
    Op(&'static str),
}

const OPERATORS: [&str; 19] = [
    "**", "//", "<=", ">=", "==", "!=", "+", "-", "*", "/", "%", "(", ")", "[", "]", ",", ".", "<",
    ">",
];

/// Tokenises an expression. Numbers are Python's decimal literals (`2`, `0.5`, `.5`, `1e-3`);
/// strings are quoted with `'` or `"` with the escapes `\\ \' \" \n \t`; names are
/// identifiers (keywords such as `and`, `if`, `True` stay names for the parser).
pub(super) fn tokens(expr: &str) -> Result<Vec<Token>, String> {
    let chars: Vec<char> = expr.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let (token, next) = number(&chars, i)?;
            out.push(token);
            i = next;
        } else if c == '\'' || c == '"' {
            let (text, next) = string(&chars, i)?;
            out.push(Token::Str(text));
            i = next;
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token::Name(chars[start..i].iter().collect()));
        } else {
            let rest: String = chars[i..chars.len().min(i + 2)].iter().collect();
            let op = OPERATORS
                .iter()
                .find(|op| rest.starts_with(**op))
                .ok_or_else(|| format!("unsupported character '{c}' in expression"))?;
            out.push(Token::Op(op));
            i += op.chars().count();
        }
    }
    Ok(out)
}

/// A decimal number starting at `i`: an integer unless it has a point or an exponent.
fn number(chars: &[char], mut i: usize) -> Result<(Token, usize), String> {
    let start = i;
    let mut float = false;
    while i < chars.len() && chars[i].is_ascii_digit() {
        i += 1;
    }
    if i < chars.len() && chars[i] == '.' {
        float = true;
        i += 1;
        while i < chars.len() && chars[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
        let mut j = i + 1;
        if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
            j += 1;
        }
        if j < chars.len() && chars[j].is_ascii_digit() {
            float = true;
            i = j;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
        }
    }
    let text: String = chars[start..i].iter().collect();
    if i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
        return Err(format!("unsupported number literal '{text}{}'", chars[i]));
    }
    if float {
        text.parse::<f64>()
            .map(|v| (Token::Float(v), i))
            .map_err(|_| format!("malformed number '{text}'"))
    } else {
        text.parse::<i64>()
            .map(|v| (Token::Int(v), i))
            .map_err(|_| format!("integer literal '{}' is too large", clip(&text)))
    }
}

/// A quoted string starting at `i`.
fn string(chars: &[char], mut i: usize) -> Result<(String, usize), String> {
    let quote = chars[i];
    i += 1;
    let mut text = String::new();
    while i < chars.len() {
        match chars[i] {
            c if c == quote => return Ok((text, i + 1)),
            '\\' if i + 1 < chars.len() => {
                text.push(match chars[i + 1] {
                    'n' => '\n',
                    't' => '\t',
                    c @ ('\\' | '\'' | '"') => c,
                    c => return Err(format!("unsupported string escape '\\{c}'")),
                });
                i += 2;
            }
            c => {
                text.push(c);
                i += 1;
            }
        }
    }
    Err("unterminated string literal".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_follow_xacro() {
        assert_eq!(
            chunks("a${x}b$(arg y)$${z}$").unwrap(),
            vec![
                Chunk::Text("a"),
                Chunk::Expr("x"),
                Chunk::Text("b"),
                Chunk::Extension("arg y"),
                Chunk::Text("${"),
                Chunk::Text("z}"),
                Chunk::Text("$"),
            ]
        );
        assert!(chunks("${x").is_err());
    }

    #[test]
    fn tokens_of_an_expression() {
        assert_eq!(
            tokens("2**-1.5e1 // x").unwrap(),
            vec![
                Token::Int(2),
                Token::Op("**"),
                Token::Op("-"),
                Token::Float(15.0),
                Token::Op("//"),
                Token::Name("x".into()),
            ]
        );
    }
}
