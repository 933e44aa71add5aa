//! `ReactiveFallback`.

use crate::node::{Control, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Re-ticks every child from the first on every tick until one succeeds; a higher-priority
/// child that starts running halts the lower-priority one after it has been ticked.
#[derive(Debug, Default)]
pub struct ReactiveFallback {
    running_child: Option<usize>,
}

impl Control for ReactiveFallback {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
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
                Status::Failure => {}
                Status::Success => {
                    ctx.reset_children();
                    return Ok(Status::Success);
                }
                Status::Skipped => ctx.halt_child(i),
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        ctx.reset_children();
        Ok(if all_skipped {
            Status::Skipped
        } else {
            Status::Failure
        })
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.running_child = None;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.running_child = Some(running_child);
    }
}
