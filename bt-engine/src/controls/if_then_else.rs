//! `IfThenElse`.

use crate::node::{ChildState, Control, NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// `IfThenElse` with 2 or 3 children (checked at load time): ticks the condition (child 0)
/// once per activation; SUCCESS → the "then" branch (child 1), FAILURE → the "else" branch
/// (child 2) or FAILURE with two children. The chosen branch is remembered while it runs;
/// when it completes, all children are reset and its status returned
/// (BehaviorTree.CPP's `IfThenElseNode`).
///
/// **Deliberate change:** BehaviorTree.CPP throws ("Something unexpected happened") when the
/// condition returns SKIPPED. Here a SKIPPED condition makes the whole node SKIPPED (nothing
/// else is ticked, children are reset), like any control none of whose children ran.
#[derive(Debug, Default)]
pub struct IfThenElse {
    branch: usize,
}

impl Control for IfThenElse {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let n = ctx.child_count();
        if n != 2 && n != 3 {
            return Err(NodeError::new(
                "IfThenElseNode must have either 2 or 3 children",
            ));
        }
        ctx.set_running();
        if self.branch == 0 {
            match ctx.tick_child(0)? {
                Status::Running => return Ok(Status::Running),
                Status::Success => self.branch = 1,
                Status::Failure if n == 3 => self.branch = 2,
                Status::Failure => {
                    ctx.reset_children();
                    return Ok(Status::Failure);
                }
                Status::Skipped => {
                    ctx.reset_children();
                    return Ok(Status::Skipped);
                }
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        match ctx.tick_child(self.branch)? {
            Status::Running => Ok(Status::Running),
            Status::Idle => Err(NodeError::new("a child returned IDLE")),
            s => {
                ctx.reset_children();
                self.branch = 0;
                Ok(s)
            }
        }
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.branch = 0;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.branch = running_child;
    }

    /// A running branch continues (the condition is not evaluated again); a running
    /// condition is ticked on.
    fn resume_from(&mut self, state: &ResumeState) {
        self.branch = match state.running().next() {
            Some(b @ (1 | 2)) => b,
            Some(_) => 0,
            // The running branch was removed: the branch the condition chose, if it is
            // still there, else the condition decides again.
            None => match state.child(0) {
                ChildState::Done(Status::Success) if state.children().len() > 1 => 1,
                ChildState::Done(Status::Failure) if state.children().len() > 2 => 2,
                _ => 0,
            },
        };
    }
}
