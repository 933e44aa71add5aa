//! BehaviorTree.CPP 4.10's script language (`Script`, `ScriptCondition`, `Precondition`,
//! `_skipIf`/`_onSuccess`/… attributes).
//!
//! A port of `src/script_tokenizer.cpp` (tokenizer), `src/script_parser.cpp` (Pratt parser)
//! and `include/behaviortree_cpp/scripting/operators.hpp` (evaluation), with their error
//! messages. [`Script::parse`] reports syntax errors at load time with a byte range;
//! [`Script::eval`] runs the statements against a [`ScriptEnv`] (the blackboard and the
//! enum table) and reports runtime errors.
//!
//! # Language
//! - Literals: integers (`42`, `0x2A`; an `int64`), reals (`3.14`, `3e-2`; a `double`),
//!   strings in single quotes (no escapes), `true`/`false`.
//! - Names `[A-Za-z_@][A-Za-z0-9_]*`: an enum name (evaluates to its number) or a
//!   blackboard key (a leading `@` is the root blackboard; the environment resolves it).
//! - Statements are separated by `;` (repeats allowed; BT.CPP also accepts statements
//!   separated by nothing: `a:=1 b:=2`); the value of a script is that of its last
//!   statement; an empty script is an error.
//! - Operators, loosest first: assignments `:= = += -= *= /=` (non-associative), `?:`,
//!   `||`, `&&`, comparisons `== != < > <= >=` (chainable: `1 < 2 < 3`), `| ^`, `&`,
//!   `+ - ..`, `* /`, prefix `- ! ~`.
//!
//! # Values (what BT.CPP's code does)
//! - Arithmetic (`+ - * /`, `-x`), bitwise operators, comparisons and logic all produce
//!   a [`Value::Double`]: `1 + 2` is `3.0`, `1 < 2` is `1.0`, `!x` is `1.0`/`0.0`.
//!   `true`/`false` are the doubles `1.0`/`0.0`; enum names evaluate to doubles.
//! - So `x := true` and `x := 1 < 2` store `Double(1.0)`; `x := 5` stores `Int(5)`;
//!   `x := 'a'..3` stores `Str("a3")` (`..` prints integers as `%lld` and doubles as `%f`:
//!   `'a'..(1+2)` is `"a3.000000"`). `1..2` (two numbers) is an *empty* value.
//! - Assigning to an entry that already has a value converts into its type (type lock):
//!   `b:=5; b*=2` leaves `Int(10)`; `b:=5; b/=2` fails (2.5 is not an integer);
//!   `s:='hi'; s=1` fails; `n:=1; n='7'` stores `Double(7.0)` (BT.CPP's `StringToDouble`,
//!   with `true`/`false` and enum names accepted; an entry a typed port declared parses the
//!   string into the port's type instead).
//! - A [`Value::Bool`] read from the blackboard is a number (0/1), as in BT.CPP.
//!
//! Runtime error messages are BT.CPP's inner messages; BT.CPP prefixes them with
//! `Error in script [<source>]\n` when a script node throws, which the caller may add.
//!
//! # Decisions where BT.CPP's behaviour cannot be, or is not, mirrored
//! - A string assigned to a numeric entry becomes a `double` (BT.CPP's `StringToDouble`, for
//!   entries created by scripts); for entries a typed port declared, the environment's `set`
//!   converts it into the port's type (BT.CPP's converter). A string assigned to a
//!   custom-typed entry is handed to [`ScriptEnv::set`] unchanged.
//! - A `Bool` entry (BT.CPP: an integer whose original type is `bool`) accepts numbers that
//!   are exactly 0 or 1; BT.CPP would store any integer and fail on a later read.
//! - `x := <expr>` on a missing `x`: BT.CPP creates an empty entry before evaluating the
//!   right side (so `x := x` reports an uninitialised operand — mirrored) and leaves it
//!   behind if the right side fails; here nothing is stored on failure.
//! - An assignment whose target is not a name (`3 = 2`) parses, as in BT.CPP, and fails
//!   when evaluated; [`Script::invalid_assignment_targets`] lets a loader reject it early.
//! - Integer literals beyond `int64` evaluate to 0 (BT.CPP ignores `from_chars`'s error);
//!   real literals out of `double`'s range are syntax errors (BT.CPP throws from the parser).
//! - Expressions nested deeper than 512 levels (parentheses, prefix operators, right
//!   operands, changes of precedence) are syntax errors (BT.CPP recurses without limit); a
//!   flat left-associative chain (`1 + 1 + …`) is one level however long. A non-ASCII character outside a string is one invalid token spanning
//!   the whole character (BT.CPP reports its first byte).
//! - Type names in messages are [`Value::type_name`]'s (`int`, `double`, `string`, `bool`,
//!   custom names) instead of demangled C++ names.
//! - [`Script::eval`] reports an empty final value as an error; [`Script::eval_maybe_empty`]
//!   returns it as `None`, as BT.CPP's `Script` node (which ignores the value) needs.

