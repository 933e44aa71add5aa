//! `ParallelAll`.

use crate::node::{ChildState, Control, NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

use super::parallel::threshold;

/// Ticks every child that has not completed yet until *all* have completed (or were
/// skipped in this tick), then returns FAILURE if at least `max_failures` of them failed,
/// else SUCCESS (BehaviorTree.CPP's `ParallelAllNode`; its port text says "exceeds" but the
/// code compares with `>=`, and so does this). A negative `max_failures` counts from the
/// end (`-1` = all children). SKIPPED if every child was skipped in this tick.
#[derive(Debug, Default)]
pub struct ParallelAll {
    completed: Vec<bool>,
    failures: usize,
}

impl ParallelAll {
    fn clear(&mut self) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.failures = 0;
    }
}

impl Control for ParallelAll {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let max_failures: i64 = ctx.input("max_failures")?;
        let n = ctx.child_count();
        let need_f = threshold(max_failures, n);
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
            if self.completed[i] {
                continue;
            }
            match ctx.tick_child(i)? {
                Status::Success => self.completed[i] = true,
                Status::Failure => {
                    self.completed[i] = true;
                    self.failures += 1;
                }
                Status::Running => {}
                Status::Skipped => skipped += 1,
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        if skipped == n {
            return Ok(Status::Skipped);
        }
        let done = self.completed.iter().filter(|c| **c).count();
        if skipped + done >= n {
            ctx.reset_children();
            let failed = self.failures >= need_f;
            self.clear();
            return Ok(if failed {
                Status::Failure
            } else {
                Status::Success
            });
        }
        Ok(Status::Running)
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
        self.failures = state.count_done(Status::Failure);
    }
}
