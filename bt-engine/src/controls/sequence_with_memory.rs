//! `SequenceWithMemory`.

use crate::node::{Control, NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks children in order until one fails, and remembers where it stopped even across a
/// failure or a halt: the next activation restarts at the child that failed or was halted,
/// not at the first (BehaviorTree.CPP's `SequenceWithMemory`; Nav2 #3258).
///
/// On FAILURE the failed child and every later one are halted, and the index is kept.
/// `halt()` keeps the index too (BehaviorTree.CPP comments the reset out). After a child
/// that completed synchronously from IDLE it yields RUNNING with a wake-up, as every
/// memory control does inside a tree.
#[derive(Debug, Default)]
pub struct SequenceWithMemory {
    current: usize,
    skipped: usize,
}

impl Control for SequenceWithMemory {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let n = ctx.child_count();
        if !ctx.status().is_active() {
            self.skipped = 0;
        }
        ctx.set_running();
        while self.current < n {
            let prev = ctx.child_status(self.current);
            match ctx.tick_child(self.current)? {
                Status::Running => return Ok(Status::Running),
                Status::Failure => {
                    // Do not reset the index on failure.
                    ctx.halt_children_from(self.current);
                    return Ok(Status::Failure);
                }
                Status::Success => {
                    self.current += 1;
                    if prev == Status::Idle && self.current < n {
                        ctx.emit_wake_up();
                        return Ok(Status::Running);
                    }
                }
                Status::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        let all_skipped = self.skipped == n;
        if self.current == n {
            ctx.reset_children();
            self.current = 0;
            self.skipped = 0;
        }
        Ok(if all_skipped {
            Status::Skipped
        } else {
            Status::Success
        })
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        // The index is kept on purpose (BehaviorTree.CPP 4.10).
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.current = running_child;
    }

    fn resume_from(&mut self, state: &ResumeState) {
        self.current = state.at();
        self.skipped = 0;
    }
}