#![warn(missing_docs)]

mod ast;
mod eval;
mod lexer;
mod parser;

#[cfg(test)]
mod proptests;
#[cfg(test)]
mod tests;

pub use ast::{AssignOp, BinaryOp, CompareOp, Expr, ExprKind, SourceRange, UnaryOp};

use crate::value::Value;

/// A script error: a syntax error (from [`Script::parse`]) or a runtime error (from
/// [`Script::eval`]), with the byte range of the source it concerns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ScriptError {
    /// What went wrong (BT.CPP's message).
    pub message: String,
    /// Byte offset in the script source.
    pub offset: usize,
    /// Length in bytes of the offending part (0 at the end of the source).
    pub len: usize,
}

/// What a script reads and writes: the blackboard (as seen by the node running the
/// script) and the scripting enums.
pub trait ScriptEnv {
    /// The value of `key` (which may start with `@`); `None` when the entry is missing or
    /// was never written.
    fn get(&self, key: &str) -> Option<Value>;
    /// Whether the entry `key` exists (possibly without a value).
    fn exists(&self, key: &str) -> bool;
    /// Stores `value` into `key`. Called for `:=` always and for the other assignments
    /// only when [`ScriptEnv::exists`] holds; creating the entry is the caller's business.
    /// The value already has the entry's type when the entry had a value.
    fn set(&mut self, key: &str, value: Value) -> Result<(), String>;
    /// The number of a registered scripting enum name (`registerScriptingEnum`).
    fn enum_value(&self, name: &str) -> Option<i64>;
}

/// Whether a key is read or written by a script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyAccess {
    /// The name is read (it may also be an enum name; that is known only at run time).
    Read,
    /// The name is the target of an assignment.
    Write,
}

/// A blackboard key a script mentions (see [`Script::referenced_keys`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReferencedKey {
    /// The key as written (with its `@` prefix, if any).
    pub key: String,
    /// Whether it is read or written.
    pub access: KeyAccess,
    /// Where it is written in the source.
    pub range: SourceRange,
}

/// A parsed script: its statements and its source.
#[derive(Debug, Clone)]
pub struct Script {
    statements: Vec<Expr>,
    source: String,
}

impl PartialEq for Script {
    /// Scripts are equal when their syntax trees are (source text and ranges aside).
    fn eq(&self, other: &Self) -> bool {
        self.statements == other.statements
    }
}

impl Script {
    /// Parses a script (BT.CPP's `ParseScript`/`ValidateScript`): malformed numbers,
    /// unterminated strings, unknown characters, missing operands or parentheses and
    /// empty scripts are errors.
    pub fn parse(src: &str) -> Result<Script, ScriptError> {
        Ok(Script {
            statements: parser::parse_statements(src)?,
            source: src.to_string(),
        })
    }

