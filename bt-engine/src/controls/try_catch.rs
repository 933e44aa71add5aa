//! `TryCatch`.

use crate::node::{ChildState, Control, NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// `TryCatch` with at least 2 children (checked at load time): children `0..N-1` run as a
/// Sequence (the try block); when one fails, the try children are halted and the last child
/// (the catch block) is ticked until it completes, and then the node returns FAILURE
/// whatever the catch returned. All try children SUCCESS → SUCCESS (all SKIPPED → SKIPPED)
/// (BehaviorTree.CPP 4.x's `TryCatchNode`).
///
/// With `catch_on_halt="true"`, halting the node while it is in the try block halts the try
/// children and ticks the catch child once, synchronously; a catch that returns RUNNING is
/// halted at once (best-effort cleanup).
#[derive(Debug, Default)]
pub struct TryCatch {
    current: usize,
    skipped: usize,
    in_catch: bool,
    /// Set by a hot reload that removed the running last try child: the try block is done.
    try_done: bool,
}

impl Control for TryCatch {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let n = ctx.child_count();
        if n < 2 {
            return Err(NodeError::new("TryCatch requires at least 2 children"));
        }
        if !ctx.status().is_active() {
            self.skipped = 0;
            self.in_catch = false;
        }
        ctx.set_running();
        let tries = n - 1;
        if std::mem::take(&mut self.try_done) {
            ctx.reset_children();
            self.current = 0;
            self.skipped = 0;
            return Ok(Status::Success);
        }
        if !self.in_catch && self.current >= tries {
            // Resumed after a hot reload with the catch child running.
            self.current = 0;
            self.in_catch = true;
        }
        if !self.in_catch {
            while self.current < tries {
                match ctx.tick_child(self.current)? {
                    Status::Running => return Ok(Status::Running),
                    Status::Failure => {
                        ctx.reset_children();
                        self.current = 0;
                        self.in_catch = true;
                        break;
                    }
                    Status::Success => self.current += 1,
                    Status::Skipped => {
                        self.current += 1;
                        self.skipped += 1;
                    }
                    Status::Idle => return Err(NodeError::new("a child returned IDLE")),
                }
            }
            if !self.in_catch {
                let all_skipped = self.skipped == tries;
                ctx.reset_children();
                self.current = 0;
                self.skipped = 0;
                return Ok(if all_skipped {
                    Status::Skipped
                } else {
                    Status::Success
                });
            }
        }
        match ctx.tick_child(n - 1)? {
            Status::Running => Ok(Status::Running),
            Status::Idle => Err(NodeError::new("a child returned IDLE")),
            _ => {
                ctx.reset_children();
                self.current = 0;
                self.in_catch = false;
                Ok(Status::Failure)
            }
        }
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        let catch_on_halt = matches!(ctx.try_input::<bool>("catch_on_halt"), Ok(Some(true)));
        let n = ctx.child_count();
        if catch_on_halt && !self.in_catch && ctx.status().is_active() && n >= 2 {
            for i in 0..n - 1 {
                ctx.halt_child(i);
            }
            // Errors cannot propagate out of a halt; the catch is best effort.
            if matches!(ctx.tick_child(n - 1), Ok(Status::Running)) {
                ctx.halt_child(n - 1);
            }
        }
        self.current = 0;
        self.skipped = 0;
        self.in_catch = false;
        self.try_done = false;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        // The catch child's index makes the next tick continue in the catch block.
        self.current = running_child;
    }

    fn resume_from(&mut self, state: &ResumeState) {
        let n = state.children().len();
        self.skipped = 0;
        if n >= 2 && state.child(n - 1) == ChildState::Running {
            self.current = 0;
            self.in_catch = true;
        } else {
            self.in_catch = false;
            // Past the last try child (the running one was removed): the try block is done.
            self.try_done = state.at() >= n.saturating_sub(1);
            self.current = if self.try_done { 0 } else { state.at() };
        }
    }
}
