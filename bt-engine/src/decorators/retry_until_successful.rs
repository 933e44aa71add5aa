//! `RetryUntilSuccessful`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks the child up to `num_attempts` times in total while it fails (-1: forever); child
/// SUCCESS → SUCCESS, attempts exhausted → FAILURE. `num_attempts` is read again after each
/// failure (a child may change it). After a failed attempt that completed synchronously from
/// IDLE it yields RUNNING with a wake-up, so `tickOnce` retries at once while
/// `tickExactlyOnce` needs one tick per attempt (BehaviorTree.CPP 4.10's `RetryNode`). A
/// SKIPPED child makes it SKIPPED, keeping the count. A halt resets the count.
#[derive(Debug, Default)]
pub struct RetryUntilSuccessful {
    tries: i64,
}

impl Decorator for RetryUntilSuccessful {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let mut max: i64 = ctx.input("num_attempts")?;
        let mut do_loop = self.tries < max || max == -1;
        ctx.set_running();
        while do_loop {
            let prev = ctx.child_status(0);
            match ctx.tick_child(0)? {
                Status::Success => {
                    self.tries = 0;
                    ctx.halt_child(0);
                    return Ok(Status::Success);
                }
                Status::Failure => {
                    self.tries += 1;
                    if let Ok(Some(m)) = ctx.try_input::<i64>("num_attempts") {
                        max = m;
                    }
                    do_loop = self.tries < max || max == -1;
                    ctx.halt_child(0);
                    if prev == Status::Idle && do_loop {
                        ctx.emit_wake_up();
                        return Ok(Status::Running);
                    }
                }
                Status::Running => return Ok(Status::Running),
                Status::Skipped => {
                    ctx.halt_child(0);
                    return Ok(Status::Skipped);
                }
                Status::Idle => return Err(NodeError::new("the child returned IDLE")),
            }
        }
        self.tries = 0;
        Ok(Status::Failure)
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.tries = 0;
        ctx.reset_children();
    }
}
