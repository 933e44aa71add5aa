//! `Switch2` … `Switch6`.

use crate::node::{Control, NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// The names of the case ports, `case_1` … `case_6`.
pub(crate) const CASE_PORTS: [&str; 6] =
    ["case_1", "case_2", "case_3", "case_4", "case_5", "case_6"];

/// `SwitchN`: N cases and a default (N+1 children, checked at load time). Every tick reads
/// `variable` and ticks the child of the first `case_i` equal to it, else the last
/// (default) child; an unset `variable` goes to the default. If another case was running,
/// it is halted before the new one is ticked. A SKIPPED case makes the switch SKIPPED; a
/// completed one resets all children (BehaviorTree.CPP's `SwitchNode<N>`).
///
/// Equality is BehaviorTree.CPP's `CheckStringEquality`: the same string, else both parse
/// *fully* as 32-bit integers and are equal, else both parse fully as reals within
/// `f32::EPSILON`. Registered scripting enum names count as their integers.
#[derive(Debug)]
pub struct Switch {
    cases: usize,
    running: Option<usize>,
}

impl Switch {
    /// A switch with `cases` cases (2 to 6).
    pub fn new(cases: usize) -> Self {
        Switch {
            cases,
            running: None,
        }
    }
}

fn to_int(s: &str, enums: &dyn Fn(&str) -> Option<i64>) -> Option<i64> {
    if let Some(v) = enums(s) {
        return Some(v);
    }
    // `std::from_chars`: an optional '-', digits, nothing else.
    let digits = s.strip_prefix('-').unwrap_or(s);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse::<i32>().ok().map(i64::from)
}

fn to_real(s: &str) -> Option<f64> {
    // `std::from_chars` accepts no leading '+' and no whitespace.
    if s.is_empty() || s.starts_with('+') || s.starts_with(|c: char| c.is_whitespace()) {
        return None;
    }
    let body = s.strip_prefix('-').unwrap_or(s);
    if body.starts_with('+') || body.starts_with('-') {
        return None;
    }
    s.parse().ok()
}

/// BehaviorTree.CPP's `details::CheckStringEquality`; `enums` resolves scripting enum names.
pub fn check_string_equality(a: &str, b: &str, enums: &dyn Fn(&str) -> Option<i64>) -> bool {
    if a == b {
        return true;
    }
    if let (Some(x), Some(y)) = (to_int(a, enums), to_int(b, enums)) {
        if x == y {
            return true;
        }
    }
    if let (Some(x), Some(y)) = (to_real(a), to_real(b)) {
        if (x - y).abs() <= f64::from(f32::EPSILON) {
            return true;
        }
    }
    false
}

impl Control for Switch {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        if ctx.child_count() != self.cases + 1 {
            return Err(NodeError::new(
                "Wrong number of children in SwitchNode; must be (num_cases + default)",
            ));
        }
        let mut matched = self.cases;
        if let Some(variable) = ctx.try_input::<String>("variable")? {
            for (i, port) in CASE_PORTS.iter().take(self.cases).enumerate() {
                if let Some(value) = ctx.try_input::<String>(port)? {
                    let enums = |n: &str| ctx.enum_value(n);
                    if check_string_equality(&variable, &value, &enums) {
                        matched = i;
                        break;
                    }
                }
            }
        }
        if let Some(r) = self.running {
            if r != matched {
                ctx.halt_child(r);
            }
        }
        ctx.set_running();
        match ctx.tick_child(matched)? {
            Status::Skipped => {
                self.running = None;
                Ok(Status::Skipped)
            }
            Status::Running => {
                self.running = Some(matched);
                Ok(Status::Running)
            }
            Status::Idle => Err(NodeError::new("a child returned IDLE")),
            s => {
                ctx.reset_children();
                self.running = None;
                Ok(s)
            }
        }
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.running = None;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.running = Some(running_child);
    }

    fn resume_from(&mut self, state: &ResumeState) {
        self.running = state.running().next();
    }
}

#[cfg(test)]
mod tests {
    use super::check_string_equality;

    fn eq(a: &str, b: &str) -> bool {
        check_string_equality(a, b, &|n| (n == "RED").then_some(2))
    }

    #[test]
    fn equality_rules() {
        assert!(eq("1", "1"));
        assert!(eq("01", "1"));
        assert!(eq("-3", "-3.0"));
        assert!(eq("1.0", "1"));
        assert!(eq("0.1", "0.10000001"));
        assert!(!eq("1", "2"));
        assert!(!eq("1x", "1"));
        assert!(!eq("+1", "1"));
        assert!(!eq(" 1", "1"));
        assert!(!eq("abc", "ABC"));
        assert!(!eq("nan", "0"));
    }
}
