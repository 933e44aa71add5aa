//! The loops `Sequence`/`Fallback` and `ReactiveSequence`/`ReactiveFallback` share: each pair
//! is one loop with the roles of SUCCESS and FAILURE swapped.

use crate::node::{NodeError, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

fn other(s: Status) -> Status {
    if s == Status::Success {
        Status::Failure
    } else {
        Status::Success
    }
}

/// A memory chain: ticks children in order while they return `go_on`, remembering the
/// running child (BT.CPP's `SequenceNode` with `go_on` = SUCCESS, `FallbackNode` with FAILURE).
#[derive(Debug, Default)]
pub(crate) struct Chain {
    current: usize,
    skipped: usize,
}

impl Chain {
    pub fn tick(&mut self, ctx: &mut Ctx<'_>, go_on: Status, asynch: bool) -> NodeResult {
        let n = ctx.child_count();
        if !ctx.status().is_active() {
            self.skipped = 0;
        }
        ctx.set_running();
        while self.current < n {
            let prev = ctx.child_status(self.current);
            match ctx.tick_child(self.current)? {
                Status::Running => return Ok(Status::Running),
                Status::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
                s if s == go_on => {
                    self.current += 1;
                    // The async variants yield after a child that completed synchronously
                    // from IDLE, to keep long chains interruptible.
                    if asynch && prev == Status::Idle && self.current < n {
                        ctx.emit_wake_up();
                        return Ok(Status::Running);
                    }
                }
                s => {
                    ctx.reset_children();
                    self.current = 0;
                    return Ok(s);
                }
            }
        }
        let all_skipped = self.skipped == n;
        if self.current == n {
            ctx.reset_children();
            self.current = 0;
            self.skipped = 0;
        }
        Ok(if all_skipped { Status::Skipped } else { go_on })
    }

    pub fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.current = 0;
        self.skipped = 0;
        ctx.reset_children();
    }

    pub fn resume(&mut self, running_child: usize) {
        self.current = running_child;
    }

    /// Continues the pass at the running child (or after a removed one): the children before
    /// it completed in this pass and are not ticked again.
    pub fn resume_from(&mut self, state: &ResumeState) {
        self.current = state.at();
        self.skipped = 0;
    }
}

/// A reactive chain: re-ticks every child from the first each tick; `stop` ends it early
/// (FAILURE for `ReactiveSequence`, SUCCESS for `ReactiveFallback`). A RUNNING child halts
/// every other child after it was ticked ("new first").
#[derive(Debug, Default)]
pub(crate) struct ReactiveChain {
    running_child: Option<usize>,
}

impl ReactiveChain {
    pub fn tick(&mut self, ctx: &mut Ctx<'_>, stop: Status) -> NodeResult {
        let n = ctx.child_count();
        let mut all_skipped = true;
        if ctx.status() == Status::Idle {
            self.running_child = None;
        }
        ctx.set_running();
        for i in 0..n {
            let s = ctx.tick_child(i)?;
            all_skipped &= s == Status::Skipped;
            match s {
                Status::Running => {
                    for j in (0..n).filter(|j| *j != i) {
                        ctx.halt_child(j);
                    }
                    self.running_child.get_or_insert(i);
                    return Ok(Status::Running);
                }
                // Reset it so it is evaluated again next time.
                Status::Skipped => ctx.halt_child(i),
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
                s if s == stop => {
                    ctx.reset_children();
                    return Ok(s);
                }
                _ => {}
            }
        }
        ctx.reset_children();
        Ok(if all_skipped {
            Status::Skipped
        } else {
            other(stop)
        })
    }

    pub fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.running_child = None;
        ctx.reset_children();
    }

    pub fn resume(&mut self, running_child: usize) {
        self.running_child = Some(running_child);
    }

    /// Reactive chains re-tick every child from the first anyway; only the running child is
    /// remembered.
    pub fn resume_from(&mut self, state: &ResumeState) {
        self.running_child = state.running().next();
    }
}
