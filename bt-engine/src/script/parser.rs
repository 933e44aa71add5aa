//! The Pratt parser: a port of BehaviorTree.CPP 4.10's `src/script_parser.cpp`
//! (`ScriptParser::parseAll/parseExpr/parsePrefix`), with its error messages.

use super::ScriptError;
use super::ast::{
    ASSIGNMENT_BP, AssignOp, BinaryOp, COMPARISON_BP, CompareOp, Expr, ExprKind, PREFIX_BP,
    SourceRange, TERNARY_BP, UnaryOp,
};
use super::lexer::{Token, TokenKind, tokenize};

/// Deepest nesting of prefix operators and parentheses accepted (BT.CPP has no limit and
/// overflows its stack; we report an error instead).
const MAX_DEPTH: usize = 512;

struct Parser<'src> {
    tokens: Vec<Token<'src>>,
    current: usize,
    depth: usize,
}

fn range_of(token: &Token<'_>) -> SourceRange {
    SourceRange {
        offset: token.offset,
        len: token.len,
    }
}

fn error_at(token: &Token<'_>, message: String) -> ScriptError {
    ScriptError {
        message,
        offset: token.offset,
        len: token.len,
    }
}

impl<'src> Parser<'src> {
    fn peek(&self) -> Token<'src> {
        // `tokenize` always ends with EndOfInput and `advance` never moves past it.
        self.tokens[self.current.min(self.tokens.len() - 1)]
    }

    fn advance(&mut self) -> Token<'src> {
        let token = self.peek();
        if token.kind != TokenKind::EndOfInput {
            self.current += 1;
        }
        token
    }

    fn at_end(&self) -> bool {
        self.peek().kind == TokenKind::EndOfInput
    }

    fn expect(&mut self, kind: TokenKind, what: &str) -> Result<Token<'src>, ScriptError> {
        let token = self.peek();
        if token.kind != kind {
            return Err(error_at(
                &token,
                format!(
                    "Parse error at position {}: {what} (got '{}')",
                    token.offset, token.text
                ),
            ));
        }
        Ok(self.advance())
    }

    fn parse_all(&mut self) -> Result<Vec<Expr>, ScriptError> {
        let mut statements = Vec::new();
        while !self.at_end() {
            statements.push(self.parse_expr(0)?);
            while self.peek().kind == TokenKind::Semicolon {
                self.advance();
            }
        }
        Ok(statements)
    }

    fn parse_prefix(&mut self) -> Result<Expr, ScriptError> {
        let token = self.peek();
        let unary = match token.kind {
            TokenKind::Minus => Some(UnaryOp::Negate),
            TokenKind::Tilde => Some(UnaryOp::Complement),
            TokenKind::Bang => Some(UnaryOp::Not),
            _ => None,
        };
        if let Some(op) = unary {
            self.advance();
            let operand = self.nested(|parser| parser.parse_expr(PREFIX_BP))?;
            let range = range_of(&token).to(operand.range);
            return Ok(Expr {
                kind: ExprKind::Unary(op, Box::new(operand)),
                range,
            });
        }
        let kind = match token.kind {
            TokenKind::LeftParen => {
                self.advance();
                let mut inner = self.nested(|parser| parser.parse_expr(0))?;
                let close = self.expect(TokenKind::RightParen, "expected ')'")?;
                inner.range = range_of(&token).to(range_of(&close));
                return Ok(inner);
            }
            TokenKind::Boolean => ExprKind::Bool(token.text == "true"),
            TokenKind::Integer => ExprKind::Int(parse_integer(token.text)),
            TokenKind::Real => match parse_real(token.text) {
                Some(value) => ExprKind::Real(value),
                None => {
                    // BT.CPP: `convertFromString<double>` (std::from_chars) throws on a value
                    // out of range; `ParseScript` reports it.
                    return Err(error_at(
                        &token,
                        format!("Can't convert string [{}] to double", token.text),
                    ));
                }
            },
            TokenKind::String => ExprKind::Str(token.text.to_string()),
            TokenKind::Identifier => ExprKind::Name(token.text.to_string()),
            TokenKind::Invalid => {
                return Err(error_at(
                    &token,
                    format!(
                        "Invalid token '{}' at position {}",
                        token.text, token.offset
                    ),
                ));
            }
            _ => {
                return Err(error_at(
                    &token,
                    format!(
                        "Expected operand at position {} (got '{}')",
                        token.offset, token.text
                    ),
                ));
            }
        };
        self.advance();
        Ok(Expr {
            kind,
            range: range_of(&token),
        })
    }

    /// Runs `parse` one nesting level deeper, failing beyond [`MAX_DEPTH`].
    fn nested(
        &mut self,
        parse: impl FnOnce(&mut Self) -> Result<Expr, ScriptError>,
    ) -> Result<Expr, ScriptError> {
        if self.depth >= MAX_DEPTH {
            let token = self.peek();
            return Err(error_at(
                &token,
                format!(
                    "Parse error at position {}: expression nested deeper than {MAX_DEPTH} levels",
                    token.offset
                ),
            ));
        }
        self.depth += 1;
        let result = parse(self);
        self.depth -= 1;
        result
    }

    fn parse_expr(&mut self, min_bp: u8) -> Result<Expr, ScriptError> {
        let left = self.parse_prefix()?;
        // Each node wrapped around `left` below makes the tree one level deeper: count it
        // in `depth` too, so that the syntax tree's depth (which evaluation and drop recurse
        // through) stays bounded. A run of operators of one binding power is one chain
        // node, so a flat `1 + 1 + …` adds one level, not one per term.
        let mut wraps: usize = 0;
        let result = self.parse_infix(left, min_bp, &mut wraps);
        self.depth -= wraps.min(self.depth);
        result
    }

    fn parse_infix(
        &mut self,
        mut left: Expr,
        min_bp: u8,
        wraps: &mut usize,
    ) -> Result<Expr, ScriptError> {
        let mut first = true;
        loop {
            let kind = self.peek().kind;
            let Some(lbp) = left_binding_power(kind) else {
                break;
            };
            if lbp < min_bp {
                break;
            }
            // The first node around `left` is this level's; each later one is a level more.
            if !first {
                self.deeper()?;
                *wraps += 1;
            }
            first = false;
            if let Some(op) = assignment_op(kind) {
                // Non-associative: parse once, then stop.
                self.advance();
                let value = self.nested(|parser| parser.parse_expr(0))?;
                let range = left.range.to(value.range);
                left = Expr {
                    kind: ExprKind::Assign(op, Box::new(left), Box::new(value)),
                    range,
                };
                break;
            }
            if kind == TokenKind::Question {
                self.advance();
                let then = self.nested(|parser| parser.parse_expr(0))?;
                self.expect(TokenKind::Colon, "expected ':' in ternary expression")?;
                let otherwise = self.nested(|parser| parser.parse_expr(TERNARY_BP))?;
                let range = left.range.to(otherwise.range);
                left = Expr {
                    kind: ExprKind::Ternary(Box::new(left), Box::new(then), Box::new(otherwise)),
                    range,
                };
                break;
            }
            if comparison_op(kind).is_some() {
                let mut rest = Vec::new();
                while let Some(op) = comparison_op(self.peek().kind) {
                    self.advance();
                    rest.push((
                        op,
                        self.nested(|parser| parser.parse_expr(COMPARISON_BP + 1))?,
                    ));
                }
                let range = rest
                    .last()
                    .map_or(left.range, |(_, last)| left.range.to(last.range));
                left = Expr {
                    kind: ExprKind::Compare(Box::new(left), rest),
                    range,
                };
                continue;
            }
            if binary_op(kind).is_none() {
                break;
            }
            // The whole run of operators of this binding power, as one chain; a
            // parenthesised chain of the same power on the left is continued
            // (`(a + b) + c` is `a + b + c`, as left associativity has it).
            let range = left.range;
            let (left_first, mut rest) = match left.kind {
                ExprKind::Binary(f, r)
                    if r.first().is_some_and(|(op, _)| op.binding_power() == lbp) =>
                {
                    (f, r)
                }
                kind => (Box::new(Expr { kind, range }), Vec::new()),
            };
            while let Some(op) = binary_op(self.peek().kind).filter(|op| op.binding_power() == lbp)
            {
                self.advance();
                rest.push((op, self.nested(|parser| parser.parse_expr(lbp + 1))?));
            }
            let range = rest.last().map_or(range, |(_, last)| range.to(last.range));
            left = Expr {
                kind: ExprKind::Binary(left_first, rest),
                range,
            };
        }
        Ok(left)
    }

    /// Counts one more level of tree depth, failing beyond [`MAX_DEPTH`].
    fn deeper(&mut self) -> Result<(), ScriptError> {
        if self.depth >= MAX_DEPTH {
            let token = self.peek();
            return Err(error_at(
                &token,
                format!(
                    "Parse error at position {}: expression nested deeper than {MAX_DEPTH} levels",
                    token.offset
                ),
            ));
        }
        self.depth += 1;
        Ok(())
    }
}