    /// Runs the statements in order and returns the value of the last one. A last value
    /// that is empty (an entry without a value, or `1..2`) is an error here; use
    /// [`Script::eval_maybe_empty`] where BT.CPP ignores the result (the `Script` node).
    pub fn eval(&self, env: &mut dyn ScriptEnv) -> Result<Value, ScriptError> {
        match self.eval_maybe_empty(env)? {
            Some(value) => Ok(value),
            None => {
                let range = self.statements.last().map(|s| s.range).unwrap_or_default();
                Err(ScriptError {
                    message: "Any::cast failed because it is empty".to_string(),
                    offset: range.offset,
                    len: range.len,
                })
            }
        }
    }

    /// Runs the statements in order and returns the value of the last one, `None` when it
    /// is empty (BT.CPP's `ParseScriptAndExecute` returning an empty `Any`).
    pub fn eval_maybe_empty(&self, env: &mut dyn ScriptEnv) -> Result<Option<Value>, ScriptError> {
        let mut last = None;
        for statement in &self.statements {
            last = eval::evaluate(statement, env)?;
        }
        Ok(last)
    }

    /// A script made of `statements` (built in code); its source is their printed text.
    /// `None` when there are no statements (an empty script is an error).
    pub fn from_statements(statements: Vec<Expr>) -> Option<Script> {
        if statements.is_empty() {
            return None;
        }
        let mut script = Script {
            statements,
            source: String::new(),
        };
        script.source = script.to_source();
        Some(script)
    }

    /// The source the script was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The statements, in order.
    pub fn statements(&self) -> &[Expr] {
        &self.statements
    }

    /// Canonical text for the script: statements joined by `; `, operators spaced,
    /// parentheses only where needed. It parses back to an equal script.
    pub fn to_source(&self) -> String {
        let mut out = String::new();
        for (index, statement) in self.statements.iter().enumerate() {
            if index > 0 {
                out.push_str("; ");
            }
            // Writing into a String cannot fail.
            let _ = ast::write_expr(&mut out, statement, 0);
        }
        out
    }

    /// The ranges of assignment targets that are not names (`3 = 2`, `a + b := 1`): BT.CPP
    /// accepts them at load time and fails when they run.
    pub fn invalid_assignment_targets(&self) -> Vec<SourceRange> {
        let mut ranges = Vec::new();
        for statement in &self.statements {
            visit(statement, &mut |expr| {
                if let ExprKind::Assign(_, target, _) = &expr.kind
                    && !matches!(target.kind, ExprKind::Name(_))
                {
                    ranges.push(target.range);
                }
            });
        }
        ranges
    }

    /// The names the script reads and the keys it assigns, in source order (a name may be
    /// an enum name: that is known only at run time).
    pub fn referenced_keys(&self) -> Vec<ReferencedKey> {
        let mut keys = Vec::new();
        for statement in &self.statements {
            collect_keys(statement, &mut keys);
        }
        keys.sort_by_key(|k| k.range.offset);
        keys
    }
}

/// Calls `f` on `expr` and every expression inside it.
fn visit(expr: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(expr);
    match &expr.kind {
        ExprKind::Int(_)
        | ExprKind::Real(_)
        | ExprKind::Bool(_)
        | ExprKind::Str(_)
        | ExprKind::Name(_) => {}
        ExprKind::Unary(_, operand) => visit(operand, f),
        ExprKind::Assign(_, lhs, rhs) => {
            visit(lhs, f);
            visit(rhs, f);
        }
        ExprKind::Binary(first, rest) => {
            visit(first, f);
            for (_, operand) in rest {
                visit(operand, f);
            }
        }
        ExprKind::Compare(first, rest) => {
            visit(first, f);
            for (_, operand) in rest {
                visit(operand, f);
            }
        }
        ExprKind::Ternary(condition, then, otherwise) => {
            visit(condition, f);
            visit(then, f);
            visit(otherwise, f);
        }
    }
}

