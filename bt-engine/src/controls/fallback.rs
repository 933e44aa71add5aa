//! `Fallback` and `AsyncFallback`.

use crate::node::{Control, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks children in order until one succeeds; remembers the running child.
///
/// The async variant (`AsyncFallback`) yields RUNNING with a wake-up after each child that
/// failed synchronously from IDLE.
#[derive(Debug, Default)]
pub struct Fallback {
    current: usize,
    skipped: usize,
    asynch: bool,
}

impl Fallback {
    /// A `Fallback`.
    pub fn new() -> Self {
        Self::default()
    }

    /// An `AsyncFallback`.
    pub fn asynchronous() -> Self {
        Fallback {
            asynch: true,
            ..Self::default()
        }
    }
}

impl Control for Fallback {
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
                Status::Success => {
                    ctx.reset_children();
                    self.current = 0;
                    return Ok(Status::Success);
                }
                Status::Failure => {
                    self.current += 1;
                    if self.asynch && prev == Status::Idle && self.current < n {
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
            Status::Failure
        })
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.current = 0;
        self.skipped = 0;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.current = running_child;
    }
}
