//! The syntax tree of a script and its printer.
//!
//! Node kinds mirror BehaviorTree.CPP's `BT::Ast` (`operators.hpp`): literals, names,
//! unary/binary arithmetic, chained comparisons, the ternary `?:` and assignments.
//! Every node carries the byte range it was parsed from (for error messages); equality
//! ignores those ranges, so a printed-and-reparsed tree compares equal to the original.

use std::fmt::{self, Write as _};

/// A byte range `offset..offset + len` in the script source.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SourceRange {
    /// Byte offset of the first character.
    pub offset: usize,
    /// Length in bytes.
    pub len: usize,
}

impl SourceRange {
    /// The smallest range covering `self` and `other`.
    pub fn to(self, other: SourceRange) -> SourceRange {
        let end = (other.offset + other.len).max(self.offset + self.len);
        SourceRange {
            offset: self.offset,
            len: end - self.offset,
        }
    }
}

/// A prefix operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-x`
    Negate,
    /// `~x` (bitwise complement of an integer)
    Complement,
    /// `!x`
    Not,
}

impl UnaryOp {
    /// The operator's spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            UnaryOp::Negate => "-",
            UnaryOp::Complement => "~",
            UnaryOp::Not => "!",
        }
    }
}

/// An infix arithmetic, string, bitwise or logic operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    /// `+` (numbers add, two strings concatenate)
    Plus,
    /// `-`
    Minus,
    /// `*`
    Times,
    /// `/`
    Divide,
    /// `..` (string concatenation)
    Concat,
    /// `&` (integers only)
    BitAnd,
    /// `|` (integers only)
    BitOr,
    /// `^` (integers only)
    BitXor,
    /// `&&`
    And,
    /// `||`
    Or,
}

impl BinaryOp {
    /// The operator's spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Plus => "+",
            BinaryOp::Minus => "-",
            BinaryOp::Times => "*",
            BinaryOp::Divide => "/",
            BinaryOp::Concat => "..",
            BinaryOp::BitAnd => "&",
            BinaryOp::BitOr => "|",
            BinaryOp::BitXor => "^",
            BinaryOp::And => "&&",
            BinaryOp::Or => "||",
        }
    }

    /// The left binding power (`script_parser.cpp:leftBP`).
    pub fn binding_power(self) -> u8 {
        match self {
            BinaryOp::Times | BinaryOp::Divide => 18,
            BinaryOp::Plus | BinaryOp::Minus | BinaryOp::Concat => 16,
            BinaryOp::BitAnd => 14,
            BinaryOp::BitOr | BinaryOp::BitXor => 12,
            BinaryOp::And => 8,
            BinaryOp::Or => 6,
        }
    }
}

/// A comparison operator (comparisons chain: `1 < 2 < 3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompareOp {
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
    /// `<`
    Less,
    /// `>`
    Greater,
    /// `<=`
    LessEqual,
    /// `>=`
    GreaterEqual,
}

impl CompareOp {
    /// The operator's spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            CompareOp::Equal => "==",
            CompareOp::NotEqual => "!=",
            CompareOp::Less => "<",
            CompareOp::Greater => ">",
            CompareOp::LessEqual => "<=",
            CompareOp::GreaterEqual => ">=",
        }
    }
}

/// An assignment operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssignOp {
    /// `:=` (creates the entry when missing)
    Create,
    /// `=` (the entry must exist)
    Existing,
    /// `+=`
    Plus,
    /// `-=`
    Minus,
    /// `*=`
    Times,
    /// `/=`
    Divide,
}

impl AssignOp {
    /// The operator's spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            AssignOp::Create => ":=",
            AssignOp::Existing => "=",
            AssignOp::Plus => "+=",
            AssignOp::Minus => "-=",
            AssignOp::Times => "*=",
            AssignOp::Divide => "/=",
        }
    }
}

/// What an expression is.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// An integer literal (evaluates to an `int64`).
    Int(i64),
    /// A real literal (evaluates to a `double`); never negative or non-finite.
    Real(f64),
    /// `true` / `false` (evaluates to the `double` 1.0 / 0.0, as in BT.CPP).
    Bool(bool),
    /// A single-quoted string literal (cannot contain `'`).
    Str(String),
    /// A name: an enum name or a blackboard key (`@` prefix: the root blackboard).
    Name(String),
    /// A prefix operator applied to an operand.
    Unary(UnaryOp, Box<Expr>),
    /// A left-associative chain `first op1 e1 op2 e2 …` of infix operators that share one
    /// binding power (`1 + 2 - 3` is one chain, evaluated left to right). A chain is one
    /// node however long, so a long flat sum nests no deeper than `1 + 2`.
    Binary(Box<Expr>, Vec<(BinaryOp, Expr)>),
    /// A comparison chain `first op1 e1 op2 e2 …` (true when every link holds).
    Compare(Box<Expr>, Vec<(CompareOp, Expr)>),
    /// `condition ? then : otherwise`
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `target op value`; the parser accepts any target, evaluation requires a name
    /// (as BT.CPP: "Assignment left operand not a blackboard entry").
    Assign(AssignOp, Box<Expr>, Box<Expr>),
}

