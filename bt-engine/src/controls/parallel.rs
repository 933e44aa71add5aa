//! `Parallel`.

use crate::def::NodeDef;
use crate::diagnostic::Diagnostic;
use crate::node::{ChildState, Control, NodeError, NodeResult, ResumeState};
use crate::port::parse_int;
use crate::registry::is_blackboard_ref;
use crate::status::Status;
use crate::tree::Ctx;

/// A threshold as BehaviorTree.CPP reads it: negative counts from the end, Python style
/// (`-1` = all children, `-2` = all but one), never below 0.
pub(crate) fn threshold(t: i64, children: usize) -> usize {
    if t < 0 {
        (children as i64 + t + 1).max(0) as usize
    } else {
        t as usize
    }
}

/// Ticks every child that has not completed yet, on every tick, and decides as soon as a
/// threshold is reached — the thresholds are checked after *each* child, so later children
/// may never be ticked (BehaviorTree.CPP's `ParallelNode`).
///
/// - SUCCESS when `success_count` children succeeded; with a negative `success_count`,
///   children SKIPPED in this tick count toward it (so with the default `-1` a Parallel whose
///   children are all SKIPPED *succeeds*, exactly as BehaviorTree.CPP 4.10 does).
/// - FAILURE when `failure_count` children failed, or when so many failed that
///   `success_count` can no longer be reached.
/// - Otherwise RUNNING, or SKIPPED if every child was skipped in this tick.
///
/// On completion every RUNNING child is halted and all children are reset. Thresholds larger
/// than the number of children are rejected at load time when written as literals (and are a
/// tick error when read from the blackboard, as in BehaviorTree.CPP).
#[derive(Debug, Default)]
pub struct Parallel {
    completed: Vec<bool>,
    successes: usize,
    failures: usize,
}

impl Parallel {
    fn clear(&mut self) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.successes = 0;
        self.failures = 0;
    }
}

impl Control for Parallel {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let s_thr: i64 = ctx.input("success_count")?;
        let f_thr: i64 = ctx.input("failure_count")?;
        let n = ctx.child_count();
        let need_s = threshold(s_thr, n);
        let need_f = threshold(f_thr, n);
        if n < need_s {
            return Err(NodeError::new(
                "Number of children is less than threshold. Can never succeed.",
            ));
        }
        if n < need_f {
            return Err(NodeError::new(
                "Number of children is less than threshold. Can never fail.",
            ));
        }
        if self.completed.len() != n {
            self.completed = vec![false; n];
        }
        ctx.set_running();
        let mut skipped = 0;
        for i in 0..n {
            if !self.completed[i] {
                match ctx.tick_child(i)? {
                    Status::Skipped => skipped += 1,
                    Status::Success => {
                        self.completed[i] = true;
                        self.successes += 1;
                    }
                    Status::Failure => {
                        self.completed[i] = true;
                        self.failures += 1;
                    }
                    Status::Running => {}
                    Status::Idle => return Err(NodeError::new("a child returned IDLE")),
                }
            }
            if self.successes >= need_s || (s_thr < 0 && self.successes + skipped >= need_s) {
                self.clear();
                ctx.reset_children();
                return Ok(Status::Success);
            }
            if n - self.failures < need_s || self.failures == need_f {
                self.clear();
                ctx.reset_children();
                return Ok(Status::Failure);
            }
        }
        Ok(if skipped == n {
            Status::Skipped
        } else {
            Status::Running
        })
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.clear();
        ctx.reset_children();
    }

    /// Children that completed in this pass keep their results and are not ticked again.
    fn resume_from(&mut self, state: &ResumeState) {
        self.completed = state
            .children()
            .iter()
            .map(|c| matches!(c, ChildState::Done(_)))
            .collect();
        self.successes = state.count_done(Status::Success);
        self.failures = state.count_done(Status::Failure);
    }
}

fn literal_threshold(def: &NodeDef, port: &str, default: i64) -> Option<(i64, crate::def::Span)> {
    match def.attributes.iter().find(|a| a.name == port) {
        None => Some((default, def.span)),
        Some(a) if is_blackboard_ref(&a.value) => None,
        Some(a) => parse_int(&a.value).ok().map(|v| (v, a.value_span)),
    }
}

/// Load-time check: thresholds written as literals must be reachable.
pub(crate) fn check_parallel(def: &NodeDef) -> Vec<Diagnostic> {
    let n = def.children.len();
    let mut out = Vec::new();
    for (port, default, what) in [
        ("success_count", -1, "succeed"),
        ("failure_count", 1, "fail"),
    ] {
        if let Some((t, span)) = literal_threshold(def, port, default) {
            let need = threshold(t, n);
            if need > n {
                out.push(
                    Diagnostic::at(
                        span,
                        format!(
                            "`Parallel` with {n} children can never {what}: {port}={t} needs {need}"
                        ),
                        "threshold larger than the number of children",
                    )
                    .with_help(format!("use a {port} between -{} and {n}", n + 1)),
                );
            }
        }
    }
    out
}

/// Load-time check for `ParallelAll`: a literal `max_failures` must be reachable.
pub(crate) fn check_parallel_all(def: &NodeDef) -> Vec<Diagnostic> {
    let n = def.children.len();
    match literal_threshold(def, "max_failures", 1) {
        Some((t, span)) if threshold(t, n) > n => vec![
            Diagnostic::at(
                span,
                format!(
                    "`ParallelAll` with {n} children can never fail: max_failures={t} needs {}",
                    threshold(t, n)
                ),
                "threshold larger than the number of children",
            )
            .with_help(format!("use a max_failures between -{} and {n}", n + 1)),
        ],
        _ => Vec::new(),
    }
}