fn collect_keys(expr: &Expr, keys: &mut Vec<ReferencedKey>) {
    match &expr.kind {
        ExprKind::Int(_) | ExprKind::Real(_) | ExprKind::Bool(_) | ExprKind::Str(_) => {}
        ExprKind::Name(name) => keys.push(ReferencedKey {
            key: name.clone(),
            access: KeyAccess::Read,
            range: expr.range,
        }),
        ExprKind::Unary(_, operand) => collect_keys(operand, keys),
        ExprKind::Binary(first, rest) => {
            collect_keys(first, keys);
            for (_, operand) in rest {
                collect_keys(operand, keys);
            }
        }
        ExprKind::Compare(first, rest) => {
            collect_keys(first, keys);
            for (_, operand) in rest {
                collect_keys(operand, keys);
            }
        }
        ExprKind::Ternary(condition, then, otherwise) => {
            collect_keys(condition, keys);
            collect_keys(then, keys);
            collect_keys(otherwise, keys);
        }
        ExprKind::Assign(op, target, value) => {
            if let ExprKind::Name(name) = &target.kind {
                // Compound assignments read the entry as well.
                if !matches!(op, AssignOp::Create | AssignOp::Existing) {
                    keys.push(ReferencedKey {
                        key: name.clone(),
                        access: KeyAccess::Read,
                        range: target.range,
                    });
                }
                keys.push(ReferencedKey {
                    key: name.clone(),
                    access: KeyAccess::Write,
                    range: target.range,
                });
            } else {
                collect_keys(target, keys);
            }
            collect_keys(value, keys);
        }
    }
}

/// BT.CPP's `cast<bool>()` of a script result, as `ScriptCondition`, `Precondition` and
/// the `_skipIf`/`_successIf`/`_failureIf`/`_while` attributes use it: a double is true
/// when non-zero, an integer must be 0 or 1, a bool is itself; strings and custom values
/// do not convert (an error).
pub fn try_truthy(value: &Value) -> Result<bool, String> {
    eval::cast_bool(value)
}

/// [`try_truthy`] with the conversions that fail read as `false` (for callers that do
/// not report errors; prefer [`try_truthy`] to match BT.CPP, which throws).
pub fn truthy(value: &Value) -> bool {
    try_truthy(value).unwrap_or(false)
}

/// The port type of script-valued ports (`code`, `if`): any text, whose syntax the loader
/// checks with a precise span.
pub fn script_port_type() -> crate::port::PortType {
    crate::port::PortType::custom("script", |s| Ok(Value::str(s)))
}

/// A script read from a port, re-parsed only when the port's text changes (BT.CPP's
/// `loadExecutor`).
#[derive(Debug, Default, Clone)]
pub struct CachedScript {
    script: Option<Script>,
}

impl CachedScript {
    /// Reads the script in `port` of the node being ticked and evaluates it; `None` when its
    /// value is empty. Syntax errors and runtime errors are node errors naming the code.
    pub fn run(
        &mut self,
        ctx: &mut crate::tree::Ctx<'_>,
        port: &str,
    ) -> Result<Option<Value>, crate::node::NodeError> {
        let code: String = ctx.input(port)?;
        let script = self
            .get(&code)
            .map_err(|e| crate::node::NodeError::new(format!("script \"{code}\": {e}")))?
            .clone();
        ctx.eval_script(&script)
    }

    /// [`CachedScript::run`] for scripts that must yield a boolean (BT.CPP's `cast<bool>`).
    pub fn holds(
        &mut self,
        ctx: &mut crate::tree::Ctx<'_>,
        port: &str,
    ) -> Result<bool, crate::node::NodeError> {
        let value = self.run(ctx, port)?;
        let source = self
            .script
            .as_ref()
            .map(|s| s.source().to_string())
            .unwrap_or_default();
        let err = |m: String| crate::node::NodeError::new(format!("script \"{source}\": {m}"));
        let value = value.ok_or_else(|| err("the script has no value".into()))?;
        try_truthy(&value).map_err(err)
    }

    /// The parsed script for `source`, parsing it if it differs from the cached one.
    pub fn get(&mut self, source: &str) -> Result<&Script, ScriptError> {
        let stale = self.script.as_ref().is_none_or(|s| s.source() != source);
        if stale {
            self.script = Some(Script::parse(source)?);
        }
        match &self.script {
            Some(s) => Ok(s),
            None => Err(ScriptError {
                message: "Empty Script".into(),
                offset: 0,
                len: 0,
            }),
        }
    }
}