/// An integer literal's value. Like BT.CPP (`std::from_chars`, result ignored), a literal
/// that does not fit in an `int64` yields 0.
fn parse_integer(text: &str) -> i64 {
    let parsed = match text.get(..2) {
        Some("0x" | "0X") if text.len() > 2 => i64::from_str_radix(&text[2..], 16),
        _ => text.parse::<i64>(),
    };
    parsed.unwrap_or(0)
}

/// A real literal's value; `None` when it overflows to infinity or underflows to zero
/// (`std::from_chars` reports both as out of range).
pub(crate) fn parse_real(text: &str) -> Option<f64> {
    let value = text.parse::<f64>().ok()?;
    let mantissa = text.split(['e', 'E']).next().unwrap_or("");
    let nonzero_mantissa = mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b));
    (value.is_finite() && (value != 0.0 || !nonzero_mantissa)).then_some(value)
}

fn left_binding_power(kind: TokenKind) -> Option<u8> {
    if assignment_op(kind).is_some() {
        return Some(ASSIGNMENT_BP);
    }
    if kind == TokenKind::Question {
        return Some(TERNARY_BP);
    }
    if comparison_op(kind).is_some() {
        return Some(COMPARISON_BP);
    }
    binary_op(kind).map(BinaryOp::binding_power)
}