/// An expression with the source range it was parsed from.
#[derive(Debug, Clone)]
pub struct Expr {
    /// What the expression is.
    pub kind: ExprKind,
    /// Where it was parsed from (ignored by `==`).
    pub range: SourceRange,
}

impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind
    }
}

impl Expr {
    /// An expression without a source range (for building trees in code).
    pub fn new(kind: ExprKind) -> Expr {
        Expr {
            kind,
            range: SourceRange::default(),
        }
    }

    /// The binding power of the expression's outermost operator (atoms bind tightest).
    pub fn binding_power(&self) -> u8 {
        match &self.kind {
            ExprKind::Int(_)
            | ExprKind::Real(_)
            | ExprKind::Bool(_)
            | ExprKind::Str(_)
            | ExprKind::Name(_) => u8::MAX,
            ExprKind::Unary(..) => PREFIX_BP,
            ExprKind::Binary(_, rest) => rest.first().map_or(u8::MAX, |(op, _)| op.binding_power()),
            ExprKind::Compare(..) => COMPARISON_BP,
            ExprKind::Ternary(..) => TERNARY_BP,
            ExprKind::Assign(..) => ASSIGNMENT_BP,
        }
    }
}

/// Binding power of assignments.
pub(crate) const ASSIGNMENT_BP: u8 = 2;
/// Binding power of `?:`.
pub(crate) const TERNARY_BP: u8 = 4;
/// Binding power of comparisons.
pub(crate) const COMPARISON_BP: u8 = 10;
/// Binding power of prefix operators (tighter than any infix operator).
pub(crate) const PREFIX_BP: u8 = 20;

/// Writes `expr` so that the parser, called with minimum binding power `min_bp`, reads it
/// back as the same tree; parenthesises it when its own operator binds looser.
pub(crate) fn write_expr(out: &mut String, expr: &Expr, min_bp: u8) -> fmt::Result {
    let parenthesise = expr.binding_power() < min_bp;
    if parenthesise {
        out.push('(');
    }
    match &expr.kind {
        ExprKind::Int(i) => write!(out, "{i}")?,
        ExprKind::Real(r) => write!(out, "{r:?}")?,
        ExprKind::Bool(b) => write!(out, "{b}")?,
        ExprKind::Str(s) => write!(out, "'{s}'")?,
        ExprKind::Name(n) => out.push_str(n),
        ExprKind::Unary(op, operand) => {
            out.push_str(op.symbol());
            write_expr(out, operand, PREFIX_BP)?;
        }
        ExprKind::Binary(first, rest) => {
            // A first operand of the same binding power reads back as part of this chain,
            // which is what left associativity means (`(a + b) + c` is `a + b + c`).
            write_expr(out, first, expr.binding_power())?;
            for (op, operand) in rest {
                write!(out, " {} ", op.symbol())?;
                write_expr(out, operand, op.binding_power() + 1)?;
            }
        }
        ExprKind::Compare(first, rest) => {
            write_expr(out, first, COMPARISON_BP + 1)?;
            for (op, operand) in rest {
                write!(out, " {} ", op.symbol())?;
                write_expr(out, operand, COMPARISON_BP + 1)?;
            }
        }
        ExprKind::Ternary(condition, then, otherwise) => {
            // The condition is the left operand of `?`, which does not loop: a ternary or
            // an assignment there needs parentheses.
            write_expr(out, condition, TERNARY_BP + 1)?;
            out.push_str(" ? ");
            write_expr(out, then, 0)?;
            out.push_str(" : ");
            write_expr(out, otherwise, TERNARY_BP)?;
        }
        ExprKind::Assign(op, target, value) => {
            write_expr(out, target, TERNARY_BP + 1)?;
            write!(out, " {} ", op.symbol())?;
            write_expr(out, value, 0)?;
        }
    }
    if parenthesise {
        out.push(')');
    }
    Ok(())
}
