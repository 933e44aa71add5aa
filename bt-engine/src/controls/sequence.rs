//! `Sequence` and `AsyncSequence`.

use crate::node::{Control, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks children in order until one fails; remembers the running child, so children that
/// already succeeded are not ticked again while a later one runs.
///
/// The async variant (`AsyncSequence`) returns RUNNING with a wake-up after each child that
/// completed synchronously from IDLE, which makes long synchronous chains interruptible.
#[derive(Debug, Default)]
pub struct Sequence {
    current: usize,
    skipped: usize,
    asynch: bool,
}

impl Sequence {
    /// A `Sequence`.
    pub fn new() -> Self {
        Self::default()
    }

    /// An `AsyncSequence`.
    pub fn asynchronous() -> Self {
        Sequence {
            asynch: true,
            ..Self::default()
        }
    }
}

impl Control for Sequence {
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
                    ctx.reset_children();
                    self.current = 0;
                    return Ok(Status::Failure);
                }
                Status::Success => {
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
            Status::Success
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