fn assignment_op(kind: TokenKind) -> Option<AssignOp> {
    Some(match kind {
        TokenKind::ColonEqual => AssignOp::Create,
        TokenKind::Equal => AssignOp::Existing,
        TokenKind::PlusEqual => AssignOp::Plus,
        TokenKind::MinusEqual => AssignOp::Minus,
        TokenKind::StarEqual => AssignOp::Times,
        TokenKind::SlashEqual => AssignOp::Divide,
        _ => return None,
    })
}

fn comparison_op(kind: TokenKind) -> Option<CompareOp> {
    Some(match kind {
        TokenKind::EqualEqual => CompareOp::Equal,
        TokenKind::BangEqual => CompareOp::NotEqual,
        TokenKind::Less => CompareOp::Less,
        TokenKind::Greater => CompareOp::Greater,
        TokenKind::LessEqual => CompareOp::LessEqual,
        TokenKind::GreaterEqual => CompareOp::GreaterEqual,
        _ => return None,
    })
}

fn binary_op(kind: TokenKind) -> Option<BinaryOp> {
    Some(match kind {
        TokenKind::Plus => BinaryOp::Plus,
        TokenKind::Minus => BinaryOp::Minus,
        TokenKind::Star => BinaryOp::Times,
        TokenKind::Slash => BinaryOp::Divide,
        TokenKind::DotDot => BinaryOp::Concat,
        TokenKind::Ampersand => BinaryOp::BitAnd,
        TokenKind::Pipe => BinaryOp::BitOr,
        TokenKind::Caret => BinaryOp::BitXor,
        TokenKind::AmpAmp => BinaryOp::And,
        TokenKind::PipePipe => BinaryOp::Or,
        _ => return None,
    })
}

/// Parses a whole script into its statements; an empty script is an error ("Empty Script").
pub(crate) fn parse_statements(source: &str) -> Result<Vec<Expr>, ScriptError> {
    let mut parser = Parser {
        tokens: tokenize(source),
        current: 0,
        depth: 0,
    };
    let statements = parser.parse_all()?;
    if statements.is_empty() {
        return Err(ScriptError {
            message: "Empty Script".to_string(),
            offset: 0,
            len: source.len(),
        });
    }
    Ok(statements)
}
